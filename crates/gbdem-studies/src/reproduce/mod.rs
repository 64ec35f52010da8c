//! The paper's study as data: the Table-1 tests, the clay-fraction sweep and the grain-count
//! sweep, at quick or paper scale, and the reduction of their results into the report's
//! studies. No I/O.
//!
//! At quick scale the specimen is the material's `[specimen.quick]` one, and the grain
//! counts are scaled by the ratio of the specimen volumes (quick / main), rounded, so the
//! particles per grain (the grain size relative to the particles) stay the paper's.

use crate::aggregate::{PointStats, Stats, mean_std};
use crate::cases::Point;
use crate::failure;
use crate::flatten::Table;
use crate::paper;
use crate::properties::{LabRuns, Property, measure};
use crate::report::reproduce::{ClayStudy, GrainStudy, Series, Table1Study};
use crate::spec::{Combine, FitSpec, MaterialRef, Parameter, SweepSpec, TestSpec};
use gbdem_run::RunSummary;

/// The scale of a reproduction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// The material's quick specimen (20 × 40 mm for the mudstone preset).
    Quick,
    /// The paper's 50 × 100 mm specimen.
    Paper,
}

impl Scale {
    /// "quick" or "paper".
    pub fn name(self) -> &'static str {
        match self {
            Scale::Quick => "quick",
            Scale::Paper => "paper",
        }
    }

    /// Whether the quick specimen is used.
    pub fn quick(self) -> bool {
        self == Scale::Quick
    }
}

/// The grain counts to run: the paper's times `volume_ratio`, rounded, at least 1.
pub fn scaled_grain_counts(volume_ratio: f64) -> Vec<u64> {
    paper::GRAIN_COUNTS
        .iter()
        .map(|&c| ((c as f64 * volume_ratio).round() as u64).max(1))
        .collect()
}

/// The column names the report reads.
pub mod columns {
    /// UCS (MPa).
    pub const UCS: &str = "ucs_mpa";
    /// σcd (MPa), the preferred method.
    pub const DAMAGE: &str = "sigma_cd_mpa.preferred";
    /// σci (MPa), the preferred method.
    pub const INITIATION: &str = "sigma_ci_mpa.preferred";
    /// Inter-grain share of the cracks (fraction).
    pub const INTER: &str = "crack_fractions.inter_grain";
}

/// The clay-fraction sweep of the paper (UCS at h = 0.15 … 0.75).
pub fn clay_sweep(
    material: MaterialRef,
    set: Vec<String>,
    scale: Scale,
    seeds: Vec<u64>,
) -> SweepSpec {
    let study = UcsStudy {
        name: "clay",
        material,
        set,
        scale,
        seeds,
    };
    study.sweep(
        Parameter {
            key: "minerals.clay.fraction".into(),
            values: paper::CLAY_FRACTIONS
                .iter()
                .map(|&h| toml::Value::Float(h))
                .collect(),
            label: "clay fraction h".into(),
            x: paper::CLAY_FRACTIONS.to_vec(),
        },
        vec![
            columns::UCS.into(),
            columns::DAMAGE.into(),
            columns::INITIATION.into(),
        ],
    )
}

/// The grain-count sweep of the paper (UCS with 25,000 … 500 grains, scaled by
/// `volume_ratio`; the abscissa is the paper's count).
pub fn grain_sweep(
    material: MaterialRef,
    mut set: Vec<String>,
    scale: Scale,
    seeds: Vec<u64>,
    volume_ratio: f64,
) -> SweepSpec {
    set.push("grains.sizing=\"count\"".into());
    let study = UcsStudy {
        name: "grains",
        material,
        set,
        scale,
        seeds,
    };
    study.sweep(
        Parameter {
            key: "grains.count".into(),
            values: scaled_grain_counts(volume_ratio)
                .into_iter()
                .map(|c| toml::Value::Integer(c as i64))
                .collect(),
            label: "grain count (paper's specimen)".into(),
            x: paper::GRAIN_COUNTS.iter().map(|&c| c as f64).collect(),
        },
        vec![columns::INTER.into(), columns::UCS.into()],
    )
}

/// What the paper's two UCS sweeps share: one swept key, a quadratic fit of `columns`.
struct UcsStudy {
    name: &'static str,
    material: MaterialRef,
    set: Vec<String>,
    scale: Scale,
    seeds: Vec<u64>,
}

impl UcsStudy {
    fn sweep(self, parameter: Parameter, columns: Vec<String>) -> SweepSpec {
        SweepSpec {
            name: self.name.into(),
            material: self.material,
            set: self.set,
            test: TestSpec::Ucs,
            quick: self.scale.quick(),
            seeds: self.seeds,
            combine: Combine::Grid,
            parameters: vec![parameter],
            fit: FitSpec {
                degree: 2,
                columns,
                against: 0,
            },
        }
    }
}

fn series(stats: &[PointStats], table: &Table, column: &str) -> Series {
    let (mut mean, mut std) = (Vec::new(), Vec::new());
    for s in stats {
        let st = s.get(table, column).unwrap_or(Stats {
            mean: f64::NAN,
            std: f64::NAN,
            n: 0,
        });
        mean.push(st.mean);
        std.push(st.std);
    }
    Series { mean, std }
}

