//! Mineral grain structure of the grain-based model (GBM).
//!
//! This module exists to cut a particle packing into mineral grains, following
//! physics.md §7 step 4. It works in four stages:
//!
//! 1. [`generate_seeds`] draws one seed per grain. Each mineral gets seeds
//!    with its own crystal-size distribution, until that mineral's expected
//!    grain volume fills its share of the region (or until a grain count given
//!    directly is reached).
//! 2. [`assign_particles`] gives each particle centre to the seed with the
//!    smallest power distance `|x − s|² − w` (Laguerre; plain Voronoi when all
//!    weights are 0). The result is exact.
//! 3. A deterministic greedy relabelling (described in [`GrainConfig::fraction_goal`])
//!    moves grains between minerals until the mineral volume fractions, measured
//!    by particle volume, meet their targets.
//! 4. Statistics ([`GrainStats`]) are computed, and the grain-boundary geometry
//!    is available analytically ([`GrainStructure::boundary_normal`],
//!    [`GrainStructure::boundary_plane`]). No polyhedra are needed.
//!
//! The module does not depend on the DEM engine. Its inputs are particle centres
//! (`&[DVec3]`, m), radii (`&[f64]`, m) and an axis-aligned box. Its outputs are
//! plain vectors. All lengths are SI metres and all volumes m³.
//!
//! Determinism: given the same inputs and the same state of the
//! [`ChaCha8Rng`], the output is bitwise identical for any rayon thread count.
//! The only parallel step (assignment) writes each particle's own slot, and every
//! reduction runs sequentially in index order.

mod assign;
pub mod imported;
pub mod raster;
mod relabel;
mod seeds;
mod stats;
mod voxels;

pub use assign::{assign_particles, assign_particles_brute_force, power_distance};
pub use seeds::{MAX_SEEDS, MIN_DIAMETER_FRACTION, check_crystal_seed_count, generate_seeds};
pub use stats::{GrainStats, MineralStats};

use glam::DVec3;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Tolerance on the sum of the mineral volume fractions. The sum must be 1 ± 1e-3.
pub const FRACTION_SUM_TOLERANCE: f64 = 1e-3;

/// Default for [`GrainConfig::fraction_goal`]: 0.002 (absolute volume fraction).
pub const DEFAULT_FRACTION_GOAL: f64 = 0.002;

/// In [`GrainSizing::GrainCount`] mode, the maximum number of rounds that top
/// up seeds whose cells caught no particle.
pub const MAX_TOP_UP_ROUNDS: usize = 64;

/// In [`GrainSizing::GrainCount`] mode, top-up stops after this many rounds
/// that did not raise the grain count.
pub const MAX_TOP_UP_STALLS: usize = 4;

/// Default for [`GrainConfig::max_fraction_error`]: 0.02 (absolute volume fraction).
pub const DEFAULT_MAX_FRACTION_ERROR: f64 = 0.02;

/// One mineral of the grain structure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MineralSpec {
    /// Mineral name, e.g. `"quartz"`. Used only in statistics and error messages.
    pub name: String,
    /// Target volume fraction in \[0, 1\], measured by particle volume. The
    /// fractions of all minerals must sum to 1 ± [`FRACTION_SUM_TOLERANCE`];
    /// they are normalised to sum to exactly 1 before use.
    pub volume_fraction: f64,
    /// Mean grain (crystal) diameter, m. Must be positive.
    pub crystal_size: f64,
    /// Half-range of the grain diameter, m (the "± 1 mm" of the paper). Must be ≥ 0.
    /// See [`GrainSizing::CrystalSize`] for how it is read.
    pub crystal_size_half_range: f64,
    /// How the "± spread" of the crystal size is read.
    #[serde(default)]
    pub spread: CrystalSpread,
}

/// How the spread of a crystal size ("1.896 ± 1 mm") is read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum CrystalSpread {
    /// The spread is the half-range of a uniform distribution (the default reading).
    #[default]
    UniformHalfRange,
    /// The spread is the standard deviation of a normal distribution (Box–Muller, clamped at
    /// [`seeds::MIN_DIAMETER_FRACTION`] of the mean).
    NormalStd,
}

impl MineralSpec {
    /// Builds a mineral. `crystal_size` and `crystal_size_half_range` are in m.
    pub fn new(
        name: impl Into<String>,
        volume_fraction: f64,
        crystal_size: f64,
        crystal_size_half_range: f64,
    ) -> Self {
        Self {
            name: name.into(),
            volume_fraction,
            crystal_size,
            crystal_size_half_range,
            spread: CrystalSpread::UniformHalfRange,
        }
    }
}

/// How many grains there are and how large they are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GrainSizing {
    /// Grain sizes come from each mineral's crystal-size distribution.
    ///
    /// We read the paper's "1.896 ± 1 mm" as a grain **diameter uniform** on
    /// \[mean − half, mean + half\], i.e. \[0.896, 2.896\] mm. The "± 1" is taken as a
    /// half-range, not a standard deviation. A draw below
    /// [`MIN_DIAMETER_FRACTION`] × mean is clamped up to that floor. This matters
    /// only when half ≥ 0.9 × mean, and then gives the distribution a point mass
    /// at the floor. Seeds are drawn for a mineral until the sum of their
    /// sphere-equivalent volumes π d³/6 reaches the mineral's share (fraction ×
    /// region volume). The last draw is kept only if it brings the sum closer to
    /// the share.
    CrystalSize,
    /// The total number of grains is set directly. The paper's grain-size study
    /// uses 500–25,000.
    ///
    /// The per-mineral seed counts are proportional to the volume fractions
    /// (largest-remainder rounding; every mineral with a positive fraction gets
    /// at least one seed when the count allows). The diameters are drawn from the
    /// mineral's distribution as in `CrystalSize`, then scaled by one factor per
    /// mineral so that the mineral's expected grain volume Σ π d³/6 equals its
    /// share of the region volume. So the crystal-size distribution sets only the
    /// relative spread of that mineral's grain sizes; the grain count sets their mean.
    ///
    /// In a Laguerre diagram, small seeds next to large ones can get empty or
    /// tiny cells. With only a few particles per grain, some cells then catch
    /// no particle centre. [`build_grains`] therefore tops up. It keeps the
    /// non-empty seeds, draws the missing number of new seeds (split over the
    /// minerals by their shortfall against the target counts), and re-assigns.
    /// It repeats this until there are n grains, [`MAX_TOP_UP_STALLS`] rounds
    /// have brought no gain, or [`MAX_TOP_UP_ROUNDS`] rounds have run. The grain count therefore never
    /// exceeds n, and it falls short only when n approaches the particle count.
    /// [`generate_seeds`] alone returns exactly n seeds.
    GrainCount(usize),
}

