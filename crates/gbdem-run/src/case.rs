//! One case of a study: a lab test of one model in its own folder. A case is run through the
//! lab commands ([`crate::lab`]): a folder with a finished run is read back, one with an
//! interrupted run (its `run.json`) is resumed, an empty one is started. A folder holding a
//! run of another case (other material text, seed, specimen or test) is an input error.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gbdem_lab::TestKind;
use serde::{Deserialize, Serialize};

use crate::error::input;
use crate::lab::{DONE_FILE, LabCommand, LabRequest, PLAN_FILE, RunFolder, RunPlan};
use crate::model::{Model, ModelSource};
use crate::observe::Observer;
use crate::summary::{RunSummary, SUMMARY_FILE};
use crate::test_spec::TestSpec;

/// One lab run of a study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Progress label (`clay/h=0.3/seed1`).
    pub label: String,
    /// The run folder.
    pub dir: PathBuf,
    /// The test.
    pub test: TestSpec,
    /// The model.
    pub model: ModelSource,
}

/// What a job gave.
#[derive(Clone, Debug)]
pub struct JobResult {
    /// The run's summary.
    pub summary: RunSummary,
    /// The same summary as the JSON document in its file (every number of which a study may
    /// tabulate, including those of older schema versions).
    pub document: serde_json::Value,
    /// Whether it had finished before (read back, not run).
    pub earlier: bool,
}

impl Job {
    /// The file whose presence means the run finished.
    fn done_file(&self) -> PathBuf {
        match self.test {
            TestSpec::Triaxial { .. } => self.dir.join(SUMMARY_FILE),
            _ => self.dir.join(DONE_FILE),
        }
    }

    /// The folder holding the run's `summary.json`.
    pub fn summary_dir(&self) -> PathBuf {
        match self.test {
            TestSpec::Triaxial { confinement_mpa } => {
                crate::lab::confinement_dir(&self.dir, confinement_mpa)
            }
            _ => self.dir.clone(),
        }
    }

    fn command(&self) -> LabCommand {
        match self.test {
            TestSpec::Ucs => LabCommand::Ucs,
            TestSpec::Brazilian => LabCommand::Brazilian,
            TestSpec::Triaxial { .. } => LabCommand::Triaxial,
        }
    }

    /// Check that the run in the folder (if any) is this job's: same command, material text,
    /// specimen and seed.
    fn check_folder(&self) -> Result<()> {
        let Some(plan) = RunPlan::read(&self.dir)? else {
            return Ok(());
        };
        let model = Model::load(&self.model)?;
        let mut differs = Vec::new();
        if plan.command != self.test.name() {
            differs.push("test");
        }
        if plan.material != model.text {
            differs.push("material (or its overrides)");
        }
        if plan.seed != model.seed {
            differs.push("seed");
        }
        if plan.quick != self.model.quick {
            differs.push("specimen (quick)");
        }
        if let TestSpec::Triaxial { confinement_mpa } = self.test
            && plan.confinements_mpa != [confinement_mpa]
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

    fn result(&self, earlier: bool) -> Result<JobResult> {
        let (summary, document) = crate::summary::read_run(&self.summary_dir())?;
        Ok(JobResult {
            summary,
            document,
            earlier,
        })
    }

    /// The result of the run if it has finished (read back; nothing runs), `None` if not.
    pub fn finished(&self) -> Result<Option<JobResult>> {
        if !self.done_file().exists() {
            return Ok(None);
        }
        self.check_folder()?;
        self.result(true).map(Some)
    }

    /// Run (or resume, or read back) the job in the current rayon pool.
    pub fn execute(&self, observer: &dyn Observer) -> Result<JobResult> {
        if let Some(done) = self.finished()? {
            return Ok(done);
        }
        self.check_folder()?;
        let folder = if self.dir.join(PLAN_FILE).exists() {
            RunFolder::resume(&self.dir, self.command())?
        } else {
            RunFolder::create(&LabRequest {
                command: self.command(),
                model: self.model.clone(),
                out: Some(self.dir.clone()),
                specimen: None,
                confinements_mpa: match self.test {
                    TestSpec::Triaxial { confinement_mpa } => Some(vec![confinement_mpa]),
                    _ => None,
                },
            })?
        };
        folder.run(observer)?;
        self.result(false)
    }

    /// Check this job's model before anything runs (a bad key or value is an input error now,
    /// not after hours of runs): it loads, the test fits its specimen, and imported cells
    /// cover it.
    pub fn validate(&self) -> Result<()> {
        let model = Model::load(&self.model).with_context(|| format!("case {}", self.label))?;
        let kind = self.test.kind();
        let vessel = match self.test {
            TestSpec::Brazilian => model.config.brazilian_disc,
            _ => model.config.vessel,
        };
        kind.check_vessel(&vessel)
            .map_err(|e| input(format!("case {}: {e} (specimen.shape)", self.label)))?;
        crate::specimen::check(&model, kind == TestKind::Brazilian)
            .with_context(|| format!("case {}", self.label))
    }
}

/// Validate every job whose overrides have not been seen before ([`Job::validate`]).
pub fn validate_jobs(jobs: &[Job]) -> Result<()> {
    let mut seen: Vec<&Vec<String>> = Vec::new();
    for j in jobs {
        if seen.contains(&&j.model.overrides) {
            continue;
        }
        j.validate()?;
        seen.push(&j.model.overrides);
    }
    Ok(())
}

/// The case list of a study folder: every case a study plans, written before any runs, so
/// that one case can be run on its own (`gbdem case run DIR --index N`, one task of a batch
/// array) and the state of all of them read back ([`status`]).
pub const CASES_FILE: &str = "cases.json";

/// Version of the case-list layout.
pub const CASES_VERSION: u32 = 1;

/// The cases of a study, their folders relative to the study folder.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CaseList {
    /// Layout version ([`CASES_VERSION`]).
    pub version: u32,
    /// The cases, in the study's order.
    pub cases: Vec<Job>,
}

