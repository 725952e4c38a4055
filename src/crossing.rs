//! One crossing of the sprung load: the coupled equations (7)-(8) of the
//! seed, integrated by Runge-Kutta-Nyström, and the responses of the
//! mode-acceleration split, eqs. (9)-(19).
//!
//! With `s_j = sin(k_j v t)`, the spring's end `W = Σ_j Φ_j Y_j(c) s_j` and
//! `R/M = g - z'' = g + ω²(z - W)`,
//!
//! $$ Φ_j'' = -p_j^2 Φ_j + \frac{M}{ρ a b} \frac{f_j}{K_j} s_j \frac{R}{M}, \qquad
//!    z'' = -ω^2 (z - W), $$
//!
//! which is eq. (7) with the `ρ` it omits (PHYSICS.md) and eq. (8): every
//! acceleration is explicit in the positions, `q'' = F(t, q)`. The responses
//! at a midspan point are the quasi-static part under the current force plus
//! the inertia of the retained modes,
//!
//! $$ W = \frac{R a^2}{D_x} δ_D(vt) - \sum_j \frac{Φ_j''}{p_j^2} Y_j \sin\frac{k_j a}{2}, \qquad
//!    M_x = R\, δ_M(vt) - \sum_j \frac{Φ_j''}{p_j^2} (D_x k_j^2 Y_j - D_1 Y_j'') \sin\frac{k_j a}{2}, $$
//!
//! and the amplification factors divide them by the static extremes under
//! `Mg`, sign kept: `AFD = W D_x / (M g a² δ_D,ext)`, `AFM = M_x / (M g δ_M,ext)`.
//! Peaks are located on the continuous (dense) solution.

use crate::Error;
use crate::bridge::{ModalBasis, PointStaticLines, static_lines};
use crate::config::{BridgeModel, Integration, Scenario, Vehicle};
use rkn::tableau::{DEP_RKN64, RKN4};
use rkn::{Flow, SecondOrderSystem, Step, StepControl, Undamped, Workspace, integrate};
use std::f64::consts::PI;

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

/// Everything of a crossing that does not depend on the vehicle: modes and
/// static lines, computed once per bridge, lane, patch and output points.
#[derive(Debug, Clone)]
pub struct Crossing {
    /// The retained modes.
    pub basis: ModalBasis,
    /// Static lines and extremes at the output points.
    pub statics: Vec<PointStaticLines>,
    span: f64,
    rho_ab: f64,
    dx: f64,
    model: BridgeModel,
}

/// The coupled system of one crossing, state `[Φ_1 .. Φ_N, z]` with the modes
/// grouped by harmonic so that each `sin(k v t)` is evaluated once.
#[derive(Debug, Clone)]
pub struct CoupledSystem {
    p2: Vec<f64>,
    gain: Vec<f64>,
    lane_shape: Vec<f64>,
    /// `(k v, first mode, one past the last)` per harmonic.
    groups: Vec<(f64, usize, usize)>,
    omega2: f64,
    g: f64,
    /// The basis term of each state slot (slots are grouped by harmonic).
    order: Vec<usize>,
}

impl SecondOrderSystem for CoupledSystem {
    fn dimension(&self) -> usize {
        self.p2.len() + 1
    }

    fn accel(&self, t: f64, q: &[f64], out: &mut [f64]) {
        const CACHED: usize = 16;
        let n = self.p2.len();
        let z = q[n];
        // Each harmonic's sin(k v t) once per call (recomputed past 16 harmonics).
        let mut sines = [0.0; CACHED];
        let mut w = 0.0;
        for (g, &(kv, lo, hi)) in self.groups.iter().enumerate() {
            let s = (kv * t).sin();
            if g < CACHED {
                sines[g] = s;
            }
            w += s * (lo..hi).map(|j| q[j] * self.lane_shape[j]).sum::<f64>();
        }
        let relative = z - w;
        let force_per_mass = self.g + self.omega2 * relative;
        for (g, &(kv, lo, hi)) in self.groups.iter().enumerate() {
            let s = if g < CACHED { sines[g] } else { (kv * t).sin() } * force_per_mass;
            for j in lo..hi {
                out[j] = -self.p2[j] * q[j] + self.gain[j] * s;
            }
        }
        out[n] = -self.omega2 * relative;
    }
}

