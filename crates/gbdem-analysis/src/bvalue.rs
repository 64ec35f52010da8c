//! Gutenberg–Richter b-value of an acoustic-emission magnitude catalogue.
//!
//! The slope of log10 N(≥M) = a − bM is the standard summary of an AE catalogue; DEM
//! studies compare it with laboratory values (b ≈ 1–1.5) and watch it fall before failure.
//! This module estimates b by the Aki (1965) – Utsu (1966) maximum-likelihood formula
//!
//! b = log10(e) / (mean(M) − (Mc − ΔM/2)),
//!
//! over the events with M ≥ Mc, where ΔM is the magnitude binning (0 for continuous
//! magnitudes) and Mc the completeness magnitude, either given or estimated by maximum
//! curvature (Wiemer & Wyss 2000) plus an optional correction (Woessner & Wiemer 2005).
//! Magnitudes are dimensionless (Mw or Me); nothing here depends on their scale.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::{AnalysisError, Result, check_finite, check_range};

/// How the completeness magnitude Mc is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Completeness {
    /// Use this Mc. For binned magnitudes it is raised to the next bin value if it falls
    /// between bins, so that "M ≥ Mc" selects whole bins.
    Fixed(f64),
    /// Maximum curvature: Mc is the magnitude of the most populated bin of the
    /// non-cumulative frequency–magnitude histogram, plus `correction` (magnitude units;
    /// Woessner & Wiemer recommend +0.2 because MAXC tends to underestimate Mc). Ties go to
    /// the smaller magnitude.
    MaxCurvature {
        /// Added to the maximum-curvature magnitude.
        correction: f64,
    },
}

impl Default for Completeness {
    /// Maximum curvature with the +0.2 correction of Woessner & Wiemer (2005).
    fn default() -> Self {
        Self::MaxCurvature { correction: 0.2 }
    }
}

/// Settings for [`b_value`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BValueConfig {
    /// Magnitude bin width ΔM of the catalogue (magnitude units). 0 (default) means
    /// continuous magnitudes. With ΔM > 0 every magnitude must lie on a grid
    /// M_min + iΔM (to 10⁻⁶ΔM).
    pub magnitude_bin: f64,
    /// How Mc is chosen; default maximum curvature + 0.2.
    pub completeness: Completeness,
    /// Histogram bin width used by maximum curvature for continuous magnitudes (bins
    /// [iw, (i+1)w), Mc = lower edge of the fullest bin). Default 0.1. Binned catalogues
    /// use ΔM and bin centres instead.
    pub histogram_bin_width: f64,
    /// Minimum number of events with M ≥ Mc (default 2, the least the Shi–Bolt error
    /// needs; a b-value from fewer than ~100 events is poorly constrained).
    pub min_events: usize,
}

impl Default for BValueConfig {
    fn default() -> Self {
        Self {
            magnitude_bin: 0.0,
            completeness: Completeness::default(),
            histogram_bin_width: 0.1,
            min_events: 2,
        }
    }
}

/// Result of [`b_value`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BValue {
    /// Maximum-likelihood b-value.
    pub b: f64,
    /// a-value of log10 N(≥M) = a − bM, computed as log10(n) + b·Mc.
    pub a: f64,
    /// Completeness magnitude used (after correction and, for binned data, snapping to
    /// the bin grid).
    pub mc: f64,
    /// Raw maximum-curvature magnitude before the correction (None for a fixed Mc).
    pub mc_max_curvature: Option<f64>,
    /// Magnitude bin width ΔM used in the estimator.
    pub magnitude_bin: f64,
    /// Number of events with M ≥ Mc.
    pub n: usize,
    /// Mean magnitude of those events.
    pub mean_magnitude: f64,
    /// Shi & Bolt (1982) standard error ln(10)·b²·√(Σ(Mᵢ − M̄)²/(n(n−1))).
    pub std_error_shi_bolt: f64,
    /// Aki (1965) standard error b/√n.
    pub std_error_aki: f64,
}

/// One bin of the frequency–magnitude distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FmdBin {
    /// Bin magnitude: the bin value for binned catalogues, the lower edge for continuous.
    pub magnitude: f64,
    /// Number of events in the bin.
    pub count: usize,
    /// Number of events in this and all larger bins, N(≥ magnitude).
    pub cumulative: usize,
}

/// The bin grid: binned catalogues use value bins origin + iΔM (round), continuous ones
/// bins [iw, (i+1)w) (floor).
struct Grid {
    origin: f64,
    width: f64,
    binned: bool,
}

