//! # gbdem-specimen
//!
//! Specimen genesis for gbdem: vessels, packings in the PFC material-genesis style, the
//! mineral-grain structure (gbdem's Laguerre cells, or imported Neper `.tess` cells and `.tesr`
//! voxel maps), and the assignment of parallel bonds or flat joints (inside grains) and smooth
//! joints, parallel bonds or flat joints (on grain boundaries). SI units throughout; no printing, no file I/O.

pub mod bench;
pub mod error;
pub mod gbm;
pub mod grains;
pub mod packing;
pub mod specimen;
pub mod vessel;

pub use error::SpecimenError;
pub use packing::{
    GenesisParams, GenesisSummary, PackingParams, PackingReport, SizeDistribution, make_packing,
};
pub use specimen::{EngineSettings, Specimen, make_specimen};
pub use vessel::{BrazilianJaws, Vessel};
