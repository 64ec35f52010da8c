//! The interface between the pair pass (`crate::step`) and the contact models: what each
//! model's pair entry point `pair_step` is given besides its kinematics and its own state, and
//! what it hands back. Every entry point adds its pair's share to a [`PairTally`] in pair order,
//! so the sums of a work item come out in the same order whatever model acts where.

use crate::events::CrackEvent;
use crate::math::Vec3;

/// Where and when a ball–ball contact is evaluated: what a model's crack-event builder needs
/// besides the model's own state.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PairSite {
    /// Step number of the event.
    pub(crate) step: u64,
    /// Simulated time (s).
    pub(crate) time: f64,
    /// Centre of particle 1 (m).
    pub(crate) pos1: Vec3,
    /// Unit contact normal now, from particle 1 to particle 2.
    pub(crate) normal: Vec3,
    /// Lever arm from the centre of particle 1 to the contact point, along the normal (m).
    pub(crate) lever1: f64,
    /// Index of particle 1 (the lower one).
    pub(crate) particle1: u32,
    /// Index of particle 2.
    pub(crate) particle2: u32,
}

impl PairSite {
    /// The contact point x1 + l1·n (m).
    #[inline(always)]
    pub(crate) fn contact_point(&self) -> Vec3 {
        self.pos1 + self.normal * self.lever1
    }
}

/// Running totals of one work item of the pair pass.
#[derive(Debug, Default)]
pub(crate) struct PairTally {
    /// Slip dissipation (J).
    pub(crate) slip: f64,
    /// Strain energy released by breaks (J).
    pub(crate) released: f64,
    /// Number of active (load-carrying) pairs.
    pub(crate) active: usize,
    /// Crack events, in pair order.
    pub(crate) events: Vec<CrackEvent>,
}

/// What a model's pair entry point hands back to the pair pass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PairResponse {
    /// Force on particle 2 (N), acting at the contact point (particle 1 gets the opposite).
    pub(crate) force: Vec3,
    /// Moment on particle 2 (N·m) on top of the lever-arm torque of the force.
    pub(crate) moment: Vec3,
    /// Whether the pair is a plain linear contact from the next step on (a parallel bond
    /// broke, a spent flat joint was retired).
    pub(crate) to_linear: bool,
}
