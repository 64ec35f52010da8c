//! Moment tensors of acoustic-emission (AE) events and their source-type parameters.
//!
//! The AE model (physics.md §12) turns every bond-breakage event into a 3×3 seismic
//! moment tensor (N·m). This module reduces such a tensor to the numbers an AE catalogue
//! reports: sorted eigenvalues, Hudson, Pearce & Rogers (1989) T and k, τ, the equal-area
//! (u, v) coordinates of the skewed-diamond plot (§12.6), the Silver–Jordan and
//! Bowers–Hudson scalar moments, the Feignier–Young R ratio (§12.2) and the moment
//! magnitude Mw (§12.5), plus a coarse classification into source regions of the T–k
//! plane.
//!
//! Sign convention: a positive eigenvalue is an outward (expansive) dipole, so an opening
//! (tensile) crack has a positive trace. With the §12.6 formulas an opening crack and a
//! +CLVD plot at T = −1 (left edge, u < 0) and k > 0.

use nalgebra::{Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result, check_range};

/// Default constant c in Mw = (2/3)·log10(M0) − c, with M0 in N·m (Hazzard & Young,
/// Zhao et al.; Hanks–Kanamori would be 6.07).
pub const DEFAULT_MW_CONSTANT: f64 = 6.0;

/// Relative tolerance (fraction of the largest |eigenvalue|) below which the isotropic part
/// and the deviatoric eigenvalues are treated as exactly zero in [`hudson_t_k`]. It removes
/// round-off from rotated tensors, e.g. the intermediate deviatoric eigenvalue of a double
/// couple, which would otherwise make T jump for nearly isotropic sources.
pub const EIGENVALUE_ZERO_TOLERANCE: f64 = 1e-10;

/// Relative asymmetry |M_ij − M_ji| / max|M| accepted by [`MomentTensor::new`].
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// A symmetric seismic moment tensor M_ij in N·m (Cartesian components; a positive trace
/// means volume increase).
///
/// Serialised as a plain `[[f64; 3]; 3]`; deserialisation goes through
/// [`MomentTensor::new`], so a non-symmetric or non-finite array is rejected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "[[f64; 3]; 3]", into = "[[f64; 3]; 3]")]
pub struct MomentTensor {
    m: [[f64; 3]; 3],
}

impl TryFrom<[[f64; 3]; 3]> for MomentTensor {
    type Error = AnalysisError;

    fn try_from(m: [[f64; 3]; 3]) -> Result<Self> {
        Self::new(m)
    }
}

impl From<MomentTensor> for [[f64; 3]; 3] {
    fn from(t: MomentTensor) -> Self {
        t.m
    }
}

fn check_finite_tensor(m: &[[f64; 3]; 3]) -> Result<()> {
    for (i, row) in m.iter().enumerate() {
        for (j, &value) in row.iter().enumerate() {
            if !value.is_finite() {
                return Err(AnalysisError::NonFinite {
                    what: "moment tensor component",
                    index: 3 * i + j,
                    value,
                });
            }
        }
    }
    Ok(())
}

fn symmetric_part(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut s = [[0.0; 3]; 3];
    for (i, row) in s.iter_mut().enumerate() {
        for (j, value) in row.iter_mut().enumerate() {
            *value = 0.5 * (m[i][j] + m[j][i]);
        }
    }
    s
}

impl MomentTensor {
    /// Builds a tensor from components in N·m. Fails on NaN/∞ and when the matrix is not
    /// symmetric to within [`SYMMETRY_TOLERANCE`] × max|M_ij|; the stored tensor is the
    /// exact symmetric part (M + Mᵀ)/2.
    pub fn new(m: [[f64; 3]; 3]) -> Result<Self> {
        check_finite_tensor(&m)?;
        let scale = m.iter().flatten().fold(0.0_f64, |a, v| a.max(v.abs()));
        let mut asymmetry = 0.0_f64;
        for (i, row) in m.iter().enumerate() {
            for (j, &value) in row.iter().enumerate() {
                asymmetry = asymmetry.max((value - m[j][i]).abs());
            }
        }
        let tolerance = SYMMETRY_TOLERANCE * scale;
        if asymmetry > tolerance {
            return Err(AnalysisError::NotSymmetric {
                asymmetry,
                tolerance,
            });
        }
        Ok(Self {
            m: symmetric_part(&m),
        })
    }

    /// Builds a tensor from possibly non-symmetric components (N·m), e.g. a raw
    /// Σ ΔF_i R_j sum, keeping only the symmetric part (M + Mᵀ)/2. The antisymmetric part
    /// is a net torque and carries no source information.
    pub fn symmetrized(m: [[f64; 3]; 3]) -> Result<Self> {
        check_finite_tensor(&m)?;
        Ok(Self {
            m: symmetric_part(&m),
        })
    }

