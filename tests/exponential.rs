//! The exponential-Hermite step (`solver.integrator = "exponential"`)
//! against a second method: the adaptive pair at a tolerance of 1e-11 on
//! the same crossing. Every peak must agree within the sum of both runs'
//! estimates, at resonant steps too, and the difference must fall at the
//! method's order as the step halves.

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
/// the two-axle truck on a damped deck, and the paper's Fig. 11 load (as
/// heavy as its bridge, where the interface is solved for directly), on
/// five modes and on one, linear and unilateral: each within both
/// estimates of the reference.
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

/// A deck shorter than the gap between two axles vibrates freely while no
/// wheel is on it: the tractor-semitrailer (axles 3.0 m and 10.6 m
/// behind its front) on a 5 m span a hundred times softer than the
/// beam-and-slab deck (so that its modes are slow beside the highest), from
/// 8 m before it on a class B road.
/// Its free vibration in the gap is sub-stepped and sampled like any span
/// on the deck (`MultiAxleSystem::bridge_at_rest`), not stepped over as an
/// approach is, and every peak is within both estimates of the adaptive
/// pair. (Stepped over, the gap still stays within, at 0.33 of the
/// estimates against 0.27: the companion's denser sampling sees what the
/// run's misses. So this guards the estimate there, not the rule.)
#[test]
fn a_deck_vibrating_between_axles_is_sampled() {
    let extra = [
        "bridge.span=5.0",
        "bridge.dx=6.13125e7",
        "bridge.dy=6.13125e5",
        "bridge.h=2.4525e6",
        "solver.m=[1, 2, 3]",
        "vehicle.start=-8",
        "road.class=\"B\"",
        "road.envelope=0.24",
        "solver.max_error=1",
    ];
    let path = "configs/vehicles/tractor-semitrailer.toml";
    let exponential = run(path, &with(&[EXPONENTIAL], &extra));
    let reference = run(path, &with(&REFERENCE, &extra));
    let (worst, ratio) = compare(&exponential, &reference);
    println!("worst difference {worst:.2e} of its scale, {ratio:.3} of the estimates");
    assert!(ratio <= 1.0, "{ratio} of the estimates");
}

/// Writing the time histories changes no number: on a rough approach the
/// steps are the same with `-o` as without (the recorder reads what they
/// give), so the two summaries are byte for byte the same.
#[test]
fn recording_changes_no_number() {
    let dir = common::scratch_dir("exponential_recording");
    let summary = |name: &str, record: bool| {
        let out = dir.join(name);
        let mut cmd = bridgedyn();
        cmd.args(["run", "configs/vehicles/tractor-semitrailer.toml"]);
        for set in [
            EXPONENTIAL,
            "vehicle.start=-20",
            "road.class=\"B\"",
            "road.envelope=0.24",
        ] {
            cmd.args(["--set", set]);
        }
        cmd.arg("--summary").arg(&out);
        if record {
            cmd.arg("-o").arg(dir.join("run.mcap"));
        }
        let status = cmd.output().unwrap().status;
        assert!(status.success(), "{status:?}");
        std::fs::read(&out).unwrap()
    };
    assert!(summary("plain.json", false) == summary("recorded.json", true));
}

