//! Lab-test parameters (SI).

use serde::{Deserialize, Serialize};

use gbdem_engine::Vec3;
pub use gbdem_specimen::BrazilianJaws;
use gbdem_specimen::Vessel;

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

    /// The axis along which the platens load the specimen (unit vector): z for the UCS and
    /// triaxial tests, x for the Brazilian disc (whose own axis is z).
    pub fn loading_axis(&self) -> Vec3 {
        match self {
            TestKind::Ucs | TestKind::Triaxial { .. } => Vec3::Z,
            TestKind::Brazilian => Vec3::X,
        }
    }

    /// The angle (degrees, 0–90) between the loading axis and a plane of unit normal `normal`:
    /// 90 when the platens press across the plane, 0 when they press along it.
    pub fn loading_angle_to_plane_deg(&self, normal: Vec3) -> f64 {
        self.loading_axis()
            .dot(normal)
            .abs()
            .min(1.0)
            .asin()
            .to_degrees()
    }

    /// Check that this test can run on a specimen made in `vessel`: UCS on a cylinder or
    /// prism, triaxial on a cylinder, Brazilian on a disc.
    pub fn check_vessel(&self, vessel: &Vessel) -> Result<(), LabError> {
        let ok = matches!(
            (self, vessel),
            (
                TestKind::Ucs,
                Vessel::Cylinder { .. } | Vessel::Prism { .. }
            ) | (TestKind::Triaxial { .. }, Vessel::Cylinder { .. })
                | (TestKind::Brazilian, Vessel::Disc { .. })
        );
        if ok {
            return Ok(());
        }
        let needs = match self {
            TestKind::Ucs => "a cylinder or prism specimen",
            TestKind::Triaxial { .. } => "a cylinder specimen",
            TestKind::Brazilian => "a disc specimen (made with the Brazilian vessel)",
        };
        Err(LabError::Specimen(format!(
            "the {} test needs {needs}, not a {}",
            self.name(),
            vessel.shape_name()
        )))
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
    /// Triaxial tests only: the test stops with [`crate::StopReason::Plateau`] once the peak
    /// has risen by less than `plateau_rise` × peak over the last `plateau_strain` of axial
    /// strain, and the loading has cracked at least [`crate::run::FAILURE_CRACK_FRACTION`] of
    /// the bonds (0 turns the rule off).
    pub plateau_strain: f64,
    /// Relative rise of the peak that still counts as a plateau.
    pub plateau_rise: f64,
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
            plateau_strain: 0.005,
            plateau_rise: 0.01,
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
        if !(self.plateau_strain >= 0.0 && self.plateau_strain < 1.0) {
            return Err(LabError::invalid(
                "loading.triaxial_plateau_strain",
                format!("must lie in [0, 1), got {}", self.plateau_strain),
            ));
        }
        if !(self.plateau_rise > 0.0 && self.plateau_rise < 1.0) {
            return Err(LabError::invalid(
                "loading.triaxial_plateau_rise",
                format!("must lie in (0, 1), got {}", self.plateau_rise),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// PFC's default joint plane (dip 0, normal +z) lies across the cylinder's axis and in the
    /// disc's loading direction; a plane of dip 45° meets both at 45°.
    #[test]
    fn the_loading_angle_to_a_plane_follows_the_test_axis() {
        let z = Vec3::Z;
        assert!((TestKind::Ucs.loading_angle_to_plane_deg(z) - 90.0).abs() < 1e-12);
        let tri = TestKind::Triaxial { confinement: 1e6 };
        assert!((tri.loading_angle_to_plane_deg(-z) - 90.0).abs() < 1e-12);
        assert!(TestKind::Brazilian.loading_angle_to_plane_deg(z).abs() < 1e-12);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let dip45 = Vec3::new(0.0, h, h);
        assert!((TestKind::Ucs.loading_angle_to_plane_deg(dip45) - 45.0).abs() < 1e-9);
        let dip45_east = Vec3::new(h, 0.0, h);
        assert!((TestKind::Brazilian.loading_angle_to_plane_deg(dip45_east) - 45.0).abs() < 1e-9);
    }

    #[test]
    fn each_test_accepts_only_its_specimen_shapes() {
        let cylinder = Vessel::Cylinder {
            diameter: 0.05,
            height: 0.1,
        };
        let prism = Vessel::Prism {
            width: 0.05,
            depth: 0.05,
            height: 0.1,
        };
        let disc = Vessel::Disc {
            diameter: 0.05,
            thickness: 0.025,
        };
        let triaxial = TestKind::Triaxial { confinement: 1e6 };
        let ok = |k: TestKind, v: &Vessel| k.check_vessel(v).is_ok();
        assert!(ok(TestKind::Ucs, &cylinder) && ok(TestKind::Ucs, &prism));
        assert!(!ok(TestKind::Ucs, &disc));
        assert!(ok(triaxial, &cylinder) && !ok(triaxial, &prism) && !ok(triaxial, &disc));
        assert!(ok(TestKind::Brazilian, &disc));
        assert!(!ok(TestKind::Brazilian, &cylinder) && !ok(TestKind::Brazilian, &prism));
        let e = triaxial.check_vessel(&prism).unwrap_err().to_string();
        assert!(e.contains("needs a cylinder") && e.contains("prism"), "{e}");
    }
}
