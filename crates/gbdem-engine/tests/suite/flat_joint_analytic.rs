//! Analytic checks of the flat joint (src/models/flat_joint/, docs/models/flat_joint.md) on a
//! contact along x with R = 0.72 mm, E* = 1.1 GPa, κ* = 3, σc = 7 MPa, c = 5 MPa, φ = 15°,
//! μ = 0.5, for several element layouts N_r × N_α.
//!
//! Expected values come from the formulas written out here: kn = E*/(2R), ks = kn/κ*, the disc
//! area and second moment, the annular-sector centroids, and for a partly open interface the
//! exact area, first and second moments of a circular segment. The model is driven with
//! hand-built [`Kinematics`]; one test runs a two-ball [`World`].

use super::common::*;
use gbdem_engine::interactions::PairModel;
use gbdem_engine::models::Kinematics;
use gbdem_engine::models::flat_joint::{
    self, ElementBond, ElementBreak, FlatJointInit, FlatJointOutcome, FlatJointParams,
    FlatJointState,
};
use gbdem_engine::{BondKind, BondSpec, BreakMode, Vec3};
use std::f64::consts::PI;

const TEN: f64 = 7e6;
const COH: f64 = 5e6;
const FA_DEG: f64 = 15.0;
const FRIC: f64 = 0.5;
const LAYOUTS: [(u8, u8); 5] = [(1, 1), (1, 3), (2, 4), (3, 6), (2, 7)];

fn kn() -> f64 {
    EMOD / (2.0 * R)
}

fn ks() -> f64 {
    kn() / KRATIO
}

fn area() -> f64 {
    PI * R * R
}

fn inertia() -> f64 {
    PI * R.powi(4) / 4.0
}

fn params(nr: u8, nal: u8) -> FlatJointParams {
    FlatJointParams::from_deformability(EMOD, KRATIO, 1.0, R, R, nr, nal, TEN, COH, FA_DEG, FRIC)
}

/// Distance of the centroid of ring `ring`'s sectors from the centre: (2/3)(r2³ − r1³)/(r2² −
/// r1²) · sin(Δα/2)/(Δα/2).
fn centroid_distance(nr: u8, nal: u8, ring: usize) -> f64 {
    let dr = R / nr as f64;
    let (r1, r2) = (ring as f64 * dr, (ring + 1) as f64 * dr);
    let half = PI / nal as f64;
    2.0 / 3.0 * (r2.powi(3) - r1.powi(3)) / (r2 * r2 - r1 * r1) * half.sin() / half
}

/// Centroid of element `e` in space, for a joint whose reference axis is `axis` at normal x.
fn centroid(nr: u8, nal: u8, e: usize, axis: Vec3) -> Vec3 {
    let (ring, sector) = (e / nal as usize, e % nal as usize);
    let t_axis = Vec3::X.cross(axis);
    let mid = (sector as f64 + 0.5) * 2.0 * PI / nal as f64;
    (axis * mid.cos() + t_axis * mid.sin()) * centroid_distance(nr, nal, ring)
}

/// One step along the fixed normal x with contact gap `gap`, shear increment `dus` and relative
/// rotation increment `dtheta`.
fn kin(gap: f64, dus: Vec3, dtheta: Vec3) -> Kinematics {
    kinematics(Vec3::X, Vec3::X, 0.0, gap, dus, dtheta)
}

fn fresh(p: &FlatJointParams, bonded: bool) -> FlatJointState {
    let init = if bonded {
        FlatJointInit::Bonded
    } else {
        FlatJointInit::Slit
    };
    FlatJointState::install(p, Vec3::X, 0.0, Vec3::ZERO, init)
}

fn step(
    p: &FlatJointParams,
    s: &mut FlatJointState,
    k: &Kinematics,
) -> (FlatJointOutcome, Vec<ElementBreak>) {
    let mut breaks = Vec::new();
    let out = flat_joint::update(k, p, s, |b| breaks.push(b));
    (out, breaks)
}

