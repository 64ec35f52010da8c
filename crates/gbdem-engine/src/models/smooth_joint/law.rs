//! The law of the smooth joint: one update of its forces (bonded, broken, sliding with
//! dilation), and its strain energy.

use super::params::JointParams;
use super::state::JointState;
use crate::events::BreakMode;
use crate::math::Vec3;

/// Result of one joint update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointOutcome {
    /// Normal force carried (N, compression positive).
    pub normal: f64,
    /// Shear force on particle 2 (N).
    pub shear: Vec3,
    /// Energy dissipated by slip this step (J).
    pub slip_energy: f64,
    /// Set when the bond broke this step: mode, normal and shear force at the break, and the
    /// released strain energy (J).
    pub broke: Option<(BreakMode, f64, Vec3, f64)>,
}

/// Advance a joint by one step; `du` is the relative displacement increment of particle 2 with
/// respect to particle 1 over the step (m), at the contact point or of the centres depending on
/// the [`crate::JointKinematics`].
#[inline(always)]
pub fn update(du: Vec3, p: &JointParams, s: &mut JointState) -> JointOutcome {
    let a = p.area();
    let kna = p.kn * a;
    let ksa = p.ks * a;
    let nj = s.normal;
    let dun = du.dot(nj);
    let dus = du - nj * dun;
    s.normal_elastic -= kna * dun;
    let trial = s.shear - dus * ksa;
    let mut broke = None;
    if s.bonded {
        if -s.normal_elastic / a >= p.ten {
            let energy = strain_energy_of(kna, ksa, s.normal_elastic, trial);
            broke = Some((BreakMode::Tensile, s.normal_elastic, trial, energy));
            s.bonded = false;
            s.broken = Some(BreakMode::Tensile);
        } else {
            let strength = (p.coh + s.normal_elastic / a * p.tan_fa) * a;
            if trial.length() >= strength {
                let energy = strain_energy_of(kna, ksa, s.normal_elastic, trial);
                broke = Some((BreakMode::Shear, s.normal_elastic, trial, energy));
                s.bonded = false;
                s.broken = Some(BreakMode::Shear);
            } else {
                s.shear = trial;
                return JointOutcome {
                    normal: s.normal_elastic,
                    shear: trial,
                    slip_energy: 0.0,
                    broke: None,
                };
            }
        }
    }
    // Unbonded joint (possibly broken in this very step).
    if s.normal_elastic <= 0.0 {
        s.shear = Vec3::ZERO;
        return JointOutcome {
            normal: 0.0,
            shear: Vec3::ZERO,
            slip_energy: 0.0,
            broke,
        };
    }
    let limit = p.fric * s.normal_elastic;
    let mag = trial.length();
    let mut slip_energy = 0.0;
    if mag > limit {
        let ds = if ksa > 0.0 { (mag - limit) / ksa } else { 0.0 };
        s.shear = if mag > 0.0 {
            trial * (limit / mag)
        } else {
            Vec3::ZERO
        };
        slip_energy = limit * ds;
        s.slip += ds;
        s.normal_elastic += kna * p.tan_da * ds;
    } else {
        s.shear = trial;
    }
    JointOutcome {
        normal: s.normal_elastic,
        shear: s.shear,
        slip_energy,
        broke,
    }
}

fn strain_energy_of(kna: f64, ksa: f64, normal: f64, shear: Vec3) -> f64 {
    let mut e = 0.0;
    if kna > 0.0 {
        e += 0.5 * normal * normal / kna;
    }
    if ksa > 0.0 {
        e += 0.5 * shear.length_squared() / ksa;
    }
    e
}

/// Strain energy ½(Fn²/(kn A) + |Fs|²/(ks A)) of a joint with the force it carries (J).
pub fn strain_energy(p: &JointParams, s: &JointState) -> f64 {
    let a = p.area();
    strain_energy_of(p.kn * a, p.ks * a, s.normal_force(), s.shear)
}
