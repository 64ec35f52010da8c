//! The crate's error type, [`IoError`]. Every variant names the file it is about.
//!
//! Underlying errors (OS, postcard) are part of the message rather than exposed through
//! [`std::error::Error::source`], so printing an error once gives the whole story without
//! repeating it; the original error is still available as a public field for matching.

use std::path::{Path, PathBuf};

/// Anything that can go wrong while reading or writing a gbdem file.
///
/// The message always starts with, or contains, the path of the file concerned.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The operating system refused to read a file (missing, permissions, ...).
    #[error("cannot read {}: {error}", path.display())]
    Read {
        /// File being read.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },

    /// The operating system refused to write a file (missing folder, disk full, ...).
    #[error("cannot write {}: {error}", path.display())]
    Write {
        /// File being written.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },

    /// The data handed to a writer is inconsistent (array lengths differ, non-finite geometry,
    /// zero image size, ...). Nothing was written.
    #[error("{}: {message}", path.display())]
    InvalidInput {
        /// File that was to be written.
        path: PathBuf,
        /// What is wrong with the data.
        message: String,
    },

    /// The file does not start with the checkpoint magic bytes `GBDEMCKP`.
    #[error("{}: not a gbdem checkpoint (it does not start with the bytes \"GBDEMCKP\")", path.display())]
    NotACheckpoint {
        /// Offending file.
        path: PathBuf,
    },

    /// The checkpoint was written in a container format version this build cannot read.
    #[error(
        "{}: unsupported checkpoint format version {found} (this gbdem reads version {supported})",
        path.display()
    )]
    UnsupportedVersion {
        /// Offending file.
        path: PathBuf,
        /// Version found in the file.
        found: u32,
        /// Version this build reads.
        supported: u32,
    },

    /// The checkpoint holds a different kind of payload than the caller asked for.
    #[error(
        "{}: this checkpoint holds a \"{found}\" payload written by {producer}, but a \"{expected}\" \
         payload was expected (a kind that differs only in its \"-vN\" suffix was written by a \
         gbdem with another data layout)",
        path.display()
    )]
    WrongKind {
        /// Offending file.
        path: PathBuf,
        /// Kind the caller asked for.
        expected: String,
        /// Kind recorded in the file.
        found: String,
        /// Producer version recorded in the file.
        producer: String,
    },

    /// The checkpoint ends before its header or its payload is complete.
    #[error("{}: checkpoint is truncated ({detail})", path.display())]
    Truncated {
        /// Offending file.
        path: PathBuf,
        /// What is missing.
        detail: String,
    },

    /// The checksum of the file content does not match the one in the header: the file is
    /// corrupt.
    #[error(
        "{}: checkpoint is corrupt: its checksum is {found:08x} but the header records {expected:08x}",
        path.display()
    )]
    ChecksumMismatch {
        /// Offending file.
        path: PathBuf,
        /// CRC-32 recorded in the header.
        expected: u32,
        /// CRC-32 of the payload as read.
        found: u32,
    },

    /// The checkpoint is structurally damaged in a way other than a bad checksum
    /// (trailing bytes, a header string that is not UTF-8, ...).
    #[error("{}: checkpoint is corrupt: {detail}", path.display())]
    Corrupt {
        /// Offending file.
        path: PathBuf,
        /// What is wrong.
        detail: String,
    },

    /// The payload passed its checksum but does not decode as the requested type, typically
    /// because it was written by a gbdem whose data layout differs.
    #[error(
        "{}: cannot decode the \"{kind}\" payload written by {producer}: {message} \
         (was it written by an incompatible gbdem version?)",
        path.display()
    )]
    Decode {
        /// Offending file.
        path: PathBuf,
        /// Payload kind recorded in the file.
        kind: String,
        /// Producer version recorded in the file.
        producer: String,
        /// The decoder's message.
        message: String,
    },

    /// The payload could not be serialised (a `Serialize` impl failed).
    #[error("{}: cannot encode the checkpoint payload: {error}", path.display())]
    Encode {
        /// File that was to be written.
        path: PathBuf,
        /// The postcard error.
        error: postcard::Error,
    },

    /// A text file (CSV) has bad content at a given line.
    #[error("{}, line {line}: {message}", path.display())]
    Parse {
        /// Offending file.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },

    /// The plotting library failed while drawing a figure.
    #[error("cannot draw figure {}: {message}", path.display())]
    Plot {
        /// Figure file that was to be written.
        path: PathBuf,
        /// The plotting library's message.
        message: String,
    },
}

impl IoError {
    /// The file this error is about.
    pub fn path(&self) -> &Path {
        match self {
            IoError::Read { path, .. }
            | IoError::Write { path, .. }
            | IoError::InvalidInput { path, .. }
            | IoError::NotACheckpoint { path }
            | IoError::UnsupportedVersion { path, .. }
            | IoError::WrongKind { path, .. }
            | IoError::Truncated { path, .. }
            | IoError::ChecksumMismatch { path, .. }
            | IoError::Corrupt { path, .. }
            | IoError::Decode { path, .. }
            | IoError::Encode { path, .. }
            | IoError::Parse { path, .. }
            | IoError::Plot { path, .. } => path,
        }
    }

    /// Shorthand for [`IoError::InvalidInput`].
    pub fn invalid(path: &Path, message: impl Into<String>) -> Self {
        IoError::InvalidInput {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}
