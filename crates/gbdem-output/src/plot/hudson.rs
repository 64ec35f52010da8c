//! The Hudson et al. (1989) source-type diagram in its skewed-diamond u–v form.
//!
//! The outline has vertices (0, 1), (4/3, 1/3), (0, −1), (−4/3, −1/3); the u axis runs from
//! (−1, 0) to (1, 0) and the v axis from (0, −1) to (0, 1). The caller computes u and v from
//! the moment tensors and supplies the labelled reference sources (explosion, ±CLVD, ±crack,
//! DC, ...) in the same convention, so this module makes no sign-convention choice.

use std::collections::BTreeSet;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    Bounds, Category, LEGEND_PX, Layout, LegendPosition, NOTE_PX, Rgb, draw_legend, equal_aspect,
    font, render, titled,
};
use crate::IoError;

/// A labelled reference source type at (u, v), e.g. `("+Crack", u, v)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SourcePoint {
    /// Label drawn next to the point.
    pub name: String,
    /// Hudson u coordinate (dimensionless).
    pub u: f64,
    /// Hudson v coordinate (dimensionless).
    pub v: f64,
}

impl SourcePoint {
    /// A reference point.
    pub fn new(name: impl Into<String>, u: f64, v: f64) -> Self {
        SourcePoint {
            name: name.into(),
            u,
            v,
        }
    }
}

/// Input of [`hudson_plot`].
#[derive(Debug, Clone, PartialEq)]
pub struct HudsonPlot<'a> {
    /// Figure title (empty for none).
    pub title: String,
    /// Labelled reference source types.
    pub reference_points: Vec<SourcePoint>,
    /// Event (u, v) coordinates (dimensionless).
    pub events: &'a [[f64; 2]],
    /// Optional group code per event (e.g. tensile / shear / mixed), for colouring.
    pub groups: Option<&'a [i32]>,
    /// Legend name and colour per group code; unlisted codes get a palette colour and the name
    /// "group N".
    pub group_styles: Vec<Category>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Image size in px (width, height).
    pub size: (u32, u32),
}

impl<'a> HudsonPlot<'a> {
    /// A Hudson plot of `events` (u, v) without groups or reference points.
    pub fn new(title: impl Into<String>, events: &'a [[f64; 2]]) -> Self {
        HudsonPlot {
            title: title.into(),
            reference_points: Vec::new(),
            events,
            groups: None,
            group_styles: Vec::new(),
            legend: LegendPosition::UpperLeft,
            size: super::DEFAULT_SIZE,
        }
    }

    /// Adds a labelled reference point.
    pub fn reference(mut self, name: impl Into<String>, u: f64, v: f64) -> Self {
        self.reference_points.push(SourcePoint::new(name, u, v));
        self
    }

    /// Colours events by `groups` (one code per event) with the given legend entries.
    pub fn groups(mut self, groups: &'a [i32], styles: Vec<Category>) -> Self {
        self.groups = Some(groups);
        self.group_styles = styles;
        self
    }
}

/// The diamond's vertices, in drawing order.
const DIAMOND: [(f64, f64); 4] = [
    (0.0, 1.0),
    (4.0 / 3.0, 1.0 / 3.0),
    (0.0, -1.0),
    (-4.0 / 3.0, -1.0 / 3.0),
];

