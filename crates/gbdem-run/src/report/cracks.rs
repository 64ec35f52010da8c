//! `cracks.csv`: the crack catalogue of a run, one row per broken bond or joint.

use std::path::Path;

use gbdem_engine::BreakMode;
use gbdem_lab::{CrackPlace, CrackRecord};

use crate::report::{MM, MPA};
use gbdem_output::IoError;
use gbdem_output::table::write_text_rows;

/// Column names of `cracks.csv`.
pub const CRACK_COLUMNS: [&str; 21] = [
    "id",
    "step",
    "time_s",
    "x_mm",
    "y_mm",
    "z_mm",
    "nx",
    "ny",
    "nz",
    "radius_mm",
    "mode",
    "location",
    "kind",
    "minerals",
    "grain1",
    "grain2",
    "particle1",
    "particle2",
    "axial_strain",
    "axial_stress_mpa",
    "energy_j",
];

/// Write `cracks.csv`. `minerals` are the mineral names (index = mineral id); an intra-grain
/// crack lists its grain's mineral, an inter-grain crack both minerals joined by `|`.
pub fn write_cracks(
    path: impl AsRef<Path>,
    cracks: &[CrackRecord],
    minerals: &[String],
) -> Result<(), IoError> {
    let name = |m: u8| {
        minerals
            .get(m as usize)
            .cloned()
            .unwrap_or_else(|| format!("mineral{m}"))
    };
    let rows: Vec<Vec<String>> = cracks
        .iter()
        .enumerate()
        .map(|(id, c)| {
            let e = &c.event;
            let minerals = match c.place {
                CrackPlace::Intra => name(c.minerals[0]),
                CrackPlace::Inter => format!("{}|{}", name(c.minerals[0]), name(c.minerals[1])),
            };
            vec![
                id.to_string(),
                e.step.to_string(),
                format!("{:e}", e.time),
                format!("{:.6}", e.position.x * MM),
                format!("{:.6}", e.position.y * MM),
                format!("{:.6}", e.position.z * MM),
                format!("{:.9}", e.normal.x),
                format!("{:.9}", e.normal.y),
                format!("{:.9}", e.normal.z),
                format!("{:.6}", e.radius * MM),
                match e.mode {
                    BreakMode::Tensile => "tensile".into(),
                    BreakMode::Shear => "shear".into(),
                },
                match c.place {
                    CrackPlace::Intra => "intra".into(),
                    CrackPlace::Inter => "inter".into(),
                },
                match e.kind {
                    gbdem_engine::BondKind::ParallelBond => "parallel_bond".into(),
                    gbdem_engine::BondKind::SmoothJoint => "smooth_joint".into(),
                    gbdem_engine::BondKind::FlatJoint => "flat_joint".into(),
                },
                minerals,
                c.grains[0].to_string(),
                c.grains[1].to_string(),
                e.particle1.to_string(),
                e.particle2.to_string(),
                format!("{:e}", c.axial_strain),
                format!("{:e}", c.axial_stress * MPA),
                format!("{:e}", e.released_energy),
            ]
        })
        .collect();
    write_text_rows(path, &CRACK_COLUMNS, &rows)
}
