//! Parameters of a smooth joint: stiffnesses, radius, strengths, friction and dilation.

use serde::{Deserialize, Serialize};

/// Fixed properties of one joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointParams {
    /// Normal stiffness per area (Pa/m).
    pub kn: f64,
    /// Shear stiffness per area (Pa/m).
    pub ks: f64,
    /// Joint radius λ·min(R1, R2) (m).
    pub radius: f64,
    /// Tensile strength σc (Pa) while bonded.
    pub ten: f64,
    /// Cohesion c (Pa) while bonded.
    pub coh: f64,
    /// tan φ of the bond friction angle (bonded shear strength).
    pub tan_fa: f64,
    /// Friction coefficient μ of the unbonded joint.
    pub fric: f64,
    /// tan ψ of the dilation angle.
    pub tan_da: f64,
}

impl JointParams {
    /// Joint area A = π radius² (m²).
    #[inline(always)]
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }
}
