//! Flattening of a run's `summary.json` into named numeric columns.
//!
//! Every number at any depth becomes one column named by its dotted path
//! (`ucs_mpa`, `cracks.total`, `sigma_ci_mpa.crack_count`, `specimen.grains`); `null` becomes
//! NaN (a property the run could not determine, e.g. σcd without a volumetric reversal).
//! Strings, booleans and arrays are left out, and so are the `thresholds` object (the
//! threshold methods' parameters, not properties) and the `summary_version`. Two derived columns pick one threshold per
//! run in the order the run's own figures use: `sigma_ci_mpa.preferred` (lateral-strain
//! response, else crack volumetric strain, else crack count) and `sigma_cd_mpa.preferred`
//! (volumetric reversal, else crack count).

use serde_json::Value;

/// Top-level keys that are not properties and are left out: the threshold methods'
/// parameters and the schema version.
pub const EXCLUDED: &[&str] = &["thresholds", "summary_version"];

/// Preference order of the σci methods for `sigma_ci_mpa.preferred`.
pub const CI_PREFERENCE: &[&str] = &[
    "lateral_strain_response",
    "crack_volumetric_strain",
    "crack_count",
];

/// Preference order of the σcd methods for `sigma_cd_mpa.preferred`.
pub const CD_PREFERENCE: &[&str] = &["volumetric_reversal", "crack_count"];

/// Columns put first in tables, in this order (when present); the rest follow sorted by name.
pub const PRIORITY: &[&str] = &[
    "ucs_mpa",
    "tensile_strength_mpa",
    "peak_sigma1_mpa",
    "confinement_mpa",
    "young_gpa",
    "young_secant_gpa",
    "poisson",
    "sigma_ci_mpa.preferred",
    "sigma_cd_mpa.preferred",
    "peak_axial_strain",
    "crack_fractions.shear",
    "crack_fractions.inter_grain",
    "cracks.total",
];

/// The numeric columns of one summary, in document order, plus the derived ones.
pub fn flatten(summary: &Value) -> Vec<(String, f64)> {
    fn walk(v: &Value, prefix: &str, out: &mut Vec<(String, f64)>) {
        match v {
            Value::Object(m) => {
                for (k, inner) in m {
                    if prefix.is_empty() && EXCLUDED.contains(&k.as_str()) {
                        continue;
                    }
                    let name = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(inner, &name, out);
                }
            }
            Value::Number(n) => {
                if let Some(x) = n.as_f64() {
                    out.push((prefix.to_string(), x));
                }
            }
            Value::Null if !prefix.is_empty() => out.push((prefix.to_string(), f64::NAN)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(summary, "", &mut out);
    for (obj, prefs) in [
        ("sigma_ci_mpa", CI_PREFERENCE),
        ("sigma_cd_mpa", CD_PREFERENCE),
    ] {
        if let Some(m) = summary.get(obj).and_then(Value::as_object) {
            let v = prefs
                .iter()
                .find_map(|p| m.get(*p).and_then(Value::as_f64))
                .unwrap_or(f64::NAN);
            out.push((format!("{obj}.preferred"), v));
        }
    }
    out
}

/// Cases × columns: one row per case, one column per property.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names (flattened paths).
    pub columns: Vec<String>,
    /// One row per case, aligned with `columns` (NaN where a case lacks the column).
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// The table of several flattened summaries: the union of their columns, priority columns
    /// first, then the others sorted by name (so the order never depends on the order of keys
    /// in the JSON files).
    pub fn from_records(records: &[Vec<(String, f64)>]) -> Table {
        let mut names: Vec<String> = Vec::new();
        for r in records {
            for (k, _) in r {
                if !names.contains(k) {
                    names.push(k.clone());
                }
            }
        }
        let mut columns: Vec<String> = PRIORITY
            .iter()
            .filter(|p| names.iter().any(|n| n == *p))
            .map(|p| p.to_string())
            .collect();
        let mut rest: Vec<String> = names
            .into_iter()
            .filter(|n| !PRIORITY.contains(&n.as_str()))
            .collect();
        rest.sort();
        columns.extend(rest);
        let rows = records
            .iter()
            .map(|r| {
                columns
                    .iter()
                    .map(|c| r.iter().find(|(k, _)| k == c).map_or(f64::NAN, |(_, v)| *v))
                    .collect()
            })
            .collect();
        Table { columns, rows }
    }

    /// Index of a column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The values of one column (NaN for every row when the column is absent).
    pub fn values(&self, name: &str) -> Vec<f64> {
        match self.column(name) {
            Some(i) => self.rows.iter().map(|r| r[i]).collect(),
            None => vec![f64::NAN; self.rows.len()],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn nested_objects_become_dotted_columns() {
        let s = json!({
            "test": "ucs",
            "ucs_mpa": 2.5,
            "quick": true,
            "sigma_ci_mpa": {"crack_count": 1.5, "lateral_strain_response": null},
            "sigma_cd_mpa": {"volumetric_reversal": null, "crack_count": 2.0},
            "cracks": {"total": 10, "inter_shear": 4},
            "thresholds": {"config": {"x": 1.0}},
            "list": [1, 2],
        });
        let f = flatten(&s);
        let get = |k: &str| f.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
        assert_eq!(get("ucs_mpa"), Some(2.5));
        assert_eq!(get("cracks.total"), Some(10.0));
        assert_eq!(get("sigma_ci_mpa.crack_count"), Some(1.5));
        assert!(
            get("sigma_ci_mpa.lateral_strain_response")
                .unwrap()
                .is_nan()
        );
        assert_eq!(get("sigma_ci_mpa.preferred"), Some(1.5));
        assert_eq!(get("sigma_cd_mpa.preferred"), Some(2.0));
        assert_eq!(get("thresholds.config.x"), None);
        assert_eq!(get("quick"), None);
        assert_eq!(get("list"), None);
    }

    #[test]
    fn tables_put_priority_columns_first() {
        let a = vec![("zeta".to_string(), 1.0), ("ucs_mpa".to_string(), 2.0)];
        let b = vec![("alpha".to_string(), 3.0)];
        let t = Table::from_records(&[a, b]);
        assert_eq!(t.columns, vec!["ucs_mpa", "alpha", "zeta"]);
        assert_eq!(t.rows[0][0], 2.0);
        assert!(t.rows[1][0].is_nan());
        assert_eq!(t.rows[1][1], 3.0);
    }
}
