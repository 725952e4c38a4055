//! The JSON summary of a crossing: the one contract scripts, CI gates, the
//! sweep's rows and the MCAP's `/summary` rely on, for the paper's `[load]`
//! and a `[vehicle]` alike.
//!
//! `{"interaction_force": {"max", "min", "x_at_max", "x_at_min", "max_error",
//! "min_error"}, "points": [{"y", "afd_max", "afm_max", "x_at_afd_max", ...}],
//! "axles": [...], "error_estimate", "truncation_estimate", "step", ...}`,
//! where `x` is the front axle's position over `a` (for the paper's load,
//! the load's), `y` is `y/b` at midspan, and forces are over the weight (an
//! axle's over its static load): `R/(Mg)` for the paper's load. Beside each
//! amplification factor stand the dynamic extremes and the static extreme
//! it divides, in the config's units, and every peak's estimated error
//! (`*_error`, same units). An AF whose static extreme is negligible is
//! `null`.

use crate::engine::{Crossing, CrossingRun, Maximum, NEGLIGIBLE_STATIC, side_name};
use serde::{Deserialize, Serialize};

/// Peaks of the interaction force: the total of the wheel forces over the
/// weight, `R/(Mg)` for the paper's load.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceSummary {
    /// Largest.
    pub max: f64,
    /// Smallest.
    pub min: f64,
    /// The front axle's position over `a` at the largest.
    pub x_at_max: f64,
    /// At the smallest.
    pub x_at_min: f64,
    /// Estimated error of `max`.
    pub max_error: f64,
    /// Estimated error of `min`.
    pub min_error: f64,
}

/// Peaks of one midspan output point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointSummary {
    /// `y/b`.
    pub y: f64,
    /// Largest deflection amplification factor (`null`: negligible static
    /// extreme).
    pub afd_max: Option<f64>,
    /// Largest moment amplification factor.
    pub afm_max: Option<f64>,
    /// Where the extreme `afd_max` divides is: the largest deflection, or
    /// the smallest where the static extreme is negative.
    pub x_at_afd_max: Option<f64>,
    /// Likewise for `afm_max`.
    pub x_at_afm_max: Option<f64>,
    /// The static extreme as a coefficient under the weight, `S_D D_x/(W a²)`.
    pub static_delta_d: f64,
    /// `S_M / W`.
    pub static_delta_m: f64,
    /// The quasi-static crossing's signed extreme deflection `S_D`.
    pub static_deflection: f64,
    /// Its signed extreme moment `S_M` (per unit width).
    pub static_moment: f64,
    /// Largest dynamic deflection `W`.
    pub deflection_max: f64,
    /// Smallest dynamic deflection.
    pub deflection_min: f64,
    /// Largest dynamic moment `M_x`.
    pub moment_max: f64,
    /// Smallest dynamic moment.
    pub moment_min: f64,
    /// Where `deflection_max` is.
    pub x_at_deflection_max: f64,
    /// Where `deflection_min` is.
    pub x_at_deflection_min: f64,
    /// Where `moment_max` is.
    pub x_at_moment_max: f64,
    /// Where `moment_min` is.
    pub x_at_moment_min: f64,
    /// Estimated error of `afd_max`.
    pub afd_max_error: Option<f64>,
    /// Estimated error of `afm_max`.
    pub afm_max_error: Option<f64>,
    /// Estimated error of `deflection_max`.
    pub deflection_max_error: f64,
    /// Estimated error of `deflection_min`.
    pub deflection_min_error: f64,
    /// Estimated error of `moment_max`.
    pub moment_max_error: f64,
    /// Estimated error of `moment_min`.
    pub moment_min_error: f64,
}

/// The vehicle as run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleInfo {
    /// `vehicle.preset`, if any.
    pub preset: Option<String>,
    /// Its weight, in the config's force units.
    pub weight: f64,
    /// The degrees of freedom (none for a moving constant force).
    pub dofs: Vec<String>,
    /// Undamped, on a rigid road, ascending.
    pub frequencies_hz: Vec<f64>,
}

