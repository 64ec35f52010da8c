//! The crack and acoustic-emission analysis of one lab run as a single pure function,
//! [`analyze_run`]: from plain per-history-row series and per-crack records
//! ([`RunRecord`]) to the AE catalogue, the AE columns of the history, the orientation
//! distribution of the crack normals, the class counts in the five height zones and the
//! JSON-able [`AnalysisSummary`] ([`RunAnalysis`]).
//!
//! The run layer converts its lab types into a [`RunRecord`] and only writes files from the
//! [`RunAnalysis`]; nothing here prints or touches files.
//!
//! Conventions: an AE event is counted in the history interval (previous row's step, this
//! row's step] that contains its first crack (row 0 takes everything up to its step). Crack
//! counts "after failure" are those of all cracks of the run. Units: SI in the inputs (m, Pa,
//! s); the summary's zone bounds are in mm, as their key names say.

pub use crate::error::RunStep;
use serde::{Deserialize, Serialize};

use crate::ae::{AeCatalogue, AeConfig, AeCrack, RegionCounts, WaveSpeeds, ae_catalogue};
use crate::crack_stats::{
    ClassCounts, CrackClass, CrackLocation, OrientationDistribution, OrientationGrid, ZoneCounts,
    mineral_counts, orientation_distribution, zone_counts,
};
use crate::error::{AnalysisError, Result};

/// m → mm (the zone bounds of the summary).
const MM: f64 = 1e3;

/// One history row as the run analysis reads it (SI units).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HistoryPoint {
    /// Step of the row.
    pub step: u64,
    /// Axial strain (dimensionless, compression positive).
    pub axial_strain: f64,
    /// Axial stress (Pa).
    pub axial_stress: f64,
    /// Cracks per class up to the row's step.
    pub cracks: ClassCounts,
    /// Intra-grain cracks per mineral up to the row's step (index = mineral id).
    pub cracks_per_mineral: Vec<u64>,
}

/// One crack as the run analysis reads it (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackPoint {
    /// Position (m).
    pub position: [f64; 3],
    /// Unit normal of the crack plane.
    pub normal: [f64; 3],
    /// Class (location and mode).
    pub class: CrackClass,
    /// Mineral id of the crack's first grain (for an intra-grain crack, its grain's mineral).
    pub mineral: u8,
    /// Step of the break.
    pub step: u64,
}

impl CrackPoint {
    /// Where the crack is (intra-grain or on a grain boundary).
    pub fn location(&self) -> CrackLocation {
        self.class.location()
    }
}

/// Everything [`analyze_run`] reads: the history rows, the cracks with their AE inputs and
/// the geometry of the test (SI units).
#[derive(Debug, Clone, Default)]
pub struct RunRecord<'a> {
    /// History rows in step order.
    pub history: Vec<HistoryPoint>,
    /// All cracks of the run (index = crack id).
    pub cracks: Vec<CrackPoint>,
    /// The AE input of every crack, in the order of `cracks` (same length): position, step,
    /// time, length scale (mean radius of the two particles) and source trace.
    pub ae_cracks: Vec<AeCrack<'a>>,
    /// Time step (s), for the wave-based AE durations.
    pub timestep: f64,
    /// Loading axis: 0 x, 1 y, 2 z (larger values are taken as z). Height zones are taken
    /// along it.
    pub axis: usize,
    /// Specimen extent along the loading axis (m); None: the range of the crack positions.
    pub extent: Option<[f64; 2]>,
    /// Mineral names (index = mineral id).
    pub minerals: Vec<String>,
}

/// AE columns for `history.csv`, one value per history row.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AeHistoryColumns {
    /// Events whose first crack falls in the row's interval.
    pub ae_events: Vec<f64>,
    /// Events up to the row's step.
    pub ae_events_cumulative: Vec<f64>,
}

