//! Configuration: TOML files plus `--set KEY=VALUE` overrides, validated into a
//! [`Scenario`].
//!
//! Parsing happens in two stages, as ripgrep's `LowArgs` → `HiArgs`: the raw
//! TOML (every key optional, unknown keys rejected) and then the validated
//! scenario, in which every physical value has been range-checked. Keys, units
//! and defaults are listed in the README's configuration reference.

mod bridge;
mod load;
mod output;
mod overrides;
mod road;
mod solver;
mod vehicle;

pub use road::{RoadBase, RoadConfig, TrackMode};
pub use vehicle::{VehicleConfig, VehicleSpeed};

use overrides::apply_override;
use plate_modes::Plate;
use serde::Deserialize;
use std::path::Path;

/// The largest harmonic number accepted in `solver.m`.
pub const MAX_HARMONIC: i64 = 500;
/// The largest number of modes per harmonic accepted in `solver.n`.
pub const MAX_MODES_PER_HARMONIC: i64 = 200;
/// The largest number of output points accepted in `output.points`.
pub const MAX_OUTPUT_POINTS: usize = 1000;

/// Why a configuration was rejected.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read config file {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },

    /// TOML syntax, an unknown key or a wrong type in the file.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        path: String,
        line: usize,
        column: usize,
        message: String,
    },

    /// A `--set` override that is malformed, names an unknown key or has the
    /// wrong type.
    #[error("--set {assignment}: {message}")]
    Override { assignment: String, message: String },

    /// A required key is absent from both the file and the overrides.
    #[error("{key} is missing: {meaning}")]
    Missing {
        key: &'static str,
        meaning: &'static str,
    },

    /// A value outside its valid range.
    #[error("{key} = {value}: {expected}")]
    OutOfRange {
        key: String,
        value: String,
        expected: String,
    },

    /// A vehicle whose parts do not hold together.
    #[error(transparent)]
    Vehicle(::vehicle::VehicleError),
}

/// Either one value or a list, so that `m = 1` and `m = [1, 3]` both work.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(i64),
    Many(Vec<i64>),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConfig {
    title: Option<String>,
    bridge: Option<RawBridge>,
    load: Option<RawLoad>,
    output: Option<RawOutput>,
    solver: Option<RawSolver>,
    sweep: Option<RawSweep>,
    vehicle: Option<vehicle::RawVehicle>,
    road: Option<road::RawRoad>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    grid: Option<Vec<String>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLoad {
    lane: Option<f64>,
    patch: Option<f64>,
    speed_parameter: Option<f64>,
    frequency_ratio: Option<f64>,
    mass_ratio: Option<f64>,
    initial_oscillation: Option<f64>,
    mass: Option<f64>,
    stiffness: Option<f64>,
    speed: Option<f64>,
    initial_displacement: Option<f64>,
    g: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    points: Option<Vec<f64>>,
    max_samples: Option<i64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBridge {
    model: Option<String>,
    damping: Option<f64>,
    damping_model: Option<String>,
    span: Option<f64>,
    width: Option<f64>,
    dx: Option<f64>,
    dy: Option<f64>,
    h: Option<f64>,
    d1: Option<f64>,
    rho: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    m: Option<OneOrMany>,
    n: Option<i64>,
    series_tolerance: Option<f64>,
    step: Option<f64>,
    tolerance: Option<f64>,
    max_error: Option<f64>,
    contact: Option<String>,
    integrator: Option<String>,
}

/// The numerics of `[solver]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverConfig {
    /// `m`: harmonics along the span (default `[1]`), distinct, ascending.
    pub harmonics: Vec<u32>,
    /// `n`: modes per harmonic, by frequency (default 5).
    pub modes_per_harmonic: u32,
    /// Whether `m` or `n` was given: the user chose the modes, and a
    /// truncation estimate above `max_error` is only warned of. Otherwise
    /// the engine grows the set from the defaults until the truncation
    /// estimate is within `max_error / 2` (and, at the engine's own step,
    /// with the integration estimate within `max_error`).
    pub modes_given: bool,
    /// `series_tolerance`: target of the static influence series, relative
    /// to each influence line's scale (default `1e-10`).
    pub series_tolerance: f64,
    /// `step` or `tolerance`: how the crossing is integrated.
    pub integration: Integration,
    /// `integrator`: the scheme (default: exponential, unless `step`
    /// selects RKN4 or `tolerance` the adaptive pair).
    pub integrator: Integrator,
    /// `max_error`: the largest estimated integration error a run may
    /// report, relative to each peak (or to its unit, the static weight or
    /// extreme, when that is larger); default `1e-3`.
    pub max_error: f64,
    /// `contact`: whether a wheel may leave the deck (default linear).
    pub contact: Contact,
}

/// How a wheel meets the deck: `solver.contact`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Contact {
    /// The contact force is linear in the tyre's compression and may go
    /// negative (the paper's and VBI-2D's model; `contact_lost` flags it).
    #[default]
    Linear,
    /// A tyre pushes and never pulls: at zero force the wheel leaves the
    /// deck, and it lands where the gap closes ([`crate::engine::contact`]).
    Unilateral,
}

