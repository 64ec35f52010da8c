//! Lab commands in run folders: a UCS or Brazilian test, a triaxial series, or the Table-1
//! characterisation, each started into a new folder ([`RunFolder::create`]) or continued from
//! one ([`RunFolder::resume`]), with periodic checkpoints, a stop on request that saves the
//! state, and the folder's outputs at the end.
//!
//! A run folder holds `run.json` (the [`RunPlan`], so a resume can redo it), `material.toml`,
//! `checkpoint.gbdem` (the [`RunState`]) while it runs, and when it ends `summary.json`
//! ([`RunSummary`]), `lab_summary.json` (written last: the run finished), the CSV files, the
//! figures and the snapshots. A series or characterisation puts each test in a subfolder.

mod drive;
mod notes;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use gbdem_lab::TestKind;
use gbdem_lab::summary::LabSummary;
use serde::{Deserialize, Serialize};

use crate::error::input;
use crate::folder::{FolderLock, lock_folder, prepare_out, version, write_json};
use crate::model::{Model, ModelSource};
use crate::observe::Observer;
pub use crate::state::{
    CHECKPOINT_FILE, FRAMES_FILE, RUN_KIND, RunState, inconsistent_file, load_run,
};
use crate::summary::{
    CharacterizePlan, CharacterizeSummary, MohrCoulombSummary, RunSummary, SUMMARY_FILE,
    SUMMARY_VERSION, SeriesRun, SeriesSummary,
};
use crate::{outputs, properties, specimen};
pub use drive::reanalyze;
use drive::{Source, run_test};
pub use notes::one_joint_plane_note;
use notes::{warn_if_unfailed, warn_if_unsplit};

/// The plan of a run folder.
pub const PLAN_FILE: &str = "run.json";
/// Written last in a finished test's folder.
pub const DONE_FILE: &str = "lab_summary.json";

/// A lab command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LabCommand {
    /// One uniaxial compression test.
    Ucs,
    /// One Brazilian disc test.
    Brazilian,
    /// Triaxial tests at several confinements on one specimen, and their Mohr–Coulomb line.
    Triaxial,
    /// UCS, Brazilian and triaxial tests, and the six Table-1 properties.
    Characterize,
}

impl LabCommand {
    /// The command's name (`ucs`, `brazilian`, `triaxial`, `characterize`).
    pub fn name(self) -> &'static str {
        match self {
            LabCommand::Ucs => "ucs",
            LabCommand::Brazilian => "brazilian",
            LabCommand::Triaxial => "triaxial",
            LabCommand::Characterize => "characterize",
        }
    }

    /// The tests it runs (a triaxial one standing for all its confinements).
    pub fn tests(self) -> &'static [TestKind] {
        match self {
            LabCommand::Ucs => &[TestKind::Ucs],
            LabCommand::Brazilian => &[TestKind::Brazilian],
            LabCommand::Triaxial => &[TestKind::Triaxial { confinement: 0.0 }],
            LabCommand::Characterize => &[
                TestKind::Ucs,
                TestKind::Brazilian,
                TestKind::Triaxial { confinement: 0.0 },
            ],
        }
    }

    fn takes_confinements(self) -> bool {
        matches!(self, LabCommand::Triaxial | LabCommand::Characterize)
    }
}

/// What to run.
#[derive(Clone, Debug)]
pub struct LabRequest {
    /// The command.
    pub command: LabCommand,
    /// The material model.
    pub model: ModelSource,
    /// The run folder; `None`: `runs/<command>-<material>-seed<seed>`.
    pub out: Option<PathBuf>,
    /// A specimen folder made earlier, instead of a genesis (the disc of `brazilian`, the
    /// cylinder of the other commands).
    pub specimen: Option<PathBuf>,
    /// Confining stresses of a triaxial series (MPa); `None`: the material's.
    pub confinements_mpa: Option<Vec<f64>>,
}

/// The plan of a command, written as `run.json` so a resume can redo it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunPlan {
    /// The command's name.
    pub command: String,
    /// The material file text, overrides applied.
    pub material: String,
    /// Whether the quick specimen is used.
    pub quick: bool,
    /// Genesis seed.
    pub seed: u64,
    /// Confining stresses (MPa) of a triaxial series.
    pub confinements_mpa: Vec<f64>,
    /// A specimen folder made earlier.
    pub specimen: Option<PathBuf>,
}

