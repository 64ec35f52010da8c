//! The linear model's entry point of the pair pass.

use super::law::update;
use super::params::LinearParams;
use crate::math::Vec3;
use crate::models::Kinematics;
use crate::models::pair::{PairResponse, PairTally};

/// The linear contact at a ball–ball pair, as the pair pass calls it: one [`update`] of the
/// stored shear force `shear`; its slip energy and, when the balls overlap, one active contact
/// go to `tally`.
#[inline(always)]
pub(crate) fn pair_step(
    kin: &Kinematics,
    lp: &LinearParams,
    shear: &mut Vec3,
    tally: &mut PairTally,
) -> PairResponse {
    let lf = update(kin, lp, shear);
    let force = lf.total(kin.n);
    tally.slip += lf.slip_energy;
    if kin.gap < 0.0 {
        tally.active += 1;
    }
    PairResponse {
        force,
        moment: Vec3::ZERO,
        to_linear: false,
    }
}