/// As the given step halves, the difference from the reference falls at
/// about the fourth order of the cubic interface: by at least 8 per halving
/// over two halvings, on the tractor-semitrailer and on the paper's sprung
/// mass on one mode (Fig. 11 with `n = 1`).
#[test]
fn the_error_falls_at_the_methods_order() {
    let cases: [(&str, &[&str]); 2] = [
        ("configs/vehicles/tractor-semitrailer.toml", &[]),
        ("configs/paper/fig11.toml", &["solver.n=1"]),
    ];
    for (path, extra) in cases {
        let reference = run(path, &with(&REFERENCE, extra));
        let errors: Vec<f64> = [0.2, 0.1, 0.05]
            .iter()
            .map(|step| {
                let given = format!("solver.step={step}");
                let settings = [EXPONENTIAL, &given, "solver.max_error=1"];
                compare(&run(path, &with(&settings, extra)), &reference).0
            })
            .collect();
        println!("{path} {extra:?}: worst differences at steps 0.2, 0.1, 0.05: {errors:?}");
        for pair in errors.windows(2) {
            assert!(pair[0] / pair[1] >= 8.0, "{path}: {errors:?}");
        }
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

const BEAM_AND_SLAB: &str = "[bridge]\nspan = 20.0\nwidth = 10.0\ndx = 6.13125e9\ndy = 6.13125e7\n\
h = 2.4525e8\nrho = 882.9\n";

/// A random valid crossing (as `tests/defaults.rs` draws them, with the
/// modes given): the paper's load or a preset, on a level, rough or
/// featured road, linear or unilateral.
fn random_case(r: &mut common::random::Random) -> Vec<String> {
    let mut sets = Vec::new();
    let model = if r.next().is_multiple_of(4) {
        "beam"
    } else {
        "plate"
    };
    sets.push(format!("bridge.model=\"{model}\""));
    let damping = *r.pick(&[0.0, 0.0, 0.01, 0.03]);
    sets.push(format!("bridge.damping={damping}"));
    sets.push(format!(
        "solver.m={}",
        r.pick(&["[1]", "[1, 2]", "[1, 3]", "[1, 2, 3]"])
    ));
    sets.push(format!("solver.n={}", 1 + r.next() % 5));
    sets.push(format!(
        "output.points=[{}, {}]",
        r.uniform(-0.45, 0.45),
        r.uniform(-0.45, 0.45)
    ));
    if r.next().is_multiple_of(3) {
        common::random::load_case(r, &mut sets);
    } else {
        common::random::vehicle_case(r, &mut sets);
    }
    sets
}

fn crossing_of(sets: &[String], extra: &[&str]) -> Result<CrossingRun, bridgedyn::Error> {
    let mut all = sets.to_vec();
    all.extend(extra.iter().map(|s| s.to_string()));
    let scenario = config::parse(BEAM_AND_SLAB, "random.toml", &all)?;
    setup::crossing(&scenario)?.run(None, scenario.solver.max_error)
}

/// Random crossings by the exponential step at its default error control:
/// every one that exits 0 agrees with the adaptive pair at 1e-11 within
/// both estimates on every peak. Prints the distribution of the largest
/// share of the estimates used. (Over 300, all hold: median share 0.208,
/// maximum 0.523; on 300 more from another seed, 0.219 and 0.407. With the
/// peaks' difference alone, without the window of `estimate::window`, two
/// of the first 300 exceeded their estimates, by 2.41 and 3.27:
/// `docs/model.md` §6.1.)
#[test]
fn random_crossings_are_within_their_estimates() {
    let cases = common::random::case_count("BRIDGEDYN_EXPONENTIAL_CASES", 40);
    let mut r = common::random::Random(0xe4b0_2026);
    let (mut shares, mut refused, mut beyond) = (Vec::new(), Vec::new(), Vec::new());
    for case in 0..cases {
        let sets = random_case(&mut r);
        let exponential = match crossing_of(&sets, &[EXPONENTIAL]) {
            Ok(run) => run,
            Err(e) => {
                refused.push(format!("case {case}: {e}"));
                continue;
            }
        };
        let reference = crossing_of(&sets, &REFERENCE)
            .unwrap_or_else(|e| panic!("case {case} {sets:?}: reference: {e}"));
        let (worst, ratio) = compare(&exponential, &reference);
        if ratio > 1.0 {
            beyond.push(format!(
                "case {case} {sets:?}: {ratio} of the estimates, {worst:.1e} of its scale"
            ));
        }
        shares.push(ratio);
    }
    shares.sort_by(f64::total_cmp);
    let at = |q: f64| shares[((shares.len() - 1) as f64 * q) as usize];
    println!(
        "{} of {cases} exit 0; share of the estimates used: median {:.3}, p90 {:.3}, max {:.3}",
        shares.len(),
        at(0.5),
        at(0.9),
        at(1.0)
    );
    for line in &refused {
        println!("{line}");
    }
    assert!(
        beyond.is_empty(),
        "beyond their estimates:\n{}",
        beyond.join("\n")
    );
}

/// Steps resonant with a retained mode, `h p_j = kπ` (`k` = 1, 2), where
/// the interface sees that mode at one phase at every step's end, and the
/// companion at `h/2` at `kπ/2`: on the paper's Fig. 11 load over four
/// modes and over five (the lower modes' resonant steps exceed the
/// crossing's 16-step cap), the estimate still covers the difference from
/// the adaptive pair on every peak.
#[test]
fn resonant_steps_stay_within_their_estimates() {
    for n in ["solver.n=4", "solver.n=5"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/paper/fig11.toml");
        let given: Vec<String> = [EXPONENTIAL, n, "solver.step=0.1"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let scenario = config::load(&path, &given).unwrap();
        let crossing = setup::crossing(&scenario).unwrap();
        let unit = crossing.plan.interface_period;
        let fewest = crossing.plan.end_time / bridgedyn::engine::plan::MIN_STEPS;
        let reference = run("configs/paper/fig11.toml", &with(&REFERENCE, &[n]));
        let mut tried = 0;
        for &p2 in &crossing.system.p2 {
            for k in [1.0, 2.0] {
                let h = k * std::f64::consts::PI / p2.sqrt();
                if h > fewest {
                    continue;
                }
                let mut s = scenario.clone();
                s.solver.integration = config::Integration::Fixed { step: h / unit };
                let resonant = setup::crossing(&s).unwrap().run(None, 1.0).unwrap();
                let (worst, ratio) = compare(&resonant, &reference);
                println!(
                    "{n}: h p = {k}π at p = {:.1} rad/s (h = {h:.2e} s): worst {worst:.1e}, \
                     {ratio:.3} of the estimates",
                    p2.sqrt()
                );
                assert!(ratio <= 1.0, "{n}, h p = {k}π: {ratio} of the estimates");
                tried += 1;
            }
        }
        assert!(tried >= 1, "{n}: no resonant step below the 16-step cap");
    }
}