/// The moving load of `[load]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadConfig {
    /// `lane`: `c/b`, the lane's offset from the centre line (default 0).
    pub lane: f64,
    /// `patch`: `e/a`, half the side of the square contact patch (default
    /// 0.025, the value assumed throughout: the paper does not give it).
    pub patch: f64,
    /// The sprung vehicle, in one of its two forms (absent for commands that
    /// need no vehicle).
    pub vehicle: Option<Vehicle>,
    /// `g`: acceleration due to gravity, in the config's units (default 9.81).
    pub g: f64,
}

/// The sprung mass: the paper's nondimensional parameters or physical values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Vehicle {
    /// `speed_parameter` α = vT/2a, `frequency_ratio` δ1 = ω/p11,
    /// `mass_ratio` δ2 = M/(ρab), `initial_oscillation` δ3 (z₀ = δ3 Mg/k).
    Nondimensional {
        speed_parameter: f64,
        frequency_ratio: f64,
        mass_ratio: f64,
        initial_oscillation: f64,
    },
    /// `mass` M, `stiffness` k, `speed` v, `initial_displacement` z₀, in the
    /// config's units.
    Physical {
        mass: f64,
        stiffness: f64,
        speed: f64,
        initial_displacement: f64,
    },
}

/// Which bridge theory `bridge.model` selects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BridgeModel {
    /// The orthotropic plate (default).
    Plate,
    /// A simply supported Euler-Bernoulli beam with `EI = dx · width` and mass
    /// per length `rho · width`.
    Beam,
}

/// How the bridge is damped: `bridge.damping`, a ratio of critical
/// (default 0), applied as `bridge.damping_model` says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeDamping {
    /// `ζ`, in `[0, 1)`.
    pub ratio: f64,
    /// `"modal"` (default) or `"rayleigh"`.
    pub model: DampingModel,
}

/// The two ways `bridge.damping` applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DampingModel {
    /// The same ratio for every mode.
    Modal,
    /// VBI-2D's `C = αM + βK` with `α, β` matched to `ζ` at the two lowest
    /// retained frequencies, so mode `j` gets `(α/ω_j + β ω_j)/2`.
    Rayleigh,
}

impl BridgeDamping {
    /// `ζ_j` for the retained frequencies `omega` (any order).
    pub fn ratios(&self, omega: &[f64]) -> Vec<f64> {
        self.ratios_fitted(omega, omega)
    }

    /// `ζ_j` at the frequencies `omega`, Rayleigh's `α, β` matched at the
    /// two lowest of `fitted` (the retained set, of which `omega` may be a
    /// part).
    pub fn ratios_fitted(&self, omega: &[f64], fitted: &[f64]) -> Vec<f64> {
        match self.model {
            DampingModel::Modal => vec![self.ratio; omega.len()],
            DampingModel::Rayleigh => {
                let mut sorted = fitted.to_vec();
                sorted.sort_by(f64::total_cmp);
                let (w1, w2) = match sorted.as_slice() {
                    [] => return Vec::new(),
                    [w] => (*w, *w),
                    [w1, w2, ..] => (*w1, *w2),
                };
                let alpha = 2.0 * self.ratio * w1 * w2 / (w1 + w2);
                let beta = 2.0 * self.ratio / (w1 + w2);
                omega.iter().map(|w| 0.5 * (alpha / w + beta * w)).collect()
            }
        }
    }
}

