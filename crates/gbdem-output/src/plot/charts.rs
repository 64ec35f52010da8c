//! General charts: [`line_chart`], [`dual_axis_chart`] and [`errorbar_chart`].

use std::path::Path;

use plotters::prelude::*;

use super::{
    Bounds, DrawResult, LABEL_PX, Layout, LegendPosition, Marker, Rgb, Series, TICK_PX,
    auto_legend, check_len, check_series, draw_legend, draw_markers, draw_mesh, draw_series,
    fmt_tick, font, pick_range, render, titled,
};
use crate::IoError;

/// A line chart: several named series against one x axis, with optional labelled vertical and
/// horizontal marker lines. A lab curve overlay is just a [`Series`] with
/// [`LineStyle::Dashed`](super::LineStyle::Dashed).
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// x axis label with unit, e.g. `"time (ms)"`.
    pub x_label: String,
    /// y axis label with unit.
    pub y_label: String,
    /// The data series, drawn in order.
    pub series: Vec<Series<'a>>,
    /// Vertical marker lines at x values.
    pub v_markers: Vec<Marker>,
    /// Horizontal marker lines at y values.
    pub h_markers: Vec<Marker>,
    /// Fixed x range (min, max); `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (min, max); `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> LineChart<'a> {
    /// An empty chart with a title and axis labels (with units); add series with
    /// [`LineChart::series`].
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            v_markers: Vec::new(),
            h_markers: Vec::new(),
            x_range: None,
            y_range: None,
            legend: LegendPosition::default(),
            size: super::DEFAULT_SIZE,
        }
    }

    /// Adds a series.
    pub fn series(mut self, s: Series<'a>) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a vertical marker line.
    pub fn v_marker(mut self, m: Marker) -> Self {
        self.v_markers.push(m);
        self
    }

    /// Adds a horizontal marker line.
    pub fn h_marker(mut self, m: Marker) -> Self {
        self.h_markers.push(m);
        self
    }
}

/// Draws `chart` to a PNG at `path`.
pub fn line_chart(path: impl AsRef<Path>, chart: &LineChart<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    let (mut bx, mut by) = (Bounds::new(), Bounds::new());
    for s in &chart.series {
        check_series(path, s)?;
        bx.add_all(s.x);
        by.add_all(s.y);
    }
    chart.v_markers.iter().for_each(|m| bx.add(m.value));
    chart.h_markers.iter().for_each(|m| by.add(m.value));
    let xr = pick_range(path, chart.x_range, bx, "x")?;
    let yr = pick_range(path, chart.y_range, by, "y")?;

    render(path, chart.size, |root| {
        let area = titled(root, &chart.title)?;
        let mut c = Layout::AXES.build(&area, xr, yr)?;
        draw_mesh(&mut c, &chart.x_label, &chart.y_label, true)?;
        draw_markers(&mut c, &chart.v_markers, true)?;
        draw_markers(&mut c, &chart.h_markers, false)?;
        for (i, s) in chart.series.iter().enumerate() {
            draw_series(&mut c, s, s.color.unwrap_or(Rgb::palette(i)), &|v| v)?;
        }
        let any = chart.series.iter().any(|s| !s.name.is_empty());
        let pts = chart
            .series
            .iter()
            .flat_map(|s| s.x.iter().copied().zip(s.y.iter().copied()));
        // Marker labels sit at the right end (horizontal) or top (vertical): keep clear of them.
        let labels = chart
            .h_markers
            .iter()
            .filter(|m| !m.label.is_empty())
            .map(|m| (xr.1, m.value))
            .chain(
                chart
                    .v_markers
                    .iter()
                    .filter(|m| !m.label.is_empty())
                    .map(|m| (m.value, yr.1)),
            )
            .flat_map(|p| std::iter::repeat_n(p, 50));
        let pos = auto_legend(chart.legend, xr, yr, pts.chain(labels));
        draw_legend(&mut c, pos, any)
    })
}