    /// Diagonal tensor diag(d0, d1, d2) in N·m.
    pub fn from_diagonal(d: [f64; 3]) -> Result<Self> {
        let mut m = [[0.0; 3]; 3];
        for (i, &value) in d.iter().enumerate() {
            m[i][i] = value;
        }
        Self::new(m)
    }

    /// The symmetric components M_ij (N·m).
    pub fn components(&self) -> [[f64; 3]; 3] {
        self.m
    }

    /// Trace M_11 + M_22 + M_33 (N·m); positive for a net volume increase.
    pub fn trace(&self) -> f64 {
        self.m[0][0] + self.m[1][1] + self.m[2][2]
    }

    /// Eigenvalues (N·m) sorted m1 ≥ m2 ≥ m3, from nalgebra's symmetric eigen-solver.
    pub fn eigenvalues(&self) -> Result<[f64; 3]> {
        let mat = Matrix3::from_fn(|i, j| self.m[i][j]);
        let eig = SymmetricEigen::try_new(mat, f64::EPSILON, 10_000)
            .ok_or(AnalysisError::NoConvergence)?;
        let mut e = [eig.eigenvalues[0], eig.eigenvalues[1], eig.eigenvalues[2]];
        sort_descending(&mut e);
        Ok(e)
    }

    /// All source parameters of this tensor; see [`SourceParameters::from_eigenvalues`].
    pub fn source_parameters(&self, config: &SourceConfig) -> Result<SourceParameters> {
        SourceParameters::from_eigenvalues(self.eigenvalues()?, config)
    }
}

fn sort_descending(e: &mut [f64; 3]) {
    e.sort_by(|a, b| b.total_cmp(a));
}

fn check_eigenvalues(e: &[f64; 3]) -> Result<()> {
    crate::error::check_finite("eigenvalues", e)?;
    if e.iter().all(|&v| v == 0.0) {
        return Err(AnalysisError::ZeroTensor);
    }
    Ok(())
}

/// Hudson, Pearce & Rogers (1989) source-type parameters (T, k) of a tensor with the given
/// eigenvalues (any order, N·m; sorted internally to m1 ≥ m2 ≥ m3), by the §12.6 rules:
///
/// * M = (m1+m2+m3)/3, mᵢ′ = mᵢ − M;
/// * m2′ > 0: T = −2m2′/m3′, k = M/(|M| − m3′);
/// * m2′ < 0: T = 2m2′/m1′, k = M/(|M| + m1′);
/// * m2′ = 0: T = 0, k = M/(|M| + m1′) (a pure isotropic tensor gives k = sign M).
///
/// Both lie in [−1, 1]: T = −1 is +CLVD / opening crack shape, T = +1 is −CLVD, k = +1 is
/// an explosion. Values smaller than [`EIGENVALUE_ZERO_TOLERANCE`] × max|mᵢ| are treated as
/// zero. Fails for a zero or non-finite tensor.
pub fn hudson_t_k(eigenvalues: [f64; 3]) -> Result<(f64, f64)> {
    check_eigenvalues(&eigenvalues)?;
    let mut e = eigenvalues;
    sort_descending(&mut e);
    let scale = e.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let tol = EIGENVALUE_ZERO_TOLERANCE * scale;
    let snap = |x: f64| if x.abs() <= tol { 0.0 } else { x };
    let iso = snap((e[0] + e[1] + e[2]) / 3.0);
    let d1 = snap(e[0] - iso);
    let d2 = snap(e[1] - iso);
    let d3 = snap(e[2] - iso);
    let (t, k) = if d1 == 0.0 && d3 == 0.0 {
        if iso == 0.0 {
            return Err(AnalysisError::ZeroTensor);
        }
        (0.0, iso.signum())
    } else if d2 > 0.0 {
        (-2.0 * d2 / d3, iso / (iso.abs() - d3))
    } else if d2 < 0.0 {
        (2.0 * d2 / d1, iso / (iso.abs() + d1))
    } else {
        (0.0, iso / (iso.abs() + d1))
    };
    Ok((t.clamp(-1.0, 1.0), k.clamp(-1.0, 1.0)))
}

/// τ = T(1 − |k|), the deviatoric coordinate of the Hudson plot (dimensionless).
pub fn hudson_tau(t: f64, k: f64) -> f64 {
    t * (1.0 - k.abs())
}

