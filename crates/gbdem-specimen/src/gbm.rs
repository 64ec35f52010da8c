//! The grain-based model (GBM): cut a packing into mineral grains and cement it
//! (physics.md §7 steps 4–5, §15).
//!
//! * Each particle takes the grain of the Laguerre cell that holds its centre
//!   ([`crate::grains`]), or of the imported cell ([`ImportedGrains`], a Neper file), and with it the grain's mineral: its density and its linear contact
//!   material (material slot = mineral index).
//! * Every contact with gap ≤ the installation gap gets cemented:
//!   * both particles in one grain → a parallel bond with that mineral's bond parameters;
//!   * particles in two grains → a smooth joint with the interface parameters, its normal the
//!     Laguerre facet normal from particle 1's grain to particle 2's ([`JointNormal::Facet`]),
//!     or, with [`BoundaryModel::ParallelBond`], a parallel bond with the interface parameters.
//! * Optional scatter multiplies each bond's strengths (and optionally stiffnesses) by a
//!   per-contact factor with mean 1 (Weibull or normal), drawn from the world's RNG in pair
//!   order, so it is reproducible and independent of the thread count.

use gbdem_engine::models::flat_joint::FlatJointInit;
pub use gbdem_engine::models::smooth_joint::JointStiffnessRule;
use gbdem_engine::models::smooth_joint::{JointModel, JointParams};
use gbdem_engine::{BondSpec, LinearMaterial, MaterialTable, Vec3, World};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::SpecimenError;
use crate::grains::imported::ImportedCells;
use crate::grains::{
    CrystalSpread, GrainConfig, GrainRegion, GrainSizing, GrainStats, GrainStructure, MineralSpec,
    Tessellation, build_grains, build_grains_from_cells,
};
use crate::vessel::Vessel;

pub use gbdem_engine::models::flat_joint::FlatJointModel;
pub use gbdem_engine::models::parallel_bond::BondModel;

/// What cements contacts inside grains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntraGrainModel {
    /// Linear contact + parallel bond ([`MineralModel::bond`]); the paper's model.
    #[default]
    ParallelBond,
    /// A flat joint ([`MineralModel::flat_joint`]) with [`GbmModel::flat_joint_layout`]
    /// elements.
    FlatJoint,
}

/// Which contacts between two grains count as grain-boundary contacts (and get the interface
/// model).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundariesBetween {
    /// Every contact between two grains (default).
    #[default]
    Grains,
    /// Only contacts between grains of different minerals. A contact between two grains of
    /// the same mineral is cemented like the inside of a grain, with that mineral's bond, and
    /// grains of one mineral joined by such bonds become one grain of the grain map (the
    /// paper's Fig. 2e: parallel bonds between particles of the same mineral, smooth joints
    /// between particles of different minerals).
    Minerals,
}

fn default_layout() -> (u8, u8) {
    (1, 3)
}

/// The microstructure of a flat-jointed material (Potyondy 2012; PFC's flat-jointed material):
/// every flat joint is, at installation, bonded with probability `bonded_fraction` φB, gapped
/// (faces apart by the initial surface gap g_i = `gap`) with probability `gapped_fraction` φG,
/// and slit (unbonded, faces touching) otherwise, φS = 1 − φB − φG. One draw per flat joint
/// from the installation's random stream, and none when φB = 1, so an all-bonded material
/// draws the same random numbers as before these fractions existed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlatJointStructure {
    /// Bonded fraction φB (0–1).
    pub bonded_fraction: f64,
    /// Gapped fraction φG (0–1, φB + φG ≤ 1).
    pub gapped_fraction: f64,
    /// Initial surface gap g_i of a gapped joint (m, finite, > 0 when φG > 0).
    pub gap: f64,
}

impl Default for FlatJointStructure {
    /// Every flat joint bonded.
    fn default() -> Self {
        Self {
            bonded_fraction: 1.0,
            gapped_fraction: 0.0,
            gap: 0.0,
        }
    }
}

