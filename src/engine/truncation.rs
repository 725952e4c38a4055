//! The modal truncation estimate: how far the reported peaks would move if
//! the bridge kept more modes.
//!
//! A richer basis adds the modes `O` beyond the retained ones `R`. To first
//! order in their coupling, they change a crossing in two ways:
//!
//! 1. **Their own inertia at the points.** Driven by the run's wheel forces,
//!    each added mode obeys `Φ_j'' + 2ζ_j p_j Φ_j' + p_j² Φ_j = g_j(t)`,
//!    `g_j = Σ_w L_jw sin(k_j x_w) F_w`, and adds `(Φ_j − g_j/p_j²) S_ij` to
//!    the mode-acceleration response at point `i` (its static part is in the
//!    static lines already, eqs. 9-15 of the seed).
//! 2. **The deck under the wheels moves more**, by
//!    `d_w = Σ_{j∈O} Y_j(c_w) sin(k_j x_w) Φ_j`, which changes the wheel
//!    forces and, through them, every quantity.
//!
//! So the probe integrates the added modes exactly on the run's force
//! history ([`rkn::oscillator`], the forcing linear between samples), then
//! reruns the crossing at the reported step with the deck under each wheel
//! shifted by `d_w` and the points' responses by their direct part. The
//! estimate is [`SAFETY`] times the largest change of a peak over its
//! scale (`docs/model.md` §8.3). It is first order: the added modes are
//! driven by the retained model's forces, which the richer one changes by
//! the estimate itself. The added modes are the harmonics up to
//! `max(2 m_max, m_max + 3)` along the span with up to `max(2n, n + 3)`
//! modes each, or for the beam the next `max(N, 3)` harmonics. It measures
//! the change to that richer set only: a modal series that converges
//! slowly and not monotonically (a moment near a wheel that drops off an
//! unenveloped joint) can move again beyond it.

use super::crossing::Crossing;
use crate::bridge::{LaneModes, ModeId};
use crate::config::{BridgeModel, Scenario};
use rkn::oscillator::Oscillator;

/// The estimate's multiple of the probed change: it covers the first-order
/// probe's neglect of the added modes' own effect on the forces and on the
/// peaks' times (on random configs the probe caught as little as 0.48 of
/// the change to the richer set; `tests/defaults.rs`).
pub const SAFETY: f64 = 3.0;

/// The modes the probe adds to `retained` (`docs/model.md` §8.3).
pub fn probe_modes(scenario: &Scenario, retained: &[ModeId]) -> Vec<ModeId> {
    let top = retained.iter().map(|id| id.0).max().unwrap_or(1);
    let candidates: Vec<ModeId> = match scenario.model {
        BridgeModel::Plate => {
            let n = retained.iter().map(|id| id.1).max().unwrap_or(1);
            let (harmonics, per_harmonic) = ((2 * top).max(top + 3), (2 * n).max(n + 3));
            (1..=harmonics)
                .flat_map(|m| (1..=per_harmonic).map(move |k| (m, k)))
                .collect()
        }
        BridgeModel::Beam => {
            let extra = top.max(3);
            (1..=top + extra).map(|m| (m, 1)).collect()
        }
    };
    candidates
        .into_iter()
        .filter(|id| !retained.contains(id))
        .collect()
}

/// What the run's reported pass leaves for the probe: every wheel's force
/// at every sample, with whether it was on the deck, and every followed
/// quantity there.
#[derive(Debug, Clone, Default)]
pub struct ForceHistory {
    /// The sample times, ascending (repeated where the force jumps).
    pub t: Vec<f64>,
    /// `[sample][wheel]`: the contact force, 0 off the deck.
    pub forces: Vec<f64>,
    /// `[sample][quantity]`: the followed quantities, in the crossing's
    /// layout order (`NaN` where one is not defined).
    pub values: Vec<f64>,
}

impl ForceHistory {
    /// Notes the forces on the deck and the quantities at `t`.
    pub fn push(&mut self, t: f64, on: &[bool], forces: &[f64], values: &[f64]) {
        self.t.push(t);
        let on_deck = forces
            .iter()
            .zip(on)
            .map(|(&f, &on)| if on { f } else { 0.0 });
        self.forces.extend(on_deck);
        self.values.extend_from_slice(values);
    }

