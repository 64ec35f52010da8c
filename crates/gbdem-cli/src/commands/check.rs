//! `gbdem check FILE`: validate a material file without running anything.

use anyhow::Result;

use crate::cli::CheckArgs;
use crate::exit::input;

/// Run the command.
pub fn run(args: &CheckArgs) -> Result<()> {
    let file = gbdem_io::config::MaterialFile::load_with_overrides(&args.file, &args.set)
        .map_err(|e| input(e.to_string()))?;
    let full = file.resolve().map_err(|e| input(e.to_string()))?;
    file.resolve_with(true).map_err(|e| input(e.to_string()))?;
    println!("{}: ok", args.file.display());
    if let Some(imported) = &full.gbm.grains.imported {
        // which specimens the tessellation file can cut (checked again before each genesis)
        let margin = full.packing.diameter_min;
        let vessels = [
            ("specimen", full.vessel),
            ("quick specimen", full.quick_vessel),
            ("Brazilian disc", full.brazilian_disc),
            ("quick Brazilian disc", full.quick_brazilian_disc),
        ];
        let covered: Vec<String> = vessels
            .iter()
            .map(|(name, v)| {
                let b = v.bounds();
                let ok = imported.cells.check_covers(b.min, b.max, margin).is_ok();
                format!("{name} {}", if ok { "yes" } else { "no" })
            })
            .collect();
        println!(
            "grains.tessellation_file: {} cells; covers: {}",
            imported.cells.cells.len(),
            covered.join(", ")
        );
    }
    Ok(())
}
