//! Contact detection: a uniform cell grid and a Verlet neighbour list with a skin.
//!
//! The list holds every pair closer than R1 + R2 + skin and every ball–wall pair with a gap
//! below the skin. It is rebuilt when any particle or wall has moved more than half the skin
//! since the last build, so no contact can form unseen in between. Pairs come out sorted by
//! (i, j) with i < j; [`crate::interactions`] merges them with the previous list so contact
//! history survives the rebuild.

pub mod grid;
pub mod neighbors;
