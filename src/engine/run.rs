//! A crossing run: the reported pass and its companion, refined until every
//! estimate is within `solver.max_error` when the user left the
//! discretisation to the engine ([`super::plan`]), or held to the user's
//! `solver.step` or `solver.tolerance` as given.

use super::crossing::{Crossing, PassPeaks};
use super::estimate::Estimate;
use super::peaks::Maximum;
use super::plan::{CostLimit, Pass, Scheme, round_down, round_up};
use super::record::VehicleSample;
use super::truncation::{Probe, ProbeScales};
use crate::Error;
use crate::config::{Contact, Integration, display_number};
use std::sync::Arc;

/// How the reported pass was integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discretisation {
    /// Its scheme.
    pub scheme: Scheme,
    /// Its fixed step, s; `None` for the adaptive pair.
    pub step: Option<f64>,
    /// The same as a fraction of the shortest period.
    pub step_fraction: Option<f64>,
    /// `solver.tolerance` of the adaptive pair.
    pub tolerance: Option<f64>,
    /// How many times the engine halved the step.
    pub refinements: usize,
}

/// A finished run: the reported pass's peaks and their estimates.
#[derive(Debug, Clone)]
pub struct CrossingRun {
    /// The reported pass's maxima, in the crossing's layout order.
    pub maxima: Vec<Maximum>,
    /// Their estimates and scales, and the flights'.
    pub estimate: Estimate,
    /// Accepted steps of the reported pass and of its companion.
    pub steps: (usize, usize),
    /// When a wheel's linear contact force first went below zero.
    pub contact_lost: Option<f64>,
    /// The reported pass's recorded time histories.
    pub samples: Vec<VehicleSample>,
    /// How it was integrated.
    pub discretisation: Discretisation,
    /// The largest change of a peak over its scale with more modes
    /// ([`super::truncation`]); 0 where the probe adds none.
    pub truncation: f64,
    /// Each probed mode's importance, in the order of the deck's probe.
    pub probe_importance: Vec<f64>,
}

impl Crossing {
    /// Runs the crossing, recording at most `record` samples of it, held to
    /// `max_error` ([module docs](self)).
    pub fn run(&self, record: Option<usize>, max_error: f64) -> Result<CrossingRun, Error> {
        match self.plan.integration {
            Integration::Adaptive { tolerance } => self.run_adaptive(tolerance, record, max_error),
            Integration::Fixed { .. } | Integration::Auto => self.run_fixed(record, max_error),
        }
    }

    /// At the user's tolerance.
    fn run_adaptive(
        &self,
        tolerance: f64,
        record: Option<usize>,
        max_error: f64,
    ) -> Result<CrossingRun, Error> {
        let atol = tolerance * self.largest_statics.0;
        let (run, companion) = self.plan.adaptive(tolerance, atol);
        self.plan
            .cost_of(self.plan.adaptive_cap())
            .map_err(|limit| self.refused("solver.tolerance", display_number(tolerance), limit))?;
        let pass = run;
        let (run, companion) = (self.pass(run, record)?, self.pass(companion, None)?);
        let discretisation = Discretisation {
            scheme: run_scheme(&self.plan),
            step: None,
            step_fraction: None,
            tolerance: Some(tolerance),
            refinements: 0,
        };
        let estimate = Estimate::new(self, &run, &companion, tolerance);
        let truncation = if estimate.holds(max_error) {
            self.truncation(&run, pass, &estimate.scales)?
        } else {
            (0.0, Vec::new())
        };
        let mut outcome = self.outcome(run, companion, estimate, discretisation);
        (outcome.truncation, outcome.probe_importance) = truncation;
        if !outcome.estimate.holds(max_error) {
            let tighter = tolerance * (max_error / outcome.estimate.relative).min(0.1);
            return Err(self.inaccurate(
                &outcome,
                max_error,
                format!(
                    "lower solver.tolerance (now {}), e.g. --set solver.tolerance={}",
                    display_number(tolerance),
                    round_down(tighter.max(1e-14))
                ),
            ));
        }
        Ok(outcome)
    }

