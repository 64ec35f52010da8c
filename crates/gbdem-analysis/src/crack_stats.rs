//! Crack statistics: counts of the paper's four crack classes, their distribution over five
//! height zones of the specimen, and the orientation distribution of crack normals.
//!
//! **Classes** (Wang et al. 2025): intra-grain tensile (ITC), intra-grain shear (ISC),
//! grain-boundary tensile (GBTC) and grain-boundary shear (GBSC).
//!
//! **Height zones**: the specimen's extent [z_min, z_max] along its loading axis (m) is cut
//! into five equal fifths, numbered from the top:
//!
//! | zone | z range |
//! |---|---|
//! | top | [z_min + 4h/5, z_max] |
//! | upper-middle | [z_min + 3h/5, z_min + 4h/5) |
//! | middle | [z_min + 2h/5, z_min + 3h/5) |
//! | lower-middle | [z_min + h/5, z_min + 2h/5) |
//! | bottom | [z_min, z_min + h/5) |
//!
//! with h = z_max − z_min. A crack outside [z_min, z_max] (e.g. a crack at a platen that has
//! since moved) is counted in the nearest end zone.
//!
//! **Orientation distribution**: crack normals are axes (n and −n are the same crack
//! plane), so each is mapped onto the upper hemisphere z ≥ 0 (z = the specimen axis) and
//! counted over an equal-area partition of that hemisphere ([`OrientationGrid`]):
//!
//! * `rings` rings of colatitude θ (angle from +z) with boundaries
//!   cos θ_i = 1 − (i/rings)², i = 0 … rings; the cap above ring boundary i has area
//!   2π(i/rings)², so ring i has area 2π(2i + 1)/rings²;
//! * ring i is cut into (2i + 1)·`sectors` equal longitude sectors φ ∈ [0, 2π), φ measured from
//!   +x towards +y.
//!
//! Every cell then has the same solid angle 2π/(rings²·sectors) sr, and cells stay roughly
//! square (the polar cap is split into `sectors` quadrants, the equatorial ring into
//! (2·rings − 1)·`sectors` sectors). A normal exactly in the equatorial plane (z = 0) is
//! taken with its y > 0 (or, for y = 0, x > 0) representative, so it falls in the
//! φ ∈ [0, π) half of the outermost ring.

use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result};

/// Where a crack formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CrackLocation {
    /// Inside a grain.
    Intra,
    /// On a grain boundary.
    Inter,
}

/// How a crack failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CrackMode {
    /// Tensile strength reached.
    Tensile,
    /// Shear strength reached.
    Shear,
}

/// The paper's four crack classes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum CrackClass {
    /// Intra-grain tensile (ITC).
    IntraTensile,
    /// Intra-grain shear (ISC).
    IntraShear,
    /// Grain-boundary tensile (GBTC).
    InterTensile,
    /// Grain-boundary shear (GBSC).
    InterShear,
}

impl CrackClass {
    /// All classes in the paper's order ITC, ISC, GBTC, GBSC.
    pub const ALL: [CrackClass; 4] = [
        CrackClass::IntraTensile,
        CrackClass::IntraShear,
        CrackClass::InterTensile,
        CrackClass::InterShear,
    ];

    /// The class of a crack at `location` that failed in `mode`.
    pub fn new(location: CrackLocation, mode: CrackMode) -> Self {
        match (location, mode) {
            (CrackLocation::Intra, CrackMode::Tensile) => CrackClass::IntraTensile,
            (CrackLocation::Intra, CrackMode::Shear) => CrackClass::IntraShear,
            (CrackLocation::Inter, CrackMode::Tensile) => CrackClass::InterTensile,
            (CrackLocation::Inter, CrackMode::Shear) => CrackClass::InterShear,
        }
    }

