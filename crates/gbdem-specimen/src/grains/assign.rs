//! Exact, fast assignment of points to the seed with the smallest power distance.
//!
//! This file exists because the grain label of every particle, and hence every
//! contact's bond type, comes from this query, run for ~10⁵ particles against
//! up to ~10⁵ seeds. The seeds are binned in a uniform grid. Each query
//! searches Chebyshev shells of cells outward from the point's cell and stops
//! once no unvisited seed can win: every seed beyond shell r is at least D away
//! (D = the distance from the point to the outside of the shell's cube), so its
//! power distance is at least D² − w_max. The search stops when
//! D² − w_max > best, with a small safety margin for rounding. The result is
//! therefore identical to a brute-force scan, including its tie rule: among
//! seeds with equal power distance the **lowest seed index** wins.
//!
//! Queries run in parallel with rayon. Each writes only its own output slot, so
//! the result does not depend on the thread count.

use glam::DVec3;
use rayon::prelude::*;

use super::{GrainError, Seed};

/// Power distance |x − s|² − w of point `x` from a seed at `position` with
/// weight `weight`, m². The grid search and the brute-force scan both use
/// exactly this expression.
#[inline]
pub fn power_distance(x: DVec3, position: DVec3, weight: f64) -> f64 {
    (x - position).length_squared() - weight
}

fn validate(points: &[DVec3], seeds: &[Seed]) -> Result<(), GrainError> {
    if seeds.is_empty() {
        return Err(GrainError::NoSeeds);
    }
    if seeds.len() > u32::MAX as usize {
        return Err(GrainError::TooManySeeds {
            count: seeds.len(),
            limit: u32::MAX as usize,
        });
    }
    if let Some(index) = seeds
        .iter()
        .position(|s| !(s.position.is_finite() && s.weight.is_finite()))
    {
        return Err(GrainError::NonFiniteSeed { index });
    }
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(GrainError::NonFiniteCentre { index });
    }
    Ok(())
}

/// Index of the seed with the smallest power distance from each point
/// (ties: lowest seed index), by a direct scan over all seeds. It costs
/// O(points × seeds) and serves as the reference for [`assign_particles`].
pub fn assign_particles_brute_force(
    points: &[DVec3],
    seeds: &[Seed],
) -> Result<Vec<u32>, GrainError> {
    validate(points, seeds)?;
    Ok(points
        .par_iter()
        .with_min_len(64)
        .map(|&x| {
            let mut best = f64::INFINITY;
            let mut best_idx = 0u32;
            for (i, s) in seeds.iter().enumerate() {
                let p = power_distance(x, s.position, s.weight);
                if p < best {
                    best = p;
                    best_idx = i as u32;
                }
            }
            best_idx
        })
        .collect())
}

/// Index of the seed with the smallest power distance |x − s|² − w from each
/// point `x` (m). Ties go to the lowest seed index. The result is exactly the
/// same as [`assign_particles_brute_force`], but the search uses a grid over the
/// seeds and runs in parallel over points. Points may lie outside the seeds'
/// bounding box.
pub fn assign_particles(points: &[DVec3], seeds: &[Seed]) -> Result<Vec<u32>, GrainError> {
    validate(points, seeds)?;
    let grid = SeedGrid::new(seeds);
    Ok(points
        .par_iter()
        .with_min_len(256)
        .map(|&x| grid.nearest(x))
        .collect())
}

#[derive(Clone, Copy)]
struct Entry {
    position: DVec3,
    weight: f64,
    index: u32,
}

/// Uniform grid of seeds in compressed-row form: the seeds of cell `c` are
/// `entries[cell_start[c]..cell_start[c + 1]]`, in ascending seed index.
struct SeedGrid {
    origin: DVec3,
    h: f64,
    dims: [usize; 3],
    cell_start: Vec<u32>,
    entries: Vec<Entry>,
    /// Largest seed weight, rounded upward by a relative margin, m².
    w_max_up: f64,
    /// Absolute slack subtracted from every cell-gap distance, m. It covers
    /// rounding in the binning of seeds and in the cell-boundary coordinates.
    slack: f64,
}

/// Average number of seeds per cell aimed at.
const SEEDS_PER_CELL: f64 = 2.0;

