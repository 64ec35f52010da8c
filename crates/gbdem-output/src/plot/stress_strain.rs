//! The rock-mechanics stress–strain figure: axial stress against axial, lateral and volumetric
//! strain, with crack initiation (σci), crack damage (σcd) and peak (σc) stress marked.

use std::path::Path;

use super::{LegendPosition, LineChart, LineStyle, Marker, Rgb, Series, line_chart};
use crate::IoError;

/// Input of [`stress_strain_chart`].
///
/// Stress is in MPa (the marker labels say so). Strains are in the unit the caller states in
/// `strain_label` (typically ‰ or %), with the usual sign convention of the caller (commonly
/// compression positive, so lateral strain is negative and plots to the left).
#[derive(Debug, Clone, PartialEq)]
pub struct StressStrainChart<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// x axis label with unit, e.g. `"strain (‰)"`.
    pub strain_label: String,
    /// y axis label with unit; default `"axial stress (MPa)"`.
    pub stress_label: String,
    /// Axial stress at each sample (MPa).
    pub stress: &'a [f64],
    /// Axial strain at each sample; empty to omit the curve.
    pub axial: &'a [f64],
    /// Lateral strain at each sample; empty to omit the curve.
    pub lateral: &'a [f64],
    /// Volumetric strain at each sample; empty to omit the curve.
    pub volumetric: &'a [f64],
    /// Crack initiation stress σci (MPa), drawn as a labelled horizontal line.
    pub sigma_ci: Option<f64>,
    /// Crack damage stress σcd (MPa), drawn as a labelled horizontal line.
    pub sigma_cd: Option<f64>,
    /// Mark the peak (largest finite stress) with a labelled line and a point on each curve.
    pub mark_peak: bool,
    /// Overlays such as lab curves, each (strain, stress) in the same units;
    /// see [`StressStrainChart::lab_curve`].
    pub overlays: Vec<Series<'a>>,
    /// Fixed strain range; `None` fits the data.
    pub strain_range: Option<(f64, f64)>,
    /// Fixed stress range (MPa); `None` fits the data.
    pub stress_range: Option<(f64, f64)>,
    /// Legend placement (default: the emptiest corner).
    pub legend: LegendPosition,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> StressStrainChart<'a> {
    /// A chart of `stress` (MPa) against the three strain curves (any may be empty), with the
    /// peak marked and no σci/σcd.
    pub fn new(
        title: impl Into<String>,
        strain_label: impl Into<String>,
        stress: &'a [f64],
        axial: &'a [f64],
        lateral: &'a [f64],
        volumetric: &'a [f64],
    ) -> Self {
        StressStrainChart {
            title: title.into(),
            strain_label: strain_label.into(),
            stress_label: "axial stress (MPa)".into(),
            stress,
            axial,
            lateral,
            volumetric,
            sigma_ci: None,
            sigma_cd: None,
            mark_peak: true,
            overlays: Vec::new(),
            strain_range: None,
            stress_range: None,
            legend: LegendPosition::Auto,
            size: super::DEFAULT_SIZE,
        }
    }

    /// Sets σci and σcd (MPa).
    pub fn thresholds(mut self, sigma_ci: Option<f64>, sigma_cd: Option<f64>) -> Self {
        self.sigma_ci = sigma_ci;
        self.sigma_cd = sigma_cd;
        self
    }

    /// Adds a lab curve overlay (strain in the chart's strain unit, stress in MPa), drawn as a
    /// dashed black line.
    pub fn lab_curve(
        mut self,
        name: impl Into<String>,
        strain: &'a [f64],
        stress: &'a [f64],
    ) -> Self {
        self.overlays
            .push(Series::new(name, strain, stress).dashed().color(Rgb::BLACK));
        self
    }
}