/// Draws the Hudson plot to a PNG at `path`.
pub fn hudson_plot(path: impl AsRef<Path>, plot: &HudsonPlot<'_>) -> Result<(), IoError> {
    let path = path.as_ref();
    if let Some(g) = plot.groups
        && g.len() != plot.events.len()
    {
        return Err(IoError::invalid(
            path,
            format!("{} events but {} group codes", plot.events.len(), g.len()),
        ));
    }
    let clip = |v: f64| v.clamp(-2.0, 2.0);
    let (mut bu, mut bv) = (Bounds::new(), Bounds::new());
    for (u, v) in DIAMOND {
        bu.add(u);
        bv.add(v);
    }
    for p in &plot.reference_points {
        bu.add(clip(p.u));
        bv.add(clip(p.v));
    }
    for e in plot.events {
        bu.add(clip(e[0]));
        bv.add(clip(e[1]));
    }
    let ur = bu.padded(0.12);
    let vr = bv.padded(0.12);
    // Values are clipped to ±2 above, so these ranges are always plottable.

    // Groups in first-seen-sorted order with their styles.
    let codes: BTreeSet<i32> = plot
        .groups
        .map(|g| g.iter().copied().collect())
        .unwrap_or_default();
    let styles: Vec<Category> = if plot.groups.is_none() {
        vec![Category::new(0, "", Rgb::BLUE)]
    } else {
        codes
            .iter()
            .enumerate()
            .map(|(k, &id)| {
                plot.group_styles
                    .iter()
                    .find(|c| c.id == id)
                    .cloned()
                    .unwrap_or_else(|| Category::new(id, format!("group {id}"), Rgb::palette(k)))
            })
            .collect()
    };

    render(path, plot.size, |root| {
        let area = titled(root, &plot.title)?;
        let layout = Layout::BARE;
        let (ur, vr) = equal_aspect(ur, vr, layout.plot_dims(&area)?);
        let mut c = layout.build(&area, ur, vr)?;

        // Axes inside the diamond, then the outline.
        let grey = RGBColor(150, 150, 150).stroke_width(1);
        c.draw_series(std::iter::once(PathElement::new(
            vec![(-1.0, 0.0), (1.0, 0.0)],
            grey,
        )))?;
        c.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, -1.0), (0.0, 1.0)],
            grey,
        )))?;
        let mut outline: Vec<(f64, f64)> = DIAMOND.to_vec();
        outline.push(DIAMOND[0]);
        c.draw_series(std::iter::once(PathElement::new(
            outline,
            BLACK.stroke_width(2),
        )))?;
        let axis_font = font(super::LABEL_PX).color(&RGBColor(90, 90, 90));
        c.draw_series(std::iter::once(
            EmptyElement::at((1.0, 0.0))
                + Text::new(
                    "u",
                    (8, -4),
                    axis_font.pos(Pos::new(HPos::Left, VPos::Bottom)),
                ),
        ))?;
        c.draw_series(std::iter::once(
            EmptyElement::at((0.0, -1.0))
                + Text::new("v", (8, 4), axis_font.pos(Pos::new(HPos::Left, VPos::Top))),
        ))?;

        // Events, one draw call per group so each gets a legend entry.
        for style in &styles {
            let col = style.color.to_plotters();
            let fill = col.mix(0.75).filled();
            let pts = plot.events.iter().enumerate().filter(|(i, e)| {
                e[0].is_finite()
                    && e[1].is_finite()
                    && plot.groups.is_none_or(|g| g[*i] == style.id)
            });
            let anno = c.draw_series(pts.map(|(_, e)| Circle::new((e[0], e[1]), 3, fill)))?;
            if !style.name.is_empty() {
                anno.label(style.name.clone())
                    .legend(move |(x, y)| Circle::new((x + 12, y), 4, col.filled()));
            }
        }

        // Reference points with labels pushed away from the origin.
        for p in plot
            .reference_points
            .iter()
            .filter(|p| p.u.is_finite() && p.v.is_finite())
        {
            let (h, dx) = if p.u >= 0.0 {
                (HPos::Left, 9)
            } else {
                (HPos::Right, -9)
            };
            let (v, dy) = if p.v >= 0.0 {
                (VPos::Bottom, -5)
            } else {
                (VPos::Top, 5)
            };
            let label = font(NOTE_PX).pos(Pos::new(h, v));
            c.draw_series(std::iter::once(
                EmptyElement::at((p.u, p.v))
                    + Rectangle::new([(-4, -4), (4, 4)], BLACK.filled())
                    + Text::new(p.name.clone(), (dx, dy), label),
            ))?;
        }

        let n = plot.events.len();
        let note = font(LEGEND_PX).pos(Pos::new(HPos::Right, VPos::Bottom));
        c.draw_series(std::iter::once(
            EmptyElement::at((ur.1, vr.0)) + Text::new(format!("n = {n} events"), (-10, -10), note),
        ))?;
        let any = styles.iter().any(|s| !s.name.is_empty());
        draw_legend(&mut c, plot.legend, any)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_support::{non_white_pixels, png_dims};
    use crate::testutil::TempDir;

    #[test]
    fn hudson_with_groups_and_references() {
        let dir = TempDir::new();
        let p = dir.path().join("hudson.png");
        let events: Vec<[f64; 2]> = (0..300)
            .map(|i| {
                let t = i as f64 * 0.37;
                [0.9 * t.sin() * (t * 0.1).cos(), 0.8 * (t * 1.3).cos() * 0.9]
            })
            .collect();
        let groups: Vec<i32> = (0..300).map(|i| i % 3).collect();
        let plot = HudsonPlot::new("AE source types", &events)
            .reference("ISO+", 0.0, 1.0)
            .reference("ISO−", 0.0, -1.0)
            .reference("DC", 0.0, 0.0)
            .reference("CLVD−", 1.0, 0.0)
            .reference("CLVD+", -1.0, 0.0)
            .groups(
                &groups,
                vec![
                    Category::new(0, "tensile", Rgb::RED),
                    Category::new(1, "shear", Rgb::BLUE),
                ],
            );
        hudson_plot(&p, &plot).unwrap();
        assert_eq!(png_dims(&p), (1200, 800));
        assert!(non_white_pixels(&p) > 5_000);
    }

    #[test]
    fn hudson_empty_and_bad_groups() {
        let dir = TempDir::new();
        let p = dir.path().join("h.png");
        let mut plot = HudsonPlot::new("", &[]);
        plot.size = (800, 800);
        hudson_plot(&p, &plot).unwrap();
        assert_eq!(png_dims(&p), (800, 800));
        let ev = [[0.1, 0.2], [f64::NAN, 0.0], [50.0, -50.0]];
        hudson_plot(&p, &HudsonPlot::new("", &ev)).unwrap();
        let bad = HudsonPlot::new("", &ev).groups(&[1], vec![]);
        assert!(matches!(
            hudson_plot(&p, &bad),
            Err(IoError::InvalidInput { .. })
        ));
    }
}