/// Which tessellation assigns particles to seeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Tessellation {
    /// Laguerre (radical / power) tessellation. The seed weight is w = (d/2)², m²,
    /// and the power distance is |x − s|² − w. Larger grains get larger cells.
    /// If all seed diameters come out equal, all weights are set to 0 instead,
    /// which is the Voronoi case.
    #[default]
    Laguerre,
    /// Plain Voronoi tessellation: all weights are 0.
    Voronoi,
    /// Convex cells read from a file ([`imported::ImportedCells`], built by
    /// [`build_grains_from_cells`]); no seeds are drawn. [`build_grains`] treats it as
    /// `Laguerre`.
    Imported,
}

/// Axis-aligned box in which seeds are drawn uniformly, m. The caller passes the
/// vessel's bounding box. Particles may lie outside it; they are still assigned.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GrainRegion {
    /// Lower corner, m.
    pub min: DVec3,
    /// Upper corner, m. Must be strictly greater than `min` on every axis.
    pub max: DVec3,
}

impl GrainRegion {
    /// Box from its two corners, m.
    pub fn new(min: DVec3, max: DVec3) -> Self {
        Self { min, max }
    }

    /// Edge lengths, m.
    pub fn extent(&self) -> DVec3 {
        self.max - self.min
    }

    /// Volume, m³.
    pub fn volume(&self) -> f64 {
        let e = self.extent();
        e.x * e.y * e.z
    }

    /// Checks that the corners are finite and that the box has positive extent on every axis.
    pub fn validate(&self) -> Result<(), GrainError> {
        let e = self.extent();
        let ok = self.min.is_finite()
            && self.max.is_finite()
            && e.x > 0.0
            && e.y > 0.0
            && e.z > 0.0
            && self.volume().is_finite();
        if ok {
            Ok(())
        } else {
            Err(GrainError::InvalidRegion {
                min: self.min.to_array(),
                max: self.max.to_array(),
            })
        }
    }
}

/// Everything [`build_grains`] needs besides the particles, the region and the RNG.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GrainConfig {
    /// The minerals. A mineral's index in this list is its `u8` mineral id in
    /// the outputs, so at most 255 minerals are allowed.
    pub minerals: Vec<MineralSpec>,
    /// How grain counts and sizes are chosen.
    pub sizing: GrainSizing,
    /// Laguerre (default) or Voronoi.
    pub tessellation: Tessellation,
    /// Relabelling stops once every mineral is within this absolute volume
    /// fraction of its target. Default [`DEFAULT_FRACTION_GOAL`].
    ///
    /// Relabelling method (deterministic greedy). Let e_m = (particle volume of
    /// mineral m) − target_m × (total particle volume). Take the pair
    /// (o, u) = (most over target, most under target), then the next pairs in
    /// decreasing e_o − e_u (ties: lower mineral indices first). For the first
    /// pair that allows it, move to mineral u the grain of mineral o whose
    /// particle volume v is closest to (e_o − e_u)/2. That value is the one that
    /// equalises the two errors. Ties go to the lower grain id. A move is made
    /// only if v < e_o − e_u, so that Σ e_m² strictly decreases and neither
    /// error of the pair grows in magnitude. Repeat until the goal is met, no
    /// pair admits a move, or a cap of 4 × grains + 64 moves is reached.
    pub fraction_goal: f64,
    /// After relabelling, [`build_grains`] returns
    /// [`GrainError::FractionsNotReached`] if any mineral is farther than this
    /// from its target (absolute volume fraction). Default
    /// [`DEFAULT_MAX_FRACTION_ERROR`]. Set it to 1 to accept any result.
    pub max_fraction_error: f64,
}

impl GrainConfig {
    /// Config with Laguerre tessellation and the default tolerances.
    pub fn new(minerals: Vec<MineralSpec>, sizing: GrainSizing) -> Self {
        Self {
            minerals,
            sizing,
            tessellation: Tessellation::Laguerre,
            fraction_goal: DEFAULT_FRACTION_GOAL,
            max_fraction_error: DEFAULT_MAX_FRACTION_ERROR,
        }
    }
}

/// One grain seed (a Laguerre/Voronoi generator).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Seed {
    /// Seed position, m.
    pub position: DVec3,
    /// Power weight, m². Equal to (diameter/2)² for Laguerre, 0 for Voronoi.
    pub weight: f64,
    /// Drawn grain diameter, m. This is the nominal size; the achieved size is in
    /// the statistics.
    pub diameter: f64,
    /// Index of the mineral whose size distribution this seed was drawn from.
    /// After relabelling, the grain's final mineral is
    /// [`GrainStructure::grain_mineral`], which may differ.
    pub mineral: u8,
}

/// The grain boundary (Laguerre facet plane) between two grains a and b.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoundaryPlane {
    /// Unit normal along s_b − s_a, pointing from grain a to grain b.
    pub normal: DVec3,
    /// Signed distance of the plane from s_a along `normal`, m:
    /// (|d|² + w_a − w_b) / (2|d|) with d = s_b − s_a.
    pub offset: f64,
    /// The point s_a + offset · normal of the plane, m.
    pub point: DVec3,
}

impl BoundaryPlane {
    /// Signed distance of `x` from the plane, m. It is positive on grain b's side.
    pub fn signed_distance(&self, x: DVec3) -> f64 {
        (x - self.point).dot(self.normal)
    }
}

/// The boundary plane between the cells of seeds `a` and `b`, where the power
/// distances of the two seeds are equal. Returns `None` if the seeds coincide.
/// The normal is exactly `(b − a) / |b − a|`, each component correctly rounded,
/// so it is parallel to the seed-to-seed direction and exactly antisymmetric in
/// (a, b).
pub fn boundary_plane_between(a: &Seed, b: &Seed) -> Option<BoundaryPlane> {
    let d = b.position - a.position;
    let len = d.length();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    let normal = d / len;
    let offset = (len * len + a.weight - b.weight) / (2.0 * len);
    Some(BoundaryPlane {
        normal,
        offset,
        point: a.position + normal * offset,
    })
}

