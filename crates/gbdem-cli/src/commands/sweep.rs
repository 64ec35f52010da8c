//! `gbdem sweep SWEEP.toml --out DIR`: a lab test over a list or grid of material values and
//! several seeds, cases in parallel, finished cases skipped on a re-run; then `sweep.csv`,
//! `points.csv`, `fits.json` and the fit figures.
//!
//! Also the case runner the studies commands share ([`run_jobs`]): `--threads` /
//! `--threads-per-case` workers (at least one), each running one case at a time in its own
//! rayon pool of `--threads-per-case` threads, so every case gives the same
//! result whatever the thread counts. A case is a lab command run
//! in its own folder through the lab commands' public entry points: a folder with a finished
//! run is read back, one with an interrupted run (its `run.json`) is resumed, an empty one is
//! started. A folder holding a run of another case (other material text, seed or test) is an
//! input error. Ctrl-C stops every running case at its next checkpoint (the lab commands'
//! handler); the runner then starts no new case and returns the error, and running the same
//! command again continues.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use gbdem_lab::TestKind;
use gbdem_studies::StudyError;
use gbdem_studies::spec::{MaterialRef, TestSpec};
use serde_json::Value;

use crate::cli::{LabArgs, ModelArgs, OutArgs, SweepArgs, TriaxialArgs};
use crate::commands::common::load_model;
use crate::commands::lab;
use crate::commands::specimen;
use crate::exit::input;

/// A studies error as a CLI error (input errors get exit code 2).
pub fn study_error(e: StudyError) -> anyhow::Error {
    if e.is_input() {
        input(e.to_string())
    } else {
        anyhow::anyhow!("{e}")
    }
}

/// The model options of a case.
pub fn model_args(
    material: &MaterialRef,
    overrides: Vec<String>,
    quick: bool,
    seed: u64,
) -> ModelArgs {
    let (preset, config) = match material {
        MaterialRef::Preset(p) => (p.clone(), None),
        MaterialRef::File(p) => (
            "mudstone".to_string(),
            Some(std::path::absolute(p).unwrap_or(p.clone())),
        ),
    };
    ModelArgs {
        preset,
        config,
        set: overrides,
        quick,
        seed: Some(seed),
    }
}

/// One lab run to make.
#[derive(Clone, Debug)]
pub struct Job {
    /// Progress label.
    pub label: String,
    /// The run folder.
    pub dir: PathBuf,
    /// The test.
    pub test: TestSpec,
    /// The model.
    pub model: ModelArgs,
}

/// What a job gave.
#[derive(Clone, Debug)]
pub struct JobResult {
    /// The run's `summary.json`.
    pub summary: Value,
    /// Whether it had finished before (read back, not run).
    pub earlier: bool,
}

fn confinement_dir(dir: &Path, c: f64) -> PathBuf {
    dir.join(format!("sigma3_{c}mpa"))
}

impl Job {
    /// The file whose presence means the run finished.
    fn done_file(&self) -> PathBuf {
        match self.test {
            TestSpec::Triaxial { .. } => self.dir.join("summary.json"),
            _ => self.dir.join("lab_summary.json"),
        }
    }

    /// The folder holding the run's `summary.json`.
    pub fn summary_dir(&self) -> PathBuf {
        match self.test {
            TestSpec::Triaxial { confinement_mpa } => confinement_dir(&self.dir, confinement_mpa),
            _ => self.dir.clone(),
        }
    }

    /// Check that the run in the folder (if any) is this job's: same command, material text,
    /// specimen and seed.
    fn check_folder(&self) -> Result<()> {
        let plan_file = self.dir.join("run.json");
        if !plan_file.exists() {
            return Ok(());
        }
        let text = std::fs::read_to_string(&plan_file)
            .with_context(|| format!("reading {}", plan_file.display()))?;
        let plan: Value = serde_json::from_str(&text).map_err(|e| {
            input(format!(
                "{}: not a gbdem run plan: {e}",
                plan_file.display()
            ))
        })?;
        let model = load_model(&self.model)?;
        let mut differs = Vec::new();
        if plan["command"].as_str() != Some(self.test.name()) {
            differs.push("test");
        }
        if plan["material"].as_str() != Some(model.text.as_str()) {
            differs.push("material (or its overrides)");
        }
        if plan["seed"].as_u64() != Some(model.seed) {
            differs.push("seed");
        }
        if plan["quick"].as_bool() != Some(self.model.quick) {
            differs.push("specimen (quick)");
        }
        if let TestSpec::Triaxial { confinement_mpa } = self.test
            && plan["confinements_mpa"]
                .as_array()
                .map(|a| a.iter().filter_map(Value::as_f64).collect::<Vec<_>>())
                != Some(vec![confinement_mpa])
        {
            differs.push("confinement");
        }
        if !differs.is_empty() {
            return Err(input(format!(
                "{}: this folder holds a run of another case (its {} differs); remove the folder or use another --out",
                self.dir.display(),
                differs.join(", ")
            )));
        }
        Ok(())
    }