impl Grid {
    fn new(magnitudes: &[f64], magnitude_bin: f64, histogram_bin_width: f64) -> Result<Self> {
        if magnitude_bin > 0.0 {
            let origin = magnitudes.iter().copied().fold(f64::INFINITY, f64::min);
            let grid = Self {
                origin,
                width: magnitude_bin,
                binned: true,
            };
            for (i, &m) in magnitudes.iter().enumerate() {
                let idx = grid.index(m)?;
                if (m - grid.value(idx)).abs() > 1e-6 * magnitude_bin {
                    return Err(AnalysisError::InvalidInput(format!(
                        "magnitude {m} at index {i} is not on the grid {origin} + i*{magnitude_bin}"
                    )));
                }
            }
            Ok(grid)
        } else {
            if !(histogram_bin_width.is_finite() && histogram_bin_width > 0.0) {
                return Err(AnalysisError::InvalidParameter {
                    name: "histogram_bin_width",
                    value: histogram_bin_width,
                    reason: "must be finite and > 0",
                });
            }
            Ok(Self {
                origin: 0.0,
                width: histogram_bin_width,
                binned: false,
            })
        }
    }

    fn index(&self, m: f64) -> Result<i64> {
        let x = (m - self.origin) / self.width;
        let x = if self.binned { x.round() } else { x.floor() };
        if x.abs() > 1e15 {
            return Err(AnalysisError::InvalidInput(format!(
                "magnitude {m} is too far from the bin origin for bin width {}",
                self.width
            )));
        }
        Ok(x as i64)
    }

    fn value(&self, idx: i64) -> f64 {
        self.origin + idx as f64 * self.width
    }

    fn histogram(&self, magnitudes: &[f64]) -> Result<BTreeMap<i64, usize>> {
        let mut h = BTreeMap::new();
        for &m in magnitudes {
            *h.entry(self.index(m)?).or_insert(0) += 1;
        }
        Ok(h)
    }
}

fn check_catalogue(magnitudes: &[f64], magnitude_bin: f64) -> Result<()> {
    if magnitudes.is_empty() {
        return Err(AnalysisError::Empty { what: "magnitudes" });
    }
    check_finite("magnitudes", magnitudes)?;
    check_range(
        "magnitude_bin",
        magnitude_bin,
        0.0,
        f64::MAX,
        "must be finite and >= 0",
    )
}

/// Non-cumulative and cumulative frequency–magnitude distribution, bins in ascending
/// magnitude. `magnitude_bin` > 0: bins are the catalogue's value grid; 0: bins
/// [iw, (i+1)w) with w = `histogram_bin_width`. Empty bins inside the range are included.
pub fn frequency_magnitude(
    magnitudes: &[f64],
    magnitude_bin: f64,
    histogram_bin_width: f64,
) -> Result<Vec<FmdBin>> {
    check_catalogue(magnitudes, magnitude_bin)?;
    let grid = Grid::new(magnitudes, magnitude_bin, histogram_bin_width)?;
    let h = grid.histogram(magnitudes)?;
    let (Some((&lo, _)), Some((&hi, _))) = (h.first_key_value(), h.last_key_value()) else {
        return Err(AnalysisError::Empty { what: "magnitudes" });
    };
    if hi - lo > 10_000_000 {
        return Err(AnalysisError::InvalidInput(
            "magnitude range spans more than 10^7 bins".to_string(),
        ));
    }
    let mut bins: Vec<FmdBin> = (lo..=hi)
        .map(|i| FmdBin {
            magnitude: grid.value(i),
            count: h.get(&i).copied().unwrap_or(0),
            cumulative: 0,
        })
        .collect();
    let mut total = 0;
    for bin in bins.iter_mut().rev() {
        total += bin.count;
        bin.cumulative = total;
    }
    Ok(bins)
}

/// Maximum-curvature completeness magnitude (without correction): the magnitude of the
/// most populated histogram bin (bin value for binned catalogues, lower edge for
/// continuous ones; ties → smaller magnitude). Arguments as in [`frequency_magnitude`].
pub fn max_curvature_mc(
    magnitudes: &[f64],
    magnitude_bin: f64,
    histogram_bin_width: f64,
) -> Result<f64> {
    check_catalogue(magnitudes, magnitude_bin)?;
    let grid = Grid::new(magnitudes, magnitude_bin, histogram_bin_width)?;
    let h = grid.histogram(magnitudes)?;
    let mut best: Option<(i64, usize)> = None;
    for (&idx, &count) in &h {
        if best.is_none_or(|(_, c)| count > c) {
            best = Some((idx, count));
        }
    }
    best.map(|(idx, _)| grid.value(idx))
        .ok_or(AnalysisError::Empty { what: "magnitudes" })
}

