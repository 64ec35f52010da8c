//! Mean and sample standard deviation over seeds. Only finite values count (a NaN is a
//! property a run could not determine); `n` says how many did. The standard deviation is the
//! sample one (divisor n − 1); with fewer than two values it is unknown (NaN), so a one-seed
//! point shows no error bar rather than a false 0. Sums run in the order of the values.

/// Mean and spread of a set of values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// Mean of the finite values (NaN if there are none).
    pub mean: f64,
    /// Sample standard deviation (n − 1 divisor); NaN (unknown) for fewer than two values.
    pub std: f64,
    /// Number of finite values.
    pub n: usize,
}

impl Stats {
    /// Whether the mean is a number.
    pub fn is_finite(&self) -> bool {
        self.mean.is_finite()
    }
}

/// Mean and sample standard deviation of the finite values of `values`.
pub fn mean_std(values: &[f64]) -> Stats {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let n = finite.len();
    if n == 0 {
        return Stats {
            mean: f64::NAN,
            std: f64::NAN,
            n,
        };
    }
    let mean = finite.iter().sum::<f64>() / n as f64;
    let std = if n == 1 {
        f64::NAN
    } else {
        (finite.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    };
    Stats { mean, std, n }
}
