//! `bridgedyn road`: the elevations each wheel track sees, checked against
//! the features' closed forms, a measured profile read back as the profile
//! it was written from, the PSD target against ISO 8608's formula, a seed
//! that means one road, and refusals that name their key and write nothing.

mod common;

use common::{bridgedyn, scratch_dir};
use std::path::{Path, PathBuf};

const BRIDGE: &str = "[bridge]\nspan = 20.0\nwidth = 10.0\ndx = 6.13125e9\ndy = 6.13125e7\n\
                      h = 2.4525e8\nrho = 882.9\n";
const CAR: &str = "[vehicle]\npreset = \"full-car\"\nspeed = 20.0\nlane = 0.25\nstart = -20.0\n";

fn config(name: &str, road: &str) -> PathBuf {
    let path = scratch_dir("cli_road").join(name);
    std::fs::write(&path, format!("{BRIDGE}{CAR}{road}")).unwrap();
    path
}

fn road(config: &Path, extra: &[&str], out: &Path) -> String {
    let result = bridgedyn()
        .arg("road")
        .arg(config)
        .args(extra)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    String::from_utf8(result.stdout).unwrap()
}

fn rows(csv: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect()
}

/// VBI-2D's verification ramp (10 mm from L/3 over L/6) and a cosine bump,
/// unenveloped, on both tracks: the definitions' closed forms at every row;
/// the path runs from the last axle's start to the front axle's end.
#[test]
fn a_featured_road_is_its_closed_forms() {
    let path = config(
        "features.toml",
        "[road]\n[[road.feature]]\nkind = \"ramp\"\nposition = 6.6667\nlength = 3.3333\n\
         height = 0.01\n[[road.feature]]\nkind = \"cosine-bump\"\nposition = 15.0\nlength = 1.0\n\
         height = -0.02\n",
    );
    let out = scratch_dir("cli_road").join("features.csv");
    road(&path, &[], &out);
    let all = rows(&out);
    let wheelbase: f64 = 3.0; // full-car: front axle to rear axle
    assert!(
        (all[0][0] - (-20.0 - wheelbase)).abs() <= 0.011,
        "{}",
        all[0][0]
    );
    assert!((all[all.len() - 1][0] - (20.0 + wheelbase)).abs() <= 0.011);
    for row in all {
        let x = row[0];
        let ramp = 0.01 * ((x - 6.6667) / 3.3333).clamp(0.0, 1.0);
        let s = x - 15.0;
        let bump = if (0.0..=1.0).contains(&s) {
            -0.01 * (1.0 - (2.0 * std::f64::consts::PI * s).cos())
        } else {
            0.0
        };
        assert!((row[1] - ramp - bump).abs() < 1e-15, "x {x}: {}", row[1]);
        assert_eq!(row[1], row[2]);
    }
}

/// A random road written out and read back as `road.profile` gives the
/// same file, byte for byte: a measured profile is the profile it records.
#[test]
fn a_written_profile_reads_back_as_itself() {
    let dir = scratch_dir("cli_road");
    // Unenveloped, so that both paths are the same (an envelope widens
    // the path by half its length either way).
    let path = config("random.toml", "[road]\nclass = \"C\"\nseed = 7\n");
    let written = dir.join("random.csv");
    road(&path, &[], &written);
    let measured = config("measured.toml", "[road]\nprofile = \"random.csv\"\n");
    let again = dir.join("measured.csv");
    road(&measured, &[], &again);
    let (a, b) = (
        std::fs::read_to_string(&written).unwrap(),
        std::fs::read_to_string(&again).unwrap(),
    );
    assert_eq!(a.lines().count(), b.lines().count());
    for (k, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        assert_eq!(x, y, "line {}", k + 1);
    }
}

/// The same seed gives the same bytes; another seed another road; the
/// coherent tracks differ but stay correlated.
#[test]
fn a_seed_is_one_road() {
    let dir = scratch_dir("cli_road");
    let path = config("seeded.toml", "[road]\nclass = \"B\"\n");
    let (a, b, c) = (dir.join("s1a.csv"), dir.join("s1b.csv"), dir.join("s2.csv"));
    road(&path, &["--set", "road.seed=1"], &a);
    road(&path, &["--set", "road.seed=1"], &b);
    road(&path, &["--set", "road.seed=2"], &c);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&c).unwrap());
    let rows = rows(&a);
    let (mut ll, mut rr, mut lr) = (0.0, 0.0, 0.0);
    for r in &rows {
        ll += r[1] * r[1];
        rr += r[2] * r[2];
        lr += r[1] * r[2];
    }
    let correlation = lr / (ll * rr).sqrt();
    assert!(rows.iter().any(|r| r[1] != r[2]));
    assert!(
        correlation > 0.5,
        "tracks 1.8 m apart on class B: {correlation}"
    );
}

