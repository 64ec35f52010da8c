//! Analytic checks of the parallel bond and the smooth joint (physics.md §14.1 T2–T8 and
//! T11–T13, §4.4–§4.6, §5.3), with the §14.1 numbers: R = 0.72 mm, Ē* = 1.1 GPa, κ̄* = 3,
//! λ̄ = β̄ = 1, σ̄c = 7 MPa, c̄ = 5 MPa, φ̄ = 15°.
//!
//! Each criterion is tested twice:
//! * on the pure model functions, driven with hand-built [`Kinematics`] increments;
//! * through a [`World`] whose two balls have prescribed velocities, checking the crack event.
//!
//! The expected values are written out from the formulas here (never read back from the
//! engine). A break under a discrete loading happens at the first step where the criterion is
//! met, so the expected break load is "that many increments times the stiffness"; the tests
//! check it to 1e-9 relative and check that it is bracketed by the strength (the previous step
//! is below it). The increments are chosen so that the strength never falls within round-off
//! of a step boundary.

use super::common::*;
use gbdem_engine::events::CrackEvent;
use gbdem_engine::interactions::PairModel;
use gbdem_engine::materials::{LinearMaterial, MaterialTable, ball_ball_stiffness};
use gbdem_engine::models::Kinematics;
use gbdem_engine::models::parallel_bond::{self, BondOutcome, BondParams, BondState, BondStatus};
use gbdem_engine::models::smooth_joint::{self, JointParams, JointState};
use gbdem_engine::{
    AppliedLoad, BondKind, BondSpec, BreakMode, JointKinematics, StepParams, Vec3, World,
};
use std::f64::consts::{FRAC_1_SQRT_2, PI};

// ---------------------------------------------------------------------------------------------
// Expected values, from the formulas of physics.md §4.1–§4.2 (not from the engine).

/// k̄n = Ē*/L with L = R1 + R2 = 2R (Pa/m).
fn kn_bar() -> f64 {
    EMOD / (2.0 * R)
}

/// k̄s = k̄n/κ̄* (Pa/m).
fn ks_bar() -> f64 {
    kn_bar() / KRATIO
}

/// Ā = πR̄² with R̄ = λ̄ min(R1, R2) = R (m²).
fn area() -> f64 {
    PI * R * R
}

/// Ī = πR̄⁴/4 (m⁴).
fn inertia() -> f64 {
    PI * R.powi(4) / 4.0
}

/// J̄ = πR̄⁴/2 (m⁴).
fn polar() -> f64 {
    PI * R.powi(4) / 2.0
}

/// tan φ̄.
fn tan_fa() -> f64 {
    PB_FA_DEG.to_radians().tan()
}

/// Bond strain energy of §4.6 (J).
fn bond_energy(normal: f64, shear: Vec3, twist: f64, bend: Vec3) -> f64 {
    0.5 * (normal * normal / (kn_bar() * area())
        + shear.length_squared() / (ks_bar() * area())
        + twist * twist / (ks_bar() * polar())
        + bend.length_squared() / (kn_bar() * inertia()))
}

/// Number of equal increments `per_step` after which an accumulated quantity first reaches
/// `limit`: the break step of a discrete loading. The ratio must stay away from an integer so
/// that round-off cannot move the break by one step.
fn first_step(limit: f64, per_step: f64) -> u64 {
    let ratio = limit / per_step;
    let frac = ratio - ratio.floor();
    assert!(
        frac > 0.01 && frac < 0.99,
        "pick another increment: {ratio} increments to the limit"
    );
    ratio.ceil() as u64
}

// ---------------------------------------------------------------------------------------------
// Model-level drivers.

/// One step of contact kinematics along the fixed normal x (no tilt, no frame twist).
fn step_kin(du: Vec3, dtheta: Vec3) -> Kinematics {
    kinematics(Vec3::X, Vec3::X, 0.0, 0.0, du, dtheta)
}

/// A break found by [`drive_bond`].
struct ModelBreak {
    /// Step (1-based) of the break.
    steps: u64,
    /// Bond state after the last intact step.
    previous: BondState,
    /// State that broke the bond.
    before: BondState,
    mode: BreakMode,
    energy: f64,
}

/// Apply the same increment until the bond breaks.
fn drive_bond(p: &BondParams, s: &mut BondState, k: &Kinematics, max_steps: u64) -> ModelBreak {
    for step in 1..=max_steps {
        let previous = *s;
        if let BondOutcome::Broken {
            mode,
            before,
            energy,
        } = parallel_bond::update(k, p, s)
        {
            assert_eq!(*s, BondState::default(), "a broken bond carries nothing");
            return ModelBreak {
                steps: step,
                previous,
                before,
                mode,
                energy,
            };
        }
    }
    panic!("the bond did not break within {max_steps} steps");
}

/// Apply one increment that must leave the bond intact.
fn intact_step(p: &BondParams, s: &mut BondState, k: &Kinematics) {
    assert_eq!(parallel_bond::update(k, p, s), BondOutcome::Intact);
}

// ---------------------------------------------------------------------------------------------
// World-level drivers.

/// The §14.1 pair touching (gap 0), both velocities prescribed (zero until set), bonded by
/// [`seed_bond`], with a fixed time step `dt` and linear friction `fric`.
fn bonded_pair(dt: f64, fric: f64) -> World {
    let mut w = two_balls(0.0, fric, undamped(dt));
    w.particles.set_fixed_velocity(0, true);
    w.particles.set_fixed_velocity(1, true);
    let rep = w
        .install_bonds(0.0, |_, _| Some(BondSpec::Parallel(seed_bond())))
        .unwrap();
    assert_eq!(rep.parallel_bonds, 1);
    assert_eq!(w.contacts.bonds_installed, 1);
    w
}

/// Step until the first crack event; returns it with the bond state of the step before.
fn step_to_break(w: &mut World, max_steps: u64) -> (CrackEvent, BondState) {
    for _ in 0..max_steps {
        let previous = w.contacts.bonds[0].state;
        w.step().unwrap();
        let mut events = w.take_events();
        if !events.is_empty() {
            assert_eq!(events.len(), 1);
            return (events.pop().unwrap(), previous);
        }
    }
    panic!("no break within {max_steps} steps");
}

