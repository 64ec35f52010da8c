//! Packing genesis in the style of PFC's material genesis (physics.md §7 steps 1–3).
//!
//! 1. **Sizes**: diameters uniform in [d_min, d_max] by number (or by volume), drawn until the
//!    solid volume reaches (1 − n) V of the vessel, n the cloud porosity.
//! 2. **Placement**: centres uniform in the vessel, at a reduced radius `initial_radius_factor`
//!    (overlaps allowed), particles sorted by grid cell for memory locality.
//! 3. **Radius expansion**: the radii grow back to full size in equal stages, each followed by
//!    frictionless cycling with local damping.
//! 4. **Isotropic stress** ([`scaling`]): with the walls fixed and the contacts frictionless,
//!    all radii are scaled, each scaling followed by a solve to equilibrium, until the mean
//!    stress is within the tolerance of σ₀ (default 0.1 MPa) and PFC's average mechanical
//!    ratio is below its limit (default 8·10⁻³). After each scaling the **floaters** (fewer
//!    than N_f contacts, default 3) grow just enough to touch their N_f-th nearest neighbour
//!    surface (at most `floater_growth_cap` × their drawn radius), so the next solve jams
//!    them in. `max_phase_steps` is only a safety net: a phase that reaches it leaves
//!    [`PackingReport::converged`] false and [`PackingReport::warnings`] says so.
//! 5. **Last floaters**: while floaters remain, they grow once more and step 4 runs again, for
//!    at most `floater_rounds` rounds; the report says how many remain.
//!
//! Everything follows from one seed. The result is a [`World`] with the vessel walls in place,
//! velocities zeroed, and a [`PackingReport`] that includes the porosity and coordination in the
//! bulk, away from the walls ([`bulk`]).

pub mod bulk;
mod genesis;
pub mod scaling;

pub use genesis::GenesisParams;

use gbdem_engine::detection::grid::CellGrid;
use gbdem_engine::{
    Aabb, LinearMaterial, MaterialTable, ParticleSet, StepParams, TimeStepMode, Vec3, World,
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
    /// The `[genesis]` settings (porosity, stages, stress installation, floaters, damping).
    pub genesis: GenesisParams,
    /// Contact modulus E* of the (frictionless) genesis contacts (Pa).
    pub contact_emod: f64,
    /// Stiffness ratio κ* of the genesis contacts.
    pub contact_kratio: f64,
    /// Contact modulus of the vessel walls (Pa).
    pub wall_emod: f64,
    /// Particle density during genesis (kg/m³).
    pub density: f64,
}

impl Default for PackingParams {
    fn default() -> Self {
        Self {
            diameter_min: 0.96e-3,
            diameter_max: 1.92e-3,
            distribution: SizeDistribution::UniformByNumber,
            genesis: GenesisParams::default(),
            contact_emod: 1.0e9,
            contact_kratio: 2.0,
            wall_emod: 1.0e9,
            density: 2650.0,
        }
    }
}

/// Largest growth of a floater between two grain scalings, in neighbour-list skins.
pub const FLOATER_STEP_GROWTH_SKINS: f64 = 0.25;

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
        (1.0 - self.genesis.porosity) * vessel.volume() / self.mean_particle_volume()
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
        // the installation gap is bounded by the material file's diameter, checked there
        self.genesis
            .validate(f64::INFINITY)
            .map_err(|e| SpecimenError::invalid(&e.key, e.message))?;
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
    /// Floaters over particles.
    pub floater_fraction: f64,
    /// Mechanical ratio at the end.
    pub mechanical_ratio: f64,
    /// Whether the last stress installation met its criteria (stress within the tolerance,
    /// mechanical ratio below its limit) before its step budget ran out.
    pub converged: bool,
    /// Product of the grain-scaling factors: final radius over drawn radius (floaters grown on
    /// top of it).
    pub radius_scale: f64,
    /// Porosity and coordination away from the walls (`None` if the vessel has no interior
    /// that far in).
    pub bulk: Option<bulk::BulkMeasure>,
    /// Steps cycled in total.
    pub steps: u64,
    /// Steps of each phase: expansion, isotropic stress, floater rounds.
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

