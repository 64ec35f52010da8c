//! Test modules. `common` builds small worlds; the rest are themed suites.

pub mod common;

mod checkpoint;
mod detection;
mod determinism;
mod energy_balance;
mod faults;
mod linear_analytic;