/// Compression δ: force on ball 2 is kn A δ along +n, for every layout; no moment.
#[test]
fn normal_stiffness_is_kn_a_for_every_layout() {
    for (nr, nal) in LAYOUTS {
        let p = params(nr, nal);
        assert_rel(p.kn, kn(), 1e-12, "kn");
        assert_rel(p.ks, ks(), 1e-12, "ks");
        let mut s = fresh(&p, true);
        for delta in [2e-8, -1e-8, 5e-9] {
            let (out, breaks) = step(&p, &mut s, &kin(-delta, Vec3::ZERO, Vec3::ZERO));
            assert!(breaks.is_empty());
            assert_vec_rel(
                out.force,
                Vec3::X * (kn() * area() * delta),
                1e-12,
                "normal force",
            );
            assert!(out.moment.length() <= 1e-12 * kn() * area() * delta.abs() * R);
        }
    }
}

/// Relative rotation θ in the plane: moment on ball 2 is −kn I θ for every layout; no force.
#[test]
fn bending_stiffness_is_kn_i_for_every_layout() {
    let theta = Vec3::new(0.0, 3e-6, -2e-6);
    for (nr, nal) in LAYOUTS {
        let p = params(nr, nal);
        let mut s = fresh(&p, true);
        let (out, breaks) = step(&p, &mut s, &kin(0.0, Vec3::ZERO, theta));
        assert!(breaks.is_empty());
        assert_vec_rel(
            out.moment,
            -theta * (kn() * inertia()),
            1e-12,
            "bending moment",
        );
        assert!(out.force.length() <= 1e-9 * kn() * inertia() * theta.length() / R);
        // a second increment adds the same again (θb accumulates)
        let (out, _) = step(&p, &mut s, &kin(0.0, Vec3::ZERO, theta));
        assert_vec_rel(
            out.moment,
            -theta * (2.0 * kn() * inertia()),
            1e-12,
            "twice",
        );
    }
}

/// Relative twist Δθt about n: the element shear forces give the moment −ks Σ Ae |pe|² Δθt and
/// no net force; shear Δus gives −ks A Δus.
#[test]
fn twist_and_shear_stiffness() {
    for (nr, nal) in LAYOUTS {
        let p = params(nr, nal);
        let mut s = fresh(&p, true);
        let twist = 4e-6;
        let (out, _) = step(&p, &mut s, &kin(0.0, Vec3::ZERO, Vec3::X * twist));
        let mut polar = 0.0;
        for ring in 0..nr as usize {
            let dr = R / nr as f64;
            let ring_area = PI * (((ring + 1) as f64 * dr).powi(2) - (ring as f64 * dr).powi(2));
            polar += ring_area * centroid_distance(nr, nal, ring).powi(2);
        }
        let expected = -ks() * polar * twist;
        if nal == 1 {
            // one central element per ring: no lever arm, no twist stiffness
            assert!(out.moment.length() <= 1e-20);
        } else {
            assert_vec_rel(out.moment, Vec3::X * expected, 1e-12, "twist moment");
        }
        assert!(out.force.length() <= 1e-9 * ks() * area() * twist * R);
        let mut s = fresh(&p, true);
        let dus = Vec3::new(0.0, 1e-9, -3e-9);
        let (out, _) = step(&p, &mut s, &kin(0.0, dus, Vec3::ZERO));
        assert_vec_rel(out.force, -dus * (ks() * area()), 1e-12, "shear force");
    }
}

/// Pure opening: every element reaches σc in the same step, kn g ≥ σc; after that the open
/// interface carries nothing and the joint is spent.
#[test]
fn tension_breaks_every_element_at_once() {
    for (nr, nal) in [(1, 3), (2, 4)] {
        let p = params(nr, nal);
        let mut s = fresh(&p, true);
        let per_step = 1.37e-7;
        let expected = (TEN / (kn() * per_step)).ceil() as u64;
        let mut gap = 0.0;
        let mut broke_at = None;
        for n in 1..=expected + 5 {
            gap += per_step;
            let (out, breaks) = step(&p, &mut s, &kin(gap, Vec3::ZERO, Vec3::ZERO));
            if !breaks.is_empty() {
                assert_eq!(breaks.len(), p.elements());
                for b in &breaks {
                    assert_eq!(b.mode, BreakMode::Tensile);
                    assert_rel(b.normal_force, -kn() * gap * b.area, 1e-9, "element force");
                    let energy = 0.5 * kn() * gap * gap * b.area;
                    assert_rel(b.energy, energy, 1e-9, "released energy");
                }
                assert_eq!(out.force, Vec3::ZERO);
                broke_at = Some(n);
                break;
            }
            assert_vec_rel(out.force, Vec3::X * (-kn() * area() * gap), 1e-9, "tension");
        }
        assert_eq!(broke_at, Some(expected));
        assert!(
            s.elements
                .iter()
                .all(|e| e.bond == ElementBond::BrokenTension)
        );
        assert!(flat_joint::is_spent(&p, &s));
    }
}