    /// The paper's abbreviation: `ITC`, `ISC`, `GBTC` or `GBSC`.
    pub fn abbreviation(self) -> &'static str {
        match self {
            CrackClass::IntraTensile => "ITC",
            CrackClass::IntraShear => "ISC",
            CrackClass::InterTensile => "GBTC",
            CrackClass::InterShear => "GBSC",
        }
    }

    /// Where the crack is.
    pub fn location(self) -> CrackLocation {
        match self {
            CrackClass::IntraTensile | CrackClass::IntraShear => CrackLocation::Intra,
            _ => CrackLocation::Inter,
        }
    }

    /// How it failed.
    pub fn mode(self) -> CrackMode {
        match self {
            CrackClass::IntraTensile | CrackClass::InterTensile => CrackMode::Tensile,
            _ => CrackMode::Shear,
        }
    }
}

/// Counts of the four classes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ClassCounts {
    /// Intra-grain tensile (ITC).
    pub intra_tensile: u64,
    /// Intra-grain shear (ISC).
    pub intra_shear: u64,
    /// Grain-boundary tensile (GBTC).
    pub inter_tensile: u64,
    /// Grain-boundary shear (GBSC).
    pub inter_shear: u64,
}

impl ClassCounts {
    /// Counts the classes of `classes`.
    pub fn from_classes(classes: impl IntoIterator<Item = CrackClass>) -> Self {
        let mut c = Self::default();
        for k in classes {
            c.add(k);
        }
        c
    }

    /// Counts one crack.
    pub fn add(&mut self, class: CrackClass) {
        *self.slot(class) += 1;
    }

    fn slot(&mut self, class: CrackClass) -> &mut u64 {
        match class {
            CrackClass::IntraTensile => &mut self.intra_tensile,
            CrackClass::IntraShear => &mut self.intra_shear,
            CrackClass::InterTensile => &mut self.inter_tensile,
            CrackClass::InterShear => &mut self.inter_shear,
        }
    }

    /// Count of one class.
    pub fn get(&self, class: CrackClass) -> u64 {
        match class {
            CrackClass::IntraTensile => self.intra_tensile,
            CrackClass::IntraShear => self.intra_shear,
            CrackClass::InterTensile => self.inter_tensile,
            CrackClass::InterShear => self.inter_shear,
        }
    }

    /// All cracks.
    pub fn total(&self) -> u64 {
        self.intra_tensile + self.intra_shear + self.inter_tensile + self.inter_shear
    }

    /// Shear cracks (ISC + GBSC).
    pub fn shear(&self) -> u64 {
        self.intra_shear + self.inter_shear
    }

    /// Grain-boundary cracks (GBTC + GBSC).
    pub fn inter(&self) -> u64 {
        self.inter_tensile + self.inter_shear
    }

    /// `part / total`, None without cracks.
    fn fraction(&self, part: u64) -> Option<f64> {
        let n = self.total();
        (n > 0).then(|| part as f64 / n as f64)
    }

    /// Fraction of one class (0–1), None without cracks.
    pub fn class_fraction(&self, class: CrackClass) -> Option<f64> {
        self.fraction(self.get(class))
    }

    /// Fraction of shear cracks (0–1), None without cracks.
    pub fn shear_fraction(&self) -> Option<f64> {
        self.fraction(self.shear())
    }

    /// Fraction of grain-boundary cracks (0–1), None without cracks.
    pub fn inter_fraction(&self) -> Option<f64> {
        self.fraction(self.inter())
    }
}

/// The five height zones, top first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum HeightZone {
    /// Highest fifth.
    Top,
    /// Second fifth from the top.
    UpperMiddle,
    /// Middle fifth.
    Middle,
    /// Second fifth from the bottom.
    LowerMiddle,
    /// Lowest fifth.
    Bottom,
}

impl HeightZone {
    /// All zones, top first.
    pub const ALL: [HeightZone; 5] = [
        HeightZone::Top,
        HeightZone::UpperMiddle,
        HeightZone::Middle,
        HeightZone::LowerMiddle,
        HeightZone::Bottom,
    ];

    /// Name used in files: `top`, `upper-middle`, `middle`, `lower-middle`, `bottom`.
    pub fn name(self) -> &'static str {
        match self {
            HeightZone::Top => "top",
            HeightZone::UpperMiddle => "upper-middle",
            HeightZone::Middle => "middle",
            HeightZone::LowerMiddle => "lower-middle",
            HeightZone::Bottom => "bottom",
        }
    }

    /// Index from the bottom (bottom 0 … top 4).
    fn index_from_bottom(self) -> usize {
        4 - self as usize
    }
}

