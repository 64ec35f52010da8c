//! The law of the linear contact model: one update of the normal and shear forces, and the
//! slip dissipation and strain energy.

use super::params::LinearParams;
use crate::math::Vec3;
use crate::models::Kinematics;

/// Result of one linear update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearForce {
    /// Normal force (N, compression positive, ≥ 0).
    pub normal: f64,
    /// Shear force on particle 2 (N, in the contact plane).
    pub shear: Vec3,
    /// Energy dissipated by slip this step (J).
    pub slip_energy: f64,
}

impl LinearForce {
    /// No force.
    pub const ZERO: Self = Self {
        normal: 0.0,
        shear: Vec3::ZERO,
        slip_energy: 0.0,
    };

    /// Total force on particle 2 (N).
    #[inline(always)]
    pub fn total(&self, n: Vec3) -> Vec3 {
        n * self.normal + self.shear
    }
}

/// Advance a linear contact by one step. `shear` is the stored shear force (N), updated in
/// place; it is zeroed when the balls do not overlap.
#[inline(always)]
pub fn update(k: &Kinematics, p: &LinearParams, shear: &mut Vec3) -> LinearForce {
    if k.gap >= 0.0 {
        *shear = Vec3::ZERO;
        return LinearForce::ZERO;
    }
    let normal = -p.kn * k.gap;
    // a zero shear force needs no rotation (new contacts, frictionless contacts)
    let carried = if *shear == Vec3::ZERO {
        Vec3::ZERO
    } else {
        k.carry(*shear)
    };
    let dus = k.du_shear();
    let limit = p.fric * normal;
    if limit == 0.0 {
        // frictionless: no shear force; whatever shear spring energy there was is dissipated
        *shear = Vec3::ZERO;
        return LinearForce {
            normal,
            shear: Vec3::ZERO,
            slip_energy: slip_dissipation(carried, Vec3::ZERO, dus, p.ks),
        };
    }
    let trial = carried - dus * p.ks;
    let mag2 = trial.length_squared();
    let mut slip_energy = 0.0;
    let fs = if mag2 > limit * limit {
        let fs = trial * (limit / mag2.sqrt());
        slip_energy = slip_dissipation(carried, fs, dus, p.ks);
        fs
    } else {
        trial
    };
    *shear = fs;
    LinearForce {
        normal,
        shear: fs,
        slip_energy,
    }
}

/// Energy dissipated in a slipping step (J): the work of the mean shear force over the shear
/// increment minus the change of the shear-spring energy,
/// −½(F_old + F_new)·Δuₛ − (|F_new|² − |F_old|²)/(2kₛ). It is zero for an elastic step, equals
/// μFₙ·|Δuₛ| in steady sliding, and keeps the energy ledger consistent with the stored strain
/// energy when the Coulomb limit falls (unloading).
#[inline(always)]
pub fn slip_dissipation(old: Vec3, new: Vec3, dus: Vec3, ks: f64) -> f64 {
    if ks <= 0.0 {
        return 0.0;
    }
    -0.5 * (old + new).dot(dus) - 0.5 * (new.length_squared() - old.length_squared()) / ks
}

/// Strain energy ½(Fₙ²/kₙ + |Fₛ|²/kₛ) of a linear contact (J).
#[inline]
pub fn strain_energy(p: &LinearParams, normal: f64, shear: Vec3) -> f64 {
    let mut e = 0.0;
    if p.kn > 0.0 {
        e += 0.5 * normal * normal / p.kn;
    }
    if p.ks > 0.0 {
        e += 0.5 * shear.length_squared() / p.ks;
    }
    e
}
