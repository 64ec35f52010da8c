//! Energy closure (physics.md §10.2): the work done by the walls equals the change of kinetic
//! and strain energy plus what damping and friction dissipated.

use super::common::*;

fn closure_error(fric: f64, damping: f64) -> (f64, gbdem_engine::EnergyLedger) {
    // a polydisperse lattice without initial overlaps, squeezed by six walls at 2 m/s
    let mut w = lattice_box(10, 1.0, 2.0, fric, 9);
    w.params.local_damping = damping;
    w.prepare().unwrap();
    let s0 = w.energy_state();
    run_in_pool(&mut w, 5000, 2);
    assert!(w.active_contacts() > 2000, "the packing must be compressed");
    let s = w.energy_state();
    let e = w.energy;
    let stored = s.kinetic + s.strain() - s0.kinetic - s0.strain();
    let out = stored + e.damping + e.slip + e.bond_break;
    let input = e.boundary_work + e.body_work;
    assert!(input > 0.0);
    ((out - input).abs() / input, e)
}

#[test]
fn energy_closes_without_dissipation() {
    let (err, _) = closure_error(0.0, 0.0);
    assert!(err < 2e-3, "closure error {err:.2e}");
}

#[test]
fn energy_closes_with_damping_and_friction() {
    let (err, e) = closure_error(0.5, 0.7);
    assert!(err < 5e-3, "closure error {err:.2e}");
    assert!(e.damping > 0.0 && e.slip > 0.0);
}