/// Class counts of one height zone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ZoneCounts {
    /// The zone.
    pub zone: HeightZone,
    /// Lower bound of the zone (m).
    pub z_min: f64,
    /// Upper bound of the zone (m).
    pub z_max: f64,
    /// Cracks per class in the zone.
    pub counts: ClassCounts,
}

/// Which fifth of [z_min, z_max] (m) the height `z` (m) falls in; clamped to the end zones.
/// Fails unless z_min < z_max are finite and z is finite.
pub fn height_zone(z: f64, z_min: f64, z_max: f64) -> Result<HeightZone> {
    check_extent(z_min, z_max)?;
    if !z.is_finite() {
        return Err(AnalysisError::NonFinite {
            what: "crack height",
            index: 0,
            value: z,
        });
    }
    // compare with the same boundaries z_min + k·h/5 that [`zone_counts`] reports
    let h = (z_max - z_min) / 5.0;
    let from_bottom = (1..5).filter(|&k| z >= z_min + k as f64 * h).count();
    Ok(HeightZone::ALL[4 - from_bottom])
}

fn check_extent(z_min: f64, z_max: f64) -> Result<()> {
    if z_min.is_finite() && z_max.is_finite() && z_min < z_max {
        Ok(())
    } else {
        Err(AnalysisError::InvalidInput(format!(
            "specimen extent [{z_min}, {z_max}] m must be finite with min < max"
        )))
    }
}

/// Class counts per height zone (top first) of cracks given as (height along the specimen
/// axis in m, class), over the specimen extent [z_min, z_max] (m); see the module
/// documentation for the zones.
pub fn zone_counts(
    cracks: &[(f64, CrackClass)],
    z_min: f64,
    z_max: f64,
) -> Result<[ZoneCounts; 5]> {
    check_extent(z_min, z_max)?;
    let h = (z_max - z_min) / 5.0;
    let mut out = HeightZone::ALL.map(|zone| {
        let k = zone.index_from_bottom() as f64;
        ZoneCounts {
            zone,
            z_min: z_min + k * h,
            z_max: if k == 4.0 {
                z_max
            } else {
                z_min + (k + 1.0) * h
            },
            counts: ClassCounts::default(),
        }
    });
    for (i, &(z, class)) in cracks.iter().enumerate() {
        let zone = height_zone(z, z_min, z_max).map_err(|e| match e {
            AnalysisError::NonFinite { what, value, .. } => AnalysisError::NonFinite {
                what,
                index: i,
                value,
            },
            other => other,
        })?;
        out[zone as usize].counts.add(class);
    }
    Ok(out)
}

/// The equal-area partition of the upper hemisphere (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct OrientationGrid {
    /// Number of colatitude rings (1–90).
    pub rings: usize,
    /// Longitude sectors of the polar cap; ring i has (2i + 1)·`sectors` (1–36).
    pub sectors: usize,
}

impl Default for OrientationGrid {
    /// 6 rings, 4 polar sectors: 144 cells of 2π/144 sr ≈ 0.0436 sr (≈ 12° × 12°).
    fn default() -> Self {
        Self {
            rings: 6,
            sectors: 4,
        }
    }
}

impl OrientationGrid {
    /// Checks 1 ≤ rings ≤ 90 and 1 ≤ sectors ≤ 36.
    pub fn validate(&self) -> Result<()> {
        if !(1..=90).contains(&self.rings) {
            return Err(AnalysisError::InvalidParameter {
                name: "rings",
                value: self.rings as f64,
                reason: "must lie in 1..=90",
            });
        }
        if !(1..=36).contains(&self.sectors) {
            return Err(AnalysisError::InvalidParameter {
                name: "sectors",
                value: self.sectors as f64,
                reason: "must lie in 1..=36",
            });
        }
        Ok(())
    }

    /// Number of sectors of ring `ring`.
    pub fn sectors_in_ring(&self, ring: usize) -> usize {
        (2 * ring + 1) * self.sectors
    }

    /// Total number of cells, rings²·sectors.
    pub fn cell_count(&self) -> usize {
        self.rings * self.rings * self.sectors
    }

