//! placeholder

pub mod grains;
