//! Statistics of a grain structure: counts, achieved fractions and grain sizes per mineral.
//!
//! This file exists so that the specimen summary (`grains`,
//! `grains_per_mineral`, `mineral_fractions`) and the checks against the
//! paper's crystal sizes come from one place. All sums run sequentially in grain
//! or particle order, so the figures are bitwise reproducible.

use serde::{Deserialize, Serialize};

use super::MineralSpec;

/// Statistics of one mineral.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MineralStats {
    /// Mineral name.
    pub name: String,
    /// Target volume fraction, normalised so that the targets sum to 1.
    pub target_fraction: f64,
    /// Volume fraction by particle volume before relabelling, i.e. with every
    /// grain carrying its seed's mineral.
    pub initial_fraction: f64,
    /// Achieved volume fraction by particle volume: Σ 4/3 π r³ over the particles
    /// in this mineral's grains, divided by the total.
    pub achieved_fraction: f64,
    /// Number of grains of this mineral.
    pub grain_count: usize,
    /// Number of particles in this mineral's grains.
    pub particle_count: usize,
    /// Summed particle volume of this mineral, m³.
    pub volume: f64,
    /// Mean equivalent grain diameter, m. A grain's equivalent diameter is
    /// (6 V/π)^(1/3), where V is the summed particle volume of the grain. The
    /// value is 0 if the mineral has no grains.
    pub mean_equivalent_diameter: f64,
    /// Smallest equivalent grain diameter, m (0 if the mineral has no grains).
    pub min_equivalent_diameter: f64,
    /// Largest equivalent grain diameter, m (0 if the mineral has no grains).
    pub max_equivalent_diameter: f64,
}

/// Statistics of the whole grain structure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GrainStats {
    /// Number of grains, i.e. seeds that received at least one particle.
    pub grain_count: usize,
    /// Number of seeds generated, including those dropped.
    pub seeds_generated: usize,
    /// Number of seeds dropped because no particle centre fell in their cell.
    pub empty_seeds_dropped: usize,
    /// Number of grains whose final mineral differs from their seed's mineral.
    pub relabelled_grains: usize,
    /// Particles per grain, averaged over grains.
    pub mean_particles_per_grain: f64,
    /// Total particle volume, m³.
    pub total_particle_volume: f64,
    /// Mean equivalent grain diameter over all grains, m.
    pub mean_equivalent_diameter: f64,
    /// Per-mineral statistics, in config order.
    pub minerals: Vec<MineralStats>,
}

impl GrainStats {
    /// Largest |achieved − target| volume fraction over the minerals.
    pub fn max_fraction_error(&self) -> f64 {
        self.minerals
            .iter()
            .map(|m| (m.achieved_fraction - m.target_fraction).abs())
            .fold(0.0, f64::max)
    }

    /// Grain count per mineral, in config order.
    pub fn grains_per_mineral(&self) -> Vec<usize> {
        self.minerals.iter().map(|m| m.grain_count).collect()
    }

    /// Achieved volume fraction per mineral, in config order.
    pub fn achieved_fractions(&self) -> Vec<f64> {
        self.minerals.iter().map(|m| m.achieved_fraction).collect()
    }
}

pub(crate) struct StatsInput<'a> {
    pub names: &'a [MineralSpec],
    pub targets: &'a [f64],
    pub particle_grain: &'a [u32],
    pub grain_volume: &'a [f64],
    pub initial_mineral: &'a [u8],
    pub grain_mineral: &'a [u8],
    pub seeds_generated: usize,
}

fn equivalent_diameter(volume: f64) -> f64 {
    (6.0 * volume / std::f64::consts::PI).cbrt()
}

pub(crate) fn compute(input: &StatsInput<'_>) -> GrainStats {
    let n_min = input.names.len();
    let n_grains = input.grain_volume.len();
    let total: f64 = input.grain_volume.iter().sum();

    let mut particles_in_grain = vec![0usize; n_grains];
    for &g in input.particle_grain {
        particles_in_grain[g as usize] += 1;
    }

    let mut initial = vec![0.0f64; n_min];
    for (&v, &m) in input.grain_volume.iter().zip(input.initial_mineral) {
        initial[m as usize] += v;
    }

    let mut volume = vec![0.0f64; n_min];
    let mut grains = vec![0usize; n_min];
    let mut particles = vec![0usize; n_min];
    let mut d_sum = vec![0.0f64; n_min];
    let mut d_min = vec![f64::INFINITY; n_min];
    let mut d_max = vec![0.0f64; n_min];
    let mut d_all = 0.0;
    let per_grain = input
        .grain_mineral
        .iter()
        .zip(input.grain_volume)
        .zip(&particles_in_grain);
    for ((&m, &v), &k) in per_grain {
        let m = m as usize;
        let d = equivalent_diameter(v);
        volume[m] += v;
        grains[m] += 1;
        particles[m] += k;
        d_sum[m] += d;
        d_min[m] = d_min[m].min(d);
        d_max[m] = d_max[m].max(d);
        d_all += d;
    }

    let frac = |v: f64| if total > 0.0 { v / total } else { 0.0 };
    let minerals = (0..n_min)
        .map(|m| MineralStats {
            name: input.names[m].name.clone(),
            target_fraction: input.targets[m],
            initial_fraction: frac(initial[m]),
            achieved_fraction: frac(volume[m]),
            grain_count: grains[m],
            particle_count: particles[m],
            volume: volume[m],
            mean_equivalent_diameter: if grains[m] > 0 {
                d_sum[m] / grains[m] as f64
            } else {
                0.0
            },
            min_equivalent_diameter: if grains[m] > 0 { d_min[m] } else { 0.0 },
            max_equivalent_diameter: d_max[m],
        })
        .collect();

    let relabelled = input
        .initial_mineral
        .iter()
        .zip(input.grain_mineral)
        .filter(|(a, b)| a != b)
        .count();

    GrainStats {
        grain_count: n_grains,
        seeds_generated: input.seeds_generated,
        empty_seeds_dropped: input.seeds_generated - n_grains,
        relabelled_grains: relabelled,
        mean_particles_per_grain: if n_grains > 0 {
            input.particle_grain.len() as f64 / n_grains as f64
        } else {
            0.0
        },
        total_particle_volume: total,
        mean_equivalent_diameter: if n_grains > 0 {
            d_all / n_grains as f64
        } else {
            0.0
        },
        minerals,
    }
}
