//! `bridgedyn sweep`: rows equal single runs, output independent of --jobs,
//! grids, errors, and the /spectrum MCAP.

mod common;

use common::{bridgedyn, ok, scratch_dir, succeeded};
use serde_json::Value;
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    scratch_dir("cli_sweep").join(name)
}

fn sweep(args: &[&str], csv: &std::path::Path) -> String {
    succeeded(
        bridgedyn()
            .args(["sweep", "configs/paper/fig11.toml"])
            .args(args)
            .args(["-o", csv.to_str().unwrap()]),
    );
    std::fs::read_to_string(csv).unwrap()
}

/// Each row equals the crossing run on its own: sharing the set-up across
/// cases changes nothing.
#[test]
fn rows_equal_single_runs() {
    let csv = sweep(
        &[
            "--grid",
            "load.speed_parameter=0.1,0.174",
            "--grid",
            "load.lane=0,0.45",
            "--jobs",
            "2",
        ],
        &scratch("rows.csv"),
    );
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some(
            "load.speed_parameter,load.lane,y,afd_max,afm_max,x_at_afd_max,x_at_afm_max,r_max,r_min,axle_force_max,contact_lost,x_at_contact_lost,flights,deflection_max,deflection_min,moment_max,moment_min,static_deflection,static_moment,error_estimate,truncation_estimate,step_s,refinements,status,error"
        )
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4 * 3);
    for case in rows.chunks(3) {
        let (alpha, lane) = (case[0][0], case[0][1]);
        let out = bridgedyn()
            .args(["run", "configs/paper/fig11.toml", "--json", "--set"])
            .arg(format!("load.speed_parameter={alpha}"))
            .arg("--set")
            .arg(format!("load.lane={lane}"))
            .output()
            .unwrap();
        let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
        for (row, point) in case.iter().zip(summary["points"].as_array().unwrap()) {
            let number = |s: &str| s.parse::<f64>().unwrap();
            assert_eq!(number(row[2]), point["y"].as_f64().unwrap());
            assert_eq!(number(row[3]), point["afd_max"].as_f64().unwrap());
            assert_eq!(number(row[4]), point["afm_max"].as_f64().unwrap());
            assert_eq!(
                number(row[7]),
                summary["interaction_force"]["max"].as_f64().unwrap()
            );
            // The one axle of the paper's sprung mass: R/(Mg) on the deck.
            assert_eq!(number(row[9]), number(row[7]));
            assert_eq!(row[10], summary["contact_lost"].to_string());
        }
    }
}