/// Peak of one quantity along the crossing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peak {
    /// The value.
    pub value: f64,
    /// The load position `x/a` there.
    pub x: f64,
    /// The time there.
    pub t: f64,
}

/// The peaks of one output point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointPeaks {
    /// `y/b`.
    pub y: f64,
    /// Largest `AFD`.
    pub afd: Peak,
    /// Largest `AFM`.
    pub afm: Peak,
}

/// The responses at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Load position `x/a`.
    pub x: f64,
    /// `z`.
    pub z: f64,
    /// `z''`.
    pub z_ddot: f64,
    /// `R/(Mg)`.
    pub interaction_force: f64,
    /// Per output point: `(afd, afm, deflection, moment, deflection_modal)`.
    pub points: Vec<[f64; 5]>,
    /// Modal coordinates `Φ_j`.
    pub phi: Vec<f64>,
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
    /// Samples at every step and at every peak, in time order (when recorded).
    pub samples: Vec<Sample>,
}

/// Which response a peak search follows.
#[derive(Debug, Clone, Copy)]
enum Quantity {
    Force,
    NegativeForce,
    Afd(usize),
    Afm(usize),
}

impl Crossing {
    /// Modes and static lines of the scenario.
    pub fn new(scenario: &Scenario) -> Result<Self, Error> {
        let plate = &scenario.plate;
        Ok(Self {
            basis: ModalBasis::build(scenario)?,
            statics: static_lines(scenario)?,
            span: plate.span(),
            rho_ab: plate.rho() * plate.span() * plate.width(),
            dx: plate.dx(),
            model: scenario.model,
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
        }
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

    /// Integrates one crossing, `0 <= vt <= a`, from rest with `z(0) = z₀`.
    /// With `record`, every step and peak is kept as a [`Sample`].
    pub fn run(
        &self,
        vehicle: &SprungMass,
        integration: Integration,
        record: bool,
    ) -> Result<RunResult, Error> {
        let system = self.system(vehicle);
        let order = system.order.clone();
        let n = system.p2.len();
        let dim = n + 1;
        let t_end = self.span / vehicle.speed;
        let shortest_period =
            2.0 * PI / self.basis.terms.iter().map(|t| t.omega).fold(0.0, f64::max);
        let mut q0 = vec![0.0; dim];
        q0[n] = vehicle.initial_displacement;
        let v0 = vec![0.0; dim];
        // (t, q, v, a) of every step end, flat, with room for the expected steps.
        let expected = match integration {
            Integration::PaperFixed { step } => {
                (t_end / (step * shortest_period)).ceil() as usize + 2
            }
            Integration::Adaptive { .. } => 64,
        };
        let mut times = Vec::with_capacity(expected);
        times.push(0.0);
        let mut states: Vec<f64> = Vec::with_capacity(expected * 3 * dim);
        let mut first = vec![0.0; dim];
        system.accel(0.0, &q0, &mut first);
        states.extend_from_slice(&q0);
        states.extend_from_slice(&v0);
        states.extend_from_slice(&first);
        let mut observer = |step: &Step<'_>| {
            times.push(step.t1);
            states.extend_from_slice(step.q1);
            states.extend_from_slice(step.v1);
            states.extend_from_slice(step.a1);
            Flow::Continue
        };
        let undamped = Undamped(&system);
        let outcome = match integration {
            Integration::PaperFixed { step } => {
                let mut ws = Workspace::new(dim, 4);
                let control = StepControl::fraction_of_period(step, shortest_period);
                integrate(
                    &undamped,
                    &RKN4,
                    control,
                    0.0,
                    t_end,
                    &q0,
                    &v0,
                    &mut ws,
                    &mut observer,
                )
            }
            Integration::Adaptive { tolerance } => {
                let mut ws = Workspace::new(dim, 6);
                let control = StepControl::Adaptive {
                    rtol: tolerance,
                    atol: tolerance * self.static_scale(vehicle),
                    initial_step: None,
                    max_step: 0.5 * shortest_period,
                };
                integrate(
                    &undamped,
                    &DEP_RKN64,
                    control,
                    0.0,
                    t_end,
                    &q0,
                    &v0,
                    &mut ws,
                    &mut observer,
                )
            }
        }
        .map_err(Error::Integration)?;
        let history = History {
            times: &times,
            states: &states,
            dim,
        };
        let per_point = |shape: &dyn Fn(&crate::bridge::ModalTerm, usize) -> f64| -> Vec<Vec<f64>> {
            (0..self.statics.len())
                .map(|i| {
                    order
                        .iter()
                        .enumerate()
                        .map(|(slot, &term)| shape(&self.basis.terms[term], i) / system.p2[slot])
                        .collect()
                })
                .collect()
        };
        let eval = Evaluator {
            crossing: self,
            system: &system,
            vehicle,
            order: &order,
            deflection_inertia: per_point(&|t, i| t.deflection_shape[i]),
            moment_inertia: per_point(&|t, i| t.moment_shape[i]),
        };
        let points_count = self.statics.len();
        // Best sample of each quantity: [R, -R, AFD_0, AFM_0, AFD_1, ...].
        let quantities: Vec<Quantity> = [Quantity::Force, Quantity::NegativeForce]
            .into_iter()
            .chain((0..points_count).flat_map(|i| [Quantity::Afd(i), Quantity::Afm(i)]))
            .collect();
        let mut best: Vec<(f64, usize)> = vec![(f64::NEG_INFINITY, 0); quantities.len()];
        let mut first_negative = None;
        for (s, &t) in times.iter().enumerate() {
            let (_, _, a) = history.state(s);
            let force = eval.force(a);
            let mut offer = |k: usize, value: f64| {
                if value > best[k].0 {
                    best[k] = (value, s);
                }
            };
            offer(0, force);
            offer(1, -force);
            for i in 0..points_count {
                let (w, m) = eval.responses(i, t, a);
                offer(2 + 2 * i, eval.afd(i, w));
                offer(3 + 2 * i, eval.afm(i, m));
            }
            if first_negative.is_none() && force < 0.0 {
                first_negative = Some(s);
            }
        }
        // Continuous peaks: Brent's method on the dense output over the two
        // steps around the best sample.
        let mut scratch = Scratch::new(dim);
        let mut peaks = Vec::with_capacity(quantities.len());
        for (k, quantity) in quantities.iter().enumerate() {
            let (value, s) = best[k];
            let last = times.len() - 1;
            let (lo, hi) = (times[s.saturating_sub(1)], times[(s + 1).min(last)]);
            let mut f = |t: f64| {
                history.at(&system, t, &mut scratch);
                eval.quantity(*quantity, t, &scratch.a)
            };
            let (t_peak, v_peak) = brent_max(&mut f, lo, times[s], hi, value);
            let (t_best, v_best) = if v_peak >= value {
                (t_peak, v_peak)
            } else {
                (times[s], value)
            };
            peaks.push(Peak {
                value: v_best,
                x: vehicle.speed * t_best / self.span,
                t: t_best,
            });
        }
        let contact_lost_at = first_negative.map(|s| {
            if s == 0 {
                return 0.0;
            }
            // R crosses zero in [t_{s-1}, t_s]: regula falsi with the Illinois
            // modification, to 1e-12 of the crossing time.
            let mut force_at = |t: f64| {
                history.at(&system, t, &mut scratch);
                eval.force(&scratch.a)
            };
            let (mut lo, mut hi) = (times[s - 1], times[s]);
            let (mut f_lo, mut f_hi) = (force_at(lo), force_at(hi));
            let mut side = 0;
            for _ in 0..100 {
                if hi - lo <= 1e-12 * t_end {
                    break;
                }
                let mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
                let mid = if mid > lo && mid < hi {
                    mid
                } else {
                    0.5 * (lo + hi)
                };
                let f_mid = force_at(mid);
                if f_mid < 0.0 {
                    hi = mid;
                    f_hi = f_mid;
                    if side == -1 {
                        f_lo *= 0.5;
                    }
                    side = -1;
                } else {
                    lo = mid;
                    f_lo = f_mid;
                    if side == 1 {
                        f_hi *= 0.5;
                    }
                    side = 1;
                }
                if f_mid == 0.0 {
                    break;
                }
            }
            vehicle.speed * hi / self.span
        });
        let mut samples = Vec::new();
        if record {
            let mut instants: Vec<(f64, Option<usize>)> = times
                .iter()
                .enumerate()
                .map(|(s, &t)| (t, Some(s)))
                .collect();
            instants.extend(peaks.iter().map(|p| (p.t, None)));
            // Peaks sort after step samples at equal times, and a sample whose
            // nanosecond coincides with an earlier one is dropped, so log
            // times stay strictly increasing.
            instants.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.is_none().cmp(&b.1.is_none())));
            let mut kept: Vec<(f64, Option<usize>)> = Vec::with_capacity(instants.len());
            for instant in instants {
                match kept.last_mut() {
                    Some(previous) if (previous.0 * 1e9).round() == (instant.0 * 1e9).round() => {
                        if instant.1.is_none() {
                            *previous = instant;
                        }
                    }
                    _ => kept.push(instant),
                }
            }
            for (t, sample) in kept {
                match sample {
                    Some(s) => {
                        let (q, _, a) = history.state(s);
                        samples.push(eval.sample(t, q, a));
                    }
                    None => {
                        history.at(&system, t, &mut scratch);
                        samples.push(eval.sample(t, &scratch.q, &scratch.a));
                    }
                }
            }
        }
        let points = (0..self.statics.len())
            .map(|i| PointPeaks {
                y: self.statics[i].y,
                afd: peaks[2 + 2 * i],
                afm: peaks[3 + 2 * i],
            })
            .collect();
        let force_min = Peak {
            value: -peaks[1].value,
            ..peaks[1]
        };
        Ok(RunResult {
            force_max: peaks[0],
            force_min,
            points,
            contact_lost_at,
            steps: outcome.stats.accepted,
            samples,
        })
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

/// Evaluates responses from a state.
struct Evaluator<'a> {
    crossing: &'a Crossing,
    system: &'a CoupledSystem,
    vehicle: &'a SprungMass,
    /// State index of each basis term (terms are grouped by harmonic).
    order: &'a [usize],
    /// Per output point, in state order: `Y_j sin(k_j a/2) / p_j²`.
    deflection_inertia: Vec<Vec<f64>>,
    /// Per output point, in state order: the moment shape over `p_j²`.
    moment_inertia: Vec<Vec<f64>>,
}