/// Equal-area (u, v) coordinates of the Hudson skewed-diamond plot for given T and k
/// (§12.6). The diamond has vertices (0, 1) explosion, (4/3, 1/3), (0, −1) implosion and
/// (−4/3, −1/3); u < 0 is the opening-crack / +CLVD side. Fails unless T, k ∈ [−1, 1].
pub fn hudson_u_v(t: f64, k: f64) -> Result<(f64, f64)> {
    check_range("T", t, -1.0, 1.0, "Hudson T must lie in [-1, 1]")?;
    check_range("k", k, -1.0, 1.0, "Hudson k must lie in [-1, 1]")?;
    let tau = hudson_tau(t, k);
    let uv = if tau > 0.0 && k > 0.0 {
        if tau < 4.0 * k {
            (tau / (1.0 - tau / 2.0), k / (1.0 - tau / 2.0))
        } else {
            (tau / (1.0 - 2.0 * k), k / (1.0 - 2.0 * k))
        }
    } else if tau < 0.0 && k < 0.0 {
        if tau > 4.0 * k {
            (tau / (1.0 + tau / 2.0), k / (1.0 + tau / 2.0))
        } else {
            (tau / (1.0 + 2.0 * k), k / (1.0 + 2.0 * k))
        }
    } else {
        (tau, k)
    };
    Ok(uv)
}

/// Silver–Jordan scalar moment M0 = √(Σ mᵢ²/2) in N·m (§12.5); eigenvalues in N·m.
pub fn silver_jordan_m0(eigenvalues: [f64; 3]) -> f64 {
    (eigenvalues.iter().map(|m| m * m).sum::<f64>() / 2.0).sqrt()
}

/// Bowers & Hudson (1999) total scalar moment M0ᵀ = |M| + max_j |m_j − M| with
/// M = tr/3, in N·m (§12.5).
pub fn bowers_hudson_m0(eigenvalues: [f64; 3]) -> f64 {
    let iso = eigenvalues.iter().sum::<f64>() / 3.0;
    iso.abs()
        + eigenvalues
            .iter()
            .map(|m| (m - iso).abs())
            .fold(0.0, f64::max)
}

/// Feignier & Young (1992) source-type ratio in percent,
/// R = 100·tr(M)/(|tr(M)| + Σᵢ|mᵢ − tr(M)/3|) (§12.2): +100 explosion, 0 pure deviatoric,
/// −100 implosion. Fails for a zero or non-finite tensor.
pub fn feignier_young_r(eigenvalues: [f64; 3]) -> Result<f64> {
    check_eigenvalues(&eigenvalues)?;
    let tr: f64 = eigenvalues.iter().sum();
    let dev: f64 = eigenvalues.iter().map(|m| (m - tr / 3.0).abs()).sum();
    Ok(100.0 * tr / (tr.abs() + dev))
}

/// Moment magnitude Mw = (2/3)·log10(M0) − c with M0 in N·m (§12.5); c is usually
/// [`DEFAULT_MW_CONSTANT`]. Fails unless M0 > 0 and both inputs are finite.
pub fn moment_magnitude(m0: f64, constant: f64) -> Result<f64> {
    if !(m0.is_finite() && m0 > 0.0) {
        return Err(AnalysisError::InvalidParameter {
            name: "m0",
            value: m0,
            reason: "scalar moment must be finite and > 0 N·m",
        });
    }
    check_range(
        "mw_constant",
        constant,
        f64::MIN,
        f64::MAX,
        "must be finite",
    )?;
    Ok(2.0 / 3.0 * m0.log10() - constant)
}

/// Eigenvalues (N·m, up to a common positive factor) of a tensile (opening) crack in a
/// Poisson solid with Poisson's ratio ν: ΔV(λI + 2μ n n) ∝ (λ/μ + 2, λ/μ, λ/μ) with
/// λ/μ = 2ν/(1 − 2ν) (§12.6). Fails unless −1 < ν < 0.5.
pub fn tensile_crack_eigenvalues(poisson_ratio: f64) -> Result<[f64; 3]> {
    if !(poisson_ratio.is_finite() && poisson_ratio > -1.0 && poisson_ratio < 0.5) {
        return Err(AnalysisError::InvalidParameter {
            name: "poisson_ratio",
            value: poisson_ratio,
            reason: "must lie in (-1, 0.5)",
        });
    }
    let l = 2.0 * poisson_ratio / (1.0 - 2.0 * poisson_ratio);
    Ok([l + 2.0, l, l])
}

/// Coarse source regions of the Hudson T–k plane (see [`RegionThresholds`] for the rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum SourceRegion {
    /// Nearly isotropic expansion: k ≥ k_isotropic.
    Explosion,
    /// Clear volume increase, k_shear < k < k_isotropic: the opening-crack / +LVD side.
    /// Ideal opening cracks plot at T = −1 with k ≈ 1/3 (dipole) to 0.6 (Poisson crack).
    TensileCrack,
    /// Little volume change and little CLVD: |k| ≤ k_shear and |T| ≤ t_dc (shear slip).
    DoubleCouple,
    /// Little volume change but a strong CLVD part: |k| ≤ k_shear and |T| > t_dc
    /// (T < 0: +CLVD, T > 0: −CLVD).
    Clvd,
    /// Clear volume decrease, −k_isotropic < k < −k_shear: the closing-crack / −LVD side.
    CompressiveCrack,
    /// Nearly isotropic contraction: k ≤ −k_isotropic.
    Implosion,
}

