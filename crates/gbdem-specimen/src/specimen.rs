//! A specimen: the cemented world plus what the lab tests and analyses need to know about it.

use gbdem_engine::{LinearMaterial, StepParams, TimeStepMode, World};
use gbdem_units::{Bound, KeyError, Mm, at_most_key, check, positive};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::SpecimenError;
use crate::gbm::{GbmModel, GbmReport, GrainMap, assemble, check_before_genesis};
use crate::packing::{PackingParams, PackingReport, make_packing};
use crate::vessel::Vessel;

/// `[engine]`: time stepping and contact detection of a specimen's runs, read straight from
/// the material file's keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct EngineSettings {
    /// Local damping α of the tests, in [0, 1); default 0.7 (ambiguity 7).
    pub damping: f64,
    /// Time-step safety factor, in (0, 1]; default 0.8.
    pub timestep_safety: f64,
    /// Neighbour-list skin (mm), > 0 and at most `particles.diameter_max_mm`; default 0.03.
    pub skin_mm: Mm,
}

impl Default for EngineSettings {
    fn default() -> Self {
        Self {
            damping: 0.7,
            timestep_safety: gbdem_engine::params::DEFAULT_TIMESTEP_SAFETY,
            skin_mm: Mm(0.03),
        }
    }
}

impl EngineSettings {
    /// Check every key; `diameter_max_mm` is `particles.diameter_max_mm`, the bound of the
    /// skin.
    pub fn validate(&self, diameter_max_mm: f64) -> Result<(), KeyError> {
        check(
            "engine.damping",
            self.damping,
            Bound::Closed(0.0),
            Bound::Open(1.0),
        )?;
        check(
            "engine.timestep_safety",
            self.timestep_safety,
            Bound::Open(0.0),
            Bound::Closed(1.0),
        )?;
        positive("engine.skin_mm", self.skin_mm.value())?;
        at_most_key(
            "engine.skin_mm",
            self.skin_mm.value(),
            "particles.diameter_max_mm",
            diameter_max_mm,
        )
    }
}

/// A generated, cemented specimen.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Specimen {
    /// The world: particles, vessel walls (bottom, top, then lateral walls), contacts, bonds.
    pub world: World,
    /// The vessel it was made in.
    pub vessel: Vessel,
    /// Grain and mineral of every particle.
    pub grains: GrainMap,
    /// Genesis report.
    pub packing: PackingReport,
    /// Grain and bond report.
    pub gbm: GbmReport,
    /// Seed it was made from.
    pub seed: u64,
    /// Number of bonds (parallel bonds + bonded joints + bonded flat-joint elements) of each
    /// particle at installation, for the damage index (saturates at 65 535).
    pub initial_bonds: Vec<u16>,
}

/// Check the parts a specimen hands on to a lab run, read from a file: the world
/// ([`World::check_loaded`], which also rebuilds its pair index), the grain map
/// ([`GrainMap::check_loaded`]) and one installed-bond count per particle.
pub fn check_loaded_parts(
    world: &mut World,
    grains: &GrainMap,
    initial_bonds: &[u16],
) -> Result<(), String> {
    world.check_loaded().map_err(|e| e.to_string())?;
    let n = world.particles.len();
    grains.check_loaded(n)?;
    if initial_bonds.len() != n {
        return Err(format!(
            "{} installed-bond counts for {n} particles",
            initial_bonds.len()
        ));
    }
    Ok(())
}

impl Specimen {
    /// Check a specimen read from a file (see [`World::check_loaded`] and
    /// [`GrainMap::check_loaded`]): also one installed-bond count per particle and the two
    /// platens among the walls. The error text names the broken array.
    pub fn check_loaded(&mut self) -> Result<(), String> {
        check_loaded_parts(&mut self.world, &self.grains, &self.initial_bonds)?;
        if self.world.walls.len() < 2 {
            return Err(format!(
                "{} walls: the two platens are missing",
                self.world.walls.len()
            ));
        }
        Ok(())
    }
}

/// Make a specimen: packing genesis in `vessel`, grains and cementation with `model`, the
/// platen material on the vessel walls, and the engine settings for the runs that follow.
pub fn make_specimen(
    vessel: &Vessel,
    packing: &PackingParams,
    model: &GbmModel,
    platen: LinearMaterial,
    engine: &EngineSettings,
    seed: u64,
) -> Result<Specimen, SpecimenError> {
    model.validate()?;
    check_before_genesis(model, vessel, packing.diameter_min)?;
    let (mut world, packing_report) = make_packing(vessel, packing, seed)?;
    for w in &mut world.walls {
        w.material = platen;
    }
    world.params = StepParams {
        timestep: TimeStepMode::Auto {
            safety: engine.timestep_safety,
        },
        local_damping: engine.damping,
        skin: engine.skin_mm.m(),
        joint_kinematics: model.interface.joint_kinematics,
        ..world.params.clone()
    };
    world.invalidate();
    let (gbm, grains) = assemble(&mut world, vessel, model, seed)?;
    // u16 keeps old specimen files readable; a particle would need over 65 535 bonds (a
    // diameter ratio of several hundred) to reach the cap, where the count saturates
    let mut initial_bonds = vec![0u16; world.particles.len()];
    let mut add = |i: u32, n: u16| {
        let c = &mut initial_bonds[i as usize];
        *c = c.saturating_add(n);
    };
    for b in &world.contacts.bonds {
        add(b.i, 1);
        add(b.j, 1);
    }
    for j in world.contacts.joints.iter().filter(|j| j.installed_bonded) {
        add(j.i, 1);
        add(j.j, 1);
    }
    // a flat joint counts its bonded elements: each one breaks as one crack
    for f in &world.contacts.flat_joints {
        add(f.i, f.installed_bonded);
        add(f.j, f.installed_bonded);
    }
    Ok(Specimen {
        world,
        vessel: *vessel,
        grains,
        packing: packing_report,
        gbm,
        seed,
        initial_bonds,
    })
}
