//! Lower-hemisphere equal-area (Schmidt / Lambert azimuthal) stereonet of unit vectors such as
//! crack normals, as points and/or a density of counts on a grid.
//!
//! Axis convention: x points East, y North and z up; the caller maps specimen axes onto these
//! (for a cylinder loaded along z, horizontal normals of axial splitting cracks plot on the
//! primitive circle and vertical normals at the centre). A vector with z > 0 is replaced by
//! its opposite, since a crack normal has no sign.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    DrawResult, LABEL_PX, Layout, NOTE_PX, Rgb, TICK_PX, equal_aspect, font, render, titled,
};
use crate::IoError;

/// What [`stereonet`](fn@stereonet) draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StereonetMode {
    /// One marker per vector.
    #[default]
    Points,
    /// Counts per grid cell, shaded white to dark red, with a colour bar.
    Density,
    /// Density shading with the points on top.
    PointsAndDensity,
}

/// Input of [`stereonet`](fn@stereonet).
#[derive(Debug, Clone, PartialEq)]
pub struct Stereonet<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// Direction vectors (any non-zero length; zero or non-finite vectors are skipped).
    pub vectors: &'a [[f64; 3]],
    /// Points, density or both.
    pub mode: StereonetMode,
    /// Marker colour.
    pub point_color: Rgb,
    /// Number of density cells across the net's diameter (at least 4; default 36). The
    /// projection is equal-area, so counts per cell are proportional to the density of
    /// directions.
    pub grid: usize,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> Stereonet<'a> {
    /// A point stereonet of `vectors`.
    pub fn new(title: impl Into<String>, vectors: &'a [[f64; 3]]) -> Self {
        Stereonet {
            title: title.into(),
            vectors,
            mode: StereonetMode::Points,
            point_color: Rgb::BLUE,
            grid: 36,
            size: super::DEFAULT_SIZE,
        }
    }

    /// Sets the mode.
    pub fn mode(mut self, mode: StereonetMode) -> Self {
        self.mode = mode;
        self
    }
}

/// Projects a direction onto the lower-hemisphere equal-area net of radius 1: returns (X, Y)
/// with X towards East (+x) and Y towards North (+y), or `None` for a zero or non-finite
/// vector. Upper-hemisphere vectors are flipped first. A vertical vector maps to the centre, a
/// horizontal one onto the primitive circle.
pub fn equal_area_lower(v: [f64; 3]) -> Option<[f64; 2]> {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    let mut u = v.map(|c| c / len);
    if u[2] > 0.0 {
        u = u.map(|c| -c);
    }
    // Lambert azimuthal: r = sqrt(2) sin(θ/2) with θ the angle from straight down, scaled so
    // r = 1 at θ = 90°; this reduces to (x, y) / sqrt(1 - z) for z <= 0.
    let s = (1.0 - u[2]).sqrt();
    Some([u[0] / s, u[1] / s])
}