    /// Quantity `k` of `count` at `t`, linear between samples (the later of
    /// two samples at one instant).
    pub fn value_at(&self, k: usize, count: usize, t: f64) -> f64 {
        let n = self.t.len();
        let value = |s: usize| self.values[s * count + k];
        match self.t.partition_point(|&s| s <= t) {
            0 => value(0),
            a if a == n => value(n - 1),
            a => {
                let (i, j) = (a - 1, a);
                let (ti, tj) = (self.t[i], self.t[j]);
                let u = if tj > ti { (t - ti) / (tj - ti) } else { 1.0 };
                value(i) + u * (value(j) - value(i))
            }
        }
    }
}

/// The added modes' response at every sample of the history.
#[derive(Debug, Default)]
pub struct Probe {
    /// The sample times.
    pub t: Vec<f64>,
    /// `[wheel][sample]`: how much further the deck under the wheel has
    /// moved down, `d_w`, and how fast, `d_w'`.
    pub shift: Vec<(Vec<f64>, Vec<f64>)>,
    /// `[point][sample]`: the added modes' own inertia at the point,
    /// `(ΔW, ΔM)`.
    pub direct: Vec<(Vec<f64>, Vec<f64>)>,
    /// Per added mode, the largest share of a scale it moves on its own:
    /// its inertia at a point over that point's scale, or the force its
    /// deck motion puts through a wheel's spring and damper over the
    /// axle's static load. For choosing modes, not an estimate.
    pub importance: Vec<f64>,
    /// Where the last lookup found its time: lookups come in time order,
    /// so the next is almost always there or just after.
    hint: std::sync::atomic::AtomicUsize,
}

impl Clone for Probe {
    fn clone(&self) -> Self {
        Self {
            t: self.t.clone(),
            shift: self.shift.clone(),
            direct: self.direct.clone(),
            importance: self.importance.clone(),
            hint: std::sync::atomic::AtomicUsize::new(0),
        }
    }
}

/// What the probe judges one mode's importance against: each point's
/// deflection and moment scales, and each wheel's axle load.
#[derive(Debug, Clone)]
pub struct ProbeScales {
    /// `[point]`: `(W, M)`.
    pub points: Vec<(f64, f64)>,
    /// `[wheel]`: its axle's static load.
    pub wheels: Vec<f64>,
}

impl Probe {
    /// The added modes `modes` (damping ratios `zeta`) driven by `history`
    /// on `crossing`'s wheels.
    pub fn new(
        crossing: &Crossing,
        (modes, zeta): (&LaneModes, &[f64]),
        history: &ForceHistory,
        scales: &ProbeScales,
    ) -> Self {
        let wheels = crossing.system.wheels.len();
        let points = crossing.deck.points.len();
        let samples = history.t.len();
        let zeros = || (vec![0.0; samples], vec![0.0; samples]);
        let mut probe = Self {
            t: history.t.clone(),
            shift: (0..wheels).map(|_| zeros()).collect(),
            direct: (0..points).map(|_| zeros()).collect(),
            importance: vec![0.0; modes.len()],
            hint: std::sync::atomic::AtomicUsize::new(0),
        };
        let trig = WheelTrig::new(crossing, &modes.wavenumber, &history.t);
        let mut added = AddedModes::new(crossing, (modes, zeta), &trig, scales);
        for s in 0..samples {
            added.advance_to(s, history, &trig);
            probe.add_sample(s, &mut added, &trig);
        }
        probe.importance = added.share;
        probe
    }

    /// Adds the added modes' response at sample `s` to the shifts and the
    /// direct parts, and notes each mode's share of a scale.
    fn add_sample(&mut self, s: usize, added: &mut AddedModes<'_>, trig: &WheelTrig) {
        let (x, rate) = (&added.x, &added.v);
        for (w, (d, d_rate)) in self.shift.iter_mut().enumerate() {
            let (stiffness, damping, per_load, shape) = added.wheels[w];
            let (mut shift, mut shift_rate) = (0.0, 0.0);
            trig.wheel_at(w, s, &mut added.trig_now);
            for (j, share) in added.share.iter_mut().enumerate() {
                let (sin, cos) = added.trig_now[added.harmonics[j]];
                let one = shape[j] * sin * x[j];
                let one_rate = shape[j] * (sin * rate[j] + added.speed_k[j] * cos * x[j]);
                shift += one;
                shift_rate += one_rate;
                *share = share.max((stiffness * one + damping * one_rate).abs() * per_load);
            }
            d[s] = shift;
            d_rate[s] = shift_rate;
        }
        // Each mode's dynamic part once per sample, and its share over every
        // point at once: `|d|·max_i per_ij` is `max_i |d|·per_ij` exactly,
        // as rounding is monotone. Each point's sums keep their order.
        for (j, share) in added.share.iter_mut().enumerate() {
            let dynamic = x[j] - added.g1[j] / added.p2[j];
            added.dynamic[j] = dynamic;
            *share = share.max(dynamic.abs() * added.per_mode[j]);
        }
        // Four points at once: independent sums, each in its mode order.
        let (deflection, moment) = (&added.modes.deflection_shape, &added.modes.moment_shape);
        for (chunk, direct) in self.direct.chunks_mut(4).enumerate() {
            let first = 4 * chunk;
            let mut sums = [[0.0; 2]; 4];
            for (j, dynamic) in added.dynamic.iter().enumerate() {
                for (c, sum) in sums.iter_mut().enumerate().take(direct.len()) {
                    sum[0] += dynamic * deflection[first + c][j];
                    sum[1] += dynamic * moment[first + c][j];
                }
            }
            for ((dw, dm), sum) in direct.iter_mut().zip(sums) {
                dw[s] = sum[0];
                dm[s] = sum[1];
            }
        }
    }