    /// At a fixed step: the user's, or the engine's, refined by halving.
    fn run_fixed(&self, record: Option<usize>, max_error: f64) -> Result<CrossingRun, Error> {
        self.run_fixed_from(record, max_error, (self.plan.first_step()?, 0))
    }

    /// [`Self::run`] held to a tighter `max_error` than `earlier`, a run of
    /// this crossing at the engine's own step: its refinement resumes from
    /// `earlier`'s step, as the steps before it failed the looser bound
    /// already.
    pub fn refined_from(
        &self,
        earlier: &CrossingRun,
        record: Option<usize>,
        max_error: f64,
    ) -> Result<CrossingRun, Error> {
        let at = &earlier.discretisation;
        match (self.plan.integration, at.step) {
            (Integration::Auto, Some(step)) => {
                self.run_fixed_from(record, max_error, (step, at.refinements))
            }
            _ => self.run(record, max_error),
        }
    }

    /// [`Self::run_fixed`] from `step`, reached after `refinements` halvings.
    fn run_fixed_from(
        &self,
        record: Option<usize>,
        max_error: f64,
        (mut step, mut refinements): (f64, usize),
    ) -> Result<CrossingRun, Error> {
        let given = matches!(self.plan.integration, Integration::Fixed { .. });
        if let Err(limit) = self.plan.cost_of(step) {
            let (key, value) = match self.plan.integration {
                Integration::Fixed { step } => ("solver.step", display_number(step)),
                _ => (
                    "the engine's first step",
                    round_down(self.plan.fraction(step)),
                ),
            };
            return Err(self.refused(key, value, limit));
        }
        let mut run = self.pass(self.plan.fixed(step), record)?;
        let mut companion = self.pass(self.plan.companion(step), None)?;
        loop {
            let estimate = Estimate::new(self, &run, &companion, self.plan.resolution());
            let holds = estimate.holds(max_error);
            let next = self.plan.cost_of(0.5 * step);
            if holds || given || next.is_err() {
                let discretisation = Discretisation {
                    scheme: self.plan.fixed(step).scheme,
                    step: Some(step),
                    step_fraction: Some(self.plan.fraction(step)),
                    tolerance: None,
                    refinements,
                };
                let truncation = if holds {
                    self.truncation(&run, self.plan.fixed(step), &estimate.scales)?
                } else {
                    (0.0, Vec::new())
                };
                let mut outcome = self.outcome(run, companion, estimate, discretisation);
                (outcome.truncation, outcome.probe_importance) = truncation;
                return match next {
                    _ if holds => Ok(outcome),
                    _ if given => Err(self.too_coarse(&outcome, max_error, step)),
                    Err(limit) => Err(self.limit_reached(&outcome, max_error, step, limit)),
                    Ok(()) => unreachable!("refined unless held, given or at a limit"),
                };
            }
            step *= 0.5;
            refinements += 1;
            // A companion at half the step is the next run; a sixth-order
            // one at the same step is not.
            run = match self.plan.companion(2.0 * step).step() {
                Some(h) if h == step && record.is_none() => companion,
                _ => self.pass(self.plan.fixed(step), record)?,
            };
            companion = self.pass(self.plan.companion(step), None)?;
        }
    }

    /// One RKN4 pass at `step` (a fraction of the shortest period) with no
    /// companion and no truncation probe, its peaks as a run's: a fine
    /// reference for checking estimates, whose own estimates here are only
    /// the static lines' bounds and the resolution floor.
    pub fn single_pass(&self, step: f64) -> Result<CrossingRun, Error> {
        let h = step * self.plan.shortest_period;
        let pass = self.pass(self.plan.rkn4(h), None)?;
        let estimate = Estimate::new(self, &pass, &pass, 0.0);
        let discretisation = Discretisation {
            scheme: Scheme::Rkn4,
            step: Some(h),
            step_fraction: Some(step),
            tolerance: None,
            refinements: 0,
        };
        Ok(self.outcome(pass.clone(), pass, estimate, discretisation))
    }

    /// The run of `run` against `companion`.
    fn outcome(
        &self,
        run: PassPeaks,
        companion: PassPeaks,
        estimate: Estimate,
        discretisation: Discretisation,
    ) -> CrossingRun {
        CrossingRun {
            estimate,
            steps: (run.steps, companion.steps),
            contact_lost: run.contact_lost,
            maxima: run.maxima,
            samples: run.samples,
            discretisation,
            truncation: 0.0,
            probe_importance: Vec::new(),
        }
    }

