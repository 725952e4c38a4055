//! `[vehicle]` configs and `bridgedyn vehicle`: the paper's sprung mass
//! written as a vehicle gives the `[load]` numbers; VBI-2D's public
//! verification case on a beam; the written-out presets are the presets;
//! overrides by index; refusals that name their key.

mod common;

use common::{bridgedyn, json_doc, scratch_dir};
use serde_json::Value;
use std::path::PathBuf;

const FIG11: &str = "configs/paper/fig11.toml";
const VBI2D_SMOOTH: &str = "configs/verification/vbi2d-smooth.toml";
const PRESETS: [&str; 5] = vehicle::presets::NAMES;

fn write(name: &str, text: &str) -> PathBuf {
    let path = scratch_dir("cli_vehicle").join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Runs `bridgedyn ARGS`, asserts exit 2 and every needle in the message.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let out = bridgedyn().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: `{needle}` not in: {err}");
    }
    err
}

/// Every number under `a` equals the one at the same place under `b` to
/// `rel` of the larger, or both are null.
fn assert_same_numbers(a: &Value, b: &Value, rel: f64, at: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (key, value) in x {
                assert_same_numbers(value, &y[key], rel, &format!("{at}.{key}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                assert_same_numbers(p, q, rel, &format!("{at}[{i}]"));
            }
        }
        (Value::Number(_), Value::Number(_)) => {
            let (p, q) = (number(a), number(b));
            let scale = p.abs().max(q.abs()).max(f64::MIN_POSITIVE);
            assert!((p - q).abs() <= rel * scale, "{at}: {p:e} against {q:e}");
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// Fig. 11 (α = 0.174, δ1 = 0.6, δ2 = 1) as a `[vehicle]`: M = δ2 ρab and
/// k = M (δ1 p11)², with p11 from `bridgedyn modes`.
#[test]
fn the_papers_sprung_mass_as_a_vehicle_gives_the_load_numbers() {
    let modes = json_doc("modes", &[FIG11]);
    let p11 = number(&modes["modes"][0]["omega"]);
    assert_eq!(
        (
            modes["modes"][0]["m"].as_u64(),
            modes["modes"][0]["n"].as_u64()
        ),
        (Some(1), Some(1))
    );
    let mass = 1.0 * 90.0 * 20.0 * 10.0;
    let stiffness = mass * (0.6 * p11).powi(2);
    let fig11 = std::fs::read_to_string(FIG11).unwrap();
    let bridge = &fig11[fig11.find("[bridge]").unwrap()..fig11.find("[load]").unwrap()];
    let text = format!(
        "{bridge}\n[vehicle]\nspeed_parameter = 0.174\nlane = 0.45\npatch = 0.025\n\
         [[vehicle.body]]\nmass = {mass:?}\ncentre = 0.0\n\
         [[vehicle.axle]]\nposition = 0.0\nsuspension_stiffness = {stiffness:?}\n\
         [output]\npoints = [-0.45, 0.0, 0.45]\n[solver]\nm = [1]\nn = 5\n"
    );
    let config = write("fig11-as-vehicle.toml", &text);
    // As given, and on a damped bridge, a rough road and with unilateral
    // contact, which the [load] takes as any vehicle does.
    for extra in [
        &[][..],
        &["bridge.damping=0.02", "bridge.damping_model=\"rayleigh\""][..],
        &["road.class=\"B\"", "road.envelope=0.24", "road.seed=3"][..],
        &["solver.contact=\"unilateral\"", "load.speed_parameter=0.3"][..],
    ] {
        // The [load] form names the speed parameter under load.
        let with = |config: &str, table: &str| {
            let sets: Vec<String> = extra
                .iter()
                .flat_map(|set| ["--set".to_string(), set.replace("load.", table)])
                .collect();
            let mut args = vec![config];
            args.extend(sets.iter().map(String::as_str));
            json_doc("run", &args)
        };
        let as_vehicle = with(config.to_str().unwrap(), "vehicle.");
        let as_load = with(FIG11, "load.");
        // On a road the estimates' differences of nearly equal runs carry
        // more rounding than on the level deck.
        let estimates = if extra.is_empty() { 1e-9 } else { 1e-6 };
        assert_same_as_load(&as_vehicle, &as_load, estimates, &format!("{extra:?}"));
    }
}

/// The vehicle form's summary against the `[load]` form's: p11 from the
/// modes' JSON (shortest round-trip digits) and from the solver agree to
/// rounding, so the numbers to 1e-12 and their estimates, differences of
/// nearly equal runs, to `estimates`.
fn assert_same_as_load(as_vehicle: &Value, as_load: &Value, estimates: f64, what: &str) {
    for key in ["interaction_force", "points", "axles"] {
        assert_same_numbers(
            &peaks_only(&as_vehicle[key]),
            &peaks_only(&as_load[key]),
            1e-12,
            &format!("{what} {key}"),
        );
        assert_same_numbers(
            &as_vehicle[key],
            &as_load[key],
            estimates,
            &format!("{what} {key}"),
        );
    }
    for key in [
        "error_estimate",
        "truncation_estimate",
        "step_s",
        "contact_lost",
    ] {
        assert_same_numbers(
            &as_vehicle[key],
            &as_load[key],
            estimates,
            &format!("{what} {key}"),
        );
    }
}

/// The same fields with every `*_error` and `x_at_*` left out: the peaks'
/// values, which Brent's method finds far closer than their places.
fn peaks_only(v: &Value) -> Value {
    match v {
        Value::Object(map) => Value::Object(
            map.iter()
                .filter(|(k, _)| !k.ends_with("_error") && !k.starts_with("x_at"))
                .map(|(k, v)| (k.clone(), peaks_only(v)))
                .collect(),
        ),
        Value::Array(items) => Value::Array(items.iter().map(peaks_only).collect()),
        other => other.clone(),
    }
}

/// The paper's sprung mass on a damped bridge: damping lowers the peak
/// deflection.
#[test]
fn a_damped_bridge_lowers_the_peak_deflection() {
    let undamped = json_doc("run", &[VBI2D_SMOOTH]);
    let damped = json_doc("run", &[VBI2D_SMOOTH, "--set", "bridge.damping=0.05"]);
    let deflection = |s: &Value| number(&s["points"][0]["deflection_max"]);
    assert!(
        deflection(&damped) < deflection(&undamped),
        "{} against {}",
        deflection(&damped),
        deflection(&undamped)
    );
}

/// VBI-2D's verification case (a sprung mass at 25 m/s on a 25 m beam,
/// smooth road): DAF 1.10924 from an independent converged modal solution,
/// 4.18545e-4 m at t = 0.436 s from VBI-2D at its 1 ms Newmark step, and
/// the static midspan deflection M g L³ / (48 EI).
#[test]
fn the_beam_reproduces_vbi2ds_smooth_verification_case() {
    let summary = json_doc("run", &[VBI2D_SMOOTH]);
    let point = &summary["points"][0];
    let (afd, afd_error) = (number(&point["afd_max"]), number(&point["afd_max_error"]));
    assert!(
        (afd - 1.10924).abs() <= afd_error + 5e-6,
        "DAF {afd} ± {afd_error}"
    );
    let deflection = number(&point["deflection_max"]);
    assert!(
        (deflection / 4.18545e-4 - 1.0).abs() < 2e-3,
        "max deflection {deflection:e}"
    );
    let time = number(&point["x_at_deflection_max"]) * 25.0 / 25.0;
    assert!((time - 0.436).abs() < 2e-3, "at t = {time}");
    let closed_form = 5750.0 * 9.81 * 25f64.powi(3) / (48.0 * 4.86535e10);
    let static_deflection = number(&point["static_deflection"]);
    assert!(
        (static_deflection / closed_form - 1.0).abs() < 1e-6,
        "{static_deflection:e}"
    );
    // The modes the paper's split leaves out barely matter: 5 against 10.
    let five = json_doc("run", &[VBI2D_SMOOTH, "--set", "solver.m=[1,2,3,4,5]"]);
    let afd_5 = number(&five["points"][0]["afd_max"]);
    assert!(
        (afd_5 - afd).abs() < 2e-5,
        "5 modes {afd_5} against 10 modes {afd}"
    );
}

#[test]
fn the_written_out_presets_are_the_presets() {
    for name in PRESETS {
        let file = format!("configs/vehicles/{name}.toml");
        let written = json_doc("vehicle", &[&file]);
        let preset = write(
            &format!("{name}.toml"),
            &format!("[vehicle]\npreset = \"{name}\"\n"),
        );
        let built_in = json_doc("vehicle", &[preset.to_str().unwrap()]);
        for key in ["weight", "dofs", "axles", "frequencies_hz"] {
            assert_eq!(written[key], built_in[key], "{name}: {key}");
        }
    }
}

#[test]
fn static_axle_loads_balance_the_weight() {
    for name in PRESETS {
        let report = json_doc("vehicle", &[&format!("configs/vehicles/{name}.toml")]);
        let weight = number(&report["weight"]);
        let axles = report["axles"].as_array().unwrap();
        let total: f64 = axles.iter().map(|a| number(&a["static_load"])).sum();
        let shares: f64 = axles.iter().map(|a| number(&a["share"])).sum();
        assert!(
            (total / weight - 1.0).abs() < 1e-12,
            "{name}: {total} against {weight}"
        );
        assert!((shares - 1.0).abs() < 1e-12, "{name}: shares {shares}");
    }
}

/// A planar preset made 3-D by `--set`: the axle gains a wheel and the body
/// a roll; its vertical loads cannot change.
#[test]
fn overrides_reach_an_axle_by_index() {
    let config = write("semi.toml", "[vehicle]\npreset = \"tractor-semitrailer\"\n");
    let config = config.to_str().unwrap();
    let planar = json_doc("vehicle", &[config]);
    let tracked = json_doc(
        "vehicle",
        &[
            config,
            "--set",
            "vehicle.axle.1.track=1.8",
            "--set",
            "vehicle.body.0.roll_inertia=3000",
        ],
    );
    assert_eq!(tracked["axles"][1]["wheels"], 2);
    let dofs = tracked["dofs"].as_array().unwrap();
    assert_eq!(dofs.len(), planar["dofs"].as_array().unwrap().len() + 2);
    assert!(dofs.contains(&Value::from("body 0 roll")), "{dofs:?}");
    for (a, b) in planar["axles"]
        .as_array()
        .unwrap()
        .iter()
        .zip(tracked["axles"].as_array().unwrap())
    {
        let (p, q) = (number(&a["static_load"]), number(&b["static_load"]));
        assert!((p - q).abs() <= 1e-9 * p, "{p} against {q}");
    }
}

#[test]
fn bad_vehicles_are_refused_by_key() {
    let semi = write(
        "semi-bad.toml",
        "[vehicle]\npreset = \"tractor-semitrailer\"\n",
    );
    let semi = semi.to_str().unwrap();
    refused(
        &["vehicle", semi, "--set", "vehicle.axle.7.track=1"],
        &["vehicle.axle.7", "5 axles"],
    );
    refused(
        &["vehicle", semi, "--set", "vehicle.preset=bus"],
        &["vehicle.preset", "\"full-car\""],
    );
    refused(
        &["vehicle", semi, "--set", "vehicle.axle.1.track=1.8"],
        &["vehicle.body.0.roll_inertia", "rolls"],
    );
    refused(
        &["vehicle", semi, "--set", "vehicle.axle.2.position=1"],
        &["vehicle.axle.2.position", "front first"],
    );
    refused(
        &["vehicle", semi, "--set", "vehicle.axle.0.wheel_mass=1"],
        &["--set vehicle.axle.0.wheel_mass=1", "wheel_mass"],
    );
    let typo = write(
        "typo.toml",
        "[vehicle]\npreset = \"quarter-car\"\n\n[[vehicle.axle]]\nposition = 0.0\nsprung = 1\n",
    );
    refused(
        &["vehicle", typo.to_str().unwrap()],
        &["typo.toml:6:1:", "sprung"],
    );
    let truck = "configs/vehicles/two-axle-truck.toml";
    refused(
        &["run", truck, "--set", "vehicle.speed=1e-6"],
        &["would take about", "raise vehicle.speed"],
    );
    refused(
        &["run", truck, "--set", "vehicle.start=50"],
        &["vehicle.start = 50", "before the end of the span"],
    );
    refused(
        &["run", FIG11, "--set", "bridge.damping=1"],
        &["bridge.damping = 1", "[0, 1)"],
    );
    refused(
        &["run", FIG11, "--set", "bridge.damping_model=viscous"],
        &["bridge.damping_model", "\"rayleigh\""],
    );
    let fig11 = std::fs::read_to_string(FIG11).unwrap();
    let both = write(
        "both.toml",
        &format!("{fig11}\n[vehicle]\npreset = \"sprung-mass\"\nspeed = 10.0\n"),
    );
    refused(
        &["run", both.to_str().unwrap()],
        &["[load] and [vehicle] exclude each other"],
    );
    refused(
        &[
            "run",
            "configs/vehicles/full-car.toml",
            "--set",
            "vehicle.lane=0.45",
        ],
        &["vehicle.lane = 0.45", "axle 0", "on the deck"],
    );
}

/// Runs `config` with `-o` and `--summary` into `name.mcap`, `name.json`.
fn run_with_mcap(name: &str, config: &str, extra: &[&str]) -> (PathBuf, PathBuf) {
    let dir = scratch_dir("cli_vehicle");
    let (mcap, summary) = (
        dir.join(format!("{name}.mcap")),
        dir.join(format!("{name}.json")),
    );
    let out = bridgedyn()
        .args(["run", config])
        .args(extra)
        .args([
            "-o",
            mcap.to_str().unwrap(),
            "--summary",
            summary.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (mcap, summary)
}

/// A multi-axle run's MCAP, read back by the independent reader: strict
/// schemas, every message valid, each message's wheels adding up to its
/// total force, each axle within the summary's extremes while on the deck,
/// no sample beyond the summary's peaks, `/summary` equal to the summary
/// file. Identical input gives identical bytes.
#[test]
fn a_multi_axle_mcap_is_read_back_by_an_independent_reader() {
    let config = "configs/vehicles/tractor-semitrailer.toml";
    let (mcap, summary) = run_with_mcap("semi", config, &[]);
    common::read_back(&mcap, &summary);
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(written["axles"].as_array().unwrap().len(), 5);
    assert_eq!(written["vehicle"]["dofs"].as_array().unwrap().len(), 8);
    let (again, _) = run_with_mcap("semi-again", config, &[]);
    assert_eq!(
        std::fs::read(&mcap).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

/// A full car on a rough road under unilateral contact: the independent
/// reader checks that flying wheels carry nothing and fly within their
/// axle's flights, and wheels on the ground have no gap.
#[test]
fn a_flying_wheel_in_the_mcap_carries_nothing_within_its_flights() {
    let (mcap, summary) = run_with_mcap(
        "car-flying",
        "configs/vehicles/full-car.toml",
        &[
            "--set",
            "road.psd=600e-6",
            "--set",
            "road.envelope=0.24",
            "--set",
            "vehicle.start=-10",
            "--set",
            "vehicle.speed=20",
            "--set",
            "solver.step=0.05",
            "--set",
            "solver.contact=\"unilateral\"",
        ],
    );
    common::read_back(&mcap, &summary);
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert!(written["flights"].as_u64().unwrap() > 0);
    let (vehicle, _) = common::run_messages(&mcap);
    let airborne = vehicle
        .iter()
        .flat_map(|v| v["wheels"].as_array().unwrap())
        .filter(|w| w["in_contact"] == false)
        .count();
    assert!(airborne > 0, "no sample shows a wheel in flight");
}

/// Facts the time histories must show. Before the first wheel reaches the
/// deck the bridge is at rest and the vehicle in its static equilibrium:
/// every deflection is 0 and every wheel carries its static load exactly.
/// A symmetric 3-D car on the centre lane loads its left and right wheels
/// alike, and the deck deflects alike at `±y`.
#[test]
fn a_multi_axle_mcap_shows_rest_before_the_deck_and_symmetry_on_the_centre() {
    let (mcap, summary) = run_with_mcap(
        "car-centre",
        "configs/vehicles/full-car.toml",
        &["--set", "vehicle.lane=0", "--set", "vehicle.start=-3"],
    );
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let axles = written["axles"].as_array().unwrap();
    let (vehicle, midspan) = common::run_messages(&mcap);
    assert!(vehicle.len() > 100, "{} samples", vehicle.len());
    let mut before = 0;
    for (v, m) in vehicle.iter().zip(&midspan) {
        let wheels = v["wheels"].as_array().unwrap();
        assert_eq!(wheels.len(), 4);
        assert_eq!(v["dofs"].as_array().unwrap().len(), 7);
        let on_approach = wheels.iter().all(|w| number(&w["x"]) <= 0.0);
        for pair in wheels.chunks(2) {
            let (left, right) = (number(&pair[0]["force"]), number(&pair[1]["force"]));
            assert!(
                (left - right).abs() <= 1e-9 * left.abs(),
                "t {}: {left} {right}",
                v["t"]
            );
            if on_approach {
                let axle = number(&pair[0]["axle"]) as usize;
                let share = 0.5 * number(&axles[axle]["static_load"]);
                assert!((left - share).abs() <= 1e-9 * share, "{left} vs {share}");
            }
        }
        let points = m["points"].as_array().unwrap();
        let w: Vec<f64> = points.iter().map(|p| number(&p["deflection"])).collect();
        if on_approach {
            before += 1;
            assert!(w.iter().all(|&w| w == 0.0), "{w:?} before the deck");
        }
        let scale = number(&written["points"][1]["static_deflection"]).abs();
        assert!((w[0] - w[2]).abs() <= 1e-9 * scale, "t {}: {w:?}", v["t"]);
    }
    assert!(before >= 10, "{before} samples before the deck");
}

#[test]
fn a_sweep_reaches_vehicle_keys() {
    let out = scratch_dir("cli_vehicle").join("speeds.csv");
    let config = "configs/vehicles/sprung-mass.toml";
    let status = bridgedyn()
        .args([
            "sweep",
            config,
            "--grid",
            "vehicle.speed=10,20",
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 6, "{csv}");
    let single = json_doc("run", &[config, "--set", "vehicle.speed=20"]);
    let afd: f64 = number(&single["points"][0]["afd_max"]);
    let row = rows
        .iter()
        .find(|r| r.starts_with("20,-0.45,"))
        .expect("the 20 m/s row");
    let column: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
    assert_eq!(column, afd, "{row}");
}

/// A sweep of multi-axle crossings: each row is the single run's numbers,
/// `axle_force_max` the largest of its axles', and the file is the same for
/// any `--jobs`.
#[test]
fn a_multi_axle_sweep_is_its_single_runs() {
    let dir = scratch_dir("cli_vehicle");
    let config = "configs/vehicles/two-axle-truck.toml";
    let mut texts = Vec::new();
    for jobs in ["1", "2"] {
        let out = dir.join(format!("truck-{jobs}.csv"));
        let args = [
            "sweep",
            config,
            "--grid",
            "vehicle.speed=15,25",
            "--grid",
            "vehicle.lane=0,0.2",
        ];
        let status = bridgedyn()
            .args(args)
            .args(["--jobs", jobs, "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        texts.push(std::fs::read_to_string(&out).unwrap());
    }
    assert_eq!(texts[0], texts[1], "--jobs 1 and 2 differ");
    let mut lines = texts[0].lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2 * 2 * 3);
    for row in &rows {
        let (speed, lane, y) = (row[0], row[1], row[column("y")]);
        let single = json_doc(
            "run",
            &[
                config,
                "--set",
                &format!("vehicle.speed={speed}"),
                "--set",
                &format!("vehicle.lane={lane}"),
            ],
        );
        let point = single["points"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["y"].as_f64() == y.parse().ok())
            .unwrap();
        let parse = |name: &str| row[column(name)].parse::<f64>().unwrap();
        assert_eq!(parse("afd_max"), number(&point["afd_max"]), "{row:?}");
        assert_eq!(
            parse("deflection_max"),
            number(&point["deflection_max"]),
            "{row:?}"
        );
        assert_eq!(
            parse("r_max"),
            number(&single["interaction_force"]["max"]),
            "{row:?}"
        );
        let axles = single["axles"].as_array().unwrap();
        let largest = axles
            .iter()
            .map(|a| number(&a["force_max"]))
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(parse("axle_force_max"), largest, "{row:?}");
        assert_eq!(row[column("status")], "ok");
    }
}

/// A `[load]` run reports its one axle as a multi-axle run does, `R/(Mg)`
/// on the deck, and its vehicle: one bounce at `δ1 p11 / 2π`, with `p11`
/// from `bridgedyn modes`.
#[test]
fn a_load_run_reports_its_axle_and_vehicle() {
    let summary = json_doc("run", &[FIG11]);
    let axle = &summary["axles"][0];
    let force = &summary["interaction_force"];
    assert_eq!(summary["axles"].as_array().unwrap().len(), 1);
    for (a, f) in [
        ("force_max", "max"),
        ("force_min", "min"),
        ("x_at_force_max", "x_at_max"),
        ("x_at_force_min", "x_at_min"),
    ] {
        assert_eq!(axle[a], force[f], "{a}");
    }
    let p11 = number(&json_doc("modes", &[FIG11])["modes"][0]["omega"]);
    let vehicle = &summary["vehicle"];
    assert_eq!(vehicle["dofs"], serde_json::json!(["body 0 bounce"]));
    let hz = number(&vehicle["frequencies_hz"][0]);
    assert!(
        (hz / (0.6 * p11 / (2.0 * std::f64::consts::PI)) - 1.0).abs() < 1e-12,
        "{hz}"
    );
    assert!((number(&vehicle["weight"]) / (18000.0 * 9.81) - 1.0).abs() < 1e-14);
    assert!((number(&axle["static_load"]) / (18000.0 * 9.81) - 1.0).abs() < 1e-14);
}

/// A sweep over `vehicle.preset` runs each preset: each row's factors are
/// that preset's single run.
#[test]
fn a_sweep_over_presets_runs_each_preset() {
    let truck = std::fs::read_to_string("configs/vehicles/two-axle-truck.toml").unwrap();
    let bridge = &truck[..truck.find("[vehicle]").unwrap()];
    let config = write(
        "by-preset.toml",
        &format!("{bridge}[vehicle]\npreset = \"two-axle-truck\"\nspeed = 20.0\nlane = 0.1\n"),
    );
    let config = config.to_str().unwrap();
    let out = scratch_dir("cli_vehicle").join("presets.csv");
    let grid = "vehicle.preset=quarter-car,tractor-semitrailer,full-car";
    let status = bridgedyn()
        .args(["sweep", config, "--grid", grid, "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    for preset in ["quarter-car", "tractor-semitrailer", "full-car"] {
        let single = json_doc(
            "run",
            &[config, "--set", &format!("vehicle.preset=\"{preset}\"")],
        );
        assert_eq!(single["vehicle"]["preset"], preset);
        let row = csv
            .lines()
            .find(|r| r.starts_with(&format!("{preset},0.45,")))
            .unwrap_or_else(|| panic!("no row of {preset} in {csv}"));
        let afm: f64 = row.split(',').nth(3).unwrap().parse().unwrap();
        assert_eq!(afm, number(&single["points"][2]["afm_max"]), "{row}");
    }
}
