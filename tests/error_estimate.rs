//! The error estimate is honest: over a few hundred random valid configs,
//! every run either fails with exit 3 (its estimate is above
//! `solver.max_error`, or its step is unstable) or agrees with a 4× finer
//! (fixed step) or 100× tighter (adaptive) rerun within the error it
//! reported, on every peak. The configs come from a seeded generator, so the
//! sample is the same on every machine.

mod common;

use bridgedyn::config::Integration;
use bridgedyn::config::Scenario;
use bridgedyn::engine::setup;
use bridgedyn::exit;
use bridgedyn::summary::{Summary, summarise};
use common::random::{Random, random_scenario, random_small_patch_scenario};

/// The reference rerun: 4× finer steps than the run took (the crossing's
/// 16-step minimum may have set a step below `solver.step`, so quartering
/// the setting alone could rerun the same steps), or a 100× tighter tolerance.
fn refined(integration: Integration, result: &Summary) -> Integration {
    match (integration, result.step) {
        (Integration::Adaptive { tolerance }, _) => Integration::Adaptive {
            tolerance: (tolerance / 100.0).max(1e-14),
        },
        (_, Some(step)) => Integration::Fixed { step: step / 4.0 },
        (_, None) => unreachable!("a fixed run reports its step"),
    }
}

/// Every reported peak of a run and its estimated error.
fn peaks(result: &Summary) -> Vec<(f64, f64)> {
    let f = &result.interaction_force;
    let mut all = vec![(f.max, f.max_error), (f.min, f.min_error)];
    for p in &result.points {
        all.extend([
            (p.deflection_max, p.deflection_max_error),
            (p.deflection_min, p.deflection_min_error),
            (p.moment_max, p.moment_max_error),
            (p.moment_min, p.moment_min_error),
        ]);
        all.extend(p.afd_max.zip(p.afd_max_error));
        all.extend(p.afm_max.zip(p.afm_max_error));
    }
    all
}

/// The summary of `s`, or its error.
fn run(s: &Scenario) -> Result<Summary, bridgedyn::Error> {
    let crossing = setup::crossing(s)?;
    Ok(summarise(&crossing, s, None)?.0)
}

/// How a sample of runs went: agreed with the rerun, refused on the
/// estimate, refused on the step, and the largest difference as a fraction
/// of the error allowed.
struct Tally {
    agreed: usize,
    inaccurate: usize,
    unstable: usize,
    worst: f64,
}

/// Runs `cases` configs from `generate`, asserting that each either exits 3
/// or agrees with its finer rerun within the errors reported.
fn sample(seed: u64, default_cases: usize, generate: fn(&mut Random) -> Scenario) -> Tally {
    let mut r = Random(seed);
    let mut tally = Tally {
        agreed: 0,
        inaccurate: 0,
        unstable: 0,
        worst: 0.0,
    };
    // More cases on request, for a deeper look than CI's.
    let cases = common::random::case_count("BRIDGEDYN_ESTIMATE_CASES", default_cases);
    for case in 0..cases {
        let s = generate(&mut r);
        let result = match run(&s) {
            Ok(result) => result,
            Err(e) => {
                assert_eq!(e.exit_code(), exit::NUMERICAL, "case {case}: {e}");
                match e {
                    bridgedyn::Error::Inaccurate { .. } => tally.inaccurate += 1,
                    _ => tally.unstable += 1,
                }
                continue;
            }
        };
        let mut finer = s.clone();
        finer.solver.integration = refined(s.solver.integration, &result);
        finer.solver.max_error = 1.0;
        let reference = run(&finer).unwrap();
        for (got, exact) in peaks(&result).iter().zip(peaks(&reference)) {
            // The rerun's own (far smaller) error counts too: at the noise
            // level of 1e-12 it can exceed the run's.
            let difference = (got.0 - exact.0).abs();
            let allowed = got.1 + exact.1;
            assert!(
                difference <= allowed,
                "case {case}: {got:?} against {exact:?}: off by {difference:e}, estimates {:e} + {:e}\n{}",
                got.1,
                exact.1,
                s.resolved
            );
            if allowed > 0.0 {
                tally.worst = tally.worst.max(difference / allowed);
                if std::env::var("BRIDGEDYN_ESTIMATE_VERBOSE").is_ok() && difference > 0.6 * allowed
                {
                    eprintln!(
                        "case {case}: {:.3} of the estimate, {:?} {got:?} {exact:?}\n{}",
                        difference / allowed,
                        s.solver.integration,
                        s.resolved.replace('\n', " ")
                    );
                }
            }
        }
        tally.agreed += 1;
    }
    println!(
        "error estimate: {} runs agree with their rerun (largest difference {:.3} of the \
         estimate), {} exit 3 on their estimate, {} on their step",
        tally.agreed, tally.worst, tally.inaccurate, tally.unstable
    );
    tally
}

#[test]
fn every_run_exits_3_or_agrees_with_a_finer_rerun() {
    let tally = sample(20_261_215, 300, random_scenario);
    assert!(
        tally.agreed >= 100,
        "too few accurate runs to test: {}",
        tally.agreed
    );
}

/// On the lane under a tiny patch the statics converge slowest and the
/// moment's peak is sharpest: the estimate must hold there too.
#[test]
fn on_lane_points_under_tiny_patches_exit_3_or_agree() {
    let tally = sample(20_261_216, 100, random_small_patch_scenario);
    assert!(
        tally.agreed >= 30,
        "too few accurate runs to test: {}",
        tally.agreed
    );
}
