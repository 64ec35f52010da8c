//! Grains from a voxel grain map (a raster tessellation, for example a Neper `.tesr` file
//! made from a segmented micro-CT or EBSD image): every voxel holds the cell it belongs to,
//! or none (void).
//!
//! * A particle takes the cell of the voxel that holds its centre. A centre in a void voxel
//!   or outside the map takes the cell of the nearest non-void voxel if that voxel is within
//!   the particle's radius (distance from the centre to the voxel's box; ties: the lower
//!   voxel index), as for polyhedral cells; farther ones are an error.
//! * The boundary between two cells is the set of voxel faces where they touch. Its normal
//!   (from the lower cell index to the higher) is the sum of those faces' area vectors,
//!   normalised: for a staircase that approximates a plane this is that plane's normal
//!   (the area vectors of any surface with the same rim sum to the same vector). The sums
//!   are exact integer face counts per axis, so they do not depend on the visiting order.
//! * A cell's seed is its voxel centroid, its volume the voxel count times the voxel
//!   volume, its box the box of its voxels.
//!
//! Lengths in m, volumes in m³. Voxel (i, j, k) spans `origin + (i, j, k) ∘ voxel` to
//! `origin + (i + 1, j + 1, k + 1) ∘ voxel`; the linear index is `i + nx (j + ny k)`.

use std::collections::BTreeMap;

use glam::DVec3;

use super::GrainError;
use super::imported::{ImportedCell, ImportedCells};
pub use super::voxels::VoxelMap;

impl ImportedCells {
    /// Cells from a voxel map: `ids[c]` and `groups[c]` are cell c's id and group in the
    /// source file (`map.cells` holds c + 1). A cell without voxels gets no particles.
    /// Errors if a voxel names a cell beyond `ids`, the map's size does not match its
    /// dimensions, or a voxel edge is not a positive length.
    pub fn from_voxels(
        source: String,
        map: VoxelMap,
        ids: Vec<u32>,
        groups: Option<Vec<u32>>,
    ) -> Result<Self, GrainError> {
        let invalid = |reason: String| GrainError::InvalidCell { id: 0, reason };
        let n = ids.len();
        let [nx, ny, nz] = map.dims;
        let expected = nx.checked_mul(ny).and_then(|v| v.checked_mul(nz));
        if map.dims.contains(&0) || expected != Some(map.cells.len()) {
            return Err(invalid(format!(
                "a voxel map of {nx} × {ny} × {nz} voxels has {} values",
                map.cells.len()
            )));
        }
        if !(map.voxel.min_element() > 0.0 && map.voxel.is_finite() && map.origin.is_finite()) {
            return Err(invalid(format!(
                "voxel size {:?} m and origin {:?} m: expected finite values, sizes > 0",
                map.voxel.to_array(),
                map.origin.to_array()
            )));
        }
        if let Some(g) = &groups
            && g.len() != n
        {
            return Err(invalid(format!("{} groups for {n} cells", g.len())));
        }
        let mut count = vec![0u64; n];
        let mut sum = vec![[0u64; 3]; n];
        let mut lo = vec![[usize::MAX; 3]; n];
        let mut hi = vec![[0usize; 3]; n];
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let c = map.cells[map.index(i, j, k)];
                    if c == 0 {
                        continue;
                    }
                    let c = c as usize - 1;
                    if c >= n {
                        return Err(invalid(format!(
                            "voxel ({}, {}, {}) names cell {} of {n}",
                            i + 1,
                            j + 1,
                            k + 1,
                            c + 1
                        )));
                    }
                    count[c] += 1;
                    let ijk = [i, j, k];
                    for a in 0..3 {
                        sum[c][a] += ijk[a] as u64;
                        lo[c][a] = lo[c][a].min(ijk[a]);
                        hi[c][a] = hi[c][a].max(ijk[a]);
                    }
                }
            }
        }
        let voxel_volume = map.voxel.x * map.voxel.y * map.voxel.z;
        let corner = |v: [usize; 3], plus: f64| {
            map.origin
                + DVec3::new(v[0] as f64 + plus, v[1] as f64 + plus, v[2] as f64 + plus) * map.voxel
        };
        let cells = (0..n)
            .map(|c| {
                let (seed, min, max) = if count[c] == 0 {
                    // no voxels: neutral in every box, never assigned a particle
                    (
                        map.origin,
                        DVec3::splat(f64::INFINITY),
                        DVec3::splat(f64::NEG_INFINITY),
                    )
                } else {
                    let m = count[c] as f64;
                    let centroid = DVec3::new(
                        sum[c][0] as f64 / m + 0.5,
                        sum[c][1] as f64 / m + 0.5,
                        sum[c][2] as f64 / m + 0.5,
                    );
                    (
                        map.origin + centroid * map.voxel,
                        corner(lo[c], 0.0),
                        corner(hi[c], 1.0),
                    )
                };
                ImportedCell {
                    id: ids[c],
                    seed,
                    group: groups.as_ref().map(|g| g[c]),
                    planes: Vec::new(),
                    min,
                    max,
                    volume: count[c] as f64 * voxel_volume,
                }
            })
            .collect();
        Ok(Self {
            source,
            cells,
            voxels: Some(map),
        })
    }
}

