//! Vessels: the rigid containers in which a specimen is generated (SI lengths inside; the
//! material file gives them in mm).
//!
//! * Cylinder: axis along z, centred on the origin in x–y, from z = 0 to z = height.
//! * Prism: x in [0, width], y in [0, depth], z in [0, height].
//! * Disc (Brazilian): generated as a short cylinder (axis z, height = thickness); the
//!   Brazilian test turns it so that its axis lies along y and loads it along z.

use gbdem_engine::{Aabb, LinearMaterial, Vec3, Wall, WallShape};
use serde::{Deserialize, Serialize};

/// Names of the vessel walls, in wall-index order (see [`Vessel::walls`]).
pub mod wall_names {
    /// Bottom platen (z = 0), normal +z.
    pub const BOTTOM: &str = "bottom";
    /// Top platen (z = height), normal −z.
    pub const TOP: &str = "top";
    /// Lateral cylinder wall.
    pub const LATERAL: &str = "lateral";
}

/// Shape and size of a vessel (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Vessel {
    /// Cylinder with its axis along z.
    Cylinder {
        /// Diameter (m).
        diameter: f64,
        /// Height (m).
        height: f64,
    },
    /// Rectangular prism.
    Prism {
        /// Size along x (m).
        width: f64,
        /// Size along y (m).
        depth: f64,
        /// Size along z (m).
        height: f64,
    },
    /// Brazilian disc, generated with its axis along z.
    Disc {
        /// Diameter (m).
        diameter: f64,
        /// Thickness (m).
        thickness: f64,
    },
}

