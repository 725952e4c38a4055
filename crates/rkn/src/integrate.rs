//! The step loop: fixed steps (the paper's scheme) and embedded error
//! control, one loop for both, with an observer called on every accepted step.
//!
//! All buffers live in a [`Workspace`] allocated before the loop; the loop
//! itself never allocates.

use crate::RknError;
use crate::dense::Step;
use crate::system::DampedSecondOrderSystem;
use crate::tableau::Tableau;

/// What an observer asks for after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on.
    Continue,
    /// Stop after this step (a value, not an error).
    Stop,
}

/// Receives every accepted step, with its dense output.
pub trait Observer {
    /// Called once per accepted step, in order.
    fn observe(&mut self, step: &Step<'_>) -> Flow;
}

impl<F: FnMut(&Step<'_>) -> Flow> Observer for F {
    fn observe(&mut self, step: &Step<'_>) -> Flow {
        self(step)
    }
}

/// An observer that ignores every step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Ignore;

impl Observer for Ignore {
    fn observe(&mut self, _step: &Step<'_>) -> Flow {
        Flow::Continue
    }
}

/// How the step size is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepControl {
    /// Constant steps of this size; the last one is shortened to land on the
    /// stop time exactly.
    Fixed {
        /// The step.
        step: f64,
    },
    /// Steps chosen so that the embedded error estimate per step stays below
    /// `atol + rtol |q|` in every component of `q` and `q'`.
    Adaptive {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// The first step to try (`None`: 1% of the interval).
        initial_step: Option<f64>,
        /// The largest step allowed.
        max_step: f64,
    },
}

impl StepControl {
    /// Fixed steps of `fraction` times `period`, as in the paper (a tenth of
    /// the shortest retained period).
    pub fn fraction_of_period(fraction: f64, period: f64) -> Self {
        Self::Fixed {
            step: fraction * period,
        }
    }

    /// Error control with one tolerance, relative and absolute.
    pub fn tolerance(tol: f64) -> Self {
        Self::Adaptive {
            rtol: tol,
            atol: tol,
            initial_step: None,
            max_step: f64::INFINITY,
        }
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Calls of the system's acceleration.
    pub evaluations: usize,
}

/// How an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// The time reached (the stop time, unless an observer stopped early).
    pub t: f64,
    /// Whether an observer asked to stop.
    pub stopped_by_observer: bool,
    /// Counters.
    pub stats: Stats,
}

/// Buffers for a system of a given dimension and a method of `S` stages.
#[derive(Debug, Clone)]
pub struct Workspace {
    n: usize,
    stages: Vec<f64>,
    q_stage: Vec<f64>,
    v_stage: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    q_new: Vec<f64>,
    v_new: Vec<f64>,
    a_new: Vec<f64>,
}

impl Workspace {
    /// Buffers for `dimension` coordinates and up to `stages` stages.
    pub fn new(dimension: usize, stages: usize) -> Self {
        let n = dimension;
        Self {
            n,
            stages: vec![0.0; n * stages],
            q_stage: vec![0.0; n],
            v_stage: vec![0.0; n],
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            q_new: vec![0.0; n],
            v_new: vec![0.0; n],
            a_new: vec![0.0; n],
        }
    }

    /// `q` at the end of the last integration.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// `q'` at the end of the last integration.
    pub fn v(&self) -> &[f64] {
        &self.v
    }
}

/// Integrates `system` from `(t0, q0, v0)` to `t_end` with `tableau`, calling
/// `observer` after every accepted step. The final state is left in
/// `workspace` ([`Workspace::q`], [`Workspace::v`]).
#[allow(clippy::too_many_arguments)]
pub fn integrate<const S: usize>(
    system: &impl DampedSecondOrderSystem,
    tableau: &Tableau<S>,
    control: StepControl,
    t0: f64,
    t_end: f64,
    q0: &[f64],
    v0: &[f64],
    workspace: &mut Workspace,
    observer: &mut impl Observer,
) -> Result<Outcome, RknError> {
    let n = system.dimension();
    if q0.len() != n || v0.len() != n {
        return Err(RknError::InvalidInput {
            reason: "state or workspace size does not match the system",
        });
    }
    let start = Start::Fresh { q0, v0 };
    step_loop(
        system, tableau, control, t0, t_end, start, workspace, observer,
    )
}

/// Continues an integration from the state a previous [`integrate`] or
/// [`resume`] left in `workspace` at `t0` (its positions, velocities and
/// accelerations), to `t_end`: the same as one integration over both spans,
/// but for the step sequence, and without evaluating the acceleration at
/// `t0` again.
pub fn resume<const S: usize>(
    system: &impl DampedSecondOrderSystem,
    tableau: &Tableau<S>,
    control: StepControl,
    t0: f64,
    t_end: f64,
    workspace: &mut Workspace,
    observer: &mut impl Observer,
) -> Result<Outcome, RknError> {
    step_loop(
        system,
        tableau,
        control,
        t0,
        t_end,
        Start::Resume,
        workspace,
        observer,
    )
}

