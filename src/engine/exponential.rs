//! The exponential-Hermite step: over a step `[t_n, t_n + H]` the
//! interface ([`super::interface`]) is the cubic Hermite interpolant of its
//! end values and slopes, `P(s) = P_n + P_n' s + c_2 s² + c_3 s³` with
//! `c_2 = (3Δ/H − 2P_n' − P'_{n+1})/H`, `c_3 = (P_n' + P'_{n+1} − 2Δ/H)/H²`,
//! and both sides are advanced exactly for it:
//!
//! - each mode `Φ_j'' + 2ζ_j p_j Φ_j' + p_j² Φ_j = P_j(s)` by the
//!   φ-functions of the damped oscillator ([`rkn::oscillator::HermiteStep`];
//!   Nigam & Jennings, *Bull. Seism. Soc. Am.* 59 (1969) 909, taken to cubic
//!   order; Hochbruck & Ostermann, *Acta Numerica* 19 (2010) 209);
//! - the vehicle on its rigid-road dynamics `x' = A x + [0; M⁻¹] u(s)`,
//!   `u = Σ_w e_w (k_w g_w + c_w g_w')` (a cubic), by the first block row
//!   of one exponential (Van Loan, *IEEE Trans. Autom. Control* 23 (1978)
//!   395), `x(s) = e^{As} x(0) + Σ_{j≤3} G_j u⁽ʲ⁾(0)`.
//!
//! The end values are implicit: they are predicted on the cubic through
//! the step before (or from the start's slopes) and corrected by
//! re-evaluating the interface at the end state until it moves less than
//! [`CONVERGED`] of the wheels' mean load
//! (`../shared/INTEGRATOR.md`'s prototype: each correction shrank the
//! error about 100 times). Where they do not contract the end interface
//! is solved for by Newton's method on the step's affine map, and a step
//! of several sub-steps that still fails is split in two.
//!
//! The step is set by what the interface must resolve, not by the highest
//! mode. Its observers see it as sub-steps of about the RKN4 step's length
//! ([`Grid`]), whose ends are exact propagations of the same cubic: the
//! samplers, peaks and contact events read them unchanged, through their
//! quintic Hermite dense output (`rkn::dense`). With no wheel on a deck at
//! rest a step is its own one sub-step. No step straddles a span of
//! [`MultiAxleSystem::segments`] or a contact switch.

use super::drive::{CrossingEnd, CrossingObserver, drive};
use super::interface::Interface;
use super::system::{MultiAxleSystem, Span};
use nalgebra::DMatrix;
use rkn::oscillator::{HermiteStep, Oscillator};
use rkn::{Flow, RknError, Step};
use std::rc::Rc;

/// The corrections stop once the interface moves less than this share of
/// the wheels' mean static load.
pub const CONVERGED: f64 = 1e-10;
/// The most corrections one step takes before its end interface is solved
/// for directly.
pub const MAX_CORRECTIONS: usize = 12;
/// A correction that shrinks the change less than this factor does not
/// contract: the interface is solved for directly.
const CONTRACTION: f64 = 0.5;
/// A direct solve is accepted when its result maps to itself within this
/// share of the load scale (the differences' rounding allows less than
/// [`CONVERGED`]).
const SOLVED: f64 = 1e-10;
/// Newton steps on one Jacobian: its differences' rounding can leave the
/// first a little above [`SOLVED`] (seen: 8.7e-9 on Fig. 11 with one mode at
/// `T_i/10`), which the next removes.
const NEWTON_ITERATIONS: usize = 4;

/// The exact propagators over one sub-step length.
struct Propagator {
    /// Each mode's φ-function step.
    modes: Vec<HermiteStep>,
    /// The vehicle's `[e^{As} | G_0 | G_1 | G_2 | G_3]`, `2n × 6n`,
    /// row-major: each row one dot product with `[x; u; u'; u''; u''']`.
    vehicle: Vec<f64>,
}

impl Propagator {
    fn new(system: &MultiAxleSystem, s: f64) -> Self {
        let modes = system
            .p2
            .iter()
            .zip(&system.two_zeta_p)
            .map(|(&p2, &c)| {
                let p = p2.sqrt();
                Oscillator {
                    frequency: p,
                    damping: c / (2.0 * p),
                }
                .hermite_step(s)
            })
            .collect();
        Self {
            modes,
            vehicle: vehicle_propagator(system, s),
        }
    }
}

