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
//! `max(2 m_max, m_max + 2)` along the span with up to `2 n` modes each, or
//! for the beam the next `max(N, 2)` harmonics.

use super::crossing::Crossing;
use crate::bridge::{LaneModes, ModeId};
use crate::config::{BridgeModel, Scenario};
use rkn::oscillator::{LinearStep, Oscillator};

/// The estimate's multiple of the probed change: it covers the first-order
/// probe's neglect of the added modes' own effect on the forces, and the
/// modes beyond the richer set, whose contributions fall off with their
/// frequency.
pub const SAFETY: f64 = 2.0;

/// The modes the probe adds to `retained` (`docs/model.md` §8.3).
pub fn probe_modes(scenario: &Scenario, retained: &[ModeId]) -> Vec<ModeId> {
    let top = retained.iter().map(|id| id.0).max().unwrap_or(1);
    let candidates: Vec<ModeId> = match scenario.model {
        BridgeModel::Plate => {
            let n = retained.iter().map(|id| id.1).max().unwrap_or(1);
            let harmonics = (2 * top).max(top + 2);
            (1..=harmonics)
                .flat_map(|m| (1..=2 * n).map(move |k| (m, k)))
                .collect()
        }
        BridgeModel::Beam => {
            let extra = top.max(2);
            (1..=top + extra).map(|m| (m, 1)).collect()
        }
    };
    candidates
        .into_iter()
        .filter(|id| !retained.contains(id))
        .collect()
}

/// What the run's reported pass leaves for the probe: every wheel's force
/// at every sample, with whether it was on the deck.
#[derive(Debug, Clone, Default)]
pub struct ForceHistory {
    /// The sample times, ascending (repeated where the force jumps).
    pub t: Vec<f64>,
    /// `[sample][wheel]`: the contact force, 0 off the deck.
    pub forces: Vec<f64>,
}

impl ForceHistory {
    /// Notes the forces on the deck at `t`.
    pub fn push(&mut self, t: f64, on: &[bool], forces: &[f64]) {
        self.t.push(t);
        self.forces.extend(
            forces
                .iter()
                .zip(on)
                .map(|(&f, &on)| if on { f } else { 0.0 }),
        );
    }
}

