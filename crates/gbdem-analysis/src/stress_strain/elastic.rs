//! Young's modulus and Poisson's ratio of a compression curve (physics.md §8.1, §13).
//!
//! Moduli are taken around a fixed fraction of the peak stress (ISRM's "tangent modulus at
//! 50 % of UCS"), so that they are comparable between specimens of different strength and
//! can be fed to the crack-volumetric-strain method (§11.2).

use serde::{Deserialize, Serialize};

use super::{CompressionCurve, Peak};
use crate::error::{AnalysisError, Result, check_range};
use crate::fit::linear_fit;

/// The stress window used for the elastic constants, as fractions of the peak stress.
///
/// Default: centre 0.5 and half-width 0.1, i.e. the pre-peak samples with stress in
/// [40 %, 60 %] of peak. 50 % is the ISRM tangent-modulus level; ±10 % gives enough
/// samples for a stable slope on a typical DEM curve while staying on the near-linear part
/// (in brittle DEM specimens σci ≈ 0.4–0.5 UCS, so the upper part of the window can already
/// see a little cracking: narrow the window or lower the centre if that matters).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ElasticWindow {
    /// Window centre as a fraction of peak stress; also the level of the secant modulus.
    pub centre_fraction: f64,
    /// Half-width of the window as a fraction of peak stress.
    pub half_width_fraction: f64,
}

impl Default for ElasticWindow {
    fn default() -> Self {
        Self {
            centre_fraction: 0.5,
            half_width_fraction: 0.1,
        }
    }
}

impl ElasticWindow {
    /// Checks 0 < centre < 1, half-width > 0 and that the window stays inside [0, 1].
    pub fn validate(&self) -> Result<()> {
        check_range(
            "centre_fraction",
            self.centre_fraction,
            f64::MIN_POSITIVE,
            1.0 - f64::EPSILON,
            "must lie in (0, 1)",
        )?;
        check_range(
            "half_width_fraction",
            self.half_width_fraction,
            f64::MIN_POSITIVE,
            1.0,
            "must lie in (0, 1]",
        )?;
        let (lo, hi) = (
            self.centre_fraction - self.half_width_fraction,
            self.centre_fraction + self.half_width_fraction,
        );
        if lo < 0.0 || hi > 1.0 {
            return Err(AnalysisError::InvalidParameter {
                name: "half_width_fraction",
                value: self.half_width_fraction,
                reason: "the window centre ± half-width must stay within [0, 1] of peak",
            });
        }
        Ok(())
    }
}

/// The window actually used, in stresses and sample indices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElasticWindowUsed {
    /// The requested window.
    pub window: ElasticWindow,
    /// Lower window stress (Pa).
    pub stress_low: f64,
    /// Upper window stress (Pa).
    pub stress_high: f64,
    /// First sample index in the window.
    pub first_index: usize,
    /// Last sample index in the window (≤ peak index).
    pub last_index: usize,
    /// Number of samples in the window.
    pub n_points: usize,
}

impl ElasticWindowUsed {
    /// Indices of the samples in the window: first..=last with stress in [low, high].
    pub(crate) fn indices<'a>(
        &'a self,
        curve: &'a CompressionCurve,
    ) -> impl Iterator<Item = usize> + 'a {
        (self.first_index..=self.last_index).filter(move |&i| {
            let s = curve.axial_stress[i];
            s >= self.stress_low && s <= self.stress_high
        })
    }
}

/// Elastic constants of a compression curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElasticProperties {
    /// Tangent Young's modulus (Pa): least-squares slope of σ_a against ε_a over the window.
    pub tangent_modulus: f64,
    /// R² of the tangent-modulus line.
    pub tangent_r_squared: f64,
    /// Secant Young's modulus (Pa): σ/ε_a at the first pre-peak point where the stress
    /// reaches `centre_fraction` × peak (linearly interpolated between samples), measured
    /// from the origin (0, 0).
    pub secant_modulus: f64,
    /// Poisson's ratio ν = −Δε_r/Δε_a: minus the least-squares slope of ε_r against ε_a over
    /// the window.
    pub poisson_ratio: f64,
    /// R² of the lateral-strain line.
    pub poisson_r_squared: f64,
    /// The window used.
    pub window: ElasticWindowUsed,
}