impl VoxelMap {
    /// The cell index (not plus one) of the non-void voxel nearest to `x` within `r` (m),
    /// with its distance, if any. Distance: from `x` to the voxel's box; ties: the lower
    /// linear index. The search visits shells of voxels around the voxel nearest to `x`
    /// (Chebyshev index distance s = 0, 1, …) and stops once a shell cannot be nearer than
    /// the best voxel found or than `r`: every voxel of shell s is at least (s − 1) times the
    /// smallest voxel edge away.
    fn nearest_within(&self, x: DVec3, r: f64) -> Option<(u32, f64)> {
        if !(x.is_finite() && r.is_finite() && r >= 0.0) {
            return None;
        }
        let f = (x - self.origin) / self.voxel;
        let centre: [i64; 3] =
            std::array::from_fn(|a| f[a].floor().clamp(0.0, self.dims[a] as f64 - 1.0) as i64);
        let dims = self.dims.map(|d| d as i64);
        let edge = self.voxel.min_element();
        let max_shell = dims.iter().copied().max().unwrap_or(1);
        let mut best: Option<(f64, usize, u32)> = None;
        let visit = |i: i64, j: i64, k: i64, best: &mut Option<(f64, usize, u32)>| {
            if i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2] {
                return;
            }
            let v = self.index(i as usize, j as usize, k as usize);
            let c = self.cells[v];
            if c == 0 {
                return;
            }
            let lower = self.origin + DVec3::new(i as f64, j as f64, k as f64) * self.voxel;
            let d = (x - x.clamp(lower, lower + self.voxel)).length();
            if d <= r && best.is_none_or(|(bd, bv, _)| (d, v) < (bd, bv)) {
                *best = Some((d, v, c - 1));
            }
        };
        for s in 0..=max_shell {
            let floor = (s - 1).max(0) as f64 * edge;
            if floor > r || best.is_some_and(|(bd, _, _)| floor > bd) {
                break;
            }
            let [ci, cj, ck] = centre;
            for k in ck - s..=ck + s {
                for j in cj - s..=cj + s {
                    if (k - ck).abs() == s || (j - cj).abs() == s {
                        for i in ci - s..=ci + s {
                            visit(i, j, k, &mut best);
                        }
                    } else {
                        visit(ci - s, j, k, &mut best);
                        if s > 0 {
                            visit(ci + s, j, k, &mut best);
                        }
                    }
                }
            }
        }
        best.map(|(d, _, c)| (c, d))
    }

    /// The cell index of every particle centre (see the module documentation). Centres
    /// farther than their radius from every non-void voxel are counted as outside; the
    /// result is `Err((count, first index))` then.
    pub(crate) fn assign(
        &self,
        centres: &[DVec3],
        radii: &[f64],
    ) -> Result<Vec<u32>, (usize, usize)> {
        super::imported::assign_each(centres, radii, |x, r| {
            self.voxel_of(x)
                .map(|[i, j, k]| self.cells[self.index(i, j, k)])
                .filter(|&c| c != 0)
                .map(|c| c - 1)
                .or_else(|| self.nearest_within(x, r).map(|(c, _)| c))
        })
    }

    /// Every pair of cells that touch across voxel faces: (a, b, unit normal from a to b)
    /// with a < b, sorted by (a, b). A pair whose net face area is less than half its gross
    /// face area (a curved or wrapped boundary, whose net direction says little, or an
    /// enclosed cell, whose net is zero) is left out, so its joints take the seed-to-seed
    /// direction.
    pub(crate) fn shared_faces(&self) -> Vec<(u32, u32, DVec3)> {
        let [nx, ny, nz] = self.dims;
        // per pair: net face count per axis, oriented from the lower cell to the higher,
        // and gross count per axis; consecutive faces often belong to the same pair, so the
        // current pair's counts are kept aside until another pair comes
        type Counts = ([i64; 3], [i64; 3]);
        fn add(all: &mut BTreeMap<(u32, u32), Counts>, pair: Option<((u32, u32), Counts)>) {
            if let Some((k, c)) = pair {
                let e = all.entry(k).or_insert(([0; 3], [0; 3]));
                for ax in 0..3 {
                    e.0[ax] += c.0[ax];
                    e.1[ax] += c.1[ax];
                }
            }
        }
        let mut all: BTreeMap<(u32, u32), Counts> = BTreeMap::new();
        let mut current: Option<((u32, u32), Counts)> = None;
        let mut touch = |a: u32, b: u32, axis: usize| {
            if a == 0 || b == 0 || a == b {
                return;
            }
            // a is on the lower side of the face along `axis`
            let (key, sign) = if a < b {
                ((a - 1, b - 1), 1)
            } else {
                ((b - 1, a - 1), -1)
            };
            if current.as_ref().is_none_or(|(k, _)| *k != key) {
                add(&mut all, current.take());
                current = Some((key, ([0; 3], [0; 3])));
            }
            if let Some((_, c)) = current.as_mut() {
                c.0[axis] += sign;
                c.1[axis] += 1;
            }
        };
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let c = self.cells[self.index(i, j, k)];
                    if i + 1 < nx {
                        touch(c, self.cells[self.index(i + 1, j, k)], 0);
                    }
                    if j + 1 < ny {
                        touch(c, self.cells[self.index(i, j + 1, k)], 1);
                    }
                    if k + 1 < nz {
                        touch(c, self.cells[self.index(i, j, k + 1)], 2);
                    }
                }
            }
        }
        add(&mut all, current.take());
        let v = self.voxel;
        let area = DVec3::new(v.y * v.z, v.x * v.z, v.x * v.y);
        let vector = |n: [i64; 3]| DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64) * area;
        all.into_iter()
            .filter_map(|((a, b), (net, gross))| {
                let (s, g) = (vector(net), vector(gross));
                // gross area: the faces are axis-aligned, so their areas add per axis
                let gross_area = g.x + g.y + g.z;
                (s.length() >= 0.5 * gross_area && s != DVec3::ZERO).then(|| (a, b, s.normalize()))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An nx × ny × nz map of 1 mm voxels at the origin with cell indices from `f(i, j, k)`
    /// (0 = void).
    fn map(dims: [usize; 3], f: impl Fn(usize, usize, usize) -> u32) -> VoxelMap {
        let mut cells = Vec::new();
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    cells.push(f(i, j, k));
                }
            }
        }
        VoxelMap {
            origin: DVec3::ZERO,
            voxel: DVec3::splat(1e-3),
            dims,
            cells,
        }
    }

    fn cells(m: VoxelMap, n: u32) -> ImportedCells {
        ImportedCells::from_voxels("t.tesr".into(), m, (1..=n).collect(), None).unwrap()
    }

    #[test]
    fn voxel_cells_have_their_centroid_box_and_volume() {
        // cell 1: x < 1 mm, cell 2: x ≥ 1 mm, of a 3 × 2 × 2 mm block; cell 3 empty
        let t = cells(map([3, 2, 2], |i, _, _| if i < 1 { 1 } else { 2 }), 3);
        let a = &t.cells[0];
        assert!((a.seed - DVec3::new(0.5e-3, 1e-3, 1e-3)).length() < 1e-15);
        assert!((a.volume - 4e-9).abs() < 1e-21);
        assert_eq!(a.min, DVec3::ZERO);
        assert!((a.max - DVec3::new(1e-3, 2e-3, 2e-3)).length() < 1e-15);
        let b = &t.cells[1];
        assert!((b.seed - DVec3::new(2e-3, 1e-3, 1e-3)).length() < 1e-15);
        assert!((b.volume - 8e-9).abs() < 1e-21);
        assert_eq!(t.cells[2].volume, 0.0);
        let (lo, hi) = t.bounds();
        assert_eq!(lo, DVec3::ZERO);
        assert!((hi - DVec3::new(3e-3, 2e-3, 2e-3)).length() < 1e-15);
    }

    #[test]
    fn a_staircase_boundary_has_the_normal_of_its_plane() {
        // cells split by the plane x + y = 10 (voxel centres): a staircase of x and y faces
        let t = cells(
            map([10, 10, 3], |i, j, _| if i + j < 10 { 1 } else { 2 }),
            2,
        );
        let faces = t.shared_faces();
        assert_eq!(faces.len(), 1);
        let (a, b, n) = faces[0];
        assert_eq!((a, b), (0, 1));
        let expect = DVec3::new(1.0, 1.0, 0.0).normalize();
        assert!((n - expect).length() < 1e-12, "{n}");
        assert!((t.shared_face_normal(1, 0).unwrap() + expect).length() < 1e-12);
    }

    #[test]
    fn anisotropic_voxels_weight_faces_by_their_area() {
        // the same staircase with voxels twice as long in x: the plane x/2 + y = 10 mm
        // has the normal (1/2, 1, 0), normalised
        let mut m = map([10, 10, 1], |i, j, _| if i + j < 10 { 1 } else { 2 });
        m.voxel = DVec3::new(2e-3, 1e-3, 1e-3);
        let t = cells(m, 2);
        let n = t.shared_faces()[0].2;
        let expect = DVec3::new(0.5, 1.0, 0.0).normalize();
        assert!((n - expect).length() < 1e-12, "{n}");
    }

    #[test]
    fn particles_take_the_voxel_cell_or_the_nearest_within_their_radius() {
        // 4 × 1 × 1 mm: cells 1, void, 2, 2
        let m = map([4, 1, 1], |i, _, _| [1, 0, 2, 2][i]);
        let t = cells(m, 2);
        let x = |v: f64| DVec3::new(v * 1e-3, 0.5e-3, 0.5e-3);
        let centres = [x(0.5), x(2.5), x(1.2), x(1.9), x(-0.3), x(4.2)];
        let radii = [1e-4, 1e-4, 0.3e-3, 0.3e-3, 0.4e-3, 0.3e-3];
        // 1.2 mm is 0.2 mm from cell 1's voxel and 0.8 mm from cell 2's
        assert_eq!(
            crate::grains::imported::assign_to_cells(&centres, &radii, &t).unwrap(),
            vec![0, 1, 0, 1, 0, 1]
        );
        // a centre in the void farther than its radius from every cell is an error
        let far = [x(1.5)];
        match crate::grains::imported::assign_to_cells(&far, &[0.4e-3], &t) {
            Err(GrainError::OutsideTessellation {
                count: 1, first: 0, ..
            }) => {}
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn an_enclosed_cell_gets_no_face_normal() {
        // cell 2 is one voxel inside cell 1: its six faces cancel
        let t = cells(
            map(
                [3, 3, 3],
                |i, j, k| if (i, j, k) == (1, 1, 1) { 2 } else { 1 },
            ),
            2,
        );
        assert!(t.shared_faces().is_empty());
        // a cell on a corner (three faces, all outward along +x, +y, +z) keeps its normal
        let t = cells(
            map(
                [3, 3, 3],
                |i, j, k| if (i, j, k) == (0, 0, 0) { 1 } else { 2 },
            ),
            2,
        );
        let n = t.shared_faces()[0].2;
        assert!((n - DVec3::ONE.normalize()).length() < 1e-12, "{n}");
    }

    #[test]
    fn the_shell_search_finds_the_nearest_voxel_as_a_full_scan_does() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let dims = [12, 10, 8];
        let mut m = map(dims, |_, _, _| 0);
        m.voxel = DVec3::new(1e-3, 0.7e-3, 1.3e-3);
        m.origin = DVec3::new(-2e-3, 1e-3, 0.5e-3);
        for c in &mut m.cells {
            // mostly void, three cells
            *c = if rng.random::<f64>() < 0.8 {
                0
            } else {
                rng.random_range(1..=3)
            };
        }
        let lo = m.origin - DVec3::splat(3e-3);
        let span = DVec3::new(12e-3, 7e-3, 10.4e-3) + DVec3::splat(6e-3);
        for _ in 0..3000 {
            let x = lo + DVec3::new(rng.random(), rng.random(), rng.random()) * span;
            let r = rng.random::<f64>() * 4e-3;
            // the full scan, ties to the lower linear index
            let mut full: Option<(f64, usize, u32)> = None;
            for k in 0..dims[2] {
                for j in 0..dims[1] {
                    for i in 0..dims[0] {
                        let v = m.index(i, j, k);
                        if m.cells[v] == 0 {
                            continue;
                        }
                        let lower = m.origin + DVec3::new(i as f64, j as f64, k as f64) * m.voxel;
                        let d = (x - x.clamp(lower, lower + m.voxel)).length();
                        if d <= r && full.is_none_or(|(bd, bv, _)| (d, v) < (bd, bv)) {
                            full = Some((d, v, m.cells[v] - 1));
                        }
                    }
                }
            }
            assert_eq!(
                m.nearest_within(x, r),
                full.map(|(d, _, c)| (c, d)),
                "x = {x}, r = {r}"
            );
        }
    }

    #[test]
    fn a_voxel_naming_a_missing_cell_is_an_error() {
        let m = map([2, 1, 1], |i, _, _| i as u32 + 1);
        let e = ImportedCells::from_voxels("t.tesr".into(), m, vec![7], None).unwrap_err();
        assert!(e.to_string().contains("names cell 2 of 1"), "{e}");
        let mut m = map([2, 1, 1], |_, _, _| 1);
        m.cells.pop();
        let e = ImportedCells::from_voxels("t.tesr".into(), m, vec![7], None).unwrap_err();
        assert!(e.to_string().contains("has 1 values"), "{e}");
    }
}
