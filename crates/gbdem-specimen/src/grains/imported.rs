//! Grains from an external tessellation: convex cells (for example a Neper `.tess`
//! file, which `gbdem-config` reads) instead of seeds drawn here, or voxel cells (a raster
//! tessellation, [`super::raster`]), which share everything below but the assignment and
//! the boundary normals.
//!
//! Each particle takes the cell that holds its centre. A cell is the intersection of
//! the half-spaces behind its faces, each face's plane oriented outward (away from the
//! mean of the cell's vertices), so the test needs no seeds and no weights and also
//! holds for tessellations that were regularised or cut after the Laguerre step. The
//! "violation" of a point for a cell is the largest signed distance beyond any of its
//! face planes (≤ 0 inside). A particle goes to the candidate cell with the smallest
//! violation (ties: the lower cell index). Centres outside every cell by at most their
//! own radius (a curved vessel wall against a faceted tessellation domain) go to the
//! nearest cell by that measure; farther ones are an error that gives both boxes.
//!
//! Minerals come from the cells' groups when a group → mineral map is given
//! (image-derived grain maps), otherwise from the volume fractions: grains are visited
//! in an order shuffled by the run's RNG and take minerals by cumulative particle
//! volume, and the greedy relabelling of [`super::GrainConfig::fraction_goal`] then
//! closes the remaining gap.
//!
//! Lengths in m, volumes in m³.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::GrainError;
use super::voxels::VoxelMap;

/// One face plane of an imported cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CellPlane {
    /// Unit normal, pointing out of the cell.
    pub normal: DVec3,
    /// n·x for any point x of the plane, m.
    pub offset: f64,
    /// Face id in the source file. Two cells that list the same face id share that face.
    pub face: u32,
}

/// One face of a cell as a source file gives it: a planar polygon and its plane.
#[derive(Debug, Clone, PartialEq)]
pub struct FacePolygon {
    /// Face id in the source file.
    pub id: u32,
    /// The polygon's vertices in order around the face, m.
    pub vertices: Vec<DVec3>,
    /// Plane normal as given (either orientation; it is normalised and oriented here).
    pub normal: DVec3,
    /// n·x on the plane for the normal as given, m.
    pub offset: f64,
}

/// One convex cell (grain) of an imported tessellation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImportedCell {
    /// Cell id in the source file.
    pub id: u32,
    /// The cell's generator (seed) position, m. Only reported; the assignment uses the
    /// planes.
    pub seed: DVec3,
    /// The cell's group in the source file, if it has one (Neper `*group`).
    pub group: Option<u32>,
    /// Face planes, oriented outward.
    pub planes: Vec<CellPlane>,
    /// Bounding box of the cell's vertices, m.
    pub min: DVec3,
    /// Bounding box of the cell's vertices, m.
    pub max: DVec3,
    /// Volume of the polyhedron, m³.
    pub volume: f64,
}

impl ImportedCell {
    /// Build a cell from its face polygons: orients every plane outward, computes the
    /// bounding box and the volume (divergence theorem over the faces). Errors if the
    /// cell has fewer than 4 faces, a face has fewer than 3 vertices or a zero normal,
    /// or a coordinate is not finite.
    pub fn from_faces(
        id: u32,
        seed: DVec3,
        group: Option<u32>,
        faces: &[FacePolygon],
    ) -> Result<Self, GrainError> {
        let bad = |reason: String| GrainError::InvalidCell { id, reason };
        if faces.len() < 4 {
            return Err(bad(format!(
                "{} faces, a closed polyhedron needs at least 4",
                faces.len()
            )));
        }
        let mut sum = DVec3::ZERO;
        let mut count = 0usize;
        let mut min = DVec3::splat(f64::INFINITY);
        let mut max = DVec3::splat(f64::NEG_INFINITY);
        for f in faces {
            if f.vertices.len() < 3 {
                return Err(bad(format!(
                    "face {} has {} vertices, at least 3 expected",
                    f.id,
                    f.vertices.len()
                )));
            }
            for &v in &f.vertices {
                if !v.is_finite() {
                    return Err(bad(format!("face {} has a non-finite vertex", f.id)));
                }
                sum += v;
                count += 1;
                min = min.min(v);
                max = max.max(v);
            }
        }
        let centre = sum / count as f64;
        let mut planes = Vec::with_capacity(faces.len());
        let mut volume = 0.0;
        for f in faces {
            let len = f.normal.length();
            if !(len.is_finite() && len > 0.0 && f.offset.is_finite()) {
                return Err(bad(format!("face {} has no valid plane equation", f.id)));
            }
            let (mut normal, mut offset) = (f.normal / len, f.offset / len);
            if normal.dot(centre) - offset > 0.0 {
                normal = -normal;
                offset = -offset;
            }
            // polygon area vector (Newell), projected on the outward normal
            let mut area = DVec3::ZERO;
            for k in 0..f.vertices.len() {
                let a = f.vertices[k];
                let b = f.vertices[(k + 1) % f.vertices.len()];
                area += a.cross(b);
            }
            let area = 0.5 * area.dot(normal).abs();
            volume += area * (offset - normal.dot(centre)) / 3.0;
            planes.push(CellPlane {
                normal,
                offset,
                face: f.id,
            });
        }
        if !(volume.is_finite() && volume > 0.0) {
            return Err(bad(format!(
                "volume {volume} m³: the faces do not enclose a solid"
            )));
        }
        Ok(Self {
            id,
            seed,
            group,
            planes,
            min,
            max,
            volume,
        })
    }

