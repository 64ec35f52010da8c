//! Per-point statistics over seeds: mean and sample standard deviation of every column.
//!
//! Only finite values count (a NaN is a property the run could not determine); `n` says how
//! many did. The standard deviation is the sample one (divisor n − 1); with fewer than two
//! values it is unknown (NaN), so a one-seed point shows no error bar rather than a false 0. Sums run in case order, so results do not depend on how the cases were
//! scheduled.

use crate::flatten::Table;

pub use gbdem_analysis::stats::{Stats, mean_std};

/// The statistics of one point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointStats {
    /// Index of the point.
    pub point: usize,
    /// Number of cases (seeds) at the point.
    pub cases: usize,
    /// One entry per column of the table.
    pub stats: Vec<Stats>,
}

impl PointStats {
    /// The statistics of a named column of `table`.
    pub fn get(&self, table: &Table, column: &str) -> Option<Stats> {
        table.column(column).map(|i| self.stats[i])
    }
}

/// Per-point statistics of `table`, whose row `r` belongs to point `case_points[r]`; points
/// `0..n_points`, in order.
pub fn aggregate(table: &Table, case_points: &[usize], n_points: usize) -> Vec<PointStats> {
    (0..n_points)
        .map(|p| {
            let rows: Vec<&Vec<f64>> = table
                .rows
                .iter()
                .zip(case_points)
                .filter(|(_, q)| **q == p)
                .map(|(r, _)| r)
                .collect();
            let stats = (0..table.columns.len())
                .map(|c| mean_std(&rows.iter().map(|r| r[c]).collect::<Vec<_>>()))
                .collect();
            PointStats {
                point: p,
                cases: rows.len(),
                stats,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sample_std() {
        let s = mean_std(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.mean, 2.5);
        assert!((s.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(s.n, 4);
        let one = mean_std(&[7.0, f64::NAN]);
        assert_eq!((one.mean, one.n), (7.0, 1));
        assert!(one.std.is_nan(), "one value has no spread to estimate");
        let none = mean_std(&[f64::NAN]);
        assert!(none.mean.is_nan() && none.std.is_nan() && none.n == 0);
    }

    #[test]
    fn aggregation_groups_rows_by_point() {
        let table = Table {
            columns: vec!["a".into(), "b".into()],
            rows: vec![
                vec![1.0, 10.0],
                vec![3.0, f64::NAN],
                vec![5.0, 20.0],
                vec![7.0, 40.0],
            ],
        };
        let p = aggregate(&table, &[0, 0, 1, 1], 2);
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].cases, 2);
        assert_eq!(p[0].stats[0].mean, 2.0);
        assert_eq!(p[0].stats[0].std, 2.0f64.sqrt());
        assert_eq!(p[0].stats[1].mean, 10.0);
        assert_eq!(p[0].stats[1].n, 1);
        assert_eq!(p[1].stats[1].mean, 30.0);
        assert_eq!(p[1].get(&table, "b").unwrap().std, 200.0f64.sqrt());
    }
}
