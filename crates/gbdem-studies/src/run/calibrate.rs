//! Running a calibration: tune micro-parameters so the seed-averaged lab properties meet the
//! targets (Nelder–Mead, [`crate::calibrate`]), writing the calibrated material file and a
//! Table-1-style report. Every evaluation's runs live in `OUT/evals/<hash>/` and every result
//! in `OUT/evaluations.json`, so a re-run replays the finished evaluations and resumes an
//! interrupted one. One note per evaluation goes to the observer.

use std::path::{Path, PathBuf};

use anyhow::Result;
use gbdem_run::folder::{lock_folder, prepare_study_dir};
use gbdem_run::runner::run_jobs;
use gbdem_run::{Job, JobResult, Model, ModelSource, Observer, TestSpec};

use crate::calibrate::{
    CalProblem, EvalCache, EvalRecord, EvalRequest, Evaluator, Outcome, calibrate, fingerprint,
};
use crate::error::study_error;
use crate::files;
use crate::properties::{LabRuns, Measured, Needs, measure};

/// Up to this many parameters every corner of the box is checked before a calibration starts.
const MAX_CORNER_PARAMETERS: usize = 8;

/// Marker file of a calibration folder (a copy of the specification).
const MARKER: &str = "calibrate.toml";

struct RunEvaluator<'a> {
    out: PathBuf,
    problem: &'a CalProblem,
    /// Threads of each lab run of an evaluation.
    threads_per_case: usize,
    observer: &'a dyn Observer,
    failure: Option<anyhow::Error>,
}

/// The jobs of one evaluation: for each seed, the tests the targets need.
fn eval_jobs(
    problem: &CalProblem,
    dir: &Path,
    overrides: &[String],
    needs: &[Needs],
    label: &str,
) -> Vec<Job> {
    let mut jobs = Vec::new();
    for &seed in &problem.seeds {
        let model = ModelSource {
            material: problem.material.clone(),
            overrides: overrides.to_vec(),
            quick: problem.quick,
            seed: Some(seed),
        };
        let sd = dir.join(format!("seed{seed}"));
        let mut push = |name: String, test: TestSpec| {
            jobs.push(Job {
                label: format!("{label} seed {seed} {name}"),
                dir: sd.join(&name),
                test,
                model: model.clone(),
            });
        };
        for n in needs {
            match n {
                Needs::Ucs => push("ucs".into(), TestSpec::Ucs),
                Needs::Brazilian => push("brazilian".into(), TestSpec::Brazilian),
                Needs::Triaxial => {
                    for &c in &problem.confinements_mpa {
                        push(
                            format!("triaxial_{c}mpa"),
                            TestSpec::Triaxial { confinement_mpa: c },
                        );
                    }
                }
            }
        }
    }
    jobs
}

fn lab_runs(jobs: &[Job], results: Vec<JobResult>) -> LabRuns {
    let mut runs = LabRuns::default();
    for (j, r) in jobs.iter().zip(results) {
        runs.push(j.test, r.summary);
    }
    runs
}

/// What an evaluation's lab runs may tell the calibration's observer: only whether to stop
/// (Ctrl-C, SIGTERM, a batch job's time-limit warning), so a stop saves the runs' state;
/// their notes and progress stay quiet (one note per evaluation says how it went).
struct StopOnly<'a>(&'a dyn Observer);

impl Observer for StopOnly<'_> {
    fn should_stop(&self, step: u64) -> bool {
        self.0.should_stop(step)
    }
}

impl Evaluator for RunEvaluator<'_> {
    fn evaluate(&mut self, r: &EvalRequest<'_>) -> crate::Result<Measured> {
        let dir = self.out.join("evals").join(&r.folder);
        let jobs = eval_jobs(
            self.problem,
            &dir,
            &r.overrides,
            r.needs,
            &format!("evaluation {}", r.index),
        );
        match run_jobs(
            &jobs,
            self.threads_per_case,
            &StopOnly(self.observer),
            &|| {},
        ) {
            Ok(results) => Ok(measure(&lab_runs(&jobs, results))),
            Err(e) => {
                let msg = format!("{e:#}");
                self.failure = Some(e);
                Err(crate::StudyError::Run(msg))
            }
        }
    }

    fn on_evaluation(&mut self, rec: &EvalRecord, problem: &CalProblem) {
        let params: Vec<String> = problem
            .parameters
            .iter()
            .zip(&rec.params)
            .map(|(p, x)| format!("{} {}", p.name, crate::format::sig(*x, 5)))
            .collect();
        let got: Vec<String> = problem
            .targets
            .iter()
            .zip(&rec.errors)
            .map(|(t, (_, e))| {
                format!(
                    "{} {} ({:+.1} %)",
                    t.property.key(),
                    crate::format::sig(rec.measured.get(t.property), 4),
                    e * 100.0
                )
            })
            .collect();
        self.observer.note(&format!(
            "evaluation {}/{}{}: {} → {}; objective {} (best {})",
            rec.index + 1,
            problem.budget,
            if rec.cached { " [cached]" } else { "" },
            params.join(", "),
            got.join(", "),
            crate::format::sig(rec.objective, 4),
            crate::format::sig(rec.best_objective, 4)
        ));
    }

    fn persist(&mut self, cache: &EvalCache) -> crate::Result<()> {
        files::calibration::write_cache(&self.out, cache)
    }
}