/// Fields of a parallel-bond crack event of the pair along x that hold for every break mode:
/// ids, kind, plane normal, radius, area, position (middle of the gap), step and time, released
/// energy (§4.6 from the event's own pre-break forces), and the energy ledger.
fn check_bond_event(w: &World, e: &CrackEvent, mode: BreakMode, steps: u64) {
    assert_eq!(e.kind, BondKind::ParallelBond);
    assert_eq!(e.mode, mode);
    assert_eq!((e.particle1, e.particle2), (0, 1));
    assert!(
        (e.normal - Vec3::X).length() < 1e-15,
        "normal {:?}",
        e.normal
    );
    assert_rel(e.radius, R, 1e-15, "event radius");
    assert_rel(e.area, area(), 1e-12, "event area");
    let mid = 0.5 * (w.particles.pos[0] + w.particles.pos[1]);
    assert!(
        (e.position - mid).length() < 1e-12 * R,
        "position {:?}",
        e.position
    );
    assert_eq!(e.step, steps);
    assert_eq!(e.step, w.step_count());
    assert_eq!(e.time, w.time());
    let energy = bond_energy(e.normal_force, e.shear_force, e.twist_moment, e.bend_moment);
    assert_rel(e.released_energy, energy, 1e-9, "released energy");
    assert_rel(w.energy.bond_break, energy, 1e-12, "ledger bond_break");
    // the bond is gone, the pair is a linear contact again
    assert_eq!(w.contacts.intact_bonds(), 0);
    assert_eq!(w.contacts.pairs.model[0], PairModel::Linear);
    let status = match mode {
        BreakMode::Tensile => BondStatus::BrokenTension,
        BreakMode::Shear => BondStatus::BrokenShear,
    };
    assert_eq!(w.contacts.bonds[0].status, status);
}

// ---------------------------------------------------------------------------------------------
// T2: stiffnesses.

/// T2: k̄n = Ē*/L, k̄s = k̄n/κ̄*, Ā, Ī, J̄ from the deformability inputs; k̄nĀ equals the linear
/// kn of T1; and the update responds to each increment with exactly minus the matching
/// stiffness (k̄nĀ, k̄sĀ, k̄sJ̄, k̄nĪ), with no coupling between the four.
#[test]
fn t2_bond_stiffnesses() {
    let p = seed_bond();
    assert_rel(p.kn, kn_bar(), 1e-12, "k̄n");
    assert_rel(p.ks, ks_bar(), 1e-12, "k̄s");
    assert_rel(p.radius, R, 1e-15, "R̄");
    assert_rel(p.area(), area(), 1e-12, "Ā");
    assert_rel(p.inertia(), inertia(), 1e-12, "Ī");
    assert_rel(p.polar(), polar(), 1e-12, "J̄");
    assert_rel(p.mcf, 1.0, 0.0, "β̄");
    assert_rel(p.tan_fa, tan_fa(), 1e-12, "tan φ̄");
    // the §14.1 table, to the digits it prints
    assert_rel(kn_bar(), 7.639e11, 1e-4, "table k̄n");
    assert_rel(inertia(), 2.1107e-13, 5e-5, "table Ī");
    assert_rel(polar(), 4.2213e-13, 5e-5, "table J̄");
    assert_rel(kn_bar() * inertia(), 0.1612, 5e-4, "table k̄nĪ");
    assert_rel(ks_bar() * polar(), 0.1075, 5e-4, "table k̄sJ̄");
    // with λ̄ = 1 and Ē* = E* the bond's normal stiffness equals the linear kn (§4.2)
    let mats = MaterialTable::new(vec![LinearMaterial::new(EMOD, KRATIO, 0.0)]);
    let (kn_lin, ks_lin) = ball_ball_stiffness(R, R, mats.pair(0, 0));
    assert_rel(p.kn * p.area(), kn_lin, 1e-12, "k̄nĀ = kn");
    assert_rel(p.ks * p.area(), ks_lin, 1e-12, "k̄sĀ = ks");
    assert_rel(kn_lin, 1.2441e6, 1e-4, "table k̄nĀ");

    // response: one step with all four increments at once
    let (dun, dus, dtt, dtb) = (
        1e-9,
        Vec3::new(0.0, 2e-9, -1e-9),
        3e-7,
        Vec3::new(0.0, -2e-7, 1e-7),
    );
    let mut s = BondState::default();
    intact_step(
        &p,
        &mut s,
        &step_kin(Vec3::new(dun, dus.y, dus.z), Vec3::new(dtt, dtb.y, dtb.z)),
    );
    assert_rel(-s.normal / dun, kn_bar() * area(), 1e-9, "normal stiffness");
    assert_vec_rel(s.shear, -dus * (ks_bar() * area()), 1e-9, "shear force");
    assert_rel(
        -s.twist / dtt,
        ks_bar() * polar(),
        1e-9,
        "twisting stiffness",
    );
    assert_vec_rel(
        s.bend,
        -dtb * (kn_bar() * inertia()),
        1e-9,
        "bending moment",
    );
    // the rim stresses of that state (§4.4)
    let (sigma, tau) = parallel_bond::rim_stresses(&p, &s);
    let sigma_expected = -s.normal / area() + s.bend.length() * R / inertia();
    let tau_expected = s.shear.length() / area() + s.twist.abs() * R / polar();
    assert_rel(sigma, sigma_expected, 1e-9, "σ̄");
    assert_rel(tau, tau_expected, 1e-9, "τ̄");
    assert_rel(
        parallel_bond::strain_energy(&p, &s),
        bond_energy(s.normal, s.shear, s.twist, s.bend),
        1e-9,
        "strain energy",
    );
}

// ---------------------------------------------------------------------------------------------
// T3–T7 on the model function.

/// T3: pure opening. The bond breaks in tension at the first step where k̄n·opening ≥ σ̄c, i.e.
/// at F = σ̄cĀ = 11.40 N and an opening of 9.16 µm; afterwards it carries nothing.
#[test]
fn t3_pure_tension_model() {
    let p = seed_bond();
    let delta = 1e-8; // opening per step (m)
    let mut s = BondState::default();
    let b = drive_bond(&p, &mut s, &step_kin(Vec3::X * delta, Vec3::ZERO), 100_000);
    let steps = first_step(PB_TEN / kn_bar(), delta);
    assert_eq!(b.steps, steps);
    assert_eq!(b.mode, BreakMode::Tensile);
    let f_break = kn_bar() * area() * delta * steps as f64;
    assert_rel(-b.before.normal, f_break, 1e-9, "break load");
    // bracketed by the strength
    let strength = PB_TEN * area();
    assert!(-b.before.normal >= strength && -b.previous.normal < strength);
    assert!(f_break - strength < kn_bar() * area() * delta);
    assert_eq!(b.before.shear, Vec3::ZERO);
    assert_eq!((b.before.twist, b.before.bend), (0.0, Vec3::ZERO));
    assert_rel(
        b.energy,
        f_break * f_break / (2.0 * kn_bar() * area()),
        1e-9,
        "energy",
    );
    // the §14.1 numbers
    assert_rel(strength, 11.40, 5e-4, "table F_break");
    assert_rel(steps as f64 * delta, 9.16e-6, 2e-3, "table opening");
}

