//! gbdem's file formats: the writers (and the few readers) of every file a run or study
//! leaves, taking plain data in the units their documentation names (usually mm, MPa, s).
//! No physics and no knowledge of lab runs: the run layer decides what goes into the files.
//!
//! - [`atomic`]: crash-safe file writes (temporary file, sync, rename), used by every writer.
//! - [`checkpoint`]: versioned, checksummed binary container for any serde payload.
//! - [`vtk`]: ParaView files: `.vtu` point clouds, `.vtp` discs, `.pvd` time collections.
//! - [`table`]: CSV writing and two-column numeric CSV reading (lab curves).
//! - [`plot`]: PNG figures (line, dual-axis, stress–strain, Hudson, stereonet, sections, sweeps).
//!
//! All errors are [`IoError`], whose message always names the file concerned.

#![warn(missing_docs)]

pub mod atomic;
pub mod checkpoint;
pub mod error;
pub mod plot;
pub mod table;
pub mod vtk;

#[doc(hidden)]
pub mod testutil;

pub use error::IoError;
