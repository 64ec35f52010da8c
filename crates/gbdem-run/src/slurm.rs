//! Running a study on a Slurm cluster: the batch scripts of a study folder and their
//! submission with `sbatch`.
//!
//! A study with a case list (`cases.json`: a sweep or the reproduction) becomes an array job,
//! one task per case (`gbdem case run DIR --index $SLURM_ARRAY_TASK_ID`, at most
//! `--max-running` at once), and a report job that depends on the whole array
//! (`afterany`: it runs once every task has ended, however) and writes the study's tables and
//! report from the case folders without running anything. A calibration is one job: its
//! evaluations are decided one after another, and each one's lab runs run in that job's
//! allocation.
//!
//! Time limits: each job asks Slurm for `USR1` to its batch shell [`warning_seconds`] before
//! its limit (`--signal=B:USR1@S`). The script then sends `SIGTERM` to gbdem, which saves the
//! run's state and exits with 130, and the script requeues its own task, which resumes from
//! that state. A gbdem that exits with 130 for another reason (a `SIGTERM` from anyone but
//! Slurm's job control) is requeued the same way. A `SIGTERM` to the batch shell itself
//! (`scancel`, the time limit reached, preemption) is passed on to gbdem, which saves its
//! state, and the script does not requeue: a cancelled job stays cancelled, and Slurm itself
//! requeues a preempted or node-failed one (`--requeue`).
//!
//! Everything lands in the study folder: the scripts and `submit.sh` in `slurm/`, the job ids
//! in `slurm/jobs.json`, one log per case in `slurm/logs/case-N.out` (appended over requeues).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::error::input;

/// The folder of a study that holds its Slurm scripts and logs.
pub const SLURM_DIR: &str = "slurm";

/// The file of the submitted job ids, in [`SLURM_DIR`].
pub const JOBS_FILE: &str = "jobs.json";

/// Seconds before the time limit at which a job is told to save its state, unless the limit
/// is short (then a quarter of it, at least 10 s).
pub const WARNING_SECONDS: u64 = 120;

/// How to submit: the `sbatch` options and the program.
#[derive(Clone, Debug, PartialEq)]
pub struct SlurmOptions {
    /// The gbdem binary the jobs run (an absolute path; on a cluster it must be on a file
    /// system the compute nodes see).
    pub program: PathBuf,
    /// The folder the jobs start in (`--chdir`; relative paths of the study resolve from it).
    pub workdir: PathBuf,
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` of each job, in a Slurm time format (`MM`, `MM:SS`, `HH:MM:SS`, `D-HH`,
    /// `D-HH:MM`, `D-HH:MM:SS`).
    pub time: Option<String>,
    /// At most this many array tasks at once (`%M`).
    pub max_running: Option<usize>,
    /// Threads of each case (`--cpus-per-task` and gbdem's `--threads`).
    pub threads_per_case: usize,
    /// Write the scripts and submit nothing.
    pub dry_run: bool,
}

impl SlurmOptions {
    /// The options of jobs that run this very program from the current folder:
    /// `(partition, time, max_running)`, the threads of each case, and whether it is a dry run.
    pub fn for_this_program(
        (partition, time, max_running): (Option<String>, Option<String>, Option<usize>),
        threads_per_case: usize,
        dry_run: bool,
    ) -> Result<SlurmOptions> {
        Ok(SlurmOptions {
            program: std::env::current_exe().context("finding the gbdem binary")?,
            workdir: std::env::current_dir().context("finding the current folder")?,
            partition,
            time,
            max_running,
            threads_per_case,
            dry_run,
        })
    }
}

/// What a study submits.
#[derive(Clone, Debug, PartialEq)]
pub enum Work {
    /// The cases of the study's case list with these indices as an array job, then the
    /// report (`report`: the gbdem arguments that write it from the case folders).
    Cases {
        /// The case indices to run (those not finished yet).
        indices: Vec<usize>,
        /// The report command's arguments (after the program).
        report: Vec<String>,
    },
    /// One job running one gbdem command on `cpus` CPUs.
    Single {
        /// The command's arguments (after the program and `--threads`).
        command: Vec<String>,
        /// CPUs of the job (`--cpus-per-task`, gbdem's `--threads`).
        cpus: usize,
    },
}

/// A study to submit.
#[derive(Clone, Debug, PartialEq)]
pub struct Submission {
    /// Job-name stem (the study's name).
    pub name: String,
    /// The study folder (absolute).
    pub study_dir: PathBuf,
    /// What to run.
    pub work: Work,
}

/// The ids of a study's jobs, as `slurm/jobs.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SlurmJobs {
    /// The array job of the cases (`None`: every case had finished, or a single job).
    pub cases: Option<String>,
    /// The array's task indices (`0-3,7`).
    pub array: Option<String>,
    /// The report job.
    pub report: Option<String>,
    /// The single job (a calibration).
    pub single: Option<String>,
}

/// What [`submit`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct Submitted {
    /// The scripts written (the batch scripts, then `submit.sh`).
    pub scripts: Vec<PathBuf>,
    /// The job ids (all `None` for a dry run).
    pub jobs: SlurmJobs,
    /// The folder of the logs.
    pub logs: PathBuf,
}

