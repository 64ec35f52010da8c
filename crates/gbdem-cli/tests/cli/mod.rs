//! Test modules and the helpers they share.

mod config_errors;
mod lab_runs;
mod long_runs;
mod specimen;
mod studies;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Path of the built `gbdem` binary.
pub fn gbdem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gbdem"))
}

/// Run gbdem with `args` and return its output.
pub fn run(args: &[&str]) -> Output {
    gbdem().args(args).output().expect("gbdem runs")
}

/// A fresh temporary folder for one test.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gbdem-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Read a JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(
        &std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    )
    .unwrap()
}

/// Assert that `out` is an input error (exit code 2) whose message contains `needle`.
pub fn assert_rejected(out: &Output, needle: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "exit code: {err}");
    assert!(err.contains(needle), "message lacks {needle:?}: {err}");
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `gbdem specimen --quick --quiet --out OUT` (the preset's quick specimen), succeeding.
pub fn quick_specimen(out: &Path) {
    let o = run(&[
        "specimen",
        "--quick",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}
