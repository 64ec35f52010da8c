//! Packing genesis in the style of PFC's material genesis (physics.md §7 steps 1–3).
//!
//! 1. **Sizes**: diameters uniform in [d_min, d_max] by number (or by volume), drawn until the
//!    solid volume reaches (1 − n) V of the vessel, n the target porosity.
//! 2. **Placement**: centres uniform in the vessel, at a reduced radius `initial_radius_factor`
//!    (overlaps allowed), particles sorted by grid cell for memory locality.
//! 3. **Radius expansion**: the radii grow back to full size in equal stages, each followed by
//!    frictionless cycling with local damping, then the packing relaxes to a small mechanical
//!    ratio.
//! 4. **Isotropic stress**: every vessel wall is servo-controlled to the target stress σ₀
//!    (default 0.1 MPa) until all wall stresses are within the tolerance.
//! 5. **Floaters**: a particle with fewer than N_f contacts (default 3) grows just enough to touch
//!    its N_f-th nearest neighbour surface (at most `floater_growth_cap` × its drawn radius),
//!    and the packing cycles again under the servo, for a bounded number of rounds; the report
//!    says how many floaters remain.
//!
//! Everything follows from one seed. The result is a [`World`] with the vessel walls in place,
//! velocities zeroed, and a [`PackingReport`].

use gbdem_engine::detection::grid::CellGrid;
use gbdem_engine::{
    Aabb, LinearMaterial, MaterialTable, ParticleSet, StepParams, TimeStepMode, Vec3, WallServo,
    World,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::SpecimenError;
use crate::vessel::Vessel;

/// How particle diameters are distributed between d_min and d_max.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SizeDistribution {
    /// Uniform by number (PFC `ball distribute` default).
    UniformByNumber,
    /// Uniform by volume: every diameter interval of equal width holds equal solid volume
    /// (number density ∝ d⁻³).
    UniformByVolume,
}

/// Parameters of the packing genesis (SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PackingParams {
    /// Smallest diameter (m).
    pub diameter_min: f64,
    /// Largest diameter (m).
    pub diameter_max: f64,
    /// Diameter distribution.
    pub distribution: SizeDistribution,
    /// Target porosity n of the placement at full radii (dimensionless).
    pub porosity: f64,
    /// Radius factor at placement (radii then expand to 1).
    pub initial_radius_factor: f64,
    /// Number of radius-expansion stages.
    pub expansion_stages: usize,
    /// Steps cycled after each expansion stage.
    pub steps_per_stage: u64,
    /// Mechanical ratio at which a relaxation counts as converged.
    pub equilibrium_ratio: f64,
    /// Largest number of steps of a relaxation or servo phase.
    pub max_phase_steps: u64,
    /// Target isotropic stress σ₀ (Pa, compression positive).
    pub isotropic_stress: f64,
    /// Relative tolerance on the wall stresses.
    pub stress_tolerance: f64,
    /// Minimum contact count N_f of a non-floating particle.
    pub min_contacts: u32,
    /// Largest number of floater-elimination rounds.
    pub floater_rounds: usize,
    /// Largest factor by which floater elimination may grow a particle's radius in total.
    pub floater_growth_cap: f64,
    /// Contact modulus E* of the (frictionless) genesis contacts (Pa).
    pub contact_emod: f64,
    /// Stiffness ratio κ* of the genesis contacts.
    pub contact_kratio: f64,
    /// Contact modulus of the vessel walls (Pa).
    pub wall_emod: f64,
    /// Particle density during genesis (kg/m³).
    pub density: f64,
    /// Local damping during genesis.
    pub damping: f64,
}

impl Default for PackingParams {
    fn default() -> Self {
        Self {
            diameter_min: 0.96e-3,
            diameter_max: 1.92e-3,
            distribution: SizeDistribution::UniformByNumber,
            porosity: 0.38,
            initial_radius_factor: 0.6,
            expansion_stages: 30,
            steps_per_stage: 40,
            equilibrium_ratio: 1e-2,
            max_phase_steps: 3000,
            isotropic_stress: 0.1e6,
            stress_tolerance: 0.05,
            min_contacts: 3,
            floater_rounds: 3,
            floater_growth_cap: 1.25,
            contact_emod: 1.0e9,
            contact_kratio: 2.0,
            wall_emod: 1.0e9,
            density: 2650.0,
            damping: 0.7,
        }
    }
}