/// Where the step loop begins.
enum Start<'a> {
    /// From `(q0, v0)`, evaluating the acceleration.
    Fresh { q0: &'a [f64], v0: &'a [f64] },
    /// From the workspace's state.
    Resume,
}

/// Error control's `(rtol, atol, max_step)`.
type Control = (f64, f64, f64);

/// Checks the inputs and returns the first step and, for error control,
/// its [`Control`].
fn first_step<const S: usize>(
    tableau: &Tableau<S>,
    control: StepControl,
    t0: f64,
    t_end: f64,
) -> Result<(f64, Option<Control>), RknError> {
    if !(t0.is_finite() && t_end.is_finite() && t_end >= t0) {
        return Err(RknError::InvalidInput {
            reason: "the interval must be finite with t_end >= t0",
        });
    }
    let span = t_end - t0;
    if !span.is_finite() {
        return Err(RknError::InvalidInput {
            reason: "the interval t_end - t0 overflows",
        });
    }
    // The smallest step that still advances t everywhere on the interval.
    let resolution = 4.0 * f64::EPSILON * t0.abs().max(t_end.abs());
    match control {
        StepControl::Fixed { step } => {
            if !(step.is_finite() && step > 0.0) {
                return Err(RknError::InvalidInput {
                    reason: "the fixed step must be positive and finite",
                });
            }
            if step <= resolution && span > 0.0 {
                return Err(RknError::InvalidInput {
                    reason: "the fixed step is below the resolution of t on this interval",
                });
            }
            Ok((step, None))
        }
        StepControl::Adaptive {
            rtol,
            atol,
            initial_step,
            max_step,
        } => {
            if tableau.embedded_order == 0 {
                return Err(RknError::InvalidInput {
                    reason: "error control needs a method with an embedded solution",
                });
            }
            if !(rtol >= 0.0 && atol >= 0.0 && rtol + atol > 0.0 && max_step > 0.0) {
                return Err(RknError::InvalidInput {
                    reason: "tolerances must be >= 0, not both 0, and max_step > 0",
                });
            }
            if let Some(h0) = initial_step
                && !(h0.is_finite() && h0 > resolution)
            {
                return Err(RknError::InvalidInput {
                    reason: "the initial step must be finite and above the resolution of t",
                });
            }
            let h0 = initial_step.unwrap_or(0.01 * span).min(max_step);
            Ok((h0, Some((rtol, atol, max_step))))
        }
    }
}

