//! How studies write numbers in tables, reports and progress lines.

/// `x` with `digits` significant digits, trailing zeros after the point removed.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i64;
    let decimals = (digits as i64 - 1 - mag).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `x` with a fixed number of decimals, or "–" when not finite.
pub fn fixed(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "–".into()
    }
}

/// `mean ± std` with a fixed number of decimals (just the mean when std is not finite).
pub fn pm(mean: f64, std: f64, decimals: usize) -> String {
    if !mean.is_finite() {
        return "–".into();
    }
    if std.is_finite() {
        format!("{mean:.decimals$} ± {std:.decimals$}")
    } else {
        format!("{mean:.decimals$}")
    }
}

/// A signed percentage difference, e.g. `+3.2 %`.
pub fn pct(d: f64) -> String {
    if d.is_finite() {
        format!("{d:+.1} %")
    } else {
        "–".into()
    }
}
