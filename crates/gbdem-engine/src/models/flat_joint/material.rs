//! The flat joint's material inputs (PFC's deformability and element strength parameters, as a
//! mineral or an interface gives them) and the mapping from them to the parameters of one
//! flat joint.

use serde::{Deserialize, Serialize};

use super::params::FlatJointParams;
use crate::models::parallel_bond::BondModel;

/// Flat-joint parameters in PFC form (SI), for intra-grain flat joints.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatJointModel {
    /// Effective modulus E* (Pa); kn = E*/(R1 + R2).
    pub emod: f64,
    /// Stiffness ratio κ* = kn/ks.
    pub kratio: f64,
    /// Radius multiplier λ.
    pub rmul: f64,
    /// Element tensile strength σc (Pa).
    pub ten: f64,
    /// Element cohesion c (Pa).
    pub coh: f64,
    /// Element friction angle φ (degrees).
    pub fa_deg: f64,
    /// Friction coefficient μ of broken elements.
    pub fric: f64,
}

impl FlatJointModel {
    /// Flat joints with a parallel bond's modulus, ratio, radius multiplier and strengths, and
    /// friction coefficient `fric` for broken elements.
    pub fn from_bond(b: &BondModel, fric: f64) -> Self {
        Self {
            emod: b.emod,
            kratio: b.kratio,
            rmul: b.rmul,
            ten: b.ten,
            coh: b.coh,
            fa_deg: b.fa_deg,
            fric,
        }
    }

    /// Flat-joint parameters for particles of radii r1, r2 (m) with `nr` × `nal` elements,
    /// strength factor `s` and stiffness factor `k`.
    pub fn params(&self, r1: f64, r2: f64, (nr, nal): (u8, u8), s: f64, k: f64) -> FlatJointParams {
        let mut p = FlatJointParams::from_deformability(
            self.emod,
            self.kratio,
            self.rmul,
            r1,
            r2,
            nr,
            nal,
            self.ten,
            self.coh,
            self.fa_deg,
            self.fric,
        );
        p.ten *= s;
        p.coh *= s;
        p.kn *= k;
        p.ks *= k;
        p
    }
}
