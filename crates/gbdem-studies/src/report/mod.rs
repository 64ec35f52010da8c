//! Reports: the comparison rules (does a trend have the paper's direction, does a value agree
//! with the paper's), the reproduction report and the calibration report, as a
//! [`doc::Document`] rendered to Markdown and self-contained HTML. No I/O here (see
//! [`crate::files`]).
//!
//! **Rules.**
//! * A value *agrees* with the paper's when it is within 15 % of it
//!   ([`crate::paper::CALIBRATED_WITHIN`], the paper's own calibration criterion).
//! * A trend's direction is the sign of the least-squares slope of the per-point means
//!   against the swept value, *confirmed* by the end points (last − first of the same sign);
//!   slope and end points disagreeing is "no clear direction". A trend *matches the paper's
//!   direction* only when its direction is the paper's. The change is called "within the
//!   scatter over seeds" when |last − first| < √(std_first² + std_last²).

pub mod base64;
pub mod calibration;
pub mod doc;
pub mod reproduce;

pub use doc::{Block, Document, to_html, to_markdown};

pub use crate::format::{fixed, pct, pm, sig};

/// (gbdem − reference)/reference in per cent.
pub fn diff_pct(gbdem: f64, reference: f64) -> f64 {
    if reference != 0.0 {
        (gbdem - reference) / reference * 100.0
    } else {
        f64::NAN
    }
}

/// Whether a gbdem value agrees with a reference (within 15 %).
pub fn agrees(gbdem: f64, reference: f64) -> bool {
    let d = diff_pct(gbdem, reference);
    d.is_finite() && d.abs() <= crate::paper::CALIBRATED_WITHIN * 100.0
}

/// A trend direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Increases with the swept value.
    Rises,
    /// Decreases with the swept value.
    Falls,
}

impl Direction {
    /// "rises" or "falls".
    pub fn word(self) -> &'static str {
        match self {
            Direction::Rises => "rises",
            Direction::Falls => "falls",
        }
    }
}

/// How a gbdem trend compares with the paper's direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrendVerdict {
    /// The paper's direction.
    pub expected: Direction,
    /// gbdem's direction (None: no clear direction or too few points).
    pub observed: Option<Direction>,
    /// Mean at the first (smallest) swept value with a value.
    pub first: f64,
    /// Mean at the last (largest) swept value with a value.
    pub last: f64,
    /// The swept values of `first` and `last` (the ends of the points with a value, which
    /// are the sweep's ends unless an end point has none).
    pub first_x: f64,
    /// See `first_x`.
    pub last_x: f64,
    /// Least-squares slope of the means (per unit of the swept value).
    pub slope: f64,
    /// Whether |last − first| is below the combined scatter over seeds of the two ends.
    pub within_scatter: bool,
    /// The combined scatter over seeds of the two ends: their standard deviations in
    /// quadrature (NaN without two points).
    pub scatter: f64,
    /// Whether the means change in the same direction at every step (sorted by the swept
    /// value; false without two points).
    pub monotonic: bool,
    /// Points with a value (a trend needs two at distinct swept values).
    pub points: usize,
    /// Distinct swept values among them.
    pub distinct_x: usize,
}

impl TrendVerdict {
    /// Whether gbdem's direction is the paper's, with a change larger than the scatter over
    /// seeds (a change within the scatter does not confirm a direction).
    pub fn matches(&self) -> bool {
        self.observed == Some(self.expected) && !self.within_scatter
    }

    /// Whether there were points enough (two at distinct swept values) for a slope.
    pub fn has_slope(&self) -> bool {
        !self.slope.is_nan()
    }

    /// `detail()` if there is a slope, else nothing (a sentence then skips the numbers).
    pub fn detail(&self, detail: impl FnOnce() -> String) -> String {
        if self.has_slope() {
            detail()
        } else {
            String::new()
        }
    }

    /// "matches the paper's direction", "is too small to confirm the paper's direction" (the
    /// paper's direction, but within the scatter over seeds), "does not match the paper's
    /// direction", or (fewer than two points) "cannot be compared with the paper's direction".
    pub fn phrase(&self) -> &'static str {
        if !self.has_slope() {
            "cannot be compared with the paper's direction"
        } else if self.matches() {
            "matches the paper's direction"
        } else if self.observed == Some(self.expected) {
            "is too small to confirm the paper's direction"
        } else {
            "does not match the paper's direction"
        }
    }

    /// What gbdem does, in words ("falls", "rises", "shows no clear direction").
    pub fn observed_words(&self) -> String {
        let d = match self.observed {
            Some(d) => d.word().to_string(),
            None if self.points == 0 => return "has no point with a value".into(),
            None if !self.has_slope() => {
                return format!(
                    "has too few points for a trend ({} with a value, at {} distinct swept value(s))",
                    self.points, self.distinct_x
                );
            }
            None => "shows no clear direction".into(),
        };
        if self.within_scatter {
            format!("{d} (the change is within the scatter over seeds)")
        } else {
            d
        }
    }
}