    /// Largest signed distance of `x` beyond the cell's face planes, m: ≤ 0 inside.
    pub fn violation(&self, x: DVec3) -> f64 {
        self.planes
            .iter()
            .map(|p| p.normal.dot(x) - p.offset)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The cells' box beside the box of what they should cover (particles or vessel), m; shown
/// in mm with the keys that move the cells.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxPair {
    /// What the second box is ("the particles", "the vessel").
    pub what: &'static str,
    /// Lower and upper corner of the cells' box, m.
    pub cells: [DVec3; 2],
    /// Lower and upper corner of the other box, m.
    pub other: [DVec3; 2],
}

impl std::fmt::Display for BoxPair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mm = |v: DVec3| format!("[{:.3}, {:.3}, {:.3}]", v.x * 1e3, v.y * 1e3, v.z * 1e3);
        write!(
            f,
            "its cells span {} to {} mm, {} {} to {} mm (set grains.tessellation_scale_mm / grains.tessellation_offset_mm to line them up)",
            mm(self.cells[0]),
            mm(self.cells[1]),
            self.what,
            mm(self.other[0]),
            mm(self.other[1])
        )
    }
}

/// An imported tessellation: its cells, in file order, and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImportedCells {
    /// The source (file path) for messages.
    pub source: String,
    /// The cells, in file order.
    pub cells: Vec<ImportedCell>,
    /// The voxel map of a raster tessellation (its cells have no planes), `None` for
    /// polyhedral cells.
    pub voxels: Option<VoxelMap>,
}

/// The box spanned by `boxes` (lower, upper corner pairs), m.
fn span(boxes: impl Iterator<Item = (DVec3, DVec3)>) -> (DVec3, DVec3) {
    boxes.fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
    )
}

