//! The files a finished lab run leaves in its folder: `summary.json`, `history.csv`,
//! `cracks.csv`, the crack and AE analysis, `stress_strain.csv` and its figure, the snapshots;
//! and the Table-1 comparison of `characterize`.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use crate::report::snapshot::{
    ParticleFrame, SnapshotEntry, write_crack_discs, write_particles, write_series,
};
use anyhow::{Context, Result};
use gbdem_engine::Vec3;
use gbdem_lab::summary::{LabSummary, Threshold};
use gbdem_output::plot::{StressStrainChart, stress_strain_chart};

use crate::folder::{version, write_json};
use crate::model::Model;
use crate::state::{FRAMES_FILE, RunState};
use crate::summary::{
    CharacterizeSummary, CrackFractions, CrackTotals, RunSummary, SUMMARY_FILE, SUMMARY_VERSION,
    SpecimenSummary, TableRow, Thresholds,
};

fn mpa(v: f64) -> f64 {
    v * 1e-6
}

fn thresholds_mpa(list: &[Threshold]) -> BTreeMap<String, Option<f64>> {
    list.iter()
        .map(|t| (t.method.clone(), t.stress.map(mpa)))
        .collect()
}

/// The preferred σci for figures and tables: the lateral-strain response (objective), else
/// the crack volumetric strain, else the crack count.
pub fn preferred_ci(s: &LabSummary) -> Option<f64> {
    [
        "lateral_strain_response",
        "crack_volumetric_strain",
        "crack_count",
    ]
    .iter()
    .find_map(|m| {
        s.sigma_ci
            .iter()
            .find(|t| t.method == *m)
            .and_then(|t| t.stress)
    })
}

/// The preferred σcd: the volumetric-strain reversal, else the crack count.
pub fn preferred_cd(s: &LabSummary) -> Option<f64> {
    ["volumetric_reversal", "crack_count"].iter().find_map(|m| {
        s.sigma_cd
            .iter()
            .find(|t| t.method == *m)
            .and_then(|t| t.stress)
    })
}

/// The summary of one lab run (without the crack and AE analysis).
fn run_summary(state: &RunState, s: &LabSummary, model: &Model) -> RunSummary {
    let names = model.config.mineral_names();
    let mut per_mineral: BTreeMap<String, u64> = names
        .iter()
        .enumerate()
        .map(|(k, n)| (n.clone(), s.cracks.per_mineral.get(k).copied().unwrap_or(0)))
        .collect();
    per_mineral.insert("inter_grain".into(), s.cracks.inter());
    let specimen: SpecimenSummary =
        serde_json::from_str(&state.specimen_summary).unwrap_or_default();
    let peak = Some(mpa(s.peak_stress));
    let (ucs, tensile, sigma1, confinement) = match s.test.as_str() {
        "brazilian" => (None, peak, None, None),
        "triaxial" => (peak, None, peak, Some(s.confinement.map(mpa))),
        _ => (peak, None, None, None),
    };
    RunSummary {
        summary_version: SUMMARY_VERSION,
        test: s.test.clone(),
        ucs_mpa: ucs,
        tensile_strength_mpa: tensile,
        peak_sigma1_mpa: sigma1,
        // a triaxial run's σ3 is always known
        confinement_mpa: confinement.flatten(),
        young_gpa: s.young_tangent.map(|e| e * 1e-9),
        young_secant_gpa: s.young_secant.map(|e| e * 1e-9),
        poisson: s.poisson,
        sigma_ci_mpa: thresholds_mpa(&s.sigma_ci),
        sigma_cd_mpa: thresholds_mpa(&s.sigma_cd),
        thresholds: Thresholds {
            sigma_ci: s.sigma_ci.clone(),
            sigma_cd: s.sigma_cd.clone(),
            config: s.threshold_config,
        },
        peak_axial_strain: s.peak_axial_strain,
        cracks: CrackTotals {
            total: s.cracks.total,
            intra_tensile: s.cracks.intra_tensile,
            intra_shear: s.cracks.intra_shear,
            inter_tensile: s.cracks.inter_tensile,
            inter_shear: s.cracks.inter_shear,
        },
        cracks_per_mineral: per_mineral,
        crack_fractions: CrackFractions {
            shear: s.shear_fraction,
            inter_grain: s.inter_fraction,
        },
        bonds_at_start: s.bonds_at_start as u64,
        ejected_particles: s.ejected_particles,
        particles: state.run.world.particles.len() as u64,
        steps: s.steps,
        load_steps: s.load_steps,
        dt_s: s.dt,
        platen_speed_m_s: state.run.params.platen_speed,
        stop_reason: s.stop_reason,
        max_axial_strain: Some(state.run.params.max_axial_strain),
        wall_seconds: state.wall_seconds,
        threads: rayon::current_num_threads() as u64,
        seed: state.seed,
        quick: state.quick,
        gbdem_version: version().into(),
        specimen,
        ..RunSummary::default()
    }
}

