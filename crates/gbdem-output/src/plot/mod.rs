//! PNG figures drawn with plotters, in one house style: white background, DejaVu Sans text
//! (14–22 px), light grey grid, legend, 1200 × 800 px by default.
//!
//! Every figure takes plain data (borrowed slices) plus a title and axis labels that include
//! the units the caller converted to (e.g. `"axial stress (MPa)"`), and writes the PNG
//! atomically. Non-finite values are skipped (a line is broken at a NaN), empty series draw an
//! empty frame, and bad input (mismatched lengths, a zero image size) gives
//! [`IoError::InvalidInput`] without writing anything.
//!
//! Figures, one module each:
//! - [`line_chart`], [`dual_axis_chart`], [`errorbar_chart`] ([`charts`]);
//! - [`stress_strain_chart`] ([`stress_strain`]);
//! - [`hudson_plot`] ([`hudson`]);
//! - [`stereonet`](fn@stereonet) ([`mod@stereonet`]);
//! - [`side_views`], [`particle_section`] ([`sections`]).
//!
//! Write the plotted data next to each figure as CSV ([`crate::table`]) so it can be replotted.
//!
//! The font (DejaVu Sans, Bitstream Vera licence, see `assets/fonts/LICENSE-DejaVuSans.txt`) is
//! embedded in the binary and registered with plotters on first use.

pub mod charts;
pub mod hudson;
pub mod sections;
pub mod stereonet;
pub mod stress_strain;

pub use charts::{
    DualAxisChart, ErrorSeries, ErrorbarChart, LineChart, dual_axis_chart, errorbar_chart,
    line_chart,
};
pub use hudson::{HudsonPlot, SourcePoint, hudson_plot};
pub use sections::{CylinderOutline, ParticleSection, SideViews, particle_section, side_views};
pub use stereonet::{Stereonet, StereonetMode, equal_area_lower, stereonet};
pub use stress_strain::{StressStrainChart, stress_strain_chart};

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::IoError;
use crate::atomic::write_atomic;

/// Default figure size in pixels (width, height).
pub const DEFAULT_SIZE: (u32, u32) = (1200, 800);

/// Largest accepted figure side in pixels.
const MAX_SIDE: u32 = 16_384;

/// The embedded font, DejaVu Sans 2.37.
static FONT_BYTES: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fonts/DejaVuSans.ttf"
));

/// Font family name every style in this module uses.
const FONT: &str = "sans-serif";

/// Registers the embedded font once per process; returns the error message if that failed.
fn ensure_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
            .map_err(|_| "the embedded DejaVu Sans font could not be loaded".to_string())
    })
    .clone()
}

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Mid grey.
    pub const GREY: Rgb = Rgb(127, 127, 127);
    /// House blue (first palette colour).
    pub const BLUE: Rgb = Rgb(31, 119, 180);
    /// House orange.
    pub const ORANGE: Rgb = Rgb(255, 127, 14);
    /// House green.
    pub const GREEN: Rgb = Rgb(44, 160, 44);
    /// House red.
    pub const RED: Rgb = Rgb(214, 39, 40);
    /// House purple.
    pub const PURPLE: Rgb = Rgb(148, 103, 189);
    /// House brown.
    pub const BROWN: Rgb = Rgb(140, 86, 75);
    /// Yellow that stays visible on white (for e.g. clay minerals).
    pub const YELLOW: Rgb = Rgb(230, 200, 20);

    /// The `i`-th colour of the house palette (10 colours, repeating).
    pub fn palette(i: usize) -> Rgb {
        const P: [Rgb; 10] = [
            Rgb::BLUE,
            Rgb::ORANGE,
            Rgb::GREEN,
            Rgb::RED,
            Rgb::PURPLE,
            Rgb::BROWN,
            Rgb(227, 119, 194),
            Rgb::GREY,
            Rgb(188, 189, 34),
            Rgb(23, 190, 207),
        ];
        P[i % P.len()]
    }

    fn to_plotters(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }

    /// A darker shade, for outlines.
    fn darker(self) -> Rgb {
        let f = |c: u8| (f64::from(c) * 0.6) as u8;
        Rgb(f(self.0), f(self.1), f(self.2))
    }
}

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Solid line.
    #[default]
    Solid,
    /// Dashed line (e.g. a lab curve overlay).
    Dashed,
    /// Markers only.
    Points,
    /// Solid line with markers.
    LinePoints,
}

