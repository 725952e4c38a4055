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

/// One mode's response at every sample: `Φ`, `Φ'` and `Φ − g/p²`.
struct ModeResponse {
    phi: Vec<f64>,
    rate: Vec<f64>,
    dynamic: Vec<f64>,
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
        let forces: Vec<Vec<f64>> = (0..wheels)
            .map(|w| {
                (0..samples)
                    .map(|s| history.forces[s * wheels + w])
                    .collect()
            })
            .collect();
        let harmonics: Vec<usize> = modes.wavenumber.iter().map(|&k| trig.harmonic(k)).collect();
        let responses = respond(
            crossing,
            (modes, zeta, &harmonics),
            &trig,
            &forces,
            &history.t,
        );
        for (j, response) in responses.iter().enumerate() {
            let mode = (modes, j, harmonics[j]);
            probe.importance[j] = probe.add_mode(crossing, mode, &trig, response, scales);
        }
        probe
    }

    /// Adds mode `j`'s response to the shifts and direct parts; returns its
    /// largest share of a scale.
    fn add_mode(
        &mut self,
        crossing: &Crossing,
        (modes, j, h): (&LaneModes, usize, usize),
        trig: &WheelTrig,
        response: &ModeResponse,
        scales: &ProbeScales,
    ) -> f64 {
        let system = &crossing.system;
        let speed_k = system.speed * modes.wavenumber[j];
        let mut share: f64 = 0.0;
        for (w, wheel) in system.wheels.iter().enumerate() {
            let y = modes.shape[crossing.lane_of_wheel[w]][j];
            let (sines, cosines) = trig.column(w, h);
            let (d, d_rate) = &mut self.shift[w];
            let per_load = 1.0 / scales.wheels[w];
            let mut largest: f64 = 0.0;
            for s in 0..response.phi.len() {
                let (phi, rate) = (response.phi[s], response.rate[s]);
                let shift = y * sines[s] * phi;
                let shift_rate = y * (sines[s] * rate + speed_k * cosines[s] * phi);
                d[s] += shift;
                d_rate[s] += shift_rate;
                largest = largest.max((wheel.stiffness * shift + wheel.damping * shift_rate).abs());
            }
            share = share.max(largest * per_load);
        }
        for i in 0..self.direct.len() {
            let (sw, sm) = (modes.deflection_shape[i][j], modes.moment_shape[i][j]);
            let (dw, dm) = &mut self.direct[i];
            let mut largest: f64 = 0.0;
            for (s, &dynamic) in response.dynamic.iter().enumerate() {
                dw[s] += dynamic * sw;
                dm[s] += dynamic * sm;
                largest = largest.max(dynamic.abs());
            }
            let (per_w, per_m) = (sw.abs() / scales.points[i].0, sm.abs() / scales.points[i].1);
            share = share.max(largest * per_w.max(per_m));
        }
        share
    }

    /// `(d_w, d_w')` of wheel `w` at `t`, linear between samples.
    pub fn shift_at(&self, w: usize, t: f64) -> (f64, f64) {
        let (d, rate) = &self.shift[w];
        self.between(t, d, rate)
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

/// Every added mode driven from rest by `forces` (`[wheel][sample]`) at
/// `times`, exactly for a forcing linear between samples. The modes are
/// advanced together, sample by sample, each step a real 2×2 map of
/// `(Φ, Φ')` and the forcing's ends ([`Propagators`]): independent
/// multiply-adds across the modes rather than one mode's chain of
/// dependent ones.
fn respond(
    crossing: &Crossing,
    (modes, zeta, harmonics): (&LaneModes, &[f64], &[usize]),
    trig: &WheelTrig,
    forces: &[Vec<f64>],
    times: &[f64],
) -> Vec<ModeResponse> {
    let (count, samples) = (modes.len(), times.len());
    let forcing = modal_forcing(crossing, (modes, harmonics), trig, forces, samples);
    let oscillators: Vec<Oscillator> = (0..count)
        .map(|j| Oscillator {
            frequency: modes.omega[j],
            damping: zeta[j],
        })
        .collect();
    let mut cache = PropagatorCache::default();
    // `[sample][mode]`, as the modes advance together.
    let (mut phi, mut rate) = (vec![0.0; samples * count], vec![0.0; samples * count]);
    for s in 1..samples {
        let (done, next) = phi.split_at_mut(s * count);
        let (done_rate, next_rate) = rate.split_at_mut(s * count);
        let (x0, v0) = (&done[(s - 1) * count..], &done_rate[(s - 1) * count..]);
        let (x1, v1) = (&mut next[..count], &mut next_rate[..count]);
        let dt = times[s] - times[s - 1];
        if dt <= 0.0 {
            // A jump of the force: the state carries over.
            x1.copy_from_slice(x0);
            v1.copy_from_slice(v0);
            continue;
        }
        let f = (
            &forcing[(s - 1) * count..s * count],
            &forcing[s * count..(s + 1) * count],
        );
        cache.get(&oscillators, dt).advance((x0, v0), f, (x1, v1));
    }
    (0..count)
        .map(|j| {
            let p2 = modes.omega[j] * modes.omega[j];
            let column = |a: &[f64]| (0..samples).map(|s| a[s * count + j]).collect::<Vec<_>>();
            let phi_j = column(&phi);
            let dynamic = (0..samples)
                .map(|s| phi_j[s] - forcing[s * count + j] / p2)
                .collect();
            ModeResponse {
                rate: column(&rate),
                phi: phi_j,
                dynamic,
            }
        })
        .collect()
}

/// `g_j = Σ_w (L_jw / M_j) sin(k_j x_w) F_w` at every sample, `[sample][mode]`.
fn modal_forcing(
    crossing: &Crossing,
    (modes, harmonics): (&LaneModes, &[usize]),
    trig: &WheelTrig,
    forces: &[Vec<f64>],
    samples: usize,
) -> Vec<f64> {
    let count = modes.len();
    let mut forcing = vec![0.0; samples * count];
    let mut own = vec![0.0; samples];
    for (j, &h) in harmonics.iter().enumerate() {
        own.fill(0.0);
        for (w, force) in forces.iter().enumerate() {
            let load = modes.load[crossing.lane_of_wheel[w]][j] / modes.modal_mass[j];
            let (sines, _) = trig.column(w, h);
            for ((g, f), sin) in own.iter_mut().zip(force).zip(sines) {
                *g += load * sin * f;
            }
        }
        for (s, g) in own.iter().enumerate() {
            forcing[s * count + j] = *g;
        }
    }
    forcing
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

    /// Wheel `w`'s sines and cosines of harmonic `h` at every sample.
    fn column(&self, w: usize, h: usize) -> (&[f64], &[f64]) {
        let (s, c) = &self.columns[h][w];
        (s, c)
    }
}
