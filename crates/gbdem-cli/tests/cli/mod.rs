//! Test modules and the helpers they share.

mod config_errors;
mod lab_runs;
mod long_runs;
mod slurm;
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

/// The `genesis` object of a specimen `summary.json` says the genesis converged on its
/// criteria (locked-in stress within 5 % of the preset's 0.1 MPa, mechanical ratio below
/// 8·10⁻³), left under 1 % floaters, and measured a jammed bulk (Z 5.5–6.5, porosity
/// 0.32–0.40) at least two largest diameters (3.84 mm) from the walls.
pub fn assert_genesis_converged(s: &serde_json::Value) {
    let g = &s["genesis"];
    assert_eq!(g["converged"], true, "{g}");
    let f = |k: &str| {
        g[k].as_f64()
            .unwrap_or_else(|| panic!("genesis.{k} missing: {g}"))
    };
    assert!((f("locked_in_stress_mpa") - 0.1).abs() <= 0.005, "{g}");
    assert!(f("mechanical_ratio") < 8e-3, "{g}");
    assert!(f("floater_fraction") < 0.01, "{g}");
    assert_eq!(
        g["floaters"].as_u64().unwrap() as f64 / s["particles"].as_f64().unwrap(),
        f("floater_fraction")
    );
    assert!(f("bulk_margin_mm") >= 2.0 * 1.92 - 1e-9, "{g}");
    assert!((5.5..=6.5).contains(&f("bulk_coordination")), "{g}");
    assert!((0.32..=0.40).contains(&f("bulk_porosity")), "{g}");
    let steps: u64 = g["phase_steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["steps"].as_u64().unwrap())
        .sum();
    assert_eq!(steps, g["steps"].as_u64().unwrap());
}