impl Submitted {
    /// The id of the first job submitted (the cases' array, else the report or the single
    /// job); `None` for a dry run.
    pub fn first_job(&self) -> Option<&str> {
        let j = &self.jobs;
        j.cases
            .as_deref()
            .or(j.single.as_deref())
            .or(j.report.as_deref())
    }

    /// What was written and submitted, line by line, for the user (`what`: the command).
    pub fn describe(&self, what: &str) -> Vec<String> {
        let mut lines: Vec<String> = self
            .scripts
            .iter()
            .map(|p| format!("wrote {}", p.display()))
            .collect();
        let jobs: Vec<String> = [
            ("cases", &self.jobs.cases),
            ("report", &self.jobs.report),
            ("job", &self.jobs.single),
        ]
        .iter()
        .filter_map(|(k, id)| id.as_ref().map(|id| format!("{k} {id}")))
        .collect();
        lines.push(if jobs.is_empty() {
            format!("{what}: dry run, nothing submitted (submit with the submit.sh above)")
        } else {
            format!(
                "{what}: submitted ({}); logs in {}; `gbdem study status` or `squeue` to follow",
                jobs.join(", "),
                self.logs.display()
            )
        });
        lines
    }
}

/// The seconds of a Slurm time limit, or an input error naming `--time` and the formats.
pub fn parse_time(text: &str) -> Result<u64> {
    let bad = || {
        input(format!(
            "--time {text:?}: expected a Slurm time limit: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS (e.g. 90 or 1:30:00 or 2-00:00:00)"
        ))
    };
    let num = |s: &str| -> Result<u64> {
        if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        s.parse().map_err(|_| bad())
    };
    let (days, rest) = match text.split_once('-') {
        Some((d, r)) => (Some(num(d)?), r),
        None => (None, text),
    };
    let parts: Vec<u64> = rest.split(':').map(num).collect::<Result<_>>()?;
    let secs = match (days, parts.as_slice()) {
        (None, [m]) => m * 60,
        (None, [m, s]) => m * 60 + s,
        (None, [h, m, s]) => h * 3600 + m * 60 + s,
        (Some(d), [h]) => d * 86_400 + h * 3600,
        (Some(d), [h, m]) => d * 86_400 + h * 3600 + m * 60,
        (Some(d), [h, m, s]) => d * 86_400 + h * 3600 + m * 60 + s,
        _ => return Err(bad()),
    };
    if secs == 0 {
        return Err(input(format!(
            "--time {text:?}: expected a time limit above zero"
        )));
    }
    Ok(secs)
}

/// Seconds before the limit `time` (if any) at which a job is warned: [`WARNING_SECONDS`],
/// or a quarter of a short limit (at least 10 s).
pub fn warning_seconds(time: Option<&str>) -> Result<u64> {
    Ok(match time {
        Some(t) => WARNING_SECONDS.min((parse_time(t)? / 4).max(10)),
        None => WARNING_SECONDS,
    })
}

