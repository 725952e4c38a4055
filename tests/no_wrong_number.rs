//! The reproducers that once printed a wrong number with exit 0 (or cost
//! without bound), each now either right within its reported error, or
//! refused with the setting to change. References are finer runs of the
//! same case, whose own estimates are far smaller.

mod common;

use common::bridgedyn;
use serde_json::Value;

const FIG11: &str = "configs/paper/fig11.toml";

/// `run CONFIG --json --set ...`: the exit code, the summary (on success)
/// and stderr.
fn run(config: &str, sets: &[&str]) -> (i32, Option<Value>, String) {
    let mut command = bridgedyn();
    command.args(["run", config, "--json"]);
    for s in sets {
        command.args(["--set", s]);
    }
    let out = command.output().unwrap();
    let summary = out
        .status
        .success()
        .then(|| serde_json::from_slice(&out.stdout).unwrap());
    (
        out.status.code().unwrap(),
        summary,
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Every reported peak of a summary with its error: (name, value, error).
fn peaks(s: &Value) -> Vec<(String, f64, f64)> {
    let f = &s["interaction_force"];
    let mut all = vec![
        (
            "R max".into(),
            f["max"].as_f64().unwrap(),
            f["max_error"].as_f64().unwrap(),
        ),
        (
            "R min".into(),
            f["min"].as_f64().unwrap(),
            f["min_error"].as_f64().unwrap(),
        ),
    ];
    for p in s["points"].as_array().unwrap() {
        for key in common::POINT_PEAKS {
            if let Some(v) = p[key].as_f64() {
                let error = p[format!("{key}_error")].as_f64().unwrap();
                all.push((format!("y {}: {key}", p["y"]), v, error));
            }
        }
    }
    all
}

/// `got` agrees with `reference` on every peak within the two estimates.
fn agrees(got: &Value, reference: &Value) {
    for ((name, v, e), (_, r, er)) in peaks(got).into_iter().zip(peaks(reference)) {
        assert!(
            (v - r).abs() <= e + er,
            "{name}: {v} ± {e} against {r} ± {er}"
        );
    }
}

/// The step advised in a refusal: `--set solver.step=X`.
fn advised_step(stderr: &str) -> f64 {
    let after = stderr
        .rsplit_once("--set solver.step=")
        .unwrap_or_else(|| panic!("no advice in {stderr}"))
        .1;
    after
        .split([' ', ',', '\n'])
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// Runs the case at a user's step of 0.1, following the advised step while
/// it is refused (at most three times, as a user would): the summary and
/// the step it ran at.
fn run_as_advised(config: &str, sets: &[&str]) -> (Value, f64) {
    let mut step = 0.1;
    for _ in 0..4 {
        let at = format!("solver.step={step}");
        let all: Vec<&str> = sets.iter().copied().chain([at.as_str()]).collect();
        match run(config, &all) {
            (0, Some(summary), _) => return (summary, step),
            (3, _, stderr) => step = advised_step(&stderr),
            (code, _, stderr) => panic!("exit {code}: {stderr}"),
        }
    }
    panic!("still refused at solver.step = {step}")
}

/// δ1 = 7 printed AFM = 6.7e7 and δ1 = 10 R/(Mg) = 1.3e84 with exit 0: the
/// vehicle's period was ignored. Now a user's step of 0.1 is refused as
/// unstable, with a smaller one advised as an exact `--set`; at that step
/// the run agrees with a finer one, and at defaults the engine takes a
/// stable step by itself and agrees too.
#[test]
fn stiff_vehicles_are_refused_then_right_at_the_advised_step() {
    for delta1 in ["7", "10"] {
        let ratio = format!("load.frequency_ratio={delta1}");
        let (code, _, stderr) = run(FIG11, &[&ratio, "solver.step=0.1"]);
        assert_eq!(code, 3, "{stderr}");
        assert!(
            stderr.contains("solver.step = 0.1") && stderr.contains("stable"),
            "{stderr}"
        );
        let (got, step) = run_as_advised(FIG11, &[&ratio]);
        let finer = format!("solver.step={}", step / 4.0);
        let (_, reference, _) = run(FIG11, &[&ratio, &finer]);
        let reference = reference.unwrap();
        agrees(&got, &reference);
        let (code, defaults, stderr) = run(FIG11, &[&ratio]);
        assert_eq!(code, 0, "{stderr}");
        agrees(&defaults.unwrap(), &reference);
    }
}

/// `solver.step = 0.5`, inside its documented range, gave AFM = 8000: now
/// refused before the run.
#[test]
fn an_unstable_step_is_refused_before_the_run() {
    let (code, summary, stderr) = run(FIG11, &["solver.step=0.5"]);
    assert_eq!(code, 3);
    assert!(summary.is_none());
    assert!(
        stderr.contains("solver.step = 0.5") && stderr.contains("use --set solver.step="),
        "{stderr}"
    );
}

/// δ1 = 3 to 5 came out 1 to 3.4% low without a word: now each run at a
/// user's step is refused or agrees with a 4× finer one within its error.
#[test]
fn stiffer_vehicles_are_right_or_refused() {
    for delta1 in ["3", "4", "5"] {
        let ratio = format!("load.frequency_ratio={delta1}");
        let (got, step) = run_as_advised(FIG11, &[&ratio]);
        let (_, reference, _) = run(FIG11, &[&ratio, &format!("solver.step={}", step / 4.0)]);
        agrees(&got, &reference.unwrap());
    }
}

/// At α >= 3 the moment's peak under the load fell between steps: AFM at the
/// loaded edge read 0.047 against 0.311 at α = 10. Now the peak search
/// samples the load's passage over the patch, and agrees with a fine run.
#[test]
fn fast_crossings_find_the_peak_between_steps() {
    for alpha in ["3", "10"] {
        let speed = format!("load.speed_parameter={alpha}");
        let (code, got, stderr) = run(FIG11, &[&speed]);
        assert_eq!(code, 0, "{stderr}");
        let (_, reference, _) = run(FIG11, &[&speed, "solver.step=0.01"]);
        let (got, reference) = (got.unwrap(), reference.unwrap());
        agrees(&got, &reference);
        let afm = got["points"][2]["afm_max"].as_f64().unwrap();
        assert!(afm > 0.25, "α = {alpha}: AFM at y/b = 0.45 is {afm}");
    }
}

/// A span of 0.0173 made the far points' static extremes underflow to zero:
/// AF = inf with exit 0. Now those AFs are null, with a warning naming the
/// point, and the dynamic and static extremes stand beside them.
#[test]
fn negligible_static_extremes_give_null_amplification_factors() {
    let sets = ["bridge.span=0.0173", "solver.step=0.02"];
    let (code, summary, stderr) = run("configs/paper/fig13.toml", &sets);
    assert_eq!(code, 0, "{stderr}");
    let summary = summary.unwrap();
    for (k, point) in summary["points"].as_array().unwrap().iter().enumerate() {
        let y = point["y"].as_f64().unwrap();
        if y == 0.0 {
            assert!(point["afd_max"].as_f64().unwrap().is_finite());
            continue;
        }
        assert!(
            point["afd_max"].is_null() && point["afm_max"].is_null(),
            "point {k}"
        );
        assert_eq!(point["static_deflection"].as_f64(), Some(0.0));
        assert!(point["deflection_max"].as_f64().unwrap().is_finite());
        assert!(
            stderr.contains(&format!(
                "at y/b = {y} the static extreme of the deflection"
            )),
            "{stderr}"
        );
    }
}

/// α = 1e-7 asked for 40 GB and aborted; a step of 1e-9 asked for 128 GB.
/// Now both are refused at once, with the step count they would take.
#[test]
fn unbounded_runs_are_refused_up_front() {
    for set in ["load.speed_parameter=1e-7", "solver.step=1e-9"] {
        let started = std::time::Instant::now();
        let (code, _, stderr) = run(FIG11, &[set]);
        assert_eq!(code, 2, "{set}: {stderr}");
        assert!(
            stderr.contains("steps") && stderr.contains("may take"),
            "{stderr}"
        );
        // Refused before any integration: a fraction of a second, even on a
        // loaded machine (the run itself would take hours).
        assert!(started.elapsed().as_secs() < 30);
    }
}

/// `--set solver.tolerance` on a config with `solver.step` clashed; now the
/// later of the two wins, and the adaptive run agrees with the fixed one.
#[test]
fn an_override_switches_the_integrator() {
    let (code, adaptive, stderr) = run(FIG11, &["solver.tolerance=1e-9"]);
    assert_eq!(code, 0, "{stderr}");
    let (_, fixed, _) = run(FIG11, &[]);
    agrees(&adaptive.unwrap(), &fixed.unwrap());
    let (code, _, stderr) = run(FIG11, &["solver.tolerance=1e-9", "solver.step=0.05"]);
    assert_eq!(code, 0, "{stderr}");
}

/// `statics --json` of a case: per point, `(delta_d, delta_m, terms_d)`.
fn statics(config: &str, sets: &[&str]) -> Vec<(f64, f64, u64)> {
    let mut command = bridgedyn();
    command.args(["statics", config, "--json"]);
    for s in sets {
        command.args(["--set", s]);
    }
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    doc["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p["delta_d"].as_f64().unwrap(),
                p["delta_m"].as_f64().unwrap(),
                p["terms_d"].as_u64().unwrap(),
            )
        })
        .collect()
}

/// A patch of 1e-20 gave all-zero coefficients reported as converged, and
/// 1e-16 was 10-21% off at y/b = -0.45 with an error of 7e-11: the patch
/// average cancelled. Off the lane a patch that small is a point load, so
/// every size from 1e-20 to 1e-8 gives the same coefficients.
#[test]
fn tiny_patches_give_the_point_load_coefficients() {
    let config = "configs/paper/fig09.toml";
    let reference = statics(config, &["load.lane=-0.3474", "load.patch=1e-8"]);
    for patch in ["1e-20", "1e-16", "1e-12"] {
        let got = statics(
            config,
            &["load.lane=-0.3474", &format!("load.patch={patch}")],
        );
        for ((d, m, _), (rd, rm, _)) in got.iter().zip(&reference) {
            assert!(
                (d - rd).abs() <= 1e-9 * rd.abs(),
                "patch {patch}: δ_D {d} against {rd}"
            );
            assert!(
                (m - rm).abs() <= 1e-9 * rm.abs(),
                "patch {patch}: δ_M {m} against {rm}"
            );
        }
    }
}

/// An output point 1e-5 b from the patch edge took 72,791 harmonics (31.7 s
/// for a run): the closed form now carries the edge, so it takes as many as
/// its neighbours, and its coefficients are continuous with them.
#[test]
fn a_point_near_a_patch_edge_converges_like_its_neighbours() {
    let config = "configs/paper/fig14.toml";
    let near = statics(config, &["load.lane=0.05001"]);
    let on = statics(config, &["load.lane=0.05"]);
    let (near_centre, on_centre) = (near[1], on[1]);
    assert!(
        near_centre.2 <= 2 * on_centre.2.max(24),
        "{near_centre:?} against {on_centre:?}"
    );
    // Moving the lane by 1e-5 b moves the coefficients by O(1e-5).
    assert!((near_centre.0 - on_centre.0).abs() <= 1e-4 * on_centre.0.abs());
    assert!((near_centre.1 - on_centre.1).abs() <= 1e-4 * on_centre.1.abs());
}

/// From an independent review: a patch of 0.2 on Fig. 11's bridge straddles
/// a nodal line of mode (1, 5), where the paper's coupling is not
/// reciprocal; at δ1 = 4, α = 0.05 it printed R/(Mg) = 1.1e19 with exit 0.
/// Now it is refused, naming the mode and the settings to change; with the
/// fifth mode dropped the slow crossing keeps `R` near the weight, as a
/// quasi-static load must.
#[test]
fn non_reciprocal_couplings_are_refused() {
    let case = [
        "load.patch=0.2",
        "load.lane=0",
        "load.frequency_ratio=4",
        "load.speed_parameter=0.05",
        "solver.step=0.02",
    ];
    let (code, _, stderr) = run(FIG11, &case);
    assert_eq!(code, 3, "{stderr}");
    assert!(
        stderr.contains("(m = 1, n = 5)")
            && stderr.contains("not reciprocal")
            && stderr.contains("load.patch"),
        "{stderr}"
    );
    let fewer: Vec<&str> = case.iter().copied().chain(["solver.n=4"]).collect();
    let (code, summary, stderr) = run(FIG11, &fewer);
    assert_eq!(code, 0, "{stderr}");
    let force = &summary.unwrap()["interaction_force"];
    let (max, min) = (
        force["max"].as_f64().unwrap(),
        force["min"].as_f64().unwrap(),
    );
    assert!(max < 1.1 && min > 0.9, "R/(Mg) from {min} to {max}");
}

/// From the tiny-patch property test: a moment peak on the lane under a
/// patch of 4.6e-6 was off by 5.2 times its estimate, because the force's
/// error, times the static line that is steep under the load, was compared
/// only as part of the sum at the companion's nodes. Now the estimate covers
/// a 4× finer run.
#[test]
fn a_peak_under_a_tiny_patch_on_the_lane_is_within_its_estimate() {
    let case = [
        "load.frequency_ratio=1.8419519966167093",
        "load.initial_oscillation=-0.5330745983381133",
        "load.lane=0.36858449508546487",
        "load.mass_ratio=0.51135229437447",
        "load.patch=0.00000464363998381123",
        "load.speed_parameter=2.5773478055845556",
        "output.points=[0.36858449508546487, 0.13480581255033353]",
        "solver.m=[1, 2]",
        "solver.n=3",
    ];
    let at = |step: &str| -> Vec<String> {
        case.iter()
            .map(|s| s.to_string())
            .chain([format!("solver.step={step}")])
            .collect()
    };
    let (coarse, fine) = (at("0.03880278306226238"), at("0.0097"));
    let (code, got, stderr) = run(
        FIG11,
        &coarse.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    assert_eq!(code, 0, "{stderr}");
    let (code, reference, stderr) =
        run(FIG11, &fine.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{stderr}");
    agrees(&got.unwrap(), &reference.unwrap());
}

/// From an independent review: on a deck ten spans wide, a lone output
/// point at the far edge had a static extreme some 1e-31 of the lane's, and
/// its AFD of 3.2e30 was printed with exit 0, because "negligible" was
/// judged among the output points only. The lane's centre now counts too.
#[test]
fn a_lone_far_point_has_no_amplification_factor() {
    let wide = ["bridge.width=200", "load.lane=-0.45", "solver.step=0.01"];
    let far: Vec<&str> = wide
        .iter()
        .copied()
        .chain(["output.points=[0.45]"])
        .collect();
    let (code, summary, stderr) = run(FIG11, &far);
    assert_eq!(code, 0, "{stderr}");
    let point = &summary.unwrap()["points"][0];
    assert!(
        point["afd_max"].is_null() && point["afm_max"].is_null(),
        "{point}"
    );
    assert!(
        stderr.contains("centre line") && stderr.contains("y/b = 0.45"),
        "{stderr}"
    );
    // Its static and dynamic extremes are still reported.
    let static_far = point["static_deflection"].as_f64().unwrap();
    assert!(point["deflection_max"].as_f64().unwrap().is_finite());
    // Negligible indeed: below 1e-3 of the static extreme on the lane.
    let near: Vec<&str> = wide
        .iter()
        .copied()
        .chain(["output.points=[-0.45]"])
        .collect();
    let (code, summary, stderr) = run(FIG11, &near);
    assert_eq!(code, 0, "{stderr}");
    let static_lane = summary.unwrap()["points"][0]["static_deflection"]
        .as_f64()
        .unwrap();
    assert!(
        static_far.abs() < 1e-3 * static_lane.abs(),
        "{static_far} vs {static_lane}"
    );
}
