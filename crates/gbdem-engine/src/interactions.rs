//! Persistent contact state: ball–ball pairs, parallel bonds, smooth joints, flat joints,
//! ball–wall pairs.
//!
//! Layout (structure-of-arrays, sorted by the key (i, j) with i < j):
//!
//! * `pairs`: every neighbour pair, with its model tag, its link into `bonds`, `joints` or
//!   `flat_joints`, the
//!   stored linear shear force, and the output slots of the last force pass (force on j, torque
//!   on j; the i side is summed per row in `row_force` and `row_torque`). Each slot is written by
//!   exactly one work item.
//! * `bonds`, `joints`, `flat_joints`: one record per installed parallel bond / smooth joint /
//!   flat joint, also sorted by key, so a contiguous range of pairs maps to a contiguous range
//!   of bonds; the force pass splits all three at the same keys and runs the pieces in
//!   parallel without sharing.
//! * `walls`: ball–wall pairs sorted by (particle, wall).
//! * an index rebuilt with the list: `row_start` (the pairs whose i is p are contiguous),
//!   `col_start`/`col` (the pairs whose j is p), `wall_start` (the wall pairs of p) and
//!   `chunk_rows` (the particle rows of each force-pass work item, about 1024 pairs each).
//!   The force pass sums the i-side forces of each row into `row_force`/`row_torque`; the
//!   gather adds the j-side slots in pair order. Both orders are fixed, so sums are exact
//!   repeats for any thread count.
//!
//! A rebuild merges the new candidate pairs with the old list: state carries over for pairs in
//! both; pairs that left the neighbour range are dropped unless they hold an intact bond, a
//! joint or a flat joint (those are never deleted while the run lasts, physics.md §10.3).

use serde::{Deserialize, Serialize};

use crate::chunks::PAIR_CHUNK;
use crate::math::Vec3;
pub use crate::models::flat_joint::FlatJoint;
use crate::models::parallel_bond::BondStatus;
pub use crate::models::parallel_bond::ParallelBond;
pub use crate::models::smooth_joint::SmoothJoint;

/// Link value meaning "no bond or joint".
pub const NO_LINK: u32 = u32::MAX;

/// The model that acts at a ball–ball pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum PairModel {
    /// Linear contact only.
    Linear = 0,
    /// Linear contact plus an intact parallel bond (`link` = bond index).
    ParallelBond = 1,
    /// Smooth joint instead of the linear contact (`link` = joint index).
    SmoothJoint = 2,
    /// Flat joint instead of the linear contact (`link` = flat-joint index).
    FlatJoint = 3,
}

impl PairModel {
    /// Every tag.
    pub const ALL: [PairModel; 4] = [
        PairModel::Linear,
        PairModel::ParallelBond,
        PairModel::SmoothJoint,
        PairModel::FlatJoint,
    ];

    /// The name of the registered contact model ([`crate::models::registry`]) whose
    /// `pair_step` the pair pass calls for a pair with this tag.
    pub fn model_name(self) -> &'static str {
        match self {
            PairModel::Linear => "linear",
            PairModel::ParallelBond => "parallel_bond",
            PairModel::SmoothJoint => "smooth_joint",
            PairModel::FlatJoint => "flat_joint",
        }
    }
}

/// Ball–ball neighbour pairs (structure-of-arrays).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PairSet {
    /// Lower particle index.
    pub i: Vec<u32>,
    /// Higher particle index.
    pub j: Vec<u32>,
    /// Model tag.
    pub model: Vec<PairModel>,
    /// Index into bonds or joints, or [`NO_LINK`].
    pub link: Vec<u32>,
    /// Stored linear shear force (N, on particle j).
    pub shear: Vec<Vec3>,
    /// Output slot: total force on particle j (N); particle i gets the opposite.
    pub force: Vec<Vec3>,
    /// Output slot: torque on particle j (N·m). (The torque on i is summed per row in
    /// [`Interactions::row_torque`].)
    pub torque_j: Vec<Vec3>,
}

impl PairSet {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// Whether there are no pairs.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    #[inline]
    pub(crate) fn key(&self, k: usize) -> u64 {
        pair_key(self.i[k], self.j[k])
    }
}

/// Ball–wall pairs (structure-of-arrays, sorted by (particle, wall)).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WallPairSet {
    /// Particle index.
    pub particle: Vec<u32>,
    /// Wall index.
    pub wall: Vec<u16>,
    /// Stored shear force on the particle (N).
    pub shear: Vec<Vec3>,
    /// Output slot: force on the particle (N).
    pub force: Vec<Vec3>,
    /// Output slot: torque on the particle (N·m).
    pub torque: Vec<Vec3>,
    /// Output slot: normal force (N, ≥ 0).
    pub normal: Vec<f64>,
    /// Output slot: normal stiffness when touching, else 0 (N/m).
    pub kn: Vec<f64>,
}

