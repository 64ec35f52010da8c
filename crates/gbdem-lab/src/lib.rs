//! # gbdem-lab
//!
//! Lab tests on gbdem specimens: uniaxial compression (UCS), Brazilian (diametral
//! compression) and triaxial compression with servo confinement, each a resumable
//! [`run::LabRun`]; and the rock properties measured from them ([`summary`]). SI units; no
//! printing, no file I/O.

pub mod ae;
pub mod cracks;
pub mod error;
pub mod measure;
pub mod params;
pub mod run;
pub mod summary;

pub use cracks::{CrackClass, CrackCounts, CrackPlace, CrackRecord};
pub use error::LabError;
pub use params::{BrazilianJaws, LoadingParams, TestKind};
pub use run::{HistoryRow, LabRun, Phase, StopReason};
