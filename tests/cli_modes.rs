//! `bridgedyn modes` end to end: outputs, overrides, errors and exit codes.

mod common;

use common::{bridgedyn, json_array, ok, scratch_dir};
use serde_json::Value;
use std::f64::consts::PI;
use std::path::PathBuf;

fn modes_json(args: &[&str]) -> Vec<Value> {
    json_array("modes", args, "modes")
}

/// A config file in the test scratch folder.
fn scratch_config(name: &str, text: &str) -> PathBuf {
    let path = scratch_dir("cli_modes").join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn stderr_of(args: &[&str], code: i32) -> String {
    let out = bridgedyn().args(args).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty(), "nothing goes to stdout on error");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn json_has_the_contract_fields_and_table2() {
    let modes = modes_json(&["configs/slab.toml"]);
    assert_eq!(modes.len(), 5);
    for key in [
        "m",
        "n",
        "symmetric",
        "alpha",
        "beta",
        "lambda",
        "omega",
        "frequency_hz",
    ] {
        assert!(modes.iter().all(|m| m.get(key).is_some()), "missing {key}");
    }
    for (mode, paper) in modes.iter().zip([20.27, 36.73, 80.57, 159.3]) {
        let hz = mode["frequency_hz"].as_f64().unwrap();
        assert!((hz - paper).abs() <= 2e-3 * paper, "{hz} vs {paper}");
        let omega = mode["omega"].as_f64().unwrap();
        assert!((omega - 2.0 * PI * hz).abs() <= 1e-12 * omega);
    }
    let hz: Vec<f64> = modes
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(hz.windows(2).all(|w| w[0] < w[1]), "sorted by frequency");
}

#[test]
fn table_prints_table2_values() {
    let text = ok(&["modes", "configs/beam-and-slab.toml"]);
    for hz in ["10.34", "12.09", "18.99", "33.89"] {
        assert!(text.contains(hz), "{hz} not in\n{text}");
    }
    assert!(text.contains("frequency [Hz]") && text.contains("antisymmetric"));
}

/// Four times the mass per area halves every frequency: `p ∝ sqrt(Dx/ρ)`.
#[test]
fn set_override_applies() {
    let base = modes_json(&["configs/slab.toml"]);
    let heavy = modes_json(&["configs/slab.toml", "--set", "bridge.rho=240"]);
    for (b, h) in base.iter().zip(&heavy) {
        let (b, h) = (
            b["frequency_hz"].as_f64().unwrap(),
            h["frequency_hz"].as_f64().unwrap(),
        );
        assert!((h - 0.5 * b).abs() <= 1e-12 * b);
    }
}

/// Several harmonics merge into one list sorted by frequency; with `D1 = 0`
/// each harmonic's first mode is the beam mode `λ = m⁴π⁴`.
#[test]
fn harmonics_merge_by_frequency() {
    let modes = modes_json(&[
        "configs/beam-and-slab.toml",
        "--set",
        "solver.m=[2, 1]",
        "--set",
        "solver.n=3",
    ]);
    assert_eq!(modes.len(), 6);
    let hz: Vec<f64> = modes
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(hz.windows(2).all(|w| w[0] <= w[1]));
    for m in [1_u64, 2] {
        let first = modes.iter().find(|x| x["m"] == m && x["n"] == 1).unwrap();
        let beam = (m as f64 * PI).powi(4);
        assert!((first["lambda"].as_f64().unwrap() - beam).abs() <= 1e-13 * beam);
    }
}

#[test]
fn verify_reports_agreement() {
    let text = ok(&[
        "modes",
        "configs/slab.toml",
        "--verify",
        "--set",
        "bridge.d1=1.875e6",
        "--set",
        "solver.m=[1,2,3]",
    ]);
    assert!(text.contains("Rayleigh-Ritz check agrees"), "{text}");
    let modes = modes_json(&["configs/slab.toml", "--verify"]);
    for mode in &modes {
        assert!(mode["ritz_relative_difference"].as_f64().unwrap() <= 1e-8);
    }
}

#[test]
fn unknown_key_names_key_and_position() {
    let path = scratch_config("unknown-key.toml", "[bridge]\nspan = 5.0\nwidht = 5.0\n");
    let err = stderr_of(&["modes", path.to_str().unwrap()], 2);
    assert!(
        err.contains("unknown-key.toml:3:1:") && err.contains("widht"),
        "{err}"
    );
}

#[test]
fn syntax_error_names_position() {
    let path = scratch_config("syntax.toml", "[bridge]\nspan = 5.0\nwidth = \n");
    let err = stderr_of(&["modes", path.to_str().unwrap()], 2);
    assert!(err.contains("syntax.toml:3:"), "{err}");
}

#[test]
fn type_error_names_position() {
    let path = scratch_config("type.toml", "[bridge]\nspan = \"long\"\n");
    let err = stderr_of(&["modes", path.to_str().unwrap()], 2);
    assert!(
        err.contains("type.toml:2:8:") && err.contains("expected a number (in `span = \"long\"`)"),
        "{err}"
    );
}

#[test]
fn missing_file_is_a_clear_error() {
    let err = stderr_of(&["modes", "configs/no-such-bridge.toml"], 2);
    assert!(
        err.contains("cannot read config file configs/no-such-bridge.toml"),
        "{err}"
    );
}

#[test]
fn bad_values_name_key_value_and_range() {
    let err = stderr_of(
        &["modes", "configs/slab.toml", "--set", "bridge.dx=-6e6"],
        2,
    );
    assert!(
        err.contains("bridge.dx = -6000000: must be a positive finite number"),
        "{err}"
    );
    let err = stderr_of(&["modes", "configs/slab.toml", "--set", "bridge.d1=7e6"], 2);
    assert!(
        err.contains("bridge.d1 = 7000000") && err.contains("below bridge.h"),
        "{err}"
    );
    let err = stderr_of(&["modes", "configs/slab.toml", "--set", "solver.m=[0]"], 2);
    assert!(
        err.contains("solver.m = 0") && err.contains("from 1 to"),
        "{err}"
    );
    let err = stderr_of(&["modes", "configs/slab.toml", "--set", "bridge.spam=1"], 2);
    assert!(
        err.contains("--set bridge.spam=1") && err.contains("spam"),
        "{err}"
    );
    let err = stderr_of(&["modes", "configs/slab.toml", "--set", "solver.n"], 2);
    assert!(err.contains("--set solver.n: expected KEY=VALUE"), "{err}");
}

#[test]
fn help_explains_units_and_exit_codes() {
    let out = bridgedyn().args(["modes", "--help"]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "Hz",
        "rad per unit of time",
        "default [1]",
        "default 5",
        "Exit codes",
        "--set",
    ] {
        assert!(text.contains(needle), "`{needle}` not in help:\n{text}");
    }
}
