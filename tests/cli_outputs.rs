//! Outputs are all written or none: a failed, refused or stopped command
//! leaves existing files byte for byte and no temporary behind; no output
//! can replace an input or another output; devices, FIFOs and symlinks are
//! written through, not replaced.

mod common;

use bridgedyn::output::Transaction;
use common::{bridgedyn, scratch_dir, succeeded};
use std::io::{Read, Seek, SeekFrom, Write};
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const FIG11: &str = "configs/paper/fig11.toml";

/// A fresh, empty folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = scratch_dir("cli_outputs").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `.partial` files in `dir`.
fn partials(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".partial"))
        .collect()
}

/// Runs `bridgedyn ARGS`, asserts exit 2 and a message containing every
/// needle, and returns the message.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let out = bridgedyn().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
    }
    err
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Two speeds, one point: a sweep that takes a moment.
const SMALL_SWEEP: [&str; 4] = [
    "--grid",
    "load.speed_parameter=0.1,0.2",
    "--set",
    "output.points=[0.45]",
];

#[test]
fn run_with_an_unwritable_summary_leaves_the_mcap_untouched() {
    let dir = folder("run-second");
    let mcap = dir.join("x.mcap");
    std::fs::write(&mcap, b"previous bytes").unwrap();
    let summary = dir.join("nodir/s.json");
    refused(
        &["run", FIG11, "-o", path(&mcap), "--summary", path(&summary)],
        &["--summary", "nodir/s.json", "does not exist"],
    );
    assert_eq!(std::fs::read(&mcap).unwrap(), b"previous bytes");
    assert!(partials(&dir).is_empty());
}

#[test]
fn sweep_with_an_unwritable_json_or_mcap_leaves_the_csv_untouched() {
    let dir = folder("sweep-second");
    let csv = dir.join("x.csv");
    std::fs::write(&csv, b"previous,bytes\n").unwrap();
    for (option, target) in [("--json", "nodir/s.json"), ("--mcap", "nodir/s.mcap")] {
        let target = dir.join(target);
        let mut args = vec!["sweep", FIG11, "-o", path(&csv), option, path(&target)];
        args.extend(SMALL_SWEEP);
        refused(&args, &[option, "does not exist"]);
        assert_eq!(std::fs::read(&csv).unwrap(), b"previous,bytes\n");
    }
    // The CSV itself unwritable: the JSON is not written either.
    let json = dir.join("s.json");
    let mut args = vec!["sweep", FIG11, "-o", "nodir/x.csv", "--json", path(&json)];
    args.extend(SMALL_SWEEP);
    refused(&args, &["-o nodir/x.csv"]);
    assert!(!json.exists());
    assert!(partials(&dir).is_empty());
}

#[test]
fn outputs_naming_the_config_are_refused() {
    let dir = folder("config-target");
    let config = dir.join("c.toml");
    std::fs::copy(FIG11, &config).unwrap();
    let original = std::fs::read(&config).unwrap();
    let alias = dir.join("alias.toml");
    std::os::unix::fs::symlink(&config, &alias).unwrap();
    let hard = dir.join("hard.toml");
    std::fs::hard_link(&config, &hard).unwrap();
    let c = path(&config);
    let cases: [Vec<&str>; 8] = [
        vec!["run", c, "-o", c],
        vec!["run", c, "--summary", c],
        vec!["run", c, "-o", path(&alias)],
        vec!["run", c, "--summary", path(&hard)],
        vec!["statics", c, "--line", c],
        vec!["sweep", c, "-o", c, "--grid", "load.speed_parameter=0.1"],
        vec!["sweep", c, "-o", "/dev/null", "--json", c],
        vec!["plot", c, "-o", path(&dir), "--png"],
    ];
    for args in &cases[..7] {
        refused(args, &["that is the input", "c.toml"]);
        assert_eq!(std::fs::read(&config).unwrap(), original, "{args:?}");
    }
    assert!(partials(&dir).is_empty());
    // Plotting into the config's own folder is fine: c.svg is not c.toml.
    succeeded(bridgedyn().args(&cases[7]));
    assert_eq!(std::fs::read(&config).unwrap(), original);
    assert!(dir.join("c.svg").exists() && dir.join("c.png").exists());
}

#[test]
fn two_outputs_on_one_path_are_refused() {
    let dir = folder("same-target");
    let a = dir.join("a.mcap");
    let spelt_otherwise = dir.join("sub/../a.mcap");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let link = dir.join("link.json");
    std::os::unix::fs::symlink("a.mcap", &link).unwrap();
    for second in [&a, &spelt_otherwise, &link] {
        refused(
            &["run", FIG11, "-o", path(&a), "--summary", path(second)],
            &["are the same file", "--summary", "-o"],
        );
        assert!(!a.exists(), "{second:?}");
    }
    // The same for a file that exists, and for the sweep's three outputs.
    std::fs::write(&a, b"previous").unwrap();
    refused(
        &["run", FIG11, "-o", path(&a), "--summary", path(&link)],
        &["are the same file"],
    );
    assert_eq!(std::fs::read(&a).unwrap(), b"previous");
    let csv = dir.join("x.csv");
    let mut args = vec!["sweep", FIG11, "-o", path(&csv), "--mcap", path(&csv)];
    args.extend(SMALL_SWEEP);
    refused(&args, &["--mcap", "are the same file"]);
    assert!(!csv.exists());
    assert!(partials(&dir).is_empty());
}

