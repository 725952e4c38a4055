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

/// The columns a sweep CSV may have after the swept keys
/// ([`crate::output::csv::RESULT_COLUMNS`]; older files have fewer).
const RESULT_COLUMNS: [&str; 23] = crate::output::csv::RESULT_COLUMNS;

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
    /// AFD_max at the point; `None` where it is null (a negligible static
    /// extreme, or a failed case).
    pub afd_max: Option<f64>,
    /// AFM_max at the point, likewise.
    pub afm_max: Option<f64>,
    /// The row's line in the file (the header is line 1).
    pub line: usize,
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
            let optional = |at: usize| {
                if record[at].is_empty() {
                    Ok(None)
                } else {
                    number(at).map(Some)
                }
            };
            rows.push(SweepRow {
                values: record.iter().take(y).map(str::to_string).collect(),
                y: record[y].to_string(),
                afd_max: optional(afd)?,
                afm_max: optional(afm)?,
                line,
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
                let first = identity(self.value(&self.rows[0], k));
                self.rows
                    .iter()
                    .any(|r| identity(self.value(r, k)) != first)
            })
            .collect()
    }

    fn column_name(&self, key: usize) -> &str {
        self.keys.get(key).map_or("y", String::as_str)
    }

    /// The first value of column `key` that is not a finite number, and its
    /// line.
    fn first_non_number(&self, key: usize) -> Option<(usize, &str)> {
        self.rows
            .iter()
            .map(|r| (r.line, self.value(r, key)))
            .find(|(_, v)| !v.parse::<f64>().is_ok_and(f64::is_finite))
    }
}

/// What identifies a value: a number by its value (so `0`, `-0` and `0.0`
/// are one point), anything else by its text.
fn identity(text: &str) -> String {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => format!("{}", v + 0.0),
        _ => text.trim_matches('"').to_string(),
    }
}