/// The time integration of `[solver]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integration {
    /// Neither `solver.step` nor `solver.tolerance` given: fixed RKN4 steps
    /// the engine chooses, from [`DEFAULT_STEP`] of the shortest period,
    /// halved until every estimate is within `solver.max_error`.
    Auto,
    /// `solver.step`: fixed RKN4 steps of `step` times the shortest period,
    /// as given.
    Fixed { step: f64 },
    /// `solver.tolerance`: the adaptive pair at that tolerance.
    Adaptive { tolerance: f64 },
}

/// The scheme of `solver.integrator`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// `"exponential"`: each mode and the vehicle advanced exactly for a
    /// cubic-Hermite interface ([`crate::engine::exponential`]); its
    /// `solver.step` is a fraction of the shortest period the interface
    /// must resolve.
    Exponential,
    /// `"rkn4"`: the paper's fixed-step RKN4; its `solver.step` is a
    /// fraction of the shortest period of the whole coupled system.
    Rkn4,
    /// `"adaptive"`: the RKN6(4) or Dormand-Prince pair under
    /// `solver.tolerance`.
    Adaptive,
}

impl Integrator {
    /// Its `solver.integrator` value.
    pub fn key(self) -> &'static str {
        match self {
            Self::Exponential => "exponential",
            Self::Rkn4 => "rkn4",
            Self::Adaptive => "adaptive",
        }
    }
}

/// The response points of `[output]`.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputConfig {
    /// `points`: `y/b` of the midspan (`x = a/2`) output points (default
    /// `[-0.45, 0.0, 0.45]`).
    pub points: Vec<f64>,
    /// `max_samples`: the most step samples a run records for its MCAP
    /// (default [`DEFAULT_MAX_SAMPLES`]); beyond it, steps are thinned evenly
    /// in time. Peaks are always recorded.
    pub max_samples: usize,
}

/// The default `load.patch`, `e/a`.
pub const DEFAULT_PATCH: f64 = 0.025;
/// The default `output.points`.
pub const DEFAULT_POINTS: [f64; 3] = [-0.45, 0.0, 0.45];
/// The default `solver.series_tolerance`.
pub const DEFAULT_SERIES_TOLERANCE: f64 = 1e-10;
/// The first step the engine tries when neither `solver.step` nor
/// `solver.tolerance` is given: the paper's tenth of the shortest period.
pub const DEFAULT_STEP: f64 = 0.1;
/// The default `solver.max_error`.
pub const DEFAULT_MAX_ERROR: f64 = 1e-3;
/// The default `output.max_samples`.
pub const DEFAULT_MAX_SAMPLES: usize = 20_000;
/// The largest `output.max_samples` accepted.
pub const MAX_SAMPLES: i64 = 10_000_000;
/// The largest `load.speed_parameter` accepted.
pub const MAX_SPEED_PARAMETER: f64 = 10.0;
/// The smallest `load.patch`: below it the patch cannot be resolved in
/// floating point (`quasistatic::QuasistaticError::PatchTooSmall`).
pub const SMALLEST_PATCH: f64 = 1e-100;
/// Rounding allowed when a patch touches a free edge.
const EDGE_ROUNDING: f64 = 1e-9;

/// A validated configuration.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// `title`: a free-text name of the case, used in reports.
    pub title: Option<String>,
    /// The plate of `[bridge]` (`span`, `width`, `dx`, `dy`, `h`, `d1` with
    /// default 0, `rho`), in the config's own consistent units.
    pub plate: Plate,
    /// `bridge.model`: `"plate"` (default) or `"beam"`.
    pub model: BridgeModel,
    /// `bridge.damping` and `bridge.damping_model`.
    pub damping: BridgeDamping,
    /// The configuration after the overrides, as TOML, for the record.
    pub resolved: String,
    /// `sweep.grid`: the grids `bridgedyn sweep` uses when none is given on
    /// the command line (`KEY=SPEC` strings, as `--grid`).
    pub sweep_grids: Vec<String>,
    /// `[load]`.
    pub load: LoadConfig,
    /// `[output]`.
    pub output: OutputConfig,
    /// `[solver]`.
    pub solver: SolverConfig,
    /// `[vehicle]`: a multi-axle vehicle, exclusive of `[load]`.
    pub vehicle: Option<VehicleConfig>,
    /// `[road]`: the surface under the wheels (absent: level).
    pub road: Option<RoadConfig>,
    /// The folder of the config file, against which `road.profile` is
    /// resolved (none for a config given as text).
    pub folder: Option<std::path::PathBuf>,
}

