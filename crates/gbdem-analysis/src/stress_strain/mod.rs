//! Properties of a compression-test curve: peak strength, elastic constants, volumetric
//! strain and the crack-initiation (σci) and crack-damage (σcd) stresses of physics.md §11.
//!
//! The lab tests record a sampled curve ([`CompressionCurve`]); everything here is
//! post-processing of that series. Each σci/σcd method lives in its own submodule, returns
//! the parameters it used alongside the value, and reports "not found" with a reason
//! instead of failing when the curve does not show the feature it looks for.
//!
//! Conventions (§11): strains and stresses are compression-positive; lateral strain is
//! negative when the specimen bulges; stress in Pa. For a triaxial test pass the deviatoric
//! stress σ1 − σ3 and strains zeroed at the start of deviatoric loading.

mod crack_count;
mod crack_volumetric;
mod elastic;
mod lateral_strain;
mod report;
mod volumetric_reversal;

pub use crack_count::{
    CrackCountConfig, CrackCountParams, CrackCountThresholds, crack_count_thresholds,
};
pub use crack_volumetric::{
    CrackVolumetricConfig, CrackVolumetricParams, crack_volumetric_ci, crack_volumetric_strain,
};
pub use elastic::{ElasticProperties, ElasticWindow, ElasticWindowUsed, elastic_properties};
pub use lateral_strain::{
    LateralStrainConfig, LateralStrainParams, LsrEndBasis, LsrEndPoint, lateral_strain_response_ci,
};
pub use report::{ThresholdConfig, ThresholdReport, crack_thresholds};
pub use volumetric_reversal::{VolumetricReversalParams, volumetric_reversal_cd};

use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result, check_finite};

/// A sampled compression-test curve; all vectors have one entry per sample, in loading
/// order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CompressionCurve {
    /// Axial strain ε_a (compression positive, dimensionless).
    pub axial_strain: Vec<f64>,
    /// Lateral (radial) strain ε_r (negative when the specimen bulges, dimensionless).
    pub lateral_strain: Vec<f64>,
    /// Axial stress σ_a (Pa, compression positive); deviatoric stress for triaxial tests.
    pub axial_stress: Vec<f64>,
    /// Cumulative crack (or AE event) count; must be non-decreasing.
    pub crack_count: Vec<u64>,
}

impl CompressionCurve {
    /// Builds and validates a curve (see [`CompressionCurve::validate`]).
    pub fn new(
        axial_strain: Vec<f64>,
        lateral_strain: Vec<f64>,
        axial_stress: Vec<f64>,
        crack_count: Vec<u64>,
    ) -> Result<Self> {
        let c = Self {
            axial_strain,
            lateral_strain,
            axial_stress,
            crack_count,
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks that the curve is non-empty, all vectors have the same length, every value is
    /// finite and the crack count never decreases. Every analysis function calls this.
    pub fn validate(&self) -> Result<()> {
        let n = self.axial_stress.len();
        if n == 0 {
            return Err(AnalysisError::Empty {
                what: "compression curve",
            });
        }
        for (what, len) in [
            ("axial_strain", self.axial_strain.len()),
            ("lateral_strain", self.lateral_strain.len()),
            ("crack_count", self.crack_count.len()),
        ] {
            if len != n {
                return Err(AnalysisError::LengthMismatch {
                    what,
                    expected: n,
                    found: len,
                });
            }
        }
        check_finite("axial_strain", &self.axial_strain)?;
        check_finite("lateral_strain", &self.lateral_strain)?;
        check_finite("axial_stress", &self.axial_stress)?;
        if let Some(i) = self.crack_count.windows(2).position(|w| w[1] < w[0]) {
            return Err(AnalysisError::InvalidInput(format!(
                "crack_count decreases from {} to {} at index {}; it must be cumulative",
                self.crack_count[i],
                self.crack_count[i + 1],
                i + 1
            )));
        }
        Ok(())
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.axial_stress.len()
    }

    /// True when the curve has no samples.
    pub fn is_empty(&self) -> bool {
        self.axial_stress.is_empty()
    }

    /// The peak (UCS for a uniaxial test): first sample of maximum stress. Fails on an
    /// invalid curve or when the peak stress is not positive.
    pub fn peak(&self) -> Result<Peak> {
        self.validate()?;
        let mut index = 0;
        for (i, &s) in self.axial_stress.iter().enumerate() {
            if s > self.axial_stress[index] {
                index = i;
            }
        }
        let stress = self.axial_stress[index];
        if stress <= 0.0 {
            return Err(AnalysisError::InvalidInput(format!(
                "peak axial stress {stress} Pa is not compressive (> 0)"
            )));
        }
        Ok(Peak {
            stress,
            index,
            axial_strain: self.axial_strain[index],
        })
    }

    /// Volumetric strain ε_v = ε_a + 2ε_r per sample (compression positive, §11.1).
    pub fn volumetric_strain(&self) -> Result<Vec<f64>> {
        self.validate()?;
        Ok(self
            .axial_strain
            .iter()
            .zip(&self.lateral_strain)
            .map(|(a, r)| a + 2.0 * r)
            .collect())
    }

    /// A [`ThresholdPoint`] at sample `index`.
    fn point_at(&self, index: usize, peak: &Peak) -> ThresholdPoint {
        ThresholdPoint {
            stress: self.axial_stress[index],
            axial_strain: self.axial_strain[index],
            index,
            fraction_of_peak: self.axial_stress[index] / peak.stress,
        }
    }
}

/// Peak of a compression curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Peak stress (Pa); the UCS for a uniaxial test.
    pub stress: f64,
    /// Sample index of the (first) peak.
    pub index: usize,
    /// Axial strain at the peak.
    pub axial_strain: f64,
}

/// Where a threshold (σci or σcd) was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThresholdPoint {
    /// Threshold stress (Pa).
    pub stress: f64,
    /// Axial strain at the threshold (interpolated when the stress is).
    pub axial_strain: f64,
    /// Sample index at (or, when interpolated, just after) the threshold.
    pub index: usize,
    /// stress / peak stress.
    pub fraction_of_peak: f64,
}