impl RunPlan {
    /// Read the plan of a run folder, if it has one.
    pub fn read(dir: &Path) -> Result<Option<RunPlan>> {
        let file = dir.join(PLAN_FILE);
        if !file.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&file).map_err(|_| {
            input(format!(
                "{}: not a gbdem run folder (no run.json)",
                dir.display()
            ))
        })?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| input(format!("{}: not a gbdem run plan: {e}", file.display())))
    }
}

/// What a lab command gave.
#[derive(Clone, Debug)]
pub enum LabOutcome {
    /// A UCS or Brazilian test.
    Single(Box<RunSummary>),
    /// A triaxial series: its summary and each test's.
    Series(SeriesSummary, Vec<RunSummary>),
    /// A characterisation.
    Characterize(CharacterizeSummary),
}

/// A run folder, locked for this process while the value lives.
pub struct RunFolder {
    /// The folder.
    pub dir: PathBuf,
    /// What it runs.
    pub plan: RunPlan,
    /// The command.
    pub command: LabCommand,
    /// The material model.
    pub model: Model,
    _lock: FolderLock,
}

fn check_confinements(list: &[f64]) -> Result<()> {
    if list.is_empty() {
        return Err(input(
            "--confinement-mpa: the list of confining stresses is empty",
        ));
    }
    for (n, &c) in list.iter().enumerate() {
        if !(c.is_finite() && c >= 0.0) {
            return Err(input(format!(
                "--confinement-mpa: confining stresses must be finite numbers ≥ 0, got {c}"
            )));
        }
        if list[..n].contains(&c) {
            return Err(input(format!(
                "--confinement-mpa: confining stresses must be distinct, got {c} twice"
            )));
        }
    }
    Ok(())
}

impl RunFolder {
    /// Check the request, make and lock its folder and write its plan. Every check that
    /// needs no genesis runs before the folder is made.
    pub fn create(req: &LabRequest) -> Result<RunFolder> {
        let command = req.command;
        let model = Model::load(&req.model)?;
        let confinements = match (&req.confinements_mpa, command.takes_confinements()) {
            (Some(list), true) => {
                check_confinements(list)?;
                list.clone()
            }
            (None, true) => model.config.loading.confinements_mpa(),
            (_, false) => Vec::new(),
        };
        // the specimen each test will run on must have the test's shape (checked again by
        // `LabRun::new`, but here before any folder is made)
        let main_vessel = match &req.specimen {
            Some(s) => specimen::load(s)?.vessel,
            None if command == LabCommand::Brazilian => model.config.brazilian_disc,
            None => model.config.vessel,
        };
        let main_tests: &[TestKind] = match command {
            LabCommand::Characterize => &[TestKind::Ucs, TestKind::Triaxial { confinement: 0.0 }],
            c => c.tests(),
        };
        for k in main_tests {
            k.check_vessel(&main_vessel)
                .map_err(|e| input(format!("{e} (specimen.shape)")))?;
        }
        // imported grain cells must cover what this command will generate (a given specimen
        // replaces the main specimen, or the disc of `brazilian`; `characterize` still makes
        // its disc)
        let given = req.specimen.is_some();
        if !given && command != LabCommand::Brazilian {
            specimen::check(&model, false)?;
        }
        if command == LabCommand::Characterize || (command == LabCommand::Brazilian && !given) {
            specimen::check(&model, true)?;
        }
        let dir = prepare_out(
            &req.out,
            &format!("{}-{}-seed{}", command.name(), model.name, model.seed),
        )?;
        let lock = lock_folder(&dir)?;
        let plan = RunPlan {
            command: command.name().into(),
            material: model.text.clone(),
            quick: req.model.quick,
            seed: model.seed,
            confinements_mpa: confinements,
            specimen: req.specimen.clone(),
        };
        gbdem_output::atomic::write_atomic(
            dir.join(PLAN_FILE),
            serde_json::to_string_pretty(&plan)?.as_bytes(),
        )?;
        Ok(RunFolder {
            dir,
            plan,
            command,
            model,
            _lock: lock,
        })
    }

