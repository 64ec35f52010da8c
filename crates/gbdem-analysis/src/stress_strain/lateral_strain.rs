//! σci from the lateral strain response (Nicksiar & Martin 2012; physics.md §11.3).
//!
//! Lateral strain is the measurement most sensitive to axial microcracks. Draw a straight
//! reference line of ε_r against σ_a from the start of loading to an end point (σcd by
//! default); the measured curve bows away from that chord once cracks open, and σci is the
//! stress of the largest difference. No elastic constants are needed.

use serde::{Deserialize, Serialize};

use super::{CompressionCurve, ThresholdEstimate, volumetric_reversal_cd};
use crate::error::{AnalysisError, Result};

/// End point of the LSR reference line.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum LsrEndPoint {
    /// σcd from the volumetric-strain reversal, or the peak when there is no reversal
    /// (default; the basis actually used is reported).
    #[default]
    ReversalOrPeak,
    /// The peak stress.
    Peak,
    /// The first pre-peak sample whose stress reaches this value (Pa).
    Stress(f64),
}

/// Which end point was actually used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LsrEndBasis {
    /// Volumetric-strain reversal (σcd).
    VolumetricReversal,
    /// Peak stress.
    Peak,
    /// The stress given in [`LsrEndPoint::Stress`].
    GivenStress,
}

/// Settings of the lateral-strain-response method.
///
/// `min_relative_difference` (default 10⁻⁶): the largest difference must exceed this
/// fraction of the lateral-strain change along the line, otherwise the curve is taken as
/// linear (round-off only) and no σci is reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LateralStrainConfig {
    /// End point of the reference line.
    pub end_point: LsrEndPoint,
    /// Minimum difference, relative to |ε_r(end) − ε_r(start)|, for a σci to be reported.
    pub min_relative_difference: f64,
}

impl Default for LateralStrainConfig {
    fn default() -> Self {
        Self {
            end_point: LsrEndPoint::default(),
            min_relative_difference: 1e-6,
        }
    }
}

/// Quantities used by [`lateral_strain_response_ci`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LateralStrainParams {
    /// Stress at the start of the line, the first sample (Pa).
    pub start_stress: f64,
    /// Lateral strain at the start of the line.
    pub start_lateral_strain: f64,
    /// Stress at the end of the line (Pa).
    pub end_stress: f64,
    /// Lateral strain at the end of the line.
    pub end_lateral_strain: f64,
    /// Sample index of the end of the line.
    pub end_index: usize,
    /// Which end point was used.
    pub end_basis: LsrEndBasis,
    /// Largest difference ε_r(measured) − ε_r(line) found (strain); 0 if none was computed.
    pub max_difference: f64,
}

