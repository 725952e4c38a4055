//! `bridgedyn run`: one crossing, to MCAP time histories and a JSON summary
//! or a table, for the paper's `[load]` and a `[vehicle]` alike.

use crate::Error;
use crate::cli::RunArgs;
use crate::config::{self, Scenario, display_number};
use crate::engine::select::Round;
use crate::engine::{Crossing, VehicleSample, setup};
use crate::output::Transaction;
use crate::output::mcap::write_run;
use crate::summary::{Summary, summarise_reporting};
use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};

/// One crossing: the model, its peaks and, when recorded, its time
/// histories.
pub struct RunOutcome {
    /// The crossing as set up.
    pub crossing: Crossing,
    /// The peaks, as `--json` prints them.
    pub summary: Summary,
    /// The recorded samples of the reported run.
    pub samples: Vec<VehicleSample>,
}

/// Runs the crossing of `scenario`, recording samples when `record` is set,
/// and prints its warnings on stderr.
pub fn compute(scenario: &Scenario, record: bool) -> Result<RunOutcome, Error> {
    let crossing = setup::crossing(scenario)?;
    let record = record.then_some(scenario.output.max_samples);
    let terminal = std::io::stderr().is_terminal();
    let (summary, samples) = summarise_reporting(&crossing, scenario, record, &mut |round| {
        if terminal {
            eprintln!("{}", growing(round));
        }
    })?;
    warn(&summary);
    Ok(RunOutcome {
        crossing,
        summary,
        samples,
    })
}

/// The progress line of a run whose modes the engine grows, for a terminal.
fn growing(round: &Round) -> String {
    format!(
        "choosing the modes: run {} on {} modes has a truncation estimate of {:.1e} (target \
         {:.1e}, integration estimate {:.1e}); running again on more",
        round.run, round.modes, round.truncation, round.target, round.integration
    )
}

/// The warnings a run prints on stderr: null factors, lost contact and a
/// truncation beyond the bound.
fn warn(summary: &Summary) {
    for note in summary.null_amplifications() {
        eprintln!("warning: {note}");
    }
    match (summary.x_at_contact_lost, summary.contact.as_str()) {
        (Some(x), "linear") => eprintln!(
            "warning: a wheel's contact force becomes negative with the front axle at x/a = \
             {x:.4}: the wheel would leave the deck, which the linear contact model ignores \
             (contact_lost = true); --set solver.contact=\"unilateral\" lets it fly"
        ),
        (Some(x), _) => eprintln!(
            "note: {} flight(s) of a wheel off the ground, the first with the front axle at \
             x/a = {x:.4} (each axle's flights are in the summary)",
            summary.flights
        ),
        (None, _) => {}
    }
    if summary.truncation_estimate > summary.error_bound {
        eprintln!(
            "warning: the modes retained (solver.m = {:?}, solver.n = {}) truncate the peaks by \
             up to {:.1e} of their scale (truncation_estimate), above solver.max_error = {}; \
             give neither solver.m nor solver.n and the engine picks modes within the bound",
            summary.harmonics,
            summary.modes_per_harmonic,
            summary.truncation_estimate,
            display_number(summary.error_bound)
        );
    }
}

/// Writes the recorded samples of `outcome` as MCAP.
pub fn write_run_mcap<W: std::io::Write + std::io::Seek>(
    w: W,
    scenario: &Scenario,
    outcome: &RunOutcome,
) -> std::io::Result<()> {
    write_run(
        w,
        &scenario.resolved,
        &outcome.summary,
        &outcome.samples,
        metadata(scenario, outcome),
    )
}

/// Runs `bridgedyn run`.
pub fn run(args: &RunArgs, out: &mut impl Write) -> Result<(), Error> {
    let (outputs, mut mcap, mut summary_file) = open_outputs(args)?;
    let scenario = config::load(&args.config.config, &args.config.overrides)?;
    let outcome = compute(&scenario, args.output.is_some())?;
    let text = serde_json::to_string_pretty(&outcome.summary).expect("the summary serialises");
    if let Some(file) = &mut mcap {
        file.write_with(|w| write_run_mcap(w, &scenario, &outcome))?;
    }
    if let Some(file) = &mut summary_file {
        file.write_with(|w| writeln!(w, "{text}"))?;
    }
    outputs.commit(mcap.into_iter().chain(summary_file))?;
    let write_error = |source| Error::Output {
        what: "standard output".into(),
        source,
    };
    if args.json {
        writeln!(out, "{text}").map_err(write_error)
    } else {
        let origin = args.config.config.display().to_string();
        write_table(&outcome, &origin, out).map_err(write_error)
    }
}