impl FlatJointStructure {
    /// The type of the next flat joint, drawn from `rng` (no draw when φB ≥ 1).
    pub fn draw(&self, rng: &mut ChaCha8Rng) -> FlatJointInit {
        if self.bonded_fraction >= 1.0 {
            return FlatJointInit::Bonded;
        }
        let u: f64 = rng.random();
        if u < self.bonded_fraction {
            FlatJointInit::Bonded
        } else if u < self.bonded_fraction + self.gapped_fraction {
            FlatJointInit::Gapped(self.gap)
        } else {
            FlatJointInit::Slit
        }
    }

    /// Checks: fractions in [0, 1] summing to at most 1, and a positive gap when φG > 0.
    pub fn validate(&self) -> Result<(), SpecimenError> {
        for (k, v) in [
            ("grains.fj_bonded_fraction", self.bonded_fraction),
            ("grains.fj_gapped_fraction", self.gapped_fraction),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(SpecimenError::invalid(
                    k,
                    format!("expected a fraction in [0, 1], got {v}"),
                ));
            }
        }
        let sum = self.bonded_fraction + self.gapped_fraction;
        if sum > 1.0 + 1e-12 {
            return Err(SpecimenError::invalid(
                "grains.fj_gapped_fraction",
                format!(
                    "fj_bonded_fraction + fj_gapped_fraction = {sum} exceeds 1 (the rest, \
                     1 − φB − φG, is the slit fraction)"
                ),
            ));
        }
        if !self.gap.is_finite()
            || self.gap < 0.0
            || (self.gapped_fraction > 0.0 && self.gap <= 0.0)
        {
            return Err(SpecimenError::invalid(
                "grains.fj_gap_mm",
                format!(
                    "expected a finite gap > 0 with fj_gapped_fraction > 0 (≥ 0 otherwise), \
                     got {} mm",
                    self.gap * 1e3
                ),
            ));
        }
        Ok(())
    }
}

/// One mineral of the model (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MineralModel {
    /// Name (e.g. "quartz").
    pub name: String,
    /// Volume fraction (0–1).
    pub fraction: f64,
    /// Mean crystal (grain) diameter (m).
    pub crystal_size: f64,
    /// Half-range of the crystal diameter (m): diameters are uniform in mean ± half-range
    /// (or, with [`CrystalSpread::NormalStd`], its standard deviation).
    pub crystal_size_half_range: f64,
    /// How the spread is read.
    #[serde(default)]
    pub crystal_size_spread: CrystalSpread,
    /// Particle density (kg/m³).
    pub density: f64,
    /// Linear contact material (E* Pa, κ*, μ).
    pub linear: LinearMaterial,
    /// Parallel bonds inside grains of this mineral.
    pub bond: BondModel,
    /// Flat joints inside grains of this mineral (used with [`IntraGrainModel::FlatJoint`]).
    #[serde(default)]
    pub flat_joint: Option<FlatJointModel>,
}

/// Where the smooth-joint normal comes from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JointNormal {
    /// The Laguerre facet between the two grains (physics.md §5.6, recommended).
    Facet,
    /// The contact normal at installation.
    Contact,
    /// One global unit normal for every joint (PFC's smooth-joint default: dip and dip
    /// direction, 0/0 giving +z), turned per contact to point from particle 1 to particle 2.
    Global(Vec3),
}

impl JointNormal {
    /// The global normal of a plane with dip `dip` and dip direction `dip_direction` (rad;
    /// the dip direction clockwise from +y seen from above, z up, PFC's convention):
    /// (sin δ sin α, sin δ cos α, cos δ).
    pub fn from_dip(dip: f64, dip_direction: f64) -> Self {
        let (sd, cd) = dip.sin_cos();
        let (sa, ca) = dip_direction.sin_cos();
        JointNormal::Global(Vec3::new(sd * sa, sd * ca, cd))
    }
}

/// What cements contacts across grain boundaries.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryModel {
    /// Smooth joints with the interface parameters (default).
    SmoothJoint,
    /// Parallel bonds with the interface parameters (the other reading of the paper's table).
    ParallelBond,
    /// Flat joints with the interface parameters ([`InterfaceModel::flat_joint`]).
    FlatJoint,
}

