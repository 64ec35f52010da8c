//! The linear parallel bond (PFC 5+ `linearpbond`), physics.md §4.
//!
//! A cement disc of radius R̄ = λ̄·min(R1, R2) acts in parallel with the linear contact and
//! carries a normal force, a shear force, a twisting moment and a bending moment:
//!
//! ```text
//! F̄n ← F̄n − k̄n Ā Δun            (compression positive)
//! F̄s ← carry(F̄s) − k̄s Ā Δus
//! M̄t ← M̄t − k̄s J̄ Δθt
//! M̄b ← carry(M̄b) − k̄n Ī Δθb
//! ```
//!
//! with Ā = πR̄², Ī = πR̄⁴/4, J̄ = 2Ī and stiffnesses k̄n = Ē*/L, k̄s = k̄n/κ̄*, L = R1 + R2
//! (stress per length, Pa/m). Rim stresses σ̄ = −F̄n/Ā + β̄|M̄b|R̄/Ī (tension positive) and
//! τ̄ = |F̄s|/Ā + β̄|M̄t|R̄/J̄. Shear strength τ̄c = c̄ − σn tan φ̄ with σn = −F̄n/Ā the mean
//! normal stress (tension positive), capped at σn = σ̄c. The bond breaks in tension when
//! σ̄ ≥ σ̄c, else in shear when τ̄ ≥ τ̄c; on a break it is removed and the linear part stays.

mod event;
mod law;
mod material;
mod pair;
mod params;
mod state;

pub use law::{BondOutcome, rim_stresses, shear_strength, strain_energy, update};
pub use material::BondModel;
pub(crate) use pair::pair_step;
pub use params::BondParams;
pub use state::{BondState, BondStatus, ParallelBond};