/// A chart with two y axes over a shared x axis, e.g. stress (left) and AE/crack counts
/// (right).
#[derive(Debug, Clone, PartialEq)]
pub struct DualAxisChart<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// Shared x axis label with unit.
    pub x_label: String,
    /// Left y axis label with unit, e.g. `"axial stress (MPa)"`.
    pub left_label: String,
    /// Right y axis label with unit, e.g. `"cracks (count)"`.
    pub right_label: String,
    /// Series read against the left axis.
    pub left: Vec<Series<'a>>,
    /// Series read against the right axis.
    pub right: Vec<Series<'a>>,
    /// Vertical marker lines at x values.
    pub v_markers: Vec<Marker>,
    /// Fixed x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed left y range; `None` fits the data.
    pub left_range: Option<(f64, f64)>,
    /// Fixed right y range; `None` fits the data.
    pub right_range: Option<(f64, f64)>,
    /// Legend placement (one legend for both axes).
    pub legend: LegendPosition,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> DualAxisChart<'a> {
    /// An empty dual-axis chart with a title and axis labels (with units).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        left_label: impl Into<String>,
        right_label: impl Into<String>,
    ) -> Self {
        DualAxisChart {
            title: title.into(),
            x_label: x_label.into(),
            left_label: left_label.into(),
            right_label: right_label.into(),
            left: Vec::new(),
            right: Vec::new(),
            v_markers: Vec::new(),
            x_range: None,
            left_range: None,
            right_range: None,
            legend: LegendPosition::Auto,
            size: super::DEFAULT_SIZE,
        }
    }

    /// Adds a left-axis series.
    pub fn left(mut self, s: Series<'a>) -> Self {
        self.left.push(s);
        self
    }

    /// Adds a right-axis series.
    pub fn right(mut self, s: Series<'a>) -> Self {
        self.right.push(s);
        self
    }
}

/// Draws `chart` to a PNG at `path`.
pub fn dual_axis_chart(path: impl AsRef<Path>, chart: &DualAxisChart<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    let (mut bx, mut bl, mut br) = (Bounds::new(), Bounds::new(), Bounds::new());
    for s in &chart.left {
        check_series(path, s)?;
        bx.add_all(s.x);
        bl.add_all(s.y);
    }
    for s in &chart.right {
        check_series(path, s)?;
        bx.add_all(s.x);
        br.add_all(s.y);
    }
    chart.v_markers.iter().for_each(|m| bx.add(m.value));
    let xr = pick_range(path, chart.x_range, bx, "x")?;
    let lr = pick_range(path, chart.left_range, bl, "left y")?;
    let rr = pick_range(path, chart.right_range, br, "right y")?;

    render(path, chart.size, |root| {
        let area = titled(root, &chart.title)?;
        let layout = Layout {
            right: 90,
            ..Layout::AXES
        };
        let mut c = layout
            .build(&area, xr, lr)?
            .set_secondary_coord(xr.0..xr.1, rr.0..rr.1);
        draw_mesh(&mut c, &chart.x_label, &chart.left_label, true)?;
        let rspan = rr.1 - rr.0;
        let fr = move |v: &f64| fmt_tick(*v, rspan);
        c.configure_secondary_axes()
            .y_desc(chart.right_label.as_str())
            .axis_desc_style(font(LABEL_PX))
            .label_style(font(TICK_PX))
            .y_labels(9)
            .y_label_formatter(&fr)
            .draw()?;
        draw_markers(&mut c, &chart.v_markers, true)?;
        for (i, s) in chart.left.iter().enumerate() {
            draw_series(&mut c, s, s.color.unwrap_or(Rgb::palette(i)), &|v| v)?;
        }
        // Right-axis values are mapped linearly onto the left axis' coordinates.
        let to_left = move |v: f64| lr.0 + (v - rr.0) * (lr.1 - lr.0) / (rr.1 - rr.0);
        let n = chart.left.len();
        for (i, s) in chart.right.iter().enumerate() {
            draw_series(&mut c, s, s.color.unwrap_or(Rgb::palette(n + i)), &to_left)?;
        }
        let any = chart
            .left
            .iter()
            .chain(&chart.right)
            .any(|s| !s.name.is_empty());
        let left_pts = chart
            .left
            .iter()
            .flat_map(|s| s.x.iter().copied().zip(s.y.iter().copied()));
        let right_pts = chart
            .right
            .iter()
            .flat_map(|s| s.x.iter().copied().zip(s.y.iter().map(|&v| to_left(v))));
        let pos = auto_legend(chart.legend, xr, lr, left_pts.chain(right_pts));
        draw_legend(&mut c, pos, any)
    })
}

