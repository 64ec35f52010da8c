//! The flat-joint model (after Potyondy 2012; PFC `flatjoint`), physics.md §6.
//!
//! A flat disc of radius R = λ·min(R1, R2) centred at the contact point, normal to the contact
//! normal n, split into N_r equal-width rings × N_α equal sectors ("elements"). Each element is
//! bonded or not. The interface replaces the linear contact at its pair. Unlike a parallel bond,
//! an element that breaks stays a frictional, no-tension patch of the same interface, so a
//! partly broken joint still resists bending and shear where it is pressed together: this is
//! what raises UCS/BTS and the friction angle over parallel bonds (Potyondy 2012).
//!
//! State and kinematics (gbdem's reading; physics.md §6 leaves them open, see
//! `docs/models/flat_joint.md`):
//!
//! ```text
//! gs ← g − g0                       surface gap (m, opening positive); g the contact gap now
//! θb ← carry(θb) + Δθb              relative bend rotation (rad, in the plane)
//! g(p) = gs + (θb × p)·n            gap at the in-plane point p (from the disc centre)
//! σ(p) = kn g(p)                    bonded: tension allowed (tension positive)
//! σ(p) = kn min(g(p), 0)            unbonded: compression only
//! Fs,e ← carry(Fs,e) − ks Ae (Δus + Δθt n × pe)     element shear force (on particle 2)
//! ```
//!
//! Element normal force Fn,e = ∫σ dA and bending moment −∫σ (p × n) dA are exact closed forms
//! while σ is linear over the element (bonded, or unbonded and fully closed), and also exact
//! closed forms for a partly open unbonded element (integrated along rays, the angular range
//! split where the zero-gap line crosses the element's arcs). The interface
//! force on particle 2 is Σ(−Fn,e n + Fs,e) at the contact point and its moment
//! Σ(Mn,e + pe × Fs,e) about it (twist comes only from the element shear forces).
//!
//! A bonded element breaks in tension when σe = Fn,e/Ae ≥ σc, else in shear when
//! |Fs,e|/Ae ≥ c − σe tan φ (both at the element centroid). A broken element continues in the
//! same step as an unbonded one: no tension, and |Fs,e| ≤ μ·max(−Fn,e, 0). Every element break is
//! one crack.

mod event;
mod geometry;
mod law;
mod material;
mod pair;
mod params;
mod state;

pub use geometry::{ElementGeometry, Layout};
pub use law::{ElementBreak, FlatJointOutcome, is_spent, strain_energy, update};
pub use material::FlatJointModel;
pub(crate) use pair::pair_step;
pub use params::{FlatJointParams, MAX_ELEMENTS, MAX_RINGS, MAX_SECTORS, check_layout};
pub use state::{
    ElementBond, FlatElement, FlatJoint, FlatJointInit, FlatJointState, check_install,
};
