//! `bridgedyn plot`: SVG (and PNG) figures from sweep CSVs, run MCAPs and
//! configs. The figures are described in [`crate::plot`].

use crate::Error;
use crate::cli::PlotArgs;
use crate::commands::{run as run_command, sweep as sweep_command};
use crate::output::{Output, Transaction};
use crate::plot::history::{self, History};
use crate::plot::spectrum::{self, SweepTable};
use crate::plot::{Figure, PlotError, file_label, png, svg};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What an input is, by its extension.
enum InputKind {
    SweepCsv,
    SweepParquet,
    RunMcap,
    Config,
}

fn kind_of(path: &Path) -> Result<InputKind, PlotError> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match extension.as_deref() {
        Some("csv") => Ok(InputKind::SweepCsv),
        Some("parquet") => Ok(InputKind::SweepParquet),
        Some("mcap") => Ok(InputKind::RunMcap),
        Some("toml") => Ok(InputKind::Config),
        _ => Err(PlotError::UnknownKind {
            path: path.display().to_string(),
        }),
    }
}

/// Runs `bridgedyn plot`.
pub fn run(args: &PlotArgs, out: &mut impl Write) -> Result<(), Error> {
    if args.title.is_some() && args.inputs.len() > 1 {
        return Err(Error::Usage(format!(
            "--title applies to one INPUT; {} were given",
            args.inputs.len()
        )));
    }
    let (targets, into_folder) = targets(args)?;
    let jobs = sweep_command::thread_count(args.jobs)?;
    let (transaction, mut outputs) = open_outputs(args, &targets, into_folder)?;
    // Every figure is drawn before any file is written.
    let many = args.inputs.len() > 1;
    let mut drawn = Vec::with_capacity(args.inputs.len());
    for (k, input) in args.inputs.iter().enumerate() {
        if many {
            eprintln!("[{}/{}] {}", k + 1, args.inputs.len(), input.display());
        }
        let figure = figure_of(input, args, jobs)?;
        for note in svg::crowding(&figure) {
            eprintln!("warning: {}: {note}", input.display());
        }
        let svg = svg::render(&figure)?;
        let png = if args.png {
            Some(png::render(&svg)?)
        } else {
            None
        };
        drawn.push((figure, svg, png));
    }
    for ((_, svg, png), (svg_file, png_file)) in drawn.iter().zip(&mut outputs) {
        svg_file.write_with(|w| w.write_all(svg.as_bytes()))?;
        if let (Some(png), Some(png_file)) = (png, png_file) {
            png_file.write_with(|w| w.write_all(png))?;
        }
    }
    transaction.commit(
        outputs
            .into_iter()
            .flat_map(|(svg, png)| std::iter::once(svg).chain(png)),
    )?;
    for ((figure, _, png), target) in drawn.iter().zip(&targets) {
        let mut written = target.display().to_string();
        if png.is_some() {
            written = format!("{written} and {}", target.with_extension("png").display());
        }
        let series: usize = figure.panels.iter().map(|p| p.series.len()).sum();
        writeln!(
            out,
            "{written}: \"{}\", {} panels, {series} lines",
            figure.title,
            figure.panels.len()
        )
        .map_err(|source| Error::Output {
            what: "standard output".into(),
            source,
        })?;
    }
    Ok(())
}

/// The SVG of one figure, and its PNG with `--png`.
type FigureFiles = (Output, Option<Output>);

/// Checks every target (an SVG per input, and its PNG with `--png`) and
/// creates the `-o` folder when it is one, before anything is drawn.
fn open_outputs(
    args: &PlotArgs,
    targets: &[PathBuf],
    into_folder: bool,
) -> Result<(Transaction, Vec<FigureFiles>), Error> {
    let mut transaction = Transaction::new(&args.inputs);
    if into_folder {
        transaction.create_folder("-o", &args.output)?;
    }
    let mut outputs = Vec::with_capacity(targets.len());
    for target in targets {
        let svg = transaction.add("-o", target)?;
        let png = if args.png {
            Some(transaction.add("--png", &target.with_extension("png"))?)
        } else {
            None
        };
        outputs.push((svg, png));
    }
    Ok((transaction, outputs))
}

/// The SVG path of each input, and whether `-o` is a folder.
fn targets(args: &PlotArgs) -> Result<(Vec<PathBuf>, bool), Error> {
    let stem_in = |folder: &Path, input: &Path| {
        let stem = input
            .file_stem()
            .map_or_else(|| "figure".into(), |s| s.to_string_lossy().into_owned());
        folder.join(format!("{stem}.svg"))
    };
    let output = &args.output;
    let into_folder = args.inputs.len() > 1
        || output.is_dir()
        || output.as_os_str().to_string_lossy().ends_with(['/', '\\']);
    if !into_folder {
        let is_svg = output
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
        if !is_svg {
            return Err(Error::Usage(format!(
                "-o {}: the figure is SVG, so name it *.svg (--png adds a PNG beside it), or \
                 give a folder",
                output.display()
            )));
        }
        return Ok((vec![output.clone()], false));
    }
    if output.exists() && !output.is_dir() {
        return Err(Error::Usage(format!(
            "-o {}: for several inputs (or with a trailing /) -o is a folder, and this is a file",
            output.display()
        )));
    }
    let targets: Vec<PathBuf> = args.inputs.iter().map(|i| stem_in(output, i)).collect();
    for (k, target) in targets.iter().enumerate() {
        if let Some(j) = targets[..k].iter().position(|t| t == target) {
            return Err(Error::Usage(format!(
                "{} and {} would both be drawn to {}; plot them in separate folders",
                args.inputs[j].display(),
                args.inputs[k].display(),
                target.display()
            )));
        }
    }
    Ok((targets, true))
}

