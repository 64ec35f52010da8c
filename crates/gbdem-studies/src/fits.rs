//! Polynomial fits of summary columns against a swept value.
//!
//! The fit is a least-squares polynomial ([`gbdem_analysis::fit::polynomial_fit`]) through the
//! per-point **means** over seeds (with the same number of seeds at every point this gives
//! the same coefficients as a fit through every case; R² is that of the means, as for the
//! paper's Eqs. 1–3). With several swept keys, the points are grouped by the values of the
//! other keys and each group gets its own fit. Points whose mean or abscissa is not finite are
//! left out.

use gbdem_analysis::fit::{PolynomialFit, polynomial_fit};
use serde_json::{Value, json};

use crate::aggregate::PointStats;
use crate::cases::{Point, Setting, value_label};
use crate::flatten::Table;

/// The points and fit of one column in one group.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnFit {
    /// The fitted column.
    pub column: String,
    /// Key fitted against.
    pub against: String,
    /// The other swept keys' values shared by this group (empty with one swept key).
    pub group: Vec<Setting>,
    /// Abscissas, ascending.
    pub x: Vec<f64>,
    /// Mean at each abscissa.
    pub mean: Vec<f64>,
    /// Standard deviation at each abscissa.
    pub std: Vec<f64>,
    /// Seeds with a finite value at each abscissa.
    pub n: Vec<usize>,
    /// The fit, or why there is none (too few points, …).
    pub fit: Result<PolynomialFit, String>,
}