/// The most particles a packing may hold (a 50 × 100 mm cylinder of the mudstone preset holds
/// about 70,000).
pub const MAX_PARTICLES: usize = 20_000_000;

impl PackingParams {
    /// Mean particle volume (m³) of the size distribution: π/6 · E(d³).
    pub fn mean_particle_volume(&self) -> f64 {
        let (lo, hi) = (self.diameter_min, self.diameter_max);
        let mean_d3 = if hi <= lo {
            lo * lo * lo
        } else {
            match self.distribution {
                // d uniform on [lo, hi]: E[d³] = (hi⁴ − lo⁴) / (4 (hi − lo))
                SizeDistribution::UniformByNumber => (hi.powi(4) - lo.powi(4)) / (4.0 * (hi - lo)),
                // number density ∝ d⁻³: E[d³] = 2 (hi − lo) / (lo⁻² − hi⁻²)
                SizeDistribution::UniformByVolume => 2.0 * (hi - lo) / (lo.powi(-2) - hi.powi(-2)),
            }
        };
        std::f64::consts::PI / 6.0 * mean_d3
    }

    /// Expected particle count in `vessel`: (1 − porosity) · V / mean particle volume.
    pub fn expected_particle_count(&self, vessel: &Vessel) -> f64 {
        (1.0 - self.porosity) * vessel.volume() / self.mean_particle_volume()
    }

    /// Check the parameters against the vessel.
    pub fn validate(&self, vessel: &Vessel) -> Result<(), SpecimenError> {
        let bad = |key: &str, msg: String| Err(SpecimenError::invalid(key, msg));
        if !(self.diameter_min > 0.0) {
            return bad(
                "particles.diameter_min_mm",
                format!("must be > 0, got {} m", self.diameter_min),
            );
        }
        if !(self.diameter_max >= self.diameter_min) {
            return bad(
                "particles.diameter_max_mm",
                format!(
                    "must be ≥ diameter_min ({} m), got {} m",
                    self.diameter_min, self.diameter_max
                ),
            );
        }
        if !(self.porosity > 0.0 && self.porosity < 1.0) {
            return bad(
                "genesis.porosity",
                format!("must lie in (0, 1), got {}", self.porosity),
            );
        }
        if vessel.min_dimension() < 3.0 * self.diameter_max {
            return bad(
                "vessel",
                format!(
                    "the vessel ({:.3} mm smallest size) is too small for particles of {:.3} mm: it needs at least 3 particle diameters",
                    vessel.min_dimension() * 1e3,
                    self.diameter_max * 1e3
                ),
            );
        }
        if !(self.initial_radius_factor > 0.0 && self.initial_radius_factor <= 1.0) {
            return bad(
                "genesis.initial_radius_factor",
                format!("must lie in (0, 1], got {}", self.initial_radius_factor),
            );
        }
        if !(self.isotropic_stress >= 0.0) {
            return bad(
                "genesis.isotropic_stress_mpa",
                format!("must be ≥ 0, got {} Pa", self.isotropic_stress),
            );
        }
        if !(self.contact_emod > 0.0) || !(self.wall_emod > 0.0) || !(self.density > 0.0) {
            return bad("genesis", "moduli and density must be > 0".into());
        }
        let n = self.expected_particle_count(vessel);
        if !(n <= 0.9 * MAX_PARTICLES as f64) {
            return bad(
                "particles.diameter_min_mm",
                format!(
                    "a specimen of {:.4e} mm³ with particles of {:.3}–{:.3} mm would hold about \
                     {n:.3e} particles; at most {MAX_PARTICLES} are supported (use larger \
                     particles or a smaller specimen)",
                    vessel.volume() * 1e9,
                    self.diameter_min * 1e3,
                    self.diameter_max * 1e3,
                ),
            );
        }
        Ok(())
    }
}