/// Tangent and secant Young's modulus and Poisson's ratio around `window.centre_fraction`
/// of the peak stress, from the pre-peak samples (index ≤ peak index) only.
///
/// Errors: invalid curve or window, fewer than two samples with distinct strain in the
/// window, or a non-positive secant strain.
pub fn elastic_properties(
    curve: &CompressionCurve,
    window: &ElasticWindow,
) -> Result<ElasticProperties> {
    window.validate()?;
    let peak = curve.peak()?;
    let used = window_used(curve, &peak, window)?;
    let idx: Vec<usize> = used.indices(curve).collect();
    let ea: Vec<f64> = idx.iter().map(|&i| curve.axial_strain[i]).collect();
    let sa: Vec<f64> = idx.iter().map(|&i| curve.axial_stress[i]).collect();
    let er: Vec<f64> = idx.iter().map(|&i| curve.lateral_strain[i]).collect();
    let tangent = linear_fit(&ea, &sa)?;
    let lateral = linear_fit(&ea, &er)?;

    let target = window.centre_fraction * peak.stress;
    let k = (0..=peak.index)
        .find(|&i| curve.axial_stress[i] >= target)
        .unwrap_or(peak.index);
    let strain = if k == 0 {
        curve.axial_strain[0]
    } else {
        let (s0, s1) = (curve.axial_stress[k - 1], curve.axial_stress[k]);
        let (e0, e1) = (curve.axial_strain[k - 1], curve.axial_strain[k]);
        e0 + (target - s0) / (s1 - s0) * (e1 - e0)
    };
    if strain <= 0.0 {
        return Err(AnalysisError::NonPhysical(format!(
            "axial strain {strain} at {target} Pa is not positive; no secant modulus"
        )));
    }
    Ok(ElasticProperties {
        tangent_modulus: tangent.slope,
        tangent_r_squared: tangent.r_squared,
        secant_modulus: target / strain,
        poisson_ratio: -lateral.slope,
        poisson_r_squared: lateral.r_squared,
        window: used,
    })
}

fn window_used(
    curve: &CompressionCurve,
    peak: &Peak,
    window: &ElasticWindow,
) -> Result<ElasticWindowUsed> {
    let stress_low = (window.centre_fraction - window.half_width_fraction) * peak.stress;
    let stress_high = (window.centre_fraction + window.half_width_fraction) * peak.stress;
    let inside: Vec<usize> = (0..=peak.index)
        .filter(|&i| {
            let s = curve.axial_stress[i];
            s >= stress_low && s <= stress_high
        })
        .collect();
    let (Some(&first_index), Some(&last_index)) = (inside.first(), inside.last()) else {
        return Err(AnalysisError::TooFewPoints {
            what: "elastic window samples",
            needed: 2,
            got: 0,
        });
    };
    if inside.len() < 2 {
        return Err(AnalysisError::TooFewPoints {
            what: "elastic window samples",
            needed: 2,
            got: inside.len(),
        });
    }
    Ok(ElasticWindowUsed {
        window: *window,
        stress_low,
        stress_high,
        first_index,
        last_index,
        n_points: inside.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn linear_elastic_constants_exact() {
        let c = curve(|_| 0.0);
        let p = elastic_properties(&c, &ElasticWindow::default()).unwrap();
        assert!(rel(p.tangent_modulus, E) < 1e-9, "{}", p.tangent_modulus);
        assert!(rel(p.secant_modulus, E) < 1e-9, "{}", p.secant_modulus);
        assert!(rel(p.poisson_ratio, NU) < 1e-9, "{}", p.poisson_ratio);
        assert!((p.tangent_r_squared - 1.0).abs() < 1e-12);
        // Window [8, 12] MPa: samples 40..=60 (boundary samples may fall either side by
        // round-off).
        assert!((39..=41).contains(&p.window.first_index));
        assert!((59..=61).contains(&p.window.last_index));
        assert!((19..=21).contains(&p.window.n_points));
        assert!((p.window.stress_low - 8.0e6).abs() < 1e-3);
    }

    #[test]
    fn secant_differs_from_tangent_with_offset() {
        // Seating: strain offset ε0 at zero stress → secant E = σ/(ε0 + σ/E), tangent E.
        let mut c = curve(|_| 0.0);
        let e0 = 1.0e-4;
        for e in &mut c.axial_strain {
            *e += e0;
        }
        let p = elastic_properties(&c, &ElasticWindow::default()).unwrap();
        assert!(rel(p.tangent_modulus, E) < 1e-9);
        let s = 10.0e6;
        assert!(rel(p.secant_modulus, s / (e0 + s / E)) < 1e-9);
        assert!(rel(p.poisson_ratio, NU) < 1e-9);
    }

    #[test]
    fn secant_is_interpolated() {
        // Centre 0.505 → 10.1 MPa, between samples 50 and 51: on a linear curve the
        // interpolated secant is still E.
        let c = curve(|_| 0.0);
        let w = ElasticWindow {
            centre_fraction: 0.505,
            half_width_fraction: 0.1,
        };
        let p = elastic_properties(&c, &w).unwrap();
        assert!(rel(p.secant_modulus, E) < 1e-9);
    }

    #[test]
    fn window_errors() {
        let c = curve(|_| 0.0);
        let bad = ElasticWindow {
            centre_fraction: 0.95,
            half_width_fraction: 0.1,
        };
        assert!(elastic_properties(&c, &bad).is_err());
        let narrow = ElasticWindow {
            centre_fraction: 0.5,
            half_width_fraction: 1e-6,
        };
        assert!(matches!(
            elastic_properties(&c, &narrow),
            Err(AnalysisError::TooFewPoints { .. })
        ));
    }
}
