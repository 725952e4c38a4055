//! `bridgedyn sweep`: amplification spectra over grids of config values, to
//! CSV (one row per case and output point), JSON and an MCAP `/spectrum`.

use crate::Error;
use crate::cli::SweepArgs;
use crate::output::mcap::SpectrumWriter;
use crate::output::parquet::{Kind, ParquetPart, ParquetSink, Value, typed_cells};
use crate::output::{Output, Transaction, csv};
use crate::shard::check;
use crate::shard::content::ContentHash;
use crate::shard::{Manifest, Shard, manifest_path};
use crate::sweep::{CaseOutcome, Grid, Study, parse_grids, run_study, run_study_rendered};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The cases of a sweep, in grid order (held in memory: for figures).
pub struct SweepOutcome {
    /// The swept keys, outermost first.
    pub keys: Vec<String>,
    /// Every case, in order.
    pub cases: Vec<CaseOutcome>,
}

/// The study of the config `text` (named `origin`) over `specs`, or over its
/// `sweep.grid` when `specs` is empty.
fn study(text: &str, origin: &str, overrides: &[String], specs: &[String]) -> Result<Study, Error> {
    // Grids from the command line, or else from the config's [sweep] table.
    let (specs, source) = if specs.is_empty() {
        let from_config = crate::config::parse(text, origin, overrides)?.sweep_grids;
        (from_config, "sweep.grid")
    } else {
        (specs.to_vec(), "--grid")
    };
    if specs.is_empty() {
        return Err(Error::Usage(
            "give at least one --grid KEY=SPEC (or sweep.grid in the config)".into(),
        ));
    }
    let grids: Vec<Grid> = parse_grids(&specs, source)?;
    Study::new(text, origin, overrides, grids)
}

/// A rayon pool of `jobs` threads (see [`thread_count`]).
fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    let jobs = thread_count(jobs)?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Error::Usage(format!("--jobs {jobs}: {e}")))
}

/// A progress bar on stderr, drawn only when it is a terminal.
fn progress(cases: usize) -> ProgressBar {
    let bar = ProgressBar::new(cases as u64);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {elapsed} (eta {eta})")
    {
        bar.set_style(style);
    }
    bar
}

/// Runs every case of the config `text` (named `origin`) over `specs` (or
/// its `sweep.grid`) on `jobs` threads and keeps them all in memory.
pub fn compute(
    text: &str,
    origin: &str,
    overrides: &[String],
    specs: &[String],
    jobs: Option<usize>,
) -> Result<SweepOutcome, Error> {
    let study = study(text, origin, overrides, specs)?;
    let mut cases = Vec::with_capacity(study.len());
    let mut tally = Tally {
        keys: study.keys(),
        ..Tally::default()
    };
    let bar = progress(study.len());
    pool(jobs)?.install(|| {
        run_study(&study, 0..study.len(), &|| bar.inc(1), &mut |case| {
            tally.add(&case);
            cases.push(case);
            Ok(())
        })
    })?;
    bar.finish_and_clear();
    tally.warn(study.len());
    Ok(SweepOutcome {
        keys: study.keys(),
        cases,
    })
}

/// Counts of what a study found, for warnings and the exit code.
#[derive(Default)]
struct Tally {
    keys: Vec<String>,
    rows: usize,
    contact_lost: usize,
    /// Cases in which a wheel left the ground.
    flying: usize,
    null_amplifications: usize,
    /// Cases whose truncation estimate exceeds their `solver.max_error`,
    /// and the largest such estimate.
    truncated: usize,
    largest_truncation: f64,
    failed: usize,
    first_failure: Option<(String, String, u8)>,
}

impl Tally {
    fn add(&mut self, case: &CaseOutcome) {
        match &case.result {
            Ok(summary) => {
                self.rows += summary.points.len();
                self.contact_lost += usize::from(summary.contact_lost);
                self.flying += usize::from(summary.flights > 0);
                let null = summary
                    .points
                    .iter()
                    .any(|p| p.afd_max.is_none() || p.afm_max.is_none());
                self.null_amplifications += usize::from(null);
                if summary.truncation_estimate > summary.error_bound {
                    self.truncated += 1;
                    self.largest_truncation =
                        self.largest_truncation.max(summary.truncation_estimate);
                }
            }
            Err(failure) => {
                self.rows += case.points.len().max(1);
                self.failed += 1;
                let keys = &self.keys;
                self.first_failure.get_or_insert_with(|| {
                    let named: Vec<String> = keys
                        .iter()
                        .zip(&case.values)
                        .map(|(k, v)| format!("{k}={v}"))
                        .collect();
                    (named.join(", "), failure.message.clone(), failure.exit_code)
                });
            }
        }
    }

