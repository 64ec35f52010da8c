//! Contact materials of the linear model: the deformability parameters PFC calls `emod` and
//! `kratio`, and the friction coefficient (physics.md §3.2).
//!
//! Each particle carries a material index. The contact between particles of materials `a` and
//! `b` uses the pair properties of [`MaterialTable::pair`]: E* and κ* are the arithmetic means of
//! the two materials and μ is the smaller friction coefficient (PFC's `updateFric` rule). In a
//! grain-based model both particles of an intra-grain contact share one mineral, so the rule
//! only matters for contacts that form between grains during a test.

use serde::{Deserialize, Serialize};

/// Linear-contact deformability and friction of one material slot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearMaterial {
    /// Effective contact modulus E* (Pa); kn = π r² E*/L (physics.md §3.2).
    pub emod: f64,
    /// Normal-to-shear stiffness ratio κ* = kn/ks (dimensionless).
    pub kratio: f64,
    /// Coulomb friction coefficient μ (dimensionless).
    pub fric: f64,
}

impl LinearMaterial {
    /// A material from E* (Pa), κ* and μ.
    pub fn new(emod: f64, kratio: f64, fric: f64) -> Self {
        Self { emod, kratio, fric }
    }
}

/// Pair properties derived once per material pair.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairMaterial {
    /// π E* (Pa), so that kn = `pi_emod` · r²/L.
    pub pi_emod: f64,
    /// 1/κ* = ks/kn.
    pub inv_kratio: f64,
    /// Friction coefficient μ.
    pub fric: f64,
}

/// The table of contact materials, with the precomputed pair table.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MaterialTable {
    materials: Vec<LinearMaterial>,
    pairs: Vec<PairMaterial>,
}

impl MaterialTable {
    /// A table from its material slots (index = material id).
    pub fn new(materials: Vec<LinearMaterial>) -> Self {
        let mut t = Self {
            materials,
            pairs: Vec::new(),
        };
        t.rebuild();
        t
    }

    fn rebuild(&mut self) {
        let n = self.materials.len();
        self.pairs.clear();
        for a in 0..n {
            for b in 0..n {
                let (ma, mb) = (self.materials[a], self.materials[b]);
                let emod = 0.5 * (ma.emod + mb.emod);
                let kratio = 0.5 * (ma.kratio + mb.kratio);
                self.pairs.push(PairMaterial {
                    pi_emod: std::f64::consts::PI * emod,
                    inv_kratio: 1.0 / kratio,
                    fric: ma.fric.min(mb.fric),
                });
            }
        }
    }

    /// Whether the pair table has an entry for every ordered pair of slots (always, unless the
    /// table was read from a damaged or foreign file).
    pub fn is_complete(&self) -> bool {
        self.pairs.len() == self.materials.len() * self.materials.len()
    }

    /// Number of material slots.
    pub fn len(&self) -> usize {
        self.materials.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }

    /// The material in slot `id`.
    pub fn get(&self, id: u16) -> &LinearMaterial {
        &self.materials[id as usize]
    }

    /// Replace slot `id` (and refresh the pair table).
    pub fn set(&mut self, id: u16, m: LinearMaterial) {
        self.materials[id as usize] = m;
        self.rebuild();
    }

    /// Append a material slot; returns its id.
    pub fn push(&mut self, m: LinearMaterial) -> u16 {
        self.materials.push(m);
        self.rebuild();
        (self.materials.len() - 1) as u16
    }

    /// Pair properties for materials `a` and `b`.
    #[inline(always)]
    pub fn pair(&self, a: u16, b: u16) -> &PairMaterial {
        &self.pairs[a as usize * self.materials.len() + b as usize]
    }
}

/// Linear normal and shear stiffness (N/m) of a ball–ball contact from PFC's deformability
/// rule: kn = π r² E*/L with r = min(R1, R2) and L = R1 + R2; ks = kn/κ*.
#[inline(always)]
pub fn ball_ball_stiffness(r1: f64, r2: f64, pm: &PairMaterial) -> (f64, f64) {
    let r = r1.min(r2);
    let kn = pm.pi_emod * r * r / (r1 + r2);
    (kn, kn * pm.inv_kratio)
}

/// Linear normal and shear stiffness (N/m) of a ball–wall contact: kn = π R² E*/R = π R E*.
#[inline(always)]
pub fn ball_wall_stiffness(r: f64, m: &LinearMaterial) -> (f64, f64) {
    let kn = std::f64::consts::PI * m.emod * r;
    (kn, kn / m.kratio)
}
