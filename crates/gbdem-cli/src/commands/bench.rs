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

/// `NRxNAL` (e.g. `2x4`) as a flat-joint layout within the engine's limits.
fn parse_layout(text: &str) -> Result<(u8, u8)> {
    let bad = |why: String| input(format!("--flat-joints expects NRxNAL such as 1x3: {why}"));
    let parse = |part: &str| {
        part.trim()
            .parse::<u8>()
            .map_err(|_| bad(format!("`{text}` is not two counts joined by x")))
    };
    let (a, b) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| bad(format!("`{text}` has no x")))?;
    let (nr, nal) = (parse(a)?, parse(b)?);
    gbdem_engine::models::flat_joint::check_layout(nr, nal).map_err(bad)?;
    Ok((nr, nal))
}

/// Run the benchmark and print its figures.
pub fn run(args: &BenchArgs) -> Result<()> {
    let max = gbdem_specimen::packing::MAX_PARTICLES / 2;
    if !(100..=max).contains(&args.particles) {
        return Err(input(format!(
            "--particles: expected a count in 100..={max}, got {}",
            args.particles
        )));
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
    let model = if let Some(layout) = &args.flat_joints {
        let (nr, nal) = parse_layout(layout)?;
        BenchModel::FlatJoints(nr, nal)
    } else if !args.bonded {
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
    // Each timing runs on a copy of the packing, except the last, which takes the packing
    // itself (one timing: no copy, so the peak memory is that of one world).
    let runs = counts.len() * args.repeat;
    let mut base = Some(base);
    let mut run_index = 0;
    for threads in counts {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let mut best: Option<Timing> = None;
        for _ in 0..args.repeat {
            run_index += 1;
            let mut world = if run_index == runs {
                base.take().expect("the packing is kept until the last run")
            } else {
                base.clone()
                    .expect("the packing is kept until the last run")
            };
            let seconds = pool.install(|| -> Result<f64> {
                world.run(args.warmup)?;
                world.timings = Default::default();
                let t = Instant::now();
                world.run(args.steps)?;
                Ok(t.elapsed().as_secs_f64())
            })?;
            if best.as_ref().is_none_or(|b| seconds < b.seconds) {
                best = Some(Timing {
                    seconds,
                    contacts: world.active_contacts() + world.active_wall_contacts(),
                    particles: world.particles.len(),
                    pairs: world.contacts.pairs.len(),
                    dt: world.dt(),
                    memory_bytes: world.memory_bytes(),
                    stages: world.timings.entries().to_vec(),
                });
            }
        }
        let best = best.expect("at least one repetition");
        report(args, &model, &best, threads, setup);
    }
    Ok(())
}

/// The figures of one timed run.
struct Timing {
    seconds: f64,
    contacts: usize,
    particles: usize,
    pairs: usize,
    dt: f64,
    memory_bytes: usize,
    stages: Vec<(&'static str, f64)>,
}

/// Peak resident memory of this process (bytes), where the OS reports it (Linux).
fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

fn report(args: &BenchArgs, model: &BenchModel, t: &Timing, threads: usize, setup: f64) {
    let (seconds, contacts, particles) = (t.seconds, t.contacts, t.particles);
    let steps = args.steps;
    let pps = particles as f64 * steps as f64 / seconds;
    let cps = contacts as f64 * steps as f64 / seconds;
    let bytes_per_particle = t.memory_bytes as f64 / particles as f64;
    let peak_rss_per_particle = peak_rss_bytes().map(|b| b as f64 / particles as f64);
    let stages: serde_json::Map<String, serde_json::Value> = t
        .stages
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
            "dt_s": t.dt,
            "pairs": t.pairs,
            "bytes_per_particle": bytes_per_particle,
            "peak_rss_bytes_per_particle": peak_rss_per_particle,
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
        if let Some(rss) = peak_rss_per_particle {
            println!("peak RSS per particle {rss:.0} B (whole process so far)");
        }
        for (name, s) in &t.stages {
            println!("  {name:<19} {:.3} ms/step", s * 1e3 / steps as f64);
        }
        println!();
    }
}
