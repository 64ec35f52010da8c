//! The crack event of a flat-joint element that breaks.

use super::law::ElementBreak;
use crate::events::{BondKind, CrackEvent};
use crate::math::Vec3;
use crate::models::pair::PairSite;

/// The crack of one element of a flat joint at `site`: at the element's centroid, across the
/// contact normal, with the element's area (and the radius of a disc of that area), the
/// element's forces at the break and the released strain energy. Every element break is one
/// crack.
pub(crate) fn crack_event(site: &PairSite, br: &ElementBreak) -> CrackEvent {
    CrackEvent {
        step: site.step,
        time: site.time,
        position: site.contact_point() + br.offset,
        normal: site.normal,
        radius: (br.area / std::f64::consts::PI).sqrt(),
        area: br.area,
        mode: br.mode,
        kind: BondKind::FlatJoint,
        particle1: site.particle1,
        particle2: site.particle2,
        normal_force: br.normal_force,
        shear_force: br.shear_force,
        twist_moment: 0.0,
        bend_moment: Vec3::ZERO,
        released_energy: br.energy,
    }
}
