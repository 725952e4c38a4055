//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use assert_cmd::Command;
use serde_json::Value;
use std::path::PathBuf;
use std::process::Output;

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