impl SourceRegion {
    /// Classifies a point (T, k) of the Hudson plane. Checked in this order:
    /// k ≥ k_isotropic → Explosion; k ≤ −k_isotropic → Implosion; k > k_shear →
    /// TensileCrack; k < −k_shear → CompressiveCrack; |T| ≤ t_dc → DoubleCouple; otherwise
    /// Clvd. Fails if the thresholds are invalid or T, k are not finite.
    pub fn classify(t: f64, k: f64, thresholds: &RegionThresholds) -> Result<Self> {
        thresholds.validate()?;
        crate::error::check_finite("Hudson (T, k)", &[t, k])?;
        let r = if k >= thresholds.k_isotropic {
            Self::Explosion
        } else if k <= -thresholds.k_isotropic {
            Self::Implosion
        } else if k > thresholds.k_shear {
            Self::TensileCrack
        } else if k < -thresholds.k_shear {
            Self::CompressiveCrack
        } else if t.abs() <= thresholds.t_dc {
            Self::DoubleCouple
        } else {
            Self::Clvd
        };
        Ok(r)
    }

    /// Short human-readable label, e.g. for plot legends.
    pub fn label(self) -> &'static str {
        match self {
            Self::Explosion => "explosion",
            Self::TensileCrack => "tensile crack",
            Self::DoubleCouple => "double couple",
            Self::Clvd => "CLVD",
            Self::CompressiveCrack => "compressive crack",
            Self::Implosion => "implosion",
        }
    }
}

/// Thresholds on the Hudson T–k plane used by [`SourceRegion::classify`] (dimensionless).
///
/// Defaults: `k_shear = 0.15` (|k| ≤ 0.15 counts as volume-neutral; for a DC plus an
/// isotropic part this is R ≈ ±21 %, a little stricter than the |R| < 30 % shear rule of
/// §12.2), `t_dc = 0.25` (|T| ≤ 0.25 is double-couple-like, otherwise CLVD) and
/// `k_isotropic = 0.8` (above this, nearly explosive; an opening crack in a Poisson solid
/// reaches k = 0.8 only for ν ≈ 0.41, so DEM tensile breaks, k ≈ 1/3–0.62, stay
/// TensileCrack).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RegionThresholds {
    /// |k| at or below which a source is volume-neutral (DC or CLVD).
    pub k_shear: f64,
    /// |T| at or below which a volume-neutral source is a double couple.
    pub t_dc: f64,
    /// |k| at or above which a source is an explosion / implosion.
    pub k_isotropic: f64,
}

impl Default for RegionThresholds {
    fn default() -> Self {
        Self {
            k_shear: 0.15,
            t_dc: 0.25,
            k_isotropic: 0.8,
        }
    }
}

impl RegionThresholds {
    /// Checks 0 ≤ k_shear < k_isotropic ≤ 1 and 0 ≤ t_dc ≤ 1.
    pub fn validate(&self) -> Result<()> {
        check_range("k_shear", self.k_shear, 0.0, 1.0, "must lie in [0, 1]")?;
        check_range("t_dc", self.t_dc, 0.0, 1.0, "must lie in [0, 1]")?;
        check_range(
            "k_isotropic",
            self.k_isotropic,
            0.0,
            1.0,
            "must lie in [0, 1]",
        )?;
        if self.k_isotropic <= self.k_shear {
            return Err(AnalysisError::InvalidParameter {
                name: "k_isotropic",
                value: self.k_isotropic,
                reason: "must exceed k_shear",
            });
        }
        Ok(())
    }
}

/// Settings for [`SourceParameters`]: the magnitude constant and the region thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SourceConfig {
    /// c in Mw = (2/3)·log10(M0) − c (M0 in N·m); default [`DEFAULT_MW_CONSTANT`] = 6.0.
    pub mw_constant: f64,
    /// Thresholds for [`SourceRegion`].
    pub regions: RegionThresholds,
}

impl Default for SourceConfig {
    fn default() -> Self {
        Self {
            mw_constant: DEFAULT_MW_CONSTANT,
            regions: RegionThresholds::default(),
        }
    }
}

