//! `gbdem specimen`: generate a specimen into its folder (`gbdem_run::specimen`).

use std::time::Instant;

use anyhow::Result;
use gbdem_run::folder::prepare_out;
use gbdem_run::{Model, Observer, specimen};

use crate::cli::SpecimenArgs;
use crate::commands::common::model_source;
use crate::progress::Console;

/// Run the command.
pub fn run(args: &SpecimenArgs) -> Result<()> {
    let model = Model::load(&model_source(&args.model))?;
    specimen::check(&model, args.disc)?;
    let kind = if args.disc { "disc" } else { "specimen" };
    let dir = prepare_out(
        &args.out.out,
        &format!("{kind}-{}-seed{}", model.name, model.seed),
    )?;
    let console = Console::new(args.out.quiet);
    let t = Instant::now();
    console.note(&format!(
        "generating the {} specimen (seed {}) …",
        model.name, model.seed
    ));
    let s = specimen::build(&model, args.disc, &console)?;
    let wall_seconds = t.elapsed().as_secs_f64();
    specimen::write_folder(&dir, &s, &model, wall_seconds)?;
    console.note(&format!(
        "{} particles, porosity {:.3}, coordination {:.2}, {} grains, {} parallel bonds, {} smooth joints ({:.1} s) → {}",
        s.world.particles.len(),
        s.packing.porosity,
        s.packing.coordination_number,
        s.gbm.grains.grain_count,
        s.gbm.parallel_bonds,
        s.gbm.smooth_joints,
        wall_seconds,
        dir.display()
    ));
    Ok(())
}
