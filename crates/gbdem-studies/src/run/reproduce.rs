//! Running the seed paper's study end to end: the Table-1 tests at the material's parameters
//! (UCS, Brazilian, triaxial at its confinements), the clay-fraction sweep and the
//! grain-count sweep, each with several seeds — then `report.md` and a self-contained
//! `report.html` putting gbdem's numbers beside the paper's. Every run lives in its own
//! folder under the output folder, so an interrupted reproduction continues where it stopped
//! when run again.
//!
//! Folders: `table1/seed<s>/{ucs,brazilian,triaxial_<σ3>mpa}`, `clay/` and `grains/` (sweep
//! folders with `sweep.csv`, `points.csv`, `fits.json`), `figures/`.
//!
//! While runs are missing, the report is `report-partial.md`/`.html` (figures in
//! `figures/partial/`, sweep files not written), headed by the list of missing runs, so it can
//! be read during a long reproduction: the reproduction rewrites it after each run it
//! finishes, and [`Reproduction::report_only`] writes it (or the final report) without
//! running anything.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gbdem_config::MaterialFile;
use gbdem_run::error::input;
use gbdem_run::folder::{lock_folder, prepare_study_dir, version};
use gbdem_run::runner::{run_jobs, worker_count};
use gbdem_run::{Job, JobResult, MaterialRef, ModelSource, Observer, TestSpec};
use serde::{Deserialize, Serialize};

use super::sweep::{finish_sweep, sweep_jobs};
use crate::error::study_error;
use crate::properties::LabRuns;
use crate::report::Document;
use crate::report::reproduce::{ReproduceData, reproduce_document};
use crate::reproduce::{Scale, clay_study, clay_sweep, grain_study, grain_sweep, table1_study};
use crate::{failure, files, paper};

/// The most seeds per point a reproduction accepts (each seed is a full set of its runs).
pub const MAX_SEEDS: u64 = 1000;

/// The marker file of a reproduction folder.
pub const MARKER: &str = "reproduce.json";

/// A part of the paper's study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// UCS, Brazilian and triaxial tests at the material's parameters.
    Table1,
    /// The clay-fraction sweep (0.15 … 0.75).
    Clay,
    /// The grain-count sweep.
    Grains,
}

/// What to reproduce, and where.
#[derive(Clone, Debug)]
pub struct Reproduction {
    /// The output folder; `None`: `runs/reproduce-<scale>`.
    pub out: Option<PathBuf>,
    /// Quick specimens or the paper's.
    pub scale: Scale,
    /// Seeds per point (1, 2, …, N).
    pub seeds: u64,
    /// The material.
    pub material: MaterialRef,
    /// Overrides applied to every run.
    pub overrides: Vec<String>,
    /// The parts to run; empty: all three.
    pub parts: Vec<Part>,
    /// Run nothing: write the report from the runs finished so far.
    pub report_only: bool,
    /// Make the folder, its marker and its case list (`cases.json`), and run nothing (the cases
    /// can then run one by one, e.g. as the tasks of a batch array).
    pub plan_only: bool,
    /// Threads of each case (the runner's workers are the pool's threads over this).
    pub threads_per_case: usize,
}

/// What a reproduction wrote.
pub struct ReproduceOutcome {
    /// The output folder.
    pub out: PathBuf,
    /// `report` or `report-partial`.
    pub stem: &'static str,
    /// The report.
    pub document: Document,
    /// Labels of the runs not finished.
    pub missing: Vec<String>,
    /// All runs.
    pub runs: usize,
}

impl ReproduceOutcome {
    /// The report's verdicts (the items of its "Verdicts" list).
    pub fn verdicts(&self) -> Vec<String> {
        use crate::report::Block;
        let blocks = &self.document.blocks;
        let at = blocks
            .iter()
            .position(|b| matches!(b, Block::Heading(_, t) if t == "Verdicts"));
        match at.and_then(|i| blocks.get(i + 1)) {
            Some(Block::List(items)) => items.clone(),
            _ => Vec::new(),
        }
    }
}

