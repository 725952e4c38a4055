//! The multi-axle crossing (`bridgedyn run` on a `[vehicle]`): its error
//! estimate is honest against a rerun at a quarter of the step; the
//! adaptive pairs agree with fixed steps within their estimates; responses
//! converge with the number of modes; on a flat
//! approach road nothing happens, so starting early gives the paper's
//! crossing; a symmetric vehicle on the centre lane loads both edges alike;
//! a very slow crossing is static.

mod common;

use bridgedyn::Error;
use bridgedyn::config::{self, Integration, Scenario};
use bridgedyn::engine::setup;
use bridgedyn::summary::{Summary, summarise};
use common::json_doc;
use common::random::Random;
use std::path::Path;

const PRESETS: [&str; 5] = vehicle::presets::NAMES;

fn load(preset: &str, overrides: &[String]) -> Scenario {
    let path = format!("configs/vehicles/{preset}.toml");
    config::load(Path::new(&path), overrides).unwrap()
}

fn summary(scenario: &Scenario) -> Result<Summary, Error> {
    let crossing = setup::crossing(scenario)?;
    Ok(summarise(&crossing, scenario, None)?.0)
}

/// One extreme with where it is and its estimate.
#[derive(Debug, Clone, Copy)]
struct Extreme {
    value: f64,
    error: f64,
}