impl Scenario {
    /// Whether the crossing's vehicle is the paper's `[load]` (a moving
    /// sprung mass or constant force), not a `[vehicle]`.
    pub fn is_paper_load(&self) -> bool {
        self.vehicle.is_none()
    }
}

/// Reads `path`, applies the `--set` overrides in order, and validates.
pub fn load(path: &Path, overrides: &[String]) -> Result<Scenario, ConfigError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: shown.clone(),
        source,
    })?;
    let mut scenario = parse(&text, &shown, overrides)?;
    scenario.folder = path.parent().map(std::path::Path::to_path_buf);
    Ok(scenario)
}

/// Reads `path`, applies the overrides and validates only its `[vehicle]`.
pub fn load_vehicle(path: &Path, overrides: &[String]) -> Result<VehicleConfig, ConfigError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: shown.clone(),
        source,
    })?;
    ParsedConfig::new(&text, &shown)?.vehicle(overrides)
}

/// Parses config text (named `origin` in messages), applies the overrides and
/// validates.
pub fn parse(text: &str, origin: &str, overrides: &[String]) -> Result<Scenario, ConfigError> {
    ParsedConfig::new(text, origin)?.scenario(overrides)
}

/// A config file parsed once, from which scenarios with different overrides
/// are made cheaply (a parameter study makes thousands).
#[derive(Debug, Clone)]
pub struct ParsedConfig {
    table: toml::Table,
}

impl ParsedConfig {
    /// Parses `text` (named `origin` in messages): syntax, unknown keys and
    /// types are checked here, with line and column.
    pub fn new(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let at = |e: toml::de::Error| located(text, origin, &e);
        let table: toml::Table = toml::from_str(text).map_err(at)?;
        let _: RawConfig = toml::from_str(text).map_err(at)?;
        Ok(Self { table })
    }

    /// The validated scenario after the overrides, applied in order.
    pub fn scenario(&self, overrides: &[String]) -> Result<Scenario, ConfigError> {
        let (table, raw) = self.resolve(overrides)?;
        let mut scenario = validate(raw)?;
        scenario.resolved = toml::to_string(&table).unwrap_or_default();
        Ok(scenario)
    }

    /// Only the `[vehicle]` after the overrides: what `bridgedyn vehicle`
    /// needs, without a bridge.
    pub fn vehicle(&self, overrides: &[String]) -> Result<VehicleConfig, ConfigError> {
        let (_, raw) = self.resolve(overrides)?;
        let section = raw.vehicle.ok_or(ConfigError::Missing {
            key: "vehicle",
            meaning: "the config has no [vehicle] section (give vehicle.preset or \
                      [[vehicle.body]] and [[vehicle.axle]])",
        })?;
        vehicle::validate_vehicle(section)
    }

    /// The table after the overrides and the preset's expansion, and its
    /// raw sections.
    fn resolve(&self, overrides: &[String]) -> Result<(toml::Table, RawConfig), ConfigError> {
        let mut table = self.table.clone();
        for assignment in overrides {
            apply_override(&mut table, assignment)?;
        }
        vehicle::expand_preset(&mut table)?;
        match table.clone().try_into() {
            Ok(raw) => Ok((table, raw)),
            Err(e) => Err(self.blame(overrides, e)),
        }
    }

