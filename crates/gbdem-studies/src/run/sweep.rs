//! Running a sweep: its cases as jobs of the run layer's case runner, then the reduction of
//! their summaries into `sweep.csv`, `points.csv`, `fits.json` and the fit figures. Finished
//! cases are read back, not run again, so an interrupted sweep continues where it stopped.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gbdem_run::case::CaseList;
use gbdem_run::folder::{FolderLock, lock_folder, prepare_study_dir};
use gbdem_run::runner::{run_jobs, worker_count};
use gbdem_run::slurm::{SlurmOptions, Submission, Submitted, Work};
use gbdem_run::{Job, JobResult, ModelSource, Observer};

use crate::error::study_error;
use crate::spec::SweepSpec;
use crate::{aggregate, cases, files, fits, flatten};

/// The marker file of a sweep folder (the spec, as given).
pub const MARKER: &str = "sweep.toml";

/// The reduced results of one sweep.
pub struct SweepOutcome {
    /// The points.
    pub points: Vec<cases::Point>,
    /// The cases × columns table.
    pub table: flatten::Table,
    /// Per-point statistics.
    pub stats: Vec<aggregate::PointStats>,
    /// The fits.
    pub fits: Vec<fits::ColumnFit>,
    /// Fit figures written (relative to the sweep folder).
    pub figures: Vec<String>,
}

/// The jobs of a sweep whose folder is `out`.
pub fn sweep_jobs(spec: &SweepSpec, out: &Path) -> Vec<Job> {
    spec.cases()
        .into_iter()
        .map(|c| Job {
            label: format!("{}/{}", spec.name, c.id),
            dir: out.join(&c.folder),
            test: spec.test,
            model: ModelSource {
                material: spec.material.clone(),
                overrides: c.overrides,
                quick: spec.quick,
                seed: Some(c.seed),
            },
        })
        .collect()
}