/// Keep the packing the same in every evaluation: unless the spec sets them, the genesis
/// contact modulus and stiffness ratio are fixed at the base material's (otherwise they follow
/// the minerals' moduli, so a stiffness parameter would also change the packing, and the
/// objective would carry the specimen-to-specimen scatter of a new packing at every step).
fn pin_genesis(
    problem: &mut crate::calibrate::CalProblem,
    base: &gbdem_config::MaterialFile,
) -> Result<()> {
    let cfg = base.resolve().map_err(|e| study_error(e.into()))?;
    let sets = |key: &str| {
        problem
            .set
            .iter()
            .any(|s| s.split('=').next().map(str::trim) == Some(key))
    };
    let mut pins = Vec::new();
    if !sets("genesis.contact_emod_gpa") {
        pins.push(format!(
            "genesis.contact_emod_gpa={:?}",
            cfg.packing.contact_emod / 1e9
        ));
    }
    if !sets("genesis.contact_kratio") {
        pins.push(format!(
            "genesis.contact_kratio={:?}",
            cfg.packing.contact_kratio
        ));
    }
    pins.append(&mut problem.set);
    problem.set = pins;
    Ok(())
}

/// A finished calibration.
pub struct Calibration {
    /// Its folder.
    pub out: PathBuf,
    /// The problem solved.
    pub problem: CalProblem,
    /// How it ended, with every evaluation.
    pub outcome: Outcome,
}

/// A calibration checked and ready to run.
struct Prepared {
    problem: CalProblem,
    out: PathBuf,
    /// The spec file's text.
    text: String,
    raw: gbdem_config::MaterialFile,
    material_text: String,
}

/// Read the spec file, resolve the problem, and check that the start and the corners of the
/// box give valid material files; nothing is written.
fn prepare(spec_file: &Path, out: Option<PathBuf>) -> Result<Prepared> {
    let text = files::read_text(spec_file).map_err(study_error)?;
    let spec = crate::calibrate::CalSpec::from_str(&text, spec_file).map_err(study_error)?;
    let no_set: [&str; 0] = [];
    let raw = files::load_material(&spec.material, &no_set).map_err(study_error)?;
    let base = raw
        .with_overrides(&spec.set)
        .map_err(|e| study_error(e.into()))?;
    let table = base.to_table().map_err(|e| study_error(e.into()))?;
    let mut problem = spec.resolve(&table).map_err(study_error)?;
    pin_genesis(&mut problem, &base)?;
    let out = out.unwrap_or_else(|| {
        PathBuf::from("runs").join(format!(
            "calibrate-{}",
            spec_file
                .file_stem()
                .map_or("cal".into(), |s| s.to_string_lossy().into_owned())
        ))
    });
    // the start and the corners of the box must give valid material files (all 2ⁿ corners
    // up to n = MAX_CORNER_PARAMETERS, else the all-minimum and all-maximum ones), so that a
    // calibration does not stop at an invalid point half-way
    let n = problem.parameters.len();
    let mut corners: Vec<Vec<f64>> = vec![problem.start()];
    if n <= MAX_CORNER_PARAMETERS {
        for mask in 0..1usize << n {
            corners.push(
                problem
                    .parameters
                    .iter()
                    .enumerate()
                    .map(|(k, p)| if mask >> k & 1 == 1 { p.max } else { p.min })
                    .collect(),
            );
        }
    } else {
        corners.push(problem.parameters.iter().map(|p| p.min).collect());
        corners.push(problem.parameters.iter().map(|p| p.max).collect());
    }
    for x in &corners {
        let jobs = eval_jobs(
            &problem,
            &out,
            &problem.overrides(x),
            &problem.needs(),
            "check",
        );
        gbdem_run::case::validate_jobs(&jobs)?;
    }
    let material_text = Model::load(&ModelSource {
        material: problem.material.clone(),
        overrides: problem.set.clone(),
        quick: problem.quick,
        seed: Some(0),
    })?
    .text;
    Ok(Prepared {
        problem,
        out,
        text,
        raw,
        material_text,
    })
}

