//! The material-file schema: one serde struct per TOML section, units in the key names (mm, MPa,
//! GPa, degrees, kg_m3, m_s).
//!
//! Every struct rejects unknown keys (`deny_unknown_fields`), so a misspelt key is an error
//! naming its full path rather than a silently ignored line. Keys with a default may be left
//! out; the default is given on each field. The choices the seed paper leaves open
//! (physics.md §15, "ambiguity N") are ordinary keys with documented defaults.
//!
//! Range checks live in [`super::validate`], the conversion to SI in [`MaterialFile::resolve`].

use std::path::PathBuf;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use crate::properties::LabValues;
pub use gbdem_specimen::{EngineSettings, GenesisParams};
use gbdem_units::{Deg, Gpa, Mm, Mpa};

/// A whole material file: a rock model, its specimens, the genesis and test settings, and the
/// lab targets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// Short name of the material, e.g. `"mudstone"` (used in reports and file names).
    pub name: String,
    /// Free-text description (default empty).
    #[serde(default)]
    pub description: String,
    /// `[specimen]`: the test specimen, its `--quick` variant and the Brazilian disc.
    pub specimen: SpecimenSection,
    /// `[particles]`: ball diameters.
    pub particles: ParticlesSection,
    /// `[genesis]`: packing genesis settings (all keys have defaults).
    #[serde(default)]
    pub genesis: GenesisParams,
    /// `[grains]`: grain structure settings (all keys have defaults).
    #[serde(default)]
    pub grains: GrainsSection,
    /// `[minerals.<name>]`: the minerals, in the order they appear in the file. The position
    /// is the mineral id (and material slot), so ids are stable for a given file.
    #[serde(with = "ordered_minerals")]
    #[schemars(with = "std::collections::BTreeMap<String, MineralSection>")]
    pub minerals: Vec<(String, MineralSection)>,
    /// `[interface]`: grain-boundary (inter-grain) parameters.
    pub interface: InterfaceSection,
    /// `[scatter]`: per-contact strength scatter (default none).
    #[serde(default)]
    pub scatter: ScatterSection,
    /// `[platens]`: ball–wall contacts (all keys have defaults).
    #[serde(default)]
    pub platens: PlatensSection,
    /// `[engine]`: time stepping and detection (all keys have defaults).
    #[serde(default)]
    pub engine: EngineSettings,
    /// `[loading]`: lab-test loading (all keys have defaults).
    #[serde(default)]
    pub loading: LoadingSection,
    /// `[lab]`: the laboratory values (all optional), the targets of the reports.
    #[serde(default)]
    pub lab: LabValues,
    /// `[paper]`: the paper's own simulated values, for reports (optional; same keys as
    /// `[lab]` without `curve_csv`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paper: Option<LabValues>,
    /// Where the file came from: its path as given, or `<preset NAME>`. Not a key of the
    /// file; relative paths in the file (`lab.curve_csv`) are resolved against its folder.
    #[serde(skip)]
    pub origin: PathBuf,
}

/// Shape of a specimen (`shape` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// `"cylinder"`: needs `diameter_mm` and `height_mm`; axis along z.
    Cylinder,
    /// `"prism"`: needs `width_mm` (x), `depth_mm` (y) and `height_mm` (z).
    Prism,
    /// `"disc"`: needs `diameter_mm` and `thickness_mm` (a Brazilian disc).
    Disc,
}

impl Shape {
    /// The key's spelling in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            Shape::Cylinder => "cylinder",
            Shape::Prism => "prism",
            Shape::Disc => "disc",
        }
    }
}

/// `[specimen]`: the test specimen (shape and size in mm), with two sub-tables.
///
/// Only the dimension keys of the chosen shape may be given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SpecimenSection {
    /// `"cylinder"`, `"prism"` or `"disc"`.
    pub shape: Shape,
    /// Diameter (mm), cylinder and disc.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_mm: Option<Mm>,
    /// Height along the loading axis z (mm), cylinder and prism.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_mm: Option<Mm>,
    /// Size along x (mm), prism.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_mm: Option<Mm>,
    /// Size along y (mm), prism.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_mm: Option<Mm>,
    /// Thickness (mm), disc.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_mm: Option<Mm>,
    /// `[specimen.quick]`: the `--quick` specimen, same keys as `[specimen]` (without
    /// sub-tables). If the table is given it must be complete; if it is left out the quick
    /// specimen is a 20 × 40 mm cylinder.
    #[serde(default = "VesselSpec::quick_default")]
    pub quick: VesselSpec,
    /// `[specimen.brazilian]`: the Brazilian disc (defaults 50 × 25 mm, quick 20 × 10 mm).
    #[serde(default)]
    pub brazilian: BrazilianSection,
}

