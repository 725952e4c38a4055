//! Helpers shared by the command-line tests.
#![allow(dead_code)]

pub mod random;

use assert_cmd::Command;
use serde_json::Value;
use std::path::PathBuf;
use std::process::Output;

/// The peaks a summary reports per output point, each with its `_error`.
pub const POINT_PEAKS: [&str; 6] = [
    "afd_max",
    "afm_max",
    "deflection_max",
    "deflection_min",
    "moment_max",
    "moment_min",
];

/// The `bridgedyn` binary, run from the repository root.
pub fn bridgedyn() -> Command {
    let mut cmd = Command::cargo_bin("bridgedyn").unwrap();
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// Runs `command`, asserts that it succeeded (showing the command and its
/// stderr if not), and returns its output.
pub fn succeeded(command: &mut Command) -> Output {
    let out = command.output().unwrap();
    assert!(
        out.status.success(),
        "{command:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs `bridgedyn ARGS...`, asserts success, and returns its stdout.
pub fn ok(args: &[&str]) -> String {
    String::from_utf8(succeeded(bridgedyn().args(args)).stdout).unwrap()
}

/// Runs `bridgedyn VERB ARGS... --json`, asserts success, and returns the
/// parsed document.
pub fn json_doc(verb: &str, args: &[&str]) -> Value {
    let out = succeeded(bridgedyn().arg(verb).args(args).arg("--json"));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The array under `key` of [`json_doc`].
pub fn json_array(verb: &str, args: &[&str], key: &str) -> Vec<Value> {
    json_doc(verb, args)[key].as_array().unwrap().clone()
}

/// A scratch folder for one test file's outputs.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Python from the test virtual environment `target/test-venv`, with the
/// packages of `tests/requirements.txt` (made on first use; `.ci/run` makes
/// it up front). A venv, because many systems refuse a system-wide install.
pub fn python() -> std::process::Command {
    static READY: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    let interpreter = READY.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let venv = root.join("target/test-venv");
        let python = venv.join("bin/python");
        let requirements = root.join("tests/requirements.txt");
        let ready = || {
            std::process::Command::new(&python)
                .args(["-c", "import mcap, jsonschema, pyarrow, pandas"])
                .status()
                .is_ok_and(|s| s.success())
        };
        if !ready() {
            let made = std::process::Command::new("python3")
                .args(["-m", "venv"])
                .arg(&venv)
                .status();
            assert!(
                made.is_ok_and(|s| s.success()),
                "cannot make {}",
                venv.display()
            );
            let installed = std::process::Command::new(&python)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "--quiet",
                    "--disable-pip-version-check",
                    "-r",
                ])
                .arg(&requirements)
                .status();
            assert!(
                installed.is_ok_and(|s| s.success()) && ready(),
                "cannot install {} into {}",
                requirements.display(),
                venv.display()
            );
        }
        python
    });
    std::process::Command::new(interpreter)
}

/// The `/vehicle` and `/midspan` messages of a run's MCAP, in file order.
pub fn run_messages(path: &std::path::Path) -> (Vec<Value>, Vec<Value>) {
    let bytes = std::fs::read(path).unwrap();
    let (mut vehicle, mut midspan) = (Vec::new(), Vec::new());
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        match m.channel.topic.as_str() {
            "/vehicle" => vehicle.push(v),
            "/midspan" => midspan.push(v),
            _ => {}
        }
    }
    (vehicle, midspan)
}

/// Reads a run's MCAP back with the independent reader
/// `tests/read_mcap.py` against its summary file; fails with its output.
pub fn read_back(mcap: &std::path::Path, summary: &std::path::Path) {
    python_check("read_mcap.py", &[mcap.as_os_str(), summary.as_os_str()]);
}

/// Runs the Python check `tests/SCRIPT` with `args`; fails with its output
/// unless it succeeds.
pub fn python_check(script: &str, args: &[&std::ffi::OsStr]) {
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(script);
    let out = python().arg(script).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
