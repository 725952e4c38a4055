//! How a crossing is integrated: the unit of the step, its stability, the
//! passes that run and estimate it, their cost, and how a default run
//! refines.
//!
//! **The step unit.** `solver.step` is a fraction of the shortest period in
//! the coupled system, `T_min = 2π / max(p_N, ω_v, k_M v)`: of the retained
//! bridge modes, the vehicle's own highest frequency on a rigid road, and
//! the load's passage over the highest retained harmonic. That is the
//! paper's "tenth of the fifth mode's period" whenever the vehicle and the
//! passage are the slower.
//!
//! **Stability.** A fixed RKN4 step is kept where `h ω̂ <= 1`, well inside
//! its stability interval `h ω <= 2.5865` (`rkn::stability`), with `ω̂` the
//! highest frequency of the coupled system frozen with every wheel on the
//! deck and every `sin k_j x` at 1 ([`coupled_frequency`]): a heavy vehicle
//! on a stiff spring raises it well above `p_N` (Fig. 11's bridge with
//! `δ1 = 4`: 1089 rad/s against `p_5` = 362 rad/s). For one wheel it is the
//! largest root of the secular equation of a rank-one update (Golub, "Some
//! modified matrix eigenvalue problems", *SIAM Review* 15, 1973), which
//! grows with every `sin² k_j x`, so it bounds the frozen frequency at all
//! times.
//!
//! **Passes.** A run is an RKN4 pass at the step `h` and a more accurate
//! companion ([`Plan::companion`]): the sixth-order solution of RKN6(4)6FM
//! at the same `h` when nothing is damped (its equations `q'' = F(t, q)`
//! have no velocity term), else RKN4 at `h/2`; for the adaptive pair, the
//! pair at a sixteenth of the tolerance and half the step cap. When neither
//! `solver.step` nor `solver.tolerance` is given, the first pass is at
//! [`DEFAULT_STEP`] of `T_min` (less where stability or [`MIN_STEPS`]
//! need), and a run whose estimate exceeds `solver.max_error` is refined by
//! halving the step, reusing the set-up (modes, static lines, road), until
//! it is within. Refinement stops at the cost limits, [`MAX_STEPS`] steps or
//! [`MAX_WORK`] step-coordinates for a pass and its companion.

use super::system::MultiAxleSystem;
use crate::Error;
use crate::config::{DEFAULT_STEP, Integration, Integrator, display_number};
use rkn::StepControl;
use std::f64::consts::PI;

/// The most steps one pass and its companion may take together.
pub const MAX_STEPS: usize = 10_000_000;
/// The most `steps × coordinates` one pass and its companion may cost
/// together (about a minute).
pub const MAX_WORK: f64 = 2e9;
/// The fewest steps a crossing takes, so that its peaks are bracketed.
pub const MIN_STEPS: f64 = 16.0;
/// The largest `h ω̂` a fixed step may have.
pub const STEP_LIMIT: f64 = 1.0;
/// The adaptive pair's largest step, in shortest periods.
const ADAPTIVE_MAX_STEP: f64 = 0.5;
/// The adaptive companion's tolerance, this many times tighter than the
/// run's: the pairs' errors follow their tolerance, so the companion's is
/// about a sixteenth of the run's, as RKN4's at half the step.
pub const COMPANION_TIGHTER: f64 = 16.0;
/// The finest error the exponential step's estimate claims, on a peak's
/// scale. A mode the wheels barely load, aliased in the interface at a step
/// resonant with it (`h p_j ≈ 2πk`, and `π k` for the companion at `h/2`),
/// leaves an error that neither pass sees: over 300 random crossings
/// (`tests/exponential.rs`), three runs were off by 3e-6 to 5e-6 of their
/// peaks' scales where their estimates said 1e-6.
pub const EXPONENTIAL_RESOLUTION: f64 = 1e-5;
/// The exponential step's first step at defaults on a profiled road, in
/// `T_i`: there a first pass at [`DEFAULT_STEP`] mostly failed and was
/// refined, and since the sub-steps are set by `T_min` a pass at half the
/// step costs little more. Over the 300 random crossings of
/// `tests/exponential.rs` the exponential runs took 12.7 s against 15.1 s
/// at [`DEFAULT_STEP`] on every road, 93 of them refined against 127, and
/// all within their estimates. A level or featured road keeps
/// [`DEFAULT_STEP`]: there half of it cost more (the shipped tractor on a
/// level deck: 0.05 s of CPU against 0.04 s), and over all 300 roads it
/// gave 13.1 s.
pub const PROFILED_FIRST_STEP: f64 = 0.05;
/// The adaptive pair's sample spacing, in shortest periods.
const ADAPTIVE_SPACING: f64 = 0.05;