impl SpecimenSection {
    /// The main specimen's shape and dimensions alone.
    pub fn vessel_spec(&self) -> VesselSpec {
        VesselSpec {
            shape: self.shape,
            diameter_mm: self.diameter_mm,
            height_mm: self.height_mm,
            width_mm: self.width_mm,
            depth_mm: self.depth_mm,
            thickness_mm: self.thickness_mm,
        }
    }
}

/// A specimen shape and its dimensions (mm); the `[specimen.quick]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VesselSpec {
    /// `"cylinder"`, `"prism"` or `"disc"`.
    pub shape: Shape,
    /// Diameter (mm), cylinder and disc.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_mm: Option<Mm>,
    /// Height along z (mm), cylinder and prism.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_mm: Option<Mm>,
    /// Size along x (mm), prism.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_mm: Option<Mm>,
    /// Size along y (mm), prism.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_mm: Option<Mm>,
    /// Thickness (mm), disc.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_mm: Option<Mm>,
}

impl VesselSpec {
    /// A cylinder of `diameter_mm` × `height_mm`.
    pub fn cylinder(diameter_mm: f64, height_mm: f64) -> Self {
        Self {
            shape: Shape::Cylinder,
            diameter_mm: Some(Mm(diameter_mm)),
            height_mm: Some(Mm(height_mm)),
            width_mm: None,
            depth_mm: None,
            thickness_mm: None,
        }
    }

    /// The default `--quick` specimen: a 20 × 40 mm cylinder.
    pub fn quick_default() -> Self {
        Self::cylinder(20.0, 40.0)
    }
}

/// `[specimen.brazilian]`: the Brazilian disc and its `--quick` variant (mm).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct BrazilianSection {
    /// Disc diameter (mm), default 50.
    pub diameter_mm: Mm,
    /// Disc thickness (mm), default 25.
    pub thickness_mm: Mm,
    /// `--quick` disc diameter (mm), default 20.
    pub quick_diameter_mm: Mm,
    /// `--quick` disc thickness (mm), default 10.
    pub quick_thickness_mm: Mm,
}

impl Default for BrazilianSection {
    fn default() -> Self {
        Self {
            diameter_mm: Mm(50.0),
            thickness_mm: Mm(25.0),
            quick_diameter_mm: Mm(20.0),
            quick_thickness_mm: Mm(10.0),
        }
    }
}

/// How ball diameters are distributed between the bounds (`size_distribution` key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SizeDistributionKind {
    /// `"uniform-number"`: uniform by number (PFC `ball distribute`), the default.
    #[default]
    UniformNumber,
    /// `"uniform-volume"`: uniform by volume (number density ∝ d⁻³).
    UniformVolume,
}

/// `[particles]`: ball diameters (mm).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSection {
    /// Smallest ball diameter (mm), required.
    pub diameter_min_mm: Mm,
    /// Largest ball diameter (mm), required; ≥ `diameter_min_mm`.
    pub diameter_max_mm: Mm,
    /// `"uniform-number"` (default) or `"uniform-volume"`; the paper does not say which.
    #[serde(default)]
    pub size_distribution: SizeDistributionKind,
}

/// How grains are sized (`grains.sizing` key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum GrainSizingKind {
    /// `"crystal-size"`: from each mineral's crystal-size distribution (default).
    #[default]
    CrystalSize,
    /// `"count"`: `grains.count` grains in total.
    Count,
}

/// How a crystal size's spread is read (`grains.crystal_size_spread` key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum CrystalSpreadKind {
    /// `"half-range"`: uniform on mean ± spread (default).
    #[default]
    HalfRange,
    /// `"std"`: normal with the spread as standard deviation.
    Std,
}