impl AeHistoryColumns {
    /// The columns as `(name, values)` pairs, in the order of the history file's extra
    /// columns.
    pub fn extra(&self) -> [(&'static str, &[f64]); 2] {
        [
            ("ae_events", &self.ae_events),
            ("ae_events_cumulative", &self.ae_events_cumulative),
        ]
    }
}

/// AE events per history interval and cumulative (see the module documentation).
pub fn ae_history_columns(history: &[HistoryPoint], catalogue: &AeCatalogue) -> AeHistoryColumns {
    let mut out = AeHistoryColumns::default();
    let mut prev = None;
    for row in history {
        out.ae_events
            .push(catalogue.events_between(prev, row.step) as f64);
        out.ae_events_cumulative
            .push(catalogue.events_between(None, row.step) as f64);
        prev = Some(row.step);
    }
    out
}

/// Class counts and fractions of all cracks of the run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CrackSummary {
    /// All cracks.
    pub total: u64,
    /// Intra-grain tensile (ITC).
    pub intra_tensile: u64,
    /// Intra-grain shear (ISC).
    pub intra_shear: u64,
    /// Grain-boundary tensile (GBTC).
    pub inter_tensile: u64,
    /// Grain-boundary shear (GBSC).
    pub inter_shear: u64,
    /// Tensile cracks.
    pub tensile: u64,
    /// Shear cracks.
    pub shear: u64,
    /// Intra-grain cracks.
    pub intra_grain: u64,
    /// Grain-boundary cracks.
    pub inter_grain: u64,
    /// ITC / total (None without cracks).
    pub intra_tensile_fraction: Option<f64>,
    /// ISC / total.
    pub intra_shear_fraction: Option<f64>,
    /// GBTC / total.
    pub inter_tensile_fraction: Option<f64>,
    /// GBSC / total.
    pub inter_shear_fraction: Option<f64>,
    /// Shear cracks / total after failure (the paper: 61.3 %).
    pub shear_fraction: Option<f64>,
    /// Grain-boundary cracks / total after failure (the paper: 52.7 %).
    pub inter_grain_fraction: Option<f64>,
}

impl CrackSummary {
    /// The summary of `counts`.
    pub fn new(c: &ClassCounts) -> Self {
        Self {
            total: c.total(),
            intra_tensile: c.intra_tensile,
            intra_shear: c.intra_shear,
            inter_tensile: c.inter_tensile,
            inter_shear: c.inter_shear,
            tensile: c.total() - c.shear(),
            shear: c.shear(),
            intra_grain: c.total() - c.inter(),
            inter_grain: c.inter(),
            intra_tensile_fraction: c.class_fraction(CrackClass::IntraTensile),
            intra_shear_fraction: c.class_fraction(CrackClass::IntraShear),
            inter_tensile_fraction: c.class_fraction(CrackClass::InterTensile),
            inter_shear_fraction: c.class_fraction(CrackClass::InterShear),
            shear_fraction: c.shear_fraction(),
            inter_grain_fraction: c.inter_fraction(),
        }
    }
}

/// Cracks of one mineral (intra-grain) or on grain boundaries.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MineralCount {
    /// Mineral name, or `inter-grain`.
    pub mineral: String,
    /// Number of cracks.
    pub cracks: u64,
    /// Fraction of all cracks (None without cracks).
    pub fraction: Option<f64>,
}

/// The AE part of the summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AeSummary {
    /// Clustering preset.
    pub preset: String,
    /// Spatial window used.
    pub spatial_window: String,
    /// Duration rule used.
    pub duration: String,
    /// c in Mw = (2/3)log10(M0) − c.
    pub mw_constant: f64,
    /// P-wave speed used (m/s).
    pub wave_speed_p_m_s: f64,
    /// S-wave speed used (m/s).
    pub wave_speed_s_m_s: f64,
    /// Time step used (s).
    pub timestep_s: f64,
    /// Number of events.
    pub events: usize,
    /// Events with a moment tensor.
    pub events_with_tensor: usize,
    /// Events per region of the T–k plot.
    pub source_regions: RegionCounts,
    /// Gutenberg–Richter b-value of the event Mw.
    pub b_value: Option<f64>,
    /// Completeness magnitude of the b-value.
    pub b_value_mc: Option<f64>,
    /// Events above Mc.
    pub b_value_events: Option<usize>,
    /// Shi–Bolt standard error of b.
    pub b_value_std_error: Option<f64>,
    /// Why there is no b-value.
    pub b_value_note: Option<String>,
    /// Smallest event Mw.
    pub mw_min: Option<f64>,
    /// Largest event Mw.
    pub mw_max: Option<f64>,
    /// Mean event Mw.
    pub mw_mean: Option<f64>,
}

