//! Studies on Slurm (docs/cluster.md), against a real single-node Slurm.
//!
//! * `slurm_runs_a_sweep_like_the_local_runner`: starts the local Slurm of
//!   `scripts/local-slurm.sh` (its own munged, slurmctld and slurmd on loopback), submits a
//!   4-case sweep (16 × 32 mm quick cylinders) with `gbdem sweep --slurm`, stops one case's
//!   gbdem with SIGTERM and warns another's batch shell of its time limit (USR1, what
//!   `--signal=B:USR1@…` sends), checks that both tasks requeue themselves and resume from
//!   the step they saved, waits for the array and the report job, and compares the tables,
//!   the fit and every case's files with a local run of the same sweep: identical but for the
//!   wall-clock seconds; then a 2-evaluation calibration as one job, whose
//!   `calibration.json` and `calibrated.toml` equal a local calibration's. Slurm is shut down (`scontrol shutdown`, munged stopped) also when
//!   the test fails, and no daemon may be left. It runs where `slurmctld` is on `PATH` or in
//!   `/usr/sbin` and the test runs as root; elsewhere it is skipped with a note, unless
//!   `GBDEM_REQUIRE_SLURM=1` (set by `.ci/run`), which makes a missing Slurm a failure.
//! * `slurm_dry_run_and_missing_sbatch`: `--slurm --dry-run` writes the scripts and submits
//!   nothing, for a sweep, a reproduction (its report job's `--report-only` command, run
//!   here, takes the reproduction's flags) and a calibration (one job on the CPUs of one
//!   evaluation); `--slurm` without `sbatch` on `PATH` and a bad `--time` are input errors
//!   (exit code 2).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use super::{assert_rejected, gbdem, stderr, temp_dir};

/// The sweep: 2 clay fractions × 2 seeds on 16 × 32 mm cylinders (about 12 s a case).
const SPEC: &str = r#"name = "slurm"
quick = true
set = ["specimen.quick.diameter_mm=16", "specimen.quick.height_mm=32"]
seeds = [1, 2]
[[parameter]]
key = "minerals.clay.fraction"
values = [0.3, 0.6]
"#;

/// A calibration of two evaluations on 12 × 24 mm cylinders (about 5 s each).
const CAL: &str = r#"quick = true
set = ["specimen.quick.diameter_mm=12", "specimen.quick.height_mm=24"]
seeds = [1]
budget = 2
[[parameter]]
key = "minerals.clay.pb_ten_mpa"
min = 5.0
max = 20.0
[targets]
ucs_mpa = 5.0
"#;

fn find_program(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([PathBuf::from("/usr/sbin"), PathBuf::from("/sbin")])
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// Whether the Slurm test can run here; `Err` says why not.
fn slurm_here() -> Result<(), String> {
    for p in [
        "slurmctld",
        "slurmd",
        "munged",
        "sbatch",
        "scontrol",
        "squeue",
    ] {
        if find_program(p).is_none() {
            return Err(format!(
                "{p} not found (apt-get install slurmctld slurmd slurm-client munge)"
            ));
        }
    }
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map_err(|e| e.to_string())?;
    if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
        return Err("not root (slurmd must start jobs as their user)".into());
    }
    Ok(())
}

/// The local Slurm of `scripts/local-slurm.sh`, stopped when dropped.
struct LocalSlurm {
    dir: PathBuf,
    script: PathBuf,
}

impl LocalSlurm {
    fn start(dir: PathBuf) -> LocalSlurm {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/local-slurm.sh");
        // the guard exists before anything starts, so a failed start is cleaned up too
        let slurm = LocalSlurm { dir, script };
        let port = 17000 + (std::process::id() % 1000) as u16 * 2;
        let out = Command::new("bash")
            .arg(&slurm.script)
            .arg("start")
            .arg(&slurm.dir)
            .env("SLURMCTLD_PORT", port.to_string())
            .env("SLURMD_PORT", (port + 1).to_string())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "local-slurm.sh start failed: {}{}",
            String::from_utf8_lossy(&out.stdout),
            stderr(&out)
        );
        slurm
    }

    fn conf(&self) -> PathBuf {
        self.dir.join("slurm.conf")
    }

    /// A Slurm client command on this cluster.
    fn client(&self, program: &str, args: &[&str]) -> Output {
        Command::new(program)
            .args(args)
            .env("SLURM_CONF", self.conf())
            .output()
            .unwrap()
    }

    /// The pids of its daemons.
    fn pids(&self) -> Vec<(String, u32)> {
        ["slurmctld", "slurmd", "munged"]
            .iter()
            .filter_map(|d| {
                let text = std::fs::read_to_string(self.dir.join(format!("{d}.pid"))).ok()?;
                Some((d.to_string(), text.trim().parse().ok()?))
            })
            .collect()
    }

    fn stop(&self) -> Output {
        Command::new("bash")
            .arg(&self.script)
            .arg("stop")
            .arg(&self.dir)
            .output()
            .unwrap()
    }
}