    fn warn(&self, total: usize) {
        if self.truncated > 0 {
            eprintln!(
                "warning: in {} of {total} cases the modes retained (solver.m, solver.n) truncate \
                 a peak by more than solver.max_error (truncation_estimate up to {:.1e} in the \
                 CSV); give neither solver.m nor solver.n and the engine picks modes within the \
                 bound",
                self.truncated, self.largest_truncation
            );
        }
        if self.flying > 0 {
            eprintln!(
                "note: in {} of {total} cases a wheel leaves the ground (flights in the CSV)",
                self.flying
            );
        } else if self.contact_lost > 0 {
            eprintln!(
                "warning: in {} of {total} cases a contact force becomes negative \
                 (contact_lost = true in the CSV), which the linear contact model ignores; \
                 solver.contact = \"unilateral\" lets the wheel fly",
                self.contact_lost
            );
        }
        if self.null_amplifications > 0 {
            eprintln!(
                "warning: in {} of {total} cases an amplification factor is null (empty in the \
                 CSV): its point's static extreme is negligible beside the largest, below {:e} \
                 of it; its dynamic extremes are given",
                self.null_amplifications,
                crate::engine::NEGLIGIBLE_STATIC
            );
        }
    }

    /// `Err` when some case failed: its exit code, and the first failure.
    fn verdict(self, total: usize) -> Result<(), Error> {
        match self.first_failure {
            None => Ok(()),
            Some((case, message, exit_code)) => Err(Error::CasesFailed {
                failed: self.failed,
                total,
                case,
                message,
                exit_code,
            }),
        }
    }
}

/// The worker threads for `--jobs`: all cores by default, at least 1, and at
/// most the cores available (a larger request is capped, with a note on
/// stderr).
pub fn thread_count(jobs: Option<usize>) -> Result<usize, Error> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    match jobs {
        Some(0) => Err(Error::Usage(format!(
            "--jobs 0: must be at least 1 (and at most {cores}, the cores available)"
        ))),
        Some(n) if n > cores => {
            eprintln!("note: --jobs {n}: capped at {cores}, the cores available");
            Ok(cores)
        }
        Some(n) => Ok(n),
        None => Ok(cores),
    }
}

/// The outputs of `bridgedyn sweep`, written as the cases finish.
struct Sinks<'o> {
    table: Table<'o>,
    json: Option<&'o mut Output>,
    spectrum: Option<SpectrumWriter<&'o mut Output>>,
    cases: usize,
}

/// A case's rows for the table, made on the worker that ran it.
enum Rendered {
    /// Each row's text.
    Csv(Vec<String>),
    Parquet(std::io::Result<Vec<Vec<Value>>>),
}

/// Renders a case's rows as the table `kinds` says: CSV text without
/// kinds, typed Parquet rows with them (`names` for messages).
fn render(case: &CaseOutcome, kinds: Option<&[Kind]>, names: &[String]) -> Rendered {
    match kinds {
        None => Rendered::Csv(csv::row_texts(case)),
        Some(kinds) => Rendered::Parquet(
            csv::case_cells(case)
                .iter()
                .map(|row| typed_cells(kinds, names, row))
                .collect(),
        ),
    }
}