/// Class counts of one height zone (mm).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ZoneSummary {
    /// `top`, `upper-middle`, `middle`, `lower-middle` or `bottom`.
    pub zone: String,
    /// Lower bound along the loading axis (mm).
    pub z_min_mm: f64,
    /// Upper bound (mm).
    pub z_max_mm: f64,
    /// ITC.
    pub intra_tensile: u64,
    /// ISC.
    pub intra_shear: u64,
    /// GBTC.
    pub inter_tensile: u64,
    /// GBSC.
    pub inter_shear: u64,
    /// All cracks in the zone.
    pub total: u64,
}

impl ZoneSummary {
    fn new(z: &ZoneCounts) -> Self {
        Self {
            zone: z.zone.name().to_string(),
            z_min_mm: z.z_min * MM,
            z_max_mm: z.z_max * MM,
            intra_tensile: z.counts.intra_tensile,
            intra_shear: z.counts.intra_shear,
            inter_tensile: z.counts.inter_tensile,
            inter_shear: z.counts.inter_shear,
            total: z.counts.total(),
        }
    }
}

/// The orientation partition used.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OrientationSummary {
    /// Colatitude rings.
    pub rings: usize,
    /// Sectors of the polar cap.
    pub polar_sectors: usize,
    /// Cells.
    pub cells: usize,
    /// Solid angle per cell (sr).
    pub cell_solid_angle_sr: f64,
    /// Normals counted.
    pub normals: u64,
}

/// Everything `summary.json` needs from the crack and AE analysis.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AnalysisSummary {
    /// Crack classes of all cracks.
    pub cracks: CrackSummary,
    /// Intra-grain cracks per mineral, then `inter-grain`.
    pub cracks_per_mineral: Vec<MineralCount>,
    /// AE catalogue summary.
    pub ae: AeSummary,
    /// Cracks per class in the five height zones, top first (empty without cracks and
    /// without a specimen extent).
    pub height_zones: Vec<ZoneSummary>,
    /// The orientation partition.
    pub orientation: OrientationSummary,
}

/// What [`analyze_run`] returns: everything the run's analysis files are written from.
#[derive(Debug, Clone)]
pub struct RunAnalysis {
    /// The AE catalogue (`crack_event` indexed like [`RunRecord::cracks`]).
    pub catalogue: AeCatalogue,
    /// The AE columns of the history, one value per [`RunRecord::history`] row.
    pub history_columns: AeHistoryColumns,
    /// The orientation distribution of the crack normals over the default
    /// [`OrientationGrid`].
    pub orientation: OrientationDistribution,
    /// The extent (m) the height zones were taken over: the record's, or else the range of
    /// the crack heights (a 1 mm band around a single height); None without either.
    pub extent: Option<[f64; 2]>,
    /// Class counts of the five height zones, top first (empty when `extent` is None).
    pub zones: Vec<ZoneCounts>,
    /// The summary for `summary.json`.
    pub summary: AnalysisSummary,
}

fn mineral_name(names: &[String], m: usize) -> String {
    names
        .get(m)
        .cloned()
        .unwrap_or_else(|| format!("mineral{m}"))
}