/// A named (x, y) data series. Points where x or y is not finite are skipped and break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series<'a> {
    /// Legend entry; empty for no legend entry.
    pub name: String,
    /// x values, in the unit of the x axis label.
    pub x: &'a [f64],
    /// y values, in the unit of the y axis label; same length as `x`.
    pub y: &'a [f64],
    /// Colour; `None` picks the next house palette colour.
    pub color: Option<Rgb>,
    /// Line or marker style.
    pub style: LineStyle,
}

impl<'a> Series<'a> {
    /// A solid line series with an automatic colour.
    pub fn new(name: impl Into<String>, x: &'a [f64], y: &'a [f64]) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            color: None,
            style: LineStyle::Solid,
        }
    }

    /// Sets the colour.
    pub fn color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }

    /// Sets the style.
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// Shorthand for a dashed line.
    pub fn dashed(self) -> Self {
        self.style(LineStyle::Dashed)
    }

    /// Shorthand for markers only.
    pub fn points(self) -> Self {
        self.style(LineStyle::Points)
    }
}

/// A labelled reference line: vertical at x = `value` or horizontal at y = `value`, in the axis
/// unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position on the axis, in the axis unit.
    pub value: f64,
    /// Text drawn next to the line (may be empty).
    pub label: String,
    /// Colour; `None` is dark grey.
    pub color: Option<Rgb>,
}

impl Marker {
    /// A dark grey marker line.
    pub fn new(value: f64, label: impl Into<String>) -> Self {
        Marker {
            value,
            label: label.into(),
            color: None,
        }
    }

    /// Sets the colour.
    pub fn color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// A category (mineral, crack type, ...) with its legend name and colour.
#[derive(Debug, Clone, PartialEq)]
pub struct Category {
    /// The integer code used in the data.
    pub id: i32,
    /// Legend name.
    pub name: String,
    /// Fill colour.
    pub color: Rgb,
}

impl Category {
    /// A category with code `id`, legend `name` and `color`.
    pub fn new(id: i32, name: impl Into<String>, color: Rgb) -> Self {
        Category {
            id,
            name: name.into(),
            color,
        }
    }
}

/// Where the legend goes inside the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// The corner with the fewest data points (line-type charts; elsewhere upper right).
    #[default]
    Auto,
    /// Top left corner.
    UpperLeft,
    /// Top right corner.
    UpperRight,
    /// Bottom left corner.
    LowerLeft,
    /// Bottom right corner.
    LowerRight,
    /// No legend.
    Hidden,
}

// ----------------------------------------------------------------------------------------------
// Internal plumbing shared by the figure modules.

type Backend<'b> = BitMapBackend<'b>;
type Area<'b> = DrawingArea<Backend<'b>, Shift>;
type Chart<'a, 'b> = ChartContext<'a, Backend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Font sizes in px.
const TITLE_PX: u32 = 22;
const LABEL_PX: u32 = 17;
const TICK_PX: u32 = 15;
const LEGEND_PX: u32 = 15;
const NOTE_PX: u32 = 14;

fn font(px: u32) -> TextStyle<'static> {
    (FONT, px).into_font().color(&BLACK)
}

/// Renders a figure of `size` pixels with `draw` and writes it as a PNG to `path`.
fn render<F>(path: &Path, size: (u32, u32), draw: F) -> Result<(), IoError>
where
    F: FnOnce(&Area<'_>) -> DrawResult,
{
    let (w, h) = size;
    if w < 100 || h < 100 || w > MAX_SIDE || h > MAX_SIDE {
        return Err(IoError::invalid(
            path,
            format!("figure size {w}x{h} px is outside 100..={MAX_SIDE} px per side"),
        ));
    }
    let plot_err = |message: String| IoError::Plot {
        path: path.to_path_buf(),
        message,
    };
    ensure_font().map_err(plot_err)?;

    let mut buf = vec![255u8; w as usize * h as usize * 3];
    let outcome = catch_unwind(AssertUnwindSafe(|| -> DrawResult {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
        Ok(())
    }));
    match outcome {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(plot_err(e.to_string())),
        Err(_) => return Err(plot_err("the plotting library panicked".into())),
    }
    let png = encode_png(&buf, w, h).map_err(|e| plot_err(format!("PNG encoding failed: {e}")))?;
    write_atomic(path, &png)
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Draws the figure title at the top of `root` and returns the area below it.
fn titled<'b>(root: &Area<'b>, title: &str) -> Result<Area<'b>, Box<dyn std::error::Error>> {
    if title.is_empty() {
        return Ok(root.margin(10, 0, 0, 0));
    }
    Ok(root.titled(title, font(TITLE_PX))?)
}