/// Grain-boundary (inter-grain) parameters (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InterfaceModel {
    /// Model at grain boundaries.
    pub boundary: BoundaryModel,
    /// Linear material of contacts between grains (E*, κ*, μ); used by the parallel-bond
    /// option and by contacts that form between grains during a test.
    pub linear: LinearMaterial,
    /// Bond (or joint) modulus, ratio and strengths.
    pub bond: BondModel,
    /// Friction coefficient of an unbonded smooth joint.
    pub joint_fric: f64,
    /// Flat joints on grain boundaries (used with [`BoundaryModel::FlatJoint`]).
    #[serde(default)]
    pub flat_joint: Option<FlatJointModel>,
    /// Dilation angle ψ of smooth joints (degrees).
    pub joint_dilation_deg: f64,
    /// Joint stiffness rule.
    pub joint_stiffness: JointStiffnessRule,
    /// Joint normal.
    pub joint_normal: JointNormal,
    /// Smooth-joint kinematics, set on the specimen's world ([`gbdem_engine::StepParams`]).
    pub joint_kinematics: gbdem_engine::JointKinematics,
}

/// Per-contact strength scatter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scatter {
    /// Every bond gets the nominal strengths.
    None,
    /// Weibull factors with modulus `m`, scaled to mean 1.
    Weibull {
        /// Weibull modulus (shape); large means little scatter.
        modulus: f64,
    },
    /// Normal factors 1 + cov·N(0,1), truncated at 0.05.
    Normal {
        /// Coefficient of variation.
        cov: f64,
    },
}

/// Settings of the grain structure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrainSettings {
    /// Crystal-size driven or a given grain count (not used with imported cells).
    pub sizing: GrainSizing,
    /// Laguerre (weights from crystal sizes) or plain Voronoi; `Imported` with
    /// [`GrainSettings::imported`].
    pub tessellation: Tessellation,
    /// Cells from a tessellation file; when given, no seeds are drawn.
    #[serde(default)]
    pub imported: Option<ImportedGrains>,
}

/// Grains from a tessellation file (a Neper `.tess`) instead of drawn seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImportedGrains {
    /// The cells, in the specimen's frame (m).
    pub cells: ImportedCells,
    /// Mineral index of each cell group: a cell of group k takes mineral
    /// `group_minerals[k − 1]`. `None`: minerals by volume fraction.
    pub group_minerals: Option<Vec<u8>>,
}

/// The full grain-based model (SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GbmModel {
    /// Minerals (index = mineral id = material slot).
    pub minerals: Vec<MineralModel>,
    /// Grain-boundary parameters.
    pub interface: InterfaceModel,
    /// What cements contacts inside grains.
    #[serde(default)]
    pub intra: IntraGrainModel,
    /// Which contacts between grains are grain-boundary contacts.
    #[serde(default)]
    pub boundaries_between: BoundariesBetween,
    /// Flat-joint element layout (rings N_r, sectors N_α), for every flat joint.
    #[serde(default = "default_layout")]
    pub flat_joint_layout: (u8, u8),
    /// Bonded, gapped and slit fractions of the flat joints, for every flat joint.
    #[serde(default)]
    pub flat_joint_structure: FlatJointStructure,
    /// Grain structure settings.
    pub grains: GrainSettings,
    /// Contacts with gap ≤ this are cemented (m).
    pub install_gap: f64,
    /// Contacts with gap ≤ this × the smaller radius of the pair are cemented too
    /// (dimensionless; the installation gap read as a ratio, as PFC's flat-jointed material
    /// does); 0 leaves only [`GbmModel::install_gap`].
    #[serde(default)]
    pub install_gap_ratio: f64,
    /// Strength scatter.
    pub scatter: Scatter,
    /// Whether scatter also multiplies the bond stiffnesses.
    pub scatter_stiffness: bool,
}