    /// Reopen and lock the folder of an interrupted (or finished) run of `command`.
    pub fn resume(dir: &Path, command: LabCommand) -> Result<RunFolder> {
        if !dir.join(PLAN_FILE).exists() {
            return Err(input(format!(
                "{}: not a gbdem run folder (no run.json)",
                dir.display()
            )));
        }
        let lock = lock_folder(dir)?;
        let plan = RunPlan::read(dir)?.ok_or_else(|| {
            input(format!(
                "{}: not a gbdem run folder (no run.json)",
                dir.display()
            ))
        })?;
        if plan.command != command.name() {
            return Err(input(format!(
                "{}: this folder holds a `{}` run, not `{}`",
                dir.display(),
                plan.command,
                command.name()
            )));
        }
        let model = Model::from_text(
            &plan.material,
            plan.quick,
            plan.seed,
            &dir.join("material.toml"),
        )?;
        Ok(RunFolder {
            dir: dir.to_path_buf(),
            plan,
            command,
            model,
            _lock: lock,
        })
    }

    /// Run the command to its end (skipping tests that finished earlier), then write the
    /// folder's outputs.
    pub fn run(&self, observer: &dyn Observer) -> Result<LabOutcome> {
        if let Some(note) = one_joint_plane_note(self.command, &self.model) {
            observer.note(&note);
        }
        match self.command {
            LabCommand::Ucs | LabCommand::Brazilian => self.single(observer),
            LabCommand::Triaxial => {
                let (series, runs) = self.triaxial(observer)?;
                Ok(LabOutcome::Series(series, runs))
            }
            LabCommand::Characterize => self.characterize(observer).map(LabOutcome::Characterize),
        }
    }

    /// Run (or resume, or read back) one test in `dir`: its measured properties and its
    /// `summary.json` as written.
    fn test(
        &self,
        dir: &Path,
        kind: TestKind,
        source: &Source,
        observer: &dyn Observer,
    ) -> Result<(LabSummary, RunSummary)> {
        let lab = run_test(dir, kind, &self.model, source, observer)?;
        Ok((lab, crate::summary::read_run(dir)?.0))
    }

    fn single(&self, observer: &dyn Observer) -> Result<LabOutcome> {
        let kind = self.command.tests()[0];
        let source = match &self.plan.specimen {
            Some(p) => Source::Reuse(p),
            None => Source::Generate,
        };
        let (_, summary) = self.test(&self.dir, kind, &source, observer)?;
        warn_if_unfailed(&summary, &self.model, observer);
        warn_if_unsplit(&summary, observer);
        Ok(LabOutcome::Single(Box::new(summary)))
    }

    /// The specimen a series of tests shares: the plan's, else one generated once into
    /// `dir/<name>` (reused when it is already there, e.g. on a resume).
    fn shared_specimen(
        &self,
        dir: &Path,
        name: &str,
        disc: bool,
        observer: &dyn Observer,
    ) -> Result<PathBuf> {
        if let (Some(p), false) = (&self.plan.specimen, disc) {
            return Ok(p.clone());
        }
        let folder = dir.join(name);
        if !folder.join(specimen::SPECIMEN_FILE).exists() {
            observer.note(&format!(
                "generating the {} {} (seed {}) …",
                self.model.name,
                if disc { "disc" } else { "specimen" },
                self.model.seed
            ));
            std::fs::create_dir_all(&folder)?;
            let t = Instant::now();
            let s = specimen::build(&self.model, disc, observer)?;
            specimen::write_folder(&folder, &s, &self.model, t.elapsed().as_secs_f64())?;
        }
        Ok(folder)
    }

