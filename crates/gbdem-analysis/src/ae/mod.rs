//! Acoustic emission from crack traces: clustering cracks into events, each event's moment
//! tensor and source parameters, and catalogue statistics (physics.md §12).
//!
//! Inputs are plain data ([`AeCrack`]: position, step, time, length scale and the recorded
//! trace of a crack), so the catalogue can be recomputed from a finished run with other
//! windows without re-running the simulation.
//!
//! * [`config`]: the spatial window and duration rules, the three presets
//!   (`hazzard-young`, `zhao2021`, `yade`) and the wave speeds from E, ν, ρ.
//! * [`cluster`]: deterministic space–time clustering.
//! * [`tensor`]: the moment tensor about the event centroid at the step of largest M0.
//! * [`catalogue`]: the event list with source parameters (via
//!   [`crate::moment_tensor`]), counts per T–k region and the b-value (via [`crate::bvalue`]).
//!
//! Units: m, s, N, N·m; magnitudes dimensionless.

pub mod catalogue;
pub mod cluster;
pub mod config;
pub mod tensor;

#[cfg(test)]
mod tests;

pub use catalogue::{AeCatalogue, AeEvent, RegionCounts, ae_catalogue};
pub use cluster::{AeCrack, Cluster, TraceSample, cluster_cracks};
pub use config::{AeConfig, AePreset, DurationRule, SpatialWindow, WaveSpeeds, Windows};
pub use tensor::{PeakTensor, peak_moment_tensor};