/// Bending: the element whose centroid opens fastest breaks first, when kn (θb × pe)·n ≥ σc;
/// the others hold, and the broken one then carries no tension (the moment falls below
/// kn I θ).
#[test]
fn bending_breaks_the_outer_tension_element_first() {
    let (nr, nal) = (2, 4);
    let p = params(nr, nal);
    let mut s = fresh(&p, true);
    let axis = s.axis;
    let dtheta = Vec3::new(0.0, 1.1e-6, 0.4e-6);
    // σe per step of rotation, for each element
    let rate: Vec<f64> = (0..p.elements())
        .map(|e| kn() * dtheta.cross(centroid(nr, nal, e, axis)).dot(Vec3::X))
        .collect();
    let max = rate.iter().cloned().fold(f64::MIN, f64::max);
    let first = rate.iter().position(|&r| r == max).unwrap();
    let expected = (TEN / max).ceil() as u64;
    for n in 1..=expected {
        let (out, breaks) = step(&p, &mut s, &kin(0.0, Vec3::ZERO, dtheta));
        if n < expected {
            assert!(breaks.is_empty(), "step {n}: {breaks:?}");
            assert_vec_rel(
                out.moment,
                -dtheta * (n as f64 * kn() * inertia()),
                1e-9,
                "bonded bending",
            );
        } else {
            assert_eq!(breaks.len(), 1, "{breaks:?}");
            assert_eq!(breaks[0].element, first);
            assert_eq!(breaks[0].mode, BreakMode::Tensile);
            assert_rel(
                -breaks[0].normal_force / breaks[0].area,
                n as f64 * max,
                1e-9,
                "centroid stress at the break",
            );
            let full = n as f64 * kn() * inertia() * dtheta.length();
            assert!(out.moment.length() < full);
        }
    }
    assert_eq!(s.bonded_elements(), p.elements() - 1);
}

/// Unbonded interface pressed together at its centre and tilted: only the circular segment
/// where the gap is negative carries stress. Force and moment against the exact segment
/// integrals (gap g = gs + θ z, compressed for z < z0 = −gs/θ), to 1e-12 (both are exact).
#[test]
fn unbonded_tilted_interface_matches_the_segment_integrals() {
    let theta = 2e-5;
    for (nr, nal) in [(1, 3), (2, 4), (3, 6)] {
        let p = params(nr, nal);
        for z0_over_r in [-0.3, 0.1, 0.55] {
            let mut s = fresh(&p, false);
            let z0 = z0_over_r * R;
            let gs = -theta * z0;
            // bend about y: (θ ŷ × p)·x̂ = θ z, so g = gs + θ z
            let (out, breaks) = step(&p, &mut s, &kin(gs, Vec3::ZERO, Vec3::Y * theta));
            assert!(breaks.is_empty());
            let root = (R * R - z0 * z0).sqrt();
            let seg_area = R * R * (-z0 / R).acos() + z0 * root;
            let seg_first = -2.0 / 3.0 * root.powi(3);
            let seg_second = z0 * (2.0 * z0 * z0 - R * R) * root / 4.0
                + R.powi(4) / 4.0 * ((z0 / R).asin() + PI / 2.0);
            let compression = -kn() * (gs * seg_area + theta * seg_first);
            let moment_y = -kn() * (gs * seg_first + theta * seg_second);
            let what = format!("{nr}x{nal}, z0 = {z0_over_r} R");
            assert_rel(out.force.x, compression, 1e-12, &format!("force {what}"));
            assert_rel(out.moment.y, moment_y, 1e-12, &format!("moment {what}"));
            assert!(out.force.y.abs() + out.force.z.abs() <= 1e-12 * compression);
            assert!(out.moment.x.abs() + out.moment.z.abs() <= 1e-12 * moment_y.abs());
        }
    }
}