/// What the assembly produced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GbmReport {
    /// Grain statistics (counts, achieved fractions, sizes per mineral).
    pub grains: GrainStats,
    /// Parallel bonds installed inside grains.
    pub intra_bonds: usize,
    /// Smooth joints (or interface parallel bonds) installed on grain boundaries.
    pub boundary_bonds: usize,
    /// Parallel bonds in total.
    pub parallel_bonds: usize,
    /// Smooth joints in total.
    pub smooth_joints: usize,
    /// Flat joints in total (with [`IntraGrainModel::FlatJoint`] or
    /// [`BoundaryModel::FlatJoint`]).
    pub flat_joints: usize,
    /// Flat joints installed gapped ([`FlatJointStructure::gapped_fraction`]).
    #[serde(default)]
    pub flat_joints_gapped: usize,
    /// Flat joints installed slit ([`FlatJointStructure`]; the rest are bonded).
    #[serde(default)]
    pub flat_joints_slit: usize,
}

/// Grain and mineral of every particle, kept with a specimen for crack classification.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrainMap {
    /// Grain of each particle.
    pub particle_grain: Vec<u32>,
    /// Mineral of each grain.
    pub grain_mineral: Vec<u8>,
    /// Mineral names (index = mineral id).
    pub mineral_names: Vec<String>,
    /// Seed position of each grain (m).
    pub seeds: Vec<gbdem_engine::Vec3>,
}

impl GrainMap {
    /// Check a grain map read from a file against a world of `particles` particles: one
    /// existing grain per particle, one mineral and one seed per grain, and a name for every
    /// mineral. The error text names the broken array.
    pub fn check_loaded(&self, particles: usize) -> Result<(), String> {
        let (grains, minerals) = (self.grain_mineral.len(), self.mineral_names.len());
        if self.particle_grain.len() != particles {
            return Err(format!(
                "the grain map has {} particles for {particles}",
                self.particle_grain.len()
            ));
        }
        if self.seeds.len() != grains {
            return Err(format!(
                "the grain map has {} seeds for {grains} grains",
                self.seeds.len()
            ));
        }
        // every particle of a specimen is in a grain (crack classification looks it up)
        if let Some(g) = self.particle_grain.iter().find(|&&g| g as usize >= grains) {
            return Err(format!("a particle is in grain {g} of {grains}"));
        }
        if let Some(m) = self.grain_mineral.iter().find(|&&m| m as usize >= minerals) {
            return Err(format!("a grain has mineral {m} of {minerals}"));
        }
        Ok(())
    }

    /// The map with the grains linked by `links` (pairs of grain ids, of one mineral each)
    /// joined: each connected set of grains becomes one grain, numbered in the order of its
    /// lowest old id, with that grain's mineral and seed. Deterministic for any order of
    /// `links`.
    pub fn fused(&self, links: &[(u32, u32)]) -> GrainMap {
        let n = self.grain_mineral.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn root(parent: &mut [u32], mut g: u32) -> u32 {
            while parent[g as usize] != g {
                let up = parent[parent[g as usize] as usize];
                parent[g as usize] = up;
                g = up;
            }
            g
        }
        for &(a, b) in links {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            // the lower id is the root, so a set's root is its lowest grain
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            parent[hi as usize] = lo;
        }
        let mut new_id = vec![u32::MAX; n];
        let (mut seeds, mut grain_mineral) = (Vec::new(), Vec::new());
        for g in 0..n as u32 {
            let r = root(&mut parent, g);
            if new_id[r as usize] == u32::MAX {
                new_id[r as usize] = seeds.len() as u32;
                seeds.push(self.seeds[r as usize]);
                grain_mineral.push(self.grain_mineral[r as usize]);
            }
            new_id[g as usize] = new_id[r as usize];
        }
        GrainMap {
            particle_grain: self
                .particle_grain
                .iter()
                .map(|&g| new_id[g as usize])
                .collect(),
            grain_mineral,
            mineral_names: self.mineral_names.clone(),
            seeds,
        }
    }
}