/// Every reported extreme with its estimate, in one list.
fn extremes(s: &Summary) -> Vec<(String, Extreme)> {
    let at = |value, _x: f64, error| Extreme { value, error };
    let f = &s.interaction_force;
    let mut all = vec![
        ("force max".to_string(), at(f.max, f.x_at_max, f.max_error)),
        ("force min".to_string(), at(f.min, f.x_at_min, f.min_error)),
    ];
    for (j, a) in s.axles.iter().enumerate() {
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
        for (name, value, error) in [
            ("W max", p.deflection_max, p.deflection_max_error),
            ("W min", p.deflection_min, p.deflection_min_error),
            ("M max", p.moment_max, p.moment_max_error),
            ("M min", p.moment_min, p.moment_min_error),
        ] {
            all.push((format!("{name} at y/b = {}", p.y), at(value, 0.0, error)));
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
    let cases = common::random::case_count("BRIDGEDYN_VEHICLE_CASES", 40);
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
            Err(Error::UnstableStep { .. }) => {
                too_long += 1;
                continue;
            }
            Err(e) => panic!("case {case} {preset} {overrides:?}: {e}"),
        };
        let mut finer = scenario.clone();
        let step = coarse.step.expect("a fixed step");
        finer.solver.integration = Integration::Fixed { step: step / 4.0 };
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

/// The adaptive pairs (RKN6(4)6FM undamped, Dormand-Prince 5(4) damped)
/// against fixed RKN4 steps: each adaptive run exits 3 or agrees with a
/// fixed-step run at a fifth of the default step within the estimates of
/// both, so the fixed step and the adaptive pair agree and the adaptive
/// estimate is honest.
#[test]
fn fixed_steps_and_the_adaptive_pairs_agree_within_their_estimates() {
    let cases = common::random::case_count("BRIDGEDYN_VEHICLE_CASES", 40);
    let mut r = Random(0xada9_0013);
    let (mut agreed, mut inaccurate, mut worst) = (0, 0, 0.0f64);
    let mut pairs = std::collections::BTreeMap::new();
    for case in 0..cases {
        let (preset, overrides) = random_case(&mut r);
        let tolerance = 10f64.powf(r.uniform(-8.0, -4.0));
        let mut adaptive = load(&preset, &overrides);
        adaptive.solver.integration = Integration::Adaptive { tolerance };
        if case % 3 == 0 {
            // Undamped, for the undamped pair.
            adaptive.damping.ratio = 0.0;
            let vehicle = adaptive.vehicle.as_mut().unwrap();
            for axle in &mut vehicle.description.axles {
                axle.suspension_damping = 0.0;
                axle.tyre_damping = 0.0;
            }
        }
        let run = match summary(&adaptive) {
            Ok(s) => s,
            Err(Error::Inaccurate { .. }) => {
                inaccurate += 1;
                continue;
            }
            Err(e) => panic!("case {case} {preset} {overrides:?} at {tolerance:e}: {e}"),
        };
        *pairs.entry(run.integrator.clone()).or_insert(0) += 1;
        let mut fixed = adaptive.clone();
        fixed.solver.integration = Integration::Fixed { step: 0.02 };
        fixed.solver.max_error = 1.0;
        let reference = summary(&fixed).unwrap_or_else(|e| panic!("case {case} fixed: {e}"));
        for ((name, a), (_, f)) in extremes(&run).iter().zip(extremes(&reference)) {
            let difference = (a.value - f.value).abs();
            let allowed = a.error + f.error;
            assert!(
                difference <= allowed,
                "case {case} {preset} {overrides:?} at tolerance {tolerance:e} ({}): {name} {} \
                 against {} at fixed steps: {difference:e} beyond the estimates {allowed:e}",
                run.integrator,
                a.value,
                f.value
            );
            if allowed > 0.0 {
                worst = worst.max(difference / allowed);
            }
        }
        agreed += 1;
    }
    eprintln!(
        "{agreed} agree (largest difference {worst:.2} of the two estimates), {inaccurate} \
         exit 3 on their estimate; by pair {pairs:?}"
    );
    assert!(agreed >= cases / 2, "{agreed} of {cases} ran");
    assert_eq!(pairs.len(), 2, "both pairs exercised: {pairs:?}");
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
        number(&c["x_at_deflection_max"]),
    );
    assert!((px - cx).abs() < 1e-4, "{px} against {cx}");
}

/// A level approach on which the vehicle rests in equilibrium is not
/// integrated, under every integrator: starting 20 m early takes exactly
/// the steps of a start at the deck, and every peak is the same up to
/// rounding (the physics is invariant under the time shift). On a rough
/// approach the vehicle moves, so there the early start costs steps.
#[test]
fn a_level_approach_is_not_integrated() {
    let run = |extra: &[&str]| {
        let mut sets: Vec<String> = vec!["solver.m=[1]".into()];
        sets.extend(extra.iter().map(|s| s.to_string()));
        let scenario = load("tractor-semitrailer", &sets);
        let crossing = setup::crossing(&scenario).unwrap();
        crossing.run(None, scenario.solver.max_error).unwrap()
    };
    let schemes = [
        ["solver.integrator=\"rkn4\"", "solver.max_error=1e-3"],
        ["solver.integrator=\"exponential\"", "solver.max_error=1e-3"],
        ["solver.integrator=\"adaptive\"", "solver.tolerance=1e-8"],
    ];
    // At 20 m/s the entry time `−start/v` of a start of −13.1 m rounds so
    // that the front wheel is 1.8e-15 m past the deck's edge there; the
    // others land on it exactly.
    let starts = [
        "vehicle.start=-20",
        "vehicle.start=-13.1",
        "vehicle.start=-2.2",
    ];
    for (integrator, start) in schemes.iter().zip(starts.iter().cycle()) {
        let at_deck = run(integrator);
        let early = run(&[&integrator[..], &[start]].concat());
        assert_eq!(early.steps, at_deck.steps, "{integrator:?} {start}");
        let peaks = early.maxima.iter().zip(&at_deck.maxima);
        for (k, (e, d)) in peaks.enumerate() {
            if e.value.is_nan() && d.value.is_nan() {
                continue;
            }
            let scale = early.estimate.scales[k];
            let gap = (e.value - d.value).abs() / scale;
            assert!(gap <= 1e-9, "{integrator:?}: peak {k} moved by {gap:e}");
        }
    }
    let rough = ["road.class=\"B\"", "road.envelope=0.24"];
    let at_deck = run(&rough);
    let early = run(&[&rough[..], &["vehicle.start=-20"]].concat());
    assert!(
        early.steps.0 > at_deck.steps.0,
        "{:?} {:?}",
        early.steps,
        at_deck.steps
    );
}

/// Modes no wheel excites cost nothing: a planar vehicle on the centre
/// lane loads no antisymmetric mode (`Y(−η) = −Y(η)`, by `plate-modes`'
/// own parity), so those are set apart and not integrated, and the peaks
/// are those of a lane 1e-7 of the width off centre, where every
/// mode is integrated and the antisymmetric ones move by about that share.
/// Fails if a symmetric mode is set apart or an antisymmetric one is
/// integrated (the sets differ), or if setting them apart moves a peak.
#[test]
fn modes_no_wheel_excites_are_not_integrated() {
    let run = |lane: &str| {
        let sets = [
            "solver.m=[1, 2]".to_string(),
            format!("vehicle.lane={lane}"),
        ];
        let scenario = load("tractor-semitrailer", &sets);
        let crossing = setup::crossing(&scenario).unwrap();
        let run = crossing
            .run(Some(20_000), scenario.solver.max_error)
            .unwrap();
        (scenario, crossing, run)
    };
    let (scenario, centred, on_centre) = run("0.0");
    let (_, off, off_centre) = run("1e-7");
    let antisymmetric: Vec<(u32, u32)> = [1, 2]
        .into_iter()
        .flat_map(|m| plate_modes::modes(&scenario.plate, m, 5).unwrap())
        .filter(|mode| mode.parity == plate_modes::Parity::Antisymmetric)
        .map(|mode| (mode.m, mode.n))
        .collect();
    let mut set_apart: Vec<(u32, u32)> = centred.deck.unexcited.iter().map(|(id, _)| *id).collect();
    set_apart.sort_unstable();
    assert_eq!(set_apart, antisymmetric);
    assert_eq!(antisymmetric.len(), 4);
    assert_eq!(centred.system.modes(), 10 - 4);
    assert!(off.deck.unexcited.is_empty());
    assert_eq!(off.system.modes(), 10);
    // The probe sets apart its own antisymmetric modes too.
    assert!(!centred.deck.unexcited_probe.is_empty());
    assert!(off.deck.unexcited_probe.is_empty());
    let peaks = on_centre.maxima.iter().zip(&off_centre.maxima);
    for (k, (c, o)) in peaks.enumerate() {
        if c.value.is_nan() && o.value.is_nan() {
            continue;
        }
        let gap = (c.value - o.value).abs() / on_centre.estimate.scales[k];
        // 6.1e-6 at 1e-6 off centre: linear in the offset.
        assert!(gap <= 5e-6, "peak {k} moved by {gap:e}");
    }
    // The recorded `phi` keeps every retained mode by frequency, 0 where
    // set apart, the rest as off centre.
    let resting: Vec<bool> = off
        .deck
        .modes
        .ids
        .iter()
        .map(|id| antisymmetric.contains(id))
        .collect();
    let scale = off_centre
        .samples
        .iter()
        .flat_map(|s| s.phi.iter().map(|p| p.abs()))
        .fold(0.0, f64::max);
    // The static lines' kinks differ off centre, and with them a few
    // sample times: compare at the shared ones.
    let mut shared = 0;
    for c in &on_centre.samples {
        let Some(o) = off_centre.samples.iter().find(|o| o.t == c.t) else {
            continue;
        };
        shared += 1;
        assert_eq!(c.phi.len(), 10);
        for ((&pc, &po), &rests) in c.phi.iter().zip(&o.phi).zip(&resting) {
            assert!(!rests || pc == 0.0, "a mode set apart moved: {pc}");
            assert!((pc - po).abs() <= 1e-5 * scale, "{pc} against {po}");
        }
    }
    assert!(shared > 1000, "{shared} samples at shared times");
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
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} against {b}");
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
    assert!((s.interaction_force.max - 1.0).abs() < 1e-3);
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
    let ratio = far.static_deflection.abs() / centre.static_deflection.abs();
    assert!(ratio < 1e-3, "{ratio:e}");
    assert_eq!((far.afd_max, far.afm_max), (None, None));
    assert!(far.deflection_max.is_finite() && far.deflection_max != 0.0);
    assert!(centre.afd_max.is_some());
}