/// The main output: the CSV (with the hash of what it holds), or the same
/// rows typed in Parquet.
enum Table<'o> {
    Csv(&'o mut Output, ContentHash),
    Parquet(Box<ParquetSink<&'o mut Output>>, PathBuf),
}

impl<'o> Sinks<'o> {
    /// Opens the outputs; `parquet` gives the columns' kinds when the main
    /// output is Parquet.
    fn open(
        keys: &[String],
        table: &'o mut Output,
        parquet: Option<Vec<Kind>>,
        json: Option<&'o mut Output>,
        mcap: Option<&'o mut Output>,
    ) -> Result<Self, Error> {
        let table = match parquet {
            None => {
                let mut header = Vec::new();
                csv::write_header(&mut header, keys).expect("writing to memory");
                table.write_with(|w| w.write_all(&header))?;
                let mut content = ContentHash::default();
                content.header(&header);
                Table::Csv(table, content)
            }
            Some(kinds) => {
                let names = keys
                    .iter()
                    .cloned()
                    .chain(csv::RESULT_COLUMNS.iter().map(|c| c.to_string()))
                    .collect();
                let path = table.path().to_path_buf();
                let sink = ParquetSink::new(table, names, kinds)
                    .map_err(|source| output_error("-o", &path, source))?;
                Table::Parquet(Box::new(sink), path)
            }
        };
        let mut json = json;
        if let Some(file) = json.as_deref_mut() {
            let grid = serde_json::to_string(keys).expect("keys serialise");
            file.write_with(|w| write!(w, "{{\n  \"grid\": {grid},\n  \"cases\": ["))?;
        }
        let spectrum = match mcap {
            Some(file) => {
                let option = file.option().to_string();
                let path = file.path().to_path_buf();
                Some(
                    SpectrumWriter::new(file, keys)
                        .map_err(|source| output_error(&option, &path, source))?,
                )
            }
            None => None,
        };
        Ok(Self {
            table,
            json,
            spectrum,
            cases: 0,
        })
    }

    /// Writes `case`, whose table rows are `rendered`.
    fn write(&mut self, case: &CaseOutcome, rendered: Rendered) -> Result<(), Error> {
        match (&mut self.table, rendered) {
            (Table::Csv(file, content), Rendered::Csv(rows)) => {
                for row in &rows {
                    file.write_with(|w| w.write_all(row.as_bytes()))?;
                    content.csv_row(row.as_bytes());
                }
                content.end_case(rows.len());
            }
            (Table::Parquet(sink, path), Rendered::Parquet(rows)) => {
                let failed = |source| output_error("-o", path, source);
                let rows = rows.map_err(failed)?;
                let count = rows.len();
                for row in rows {
                    sink.push_typed(row).map_err(failed)?;
                }
                sink.end_case(count);
            }
            _ => unreachable!("rendered for its table"),
        }
        let outcome = case.result.as_ref().map_err(|f| f.message.as_str());
        if let Some(file) = self.json.as_deref_mut() {
            let separator = if self.cases == 0 { "\n" } else { ",\n" };
            let entry = serde_json::json!({
                "values": case.values,
                "status": if outcome.is_ok() { "ok" } else { "error" },
                "error": outcome.err(),
                "summary": outcome.ok(),
            });
            let text = serde_json::to_string(&entry).expect("cases serialise");
            file.write_with(|w| write!(w, "{separator}    {text}"))?;
        }
        if let Some(spectrum) = &mut self.spectrum {
            spectrum
                .write(case.index, &case.values, outcome)
                .map_err(|e| Error::Output {
                    what: "the --mcap spectrum".into(),
                    source: e,
                })?;
        }
        self.cases += 1;
        Ok(())
    }

    /// Closes the outputs, and returns `manifest` completed with the
    /// table's rows and their hash (a Parquet table holds it).
    fn finish(self, manifest: Option<&Manifest>) -> Result<Option<Manifest>, Error> {
        let manifest = match self.table {
            Table::Parquet(sink, path) => {
                let manifest = manifest.expect("a Parquet table has a manifest");
                let done = sink
                    .finish(manifest)
                    .map_err(|source| output_error("-o", &path, source))?;
                Some(done)
            }
            Table::Csv(_, content) => manifest.map(|m| content.finish().into_manifest(m)),
        };
        if let Some(file) = self.json {
            file.write_with(|w| writeln!(w, "\n  ]\n}}"))?;
        }
        if let Some(spectrum) = self.spectrum {
            spectrum.finish().map_err(|e| Error::Output {
                what: "the --mcap spectrum".into(),
                source: e,
            })?;
        }
        Ok(manifest)
    }
}

fn output_error(option: &str, path: &std::path::Path, source: std::io::Error) -> Error {
    Error::Output {
        what: format!("{option} {}", path.display()),
        source,
    }
}

/// Runs `bridgedyn sweep`: every case (or a shard's), streamed to the
/// outputs in case order; a failed case is marked in them and the study
/// goes on, ending with its exit code.
pub fn run(args: &SweepArgs, out: &mut impl Write) -> Result<(), Error> {
    let path = &args.config.config;
    let shard = parse_shard(args)?;
    let parquet = is_parquet(&args.output);
    let mut outputs = Transaction::new([path]);
    let mut table = outputs.add("-o", &args.output)?;
    let json = args
        .json
        .as_deref()
        .map(|p| outputs.add("--json", p))
        .transpose()?;
    let mcap = args
        .mcap
        .as_deref()
        .map(|p| outputs.add("--mcap", p))
        .transpose()?;
    let origin = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|source| crate::config::ConfigError::Read {
            path: origin.clone(),
            source,
        })?;
    let study = study(&text, &origin, &args.config.overrides, &args.grids)?;
    // A part's manifest: beside a sharded CSV, inside any Parquet.
    let manifest = (shard.is_some() || parquet).then(|| {
        let whole = Shard { k: 1, n: 1 };
        Manifest::new(
            &text,
            &args.config.overrides,
            study.grids(),
            shard.unwrap_or(whole),
            study.len(),
        )
    });
    let cases = manifest
        .as_ref()
        .map_or(0..study.len(), |m| m.cases[0]..m.cases[1]);
    if args.resume
        && let Some(m) = &manifest
    {
        crate::output::remove_stale_temporaries(&manifest_path(&args.output));
        match already_written(&args.output, m, parquet) {
            Written::Done(found) => return resumed(out, &args.output, &found),
            Written::Rerun(why) => eprintln!(
                "note: --resume: {why}; running shard {} of {} again",
                m.shard, m.shards
            ),
            Written::Absent => {}
        }
    }
    let mut sidecar = (shard.is_some() && !parquet)
        .then(|| outputs.add("-o (its manifest)", &manifest_path(&args.output)))
        .transpose()?;
    let kinds = parquet.then(|| column_kinds(&study));
    let mut others = (json, mcap);
    let (tally, done) = run_cases(
        args,
        &study,
        cases.clone(),
        (&mut table, kinds),
        (others.0.as_mut(), others.1.as_mut()),
        manifest.as_ref(),
    )?;
    if let (Some(file), Some(m)) = (&mut sidecar, &done) {
        file.write_with(|w| w.write_all(m.to_json().as_bytes()))?;
    }
    // The table first: a manifest in place means its rows are.
    let (json, mcap) = others;
    outputs.commit([table].into_iter().chain(json).chain(mcap).chain(sidecar))?;
    tally.warn(cases.len());
    let of_shard = shard.map_or(String::new(), |s| {
        format!(
            " (shard {} of {}, cases {}..{} of {})",
            s.k,
            s.n,
            cases.start,
            cases.end,
            study.len()
        )
    });
    say(
        out,
        format!(
            "{} cases, {} rows written to {}{of_shard}",
            cases.len(),
            tally.rows,
            args.output.display()
        ),
    )?;
    tally.verdict(cases.len())
}