/// `[e^{As} | G_0 … G_3]` of the vehicle, row-major, for `x' = A x + B u`
/// with `A = [0, I; −M⁻¹K, −M⁻¹C]` and the generalised force `u` through
/// `B = [0; M⁻¹]` ([`vehicle::ExactStep::new`]).
fn vehicle_propagator(system: &MultiAxleSystem, s: f64) -> Vec<f64> {
    let n = system.vehicle_dofs;
    if n == 0 {
        return Vec::new();
    }
    let (m_inv, k) = system.vehicle_matrices();
    let c = system.vehicle_damping();
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv * k));
    a.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * c));
    let mut b = DMatrix::<f64>::zeros(2 * n, n);
    b.view_mut((n, 0), (n, n)).copy_from(&m_inv);
    let exact = vehicle::ExactStep::new(&a, &b, s);
    let mut rows = Vec::with_capacity(2 * n * 6 * n);
    for r in 0..2 * n {
        rows.extend(exact.transition().row(r).iter());
        for j in 0..vehicle::exact::INPUT_ORDER {
            rows.extend(exact.input(j).row(r).iter());
        }
    }
    rows
}

/// A cubic `Σ c_k s^k` from its ends' values and slopes over `H`.
#[derive(Debug, Clone, Copy, Default)]
struct Cubic([f64; 4]);

impl Cubic {
    fn hermite(start: [f64; 2], end: [f64; 2], h: f64) -> Self {
        let chord = (end[0] - start[0]) / h;
        Self([
            start[0],
            start[1],
            (3.0 * chord - 2.0 * start[1] - end[1]) / h,
            (start[1] + end[1] - 2.0 * chord) / (h * h),
        ])
    }

    /// `(P, P', P'', P''')` at `s`.
    fn at(&self, s: f64) -> [f64; 4] {
        let [c0, c1, c2, c3] = self.0;
        [
            c0 + s * (c1 + s * (c2 + s * c3)),
            c1 + s * (2.0 * c2 + 3.0 * s * c3),
            2.0 * c2 + 6.0 * s * c3,
            6.0 * c3,
        ]
    }
}

/// The propagators one pass has made, by their length: every span's
/// sub-step and whole steps share them ([`Grid`]), and so do spans whose
/// last sub-steps are equally long. Each is a pure function of its length,
/// so a shared one is the one that would have been made.
#[derive(Default)]
struct Propagators(Vec<(u64, Rc<Propagator>)>);

/// The most lengths a pass keeps: the shared ones come first, and every
/// contact switch adds a last sub-step of its own.
const KEPT_PROPAGATORS: usize = 64;

impl Propagators {
    fn over(&mut self, system: &MultiAxleSystem, length: f64) -> Rc<Propagator> {
        let key = length.to_bits();
        if let Some((_, made)) = self.0.iter().find(|(k, _)| *k == key) {
            return made.clone();
        }
        let made = Rc::new(Propagator::new(system, length));
        if self.0.len() < KEPT_PROPAGATORS {
            self.0.push((key, made.clone()));
        }
        made
    }
}

/// Scratch for one span's steps.
struct Stepper<'a> {
    system: &'a MultiAxleSystem,
    span: Span<'a>,
    /// Over one sub-step.
    propagator: Rc<Propagator>,
    /// Every length this pass has needed; the corrections need only a
    /// whole step's end.
    made: &'a mut Propagators,
    /// The sub-step, s.
    sub: f64,
    ground: Vec<Cubic>,
    modal: Vec<Cubic>,
    /// The sub-steps' end states `[q, v]`, one per node.
    nodes: Vec<f64>,
    end: Interface,
    trial: Interface,
    /// The interface one accepted step back in this span, and that step's
    /// length: the predictor's second point.
    prior: Interface,
    prior_step: Option<f64>,
    /// Scratch for an end state `[q, v]`.
    state: Vec<f64>,
    load_scale: f64,
}

impl<'a> Stepper<'a> {
    /// The states at the ends of `count` sub-steps from `(q, v)` under the
    /// interface going from `start` to `end`, into `nodes`.
    fn propagate(
        &mut self,
        (q, v): (&[f64], &[f64]),
        start: &Interface,
        end: &Interface,
        count: usize,
    ) {
        self.fit(start, end, count);
        self.sub_steps((q, v), count);
    }

