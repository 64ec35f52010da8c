//! Command-line definition (clap derive). Units are in the flag names.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// gbdem: grain-based discrete-element simulation of rock.
#[derive(Debug, Parser)]
#[command(
    name = "gbdem",
    version,
    about = "gbdem: grain-based discrete-element simulation of rock",
    long_about = None
)]
pub struct Cli {
    /// Worker threads, 1–1024 (default: all cores). Results are identical for any value.
    #[arg(long, global = true, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub threads: Option<usize>,
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print a built-in material file (or list them).
    Preset(PresetArgs),
    /// Validate a material file without running anything.
    Check(CheckArgs),
    /// List the keys of the material file: type, default, allowed values and meaning.
    Keys(KeysArgs),
    /// Generate a specimen: packing, mineral grains, bonds and joints.
    Specimen(SpecimenArgs),
    /// Uniaxial compression test.
    Ucs(LabArgs),
    /// Brazilian (diametral compression) test.
    Brazilian(LabArgs),
    /// Triaxial compression tests at the confining stresses of the list.
    Triaxial(TriaxialArgs),
    /// UCS, Brazilian and triaxial tests, with a Table-1 comparison against the lab targets.
    Characterize(TriaxialArgs),
    /// Recompute the crack and acoustic-emission analysis of a finished run folder.
    Analyze(AnalyzeArgs),
    /// Time the engine on a dense random packing and report contact-steps per second.
    Bench(BenchArgs),
    /// Parameter sweep: one lab test over a list or grid of material values, several seeds.
    Sweep(SweepArgs),
    /// Calibrate micro-parameters against target properties (Nelder–Mead).
    Calibrate(CalibrateArgs),
    /// The seed paper's study end to end (Table 1, clay and grain-size sweeps) and its report.
    Reproduce(ReproduceArgs),
    /// One case of a study folder (`sweep` or `reproduce`): run it on its own, e.g. as one task
    /// of a batch array.
    #[command(subcommand)]
    Case(CaseCommand),
    /// The state of a study folder's cases.
    #[command(subcommand)]
    Study(StudyCommand),
}

/// `gbdem case …`.
#[derive(Debug, Subcommand)]
pub enum CaseCommand {
    /// Run (or resume, or read back) case N of the study folder's case list (`cases.json`),
    /// locking only that case's folder.
    Run(CaseRunArgs),
}

/// Options of `gbdem case run`.
#[derive(Debug, Args)]
pub struct CaseRunArgs {
    /// The study folder (made by `gbdem sweep` or `gbdem reproduce`, with or without `--plan`).
    pub study_dir: PathBuf,
    /// The case's index in the case list, from 0.
    #[arg(long)]
    pub index: usize,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// `gbdem study …`.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// How many of a study folder's cases are finished, started, failed or not started, and
    /// which (reads the files only; safe while the study runs).
    Status(StudyStatusArgs),
}

/// Options of `gbdem study status`.
#[derive(Debug, Args)]
pub struct StudyStatusArgs {
    /// The study folder.
    pub study_dir: PathBuf,
}

/// Submitting a study to Slurm instead of running it here (docs/cluster.md).
#[derive(Debug, Args, Clone)]
pub struct SlurmArgs {
    /// Submit to Slurm: an array of the cases, then the report (a calibration: one job).
    #[arg(long)]
    pub slurm: bool,
    /// Slurm partition of the jobs.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// Time limit of each job (90, 1:30:00, 2-00:00:00); a task near it saves and requeues.
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// At most this many array tasks at once (a calibration: lab runs at once).
    #[arg(long, requires = "slurm")]
    pub max_running: Option<usize>,
    /// Write the scripts (and `DIR/slurm/submit.sh`) without submitting anything.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
}

/// Options of `gbdem sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The sweep specification (TOML; see examples/sweep_clay.toml).
    pub spec: PathBuf,
    /// Output folder (default runs/sweep-NAME); run again with the same folder to continue.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Threads per case (default 1): the cases run `--threads` / this many at a time. Results
    /// are identical for any value; more threads per case finish each case sooner.
    #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub threads_per_case: usize,
    /// Make the folder and its case list (`cases.json`) and run nothing; run the cases with
    /// `gbdem case run`, then this command again for the tables.
    #[arg(long)]
    pub plan: bool,
    /// Run nothing: write the tables and figures from the cases finished so far (a case not
    /// finished is a row without values).
    #[arg(long, conflicts_with_all = ["plan", "slurm"])]
    pub report_only: bool,
    /// Slurm submission.
    #[command(flatten)]
    pub slurm: SlurmArgs,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// Options of `gbdem calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// The calibration specification (TOML; see examples/calibrate_quick.toml).
    pub spec: PathBuf,
    /// Output folder (default runs/calibrate-STEM, STEM the spec file name without `.toml`); run
    /// again with the same folder to continue.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Threads per lab run of an evaluation (default 1): an evaluation's runs (seeds × tests)
    /// go `--threads` / this many at a time. Results are identical for any value.
    #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub threads_per_case: usize,
    /// Slurm submission.
    #[command(flatten)]
    pub slurm: SlurmArgs,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// Scale of `gbdem reproduce`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ScaleArg {
    /// The material's quick specimen (20 × 40 mm), grain counts scaled by the volume ratio.
    Quick,
    /// The paper's 50 × 100 mm specimen (a long run).
    Paper,
}

/// A part of `gbdem reproduce`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ReproducePart {
    /// UCS, Brazilian and triaxial tests at the paper's parameters.
    Table1,
    /// The clay-fraction sweep (0.15 … 0.75).
    Clay,
    /// The grain-count sweep (25,000 … 500 grains).
    Grains,
}

