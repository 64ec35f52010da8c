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

mod event;
mod law;
mod material;
mod pair;
mod params;
mod state;

pub use law::{JointOutcome, strain_energy, update};
pub use material::{JointModel, JointStiffnessRule};
pub(crate) use pair::pair_step;
pub use params::JointParams;
pub use state::{JointState, SmoothJoint};
