//! Input quantities and their range checks: the bottom of gbdem's parameter types.
//!
//! A key of an input file carries its unit in its name (`isotropic_stress_mpa`, `skin_mm`,
//! `emod_gpa`, `fa_deg`). A parameter type holds such a key as one of the newtypes here
//! ([`Mm`], [`Mpa`], [`Gpa`], [`Deg`]), which keeps the number exactly as written, so a file written back from
//! the type has the same text (x · 10⁶ / 10⁶ is not always x), and gives it in SI on use
//! ([`Mpa::pa`], [`Gpa::pa`], [`Mm::m`], [`Deg::rad`]): the conversion happens in one place, at the edge.
//!
//! [`check`] is the one range check of every key: finite, inside its interval, and at most
//! the cap of its unit ([`Unit::cap`]), so that no value overflows once converted to SI or
//! multiplied inside the engine. Failures are a [`KeyError`] that names the key and what was
//! expected.

mod check;
mod quantity;

pub use check::{Bound, KeyError, at_least_one, at_most_key, check, non_negative, positive};
pub use quantity::{Deg, Gpa, Mm, Mpa, Unit, Written};