/// Nicksiar & Martin σci: the stress of the sample (between the first sample and the end
/// point, exclusive) where ε_r(measured) − ε_r(line) is largest. The difference is positive
/// where the measured curve lies above the chord, i.e. expands less than the line, which is
/// the case before cracking accelerates lateral expansion; no interpolation.
///
/// Not found when the end point is not after the start, when `Stress(σ)` is never reached
/// before the peak, or when the largest difference is below `min_relative_difference`.
/// Errors: invalid curve or configuration.
pub fn lateral_strain_response_ci(
    curve: &CompressionCurve,
    config: &LateralStrainConfig,
) -> Result<ThresholdEstimate<LateralStrainParams>> {
    let tol = config.min_relative_difference;
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(AnalysisError::InvalidParameter {
            name: "min_relative_difference",
            value: tol,
            reason: "must be finite and >= 0",
        });
    }
    let peak = curve.peak()?;
    let (end, basis, missing) = match config.end_point {
        LsrEndPoint::Peak => (peak.index, LsrEndBasis::Peak, None),
        LsrEndPoint::ReversalOrPeak => match volumetric_reversal_cd(curve)?.point() {
            Some(p) => (p.index, LsrEndBasis::VolumetricReversal, None),
            None => (peak.index, LsrEndBasis::Peak, None),
        },
        LsrEndPoint::Stress(s) => {
            if !s.is_finite() {
                return Err(AnalysisError::InvalidParameter {
                    name: "end_point stress",
                    value: s,
                    reason: "must be finite",
                });
            }
            match (0..=peak.index).find(|&i| curve.axial_stress[i] >= s) {
                Some(i) => (i, LsrEndBasis::GivenStress, None),
                None => (
                    peak.index,
                    LsrEndBasis::GivenStress,
                    Some(format!("end stress {s} Pa is not reached before the peak")),
                ),
            }
        }
    };
    let (s0, r0) = (curve.axial_stress[0], curve.lateral_strain[0]);
    let (s1, r1) = (curve.axial_stress[end], curve.lateral_strain[end]);
    let mut params = LateralStrainParams {
        start_stress: s0,
        start_lateral_strain: r0,
        end_stress: s1,
        end_lateral_strain: r1,
        end_index: end,
        end_basis: basis,
        max_difference: 0.0,
    };
    if let Some(reason) = missing {
        return Ok(ThresholdEstimate::not_found(reason, params));
    }
    if end < 2 || s1 <= s0 {
        return Ok(ThresholdEstimate::not_found(
            "the reference line needs an end point above the start stress with samples between",
            params,
        ));
    }
    let slope = (r1 - r0) / (s1 - s0);
    let mut best: Option<(usize, f64)> = None;
    for i in 1..end {
        let d = curve.lateral_strain[i] - (r0 + slope * (curve.axial_stress[i] - s0));
        if best.is_none_or(|(_, b)| d > b) {
            best = Some((i, d));
        }
    }
    let Some((i, d)) = best else {
        return Ok(ThresholdEstimate::not_found(
            "no samples inside the line",
            params,
        ));
    };
    params.max_difference = d;
    if d <= tol * (r1 - r0).abs() {
        return Ok(ThresholdEstimate::not_found(
            "lateral strain is linear in stress up to the end point (no departure)",
            params,
        ));
    }
    Ok(ThresholdEstimate::found(curve.point_at(i, &peak), params))
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::*;

    /// Kinks at sample 40 (β = 0.1, still compacting) and sample 80 (β = 0.5, dilating):
    /// σci = 8 MPa, σcd (reversal) = 16 MPa.
    fn three_stage() -> CompressionCurve {
        curve(kinks(&[(strain(40), 0.1), (strain(80), 0.5)]))
    }

    #[test]
    fn kink_on_a_sample_is_found_exactly() {
        let c = three_stage();
        let r = lateral_strain_response_ci(&c, &LateralStrainConfig::default()).unwrap();
        assert_eq!(r.params.end_basis, LsrEndBasis::VolumetricReversal);
        assert_eq!(r.params.end_index, 80);
        let p = r.point().unwrap();
        assert_eq!(p.index, 40);
        assert!((p.stress - 8.0e6).abs() < 1e-9 * 8.0e6);
        // Line slope in strain: ε_r(80)/ε_a(80) = −0.3, so the difference at the kink is
        // (−0.25 + 0.3)·ε_a(40).
        assert!((r.params.max_difference - 0.05 * strain(40)).abs() < 1e-15);
        // With the line drawn to the peak instead (ε_r(100)/ε_a(100) = −0.41), the
        // difference keeps growing between the kinks and the maximum moves to the σcd kink:
        // this is why the default end point is σcd.
        let cfg = LateralStrainConfig {
            end_point: LsrEndPoint::Peak,
            ..LateralStrainConfig::default()
        };
        let r = lateral_strain_response_ci(&c, &cfg).unwrap();
        assert_eq!(r.params.end_basis, LsrEndBasis::Peak);
        assert_eq!(r.params.end_index, PEAK);
        assert_eq!(r.point().unwrap().index, 80);
        // A given end stress of 15.1 MPa ends the line at sample 76 (15.2 MPa); the chord
        // slope −0.226/0.76 still puts the maximum at the first kink.
        let cfg = LateralStrainConfig {
            end_point: LsrEndPoint::Stress(15.1e6),
            ..LateralStrainConfig::default()
        };
        let r = lateral_strain_response_ci(&c, &cfg).unwrap();
        assert_eq!(r.params.end_basis, LsrEndBasis::GivenStress);
        assert_eq!(r.params.end_index, 76);
        assert_eq!(r.point().unwrap().index, 40);
    }

    #[test]
    fn kink_between_samples_within_one_step() {
        // Kink at ε_a = 0.4055e-3 (8.11 MPa): the answer is a neighbouring sample, within
        // one stress step (0.2 MPa).
        let c = curve(kinks(&[(0.4055e-3, 0.1), (strain(80), 0.5)]));
        let r = lateral_strain_response_ci(&c, &LateralStrainConfig::default()).unwrap();
        let s = r.stress().unwrap();
        assert!((s - 8.11e6).abs() <= 0.2e6, "{s}");
    }

    #[test]
    fn linear_and_unreachable_end() {
        let c = curve(|_| 0.0);
        let r = lateral_strain_response_ci(&c, &LateralStrainConfig::default()).unwrap();
        assert_eq!(r.params.end_basis, LsrEndBasis::Peak);
        assert!(r.stress().is_none());
        let cfg = LateralStrainConfig {
            end_point: LsrEndPoint::Stress(30.0e6),
            ..LateralStrainConfig::default()
        };
        let r = lateral_strain_response_ci(&three_stage(), &cfg).unwrap();
        assert!(r.stress().is_none());
        let bad = LateralStrainConfig {
            min_relative_difference: f64::NAN,
            ..LateralStrainConfig::default()
        };
        assert!(lateral_strain_response_ci(&c, &bad).is_err());
    }
}