impl ImportedCells {
    /// Bounding box of all cells, m.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        span(self.cells.iter().map(|c| (c.min, c.max)))
    }

    /// Every face listed by exactly two cells: (a, b, outward normal of a, i.e. from a to
    /// b) with cell indices a < b, sorted by (a, b); a pair sharing several faces keeps the
    /// lowest face id's. For voxel cells: every pair touching across voxel faces, with the
    /// normal of their net face area ([`super::raster`]).
    pub fn shared_faces(&self) -> Vec<(u32, u32, DVec3)> {
        if let Some(map) = &self.voxels {
            return map.shared_faces();
        }
        let mut by_face: std::collections::BTreeMap<u32, Vec<(u32, DVec3)>> = Default::default();
        for (i, c) in self.cells.iter().enumerate() {
            for p in &c.planes {
                by_face
                    .entry(p.face)
                    .or_default()
                    .push((i as u32, p.normal));
            }
        }
        let mut out: Vec<(u32, u32, DVec3)> = by_face
            .values()
            .filter(|v| v.len() == 2 && v[0].0 != v[1].0)
            .map(|v| {
                let ((a, na), (b, _)) = (v[0], v[1]);
                if a < b { (a, b, na) } else { (b, a, -na) }
            })
            .collect();
        out.sort_by_key(|x| (x.0, x.1));
        out.dedup_by(|x, y| (x.0, x.1) == (y.0, y.1));
        out
    }

    /// Checks, before any particle exists, that the cells' box holds the box [min, max]
    /// (m) shrunk by `margin` (m) on every side: the particle centres of a vessel with that
    /// box lie inside it. A misplaced or mis-scaled file fails here.
    pub fn check_covers(&self, min: DVec3, max: DVec3, margin: f64) -> Result<(), GrainError> {
        let (lo, hi) = self.bounds();
        let (need_lo, need_hi) = (min + margin, max - margin);
        if lo.cmple(need_lo).all() && hi.cmpge(need_hi).all() {
            return Ok(());
        }
        Err(GrainError::TessellationTooSmall {
            file: self.source.clone(),
            boxes: Box::new(BoxPair {
                what: "the vessel",
                cells: [lo, hi],
                other: [min, max],
            }),
        })
    }

    /// The normal of the face that cells `a` and `b` (indices) share, from a to b, or
    /// `None` if they share none. It computes [`ImportedCells::shared_faces`] on every call;
    /// the grain builder uses that list directly.
    pub fn shared_face_normal(&self, a: usize, b: usize) -> Option<DVec3> {
        let (lo, hi, sign) = if a < b { (a, b, 1.0) } else { (b, a, -1.0) };
        let key = (lo as u32, hi as u32);
        let faces = self.shared_faces();
        let k = faces.binary_search_by_key(&key, |&(x, y, _)| (x, y)).ok()?;
        Some(faces[k].2 * sign)
    }
}

/// Uniform grid of cell candidates over the tessellation's box.
struct CellGrid {
    lo: DVec3,
    /// Bin edge per axis, m.
    size: DVec3,
    dims: [usize; 3],
    bins: Vec<Vec<u32>>,
}

/// Largest number of bins along one axis of [`CellGrid`] (so at most 2^21 bins).
const MAX_BINS_PER_AXIS: usize = 128;

impl CellGrid {
    fn new(tessellation: &ImportedCells) -> Self {
        let cells = &tessellation.cells;
        let (lo, hi) = tessellation.bounds();
        // cells have positive volume, so every extent is positive
        let extent = (hi - lo).max(DVec3::splat(f64::MIN_POSITIVE));
        // about one cell per bin, at most MAX_BINS_PER_AXIS along each axis
        let per_cell = (extent.x * extent.y * extent.z / cells.len() as f64).cbrt();
        let size = DVec3::splat(per_cell).max(extent / MAX_BINS_PER_AXIS as f64);
        let bins = |e: f64, s: f64| ((e / s).ceil() as usize).clamp(1, MAX_BINS_PER_AXIS);
        let dims = [
            bins(extent.x, size.x),
            bins(extent.y, size.y),
            bins(extent.z, size.z),
        ];
        let mut grid = Self {
            lo,
            size,
            dims,
            bins: vec![Vec::new(); dims[0] * dims[1] * dims[2]],
        };
        for (index, c) in cells.iter().enumerate() {
            let a = grid.coord(c.min);
            let b = grid.coord(c.max);
            for z in a[2]..=b[2] {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        let k = grid.flat([x, y, z]);
                        grid.bins[k].push(index as u32);
                    }
                }
            }
        }
        grid
    }

    fn coord(&self, x: DVec3) -> [usize; 3] {
        let r = (x - self.lo) / self.size;
        let c = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
        [
            c(r.x, self.dims[0]),
            c(r.y, self.dims[1]),
            c(r.z, self.dims[2]),
        ]
    }

    fn flat(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Candidate cells for `x`: its bin's, and the neighbouring bins' when none holds it.
    fn best(&self, cells: &[ImportedCell], x: DVec3) -> Option<(u32, f64)> {
        let mut best: Option<(u32, f64)> = None;
        let consider = |best: &mut Option<(u32, f64)>, list: &[u32]| {
            for &c in list {
                let v = cells[c as usize].violation(x);
                let better = match *best {
                    None => true,
                    Some((bc, bv)) => v < bv || (v == bv && c < bc),
                };
                if better {
                    *best = Some((c, v));
                }
            }
        };
        let home = self.coord(x);
        consider(&mut best, &self.bins[self.flat(home)]);
        if best.is_some_and(|(_, v)| v <= 0.0) {
            return best;
        }
        for dz in -1i64..=1 {
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let c = [
                        home[0] as i64 + dx,
                        home[1] as i64 + dy,
                        home[2] as i64 + dz,
                    ];
                    let inside = (0..3).all(|k| c[k] >= 0 && (c[k] as usize) < self.dims[k]);
                    if inside && (dx, dy, dz) != (0, 0, 0) {
                        let c = [c[0] as usize, c[1] as usize, c[2] as usize];
                        consider(&mut best, &self.bins[self.flat(c)]);
                    }
                }
            }
        }
        best
    }
}

