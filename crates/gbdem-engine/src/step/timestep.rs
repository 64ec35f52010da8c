//! Stage 1, the time step: the automatic Δt from the per-particle stiffness sums of the
//! current contacts, or the fixed Δt with density scaling (physics.md §2.2).

use rayon::prelude::*;

use crate::chunks::PARTICLE_CHUNK;
use crate::error::EngineError;
use crate::interactions::PairModel;
use crate::materials::{ball_ball_stiffness, ball_wall_stiffness};
use crate::params::TimeStepMode;
use crate::particles::FLAG_FIXED_VELOCITY;
use crate::world::World;

impl World {
    /// Recompute the automatic time step (and scaled masses when density scaling is on).
    pub fn refresh_timestep(&mut self) -> Result<(), EngineError> {
        let (ktran, krot) = self.stiffness_sums();
        let p = &mut self.particles;
        match self.params.timestep {
            TimeStepMode::Auto { safety } => {
                let mut best = f64::INFINITY;
                for i in 0..p.len() {
                    if p.flags[i] & FLAG_FIXED_VELOCITY != 0 {
                        continue;
                    }
                    let m = 1.0 / p.inv_mass[i];
                    let inertia = 1.0 / p.inv_inertia[i];
                    if ktran[i] > 0.0 {
                        best = best.min((m / ktran[i]).sqrt());
                    }
                    if krot[i] > 0.0 {
                        best = best.min((inertia / krot[i]).sqrt());
                    }
                }
                if best.is_finite() {
                    self.dt = safety * best;
                } else if self.dt <= 0.0 {
                    return Err(EngineError::InvalidParameter(
                        "cannot choose an automatic time step: no particle has any stiffness"
                            .into(),
                    ));
                }
            }
            TimeStepMode::Fixed(dt) => {
                self.dt = dt;
                if self.params.density_scaling {
                    let f = DENSITY_SCALING_SAFETY;
                    for i in 0..p.len() {
                        let s = (dt / f) * (dt / f);
                        p.inv_mass[i] = 1.0 / (ktran[i] * s).max(f64::MIN_POSITIVE);
                        p.inv_inertia[i] = 1.0 / (krot[i] * s).max(f64::MIN_POSITIVE);
                    }
                }
            }
        }
        Ok(())
    }

    /// Per-particle translational and rotational stiffness sums (N/m, N·m/rad) of the current
    /// contacts (physics.md §2.2). A particle without contacts gets the stiffness of one contact
    /// with an equal particle of its own material, or with the stiffest wall, so that a contact
    /// that forms within the next steps stays stable.
    pub fn stiffness_sums(&self) -> (Vec<f64>, Vec<f64>) {
        let p = &self.particles;
        let c = &self.contacts;
        let n = p.len();
        let mut out = vec![(0.0f64, 0.0f64); n];
        let wall_emod = self
            .walls
            .iter()
            .filter(|w| w.enabled)
            .map(|w| (w.material.emod, w.material.kratio))
            .fold((0.0f64, 1.0f64), |acc, m| if m.0 > acc.0 { m } else { acc });
        out.par_chunks_mut(PARTICLE_CHUNK)
            .enumerate()
            .for_each(|(ch, slots)| {
                for (l, slot) in slots.iter_mut().enumerate() {
                    let i = ch * PARTICLE_CHUNK + l;
                    let mut kt = 0.0;
                    let mut kr = 0.0;
                    c.for_each_pair_index(i, |k, _, _| {
                        let (a, b) = (c.pairs.i[k] as usize, c.pairs.j[k] as usize);
                        let d = p.pos[b] - p.pos[a];
                        let dist = d.length();
                        let gap = dist - (p.radius[a] + p.radius[b]);
                        let lever = p.radius[i] + 0.5 * gap.min(0.0);
                        match c.pairs.model[k] {
                            PairModel::Linear | PairModel::ParallelBond => {
                                if gap < 0.0 {
                                    let pm = self.materials.pair(p.material[a], p.material[b]);
                                    let (kn, ks) =
                                        ball_ball_stiffness(p.radius[a], p.radius[b], pm);
                                    kt += kn + ks;
                                    kr += ks * lever * lever;
                                }
                                if c.pairs.model[k] == PairModel::ParallelBond {
                                    let bp = &c.bonds[c.pairs.link[k] as usize].params;
                                    let (ar, ir) = (bp.area(), bp.inertia());
                                    kt += (bp.kn + bp.ks) * ar;
                                    kr +=
                                        bp.ks * ar * lever * lever + bp.kn * ir + bp.ks * 2.0 * ir;
                                }
                            }
                            PairModel::SmoothJoint => {
                                let j = &c.joints[c.pairs.link[k] as usize];
                                if j.state.bonded || j.state.normal_elastic > 0.0 {
                                    let ar = j.params.area();
                                    let s = (j.params.kn + j.params.ks) * ar;
                                    kt += s;
                                    kr += s * lever * lever;
                                }
                            }
                            PairModel::FlatJoint => {
                                // the whole disc as if bonded: an upper bound of the
                                // interface's stiffness in every state
                                let fp = &c.flat_joints[c.pairs.link[k] as usize].params;
                                let (ar, ir) = (fp.area(), fp.inertia());
                                kt += (fp.kn + fp.ks) * ar;
                                kr += fp.ks * ar * lever * lever + fp.kn * ir + fp.ks * 2.0 * ir;
                            }
                        }
                    });
                    *slot = (kt, kr);
                }
            });
        let wp = &c.walls;
        for k in 0..wp.len() {
            let i = wp.particle[k] as usize;
            let w = &self.walls[wp.wall[k] as usize];
            if let Some(t) = w.touch(p.pos[i], p.radius[i])
                && w.enabled
                && t.gap < 0.0
            {
                let (kn, ks) = ball_wall_stiffness(p.radius[i], &w.material);
                out[i].0 += kn + ks;
                out[i].1 += ks * p.radius[i] * p.radius[i];
            }
        }
        let mut ktran = Vec::with_capacity(n);
        let mut krot = Vec::with_capacity(n);
        for (i, &(kt, kr)) in out.iter().enumerate() {
            let r = p.radius[i];
            let (kt, kr) = if kt > 0.0 {
                (kt, kr)
            } else {
                let pm = self.materials.pair(p.material[i], p.material[i]);
                let (kn, ks) = ball_ball_stiffness(r, r, pm);
                let mut fallback = (kn + ks, ks * r * r);
                if wall_emod.0 > 0.0 {
                    let kn_w = std::f64::consts::PI * wall_emod.0 * r;
                    let ks_w = kn_w / wall_emod.1;
                    if kn_w + ks_w > fallback.0 {
                        fallback = (kn_w + ks_w, ks_w * r * r);
                    }
                }
                fallback
            };
            ktran.push(kt);
            krot.push(kr);
        }
        (ktran, krot)
    }
}

/// Safety factor applied in density scaling (the fixed Δt is this fraction of each particle's
/// scaled stability limit).
pub const DENSITY_SCALING_SAFETY: f64 = 0.8;