/// Mean-one strength factor.
fn scatter_factor(s: &Scatter, rng: &mut ChaCha8Rng) -> f64 {
    match *s {
        Scatter::None => 1.0,
        Scatter::Weibull { modulus } => {
            let u: f64 = rng.random();
            let w = (-(1.0 - u).ln()).powf(1.0 / modulus);
            w / gamma(1.0 + 1.0 / modulus)
        }
        Scatter::Normal { cov } => {
            // Box–Muller from two uniforms, so the draw count per contact is fixed
            let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
            let u2: f64 = rng.random();
            let z = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            (1.0 + cov * z).max(0.05)
        }
    }
}

/// Γ(x) for x > 0 (Lanczos, g = 7, about 15 digits).
pub fn gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

impl GbmModel {
    /// Check the model; errors name the material-file key.
    pub fn validate(&self) -> Result<(), SpecimenError> {
        if self.minerals.is_empty() {
            return Err(SpecimenError::invalid(
                "minerals",
                "at least one mineral is needed",
            ));
        }
        let sum: f64 = self.minerals.iter().map(|m| m.fraction).sum();
        if (sum - 1.0).abs() > 1e-3 {
            return Err(SpecimenError::invalid(
                "minerals",
                format!("the mineral fractions must sum to 1 (±0.001), they sum to {sum:.4}"),
            ));
        }
        for m in &self.minerals {
            let key = |k: &str| format!("minerals.{}.{k}", m.name);
            let positive = [
                ("fraction", m.fraction),
                ("crystal_size_mm", m.crystal_size),
                ("density_kg_m3", m.density),
                ("emod_gpa", m.linear.emod),
                ("kratio", m.linear.kratio),
                ("pb_emod_gpa", m.bond.emod),
                ("pb_kratio", m.bond.kratio),
                ("pb_rmul", m.bond.rmul),
            ];
            for (k, v) in positive {
                if v.is_nan() || v <= 0.0 {
                    return Err(SpecimenError::invalid(
                        &key(k),
                        format!("must be > 0, got {v}"),
                    ));
                }
            }
            if m.crystal_size_half_range < 0.0 {
                return Err(SpecimenError::invalid(
                    &key("crystal_size_half_range_mm"),
                    "must be ≥ 0",
                ));
            }
        }
        let i = &self.interface;
        for (k, v) in [
            ("interface.emod_gpa", i.linear.emod),
            ("interface.pb_emod_gpa", i.bond.emod),
            ("interface.kratio", i.linear.kratio),
            ("interface.pb_kratio", i.bond.kratio),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(SpecimenError::invalid(k, format!("must be > 0, got {v}")));
            }
        }
        self.flat_joint_structure.validate()
    }

    fn joint_params(&self, r1: f64, r2: f64, s: f64, k: f64) -> JointParams {
        let i = &self.interface;
        let joint = JointModel {
            stiffness: i.joint_stiffness,
            linear_emod: i.linear.emod,
            bond: i.bond,
            fric: i.joint_fric,
            dilation_deg: i.joint_dilation_deg,
        };
        joint.params(r1, r2, s, k)
    }
}

/// Checks that can be made before a packing exists: imported cells must cover `vessel`'s box
/// shrunk by one smallest particle diameter `diameter_min` (m). A ball of radius r touching
/// a wall has its centre r inside it and is accepted up to r outside the cells, so cells that
/// stop at most 2r short of the wall take every ball; 2 r_min is the bound for all of them.
/// [`crate::make_specimen`] runs it first; a caller can run it before creating any output.
pub fn check_before_genesis(
    model: &GbmModel,
    vessel: &Vessel,
    diameter_min: f64,
) -> Result<(), SpecimenError> {
    let b = vessel.bounds();
    match &model.grains.imported {
        Some(imported) => imported.cells.check_covers(b.min, b.max, diameter_min)?,
        None if model.grains.sizing == GrainSizing::CrystalSize => {
            let minerals: Vec<MineralSpec> = model.minerals.iter().map(mineral_spec).collect();
            crate::grains::check_crystal_seed_count(
                GrainRegion::new(b.min, b.max).volume(),
                &minerals,
            )?;
        }
        None => {}
    }
    Ok(())
}