    /// The first override after which the table no longer deserializes.
    fn blame(&self, overrides: &[String], error: toml::de::Error) -> ConfigError {
        let mut partial = self.table.clone();
        for assignment in overrides {
            if let Err(e) = apply_override(&mut partial, assignment) {
                return e;
            }
            let mut expanded = partial.clone();
            let failure = match vehicle::expand_preset(&mut expanded) {
                Err(e) => return e,
                Ok(()) => expanded.try_into::<RawConfig>().err(),
            };
            if let Some(e) = failure {
                return ConfigError::Override {
                    assignment: assignment.clone(),
                    message: friendly(e.message()),
                };
            }
        }
        ConfigError::Override {
            assignment: overrides.join(" "),
            message: friendly(error.message()),
        }
    }
}

/// `origin:line:column: message` for a TOML error.
fn located(text: &str, origin: &str, error: &toml::de::Error) -> ConfigError {
    let (line, column) = match error.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (line, column)
        }
        None => (1, 1),
    };
    let source_line = text.lines().nth(line - 1).unwrap_or("").trim();
    let mut message = friendly(error.message());
    if !source_line.is_empty() {
        message = format!("{message} (in `{source_line}`)");
    }
    ConfigError::Parse {
        path: origin.to_string(),
        line,
        column,
        message,
    }
}

/// serde's wording in terms a config author uses.
fn friendly(message: &str) -> String {
    message
        .trim()
        .replace("expected f64", "expected a number")
        .replace("expected i64", "expected an integer")
        .replace(
            "data did not match any variant of untagged enum OneOrMany",
            "expected an integer or a list of integers, e.g. [1, 3]",
        )
        .replace("expected struct RawBridge", "expected the table [bridge]")
        .replace("expected struct RawLoad", "expected the table [load]")
        .replace("expected struct RawOutput", "expected the table [output]")
        .replace("expected struct RawSolver", "expected the table [solver]")
        .replace("expected struct RawSweep", "expected the table [sweep]")
        .replace("expected struct RawVehicle", "expected the table [vehicle]")
        .replace(
            "expected struct RawBody",
            "expected a table [[vehicle.body]]",
        )
        .replace(
            "expected struct RawAxle",
            "expected a table [[vehicle.axle]]",
        )
        .replace("expected struct RawConfig", "expected a table")
}

fn out_of_range(
    key: &str,
    value: impl std::fmt::Display,
    expected: impl Into<String>,
) -> ConfigError {
    ConfigError::OutOfRange {
        key: key.to_string(),
        value: value.to_string(),
        expected: expected.into(),
    }
}

fn positive(
    key: &'static str,
    meaning: &'static str,
    value: Option<f64>,
) -> Result<f64, ConfigError> {
    let value = value.ok_or(ConfigError::Missing { key, meaning })?;
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(out_of_range(
            key,
            display_number(value),
            "must be a positive finite number",
        ))
    }
}

