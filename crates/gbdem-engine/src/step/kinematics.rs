//! The inputs of the force pass and the kinematics of one contact over the step: the pair
//! geometry (normal, gap, lever arms, contact-point displacement) and the full
//! [`Kinematics`] that the contact models take (physics.md §1.3).

use crate::materials::MaterialTable;
use crate::math::{Tilt, Vec3};
use crate::models::Kinematics;
use crate::params::JointKinematics;

/// Read-only inputs of the force pass.
pub(crate) struct PassInput<'a> {
    pub(crate) pos: &'a [Vec3],
    pub(crate) vel: &'a [Vec3],
    pub(crate) angvel: &'a [Vec3],
    pub(crate) radius: &'a [f64],
    pub(crate) material: &'a [u16],
    pub(crate) materials: &'a MaterialTable,
    pub(crate) pi: &'a [u32],
    pub(crate) pj: &'a [u32],
    pub(crate) link: &'a [u32],
    pub(crate) row_start: &'a [u32],
    /// Δt used for the displacement increments: the step's Δt, or 0 for a force pass that
    /// follows no motion (preparation, bond installation).
    pub(crate) increment_dt: f64,
    /// Smooth-joint kinematics ([`StepParams::joint_kinematics`]).
    pub(crate) joint_kinematics: JointKinematics,
    pub(crate) step: u64,
    pub(crate) time: f64,
}

/// Geometry of the pair (a, b) now and the plain relative displacement of its contact point
/// over the step: what every contact model needs. The lever arms la, lb (m) run from each
/// centre to the contact point along the normal (the contact point is xa + la·n = xb − lb·n).
///
/// Because both lever arms are parallel to n, the spin terms reduce to one cross product:
/// v_rel = (vb − va) − (la ωa + lb ωb) × n, and the torques of a force f on the two particles
/// are −la (n × f) and −lb (n × f).
pub(crate) struct PairGeometry {
    pub(crate) n: Vec3,
    pub(crate) dist: f64,
    pub(crate) gap: f64,
    pub(crate) la: f64,
    pub(crate) lb: f64,
    /// Contact-point relative displacement increment (m), spin terms included.
    pub(crate) du_raw: Vec3,
}

#[inline(always)]
pub(crate) fn pair_geometry(
    inp: &PassInput,
    a: usize,
    b: usize,
    d: Vec3,
    dist2: f64,
) -> PairGeometry {
    let (ra, rb) = (inp.radius[a], inp.radius[b]);
    let dist = dist2.sqrt();
    let n = d * (1.0 / dist);
    let gap = dist - (ra + rb);
    let la = ra + 0.5 * gap;
    let lb = rb + 0.5 * gap;
    let dv = inp.vel[b] - inp.vel[a];
    let (wa, wb) = (inp.angvel[a], inp.angvel[b]);
    let du_raw = (dv - (wa * la + wb * lb).cross(n)) * inp.increment_dt;
    PairGeometry {
        n,
        dist,
        gap,
        la,
        lb,
        du_raw,
    }
}

/// The full kinematics of a pair whose model carries forces in the contact frame (linear,
/// parallel bond): the rotation of the normal over the step, the exact normal increment and
/// the relative rotations. The smooth joint, whose frame is fixed, needs only
/// [`PairGeometry`], so its pairs skip this.
#[inline(always)]
pub(crate) fn pair_kinematics(
    inp: &PassInput,
    a: usize,
    b: usize,
    d: Vec3,
    g: &PairGeometry,
) -> Kinematics {
    let n = g.n;
    let dt = inp.increment_dt;
    let delta = (inp.vel[b] - inp.vel[a]) * dt;
    let (wa, wb) = (inp.angvel[a], inp.angvel[b]);
    let d_old = d - delta;
    let dist_old = d_old.length();
    let n_old = d_old * (1.0 / dist_old);
    // The normal increment is the exact change of the centre distance, (d + d_old)·Δd /
    // (|d| + |d_old|), not Δu·n: projecting on the end-of-step normal would read a pair that
    // turns rigidly by θ as opening by |d|(1 − cos θ) every step.
    let dun = delta.dot(d + d_old) / (g.dist + dist_old);
    let du = g.du_raw + n * (dun - g.du_raw.dot(n));
    Kinematics {
        n,
        tilt: Tilt::between(n_old, n),
        gap: g.gap,
        du,
        du_joint: g.du_raw,
        dtheta: (wb - wa) * dt,
        twist: 0.5 * (wa + wb).dot(n) * dt,
    }
}

/// The relative displacement increment of a smooth-jointed pair (a, b) over the step (m): that
/// of the contact point (spin terms included), or of the centres with
/// [`JointKinematics::Translational`].
#[inline(always)]
pub(crate) fn joint_displacement(inp: &PassInput, a: usize, b: usize, g: &PairGeometry) -> Vec3 {
    match inp.joint_kinematics {
        JointKinematics::ContactPoint => g.du_raw,
        JointKinematics::Translational => (inp.vel[b] - inp.vel[a]) * inp.increment_dt,
    }
}
