//! The force pass of four consecutive unbonded linear pairs at once.
//!
//! The same arithmetic as the scalar path of the pair pass (`pair_pass.rs`: pair geometry,
//! contact-frame kinematics, [`crate::models::linear::update`]) written over four lanes
//! ([`crate::lanes`]): every branch of the scalar code is computed on all lanes and the lane's
//! branch is selected, so each lane's result is bitwise the scalar result. A test in
//! `pair_pass.rs` checks this against the scalar path on random pairs, including separated,
//! frictionless and sliding ones.

use super::kinematics::PassInput;
use crate::lanes::{F4, LANES, V4};
use crate::math::Vec3;

/// What four linear pairs give.
pub(crate) struct LinearLanes {
    /// Force on particle j (N).
    pub force: V4,
    /// Torque on particle i (N·m).
    pub torque_i: V4,
    /// Torque on particle j (N·m).
    pub torque_j: V4,
    /// New stored shear force (N).
    pub shear: V4,
    /// Slip dissipation (J).
    pub slip: F4,
    /// Number of overlapping lanes.
    pub active: usize,
}

/// The rotation carrying a stored tangent vector onto the current contact plane, lane-wise
/// ([`crate::models::Kinematics::carry`]: tilt, twist, projection).
#[inline(always)]
fn carry(v: V4, n: V4, n_old: V4, twist: F4) -> V4 {
    // Tilt::between(n_old, n)
    let c = n_old.dot(n);
    let e = F4::splat(1.0) - c;
    let series = F4::splat(0.5)
        * (F4::splat(1.0) + e * (F4::splat(0.5) + e * (F4::splat(0.25) + e * F4::splat(0.125))));
    let exact = F4::splat(1.0) / (F4::splat(1.0) + c);
    let inv_one_plus_cos = e
        .lt(F4::splat(1e-3))
        .select(series, c.gt(F4::splat(-0.5)).select(exact, F4::zero()));
    let axis = n_old.cross(n);
    // Tilt::rotate
    let tilted = v * c + axis.cross(v) + axis * (axis.dot(v) * inv_one_plus_cos);
    // twist_in_plane
    let h = F4::splat(0.5) * twist;
    let h2 = h * h;
    let ncv = n.cross(tilted);
    let tiny = tilted * (F4::splat(1.0) - F4::splat(2.0) * h2) + ncv * (F4::splat(2.0) * h);
    let one = F4::splat(1.0);
    let inv_series = one - h2 * (one - h2 * (one - h2 * (one - h2)));
    let inv = h2.lt(F4::splat(1e-4)).select(inv_series, one / (one + h2));
    let general = tilted * ((one - h2) * inv) + ncv * (F4::splat(2.0) * h * inv);
    let twisted = h2.lt(F4::splat(1e-17)).select_v(tiny, general);
    // project_to_plane
    twisted - n * twisted.dot(n)
}

/// `linear::slip_dissipation`, lane-wise.
#[inline(always)]
fn slip_dissipation(old: V4, new: V4, dus: V4, ks: F4) -> F4 {
    let value = -F4::splat(0.5) * (old + new).dot(dus)
        - F4::splat(0.5) * (new.length_squared() - old.length_squared()) / ks;
    ks.le(F4::zero()).select(F4::zero(), value)
}

