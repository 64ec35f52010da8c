//! Structural checks of a world read from outside (a checkpoint or specimen file).
//!
//! A checkpoint's checksum proves the bytes are the ones written, not that they describe a
//! world this build can step: a file written by another gbdem version may decode into arrays
//! whose lengths or indices no longer agree. [`World::check_loaded`] finds that before the
//! first step, so a bad file is an error that names the broken array instead of an
//! index-out-of-bounds panic deep in the force pass.

use crate::error::EngineError;
use crate::interactions::{PairModel, pair_key};
use crate::world::World;

impl World {
    /// Check that the arrays of a deserialised world fit together, and rebuild the derived
    /// pair index (`row_start`, `col_start`/`col`, `wall_start`, `chunk_rows`) from the pair
    /// lists, which is what a consistent file holds already, so resuming stays bitwise exact.
    ///
    /// Checked: every per-particle array has one entry per particle; the material table is
    /// complete; the pair arrays have one length, are sorted by key with i < j < particles,
    /// and each bonded, jointed or flat-jointed pair links to a record of the same two
    /// particles; bond, joint and flat-joint records are sorted by key, name existing particles,
    /// and flat joints hold N_r·N_α elements; wall pairs name existing particles and walls in
    /// (particle, wall) order; pending crack events and applied loads name existing particles;
    /// the rebuild reference positions have one entry per particle. Errors are [`EngineError::InvalidParameter`] naming the array.
    pub fn check_loaded(&mut self) -> Result<(), EngineError> {
        let bad = |m: String| Err(EngineError::InvalidParameter(m));
        let p = &self.particles;
        let n = p.len();
        let per_particle = [
            ("vel", p.vel.len()),
            ("angvel", p.angvel.len()),
            ("radius", p.radius.len()),
            ("density", p.density.len()),
            ("mass", p.mass.len()),
            ("inertia", p.inertia.len()),
            ("inv_mass", p.inv_mass.len()),
            ("inv_inertia", p.inv_inertia.len()),
            ("material", p.material.len()),
            ("group", p.group.len()),
            ("grain", p.grain.len()),
            ("mineral", p.mineral.len()),
            ("flags", p.flags.len()),
            ("force", p.force.len()),
            ("torque", p.torque.len()),
        ];
        if let Some((name, len)) = per_particle.iter().find(|(_, len)| *len != n) {
            return bad(format!(
                "particle array {name} has {len} entries for {n} particles"
            ));
        }
        if !self.materials.is_complete() {
            return bad("the contact-material pair table is incomplete".into());
        }
        if let Some(i) = p
            .material
            .iter()
            .position(|&m| m as usize >= self.materials.len())
        {
            return bad(format!(
                "particle {i} uses material {} of {}",
                p.material[i],
                self.materials.len()
            ));
        }
        let c = &self.contacts;
        let pairs = &c.pairs;
        let np = pairs.len();
        let pair_arrays = [
            ("j", pairs.j.len()),
            ("model", pairs.model.len()),
            ("link", pairs.link.len()),
            ("shear", pairs.shear.len()),
            ("force", pairs.force.len()),
            ("torque_j", pairs.torque_j.len()),
        ];
        if let Some((name, len)) = pair_arrays.iter().find(|(_, len)| *len != np) {
            return bad(format!(
                "pair array {name} has {len} entries for {np} pairs"
            ));
        }
        let particle_pair = |what: &str, k: usize, i: u32, j: u32| {
            if i < j && (j as usize) < n {
                Ok(())
            } else {
                bad(format!(
                    "{what} {k} joins particles {i} and {j} (need i < j < {n})"
                ))
            }
        };
        for (k, b) in c.bonds.iter().enumerate() {
            particle_pair("parallel bond", k, b.i, b.j)?;
        }
        for (k, b) in c.joints.iter().enumerate() {
            particle_pair("smooth joint", k, b.i, b.j)?;
        }
        for (k, f) in c.flat_joints.iter().enumerate() {
            particle_pair("flat joint", k, f.i, f.j)?;
            if f.state.elements.len() != f.params.elements() {
                return bad(format!(
                    "flat joint {k} has {} elements for a {}×{} layout",
                    f.state.elements.len(),
                    f.params.nr,
                    f.params.nal
                ));
            }
        }
        // records sorted by key (a key may repeat: a broken bond and a later one on the pair);
        // the force pass finds each chunk's records by binary search on it
        let sorted = |what: &str, keys: &mut dyn Iterator<Item = u64>| {
            let mut last = 0u64;
            for (k, key) in keys.enumerate() {
                if key < last {
                    return bad(format!("{what} {k} is out of key order"));
                }
                last = key;
            }
            Ok(())
        };
        sorted(
            "parallel bond",
            &mut c.bonds.iter().map(|b| pair_key(b.i, b.j)),
        )?;
        sorted(
            "smooth joint",
            &mut c.joints.iter().map(|b| pair_key(b.i, b.j)),
        )?;
        sorted(
            "flat joint",
            &mut c.flat_joints.iter().map(|b| pair_key(b.i, b.j)),
        )?;
        for k in 0..np {
            let (i, j) = (pairs.i[k], pairs.j[k]);
            particle_pair("pair", k, i, j)?;
            if k > 0 && pairs.key(k - 1) >= pair_key(i, j) {
                return bad(format!("pair {k} is out of key order"));
            }
            let link = pairs.link[k] as usize;
            let linked = match pairs.model[k] {
                PairModel::Linear => continue,
                PairModel::ParallelBond => c.bonds.get(link).map(|b| (b.i, b.j)),
                PairModel::SmoothJoint => c.joints.get(link).map(|b| (b.i, b.j)),
                PairModel::FlatJoint => c.flat_joints.get(link).map(|b| (b.i, b.j)),
            };
            if linked != Some((i, j)) {
                return bad(format!(
                    "pair {k} ({i}, {j}) links to {:?} record {link}, which is not its own",
                    pairs.model[k]
                ));
            }
        }
        let w = &c.walls;
        let nw = w.len();
        let wall_arrays = [
            ("wall", w.wall.len()),
            ("shear", w.shear.len()),
            ("force", w.force.len()),
            ("torque", w.torque.len()),
            ("normal", w.normal.len()),
            ("kn", w.kn.len()),
        ];
        if let Some((name, len)) = wall_arrays.iter().find(|(_, len)| *len != nw) {
            return bad(format!(
                "wall-pair array {name} has {len} entries for {nw} wall pairs"
            ));
        }
        for k in 0..nw {
            let (q, wall) = (w.particle[k], w.wall[k]);
            if q as usize >= n || wall as usize >= self.walls.len() {
                return bad(format!(
                    "wall pair {k} joins particle {q} and wall {wall} ({n} particles, {} walls)",
                    self.walls.len()
                ));
            }
            if k > 0 && (w.particle[k - 1], w.wall[k - 1]) >= (q, wall) {
                return bad(format!("wall pair {k} is out of (particle, wall) order"));
            }
        }
        let stray = self
            .events
            .iter()
            .find(|e| e.particle1 as usize >= n || e.particle2 as usize >= n);
        if let Some(e) = stray {
            return bad(format!(
                "a pending crack event joins particles {} and {} of {n}",
                e.particle1, e.particle2
            ));
        }
        if let Some(l) = self.loads.iter().find(|l| l.particle as usize >= n) {
            return bad(format!(
                "an applied load acts on particle {} of {n}",
                l.particle
            ));
        }
        if self.ready && c.reference_pos.len() != n {
            return bad(format!(
                "the rebuild reference has {} positions for {n} particles",
                c.reference_pos.len()
            ));
        }
        if self.ready {
            self.contacts.rebuild_index(n);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::interactions::PairModel;
    use crate::materials::{LinearMaterial, MaterialTable};
    use crate::math::{Aabb, Vec3};
    use crate::models::parallel_bond::BondParams;
    use crate::params::StepParams;
    use crate::particles::ParticleSet;
    use crate::world::{BondSpec, World};

    /// Three touching balls in a row, bonded, after one step.
    fn world() -> World {
        let mut p = ParticleSet::new();
        for x in 0..3 {
            p.push(Vec3::new(x as f64 * 1.99e-3, 0.0, 0.0), 1e-3, 2600.0, 0);
        }
        let mat = LinearMaterial {
            emod: 1e9,
            kratio: 2.0,
            fric: 0.5,
        };
        let domain = Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        };
        let mut w = World::new(
            p,
            MaterialTable::new(vec![mat]),
            Vec::new(),
            StepParams::default(),
            domain,
            1,
        );
        w.install_bonds(1e-4, |_, _| {
            Some(BondSpec::Parallel(BondParams {
                kn: 1e12,
                ks: 5e11,
                radius: 1e-3,
                ten: 1e6,
                coh: 1e6,
                tan_fa: 0.5,
                mcf: 1.0,
            }))
        })
        .unwrap();
        w.step().unwrap();
        w
    }

    #[test]
    fn a_consistent_world_passes_and_keeps_its_index() {
        let mut w = world();
        let before = w.contacts.clone();
        w.check_loaded().unwrap();
        assert_eq!(w.contacts, before);
    }

    #[test]
    fn broken_arrays_are_named() {
        let err = |f: fn(&mut World)| {
            let mut w = world();
            f(&mut w);
            w.check_loaded().unwrap_err().to_string()
        };
        let e = err(|w| {
            w.particles.radius.pop();
        });
        assert!(
            e.contains("particle array radius has 2 entries for 3 particles"),
            "{e}"
        );
        let e = err(|w| w.contacts.pairs.j[0] = 7);
        assert!(e.contains("pair 0 joins particles 0 and 7"), "{e}");
        let e = err(|w| {
            w.contacts.pairs.shear.pop();
        });
        assert!(e.contains("pair array shear"), "{e}");
        let e = err(|w| {
            let k = (0..w.contacts.pairs.len())
                .find(|&k| w.contacts.pairs.model[k] == PairModel::ParallelBond)
                .unwrap();
            w.contacts.pairs.link[k] = 99;
        });
        assert!(e.contains("links to ParallelBond record 99"), "{e}");
        let e = err(|w| w.contacts.bonds[0].i = 5);
        assert!(e.contains("parallel bond 0 joins particles 5"), "{e}");
        let e = err(|w| w.contacts.bonds.swap(0, 1));
        assert!(e.contains("parallel bond 1 is out of key order"), "{e}");
    }
}