    /// The truncation estimate of the reported pass `run`, integrated by
    /// `pass`, on the peaks' `scales` ([`super::truncation`]).
    fn truncation(
        &self,
        run: &PassPeaks,
        pass: Pass,
        scales: &[f64],
    ) -> Result<(f64, Vec<f64>), Error> {
        if self.deck.probe.is_empty() {
            return Ok((0.0, Vec::new()));
        }
        let layout = self.layout();
        let judged = ProbeScales {
            points: (0..layout.points)
                .map(|i| {
                    let k = layout.point(i);
                    (
                        scales[k].min(scales[k + 1]),
                        scales[k + 2].min(scales[k + 3]),
                    )
                })
                .collect(),
            wheels: self
                .system
                .wheels
                .iter()
                .map(|w| self.axle_loads[w.axle])
                .collect(),
        };
        let modes = (&self.deck.probe, &self.probe_damping[..]);
        let probe = Arc::new(Probe::new(self, modes, &run.history, &judged));
        let importance = probe.importance.clone();
        let changes = match self.contact {
            Contact::Linear => self.perturbed_changes(run, pass, probe)?,
            Contact::Unilateral => self.shifted_changes(run, pass, probe)?,
        };
        let largest = changes
            .iter()
            .zip(scales)
            .map(|(change, scale)| change / scale)
            .filter(|r| r.is_finite())
            .fold(0.0, f64::max);
        Ok((super::truncation::SAFETY * largest, importance))
    }

