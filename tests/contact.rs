//! Unilateral contact (`solver.contact = "unilateral"`) against independent
//! facts: a sprung mass dropping off a step on the rigid approach (its free
//! fall, its contact and its next flight in closed form), the energy of an
//! undamped truck bouncing on the rigid approach, Fig. 11's lift-off where
//! the linear force first crosses zero, and grazing wheels.

mod common;

use bridgedyn::config;
use bridgedyn::engine::contact::Flight;
use bridgedyn::engine::setup;
use common::json_doc;
use serde_json::Value;
use std::f64::consts::PI;
use std::path::Path;

const SPRUNG: &str = "configs/vehicles/sprung-mass.toml";
const TRUCK: &str = "configs/vehicles/two-axle-truck.toml";
const FIG11_VEHICLE: &str = "configs/verification/fig11-unilateral.toml";
const FIG11: &str = "configs/paper/fig11.toml";
/// The sprung-mass preset: VBI-2D's verification vehicle.
const MASS: f64 = 5750.0;
const STIFFNESS: f64 = 1.595e6;
const G: f64 = 9.81;
const SPEED: f64 = 10.0;

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Overrides for VBI-2D's 25 m beam, one mode, crossed from 30 m before the
/// bridge at 10 m/s, with a downward step of `drop` m at −28 m.
fn on_the_approach(drop: f64, extra: &[String]) -> Vec<String> {
    let mut set = vec![
        "bridge.model=\"beam\"".to_string(),
        "bridge.span=25.0".into(),
        "bridge.width=1.0".into(),
        "bridge.dx=4.86535e10".into(),
        "bridge.dy=4.86535e8".into(),
        "bridge.h=1.0e9".into(),
        "bridge.rho=18358.0".into(),
        "output.points=[0.0]".into(),
        "solver.m=[1]".into(),
        "solver.n=1".into(),
        format!("vehicle.speed={SPEED:?}"),
        "vehicle.lane=0.0".into(),
        "vehicle.patch=1e-5".into(),
        "vehicle.start=-30.0".into(),
        "solver.contact=\"unilateral\"".into(),
    ];
    if drop > 0.0 {
        set.push(format!(
            "road.feature=[{{kind=\"step\", position=-28.0, length=0.0, height={:?}}}]",
            -drop
        ));
    }
    set.extend(extra.iter().cloned());
    set
}

fn args<'a>(config: &'a str, set: &'a [String]) -> Vec<&'a str> {
    let mut all = vec![config];
    for s in set {
        all.extend(["--set", s.as_str()]);
    }
    all
}

/// The flights of axle 0 in a summary, as `(x_start, x_end, max_gap,
/// x_error)`.
fn flights(summary: &Value) -> Vec<(f64, Option<f64>, f64, f64)> {
    summary["axles"][0]["flights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            (
                number(&f["x_start"]),
                f["x_end"].as_f64(),
                number(&f["max_gap"]),
                number(&f["x_error"]),
            )
        })
        .collect()
}

