//! ParaView snapshots of a run: particles (with radius, grain, mineral and damage) as a `.vtu`
//! point cloud and the cracks formed so far as discs in a `.vtp`, tied together by a `.pvd`.

use std::path::Path;

use gbdem_engine::{BreakMode, Vec3};
use gbdem_lab::{CrackPlace, CrackRecord};

use crate::report::MM;
use gbdem_output::IoError;
use gbdem_output::vtk::{PvdCollection, VtkDiscs, VtkPointCloud};

/// Particles of a snapshot (mm inside).
pub struct ParticleFrame<'a> {
    /// Centres (m).
    pub positions: &'a [Vec3],
    /// Radii (m).
    pub radii: &'a [f64],
    /// Grain id of each particle.
    pub grains: &'a [u32],
    /// Mineral id of each particle.
    pub minerals: &'a [u8],
    /// Damage index (0–1) of each particle.
    pub damage: &'a [f64],
}

/// Write the particles of a frame as a `.vtu` (points in mm, `radius_mm`, `grain`, `mineral`,
/// `damage`).
pub fn write_particles(path: impl AsRef<Path>, f: &ParticleFrame) -> Result<(), IoError> {
    let pts: Vec<[f64; 3]> = f.positions.iter().map(|p| (*p * MM).to_array()).collect();
    let r: Vec<f64> = f.radii.iter().map(|r| r * MM).collect();
    let g: Vec<i32> = f.grains.iter().map(|&g| g as i32).collect();
    let m: Vec<i32> = f.minerals.iter().map(|&m| m as i32).collect();
    VtkPointCloud::new(&pts)
        .scalar_f64("radius_mm", &r)
        .scalar_i32("grain", &g)
        .scalar_i32("mineral", &m)
        .scalar_f64("damage", f.damage)
        .write(path)
}

/// Write cracks as discs (`.vtp`, mm) with `mode` (0 tensile, 1 shear), `location` (0 intra,
/// 1 inter), `step`, `mineral1`, `mineral2` and `energy_j`.
pub fn write_crack_discs(path: impl AsRef<Path>, cracks: &[&CrackRecord]) -> Result<(), IoError> {
    let c: Vec<[f64; 3]> = cracks
        .iter()
        .map(|k| (k.event.position * MM).to_array())
        .collect();
    let n: Vec<[f64; 3]> = cracks.iter().map(|k| k.event.normal.to_array()).collect();
    let r: Vec<f64> = cracks.iter().map(|k| k.event.radius * MM).collect();
    let mode: Vec<i32> = cracks
        .iter()
        .map(|k| (k.event.mode == BreakMode::Shear) as i32)
        .collect();
    let loc: Vec<i32> = cracks
        .iter()
        .map(|k| (k.place == CrackPlace::Inter) as i32)
        .collect();
    let step: Vec<f64> = cracks.iter().map(|k| k.event.step as f64).collect();
    let m1: Vec<i32> = cracks.iter().map(|k| k.minerals[0] as i32).collect();
    let m2: Vec<i32> = cracks.iter().map(|k| k.minerals[1] as i32).collect();
    let e: Vec<f64> = cracks.iter().map(|k| k.event.released_energy).collect();
    VtkDiscs::new(&c, &n, &r)
        .scalar_i32("mode", &mode)
        .scalar_i32("location", &loc)
        .scalar_f64("step", &step)
        .scalar_i32("mineral1", &m1)
        .scalar_i32("mineral2", &m2)
        .scalar_f64("energy_j", &e)
        .write(path)
}

/// One snapshot of a series.
pub struct SnapshotEntry {
    /// Label of the moment ("start", "sigma_ci", "sigma_cd", "peak", "end").
    pub label: String,
    /// Axial strain at the snapshot (the `.pvd` time value).
    pub strain: f64,
    /// File name of the particles `.vtu` (relative to the `.pvd`).
    pub particles: String,
    /// File name of the cracks `.vtp`.
    pub cracks: String,
}

/// Write the `.pvd` series of the snapshots (time value = axial strain; part 0 particles,
/// part 1 cracks).
pub fn write_series(path: impl AsRef<Path>, entries: &[SnapshotEntry]) -> Result<(), IoError> {
    let mut pvd = PvdCollection::new();
    for (k, e) in entries.iter().enumerate() {
        // keep the time values strictly increasing for ParaView
        let t = e.strain + k as f64 * 1e-12;
        pvd.push_part(t, 0, e.particles.clone());
        pvd.push_part(t, 1, e.cracks.clone());
    }
    pvd.write(path)
}
