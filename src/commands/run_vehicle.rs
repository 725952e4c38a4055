//! `bridgedyn run` on a multi-axle `[vehicle]`: the coupled crossing of
//! `crate::coupled`, its summary as JSON or a table.

use crate::Error;
use crate::cli::RunArgs;
use crate::config::{BridgeModel, Integration, Scenario, VehicleConfig};
use crate::coupled::{VehicleCrossing, VehicleInfo, VehicleSummary};
use crate::output::Transaction;
use std::io::Write;

/// The summary of the crossing of `config` on `scenario`'s bridge; exit 3
/// when an estimate exceeds `solver.max_error`.
pub fn compute(scenario: &Scenario, config: &VehicleConfig) -> Result<VehicleSummary, Error> {
    let Integration::PaperFixed { step } = scenario.solver.integration else {
        return Err(Error::Usage(
            "solver.tolerance: a multi-axle crossing is integrated by RKN4 at solver.step (its \
             error estimated against a run at half the step); give solver.step instead"
                .into(),
        ));
    };
    let crossing = VehicleCrossing::new(scenario, config, step)?;
    let run = crossing.run()?;
    let report = super::vehicle::VehicleReport::new(config)?;
    let info = VehicleInfo {
        preset: config.preset.clone(),
        weight: report.weight,
        dofs: report.dofs,
        frequencies_hz: report.frequencies_hz,
    };
    let model = match scenario.model {
        BridgeModel::Plate => "plate",
        BridgeModel::Beam => "beam",
    };
    let summary = VehicleSummary::new(
        &crossing,
        &run,
        info,
        scenario.title.clone(),
        model,
        scenario.solver.max_error,
    );
    summary.check(&crossing)?;
    Ok(summary)
}

/// The warnings a run prints on stderr: null factors and lost contact.
fn warn(summary: &VehicleSummary) {
    for note in summary.null_amplifications() {
        eprintln!("warning: {note}");
    }
    if let Some(x) = summary.x_at_contact_lost {
        eprintln!(
            "warning: a wheel's contact force becomes negative with the front axle at x/a = \
             {x:.4}: the wheel would leave the deck, which the linear contact model ignores"
        );
    }
}

/// Runs a multi-axle crossing for `bridgedyn run`.
pub fn run(
    args: &RunArgs,
    scenario: &Scenario,
    config: &VehicleConfig,
    out: &mut impl Write,
) -> Result<(), Error> {
    if args.output.is_some() {
        return Err(Error::Usage(
            "-o: the MCAP time histories of a multi-axle crossing are not written yet; use \
             --summary or --json for its peaks"
                .into(),
        ));
    }
    let mut outputs = Transaction::new([&args.config.config]);
    let mut summary_file = args
        .summary
        .as_deref()
        .map(|path| outputs.add("--summary", path))
        .transpose()?;
    let summary = compute(scenario, config)?;
    warn(&summary);
    let text = serde_json::to_string_pretty(&summary).expect("the summary serialises");
    if let Some(file) = &mut summary_file {
        file.write_with(|w| writeln!(w, "{text}"))?;
    }
    outputs.commit(summary_file)?;
    let write_error = |source| Error::Output {
        what: "standard output".into(),
        source,
    };
    if args.json {
        writeln!(out, "{text}").map_err(write_error)
    } else {
        let origin = args.config.config.display().to_string();
        write_table(&summary, &origin, out).map_err(write_error)
    }
}

fn write_table(s: &VehicleSummary, origin: &str, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(out, "# {}", s.title.as_deref().unwrap_or(origin))?;
    let name = s.vehicle.preset.as_deref().unwrap_or("as given");
    writeln!(
        out,
        "# {} model, {} modes; vehicle {name}: {} DOF, weight {:.4e} N; RKN4 step {:.3e} s ({} steps, checked against {} at half the step)",
        s.model,
        s.modes,
        s.vehicle.dofs.len(),
        s.vehicle.weight,
        s.step,
        s.steps.0,
        s.steps.1
    )?;
    writeln!(
        out,
        "# estimated integration error {:.1e} (relative, largest over the peaks; solver.max_error = {})",
        s.error_estimate, s.error_bound
    )?;
    writeln!(out, "# x: the front axle's position over the span")?;
    let [max, min] = s.interaction_force;
    writeln!(
        out,
        "total contact force / weight: max {:.4} at x/a = {:.4}, min {:.4} at x/a = {:.4}",
        max.value, max.x, min.value, min.x
    )?;
    writeln!(
        out,
        "{:>5} {:>11} {:>14} {:>10} {:>8} {:>10} {:>8}",
        "axle", "position_m", "static_load_N", "force_max", "x/a", "force_min", "x/a"
    )?;
    for (j, a) in s.axles.iter().enumerate() {
        writeln!(
            out,
            "{j:>5} {:>11.3} {:>14.6e} {:>10.4} {:>8.4} {:>10.4} {:>8.4}",
            a.position, a.static_load, a.force_max, a.x_at_force_max, a.force_min, a.x_at_force_min
        )?;
    }
    let af = |v: Option<f64>| v.map_or("null".to_string(), |v| format!("{v:.4}"));
    writeln!(
        out,
        "{:>7} {:>9} {:>8} {:>9} {:>8}",
        "y/b", "AFD max", "x/a", "AFM max", "x/a"
    )?;
    for p in &s.points {
        let (xd, xm) = (
            pick_x(
                p.afd_max,
                p.static_deflection.value,
                p.deflection_max.x,
                p.deflection_min.x,
            ),
            pick_x(
                p.afm_max,
                p.static_moment.value,
                p.moment_max.x,
                p.moment_min.x,
            ),
        );
        writeln!(
            out,
            "{:>7.3} {:>9} {:>8.4} {:>9} {:>8.4}",
            p.y,
            af(p.afd_max),
            xd,
            af(p.afm_max),
            xm
        )?;
    }
    let rows = s.points.iter().map(|p| {
        let w = [
            p.deflection_min.value,
            p.deflection_max.value,
            p.static_deflection.value,
        ];
        (
            p.y,
            w,
            [
                p.moment_min.value,
                p.moment_max.value,
                p.static_moment.value,
            ],
        )
    });
    super::run::write_extremes(out, rows)?;
    writeln!(
        out,
        "# W: deflection (m), Mx: moment per unit width (N m/m); static: the quasi-static crossing's extreme"
    )
}

/// Where the factor's chosen extreme is.
fn pick_x(factor: Option<f64>, reference: f64, x_max: f64, x_min: f64) -> f64 {
    match factor {
        Some(_) if reference < 0.0 => x_min,
        _ => x_max,
    }
}