/// Running min/max of finite values.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    lo: f64,
    hi: f64,
}

impl Bounds {
    fn new() -> Self {
        Bounds {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }

    fn add(&mut self, v: f64) {
        if v.is_finite() {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }

    fn add_all(&mut self, vs: &[f64]) {
        for &v in vs {
            self.add(v);
        }
    }

    fn is_empty(&self) -> bool {
        self.lo > self.hi
    }

    /// The range widened by `frac` of its span on each side; (0, 1) if empty, and a small
    /// symmetric range around a single value.
    fn padded(&self, frac: f64) -> (f64, f64) {
        if self.is_empty() {
            return (0.0, 1.0);
        }
        let span = self.hi - self.lo;
        if span <= f64::EPSILON * self.lo.abs().max(self.hi.abs()) || span == 0.0 {
            let d = (self.lo.abs() * 0.05).max(0.5);
            return (self.lo - d, self.hi + d);
        }
        (self.lo - span * frac, self.hi + span * frac)
    }
}

/// Largest axis span accepted; beyond it tick generation and aspect arithmetic overflow.
const MAX_SPAN: f64 = 1e300;

/// Checks that an axis range is usable: finite, min < max, span at most [`MAX_SPAN`].
fn check_range(path: &Path, (a, b): (f64, f64), what: &str) -> Result<(f64, f64), IoError> {
    if a.is_finite() && b.is_finite() && a < b && (b - a) <= MAX_SPAN {
        Ok((a, b))
    } else {
        Err(IoError::invalid(
            path,
            format!(
                "{what} range ({a:e}, {b:e}) cannot be plotted: it must be finite with min < max and span at most {MAX_SPAN:e}"
            ),
        ))
    }
}

/// The caller's range if given, else the data range padded by `frac` of its span; checked.
fn pick_range_padded(
    path: &Path,
    given: Option<(f64, f64)>,
    data: Bounds,
    frac: f64,
    what: &str,
) -> Result<(f64, f64), IoError> {
    check_range(path, given.unwrap_or_else(|| data.padded(frac)), what)
}

/// [`pick_range_padded`] with the default 4 % padding.
fn pick_range(
    path: &Path,
    given: Option<(f64, f64)>,
    data: Bounds,
    what: &str,
) -> Result<(f64, f64), IoError> {
    pick_range_padded(path, given, data, 0.04, what)
}

/// Checks that x and y of a series have the same length.
fn check_series(path: &Path, s: &Series<'_>) -> Result<(), IoError> {
    check_len(path, &s.name, "x", s.x.len(), "y", s.y.len())
}

fn check_len(
    path: &Path,
    name: &str,
    a: &str,
    na: usize,
    b: &str,
    nb: usize,
) -> Result<(), IoError> {
    if na == nb {
        return Ok(());
    }
    Err(IoError::invalid(
        path,
        format!("series \"{name}\" has {na} {a} values but {nb} {b} values"),
    ))
}

/// Formats a tick value for an axis whose visible span is `span`.
fn fmt_tick(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let step = nice_step(span.abs() / 9.0);
    let mag = v.abs().max(span.abs());
    if mag != 0.0 && !(1e-3..1e6).contains(&mag) {
        return format!("{v:.2e}");
    }
    let decimals = if step > 0.0 && step < 1.0 {
        ((-step.log10() - 1e-9).ceil() as usize).min(8)
    } else {
        0
    };
    // Add decimals while the rounded value misrepresents the tick (e.g. 0.25 on a 0.1 step).
    let mut s = format!("{v:.decimals$}");
    for d in decimals + 1..=decimals + 3 {
        if s.parse::<f64>()
            .is_ok_and(|r| (r - v).abs() <= 1e-9 * span.abs())
        {
            break;
        }
        s = format!("{v:.d$}");
    }
    // Avoid "-0" / "-0.00".
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// The smallest 1, 2 or 5 × 10^k at least `raw` (the tick step plotters is likely to use).
fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 0.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * p)
}

/// Layout of one Cartesian chart: margins and label-area sizes in px.
#[derive(Debug, Clone, Copy)]
struct Layout {
    margin: u32,
    left: u32,
    bottom: u32,
    right: u32,
}

impl Layout {
    const AXES: Layout = Layout {
        margin: 18,
        left: 90,
        bottom: 58,
        right: 0,
    };
    const BARE: Layout = Layout {
        margin: 18,
        left: 0,
        bottom: 0,
        right: 0,
    };