/// Responses converge with the number of modes: the tractor-semitrailer on
/// an eccentric lane of the plate, with 5, 7 and 9 transverse modes, against
/// 13. The largest relative difference of the points' peak deflections and
/// moments from the 13-mode values shrinks with every step up (single peaks
/// may meet the reference early, within the integration's estimate of about
/// 1e-5), and every peak is within 1e-4 at 9 modes.
#[test]
fn responses_converge_with_the_number_of_modes() {
    let run = |n: usize| {
        let overrides = [
            "vehicle.lane=0.25".to_string(),
            "solver.m=[1]".to_string(),
            format!("solver.n={n}"),
            "solver.step=0.05".to_string(),
        ];
        summary(&load("tractor-semitrailer", &overrides)).unwrap()
    };
    let peaks = |s: &Summary| -> Vec<(String, f64)> {
        s.points
            .iter()
            .flat_map(|p| {
                [
                    (format!("W max at y/b = {}", p.y), p.deflection_max),
                    (format!("M max at y/b = {}", p.y), p.moment_max),
                ]
            })
            .collect()
    };
    let reference = peaks(&run(13));
    let mut largest = Vec::new();
    let mut last = Vec::new();
    for n in [5, 7, 9] {
        let differences: Vec<f64> = peaks(&run(n))
            .iter()
            .zip(&reference)
            .map(|((_, value), (_, exact))| ((value - exact) / exact).abs())
            .collect();
        eprintln!("{n} modes: relative differences from 13 modes {differences:?}");
        largest.push(differences.iter().copied().fold(0.0, f64::max));
        last = differences;
    }
    assert!(
        largest.windows(2).all(|w| w[1] < w[0]),
        "the largest differences at 5, 7, 9 modes: {largest:?}"
    );
    for (d, (name, _)) in last.iter().zip(&reference) {
        assert!(*d < 1e-4, "{name}: {d:e} from 13 modes at 9");
    }
}
