//! The world: everything a run needs to continue, and nothing else.
//!
//! A [`World`] is plain data (serde), so a checkpoint is the world itself: particles, walls,
//! contact state, bonds and joints, the RNG, the step counter, the time and the energy ledger.
//! Restoring it and stepping gives bitwise the same trajectory as never stopping.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::chunks::PAIR_CHUNK;
use crate::energy::{EnergyLedger, EnergyState};
use crate::error::EngineError;
use crate::events::CrackEvent;
use crate::interactions::{
    FlatJoint, Interactions, NO_LINK, PairModel, ParallelBond, SmoothJoint, pair_key,
};
use crate::materials::{MaterialTable, ball_ball_stiffness, ball_wall_stiffness};
use crate::math::{Aabb, Vec3};
use crate::models::flat_joint::{
    self, ElementBond, FlatJointInit, FlatJointParams, FlatJointState,
};
use crate::models::linear::{self, LinearParams};
use crate::models::parallel_bond::{self, BondParams, BondState, BondStatus};
use crate::models::smooth_joint::{self, JointParams, JointState};
use crate::params::{StepParams, TimeStepMode};
use crate::particles::{FLAG_FIXED_VELOCITY, ParticleSet};
use crate::walls::Wall;

/// A force and torque applied to one particle every step (N, N·m), e.g. in tests or for
/// membrane loading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AppliedLoad {
    /// Particle index.
    pub particle: u32,
    /// Force (N).
    pub force: Vec3,
    /// Torque (N·m).
    pub torque: Vec3,
}

/// What a bond-installation callback sees of one candidate contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondCandidate {
    /// Pair index in the neighbour list.
    pub pair: usize,
    /// Lower particle index.
    pub i: u32,
    /// Higher particle index.
    pub j: u32,
    /// Gap (m), negative for overlap.
    pub gap: f64,
    /// Unit contact normal from i to j.
    pub normal: Vec3,
    /// Current contact force on j (N).
    pub force: Vec3,
}

/// What to install at a candidate contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BondSpec {
    /// A parallel bond with these properties (in parallel with the linear contact).
    Parallel(BondParams),
    /// A smooth joint replacing the linear contact.
    Joint {
        /// Properties.
        params: JointParams,
        /// Unit joint normal, pointing from i's side to j's side.
        normal: Vec3,
        /// Whether the joint starts bonded.
        bonded: bool,
    },
    /// A flat joint replacing the linear contact.
    Flat {
        /// Properties.
        params: FlatJointParams,
        /// How it starts: bonded, slit or gapped.
        init: FlatJointInit,
    },
}

/// Counts of what an installation added.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct InstallReport {
    /// Parallel bonds installed.
    pub parallel_bonds: usize,
    /// Smooth joints installed.
    pub smooth_joints: usize,
    /// Flat joints installed.
    #[serde(default)]
    pub flat_joints: usize,
}

/// The complete simulation state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct World {
    /// The spheres.
    pub particles: ParticleSet,
    /// The walls.
    pub walls: Vec<Wall>,
    /// Linear contact materials (particles refer to them by index).
    pub materials: MaterialTable,
    /// Step constants.
    pub params: StepParams,
    /// Particles outside this box stop the run (m).
    pub domain: Aabb,
    /// Applied loads.
    pub loads: Vec<AppliedLoad>,
    /// Contact state.
    pub contacts: Interactions,
    /// The run's random-number generator (used at bond installation for strength scatter).
    pub rng: ChaCha8Rng,
    /// Energies accumulated so far.
    pub energy: EnergyLedger,
    pub(crate) step_count: u64,
    pub(crate) time: f64,
    pub(crate) dt: f64,
    pub(crate) ready: bool,
    pub(crate) max_displacement: f64,
    /// Largest radius increase since the last neighbour-list rebuild (m), from
    /// [`World::scale_radii`]; zero after every rebuild, so never stored.
    #[serde(skip)]
    pub(crate) radius_growth: f64,
    pub(crate) active_pairs: usize,
    /// Particles stopped at the domain boundary ([`crate::params::DomainExit::Stop`]).
    pub ejected: u64,
    pub(crate) events: Vec<CrackEvent>,
    /// Wall-clock seconds per stage (not saved in checkpoints).
    #[serde(skip)]
    pub timings: crate::profile::StageTimes,
}

