//! The smooth joint's entry point of the pair pass.

use super::event::crack_event;
use super::law::update;
use super::state::SmoothJoint;
use crate::math::Vec3;
use crate::models::pair::{PairResponse, PairSite, PairTally};

/// A jointed pair, as the pair pass calls it: one [`update`] of `joint` with the relative
/// displacement increment `du` (m; contact point or centres, per the
/// [`crate::JointKinematics`]). The joint is active while bonded or pressed; on a break the
/// released energy and the crack event go to `tally` (the joint stays, unbonded).
#[inline(always)]
pub(crate) fn pair_step(
    du: Vec3,
    joint: &mut SmoothJoint,
    site: &PairSite,
    tally: &mut PairTally,
) -> PairResponse {
    let out = update(du, &joint.params, &mut joint.state);
    let force = joint.state.normal * out.normal + out.shear;
    tally.slip += out.slip_energy;
    if joint.state.bonded || out.normal > 0.0 {
        tally.active += 1;
    }
    if let Some(broke) = out.broke {
        tally.released += broke.3;
        tally.events.push(crack_event(site, joint, broke));
    }
    PairResponse {
        force,
        moment: Vec3::ZERO,
        to_linear: false,
    }
}