/// Positions of history row `k` from frames.bin.
fn frame(dir: &Path, k: usize, n: usize) -> Result<Vec<Vec3>> {
    let mut f = std::fs::File::open(dir.join(FRAMES_FILE))?;
    use std::io::Seek;
    f.seek(std::io::SeekFrom::Start((k * n * 12) as u64))?;
    let mut buf = vec![0u8; n * 12];
    f.read_exact(&mut buf)
        .with_context(|| format!("reading frame {k} of {}", dir.join(FRAMES_FILE).display()))?;
    Ok(buf
        .chunks_exact(12)
        .map(|c| {
            let g = |o: usize| f32::from_le_bytes([c[o], c[o + 1], c[o + 2], c[o + 3]]) as f64;
            Vec3::new(g(0), g(4), g(8))
        })
        .collect())
}

/// Elastic wave speeds of the specimen for the AE duration windows: from the measured E and ν
/// when the test gives them, else from the fraction-weighted mineral contact moduli (E* + Ē*)
/// and ν = 0.25 (documented fallback, e.g. for the Brazilian test), with the bulk density of
/// the specimen ρ_solid·(1 − n).
fn wave_speeds(
    state: &RunState,
    s: &LabSummary,
    model: &Model,
) -> Result<gbdem_analysis::ae::WaveSpeeds> {
    let run = &state.run;
    let mass: f64 = run.world.particles.mass.iter().sum();
    let solid: f64 = run.world.particles.solid_volume();
    let porosity = serde_json::from_str::<SpecimenSummary>(&state.specimen_summary)
        .ok()
        .map(|s| s.porosity)
        .filter(|p| !p.is_nan())
        .unwrap_or(gbdem_specimen::GenesisParams::default().porosity);
    let density = mass / solid * (1.0 - porosity);
    let fallback_e: f64 = model
        .config
        .gbm
        .minerals
        .iter()
        .map(|x| x.fraction * (x.linear.emod + x.bond.emod))
        .sum();
    let e = s.young_tangent.filter(|e| *e > 0.0).unwrap_or(fallback_e);
    let nu = s.poisson.filter(|n| *n > -0.9 && *n < 0.49).unwrap_or(0.25);
    Ok(gbdem_analysis::ae::WaveSpeeds::from_elastic(
        e, nu, density,
    )?)
}

/// Write summary.json, history.csv, cracks.csv, the crack and AE analysis (with `ae`), the
/// stress–strain figure and CSV, and the snapshots; then remove frames.bin. Returns the
/// summary written.
pub fn write_lab_outputs(
    dir: &Path,
    state: &RunState,
    s: &LabSummary,
    model: &Model,
    ae: &gbdem_analysis::ae::AeConfig,
) -> Result<RunSummary> {
    let run = &state.run;
    let names = model.config.mineral_names();
    let waves = wave_speeds(state, s, model)?;
    let analysis = crate::report::analysis::write_analysis(
        dir,
        run,
        &names,
        &model.config.mineral_colors,
        ae,
        waves,
    )?;
    let summary = RunSummary {
        ae_events: analysis.summary.ae.events as u64,
        ae_source_regions: analysis.summary.ae.source_regions,
        b_value: analysis.summary.ae.b_value,
        crack_analysis: analysis.summary,
        ..run_summary(state, s, model)
    };
    write_json(&dir.join(SUMMARY_FILE), &summary)?;
    let extra = analysis.history_columns.extra();
    crate::report::history::write_history(dir.join("history.csv"), &run.history, &names, &extra)?;
    crate::report::cracks::write_cracks(dir.join("cracks.csv"), &run.cracks, &names)?;
    // stress–strain figure (strain in per cent) and its data
    let h = &run.history;
    let stress: Vec<f64> = h.iter().map(|r| mpa(r.axial_stress)).collect();
    let ax: Vec<f64> = h.iter().map(|r| r.axial_strain * 100.0).collect();
    let lat: Vec<f64> = h.iter().map(|r| r.lateral_strain * 100.0).collect();
    let vol: Vec<f64> = h.iter().map(|r| r.volumetric_strain * 100.0).collect();
    gbdem_output::table::write_columns(
        dir.join("stress_strain.csv"),
        &[
            ("axial_strain_pct", &ax),
            ("lateral_strain_pct", &lat),
            ("volumetric_strain_pct", &vol),
            ("axial_stress_mpa", &stress),
        ],
    )?;
    let lab = model
        .config
        .lab_curve
        .as_ref()
        .map(gbdem_output::table::read_xy)
        .transpose()?;
    let lab_x: Vec<f64> = lab
        .as_ref()
        .map(|t| t.x.iter().map(|x| x * 100.0).collect())
        .unwrap_or_default();
    let empty: Vec<f64> = Vec::new();
    let (lx, ly) = match &lab {
        Some(t) => (&lab_x, &t.y),
        None => (&empty, &empty),
    };
    let title = format!("{} {}: stress–strain", model.config.name, s.test);
    if s.test == "brazilian" {
        let chart = StressStrainChart::new(
            title,
            "platen closure / diameter (%)",
            &stress,
            &ax,
            &empty,
            &empty,
        );
        stress_strain_chart(dir.join("stress_strain.png"), &chart)?;
    } else {
        let mut chart = StressStrainChart::new(title, "strain (%)", &stress, &ax, &lat, &vol)
            .thresholds(preferred_ci(s).map(mpa), preferred_cd(s).map(mpa));
        if !lx.is_empty() {
            chart = chart.lab_curve("lab", lx, ly);
        }
        stress_strain_chart(dir.join("stress_strain.png"), &chart)?;
    }
    write_snapshots(dir, state, s)?;
    let _ = std::fs::remove_file(dir.join(FRAMES_FILE));
    Ok(summary)
}