/// One axle's forces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxleSummary {
    /// Distance behind the front axle.
    pub position: f64,
    /// Its static load.
    pub static_load: f64,
    /// Largest force over the static load, on the deck.
    pub force_max: f64,
    /// Smallest.
    pub force_min: f64,
    /// Where (the front axle's position over `a`).
    pub x_at_force_max: f64,
    /// Where.
    pub x_at_force_min: f64,
    /// Error estimates.
    pub force_max_error: f64,
    /// Error estimates.
    pub force_min_error: f64,
    /// Its wheels' flights over the whole run, approach included (none
    /// under `solver.contact = "linear"`).
    pub flights: Vec<FlightSummary>,
}

/// One flight of one wheel: where the front axle is (over `a`) when the
/// wheel lifts off and lands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightSummary {
    /// The front axle's position over `a` at lift-off.
    pub x_start: f64,
    /// At landing; null when the wheel is still off the ground at the
    /// run's end.
    pub x_end: Option<f64>,
    /// The largest gap between the tyre and the ground, m, at the samples.
    pub max_gap: f64,
    /// The wheel: `"left"` (`+y`), `"right"` or `"centre"`.
    pub wheel: String,
    /// The error estimate of `x_start` and `x_end`, over `a`: three times
    /// their difference from the companion's.
    pub x_error: f64,
}

/// The summary of one crossing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// `title`.
    pub title: Option<String>,
    /// `"plate"` or `"beam"`.
    pub model: String,
    /// Retained modes.
    pub modes: usize,
    /// Of them, those no wheel excites (a zero patch average on every
    /// wheel's lane, as antisymmetric modes under a load on the centre
    /// line): at rest throughout, so not integrated.
    #[serde(default)]
    pub unexcited_modes: usize,
    /// The harmonics along the span they belong to.
    pub harmonics: Vec<u32>,
    /// The most modes retained of one harmonic.
    pub modes_per_harmonic: u32,
    /// The integrator of the reported run.
    pub integrator: String,
    /// Its fixed step as a fraction of the shortest period, as `solver.step`
    /// is given; null for the adaptive pair.
    pub step: Option<f64>,
    /// The same step in the config's time unit.
    pub step_s: Option<f64>,
    /// `solver.tolerance` of the adaptive pair; null at a fixed step.
    pub tolerance: Option<f64>,
    /// How many times the engine halved the step to meet `solver.max_error`.
    pub refinements: usize,
    /// Accepted steps of the reported run.
    pub steps: usize,
    /// Accepted steps of its companion (RKN6(4)6FM at the same step, RKN4
    /// at half of it when something is damped, or the adaptive pair at a
    /// sixteenth of the tolerance).
    pub companion_steps: usize,
    /// The largest estimated integration error of any peak over its scale
    /// (`docs/model.md` §8).
    pub error_estimate: f64,
    /// `solver.max_error`: the bound `error_estimate` was held to.
    pub error_bound: f64,
    /// The largest estimated change of any peak over its scale from the
    /// retained modes to a richer set (`docs/model.md` §8.3).
    pub truncation_estimate: f64,
    /// The total contact force over the weight.
    pub interaction_force: ForceSummary,
    /// Per output point.
    pub points: Vec<PointSummary>,
    /// Each axle's forces over its static load while on the deck; for the
    /// paper's load its one axle, `R/(Mg)`.
    pub axles: Vec<AxleSummary>,
    /// The vehicle.
    pub vehicle: VehicleInfo,
    /// `solver.contact`: `"linear"` or `"unilateral"`.
    pub contact: String,
    /// Whether a wheel's linear contact force went below 0.
    pub contact_lost: bool,
    /// The front axle's position over `a` where first.
    pub x_at_contact_lost: Option<f64>,
    /// The number of flights over all wheels.
    pub flights: usize,
    /// The peak whose relative estimate is largest.
    #[serde(skip)]
    pub worst: String,
}

/// What the summary records beside the run.
#[derive(Debug, Clone)]
pub struct Context {
    /// `title`.
    pub title: Option<String>,
    /// `solver.max_error`.
    pub max_error: f64,
    /// The truncation estimate, over the scales.
    pub truncation: f64,
}

