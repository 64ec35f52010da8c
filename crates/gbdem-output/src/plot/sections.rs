//! Specimen views at equal aspect ratio: [`side_views`] (two orthogonal projections of points,
//! e.g. cracks) and [`particle_section`] (particles of a slice drawn at true radius).
//!
//! All coordinates and radii are in mm (or whatever length unit the axis labels state).

use std::path::Path;

use plotters::prelude::*;

use super::{
    Bounds, Category, DrawResult, Layout, LegendPosition, Rgb, category_color, draw_legend,
    draw_mesh, equal_aspect, pick_range_padded, render, titled,
};
use crate::IoError;

/// Outline of an upright cylinder specimen (axis along z), drawn as a rectangle in side views.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderOutline {
    /// Axis position (x, y) in mm.
    pub centre: [f64; 2],
    /// Radius in mm.
    pub radius: f64,
    /// Bottom face height in mm.
    pub z_min: f64,
    /// Top face height in mm.
    pub z_max: f64,
}

/// Input of [`side_views`].
#[derive(Debug, Clone, PartialEq)]
pub struct SideViews<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// Point positions in mm.
    pub points: &'a [[f64; 3]],
    /// Category code per point (e.g. 0 inter-grain, 1 intra-grain).
    pub categories: &'a [i32],
    /// Legend name and colour per category, drawn in this order (later on top). Points whose
    /// category is not listed are drawn first, in light grey.
    pub palette: Vec<Category>,
    /// Optional specimen outline.
    pub outline: Option<CylinderOutline>,
    /// Axis labels for x, y and z, with unit; default `x (mm)`, `y (mm)`, `z (mm)`.
    pub axis_labels: [String; 3],
    /// Marker radius in px.
    pub point_px: u32,
    /// Legend placement (in the right-hand view).
    pub legend: LegendPosition,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> SideViews<'a> {
    /// Side views of `points` coloured by `categories` using `palette`.
    pub fn new(
        title: impl Into<String>,
        points: &'a [[f64; 3]],
        categories: &'a [i32],
        palette: Vec<Category>,
    ) -> Self {
        SideViews {
            title: title.into(),
            points,
            categories,
            palette,
            outline: None,
            axis_labels: ["x (mm)".into(), "y (mm)".into(), "z (mm)".into()],
            point_px: 2,
            legend: LegendPosition::UpperRight,
            size: super::DEFAULT_SIZE,
        }
    }

    /// Sets the specimen outline.
    pub fn outline(mut self, outline: CylinderOutline) -> Self {
        self.outline = Some(outline);
        self
    }
}

/// Draws the x–z (left) and y–z (right) views to a PNG at `path`. Both views share one scale.
pub fn side_views(path: impl AsRef<Path>, views: &SideViews<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    if views.categories.len() != views.points.len() {
        return Err(IoError::invalid(
            path,
            format!(
                "{} points but {} category codes",
                views.points.len(),
                views.categories.len()
            ),
        ));
    }
    let (mut bh, mut bz) = (Bounds::new(), Bounds::new());
    for p in views.points {
        bh.add(p[0]);
        bh.add(p[1]);
        bz.add(p[2]);
    }
    if let Some(o) = views.outline {
        for (c, sign) in [(0, -1.0), (0, 1.0), (1, -1.0), (1, 1.0)] {
            bh.add(o.centre[c] + sign * o.radius);
        }
        bz.add(o.z_min);
        bz.add(o.z_max);
    }
    let hr = pick_range_padded(path, None, bh, 0.05, "horizontal")?;
    let zr = pick_range_padded(path, None, bz, 0.05, "z")?;
    let order = draw_order(&views.palette, views.categories);

    render(path, views.size, |root| {
        let area = titled(root, &views.title)?;
        let panels = area.split_evenly((1, 2));
        let layout = Layout::AXES;
        let (hr, zr) = equal_aspect(hr, zr, layout.plot_dims(&panels[0])?);
        for (k, panel) in panels.iter().enumerate() {
            let mut c = layout.build(panel, hr, zr)?;
            draw_mesh(&mut c, &views.axis_labels[k], &views.axis_labels[2], true)?;
            if let Some(o) = views.outline {
                let (a, b) = (o.centre[k] - o.radius, o.centre[k] + o.radius);
                let rect = vec![
                    (a, o.z_min),
                    (b, o.z_min),
                    (b, o.z_max),
                    (a, o.z_max),
                    (a, o.z_min),
                ];
                c.draw_series(std::iter::once(PathElement::new(
                    rect,
                    RGBColor(90, 90, 90).stroke_width(2),
                )))?;
            }
            for (id, style) in &order {
                let col = style.map_or(Rgb(190, 190, 190), |s| s.color).to_plotters();
                let fill = col.filled();
                let pts = views
                    .points
                    .iter()
                    .zip(views.categories)
                    .filter(|(p, cat)| *cat == id && p[k].is_finite() && p[2].is_finite())
                    .map(|(p, _)| Circle::new((p[k], p[2]), views.point_px, fill));
                let anno = c.draw_series(pts)?;
                if let (1, Some(s)) = (k, style) {
                    anno.label(s.name.clone())
                        .legend(move |(x, y)| Circle::new((x + 12, y), 4, col.filled()));
                }
            }
            if k == 1 {
                draw_legend(&mut c, views.legend, !views.palette.is_empty())?;
            }
        }
        Ok(())
    })
}

