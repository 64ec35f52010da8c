//! Small worlds for the tests.

use gbdem_engine::math::Tilt;
use gbdem_engine::models::Kinematics;
use gbdem_engine::models::parallel_bond::BondParams;
use gbdem_engine::{
    Aabb, LinearMaterial, MaterialTable, ParticleSet, StepParams, TimeStepMode, Vec3, Wall,
    WallShape, World,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The physics.md §14.1 two-particle numbers.
pub const R: f64 = 0.72e-3;
/// Contact modulus E* (Pa).
pub const EMOD: f64 = 1.1e9;
/// Stiffness ratio κ*.
pub const KRATIO: f64 = 3.0;
/// Density (kg/m³).
pub const RHO: f64 = 2850.0;

/// §14.1 bond tensile strength σ̄c (Pa).
pub const PB_TEN: f64 = 7e6;
/// §14.1 bond cohesion c̄ (Pa).
pub const PB_COH: f64 = 5e6;
/// §14.1 bond friction angle φ̄ (degrees).
pub const PB_FA_DEG: f64 = 15.0;

/// The §14.1 parallel bond between two balls of radius [`R`]: Ē* = [`EMOD`], κ̄* = [`KRATIO`],
/// λ̄ = β̄ = 1, σ̄c = 7 MPa, c̄ = 5 MPa, φ̄ = 15°.
pub fn seed_bond() -> BondParams {
    BondParams::from_deformability(EMOD, KRATIO, 1.0, R, R, PB_TEN, PB_COH, PB_FA_DEG, 1.0)
}

/// Contact kinematics of one step built by hand: normal `n` now, `n_old` before the step (the
/// tilt is the exact rotation between them), frame twist about n (rad), gap (m), contact-point
/// displacement increment `du` (m) and relative rotation increment `dtheta` (rad).
pub fn kinematics(
    n: Vec3,
    n_old: Vec3,
    twist: f64,
    gap: f64,
    du: Vec3,
    dtheta: Vec3,
) -> Kinematics {
    Kinematics {
        n,
        tilt: Tilt::between(n_old, n),
        gap,
        du,
        du_joint: du,
        dtheta,
        twist,
    }
}

/// |a − b|/|b|.
pub fn rel_err(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Assert `actual` equals `expected` to `tol` relative, naming the quantity.
#[track_caller]
pub fn assert_rel(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        rel_err(actual, expected) <= tol,
        "{what}: {actual:e} vs expected {expected:e} (relative error {:e} > {tol:e})",
        rel_err(actual, expected)
    );
}

/// Assert two vectors agree to `tol` relative to the length of `expected`.
#[track_caller]
pub fn assert_vec_rel(actual: Vec3, expected: Vec3, tol: f64, what: &str) {
    let err = (actual - expected).length() / expected.length();
    assert!(
        err <= tol,
        "{what}: {actual:?} vs expected {expected:?} (relative error {err:e} > {tol:e})"
    );
}

/// Two balls of radius [`R`] on the x axis, centres `2R + gap` apart, symmetric about the origin.
pub fn two_balls(gap: f64, fric: f64, params: StepParams) -> World {
    let mut p = ParticleSet::new();
    let half = 0.5 * (2.0 * R + gap);
    p.push(Vec3::new(-half, 0.0, 0.0), R, RHO, 0);
    p.push(Vec3::new(half, 0.0, 0.0), R, RHO, 0);
    let mats = MaterialTable::new(vec![LinearMaterial::new(EMOD, KRATIO, fric)]);
    let domain = Aabb::new(Vec3::splat(-0.1), Vec3::splat(0.1));
    World::new(p, mats, Vec::new(), params, domain, 1)
}

/// Undamped step parameters with a fixed time step.
pub fn undamped(dt: f64) -> StepParams {
    StepParams {
        timestep: TimeStepMode::Fixed(dt),
        local_damping: 0.0,
        skin: 0.1 * R,
        ..StepParams::default()
    }
}

/// A polydisperse cubic lattice (radius ratio 2, spacing 0.9 × the largest diameter, so some
/// neighbours overlap) inside six plane walls that move inward at `wall_speed` (m/s), with
/// friction `fric`.
pub fn compressed_box(n_side: usize, wall_speed: f64, fric: f64, seed: u64) -> World {
    lattice_box(n_side, 0.9, wall_speed, fric, seed)
}

/// Like [`compressed_box`] with the lattice spacing given as a multiple of the largest
/// diameter (≥ 1 means no initial overlap).
pub fn lattice_box(
    n_side: usize,
    spacing_factor: f64,
    wall_speed: f64,
    fric: f64,
    seed: u64,
) -> World {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (rmin, rmax) = (0.48e-3, 0.96e-3);
    let spacing = 2.0 * rmax * spacing_factor;
    let mut p = ParticleSet::new();
    for ix in 0..n_side {
        for iy in 0..n_side {
            for iz in 0..n_side {
                let jitter = Vec3::new(
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.05..0.05),
                ) * rmin;
                let x = Vec3::new(ix as f64, iy as f64, iz as f64) * spacing + jitter;
                let r = rng.random_range(rmin..rmax);
                p.push(x, r, 2650.0, 0);
            }
        }
    }
    let lo = -rmax * 1.05;
    let hi = (n_side - 1) as f64 * spacing + rmax * 1.05;
    let wall_mat = LinearMaterial::new(1e9, 1.0, 0.0);
    let mut walls = Vec::new();
    for axis in 0..3 {
        let mut e = Vec3::ZERO;
        e[axis] = 1.0;
        let mut w_lo = Wall::new(
            format!("lo{axis}"),
            WallShape::Plane {
                point: e * lo,
                normal: e,
            },
            wall_mat,
        );
        w_lo.velocity = e * wall_speed;
        let mut w_hi = Wall::new(
            format!("hi{axis}"),
            WallShape::Plane {
                point: e * hi + (Vec3::ONE - e) * 0.0,
                normal: -e,
            },
            wall_mat,
        );
        w_hi.velocity = -e * wall_speed;
        walls.push(w_lo);
        walls.push(w_hi);
    }
    let mats = MaterialTable::new(vec![LinearMaterial::new(1e9, 2.0, fric)]);
    let params = StepParams {
        skin: 0.1 * rmin,
        ..StepParams::default()
    };
    let domain = Aabb::new(Vec3::splat(lo - 0.01), Vec3::splat(hi + 0.01));
    World::new(p, mats, walls, params, domain, seed)
}

/// Run `world` for `steps` steps inside a rayon pool of `threads` threads.
pub fn run_in_pool(world: &mut World, steps: u64, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| world.run(steps).unwrap());
}

/// Bitwise fingerprint of the dynamic state of a world.
pub fn fingerprint(w: &World) -> Vec<u64> {
    let p = &w.particles;
    let mut out = Vec::new();
    for i in 0..p.len() {
        for v in [p.pos[i], p.vel[i], p.angvel[i], p.force[i], p.torque[i]] {
            out.extend([v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]);
        }
    }
    for s in &w.contacts.pairs.shear {
        out.extend([s.x.to_bits(), s.y.to_bits(), s.z.to_bits()]);
    }
    let e = w.energy;
    out.extend([
        e.boundary_work.to_bits(),
        e.damping.to_bits(),
        e.slip.to_bits(),
        w.dt().to_bits(),
        w.time().to_bits(),
    ]);
    for wall in &w.walls {
        out.extend([
            wall.force.x.to_bits(),
            wall.force.y.to_bits(),
            wall.force.z.to_bits(),
        ]);
    }
    out
}