impl CrystalSpreadKind {
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// Which tessellation cuts the grains (`grains.tessellation` key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TessellationKind {
    /// `"laguerre"`: power diagram weighted by the crystal sizes (default).
    #[default]
    Laguerre,
    /// `"voronoi"`: plain Voronoi.
    Voronoi,
    /// `"file"`: the cells of a Neper tessellation file, polyhedra or voxels
    /// (`grains.tessellation_file`); no seeds are drawn and `grains.sizing` is not used.
    File,
}

/// What cements grain boundaries (`grains.boundary` key, physics.md §15 ambiguity 1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryKind {
    /// `"smooth-joint"`: smooth joints with the interface parameters (default).
    #[default]
    SmoothJoint,
    /// `"parallel-bond"`: parallel bonds with the interface parameters.
    ParallelBond,
    /// `"flat-joint"`: flat joints with the interface parameters (modulus `emod_gpa` +
    /// `pb_emod_gpa`, ratio
    /// `pb_kratio`, `ten_mpa`, `coh_mpa`, `fa_deg`, `rmul`, friction `fric`); with
    /// `bond_model = "flat-joint"` too, a flat-jointed material throughout.
    FlatJoint,
}

/// Which contacts between two grains are grain-boundary contacts (`grains.boundaries_between`
/// key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BoundariesBetweenKind {
    /// `"grains"`: every contact between two grains (default).
    #[default]
    Grains,
    /// `"minerals"`: only contacts between grains of different minerals; two touching grains
    /// of one mineral are bonded like the inside of a grain and count as one grain.
    Minerals,
}

/// What cements contacts inside grains (`grains.bond_model` key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum IntraBondKind {
    /// `"parallel-bond"`: linear contact + parallel bond with the mineral's `pb_*` keys
    /// (default, the paper's model).
    #[default]
    ParallelBond,
    /// `"flat-joint"`: a flat joint (docs/models/flat_joint.md) with the mineral's `fj_*` keys,
    /// which replaces the linear contact; the remedy PFC users reach for when parallel bonds
    /// give too low a UCS/tensile ratio.
    FlatJoint,
}

/// `[grains]`: the grain structure.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct GrainsSection {
    /// `"crystal-size"` (default) or `"count"`.
    pub sizing: GrainSizingKind,
    /// How the minerals' `crystal_size_half_range_mm` ("1.896 ± 1") is read: `"half-range"`
    /// (default: diameters uniform on mean ± it) or `"std"` (normal with it as standard
    /// deviation, clamped at 0.1 × the mean). Left out of the written file at its default.
    #[serde(skip_serializing_if = "CrystalSpreadKind::is_default")]
    pub crystal_size_spread: CrystalSpreadKind,
    /// Total number of grains, required (≥ 1) with `sizing = "count"`, ignored otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<u64>,
    /// `"laguerre"` (default), `"voronoi"` or `"file"`.
    pub tessellation: TessellationKind,
    /// `"smooth-joint"` (default), `"parallel-bond"` (ambiguity 1) or `"flat-joint"`.
    pub boundary: BoundaryKind,
    /// Which contacts between two grains get the `boundary` model: `"grains"` (default, every
    /// one) or `"minerals"` (only those between grains of different minerals). With
    /// `"minerals"` a contact between two grains of the same mineral is cemented with that
    /// mineral's bond, as inside a grain, and the grains it joins count as one grain for the
    /// crack classes, as the paper's Fig. 2e describes (parallel bonds between particles of
    /// the same mineral, smooth joints between different minerals).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boundaries_between: Option<BoundariesBetweenKind>,
    /// Neper tessellation file, required with `tessellation = "file"`: polyhedral cells
    /// (`.tess`, e.g. from `neper -T`) or a voxel grain map (`.tesr`, e.g. segmented from an
    /// image); every particle takes the cell that holds its centre. A relative path is taken
    /// from the material file's folder.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tessellation_file: Option<String>,
    /// Length of one unit of the tessellation file, mm (default 1: the file is in mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tessellation_scale_mm: Option<Mm>,
    /// Shift [x, y, z] added to the scaled tessellation, mm (default [0, 0, 0]). The
    /// cylinder specimen is centred on the z axis with its base at z = 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tessellation_offset_mm: Option<[Mm; 3]>,
    /// Mineral of each cell group of the tessellation file (Neper `*group`): a cell of
    /// group k takes the k-th name. Without it the minerals follow the volume fractions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub group_minerals: Option<Vec<String>>,
    /// What cements contacts inside grains: `"parallel-bond"` (default) or `"flat-joint"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bond_model: Option<IntraBondKind>,
    /// Flat joints: rings N_r of the interface disc, in 1..=8; default 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fj_nr: Option<u8>,
    /// Flat joints: sectors N_α per ring, in 1..=16 (N_r · N_α ≤ 64); default 3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fj_nal: Option<u8>,
    /// Flat joints: bonded fraction φB, in [0, 1]; default 1. Each flat joint is bonded with
    /// this probability, gapped with `fj_gapped_fraction`, and slit (unbonded, faces touching)
    /// otherwise (docs/models/flat_joint.md, "Flat-jointed material"). Like `fj_nr` and
    /// `fj_nal`, it has no effect unless `bond_model` or `boundary` is `"flat-joint"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fj_bonded_fraction: Option<f64>,
    /// Flat joints: gapped fraction φG, in [0, 1] with φB + φG ≤ 1; default 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fj_gapped_fraction: Option<f64>,
    /// Flat joints: initial surface gap g_i of a gapped joint, mm (finite, > 0 when
    /// `fj_gapped_fraction` > 0); default 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fj_gap_mm: Option<Mm>,
}