    /// The result of the run if it has finished (read back; nothing runs), `None` if not.
    pub fn finished(&self) -> Result<Option<JobResult>> {
        if !self.done_file().exists() {
            return Ok(None);
        }
        self.check_folder()?;
        Ok(Some(JobResult {
            summary: read_summary(&self.summary_dir())?,
            earlier: true,
        }))
    }

    /// Run (or resume, or read back) the job in the current rayon pool.
    fn execute(&self) -> Result<JobResult> {
        if let Some(done) = self.finished()? {
            return Ok(done);
        }
        self.check_folder()?;
        let resume = self.dir.join("run.json").exists();
        let lab = LabArgs {
            model: self.model.clone(),
            out: OutArgs {
                out: (!resume).then(|| self.dir.clone()),
                quiet: true,
            },
            specimen: None,
            resume: resume.then(|| self.dir.clone()),
        };
        match self.test {
            TestSpec::Ucs => lab::single(&lab, TestKind::Ucs)?,
            TestSpec::Brazilian => lab::single(&lab, TestKind::Brazilian)?,
            TestSpec::Triaxial { confinement_mpa } => lab::triaxial(&TriaxialArgs {
                lab,
                confinement_mpa: Some(vec![confinement_mpa]),
            })?,
        }
        Ok(JobResult {
            summary: read_summary(&self.summary_dir())?,
            earlier: false,
        })
    }
}

fn read_summary(dir: &Path) -> Result<Value> {
    gbdem_studies::files::read_summary(dir).map_err(study_error)
}

/// A one-line digest of a run for progress lines.
pub fn digest(s: &Value) -> String {
    let f = |k: &str| s.get(k).and_then(Value::as_f64);
    let mut parts = Vec::new();
    if let Some(v) = f("tensile_strength_mpa") {
        parts.push(format!("tensile strength {v:.3} MPa"));
    }
    if let Some(v) = f("peak_sigma1_mpa") {
        parts.push(format!("peak σ1 {v:.2} MPa"));
    } else if let Some(v) = f("ucs_mpa") {
        parts.push(format!("UCS {v:.2} MPa"));
    }
    if s.get("test").and_then(Value::as_str) != Some("brazilian")
        && let Some(v) = f("young_gpa")
    {
        parts.push(format!("E {v:.2} GPa"));
    }
    if let Some(v) = s.pointer("/cracks/total").and_then(Value::as_u64) {
        parts.push(format!("{v} cracks"));
    }
    if let Some(v) = f("wall_seconds") {
        parts.push(format!("{v:.1} s"));
    }
    parts.join(", ")
}

/// How many cases run at once when each takes `per_case` threads of the current pool: the
/// pool's threads divided by `per_case` (at least 1, at most the number of jobs).
pub fn worker_count(per_case: usize, jobs: usize) -> usize {
    (rayon::current_num_threads() / per_case.max(1)).clamp(1, jobs.max(1))
}

