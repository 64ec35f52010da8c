//! Parameters of a flat joint: stiffnesses, radius, element layout and strengths, and the
//! checks of a layout and of an installation.

use crate::models::interface_stiffness;
use serde::{Deserialize, Serialize};

/// Largest number of elements (N_r · N_α) a flat joint may have.
pub const MAX_ELEMENTS: usize = 64;

/// Largest number of rings N_r.
pub const MAX_RINGS: u8 = 8;

/// Largest number of sectors per ring N_α.
pub const MAX_SECTORS: u8 = 16;

/// Checks an element layout: N_r in 1..=[`MAX_RINGS`], N_α in 1..=[`MAX_SECTORS`] and
/// N_r·N_α ≤ [`MAX_ELEMENTS`]. The error says which bound failed.
pub fn check_layout(nr: u8, nal: u8) -> Result<(), String> {
    if !(1..=MAX_RINGS).contains(&nr) {
        return Err(format!(
            "expected a ring count N_r in 1..={MAX_RINGS}, got {nr}"
        ));
    }
    if !(1..=MAX_SECTORS).contains(&nal) {
        return Err(format!(
            "expected a sector count N_α in 1..={MAX_SECTORS}, got {nal}"
        ));
    }
    let n = nr as usize * nal as usize;
    if n > MAX_ELEMENTS {
        return Err(format!(
            "N_r × N_α = {n} elements; at most {MAX_ELEMENTS} are allowed"
        ));
    }
    Ok(())
}

/// Fixed properties of one flat joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatJointParams {
    /// Normal stiffness per area kn (Pa/m).
    pub kn: f64,
    /// Shear stiffness per area ks (Pa/m).
    pub ks: f64,
    /// Interface radius R (m).
    pub radius: f64,
    /// Number of rings N_r (1..=[`MAX_RINGS`]).
    pub nr: u8,
    /// Number of sectors per ring N_α (1..=[`MAX_SECTORS`], N_r·N_α ≤ [`MAX_ELEMENTS`]; checked
    /// by [`crate::World::install_bonds`], and assumed by the geometry).
    pub nal: u8,
    /// Tensile strength σc of a bonded element (Pa).
    pub ten: f64,
    /// Cohesion c of a bonded element (Pa).
    pub coh: f64,
    /// tan φ of the bonded elements' friction angle.
    pub tan_fa: f64,
    /// Friction coefficient μ of unbonded elements.
    pub fric: f64,
}

impl FlatJointParams {
    /// Parameters from PFC's deformability inputs: E* (Pa), κ*, λ, particle radii (m), the
    /// element counts N_r and N_α, the strengths σc, c (Pa), φ (degrees) and μ. As for the
    /// parallel bond, kn = E*/(R1 + R2) and ks = kn/κ*.
    #[allow(clippy::too_many_arguments)]
    pub fn from_deformability(
        emod: f64,
        kratio: f64,
        rmul: f64,
        r1: f64,
        r2: f64,
        nr: u8,
        nal: u8,
        ten: f64,
        coh: f64,
        fa_deg: f64,
        fric: f64,
    ) -> Self {
        let (kn, ks, radius) = interface_stiffness(emod, kratio, rmul, r1, r2);
        Self {
            kn,
            ks,
            radius,
            nr,
            nal,
            ten,
            coh,
            tan_fa: fa_deg.to_radians().tan(),
            fric,
        }
    }

    /// Number of elements N_r · N_α.
    #[inline(always)]
    pub fn elements(&self) -> usize {
        self.nr as usize * self.nal as usize
    }

    /// Interface area A = πR² (m²).
    #[inline(always)]
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }

    /// Second moment of the whole disc about an in-plane axis, I = πR⁴/4 (m⁴).
    #[inline(always)]
    pub fn inertia(&self) -> f64 {
        0.25 * std::f64::consts::PI * self.radius.powi(4)
    }
}
