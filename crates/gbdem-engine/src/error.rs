//! Engine errors. Faults name the step and the particle so the run can be diagnosed.

use crate::math::Vec3;

/// What went wrong inside the engine.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum EngineError {
    /// A position, velocity or force became NaN or infinite.
    #[error("step {step}: particle {particle} has a non-finite {quantity} (NaN or infinity)")]
    NonFinite {
        /// Step counter at which the fault was detected.
        step: u64,
        /// Particle index.
        particle: usize,
        /// Which quantity ("position", "velocity", "angular velocity").
        quantity: &'static str,
    },
    /// A particle left the simulation domain.
    #[error(
        "step {step}: particle {particle} left the domain at ({:.6e}, {:.6e}, {:.6e}) m",
        position.x, position.y, position.z
    )]
    LeftDomain {
        /// Step counter at which the fault was detected.
        step: u64,
        /// Particle index.
        particle: usize,
        /// Where it was (m).
        position: Vec3,
    },
    /// Parameters that cannot work.
    #[error("invalid engine parameter: {0}")]
    InvalidParameter(String),
}