    /// `(d_w, d_w')` of wheel `w` at `t`, linear between samples.
    pub fn shift_at(&self, w: usize, t: f64) -> (f64, f64) {
        let (d, rate) = &self.shift[w];
        self.between(t, d, rate)
    }

    /// `d_w''` of wheel `w` at `t`: the slope of its rate, which is linear
    /// between samples (0 outside them).
    pub fn shift_acceleration(&self, w: usize, t: f64) -> f64 {
        let rate = &self.shift[w].1;
        let n = self.t.len();
        let after = self.after(t);
        if after == 0 || after == n {
            return 0.0;
        }
        let (ti, tk) = (self.t[after - 1], self.t[after]);
        if tk > ti {
            (rate[after] - rate[after - 1]) / (tk - ti)
        } else {
            0.0
        }
    }

    /// `(ΔW, ΔM)` at point `i` at `t`, linear between samples (the later of
    /// two samples at one instant).
    pub fn direct_at(&self, i: usize, t: f64) -> (f64, f64) {
        let (w, m) = &self.direct[i];
        self.between(t, w, m)
    }

    fn between(&self, t: f64, a: &[f64], b: &[f64]) -> (f64, f64) {
        let n = self.t.len();
        if n == 0 {
            return (0.0, 0.0);
        }
        let after = self.after(t);
        if after == 0 {
            return (a[0], b[0]);
        }
        if after == n {
            return (a[n - 1], b[n - 1]);
        }
        let (i, k) = (after - 1, after);
        let (ti, tk) = (self.t[i], self.t[k]);
        let u = if tk > ti { (t - ti) / (tk - ti) } else { 1.0 };
        (a[i] + u * (a[k] - a[i]), b[i] + u * (b[k] - b[i]))
    }
}

impl Probe {
    /// The first sample after `t` (`n` if none): from the last lookup's,
    /// walking a few samples, else by bisection.
    fn after(&self, t: f64) -> usize {
        use std::sync::atomic::Ordering::Relaxed;
        let times = &self.t;
        let n = times.len();
        let mut i = self.hint.load(Relaxed).min(n);
        let fits = |i: usize| (i == 0 || times[i - 1] <= t) && (i == n || times[i] > t);
        for _ in 0..4 {
            if fits(i) {
                self.hint.store(i, Relaxed);
                return i;
            }
            i = if i < n && times[i] <= t {
                i + 1
            } else {
                i.saturating_sub(1)
            };
        }
        let found = times.partition_point(|&s| s <= t);
        self.hint.store(found, Relaxed);
        found
    }
}

/// The added modes driven from rest by the history's wheel forces,
/// exactly for a forcing linear between samples, advanced together sample
/// by sample, each step a real 2×2 map of `(Φ, Φ')` and the forcing's ends
/// ([`Propagators`]): independent multiply-adds across the modes rather
/// than one mode's chain of dependent ones, and no history of their own.
struct AddedModes<'a> {
    modes: &'a LaneModes,
    oscillators: Vec<Oscillator>,
    cache: PropagatorCache,
    harmonics: Vec<usize>,
    /// `p_j²` and `v k_j`.
    p2: Vec<f64>,
    speed_k: Vec<f64>,
    /// Per wheel: its stiffness, damping, inverse axle load and lane shape
    /// `Y_j(c_w)`; per wheel, `L_jw / M_j`.
    wheels: Vec<(f64, f64, f64, &'a [f64])>,
    loads: Vec<Vec<f64>>,
    /// `[mode]`: the largest over the points of `|S_ij|` over the point's
    /// deflection and moment scales.
    per_mode: Vec<f64>,
    /// Scratch: each mode's dynamic part `Φ_j − g_j/p_j²` at the sample.
    dynamic: Vec<f64>,
    /// The state now and the forcing at the last and this sample.
    x: Vec<f64>,
    v: Vec<f64>,
    g0: Vec<f64>,
    g1: Vec<f64>,
    /// Scratch for the next state.
    next: (Vec<f64>, Vec<f64>),
    /// The time reached, and each mode's largest share of a scale.
    at: Option<f64>,
    share: Vec<f64>,
    /// One wheel's `(sin, cos)` of each harmonic at the current sample.
    trig_now: Vec<(f64, f64)>,
}