/// T4: pure bending. Tensile break when β̄|M̄b|R̄/Ī ≥ σ̄c: M_b = σ̄cĪ/(β̄R̄) = 2.052e-3 N·m.
#[test]
fn t4_pure_bending_model() {
    let p = seed_bond();
    let dtheta = Vec3::new(0.0, 0.6e-5, -0.8e-5); // bending increment, |Δθb| = 1e-5 rad
    let mut s = BondState::default();
    let b = drive_bond(&p, &mut s, &step_kin(Vec3::ZERO, dtheta), 100_000);
    let m_limit = PB_TEN * inertia() / R;
    let steps = first_step(m_limit / (kn_bar() * inertia()), dtheta.length());
    assert_eq!(b.steps, steps);
    assert_eq!(b.mode, BreakMode::Tensile);
    let m_break = -dtheta * (kn_bar() * inertia() * steps as f64);
    assert_vec_rel(b.before.bend, m_break, 1e-9, "break moment");
    assert!(b.before.bend.length() >= m_limit && b.previous.bend.length() < m_limit);
    assert_eq!((b.before.normal, b.before.twist), (0.0, 0.0));
    let m = m_break.length();
    assert_rel(
        b.energy,
        m * m / (2.0 * kn_bar() * inertia()),
        1e-9,
        "energy",
    );
    assert_rel(m_limit, 2.052e-3, 5e-4, "table M_b,break");
}

/// T5 and T6: pure shear breaks at |F̄s| = τ̄cĀ with τ̄c = c̄ − σn tan φ̄ (σn the mean normal
/// stress, tension positive). Three normal states: σn = 0 (8.143 N), 10 MPa compression
/// (F̄n = 16.29 N, τ̄c = 7.679 MPa, 12.51 N) and 3 MPa tension (τ̄c = 4.196 MPa, 6.833 N), so
/// a sign slip in σn would swap the order of the three.
#[test]
fn t5_t6_shear_strength_both_signs_model() {
    let p = seed_bond();
    let d = 1e-8; // shear increment per step (m)
    let dir = Vec3::new(0.0, 0.8, 0.6);
    let mut loads = Vec::new();
    for sigma_n in [0.0, -10e6, 3e6] {
        let mut s = BondState::default();
        if sigma_n != 0.0 {
            // one normal step to the mean stress σn (opening positive)
            intact_step(
                &p,
                &mut s,
                &step_kin(Vec3::X * (sigma_n / kn_bar()), Vec3::ZERO),
            );
            assert_rel(-s.normal / area(), sigma_n, 1e-9, "mean normal stress");
        }
        let fn0 = s.normal;
        let tau_c = PB_COH - sigma_n * tan_fa();
        assert_rel(parallel_bond::shear_strength(&p, &s), tau_c, 1e-9, "τ̄c");
        let b = drive_bond(&p, &mut s, &step_kin(dir * d, Vec3::ZERO), 100_000);
        let steps = first_step(tau_c / ks_bar(), d);
        assert_eq!(b.steps, steps, "σn = {sigma_n}");
        assert_eq!(b.mode, BreakMode::Shear, "σn = {sigma_n}");
        let f_break = ks_bar() * area() * d * steps as f64;
        assert_vec_rel(b.before.shear, -dir * f_break, 1e-9, "break shear force");
        assert!(b.previous.shear.length() < tau_c * area());
        assert!(b.before.shear.length() >= tau_c * area());
        assert_eq!(b.before.normal, fn0, "shear motion must not change F̄n");
        let energy = bond_energy(fn0, b.before.shear, 0.0, Vec3::ZERO);
        assert_rel(b.energy, energy, 1e-9, "energy");
        loads.push(f_break);
    }
    // the §14.1 numbers and the ordering compression > none > tension
    assert_rel(PB_COH * area(), 8.143, 5e-4, "table T5");
    assert_rel(10e6 * area(), 16.29, 5e-4, "table T6 F̄n");
    assert_rel(PB_COH + 10e6 * tan_fa(), 7.679e6, 5e-4, "table T6 τ̄c");
    assert_rel((PB_COH + 10e6 * tan_fa()) * area(), 12.51, 5e-4, "table T6");
    assert!(loads[1] > loads[0] && loads[0] > loads[2], "{loads:?}");
    assert_rel(loads[1] / loads[0], 7.679 / 5.0, 2e-3, "T6/T5");
}

/// §4.4 details of the strength: above σn = σ̄c the shear strength stays at c̄ − σ̄c tan φ̄,
/// and when both criteria are met in one step the break is tensile.
#[test]
fn shear_strength_floor_and_tensile_precedence() {
    let p = seed_bond();
    let mut s = BondState {
        normal: -12e6 * area(),
        ..BondState::default()
    };
    assert_rel(
        parallel_bond::shear_strength(&p, &s),
        PB_COH - PB_TEN * tan_fa(),
        1e-9,
        "τ̄c floor",
    );
    s.normal = -PB_TEN * area();
    assert_rel(
        parallel_bond::shear_strength(&p, &s),
        PB_COH - PB_TEN * tan_fa(),
        1e-9,
        "τ̄c at σ̄c",
    );
    // one step that pushes both σ̄ and τ̄ past their strengths: tensile wins
    let mut s = BondState::default();
    let du = Vec3::new(1.2 * PB_TEN / kn_bar(), 2.0 * PB_COH / ks_bar(), 0.0);
    match parallel_bond::update(&step_kin(du, Vec3::ZERO), &p, &mut s) {
        BondOutcome::Broken { mode, before, .. } => {
            assert_eq!(mode, BreakMode::Tensile);
            let (sigma, tau) = parallel_bond::rim_stresses(&p, &before);
            assert!(sigma >= PB_TEN && tau >= parallel_bond::shear_strength(&p, &before));
        }
        BondOutcome::Intact => panic!("the bond must break"),
    }
}

/// T7: pure twist. Shear break when β̄|M̄t|R̄/J̄ ≥ c̄ (σn = 0): M_t = c̄J̄/(β̄R̄) = 2.931e-3 N·m.
#[test]
fn t7_pure_twist_model() {
    let p = seed_bond();
    let dtt = -1e-5; // twist increment per step (rad)
    let mut s = BondState::default();
    let b = drive_bond(&p, &mut s, &step_kin(Vec3::ZERO, Vec3::X * dtt), 100_000);
    let m_limit = PB_COH * polar() / R;
    let steps = first_step(m_limit / (ks_bar() * polar()), dtt.abs());
    assert_eq!(b.steps, steps);
    assert_eq!(b.mode, BreakMode::Shear);
    let m_break = ks_bar() * polar() * dtt.abs() * steps as f64;
    assert_rel(b.before.twist, m_break, 1e-9, "break twist");
    assert!(b.previous.twist.abs() < m_limit && b.before.twist.abs() >= m_limit);
    assert_eq!((b.before.normal, b.before.bend), (0.0, Vec3::ZERO));
    assert_rel(
        b.energy,
        m_break * m_break / (2.0 * ks_bar() * polar()),
        1e-9,
        "energy",
    );
    assert_rel(m_limit, 2.931e-3, 5e-4, "table M_t,break");
}

// ---------------------------------------------------------------------------------------------
// T3–T7 through a World: prescribed velocities, crack events.

const DT_BREAK: f64 = 1e-8;

