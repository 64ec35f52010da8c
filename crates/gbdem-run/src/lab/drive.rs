//! One lab test in its folder: start it (or continue it from its checkpoint), step it to the
//! end in blocks with progress, periodic checkpoints, frames for the snapshots and stops on
//! request, then write its outputs; and re-analyse a finished one.

use std::io::{Seek, Write};
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use gbdem_analysis::stress_strain::ThresholdConfig;
use gbdem_lab::summary::{LabSummary, summarize};
use gbdem_lab::{LabRun, LoadingParams, TestKind};
use gbdem_specimen::Specimen;

use super::{DONE_FILE, PLAN_FILE};
use crate::error::{Interrupted, input, lab_error};
use crate::folder::version;
use crate::model::Model;
use crate::observe::Observer;
use crate::state::{CHECKPOINT_FILE, FRAMES_FILE, RUN_KIND, RunState, load_run};
use crate::{outputs, specimen};

/// Seconds of wall time between periodic checkpoints.
const CHECKPOINT_SECONDS: f64 = 120.0;

fn loading(model: &Model) -> LoadingParams {
    let l = &model.config.loading;
    LoadingParams {
        platen_speed: l.platen_speed(),
        post_peak_fraction: l.post_peak_fraction,
        max_axial_strain: l.max_axial_strain,
        plateau_strain: l.triaxial_plateau_strain,
        plateau_rise: l.triaxial_plateau_rise,
        history_interval: l.history_interval_steps,
        relax_steps: l.relax_steps,
        servo_alpha: l.servo_alpha,
        ..LoadingParams::default()
    }
}

/// Where the specimen of a test comes from.
pub(super) enum Source<'a> {
    /// A specimen folder (or file) made earlier.
    Reuse(&'a Path),
    /// Generate it from the model.
    Generate,
}

/// Run (or resume, or read back when finished) one lab test in `dir`.
pub(super) fn run_test(
    dir: &Path,
    kind: TestKind,
    model: &Model,
    source: &Source,
    observer: &dyn Observer,
) -> Result<LabSummary> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let done_file = dir.join(DONE_FILE);
    if done_file.exists() {
        let text = std::fs::read_to_string(&done_file)?;
        return serde_json::from_str(&text).map_err(|e| {
            input(format!(
                "{}: not a gbdem lab summary ({e}); delete it to run this test again",
                done_file.display()
            ))
        });
    }
    let ckpt = dir.join(CHECKPOINT_FILE);
    let mut state: RunState = if ckpt.exists() {
        let state: RunState = load_run(
            &ckpt,
            "delete the file to run this test again from the start, or continue it with the \
             gbdem that wrote it",
        )?;
        observer.note(&format!(
            "{}: resuming from the checkpoint at step {}",
            kind.name(),
            state.run.world.step_count()
        ));
        state
    } else {
        let t = Instant::now();
        let spec: Specimen = match source {
            Source::Reuse(path) => specimen::load(path)?,
            Source::Generate => {
                observer.note(&format!(
                    "{}: generating the {} specimen (seed {}) …",
                    kind.name(),
                    model.name,
                    model.seed
                ));
                specimen::build(model, kind == TestKind::Brazilian, observer)?
            }
        };
        let specimen_summary = serde_json::to_string(&specimen::summary(&spec, model))?;
        let jaws = model.config.loading.jaws();
        let run = LabRun::with_jaws(spec, kind, loading(model), jaws).map_err(lab_error)?;
        gbdem_output::atomic::write_atomic(dir.join("material.toml"), model.text.as_bytes())?;
        RunState {
            run,
            material: model.text.clone(),
            quick: model.config.quick,
            seed: model.seed,
            frames: 0,
            specimen_summary,
            wall_seconds: t.elapsed().as_secs_f64(),
        }
    };
    // not stored in checkpoints or specimens: always the run's material's
    state.run.world.params.joint_kinematics = model.config.gbm.interface.joint_kinematics;
    drive(dir, &mut state, observer)?;
    let summary = summarize(&state.run, &ThresholdConfig::default());
    outputs::write_lab_outputs(
        dir,
        &state,
        &summary,
        model,
        &gbdem_analysis::ae::AeConfig::default(),
    )?;
    gbdem_output::atomic::write_atomic(
        &done_file,
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    Ok(summary)
}

/// Append the particle positions of the history rows after the first `from` to frames.bin.
fn write_frames(frames: &mut std::fs::File, state: &mut RunState, from: usize) -> Result<()> {
    let frame_bytes = state.run.world.particles.len() * 12;
    for _ in from..state.run.history.len() {
        let mut buf = Vec::with_capacity(frame_bytes);
        for p in &state.run.world.particles.pos {
            for v in [p.x as f32, p.y as f32, p.z as f32] {
                buf.extend_from_slice(&v.to_le_bytes());
            }
        }
        frames.write_all(&buf)?;
        state.frames += 1;
    }
    Ok(())
}

