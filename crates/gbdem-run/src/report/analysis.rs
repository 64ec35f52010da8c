//! Crack and acoustic-emission analysis of a lab run: the AE catalogue, the crack statistics
//! and the figures of Wang et al. (2025), each PNG with the CSV behind it.
//!
//! The analysis itself is the pure [`analyze_run`] of `gbdem-analysis`; this module only
//! converts the lab types into its input ([`AnalysisInput`] borrows a [`LabRun`],
//! [`AnalysisInput::record`] makes the [`RunRecord`]) and writes the files from its
//! [`RunAnalysis`] ([`write_run_analysis`]). [`write_analysis`] (from a [`LabRun`]) or
//! [`write_analysis_input`] (from borrowed plain data, [`AnalysisInput`]) do all three and
//! write into one folder:
//!
//! | file | content |
//! |---|---|
//! | `ae_events.csv` | one row per AE event (see [`AE_EVENT_COLUMNS`]) |
//! | `fig4_stress_ae.png/.csv` | stress, AE events per history interval and cumulative AE against axial strain |
//! | `fig5_crack_classes.png/.csv` | stress and the ITC, ISC, GBTC, GBSC counts against strain |
//! | `fig6_cracks_per_mineral.png/.csv` | stress and intra-grain cracks per mineral plus inter-grain cracks against strain |
//! | `fig8_hudson_tk.png/.csv` | Hudson T–k plot in u–v coordinates with the labelled standard sources |
//! | `fig9_crack_orientations.png`, `crack_orientations.csv` | equal-area stereonet of crack normals; counts over the equal-area partition of [`gbdem_analysis::crack_stats`] |
//! | `fig11_crack_map.png/.csv` | crack map in the x–z and y–z side views, intra-grain red, inter-grain black |
//! | `crack_zones.csv` | cracks per class in the five height zones |
//! | `cracks.vtp` | all cracks as discs with mode, location, class, minerals, grains, step, energy and AE event id |
//!
//! The returned [`AnalysisOutput`] holds the JSON-able [`AnalysisSummary`] for
//! `summary.json`, the two AE columns for `history.csv` ([`AeHistoryColumns`]) and the
//! catalogue itself.
//!
//! Conventions (of [`analyze_run`]): an AE event is counted in the history interval (previous
//! row's step, this row's step] that contains its first crack (row 0 takes everything up to
//! its step). Crack counts "after failure" are those of all cracks of the run. Strains are
//! plotted in per cent; stresses in MPa; positions in mm.

use std::path::{Path, PathBuf};

use gbdem_analysis::AnalysisError;
use gbdem_analysis::ae::{AeCatalogue, AeConfig, AeCrack, WaveSpeeds};
use gbdem_analysis::crack_stats::{ClassCounts, CrackClass, OrientationDistribution};
use gbdem_analysis::moment_tensor::{SourceRegion, uv_reference_points};
use gbdem_analysis::run_analysis::{
    CrackPoint, HistoryPoint, RunAnalysis, RunRecord, RunStep, analyze_run,
};
use gbdem_engine::{BreakMode, Vec3};
use gbdem_lab::ae::CrackTrace;
use gbdem_lab::measure::plane_position;
use gbdem_lab::{CrackPlace, CrackRecord, HistoryRow, LabRun};

use crate::report::{MM, MPA};
use gbdem_output::IoError;
use gbdem_output::plot::{
    Category, CylinderOutline, DualAxisChart, HudsonPlot, LegendPosition, Rgb, Series, SideViews,
    Stereonet, StereonetMode, dual_axis_chart, hudson_plot, side_views, stereonet,
};
use gbdem_output::table::{write_columns, write_text_rows};
use gbdem_output::vtk::VtkDiscs;

/// The summary types, now defined with the analysis in `gbdem-analysis`.
pub use gbdem_analysis::run_analysis::{
    AeHistoryColumns, AeSummary, AnalysisSummary, CrackSummary, MineralCount, OrientationSummary,
    ZoneSummary,
};

/// `ae_events.csv`.
pub const AE_EVENTS_CSV: &str = "ae_events.csv";
/// Fig. 4 figure (its data: the same name with `.csv`).
pub const FIG4: &str = "fig4_stress_ae";
/// Fig. 5 figure.
pub const FIG5: &str = "fig5_crack_classes";
/// Fig. 6 figure.
pub const FIG6: &str = "fig6_cracks_per_mineral";
/// Fig. 8 figure.
pub const FIG8: &str = "fig8_hudson_tk";
/// Fig. 9 figure (its data: [`ORIENTATIONS_CSV`]).
pub const FIG9: &str = "fig9_crack_orientations";
/// Orientation distribution of the crack normals.
pub const ORIENTATIONS_CSV: &str = "crack_orientations.csv";
/// Fig. 11 figure.
pub const FIG11: &str = "fig11_crack_map";
/// Cracks per class and height zone.
pub const ZONES_CSV: &str = "crack_zones.csv";
/// Cracks as ParaView discs.
pub const CRACKS_VTP: &str = "cracks.vtp";

/// Column names of `ae_events.csv`. Moments in N·m, position in mm, time in s; T, k, u, v
/// dimensionless, R ratio in per cent; `region` one of `explosion`, `tensile_crack`,
/// `double_couple`, `clvd`, `compressive_crack`, `implosion` or `undefined` (no tensor: the
/// numeric source columns are then empty); `crack_ids` are the `id`s of `cracks.csv` joined by
/// `|`.
pub const AE_EVENT_COLUMNS: [&str; 27] = [
    "id",
    "step",
    "time_s",
    "x_mm",
    "y_mm",
    "z_mm",
    "cracks",
    "m1_nm",
    "m2_nm",
    "m3_nm",
    "m0_nm",
    "mw",
    "t",
    "k",
    "u",
    "v",
    "r_ratio",
    "region",
    "end_step",
    "peak_step",
    "m_xx_nm",
    "m_yy_nm",
    "m_zz_nm",
    "m_xy_nm",
    "m_xz_nm",
    "m_yz_nm",
    "crack_ids",
];

