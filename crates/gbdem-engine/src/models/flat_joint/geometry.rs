//! The element geometry of a flat joint: the layout of rings and sectors and the area moments
//! of one element.

use super::params::{FlatJointParams, MAX_SECTORS};

/// The element layout of one joint: its ring width and the sector angles' sines and cosines,
/// computed once and shared by all rings (an update builds it once, not once per element).
/// [`Layout::element`] gives bitwise the same geometry as [`ElementGeometry::sector`].
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    nal: usize,
    dr: f64,
    da: f64,
    /// (sin αk, cos αk, sin 2αk) for the sector boundaries αk = k·2π/N_α, k = 0..=N_α.
    trig: [(f64, f64, f64); MAX_SECTORS as usize + 1],
}

impl Layout {
    /// The layout of a joint with parameters `p` (a layout that passes
    /// [`check_layout`](super::check_layout)).
    #[inline]
    pub fn new(p: &FlatJointParams) -> Self {
        let nal = p.nal as usize;
        let da = std::f64::consts::TAU / nal as f64;
        let mut trig = [(0.0, 0.0, 0.0); MAX_SECTORS as usize + 1];
        for (k, t) in trig.iter_mut().enumerate().take(nal + 1) {
            let a = k as f64 * da;
            let (s, c) = a.sin_cos();
            *t = (s, c, (2.0 * a).sin());
        }
        Self {
            nal,
            dr: p.radius / p.nr as f64,
            da,
            trig,
        }
    }

    /// Geometry of element `e` (ring `e / N_α`, sector `e % N_α`).
    #[inline]
    pub fn element(&self, e: usize) -> ElementGeometry {
        let (ring, sector) = (e / self.nal, e % self.nal);
        ElementGeometry::sector_with(
            ring as f64 * self.dr,
            (ring + 1) as f64 * self.dr,
            sector as f64 * self.da,
            (sector + 1) as f64 * self.da,
            self.trig[sector],
            self.trig[sector + 1],
        )
    }
}

/// An annular sector r1 ≤ r ≤ r2, α1 ≤ α ≤ α2 of the interface, in the joint's in-plane frame
/// (s along the joint's reference axis, t = n × s; α measured from s towards t), with its area
/// moments about the disc centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementGeometry {
    /// Inner radius r1 (m).
    pub r1: f64,
    /// Outer radius r2 (m).
    pub r2: f64,
    /// First angle α1 (rad).
    pub a1: f64,
    /// Last angle α2 (rad).
    pub a2: f64,
    /// Area Ae (m²).
    pub area: f64,
    /// First moments (∫s dA, ∫t dA) (m³).
    pub first: [f64; 2],
    /// Second moments (∫s² dA, ∫t² dA, ∫st dA) about the disc centre (m⁴).
    pub second: [f64; 3],
    /// (sin α1, cos α1, sin α2, cos α2).
    trig: [f64; 4],
}

impl ElementGeometry {
    /// The sector r1 ≤ r ≤ r2, α1 ≤ α ≤ α2 (m, rad).
    pub fn sector(r1: f64, r2: f64, a1: f64, a2: f64) -> Self {
        let (s1, c1) = a1.sin_cos();
        let (s2, c2) = a2.sin_cos();
        Self::sector_with(
            r1,
            r2,
            a1,
            a2,
            (s1, c1, (2.0 * a1).sin()),
            (s2, c2, (2.0 * a2).sin()),
        )
    }

    /// [`ElementGeometry::sector`] with (sin α, cos α, sin 2α) of both angles given.
    #[inline]
    fn sector_with(
        r1: f64,
        r2: f64,
        a1: f64,
        a2: f64,
        (s1, c1, s21): (f64, f64, f64),
        (s2, c2, s22): (f64, f64, f64),
    ) -> Self {
        let da = a2 - a1;
        let area = 0.5 * da * (r2 * r2 - r1 * r1);
        let k3 = (r2.powi(3) - r1.powi(3)) / 3.0;
        let k4 = (r2.powi(4) - r1.powi(4)) / 4.0;
        Self {
            r1,
            r2,
            a1,
            a2,
            trig: [s1, c1, s2, c2],
            area,
            first: [k3 * (s2 - s1), k3 * (c1 - c2)],
            second: [
                k4 * (0.5 * da + 0.25 * (s22 - s21)),
                k4 * (0.5 * da - 0.25 * (s22 - s21)),
                k4 * 0.5 * (s2 * s2 - s1 * s1),
            ],
        }
    }

    /// Centroid (s, t) (m).
    #[inline(always)]
    pub fn centroid(&self) -> [f64; 2] {
        [self.first[0] / self.area, self.first[1] / self.area]
    }

    /// Smallest and largest value of w·p over the element, for the in-plane vector w = (ws, wt).
    #[inline]
    pub(super) fn range_of_linear(&self, ws: f64, wt: f64) -> (f64, f64) {
        let [s1, c1, s2, c2] = self.trig;
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for r in [self.r1, self.r2] {
            for (c, s) in [(c1, s1), (c2, s2)] {
                let v = r * (ws * c + wt * s);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        let mag = (ws * ws + wt * wt).sqrt();
        if mag > 0.0 {
            let beta = wt.atan2(ws);
            let span = self.a2 - self.a1;
            let inside = |angle: f64| (angle - self.a1).rem_euclid(std::f64::consts::TAU) <= span;
            if inside(beta) {
                hi = hi.max(self.r2 * mag);
            }
            if inside(beta + std::f64::consts::PI) {
                lo = lo.min(-self.r2 * mag);
            }
        }
        (lo, hi)
    }
}

impl FlatJointParams {
    /// Geometry of element `e` (ring `e / N_α`, sector `e % N_α`).
    pub fn element(&self, e: usize) -> ElementGeometry {
        Layout::new(self).element(e)
    }
}