/// Everything an AE catalogue reports about one moment tensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SourceParameters {
    /// Eigenvalues m1 ≥ m2 ≥ m3 (N·m).
    pub eigenvalues: [f64; 3],
    /// Trace m1 + m2 + m3 (N·m); positive for volume increase.
    pub trace: f64,
    /// Hudson T ∈ [−1, 1] (−1: +CLVD / opening-crack shape, +1: −CLVD).
    pub t: f64,
    /// Hudson k ∈ [−1, 1] (volumetric fraction; +1 explosion, −1 implosion).
    pub k: f64,
    /// τ = T(1 − |k|).
    pub tau: f64,
    /// Equal-area plot abscissa u (§12.6).
    pub u: f64,
    /// Equal-area plot ordinate v (§12.6).
    pub v: f64,
    /// Silver–Jordan scalar moment √(Σmᵢ²/2) (N·m).
    pub m0: f64,
    /// Bowers–Hudson total moment |M| + max|m_j − M| (N·m).
    pub m0_total: f64,
    /// Feignier–Young ratio R (percent, +100 explosion … −100 implosion).
    pub r_ratio: f64,
    /// Moment magnitude (2/3)·log10(m0) − c, from the Silver–Jordan `m0`.
    pub mw: f64,
    /// Region of the T–k plane.
    pub region: SourceRegion,
}

impl SourceParameters {
    /// Computes all parameters from eigenvalues in N·m (any order; they are sorted
    /// m1 ≥ m2 ≥ m3). Fails for a zero or non-finite tensor or an invalid config.
    pub fn from_eigenvalues(eigenvalues: [f64; 3], config: &SourceConfig) -> Result<Self> {
        check_eigenvalues(&eigenvalues)?;
        let mut e = eigenvalues;
        sort_descending(&mut e);
        let (t, k) = hudson_t_k(e)?;
        let (u, v) = hudson_u_v(t, k)?;
        let m0 = silver_jordan_m0(e);
        Ok(Self {
            eigenvalues: e,
            trace: e.iter().sum(),
            t,
            k,
            tau: hudson_tau(t, k),
            u,
            v,
            m0,
            m0_total: bowers_hudson_m0(e),
            r_ratio: feignier_young_r(e)?,
            mw: moment_magnitude(m0, config.mw_constant)?,
            region: SourceRegion::classify(t, k, &config.regions)?,
        })
    }
}

/// A labelled reference point of the Hudson u–v diagram, for plotting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UvPoint {
    /// Label, e.g. "+CLVD".
    pub name: String,
    /// Representative eigenvalues m1 ≥ m2 ≥ m3 (arbitrary scale).
    pub eigenvalues: [f64; 3],
    /// Hudson T.
    pub t: f64,
    /// Hudson k.
    pub k: f64,
    /// Plot abscissa u.
    pub u: f64,
    /// Plot ordinate v.
    pub v: f64,
}

/// The standard labelled points of the u–v diagram, with the crack points for a Poisson
/// solid of ν = 0.25: explosion (0, 1), implosion (0, −1), +CLVD (−1, 0), −CLVD (1, 0),
/// DC (0, 0), tensile crack (−4/9, 5/9), compressive crack (4/9, −5/9), +LVD dipole
/// (−2/3, 1/3) and −LVD dipole (2/3, −1/3).
pub fn uv_reference_points() -> Vec<UvPoint> {
    // ν = 0.25 is inside the valid range, so this cannot fail.
    uv_reference_points_for_poisson(0.25).unwrap_or_default()
}

/// Like [`uv_reference_points`] but with the crack points for Poisson's ratio ν
/// (−1 < ν < 0.5).
pub fn uv_reference_points_for_poisson(poisson_ratio: f64) -> Result<Vec<UvPoint>> {
    let crack = tensile_crack_eigenvalues(poisson_ratio)?;
    let closing = [-crack[2], -crack[1], -crack[0]];
    let entries: [(String, [f64; 3]); 9] = [
        ("explosion".to_string(), [1.0, 1.0, 1.0]),
        ("implosion".to_string(), [-1.0, -1.0, -1.0]),
        ("+CLVD".to_string(), [2.0, -1.0, -1.0]),
        ("-CLVD".to_string(), [1.0, 1.0, -2.0]),
        ("DC".to_string(), [1.0, 0.0, -1.0]),
        (format!("tensile crack (nu={poisson_ratio})"), crack),
        (format!("compressive crack (nu={poisson_ratio})"), closing),
        ("+LVD dipole".to_string(), [1.0, 0.0, 0.0]),
        ("-LVD dipole".to_string(), [0.0, 0.0, -1.0]),
    ];
    entries
        .into_iter()
        .map(|(name, eigenvalues)| {
            let (t, k) = hudson_t_k(eigenvalues)?;
            let (u, v) = hudson_u_v(t, k)?;
            Ok(UvPoint {
                name,
                eigenvalues,
                t,
                k,
                u,
                v,
            })
        })
        .collect()
}