/// A bonded pair pulled apart at constant speed breaks in tension at σ̄cĀ (the first step at or
/// past it); the event reports the pre-break forces and the §4.6 energy, and the pair then
/// carries no force (the linear part has no tension).
#[test]
fn world_pulled_pair_breaks_in_tension() {
    let mut w = bonded_pair(DT_BREAK, 0.5);
    w.particles.vel[1] = Vec3::new(1.0, 0.0, 0.0); // 10 nm opening per step
    let delta = 1.0 * DT_BREAK;
    let (e, previous) = step_to_break(&mut w, 100_000);
    let steps = first_step(PB_TEN / kn_bar(), delta);
    check_bond_event(&w, &e, BreakMode::Tensile, steps);
    let f_break = kn_bar() * area() * delta * steps as f64;
    assert_rel(-e.normal_force, f_break, 1e-9, "event normal force");
    assert!(-e.normal_force >= PB_TEN * area() && -previous.normal < PB_TEN * area());
    assert_eq!(e.shear_force, Vec3::ZERO);
    assert_eq!((e.twist_moment, e.bend_moment), (0.0, Vec3::ZERO));
    assert_rel(
        e.released_energy,
        f_break * f_break / (2.0 * kn_bar() * area()),
        1e-9,
        "energy",
    );
    // after the break: nothing holds the balls together
    assert_eq!(w.contacts.pairs.force[0], Vec3::ZERO);
    w.step().unwrap();
    assert_eq!(w.contacts.pairs.force[0], Vec3::ZERO);
    assert_eq!(w.particles.force[1], Vec3::ZERO);
    assert!(w.take_events().is_empty());
}

/// Shear the pair at fixed normal state by spinning both balls equally about z (the contact
/// point slides by ω·dist·Δt per step while the normal and the bond rotation stay fixed), after
/// an optional normal displacement `approach` (m, positive = closing) done in `approach_steps`.
/// Returns (break load expected from the mean normal stress, event).
fn world_shear_break(approach_steps: u64, approach_per_step: f64) -> (f64, f64, CrackEvent) {
    let mut w = bonded_pair(DT_BREAK, 0.3);
    w.particles.vel[1] = Vec3::new(-approach_per_step / DT_BREAK, 0.0, 0.0);
    w.run(approach_steps).unwrap();
    let fn_bond = w.contacts.bonds[0].state.normal;
    if approach_steps > 0 {
        assert_rel(
            fn_bond,
            kn_bar() * area() * approach_per_step * approach_steps as f64,
            1e-9,
            "bond normal force after the approach",
        );
    }
    assert!(w.take_events().is_empty());
    w.particles.vel[1] = Vec3::ZERO;
    let dist = w.particles.pos[1].x - w.particles.pos[0].x;
    let omega = 1e-8 / (dist * DT_BREAK); // about 10 nm of slide per step
    w.particles.angvel[0] = Vec3::Z * omega;
    w.particles.angvel[1] = Vec3::Z * omega;
    let slide = omega * dist * DT_BREAK;
    let sigma_n = -fn_bond / area(); // mean normal stress, tension positive
    let tau_c = PB_COH - sigma_n * tan_fa();
    let start = w.step_count();
    let (e, previous) = step_to_break(&mut w, 100_000);
    let steps = first_step(tau_c / ks_bar(), slide);
    check_bond_event(&w, &e, BreakMode::Shear, start + steps);
    let f_break = ks_bar() * area() * slide * steps as f64;
    // the contact point of ball 2 moves along −y relative to ball 1: the bond pulls it back (+y)
    assert_vec_rel(e.shear_force, Vec3::Y * f_break, 1e-9, "event shear force");
    assert!(previous.shear.length() < tau_c * area() && e.shear_force.length() >= tau_c * area());
    assert_eq!(e.normal_force, fn_bond);
    assert_eq!((e.twist_moment, e.bend_moment), (0.0, Vec3::ZERO));
    (tau_c * area(), f_break, e)
}

/// Sheared under 10 MPa mean compression the bond breaks at (c̄ + |σn| tan φ̄)Ā ≈ 12.51 N; with
/// no normal stress at c̄Ā = 8.143 N; under 3 MPa tension at (c̄ − σn tan φ̄)Ā ≈ 6.83 N.
#[test]
fn world_sheared_pair_breaks_at_cohesion_plus_friction() {
    let step = 1e-8;
    // 1309 steps of 10 nm: σn = −9.999 MPa
    let (strength_c, load_c, e) = world_shear_break(1309, step);
    let sigma_n = e.normal_force / area();
    assert_rel(
        strength_c,
        (PB_COH + sigma_n * tan_fa()) * area(),
        1e-12,
        "strength",
    );
    assert!(load_c - strength_c < ks_bar() * area() * step * 1.0001);
    assert_rel(load_c, 12.51, 2e-3, "table T6");
    let (strength_0, load_0, _) = world_shear_break(0, step);
    assert_rel(strength_0, PB_COH * area(), 1e-12, "strength");
    assert_rel(load_0, 8.143, 2e-3, "table T5");
    // 393 steps of −10 nm: 3.002 MPa tension
    let (strength_t, load_t, e) = world_shear_break(393, -step);
    assert!(e.normal_force < 0.0);
    assert_rel(
        strength_t,
        (PB_COH + e.normal_force / area() * tan_fa()) * area(),
        1e-12,
        "strength",
    );
    assert!(load_c > load_0 && load_0 > load_t);
}

/// Bent to failure by opposite spins about z (pure bending, no shear for equal radii): tensile
/// break at the T4 moment σ̄cĪ/R̄.
#[test]
fn world_bent_pair_breaks_at_t4_moment() {
    let mut w = bonded_pair(DT_BREAK, 0.5);
    let omega = 500.0; // rad/s each way: 1e-5 rad of bending per step
    w.particles.angvel[0] = -Vec3::Z * omega;
    w.particles.angvel[1] = Vec3::Z * omega;
    let dtb = 2.0 * omega * DT_BREAK;
    let (e, previous) = step_to_break(&mut w, 100_000);
    let m_limit = PB_TEN * inertia() / R;
    let steps = first_step(m_limit / (kn_bar() * inertia()), dtb);
    check_bond_event(&w, &e, BreakMode::Tensile, steps);
    let m_break = kn_bar() * inertia() * dtb * steps as f64;
    assert_vec_rel(
        e.bend_moment,
        -Vec3::Z * m_break,
        1e-9,
        "event bending moment",
    );
    assert!(previous.bend.length() < m_limit && e.bend_moment.length() >= m_limit);
    assert_eq!((e.normal_force, e.twist_moment), (0.0, 0.0));
    assert_eq!(e.shear_force, Vec3::ZERO);
    assert_rel(m_break, 2.052e-3, 2e-3, "table T4");
}