/// What the genesis produced.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PackingReport {
    /// Number of particles.
    pub particles: usize,
    /// Porosity 1 − V_solid/V_vessel with the final wall positions.
    pub porosity: f64,
    /// Mean coordination number (ball–ball contacts per particle × 2).
    pub coordination_number: f64,
    /// Mean wall stress at the end (Pa): the locked-in isotropic stress.
    pub locked_in_stress: f64,
    /// Stress on each vessel wall at the end (Pa).
    pub wall_stresses: Vec<f64>,
    /// Particles with fewer than N_f contacts at the end.
    pub floaters: usize,
    /// Mechanical ratio at the end.
    pub mechanical_ratio: f64,
    /// Steps cycled in total.
    pub steps: u64,
    /// Steps of each phase: expansion, relaxation, servo, floater rounds.
    pub phase_steps: Vec<(String, u64)>,
}

/// Draw diameters (m) until their solid volume reaches `target_volume` (m³), or until there
/// are more than [`MAX_PARTICLES`] (which [`make_packing`] then reports as an error).
pub fn draw_diameters(
    params: &PackingParams,
    target_volume: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    let (lo, hi) = (params.diameter_min, params.diameter_max);
    let mut out = Vec::new();
    let mut volume = 0.0;
    while volume < target_volume && out.len() <= MAX_PARTICLES {
        let u: f64 = rng.random();
        let d = if hi == lo {
            lo
        } else {
            match params.distribution {
                SizeDistribution::UniformByNumber => lo + (hi - lo) * u,
                SizeDistribution::UniformByVolume => {
                    // number density ∝ d⁻³ → CDF ∝ lo⁻² − d⁻²
                    let a = lo.powi(-2);
                    let b = hi.powi(-2);
                    (a - u * (a - b)).powf(-0.5)
                }
            }
        };
        let v = std::f64::consts::PI / 6.0 * d * d * d;
        if volume + v > target_volume && (volume + v - target_volume) > (target_volume - volume) {
            break;
        }
        out.push(d);
        volume += v;
    }
    out
}

/// Uniform random centre for a sphere of radius `r` inside `vessel`.
fn random_centre(vessel: &Vessel, r: f64, rng: &mut ChaCha8Rng) -> Vec3 {
    let h = vessel.height();
    let z = r + (h - 2.0 * r) * rng.random::<f64>();
    match *vessel {
        Vessel::Prism { width, depth, .. } => Vec3::new(
            r + (width - 2.0 * r) * rng.random::<f64>(),
            r + (depth - 2.0 * r) * rng.random::<f64>(),
            z,
        ),
        _ => {
            let reach = vessel.radius().unwrap() - r;
            loop {
                let x = (2.0 * rng.random::<f64>() - 1.0) * reach;
                let y = (2.0 * rng.random::<f64>() - 1.0) * reach;
                if x * x + y * y <= reach * reach {
                    return Vec3::new(x, y, z);
                }
            }
        }
    }
}

/// Drives the walls of a vessel towards the isotropic stress.
struct VesselServo {
    vessel: Vessel,
    servos: Vec<WallServo>,
}

impl VesselServo {
    fn new(vessel: Vessel, world: &World, target: f64) -> Self {
        let max_speed = 0.2;
        Self {
            vessel,
            servos: (0..world.walls.len())
                .map(|w| WallServo::new(w, target, max_speed))
                .collect(),
        }
    }

    /// Update the wall velocities; returns the worst relative stress error.
    fn apply(&self, world: &mut World) -> f64 {
        let areas = self.vessel.wall_areas(&world.walls);
        let mut worst = 0.0f64;
        for (s, &a) in self.servos.iter().zip(&areas) {
            let sigma = s.apply(world, a);
            worst = worst.max(((sigma - s.target) / s.target.max(1.0)).abs());
        }
        worst
    }

    fn stop(&self, world: &mut World) {
        for w in &mut world.walls {
            w.velocity = Vec3::ZERO;
            w.radial_velocity = 0.0;
        }
    }

    fn stresses(&self, world: &World) -> Vec<f64> {
        let areas = self.vessel.wall_areas(&world.walls);
        world
            .walls
            .iter()
            .zip(&areas)
            .map(|(w, a)| w.normal_force_sum / a)
            .collect()
    }
}

