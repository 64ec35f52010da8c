//! The single error type of the crate.
//!
//! Every analysis function validates its inputs (lengths, finiteness, parameter ranges)
//! and reports bad user data through [`AnalysisError`] instead of panicking, so that a
//! batch of lab tests can log a failed analysis and carry on.

/// Everything that can go wrong when the analysis functions are given bad input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// A series that must contain data is empty.
    #[error("{what}: the series is empty")]
    Empty {
        /// Name of the offending input.
        what: &'static str,
    },
    /// A value is NaN or infinite.
    #[error("{what}: value {value} at index {index} is not finite")]
    NonFinite {
        /// Name of the offending input.
        what: &'static str,
        /// Position of the first non-finite value.
        index: usize,
        /// The value itself.
        value: f64,
    },
    /// Two series that must be paired have different lengths.
    #[error("length mismatch: {what} has {found} values, expected {expected}")]
    LengthMismatch {
        /// Name of the offending input.
        what: &'static str,
        /// Expected length (the length of the reference series).
        expected: usize,
        /// Actual length.
        found: usize,
    },
    /// Not enough data points for the requested analysis.
    #[error("{what}: need at least {needed} points, got {got}")]
    TooFewPoints {
        /// What was being computed.
        what: &'static str,
        /// Minimum number of points.
        needed: usize,
        /// Number of points available.
        got: usize,
    },
    /// A configuration parameter is outside its valid range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// Which range was expected.
        reason: &'static str,
    },
    /// The least-squares design matrix does not have full column rank (for example fewer
    /// distinct abscissae than polynomial coefficients).
    #[error("rank-deficient least-squares problem: {0}")]
    RankDeficient(String),
    /// A fit succeeded numerically but its parameters have no physical meaning.
    #[error("non-physical result: {0}")]
    NonPhysical(String),
    /// The moment tensor is zero, so the source type and magnitude are undefined.
    #[error("the moment tensor is zero: source type and magnitude are undefined")]
    ZeroTensor,
    /// A tensor that must be symmetric is not.
    #[error("moment tensor is not symmetric: |M_ij - M_ji| = {asymmetry} exceeds {tolerance}")]
    NotSymmetric {
        /// Largest absolute difference between mirrored components (N·m).
        asymmetry: f64,
        /// Allowed difference (N·m).
        tolerance: f64,
    },
    /// An iterative decomposition did not converge.
    #[error("eigen-decomposition did not converge")]
    NoConvergence,
    /// Any other invalid input, with an explanation.
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// A step of the run analysis ([`crate::run_analysis::analyze_run`]) rejected its input.
    #[error("{step}: {source}")]
    Run {
        /// The step that failed.
        step: RunStep,
        /// Its error.
        source: Box<AnalysisError>,
    },
}

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, AnalysisError>;

/// Fails with [`AnalysisError::NonFinite`] on the first NaN or infinite value.
pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(AnalysisError::NonFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Fails with [`AnalysisError::InvalidParameter`] unless `value` is finite and in
/// `[lo, hi]`.
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    reason: &'static str,
) -> Result<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(AnalysisError::InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

/// A step of the run analysis ([`crate::run_analysis::analyze_run`]), named in
/// [`AnalysisError::Run`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RunStep {
    /// The AE catalogue.
    AeCatalogue,
    /// The orientation distribution of the crack normals.
    Orientations,
    /// The class counts of the height zones.
    HeightZones,
}

impl std::fmt::Display for RunStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RunStep::AeCatalogue => "AE analysis failed",
            RunStep::Orientations => "orientation distribution failed",
            RunStep::HeightZones => "height zones failed",
        })
    }
}