/// Twisted to failure by opposite spins about the contact normal: shear break at the T7
/// moment c̄J̄/R̄.
#[test]
fn world_twisted_pair_breaks_at_t7_moment() {
    let mut w = bonded_pair(DT_BREAK, 0.5);
    let omega = 500.0;
    w.particles.angvel[0] = Vec3::X * omega;
    w.particles.angvel[1] = -Vec3::X * omega;
    let dtt = 2.0 * omega * DT_BREAK;
    let (e, previous) = step_to_break(&mut w, 100_000);
    let m_limit = PB_COH * polar() / R;
    let steps = first_step(m_limit / (ks_bar() * polar()), dtt);
    check_bond_event(&w, &e, BreakMode::Shear, steps);
    // relative rotation −2ωΔt about n per step: M̄t = +k̄sJ̄·2ωΔt·steps
    let m_break = ks_bar() * polar() * dtt * steps as f64;
    assert_rel(e.twist_moment, m_break, 1e-9, "event twisting moment");
    assert!(previous.twist.abs() < m_limit && e.twist_moment.abs() >= m_limit);
    assert_eq!(e.normal_force, 0.0);
    assert_eq!((e.shear_force, e.bend_moment), (Vec3::ZERO, Vec3::ZERO));
    assert_rel(m_break, 2.931e-3, 2e-3, "table T7");
}

// ---------------------------------------------------------------------------------------------
// T8: oscillation periods.

/// Mean period of the upward crossings of `level` by `signal` over `steps` steps.
fn measured_period(w: &mut World, steps: u64, level: f64, signal: impl Fn(&World) -> f64) -> f64 {
    let mut crossings = Vec::new();
    let mut prev = signal(w);
    for _ in 0..steps {
        w.step().unwrap();
        let s = signal(w);
        if prev < level && s >= level {
            let frac = (level - prev) / (s - prev);
            crossings.push(w.time() - w.dt() * (1.0 - frac));
        }
        prev = s;
    }
    assert!(crossings.len() >= 10, "{} crossings", crossings.len());
    (crossings.last().unwrap() - crossings[0]) / (crossings.len() - 1) as f64
}

/// Equal and opposite axial loads: +`p` on ball 1 along x and −`p` on ball 0 (N).
fn axial_loads(p: f64) -> Vec<AppliedLoad> {
    vec![
        AppliedLoad {
            particle: 0,
            force: Vec3::new(-p, 0.0, 0.0),
            torque: Vec3::ZERO,
        },
        AppliedLoad {
            particle: 1,
            force: Vec3::new(p, 0.0, 0.0),
            torque: Vec3::ZERO,
        },
    ]
}

/// T8: free bonded balls oscillate with T = 2π√(m/(2k)) (reduced mass m/2): 8.41 µs on the
/// tension side, where only the bond acts (k = k̄nĀ), and 5.95 µs about a pre-compressed state
/// where the linear spring acts too (k = kn + k̄nĀ). Measured over 20 periods, within 0.5 %.
#[test]
fn t8_bonded_pair_periods() {
    let m = 4.0 / 3.0 * PI * R.powi(3) * RHO;
    let kb = kn_bar() * area();
    let kn = 0.5 * PI * R * EMOD;
    let t_bond = 2.0 * PI * (m / (2.0 * kb)).sqrt();
    let t_both = 2.0 * PI * (m / (2.0 * (kn + kb))).sqrt();
    assert_rel(t_bond, 8.41e-6, 1e-3, "table bond-only period");
    assert_rel(t_both, 5.95e-6, 1e-3, "table linear + bond period");
    let sep = |w: &World| (w.particles.pos[1] - w.particles.pos[0]).x - 2.0 * R;

    // bond only: bonded at contact, pulled by 2 N (equilibrium opening 1.6 µm, gap stays ≥ 0)
    let mut w = two_balls(0.0, 0.5, undamped(t_bond / 200.0));
    w.install_bonds(0.0, |_, _| Some(BondSpec::Parallel(seed_bond())))
        .unwrap();
    w.loads = axial_loads(2.0);
    let eq = 2.0 / kb;
    let measured = measured_period(&mut w, 200 * 20 + 10, eq, sep);
    assert_rel(measured, t_bond, 0.005, "bond-only period");
    assert!(w.contacts.pairs.shear[0] == Vec3::ZERO && w.contacts.intact_bonds() == 1);

    // linear + bond: bonded at 0.1 µm overlap, pushed by 2 N; the overlap never drops below
    // 0.1 µm, so the linear spring stays engaged
    let d0 = 1e-7;
    let mut w = two_balls(-d0, 0.5, undamped(t_both / 200.0));
    w.install_bonds(0.0, |_, _| Some(BondSpec::Parallel(seed_bond())))
        .unwrap();
    w.loads = axial_loads(-2.0);
    let overlap_eq = (2.0 + kb * d0) / (kn + kb);
    let measured = measured_period(&mut w, 200 * 20 + 10, -overlap_eq, sep);
    // two more periods: the overlap stays above half its starting value
    let mut min_overlap = f64::INFINITY;
    for _ in 0..400 {
        w.step().unwrap();
        min_overlap = min_overlap.min(-sep(&w));
    }
    assert!(
        min_overlap > 0.5 * d0,
        "linear part disengaged: {min_overlap}"
    );
    assert_rel(measured, t_both, 0.005, "linear + bond period");
}

// ---------------------------------------------------------------------------------------------
// T11, T13: smooth joint.

/// The §14.1 joint stiffnesses: kn = Ē*/(R1 + R2) per area, ks = kn/κ̄*, radius R.
fn joint_params(fric: f64, dilation_deg: f64) -> JointParams {
    JointParams {
        kn: kn_bar(),
        ks: ks_bar(),
        radius: R,
        ten: PB_TEN,
        coh: PB_COH,
        tan_fa: tan_fa(),
        fric,
        tan_da: dilation_deg.to_radians().tan(),
    }
}

/// Two touching balls with held velocities (and spins) and one smooth joint of normal `nj`
/// between them.
fn joint_pair(step: StepParams, p: JointParams, nj: Vec3, bonded: bool) -> World {
    let mut w = two_balls(0.0, 0.5, step);
    w.particles.set_fixed_velocity(0, true);
    w.particles.set_fixed_velocity(1, true);
    let rep = w
        .install_bonds(0.0, |_, _| {
            Some(BondSpec::Joint {
                params: p,
                normal: nj,
                bonded,
            })
        })
        .unwrap();
    assert_eq!(rep.smooth_joints, 1);
    w
}