impl World {
    /// A world from its parts; `seed` seeds the run's RNG. Nothing is computed until the first
    /// step (or [`World::prepare`]).
    pub fn new(
        particles: ParticleSet,
        materials: MaterialTable,
        walls: Vec<Wall>,
        params: StepParams,
        domain: Aabb,
        seed: u64,
    ) -> Self {
        let dt = match params.timestep {
            TimeStepMode::Fixed(dt) => dt,
            TimeStepMode::Auto { .. } => 0.0,
        };
        Self {
            particles,
            walls,
            materials,
            params,
            domain,
            loads: Vec::new(),
            contacts: Interactions::default(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            energy: EnergyLedger::default(),
            step_count: 0,
            time: 0.0,
            dt,
            ready: false,
            max_displacement: 0.0,
            radius_growth: 0.0,
            active_pairs: 0,
            ejected: 0,
            events: Vec::new(),
            timings: Default::default(),
        }
    }

    /// Steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.step_count
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Current time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of active ball–ball contacts in the last force pass: touching pairs, intact
    /// bonds, and joints that are bonded or closed.
    pub fn active_contacts(&self) -> usize {
        self.active_pairs
    }

    /// Number of touching ball–wall contacts in the last force pass.
    pub fn active_wall_contacts(&self) -> usize {
        self.walls.iter().map(|w| w.contact_count as usize).sum()
    }

    /// Mean coordination number 2·(active ball–ball contacts)/(particles).
    pub fn coordination_number(&self) -> f64 {
        if self.particles.is_empty() {
            return 0.0;
        }
        2.0 * self.active_pairs as f64 / self.particles.len() as f64
    }

    /// Take the crack events emitted since the last call.
    pub fn take_events(&mut self) -> Vec<CrackEvent> {
        std::mem::take(&mut self.events)
    }

    /// Whether the state is prepared (neighbour list built, forces computed).
    pub fn is_prepared(&self) -> bool {
        self.ready
    }

    /// Multiply every radius by `factor` (> 0), masses and inertias following, without
    /// rebuilding the neighbour list: the growth counts towards the rebuild trigger, so the
    /// list stays complete. For genesis (grain scaling); contact state is kept.
    pub fn scale_radii(&mut self, factor: f64) {
        let p = &mut self.particles;
        let mut largest = 0.0f64;
        for i in 0..p.len() {
            p.radius[i] *= factor;
            p.refresh_mass(i);
            largest = largest.max(p.radius[i]);
        }
        if factor > 1.0 {
            self.radius_growth += largest * (1.0 - 1.0 / factor);
        }
    }

    /// Set the radii of the listed particles, `(index, radius in m)`, each no smaller than
    /// its current one, masses and inertias following, without rebuilding the neighbour list:
    /// the largest increase counts towards the rebuild trigger, so the list stays complete.
    /// For genesis (floater growth); contact state is kept.
    pub fn grow_radii(&mut self, grown: &[(usize, f64)]) {
        let p = &mut self.particles;
        let mut largest = 0.0f64;
        for &(i, r) in grown {
            largest = largest.max(r - p.radius[i]);
            p.radius[i] = r.max(p.radius[i]);
            p.refresh_mass(i);
        }
        self.radius_growth += largest;
    }

    /// Mark the derived state stale (after editing particles or walls by hand); the next step
    /// rebuilds the neighbour list and recomputes the forces first.
    pub fn invalidate(&mut self) {
        self.ready = false;
    }

    /// Change the time-step rule; the next step uses it.
    pub fn set_timestep_mode(&mut self, mode: TimeStepMode) -> Result<(), EngineError> {
        self.params.timestep = mode;
        if let TimeStepMode::Fixed(dt) = mode {
            self.dt = dt;
        }
        if self.ready {
            self.refresh_timestep()?;
        }
        Ok(())
    }

    /// Check parameters and particle data before a run.
    pub fn validate(&self) -> Result<(), EngineError> {
        let bad = |m: String| Err(EngineError::InvalidParameter(m));
        let p = &self.particles;
        if p.is_empty() {
            return bad("the world has no particles".into());
        }
        if self.params.skin.is_nan() || self.params.skin <= 0.0 {
            return bad(format!("skin must be > 0 m, got {}", self.params.skin));
        }
        if !(0.0..1.0).contains(&self.params.local_damping) {
            return bad(format!(
                "local damping must lie in [0, 1), got {}",
                self.params.local_damping
            ));
        }
        match self.params.timestep {
            TimeStepMode::Auto { safety } if !(positive(safety) && safety <= 1.0) => {
                return bad(format!(
                    "time-step safety factor must lie in (0, 1], got {safety}"
                ));
            }
            TimeStepMode::Fixed(dt) if !(positive(dt) && dt.is_finite()) => {
                return bad(format!("fixed time step must be > 0 s, got {dt}"));
            }
            TimeStepMode::Auto { .. } if self.params.density_scaling => {
                return bad("density scaling needs a fixed time step".into());
            }
            _ => {}
        }
        for i in 0..p.len() {
            if !positive(p.radius[i]) || !positive(p.density[i]) {
                return bad(format!(
                    "particle {i}: radius and density must be > 0 (got {} m, {} kg/m³)",
                    p.radius[i], p.density[i]
                ));
            }
            if p.material[i] as usize >= self.materials.len() {
                return bad(format!(
                    "particle {i}: material {} does not exist ({} materials)",
                    p.material[i],
                    self.materials.len()
                ));
            }
            if !self.domain.contains(p.pos[i]) {
                return bad(format!("particle {i} starts outside the domain"));
            }
        }
        Ok(())
    }

    /// Install bonds and joints at every linear contact with gap ≤ `gap_tolerance` (m) for
    /// which `spec` returns a specification (PFC `contact method bond gap g`). Candidates are
    /// visited in pair order and `spec` may draw from the run's RNG, so scatter is
    /// reproducible and independent of the thread count. Joints start from the contact's
    /// current force (no jolt); parallel bonds start unloaded next to the linear contact.
    /// A flat joint with a bad layout or gap is an [`EngineError::InvalidParameter`], and the
    /// contacts are then left as they were.
    pub fn install_bonds(
        &mut self,
        gap_tolerance: f64,
        mut spec: impl FnMut(&BondCandidate, &mut ChaCha8Rng) -> Option<BondSpec>,
    ) -> Result<InstallReport, EngineError> {
        if !self.ready {
            self.prepare()?;
        }
        if gap_tolerance > 0.0 && gap_tolerance >= self.params.skin {
            // the neighbour list must hold every pair within the installation gap
            let skin = self.params.skin;
            self.params.skin = gap_tolerance * 1.01;
            self.rebuild();
            self.params.skin = skin;
            self.force_pass(false);
        }
        let mut new_bonds: Vec<ParallelBond> = Vec::new();
        let mut new_joints: Vec<SmoothJoint> = Vec::new();
        let mut new_flats: Vec<FlatJoint> = Vec::new();
        let mut flat_elements = 0usize;
        let mut report = InstallReport::default();
        // pairs this call changed, with their shear force before, to undo them on an error
        let mut touched: Vec<(usize, Vec3)> = Vec::new();
        let pairs = &mut self.contacts.pairs;
        let p = &self.particles;
        for k in 0..pairs.len() {
            if pairs.model[k] != PairModel::Linear {
                continue;
            }
            let (i, j) = (pairs.i[k], pairs.j[k]);
            let d = p.pos[j as usize] - p.pos[i as usize];
            let dist = d.length();
            let gap = dist - (p.radius[i as usize] + p.radius[j as usize]);
            if gap > gap_tolerance {
                continue;
            }
            let cand = BondCandidate {
                pair: k,
                i,
                j,
                gap,
                normal: d / dist,
                force: pairs.force[k],
            };
            let spec = spec(&cand, &mut self.rng);
            if let Some(BondSpec::Flat { params, init }) = &spec
                && let Err(e) = flat_joint::check_install(params, *init)
            {
                for &(t, shear) in &touched {
                    pairs.model[t] = PairModel::Linear;
                    pairs.shear[t] = shear;
                }
                return Err(EngineError::InvalidParameter(format!(
                    "flat joint {i}–{j}: {e}"
                )));
            }
            if spec.is_some() {
                touched.push((k, pairs.shear[k]));
            }
            match spec {
                None => {}
                Some(BondSpec::Parallel(params)) => {
                    pairs.model[k] = PairModel::ParallelBond;
                    new_bonds.push(ParallelBond {
                        i,
                        j,
                        params,
                        state: BondState::default(),
                        status: BondStatus::Intact,
                    });
                    report.parallel_bonds += 1;
                }
                Some(BondSpec::Joint {
                    params,
                    normal,
                    bonded,
                }) => {
                    pairs.model[k] = PairModel::SmoothJoint;
                    pairs.shear[k] = Vec3::ZERO;
                    new_joints.push(SmoothJoint {
                        i,
                        j,
                        params,
                        state: JointState::install(normal, cand.force, bonded),
                        installed_bonded: bonded,
                    });
                    report.smooth_joints += 1;
                }
                Some(BondSpec::Flat { params, init }) => {
                    pairs.model[k] = PairModel::FlatJoint;
                    pairs.shear[k] = Vec3::ZERO;
                    let state =
                        FlatJointState::install(&params, cand.normal, gap, cand.force, init);
                    let installed = state.bonded_elements();
                    flat_elements += installed;
                    new_flats.push(FlatJoint {
                        i,
                        j,
                        params,
                        state,
                        installed_bonded: installed as u16,
                        retired: false,
                    });
                    report.flat_joints += 1;
                }
            }
        }
        let key_b = |b: &ParallelBond| pair_key(b.i, b.j);
        let key_j = |b: &SmoothJoint| pair_key(b.i, b.j);
        let old_bonds = std::mem::take(&mut self.contacts.bonds);
        self.contacts.bonds = merge_sorted(old_bonds, new_bonds, key_b);
        let old_joints = std::mem::take(&mut self.contacts.joints);
        self.contacts.joints = merge_sorted(old_joints, new_joints, key_j);
        let key_f = |b: &FlatJoint| pair_key(b.i, b.j);
        let old_flats = std::mem::take(&mut self.contacts.flat_joints);
        self.contacts.flat_joints = merge_sorted(old_flats, new_flats, key_f);
        self.contacts.flat_elements_installed += flat_elements;
        self.contacts.bonds_installed += report.parallel_bonds;
        self.contacts.joints_installed += report.smooth_joints;
        self.relink();
        self.refresh_timestep()?;
        self.force_pass(false);
        Ok(report)
    }

    /// Point every bonded pair at its bond or joint record.
    fn relink(&mut self) {
        let c = &mut self.contacts;
        let (mut b, mut jn, mut fl) = (0usize, 0usize, 0usize);
        for k in 0..c.pairs.len() {
            let key = c.pairs.key(k);
            match c.pairs.model[k] {
                PairModel::Linear => c.pairs.link[k] = NO_LINK,
                PairModel::ParallelBond => {
                    while b < c.bonds.len()
                        && (pair_key(c.bonds[b].i, c.bonds[b].j) < key
                            || (pair_key(c.bonds[b].i, c.bonds[b].j) == key
                                && c.bonds[b].status != BondStatus::Intact))
                    {
                        b += 1;
                    }
                    c.pairs.link[k] = b as u32;
                }
                PairModel::SmoothJoint => {
                    while jn < c.joints.len() && pair_key(c.joints[jn].i, c.joints[jn].j) < key {
                        jn += 1;
                    }
                    c.pairs.link[k] = jn as u32;
                }
                PairModel::FlatJoint => {
                    let f = &c.flat_joints;
                    while fl < f.len()
                        && (pair_key(f[fl].i, f[fl].j) < key
                            || (pair_key(f[fl].i, f[fl].j) == key && f[fl].retired))
                    {
                        fl += 1;
                    }
                    c.pairs.link[k] = fl as u32;
                }
            }
        }
    }

    /// Remove every bond and joint (the pairs fall back to linear contacts).
    pub fn clear_bonds(&mut self) {
        let c = &mut self.contacts;
        for k in 0..c.pairs.len() {
            c.pairs.model[k] = PairModel::Linear;
            c.pairs.link[k] = NO_LINK;
        }
        c.bonds.clear();
        c.joints.clear();
        c.flat_joints.clear();
        c.bonds_installed = 0;
        c.joints_installed = 0;
        c.flat_elements_installed = 0;
    }

    /// Kinetic and strain energies of the current state (J).
    pub fn energy_state(&self) -> EnergyState {
        let p = &self.particles;
        let dt = self.dt;
        let g = self.params.gravity;
        let kinetic: f64 = (0..p.len())
            .filter(|&i| p.flags[i] & FLAG_FIXED_VELOCITY == 0)
            .map(|i| {
                let v = p.vel[i] + (p.force[i] + g * p.mass[i]) * (p.inv_mass[i] * 0.5 * dt);
                let w = p.angvel[i] + p.torque[i] * (p.inv_inertia[i] * 0.5 * dt);
                0.5 * p.mass[i] * v.length_squared() + 0.5 * p.inertia[i] * w.length_squared()
            })
            .sum();
        let c = &self.contacts;
        let n = c.pairs.len();
        let partial: Vec<f64> = (0..n.div_ceil(PAIR_CHUNK))
            .into_par_iter()
            .map(|ch| {
                let mut e = 0.0;
                for k in ch * PAIR_CHUNK..((ch + 1) * PAIR_CHUNK).min(n) {
                    if matches!(
                        c.pairs.model[k],
                        PairModel::SmoothJoint | PairModel::FlatJoint
                    ) {
                        continue;
                    }
                    let (a, b) = (c.pairs.i[k] as usize, c.pairs.j[k] as usize);
                    let gap = (p.pos[b] - p.pos[a]).length() - (p.radius[a] + p.radius[b]);
                    if gap < 0.0 {
                        let pm = self.materials.pair(p.material[a], p.material[b]);
                        let (kn, ks) = ball_ball_stiffness(p.radius[a], p.radius[b], pm);
                        let lp = LinearParams {
                            kn,
                            ks,
                            fric: pm.fric,
                        };
                        e += linear::strain_energy(&lp, -kn * gap, c.pairs.shear[k]);
                    }
                }
                e
            })
            .collect();
        let mut strain_linear: f64 = partial.iter().sum();
        let wp = &c.walls;
        for k in 0..wp.len() {
            if wp.kn[k] > 0.0 {
                let i = wp.particle[k] as usize;
                let w = &self.walls[wp.wall[k] as usize];
                let (kn, ks) = ball_wall_stiffness(p.radius[i], &w.material);
                let lp = LinearParams {
                    kn,
                    ks,
                    fric: w.material.fric,
                };
                strain_linear += linear::strain_energy(&lp, wp.normal[k], wp.shear[k]);
            }
        }
        let strain_bond = c
            .bonds
            .iter()
            .filter(|b| b.status == BondStatus::Intact)
            .map(|b| parallel_bond::strain_energy(&b.params, &b.state))
            .sum();
        let strain_joint = c
            .joints
            .iter()
            .map(|j| smooth_joint::strain_energy(&j.params, &j.state))
            .sum();
        let strain_flat_joint = c
            .flat_joints
            .iter()
            .filter(|f| !f.retired)
            .map(|f| {
                let n = (p.pos[f.j as usize] - p.pos[f.i as usize]).normalize();
                flat_joint::strain_energy(&f.params, &f.state, n)
            })
            .sum();
        EnergyState {
            kinetic,
            strain_linear,
            strain_bond,
            strain_joint,
            strain_flat_joint,
        }
    }

    /// Heap memory held by the world's arrays (bytes): particles, pairs, bonds, joints, wall
    /// pairs, indices and events (capacities, not lengths).
    pub fn memory_bytes(&self) -> usize {
        fn v<T>(x: &Vec<T>) -> usize {
            x.capacity() * std::mem::size_of::<T>()
        }
        let p = &self.particles;
        let c = &self.contacts;
        let particles = v(&p.pos)
            + v(&p.vel)
            + v(&p.angvel)
            + v(&p.radius)
            + v(&p.density)
            + v(&p.mass)
            + v(&p.inertia)
            + v(&p.inv_mass)
            + v(&p.inv_inertia)
            + v(&p.material)
            + v(&p.group)
            + v(&p.grain)
            + v(&p.mineral)
            + v(&p.flags)
            + v(&p.force)
            + v(&p.torque);
        let pairs = &c.pairs;
        let pair_bytes = v(&pairs.i)
            + v(&pairs.j)
            + v(&pairs.model)
            + v(&pairs.link)
            + v(&pairs.shear)
            + v(&pairs.force)
            + v(&pairs.torque_j);
        let walls = &c.walls;
        let wall_bytes = v(&walls.particle)
            + v(&walls.wall)
            + v(&walls.shear)
            + v(&walls.force)
            + v(&walls.torque)
            + v(&walls.normal)
            + v(&walls.kn);
        let index = v(&c.row_start)
            + v(&c.col_start)
            + v(&c.col)
            + v(&c.wall_start)
            + v(&c.chunk_rows)
            + v(&c.row_force)
            + v(&c.row_torque)
            + v(&c.reference_pos);
        particles
            + pair_bytes
            + wall_bytes
            + index
            + v(&c.bonds)
            + v(&c.joints)
            + v(&c.flat_joints)
            + c.flat_joints
                .iter()
                .map(|f| v(&f.state.elements))
                .sum::<usize>()
            + v(&self.events)
            + v(&self.loads)
    }

    /// Number of active contacts of every particle (touching or bonded ball–ball pairs, closed or
    /// bonded joints, touching walls) in the last force pass.
    pub fn contact_counts(&self) -> Vec<u32> {
        let p = &self.particles;
        let c = &self.contacts;
        let mut counts = vec![0u32; p.len()];
        for k in 0..c.pairs.len() {
            let (a, b) = (c.pairs.i[k] as usize, c.pairs.j[k] as usize);
            let active = match c.pairs.model[k] {
                PairModel::ParallelBond => true,
                PairModel::SmoothJoint => {
                    let j = &c.joints[c.pairs.link[k] as usize];
                    j.state.bonded || j.state.normal_elastic > 0.0
                }
                PairModel::FlatJoint => {
                    let f = &c.flat_joints[c.pairs.link[k] as usize];
                    f.state
                        .elements
                        .iter()
                        .any(|e| e.bond == ElementBond::Bonded)
                        || f.state.gap < 0.0
                }
                PairModel::Linear => {
                    let r = p.radius[a] + p.radius[b];
                    (p.pos[b] - p.pos[a]).length_squared() < r * r
                }
            };
            if active {
                counts[a] += 1;
                counts[b] += 1;
            }
        }
        for k in 0..c.walls.len() {
            if c.walls.kn[k] > 0.0 {
                counts[c.walls.particle[k] as usize] += 1;
            }
        }
        counts
    }

    /// Mechanical ratio, PFC's "average" ratio: the mean magnitude of the unbalanced force on the
    /// free particles over the mean magnitude of the forces applied to them, a particle's
    /// applied force being the sum of the magnitudes of its ball–ball and ball–wall contact
    /// forces, its weight and its applied loads (dimensionless; physics.md §7). Returns 0 when
    /// no force acts.
    pub fn mechanical_ratio(&self) -> f64 {
        let p = &self.particles;
        let c = &self.contacts;
        let g = self.params.gravity;
        let free = |i: usize| p.flags[i] & FLAG_FIXED_VELOCITY == 0;
        let mut applied = vec![0.0f64; p.len()];
        for k in 0..c.pairs.len() {
            let m = c.pairs.force[k].length();
            applied[c.pairs.i[k] as usize] += m;
            applied[c.pairs.j[k] as usize] += m;
        }
        for k in 0..c.walls.len() {
            applied[c.walls.particle[k] as usize] += c.walls.force[k].length();
        }
        for load in &self.loads {
            applied[load.particle as usize] += load.force.length();
        }
        let (mut unbalanced, mut total, mut n) = (0.0, 0.0, 0usize);
        for (i, a) in applied.iter().enumerate() {
            if free(i) {
                unbalanced += (p.force[i] + g * p.mass[i]).length();
                total += a + (g * p.mass[i]).length();
                n += 1;
            }
        }
        if n == 0 || total == 0.0 {
            return 0.0;
        }
        unbalanced / total
    }

    /// Total force on particle `i` from its ball–ball contacts in the last pass (N).
    pub fn contact_force_sum(&self, i: usize) -> Vec3 {
        let mut f = Vec3::ZERO;
        self.for_each_pair_of(i, |_, _, force| f += force);
        f
    }

    /// Visit the ball–ball pair slots touching particle `i`: `(pair index, other particle, force
    /// on i (N))`; first the pairs where i is the lower index, then the others, in pair order.
    pub fn for_each_pair_of(&self, i: usize, mut f: impl FnMut(usize, usize, Vec3)) {
        let c = &self.contacts;
        c.for_each_pair_index(i, |k, other, is_i| {
            let force = c.pairs.force[k];
            f(k, other, if is_i { -force } else { force });
        });
    }
}

/// Whether `x` is a number greater than zero (false for NaN).
fn positive(x: f64) -> bool {
    x > 0.0
}

fn merge_sorted<T>(a: Vec<T>, b: Vec<T>, key: impl Fn(&T) -> u64) -> Vec<T> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let mut ia = a.into_iter().peekable();
    let mut ib = b.into_iter().peekable();
    loop {
        let take_a = match (ia.peek(), ib.peek()) {
            (Some(x), Some(y)) => key(x) <= key(y),
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => break,
        };
        out.push(if take_a { ia.next() } else { ib.next() }.unwrap());
    }
    out
}