    /// Solid angle of every cell (sr): 2π/(rings²·sectors).
    pub fn cell_solid_angle(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.cell_count() as f64
    }

    /// cos θ of ring boundary `i` (0 = pole, `rings` = equator): 1 − (i/rings)².
    pub fn ring_boundary_cos(&self, i: usize) -> f64 {
        let f = i as f64 / self.rings as f64;
        1.0 - f * f
    }

    /// The (ring, sector) cell of the axis `n` (any length > 0), or None for a zero or
    /// non-finite vector.
    pub fn cell_of(&self, n: [f64; 3]) -> Option<(usize, usize)> {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if !(len.is_finite() && len > 0.0) {
            return None;
        }
        let mut u = n.map(|c| c / len);
        let flip = u[2] < 0.0 || (u[2] == 0.0 && (u[1] < 0.0 || (u[1] == 0.0 && u[0] < 0.0)));
        if flip {
            u = u.map(|c| -c);
        }
        // 1 − cos θ = (i/rings)² at ring boundary i
        let one_minus_cos = (1.0 - u[2]).clamp(0.0, 1.0);
        let ring =
            ((self.rings as f64 * one_minus_cos.sqrt()).floor() as usize).min(self.rings - 1);
        let mut phi = u[1].atan2(u[0]);
        if phi < 0.0 {
            phi += 2.0 * std::f64::consts::PI;
        }
        let count = self.sectors_in_ring(ring);
        let sector =
            ((phi / (2.0 * std::f64::consts::PI) * count as f64).floor() as usize).min(count - 1);
        Some((ring, sector))
    }
}

/// One cell of the orientation distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrientationCell {
    /// Ring index (0 at the pole +z).
    pub ring: usize,
    /// Sector index within the ring (0 starts at +x, counter-clockwise seen from +z).
    pub sector: usize,
    /// Colatitude range θ (degrees from +z).
    pub colatitude_deg: [f64; 2],
    /// Longitude range φ (degrees from +x towards +y).
    pub azimuth_deg: [f64; 2],
    /// Unit axis at the cell's area centre (mid cos θ, mid φ).
    pub centre: [f64; 3],
    /// Solid angle (sr).
    pub solid_angle: f64,
    /// Number of crack normals in the cell.
    pub count: u64,
}

/// Counts of crack normals over an [`OrientationGrid`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrientationDistribution {
    /// The partition.
    pub grid: OrientationGrid,
    /// Cells, ring by ring from the pole, sectors in increasing φ.
    pub cells: Vec<OrientationCell>,
    /// Normals counted (the sum of the cell counts).
    pub total: u64,
    /// Zero or non-finite normals that were skipped.
    pub skipped: u64,
}

impl OrientationDistribution {
    /// Count density of each cell, count / (total · cell solid angle) (1/sr), in cell order;
    /// uniform axes give 1/(2π). All zero without normals.
    pub fn density(&self) -> Vec<f64> {
        let norm = self.total as f64 * self.grid.cell_solid_angle();
        self.cells
            .iter()
            .map(|c| {
                if norm > 0.0 {
                    c.count as f64 / norm
                } else {
                    0.0
                }
            })
            .collect()
    }
}

/// The orientation distribution of the crack normals `normals` over `grid`.
pub fn orientation_distribution(
    normals: &[[f64; 3]],
    grid: OrientationGrid,
) -> Result<OrientationDistribution> {
    grid.validate()?;
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut offsets = Vec::with_capacity(grid.rings);
    let mut cells = Vec::with_capacity(grid.cell_count());
    for ring in 0..grid.rings {
        offsets.push(cells.len());
        let (c_hi, c_lo) = (
            grid.ring_boundary_cos(ring),
            grid.ring_boundary_cos(ring + 1),
        );
        let count = grid.sectors_in_ring(ring);
        let dphi = two_pi / count as f64;
        let c_mid = 0.5 * (c_hi + c_lo);
        let s_mid = (1.0 - c_mid * c_mid).max(0.0).sqrt();
        for sector in 0..count {
            let (p0, p1) = (sector as f64 * dphi, (sector + 1) as f64 * dphi);
            let pm = 0.5 * (p0 + p1);
            cells.push(OrientationCell {
                ring,
                sector,
                colatitude_deg: [
                    c_hi.acos().to_degrees(),
                    c_lo.clamp(-1.0, 1.0).acos().to_degrees(),
                ],
                azimuth_deg: [p0.to_degrees(), p1.to_degrees()],
                centre: [s_mid * pm.cos(), s_mid * pm.sin(), c_mid],
                solid_angle: (c_hi - c_lo) * dphi,
                count: 0,
            });
        }
    }
    let (mut total, mut skipped) = (0u64, 0u64);
    for &n in normals {
        match grid.cell_of(n) {
            Some((ring, sector)) => {
                cells[offsets[ring] + sector].count += 1;
                total += 1;
            }
            None => skipped += 1,
        }
    }
    Ok(OrientationDistribution {
        grid,
        cells,
        total,
        skipped,
    })
}