/// T11: an unbonded joint with μ = tan 30° and ψ = 10°. One slipping step from rest: the slip
/// is Δs = (ksA·d − μFn)/(ksA) and Fn rises by knA tan ψ Δs; the shear force sits at μFn
/// (the normal force before the dilation). Over many steps of sliding, the rise of Fn equals
/// knA tan ψ times the total slip, which is the travel minus the elastic shear displacement
/// |Fs|/(ksA).
#[test]
fn t11_smooth_joint_dilation() {
    let p = joint_params(30f64.to_radians().tan(), 10.0);
    let (kna, ksa) = (kn_bar() * area(), ks_bar() * area());
    let nj = Vec3::new(1.0, 2.0, 2.0) / 3.0; // any joint normal
    let t = Vec3::new(2.0, 1.0, -2.0) / 3.0; // a unit direction in the joint plane
    let mut s = JointState::install(nj, Vec3::ZERO, false);
    // close the joint by 2 µm: Fn0 = knA·2 µm
    let out = smooth_joint::update(-nj * 2e-6, &p, &mut s);
    let fn0 = kna * 2e-6;
    assert_rel(out.normal, fn0, 1e-9, "Fn0");
    assert!(out.broke.is_none() && out.slip_energy == 0.0);
    // one slipping step
    let d = 5e-6;
    let out = smooth_joint::update(t * d, &p, &mut s);
    let mu = p.fric;
    let ds = d - mu * fn0 / ksa;
    assert!(ds > 0.0);
    assert_rel(s.slip, ds, 1e-9, "slip of the first step");
    assert_rel(out.normal, fn0 + kna * p.tan_da * ds, 1e-9, "dilated Fn");
    assert_vec_rel(out.shear, -t * (mu * fn0), 1e-9, "shear at μFn");
    assert_rel(out.slip_energy, mu * fn0 * ds, 1e-9, "slip energy");
    // many more steps
    let steps = 200;
    let d = 2e-7;
    for _ in 0..steps {
        smooth_joint::update(t * d, &p, &mut s);
    }
    let travel = 5e-6 + d * steps as f64;
    let total_slip = travel - s.shear.length() / ksa;
    assert_rel(s.slip, total_slip, 1e-9, "total slip");
    assert_rel(
        s.normal_elastic - fn0,
        kna * p.tan_da * total_slip,
        1e-9,
        "dilation",
    );
    assert!(s.shear.length() <= mu * s.normal_elastic);
    // without dilation the same slide leaves Fn unchanged
    let p0 = joint_params(p.fric, 0.0);
    let mut s0 = JointState::install(nj, Vec3::ZERO, false);
    smooth_joint::update(-nj * 2e-6, &p0, &mut s0);
    for _ in 0..steps {
        smooth_joint::update(t * d, &p0, &mut s0);
    }
    assert_rel(s0.normal_elastic, fn0, 1e-12, "no dilation");
}

/// T13 on the model: a joint whose normal is 45° from the contact normal x. Sliding along the
/// joint slides at μ times the *joint* normal force and never changes that force (no
/// climbing), although the same motion closes the contact along x by d/√2 per step.
#[test]
fn t13_joint_at_45_degrees_model() {
    let p = joint_params(0.5, 0.0);
    let (kna, ksa) = (kn_bar() * area(), ks_bar() * area());
    let nj = Vec3::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0);
    let t = Vec3::new(-FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0);
    let mut s = JointState::install(nj, Vec3::ZERO, false);
    smooth_joint::update(-nj * 4e-6, &p, &mut s);
    let fn0 = kna * 4e-6;
    assert_rel(s.normal_elastic, fn0, 1e-9, "joint normal force");
    let d = 1.1e-7;
    let stick = first_step(0.5 * fn0 / ksa, d); // steps until the Coulomb limit
    let mut sliding = 0;
    for k in 1..=stick + 50 {
        let out = smooth_joint::update(t * d, &p, &mut s);
        assert_rel(out.normal, fn0, 1e-12, "no climbing");
        if k < stick {
            assert_vec_rel(out.shear, -t * (ksa * d * k as f64), 1e-9, "elastic shear");
            assert_eq!(out.slip_energy, 0.0);
        } else {
            assert_vec_rel(out.shear, -t * (0.5 * fn0), 1e-9, "sliding at μFn");
            sliding += 1;
        }
        // the force on ball 2 stays in the plane spanned by nj and t; along the contact normal
        // x it has the joint's components only
        let f = nj * out.normal + out.shear;
        assert!(f.z == 0.0);
    }
    assert_eq!(sliding, 51);
    let travel = d * (stick + 50) as f64;
    assert_rel(s.slip, travel - 0.5 * fn0 / ksa, 1e-9, "slip");
    // a linear contact along x would have been pushed in by travel/√2
    assert!(travel * FRAC_1_SQRT_2 > 1e-6);
}

/// T13 through a World: ball 0 fixed, ball 1 first pressed onto the 45° joint, then driven
/// along the joint plane (which moves it 7 µm closer to ball 0 along the contact normal).
/// The joint normal force stays constant to 1e-12 (no climbing), the joint slides at μ times it,
/// the pair force is Fn n̂j + Fs, the torques are the lever-arm torques of that force about the
/// contact point, and the slip energy is μFn times the slip.
/// The 45° joint of T13 (μ = 0.5, unbonded): its normal n̂j, in-plane direction t, kn A, ks A
/// and the normal force Fn0 after the pressing.
struct Joint45 {
    nj: Vec3,
    t: Vec3,
    kna: f64,
    ksa: f64,
    fn0: f64,
}

/// A pair on the 45° joint with step constants `step` (fixed time step `dt`), ball 1 pressed
/// along −n̂j by 400 steps of 10 nm (checked: Fn = kn A · 4 µm to 1e-9).
fn pressed_45_degree_joint(step: StepParams, dt: f64) -> (World, Joint45) {
    let nj = Vec3::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0);
    let j = Joint45 {
        nj,
        t: Vec3::new(-FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0),
        kna: kn_bar() * area(),
        ksa: ks_bar() * area(),
        fn0: kn_bar() * area() * 4e-6,
    };
    let mut w = joint_pair(step, joint_params(0.5, 0.0), nj, false);
    w.particles.vel[1] = -nj * (1e-8 / dt);
    w.run(400).unwrap();
    assert_rel(
        w.contacts.joints[0].state.normal_elastic,
        j.fn0,
        1e-9,
        "joint normal force",
    );
    (w, j)
}

#[test]
fn t13_joint_at_45_degrees_world() {
    let dt = 1e-8;
    let (
        mut w,
        Joint45 {
            t, ksa, fn0, nj, ..
        },
    ) = pressed_45_degree_joint(undamped(dt), dt);
    // slide along t: 500 steps of 20 nm (the Coulomb limit is reached after 6 µm)
    let d = 2e-8;
    w.particles.vel[1] = t * (d / dt);
    let slip0 = w.energy.slip;
    let steps = 500u64;
    let x0 = w.particles.pos[1];
    for _ in 0..steps {
        w.step().unwrap();
        let j = &w.contacts.joints[0].state;
        assert_rel(j.normal_elastic, fn0, 1e-12, "no climbing");
    }
    let j = w.contacts.joints[0].state;
    assert_vec_rel(j.shear, -t * (0.5 * fn0), 1e-9, "sliding at μFn");
    let approach = (w.particles.pos[1] - x0).dot(-Vec3::X);
    assert!(approach > 7e-6, "the centres approached by {approach}");
    // pair force and lever-arm torques
    let f = w.contacts.pairs.force[0];
    assert_vec_rel(f, nj * fn0 - t * (0.5 * fn0), 1e-9, "pair force");
    let (x0, x1) = (w.particles.pos[0], w.particles.pos[1]);
    let xc = 0.5 * (x0 + x1); // equal radii: the contact point is the midpoint
    assert_vec_rel(
        w.particles.torque[1],
        (xc - x1).cross(f),
        1e-9,
        "torque on ball 1",
    );
    assert_vec_rel(
        w.particles.torque[0],
        (xc - x0).cross(-f),
        1e-9,
        "torque on ball 0",
    );
    let slip = d * steps as f64 - 0.5 * fn0 / ksa;
    assert_rel(j.slip, slip, 1e-9, "slip");
    assert_rel(w.energy.slip - slip0, 0.5 * fn0 * slip, 1e-9, "slip energy");
}

