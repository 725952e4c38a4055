//! One crossing of the sprung load: the coupled equations (7)-(8) of the
//! seed with the `ρ` eq. (7) omits,
//!
//! $$ Φ_j'' = -p_j^2 Φ_j + \frac{M}{ρ a b} \frac{f_j}{K_j} s_j \frac{R}{M}, \qquad
//!    z'' = -ω^2 (z - W), \qquad \frac{R}{M} = g - z'', $$
//!
//! integrated by Runge-Kutta-Nyström from the plate at rest and the mass at
//! `z₀`, and the peaks of the responses of the mode-acceleration split,
//! eqs. (9)-(19), each with its estimated error.
//!
//! Where each part lives: the coupled system and its frequency bound,
//! [`system`]; the step, its stability and cost, and the companion,
//! [`schedule`]; advancing the integrators, `integration`; the responses,
//! peaks, error estimates and samples, [`crate::response`]. This module
//! builds the bridge's part once ([`Crossing::new`]) and runs a vehicle over
//! it ([`Crossing::run`]).

mod integration;
pub mod schedule;
pub mod system;

pub use schedule::{MAX_STEPS, MAX_WORK, Method, Schedule};
pub use system::CoupledSystem;

use crate::Error;
use crate::bridge::{ModalBasis, PointStaticLines, static_lines};
use crate::config::{BridgeModel, Integration, Scenario, Vehicle, display_number};
use crate::response::accuracy::{Companion, estimate};
use crate::response::peaks::{PeakTracker, Peaks, Refined};
use crate::response::record::{Recorder, Sample};
use crate::response::{Quantity, Responses};
pub(crate) use integration::Integrator;
use std::f64::consts::PI;

/// A point's static extreme below this fraction of the largest among the
/// output points is negligible: its amplification factor is not a number.
pub const NEGLIGIBLE_STATIC: f64 = 1e-3;
/// Opposite signs of a mode's patch factor and lane value below this share
/// of the largest product are rounding, not a nodal line under the patch.
const RECIPROCITY_ROUNDING: f64 = 1e-9;
/// The most memory one run may hold, in bytes.
pub const MAX_RUN_MEMORY: usize = 1 << 30;
/// Samples per shortest period in the peak search (the paper's step).
const SAMPLES_PER_PERIOD: f64 = 10.0;
/// Samples per patch length along the span in the peak search.
const SAMPLES_PER_PATCH: f64 = 2.0;

/// The vehicle in the config's physical units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SprungMass {
    /// `M`.
    pub mass: f64,
    /// `ω² = k/M` (0 for a moving constant force).
    pub omega2: f64,
    /// `v`.
    pub speed: f64,
    /// `z(0)`; `z'(0) = 0`.
    pub initial_displacement: f64,
    /// `g`.
    pub g: f64,
}

/// How one point's responses are normalised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// `δ_D,ext`, or `None` when it is zero or negligible ([`NEGLIGIBLE_STATIC`]).
    pub deflection: Option<f64>,
    /// `δ_M,ext`, likewise.
    pub moment: Option<f64>,
    /// The scale errors are relative to: `|δ_D,ext|`, or the largest among
    /// the points when that is negligible.
    pub deflection_unit: f64,
    /// Likewise for the moment.
    pub moment_unit: f64,
}

/// Everything of a crossing that does not depend on the vehicle: modes and
/// static lines, computed once per bridge, lane, patch and output points.
#[derive(Debug, Clone)]
pub struct Crossing {
    /// The retained modes.
    pub basis: ModalBasis,
    /// Static lines and extremes at the output points.
    pub statics: Vec<PointStaticLines>,
    /// How each point's amplification factors are normalised.
    pub references: Vec<Reference>,
    /// `(|δ_D|, |δ_M|)`: the largest static extremes among the points and
    /// the lane's centre, beside which a point's can be negligible.
    pub largest_statics: (f64, f64),
    pub(crate) span: f64,
    rho_ab: f64,
    pub(crate) dx: f64,
    model: BridgeModel,
    /// Load positions `x₀/a` where a static line changes polynomial.
    breakpoints: Vec<f64>,
    patch: f64,
}

/// What a run records and how it is integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// `solver.step` or `solver.tolerance`.
    pub integration: Integration,
    /// Record samples for the MCAP, at most this many step samples.
    pub record: Option<usize>,
    /// Run the companion that estimates the error. The commands always do;
    /// without it every error is reported as infinite (for benchmarks of
    /// the bare run).
    pub estimate_error: bool,
}

