//! Faults name the step and the particle.

use super::common::*;
use gbdem_engine::{EngineError, Vec3};

#[test]
fn nan_velocity_is_reported_with_step_and_particle() {
    let mut w = compressed_box(5, 0.0, 0.5, 1);
    w.run(10).unwrap();
    w.particles.vel[37] = Vec3::new(f64::NAN, 0.0, 0.0);
    match w.step() {
        Err(EngineError::NonFinite { step, particle, .. }) => {
            assert_eq!(step, 11);
            assert_eq!(particle, 37);
        }
        other => panic!("expected a NonFinite fault, got {other:?}"),
    }
}

#[test]
fn particle_leaving_the_domain_is_reported() {
    let mut w = compressed_box(5, 0.0, 0.5, 1);
    w.prepare().unwrap();
    w.particles.set_fixed_velocity(12, true);
    w.particles.vel[12] = Vec3::new(0.0, 0.0, 1e4);
    let err = w.run(1000).unwrap_err();
    match err {
        EngineError::LeftDomain { particle, step, .. } => {
            assert_eq!(particle, 12);
            assert!(step > 1 && step < 1000);
            assert!(err.to_string().contains("particle 12"));
        }
        other => panic!("expected LeftDomain, got {other:?}"),
    }
}