/// Generate a packing in `vessel`; `seed` drives every random choice.
pub fn make_packing(
    vessel: &Vessel,
    params: &PackingParams,
    seed: u64,
) -> Result<(World, PackingReport), SpecimenError> {
    params.validate(vessel)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let target = (1.0 - params.porosity) * vessel.volume();
    let diameters = draw_diameters(params, target, &mut rng);
    if diameters.len() > MAX_PARTICLES {
        return Err(SpecimenError::invalid(
            "vessel",
            format!("{} particles are too many", diameters.len()),
        ));
    }
    let s0 = params.initial_radius_factor;
    let mut centres = Vec::with_capacity(diameters.len());
    for d in &diameters {
        centres.push(random_centre(vessel, 0.5 * d * s0, &mut rng));
    }
    // memory locality: order particles by grid cell
    let order = morton_order(&centres, params.diameter_max);
    let mut particles = ParticleSet::new();
    for &k in &order {
        particles.push(centres[k], 0.5 * diameters[k] * s0, params.density, 0);
    }
    let full: Vec<f64> = order.iter().map(|&k| 0.5 * diameters[k]).collect();
    let contact = LinearMaterial::new(params.contact_emod, params.contact_kratio, 0.0);
    let walls = vessel.walls(LinearMaterial::new(params.wall_emod, 1.0, 0.0));
    let step = StepParams {
        timestep: TimeStepMode::Auto {
            safety: gbdem_engine::params::DEFAULT_TIMESTEP_SAFETY,
        },
        local_damping: params.damping,
        skin: 0.1 * params.diameter_min,
        ..StepParams::default()
    };
    let domain = vessel.bounds().expanded(vessel.min_dimension());
    let mut world = World::new(
        particles,
        MaterialTable::new(vec![contact]),
        walls,
        step,
        domain,
        seed,
    );
    let mut phases: Vec<(String, u64)> = Vec::new();

    // radius expansion
    for stage in 1..=params.expansion_stages.max(1) {
        let s = s0 + (1.0 - s0) * stage as f64 / params.expansion_stages.max(1) as f64;
        set_radii(&mut world, &full, s);
        world.run(params.steps_per_stage)?;
    }
    phases.push((
        "expansion".into(),
        params.steps_per_stage * params.expansion_stages.max(1) as u64,
    ));

    // isotropic stress with servo-controlled walls
    let servo = VesselServo::new(*vessel, &world, params.isotropic_stress);
    phases.push((
        "isotropic stress".into(),
        servo_phase(&mut world, &servo, params, params.max_phase_steps)?,
    ));

    // floater elimination
    let mut floaters = count_floaters(&world, params.min_contacts);
    for _ in 0..params.floater_rounds {
        if floaters.is_empty() {
            break;
        }
        grow_floaters(&mut world, &floaters, &full, params);
        let budget = params.max_phase_steps / 4;
        phases.push((
            format!("floaters ({})", floaters.len()),
            servo_phase(&mut world, &servo, params, budget)?,
        ));
        floaters = count_floaters(&world, params.min_contacts);
    }
    servo.stop(&mut world);
    for v in world
        .particles
        .vel
        .iter_mut()
        .chain(world.particles.angvel.iter_mut())
    {
        *v = Vec3::ZERO;
    }
    // Particles moved during genesis: put them back in Morton order for memory locality.
    // The genesis contacts are frictionless, so no contact history is lost by rebuilding
    // the contact list from the permuted particles.
    let order = morton_order(&world.particles.pos, params.diameter_max);
    world.particles.permute(&order);
    world.contacts = Default::default();
    world.invalidate();
    world.prepare()?;

    let wall_stresses = servo.stresses(&world);
    let locked_in_stress = wall_stresses.iter().sum::<f64>() / wall_stresses.len() as f64;
    let volume = vessel.current_volume(&world.walls);
    let report = PackingReport {
        particles: world.particles.len(),
        porosity: 1.0 - world.particles.solid_volume() / volume,
        coordination_number: world.coordination_number(),
        locked_in_stress,
        wall_stresses,
        floaters: floaters.len(),
        mechanical_ratio: world.mechanical_ratio(),
        steps: phases.iter().map(|p| p.1).sum(),
        phase_steps: phases,
    };
    Ok((world, report))
}