    /// The interface's cubics over `count` sub-steps.
    fn fit(&mut self, start: &Interface, end: &Interface, count: usize) {
        let h = count as f64 * self.sub;
        for (c, (a, b)) in self
            .ground
            .iter_mut()
            .zip(start.ground.iter().zip(&end.ground))
        {
            *c = Cubic::hermite(*a, *b, h);
        }
        for (c, (a, b)) in self
            .modal
            .iter_mut()
            .zip(start.modal.iter().zip(&end.modal))
        {
            *c = Cubic::hermite(*a, *b, h);
        }
    }

    /// The state after the whole step of `count` sub-steps from `(q, v)` on
    /// the fitted cubics, into `end`.
    fn whole_step(&mut self, (q, v): (&[f64], &[f64]), count: usize, end: &mut [f64]) {
        let h = count as f64 * self.sub;
        let propagator = if count == 1 {
            self.propagator.clone()
        } else {
            self.made.over(self.system, h)
        };
        let dim = q.len();
        let mut start = std::mem::take(&mut self.nodes);
        start.clear();
        start.extend_from_slice(q);
        start.extend_from_slice(v);
        for (j, (step, cubic)) in propagator.modes.iter().zip(&self.modal).enumerate() {
            let (a, b) = (cubic.at(0.0), cubic.at(h));
            let (x, dx) = step.advance((q[j], v[j]), (a[0], a[1]), (b[0], b[1]));
            end[j] = x;
            end[dim + j] = dx;
        }
        advance_vehicle(self.system, &propagator, &self.ground, &start, end, 0.0);
        self.nodes = start;
    }

    /// The nodes of `count` sub-steps from `(q, v)` on the fitted cubics.
    fn sub_steps(&mut self, (q, v): (&[f64], &[f64]), count: usize) {
        let system = self.system;
        let (n, nv) = (system.modes(), system.vehicle_dofs);
        let dim = n + nv;
        let mut nodes = std::mem::take(&mut self.nodes);
        nodes.resize(2 * dim * (count + 1), 0.0);
        nodes[..dim].copy_from_slice(q);
        nodes[dim..2 * dim].copy_from_slice(v);
        for i in 0..count {
            let (s0, s1) = (i as f64 * self.sub, (i + 1) as f64 * self.sub);
            let (done, rest) = nodes.split_at_mut(2 * dim * (i + 1));
            let from = &done[2 * dim * i..];
            let to = &mut rest[..2 * dim];
            for (j, (step, cubic)) in self.propagator.modes.iter().zip(&self.modal).enumerate() {
                let (a, b) = (cubic.at(s0), cubic.at(s1));
                let (x, dx) = step.advance((from[j], from[dim + j]), (a[0], a[1]), (b[0], b[1]));
                to[j] = x;
                to[dim + j] = dx;
            }
            advance_vehicle(system, &self.propagator, &self.ground, from, to, s0);
        }
        self.nodes = nodes;
    }

    /// One step of `count` sub-steps from `(q, v)` at `t` with interface
    /// `start`: the converged end interface is left in `self.end`, the
    /// nodes in `self.nodes`. `false` when neither the corrections nor the
    /// direct solve converge.
    fn step(&mut self, t: f64, (q, v): (&[f64], &[f64]), start: &Interface, count: usize) -> bool {
        let h = count as f64 * self.sub;
        let prior = self.prior_step.map(|back| (&self.prior, back));
        predict(prior, start, h, &mut self.end);
        let mut last_change = f64::INFINITY;
        let mut converged = false;
        for _ in 0..MAX_CORRECTIONS {
            let change = self.correct(t + h, (q, v), start, count);
            if change <= CONVERGED {
                converged = true;
                break;
            }
            if change > CONTRACTION * last_change {
                break;
            }
            last_change = change;
        }
        if !converged {
            converged = self.solve_directly(t + h, (q, v), start, count);
        }
        if converged {
            let end = std::mem::take(&mut self.end);
            self.propagate((q, v), start, &end, count);
            self.end = end;
        }
        converged
    }