impl Vessel {
    /// The shape's name as the material file spells it: "cylinder", "prism" or "disc".
    pub fn shape_name(&self) -> &'static str {
        match self {
            Vessel::Cylinder { .. } => "cylinder",
            Vessel::Prism { .. } => "prism",
            Vessel::Disc { .. } => "disc",
        }
    }

    /// Interior volume (m³).
    pub fn volume(&self) -> f64 {
        match *self {
            Vessel::Cylinder { diameter, height } => {
                0.25 * std::f64::consts::PI * diameter * diameter * height
            }
            Vessel::Prism {
                width,
                depth,
                height,
            } => width * depth * height,
            Vessel::Disc {
                diameter,
                thickness,
            } => 0.25 * std::f64::consts::PI * diameter * diameter * thickness,
        }
    }

    /// Height along z of the generation vessel (m).
    pub fn height(&self) -> f64 {
        match *self {
            Vessel::Cylinder { height, .. } | Vessel::Prism { height, .. } => height,
            Vessel::Disc { thickness, .. } => thickness,
        }
    }

    /// Whether the lateral boundary is a cylinder.
    pub fn is_round(&self) -> bool {
        !matches!(self, Vessel::Prism { .. })
    }

    /// Radius of a round vessel (m).
    pub fn radius(&self) -> Option<f64> {
        match *self {
            Vessel::Cylinder { diameter, .. } | Vessel::Disc { diameter, .. } => {
                Some(0.5 * diameter)
            }
            Vessel::Prism { .. } => None,
        }
    }

    /// Bounding box of the interior (m).
    pub fn bounds(&self) -> Aabb {
        match *self {
            Vessel::Prism {
                width,
                depth,
                height,
            } => Aabb::new(Vec3::ZERO, Vec3::new(width, depth, height)),
            _ => {
                let r = self.radius().unwrap();
                Aabb::new(Vec3::new(-r, -r, 0.0), Vec3::new(r, r, self.height()))
            }
        }
    }

    /// Smallest interior dimension (m).
    pub fn min_dimension(&self) -> f64 {
        match *self {
            Vessel::Cylinder { diameter, height } => diameter.min(height),
            Vessel::Prism {
                width,
                depth,
                height,
            } => width.min(depth).min(height),
            Vessel::Disc {
                diameter,
                thickness,
            } => diameter.min(thickness),
        }
    }

    /// Whether a sphere of radius `r` centred at `x` lies inside the vessel.
    pub fn contains_sphere(&self, x: Vec3, r: f64) -> bool {
        let h = self.height();
        if x.z < r || x.z > h - r {
            return false;
        }
        match *self {
            Vessel::Prism { width, depth, .. } => {
                x.x >= r && x.x <= width - r && x.y >= r && x.y <= depth - r
            }
            _ => {
                let rv = self.radius().unwrap();
                (x.x * x.x + x.y * x.y).sqrt() <= rv - r
            }
        }
    }

    /// The vessel's walls: bottom and top platens first, then the lateral cylinder (round
    /// vessels) or the four side planes x−, x+, y−, y+ (prism). All use `material`.
    pub fn walls(&self, material: LinearMaterial) -> Vec<Wall> {
        let h = self.height();
        let mut walls = vec![
            Wall::new(
                wall_names::BOTTOM,
                WallShape::Plane {
                    point: Vec3::ZERO,
                    normal: Vec3::Z,
                },
                material,
            ),
            Wall::new(
                wall_names::TOP,
                WallShape::Plane {
                    point: Vec3::new(0.0, 0.0, h),
                    normal: -Vec3::Z,
                },
                material,
            ),
        ];
        match *self {
            Vessel::Prism { width, depth, .. } => {
                walls.push(Wall::new(
                    "x-",
                    WallShape::Plane {
                        point: Vec3::ZERO,
                        normal: Vec3::X,
                    },
                    material,
                ));
                walls.push(Wall::new(
                    "x+",
                    WallShape::Plane {
                        point: Vec3::new(width, 0.0, 0.0),
                        normal: -Vec3::X,
                    },
                    material,
                ));
                walls.push(Wall::new(
                    "y-",
                    WallShape::Plane {
                        point: Vec3::ZERO,
                        normal: Vec3::Y,
                    },
                    material,
                ));
                walls.push(Wall::new(
                    "y+",
                    WallShape::Plane {
                        point: Vec3::new(0.0, depth, 0.0),
                        normal: -Vec3::Y,
                    },
                    material,
                ));
            }
            _ => {
                let r = self.radius().unwrap();
                walls.push(Wall::new(
                    wall_names::LATERAL,
                    WallShape::Cylinder {
                        axis: Vec3::ZERO,
                        radius: r,
                        z_min: -h,
                        z_max: 2.0 * h,
                    },
                    material,
                ));
            }
        }
        walls
    }

    /// Loaded area (m²) of each wall of [`Vessel::walls`] given the current wall positions:
    /// platens carry the cross-section, side walls the current side area.
    pub fn wall_areas(&self, walls: &[Wall]) -> Vec<f64> {
        let z_bottom = walls[0].reference_point().z;
        let z_top = walls[1].reference_point().z;
        let h = z_top - z_bottom;
        match *self {
            Vessel::Prism { .. } => {
                let w = walls[3].reference_point().x - walls[2].reference_point().x;
                let d = walls[5].reference_point().y - walls[4].reference_point().y;
                vec![w * d, w * d, d * h, d * h, w * h, w * h]
            }
            _ => {
                let r = walls[2].radius().unwrap();
                let a = std::f64::consts::PI * r * r;
                vec![a, a, 2.0 * std::f64::consts::PI * r * h]
            }
        }
    }

    /// Current interior volume given the wall positions (m³).
    pub fn current_volume(&self, walls: &[Wall]) -> f64 {
        let areas = self.wall_areas(walls);
        let h = walls[1].reference_point().z - walls[0].reference_point().z;
        areas[0] * h
    }
}

/// The loading platens of the Brazilian test.
///
/// Not part of `gbdem_lab::LoadingParams` (and so not of checkpoints): the choice only shapes the walls
/// that `gbdem_lab::LabRun::with_jaws` makes, and the run reads it back from their shape.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum BrazilianJaws {
    /// Two flat platens normal to the loading axis (PFC's usual set-up; default).
    #[default]
    Flat,
    /// Two curved jaws (ISRM suggested method): concave cylinders of radius `radius_ratio` ×
    /// the disc radius, coaxial with the disc's thickness direction, each touching the disc at
    /// one end of the loaded diameter. ISRM uses 1.5, which spreads the load over an arc of
    /// about 10° at failure.
    Curved {
        /// Jaw radius over disc radius, > 1.
        radius_ratio: f64,
    },
}
