//! Errors of specimen genesis. Input errors name the material-file key they come from.

use gbdem_engine::EngineError;

/// What went wrong while making a specimen.
#[derive(Debug, thiserror::Error)]
pub enum SpecimenError {
    /// A parameter is out of range; `key` is the material-file key (e.g.
    /// `particles.diameter_min_mm`).
    #[error("{key}: {message}")]
    Invalid {
        /// Material-file key.
        key: String,
        /// What was expected.
        message: String,
    },
    /// The engine stopped with a fault.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// The grain structure could not be built.
    #[error("grains: {0}")]
    Grains(#[from] crate::grains::GrainError),
}

impl SpecimenError {
    /// An input error for `key`.
    pub fn invalid(key: &str, message: impl Into<String>) -> Self {
        Self::Invalid {
            key: key.to_string(),
            message: message.into(),
        }
    }
}
