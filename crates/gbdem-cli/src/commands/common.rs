//! What the commands share: the material flags as the run layer's model source, and the
//! Slurm flags as the run layer's submission options.

use anyhow::Result;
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
pub fn slurm_options(a: &SlurmArgs, threads_per_case: usize) -> Result<SlurmOptions> {
    let limits = (a.partition.clone(), a.time.clone(), a.max_running);
    SlurmOptions::for_this_program(limits, threads_per_case, a.dry_run)
}

/// Tell what a submission wrote and submitted (stderr, after `headline`), the first job's id
/// (if any) on stdout.
pub fn report_submitted(what: &str, headline: String, s: &Submitted) {
    if let Some(id) = s.first_job() {
        println!("{id}");
    }
    eprintln!("{headline}\n{}", s.describe(what).join("\n"));
}
