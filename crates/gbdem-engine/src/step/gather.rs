//! Stage 5, gather: every particle sums the force and torque slots of its pairs and wall pairs
//! in a fixed order (parallel over particles), then the applied loads are added in list order.

use rayon::prelude::*;

use crate::chunks::PARTICLE_CHUNK;
use crate::math::Vec3;
use crate::world::World;

impl World {
    /// Sum the force-pass slots onto the particles (see the module documentation).
    pub(super) fn gather(&mut self) {
        let c = &self.contacts;
        let (pf, tj) = (&c.pairs.force, &c.pairs.torque_j);
        let (row_f, row_t) = (&c.row_force, &c.row_torque);
        let (col_start, col) = (&c.col_start, &c.col);
        let wp = &c.walls;
        let wall_start = &c.wall_start;
        let p = &mut self.particles;
        let work = |(ch, (force, torque)): (usize, (&mut [Vec3], &mut [Vec3]))| {
            for l in 0..force.len() {
                let i = ch * PARTICLE_CHUNK + l;
                let mut f = -row_f[i];
                let mut t = row_t[i];
                for &k in &col[col_start[i] as usize..col_start[i + 1] as usize] {
                    f += pf[k as usize];
                    t += tj[k as usize];
                }
                for k in wall_start[i] as usize..wall_start[i + 1] as usize {
                    f += wp.force[k];
                    t += wp.torque[k];
                }
                force[l] = f;
                torque[l] = t;
            }
        };
        if p.force.len() <= PARTICLE_CHUNK {
            p.force
                .chunks_mut(PARTICLE_CHUNK)
                .zip(p.torque.chunks_mut(PARTICLE_CHUNK))
                .enumerate()
                .for_each(work);
        } else {
            p.force
                .par_chunks_mut(PARTICLE_CHUNK)
                .zip(p.torque.par_chunks_mut(PARTICLE_CHUNK))
                .enumerate()
                .for_each(work);
        }
        for load in &self.loads {
            let i = load.particle as usize;
            p.force[i] += load.force;
            p.torque[i] += load.torque;
        }
    }
}