fn one() -> f64 {
    1.0
}

fn zero_deg() -> Deg {
    Deg(0.0)
}

/// `[minerals.<name>]`: one mineral. Inside its grains, contacts are linear + parallel bond
/// with these parameters, or flat joints (`fj_*`) with `grains.bond_model = "flat-joint"`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MineralSection {
    /// Volume fraction, in (0, 1]; the fractions of all minerals sum to 1 ± 0.001.
    pub fraction: f64,
    /// Mean crystal (grain) diameter (mm).
    pub crystal_size_mm: Mm,
    /// Half-range of the crystal diameter (mm), ≥ 0: the paper's "± 1" read as a uniform
    /// distribution on mean ± half-range (physics.md §15, crystal-size row).
    pub crystal_size_half_range_mm: Mm,
    /// Ball density (kg/m³).
    pub density_kg_m3: f64,
    /// Linear contact modulus E* (GPa).
    pub emod_gpa: Gpa,
    /// Linear stiffness ratio κ* = kn/ks.
    pub kratio: f64,
    /// Friction coefficient μ of the linear part, ≥ 0; default tan(`pb_fa_deg`)
    /// (ambiguity 2: the table's friction angle is used for strength and residual friction).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fric: Option<f64>,
    /// Parallel-bond modulus Ē* (GPa).
    pub pb_emod_gpa: Gpa,
    /// Parallel-bond stiffness ratio κ̄*.
    pub pb_kratio: f64,
    /// Parallel-bond tensile strength σ̄c (MPa), ≥ 0.
    pub pb_ten_mpa: Mpa,
    /// Parallel-bond cohesion c̄ (MPa), ≥ 0.
    pub pb_coh_mpa: Mpa,
    /// Parallel-bond friction angle φ̄ (degrees), in [0, 90).
    pub pb_fa_deg: Deg,
    /// Parallel-bond radius multiplier λ̄, > 0; default 1.
    #[serde(default = "one")]
    pub pb_rmul: f64,
    /// Parallel-bond moment-contribution factor β̄, in [0, 1]; default 1.
    #[serde(default = "one")]
    pub pb_mcf: f64,
    /// Flat-joint modulus E* (GPa), used with `grains.bond_model = "flat-joint"`; default
    /// `emod_gpa` + `pb_emod_gpa` (the flat joint stands in for both the linear contact and the
    /// parallel bond it replaces, as `sj_stiffness_rule = "sum-of-moduli"` does for joints).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fj_emod_gpa: Option<Gpa>,
    /// Flat-joint stiffness ratio κ* = kn/ks; default `pb_kratio`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fj_kratio: Option<f64>,
    /// Flat-joint element tensile strength σc (MPa), ≥ 0; default `pb_ten_mpa`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fj_ten_mpa: Option<Mpa>,
    /// Flat-joint element cohesion c (MPa), ≥ 0; default `pb_coh_mpa`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fj_coh_mpa: Option<Mpa>,
    /// Flat-joint element friction angle φ (degrees), in [0, 90); default `pb_fa_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fj_fa_deg: Option<Deg>,
    /// Friction coefficient μ of broken flat-joint elements, ≥ 0; default the linear `fric`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fj_fric: Option<f64>,
    /// Flat-joint radius multiplier λ, > 0; default `pb_rmul`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fj_rmul: Option<f64>,
    /// Plot colour: a name (`red`, `purple`, `yellow`, `black`, `blue`, `orange`, `green`,
    /// `brown`, `grey`/`gray`, `pink`, `olive`, `cyan`, `white`) or `#rrggbb`; default the
    /// next house palette colour.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<String>,
}