impl Evaluator<'_> {
    /// `R/(Mg)` from the accelerations.
    fn force(&self, a: &[f64]) -> f64 {
        (self.vehicle.g - a[self.system.p2.len()]) / self.vehicle.g
    }

    /// `Σ_j (Φ_j''/p_j²) shape_j` over the state's ordering.
    fn inertia(a: &[f64], coefficients: &[f64]) -> f64 {
        coefficients.iter().zip(a).map(|(c, a)| c * a).sum()
    }

    /// `(x₀/a, R)` at time `t`.
    fn load(&self, t: f64, a: &[f64]) -> (f64, f64) {
        let x0 = (self.vehicle.speed * t / self.crossing.span).clamp(0.0, 1.0);
        (x0, self.force(a) * self.vehicle.mass * self.vehicle.g)
    }

    /// `W` at output point `i`: the quasi-static part plus the modal inertia.
    fn deflection(&self, i: usize, t: f64, a: &[f64]) -> f64 {
        let c = self.crossing;
        let (x0, r) = self.load(t, a);
        r * c.span * c.span / c.dx * c.statics[i].lines.eval(x0).0
            - Self::inertia(a, &self.deflection_inertia[i])
    }

    /// `M_x` at output point `i`.
    fn moment(&self, i: usize, t: f64, a: &[f64]) -> f64 {
        let c = self.crossing;
        let (x0, r) = self.load(t, a);
        r * c.statics[i].lines.eval(x0).1 - Self::inertia(a, &self.moment_inertia[i])
    }

    /// `(W, M_x)` at output point `i`.
    fn responses(&self, i: usize, t: f64, a: &[f64]) -> (f64, f64) {
        let c = self.crossing;
        let (x0, r) = self.load(t, a);
        let (delta_d, delta_m) = c.statics[i].lines.eval(x0);
        (
            r * c.span * c.span / c.dx * delta_d - Self::inertia(a, &self.deflection_inertia[i]),
            r * delta_m - Self::inertia(a, &self.moment_inertia[i]),
        )
    }

    fn afd(&self, i: usize, w: f64) -> f64 {
        let c = self.crossing;
        let weight = self.vehicle.mass * self.vehicle.g;
        w * c.dx / (weight * c.span * c.span * c.statics[i].deflection_extreme.value)
    }

    fn afm(&self, i: usize, m: f64) -> f64 {
        m / (self.vehicle.mass * self.vehicle.g * self.crossing.statics[i].moment_extreme.value)
    }

    fn quantity(&self, quantity: Quantity, t: f64, a: &[f64]) -> f64 {
        match quantity {
            Quantity::Force => self.force(a),
            Quantity::NegativeForce => -self.force(a),
            Quantity::Afd(i) => self.afd(i, self.deflection(i, t, a)),
            Quantity::Afm(i) => self.afm(i, self.moment(i, t, a)),
        }
    }

    fn sample(&self, t: f64, q: &[f64], a: &[f64]) -> Sample {
        let n = self.system.p2.len();
        let terms = &self.crossing.basis.terms;
        let points = (0..self.crossing.statics.len())
            .map(|i| {
                let (w, m) = self.responses(i, t, a);
                let modal: f64 = self
                    .order
                    .iter()
                    .enumerate()
                    .map(|(slot, &term)| q[slot] * terms[term].deflection_shape[i])
                    .sum();
                [self.afd(i, w), self.afm(i, m), w, m, modal]
            })
            .collect();
        let mut phi = vec![0.0; n];
        for (slot, &term) in self.order.iter().enumerate() {
            phi[term] = q[slot];
        }
        Sample {
            t,
            x: self.vehicle.speed * t / self.crossing.span,
            z: q[n],
            z_ddot: a[n],
            interaction_force: self.force(a),
            points,
            phi,
        }
    }
}

