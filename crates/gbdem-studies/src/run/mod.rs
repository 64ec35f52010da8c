//! Running the studies through the run layer (`gbdem-run`): a sweep ([`sweep`]), the paper
//! reproduction ([`reproduce`]) and a calibration ([`calibrate`]), each into its folder, with
//! its cases on the run layer's case runner. Nothing else in the crate depends on these.

pub mod calibrate;
pub mod reproduce;
pub mod sweep;
