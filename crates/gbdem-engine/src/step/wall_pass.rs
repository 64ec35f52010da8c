//! Stage 4b, the wall pass: every ball–wall pair gets its linear contact force (parallel over
//! fixed chunks of wall pairs), and the per-wall force totals are summed in chunk order.

use rayon::prelude::*;

use crate::chunks::WALL_PAIR_CHUNK;
use crate::materials::ball_wall_stiffness;
use crate::math::{Tilt, Vec3};
use crate::models::{Kinematics, linear};
use crate::world::World;

/// One chunk of the wall pass: (chunk index, ((((shear, force), torque), normal), kn)).
type WallChunk<'a> = (
    usize,
    (
        (
            ((&'a mut [Vec3], &'a mut [Vec3]), &'a mut [Vec3]),
            &'a mut [f64],
        ),
        &'a mut [f64],
    ),
);

/// Per-wall totals of one chunk of the wall pass.
#[derive(Clone, Copy, Default)]
struct WallTotals {
    force: Vec3,
    normal: f64,
    count: u32,
    kn: f64,
}
impl World {
    /// The wall pass (see the module documentation); `incremental` as in the pair pass.
    pub(super) fn wall_force_pass(&mut self, incremental: bool) {
        let dt = if incremental { self.dt } else { 0.0 };
        let p = &self.particles;
        let walls = &self.walls;
        let nwalls = walls.len();
        let wp = &mut self.contacts.walls;
        let (particle, wall) = (&wp.particle, &wp.wall);
        let work = |(c, ((((shear, force), torque), normal), knv)): WallChunk| {
            let mut slip = 0.0;
            let mut totals = vec![WallTotals::default(); nwalls];
            for l in 0..shear.len() {
                let k = c * WALL_PAIR_CHUNK + l;
                let i = particle[k] as usize;
                let w = &walls[wall[k] as usize];
                let (x, r) = (p.pos[i], p.radius[i]);
                let touch = if w.enabled { w.touch(x, r) } else { None };
                let Some(t) = touch.filter(|t| t.gap < 0.0) else {
                    shear[l] = Vec3::ZERO;
                    force[l] = Vec3::ZERO;
                    torque[l] = Vec3::ZERO;
                    normal[l] = 0.0;
                    knv[l] = 0.0;
                    continue;
                };
                let n = t.normal;
                let lever = -n * (r + 0.5 * t.gap);
                let vw = w.surface_velocity(n);
                let du = (p.vel[i] + p.angvel[i].cross(lever) - vw) * dt;
                let tilt = match w.shape {
                    crate::walls::WallShape::Plane { .. } => Tilt::NONE,
                    _ => w
                        .touch(x - (p.vel[i] - w.velocity) * dt, r)
                        .map_or(Tilt::NONE, |t| Tilt::between(t.normal, n)),
                };
                let kin = Kinematics {
                    n,
                    tilt,
                    gap: t.gap,
                    du,
                    du_joint: du,
                    dtheta: p.angvel[i] * dt,
                    twist: 0.5 * p.angvel[i].dot(n) * dt,
                };
                let (kn, ks) = ball_wall_stiffness(r, &w.material);
                let lp = linear::LinearParams {
                    kn,
                    ks,
                    fric: w.material.fric,
                };
                let lf = linear::update(&kin, &lp, &mut shear[l]);
                slip += lf.slip_energy;
                let f = lf.total(n);
                force[l] = f;
                torque[l] = lever.cross(f);
                normal[l] = lf.normal;
                knv[l] = kn;
                let tot = &mut totals[wall[k] as usize];
                tot.force -= f;
                tot.normal += lf.normal;
                tot.count += 1;
                tot.kn += kn;
            }
            (slip, totals)
        };
        let reports: Vec<(f64, Vec<WallTotals>)> = if wp.len() <= WALL_PAIR_CHUNK {
            wp.shear
                .chunks_mut(WALL_PAIR_CHUNK)
                .zip(wp.force.chunks_mut(WALL_PAIR_CHUNK))
                .zip(wp.torque.chunks_mut(WALL_PAIR_CHUNK))
                .zip(wp.normal.chunks_mut(WALL_PAIR_CHUNK))
                .zip(wp.kn.chunks_mut(WALL_PAIR_CHUNK))
                .enumerate()
                .map(work)
                .collect()
        } else {
            wp.shear
                .par_chunks_mut(WALL_PAIR_CHUNK)
                .zip(wp.force.par_chunks_mut(WALL_PAIR_CHUNK))
                .zip(wp.torque.par_chunks_mut(WALL_PAIR_CHUNK))
                .zip(wp.normal.par_chunks_mut(WALL_PAIR_CHUNK))
                .zip(wp.kn.par_chunks_mut(WALL_PAIR_CHUNK))
                .enumerate()
                .map(work)
                .collect()
        };
        for w in &mut self.walls {
            w.force = Vec3::ZERO;
            w.normal_force_sum = 0.0;
            w.contact_count = 0;
            w.stiffness_sum = 0.0;
        }
        for (slip, totals) in reports {
            self.energy.slip += slip;
            for (w, t) in self.walls.iter_mut().zip(totals) {
                w.force += t.force;
                w.normal_force_sum += t.normal;
                w.contact_count += t.count;
                w.stiffness_sum += t.kn;
            }
        }
    }
}
