//! Input and output for gbdem: checkpoints, CSV tables, ParaView VTK files and PNG figures.
//!
//! This crate is the user-facing edge of gbdem. The format writers (`vtk`, `table`, `plot`,
//! `checkpoint`) take plain data in the units their documentation names (usually mm, MPa, s);
//! `config` and `report` translate between the library crates' SI types and those files.
//!
//! - [`config`]: material files (TOML, units in the key names): schema, presets, `--set`
//!   overrides, validation and conversion into the SI types of the library crates.
//! - [`neper`]: Neper tessellation files (`.tess` polyhedra, `.tesr` voxel grain maps) as
//!   imported grain cells.
//! - [`atomic`]: crash-safe file writes (temporary file, sync, rename), used by every writer here.
//! - [`input`]: size-limited reading of the input files a user names.
//! - [`checkpoint`]: versioned, checksummed binary container for any serde payload.
//! - [`vtk`]: ParaView files: `.vtu` point clouds, `.vtp` discs, `.pvd` time collections.
//! - [`table`]: CSV writing and two-column numeric CSV reading (lab curves).
//! - [`report`]: the files of a run folder (history and crack CSVs, snapshots, specimen picture).
//! - [`plot`]: PNG figures (line, dual-axis, stress–strain, Hudson, stereonet, sections, sweeps).
//!
//! All errors are [`IoError`], whose message always names the file concerned.

#![warn(missing_docs)]

pub mod atomic;
pub mod checkpoint;
pub mod config;
pub mod error;
pub mod input;
pub mod neper;
pub mod plot;
pub mod report;
pub mod table;
pub mod vtk;

#[cfg(test)]
mod testutil;

pub use error::IoError;
