//! `bridgedyn stats`: the statistics of a sweep over one key (a Monte
//! Carlo study over `road.seed`), per group of the other swept keys and
//! `y`, for the amplification factors and forces ([`QUANTITIES`]), as CSV
//! (`<quantity>_<statistic>` columns) and JSON, with the share of cases in
//! which a wheel left the ground (`flight_share`, under `solver.contact =
//! "unilateral"`) or whose linear force went below zero
//! (`contact_lost_share`). Failed cases and null factors are left out of
//! the counts, with a note.

use crate::Error;
use crate::cli::StatsArgs;
use crate::output::Transaction;
use crate::stats::{STATISTICS, Statistics};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;

/// The quantities summarised.
pub const QUANTITIES: [&str; 4] = ["afd_max", "afm_max", "r_max", "axle_force_max"];

/// One group: its key values, as the study wrote them, and each quantity's
/// statistics.
#[derive(Debug, Clone, Serialize)]
pub struct Group {
    /// The grouping keys' values (the swept keys but the one summarised
    /// over, then `y`).
    pub keys: BTreeMap<String, String>,
    /// Per quantity.
    pub statistics: BTreeMap<String, Statistics>,
    /// The share of its cases with a flight (null without a `flights`
    /// column, from before flights were counted).
    pub flight_share: Option<f64>,
    /// The share of its cases whose linear contact force went below zero
    /// (null without a `contact_lost` column).
    pub contact_lost_share: Option<f64>,
}

/// One group's cases: how many, with a flight, and with contact lost.
#[derive(Debug, Clone, Copy, Default)]
struct Shares {
    cases: usize,
    flying: usize,
    lost: usize,
}

impl Shares {
    fn of(&self, count: usize, known: bool) -> Option<f64> {
        (known && self.cases > 0).then(|| count as f64 / self.cases as f64)
    }
}

/// The study read: the columns that group, and per group the samples.
struct Study {
    group_keys: Vec<String>,
    groups: Vec<(Vec<String>, Vec<Vec<f64>>)>,
    shares: Vec<Shares>,
    /// Whether the study has a `flights` column, and a `contact_lost` one.
    counts_flights: bool,
    counts_lost: bool,
    failed: usize,
}

fn bad(path: &str, message: String) -> Error {
    Error::Usage(format!("{path}: {message}"))
}

/// Reads the study at `path` (a sweep's CSV or Parquet), grouping its rows
/// by every swept key but `over`, and `y`. A study without rows is an
/// error: there is nothing to summarise.
fn read_study(path: &std::path::Path, over: &str) -> Result<Study, Error> {
    let shown = path.display().to_string();
    let reader = if crate::commands::sweep::is_parquet(path) {
        let part = crate::output::parquet::ParquetPart::open(path).map_err(|e| bad(&shown, e))?;
        let mut reader = StudyReader::new(&shown, part.names.clone(), over)?;
        part.rows(&mut |row| reader.add(row), &|why| {
            bad(&shown, format!("its rows do not read ({why})"))
        })?;
        reader
    } else {
        let mut csv = csv::Reader::from_path(path).map_err(|e| bad(&shown, e.to_string()))?;
        let header: Vec<String> = csv
            .headers()
            .map_err(|e| bad(&shown, e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut reader = StudyReader::new(&shown, header, over)?;
        for record in csv.records() {
            let record = record.map_err(|e| bad(&shown, e.to_string()))?;
            reader.add(&record.iter().collect::<Vec<&str>>())?;
        }
        reader
    };
    if reader.rows == 0 {
        return Err(bad(
            &shown,
            "holds no rows: an empty study has nothing to summarise".into(),
        ));
    }
    Ok(reader.study)
}

/// A study read row by row.
struct StudyReader<'p> {
    shown: &'p str,
    header: Vec<String>,
    status: usize,
    quantity_columns: Vec<usize>,
    grouping: Vec<usize>,
    lost: Option<usize>,
    flights: Option<usize>,
    study: Study,
    index: BTreeMap<Vec<String>, usize>,
    rows: usize,
}

impl<'p> StudyReader<'p> {
    /// The reader of a study with columns `header`, summarised over `over`.
    fn new(shown: &'p str, header: Vec<String>, over: &str) -> Result<Self, Error> {
        let y = header.iter().position(|h| h == "y").ok_or_else(|| {
            bad(
                shown,
                "has no `y` column: it is not a bridgedyn sweep".into(),
            )
        })?;
        let swept = &header[..y];
        let Some(over_at) = swept.iter().position(|k| k == over) else {
            return Err(bad(
                shown,
                format!(
                    "--over {over}: not a swept key of this study (its keys: {})",
                    swept.join(", ")
                ),
            ));
        };
        let column = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| bad(shown, format!("has no `{name}` column")))
        };
        let status = column("status")?;
        let quantity_columns: Vec<usize> = QUANTITIES
            .iter()
            .map(|q| column(q))
            .collect::<Result<_, _>>()?;
        let grouping: Vec<usize> = (0..=y).filter(|&k| k != over_at).collect();
        let lost = header.iter().position(|h| h == "contact_lost");
        let flights = header.iter().position(|h| h == "flights");
        let study = Study {
            group_keys: grouping.iter().map(|&k| header[k].clone()).collect(),
            groups: Vec::new(),
            shares: Vec::new(),
            counts_flights: flights.is_some(),
            counts_lost: lost.is_some(),
            failed: 0,
        };
        Ok(Self {
            shown,
            header,
            status,
            quantity_columns,
            grouping,
            lost,
            flights,
            study,
            index: BTreeMap::new(),
            rows: 0,
        })
    }

    /// Adds one row of fields.
    fn add<S: AsRef<str>>(&mut self, record: &[S]) -> Result<(), Error> {
        self.rows += 1;
        let row = self.rows + 1;
        let field = |k: usize| record.get(k).map_or("", |f| f.as_ref());
        if field(self.status) != "ok" {
            self.study.failed += 1;
            return Ok(());
        }
        let key: Vec<String> = self
            .grouping
            .iter()
            .map(|&k| field(k).to_string())
            .collect();
        let study = &mut self.study;
        let slot = *self.index.entry(key.clone()).or_insert_with(|| {
            study.groups.push((key, vec![Vec::new(); QUANTITIES.len()]));
            study.shares.push(Shares::default());
            study.groups.len() - 1
        });
        let shares = &mut study.shares[slot];
        shares.cases += 1;
        shares.lost += usize::from(self.lost.is_some_and(|c| field(c) == "true"));
        if let Some(c) = self.flights {
            let count: usize = field(c).parse().map_err(|_| {
                bad(
                    self.shown,
                    format!("row {row}: `{}` in flights is not a count", field(c)),
                )
            })?;
            shares.flying += usize::from(count > 0);
        }
        for (samples, &c) in study.groups[slot].1.iter_mut().zip(&self.quantity_columns) {
            let cell = field(c);
            if cell.is_empty() {
                continue;
            }
            let value: f64 = cell
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        self.shown,
                        format!(
                            "row {row}: `{cell}` in {} is not a finite number",
                            self.header[c]
                        ),
                    )
                })?;
            samples.push(value);
        }
        Ok(())
    }
}

