//! The studies' figures (PNG through gbdem-output's house style), each with its data as CSV next
//! to it: a fit figure per swept column, the clay-fraction figure (the paper's Fig. 7
//! analogue) and the grain-size figure (Fig. 12a analogue).

use std::path::Path;

use gbdem_analysis::fit::polynomial_eval;
use gbdem_output::plot::{ErrorSeries, ErrorbarChart, Rgb, Series, errorbar_chart};

use crate::error::Result;
use crate::fits::ColumnFit;
use crate::paper;
use crate::report::reproduce::{ClayStudy, GrainStudy};

/// Points sampled along a fitted curve.
const CURVE_POINTS: usize = 101;

/// The figure of one fitted column: every group's means ± std and fitted curve.
pub fn fit_figure(path: &Path, fits: &[&ColumnFit], x_label: &str, title: &str) -> Result<()> {
    let curves: Vec<(Vec<f64>, Vec<f64>)> = fits.iter().map(|f| f.curve(CURVE_POINTS)).collect();
    let names: Vec<String> = fits
        .iter()
        .map(|f| {
            let g = f.group_label();
            if g.is_empty() {
                f.column.clone()
            } else {
                format!("{} ({g})", f.column)
            }
        })
        .collect();
    let mut chart = ErrorbarChart::new(
        title,
        x_label,
        fits.first().map_or("", |f| f.column.as_str()),
    );
    for (i, f) in fits.iter().enumerate() {
        chart = chart.series(
            ErrorSeries::new(names[i].clone(), &f.x, &f.mean, &f.std).color(Rgb::palette(i)),
        );
    }
    for (i, (f, (cx, cy))) in fits.iter().zip(&curves).enumerate() {
        if let Ok(fit) = &f.fit {
            chart = chart.fit(
                Series::new(format!("fit, R² = {:.4}", fit.r_squared), cx, cy)
                    .color(Rgb::palette(i)),
            );
        }
    }
    errorbar_chart(path, &chart)?;
    Ok(())
}

/// The clay figure: peak, σcd and σci against h with gbdem's fits (solid) and the paper's
/// Eqs. 1–3 (dashed); its data in `<stem>.csv`.
pub fn clay_figure(path: &Path, c: &ClayStudy) -> Result<()> {
    let lo = c.h.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = c.h.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let xs: Vec<f64> = (0..CURVE_POINTS)
        .map(|i| lo + (hi - lo) * i as f64 / (CURVE_POINTS - 1) as f64)
        .collect();
    let eqs = [paper::EQ1_PEAK, paper::EQ2_DAMAGE, paper::EQ3_INITIATION];
    let paper_curves: Vec<Vec<f64>> = eqs
        .iter()
        .map(|e| xs.iter().map(|&x| polynomial_eval(e, x)).collect())
        .collect();
    let fit_curves: Vec<Option<Vec<f64>>> = c
        .fits
        .iter()
        .map(|f| {
            f.as_ref()
                .ok()
                .map(|f| xs.iter().map(|&x| f.eval(x)).collect())
        })
        .collect();
    let names = [
        "peak strength",
        "damage stress σcd",
        "initiation stress σci",
    ];
    let series = [&c.peak, &c.damage, &c.initiation];
    let colors = [Rgb::BLUE, Rgb::ORANGE, Rgb::GREEN];
    let mut chart = ErrorbarChart::new(
        "Strength against clay fraction (gbdem, and the paper's Eqs. 1–3 dashed)",
        "clay fraction h",
        "stress (MPa)",
    );
    for k in 0..3 {
        chart = chart.series(
            ErrorSeries::new(
                format!("gbdem {}", names[k]),
                &c.h,
                &series[k].mean,
                &series[k].std,
            )
            .color(colors[k]),
        );
    }
    for k in 0..3 {
        if let Some(y) = &fit_curves[k] {
            chart = chart.fit(Series::new("", &xs, y).color(colors[k]));
        }
        chart = chart.fit(
            Series::new(format!("paper Eq. {}", k + 1), &xs, &paper_curves[k])
                .color(colors[k])
                .dashed(),
        );
    }
    errorbar_chart(path, &chart)?;
    gbdem_output::table::write_columns(
        path.with_extension("csv"),
        &[
            ("clay_fraction", &c.h),
            ("peak_mpa_mean", &c.peak.mean),
            ("peak_mpa_std", &c.peak.std),
            ("sigma_cd_mpa_mean", &c.damage.mean),
            ("sigma_cd_mpa_std", &c.damage.std),
            ("sigma_ci_mpa_mean", &c.initiation.mean),
            ("sigma_ci_mpa_std", &c.initiation.std),
        ],
    )?;
    Ok(())
}

/// The grain figure: inter-grain share (%) against the paper-equivalent grain count, with a
/// quadratic fit and the paper's two end values; its data in `<stem>.csv`.
pub fn grain_figure(path: &Path, g: &GrainStudy) -> Result<()> {
    let mean: Vec<f64> = g.inter_share.mean.iter().map(|v| v * 100.0).collect();
    let std: Vec<f64> = g.inter_share.std.iter().map(|v| v * 100.0).collect();
    let mut pts: Vec<(f64, f64)> = g
        .paper_counts
        .iter()
        .zip(&mean)
        .filter(|(_, m)| m.is_finite())
        .map(|(x, m)| (*x, *m))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (fx, fy): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
    let (cx, cy) = match gbdem_analysis::fit::polynomial_fit(&fx, &fy, 2) {
        Ok(f) if fx.len() >= 3 => {
            let (lo, hi) = (fx[0], fx[fx.len() - 1]);
            let xs: Vec<f64> = (0..CURVE_POINTS)
                .map(|i| lo + (hi - lo) * i as f64 / (CURVE_POINTS - 1) as f64)
                .collect();
            let ys = xs.iter().map(|&x| f.eval(x)).collect();
            (xs, ys)
        }
        _ => (Vec::new(), Vec::new()),
    };
    let lo = g.paper_counts.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = g
        .paper_counts
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let px = [lo, hi];
    let py = [
        paper::GRAIN_INTER_SHARE_PCT.0,
        paper::GRAIN_INTER_SHARE_PCT.1,
    ];
    let chart = ErrorbarChart::new(
        "Inter-grain share of cracks against grain count (more grains = smaller grains)",
        "grain count (paper's 50 × 100 mm specimen)",
        "inter-grain cracks (% of all cracks)",
    )
    .series(ErrorSeries::new("gbdem", &g.paper_counts, &mean, &std).color(Rgb::BLUE))
    .fit(Series::new("gbdem quadratic fit", &cx, &cy).color(Rgb::BLUE))
    .fit(
        Series::new("paper (end values)", &px, &py)
            .color(Rgb::RED)
            .points(),
    );
    errorbar_chart(path, &chart)?;
    gbdem_output::table::write_columns(
        path.with_extension("csv"),
        &[
            ("paper_grain_count", &g.paper_counts),
            ("grain_count", &g.counts),
            ("inter_grain_pct_mean", &mean),
            ("inter_grain_pct_std", &std),
            ("ucs_mpa_mean", &g.ucs.mean),
            ("ucs_mpa_std", &g.ucs.std),
        ],
    )?;
    Ok(())
}
