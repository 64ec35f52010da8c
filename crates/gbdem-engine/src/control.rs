//! Wall servo control (physics.md §8.2): drive a wall so that the stress the particles exert on
//! it approaches a target.
//!
//! The wall speed is v = G (σ_target − σ_measured) towards the particles, with the
//! stiffness-based gain G = α A / (Σkₙ Δt): α is a relaxation factor (default 0.5), A the loaded
//! area and Σkₙ the sum of the wall's contact normal stiffnesses, so that one step corrects the
//! fraction α of the stress error. The speed is capped at `max_speed`. Stresses are
//! compression-positive (Pa).

use serde::{Deserialize, Serialize};

use crate::walls::WallShape;
use crate::world::World;

/// Default relaxation factor α of the servo gain.
pub const DEFAULT_SERVO_ALPHA: f64 = 0.5;

/// A stress servo on one wall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WallServo {
    /// Wall index.
    pub wall: usize,
    /// Target compressive stress (Pa).
    pub target: f64,
    /// Relaxation factor α (0 < α ≤ 1).
    pub alpha: f64,
    /// Largest wall speed (m/s).
    pub max_speed: f64,
}

impl WallServo {
    /// A servo on `wall` towards `target` (Pa) with the default α and speed cap `max_speed`.
    pub fn new(wall: usize, target: f64, max_speed: f64) -> Self {
        Self {
            wall,
            target,
            alpha: DEFAULT_SERVO_ALPHA,
            max_speed,
        }
    }

    /// Compressive stress on the wall (Pa): the sum of its contact normal forces over `area`
    /// (m²).
    pub fn measured(&self, world: &World, area: f64) -> f64 {
        world.walls[self.wall].normal_force_sum / area
    }

    /// Set the wall's velocity for the next step from the stress error; returns the measured
    /// stress (Pa). `area` is the loaded area (m²): the platen cross-section for a plane, the
    /// lateral surface 2πRh for a cylinder.
    pub fn apply(&self, world: &mut World, area: f64) -> f64 {
        let dt = world.dt();
        let wall = &world.walls[self.wall];
        let sigma = wall.normal_force_sum / area;
        let error = self.target - sigma;
        let speed = if wall.stiffness_sum > 0.0 && dt > 0.0 {
            (self.alpha * area / (wall.stiffness_sum * dt) * error)
                .clamp(-self.max_speed, self.max_speed)
        } else if error > 0.0 {
            self.max_speed
        } else {
            0.0
        };
        let wall = &mut world.walls[self.wall];
        match wall.shape {
            WallShape::Plane { normal, .. } | WallShape::Rectangle { normal, .. } => {
                wall.velocity = normal * speed;
            }
            WallShape::Cylinder { .. } => {
                wall.radial_velocity = -speed;
            }
        }
        sigma
    }
}