impl ColumnFit {
    /// A label of the group, e.g. `grains.count=500` (empty for no group).
    pub fn group_label(&self) -> String {
        self.group
            .iter()
            .map(|s| format!("{}={}", s.key, value_label(&s.value)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The fitted curve sampled at `n` evenly spaced abscissas over the data's range.
    pub fn curve(&self, n: usize) -> (Vec<f64>, Vec<f64>) {
        let (Ok(f), Some(&a), Some(&b)) = (&self.fit, self.x.first(), self.x.last()) else {
            return (Vec::new(), Vec::new());
        };
        let n = n.max(2);
        let xs: Vec<f64> = (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect();
        let ys = xs.iter().map(|&x| f.eval(x)).collect();
        (xs, ys)
    }

    /// As JSON (`fits.json` entries).
    pub fn to_json(&self) -> Value {
        let group: serde_json::Map<String, Value> = self
            .group
            .iter()
            .map(|s| {
                (
                    s.key.clone(),
                    serde_json::to_value(&s.value).unwrap_or(Value::Null),
                )
            })
            .collect();
        let mut v = json!({
            "column": self.column,
            "against": self.against,
            "group": group,
            "x": self.x,
            "mean": self.mean.iter().map(|m| finite(*m)).collect::<Vec<_>>(),
            "std": self.std.iter().map(|m| finite(*m)).collect::<Vec<_>>(),
            "n": self.n,
        });
        match &self.fit {
            Ok(f) => {
                v["degree"] = json!(f.degree());
                v["coefficients"] = json!(f.coefficients);
                v["r_squared"] = json!(finite(f.r_squared));
                v["residual_std"] = json!(finite(f.residual_std));
                v["points"] = json!(f.n_points);
                v["equation"] = json!(equation(&f.coefficients, "x"));
            }
            Err(e) => v["error"] = json!(e),
        }
        v
    }
}

fn finite(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// A polynomial as text, e.g. `13.02 − 9.16 x + 5.17 x²` (4 significant digits).
pub fn equation(coefficients: &[f64], var: &str) -> String {
    let sup = |k: usize| match k {
        2 => "²".to_string(),
        3 => "³".to_string(),
        k => format!("^{k}"),
    };
    let mut s = String::new();
    for (k, &c) in coefficients.iter().enumerate() {
        let mag = crate::format::sig(c.abs(), 4);
        let term = match k {
            0 => mag,
            1 => format!("{mag} {var}"),
            k => format!("{mag} {var}{}", sup(k)),
        };
        if s.is_empty() {
            if c < 0.0 {
                s.push('−');
            }
            s.push_str(&term);
        } else {
            s.push_str(if c < 0.0 { " − " } else { " + " });
            s.push_str(&term);
        }
    }
    s
}

/// Fit `columns` of the per-point statistics against parameter `against` with polynomials of
/// `degree`, one fit per column and group (in order of first appearance of each group).
pub fn fit_columns(
    points: &[Point],
    stats: &[PointStats],
    table: &Table,
    columns: &[String],
    against: usize,
    degree: usize,
) -> Vec<ColumnFit> {
    // groups: the other keys' values, in order of first appearance
    let mut groups: Vec<Vec<Setting>> = Vec::new();
    for p in points {
        let g = other_settings(p, against);
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    let against_key = points
        .first()
        .and_then(|p| p.settings.get(against))
        .map(|s| s.key.clone())
        .unwrap_or_default();
    let mut out = Vec::new();
    for column in columns {
        for g in &groups {
            let mut rows: Vec<(f64, f64, f64, usize)> = points
                .iter()
                .zip(stats)
                .filter(|(p, _)| other_settings(p, against) == *g)
                .filter_map(|(p, s)| {
                    let x = *p.x.get(against)?;
                    let st = s.get(table, column)?;
                    (x.is_finite() && st.mean.is_finite()).then_some((x, st.mean, st.std, st.n))
                })
                .collect();
            rows.sort_by(|a, b| a.0.total_cmp(&b.0));
            let x: Vec<f64> = rows.iter().map(|r| r.0).collect();
            let mean: Vec<f64> = rows.iter().map(|r| r.1).collect();
            let fit = if table.column(column).is_none() {
                Err(format!("no case has a column named {column}"))
            } else if x.len() < degree + 1 {
                Err(format!(
                    "{} point(s) with a value: a degree-{degree} fit needs at least {}",
                    x.len(),
                    degree + 1
                ))
            } else {
                polynomial_fit(&x, &mean, degree).map_err(|e| e.to_string())
            };
            out.push(ColumnFit {
                column: column.clone(),
                against: against_key.clone(),
                group: g.clone(),
                std: rows.iter().map(|r| r.2).collect(),
                n: rows.iter().map(|r| r.3).collect(),
                x,
                mean,
                fit,
            });
        }
    }
    out
}

fn other_settings(p: &Point, against: usize) -> Vec<Setting> {
    p.settings
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != against)
        .map(|(_, s)| s.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aggregate::aggregate;

    fn point(i: usize, h: f64) -> Point {
        let settings = vec![Setting {
            key: "h".into(),
            value: toml::Value::Float(h),
        }];
        Point {
            index: i,
            folder: crate::cases::point_folder(&settings),
            settings,
            x: vec![h],
        }
    }

    #[test]
    fn quadratic_through_exact_data_is_recovered() {
        let hs = [0.15, 0.30, 0.45, 0.60, 0.75];
        let f = |h: f64| 13.02 - 9.16 * h + 5.17 * h * h;
        let points: Vec<Point> = hs.iter().enumerate().map(|(i, &h)| point(i, h)).collect();
        // two seeds per point, symmetric about the curve: the means lie on it
        let mut rows = Vec::new();
        let mut owners = Vec::new();
        for (i, &h) in hs.iter().enumerate() {
            rows.push(vec![f(h) + 0.1]);
            rows.push(vec![f(h) - 0.1]);
            owners.extend([i, i]);
        }
        let table = Table {
            columns: vec!["ucs_mpa".into()],
            rows,
        };
        let stats = aggregate(&table, &owners, points.len());
        let fits = fit_columns(&points, &stats, &table, &["ucs_mpa".into()], 0, 2);
        assert_eq!(fits.len(), 1);
        let fit = fits[0].fit.as_ref().unwrap();
        for (c, want) in fit.coefficients.iter().zip([13.02, -9.16, 5.17]) {
            assert!((c - want).abs() < 1e-9, "{c} vs {want}");
        }
        assert!((fit.r_squared - 1.0).abs() < 1e-12);
        assert!((fits[0].std[0] - 0.02f64.sqrt()).abs() < 1e-12);
        let (xs, ys) = fits[0].curve(11);
        assert_eq!(xs.len(), 11);
        assert!((ys[10] - f(0.75)).abs() < 1e-9);
        assert_eq!(equation(&fit.coefficients, "h"), "13.02 − 9.16 h + 5.17 h²");
    }

    #[test]
    fn too_few_points_is_reported_not_fitted() {
        let points = vec![point(0, 0.1), point(1, 0.2)];
        let table = Table {
            columns: vec!["a".into()],
            rows: vec![vec![1.0], vec![2.0]],
        };
        let stats = aggregate(&table, &[0, 1], 2);
        let fits = fit_columns(&points, &stats, &table, &["a".into(), "b".into()], 0, 2);
        assert!(fits[0].fit.as_ref().unwrap_err().contains("at least 3"));
        assert!(fits[1].fit.as_ref().unwrap_err().contains("no case"));
    }
}