/// Sequential colour map from white (0) to dark red (1).
fn heat(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (255.0, 255.0, 255.0),
        (255.0, 237.0, 160.0),
        (254.0, 178.0, 76.0),
        (240.0, 59.0, 32.0),
        (128.0, 0.0, 38.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Draws the stereonet to a PNG at `path`.
pub fn stereonet(path: impl AsRef<Path>, net: &Stereonet<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    if net.grid < 4 || net.grid > 1000 {
        return Err(IoError::invalid(
            path,
            format!(
                "stereonet grid must have 4..=1000 cells across, not {}",
                net.grid
            ),
        ));
    }
    let projected: Vec<[f64; 2]> = net
        .vectors
        .iter()
        .filter_map(|&v| equal_area_lower(v))
        .collect();
    let g = net.grid;
    let mut counts = vec![0u32; g * g];
    for p in &projected {
        let cell = |c: f64| (((c + 1.0) * 0.5 * g as f64).floor().max(0.0) as usize).min(g - 1);
        counts[cell(p[1]) * g + cell(p[0])] += 1;
    }
    let max = counts.iter().copied().max().unwrap_or(0);
    let density = matches!(
        net.mode,
        StereonetMode::Density | StereonetMode::PointsAndDensity
    );
    let points = matches!(
        net.mode,
        StereonetMode::Points | StereonetMode::PointsAndDensity
    );

    render(path, net.size, |root| {
        let area = titled(root, &net.title)?;
        let (w, _) = area.dim_in_pixel();
        let (main, bar) = if density {
            let (a, b) = area.split_horizontally(w.saturating_sub(150));
            (a, Some(b))
        } else {
            (area, None)
        };
        let layout = Layout::BARE;
        let r = 1.22;
        let (xr, yr) = equal_aspect((-r, r), (-r, r), layout.plot_dims(&main)?);
        let mut c = layout.build(&main, xr, yr)?;

        if density && max > 0 {
            let step = 2.0 / g as f64;
            let cells = (0..g * g).filter_map(|k| {
                let (i, j) = (k % g, k / g);
                let (x0, y0) = (-1.0 + i as f64 * step, -1.0 + j as f64 * step);
                let (cx, cy) = (x0 + 0.5 * step, y0 + 0.5 * step);
                (counts[k] > 0 && cx * cx + cy * cy <= 1.0).then(|| {
                    let col = heat(f64::from(counts[k]) / f64::from(max));
                    Rectangle::new([(x0, y0), (x0 + step, y0 + step)], col.filled())
                })
            });
            c.draw_series(cells)?;
            // Mask cell corners that stick out of the primitive circle.
            let (r0, r1) = (1.0, 1.0 + 1.5 * step);
            let ring = (0..360).map(|k| {
                let (a, b) = ((k as f64).to_radians(), ((k + 1) as f64).to_radians());
                Polygon::new(
                    vec![
                        (r0 * a.cos(), r0 * a.sin()),
                        (r1 * a.cos(), r1 * a.sin()),
                        (r1 * b.cos(), r1 * b.sin()),
                        (r0 * b.cos(), r0 * b.sin()),
                    ],
                    WHITE.filled(),
                )
            });
            c.draw_series(ring)?;
        }
        draw_frame(&mut c)?;
        if points {
            let fill = net.point_color.to_plotters().mix(0.65).filled();
            c.draw_series(projected.iter().map(|p| Circle::new((p[0], p[1]), 3, fill)))?;
        }
        let note = font(NOTE_PX).pos(Pos::new(HPos::Left, VPos::Bottom));
        c.draw_series(std::iter::once(
            EmptyElement::at((xr.0, yr.0))
                + Text::new(
                    format!("lower hemisphere, equal area; n = {}", projected.len()),
                    (8, -8),
                    note,
                ),
        ))?;
        if let Some(bar) = bar {
            draw_colour_bar(&bar, max)?;
        }
        Ok(())
    })
}

/// Primitive circle, centre cross and N/E/S/W ticks with letters.
fn draw_frame<'a, 'b: 'a>(c: &mut super::Chart<'a, 'b>) -> DrawResult {
    let circle: Vec<(f64, f64)> = (0..=360)
        .map(|k| {
            let a = (k as f64).to_radians();
            (a.cos(), a.sin())
        })
        .collect();
    c.draw_series(std::iter::once(PathElement::new(
        circle,
        BLACK.stroke_width(2),
    )))?;
    let thin = BLACK.stroke_width(1);
    c.draw_series([
        PathElement::new(vec![(-0.03, 0.0), (0.03, 0.0)], thin),
        PathElement::new(vec![(0.0, -0.03), (0.0, 0.03)], thin),
    ])?;
    let ticks = [
        ((0.0, 1.0), "N", (HPos::Center, VPos::Bottom), (0, -4)),
        ((1.0, 0.0), "E", (HPos::Left, VPos::Center), (4, 0)),
        ((0.0, -1.0), "S", (HPos::Center, VPos::Top), (0, 4)),
        ((-1.0, 0.0), "W", (HPos::Right, VPos::Center), (-4, 0)),
    ];
    for ((x, y), letter, (h, v), (dx, dy)) in ticks {
        let end = (x * 1.05, y * 1.05);
        c.draw_series(std::iter::once(PathElement::new(
            vec![(x, y), end],
            BLACK.stroke_width(2),
        )))?;
        let style = font(LABEL_PX).pos(Pos::new(h, v));
        c.draw_series(std::iter::once(
            EmptyElement::at(end) + Text::new(letter, (dx, dy), style),
        ))?;
    }
    Ok(())
}

/// Vertical colour bar from 0 to `max` counts per cell.
fn draw_colour_bar(area: &super::Area<'_>, max: u32) -> DrawResult {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let (x0, x1) = (20, 44.min(w));
    let (y0, y1) = (h / 5, h * 4 / 5);
    if y1 <= y0 {
        return Ok(());
    }
    for y in y0..y1 {
        let t = f64::from(y1 - 1 - y) / f64::from(y1 - 1 - y0).max(1.0);
        area.draw(&Rectangle::new([(x0, y), (x1, y + 1)], heat(t).filled()))?;
    }
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))?;
    let tick = font(TICK_PX).pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new(max.to_string(), (x1 + 6, y0), tick.clone()))?;
    area.draw(&Text::new("0", (x1 + 6, y1), tick))?;
    let title = font(TICK_PX).pos(Pos::new(HPos::Left, VPos::Bottom));
    area.draw(&Text::new("count per cell", (x0 - 10, y0 - 14), title))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_support::{non_white_pixels, png_dims};
    use crate::testutil::TempDir;

    #[test]
    fn projection() {
        let close =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
        assert!(close(
            equal_area_lower([0.0, 0.0, -1.0]).unwrap(),
            [0.0, 0.0]
        ));
        assert!(close(
            equal_area_lower([0.0, 0.0, 5.0]).unwrap(),
            [0.0, 0.0]
        ));
        assert!(close(
            equal_area_lower([1.0, 0.0, 0.0]).unwrap(),
            [1.0, 0.0]
        ));
        assert!(close(
            equal_area_lower([0.0, 2.0, 0.0]).unwrap(),
            [0.0, 1.0]
        ));
        // Upper hemisphere flips to the opposite azimuth.
        let p = equal_area_lower([1.0, 0.0, 1.0]).unwrap();
        let q = equal_area_lower([-1.0, 0.0, -1.0]).unwrap();
        assert!(close(p, q) && p[0] < 0.0);
        // 45° from vertical: r = sqrt(2) sin(22.5°).
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        assert!((r - 2f64.sqrt() * 22.5f64.to_radians().sin()).abs() < 1e-12);
        assert!(equal_area_lower([0.0; 3]).is_none());
        assert!(equal_area_lower([f64::NAN, 0.0, 1.0]).is_none());
        // Equal area: uniformly random directions fill equal areas equally. The fraction within
        // r <= sqrt(1/2) of the net (half its area) should be about half.
        let mut inner = 0;
        let n = 20_000;
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..n {
            let z = -rnd();
            let phi = rnd() * std::f64::consts::TAU;
            let h = (1.0 - z * z).sqrt();
            let p = equal_area_lower([h * phi.cos(), h * phi.sin(), z]).unwrap();
            if p[0] * p[0] + p[1] * p[1] <= 0.5 {
                inner += 1;
            }
        }
        let frac = inner as f64 / n as f64;
        assert!((frac - 0.5).abs() < 0.02, "{frac}");
    }

    #[test]
    fn all_modes_draw() {
        let dir = TempDir::new();
        let vectors: Vec<[f64; 3]> = (0..500)
            .map(|i| {
                let t = i as f64 * 0.61;
                [t.cos(), t.sin(), 0.3 * (t * 0.7).sin()]
            })
            .collect();
        for (k, mode) in [
            StereonetMode::Points,
            StereonetMode::Density,
            StereonetMode::PointsAndDensity,
        ]
        .into_iter()
        .enumerate()
        {
            let p = dir.path().join(format!("net{k}.png"));
            stereonet(&p, &Stereonet::new("crack normals", &vectors).mode(mode)).unwrap();
            assert_eq!(png_dims(&p), (1200, 800));
            assert!(non_white_pixels(&p) > 5_000);
        }
    }

    #[test]
    fn empty_and_bad_grid() {
        let dir = TempDir::new();
        let p = dir.path().join("net.png");
        stereonet(
            &p,
            &Stereonet::new("", &[]).mode(StereonetMode::PointsAndDensity),
        )
        .unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        stereonet(&p, &Stereonet::new("", &[[0.0; 3]])).unwrap();
        let mut net = Stereonet::new("", &[]);
        net.grid = 1;
        assert!(matches!(
            stereonet(&p, &net),
            Err(IoError::InvalidInput { .. })
        ));
    }
}
