//! The benchmark packing of `gbdem bench`: N particles (diameters 0.96–1.92 mm) in a cube,
//! made by the standard genesis and lightly compressed (0.1 MPa) so that every particle has
//! contacts; optionally every contact bonded (parallel bonds, smooth joints or flat joints).

use gbdem_engine::models::flat_joint::{FlatJointInit, FlatJointParams};
use gbdem_engine::models::parallel_bond::BondParams;
use gbdem_engine::models::smooth_joint::JointParams;
use gbdem_engine::{BondSpec, LinearMaterial, World};
use rand::RngExt;

use crate::error::SpecimenError;
use crate::packing::{PackingParams, make_packing};
use crate::vessel::Vessel;

/// Contact model of the benchmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BenchModel {
    /// Unbonded linear contacts (μ = 0.5).
    Linear,
    /// Every contact with a parallel bond (seed-paper clay parameters).
    Bonded,
    /// Every contact bonded; this fraction of them smooth joints instead of parallel bonds.
    BondedWithJoints(f64),
    /// Every contact a bonded flat joint of N_r × N_α elements (the same clay parameters, the
    /// modulus of linear + bond).
    FlatJoints(u8, u8),
}

impl BenchModel {
    /// Name used in the bench output.
    pub fn name(&self) -> String {
        match self {
            BenchModel::Linear => "linear".into(),
            BenchModel::Bonded => "parallel-bond".into(),
            BenchModel::BondedWithJoints(f) => format!("parallel-bond+smooth-joint({f})"),
            BenchModel::FlatJoints(nr, nal) => format!("flat-joint({nr}x{nal})"),
        }
    }
}

/// Build the benchmark world of about `particles` particles.
pub fn bench_world(particles: usize, model: BenchModel, seed: u64) -> Result<World, SpecimenError> {
    let params = PackingParams {
        contact_emod: 1.1e9,
        contact_kratio: 3.0,
        wall_emod: 1.1e9,
        ..PackingParams::default()
    };
    let mean_volume = params.mean_particle_volume();
    let side = (particles as f64 * mean_volume / (1.0 - params.genesis.porosity)).cbrt();
    let vessel = Vessel::Prism {
        width: side,
        depth: side,
        height: side,
    };
    let (mut world, _) = make_packing(&vessel, &params, seed)?;
    world.materials.set(0, LinearMaterial::new(1.1e9, 3.0, 0.5));
    // the lab tests' neighbour-list skin (`engine.skin_mm` default 0.03 mm), not genesis' wider one
    world.params.skin = crate::specimen::EngineSettings::default().skin_mm.m();
    world.invalidate();
    match model {
        BenchModel::Linear => {}
        BenchModel::FlatJoints(nr, nal) => {
            let p = world.particles.clone();
            world.install_bonds(0.0, |c, _| {
                let (r1, r2) = (p.radius[c.i as usize], p.radius[c.j as usize]);
                Some(BondSpec::Flat {
                    params: FlatJointParams::from_deformability(
                        2.2e9, 3.0, 1.0, r1, r2, nr, nal, 7e6, 5e6, 15.0, 0.5,
                    ),
                    init: FlatJointInit::Bonded,
                })
            })?;
        }
        BenchModel::Bonded | BenchModel::BondedWithJoints(_) => {
            let joint_fraction = match model {
                BenchModel::BondedWithJoints(f) => f,
                _ => 0.0,
            };
            let p = world.particles.clone();
            world.install_bonds(0.0, |c, rng| {
                let (r1, r2) = (p.radius[c.i as usize], p.radius[c.j as usize]);
                if joint_fraction > 0.0 && rng.random::<f64>() < joint_fraction {
                    let kn = 1.5e9 / (r1 + r2);
                    Some(BondSpec::Joint {
                        params: JointParams {
                            kn,
                            ks: kn / 3.0,
                            radius: r1.min(r2),
                            ten: 3.8e6,
                            coh: 3.5e6,
                            tan_fa: 33f64.to_radians().tan(),
                            fric: 33f64.to_radians().tan(),
                            tan_da: 0.0,
                        },
                        normal: c.normal,
                        bonded: true,
                    })
                } else {
                    Some(BondSpec::Parallel(BondParams::from_deformability(
                        1.1e9, 3.0, 1.0, r1, r2, 7e6, 5e6, 15.0, 1.0,
                    )))
                }
            })?;
        }
    }
    Ok(world)
}