/// Outcome of one threshold method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Detection {
    /// The method found a threshold.
    Found(ThresholdPoint),
    /// The curve does not show the feature the method looks for.
    NotFound {
        /// Why, in words.
        reason: String,
    },
}

/// A threshold estimate together with the parameters the method used, so that a report can
/// print both.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThresholdEstimate<P> {
    /// Value or reason for its absence.
    pub detection: Detection,
    /// Method parameters and intermediate quantities.
    pub params: P,
}

impl<P> ThresholdEstimate<P> {
    fn found(point: ThresholdPoint, params: P) -> Self {
        Self {
            detection: Detection::Found(point),
            params,
        }
    }

    fn not_found(reason: impl Into<String>, params: P) -> Self {
        Self {
            detection: Detection::NotFound {
                reason: reason.into(),
            },
            params,
        }
    }

    /// The threshold point, if found.
    pub fn point(&self) -> Option<&ThresholdPoint> {
        match &self.detection {
            Detection::Found(p) => Some(p),
            Detection::NotFound { .. } => None,
        }
    }

    /// The threshold stress (Pa), if found.
    pub fn stress(&self) -> Option<f64> {
        self.point().map(|p| p.stress)
    }
}

#[cfg(test)]
pub(crate) mod test_curves {
    //! Synthetic piecewise-linear curves shared by the submodule tests.
    use super::CompressionCurve;

    /// Young's modulus of the synthetic curves (Pa).
    pub const E: f64 = 20.0e9;
    /// Poisson's ratio of the synthetic curves.
    pub const NU: f64 = 0.25;
    /// Axial strain step.
    pub const STEP: f64 = 1.0e-5;
    /// Index of the peak (σ = E·100·STEP = 20 MPa).
    pub const PEAK: usize = 100;

    /// Axial strain of sample i (exact multiples of STEP up to the peak).
    pub fn strain(i: usize) -> f64 {
        i as f64 * STEP
    }

    /// Linear elastic loading to the peak, then five softening samples. `extra(ε_a)` is
    /// added to the elastic lateral strain −ν ε_a; crack counts are zero.
    pub fn curve(extra: impl Fn(f64) -> f64) -> CompressionCurve {
        let mut c = CompressionCurve::default();
        for i in 0..=PEAK + 5 {
            let ea = strain(i);
            let s = if i <= PEAK {
                E * ea
            } else {
                E * strain(PEAK) * (1.0 - 0.1 * (i - PEAK) as f64)
            };
            c.axial_strain.push(ea);
            c.axial_stress.push(s);
            c.lateral_strain.push(-NU * ea + extra(ea));
            c.crack_count.push(0);
        }
        c
    }

    /// Extra lateral strain −Σ βⱼ·max(0, ε_a − εⱼ): kinks at the given axial strains.
    pub fn kinks(kinks: &[(f64, f64)]) -> impl Fn(f64) -> f64 + '_ {
        move |ea| {
            kinks
                .iter()
                .map(|&(at, beta)| -beta * (ea - at).max(0.0))
                .sum()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_curves::*;
    use super::*;

    #[test]
    fn peak_and_volumetric_strain() {
        let c = curve(|_| 0.0);
        let p = c.peak().unwrap();
        assert_eq!(p.index, PEAK);
        assert!((p.stress - 20.0e6).abs() < 1e-3);
        assert_eq!(p.axial_strain, strain(PEAK));
        let ev = c.volumetric_strain().unwrap();
        for (i, v) in ev.iter().enumerate() {
            assert!((v - (1.0 - 2.0 * NU) * strain(i)).abs() < 1e-18);
        }
        assert_eq!(c.len(), PEAK + 6);
        assert!(!c.is_empty());
    }

    #[test]
    fn invalid_curves_are_rejected() {
        assert!(matches!(
            CompressionCurve::default().peak(),
            Err(AnalysisError::Empty { .. })
        ));
        let mut c = curve(|_| 0.0);
        c.lateral_strain.pop();
        assert!(matches!(
            c.validate(),
            Err(AnalysisError::LengthMismatch { .. })
        ));
        let mut c = curve(|_| 0.0);
        c.axial_stress[3] = f64::NAN;
        assert!(matches!(c.peak(), Err(AnalysisError::NonFinite { .. })));
        let mut c = curve(|_| 0.0);
        c.crack_count[10] = 5;
        assert!(c.validate().is_err());
        let c = CompressionCurve::new(vec![0.0, 1e-4], vec![0.0, 0.0], vec![0.0, -1.0], vec![0, 0])
            .unwrap();
        assert!(c.peak().is_err());
    }
}