fn is_char_device(p: &Path) -> bool {
    std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_char_device())
}

/// Puts `/dev/null` back if a broken build replaced it with a file (which
/// needs root, as does the replacing): a failing test must not take the
/// machine's `/dev/null` with it.
struct RestoreDevNull;

impl Drop for RestoreDevNull {
    fn drop(&mut self) {
        if !is_char_device(Path::new("/dev/null")) {
            let _ = std::fs::remove_file("/dev/null");
            let _ = Command::new("mknod")
                .args(["-m", "666", "/dev/null", "c", "1", "3"])
                .status();
        }
    }
}

#[test]
fn dev_null_is_written_to_and_stays_a_device() {
    // First on a private null device where one can be made (as root), so
    // that a build that replaces devices fails here, not on /dev/null.
    let dir = folder("devices");
    let private = dir.join("null");
    let made = Command::new("mknod")
        .args(["-m", "666"])
        .arg(&private)
        .args(["c", "1", "3"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    let targets: Vec<&Path> = if made {
        vec![&private, Path::new("/dev/null")]
    } else {
        vec![Path::new("/dev/null")]
    };
    let _restore = RestoreDevNull;
    for target in targets {
        succeeded(bridgedyn().args(["run", FIG11, "-o", path(target)]));
        let mut args = vec!["sweep", FIG11, "-o", path(target)];
        args.extend(SMALL_SWEEP);
        succeeded(bridgedyn().args(&args));
        assert!(is_char_device(target), "{target:?} was replaced");
    }
}

/// The bytes a run of fig11 writes to a regular file.
fn reference_mcap(dir: &Path) -> Vec<u8> {
    let reference = dir.join("reference.mcap");
    succeeded(bridgedyn().args(["run", FIG11, "-o", path(&reference)]));
    std::fs::read(&reference).unwrap()
}

#[test]
fn a_fifo_receives_the_exact_bytes_of_a_file() {
    let dir = folder("fifo");
    let expected = reference_mcap(&dir);
    let fifo = dir.join("pipe.mcap");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            std::fs::File::open(fifo)
                .unwrap()
                .read_to_end(&mut bytes)
                .unwrap();
            bytes
        })
    };
    succeeded(bridgedyn().args(["run", FIG11, "-o", path(&fifo)]));
    // Checked before joining: a FIFO replaced by a file would leave the
    // reader waiting for ever.
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert_eq!(reader.join().unwrap(), expected);
}

#[test]
fn a_symlink_target_is_replaced_and_the_link_kept() {
    let dir = folder("symlink");
    let expected = reference_mcap(&dir);
    let real = dir.join("real.mcap");
    std::fs::write(&real, b"previous").unwrap();
    let link = dir.join("link.mcap");
    std::os::unix::fs::symlink("real.mcap", &link).unwrap();
    succeeded(bridgedyn().args(["run", FIG11, "-o", path(&link)]));
    assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
    assert_eq!(std::fs::read(&real).unwrap(), expected);
    // A dangling link: its target is created, the link kept.
    let dangling = dir.join("dangling.mcap");
    std::os::unix::fs::symlink("new.mcap", &dangling).unwrap();
    succeeded(bridgedyn().args(["run", FIG11, "-o", path(&dangling)]));
    assert!(std::fs::symlink_metadata(&dangling).unwrap().is_symlink());
    assert_eq!(std::fs::read(dir.join("new.mcap")).unwrap(), expected);
    assert!(partials(&dir).is_empty());
}

/// Starts a run whose MCAP takes about a second to write (70 MB).
fn start_big_run(target: &Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_bridgedyn"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "run",
            FIG11,
            "--set",
            "solver.step=0.0001",
            "--set",
            "output.points=[0.1, 0.2, 0.3, 0.4, 0.45]",
            "-o",
        ])
        .arg(target)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until a `.partial` file in `dir` holds data: the write phase.