    /// Each peak's change with the probed modes, by linearity: the run's
    /// own samples plus the perturbation the modes cause, the deck under
    /// the wheels shifted by `d_w` with no static load and no road,
    /// integrated at twice the run's step (it need only be accurate to a
    /// share of itself), plus their direct part at the points.
    fn perturbed_changes(
        &self,
        run: &PassPeaks,
        pass: Pass,
        probe: Arc<Probe>,
    ) -> Result<Vec<f64>, Error> {
        let mut perturbed = self.clone();
        perturbed.system.perturbed_by(probe.clone());
        let coarse = match pass.step() {
            Some(h) => self.plan.fixed(2.0 * h),
            None => pass,
        };
        let history = perturbed.pass_refined(coarse, None, false)?.history;
        let layout = self.layout();
        let count = layout.count();
        let (mut before, mut after) = (
            vec![f64::NEG_INFINITY; count],
            vec![f64::NEG_INFINITY; count],
        );
        let mut cursor = 0;
        let mut delta = vec![0.0; count];
        for (s, &t) in run.history.t.iter().enumerate() {
            // The perturbation between its own samples, linear in time.
            while cursor + 1 < history.t.len() && history.t[cursor + 1] <= t {
                cursor += 1;
            }
            let next = (cursor + 1).min(history.t.len() - 1);
            let (ta, tb) = (history.t[cursor], history.t[next]);
            let u = if tb > ta {
                ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            for (k, d) in delta.iter_mut().enumerate() {
                let (a, b) = (
                    history.values[cursor * count + k],
                    history.values[next * count + k],
                );
                *d = a + u * (b - a);
            }
            for i in 0..layout.points {
                let (w, m) = probe.direct_at(i, t);
                let k = layout.point(i);
                for (offset, value) in [w, -w, m, -m].into_iter().enumerate() {
                    delta[k + offset] += value;
                }
            }
            for k in 0..count {
                let value = run.history.values[s * count + k];
                if value.is_nan() {
                    continue;
                }
                before[k] = before[k].max(value);
                if delta[k].is_finite() {
                    after[k] = after[k].max(value + delta[k]);
                }
            }
        }
        Ok(before
            .iter()
            .zip(&after)
            .map(|(b, a)| {
                if b.is_finite() && a.is_finite() {
                    (a - b).abs()
                } else {
                    0.0
                }
            })
            .collect())
    }

    /// Each peak's change with the probed modes, from the crossing rerun at
    /// the run's step with the deck shifted by `d_w` and the points by the
    /// modes' direct part (unilateral contact, where flights make the
    /// response to the shift nonlinear).
    fn shifted_changes(
        &self,
        run: &PassPeaks,
        pass: Pass,
        probe: Arc<Probe>,
    ) -> Result<Vec<f64>, Error> {
        let mut richer = self.clone();
        richer.system.shift = Some(probe.clone());
        richer.probe = Some(probe);
        let shifted = richer.pass(pass, None)?;
        Ok(run
            .maxima
            .iter()
            .zip(&shifted.maxima)
            .map(|(a, b)| {
                if a.value.is_finite() && b.value.is_finite() {
                    (a.value - b.value).abs()
                } else {
                    0.0
                }
            })
            .collect())
    }

    /// The user's fixed step is too coarse for `max_error`.
    fn too_coarse(&self, outcome: &CrossingRun, max_error: f64, step: f64) -> Error {
        let Integration::Fixed { step: given } = self.plan.integration else {
            unreachable!("only a given step is too coarse");
        };
        if let Some(differ) = outcome.estimate.flights_differ {
            return self.flights_differ(differ);
        }
        let taken = self.plan.fraction(step);
        let factor = 0.8 * (max_error / outcome.estimate.relative).powf(0.25);
        let now = if taken < given {
            format!(
                "now {}, of which {} was taken",
                display_number(given),
                round_down(taken)
            )
        } else {
            format!("now {}", display_number(given))
        };
        self.inaccurate(
            outcome,
            max_error,
            format!(
                "lower solver.step ({now}), e.g. --set solver.step={}, or give neither \
                 solver.step nor solver.tolerance and the engine refines the step itself",
                round_down(taken * factor.clamp(1e-6, 0.5))
            ),
        )
    }

    /// The engine's refinement stopped at a cost limit.
    fn limit_reached(
        &self,
        outcome: &CrossingRun,
        max_error: f64,
        step: f64,
        limit: CostLimit,
    ) -> Error {
        let estimate = outcome.estimate.relative;
        let raise = if estimate.is_finite() {
            format!(
                "raise the bound, --set solver.max_error={}",
                round_up(estimate)
            )
        } else {
            "the flights of a wheel were not resolved".to_string()
        };
        Error::RefinementStopped {
            what: outcome.estimate.worst.clone(),
            estimate,
            bound: max_error,
            refinements: outcome.discretisation.refinements,
            step: round_down(self.plan.fraction(step)),
            seconds: step,
            limit: limit.to_string(),
            advice: format!(
                "{raise}, retain fewer modes (--set solver.n=...), or start the vehicle closer \
                 to the bridge"
            ),
        }
    }

    fn inaccurate(&self, outcome: &CrossingRun, max_error: f64, advice: String) -> Error {
        if let Some(differ) = outcome.estimate.flights_differ {
            return self.flights_differ(differ);
        }
        Error::Inaccurate {
            what: outcome.estimate.worst.clone(),
            estimate: outcome.estimate.relative,
            bound: max_error,
            advice,
        }
    }

    fn flights_differ(&self, (w, run, companion): (usize, usize, usize)) -> Error {
        let wheel = &self.system.wheels[w];
        Error::FlightsDiffer {
            axle: wheel.axle,
            wheel: super::side_name(wheel.side),
            run,
            companion,
        }
    }

    /// A run the cost limits refuse before it starts.
    fn refused(&self, key: &str, value: String, limit: CostLimit) -> Error {
        Error::Usage(format!(
            "{key} = {value}: the crossing ({} s from vehicle.start = {} at speed {}) and its \
             error estimate would take {limit}: raise vehicle.speed (load.speed_parameter for \
             a [load]), start closer to the bridge (vehicle.start), retain fewer modes \
             (solver.n, solver.m), or raise solver.step",
            display_number(self.plan.end_time),
            display_number(self.system.start),
            display_number(self.system.speed),
        ))
    }
}

/// The scheme of an adaptive plan's run.
fn run_scheme(plan: &super::plan::Plan) -> Scheme {
    if plan.damped {
        Scheme::Dopri54
    } else {
        Scheme::Rkn64
    }
}
