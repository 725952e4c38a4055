//! Regressions from an independent review: step bookkeeping at the end of
//! the interval, overflowing trial steps, and inputs that cannot work.

use rkn::tableau::{DEP_RKN64, RKN4};
use rkn::{
    Flow, Ignore, RknError, SecondOrderSystem, Step, StepControl, Undamped, Workspace, integrate,
};

struct Linear(f64);

impl SecondOrderSystem for Linear {
    fn dimension(&self) -> usize {
        1
    }
    fn accel(&self, _t: f64, q: &[f64], out: &mut [f64]) {
        out[0] = -self.0 * q[0];
    }
}

/// `q'' = -q⁹`: fast enough to overflow a careless first step.
struct Stiffening;

impl SecondOrderSystem for Stiffening {
    fn dimension(&self) -> usize {
        1
    }
    fn accel(&self, _t: f64, q: &[f64], out: &mut [f64]) {
        out[0] = -q[0].powi(9);
    }
}

/// An end time that is a multiple of the step leaves a remainder of a few ulp
/// after rounding; it must be absorbed, not become a sliver step or an
/// underflow error.
#[test]
fn the_end_is_reached_without_slivers() {
    for k in 1..=200 {
        let t_end = f64::from(k) * 0.1;
        for control in [
            StepControl::Fixed { step: 0.1 },
            StepControl::Adaptive {
                rtol: 1e-2,
                atol: 1e-2,
                initial_step: Some(0.1),
                max_step: 0.1,
            },
        ] {
            let mut shortest = f64::INFINITY;
            let mut observer = |step: &Step<'_>| {
                shortest = shortest.min(step.h());
                Flow::Continue
            };
            let mut ws = Workspace::new(1, 6);
            let outcome = integrate(
                &Undamped(&Linear(1e-6)),
                &DEP_RKN64,
                control,
                0.0,
                t_end,
                &[1.0],
                &[0.0],
                &mut ws,
                &mut observer,
            )
            .unwrap_or_else(|e| panic!("t_end = {t_end}: {e}"));
            assert_eq!(outcome.t, t_end);
            assert!(shortest > 0.05, "t_end = {t_end}: a step of {shortest:e}");
        }
    }
    let mut shortest = f64::INFINITY;
    let mut ws = Workspace::new(1, 4);
    integrate(
        &Undamped(&Linear(1.0)),
        &RKN4,
        StepControl::Fixed { step: 0.1 },
        0.0,
        1.0 + 1e-15,
        &[1.0],
        &[0.0],
        &mut ws,
        &mut |s: &Step<'_>| {
            shortest = shortest.min(s.h());
            Flow::Continue
        },
    )
    .unwrap();
    assert!(shortest > 0.05, "{shortest:e}");
}

/// A trial step whose stages overflow is rejected and retried smaller.
#[test]
fn an_overflowing_trial_step_is_rejected() {
    let mut ws = Workspace::new(1, 6);
    let outcome = integrate(
        &Undamped(&Stiffening),
        &DEP_RKN64,
        StepControl::tolerance(1e-8),
        0.0,
        10.0,
        &[3.0],
        &[0.0],
        &mut ws,
        &mut Ignore,
    )
    .unwrap();
    assert!(outcome.stats.rejected > 0 && outcome.t == 10.0);
    // The energy q'²/2 + q¹⁰/10 is conserved by the exact flow.
    let energy = |q: f64, v: f64| 0.5 * v * v + q.powi(10) / 10.0;
    let (e0, e1) = (energy(3.0, 0.0), energy(ws.q()[0], ws.v()[0]));
    assert!(((e1 - e0) / e0).abs() < 1e-5, "{e0} vs {e1}");
}

#[test]
fn inputs_that_cannot_work_are_invalid() {
    let system = Undamped(&Linear(1.0));
    let mut ws = Workspace::new(1, 6);
    let mut run = |control, t0: f64, t_end: f64| {
        integrate(
            &system,
            &DEP_RKN64,
            control,
            t0,
            t_end,
            &[1.0],
            &[0.0],
            &mut ws,
            &mut Ignore,
        )
    };
    let invalid =
        |r: Result<rkn::Outcome, RknError>| matches!(r, Err(RknError::InvalidInput { .. }));
    assert!(
        invalid(run(StepControl::Fixed { step: 1e-12 }, 1e6, 1e6 + 1e-3)),
        "a step below the resolution of t"
    );
    for h0 in [0.0, -1.0, 1e-300, f64::NAN] {
        let control = StepControl::Adaptive {
            rtol: 1e-8,
            atol: 1e-8,
            initial_step: Some(h0),
            max_step: 1.0,
        };
        assert!(invalid(run(control, 0.0, 1.0)), "initial step {h0}");
    }
    assert!(
        invalid(run(StepControl::tolerance(1e-8), -1e308, 1e308)),
        "an overflowing span"
    );
    // An empty interval is fine: nothing to do.
    assert_eq!(
        run(StepControl::tolerance(1e-8), 2.0, 2.0)
            .unwrap()
            .stats
            .accepted,
        0
    );
}