    fn builder<'a, 'b>(&self, area: &'a Area<'b>) -> ChartBuilder<'a, 'b, Backend<'b>> {
        let mut b = ChartBuilder::on(area);
        b.margin(self.margin)
            .margin_right(self.margin + 12)
            .x_label_area_size(self.bottom)
            .y_label_area_size(self.left)
            .right_y_label_area_size(self.right);
        b
    }

    /// Size in px of the plotting area this layout leaves on `area` (no drawing happens).
    fn plot_dims(&self, area: &Area<'_>) -> Result<(u32, u32), Box<dyn std::error::Error>> {
        let chart = self.builder(area).build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
        Ok(chart.plotting_area().dim_in_pixel())
    }

    fn build<'a, 'b>(
        &self,
        area: &'a Area<'b>,
        x: (f64, f64),
        y: (f64, f64),
    ) -> Result<Chart<'a, 'b>, Box<dyn std::error::Error>> {
        Ok(self.builder(area).build_cartesian_2d(x.0..x.1, y.0..y.1)?)
    }
}

/// Widens the x or y range so one data unit has the same length in px on both axes.
fn equal_aspect(x: (f64, f64), y: (f64, f64), (pw, ph): (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
    let s = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph);
    let widen = |(a, b): (f64, f64), px: f64| {
        let c = 0.5 * (a + b);
        let half = 0.5 * s * px;
        (c - half, c + half)
    };
    (widen(x, pw), widen(y, ph))
}

/// Draws the axes and grid of a Cartesian chart in the house style.
fn draw_mesh<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    x_label: &str,
    y_label: &str,
    grid: bool,
) -> DrawResult {
    let xr = chart.x_range();
    let yr = chart.y_range();
    let (xs, ys) = (xr.end - xr.start, yr.end - yr.start);
    let fx = move |v: &f64| fmt_tick(*v, xs);
    let fy = move |v: &f64| fmt_tick(*v, ys);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style(font(LABEL_PX))
        .label_style(font(TICK_PX))
        .x_labels(9)
        .y_labels(9)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .max_light_lines(0)
        .bold_line_style(RGBColor(228, 228, 228));
    if !grid {
        mesh.disable_mesh();
    }
    mesh.draw()?;
    Ok(())
}

