//! `gbdem analyze RUN_DIR`: recompute a finished run's outputs from its final checkpoint, so
//! analysis settings can change without re-running the simulation.

use anyhow::Result;

use crate::cli::AnalyzeArgs;
use crate::exit::input;

/// Run the command.
pub fn run(args: &AnalyzeArgs) -> Result<()> {
    let preset: gbdem_analysis::ae::AePreset = args.ae_preset.parse().map_err(|e| {
        input(format!(
            "--ae-preset: {e} (choose hazzard-young, zhao2021 or yade)"
        ))
    })?;
    gbdem_run::lab::reanalyze(&args.run_dir, &gbdem_analysis::ae::AeConfig::preset(preset))?;
    if !args.quiet {
        eprintln!("re-analysed {}", args.run_dir.display());
    }
    Ok(())
}