/// An unbonded interface under uniform compression N slides at μN, and each sliding step
/// dissipates μN |Δus|.
#[test]
fn unbonded_interface_slides_at_mu_n() {
    let p = params(2, 4);
    let mut s = fresh(&p, false);
    let delta = 1e-8;
    let normal = kn() * area() * delta;
    let dus = Vec3::new(0.0, 0.0, 2e-9);
    let stick_steps = (FRIC * normal / (ks() * area() * dus.z)).floor() as u64;
    for _ in 0..stick_steps {
        let (out, _) = step(&p, &mut s, &kin(-delta, dus, Vec3::ZERO));
        assert_eq!(out.slip_energy, 0.0);
    }
    // the step that starts the slide, then steady sliding
    step(&p, &mut s, &kin(-delta, dus, Vec3::ZERO));
    for _ in 0..5 {
        let (out, _) = step(&p, &mut s, &kin(-delta, dus, Vec3::ZERO));
        assert_vec_rel(
            out.force,
            Vec3::new(normal, 0.0, -FRIC * normal),
            1e-12,
            "sliding",
        );
        assert_rel(out.slip_energy, FRIC * normal * dus.z, 1e-9, "slip energy");
        assert!(out.moment.length() < 1e-12 * normal * R);
    }
}

/// A compressed bonded interface breaks in shear at |Fs,e|/Ae ≥ c − σ tan φ (σ < 0) and then
/// slides at μ times its compression in the same step.
#[test]
fn shear_break_under_compression_then_friction() {
    let p = params(1, 3);
    let mut s = fresh(&p, true);
    let delta = 2e-6;
    let sigma = -kn() * delta;
    let strength = COH - sigma * FA_DEG.to_radians().tan();
    let dus = Vec3::new(0.0, 3.3e-9, 0.0);
    let expected = (strength / (ks() * dus.y)).ceil() as u64;
    let mut breaks_seen = 0;
    for n in 1..=expected {
        let (out, breaks) = step(&p, &mut s, &kin(-delta, dus, Vec3::ZERO));
        if n < expected {
            assert!(breaks.is_empty());
        } else {
            assert_eq!(breaks.len(), 3);
            breaks_seen = breaks.len();
            for b in &breaks {
                assert_eq!(b.mode, BreakMode::Shear);
                assert_rel(
                    b.shear_force.length() / b.area,
                    n as f64 * ks() * dus.y,
                    1e-9,
                    "τ",
                );
            }
            let compression = kn() * area() * delta;
            assert_vec_rel(
                out.force,
                Vec3::new(compression, -FRIC * compression, 0.0),
                1e-9,
                "after the break",
            );
        }
    }
    assert_eq!(breaks_seen, 3);
    assert!(!flat_joint::is_spent(&p, &s), "pressed together: not spent");
}

/// Installation starts from the contact's force: a zero-increment update returns it.
#[test]
fn installation_keeps_the_contact_force() {
    let p = params(2, 4);
    let force = Vec3::new(3.0, -0.4, 0.25);
    let gap = -2e-6;
    let mut s = FlatJointState::install(&p, Vec3::X, gap, force, FlatJointInit::Bonded);
    let (out, breaks) = step(&p, &mut s, &kin(gap, Vec3::ZERO, Vec3::ZERO));
    assert!(breaks.is_empty());
    assert_vec_rel(out.force, force, 1e-12, "force after installation");
}