impl RunOptions {
    /// The options of `scenario`, recording when `record` is set.
    pub fn of(scenario: &Scenario, record: bool) -> Self {
        Self {
            integration: scenario.solver.integration,
            record: record.then_some(scenario.output.max_samples),
            estimate_error: true,
        }
    }
}

/// The peak of one quantity along the crossing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// The load position `x/a` there.
    pub x: f64,
    /// The time there.
    pub t: f64,
    /// The estimated error of `value` (integration and statics), same units.
    pub error: f64,
}

/// The peaks of one output point. Deflections are `W D_x / (M g a²)` and
/// moments `M_x / (M g)`, the units of the static coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointPeaks {
    /// `y/b`.
    pub y: f64,
    /// Largest deflection.
    pub deflection_max: Peak,
    /// Smallest deflection.
    pub deflection_min: Peak,
    /// Largest moment.
    pub moment_max: Peak,
    /// Smallest moment.
    pub moment_min: Peak,
    /// Largest `AFD`: the deflection extreme of the static extreme's sign
    /// over it; `None` when the static extreme is negligible.
    pub afd: Option<Peak>,
    /// Largest `AFM`, likewise.
    pub afm: Option<Peak>,
}

/// What one crossing produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Largest `R/(Mg)`.
    pub force_max: Peak,
    /// Smallest `R/(Mg)`.
    pub force_min: Peak,
    /// Peaks per output point.
    pub points: Vec<PointPeaks>,
    /// The first load position `x/a` where `R < 0`, if any: the wheel would
    /// leave the deck, which the linear model ignores.
    pub contact_lost_at: Option<f64>,
    /// Accepted steps.
    pub steps: usize,
    /// Accepted steps of the error estimate's companion run.
    pub companion_steps: usize,
    /// Samples at recorded steps and at every peak, in time order.
    pub samples: Vec<Sample>,
    /// The largest relative error estimate over every peak (see
    /// [`RunResult::check`]).
    pub error_estimate: f64,
    /// Which peak has it.
    pub worst: String,
    /// `M g`, the unit of the forces.
    pub weight: f64,
    /// The fixed step actually taken, as a fraction of the shortest period
    /// (below `solver.step` when the crossing's 16-step minimum sets it);
    /// `None` for the adaptive pair.
    pub step_fraction: Option<f64>,
}

impl RunResult {
    /// `Ok` when the error estimate is within `max_error`; else the numerical
    /// error (exit 3) that names the peak and the setting to change.
    pub fn check(&self, max_error: f64, integration: Integration) -> Result<(), Error> {
        if self.error_estimate <= max_error {
            return Ok(());
        }
        let advice = match integration {
            _ if !self.error_estimate.is_finite() => "the companion run that estimates it did \
                 not finish (it needed more than 10,000,000 steps, or its state became \
                 non-finite); loosen solver.tolerance, or integrate with solver.step"
                .to_string(),
            Integration::PaperFixed { step } => {
                // From the step taken, which the 16-step minimum may have set.
                let taken = self.step_fraction.unwrap_or(step).min(step);
                let factor = 0.8 * (max_error / self.error_estimate).powf(0.25);
                let now = if taken < step {
                    format!(
                        "now {}, of which {} was taken",
                        display_number(step),
                        schedule::round_down(taken)
                    )
                } else {
                    format!("now {}", display_number(step))
                };
                format!(
                    "lower solver.step ({now}), e.g. to {}",
                    schedule::round_down(taken * factor.min(0.5))
                )
            }
            Integration::Adaptive { tolerance } => format!(
                "lower solver.tolerance (now {}), e.g. to {}",
                display_number(tolerance),
                schedule::round_down(tolerance * (max_error / self.error_estimate).min(0.1))
            ),
        };
        Err(Error::Inaccurate {
            what: self.worst.clone(),
            estimate: self.error_estimate,
            bound: max_error,
            advice,
        })
    }
}

impl Crossing {
    /// Modes and static lines of the scenario.
    pub fn new(scenario: &Scenario) -> Result<Self, Error> {
        let plate = &scenario.plate;
        let statics = static_lines(scenario)?;
        let lane = lane_extremes(scenario)?;
        let mut breakpoints: Vec<f64> =
            statics.iter().flat_map(|s| s.lines.breakpoints()).collect();
        breakpoints.sort_by(f64::total_cmp);
        breakpoints.dedup();
        Ok(Self {
            basis: ModalBasis::build(scenario)?,
            references: references(&statics, lane),
            largest_statics: largest_statics(&statics, lane),
            statics,
            span: plate.span(),
            rho_ab: plate.rho() * plate.span() * plate.width(),
            dx: plate.dx(),
            model: scenario.model,
            breakpoints,
            patch: scenario.load.patch,
        })
    }