/// The grain generator's view of a mineral.
fn mineral_spec(m: &MineralModel) -> MineralSpec {
    MineralSpec {
        spread: m.crystal_size_spread,
        ..MineralSpec::new(
            m.name.clone(),
            m.fraction,
            m.crystal_size,
            m.crystal_size_half_range,
        )
    }
}

/// Cut the packing in `world` (made in `vessel`) into grains and cement it with `model`.
pub fn assemble(
    world: &mut World,
    vessel: &Vessel,
    model: &GbmModel,
    seed: u64,
) -> Result<(GbmReport, GrainMap), SpecimenError> {
    model.validate()?;
    let minerals: Vec<MineralSpec> = model.minerals.iter().map(mineral_spec).collect();
    let mut config = GrainConfig::new(minerals, model.grains.sizing);
    config.tessellation = model.grains.tessellation;
    let b = vessel.bounds();
    let region = GrainRegion::new(b.min, b.max);
    let mut rng = <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed ^ 0x6772_6169_6e73);
    let (pos, radius) = (&world.particles.pos, &world.particles.radius);
    let structure: GrainStructure = match &model.grains.imported {
        Some(imported) => build_grains_from_cells(
            pos,
            radius,
            &imported.cells,
            &config,
            imported.group_minerals.as_deref(),
            &mut rng,
        )?,
        None => build_grains(pos, radius, &region, &config, &mut rng)?,
    };

    // materials: one slot per mineral, then the interface slot
    let mut mats: Vec<LinearMaterial> = model.minerals.iter().map(|m| m.linear).collect();
    mats.push(model.interface.linear);
    world.materials = MaterialTable::new(mats);
    let p = &mut world.particles;
    for i in 0..p.len() {
        let g = structure.particle_grain[i];
        let m = structure.grain_mineral[g as usize];
        p.grain[i] = g;
        p.mineral[i] = m;
        p.material[i] = m as u16;
        p.density[i] = model.minerals[m as usize].density;
        p.refresh_mass(i);
    }
    world.invalidate();
    world.prepare()?;

    let grains = structure.particle_grain.clone();
    let grain_mineral = structure.grain_mineral.clone();
    let radius = world.particles.radius.clone();
    let (mut intra, mut boundary) = (0usize, 0usize);
    let (mut gapped, mut slit) = (0usize, 0usize);
    let mut fused: Vec<(u32, u32)> = Vec::new();
    let mut flat = |rng: &mut ChaCha8Rng| {
        let init = model.flat_joint_structure.draw(rng);
        match init {
            FlatJointInit::Bonded => {}
            FlatJointInit::Gapped(_) => gapped += 1,
            FlatJointInit::Slit => slit += 1,
        }
        init
    };
    let mut error = None;
    let largest_radius = radius.iter().fold(0.0f64, |a, &r| a.max(r));
    let search_gap = model
        .install_gap
        .max(model.install_gap_ratio * largest_radius);
    let report = world.install_bonds(search_gap, |c, rng| {
        let (i, j) = (c.i as usize, c.j as usize);
        let pair_gap = model
            .install_gap
            .max(model.install_gap_ratio * radius[i].min(radius[j]));
        if c.gap > pair_gap {
            return None;
        }
        let s = scatter_factor(&model.scatter, rng);
        let k = if model.scatter_stiffness { s } else { 1.0 };
        let (r1, r2) = (radius[i], radius[j]);
        let (gi, gj) = (grains[i], grains[j]);
        // with boundaries only between minerals, two grains of one mineral bond as one
        let one_crystal = model.boundaries_between == BoundariesBetween::Minerals
            && grain_mineral[gi as usize] == grain_mineral[gj as usize];
        if gi == gj || one_crystal {
            if gi != gj {
                fused.push((gi, gj));
            }
            intra += 1;
            let m = &model.minerals[grain_mineral[gi as usize] as usize];
            return match (model.intra, &m.flat_joint) {
                (IntraGrainModel::FlatJoint, Some(fj)) => Some(BondSpec::Flat {
                    params: fj.params(r1, r2, model.flat_joint_layout, s, k),
                    init: flat(rng),
                }),
                _ => Some(BondSpec::Parallel(m.bond.params(r1, r2, s, k))),
            };
        }
        boundary += 1;
        match model.interface.boundary {
            BoundaryModel::ParallelBond => Some(BondSpec::Parallel(
                model.interface.bond.params(r1, r2, s, k),
            )),
            BoundaryModel::FlatJoint => match &model.interface.flat_joint {
                Some(fj) => Some(BondSpec::Flat {
                    params: fj.params(r1, r2, model.flat_joint_layout, s, k),
                    init: flat(rng),
                }),
                None => Some(BondSpec::Parallel(
                    model.interface.bond.params(r1, r2, s, k),
                )),
            },
            BoundaryModel::SmoothJoint => {
                let normal = match model.interface.joint_normal {
                    JointNormal::Contact => c.normal,
                    JointNormal::Global(n) => {
                        if n.dot(c.normal) < 0.0 {
                            -n
                        } else {
                            n
                        }
                    }
                    JointNormal::Facet => match structure.boundary_normal(gi, gj) {
                        Ok(n) => n,
                        Err(e) => {
                            error.get_or_insert(e);
                            c.normal
                        }
                    },
                };
                Some(BondSpec::Joint {
                    params: model.joint_params(r1, r2, s, k),
                    normal,
                    bonded: true,
                })
            }
        }
    })?;
    if let Some(e) = error {
        return Err(e.into());
    }
    let mut map = GrainMap {
        seeds: structure.seeds.iter().map(|s| s.position).collect(),
        particle_grain: structure.particle_grain,
        grain_mineral: structure.grain_mineral,
        mineral_names: structure.mineral_names,
    };
    if !fused.is_empty() {
        map = map.fused(&fused);
        for (g, &m) in world.particles.grain.iter_mut().zip(&map.particle_grain) {
            *g = m;
        }
    }
    Ok((
        GbmReport {
            grains: structure.stats.clone(),
            intra_bonds: intra,
            boundary_bonds: boundary,
            parallel_bonds: report.parallel_bonds,
            smooth_joints: report.smooth_joints,
            flat_joints: report.flat_joints,
            flat_joints_gapped: gapped,
            flat_joints_slit: slit,
        },
        map,
    ))
}

