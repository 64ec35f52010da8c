//! The parallel bond's entry point of the pair pass: the linear contact and the bond in
//! parallel.

use super::event::crack_event;
use super::law::{BondOutcome, update};
use super::state::{BondStatus, ParallelBond};
use crate::events::BreakMode;
use crate::math::Vec3;
use crate::models::Kinematics;
use crate::models::linear::{self, LinearParams};
use crate::models::pair::{PairResponse, PairSite, PairTally};

/// A bonded pair, as the pair pass calls it: the linear contact (stored shear force `shear`,
/// parameters `lp`) plus one [`update`] of the intact bond `bond`. A bonded pair is always
/// active. On a break the bond records its mode, the released energy and the crack event go to
/// `tally`, and the pair goes back to a linear contact.
#[inline(always)]
pub(crate) fn pair_step(
    kin: &Kinematics,
    lp: &LinearParams,
    shear: &mut Vec3,
    bond: &mut ParallelBond,
    site: &PairSite,
    tally: &mut PairTally,
) -> PairResponse {
    let mut out = linear::pair_step(kin, lp, shear, tally);
    if kin.gap >= 0.0 {
        tally.active += 1;
    }
    match update(kin, &bond.params, &mut bond.state) {
        BondOutcome::Intact => {
            out.force += kin.n * bond.state.normal + bond.state.shear;
            out.moment = kin.n * bond.state.twist + bond.state.bend;
        }
        BondOutcome::Broken {
            mode,
            before,
            energy,
        } => {
            bond.status = match mode {
                BreakMode::Tensile => BondStatus::BrokenTension,
                BreakMode::Shear => BondStatus::BrokenShear,
            };
            out.to_linear = true;
            tally.released += energy;
            tally
                .events
                .push(crack_event(site, &bond.params, mode, &before, energy));
        }
    }
    out
}
