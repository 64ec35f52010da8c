//! `gbdem bench`: time the engine on a dense random packing.
//!
//! The packing is made once; each thread count of `--thread-counts` (default: the `--threads`
//! pool) then times the same packing from the same state: `--warmup` untimed steps, then
//! `--steps` timed steps. Every timing is the best of `--repeat` repetitions. Throughput is
//! reported as particle-steps and contact-steps per second, where contacts are the active
//! ball–ball and ball–wall contacts at the end of the timed steps.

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
    if args.thread_counts.contains(&0) || args.repeat == 0 {
        return Err(input("--thread-counts and --repeat must be at least 1"));
    }
    let model = if !args.bonded {
        BenchModel::Linear
    } else if args.joints > 0.0 {
        BenchModel::BondedWithJoints(args.joints)
    } else {
        BenchModel::Bonded
    };
    let t0 = Instant::now();
    let base = bench_world(args.particles, model, args.seed)?;
    let setup = t0.elapsed().as_secs_f64();
    let counts = if args.thread_counts.is_empty() {
        vec![crate::threads::current()]
    } else {
        args.thread_counts.clone()
    };
    for threads in counts {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let mut best: Option<(f64, gbdem_engine::World)> = None;
        for _ in 0..args.repeat {
            let mut world = base.clone();
            let seconds = pool.install(|| -> Result<f64> {
                world.run(args.warmup)?;
                world.timings = Default::default();
                let t = Instant::now();
                world.run(args.steps)?;
                Ok(t.elapsed().as_secs_f64())
            })?;
            if best.as_ref().is_none_or(|(s, _)| seconds < *s) {
                best = Some((seconds, world));
            }
        }
        let (seconds, world) = best.expect("at least one repetition");
        report(args, &model, &world, threads, seconds, setup);
    }
    Ok(())
}

fn report(
    args: &BenchArgs,
    model: &BenchModel,
    world: &gbdem_engine::World,
    threads: usize,
    seconds: f64,
    setup: f64,
) {
    let contacts = world.active_contacts() + world.active_wall_contacts();
    let particles = world.particles.len();
    let steps = args.steps;
    let pps = particles as f64 * steps as f64 / seconds;
    let cps = contacts as f64 * steps as f64 / seconds;
    let bytes_per_particle = world.memory_bytes() as f64 / particles as f64;
    let stages: serde_json::Map<String, serde_json::Value> = world
        .timings
        .entries()
        .iter()
        .map(|(name, s)| {
            (
                format!("{name}_ms_per_step"),
                serde_json::json!(s * 1e3 / steps as f64),
            )
        })
        .collect();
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
            "stages": stages,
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
        for (name, s) in world.timings.entries() {
            println!("  {name:<19} {:.3} ms/step", s * 1e3 / steps as f64);
        }
        println!();
    }
}