/// The cell index of every particle centre. A centre outside every cell by more than its
/// radius is an error ([`GrainError::OutsideTessellation`]).
pub fn assign_to_cells(
    centres: &[DVec3],
    radii: &[f64],
    tessellation: &ImportedCells,
) -> Result<Vec<u32>, GrainError> {
    if tessellation.cells.is_empty() {
        return Err(GrainError::NoSeeds);
    }
    let assigned = match &tessellation.voxels {
        Some(map) => map.assign(centres, radii),
        None => assign_to_polyhedra(centres, radii, tessellation),
    };
    assigned.map_err(|(count, first)| {
        let (lo, hi) = tessellation.bounds();
        let (plo, phi) = span(centres.iter().map(|&x| (x, x)));
        GrainError::OutsideTessellation {
            file: tessellation.source.clone(),
            count,
            total: centres.len(),
            first,
            boxes: Box::new(BoxPair {
                what: "the particle centres",
                cells: [lo, hi],
                other: [plo, phi],
            }),
        }
    })
}

/// [`assign_to_cells`] for polyhedral cells: `Err((count outside, first outside))`.
fn assign_to_polyhedra(
    centres: &[DVec3],
    radii: &[f64],
    tessellation: &ImportedCells,
) -> Result<Vec<u32>, (usize, usize)> {
    let grid = CellGrid::new(tessellation);
    assign_each(centres, radii, |x, r| {
        grid.best(&tessellation.cells, x)
            .filter(|&(_, v)| v <= r)
            .map(|(c, _)| c)
    })
}

/// The cell `cell_of(centre, radius)` gives to every particle, or, if it gives none to some,
/// `Err((how many, the first one))`.
pub(crate) fn assign_each(
    centres: &[DVec3],
    radii: &[f64],
    cell_of: impl Fn(DVec3, f64) -> Option<u32>,
) -> Result<Vec<u32>, (usize, usize)> {
    let mut out = Vec::with_capacity(centres.len());
    let mut outside = 0usize;
    let mut first = None;
    for (i, (&x, &r)) in centres.iter().zip(radii).enumerate() {
        match cell_of(x, r) {
            Some(c) => out.push(c),
            None => {
                outside += 1;
                first.get_or_insert(i);
                out.push(0);
            }
        }
    }
    match first {
        Some(f) => Err((outside, f)),
        None => Ok(out),
    }
}

