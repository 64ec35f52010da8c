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
use serde::{Deserialize, Serialize};

use super::GrainError;
use super::imported::{ImportedCell, ImportedCells};

/// A voxel grain map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VoxelMap {
    /// Lower corner of voxel (0, 0, 0), m.
    pub origin: DVec3,
    /// Voxel edge lengths along x, y, z, m (each > 0).
    pub voxel: DVec3,
    /// Voxels along x, y, z (each ≥ 1).
    pub dims: [usize; 3],
    /// Per voxel (linear index `i + nx (j + ny k)`): 0 for void, else the cell's index in
    /// [`ImportedCells::cells`] plus one.
    pub cells: Vec<u32>,
}

impl VoxelMap {
    /// Linear index of voxel (i, j, k).
    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Voxel coordinates of the voxel holding `x`, if `x` is inside the map (a point on a
    /// voxel face belongs to the upper voxel).
    fn voxel_of(&self, x: DVec3) -> Option<[usize; 3]> {
        let f = (x - self.origin) / self.voxel;
        let mut out = [0usize; 3];
        for a in 0..3 {
            let v = f[a].floor();
            if !(v >= 0.0 && v < self.dims[a] as f64) {
                return None;
            }
            out[a] = v as usize;
        }
        Some(out)
    }

    /// The cell index (not plus one) of the non-void voxel nearest to `x` within `r` (m),
    /// with its distance, if any. Distance: from `x` to the voxel's box.
    fn nearest_within(&self, x: DVec3, r: f64) -> Option<(u32, f64)> {
        let lo = ((x - r - self.origin) / self.voxel).floor();
        let hi = ((x + r - self.origin) / self.voxel).floor();
        let clamp = |v: f64, n: usize| v.clamp(0.0, n as f64 - 1.0) as usize;
        let range = |a: usize| {
            if hi[a] < 0.0 || lo[a] >= self.dims[a] as f64 {
                None
            } else {
                Some((clamp(lo[a], self.dims[a]), clamp(hi[a], self.dims[a])))
            }
        };
        let ((i0, i1), (j0, j1), (k0, k1)) = (range(0)?, range(1)?, range(2)?);
        let mut best: Option<(u32, f64)> = None;
        for k in k0..=k1 {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let c = self.cells[self.index(i, j, k)];
                    if c == 0 {
                        continue;
                    }
                    let lower = self.origin + DVec3::new(i as f64, j as f64, k as f64) * self.voxel;
                    let upper = lower + self.voxel;
                    let d = (x - x.clamp(lower, upper)).length();
                    // visited in increasing linear index, so a tie keeps the lower one
                    if d <= r && best.is_none_or(|(_, bd)| d < bd) {
                        best = Some((c - 1, d));
                    }
                }
            }
        }
        best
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
    /// with a < b, sorted by (a, b). A pair whose face area vectors cancel (no net
    /// direction) is left out.
    pub(crate) fn shared_faces(&self) -> Vec<(u32, u32, DVec3)> {
        let [nx, ny, nz] = self.dims;
        // net face count per axis of each pair, oriented from the lower cell to the higher
        let mut net: BTreeMap<(u32, u32), [i64; 3]> = BTreeMap::new();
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
            net.entry(key).or_insert([0; 3])[axis] += sign;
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
        let v = self.voxel;
        let area = DVec3::new(v.y * v.z, v.x * v.z, v.x * v.y);
        net.into_iter()
            .filter_map(|((a, b), n)| {
                let s = DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64) * area;
                (s != DVec3::ZERO).then(|| (a, b, s.normalize()))
            })
            .collect()
    }
}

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
