//! `gbdem check FILE`: validate a material file without running anything.

use anyhow::Result;

use crate::cli::CheckArgs;
use crate::exit::input;

/// Run the command.
pub fn run(args: &CheckArgs) -> Result<()> {
    let file = gbdem_config::MaterialFile::load_with_overrides(&args.file, &args.set)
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
        // a raster also says its grid, in mm (the scaled, shifted frame of the specimen)
        let grid = imported.cells.voxels.as_ref().map_or(String::new(), |m| {
            // to the nanometre, without trailing zeros
            let one = |x: f64| format!("{}", (x * 1e9).round() / 1e6);
            let mm = |v: glam::DVec3| format!("{} × {} × {}", one(v.x), one(v.y), one(v.z));
            format!(
                " (a voxel map of {} × {} × {} voxels of {} mm from ({}) mm)",
                m.dims[0],
                m.dims[1],
                m.dims[2],
                mm(m.voxel),
                mm(m.origin).replace(" × ", ", ")
            )
        });
        println!(
            "grains.tessellation_file: {} cells{grid}; covers: {}",
            imported.cells.cells.len(),
            covered.join(", ")
        );
        if let Some(m) = &imported.cells.voxels {
            let (edge, radius) = (m.voxel.max_element(), 0.5 * full.packing.diameter_min);
            if edge > radius {
                println!(
                    "note: voxels up to {} mm are larger than the smallest particle radius ({} mm), so near a grain boundary the voxel staircase, not the boundary, decides a particle's grain",
                    (edge * 1e9).round() / 1e6,
                    (radius * 1e9).round() / 1e6
                );
            }
        }
    }
    Ok(())
}