/// The mineral grain structure of a packing. Grain ids run compactly from 0 to
/// n − 1 in seed order, and only grains that received at least one particle
/// are kept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GrainStructure {
    /// One seed per grain; `seeds[g]` generated grain `g`.
    pub seeds: Vec<Seed>,
    /// Grain id of every particle, in input order.
    pub particle_grain: Vec<u32>,
    /// Final mineral index (into `mineral_names`) of every grain.
    pub grain_mineral: Vec<u8>,
    /// Mineral names, in the order of the config.
    pub mineral_names: Vec<String>,
    /// The tessellation actually used. It is Voronoi if requested, or if all
    /// seed diameters came out equal.
    pub tessellation: Tessellation,
    /// Statistics.
    pub stats: GrainStats,
    /// Facet normals of imported cells, (a, b, unit normal from a to b) with a < b,
    /// sorted: the face the two cells share. Empty for generated grains, whose facet
    /// normals follow from the seeds.
    #[serde(default)]
    pub facet_normals: Vec<(u32, u32, DVec3)>,
}

impl GrainStructure {
    /// Number of grains.
    pub fn grain_count(&self) -> usize {
        self.seeds.len()
    }

    /// Mineral index of particle `i`, or `None` if there is no such particle.
    pub fn particle_mineral(&self, i: usize) -> Option<u8> {
        let g = *self.particle_grain.get(i)?;
        self.grain_mineral.get(g as usize).copied()
    }

    fn seed(&self, g: u32) -> Result<&Seed, GrainError> {
        self.seeds.get(g as usize).ok_or(GrainError::UnknownGrain {
            grain: g,
            count: self.seeds.len(),
        })
    }

    /// Unit normal of the boundary between grains `a` and `b`, along
    /// s_b − s_a (the Laguerre facet normal, from a's grain to b's). It is
    /// exactly parallel to the seed-to-seed direction and exactly antisymmetric.
    /// Errors if a grain id is out of range or the two seeds coincide
    /// (which includes a == b).
    ///
    /// For imported cells that share a face, it is that face's normal instead
    /// ([`GrainStructure::facet_normals`]).
    pub fn boundary_normal(&self, a: u32, b: u32) -> Result<DVec3, GrainError> {
        let (lo, hi, sign) = if a < b { (a, b, 1.0) } else { (b, a, -1.0) };
        if let Ok(k) = self
            .facet_normals
            .binary_search_by(|&(x, y, _)| (x, y).cmp(&(lo, hi)))
        {
            return Ok(self.facet_normals[k].2 * sign);
        }
        Ok(self.boundary_plane(a, b)?.normal)
    }

    /// Boundary plane between grains `a` and `b`; see [`BoundaryPlane`]. Errors as
    /// [`GrainStructure::boundary_normal`].
    pub fn boundary_plane(&self, a: u32, b: u32) -> Result<BoundaryPlane, GrainError> {
        let sa = self.seed(a)?;
        let sb = self.seed(b)?;
        boundary_plane_between(sa, sb).ok_or(GrainError::CoincidentSeeds { a, b })
    }
}

/// Errors of the grain-structure module.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GrainError {
    /// No particles were given.
    #[error("no particles given: the grain structure needs at least one particle")]
    NoParticles,
    /// The centre and radius slices differ in length.
    #[error("{centres} particle centres but {radii} radii")]
    LengthMismatch {
        /// Number of centres.
        centres: usize,
        /// Number of radii.
        radii: usize,
    },
    /// A particle centre has a non-finite coordinate.
    #[error("particle {index}: centre is not finite")]
    NonFiniteCentre {
        /// Particle index.
        index: usize,
    },
    /// A particle radius is not positive and finite.
    #[error("particle {index}: radius {radius} m must be positive and finite")]
    NonPositiveRadius {
        /// Particle index.
        index: usize,
        /// The offending radius, m.
        radius: f64,
    },
    /// No minerals were given.
    #[error("no minerals given")]
    NoMinerals,
    /// More than 255 minerals were given.
    #[error("{0} minerals given, at most 255 are supported")]
    TooManyMinerals(usize),
    /// A volume fraction is outside \[0, 1\] or not finite.
    #[error("mineral `{name}`: volume_fraction {value} must be within [0, 1]")]
    InvalidFraction {
        /// Mineral name.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// The volume fractions do not sum to 1 ± [`FRACTION_SUM_TOLERANCE`].
    #[error("mineral volume fractions sum to {sum}, expected 1 ± 0.001")]
    FractionSum {
        /// The actual sum.
        sum: f64,
    },
    /// A crystal size is not positive and finite.
    #[error("mineral `{name}`: crystal_size {value} m must be positive and finite")]
    NonPositiveCrystalSize {
        /// Mineral name.
        name: String,
        /// The offending value, m.
        value: f64,
    },
    /// A crystal-size half-range is negative or not finite.
    #[error("mineral `{name}`: crystal_size_half_range {value} m must be non-negative and finite")]
    InvalidHalfRange {
        /// Mineral name.
        name: String,
        /// The offending value, m.
        value: f64,
    },
    /// The seed region is not a finite box with positive extent.
    #[error("grain region min {min:?} max {max:?} m must be finite with max > min on every axis")]
    InvalidRegion {
        /// Lower corner, m.
        min: [f64; 3],
        /// Upper corner, m.
        max: [f64; 3],
    },
    /// `GrainSizing::GrainCount(0)`.
    #[error("grain count must be at least 1")]
    ZeroGrainCount,
    /// Too many seeds would be generated.
    #[error(
        "{count} grain seeds requested, more than the limit of {limit}; crystal sizes too small for the region?"
    )]
    TooManySeeds {
        /// Requested (or reached) count.
        count: usize,
        /// [`MAX_SEEDS`].
        limit: usize,
    },
    /// The seed list given for assignment is empty.
    #[error("no grain seeds given")]
    NoSeeds,
    /// A seed has a non-finite position or weight.
    #[error("seed {index}: position or weight is not finite")]
    NonFiniteSeed {
        /// Seed index.
        index: usize,
    },
    /// A tolerance in [`GrainConfig`] is not a finite value ≥ 0.
    #[error("{name} = {value} must be finite and non-negative")]
    InvalidTolerance {
        /// Field name.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A grain id passed to a boundary query does not exist.
    #[error("grain {grain} does not exist ({count} grains)")]
    UnknownGrain {
        /// The grain id.
        grain: u32,
        /// Number of grains.
        count: usize,
    },
    /// Two grains have coincident seeds, so there is no boundary plane.
    #[error("grains {a} and {b} have coincident seeds: no boundary plane")]
    CoincidentSeeds {
        /// First grain.
        a: u32,
        /// Second grain.
        b: u32,
    },
    /// An imported cell is not a valid closed polyhedron.
    #[error("tessellation cell {id}: {reason}")]
    InvalidCell {
        /// Cell id in the source file.
        id: u32,
        /// What is wrong.
        reason: String,
    },
    /// Particle centres lie outside every imported cell by more than their radius.
    #[error(
        "{count} of {total} particle centres (first: particle {first}) lie outside the tessellation in {file}: {boxes}"
    )]
    OutsideTessellation {
        /// The tessellation's source file.
        file: String,
        /// Particles outside.
        count: usize,
        /// All particles.
        total: usize,
        /// Index of the first one outside.
        first: usize,
        /// The cells' box and the particle centres' box.
        boxes: Box<imported::BoxPair>,
    },
    /// The imported cells do not cover the vessel.
    #[error("the tessellation in {file} does not cover the specimen: {boxes}")]
    TessellationTooSmall {
        /// The tessellation's source file.
        file: String,
        /// The cells' box and the vessel's box.
        boxes: Box<imported::BoxPair>,
    },
    /// A cell's group has no mineral in the group → mineral map.
    #[error(
        "tessellation cell {cell} has group {group}, but grains.group_minerals names {groups} minerals for groups 1..={groups}"
    )]
    UnmappedGroup {
        /// Cell id in the source file.
        cell: u32,
        /// Its group (None shown as 0).
        group: u32,
        /// Length of the map.
        groups: usize,
    },
    /// After relabelling, a mineral fraction is still too far from its target.
    #[error(
        "mineral `{name}`: achieved volume fraction {achieved:.4} is more than {tolerance} from the target {target:.4} (too few or too coarse grains?)"
    )]
    FractionsNotReached {
        /// Mineral name.
        name: String,
        /// Target fraction (normalised).
        target: f64,
        /// Achieved fraction by particle volume.
        achieved: f64,
        /// [`GrainConfig::max_fraction_error`].
        tolerance: f64,
    },
}

