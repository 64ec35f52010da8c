//! The one error type of the studies crate: bad input (a specification file or key), a file
//! that could not be read or written, or a lab run that failed.

use std::path::{Path, PathBuf};

/// Everything that can go wrong in a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A specification (sweep or calibration file, or a value in it) is wrong: the message
    /// names the file and the key. The command line maps this to exit code 2.
    #[error("{file}: {key}{sep}{message}", sep = if key.is_empty() { "" } else { ": " })]
    Input {
        /// The file (or `--flag`) the input came from.
        file: String,
        /// The dotted key path inside it (may be empty for the whole file).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// A file written or read through gbdem-output or gbdem-config failed (the message names the file).
    #[error("{0}")]
    File(String),
    /// A lab run of an evaluation failed (engine fault, interrupted run, …).
    #[error("{0}")]
    Run(String),
}

impl StudyError {
    /// An input error in `file` at `key`.
    pub fn input(
        file: impl AsRef<Path>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        StudyError::Input {
            file: file.as_ref().display().to_string(),
            key: key.into(),
            message: message.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl AsRef<Path>, message: impl std::fmt::Display) -> Self {
        StudyError::Io {
            path: path.as_ref().to_path_buf(),
            message: message.to_string(),
        }
    }

    /// Whether this error was caused by the user's input (exit code 2).
    pub fn is_input(&self) -> bool {
        matches!(self, StudyError::Input { .. })
    }
}

impl From<gbdem_config::ConfigError> for StudyError {
    fn from(e: gbdem_config::ConfigError) -> Self {
        StudyError::Input {
            file: e.file.display().to_string(),
            key: e.key.clone(),
            message: e.message.clone(),
        }
    }
}

impl From<gbdem_output::IoError> for StudyError {
    fn from(e: gbdem_output::IoError) -> Self {
        StudyError::File(e.to_string())
    }
}

/// A studies error as a run-layer error (`anyhow`), input errors staying input errors.
pub fn study_error(e: StudyError) -> anyhow::Error {
    if e.is_input() {
        gbdem_run::error::input(e.to_string())
    } else {
        anyhow::anyhow!("{e}")
    }
}

/// Result with [`StudyError`].
pub type Result<T> = std::result::Result<T, StudyError>;