fn table1_jobs(
    material: &MaterialRef,
    set: &[String],
    quick: bool,
    seeds: &[u64],
    confinements: &[f64],
    out: &Path,
) -> Vec<Job> {
    let mut jobs = Vec::new();
    for &seed in seeds {
        let model = ModelSource {
            material: material.clone(),
            overrides: set.to_vec(),
            quick,
            seed: Some(seed),
        };
        let dir = out.join("table1").join(format!("seed{seed}"));
        let mut push = |name: String, test: TestSpec| {
            jobs.push(Job {
                label: format!("table1/seed{seed}/{name}"),
                dir: dir.join(&name),
                test,
                model: model.clone(),
            })
        };
        push("ucs".into(), TestSpec::Ucs);
        push("brazilian".into(), TestSpec::Brazilian);
        for &c in confinements {
            push(
                format!("triaxial_{c}mpa"),
                TestSpec::Triaxial { confinement_mpa: c },
            );
        }
    }
    jobs
}

fn table1_runs(jobs: &[Job], results: &[Option<JobResult>]) -> LabRuns {
    let mut runs = LabRuns::default();
    for (j, r) in jobs.iter().zip(results) {
        let Some(r) = r else { continue };
        runs.push(j.test, r.summary.clone());
    }
    runs
}

