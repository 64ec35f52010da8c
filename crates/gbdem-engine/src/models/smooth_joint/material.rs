//! The smooth joint's material inputs (the interface's moduli, bond strengths, friction and
//! dilation) and the mapping from them to the parameters of one joint.

use serde::{Deserialize, Serialize};

use super::params::JointParams;
use crate::models::parallel_bond::BondModel;

/// How the stiffness of a smooth joint follows from the interface moduli.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointStiffnessRule {
    /// sj_kn = (E* + Ē*)/(R1 + R2): the joint stands in for both the linear spring and the bond
    /// it replaces, keeping the intra/inter stiffness contrast of the table (default).
    SumOfModuli,
    /// sj_kn = Ē*/(R1 + R2), the same length rule as pb_kn.
    BondModulus,
}

/// The inputs of a grain-boundary smooth joint (SI): the stiffness rule and the moduli it
/// reads, the bond-style strengths and radius multiplier, friction and dilation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointModel {
    /// How the joint stiffness follows from the moduli.
    pub stiffness: JointStiffnessRule,
    /// The interface's linear contact modulus E* (Pa).
    pub linear_emod: f64,
    /// The interface's bond inputs (modulus Ē*, ratio, radius multiplier, strengths).
    pub bond: BondModel,
    /// Friction coefficient μ of the joint.
    pub fric: f64,
    /// Dilation angle ψ (degrees).
    pub dilation_deg: f64,
}

impl JointModel {
    /// Joint parameters for particles of radii r1, r2 (m), with strength factor `s` and
    /// stiffness factor `k`.
    pub fn params(&self, r1: f64, r2: f64, s: f64, k: f64) -> JointParams {
        let modulus = match self.stiffness {
            JointStiffnessRule::SumOfModuli => self.linear_emod + self.bond.emod,
            JointStiffnessRule::BondModulus => self.bond.emod,
        };
        let kn = modulus / (r1 + r2) * k;
        JointParams {
            kn,
            ks: kn / self.bond.kratio,
            radius: self.bond.rmul * r1.min(r2),
            ten: self.bond.ten * s,
            coh: self.bond.coh * s,
            tan_fa: self.bond.fa_deg.to_radians().tan(),
            fric: self.fric,
            tan_da: self.dilation_deg.to_radians().tan(),
        }
    }
}
