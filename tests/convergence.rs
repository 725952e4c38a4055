//! The error estimate falls with the step at RKN4's order and stays above
//! the true error (`docs/model.md` §8.4): on a joint under a tyre envelope,
//! on VBI-2D's ISO class B profile with no envelope (every sample a
//! breakpoint), and on Fig. 11. Each case runs at fixed steps 0.1, 0.05 and
//! 0.025 of the shortest period; the true error of every peak is its
//! difference from one pass at 0.1/128 (whose own error is some 10⁶ times
//! smaller than the coarsest run's), on the peak's scale.

use bridgedyn::config::{self, Integration, Scenario};
use bridgedyn::engine::{Crossing, setup};
use std::path::Path;

/// The steps, as fractions of the shortest period.
const STEPS: [f64; 3] = [0.1, 0.05, 0.025];

/// The largest estimate and the largest true error over the peaks, each on
/// its scale, at every step of [`STEPS`]; asserts each peak's estimate
/// covers its true error.
fn estimates_and_errors(scenario: &Scenario, what: &str) -> Vec<(f64, f64)> {
    let reference: Crossing = setup::crossing(scenario).expect("set-up");
    let fine = reference.single_pass(0.1 / 128.0).expect("reference");
    STEPS
        .iter()
        .map(|&step| {
            let mut s = scenario.clone();
            s.solver.integration = Integration::Fixed { step };
            let run = setup::crossing(&s)
                .and_then(|c| c.run(None, 1.0))
                .expect("run");
            let (mut estimate, mut error) = (0.0f64, 0.0f64);
            for (k, (got, exact)) in run.maxima.iter().zip(&fine.maxima).enumerate() {
                if !got.value.is_finite() {
                    continue;
                }
                let scale = run.estimate.scales[k];
                let (e, d) = (run.estimate.errors[k], (got.value - exact.value).abs());
                assert!(
                    d <= e,
                    "{what} at step {step}: peak {k} {} off by {d:e}, estimated {e:e}",
                    got.value
                );
                estimate = estimate.max(e / scale);
                error = error.max(d / scale);
            }
            eprintln!("{what}: step {step}: estimate {estimate:.2e}, true error {error:.2e}");
            (estimate, error)
        })
        .collect()
}

/// Asserts the true error falls at order 4 (at least 3.4 per halving, on
/// average over the halvings: the first halving on the class B profile
/// gains 3.2, the next 3.9), and the estimate with it until it reaches its
/// floor of 1e-6.
fn assert_fourth_order(rows: &[(f64, f64)], what: &str) {
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    let halvings = (rows.len() - 1) as f64;
    let order = (first.1 / last.1).log2() / halvings;
    assert!(
        order >= 3.4,
        "{what}: the true error falls at order {order:.2}"
    );
    for pair in rows.windows(2) {
        let (coarse, fine) = (pair[0].0, pair[1].0);
        assert!(
            fine <= 1.0001e-6 || coarse / fine >= 8.0,
            "{what}: the estimate fell from {coarse:e} only to {fine:e}"
        );
    }
}

fn scenario(path: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    config::load(Path::new(path), &sets).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn a_joint_under_an_envelope_converges_at_fourth_order() {
    let s = scenario(
        "configs/vehicles/two-axle-truck.toml",
        &[
            "road.feature=[{kind = \"joint\", position = 10.0, length = 0.5, height = 0.01}]",
            "road.envelope=0.24",
        ],
    );
    let rows = estimates_and_errors(&s, "joint");
    assert_fourth_order(&rows, "joint");
}

#[test]
fn fig11_converges_at_fourth_order() {
    let rows = estimates_and_errors(&scenario("configs/paper/fig11.toml", &[]), "Fig. 11");
    assert_fourth_order(&rows, "Fig. 11");
}

#[test]
fn vbi2d_class_b_profile_converges_at_fourth_order() {
    let s = scenario("configs/verification/vbi2d-class-b.toml", &[]);
    let rows = estimates_and_errors(&s, "class B");
    assert_fourth_order(&rows, "class B");
}