impl SeedGrid {
    fn new(seeds: &[Seed]) -> Self {
        let mut lo = seeds[0].position;
        let mut hi = seeds[0].position;
        let mut w_max = f64::NEG_INFINITY;
        for s in seeds {
            lo = lo.min(s.position);
            hi = hi.max(s.position);
            w_max = w_max.max(s.weight);
        }
        let ext = hi - lo;
        let max_ext = ext.max_element();
        let floor = if max_ext > 0.0 { max_ext * 1e-6 } else { 1.0 };
        let e = ext.max(DVec3::splat(floor));
        let n = seeds.len() as f64;
        let target_cells = (n / SEEDS_PER_CELL).max(1.0);
        let mut h = (e.x * e.y * e.z / target_cells).cbrt();
        let max_cells = 8.0 * n + 64.0;
        let mut dims;
        loop {
            dims = [
                ((e.x / h).ceil().max(1.0)) as usize,
                ((e.y / h).ceil().max(1.0)) as usize,
                ((e.z / h).ceil().max(1.0)) as usize,
            ];
            if (dims[0] as f64) * (dims[1] as f64) * (dims[2] as f64) <= max_cells {
                break;
            }
            h *= 1.25;
        }
        let coord_scale = lo.abs().max(hi.abs()).max_element() + max_ext;
        let slack = 1e-9 * h + 16.0 * f64::EPSILON * coord_scale;

        let mut grid = Self {
            origin: lo,
            h,
            dims,
            cell_start: Vec::new(),
            entries: Vec::new(),
            w_max_up: w_max + w_max.abs() * 1e-12,
            slack,
        };
        let n_cells = dims[0] * dims[1] * dims[2];
        let cell_of_seed: Vec<usize> = seeds
            .iter()
            .map(|s| grid.flat(grid.cell_of(s.position)))
            .collect();
        // Counting sort by cell; stable, so each cell keeps ascending seed index.
        let mut start = vec![0u32; n_cells + 1];
        for &c in &cell_of_seed {
            start[c + 1] += 1;
        }
        for c in 0..n_cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let placeholder = Entry {
            position: DVec3::ZERO,
            weight: 0.0,
            index: 0,
        };
        let mut entries = vec![placeholder; seeds.len()];
        for (i, (s, &c)) in seeds.iter().zip(&cell_of_seed).enumerate() {
            entries[fill[c] as usize] = Entry {
                position: s.position,
                weight: s.weight,
                index: i as u32,
            };
            fill[c] += 1;
        }
        grid.cell_start = start;
        grid.entries = entries;
        grid
    }

    /// Cell coordinates of `x`, clamped into the grid.
    fn cell_of(&self, x: DVec3) -> [usize; 3] {
        let rel = (x - self.origin) / self.h;
        let f = |v: f64, d: usize| v.floor().clamp(0.0, (d - 1) as f64) as usize;
        [
            f(rel.x, self.dims[0]),
            f(rel.y, self.dims[1]),
            f(rel.z, self.dims[2]),
        ]
    }