/// The clay study from the clay sweep's points and statistics.
pub fn clay_study(points: &[Point], stats: &[PointStats], table: &Table) -> ClayStudy {
    let h: Vec<f64> = points.iter().map(|p| p.x[0]).collect();
    let peak = series(stats, table, columns::UCS);
    let damage = series(stats, table, columns::DAMAGE);
    let initiation = series(stats, table, columns::INITIATION);
    let inter_share = series(stats, table, columns::INTER);
    let fit = |s: &Series| {
        let (x, y): (Vec<f64>, Vec<f64>) = h
            .iter()
            .zip(&s.mean)
            .filter(|(_, m)| m.is_finite())
            .map(|(a, b)| (*a, *b))
            .unzip();
        if x.len() < 3 {
            return Err(format!(
                "{} point(s) with a value; a quadratic needs 3",
                x.len()
            ));
        }
        gbdem_analysis::fit::polynomial_fit(&x, &y, 2).map_err(|e| e.to_string())
    };
    ClayStudy {
        fits: [fit(&peak), fit(&damage), fit(&initiation)],
        h,
        peak,
        damage,
        initiation,
        inter_share,
        methods: format!(
            "σcd per run by the first method that gives a value of: {}; σci likewise of: {} (the order the run's own figures use).",
            crate::flatten::CD_PREFERENCE.join(", "),
            crate::flatten::CI_PREFERENCE.join(", ")
        ),
        figure: None,
    }
}

/// The grain study from the grain sweep's points and statistics.
pub fn grain_study(points: &[Point], stats: &[PointStats], table: &Table) -> GrainStudy {
    GrainStudy {
        paper_counts: points.iter().map(|p| p.x[0]).collect(),
        counts: points
            .iter()
            .map(|p| crate::parse::toml_number(&p.settings[0].value).unwrap_or(f64::NAN))
            .collect(),
        inter_share: series(stats, table, columns::INTER),
        ucs: series(stats, table, columns::UCS),
        figure: None,
    }
}

/// The Table-1 study from the runs at the paper's parameters; `max_axial_strain` (–) is the
/// runs' strain limit.
pub fn table1_study(
    runs: &LabRuns,
    confinements_mpa: &[f64],
    max_axial_strain: f64,
) -> Table1Study {
    let at_limit = |list: &[RunSummary]| {
        list.iter()
            .any(|r| failure::peak_at_strain_limit(r, max_axial_strain))
    };
    let mut at_strain_limit = Vec::new();
    if at_limit(&runs.ucs) {
        at_strain_limit.push(Property::Ucs);
    }
    if at_limit(&runs.brazilian) {
        at_strain_limit.push(Property::TensileStrength);
    }
    if runs.triaxial.iter().any(|(_, l)| at_limit(l)) {
        at_strain_limit.extend([Property::Cohesion, Property::FrictionAngle]);
    }
    let brazilian_central_shares: Vec<f64> = runs
        .brazilian
        .iter()
        .map(|r| failure::central_crack_share(r).unwrap_or(f64::NAN))
        .collect();
    let col = |value: fn(&RunSummary) -> f64| -> Vec<f64> { runs.ucs.iter().map(value).collect() };
    Table1Study {
        measured: measure(runs),
        confinements_mpa: confinements_mpa.to_vec(),
        shear_share: mean_std(&col(|r| r.crack_fractions.shear)),
        inter_share: mean_std(&col(|r| r.crack_fractions.inter_grain)),
        particles: mean_std(&col(|r| r.particles as f64)),
        at_strain_limit,
        brazilian_central_shares,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grain_counts_scale_with_the_volume() {
        // 20 × 40 mm against 50 × 100 mm: (20/50)² · 40/100 = 0.064
        let r = (20.0f64 / 50.0).powi(2) * 0.4;
        assert_eq!(scaled_grain_counts(r), vec![1600, 1280, 960, 640, 320, 32]);
        assert_eq!(scaled_grain_counts(1.0), paper::GRAIN_COUNTS.to_vec());
        assert_eq!(scaled_grain_counts(1e-9), vec![1; 6]);
    }

    #[test]
    fn the_paper_sweeps_expand_into_stable_cases() {
        let clay = clay_sweep(
            MaterialRef::Preset("mudstone".into()),
            vec![],
            Scale::Quick,
            vec![1, 2, 3],
        );
        let cases = clay.cases();
        assert_eq!(cases.len(), 15);
        assert_eq!(cases[4].id, "minerals.clay.fraction=0.3/seed2");
        assert_eq!(cases[4].overrides, vec!["minerals.clay.fraction=0.3"]);
        let g = grain_sweep(
            MaterialRef::Preset("mudstone".into()),
            vec![],
            Scale::Quick,
            vec![1],
            0.064,
        );
        let cases = g.cases();
        assert_eq!(cases.len(), 6);
        assert_eq!(
            cases[0].overrides,
            vec!["grains.sizing=\"count\"", "grains.count=1600"]
        );
        assert_eq!(
            cases[5].folder.to_str(),
            Some("cases/grains.count=32/seed1")
        );
        assert_eq!(g.points()[0].x, vec![25000.0]);
    }
}
