//! The crack event of a parallel bond that breaks.

use super::params::BondParams;
use super::state::BondState;
use crate::events::{BondKind, BreakMode, CrackEvent};
use crate::models::pair::PairSite;

/// The crack of a bond with parameters `p` that broke at `site` in `mode`: at the contact
/// point, across the contact normal, with the bond's cross-section, the forces and moments
/// `before` that broke it and the released strain energy `energy` (J).
pub(crate) fn crack_event(
    site: &PairSite,
    p: &BondParams,
    mode: BreakMode,
    before: &BondState,
    energy: f64,
) -> CrackEvent {
    CrackEvent {
        step: site.step,
        time: site.time,
        position: site.contact_point(),
        normal: site.normal,
        radius: p.radius,
        area: p.area(),
        mode,
        kind: BondKind::ParallelBond,
        particle1: site.particle1,
        particle2: site.particle2,
        normal_force: before.normal,
        shear_force: before.shear,
        twist_moment: before.twist,
        bend_moment: before.bend,
        released_energy: energy,
    }
}