/// The stored end states of every step, `(q, q', q'')` flat.
struct History<'a> {
    times: &'a [f64],
    states: &'a [f64],
    dim: usize,
}

/// Buffers for an interpolated state.
struct Scratch {
    q: Vec<f64>,
    a: Vec<f64>,
}

impl Scratch {
    fn new(dim: usize) -> Self {
        Self {
            q: vec![0.0; dim],
            a: vec![0.0; dim],
        }
    }
}

impl History<'_> {
    fn state(&self, s: usize) -> (&[f64], &[f64], &[f64]) {
        let base = s * 3 * self.dim;
        let d = self.dim;
        (
            &self.states[base..base + d],
            &self.states[base + d..base + 2 * d],
            &self.states[base + 2 * d..base + 3 * d],
        )
    }

    /// The dense-output state at `t`, with its exact acceleration.
    fn at(&self, system: &CoupledSystem, t: f64, out: &mut Scratch) {
        let last = self.times.len() - 2;
        let s = self
            .times
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(last);
        let (q0, v0, a0) = self.state(s);
        let (q1, v1, a1) = self.state(s + 1);
        let step = Step {
            t0: self.times[s],
            t1: self.times[s + 1],
            q0,
            v0,
            a0,
            q1,
            v1,
            a1,
        };
        // The system does not read velocities: positions suffice.
        step.interpolate_position(t, &mut out.q);
        system.accel(t, &out.q, &mut out.a);
    }
}

/// The maximum of `f` on `[lo, hi]`, bracketed by `mid` with `f(mid) =
/// f_mid`: Brent's method (parabolic interpolation with golden-section
/// safeguards; Brent 1973, ch. 5) on `-f`, to `1e-8` of the bracket: the
/// peak value is then exact to about `1e-16` relative, as it is flat there.
fn brent_max(f: &mut impl FnMut(f64) -> f64, lo: f64, mid: f64, hi: f64, f_mid: f64) -> (f64, f64) {
    const GOLDEN: f64 = 0.381_966_011_250_105;
    let (mut a, mut b) = (lo, hi);
    if b.partial_cmp(&a) != Some(std::cmp::Ordering::Greater) {
        return (mid, f_mid);
    }
    let tol = 1e-8 * (b - a);
    let (mut x, mut w, mut v) = (mid, mid, mid);
    let (mut fx, mut fw, mut fv) = (-f_mid, -f_mid, -f_mid);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if (x - m).abs() <= 2.0 * tol - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < 2.0 * tol || b - u < 2.0 * tol {
                    d = if x < m { tol } else { -tol };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = -f(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}
