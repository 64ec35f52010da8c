//! Small-vector math shared by the whole engine.
//!
//! Every vector in the engine is a [`Vec3`] (glam's `DVec3`, f64, SI units). This module also
//! holds the two rotations that carry stored shear-type vectors (linear shear force, bond shear
//! force, bond bending moment) onto a contact plane that has turned during a step
//! (physics.md §1.5). Both are exact rotations (no first-order drift), so a rigidly rotated
//! loaded contact keeps the magnitude of its stored vectors to round-off.

/// The engine's vector type: three f64 components, SI units.
pub type Vec3 = glam::DVec3;

/// Rotate `v` by the minimal rotation that maps the unit vector `from` onto the unit vector `to`
/// (Rodrigues' formula written without trigonometry).
///
/// With `a = from × to` and `c = from · to`, the rotation is `c v + a × v + a (a·v)/(1 + c)`.
/// When the two normals are (nearly) opposite the rotation is undefined; `v` is returned
/// unchanged, which cannot happen for a contact normal within one time step.
#[inline(always)]
pub fn rotate_between(v: Vec3, from: Vec3, to: Vec3) -> Vec3 {
    let a = from.cross(to);
    let c = from.dot(to);
    // 1/(1 + c) = 1/(2 − e) with e = 1 − c ≈ θ²/2; the series is exact to far below round-off
    // for the small turns of one step, and the division is kept for larger ones.
    let e = 1.0 - c;
    let inv = if e < 1e-3 {
        0.5 * (1.0 + e * (0.5 + e * (0.25 + e * 0.125)))
    } else if c <= -0.5 {
        return v;
    } else {
        1.0 / (1.0 + c)
    };
    v * c + a.cross(v) + a * (a.dot(v) * inv)
}

/// The rotation of a contact plane during one step: the minimal rotation taking the previous
/// unit normal onto the current one, stored as `axis = n_old × n` (length sin θ), `cos = cos θ`
/// and `1/(1 + cos θ)`, so that rotating a vector costs no division
/// (Rodrigues: `R v = cos θ v + axis × v + axis (axis·v)/(1 + cos θ)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tilt {
    /// n_old × n.
    pub axis: Vec3,
    /// n_old · n.
    pub cos: f64,
    /// 1/(1 + n_old · n).
    pub inv_one_plus_cos: f64,
}

impl Tilt {
    /// No rotation.
    pub const NONE: Tilt = Tilt {
        axis: Vec3::ZERO,
        cos: 1.0,
        inv_one_plus_cos: 0.5,
    };

    /// The tilt between two unit vectors. 1/(1 + cos θ) = 1/(2 − e) with e = 1 − cos θ is
    /// taken from its series for the small turns of one step (error below 1e-12·e, on a term
    /// that is itself of order θ²), and exactly otherwise.
    #[inline(always)]
    pub fn between(from: Vec3, to: Vec3) -> Self {
        let c = from.dot(to);
        let e = 1.0 - c;
        let inv_one_plus_cos = if e < 1e-3 {
            0.5 * (1.0 + e * (0.5 + e * (0.25 + e * 0.125)))
        } else if c > -0.5 {
            1.0 / (1.0 + c)
        } else {
            0.0
        };
        Tilt {
            axis: from.cross(to),
            cos: c,
            inv_one_plus_cos,
        }
    }

    /// Rotate `v` by the tilt.
    #[inline(always)]
    pub fn rotate(&self, v: Vec3) -> Vec3 {
        v * self.cos + self.axis.cross(v) + self.axis * (self.axis.dot(v) * self.inv_one_plus_cos)
    }
}

/// Rotate `v`, which lies in the plane normal to the unit vector `n`, about `n` by `angle`
/// radians, using the Cayley (rational) form so that the magnitude is preserved exactly.
///
/// The rotation angle is `2 atan(angle/2)`, which equals `angle` to third order; for the twist of
/// a contact during one time step (`angle` ≪ 1) the difference is far below round-off.
#[inline(always)]
pub fn twist_in_plane(v: Vec3, n: Vec3, angle: f64) -> Vec3 {
    let h = 0.5 * angle;
    let h2 = h * h;
    if h2 < 1e-17 {
        // (1 − h²)/(1 + h²) rounds to 1 − 2h² and 2h/(1 + h²) to 2h: exact at round-off
        return v * (1.0 - 2.0 * h2) + n.cross(v) * (2.0 * h);
    }
    // 1/(1 + h²) by its series for the small angles of one step (error h¹⁰), else exactly
    let inv = if h2 < 1e-4 {
        1.0 - h2 * (1.0 - h2 * (1.0 - h2 * (1.0 - h2)))
    } else {
        1.0 / (1.0 + h2)
    };
    v * ((1.0 - h2) * inv) + n.cross(v) * (2.0 * h * inv)
}

/// Remove the component of `v` along the unit vector `n` (projection onto the contact plane).
#[inline(always)]
pub fn project_to_plane(v: Vec3, n: Vec3) -> Vec3 {
    v - n * v.dot(n)
}

/// An axis-aligned box, used for the simulation domain and grid bounds (m).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Aabb {
    /// Lower corner (m).
    pub min: Vec3,
    /// Upper corner (m).
    pub max: Vec3,
}

impl Aabb {
    /// A box from its two corners.
    pub fn new(min: Vec3, max: Vec3) -> Self {
        Self { min, max }
    }

    /// Whether `p` lies inside the box (boundary included).
    #[inline]
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The box grown by `margin` on every side.
    pub fn expanded(&self, margin: f64) -> Self {
        Self::new(
            self.min - Vec3::splat(margin),
            self.max + Vec3::splat(margin),
        )
    }

    /// Edge lengths (m).
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_between_maps_normals_and_keeps_length() {
        let from = Vec3::new(1.0, 0.0, 0.0);
        let to = Vec3::new(0.6, 0.8, 0.0);
        let v = Vec3::new(0.0, 0.0, 2.0);
        let r = rotate_between(v, from, to);
        assert!((r.length() - 2.0).abs() < 1e-15);
        // the rotation axis is z, so a vector along z is unchanged
        assert!((r - v).length() < 1e-15);
        let w = Vec3::new(0.0, 3.0, 0.0);
        let rw = rotate_between(w, from, to);
        assert!((rw - Vec3::new(-2.4, 1.8, 0.0)).length() < 1e-14);
        assert!((rotate_between(from, from, to) - to).length() < 1e-15);
    }

    #[test]
    fn tilt_between_matches_rotate_between() {
        let from = Vec3::new(1.0, 0.2, -0.1).normalize();
        for turn in [1e-9, 1e-6, 1e-3, 0.3] {
            let to = (from + Vec3::new(0.1, -0.4, 0.7) * turn).normalize();
            let v = Vec3::new(0.0, 1.0, 2.0);
            let a = Tilt::between(from, to).rotate(v);
            let b = rotate_between(v, from, to);
            assert!(
                (a - b).length() < 1e-14,
                "turn {turn}: {:e}",
                (a - b).length()
            );
        }
    }

    #[test]
    fn twist_keeps_length_and_turns() {
        let n = Vec3::Z;
        let v = Vec3::new(1.0, 0.0, 0.0);
        let angle = 1e-3;
        let r = twist_in_plane(v, n, angle);
        assert!((r.length() - 1.0).abs() < 1e-15);
        let turned = r.y.atan2(r.x);
        assert!((turned - 2.0 * (angle / 2.0f64).atan()).abs() < 1e-15);
    }
}
