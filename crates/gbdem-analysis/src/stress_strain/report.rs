//! All σci/σcd methods of physics.md §11 run side by side on one curve.
//!
//! §11 asks for every method to be reported together, each with its windows and
//! thresholds; this module bundles the configurations and the results so the lab-test
//! crate and the CLI make one call and print one table.

use serde::{Deserialize, Serialize};

use super::{
    CompressionCurve, CrackCountConfig, CrackCountParams, CrackVolumetricConfig,
    CrackVolumetricParams, ElasticProperties, ElasticWindow, LateralStrainConfig,
    LateralStrainParams, Peak, ThresholdEstimate, VolumetricReversalParams, crack_count_thresholds,
    crack_volumetric_ci, elastic_properties, lateral_strain_response_ci, volumetric_reversal_cd,
};
use crate::error::Result;

/// Configuration of every method; the defaults are those of the individual configs.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ThresholdConfig {
    /// Window for E and ν (also used by the crack-volumetric method).
    pub elastic: ElasticWindow,
    /// Crack-count fractions.
    pub crack_count: CrackCountConfig,
    /// Crack-volumetric tolerance.
    pub crack_volumetric: CrackVolumetricConfig,
    /// Lateral-strain-response line.
    pub lateral_strain: LateralStrainConfig,
}

/// Peak, elastic constants and every σci/σcd estimate of one curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThresholdReport {
    /// Peak (UCS).
    pub peak: Peak,
    /// Elastic constants from the elastic window.
    pub elastic: ElasticProperties,
    /// σci from the crack count.
    pub crack_count_ci: ThresholdEstimate<CrackCountParams>,
    /// σcd from the crack count.
    pub crack_count_cd: ThresholdEstimate<CrackCountParams>,
    /// σcd from the volumetric-strain reversal.
    pub volumetric_reversal_cd: ThresholdEstimate<VolumetricReversalParams>,
    /// σci from the crack volumetric strain (Martin & Chandler).
    pub crack_volumetric_ci: ThresholdEstimate<CrackVolumetricParams>,
    /// σci from the lateral strain response (Nicksiar & Martin).
    pub lateral_strain_ci: ThresholdEstimate<LateralStrainParams>,
}

/// Runs every method on `curve`. Errors: invalid curve or configuration, or an elastic
/// window with fewer than two samples (E and ν are needed by the crack-volumetric method).
pub fn crack_thresholds(
    curve: &CompressionCurve,
    config: &ThresholdConfig,
) -> Result<ThresholdReport> {
    let peak = curve.peak()?;
    let elastic = elastic_properties(curve, &config.elastic)?;
    let counts = crack_count_thresholds(curve, &config.crack_count)?;
    Ok(ThresholdReport {
        peak,
        elastic,
        crack_count_ci: counts.ci,
        crack_count_cd: counts.cd,
        volumetric_reversal_cd: volumetric_reversal_cd(curve)?,
        crack_volumetric_ci: crack_volumetric_ci(curve, &elastic, &config.crack_volumetric)?,
        lateral_strain_ci: lateral_strain_response_ci(curve, &config.lateral_strain)?,
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::*;

    #[test]
    fn all_methods_side_by_side() {
        // Lateral kinks at samples 65 (β = 0.1) and 85 (β = 0.5): σcd by reversal at
        // 17 MPa, LSR σci at 13 MPa, crack-volumetric σci at 13 + 1 = 14 MPa
        // (default 2 % tolerance); cracks from sample 60 (12 MPa).
        let mut c = curve(kinks(&[(strain(65), 0.1), (strain(85), 0.5)]));
        for (i, n) in c.crack_count.iter_mut().enumerate() {
            *n = if i < 60 { 0 } else { 20 * (i as u64 - 59) };
        }
        let r = crack_thresholds(&c, &ThresholdConfig::default()).unwrap();
        let close = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() < 1e-9 * b;
        assert_eq!(r.peak.index, PEAK);
        assert!((r.elastic.tangent_modulus / E - 1.0).abs() < 1e-9);
        assert!(close(r.volumetric_reversal_cd.stress(), 17.0e6));
        assert!(close(r.lateral_strain_ci.stress(), 13.0e6));
        assert!(close(r.crack_volumetric_ci.stress(), 14.0e6));
        // 820 cracks at peak: 1 % → 9 → sample 60; 30 % → 246 → sample 72.
        assert!(close(r.crack_count_ci.stress(), 12.0e6));
        assert!(close(r.crack_count_cd.stress(), 14.4e6));
    }
}