/// A mass `M` on a massless spring `k` (static compression `δ = Mg/k`)
/// drops off a step of `h > δ` on a rigid road: the spring leaves the
/// ground at once and the mass falls freely for `sqrt(2(h − δ)/g)`. It lands
/// at `v = sqrt(2g(h − δ))` and, by energy, compresses the spring at most
/// to `δ + A` with `A = sqrt(2δh − δ²)`; the contact lasts
/// `(π + 2 asin(δ/A))/ω`, `ω = sqrt(k/M)`, after which it leaves at `v` and
/// flies for `2v/g` to a height `h − δ`. All before the bridge.
#[test]
fn a_mass_dropping_off_a_step_falls_and_bounces_as_in_closed_form() {
    let drop = 0.1;
    let set = on_the_approach(drop, &["solver.tolerance=1e-12".to_string()]);
    let summary = json_doc("run", &args(SPRUNG, &set));
    let flights = flights(&summary);
    let delta = MASS * G / STIFFNESS;
    let omega = (STIFFNESS / MASS).sqrt();
    let landing = (2.0 * G * (drop - delta)).sqrt();
    let amplitude = (2.0 * delta * drop - delta * delta).sqrt();
    let fall = (2.0 * (drop - delta) / G).sqrt();
    let contact = (PI + 2.0 * (delta / amplitude).asin()) / omega;
    let hop = 2.0 * landing / G;
    let seconds = |dx: f64| dx * 25.0 / SPEED;
    // The largest compression, on the approach: the total force over the
    // weight is the compression over δ. No force is ever below zero.
    let force = &summary["interaction_force"];
    let compression = delta * number(&force["max"]);
    eprintln!(
        "largest compression {compression:.15} m against {:.15} m",
        delta + amplitude
    );
    assert!(number(&force["x_at_max"]) < 0.0);
    assert!((compression - (delta + amplitude)).abs() <= 1e-9 * (delta + amplitude));
    assert!(number(&force["min"]) >= 0.0, "{force}");
    assert!(flights.len() >= 3, "{flights:?}");
    let (start, end, _, _) = flights[0];
    assert!(
        (seconds(start + 28.0 / 25.0)).abs() < 1e-11,
        "lift-off at the step"
    );
    let checks = [
        ("the free fall", seconds(end.unwrap() - start), fall),
        (
            "the first contact",
            seconds(flights[1].0 - end.unwrap()),
            contact,
        ),
        (
            "the next flight",
            seconds(flights[1].1.unwrap() - flights[1].0),
            hop,
        ),
        (
            "the next contact",
            seconds(flights[2].0 - flights[1].1.unwrap()),
            contact,
        ),
    ];
    for (what, got, expected) in checks {
        eprintln!("{what}: {got:.15} s against {expected:.15} s");
        assert!(
            (got - expected).abs() <= 1e-9 * expected,
            "{what}: {got} s against {expected} s"
        );
    }
    // The hop's height at the samples (every twentieth of a period), as
    // the top of a parabola sampled that finely allows.
    let height = flights[1].2;
    assert!(
        height <= drop - delta && height >= (drop - delta) * (1.0 - 1e-2),
        "max_gap {height} against {}",
        drop - delta
    );
    // Every flight before the bridge is the same hop.
    for f in &flights[1..] {
        if let (x, Some(y)) = (f.0, f.1)
            && y < 0.0
        {
            assert!((seconds(y - x) - hop).abs() <= 1e-9 * hop, "{f:?}");
        }
    }
}

/// The vehicle's energy from its static equilibrium on a level rigid
/// road, `½ q'ᵀ M q' + ½ qᵀ K_r q + Σ_w (½ k_w δ_w₊² − F_w e_wᵀ q)`, with
/// `K_r` the stiffness less the tyres' and `δ_w = F_w/k_w + e_wᵀ q − g_w`
/// each tyre's compression over a ground `g_w` below the level.
fn energy(vehicle: &vehicle::Vehicle, q: &[f64], v: &[f64], ground: &[f64]) -> f64 {
    let n = q.len();
    let q = nalgebra::DVector::from_column_slice(q);
    let v = nalgebra::DVector::from_column_slice(v);
    let mut rest = vehicle.stiffness.clone();
    let mut springs = 0.0;
    for (wheel, g) in vehicle.wheels.iter().zip(ground) {
        rest -= wheel.stiffness * &wheel.contact * wheel.contact.transpose();
        let e_q = wheel.contact.dot(&q);
        let compression = wheel.static_load / wheel.stiffness + e_q - g;
        springs += 0.5 * wheel.stiffness * compression.max(0.0).powi(2) - wheel.static_load * e_q;
    }
    assert_eq!(rest.nrows(), n);
    0.5 * v.dot(&(&vehicle.mass * &v)) + 0.5 * q.dot(&(&rest * &q)) + springs
}