/// The added modes' response at every sample of the history.
#[derive(Debug, Clone, Default)]
pub struct Probe {
    /// The sample times.
    pub t: Vec<f64>,
    /// `[sample][wheel]`: `(d_w, d_w')`, how much further the deck under the
    /// wheel has moved down, and how fast.
    pub shift: Vec<(f64, f64)>,
    /// `[sample][point]`: `(ΔW, ΔM)`, the added modes' own inertia at the
    /// points.
    pub direct: Vec<(f64, f64)>,
    /// Per added mode, the largest share of a scale it moves on its own:
    /// its inertia at a point over that point's scale, or the force its
    /// deck motion puts through a wheel's spring and damper over the
    /// axle's static load. For choosing modes, not an estimate.
    pub importance: Vec<f64>,
    wheels: usize,
    points: usize,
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
        let system = &crossing.system;
        let wheels = system.wheels.len();
        let points = crossing.deck.points.len();
        let samples = history.t.len();
        let mut probe = Self {
            t: history.t.clone(),
            shift: vec![(0.0, 0.0); samples * wheels],
            direct: vec![(0.0, 0.0); samples * points],
            importance: vec![0.0; modes.len()],
            wheels,
            points,
        };
        let trig = WheelTrig::new(crossing, &modes.wavenumber, &history.t);
        let mut forcing = vec![0.0; samples];
        for j in 0..modes.len() {
            let oscillator = Oscillator {
                frequency: modes.omega[j],
                damping: zeta[j],
            };
            let h = trig.harmonic(modes.wavenumber[j]);
            let loads: Vec<f64> = (0..wheels)
                .map(|w| modes.load[crossing.lane_of_wheel[w]][j] / modes.modal_mass[j])
                .collect();
            for (s, g) in forcing.iter_mut().enumerate() {
                *g = (0..wheels)
                    .map(|w| loads[w] * trig.at(s, w, h).0 * history.forces[s * wheels + w])
                    .sum();
            }
            let mut state = (0.0, 0.0);
            let mut step: Option<LinearStep> = None;
            let p2 = modes.omega[j] * modes.omega[j];
            for s in 0..samples {
                if s > 0 {
                    let dt = history.t[s] - history.t[s - 1];
                    if dt > 0.0 {
                        let reuse = step.filter(|p| (p.length() - dt).abs() <= 1e-14 * dt);
                        let propagator = reuse.unwrap_or_else(|| oscillator.step(dt));
                        state = propagator.advance(state, (forcing[s - 1], forcing[s]));
                        step = Some(propagator);
                    }
                }
                let share = probe.accumulate(
                    crossing,
                    (modes, j, h),
                    (&trig, s),
                    state,
                    forcing[s] / p2,
                    scales,
                );
                probe.importance[j] = probe.importance[j].max(share);
            }
        }
        probe
    }

    /// Adds mode `j`'s state `(Φ, Φ')` at sample `s`, less its quasi-static
    /// part `g/p²` at the points, to the shifts and direct parts; returns
    /// its largest share of a scale there.
    #[allow(clippy::too_many_arguments)]
    fn accumulate(
        &mut self,
        crossing: &Crossing,
        (modes, j, h): (&LaneModes, usize, usize),
        (trig, s): (&WheelTrig, usize),
        (phi, rate): (f64, f64),
        quasi_static: f64,
        scales: &ProbeScales,
    ) -> f64 {
        let system = &crossing.system;
        let k = modes.wavenumber[j];
        let mut share: f64 = 0.0;
        for (w, wheel) in system.wheels.iter().enumerate() {
            let (sin, cos) = trig.at(s, w, h);
            let y = modes.shape[crossing.lane_of_wheel[w]][j];
            let (d, d_rate) = (
                y * sin * phi,
                y * (sin * rate + system.speed * k * cos * phi),
            );
            let entry = &mut self.shift[s * self.wheels + w];
            entry.0 += d;
            entry.1 += d_rate;
            let force = wheel.stiffness * d + wheel.damping * d_rate;
            share = share.max(force.abs() / scales.wheels[w]);
        }
        let dynamic = phi - quasi_static;
        for i in 0..self.points {
            let (dw, dm) = (
                dynamic * modes.deflection_shape[i][j],
                dynamic * modes.moment_shape[i][j],
            );
            let entry = &mut self.direct[s * self.points + i];
            entry.0 += dw;
            entry.1 += dm;
            share = share
                .max(dw.abs() / scales.points[i].0)
                .max(dm.abs() / scales.points[i].1);
        }
        share
    }

    /// `(d_w, d_w')` of wheel `w` at `t`, linear between samples.
    pub fn shift_at(&self, w: usize, t: f64) -> (f64, f64) {
        self.between(t, |s| self.shift[s * self.wheels + w])
    }

    /// `(ΔW, ΔM)` at point `i` at `t`, linear between samples (the later of
    /// two samples at one instant).
    pub fn direct_at(&self, i: usize, t: f64) -> (f64, f64) {
        self.between(t, |s| self.direct[s * self.points + i])
    }

    fn between(&self, t: f64, value: impl Fn(usize) -> (f64, f64)) -> (f64, f64) {
        let n = self.t.len();
        if n == 0 {
            return (0.0, 0.0);
        }
        let after = self.t.partition_point(|&s| s <= t);
        if after == 0 {
            return value(0);
        }
        if after == n {
            return value(n - 1);
        }
        let (a, b) = (after - 1, after);
        let (ta, tb) = (self.t[a], self.t[b]);
        let u = if tb > ta { (t - ta) / (tb - ta) } else { 1.0 };
        let (va, vb) = (value(a), value(b));
        (va.0 + u * (vb.0 - va.0), va.1 + u * (vb.1 - va.1))
    }
}

/// `(sin k x_w, cos k x_w)` of every wheel on the deck at every sample, for
/// each distinct wavenumber; `(0, 0)` off the deck, where a wheel neither
/// loads nor reads the modes.
struct WheelTrig {
    harmonics: Vec<f64>,
    wheels: usize,
    values: Vec<(f64, f64)>,
}

impl WheelTrig {
    fn new(crossing: &Crossing, wavenumbers: &[f64], times: &[f64]) -> Self {
        let system = &crossing.system;
        let mut harmonics = wavenumbers.to_vec();
        harmonics.sort_by(f64::total_cmp);
        harmonics.dedup();
        let wheels = system.wheels.len();
        let mut values = Vec::with_capacity(times.len() * wheels * harmonics.len());
        for &t in times {
            for wheel in &system.wheels {
                let x = system.wheel_position(wheel, t);
                let on = x > 0.0 && x < system.span;
                values.extend(
                    harmonics
                        .iter()
                        .map(|k| if on { (k * x).sin_cos() } else { (0.0, 0.0) }),
                );
            }
        }
        Self {
            harmonics,
            wheels,
            values,
        }
    }

    /// The index of wavenumber `k`.
    fn harmonic(&self, k: f64) -> usize {
        self.harmonics
            .iter()
            .position(|&h| h == k)
            .expect("every probed wavenumber is listed")
    }

    fn at(&self, sample: usize, wheel: usize, harmonic: usize) -> (f64, f64) {
        self.values[(sample * self.wheels + wheel) * self.harmonics.len() + harmonic]
    }
}
