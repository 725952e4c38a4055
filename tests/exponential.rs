//! The exponential-Hermite step (`solver.integrator = "exponential"`)
//! against a second method: the adaptive pair at a tolerance of 1e-11 on
//! the same crossing. Every peak must agree within the sum of both runs'
//! estimates, and the estimate must fall at the method's order as the
//! step halves.

mod common;

use bridgedyn::config;
use bridgedyn::engine::{CrossingRun, setup};
use common::{bridgedyn, json_doc};
use std::path::Path;

fn run(path: &str, overrides: &[&str]) -> CrossingRun {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scenario = config::load(&path, &overrides).unwrap();
    let crossing = setup::crossing(&scenario).unwrap();
    crossing.run(None, scenario.solver.max_error).unwrap()
}

/// The largest `|exponential − reference|` over a peak's scale, and the
/// largest ratio of that difference to the exponential's estimate plus the
/// reference's (which must stay at most 1).
fn compare(exponential: &CrossingRun, reference: &CrossingRun) -> (f64, f64) {
    let (mut worst, mut ratio) = (0.0_f64, 0.0_f64);
    let peaks = exponential.maxima.iter().zip(&reference.maxima);
    for (k, (e, r)) in peaks.enumerate() {
        if !(e.value.is_finite() && r.value.is_finite()) {
            assert_eq!(e.value.is_finite(), r.value.is_finite(), "peak {k}");
            continue;
        }
        let difference = (e.value - r.value).abs();
        let allowed = exponential.estimate.errors[k] + reference.estimate.errors[k];
        worst = worst.max(difference / exponential.estimate.scales[k]);
        if difference > allowed {
            println!(
                "peak {k}: {} against {}, estimates {:.2e} and {:.2e}, scale {:.3e}",
                e.value,
                r.value,
                exponential.estimate.errors[k],
                reference.estimate.errors[k],
                exponential.estimate.scales[k]
            );
        }
        ratio = ratio.max(difference / allowed);
    }
    (worst, ratio)
}

const EXPONENTIAL: &str = "solver.integrator=\"exponential\"";
const REFERENCE: [&str; 2] = ["solver.integrator=\"adaptive\"", "solver.tolerance=1e-11"];

fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
    base.iter().chain(extra).copied().collect()
}

/// The shipped tractor-semitrailer on a smooth deck and on an ISO class B
/// road (15 modes, from 20 m before the bridge, a 0.24 m envelope), and
/// the two-axle truck on a damped deck: each within both estimates of the
/// reference. (The paper's Fig. 11 load, as heavy as its bridge, is not
/// yet: its end-of-crossing deflection is off by 2.2e-4 of its scale at
/// an estimate of 1.3e-5, which is why the scheme is not the default.)
#[test]
fn every_peak_agrees_with_the_adaptive_pair_within_the_estimates() {
    let rough = [
        "solver.m=[1, 2, 3]",
        "vehicle.start=-20",
        "road.class=\"B\"",
        "road.envelope=0.24",
    ];
    let cases: [(&str, &[&str]); 6] = [
        ("configs/vehicles/tractor-semitrailer.toml", &[]),
        ("configs/vehicles/tractor-semitrailer.toml", &rough),
        (
            "configs/vehicles/two-axle-truck.toml",
            &["bridge.damping=0.02"],
        ),
        ("configs/paper/fig11.toml", &[]),
        ("configs/paper/fig11.toml", &["solver.n=1"]),
        ("configs/verification/fig11-unilateral.toml", &[]),
    ];
    for (path, extra) in cases {
        let exponential = run(path, &with(&[EXPONENTIAL], extra));
        assert_eq!(
            exponential.discretisation.scheme.name(),
            "exponential-Hermite"
        );
        let reference = run(path, &with(&REFERENCE, extra));
        let (worst, ratio) = compare(&exponential, &reference);
        println!(
            "{path} {extra:?}: {} steps, worst difference {worst:.2e} of its scale, \
             {ratio:.3} of the estimates allowed (exponential's own estimate {:.2e})",
            exponential.steps.0, exponential.estimate.relative
        );
        assert!(ratio <= 1.0, "{path} {extra:?}: {ratio} of the estimates");
        assert!(exponential.estimate.relative <= 1e-3, "{path}");
    }
}

/// As the given step halves, the difference from the reference falls at
/// about the fourth order of the cubic interface: by at least 8 per halving
/// over two halvings, on the tractor-semitrailer.
#[test]
fn the_error_falls_at_the_methods_order() {
    let path = "configs/vehicles/tractor-semitrailer.toml";
    let reference = run(path, &REFERENCE);
    let errors: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|step| {
            let given = format!("solver.step={step}");
            let run = run(path, &[EXPONENTIAL, &given, "solver.max_error=1"]);
            compare(&run, &reference).0
        })
        .collect();
    println!("worst differences at steps 0.2, 0.1, 0.05: {errors:?}");
    for pair in errors.windows(2) {
        assert!(pair[0] / pair[1] >= 8.0, "{errors:?}");
    }
}

/// `solver.integrator` names the scheme in the summary, and its bad values
/// and combinations are refused on the key.
#[test]
fn the_integrator_key_is_checked_and_reported() {
    let config = "configs/paper/fig11.toml";
    let summary = json_doc("run", &[config, "--set", EXPONENTIAL]);
    assert_eq!(summary["integrator"], "exponential-Hermite");
    for (setting, message) in [
        ("solver.integrator=\"euler\"", "solver.integrator"),
        ("solver.integrator=\"adaptive\"", "needs solver.tolerance"),
    ] {
        let out = refused(&["run", config, "--set", setting]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(message), "{setting}: {stderr}");
    }
    let out = refused(&[
        "run",
        config,
        "--set",
        EXPONENTIAL,
        "--set",
        "solver.tolerance=1e-8",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("takes solver.step"));
}

/// The output of `bridgedyn args`, which must exit 2 (a usage error).
fn refused(args: &[&str]) -> std::process::Output {
    let out = bridgedyn().args(args).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
    out
}