/// Run (or continue) the calibration of the spec file `spec_file` in `out` (default
/// `runs/calibrate-<stem>`), each case on `threads_per_case` threads: check the start and
/// the corners of the box, lock the folder, replay the cached evaluations and run the rest,
/// write the calibrated material and the report.
pub fn run(
    spec_file: &Path,
    out: Option<PathBuf>,
    threads_per_case: usize,
    observer: &dyn Observer,
) -> Result<Calibration> {
    let Prepared {
        problem,
        out,
        text,
        raw,
        material_text,
    } = prepare(spec_file, out)?;
    prepare_study_dir(&out, MARKER)?;
    let _lock = lock_folder(&out)?;
    gbdem_output::atomic::write_atomic(out.join(MARKER), text.as_bytes())?;
    let fp = fingerprint(&problem, &material_text);
    let mut cache = files::calibration::read_cache(&out, &fp).map_err(study_error)?;
    observer.note(&format!(
        "calibrate: {} parameter(s), {} target(s), {} seed(s) per evaluation, budget {} evaluations, {} cached → {}",
        problem.parameters.len(),
        problem.targets.len(),
        problem.seeds.len(),
        problem.budget,
        cache.entries.len(),
        out.display()
    ));
    let mut ev = RunEvaluator {
        out: out.clone(),
        problem: &problem,
        threads_per_case,
        observer,
        failure: None,
    };
    let outcome = match calibrate(&problem, &mut cache, &mut ev) {
        Ok(o) => o,
        Err(e) => {
            return Err(match ev.failure.take() {
                Some(f) => f.context("the calibration stopped; run the same command again to continue (finished evaluations are replayed from evaluations.json)"),
                None => study_error(e),
            });
        }
    };
    files::calibration::write_outputs(&out, &problem, &outcome, &raw).map_err(study_error)?;
    Ok(Calibration {
        out,
        problem,
        outcome,
    })
}

/// Check the calibration of `spec_file` as [`run`] does, make its folder `out`, and submit it
/// to Slurm as one job ([`gbdem_run::slurm::Work::Single`]): `gbdem calibrate` in an
/// allocation of `threads_per_case` × `max_running` CPUs, `max_running` defaulting to the
/// lab runs of one evaluation (seeds × tests), so each evaluation's runs go at once.
/// Returns the folder, the CPUs of the job and what was submitted.
pub fn submit(
    spec_file: &Path,
    out: Option<PathBuf>,
    opts: &gbdem_run::slurm::SlurmOptions,
) -> Result<(PathBuf, usize, gbdem_run::slurm::Submitted)> {
    let p = prepare(spec_file, out)?;
    prepare_study_dir(&p.out, MARKER)?;
    let lock = lock_folder(&p.out)?;
    gbdem_output::atomic::write_atomic(p.out.join(MARKER), p.text.as_bytes())?;
    drop(lock);
    let runs = eval_jobs(
        &p.problem,
        &p.out,
        &p.problem.overrides(&p.problem.start()),
        &p.problem.needs(),
        "",
    )
    .len();
    let cpus = opts.threads_per_case.max(1) * opts.max_running.unwrap_or(runs).max(1);
    let abs = |q: &Path| std::path::absolute(q).unwrap_or_else(|_| q.to_path_buf());
    let study_dir = abs(&p.out);
    let command = vec![
        "calibrate".to_string(),
        abs(spec_file).to_string_lossy().into_owned(),
        "--out".into(),
        study_dir.to_string_lossy().into_owned(),
        "--threads-per-case".into(),
        opts.threads_per_case.to_string(),
    ];
    let name = format!(
        "calibrate-{}",
        spec_file
            .file_stem()
            .map_or("cal".into(), |s| s.to_string_lossy().into_owned())
    );
    let submitted = gbdem_run::slurm::submit(
        &gbdem_run::slurm::Submission {
            name,
            study_dir,
            work: gbdem_run::slurm::Work::Single { command, cpus },
        },
        opts,
    )?;
    Ok((p.out, cpus, submitted))
}