    /// One correction: the end interface re-evaluated at the end state the
    /// current one gives, into `self.end`; how far it moved, as a share of
    /// the load scale (0 for a pass without loads that stays at rest).
    fn correct(
        &mut self,
        t_end: f64,
        (q, v): (&[f64], &[f64]),
        start: &Interface,
        count: usize,
    ) -> f64 {
        let h = count as f64 * self.sub;
        let end = std::mem::take(&mut self.end);
        let mut trial = std::mem::take(&mut self.trial);
        self.map(t_end, (q, v), (start, &end), count, &mut trial);
        // A perturbation pass carries no static load: its own forces are
        // the scale.
        let largest = trial.force.iter().map(|f| f[0].abs()).fold(0.0, f64::max);
        let scale = self.load_scale.max(largest);
        let change = if scale > 0.0 {
            trial.change_from(&end, self.system, h, scale)
        } else {
            0.0
        };
        self.trial = end;
        self.end = trial;
        change
    }

    /// The interface at the end state that `start` and `end` give, into
    /// `out`.
    fn map(
        &mut self,
        t_end: f64,
        (q, v): (&[f64], &[f64]),
        (start, end): (&Interface, &Interface),
        count: usize,
        out: &mut Interface,
    ) {
        let dim = q.len();
        let mut state = std::mem::take(&mut self.state);
        state.resize(2 * dim, 0.0);
        self.fit(start, end, count);
        self.whole_step((q, v), count, &mut state);
        let (qe, ve) = state.split_at(dim);
        self.system.interface(&self.span, t_end, (qe, ve), out);
        self.state = state;
    }

    /// The end interface as the fixed point of [`Self::map`], which is
    /// affine in each wheel's `(g, g', F, F')` (the modal loads follow from
    /// the forces): Newton's step with the Jacobian by differences is exact
    /// up to rounding. For couplings too stiff for the corrections to
    /// contract (`../shared/INTEGRATOR.md`: "solve the interface system
    /// directly"). `true` when its result maps to itself.
    fn solve_directly(
        &mut self,
        t_end: f64,
        (q, v): (&[f64], &[f64]),
        start: &Interface,
        count: usize,
    ) -> bool {
        let h = count as f64 * self.sub;
        let template = self.end.clone();
        let z0 = template.packed();
        let m = z0.len();
        let mut image = template.clone();
        let mut guess = template.clone();
        self.map(t_end, (q, v), (start, &template), count, &mut image);
        let t0 = image.packed();
        let largest = template
            .force
            .iter()
            .map(|f| f[0].abs())
            .fold(0.0, f64::max);
        let steps = self.perturbations(h, self.load_scale.max(largest));
        let mut jacobian = DMatrix::<f64>::zeros(m, m);
        for i in 0..m {
            let mut z = z0.clone();
            z[i] += steps[i];
            guess.unpack(&z, self.system, &self.span);
            self.map(t_end, (q, v), (start, &guess), count, &mut image);
            for (r, (a, b)) in image.packed().iter().zip(&t0).enumerate() {
                jacobian[(r, i)] = (a - b) / steps[i];
            }
        }
        let lu = (DMatrix::<f64>::identity(m, m) - jacobian).lu();
        let (mut z, mut mapped) = (z0, t0);
        for _ in 0..NEWTON_ITERATIONS {
            let residual =
                nalgebra::DVector::from_iterator(m, mapped.iter().zip(&z).map(|(a, b)| a - b));
            let Some(delta) = lu.solve(&residual) else {
                return false;
            };
            for (zi, d) in z.iter_mut().zip(delta.iter()) {
                *zi += d;
            }
            guess.unpack(&z, self.system, &self.span);
            self.end = guess.clone();
            if self.correct(t_end, (q, v), start, count) <= SOLVED {
                return true;
            }
            mapped = self.end.packed();
        }
        false
    }

    /// Each packed component's difference step: a millionth of the force
    /// `scale`, through the tyre for the ground, over `h` for rates.
    fn perturbations(&self, h: f64, scale: f64) -> Vec<f64> {
        let force = 1e-6 * scale.max(f64::MIN_POSITIVE);
        self.system
            .wheels
            .iter()
            .flat_map(|wheel| {
                let ground = if wheel.stiffness > 0.0 {
                    force / wheel.stiffness
                } else {
                    1e-9
                };
                [ground, ground / h, force, force / h]
            })
            .collect()
    }
}

