//! `gbdem check FILE`: validate a material file without running anything.

use anyhow::Result;

use crate::cli::CheckArgs;
use crate::exit::input;

/// Run the command.
pub fn run(args: &CheckArgs) -> Result<()> {
    let file = gbdem_io::config::MaterialFile::load_with_overrides(&args.file, &args.set)
        .map_err(|e| input(e.to_string()))?;
    file.resolve().map_err(|e| input(e.to_string()))?;
    file.resolve_with(true).map_err(|e| input(e.to_string()))?;
    println!("{}: ok", args.file.display());
    Ok(())
}
