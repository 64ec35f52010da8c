//! Contact models, each a pure function of the step's contact kinematics and its own state.
//!
//! | model | module | used for |
//! |---|---|---|
//! | linear (PFC `linear`) | [`linear`] | every unbonded ball–ball and ball–wall contact |
//! | linear parallel bond (PFC `linearpbond`) | [`parallel_bond`] | intra-grain contacts |
//! | smooth joint (PFC `smoothjoint`) | [`smooth_joint`] | grain-boundary contacts |
//! | flat joint (PFC `flatjoint`) | [`flat_joint`] | intra-grain contacts instead of parallel bonds, and grain boundaries with `grains.boundary = "flat-joint"` |
//!
//! Each model is a folder `src/models/<name>/`: `params.rs` (fixed properties of one contact),
//! `material.rs` (for the bonded models: the material inputs a mineral or interface gives, in
//! PFC's deformability form, and their mapping to one contact's parameters), `state.rs`
//! (what it carries from step to step and its per-contact record in
//! [`crate::interactions::Interactions`]; the linear model keeps only the pair's stored shear
//! force), `law.rs` (the update), `event.rs` (the
//! [`crate::CrackEvent`] of a break, for models that break) and `pair.rs` (`pair_step`, the one
//! entry point the pair pass of [`crate::step`] calls for a ball–ball pair of that model). The
//! [`registry`] lists every model with its PFC name, its documentation page
//! (`docs/models/<name>.md`) and its golden-value file
//! (`crates/gbdem-engine/tests/data/<name>.toml`); the engine tests check that both exist and
//! that the golden suite runs the file. The pair pass computes the [`Kinematics`] of a contact
//! once and hands it to the model of that contact.
//!
//! **Adding a contact model** `<name>`:
//! 1. create the folder `src/models/<name>/` (`mod.rs` re-exporting `params`, `material`,
//!    `state`, `law`, `event`, `pair`) and declare `pub mod <name>;` below;
//! 2. add its one line to [`registry::MODELS`], then write `docs/models/<name>.md`, the golden
//!    file `tests/data/<name>.toml` and its runner in `tests/suite/golden.rs` (the registry test
//!    fails until all three exist);
//! 3. add a variant to [`crate::interactions::PairModel`] and its arm in the pair pass's
//!    dispatch (`step/pair_pass.rs`, `pair_force`), which calls `<name>::pair_step` and nothing
//!    else.
//!
//! Sign conventions (physics.md §1): the normal `n` points from particle 1 to particle 2;
//! normal forces are positive in compression; forces are the forces on particle 2 (particle 1
//! gets the opposite); bond moments act on particle 2.

pub mod flat_joint;
pub mod linear;
mod pair;
pub mod parallel_bond;
pub mod registry;
pub mod smooth_joint;

pub(crate) use pair::{PairSite, PairTally};

use crate::math::{Tilt, Vec3, project_to_plane, twist_in_plane};

/// Stiffnesses per area and radius of a finite-size interface (parallel bond, flat joint) from
/// PFC's deformability inputs: the modulus E* (Pa), the ratio κ* = kn/ks, the radius multiplier
/// λ and the particle radii (m). Returns (kn = E*/(R1 + R2) in Pa/m, ks = kn/κ* in Pa/m,
/// R = λ·min(R1, R2) in m).
#[inline]
pub fn interface_stiffness(emod: f64, kratio: f64, rmul: f64, r1: f64, r2: f64) -> (f64, f64, f64) {
    let kn = emod / (r1 + r2);
    (kn, kn / kratio, rmul * r1.min(r2))
}

/// Relative motion of a contact during one step (physics.md §1.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Unit contact normal now (from particle 1 to particle 2).
    pub n: Vec3,
    /// Rotation of the contact normal during the step (from the previous normal to `n`).
    pub tilt: Tilt,
    /// Gap = distance − (R1 + R2) (m); negative means overlap.
    pub gap: f64,
    /// Translational displacement increment of particle 2 relative to particle 1 at the
    /// contact point, including the spin terms (m); its normal part is the exact change of
    /// the centre distance.
    pub du: Vec3,
    /// The same increment without that correction (the plain contact-point relative
    /// displacement), for the smooth joint, whose frame is fixed in space (m).
    pub du_joint: Vec3,
    /// Relative rotation increment (ω2 − ω1)·Δt (rad).
    pub dtheta: Vec3,
    /// Rotation of the contact plane about `n` during the step, ½(ω1 + ω2)·n Δt (rad).
    pub twist: f64,
}

impl Kinematics {
    /// Normal displacement increment Δuₙ (m, positive = opening).
    #[inline(always)]
    pub fn du_normal(&self) -> f64 {
        self.du.dot(self.n)
    }

    /// Shear displacement increment Δuₛ (m), in the contact plane.
    #[inline(always)]
    pub fn du_shear(&self) -> Vec3 {
        self.du - self.n * self.du.dot(self.n)
    }

    /// Carry a stored tangent-plane vector (shear force, bending moment) onto the current
    /// contact plane: exact tilt from the previous normal to `n`, then the twist about `n`, then a
    /// projection that removes round-off drift (physics.md §1.5).
    #[inline(always)]
    pub fn carry(&self, v: Vec3) -> Vec3 {
        let tilted = self.tilt.rotate(v);
        project_to_plane(twist_in_plane(tilted, self.n, self.twist), self.n)
    }
}
