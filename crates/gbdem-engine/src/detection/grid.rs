//! A uniform cell grid built by counting sort (CSR layout: `cell_start` + sorted particle ids).

use crate::math::Vec3;

/// Particles binned into cubic cells.
#[derive(Clone, Debug, Default)]
pub struct CellGrid {
    origin: Vec3,
    inv_cell: f64,
    dims: [usize; 3],
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
}

impl CellGrid {
    /// Bin `pos` into cells of edge at least `min_cell` (m). The grid covers the bounding box
    /// of the points; the edge grows when needed so that the cell count stays below about
    /// 4 × the particle count.
    pub fn build(pos: &[Vec3], min_cell: f64) -> Self {
        if pos.is_empty() {
            return Self::default();
        }
        let (lo, hi) = pos.iter().fold(
            (Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let extent = (hi - lo).max(Vec3::splat(min_cell));
        let mut cell = min_cell.max(1e-300);
        let budget = (4 * pos.len()).max(64) as f64;
        loop {
            let n = (extent / cell).floor() + Vec3::ONE;
            if n.x * n.y * n.z <= budget {
                break;
            }
            cell *= 1.26;
        }
        let dims = [
            ((extent.x / cell).floor() as usize) + 1,
            ((extent.y / cell).floor() as usize) + 1,
            ((extent.z / cell).floor() as usize) + 1,
        ];
        let mut g = Self {
            origin: lo,
            inv_cell: 1.0 / cell,
            dims,
            cell_start: vec![0; dims[0] * dims[1] * dims[2] + 1],
            sorted: vec![0; pos.len()],
        };
        let cells: Vec<u32> = pos.iter().map(|p| g.cell_index(*p) as u32).collect();
        for &c in &cells {
            g.cell_start[c as usize + 1] += 1;
        }
        for k in 1..g.cell_start.len() {
            g.cell_start[k] += g.cell_start[k - 1];
        }
        let mut fill = g.cell_start.clone();
        for (i, &c) in cells.iter().enumerate() {
            let slot = &mut fill[c as usize];
            g.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
        g
    }

    #[inline]
    fn coords(&self, p: Vec3) -> [usize; 3] {
        let q = (p - self.origin) * self.inv_cell;
        [
            (q.x.max(0.0) as usize).min(self.dims[0] - 1),
            (q.y.max(0.0) as usize).min(self.dims[1] - 1),
            (q.z.max(0.0) as usize).min(self.dims[2] - 1),
        ]
    }

    #[inline]
    fn cell_index(&self, p: Vec3) -> usize {
        let c = self.coords(p);
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Call `f` with every particle in the 3 × 3 × 3 block of cells around the cell of `p`.
    #[inline]
    pub fn for_each_near(&self, p: Vec3, mut f: impl FnMut(u32)) {
        if self.sorted.is_empty() {
            return;
        }
        let c = self.coords(p);
        let lo = |k: usize| c[k].saturating_sub(1);
        let hi = |k: usize| (c[k] + 1).min(self.dims[k] - 1);
        for z in lo(2)..=hi(2) {
            for y in lo(1)..=hi(1) {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let a = self.cell_start[row + lo(0)] as usize;
                let b = self.cell_start[row + hi(0) + 1] as usize;
                for &q in &self.sorted[a..b] {
                    f(q);
                }
            }
        }
    }

    /// Particle indices ordered by cell (x fastest), a cache-friendly particle order.
    pub fn cell_order(&self) -> &[u32] {
        &self.sorted
    }
}
