//! `bridgedyn stats` against statistics computed another way: Python's
//! standard library on the same rows (`tests/stats_check.py`), for a study
//! over road seeds crossed with speeds; and refusals that name the key.

mod common;

use common::{bridgedyn, ok, scratch_dir};

/// The full car over 12 seeds of a rough road at two speeds, flying: the
/// sweep's arguments but its output.
const STUDY: [&str; 15] = [
    "sweep",
    "configs/vehicles/full-car.toml",
    "--set",
    "road.psd=600e-6",
    "--set",
    "road.envelope=0.24",
    "--set",
    "solver.contact=\"unilateral\"",
    "--set",
    "vehicle.start=-10",
    "--grid",
    "vehicle.speed=15,20",
    "--grid",
    "road.seed=1:12:1",
    "-o",
];

#[test]
fn statistics_match_pythons_on_the_same_rows() {
    let dir = scratch_dir("cli_stats");
    let (study, stats) = (dir.join("study.csv"), dir.join("stats.csv"));
    ok(&[&STUDY[..], &[study.to_str().unwrap()]].concat());
    let printed = ok(&[
        "stats",
        study.to_str().unwrap(),
        "--over",
        "road.seed",
        "-o",
        stats.to_str().unwrap(),
    ]);
    assert!(printed.contains("6 groups over road.seed"), "{printed}");
    let header = std::fs::read_to_string(&stats).unwrap();
    assert!(header.starts_with("vehicle.speed,y,afd_max_count,afd_max_mean,afd_max_std,afd_max_min,afd_max_p05,afd_max_p50,afd_max_p95,afd_max_max,afm_max_count"));
    common::python_check(
        "stats_check.py",
        &[study.as_os_str(), "road.seed".as_ref(), stats.as_os_str()],
    );
    let json: serde_json::Value = serde_json::from_str(&ok(&[
        "stats",
        study.to_str().unwrap(),
        "--over",
        "road.seed",
        "--json",
    ]))
    .unwrap();
    assert_eq!(json.as_array().unwrap().len(), 6);
    assert_eq!(json[0]["statistics"]["afm_max"]["count"], 12);
    // Some cases of this rough road fly and some do not: the shares are not
    // trivial.
    let shares: Vec<f64> = json
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["flight_share"].as_f64().unwrap())
        .collect();
    assert!(
        shares.iter().any(|&s| s > 0.0) && shares.iter().any(|&s| s < 1.0),
        "{shares:?}"
    );
    // The same study as Parquet: the same statistics, and the same figure.
    let parquet = dir.join("study.parquet");
    ok(&[&STUDY[..], &[parquet.to_str().unwrap()]].concat());
    let from_parquet: serde_json::Value = serde_json::from_str(&ok(&[
        "stats",
        parquet.to_str().unwrap(),
        "--over",
        "road.seed",
        "--json",
    ]))
    .unwrap();
    assert_eq!(from_parquet, json);
    let (from_csv_svg, from_parquet_svg) = (dir.join("csv.svg"), dir.join("parquet.svg"));
    for (input, svg) in [(&study, &from_csv_svg), (&parquet, &from_parquet_svg)] {
        ok(&[
            "plot",
            input.to_str().unwrap(),
            "--title",
            "study",
            "-o",
            svg.to_str().unwrap(),
        ]);
    }
    assert!(std::fs::read(&from_csv_svg).unwrap() == std::fs::read(&from_parquet_svg).unwrap());
}

/// A study with a header and no rows is an error for stats as for plot.
#[test]
fn an_empty_study_is_an_error_for_stats_and_plot() {
    let dir = scratch_dir("cli_stats");
    let study = dir.join("empty.csv");
    let mut header = Vec::new();
    bridgedyn::output::csv::write_header(&mut header, &["road.seed".to_string()]).unwrap();
    std::fs::write(&study, header).unwrap();
    let svg = dir.join("empty.svg");
    for args in [
        vec!["stats", study.to_str().unwrap(), "--over", "road.seed"],
        vec!["plot", study.to_str().unwrap(), "-o", svg.to_str().unwrap()],
    ] {
        let out = bridgedyn().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("empty.csv"), "{args:?}: {err}");
    }
}

#[test]
fn a_key_that_was_not_swept_is_refused() {
    let dir = scratch_dir("cli_stats");
    let study = dir.join("tiny.csv");
    std::fs::write(
        &study,
        "road.seed,y,afd_max,afm_max,r_max,axle_force_max,status,error\n1,0,1.1,1.2,1.0,1.0,ok,\n",
    )
    .unwrap();
    let out = bridgedyn()
        .args(["stats", study.to_str().unwrap(), "--over", "vehicle.speed"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--over vehicle.speed") && err.contains("road.seed"),
        "{err}"
    );
    let nan = dir.join("nan.csv");
    std::fs::write(
        &nan,
        "road.seed,y,afd_max,afm_max,r_max,axle_force_max,status,error\n1,0,NaN,1.2,1.0,1.0,ok,\n",
    )
    .unwrap();
    let out = bridgedyn()
        .args(["stats", nan.to_str().unwrap(), "--over", "road.seed"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("`NaN` in afd_max is not a finite number")
    );
    let no_y = dir.join("no-y.csv");
    std::fs::write(&no_y, "a,b\n1,2\n").unwrap();
    let out = bridgedyn()
        .args(["stats", no_y.to_str().unwrap(), "--over", "a"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no `y` column"));
}