/// PNG files of a run folder, sorted by name.
fn run_figures(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".png"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The marker of a reproduction folder: the flags that made it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
struct Marker {
    /// `quick` or `paper`.
    scale: String,
    /// The seeds.
    seeds: Vec<u64>,
    /// The material as `Preset("name")` or `File("path")`.
    material: String,
    /// The overrides.
    overrides: Vec<String>,
    /// Quick specimen volume over the paper's.
    volume_ratio: f64,
    /// The gbdem that wrote it.
    gbdem_version: String,
}

/// The flags that made the reproduction in `out` (from its marker), if they differ from
/// `scale`, `seeds`, `material` and `overrides`: `--report-only` must read the same cases.
fn marker_mismatch(
    out: &Path,
    scale: Scale,
    seeds: &[u64],
    material: &MaterialRef,
    overrides: &[String],
) -> Result<Option<String>> {
    let file = out.join(MARKER);
    let text =
        std::fs::read_to_string(&file).with_context(|| format!("reading {}", file.display()))?;
    let m: Marker = serde_json::from_str(&text).map_err(|e| {
        input(format!(
            "{}: not a reproduction marker: {e}",
            file.display()
        ))
    })?;
    if m.scale == scale.name()
        && m.seeds == seeds
        && m.material == format!("{material:?}")
        && m.overrides == overrides
    {
        return Ok(None);
    }
    // the marker holds the material as `Preset("name")` or `File("path")`
    let material_flag = match m.material.split_once("(\"") {
        Some(("Preset", rest)) => format!("--preset {}", rest.trim_end_matches("\")")),
        Some(("File", rest)) => format!("--config {}", rest.trim_end_matches("\")")),
        _ => format!("material {}", m.material),
    };
    let scale_flag = if m.scale.is_empty() { "?" } else { &m.scale };
    let mut flags = vec![
        format!("--scale {scale_flag}"),
        format!("--seeds {}", m.seeds.len()),
        material_flag,
    ];
    flags.extend(m.overrides.iter().map(|s| format!("--set {s}")));
    Ok(Some(flags.join(" ")))
}

/// The report's note on how the model reads the paper's open points (physics.md §15), with
/// the material-file values as written in a material file.
fn readings_note(file: &MaterialFile) -> String {
    let name = |v: serde_json::Result<serde_json::Value>| {
        v.ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_else(|| "?".into())
    };
    let i = &file.interface;
    format!(
        "Readings of the paper's open points (physics.md §15): grains.boundary = \"{}\", grains.boundaries_between = \"{}\", interface.sj_stiffness_rule = \"{}\", interface.joint_normal = \"{}\", interface.joint_kinematics = \"{}\". The smooth-joint kinematics decide the friction angle (docs/models/smooth_joint.md: φ 5° with \"contact-point\", 32° with \"translational\" on the quick mudstone specimen).",
        name(serde_json::to_value(file.grains.boundary)),
        name(serde_json::to_value(
            file.grains.boundaries_between.unwrap_or_default(),
        )),
        name(serde_json::to_value(i.sj_stiffness_rule)),
        name(serde_json::to_value(i.joint_normal)),
        name(serde_json::to_value(i.joint_kinematics)),
    )
}

/// Run (or continue, or with `report_only` only report) the reproduction `args`: every run
/// through the run layer's case runner, the partial report after each finished run, the
/// final report at the end.
pub fn run(args: &Reproduction, observer: &dyn Observer) -> Result<ReproduceOutcome> {
    let scale = args.scale;
    if !(1..=MAX_SEEDS).contains(&args.seeds) {
        return Err(input(format!(
            "--seeds: expected a count in 1..={MAX_SEEDS} (the paper's study uses ≥ 3), got {}",
            args.seeds
        )));
    }
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let material = match &args.material {
        MaterialRef::File(p) => MaterialRef::File(std::path::absolute(p).unwrap_or(p.clone())),
        m => m.clone(),
    };
    let set = &args.overrides;
    let base = files::load_material(&material, set).map_err(study_error)?;
    let cfg = base.resolve().map_err(|e| study_error(e.into()))?;
    let ratio = if scale.quick() {
        cfg.quick_vessel.volume() / cfg.vessel.volume()
    } else {
        1.0
    };
    let confinements: Vec<f64> = cfg.loading.confinements_mpa();
    let parts = if args.parts.is_empty() {
        vec![Part::Table1, Part::Clay, Part::Grains]
    } else {
        args.parts.clone()
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("reproduce-{}", scale.name())));

    let t1_jobs = if parts.contains(&Part::Table1) {
        table1_jobs(&material, set, scale.quick(), &seeds, &confinements, &out)
    } else {
        Vec::new()
    };
    let clay = parts
        .contains(&Part::Clay)
        .then(|| clay_sweep(material.clone(), set.clone(), scale, seeds.clone()));
    let grains = parts
        .contains(&Part::Grains)
        .then(|| grain_sweep(material.clone(), set.clone(), scale, seeds.clone(), ratio));
    let clay_jobs = clay
        .as_ref()
        .map(|s| sweep_jobs(s, &out.join("clay")))
        .unwrap_or_default();
    let grain_jobs = grains
        .as_ref()
        .map(|s| sweep_jobs(s, &out.join("grains")))
        .unwrap_or_default();
    let mut jobs = t1_jobs.clone();
    jobs.extend(clay_jobs.iter().cloned());
    jobs.extend(grain_jobs.iter().cloned());
    gbdem_run::case::validate_jobs(&jobs)?;
    // a reproduction locks its folder; --report-only only reads finished runs
    let _lock = if args.report_only {
        None
    } else {
        prepare_study_dir(&out, MARKER)?;
        Some(lock_folder(&out)?)
    };
    // the report of `results` (`None`: not finished): the final one when every run has
    // finished, else the partial one
    let report = |results: &[Option<JobResult>]| -> Result<ReproduceOutcome> {
        let missing: Vec<&str> = jobs
            .iter()
            .zip(results)
            .filter(|(_, r)| r.is_none())
            .map(|(j, _)| j.label.as_str())
            .collect();
        let partial = !missing.is_empty();
        let (stem, fig_rel) = if partial {
            ("report-partial", "figures/partial")
        } else {
            ("report", "figures")
        };
        let (t1_res, rest) = results.split_at(t1_jobs.len());
        let (clay_res, grain_res) = rest.split_at(clay_jobs.len());
        let compute_seconds: f64 = results
            .iter()
            .flatten()
            .map(|r| r.summary.wall_seconds)
            .filter(|s| s.is_finite())
            .sum();
        let mut threads_per_run: Vec<u64> = results
            .iter()
            .flatten()
            .map(|r| r.summary.threads)
            .filter(|&t| t > 0)
            .collect();
        threads_per_run.sort_unstable();
        threads_per_run.dedup();

        let figs = out.join(fig_rel);
        std::fs::create_dir_all(&figs)?;
        let sweep_out = |name: &str| (!partial).then(|| out.join(name));
        let max_strain = cfg.loading.max_axial_strain;
        let table1 = (!t1_jobs.is_empty())
            .then(|| table1_study(&table1_runs(&t1_jobs, t1_res), &confinements, max_strain));
        let strain_limited: Vec<String> = jobs
            .iter()
            .zip(results)
            .filter_map(|(j, r)| {
                r.as_ref()
                    .filter(|r| failure::peak_at_strain_limit(&r.summary, max_strain))
                    .map(|_| j.label.clone())
            })
            .collect();
        let clay_study = match &clay {
            Some(spec) => {
                let o = finish_sweep(spec, sweep_out("clay").as_deref(), clay_res)?;
                let mut c = clay_study(&o.points, &o.stats, &o.table);
                files::figures::clay_figure(&figs.join("fig7_clay_fraction.png"), &c)
                    .map_err(study_error)?;
                c.figure = Some(format!("{fig_rel}/fig7_clay_fraction.png"));
                Some(c)
            }
            None => None,
        };
        let grain_study = match &grains {
            Some(spec) => {
                let o = finish_sweep(spec, sweep_out("grains").as_deref(), grain_res)?;
                let mut g = grain_study(&o.points, &o.stats, &o.table);
                files::figures::grain_figure(&figs.join("fig12_grain_size.png"), &g)
                    .map_err(study_error)?;
                g.figure = Some(format!("{fig_rel}/fig12_grain_size.png"));
                Some(g)
            }
            None => None,
        };
        let mut figures = Vec::new();
        if let (Some(j), Some(Some(_))) = (t1_jobs.first(), t1_res.first()) {
            let rel = j.dir.strip_prefix(&out).unwrap_or(&j.dir).to_path_buf();
            for f in run_figures(&j.dir) {
                figures.push((
                    rel.join(&f).to_string_lossy().into_owned(),
                    format!("{f} of the first Table-1 UCS run ({})", rel.display()),
                ));
            }
        }
        let specimen = if scale.quick() {
            format!(
                "The material's quick specimen ([specimen.quick]), {:.4} of the paper's 50 × 100 mm specimen volume; sizes other than the paper's change the numbers, so the trends are the point of a quick reproduction.",
                ratio
            )
        } else {
            "The paper's 50 × 100 mm specimen.".to_string()
        };
        let mut notes = vec![readings_note(&base)];
        if !set.is_empty() {
            notes.push(format!(
                "Every run applies these overrides to the material: {}.",
                set.join(", ")
            ));
        }
        let data = ReproduceData {
            material: material.describe(),
            scale: scale.name().into(),
            scale_note: specimen,
            seeds: seeds.clone(),
            runs: results.len(),
            missing: missing.iter().map(|m| m.to_string()).collect(),
            compute_seconds,
            threads_per_run,
            version: version().into(),
            table1,
            clay: clay_study,
            grains: grain_study,
            max_axial_strain: max_strain,
            strain_limited,
            figures,
            notes: notes
                .into_iter()
                .chain([format!(
                    "Paper values: Table 1 (simulation and lab columns), the abstract (peak strength {}→{} MPa over h = 0.15–0.75; crack shares {} % shear and {} % inter-grain), Eqs. 1–3 as printed, and the grain-size section (UCS {}–{} MPa; inter-grain share {}→{} %).",
                    paper::CLAY_PEAK_ENDS_MPA.0,
                    paper::CLAY_PEAK_ENDS_MPA.1,
                    paper::SHEAR_SHARE_PCT,
                    paper::INTER_SHARE_PCT,
                    paper::GRAIN_UCS_RANGE_MPA.0,
                    paper::GRAIN_UCS_RANGE_MPA.1,
                    paper::GRAIN_INTER_SHARE_PCT.0,
                    paper::GRAIN_INTER_SHARE_PCT.1
                )])
                .collect(),
        };
        let doc = reproduce_document(&data);
        files::report::write_report(&out, stem, &doc).map_err(study_error)?;
        if !partial {
            // the final report replaces any partial one
            for f in ["report-partial.md", "report-partial.html"] {
                let _ = std::fs::remove_file(out.join(f));
            }
            let _ = std::fs::remove_dir_all(out.join("figures/partial"));
        }
        Ok(ReproduceOutcome {
            out: out.clone(),
            stem,
            document: doc,
            missing: missing.iter().map(|m| m.to_string()).collect(),
            runs: results.len(),
        })
    };
    let results: Vec<Option<JobResult>> = if args.report_only {
        if !out.join(MARKER).exists() {
            return Err(input(format!(
                "{}: no reproduction here (no {MARKER}); --report-only reports the runs of an earlier `gbdem reproduce --out {}`",
                out.display(),
                out.display()
            )));
        }
        if let Some(flags) = marker_mismatch(&out, scale, &seeds, &material, set)? {
            return Err(input(format!(
                "{}: this reproduction was made with {flags}; give --report-only the same flags",
                out.display()
            )));
        }
        jobs.iter()
            .map(|j| j.finished().with_context(|| format!("case {}", j.label)))
            .collect::<Result<_>>()?
    } else {
        let marker = Marker {
            scale: scale.name().into(),
            seeds: seeds.clone(),
            material: format!("{material:?}"),
            overrides: set.clone(),
            volume_ratio: ratio,
            gbdem_version: version().into(),
        };
        gbdem_run::folder::write_json(&out.join(MARKER), &marker)?;
        gbdem_run::case::CaseList::new(&out, &jobs).write(&out)?;
        if args.plan_only {
            return report(&vec![None; jobs.len()]);
        }
        observer.note(&format!(
            "reproduce ({} scale): {} lab runs on {} worker(s) → {}",
            scale.name(),
            jobs.len(),
            worker_count(args.threads_per_case, jobs.len()),
            out.display()
        ));
        // after each finished case, the partial report of the cases finished so far (one
        // writer at a time; a failure to write it does not stop the runs)
        let writing = std::sync::Mutex::new(());
        let refresh = || {
            let Ok(_one) = writing.lock() else { return };
            let done: Vec<Option<JobResult>> =
                jobs.iter().map(|j| j.finished().ok().flatten()).collect();
            if done.iter().any(Option::is_none)
                && let Err(e) = report(&done)
            {
                observer.warning(&format!("the partial report was not written: {e:#}"));
            }
        };
        run_jobs(&jobs, args.threads_per_case, observer, &refresh)?
            .into_iter()
            .map(Some)
            .collect()
    };
    report(&results)
}