/// Everything the analysis reads, borrowed (SI units).
#[derive(Debug, Clone)]
pub struct AnalysisInput<'a> {
    /// History rows of the run.
    pub history: &'a [HistoryRow],
    /// All cracks of the run (index = crack id).
    pub cracks: &'a [CrackRecord],
    /// AE traces (`CrackTrace::crack` = crack index); cracks without one add nothing to the
    /// moment tensors.
    pub traces: &'a [CrackTrace],
    /// Steps between trace samples.
    pub sample_every: u64,
    /// Radius of every particle (m), for the cracks' length scales.
    pub particle_radii: &'a [f64],
    /// Time step (s), for the wave-based durations.
    pub timestep: f64,
    /// Loading axis: 0 x, 1 y, 2 z. Height zones are taken along it.
    pub axis: usize,
    /// Specimen extent along the loading axis (m); None: the range of the crack positions.
    pub extent: Option<[f64; 2]>,
    /// Specimen outline for the crack map (mm), if known.
    pub outline: Option<CylinderOutline>,
    /// Mineral names (index = mineral id).
    pub minerals: &'a [String],
    /// Plot colour of each mineral (missing ones take the house palette).
    pub colors: &'a [Rgb],
    /// Prefix of every figure title, e.g. `"mudstone ucs: "`.
    pub title_prefix: String,
}

fn axis_index(a: Vec3) -> usize {
    let c = [a.x.abs(), a.y.abs(), a.z.abs()];
    if c[0] >= c[1] && c[0] >= c[2] {
        0
    } else if c[1] >= c[2] {
        1
    } else {
        2
    }
}

impl<'a> AnalysisInput<'a> {
    /// The input of a finished (or running) lab run: its history, cracks and AE traces, the
    /// particle radii, the current time step, the loading axis, the platen positions as the
    /// specimen extent and, for a test loaded along z, the particles' bounding cylinder as the
    /// outline.
    pub fn from_run(run: &'a LabRun, minerals: &'a [String], colors: &'a [Rgb]) -> Self {
        let axis = axis_index(run.axis);
        let walls = run.world.walls.len();
        let extent = run
            .platens
            .iter()
            .all(|&w| w < walls)
            .then(|| {
                let a = plane_position(&run.world, run.platens[0]);
                let b = plane_position(&run.world, run.platens[1]);
                [a.min(b), a.max(b)]
            })
            .filter(|e| e[0].is_finite() && e[1].is_finite() && e[0] < e[1]);
        let p = &run.world.particles;
        let outline = match (axis, extent) {
            (2, Some([z0, z1])) if !p.pos.is_empty() => {
                let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                for (x, r) in p.pos.iter().zip(&p.radius) {
                    for (k, c) in [x.x, x.y].into_iter().enumerate() {
                        lo[k] = lo[k].min(c - r);
                        hi[k] = hi[k].max(c + r);
                    }
                }
                let centre = [0.5 * (lo[0] + hi[0]) * MM, 0.5 * (lo[1] + hi[1]) * MM];
                let radius = 0.5 * (hi[0] - lo[0]).max(hi[1] - lo[1]) * MM;
                radius.is_finite().then_some(CylinderOutline {
                    centre,
                    radius,
                    z_min: z0 * MM,
                    z_max: z1 * MM,
                })
            }
            _ => None,
        };
        Self {
            history: &run.history,
            cracks: &run.cracks,
            traces: &run.ae.traces,
            sample_every: run.ae.sample_every,
            particle_radii: &run.world.particles.radius,
            timestep: run.world.dt(),
            axis,
            extent,
            outline,
            minerals,
            colors,
            title_prefix: format!("{}: ", run.kind.name()),
        }
    }

    /// The analysis crate's input: the history rows and cracks as [`history_point`]s and
    /// [`crack_point`]s, the cracks' AE inputs ([`ae_cracks`]; `path` names the file reported
    /// in its errors), the time step, the loading axis, the extent and the mineral names.
    pub fn record(&self, path: &Path) -> Result<RunRecord<'a>, IoError> {
        Ok(RunRecord {
            history: self.history.iter().map(history_point).collect(),
            cracks: self.cracks.iter().map(crack_point).collect(),
            ae_cracks: ae_cracks(self, path)?,
            timestep: self.timestep,
            axis: self.axis,
            extent: self.extent,
            minerals: self.minerals.to_vec(),
        })
    }
}

/// What [`write_analysis`] returns (the parts of the [`RunAnalysis`] the run layer keeps).
#[derive(Debug, Clone)]
pub struct AnalysisOutput {
    /// For `summary.json`.
    pub summary: AnalysisSummary,
    /// For `history.csv`.
    pub history_columns: AeHistoryColumns,
    /// The AE catalogue.
    pub catalogue: AeCatalogue,
}

/// The analysis crate's class of a crack record.
pub fn crack_class(c: &CrackRecord) -> CrackClass {
    c.class()
}

/// The analysis crate's view of a history row: step, axial strain and stress, and the crack
/// counts per class and per mineral.
pub fn history_point(r: &HistoryRow) -> HistoryPoint {
    HistoryPoint {
        step: r.step,
        axial_strain: r.axial_strain,
        axial_stress: r.axial_stress,
        cracks: ClassCounts {
            intra_tensile: r.cracks.intra_tensile,
            intra_shear: r.cracks.intra_shear,
            inter_tensile: r.cracks.inter_tensile,
            inter_shear: r.cracks.inter_shear,
        },
        cracks_per_mineral: r.cracks.per_mineral.clone(),
    }
}

/// The analysis crate's view of a crack record: position, normal, class, the mineral of its
/// first grain and its step.
pub fn crack_point(c: &CrackRecord) -> CrackPoint {
    CrackPoint {
        position: c.event.position.to_array(),
        normal: c.event.normal.to_array(),
        class: crack_class(c),
        mineral: c.minerals[0],
        step: c.event.step,
    }
}

