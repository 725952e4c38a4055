//! Choosing the modes when the user has not: with neither `solver.m` nor
//! `solver.n` given, the engine starts from the paper's set (the first
//! harmonic's five modes; the beam's first five) and grows it until the
//! truncation estimate ([`super::truncation`]) is within half of
//! `solver.max_error`, and the run's two estimates together are within it,
//!
//! `ε_modes <= max_error/2`,  `ε_step + ε_modes <= max_error`,
//!
//! the integration estimate ([`super::estimate`]) and the truncation
//! estimate on the same scales, so that a finer step and more modes
//! together move no peak further than the bound. A run whose modes are
//! enough but whose `ε_step` exceeds what they leave is rerun with the step
//! refined into the rest; a user's `solver.step` or `solver.tolerance` is
//! honoured instead, its `ε_step` judged against the bound alone.
//!
//! Each round runs the crossing, ranks the probed modes by their
//! importance (the largest share of a scale each moves on its own), and
//! retains all but the least important, whose importances together stay
//! below the target (half the bound) over the estimate's [`SAFETY`] factor,
//! and over how many times the probed change exceeds the importances' sum
//! where the coupled pass amplifies it: to first order the next round's
//! estimate is that factor times what is left out, plus the modes beyond
//! the probe. (Half that budget took 39% more CPU over 40 road seeds of the
//! shipped tractor on class B; half again as much stopped 3 of them within
//! 5 runs.) A mode whose patch straddles one of its nodal lines
//! under a sprung wheel cannot be retained ([`super::crossing`]'s
//! reciprocity), nor can more modes than [`MAX_MODES`]; growth stops after
//! [`MAX_ROUNDS`] runs.

use super::crossing::Crossing;
use super::plan::round_up;
use super::run::CrossingRun;
use super::truncation::{SAFETY, probe_modes};
use crate::Error;
use crate::bridge::ModeId;
use crate::config::{Integration, Scenario};
use std::sync::Arc;

/// The most runs choosing the modes: the sixth took the last 2 of 200 road
/// seeds of the shipped tractor on class B within the bound (about 54 s
/// each), and each run costs some 3 times the one before.
pub const MAX_ROUNDS: usize = 6;
/// The most modes the engine retains by itself.
pub const MAX_MODES: usize = 400;
/// Opposite signs of a mode's patch average and lane value below this share
/// of the largest product are rounding (as the crossing's own guard).
const RECIPROCITY_ROUNDING: f64 = 1e-9;

/// A run that did not hold its modes, reported before the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Round {
    /// Which run it was, from 1.
    pub run: usize,
    /// Its modes.
    pub modes: usize,
    /// Its truncation estimate.
    pub truncation: f64,
    /// Its integration estimate.
    pub integration: f64,
    /// The truncation estimate's target, `max_error/2`.
    pub target: f64,
}

/// Runs `crossing`, growing its modes when the scenario leaves them to the
/// engine, recording at most `record` samples of the final run.
pub fn run(
    crossing: Crossing,
    scenario: &Scenario,
    record: Option<usize>,
) -> Result<(Crossing, CrossingRun), Error> {
    run_reporting(crossing, scenario, record, &mut |_| {})
}

/// [`run`], calling `report` after each run whose modes are grown.
pub fn run_reporting(
    mut crossing: Crossing,
    scenario: &Scenario,
    record: Option<usize>,
    report: &mut dyn FnMut(&Round),
) -> Result<(Crossing, CrossingRun), Error> {
    let max_error = scenario.solver.max_error;
    let target = 0.5 * max_error;
    for round in 0.. {
        let mut run = crossing.run(record, max_error)?;
        if scenario.solver.modes_given {
            return Ok((crossing, run));
        }
        // A user's step or tolerance is honoured, its estimate judged
        // against the bound alone; the engine's own is refined into the rest.
        let engine_steps = matches!(crossing.plan.integration, Integration::Auto);
        if engine_steps && run.truncation <= target && !within(&run, max_error) {
            run = refined_into(&crossing, &run, record, max_error)?;
        }
        if run.truncation <= target && (within(&run, max_error) || !engine_steps) {
            return Ok((crossing, run));
        }
        let stopped = |reason: String| Error::ModesStopped {
            estimate: run.truncation,
            integration: run.estimate.relative,
            bound: max_error,
            rounds: round + 1,
            modes: crossing.deck.retained_ids().len(),
            reason,
            advice: advice(&crossing, &run),
        };
        if round + 1 >= MAX_ROUNDS {
            return Err(stopped(format!("the limit of {MAX_ROUNDS} runs")));
        }
        let ids = grow(&crossing, &run, target).map_err(stopped)?;
        report(&Round {
            run: round + 1,
            modes: crossing.deck.retained_ids().len(),
            truncation: run.truncation,
            integration: run.estimate.relative,
            target,
        });
        crossing = crossing.with_modes(scenario, &ids)?;
    }
    unreachable!("the loop returns")
}

/// Whether `run`'s integration and truncation estimates together are within
/// `max_error`.
fn within(run: &CrossingRun, max_error: f64) -> bool {
    run.estimate.relative + run.truncation <= max_error
}

