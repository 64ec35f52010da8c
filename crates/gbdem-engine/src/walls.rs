//! Walls: rigid boundaries with prescribed motion that touch balls through the linear model.
//!
//! Three shapes: an infinite one-sided plane, a finite two-sided rectangle, and an
//! inward-facing cylinder with its axis along z whose radius can be driven (the lateral vessel
//! wall and the triaxial confinement). Every wall has its own contact material slot
//! (frictionless by default) and reports, after every force pass, the total force the balls
//! exert on it, the sum of its contact normal forces, its contact count and the sum of its
//! contact normal stiffnesses (the input of a stiffness-based servo gain).

use serde::{Deserialize, Serialize};

use crate::materials::LinearMaterial;
use crate::math::Vec3;

/// Geometry of a wall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum WallShape {
    /// Infinite plane through `point` (m) with unit `normal` pointing into the ball side. Balls
    /// are pushed along `normal`; one-sided.
    Plane {
        /// A point of the plane (m).
        point: Vec3,
        /// Unit normal towards the balls.
        normal: Vec3,
    },
    /// Finite rectangle (two-sided): centre (m), unit normal, unit in-plane axis `u` (⊥ normal),
    /// half-sizes along `u` and along `normal × u` (m).
    Rectangle {
        /// Centre (m).
        center: Vec3,
        /// Unit normal.
        normal: Vec3,
        /// Unit in-plane axis.
        u: Vec3,
        /// Half-size along `u` (m).
        half_u: f64,
        /// Half-size along `normal × u` (m).
        half_v: f64,
    },
    /// Inward-facing cylinder with its axis parallel to z through `axis` (only x, y are used),
    /// radius `radius` (m), spanning z in [`z_min`, `z_max`] (m). Balls inside are pushed
    /// towards the axis.
    Cylinder {
        /// A point on the axis (m); its z is ignored.
        axis: Vec3,
        /// Radius (m).
        radius: f64,
        /// Lower end (m).
        z_min: f64,
        /// Upper end (m).
        z_max: f64,
    },
}

/// Contact geometry between a ball and a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallTouch {
    /// Unit normal from the wall's closest point to the ball centre.
    pub normal: Vec3,
    /// Gap = distance − R (m); negative means overlap.
    pub gap: f64,
}

/// A wall with prescribed motion and per-step force output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Name for outputs (e.g. "top", "bottom", "lateral").
    pub name: String,
    /// Geometry.
    pub shape: WallShape,
    /// Translational velocity (m/s).
    pub velocity: Vec3,
    /// Rate of change of the radius (m/s) for a cylinder; ignored for other shapes.
    pub radial_velocity: f64,
    /// Contact material of ball–wall contacts (L = R in the stiffness rule).
    pub material: LinearMaterial,
    /// Whether the wall takes part in contacts (a removed wall is disabled, not deleted).
    pub enabled: bool,
    /// Force exerted by the balls on the wall in the last force pass (N).
    pub force: Vec3,
    /// Sum of the contact normal forces in the last force pass (N, ≥ 0).
    pub normal_force_sum: f64,
    /// Number of touching contacts in the last force pass.
    pub contact_count: u32,
    /// Sum of the normal stiffnesses of the touching contacts (N/m).
    pub stiffness_sum: f64,
    /// Total translation since creation (m).
    pub displacement: Vec3,
    /// Movement since the last neighbour-list rebuild (m): translation plus radius change.
    pub(crate) moved_since_rebuild: f64,
}

impl Wall {
    /// A wall at rest with the given shape and material.
    pub fn new(name: impl Into<String>, shape: WallShape, material: LinearMaterial) -> Self {
        Self {
            name: name.into(),
            shape,
            velocity: Vec3::ZERO,
            radial_velocity: 0.0,
            material,
            enabled: true,
            force: Vec3::ZERO,
            normal_force_sum: 0.0,
            contact_count: 0,
            stiffness_sum: 0.0,
            displacement: Vec3::ZERO,
            moved_since_rebuild: 0.0,
        }
    }