/// The array of the indices (sorted, each once) in Slurm's compact form, with `%M`:
/// `[0, 1, 2, 5]`, `Some(2)` → `0-2,5%2`.
pub fn array_spec(indices: &[usize], max_running: Option<usize>) -> String {
    let mut parts = Vec::new();
    let mut k = 0;
    while k < indices.len() {
        let start = indices[k];
        let mut end = start;
        while k + 1 < indices.len() && indices[k + 1] == end + 1 {
            k += 1;
            end = indices[k];
        }
        parts.push(if end == start {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        k += 1;
    }
    let mut spec = parts.join(",");
    if let Some(m) = max_running {
        spec.push_str(&format!("%{m}"));
    }
    spec
}

/// `s` quoted for bash (single quotes; a single quote inside as `'\''`), bare when it is
/// made of safe characters only.
pub fn quote(s: &str) -> String {
    let safe = !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-_./=:,+%@".contains(&b));
    if safe {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

fn command_line(program: &Path, args: &[String]) -> String {
    std::iter::once(quote(&program.to_string_lossy()))
        .chain(args.iter().map(|a| quote(a)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A job name Slurm shows in full: the name's letters, digits, `-`, `_` and `.`.
fn job_name(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The `#SBATCH` lines every job shares.
fn common_header(opts: &SlurmOptions, name: &str, cpus: usize, output: &Path) -> Vec<String> {
    let mut h = vec![
        "#!/bin/bash".to_string(),
        format!("#SBATCH --job-name={}", job_name(name)),
        "#SBATCH --ntasks=1".to_string(),
        format!("#SBATCH --cpus-per-task={cpus}"),
    ];
    if let Some(p) = &opts.partition {
        h.push(format!("#SBATCH --partition={p}"));
    }
    if let Some(t) = &opts.time {
        h.push(format!("#SBATCH --time={t}"));
    }
    h.push(format!(
        "#SBATCH --chdir={}",
        quote(&opts.workdir.to_string_lossy())
    ));
    h.push(format!(
        "#SBATCH --output={}",
        quote(&output.to_string_lossy())
    ));
    h.push("#SBATCH --open-mode=append".to_string());
    h
}

/// The body that runs `command` so that the time-limit warning (USR1) saves its state and
/// requeues the job `requeue` (a shell word), and a SIGTERM to the script is passed on.
fn guarded_run(command: &str, what: &str, requeue: &str) -> String {
    let shown = requeue.replace('"', "");
    format!(
        r#"echo "gbdem: {what}, job $SLURM_JOB_ID on $(hostname), start $(date -u +%Y-%m-%dT%H:%M:%SZ), restart ${{SLURM_RESTART_COUNT:-0}}"
warned=0
cancelled=0
{command} &
pid=$!
echo "gbdem: pid $pid"
# the warning before the time limit: gbdem saves its state (exit 130), the job is requeued
trap 'warned=1; kill -TERM "$pid" 2>/dev/null' USR1
# scancel, the limit itself, preemption: gbdem saves its state; no requeue from here
trap 'cancelled=1; kill -TERM "$pid" 2>/dev/null' TERM
while :; do
    wait "$pid"
    rc=$?
    kill -0 "$pid" 2>/dev/null || break
done
echo "gbdem: {what} ended with exit code $rc at $(date -u +%Y-%m-%dT%H:%M:%SZ)"
if [ "$rc" -eq 130 ] && [ "$cancelled" -eq 0 ]; then
    # 130: stopped with its state saved; run it again from that state
    echo "gbdem: requeueing {shown} (warned of the time limit: $warned)"
    scontrol requeue {requeue}
fi
exit "$rc"
"#
    )
}

/// The array script of the cases: one task per case of the case list.
pub fn case_script(sub: &Submission, opts: &SlurmOptions, indices: &[usize]) -> Result<String> {
    let warn = warning_seconds(opts.time.as_deref())?;
    let logs = sub.study_dir.join(SLURM_DIR).join("logs");
    let mut lines = common_header(
        opts,
        &format!("gbdem-{}", sub.name),
        opts.threads_per_case,
        &logs.join("case-%a.out"),
    );
    lines.push(format!(
        "#SBATCH --array={}",
        array_spec(indices, opts.max_running)
    ));
    lines.push(format!("#SBATCH --signal=B:USR1@{warn}"));
    lines.push("#SBATCH --requeue".to_string());
    lines.push(String::new());
    lines.push(format!(
        "# The cases of the study {} (cases.json), one per array task: written by gbdem {}.",
        sub.study_dir.display(),
        crate::folder::version()
    ));
    lines.push(
        "# A case resumes from its saved state when its task is requeued or submitted again."
            .to_string(),
    );
    let command = command_line(
        &opts.program,
        &[
            "--threads".into(),
            opts.threads_per_case.to_string(),
            "case".into(),
            "run".into(),
            sub.study_dir.to_string_lossy().into_owned(),
            "--index".into(),
            "${SLURM_ARRAY_TASK_ID}".into(),
        ],
    )
    // the index is the shell's, not a literal
    .replace("'${SLURM_ARRAY_TASK_ID}'", "\"$SLURM_ARRAY_TASK_ID\"");
    lines.push(guarded_run(
        &command,
        "case $SLURM_ARRAY_TASK_ID",
        "\"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"",
    ));
    Ok(lines.join("\n"))
}

/// The report job's script: the study's report from its case folders (nothing runs).
pub fn report_script(sub: &Submission, opts: &SlurmOptions, report: &[String]) -> String {
    let logs = sub.study_dir.join(SLURM_DIR).join("logs");
    let mut lines = common_header(
        opts,
        &format!("gbdem-{}-report", sub.name),
        1,
        &logs.join("report.out"),
    );
    lines.push(String::new());
    lines.push(format!(
        "# The report of the study {} from its finished cases (runs none): written by gbdem {}.",
        sub.study_dir.display(),
        crate::folder::version()
    ));
    lines.push(
        "echo \"gbdem: report, job $SLURM_JOB_ID, start $(date -u +%Y-%m-%dT%H:%M:%SZ)\""
            .to_string(),
    );
    let mut args = vec!["--threads".to_string(), "1".to_string()];
    args.extend(report.iter().cloned());
    lines.push(format!("exec {}", command_line(&opts.program, &args)));
    lines.push(String::new());
    lines.join("\n")
}

/// The script of a single job running `command` on `cpus` threads.
pub fn single_script(
    sub: &Submission,
    opts: &SlurmOptions,
    command: &[String],
    cpus: usize,
) -> Result<String> {
    let warn = warning_seconds(opts.time.as_deref())?;
    let logs = sub.study_dir.join(SLURM_DIR).join("logs");
    let mut lines = common_header(
        opts,
        &format!("gbdem-{}", sub.name),
        cpus,
        &logs.join("job.out"),
    );
    lines.push(format!("#SBATCH --signal=B:USR1@{warn}"));
    lines.push("#SBATCH --requeue".to_string());
    lines.push(String::new());
    lines.push(format!(
        "# The study {} in one job: written by gbdem {}. Run again (requeued or submitted",
        sub.study_dir.display(),
        crate::folder::version()
    ));
    lines.push("# again), it continues from what it has saved.".to_string());
    let mut args = vec!["--threads".to_string(), cpus.to_string()];
    args.extend(command.iter().cloned());
    lines.push(guarded_run(
        &command_line(&opts.program, &args),
        "study",
        "\"$SLURM_JOB_ID\"",
    ));
    Ok(lines.join("\n"))
}

/// `submit.sh`: the same `sbatch` calls as [`submit`] makes, for a dry run submitted by hand.
fn submit_script(scripts: &[PathBuf], work: &Work) -> String {
    let q = |p: &PathBuf| quote(&p.to_string_lossy());
    let mut s = String::from(
        "#!/bin/bash\n# Submits the study's jobs as `gbdem … --slurm` does (written by gbdem).\nset -euo pipefail\n",
    );
    match work {
        Work::Cases { indices, .. } if !indices.is_empty() => {
            s.push_str(&format!(
                "cases=$(sbatch --parsable {})\ncases=${{cases%%;*}}\n",
                q(&scripts[0])
            ));
            s.push_str(&format!(
                "report=$(sbatch --parsable --dependency=afterany:\"$cases\" {})\n",
                q(&scripts[1])
            ));
            s.push_str("echo \"cases: job $cases; report: job ${report%%;*}\"\n");
        }
        Work::Cases { .. } => {
            s.push_str(&format!("sbatch --parsable {}\n", q(&scripts[0])));
        }
        Work::Single { .. } => {
            s.push_str(&format!("sbatch --parsable {}\n", q(&scripts[0])));
        }
    }
    s
}

/// `program` on `PATH`, if it is there.
fn on_path(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(program))
        .find(|p| p.is_file())
}

/// `sbatch --parsable ARGS`: the job id.
fn sbatch(sbatch: &Path, args: &[String]) -> Result<String> {
    let out = Command::new(sbatch)
        .arg("--parsable")
        .args(args)
        .output()
        .with_context(|| format!("running {}", sbatch.display()))?;
    if !out.status.success() {
        anyhow::bail!(
            "sbatch {} failed ({}): {}",
            args.join(" "),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        anyhow::bail!(
            "sbatch {}: no job id in its output {text:?}",
            args.join(" ")
        );
    }
    Ok(id)
}

/// Write the study's scripts into `STUDY/slurm/` and, unless it is a dry run, submit them:
/// the array of the cases, then the report depending on it (`afterany`), or the single job.
/// Without `sbatch` on `PATH` (and not a dry run) this is an input error.
pub fn submit(sub: &Submission, opts: &SlurmOptions) -> Result<Submitted> {
    if opts.threads_per_case == 0 {
        return Err(input("--threads-per-case must be at least 1"));
    }
    if opts.max_running == Some(0) {
        return Err(input("--max-running must be at least 1"));
    }
    warning_seconds(opts.time.as_deref())?;
    if let Some(p) = &opts.partition
        && (p.is_empty()
            || !p
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"-_.,".contains(&b)))
    {
        return Err(input(format!(
            "--partition {p:?}: expected a Slurm partition name (letters, digits, '-', '_', '.'; several separated by ',')"
        )));
    }
    let sbatch_path = if opts.dry_run {
        None
    } else {
        Some(on_path("sbatch").ok_or_else(|| {
            input(
                "--slurm: sbatch was not found on PATH; submit from a Slurm login node, or add \
                 --dry-run to write the batch scripts only",
            )
        })?)
    };
    let dir = sub.study_dir.join(SLURM_DIR);
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs).with_context(|| format!("creating {}", logs.display()))?;
    let mut scripts = Vec::new();
    let mut write = |name: &str, text: String| -> Result<()> {
        let path = dir.join(name);
        gbdem_output::atomic::write_atomic(&path, text.as_bytes())?;
        scripts.push(path);
        Ok(())
    };
    match &sub.work {
        Work::Cases { indices, report } => {
            if !indices.is_empty() {
                write("cases.sbatch", case_script(sub, opts, indices)?)?;
            }
            write("report.sbatch", report_script(sub, opts, report))?;
        }
        Work::Single { command, cpus } => {
            write("job.sbatch", single_script(sub, opts, command, *cpus)?)?;
        }
    }
    let submit_text = submit_script(&scripts, &sub.work);
    let submit_path = dir.join("submit.sh");
    gbdem_output::atomic::write_atomic(&submit_path, submit_text.as_bytes())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&submit_path, std::fs::Permissions::from_mode(0o755))?;
    }
    let mut jobs = SlurmJobs::default();
    if let Some(sb) = sbatch_path {
        let arg = |p: &PathBuf| p.to_string_lossy().into_owned();
        match &sub.work {
            Work::Cases { indices, .. } if !indices.is_empty() => {
                let cases = sbatch(&sb, &[arg(&scripts[0])])?;
                jobs.array = Some(array_spec(indices, None));
                jobs.cases = Some(cases.clone());
                jobs.report = Some(sbatch(
                    &sb,
                    &[format!("--dependency=afterany:{cases}"), arg(&scripts[1])],
                )?);
            }
            Work::Cases { .. } => jobs.report = Some(sbatch(&sb, &[arg(&scripts[0])])?),
            Work::Single { .. } => jobs.single = Some(sbatch(&sb, &[arg(&scripts[0])])?),
        }
        crate::folder::write_json(&dir.join(JOBS_FILE), &jobs)?;
    }
    scripts.push(submit_path);
    Ok(Submitted {
        scripts,
        jobs,
        logs,
    })
}

/// The job ids of the study in `study_dir` if it was submitted to Slurm (`slurm/jobs.json`).
pub fn read_jobs(study_dir: &Path) -> Option<SlurmJobs> {
    let text = std::fs::read_to_string(study_dir.join(SLURM_DIR).join(JOBS_FILE)).ok()?;
    serde_json::from_str(&text).ok()
}

/// A line naming the Slurm jobs of the study in `study_dir` and its logs, if it was submitted.
pub fn status_line(study_dir: &Path) -> Option<String> {
    let jobs = read_jobs(study_dir)?;
    let ids: Vec<String> = [
        ("cases", &jobs.cases),
        ("report", &jobs.report),
        ("job", &jobs.single),
    ]
    .iter()
    .filter_map(|(what, id)| id.as_ref().map(|id| format!("{what} job {id}")))
    .collect();
    Some(format!(
        "Slurm: {} (squeue -j …); logs in {}",
        ids.join(", "),
        study_dir.join(SLURM_DIR).join("logs").display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> SlurmOptions {
        SlurmOptions {
            program: "/opt/gbdem/bin/gbdem".into(),
            workdir: "/home/me/work".into(),
            partition: Some("compute".into()),
            time: Some("2:00:00".into()),
            max_running: Some(8),
            threads_per_case: 2,
            dry_run: true,
        }
    }

    fn sub(work: Work) -> Submission {
        Submission {
            name: "clay sweep".into(),
            study_dir: "/home/me/work/runs/sweep-clay".into(),
            work,
        }
    }

    #[test]
    fn time_limits_parse_in_every_slurm_form() {
        assert_eq!(parse_time("90").unwrap(), 5400);
        assert_eq!(parse_time("1:30").unwrap(), 90);
        assert_eq!(parse_time("1:30:00").unwrap(), 5400);
        assert_eq!(parse_time("2-0").unwrap(), 172_800);
        assert_eq!(parse_time("1-02:03").unwrap(), 93_780);
        assert_eq!(parse_time("1-00:00:05").unwrap(), 86_405);
        for bad in ["", "1h", "1:2:3:4", "-5", "1-", "0", "1-2:3:4:5", "a:00"] {
            let e = parse_time(bad).unwrap_err();
            assert!(crate::error::is_input(&e), "{bad}");
            assert!(e.to_string().contains("--time"), "{bad}: {e}");
        }
        assert_eq!(warning_seconds(None).unwrap(), 120);
        assert_eq!(warning_seconds(Some("2:00:00")).unwrap(), 120);
        assert_eq!(warning_seconds(Some("4")).unwrap(), 60);
        assert_eq!(warning_seconds(Some("0:20")).unwrap(), 10);
    }

    #[test]
    fn arrays_are_compact_ranges() {
        assert_eq!(array_spec(&[0, 1, 2, 3], Some(2)), "0-3%2");
        assert_eq!(array_spec(&[0, 1, 2, 5, 7, 8], None), "0-2,5,7-8");
        assert_eq!(array_spec(&[4], Some(1)), "4%1");
    }

    #[test]
    fn quoting_keeps_words_whole() {
        assert_eq!(quote("/a/b-c_d.toml"), "/a/b-c_d.toml");
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), "'it'\\''s'");
        assert_eq!(
            quote("minerals.clay.fraction=0.3"),
            "minerals.clay.fraction=0.3"
        );
        assert_eq!(quote("$HOME"), "'$HOME'");
    }

    #[test]
    fn the_case_array_script_runs_one_case_per_task_and_requeues_on_a_saved_stop() {
        let s = case_script(
            &sub(Work::Cases {
                indices: vec![0, 1, 2, 3, 6],
                report: vec![],
            }),
            &opts(),
            &[0, 1, 2, 3, 6],
        )
        .unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "#!/bin/bash");
        for want in [
            "#SBATCH --job-name=gbdem-clay_sweep",
            "#SBATCH --ntasks=1",
            "#SBATCH --cpus-per-task=2",
            "#SBATCH --partition=compute",
            "#SBATCH --time=2:00:00",
            "#SBATCH --chdir=/home/me/work",
            "#SBATCH --output=/home/me/work/runs/sweep-clay/slurm/logs/case-%a.out",
            "#SBATCH --open-mode=append",
            "#SBATCH --array=0-3,6%8",
            "#SBATCH --signal=B:USR1@120",
            "#SBATCH --requeue",
            "/opt/gbdem/bin/gbdem --threads 2 case run /home/me/work/runs/sweep-clay --index \"$SLURM_ARRAY_TASK_ID\" &",
            "trap 'warned=1; kill -TERM \"$pid\" 2>/dev/null' USR1",
            "trap 'cancelled=1; kill -TERM \"$pid\" 2>/dev/null' TERM",
            "if [ \"$rc\" -eq 130 ] && [ \"$cancelled\" -eq 0 ]; then",
            "    scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"",
            "exit \"$rc\"",
        ] {
            assert!(lines.contains(&want), "missing {want:?} in\n{s}");
        }
        // every #SBATCH line comes before the first command
        let first_cmd = lines
            .iter()
            .position(|l| !l.starts_with('#') && !l.is_empty())
            .unwrap();
        assert!(lines[first_cmd..].iter().all(|l| !l.starts_with("#SBATCH")));
        // without a partition or a time: no such lines, the default warning
        let mut o = opts();
        o.partition = None;
        o.time = None;
        o.max_running = None;
        let s = case_script(
            &sub(Work::Cases {
                indices: vec![0],
                report: vec![],
            }),
            &o,
            &[0],
        )
        .unwrap();
        assert!(!s.contains("--partition") && !s.contains("--time"), "{s}");
        assert!(
            s.contains("#SBATCH --array=0\n") && s.contains("B:USR1@120"),
            "{s}"
        );
    }

    #[test]
    fn the_report_script_runs_the_report_command_only() {
        let s = report_script(
            &sub(Work::Cases {
                indices: vec![0],
                report: vec![],
            }),
            &opts(),
            &[
                "sweep".into(),
                "/home/me/my sweep.toml".into(),
                "--out".into(),
                "/home/me/work/runs/sweep-clay".into(),
                "--report-only".into(),
            ],
        );
        assert!(s.contains("#SBATCH --cpus-per-task=1\n"), "{s}");
        assert!(
            s.contains("#SBATCH --output=/home/me/work/runs/sweep-clay/slurm/logs/report.out\n")
        );
        assert!(
            s.contains("\nexec /opt/gbdem/bin/gbdem --threads 1 sweep '/home/me/my sweep.toml' --out /home/me/work/runs/sweep-clay --report-only\n"),
            "{s}"
        );
        assert!(!s.contains("--array") && !s.contains("--requeue"), "{s}");
    }

    #[test]
    fn a_single_job_requeues_itself() {
        let s = single_script(
            &sub(Work::Single {
                command: vec![],
                cpus: 6,
            }),
            &opts(),
            &["calibrate".into(), "/c.toml".into()],
            6,
        )
        .unwrap();
        assert!(s.contains("#SBATCH --cpus-per-task=6\n"), "{s}");
        assert!(
            s.contains("/opt/gbdem/bin/gbdem --threads 6 calibrate /c.toml &\n"),
            "{s}"
        );
        assert!(
            s.contains("    scontrol requeue \"$SLURM_JOB_ID\"\n"),
            "{s}"
        );
        assert!(!s.contains("--array"), "{s}");
    }

    #[test]
    fn a_dry_run_writes_the_scripts_and_submits_nothing() {
        let dir = std::env::temp_dir().join(format!("gbdem-slurm-dry-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut s = sub(Work::Cases {
            indices: vec![0, 1],
            report: vec!["sweep".into(), "s.toml".into(), "--report-only".into()],
        });
        s.study_dir = dir.clone();
        let done = submit(&s, &opts()).unwrap();
        let names: Vec<String> = done
            .scripts
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["cases.sbatch", "report.sbatch", "submit.sh"]);
        assert_eq!(done.jobs, SlurmJobs::default());
        assert!(dir.join("slurm/logs").is_dir());
        assert!(!dir.join("slurm/jobs.json").exists());
        let sh = std::fs::read_to_string(dir.join("slurm/submit.sh")).unwrap();
        assert!(sh.contains("--dependency=afterany:\"$cases\""), "{sh}");
        let mut o = opts();
        o.max_running = Some(0);
        assert!(crate::error::is_input(&submit(&s, &o).unwrap_err()));
        let mut o = opts();
        o.partition = Some("a b".into());
        let e = submit(&s, &o).unwrap_err();
        assert!(
            crate::error::is_input(&e) && e.to_string().contains("--partition"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