/// A number as a person would write it: shortest round-trip digits, in
/// exponent form when very large or small.
pub fn display_number(value: f64) -> String {
    if value != 0.0 && value.is_finite() && !(1e-4..1e16).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// The validated scenario: each section by its own module.
fn validate(raw: RawConfig) -> Result<Scenario, ConfigError> {
    let raw_bridge = raw.bridge.unwrap_or_default();
    let damping = bridge::validate_damping(&raw_bridge)?;
    let (plate, model) = bridge::validate_bridge(raw_bridge)?;
    let solver = solver::validate_solver(raw.solver.unwrap_or_default())?;
    if raw.load.is_some() && raw.vehicle.is_some() {
        return Err(out_of_range(
            "vehicle",
            "(set)",
            "[load] and [vehicle] exclude each other: the paper's sprung mass is [load], \
             a multi-axle vehicle is [vehicle] (its lane and patch are vehicle.lane and \
             vehicle.patch); give one",
        ));
    }
    let output = output::validate_output(raw.output.unwrap_or_default())?;
    let road = raw.road.map(road::validate_road).transpose()?;
    let (load, vehicle) = match raw.vehicle {
        Some(section) => {
            let config = vehicle::on_the_deck(vehicle::validate_vehicle(section)?, &plate, model)?;
            (vehicle::as_load(&config), Some(config))
        }
        None => (
            load::validate_load(raw.load.unwrap_or_default(), &plate, model)?,
            None,
        ),
    };
    Ok(Scenario {
        title: raw.title,
        plate,
        model,
        damping,
        resolved: String::new(),
        sweep_grids: raw.sweep.and_then(|s| s.grid).unwrap_or_default(),
        load,
        output,
        solver,
        vehicle,
        road,
        folder: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str =
        "[bridge]\nspan = 5.0\nwidth = 5.0\ndx = 6.25e6\ndy = 6.25e6\nh = 6.25e6\nrho = 60.0\n";

    fn parse_with(overrides: &[&str]) -> Result<Scenario, ConfigError> {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        parse(BASE, "base.toml", &o)
    }

    #[test]
    fn defaults_are_the_papers_mode_set() {
        let s = parse_with(&[]).unwrap();
        assert_eq!(s.solver.harmonics, vec![1]);
        assert_eq!(s.solver.modes_per_harmonic, 5);
        assert_eq!(s.plate.d1(), 0.0);
    }

    #[test]
    fn override_replaces_and_adds_keys() {
        let s = parse_with(&["bridge.d1=0.3", "solver.m=[3, 1]", "title=slab"]).unwrap();
        assert_eq!(s.plate.d1(), 0.3);
        assert_eq!(s.solver.harmonics, vec![1, 3]);
        assert_eq!(s.title.as_deref(), Some("slab"));
    }

    #[test]
    fn unknown_key_in_file_names_key_and_position() {
        let text = format!("{BASE}depth = 0.3\n");
        let err = parse(&text, "f.toml", &[]).unwrap_err().to_string();
        assert!(err.starts_with("f.toml:8:1:"), "{err}");
        assert!(err.contains("depth"), "{err}");
    }

    #[test]
    fn syntax_error_has_line_and_column() {
        let text = "[bridge]\nspan = = 5\n";
        let err = parse(text, "f.toml", &[]).unwrap_err().to_string();
        assert!(err.starts_with("f.toml:2:"), "{err}");
    }

    #[test]
    fn bad_override_names_its_key() {
        for bad in [
            "bridge.depth=1",
            "bridge.dx=\"stiff\"",
            "bridge.dx",
            "bridge..dx=1",
            "bridge.dx=[1,",
        ] {
            let err = parse_with(&[bad]).unwrap_err().to_string();
            assert!(err.starts_with(&format!("--set {bad}:")), "{err}");
        }
    }

    #[test]
    fn out_of_range_names_key_value_and_range() {
        let err = parse_with(&["bridge.dx=-1"]).unwrap_err().to_string();
        assert_eq!(err, "bridge.dx = -1: must be a positive finite number");
        let err = parse_with(&["bridge.d1=7e6"]).unwrap_err().to_string();
        assert!(
            err.starts_with("bridge.d1 = 7000000: must be below bridge.h"),
            "{err}"
        );
        let err = parse_with(&["solver.n=0"]).unwrap_err().to_string();
        assert!(
            err.contains("solver.n = 0") && err.contains("from 1 to"),
            "{err}"
        );
        let err = parse_with(&["solver.m=[1, 1]"]).unwrap_err().to_string();
        assert!(err.contains("twice"), "{err}");
    }

    #[test]
    fn load_defaults_and_edge_touching_patch() {
        let s = parse_with(&[]).unwrap();
        assert_eq!((s.load.lane, s.load.patch), (0.0, DEFAULT_PATCH));
        assert_eq!(s.output.points, DEFAULT_POINTS.to_vec());
        // a/b = 1: lane 0.475 with e/a = 0.025 touches the edge exactly.
        assert!(parse_with(&["load.lane=0.475"]).is_ok());
        let err = parse_with(&["load.lane=0.48"]).unwrap_err().to_string();
        assert!(
            err.starts_with("load.lane = 0.48: with load.patch = 0.025"),
            "{err}"
        );
        let err = parse_with(&["load.patch=0"]).unwrap_err().to_string();
        assert!(err.starts_with("load.patch = 0: must be e/a"), "{err}");
        let err = parse_with(&["output.points=[0.0, 0.7]"])
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("output.points = 0.7"), "{err}");
    }

    #[test]
    fn missing_key_is_named() {
        let err = parse("[bridge]\nspan = 1.0\n", "f.toml", &[])
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("bridge.width is missing"), "{err}");
    }
}