    fn flat(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    #[inline]
    fn scan_cell(&self, cell: usize, x: DVec3, best: &mut (f64, u32)) {
        let a = self.cell_start[cell] as usize;
        let b = self.cell_start[cell + 1] as usize;
        for e in &self.entries[a..b] {
            let p = power_distance(x, e.position, e.weight);
            if p < best.0 || (p == best.0 && e.index < best.1) {
                *best = (p, e.index);
            }
        }
    }

    /// Scans a run of cells `x0..=x1` in row (y, z).
    #[inline]
    fn scan_row(&self, x0: usize, x1: usize, y: usize, z: usize, x: DVec3, best: &mut (f64, u32)) {
        let base = (z * self.dims[1] + y) * self.dims[0];
        for cx in x0..=x1 {
            self.scan_cell(base + cx, x, best);
        }
    }

    /// Scans all cells at Chebyshev distance exactly `r` from `c`.
    fn scan_shell(&self, c: [usize; 3], r: usize, x: DVec3, best: &mut (f64, u32)) {
        let [dx, dy, dz] = self.dims;
        let x0 = c[0].saturating_sub(r);
        let x1 = (c[0] + r).min(dx - 1);
        let y0 = c[1].saturating_sub(r);
        let y1 = (c[1] + r).min(dy - 1);
        let z0 = c[2].saturating_sub(r);
        let z1 = (c[2] + r).min(dz - 1);
        for z in z0..=z1 {
            let z_face = z.abs_diff(c[2]) == r;
            for y in y0..=y1 {
                if z_face || y.abs_diff(c[1]) == r {
                    self.scan_row(x0, x1, y, z, x, best);
                } else {
                    if c[0] >= r {
                        self.scan_row(c[0] - r, c[0] - r, y, z, x, best);
                    }
                    if c[0] + r < dx && r > 0 {
                        self.scan_row(c[0] + r, c[0] + r, y, z, x, best);
                    }
                }
            }
        }
    }

    /// Lower bound (m) on the distance from `x` to any seed in a cell at
    /// Chebyshev distance > `r` from `c`. It is infinite if there is no such cell.
    fn outside_distance(&self, c: [usize; 3], r: usize, x: DVec3) -> f64 {
        let mut d = f64::INFINITY;
        for a in 0..3 {
            if c[a] + r + 1 < self.dims[a] {
                let wall = self.origin[a] + (c[a] + r + 1) as f64 * self.h;
                d = d.min((wall - x[a] - self.slack).max(0.0));
            }
            if c[a] > r {
                let wall = self.origin[a] + (c[a] - r) as f64 * self.h;
                d = d.min((x[a] - wall - self.slack).max(0.0));
            }
        }
        d
    }

    fn nearest(&self, x: DVec3) -> u32 {
        let c = self.cell_of(x);
        let mut best = (f64::INFINITY, u32::MAX);
        let mut r = 0usize;
        loop {
            self.scan_shell(c, r, x, &mut best);
            let d = self.outside_distance(c, r, x);
            if d == f64::INFINITY {
                break;
            }
            if best.1 != u32::MAX {
                let bound = d * d * (1.0 - 1e-12) - self.w_max_up;
                if bound > best.0 + best.0.abs() * 1e-12 {
                    break;
                }
            }
            r += 1;
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn unit(rng: &mut ChaCha8Rng) -> f64 {
        (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_points(rng: &mut ChaCha8Rng, n: usize, lo: DVec3, hi: DVec3) -> Vec<DVec3> {
        (0..n)
            .map(|_| lo + (hi - lo) * DVec3::new(unit(rng), unit(rng), unit(rng)))
            .collect()
    }

    fn random_seeds(rng: &mut ChaCha8Rng, n: usize, hi: DVec3, w_spread: f64) -> Vec<Seed> {
        random_points(rng, n, DVec3::ZERO, hi)
            .into_iter()
            .map(|position| {
                let weight = w_spread * unit(rng);
                Seed {
                    position,
                    weight,
                    diameter: 2.0 * weight.sqrt(),
                    mineral: 0,
                }
            })
            .collect()
    }

    #[test]
    fn grid_equals_brute_force_on_random_polydisperse_sets() {
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let hi = DVec3::new(0.02, 0.02, 0.04);
        // (seeds, max weight in m²): zero weights; the paper's spread; weights
        // far larger than the seed spacing; a single seed.
        let cases = [
            (300, 0.0),
            (1500, 0.0),
            (1000, (1.448e-3f64).powi(2)),
            (3000, (1.0e-3f64).powi(2)),
            (200, 1e-5),
            (50, 4e-4),
            (1, 1e-6),
        ];
        for (k, &(n_seeds, w)) in cases.iter().enumerate() {
            let seeds = random_seeds(&mut rng, n_seeds, hi, w);
            // Points also slightly outside the box (seeds only inside).
            let pts = random_points(&mut rng, 4000, DVec3::splat(-0.002), hi + 0.002);
            let fast = assign_particles(&pts, &seeds).unwrap();
            let slow = assign_particles_brute_force(&pts, &seeds).unwrap();
            assert_eq!(fast, slow, "case {k}");
        }
    }

    #[test]
    fn ties_go_to_the_lowest_seed_index() {
        // Seeds on a lattice, points on the lattice's midplanes: many exact ties.
        let mut seeds = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                for k in 0..6 {
                    seeds.push(Seed {
                        position: DVec3::new(i as f64, j as f64, k as f64),
                        weight: 0.0,
                        diameter: 1.0,
                        mineral: 0,
                    });
                }
            }
        }
        // Reverse order so that the lowest index is not the first one scanned.
        seeds.reverse();
        let mut pts = Vec::new();
        for i in 0..11 {
            for j in 0..11 {
                for k in 0..11 {
                    pts.push(DVec3::new(i as f64, j as f64, k as f64) * 0.5);
                }
            }
        }
        let fast = assign_particles(&pts, &seeds).unwrap();
        let slow = assign_particles_brute_force(&pts, &seeds).unwrap();
        assert_eq!(fast, slow);
        // The point (0.5, 0, 0) is equidistant from (0,0,0) and (1,0,0). The
        // lower index is (1,0,0) because the list is reversed.
        let p = pts
            .iter()
            .position(|&p| p == DVec3::new(0.5, 0.0, 0.0))
            .unwrap();
        let s = &seeds[fast[p] as usize];
        assert_eq!(s.position, DVec3::new(1.0, 0.0, 0.0));
    }

    #[test]
    fn clustered_and_degenerate_seed_sets() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        // All seeds on a plane, and coincident seeds.
        let mut seeds = random_seeds(&mut rng, 400, DVec3::new(1.0, 1.0, 0.0), 0.01);
        seeds.push(seeds[3]);
        seeds.push(seeds[10]);
        let pts = random_points(&mut rng, 3000, DVec3::splat(-0.5), DVec3::splat(1.5));
        assert_eq!(
            assign_particles(&pts, &seeds).unwrap(),
            assign_particles_brute_force(&pts, &seeds).unwrap()
        );
        // All seeds at one point.
        let one = vec![seeds[0]; 5];
        let a = assign_particles(&pts, &one).unwrap();
        assert!(a.iter().all(|&i| i == 0));
    }

    #[test]
    fn errors() {
        assert_eq!(
            assign_particles(&[DVec3::ZERO], &[]),
            Err(GrainError::NoSeeds)
        );
        let s = Seed {
            position: DVec3::ZERO,
            weight: f64::NAN,
            diameter: 1.0,
            mineral: 0,
        };
        assert_eq!(
            assign_particles(&[DVec3::ZERO], &[s]),
            Err(GrainError::NonFiniteSeed { index: 0 })
        );
        let s = Seed { weight: 0.0, ..s };
        assert_eq!(
            assign_particles(&[DVec3::ZERO, DVec3::splat(f64::INFINITY)], &[s]),
            Err(GrainError::NonFiniteCentre { index: 1 })
        );
        assert_eq!(assign_particles(&[], &[s]), Ok(vec![]));
    }
}