impl Drop for LocalSlurm {
    fn drop(&mut self) {
        let _ = self.stop();
    }
}

/// Whether process `pid` still runs (a zombie does not).
fn running(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => !stat
            .rsplit_once(')')
            .is_some_and(|(_, rest)| rest.trim_start().starts_with('Z')),
        Err(_) => false,
    }
}

fn wait_for(what: &str, limit: Duration, mut ok: impl FnMut() -> bool) {
    let t = Instant::now();
    while !ok() {
        assert!(t.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(200));
    }
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_default()
}

/// A CSV file without its wall-clock columns (the only numbers two runs of a case do not
/// share).
fn without_wall_time(p: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let rows: Vec<Vec<String>> = text
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let keep: Vec<bool> = rows[0]
        .iter()
        .map(|h| !h.contains("wall_seconds"))
        .collect();
    assert!(
        keep.iter().any(|k| !k),
        "{}: no wall_seconds column",
        p.display()
    );
    rows.iter()
        .map(|r| {
            r.iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(v, _)| v.clone())
                .collect()
        })
        .collect()
}

fn summary_without_wall_time(dir: &Path) -> serde_json::Value {
    let mut v = super::json(&dir.join("summary.json"));
    assert!(v.as_object_mut().unwrap().remove("wall_seconds").is_some());
    v
}