/// The AE inputs of the cracks: position, step (the trace's start step when it has one),
/// time, the mean radius of the two particles and the trace. `path` names the file reported
/// in errors (a particle id outside `particle_radii`).
pub fn ae_cracks<'a>(input: &AnalysisInput<'a>, path: &Path) -> Result<Vec<AeCrack<'a>>, IoError> {
    let mut trace_of: Vec<Option<&'a CrackTrace>> = vec![None; input.cracks.len()];
    for t in input.traces {
        if let Some(slot) = trace_of.get_mut(t.crack as usize) {
            *slot = Some(t);
        }
    }
    input
        .cracks
        .iter()
        .zip(trace_of)
        .enumerate()
        .map(|(i, (c, t))| {
            let e = &c.event;
            let radius = |p: u32| input.particle_radii.get(p as usize).copied();
            let (Some(r1), Some(r2)) = (radius(e.particle1), radius(e.particle2)) else {
                return Err(IoError::invalid(
                    path,
                    format!(
                        "crack {i} joins particles {} and {}, but there are only {} particle radii",
                        e.particle1,
                        e.particle2,
                        input.particle_radii.len()
                    ),
                ));
            };
            Ok(AeCrack {
                position: e.position.to_array(),
                step: t.map_or(e.step, |t| t.step0),
                time: e.time,
                length_scale: 0.5 * (r1 + r2),
                trace: t.map_or(&[], |t| t.samples.as_slice()),
                sample_every: input.sample_every.max(1),
            })
        })
        .collect()
}

fn analysis_error(path: &Path, what: &str, e: impl std::fmt::Display) -> IoError {
    IoError::invalid(path, format!("{what}: {e}"))
}

/// An [`analyze_run`] error as an [`IoError`] on the file of the step that failed.
fn run_analysis_error(dir: &Path, e: AnalysisError) -> IoError {
    match e {
        AnalysisError::Run { step, source } => {
            let file = match step {
                RunStep::AeCatalogue => AE_EVENTS_CSV,
                RunStep::Orientations => ORIENTATIONS_CSV,
                RunStep::HeightZones => ZONES_CSV,
            };
            analysis_error(&dir.join(file), &step.to_string(), source)
        }
        e => analysis_error(&dir.join(AE_EVENTS_CSV), "AE analysis failed", e),
    }
}

fn region_key(r: Option<SourceRegion>) -> &'static str {
    match r {
        Some(SourceRegion::Explosion) => "explosion",
        Some(SourceRegion::TensileCrack) => "tensile_crack",
        Some(SourceRegion::DoubleCouple) => "double_couple",
        Some(SourceRegion::Clvd) => "clvd",
        Some(SourceRegion::CompressiveCrack) => "compressive_crack",
        Some(SourceRegion::Implosion) => "implosion",
        None => "undefined",
    }
}

fn num(x: f64) -> String {
    format!("{x:?}")
}

/// Writes `ae_events.csv` (columns [`AE_EVENT_COLUMNS`]).
pub fn write_ae_events(path: impl AsRef<Path>, catalogue: &AeCatalogue) -> Result<(), IoError> {
    let rows: Vec<Vec<String>> = catalogue
        .events
        .iter()
        .map(|e| {
            let mut row = vec![
                e.id.to_string(),
                e.start_step.to_string(),
                format!("{:e}", e.start_time),
                format!("{:.6}", e.centroid[0] * MM),
                format!("{:.6}", e.centroid[1] * MM),
                format!("{:.6}", e.centroid[2] * MM),
                e.crack_count().to_string(),
            ];
            match e.source {
                Some(s) => row.extend(
                    [
                        s.eigenvalues[0],
                        s.eigenvalues[1],
                        s.eigenvalues[2],
                        s.m0,
                        s.mw,
                        s.t,
                        s.k,
                        s.u,
                        s.v,
                        s.r_ratio,
                    ]
                    .map(num),
                ),
                None => row.extend(std::iter::repeat_n(String::new(), 10)),
            }
            row.push(region_key(e.region()).to_string());
            row.push(e.end_step.to_string());
            row.push(e.peak_step.map_or(String::new(), |s| s.to_string()));
            match e.tensor {
                Some(t) => {
                    let m = t.components();
                    row.extend([m[0][0], m[1][1], m[2][2], m[0][1], m[0][2], m[1][2]].map(num));
                }
                None => row.extend(std::iter::repeat_n(String::new(), 6)),
            }
            let ids: Vec<String> = e.cracks.iter().map(|c| c.to_string()).collect();
            row.push(ids.join("|"));
            row
        })
        .collect();
    write_text_rows(path, &AE_EVENT_COLUMNS, &rows)
}

/// Writes the cracks as discs (`.vtp`, mm) with `mode` (0 tensile, 1 shear), `location`
/// (0 intra, 1 inter), `class` (0 ITC, 1 ISC, 2 GBTC, 3 GBSC), `mineral1`, `mineral2`,
/// `grain1`, `grain2`, `step`, `energy_j` and `ae_event` (the event id, −1 without one).
pub fn write_crack_vtp(
    path: impl AsRef<Path>,
    cracks: &[CrackRecord],
    crack_event: &[usize],
) -> Result<(), IoError> {
    let to_i32 = |v: u64| i32::try_from(v).unwrap_or(i32::MAX);
    let centres: Vec<[f64; 3]> = cracks
        .iter()
        .map(|c| (c.event.position * MM).to_array())
        .collect();
    let normals: Vec<[f64; 3]> = cracks.iter().map(|c| c.event.normal.to_array()).collect();
    let radii: Vec<f64> = cracks.iter().map(|c| c.event.radius * MM).collect();
    let mode: Vec<i32> = cracks
        .iter()
        .map(|c| i32::from(c.event.mode == BreakMode::Shear))
        .collect();
    let location: Vec<i32> = cracks
        .iter()
        .map(|c| i32::from(c.place == CrackPlace::Inter))
        .collect();
    let class: Vec<i32> = cracks.iter().map(|c| crack_class(c) as i32).collect();
    let m1: Vec<i32> = cracks.iter().map(|c| i32::from(c.minerals[0])).collect();
    let m2: Vec<i32> = cracks.iter().map(|c| i32::from(c.minerals[1])).collect();
    let g1: Vec<i32> = cracks
        .iter()
        .map(|c| to_i32(u64::from(c.grains[0])))
        .collect();
    let g2: Vec<i32> = cracks
        .iter()
        .map(|c| to_i32(u64::from(c.grains[1])))
        .collect();
    let step: Vec<f64> = cracks.iter().map(|c| c.event.step as f64).collect();
    let energy: Vec<f64> = cracks.iter().map(|c| c.event.released_energy).collect();
    let event: Vec<i32> = (0..cracks.len())
        .map(|i| crack_event.get(i).map_or(-1, |&e| to_i32(e as u64)))
        .collect();
    VtkDiscs::new(&centres, &normals, &radii)
        .scalar_i32("mode", &mode)
        .scalar_i32("location", &location)
        .scalar_i32("class", &class)
        .scalar_i32("mineral1", &m1)
        .scalar_i32("mineral2", &m2)
        .scalar_i32("grain1", &g1)
        .scalar_i32("grain2", &g2)
        .scalar_f64("step", &step)
        .scalar_f64("energy_j", &energy)
        .scalar_i32("ae_event", &event)
        .write(path)
}