impl WallPairSet {
    /// Number of ball–wall pairs.
    pub fn len(&self) -> usize {
        self.particle.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.particle.is_empty()
    }
}

/// All persistent contact state of a world.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Interactions {
    /// Ball–ball pairs.
    pub pairs: PairSet,
    /// Parallel bonds, sorted by key.
    pub bonds: Vec<ParallelBond>,
    /// Smooth joints, sorted by key.
    pub joints: Vec<SmoothJoint>,
    /// Flat joints, sorted by key.
    pub flat_joints: Vec<FlatJoint>,
    /// Ball–wall pairs.
    pub walls: WallPairSet,
    /// Pairs whose i is particle p: `row_start[p]..row_start[p + 1]` (length particles + 1).
    pub row_start: Vec<u32>,
    /// Entries of particle p in `col`: `col_start[p]..col_start[p + 1]`.
    pub col_start: Vec<u32>,
    /// Pair indices whose j is the particle, ascending per particle.
    pub col: Vec<u32>,
    /// Wall pairs of particle p: `wall_start[p]..wall_start[p + 1]`.
    pub wall_start: Vec<u32>,
    /// First particle row of each force-pass work item, then the particle count.
    pub chunk_rows: Vec<u32>,
    /// Per particle: sum over its i-side pairs of the force on j from the last force pass (N).
    pub row_force: Vec<Vec3>,
    /// Per particle: sum over its i-side pairs of the torque on i from the last force pass (N·m).
    pub row_torque: Vec<Vec3>,
    /// Positions at the last rebuild (m), for the rebuild trigger.
    pub reference_pos: Vec<Vec3>,
    /// Number of parallel bonds installed so far (for damage ratios).
    pub bonds_installed: usize,
    /// Number of bonded smooth joints installed so far.
    pub joints_installed: usize,
    /// Number of bonded flat-joint elements installed so far.
    pub flat_elements_installed: usize,
    /// Number of rebuilds so far.
    pub rebuilds: u64,
}

/// Sort key of a pair (i < j).
#[inline(always)]
pub fn pair_key(i: u32, j: u32) -> u64 {
    ((i as u64) << 32) | j as u64
}

impl Interactions {
    /// Merge freshly detected candidate pairs (sorted) into the pair list.
    ///
    /// Memory: a first walk over the two sorted lists records where each new pair comes from
    /// (an old pair or a candidate); then the new arrays are built one at a time, each old
    /// array freed as soon as its successor exists, so the old and new lists never coexist in
    /// full (this rebuild is the memory peak of a specimen genesis).
    pub(crate) fn merge_pairs(&mut self, candidates: Vec<(u32, u32)>) {
        /// Marks a `from` entry that indexes the candidates rather than the old pairs.
        const CANDIDATE: u32 = 1 << 31;
        let old = std::mem::take(&mut self.pairs);
        assert!(
            old.len() < CANDIDATE as usize && candidates.len() < CANDIDATE as usize,
            "more than 2^31 pairs"
        );
        let mut from: Vec<u32> = Vec::with_capacity(
            candidates.len() + self.bonds.len() / 8 + self.joints.len() / 8 + 16,
        );
        let (mut a, mut b) = (0usize, 0usize);
        while a < old.len() || b < candidates.len() {
            let ka = if a < old.len() { old.key(a) } else { u64::MAX };
            let kb = if b < candidates.len() {
                pair_key(candidates[b].0, candidates[b].1)
            } else {
                u64::MAX
            };
            if ka == kb {
                from.push(a as u32);
                a += 1;
                b += 1;
            } else if ka < kb {
                if old.model[a] != PairModel::Linear {
                    from.push(a as u32);
                }
                a += 1;
            } else {
                from.push(b as u32 | CANDIDATE);
                b += 1;
            }
        }
        /// The new array: old values where the pair existed, `fresh(candidate)` otherwise.
        fn carry<T: Copy>(from: &[u32], old: Vec<T>, fresh: impl Fn(usize) -> T) -> Vec<T> {
            from.iter()
                .map(|&f| {
                    if f & CANDIDATE != 0 {
                        fresh((f & !CANDIDATE) as usize)
                    } else {
                        old[f as usize]
                    }
                })
                .collect()
        }
        let PairSet {
            i,
            j,
            model,
            link,
            shear,
            force,
            torque_j,
        } = old;
        let new_i = carry(&from, i, |b| candidates[b].0);
        let new_j = carry(&from, j, |b| candidates[b].1);
        drop(candidates);
        self.pairs = PairSet {
            i: new_i,
            j: new_j,
            model: carry(&from, model, |_| PairModel::Linear),
            link: carry(&from, link, |_| NO_LINK),
            shear: carry(&from, shear, |_| Vec3::ZERO),
            force: carry(&from, force, |_| Vec3::ZERO),
            torque_j: carry(&from, torque_j, |_| Vec3::ZERO),
        };
    }

