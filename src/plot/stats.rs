//! Monte Carlo statistics against a swept key, from a `stats` CSV: for each
//! output point, the mean AFM (and AFD) as a solid line and its 5% and 95%
//! quantiles as dashed lines of the same colour, the band between them;
//! with the design codes' allowances (`1 + IM`, [`crate::allowances`]) as
//! labelled horizontal lines when the bridge is known.

use super::{Figure, Panel, PlotError, Series, quantity_label, value_label};
use crate::allowances::Allowance;

/// One row of a `stats` CSV: the grouping keys' values, and each statistic
/// by its column's name (`None` where empty).
pub type StatsRow = (Vec<String>, std::collections::BTreeMap<String, Option<f64>>);

/// A `stats` CSV: its grouping keys and, per row, their values and the
/// statistics by column name.
#[derive(Debug, Clone)]
pub struct StatsTable {
    /// The grouping keys, `y` last.
    pub keys: Vec<String>,
    /// Per row: the keys' values and every statistic's column.
    pub rows: Vec<StatsRow>,
}

/// Whether a CSV header is a `stats` CSV's.
pub fn is_stats_header(text: &str) -> bool {
    text.lines()
        .next()
        .is_some_and(|h| h.split(',').any(|c| c == "afm_max_mean"))
}

impl StatsTable {
    /// Reads `text`; `path` names it in errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, PlotError> {
        let not_ours = |reason: String| PlotError::NotOurs {
            path: path.into(),
            kind: "stats CSV",
            reason,
        };
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| not_ours(e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let first = header
            .iter()
            .position(|h| h.ends_with("_count"))
            .ok_or_else(|| not_ours("it has no statistics columns".into()))?;
        if header.get(first.wrapping_sub(1)).map(String::as_str) != Some("y") {
            return Err(not_ours("its last grouping column is not `y`".into()));
        }
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|e| not_ours(e.to_string()))?;
            let keys = (0..first).map(|k| record[k].to_string()).collect();
            let values = (first..header.len())
                .map(|k| (header[k].clone(), record[k].parse::<f64>().ok()))
                .collect();
            rows.push((keys, values));
        }
        Ok(Self {
            keys: header[..first].to_vec(),
            rows,
        })
    }

    /// The key on the horizontal axis: `x_key`, or the first swept key
    /// whose values are numbers and vary.
    fn axis(&self, x_key: Option<&str>, path: &str) -> Result<usize, PlotError> {
        let y = self.keys.len() - 1;
        let numeric_and_varying = |k: usize| {
            let first = &self
                .rows
                .first()
                .map(|r| r.0[k].clone())
                .unwrap_or_default();
            self.rows.iter().all(|r| r.0[k].parse::<f64>().is_ok())
                && self.rows.iter().any(|r| &r.0[k] != first)
        };
        match x_key {
            Some(key) => {
                self.keys
                    .iter()
                    .position(|k| k == key)
                    .ok_or_else(|| PlotError::NotOurs {
                        path: path.into(),
                        kind: "stats CSV",
                        reason: format!(
                            "--x {key}: not a column (its keys: {})",
                            self.keys.join(", ")
                        ),
                    })
            }
            None => Ok((0..y).find(|&k| numeric_and_varying(k)).unwrap_or(y)),
        }
    }
}

/// Mean and p05–p95 of AFM and AFD against the axis key, one line set per
/// group of the other keys, and `allowances` as horizontal lines.
pub fn figure(
    table: &StatsTable,
    x_key: Option<&str>,
    title: &str,
    path: &str,
    allowances: &[Allowance],
) -> Result<Figure, PlotError> {
    let x = table.axis(x_key, path)?;
    let mut groups: Vec<(Vec<String>, Vec<usize>)> = Vec::new();
    for (r, (keys, _)) in table.rows.iter().enumerate() {
        let id: Vec<String> = keys
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != x)
            .map(|(_, v)| v.clone())
            .collect();
        match groups.iter_mut().find(|(g, _)| *g == id) {
            Some((_, rows)) => rows.push(r),
            None => groups.push((id, vec![r])),
        }
    }
    let x_of = |r: usize| table.rows[r].0[x].parse::<f64>().unwrap_or(f64::NAN);
    let label_of = |id: &[String]| -> String {
        let names: Vec<&String> = table
            .keys
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != x)
            .map(|(_, n)| n)
            .collect();
        names
            .iter()
            .zip(id)
            .map(|(n, v)| value_label(n, v))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let panel = |quantity: &str| {
        let mut series = Vec::new();
        for (colour, (id, rows)) in groups.iter().enumerate() {
            let mut rows = rows.clone();
            rows.sort_by(|a, b| x_of(*a).total_cmp(&x_of(*b)));
            for (statistic, dashed, what) in [
                ("mean", false, "mean"),
                ("p05", true, "p05"),
                ("p95", true, "p95"),
            ] {
                let points: Vec<(f64, f64)> = rows
                    .iter()
                    .filter_map(|&r| {
                        let v = table.rows[r]
                            .1
                            .get(&format!("{quantity}_{statistic}"))
                            .copied()
                            .flatten()?;
                        Some((x_of(r), v))
                    })
                    .collect();
                series.push(Series {
                    label: format!("{what}, {}", label_of(id)),
                    points,
                    colour,
                    dashed,
                });
            }
        }
        let (lo, hi) = groups
            .iter()
            .flat_map(|(_, rows)| rows.iter().map(|&r| x_of(r)))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        for (k, a) in allowances.iter().enumerate() {
            series.push(Series {
                label: format!("{} {:.3}", short_code(a.code), a.factor),
                points: vec![(lo, a.factor), (hi, a.factor)],
                colour: groups.len() + k,
                dashed: true,
            });
        }
        Panel {
            x_label: quantity_label(&table.keys[x]),
            y_label: format!(
                "{} (mean, p05-p95)",
                if quantity == "afm_max" {
                    "AFM max"
                } else {
                    "AFD max"
                }
            ),
            series,
            references: vec![1.0],
            markers: Vec::new(),
        }
    };
    Ok(Figure {
        title: title.into(),
        subtitle: Some(
            "Monte Carlo statistics; each code's allowance belongs to its own load model".into(),
        ),
        panels: vec![panel("afm_max"), panel("afd_max")],
        columns: 1,
    })
}

/// The code without its clause, for a legend: "AASHTO LRFD", "JTG D60-2004".
fn short_code(code: &str) -> &str {
    let code = code.split(" art.").next().unwrap_or(code);
    code.split(" §").next().unwrap_or(code)
}