/// The step at which the case log says the case was interrupted, and the step it resumed at.
fn interrupted_and_resumed(log: &str) -> (u64, u64) {
    let after = |needle: &str| -> u64 {
        let at = log
            .find(needle)
            .unwrap_or_else(|| panic!("no {needle:?} in the log:\n{log}"));
        log[at + needle.len()..]
            .split(|c: char| !c.is_ascii_digit())
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    (
        after("interrupted at step "),
        after("resuming from the checkpoint at step "),
    )
}

#[test]
fn slurm_runs_a_sweep_like_the_local_runner() {
    if let Err(why) = slurm_here() {
        assert!(
            std::env::var("GBDEM_REQUIRE_SLURM").as_deref() != Ok("1"),
            "GBDEM_REQUIRE_SLURM=1 but the Slurm test cannot run: {why}"
        );
        eprintln!("skipped: {why}");
        return;
    }
    let t0 = Instant::now();
    let dir = temp_dir("slurm");
    let spec = dir.join("sweep.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let slurm = LocalSlurm::start(dir.join("slurm"));
    let daemons = slurm.pids();
    assert_eq!(daemons.len(), 3, "{daemons:?}");
    eprintln!("local Slurm up in {:.1} s", t0.elapsed().as_secs_f64());

    // submit: the array of the 4 cases (2 at a time), then the report
    let out = dir.join("out");
    let submit = gbdem()
        .current_dir(&dir)
        .env("SLURM_CONF", slurm.conf())
        .args(["sweep", "sweep.toml", "--out", "out", "--slurm"])
        .args(["--max-running", "2", "--time", "10"])
        .output()
        .unwrap();
    assert!(submit.status.success(), "{}", stderr(&submit));
    let array = String::from_utf8_lossy(&submit.stdout).trim().to_string();
    assert!(array.parse::<u64>().is_ok(), "no job id: {array:?}");
    eprintln!("{}", stderr(&submit));
    let script = read(&out.join("slurm/cases.sbatch"));
    for line in [
        "#SBATCH --array=0-3%2",
        "#SBATCH --signal=B:USR1@120",
        "#SBATCH --requeue",
        "#SBATCH --time=10",
    ] {
        assert!(
            script.lines().any(|l| l == line),
            "{line} missing:\n{script}"
        );
    }
    let jobs = super::json(&out.join("slurm/jobs.json"));
    assert_eq!(jobs["cases"], array.as_str());
    let report_job = jobs["report"].as_str().unwrap().to_string();

    let log = |k: usize| out.join(format!("slurm/logs/case-{k}.out"));
    let case_dir = |k: usize| {
        let (h, s) = [("0.3", 1), ("0.3", 2), ("0.6", 1), ("0.6", 2)][k];
        out.join(format!("cases/minerals.clay.fraction={h}/seed{s}"))
    };
    let limit = Duration::from_secs(240);
    // a case is loading once it writes snapshot frames (its genesis is over)
    let loading =
        |k: usize| std::fs::metadata(case_dir(k).join("frames.bin")).is_ok_and(|m| m.len() > 0);
    let pending_begin = |k: usize| {
        let q = slurm.client(
            "squeue",
            &["-h", "-j", &format!("{array}_{k}"), "-o", "%t %r"],
        );
        String::from_utf8_lossy(&q.stdout).contains("PD BeginTime")
    };
    // case 0: its gbdem gets SIGTERM while it loads (a kill from outside Slurm's job control)
    wait_for("case 0 to load", limit, || {
        read(&log(0)).contains("gbdem: pid ") && loading(0)
    });
    let text = read(&log(0));
    let pid = text
        .split("gbdem: pid ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .unwrap()
        .to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    // case 1: its batch shell gets the warning of the time limit (USR1) while it loads, by
    // the task's own job id, once the array is calm (case 0 requeued, case 2 started in its
    // place): Slurm 22.05 delivers the signal but answers "Job can not be altered now" when
    // a task of a throttled array is in transition, and scancel then retries until it gives
    // up; so what counts is that the signal arrived
    wait_for("case 0's requeue", limit, || pending_begin(0));
    wait_for("case 2 to start", limit, || {
        read(&log(2)).contains("generating the")
    });
    std::thread::sleep(Duration::from_secs(1));
    assert!(
        loading(1) && !case_dir(1).join("lab_summary.json").exists(),
        "case 1 is not loading"
    );
    let text = read(&log(1));
    let task_job = text
        .split(", job ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .unwrap()
        .to_string();
    let warn = slurm.client("scancel", &["--signal=USR1", "--batch", &task_job]);
    if !warn.status.success() {
        assert!(
            read(&log(1)).contains("(warned of the time limit: 1)"),
            "the warning did not arrive: {}",
            stderr(&warn)
        );
        eprintln!("scancel: {} (the signal arrived)", stderr(&warn).trim());
    }
    // both requeue themselves; Slurm holds a requeued job back for about two minutes
    // (BeginTime), which the test lifts
    for k in [0, 1] {
        wait_for("the requeue", limit, || pending_begin(k));
        let up = slurm.client(
            "scontrol",
            &["update", &format!("JobId={array}_{k}"), "StartTime=now"],
        );
        assert!(up.status.success(), "{}", stderr(&up));
    }
    wait_for("the array and the report job", limit, || {
        let q = slurm.client("squeue", &["-h", "-j", &format!("{array},{report_job}")]);
        q.status.success() && q.stdout.is_empty()
    });
    let slurm_seconds = t0.elapsed().as_secs_f64();

    // the two stopped cases saved their state, were requeued and resumed from it
    for k in [0, 1] {
        let text = read(&log(k));
        eprintln!("--- case {k}:\n{text}");
        assert!(text.contains("ended with exit code 130"), "{text}");
        // case 0 was not warned (a SIGTERM from outside), case 1 was (USR1)
        assert!(
            text.contains(&format!(
                "requeueing {array}_{k} (warned of the time limit: {k})"
            )),
            "{text}"
        );
        assert!(text.contains("restart 1"), "{text}");
        let (stopped, resumed) = interrupted_and_resumed(&text);
        assert_eq!(stopped, resumed, "{text}");
        let summary = super::json(&case_dir(k).join("summary.json"));
        let steps = |key: &str| summary[key].as_u64().unwrap();
        let load_from = steps("steps") - steps("load_steps");
        assert!(
            stopped > load_from,
            "case {k} stopped at step {stopped}, before its loading began (step {load_from})"
        );
        eprintln!(
            "case {k}: stopped and resumed at step {stopped} (loading from step {load_from} to {})",
            steps("steps")
        );
        let last = text
            .lines()
            .rfind(|l| l.contains("ended with exit code"))
            .unwrap();
        assert!(
            last.contains(&format!("case {k} ended with exit code 0 ")),
            "{text}"
        );
    }
    for k in [2, 3] {
        let text = read(&log(k));
        assert!(text.contains("ended with exit code 0"), "{text}");
        assert!(!text.contains("requeueing"), "{text}");
    }
    let report = read(&out.join("slurm/logs/report.out"));
    eprintln!("--- report:\n{report}");
    assert!(
        report.contains("sweep.csv, points.csv, fits.json"),
        "{report}"
    );
    let status = gbdem()
        .args(["study", "status", out.to_str().unwrap()])
        .output()
        .unwrap();
    let listed = String::from_utf8_lossy(&status.stdout);
    assert_eq!(listed.matches("\tfinished\t").count(), 4, "{listed}");
    assert!(stderr(&status).contains(&format!("cases job {array}")));

    // a calibration as one job (2 evaluations of one 12 × 24 mm UCS run)
    std::fs::write(dir.join("cal.toml"), CAL).unwrap();
    let cal = gbdem()
        .current_dir(&dir)
        .env("SLURM_CONF", slurm.conf())
        .args([
            "calibrate",
            "cal.toml",
            "--out",
            "cal",
            "--slurm",
            "--time",
            "10",
        ])
        .output()
        .unwrap();
    assert!(cal.status.success(), "{}", stderr(&cal));
    let cal_job = String::from_utf8_lossy(&cal.stdout).trim().to_string();
    wait_for("the calibration job", limit, || {
        let q = slurm.client("squeue", &["-h", "-j", &cal_job]);
        q.status.success() && q.stdout.is_empty()
    });
    let cal_log = read(&dir.join("cal/slurm/logs/job.out"));
    eprintln!("--- calibration job:\n{cal_log}");
    assert!(
        cal_log.contains("study ended with exit code 0"),
        "{cal_log}"
    );

    // Slurm down, no daemon left
    let stop = slurm.stop();
    assert!(stop.status.success(), "{}", stderr(&stop));
    wait_for("the daemons to end", Duration::from_secs(20), || {
        daemons.iter().all(|(_, pid)| !running(*pid))
    });

    // the same sweep by the local runner: the same tables, fit and case files
    let t = Instant::now();
    let local = gbdem()
        .current_dir(&dir)
        .args(["--threads", "2", "sweep", "sweep.toml", "--out", "local"])
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(local.status.success(), "{}", stderr(&local));
    let local_seconds = t.elapsed().as_secs_f64();
    let local = dir.join("local");
    for f in ["sweep.csv", "points.csv"] {
        assert_eq!(
            without_wall_time(&out.join(f)),
            without_wall_time(&local.join(f)),
            "{f}"
        );
    }
    for f in ["fits.json", "fit_ucs_mpa.png"] {
        assert_eq!(
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(local.join(f)).unwrap(),
            "{f}"
        );
    }
    let local_cal = gbdem()
        .current_dir(&dir)
        .args([
            "--threads",
            "1",
            "calibrate",
            "cal.toml",
            "--out",
            "local-cal",
        ])
        .output()
        .unwrap();
    assert!(local_cal.status.success(), "{}", stderr(&local_cal));
    for f in ["calibration.json", "calibrated.toml"] {
        assert_eq!(
            read(&dir.join("cal").join(f)),
            read(&dir.join("local-cal").join(f)),
            "calibration: {f}"
        );
    }
    for k in 0..4 {
        let (a, b) = (
            case_dir(k),
            local.join(case_dir(k).strip_prefix(&out).unwrap()),
        );
        assert_eq!(summary_without_wall_time(&a), summary_without_wall_time(&b));
        for f in [
            "lab_summary.json",
            "stress_strain.csv",
            "history.csv",
            "cracks.csv",
        ] {
            assert_eq!(
                std::fs::read(a.join(f)).unwrap(),
                std::fs::read(b.join(f)).unwrap(),
                "case {k}: {f}"
            );
        }
    }
    eprintln!(
        "4 cases through Slurm (2 stopped, requeued, resumed) and the report: {slurm_seconds:.1} s; the local sweep: {local_seconds:.1} s; the Slurm results equal the local ones (but for the wall-clock seconds); the calibration job's result equals the local one; whole test {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    drop(slurm);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Run the report script's command (its `exec` line) here; it must succeed.
fn run_report_line(script: &Path) {
    let text = read(script);
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("exec "))
        .unwrap_or_else(|| panic!("no exec line in\n{text}"));
    let out = Command::new("bash").args(["-c", line]).output().unwrap();
    assert!(out.status.success(), "{line}: {}", stderr(&out));
}

#[test]
fn slurm_dry_run_and_missing_sbatch() {
    let dir = temp_dir("slurm-dry");
    std::fs::write(dir.join("sweep.toml"), SPEC).unwrap();
    let dry = gbdem()
        .current_dir(&dir)
        .args([
            "sweep",
            "sweep.toml",
            "--out",
            "out",
            "--slurm",
            "--dry-run",
        ])
        .args(["--partition", "short", "--threads-per-case", "2"])
        .output()
        .unwrap();
    assert!(dry.status.success(), "{}", stderr(&dry));
    assert!(stderr(&dry).contains("dry run, nothing submitted"));
    let script = read(&dir.join("out/slurm/cases.sbatch"));
    for line in [
        "#SBATCH --partition=short",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --array=0-3",
    ] {
        assert!(
            script.lines().any(|l| l == line),
            "{line} missing:\n{script}"
        );
    }
    assert!(
        dir.join("out/slurm/report.sbatch").exists() && dir.join("out/slurm/submit.sh").exists()
    );
    assert!(!dir.join("out/slurm/jobs.json").exists());
    assert!(dir.join("out/cases.json").exists() && !dir.join("out/cases").exists());
    // the report job's command works here: the tables of a sweep with no case finished
    run_report_line(&dir.join("out/slurm/report.sbatch"));
    let csv = read(&dir.join("out/sweep.csv"));
    assert_eq!(csv.lines().count(), 5, "{csv}");
    // a reproduction: its runs as the array, its --report-only with the same flags after it
    let repro = gbdem()
        .current_dir(&dir)
        .args([
            "reproduce",
            "--out",
            "repro",
            "--only",
            "table1",
            "--seeds",
            "1",
        ])
        .args([
            "--set",
            "loading.max_axial_strain=0.01",
            "--slurm",
            "--dry-run",
        ])
        .output()
        .unwrap();
    assert!(repro.status.success(), "{}", stderr(&repro));
    let runs = super::json(&dir.join("repro/cases.json"))["cases"]
        .as_array()
        .unwrap()
        .len();
    let script = read(&dir.join("repro/slurm/cases.sbatch"));
    let array = format!("#SBATCH --array=0-{}", runs - 1);
    assert!(
        script.lines().any(|l| l == array),
        "{array} missing:\n{script}"
    );
    let report = read(&dir.join("repro/slurm/report.sbatch"));
    assert!(
        report.contains(" reproduce --out ")
            && report.contains("--set loading.max_axial_strain=0.01 --only table1 --report-only"),
        "{report}"
    );
    run_report_line(&dir.join("repro/slurm/report.sbatch"));
    assert!(dir.join("repro/report-partial.md").exists());
    // a calibration: one job on the CPUs of one evaluation's runs (2 seeds × UCS here)
    std::fs::write(
        dir.join("cal.toml"),
        "quick = true\nseeds = [1, 2]\nbudget = 3\n[[parameter]]\nkey = \"minerals.clay.pb_ten_mpa\"\nmin = 5.0\nmax = 20.0\n[targets]\nucs_mpa = 5.0\n",
    )
    .unwrap();
    let cal = gbdem()
        .current_dir(&dir)
        .args([
            "calibrate",
            "cal.toml",
            "--out",
            "cal",
            "--slurm",
            "--dry-run",
        ])
        .args(["--time", "4:00:00"])
        .output()
        .unwrap();
    assert!(cal.status.success(), "{}", stderr(&cal));
    let job = read(&dir.join("cal/slurm/job.sbatch"));
    for line in [
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --time=4:00:00",
        "#SBATCH --requeue",
    ] {
        assert!(job.lines().any(|l| l == line), "{line} missing:\n{job}");
    }
    assert!(
        job.contains(" --threads 2 calibrate ") && job.contains("--threads-per-case 1 &"),
        "{job}"
    );
    // no sbatch on PATH
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let none = gbdem()
        .current_dir(&dir)
        .env("PATH", &empty)
        .args(["sweep", "sweep.toml", "--out", "out", "--slurm"])
        .output()
        .unwrap();
    assert_rejected(&none, "sbatch was not found on PATH");
    let bad = gbdem()
        .current_dir(&dir)
        .args([
            "sweep",
            "sweep.toml",
            "--out",
            "out",
            "--slurm",
            "--dry-run",
        ])
        .args(["--time", "2h"])
        .output()
        .unwrap();
    assert_rejected(&bad, "--time \"2h\": expected a Slurm time limit");
    let _ = std::fs::remove_dir_all(&dir);
}
