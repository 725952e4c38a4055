//! The sweep CSV: one row per case and output point, the swept keys first
//! (by their dotted names), then [`RESULT_COLUMNS`]. It opens in pandas,
//! polars or a spreadsheet as it is. A null amplification factor (negligible
//! static extreme) is an empty field; a failed case has a row per output
//! point with `status = error`, its message in `error` and its numbers
//! empty.

use crate::config::display_number;
use crate::summary::{PointSummary, Summary};
use crate::sweep::CaseOutcome;
use std::io::Write;

/// The columns of a sweep CSV after the swept keys: per output point its AFs
/// (empty where null) and where they peak, the case's `R/(Mg)` extremes (for
/// a multi-axle vehicle: the total contact force over its weight), its
/// largest axle force over that axle's static load, contact loss and the
/// number of flights (`solver.contact = "unilateral"`), the point's dynamic
/// and static extremes in the config's units, the case's largest relative
/// error estimate and truncation estimate, the step it took (s; empty for
/// the adaptive pair) and how many times the engine refined it, and its
/// status.
pub const RESULT_COLUMNS: [&str; 23] = [
    "y",
    "afd_max",
    "afm_max",
    "x_at_afd_max",
    "x_at_afm_max",
    "r_max",
    "r_min",
    "axle_force_max",
    "contact_lost",
    "x_at_contact_lost",
    "flights",
    "deflection_max",
    "deflection_min",
    "moment_max",
    "moment_min",
    "static_deflection",
    "static_moment",
    "error_estimate",
    "truncation_estimate",
    "step_s",
    "refinements",
    "status",
    "error",
];

/// A CSV field: quoted when it holds a comma, quote or line break; TOML
/// string quotes dropped otherwise.
pub fn field(v: &str) -> String {
    if v.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", v.replace('"', "\"\""))
    } else {
        v.trim_matches('"').to_string()
    }
}

/// The header row.
pub fn write_header(w: &mut impl Write, keys: &[String]) -> std::io::Result<()> {
    let keys: Vec<String> = keys.iter().map(|k| field(k)).collect();
    writeln!(w, "{},{}", keys.join(","), RESULT_COLUMNS.join(","))
}

/// The rows of one case.
pub fn write_case(w: &mut impl Write, case: &CaseOutcome) -> std::io::Result<()> {
    for row in row_texts(case) {
        w.write_all(row.as_bytes())?;
    }
    Ok(())
}

/// The rows of one case as text, each with its line ending.
pub fn row_texts(case: &CaseOutcome) -> Vec<String> {
    case_cells(case)
        .iter()
        .map(|row| {
            let fields: Vec<String> = row.iter().map(|c| field(&c.text())).collect();
            fields.join(",") + "\n"
        })
        .collect()
}

/// One field of a sweep row, typed: the CSV prints it ([`Cell::text`]),
/// the Parquet output stores it.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// An empty field.
    Null,
    /// A number, printed in its shortest form that reads back exactly.
    Number(f64),
    /// `true` or `false`.
    Bool(bool),
    /// A count.
    Count(usize),
    /// Text (a status, a message).
    Text(String),
    /// A grid value, as given (TOML).
    Grid(String),
}

impl Cell {
    /// The field before CSV quoting.
    pub fn text(&self) -> String {
        match self {
            Cell::Null => String::new(),
            Cell::Number(x) => display_number(*x),
            Cell::Bool(b) => b.to_string(),
            Cell::Count(n) => n.to_string(),
            Cell::Text(t) | Cell::Grid(t) => t.clone(),
        }
    }
}

/// The fields of each row of one case: its grid values as given, then
/// [`RESULT_COLUMNS`]. The CSV and the Parquet output are both made from
/// these.
pub fn case_cells(case: &CaseOutcome) -> Vec<Vec<Cell>> {
    let prefix: Vec<Cell> = case.values.iter().cloned().map(Cell::Grid).collect();
    let with_prefix = |fields: Vec<Cell>| {
        let mut row = prefix.clone();
        row.extend(fields);
        row
    };
    match &case.result {
        Ok(summary) => summary
            .points
            .iter()
            .map(|point| {
                let axle = case.axle_force_max.unwrap_or(summary.interaction_force.max);
                with_prefix(row(summary, point, axle).to_vec())
            })
            .collect(),
        Err(failure) => {
            // y (when known), empty numbers, the status and the message.
            let failed = |y: Cell| {
                let mut fields = vec![y];
                fields.resize(RESULT_COLUMNS.len() - 2, Cell::Null);
                fields.extend([
                    Cell::Text("error".into()),
                    Cell::Text(failure.message.clone()),
                ]);
                with_prefix(fields)
            };
            if case.points.is_empty() {
                vec![failed(Cell::Null)]
            } else {
                case.points
                    .iter()
                    .map(|&y| failed(Cell::Number(y)))
                    .collect()
            }
        }
    }
}

/// The result fields of one point of a summary, in [`RESULT_COLUMNS`] order.
fn row(s: &Summary, p: &PointSummary, axle_force_max: f64) -> [Cell; 23] {
    let optional = |v: Option<f64>| v.map_or(Cell::Null, Cell::Number);
    [
        Cell::Number(p.y),
        optional(p.afd_max),
        optional(p.afm_max),
        optional(p.x_at_afd_max),
        optional(p.x_at_afm_max),
        Cell::Number(s.interaction_force.max),
        Cell::Number(s.interaction_force.min),
        Cell::Number(axle_force_max),
        Cell::Bool(s.contact_lost),
        optional(s.x_at_contact_lost),
        Cell::Count(s.flights),
        Cell::Number(p.deflection_max),
        Cell::Number(p.deflection_min),
        Cell::Number(p.moment_max),
        Cell::Number(p.moment_min),
        Cell::Number(p.static_deflection),
        Cell::Number(p.static_moment),
        Cell::Number(s.error_estimate),
        Cell::Number(s.truncation_estimate),
        optional(s.step_s),
        Cell::Count(s.refinements),
        Cell::Text("ok".into()),
        Cell::Null,
    ]
}
