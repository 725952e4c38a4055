//! `bridgedyn check`: the project's own baseline holds, drift fails with a
//! table and exit 1, `--bless` rewrites, and bad baselines are usage errors.

mod common;

use common::{bridgedyn, scratch_dir};
use std::path::PathBuf;

fn fig11() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("configs/paper/fig11.toml")
        .display()
        .to_string()
}

fn baseline(name: &str, text: &str) -> PathBuf {
    let path = scratch_dir("cli_check").join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_project_baseline_holds() {
    let out = bridgedyn()
        .args(["check", "tests/baseline.toml"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("0 regressions") && text.contains("fig11 (quoted value)"),
        "{text}"
    );
}

#[test]
fn drift_fails_with_a_readable_table() {
    let path = baseline(
        "drift.toml",
        &format!(
            "[[case]]\nname = \"drifted\"\nconfig = \"{}\"\n[case.interaction_force]\nmax = 2.5\n[[case.points]]\ny = 0.45\nafm_max = 1.1385021245529672\n",
            fig11()
        ),
    );
    let out = bridgedyn()
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    let failing = text
        .lines()
        .find(|l| l.contains("FAIL"))
        .unwrap_or_default();
    assert!(
        failing.contains("drifted")
            && failing.contains("interaction_force.max")
            && failing.contains("2.5"),
        "{text}"
    );
    assert!(text.contains("1 regressions"), "{text}");
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("1 of 2 checked values drifted")
    );
}

#[test]
fn bless_rewrites_the_expected_values() {
    let path = baseline(
        "bless.toml",
        &format!(
            "# keep this comment\ntolerance = 1e-9\n[[case]]\nconfig = \"{}\"\n[[case.points]]\ny = 0.45\nafm_max = 1.0\n",
            fig11()
        ),
    );
    assert_eq!(
        bridgedyn()
            .args(["check", path.to_str().unwrap()])
            .output()
            .unwrap()
            .status
            .code(),
        Some(1)
    );
    assert!(
        bridgedyn()
            .args(["check", path.to_str().unwrap(), "--bless"])
            .output()
            .unwrap()
            .status
            .success()
    );
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.starts_with("# keep this comment") && text.contains("afm_max = 1.1385"),
        "{text}"
    );
    assert!(
        bridgedyn()
            .args(["check", path.to_str().unwrap()])
            .output()
            .unwrap()
            .status
            .success()
    );
}

#[test]
fn bad_baselines_are_usage_errors() {
    for (name, text, needle) in [
        (
            "unknown.toml",
            format!("[[case]]\nconfig = \"{}\"\nexpect = 1\n", fig11()),
            "unknown key `expect`",
        ),
        (
            "no-config.toml",
            "[[case]]\nname = \"x\"\n".to_string(),
            "`config` (a path) is required",
        ),
        (
            "no-cases.toml",
            "tolerance = 1e-3\n".to_string(),
            "no [[case]] tables",
        ),
        (
            "bad-y.toml",
            format!(
                "[[case]]\nconfig = \"{}\"\n[[case.points]]\ny = 0.3\nafm_max = 1.0\n",
                fig11()
            ),
            "no output point y = 0.3",
        ),
    ] {
        let path = baseline(name, &text);
        let out = bridgedyn()
            .args(["check", path.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{name}: {err}"
        );
    }
}
