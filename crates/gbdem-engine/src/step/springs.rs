//! The load-carrying springs of the ball–ball pairs: a read-only query of the current state for
//! affine-stiffness estimates (`gbdem_analysis::elastic`), not a stage of the step.

use crate::interactions::PairModel;
use crate::materials::ball_ball_stiffness;
use crate::math::Vec3;
use crate::world::World;

impl World {
    /// The springs of every ball–ball pair that carries load now, in pair order: an
    /// overlapping linear contact (normal along the centre line), a parallel bond (its k̄n Ā and
    /// k̄s Ā, along the centre line, on top of the linear spring) and a bonded or closed smooth
    /// joint (kn A and ks A along the joint normal). Walls are left out. For affine-stiffness
    /// estimates of a specimen (`gbdem_analysis::elastic`).
    pub fn springs(&self) -> Vec<Spring> {
        let p = &self.particles;
        let c = &self.contacts;
        let mut out = Vec::new();
        for k in 0..c.pairs.len() {
            let (a, b) = (c.pairs.i[k] as usize, c.pairs.j[k] as usize);
            let branch = p.pos[b] - p.pos[a];
            let along = branch.normalize();
            let overlap = branch.length() < p.radius[a] + p.radius[b];
            let (mut kn, mut ks, mut direction) = (0.0, 0.0, along);
            match c.pairs.model[k] {
                PairModel::Linear | PairModel::ParallelBond => {
                    if overlap {
                        let pm = self.materials.pair(p.material[a], p.material[b]);
                        (kn, ks) = ball_ball_stiffness(p.radius[a], p.radius[b], pm);
                    }
                    if c.pairs.model[k] == PairModel::ParallelBond {
                        let bp = &c.bonds[c.pairs.link[k] as usize].params;
                        kn += bp.kn * bp.area();
                        ks += bp.ks * bp.area();
                    }
                }
                PairModel::SmoothJoint => {
                    let j = &c.joints[c.pairs.link[k] as usize];
                    if j.state.bonded || j.state.normal_elastic > 0.0 {
                        (kn, ks) = (j.params.kn * j.params.area(), j.params.ks * j.params.area());
                        direction = j.state.normal;
                    }
                }
                PairModel::FlatJoint => {
                    let f = &c.flat_joints[c.pairs.link[k] as usize];
                    if f.state.bonded_elements() > 0 || f.state.gap < 0.0 {
                        (kn, ks) = (f.params.kn * f.params.area(), f.params.ks * f.params.area());
                    }
                }
            }
            if kn > 0.0 {
                out.push(Spring {
                    branch,
                    direction,
                    kn,
                    ks,
                });
            }
        }
        out
    }
}

/// One load-carrying ball–ball spring ([`World::springs`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// Branch vector from the lower-index ball's centre to the other's (m).
    pub branch: Vec3,
    /// Unit direction of the normal spring: the centre line, or a joint's normal.
    pub direction: Vec3,
    /// Normal stiffness (N/m).
    pub kn: f64,
    /// Shear stiffness (N/m), acting across `direction`.
    pub ks: f64,
}