#[cfg(test)]
mod tests {
    use super::{GrainMap, gamma};
    use gbdem_engine::Vec3;

    #[test]
    fn fusing_joins_linked_grains_in_order_of_their_lowest_id() {
        // grains 0..6 of minerals a, b, a, b, a, a; links 4–2, 2–0 (a chain) and 1–3
        let seed = |x: f64| Vec3::new(x, 0.0, 0.0);
        let map = GrainMap {
            particle_grain: vec![5, 4, 3, 2, 1, 0, 2],
            grain_mineral: vec![0, 1, 0, 1, 0, 0],
            mineral_names: vec!["a".into(), "b".into()],
            seeds: (0..6).map(|g| seed(g as f64)).collect(),
        };
        let f = map.fused(&[(4, 2), (2, 0), (1, 3)]);
        // sets {0, 2, 4} → 0, {1, 3} → 1, {5} → 2
        assert_eq!(f.grain_mineral, vec![0, 1, 0]);
        assert_eq!(f.seeds, vec![seed(0.0), seed(1.0), seed(5.0)]);
        assert_eq!(f.particle_grain, vec![2, 0, 1, 0, 1, 0, 0]);
        // any order of the links, and repeated links, give the same map
        assert_eq!(map.fused(&[(3, 1), (0, 2), (2, 4), (4, 0)]), f);
        assert_eq!(map.fused(&[]), map);
        f.check_loaded(7).unwrap();
    }

    #[test]
    fn gamma_matches_known_values() {
        assert!((gamma(1.0) - 1.0).abs() < 1e-13);
        assert!((gamma(5.0) - 24.0).abs() < 1e-11);
        assert!((gamma(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-13);
        assert!((gamma(1.5) - 0.5 * std::f64::consts::PI.sqrt()).abs() < 1e-13);
    }
}