/// How the smooth-joint stiffness follows from the interface moduli (`sj_stiffness_rule`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum StiffnessRuleKind {
    /// `"sum-of-moduli"`: sj_kn = (E* + Ē*)/(R1 + R2) (default).
    #[default]
    SumOfModuli,
    /// `"bond-modulus"`: sj_kn = Ē*/(R1 + R2).
    BondModulus,
}

/// Where the smooth-joint normal comes from (`joint_normal`, ambiguity 5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum JointNormalKind {
    /// `"facet"`: the Laguerre facet between the two grains (default).
    #[default]
    Facet,
    /// `"contact"`: the contact normal at installation.
    Contact,
    /// `"global"`: one normal for every joint from `joint_dip_deg` and
    /// `joint_dip_direction_deg` (PFC's smooth-joint default, 0/0 = +z).
    Global,
}

/// How smooth joints read the balls' motion (`joint_kinematics`; physics.md §5.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum JointKinematicsKind {
    /// `"contact-point"`: contact-point displacement with spin terms, lever-arm torques (default).
    #[default]
    ContactPoint,
    /// `"translational"`: centre displacement only, no torques (YADE JCFpm).
    Translational,
}

impl JointKinematicsKind {
    /// Whether this is the default, `"contact-point"`.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// `[interface]`: grain-boundary parameters, used by smooth joints (default) or by parallel
/// bonds (`grains.boundary = "parallel-bond"`), and by contacts that form between grains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InterfaceSection {
    /// Linear contact modulus E* (GPa).
    pub emod_gpa: Gpa,
    /// Bond modulus Ē* (GPa); with `sj_stiffness_rule` it sets the joint stiffness.
    pub pb_emod_gpa: Gpa,
    /// Linear stiffness ratio κ*.
    pub kratio: f64,
    /// Bond (and smooth-joint) stiffness ratio κ̄* = kn/ks.
    pub pb_kratio: f64,
    /// Tensile strength (MPa), ≥ 0.
    pub ten_mpa: Mpa,
    /// Cohesion (MPa), ≥ 0.
    pub coh_mpa: Mpa,
    /// Friction angle of the strength envelope (degrees), in [0, 90).
    pub fa_deg: Deg,
    /// Friction coefficient of unbonded joints and linear contacts, ≥ 0; default tan(`fa_deg`)
    /// (ambiguity 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fric: Option<f64>,
    /// Smooth-joint dilation angle ψ (degrees), in [0, 90); default 0.
    #[serde(default = "zero_deg")]
    pub dilation_deg: Deg,
    /// Radius multiplier, > 0; default 1.
    #[serde(default = "one")]
    pub rmul: f64,
    /// Moment-contribution factor (parallel-bond option), in [0, 1]; default 1.
    #[serde(default = "one")]
    pub mcf: f64,
    /// `"sum-of-moduli"` (default) or `"bond-modulus"` (ambiguity 1, option b).
    #[serde(default)]
    pub sj_stiffness_rule: StiffnessRuleKind,
    /// `"facet"` (default), `"contact"` or `"global"` (ambiguity 5).
    #[serde(default)]
    pub joint_normal: JointNormalKind,
    /// Dip of the joint plane (degrees from horizontal, in [0, 90]) with
    /// `joint_normal = "global"`; default 0 (PFC's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_dip_deg: Option<Deg>,
    /// Dip direction of the joint plane (degrees clockwise from +y, in [0, 360)) with
    /// `joint_normal = "global"`; default 0 (PFC's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_dip_direction_deg: Option<Deg>,
    /// `"contact-point"` (default) or `"translational"`: the smooth-joint kinematics. Left out of
    /// the written file at its default, so material files written before the key existed (and
    /// the run folders made from them) keep their text.
    #[serde(default, skip_serializing_if = "JointKinematicsKind::is_default")]
    pub joint_kinematics: JointKinematicsKind,
}

