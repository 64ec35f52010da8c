//! The step pipeline. One call of [`World::step`] runs, in this order:
//!
//! 1. **time step** (`timestep.rs`): refresh the automatic Δt (and scaled masses) every
//!    `timestep_refresh_interval` steps;
//! 2. **motion** (`motion.rs`): central-difference update of every particle from the forces of
//!    the last pass, with local damping (v ← v + (F + F_d)/m Δt, x ← x + vΔt), then the walls;
//!    energies; fault check (non-finite state, particle outside the domain);
//! 3. **detection** (`rebuild.rs`): rebuild the neighbour list if anything moved more than half
//!    the skin;
//! 4. **forces**: every pair (`pair_pass.rs`, which hands each pair to its contact model) and
//!    every ball–wall pair (`wall_pass.rs`) writes its force and torques into its own slot
//!    (parallel, fixed chunks); bond and joint breaks become [`crate::CrackEvent`]s, built by
//!    the model that breaks;
//! 5. **gather** (`gather.rs`): every particle sums its slots in a fixed order (parallel over
//!    particles), then wall contacts and applied loads are added in list order; wall force
//!    totals are summed.
//!
//! The contact kinematics that the force passes hand to the models are in `kinematics.rs`;
//! the four-pair kernel of unbonded linear pairs is `batch` (x86-64 only); the stiffness
//! query for analysis is in `springs.rs`. Chunk sizes are in `crate::chunks`.
//!
//! Every parallel loop works on fixed-size chunks and writes only its own slots; every sum
//! over chunks is taken in chunk order. The result is bitwise identical for any thread count.

use std::time::Instant;

use crate::error::EngineError;
use crate::profile::since;
use crate::world::World;

#[cfg(target_arch = "x86_64")]
mod batch;
mod gather;
mod kinematics;
mod motion;
mod pair_pass;
mod rebuild;
mod springs;
mod timestep;
mod wall_pass;

pub use springs::Spring;
pub use timestep::DENSITY_SCALING_SAFETY;

impl World {
    /// Advance the world by one step (see the module documentation for the stage order).
    ///
    /// On a fault (non-finite state, a particle outside the domain) the error names the step
    /// and the particle; the world is left in the faulty state so the caller can save it.
    pub fn step(&mut self) -> Result<(), EngineError> {
        if !self.ready {
            self.prepare()?;
        }
        if self
            .step_count
            .is_multiple_of(self.params.timestep_refresh_interval.max(1))
            && self.step_count > 0
        {
            let t = Instant::now();
            self.refresh_timestep()?;
            self.timings.timestep += since(t);
        }
        let t = Instant::now();
        let moved = self.motion();
        self.timings.motion += since(t);
        moved?;
        self.step_count += 1;
        self.time += self.dt;
        if self.needs_rebuild() {
            let t = Instant::now();
            self.rebuild();
            self.timings.detection += since(t);
        }
        self.force_pass(true);
        Ok(())
    }

    /// Run `n` steps, stopping at the first fault.
    pub fn run(&mut self, n: u64) -> Result<(), EngineError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Build the neighbour list, choose the time step and compute the forces of the current
    /// state. Called automatically by the first [`World::step`]; call it explicitly to read
    /// forces before stepping.
    pub fn prepare(&mut self) -> Result<(), EngineError> {
        self.validate()?;
        self.rebuild();
        self.refresh_timestep()?;
        self.force_pass(false);
        self.ready = true;
        Ok(())
    }

    /// Recompute the forces of the current state without advancing anything (a force pass with
    /// zero displacement increments); for benchmarks and diagnostics.
    pub fn compute_forces(&mut self) {
        self.force_pass(false);
    }

    /// Compute all contact forces of the current state and gather them on the particles.
    /// `incremental` is true after a motion stage; otherwise (preparation, bond installation)
    /// no displacement increment is applied, so recomputing forces never moves a contact.
    pub(crate) fn force_pass(&mut self, incremental: bool) {
        let t0 = Instant::now();
        self.pair_pass(incremental);
        let t1 = Instant::now();
        self.timings.pairs += (t1 - t0).as_secs_f64();
        self.wall_force_pass(incremental);
        let t2 = Instant::now();
        self.timings.walls += (t2 - t1).as_secs_f64();
        self.gather();
        self.timings.gather += since(t2);
    }
}
