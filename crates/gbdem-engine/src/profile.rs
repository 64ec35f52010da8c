//! Wall-clock time spent in each stage of the step, for benchmarks and the README's
//! "what limits it" notes. Timings never influence the physics and are not saved in checkpoints.

use std::time::Instant;

/// Accumulated seconds per stage since the world was created or last reset.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Time-step refresh (s).
    pub timestep: f64,
    /// Motion: integration of particles and walls (s).
    pub motion: f64,
    /// Neighbour-list rebuilds (s).
    pub detection: f64,
    /// Ball–ball force pass (s).
    pub pairs: f64,
    /// Ball–wall force pass and wall totals (s).
    pub walls: f64,
    /// Gather of forces onto particles (s).
    pub gather: f64,
}

impl StageTimes {
    /// Sum of all stages (s).
    pub fn total(&self) -> f64 {
        self.timestep + self.motion + self.detection + self.pairs + self.walls + self.gather
    }

    /// The stages as (name, seconds) pairs.
    pub fn entries(&self) -> [(&'static str, f64); 6] {
        [
            ("timestep", self.timestep),
            ("motion", self.motion),
            ("detection", self.detection),
            ("pairs", self.pairs),
            ("walls", self.walls),
            ("gather", self.gather),
        ]
    }
}

/// Seconds since `t`.
#[inline]
pub(crate) fn since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64()
}