/// One line to draw: the rows of one case (all keys but the axis fixed).
struct Line<'a> {
    /// The point of its panel, when each point has its own panels.
    panel_point: Option<String>,
    /// (key, values as written) for each key that tells lines apart; several
    /// values when identical lines were merged.
    parts: Vec<(usize, Vec<&'a str>)>,
    /// Each merged line's own (key, value) parts, when the merged lines are
    /// not every combination of the values in `parts`.
    members: Vec<Vec<(usize, &'a str)>>,
    rows: Vec<&'a SweepRow>,
}

/// Draws AFD_max and AFM_max of `table` against `x_key` (default: see the
/// module documentation), one panel each, or one pair per point.
pub fn figure(table: &SweepTable, x_key: Option<&str>, title: &str) -> Result<Figure, PlotError> {
    let varying = table.varying();
    let x = axis(table, &varying, x_key)?;
    let point = table.keys.len();
    // Lines: the other varying columns (and the point, unless it is the axis).
    let mut splits: Vec<usize> = varying.iter().copied().filter(|&k| k != x).collect();
    if x != point && !splits.contains(&point) {
        splits.push(point);
    }
    let mut groups: Vec<(Vec<String>, Vec<&SweepRow>)> = Vec::new();
    for row in &table.rows {
        let id: Vec<String> = splits
            .iter()
            .map(|&k| identity(table.value(row, k)))
            .collect();
        match groups.iter_mut().find(|(g, _)| *g == id) {
            Some((_, rows)) => rows.push(row),
            None => groups.push((id, vec![row])),
        }
    }
    let x_of = |r: &SweepRow| table.value(r, x).parse::<f64>().unwrap_or(f64::NAN) + 0.0;
    for (_, rows) in &mut groups {
        rows.sort_by(|a, b| x_of(a).total_cmp(&x_of(b)));
        if let Some(pair) = rows.windows(2).find(|w| x_of(w[0]) == x_of(w[1])) {
            return Err(PlotError::NotOurs {
                path: table.origin.clone(),
                kind: "sweep CSV",
                reason: format!(
                    "lines {} and {} are the same case at {} = {}; one line cannot pass \
                     through a point twice",
                    pair[0].line,
                    pair[1].line,
                    table.column_name(x),
                    table.value(pair[0], x)
                ),
            });
        }
    }
    // Crowded panels are split by point: a row per point, AFD | AFM.
    let mut points: Vec<String> = Vec::new();
    for r in &table.rows {
        if !points.contains(&identity(&r.y)) {
            points.push(identity(&r.y));
        }
    }
    let per_point = x != point && points.len() > 1 && groups.len() > MAX_LINES_PER_PANEL;
    let line_keys: Vec<usize> = splits
        .iter()
        .copied()
        .filter(|&k| !(per_point && k == point))
        .collect();
    let model = table.keys.iter().position(|k| k == "bridge.model");
    let lines = merge_identical(
        groups
            .iter()
            .map(|(_, rows)| Line {
                panel_point: per_point.then(|| identity(&rows[0].y)),
                parts: line_keys
                    .iter()
                    .map(|&k| (k, vec![table.value(rows[0], k)]))
                    .collect(),
                members: Vec::new(),
                rows: rows.clone(),
            })
            .collect(),
        model,
        &x_of,
    );
    let panel_points: Vec<Option<String>> = if per_point {
        points.into_iter().map(Some).collect()
    } else {
        vec![None]
    };
    // Lines that differ only in the model share a colour, across panels too.
    let mut colours: Vec<Vec<String>> = Vec::new();
    let mut panels = Vec::new();
    for only in &panel_points {
        for (quantity, pick) in [
            (
                "AFD max",
                (|r: &SweepRow| r.afd_max) as fn(&SweepRow) -> Option<f64>,
            ),
            ("AFM max", |r: &SweepRow| r.afm_max),
        ] {
            let mut series = Vec::new();
            for line in lines.iter().filter(|l| l.panel_point == *only) {
                let colour_id: Vec<String> = line
                    .parts
                    .iter()
                    .filter(|(k, _)| Some(*k) != model)
                    .map(|(_, v)| v.iter().map(|t| identity(t)).collect::<Vec<_>>().join("|"))
                    .collect();
                let colour = match colours.iter().position(|c| *c == colour_id) {
                    Some(c) => c,
                    None => {
                        colours.push(colour_id);
                        colours.len() - 1
                    }
                };
                // Null values (negligible statics, failed cases) are left out.
                let points: Vec<(f64, f64)> = line
                    .rows
                    .iter()
                    .filter_map(|r| pick(r).map(|v| (x_of(r), v)))
                    .collect();
                if points.len() < 2 {
                    continue;
                }
                series.push(Series {
                    label: label_of(table, line, quantity),
                    points,
                    colour,
                    dashed: model
                        .is_some_and(|m| line.parts.iter().any(|(k, v)| *k == m && v == &["beam"])),
                });
            }
            panels.push(Panel {
                x_label: quantity_label(table.column_name(x)),
                y_label: match only {
                    Some(y) => format!("{quantity}, {}", value_label("y", y)),
                    None => quantity.into(),
                },
                series,
                references: vec![1.0],
                markers: Vec::new(),
            });
        }
    }
    Ok(Figure {
        title: title.into(),
        subtitle: None,
        columns: if per_point { 2 } else { 1 },
        panels,
    })
}

/// Merges lines of one panel and model whose points are identical, such as
/// the beam's at every lane and point, or symmetric points under a
/// concentric load: they would hide each other.
fn merge_identical<'a>(
    lines: Vec<Line<'a>>,
    model: Option<usize>,
    x_of: &dyn Fn(&SweepRow) -> f64,
) -> Vec<Line<'a>> {
    let curve = |l: &Line| -> Vec<[u64; 3]> {
        l.rows
            .iter()
            .map(|r| {
                let bits = |v: Option<f64>| v.map_or(u64::MAX, f64::to_bits);
                [x_of(r).to_bits(), bits(r.afd_max), bits(r.afm_max)]
            })
            .collect()
    };
    let model_of = |l: &Line| -> Option<String> {
        l.parts
            .iter()
            .find(|(k, _)| Some(*k) == model)
            .map(|(_, v)| v[0].to_string())
    };
    let mut merged: Vec<(Line, Vec<Line>)> = Vec::new();
    for line in lines {
        let twin = merged.iter_mut().find(|(first, _)| {
            first.panel_point == line.panel_point
                && model_of(first) == model_of(&line)
                && curve(first) == curve(&line)
        });
        match twin {
            Some((_, others)) => others.push(line),
            None => merged.push((line, Vec::new())),
        }
    }
    merged
        .into_iter()
        .map(|(mut first, others)| {
            if others.is_empty() {
                return first;
            }
            let own: Vec<Vec<(usize, &str)>> = std::iter::once(&first)
                .chain(&others)
                .map(|l| l.parts.iter().map(|(k, v)| (*k, v[0])).collect())
                .collect();
            for (index, (_, values)) in first.parts.iter_mut().enumerate() {
                for other in &others {
                    let v = other.parts[index].1[0];
                    if !values.iter().any(|w| identity(w) == identity(v)) {
                        values.push(v);
                    }
                }
            }
            let product: usize = first.parts.iter().map(|(_, v)| v.len()).product();
            if product != others.len() + 1 {
                first.members = own;
            }
            first
        })
        .collect()
}