    /// The triaxial tests of the plan in `dir` (each in `sigma3_<σ3>mpa`), on one specimen
    /// (`cylinder`, else the plan's or one generated into `dir/specimen`), and their line.
    fn series_in(
        &self,
        dir: &Path,
        cylinder: Option<&Path>,
        observer: &dyn Observer,
    ) -> Result<(Vec<(LabSummary, RunSummary)>, MohrCoulombSummary)> {
        let shared = match cylinder {
            Some(c) => c.to_path_buf(),
            None => self.shared_specimen(dir, "specimen", false, observer)?,
        };
        let source = Source::Reuse(&shared);
        let mut out = Vec::new();
        for &c in &self.plan.confinements_mpa {
            let kind = TestKind::Triaxial {
                confinement: c * 1e6,
            };
            let run = self.test(&confinement_dir(dir, c), kind, &source, observer)?;
            warn_if_unfailed(&run.1, &self.model, observer);
            out.push(run);
        }
        let s3: Vec<f64> = out
            .iter()
            .map(|(s, _)| s.confinement.unwrap_or(0.0))
            .collect();
        let s1: Vec<f64> = out.iter().map(|(s, _)| s.peak_stress).collect();
        Ok((out, MohrCoulombSummary::fit(&s3, &s1)))
    }

    fn triaxial(&self, observer: &dyn Observer) -> Result<(SeriesSummary, Vec<RunSummary>)> {
        let (runs, fit) = self.series_in(&self.dir, None, observer)?;
        let series = SeriesSummary {
            summary_version: SUMMARY_VERSION,
            test: "triaxial".into(),
            runs: runs
                .iter()
                .map(|(s, _)| SeriesRun {
                    confinement_mpa: Some(s.confinement.unwrap_or(0.0) * 1e-6),
                    peak_sigma1_mpa: s.peak_stress * 1e-6,
                    young_gpa: Some(s.young_tangent.map(|e| e * 1e-9)),
                    cracks: Some(s.cracks.total),
                })
                .collect(),
            mohr_coulomb: fit,
            seed: self.plan.seed,
            gbdem_version: version().into(),
        };
        write_json(&self.dir.join(SUMMARY_FILE), &series)?;
        Ok((series, runs.into_iter().map(|(_, r)| r).collect()))
    }

    fn characterize(&self, observer: &dyn Observer) -> Result<CharacterizeSummary> {
        let cylinder = self.shared_specimen(&self.dir, "specimen", false, observer)?;
        let disc = self.shared_specimen(&self.dir, "disc", true, observer)?;
        let (ucs_dir, bts_dir) = (self.dir.join("ucs"), self.dir.join("brazilian"));
        let (_, ucs) = self.test(&ucs_dir, TestKind::Ucs, &Source::Reuse(&cylinder), observer)?;
        let (_, bts) = self.test(
            &bts_dir,
            TestKind::Brazilian,
            &Source::Reuse(&disc),
            observer,
        )?;
        warn_if_unfailed(&ucs, &self.model, observer);
        warn_if_unfailed(&bts, &self.model, observer);
        warn_if_unsplit(&bts, observer);
        let tri_dir = self.dir.join("triaxial");
        let (runs, fit) = self.series_in(&tri_dir, Some(&cylinder), observer)?;
        let lab = properties::LabRuns {
            ucs: vec![ucs],
            brazilian: vec![bts],
            triaxial: self
                .plan
                .confinements_mpa
                .iter()
                .zip(&runs)
                .map(|(&c, (_, r))| (c, vec![r.clone()]))
                .collect(),
        };
        let table1 = properties::table1_rows(&properties::measure(&lab), &self.model.config);
        let summary = CharacterizeSummary {
            summary_version: SUMMARY_VERSION,
            test: "characterize".into(),
            table1,
            triaxial: runs
                .iter()
                .map(|(s, _)| SeriesRun {
                    confinement_mpa: s.confinement.map(|c| c * 1e-6),
                    peak_sigma1_mpa: s.peak_stress * 1e-6,
                    young_gpa: None,
                    cracks: None,
                })
                .collect(),
            mohr_coulomb: fit,
            plan: CharacterizePlan {
                seed: self.plan.seed,
                quick: self.plan.quick,
                confinements_mpa: self.plan.confinements_mpa.clone(),
            },
            gbdem_version: version().into(),
        };
        outputs::write_table1(&self.dir, &summary)?;
        Ok(summary)
    }
}

/// The folder of the triaxial test at `c_mpa` inside a series folder.
pub fn confinement_dir(dir: &Path, c_mpa: f64) -> PathBuf {
    dir.join(format!("sigma3_{c_mpa}mpa"))
}