/// Vertices (u, v) of the skewed diamond that bounds the u–v plot, in drawing order:
/// explosion (0, 1), (4/3, 1/3), implosion (0, −1), (−4/3, −1/3).
pub fn uv_diamond_vertices() -> [[f64; 2]; 4] {
    [
        [0.0, 1.0],
        [4.0 / 3.0, 1.0 / 3.0],
        [0.0, -1.0],
        [-4.0 / 3.0, -1.0 / 3.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    const TOL: f64 = 1e-9;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// Checks that `value` prints as `printed` to the table's number of decimals.
    fn matches_printed(value: f64, printed: &str) {
        let decimals = printed.split('.').nth(1).map_or(0, str::len);
        let shown = format!("{value:.decimals$}");
        let expected: f64 = printed.parse().unwrap();
        let shown_value: f64 = shown.parse().unwrap();
        assert!(
            close(shown_value, expected, 1e-12),
            "{value} prints as {shown}, table says {printed}"
        );
    }

    struct Row {
        eig: [f64; 3],
        t: f64,
        k: f64,
        u: f64,
        v: f64,
        m0: Option<f64>,
        r: f64,
        printed: [&'static str; 6],
    }

    fn table() -> Vec<Row> {
        let s = |x: f64| x.sqrt();
        let nu20 = tensile_crack_eigenvalues(0.20).unwrap();
        let nu30 = tensile_crack_eigenvalues(0.30).unwrap();
        vec![
            Row {
                eig: [1.0, 0.0, -1.0],
                t: 0.0,
                k: 0.0,
                u: 0.0,
                v: 0.0,
                m0: Some(1.0),
                r: 0.0,
                printed: ["0", "0", "0", "0", "1.000", "0"],
            },
            Row {
                eig: [1.0, 1.0, 1.0],
                t: 0.0,
                k: 1.0,
                u: 0.0,
                v: 1.0,
                m0: Some(s(1.5)),
                r: 100.0,
                printed: ["0", "1", "0", "1", "1.225", "100"],
            },
            Row {
                eig: [-1.0, -1.0, -1.0],
                t: 0.0,
                k: -1.0,
                u: 0.0,
                v: -1.0,
                m0: Some(s(1.5)),
                r: -100.0,
                printed: ["0", "-1", "0", "-1", "1.225", "-100"],
            },
            Row {
                eig: [2.0, -1.0, -1.0],
                t: -1.0,
                k: 0.0,
                u: -1.0,
                v: 0.0,
                m0: Some(s(3.0)),
                r: 0.0,
                printed: ["-1", "0", "-1", "0", "1.732", "0"],
            },
            Row {
                eig: [1.0, 1.0, -2.0],
                t: 1.0,
                k: 0.0,
                u: 1.0,
                v: 0.0,
                m0: Some(s(3.0)),
                r: 0.0,
                printed: ["1", "0", "1", "0", "1.732", "0"],
            },
            Row {
                eig: [3.0, 1.0, 1.0],
                t: -1.0,
                k: 5.0 / 9.0,
                u: -4.0 / 9.0,
                v: 5.0 / 9.0,
                m0: Some(s(5.5)),
                r: 1500.0 / 23.0,
                printed: ["-1", "0.556", "-0.444", "0.556", "2.345", "65.2"],
            },
            Row {
                eig: nu20,
                t: -1.0,
                k: 0.5,
                u: -0.5,
                v: 0.5,
                m0: None,
                r: 60.0,
                printed: ["-1", "0.500", "-0.500", "0.500", "", "60.0"],
            },
            Row {
                eig: nu30,
                t: -1.0,
                k: 13.0 / 21.0,
                u: -8.0 / 21.0,
                v: 13.0 / 21.0,
                m0: None,
                r: 780.0 / 11.0,
                printed: ["-1", "0.619", "-0.381", "0.619", "", "70.9"],
            },
            Row {
                eig: [-1.0, -1.0, -3.0],
                t: 1.0,
                k: -5.0 / 9.0,
                u: 4.0 / 9.0,
                v: -5.0 / 9.0,
                m0: Some(s(5.5)),
                r: -1500.0 / 23.0,
                printed: ["1", "-0.556", "0.444", "-0.556", "2.345", "-65.2"],
            },
            Row {
                eig: [1.0, 0.0, 0.0],
                t: -1.0,
                k: 1.0 / 3.0,
                u: -2.0 / 3.0,
                v: 1.0 / 3.0,
                m0: Some(s(0.5)),
                r: 300.0 / 7.0,
                printed: ["-1", "0.333", "-0.667", "0.333", "0.707", "42.9"],
            },
            Row {
                eig: [1.0, 1.0, 0.0],
                t: 1.0,
                k: 0.5,
                u: 2.0 / 3.0,
                v: 2.0 / 3.0,
                m0: Some(1.0),
                r: 60.0,
                printed: ["1", "0.5", "0.667", "0.667", "1.000", "60"],
            },
        ]
    }

    fn check_row(p: &SourceParameters, row: &Row) {
        let label = format!("{:?}", row.eig);
        assert!(close(p.t, row.t, TOL), "T {label}: {}", p.t);
        assert!(close(p.k, row.k, TOL), "k {label}: {}", p.k);
        assert!(close(p.u, row.u, TOL), "u {label}: {}", p.u);
        assert!(close(p.v, row.v, TOL), "v {label}: {}", p.v);
        assert!(close(p.r_ratio, row.r, TOL), "R {label}: {}", p.r_ratio);
        if let Some(m0) = row.m0 {
            assert!(close(p.m0, m0, TOL), "M0 {label}: {}", p.m0);
        }
        assert!(close(p.tau, p.t * (1.0 - p.k.abs()), TOL));
    }

    #[test]
    fn hudson_table_rows_exact_and_printed() {
        let cfg = SourceConfig::default();
        for row in table() {
            let p = MomentTensor::from_diagonal(row.eig)
                .unwrap()
                .source_parameters(&cfg)
                .unwrap();
            check_row(&p, &row);
            let values = [p.t, p.k, p.u, p.v, p.m0, p.r_ratio];
            for (value, printed) in values.iter().zip(row.printed) {
                if !printed.is_empty() {
                    matches_printed(*value, printed);
                }
            }
        }
    }

    #[test]
    fn rotated_tensors_give_same_parameters() {
        let cfg = SourceConfig::default();
        let rotations = [
            Rotation3::from_euler_angles(0.3, -1.1, 2.2),
            Rotation3::from_euler_angles(1.4, 0.7, -0.4),
            Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), std::f64::consts::FRAC_PI_4),
        ];
        for row in table() {
            for rot in &rotations {
                let d = Matrix3::from_diagonal(&nalgebra::Vector3::from(row.eig));
                let r = rot.matrix();
                let m = r * d * r.transpose();
                let comps: [[f64; 3]; 3] =
                    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
                // Round-off makes m slightly asymmetric; the constructor accepts that.
                let tensor = MomentTensor::new(comps).unwrap();
                let p = tensor.source_parameters(&cfg).unwrap();
                check_row(&p, &row);
                let mut sorted = row.eig;
                sort_descending(&mut sorted);
                for (a, b) in p.eigenvalues.iter().zip(sorted) {
                    assert!(close(*a, b, TOL));
                }
                assert!(close(tensor.trace(), row.eig.iter().sum(), TOL));
            }
        }
    }

    #[test]
    fn eigenvalue_order_does_not_matter() {
        let cfg = SourceConfig::default();
        let a = SourceParameters::from_eigenvalues([1.0, 3.0, 1.0], &cfg).unwrap();
        let b = SourceParameters::from_eigenvalues([3.0, 1.0, 1.0], &cfg).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.eigenvalues, [3.0, 1.0, 1.0]);
    }

    #[test]
    fn bowers_hudson_total_moment() {
        // Explosion (1,1,1): |M| = 1, deviatoric 0.
        assert!(close(bowers_hudson_m0([1.0, 1.0, 1.0]), 1.0, TOL));
        // DC: M = 0, max |m_j| = 1.
        assert!(close(bowers_hudson_m0([1.0, 0.0, -1.0]), 1.0, TOL));
        // Crack (3,1,1): M = 5/3, max |m_j - M| = 4/3 -> 3.
        assert!(close(bowers_hudson_m0([3.0, 1.0, 1.0]), 3.0, TOL));
    }

    #[test]
    fn single_tensile_break_magnitude() {
        // §14.2: M0 = 0.0116 N·m -> Mw ≈ -7.29.
        let mw = moment_magnitude(0.0116, DEFAULT_MW_CONSTANT).unwrap();
        assert!(close(mw, -7.29, 0.005), "Mw = {mw}");
        assert!(close(mw, 2.0 / 3.0 * 0.0116_f64.log10() - 6.0, 1e-12));
        // The same via the tensor: M_xx = 0.0164 N·m dipole.
        let p = MomentTensor::from_diagonal([0.0164, 0.0, 0.0])
            .unwrap()
            .source_parameters(&SourceConfig::default())
            .unwrap();
        assert!(close(p.m0, 0.0164 / 2.0_f64.sqrt(), 1e-15));
        assert!(close(p.mw, -7.29, 0.005), "Mw = {}", p.mw);
        // Configurable constant (Hanks–Kanamori).
        let hk = SourceConfig {
            mw_constant: 6.07,
            ..SourceConfig::default()
        };
        let q = SourceParameters::from_eigenvalues(p.eigenvalues, &hk).unwrap();
        assert!(close(q.mw, p.mw - 0.07, 1e-12));
    }

    #[test]
    fn regions_of_standard_sources() {
        let cfg = SourceConfig::default();
        let region = |e: [f64; 3]| SourceParameters::from_eigenvalues(e, &cfg).unwrap().region;
        assert_eq!(region([1.0, 0.0, -1.0]), SourceRegion::DoubleCouple);
        assert_eq!(region([2.0, -1.0, -1.0]), SourceRegion::Clvd);
        assert_eq!(region([1.0, 1.0, -2.0]), SourceRegion::Clvd);
        assert_eq!(region([3.0, 1.0, 1.0]), SourceRegion::TensileCrack);
        assert_eq!(region([1.0, 0.0, 0.0]), SourceRegion::TensileCrack);
        assert_eq!(region([-1.0, -1.0, -3.0]), SourceRegion::CompressiveCrack);
        assert_eq!(region([1.0, 1.0, 1.0]), SourceRegion::Explosion);
        assert_eq!(region([-1.0, -1.0, -1.0]), SourceRegion::Implosion);
        // Boundaries: |k| = 0.15 is still volume-neutral, |T| = 0.25 still DC.
        let th = RegionThresholds::default();
        assert_eq!(
            SourceRegion::classify(0.25, 0.15, &th).unwrap(),
            SourceRegion::DoubleCouple
        );
        assert_eq!(
            SourceRegion::classify(-0.2501, 0.0, &th).unwrap(),
            SourceRegion::Clvd
        );
        assert_eq!(
            SourceRegion::classify(-1.0, 0.1501, &th).unwrap(),
            SourceRegion::TensileCrack
        );
        let bad = RegionThresholds {
            k_shear: 0.5,
            k_isotropic: 0.4,
            ..th
        };
        assert!(SourceRegion::classify(0.0, 0.0, &bad).is_err());
    }

    #[test]
    fn reference_points_and_diamond() {
        let pts = uv_reference_points();
        assert_eq!(pts.len(), 9);
        let get = |name: &str| {
            pts.iter()
                .find(|p| p.name.starts_with(name))
                .map(|p| (p.u, p.v))
                .unwrap()
        };
        let expect = [
            ("explosion", (0.0, 1.0)),
            ("implosion", (0.0, -1.0)),
            ("+CLVD", (-1.0, 0.0)),
            ("-CLVD", (1.0, 0.0)),
            ("DC", (0.0, 0.0)),
            ("tensile crack", (-4.0 / 9.0, 5.0 / 9.0)),
            ("compressive crack", (4.0 / 9.0, -5.0 / 9.0)),
            ("+LVD", (-2.0 / 3.0, 1.0 / 3.0)),
            ("-LVD", (2.0 / 3.0, -1.0 / 3.0)),
        ];
        for (name, (u, v)) in expect {
            let (pu, pv) = get(name);
            assert!(
                close(pu, u, TOL) && close(pv, v, TOL),
                "{name}: ({pu}, {pv})"
            );
        }
        // The diamond's side vertices are the images of (T, k) = (±1, ±0.2).
        let d = uv_diamond_vertices();
        let (u, v) = hudson_u_v(1.0, 0.2).unwrap();
        assert!(close(u, d[1][0], TOL) && close(v, d[1][1], TOL));
        let (u, v) = hudson_u_v(-1.0, -0.2).unwrap();
        assert!(close(u, d[3][0], TOL) && close(v, d[3][1], TOL));
        let (u, v) = hudson_u_v(0.0, 1.0).unwrap();
        assert!(close(u, d[0][0], TOL) && close(v, d[0][1], TOL));
        assert!(uv_reference_points_for_poisson(0.5).is_err());
    }

    #[test]
    fn bad_input_is_rejected() {
        let cfg = SourceConfig::default();
        assert_eq!(
            SourceParameters::from_eigenvalues([0.0; 3], &cfg),
            Err(AnalysisError::ZeroTensor)
        );
        assert!(SourceParameters::from_eigenvalues([f64::NAN, 0.0, 1.0], &cfg).is_err());
        let mut m = [[0.0; 3]; 3];
        m[0][1] = 1.0;
        assert!(matches!(
            MomentTensor::new(m),
            Err(AnalysisError::NotSymmetric { .. })
        ));
        let sym = MomentTensor::symmetrized(m).unwrap();
        assert_eq!(sym.components()[0][1], 0.5);
        assert_eq!(sym.components()[1][0], 0.5);
        m[2][2] = f64::INFINITY;
        assert!(MomentTensor::symmetrized(m).is_err());
        assert!(hudson_u_v(1.5, 0.0).is_err());
        assert!(moment_magnitude(0.0, 6.0).is_err());
        assert!(moment_magnitude(-1.0, 6.0).is_err());
    }

    #[test]
    fn array_conversions_validate() {
        // Serde goes through these conversions (`try_from` / `into`).
        let t = MomentTensor::from_diagonal([3.0, 1.0, 1.0]).unwrap();
        let raw: [[f64; 3]; 3] = t.into();
        assert_eq!(raw, [[3.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        assert_eq!(MomentTensor::try_from(raw).unwrap(), t);
        let asym = [[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        assert!(MomentTensor::try_from(asym).is_err());
    }
}
