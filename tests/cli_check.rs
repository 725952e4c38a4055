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

/// Runs `check` on a baseline of `text`, asserts exit 2, and returns stderr.
fn refused_baseline(name: &str, text: &str) -> String {
    let path = baseline(name, text);
    let out = bridgedyn()
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn misspelt_keys_are_refused_with_their_line_and_the_allowed_keys() {
    let config = fig11();
    let case = format!("[[case]]\nconfig = \"{config}\"\n");
    let force = "[case.interaction_force]\nmax = 2.41\n";
    let point = "[[case.points]]\ny = 0.45\nafm_max = 1.1385\n";
    for (name, text, at, allowed) in [
        (
            "top.toml",
            format!("tolrance = 1e-6\n{case}{force}"),
            ":1: unknown key `tolrance` in the top level",
            "tolerance, case",
        ),
        (
            "case.toml",
            format!("{case}expected = 1\n{force}"),
            ":3: unknown key `expected` in [[case]]",
            "name, config, set, tolerance, interaction_force, points, contact_lost",
        ),
        (
            "force.toml",
            format!("{case}{force}mx = 2.41\n"),
            ":5: unknown key `mx` in [case.interaction_force]",
            "max, min, x_at_max, x_at_min",
        ),
        (
            "point.toml",
            format!("{case}{point}afm_mx = 1.1385\n"),
            ":6: unknown key `afm_mx` in [[case.points]]",
            "y, afd_max, afm_max, x_at_afd_max, x_at_afm_max, static_delta_d, static_delta_m, static_deflection, static_moment, deflection_max, deflection_min, moment_max, moment_min",
        ),
    ] {
        let err = refused_baseline(name, &text);
        assert!(
            err.contains(&format!("{name}{at}")) && err.contains(&format!("(allowed: {allowed})")),
            "{name}: {err}"
        );
    }
}

#[test]
fn a_baseline_or_case_that_checks_nothing_is_refused() {
    let config = fig11();
    let case = format!("[[case]]\nname = \"idle\"\nconfig = \"{config}\"\n");
    for (name, text, needle) in [
        (
            "empty.toml",
            String::new(),
            "no [[case]] tables: the baseline checks nothing",
        ),
        (
            "bare-case.toml",
            case.clone(),
            "bare-case.toml:1: idle: this case checks nothing",
        ),
        (
            "empty-force.toml",
            format!("{case}[case.interaction_force]\n"),
            "empty-force.toml:4: idle: [case.interaction_force] checks nothing",
        ),
        (
            "y-only.toml",
            format!("{case}[[case.points]]\ny = 0.45\n"),
            "y-only.toml:4: idle: the [[case.points]] at y = 0.45 checks nothing",
        ),
        (
            "later-case.toml",
            format!("[[case]]\nconfig = \"{config}\"\ncontact_lost = true\n{case}"),
            "later-case.toml:4: idle: this case checks nothing",
        ),
    ] {
        let err = refused_baseline(name, &text);
        assert!(err.contains(needle), "{name}: {err}");
    }
}

#[test]
fn integer_y_matches_its_point() {
    let path = baseline(
        "integer-y.toml",
        &format!(
            "[[case]]\nconfig = \"{}\"\n[[case.points]]\ny = 0\nafm_max = 2.1119801264335747\n",
            fig11()
        ),
    );
    let out = bridgedyn()
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert!(
        text.contains("y = 0: afm_max") && text.contains("1 of 1 values"),
        "{text}"
    );
}

#[test]
fn bless_keeps_end_of_line_comments_and_every_other_byte() {
    let original = format!(
        "# header\ntolerance = 1e-9   # tight\n\n[[case]]\nname = \"fig11\"   # the eccentric case\nconfig = \"{}\"\ncontact_lost = false # wrong on purpose\n[case.interaction_force]\nmax   =   2.5     # drifted\n[[case.points]]\ny = 0.45\nafm_max = 1.0 # quoted by the paper: 1.1385\n\n# trailing comment\n",
        fig11()
    );
    let path = baseline("bless-comments.toml", &original);
    let out = bridgedyn()
        .args(["check", path.to_str().unwrap(), "--bless"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let blessed = std::fs::read_to_string(&path).unwrap();
    let (before, after): (Vec<&str>, Vec<&str>) =
        (original.lines().collect(), blessed.lines().collect());
    assert_eq!(before.len(), after.len(), "{blessed}");
    assert!(blessed.ends_with("\n# trailing comment\n"), "{blessed}");
    let rewritten = [
        ("contact_lost = ", "true", " # wrong on purpose"),
        ("max   =   ", "2.410936204", "     # drifted"),
        (
            "afm_max = ",
            "1.138502124",
            " # quoted by the paper: 1.1385",
        ),
    ];
    for (old, new) in before.iter().zip(&after) {
        match rewritten.iter().find(|(key, _, _)| old.starts_with(key)) {
            Some((key, value, comment)) => assert!(
                new.starts_with(&format!("{key}{value}")) && new.ends_with(comment),
                "`{old}` became `{new}`"
            ),
            None => assert_eq!(old, new),
        }
    }
}

/// `check` runs multi-axle cases too. VBI-2D's smooth case, started 1 m
/// early so that it takes the multi-axle crossing, holds the independent
/// converged DAF 1.10924 to 1e-5, and the static deflection
/// `M g L³ / (48 EI)`.
#[test]
fn a_multi_axle_case_is_checked_against_independent_values() {
    let config =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/verification/vbi2d-smooth.toml");
    let closed_form = 5750.0 * 9.81 * 25f64.powi(3) / (48.0 * 4.86535e10);
    let text = format!(
        "[[case]]\nname = \"vbi2d early\"\nconfig = \"{}\"\nset = [\"vehicle.start=-1.0\"]\n\
         tolerance = 1e-5\n[[case.points]]\ny = 0.0\nafd_max = 1.10924\nstatic_deflection = {closed_form:?}\n",
        config.display()
    );
    let path = baseline("vbi2d.toml", &text);
    let out = bridgedyn()
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("2 of 2 values within tolerance"),
        "{stdout}"
    );
}