/// The legend entry of a line: "beam, c/b 0.45, y/b 0"; merged lines list
/// their values ("y/b -0.45 or 0.45"), or their labels joined by " = ".
fn label_of(table: &SweepTable, line: &Line, quantity: &str) -> String {
    let part = |k: usize, v: &str| value_label(table.column_name(k), v);
    if line.parts.is_empty() {
        quantity.to_string()
    } else if !line.members.is_empty() {
        line.members
            .iter()
            .map(|m| {
                m.iter()
                    .map(|&(k, v)| part(k, v))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .collect::<Vec<_>>()
            .join(" = ")
    } else {
        line.parts
            .iter()
            .map(|(k, v)| part(*k, &v.join(" or ")))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The column on the horizontal axis: `--x`, or the innermost numeric swept
/// key that varies, else y when the points vary.
fn axis(table: &SweepTable, varying: &[usize], x_key: Option<&str>) -> Result<usize, PlotError> {
    if let Some(name) = x_key {
        let bad = |reason: String| PlotError::BadAxis {
            key: name.into(),
            reason,
        };
        let k = (0..=table.keys.len())
            .find(|&k| table.column_name(k) == name)
            .ok_or_else(|| {
                bad(format!(
                    "not a column of the CSV; the swept keys are {} (and y)",
                    list(&table.keys)
                ))
            })?;
        if let Some((line, value)) = table.first_non_number(k) {
            return Err(bad(format!(
                "its values are not all numbers: `{value}` on line {line}"
            )));
        }
        if !varying.contains(&k) {
            return Err(bad(format!(
                "it takes one value only ({}), so nothing is drawn along it",
                table.value(&table.rows[0], k)
            )));
        }
        return Ok(k);
    }
    let swept = varying
        .iter()
        .rev()
        .copied()
        .find(|&k| k < table.keys.len() && table.first_non_number(k).is_none());
    let transverse = || {
        varying
            .contains(&table.keys.len())
            .then_some(table.keys.len())
    };
    swept.or_else(transverse).ok_or_else(|| {
        let not_numbers: Vec<String> = varying
            .iter()
            .filter_map(|&k| {
                let (line, value) = table.first_non_number(k)?;
                Some(format!(
                    "{} varies but `{value}` on line {line} is not a number",
                    table.column_name(k)
                ))
            })
            .collect();
        PlotError::Empty {
            path: table.origin.clone(),
            reason: if not_numbers.is_empty() {
                format!(
                    "no column varies (swept keys: {}; one output point); plot a run's MCAP \
                     for its history instead",
                    list(&table.keys)
                )
            } else {
                format!("no numeric column varies: {}", not_numbers.join("; "))
            },
        }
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
        assert!(
            err.starts_with("t.csv: not a bridgedyn sweep CSV: line 3"),
            "{err}"
        );
    }
}
