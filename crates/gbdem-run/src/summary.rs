//! `summary.json`: what a finished run folder says about its run, as Rust types. The run
//! layer writes these files and every reader (studies, reports, the CLI) reads them through
//! these types; the schema is versioned by [`SUMMARY_VERSION`].
//!
//! * [`RunSummary`]: one lab test (a UCS, Brazilian or single triaxial run);
//! * [`SpecimenSummary`]: a specimen (inside a run's summary, and a specimen folder's own);
//! * [`SeriesSummary`]: a triaxial series (the `triaxial` command's folder);
//! * [`CharacterizeSummary`]: the Table-1 characterisation (`characterize`).
//!
//! Units are in the key names (MPa, GPa, mm). A value a run could not determine is `null`;
//! numbers that can be NaN are written as `null` and read back as NaN. Readers accept older
//! files: a missing key takes its default.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};
use gbdem_analysis::ae::RegionCounts;
use gbdem_analysis::run_analysis::AnalysisSummary;
use gbdem_analysis::stress_strain::ThresholdConfig;
use gbdem_lab::StopReason;
use gbdem_lab::summary::Threshold;
use gbdem_specimen::packing::GenesisSummary;
use serde::{Deserialize, Deserializer, Serialize};

/// The version of the `summary.json` schema written by this build (0: files written before
/// the schema had a version).
pub const SUMMARY_VERSION: u32 = 1;

/// The file name of a run folder's summary.
pub const SUMMARY_FILE: &str = "summary.json";

/// A number that may have been written as `null` (NaN or unknown): read as NaN.
fn nan_if_null<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The summary of one lab test.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RunSummary {
    /// Schema version ([`SUMMARY_VERSION`]).
    pub summary_version: u32,
    /// `ucs`, `brazilian` or `triaxial`.
    pub test: String,
    /// Peak axial stress of a UCS run, and of a triaxial run (the same as `peak_sigma1_mpa`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ucs_mpa: Option<f64>,
    /// Tensile strength of a Brazilian run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tensile_strength_mpa: Option<f64>,
    /// Peak σ1 of a triaxial run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_sigma1_mpa: Option<f64>,
    /// σ3 of a triaxial run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub confinement_mpa: Option<f64>,
    /// Tangent Young's modulus at 50 % of the peak.
    pub young_gpa: Option<f64>,
    /// Secant Young's modulus at 50 % of the peak.
    pub young_secant_gpa: Option<f64>,
    /// Poisson's ratio.
    pub poisson: Option<f64>,
    /// Crack initiation stress by method.
    pub sigma_ci_mpa: BTreeMap<String, Option<f64>>,
    /// Crack damage stress by method.
    pub sigma_cd_mpa: BTreeMap<String, Option<f64>>,
    /// Every threshold method's result and parameters.
    pub thresholds: Thresholds,
    /// Axial strain at the peak (–).
    #[serde(deserialize_with = "nan_if_null")]
    pub peak_axial_strain: f64,
    /// Crack counts by class.
    pub cracks: CrackTotals,
    /// Intra-grain cracks per mineral name, and `inter_grain`.
    pub cracks_per_mineral: BTreeMap<String, u64>,
    /// Shear and inter-grain shares of the cracks.
    pub crack_fractions: CrackFractions,
    /// Bonds and joints when loading began.
    pub bonds_at_start: u64,
    /// Particles that left the domain and were stopped on its boundary.
    pub ejected_particles: u64,
    /// Particles of the specimen.
    pub particles: u64,
    /// Steps of the whole run.
    pub steps: u64,
    /// Steps of the loading phase.
    pub load_steps: u64,
    /// Time step (s).
    #[serde(deserialize_with = "nan_if_null")]
    pub dt_s: f64,
    /// Platen speed (m/s).
    #[serde(deserialize_with = "nan_if_null")]
    pub platen_speed_m_s: f64,
    /// Why the loading stopped.
    pub stop_reason: Option<StopReason>,
    /// The strain limit of the loading (–); absent in summaries older than it.
    pub max_axial_strain: Option<f64>,
    /// Wall-clock seconds of the run (over all its resumes).
    #[serde(deserialize_with = "nan_if_null")]
    pub wall_seconds: f64,
    /// Threads of the run's pool.
    pub threads: u64,
    /// Genesis seed.
    pub seed: u64,
    /// Whether the quick specimen was used.
    pub quick: bool,
    /// The gbdem that wrote it.
    pub gbdem_version: String,
    /// The specimen.
    pub specimen: SpecimenSummary,
    /// AE events.
    pub ae_events: u64,
    /// AE events per source region of the Hudson T–k plot.
    pub ae_source_regions: RegionCounts,
    /// Gutenberg–Richter b-value of the AE events.
    pub b_value: Option<f64>,
    /// The crack and AE analysis.
    pub crack_analysis: AnalysisSummary,
}