/// The outputs of `bridgedyn run`, checked and opened together: `-o`'s
/// MCAP and `--summary`'s JSON, each when asked for.
fn open_outputs(
    args: &RunArgs,
) -> Result<
    (
        Transaction,
        Option<crate::output::Output>,
        Option<crate::output::Output>,
    ),
    Error,
> {
    let mut outputs = Transaction::new([&args.config.config]);
    let mcap = args
        .output
        .as_deref()
        .map(|path| outputs.add("-o", path))
        .transpose()?;
    let summary = args
        .summary
        .as_deref()
        .map(|path| outputs.add("--summary", path))
        .transpose()?;
    Ok((outputs, mcap, summary))
}

fn metadata(scenario: &Scenario, outcome: &RunOutcome) -> BTreeMap<String, String> {
    let s = &outcome.summary;
    let mut m = BTreeMap::new();
    m.insert("model".into(), s.model.clone());
    m.insert("modes".into(), s.modes.to_string());
    m.insert("integrator".into(), integration(s));
    if let Some(title) = &scenario.title {
        m.insert("title".into(), title.clone());
    }
    let vehicle = s.vehicle.preset.as_deref().unwrap_or("as given");
    m.insert(
        "vehicle".into(),
        format!(
            "{vehicle}: {} DOF ({}), weight {:e}",
            s.vehicle.dofs.len(),
            s.vehicle.dofs.join(", "),
            s.vehicle.weight
        ),
    );
    m.insert("parameters".into(), parameters(scenario, outcome));
    if let Some(x) = s.x_at_contact_lost {
        m.insert("contact_lost_at".into(), x.to_string());
    }
    m
}

/// The case in a line: the paper's parameters (derived for any vehicle
/// from its first frequency and weight), the lane and the model.
fn parameters(scenario: &Scenario, outcome: &RunOutcome) -> String {
    let crossing = &outcome.crossing;
    let plate = &scenario.plate;
    let rho_ab = plate.rho() * plate.span() * plate.width();
    let [alpha, delta1, delta2, delta3] =
        crossing
            .vehicle
            .paper_parameters(plate.span(), crossing.deck.fundamental, rho_ab);
    let number = |v: f64| display_number(significant(v));
    format!(
        "α {} · δ₁ {} · δ₂ {} · δ₃ {} · lane c/b {} · patch e/a {} · {}, {} modes",
        number(alpha),
        number(delta1),
        number(delta2),
        number(delta3),
        display_number(crossing.vehicle.lane),
        display_number(crossing.vehicle.patch),
        outcome.summary.model,
        outcome.summary.modes
    )
}

/// `v` to six significant figures, for a caption.
fn significant(v: f64) -> f64 {
    format!("{v:.5e}").parse().unwrap_or(v)
}

/// The integrator in words.
fn integration(s: &Summary) -> String {
    match (s.step, s.step_s, s.tolerance) {
        (Some(step), Some(seconds), _) => format!(
            "{} step {} of the shortest period ({seconds:.3e} s; {} steps, {} refinements, \
             checked against a companion of {} steps)",
            s.integrator,
            display_number(significant(step)),
            s.steps,
            s.refinements,
            s.companion_steps
        ),
        (_, _, tolerance) => format!(
            "{} at tolerance {:e} ({} steps, checked against {} at a sixteenth of it)",
            s.integrator,
            tolerance.unwrap_or(f64::NAN),
            s.steps,
            s.companion_steps
        ),
    }
}

