//! Lab runs through the binary: outputs, resume after an interruption, and the quasi-static
//! elastic response; `gbdem bench` with flat joints.

use super::*;

fn ucs(out: &Path, extra: &[&str], envs: &[(&str, &str)]) -> std::process::Output {
    let mut cmd = gbdem();
    cmd.args(["ucs", "--quick", "--quiet", "--out", out.to_str().unwrap()])
        .args(extra);
    for (k, v) in envs {
        cmd.env(k, v);
    }
    cmd.output().unwrap()
}

/// `gbdem --threads 1 brazilian --quick --seed 1 ARGS --out OUT`, succeeding.
fn brazilian(out: &Path, args: &[&str]) -> std::process::Output {
    let o = gbdem()
        .args(["--threads", "1", "brazilian", "--quick", "--seed", "1"])
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

/// `--set` arguments for the 12 × 6 mm quick disc.
const SMALL_DISC: [&str; 4] = [
    "--set",
    "specimen.brazilian.quick_diameter_mm=12",
    "--set",
    "specimen.brazilian.quick_thickness_mm=6",
];

#[test]
fn ucs_outputs_and_resume_equal_an_uninterrupted_run() {
    let dir = temp_dir("ucs");
    let whole = dir.join("whole");
    let o = ucs(&whole, &[], &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = json(&whole.join("summary.json"));
    for key in [
        "test",
        "ucs_mpa",
        "young_gpa",
        "young_secant_gpa",
        "poisson",
        "sigma_ci_mpa",
        "sigma_cd_mpa",
        "peak_axial_strain",
        "cracks",
        "particles",
        "steps",
        "dt_s",
        "wall_seconds",
        "threads",
        "seed",
        "gbdem_version",
    ] {
        assert!(!s[key].is_null(), "summary.json lacks {key}");
    }
    let ucs_mpa = s["ucs_mpa"].as_f64().unwrap();
    assert!(ucs_mpa > 0.1, "UCS {ucs_mpa}");
    // the affine (Voigt) estimate of the specimen bounds the measured modulus from above
    let affine = s["specimen"]["affine_young_gpa"].as_f64().unwrap();
    let young = s["young_gpa"].as_f64().unwrap();
    assert!(
        young < affine && young > 0.2 * affine,
        "E {young} GPa, affine {affine} GPa"
    );
    // cracks.csv has one row per crack and the class counts agree with summary.json
    let cracks = std::fs::read_to_string(whole.join("cracks.csv")).unwrap();
    let rows = cracks.lines().count() - 1;
    assert_eq!(rows as u64, s["cracks"]["total"].as_u64().unwrap());
    let history = std::fs::read_to_string(whole.join("history.csv")).unwrap();
    let header = history.lines().next().unwrap();
    for col in [
        "step",
        "time_s",
        "axial_strain",
        "lateral_strain",
        "volumetric_strain",
        "axial_stress_mpa",
        "lateral_stress_mpa",
        "cracks_intra_tensile",
        "cracks_inter_shear",
        "cracks_clay",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "history.csv lacks {col}"
        );
    }
    for f in [
        "stress_strain.png",
        "snapshots.pvd",
        "snapshots/peak.vtu",
        "snapshots/end_cracks.vtp",
    ] {
        assert!(whole.join(f).exists(), "{f} missing");
    }
    // interrupted (as by Ctrl-C) in the middle of loading, then resumed
    let steps = s["steps"].as_u64().unwrap();
    let part = dir.join("part");
    let o = ucs(
        &part,
        &[],
        &[("GBDEM_TEST_INTERRUPT_AT_STEP", &(steps / 2).to_string())],
    );
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(part.join("checkpoint.gbdem").exists());
    let o = gbdem()
        .args(["ucs", "--quiet", "--resume", part.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["history.csv", "cracks.csv"] {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(part.join(f)).unwrap();
        assert!(
            a == b,
            "{f} of the resumed run differs from the uninterrupted one"
        );
    }
    let t = json(&part.join("summary.json"));
    assert_eq!(s["ucs_mpa"], t["ucs_mpa"]);
    assert_eq!(s["steps"], t["steps"]);
    // analyze recomputes the outputs from the finished run
    let o = run(&["analyze", "--quiet", whole.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&whole.join("summary.json"))["ucs_mpa"], s["ucs_mpa"]);
}

/// `interface.joint_kinematics = "translational"` reaches the engine on a fresh run and again on
/// resume (the setting is not stored in checkpoints): on a 12 × 24 mm cylinder the run differs
/// from the default contact-point one, and a run interrupted halfway and resumed gives the same
/// files as the uninterrupted one.
#[test]
fn translational_joints_apply_on_start_and_resume() {
    let dir = temp_dir("sj-translational");
    let small = [
        "--set",
        "specimen.quick.diameter_mm=12",
        "--set",
        "specimen.quick.height_mm=24",
    ];
    let mut tr = small.to_vec();
    tr.extend(["--set", "interface.joint_kinematics=\"translational\""]);
    let (cp, whole, part) = (dir.join("cp"), dir.join("whole"), dir.join("part"));
    let o = ucs(&cp, &small, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = ucs(&whole, &tr, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let history = |d: &Path| std::fs::read(d.join("history.csv")).unwrap();
    assert!(
        history(&cp) != history(&whole),
        "the kinematics made no difference"
    );
    let steps = json(&whole.join("summary.json"))["steps"].as_u64().unwrap();
    let o = ucs(
        &part,
        &tr,
        &[("GBDEM_TEST_INTERRUPT_AT_STEP", &(steps / 2).to_string())],
    );
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let o = run(&["ucs", "--quiet", "--resume", part.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["history.csv", "cracks.csv"] {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(part.join(f)).unwrap();
        assert!(a == b, "{f} of the resumed translational run differs");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A bonded specimen that cannot break gives E and ν that change by less than 2 % when the
/// platen speed is halved (the loading is quasi-static). On the 20 × 40 mm quick specimen this
/// holds from 0.02 m/s per platen down; at the paper's 0.05 m/s ν is still 4 % below its
/// quasi-static value there (strain rate 2.5/s), which the README states.
#[test]
fn elastic_moduli_do_not_depend_on_the_platen_speed() {
    let dir = temp_dir("elastic");
    let spec = dir.join("spec");
    quick_specimen(&spec);
    let strong: Vec<String> = ["quartz", "feldspar", "clay", "other"]
        .iter()
        .flat_map(|m| {
            [
                format!("minerals.{m}.pb_ten_mpa=1e5"),
                format!("minerals.{m}.pb_coh_mpa=1e5"),
            ]
        })
        .chain([
            "interface.ten_mpa=1e5".to_string(),
            "interface.coh_mpa=1e5".to_string(),
        ])
        .collect();
    let mut moduli = Vec::new();
    for (name, speed) in [("fast", "0.02"), ("slow", "0.01")] {
        let out = dir.join(name);
        let mut args: Vec<String> = vec![
            "--specimen".into(),
            spec.to_str().unwrap().into(),
            "--set".into(),
            format!("loading.platen_speed_m_s={speed}"),
            "--set".into(),
            "loading.max_axial_strain=0.0015".into(),
        ];
        for s in &strong {
            args.push("--set".into());
            args.push(s.clone());
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = ucs(&out, &refs, &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        let s = json(&out.join("summary.json"));
        assert_eq!(
            s["cracks"]["total"].as_u64(),
            Some(0),
            "the specimen must stay elastic"
        );
        moduli.push((
            s["young_gpa"].as_f64().unwrap(),
            s["poisson"].as_f64().unwrap(),
        ));
    }
    let (e1, n1) = moduli[0];
    let (e2, n2) = moduli[1];
    assert!(((e1 - e2) / e2).abs() < 0.02, "E {e1} vs {e2}");
    assert!(((n1 - n2) / n2).abs() < 0.02, "ν {n1} vs {n2}");
}

/// A 12 × 6 mm disc (238 particles, 478 bonds, seed 1) whose load first drops by more than
/// 30 % twice before it fails: when a platen contact lets go (no crack; the test used to stop
/// there at 0.031 MPa) and when its first bond breaks (one crack; it used to stop there at
/// 0.105 MPa). Neither drop is failure: the test must go on to the disc's failure, at 0.290 MPa
/// with 15 cracks (0.368 MPa and 21 cracks before the converged genesis of 2026-12-22). (This
/// disc crushes under a platen rather than splitting: none of its cracks lie in the central
/// fifth of the loaded diameter; the quick 20 mm disc splits at 0.491 MPa.)
#[test]
fn settling_drops_do_not_end_a_test() {
    let dir = temp_dir("settling-drop");
    let out = dir.join("disc");
    brazilian(&out, &[&SMALL_DISC[..], &["--quiet"]].concat());
    let s = json(&out.join("summary.json"));
    assert_eq!(s["stop_reason"], "PostPeak", "{s}");
    let cracks = s["cracks"]["total"].as_u64().unwrap() as f64;
    let bonds = s["bonds_at_start"].as_u64().unwrap() as f64;
    assert!(cracks >= 0.005 * bonds, "{s}");
    let ts = s["tensile_strength_mpa"].as_f64().unwrap();
    assert!(ts > 0.25 && ts < 0.5, "tensile strength {ts} MPa");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The 12 × 6 mm disc of `settling_drops_do_not_end_a_test` stopped at 0.1 % strain, long
/// before it splits: the run records its strain limit, and the command warns that the peak
/// (at the limit) is a lower bound, not a strength.
#[test]
fn a_test_stopped_while_loading_warns() {
    let dir = temp_dir("strain-limit");
    let out = dir.join("disc");
    let args = [
        &SMALL_DISC[..],
        &["--set", "loading.max_axial_strain=0.001"],
    ]
    .concat();
    let o = brazilian(&out, &args);
    let s = json(&out.join("summary.json"));
    assert_eq!(s["stop_reason"], "MaxStrain", "{s}");
    assert_eq!(s["max_axial_strain"], 0.001, "{s}");
    let peak = s["peak_axial_strain"].as_f64().unwrap();
    assert!(peak >= 0.0009, "peak at {peak}");
    let err = stderr(&o);
    assert!(
        err.contains(
            "at the 0.10 % strain limit: the specimen had not failed, so the peak is a lower bound"
        ),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The quick 20 × 10 mm disc splits (11 % of its cracks in the central fifth of the loaded
/// diameter), so reading the finished run back prints no split warning; with its middle zone
/// emptied in summary.json (as for the paper-size discs, which crush under the platens) it does.
#[test]
fn a_disc_that_did_not_split_warns() {
    let dir = temp_dir("unsplit");
    let out = dir.join("disc");
    brazilian(&out, &["--quiet"]);
    let read_back = || run(&["brazilian", "--resume", out.to_str().unwrap()]);
    let o = read_back();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("did not split"), "{}", stderr(&o));
    let file = out.join("summary.json");
    let mut s = json(&file);
    let zones = s["crack_analysis"]["height_zones"].as_array_mut().unwrap();
    let middle = zones.iter_mut().find(|z| z["zone"] == "middle").unwrap();
    assert!(
        middle["total"].as_u64().unwrap() > 0,
        "the disc split through the centre"
    );
    middle["total"] = 0.into();
    std::fs::write(&file, serde_json::to_string(&s).unwrap()).unwrap();
    let o = read_back();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "warning: the disc did not split: 0.0 % of its cracks lie in the central fifth"
        ),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Curved jaws (`loading.brazilian_jaws = "curved"`, ISRM radius 1.5 × the disc radius) load
/// the quick 20 × 10 mm disc (seed 1) to a split like the flat platens do: a post-peak stop with
/// at least 5 % of the cracks in the central fifth of the loaded diameter (11.2 % measured; 10.9 %
/// flat), and a tensile strength within 15 % of the flat platens' (0.527 against 0.491 MPa
/// measured: the jaws' wider contact delays the crushing under the load points).
#[test]
fn curved_jaws_split_the_quick_disc_like_flat_platens() {
    let dir = temp_dir("jaws");
    let central = |s: &serde_json::Value| {
        let zones = s["crack_analysis"]["height_zones"].as_array().unwrap();
        let total: u64 = zones.iter().map(|z| z["total"].as_u64().unwrap()).sum();
        let middle = zones.iter().find(|z| z["zone"] == "middle").unwrap();
        middle["total"].as_u64().unwrap() as f64 / total as f64
    };
    let mut strength = Vec::new();
    for jaws in ["flat", "curved"] {
        let out = dir.join(jaws);
        let set = format!("loading.brazilian_jaws=\"{jaws}\"");
        brazilian(&out, &["--quiet", "--set", &set]);
        let s = json(&out.join("summary.json"));
        assert_eq!(s["stop_reason"], "PostPeak", "{jaws}: {s}");
        assert!(central(&s) >= 0.05, "{jaws}: central share {}", central(&s));
        strength.push(s["tensile_strength_mpa"].as_f64().unwrap());
    }
    let (flat, curved) = (strength[0], strength[1]);
    assert!(
        (curved / flat - 1.0).abs() < 0.15,
        "curved {curved} MPa against flat {flat} MPa"
    );
    // the choice is part of the run's material file, so a resume uses the same jaws
    let text = std::fs::read_to_string(dir.join("curved").join("material.toml")).unwrap();
    assert!(text.contains("brazilian_jaws = \"curved\""), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run folder is locked while a gbdem process works in it: a second process resuming it is
/// an input error (exit code 2) and leaves the run alone; once the first has finished (the
/// lock is released with the process) the folder can be resumed again.
#[test]
fn a_folder_in_use_is_locked() {
    let dir = temp_dir("lock");
    let out = dir.join("run");
    let mut first = gbdem()
        .args(["--threads", "1", "ucs", "--quick", "--quiet"])
        .args(["--set", "specimen.quick.diameter_mm=12"])
        .args(["--set", "specimen.quick.height_mm=24"])
        .arg("--out")
        .arg(&out)
        .spawn()
        .unwrap();
    let t = std::time::Instant::now();
    while !out.join("run.json").exists() {
        assert!(t.elapsed().as_secs() < 120, "the first run never started");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let second = gbdem()
        .args(["ucs", "--quiet", "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    // the first run (several seconds) is still going when the second gives up
    assert!(!out.join("lab_summary.json").exists());
    assert_rejected(&second, "another gbdem process is working in this folder");
    assert!(first.wait().unwrap().success());
    let again = gbdem()
        .args(["ucs", "--quiet", "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(again.status.success(), "{}", stderr(&again));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `gbdem analyze` rewrites a run's outputs in place, so it takes the folder lock too: while
/// another process holds it (here the test itself), or the lock of a study folder above it,
/// analyze is an input error that names the folder, and it reads nothing.
#[test]
fn analyze_refuses_a_locked_folder() {
    let dir = temp_dir("analyze-lock");
    std::fs::create_dir_all(&dir).unwrap();
    // not a valid checkpoint: the lock must be refused before the file is read
    std::fs::write(dir.join("checkpoint.gbdem"), b"not yet").unwrap();
    let lock = std::fs::File::create(dir.join(".gbdem.lock")).unwrap();
    lock.try_lock().unwrap();
    let o = run(&["analyze", "--quiet", dir.to_str().unwrap()]);
    assert_rejected(&o, "another gbdem process is working in this folder");
    drop(lock);
    // unlocked, the same folder gets as far as reading the file
    let o = run(&["analyze", "--quiet", dir.to_str().unwrap()]);
    assert_rejected(&o, "checkpoint.gbdem");
    assert!(
        !stderr(&o).contains("another gbdem process"),
        "{}",
        stderr(&o)
    );
    // a case of a study (here two levels down) is refused while the study's folder is locked
    let case = dir.join("cases").join("seed1");
    std::fs::create_dir_all(&case).unwrap();
    std::fs::write(case.join("checkpoint.gbdem"), b"not yet").unwrap();
    let study = std::fs::File::create(dir.join(".gbdem.lock")).unwrap();
    study.try_lock().unwrap();
    let o = run(&["analyze", "--quiet", case.to_str().unwrap()]);
    assert_rejected(&o, "which holds this run");
    drop(study);
    let o = run(&["analyze", "--quiet", case.to_str().unwrap()]);
    assert_rejected(&o, "checkpoint.gbdem");
    assert!(
        !stderr(&o).contains("another gbdem process"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `gbdem bench --flat-joints NRxNAL` times a packing whose every contact is a flat joint of that
/// layout; a layout outside the engine's limits is an input error naming the option.
#[test]
fn bench_times_flat_joints_and_rejects_bad_layouts() {
    let out = run(&[
        "bench",
        "--particles",
        "300",
        "--steps",
        "5",
        "--warmup",
        "1",
        "--flat-joints",
        "2x4",
        "--json",
        "--threads",
        "1",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "flat-joint(2x4)");
    assert!(v["contacts"].as_u64().unwrap() > 300, "{v}");
    assert!(v["contact_steps_per_s"].as_f64().unwrap() > 0.0);
    for bad in ["9x1", "2x17", "8x9", "3", "ax3"] {
        assert_rejected(&run(&["bench", "--flat-joints", bad]), "--flat-joints");
    }
    assert_rejected(
        &run(&["bench", "--flat-joints", "1x3", "--bonded"]),
        "--bonded",
    );
}

/// A triaxial test on a 12 × 24 mm cylinder at σ3 = 2 MPa (seed 1) hardens to a plateau
/// instead of dropping to 70 % of its peak; the plateau rule stops it there (1.53 % strain
/// measured), long before the 3 % strain limit. Checked from its own `stress_strain.csv`: the
/// peak rose by less than 1 % over the last 0.5 % of axial strain, and it is the summary's
/// σ1 peak, above the confinement.
#[test]
fn a_hardening_triaxial_stops_on_its_plateau() {
    let dir = temp_dir("plateau");
    let out = dir.join("tx");
    let o = gbdem()
        .args([
            "--threads",
            "2",
            "triaxial",
            "--quick",
            "--seed",
            "1",
            "--quiet",
        ])
        .args(["--confinement-mpa", "2"])
        .args(["--set", "specimen.quick.diameter_mm=12"])
        .args(["--set", "specimen.quick.height_mm=24"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let run = out.join("sigma3_2mpa");
    let s = json(&run.join("summary.json"));
    assert_eq!(s["stop_reason"], "Plateau", "{s}");
    let text = std::fs::read_to_string(run.join("stress_strain.csv")).unwrap();
    let rows: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], v[3])
        })
        .collect();
    let end = rows.last().unwrap().0;
    assert!(end < 3.0, "stopped at {end} % strain");
    let peak = rows.iter().map(|r| r.1).fold(f64::MIN, f64::max);
    let earlier = rows
        .iter()
        .filter(|r| r.0 <= end - 0.5)
        .map(|r| r.1)
        .fold(f64::MIN, f64::max);
    assert!(
        peak <= 1.01 * earlier,
        "peak {peak} MPa, 0.5 % earlier {earlier} MPa"
    );
    let sigma1 = s["peak_sigma1_mpa"].as_f64().unwrap();
    assert!((sigma1 - peak).abs() <= 1e-9 * peak, "{sigma1} vs {peak}");
    assert!(sigma1 > 2.0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// SIGTERM (what a batch scheduler sends at its time limit) stops a run as Ctrl-C does: the
/// state is saved, the exit code is 130, and `--resume` finishes the run from there.
#[test]
fn sigterm_saves_the_state_for_a_resume() {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let dir = temp_dir("sigterm");
    let out = dir.join("ucs");
    let mut child = gbdem()
        .args(["--threads", "1", "ucs", "--quick", "--quiet", "--out"])
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // wait until the loading has written its first history rows
    let frames = out.join("frames.bin");
    let t = Instant::now();
    while std::fs::metadata(&frames).map_or(0, |m| m.len()) == 0 {
        assert!(
            t.elapsed() < Duration::from_secs(300),
            "the loading never began"
        );
        assert!(child.try_wait().unwrap().is_none(), "the run ended first");
        std::thread::sleep(Duration::from_millis(50));
    }
    let pid = child.id().to_string();
    assert!(
        std::process::Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let done = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(130), "{err}");
    assert!(err.contains("the state is saved"), "{err}");
    assert!(out.join("checkpoint.gbdem").exists());
    assert!(!out.join("lab_summary.json").exists());
    let resumed = run(&["ucs", "--resume", out.to_str().unwrap(), "--quiet"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert!(out.join("lab_summary.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