    /// The vehicle in physical units: the paper's parameters resolve through
    /// `T = 2π/p_11`, `v = 2aα/T`, `ω = δ1 p_11`, `M = δ2 ρ a b`,
    /// `z₀ = δ3 M g / k`.
    pub fn sprung_mass(&self, vehicle: &Vehicle, g: f64) -> SprungMass {
        match *vehicle {
            Vehicle::Nondimensional {
                speed_parameter,
                frequency_ratio,
                mass_ratio,
                initial_oscillation,
            } => {
                let p11 = self.basis.fundamental;
                let omega = frequency_ratio * p11;
                SprungMass {
                    mass: mass_ratio * self.rho_ab,
                    omega2: omega * omega,
                    speed: self.span * speed_parameter * p11 / PI,
                    initial_displacement: if omega > 0.0 {
                        initial_oscillation * g / (omega * omega)
                    } else {
                        0.0
                    },
                    g,
                }
            }
            Vehicle::Physical {
                mass,
                stiffness,
                speed,
                initial_displacement,
            } => SprungMass {
                mass,
                omega2: stiffness / mass,
                speed,
                initial_displacement,
                g,
            },
            Vehicle::PhysicalAtSpeedParameter {
                mass,
                stiffness,
                speed_parameter,
            } => SprungMass {
                mass,
                omega2: stiffness / mass,
                speed: self.span * speed_parameter * self.basis.fundamental / PI,
                initial_displacement: 0.0,
                g,
            },
        }
    }

    /// The paper's parameters of `vehicle` on this bridge, `[α, δ1, δ2, δ3]`:
    /// `α = v T/(2a)` with `T = 2π/p_11`, `δ1 = ω/p_11`, `δ2 = M/(ρab)`,
    /// `δ3 = z₀ k/(M g)`.
    pub fn paper_parameters(&self, vehicle: &SprungMass) -> [f64; 4] {
        let p11 = self.basis.fundamental;
        let period = 2.0 * PI / p11;
        [
            vehicle.speed * period / (2.0 * self.span),
            vehicle.omega2.sqrt() / p11,
            vehicle.mass / self.rho_ab,
            vehicle.initial_displacement * vehicle.omega2 / vehicle.g,
        ]
    }

    /// The coupled equations for `vehicle`.
    pub fn system(&self, vehicle: &SprungMass) -> CoupledSystem {
        let mut order: Vec<usize> = (0..self.basis.terms.len()).collect();
        order.sort_by_key(|&j| self.basis.terms[j].m);
        let terms: Vec<_> = order.iter().map(|&j| &self.basis.terms[j]).collect();
        let mut groups = Vec::new();
        let mut start = 0;
        for j in 1..=terms.len() {
            if j == terms.len() || terms[j].m != terms[start].m {
                let kv = f64::from(terms[start].m) * PI * vehicle.speed / self.span;
                groups.push((kv, start, j));
                start = j;
            }
        }
        CoupledSystem {
            p2: terms.iter().map(|t| t.omega * t.omega).collect(),
            gain: terms
                .iter()
                .map(|t| vehicle.mass / self.rho_ab * t.load_over_norm)
                .collect(),
            lane_shape: terms.iter().map(|t| t.lane_shape).collect(),
            groups,
            omega2: vehicle.omega2,
            g: vehicle.g,
            order,
        }
    }

    /// The integration plan of `vehicle`'s crossing.
    pub fn schedule(
        &self,
        vehicle: &SprungMass,
        integration: Integration,
    ) -> Result<Schedule, Error> {
        let system = self.system(vehicle);
        Schedule::new(
            &system,
            self.span / vehicle.speed,
            integration,
            self.static_scale(vehicle),
        )
    }