/// An undamped two-axle truck drops 0.2 m off a step on the rigid approach
/// and bounces: from when its rear axle is past the step until its front
/// axle reaches the bridge, its energy stays what it was, across every
/// flight and landing.
#[test]
fn energy_is_conserved_across_flights_and_landings() {
    let drop = 0.2;
    let mut extra = vec!["solver.tolerance=1e-11".to_string()];
    for j in 0..2 {
        extra.push(format!("vehicle.axle.{j}.suspension_damping=0.0"));
        extra.push(format!("vehicle.axle.{j}.tyre_damping=0.0"));
    }
    let set = on_the_approach(drop, &extra);
    let scenario = config::load(Path::new(TRUCK), &set).unwrap();
    let config = scenario.vehicle.as_ref().unwrap();
    let crossing = setup::crossing(&scenario).unwrap();
    let run = crossing.run(Some(10_000_000), 1.0).unwrap();
    let vehicle = vehicle::Vehicle::new(&config.description, config.g).unwrap();
    let rear = vehicle
        .wheels
        .iter()
        .map(|w| w.position)
        .fold(0.0, f64::max);
    let settled: Vec<_> = run
        .samples
        .iter()
        .filter(|s| s.x * 25.0 > -28.0 + rear + 0.01 && s.x < 0.0)
        .collect();
    let ground = vec![drop; vehicle.wheels.len()];
    let energies: Vec<f64> = settled
        .iter()
        .map(|s| energy(&vehicle, &s.dofs, &s.dof_velocities, &ground))
        .collect();
    let scale = vehicle.weight * drop;
    let (lo, hi) = energies
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &e| (lo.min(e), hi.max(e)));
    let flights_on_approach = run
        .estimate
        .flights
        .iter()
        .filter(|(f, _)| {
            f.end
                .is_some_and(|t| crossing.system.start + SPEED * t < 0.0)
        })
        .count();
    eprintln!(
        "{} samples, {flights_on_approach} flights before the bridge; energy {lo:.9e} to {hi:.9e} J, \
         a spread of {:.2e} of W h = {scale:.3e} J",
        settled.len(),
        (hi - lo) / scale
    );
    assert!(
        flights_on_approach >= 4,
        "the truck must fly: {flights_on_approach}"
    );
    assert!(settled.len() > 1000);
    assert!(
        (hi - lo) <= 1e-8 * scale,
        "energy drifts by {:e} J",
        hi - lo
    );
    // Some wheel is off the ground at some sample, and it carries nothing.
    let airborne = settled
        .iter()
        .flat_map(|s| &s.wheels)
        .filter(|w| !w.in_contact)
        .inspect(|w| assert_eq!(w.force, 0.0))
        .count();
    assert!(airborne > 100, "{airborne}");
}

/// Fig. 11's sprung mass as a `[vehicle]`: under unilateral contact its
/// one flight starts where the linear model's force first crosses zero
/// (the paper's crossing locates that root itself: x/a = 0.9799), and up
/// to there every recorded sample is bit for bit the linear run's.
#[test]
fn fig11_flies_where_the_linear_force_crosses_zero_and_not_before() {
    let linear_load = json_doc("run", &[FIG11]);
    let x_lost = number(&linear_load["x_at_contact_lost"]);
    let unilateral = json_doc("run", &[FIG11_VEHICLE]);
    let flights = flights(&unilateral);
    assert_eq!(flights.len(), 1, "{flights:?}");
    let (start, end, gap, error) = flights[0];
    eprintln!("lift-off at {start} (estimate {error:e}); the paper's root {x_lost}");
    assert!((start - x_lost).abs() <= 1e-9, "{start} against {x_lost}");
    assert_eq!(format!("{start:.4}"), "0.9799");
    assert!(end.is_none() && gap > 0.0);
    assert_eq!(number(&unilateral["x_at_contact_lost"]), start);

    let scenario = config::load(Path::new(FIG11_VEHICLE), &[]).unwrap();
    let flying = setup::crossing(&scenario).unwrap();
    let mut linear_scenario = scenario.clone();
    linear_scenario.solver.contact = config::Contact::Linear;
    let linear = setup::crossing(&linear_scenario).unwrap();
    let (a, b) = (
        flying.run(Some(100_000), 1.0).unwrap(),
        linear.run(Some(100_000), 1.0).unwrap(),
    );
    let t_lift = a.estimate.flights[0].0.start;
    let before = |s: &&bridgedyn::engine::VehicleSample| s.t < t_lift;
    let (ours, theirs): (Vec<_>, Vec<_>) = (
        a.samples.iter().filter(before).collect(),
        b.samples.iter().filter(before).collect(),
    );
    assert!(ours.len() > 100);
    assert_eq!(ours, theirs);
    // After it the linear force pulls (R < 0) while the flying wheel carries
    // nothing.
    assert!(
        b.samples
            .iter()
            .any(|s| s.t > t_lift && s.wheels[0].force < 0.0)
    );
    assert!(
        a.samples
            .iter()
            .filter(|s| s.t > t_lift)
            .all(|s| s.wheels[0].force == 0.0 && !s.wheels[0].in_contact)
    );
}