/// The two smooth-joint kinematics (physics.md §5.3 steps 1 and 6) on the pressed 45° joint of
/// `t13_joint_at_45_degrees_world`, with both centres held and ball 1 spinning about z at ω.
/// The contact point of ball 1 moves by Δu = −ω ẑ × (lb n̂)Δt per step (lb = half the centre
/// distance, n̂ the contact normal, about −ωR·ŷΔt), which both closes the joint and shears it
/// along t = (−x̂ + ŷ)/√2.
/// * Contact point: after N steps, Fn = Fn0 − knA·NΔu·n̂j and Fs = −ksA·NΔu_s (Δu_s the part of
///   Δu in the joint plane), and the torques are the lever-arm torques of the pair force.
/// * Translational: the spin is not seen (Fn = Fn0, Fs = 0) and the joint exerts no torque.
#[test]
fn joint_kinematics_contact_point_and_translational() {
    let dt = 1e-8;
    for kinematics in [
        JointKinematics::ContactPoint,
        JointKinematics::Translational,
    ] {
        let step = StepParams {
            joint_kinematics: kinematics,
            ..undamped(dt)
        };
        // pressed along −n̂j by 4 µm, as in T13 (the same in both kinematics)
        let (
            mut w,
            Joint45 {
                nj,
                t,
                kna,
                ksa,
                fn0,
            },
        ) = pressed_45_degree_joint(step, dt);
        // spin ball 1: ωR·Δt = 1 nm per step, 1000 steps (the in-plane travel, 0.71 µm, stays
        // below the μFn/(ksA) = 6 µm where the joint would slip)
        w.particles.vel[1] = Vec3::ZERO;
        let omega = 1e-9 / (R * dt);
        w.particles.angvel[1] = Vec3::Z * omega;
        let steps = 1000u64;
        w.run(steps).unwrap();
        let j = w.contacts.joints[0].state;
        let f = w.contacts.pairs.force[0];
        match kinematics {
            JointKinematics::ContactPoint => {
                // the pressing moved ball 1 by −4 µm n̂j, so use the held geometry exactly:
                // contact-point travel per step −ω ẑ × (lb n) Δt, lb = R + gap/2
                let (x0, x1) = (w.particles.pos[0], w.particles.pos[1]);
                let n = (x1 - x0).normalize();
                let lb = 0.5 * (x1 - x0).length();
                let du = -(Vec3::Z * omega * lb).cross(n) * dt * steps as f64;
                let (dn, ds) = (du.dot(nj), du - nj * du.dot(nj));
                assert!(
                    dn < 0.0 && ds.dot(t) < 0.0,
                    "the spin closes and shears the joint"
                );
                assert_rel(j.normal_elastic, fn0 - kna * dn, 1e-9, "Fn after the spin");
                assert_vec_rel(j.shear, -ds * ksa, 1e-9, "Fs after the spin");
                let xc = 0.5 * (x0 + x1);
                assert_vec_rel(w.particles.torque[1], (xc - x1).cross(f), 1e-9, "torque 1");
                assert_vec_rel(w.particles.torque[0], (xc - x0).cross(-f), 1e-9, "torque 0");
            }
            JointKinematics::Translational => {
                assert_rel(j.normal_elastic, fn0, 1e-12, "Fn unchanged by the spin");
                // (round-off of the pressing along −n̂j only)
                assert!(
                    j.shear.length() < 1e-12 * fn0,
                    "no shear from the spin: {}",
                    j.shear
                );
                assert_vec_rel(f, nj * fn0, 1e-12, "pair force along the joint normal");
                assert_eq!(w.particles.torque[0], Vec3::ZERO, "no torque on ball 0");
                assert_eq!(w.particles.torque[1], Vec3::ZERO, "no torque on ball 1");
            }
        }
    }
}

/// `World::springs` lists a closed joint with kn A, ks A along the joint normal, and nothing
/// for a joint that is open and unbonded.
#[test]
fn springs_of_a_joint_follow_its_normal() {
    let dt = 1e-8;
    let nj = Vec3::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0);
    let p = joint_params(0.5, 0.0);
    let mut w = joint_pair(undamped(dt), p, nj, false);
    w.particles.vel[1] = -nj * (1e-8 / dt);
    w.run(10).unwrap();
    let s = w.springs();
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].direction, nj);
    assert_rel(s[0].kn, kn_bar() * area(), 1e-12, "kn A");
    assert_rel(s[0].ks, ks_bar() * area(), 1e-12, "ks A");
    assert_vec_rel(
        s[0].branch,
        w.particles.pos[1] - w.particles.pos[0],
        1e-15,
        "branch",
    );
    w.particles.vel[1] = nj * (1e-8 / dt);
    w.run(20).unwrap();
    assert!(
        w.springs().is_empty(),
        "an open unbonded joint carries nothing"
    );
}

/// A bonded joint at 45° pulled apart along its normal breaks in tension at σcA; the event
/// names the joint normal as the crack plane, with the pre-break forces and the energy
/// ½Fn²/(knA). A second joint sheared along its plane under compression breaks in shear at
/// (c + σn tan φ)A and slides on at μFn in the same step.
#[test]
fn world_joint_breaks_in_tension_and_shear() {
    let dt = 1e-8;
    let nj = Vec3::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0);
    let t = Vec3::new(0.0, 0.0, 1.0);
    let p = joint_params(0.5, 0.0);
    let (kna, ksa) = (kn_bar() * area(), ks_bar() * area());
    let bonded_pair = || {
        let w = joint_pair(undamped(dt), p, nj, true);
        assert_eq!(w.contacts.joints_installed, 1);
        w
    };
    let mut w = bonded_pair();
    w.particles.vel[1] = nj * (1e-8 / dt);
    let e = loop {
        w.step().unwrap();
        if let Some(e) = w.take_events().pop() {
            break e;
        }
        assert!(w.step_count() < 100_000);
    };
    let steps = first_step(PB_TEN / kn_bar(), 1e-8);
    assert_eq!(e.step, steps);
    assert_eq!(
        (e.kind, e.mode),
        (BondKind::SmoothJoint, BreakMode::Tensile)
    );
    assert_eq!(e.normal, nj);
    assert_rel(e.area, area(), 1e-12, "area");
    let f_break = kna * 1e-8 * steps as f64;
    assert_rel(-e.normal_force, f_break, 1e-9, "break load");
    assert!(e.shear_force.length() < 1e-12 * f_break);
    assert_rel(
        e.released_energy,
        f_break * f_break / (2.0 * kna),
        1e-9,
        "energy",
    );
    assert_eq!(w.contacts.pairs.force[0], Vec3::ZERO);
    let j = &w.contacts.joints[0].state;
    assert!(!j.bonded && j.broken == Some(BreakMode::Tensile));

    // shear under 10 MPa joint compression
    let mut w = bonded_pair();
    let close = 10e6 / kn_bar() / 1000.0;
    w.particles.vel[1] = -nj * (close / dt);
    w.run(1000).unwrap();
    let fn0 = w.contacts.joints[0].state.normal_elastic;
    assert_rel(fn0, 10e6 * area(), 1e-9, "joint compression");
    w.particles.vel[1] = t * (1e-8 / dt);
    let start = w.step_count();
    let e = loop {
        w.step().unwrap();
        if let Some(e) = w.take_events().pop() {
            break e;
        }
        assert!(w.step_count() < start + 100_000);
    };
    let tau_c = PB_COH + fn0 / area() * tan_fa();
    let steps = first_step(tau_c / ks_bar(), 1e-8);
    assert_eq!(e.step, start + steps);
    assert_eq!((e.kind, e.mode), (BondKind::SmoothJoint, BreakMode::Shear));
    let fs_break = ksa * 1e-8 * steps as f64;
    assert_vec_rel(e.shear_force, -t * fs_break, 1e-9, "break shear force");
    assert_rel(e.normal_force, fn0, 1e-12, "normal force at the break");
    let energy = 0.5 * (fn0 * fn0 / kna + fs_break * fs_break / ksa);
    assert_rel(e.released_energy, energy, 1e-9, "energy");
    // the same step continued unbonded: the joint slides at μFn
    let j = &w.contacts.joints[0].state;
    assert_vec_rel(j.shear, -t * (0.5 * fn0), 1e-9, "sliding after the break");
    assert_rel(
        j.slip,
        (fs_break - 0.5 * fn0) / ksa,
        1e-9,
        "slip of the break step",
    );
}