impl Summary {
    /// The summary of `run`, a crossing of `crossing`.
    pub fn new(crossing: &Crossing, run: &CrossingRun, context: Context) -> Self {
        let layout = crossing.layout();
        let system = &crossing.system;
        let x_of = |t: f64| (system.start + system.speed * t) / system.span;
        let extreme = |k: usize, negate: bool| {
            let m: &Maximum = &run.maxima[k];
            Extreme {
                value: if negate { -m.value } else { m.value },
                x: x_of(m.t),
                error: run.estimate.errors[k],
            }
        };
        let (max, min) = (extreme(0, false), extreme(1, true));
        let d = &run.discretisation;
        let retained = crossing.deck.retained_ids();
        let mut harmonics: Vec<u32> = retained.iter().map(|id| id.0).collect();
        harmonics.sort_unstable();
        harmonics.dedup();
        Self {
            title: context.title,
            model: crossing.deck.model.to_string(),
            modes: retained.len(),
            unexcited_modes: crossing.deck.unexcited.len(),
            harmonics,
            modes_per_harmonic: retained.iter().map(|id| id.1).max().unwrap_or(0),
            integrator: d.scheme.name().to_string(),
            step: d.step_fraction,
            step_s: d.step,
            tolerance: d.tolerance,
            refinements: d.refinements,
            steps: run.steps.0,
            companion_steps: run.steps.1,
            error_estimate: run.estimate.relative,
            error_bound: context.max_error,
            truncation_estimate: context.truncation,
            interaction_force: ForceSummary {
                max: max.value,
                min: min.value,
                x_at_max: max.x,
                x_at_min: min.x,
                max_error: max.error,
                min_error: min.error,
            },
            points: (0..layout.points)
                .map(|i| point_summary(crossing, i, &extreme))
                .collect(),
            axles: axles(crossing, run, &extreme),
            vehicle: vehicle_info(crossing),
            contact: match crossing.contact {
                crate::config::Contact::Linear => "linear",
                crate::config::Contact::Unilateral => "unilateral",
            }
            .into(),
            contact_lost: run.contact_lost.is_some(),
            x_at_contact_lost: run.contact_lost.map(x_of),
            flights: run.estimate.flights.len(),
            worst: run.estimate.worst.clone(),
        }
    }

    /// One line per point whose factors are null, naming it and why: its
    /// static extreme is negligible beside the largest among the points and
    /// the vehicle's centre line ([`NEGLIGIBLE_STATIC`]).
    pub fn null_amplifications(&self) -> Vec<String> {
        let mut notes = Vec::new();
        for p in &self.points {
            for (name, quantity, value, statics) in [
                ("AFD", "deflection", p.afd_max, p.static_deflection),
                ("AFM", "moment", p.afm_max, p.static_moment),
            ] {
                if value.is_none() {
                    notes.push(format!(
                        "at y/b = {} the static extreme of the {quantity} ({statics:.3e}) is \
                         zero or below {NEGLIGIBLE_STATIC:e} of the largest among the points and \
                         the vehicle's centre line: {name} is not a number there (null); its \
                         dynamic extremes are reported",
                        p.y
                    ));
                }
            }
        }
        notes
    }

