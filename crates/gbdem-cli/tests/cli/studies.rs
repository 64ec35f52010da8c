//! End-to-end checks of the studies commands through the `gbdem` binary, with real lab runs
//! on small specimens.
//!
//! * `interrupted_sweep_skips_finished_cases`: a 4-case sweep on a 12 × 24 mm cylinder is
//!   interrupted (SIGINT, as Ctrl-C) once its first case has finished; the re-run completes,
//!   reads the finished cases back without running them, and the resumed case (resumed with
//!   `--threads-per-case 2`, begun on one thread) ends as an uninterrupted one-thread run of it
//!   does.
//! * `synthetic_calibration_recovers_known_parameters` (`#[ignore]`d, a few minutes): targets
//!   made by a run at known parameters (stiffness factor 1.6, strength factor 0.7 on the
//!   mudstone preset, 12 × 24 mm cylinder); `gbdem calibrate` from (1, 1) must find both
//!   within 10 %, and a re-run must replay every evaluation from the cache with the same
//!   result. Run it with
//!   `cargo test --release -p gbdem-cli -- --ignored synthetic_calibration --nocapture`.
//! * `report_only_reports_the_finished_runs_and_runs_nothing`: a one-seed Table-1
//!   reproduction on a 12 × 24 mm cylinder (UCS, Brazilian, one triaxial to 1 % strain) writes
//!   `report.md`; with one run folder removed, `reproduce --report-only` writes
//!   `report-partial.md` naming that run, runs nothing and leaves `report.md` alone; on a
//!   folder without a reproduction it is an input error (exit code 2); run again, the
//!   reproduction rewrites the partial report after each case it finishes and replaces it by
//!   the final one at the end.
//! * `a_calibration_stops_on_sigterm_with_its_state_saved`: SIGTERM while an evaluation's UCS
//!   run loads: exit code 130, the run's checkpoint saved, no report.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use gbdem_studies::calibrate::CalSpec;
use gbdem_studies::files::load_material;

use super::{assert_rejected, gbdem, stderr, temp_dir};

const SMALL: &str = r#"["specimen.quick.diameter_mm=12", "specimen.quick.height_mm=24"]"#;

fn cal_text(targets: &str) -> String {
    format!(
        r#"
preset = "mudstone"
set = {SMALL}
quick = true
seeds = [1]
budget = 45
tolerance = 1e-6
simplex_tolerance = 1e-9
initial_step = 0.2

[[parameter]]
name = "stiffness"
scale = ["minerals.*.emod_gpa", "minerals.*.pb_emod_gpa", "interface.emod_gpa", "interface.pb_emod_gpa"]
min = 0.5
max = 3.0
start = 1.0

[[parameter]]
name = "strength"
scale = ["minerals.*.pb_ten_mpa", "minerals.*.pb_coh_mpa", "interface.ten_mpa", "interface.coh_mpa"]
min = 0.5
max = 3.0
start = 1.0

[targets]
{targets}
"#
    )
}