/// Aki–Utsu maximum-likelihood b-value of a magnitude catalogue (any order).
///
/// Errors: empty catalogue, NaN/∞, negative ΔM, off-grid magnitudes for ΔM > 0, fewer
/// than `min_events` (or 2) events above Mc, or mean(M) ≤ Mc − ΔM/2 (b unbounded).
pub fn b_value(magnitudes: &[f64], config: &BValueConfig) -> Result<BValue> {
    check_catalogue(magnitudes, config.magnitude_bin)?;
    let dm = config.magnitude_bin;
    let grid = Grid::new(magnitudes, dm, config.histogram_bin_width)?;
    let (raw_mc, mc_max_curvature) = match config.completeness {
        Completeness::Fixed(mc) => {
            check_range("mc", mc, f64::MIN, f64::MAX, "must be finite")?;
            (mc, None)
        }
        Completeness::MaxCurvature { correction } => {
            check_range(
                "correction",
                correction,
                f64::MIN,
                f64::MAX,
                "must be finite",
            )?;
            let m = max_curvature_mc(magnitudes, dm, config.histogram_bin_width)?;
            (m + correction, Some(m))
        }
    };
    let (mc, keep_from) = if grid.binned {
        let idx = ((raw_mc - grid.origin) / dm - 1e-6).ceil();
        let mc = grid.origin + idx * dm;
        (mc, mc - 1e-6 * dm)
    } else {
        (raw_mc, raw_mc)
    };
    let selected: Vec<f64> = magnitudes
        .iter()
        .copied()
        .filter(|&m| m >= keep_from)
        .collect();
    let n = selected.len();
    let needed = config.min_events.max(2);
    if n < needed {
        return Err(AnalysisError::TooFewPoints {
            what: "events with M >= Mc for the b-value",
            needed,
            got: n,
        });
    }
    let nf = n as f64;
    let mean = selected.iter().sum::<f64>() / nf;
    let denom = mean - (mc - dm / 2.0);
    if denom <= 0.0 {
        return Err(AnalysisError::InvalidInput(format!(
            "mean magnitude {mean} does not exceed Mc - dM/2 = {}; b is unbounded",
            mc - dm / 2.0
        )));
    }
    let b = std::f64::consts::LOG10_E / denom;
    let ss: f64 = selected.iter().map(|m| (m - mean).powi(2)).sum();
    Ok(BValue {
        b,
        a: nf.log10() + b * mc,
        mc,
        mc_max_curvature,
        magnitude_bin: dm,
        n,
        mean_magnitude: mean,
        std_error_shi_bolt: std::f64::consts::LN_10 * b * b * (ss / (nf * (nf - 1.0))).sqrt(),
        std_error_aki: b / nf.sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Exp};

    /// Continuous Gutenberg–Richter magnitudes: M = m_min + Exp(b·ln 10).
    fn catalogue(b: f64, m_min: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let exp = Exp::new(b * std::f64::consts::LN_10).unwrap();
        (0..n).map(|_| m_min + exp.sample(&mut rng)).collect()
    }

    fn binned(mags: &[f64], dm: f64) -> Vec<f64> {
        mags.iter().map(|m| (m / dm).round() * dm).collect()
    }

    #[test]
    fn continuous_catalogue_recovers_b() {
        for (b_true, seed) in [(1.0, 11), (1.5, 12)] {
            let mags = catalogue(b_true, -7.95, 10_000, seed);
            let fixed = BValueConfig {
                completeness: Completeness::Fixed(-7.95),
                ..BValueConfig::default()
            };
            let r = b_value(&mags, &fixed).unwrap();
            assert_eq!(r.n, 10_000);
            assert!((r.b - b_true).abs() < 0.05, "b = {} vs {b_true}", r.b);
            // The standard errors are about b/sqrt(n) for an exponential sample.
            assert!((r.std_error_aki - r.b / 100.0).abs() < 1e-12);
            assert!((r.std_error_shi_bolt / r.std_error_aki - 1.0).abs() < 0.1);
            // a-value: log10 N(>= Mc) = a - b Mc.
            assert!((r.a - (4.0 + r.b * -7.95)).abs() < 1e-9);

            // Maximum curvature: data start at -7.95, so the bin [-8.0, -7.9) is only
            // half full and the fullest bin is [-7.9, -7.8).
            let mc = max_curvature_mc(&mags, 0.0, 0.1).unwrap();
            assert!((mc - -7.9).abs() < 1e-9, "mc = {mc}");
            let r = b_value(&mags, &BValueConfig::default()).unwrap();
            assert!((r.mc - (-7.9 + 0.2)).abs() < 1e-9);
            assert_eq!(
                r.mc_max_curvature.map(|m| (m - -7.9).abs() < 1e-9),
                Some(true)
            );
            assert!((r.b - b_true).abs() < 0.05, "b = {} vs {b_true}", r.b);
        }
    }

    #[test]
    fn binned_catalogue_recovers_b() {
        for (b_true, seed) in [(1.0, 21), (1.5, 22)] {
            // Continuous from -0.05 then rounded to 0.1: bin 0.0 is the first full bin.
            let mags = binned(&catalogue(b_true, -0.05, 20_000, seed), 0.1);
            let cfg = BValueConfig {
                magnitude_bin: 0.1,
                completeness: Completeness::Fixed(0.0),
                ..BValueConfig::default()
            };
            let r = b_value(&mags, &cfg).unwrap();
            assert_eq!(r.n, mags.len());
            assert!((r.b - b_true).abs() < 0.05, "b = {} vs {b_true}", r.b);
            // Ignoring the binning correction biases b upwards noticeably.
            let naive = b_value(
                &mags,
                &BValueConfig {
                    magnitude_bin: 0.0,
                    completeness: Completeness::Fixed(0.0),
                    ..BValueConfig::default()
                },
            );
            assert!(naive.unwrap().b > r.b + 0.05);

            let cfg = BValueConfig {
                magnitude_bin: 0.1,
                completeness: Completeness::MaxCurvature { correction: 0.0 },
                ..BValueConfig::default()
            };
            let r = b_value(&mags, &cfg).unwrap();
            assert!(r.mc.abs() < 1e-9, "mc = {}", r.mc);
            assert!((r.b - b_true).abs() < 0.05);
            let cfg = BValueConfig {
                magnitude_bin: 0.1,
                ..BValueConfig::default()
            };
            let r = b_value(&mags, &cfg).unwrap();
            assert!((r.mc - 0.2).abs() < 1e-9, "mc = {}", r.mc);
            assert!((r.b - b_true).abs() < 0.05);
            // A fixed Mc between bins is raised to the next bin.
            let cfg = BValueConfig {
                magnitude_bin: 0.1,
                completeness: Completeness::Fixed(0.15),
                ..BValueConfig::default()
            };
            let r = b_value(&mags, &cfg).unwrap();
            assert!((r.mc - 0.2).abs() < 1e-9);
        }
    }

    #[test]
    fn exact_two_bin_catalogue() {
        // Binned ΔM = 1: three events at 0 and one at 1. mean = 0.25, Mc - ΔM/2 = -0.5,
        // b = log10(e)/0.75.
        let mags = [0.0, 0.0, 1.0, 0.0];
        let cfg = BValueConfig {
            magnitude_bin: 1.0,
            completeness: Completeness::Fixed(0.0),
            ..BValueConfig::default()
        };
        let r = b_value(&mags, &cfg).unwrap();
        assert!((r.b - std::f64::consts::LOG10_E / 0.75).abs() < 1e-12);
        assert!((r.a - 4.0_f64.log10()).abs() < 1e-12);
        let fmd = frequency_magnitude(&mags, 1.0, 0.1).unwrap();
        assert_eq!(fmd.len(), 2);
        assert_eq!((fmd[0].count, fmd[0].cumulative), (3, 4));
        assert_eq!((fmd[1].count, fmd[1].cumulative), (1, 1));
        assert!((fmd[1].magnitude - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_catalogues_are_rejected() {
        let cfg = BValueConfig::default();
        assert!(matches!(
            b_value(&[], &cfg),
            Err(AnalysisError::Empty { .. })
        ));
        assert!(matches!(
            b_value(&[1.0, f64::NAN], &cfg),
            Err(AnalysisError::NonFinite { .. })
        ));
        let fixed = BValueConfig {
            completeness: Completeness::Fixed(1.0),
            ..cfg
        };
        // All events at Mc: b unbounded.
        assert!(b_value(&[1.0, 1.0, 1.0], &fixed).is_err());
        // Too few events above Mc.
        assert!(matches!(
            b_value(&[0.0, 0.5, 2.0], &fixed),
            Err(AnalysisError::TooFewPoints { .. })
        ));
        // Off-grid magnitudes in a binned catalogue.
        let binned = BValueConfig {
            magnitude_bin: 0.1,
            ..fixed
        };
        assert!(b_value(&[1.0, 1.1, 1.234], &binned).is_err());
        let neg = BValueConfig {
            magnitude_bin: -0.1,
            ..fixed
        };
        assert!(b_value(&[1.0, 2.0], &neg).is_err());
        let bad_width = BValueConfig {
            histogram_bin_width: 0.0,
            ..cfg
        };
        assert!(b_value(&[1.0, 2.0], &bad_width).is_err());
    }
}
