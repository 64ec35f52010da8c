//! Crack records: every bond or joint break, classified by place (intra- or inter-grain),
//! mode (tensile or shear) and mineral, with the axial strain and stress at which it formed.

use gbdem_engine::{BondKind, BreakMode, CrackEvent};
use gbdem_specimen::gbm::GrainMap;
use serde::{Deserialize, Serialize};

/// The paper's four crack classes (one definition: the analysis crate's).
pub use gbdem_analysis::crack_stats::CrackClass;

/// Where a crack formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CrackPlace {
    /// Inside one grain (a parallel bond between two particles of the same grain).
    Intra,
    /// On a grain boundary (a smooth joint, or an interface bond).
    Inter,
}

/// A classified crack.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CrackRecord {
    /// The engine's event.
    pub event: CrackEvent,
    /// Intra- or inter-grain.
    pub place: CrackPlace,
    /// Grain of each particle.
    pub grains: [u32; 2],
    /// Mineral of each particle's grain.
    pub minerals: [u8; 2],
    /// Axial strain of the test when it formed.
    pub axial_strain: f64,
    /// Axial stress of the test when it formed (Pa).
    pub axial_stress: f64,
}

impl CrackRecord {
    /// Classify `event` with the specimen's grain map.
    pub fn classify(
        event: CrackEvent,
        grains: &GrainMap,
        axial_strain: f64,
        axial_stress: f64,
    ) -> Self {
        let g = [
            grains.particle_grain[event.particle1 as usize],
            grains.particle_grain[event.particle2 as usize],
        ];
        let m = [
            grains.grain_mineral[g[0] as usize],
            grains.grain_mineral[g[1] as usize],
        ];
        let place = if event.kind == BondKind::SmoothJoint || g[0] != g[1] {
            CrackPlace::Inter
        } else {
            CrackPlace::Intra
        };
        Self {
            event,
            place,
            grains: g,
            minerals: m,
            axial_strain,
            axial_stress,
        }
    }

    /// The paper's class: intra-grain tensile (ITC), intra-grain shear (ISC), grain-boundary
    /// tensile (GBTC), grain-boundary shear (GBSC).
    pub fn class(&self) -> CrackClass {
        match (self.place, self.event.mode) {
            (CrackPlace::Intra, BreakMode::Tensile) => CrackClass::IntraTensile,
            (CrackPlace::Intra, BreakMode::Shear) => CrackClass::IntraShear,
            (CrackPlace::Inter, BreakMode::Tensile) => CrackClass::InterTensile,
            (CrackPlace::Inter, BreakMode::Shear) => CrackClass::InterShear,
        }
    }
}

/// Running crack counts.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CrackCounts {
    /// All cracks.
    pub total: u64,
    /// Intra-grain tensile.
    pub intra_tensile: u64,
    /// Intra-grain shear.
    pub intra_shear: u64,
    /// Grain-boundary tensile.
    pub inter_tensile: u64,
    /// Grain-boundary shear.
    pub inter_shear: u64,
    /// Intra-grain cracks per mineral (index = mineral id).
    pub per_mineral: Vec<u64>,
}

impl CrackCounts {
    /// Counts for `minerals` minerals, all zero.
    pub fn new(minerals: usize) -> Self {
        Self {
            per_mineral: vec![0; minerals],
            ..Self::default()
        }
    }

    /// Count one crack.
    pub fn add(&mut self, c: &CrackRecord) {
        self.total += 1;
        match c.class() {
            CrackClass::IntraTensile => self.intra_tensile += 1,
            CrackClass::IntraShear => self.intra_shear += 1,
            CrackClass::InterTensile => self.inter_tensile += 1,
            CrackClass::InterShear => self.inter_shear += 1,
        }
        if c.place == CrackPlace::Intra {
            let m = c.minerals[0] as usize;
            if m < self.per_mineral.len() {
                self.per_mineral[m] += 1;
            }
        }
    }

    /// Inter-grain cracks.
    pub fn inter(&self) -> u64 {
        self.inter_tensile + self.inter_shear
    }

    /// Shear cracks.
    pub fn shear(&self) -> u64 {
        self.intra_shear + self.inter_shear
    }
}