/// Reduce a sweep's results (one per case, in case order; `None` for a case not run yet,
/// which counts as a row without values) and, if `out` is given, write its files there.
pub fn finish_sweep(
    spec: &SweepSpec,
    out: Option<&Path>,
    results: &[Option<JobResult>],
) -> Result<SweepOutcome> {
    let points = spec.points();
    let cases = spec.cases();
    let records: Vec<Vec<(String, f64)>> = results
        .iter()
        .map(|r| {
            r.as_ref()
                .map(|r| flatten::flatten(&r.document))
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

/// Plan the sweep of the spec file `spec_file` in `out` (default `runs/sweep-<name>`):
/// validate every case, make the folder (or reopen a sweep's), write the spec and the case
/// list (`cases.json`), run nothing. Returns the spec, the folder, the jobs and the folder's
/// lock (held until dropped).
pub fn plan_sweep(
    spec_file: &Path,
    out: Option<PathBuf>,
) -> Result<(SweepSpec, PathBuf, Vec<Job>, FolderLock)> {
    let text = files::read_text(spec_file).map_err(study_error)?;
    let spec = SweepSpec::from_str(&text, spec_file).map_err(study_error)?;
    let out = out.unwrap_or_else(|| PathBuf::from("runs").join(format!("sweep-{}", spec.name)));
    let jobs = sweep_jobs(&spec, &out);
    gbdem_run::case::validate_jobs(&jobs)?;
    prepare_study_dir(&out, MARKER)?;
    let lock = lock_folder(&out)?;
    gbdem_output::atomic::write_atomic(out.join(MARKER), text.as_bytes())?;
    CaseList::new(&out, &jobs).write(&out)?;
    Ok((spec, out, jobs, lock))
}

/// Run the sweep of the spec file `spec_file` into `out` (default `runs/sweep-<name>`), each
/// case on `per_case` threads: plan it ([`plan_sweep`]), lock the folder, run (or read back)
/// the cases, reduce them. Returns the spec, the folder and the outcome.
pub fn run_sweep(
    spec_file: &Path,
    out: Option<PathBuf>,
    per_case: usize,
    observer: &dyn Observer,
) -> Result<(SweepSpec, PathBuf, SweepOutcome)> {
    let (spec, out, jobs, _lock) = plan_sweep(spec_file, out)?;
    observer.note(&format!(
        "sweep {}: {} points × {} seeds = {} {} cases on {} worker(s) → {}",
        spec.name,
        spec.points().len(),
        spec.seeds.len(),
        jobs.len(),
        spec.test.name(),
        worker_count(per_case, jobs.len()),
        out.display()
    ));
    let results = run_jobs(&jobs, per_case, observer, &|| {})?;
    let results: Vec<Option<JobResult>> = results.into_iter().map(Some).collect();
    let outcome = finish_sweep(&spec, Some(&out), &results)?;
    Ok((spec, out, outcome))
}

/// The spec of the sweep in `out` made from `spec_file`: the spec file must be the one the
/// folder's sweep was made with (its copy, [`MARKER`]).
fn reopen_sweep(spec_file: &Path, out: Option<PathBuf>) -> Result<(SweepSpec, PathBuf)> {
    let text = files::read_text(spec_file).map_err(study_error)?;
    let spec = SweepSpec::from_str(&text, spec_file).map_err(study_error)?;
    let out = out.unwrap_or_else(|| PathBuf::from("runs").join(format!("sweep-{}", spec.name)));
    let marker = out.join(MARKER);
    match std::fs::read_to_string(&marker) {
        Ok(made) if made == text => Ok((spec, out)),
        Ok(_) => Err(gbdem_run::error::input(format!(
            "{}: this sweep was made from another spec ({} differs from {}); give the spec it was made with",
            out.display(),
            spec_file.display(),
            marker.display()
        ))),
        Err(_) => Err(gbdem_run::error::input(format!(
            "{}: no sweep here (no {MARKER}); --report-only reports the cases of an earlier `gbdem sweep {} --out {}`",
            out.display(),
            spec_file.display(),
            out.display()
        ))),
    }
}

/// Reduce the cases of the sweep in `out` (made from `spec_file`) that have finished, running
/// nothing and locking nothing (a case not finished is a row without values), and write
/// `sweep.csv`, `points.csv`, `fits.json` and the figures. Returns the spec, the folder, the
/// outcome and the labels of the cases not finished.
pub fn report_sweep(
    spec_file: &Path,
    out: Option<PathBuf>,
) -> Result<(SweepSpec, PathBuf, SweepOutcome, Vec<String>)> {
    let (spec, out) = reopen_sweep(spec_file, out)?;
    let jobs = sweep_jobs(&spec, &out);
    let results: Vec<Option<JobResult>> = jobs
        .iter()
        .map(|j| j.finished().with_context(|| format!("case {}", j.label)))
        .collect::<Result<_>>()?;
    let missing = jobs
        .iter()
        .zip(&results)
        .filter(|(_, r)| r.is_none())
        .map(|(j, _)| j.label.clone())
        .collect();
    let outcome = finish_sweep(&spec, Some(&out), &results)?;
    Ok((spec, out, outcome, missing))
}

/// Plan the sweep of `spec_file` in `out` ([`plan_sweep`]) and submit it to Slurm: its cases
/// not finished yet as an array, then `gbdem sweep SPEC --out OUT --report-only` depending
/// on the array ([`gbdem_run::slurm`]). Returns the spec, the folder, the number of cases
/// and what was submitted.
pub fn submit_sweep(
    spec_file: &Path,
    out: Option<PathBuf>,
    opts: &SlurmOptions,
) -> Result<(SweepSpec, PathBuf, usize, Submitted)> {
    let (spec, out, jobs, _lock) = plan_sweep(spec_file, out)?;
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let study_dir = abs(&out);
    let indices = jobs
        .iter()
        .enumerate()
        .filter(|(_, j)| j.status() != gbdem_run::case::CaseStatus::Finished)
        .map(|(k, _)| k)
        .collect();
    let report = vec![
        "sweep".to_string(),
        abs(spec_file).to_string_lossy().into_owned(),
        "--out".into(),
        study_dir.to_string_lossy().into_owned(),
        "--report-only".into(),
    ];
    let submitted = gbdem_run::slurm::submit(
        &Submission {
            name: spec.name.clone(),
            study_dir,
            work: Work::Cases { indices, report },
        },
        opts,
    )?;
    Ok((spec, out, jobs.len(), submitted))
}