fn validate_particles(centres: &[DVec3], radii: &[f64]) -> Result<(), GrainError> {
    if centres.len() != radii.len() {
        return Err(GrainError::LengthMismatch {
            centres: centres.len(),
            radii: radii.len(),
        });
    }
    if centres.is_empty() {
        return Err(GrainError::NoParticles);
    }
    if let Some(index) = centres.iter().position(|c| !c.is_finite()) {
        return Err(GrainError::NonFiniteCentre { index });
    }
    if let Some(index) = radii.iter().position(|&r| !(r.is_finite() && r > 0.0)) {
        return Err(GrainError::NonPositiveRadius {
            index,
            radius: radii[index],
        });
    }
    Ok(())
}

/// The checks shared by both builders; returns the normalised fraction targets.
fn validate_inputs(
    centres: &[DVec3],
    radii: &[f64],
    config: &GrainConfig,
) -> Result<Vec<f64>, GrainError> {
    validate_particles(centres, radii)?;
    validate_tolerance("fraction_goal", config.fraction_goal)?;
    validate_tolerance("max_fraction_error", config.max_fraction_error)?;
    seeds::normalised_fractions(&config.minerals)
}

fn validate_tolerance(name: &'static str, value: f64) -> Result<(), GrainError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(GrainError::InvalidTolerance { name, value })
    }
}

/// Builds the grain structure of a packing.
///
/// * `centres`: particle centres, m. `radii`: particle radii, m (> 0), same length.
/// * `region`: box in which the seeds are drawn, m (normally the vessel's bounding box).
/// * `rng`: the caller's seeded generator. Seeds are drawn from it, so the
///   output depends only on the inputs and the generator state.
///
/// Seeds come from [`generate_seeds`] and particles are assigned with
/// [`assign_particles`]. In `GrainCount` mode, seeds are topped up as described
/// in [`GrainSizing::GrainCount`]. Seeds that receive no particle are dropped,
/// and the rest are renumbered 0..n in seed order. The grains then take their seed's
/// mineral and are relabelled as described in [`GrainConfig::fraction_goal`].
pub fn build_grains(
    centres: &[DVec3],
    radii: &[f64],
    region: &GrainRegion,
    config: &GrainConfig,
    rng: &mut ChaCha8Rng,
) -> Result<GrainStructure, GrainError> {
    let targets = validate_inputs(centres, radii, config)?;

    let (mut all_seeds, plan) = seeds::generate_with_plan(
        region,
        &config.minerals,
        config.sizing,
        config.tessellation,
        rng,
    )?;
    let mut raw = assign_particles(centres, &all_seeds)?;
    let mut seeds_generated = all_seeds.len();

    if let GrainSizing::GrainCount(n) = config.sizing {
        // Top up seeds whose cells caught no particle, so that the grain count
        // reaches n. Dropping an empty seed never changes any particle's
        // assignment, so the kept seeds plus the new ones are still an exact
        // power diagram.
        let mut previous = 0usize;
        let mut stalls = 0usize;
        for _ in 0..MAX_TOP_UP_ROUNDS {
            let mut used = vec![false; all_seeds.len()];
            for &g in &raw {
                used[g as usize] = true;
            }
            let mut nonempty = vec![0usize; config.minerals.len()];
            for (s, _) in all_seeds.iter().zip(&used).filter(|(_, u)| **u) {
                nonempty[s.mineral as usize] += 1;
            }
            let k: usize = nonempty.iter().sum();
            if k <= previous {
                stalls += 1;
            }
            if k >= n || stalls >= MAX_TOP_UP_STALLS {
                break;
            }
            previous = previous.max(k);
            let deficit: Vec<f64> = plan
                .counts
                .iter()
                .zip(&nonempty)
                .map(|(&c, &e)| c.saturating_sub(e) as f64)
                .collect();
            let total_deficit: f64 = deficit.iter().sum();
            if total_deficit <= 0.0 {
                break;
            }
            let weights: Vec<f64> = deficit.iter().map(|d| d / total_deficit).collect();
            let add = seeds::apportion(n - k, &weights);
            let extra = seeds::top_up(region, &config.minerals, &plan, &add, rng);
            seeds_generated += extra.len();
            let mut next: Vec<Seed> = all_seeds
                .iter()
                .zip(&used)
                .filter(|(_, u)| **u)
                .map(|(s, _)| *s)
                .collect();
            next.extend(extra);
            seeds::sort_seeds(&mut next);
            all_seeds = next;
            raw = assign_particles(centres, &all_seeds)?;
        }
    }
    let tessellation = if all_seeds.iter().all(|s| s.weight == 0.0) {
        Tessellation::Voronoi
    } else {
        Tessellation::Laguerre
    };
    let seed_mineral: Vec<u8> = all_seeds.iter().map(|s| s.mineral).collect();
    finish(
        Raw {
            seeds: all_seeds,
            assignment: raw,
            seeds_generated,
            tessellation,
        },
        radii,
        config,
        &targets,
        |_, _| Ok(Labels::Relabel(seed_mineral)),
    )
    .map(|(structure, _)| structure)
}

