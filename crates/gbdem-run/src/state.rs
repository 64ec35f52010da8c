//! The state a lab run saves and continues from (the checkpoint payload), and how a saved
//! file is checked.

use std::path::Path;

use anyhow::Result;
use gbdem_lab::LabRun;
use serde::{Deserialize, Serialize};

use crate::error::input;
use crate::folder::version;

/// Checkpoint file of a run folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.gbdem";
/// Checkpoint kind of a lab run.
pub const RUN_KIND: &str = "lab-run-v2";
/// Positions of the particles at every history row (f32 x, y, z per particle).
pub const FRAMES_FILE: &str = "frames.bin";

/// Everything needed to continue a lab run (the checkpoint payload; its layout is pinned by
/// the `checkpoint_layout` test).
#[derive(Serialize, Deserialize)]
pub struct RunState {
    /// The run.
    pub run: LabRun,
    /// The material file of the run.
    pub material: String,
    /// Whether the quick specimen is used.
    pub quick: bool,
    /// Seed.
    pub seed: u64,
    /// Frames written to frames.bin so far.
    pub frames: u64,
    /// The specimen's [`crate::summary::SpecimenSummary`] as JSON text.
    pub specimen_summary: String,
    /// Wall seconds spent before the last checkpoint.
    pub wall_seconds: f64,
}

/// Read a run checkpoint and check that its contents fit together ([`LabRun::check_loaded`]);
/// a damaged, foreign or inconsistent file is an input error naming the file and ending with
/// `advice` (what the user can do about it).
pub fn load_run(file: &Path, advice: &str) -> Result<RunState> {
    let mut state: RunState =
        gbdem_output::checkpoint::load(file, RUN_KIND).map_err(|e| input(e.to_string()))?;
    state
        .run
        .check_loaded()
        .map_err(|e| inconsistent_file(file, &e, advice))?;
    Ok(state)
}

/// The error for a checkpoint or specimen file whose checksum holds but whose arrays do not
/// fit together (in practice: written by a gbdem build with another data layout).
pub fn inconsistent_file(file: &Path, problem: &str, advice: &str) -> anyhow::Error {
    let producer = gbdem_output::checkpoint::read_header(file)
        .map(|h| h.producer_version)
        .unwrap_or_else(|_| "an unknown program".into());
    input(format!(
        "{}: the saved state does not fit together ({problem}); it was written by {producer}, \
         this is {}: {advice}",
        file.display(),
        version()
    ))
}
