//! Figures of the paper's kinds, drawn from bridgedyn's own outputs.
//!
//! - Amplification spectra (Figs. 2–9): AFD_max and AFM_max (eqs. 18–19)
//!   against a swept key, from a `sweep` CSV ([`spectrum`]).
//! - Transverse distributions (Figs. 17–18): the same against y/b, when only
//!   the output points vary ([`spectrum`]).
//! - Monte Carlo statistics: the mean and p05–p95 of AF against a swept
//!   key, from a `stats` CSV, with the codes' allowances ([`stats`]).
//! - History curves (Figs. 10–16): R/(Mg) = 1 − z̈/g and AFD, AFM against the
//!   load position x/a, from a `run` MCAP ([`history`]).
//!
//! A [`Figure`] is plain data: panels of labelled series. [`svg`] draws it
//! with plotters' SVG backend and [`png`] rasterises that SVG.

pub mod history;
pub mod png;
pub mod spectrum;
pub mod stats;
pub mod svg;

/// A figure: a title over a grid of panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Names the case: the config's `title`, or the input file.
    pub title: String,
    /// A line under the title: the case's parameters.
    pub subtitle: Option<String>,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
}

/// One chart: axes, and the series drawn on them.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The quantity on the horizontal axis, e.g. "speed parameter α".
    pub x_label: String,
    /// The quantity on the vertical axis, e.g. "AFM max".
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Levels drawn as thin grey lines: AF = 1 (the static response),
    /// R/(Mg) = 1 (the vehicle's weight) and R = 0 (the wheel unloaded).
    pub references: Vec<f64>,
    /// Vertical dashed lines with a label, e.g. where contact is lost.
    pub markers: Vec<Marker>,
}

/// A labelled vertical line across a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Where, on the horizontal axis.
    pub x: f64,
    /// What it marks.
    pub label: String,
}

/// One line of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// The points, in drawing order (increasing x).
    pub points: Vec<(f64, f64)>,
    /// Index into the palette: series with the same colour belong together,
    /// e.g. the plate and beam lines of one point.
    pub colour: usize,
    /// Drawn dashed: the beam model, or AFD beside AFM.
    pub dashed: bool,
}

impl Series {
    /// The point of largest y, first of equals.
    pub fn max(&self) -> Option<(f64, f64)> {
        self.points
            .iter()
            .copied()
            .reduce(|best, p| if p.1 > best.1 { p } else { best })
    }

    /// The point of smallest y, first of equals.
    pub fn min(&self) -> Option<(f64, f64)> {
        self.points
            .iter()
            .copied()
            .reduce(|best, p| if p.1 < best.1 { p } else { best })
    }
}

/// Why an input cannot be plotted.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The input could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },

    /// The input is none of the kinds `plot` knows.
    #[error(
        "{path}: cannot tell what to plot: give a sweep CSV (.csv) or Parquet file (.parquet), a \
         run MCAP (.mcap) or a config (.toml)"
    )]
    UnknownKind { path: String },

    /// The input is of a known kind but not a bridgedyn output.
    #[error("{path}: not a bridgedyn {kind}: {reason}")]
    NotOurs {
        path: String,
        kind: &'static str,
        reason: String,
    },

    /// The input holds no data.
    #[error("{path}: nothing to plot: {reason}")]
    Empty { path: String, reason: String },

    /// A value in the input is not a finite number.
    #[error("{path}: {location}: `{value}` is not a finite number")]
    BadNumber {
        path: String,
        location: String,
        value: String,
    },

    /// `--x` names no column of the CSV, or one that cannot be an axis.
    #[error("--x {key}: {reason}")]
    BadAxis { key: String, reason: String },

    /// Drawing failed.
    #[error("cannot draw {what}: {reason}")]
    Render { what: String, reason: String },
}

/// Config keys and CSV columns the paper names: (key, axis label, legend
/// symbol). An empty symbol shows the value alone ("beam").
const QUANTITIES: [(&str, &str, &str); 15] = [
    ("y", "y/b (midspan point)", "y/b"),
    ("load.speed_parameter", "speed parameter α", "α"),
    ("load.frequency_ratio", "frequency ratio δ₁", "δ₁"),
    ("load.mass_ratio", "mass ratio δ₂", "δ₂"),
    ("load.initial_oscillation", "initial oscillation δ₃", "δ₃"),
    ("load.lane", "lane c/b", "c/b"),
    ("load.patch", "patch e/a", "e/a"),
    ("bridge.model", "bridge.model", ""),
    ("bridge.span", "span a (bridge.span)", "bridge.span"),
    ("bridge.width", "width b (bridge.width)", "bridge.width"),
    ("bridge.dx", "rigidity Dx (bridge.dx)", "bridge.dx"),
    ("bridge.dy", "rigidity Dy (bridge.dy)", "bridge.dy"),
    ("bridge.h", "rigidity H (bridge.h)", "bridge.h"),
    ("bridge.d1", "rigidity D1 (bridge.d1)", "bridge.d1"),
    ("bridge.rho", "mass per area ρ (bridge.rho)", "bridge.rho"),
];

fn quantity(key: &str) -> (&str, &str) {
    QUANTITIES
        .iter()
        .find(|q| q.0 == key)
        .map_or((key, key), |q| (q.1, q.2))
}

/// The axis label of a config key or CSV column: the paper's quantity and
/// symbol where there is one, else the key itself.
pub fn quantity_label(key: &str) -> String {
    quantity(key).0.into()
}

/// A short legend part for one key's value, e.g. "α 0.174", "c/b 0.45",
/// "beam".
pub fn value_label(key: &str, value: &str) -> String {
    let value = value.trim_matches('"');
    match quantity(key).1 {
        "" => value.into(),
        symbol => format!("{symbol} {value}"),
    }
}

/// The name of an input for messages and default titles.
pub fn file_label(path: &std::path::Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into(),
    )
}