/// Scatter distribution (`scatter.distribution`, ambiguity 3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ScatterKind {
    /// `"none"`: deterministic strengths (default).
    #[default]
    None,
    /// `"weibull"`: Weibull factors with `weibull_modulus`, mean 1.
    Weibull,
    /// `"normal"`: factors 1 + `normal_cov`·N(0, 1), truncated at 0.05.
    Normal,
}

/// `[scatter]`: per-contact strength scatter (ambiguity 3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ScatterSection {
    /// `"none"` (default), `"weibull"` or `"normal"`.
    pub distribution: ScatterKind,
    /// Weibull modulus (shape), > 0; default 6.
    pub weibull_modulus: f64,
    /// Coefficient of variation of the normal scatter, ≥ 0; default 0.1.
    pub normal_cov: f64,
    /// Whether the factor also multiplies bond stiffnesses; default false.
    pub stiffness: bool,
}

impl Default for ScatterSection {
    fn default() -> Self {
        Self {
            distribution: ScatterKind::None,
            weibull_modulus: 6.0,
            normal_cov: 0.1,
            stiffness: false,
        }
    }
}

/// `[platens]`: ball–wall contacts of every wall (ambiguity 6: not in the paper).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct PlatensSection {
    /// Ball–wall contact modulus (GPa), kn = π R E*; default 1.5.
    pub emod_gpa: Gpa,
    /// Ball–wall stiffness ratio; default 1.
    pub kratio: f64,
    /// Ball–wall friction coefficient, ≥ 0; default 0 (frictionless platens).
    pub fric: f64,
}

impl Default for PlatensSection {
    fn default() -> Self {
        Self {
            emod_gpa: Gpa(1.5),
            kratio: 1.0,
            fric: 0.0,
        }
    }
}

/// What the platen speed refers to (`loading.speed_applies_to`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedAppliesTo {
    /// `"each-platen"`: each of the two platens moves at the speed (default).
    #[default]
    EachPlaten,
    /// `"total"`: the platens close at the speed, each moving at half of it.
    Total,
}

/// The Brazilian test's platens (`loading.brazilian_jaws`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BrazilianJawsKind {
    /// `"flat"`: two flat platens (PFC's usual set-up; default).
    #[default]
    Flat,
    /// `"curved"`: two curved jaws of radius `brazilian_jaw_radius_ratio` × the disc radius
    /// (ISRM suggested method).
    Curved,
}

impl BrazilianJawsKind {
    /// Whether this is the default, `"flat"`.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// `[loading]`: how the lab tests load the specimen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct LoadingSection {
    /// Platen speed (m/s), > 0; default 0.05 (the paper's value).
    pub platen_speed_m_s: f64,
    /// `"each-platen"` (default) or `"total"`: the paper does not say.
    pub speed_applies_to: SpeedAppliesTo,
    /// A test stops once the stress has fallen below this fraction of the peak, in (0, 1);
    /// default 0.7. The drop counts only as failure: a crack since the peak and cracks
    /// during loading of at least 0.5 % of the bonds (an unbonded specimen therefore runs to
    /// `max_axial_strain`).
    pub post_peak_fraction: f64,
    /// A test stops at this axial strain at the latest, in (0, 1); default 0.03.
    pub max_axial_strain: f64,
    /// A triaxial test also stops once its peak has risen by less than
    /// `triaxial_plateau_rise` over the last `triaxial_plateau_strain` of axial strain (a
    /// confined soft rock often hardens to a plateau instead of dropping), in [0, 1); 0
    /// turns the rule off; default 0.005 (0.5 % strain).
    pub triaxial_plateau_strain: f64,
    /// Relative rise of the peak below which the triaxial stress counts as on its plateau,
    /// in (0, 1); default 0.01.
    pub triaxial_plateau_rise: f64,
    /// Confining stresses of the triaxial series (MPa), each ≥ 0 and all distinct, at least
    /// one; default [1, 2, 4].
    pub confinement_mpa: Vec<Mpa>,
    /// Relaxation factor α of the confining servo, in (0, 1]; default 0.5.
    pub servo_alpha: f64,
    /// Steps between two history records, ≥ 1; default 200.
    pub history_interval_steps: u64,
    /// Steps of relaxation with the walls at rest before loading a UCS or Brazilian test (the
    /// triaxial test confines instead); default 2000.
    pub relax_steps: u64,
    /// `"flat"` (default) or `"curved"`: the Brazilian test's platens. Curved jaws spread the
    /// load over an arc, so a disc that crushes under flat platens may split. Left out of the
    /// written file at its default.
    #[serde(skip_serializing_if = "BrazilianJawsKind::is_default")]
    pub brazilian_jaws: BrazilianJawsKind,
    /// Radius of the curved jaws over the disc radius, > 1 and ≤ 100; default 1.5 (ISRM). Only
    /// with `brazilian_jaws = "curved"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub brazilian_jaw_radius_ratio: Option<f64>,
}

