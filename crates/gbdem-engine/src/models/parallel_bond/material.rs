//! The parallel bond's material inputs (PFC's deformability and strength parameters, as a
//! mineral or an interface gives them) and the mapping from them to the parameters of one bond.

use serde::{Deserialize, Serialize};

use super::params::BondParams;

/// Parallel-bond parameters in PFC 5+ form (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BondModel {
    /// Bond modulus Ē* (Pa); k̄n = Ē*/(R1 + R2).
    pub emod: f64,
    /// Bond stiffness ratio κ̄*.
    pub kratio: f64,
    /// Radius multiplier λ̄.
    pub rmul: f64,
    /// Moment-contribution factor β̄.
    pub mcf: f64,
    /// Tensile strength σ̄c (Pa).
    pub ten: f64,
    /// Cohesion c̄ (Pa).
    pub coh: f64,
    /// Friction angle φ̄ (degrees).
    pub fa_deg: f64,
}

impl BondModel {
    /// Bond parameters for particles of radii r1, r2 (m), with strength factor `s` and
    /// stiffness factor `k`.
    pub fn params(&self, r1: f64, r2: f64, s: f64, k: f64) -> BondParams {
        let mut p = BondParams::from_deformability(
            self.emod,
            self.kratio,
            self.rmul,
            r1,
            r2,
            self.ten,
            self.coh,
            self.fa_deg,
            self.mcf,
        );
        p.ten *= s;
        p.coh *= s;
        p.kn *= k;
        p.ks *= k;
        p
    }
}
