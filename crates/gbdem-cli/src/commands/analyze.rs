//! `gbdem analyze RUN_DIR`: recompute a finished run's outputs from its final checkpoint, so
//! analysis settings can change without re-running the simulation.

use anyhow::Result;
use gbdem_analysis::stress_strain::ThresholdConfig;
use gbdem_lab::summary::summarize;

use crate::cli::AnalyzeArgs;
use crate::commands::common::lock_run_folder;
use crate::commands::lab::{CHECKPOINT_FILE, RunState, load_run, model_from_text};
use crate::commands::outputs;
use crate::exit::input;

/// Run the command.
pub fn run(args: &AnalyzeArgs) -> Result<()> {
    let dir = &args.run_dir;
    let ckpt = dir.join(CHECKPOINT_FILE);
    if !ckpt.exists() {
        return Err(input(format!(
            "{}: no {CHECKPOINT_FILE} here; analyze needs the folder of a finished lab run",
            dir.display()
        )));
    }
    let preset: gbdem_analysis::ae::AePreset = args.ae_preset.parse().map_err(|e| {
        input(format!(
            "--ae-preset: {e} (choose hazzard-young, zhao2021 or yade)"
        ))
    })?;
    // the outputs are rewritten in place: not while another analyze, a resumed run or the
    // study that runs this case works here
    let _lock = lock_run_folder(dir)?;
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
    let model = model_from_text(
        &state.material,
        state.quick,
        state.seed,
        &dir.join("material.toml"),
    )?;
    let summary = summarize(&state.run, &ThresholdConfig::default());
    outputs::write_lab_outputs(
        dir,
        &state,
        &summary,
        &model,
        &gbdem_analysis::ae::AeConfig::preset(preset),
    )?;
    if !args.quiet {
        eprintln!("re-analysed {}", dir.display());
    }
    Ok(())
}
