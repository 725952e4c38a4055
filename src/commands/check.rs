//! `bridgedyn check`: a regression gate on peak values.
//!
//! A baseline is TOML: a file-wide `tolerance` (relative drift, default
//! `1e-6`) and `[[case]]` tables, each with a `config` (relative to the
//! baseline), optional `set` overrides, an optional own `tolerance`, and the
//! expected values under the summary's names:
//!
//! ```toml
//! tolerance = 1e-6
//! [[case]]
//! name = "fig11"
//! config = "../configs/paper/fig11.toml"
//! [case.interaction_force]
//! max = 2.4109362049003273
//! [[case.points]]
//! y = 0.45
//! afm_max = 1.1385021245529672
//! ```
//!
//! Points are matched by `y` (a float or an integer). The whole baseline is
//! validated before any case runs (`check/baseline.rs`): an unknown key anywhere is
//! refused at its `file:line` with the keys allowed there, and a case (or a
//! table of it) that checks no value is refused, so the gate cannot pass
//! without checking. `--bless` rewrites the expected values in place,
//! keeping the file's layout and comments, end-of-line ones included.

mod baseline;

use crate::Error;
use crate::cli::CheckArgs;
use crate::config;
use crate::output::Transaction;
use crate::summary::Summary;
pub use baseline::DEFAULT_TOLERANCE;
use baseline::{CasePlan, FORCE_QUANTITIES, POINT_QUANTITIES, Validator};
use std::io::Write;
use std::path::Path;
use toml_edit::{Document, Item, Table, Value};

/// One comparison.
struct Row {
    case: String,
    quantity: String,
    expected: f64,
    got: f64,
    drift: f64,
    tolerance: f64,
}

impl Row {
    /// A comparison of `got` with `expected`, relative (absolute when
    /// `expected` is 0).
    fn new(case: &str, quantity: String, expected: f64, got: f64, tolerance: f64) -> Self {
        let drift = if expected == 0.0 {
            got.abs()
        } else {
            ((got - expected) / expected).abs()
        };
        Self {
            case: case.to_string(),
            quantity,
            expected,
            got,
            drift,
            tolerance,
        }
    }

    /// Within tolerance (a NaN drift never is).
    fn holds(&self) -> bool {
        self.drift <= self.tolerance
    }
}

fn baseline_error(path: &Path, message: String) -> Error {
    Error::Usage(format!("{}: {message}", path.display()))
}

/// Runs `bridgedyn check`.
pub fn run(args: &CheckArgs, out: &mut impl Write) -> Result<(), Error> {
    let path = &args.baseline;
    let text = std::fs::read_to_string(path)
        .map_err(|e| baseline_error(path, format!("cannot read the baseline: {e}")))?;
    let parsed = Document::parse(text.as_str())
        .map_err(|e| baseline_error(path, format!("not valid TOML: {e}")))?;
    let plans = Validator::new(path, &text).cases(&parsed)?;
    // The baseline may be rewritten (that is --bless), its configs not.
    let mut outputs = Transaction::new(plans.iter().map(|p| &p.config));
    let mut blessed = if args.bless {
        Some(outputs.add("--bless", path)?)
    } else {
        None
    };
    let mut doc = parsed.into_mut();
    let cases = doc
        .get_mut("case")
        .and_then(Item::as_array_of_tables_mut)
        .expect("validated: [[case]] tables");
    let mut rows = Vec::new();
    for (case, plan) in cases.iter_mut().zip(&plans) {
        let summary = run_case(plan, path)?;
        compare_case(case, &summary, plan, args.bless, path, &mut rows)?;
    }
    let failed = rows.iter().filter(|r| !r.holds()).count();
    write_table(&rows, out).map_err(|source| Error::Output {
        what: "standard output".into(),
        source,
    })?;
    if let Some(mut file) = blessed.take() {
        let text = doc.to_string();
        file.write_with(|w| w.write_all(text.as_bytes()))?;
        outputs.commit([file])?;
        writeln!(
            out,
            "# blessed: {} expected values rewritten in {}",
            rows.len(),
            path.display()
        )
        .ok();
        return Ok(());
    }
    if failed > 0 {
        return Err(Error::Regression {
            failed,
            total: rows.len(),
        });
    }
    Ok(())
}