impl CaseList {
    /// The list of `jobs` of the study in `dir` (their folders stored relative to `dir`).
    pub fn new(dir: &Path, jobs: &[Job]) -> CaseList {
        let cases = jobs
            .iter()
            .map(|j| Job {
                dir: j.dir.strip_prefix(dir).unwrap_or(&j.dir).to_path_buf(),
                ..j.clone()
            })
            .collect();
        CaseList {
            version: CASES_VERSION,
            cases,
        }
    }

    /// Write it as `dir/cases.json`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        crate::folder::write_json(&dir.join(CASES_FILE), self)
    }

    /// Read `dir/cases.json`, with the case folders made paths under `dir` again.
    pub fn read(dir: &Path) -> Result<CaseList> {
        let file = dir.join(CASES_FILE);
        if !file.exists() {
            return Err(input(format!(
                "{}: no case list here ({CASES_FILE}); it is written by `gbdem sweep` and `gbdem reproduce`",
                dir.display()
            )));
        }
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("reading {}", file.display()))?;
        let mut list: CaseList = serde_json::from_str(&text)
            .map_err(|e| input(format!("{}: not a gbdem case list: {e}", file.display())))?;
        if list.version != CASES_VERSION {
            return Err(input(format!(
                "{}: case list version {}, this gbdem reads version {CASES_VERSION}",
                file.display(),
                list.version
            )));
        }
        for j in &mut list.cases {
            j.dir = dir.join(&j.dir);
        }
        Ok(list)
    }

    /// The case at `index` (0-based), or an input error naming the range.
    pub fn case(&self, index: usize) -> Result<&Job> {
        self.cases.get(index).ok_or_else(|| {
            input(format!(
                "--index {index}: the study has {} cases (0 to {})",
                self.cases.len(),
                self.cases.len().saturating_sub(1)
            ))
        })
    }
}

/// Where a case stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum CaseStatus {
    /// Nothing in its folder yet.
    NotStarted,
    /// Started (a plan or checkpoint exists), not finished, and no gbdem process works in
    /// its folder: stopped (interrupted, timed out, or a run that failed on other than an
    /// engine fault); running it again resumes it.
    Stopped,
    /// A gbdem process works in its folder now (it holds the folder's lock).
    Running,
    /// The run stopped on an engine fault (`fault.gbdem` in its folder).
    Failed,
    /// Finished.
    Finished,
}

impl CaseStatus {
    /// The status's name (`not started`, `stopped`, `running`, `failed`, `finished`).
    pub fn name(self) -> &'static str {
        match self {
            CaseStatus::NotStarted => "not started",
            CaseStatus::Stopped => "stopped",
            CaseStatus::Running => "running",
            CaseStatus::Failed => "failed",
            CaseStatus::Finished => "finished",
        }
    }
}

impl Job {
    /// Where this case stands, from the files in its folder and whether a process holds its
    /// lock (nothing is run).
    pub fn status(&self) -> CaseStatus {
        let summary_dir = self.summary_dir();
        if self.done_file().exists() {
            CaseStatus::Finished
        } else if summary_dir.join("fault.gbdem").exists() {
            CaseStatus::Failed
        } else if crate::folder::is_locked(&self.dir) {
            CaseStatus::Running
        } else if self.dir.join(PLAN_FILE).exists() {
            CaseStatus::Stopped
        } else {
            CaseStatus::NotStarted
        }
    }
}

/// Each case of the study in `dir` with its status.
pub fn status(dir: &Path) -> Result<Vec<(Job, CaseStatus)>> {
    let list = CaseList::read(dir)?;
    Ok(list
        .cases
        .into_iter()
        .map(|j| {
            let s = j.status();
            (j, s)
        })
        .collect())
}

/// Run (or resume, or read back) case `index` of the study in `dir` on the current thread
/// pool, locking only its own folder.
pub fn run_case(dir: &Path, index: usize, observer: &dyn Observer) -> Result<JobResult> {
    let list = CaseList::read(dir)?;
    let job = list.case(index)?;
    job.execute(observer)
        .with_context(|| format!("case {index} ({})", job.label))
}