/// The step loop shared by [`integrate`] and [`resume`].
#[allow(clippy::too_many_arguments)]
fn step_loop<const S: usize>(
    system: &impl DampedSecondOrderSystem,
    tableau: &Tableau<S>,
    control: StepControl,
    t0: f64,
    t_end: f64,
    start: Start<'_>,
    workspace: &mut Workspace,
    observer: &mut impl Observer,
) -> Result<Outcome, RknError> {
    let n = system.dimension();
    let ws = workspace;
    if ws.n != n || ws.stages.len() < n * S {
        return Err(RknError::InvalidInput {
            reason: "state or workspace size does not match the system",
        });
    }
    let velocity = system.velocity_dependent();
    if velocity && tableau.a.is_none() {
        return Err(RknError::InvalidInput {
            reason: "this method is for q'' = f(t, q); the system depends on q'",
        });
    }
    // The last stage is f(t + h, q₁, v₁) when its position row is b̄ and,
    // for a damped system, its velocity row is b too.
    let fsal = tableau.fsal
        && (!velocity
            || (tableau.a.is_some_and(|a| a[S - 1] == tableau.b)
                && tableau.a_bar[S - 1] == tableau.b_bar));
    let (mut h, adaptive) = first_step(tableau, control, t0, t_end)?;
    let span = t_end - t0;
    // Stages identical in position (and, for velocity-free systems, so in
    // value) to an earlier one are copied rather than evaluated.
    let duplicate_of: [Option<usize>; S] = std::array::from_fn(|i| {
        if velocity {
            return None;
        }
        (0..i).find(|&j| {
            tableau.c[j] == tableau.c[i] && tableau.a_bar[j] == tableau.a_bar[i] && j > 0
        })
    });

    let mut stats = Stats::default();
    let mut t = t0;
    if let Start::Fresh { q0, v0 } = start {
        ws.q.copy_from_slice(q0);
        ws.v.copy_from_slice(v0);
        system.accel(t, &ws.q, &ws.v, &mut ws.a);
        stats.evaluations += 1;
    }
    if ws.a.iter().any(|x| !x.is_finite()) {
        return Err(RknError::NonFinite { t });
    }
    const MAX_STEPS: usize = 100_000_000;
    while t < t_end {
        let remaining = t_end - t;
        // A remainder within a hair of the step (rounding of earlier steps) is
        // taken in this step rather than left as a sliver of a few ulp.
        let last = h * (1.0 + 1e-9) >= remaining;
        let step = if last { remaining } else { h };
        if adaptive.is_some() && !last && step <= 16.0 * f64::EPSILON * t.abs().max(span) {
            return Err(RknError::StepTooSmall { t, h: step });
        }
        // Stage 1 is the acceleration at the start of the step.
        ws.stages[..n].copy_from_slice(&ws.a);
        for i in 1..S {
            let (done, rest) = ws.stages.split_at_mut(i * n);
            let k_i = &mut rest[..n];
            if let Some(j) = duplicate_of[i] {
                k_i.copy_from_slice(&done[j * n..(j + 1) * n]);
                continue;
            }
            let ci = tableau.c[i];
            let a_bar = &tableau.a_bar[i];
            ws.q_stage.copy_from_slice(&ws.q);
            for d in 0..n {
                ws.q_stage[d] += ci * step * ws.v[d];
            }
            for (j, &coefficient) in a_bar.iter().enumerate().take(i) {
                if coefficient != 0.0 {
                    let scale = step * step * coefficient;
                    for (qs, k) in ws.q_stage.iter_mut().zip(&done[j * n..(j + 1) * n]) {
                        *qs += scale * k;
                    }
                }
            }
            // Velocity stages only for systems that read them.
            if velocity {
                ws.v_stage.copy_from_slice(&ws.v);
                if let Some(a) = &tableau.a {
                    for (j, &coefficient) in a[i].iter().enumerate().take(i) {
                        if coefficient != 0.0 {
                            for (vs, k) in ws.v_stage.iter_mut().zip(&done[j * n..(j + 1) * n]) {
                                *vs += step * coefficient * k;
                            }
                        }
                    }
                }
            }
            system.accel(t + ci * step, &ws.q_stage, &ws.v_stage, k_i);
            stats.evaluations += 1;
        }
        let mut error = 0.0_f64;
        for d in 0..n {
            let (mut dq, mut dv, mut eq, mut ev) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..S {
                let k = ws.stages[i * n + d];
                dq += tableau.b_bar[i] * k;
                dv += tableau.b[i] * k;
                if adaptive.is_some() {
                    eq += (tableau.b_bar[i] - tableau.b_bar_hat[i]) * k;
                    ev += (tableau.b[i] - tableau.b_hat[i]) * k;
                }
            }
            ws.q_new[d] = ws.q[d] + step * ws.v[d] + step * step * dq;
            ws.v_new[d] = ws.v[d] + step * dv;
            if let Some((rtol, atol, _)) = adaptive {
                let scale_q = atol + rtol * ws.q[d].abs().max(ws.q_new[d].abs());
                let scale_v = atol + rtol * ws.v[d].abs().max(ws.v_new[d].abs());
                error = error
                    .max((step * step * eq).abs() / scale_q)
                    .max((step * ev).abs() / scale_v);
            }
        }
        let finite = error.is_finite()
            && ws
                .q_new
                .iter()
                .chain(&ws.v_new)
                .chain(&ws.stages[..n * S])
                .all(|x| x.is_finite());
        if !finite {
            if adaptive.is_none() {
                return Err(RknError::NonFinite { t });
            }
            // An overflowing trial step is rejected like an inaccurate one.
            error = f64::INFINITY;
        }
        if let Some((_, _, max_step)) = adaptive {
            // Elementary controller on the embedded (lower) order.
            let exponent = -1.0 / (f64::from(tableau.embedded_order) + 1.0);
            let factor = if error == 0.0 {
                5.0
            } else {
                (0.9 * error.powf(exponent)).clamp(0.2, 5.0)
            };
            if error > 1.0 {
                stats.rejected += 1;
                h = step * factor.min(1.0);
                if h <= 16.0 * f64::EPSILON * t.abs().max(span) {
                    return Err(RknError::StepTooSmall { t, h });
                }
                continue;
            }
            h = (step * factor).min(max_step);
        }
        let t_new = if last { t_end } else { t + step };
        if fsal {
            ws.a_new.copy_from_slice(&ws.stages[(S - 1) * n..S * n]);
        } else {
            system.accel(t_new, &ws.q_new, &ws.v_new, &mut ws.a_new);
            stats.evaluations += 1;
        }
        if ws.a_new.iter().any(|x| !x.is_finite()) {
            return Err(RknError::NonFinite { t: t_new });
        }
        stats.accepted += 1;
        let flow = observer.observe(&Step {
            t0: t,
            t1: t_new,
            q0: &ws.q,
            v0: &ws.v,
            a0: &ws.a,
            q1: &ws.q_new,
            v1: &ws.v_new,
            a1: &ws.a_new,
        });
        std::mem::swap(&mut ws.q, &mut ws.q_new);
        std::mem::swap(&mut ws.v, &mut ws.v_new);
        std::mem::swap(&mut ws.a, &mut ws.a_new);
        t = t_new;
        if flow == Flow::Stop {
            return Ok(Outcome {
                t,
                stopped_by_observer: true,
                stats,
            });
        }
        if stats.accepted >= MAX_STEPS {
            return Err(RknError::TooManySteps {
                t,
                max_steps: MAX_STEPS,
            });
        }
    }
    Ok(Outcome {
        t,
        stopped_by_observer: false,
        stats,
    })
}
