//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use assert_cmd::Command;
use serde_json::Value;
use std::path::PathBuf;

/// The `bridgedyn` binary, run from the repository root.
pub fn bridgedyn() -> Command {
    let mut cmd = Command::cargo_bin("bridgedyn").unwrap();
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// Runs `bridgedyn VERB ARGS... --json`, asserts success, and returns the
/// parsed document.
pub fn json_doc(verb: &str, args: &[&str]) -> Value {
    let out = bridgedyn()
        .arg(verb)
        .args(args)
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
