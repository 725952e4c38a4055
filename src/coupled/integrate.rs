//! A whole crossing, `0 <= t <= end_time`, integrated span by span between
//! wheels entering and leaving the deck: each span starts afresh from the
//! state the last one reached, so that no step straddles a switch and the
//! acceleration at a boundary is that of the span it starts.

use super::{MultiAxleSystem, Segment};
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

/// Integrates `system` from rest (the bridge undeformed, the vehicle in its
/// static equilibrium on the road under its wheels) with `tableau` and `control`, calling `observer`
/// after every accepted step.
pub fn integrate_crossing<const S: usize>(
    system: &MultiAxleSystem,
    tableau: &Tableau<S>,
    control: StepControl,
    observer: &mut impl Observer,
) -> Result<CrossingEnd, RknError> {
    let dimension = rkn::DampedSecondOrderSystem::dimension(system);
    let mut workspace = Workspace::new(dimension, S);
    let (mut q, mut v) = (vec![0.0; dimension], vec![0.0; dimension]);
    q[system.modes()..].copy_from_slice(&system.initial);
    let mut accepted = 0;
    for (t0, t1, on) in system.segments() {
        let segment = Segment { system, on: &on };
        let outcome = rkn::integrate(
            &segment,
            tableau,
            control,
            t0,
            t1,
            &q,
            &v,
            &mut workspace,
            observer,
        )?;
        accepted += outcome.stats.accepted;
        q.copy_from_slice(workspace.q());
        v.copy_from_slice(workspace.v());
        if outcome.stopped_by_observer {
            break;
        }
    }
    Ok(CrossingEnd { q, v, accepted })
}