/// The σci and σcd methods' full results.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Thresholds {
    /// σci by every method.
    pub sigma_ci: Vec<Threshold>,
    /// σcd by every method.
    pub sigma_cd: Vec<Threshold>,
    /// The methods' parameters.
    pub config: ThresholdConfig,
}

/// Crack counts by class.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct CrackTotals {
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
}

/// Shares of the cracks (0–1; NaN without cracks, or when not recorded).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CrackFractions {
    /// Shear cracks.
    #[serde(deserialize_with = "nan_if_null")]
    pub shear: f64,
    /// Grain-boundary cracks.
    #[serde(deserialize_with = "nan_if_null")]
    pub inter_grain: f64,
}

/// The summary of a specimen.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpecimenSummary {
    /// Particles.
    pub particles: u64,
    /// Porosity of the packing in the vessel (–).
    #[serde(deserialize_with = "nan_if_null")]
    pub porosity: f64,
    /// Affine (Voigt) Young's modulus of the contact network, an upper bound on the measured E.
    pub affine_young_gpa: Option<f64>,
    /// Affine Poisson's ratio.
    pub affine_poisson: Option<f64>,
    /// Mechanical coordination number.
    #[serde(deserialize_with = "nan_if_null")]
    pub coordination_number: f64,
    /// Grains.
    pub grains: u64,
    /// Grains left once touching grains of one mineral are joined (with
    /// `grains.boundaries_between = "minerals"`; otherwise the same count).
    pub grains_joined: u64,
    /// `laguerre`, `voronoi` or `file`.
    pub tessellation: String,
    /// The tessellation file of imported grains.
    pub tessellation_file: Option<String>,
    /// Cells of the imported tessellation.
    pub tessellation_cells: Option<u64>,
    /// Voxels per axis of an imported raster tessellation.
    pub tessellation_voxels: Option<[usize; 3]>,
    /// Voxel size of an imported raster tessellation (mm).
    pub tessellation_voxel_mm: Option<[f64; 3]>,
    /// Mean particles per grain.
    #[serde(deserialize_with = "nan_if_null")]
    pub mean_particles_per_grain: f64,
    /// Achieved volume fraction per mineral.
    pub mineral_fractions: BTreeMap<String, f64>,
    /// Grains per mineral.
    pub grains_per_mineral: BTreeMap<String, u64>,
    /// Grain statistics per mineral.
    pub mineral_grains: BTreeMap<String, MineralGrains>,
    /// Parallel bonds installed.
    pub parallel_bonds: u64,
    /// Smooth joints installed.
    pub smooth_joints: u64,
    /// Flat joints installed.
    pub flat_joints: u64,
    /// Flat joints installed gapped.
    pub flat_joints_gapped: u64,
    /// Flat joints installed slit.
    pub flat_joints_slit: u64,
    /// Bonded flat-joint elements installed.
    pub flat_joint_bonded_elements: u64,
    /// Bonded contacts inside grains.
    pub intra_grain_bonds: u64,
    /// Bonded contacts on grain boundaries.
    pub grain_boundary_bonds: u64,
    /// The genesis report.
    pub genesis: GenesisSummary,
    /// Genesis seed.
    pub seed: u64,
    /// Wall-clock seconds of the genesis (a specimen folder's summary only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_seconds: Option<f64>,
    /// Threads of the genesis (a specimen folder's summary only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threads: Option<u64>,
    /// The gbdem that wrote it (a specimen folder's summary only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gbdem_version: Option<String>,
}

/// Grain statistics of one mineral.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MineralGrains {
    /// Target volume fraction.
    #[serde(deserialize_with = "nan_if_null")]
    pub target_fraction: f64,
    /// Grains.
    pub grains: u64,
    /// Particles.
    pub particles: u64,
    /// Mean volume-equivalent grain diameter (mm).
    #[serde(deserialize_with = "nan_if_null")]
    pub mean_grain_diameter_mm: f64,
    /// Smallest (mm).
    #[serde(deserialize_with = "nan_if_null")]
    pub min_grain_diameter_mm: f64,
    /// Largest (mm).
    #[serde(deserialize_with = "nan_if_null")]
    pub max_grain_diameter_mm: f64,
}

/// The Mohr–Coulomb line through triaxial peaks, or why there is none.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MohrCoulombSummary {
    /// Cohesion c.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cohesion_mpa: Option<f64>,
    /// Friction angle φ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_angle_deg: Option<f64>,
    /// R² of the fit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub r_squared: Option<f64>,
    /// σ1 at σ3 = 0 of the line.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub intercept_mpa: Option<f64>,
    /// Slope dσ1/dσ3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slope: Option<f64>,
    /// Points of the fit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<u64>,
    /// The fit method.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_method: Option<String>,
    /// Why there is no fit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

