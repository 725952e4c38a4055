//! `bridgedyn run` end to end: MCAP read back by an independent reader,
//! byte-identical outputs, the two vehicle forms, and errors.

mod common;

use common::{bridgedyn, json_doc, scratch_dir, succeeded};
use serde_json::Value;
use std::path::PathBuf;

/// The Fig. 11 case: beam-and-slab, eccentric lane, α = 0.174, δ1 = 0.6, δ2 = 1.
const FIG11: [&str; 8] = [
    "--set",
    "load.lane=0.45",
    "--set",
    "load.speed_parameter=0.174",
    "--set",
    "load.frequency_ratio=0.6",
    "--set",
    "load.mass_ratio=1.0",
];

fn scratch(name: &str) -> PathBuf {
    scratch_dir("cli_run").join(name)
}

fn run_case(extra: &[&str], mcap: &std::path::Path, summary: &std::path::Path) {
    succeeded(
        bridgedyn()
            .args(["run", "configs/beam-and-slab.toml"])
            .args(FIG11)
            .args(extra)
            .args([
                "-o",
                mcap.to_str().unwrap(),
                "--summary",
                summary.to_str().unwrap(),
            ]),
    );
}

#[test]
fn mcap_is_read_back_by_an_independent_reader() {
    let (mcap, summary) = (scratch("fig11.mcap"), scratch("fig11.json"));
    run_case(&[], &mcap, &summary);
    common::read_back(&mcap, &summary);
}

#[test]
fn identical_input_gives_identical_bytes() {
    let (a, sa) = (scratch("same-a.mcap"), scratch("same-a.json"));
    let (b, sb) = (scratch("same-b.mcap"), scratch("same-b.json"));
    run_case(&[], &a, &sa);
    run_case(&[], &b, &sb);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_eq!(std::fs::read(&sa).unwrap(), std::fs::read(&sb).unwrap());
}

fn summary_json(args: &[&str]) -> Value {
    let all = [&["configs/beam-and-slab.toml"], args].concat();
    json_doc("run", &all)
}

/// The physical form of the same vehicle gives the same crossing: M = δ2 ρab,
/// k = M (δ1 p11)², v = a α p11 / π, with p11 from `bridgedyn modes`.
#[test]
fn physical_and_nondimensional_vehicles_agree() {
    let out = bridgedyn()
        .args(["modes", "configs/beam-and-slab.toml", "--json"])
        .output()
        .unwrap();
    let modes: Value = serde_json::from_slice(&out.stdout).unwrap();
    let p11 = modes["modes"][0]["omega"].as_f64().unwrap();
    let (a, b, rho) = (20.0, 10.0, 90.0);
    let mass = 1.0 * rho * a * b;
    let stiffness = mass * (0.6 * p11).powi(2);
    let speed = a * 0.174 * p11 / std::f64::consts::PI;
    let nondimensional = summary_json(&FIG11);
    let physical = summary_json(&[
        "--set",
        "load.lane=0.45",
        "--set",
        &format!("load.mass={mass}"),
        "--set",
        &format!("load.stiffness={stiffness}"),
        "--set",
        &format!("load.speed={speed}"),
    ]);
    let (n, p) = (&nondimensional["points"], &physical["points"]);
    for k in 0..3 {
        for key in ["afd_max", "afm_max", "x_at_afd_max"] {
            let (x, y) = (n[k][key].as_f64().unwrap(), p[k][key].as_f64().unwrap());
            assert!((x - y).abs() <= 1e-9 * x.abs(), "{key}: {x} vs {y}");
        }
    }
    let (x, y) = (
        nondimensional["interaction_force"]["max"].as_f64().unwrap(),
        physical["interaction_force"]["max"].as_f64().unwrap(),
    );
    assert!((x - y).abs() <= 1e-9 * x);
}