/// Intra-grain cracks per mineral id (index = mineral id, length `minerals` or more if a
/// larger id occurs) and the number of inter-grain cracks, from (location, mineral of the
/// crack's first particle) pairs.
pub fn mineral_counts(cracks: &[(CrackLocation, u8)], minerals: usize) -> (Vec<u64>, u64) {
    let mut per = vec![0u64; minerals];
    let mut inter = 0;
    for &(loc, m) in cracks {
        match loc {
            CrackLocation::Intra => {
                let m = m as usize;
                if m >= per.len() {
                    per.resize(m + 1, 0);
                }
                per[m] += 1;
            }
            CrackLocation::Inter => inter += 1,
        }
    }
    (per, inter)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn classes_and_fractions() {
        let classes = [
            CrackClass::IntraTensile,
            CrackClass::IntraShear,
            CrackClass::IntraShear,
            CrackClass::InterTensile,
            CrackClass::InterShear,
            CrackClass::InterShear,
            CrackClass::InterShear,
            CrackClass::IntraShear,
        ];
        let c = ClassCounts::from_classes(classes);
        assert_eq!(
            (
                c.intra_tensile,
                c.intra_shear,
                c.inter_tensile,
                c.inter_shear
            ),
            (1, 3, 1, 3)
        );
        assert_eq!(c.total(), 8);
        assert_eq!(c.shear_fraction(), Some(0.75));
        assert_eq!(c.inter_fraction(), Some(0.5));
        assert_eq!(c.class_fraction(CrackClass::IntraTensile), Some(0.125));
        assert_eq!(ClassCounts::default().shear_fraction(), None);
        for k in CrackClass::ALL {
            assert_eq!(CrackClass::new(k.location(), k.mode()), k);
        }
        assert_eq!(CrackClass::InterShear.abbreviation(), "GBSC");
    }

    #[test]
    fn height_zones_are_fifths_from_the_top() {
        let (lo, hi) = (0.0, 0.1);
        let z = |x: f64| height_zone(x, lo, hi).unwrap();
        assert_eq!(z(0.099), HeightZone::Top);
        assert_eq!(z(0.1), HeightZone::Top);
        assert_eq!(z(0.08), HeightZone::Top);
        assert_eq!(z(0.079), HeightZone::UpperMiddle);
        assert_eq!(z(0.05), HeightZone::Middle);
        assert_eq!(z(0.03), HeightZone::LowerMiddle);
        assert_eq!(z(0.001), HeightZone::Bottom);
        assert_eq!(z(-0.01), HeightZone::Bottom);
        assert_eq!(z(0.2), HeightZone::Top);
        assert!(height_zone(0.0, 1.0, 1.0).is_err());
        assert!(height_zone(f64::NAN, 0.0, 1.0).is_err());

        let cracks = [
            (0.095, CrackClass::IntraTensile),
            (0.091, CrackClass::InterShear),
            (0.05, CrackClass::IntraShear),
            (0.01, CrackClass::InterTensile),
            (0.011, CrackClass::InterTensile),
        ];
        let zones = zone_counts(&cracks, lo, hi).unwrap();
        assert_eq!(zones.map(|z| z.zone), HeightZone::ALL);
        assert_eq!(zones.map(|z| z.counts.total()), [2, 0, 1, 0, 2]);
        assert_eq!(zones[4].counts.inter_tensile, 2);
        assert!((zones[0].z_min - 0.08).abs() < 1e-15 && zones[0].z_max == 0.1);
        assert!(zones[4].z_min == 0.0 && (zones[4].z_max - 0.02).abs() < 1e-15);
        let sum: u64 = zones.iter().map(|z| z.counts.total()).sum();
        assert_eq!(sum, cracks.len() as u64);
        let bad = [(f64::INFINITY, CrackClass::IntraShear)];
        assert!(matches!(
            zone_counts(&bad, lo, hi),
            Err(AnalysisError::NonFinite { index: 0, .. })
        ));
    }

    #[test]
    fn orientation_cells_have_equal_area() {
        for grid in [
            OrientationGrid::default(),
            OrientationGrid {
                rings: 1,
                sectors: 1,
            },
            OrientationGrid {
                rings: 9,
                sectors: 3,
            },
        ] {
            let d = orientation_distribution(&[], grid).unwrap();
            assert_eq!(d.cells.len(), grid.cell_count());
            let expect = grid.cell_solid_angle();
            let mut sum = 0.0;
            for c in &d.cells {
                assert!(
                    (c.solid_angle - expect).abs() < 1e-12,
                    "cell {:?}: {} sr, expected {expect}",
                    (c.ring, c.sector),
                    c.solid_angle
                );
                // the centre axis lies inside its own cell
                assert_eq!(grid.cell_of(c.centre), Some((c.ring, c.sector)));
                sum += c.solid_angle;
            }
            assert!((sum - 2.0 * std::f64::consts::PI).abs() < 1e-12);
            let last = d.cells.last().unwrap();
            assert!((last.colatitude_deg[1] - 90.0).abs() < 1e-12);
            assert!((last.azimuth_deg[1] - 360.0).abs() < 1e-9);
        }
    }

    #[test]
    fn orientation_counts_sum_and_axes_are_unsigned() {
        let grid = OrientationGrid::default();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 144_000;
        let mut normals: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                let g = |r: &mut ChaCha8Rng| -> f64 { StandardNormal.sample(r) };
                [g(&mut rng), g(&mut rng), g(&mut rng)]
            })
            .collect();
        normals.push([0.0, 0.0, 0.0]);
        normals.push([f64::NAN, 0.0, 1.0]);
        let d = orientation_distribution(&normals, grid).unwrap();
        assert_eq!(d.total, n as u64);
        assert_eq!(d.skipped, 2);
        assert_eq!(d.cells.iter().map(|c| c.count).sum::<u64>(), d.total);
        // uniform directions: every equal-area cell gets about n/144 = 1000 (σ ≈ 32)
        for c in &d.cells {
            assert!(
                (850..=1150).contains(&c.count),
                "cell {:?}: {}",
                (c.ring, c.sector),
                c.count
            );
        }
        let dens = d.density();
        let mean = dens.iter().sum::<f64>() / dens.len() as f64;
        assert!((mean - 1.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        // n and -n land in the same cell
        for v in [
            [0.3, -0.2, 0.9],
            [0.5, 0.5, -0.1],
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
        ] {
            assert_eq!(grid.cell_of(v), grid.cell_of(v.map(|c| -c)));
        }
        assert_eq!(grid.cell_of([0.0, 0.0, -2.0]).unwrap().0, 0);
        assert_eq!(grid.cell_of([1.0, 0.0, 0.0]).unwrap().0, grid.rings - 1);
        assert!(
            orientation_distribution(
                &[],
                OrientationGrid {
                    rings: 0,
                    sectors: 4
                }
            )
            .is_err()
        );
    }

    #[test]
    fn minerals() {
        let cracks = [
            (CrackLocation::Intra, 0),
            (CrackLocation::Intra, 2),
            (CrackLocation::Inter, 1),
            (CrackLocation::Intra, 2),
            (CrackLocation::Intra, 5),
        ];
        let (per, inter) = mineral_counts(&cracks, 4);
        assert_eq!(per, vec![1, 0, 2, 0, 0, 1]);
        assert_eq!(inter, 1);
    }
}
