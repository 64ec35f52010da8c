//! The particle set: spheres stored as structure-of-arrays in f64, SI units.
//!
//! Index `i` in every array is particle `i`; the index is the particle's id everywhere in gbdem
//! (crack events, output files). Kinematic state (position, velocity, spin) and the force and
//! torque sums of the last contact pass live here; contact state lives in
//! [`crate::interactions`].

use serde::{Deserialize, Serialize};

use crate::math::Vec3;

/// Per-particle flag: the particle's translational and angular velocities are prescribed
/// (set by the caller) and are not changed by forces. Its position still advances with them.
pub const FLAG_FIXED_VELOCITY: u8 = 1;

/// Spheres, structure-of-arrays, SI units.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct ParticleSet {
    /// Centre position (m).
    pub pos: Vec<Vec3>,
    /// Translational velocity (m/s); half a step behind the position (central difference).
    pub vel: Vec<Vec3>,
    /// Angular velocity (rad/s); half a step behind, like `vel`.
    pub angvel: Vec<Vec3>,
    /// Radius (m).
    pub radius: Vec<f64>,
    /// Density (kg/m³).
    pub density: Vec<f64>,
    /// Physical mass m = 4/3 π R³ ρ (kg).
    pub mass: Vec<f64>,
    /// Physical moment of inertia I = 2/5 m R² (kg·m²).
    pub inertia: Vec<f64>,
    /// Inverse of the inertial mass used by the integrator (1/kg). Equals 1/mass unless
    /// density scaling is on.
    pub inv_mass: Vec<f64>,
    /// Inverse of the inertial moment of inertia used by the integrator (1/(kg·m²)).
    pub inv_inertia: Vec<f64>,
    /// Index into the world's contact-material table (linear contact properties).
    pub material: Vec<u16>,
    /// Free group tag for the caller (e.g. a region or a role such as "gauge particle").
    pub group: Vec<u16>,
    /// Grain id (mineral crystal) the particle belongs to; `u32::MAX` when none.
    pub grain: Vec<u32>,
    /// Mineral id of the particle's grain; `u8::MAX` when none.
    pub mineral: Vec<u8>,
    /// Bit flags, see [`FLAG_FIXED_VELOCITY`].
    pub flags: Vec<u8>,
    /// Sum of contact, wall, body and applied forces of the last force pass (N).
    pub force: Vec<Vec3>,
    /// Sum of contact torques and applied torques of the last force pass (N·m).
    pub torque: Vec<Vec3>,
}

/// Grain id meaning "no grain".
pub const NO_GRAIN: u32 = u32::MAX;
/// Mineral id meaning "no mineral".
pub const NO_MINERAL: u8 = u8::MAX;

impl ParticleSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Add a sphere at rest at `pos` (m) with `radius` (m), `density` (kg/m³) and contact
    /// material `material`; returns its index.
    pub fn push(&mut self, pos: Vec3, radius: f64, density: f64, material: u16) -> usize {
        let mass = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) * density;
        let inertia = 0.4 * mass * radius * radius;
        self.pos.push(pos);
        self.vel.push(Vec3::ZERO);
        self.angvel.push(Vec3::ZERO);
        self.radius.push(radius);
        self.density.push(density);
        self.mass.push(mass);
        self.inertia.push(inertia);
        self.inv_mass.push(1.0 / mass);
        self.inv_inertia.push(1.0 / inertia);
        self.material.push(material);
        self.group.push(0);
        self.grain.push(NO_GRAIN);
        self.mineral.push(NO_MINERAL);
        self.flags.push(0);
        self.force.push(Vec3::ZERO);
        self.torque.push(Vec3::ZERO);
        self.len() - 1
    }

    /// Recompute mass and inertia of particle `i` from its radius and density, and reset its
    /// inertial mass to the physical one.
    pub fn refresh_mass(&mut self, i: usize) {
        let r = self.radius[i];
        let mass = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * self.density[i];
        self.mass[i] = mass;
        self.inertia[i] = 0.4 * mass * r * r;
        self.inv_mass[i] = 1.0 / mass;
        self.inv_inertia[i] = 1.0 / self.inertia[i];
    }

    /// Set or clear the prescribed-velocity flag of particle `i`.
    pub fn set_fixed_velocity(&mut self, i: usize, fixed: bool) {
        if fixed {
            self.flags[i] |= FLAG_FIXED_VELOCITY;
        } else {
            self.flags[i] &= !FLAG_FIXED_VELOCITY;
        }
    }

    /// Largest radius (m); 0 for an empty set.
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().copied().fold(0.0, f64::max)
    }

    /// Smallest radius (m); infinity for an empty set.
    pub fn min_radius(&self) -> f64 {
        self.radius.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Total solid volume Σ 4/3 π R³ (m³).
    pub fn solid_volume(&self) -> f64 {
        self.radius
            .iter()
            .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
            .sum()
    }

    /// Reorder all arrays by `order` (new index k holds old particle `order[k]`). Only valid
    /// before any interaction exists; the caller rebuilds contacts afterwards.
    pub fn permute(&mut self, order: &[usize]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            let new: Vec<T> = order.iter().map(|&k| v[k]).collect();
            *v = new;
        }
        apply(&mut self.pos, order);
        apply(&mut self.vel, order);
        apply(&mut self.angvel, order);
        apply(&mut self.radius, order);
        apply(&mut self.density, order);
        apply(&mut self.mass, order);
        apply(&mut self.inertia, order);
        apply(&mut self.inv_mass, order);
        apply(&mut self.inv_inertia, order);
        apply(&mut self.material, order);
        apply(&mut self.group, order);
        apply(&mut self.grain, order);
        apply(&mut self.mineral, order);
        apply(&mut self.flags, order);
        apply(&mut self.force, order);
        apply(&mut self.torque, order);
    }

    /// Remove the particles for which `keep` is false (only valid before any interaction
    /// exists). Returns the number removed.
    pub fn retain(&mut self, keep: &[bool]) -> usize {
        let order: Vec<usize> = (0..self.len()).filter(|&i| keep[i]).collect();
        let removed = self.len() - order.len();
        self.permute(&order);
        removed
    }
}