/// Writes the orientation distribution as CSV: ring, sector, colatitude and azimuth ranges
/// (degrees), the cell's centre axis, its solid angle (sr), the count and the density
/// count/(total·solid angle) (1/sr).
pub fn write_orientations(
    path: impl AsRef<Path>,
    d: &OrientationDistribution,
) -> Result<(), IoError> {
    let density = d.density();
    let rows: Vec<[f64; 12]> = d
        .cells
        .iter()
        .zip(&density)
        .map(|(c, &rho)| {
            [
                c.ring as f64,
                c.sector as f64,
                c.colatitude_deg[0],
                c.colatitude_deg[1],
                c.azimuth_deg[0],
                c.azimuth_deg[1],
                c.centre[0],
                c.centre[1],
                c.centre[2],
                c.solid_angle,
                c.count as f64,
                rho,
            ]
        })
        .collect();
    gbdem_output::table::write_rows(
        path,
        &[
            "ring",
            "sector",
            "colatitude_min_deg",
            "colatitude_max_deg",
            "azimuth_min_deg",
            "azimuth_max_deg",
            "centre_x",
            "centre_y",
            "centre_z",
            "solid_angle_sr",
            "count",
            "density_per_sr",
        ],
        &rows,
    )
}

/// Writes `crack_zones.csv`: zone, bounds (mm) and the four class counts plus the total.
pub fn write_zones(path: impl AsRef<Path>, zones: &[ZoneSummary]) -> Result<(), IoError> {
    let rows: Vec<Vec<String>> = zones
        .iter()
        .map(|z| {
            vec![
                z.zone.clone(),
                format!("{:.6}", z.z_min_mm),
                format!("{:.6}", z.z_max_mm),
                z.intra_tensile.to_string(),
                z.intra_shear.to_string(),
                z.inter_tensile.to_string(),
                z.inter_shear.to_string(),
                z.total.to_string(),
            ]
        })
        .collect();
    write_text_rows(
        path,
        &[
            "zone", "z_min_mm", "z_max_mm", "itc", "isc", "gbtc", "gbsc", "total",
        ],
        &rows,
    )
}

fn region_style(r: SourceRegion) -> (i32, Rgb) {
    match r {
        SourceRegion::Explosion => (0, Rgb::ORANGE),
        SourceRegion::TensileCrack => (1, Rgb::RED),
        SourceRegion::DoubleCouple => (2, Rgb::BLUE),
        SourceRegion::Clvd => (3, Rgb::GREEN),
        SourceRegion::CompressiveCrack => (4, Rgb::PURPLE),
        SourceRegion::Implosion => (5, Rgb::BROWN),
    }
}

const REGIONS: [SourceRegion; 6] = [
    SourceRegion::Explosion,
    SourceRegion::TensileCrack,
    SourceRegion::DoubleCouple,
    SourceRegion::Clvd,
    SourceRegion::CompressiveCrack,
    SourceRegion::Implosion,
];

/// Fig. 8: the Hudson plot of the events with a tensor and its CSV (kind, name, u, v, T, k,
/// region; the labelled reference sources first).
fn write_fig8(dir: &Path, prefix: &str, catalogue: &AeCatalogue) -> Result<(), IoError> {
    let refs = uv_reference_points();
    let mut rows: Vec<Vec<String>> = refs
        .iter()
        .map(|p| {
            vec![
                "reference".to_string(),
                p.name.clone(),
                num(p.u),
                num(p.v),
                num(p.t),
                num(p.k),
                String::new(),
            ]
        })
        .collect();
    let mut uv = Vec::new();
    let mut groups = Vec::new();
    for e in &catalogue.events {
        if let Some(s) = e.source {
            uv.push([s.u, s.v]);
            groups.push(region_style(s.region).0);
            rows.push(vec![
                "event".to_string(),
                e.id.to_string(),
                num(s.u),
                num(s.v),
                num(s.t),
                num(s.k),
                region_key(Some(s.region)).to_string(),
            ]);
        }
    }
    write_text_rows(
        dir.join(format!("{FIG8}.csv")),
        &["kind", "name", "u", "v", "t", "k", "region"],
        &rows,
    )?;
    let styles: Vec<Category> = REGIONS
        .iter()
        .map(|&r| {
            let (id, color) = region_style(r);
            Category::new(id, r.label(), color)
        })
        .collect();
    let mut plot = HudsonPlot::new(format!("{prefix}Hudson T-k source types (u-v plot)"), &uv)
        .groups(&groups, styles);
    for p in &refs {
        plot = plot.reference(p.name.clone(), p.u, p.v);
    }
    plot.legend = LegendPosition::UpperLeft;
    hudson_plot(dir.join(format!("{FIG8}.png")), &plot)
}

/// Writes all analysis outputs of `run` into `dir` (created if missing); see the module
/// documentation for the files. `names` and `colors` are the mineral names and plot colours
/// (index = mineral id), `config` the AE settings and `waves` the specimen's wave speeds (m/s;
/// see [`WaveSpeeds::from_elastic`]).
pub fn write_analysis(
    dir: &Path,
    run: &LabRun,
    names: &[String],
    colors: &[Rgb],
    config: &AeConfig,
    waves: WaveSpeeds,
) -> Result<AnalysisOutput, IoError> {
    write_analysis_input(
        dir,
        &AnalysisInput::from_run(run, names, colors),
        config,
        waves,
    )
}

