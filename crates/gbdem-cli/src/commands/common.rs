//! What the commands share: the material flags as the run layer's model source, and the
//! Slurm flags as the run layer's submission options.

use anyhow::{Context, Result};
use gbdem_run::slurm::{SlurmOptions, Submitted};
use gbdem_run::{MaterialRef, ModelSource};

use crate::cli::{ModelArgs, SlurmArgs};

/// The model source of the material flags (`--preset`/`--config`, `--set`, `--quick`,
/// `--seed`).
pub fn model_source(args: &ModelArgs) -> ModelSource {
    ModelSource {
        material: match &args.config {
            Some(path) => MaterialRef::File(path.clone()),
            None => MaterialRef::Preset(args.preset.clone()),
        },
        overrides: args.set.clone(),
        quick: args.quick,
        seed: args.seed,
    }
}

/// The submission options of the Slurm flags, the jobs running this gbdem binary.
pub fn slurm_options(args: &SlurmArgs, threads_per_case: usize) -> Result<SlurmOptions> {
    Ok(SlurmOptions {
        program: std::env::current_exe().context("finding the gbdem binary")?,
        workdir: std::env::current_dir().context("finding the current folder")?,
        partition: args.partition.clone(),
        time: args.time.clone(),
        max_running: args.max_running,
        threads_per_case,
        dry_run: args.dry_run,
    })
}

/// Tell what a submission wrote and submitted (stderr), the first job's id on stdout.
pub fn report_submitted(what: &str, s: &Submitted) {
    println!("{}", s.first_job().unwrap_or(""));
    for line in s.describe(what) {
        eprintln!("{line}");
    }
}