/// The integrator of one pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// The classical fourth-order RKN at a fixed step.
    Rkn4,
    /// RKN6(4)6FM of Dormand, El-Mikkawy and Prince under error control
    /// (nothing damped: the accelerations do not read the velocities).
    Rkn64,
    /// Dormand-Prince 5(4) in Nyström form under error control (damped).
    Dopri54,
    /// The exponential-Hermite step ([`super::exponential`]) at a fixed
    /// step.
    Exponential,
}

impl Scheme {
    /// Its name, for reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rkn4 => rkn::tableau::RKN4.name,
            Self::Rkn64 => rkn::tableau::DEP_RKN64.name,
            Self::Dopri54 => rkn::tableau::DOPRI54.name,
            Self::Exponential => "exponential-Hermite",
        }
    }
}

/// One integration of the crossing: its scheme, how it steps and how
/// densely its steps are sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pass {
    /// The integrator.
    pub scheme: Scheme,
    /// The step control.
    pub control: StepControl,
    /// The longest spacing of the samples, s.
    pub spacing: f64,
}

impl Pass {
    /// The fixed step, if it has one.
    pub fn step(&self) -> Option<f64> {
        match self.control {
            StepControl::Fixed { step } => Some(step),
            StepControl::Adaptive { .. } => None,
        }
    }
}

/// What a crossing's integration depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// `solver.step`, `solver.tolerance` or neither.
    pub integration: Integration,
    /// `solver.integrator`.
    pub integrator: Integrator,
    /// `T_min`, the unit of `solver.step` under RKN4.
    pub shortest_period: f64,
    /// `T_i = 2π / max(ω_v, k_M v, p_1, 2π v/(ℓ_f + L))`: the shortest
    /// period the exponential step's interface must resolve (the vehicle's
    /// own, the passage over the highest harmonic, the lowest bridge mode,
    /// and the passage over the shortest road feature as the tyre's
    /// envelope `L` sees it), never shorter than `T_min`: the unit of its
    /// `solver.step`.
    pub interface_period: f64,
    /// `ω̂`.
    pub coupled_frequency: f64,
    /// The crossing's duration.
    pub end_time: f64,
    /// The coordinates integrated.
    pub coordinates: usize,
    /// Whether any damper acts.
    pub damped: bool,
    /// The longest sample spacing the static lines allow: the time the
    /// patch takes to travel its own half-side (at least `10⁻⁴ a`, at most
    /// `a/64`), so that the moment under it is followed.
    pub sample_limit: f64,
    /// Whether a track has a profile (generated or measured), not only
    /// features.
    pub profiled: bool,
}

impl Plan {
    /// The plan of `system` under `integration`, with vehicle frequencies
    /// `vehicle_hz` and wheel patches of half-side `patch · a`.
    pub fn new(
        system: &MultiAxleSystem,
        (integration, integrator): (Integration, Integrator),
        vehicle_hz: &[f64],
        patch: f64,
    ) -> Self {
        let own = vehicle_hz.iter().copied().fold(0.0, f64::max) * 2.0 * PI;
        let bridge = system.p2.iter().copied().fold(0.0, f64::max).sqrt();
        let passage = system.wavenumber.iter().copied().fold(0.0, f64::max) * system.speed;
        let fastest = bridge.max(own).max(passage);
        let lowest = system
            .p2
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            .sqrt();
        let interface = own
            .max(passage)
            .max(if lowest.is_finite() { lowest } else { 0.0 })
            .max(feature_rate(system));
        let travel = patch.clamp(1e-4, 1.0 / 64.0) * system.span / system.speed;
        Self {
            integration,
            integrator,
            shortest_period: 2.0 * PI / fastest,
            interface_period: 2.0 * PI / interface.min(fastest).max(fastest * 1e-6),
            coupled_frequency: coupled_frequency(system).max(fastest),
            end_time: system.end_time(),
            coordinates: rkn::DampedSecondOrderSystem::dimension(system),
            damped: system.is_damped(),
            sample_limit: travel,
            profiled: [&system.surface.left, &system.surface.right]
                .iter()
                .any(|track| !matches!(track, road::Track::Flat)),
        }
    }