/// `run` rerun with its step refined until its integration estimate fits
/// in what its truncation estimate leaves of `max_error` (at least half of
/// it); a cost limit is reported against the whole bound. The refined run's
/// own truncation estimate may differ a little: the caller judges it again,
/// and grows the modes if it no longer holds.
fn refined_into(
    crossing: &Crossing,
    run: &CrossingRun,
    record: Option<usize>,
    max_error: f64,
) -> Result<CrossingRun, Error> {
    crossing
        .refined_from(run, record, max_error - run.truncation)
        .map_err(|e| match e {
            Error::RefinementStopped {
                what,
                estimate,
                refinements,
                step,
                seconds,
                limit,
                ..
            } => Error::RefinementStopped {
                advice: format!(
                    "raise the bound, --set solver.max_error={}",
                    round_up((estimate + run.truncation).min(1.0))
                ),
                what,
                estimate: estimate + run.truncation,
                bound: max_error,
                refinements,
                step,
                seconds,
                limit: format!(
                    "{limit} (its estimate here includes the modal truncation estimate {:.1e})",
                    run.truncation
                ),
            },
            other => other,
        })
}

/// The ways on from a run whose estimates stopped above the bound: a bound
/// these modes meet, or the modes chosen by hand, as the grown
/// set's harmonics and modes per harmonic suggest (a rectangular set may
/// hold a mode the coupling refuses, so it is no exact `--set`).
fn advice(crossing: &Crossing, run: &CrossingRun) -> String {
    let ids = crossing.deck.retained_ids();
    let mut harmonics: Vec<u32> = ids.iter().map(|id| id.0).collect();
    harmonics.sort_unstable();
    harmonics.dedup();
    let per_harmonic = ids.iter().map(|id| id.1).max().unwrap_or(1);
    let list: Vec<String> = harmonics.iter().map(|m| m.to_string()).collect();
    // Twice the truncation estimate, so that at these modes the step can be
    // refined into the rest of the bound.
    let bound = (run.estimate.relative + run.truncation).max(2.0 * run.truncation);
    format!(
        "--set solver.max_error={} would accept these modes; or choose the modes yourself with \
         solver.m and solver.n (these are of the harmonics [{}], up to {per_harmonic} each), and \
         a truncation estimate above solver.max_error is then only warned of",
        round_up(bound.min(1.0)),
        list.join(", ")
    )
}

/// The grown set of modes, or why there is none.
///
/// The probe's importances are each mode's first-order move on its own,
/// before the vehicle answers it. Where the estimate exceeds their sum, the
/// coupled pass has amplified them (a wheel's hop near resonance: the
/// tractor on the beam with 11 modes, road seed 15, moved its axle forces
/// 20 times the sum), and the modes left out stay within the budget so
/// amplified.
fn grow(crossing: &Crossing, run: &CrossingRun, target: f64) -> Result<Vec<ModeId>, String> {
    let probe = &crossing.deck.probe;
    let mut ranked: Vec<(usize, f64)> = run.probe_importance.iter().copied().enumerate().collect();
    ranked.sort_by(|a, b| a.1.total_cmp(&b.1));
    let budget = target / (SAFETY * amplification(run));
    let (mut left_out, mut added, mut refused) = (0.0, Vec::new(), 0);
    for (j, importance) in ranked {
        if left_out + importance <= budget {
            left_out += importance;
        } else if reciprocal(crossing, j) {
            added.push(probe.ids[j]);
        } else {
            refused += 1;
        }
    }
    if added.is_empty() {
        return Err(if refused > 0 {
            "the modes that matter have a nodal line under a sprung wheel's patch, so the \
             paper's coupling cannot retain them"
                .to_string()
        } else {
            "no probed mode moves a peak on its own".to_string()
        });
    }
    let mut ids = crossing.deck.retained_ids();
    ids.extend(added);
    if ids.len() > MAX_MODES {
        return Err(format!(
            "{} modes, above the {MAX_MODES} the engine retains by itself",
            ids.len()
        ));
    }
    Ok(ids)
}

/// How many times the probed change exceeds the sum of the probed modes'
/// own moves (at least 1).
fn amplification(run: &CrossingRun) -> f64 {
    let explained: f64 = run.probe_importance.iter().sum();
    let change = run.truncation / SAFETY;
    if explained > 0.0 && change > explained {
        change / explained
    } else {
        1.0
    }
}

/// Whether probed mode `j` loads and reads every sprung wheel's lane with
/// one sign.
fn reciprocal(crossing: &Crossing, j: usize) -> bool {
    let (modes, probe) = (&crossing.deck.modes, &crossing.deck.probe);
    crossing
        .system
        .wheels
        .iter()
        .zip(&crossing.lane_of_wheel)
        .filter(|(w, _)| w.stiffness > 0.0)
        .all(|(_, &lane)| {
            let weight =
                |m: &crate::bridge::LaneModes, i: usize| m.load[lane][i] * m.shape[lane][i];
            let largest = (0..modes.len())
                .map(|i| weight(modes, i).abs())
                .fold(weight(probe, j).abs(), f64::max);
            weight(probe, j) >= -RECIPROCITY_ROUNDING * largest
        })
}

impl Crossing {
    /// This crossing (its vehicle, road and settings) on the modes `ids`.
    pub fn with_modes(&self, scenario: &Scenario, ids: &[ModeId]) -> Result<Self, Error> {
        let probe = probe_modes(scenario, ids);
        let deck = self
            .deck
            .with_modes(scenario, self.vehicle.patch, ids, &probe)?;
        Crossing::new(
            Arc::new(deck),
            scenario,
            self.vehicle.clone(),
            self.system.surface.clone(),
        )
    }
}
