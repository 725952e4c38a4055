//! The multi-axle crossing (`bridgedyn run` on a `[vehicle]`): its error
//! estimate is honest against a rerun at a quarter of the step; on a flat
//! approach road nothing happens, so starting early gives the paper's
//! crossing; a symmetric vehicle on the centre lane loads both edges alike;
//! a very slow crossing is static.

mod common;

use bridgedyn::commands::run_vehicle::compute;
use bridgedyn::config::{self, Integration, Scenario};
use bridgedyn::coupled::{Extreme, VehicleSummary};
use bridgedyn::{Error, crossing};
use common::json_doc;
use common::random::Random;
use std::path::Path;

const PRESETS: [&str; 5] = vehicle::presets::NAMES;

fn load(preset: &str, overrides: &[String]) -> Scenario {
    let path = format!("configs/vehicles/{preset}.toml");
    config::load(Path::new(&path), overrides).unwrap()
}

fn summary(scenario: &Scenario) -> Result<VehicleSummary, Error> {
    compute(scenario, scenario.vehicle.as_ref().unwrap())
}

/// Every reported extreme with its estimate, in one list.
fn extremes(s: &VehicleSummary) -> Vec<(String, Extreme)> {
    let mut all = vec![
        ("force max".to_string(), s.interaction_force[0]),
        ("force min".to_string(), s.interaction_force[1]),
    ];
    for (j, a) in s.axles.iter().enumerate() {
        let at = |value, x, error| Extreme { value, x, error };
        all.push((
            format!("axle {j} max"),
            at(a.force_max, a.x_at_force_max, a.force_max_error),
        ));
        all.push((
            format!("axle {j} min"),
            at(a.force_min, a.x_at_force_min, a.force_min_error),
        ));
    }
    for p in &s.points {
        for (name, e) in [
            ("W max", p.deflection_max),
            ("W min", p.deflection_min),
            ("M max", p.moment_max),
            ("M min", p.moment_min),
        ] {
            all.push((format!("{name} at y/b = {}", p.y), e));
        }
    }
    all
}

/// A random valid multi-axle case: a preset on the plate or the beam, any
/// lane that keeps its wheels on the deck, speed, start, bridge damping,
/// mode set and step.
fn random_case(r: &mut Random) -> (String, Vec<String>) {
    let preset = r.pick(&PRESETS).to_string();
    let mut o = vec![
        format!("vehicle.lane={}", r.uniform(-0.3, 0.3)),
        format!("vehicle.speed={}", r.uniform(5.0, 40.0)),
        format!("vehicle.start={}", r.uniform(-10.0, 0.0)),
        format!("bridge.damping={}", r.pick(&[0.0, 0.01, 0.05])),
        format!(
            "bridge.damping_model={}",
            r.pick(&["\"modal\"", "\"rayleigh\""])
        ),
        format!("bridge.model={}", r.pick(&["\"plate\"", "\"beam\""])),
        format!("solver.m={}", r.pick(&["[1]", "[1, 2]", "[1, 3]"])),
        format!("solver.n={}", r.pick(&[1, 3, 5])),
        format!("solver.step={}", r.uniform(0.03, 0.17)),
    ];
    if preset == "sprung-mass" {
        // Otherwise it is the paper's crossing.
        o.push("vehicle.start=-1.0".into());
    }
    (preset, o)
}

