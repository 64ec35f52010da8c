//! Lab-test parameters (SI).

use serde::{Deserialize, Serialize};

use crate::error::LabError;

/// Which test.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TestKind {
    /// Uniaxial compression: lateral walls removed, platens close.
    Ucs,
    /// Brazilian (diametral compression) of a disc whose axis is z, loaded along x.
    Brazilian,
    /// Triaxial compression: the lateral cylinder wall holds the confining stress (Pa).
    Triaxial {
        /// Confining stress σ3 (Pa, compression positive).
        confinement: f64,
    },
}

impl TestKind {
    /// Short name used in outputs ("ucs", "brazilian", "triaxial").
    pub fn name(&self) -> &'static str {
        match self {
            TestKind::Ucs => "ucs",
            TestKind::Brazilian => "brazilian",
            TestKind::Triaxial { .. } => "triaxial",
        }
    }
}

/// How a specimen is loaded and recorded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadingParams {
    /// Closing speed of each platen (m/s).
    pub platen_speed: f64,
    /// The test stops once the stress has fallen below this fraction of the peak after the
    /// peak (0–1), if the drop is failure (a crack since the peak, and cracks during loading
    /// of at least [`crate::run::FAILURE_CRACK_FRACTION`] of the bonds).
    pub post_peak_fraction: f64,
    /// The test stops at this axial strain at the latest.
    pub max_axial_strain: f64,
    /// Steps between two history rows.
    pub history_interval: u64,
    /// Steps cycled after the walls are removed (UCS, Brazilian) before loading starts.
    pub relax_steps: u64,
    /// Relaxation factor of the confinement servo.
    pub servo_alpha: f64,
    /// Height of the mid-height band of lateral-strain gauges, as a fraction of the specimen
    /// height.
    pub gauge_band: f64,
    /// Largest number of steps of the confinement phase (triaxial).
    pub max_confine_steps: u64,
}

impl Default for LoadingParams {
    fn default() -> Self {
        Self {
            platen_speed: 0.05,
            post_peak_fraction: 0.7,
            max_axial_strain: 0.03,
            history_interval: 200,
            relax_steps: 2000,
            servo_alpha: 0.5,
            gauge_band: 0.2,
            max_confine_steps: 20_000,
        }
    }
}

impl LoadingParams {
    /// Check the parameters; errors name the material-file key.
    pub fn validate(&self) -> Result<(), LabError> {
        if !(self.platen_speed > 0.0 && self.platen_speed.is_finite()) {
            return Err(LabError::invalid(
                "loading.platen_speed_m_s",
                format!("must be > 0, got {}", self.platen_speed),
            ));
        }
        if !(self.post_peak_fraction > 0.0 && self.post_peak_fraction < 1.0) {
            return Err(LabError::invalid(
                "loading.post_peak_fraction",
                format!("must lie in (0, 1), got {}", self.post_peak_fraction),
            ));
        }
        if !(self.max_axial_strain > 0.0) {
            return Err(LabError::invalid(
                "loading.max_axial_strain",
                format!("must be > 0, got {}", self.max_axial_strain),
            ));
        }
        if self.history_interval == 0 {
            return Err(LabError::invalid(
                "loading.history_interval_steps",
                "must be ≥ 1",
            ));
        }
        if !(self.servo_alpha > 0.0 && self.servo_alpha <= 1.0) {
            return Err(LabError::invalid(
                "loading.servo_alpha",
                format!("must lie in (0, 1], got {}", self.servo_alpha),
            ));
        }
        if !(self.gauge_band > 0.0 && self.gauge_band <= 1.0) {
            return Err(LabError::invalid(
                "gauge_band (lab parameter, not a material-file key)",
                "must lie in (0, 1]",
            ));
        }
        Ok(())
    }
}