/// Generate a packing in `vessel`; `seed` drives every random choice.
pub fn make_packing(
    vessel: &Vessel,
    params: &PackingParams,
    seed: u64,
) -> Result<(World, PackingReport), SpecimenError> {
    params.validate(vessel)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let target = (1.0 - params.genesis.porosity) * vessel.volume();
    let diameters = draw_diameters(params, target, &mut rng);
    if diameters.len() > MAX_PARTICLES {
        return Err(SpecimenError::invalid(
            "vessel",
            format!("{} particles are too many", diameters.len()),
        ));
    }
    let s0 = params.genesis.initial_radius_factor;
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
        local_damping: params.genesis.damping,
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
    for stage in 1..=params.genesis.expansion_stages.max(1) {
        let s = s0 + (1.0 - s0) * stage as f64 / params.genesis.expansion_stages.max(1) as f64;
        set_radii(&mut world, &full, s);
        world.run(params.genesis.steps_per_stage)?;
    }
    phases.push((
        "expansion".into(),
        params.genesis.steps_per_stage * params.genesis.expansion_stages.max(1) as u64,
    ));

    // isotropic stress by grain scaling, frictionless, walls fixed; the floaters of each
    // equilibrium grow before the next scaling, by at most a quarter of the neighbour-list
    // skin each time (so they do not force a rebuild every scaling)
    let step_growth = FLOATER_STEP_GROWTH_SKINS * world.params.skin;
    let install = |world: &mut World, radius_scale: f64| {
        if params.genesis.isotropic_stress_mpa.pa() > 0.0 {
            let mut between = |w: &mut World, scale: f64| {
                let f = count_floaters(w, params.genesis.min_contacts);
                grow_floaters(w, &f, &full, radius_scale * scale, step_growth, params);
            };
            scaling::scale_to_stress(
                world,
                vessel,
                params.genesis.isotropic_stress_mpa.pa(),
                params.genesis.stress_tolerance,
                params.genesis.equilibrium_ratio,
                params.genesis.max_phase_steps,
                &mut between,
            )
        } else {
            let (steps, calm) = scaling::solve(
                world,
                params.genesis.equilibrium_ratio,
                params.genesis.max_phase_steps,
            )?;
            Ok(scaling::ScalingOutcome {
                steps,
                converged: calm,
                scale: 1.0,
            })
        }
    };
    let mut outcome = install(&mut world, 1.0)?;
    let mut radius_scale = outcome.scale;
    phases.push(("isotropic stress".into(), outcome.steps));

    // floater elimination, each round followed by the stress installation again
    let mut floaters = count_floaters(&world, params.genesis.min_contacts);
    for _ in 0..params.genesis.floater_rounds {
        if floaters.is_empty() {
            break;
        }
        grow_floaters(
            &mut world,
            &floaters,
            &full,
            radius_scale,
            f64::INFINITY,
            params,
        );
        outcome = install(&mut world, radius_scale)?;
        radius_scale *= outcome.scale;
        phases.push((format!("floaters ({})", floaters.len()), outcome.steps));
        floaters = count_floaters(&world, params.genesis.min_contacts);
    }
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

    let wall_stresses = scaling::wall_stresses(&world, vessel);
    let locked_in_stress = wall_stresses.iter().sum::<f64>() / wall_stresses.len() as f64;
    let volume = vessel.current_volume(&world.walls);
    let bulk = bulk::measure_bulk(
        &world,
        vessel,
        bulk::BULK_MARGIN_DIAMETERS * params.diameter_max,
    );
    let n = world.particles.len();
    let report = PackingReport {
        particles: n,
        porosity: 1.0 - world.particles.solid_volume() / volume,
        coordination_number: world.coordination_number(),
        locked_in_stress,
        wall_stresses,
        floaters: floaters.len(),
        floater_fraction: floaters.len() as f64 / n.max(1) as f64,
        mechanical_ratio: world.mechanical_ratio(),
        converged: outcome.converged,
        radius_scale,
        bulk,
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

/// Grow each floater towards touching its `min_contacts`-th nearest neighbour surface (ball
/// or wall), by at most `max_increment` (m) and to at most `floater_growth_cap` × its drawn
/// radius. Floaters are handled in index order against the current radii, so the result is
/// deterministic; the neighbour list is rebuilt only once the growth reaches its skin.
fn grow_floaters(
    world: &mut World,
    floaters: &[usize],
    full: &[f64],
    radius_scale: f64,
    max_increment: f64,
    params: &PackingParams,
) {
    let p = &world.particles;
    let grid = CellGrid::build(
        &p.pos,
        2.0 * params.diameter_max * params.genesis.floater_growth_cap,
    );
    let k = params.genesis.min_contacts.max(1) as usize;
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
        // a floater grown to its cap in an earlier round may lie above it after a scaling
        let cap = (full[i] * radius_scale * params.genesis.floater_growth_cap).max(p.radius[i]);
        let need = gaps.get(k - 1).copied().unwrap_or(cap) * (1.0 + 1e-3);
        let r = need.min(p.radius[i] + max_increment);
        new_radius.push((i, r.clamp(p.radius[i], cap)));
    }
    world.grow_radii(&new_radius);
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

/// The `genesis` object of a specimen's `summary.json` (units in the key names).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GenesisSummary {
    /// Whether the last stress installation met its criteria within its step budget.
    pub converged: bool,
    /// Genesis steps in total.
    pub steps: u64,
    /// Steps of each phase, in order.
    pub phase_steps: Vec<PhaseSteps>,
    /// Mean wall stress at the end (MPa): the locked-in isotropic stress.
    pub locked_in_stress_mpa: f64,
    /// PFC's average mechanical ratio at the end.
    pub mechanical_ratio: f64,
    /// Final radius over drawn radius from the grain scaling.
    pub radius_scale: f64,
    /// Porosity away from the walls (`None`: the vessel has no interior that far in).
    pub bulk_porosity: Option<f64>,
    /// Active contacts per particle centred away from the walls.
    pub bulk_coordination: Option<f64>,
    /// Distance of the bulk region from the walls (mm).
    pub bulk_margin_mm: Option<f64>,
    /// Particles centred in the bulk region.
    pub bulk_particles: usize,
    /// Particles with fewer than the minimum number of contacts.
    pub floaters: usize,
    /// Floaters over particles.
    pub floater_fraction: f64,
}

/// Steps of one genesis phase.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PhaseSteps {
    /// Phase name: "expansion", "isotropic stress", "floaters (N)".
    pub phase: String,
    /// Steps cycled in it.
    pub steps: u64,
}

