//! [`ConfigError`]: what is wrong with a material file, naming the file, the full key path and
//! what was expected.

use std::fmt;
use std::path::{Path, PathBuf};

/// Anything wrong with a material file or a `--set` override.
///
/// Displayed as `"{file}: {key}: {message}"`, e.g.
/// `mudstone.toml: minerals.clay.pb_ten_mpa: expected a number, found a string`. When no key
/// is concerned (the file cannot be read, a TOML syntax error) the key is empty and the display
/// is `"{file}: {message}"`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// The material file as the user named it, `<preset NAME>` for a built-in preset, or
    /// `--set` for an override string that is itself malformed.
    pub file: PathBuf,
    /// Full dotted key path, e.g. `minerals.clay.pb_ten_mpa`; empty when no key is concerned.
    pub key: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl ConfigError {
    /// An error about `key` in `file`.
    pub fn new(
        file: impl Into<PathBuf>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            key: key.into(),
            message: message.into(),
        }
    }

    /// The file (or origin label) the error is about.
    pub fn file(&self) -> &Path {
        &self.file
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}: {}", self.file.display(), self.message)
        } else {
            write!(f, "{}: {}: {}", self.file.display(), self.key, self.message)
        }
    }
}

impl std::error::Error for ConfigError {}

/// An error about a key, before the file is known ([`InFile::in_file`] attaches it): the one
/// key-error type of every parameter check ([`gbdem_units::KeyError`]).
pub(crate) type Issue = gbdem_units::KeyError;

/// Attach the file to a key error.
pub(crate) trait InFile {
    /// The error as a [`ConfigError`] of `file`.
    fn in_file(self, file: &Path) -> ConfigError;
}

impl InFile for Issue {
    fn in_file(self, file: &Path) -> ConfigError {
        ConfigError::new(file, self.key, self.message)
    }
}