/// A gapped joint (initial surface gap g0 = 1 µm) drops the contact's force at installation and
/// carries nothing until the gap closes; then kn A (closure − g0) in compression, never
/// tension, and no element ever breaks. It retires only once the particles are apart.
#[test]
fn gapped_joint_carries_nothing_until_its_gap_closes() {
    let p = params(1, 3);
    let g0 = 1e-6;
    let gap = -0.4e-6;
    let mut s = FlatJointState::install(
        &p,
        Vec3::X,
        gap,
        Vec3::new(2.0, 0.3, 0.0),
        FlatJointInit::Gapped(g0),
    );
    assert_eq!(s.bonded_elements(), 0);
    assert_rel(s.gap, g0, 1e-12, "surface gap at installation");
    // (contact gap, expected force on ball 2 along +x)
    let kna = kn() * area();
    for (g, expected) in [
        (gap, 0.0),
        (-0.9e-6, 0.0),
        // the faces touch at contact gap −0.4 µm − g0 = −1.4 µm
        (-1.8e-6, kna * 0.4e-6),
        (-1.5e-6, kna * 0.1e-6),
        (-1.2e-6, 0.0),
    ] {
        let (out, breaks) = step(&p, &mut s, &kin(g, Vec3::ZERO, Vec3::ZERO));
        assert!(breaks.is_empty());
        if expected == 0.0 {
            assert_eq!(out.force, Vec3::ZERO, "gap {g}");
            assert!(!out.active);
        } else {
            assert_vec_rel(out.force, Vec3::X * expected, 1e-12, "compression");
            assert!(out.active);
        }
        assert!(
            !flat_joint::is_spent(&p, &s),
            "particles overlap: not spent"
        );
    }
    step(&p, &mut s, &kin(1e-8, Vec3::ZERO, Vec3::ZERO));
    assert!(flat_joint::is_spent(&p, &s), "particles apart: spent");
}

/// A slit joint starts from the contact's force like a bonded one, but has no tensile
/// strength: pulled past its stress-free gap it carries nothing and reports no break; pressed
/// again it carries kn A δ. It is not spent while the particles still overlap.
#[test]
fn slit_joint_has_no_tensile_strength() {
    let p = params(2, 4);
    let kna = kn() * area();
    let gap = -2e-6;
    let compression = kna * 1e-6;
    let mut s =
        FlatJointState::install(&p, Vec3::X, gap, Vec3::X * compression, FlatJointInit::Slit);
    assert_eq!(s.bonded_elements(), 0);
    let (out, _) = step(&p, &mut s, &kin(gap, Vec3::ZERO, Vec3::ZERO));
    assert_vec_rel(
        out.force,
        Vec3::X * compression,
        1e-12,
        "installation force",
    );
    // stress-free at contact gap −1 µm: opening beyond it carries nothing
    let (out, breaks) = step(&p, &mut s, &kin(-0.5e-6, Vec3::ZERO, Vec3::ZERO));
    assert!(breaks.is_empty());
    assert_eq!(out.force, Vec3::ZERO);
    assert!(
        !flat_joint::is_spent(&p, &s),
        "faces open, particles overlap"
    );
    let (out, _) = step(&p, &mut s, &kin(-1.3e-6, Vec3::ZERO, Vec3::ZERO));
    assert_vec_rel(out.force, Vec3::X * (kna * 0.3e-6), 1e-12, "pressed again");
    step(&p, &mut s, &kin(2e-8, Vec3::ZERO, Vec3::ZERO));
    assert!(flat_joint::is_spent(&p, &s), "particles apart");
}

/// Two balls pulled apart in a world: one crack event per element (kind FlatJoint, at the
/// element centroid), the ledger's released energy is their sum, and once the faces are apart
/// the pair is a linear contact again.
#[test]
fn world_pair_pulled_apart() {
    let dt = 1e-8;
    let mut w = two_balls(0.0, FRIC, undamped(dt));
    w.particles.set_fixed_velocity(0, true);
    w.particles.set_fixed_velocity(1, true);
    let p = params(2, 4);
    let rep = w
        .install_bonds(0.0, |_, _| {
            Some(BondSpec::Flat {
                params: p,
                init: FlatJointInit::Bonded,
            })
        })
        .unwrap();
    assert_eq!(rep.flat_joints, 1);
    assert_eq!(w.contacts.flat_elements_installed, 8);
    assert_eq!(w.contacts.pairs.model[0], PairModel::FlatJoint);
    let speed = 0.1;
    w.particles.vel[1] = Vec3::X * speed;
    let mut events = Vec::new();
    for _ in 0..20_000 {
        w.step().unwrap();
        events.extend(w.take_events());
        if !events.is_empty() {
            break;
        }
    }
    assert_eq!(events.len(), 8);
    let centre = 0.5 * (w.particles.pos[0] + w.particles.pos[1]);
    let axis = w.contacts.flat_joints[0].state.axis;
    let mut sum = 0.0;
    for (e, ev) in events.iter().enumerate() {
        assert_eq!(ev.kind, BondKind::FlatJoint);
        assert_eq!(ev.mode, BreakMode::Tensile);
        assert_eq!((ev.particle1, ev.particle2), (0, 1));
        let expected = centre + centroid(2, 4, e, axis);
        assert!((ev.position - expected).length() < 1e-9 * R, "{e}");
        sum += ev.released_energy;
    }
    assert_rel(w.energy.bond_break, sum, 1e-12, "ledger");
    assert_eq!(w.contacts.pairs.model[0], PairModel::Linear);
    assert!(w.contacts.flat_joints[0].retired);
    assert_eq!(w.contacts.bonded_flat_elements(), 0);
}