/// Categories to draw, in order: unlisted codes present in the data first (grey, no legend),
/// then the palette entries.
fn draw_order<'p>(palette: &'p [Category], cats: &[i32]) -> Vec<(i32, Option<&'p Category>)> {
    let mut unlisted: Vec<i32> = cats
        .iter()
        .copied()
        .filter(|c| palette.iter().all(|p| p.id != *c))
        .collect();
    unlisted.sort_unstable();
    unlisted.dedup();
    let mut order: Vec<(i32, Option<&Category>)> =
        unlisted.into_iter().map(|c| (c, None)).collect();
    order.extend(palette.iter().map(|p| (p.id, Some(p))));
    order
}

/// Input of [`particle_section`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleSection<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// Particle centres in the section plane, (x, z) in mm.
    pub centres: &'a [[f64; 2]],
    /// Radius of each particle's circle in the section, in mm (the caller chooses the true
    /// radius or the radius of the cut through the sphere).
    pub radii: &'a [f64],
    /// Category code per particle (e.g. mineral).
    pub categories: &'a [i32],
    /// Legend name and colour per category (e.g. quartz red, feldspar purple, clay yellow,
    /// other black). Unlisted codes are drawn light grey.
    pub palette: Vec<Category>,
    /// Horizontal axis label with unit; default `x (mm)`.
    pub x_label: String,
    /// Vertical axis label with unit; default `z (mm)`.
    pub z_label: String,
    /// Legend placement (outside the particles is not possible, so it may cover some).
    pub legend: LegendPosition,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> ParticleSection<'a> {
    /// A section of particles at `centres` (x, z; mm) with `radii` (mm), coloured by
    /// `categories` using `palette`.
    pub fn new(
        title: impl Into<String>,
        centres: &'a [[f64; 2]],
        radii: &'a [f64],
        categories: &'a [i32],
        palette: Vec<Category>,
    ) -> Self {
        ParticleSection {
            title: title.into(),
            centres,
            radii,
            categories,
            palette,
            x_label: "x (mm)".into(),
            z_label: "z (mm)".into(),
            legend: LegendPosition::UpperRight,
            size: super::DEFAULT_SIZE,
        }
    }
}

/// Draws the section to a PNG at `path`, each particle a filled disc at its radius in data
/// units (so it scales with the axes), with a darker rim when large enough to see.
pub fn particle_section(path: impl AsRef<Path>, sec: &ParticleSection<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    let n = sec.centres.len();
    if sec.radii.len() != n || sec.categories.len() != n {
        return Err(IoError::invalid(
            path,
            format!(
                "{n} centres, {} radii and {} category codes: need one each per particle",
                sec.radii.len(),
                sec.categories.len()
            ),
        ));
    }
    let ok = |i: usize| {
        let (c, r) = (sec.centres[i], sec.radii[i]);
        c[0].is_finite() && c[1].is_finite() && r.is_finite() && r > 0.0
    };
    let (mut bx, mut bz) = (Bounds::new(), Bounds::new());
    for i in (0..n).filter(|&i| ok(i)) {
        let (c, r) = (sec.centres[i], sec.radii[i]);
        bx.add(c[0] - r);
        bx.add(c[0] + r);
        bz.add(c[1] - r);
        bz.add(c[1] + r);
    }
    let xr = pick_range_padded(path, None, bx, 0.03, "x")?;
    let zr = pick_range_padded(path, None, bz, 0.03, "z")?;

    render(path, sec.size, |root| {
        let area = titled(root, &sec.title)?;
        let layout = Layout::AXES;
        let dims = layout.plot_dims(&area)?;
        let (xr, zr) = equal_aspect(xr, zr, dims);
        let mut c = layout.build(&area, xr, zr)?;
        draw_mesh(&mut c, &sec.x_label, &sec.z_label, false)?;
        let px_per_unit = f64::from(dims.0.max(1)) / (xr.1 - xr.0);
        for i in (0..n).filter(|&i| ok(i)) {
            draw_disc(
                &mut c,
                sec.centres[i],
                sec.radii[i],
                px_per_unit,
                category_color(&sec.palette, sec.categories[i]),
            )?;
        }
        for cat in &sec.palette {
            let col = cat.color.to_plotters();
            c.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                .label(cat.name.clone())
                .legend(move |(x, y)| Circle::new((x + 12, y), 6, col.filled()));
        }
        draw_legend(&mut c, sec.legend, !sec.palette.is_empty())
    })
}

