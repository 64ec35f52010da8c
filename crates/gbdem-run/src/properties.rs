//! The six macroscopic properties of the paper's Table 1 and how they are measured from the
//! summaries of a set of lab runs: averaged over seeds (UCS, tensile strength, E, ν) or from
//! the Mohr–Coulomb line through the seed-averaged triaxial peaks (c, φ); and the Table-1
//! comparison with a material's lab and paper values.

use gbdem_analysis::stats::mean_std;
use gbdem_config::ResolvedConfig;
pub use gbdem_config::properties::{Needs, Property};

use crate::summary::{RunSummary, TableRow};

/// The summaries of one set of lab tests at one parameter set.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LabRuns {
    /// UCS runs, one per seed.
    pub ucs: Vec<RunSummary>,
    /// Brazilian runs, one per seed.
    pub brazilian: Vec<RunSummary>,
    /// Triaxial runs: (σ3 in MPa, one summary per seed).
    pub triaxial: Vec<(f64, Vec<RunSummary>)>,
}

impl LabRuns {
    /// Add the summary of a run of `test` (a triaxial one at `confinement_mpa`).
    pub fn push(&mut self, test: crate::test_spec::TestSpec, summary: RunSummary) {
        use crate::test_spec::TestSpec;
        match test {
            TestSpec::Ucs => self.ucs.push(summary),
            TestSpec::Brazilian => self.brazilian.push(summary),
            TestSpec::Triaxial { confinement_mpa } => {
                match self
                    .triaxial
                    .iter_mut()
                    .find(|(c, _)| *c == confinement_mpa)
                {
                    Some((_, list)) => list.push(summary),
                    None => self.triaxial.push((confinement_mpa, vec![summary])),
                }
            }
        }
    }
}

/// A measured value: mean, sample standard deviation over seeds (NaN where not defined, e.g.
/// c and φ, which come from one fit), and the number of runs behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measure {
    /// The value (NaN when it could not be measured).
    pub value: f64,
    /// Standard deviation over seeds (NaN for the fit properties).
    pub std: f64,
    /// Runs that gave a finite value.
    pub n: usize,
}

/// The measured properties (those whose runs are present).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Measured {
    /// (property, measure), in Table-1 order.
    pub values: Vec<(Property, Measure)>,
    /// The Mohr–Coulomb fit's R² when the triaxial runs are present, or why it failed.
    pub mohr_coulomb: Option<Result<f64, String>>,
}

impl Measured {
    /// The value of a property (NaN when absent or not measurable).
    pub fn get(&self, p: Property) -> f64 {
        self.measure(p).map_or(f64::NAN, |m| m.value)
    }

    /// The measure of a property, if its runs were present.
    pub fn measure(&self, p: Property) -> Option<Measure> {
        self.values.iter().find(|(q, _)| *q == p).map(|(_, m)| *m)
    }
}

fn column(runs: &[RunSummary], value: fn(&RunSummary) -> Option<f64>) -> Vec<f64> {
    runs.iter().map(|r| value(r).unwrap_or(f64::NAN)).collect()
}

fn seed_mean(runs: &[RunSummary], value: fn(&RunSummary) -> Option<f64>) -> Measure {
    let s = mean_std(&column(runs, value));
    Measure {
        value: s.mean,
        std: s.std,
        n: s.n,
    }
}