#[test]
fn output_is_identical_for_any_jobs() {
    let mut outputs = Vec::new();
    for jobs in ["1", "2", "3"] {
        let (csv, json, mcap) = (
            scratch(&format!("j{jobs}.csv")),
            scratch(&format!("j{jobs}.json")),
            scratch(&format!("j{jobs}.mcap")),
        );
        // A user's step of 0.3 is refused as unstable: the study goes on,
        // marks those cases, and ends with exit 3.
        let out = bridgedyn()
            .args(["sweep", "configs/paper/fig11.toml"])
            .args(["--grid", "solver.step=0.1,0.3"])
            .args(["--grid", "load.speed_parameter=0.06:0.2:0.01"])
            .args(["--grid", "bridge.model=plate,beam", "--jobs", jobs])
            .args(["--json", json.to_str().unwrap()])
            .args(["--mcap", mcap.to_str().unwrap()])
            .args(["-o", csv.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(3),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        outputs.push([
            std::fs::read(&csv).unwrap(),
            std::fs::read(&json).unwrap(),
            std::fs::read(&mcap).unwrap(),
            // Less the note that --jobs 3 is capped on a two-core machine.
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .filter(|l| !l.starts_with("note:"))
                .collect::<Vec<_>>()
                .join("\n")
                .into_bytes(),
        ]);
    }
    assert!(outputs.windows(2).all(|w| w[0] == w[1]));
}

/// A failing case does not abort the study: its rows say `status = error`
/// with the single run's message and no numbers, every other row is the
/// single run's, the JSON and the MCAP mark it too, and the exit code is the
/// single run's (3).
#[test]
fn a_failing_case_is_marked_and_the_study_goes_on() {
    let (csv, json, mcap) = (
        scratch("failing.csv"),
        scratch("failing.json"),
        scratch("failing.mcap"),
    );
    let out = bridgedyn()
        .args(["sweep", "configs/paper/fig11.toml"])
        .args([
            "--grid",
            "load.lane=0.45,0.5",
            "--grid",
            "solver.step=0.1,0.3",
        ])
        .args([
            "--json",
            json.to_str().unwrap(),
            "--mcap",
            mcap.to_str().unwrap(),
        ])
        .args(["-o", csv.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("3 of 4 cases failed")
            && stderr.contains("case load.lane=0.45, solver.step=0.3"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut reader = csv_rows(&text);
    let header = reader.remove(0);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    // Lane 0.5 puts the patch off the deck: an invalid case, one row with
    // no point; the others have a row per output point.
    assert_eq!(reader.len(), 2 * 3 + 2);
    for row in &reader {
        let single = bridgedyn()
            .args(["run", "configs/paper/fig11.toml", "--json"])
            .arg("--set")
            .arg(format!("load.lane={}", row[0]))
            .arg("--set")
            .arg(format!("solver.step={}", row[1]))
            .output()
            .unwrap();
        if row[column("status")] == "ok" {
            assert!(single.status.success());
            let summary: Value = serde_json::from_slice(&single.stdout).unwrap();
            let point = summary["points"]
                .as_array()
                .unwrap()
                .iter()
                .find(|p| p["y"].as_f64().unwrap().to_string() == row[2])
                .unwrap();
            assert_eq!(
                row[column("afm_max")].parse::<f64>().unwrap(),
                point["afm_max"].as_f64().unwrap()
            );
        } else {
            // The single run fails the same way, with the same message.
            assert_eq!(row[column("status")], "error");
            assert_eq!(
                single.status.code(),
                out.status.code().filter(|_| row[0] == "0.45").or(Some(2))
            );
            let stderr = String::from_utf8_lossy(&single.stderr);
            let message = stderr.lines().last().unwrap().trim_start_matches("error: ");
            assert!(
                row[column("error")].contains(message),
                "{message} / {}",
                row[column("error")]
            );
            assert!(row[column("afd_max")].is_empty() && row[column("r_max")].is_empty());
        }
    }
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let statuses: Vec<&str> = doc["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["status"].as_str().unwrap())
        .collect();
    assert_eq!(statuses, ["ok", "error", "error", "error"]);
    let validated = common::python()
        .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/read_mcap.py"))
        .arg(&mcap)
        .output()
        .unwrap();
    assert!(
        validated.status.success(),
        "{}",
        String::from_utf8_lossy(&validated.stderr)
    );
}

/// The CSV's records, quoted fields unquoted (an independent reader, not
/// bridgedyn's own writer).
fn csv_rows(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for line in text.lines() {
        let (mut fields, mut field, mut quoted, mut chars) =
            (Vec::new(), String::new(), false, line.chars().peekable());
        while let Some(c) = chars.next() {
            match c {
                '"' if quoted && chars.peek() == Some(&'"') => {
                    field.push('"');
                    chars.next();
                }
                '"' => quoted = !quoted,
                ',' if !quoted => fields.push(std::mem::take(&mut field)),
                c => field.push(c),
            }
        }
        fields.push(field);
        rows.push(fields);
    }
    rows
}

/// `start:stop:step` includes the stop: 0.06 to 0.20 by 0.001 is 141 speeds,
/// each printed as its shortest exact decimal.
#[test]
fn ranges_include_their_stop() {
    let csv = sweep(
        &[
            "--grid",
            "load.speed_parameter=0.06:0.20:0.001",
            "--set",
            "output.points=[0.45]",
        ],
        &scratch("range.csv"),
    );
    let speeds: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(speeds.len(), 141);
    assert_eq!((speeds[0], speeds[140]), ("0.06", "0.2"));
}

#[test]
fn bad_grids_are_named() {
    for (grid, needle) in [
        ("load.speed_parameter=0.2:0.1:0.01", "stop >= start"),
        ("load.speed_parameter", "expected KEY=start:stop:step"),
        ("load.spam=1,2", "load.spam=1"),
        ("load.speed_parameter=-1,0.1", "load.speed_parameter = -1"),
    ] {
        let out = bridgedyn()
            .args(["sweep", "configs/paper/fig11.toml", "--grid", grid, "-o"])
            .arg(scratch("bad.csv"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{grid}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{grid}: {err}"
        );
    }
}

/// Every spectrum config of `configs/paper` sweeps its own `[sweep]` grids.
#[test]
fn paper_spectrum_configs_sweep() {
    let expected = [
        ("fig02", 71 * 3),
        ("fig06", 284 * 2),
        ("fig08", 114 * 3),
        ("fig17", 21),
    ];
    for (name, rows) in expected {
        let csv = scratch(&format!("{name}.csv"));
        ok(&[
            "sweep",
            &format!("configs/paper/{name}.toml"),
            "-o",
            csv.to_str().unwrap(),
        ]);
        assert_eq!(
            std::fs::read_to_string(&csv).unwrap().lines().count(),
            rows + 1,
            "{name}"
        );
    }
}

/// List values stay whole: `output.points=[0.0, 0.45],[0.2]` is two cases.
#[test]
fn list_values_are_not_split() {
    let csv = sweep(
        &["--grid", "output.points=[0.0, 0.45],[0.2]"],
        &scratch("lists.csv"),
    );
    // y is the first result column: count from the end, past the quoted list.
    let from_end = bridgedyn::output::csv::RESULT_COLUMNS.len() - 1;
    let ys: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').nth(from_end).unwrap())
        .collect();
    assert_eq!(ys, ["0", "0.45", "0.2"]);
}