/// Save the state with the wall time of this session (`elapsed` s) added.
fn save(dir: &Path, state: &mut RunState, elapsed: f64) -> Result<()> {
    let before = state.wall_seconds;
    state.wall_seconds += elapsed;
    let r = gbdem_output::checkpoint::save(dir.join(CHECKPOINT_FILE), RUN_KIND, version(), &*state);
    state.wall_seconds = before;
    r.context("writing the checkpoint")?;
    Ok(())
}

/// Step the run to the end with progress, checkpoints, frames and stops on request.
fn drive(dir: &Path, state: &mut RunState, observer: &dyn Observer) -> Result<()> {
    let frames_path = dir.join(FRAMES_FILE);
    let mut frames = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&frames_path)
        .with_context(|| format!("opening {}", frames_path.display()))?;
    let frame_bytes = state.run.world.particles.len() as u64 * 12;
    frames.set_len(state.frames * frame_bytes)?;
    frames.seek(std::io::SeekFrom::End(0))?;
    let max_strain = state.run.params.max_axial_strain;
    let progress = observer.lab_progress(state.run.kind.name());
    let started = Instant::now();
    let mut last_checkpoint = Instant::now();
    loop {
        let budget = state.run.steps_to_next_row().unwrap_or(500);
        let rows = state.run.history.len();
        if let Err(e) = state.run.advance(budget) {
            let fault = dir.join("fault.gbdem");
            let _ = gbdem_output::checkpoint::save(&fault, RUN_KIND, version(), &*state);
            return Err(lab_error(e)).with_context(|| {
                format!(
                    "the run stopped; its state at the fault is in {}",
                    fault.display()
                )
            });
        }
        write_frames(&mut frames, state, rows)?;
        let step = state.run.world.step_count();
        match state.run.history.last() {
            Some(row) => progress.update(
                (row.axial_strain / max_strain).clamp(0.0, 1.0),
                &format!(
                    "step {step} strain {:.3}% stress {:.2} MPa cracks {}",
                    row.axial_strain * 100.0,
                    row.axial_stress * 1e-6,
                    row.cracks.total
                ),
            ),
            None => progress.update(0.0, &format!("step {step} ({:?})", state.run.phase)),
        }
        if state.run.is_done() {
            break;
        }
        if observer.should_stop(step) {
            frames.flush()?;
            save(dir, state, started.elapsed().as_secs_f64())?;
            return Err(anyhow::Error::new(Interrupted(format!(
                "interrupted at step {step}; the state is saved: continue with --resume {}",
                dir.parent()
                    .filter(|p| p.join(PLAN_FILE).exists())
                    .unwrap_or(dir)
                    .display()
            ))));
        }
        if last_checkpoint.elapsed().as_secs_f64() > CHECKPOINT_SECONDS {
            frames.flush()?;
            save(dir, state, started.elapsed().as_secs_f64())?;
            last_checkpoint = Instant::now();
        }
    }
    frames.flush()?;
    state.wall_seconds += started.elapsed().as_secs_f64();
    drop(progress);
    gbdem_output::checkpoint::save(dir.join(CHECKPOINT_FILE), RUN_KIND, version(), &*state)
        .context("writing the final state")?;
    Ok(())
}

/// Re-analyse the finished run in `dir` from its final checkpoint with the AE clustering
/// `ae`, rewriting its outputs (`gbdem analyze`).
pub fn reanalyze(dir: &Path, ae: &gbdem_analysis::ae::AeConfig) -> Result<()> {
    let ckpt = dir.join(CHECKPOINT_FILE);
    if !ckpt.exists() {
        return Err(input(format!(
            "{}: no {CHECKPOINT_FILE} here; analyze needs the folder of a finished lab run",
            dir.display()
        )));
    }
    // the outputs are rewritten in place: not while another analyze, a resumed run or the
    // study that runs this case works here
    let _lock = crate::folder::lock_run_folder(dir)?;
    let state: RunState = load_run(
        &ckpt,
        "analyze the run with the gbdem that wrote it, or run the test again",
    )?;
    if !state.run.is_done() {
        return Err(input(format!(
            "{}: the run has not finished; continue it with --resume first",
            dir.display()
        )));
    }
    let model = Model::from_text(
        &state.material,
        state.quick,
        state.seed,
        &dir.join("material.toml"),
    )?;
    let summary = summarize(&state.run, &ThresholdConfig::default());
    outputs::write_lab_outputs(dir, &state, &summary, &model, ae)?;
    Ok(())
}
