//! Specimens: making one from a model, checking a model before genesis, the specimen folder
//! (`specimen.gbdem`, `material.toml`, `summary.json`, `specimen.vtu`, `specimen.png`) and
//! loading a specimen back.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gbdem_specimen::grains::Tessellation;
use gbdem_specimen::{Specimen, Vessel, make_specimen};

use crate::error::{input, specimen_error};
use crate::folder::{version, write_json};
use crate::model::Model;
use crate::observe::Observer;
use crate::summary::{MineralGrains, SpecimenSummary};

/// File name of the specimen checkpoint inside a specimen folder.
pub const SPECIMEN_FILE: &str = "specimen.gbdem";
/// Checkpoint kind of a specimen.
pub const SPECIMEN_KIND: &str = "specimen-v2";

/// The checks of `model` that need no packing (imported grain cells cover the vessel), for
/// the main vessel or the Brazilian disc (`disc`): run before any output folder is made.
pub fn check(model: &Model, disc: bool) -> Result<()> {
    let c = &model.config;
    let vessel = if disc { c.brazilian_disc } else { c.vessel };
    gbdem_specimen::gbm::check_before_genesis(&c.gbm, &vessel, c.packing.diameter_min)
        .map_err(specimen_error)
}

/// Build the specimen of `model`: the main vessel, or the Brazilian disc (`disc`). Packing
/// warnings go to `observer`.
pub fn build(model: &Model, disc: bool, observer: &dyn Observer) -> Result<Specimen> {
    let c = &model.config;
    let vessel: Vessel = if disc { c.brazilian_disc } else { c.vessel };
    let s = make_specimen(&vessel, &c.packing, &c.gbm, c.platen, &c.engine, model.seed)
        .map_err(specimen_error)?;
    for w in s.packing.warnings() {
        observer.warning(&w.to_string());
    }
    Ok(s)
}

/// Load a specimen written by [`write_folder`] from its folder (or the file itself).
pub fn load(path: &Path) -> Result<Specimen> {
    let file: PathBuf = if path.is_dir() {
        path.join(SPECIMEN_FILE)
    } else {
        path.to_path_buf()
    };
    if !file.exists() {
        return Err(input(format!(
            "{}: no specimen here (expected {SPECIMEN_FILE} made by `gbdem specimen`)",
            path.display()
        )));
    }
    let mut s: Specimen =
        gbdem_output::checkpoint::load(&file, SPECIMEN_KIND).map_err(|e| input(format!("{e}")))?;
    s.check_loaded().map_err(|e| {
        crate::state::inconsistent_file(
            &file,
            &e,
            "make the specimen again with `gbdem specimen`, or use the gbdem that wrote it",
        )
    })?;
    Ok(s)
}

/// The affine (Voigt) estimate of the specimen's moduli from its load-carrying springs in
/// the vessel volume (`gbdem_analysis::elastic`): an upper bound on the E a test can measure.
fn affine_moduli(s: &Specimen) -> Option<gbdem_analysis::elastic::AffineModuli> {
    let springs: Vec<gbdem_analysis::elastic::SpringInput> = s
        .world
        .springs()
        .iter()
        .map(|k| gbdem_analysis::elastic::SpringInput {
            branch: k.branch.to_array(),
            direction: k.direction.to_array(),
            kn: k.kn,
            ks: k.ks,
        })
        .collect();
    gbdem_analysis::elastic::affine_moduli(&springs, s.vessel.volume()).ok()
}

/// The summary of a specimen of `model`.
pub fn summary(s: &Specimen, model: &Model) -> SpecimenSummary {
    let names = model.config.mineral_names();
    let stats = &s.gbm.grains;
    let mut out = SpecimenSummary::default();
    for (k, m) in stats.minerals.iter().enumerate() {
        let name = names.get(k).cloned().unwrap_or_else(|| m.name.clone());
        out.mineral_fractions
            .insert(name.clone(), m.achieved_fraction);
        out.grains_per_mineral
            .insert(name.clone(), m.grain_count as u64);
        out.mineral_grains.insert(
            name,
            MineralGrains {
                target_fraction: m.target_fraction,
                grains: m.grain_count as u64,
                particles: m.particle_count as u64,
                mean_grain_diameter_mm: m.mean_equivalent_diameter * 1e3,
                min_grain_diameter_mm: m.min_equivalent_diameter * 1e3,
                max_grain_diameter_mm: m.max_equivalent_diameter * 1e3,
            },
        );
    }
    let affine = affine_moduli(s);
    let c = &model.config;
    let imported = c.gbm.grains.imported.as_ref();
    SpecimenSummary {
        particles: s.world.particles.len() as u64,
        porosity: s.packing.porosity,
        affine_young_gpa: affine.map(|m| m.young * 1e-9),
        affine_poisson: affine.map(|m| m.poisson),
        coordination_number: s.packing.coordination_number,
        grains: stats.grain_count as u64,
        grains_joined: s.grains.grain_mineral.len() as u64,
        tessellation: match c.gbm.grains.tessellation {
            Tessellation::Laguerre => "laguerre",
            Tessellation::Voronoi => "voronoi",
            Tessellation::Imported => "file",
        }
        .into(),
        tessellation_file: imported.map(|i| i.cells.source.clone()),
        tessellation_cells: imported.map(|i| i.cells.cells.len() as u64),
        tessellation_voxels: imported
            .and_then(|i| i.cells.voxels.as_ref())
            .map(|m| m.dims),
        tessellation_voxel_mm: imported
            .and_then(|i| i.cells.voxels.as_ref())
            .map(|m| (m.voxel * 1e3).to_array()),
        mean_particles_per_grain: stats.mean_particles_per_grain,
        parallel_bonds: s.gbm.parallel_bonds as u64,
        smooth_joints: s.gbm.smooth_joints as u64,
        flat_joints: s.gbm.flat_joints as u64,
        flat_joints_gapped: s.gbm.flat_joints_gapped as u64,
        flat_joints_slit: s.gbm.flat_joints_slit as u64,
        flat_joint_bonded_elements: s.world.contacts.flat_elements_installed as u64,
        intra_grain_bonds: s.gbm.intra_bonds as u64,
        grain_boundary_bonds: s.gbm.boundary_bonds as u64,
        genesis: s.packing.summary(),
        seed: s.seed,
        ..out
    }
}

/// Write a specimen folder: checkpoint, material file, summary (with the genesis'
/// `wall_seconds`), VTU and picture.
pub fn write_folder(dir: &Path, s: &Specimen, model: &Model, wall_seconds: f64) -> Result<()> {
    gbdem_output::atomic::write_atomic(dir.join("material.toml"), model.text.as_bytes())?;
    gbdem_output::checkpoint::save(dir.join(SPECIMEN_FILE), SPECIMEN_KIND, version(), s)
        .context("writing the specimen")?;
    let summary = SpecimenSummary {
        wall_seconds: Some(wall_seconds),
        threads: Some(rayon::current_num_threads() as u64),
        gbdem_version: Some(version().into()),
        ..summary(s, model)
    };
    write_json(&dir.join(crate::summary::SUMMARY_FILE), &summary)?;
    crate::report::specimen::write_specimen_vtu(dir.join("specimen.vtu"), s)?;
    let names = model.config.mineral_names();
    crate::report::specimen::write_specimen_picture(
        dir.join("specimen.png"),
        s,
        &names,
        &model.config.mineral_colors,
        &format!("{}: section y = 0, coloured by mineral", model.config.name),
    )?;
    Ok(())
}
