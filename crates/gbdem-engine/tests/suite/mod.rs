//! Test modules. `common` builds small worlds; the rest are themed suites.

pub mod common;

mod bond_analytic;
mod bond_systems;
mod checkpoint;
mod detection;
mod determinism;
mod energy_balance;
mod faults;
mod flat_joint_analytic;
mod golden;
mod linear_analytic;
mod module_graph;
mod registry;
