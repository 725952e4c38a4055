//! Amplification spectra and transverse distributions from a `sweep` CSV.
//!
//! Plots AFD_max = max_t W(t)/δ_D and AFM_max = max_t M(t)/δ_M (eqs. 18–19)
//! of every output point against one column: by default the innermost
//! numeric swept key that varies, as in Figs. 2–9, or y/b when only the
//! output points vary, as in Figs. 17–18. Every other varying column, and the
//! point, splits the rows into series. When `bridge.model` varies, plate and
//! beam lines of the same case share a colour and the beam's is dashed, as in
//! Figs. 6–7. When a panel would hold more than ten lines over several
//! points, each point gets its own row of panels, AFD beside AFM (Figs. 8–9).

use super::{Figure, Panel, PlotError, Series, quantity_label, value_label};

/// More lines than this in one panel, over several points, and each point
/// gets its own row of panels.
const MAX_LINES_PER_PANEL: usize = 10;

/// The columns every sweep CSV has after the swept keys.
const RESULT_COLUMNS: [&str; 8] = [
    "y",
    "afd_max",
    "afm_max",
    "x_at_afd_max",
    "x_at_afm_max",
    "r_max",
    "r_min",
    "contact_lost",
];

/// A sweep CSV, as far as the figures need it.
#[derive(Debug, Clone)]
pub struct SweepTable {
    /// Names the CSV in errors.
    pub origin: String,
    /// The swept keys, in grid order (outermost first).
    pub keys: Vec<String>,
    /// One row per case and output point.
    pub rows: Vec<SweepRow>,
}

/// One row of a sweep CSV.
#[derive(Debug, Clone)]
pub struct SweepRow {
    /// The swept keys' values, as written.
    pub values: Vec<String>,
    /// The output point, y/b, as written.
    pub y: String,
    /// AFD_max at the point.
    pub afd_max: f64,
    /// AFM_max at the point.
    pub afm_max: f64,
}

impl SweepTable {
    /// Reads the CSV `text`; `path` names it in errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, PlotError> {
        let not_ours = |reason: String| PlotError::NotOurs {
            path: path.into(),
            kind: "sweep CSV",
            reason,
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(text.as_bytes());
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| not_ours(e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        if header.iter().all(|h| h.is_empty()) {
            return Err(PlotError::Empty {
                path: path.into(),
                reason: "the file is empty".into(),
            });
        }
        let column = |name: &str| {
            header.iter().position(|h| h == name).ok_or_else(|| {
                not_ours(format!(
                    "no `{name}` column (the header is `{}`)",
                    header.join(",")
                ))
            })
        };
        let y = column("y")?;
        let afd = column("afd_max")?;
        let afm = column("afm_max")?;
        let keys = header[..y].to_vec();
        if let Some(extra) = header[y..]
            .iter()
            .find(|h| !RESULT_COLUMNS.contains(&h.as_str()))
        {
            return Err(not_ours(format!(
                "unexpected column `{extra}` after `y`: swept keys come first"
            )));
        }
        let mut rows = Vec::new();
        for (index, record) in reader.records().enumerate() {
            let line = index + 2;
            let record = record.map_err(|e| not_ours(format!("line {line}: {e}")))?;
            if record.len() != header.len() {
                return Err(not_ours(format!(
                    "line {line} has {} fields, the header {}",
                    record.len(),
                    header.len()
                )));
            }
            let number = |at: usize| {
                record[at]
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| PlotError::BadNumber {
                        path: path.into(),
                        location: format!("line {line}, column `{}`", header[at]),
                        value: record[at].into(),
                    })
            };
            number(y)?;
            rows.push(SweepRow {
                values: record.iter().take(y).map(str::to_string).collect(),
                y: record[y].to_string(),
                afd_max: number(afd)?,
                afm_max: number(afm)?,
            });
        }
        if rows.is_empty() {
            return Err(PlotError::Empty {
                path: path.into(),
                reason: "the CSV has a header but no rows".into(),
            });
        }
        Ok(Self {
            origin: path.into(),
            keys,
            rows,
        })
    }