/// The vehicle over one propagator's length from `from` at `s0` into `to`.
fn advance_vehicle(
    system: &MultiAxleSystem,
    p: &Propagator,
    ground: &[Cubic],
    from: &[f64],
    to: &mut [f64],
    s0: f64,
) {
    let (n, nv) = (system.modes(), system.vehicle_dofs);
    if nv == 0 {
        return;
    }
    let dim = n + nv;
    // `[x; u; u'; u''; u''']`, `u = Σ_w e_w (k_w g_w + c_w g_w')`.
    let mut stacked = [0.0; 6 * super::MAX_VEHICLE_DOFS];
    let stacked = &mut stacked[..6 * nv];
    stacked[..nv].copy_from_slice(&from[n..dim]);
    stacked[nv..2 * nv].copy_from_slice(&from[dim + n..2 * dim]);
    for (wheel, cubic) in system.wheels.iter().zip(ground) {
        let g = cubic.at(s0);
        let pull: [f64; 4] = std::array::from_fn(|j| {
            let next = if j < 3 { g[j + 1] } else { 0.0 };
            wheel.stiffness * g[j] + wheel.damping * next
        });
        // A wheel's contact vector touches one or a few coordinates.
        let touched = wheel.contact.iter().enumerate().filter(|(_, e)| **e != 0.0);
        for (i, &e) in touched {
            for (j, pull) in pull.iter().enumerate() {
                stacked[(2 + j) * nv + i] += e * pull;
            }
        }
    }
    for r in 0..2 * nv {
        let x = dot4(&p.vehicle[r * 6 * nv..(r + 1) * 6 * nv], stacked);
        let (part, index) = if r < nv { (0, r) } else { (dim, r - nv) };
        to[part + n + index] = x;
    }
}

/// `Σ a_i b_i` in four interleaved sums, which the compiler keeps in
/// vector registers.
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let mut sums = [0.0; 4];
    let (chunks_a, chunks_b) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = chunks_a
        .remainder()
        .iter()
        .zip(chunks_b.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in chunks_a.zip(chunks_b) {
        for k in 0..4 {
            sums[k] += x[k] * y[k];
        }
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail
}

/// The end interface predicted from the start's: forces, grounds and modal
/// loads extrapolated on the cubic Hermite through the step before and
/// this one's start, or, at a span's first step, by their Taylor
/// expansion to the start's slopes.
fn predict(prior: Option<(&Interface, f64)>, start: &Interface, h: f64, out: &mut Interface) {
    out.clone_from(start);
    let extrapolate = |ends: &mut [[f64; 2]], before: Option<(&[[f64; 2]], f64)>| match before {
        Some((before, back)) => {
            for (end, a) in ends.iter_mut().zip(before) {
                let [value, slope, ..] = Cubic::hermite(*a, *end, back).at(back + h);
                *end = [value, slope];
            }
        }
        None => {
            for end in ends {
                end[0] += h * end[1];
            }
        }
    };
    extrapolate(
        &mut out.ground,
        prior.map(|(p, back)| (&p.ground[..], back)),
    );
    extrapolate(&mut out.force, prior.map(|(p, back)| (&p.force[..], back)));
    extrapolate(&mut out.modal, prior.map(|(p, back)| (&p.modal[..], back)));
}

/// Integrates `system` from rest as [`super::integrate_crossing`] does, by
/// exponential-Hermite steps of about `step` s seen as sub-steps of
/// `substep` s ([`Grid`]).
pub fn integrate(
    system: &MultiAxleSystem,
    step: f64,
    substep: f64,
    observer: &mut impl CrossingObserver,
) -> Result<CrossingEnd, RknError> {
    if !(step.is_finite() && step > 0.0 && substep.is_finite() && substep > 0.0) {
        return Err(RknError::InvalidInput {
            reason: "the exponential step and its sub-step must be positive and finite",
        });
    }
    let mut made = Propagators::default();
    drive(system, observer, &mut |span, interval, state, observer| {
        let lengths = (step, substep);
        integrate_span(
            system,
            (span, &mut made),
            interval,
            state,
            lengths,
            observer,
        )
    })
}

/// A span's sub-steps: `full` of `sub` s from its start, then the `last`
/// one to its end, of `[sub/2, 3 sub/2)` (or the whole span, when shorter).
/// Every pass's sub-step is the first pass's halved a whole number of
/// times, so a companion's sub-step ends hold its run's in every span that
/// starts at a boundary (not after a contact switch, which run and
/// companion find at slightly different times), and the estimate's window
/// compares the run's samples with the companion's own, not with its
/// interpolation between them. Only the last sub-step's
/// length is the span's own: the whole steps' propagators are shared
/// across spans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Whole sub-steps from the start.
    pub full: usize,
    /// Their length, s.
    pub sub: f64,
    /// The last sub-step's, s.
    pub last: f64,
}

