//! Crossings of rough roads against independent facts: VBI-2D's public
//! verification ramp on a 25 m beam, undamped and with suspension damping
//! (the converged modal values 1.23774 and 1.22394, and VBI-2D's own
//! 1.238 and 1.226 at its 1 ms Newmark step, whose error they carry); and
//! a road raised uniformly, which changes nothing but the vehicle's height.

mod common;

use common::json_doc;
use serde_json::Value;

const RAMP: &str = "configs/verification/vbi2d-ramp.toml";
const SMOOTH: &str = "configs/verification/vbi2d-smooth.toml";

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Asserts that every point's AFD and AFM in summaries `a` and `b` agree
/// within their two estimates plus `relative` of the factor; `what` names
/// the comparison in messages.
fn assert_factors_agree(a: &Value, b: &Value, relative: f64, what: &str) {
    for (p, q) in a["points"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["points"].as_array().unwrap())
    {
        for key in ["afd_max", "afm_max"] {
            let (x, y) = (number(&p[key]), number(&q[key]));
            let allowed = number(&p[format!("{key}_error")]) + number(&q[format!("{key}_error")]);
            eprintln!(
                "{what}: {key} at y/b {}: {x} and {y} (allowed {allowed:.1e})",
                p["y"]
            );
            assert!(
                (x - y).abs() <= allowed + relative * x,
                "{what}: {key}: {x} against {y}"
            );
        }
    }
}

/// DAF at midspan with its estimate, and the largest deflection.
fn daf(args: &[&str]) -> (f64, f64, f64) {
    let s = json_doc("run", args);
    let p = &s["points"][0];
    (
        number(&p["afd_max"]),
        number(&p["afd_max_error"]),
        // The multi-axle summary gives {value, x, error}; the paper's a number.
        number(
            p["deflection_max"]
                .get("value")
                .unwrap_or(&p["deflection_max"]),
        ),
    )
}

/// The converged values to their five decimals' rounding, plus the run's
/// own estimate; VBI-2D's to about 2e-3 (its Newmark step's error, first
/// order in the damped case, whose damper it smears across the kinks).
#[test]
fn vbi2d_verification_ramp_is_reproduced() {
    let (value, error, deflection) = daf(&[RAMP]);
    eprintln!("ramp: DAF {value} ± {error:.1e}, max deflection {deflection:e} m");
    assert!((value - 1.23774).abs() <= error + 5e-6, "{value} ± {error}");
    assert!((value - 1.238).abs() <= 2e-3);
    assert!(
        (deflection / 4.67210e-4 - 1.0).abs() <= 2e-3,
        "{deflection}"
    );
    let damped = [
        RAMP,
        "--set",
        "vehicle.axle.0.suspension_damping=4e5",
        "--set",
        "solver.step=0.025",
    ];
    let (value, error, deflection) = daf(&damped);
    eprintln!("ramp, damped: DAF {value} ± {error:.1e}, max deflection {deflection:e} m");
    assert!((value - 1.22394).abs() <= error + 5e-6, "{value} ± {error}");
    // 1.226 is rounded to three decimals: 2e-3 and its half unit.
    assert!((value - 1.226).abs() <= 2.5e-3);
    assert!(
        (deflection / 4.62597e-4 - 1.0).abs() <= 2e-3,
        "{deflection}"
    );
}

/// A road raised 5 cm everywhere on the path (a step far behind the start)
/// lifts the vehicle, which starts in equilibrium on it, and changes no
/// force or response: the smooth case's numbers, through the multi-axle
/// crossing, within both estimates.
#[test]
fn a_uniformly_raised_road_changes_nothing() {
    let raised = [
        SMOOTH,
        "--set",
        "road.feature=[{kind = \"step\", position = -1000.0, height = 0.05}]",
    ];
    let (value, error, deflection) = daf(&raised);
    let (smooth, smooth_error, smooth_deflection) = daf(&[SMOOTH]);
    assert!(
        (value - smooth).abs() <= error + smooth_error,
        "{value} {smooth}"
    );
    assert!((deflection - smooth_deflection).abs() <= 1e-5 * smooth_deflection);
    let s = json_doc("run", &raised);
    let axle = &s["axles"][0];
    assert!((number(&axle["force_max"]) - 1.0).abs() < 0.05);
    assert_eq!(s["integrator"], "RKN4", "the multi-axle crossing ran it");
}

