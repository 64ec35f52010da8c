//! Specimen outputs: the particle `.vtu` and the picture of an axial section coloured by
//! mineral (the paper's Fig. 10 style).

use std::path::Path;

use gbdem_specimen::Specimen;

use crate::report::MM;
use crate::report::snapshot::{ParticleFrame, write_particles};
use gbdem_output::IoError;
use gbdem_output::plot::{Category, ParticleSection, Rgb, particle_section};

/// Write `specimen.vtu`: particles with radius, grain, mineral (damage 0).
pub fn write_specimen_vtu(path: impl AsRef<Path>, s: &Specimen) -> Result<(), IoError> {
    let p = &s.world.particles;
    let damage = vec![0.0; p.len()];
    write_particles(
        path,
        &ParticleFrame {
            positions: &p.pos,
            radii: &p.radius,
            grains: &p.grain,
            minerals: &p.mineral,
            damage: &damage,
        },
    )
}

/// Draw the particles cut by the plane y = 0 in the x–z plane, each at the radius of its cut
/// circle, coloured by mineral (`names`, `colors` indexed by mineral id).
pub fn write_specimen_picture(
    path: impl AsRef<Path>,
    s: &Specimen,
    names: &[String],
    colors: &[Rgb],
    title: &str,
) -> Result<(), IoError> {
    let p = &s.world.particles;
    let mut centres = Vec::new();
    let mut radii = Vec::new();
    let mut cats = Vec::new();
    for i in 0..p.len() {
        let (x, r) = (p.pos[i], p.radius[i]);
        if x.y.abs() < r {
            centres.push([x.x * MM, x.z * MM]);
            radii.push((r * r - x.y * x.y).sqrt() * MM);
            cats.push(p.mineral[i] as i32);
        }
    }
    let palette = names
        .iter()
        .enumerate()
        .map(|(k, n)| {
            Category::new(
                k as i32,
                n.clone(),
                colors.get(k).copied().unwrap_or(Rgb::palette(k)),
            )
        })
        .collect();
    let mut section = ParticleSection::new(title, &centres, &radii, &cats, palette);
    section.size = (900, 1400);
    particle_section(path, &section)
}
