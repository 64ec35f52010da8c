//! State of a parallel bond: the forces and moments it carries, whether it holds, and the
//! record the contact state keeps per bond.

use super::params::BondParams;
use crate::math::Vec3;
use serde::{Deserialize, Serialize};

/// Forces and moments carried by a bond.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BondState {
    /// Normal force F̄n (N, compression positive).
    pub normal: f64,
    /// Shear force F̄s on particle 2 (N).
    pub shear: Vec3,
    /// Twisting moment M̄t about n (N·m).
    pub twist: f64,
    /// Bending moment M̄b (N·m, in the contact plane).
    pub bend: Vec3,
}

/// Whether a bond holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BondStatus {
    /// Intact (PFC `pb_state` 3).
    Intact,
    /// Broken in tension (`pb_state` 1).
    BrokenTension,
    /// Broken in shear (`pb_state` 2).
    BrokenShear,
}

/// A parallel bond record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParallelBond {
    /// Lower particle index.
    pub i: u32,
    /// Higher particle index.
    pub j: u32,
    /// Fixed properties.
    pub params: BondParams,
    /// Forces and moments.
    pub state: BondState,
    /// Intact or broken.
    pub status: BondStatus,
}
