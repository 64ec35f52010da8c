//! Stage 4a, the pair pass: the forces of every ball–ball pair, over fixed work items of
//! particle rows (parallel), each pair handed to its contact model by [`pair_force`], four
//! unbonded linear pairs at a time where possible (the `batch` kernel, x86-64 with AVX2).

use rayon::prelude::*;

#[cfg(target_arch = "x86_64")]
use super::batch;
use super::kinematics::{PassInput, joint_displacement, pair_geometry, pair_kinematics};
use crate::interactions::{FlatJoint, PairModel, ParallelBond, SmoothJoint};
#[cfg(target_arch = "x86_64")]
use crate::lanes::LANES;
use crate::materials::ball_ball_stiffness;
use crate::math::Vec3;
use crate::models::linear::LinearParams;
use crate::models::{PairSite, PairTally, flat_joint, linear, parallel_bond, smooth_joint};
use crate::params::JointKinematics;
use crate::world::World;

/// Split `s` into consecutive pieces starting at the offsets in `starts` (increasing, first 0).
fn split_at_offsets<'a, T>(mut s: &'a mut [T], starts: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(starts.len());
    let mut at = 0usize;
    for w in 0..starts.len() {
        let end = starts.get(w + 1).copied().unwrap_or(at + s.len());
        let (head, tail) = s.split_at_mut(end - at);
        out.push(head);
        s = tail;
        at = end;
    }
    out
}

/// Mutable slots of one work item of the force pass: a range of particle rows, the pairs of
/// those rows, and the bonds and joints those pairs link to.
struct PairChunk<'a> {
    first_row: usize,
    row_force: &'a mut [Vec3],
    row_torque: &'a mut [Vec3],
    start: usize,
    model: &'a mut [PairModel],
    shear: &'a mut [Vec3],
    force: &'a mut [Vec3],
    torque_j: &'a mut [Vec3],
    bonds: &'a mut [ParallelBond],
    bond_start: usize,
    joints: &'a mut [SmoothJoint],
    joint_start: usize,
    flats: &'a mut [FlatJoint],
    flat_start: usize,
}

/// The force pass of one work item: every pair of its rows in pair order, four unbonded
/// linear pairs at a time where four in a row are unbonded (`batch.rs`), one at a time
/// otherwise; then the i-side row sums, in pair order. Uses the AVX2 copy of the loop where
/// the CPU has AVX2 (the arithmetic, and so the result, is the same).
fn force_chunk(inp: &PassInput, c: PairChunk) -> PairTally {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { force_chunk_avx2(inp, c) };
    }
    force_chunk_body::<false>(inp, c)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn force_chunk_avx2(inp: &PassInput, c: PairChunk) -> PairTally {
    force_chunk_body::<true>(inp, c)
}

/// The loop of [`force_chunk`]; `BATCH` (only in the AVX2 copy) turns the four-pair
/// kernel on.
#[inline(always)]
fn force_chunk_body<const BATCH: bool>(inp: &PassInput, mut c: PairChunk) -> PairTally {
    let mut rep = PairTally::default();
    let count = c.model.len();
    let mut rows = RowSums::new(
        inp,
        c.first_row,
        std::mem::take(&mut c.row_force),
        std::mem::take(&mut c.row_torque),
    );
    let mut local = 0;
    while local < count {
        #[cfg(target_arch = "x86_64")]
        if BATCH
            && local + LANES <= count
            && c.model[local..local + LANES]
                .iter()
                .all(|&m| m == PairModel::Linear)
        {
            let k = c.start + local;
            let range = local..local + LANES;
            match batch::linear_x4(inp, k, &c.shear[range.clone()]) {
                Some(out) => {
                    let (f, tj) = (out.force.to_vecs(), out.torque_j.to_vecs());
                    let (sh, ti) = (out.shear.to_vecs(), out.torque_i.to_vecs());
                    let slip = out.slip.to_array();
                    c.force[range.clone()].copy_from_slice(&f);
                    c.torque_j[range.clone()].copy_from_slice(&tj);
                    c.shear[range].copy_from_slice(&sh);
                    for l in 0..LANES {
                        rep.slip += slip[l];
                        rows.add(k + l, f[l], ti[l]);
                    }
                    rep.active += out.active;
                }
                None => {
                    for l in range {
                        c.force[l] = Vec3::ZERO;
                        c.torque_j[l] = Vec3::ZERO;
                        c.shear[l] = Vec3::ZERO;
                    }
                    for l in 0..LANES {
                        rows.add(k + l, Vec3::ZERO, Vec3::ZERO);
                    }
                }
            }
            local += LANES;
            continue;
        }
        let k = c.start + local;
        let (f, ti) = pair_force(inp, &mut c, k, &mut rep);
        rows.add(k, f, ti);
        local += 1;
    }
    rows.finish();
    rep
}