    /// The value of column `key` (a swept key or `y`) in `row`.
    fn value<'a>(&self, row: &'a SweepRow, key: usize) -> &'a str {
        if key == self.keys.len() {
            &row.y
        } else {
            &row.values[key]
        }
    }

    /// The columns that take more than one value, in column order, `y`
    /// (index `keys.len()`) last.
    fn varying(&self) -> Vec<usize> {
        (0..=self.keys.len())
            .filter(|&k| {
                let first = self.value(&self.rows[0], k);
                self.rows.iter().any(|r| self.value(r, k) != first)
            })
            .collect()
    }

    fn column_name(&self, key: usize) -> &str {
        self.keys.get(key).map_or("y", String::as_str)
    }

    fn is_numeric(&self, key: usize) -> bool {
        self.rows
            .iter()
            .all(|r| self.value(r, key).parse::<f64>().is_ok_and(f64::is_finite))
    }
}

/// Draws AFD_max and AFM_max of `table` against `x_key` (default: see the
/// module documentation), one panel each.
pub fn figure(table: &SweepTable, x_key: Option<&str>, title: &str) -> Result<Figure, PlotError> {
    let varying = table.varying();
    let x = match x_key {
        Some(name) => {
            let k = (0..=table.keys.len())
                .find(|&k| table.column_name(k) == name)
                .ok_or_else(|| PlotError::BadAxis {
                    key: name.into(),
                    reason: format!(
                        "not a column of the CSV; the swept keys are {} (and y)",
                        list(&table.keys)
                    ),
                })?;
            if !table.is_numeric(k) {
                return Err(PlotError::BadAxis {
                    key: name.into(),
                    reason: "its values are not all numbers".into(),
                });
            }
            k
        }
        None => default_axis(table, &varying)?,
    };
    // Series: the other varying columns (and the point, unless it is the axis).
    let point = table.keys.len();
    let mut splits: Vec<usize> = varying.iter().copied().filter(|&k| k != x).collect();
    if x != point && !splits.contains(&point) {
        splits.push(point);
    }
    let mut groups: Vec<(Vec<&str>, Vec<&SweepRow>)> = Vec::new();
    for row in &table.rows {
        let id: Vec<&str> = splits.iter().map(|&k| table.value(row, k)).collect();
        match groups.iter_mut().find(|(g, _)| *g == id) {
            Some((_, rows)) => rows.push(row),
            None => groups.push((id, vec![row])),
        }
    }
    // Crowded panels are split by point: a row per point, AFD | AFM.
    let distinct_points = {
        let mut ys: Vec<&str> = table.rows.iter().map(|r| r.y.as_str()).collect();
        ys.sort_unstable();
        ys.dedup();
        ys.len()
    };
    let per_point = x != point && distinct_points > 1 && groups.len() > MAX_LINES_PER_PANEL;
    let line_keys: Vec<usize> = splits
        .iter()
        .copied()
        .filter(|&k| !(per_point && k == point))
        .collect();
    let panel_points: Vec<Option<&str>> = if per_point {
        let mut ys: Vec<&str> = Vec::new();
        for r in &table.rows {
            if !ys.contains(&r.y.as_str()) {
                ys.push(&r.y);
            }
        }
        ys.into_iter().map(Some).collect()
    } else {
        vec![None]
    };
    let model = table.keys.iter().position(|k| k == "bridge.model");
    // Lines that differ only in the model (or the point's panel) share a colour.
    let mut colours: Vec<Vec<&str>> = Vec::new();
    let mut panels = Vec::new();
    for only in &panel_points {
        for (quantity, pick) in [
            (
                "AFD max",
                (|r: &SweepRow| r.afd_max) as fn(&SweepRow) -> f64,
            ),
            ("AFM max", |r: &SweepRow| r.afm_max),
        ] {
            let mut series = Vec::new();
            for (_, rows) in &groups {
                if only.is_some_and(|y| rows[0].y != y) {
                    continue;
                }
                let id: Vec<&str> = line_keys.iter().map(|&k| table.value(rows[0], k)).collect();
                let colour_id: Vec<&str> = line_keys
                    .iter()
                    .zip(&id)
                    .filter(|&(&k, _)| Some(k) != model)
                    .map(|(_, v)| *v)
                    .collect();
                let colour = match colours.iter().position(|c| *c == colour_id) {
                    Some(c) => c,
                    None => {
                        colours.push(colour_id);
                        colours.len() - 1
                    }
                };
                let dashed = model
                    .is_some_and(|m| line_keys.contains(&m) && table.value(rows[0], m) == "beam");
                let mut points: Vec<(f64, f64)> = rows
                    .iter()
                    .map(|r| {
                        (
                            table.value(r, x).parse::<f64>().unwrap_or(f64::NAN),
                            pick(r),
                        )
                    })
                    .collect();
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                let label = if line_keys.is_empty() {
                    quantity.to_string()
                } else {
                    line_keys
                        .iter()
                        .zip(&id)
                        .map(|(&k, v)| value_label(table.column_name(k), v))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                series.push(Series {
                    label,
                    points,
                    colour,
                    dashed,
                });
            }
            panels.push(Panel {
                x_label: quantity_label(table.column_name(x)),
                y_label: match only {
                    Some(y) => format!("{quantity}, {}", value_label("y", y)),
                    None => quantity.into(),
                },
                series,
                reference: Some(1.0),
            });
        }
    }
    Ok(Figure {
        title: title.into(),
        columns: if per_point { 2 } else { 1 },
        panels,
    })
}

/// The innermost numeric swept key that varies, else y when the points vary.
fn default_axis(table: &SweepTable, varying: &[usize]) -> Result<usize, PlotError> {
    let swept = varying
        .iter()
        .rev()
        .copied()
        .find(|&k| k < table.keys.len() && table.is_numeric(k));
    swept
        .or_else(|| {
            varying
                .contains(&table.keys.len())
                .then_some(table.keys.len())
        })
        .ok_or_else(|| PlotError::Empty {
            path: table.origin.clone(),
            reason: format!(
                "no numeric column varies (swept keys: {}; one output point); plot a run's \
                 MCAP for its history instead",
                list(&table.keys)
            ),
        })
}

fn list(keys: &[String]) -> String {
    if keys.is_empty() {
        "none".into()
    } else {
        keys.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: &str = "bridge.model,load.lane,load.speed_parameter,y,afd_max,afm_max
plate,0.45,0.1,0,1.1,1.2
plate,0.45,0.1,0.45,1.3,1.4
plate,0.45,0.2,0,1.5,1.6
plate,0.45,0.2,0.45,1.7,1.8
beam,0.45,0.1,0,2.1,2.2
beam,0.45,0.1,0.45,2.3,2.4
beam,0.45,0.2,0,2.5,2.6
beam,0.45,0.2,0.45,2.7,2.8
";

    #[test]
    fn the_innermost_varying_number_is_the_axis() {
        let table = SweepTable::parse(CSV, "t.csv").unwrap();
        let f = figure(&table, None, "t").unwrap();
        assert_eq!(f.panels[0].x_label, "speed parameter α");
        let labels: Vec<&str> = f.panels[0]
            .series
            .iter()
            .map(|s| s.label.as_str())
            .collect();
        // load.lane does not vary, so it splits nothing.
        assert_eq!(
            labels,
            [
                "plate, y/b 0",
                "plate, y/b 0.45",
                "beam, y/b 0",
                "beam, y/b 0.45"
            ]
        );
        assert_eq!(f.panels[1].series[3].points, [(0.1, 2.4), (0.2, 2.8)]);
        let dashed: Vec<bool> = f.panels[0].series.iter().map(|s| s.dashed).collect();
        assert_eq!(dashed, [false, false, true, true]);
        assert_eq!(f.panels[0].series[0].colour, f.panels[0].series[2].colour);
    }

    #[test]
    fn only_points_varying_gives_the_transverse_distribution() {
        let text = "load.speed_parameter,y,afd_max,afm_max\n0.174,-0.5,2,2.1\n0.174,0,1,1.1\n0.174,0.5,3,3.1\n";
        let table = SweepTable::parse(text, "t.csv").unwrap();
        let f = figure(&table, None, "t").unwrap();
        assert_eq!(f.panels[0].x_label, "y/b (midspan point)");
        assert_eq!(f.panels[0].series.len(), 1);
        assert_eq!(
            f.panels[0].series[0].points,
            [(-0.5, 2.0), (0.0, 1.0), (0.5, 3.0)]
        );
    }

    #[test]
    fn quoted_fields_and_ragged_rows() {
        let text = "load.lane,y,afd_max,afm_max\n\"0.1\",0,1,1\n0.2,0,1\n";
        let err = SweepTable::parse(text, "t.csv").unwrap_err().to_string();
        assert!(err.starts_with("t.csv: not a bridgedyn sweep CSV: line 3"), "{err}");
    }
}
