//! σci from the crack volumetric strain (Martin & Chandler 1994; physics.md §11.2).
//!
//! Subtracting the elastic volumetric strain (1 − 2ν)σ/E from the measured ε_v leaves the
//! part due to cracks, ε_v^c. It is flat while the specimen is elastic and falls (dilates)
//! once new cracks open; σci is where it leaves the flat segment. The answer depends on E
//! and ν, so they are taken from a fixed elastic window ([`super::elastic_properties`]) and
//! reported.

use serde::{Deserialize, Serialize};

use super::{CompressionCurve, ElasticProperties, ThresholdEstimate, ThresholdPoint};
use crate::error::{AnalysisError, Result};

/// Settings of the crack-volumetric-strain method.
///
/// Default `tolerance_fraction = 0.02`: ε_v^c must fall more than 2 % of the peak elastic
/// volumetric strain (1 − 2ν)σ_peak/E below its flat level. That is far above round-off and
/// small-sample noise of a quasi-static DEM curve, yet biases σci upwards only by
/// 0.02·(1 − 2ν)σ_peak / |dε_v^c/dσ · E|, typically a few % of peak. Raise it for noisy
/// curves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CrackVolumetricConfig {
    /// Departure tolerance as a fraction of the peak elastic volumetric strain, > 0.
    pub tolerance_fraction: f64,
}

impl Default for CrackVolumetricConfig {
    fn default() -> Self {
        Self {
            tolerance_fraction: 0.02,
        }
    }
}

/// Quantities used by [`crack_volumetric_ci`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrackVolumetricParams {
    /// Young's modulus used (Pa), the tangent modulus of the elastic window.
    pub youngs_modulus: f64,
    /// Poisson's ratio used, from the elastic window.
    pub poisson_ratio: f64,
    /// Lower stress of the elastic window (Pa); the scan for σci starts at its first sample.
    pub window_stress_low: f64,
    /// Upper stress of the elastic window (Pa).
    pub window_stress_high: f64,
    /// Flat level of ε_v^c: its mean over the elastic-window samples.
    pub reference_level: f64,
    /// Peak elastic volumetric strain (1 − 2ν)σ_peak/E.
    pub peak_elastic_volumetric_strain: f64,
    /// Tolerance as a fraction of the peak elastic volumetric strain.
    pub tolerance_fraction: f64,
    /// Tolerance in strain: tolerance_fraction × peak elastic volumetric strain.
    pub tolerance_strain: f64,
}

/// Crack volumetric strain ε_v^c = ε_v − (1 − 2ν)σ_a/E per sample, for given E (Pa) and ν.
/// Errors: invalid curve, E not finite and > 0, or ν not finite.
pub fn crack_volumetric_strain(
    curve: &CompressionCurve,
    youngs_modulus: f64,
    poisson_ratio: f64,
) -> Result<Vec<f64>> {
    if !(youngs_modulus.is_finite() && youngs_modulus > 0.0) {
        return Err(AnalysisError::InvalidParameter {
            name: "youngs_modulus",
            value: youngs_modulus,
            reason: "must be finite and > 0 Pa",
        });
    }
    if !poisson_ratio.is_finite() {
        return Err(AnalysisError::InvalidParameter {
            name: "poisson_ratio",
            value: poisson_ratio,
            reason: "must be finite",
        });
    }
    let ev = curve.volumetric_strain()?;
    Ok(ev
        .iter()
        .zip(&curve.axial_stress)
        .map(|(v, s)| v - (1.0 - 2.0 * poisson_ratio) * s / youngs_modulus)
        .collect())
}