impl Reproduction {
    /// The `gbdem reproduce` arguments that write this reproduction's report from its
    /// finished runs (`--report-only` with the same folder, scale, seeds, material, overrides
    /// and parts), the folder `out` made absolute.
    pub fn report_args(&self, out: &Path) -> Vec<String> {
        let mut a: Vec<String> = vec![
            "reproduce".into(),
            "--out".into(),
            out.to_string_lossy().into_owned(),
            "--scale".into(),
            self.scale.name().into(),
            "--seeds".into(),
            self.seeds.to_string(),
        ];
        match &self.material {
            MaterialRef::Preset(name) => a.extend(["--preset".into(), name.clone()]),
            MaterialRef::File(p) => a.extend([
                "--config".into(),
                std::path::absolute(p)
                    .unwrap_or(p.clone())
                    .to_string_lossy()
                    .into_owned(),
            ]),
        }
        for s in &self.overrides {
            a.extend(["--set".into(), s.clone()]);
        }
        if !self.parts.is_empty() {
            let names: Vec<&str> = self
                .parts
                .iter()
                .map(|p| match p {
                    Part::Table1 => "table1",
                    Part::Clay => "clay",
                    Part::Grains => "grains",
                })
                .collect();
            a.extend(["--only".into(), names.join(",")]);
        }
        a.push("--report-only".into());
        a
    }
}