/// A tessellation's raw result before empty cells are dropped.
struct Raw {
    seeds: Vec<Seed>,
    assignment: Vec<u32>,
    seeds_generated: usize,
    tessellation: Tessellation,
}

/// How grains get their minerals.
enum Labels {
    /// One mineral per raw seed, then relabelled to the fraction targets.
    Relabel(Vec<u8>),
    /// One mineral per kept grain, final (taken from the source).
    Fixed(Vec<u8>),
}

/// Drop empty seeds, renumber compactly in seed order, give the grains their minerals
/// (`labels` gets the kept raw seed indices and the grains' particle volumes), compute
/// the statistics and check the fractions. Also returns the raw index of every kept grain.
fn finish(
    raw: Raw,
    radii: &[f64],
    config: &GrainConfig,
    targets: &[f64],
    labels: impl FnOnce(&[usize], &[f64]) -> Result<Labels, GrainError>,
) -> Result<(GrainStructure, Vec<usize>), GrainError> {
    let mut count = vec![0u32; raw.seeds.len()];
    for &g in &raw.assignment {
        count[g as usize] += 1;
    }
    let mut new_id = vec![u32::MAX; raw.seeds.len()];
    let mut kept = Vec::new();
    for (i, c) in count.iter().enumerate() {
        if *c > 0 {
            new_id[i] = kept.len() as u32;
            kept.push(i);
        }
    }
    let particle_grain: Vec<u32> = raw.assignment.iter().map(|&g| new_id[g as usize]).collect();
    let seeds_kept: Vec<Seed> = kept.iter().map(|&i| raw.seeds[i]).collect();

    let mut grain_volume = vec![0.0f64; seeds_kept.len()];
    for (&g, &r) in particle_grain.iter().zip(radii) {
        grain_volume[g as usize] += sphere_volume(r);
    }
    let (initial_mineral, grain_mineral, check) = match labels(&kept, &grain_volume)? {
        Labels::Relabel(per_seed) => {
            let initial: Vec<u8> = kept.iter().map(|&i| per_seed[i]).collect();
            let mut grain_mineral = initial.clone();
            relabel::balance(
                &grain_volume,
                &mut grain_mineral,
                targets,
                config.fraction_goal,
            );
            (initial, grain_mineral, true)
        }
        Labels::Fixed(m) => (m.clone(), m, false),
    };

    let stats = stats::compute(&stats::StatsInput {
        names: &config.minerals,
        targets,
        particle_grain: &particle_grain,
        grain_volume: &grain_volume,
        initial_mineral: &initial_mineral,
        grain_mineral: &grain_mineral,
        seeds_generated: raw.seeds_generated,
    });

    for m in stats.minerals.iter().filter(|_| check) {
        if (m.achieved_fraction - m.target_fraction).abs() > config.max_fraction_error {
            return Err(GrainError::FractionsNotReached {
                name: m.name.clone(),
                target: m.target_fraction,
                achieved: m.achieved_fraction,
                tolerance: config.max_fraction_error,
            });
        }
    }

    let structure = GrainStructure {
        seeds: seeds_kept,
        particle_grain,
        grain_mineral,
        mineral_names: config.minerals.iter().map(|m| m.name.clone()).collect(),
        tessellation: raw.tessellation,
        stats,
        facet_normals: Vec::new(),
    };
    Ok((structure, kept))
}

/// Builds the grain structure of a packing from imported cells
/// ([`imported::ImportedCells`]) instead of drawn seeds.
///
/// * Each particle takes the cell that holds its centre ([`imported::assign_to_cells`]);
///   cells that hold no centre are dropped and the rest renumbered in file order.
/// * `group_minerals`: if given, a cell of group k (1-based) becomes mineral
///   `group_minerals[k − 1]` and no relabelling takes place (the fractions are then
///   only reported against the targets); a cell without a group or with a group past
///   the map is an error. Otherwise the minerals follow the volume fractions
///   (grains in an order shuffled with `rng` take minerals by cumulative volume, then the relabelling of
///   [`GrainConfig::fraction_goal`], checked against
///   [`GrainConfig::max_fraction_error`]).
/// * The grain seeds are the cells' generators (voxel cells: their voxel centroids) with
///   weight 0 and the cell's equivalent-sphere diameter (6V/π)^⅓; boundary normals are the
///   shared faces' normals (voxel cells: their net face area, [`raster`]), in
///   [`GrainStructure::facet_normals`].
///
/// `config.sizing` and `config.tessellation` are not used.
pub fn build_grains_from_cells(
    centres: &[DVec3],
    radii: &[f64],
    cells: &imported::ImportedCells,
    config: &GrainConfig,
    group_minerals: Option<&[u8]>,
    rng: &mut ChaCha8Rng,
) -> Result<GrainStructure, GrainError> {
    let targets = validate_inputs(centres, radii, config)?;
    let assignment = imported::assign_to_cells(centres, radii, cells)?;
    let seeds: Vec<Seed> = cells
        .cells
        .iter()
        .map(|c| Seed {
            position: c.seed,
            weight: 0.0,
            diameter: (6.0 * c.volume.max(0.0) / std::f64::consts::PI).cbrt(),
            mineral: 0,
        })
        .collect();
    let raw = Raw {
        seeds_generated: seeds.len(),
        seeds,
        assignment,
        tessellation: Tessellation::Imported,
    };
    let n_min = config.minerals.len();
    let (mut structure, kept) = finish(raw, radii, config, &targets, |kept, volume| {
        let Some(map) = group_minerals else {
            let per_grain = imported::minerals_by_fraction(volume, &targets, rng);
            let mut per_seed = vec![0u8; cells.cells.len()];
            for (&i, &m) in kept.iter().zip(&per_grain) {
                per_seed[i] = m;
            }
            return Ok(Labels::Relabel(per_seed));
        };
        kept.iter()
            .map(|&i| {
                let c = &cells.cells[i];
                let group = c.group.unwrap_or(0);
                let unmapped = GrainError::UnmappedGroup {
                    cell: c.id,
                    group,
                    groups: map.len(),
                };
                let m = (group as usize)
                    .checked_sub(1)
                    .and_then(|k| map.get(k))
                    .ok_or(unmapped)?;
                if *m as usize >= n_min {
                    return Err(GrainError::UnmappedGroup {
                        cell: c.id,
                        group,
                        groups: map.len(),
                    });
                }
                Ok(*m)
            })
            .collect::<Result<Vec<u8>, _>>()
            .map(Labels::Fixed)
    })?;
    structure.facet_normals = facet_normals(cells, &kept);
    Ok(structure)
}