/// Initial minerals of imported grains from the volume fractions: grains in an order
/// shuffled with `rng` take mineral m while the cumulative particle volume is below the
/// cumulative target of minerals 0..=m.
pub(crate) fn minerals_by_fraction(
    grain_volume: &[f64],
    targets: &[f64],
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Vec<u8> {
    use rand::seq::SliceRandom;
    let mut order: Vec<usize> = (0..grain_volume.len()).collect();
    order.shuffle(rng);
    let total: f64 = grain_volume.iter().sum();
    let mut bounds = Vec::with_capacity(targets.len());
    let mut acc = 0.0;
    for &t in targets {
        acc += t;
        bounds.push(acc * total);
    }
    let mut mineral = vec![0u8; grain_volume.len()];
    let mut cumulative = 0.0;
    let mut m = 0usize;
    for g in order {
        // the grain's midpoint decides, so a large grain straddling a bound goes to
        // the side holding most of it
        let mid = cumulative + 0.5 * grain_volume[g];
        while m + 1 < targets.len() && mid > bounds[m] {
            m += 1;
        }
        mineral[g] = m as u8;
        cumulative += grain_volume[g];
    }
    mineral
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The axis-aligned box [lo, hi] as a cell with face ids from `ids`.
    pub(crate) fn box_cell(id: u32, lo: DVec3, hi: DVec3, ids: [u32; 6]) -> ImportedCell {
        ImportedCell::from_faces(id, (lo + hi) / 2.0, None, &box_faces(lo, hi, ids)).unwrap()
    }

    /// The six faces of the axis-aligned box [lo, hi].
    fn box_faces(lo: DVec3, hi: DVec3, ids: [u32; 6]) -> Vec<FacePolygon> {
        let corner = |x: bool, y: bool, z: bool| {
            DVec3::new(
                if x { hi.x } else { lo.x },
                if y { hi.y } else { lo.y },
                if z { hi.z } else { lo.z },
            )
        };
        let f = |id: u32, normal: DVec3, offset: f64, v: [DVec3; 4]| FacePolygon {
            id,
            vertices: v.to_vec(),
            normal,
            offset,
        };
        let faces = [
            f(
                ids[0],
                DVec3::X,
                lo.x,
                [
                    corner(false, false, false),
                    corner(false, true, false),
                    corner(false, true, true),
                    corner(false, false, true),
                ],
            ),
            f(
                ids[1],
                DVec3::X,
                hi.x,
                [
                    corner(true, false, false),
                    corner(true, true, false),
                    corner(true, true, true),
                    corner(true, false, true),
                ],
            ),
            f(
                ids[2],
                -DVec3::Y,
                -lo.y,
                [
                    corner(false, false, false),
                    corner(true, false, false),
                    corner(true, false, true),
                    corner(false, false, true),
                ],
            ),
            f(
                ids[3],
                DVec3::Y,
                hi.y,
                [
                    corner(false, true, false),
                    corner(true, true, false),
                    corner(true, true, true),
                    corner(false, true, true),
                ],
            ),
            f(
                ids[4],
                DVec3::Z,
                lo.z,
                [
                    corner(false, false, false),
                    corner(true, false, false),
                    corner(true, true, false),
                    corner(false, true, false),
                ],
            ),
            f(
                ids[5],
                DVec3::Z,
                hi.z,
                [
                    corner(false, false, true),
                    corner(true, false, true),
                    corner(true, true, true),
                    corner(false, true, true),
                ],
            ),
        ];
        faces.to_vec()
    }

    #[test]
    fn a_flat_cell_is_rejected() {
        let faces = box_faces(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), [1, 2, 3, 4, 5, 6]);
        let e = ImportedCell::from_faces(7, DVec3::ZERO, None, &faces).unwrap_err();
        assert!(e.to_string().contains("cell 7"), "{e}");
        assert!(e.to_string().contains("do not enclose a solid"), "{e}");
    }

    fn two_boxes() -> ImportedCells {
        // [0,1]x[0,1]x[0,1] and [1,2]x[0,1]x[0,1]; face 2 is shared
        ImportedCells {
            source: "two.tess".into(),
            cells: vec![
                box_cell(1, DVec3::ZERO, DVec3::ONE, [1, 2, 3, 4, 5, 6]),
                box_cell(
                    2,
                    DVec3::new(1.0, 0.0, 0.0),
                    DVec3::new(2.0, 1.0, 1.0),
                    [2, 7, 8, 9, 10, 11],
                ),
            ],
            voxels: None,
        }
    }

    #[test]
    fn a_box_cell_has_outward_planes_and_its_volume() {
        let c = box_cell(
            1,
            DVec3::ZERO,
            DVec3::new(1.0, 2.0, 3.0),
            [1, 2, 3, 4, 5, 6],
        );
        assert!((c.volume - 6.0).abs() < 1e-12, "volume {}", c.volume);
        for p in &c.planes {
            // the centre is behind every plane
            assert!(p.normal.dot(DVec3::new(0.5, 1.0, 1.5)) - p.offset < 0.0);
        }
        assert!((c.violation(DVec3::new(0.5, 1.0, 1.5)) + 0.5).abs() < 1e-12);
        assert!((c.violation(DVec3::new(1.25, 1.0, 1.5)) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn particles_take_the_cell_that_holds_them() {
        let t = two_boxes();
        let centres = [
            DVec3::new(0.5, 0.5, 0.5),
            DVec3::new(1.5, 0.5, 0.5),
            DVec3::new(0.999, 0.1, 0.9),
            DVec3::new(1.001, 0.9, 0.1),
            // just outside the domain, within its radius: nearest cell
            DVec3::new(2.05, 0.5, 0.5),
        ];
        let radii = [0.1; 5];
        let cells = assign_to_cells(&centres, &radii, &t).unwrap();
        assert_eq!(cells, vec![0, 1, 0, 1, 1]);
        let n = t.shared_face_normal(0, 1).unwrap();
        assert!((n - DVec3::X).length() < 1e-15);
        assert!((t.shared_face_normal(1, 0).unwrap() + DVec3::X).length() < 1e-15);
    }

    #[test]
    fn the_cells_must_cover_the_vessel_box() {
        let t = two_boxes();
        let margin = 0.05;
        assert!(
            t.check_covers(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0), margin)
                .is_ok()
        );
        assert!(
            t.check_covers(DVec3::splat(-0.04), DVec3::new(2.04, 1.0, 1.0), margin)
                .is_ok()
        );
        let e = t
            .check_covers(DVec3::new(0.5, 0.0, 0.0), DVec3::new(2.5, 1.0, 1.0), margin)
            .unwrap_err();
        assert!(e.to_string().contains("two.tess"), "{e}");
    }

    #[test]
    fn a_centre_far_outside_is_an_error_with_both_boxes() {
        let t = two_boxes();
        let e = assign_to_cells(
            &[DVec3::new(0.5, 0.5, 0.5), DVec3::new(3.0, 0.5, 0.5)],
            &[0.1, 0.1],
            &t,
        )
        .unwrap_err();
        let text = e.to_string();
        assert!(text.contains("two.tess"), "{text}");
        assert!(text.contains("1 of 2"), "{text}");
        assert!(matches!(
            e,
            GrainError::OutsideTessellation { first: 1, .. }
        ));
    }

    /// 4 × 4 × 4 unit boxes over [0,4]³ (face ids shared between neighbours), cells in
    /// x-fastest order, group = 1 + (cell index mod 3).
    fn box_grid() -> ImportedCells {
        let face = |axis: usize, plane: usize, a: usize, b: usize| {
            (1 + axis * 1000 + plane * 100 + a * 10 + b) as u32
        };
        let mut cells = Vec::new();
        for z in 0..4 {
            for y in 0..4 {
                for x in 0..4 {
                    let lo = DVec3::new(x as f64, y as f64, z as f64);
                    let ids = [
                        face(0, x, y, z),
                        face(0, x + 1, y, z),
                        face(1, y, x, z),
                        face(1, y + 1, x, z),
                        face(2, z, x, y),
                        face(2, z + 1, x, y),
                    ];
                    let mut c = box_cell(cells.len() as u32 + 1, lo, lo + DVec3::ONE, ids);
                    c.group = Some(1 + (cells.len() as u32 % 3));
                    cells.push(c);
                }
            }
        }
        ImportedCells {
            source: "grid.tess".into(),
            cells,
            voxels: None,
        }
    }

    /// Particles of radius 0.1 on a 0.25-spaced lattice inside [0,4]³.
    fn lattice() -> (Vec<DVec3>, Vec<f64>) {
        let mut c = Vec::new();
        for z in 0..16 {
            for y in 0..16 {
                for x in 0..16 {
                    c.push(DVec3::new(x as f64, y as f64, z as f64) * 0.25 + 0.125);
                }
            }
        }
        let r = vec![0.1; c.len()];
        (c, r)
    }

    fn config(fractions: [f64; 3]) -> super::super::GrainConfig {
        use super::super::{GrainConfig, GrainSizing, MineralSpec};
        let minerals = ["quartz", "feldspar", "clay"]
            .iter()
            .zip(fractions)
            .map(|(n, f)| MineralSpec::new(*n, f, 1.0, 0.0))
            .collect();
        GrainConfig::new(minerals, GrainSizing::CrystalSize)
    }

    #[test]
    fn imported_cells_make_grains_with_their_faces_as_boundaries() {
        use rand::SeedableRng;
        let cells = box_grid();
        let (c, r) = lattice();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let cfg = config([0.5, 0.25, 0.25]);
        let g =
            super::super::build_grains_from_cells(&c, &r, &cells, &cfg, None, &mut rng).unwrap();
        assert_eq!(g.grain_count(), 64);
        assert_eq!(g.tessellation, super::super::Tessellation::Imported);
        // every particle is in the unit box of its grain
        for (x, &gr) in c.iter().zip(&g.particle_grain) {
            let cell = &cells.cells[gr as usize];
            assert!(cell.violation(*x) < 0.0);
        }
        // 64 equal grains split exactly 32/16/16
        assert_eq!(g.stats.grains_per_mineral(), vec![32, 16, 16]);
        assert!(g.stats.max_fraction_error() < 1e-12);
        // 3 · 4 · 4 · 3 shared faces; the normal from cell 0 to its +x neighbour is +x
        assert_eq!(g.facet_normals.len(), 144);
        assert!((g.boundary_normal(0, 1).unwrap() - DVec3::X).length() < 1e-15);
        assert!((g.boundary_normal(4, 0).unwrap() + DVec3::Y).length() < 1e-15);
        // not adjacent: the seed direction
        let n = g.boundary_normal(0, 5).unwrap();
        assert!((n - DVec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-12);
        assert!((g.seeds[0].diameter - (6.0 / std::f64::consts::PI).cbrt()).abs() < 1e-12);
    }

    #[test]
    fn cell_groups_decide_the_minerals_when_mapped() {
        use rand::SeedableRng;
        let cells = box_grid();
        let (c, r) = lattice();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let cfg = config([0.5, 0.25, 0.25]);
        let map = [2u8, 0, 1];
        let g = super::super::build_grains_from_cells(&c, &r, &cells, &cfg, Some(&map), &mut rng)
            .unwrap();
        for (k, &m) in g.grain_mineral.iter().enumerate() {
            assert_eq!(m, map[k % 3], "grain {k}");
        }
        assert_eq!(g.stats.relabelled_grains, 0);
        // groups 1..=3 but a map of two: an error naming the cell and group
        let e =
            super::super::build_grains_from_cells(&c, &r, &cells, &cfg, Some(&map[..2]), &mut rng)
                .unwrap_err();
        assert!(e.to_string().contains("group 3"), "{e}");
    }

    /// Clip the convex polyhedron `faces` (polygons with their face ids) to n·x ≤ d; the
    /// cap gets face id `id`.
    fn clip(faces: Vec<(u32, Vec<DVec3>)>, n: DVec3, d: f64, id: u32) -> Vec<(u32, Vec<DVec3>)> {
        let mut out = Vec::new();
        let mut cap: Vec<DVec3> = Vec::new();
        for (fid, poly) in faces {
            let mut kept = Vec::new();
            for k in 0..poly.len() {
                let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
                let (da, db) = (n.dot(a) - d, n.dot(b) - d);
                if da <= 0.0 {
                    kept.push(a);
                }
                if (da < 0.0) != (db < 0.0) && da != db {
                    let x = a + (b - a) * (da / (da - db));
                    kept.push(x);
                    cap.push(x);
                }
            }
            if kept.len() >= 3 {
                out.push((fid, kept));
            }
        }
        if cap.len() >= 3 {
            let c = cap.iter().copied().sum::<DVec3>() / cap.len() as f64;
            let u = (cap[0] - c).normalize();
            let v = n.cross(u);
            cap.sort_by(|a, b| {
                let ta = (*a - c).dot(v).atan2((*a - c).dot(u));
                let tb = (*b - c).dot(v).atan2((*b - c).dot(u));
                ta.total_cmp(&tb)
            });
            cap.dedup_by(|a, b| (*a - *b).length() < 1e-12);
            out.push((id, cap));
        }
        out
    }

    /// The Laguerre cells of `seeds` with power weights `weights` in the unit cube, built by
    /// clipping the cube with every radical plane; the face between seeds i < j has id
    /// 1000 + i·n + j.
    fn laguerre_cells(seeds: &[DVec3], weights: &[f64]) -> ImportedCells {
        let n = seeds.len() as u32;
        let mut cells = Vec::new();
        for (i, &si) in seeds.iter().enumerate() {
            let c = |x: bool, y: bool, z: bool| {
                DVec3::new(x as u8 as f64, y as u8 as f64, z as u8 as f64)
            };
            let (f, t) = (false, true);
            // the cube's sides: each cell's own face ids, as in a Neper file
            let side = 1 + 6 * i as u32;
            let mut poly: Vec<(u32, Vec<DVec3>)> = vec![
                (side, vec![c(f, f, f), c(f, t, f), c(f, t, t), c(f, f, t)]),
                (
                    side + 1,
                    vec![c(t, f, f), c(t, t, f), c(t, t, t), c(t, f, t)],
                ),
                (
                    side + 2,
                    vec![c(f, f, f), c(t, f, f), c(t, f, t), c(f, f, t)],
                ),
                (
                    side + 3,
                    vec![c(f, t, f), c(t, t, f), c(t, t, t), c(f, t, t)],
                ),
                (
                    side + 4,
                    vec![c(f, f, f), c(t, f, f), c(t, t, f), c(f, t, f)],
                ),
                (
                    side + 5,
                    vec![c(f, f, t), c(t, f, t), c(t, t, t), c(f, t, t)],
                ),
            ];
            for (j, &sj) in seeds.iter().enumerate().filter(|&(j, _)| j != i) {
                // |x − si|² − wi = |x − sj|² − wj
                let len = (sj - si).length();
                let normal = (sj - si) / len;
                let d = (sj.length_squared() - si.length_squared() + weights[i] - weights[j])
                    / (2.0 * len);
                let (a, b) = (i.min(j) as u32, i.max(j) as u32);
                poly = clip(poly, normal, d, 1000 + a * n + b);
            }
            let faces: Vec<FacePolygon> = poly
                .into_iter()
                .map(|(id, vertices)| {
                    // the plane from the polygon itself, as a file would give it
                    let c = vertices.iter().copied().sum::<DVec3>() / vertices.len() as f64;
                    let mut a = DVec3::ZERO;
                    for k in 0..vertices.len() {
                        a += vertices[k].cross(vertices[(k + 1) % vertices.len()]);
                    }
                    let normal = a.normalize();
                    FacePolygon {
                        id,
                        offset: normal.dot(c),
                        normal,
                        vertices,
                    }
                })
                .collect();
            cells.push(ImportedCell::from_faces(i as u32 + 1, si, None, &faces).unwrap());
        }
        ImportedCells {
            source: "voronoi".into(),
            cells,
            voxels: None,
        }
    }

    #[test]
    fn laguerre_cells_assign_as_the_least_power_distance_and_share_radical_faces() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let seeds: Vec<DVec3> = (0..40)
            .map(|_| DVec3::new(unit(), unit(), unit()))
            .collect();
        // radii 0–0.06: every cell stays non-empty for this seed
        let weights: Vec<f64> = (0..40).map(|_| (0.06 * unit()).powi(2)).collect();
        let cells = laguerre_cells(&seeds, &weights);
        let total: f64 = cells.cells.iter().map(|c| c.volume).sum();
        assert!((total - 1.0).abs() < 1e-9, "cell volumes sum to {total}");
        let points: Vec<DVec3> = (0..4000)
            .map(|_| DVec3::new(unit(), unit(), unit()))
            .collect();
        let got = assign_to_cells(&points, &vec![1e-3; points.len()], &cells).unwrap();
        let as_seeds: Vec<super::super::Seed> = seeds
            .iter()
            .zip(&weights)
            .map(|(&position, &weight)| super::super::Seed {
                position,
                weight,
                diameter: 0.1,
                mineral: 0,
            })
            .collect();
        let want = super::super::assign_particles(&points, &as_seeds).unwrap();
        assert_eq!(got, want);
        // every shared face is the radical plane: its normal is the seed-to-seed direction
        let mut shared = 0;
        for a in 0..seeds.len() {
            for b in a + 1..seeds.len() {
                if let Some(n) = cells.shared_face_normal(a, b) {
                    shared += 1;
                    let want = (seeds[b] - seeds[a]).normalize();
                    assert!((n - want).length() < 1e-9, "{a}-{b}: {n} vs {want}");
                }
            }
        }
        assert!(shared > 100, "{shared} shared faces");
    }

    #[test]
    fn fractions_split_the_shuffled_grains_by_volume() {
        use rand::SeedableRng;
        let vol = vec![1.0; 1000];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let m = minerals_by_fraction(&vol, &[0.5, 0.3, 0.2], &mut rng);
        let count = |k: u8| m.iter().filter(|&&x| x == k).count();
        assert_eq!((count(0), count(1), count(2)), (500, 300, 200));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        assert_eq!(m, minerals_by_fraction(&vol, &[0.5, 0.3, 0.2], &mut rng));
    }
}