/// One swept quantity: mean ± standard deviation (e.g. over random seeds) at each swept value.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorSeries<'a> {
    /// Legend entry (empty for none).
    pub name: String,
    /// Swept values, in the x axis unit.
    pub x: &'a [f64],
    /// Mean at each swept value, in the y axis unit.
    pub mean: &'a [f64],
    /// Standard deviation at each swept value (same unit as `mean`; bar = mean ± std).
    pub std: &'a [f64],
    /// Colour; `None` picks a palette colour.
    pub color: Option<Rgb>,
}

impl<'a> ErrorSeries<'a> {
    /// A series of means with their standard deviations.
    pub fn new(name: impl Into<String>, x: &'a [f64], mean: &'a [f64], std: &'a [f64]) -> Self {
        ErrorSeries {
            name: name.into(),
            x,
            mean,
            std,
            color: None,
        }
    }

    /// Sets the colour.
    pub fn color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// A parameter-sweep figure: points with error bars, plus optional fitted curves.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorbarChart<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// x axis label with unit (the swept parameter).
    pub x_label: String,
    /// y axis label with unit (the measured quantity).
    pub y_label: String,
    /// Error-bar series.
    pub series: Vec<ErrorSeries<'a>>,
    /// Fitted or reference curves drawn as lines.
    pub fits: Vec<Series<'a>>,
    /// Fixed x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> ErrorbarChart<'a> {
    /// An empty error-bar chart with a title and axis labels (with units).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        ErrorbarChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            fits: Vec::new(),
            x_range: None,
            y_range: None,
            legend: LegendPosition::default(),
            size: super::DEFAULT_SIZE,
        }
    }

    /// Adds an error-bar series.
    pub fn series(mut self, s: ErrorSeries<'a>) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a fitted curve.
    pub fn fit(mut self, s: Series<'a>) -> Self {
        self.fits.push(s);
        self
    }
}

/// Draws `chart` to a PNG at `path`. Points with a non-finite x or mean are skipped; a
/// non-finite or negative std draws the point without a bar.
pub fn errorbar_chart(path: impl AsRef<Path>, chart: &ErrorbarChart<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    let (mut bx, mut by) = (Bounds::new(), Bounds::new());
    for s in &chart.series {
        check_len(path, &s.name, "x", s.x.len(), "mean", s.mean.len())?;
        check_len(path, &s.name, "x", s.x.len(), "std", s.std.len())?;
        bx.add_all(s.x);
        for (&m, &sd) in s.mean.iter().zip(s.std) {
            by.add(m);
            if sd.is_finite() && sd >= 0.0 {
                by.add(m - sd);
                by.add(m + sd);
            }
        }
    }
    for s in &chart.fits {
        check_series(path, s)?;
        bx.add_all(s.x);
        by.add_all(s.y);
    }
    let xr = pick_range(path, chart.x_range, bx, "x")?;
    let yr = pick_range(path, chart.y_range, by, "y")?;

    render(path, chart.size, |root| {
        let area = titled(root, &chart.title)?;
        let mut c = Layout::AXES.build(&area, xr, yr)?;
        draw_mesh(&mut c, &chart.x_label, &chart.y_label, true)?;
        let nser = chart.series.len();
        for (i, s) in chart.fits.iter().enumerate() {
            draw_series(&mut c, s, s.color.unwrap_or(Rgb::palette(nser + i)), &|v| v)?;
        }
        for (i, s) in chart.series.iter().enumerate() {
            draw_error_series(&mut c, s, s.color.unwrap_or(Rgb::palette(i)))?;
        }
        let any = chart
            .series
            .iter()
            .map(|s| &s.name)
            .chain(chart.fits.iter().map(|s| &s.name))
            .any(|n| !n.is_empty());
        let bars = chart.series.iter().flat_map(|s| {
            s.x.iter()
                .zip(s.mean)
                .zip(s.std)
                .flat_map(|((&x, &m), &sd)| {
                    let sd = if sd.is_finite() { sd } else { 0.0 };
                    [(x, m), (x, m - sd), (x, m + sd)]
                })
        });
        let fits = chart
            .fits
            .iter()
            .flat_map(|s| s.x.iter().copied().zip(s.y.iter().copied()));
        draw_legend(
            &mut c,
            auto_legend(chart.legend, xr, yr, bars.chain(fits)),
            any,
        )
    })
}

