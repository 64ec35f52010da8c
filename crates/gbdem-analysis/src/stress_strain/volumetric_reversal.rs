//! σcd from the volumetric-strain reversal (physics.md §11.1).
//!
//! Under compression a specimen first compacts (ε_v grows); once crack damage dominates it
//! starts to dilate. The stress at maximum compaction, dε_v/dσ = 0, is the standard σcd.

use serde::{Deserialize, Serialize};

use super::{CompressionCurve, ThresholdEstimate};
use crate::error::Result;

/// Quantities used by [`volumetric_reversal_cd`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VolumetricReversalParams {
    /// Largest pre-peak volumetric strain ε_v = ε_a + 2ε_r (compression positive).
    pub max_volumetric_strain: f64,
    /// Sample index of the peak stress (the search stops there).
    pub peak_index: usize,
}

/// σcd = stress at the first sample of maximum ε_v among the samples up to and including
/// the peak (sample resolution, no interpolation). Not found when the maximum is at the
/// peak sample (ε_v still growing: no reversal before peak) or at the first sample (the
/// specimen dilates from the start). Errors only for an invalid curve.
pub fn volumetric_reversal_cd(
    curve: &CompressionCurve,
) -> Result<ThresholdEstimate<VolumetricReversalParams>> {
    let peak = curve.peak()?;
    let ev = curve.volumetric_strain()?;
    let mut best = 0;
    for i in 1..=peak.index {
        if ev[i] > ev[best] {
            best = i;
        }
    }
    let params = VolumetricReversalParams {
        max_volumetric_strain: ev[best],
        peak_index: peak.index,
    };
    Ok(if best == peak.index {
        ThresholdEstimate::not_found(
            "volumetric strain still increases at the peak: no reversal before peak",
            params,
        )
    } else if best == 0 {
        ThresholdEstimate::not_found(
            "volumetric strain decreases from the first sample: no compaction phase",
            params,
        )
    } else {
        ThresholdEstimate::found(curve.point_at(best, &peak), params)
    })
}

#[cfg(test)]
mod tests {
    use super::super::test_curves::*;
    use super::*;

    #[test]
    fn reversal_at_known_stress() {
        // Extra lateral strain −0.5(ε_a − 0.7e-3) beyond sample 70: dε_v/dε_a changes from
        // 1 − 2ν = 0.5 to −0.5, so ε_v peaks at sample 70, σ = 14 MPa.
        let c = curve(kinks(&[(strain(70), 0.5)]));
        let r = volumetric_reversal_cd(&c).unwrap();
        let p = r.point().unwrap();
        assert_eq!(p.index, 70);
        assert!((p.stress - 14.0e6).abs() < 1e-9 * 14.0e6);
        assert!((p.fraction_of_peak - 0.7).abs() < 1e-9);
        assert!((r.params.max_volumetric_strain - 0.5 * strain(70)).abs() < 1e-15);
    }

    #[test]
    fn no_reversal_cases() {
        let c = curve(|_| 0.0);
        let r = volumetric_reversal_cd(&c).unwrap();
        assert!(r.stress().is_none());
        // Dilating from the start (ν > 0.5 behaviour).
        let c = curve(|ea| -0.5 * ea);
        let r = volumetric_reversal_cd(&c).unwrap();
        assert!(r.stress().is_none());
    }
}