/// The i-side sums of a work item's rows (force on i is minus the sum, torque on i the sum),
/// fed pair by pair in pair order, so each row is summed in the same order as ever.
struct RowSums<'a, 'b> {
    row_start: &'b [u32],
    first_row: usize,
    force: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    /// Current row (local index) and the pair index where the next row starts.
    row: usize,
    next_start: usize,
    f: Vec3,
    t: Vec3,
}

impl<'a, 'b> RowSums<'a, 'b> {
    fn new(
        inp: &PassInput<'b>,
        first_row: usize,
        force: &'a mut [Vec3],
        torque: &'a mut [Vec3],
    ) -> Self {
        let next_start = if force.is_empty() {
            usize::MAX
        } else {
            inp.row_start[first_row + 1] as usize
        };
        Self {
            row_start: inp.row_start,
            first_row,
            force,
            torque,
            row: 0,
            next_start,
            f: Vec3::ZERO,
            t: Vec3::ZERO,
        }
    }

    /// Close the current row and move to the next one.
    #[inline(always)]
    fn close_row(&mut self) {
        self.force[self.row] = self.f;
        self.torque[self.row] = self.t;
        self.f = Vec3::ZERO;
        self.t = Vec3::ZERO;
        self.row += 1;
        self.next_start = if self.row < self.force.len() {
            self.row_start[self.first_row + self.row + 1] as usize
        } else {
            usize::MAX
        };
    }

    /// Add the (force on j, torque on i) of pair `k`.
    #[inline(always)]
    fn add(&mut self, k: usize, f: Vec3, t: Vec3) {
        while k >= self.next_start {
            self.close_row();
        }
        self.f += f;
        self.t += t;
    }

    /// Close the remaining rows (the last one and any empty ones after it).
    fn finish(mut self) {
        while self.row < self.force.len() {
            self.close_row();
        }
    }
}

/// The linear-contact parameters of the ball–ball pair (a, b) from its materials.
#[inline(always)]
fn linear_params(inp: &PassInput, a: usize, b: usize) -> LinearParams {
    let pm = inp.materials.pair(inp.material[a], inp.material[b]);
    let (kn, ks) = ball_ball_stiffness(inp.radius[a], inp.radius[b], pm);
    LinearParams {
        kn,
        ks,
        fric: pm.fric,
    }
}