    /// The fixed pass at `step` s of the integrator: exponential steps seen
    /// as sub-steps of [`Self::substep`] (`exponential::Grid`), or RKN4
    /// ([`Self::rkn4`]).
    pub fn fixed(&self, step: f64) -> Pass {
        match self.integrator {
            Integrator::Exponential => Pass {
                scheme: Scheme::Exponential,
                control: StepControl::Fixed { step },
                spacing: self.substep(step).min(self.sample_limit),
            },
            _ => self.rkn4(step),
        }
    }

    /// The sub-step an exponential step of `step` s shows its observers: at
    /// the first step at most [`DEFAULT_STEP`] of `T_min`, so that their
    /// quintic Hermite dense output follows every retained mode as RKN4's
    /// does.
    ///
    /// The count of sub-steps per step is fixed by the first step, so that
    /// as the step halves (the companion, a refinement) its sub-steps halve
    /// with it, and the difference from the companion measures the dense
    /// output and the sampling too, as RKN4's does.
    pub fn substep(&self, step: f64) -> f64 {
        let first = self.first_step().unwrap_or(step);
        let count = (first / (DEFAULT_STEP * self.shortest_period))
            .ceil()
            .max(1.0);
        step / count
    }

    /// The finest error a fixed pass's estimate claims, on each peak's scale
    /// (0: the estimate's own floor, `estimate::RESOLUTION`). The
    /// exponential step's is [`EXPONENTIAL_RESOLUTION`].
    pub fn resolution(&self) -> f64 {
        match self.integrator {
            Integrator::Exponential => EXPONENTIAL_RESOLUTION,
            _ => 0.0,
        }
    }

    /// The step's unit: `T_i` for the exponential step, `T_min` for RKN4.
    pub fn step_unit(&self) -> f64 {
        match self.integrator {
            Integrator::Exponential => self.interface_period,
            _ => self.shortest_period,
        }
    }

    /// The fixed RKN4 pass at `step` s, sampled at its steps' ends (and
    /// more densely where the patch's travel needs).
    pub fn rkn4(&self, step: f64) -> Pass {
        Pass {
            scheme: Scheme::Rkn4,
            control: StepControl::Fixed { step },
            spacing: step.min(self.sample_limit),
        }
    }

    /// The companion of a fixed RKN4 run at `step` s: the sixth-order
    /// solution of RKN6(4)6FM at the same step when nothing is damped (the
    /// accelerations do not read the velocities), which is 20 to 300 times
    /// more accurate than RKN4 there wherever `hω <= 1` (from the
    /// eigenvalues of [`rkn::stability::amplification`]: at `hω = 0.63`
    /// RKN4's relative frequency error is 4.7e-4, RKN6's 1e-7); otherwise
    /// RKN4 at half the step, 16 times more accurate in its asymptotic range.
    /// Either samples its steps' ends, as the run does; the peaks are refined
    /// on the dense output, so the difference from the run measures the
    /// integration alone.
    pub fn companion(&self, step: f64) -> Pass {
        if self.integrator == Integrator::Exponential || self.damped {
            return self.fixed(0.5 * step);
        }
        Pass {
            scheme: Scheme::Rkn64,
            control: StepControl::Fixed { step },
            spacing: step.min(self.sample_limit),
        }
    }

