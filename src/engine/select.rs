//! Choosing the modes when the user has not: with neither `solver.m` nor
//! `solver.n` given, the engine starts from the paper's set (the first
//! harmonic's five modes; the beam's first five) and grows it until the
//! truncation estimate ([`super::truncation`]) is within half of
//! `solver.max_error`.
//!
//! Each round runs the crossing, ranks the probed modes by their
//! importance (the largest share of a scale each moves on its own), and
//! retains all but the least important, whose importances together stay
//! below a quarter of the bound: the rest of the estimate's budget is for
//! the modes beyond the probe and the first-order coupling. A mode whose
//! patch straddles one of its nodal lines under a sprung wheel cannot be
//! retained ([`super::crossing`]'s reciprocity), nor can more modes than
//! [`MAX_MODES`]; growth stops after [`MAX_ROUNDS`] rounds.

use super::crossing::Crossing;
use super::run::CrossingRun;
use super::truncation::probe_modes;
use crate::Error;
use crate::bridge::ModeId;
use crate::config::Scenario;
use std::sync::Arc;

/// The most rounds of growing the modes.
pub const MAX_ROUNDS: usize = 5;
/// The most modes the engine retains by itself.
pub const MAX_MODES: usize = 400;
/// Opposite signs of a mode's patch average and lane value below this share
/// of the largest product are rounding (as the crossing's own guard).
const RECIPROCITY_ROUNDING: f64 = 1e-9;

/// Runs `crossing`, growing its modes when the scenario leaves them to the
/// engine, recording at most `record` samples of the final run.
pub fn run(
    mut crossing: Crossing,
    scenario: &Scenario,
    record: Option<usize>,
) -> Result<(Crossing, CrossingRun), Error> {
    let max_error = scenario.solver.max_error;
    let target = 0.5 * max_error;
    for round in 0.. {
        let run = crossing.run(record, max_error)?;
        if scenario.solver.modes_given || run.truncation <= target {
            return Ok((crossing, run));
        }
        let stopped = |reason: String| Error::ModesStopped {
            estimate: run.truncation,
            bound: target,
            rounds: round,
            modes: crossing.deck.retained_ids().len(),
            reason,
        };
        if round + 1 >= MAX_ROUNDS {
            return Err(stopped(format!("{MAX_ROUNDS} rounds of growing the modes")));
        }
        let ids = grow(&crossing, &run, target).map_err(stopped)?;
        crossing = crossing.with_modes(scenario, &ids)?;
    }
    unreachable!("the loop returns")
}

/// The grown set of modes, or why there is none.
fn grow(crossing: &Crossing, run: &CrossingRun, target: f64) -> Result<Vec<ModeId>, String> {
    let probe = &crossing.deck.probe;
    let mut ranked: Vec<(usize, f64)> = run.probe_importance.iter().copied().enumerate().collect();
    ranked.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (mut left_out, mut added) = (0.0, Vec::new());
    for (j, importance) in ranked {
        if left_out + importance <= 0.5 * target {
            left_out += importance;
        } else if reciprocal(crossing, j) {
            added.push(probe.ids[j]);
        }
    }
    if added.is_empty() {
        return Err(
            "the modes that matter have a nodal line under a sprung wheel's patch, so the \
             paper's coupling cannot retain them"
                .to_string(),
        );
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