impl<'a> AddedModes<'a> {
    fn new(
        crossing: &'a Crossing,
        (modes, zeta): (&'a LaneModes, &[f64]),
        trig: &WheelTrig,
        scales: &ProbeScales,
    ) -> Self {
        let count = modes.len();
        let system = &crossing.system;
        let wheels = system
            .wheels
            .iter()
            .enumerate()
            .map(|(w, wheel)| {
                let shape = &modes.shape[crossing.lane_of_wheel[w]][..];
                (
                    wheel.stiffness,
                    wheel.damping,
                    1.0 / scales.wheels[w],
                    shape,
                )
            })
            .collect();
        let loads = (0..system.wheels.len())
            .map(|w| {
                let load = &modes.load[crossing.lane_of_wheel[w]];
                (0..count).map(|j| load[j] / modes.modal_mass[j]).collect()
            })
            .collect();
        let per_mode = (0..count)
            .map(|j| {
                scales
                    .points
                    .iter()
                    .enumerate()
                    .map(|(i, &(w, m))| {
                        let (sw, sm) = (modes.deflection_shape[i][j], modes.moment_shape[i][j]);
                        (sw.abs() / w).max(sm.abs() / m)
                    })
                    .fold(f64::NAN, f64::max)
            })
            .collect();
        Self {
            modes,
            oscillators: (0..count)
                .map(|j| Oscillator {
                    frequency: modes.omega[j],
                    damping: zeta[j],
                })
                .collect(),
            cache: PropagatorCache::default(),
            harmonics: modes.wavenumber.iter().map(|&k| trig.harmonic(k)).collect(),
            p2: modes.omega.iter().map(|p| p * p).collect(),
            speed_k: modes.wavenumber.iter().map(|k| system.speed * k).collect(),
            wheels,
            loads,
            per_mode,
            dynamic: vec![0.0; count],
            x: vec![0.0; count],
            v: vec![0.0; count],
            g0: vec![0.0; count],
            g1: vec![0.0; count],
            next: (vec![0.0; count], vec![0.0; count]),
            at: None,
            share: vec![0.0; count],
            trig_now: vec![(0.0, 0.0); trig.harmonics.len()],
        }
    }

    /// Advances to sample `s` (the next), where the forcing becomes `g1`;
    /// across a jump of the force (two samples at one time) the state
    /// carries over.
    fn advance_to(&mut self, s: usize, history: &ForceHistory, trig: &WheelTrig) {
        std::mem::swap(&mut self.g0, &mut self.g1);
        self.g1.fill(0.0);
        let wheels = self.wheels.len();
        for (w, load) in self.loads.iter().enumerate() {
            let force = history.forces[s * wheels + w];
            trig.wheel_at(w, s, &mut self.trig_now);
            for (j, g) in self.g1.iter_mut().enumerate() {
                *g += load[j] * self.trig_now[self.harmonics[j]].0 * force;
            }
        }
        let t = history.t[s];
        if let Some(before) = self.at
            && t > before
        {
            let step = self.cache.get(&self.oscillators, t - before);
            let (x1, v1) = (&mut self.next.0, &mut self.next.1);
            step.advance((&self.x, &self.v), (&self.g0, &self.g1), (x1, v1));
            std::mem::swap(&mut self.x, &mut self.next.0);
            std::mem::swap(&mut self.v, &mut self.next.1);
        }
        self.at = Some(t);
    }
}

/// One step's exact map for every mode:
/// `(Φ, Φ')₁ = A (Φ, Φ')₀ + B (g₀, g₁)`, the columns of `A` and `B` read
/// off [`rkn::oscillator::LinearStep::advance`] (linear in the state and the forcing), one
/// array per entry across the modes.
struct Propagators {
    length: f64,
    a: [Vec<f64>; 4],
    b: [Vec<f64>; 4],
}

impl Propagators {
    fn new(oscillators: &[Oscillator], length: f64) -> Self {
        let mut a: [Vec<f64>; 4] = Default::default();
        let mut b: [Vec<f64>; 4] = Default::default();
        for oscillator in oscillators {
            let step = oscillator.step(length);
            let columns = [
                step.advance((1.0, 0.0), (0.0, 0.0)),
                step.advance((0.0, 1.0), (0.0, 0.0)),
                step.advance((0.0, 0.0), (1.0, 0.0)),
                step.advance((0.0, 0.0), (0.0, 1.0)),
            ];
            for (k, (x, v)) in columns[..2].iter().enumerate() {
                a[k].push(*x);
                a[k + 2].push(*v);
            }
            for (k, (x, v)) in columns[2..].iter().enumerate() {
                b[k].push(*x);
                b[k + 2].push(*v);
            }
        }
        Self { length, a, b }
    }