    /// Integrates one crossing, `0 <= vt <= a`, from rest with `z(0) = z₀`,
    /// finds every peak on the continuous solution with its error estimate,
    /// and records samples when asked.
    pub fn run(&self, vehicle: &SprungMass, options: &RunOptions) -> Result<RunResult, Error> {
        self.check_reciprocity(vehicle)?;
        let system = self.system(vehicle);
        let schedule = self.schedule(vehicle, options.integration)?;
        self.check_memory(&system, options)?;
        let responses = Responses::new(self, &system, vehicle);
        let q0 = self.initial_state(&system, vehicle);
        let (run_step, window) = match schedule.method {
            // Two companion nodes (2h apart) either side.
            Method::Rkn4 { step } | Method::Rkn6 { step } => (Some(step), 4.0 * step),
            Method::Adaptive { max_step, .. } => (None, 2.0 * max_step),
        };
        let spacing = self.sample_spacing(&schedule, vehicle);
        let mut tracker = PeakTracker::new(
            &responses,
            schedule.t_end,
            spacing,
            &self.breakpoints,
            window,
        );
        let mut recorder = options.record.map(|n| Recorder::new(schedule.t_end, n));
        let count = Quantity::count(self.statics.len());
        let mut companion = options.estimate_error.then(|| {
            let method = schedule.companion;
            Companion::new(&system, method, &q0, schedule.t_end, run_step, count)
        });
        let mut main = Integrator::new(&system, schedule.method, &q0);
        main.advance(schedule.t_end, &mut |step| {
            tracker.observe(&responses, step);
            if let Some(r) = recorder.as_mut() {
                r.observe(&responses, step);
            }
            if let Some(c) = companion.as_mut() {
                c.observe(&responses, step, &mut tracker);
            }
        })?;
        let peaks = tracker.finish(&responses, |t, q, a| {
            if let Some(r) = recorder.as_mut() {
                r.add_peak(&responses, t, q, a);
            }
        });
        let floors = self.error_floors(&peaks, main.accepted(), schedule.method);
        let errors: Vec<f64> = match &companion {
            Some(c) if !c.failed() => (0..count)
                .map(|k| estimate(&peaks.ranked[k], schedule.safety, floors[k]))
                .collect(),
            _ => vec![f64::INFINITY; count],
        };
        let samples = recorder.map(Recorder::finish).unwrap_or_default();
        let steps = (
            main.accepted(),
            companion.as_ref().map_or(0, Companion::steps),
        );
        let mut result = self.result(&responses, &peaks, &errors, steps, samples);
        result.step_fraction = match schedule.method {
            Method::Rkn4 { step } | Method::Rkn6 { step } => Some(step / schedule.shortest_period),
            Method::Adaptive { .. } => None,
        };
        Ok(result)
    }

    /// Refuses a sprung vehicle whose coupling feeds energy into the crossing.
    ///
    /// The paper's spring follows the deck at the lane's centre, `Y_j(c)`
    /// (eq. 8), while its force is spread over the patch, `f_j` (eq. 7). The
    /// two agree in sign unless the patch straddles a nodal line of a mode;
    /// where they disagree the coupling is not reciprocal, its frozen
    /// eigenvalues can be complex, and the crossing can grow without bound
    /// (seen: `R/(Mg) = 1.1e19` at `δ1 = 4`, `α = 0.05` with a patch of 0.2 on
    /// the centre line of Fig. 11's bridge, under which mode (1, 5) changes
    /// sign). A constant force (`ω = 0`) has no such coupling.
    fn check_reciprocity(&self, vehicle: &SprungMass) -> Result<(), Error> {
        if vehicle.omega2 == 0.0 {
            return Ok(());
        }
        let weight = |t: &crate::bridge::ModalTerm| t.load_over_norm * t.lane_shape;
        let largest = self
            .basis
            .terms
            .iter()
            .map(|t| weight(t).abs())
            .fold(0.0, f64::max);
        match self
            .basis
            .terms
            .iter()
            .find(|t| weight(t) < -RECIPROCITY_ROUNDING * largest)
        {
            None => Ok(()),
            Some(t) => Err(Error::NonReciprocal {
                m: t.m,
                n: t.n,
                patch_factor: t.load_over_norm,
                lane_value: t.lane_shape,
            }),
        }
    }

    /// The initial positions: the plate at rest, the mass at `z₀`.
    fn initial_state(&self, system: &CoupledSystem, vehicle: &SprungMass) -> Vec<f64> {
        let mut q0 = vec![0.0; system.modes() + 1];
        q0[system.modes()] = vehicle.initial_displacement;
        q0
    }

    /// The largest spacing of the peak search's samples: a tenth of the
    /// shortest period, and half the patch length (at least 1e-4 of the
    /// span) of load travel.
    fn sample_spacing(&self, schedule: &Schedule, vehicle: &SprungMass) -> f64 {
        let travel = (2.0 * self.patch / SAMPLES_PER_PATCH).clamp(1e-4, 1.0 / 64.0);
        (schedule.shortest_period / SAMPLES_PER_PERIOD).min(travel * self.span / vehicle.speed)
    }

