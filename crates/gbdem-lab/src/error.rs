//! Errors of the lab tests. Input errors name the material-file key or flag they come from.

use gbdem_engine::EngineError;

/// What went wrong in a lab test.
#[derive(Debug, thiserror::Error)]
pub enum LabError {
    /// A parameter is out of range.
    #[error("{key}: {message}")]
    Invalid {
        /// Key or flag.
        key: String,
        /// What was expected.
        message: String,
    },
    /// The engine stopped with a fault.
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// The specimen does not suit the test.
    #[error("specimen: {0}")]
    Specimen(String),
}

impl LabError {
    /// An input error for `key`.
    pub fn invalid(key: &str, message: impl Into<String>) -> Self {
        Self::Invalid {
            key: key.to_string(),
            message: message.into(),
        }
    }
}