fn run_case(plan: &CasePlan, baseline: &Path) -> Result<Summary, Error> {
    let _ = baseline;
    let scenario = config::load(&plan.config, &plan.overrides)?;
    let crossing = crate::engine::setup::crossing(&scenario)?;
    Ok(crate::summary::summarise(&crossing, &scenario, None)?.0)
}

/// Compares (and with `bless` rewrites) the expected values of one case,
/// whose keys and types the validator has checked.
fn compare_case(
    case: &mut Table,
    summary: &Summary,
    plan: &CasePlan,
    bless: bool,
    baseline: &Path,
    rows: &mut Vec<Row>,
) -> Result<(), Error> {
    let mut check = |item: &mut Item, got: f64, quantity: String| {
        let expected = baseline::number(item).expect("validated: a number");
        if bless {
            replace_keeping_decor(item, Value::from(got));
        }
        rows.push(Row::new(
            &plan.name,
            quantity,
            expected,
            got,
            plan.tolerance,
        ));
    };
    if let Some(table) = case
        .get_mut("interaction_force")
        .and_then(Item::as_table_like_mut)
    {
        for (key, get) in FORCE_QUANTITIES {
            if let Some(item) = table.get_mut(key) {
                check(
                    item,
                    get(&summary.interaction_force),
                    format!("interaction_force.{key}"),
                );
            }
        }
    }
    if let Some(points) = case
        .get_mut("points")
        .and_then(Item::as_array_of_tables_mut)
    {
        for (point, &(y, line)) in points.iter_mut().zip(&plan.points) {
            let got = summary.points.iter().find(|p| p.y == y).ok_or_else(|| {
                Error::Usage(format!(
                    "{}:{line}: {}: the run has no output point y = {y} (its points are {})",
                    baseline.display(),
                    plan.name,
                    summary
                        .points
                        .iter()
                        .map(|p| p.y.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
            for (key, get) in POINT_QUANTITIES {
                if let Some(item) = point.get_mut(key) {
                    check(item, get(got), format!("y = {y}: {key}"));
                }
            }
        }
    }
    if let Some(item) = case.get_mut("contact_lost") {
        let expected = item.as_bool().expect("validated: a boolean");
        if bless {
            replace_keeping_decor(item, Value::from(summary.contact_lost));
        }
        rows.push(Row {
            case: plan.name.clone(),
            quantity: "contact_lost".into(),
            expected: f64::from(u8::from(expected)),
            got: f64::from(u8::from(summary.contact_lost)),
            drift: if expected == summary.contact_lost {
                0.0
            } else {
                f64::INFINITY
            },
            tolerance: plan.tolerance,
        });
    }
    Ok(())
}

/// Replaces the value of `item`, keeping the spaces and comments around it.
fn replace_keeping_decor(item: &mut Item, mut new: Value) {
    if let Some(old) = item.as_value() {
        *new.decor_mut() = old.decor().clone();
    }
    *item = Item::Value(new);
}

fn write_table(rows: &[Row], out: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        out,
        "{:<24} {:<26} {:>16} {:>16} {:>10} {:>6}",
        "case", "quantity", "expected", "got", "drift", ""
    )?;
    for r in rows {
        let verdict = if r.holds() { "ok" } else { "FAIL" };
        writeln!(
            out,
            "{:<24} {:<26} {:>16.10} {:>16.10} {:>10.2e} {:>6}",
            r.case, r.quantity, r.expected, r.got, r.drift, verdict
        )?;
    }
    let failed = rows.iter().filter(|r| !r.holds()).count();
    writeln!(
        out,
        "# {} of {} values within tolerance; {failed} regressions",
        rows.len() - failed,
        rows.len()
    )
}