/// Splits a series into runs of consecutive points where both coordinates are finite.
fn finite_runs(x: &[f64], y: &[f64], y_map: &dyn Fn(f64) -> f64) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        let b = y_map(b);
        if a.is_finite() && b.is_finite() {
            cur.push((a, b));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Draws a series (with its legend entry) on `chart`; `y_map` converts its y values into the
/// chart's y coordinate (identity except for right-axis series).
fn draw_series<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    s: &Series<'_>,
    color: Rgb,
    y_map: &dyn Fn(f64) -> f64,
) -> DrawResult {
    let c = color.to_plotters();
    let line = c.stroke_width(2);
    let dot = c.filled();
    if !s.name.is_empty() {
        let anno = chart.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?;
        anno.label(s.name.clone());
        match s.style {
            LineStyle::Solid => {
                anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], line))
            }
            LineStyle::Dashed => anno.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (9, 0)], line)
                    + PathElement::new(vec![(15, 0), (24, 0)], line)
            }),
            LineStyle::Points => anno.legend(move |(x, y)| Circle::new((x + 12, y), 4, dot)),
            LineStyle::LinePoints => anno.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (24, 0)], line)
                    + Circle::new((12, 0), 4, dot)
            }),
        };
    }
    for run in finite_runs(s.x, s.y, y_map) {
        match s.style {
            LineStyle::Solid => {
                chart.draw_series(LineSeries::new(run, line))?;
            }
            LineStyle::Dashed => {
                chart.draw_series(DashedLineSeries::new(run, 10, 6, line))?;
            }
            LineStyle::Points => {
                chart.draw_series(run.into_iter().map(|p| Circle::new(p, 4, dot)))?;
            }
            LineStyle::LinePoints => {
                chart.draw_series(LineSeries::new(run.clone(), line))?;
                chart.draw_series(run.into_iter().map(|p| Circle::new(p, 4, dot)))?;
            }
        }
    }
    Ok(())
}

/// Draws `text` with a translucent white box behind it, anchored at data point `at` with a
/// pixel offset and the given text anchor.
fn boxed_label<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    at: (f64, f64),
    offset: (i32, i32),
    anchor: (HPos, VPos),
    text: &str,
    color: Rgb,
) -> DrawResult {
    if text.is_empty() || !at.0.is_finite() || !at.1.is_finite() {
        return Ok(());
    }
    let c = color.to_plotters();
    let style = font(NOTE_PX).color(&c).pos(Pos::new(anchor.0, anchor.1));
    let (w, h) = chart.plotting_area().estimate_text_size(text, &style)?;
    let (w, h) = (w as i32, h as i32);
    let x0 = match anchor.0 {
        HPos::Left => offset.0,
        HPos::Center => offset.0 - w / 2,
        HPos::Right => offset.0 - w,
    };
    let y0 = match anchor.1 {
        VPos::Top => offset.1,
        VPos::Center => offset.1 - h / 2,
        VPos::Bottom => offset.1 - h,
    };
    let bg = WHITE.mix(0.8).filled();
    chart.plotting_area().draw(
        &(EmptyElement::at(at)
            + Rectangle::new([(x0 - 3, y0 - 2), (x0 + w + 3, y0 + h + 2)], bg)
            + Text::new(text.to_string(), offset, style)),
    )?;
    Ok(())
}

/// Draws vertical (`vertical = true`) or horizontal marker lines with labels.
fn draw_markers<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    markers: &[Marker],
    vertical: bool,
) -> DrawResult {
    let xr = chart.x_range();
    let yr = chart.y_range();
    for m in markers.iter().filter(|m| m.value.is_finite()) {
        let color = m.color.unwrap_or(Rgb(70, 70, 70));
        let style = color.to_plotters().stroke_width(1);
        let (a, b) = if vertical {
            ((m.value, yr.start), (m.value, yr.end))
        } else {
            ((xr.start, m.value), (xr.end, m.value))
        };
        chart.draw_series(DashedLineSeries::new(vec![a, b], 7, 5, style))?;
        if vertical {
            boxed_label(chart, b, (5, 6), (HPos::Left, VPos::Top), &m.label, color)?;
        } else {
            boxed_label(
                chart,
                b,
                (-8, -4),
                (HPos::Right, VPos::Bottom),
                &m.label,
                color,
            )?;
        }
    }
    Ok(())
}

fn legend_pos(p: LegendPosition) -> Option<SeriesLabelPosition> {
    match p {
        LegendPosition::Auto | LegendPosition::UpperRight => Some(SeriesLabelPosition::UpperRight),
        LegendPosition::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        LegendPosition::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        LegendPosition::LowerRight => Some(SeriesLabelPosition::LowerRight),
        LegendPosition::Hidden => None,
    }
}