fn draw_error_series<'a, 'b: 'a>(
    c: &mut super::Chart<'a, 'b>,
    s: &ErrorSeries<'_>,
    color: Rgb,
) -> DrawResult {
    let col = color.to_plotters();
    let bar = col.stroke_width(2);
    let dot = col.filled();
    if !s.name.is_empty() {
        c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(s.name.clone())
            .legend(move |(x, y)| {
                EmptyElement::at((x + 12, y))
                    + PathElement::new(vec![(0, -7), (0, 7)], bar)
                    + Circle::new((0, 0), 4, dot)
            });
    }
    for ((&x, &m), &sd) in s.x.iter().zip(s.mean).zip(s.std) {
        if !(x.is_finite() && m.is_finite()) {
            continue;
        }
        if sd.is_finite() && sd > 0.0 {
            c.draw_series(std::iter::once(PathElement::new(
                vec![(x, m - sd), (x, m + sd)],
                bar,
            )))?;
            for yy in [m - sd, m + sd] {
                c.draw_series(std::iter::once(
                    EmptyElement::at((x, yy)) + PathElement::new(vec![(-6, 0), (6, 0)], bar),
                ))?;
            }
        }
        c.draw_series(std::iter::once(Circle::new((x, m), 5, dot)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_support::{non_white_pixels, png_dims};
    use crate::testutil::TempDir;

    #[test]
    fn line_chart_with_markers_and_overlay() {
        let dir = TempDir::new();
        let p = dir.path().join("line.png");
        let x: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
        let y1: Vec<f64> = x.iter().map(|v| v.sin() * 100.0).collect();
        let mut y2: Vec<f64> = x.iter().map(|v| v.cos() * 80.0).collect();
        y2[50] = f64::NAN; // breaks the line
        let lab_x = [0.0, 2.0, 4.0, 6.0];
        let lab_y = [0.0, 50.0, 70.0, 20.0];
        let chart = LineChart::new("Test σ–ε ‰", "time (ms)", "stress (MPa)")
            .series(Series::new("sin", &x, &y1))
            .series(Series::new("cos", &x, &y2).color(Rgb::RED))
            .series(
                Series::new("lab", &lab_x, &lab_y)
                    .dashed()
                    .color(Rgb::BLACK),
            )
            .series(Series::new("samples", &lab_x, &lab_y).points())
            .v_marker(Marker::new(3.0, "failure"))
            .h_marker(Marker::new(60.0, "σci = 60 MPa").color(Rgb::PURPLE));
        line_chart(&p, &chart).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        assert!(non_white_pixels(&p) > 10_000);
    }

    #[test]
    fn line_chart_empty_and_custom_size() {
        let dir = TempDir::new();
        let p = dir.path().join("empty.png");
        let mut chart = LineChart::new("", "x (mm)", "y (mm)")
            .series(Series::new("nothing", &[], &[]))
            .series(Series::new("", &[f64::NAN], &[1.0]));
        chart.size = (640, 480);
        line_chart(&p, &chart).unwrap();
        assert_eq!(png_dims(&p), (640, 480));
        line_chart(&p, &LineChart::new("none", "x", "y")).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
    }

    #[test]
    fn line_chart_rejects_bad_input() {
        let dir = TempDir::new();
        let p = dir.path().join("bad.png");
        let chart = LineChart::new("t", "x", "y").series(Series::new("s", &[1.0, 2.0], &[1.0]));
        let e = line_chart(&p, &chart).unwrap_err();
        assert!(matches!(e, IoError::InvalidInput { .. }));
        assert!(e.to_string().contains("bad.png") && e.to_string().contains("\"s\""));
        let mut chart = LineChart::new("t", "x", "y");
        chart.x_range = Some((1.0, 1.0));
        assert!(matches!(
            line_chart(&p, &chart),
            Err(IoError::InvalidInput { .. })
        ));
        assert!(!p.exists());
    }

    #[test]
    fn dual_axis() {
        let dir = TempDir::new();
        let p = dir.path().join("dual.png");
        let strain: Vec<f64> = (0..100).map(|i| i as f64 * 0.03).collect();
        let stress: Vec<f64> = strain.iter().map(|e| 150.0 * (1.0 - (-e).exp())).collect();
        let cracks: Vec<f64> = strain.iter().map(|e| (e * e * 300.0).floor()).collect();
        let chart = DualAxisChart::new("UCS", "axial strain (‰)", "stress (MPa)", "cracks")
            .left(Series::new("stress", &strain, &stress))
            .right(Series::new("cracks", &strain, &cracks).color(Rgb::GREY));
        dual_axis_chart(&p, &chart).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        let empty = DualAxisChart::new("", "x", "l", "r")
            .left(Series::new("a", &[], &[]))
            .right(Series::new("b", &[], &[]));
        let pe = dir.path().join("dual_empty.png");
        dual_axis_chart(&pe, &empty).unwrap();
        assert_eq!(png_dims(&pe), (1200, 800));
    }

    #[test]
    fn errorbars_with_fit() {
        let dir = TempDir::new();
        let p = dir.path().join("sweep.png");
        let x = [10.0, 20.0, 30.0, 40.0];
        let mean = [80.0, 120.0, 150.0, 170.0];
        let std = [5.0, 8.0, f64::NAN, 0.0];
        let fx: Vec<f64> = (0..50).map(|i| 10.0 + i as f64 * 0.6).collect();
        let fy: Vec<f64> = fx.iter().map(|v| 40.0 * v.ln() - 12.0).collect();
        let chart = ErrorbarChart::new("sweep", "bond strength (MPa)", "UCS (MPa)")
            .series(ErrorSeries::new("UCS, 5 seeds", &x, &mean, &std))
            .fit(Series::new("fit", &fx, &fy).dashed());
        errorbar_chart(&p, &chart).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        let empty = ErrorbarChart::new("e", "x", "y").series(ErrorSeries::new("s", &[], &[], &[]));
        let pe = dir.path().join("sweep_empty.png");
        errorbar_chart(&pe, &empty).unwrap();
        assert_eq!(png_dims(&pe), (1200, 800));
        let bad = ErrorbarChart::new("e", "x", "y").series(ErrorSeries::new("s", &x, &mean, &[]));
        assert!(errorbar_chart(&p, &bad).is_err());
    }
}

#[cfg(test)]
mod extreme_tests {
    use super::*;
    use crate::testutil::TempDir;

    fn run(x: &[f64], y: &[f64]) {
        let dir = TempDir::new();
        let p = dir.path().join("extreme.png");
        let chart = LineChart::new("extreme", "x", "y").series(Series::new("s", x, y));
        let r = line_chart(&p, &chart);
        assert!(
            r.is_ok() || matches!(r, Err(IoError::InvalidInput { .. })),
            "{x:?} {y:?}: {r:?}"
        );
    }

    #[test]
    fn huge_span() {
        run(&[-1e308, 1e308], &[1.0, 2.0]);
    }

    #[test]
    fn subnormal_span() {
        run(&[0.0, 1e-300], &[1e-310, 2e-310]);
    }

    #[test]
    fn max_values() {
        run(&[f64::MAX, f64::MAX], &[f64::MIN, f64::MAX]);
    }

    #[test]
    fn largest_accepted_span() {
        run(&[-4e299, 4e299], &[-1e-300, 1e-300]);
    }

    #[test]
    fn tiny_relative_span() {
        run(&[1.0, 1.0 + 1e-15], &[5.0, 5.0]);
    }
}