/// Run the jobs on [`worker_count`] workers, one case each at a time, each case in a pool of
/// `per_case` threads (results are identical for any value); results in job order. Progress unless `quiet`: one line per finished
/// job on stderr, and on a terminal a bar per running case (step, strain, stress, cracks,
/// ETA) under a count of finished cases. `on_done` is called on the worker's thread after each
/// case that this call ran to its end (not for cases read back). The first error stops the dispatch of new jobs and is returned once the
/// running ones have stopped.
pub fn run_jobs(
    jobs: &[Job],
    per_case: usize,
    quiet: bool,
    on_done: &(dyn Fn() + Sync),
) -> Result<Vec<JobResult>> {
    let workers = worker_count(per_case, jobs.len());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let results: Mutex<Vec<Option<Result<JobResult>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    let n = jobs.len();
    // on a terminal: a line of finished cases and one bar per running case
    let display = crate::progress::visible(quiet).then(|| {
        let multi = indicatif::MultiProgress::new();
        let overall = multi.add(indicatif::ProgressBar::new(n as u64));
        overall.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix:>10} [{elapsed_precise}] {pos}/{len} cases finished",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        overall.set_prefix("cases");
        overall.enable_steady_tick(std::time::Duration::from_millis(1000));
        (multi, overall)
    });
    let say = |line: String| match &display {
        Some((multi, _)) => {
            let _ = multi.println(line);
        }
        None => eprintln!("{line}"),
    };
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                let pool = match rayon::ThreadPoolBuilder::new()
                    .num_threads(per_case.max(1))
                    .build()
                {
                    Ok(p) => p,
                    Err(e) => {
                        stop.store(true, Ordering::SeqCst);
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        if i < n
                            && let Ok(mut r) = results.lock()
                        {
                            r[i] = Some(Err(anyhow::anyhow!("cannot start a worker: {e}")));
                        }
                        return;
                    }
                };
                loop {
                    if stop.load(Ordering::SeqCst) {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= n {
                        break;
                    }
                    let job = &jobs[i];
                    let t = Instant::now();
                    let r = pool
                        .install(|| match &display {
                            Some((multi, _)) => {
                                crate::progress::with_case(multi, &job.label, || job.execute())
                            }
                            None => job.execute(),
                        })
                        .with_context(|| format!("case {}", job.label));
                    let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                    if let Some((_, overall)) = &display {
                        overall.set_position(k as u64);
                    }
                    match &r {
                        Ok(res) if !quiet => say(format!(
                            "[{k}/{n}] {}: {}{}",
                            job.label,
                            digest(&res.summary),
                            if res.earlier {
                                " (finished earlier)".to_string()
                            } else {
                                format!(" ({:.0} s here)", t.elapsed().as_secs_f64())
                            }
                        )),
                        Ok(_) => {}
                        Err(_) => stop.store(true, Ordering::SeqCst),
                    }
                    let fresh = matches!(&r, Ok(res) if !res.earlier);
                    if let Ok(mut all) = results.lock() {
                        all[i] = Some(r);
                    }
                    if fresh {
                        on_done();
                    }
                }
            });
        }
    });
    if let Some((_, overall)) = &display {
        overall.finish_and_clear();
    }
    let results = results
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a worker panicked"))?;
    let mut out = Vec::with_capacity(n);
    let mut first_err = None;
    for r in results {
        match r {
            Some(Ok(v)) => out.push(v),
            Some(Err(e)) if first_err.is_none() => first_err = Some(e),
            _ => {}
        }
    }
    if let Some(e) = first_err {
        let finished = out.len();
        return Err(e.context(format!(
            "stopped with {finished} of {n} cases finished; run the same command again to continue (finished cases are not run again)"
        )));
    }
    Ok(out)
}

