//! Least-squares fits: polynomials of any degree, straight lines, and the Mohr–Coulomb
//! envelope from triaxial peaks.
//!
//! Lab post-processing needs small, well-conditioned regressions: moduli are slopes of
//! stress–strain windows, c and φ come from a line through (σ3, σ1) peak pairs
//! (physics.md §8.4). Polynomials are solved by Householder QR of the Vandermonde matrix in
//! a centred and scaled abscissa (never by normal equations), then converted back to
//! ordinary ascending-power coefficients in x.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result, check_finite};

/// Highest polynomial degree accepted by [`polynomial_fit`]; beyond this the monomial
/// coefficients are numerically meaningless.
pub const MAX_POLYNOMIAL_DEGREE: usize = 20;

/// Intercepts with |σc′| ≤ this × max|σ1| are round-off and are reported as exactly 0, so a
/// cohesionless envelope does not fail the σc′ ≥ 0 check.
pub const INTERCEPT_ROUND_OFF: f64 = 1e-10;

/// Description stored in [`MohrCoulombFit::method`].
pub const MOHR_COULOMB_METHOD: &str =
    "least-squares line of peak σ1 against σ3 (Mohr–Coulomb, §8.4)";

/// A least-squares polynomial y ≈ Σ cᵢ xⁱ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolynomialFit {
    /// Coefficients c₀, c₁, … in ascending power of x (units of y / units of xⁱ).
    pub coefficients: Vec<f64>,
    /// Coefficient of determination 1 − SS_res/SS_tot (1 when y is constant).
    pub r_squared: f64,
    /// Residual standard deviation √(SS_res/(n − degree − 1)), units of y; 0 when
    /// n = degree + 1 (interpolation, no degrees of freedom left).
    pub residual_std: f64,
    /// Number of points fitted.
    pub n_points: usize,
}

impl PolynomialFit {
    /// Polynomial degree (number of coefficients − 1).
    pub fn degree(&self) -> usize {
        self.coefficients.len().saturating_sub(1)
    }

    /// Value of the fitted polynomial at x.
    pub fn eval(&self, x: f64) -> f64 {
        polynomial_eval(&self.coefficients, x)
    }
}

/// Evaluates Σ cᵢ xⁱ (coefficients in ascending power) by Horner's rule; 0 for no
/// coefficients.
pub fn polynomial_eval(coefficients: &[f64], x: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |acc, &c| acc * x + c)
}

fn check_pairs(what: &'static str, x: &[f64], y: &[f64]) -> Result<()> {
    if x.is_empty() {
        return Err(AnalysisError::Empty { what });
    }
    if y.len() != x.len() {
        return Err(AnalysisError::LengthMismatch {
            what,
            expected: x.len(),
            found: y.len(),
        });
    }
    check_finite(what, x)?;
    check_finite(what, y)
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// Least-squares polynomial of the given degree through (x, y).
///
/// Errors: empty or unequal inputs, NaN/∞, degree > [`MAX_POLYNOMIAL_DEGREE`], fewer
/// points or fewer distinct x values than degree + 1 (rank deficiency).
pub fn polynomial_fit(x: &[f64], y: &[f64], degree: usize) -> Result<PolynomialFit> {
    check_pairs("polynomial fit data", x, y)?;
    if degree > MAX_POLYNOMIAL_DEGREE {
        return Err(AnalysisError::InvalidParameter {
            name: "degree",
            value: degree as f64,
            reason: "polynomial degree must not exceed 20",
        });
    }
    let n = x.len();
    let p = degree + 1;
    if n < p {
        return Err(AnalysisError::TooFewPoints {
            what: "polynomial fit (degree + 1 points)",
            needed: p,
            got: n,
        });
    }
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    if sorted.len() < p {
        return Err(AnalysisError::RankDeficient(format!(
            "degree {degree} needs {p} distinct x values, got {}",
            sorted.len()
        )));
    }
    let (lo, hi) = (sorted[0], sorted[sorted.len() - 1]);
    let centre = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo);
    let scale = if half > 0.0 { half } else { 1.0 };
    let t: Vec<f64> = x.iter().map(|&xi| (xi - centre) / scale).collect();

    let a = DMatrix::from_fn(n, p, |i, j| t[i].powi(j as i32));
    let qr = a.qr();
    let r = qr.r();
    let mut qtb = DVector::from_column_slice(y);
    qr.q_tr_mul(&mut qtb);
    let rmax = (0..p).fold(0.0_f64, |m, j| m.max(r[(j, j)].abs()));
    if (0..p).any(|j| r[(j, j)].abs() <= 1e-12 * rmax) {
        return Err(AnalysisError::RankDeficient(
            "the Vandermonde matrix is numerically singular".to_string(),
        ));
    }
    // Back substitution R a = Qᵀy.
    let mut coef_t = vec![0.0; p];
    for j in (0..p).rev() {
        let s: f64 = (j + 1..p).map(|k| r[(j, k)] * coef_t[k]).sum();
        coef_t[j] = (qtb[j] - s) / r[(j, j)];
    }

    // Residuals from the well-conditioned scaled form.
    let mean_y = y.iter().sum::<f64>() / n as f64;
    let mut ss_res = 0.0;
    let mut ss_tot = 0.0;
    for (ti, yi) in t.iter().zip(y) {
        ss_res += (yi - polynomial_eval(&coef_t, *ti)).powi(2);
        ss_tot += (yi - mean_y).powi(2);
    }
    let r_squared = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    let residual_std = if n > p {
        (ss_res / (n - p) as f64).sqrt()
    } else {
        0.0
    };

    // Σ_j a_j ((x − c)/s)^j  →  Σ_i c_i x^i.
    let mut coefficients = vec![0.0; p];
    for (j, &aj) in coef_t.iter().enumerate() {
        let f = aj / scale.powi(j as i32);
        for (i, ci) in coefficients.iter_mut().enumerate().take(j + 1) {
            *ci += f * binomial(j, i) * (-centre).powi((j - i) as i32);
        }
    }
    Ok(PolynomialFit {
        coefficients,
        r_squared,
        residual_std,
        n_points: n,
    })
}