/// Each run exits 3 or agrees with a rerun at a quarter of its step within
/// the estimates of both.
#[test]
fn the_estimate_is_honest_against_a_quarter_step() {
    let cases: usize = std::env::var("BRIDGEDYN_VEHICLE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40);
    let mut r = Random(0x5eed_0013);
    let (mut agreed, mut inaccurate, mut too_long, mut worst) = (0, 0, 0, 0.0f64);
    for case in 0..cases {
        let (preset, overrides) = random_case(&mut r);
        let scenario = load(&preset, &overrides);
        let coarse = match summary(&scenario) {
            Ok(s) => s,
            Err(Error::Inaccurate { .. }) => {
                inaccurate += 1;
                continue;
            }
            Err(Error::StepTooLong { .. }) => {
                too_long += 1;
                continue;
            }
            Err(e) => panic!("case {case} {preset} {overrides:?}: {e}"),
        };
        let mut finer = scenario.clone();
        let Integration::PaperFixed { step } = scenario.solver.integration else {
            unreachable!()
        };
        finer.solver.integration = Integration::PaperFixed { step: step / 4.0 };
        finer.solver.max_error = 1.0;
        let fine = summary(&finer).unwrap_or_else(|e| panic!("case {case} finer: {e}"));
        for ((name, c), (_, f)) in extremes(&coarse).iter().zip(extremes(&fine)) {
            let difference = (c.value - f.value).abs();
            let allowed = c.error + f.error;
            assert!(
                difference <= allowed,
                "case {case} {preset} {overrides:?}: {name} {} against {} at a quarter step: \
                 {difference:e} beyond the estimates {allowed:e}",
                c.value,
                f.value
            );
            if c.error > 0.0 {
                worst = worst.max(difference / c.error);
            }
        }
        agreed += 1;
    }
    eprintln!(
        "{agreed} agree (largest difference {worst:.2} of the estimate), {inaccurate} exit 3 on \
         their estimate, {too_long} on their step"
    );
    assert!(agreed >= cases / 3, "{agreed} of {cases} ran");
}

/// The vehicle rests in equilibrium on a flat rigid approach: starting 1 m
/// early changes nothing, so the multi-axle crossing of the paper's sprung
/// mass gives the paper's crossing within both estimates.
#[test]
fn an_early_start_on_a_flat_approach_gives_the_papers_crossing() {
    let config = "configs/verification/vbi2d-smooth.toml";
    let paper = json_doc("run", &[config]);
    let coupled = json_doc("run", &[config, "--set", "vehicle.start=-1.0"]);
    let (p, c) = (&paper["points"][0], &coupled["points"][0]);
    let number = |v: &serde_json::Value| v.as_f64().unwrap();
    let difference = (number(&p["afd_max"]) - number(&c["afd_max"])).abs();
    let allowed = number(&p["afd_max_error"]) + number(&c["afd_max_error"]);
    assert!(difference <= allowed, "{difference:e} beyond {allowed:e}");
    // The independent converged value of VBI-2D's case.
    assert!((number(&c["afd_max"]) - 1.10924).abs() <= number(&c["afd_max_error"]) + 5e-6);
    let (px, cx) = (
        number(&p["x_at_deflection_max"]),
        number(&c["deflection_max"]["x"]),
    );
    assert!((px - cx).abs() < 1e-4, "{px} against {cx}");
}

/// A planar vehicle on the centre lane of the symmetric plate loads both
/// edge points alike.
#[test]
fn a_centred_vehicle_loads_both_edges_alike() {
    let scenario = load("tractor-semitrailer", &["solver.m=[1, 2]".into()]);
    let s = summary(&scenario).unwrap();
    let (left, right) = (&s.points[0], &s.points[2]);
    assert_eq!((left.y, right.y), (-0.45, 0.45));
    for (a, b) in [
        (left.deflection_max, right.deflection_max),
        (left.moment_max, right.moment_max),
    ] {
        assert!(
            (a.value - b.value).abs() <= 1e-9 * a.value.abs(),
            "{} against {}",
            a.value,
            b.value
        );
    }
}

/// At walking pace the crossing is quasi-static: every factor tends to 1.
#[test]
fn a_very_slow_crossing_is_static() {
    let scenario = load(
        "two-axle-truck",
        &["vehicle.speed=0.2".into(), "bridge.damping=0.02".into()],
    );
    let s = summary(&scenario).unwrap();
    for p in &s.points {
        for af in [p.afd_max, p.afm_max] {
            let af = af.unwrap();
            assert!((af - 1.0).abs() < 2e-3, "y/b = {}: AF {af}", p.y);
        }
    }
    assert!((s.interaction_force[0].value - 1.0).abs() < 1e-3);
    let _ = crossing::NEGLIGIBLE_STATIC;
}

/// A lone output point far from the vehicle's lane is judged against the
/// static response on the vehicle's centre line (measured by a second run
/// with that point): below 1e-3 of it, the factors are null, and the run
/// still reports the point's extremes.
#[test]
fn a_lone_far_point_has_no_amplification_factor() {
    let wide = |point: &str| {
        let overrides = [
            "bridge.width=200".to_string(),
            "vehicle.lane=-0.45".into(),
            format!("output.points=[{point}]"),
            "vehicle.start=-1.0".into(),
        ];
        summary(&load("quarter-car", &overrides)).unwrap()
    };
    let (far, centre) = (wide("0.45"), wide("-0.45"));
    let (far, centre) = (&far.points[0], &centre.points[0]);
    let ratio = far.static_deflection.value.abs() / centre.static_deflection.value.abs();
    assert!(ratio < 1e-3, "{ratio:e}");
    assert_eq!((far.afd_max, far.afm_max), (None, None));
    assert!(far.deflection_max.value.is_finite() && far.deflection_max.value != 0.0);
    assert!(centre.afd_max.is_some());
}
