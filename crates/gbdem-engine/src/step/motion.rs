//! Stage 2, motion: the central-difference update of every particle with Cundall local
//! damping, then the walls; the energies of the step and the fault check.

use rayon::prelude::*;

use crate::chunks::PARTICLE_CHUNK;
use crate::error::EngineError;
use crate::math::Vec3;
use crate::particles::FLAG_FIXED_VELOCITY;
use crate::world::World;

/// One chunk of the motion pass: (chunk index, ((positions, velocities), spins)).
type MotionChunk<'a> = (usize, ((&'a mut [Vec3], &'a mut [Vec3]), &'a mut [Vec3]));

/// Totals of one motion chunk.
#[derive(Default, Clone, Copy)]
struct MotionReport {
    damping: f64,
    body_work: f64,
    boundary_work: f64,
    max_disp2: f64,
    bad: Option<(usize, &'static str)>,
}
impl World {
    pub(super) fn motion(&mut self) -> Result<(), EngineError> {
        let dt = self.dt;
        let alpha = self.params.local_damping;
        let g = self.params.gravity;
        let p = &mut self.particles;
        let (force, torque) = (&p.force, &p.torque);
        let (inv_m, inv_i, mass, flags) = (&p.inv_mass, &p.inv_inertia, &p.mass, &p.flags);
        let reference = &self.contacts.reference_pos;
        let domain = self.domain;
        let work = |(c, ((pos, vel), angvel)): MotionChunk| {
            let mut rep = MotionReport::default();
            for l in 0..pos.len() {
                let i = c * PARTICLE_CHUNK + l;
                if flags[i] & FLAG_FIXED_VELOCITY != 0 {
                    rep.boundary_work -= (force[i].dot(vel[l]) + torque[i].dot(angvel[l])) * dt;
                } else {
                    let f = force[i] + g * mass[i];
                    let t = torque[i];
                    let fd = damping_force(f, vel[l], alpha);
                    let td = damping_force(t, angvel[l], alpha);
                    let v = vel[l] + (f + fd) * (inv_m[i] * dt);
                    let w = angvel[l] + (t + td) * (inv_i[i] * dt);
                    rep.damping -= (fd.dot(v) + td.dot(w)) * dt;
                    rep.body_work += (g * mass[i]).dot(v) * dt;
                    vel[l] = v;
                    angvel[l] = w;
                }
                pos[l] += vel[l] * dt;
                let d2 = (pos[l] - reference[i]).length_squared();
                rep.max_disp2 = rep.max_disp2.max(d2);
                // NaN fails every comparison, so the box test also catches a non-finite
                // position or velocity; the spin is checked on its own
                if rep.bad.is_none() && !(domain.contains(pos[l]) && angvel[l].is_finite()) {
                    rep.bad = Some((
                        i,
                        if !vel[l].is_finite() {
                            "velocity"
                        } else if !angvel[l].is_finite() {
                            "angular velocity"
                        } else if !pos[l].is_finite() {
                            "position"
                        } else {
                            "domain"
                        },
                    ));
                }
            }
            rep
        };
        let reports: Vec<MotionReport> = if p.pos.len() <= PARTICLE_CHUNK {
            p.pos
                .chunks_mut(PARTICLE_CHUNK)
                .zip(p.vel.chunks_mut(PARTICLE_CHUNK))
                .zip(p.angvel.chunks_mut(PARTICLE_CHUNK))
                .enumerate()
                .map(work)
                .collect()
        } else {
            p.pos
                .par_chunks_mut(PARTICLE_CHUNK)
                .zip(p.vel.par_chunks_mut(PARTICLE_CHUNK))
                .zip(p.angvel.par_chunks_mut(PARTICLE_CHUNK))
                .enumerate()
                .map(work)
                .collect()
        };
        let mut max_disp2 = 0.0f64;
        let mut bad = None;
        for r in &reports {
            self.energy.damping += r.damping;
            self.energy.body_work += r.body_work;
            self.energy.boundary_work += r.boundary_work;
            max_disp2 = max_disp2.max(r.max_disp2);
            if bad.is_none() {
                bad = r.bad;
            }
        }
        for load in &self.loads {
            let i = load.particle as usize;
            self.energy.boundary_work +=
                (load.force.dot(p.vel[i]) + load.torque.dot(p.angvel[i])) * dt;
        }
        for w in &mut self.walls {
            if !w.enabled {
                w.advance(dt);
                continue;
            }
            let radial = match w.shape {
                crate::walls::WallShape::Cylinder { .. } => w.radial_velocity,
                _ => 0.0,
            };
            self.energy.boundary_work -=
                (w.force.dot(w.velocity) + w.normal_force_sum * radial) * dt;
            w.advance(dt);
        }
        if let Some((_, "domain")) = bad
            && self.params.domain_exit == crate::params::DomainExit::Stop
        {
            bad = self.stop_escaped();
        }
        self.max_displacement = max_disp2.sqrt();
        if let Some((i, what)) = bad {
            let step = self.step_count + 1;
            return Err(if what == "domain" {
                EngineError::LeftDomain {
                    step,
                    particle: i,
                    position: self.particles.pos[i],
                }
            } else {
                EngineError::NonFinite {
                    step,
                    particle: i,
                    quantity: what,
                }
            });
        }
        Ok(())
    }

    /// [`crate::params::DomainExit::Stop`]: every particle outside the domain goes back onto
    /// its boundary and stops for good (in index order, so deterministic); returns the first
    /// non-finite particle, if any, for the caller to report.
    fn stop_escaped(&mut self) -> Option<(usize, &'static str)> {
        let domain = self.domain;
        let p = &mut self.particles;
        for i in 0..p.len() {
            if !(p.pos[i].is_finite() && p.vel[i].is_finite() && p.angvel[i].is_finite()) {
                return Some((i, "position"));
            }
            if !domain.contains(p.pos[i]) {
                p.pos[i] = p.pos[i].clamp(domain.min, domain.max);
                p.vel[i] = Vec3::ZERO;
                p.angvel[i] = Vec3::ZERO;
                p.flags[i] |= FLAG_FIXED_VELOCITY;
                self.ejected += 1;
            }
        }
        None
    }
}

/// Cundall local damping force F_d,k = −α |F_k| sign(v_k) per component (physics.md §2.3).
#[inline(always)]
fn damping_force(f: Vec3, v: Vec3, alpha: f64) -> Vec3 {
    #[inline(always)]
    fn sgn(x: f64) -> f64 {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }
    }
    Vec3::new(
        -alpha * f.x.abs() * sgn(v.x),
        -alpha * f.y.abs() * sgn(v.y),
        -alpha * f.z.abs() * sgn(v.z),
    )
}