    /// The first fixed step, s: the user's `solver.step`, refused when
    /// unstable; or, at defaults, [`DEFAULT_STEP`] of `T_min`, within the
    /// stability limit and [`MIN_STEPS`] per crossing.
    pub fn first_step(&self) -> Result<f64, Error> {
        let stable = STEP_LIMIT / self.coupled_frequency;
        let fewest = self.end_time / MIN_STEPS;
        if self.integrator == Integrator::Exponential {
            let fraction = match self.integration {
                Integration::Fixed { step } => step,
                _ if self.profiled => PROFILED_FIRST_STEP,
                _ => DEFAULT_STEP,
            };
            return Ok((fraction * self.interface_period).min(fewest));
        }
        match self.integration {
            Integration::Fixed { step } => {
                let h = (step * self.shortest_period).min(fewest);
                if h > stable {
                    return Err(self.unstable(step, h));
                }
                Ok(h)
            }
            _ => Ok((DEFAULT_STEP * self.shortest_period)
                .min(stable)
                .min(fewest)),
        }
    }

    /// The adaptive pass at `tolerance` with absolute tolerance `atol`, and
    /// its companion.
    pub fn adaptive(&self, tolerance: f64, atol: f64) -> (Pass, Pass) {
        let max_step = self.adaptive_cap();
        let scheme = if self.damped {
            Scheme::Dopri54
        } else {
            Scheme::Rkn64
        };
        let spacing = (ADAPTIVE_SPACING * self.shortest_period).min(self.sample_limit);
        let pass = |tighter: f64, cap: f64, spacing: f64| Pass {
            scheme,
            control: StepControl::Adaptive {
                rtol: tolerance / tighter,
                atol: atol / tighter,
                initial_step: None,
                max_step: cap,
            },
            spacing,
        };
        (
            pass(1.0, max_step, spacing),
            pass(COMPANION_TIGHTER, 0.5 * max_step, 0.5 * spacing),
        )
    }

    /// The adaptive pair's largest step, s: half the shortest period, and
    /// at most a [`MIN_STEPS`]th of the crossing.
    pub fn adaptive_cap(&self) -> f64 {
        (ADAPTIVE_MAX_STEP * self.shortest_period).min(self.end_time / MIN_STEPS)
    }

    /// Whether a fixed pass at `step` s and its companion at half of it fit
    /// the cost limits; if not, which limit they break.
    pub fn cost_of(&self, step: f64) -> Result<(), CostLimit> {
        // The exponential step's observers see its sub-steps, each with an
        // evaluation of the accelerations: they are its cost.
        let observed = match self.integrator {
            Integrator::Exponential => self.substep(step),
            _ => step,
        };
        let steps = 3.0 * self.end_time / observed;
        if steps > MAX_STEPS as f64 {
            return Err(CostLimit::Steps(steps));
        }
        let work = steps * self.coordinates as f64;
        if work > MAX_WORK {
            return Err(CostLimit::Work(work));
        }
        Ok(())
    }

    /// `step` s as a fraction of `T_min`.
    pub fn fraction(&self, step: f64) -> f64 {
        // To 12 digits: `0.1 T / T` reads 0.1, as the user would give it.
        let exact = step / self.step_unit();
        format!("{exact:.11e}").parse().unwrap_or(exact)
    }

    fn unstable(&self, step: f64, h: f64) -> Error {
        Error::UnstableStep {
            step: display_number(step),
            seconds: h,
            frequency: self.coupled_frequency,
            limit: STEP_LIMIT,
            largest: round_down(STEP_LIMIT / self.coupled_frequency / self.shortest_period),
        }
    }
}

/// `2π v/(ℓ_f + L)` of the shortest road feature `ℓ_f` under the envelope
/// `L` (0 without features): a bump crossed in a few exponential steps is
/// not resolved, and its run and companion can agree by chance (seen: a
/// 0.5 m cosine bump under a 0.24 m envelope at 33 m/s, an error of 5e-6
/// of its scale at an estimate of 1e-6).
fn feature_rate(system: &MultiAxleSystem) -> f64 {
    let envelope = system.surface.envelope;
    let shortest = system
        .surface
        .features
        .iter()
        .map(|f| f.length + envelope)
        .filter(|&l| l > 0.0)
        .fold(f64::INFINITY, f64::min);
    if shortest.is_finite() {
        2.0 * PI * system.speed / shortest
    } else {
        0.0
    }
}