/// Martin & Chandler σci.
///
/// With E = `elastic.tangent_modulus` and ν = `elastic.poisson_ratio`, computes ε_v^c, takes
/// its flat level L as the mean over the elastic-window samples, and scans the samples from
/// the first window sample to the peak. σci is the stress where the dilatant departure
/// L − ε_v^c first exceeds the tolerance, linearly interpolated between the two samples
/// that bracket the crossing. Compactive departures (ε_v^c above L, e.g. crack closure) are
/// ignored.
///
/// Not found when ε_v^c stays within tolerance up to the peak, or when (1 − 2ν) ≤ 0.
/// Errors: invalid curve, elastic properties or tolerance.
pub fn crack_volumetric_ci(
    curve: &CompressionCurve,
    elastic: &ElasticProperties,
    config: &CrackVolumetricConfig,
) -> Result<ThresholdEstimate<CrackVolumetricParams>> {
    let tf = config.tolerance_fraction;
    if !(tf.is_finite() && tf > 0.0) {
        return Err(AnalysisError::InvalidParameter {
            name: "tolerance_fraction",
            value: tf,
            reason: "must be finite and > 0",
        });
    }
    let peak = curve.peak()?;
    let e = elastic.tangent_modulus;
    let nu = elastic.poisson_ratio;
    let evc = crack_volumetric_strain(curve, e, nu)?;
    let w = &elastic.window;
    if w.last_index >= curve.len() || w.first_index > w.last_index {
        return Err(AnalysisError::InvalidInput(
            "elastic window indices do not fit this curve".to_string(),
        ));
    }
    let window: Vec<usize> = w.indices(curve).collect();
    if window.is_empty() {
        return Err(AnalysisError::InvalidInput(
            "no sample of this curve lies in the elastic window".to_string(),
        ));
    }
    let level = window.iter().map(|&i| evc[i]).sum::<f64>() / window.len() as f64;
    let peak_elastic = (1.0 - 2.0 * nu) * peak.stress / e;
    let tolerance_strain = tf * peak_elastic;
    let params = CrackVolumetricParams {
        youngs_modulus: e,
        poisson_ratio: nu,
        window_stress_low: w.stress_low,
        window_stress_high: w.stress_high,
        reference_level: level,
        peak_elastic_volumetric_strain: peak_elastic,
        tolerance_fraction: tf,
        tolerance_strain,
    };
    if peak_elastic <= 0.0 {
        return Ok(ThresholdEstimate::not_found(
            "1 - 2ν <= 0: no elastic volumetric strain to scale the tolerance",
            params,
        ));
    }
    let start = window[0];
    let departure = |i: usize| level - evc[i];
    for i in start..=peak.index {
        let d = departure(i);
        if d > tolerance_strain {
            if i == start {
                return Ok(ThresholdEstimate::found(curve.point_at(i, &peak), params));
            }
            let d0 = departure(i - 1);
            let f = (tolerance_strain - d0) / (d - d0);
            let lerp = |v: &[f64]| v[i - 1] + f * (v[i] - v[i - 1]);
            let stress = lerp(&curve.axial_stress);
            let point = ThresholdPoint {
                stress,
                axial_strain: lerp(&curve.axial_strain),
                index: i,
                fraction_of_peak: stress / peak.stress,
            };
            return Ok(ThresholdEstimate::found(point, params));
        }
    }
    Ok(ThresholdEstimate::not_found(
        "crack volumetric strain stays within tolerance of its flat level up to the peak",
        params,
    ))
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::super::{ElasticWindow, elastic_properties};
    use super::*;

    #[test]
    fn departure_at_known_stress() {
        // Kink at sample 65 (13 MPa), above the [8, 12] MPa window, so E and ν are exact.
        // Beyond it ε_v^c = −2β(ε_a − ε*) = −2β(σ − σ*)/E. With tolerance t·(1 − 2ν)σ_p/E
        // the crossing is at σ = σ* + t(1 − 2ν)σ_p/(2β).
        let beta = 0.1;
        let c = curve(kinks(&[(strain(65), beta)]));
        let el = elastic_properties(&c, &ElasticWindow::default()).unwrap();
        assert!((el.tangent_modulus / E - 1.0).abs() < 1e-9);
        assert!((el.poisson_ratio / NU - 1.0).abs() < 1e-9);
        let sp = 20.0e6;
        for t in [0.02, 0.05] {
            let cfg = CrackVolumetricConfig {
                tolerance_fraction: t,
            };
            let r = crack_volumetric_ci(&c, &el, &cfg).unwrap();
            let expected = 13.0e6 + t * (1.0 - 2.0 * NU) * sp / (2.0 * beta);
            let p = r.point().unwrap();
            assert!(
                (p.stress - expected).abs() < 1e-9 * expected,
                "{} vs {expected}",
                p.stress
            );
            assert!((p.axial_strain - expected / E).abs() < 1e-9 * expected / E);
            assert!(r.params.reference_level.abs() < 1e-15);
            assert!((r.params.peak_elastic_volumetric_strain - 0.5 * sp / E).abs() < 1e-15);
        }
    }

    #[test]
    fn series_and_not_found() {
        let c = curve(|_| 0.0);
        let evc = crack_volumetric_strain(&c, E, NU).unwrap();
        // Zero on the elastic part; post-peak softening is not elastic.
        assert!(evc[..=PEAK].iter().all(|v| v.abs() < 1e-15));
        assert!(evc[PEAK + 1] > 0.0);
        let el = elastic_properties(&c, &ElasticWindow::default()).unwrap();
        let r = crack_volumetric_ci(&c, &el, &CrackVolumetricConfig::default()).unwrap();
        assert!(r.stress().is_none());
        assert!(crack_volumetric_strain(&c, 0.0, NU).is_err());
        let bad = CrackVolumetricConfig {
            tolerance_fraction: -1.0,
        };
        assert!(crack_volumetric_ci(&c, &el, &bad).is_err());
    }
}
