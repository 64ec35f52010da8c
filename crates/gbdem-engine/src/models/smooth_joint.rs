//! The smooth-joint model (PFC `smoothjoint`, small-strain mode), physics.md §5.
//!
//! A planar interface with a normal n̂ⱼ fixed at installation (in a grain-based model: the
//! Laguerre facet between the two grains, pointing from particle 1's grain to particle 2's).
//! It replaces the linear contact at its pair. Relative motion is projected onto the joint:
//!
//! ```text
//! Δûn = Δu·n̂ⱼ (opening positive)      Δûs = Δu − Δûn n̂ⱼ
//! Fn ← Fn − kn A Δûn                  Fs* = Fs − ks A Δûs
//! ```
//!
//! with A = π(λ·min(R1,R2))² and kn, ks stresses per length (Pa/m); there is no bond moment.
//! By default ([`crate::JointKinematics::ContactPoint`]) Δu is the full contact-point relative
//! displacement including the spin terms, and the force pass applies the joint force at the
//! contact point with its lever-arm torques on both balls, which keeps the joint
//! energy-consistent. With [`crate::JointKinematics::Translational`] (YADE's JCFpm) Δu is the
//! centres' relative displacement and the force acts without torques. This module only sees Δu.
//!
//! * Bonded: a tensile break when −Fn/A ≥ σc; else a shear break when |Fs*| ≥ (c + (Fn/A) tan φ)A,
//!   after which the joint continues unbonded in the same step.
//! * Unbonded: open (Fn ≤ 0) carries nothing; closed it slips at μFn and dilates: each slip Δs
//!   raises Fn by kn A tan ψ Δs.
//! * The elastic normal force is tracked even while the joint is open (it encodes the joint
//!   gap), so an opened joint closes again where its surfaces meet.
//! * No jolt at installation: the joint starts from the current contact force (`sj_setforce`).

use serde::{Deserialize, Serialize};

use crate::events::BreakMode;
use crate::math::Vec3;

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