/// Make (or reopen) the output folder of a study: it must not exist, be empty, or hold a
/// study of this kind (its `marker` file).
pub fn prepare_study_dir(out: &Path, marker: &str) -> Result<()> {
    if out.exists() {
        let non_empty = std::fs::read_dir(out)
            .with_context(|| format!("reading {}", out.display()))?
            .filter_map(|e| e.ok())
            .any(|e| e.file_name() != crate::commands::common::LOCK_FILE);
        if non_empty && !out.join(marker).exists() {
            return Err(input(format!(
                "{}: the folder exists and does not hold a study of this kind (no {marker}); choose another --out",
                out.display()
            )));
        }
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    Ok(())
}

/// The output of one sweep (used by `reproduce` too).
pub struct SweepOutcome {
    /// The points.
    pub points: Vec<gbdem_studies::cases::Point>,
    /// The cases × columns table.
    pub table: gbdem_studies::flatten::Table,
    /// Per-point statistics.
    pub stats: Vec<gbdem_studies::aggregate::PointStats>,
    /// The fits.
    pub fits: Vec<gbdem_studies::fits::ColumnFit>,
    /// Fit figures written (relative to the sweep folder).
    pub figures: Vec<String>,
}

/// The jobs of a sweep whose folder is `out`.
pub fn sweep_jobs(spec: &gbdem_studies::spec::SweepSpec, out: &Path) -> Vec<Job> {
    spec.cases()
        .into_iter()
        .map(|c| Job {
            label: format!("{}/{}", spec.name, c.id),
            dir: out.join(&c.folder),
            test: spec.test,
            model: model_args(&spec.material, c.overrides, spec.quick, c.seed),
        })
        .collect()
}

/// Check every point's model before anything runs (a bad key or value is an input error now,
/// not after hours of runs).
pub fn validate_jobs(jobs: &[Job]) -> Result<()> {
    let mut seen: Vec<&Vec<String>> = Vec::new();
    for j in jobs {
        if seen.contains(&&j.model.set) {
            continue;
        }
        let model = load_model(&j.model).with_context(|| format!("case {}", j.label))?;
        let (kind, vessel) = match j.test {
            TestSpec::Ucs => (TestKind::Ucs, model.config.vessel),
            TestSpec::Brazilian => (TestKind::Brazilian, model.config.brazilian_disc),
            TestSpec::Triaxial { confinement_mpa } => (
                TestKind::Triaxial {
                    confinement: confinement_mpa * 1e6,
                },
                model.config.vessel,
            ),
        };
        kind.check_vessel(&vessel)
            .map_err(|e| input(format!("case {}: {e} (specimen.shape)", j.label)))?;
        // imported cells must cover the specimen; crystal sizes must give a seed count
        // that genesis can handle
        specimen::check(&model, kind == TestKind::Brazilian)
            .with_context(|| format!("case {}", j.label))?;
        seen.push(&j.model.set);
    }
    Ok(())
}

/// Reduce a sweep's results (one per case, in case order; `None` for a case not run yet,
/// which counts as a row without values) and, if `out` is given, write its files there.
pub fn finish_sweep(
    spec: &gbdem_studies::spec::SweepSpec,
    out: Option<&Path>,
    results: &[Option<JobResult>],
) -> Result<SweepOutcome> {
    use gbdem_studies::{aggregate, files, fits, flatten};
    let points = spec.points();
    let cases = spec.cases();
    let records: Vec<Vec<(String, f64)>> = results
        .iter()
        .map(|r| {
            r.as_ref()
                .map(|r| flatten::flatten(&r.summary))
                .unwrap_or_default()
        })
        .collect();
    let table = flatten::Table::from_records(&records);
    let owners: Vec<usize> = cases.iter().map(|c| c.point).collect();
    let stats = aggregate::aggregate(&table, &owners, points.len());
    let fits = fits::fit_columns(
        &points,
        &stats,
        &table,
        &spec.fit.columns,
        spec.fit.against,
        spec.fit.degree,
    );
    let mut figures = Vec::new();
    if let Some(out) = out {
        files::sweep::write_sweep_csv(&out.join("sweep.csv"), spec, &points, &cases, &table)
            .map_err(study_error)?;
        files::sweep::write_points_csv(&out.join("points.csv"), spec, &points, &stats, &table)
            .map_err(study_error)?;
        figures = files::sweep::write_fits(out, spec, &fits).map_err(study_error)?;
    }
    Ok(SweepOutcome {
        points,
        table,
        stats,
        fits,
        figures,
    })
}

/// `gbdem sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let text = gbdem_studies::files::read_text(&args.spec).map_err(study_error)?;
    let spec = gbdem_studies::spec::SweepSpec::from_str(&text, &args.spec).map_err(study_error)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("sweep-{}", spec.name)));
    let jobs = sweep_jobs(&spec, &out);
    validate_jobs(&jobs)?;
    prepare_study_dir(&out, "sweep.toml")?;
    let _lock = crate::commands::common::lock_folder(&out)?;
    gbdem_io::atomic::write_atomic(out.join("sweep.toml"), text.as_bytes())?;
    if !args.quiet {
        eprintln!(
            "sweep {}: {} points × {} seeds = {} {} cases on {} worker(s) → {}",
            spec.name,
            spec.points().len(),
            spec.seeds.len(),
            jobs.len(),
            spec.test.name(),
            worker_count(args.threads_per_case, jobs.len()),
            out.display()
        );
    }
    let results = run_jobs(&jobs, args.threads_per_case, args.quiet, &|| {})?;
    let results: Vec<Option<JobResult>> = results.into_iter().map(Some).collect();
    let outcome = finish_sweep(&spec, Some(&out), &results)?;
    if !args.quiet {
        let col = spec.test.strength_column();
        for (p, s) in outcome.points.iter().zip(&outcome.stats) {
            if let Some(st) = s.get(&outcome.table, col) {
                eprintln!(
                    "{}: {col} {} (n = {})",
                    p.folder,
                    gbdem_studies::report::pm(st.mean, st.std, 3),
                    st.n
                );
            }
        }
        for f in &outcome.fits {
            match &f.fit {
                Ok(fit) => eprintln!(
                    "fit {} against {}{}: {} (R² {:.4})",
                    f.column,
                    f.against,
                    if f.group.is_empty() {
                        String::new()
                    } else {
                        format!(" [{}]", f.group_label())
                    },
                    gbdem_studies::fits::equation(&fit.coefficients, "x"),
                    fit.r_squared
                ),
                Err(e) => eprintln!("fit {}: {e}", f.column),
            }
        }
        eprintln!(
            "→ {}/sweep.csv, points.csv, fits.json{}",
            out.display(),
            outcome
                .figures
                .iter()
                .map(|f| format!(", {f}"))
                .collect::<String>()
        );
    }
    Ok(())
}