/// The crack and AE analysis of a run: clusters `input.ae_cracks` into the AE catalogue with
/// `config` (the wave speeds `waves`, m/s, and the record's time step are used by the
/// wave-based durations), counts its events per history interval, takes the orientation
/// distribution of the crack normals, the class counts of the five height zones along the
/// loading axis, the class counts and fractions of all cracks and the intra-grain cracks per
/// mineral, and summarises them.
///
/// Fails with [`AnalysisError::LengthMismatch`] when `ae_cracks` and `cracks` differ in
/// length, and with [`AnalysisError::Run`] naming the [`RunStep`] that rejected its input.
pub fn analyze_run(
    input: &RunRecord<'_>,
    config: &AeConfig,
    waves: WaveSpeeds,
) -> Result<RunAnalysis> {
    if input.ae_cracks.len() != input.cracks.len() {
        return Err(AnalysisError::LengthMismatch {
            what: "AE cracks",
            expected: input.cracks.len(),
            found: input.ae_cracks.len(),
        });
    }
    let failed = |step: RunStep| {
        move |e: AnalysisError| AnalysisError::Run {
            step,
            source: Box::new(e),
        }
    };

    // AE catalogue
    let catalogue = ae_catalogue(&input.ae_cracks, config, waves, input.timestep)
        .map_err(failed(RunStep::AeCatalogue))?;
    let history_columns = ae_history_columns(&input.history, &catalogue);

    // orientation distribution
    let normals: Vec<[f64; 3]> = input.cracks.iter().map(|c| c.normal).collect();
    let orientation = orientation_distribution(&normals, OrientationGrid::default())
        .map_err(failed(RunStep::Orientations))?;

    // height zones
    let axis = input.axis.min(2);
    let heights: Vec<(f64, CrackClass)> = input
        .cracks
        .iter()
        .map(|c| (c.position[axis], c.class))
        .collect();
    let extent = input.extent.or_else(|| {
        let lo = heights.iter().map(|h| h.0).fold(f64::INFINITY, f64::min);
        let hi = heights
            .iter()
            .map(|h| h.0)
            .fold(f64::NEG_INFINITY, f64::max);
        // a single crack height: a 1 mm band around it
        (lo <= hi).then_some({
            if lo < hi {
                [lo, hi]
            } else {
                [lo - 5e-4, hi + 5e-4]
            }
        })
    });
    let zones: Vec<ZoneCounts> = match extent {
        Some([lo, hi]) => zone_counts(&heights, lo, hi)
            .map_err(failed(RunStep::HeightZones))?
            .to_vec(),
        None => Vec::new(),
    };
    let height_zones: Vec<ZoneSummary> = zones.iter().map(ZoneSummary::new).collect();

    // summary
    let n_minerals = input.minerals.len();
    let counts = ClassCounts::from_classes(input.cracks.iter().map(|c| c.class));
    let pairs: Vec<(CrackLocation, u8)> = input
        .cracks
        .iter()
        .map(|c| (c.location(), c.mineral))
        .collect();
    let (per, inter) = mineral_counts(&pairs, n_minerals);
    let total = counts.total();
    let frac = |n: u64| (total > 0).then(|| n as f64 / total as f64);
    let mut cracks_per_mineral: Vec<MineralCount> = per
        .iter()
        .enumerate()
        .map(|(m, &n)| MineralCount {
            mineral: mineral_name(&input.minerals, m),
            cracks: n,
            fraction: frac(n),
        })
        .collect();
    cracks_per_mineral.push(MineralCount {
        mineral: "inter-grain".into(),
        cracks: inter,
        fraction: frac(inter),
    });
    let mags = catalogue.magnitudes();
    let windows = catalogue.windows;
    let ae = AeSummary {
        preset: catalogue.preset.name().to_string(),
        spatial_window: windows.spatial.describe(),
        duration: windows.duration.describe(),
        mw_constant: config.source.mw_constant,
        wave_speed_p_m_s: waves.p,
        wave_speed_s_m_s: waves.s,
        timestep_s: input.timestep,
        events: catalogue.events.len(),
        events_with_tensor: mags.len(),
        source_regions: catalogue.regions,
        b_value: catalogue.b_value.map(|b| b.b),
        b_value_mc: catalogue.b_value.map(|b| b.mc),
        b_value_events: catalogue.b_value.map(|b| b.n),
        b_value_std_error: catalogue.b_value.map(|b| b.std_error_shi_bolt),
        b_value_note: catalogue.b_value_note.clone(),
        mw_min: mags.iter().copied().reduce(f64::min),
        mw_max: mags.iter().copied().reduce(f64::max),
        mw_mean: (!mags.is_empty()).then(|| mags.iter().sum::<f64>() / mags.len() as f64),
    };
    let grid = orientation.grid;
    let summary = AnalysisSummary {
        cracks: CrackSummary::new(&counts),
        cracks_per_mineral,
        ae,
        height_zones,
        orientation: OrientationSummary {
            rings: grid.rings,
            polar_sectors: grid.sectors,
            cells: grid.cell_count(),
            cell_solid_angle_sr: grid.cell_solid_angle(),
            normals: orientation.total,
        },
    };
    Ok(RunAnalysis {
        catalogue,
        history_columns,
        orientation,
        extent,
        zones,
        summary,
    })
}

#[cfg(test)]
mod tests;