/// The force pass of the linear pairs `k .. k + 4` (all with model `Linear`), whose stored
/// shear forces are `shear`. `None` when no lane overlaps (every output is zero then).
///
/// Only called from the AVX2 copy of the force pass.
#[inline(always)]
pub(crate) fn linear_x4(inp: &PassInput, k: usize, shear: &[Vec3]) -> Option<LinearLanes> {
    let a: [usize; LANES] = std::array::from_fn(|l| inp.pi[k + l] as usize);
    let b: [usize; LANES] = std::array::from_fn(|l| inp.pj[k + l] as usize);
    let ra_l: [f64; LANES] = std::array::from_fn(|l| inp.radius[a[l]]);
    let rb_l: [f64; LANES] = std::array::from_fn(|l| inp.radius[b[l]]);
    let (ra, rb) = (F4::from_array(ra_l), F4::from_array(rb_l));
    let d = V4::gather(|l| inp.pos[b[l]] - inp.pos[a[l]]);
    let dist2 = d.length_squared();
    let rsum = ra + rb;
    // `!(dist2 >= rsum²)` as the scalar test reads it (a NaN lane counts as touching there too)
    let touch = dist2.ge(rsum * rsum).not();
    if !touch.any() {
        return None;
    }
    let dt = F4::splat(inp.increment_dt);
    // pair geometry
    let dist = dist2.sqrt();
    let n = d * (F4::splat(1.0) / dist);
    let gap = dist - (ra + rb);
    let la = ra + F4::splat(0.5) * gap;
    let lb = rb + F4::splat(0.5) * gap;
    let dv = V4::gather(|l| inp.vel[b[l]] - inp.vel[a[l]]);
    let wa = V4::gather(|l| inp.angvel[a[l]]);
    let wb = V4::gather(|l| inp.angvel[b[l]]);
    let du_raw = (dv - (wa * la + wb * lb).cross(n)) * dt;
    // contact-frame kinematics
    let delta = dv * dt;
    let d_old = d - delta;
    let dist_old = d_old.length_squared().sqrt();
    let n_old = d_old * (F4::splat(1.0) / dist_old);
    let dun = delta.dot(d + d_old) / (dist + dist_old);
    let du = du_raw + n * (dun - du_raw.dot(n));
    let twist = F4::splat(0.5) * (wa + wb).dot(n) * dt;
    // stiffness
    let mut kn = [0.0; LANES];
    let mut ks = [0.0; LANES];
    let mut fric = [0.0; LANES];
    for l in 0..LANES {
        let pm = inp.materials.pair(inp.material[a[l]], inp.material[b[l]]);
        let (n_, s_) = crate::materials::ball_ball_stiffness(ra_l[l], rb_l[l], pm);
        kn[l] = n_;
        ks[l] = s_;
        fric[l] = pm.fric;
    }
    let (kn, ks, fric) = (F4::from_array(kn), F4::from_array(ks), F4::from_array(fric));
    // linear::update
    let old = V4::gather(|l| shear[l]);
    let overlap = gap.lt(F4::zero());
    let normal = overlap.select(-kn * gap, F4::zero());
    let carried = old
        .is_zero()
        .select_v(V4::zero(), carry(old, n, n_old, twist));
    let dus = du - n * du.dot(n);
    let limit = fric * normal;
    let frictionless = limit.eq(F4::zero());
    let trial = carried - dus * ks;
    let mag2 = trial.length_squared();
    let sliding = mag2.gt(limit * limit);
    let clamped = trial * (limit / mag2.sqrt());
    let fs_live = frictionless.select_v(V4::zero(), sliding.select_v(clamped, trial));
    let slip_live = frictionless
        .or(sliding)
        .select(slip_dissipation(carried, fs_live, dus, ks), F4::zero());
    let fs = overlap.select_v(fs_live, V4::zero());
    let slip = overlap.select(slip_live, F4::zero());
    // totals: LinearForce::total, then the lever-arm torques
    let f = n * normal + fs;
    let w = n.cross(f);
    let tj = -(w * lb) + V4::zero();
    let ti = -(w * la) - V4::zero();
    let active = touch.and(overlap).count();
    Some(LinearLanes {
        force: touch.select_v(f, V4::zero()),
        torque_i: touch.select_v(ti, V4::zero()),
        torque_j: touch.select_v(tj, V4::zero()),
        shear: touch.select_v(fs, V4::zero()),
        slip: touch.select(slip, F4::zero()),
        active,
    })
}