/// Reads (or, for a config, computes) one input and lays out its figure.
fn figure_of(input: &Path, args: &PlotArgs, jobs: usize) -> Result<Figure, Error> {
    let origin = input.display().to_string();
    let read_error = |source| PlotError::Read {
        path: origin.clone(),
        source,
    };
    let kind = kind_of(input)?;
    if !matches!(kind, InputKind::Config) && !args.overrides.is_empty() {
        return Err(Error::Usage(format!(
            "--set applies to config inputs; {origin} holds results already"
        )));
    }
    let default_title = || args.title.clone().unwrap_or_else(|| file_label(input));
    match kind {
        InputKind::SweepCsv | InputKind::SweepParquet => {
            let text = match kind {
                InputKind::SweepParquet => parquet_as_csv(input)?,
                _ => std::fs::read_to_string(input).map_err(read_error)?,
            };
            if crate::plot::stats::is_stats_header(&text) {
                return stats_figure(&text, &origin, args, &default_title());
            }
            let table = SweepTable::parse(&text, &origin)?;
            Ok(spectrum::figure(
                &table,
                args.x_key.as_deref(),
                &default_title(),
            )?)
        }
        InputKind::RunMcap => {
            no_axis_key(args, &origin)?;
            let bytes = std::fs::read(input).map_err(read_error)?;
            let history = History::parse(&bytes, &origin)?;
            let title = args
                .title
                .clone()
                .or_else(|| history.title.clone())
                .unwrap_or_else(|| file_label(input));
            Ok(history::figure(&history, &title))
        }
        InputKind::Config => {
            let text = std::fs::read_to_string(input).map_err(|source| {
                crate::config::ConfigError::Read {
                    path: origin.clone(),
                    source,
                }
            })?;
            let mut scenario = crate::config::parse(&text, &origin, &args.overrides)?;
            // A road.profile is relative to the config's folder, as for run.
            scenario.folder = input.parent().map(std::path::Path::to_path_buf);
            let title = args
                .title
                .clone()
                .or_else(|| scenario.title.clone())
                .unwrap_or_else(|| file_label(input));
            if scenario.sweep_grids.is_empty() {
                no_axis_key(args, &origin)?;
                let outcome = run_command::compute(&scenario, true)?;
                let mut mcap = std::io::Cursor::new(Vec::new());
                run_command::write_run_mcap(&mut mcap, &scenario, &outcome).map_err(|source| {
                    Error::Output {
                        what: format!("the MCAP of {origin}, in memory"),
                        source,
                    }
                })?;
                let history = History::parse(mcap.get_ref(), &origin)?;
                Ok(history::figure(&history, &title))
            } else {
                let outcome =
                    sweep_command::compute(&text, &origin, &args.overrides, &[], Some(jobs))?;
                let mut csv = Vec::new();
                sweep_command::write_csv(&outcome, &mut csv).map_err(|source| Error::Output {
                    what: format!("the CSV of {origin}, in memory"),
                    source,
                })?;
                let table = SweepTable::parse(&String::from_utf8_lossy(&csv), &origin)?;
                Ok(spectrum::figure(&table, args.x_key.as_deref(), &title)?)
            }
        }
    }
}

/// The rows of the Parquet sweep `path` as the CSV of the same sweep
/// (a plot holds its table in memory either way).
fn parquet_as_csv(path: &Path) -> Result<String, Error> {
    use crate::output::csv::field;
    let refuse = |why: String| Error::Usage(format!("{}: {why}", path.display()));
    let part = crate::output::parquet::ParquetPart::open(path).map_err(refuse)?;
    let line = |cells: &[String]| cells.iter().map(|c| field(c)).collect::<Vec<_>>().join(",");
    let mut text = line(&part.names) + "\n";
    part.rows(
        &mut |row| {
            text.push_str(&line(row));
            text.push('\n');
            Ok(())
        },
        &|why| refuse(format!("its rows do not read ({why})")),
    )?;
    Ok(text)
}

fn no_axis_key(args: &PlotArgs, origin: &str) -> Result<(), Error> {
    match &args.x_key {
        Some(key) => Err(Error::Usage(format!(
            "--x {key}: applies to sweeps; {origin} is one crossing, plotted against x/a"
        ))),
        None => Ok(()),
    }
}

/// A `stats` CSV's figure, with the allowances of `--bridge`'s bridge (only
/// AASHTO LRFD's, which do not depend on the bridge, without one).
fn stats_figure(text: &str, origin: &str, args: &PlotArgs, title: &str) -> Result<Figure, Error> {
    let table = crate::plot::stats::StatsTable::parse(text, origin)?;
    let allowances = match &args.bridge {
        Some(config) => {
            let scenario = crate::config::load(config, &[])?;
            let f = crate::bridge::fundamental(&scenario)? / (2.0 * std::f64::consts::PI);
            crate::allowances::allowances(scenario.plate.span(), f)
        }
        // AASHTO LRFD's do not depend on the bridge.
        None => crate::allowances::allowances(1.0, 1.0)
            .into_iter()
            .filter(|a| a.code.starts_with("AASHTO LRFD"))
            .collect(),
    };
    // The main (truck) allowances: not the fatigue or deck-joint ones.
    let main: Vec<_> = allowances
        .into_iter()
        .filter(|a| {
            !a.applies_to.contains("fatigue and fracture")
                && !a.applies_to.starts_with("deck joints")
        })
        .collect();
    Ok(crate::plot::stats::figure(
        &table,
        args.x_key.as_deref(),
        title,
        origin,
        &main,
    )?)
}
