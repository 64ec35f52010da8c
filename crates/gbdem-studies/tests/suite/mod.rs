//! Test modules.

mod cal_spec;
mod sweep_spec;