/// One particle as a polygon in data coordinates, with enough sides to look round.
fn draw_disc<'a, 'b: 'a>(
    c: &mut super::Chart<'a, 'b>,
    centre: [f64; 2],
    r: f64,
    px_per_unit: f64,
    color: Rgb,
) -> DrawResult {
    let r_px = r * px_per_unit;
    let sides = ((std::f64::consts::TAU * r_px / 3.0).ceil() as usize).clamp(8, 64);
    let pts: Vec<(f64, f64)> = (0..sides)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / sides as f64;
            (centre[0] + r * a.cos(), centre[1] + r * a.sin())
        })
        .collect();
    c.draw_series(std::iter::once(Polygon::new(
        pts.clone(),
        color.to_plotters().filled(),
    )))?;
    if r_px >= 4.0 {
        let mut rim = pts;
        rim.push(rim[0]);
        c.draw_series(std::iter::once(PathElement::new(
            rim,
            color.darker().to_plotters().stroke_width(1),
        )))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_support::{non_white_pixels, png_dims};
    use crate::testutil::TempDir;

    fn cracks() -> (Vec<[f64; 3]>, Vec<i32>) {
        let pts: Vec<[f64; 3]> = (0..400)
            .map(|i| {
                let t = i as f64 * 0.77;
                [
                    12.0 * t.cos() * (t * 0.3).sin(),
                    12.0 * t.sin(),
                    50.0 + 45.0 * (t * 0.05).sin(),
                ]
            })
            .collect();
        let cats = (0..400).map(|i| i % 3).collect();
        (pts, cats)
    }

    #[test]
    fn side_views_draw() {
        let dir = TempDir::new();
        let p = dir.path().join("views.png");
        let (pts, cats) = cracks();
        let v = SideViews::new(
            "cracks at peak",
            &pts,
            &cats,
            vec![
                Category::new(0, "inter-grain", Rgb::BLACK),
                Category::new(1, "intra-grain", Rgb::RED),
            ],
        )
        .outline(CylinderOutline {
            centre: [0.0, 0.0],
            radius: 25.0,
            z_min: 0.0,
            z_max: 100.0,
        });
        side_views(&p, &v).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        assert!(non_white_pixels(&p) > 5_000);
        let pe = dir.path().join("views_empty.png");
        side_views(&pe, &SideViews::new("", &[], &[], vec![])).unwrap();
        assert_eq!(png_dims(&pe), (1200, 800));
        let e = side_views(&p, &SideViews::new("", &pts, &[], vec![])).unwrap_err();
        assert!(matches!(e, IoError::InvalidInput { .. }));
    }

    #[test]
    fn particle_section_draws() {
        let dir = TempDir::new();
        let p = dir.path().join("section.png");
        let mut centres = Vec::new();
        let mut radii = Vec::new();
        let mut cats = Vec::new();
        for i in 0..25 {
            for j in 0..50 {
                centres.push([-24.0 + i as f64 * 2.0, 1.0 + j as f64 * 2.0]);
                radii.push(0.8 + 0.2 * ((i * 7 + j * 3) % 5) as f64 / 4.0);
                cats.push((i + j) % 5);
            }
        }
        radii[0] = f64::NAN;
        let palette = vec![
            Category::new(0, "quartz", Rgb::RED),
            Category::new(1, "feldspar", Rgb::PURPLE),
            Category::new(2, "clay", Rgb::YELLOW),
            Category::new(3, "other", Rgb::BLACK),
        ];
        let sec = ParticleSection::new("section y = 0", &centres, &radii, &cats, palette);
        particle_section(&p, &sec).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        assert!(non_white_pixels(&p) > 50_000);
        let pe = dir.path().join("section_empty.png");
        particle_section(&pe, &ParticleSection::new("", &[], &[], &[], vec![])).unwrap();
        assert_eq!(png_dims(&pe), (1200, 800));
        let bad = ParticleSection::new("", &centres, &radii[..3], &cats, vec![]);
        assert!(matches!(
            particle_section(&p, &bad),
            Err(IoError::InvalidInput { .. })
        ));
    }

    #[test]
    fn huge_section_coordinates() {
        let dir = TempDir::new();
        let p = dir.path().join("s.png");
        let pts = [[1e308, 0.0, 0.0], [-1e308, 0.0, 1.0]];
        let v = SideViews::new("", &pts, &[0, 0], vec![]);
        let e = side_views(&p, &v).unwrap_err();
        assert!(e.to_string().contains("cannot be plotted"), "{e}");
    }
}