/// `--shard`, read (Slurm's variables for `auto`) and checked against the
/// other outputs.
fn parse_shard(args: &SweepArgs) -> Result<Option<Shard>, Error> {
    let shard = args
        .shard
        .as_deref()
        .map(|s| Shard::parse(s, &|name| std::env::var(name).ok()))
        .transpose()?;
    if shard.is_some() && (args.json.is_some() || args.mcap.is_some()) {
        return Err(Error::Usage(
            "--shard writes the table and its manifest for `bridgedyn merge`; --json and \
             --mcap are for an unsharded sweep"
                .into(),
        ));
    }
    Ok(shard)
}

/// Whether `path` names a Parquet output (`.parquet`, any case).
pub fn is_parquet(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

/// The Parquet columns' kinds: each swept key's from its grid, then the
/// results'.
fn column_kinds(study: &Study) -> Vec<Kind> {
    study
        .grids()
        .iter()
        .map(|g| Kind::of_grid(&g.values))
        .chain(csv::RESULT_COLUMNS.iter().map(|c| Kind::of_result(c)))
        .collect()
}

/// Runs `cases` of `study` into the outputs, returning the tally and the
/// manifest completed with the failures.
fn run_cases(
    args: &SweepArgs,
    study: &Study,
    cases: std::ops::Range<usize>,
    (table, kinds): (&mut Output, Option<Vec<Kind>>),
    (json, mcap): (Option<&mut Output>, Option<&mut Output>),
    manifest: Option<&Manifest>,
) -> Result<(Tally, Option<Manifest>), Error> {
    let pool = pool(args.jobs)?;
    let mut tally = Tally {
        keys: study.keys(),
        ..Tally::default()
    };
    let names: Vec<String> = study
        .keys()
        .into_iter()
        .chain(csv::RESULT_COLUMNS.iter().map(|c| c.to_string()))
        .collect();
    let rendering = kinds.clone();
    let mut sinks = Sinks::open(&study.keys(), table, kinds, json, mcap)?;
    let bar = progress(cases.len());
    pool.install(|| {
        run_study_rendered(
            study,
            cases.clone(),
            &|| bar.inc(1),
            &|case| render(case, rendering.as_deref(), &names),
            &mut |case, rendered| {
                tally.add(&case);
                sinks.write(&case, rendered)
            },
        )
    })?;
    bar.finish_and_clear();
    let ran = manifest.map(|m| Manifest {
        failed: tally.failed,
        exit_code: tally.first_failure.as_ref().map_or(0, |f| f.2),
        ..m.clone()
    });
    let done = sinks.finish(ran.as_ref())?;
    Ok((tally, done))
}

/// `--resume` found the part done: says so, and ends as its run did.
fn resumed(out: &mut impl Write, output: &Path, found: &Manifest) -> Result<(), Error> {
    say(
        out,
        format!(
            "shard {} of {}: {} already holds its {} cases ({} failed); nothing to do \
             (--resume)",
            found.shard,
            found.shards,
            output.display(),
            found.cases[1] - found.cases[0],
            found.failed
        ),
    )?;
    match found.exit_code {
        0 => Ok(()),
        code => Err(Error::Resumed {
            failed: found.failed,
            exit_code: code,
        }),
    }
}

/// What `--resume` finds at a part's output.
enum Written {
    /// Nothing: the part runs.
    Absent,
    /// The part, whole and checked against its manifest.
    Done(Box<Manifest>),
    /// Something that is not the part, and why: it runs again.
    Rerun(String),
}

/// Whether `output` (its manifest beside a CSV, inside a Parquet file)
/// holds the part `manifest` describes, every row checked against it
/// ([`crate::shard::check`]).
fn already_written(output: &Path, manifest: &Manifest, parquet: bool) -> Written {
    if !output.exists() {
        return Written::Absent;
    }
    let shown = output.display();
    let read = if parquet {
        ParquetPart::open(output)
            .map(|part| (part.manifest.clone(), Some(part)))
            .map_err(|why| format!("{shown} {why}"))
    } else {
        Manifest::read(&manifest_path(output), output)
            .map(|m| (m, None))
            .map_err(|e| e.to_string())
    };
    let (found, part) = match read {
        Ok(read) => read,
        Err(why) => return Written::Rerun(why),
    };
    if !found.same_part(manifest) {
        return Written::Rerun(format!(
            "{shown}: its manifest describes shard {} of {} (cases {}..{} of study {}), not this \
             part",
            found.shard,
            found.shards,
            found.cases[0],
            found.cases[1],
            &found.study[..found.study.len().min(12)]
        ));
    }
    let checked = match &part {
        Some(part) => check::parquet_part(output, part, &mut |_| Ok(())),
        None => check::csv_part(output, &found, &mut |_| Ok(())),
    };
    match checked {
        Ok(_) => Written::Done(Box::new(found)),
        Err(e) => Written::Rerun(e.to_string()),
    }
}

fn say(out: &mut impl Write, line: String) -> Result<(), Error> {
    writeln!(out, "{line}").map_err(|source| Error::Output {
        what: "standard output".into(),
        source,
    })
}

/// One row per case and output point (see [`csv`]).
pub fn write_csv(outcome: &SweepOutcome, w: &mut impl Write) -> std::io::Result<()> {
    csv::write_header(w, &outcome.keys)?;
    for case in &outcome.cases {
        csv::write_case(w, case)?;
    }
    Ok(())
}
