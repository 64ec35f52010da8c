//! Automatic calibration of micro-parameters against macroscopic targets.
//!
//! * [`spec`]: the `CAL.toml` file and its resolution against the base material;
//! * [`objective`]: weighted squared relative errors;
//! * [`optimizer`]: Nelder–Mead (argmin) in unit coordinates, with bounds, a budget, a
//!   tolerance, and resumption through the [`cache`];
//! * [`cache`]: every evaluation keyed by the exact parameter vector.
//!
//! Writing the cache, the calibrated material and the report is in
//! [`crate::files::calibration`].

pub mod cache;
pub mod objective;
pub mod optimizer;
pub mod spec;

pub use cache::{CacheEntry, EvalCache};
pub use optimizer::{EvalRecord, EvalRequest, Evaluator, Outcome, StopReason, calibrate};
pub use spec::{CalParameter, CalProblem, CalSpec, ParamKind, Space, Target};

use crate::parse::{fnv1a, format_float};

/// A fingerprint of everything that decides what an evaluation at a parameter vector runs:
/// the material text (after the spec's `set`), the specimen choice, the seeds, the
/// confinements and what each parameter changes (keys and base values). Bounds, starts,
/// targets, weights, budget and tolerances are left out: changing them keeps the cache valid.
pub fn fingerprint(problem: &CalProblem, material_text: &str) -> String {
    let mut s = String::new();
    s.push_str(material_text);
    s.push_str(&format!(
        "\nquick={}\nseeds={:?}\nconfinements={}\n",
        problem.quick,
        problem.seeds,
        problem
            .confinements_mpa
            .iter()
            .map(|c| format_float(*c))
            .collect::<Vec<_>>()
            .join(",")
    ));
    for p in &problem.parameters {
        match &p.kind {
            ParamKind::Key(k) => s.push_str(&format!("param {} key {k}\n", p.name)),
            ParamKind::Scale(keys) => {
                s.push_str(&format!("param {} scale", p.name));
                for (k, b) in keys {
                    s.push_str(&format!(" {k}*{}", format_float(*b)));
                }
                s.push('\n');
            }
        }
    }
    format!("{:016x}", fnv1a(s.as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::properties::{Measure, Measured, Needs, Property};
    use crate::spec::MaterialRef;

    /// An "evaluator" that measures analytic functions of the parameters: UCS = 10 a, E =
    /// 2 b (so the targets 12 and 3 are met at a = 1.2, b = 1.5).
    struct Analytic {
        calls: Vec<Vec<f64>>,
    }

    impl Evaluator for Analytic {
        fn evaluate(&mut self, r: &EvalRequest<'_>) -> crate::Result<Measured> {
            assert_eq!(r.needs, &[Needs::Ucs]);
            self.calls.push(r.params.to_vec());
            let m = |value| Measure {
                value,
                std: f64::NAN,
                n: 1,
            };
            Ok(Measured {
                values: vec![
                    (
                        Property::Ucs,
                        m(10.0 * r.params[0] + 0.3 * (r.params[1] - 1.5)),
                    ),
                    (Property::Young, m(2.0 * r.params[1])),
                ],
                mohr_coulomb: None,
            })
        }
    }

    fn problem(budget: usize) -> CalProblem {
        let base: toml::Table = "[m]\na = 1.0\nb = 2.0\n".parse().unwrap();
        let spec = CalSpec::from_str(
            &format!(
                r#"
budget = {budget}
tolerance = 1e-12
simplex_tolerance = 0.0
[[parameter]]
name = "a"
scale = ["m.a"]
min = 0.5
max = 2.0
[[parameter]]
key = "m.b"
min = 0.5
max = 3.0
start = 1.0
[targets]
ucs_mpa = 12.0
young_gpa = {{ value = 3.0, weight = 2.0 }}
"#
            ),
            "cal.toml",
        )
        .unwrap();
        let p = spec.resolve(&base).unwrap();
        assert_eq!(p.material, MaterialRef::Preset("mudstone".into()));
        p
    }

    #[test]
    fn finds_the_minimum_of_an_analytic_objective() {
        let p = problem(200);
        assert_eq!(p.parameters[0].start, 1.0);
        assert_eq!(p.overrides(&[1.5, 2.0]), vec!["m.a=1.5", "m.b=2.0"]);
        let mut cache = EvalCache::new(fingerprint(&p, ""));
        let mut ev = Analytic { calls: Vec::new() };
        let out = calibrate(&p, &mut cache, &mut ev).unwrap();
        let best = out.best();
        assert!((best.params[0] - 1.2).abs() < 1e-3, "{:?}", best.params);
        assert!((best.params[1] - 1.5).abs() < 1e-3, "{:?}", best.params);
        assert!(best.objective < 1e-6);
        assert_eq!(ev.calls.len(), out.records.len());
        assert!(out.records.len() <= 200);
    }

    #[test]
    fn the_cache_replays_an_interrupted_run_exactly() {
        // an interrupted run: budget 12
        let short = problem(12);
        let mut cache = EvalCache::new(fingerprint(&short, ""));
        let mut first = Analytic { calls: Vec::new() };
        let a = calibrate(&short, &mut cache, &mut first).unwrap();
        assert_eq!(a.stop, StopReason::Budget);
        assert_eq!(first.calls.len(), 12);
        // through the file format and back
        let mut cache = EvalCache::from_json(&cache.to_json(), "cache").unwrap();
        // resumed with a larger budget: the first 12 come from the cache
        let long = problem(40);
        let mut resumed = Analytic { calls: Vec::new() };
        let b = calibrate(&long, &mut cache, &mut resumed).unwrap();
        assert!(b.records[..12].iter().all(|r| r.cached));
        assert!(b.records[12..].iter().all(|r| !r.cached));
        assert_eq!(resumed.calls.len(), b.records.len() - 12);
        // and the path equals an uninterrupted run's
        let mut fresh_cache = EvalCache::new("x");
        let mut fresh = Analytic { calls: Vec::new() };
        let c = calibrate(&long, &mut fresh_cache, &mut fresh).unwrap();
        assert_eq!(b.records.len(), c.records.len());
        for (x, y) in b.records.iter().zip(&c.records) {
            assert_eq!(x.params, y.params);
            assert_eq!(x.objective.to_bits(), y.objective.to_bits());
        }
        assert_eq!(b.best, c.best);
        for (x, y) in a.records.iter().zip(&c.records) {
            assert_eq!(x.params, y.params);
        }
    }

    #[test]
    fn bad_specs_name_the_key() {
        let base: toml::Table = "[m]\na = 1.0\n".parse().unwrap();
        let err = |text: &str| {
            CalSpec::from_str(text, "cal.toml")
                .and_then(|s| s.resolve(&base))
                .unwrap_err()
                .to_string()
        };
        let e =
            err("[[parameter]]\nscale = [\"m.*.q\"]\nmin = 0.5\nmax = 2\n[targets]\nucs_mpa = 1\n");
        assert!(
            e.contains("parameter[0].scale[0]") && e.contains("matches no key"),
            "{e}"
        );
        let e = err("[[parameter]]\nkey = \"m.a\"\nmin = 2\nmax = 1\n[targets]\nucs_mpa = 1\n");
        assert!(e.contains("parameter[0].max"), "{e}");
        let e = err("[[parameter]]\nkey = \"m.a\"\nmin = 0.5\nmax = 2\n[targets]\nucs = 1\n");
        assert!(
            e.starts_with("cal.toml: targets.ucs") && e.contains("expected one of ucs_mpa"),
            "{e}"
        );
        let e =
            err("[[parameter]]\nkey = \"m.a\"\nmin = 0.5\nmax = 2\n[targets]\npoisson = \"lab\"\n");
        assert!(e.contains("no lab.poisson"), "{e}");
        let e = err(
            "[[parameter]]\nkey = \"m.a\"\nmin = 0.5\nmax = 2\n[targets]\ncohesion_mpa = 1.5\n",
        );
        assert!(e.contains("confinement_mpa"), "{e}");
        let e = err(
            "budget = 0\n[[parameter]]\nkey = \"m.a\"\nmin = 0.5\nmax = 2\n[targets]\nucs_mpa = 1\n",
        );
        assert!(e.contains("budget"), "{e}");
    }

    #[test]
    fn log_space_maps_bounds_and_ratios() {
        let s = Space::Log;
        assert!((s.to_unit(1.0, 0.5, 2.0) - 0.5).abs() < 1e-15);
        assert!((s.from_unit(0.25, 1.0, 16.0) - 2.0).abs() < 1e-12);
        let p = problem(5);
        let (x, out) = optimizer::to_physical(&p, &[-0.5, 1.0]);
        assert_eq!(x, vec![0.5, 3.0]);
        assert_eq!(out, 0.25);
    }
}