/// Measure every property whose runs are present in `runs`.
pub fn measure(runs: &LabRuns) -> Measured {
    let mut out = Measured::default();
    if !runs.ucs.is_empty() {
        out.values
            .push((Property::Ucs, seed_mean(&runs.ucs, |r| r.ucs_mpa)));
    }
    if !runs.brazilian.is_empty() {
        out.values.push((
            Property::TensileStrength,
            seed_mean(&runs.brazilian, |r| r.tensile_strength_mpa),
        ));
    }
    if !runs.ucs.is_empty() {
        out.values
            .push((Property::Young, seed_mean(&runs.ucs, |r| r.young_gpa)));
        out.values
            .push((Property::Poisson, seed_mean(&runs.ucs, |r| r.poisson)));
    }
    if !runs.triaxial.is_empty() {
        let mut s3 = Vec::new();
        let mut s1 = Vec::new();
        let mut n = 0;
        for (c, list) in &runs.triaxial {
            // older triaxial summaries hold the peak σ1 as `ucs_mpa` only
            let key: fn(&RunSummary) -> Option<f64> =
                if list.iter().any(|r| r.peak_sigma1_mpa.is_some()) {
                    |r| r.peak_sigma1_mpa
                } else {
                    |r| r.ucs_mpa
                };
            let m = mean_std(&column(list, key));
            if m.mean.is_finite() {
                s3.push(*c);
                s1.push(m.mean);
                n += m.n;
            }
        }
        // the fit works in Pa; the summaries and `Measured` in MPa
        let pa = |v: &[f64]| v.iter().map(|x| x * 1e6).collect::<Vec<f64>>();
        let (c, phi, r2) = match gbdem_analysis::fit::mohr_coulomb_fit(&pa(&s3), &pa(&s1)) {
            Ok(f) => (f.cohesion * 1e-6, f.friction_angle_deg, Ok(f.r_squared)),
            Err(e) => (f64::NAN, f64::NAN, Err(e.to_string())),
        };
        let m = |value: f64| Measure {
            value,
            std: f64::NAN,
            n: if value.is_finite() { n } else { 0 },
        };
        out.values.push((Property::Cohesion, m(c)));
        out.values.push((Property::FrictionAngle, m(phi)));
        out.mohr_coulomb = Some(r2);
    }
    out.values.sort_by_key(|(p, _)| *p);
    out
}

/// The Table-1 comparison: each measured property against the material's lab and paper
/// values, with the difference from the lab (%).
pub fn table1_rows(measured: &Measured, config: &ResolvedConfig) -> Vec<TableRow> {
    Property::ALL
        .into_iter()
        .map(|p| {
            let gbdem = Some(measured.get(p)).filter(|v| v.is_finite());
            let lab = config.targets.get(p);
            let paper = config.paper.as_ref().and_then(|t| t.get(p));
            let difference_pct = match (gbdem, lab) {
                (Some(g), Some(l)) if l != 0.0 => Some((g - l) / l * 100.0),
                _ => None,
            };
            TableRow {
                property: p.label().into(),
                gbdem,
                lab,
                difference_pct,
                paper,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(ucs: Option<f64>, young: Option<f64>, poisson: Option<f64>) -> RunSummary {
        RunSummary {
            ucs_mpa: ucs,
            young_gpa: young,
            poisson,
            ..RunSummary::default()
        }
    }

    #[test]
    fn properties_are_seed_means_and_a_mohr_coulomb_fit() {
        let (c, phi) = (1.5, 25.0);
        let (a, q) = gbdem_analysis::fit::mohr_coulomb_line(c, phi);
        let tri = |s3: f64, d: f64| RunSummary {
            peak_sigma1_mpa: Some(a + q * s3 + d),
            ..RunSummary::default()
        };
        let runs = LabRuns {
            ucs: vec![
                run(Some(9.0), Some(2.0), Some(0.2)),
                run(Some(11.0), Some(3.0), None),
            ],
            brazilian: vec![RunSummary {
                tensile_strength_mpa: Some(0.3),
                ..RunSummary::default()
            }],
            triaxial: vec![
                (1.0, vec![tri(1.0, 0.5), tri(1.0, -0.5)]),
                (2.0, vec![tri(2.0, 0.0)]),
                (4.0, vec![tri(4.0, 0.25), tri(4.0, -0.25)]),
            ],
        };
        let m = measure(&runs);
        assert_eq!(m.get(Property::Ucs), 10.0);
        assert_eq!(m.measure(Property::Ucs).unwrap().std, 2.0f64.sqrt());
        assert_eq!(m.get(Property::Young), 2.5);
        assert_eq!(m.get(Property::Poisson), 0.2);
        assert_eq!(m.measure(Property::Poisson).unwrap().n, 1);
        assert_eq!(m.get(Property::TensileStrength), 0.3);
        assert!((m.get(Property::Cohesion) - c).abs() < 1e-9);
        assert!((m.get(Property::FrictionAngle) - phi).abs() < 1e-9);
        let order: Vec<Property> = m.values.iter().map(|v| v.0).collect();
        assert_eq!(order, Property::ALL.to_vec());
    }
}