/// [`write_analysis`] from plain borrowed data: converts `input` into the analysis crate's
/// [`RunRecord`] ([`AnalysisInput::record`]), analyses it with [`analyze_run`] and writes the
/// files with [`write_run_analysis`].
pub fn write_analysis_input(
    dir: &Path,
    input: &AnalysisInput<'_>,
    config: &AeConfig,
    waves: WaveSpeeds,
) -> Result<AnalysisOutput, IoError> {
    std::fs::create_dir_all(dir).map_err(|error| IoError::Write {
        path: dir.to_path_buf(),
        error,
    })?;
    let record = input.record(&dir.join(AE_EVENTS_CSV))?;
    let analysis = analyze_run(&record, config, waves).map_err(|e| run_analysis_error(dir, e))?;
    write_run_analysis(dir, input, &record, &analysis)?;
    let RunAnalysis {
        summary,
        history_columns,
        catalogue,
        ..
    } = analysis;
    Ok(AnalysisOutput {
        summary,
        history_columns,
        catalogue,
    })
}

/// Writes the files of the module documentation into `dir` (which must exist) from
/// `analysis`, the [`analyze_run`] of `record` (the series, crack normals and mineral names
/// come from `record`); `input`, the data `record` was built from, gives the crack records
/// for the crack map and `cracks.vtp`, the mineral colours, the outline and the title prefix.
pub fn write_run_analysis(
    dir: &Path,
    input: &AnalysisInput<'_>,
    record: &RunRecord<'_>,
    analysis: &RunAnalysis,
) -> Result<(), IoError> {
    let file = |name: &str| -> PathBuf { dir.join(name) };
    let prefix = input.title_prefix.as_str();
    let catalogue = &analysis.catalogue;
    let history_columns = &analysis.history_columns;

    // AE catalogue
    write_ae_events(file(AE_EVENTS_CSV), catalogue)?;

    // history series
    let h = &record.history;
    let strain: Vec<f64> = h.iter().map(|r| r.axial_strain * 100.0).collect();
    let stress: Vec<f64> = h.iter().map(|r| r.axial_stress * MPA).collect();
    let steps: Vec<f64> = h.iter().map(|r| r.step as f64).collect();
    let raw_strain: Vec<f64> = h.iter().map(|r| r.axial_strain).collect();
    let x_label = "axial strain (%)";
    let stress_label = "axial stress (MPa)";

    // Fig. 4
    write_columns(
        file(&format!("{FIG4}.csv")),
        &[
            ("step", &steps),
            ("axial_strain", &raw_strain),
            ("axial_stress_mpa", &stress),
            ("ae_events", &history_columns.ae_events),
            (
                "ae_events_cumulative",
                &history_columns.ae_events_cumulative,
            ),
        ],
    )?;
    let fig4 = DualAxisChart::new(
        format!("{prefix}stress, AE events and cumulative AE"),
        x_label,
        stress_label,
        "AE events (count)",
    )
    .left(Series::new("stress", &strain, &stress).color(Rgb::BLACK))
    .right(
        Series::new(
            "AE events per interval",
            &strain,
            &history_columns.ae_events,
        )
        .color(Rgb::BLUE),
    )
    .right(
        Series::new(
            "cumulative AE events",
            &strain,
            &history_columns.ae_events_cumulative,
        )
        .color(Rgb::RED),
    );
    dual_axis_chart(file(&format!("{FIG4}.png")), &fig4)?;

    // Fig. 5
    let series =
        |f: fn(&HistoryPoint) -> u64| -> Vec<f64> { h.iter().map(|r| f(r) as f64).collect() };
    let itc = series(|r| r.cracks.intra_tensile);
    let isc = series(|r| r.cracks.intra_shear);
    let gbtc = series(|r| r.cracks.inter_tensile);
    let gbsc = series(|r| r.cracks.inter_shear);
    write_columns(
        file(&format!("{FIG5}.csv")),
        &[
            ("step", &steps),
            ("axial_strain", &raw_strain),
            ("axial_stress_mpa", &stress),
            ("itc", &itc),
            ("isc", &isc),
            ("gbtc", &gbtc),
            ("gbsc", &gbsc),
        ],
    )?;
    let fig5 = DualAxisChart::new(
        format!("{prefix}stress and crack classes"),
        x_label,
        stress_label,
        "cracks (count)",
    )
    .left(Series::new("stress", &strain, &stress).color(Rgb::BLACK))
    .right(Series::new("ITC (intra-grain tensile)", &strain, &itc).color(Rgb::ORANGE))
    .right(Series::new("ISC (intra-grain shear)", &strain, &isc).color(Rgb::RED))
    .right(Series::new("GBTC (grain-boundary tensile)", &strain, &gbtc).color(Rgb::GREEN))
    .right(Series::new("GBSC (grain-boundary shear)", &strain, &gbsc).color(Rgb::BLUE));
    dual_axis_chart(file(&format!("{FIG5}.png")), &fig5)?;

    // Fig. 6
    let n_minerals = record.minerals.len();
    let per_mineral: Vec<Vec<f64>> = (0..n_minerals)
        .map(|m| {
            h.iter()
                .map(|r| r.cracks_per_mineral.get(m).copied().unwrap_or(0) as f64)
                .collect()
        })
        .collect();
    let inter_hist = series(|r| r.cracks.inter());
    let mineral_cols: Vec<String> = record
        .minerals
        .iter()
        .map(|m| format!("cracks_{m}"))
        .collect();
    let mut cols: Vec<(&str, &[f64])> = vec![
        ("step", &steps),
        ("axial_strain", &raw_strain),
        ("axial_stress_mpa", &stress),
    ];
    for (name, v) in mineral_cols.iter().zip(&per_mineral) {
        cols.push((name.as_str(), v.as_slice()));
    }
    cols.push(("cracks_inter_grain", &inter_hist));
    write_columns(file(&format!("{FIG6}.csv")), &cols)?;
    let mut fig6 = DualAxisChart::new(
        format!("{prefix}stress and cracks per mineral"),
        x_label,
        stress_label,
        "cracks (count)",
    )
    .left(Series::new("stress", &strain, &stress).color(Rgb::BLACK));
    for (m, v) in per_mineral.iter().enumerate() {
        let color = input.colors.get(m).copied().unwrap_or(Rgb::palette(m));
        fig6 = fig6.right(
            Series::new(format!("{} (intra-grain)", record.minerals[m]), &strain, v).color(color),
        );
    }
    fig6 = fig6.right(
        Series::new("inter-grain", &strain, &inter_hist)
            .color(Rgb::GREY)
            .dashed(),
    );
    dual_axis_chart(file(&format!("{FIG6}.png")), &fig6)?;

    // Fig. 8
    write_fig8(dir, prefix, catalogue)?;

    // Fig. 9
    let normals: Vec<[f64; 3]> = record.cracks.iter().map(|c| c.normal).collect();
    let orientation = &analysis.orientation;
    write_orientations(file(ORIENTATIONS_CSV), orientation)?;
    let net = Stereonet::new(
        format!(
            "{prefix}crack normals (equal-area, lower hemisphere), n = {}",
            orientation.total
        ),
        &normals,
    )
    .mode(StereonetMode::PointsAndDensity);
    stereonet(file(&format!("{FIG9}.png")), &net)?;

    // Fig. 11
    let points: Vec<[f64; 3]> = input
        .cracks
        .iter()
        .map(|c| (c.event.position * MM).to_array())
        .collect();
    let cats: Vec<i32> = input
        .cracks
        .iter()
        .map(|c| i32::from(c.place == CrackPlace::Intra))
        .collect();
    let map_rows: Vec<Vec<String>> = input
        .cracks
        .iter()
        .zip(&points)
        .enumerate()
        .map(|(i, (c, p))| {
            vec![
                i.to_string(),
                format!("{:.6}", p[0]),
                format!("{:.6}", p[1]),
                format!("{:.6}", p[2]),
                match c.place {
                    CrackPlace::Intra => "intra".into(),
                    CrackPlace::Inter => "inter".into(),
                },
                crack_class(c).abbreviation().to_string(),
            ]
        })
        .collect();
    write_text_rows(
        file(&format!("{FIG11}.csv")),
        &["id", "x_mm", "y_mm", "z_mm", "location", "class"],
        &map_rows,
    )?;
    let mut views = SideViews::new(
        format!("{prefix}crack map ({} cracks)", input.cracks.len()),
        &points,
        &cats,
        vec![
            Category::new(0, "inter-grain", Rgb::BLACK),
            Category::new(1, "intra-grain", Rgb::RED),
        ],
    );
    if let Some(o) = input.outline {
        views = views.outline(o);
    }
    side_views(file(&format!("{FIG11}.png")), &views)?;

    // cracks.vtp
    write_crack_vtp(file(CRACKS_VTP), input.cracks, &catalogue.crack_event)?;

    // height zones
    write_zones(file(ZONES_CSV), &analysis.summary.height_zones)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::cracks::write_cracks;
    use gbdem_analysis::ae::AePreset;
    use gbdem_engine::{BondKind, CrackEvent};
    use gbdem_lab::CrackCounts;
    use gbdem_output::testutil::TempDir;

    const R: f64 = 0.72e-3;

    fn names() -> Vec<String> {
        ["quartz", "feldspar", "clay", "other"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// A dipole trace of force `f` (N) along `n` at lever ±R about `x`.
    fn dipole_trace(x: Vec3, n: Vec3, f: f64, step0: u64, crack: u32) -> CrackTrace {
        let pts = [(x + n * R, n * f), (x - n * R, -n * f)];
        let mut s = [0.0f32; 12];
        for (p, df) in pts {
            for i in 0..3 {
                for j in 0..3 {
                    s[3 * i + j] += (df[i] * p[j]) as f32;
                }
                s[9 + i] += df[i] as f32;
            }
        }
        let mut samples = vec![[0.0f32; 12]];
        samples.extend(std::iter::repeat_n(s, 30));
        CrackTrace {
            crack,
            step0,
            samples,
        }
    }

    struct Synthetic {
        cracks: Vec<CrackRecord>,
        traces: Vec<CrackTrace>,
        history: Vec<HistoryRow>,
        radii: Vec<f64>,
    }

    /// 80 cracks in a 50 × 100 mm cylinder, every class and mineral, one every 13 steps at
    /// scattered places (so most are their own AE event), history rows every 100 steps.
    fn synthetic() -> Synthetic {
        let mut cracks = Vec::new();
        let mut traces = Vec::new();
        for i in 0..80u32 {
            let f = f64::from(i);
            let pos = Vec3::new(
                0.02 * (f * 0.77).sin(),
                0.02 * (f * 1.31).cos(),
                0.05 + 0.049 * (f * 0.53).sin(),
            );
            let normal =
                Vec3::new((f * 0.3).cos(), (f * 0.3).sin(), 0.4 * (f * 0.9).cos()).normalize();
            let mode = if i % 3 == 0 {
                BreakMode::Tensile
            } else {
                BreakMode::Shear
            };
            let intra = i % 5 < 3;
            let mineral = (i % 4) as u8;
            let step = 50 + 13 * u64::from(i);
            let event = CrackEvent {
                step,
                time: step as f64 * 1.7e-7,
                position: pos,
                normal,
                radius: 0.5e-3,
                area: std::f64::consts::PI * 0.25e-6,
                mode,
                kind: if intra {
                    BondKind::ParallelBond
                } else {
                    BondKind::SmoothJoint
                },
                particle1: 2 * i,
                particle2: 2 * i + 1,
                normal_force: -11.4,
                shear_force: Vec3::ZERO,
                twist_moment: 0.0,
                bend_moment: Vec3::ZERO,
                released_energy: 5e-5,
            };
            cracks.push(CrackRecord {
                event,
                place: if intra {
                    CrackPlace::Intra
                } else {
                    CrackPlace::Inter
                },
                grains: if intra { [i, i] } else { [i, i + 1] },
                minerals: [mineral, (mineral + 1) % 4],
                axial_strain: step as f64 * 1e-5,
                axial_stress: 1e6 * f,
            });
            // every fifth crack has no trace
            if i % 5 != 4 {
                traces.push(dipole_trace(pos, normal, 5.0 + f, step, i));
            }
        }
        let mut history = Vec::new();
        let mut counts = CrackCounts::new(4);
        let mut next = 0;
        for step in (0..=1200).step_by(100) {
            while next < cracks.len() && cracks[next].event.step <= step {
                counts.add(&cracks[next]);
                next += 1;
            }
            let eps = step as f64 * 1e-5;
            history.push(HistoryRow {
                step,
                time: step as f64 * 1.7e-7,
                axial_strain: eps,
                lateral_strain: -0.25 * eps,
                volumetric_strain: 0.5 * eps,
                axial_stress: 2.5e9 * eps * (1.0 - eps / 0.03),
                lateral_stress: 0.0,
                cracks: counts.clone(),
            });
        }
        Synthetic {
            cracks,
            traces,
            history,
            radii: vec![R; 160],
        }
    }

    fn input<'a>(s: &'a Synthetic, minerals: &'a [String]) -> AnalysisInput<'a> {
        AnalysisInput {
            history: &s.history,
            cracks: &s.cracks,
            traces: &s.traces,
            sample_every: 2,
            particle_radii: &s.radii,
            timestep: 1.7e-7,
            axis: 2,
            extent: Some([0.0, 0.1]),
            outline: Some(CylinderOutline {
                centre: [0.0, 0.0],
                radius: 25.0,
                z_min: 0.0,
                z_max: 100.0,
            }),
            minerals,
            colors: &[Rgb::RED, Rgb::PURPLE, Rgb::YELLOW],
            title_prefix: "test: ".into(),
        }
    }

    fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
        let mut r = csv::Reader::from_path(path).unwrap();
        let header = r.headers().unwrap().iter().map(String::from).collect();
        let rows = r
            .records()
            .map(|rec| rec.unwrap().iter().map(String::from).collect())
            .collect();
        (header, rows)
    }

    fn column(header: &[String], name: &str) -> usize {
        header.iter().position(|h| h == name).unwrap()
    }

    #[test]
    fn writes_every_file_and_counts_match_cracks_csv() {
        let dir = TempDir::new();
        let out_dir = dir.path().join("analysis");
        let s = synthetic();
        let minerals = names();
        let waves = WaveSpeeds::from_elastic(2.75e9, 0.283, 2700.0).unwrap();
        let out =
            write_analysis_input(&out_dir, &input(&s, &minerals), &AeConfig::default(), waves)
                .unwrap();
        for f in [
            AE_EVENTS_CSV.to_string(),
            format!("{FIG4}.png"),
            format!("{FIG4}.csv"),
            format!("{FIG5}.png"),
            format!("{FIG5}.csv"),
            format!("{FIG6}.png"),
            format!("{FIG6}.csv"),
            format!("{FIG8}.png"),
            format!("{FIG8}.csv"),
            format!("{FIG9}.png"),
            ORIENTATIONS_CSV.to_string(),
            format!("{FIG11}.png"),
            format!("{FIG11}.csv"),
            ZONES_CSV.to_string(),
            CRACKS_VTP.to_string(),
        ] {
            let p = out_dir.join(&f);
            assert!(
                p.exists() && std::fs::metadata(&p).unwrap().len() > 0,
                "{f}"
            );
        }

        // class counts in the summary equal those of cracks.csv
        let cracks_csv = out_dir.join("cracks.csv");
        write_cracks(&cracks_csv, &s.cracks, &minerals).unwrap();
        let (hdr, rows) = read_csv(&cracks_csv);
        let (mode, loc, min) = (
            column(&hdr, "mode"),
            column(&hdr, "location"),
            column(&hdr, "minerals"),
        );
        let count =
            |m: &str, l: &str| rows.iter().filter(|r| r[mode] == m && r[loc] == l).count() as u64;
        let c = &out.summary.cracks;
        assert_eq!(c.total, rows.len() as u64);
        assert_eq!(c.intra_tensile, count("tensile", "intra"));
        assert_eq!(c.intra_shear, count("shear", "intra"));
        assert_eq!(c.inter_tensile, count("tensile", "inter"));
        assert_eq!(c.inter_shear, count("shear", "inter"));
        assert_eq!(c.shear, c.intra_shear + c.inter_shear);
        assert_eq!(c.shear_fraction, Some(c.shear as f64 / c.total as f64));
        assert_eq!(
            c.inter_grain_fraction,
            Some(c.inter_grain as f64 / c.total as f64)
        );
        for (k, name) in minerals.iter().enumerate() {
            let n = rows
                .iter()
                .filter(|r| r[loc] == "intra" && r[min] == *name)
                .count() as u64;
            assert_eq!(out.summary.cracks_per_mineral[k].cracks, n, "{name}");
        }
        let inter = out.summary.cracks_per_mineral.last().unwrap();
        assert_eq!(
            (inter.mineral.as_str(), inter.cracks),
            ("inter-grain", c.inter_grain)
        );
        // and those of the last history row
        let last = &s.history.last().unwrap().cracks;
        assert_eq!(
            (
                last.intra_tensile,
                last.intra_shear,
                last.inter_tensile,
                last.inter_shear
            ),
            (
                c.intra_tensile,
                c.intra_shear,
                c.inter_tensile,
                c.inter_shear
            )
        );

        // ae_events.csv: one row per event, every crack in exactly one event
        let (hdr, ev) = read_csv(&out_dir.join(AE_EVENTS_CSV));
        assert_eq!(hdr, AE_EVENT_COLUMNS);
        assert_eq!(ev.len(), out.summary.ae.events);
        let ids = column(&hdr, "crack_ids");
        let mut all: Vec<usize> = ev
            .iter()
            .flat_map(|r| {
                r[ids]
                    .split('|')
                    .map(|x| x.parse::<usize>().unwrap())
                    .collect::<Vec<_>>()
            })
            .collect();
        all.sort_unstable();
        assert_eq!(all, (0..s.cracks.len()).collect::<Vec<_>>());
        let ae = &out.summary.ae;
        assert_eq!(ae.preset, "hazzard-young");
        assert_eq!(ae.source_regions.total(), ae.events);
        assert!(ae.events_with_tensor > 0);
        // dipoles: tensile-crack region, Mw in the DEM lab range
        assert_eq!(ae.source_regions.tensile_crack, ae.events_with_tensor);
        let (lo, hi) = (ae.mw_min.unwrap(), ae.mw_max.unwrap());
        assert!(lo > -9.0 && hi < -6.0, "Mw {lo} .. {hi}");
        let mw = column(&hdr, "mw");
        let region = column(&hdr, "region");
        for r in &ev {
            assert_eq!(r[mw].is_empty(), r[region] == "undefined");
        }

        // history columns
        let hc = &out.history_columns;
        assert_eq!(hc.ae_events.len(), s.history.len());
        assert_eq!(hc.ae_events.iter().sum::<f64>(), ae.events as f64);
        assert_eq!(*hc.ae_events_cumulative.last().unwrap(), ae.events as f64);
        let mut run = 0.0;
        for (a, c) in hc.ae_events.iter().zip(&hc.ae_events_cumulative) {
            run += a;
            assert_eq!(run, *c);
        }
        let hist = out_dir.join("history.csv");
        crate::report::history::write_history(&hist, &s.history, &minerals, &hc.extra()).unwrap();
        let (hdr, _) = read_csv(&hist);
        assert!(hdr.contains(&"ae_events_cumulative".to_string()));

        // zones and orientations sum to the crack count
        let zones: u64 = out.summary.height_zones.iter().map(|z| z.total).sum();
        assert_eq!(zones, c.total);
        assert_eq!(out.summary.height_zones[0].zone, "top");
        assert!((out.summary.height_zones[0].z_max_mm - 100.0).abs() < 1e-9);
        assert_eq!(out.summary.orientation.normals, c.total);
        let (hdr, cells) = read_csv(&out_dir.join(ORIENTATIONS_CSV));
        let cnt = column(&hdr, "count");
        let sum: f64 = cells.iter().map(|r| r[cnt].parse::<f64>().unwrap()).sum();
        assert_eq!(sum, c.total as f64);
        assert_eq!(cells.len(), out.summary.orientation.cells);

        // the summary serialises
        let json = serde_json::to_value(&out.summary).unwrap();
        assert_eq!(json["cracks"]["total"], c.total);
        assert!(json["ae"]["source_regions"]["double_couple"].is_number());
    }

    #[test]
    fn presets_change_only_the_catalogue_and_empty_runs_work() {
        let dir = TempDir::new();
        let s = synthetic();
        let minerals = names();
        let waves = WaveSpeeds {
            p: 1800.0,
            s: 1000.0,
        };
        let mut events = Vec::new();
        for p in AePreset::ALL {
            let out = write_analysis_input(
                dir.path(),
                &input(&s, &minerals),
                &AeConfig::preset(p),
                waves,
            )
            .unwrap();
            assert_eq!(out.summary.ae.preset, p.name());
            assert_eq!(out.summary.cracks.total, 80);
            events.push(out.summary.ae.events);
        }
        // Zhao's 6 R window merges fewer cracks than YADE's 5 D
        assert!(events[1] >= events[2], "{events:?}");

        // no cracks, no history
        let empty = Synthetic {
            cracks: Vec::new(),
            traces: Vec::new(),
            history: Vec::new(),
            radii: Vec::new(),
        };
        let mut inp = input(&empty, &minerals);
        inp.extent = None;
        let out = write_analysis_input(dir.path(), &inp, &AeConfig::default(), waves).unwrap();
        assert_eq!(out.summary.ae.events, 0);
        assert!(out.summary.height_zones.is_empty());
        assert_eq!(out.summary.cracks.shear_fraction, None);

        // a crack that names a missing particle is reported, not a panic
        let mut bad = synthetic();
        bad.radii.truncate(10);
        let e = write_analysis_input(
            dir.path(),
            &input(&bad, &minerals),
            &AeConfig::default(),
            waves,
        )
        .unwrap_err();
        assert!(matches!(e, IoError::InvalidInput { .. }), "{e}");
        // so are bad wave speeds
        let e = write_analysis_input(
            dir.path(),
            &input(&s, &minerals),
            &AeConfig::default(),
            WaveSpeeds { p: 0.0, s: 0.0 },
        )
        .unwrap_err();
        assert!(e.to_string().contains("AE analysis failed"), "{e}");
        assert!(
            matches!(&e, IoError::InvalidInput { path, .. } if path.ends_with(AE_EVENTS_CSV)),
            "{e}"
        );
        // and a bad extent, on the zone file
        let mut inp = input(&s, &minerals);
        inp.extent = Some([0.1, 0.0]);
        let e = write_analysis_input(dir.path(), &inp, &AeConfig::default(), waves).unwrap_err();
        assert!(
            matches!(&e, IoError::InvalidInput { path, message }
                if path.ends_with(ZONES_CSV) && message.starts_with("height zones failed: ")),
            "{e}"
        );
    }

    #[test]
    fn the_record_carries_the_lab_data() {
        let s = synthetic();
        let minerals = names();
        let inp = input(&s, &minerals);
        let r = inp.record(Path::new(AE_EVENTS_CSV)).unwrap();
        assert_eq!((r.history.len(), r.cracks.len()), (s.history.len(), 80));
        assert_eq!(r.ae_cracks.len(), 80);
        assert_eq!(
            (r.axis, r.extent, r.timestep),
            (2, Some([0.0, 0.1]), 1.7e-7)
        );
        assert_eq!(r.minerals, minerals);
        for (p, c) in r.cracks.iter().zip(&s.cracks) {
            assert_eq!(p.position, c.event.position.to_array());
            assert_eq!(p.normal, c.event.normal.to_array());
            assert_eq!(p.class, crack_class(c));
            assert_eq!((p.mineral, p.step), (c.minerals[0], c.event.step));
        }
        let (last, lab) = (r.history.last().unwrap(), &s.history.last().unwrap().cracks);
        assert_eq!(last.cracks.total(), lab.total);
        assert_eq!(last.cracks.inter(), lab.inter());
        assert_eq!(last.cracks_per_mineral, lab.per_mineral);
    }
}
