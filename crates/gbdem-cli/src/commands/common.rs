//! What the commands share: the material flags as the run layer's model source.

use gbdem_run::{MaterialRef, ModelSource};

use crate::cli::ModelArgs;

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