/// Options of `gbdem reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output folder (default runs/reproduce-SCALE); run again with the same folder to continue.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// quick (minutes) or paper (the full-size specimen, hours).
    #[arg(long, value_enum, default_value = "quick")]
    pub scale: ScaleArg,
    /// Seeds per point (1, 2, …, N).
    #[arg(long, default_value_t = 3)]
    pub seeds: u64,
    /// Built-in material file.
    #[arg(long, default_value = "mudstone", conflicts_with = "config")]
    pub preset: String,
    /// Material file (TOML) instead of a preset.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override a key of the material file for every run: `--set loading.max_axial_strain=0.02`
    /// (repeatable; the report lists the overrides).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Run only these parts (comma-separated; default all).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub only: Vec<ReproducePart>,
    /// Run nothing: write the report from the runs finished so far (safe while the
    /// reproduction runs). While runs are missing it is `report-partial.md`/`.html` with its
    /// figures under `figures/partial/`, and it names the missing runs.
    #[arg(long, conflicts_with = "slurm")]
    pub report_only: bool,
    /// Make the folder, its marker and its case list (`cases.json`) and run nothing (a partial
    /// report lists every run as missing); run the cases with `gbdem case run`.
    #[arg(long, conflicts_with_all = ["report_only", "slurm"])]
    pub plan: bool,
    /// Threads per case (default 1): the cases run `--threads` / this many at a time. Results
    /// are identical for any value; more threads per case finish each case sooner.
    #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub threads_per_case: usize,
    /// Slurm submission.
    #[command(flatten)]
    pub slurm: SlurmArgs,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// Options of `gbdem analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Run folder of a finished lab test (with its checkpoint.gbdem).
    pub run_dir: PathBuf,
    /// AE clustering preset: hazzard-young, zhao2021 or yade.
    #[arg(long, default_value = "hazzard-young")]
    pub ae_preset: String,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
}

/// Options of `gbdem preset`.
#[derive(Debug, Args)]
pub struct PresetArgs {
    /// Preset name (default: list the presets).
    pub name: Option<String>,
}

/// Options of `gbdem keys`.
#[derive(Debug, Args)]
pub struct KeysArgs {
    /// Only keys whose dotted path contains this text (e.g. `pb_` or `genesis.`).
    pub filter: Option<String>,
    /// Print the Markdown page docs/material_file.md instead (all keys).
    #[arg(long, conflicts_with = "filter")]
    pub markdown: bool,
}

/// Options of `gbdem check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Material file to validate.
    pub file: PathBuf,
    /// Overrides `key.path=value` applied before validation.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// Which material model to use (every command that builds a specimen takes these).
#[derive(Debug, Args, Clone)]
pub struct ModelArgs {
    /// Built-in material file.
    #[arg(long, default_value = "mudstone", conflicts_with = "config")]
    pub preset: String,
    /// Material file (TOML) instead of a preset.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override a key of the material file: `--set minerals.clay.pb_ten_mpa=8` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// The same model in the small specimen: `[specimen.quick]` (by default a 20 × 40 mm
    /// cylinder), or for a Brazilian test the quick disc of `[specimen.brazilian]` (20 × 10 mm).
    #[arg(long)]
    pub quick: bool,
    /// Seed of the genesis (default: `genesis.seed` of the material file).
    #[arg(long)]
    pub seed: Option<u64>,
}

/// Output options.
#[derive(Debug, Args, Clone)]
pub struct OutArgs {
    /// Output folder (must not exist yet, or be empty).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Options of `gbdem specimen`.
#[derive(Debug, Args)]
pub struct SpecimenArgs {
    /// Material model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Output.
    #[command(flatten)]
    pub out: OutArgs,
    /// Generate the Brazilian disc instead of the main specimen.
    #[arg(long)]
    pub disc: bool,
}

/// Options of `gbdem ucs` and `gbdem brazilian`.
#[derive(Debug, Args)]
pub struct LabArgs {
    /// Material model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Output.
    #[command(flatten)]
    pub out: OutArgs,
    /// Reuse a specimen made by `gbdem specimen` (its folder).
    #[arg(long)]
    pub specimen: Option<PathBuf>,
    /// Continue an interrupted run from its folder.
    #[arg(long, conflicts_with_all = ["specimen", "out"])]
    pub resume: Option<PathBuf>,
}

/// Options of `gbdem triaxial` and `gbdem characterize`.
#[derive(Debug, Args)]
pub struct TriaxialArgs {
    /// Shared lab options.
    #[command(flatten)]
    pub lab: LabArgs,
    /// Confining stresses (MPa), comma-separated (default: `loading.confinement_mpa`).
    #[arg(long, value_delimiter = ',')]
    pub confinement_mpa: Option<Vec<f64>>,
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
    /// Make every contact a bonded flat joint of N_rxN_α elements instead, e.g. `1x3` (the
    /// default layout) or `2x8`.
    #[arg(long, value_name = "NRxNAL", conflicts_with_all = ["bonded", "joints"])]
    pub flat_joints: Option<String>,
    /// Random seed of the packing.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Time the same packing with each of these thread counts (comma-separated; default: the
    /// `--threads` pool).
    #[arg(long, value_delimiter = ',')]
    pub thread_counts: Vec<usize>,
    /// Repetitions of each timing; the best is reported.
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
    /// Print one JSON object per thread count instead of text.
    #[arg(long)]
    pub json: bool,
}