/// The shared faces of the kept cells (`kept[g]` = raw cell index of grain g, increasing) in
/// grain ids: [`imported::ImportedCells::shared_faces`] with both cells kept, renumbered
/// (the order is kept because the renumbering is monotone).
fn facet_normals(cells: &imported::ImportedCells, kept: &[usize]) -> Vec<(u32, u32, DVec3)> {
    let mut grain = vec![u32::MAX; cells.cells.len()];
    for (g, &i) in kept.iter().enumerate() {
        grain[i] = g as u32;
    }
    cells
        .shared_faces()
        .into_iter()
        .map(|(a, b, n)| (grain[a as usize], grain[b as usize], n))
        .filter(|&(a, b, _)| a != u32::MAX && b != u32::MAX)
        .collect()
}

/// Sphere volume 4/3 π r³, m³.
pub(crate) fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r * r * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    const MM: f64 = 1e-3;

    fn mudstone() -> Vec<MineralSpec> {
        vec![
            MineralSpec::new("quartz", 0.384, 1.896 * MM, 1.0 * MM),
            MineralSpec::new("feldspar", 0.165, 2.296 * MM, 1.0 * MM),
            MineralSpec::new("clay", 0.419, 1.696 * MM, 1.0 * MM),
            MineralSpec::new("other", 0.032, 1.296 * MM, 1.0 * MM),
        ]
    }

    fn region() -> GrainRegion {
        GrainRegion::new(DVec3::ZERO, DVec3::new(20.0 * MM, 20.0 * MM, 40.0 * MM))
    }

    fn unit(rng: &mut ChaCha8Rng) -> f64 {
        (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// ≈4,500 particles, diameters uniform 0.96–1.92 mm, centres uniform in the box.
    fn particles(n: usize, seed: u64) -> (Vec<DVec3>, Vec<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let r = region();
        let mut c = Vec::with_capacity(n);
        let mut rad = Vec::with_capacity(n);
        for _ in 0..n {
            let d = (0.96 + 0.96 * unit(&mut rng)) * MM;
            let half = DVec3::splat(d / 2.0);
            let span = r.extent() - 2.0 * half;
            let u = DVec3::new(unit(&mut rng), unit(&mut rng), unit(&mut rng));
            c.push(r.min + half + span * u);
            rad.push(d / 2.0);
        }
        (c, rad)
    }

    fn build(cfg: &GrainConfig, seed: u64) -> GrainStructure {
        let (c, r) = particles(4500, 11);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        build_grains(&c, &r, &region(), cfg, &mut rng).unwrap()
    }

    fn check_consistent(gs: &GrainStructure, radii: &[f64]) {
        let n = gs.grain_count();
        assert_eq!(gs.grain_mineral.len(), n);
        assert_eq!(gs.particle_grain.len(), radii.len());
        let mut count = vec![0usize; n];
        for &g in &gs.particle_grain {
            count[g as usize] += 1;
        }
        assert!(count.iter().all(|&k| k > 0), "empty grain kept");
        let st = &gs.stats;
        assert_eq!(st.grain_count, n);
        assert_eq!(st.grains_per_mineral().iter().sum::<usize>(), n);
        assert_eq!(
            st.minerals.iter().map(|m| m.particle_count).sum::<usize>(),
            radii.len()
        );
        let sum: f64 = st.achieved_fractions().iter().sum();
        assert!((sum - 1.0).abs() < 1e-12);
        // Achieved fractions recomputed from scratch.
        let total: f64 = radii.iter().map(|&r| sphere_volume(r)).sum();
        let mut vol = vec![0.0; gs.mineral_names.len()];
        for (i, &r) in radii.iter().enumerate() {
            vol[gs.particle_mineral(i).unwrap() as usize] += sphere_volume(r);
        }
        for (m, v) in st.minerals.iter().zip(vol) {
            assert!((m.achieved_fraction - v / total).abs() < 1e-12);
            if m.grain_count > 0 {
                assert!(m.min_equivalent_diameter <= m.mean_equivalent_diameter);
                assert!(m.mean_equivalent_diameter <= m.max_equivalent_diameter);
                assert!(m.min_equivalent_diameter >= 0.96 * MM * (1.0 - 1e-12));
            }
        }
        assert!((st.mean_particles_per_grain - radii.len() as f64 / n as f64).abs() < 1e-12);
        assert_eq!(st.seeds_generated, n + st.empty_seeds_dropped);
    }

    #[test]
    fn realistic_case_hits_fractions_crystal_size() {
        let cfg = GrainConfig::new(mudstone(), GrainSizing::CrystalSize);
        let gs = build(&cfg, 1);
        let (_, r) = particles(4500, 11);
        check_consistent(&gs, &r);
        assert_eq!(gs.tessellation, Tessellation::Laguerre);
        for m in &gs.stats.minerals {
            assert!(
                (m.achieved_fraction - m.target_fraction).abs() <= 0.02,
                "{}: {} vs {}",
                m.name,
                m.achieved_fraction,
                m.target_fraction
            );
            assert!(m.grain_count > 0, "{}", m.name);
        }
        assert!(gs.stats.max_fraction_error() <= DEFAULT_FRACTION_GOAL);
        // Grains are about one particle across at the paper's sizes (physics.md §14.5).
        assert!(gs.stats.mean_particles_per_grain > 1.0);
        assert!(gs.stats.mean_particles_per_grain < 4.0);
    }

    #[test]
    fn realistic_case_hits_fractions_grain_count_500() {
        let cfg = GrainConfig::new(mudstone(), GrainSizing::GrainCount(500));
        let gs = build(&cfg, 2);
        let (_, r) = particles(4500, 11);
        check_consistent(&gs, &r);
        assert_eq!(gs.grain_count(), 500);
        assert!(gs.stats.seeds_generated >= 500);
        for m in &gs.stats.minerals {
            assert!(
                (m.achieved_fraction - m.target_fraction).abs() <= 0.02,
                "{m:?}"
            );
        }
        assert!(gs.stats.mean_particles_per_grain > 8.0);
        // Per-mineral grain counts follow the fractions (±relabelling).
        let per = gs.stats.grains_per_mineral();
        assert!(
            per[0].abs_diff(192) <= 15 && per[2].abs_diff(210) <= 15,
            "{per:?}"
        );
    }

    #[test]
    fn grain_count_mode_reaches_the_count_at_few_particles_per_grain() {
        let (_, r) = particles(4500, 11);
        for n in [2000usize, 3000] {
            let cfg = GrainConfig::new(mudstone(), GrainSizing::GrainCount(n));
            let gs = build(&cfg, 7);
            check_consistent(&gs, &r);
            // Near one particle per grain the count may fall slightly short.
            assert!(gs.grain_count() <= n);
            assert!(
                gs.grain_count() as f64 >= 0.97 * n as f64,
                "{}",
                gs.grain_count()
            );
            assert!(gs.stats.max_fraction_error() <= 0.02);
        }
    }

    #[test]
    fn pipeline_assignment_equals_brute_force() {
        let (c, r) = particles(4500, 11);
        for (k, sizing) in [GrainSizing::CrystalSize, GrainSizing::GrainCount(700)]
            .into_iter()
            .enumerate()
        {
            let cfg = GrainConfig::new(mudstone(), sizing);
            let mut rng = ChaCha8Rng::seed_from_u64(30 + k as u64);
            let gs = build_grains(&c, &r, &region(), &cfg, &mut rng).unwrap();
            // Against the kept seeds (dropping empty seeds changes no assignment).
            let brute = assign_particles_brute_force(&c, &gs.seeds).unwrap();
            assert_eq!(gs.particle_grain, brute);
            if sizing == GrainSizing::CrystalSize {
                // And against all generated seeds (no top-up in this mode).
                let mut rng = ChaCha8Rng::seed_from_u64(30 + k as u64);
                let seeds =
                    generate_seeds(&region(), &cfg.minerals, sizing, cfg.tessellation, &mut rng)
                        .unwrap();
                assert_eq!(seeds.len(), gs.stats.seeds_generated);
                let brute = assign_particles_brute_force(&c, &seeds).unwrap();
                for (i, &g) in gs.particle_grain.iter().enumerate() {
                    assert_eq!(
                        gs.seeds[g as usize], seeds[brute[i] as usize],
                        "particle {i}"
                    );
                }
            }
        }
    }

    #[test]
    fn boundary_normals_are_parallel_to_seed_direction() {
        let cfg = GrainConfig::new(mudstone(), GrainSizing::CrystalSize);
        let gs = build(&cfg, 3);
        let (c, _) = particles(4500, 11);
        let n = gs.grain_count() as u32;
        let mut checked = 0;
        for a in (0..n).step_by(7) {
            for b in [(a * 31 + 5) % n, (a + 1) % n] {
                if a == b {
                    continue;
                }
                let sa = gs.seeds[a as usize];
                let sb = gs.seeds[b as usize];
                let d = sb.position - sa.position;
                let nrm = gs.boundary_normal(a, b).unwrap();
                // Exactly the normalised seed-to-seed vector, and exactly antisymmetric.
                assert_eq!(nrm, d / d.length());
                assert_eq!(gs.boundary_normal(b, a).unwrap(), -nrm);
                assert!(nrm.cross(d).length() <= 4.0 * f64::EPSILON * d.length());
                assert!(nrm.dot(d) > 0.0);
                assert!((nrm.length() - 1.0).abs() <= 2.0 * f64::EPSILON);
                let plane = gs.boundary_plane(a, b).unwrap();
                let len = d.length();
                assert_eq!(
                    plane.offset,
                    (len * len + sa.weight - sb.weight) / (2.0 * len)
                );
                // The plane is where the two power distances are equal.
                let pa = power_distance(plane.point, sa.position, sa.weight);
                let pb = power_distance(plane.point, sb.position, sb.weight);
                assert!((pa - pb).abs() <= 1e-9 * (len * len + sa.weight + sb.weight));
                checked += 1;
            }
        }
        assert!(checked > 100);
        // Particles of touching grains lie on their own grain's side of the facet.
        for (i, &gi) in gs.particle_grain.iter().enumerate().step_by(3) {
            for j in (i + 1)..c.len().min(i + 200) {
                let gj = gs.particle_grain[j];
                if gi != gj && (c[i] - c[j]).length() < 1.92 * MM {
                    let p = gs.boundary_plane(gi, gj).unwrap();
                    let tol = 1e-9 * MM;
                    assert!(p.signed_distance(c[i]) <= tol);
                    assert!(p.signed_distance(c[j]) >= -tol);
                }
            }
        }
    }

    #[test]
    fn boundary_query_errors() {
        let cfg = GrainConfig::new(mudstone(), GrainSizing::GrainCount(100));
        let gs = build(&cfg, 4);
        let n = gs.grain_count() as u32;
        assert_eq!(
            gs.boundary_normal(0, n),
            Err(GrainError::UnknownGrain {
                grain: n,
                count: n as usize
            })
        );
        assert_eq!(
            gs.boundary_plane(1, 1),
            Err(GrainError::CoincidentSeeds { a: 1, b: 1 })
        );
        assert_eq!(gs.particle_mineral(usize::MAX), None);
    }

    #[test]
    fn same_seed_is_bitwise_identical_for_1_and_2_threads() {
        let (c, r) = particles(4500, 11);
        let run = |threads: usize, sizing: GrainSizing| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let cfg = GrainConfig::new(mudstone(), sizing);
                let mut rng = ChaCha8Rng::seed_from_u64(99);
                let gs = build_grains(&c, &r, &region(), &cfg, &mut rng).unwrap();
                // Debug prints f64 in shortest round-trip form: equal strings
                // mean bitwise-equal values.
                format!("{gs:?}")
            })
        };
        for sizing in [GrainSizing::CrystalSize, GrainSizing::GrainCount(500)] {
            let one = run(1, sizing);
            assert_eq!(one, run(2, sizing));
            assert_eq!(one, run(2, sizing));
        }
    }

    #[test]
    fn different_seeds_give_different_structures_with_similar_fractions() {
        let cfg = GrainConfig::new(mudstone(), GrainSizing::CrystalSize);
        let runs: Vec<GrainStructure> = (100..104).map(|s| build(&cfg, s)).collect();
        for (k, a) in runs.iter().enumerate() {
            for b in &runs[k + 1..] {
                assert_ne!(a.particle_grain, b.particle_grain);
                assert_ne!(a.seeds, b.seeds);
                for (ma, mb) in a.stats.minerals.iter().zip(&b.stats.minerals) {
                    assert!((ma.achieved_fraction - mb.achieved_fraction).abs() <= 0.02);
                }
            }
            for m in &a.stats.minerals {
                assert!((m.achieved_fraction - m.target_fraction).abs() <= 0.02);
                // Before relabelling the fractions scatter, but only statistically.
                assert!(
                    (m.initial_fraction - m.target_fraction).abs() <= 0.06,
                    "{m:?}"
                );
            }
            assert!(a.stats.relabelled_grains < a.grain_count() / 10);
        }
        // Grain counts are statistically similar too.
        let counts: Vec<f64> = runs.iter().map(|g| g.grain_count() as f64).collect();
        let mean = counts.iter().sum::<f64>() / counts.len() as f64;
        assert!(
            counts.iter().all(|&c| (c / mean - 1.0).abs() < 0.05),
            "{counts:?}"
        );
    }

    #[test]
    fn voronoi_when_requested_or_sizes_equal() {
        let mut cfg = GrainConfig::new(mudstone(), GrainSizing::CrystalSize);
        cfg.tessellation = Tessellation::Voronoi;
        let gs = build(&cfg, 5);
        assert_eq!(gs.tessellation, Tessellation::Voronoi);
        assert!(gs.seeds.iter().all(|s| s.weight == 0.0));

        let equal = vec![
            MineralSpec::new("a", 0.6, 2.0 * MM, 0.0),
            MineralSpec::new("b", 0.4, 2.0 * MM, 0.0),
        ];
        let gs = build(&GrainConfig::new(equal, GrainSizing::CrystalSize), 6);
        assert_eq!(gs.tessellation, Tessellation::Voronoi);
        for m in &gs.stats.minerals {
            assert!((m.achieved_fraction - m.target_fraction).abs() <= 0.02);
        }
    }

    #[test]
    fn validation_errors() {
        let (c, r) = particles(200, 11);
        let reg = region();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let good = GrainConfig::new(mudstone(), GrainSizing::CrystalSize);

        // Fractions not summing to 1 ± 1e-3.
        let mut cfg = good.clone();
        cfg.minerals[3].volume_fraction = 0.034;
        let e = build_grains(&c, &r, &reg, &cfg, &mut rng).unwrap_err();
        assert!(matches!(e, GrainError::FractionSum { .. }), "{e}");
        assert!(e.to_string().contains("sum to"), "{e}");
        cfg.minerals[3].volume_fraction = 0.0325;
        let mut loose = cfg.clone();
        loose.max_fraction_error = 1.0;
        assert!(build_grains(&c, &r, &reg, &loose, &mut rng).is_ok());

        // Non-positive sizes.
        let mut cfg = good.clone();
        cfg.minerals[1].crystal_size = 0.0;
        let e = build_grains(&c, &r, &reg, &cfg, &mut rng).unwrap_err();
        assert!(e.to_string().contains("feldspar") && e.to_string().contains("crystal_size"));
        let mut cfg = good.clone();
        cfg.minerals[0].crystal_size = -MM;
        assert!(matches!(
            build_grains(&c, &r, &reg, &cfg, &mut rng),
            Err(GrainError::NonPositiveCrystalSize { .. })
        ));
        let mut bad_r = r.clone();
        bad_r[17] = 0.0;
        assert_eq!(
            build_grains(&c, &bad_r, &reg, &good, &mut rng),
            Err(GrainError::NonPositiveRadius {
                index: 17,
                radius: 0.0
            })
        );
        bad_r[17] = -1e-3;
        assert!(build_grains(&c, &bad_r, &reg, &good, &mut rng).is_err());

        // Empty input, mismatched input, bad centres.
        assert_eq!(
            build_grains(&[], &[], &reg, &good, &mut rng),
            Err(GrainError::NoParticles)
        );
        assert_eq!(
            build_grains(&c, &r[1..], &reg, &good, &mut rng),
            Err(GrainError::LengthMismatch {
                centres: 200,
                radii: 199
            })
        );
        let mut bad_c = c.clone();
        bad_c[3].y = f64::NAN;
        assert_eq!(
            build_grains(&bad_c, &r, &reg, &good, &mut rng),
            Err(GrainError::NonFiniteCentre { index: 3 })
        );
        let mut cfg = good.clone();
        cfg.minerals.clear();
        assert_eq!(
            build_grains(&c, &r, &reg, &cfg, &mut rng),
            Err(GrainError::NoMinerals)
        );
        let mut cfg = good.clone();
        cfg.fraction_goal = -0.1;
        assert!(matches!(
            build_grains(&c, &r, &reg, &cfg, &mut rng),
            Err(GrainError::InvalidTolerance { .. })
        ));

        // Unreachable fractions: one grain cannot carry four minerals.
        let cfg = GrainConfig::new(mudstone(), GrainSizing::GrainCount(1));
        let e = build_grains(&c, &r, &reg, &cfg, &mut rng).unwrap_err();
        assert!(matches!(e, GrainError::FractionsNotReached { .. }), "{e}");
    }

    #[test]
    fn serde_round_trip_types_exist() {
        fn assert_serde<T: Serialize + for<'de> Deserialize<'de>>() {}
        assert_serde::<GrainStructure>();
        assert_serde::<GrainConfig>();
        assert_serde::<BoundaryPlane>();
    }
}
