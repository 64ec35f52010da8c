//! # gbdem-engine
//!
//! The discrete-element engine of gbdem: spheres, walls, contact detection, the linear,
//! parallel-bond, smooth-joint and flat-joint contact models, and a deterministic parallel step.
//!
//! * SI units everywhere (m, kg, s, N, Pa).
//! * No printing and no file I/O: the engine emits [`CrackEvent`]s and exposes its state; the
//!   run layer saves a [`World`] in a checkpoint (gbdem-output's container).
//! * Results are bitwise identical for any rayon thread count (see `ARCHITECTURE.md`).
//!
//! Module map:
//!
//! * state: [`world`] the [`World`] · [`particles`] sphere arrays · [`walls`] rigid boundaries
//!   · [`interactions`] persistent contact state · [`materials`] linear contact properties ·
//!   [`params`] step constants · [`energy`] bookkeeping · [`events`] crack events;
//! * the step: [`step`] the pipeline, one module per stage (`step/timestep.rs`, `motion.rs`,
//!   `rebuild.rs`, `pair_pass.rs`, `wall_pass.rs`, `gather.rs`; contact kinematics in
//!   `kinematics.rs`, the four-pair linear kernel in `batch.rs` over the AVX2 lanes of
//!   `lanes.rs`) · `chunks.rs` the work-item size of every parallel loop · [`detection`] cell
//!   grid and neighbour list · [`control`] wall servos · [`profile`] stage timings;
//! * contact models: [`models`], one folder per model (params, state, law, crack event, pair
//!   entry point) and [`models::registry`], the list of registered models;
//! * [`integrity`] checks of loaded worlds · [`math`] vectors and rotations · [`error`] faults.

mod chunks;
pub mod control;
pub mod detection;
pub mod energy;
pub mod error;
pub mod events;
pub mod integrity;
pub mod interactions;
#[cfg(target_arch = "x86_64")]
mod lanes;
pub mod materials;
pub mod math;
pub mod models;
pub mod params;
pub mod particles;
pub mod profile;
pub mod step;
pub mod walls;
pub mod world;

pub use control::WallServo;
pub use energy::{EnergyLedger, EnergyState};
pub use error::EngineError;
pub use events::{BondKind, BreakMode, CrackEvent};
pub use materials::{LinearMaterial, MaterialTable};
pub use math::{Aabb, Vec3};
pub use params::{DomainExit, JointKinematics, StepParams, TimeStepMode};
pub use particles::ParticleSet;
pub use walls::{Wall, WallShape};
pub use world::{AppliedLoad, BondCandidate, BondSpec, InstallReport, World};
