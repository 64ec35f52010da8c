//! Which lab test a case of a study runs.

use gbdem_lab::TestKind;
use serde::{Deserialize, Serialize};

/// Which lab test a case runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TestSpec {
    /// Uniaxial compression.
    Ucs,
    /// Brazilian disc.
    Brazilian,
    /// Triaxial compression at a confining stress (MPa).
    Triaxial {
        /// σ3 (MPa).
        confinement_mpa: f64,
    },
}

impl TestSpec {
    /// Short name ("ucs", "brazilian", "triaxial").
    pub fn name(&self) -> &'static str {
        match self {
            TestSpec::Ucs => "ucs",
            TestSpec::Brazilian => "brazilian",
            TestSpec::Triaxial { .. } => "triaxial",
        }
    }

    /// The summary column holding this test's strength.
    pub fn strength_column(&self) -> &'static str {
        match self {
            TestSpec::Brazilian => "tensile_strength_mpa",
            _ => "ucs_mpa",
        }
    }

    /// The lab test (confinement in Pa).
    pub fn kind(&self) -> TestKind {
        match *self {
            TestSpec::Ucs => TestKind::Ucs,
            TestSpec::Brazilian => TestKind::Brazilian,
            TestSpec::Triaxial { confinement_mpa } => TestKind::Triaxial {
                confinement: confinement_mpa * 1e6,
            },
        }
    }
}
