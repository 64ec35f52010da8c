//! The crack event of a smooth joint whose bond breaks.

use super::state::SmoothJoint;
use crate::events::{BondKind, BreakMode, CrackEvent};
use crate::math::Vec3;
use crate::models::pair::PairSite;

/// The crack of `joint`, whose bond broke at `site`: at the contact point, across the joint's
/// own normal, with the joint's area; `broke` is the update's (mode, normal force, shear
/// force, released energy) ([`super::JointOutcome::broke`]).
pub(crate) fn crack_event(
    site: &PairSite,
    joint: &SmoothJoint,
    broke: (BreakMode, f64, Vec3, f64),
) -> CrackEvent {
    let (mode, normal_force, shear_force, energy) = broke;
    CrackEvent {
        step: site.step,
        time: site.time,
        position: site.contact_point(),
        normal: joint.state.normal,
        radius: joint.params.radius,
        area: joint.params.area(),
        mode,
        kind: BondKind::SmoothJoint,
        particle1: site.particle1,
        particle2: site.particle2,
        normal_force,
        shear_force,
        twist_moment: 0.0,
        bend_moment: Vec3::ZERO,
        released_energy: energy,
    }
}