#[test]
#[ignore = "real lab runs, a few minutes: see the module documentation"]
fn synthetic_calibration_recovers_known_parameters() {
    let dir = temp_dir("synthetic-cal");
    let known = [1.6, 0.7];
    // the overrides of the known parameters, exactly as the calibration builds them, on the
    // packing of the base material (the calibration keeps the genesis modulus fixed)
    let spec = CalSpec::from_str(&cal_text("ucs_mpa = 1.0"), dir.join("probe.toml")).unwrap();
    let base = load_material(&spec.material, &spec.set).unwrap();
    let problem = spec.resolve(&base.to_table().unwrap()).unwrap();
    let cfg = base.resolve().unwrap();
    let mut overrides = vec![
        format!(
            "genesis.contact_emod_gpa={:?}",
            cfg.packing.contact_emod / 1e9
        ),
        format!("genesis.contact_kratio={:?}", cfg.packing.contact_kratio),
    ];
    overrides.extend(problem.overrides(&known));
    let t = Instant::now();
    let mut cmd = gbdem();
    cmd.args(["ucs", "--quick", "--seed", "1", "--quiet", "--out"])
        .arg(dir.join("target"));
    for o in &overrides {
        cmd.args(["--set", o]);
    }
    let status = cmd.status().unwrap();
    assert!(status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("target/summary.json")).unwrap())
            .unwrap();
    let ucs = summary["ucs_mpa"].as_f64().unwrap();
    let young = summary["young_gpa"].as_f64().unwrap();
    eprintln!(
        "target at {known:?}: UCS {ucs} MPa, E {young} GPa ({:.0} s)",
        t.elapsed().as_secs_f64()
    );

    let cal = dir.join("cal.toml");
    std::fs::write(
        &cal,
        cal_text(&format!("ucs_mpa = {ucs:?}\nyoung_gpa = {young:?}\n")),
    )
    .unwrap();
    let out = dir.join("out");
    let t = Instant::now();
    let run = gbdem()
        .arg("calibrate")
        .arg(&cal)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    eprintln!("{stderr}");
    assert!(run.status.success(), "{stderr}");
    let first_secs = t.elapsed().as_secs_f64();
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap())
            .unwrap();
    let params = result["parameters"].as_array().unwrap();
    let found: Vec<f64> = params
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    eprintln!(
        "calibrated {found:?} (known {known:?}) in {} evaluations, {first_secs:.0} s; stop: {}",
        result["evaluations"], result["stop"]
    );
    for (f, k) in found.iter().zip(known) {
        assert!(
            (f - k).abs() / k <= 0.10,
            "found {found:?}, known {known:?}"
        );
    }
    assert!(
        std::fs::read_to_string(out.join("calibrated.toml"))
            .unwrap()
            .contains("pb_ten_mpa")
    );
    assert!(
        std::fs::read_to_string(out.join("calibration.md"))
            .unwrap()
            .contains("| UCS (MPa) |")
    );

    // a re-run replays every evaluation from the cache and ends the same
    let again = gbdem()
        .arg("calibrate")
        .arg(&cal)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(again.status.success());
    let stderr = String::from_utf8_lossy(&again.stderr);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("evaluation "))
        .collect();
    assert!(
        !lines.is_empty() && lines.iter().all(|l| l.contains("[cached]")),
        "{stderr}"
    );
    let result2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap())
            .unwrap();
    assert_eq!(result2["parameters"], result["parameters"]);
    assert_eq!(result2["objective"], result["objective"]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn mtime(p: &Path) -> std::time::SystemTime {
    std::fs::metadata(p).unwrap().modified().unwrap()
}

#[test]
fn interrupted_sweep_skips_finished_cases() {
    let dir = temp_dir("interrupted-sweep");
    let spec = dir.join("sweep.toml");
    std::fs::write(
        &spec,
        format!("name = \"intr\"\nquick = true\nset = {SMALL}\nseeds = [1, 2]\n[[parameter]]\nkey = \"minerals.clay.fraction\"\nvalues = [0.3, 0.6]\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let case = |h: &str, s: u64| out.join(format!("cases/minerals.clay.fraction={h}/seed{s}"));
    let all = [
        case("0.3", 1),
        case("0.3", 2),
        case("0.6", 1),
        case("0.6", 2),
    ];
    let mut child = gbdem()
        .args(["--threads", "1", "sweep"])
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while !all[0].join("lab_summary.json").exists() {
        assert!(
            t.elapsed() < Duration::from_secs(600),
            "the first case never finished"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was interrupted"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    // let the next case get going (past its specimen genesis), then Ctrl-C
    while !all[1].join("run.json").exists() {
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(1500));
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let done = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr);
    eprintln!("interrupted run:\n{stderr}");
    assert!(!done.status.success(), "the interrupted sweep must fail");
    let finished: Vec<&PathBuf> = all
        .iter()
        .filter(|d| d.join("lab_summary.json").exists())
        .collect();
    assert!(
        finished.len() < all.len(),
        "every case finished before the interrupt"
    );
    let stamps: Vec<_> = finished
        .iter()
        .map(|d| mtime(&d.join("lab_summary.json")))
        .collect();
    let interrupted = all
        .iter()
        .find(|d| !d.join("lab_summary.json").exists() && d.join("checkpoint.gbdem").exists())
        .cloned();

    // the re-run gives each case both threads (one case at a time)
    let rerun = gbdem()
        .args(["--threads", "2", "sweep"])
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .args(["--threads-per-case", "2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&rerun.stderr);
    eprintln!("re-run:\n{stderr}");
    assert!(rerun.status.success(), "{stderr}");
    assert!(stderr.contains("on 1 worker(s)"), "{stderr}");
    for (d, stamp) in finished.iter().zip(&stamps) {
        let id = d
            .strip_prefix(out.join("cases"))
            .unwrap()
            .to_string_lossy()
            .into_owned();
        assert!(
            stderr
                .lines()
                .any(|l| l.contains(&id) && l.contains("(finished earlier)")),
            "{id} not reported as finished earlier:\n{stderr}"
        );
        assert_eq!(
            mtime(&d.join("lab_summary.json")),
            *stamp,
            "{id} was run again"
        );
    }
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");

    // a case interrupted mid-run and resumed (on two threads) ends as an uninterrupted
    // one-thread run of it does
    if let Some(d) = interrupted {
        let seed = if d.ends_with("seed1") { "1" } else { "2" };
        let h = if d.to_string_lossy().contains("=0.3/") {
            "0.3"
        } else {
            "0.6"
        };
        let fresh = dir.join("fresh");
        let status = gbdem()
            .args([
                "--threads",
                "1",
                "ucs",
                "--quick",
                "--seed",
                seed,
                "--quiet",
                "--set",
                "specimen.quick.diameter_mm=12",
                "--set",
                "specimen.quick.height_mm=24",
                "--set",
            ])
            .arg(format!("minerals.clay.fraction={h}"))
            .arg("--out")
            .arg(&fresh)
            .status()
            .unwrap();
        assert!(status.success());
        let read = |p: PathBuf| -> serde_json::Value {
            serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
        };
        let a = read(d.join("summary.json"));
        let b = read(fresh.join("summary.json"));
        assert_eq!(
            a["ucs_mpa"],
            b["ucs_mpa"],
            "resumed {} differs from a fresh run",
            d.display()
        );
        assert_eq!(a["cracks"], b["cracks"]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn report_only_reports_the_finished_runs_and_runs_nothing() {
    let dir = temp_dir("report-only");
    let out = dir.join("repro");
    // a small Table-1 + clay reproduction on `threads` threads
    let command = |threads: &str| {
        let mut c = gbdem();
        c.args(["--threads", threads, "reproduce", "--scale", "quick"])
            .args(["--only", "table1,clay", "--quiet", "--out"])
            .arg(&out);
        for s in [
            "specimen.quick.diameter_mm=12",
            "specimen.quick.height_mm=24",
            "specimen.brazilian.quick_diameter_mm=12",
            "specimen.brazilian.quick_thickness_mm=6",
            "loading.confinement_mpa=[1.0]",
            "loading.max_axial_strain=0.01",
        ] {
            c.args(["--set", s]);
        }
        c
    };
    let reproduce = |extra: &[&str]| command("2").args(extra).output().unwrap();
    let none = reproduce(&["--seeds", "1", "--report-only"]);
    assert_rejected(&none, "no reproduction here (no reproduce.json)");
    assert!(!out.exists(), "--report-only made the output folder");

    let full = reproduce(&["--seeds", "1"]);
    assert!(full.status.success(), "{}", stderr(&full));
    let report = out.join("report.md");
    let md = std::fs::read_to_string(&report).unwrap();
    assert!(md.contains("8 lab runs, "), "{md}");
    assert!(!md.contains("Partial report"), "{md}");
    assert!(
        md.contains("specimen.quick.diameter_mm=12"),
        "the overrides are not in the report:\n{md}"
    );
    assert!(
        md.contains("grains.boundary = \"smooth-joint\"")
            && md.contains("interface.joint_kinematics = \"contact-point\""),
        "the model readings are not in the report:\n{md}"
    );
    let stamp = mtime(&report);
    let sweep_stamp = mtime(&out.join("clay/sweep.csv"));

    let other = reproduce(&["--seeds", "2", "--report-only"]);
    assert_rejected(
        &other,
        "this reproduction was made with --scale quick --seeds 1",
    );

    let tri = out.join("table1/seed1/triaxial_1mpa");
    let h75 = out.join("clay/cases/minerals.clay.fraction=0.75/seed1");
    for d in [&tri, &h75] {
        std::fs::remove_dir_all(d).unwrap();
    }
    let partial = reproduce(&["--seeds", "1", "--report-only"]);
    assert!(partial.status.success(), "{}", stderr(&partial));
    assert!(
        !tri.exists() && !h75.exists(),
        "--report-only ran a missing case"
    );
    assert_eq!(mtime(&report), stamp, "--report-only rewrote report.md");
    assert_eq!(
        mtime(&out.join("clay/sweep.csv")),
        sweep_stamp,
        "--report-only rewrote the sweep files"
    );
    assert!(out.join("figures/partial/fig7_clay_fraction.png").exists());
    let md = std::fs::read_to_string(out.join("report-partial.md")).unwrap();
    assert!(
        md.contains("## Partial report: 6 of 8 lab runs finished"),
        "{md}"
    );
    assert!(
        md.contains(
            "Not finished: table1 (1): seed1/triaxial_1mpa; clay (1): minerals.clay.fraction=0.75/seed1."
        ),
        "{md}"
    );
    // the trend covers the points with a value; c and φ need the triaxial
    assert!(md.contains("UCS against clay fraction (0.15–0.60)"), "{md}");
    assert!(md.contains("not measured: c (MPa), φ (°)"), "{md}");
    // the UCS and Brazilian numbers are there, c and φ are not
    let ucs_row = md.lines().find(|l| l.starts_with("| UCS (MPa) |")).unwrap();
    assert!(!ucs_row.starts_with("| UCS (MPa) | – |"), "{md}");
    assert!(md.contains("| Cohesion c (MPa) | – |"), "{md}");
    assert!(out.join("report-partial.html").exists());

    // running the reproduction again makes the two runs, one at a time; after the first it
    // rewrites the partial report (7 of 8), and at the end the final report replaces it
    std::fs::remove_file(out.join("report-partial.md")).unwrap();
    let mut child = command("1")
        .args(["--seeds", "1"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut saw_refresh = false;
    let t = Instant::now();
    while child.try_wait().unwrap().is_none() {
        assert!(
            t.elapsed() < Duration::from_secs(600),
            "the re-run never ended"
        );
        saw_refresh |= std::fs::read_to_string(out.join("report-partial.md"))
            .is_ok_and(|md| md.contains("## Partial report: 7 of 8 lab runs finished"));
        std::thread::sleep(Duration::from_millis(20));
    }
    let done = child.wait_with_output().unwrap();
    assert!(done.status.success(), "{}", stderr(&done));
    assert!(
        saw_refresh,
        "no partial report of 7 of 8 runs while the last one ran"
    );
    assert!(tri.exists() && h75.exists());
    assert!(!out.join("report-partial.md").exists() && !out.join("figures/partial").exists());
    assert!(
        !std::fs::read_to_string(&report)
            .unwrap()
            .contains("Partial report")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `gbdem sweep --plan` writes the study folder and its case list and runs nothing;
/// `gbdem case run DIR --index N` runs one case on its own, locking only its folder (a second
/// `case run` of the same case is refused while it runs, exit code 2); `gbdem study status`
/// reads where each case stands (running while its process holds the folder's lock); a
/// SIGTERM stops the case with its state saved (exit code 130, status stopped), and running
/// it again resumes it from that step; the sweep run afterwards reads that case back
/// instead of running it. (16 × 32 mm cylinders, about 12 s a case, so the stop comes while
/// the case loads.)
#[test]
fn a_planned_sweep_runs_case_by_case() {
    let dir = temp_dir("planned");
    let spec = dir.join("sweep.toml");
    std::fs::write(
        &spec,
        "name = \"plan\"\nquick = true\nset = [\"specimen.quick.diameter_mm=16\", \"specimen.quick.height_mm=32\"]\nseeds = [1, 2]\n[[parameter]]\nkey = \"minerals.clay.fraction\"\nvalues = [0.3]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let d = out.to_str().unwrap();
    let plan = gbdem()
        .args(["sweep", spec.to_str().unwrap(), "--plan", "--out", d])
        .output()
        .unwrap();
    assert!(plan.status.success(), "{}", stderr(&plan));
    let list: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("cases.json")).unwrap()).unwrap();
    assert_eq!(list["cases"].as_array().unwrap().len(), 2, "{list}");
    assert!(!out.join("sweep.csv").exists(), "--plan ran the sweep");
    let status = || {
        let o = gbdem().args(["study", "status", d]).output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    assert_eq!(status().matches("not started").count(), 2, "{}", status());
    let case = |index: &str| {
        gbdem()
            .args(["--threads", "1", "case", "run", d, "--index", index])
            .output()
            .unwrap()
    };
    // case 1 runs; stopped by SIGTERM while it loads (snapshot frames written)
    let case1 = out.join("cases/minerals.clay.fraction=0.3/seed2");
    let mut child = gbdem()
        .args(["--threads", "1", "case", "run", d, "--index", "1"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while !std::fs::metadata(case1.join("frames.bin")).is_ok_and(|m| m.len() > 0) {
        assert!(
            t.elapsed() < Duration::from_secs(300),
            "case 1 never loaded"
        );
        assert!(child.try_wait().unwrap().is_none(), "case 1 ended early");
        std::thread::sleep(Duration::from_millis(50));
    }
    let s = status();
    assert!(s.lines().any(|l| l.starts_with("1\trunning")), "{s}");
    assert_rejected(
        &case("1"),
        "another gbdem process is working in this folder",
    );
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let stopped = child.wait_with_output().unwrap();
    let err = stderr(&stopped);
    assert_eq!(stopped.status.code(), Some(130), "{err}");
    assert!(!case1.join("lab_summary.json").exists(), "{err}");
    assert!(case1.join("checkpoint.gbdem").exists(), "{err}");
    let step = |text: &str, needle: &str| -> u64 {
        let at = text
            .find(needle)
            .unwrap_or_else(|| panic!("{needle:?} not in {text}"));
        text[at + needle.len()..]
            .split(|c: char| !c.is_ascii_digit())
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let at = step(&err, "interrupted at step ");
    let s = status();
    assert!(s.lines().any(|l| l.starts_with("1\tstopped")), "{s}");
    let one = case("1");
    assert!(one.status.success(), "{}", stderr(&one));
    assert_eq!(
        step(&stderr(&one), "resuming from the checkpoint at step "),
        at
    );
    let s = status();
    assert!(
        s.lines().any(|l| l.starts_with("1\tfinished"))
            && s.lines().any(|l| l.starts_with("0\tnot started")),
        "{s}"
    );
    assert_rejected(&case("5"), "--index 5: the study has 2 cases (0 to 1)");
    let rest = gbdem()
        .args([
            "--threads",
            "1",
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            d,
        ])
        .output()
        .unwrap();
    let err = stderr(&rest);
    assert!(rest.status.success(), "{err}");
    assert!(
        err.lines()
            .any(|l| l.contains("seed2") && l.contains("(finished earlier)")),
        "{err}"
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert_eq!(status().matches("finished").count(), 2);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A calibration stopped by SIGTERM (as a batch job warned of its time limit) stops its
/// evaluation's lab runs with their state saved and exits with code 130, instead of running
/// on to its end.
#[test]
fn a_calibration_stops_on_sigterm_with_its_state_saved() {
    let dir = temp_dir("cal-sigterm");
    let spec = dir.join("cal.toml");
    std::fs::write(
        &spec,
        format!("quick = true\nset = {SMALL}\nseeds = [1]\nbudget = 8\n[[parameter]]\nkey = \"minerals.clay.pb_ten_mpa\"\nmin = 5.0\nmax = 20.0\n[targets]\nucs_mpa = 5.0\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let mut child = gbdem()
        .args(["--threads", "1", "calibrate"])
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    // the first evaluation's UCS run is loading (snapshot frames written)
    let loading = || {
        std::fs::read_dir(out.join("evals"))
            .ok()
            .is_some_and(|evals| {
                evals.filter_map(|e| e.ok()).any(|e| {
                    std::fs::metadata(e.path().join("seed1/ucs/frames.bin"))
                        .is_ok_and(|m| m.len() > 0)
                })
            })
    };
    let t = Instant::now();
    while !loading() {
        assert!(
            t.elapsed() < Duration::from_secs(300),
            "no evaluation started"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the calibration ended early"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let done = child.wait_with_output().unwrap();
    let err = stderr(&done);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at step"), "{err}");
    assert!(!out.join("calibration.md").exists(), "{err}");
    let saved = std::fs::read_dir(out.join("evals"))
        .unwrap()
        .filter_map(|e| e.ok())
        .any(|e| e.path().join("seed1/ucs/checkpoint.gbdem").exists());
    assert!(saved, "no checkpoint saved: {err}");
    let _ = std::fs::remove_dir_all(&dir);
}