/// Draws the stress–strain figure to a PNG at `path`.
pub fn stress_strain_chart(
    path: impl AsRef<Path>,
    chart: &StressStrainChart<'_>,
) -> Result<(), IoError> {
    let path = path.as_ref();
    let curves = [
        ("axial", chart.axial, Rgb::BLUE),
        ("lateral", chart.lateral, Rgb::RED),
        ("volumetric", chart.volumetric, Rgb::GREEN),
    ];
    for (name, strain, _) in &curves {
        if !strain.is_empty() && strain.len() != chart.stress.len() {
            return Err(IoError::invalid(
                path,
                format!(
                    "{name} strain has {} values but stress has {}",
                    strain.len(),
                    chart.stress.len()
                ),
            ));
        }
    }

    let peak = chart
        .stress
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, &s)| (i, s));
    // One-point series marking the peak on each curve; they must outlive `lc`.
    let peak_pts: Vec<([f64; 1], [f64; 1], Rgb)> = match (chart.mark_peak, peak) {
        (true, Some((i, s))) => curves
            .iter()
            .filter(|(_, strain, _)| !strain.is_empty())
            .map(|(_, strain, c)| ([strain[i]], [s], *c))
            .collect(),
        _ => Vec::new(),
    };

    let mut lc = LineChart::new(
        chart.title.clone(),
        chart.strain_label.clone(),
        chart.stress_label.clone(),
    );
    lc.x_range = chart.strain_range;
    lc.y_range = chart.stress_range;
    lc.legend = chart.legend;
    lc.size = chart.size;
    lc.v_markers
        .push(Marker::new(0.0, "").color(Rgb(190, 190, 190)));
    for (name, strain, color) in curves {
        if !strain.is_empty() {
            lc.series
                .push(Series::new(format!("{name} strain"), strain, chart.stress).color(color));
        }
    }
    lc.series.extend(chart.overlays.iter().cloned());
    for (x, y, c) in &peak_pts {
        lc.series.push(Series {
            name: String::new(),
            x,
            y,
            color: Some(*c),
            style: LineStyle::Points,
        });
    }
    if let Some(ci) = chart.sigma_ci {
        lc.h_markers
            .push(Marker::new(ci, format!("σci = {ci:.1} MPa")).color(Rgb::PURPLE));
    }
    if let Some(cd) = chart.sigma_cd {
        lc.h_markers
            .push(Marker::new(cd, format!("σcd = {cd:.1} MPa")).color(Rgb::BROWN));
    }
    if let (true, Some((_, s))) = (chart.mark_peak, peak) {
        lc.h_markers
            .push(Marker::new(s, format!("peak σc = {s:.1} MPa")).color(Rgb::BLACK));
    }
    line_chart(path, &lc)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_support::{non_white_pixels, png_dims};
    use crate::testutil::TempDir;

    #[test]
    fn full_figure() {
        let dir = TempDir::new();
        let p = dir.path().join("ss.png");
        let n = 120;
        let axial: Vec<f64> = (0..n).map(|i| i as f64 * 0.03).collect();
        let stress: Vec<f64> = axial
            .iter()
            .map(|e| {
                180.0 * e / 3.0 * (2.0 - e / 3.0) - if *e > 3.2 { 200.0 * (e - 3.2) } else { 0.0 }
            })
            .collect();
        let lateral: Vec<f64> = axial.iter().map(|e| -0.25 * e - 0.02 * e.powi(3)).collect();
        let vol: Vec<f64> = axial
            .iter()
            .zip(&lateral)
            .map(|(a, l)| a + 2.0 * l)
            .collect();
        let lab_e = [0.0, 1.0, 2.0, 3.0];
        let lab_s = [0.0, 90.0, 150.0, 175.0];
        let chart =
            StressStrainChart::new("UCS, seed 1", "strain (‰)", &stress, &axial, &lateral, &vol)
                .thresholds(Some(72.0), Some(140.0))
                .lab_curve("lab, LdB granite", &lab_e, &lab_s);
        stress_strain_chart(&p, &chart).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        assert!(non_white_pixels(&p) > 10_000);
    }

    #[test]
    fn empty_and_partial() {
        let dir = TempDir::new();
        let p = dir.path().join("ss_empty.png");
        stress_strain_chart(
            &p,
            &StressStrainChart::new("", "strain (%)", &[], &[], &[], &[]),
        )
        .unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        let s = [0.0, 10.0, f64::NAN];
        let a = [0.0, 0.1, 0.2];
        stress_strain_chart(
            &p,
            &StressStrainChart::new("", "strain (%)", &s, &a, &[], &[]),
        )
        .unwrap();
        let bad = StressStrainChart::new("", "strain (%)", &s, &a, &[0.0], &[]);
        let e = stress_strain_chart(&p, &bad).unwrap_err();
        assert!(e.to_string().contains("lateral strain has 1 values"), "{e}");
    }
}
