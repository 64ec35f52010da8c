//! Command-line definition (clap derive). Units are in the flag names.

use clap::{Args, Parser, Subcommand};

/// gbdem: grain-based discrete-element simulation of rock.
#[derive(Debug, Parser)]
#[command(name = "gbdem", version, about, long_about = None)]
pub struct Cli {
    /// Worker threads (default: all cores). Results are identical for any value.
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Time the engine on a dense random packing and report contact-steps per second.
    Bench(BenchArgs),
}

/// Options of `gbdem bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Number of particles of the packing (diameters 0.96–1.92 mm).
    #[arg(long, default_value_t = 10_000)]
    pub particles: usize,
    /// Timed steps.
    #[arg(long, default_value_t = 500)]
    pub steps: u64,
    /// Untimed warm-up steps before the timing.
    #[arg(long, default_value_t = 100)]
    pub warmup: u64,
    /// Bond every contact with a parallel bond.
    #[arg(long)]
    pub bonded: bool,
    /// With --bonded: the fraction of contacts that get smooth joints instead (0–1).
    #[arg(long, default_value_t = 0.0)]
    pub joints: f64,
    /// Random seed of the packing.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}