fn wait_for_the_write_phase(dir: &Path, child: &mut std::process::Child) {
    let start = Instant::now();
    loop {
        let writing = partials(dir)
            .iter()
            .any(|n| std::fs::metadata(dir.join(n)).is_ok_and(|m| m.len() > 0));
        if writing {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before its write phase"
        );
        assert!(start.elapsed() < Duration::from_secs(60), "no write phase");
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn sigint_and_sigterm_in_the_write_phase_leave_no_partial_file() {
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let dir = folder(&format!("signal-{signal}"));
        let target = dir.join("big.mcap");
        std::fs::write(&target, b"previous").unwrap();
        let mut child = start_big_run(&target);
        wait_for_the_write_phase(&dir, &mut child);
        let killed = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "SIG{signal}: {err}");
        assert!(err.contains(&format!("stopped by SIG{signal}")), "{err}");
        assert_eq!(partials(&dir), Vec::<String>::new(), "SIG{signal}");
        assert_eq!(std::fs::read(&target).unwrap(), b"previous");
    }
}

#[test]
fn plot_into_a_new_folder_that_fails_leaves_no_folder() {
    let dir = folder("plot-folder");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "a,b\n").unwrap();
    let figures = dir.join("figures/new");
    refused(
        &["plot", FIG11, path(&bad), "-o", path(&figures)],
        &["bad.csv"],
    );
    assert!(!dir.join("figures").exists());
}

#[test]
fn a_dropped_transaction_leaves_nothing_and_a_committed_one_everything() {
    let dir = folder("api");
    let kept = dir.join("kept.txt");
    std::fs::write(&kept, b"previous").unwrap();
    {
        let mut tx = Transaction::new([FIG11]);
        let mut a = tx.add("-o", &kept).unwrap();
        a.write_all(b"new").unwrap();
        let _b = tx.add("--json", &dir.join("b.json")).unwrap();
        assert_eq!(partials(&dir).len(), 2);
    }
    assert_eq!(std::fs::read(&kept).unwrap(), b"previous");
    assert!(partials(&dir).is_empty() && !dir.join("b.json").exists());
    // Streaming with a seek back, committed in any order.
    let mut tx = Transaction::new([FIG11]);
    let mut a = tx.add("-o", &kept).unwrap();
    let mut b = tx.add("--json", &dir.join("b.json")).unwrap();
    for row in 0..3 {
        a.write_with(|w| writeln!(w, "row {row}")).unwrap();
        b.write_with(|w| write!(w, "{row}")).unwrap();
    }
    a.seek(SeekFrom::Start(0)).unwrap();
    a.write_all(b"ROW").unwrap();
    tx.commit([b, a]).unwrap();
    assert_eq!(
        std::fs::read_to_string(&kept).unwrap(),
        "ROW 0\nrow 1\nrow 2\n"
    );
    assert_eq!(std::fs::read_to_string(dir.join("b.json")).unwrap(), "012");
    assert!(partials(&dir).is_empty());
}

#[test]
fn dev_stdout_is_written_in_order_with_the_report() {
    let dir = folder("stdout");
    let summary_and_report = |stdout: &str| {
        let (json, report) = stdout.split_at(stdout.find("# Fig. 11").unwrap());
        let doc: serde_json::Value = serde_json::from_str(json).unwrap();
        assert!(doc["interaction_force"]["max"].is_f64(), "{json}");
        assert!(report.contains("AFM max"), "{report}");
    };
    // Standard output a pipe...
    let piped = succeeded(bridgedyn().args(["run", FIG11, "--summary", "/dev/stdout"]));
    summary_and_report(&String::from_utf8(piped.stdout).unwrap());
    // ... and a regular file, which must not be renamed away.
    let file = dir.join("stdout.txt");
    let status = Command::new(env!("CARGO_BIN_EXE_bridgedyn"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", FIG11, "--summary", "/dev/stdout"])
        .stdout(std::fs::File::create(&file).unwrap())
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    summary_and_report(&std::fs::read_to_string(&file).unwrap());
}

/// A SIGKILLed command leaves its `.NAME.PID.N.partial` behind: the next
/// command writing NAME removes those of processes that are gone, and keeps
/// a live process's (this test's own) and other names'.
#[test]
fn the_next_command_removes_what_a_killed_one_left_under_its_names() {
    let dir = folder("stale-temporaries");
    let csv = dir.join("study.csv");
    // PID 4,194,304 is above Linux's largest (pid_max ≤ 2^22): never alive.
    let gone = [
        ".study.csv.4194304.0.partial",
        ".study.csv.4194304.17.partial",
    ];
    let alive = format!(".study.csv.{}.0.partial", std::process::id());
    let other = ".other.csv.4194304.0.partial";
    for name in gone.iter().chain([&alive.as_str(), &other]) {
        std::fs::write(dir.join(name), b"").unwrap();
    }
    succeeded(
        bridgedyn()
            .args(["sweep", FIG11])
            .args(SMALL_SWEEP)
            .args(["-o", path(&csv)]),
    );
    let mut left = partials(&dir);
    left.sort();
    let mut kept = vec![alive.clone(), other.to_string()];
    kept.sort();
    assert_eq!(left, kept);
}