/// A least-squares straight line y ≈ intercept + slope·x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearFit {
    /// Slope dy/dx (units of y per unit of x).
    pub slope: f64,
    /// Value at x = 0 (units of y).
    pub intercept: f64,
    /// Coefficient of determination (1 when y is constant).
    pub r_squared: f64,
    /// Residual standard deviation √(SS_res/(n − 2)); 0 for two points.
    pub residual_std: f64,
    /// Number of points fitted.
    pub n_points: usize,
}

impl LinearFit {
    /// intercept + slope·x.
    pub fn eval(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// Least-squares line through (x, y); needs at least two distinct x values.
pub fn linear_fit(x: &[f64], y: &[f64]) -> Result<LinearFit> {
    let p = polynomial_fit(x, y, 1)?;
    Ok(LinearFit {
        slope: p.coefficients[1],
        intercept: p.coefficients[0],
        r_squared: p.r_squared,
        residual_std: p.residual_std,
        n_points: p.n_points,
    })
}

/// Mohr–Coulomb strength parameters from triaxial peaks (physics.md §8.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MohrCoulombFit {
    /// Cohesion c = σc′/(2√q) (Pa).
    pub cohesion: f64,
    /// Friction angle φ = asin((q − 1)/(q + 1)) (degrees).
    pub friction_angle_deg: f64,
    /// Fitted intercept σc′ of σ1 = σc′ + qσ3 (Pa), the apparent unconfined strength.
    pub intercept: f64,
    /// Fitted slope q = (1 + sin φ)/(1 − sin φ) (dimensionless).
    pub slope: f64,
    /// Coefficient of determination of the line.
    pub r_squared: f64,
    /// Number of (σ3, σ1) pairs.
    pub n_points: usize,
    /// How the envelope was obtained ([`MOHR_COULOMB_METHOD`]).
    pub method: String,
}

impl MohrCoulombFit {
    /// Peak σ1 (Pa) predicted at confinement σ3 (Pa): σc′ + qσ3.
    pub fn sigma1_at(&self, sigma3: f64) -> f64 {
        self.intercept + self.slope * sigma3
    }
}

/// Intercept σc′ (Pa) and slope q of the line σ1 = σc′ + qσ3 for cohesion c (Pa) and
/// friction angle φ (degrees): q = (1 + sin φ)/(1 − sin φ), σc′ = 2c cos φ/(1 − sin φ).
pub fn mohr_coulomb_line(cohesion: f64, friction_angle_deg: f64) -> (f64, f64) {
    let (s, c) = friction_angle_deg.to_radians().sin_cos();
    (2.0 * cohesion * c / (1.0 - s), (1.0 + s) / (1.0 - s))
}

/// Fits σ1 = σc′ + qσ3 to peak pairs (Pa, compression positive, σ3 ≥ 0) by least squares
/// and converts to c (Pa) and φ (degrees) (§8.4).
///
/// Errors: fewer than 2 pairs, unequal lengths, NaN/∞, negative σ3, fewer than two distinct
/// σ3 values, or a non-physical line: q ≤ 1 (φ ≤ 0) or σc′ < 0 (c < 0); the message then
/// gives the fitted intercept and slope. An intercept within round-off of zero
/// ([`INTERCEPT_ROUND_OFF`]) is set to 0.
pub fn mohr_coulomb_fit(sigma3: &[f64], sigma1: &[f64]) -> Result<MohrCoulombFit> {
    check_pairs("Mohr-Coulomb peaks", sigma3, sigma1)?;
    if sigma3.len() < 2 {
        return Err(AnalysisError::TooFewPoints {
            what: "Mohr-Coulomb fit",
            needed: 2,
            got: sigma3.len(),
        });
    }
    if let Some(i) = sigma3.iter().position(|&s| s < 0.0) {
        return Err(AnalysisError::InvalidInput(format!(
            "sigma3[{i}] = {} Pa is tensile; the §8.4 line needs sigma3 >= 0",
            sigma3[i]
        )));
    }
    let mut line = linear_fit(sigma3, sigma1)?;
    let scale = sigma1.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
    if line.intercept.abs() <= INTERCEPT_ROUND_OFF * scale {
        line.intercept = 0.0;
    }
    let q = line.slope;
    if q <= 1.0 {
        return Err(AnalysisError::NonPhysical(format!(
            "slope q = {q} <= 1 (intercept {} Pa) implies a friction angle <= 0",
            line.intercept
        )));
    }
    if line.intercept < 0.0 {
        return Err(AnalysisError::NonPhysical(format!(
            "intercept {} Pa < 0 (slope {q}) implies negative cohesion",
            line.intercept
        )));
    }
    Ok(MohrCoulombFit {
        cohesion: line.intercept / (2.0 * q.sqrt()),
        friction_angle_deg: ((q - 1.0) / (q + 1.0)).asin().to_degrees(),
        intercept: line.intercept,
        slope: q,
        r_squared: line.r_squared,
        n_points: line.n_points,
        method: MOHR_COULOMB_METHOD.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn quadratic_recovered_exactly() {
        let c = [3.5, -2.0, 0.25];
        let x: Vec<f64> = (0..25).map(|i| -3.0 + 0.37 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|&xi| polynomial_eval(&c, xi)).collect();
        let fit = polynomial_fit(&x, &y, 2).unwrap();
        assert_eq!(fit.degree(), 2);
        for (a, b) in fit.coefficients.iter().zip(c) {
            assert!((a - b).abs() < 1e-9, "{:?}", fit.coefficients);
        }
        assert!((fit.r_squared - 1.0).abs() < 1e-12);
        assert!(fit.residual_std < 1e-9);
        assert!((fit.eval(10.0) - polynomial_eval(&c, 10.0)).abs() < 1e-8);
    }

    #[test]
    fn cubic_on_large_abscissae() {
        // Stress-like x (Pa): scaling keeps the QR well conditioned.
        let c = [1.0, 2.0e-7, -3.0e-14, 4.0e-21];
        let x: Vec<f64> = (0..40).map(|i| 1.0e6 + 2.5e5 * i as f64).collect();
        let y: Vec<f64> = x.iter().map(|&xi| polynomial_eval(&c, xi)).collect();
        let fit = polynomial_fit(&x, &y, 3).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert!(rel(fit.eval(*xi), *yi) < 1e-9);
        }
        for (a, b) in fit.coefficients.iter().zip(c) {
            assert!(rel(*a, b) < 1e-6, "{a} vs {b}");
        }
    }

    #[test]
    fn least_squares_line_with_known_residuals() {
        // Hand-computed least squares for four points.
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [2.0, 2.0, 6.0, 6.0];
        // x̄ = 1.5, ȳ = 4, Sxy = (−1.5)(−2)+(−0.5)(−2)+(0.5)(2)+(1.5)(2) = 8, Sxx = 5.
        let fit = linear_fit(&x, &y).unwrap();
        assert!((fit.slope - 1.6).abs() < 1e-12);
        assert!((fit.intercept - 1.6).abs() < 1e-12);
        // SS_tot = 16, SS_res = 16 − 1.6·8 = 3.2 → R² = 0.8, s = √(3.2/2).
        assert!((fit.r_squared - 0.8).abs() < 1e-12);
        assert!((fit.residual_std - 1.6_f64.sqrt()).abs() < 1e-12);
        assert!((fit.eval(2.0) - 4.8).abs() < 1e-12);
    }

    #[test]
    fn fit_errors() {
        assert!(matches!(
            polynomial_fit(&[], &[], 1),
            Err(AnalysisError::Empty { .. })
        ));
        assert!(matches!(
            polynomial_fit(&[1.0, 2.0], &[1.0], 1),
            Err(AnalysisError::LengthMismatch { .. })
        ));
        assert!(matches!(
            polynomial_fit(&[1.0, 2.0], &[1.0, 2.0], 2),
            Err(AnalysisError::TooFewPoints { .. })
        ));
        assert!(matches!(
            polynomial_fit(&[1.0, 1.0, 2.0], &[1.0, 2.0, 3.0], 2),
            Err(AnalysisError::RankDeficient(_))
        ));
        assert!(matches!(
            polynomial_fit(&[1.0, f64::NAN], &[1.0, 2.0], 1),
            Err(AnalysisError::NonFinite { .. })
        ));
        let x: Vec<f64> = (0..30).map(f64::from).collect();
        assert!(polynomial_fit(&x, &x, 21).is_err());
        // Degree 0 is the mean.
        let f = polynomial_fit(&[1.0, 2.0, 3.0], &[1.0, 2.0, 6.0], 0).unwrap();
        assert!((f.coefficients[0] - 3.0).abs() < 1e-12);
        // Constant y: R² = 1 by convention.
        let f = linear_fit(&[1.0, 2.0, 3.0], &[5.0, 5.0, 5.0]).unwrap();
        assert_eq!(f.r_squared, 1.0);
        assert!(f.slope.abs() < 1e-12);
    }

    #[test]
    fn mohr_coulomb_exact_recovery() {
        for (c, phi) in [(1.42e6, 23.0), (25.0e6, 45.0), (0.0, 30.0)] {
            let (intercept, q) = mohr_coulomb_line(c, phi);
            let s3 = [0.0, 1.0e6, 2.5e6, 5.0e6, 10.0e6];
            let s1: Vec<f64> = s3.iter().map(|s| intercept + q * s).collect();
            let fit = mohr_coulomb_fit(&s3, &s1).unwrap();
            // Relative 1e-9 for c > 0; for c = 0 the round-off snap gives exactly 0.
            assert!((fit.cohesion - c).abs() <= 1e-9 * c, "c {}", fit.cohesion);
            assert!((fit.friction_angle_deg - phi).abs() < 1e-9);
            assert!(rel(fit.slope, q) < 1e-12);
            assert!((fit.r_squared - 1.0).abs() < 1e-12);
            assert_eq!(fit.method, MOHR_COULOMB_METHOD);
            assert_eq!(fit.n_points, 5);
            assert!(rel(fit.sigma1_at(3.0e6), intercept + q * 3.0e6) < 1e-12);
        }
        // §8.4 sanity numbers: φ = 23° → q = 2.283, c = 1.42 MPa → σc′ = 4.29 MPa.
        let (intercept, q) = mohr_coulomb_line(1.42e6, 23.0);
        assert!((q - 2.283).abs() < 5e-4);
        assert!((intercept - 4.29e6).abs() < 5e3);
    }

    #[test]
    fn mohr_coulomb_errors() {
        assert!(matches!(
            mohr_coulomb_fit(&[0.0], &[1.0e7]),
            Err(AnalysisError::TooFewPoints { .. })
        ));
        // q < 1.
        assert!(matches!(
            mohr_coulomb_fit(&[0.0, 1.0e6], &[1.0e7, 1.05e7]),
            Err(AnalysisError::NonPhysical(_))
        ));
        // Negative intercept.
        assert!(matches!(
            mohr_coulomb_fit(&[1.0e6, 2.0e6], &[1.0e6, 5.0e6]),
            Err(AnalysisError::NonPhysical(_))
        ));
        // Same σ3 twice.
        assert!(matches!(
            mohr_coulomb_fit(&[1.0e6, 1.0e6], &[1.0e7, 1.1e7]),
            Err(AnalysisError::RankDeficient(_))
        ));
        // Tensile σ3.
        assert!(mohr_coulomb_fit(&[-1.0e6, 1.0e6], &[1.0e7, 2.0e7]).is_err());
    }
}