    /// Merge ball–wall candidates (sorted) into the wall-pair list.
    pub(crate) fn merge_walls(&mut self, candidates: &[(u32, u16)]) {
        let old = std::mem::take(&mut self.walls);
        let key = |p: u32, w: u16| ((p as u64) << 16) | w as u64;
        let mut new = WallPairSet::default();
        let mut a = 0usize;
        for &(p, w) in candidates {
            let kb = key(p, w);
            while a < old.len() && key(old.particle[a], old.wall[a]) < kb {
                a += 1;
            }
            let shear = if a < old.len() && key(old.particle[a], old.wall[a]) == kb {
                old.shear[a]
            } else {
                Vec3::ZERO
            };
            new.particle.push(p);
            new.wall.push(w);
            new.shear.push(shear);
            new.force.push(Vec3::ZERO);
            new.torque.push(Vec3::ZERO);
            new.normal.push(0.0);
            new.kn.push(0.0);
        }
        self.walls = new;
    }

    /// Rebuild the row, column, wall and chunk index for `n` particles.
    pub(crate) fn rebuild_index(&mut self, n: usize) {
        let pairs = &self.pairs;
        let mut row_start = vec![0u32; n + 1];
        let mut col_start = vec![0u32; n + 1];
        for k in 0..pairs.len() {
            row_start[pairs.i[k] as usize + 1] += 1;
            col_start[pairs.j[k] as usize + 1] += 1;
        }
        for p in 1..=n {
            row_start[p] += row_start[p - 1];
            col_start[p] += col_start[p - 1];
        }
        let mut fill = col_start.clone();
        let mut col = vec![0u32; pairs.len()];
        for k in 0..pairs.len() {
            let j = pairs.j[k] as usize;
            col[fill[j] as usize] = k as u32;
            fill[j] += 1;
        }
        let mut wall_start = vec![0u32; n + 1];
        for &p in &self.walls.particle {
            wall_start[p as usize + 1] += 1;
        }
        for p in 1..=n {
            wall_start[p] += wall_start[p - 1];
        }
        let mut chunk_rows = vec![0u32];
        let mut acc = 0u32;
        for p in 0..n {
            acc += row_start[p + 1] - row_start[p];
            if acc >= PAIR_CHUNK as u32 && p + 1 < n {
                chunk_rows.push(p as u32 + 1);
                acc = 0;
            }
        }
        chunk_rows.push(n as u32);
        self.row_start = row_start;
        self.col_start = col_start;
        self.col = col;
        self.wall_start = wall_start;
        self.chunk_rows = chunk_rows;
        self.row_force.resize(n, Vec3::ZERO);
        self.row_torque.resize(n, Vec3::ZERO);
    }

    /// Visit the pairs of particle `p`: `(pair index, other particle, p is the pair's i)`, first
    /// the pairs where p is i, then those where p is j, each in pair order.
    #[inline]
    pub fn for_each_pair_index(&self, p: usize, mut f: impl FnMut(usize, usize, bool)) {
        for k in self.row_start[p] as usize..self.row_start[p + 1] as usize {
            f(k, self.pairs.j[k] as usize, true);
        }
        for &k in &self.col[self.col_start[p] as usize..self.col_start[p + 1] as usize] {
            f(k as usize, self.pairs.i[k as usize] as usize, false);
        }
    }

    /// Index of the pair (i, j) (either order), if it is in the list.
    pub fn find_pair(&self, i: u32, j: u32) -> Option<usize> {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        let key = pair_key(a, b);
        let (mut lo, mut hi) = (0usize, self.pairs.len());
        while lo < hi {
            let mid = (lo + hi) / 2;
            let k = self.pairs.key(mid);
            if k < key {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        (lo < self.pairs.len() && self.pairs.key(lo) == key).then_some(lo)
    }

    /// First bond index whose key is ≥ `key`.
    pub(crate) fn bond_lower_bound(&self, key: u64) -> usize {
        self.bonds.partition_point(|b| pair_key(b.i, b.j) < key)
    }

    /// First joint index whose key is ≥ `key`.
    pub(crate) fn joint_lower_bound(&self, key: u64) -> usize {
        self.joints.partition_point(|b| pair_key(b.i, b.j) < key)
    }

    pub(crate) fn flat_lower_bound(&self, key: u64) -> usize {
        self.flat_joints
            .partition_point(|b| pair_key(b.i, b.j) < key)
    }

    /// Number of bonded flat-joint elements.
    pub fn bonded_flat_elements(&self) -> usize {
        self.flat_joints
            .iter()
            .map(|f| f.state.bonded_elements())
            .sum()
    }

    /// Number of intact parallel bonds.
    pub fn intact_bonds(&self) -> usize {
        self.bonds
            .iter()
            .filter(|b| b.status == BondStatus::Intact)
            .count()
    }

    /// Number of joints still bonded.
    pub fn bonded_joints(&self) -> usize {
        self.joints.iter().filter(|j| j.state.bonded).count()
    }
}
