//! σci and σcd from the cumulative crack count (physics.md §11.4).
//!
//! In DEM every bond break is counted, so the simplest objective thresholds are the
//! stresses at which the cumulative count first reaches given fractions of the count at
//! peak. The fractions are author-dependent, so they are parameters and are reported.

use serde::{Deserialize, Serialize};

use super::{CompressionCurve, ThresholdEstimate};
use crate::error::{AnalysisError, Result};

/// Fractions of the crack count at peak that define σci and σcd.
///
/// Defaults: `ci_fraction = 0.01` (1 % of the peak count, the common DEM choice quoted in
/// §11.4) and `cd_fraction = 0.3`. σcd is defined here by a count fraction rather than by
/// "onset of accelerating crack rate": a rate needs a numerical derivative of a noisy step
/// function and a smoothing choice, whereas a fraction is objective and reproducible. 0.3 is
/// a heuristic default taken from no source: calibrate it against the volumetric-reversal
/// σcd (typically 0.7–0.85 UCS, §11.5) of your own runs. Always report the fraction with
/// the value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CrackCountConfig {
    /// Fraction of the peak crack count that defines σci, in (0, 1].
    pub ci_fraction: f64,
    /// Fraction of the peak crack count that defines σcd, in (0, 1].
    pub cd_fraction: f64,
}

impl Default for CrackCountConfig {
    fn default() -> Self {
        Self {
            ci_fraction: 0.01,
            cd_fraction: 0.3,
        }
    }
}

/// Parameters of one crack-count threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrackCountParams {
    /// Fraction of the peak count used.
    pub fraction: f64,
    /// Cumulative crack count at the peak sample.
    pub count_at_peak: u64,
    /// Count that had to be reached: the smallest integer ≥ fraction × count_at_peak, at
    /// least 1.
    pub threshold_count: u64,
}

/// σci and σcd by the crack-count method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrackCountThresholds {
    /// σci: first sample whose cumulative count reaches `ci_fraction` of the peak count.
    pub ci: ThresholdEstimate<CrackCountParams>,
    /// σcd: first sample whose cumulative count reaches `cd_fraction` of the peak count.
    pub cd: ThresholdEstimate<CrackCountParams>,
}

/// Crack-count σci and σcd: the stress at the first sample (no interpolation: counts are
/// steps) up to the peak whose cumulative crack count is ≥ the threshold count. Not found
/// when no crack forms before the peak. Errors: invalid curve or fractions outside (0, 1].
pub fn crack_count_thresholds(
    curve: &CompressionCurve,
    config: &CrackCountConfig,
) -> Result<CrackCountThresholds> {
    for (name, f) in [
        ("ci_fraction", config.ci_fraction),
        ("cd_fraction", config.cd_fraction),
    ] {
        if !(f.is_finite() && f > 0.0 && f <= 1.0) {
            return Err(AnalysisError::InvalidParameter {
                name,
                value: f,
                reason: "must lie in (0, 1]",
            });
        }
    }
    let peak = curve.peak()?;
    let count_at_peak = curve.crack_count[peak.index];
    let one = |fraction: f64| {
        // Guard against 0.3 × 1000 = 300.00000000000006 rounding up to 301.
        let threshold_count = ((fraction * count_at_peak as f64) - 1e-9).ceil().max(1.0) as u64;
        let params = CrackCountParams {
            fraction,
            count_at_peak,
            threshold_count,
        };
        if count_at_peak == 0 {
            return ThresholdEstimate::not_found("no cracks before the peak", params);
        }
        match (0..=peak.index).find(|&i| curve.crack_count[i] >= threshold_count) {
            Some(i) => ThresholdEstimate::found(curve.point_at(i, &peak), params),
            None => ThresholdEstimate::not_found("threshold count not reached", params),
        }
    };
    Ok(CrackCountThresholds {
        ci: one(config.ci_fraction),
        cd: one(config.cd_fraction),
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::*;

    #[test]
    fn counts_stepping_at_known_stress() {
        // No cracks below sample 30 (6 MPa); 100 at sample 30, then +50 per sample:
        // 3600 at peak (sample 100). 1 % → 36 → sample 30 (6 MPa); 30 % → 1080 → first
        // i with 100 + 50(i − 30) ≥ 1080 is i = 50 (10 MPa).
        let mut c = curve(|_| 0.0);
        for (i, n) in c.crack_count.iter_mut().enumerate() {
            *n = if i < 30 {
                0
            } else {
                100 + 50 * (i as u64 - 30)
            };
        }
        let r = crack_count_thresholds(&c, &CrackCountConfig::default()).unwrap();
        assert_eq!(r.ci.params.count_at_peak, 3600);
        assert_eq!(r.ci.params.threshold_count, 36);
        assert_eq!(r.cd.params.threshold_count, 1080);
        let ci = r.ci.point().unwrap();
        assert_eq!(ci.index, 30);
        assert!((ci.stress - 6.0e6).abs() < 1e-9 * 6.0e6);
        assert!((ci.fraction_of_peak - 0.3).abs() < 1e-9);
        let cd = r.cd.point().unwrap();
        assert_eq!(cd.index, 50);
        assert!((cd.stress - 10.0e6).abs() < 1e-9 * 10.0e6);
    }

    #[test]
    fn exact_fraction_boundary() {
        // Peak count 1000: 30 % is exactly 300 and must not round up to 301.
        let mut c = curve(|_| 0.0);
        for (i, n) in c.crack_count.iter_mut().enumerate() {
            *n = (10 * i as u64).min(1000);
        }
        let r = crack_count_thresholds(&c, &CrackCountConfig::default()).unwrap();
        assert_eq!(r.cd.params.threshold_count, 300);
        assert_eq!(r.cd.point().unwrap().index, 30);
        assert_eq!(r.ci.params.threshold_count, 10);
        assert_eq!(r.ci.point().unwrap().index, 1);
    }

    #[test]
    fn no_cracks_and_bad_fractions() {
        let c = curve(|_| 0.0);
        let r = crack_count_thresholds(&c, &CrackCountConfig::default()).unwrap();
        assert!(r.ci.stress().is_none());
        assert!(r.cd.stress().is_none());
        let bad = CrackCountConfig {
            ci_fraction: 0.0,
            ..CrackCountConfig::default()
        };
        assert!(crack_count_thresholds(&c, &bad).is_err());
        let bad = CrackCountConfig {
            cd_fraction: 1.5,
            ..CrackCountConfig::default()
        };
        assert!(crack_count_thresholds(&c, &bad).is_err());
    }
}
