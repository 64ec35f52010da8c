//! State of a smooth joint: its fixed normal, the forces it carries, whether it is bonded, and
//! the record the contact state keeps per joint.

use super::params::JointParams;
use crate::events::BreakMode;
use crate::math::Vec3;
use serde::{Deserialize, Serialize};

/// Persistent state of one joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Unit joint normal n̂ⱼ, fixed in space (points from particle 1's side to particle 2's).
    pub normal: Vec3,
    /// Elastic normal force (N, compression positive); negative values are tension while
    /// bonded, or an open gap of −value/(kn A) once unbonded.
    pub normal_elastic: f64,
    /// Shear force on particle 2 (N), in the joint plane.
    pub shear: Vec3,
    /// Whether the joint is still bonded.
    pub bonded: bool,
    /// How the bond broke, if it did.
    pub broken: Option<BreakMode>,
    /// Accumulated slip along the joint (m).
    pub slip: f64,
}

impl JointState {
    /// A bonded joint with normal `normal` starting from the contact force `force` on
    /// particle 2 (N): the force is split into its joint-normal and joint-plane parts.
    pub fn install(normal: Vec3, force: Vec3, bonded: bool) -> Self {
        let fn_ = force.dot(normal);
        Self {
            normal,
            normal_elastic: fn_,
            shear: force - normal * fn_,
            bonded,
            broken: None,
            slip: 0.0,
        }
    }

    /// Normal force actually carried (N): the elastic value while bonded, else max(0, value).
    #[inline(always)]
    pub fn normal_force(&self) -> f64 {
        if self.bonded {
            self.normal_elastic
        } else {
            self.normal_elastic.max(0.0)
        }
    }
}

/// A smooth-joint record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SmoothJoint {
    /// Lower particle index.
    pub i: u32,
    /// Higher particle index.
    pub j: u32,
    /// Fixed properties.
    pub params: JointParams,
    /// Normal, forces, bonded flag.
    pub state: JointState,
    /// Whether the joint was bonded when installed (for damage ratios).
    pub installed_bonded: bool,
}
