//! `bridgedyn vehicle`: a vehicle's degrees of freedom, static axle loads and
//! undamped natural frequencies on a rigid road, `det(K − ω² M) = 0`, from
//! `crates/vehicle`, so that a vehicle can be checked before it is run.

use crate::Error;
use crate::cli::VehicleArgs;
use crate::config::{self, VehicleConfig};
use serde::Serialize;
use std::io::Write;
use vehicle::Vehicle;

/// One axle of the report.
#[derive(Debug, Clone, Serialize)]
pub struct AxleRow {
    /// Metres behind the front axle.
    pub position: f64,
    /// The body it carries.
    pub body: usize,
    /// Wheel spacing, m.
    pub track: f64,
    /// 1, or 2 when `track > 0`.
    pub wheels: usize,
    /// Its wheels' static contact forces together, N.
    pub static_load: f64,
    /// `static_load` over the vehicle's weight.
    pub share: f64,
}

/// The report, as `--json` prints it.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleReport {
    /// `vehicle.preset`, if one was named.
    pub preset: Option<String>,
    /// N: the bodies and the unsprung masses.
    pub weight: f64,
    /// The independent degrees of freedom, in order.
    pub dofs: Vec<String>,
    /// Front first.
    pub axles: Vec<AxleRow>,
    /// Undamped, on a rigid road, ascending.
    pub frequencies_hz: Vec<f64>,
}

impl VehicleReport {
    /// Assembles the vehicle of `config` and reports it.
    pub fn new(config: &VehicleConfig) -> Result<Self, Error> {
        let assembled = Vehicle::new(&config.description, config.g)
            .map_err(|e| Error::Config(config::ConfigError::Vehicle(e)))?;
        let loads = assembled.static_axle_loads();
        let axles = config
            .description
            .axles
            .iter()
            .zip(&loads)
            .map(|(axle, &load)| AxleRow {
                position: axle.position,
                body: axle.body,
                track: axle.track,
                wheels: if axle.track > 0.0 { 2 } else { 1 },
                static_load: load,
                share: load / assembled.weight,
            })
            .collect();
        Ok(Self {
            preset: config.preset.clone(),
            weight: assembled.weight,
            dofs: assembled.dofs.iter().map(ToString::to_string).collect(),
            axles,
            frequencies_hz: assembled.frequencies_hz(),
        })
    }
}

/// Runs `bridgedyn vehicle`.
pub fn run(args: &VehicleArgs, out: &mut impl Write) -> Result<(), Error> {
    let config = config::load_vehicle(&args.config.config, &args.config.overrides)?;
    let report = VehicleReport::new(&config)?;
    let write_error = |source| Error::Output {
        what: "standard output".into(),
        source,
    };
    if args.json {
        let text = serde_json::to_string_pretty(&report).expect("the report serialises");
        writeln!(out, "{text}").map_err(write_error)
    } else {
        let origin = args.config.config.display().to_string();
        write_table(&report, &origin, config.g, out).map_err(write_error)
    }
}

fn write_table(
    report: &VehicleReport,
    origin: &str,
    g: f64,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let name = report
        .preset
        .as_deref()
        .map(|p| format!(" (preset {p})"))
        .unwrap_or_default();
    writeln!(out, "# {origin}{name}")?;
    writeln!(
        out,
        "weight {:.6e} N ({:.6e} kg at g = {g})",
        report.weight,
        report.weight / g
    )?;
    writeln!(
        out,
        "degrees of freedom ({}): {}",
        report.dofs.len(),
        report.dofs.join(", ")
    )?;
    writeln!(
        out,
        "{:>5} {:>12} {:>5} {:>9} {:>7} {:>16} {:>8}",
        "axle", "position_m", "body", "track_m", "wheels", "static_load_N", "share"
    )?;
    for (j, axle) in report.axles.iter().enumerate() {
        writeln!(
            out,
            "{j:>5} {:>12.4} {:>5} {:>9.4} {:>7} {:>16.6e} {:>8.5}",
            axle.position, axle.body, axle.track, axle.wheels, axle.static_load, axle.share
        )?;
    }
    let hz: Vec<String> = report
        .frequencies_hz
        .iter()
        .map(|f| format!("{f:.6}"))
        .collect();
    writeln!(
        out,
        "frequencies on a rigid road (Hz, undamped): {}",
        hz.join(", ")
    )
}