// ---------------------------------------------------------------------------------------------
// T12: frame rotation of a loaded bonded pair.

/// Rotate the two balls rigidly about z through their midpoint by `theta` per step for
/// `steps` steps: positions on exact circles (velocity = chord/Δt) and spin sin θ/Δt, so the
/// contact point has no relative shear motion and no relative rotation.
fn rotate_rigidly_about_z(w: &mut World, centre: Vec3, theta: f64, steps: u64) {
    let dt = w.dt();
    let (s, c) = theta.sin_cos();
    for _ in 0..steps {
        for i in 0..w.particles.len() {
            let x = w.particles.pos[i];
            let r = x - centre;
            let turned = Vec3::new(c * r.x - s * r.y, s * r.x + c * r.y, r.z);
            let v = (turned - r) / dt;
            w.particles.vel[i] = Vec3::new(v.x, v.y, 0.0);
            w.particles.angvel[i] = Vec3::Z * (s / dt);
        }
        w.step().unwrap();
    }
}

/// A loaded bond (normal and shear force, twisting and bending moment) before and after a 90°
/// rigid rotation about z, which lies in the contact plane; returns (before, after, normal
/// before, normal after, spurious opening bound (m)).
fn rotated_loaded_pair(theta: f64) -> (BondState, BondState, Vec3, Vec3, f64) {
    let dt = 1e-7;
    let mut w = bonded_pair(dt, 0.5);
    // load: stretch and shear in the xy-plane, spins about all three axes
    w.particles.vel[1] = Vec3::new(0.5, 0.3, 0.0);
    w.particles.angvel[0] = Vec3::new(100.0, -50.0, 80.0);
    w.particles.angvel[1] = Vec3::new(-100.0, 70.0, -40.0);
    w.run(20).unwrap();
    w.particles.vel[1] = Vec3::ZERO;
    w.particles.angvel[0] = Vec3::ZERO;
    w.particles.angvel[1] = Vec3::ZERO;
    w.step().unwrap();
    let before = w.contacts.bonds[0].state;
    let (sigma, _) = parallel_bond::rim_stresses(&seed_bond(), &before);
    assert!(sigma > 0.1 * PB_TEN && sigma < 0.5 * PB_TEN, "σ̄ = {sigma}");
    let d = w.particles.pos[1] - w.particles.pos[0];
    assert_eq!(d.z, 0.0, "the pair lies in the xy-plane");
    let n0 = d.normalize();
    let centre = 0.5 * (w.particles.pos[0] + w.particles.pos[1]);
    let steps = (0.5 * PI / theta).round() as u64;
    rotate_rigidly_about_z(&mut w, centre, 0.5 * PI / steps as f64, steps);
    assert!(w.take_events().is_empty());
    let after = w.contacts.bonds[0].state;
    let n1 = (w.particles.pos[1] - w.particles.pos[0]).normalize();
    // the step's normal increment is measured along the end-of-step normal; over an exact
    // chord that gives a spurious opening of dist·(1 − cos θ) per step
    // (docs/models/parallel_bond.md, Restrictions)
    let opening_bound = steps as f64 * d.length() * (1.0 - (0.5 * PI / steps as f64).cos());
    (before, after, n0, n1, opening_bound)
}

/// T12: a loaded bonded pair rotated rigidly by 90° about an axis in the contact plane keeps
/// the magnitudes of its stored shear force, bending moment and twisting moment to 1e-9, and
/// the shear force and bending moment turn with the pair. The bond normal force changes only by
/// the second-order opening of the discrete kinematics, k̄nĀ·N·dist·(1 − cos θ) at most.
#[test]
fn t12_rigid_rotation_of_loaded_bond() {
    let (before, after, n0, n1, opening_bound) = rotated_loaded_pair(1e-4);
    assert!((n0.angle_between(n1) - 0.5 * PI).abs() < 1e-9);
    assert!(before.shear.length() > 0.1 && before.bend.length() > 1e-5);
    assert!(before.twist.abs() > 1e-5 && before.normal < -1.0);
    assert_rel(after.shear.length(), before.shear.length(), 1e-9, "|F̄s|");
    assert_rel(after.bend.length(), before.bend.length(), 1e-9, "|M̄b|");
    assert_rel(after.twist, before.twist, 1e-9, "M̄t");
    let rot = glam::DQuat::from_rotation_z(0.5 * PI);
    assert_vec_rel(
        after.shear,
        rot * before.shear,
        1e-9,
        "F̄s turned with the pair",
    );
    assert_vec_rel(
        after.bend,
        rot * before.bend,
        1e-9,
        "M̄b turned with the pair",
    );
    let change = (after.normal - before.normal).abs();
    assert!(
        change <= kn_bar() * area() * opening_bound * 1.000_001 + 1e-12,
        "F̄n changed by {change:e} N, more than the discretisation bound"
    );
}

/// T12, strict form: the bond normal force must also be kept to 1e-9 relative. Fails with the
/// current kinematics (step.rs projects the chord of a rigid rotation on the end-of-step normal,
/// which opens the bond by dist·(1 − cos θ) per step: about 0.14 N over 90° in 1e-4 rad steps);
/// enable it once the normal increment is the change of the centre distance.
#[test]
fn t12_rigid_rotation_keeps_bond_normal_force() {
    let (before, after, ..) = rotated_loaded_pair(1e-4);
    assert_rel(after.normal, before.normal, 1e-9, "F̄n");
}
