//! Parameters of a parallel bond: stiffnesses, radius and strengths, fixed at installation.

use crate::models::interface_stiffness;
use serde::{Deserialize, Serialize};

/// Fixed properties of one bond (set at installation, possibly scattered per bond).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BondParams {
    /// Normal stiffness k̄n (Pa/m).
    pub kn: f64,
    /// Shear stiffness k̄s (Pa/m).
    pub ks: f64,
    /// Bond radius R̄ (m).
    pub radius: f64,
    /// Tensile strength σ̄c (Pa).
    pub ten: f64,
    /// Cohesion c̄ (Pa).
    pub coh: f64,
    /// tan φ̄ of the bond friction angle.
    pub tan_fa: f64,
    /// Moment-contribution factor β̄ (0..1).
    pub mcf: f64,
}

impl BondParams {
    /// Cross-section area Ā = πR̄² (m²).
    #[inline(always)]
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }

    /// Moment of inertia Ī = πR̄⁴/4 (m⁴).
    #[inline(always)]
    pub fn inertia(&self) -> f64 {
        0.25 * std::f64::consts::PI * self.radius.powi(4)
    }

    /// Polar moment of inertia J̄ = 2Ī (m⁴).
    #[inline(always)]
    pub fn polar(&self) -> f64 {
        2.0 * self.inertia()
    }

    /// Parameters from PFC's deformability inputs: Ē* (Pa), κ̄*, λ̄, particle radii (m), and
    /// the strengths σ̄c, c̄ (Pa), φ̄ (degrees), β̄.
    #[allow(clippy::too_many_arguments)]
    pub fn from_deformability(
        emod: f64,
        kratio: f64,
        rmul: f64,
        r1: f64,
        r2: f64,
        ten: f64,
        coh: f64,
        fa_deg: f64,
        mcf: f64,
    ) -> Self {
        let (kn, ks, radius) = interface_stiffness(emod, kratio, rmul, r1, r2);
        Self {
            kn,
            ks,
            radius,
            ten,
            coh,
            tan_fa: fa_deg.to_radians().tan(),
            mcf,
        }
    }
}
