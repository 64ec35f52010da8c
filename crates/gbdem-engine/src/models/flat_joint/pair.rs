//! The flat joint's entry point of the pair pass.

use super::event::crack_event;
use super::law::{is_spent, update};
use super::state::FlatJoint;
use crate::math::Vec3;
use crate::models::Kinematics;
use crate::models::pair::{PairResponse, PairSite, PairTally};

/// A flat-jointed pair, as the pair pass calls it: one [`update`] of `fj`; every element break
/// adds its released energy and its crack event to `tally`. A joint installed with bonded
/// elements that is spent ([`is_spent`]) is retired: the pair goes back to a linear contact
/// with no stored shear force (`shear`).
#[inline(always)]
pub(crate) fn pair_step(
    kin: &Kinematics,
    shear: &mut Vec3,
    fj: &mut FlatJoint,
    site: &PairSite,
    tally: &mut PairTally,
) -> PairResponse {
    let out = update(kin, &fj.params, &mut fj.state, |br| {
        tally.released += br.energy;
        tally.events.push(crack_event(site, &br));
    });
    tally.slip += out.slip_energy;
    if out.active {
        tally.active += 1;
    }
    let mut response = PairResponse {
        force: out.force,
        moment: out.moment,
        to_linear: false,
    };
    if fj.installed_bonded > 0 && is_spent(&fj.params, &fj.state) {
        // every element broken, the faces open and the balls apart: a plain contact from now
        // on (a joint installed slit or gapped stays one, so that its gap and stress-free
        // position are kept)
        fj.retired = true;
        response.to_linear = true;
        *shear = Vec3::ZERO;
    }
    response
}