/// Resolves [`LegendPosition::Auto`] to the corner whose box (35 % of the width, 30 % of the
/// height) holds the fewest of `points`; ties prefer upper right, upper left, lower right.
fn auto_legend(
    pos: LegendPosition,
    x: (f64, f64),
    y: (f64, f64),
    points: impl Iterator<Item = (f64, f64)>,
) -> LegendPosition {
    if pos != LegendPosition::Auto {
        return pos;
    }
    let corners = [
        LegendPosition::UpperRight,
        LegendPosition::UpperLeft,
        LegendPosition::LowerRight,
        LegendPosition::LowerLeft,
    ];
    let mut counts = [0usize; 4];
    let (wx, wy) = (x.1 - x.0, y.1 - y.0);
    for (px, py) in points {
        let fx = (px - x.0) / wx;
        let fy = (py - y.0) / wy;
        let (left, right) = ((0.0..=0.35).contains(&fx), (0.65..=1.0).contains(&fx));
        let (low, high) = ((0.0..=0.30).contains(&fy), (0.70..=1.0).contains(&fy));
        for (k, hit) in [high && right, high && left, low && right, low && left]
            .into_iter()
            .enumerate()
        {
            counts[k] += usize::from(hit);
        }
    }
    let best = (0..4).min_by_key(|&k| counts[k]).unwrap_or(0);
    corners[best]
}

/// Draws the legend if `any` series carries a label and it is not hidden.
fn draw_legend<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    pos: LegendPosition,
    any: bool,
) -> DrawResult {
    let Some(pos) = legend_pos(pos).filter(|_| any) else {
        return Ok(());
    };
    chart
        .configure_series_labels()
        .position(pos)
        .margin(12)
        .legend_area_size(34)
        .label_font(font(LEGEND_PX))
        .background_style(WHITE.mix(0.88))
        .border_style(RGBColor(170, 170, 170))
        .draw()?;
    Ok(())
}

/// Colour of category `id` in `palette`, grey if it is not listed.
fn category_color(palette: &[Category], id: i32) -> Rgb {
    palette
        .iter()
        .find(|c| c.id == id)
        .map_or(Rgb(160, 160, 160), |c| c.color)
}

#[cfg(test)]
pub(crate) mod test_support {
    //! Checks shared by the figure tests.

    use std::path::Path;

    /// Reads a PNG's width and height from its IHDR chunk and checks the signature.
    pub fn png_dims(path: &Path) -> (u32, u32) {
        let bytes = std::fs::read(path).unwrap();
        assert!(bytes.len() > 100, "PNG too small: {} bytes", bytes.len());
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(&bytes[12..16], b"IHDR");
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        (w, h)
    }

    /// Decodes the PNG and returns the number of pixels that are not white.
    pub fn non_white_pixels(path: &Path) -> usize {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf[..info.buffer_size()]
            .chunks(3)
            .filter(|p| p != &[255, 255, 255])
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_formatting() {
        assert_eq!(fmt_tick(0.0, 10.0), "0");
        assert_eq!(fmt_tick(20.0, 100.0), "20");
        assert_eq!(fmt_tick(0.25, 1.0), "0.25");
        assert_eq!(fmt_tick(-0.0001, 0.001), "-0.0001");
        assert_eq!(fmt_tick(-1e-9, 1.0), "0.0");
        assert_eq!(fmt_tick(2e7, 1e8), "2.00e7");
        assert_eq!(fmt_tick(f64::NAN, 1.0), "");
    }

    #[test]
    fn bounds_and_aspect() {
        let mut b = Bounds::new();
        assert_eq!(b.padded(0.1), (0.0, 1.0));
        b.add(f64::NAN);
        b.add(2.0);
        assert_eq!(b.padded(0.1), (1.5, 2.5));
        b.add(4.0);
        assert_eq!(b.padded(0.5), (1.0, 5.0));
        let (x, y) = equal_aspect((0.0, 10.0), (0.0, 10.0), (200, 100));
        assert_eq!(x, (-5.0, 15.0));
        assert_eq!(y, (0.0, 10.0));
    }

    #[test]
    fn bad_size_is_rejected() {
        let dir = crate::testutil::TempDir::new();
        let p = dir.path().join("x.png");
        let e = render(&p, (0, 800), |_| Ok(())).unwrap_err();
        assert!(matches!(e, IoError::InvalidInput { .. }));
        assert!(!p.exists());
    }
}