/// The paper's `[load]` itself under unilateral contact (it runs through the
/// same engine as a `[vehicle]`): Fig. 11 flies once, from where its linear
/// force crosses zero, x/a = 0.9799, and the flight is the `[vehicle]`
/// form's to within both estimates.
#[test]
fn fig11_as_a_load_flies_from_x_0_9799() {
    let linear = json_doc("run", &[FIG11]);
    let x_lost = number(&linear["x_at_contact_lost"]);
    let unilateral = json_doc("run", &[FIG11, "--set", "solver.contact=\"unilateral\""]);
    let as_load = flights(&unilateral);
    assert_eq!(as_load.len(), 1, "{as_load:?}");
    let (start, end, gap, error) = as_load[0];
    assert_eq!(format!("{start:.4}"), "0.9799");
    assert!((start - x_lost).abs() <= 1e-9, "{start} against {x_lost}");
    assert!(end.is_none() && gap > 0.0);
    let (vehicle_start, _, _, vehicle_error) = flights(&json_doc("run", &[FIG11_VEHICLE]))[0];
    assert!(
        (start - vehicle_start).abs() <= error + vehicle_error + 1e-12,
        "{start} against {vehicle_start}"
    );
    assert_eq!(unilateral["contact"], "unilateral");
    assert!(number(&unilateral["interaction_force"]["min"]) >= 0.0);
}

/// The flights of a run with every field, for the grazing cases.
fn run_flights(set: &[String]) -> (Vec<(Flight, f64)>, usize) {
    let scenario = config::load(Path::new(SPRUNG), set).unwrap();
    let crossing = setup::crossing(&scenario).unwrap();
    let run = crossing.run(None, 1.0).unwrap();
    (run.estimate.flights, run.steps.0)
}

/// Wheels that graze the ground. Dropping off a step a hair deeper than
/// its static compression, the sprung mass bounces with hops of 0.02 s,
/// shorter than one step (0.024 s): each is found, once, lasts `2v/g` to
/// within its estimate, and costs a restart or two, not a stall. Dropping
/// by its static compression exactly, it touches the ground tangentially
/// at every bounce: no switch chatters there, and the run ends.
#[test]
fn a_grazing_wheel_neither_chatters_nor_stalls() {
    let delta = MASS * G / STIFFNESS;
    let hop: f64 = 0.02;
    // A hop of `hop` s after a fall of h − δ = g (hop/2)²/2.
    let drop = delta + G * (0.5 * hop).powi(2) / 2.0;
    // A drop far too small to lift the wheel, so that the approach is
    // integrated as the hops' is (a level one is not integrated at all).
    let (smooth, smooth_steps) = run_flights(&on_the_approach(1e-9, &[]));
    assert!(smooth.is_empty());
    let (hops, steps) = run_flights(&on_the_approach(drop, &[]));
    let contact_period = 2.0 * PI / (STIFFNESS / MASS).sqrt();
    // Bounces in the ~2.8 s before the bridge, each a contact of about a
    // period and a hop.
    let before_bridge = hops
        .iter()
        .filter(|(f, _)| f.end.is_some_and(|t| -30.0 + SPEED * t < 0.0))
        .count();
    let expected = (28.0 / SPEED / (contact_period + hop)).floor() as usize;
    eprintln!(
        "{before_bridge} hops before the bridge (about {expected}); {steps} steps against \
         {smooth_steps} on the level"
    );
    assert!(
        before_bridge >= expected && before_bridge <= expected + 2,
        "{hops:?}"
    );
    for (f, error) in hops.iter().skip(1) {
        if let Some(end) = f.end
            && -30.0 + SPEED * end < 0.0
        {
            let d = end - f.start;
            assert!(
                (d - hop).abs() <= error + 1e-6 * hop,
                "a hop of {d} s against {hop} s (estimate {error:e})"
            );
        }
    }
    assert!(steps <= smooth_steps + 4 * hops.len() + 8, "{steps} steps");
    let (tangent, _) = run_flights(&on_the_approach(delta, &[]));
    assert!(tangent.len() <= 1, "{tangent:?}");
}

/// Unilateral contact on a road that never lifts a wheel changes nothing:
/// the summary is the linear one's, number for number.
#[test]
fn without_flight_unilateral_contact_is_linear_contact() {
    let path = "configs/vehicles/tractor-semitrailer.toml";
    let base = [
        "--set",
        "road.class=\"A\"",
        "--set",
        "vehicle.start=-5",
        "--set",
        "solver.step=0.05",
    ];
    let linear = json_doc("run", &[&[path][..], &base].concat());
    let unilateral = json_doc(
        "run",
        &[
            &[path][..],
            &base,
            &["--set", "solver.contact=\"unilateral\""],
        ]
        .concat(),
    );
    assert_eq!(unilateral["flights"], 0);
    assert_eq!(linear["contact_lost"], false);
    for key in [
        "points",
        "axles",
        "interaction_force",
        "error_estimate",
        "steps",
    ] {
        assert_eq!(linear[key], unilateral[key], "{key}");
    }
}