/// Floater fraction above which a genesis is reported as unsatisfactory.
pub const MAX_FLOATER_FRACTION: f64 = 0.01;

impl PackingReport {
    /// What a user should be told about this genesis: an unconverged stress installation, or
    /// more than [`MAX_FLOATER_FRACTION`] floaters (empty when neither).
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        if !self.converged {
            out.push(format!(
                "genesis did not converge within genesis.max_phase_steps: locked-in stress \
                 {:.4} MPa, mechanical ratio {:.2e}; the specimen's stress state is not the one \
                 asked for (raise genesis.max_phase_steps)",
                self.locked_in_stress * 1e-6,
                self.mechanical_ratio
            ));
        }
        if self.floater_fraction >= MAX_FLOATER_FRACTION {
            out.push(format!(
                "{} floaters ({:.2} % of the particles) remain after genesis (under {:.0} % \
                 expected; raise genesis.floater_rounds or genesis.floater_growth_cap)",
                self.floaters,
                self.floater_fraction * 100.0,
                MAX_FLOATER_FRACTION * 100.0
            ));
        }
        out
    }

    /// The report as the `genesis` object of a specimen summary.
    pub fn summary(&self) -> GenesisSummary {
        GenesisSummary {
            converged: self.converged,
            steps: self.steps,
            phase_steps: self
                .phase_steps
                .iter()
                .map(|(phase, steps)| PhaseSteps {
                    phase: phase.clone(),
                    steps: *steps,
                })
                .collect(),
            locked_in_stress_mpa: self.locked_in_stress * 1e-6,
            mechanical_ratio: self.mechanical_ratio,
            radius_scale: self.radius_scale,
            bulk_porosity: self.bulk.map(|b| b.porosity),
            bulk_coordination: self.bulk.map(|b| b.coordination),
            bulk_margin_mm: self.bulk.map(|b| b.margin * 1e3),
            bulk_particles: self.bulk.map_or(0, |b| b.particles),
            floaters: self.floaters,
            floater_fraction: self.floater_fraction,
        }
    }
}