/// Plan the reproduction `args` (its folder, marker and case list, as with `plan_only`) and
/// submit it to Slurm: the runs not finished yet as an array, then its `--report-only`
/// depending on the array ([`gbdem_run::slurm`]). Returns the folder, the number of runs and
/// what was submitted.
pub fn submit(
    args: &Reproduction,
    opts: &gbdem_run::slurm::SlurmOptions,
) -> Result<(PathBuf, usize, gbdem_run::slurm::Submitted)> {
    let plan = Reproduction {
        plan_only: true,
        report_only: false,
        ..args.clone()
    };
    let planned = run(&plan, &gbdem_run::Silent)?;
    let out = std::path::absolute(&planned.out).unwrap_or(planned.out.clone());
    let statuses = gbdem_run::case::status(&out)?;
    let indices = statuses
        .iter()
        .enumerate()
        .filter(|(_, (_, s))| *s != gbdem_run::case::CaseStatus::Finished)
        .map(|(k, _)| k)
        .collect();
    let submitted = gbdem_run::slurm::submit(
        &gbdem_run::slurm::Submission {
            name: format!("reproduce-{}", args.scale.name()),
            study_dir: out.clone(),
            work: gbdem_run::slurm::Work::Cases {
                indices,
                report: args.report_args(&out),
            },
        },
        opts,
    )?;
    Ok((planned.out, statuses.len(), submitted))
}