impl Default for CrackFractions {
    fn default() -> Self {
        Self {
            shear: f64::NAN,
            inter_grain: f64::NAN,
        }
    }
}

impl MohrCoulombSummary {
    /// The fit through the peaks σ1 (Pa) at the confinements σ3 (Pa).
    pub fn fit(sigma3: &[f64], sigma1: &[f64]) -> Self {
        match gbdem_analysis::fit::mohr_coulomb_fit(sigma3, sigma1) {
            Ok(f) => Self {
                cohesion_mpa: Some(f.cohesion * 1e-6),
                friction_angle_deg: Some(f.friction_angle_deg),
                r_squared: Some(f.r_squared),
                intercept_mpa: Some(f.intercept * 1e-6),
                slope: Some(f.slope),
                points: Some(f.n_points as u64),
                fit_method: Some(f.method),
                error: None,
            },
            Err(e) => Self {
                error: Some(e.to_string()),
                ..Self::default()
            },
        }
    }
}

impl std::fmt::Display for MohrCoulombSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (&self.error, self.cohesion_mpa, self.friction_angle_deg) {
            (Some(e), _, _) => write!(f, "no fit ({e})"),
            (None, Some(c), Some(phi)) => write!(
                f,
                "c {c:.3} MPa, φ {phi:.2}° (R² {:.4}, {} points)",
                self.r_squared.unwrap_or(f64::NAN),
                self.points.unwrap_or(0)
            ),
            _ => write!(f, "no fit"),
        }
    }
}

/// One run of a triaxial series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SeriesRun {
    /// σ3.
    pub confinement_mpa: Option<f64>,
    /// Peak σ1.
    #[serde(deserialize_with = "nan_if_null")]
    pub peak_sigma1_mpa: f64,
    /// Tangent Young's modulus (absent in `characterize`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub young_gpa: Option<Option<f64>>,
    /// Cracks (absent in `characterize`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cracks: Option<u64>,
}

/// The summary of a triaxial series.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SeriesSummary {
    /// Schema version ([`SUMMARY_VERSION`]).
    pub summary_version: u32,
    /// `triaxial`.
    pub test: String,
    /// The runs, in the order of the confinements.
    pub runs: Vec<SeriesRun>,
    /// The line through their peaks.
    pub mohr_coulomb: MohrCoulombSummary,
    /// Genesis seed.
    pub seed: u64,
    /// The gbdem that wrote it.
    pub gbdem_version: String,
}

/// One row of the Table-1 comparison.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TableRow {
    /// Property with unit.
    pub property: String,
    /// gbdem's value.
    pub gbdem: Option<f64>,
    /// The lab value (the material's `[lab]` table).
    pub lab: Option<f64>,
    /// Difference from the lab value (%).
    pub difference_pct: Option<f64>,
    /// The paper's simulation (the material's `[paper]` table).
    pub paper: Option<f64>,
}

/// What a `characterize` command was asked.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CharacterizePlan {
    /// Genesis seed.
    pub seed: u64,
    /// Whether the quick specimens were used.
    pub quick: bool,
    /// The triaxial confinements.
    pub confinements_mpa: Vec<f64>,
}

/// The summary of a Table-1 characterisation.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CharacterizeSummary {
    /// Schema version ([`SUMMARY_VERSION`]).
    pub summary_version: u32,
    /// `characterize`.
    pub test: String,
    /// The six properties against the lab's and the paper's.
    pub table1: Vec<TableRow>,
    /// The triaxial runs.
    pub triaxial: Vec<SeriesRun>,
    /// The line through their peaks.
    pub mohr_coulomb: MohrCoulombSummary,
    /// What was asked.
    pub plan: CharacterizePlan,
    /// The gbdem that wrote it.
    pub gbdem_version: String,
}

impl RunSummary {
    /// The strength this test measures (MPa): the tensile strength of a Brazilian run, the
    /// peak σ1 of a triaxial run, the UCS otherwise (NaN when absent).
    pub fn strength_mpa(&self) -> f64 {
        match self.test.as_str() {
            "brazilian" => self.tensile_strength_mpa,
            "triaxial" => self.peak_sigma1_mpa.or(self.ucs_mpa),
            _ => self.ucs_mpa,
        }
        .unwrap_or(f64::NAN)
    }
}

/// Read a `summary.json` as `T`, naming the file in errors.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a gbdem summary", path.display()))
}

/// The summary of the finished run in `dir`, typed and as the JSON document it is (every
/// number of which a study may tabulate).
pub fn read_run(dir: &Path) -> Result<(RunSummary, serde_json::Value)> {
    let document: serde_json::Value = read_json(&dir.join(SUMMARY_FILE))?;
    let summary = serde_json::from_value(document.clone()).with_context(|| {
        format!(
            "{}: not a gbdem run summary",
            dir.join(SUMMARY_FILE).display()
        )
    })?;
    Ok((summary, document))
}