/// A slit joint in a world, pulled apart and pushed back: no crack events, no force while
/// apart, and it stays a flat joint (joints installed unbonded never retire, so a gapped one
/// keeps its gap).
#[test]
fn world_slit_joint_never_retires() {
    let dt = 1e-8;
    let mut w = two_balls(0.0, FRIC, undamped(dt));
    w.particles.set_fixed_velocity(0, true);
    w.particles.set_fixed_velocity(1, true);
    let p = params(1, 3);
    let rep = w
        .install_bonds(0.0, |_, _| {
            Some(BondSpec::Flat {
                params: p,
                init: FlatJointInit::Slit,
            })
        })
        .unwrap();
    assert_eq!(
        (rep.flat_joints, w.contacts.flat_elements_installed),
        (1, 0)
    );
    w.particles.vel[1] = Vec3::X * 0.1;
    for _ in 0..2_000 {
        w.step().unwrap();
    }
    assert!(w.take_events().is_empty());
    let gap = (w.particles.pos[1] - w.particles.pos[0]).length() - 2.0 * R;
    assert!(gap > 0.0, "apart: gap {gap}");
    assert_eq!(w.contacts.pairs.model[0], PairModel::FlatJoint);
    assert!(!w.contacts.flat_joints[0].retired);
    assert_eq!(w.contacts.pairs.force[0], Vec3::ZERO);
}

/// A bad layout or gap is an error naming the joint, and the world's contacts are left as they
/// were, also the pair the call had already bonded (three balls in a row: pair 0–1 gets a
/// parallel bond, then pair 1–2 the bad flat joint).
#[test]
fn bad_flat_joint_specs_are_rejected_without_changing_the_world() {
    use gbdem_engine::{Aabb, LinearMaterial, MaterialTable, ParticleSet, World};
    let row = || {
        let mut p = ParticleSet::new();
        for k in 0..3 {
            p.push(Vec3::new(k as f64 * 2.0 * R, 0.0, 0.0), R, RHO, 0);
        }
        let mats = MaterialTable::new(vec![LinearMaterial::new(EMOD, KRATIO, FRIC)]);
        let domain = Aabb::new(Vec3::splat(-0.1), Vec3::splat(0.1));
        World::new(p, mats, Vec::new(), undamped(1e-8), domain, 1)
    };
    for (p, init) in [
        (params(1, 17), FlatJointInit::Bonded),
        (params(9, 1), FlatJointInit::Slit),
        (params(1, 3), FlatJointInit::Gapped(0.0)),
        (params(1, 3), FlatJointInit::Gapped(f64::INFINITY)),
    ] {
        let mut w = row();
        let e = w
            .install_bonds(0.0, |c, _| {
                if c.i == 0 {
                    Some(BondSpec::Parallel(seed_bond()))
                } else {
                    Some(BondSpec::Flat { params: p, init })
                }
            })
            .expect_err("a bad flat joint");
        assert!(e.to_string().contains("flat joint 1–2"), "{e}");
        assert_eq!(w.contacts.pairs.len(), 2);
        assert!(
            w.contacts
                .pairs
                .model
                .iter()
                .all(|&m| m == PairModel::Linear),
            "{:?}",
            w.contacts.pairs.model
        );
        assert!(w.contacts.bonds.is_empty() && w.contacts.flat_joints.is_empty());
    }
}