/// Curved Brazilian jaws: jaw radius over disc radius when the file does not say (ISRM).
pub const DEFAULT_JAW_RADIUS_RATIO: f64 = 1.5;

impl LoadingSection {
    /// Speed of each platen (m/s): `platen_speed_m_s`, halved with `speed_applies_to =
    /// "total"`.
    pub fn platen_speed(&self) -> f64 {
        match self.speed_applies_to {
            SpeedAppliesTo::EachPlaten => self.platen_speed_m_s,
            SpeedAppliesTo::Total => 0.5 * self.platen_speed_m_s,
        }
    }

    /// The confining stresses of the triaxial series (MPa, as written).
    pub fn confinements_mpa(&self) -> Vec<f64> {
        self.confinement_mpa.iter().map(|c| c.value()).collect()
    }

    /// The Brazilian test's platens, with the default jaw radius filled in.
    pub fn jaws(&self) -> gbdem_specimen::BrazilianJaws {
        match self.brazilian_jaws {
            BrazilianJawsKind::Flat => gbdem_specimen::BrazilianJaws::Flat,
            BrazilianJawsKind::Curved => gbdem_specimen::BrazilianJaws::Curved {
                radius_ratio: self
                    .brazilian_jaw_radius_ratio
                    .unwrap_or(DEFAULT_JAW_RADIUS_RATIO),
            },
        }
    }
}

impl Default for LoadingSection {
    fn default() -> Self {
        Self {
            platen_speed_m_s: 0.05,
            speed_applies_to: SpeedAppliesTo::EachPlaten,
            post_peak_fraction: 0.7,
            max_axial_strain: 0.03,
            triaxial_plateau_strain: 0.005,
            triaxial_plateau_rise: 0.01,
            confinement_mpa: vec![Mpa(1.0), Mpa(2.0), Mpa(4.0)],
            servo_alpha: 0.5,
            history_interval_steps: 200,
            relax_steps: 2000,
            brazilian_jaws: BrazilianJawsKind::Flat,
            brazilian_jaw_radius_ratio: None,
        }
    }
}

/// Serde for `[minerals.<name>]` as an ordered `Vec<(name, section)>`: the map is read in the
/// order the deserializer yields it (file order, `toml`'s `preserve_order`), and written in
/// the order of the vector.
mod ordered_minerals {
    use std::fmt;

    use serde::de::{MapAccess, Visitor};
    use serde::ser::SerializeMap;
    use serde::{Deserializer, Serializer};

    use super::MineralSection;

    pub fn serialize<S: Serializer>(
        v: &[(String, MineralSection)],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(v.len()))?;
        for (name, spec) in v {
            map.serialize_entry(name, spec)?;
        }
        map.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<(String, MineralSection)>, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Vec<(String, MineralSection)>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a table of minerals")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some(name) = map.next_key::<String>()? {
                    let spec = map.next_value::<MineralSection>()?;
                    out.push((name, spec));
                }
                Ok(out)
            }
        }
        d.deserialize_map(V)
    }
}
