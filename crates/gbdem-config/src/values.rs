//! Single values of a material file read into their types, for validation and resolution
//! alike: a plot colour, and the vessel of a specimen table.

use gbdem_output::plot::Rgb;
use gbdem_specimen::Vessel;

use super::error::Issue;
use super::schema::{Shape, VesselSpec};

/// A plot colour from a name or `#rrggbb`.
pub fn parse_color(s: &str) -> Option<Rgb> {
    let s = s.trim();
    if let Some(hex) = s.strip_prefix('#') {
        if hex.len() != 6 || !hex.is_ascii() {
            return None;
        }
        let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
        return Some(Rgb(byte(0)?, byte(2)?, byte(4)?));
    }
    Some(match s.to_ascii_lowercase().as_str() {
        "red" => Rgb::RED,
        "purple" => Rgb::PURPLE,
        "yellow" => Rgb::YELLOW,
        "black" => Rgb::BLACK,
        "blue" => Rgb::BLUE,
        "orange" => Rgb::ORANGE,
        "green" => Rgb::GREEN,
        "brown" => Rgb::BROWN,
        "grey" | "gray" => Rgb::GREY,
        "pink" => Rgb(227, 119, 194),
        "olive" => Rgb(188, 189, 34),
        "cyan" => Rgb(23, 190, 207),
        "white" => Rgb(255, 255, 255),
        _ => return None,
    })
}

/// The vessel of a specimen table (`prefix` is its key path, e.g. `specimen.quick`): the
/// dimension keys of the shape must be present and finite > 0, the others absent.
pub(crate) fn vessel_from_spec(prefix: &str, s: &VesselSpec) -> Result<Vessel, Issue> {
    let all = [
        ("diameter_mm", s.diameter_mm),
        ("height_mm", s.height_mm),
        ("width_mm", s.width_mm),
        ("depth_mm", s.depth_mm),
        ("thickness_mm", s.thickness_mm),
    ];
    let needed: &[&str] = match s.shape {
        Shape::Cylinder => &["diameter_mm", "height_mm"],
        Shape::Prism => &["width_mm", "depth_mm", "height_mm"],
        Shape::Disc => &["diameter_mm", "thickness_mm"],
    };
    let mut values = Vec::new();
    for (k, v) in all {
        let key = format!("{prefix}.{k}");
        let wanted = needed.contains(&k);
        match (wanted, v) {
            (true, None) => {
                return Err(Issue::new(
                    key,
                    format!(
                        "missing: shape \"{}\" needs {}",
                        s.shape.as_str(),
                        needed.join(", ")
                    ),
                ));
            }
            (false, Some(_)) => {
                return Err(Issue::new(
                    key,
                    format!(
                        "not a dimension of shape \"{}\" (it takes {})",
                        s.shape.as_str(),
                        needed.join(", ")
                    ),
                ));
            }
            (true, Some(v)) => {
                if !(v.value().is_finite() && v.value() > 0.0) {
                    return Err(Issue::new(key, format!("expected a number > 0, got {v}")));
                }
                values.push((k, v.m()));
            }
            (false, None) => {}
        }
    }
    let get = |k: &str| {
        values
            .iter()
            .find(|(n, _)| *n == k)
            .map_or(0.0, |(_, v)| *v)
    };
    Ok(match s.shape {
        Shape::Cylinder => Vessel::Cylinder {
            diameter: get("diameter_mm"),
            height: get("height_mm"),
        },
        Shape::Prism => Vessel::Prism {
            width: get("width_mm"),
            depth: get("depth_mm"),
            height: get("height_mm"),
        },
        Shape::Disc => Vessel::Disc {
            diameter: get("diameter_mm"),
            thickness: get("thickness_mm"),
        },
    })
}