#[test]
fn vehicle_errors_are_named() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["--set", "load.speed_parameter=0.1", "--set", "load.mass=5"],
            "not both",
        ),
        (
            &[
                "--set",
                "load.speed_parameter=0.1",
                "--set",
                "load.frequency_ratio=0.5",
            ],
            "load.mass_ratio is missing",
        ),
        (
            &[
                "--set",
                "load.speed_parameter=-1",
                "--set",
                "load.frequency_ratio=0.5",
                "--set",
                "load.mass_ratio=1",
            ],
            "load.speed_parameter = -1",
        ),
        (
            &[
                "--set",
                "load.speed_parameter=0.1",
                "--set",
                "load.frequency_ratio=0",
                "--set",
                "load.mass_ratio=1",
                "--set",
                "load.initial_oscillation=0.2",
            ],
            "constant force",
        ),
    ];
    for (args, needle) in cases {
        let out = bridgedyn()
            .args(["run", "configs/beam-and-slab.toml"])
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(needle) && !err.contains("panicked"), "{err}");
    }
    let out = bridgedyn()
        .args(["run", "configs/beam-and-slab.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("no vehicle")
    );
}

#[test]
fn contact_loss_is_warned_once_and_reported() {
    let out = succeeded(
        bridgedyn()
            .args(["run", "configs/beam-and-slab.toml"])
            .args(FIG11)
            .arg("--json"),
    );
    let err = String::from_utf8(out.stderr).unwrap();
    let lost = "contact force becomes negative";
    assert_eq!(err.matches(lost).count(), 1, "{err}");
    let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["contact_lost"], true);
    let x = summary["x_at_contact_lost"].as_f64().unwrap();
    assert!(
        err.contains(&format!("{x:.4}"))
            && summary["interaction_force"]["min"].as_f64().unwrap() < 0.0
    );
}

/// Every shipped history-figure config runs; with δ3 = 0.75 the spring starts
/// compressed by 0.75 Mg/k, so `R(0) = 1.75 Mg` exactly (Fig. 16's largest
/// force, since its load bottoms late).
#[test]
fn paper_history_configs_run() {
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/paper");
    let mut seen = 0;
    for entry in std::fs::read_dir(folder).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let history = [
            "fig10", "fig11", "fig12", "fig13", "fig14", "fig15", "fig16",
        ];
        if !history.iter().any(|h| name == format!("{h}.toml")) {
            continue;
        }
        let out = succeeded(bridgedyn().args(["run", path.to_str().unwrap(), "--json"]));
        let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
        let force = &summary["interaction_force"];
        assert!(
            force["max"].as_f64().unwrap() > 1.0 && force["min"].as_f64().unwrap() < 1.0,
            "{name}"
        );
        if name == "fig16.toml" {
            let x = force["x_at_max"].as_f64().unwrap();
            assert!(
                (force["max"].as_f64().unwrap() - 1.75).abs() <= 1e-12 && x <= 1e-6,
                "{force}"
            );
        }
        seen += 1;
    }
    assert_eq!(seen, 7, "Figs. 10-16");
}

/// An output that cannot be written is a usage error naming the path, and an
/// existing file is not replaced by a failed run.
#[test]
fn unwritable_outputs_fail_cleanly() {
    let missing = scratch("no-such-folder").join("run.mcap");
    let out = bridgedyn()
        .args(["run", "configs/paper/fig11.toml", "-o"])
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("cannot write") && err.contains("run.mcap") && !missing.exists(),
        "{err}"
    );
    let existing = scratch("keep.json");
    std::fs::write(&existing, "previous").unwrap();
    let out = bridgedyn()
        .args([
            "run",
            "configs/paper/fig11.toml",
            "--set",
            "load.mass_ratio=-1",
            "--summary",
        ])
        .arg(&existing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "previous");
}

/// Beam theory has no width: a beam run takes a patch and a track wider
/// than `bridge.width`, which a plate refuses.
#[test]
fn a_beam_does_not_check_the_patch_across_the_width() {
    let narrow = ["--set", "bridge.width=1", "--set", "bridge.span=25"];
    for config in [
        "configs/paper/fig02.toml",
        "configs/vehicles/two-axle-truck.toml",
    ] {
        let run = |model: &str| {
            bridgedyn()
                .args(["run", config])
                .args(narrow)
                .args(["--set", &format!("bridge.model=\"{model}\"")])
                .output()
                .unwrap()
        };
        let beam = run("beam");
        assert!(
            beam.status.success(),
            "{config}: {}",
            String::from_utf8_lossy(&beam.stderr)
        );
        let plate = run("plate");
        assert_eq!(plate.status.code(), Some(2), "{config}");
        assert!(String::from_utf8_lossy(&plate.stderr).contains("lane"));
    }
}
