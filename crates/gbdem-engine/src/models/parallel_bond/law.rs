//! The law of the parallel bond: one update of its forces and moments, the rim stresses and
//! the failure test, and its strain energy.

use super::params::BondParams;
use super::state::BondState;
use crate::events::BreakMode;
use crate::models::Kinematics;

/// Outcome of one bond update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BondOutcome {
    /// The bond holds and carries its (updated) state.
    Intact,
    /// The bond broke this step; `before` is the state that broke it and `energy` its strain
    /// energy (J). The caller zeroes the bond.
    Broken {
        /// Failure mode.
        mode: BreakMode,
        /// Forces and moments at the break.
        before: BondState,
        /// Released strain energy (J).
        energy: f64,
    },
}

/// Peak rim normal stress σ̄ (Pa, tension positive) and shear stress τ̄ (Pa).
#[inline(always)]
pub fn rim_stresses(p: &BondParams, s: &BondState) -> (f64, f64) {
    let (a, i, j) = (p.area(), p.inertia(), p.polar());
    let sigma = -s.normal / a + p.mcf * s.bend.length() * p.radius / i;
    let tau = s.shear.length() / a + p.mcf * s.twist.abs() * p.radius / j;
    (sigma, tau)
}

/// Shear strength τ̄c (Pa) at the bond's current mean normal stress.
#[inline(always)]
pub fn shear_strength(p: &BondParams, s: &BondState) -> f64 {
    let sigma_n = -s.normal / p.area();
    p.coh - sigma_n.min(p.ten) * p.tan_fa
}

/// Advance an intact bond by one step and test it for failure.
#[inline(always)]
pub fn update(k: &Kinematics, p: &BondParams, s: &mut BondState) -> BondOutcome {
    let a = p.area();
    let inertia = p.inertia();
    let polar = 2.0 * inertia;
    let dun = k.du_normal();
    let dus = k.du_shear();
    let dtt = k.dtheta.dot(k.n);
    let dtb = k.dtheta - k.n * dtt;
    s.normal -= p.kn * a * dun;
    s.shear = k.carry(s.shear) - dus * (p.ks * a);
    s.twist -= p.ks * polar * dtt;
    s.bend = k.carry(s.bend) - dtb * (p.kn * inertia);
    let (sigma, tau) = rim_stresses(p, s);
    let mode = if sigma >= p.ten {
        Some(BreakMode::Tensile)
    } else if tau >= shear_strength(p, s) {
        Some(BreakMode::Shear)
    } else {
        None
    };
    match mode {
        None => BondOutcome::Intact,
        Some(mode) => {
            let before = *s;
            let energy = strain_energy(p, s);
            *s = BondState::default();
            BondOutcome::Broken {
                mode,
                before,
                energy,
            }
        }
    }
}

/// Bond strain energy ½[F̄n²/(k̄nĀ) + |F̄s|²/(k̄sĀ) + M̄t²/(k̄sJ̄) + |M̄b|²/(k̄nĪ)] (J), §4.6.
#[inline]
pub fn strain_energy(p: &BondParams, s: &BondState) -> f64 {
    let a = p.area();
    let i = p.inertia();
    let j = 2.0 * i;
    0.5 * (s.normal * s.normal / (p.kn * a)
        + s.shear.length_squared() / (p.ks * a)
        + s.twist * s.twist / (p.ks * j)
        + s.bend.length_squared() / (p.kn * i))
}
