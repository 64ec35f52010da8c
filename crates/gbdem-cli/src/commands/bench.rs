//! `gbdem bench`: time the engine on a dense random packing.

use std::time::Instant;

use anyhow::Result;
use gbdem_specimen::bench::{BenchModel, bench_world};

use crate::cli::BenchArgs;
use crate::exit::input;

/// Run the benchmark and print its figures.
pub fn run(args: &BenchArgs) -> Result<()> {
    if args.particles < 100 {
        return Err(input("--particles must be at least 100"));
    }
    if !(0.0..=1.0).contains(&args.joints) {
        return Err(input(format!(
            "--joints must lie in [0, 1], got {}",
            args.joints
        )));
    }
    if args.joints > 0.0 && !args.bonded {
        return Err(input("--joints needs --bonded"));
    }
    let model = if !args.bonded {
        BenchModel::Linear
    } else if args.joints > 0.0 {
        BenchModel::BondedWithJoints(args.joints)
    } else {
        BenchModel::Bonded
    };
    let t0 = Instant::now();
    let mut world = bench_world(args.particles, model, args.seed)?;
    let setup = t0.elapsed().as_secs_f64();
    world.run(args.warmup)?;
    let t = Instant::now();
    world.run(args.steps)?;
    let seconds = t.elapsed().as_secs_f64();
    let contacts = world.active_contacts() + world.active_wall_contacts();
    let particles = world.particles.len();
    let steps = args.steps;
    let pps = particles as f64 * steps as f64 / seconds;
    let cps = contacts as f64 * steps as f64 / seconds;
    let threads = crate::threads::current();
    let bytes_per_particle = world.memory_bytes() as f64 / particles as f64;
    if args.json {
        let v = serde_json::json!({
            "particles": particles,
            "contacts": contacts,
            "steps": steps,
            "seconds": seconds,
            "particle_steps_per_s": pps,
            "contact_steps_per_s": cps,
            "threads": threads,
            "model": model.name(),
            "setup_seconds": setup,
            "dt_s": world.dt(),
            "pairs": world.contacts.pairs.len(),
            "bytes_per_particle": bytes_per_particle,
        });
        println!("{v}");
    } else {
        println!("model                 {}", model.name());
        println!("threads               {threads}");
        println!("particles             {particles}");
        println!("contacts              {contacts}");
        println!("steps                 {steps}");
        println!("seconds               {seconds:.3}");
        println!("particle-steps/s      {pps:.3e}");
        println!("contact-steps/s       {cps:.3e}");
        println!("setup seconds         {setup:.1}");
        println!("memory per particle   {bytes_per_particle:.0} B (engine state)");
    }
    Ok(())
}
