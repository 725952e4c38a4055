//! A whole crossing, `0 <= t <= end_time`, integrated span by span between
//! wheels entering and leaving the deck: each span starts afresh from the
//! state the last one reached, so that no step straddles a switch and the
//! acceleration at a boundary is that of the span it starts. A contact
//! switch ([`super::contact`]) starts a span too. A level approach on
//! which the vehicle rests in its static equilibrium
//! ([`MultiAxleSystem::rests_until`]) is not integrated: the first span
//! integrated starts from the state at rest.

use super::contact::Restart;
use super::{MultiAxleSystem, Segment, Span};
use rkn::{Observer, RknError, StepControl, Workspace, tableau::Tableau};

/// The final positions and velocities, and the accepted steps.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossingEnd {
    /// `[Φ, q]` at the end.
    pub q: Vec<f64>,
    /// `[Φ', q']` at the end.
    pub v: Vec<f64>,
    /// Steps accepted over all spans.
    pub accepted: usize,
}

/// What a crossing's observer tells the integration besides each step:
/// where a span begins, which wheels are off the ground, and a contact
/// switch it found ([`super::contact`]). The defaults keep every wheel on
/// the ground.
pub trait CrossingObserver: Observer {
    /// An integration begins at `t0`: a span's start, or a switch.
    fn begins(&mut self, _t0: f64) {}
    /// The wheels now off the ground (empty: none).
    fn flying(&self) -> Vec<bool> {
        Vec::new()
    }
    /// The switch found in the last step, if any: the integration restarts
    /// from it (the observer stopped the step loop there).
    fn take_restart(&mut self) -> Option<Restart> {
        None
    }
    /// The vehicle rests in `state` over `interval`, which is not
    /// integrated.
    fn rests(&mut self, _interval: (f64, f64), _state: (&[f64], &[f64])) {}
    /// Whether it reads a span with the wheels `on` the deck, and the
    /// bridge at rest at its start or not, between its steps' ends (an
    /// integrator may otherwise show it longer steps).
    fn reads_within(&self, _on: &[bool], _bridge_at_rest: bool) -> bool {
        true
    }
}

impl CrossingObserver for rkn::Ignore {}

/// A closure over the steps keeps every wheel on the ground.
impl<F: FnMut(&rkn::Step<'_>) -> rkn::Flow> CrossingObserver for F {}

/// The most contact switches one crossing may take.
pub const MAX_SWITCHES: usize = 100_000;

/// What integrates one span `[t0, t1]` over which `span` holds, from the
/// state `(q, v)`, leaving its end state there: `(steps taken, stopped by
/// the observer)`.
pub(super) type SpanIntegrator<'s, O> = dyn FnMut(
        Span<'_>,
        (f64, f64),
        (&mut Vec<f64>, &mut Vec<f64>),
        &mut O,
    ) -> Result<(usize, bool), RknError>
    + 's;

/// Drives a crossing from rest (the bridge undeformed, the vehicle in its
/// static equilibrium on the road under its wheels) span by span with
/// `integrate_span`, restarting at every contact switch `observer`
/// reports: one driver for every scheme.
pub(super) fn drive<O: CrossingObserver>(
    system: &MultiAxleSystem,
    observer: &mut O,
    integrate_span: &mut SpanIntegrator<'_, O>,
) -> Result<CrossingEnd, RknError> {
    let dimension = rkn::DampedSecondOrderSystem::dimension(system);
    let (mut q, mut v) = (vec![0.0; dimension], vec![0.0; dimension]);
    q[system.modes()..].copy_from_slice(&system.initial);
    let (mut accepted, mut switches) = (0, 0);
    let mut resting = true;
    for (t0, t1, on) in system.segments() {
        // A level approach: the state at its end is the start's.
        resting = resting && system.rests_until(t1, &on);
        if resting {
            observer.rests((t0, t1), (&q, &v));
            continue;
        }
        let mut start = t0;
        loop {
            observer.begins(start);
            let flying = observer.flying();
            let span = Span {
                on: &on,
                flying: &flying,
                mid: 0.5 * (start + t1),
            };
            let (steps, stopped) = integrate_span(span, (start, t1), (&mut q, &mut v), observer)?;
            accepted += steps;
            if let Some(restart) = observer.take_restart() {
                switches += 1;
                if switches > MAX_SWITCHES {
                    return Err(RknError::TooManyRestarts {
                        t: restart.t,
                        restarts: MAX_SWITCHES,
                    });
                }
                (q, v, start) = (restart.q, restart.v, restart.t);
                continue;
            }
            if stopped {
                return Ok(CrossingEnd { q, v, accepted });
            }
            break;
        }
    }
    Ok(CrossingEnd { q, v, accepted })
}

/// Integrates `system` from rest with `tableau` and `control`, calling
/// `observer` after every accepted step, and restarting at every contact
/// switch it reports ([`drive`]).
pub fn integrate_crossing<const S: usize>(
    system: &MultiAxleSystem,
    tableau: &Tableau<S>,
    control: StepControl,
    observer: &mut impl CrossingObserver,
) -> Result<CrossingEnd, RknError> {
    let dimension = rkn::DampedSecondOrderSystem::dimension(system);
    let mut workspace = Workspace::new(dimension, S);
    drive(system, observer, &mut |span, (t0, t1), (q, v), observer| {
        let segment = Segment { system, span };
        let outcome = rkn::integrate(
            &segment,
            tableau,
            control,
            t0,
            t1,
            q,
            v,
            &mut workspace,
            observer,
        )?;
        q.copy_from_slice(workspace.q());
        v.copy_from_slice(workspace.v());
        Ok((outcome.stats.accepted, outcome.stopped_by_observer))
    })
}