    /// The ball–wall contact geometry for a ball at `x` with radius `r`, or `None` when the ball
    /// is outside the wall's reach (beyond a finite rectangle or cylinder end, or behind a
    /// plane by more than its radius).
    #[inline]
    pub fn touch(&self, x: Vec3, r: f64) -> Option<WallTouch> {
        match self.shape {
            WallShape::Plane { point, normal } => {
                let s = (x - point).dot(normal);
                if s < -r {
                    return None;
                }
                Some(WallTouch { normal, gap: s - r })
            }
            WallShape::Rectangle {
                center,
                normal,
                u,
                half_u,
                half_v,
            } => {
                let v = normal.cross(u);
                let d = x - center;
                let cu = d.dot(u).clamp(-half_u, half_u);
                let cv = d.dot(v).clamp(-half_v, half_v);
                let closest = center + u * cu + v * cv;
                let delta = x - closest;
                let dist = delta.length();
                if dist == 0.0 {
                    return Some(WallTouch { normal, gap: -r });
                }
                Some(WallTouch {
                    normal: delta / dist,
                    gap: dist - r,
                })
            }
            WallShape::Cylinder {
                axis,
                radius,
                z_min,
                z_max,
            } => {
                if x.z < z_min || x.z > z_max {
                    return None;
                }
                let radial = Vec3::new(x.x - axis.x, x.y - axis.y, 0.0);
                let rho = radial.length();
                if rho == 0.0 {
                    return None;
                }
                let outward = radial / rho;
                Some(WallTouch {
                    normal: -outward,
                    gap: radius - rho - r,
                })
            }
        }
    }

    /// Velocity of the wall surface (m/s) at a point whose contact normal is `normal`.
    #[inline]
    pub fn surface_velocity(&self, normal: Vec3) -> Vec3 {
        match self.shape {
            WallShape::Cylinder { .. } => self.velocity - normal * self.radial_velocity,
            _ => self.velocity,
        }
    }

    /// Advance the wall by one time step `dt` (s).
    pub(crate) fn advance(&mut self, dt: f64) {
        let dx = self.velocity * dt;
        self.displacement += dx;
        let mut moved = dx.length();
        match &mut self.shape {
            WallShape::Plane { point, .. } => *point += dx,
            WallShape::Rectangle { center, .. } => *center += dx,
            WallShape::Cylinder {
                axis,
                radius,
                z_min,
                z_max,
            } => {
                *axis += dx;
                *z_min += dx.z;
                *z_max += dx.z;
                let dr = self.radial_velocity * dt;
                *radius += dr;
                moved += dr.abs();
            }
        }
        self.moved_since_rebuild += moved;
    }

    /// Cylinder radius (m), or `None` for other shapes.
    pub fn radius(&self) -> Option<f64> {
        match self.shape {
            WallShape::Cylinder { radius, .. } => Some(radius),
            _ => None,
        }
    }

    /// A point on the wall: the plane point, the rectangle centre or the axis point (m).
    pub fn reference_point(&self) -> Vec3 {
        match self.shape {
            WallShape::Plane { point, .. } => point,
            WallShape::Rectangle { center, .. } => center,
            WallShape::Cylinder { axis, .. } => axis,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat() -> LinearMaterial {
        LinearMaterial::new(1e9, 1.0, 0.0)
    }

    #[test]
    fn plane_gap_and_normal() {
        let w = Wall::new(
            "floor",
            WallShape::Plane {
                point: Vec3::ZERO,
                normal: Vec3::Z,
            },
            mat(),
        );
        let t = w.touch(Vec3::new(3.0, -2.0, 0.9), 1.0).unwrap();
        assert_eq!(t.normal, Vec3::Z);
        assert!((t.gap + 0.1).abs() < 1e-15);
    }

    #[test]
    fn cylinder_is_inward_facing() {
        let w = Wall::new(
            "lateral",
            WallShape::Cylinder {
                axis: Vec3::ZERO,
                radius: 10.0,
                z_min: -5.0,
                z_max: 5.0,
            },
            mat(),
        );
        let t = w.touch(Vec3::new(0.0, 9.5, 0.0), 1.0).unwrap();
        assert!((t.normal - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-15);
        assert!((t.gap + 0.5).abs() < 1e-15);
        assert!(w.touch(Vec3::new(0.0, 0.0, 6.0), 1.0).is_none());
    }

    #[test]
    fn rectangle_edge_contact_uses_closest_point() {
        let w = Wall::new(
            "plate",
            WallShape::Rectangle {
                center: Vec3::ZERO,
                normal: Vec3::Z,
                u: Vec3::X,
                half_u: 1.0,
                half_v: 1.0,
            },
            mat(),
        );
        let t = w.touch(Vec3::new(2.0, 0.0, 1.0), 1.0).unwrap();
        let s = 0.5f64.sqrt();
        assert!((t.normal - Vec3::new(s, 0.0, s)).length() < 1e-15);
        assert!((t.gap - (2.0f64.sqrt() - 1.0)).abs() < 1e-15);
    }
}