/// The PSD file's target is `G_d(n₀) (n/n₀)^−w sinc²(πnℓ)` in the band.
#[test]
fn the_psd_target_is_iso_8608() {
    let dir = scratch_dir("cli_road");
    let path = config(
        "psd.toml",
        "[road]\nclass = \"D\"\nwaviness = 2.5\nenvelope = 0.24\n",
    );
    let psd = dir.join("psd.csv");
    road(
        &path,
        &["--psd", psd.to_str().unwrap()],
        &dir.join("psd-profile.csv"),
    );
    let text = std::fs::read_to_string(&psd).unwrap();
    assert!(text.starts_with("n,left,right,target\n"));
    let rows = rows(&psd);
    assert!(rows.len() > 100);
    for r in rows {
        let n = r[0];
        let u = std::f64::consts::PI * n * 0.24;
        let gain = u.sin() / u;
        let expected = if n <= 4.0 {
            1024e-6 * (n / 0.1).powf(-2.5) * gain * gain
        } else {
            0.0
        };
        assert!(
            (r[3] - expected).abs() <= 1e-12 * expected.max(1e-30),
            "n {n}: {} {expected}",
            r[3]
        );
    }
}

/// Each bad road is refused with exit 2, its key and range named, and no
/// file left behind.
#[test]
fn bad_roads_are_refused_by_key() {
    let dir = scratch_dir("cli_road");
    std::fs::write(dir.join("short.csv"), "x,left\n-5,0\n5,0.001\n").unwrap();
    std::fs::write(dir.join("bad-header.csv"), "pos,z\n0,0\n1,0\n").unwrap();
    let cases: [(&str, &[&str]); 9] = [
        ("[road]\nclass = \"Z\"\n", &["road.class", "\"A\" to \"H\""]),
        (
            "[road]\nclass = \"B\"\npsd = 1e-5\n",
            &["road.class", "road.psd"],
        ),
        (
            "[road]\nclass = \"B\"\nband = [4.0, 0.01]\n",
            &["road.band", "n_min < n_max"],
        ),
        ("[road]\nclass = \"B\"\nseed = -1\n", &["road.seed", "2^63"]),
        (
            "[road]\nclass = \"B\"\ntracks = \"twin\"\n",
            &["road.tracks", "coherent"],
        ),
        ("[road]\nenvelope = -0.1\n", &["road.envelope", "[0, 2]"]),
        (
            "[road]\n[[road.feature]]\nkind = \"ramp\"\nposition = 1.0\nheight = 0.01\n",
            &["road.feature.0.length", "positive"],
        ),
        (
            "[road]\nprofile = \"short.csv\"\n",
            &["road.profile", "covers x from -5 to 5", "vehicle.start"],
        ),
        (
            "[road]\nprofile = \"bad-header.csv\"\n",
            &["road.profile", "x,left,right"],
        ),
    ];
    for (k, (text, needles)) in cases.iter().enumerate() {
        let path = config(&format!("bad{k}.toml"), text);
        let out = dir.join(format!("bad{k}.csv"));
        let _ = std::fs::remove_file(&out);
        let result = bridgedyn()
            .arg("road")
            .arg(&path)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{text}: {err}");
        for needle in *needles {
            assert!(err.contains(needle), "{text}: `{needle}` not in {err}");
        }
        assert!(!out.exists(), "{text}: a file was left");
    }
}

/// A random road covers ±`MAX_REACH` m: a start beyond it is refused
/// on `vehicle.start` (not a garbled `road = :`), naming the earliest start
/// it accepts, which is accepted, and a start 2 cm before it is not.
#[test]
fn a_start_beyond_a_random_road_is_refused_on_vehicle_start() {
    let path = config("far-start.toml", "[road]\nclass = \"B\"\n");
    let road = |start: &str| {
        bridgedyn()
            .args(["road", path.to_str().unwrap()])
            .args(["--set", &format!("vehicle.start={start}")])
            .args(["-o", "/dev/null"])
            .output()
            .unwrap()
    };
    let out = road("-10000");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("vehicle.start = -10000"), "{err}");
    assert!(err.contains(&format!("±{} m", ::road::MAX_REACH)), "{err}");
    assert!(!err.contains("road = :"), "{err}");
    let earliest = err
        .split("give vehicle.start = ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .expect("the message names the earliest start");
    let value: f64 = earliest.parse().unwrap();
    // The grid's reach, (2^18 − 2) points of 0.01 m over two sides, less
    // the car behind its front axle (no envelope here).
    assert_eq!(::road::MAX_REACH, 1310.71);
    let length = vehicle::presets::by_name("full-car")
        .unwrap()
        .axles
        .iter()
        .map(|a| a.position)
        .fold(0.0, f64::max);
    assert!(
        (value - (-1310.71 + length)).abs() <= 0.01,
        "{value} for a car {length} m long"
    );
    assert!(road(earliest).status.success(), "{earliest}");
    assert_eq!(road(&format!("{}", value - 0.02)).status.code(), Some(2));
}

/// ISO 8608 names its classes by capitals: a lower-case letter is refused
/// on `road.class`, suggesting the capital.
#[test]
fn a_lower_case_road_class_is_refused() {
    let lower = config("lower-class.toml", "[road]\nclass = \"a\"\n");
    let out = bridgedyn()
        .args(["road", lower.to_str().unwrap(), "-o", "/dev/null"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("road.class = \"a\"") && err.contains("(\"A\"?)"),
        "{err}"
    );
    let upper = config("upper-class.toml", "[road]\nclass = \"A\"\n");
    let out = bridgedyn()
        .args(["road", upper.to_str().unwrap(), "-o", "/dev/null"])
        .output()
        .unwrap();
    assert!(out.status.success());
}