fn write_table(outcome: &RunOutcome, origin: &str, out: &mut impl Write) -> std::io::Result<()> {
    let s = &outcome.summary;
    writeln!(out, "# {}", s.title.as_deref().unwrap_or(origin))?;
    let name = s.vehicle.preset.as_deref().unwrap_or("as given");
    let resting = match s.unexcited_modes {
        0 => String::new(),
        count => format!("; {count} of them no wheel excites, not integrated"),
    };
    writeln!(
        out,
        "# {} model, {} modes (m = {:?}, n = {}{resting}); vehicle {name}: {} DOF, weight {:.4e}",
        s.model,
        s.modes,
        s.harmonics,
        s.modes_per_harmonic,
        s.vehicle.dofs.len(),
        s.vehicle.weight,
    )?;
    writeln!(out, "# {}", integration(s))?;
    writeln!(
        out,
        "# estimated integration error {:.1e}, modal truncation {:.1e} (relative to each \
         peak's scale, largest over the peaks; solver.max_error = {})",
        s.error_estimate,
        s.truncation_estimate,
        display_number(s.error_bound)
    )?;
    writeln!(out, "# x: the front axle's position over the span")?;
    let f = &s.interaction_force;
    writeln!(
        out,
        "total contact force / weight: max {:.4} at x/a = {:.4}, min {:.4} at x/a = {:.4}",
        f.max, f.x_at_max, f.min, f.x_at_min
    )?;
    match s.x_at_contact_lost {
        Some(x) => writeln!(out, "contact lost (a force below 0) first at x/a = {x:.4}")?,
        None => writeln!(out, "contact kept throughout (every force above 0)")?,
    }
    write_axles(s, out)?;
    write_factors(s, out)?;
    let rows = s.points.iter().map(|p| {
        let w = [p.deflection_min, p.deflection_max, p.static_deflection];
        (p.y, w, [p.moment_min, p.moment_max, p.static_moment])
    });
    write_extremes(out, rows)?;
    writeln!(
        out,
        "# W: deflection, Mx: moment per unit width, in the config's units; static: the \
         quasi-static crossing's extreme"
    )
}

fn write_axles(s: &Summary, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        out,
        "{:>5} {:>11} {:>14} {:>10} {:>8} {:>10} {:>8}",
        "axle", "position", "static_load", "force_max", "x/a", "force_min", "x/a"
    )?;
    for (j, a) in s.axles.iter().enumerate() {
        writeln!(
            out,
            "{j:>5} {:>11.3} {:>14.6e} {:>10.4} {:>8.4} {:>10.4} {:>8.4}",
            a.position, a.static_load, a.force_max, a.x_at_force_max, a.force_min, a.x_at_force_min
        )?;
    }
    Ok(())
}

fn write_factors(s: &Summary, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        out,
        "{:>7} {:>9} {:>8} {:>9} {:>8}",
        "y/b", "AFD max", "x/a", "AFM max", "x/a"
    )?;
    let cell = |v: Option<f64>, width: usize| match v {
        Some(v) => format!("{v:>width$.4}"),
        None => format!("{:>width$}", "null"),
    };
    for p in &s.points {
        writeln!(
            out,
            "{:>7.3} {} {} {} {}",
            p.y,
            cell(p.afd_max, 9),
            cell(p.x_at_afd_max, 8),
            cell(p.afm_max, 9),
            cell(p.x_at_afm_max, 8)
        )?;
    }
    Ok(())
}

/// The table of each point's deflection and moment extremes beside the
/// static ones: rows `(y/b, [W min, W max, W static], [Mx min, Mx max,
/// Mx static])`.
pub(crate) fn write_extremes(
    out: &mut impl Write,
    rows: impl Iterator<Item = (f64, [f64; 3], [f64; 3])>,
) -> std::io::Result<()> {
    writeln!(
        out,
        "{:>7} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "y/b", "W min", "W max", "W static", "Mx min", "Mx max", "Mx static"
    )?;
    for (y, [w0, w1, w2], [m0, m1, m2]) in rows {
        writeln!(
            out,
            "{y:>7.3} {w0:>11.4e} {w1:>11.4e} {w2:>11.4e} {m0:>11.4e} {m1:>11.4e} {m2:>11.4e}"
        )?;
    }
    Ok(())
}