/// Judge the trend of `mean` (± `std`) against `x` (any order; sorted here) against the
/// expected direction.
pub fn trend(x: &[f64], mean: &[f64], std: &[f64], expected: Direction) -> TrendVerdict {
    let mut pts: Vec<(f64, f64, f64)> = x
        .iter()
        .zip(mean)
        .zip(std)
        .map(|((&x, &m), &s)| (x, m, s))
        .filter(|(x, m, _)| x.is_finite() && m.is_finite())
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let distinct_x =
        pts.windows(2).filter(|w| w[0].0 != w[1].0).count() + usize::from(!pts.is_empty());
    let none = TrendVerdict {
        expected,
        observed: None,
        first: pts.first().map_or(f64::NAN, |p| p.1),
        last: pts.last().map_or(f64::NAN, |p| p.1),
        first_x: pts.first().map_or(f64::NAN, |p| p.0),
        last_x: pts.last().map_or(f64::NAN, |p| p.0),
        slope: f64::NAN,
        within_scatter: false,
        scatter: f64::NAN,
        monotonic: false,
        points: pts.len(),
        distinct_x,
    };
    if pts.len() < 2 {
        return none;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 {
        return none;
    }
    let slope = sxy / sxx;
    let (f, l) = (pts[0], pts[pts.len() - 1]);
    let change = l.1 - f.1;
    let observed = if slope > 0.0 && change > 0.0 {
        Some(Direction::Rises)
    } else if slope < 0.0 && change < 0.0 {
        Some(Direction::Falls)
    } else {
        None
    };
    let spread = |s: f64| if s.is_finite() { s * s } else { 0.0 };
    let scatter = (spread(f.2) + spread(l.2)).sqrt();
    TrendVerdict {
        expected,
        observed,
        first: f.1,
        last: l.1,
        first_x: f.0,
        last_x: l.0,
        slope,
        within_scatter: change.abs() < scatter,
        scatter,
        monotonic: pts.windows(2).all(|w| w[1].1 < w[0].1)
            || pts.windows(2).all(|w| w[1].1 > w[0].1),
        points: pts.len(),
        distinct_x,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_formats() {
        assert_eq!(sig(13.02, 4), "13.02");
        assert_eq!(sig(9.16, 4), "9.16");
        assert_eq!(sig(1234.6, 3), "1235");
        assert_eq!(sig(0.000123456, 3), "0.000123");
        assert_eq!(pm(2.5, 0.25, 2), "2.50 ± 0.25");
        assert_eq!(pm(2.5, f64::NAN, 1), "2.5");
        assert_eq!(pct(diff_pct(11.0, 10.0)), "+10.0 %");
        assert!(agrees(11.4, 10.0) && !agrees(11.6, 10.0) && !agrees(1.0, 0.0));
    }

    #[test]
    fn trend_directions() {
        let x = [0.15, 0.30, 0.45, 0.60, 0.75];
        let falls = [11.9, 11.0, 10.2, 9.6, 9.1];
        let t = trend(&x, &falls, &[0.1; 5], Direction::Falls);
        assert!(t.matches() && !t.within_scatter);
        assert_eq!(t.phrase(), "matches the paper's direction");
        assert_eq!((t.first, t.last), (11.9, 9.1));
        let t = trend(&x, &falls, &[0.1; 5], Direction::Rises);
        assert!(!t.matches());
        assert_eq!(t.phrase(), "does not match the paper's direction");
        // slope and ends disagree: no clear direction
        let t = trend(
            &x,
            &[11.0, 8.0, 10.0, 14.0, 10.5],
            &[0.0; 5],
            Direction::Rises,
        );
        assert_eq!(t.observed, None);
        assert!(!t.matches());
        // unsorted input, change within the scatter
        let t = trend(
            &[3.0, 1.0, 2.0],
            &[1.1, 1.0, 1.05],
            &[0.5, 0.5, 0.5],
            Direction::Rises,
        );
        assert!(!t.matches() && t.within_scatter && t.observed == Some(Direction::Rises));
        assert!(t.observed_words().contains("within the scatter"));
        assert_eq!(t.phrase(), "is too small to confirm the paper's direction");
        let one = trend(&[1.0, 2.0], &[1.0, f64::NAN], &[0.0, 0.0], Direction::Rises);
        assert_eq!((one.observed, one.points), (None, 1));
        assert_eq!(
            one.observed_words(),
            "has too few points for a trend (1 with a value, at 1 distinct swept value(s))"
        );
        let flat = trend(&[2.0, 2.0], &[1.0, 3.0], &[0.0, 0.0], Direction::Rises);
        assert!(!flat.has_slope() && flat.points == 2 && flat.distinct_x == 1);
        // an end point without a value: the ends are those of the points with one
        let t = trend(
            &[1.0, 2.0, 3.0],
            &[1.0, 2.0, f64::NAN],
            &[0.0; 3],
            Direction::Rises,
        );
        assert_eq!((t.first_x, t.last_x, t.last), (1.0, 2.0, 2.0));
        assert_eq!(
            one.phrase(),
            "cannot be compared with the paper's direction"
        );
    }
}