    /// The largest axle force over its static load.
    pub fn axle_force_max(&self) -> f64 {
        self.axles
            .iter()
            .map(|a| a.force_max)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// One extreme with where it happens and its error estimate.
#[derive(Debug, Clone, Copy)]
struct Extreme {
    value: f64,
    x: f64,
    error: f64,
}

fn axles(
    crossing: &Crossing,
    run: &CrossingRun,
    extreme: &dyn Fn(usize, bool) -> Extreme,
) -> Vec<AxleSummary> {
    let layout = crossing.layout();
    let system = &crossing.system;
    let x_of = |t: f64| (system.start + system.speed * t) / system.span;
    (0..layout.axles)
        .map(|j| {
            let k = layout.axle(j);
            let (max, min) = (extreme(k, false), extreme(k + 1, true));
            let flights = run
                .estimate
                .flights
                .iter()
                .filter(|(f, _)| system.wheels[f.wheel].axle == j)
                .map(|&(f, error)| FlightSummary {
                    x_start: x_of(f.start),
                    x_end: f.end.map(x_of),
                    max_gap: f.max_gap,
                    wheel: side_name(system.wheels[f.wheel].side).into(),
                    x_error: error * system.speed / system.span,
                })
                .collect();
            AxleSummary {
                position: crossing.vehicle.axle_positions[j],
                static_load: crossing.axle_loads[j],
                force_max: max.value,
                force_min: min.value,
                x_at_force_max: max.x,
                x_at_force_min: min.x,
                force_max_error: max.error,
                force_min_error: min.error,
                flights,
            }
        })
        .collect()
}

fn vehicle_info(crossing: &Crossing) -> VehicleInfo {
    let model = &crossing.vehicle.model;
    VehicleInfo {
        preset: crossing.vehicle.preset.clone(),
        weight: model.weight,
        dofs: model.dofs.iter().map(ToString::to_string).collect(),
        frequencies_hz: model.frequencies_hz(),
    }
}

fn point_summary(
    crossing: &Crossing,
    i: usize,
    extreme: &dyn Fn(usize, bool) -> Extreme,
) -> PointSummary {
    let k = crossing.layout().point(i);
    let (deflection, moment) = crossing.references[i];
    let (largest_d, largest_m) = crossing.largest_statics;
    let factor = |reference: f64, largest: f64, max: Extreme, min: Extreme| {
        let meaningful = reference != 0.0 && reference.abs() > NEGLIGIBLE_STATIC * largest;
        if !meaningful {
            return (None, None, None);
        }
        let chosen = if reference > 0.0 { max } else { min };
        (
            Some(chosen.value / reference),
            Some(chosen.error / reference.abs()),
            Some(chosen.x),
        )
    };
    let (wmax, wmin, mmax, mmin) = (
        extreme(k, false),
        extreme(k + 1, true),
        extreme(k + 2, false),
        extreme(k + 3, true),
    );
    let (afd, afd_error, x_afd) = factor(deflection.value, largest_d, wmax, wmin);
    let (afm, afm_error, x_afm) = factor(moment.value, largest_m, mmax, mmin);
    let weight = crossing.system.weight;
    PointSummary {
        y: crossing.deck.points[i],
        afd_max: afd,
        afm_max: afm,
        x_at_afd_max: x_afd,
        x_at_afm_max: x_afm,
        static_delta_d: deflection.value / (weight * crossing.deck.deflection_unit),
        static_delta_m: moment.value / weight,
        static_deflection: deflection.value,
        static_moment: moment.value,
        deflection_max: wmax.value,
        deflection_min: wmin.value,
        moment_max: mmax.value,
        moment_min: mmin.value,
        x_at_deflection_max: wmax.x,
        x_at_deflection_min: wmin.x,
        x_at_moment_max: mmax.x,
        x_at_moment_min: mmin.x,
        afd_max_error: afd_error,
        afm_max_error: afm_error,
        deflection_max_error: wmax.error,
        deflection_min_error: wmin.error,
        moment_max_error: mmax.error,
        moment_min_error: mmin.error,
    }
}

/// Runs `crossing` (the crossing of `scenario`), recording at most `record`
/// samples, and makes its summary: exit 3 when an estimate exceeds
/// `solver.max_error` and the engine cannot refine further, or the user's
/// step or tolerance is too coarse for it.
pub fn summarise(
    crossing: &Crossing,
    scenario: &crate::config::Scenario,
    record: Option<usize>,
) -> Result<(Summary, Vec<crate::engine::VehicleSample>), crate::Error> {
    summarise_reporting(crossing, scenario, record, &mut |_| {})
}

/// [`summarise`], calling `report` after each run whose modes the engine
/// grows ([`crate::engine::select::run_reporting`]).
pub fn summarise_reporting(
    crossing: &Crossing,
    scenario: &crate::config::Scenario,
    record: Option<usize>,
    report: &mut dyn FnMut(&crate::engine::select::Round),
) -> Result<(Summary, Vec<crate::engine::VehicleSample>), crate::Error> {
    let max_error = scenario.solver.max_error;
    let (crossing, mut run) =
        crate::engine::select::run_reporting(crossing.clone(), scenario, record, report)?;
    let crossing = &crossing;
    let context = Context {
        title: scenario.title.clone(),
        max_error,
        truncation: run.truncation,
    };
    let samples = std::mem::take(&mut run.samples);
    Ok((Summary::new(crossing, &run, context), samples))
}