/// Force pass of pair `k`: writes the force on j and the torque on j into the pair's slots and
/// returns (force on j, torque on i) for the row sums.
#[inline(always)]
fn pair_force(inp: &PassInput, c: &mut PairChunk, k: usize, rep: &mut PairTally) -> (Vec3, Vec3) {
    let local = k - c.start;
    let a = inp.pi[k] as usize;
    let b = inp.pj[k] as usize;
    let d = inp.pos[b] - inp.pos[a];
    let dist2 = d.length_squared();
    let rsum = inp.radius[a] + inp.radius[b];
    let model = c.model[local];
    if model == PairModel::Linear && dist2 >= rsum * rsum {
        c.shear[local] = Vec3::ZERO;
        c.force[local] = Vec3::ZERO;
        c.torque_j[local] = Vec3::ZERO;
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let g = pair_geometry(inp, a, b, d, dist2);
    let (n, la, lb) = (g.n, g.la, g.lb);
    let site = PairSite {
        step: inp.step,
        time: inp.time,
        pos1: inp.pos[a],
        normal: n,
        lever1: la,
        particle1: a as u32,
        particle2: b as u32,
    };
    // one model entry point per arm; each adds its pair's energies, activity and crack events
    // to the work item's tally
    let out = match model {
        PairModel::Linear => linear::pair_step(
            &pair_kinematics(inp, a, b, d, &g),
            &linear_params(inp, a, b),
            &mut c.shear[local],
            rep,
        ),
        PairModel::ParallelBond => parallel_bond::pair_step(
            &pair_kinematics(inp, a, b, d, &g),
            &linear_params(inp, a, b),
            &mut c.shear[local],
            &mut c.bonds[inp.link[k] as usize - c.bond_start],
            &site,
            rep,
        ),
        PairModel::FlatJoint => flat_joint::pair_step(
            &pair_kinematics(inp, a, b, d, &g),
            &mut c.shear[local],
            &mut c.flats[inp.link[k] as usize - c.flat_start],
            &site,
            rep,
        ),
        PairModel::SmoothJoint => smooth_joint::pair_step(
            joint_displacement(inp, a, b, &g),
            &mut c.joints[inp.link[k] as usize - c.joint_start],
            &site,
            rep,
        ),
    };
    if out.to_linear {
        c.model[local] = PairModel::Linear;
    }
    let (f, moment) = (out.force, out.moment);
    // a translational joint acts at the centres: no torques
    let w = if model == PairModel::SmoothJoint
        && inp.joint_kinematics == JointKinematics::Translational
    {
        Vec3::ZERO
    } else {
        n.cross(f)
    };
    c.force[local] = f;
    c.torque_j[local] = -(w * lb) + moment;
    (f, -(w * la) - moment)
}
impl World {
    /// The pair pass: the forces of every ball–ball pair of the current state (see the module
    /// documentation); `incremental` as in [`World::force_pass`].
    pub(super) fn pair_pass(&mut self, incremental: bool) {
        let c = &mut self.contacts;
        let npairs = c.pairs.len();
        let rows: Vec<usize> = c.chunk_rows.iter().map(|&r| r as usize).collect();
        let nchunks = rows.len().saturating_sub(1);
        let starts: Vec<usize> = rows[..nchunks]
            .iter()
            .map(|&r| c.row_start[r] as usize)
            .collect();
        let lower = |s: usize, len: usize, f: &dyn Fn(u64) -> usize| -> usize {
            if s == 0 {
                0
            } else if s >= npairs {
                len
            } else {
                f(c.pairs.key(s))
            }
        };
        let bond_starts: Vec<usize> = starts
            .iter()
            .map(|&s| lower(s, c.bonds.len(), &|key| c.bond_lower_bound(key)))
            .collect();
        let joint_starts: Vec<usize> = starts
            .iter()
            .map(|&s| lower(s, c.joints.len(), &|key| c.joint_lower_bound(key)))
            .collect();
        let flat_starts: Vec<usize> = starts
            .iter()
            .map(|&s| lower(s, c.flat_joints.len(), &|key| c.flat_lower_bound(key)))
            .collect();
        let pairs = &mut c.pairs;
        let inp = PassInput {
            pos: &self.particles.pos,
            vel: &self.particles.vel,
            angvel: &self.particles.angvel,
            radius: &self.particles.radius,
            material: &self.particles.material,
            materials: &self.materials,
            pi: &pairs.i,
            pj: &pairs.j,
            link: &pairs.link,
            row_start: &c.row_start,
            increment_dt: if incremental { self.dt } else { 0.0 },
            joint_kinematics: self.params.joint_kinematics,
            step: self.step_count,
            time: self.time,
        };
        let mut chunks = Vec::with_capacity(nchunks);
        if nchunks > 0 {
            let row_f = split_at_offsets(&mut c.row_force, &rows[..nchunks]);
            let row_t = split_at_offsets(&mut c.row_torque, &rows[..nchunks]);
            let models = split_at_offsets(&mut pairs.model, &starts);
            let shears = split_at_offsets(&mut pairs.shear, &starts);
            let forces = split_at_offsets(&mut pairs.force, &starts);
            let tjs = split_at_offsets(&mut pairs.torque_j, &starts);
            let bonds = split_at_offsets(&mut c.bonds, &bond_starts);
            let joints = split_at_offsets(&mut c.joints, &joint_starts);
            let flats = split_at_offsets(&mut c.flat_joints, &flat_starts);
            let iter = row_f
                .into_iter()
                .zip(row_t)
                .zip(models)
                .zip(shears)
                .zip(forces)
                .zip(tjs)
                .zip(bonds)
                .zip(joints)
                .zip(flats)
                .enumerate();
            for (
                ci,
                (
                    (
                        ((((((row_force, row_torque), model), shear), force), torque_j), bonds),
                        joints,
                    ),
                    flats,
                ),
            ) in iter
            {
                chunks.push(PairChunk {
                    first_row: rows[ci],
                    row_force,
                    row_torque,
                    start: starts[ci],
                    model,
                    shear,
                    force,
                    torque_j,
                    bonds,
                    bond_start: bond_starts[ci],
                    joints,
                    joint_start: joint_starts[ci],
                    flats,
                    flat_start: flat_starts[ci],
                });
            }
        }
        let reports: Vec<PairTally> = if chunks.len() <= 1 {
            chunks.into_iter().map(|ch| force_chunk(&inp, ch)).collect()
        } else {
            chunks
                .into_par_iter()
                .map(|ch| force_chunk(&inp, ch))
                .collect()
        };
        let mut active = 0;
        for r in reports {
            self.energy.slip += r.slip;
            self.energy.bond_break += r.released;
            active += r.active;
            self.events.extend(r.events);
        }
        self.active_pairs = active;
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::materials::{LinearMaterial, MaterialTable};
    use rand::{Rng, SeedableRng};

    type TestRng = rand_chacha::ChaCha8Rng;

    /// Uniform in [lo, hi).
    fn uniform(rng: &mut TestRng, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// Random linear pairs of every kind the scalar path branches on: overlapping,
    /// listed but apart, exactly touching, frictionless, new (zero stored shear), sticking
    /// and sliding, in random groups.
    fn random_case(rng: &mut TestRng, pairs: usize) -> Case {
        let n = 2 * pairs;
        let mut pos = Vec::with_capacity(n);
        let mut radius = Vec::with_capacity(n);
        let mut shear = Vec::with_capacity(pairs);
        for _ in 0..pairs {
            let (ra, rb) = (uniform(rng, 0.5e-3, 1e-3), uniform(rng, 0.5e-3, 1e-3));
            let dir = Vec3::new(
                uniform(rng, -1.0, 1.0),
                uniform(rng, -1.0, 1.0),
                uniform(rng, -1.0, 1.0),
            )
            .normalize();
            let gap = match rng.next_u64() % 4 {
                0 => uniform(rng, 1e-6, 3e-5), // listed, apart
                1 => 0.0,                      // touching exactly
                _ => -uniform(rng, 0.0, 2e-5), // overlapping
            };
            let a = Vec3::new(
                uniform(rng, -0.01, 0.01),
                uniform(rng, -0.01, 0.01),
                uniform(rng, -0.01, 0.01),
            );
            pos.push(a);
            pos.push(a + dir * (ra + rb + gap));
            radius.push(ra);
            radius.push(rb);
            let s = match rng.next_u64() % 3 {
                0 => Vec3::ZERO,
                1 => Vec3::new(uniform(rng, -1.0, 1.0), 0.3, -0.2) * 1e-3,
                _ => Vec3::new(uniform(rng, -1.0, 1.0), 0.3, -0.2) * 50.0,
            };
            shear.push(s - dir * s.dot(dir));
        }
        let v = |rng: &mut TestRng, s: f64| {
            Vec3::new(
                uniform(rng, -s, s),
                uniform(rng, -s, s),
                uniform(rng, -s, s),
            )
        };
        let vel = (0..n).map(|_| v(rng, 0.5)).collect();
        let angvel = (0..n).map(|_| v(rng, 300.0)).collect();
        let material = (0..n).map(|_| (rng.next_u64() % 2) as u16).collect();
        Case {
            pos,
            vel,
            angvel,
            radius,
            material,
            shear,
        }
    }

    /// Particles (two per pair) and stored shear forces of a test case.
    struct Case {
        pos: Vec<Vec3>,
        vel: Vec<Vec3>,
        angvel: Vec<Vec3>,
        radius: Vec<f64>,
        material: Vec<u16>,
        shear: Vec<Vec3>,
    }

    /// Row forces, row torques, pair forces, torques on j, slip energy, active contacts.
    type Outputs = (Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, f64, usize);

    fn run(inp: &PassInput, shear: &mut [Vec3], batched: bool) -> Outputs {
        let pairs = shear.len();
        let rows = inp.row_start.len() - 1;
        let mut row_force = vec![Vec3::NAN; rows];
        let mut row_torque = vec![Vec3::NAN; rows];
        let mut model = vec![PairModel::Linear; pairs];
        let mut force = vec![Vec3::ZERO; pairs];
        let mut torque_j = vec![Vec3::ZERO; pairs];
        let chunk = PairChunk {
            first_row: 0,
            row_force: &mut row_force,
            row_torque: &mut row_torque,
            start: 0,
            model: &mut model,
            shear,
            force: &mut force,
            torque_j: &mut torque_j,
            bonds: &mut [],
            bond_start: 0,
            joints: &mut [],
            joint_start: 0,
            flats: &mut [],
            flat_start: 0,
        };
        let rep = if batched {
            // SAFETY: the caller checked for AVX2.
            unsafe { force_chunk_avx2(inp, chunk) }
        } else {
            force_chunk_body::<false>(inp, chunk)
        };
        (row_force, row_torque, force, torque_j, rep.slip, rep.active)
    }

    #[test]
    fn four_lane_linear_kernel_is_bitwise_the_scalar_one() {
        if !std::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut rng = TestRng::seed_from_u64(7);
        let materials = MaterialTable::new(vec![
            LinearMaterial::new(1e9, 2.5, 0.5),
            LinearMaterial::new(3e9, 1.5, 0.0),
        ]);
        let pairs = 4003; // not a multiple of four: the tail runs the scalar path
        for _ in 0..3 {
            let Case {
                pos,
                vel,
                angvel,
                radius,
                material,
                shear: shear0,
            } = random_case(&mut rng, pairs);
            let pi: Vec<u32> = (0..pairs as u32).map(|k| 2 * k).collect();
            let pj: Vec<u32> = (0..pairs as u32).map(|k| 2 * k + 1).collect();
            // rows of 0 to 5 pairs (the row sums must follow the pairs across the batches)
            let mut row_start = vec![0u32];
            while (*row_start.last().unwrap() as usize) < pairs {
                let next = *row_start.last().unwrap() as usize + (rng.next_u64() % 6) as usize;
                row_start.push(next.min(pairs) as u32);
            }
            let link = vec![crate::interactions::NO_LINK; pairs];
            let inp = PassInput {
                pos: &pos,
                vel: &vel,
                angvel: &angvel,
                radius: &radius,
                material: &material,
                materials: &materials,
                pi: &pi,
                pj: &pj,
                link: &link,
                row_start: &row_start,
                increment_dt: 1e-6,
                joint_kinematics: JointKinematics::ContactPoint,
                step: 1,
                time: 1e-6,
            };
            let (mut s1, mut s2) = (shear0.clone(), shear0.clone());
            let scalar = run(&inp, &mut s1, false);
            let batched = run(&inp, &mut s2, true);
            let bits = |v: &[Vec3]| -> Vec<[u64; 3]> {
                v.iter().map(|x| x.to_array().map(f64::to_bits)).collect()
            };
            assert_eq!(bits(&s1), bits(&s2), "stored shear");
            assert_eq!(bits(&scalar.0), bits(&batched.0), "row forces");
            assert_eq!(bits(&scalar.1), bits(&batched.1), "row torques");
            assert_eq!(bits(&scalar.2), bits(&batched.2), "pair forces");
            assert_eq!(bits(&scalar.3), bits(&batched.3), "torques on j");
            assert_eq!(scalar.4.to_bits(), batched.4.to_bits(), "slip energy");
            assert_eq!(scalar.5, batched.5, "active contacts");
            for (r, w) in row_start.windows(2).enumerate() {
                let mut sum = Vec3::ZERO;
                for k in w[0] as usize..w[1] as usize {
                    sum += scalar.2[k];
                }
                assert_eq!(sum, batched.0[r], "row {r} sums its pairs in order");
            }
            let sliding = s1
                .iter()
                .zip(&shear0)
                .filter(|(a, b)| a.length() < 0.99 * b.length())
                .count();
            assert!(
                scalar.4 > 0.0 && sliding > 100,
                "the case must include sliding pairs"
            );
        }
    }
}