impl Grid {
    /// The grid of sub-steps of `sub` s over `length` s.
    pub fn new(length: f64, sub: f64) -> Self {
        let n = (length / sub).floor();
        let rest = length - n * sub;
        match n as usize {
            0 => Self {
                full: 0,
                sub,
                last: length,
            },
            n if rest >= 0.5 * sub => Self {
                full: n,
                sub,
                last: rest,
            },
            n => Self {
                full: n - 1,
                sub,
                last: sub + rest,
            },
        }
    }
}

/// One span `[t0, t1]`: `(steps taken, stopped by the observer)`, the
/// state left in `(q, v)`.
fn integrate_span(
    system: &MultiAxleSystem,
    (span, made): (Span<'_>, &mut Propagators),
    (t0, t1): (f64, f64),
    (q, v): (&mut Vec<f64>, &mut Vec<f64>),
    (step, substep): (f64, f64),
    observer: &mut impl CrossingObserver,
) -> Result<(usize, bool), RknError> {
    let length = t1 - t0;
    if length <= 0.0 {
        return Ok((0, false));
    }
    // Off a deck at rest nothing the observer follows needs sub-steps.
    let reads = observer.reads_within(span.on, system.bridge_at_rest(q, v));
    let grid = Grid::new(length, if reads { substep } else { step });
    let weight: f64 = system.wheels.iter().map(|w| w.static_load.abs()).sum();
    let mut stepper = Stepper {
        system,
        span,
        propagator: made.over(system, grid.sub),
        made,
        sub: grid.sub,
        ground: vec![Cubic::default(); system.wheels.len()],
        modal: vec![Cubic::default(); system.modes()],
        nodes: Vec::new(),
        end: Interface::new(system),
        trial: Interface::new(system),
        prior: Interface::new(system),
        prior_step: None,
        state: Vec::new(),
        load_scale: weight / system.wheels.len().max(1) as f64,
    };
    let mut walk = Walk::new(system, &stepper.span, t0, (q, v));
    let mut per_step = ((step / grid.sub).round() as usize).clamp(1, grid.full.max(1));
    let mut done = 0;
    while done < grid.full {
        let count = per_step.min(grid.full - done);
        let times = |i: usize| t0 + (done + i) as f64 * grid.sub;
        match walk.step(&mut stepper, (q, v), (count, &times), observer)? {
            Taken::Stopped => return Ok((walk.steps, true)),
            Taken::Failed if count == 1 => {
                return Err(RknError::NotConverged { t: times(0) });
            }
            Taken::Failed => per_step = count / 2,
            Taken::Done => done += count,
        }
    }
    // The last sub-step alone, so that only its propagator is the span's own.
    stepper.sub = grid.last;
    stepper.propagator = stepper.made.over(system, grid.last);
    let from = t0 + grid.full as f64 * grid.sub;
    let times = |i: usize| if i == 0 { from } else { t1 };
    match walk.step(&mut stepper, (q, v), (1, &times), observer)? {
        Taken::Stopped => Ok((walk.steps, true)),
        Taken::Failed => Err(RknError::NotConverged { t: from }),
        Taken::Done => Ok((walk.steps, false)),
    }
}

/// What one step came to.
enum Taken {
    Done,
    /// The observer stopped the integration.
    Stopped,
    /// Neither the corrections nor the direct solve converged.
    Failed,
}

/// A span's progress: the interface and accelerations at the current
/// state, and the steps taken.
struct Walk {
    here: Interface,
    a0: Vec<f64>,
    a1: Vec<f64>,
    steps: usize,
}

impl Walk {
    fn new(system: &MultiAxleSystem, span: &Span<'_>, t0: f64, (q, v): (&[f64], &[f64])) -> Self {
        let mut here = Interface::new(system);
        system.interface(span, t0, (q, v), &mut here);
        let mut a0 = vec![0.0; q.len()];
        system.accel_with(span, t0, q, v, &mut a0);
        Self {
            here,
            a0,
            a1: vec![0.0; q.len()],
            steps: 0,
        }
    }

    /// One step of `count` sub-steps whose ends are at `times(0..=count)`,
    /// each shown to `observer`; the state left in `(q, v)`.
    fn step(
        &mut self,
        stepper: &mut Stepper<'_>,
        (q, v): (&mut Vec<f64>, &mut Vec<f64>),
        (count, times): (usize, &dyn Fn(usize) -> f64),
        observer: &mut impl CrossingObserver,
    ) -> Result<Taken, RknError> {
        let system = stepper.system;
        let dim = q.len();
        if !stepper.step(times(0), (q, v), &self.here, count) {
            return Ok(Taken::Failed);
        }
        self.steps += 1;
        for i in 1..=count {
            let node = &stepper.nodes[2 * dim * i..2 * dim * (i + 1)];
            let prior = &stepper.nodes[2 * dim * (i - 1)..2 * dim * i];
            let at = times(i);
            system.accel_with(&stepper.span, at, &node[..dim], &node[dim..], &mut self.a1);
            if self.a1.iter().chain(node).any(|x| !x.is_finite()) {
                return Err(RknError::NonFinite { t: at });
            }
            let flow = observer.observe(&Step {
                t0: times(i - 1),
                t1: at,
                q0: &prior[..dim],
                v0: &prior[dim..],
                a0: &self.a0,
                q1: &node[..dim],
                v1: &node[dim..],
                a1: &self.a1,
            });
            std::mem::swap(&mut self.a0, &mut self.a1);
            if flow == Flow::Stop {
                q.copy_from_slice(&node[..dim]);
                v.copy_from_slice(&node[dim..]);
                return Ok(Taken::Stopped);
            }
        }
        let last = &stepper.nodes[2 * dim * count..2 * dim * (count + 1)];
        q.copy_from_slice(&last[..dim]);
        v.copy_from_slice(&last[dim..]);
        std::mem::swap(&mut self.here, &mut stepper.end);
        std::mem::swap(&mut stepper.prior, &mut stepper.end);
        stepper.prior_step = Some(count as f64 * stepper.sub);
        Ok(Taken::Done)
    }
}

#[cfg(test)]
mod tests {
    use super::Grid;

    /// Every span's grid is whole sub-steps and a last one of
    /// `[sub/2, 3 sub/2)` that ends it, and a halved pass's nodes hold
    /// every node of its run, whatever the span's length. Counting each
    /// pass's sub-steps as `ceil(L/s)`, the rule before, would not nest
    /// on about half of them.
    #[test]
    fn a_halved_pass_holds_every_node_of_its_run() {
        let base = 1.6e-3;
        let mut unnested = 0;
        for i in 1..=400 {
            let length = 0.137 * i as f64 / 7.0;
            let nodes = |grid: Grid| -> Vec<f64> {
                let mut t: Vec<f64> = (0..=grid.full).map(|j| j as f64 * grid.sub).collect();
                t.push(length);
                t
            };
            let run = Grid::new(length, base);
            assert!(run.last >= 0.5 * base && run.last < 1.5 * base, "{run:?}");
            let end = run.full as f64 * run.sub + run.last;
            assert!(
                (end - length).abs() <= 1e-12 * length,
                "{run:?} over {length}"
            );
            let companion = nodes(Grid::new(length, 0.5 * base));
            for t in nodes(run) {
                assert!(
                    companion.contains(&t),
                    "{t} of {length} not in the companion"
                );
            }
            let own = |s: f64| (length / s).ceil() as usize;
            unnested += usize::from(own(0.5 * base) != 2 * own(base));
        }
        assert!(unnested > 100, "{unnested} of 400 would not nest");
        // Shorter than a sub-step: one.
        let short = Grid::new(1e-4, base);
        assert_eq!((short.full, short.last), (0, 1e-4));
    }
}