/// A refusal names the key and what it takes: a value that is neither
/// contact model.
#[test]
fn contact_settings_that_cannot_run_are_refused_by_name() {
    for (config, value, expected) in [
        (FIG11_VEHICLE, "\"sticky\"", "must be \"linear\""),
        (FIG11, "\"sticky\"", "must be \"linear\""),
    ] {
        let out = common::bridgedyn()
            .args(["run", config, "--set", &format!("solver.contact={value}")])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("solver.contact") && err.contains(expected),
            "{err}"
        );
    }
}

/// A crossing that never leaves the road has one truncation estimate
/// whichever contact it runs under: the unilateral run's full shifted pass
/// agrees with the linear run's perturbation pass. (The shifted pass once
/// refined a moment's peak on a dense output extrapolated past its step,
/// and reported 1.2e5.)
#[test]
fn a_crossing_that_stays_on_the_road_truncates_alike_under_both_contacts() {
    let args = |contact: &str| {
        vec![
            "configs/vehicles/tractor-semitrailer.toml".to_string(),
            "--set".into(),
            "road.envelope=0.24".into(),
            "--set".into(),
            "vehicle.start=-20".into(),
            "--set".into(),
            "output.points=[0.0]".into(),
            "--set".into(),
            "road.class=\"C\"".into(),
            "--set".into(),
            "vehicle.speed=25".into(),
            "--set".into(),
            "road.seed=71".into(),
            "--set".into(),
            format!("solver.contact=\"{contact}\""),
        ]
    };
    let run = |contact: &str| {
        let args = args(contact);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        common::json_doc("run", &args)
    };
    let (linear, unilateral) = (run("linear"), run("unilateral"));
    assert_eq!(unilateral["flights"].as_u64(), Some(0));
    let (a, b) = (
        linear["truncation_estimate"].as_f64().unwrap(),
        unilateral["truncation_estimate"].as_f64().unwrap(),
    );
    assert!(b <= 1.5 * a && a <= 1.5 * b, "linear {a}, unilateral {b}");
}

/// The tractor-semitrailer on class D at 15 m/s (seed 29), where its rear
/// wheel grazes the ground at 2.6237 s with force and gap both nearly zero.
/// The dense output's positions (the gap) and velocities (the force) then
/// disagree by their interpolation error: the gap closes while the force
/// pulls, and a wheel that landed there lifted off again at once, more
/// than 100,000 times. It now flies on to a landing that does not pull:
/// the crossing exits 0 at defaults, and every peak is within its
/// estimate of a run at an eighth of its step.
#[test]
fn a_wheel_grazing_with_force_and_gap_at_odds_lands_once() {
    let set: Vec<String> = [
        "road.envelope=0.24",
        "vehicle.start=-20",
        "output.points=[0.0]",
        "solver.contact=\"unilateral\"",
        "road.class=\"D\"",
        "vehicle.speed=15",
        "road.seed=29",
    ]
    .map(String::from)
    .to_vec();
    let config = "configs/vehicles/tractor-semitrailer.toml";
    let run = json_doc("run", &args(config, &set));
    let mut finer = set.clone();
    finer.push(format!("solver.step={:?}", number(&run["step"]) / 8.0));
    finer.push("solver.max_error=1".into());
    let reference = json_doc("run", &args(config, &finer));
    assert!(number(&run["flights"]) >= 1.0);
    let mut compared = 0;
    let mut within = |a: &Value, b: &Value, key: &str| {
        let (x, y) = (number(&a[key]), number(&b[key]));
        let bound = number(&a[format!("{key}_error")]) + number(&b[format!("{key}_error")]);
        assert!(
            (x - y).abs() <= bound,
            "{key}: {x} against {y}, estimated {bound:e}"
        );
        compared += 1;
    };
    for (a, b) in run["points"]
        .as_array()
        .unwrap()
        .iter()
        .zip(reference["points"].as_array().unwrap())
    {
        for key in common::POINT_PEAKS {
            within(a, b, key);
        }
    }
    for (a, b) in run["axles"]
        .as_array()
        .unwrap()
        .iter()
        .zip(reference["axles"].as_array().unwrap())
    {
        for key in ["force_max", "force_min"] {
            within(a, b, key);
        }
    }
    within(
        &run["interaction_force"],
        &reference["interaction_force"],
        "max",
    );
    within(
        &run["interaction_force"],
        &reference["interaction_force"],
        "min",
    );
    assert_eq!(compared, 6 + 10 + 2);
}
