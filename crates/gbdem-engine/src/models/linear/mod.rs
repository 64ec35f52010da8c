//! The linear contact model (PFC `linear`, absolute normal mode), physics.md §3.
//!
//! * Normal force Fₙ = kₙ·overlap when the balls overlap (gap < 0), else 0: no tension.
//! * Shear force: the stored force is carried onto the new contact plane, the elastic increment
//!   −kₛΔuₛ is added, and the result is capped at the Coulomb limit μFₙ.
//! * Stiffnesses come from `emod`/`kratio` ([`crate::materials::ball_ball_stiffness`]).
//! * Slip dissipation per slipping step: see [`slip_dissipation`] (the mean-force work minus
//!   the change of spring energy; μFₙ times the slip in steady sliding).
//! * The first step of a new contact counts its whole shear increment (PFC trims it to the
//!   overlapped part of the step; the difference is one step's increment).

mod law;
mod pair;
mod params;

pub use law::{LinearForce, slip_dissipation, strain_energy, update};
pub(crate) use pair::pair_step;
pub use params::LinearParams;