/// On a class C road (coherent tracks 1.8 m apart, 0.24 m envelope), the
/// full car from 10 m before the bridge at step 0.05: halving the step
/// moves every factor and axle force by less than the two runs' estimates,
/// and the road shakes every axle above its static load.
#[test]
fn a_rough_road_crossing_converges_within_its_estimate() {
    let base = [
        "configs/vehicles/full-car.toml",
        "--set",
        "road.class=\"C\"",
        "--set",
        "road.envelope=0.24",
        "--set",
        "vehicle.start=-10",
        "--set",
        "solver.step=0.05",
    ];
    // (At the default 0.1 the far edge's smallest deflection, a small uplift,
    // estimates 2e-3 and exits 3.)
    let coarse = json_doc("run", &base);
    let finer = json_doc(
        "run",
        &[&base[..], &["--set", "solver.step=0.025"]].concat(),
    );
    assert_factors_agree(&coarse, &finer, 0.0, "half the step");
    for (c, f) in coarse["axles"]
        .as_array()
        .unwrap()
        .iter()
        .zip(finer["axles"].as_array().unwrap())
    {
        let (a, b) = (number(&c["force_max"]), number(&f["force_max"]));
        let allowed = number(&c["force_max_error"]) + number(&f["force_max_error"]);
        assert!(
            (a - b).abs() <= allowed,
            "axle force {a} against {b}, allowed {allowed}"
        );
        assert!(a > 1.01, "a rough road shakes the axle: {a}");
    }
}

/// A study over seeds is a sweep: byte-identical for `--jobs` 1 and 2, and
/// each row the single run of its seed.
#[test]
fn a_seed_study_is_its_single_runs_for_any_jobs() {
    let dir = common::scratch_dir("road_run");
    let args = |jobs: &str, out: &std::path::Path| -> Vec<String> {
        [
            "sweep",
            "configs/vehicles/full-car.toml",
            "--set",
            "road.class=\"C\"",
            "--set",
            "road.envelope=0.24",
            "--set",
            "vehicle.start=-10",
            "--set",
            "solver.step=0.05",
            "--grid",
            "road.seed=1:4:1",
            "--jobs",
            jobs,
            "-o",
            out.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec()
    };
    let (one, two) = (dir.join("seeds-1.csv"), dir.join("seeds-2.csv"));
    common::ok(
        &args("1", &one)
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    common::ok(
        &args("2", &two)
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    let text = std::fs::read_to_string(&one).unwrap();
    assert_eq!(text, std::fs::read_to_string(&two).unwrap());
    let single = json_doc(
        "run",
        &[
            "configs/vehicles/full-car.toml",
            "--set",
            "road.class=\"C\"",
            "--set",
            "road.envelope=0.24",
            "--set",
            "vehicle.start=-10",
            "--set",
            "solver.step=0.05",
            "--set",
            "road.seed=3",
        ],
    );
    let row = text
        .lines()
        .find(|r| r.starts_with("3,0.45,"))
        .expect("seed 3's row");
    let afm: f64 = row.split(',').nth(3).unwrap().parse().unwrap();
    assert_eq!(afm, number(&single["points"][2]["afm_max"]), "{row}");
}

/// A generated road written by `bridgedyn road` (unenveloped) and read
/// back as `road.profile` with the same 0.24 m envelope gives the generated
/// road's run, within both runs' estimates and 2e-4 of each factor for the
/// two envelopes' difference. The generated road is enveloped
/// in its spectrum and read by its spline; the measured one is the exact
/// moving average of its linear interpolant, which also makes its slope
/// continuous. (Read back unenveloped, the linear interpolant's kinks every
/// 1 cm make the tyre damper's force jump, and the run exits 3.) The file is
/// written for a 21 m span from 21 m out, so that it covers the 20 m
/// crossing's path and envelope: a seed's road does not depend on the path.
#[test]
fn a_written_road_read_back_gives_the_same_run() {
    let dir = common::scratch_dir("road_run");
    let profile = dir.join("class-b.csv");
    let semi = "configs/vehicles/tractor-semitrailer.toml";
    let common_keys = ["--set", "vehicle.start=-20", "--set", "solver.step=0.05"];
    common::ok(&[
        "road",
        semi,
        "--set",
        "road.class=\"B\"",
        "--set",
        "vehicle.start=-21",
        "--set",
        "bridge.span=21.0",
        "-o",
        profile.to_str().unwrap(),
    ]);
    let config = dir.join("measured.toml");
    let text = std::fs::read_to_string(semi).unwrap();
    std::fs::write(
        &config,
        format!("{text}\n[road]\nprofile = \"class-b.csv\"\nenvelope = 0.24\n"),
    )
    .unwrap();
    let measured = json_doc(
        "run",
        &[&[config.to_str().unwrap()], &common_keys[..]].concat(),
    );
    let generated = json_doc(
        "run",
        &[
            &[
                semi,
                "--set",
                "road.class=\"B\"",
                "--set",
                "road.envelope=0.24",
            ],
            &common_keys[..],
        ]
        .concat(),
    );
    // The two envelopes differ by 1.3e-4 of the profile's rms
    // (`crates/road/tests/statistics.rs`): the runs' factors by about as
    // much of theirs.
    assert_factors_agree(&generated, &measured, 2e-4, "read back");
}
