//! The fixed work-item sizes of every parallel loop of the engine, in one place.
//!
//! Each parallel loop splits its work into chunks of a fixed size that never depends on the
//! thread count, and sums the chunks' partial results in chunk order; that is what keeps the
//! results bitwise identical for any number of threads. Changing a value here changes the
//! order of some floating-point sums, and so the last bits of results (the golden and
//! determinism tests still pass, but runs are no longer bitwise those of before).

/// Pairs per work item of the ball–ball force pass (the pass splits the pair list at particle
/// rows, at about this many pairs each: [`crate::interactions::Interactions::rebuild_index`]),
/// and pairs per partial sum of the contact strain energy ([`crate::World::energy_state`]).
pub(crate) const PAIR_CHUNK: usize = 1024;

/// Ball–wall pairs per work item of the wall pass.
pub(crate) const WALL_PAIR_CHUNK: usize = 1024;

/// Particles per work item of the motion and gather passes and of the per-particle
/// stiffness sums of the time step.
pub(crate) const PARTICLE_CHUNK: usize = 1024;

/// Particles per work item when the neighbour list is built ([`crate::detection::neighbors`]).
pub(crate) const NEIGHBOUR_CHUNK: usize = 2048;
