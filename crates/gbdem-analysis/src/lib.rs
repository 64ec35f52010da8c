//! Pure-math analysis for gbdem: rock properties from lab curves, acoustic-emission source
//! parameters, Gutenberg–Richter statistics and least-squares fits.
//!
//! The crate has no dependency on the rest of gbdem. Inputs are plain slices and structs
//! in SI units (Pa, m, N·m, s; strains dimensionless, compression positive); every function
//! validates its input and returns [`Result`] with an [`AnalysisError`] instead of
//! panicking. Nothing prints or touches files, and results are deterministic.
//!
//! Modules (formulas from `physics.md`):
//!
//! * [`moment_tensor`]: symmetric moment tensor, sorted eigenvalues, Hudson T–k, τ, u–v,
//!   Silver–Jordan and Bowers–Hudson M0, Feignier–Young R, Mw, T–k source regions and the
//!   labelled u–v reference points (§12.2, §12.5, §12.6).
//! * [`bvalue`]: Aki–Utsu maximum-likelihood b-value with fixed or maximum-curvature Mc,
//!   Shi–Bolt error, frequency–magnitude distribution.
//! * [`fit`]: QR least-squares polynomials, straight lines, and the Mohr–Coulomb envelope
//!   from triaxial peaks (§8.4).
//! * [`stress_strain`]: compression-curve peak, tangent/secant E and ν, volumetric strain,
//!   and σci/σcd by crack count, volumetric reversal, crack volumetric strain and lateral
//!   strain response, alone or side by side (§8.1, §11, §13).
//! * [`ae`]: acoustic-emission events clustered from cracks, with moment tensors, magnitudes,
//!   Hudson source types and the b-value (§12).
//! * [`crack_stats`]: crack classes, height zones and the orientation distribution (§9).
//! * [`elastic`]: the affine (Voigt) upper estimate of a contact network's moduli.
//! * [`run_analysis`]: the crack and AE analysis of one lab run as one function,
//!   [`run_analysis::analyze_run`], from plain history rows and crack records to the AE
//!   catalogue, the history AE columns, the orientation distribution, the height zones and
//!   the summary that `summary.json` is written from.
//! * [`error`]: the error type.

pub mod ae;
pub mod bvalue;
pub mod crack_stats;
pub mod elastic;
pub mod error;
pub mod fit;
pub mod moment_tensor;
pub mod run_analysis;
pub mod stats;
pub mod stress_strain;

pub use bvalue::{
    BValue, BValueConfig, Completeness, FmdBin, b_value, frequency_magnitude, max_curvature_mc,
};
pub use error::{AnalysisError, Result};
pub use fit::{
    LinearFit, MohrCoulombFit, PolynomialFit, linear_fit, mohr_coulomb_fit, mohr_coulomb_line,
    polynomial_eval, polynomial_fit,
};
pub use moment_tensor::{
    MomentTensor, RegionThresholds, SourceConfig, SourceParameters, SourceRegion, UvPoint,
    moment_magnitude, uv_diamond_vertices, uv_reference_points,
};
pub use stress_strain::{
    CompressionCurve, Detection, ElasticProperties, ElasticWindow, Peak, ThresholdConfig,
    ThresholdEstimate, ThresholdPoint, ThresholdReport, crack_thresholds, elastic_properties,
};