    /// Every mode's state after the step, from `(x0, v0)` under the
    /// forcing's ends `f`.
    fn advance(
        &self,
        (x0, v0): (&[f64], &[f64]),
        (f0, f1): (&[f64], &[f64]),
        (x1, v1): (&mut [f64], &mut [f64]),
    ) {
        let [axx, axv, avx, avv] = &self.a;
        let [bx0, bx1, bv0, bv1] = &self.b;
        for j in 0..x1.len() {
            let (x, v, g0, g1) = (x0[j], v0[j], f0[j], f1[j]);
            x1[j] = axx[j] * x + axv[j] * v + bx0[j] * g0 + bx1[j] * g1;
            v1[j] = avx[j] * x + avv[j] * v + bv0[j] * g0 + bv1[j] * g1;
        }
    }
}

/// The propagators of the few step lengths a history has (its regular
/// spacing and the pieces breakpoints cut), each made once.
#[derive(Default)]
struct PropagatorCache {
    made: Vec<Propagators>,
    last: usize,
}

impl PropagatorCache {
    /// Kept at most: a history with more distinct lengths makes the rest
    /// anew.
    const KEPT: usize = 16;

    fn get(&mut self, oscillators: &[Oscillator], dt: f64) -> &Propagators {
        let same = |p: &Propagators| (p.length - dt).abs() <= 1e-14 * dt;
        if !self.made.get(self.last).is_some_and(same) {
            self.last = match self.made.iter().position(same) {
                Some(k) => k,
                None => {
                    if self.made.len() == Self::KEPT {
                        self.made.pop();
                    }
                    self.made.push(Propagators::new(oscillators, dt));
                    self.made.len() - 1
                }
            };
        }
        &self.made[self.last]
    }
}

/// `(sin k x_w, cos k x_w)` of every wheel on the deck at every sample, for
/// each distinct wavenumber; `(0, 0)` off the deck, where a wheel neither
/// loads nor reads the modes. Stored `[harmonic][wheel][sample]`.
struct WheelTrig {
    harmonics: Vec<f64>,
    columns: Vec<Vec<(Vec<f64>, Vec<f64>)>>,
}

impl WheelTrig {
    fn new(crossing: &Crossing, wavenumbers: &[f64], times: &[f64]) -> Self {
        let system = &crossing.system;
        let mut harmonics = wavenumbers.to_vec();
        harmonics.sort_by(f64::total_cmp);
        harmonics.dedup();
        let columns = harmonics
            .iter()
            .map(|&k| {
                system
                    .wheels
                    .iter()
                    .map(|wheel| {
                        times
                            .iter()
                            .map(|&t| {
                                let x = system.wheel_position(wheel, t);
                                if x > 0.0 && x < system.span {
                                    (k * x).sin_cos()
                                } else {
                                    (0.0, 0.0)
                                }
                            })
                            .unzip()
                    })
                    .collect()
            })
            .collect();
        Self { harmonics, columns }
    }

    /// The index of wavenumber `k`.
    fn harmonic(&self, k: f64) -> usize {
        self.harmonics
            .iter()
            .position(|&h| h == k)
            .expect("every probed wavenumber is listed")
    }

    /// Wheel `w`'s `(sin, cos)` of every harmonic at sample `s`, into `out`.
    fn wheel_at(&self, w: usize, s: usize, out: &mut [(f64, f64)]) {
        for (value, column) in out.iter_mut().zip(&self.columns) {
            let (sines, cosines) = &column[w];
            *value = (sines[s], cosines[s]);
        }
    }
}