fn set_radii(world: &mut World, full: &[f64], factor: f64) {
    for (i, &r) in full.iter().enumerate() {
        world.particles.radius[i] = r * factor;
        world.particles.refresh_mass(i);
    }
    world.invalidate();
}

/// Grow each floater just enough to touch its `min_contacts`-th nearest neighbour surface (ball
/// or wall), capped at `floater_growth_cap` × its drawn radius. Floaters are handled in index
/// order against the current radii, so the result is deterministic.
fn grow_floaters(world: &mut World, floaters: &[usize], full: &[f64], params: &PackingParams) {
    let p = &world.particles;
    let grid = CellGrid::build(
        &p.pos,
        2.0 * params.diameter_max * params.floater_growth_cap,
    );
    let k = params.min_contacts.max(1) as usize;
    let mut new_radius = Vec::with_capacity(floaters.len());
    for &i in floaters {
        let xi = p.pos[i];
        let mut gaps: Vec<f64> = Vec::new();
        grid.for_each_near(xi, |j| {
            let j = j as usize;
            if j != i {
                gaps.push((p.pos[j] - xi).length() - p.radius[j]);
            }
        });
        for w in &world.walls {
            if let Some(t) = w.touch(xi, p.radius[i]) {
                gaps.push(t.gap + p.radius[i]);
            }
        }
        gaps.sort_by(f64::total_cmp);
        let cap = full[i] * params.floater_growth_cap;
        let need = gaps.get(k - 1).copied().unwrap_or(cap) * (1.0 + 1e-3);
        new_radius.push(need.clamp(p.radius[i], cap));
    }
    for (&i, &r) in floaters.iter().zip(&new_radius) {
        world.particles.radius[i] = r;
        world.particles.refresh_mass(i);
    }
    world.invalidate();
}

fn servo_phase(
    world: &mut World,
    servo: &VesselServo,
    params: &PackingParams,
    max_steps: u64,
) -> Result<u64, SpecimenError> {
    let mut steps = 0;
    let mut calm = 0;
    while steps < max_steps {
        let worst = servo.apply(world);
        world.step()?;
        steps += 1;
        if worst < params.stress_tolerance && world.mechanical_ratio() < params.equilibrium_ratio {
            calm += 1;
            if calm >= 20 {
                break;
            }
        } else {
            calm = 0;
        }
    }
    Ok(steps)
}

fn count_floaters(world: &World, min_contacts: u32) -> Vec<usize> {
    world
        .contact_counts()
        .iter()
        .enumerate()
        .filter(|(_, c)| **c < min_contacts)
        .map(|(i, _)| i)
        .collect()
}

/// Particle order along a Morton (Z-order) curve of cells of edge `cell` (m): particles close
/// in space get close indices, which keeps the force pass in cache. Ties keep index order.
pub fn morton_order(pos: &[Vec3], cell: f64) -> Vec<usize> {
    fn spread(v: u64) -> u64 {
        // insert two zero bits between the low 21 bits of v
        let mut x = v & 0x1f_ffff;
        x = (x | x << 32) & 0x1f00000000ffff;
        x = (x | x << 16) & 0x1f0000ff0000ff;
        x = (x | x << 8) & 0x100f00f00f00f00f;
        x = (x | x << 4) & 0x10c30c30c30c30c3;
        (x | x << 2) & 0x1249249249249249
    }
    let lo = pos
        .iter()
        .fold(Vec3::splat(f64::INFINITY), |a, p| a.min(*p));
    let mut keyed: Vec<(u64, usize)> = pos
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let c = ((*p - lo) / cell).max(Vec3::ZERO);
            let key = spread(c.x as u64) | spread(c.y as u64) << 1 | spread(c.z as u64) << 2;
            (key, i)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// Bounding box of a vessel with a margin, the simulation domain used for its specimen (m).
pub fn domain_for(vessel: &Vessel) -> Aabb {
    vessel.bounds().expanded(vessel.min_dimension())
}