    /// Refuses a run whose memory would exceed [`MAX_RUN_MEMORY`].
    fn check_memory(&self, system: &CoupledSystem, options: &RunOptions) -> Result<(), Error> {
        let points = self.statics.len();
        let modes = system.modes();
        let quantities = Quantity::count(points);
        let samples = options.record.unwrap_or(0) + quantities;
        let bytes = PeakTracker::bytes(quantities, modes + 1)
            + options
                .record
                .map_or(0, |_| samples * Sample::bytes(points, modes));
        if bytes <= MAX_RUN_MEMORY {
            return Ok(());
        }
        Err(Error::Usage(format!(
            "the run would hold about {} MB ({} output points, {} modes{}); at most {} MB: \
             use fewer output.points or modes{}",
            bytes >> 20,
            points,
            modes,
            options
                .record
                .map_or(String::new(), |n| format!(", {n} recorded samples")),
            MAX_RUN_MEMORY >> 20,
            if options.record.is_some() {
                ", or lower output.max_samples"
            } else {
                ""
            }
        )))
    }

    /// What each quantity's error estimate adds to the companion's
    /// difference: the static part's bound (the series' and the table's
    /// errors times the largest `|R|/(Mg)`), rounding (`8 ε √steps` of the
    /// quantity's scale) and, for the adaptive pair, its tolerance of the
    /// scale: below it the pair's global error no longer falls steadily with
    /// the tolerance, and a companion's difference is no measure of it.
    fn error_floors(&self, peaks: &Peaks, steps: usize, method: Method) -> Vec<f64> {
        let force = peaks.best(0).value.abs().max(peaks.best(1).value.abs());
        let tolerance = match method {
            Method::Adaptive { rtol, .. } => rtol,
            Method::Rkn4 { .. } | Method::Rkn6 { .. } => 0.0,
        };
        let rounding = 8.0 * f64::EPSILON * (steps as f64).sqrt() + tolerance;
        (0..Quantity::count(self.statics.len()))
            .map(|k| {
                let quantity = Quantity::at(k);
                let scale = peaks.best(k).value.abs().max(self.unit(quantity));
                let statics = match quantity {
                    Quantity::ForceMax | Quantity::ForceMin => 0.0,
                    Quantity::DeflectionMax(i) | Quantity::DeflectionMin(i) => {
                        force * self.statics[i].deflection_error
                    }
                    Quantity::MomentMax(i) | Quantity::MomentMin(i) => {
                        force * self.statics[i].moment_error
                    }
                };
                statics + rounding * scale
            })
            .collect()
    }

    /// The run's peaks, AFs and worst relative error.
    fn result(
        &self,
        responses: &Responses<'_>,
        peaks: &Peaks,
        errors: &[f64],
        (steps, companion_steps): (usize, usize),
        samples: Vec<Sample>,
    ) -> RunResult {
        let peak = |k: usize| {
            let Refined { value, t, .. } = peaks.best(k);
            let sign = if Quantity::at(k).negated() { -1.0 } else { 1.0 };
            Peak {
                value: sign * value,
                x: responses.position(t),
                t,
                error: errors[k],
            }
        };
        let points = (0..self.statics.len())
            .map(|i| {
                let base = 2 + 4 * i;
                let (d_max, d_min, m_max, m_min) =
                    (peak(base), peak(base + 1), peak(base + 2), peak(base + 3));
                let reference = &self.references[i];
                PointPeaks {
                    y: self.statics[i].y,
                    deflection_max: d_max,
                    deflection_min: d_min,
                    moment_max: m_max,
                    moment_min: m_min,
                    afd: reference.deflection.map(|r| amplification(r, d_max, d_min)),
                    afm: reference.moment.map(|r| amplification(r, m_max, m_min)),
                }
            })
            .collect();
        let ys: Vec<f64> = self.statics.iter().map(|s| s.y).collect();
        let (worst, error_estimate) = (0..errors.len())
            .map(|k| {
                let value = peak(k).value.abs();
                (k, errors[k] / value.max(self.unit(Quantity::at(k))))
            })
            .fold((0, 0.0_f64), |best, item| {
                if item.1 > best.1 || item.1.is_nan() {
                    item
                } else {
                    best
                }
            });
        RunResult {
            force_max: peak(0),
            force_min: peak(1),
            points,
            contact_lost_at: peaks.contact_lost_at,
            steps,
            companion_steps,
            samples,
            error_estimate: if error_estimate.is_nan() {
                f64::INFINITY
            } else {
                error_estimate
            },
            worst: Quantity::at(worst).describe(&ys),
            weight: responses.weight(),
            step_fraction: None,
        }
    }