/// A cost limit a pass and its companion would break.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CostLimit {
    /// About this many steps, above [`MAX_STEPS`].
    Steps(f64),
    /// About this many step-coordinates, above [`MAX_WORK`].
    Work(f64),
}

impl std::fmt::Display for CostLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Steps(steps) => write!(
                f,
                "about {} steps, above the {} a run and its companion may take",
                display_number(steps.round()),
                display_number(MAX_STEPS as f64)
            ),
            Self::Work(work) => write!(
                f,
                "about {} step-coordinates, above the {} a run and its companion may cost",
                display_number(work.round()),
                display_number(MAX_WORK)
            ),
        }
    }
}

/// The highest frequency of `system` frozen with every wheel on the deck
/// and every `sin k_j x` at 1: `sqrt` of the largest eigenvalue modulus of
/// `A` in `q'' = −A q`,
///
/// $$ A = \begin{pmatrix} \mathrm{diag}(p^2) + Σ_w k_w L_w Y_w^T & −Σ_w k_w L_w e_w^T \\
///        −M^{-1} Σ_w k_w e_w Y_w^T & M^{-1} K \end{pmatrix}, $$
///
/// with `L_w` the wheel's modal loads per unit force and `Y_w` its lane
/// values (module docs).
pub fn coupled_frequency(system: &MultiAxleSystem) -> f64 {
    let n = system.modes();
    let nv = system.vehicle_dofs;
    let size = n + nv;
    let mut a = nalgebra::DMatrix::<f64>::zeros(size, size);
    for j in 0..n {
        a[(j, j)] = system.p2[j];
    }
    let (m_inv, k) = system.vehicle_matrices();
    for i in 0..nv {
        for c in 0..nv {
            a[(n + i, n + c)] = (0..nv).map(|l| m_inv[(i, l)] * k[(l, c)]).sum();
        }
    }
    for wheel in &system.wheels {
        let kw = wheel.stiffness;
        if kw == 0.0 {
            continue;
        }
        let reaction: Vec<f64> = (0..nv)
            .map(|i| (0..nv).map(|l| m_inv[(i, l)] * wheel.contact[l]).sum())
            .collect();
        for j in 0..n {
            for c in 0..n {
                a[(j, c)] += kw * wheel.load[j] * wheel.shape[c];
            }
            for (i, &e) in wheel.contact.iter().enumerate() {
                a[(j, n + i)] -= kw * wheel.load[j] * e;
            }
        }
        for (i, r) in reaction.iter().enumerate() {
            for c in 0..n {
                a[(n + i, c)] -= kw * r * wheel.shape[c];
            }
        }
    }
    let largest = a
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    largest.sqrt().max(damping_rate(system))
}

/// The fastest decay rate a damper gives: `2 ζ_j p_j` of the bridge's modes,
/// and the largest eigenvalue modulus of the vehicle's `M⁻¹ C`. An
/// overdamped mode (Rayleigh damping of a high mode, `ζ > 1`) decays at
/// about `2ζp`, which bounds an explicit step as a frequency does.
fn damping_rate(system: &MultiAxleSystem) -> f64 {
    let bridge = system.two_zeta_p.iter().copied().fold(0.0, f64::max);
    let nv = system.vehicle_dofs;
    if nv == 0 {
        return bridge;
    }
    let (m_inv, _) = system.vehicle_matrices();
    let vehicle = (m_inv * system.vehicle_damping())
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    bridge.max(vehicle)
}

/// `x` rounded down to two significant figures, for advice.
pub fn round_down(x: f64) -> String {
    let exponent = x.log10().floor() - 1.0;
    let digits = (x / 10f64.powf(exponent)).floor();
    // Through the decimal text, so that 0.21 prints as typed.
    let value: f64 = format!("{digits}e{exponent}").parse().unwrap_or(x);
    display_number(value)
}

/// `x` rounded up to two significant figures, for advice.
pub fn round_up(x: f64) -> String {
    let exponent = x.log10().floor() - 1.0;
    let digits = (x / 10f64.powf(exponent)).ceil();
    let value: f64 = format!("{digits}e{exponent}").parse().unwrap_or(x);
    display_number(value)
}