fn nearest_row(h: &[gbdem_lab::HistoryRow], stress: f64, peak_index: usize) -> usize {
    (0..=peak_index.min(h.len().saturating_sub(1)))
        .min_by(|&a, &b| {
            (h[a].axial_stress - stress)
                .abs()
                .total_cmp(&(h[b].axial_stress - stress).abs())
        })
        .unwrap_or(0)
}

fn write_snapshots(dir: &Path, state: &RunState, s: &LabSummary) -> Result<()> {
    let run = &state.run;
    let h = &run.history;
    // frames.bin is removed once the snapshots exist; a re-analysis keeps those snapshots
    if h.is_empty() || state.frames == 0 || !dir.join(FRAMES_FILE).exists() {
        return Ok(());
    }
    let n = run.world.particles.len();
    let peak = (0..h.len())
        .max_by(|&a, &b| h[a].axial_stress.total_cmp(&h[b].axial_stress))
        .unwrap_or(0);
    let mut moments: Vec<(String, usize)> = vec![("start".into(), 0)];
    if let Some(ci) = preferred_ci(s) {
        moments.push(("sigma_ci".into(), nearest_row(h, ci, peak)));
    }
    if let Some(cd) = preferred_cd(s) {
        moments.push(("sigma_cd".into(), nearest_row(h, cd, peak)));
    }
    moments.push(("peak".into(), peak));
    moments.push(("end".into(), h.len() - 1));
    moments.sort_by_key(|m| m.1);
    let snap = dir.join("snapshots");
    std::fs::create_dir_all(&snap)?;
    let p = &run.world.particles;
    let mut entries = Vec::new();
    for (label, k) in moments {
        let k = k.min(state.frames as usize - 1);
        let pos = frame(dir, k, n)?;
        let step = h[k].step;
        let cracks: Vec<&gbdem_lab::CrackRecord> =
            run.cracks.iter().filter(|c| c.event.step <= step).collect();
        let damage = run.damage_at(step);
        let particles = format!("{label}.vtu");
        let crack_file = format!("{label}_cracks.vtp");
        write_particles(
            snap.join(&particles),
            &ParticleFrame {
                positions: &pos,
                radii: &p.radius,
                grains: &p.grain,
                minerals: &p.mineral,
                damage: &damage,
            },
        )?;
        write_crack_discs(snap.join(&crack_file), &cracks)?;
        entries.push(SnapshotEntry {
            label,
            strain: h[k].axial_strain,
            particles: format!("snapshots/{particles}"),
            cracks: format!("snapshots/{crack_file}"),
        });
    }
    write_series(dir.join("snapshots.pvd"), &entries)?;
    Ok(())
}

fn fmt(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| {
        if v.abs() >= 100.0 {
            format!("{v:.1}")
        } else {
            format!("{v:.3}")
        }
    })
}

/// Table 1 as text (Markdown).
pub fn table1_text(rows: &[TableRow]) -> String {
    let mut s = String::from(
        "| property | gbdem | lab | difference (%) | paper's simulation |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            r.property,
            fmt(r.gbdem),
            fmt(r.lab),
            r.difference_pct.map_or("–".into(), |d| format!("{d:+.1}")),
            fmt(r.paper)
        ));
    }
    s
}

/// Write `comparison.md`, `comparison.csv` and `summary.json` of `characterize`.
pub fn write_table1(dir: &Path, summary: &CharacterizeSummary) -> Result<()> {
    let rows = &summary.table1;
    gbdem_output::atomic::write_atomic(dir.join("comparison.md"), table1_text(rows).as_bytes())?;
    let csv_rows: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.property.clone(),
                fmt(r.gbdem),
                fmt(r.lab),
                r.difference_pct
                    .map_or(String::new(), |d| format!("{d:.2}")),
                fmt(r.paper),
            ]
        })
        .collect();
    gbdem_output::table::write_text_rows(
        dir.join("comparison.csv"),
        &["property", "gbdem", "lab", "difference_pct", "paper"],
        &csv_rows,
    )?;
    write_json(&dir.join(SUMMARY_FILE), summary)
}