/// Runs `bridgedyn stats`.
pub fn run(args: &StatsArgs, out: &mut impl Write) -> Result<(), Error> {
    let study = read_study(&args.study, &args.over)?;
    let groups: Vec<Group> = study
        .groups
        .iter()
        .zip(&study.shares)
        .map(|((key, samples), shares)| Group {
            flight_share: shares.of(shares.flying, study.counts_flights),
            contact_lost_share: shares.of(shares.lost, study.counts_lost),
            keys: study
                .group_keys
                .iter()
                .cloned()
                .zip(key.iter().cloned())
                .collect(),
            statistics: QUANTITIES
                .iter()
                .zip(samples)
                .map(|(q, s)| (q.to_string(), Statistics::of(s)))
                .collect(),
        })
        .collect();
    if study.failed > 0 {
        eprintln!(
            "note: {} rows of failed cases are left out of the statistics (status = error)",
            study.failed
        );
    }
    let mut outputs = Transaction::new([&args.study]);
    let mut file = args
        .output
        .as_deref()
        .map(|p| outputs.add("-o", p))
        .transpose()?;
    if let Some(file) = &mut file {
        file.write_with(|w| write_csv(w, &study, &groups))?;
    }
    outputs.commit(file)?;
    let write_error = |source| Error::Output {
        what: "standard output".into(),
        source,
    };
    if args.json {
        let text = serde_json::to_string_pretty(&groups).expect("statistics serialise");
        writeln!(out, "{text}").map_err(write_error)
    } else {
        writeln!(
            out,
            "{} groups over {} ({} rows left out as failed)",
            groups.len(),
            args.over,
            study.failed
        )
        .map_err(write_error)
    }
}

fn write_csv(w: &mut dyn Write, study: &Study, groups: &[Group]) -> std::io::Result<()> {
    let mut header: Vec<String> = study.group_keys.clone();
    for q in QUANTITIES {
        header.extend(STATISTICS.iter().map(|s| format!("{q}_{s}")));
    }
    header.extend(["flight_share".into(), "contact_lost_share".into()]);
    writeln!(w, "{}", header.join(","))?;
    for ((key, _), group) in study.groups.iter().zip(groups) {
        let mut cells: Vec<String> = key.iter().map(|k| crate::output::csv::field(k)).collect();
        for q in QUANTITIES {
            for value in group.statistics[q].values() {
                cells.push(value.map_or(String::new(), |v| v.to_string()));
            }
        }
        for share in [group.flight_share, group.contact_lost_share] {
            cells.push(share.map_or(String::new(), |v| v.to_string()));
        }
        writeln!(w, "{}", cells.join(","))?;
    }
    Ok(())
}