    /// The scale a quantity's error is relative to when its value is smaller.
    fn unit(&self, quantity: Quantity) -> f64 {
        match quantity {
            Quantity::ForceMax | Quantity::ForceMin => 1.0,
            Quantity::DeflectionMax(i) | Quantity::DeflectionMin(i) => {
                self.references[i].deflection_unit
            }
            Quantity::MomentMax(i) | Quantity::MomentMin(i) => self.references[i].moment_unit,
        }
    }

    /// `(a² M g / D_x, M g)`: the physical deflection and moment of one unit of
    /// the static coefficients under the weight `weight = M g`.
    pub fn physical_units(&self, weight: f64) -> (f64, f64) {
        (weight * self.span * self.span / self.dx, weight)
    }

    /// A displacement scale for absolute tolerances: the largest static modal
    /// deflection under the weight.
    fn static_scale(&self, vehicle: &SprungMass) -> f64 {
        // The largest modal static deflection: a mode the lane does not load
        // (an antisymmetric one under a central lane) must not set the scale.
        let largest = self
            .basis
            .terms
            .iter()
            .map(|t| t.load_over_norm.abs() / (t.omega * t.omega))
            .fold(0.0, f64::max);
        (vehicle.mass * vehicle.g / self.rho_ab * largest).max(f64::MIN_POSITIVE)
    }

    /// `"plate"` or `"beam"`.
    pub fn model_name(&self) -> &'static str {
        match self.model {
            BridgeModel::Plate => "plate",
            BridgeModel::Beam => "beam",
        }
    }
}

/// The largest AF from the two extremes of a response and its static
/// reference: `max(W/δ)` is `W_max/δ` for `δ > 0` and `W_min/δ` for `δ < 0`.
fn amplification(reference: f64, max: Peak, min: Peak) -> Peak {
    let chosen = if reference > 0.0 { max } else { min };
    Peak {
        value: chosen.value / reference,
        error: chosen.error / reference.abs(),
        ..chosen
    }
}

/// `(|δ_D,ext|, |δ_M,ext|)` at midspan on the lane's centre, where the load
/// acts: the bridge's largest static response, against which a point's is
/// judged negligible even when it is the only output point.
fn lane_extremes(scenario: &Scenario) -> Result<(f64, f64), Error> {
    // Beam theory sees no lane: every point is the lane.
    if scenario.model == BridgeModel::Beam {
        return Ok((0.0, 0.0));
    }
    let mut on_lane = scenario.clone();
    on_lane.output.points = vec![scenario.load.lane];
    let (_, extremes) = crate::statics::point_statics(&on_lane)?;
    Ok((
        extremes[0].deflection.value.abs(),
        extremes[0].moment_x.value.abs(),
    ))
}

/// The normalisation of every point: a static extreme is negligible when it
/// is zero or below [`NEGLIGIBLE_STATIC`] of the largest among the points
/// and the lane's centre.
fn largest_statics(statics: &[PointStaticLines], lane: (f64, f64)) -> (f64, f64) {
    let largest = |f: &dyn Fn(&PointStaticLines) -> f64| {
        statics.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
    };
    (
        largest(&|s| s.deflection_extreme.value).max(lane.0),
        largest(&|s| s.moment_extreme.value).max(lane.1),
    )
}

fn references(statics: &[PointStaticLines], lane: (f64, f64)) -> Vec<Reference> {
    let (largest_d, largest_m) = largest_statics(statics, lane);
    let pick = |value: f64, largest: f64| {
        let meaningful =
            value.is_finite() && value != 0.0 && value.abs() > NEGLIGIBLE_STATIC * largest;
        (
            meaningful.then_some(value),
            if meaningful { value.abs() } else { largest },
        )
    };
    statics
        .iter()
        .map(|s| {
            let (deflection, deflection_unit) = pick(s.deflection_extreme.value, largest_d);
            let (moment, moment_unit) = pick(s.moment_extreme.value, largest_m);
            Reference {
                deflection,
                moment,
                deflection_unit: deflection_unit.max(f64::MIN_POSITIVE),
                moment_unit: moment_unit.max(f64::MIN_POSITIVE),
            }
        })
        .collect()
}
