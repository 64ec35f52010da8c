//! The voxel grain map of a raster tessellation (Neper `.tesr`): which cell each voxel
//! belongs to.

use glam::DVec3;
use serde::{Deserialize, Serialize};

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
    /// [`super::imported::ImportedCells::cells`] plus one.
    pub cells: Vec<u32>,
}

impl VoxelMap {
    /// Linear index of voxel (i, j, k).
    pub(super) fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Voxel coordinates of the voxel holding `x`, if `x` is inside the map (a point on a
    /// voxel face belongs to the upper voxel).
    pub(super) fn voxel_of(&self, x: DVec3) -> Option<[usize; 3]> {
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
}
