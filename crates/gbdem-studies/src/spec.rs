//! The sweep specification (`SWEEP.toml`): which material, which lab test, which key paths
//! take which values (a list, a grid over several, or a zip), how many seeds per point, and
//! which columns to fit. Parsing and validation only; no I/O.
//!
//! ```toml
//! name = "clay"                    # used in titles and file names (default: the file stem)
//! preset = "mudstone"              # a built-in material, or:
//! # material = "rock.toml"         # a material file, relative to this file's folder
//! set = ["loading.relax_steps=1000"]   # overrides applied to every case (optional)
//! test = "ucs"                     # "ucs" (default), "brazilian" or "triaxial"
//! # confinement_mpa = 2.0          # σ3 of a triaxial test (required for "triaxial")
//! quick = true                     # the material's [specimen.quick] specimen
//! seeds = [1, 2, 3]                # or a count: seeds = 3 means 1, 2, 3 (default 3)
//! combine = "grid"                 # several parameters: "grid" (all combinations) or "zip"
//!
//! [[parameter]]
//! key = "minerals.clay.fraction"   # any key path of the material file
//! values = [0.15, 0.30, 0.45, 0.60, 0.75]
//! label = "clay fraction h"        # axis label (default: the key)
//! # x = [...]                      # abscissa for fits and plots (default: the values)
//!
//! [fit]
//! degree = 2                       # polynomial degree (default 2)
//! columns = ["ucs_mpa", "sigma_cd_mpa.preferred"]   # default: the test's strength
//! # against = "minerals.clay.fraction"              # default: the first parameter
//! ```
//!
//! Setting `minerals.<name>.fraction` rescales the other minerals' fractions by one factor so
//! the fractions still sum to 1 (the material file's override rule, as the paper does).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Result, StudyError};
use crate::parse::{parse_toml, toml_number};

pub use gbdem_run::{MaterialRef, TestSpec};

/// From the `preset` and `material` keys of a spec file (`material` relative to `origin`'s
/// folder); neither means the `mudstone` preset.
pub fn material_from_keys(
    preset: Option<String>,
    material: Option<String>,
    origin: &Path,
) -> Result<MaterialRef> {
    match (preset, material) {
        (Some(_), Some(_)) => Err(StudyError::input(
            origin,
            "material",
            "give either `preset` or `material`, not both",
        )),
        (Some(p), None) => Ok(MaterialRef::Preset(p)),
        (None, Some(m)) => {
            let p = PathBuf::from(&m);
            let p = if p.is_absolute() {
                p
            } else {
                origin.parent().map_or(p.clone(), |d| d.join(&p))
            };
            Ok(MaterialRef::File(p))
        }
        (None, None) => Ok(MaterialRef::Preset("mudstone".into())),
    }
}

/// How several parameters combine into points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Combine {
    /// Every combination (cartesian product; the first parameter varies slowest).
    #[default]
    Grid,
    /// The i-th values of all parameters together (all lists of one length).
    Zip,
}

/// One swept key path.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Dotted key path of the material file.
    pub key: String,
    /// The values it takes (TOML values: numbers, strings, booleans, …).
    pub values: Vec<toml::Value>,
    /// Axis label.
    pub label: String,
    /// Abscissa of each value for fits and plots (the numeric value unless given; NaN for a
    /// non-numeric value).
    pub x: Vec<f64>,
}

/// Which columns to fit against which parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct FitSpec {
    /// Polynomial degree.
    pub degree: usize,
    /// Summary columns (flattened names, e.g. `ucs_mpa`, `sigma_ci_mpa.crack_count`).
    pub columns: Vec<String>,
    /// Index of the parameter fitted against.
    pub against: usize,
}

/// A validated sweep specification.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// Name for titles and file names.
    pub name: String,
    /// The material model.
    pub material: MaterialRef,
    /// Overrides applied to every case, before the swept ones.
    pub set: Vec<String>,
    /// The lab test of every case.
    pub test: TestSpec,
    /// Whether the quick specimen is used.
    pub quick: bool,
    /// Seeds per point.
    pub seeds: Vec<u64>,
    /// How the parameters combine.
    pub combine: Combine,
    /// The swept parameters.
    pub parameters: Vec<Parameter>,
    /// The fits.
    pub fit: FitSpec,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum SeedsFile {
    Count(u64),
    List(Vec<u64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterFile {
    key: String,
    values: Vec<toml::Value>,
    label: Option<String>,
    x: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FitFile {
    degree: Option<usize>,
    columns: Option<Vec<String>>,
    against: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    name: Option<String>,
    preset: Option<String>,
    material: Option<String>,
    #[serde(default)]
    set: Vec<String>,
    test: Option<String>,
    confinement_mpa: Option<f64>,
    #[serde(default)]
    quick: bool,
    seeds: Option<SeedsFile>,
    #[serde(default)]
    combine: Combine,
    #[serde(default)]
    parameter: Vec<ParameterFile>,
    fit: Option<FitFile>,
}

/// Default seeds per point: 1, 2, 3.
pub const DEFAULT_SEEDS: [u64; 3] = [1, 2, 3];

/// Largest number of cases a sweep may expand into (a guard against a mistyped grid).
pub const MAX_CASES: usize = 100_000;

/// Parse a test name (`"ucs"`, `"brazilian"`, `"triaxial"` with its confinement).
pub fn parse_test(
    name: Option<&str>,
    confinement_mpa: Option<f64>,
    origin: &Path,
) -> Result<TestSpec> {
    let test = match name.unwrap_or("ucs") {
        "ucs" => TestSpec::Ucs,
        "brazilian" => TestSpec::Brazilian,
        "triaxial" => {
            let Some(c) = confinement_mpa else {
                return Err(StudyError::input(
                    origin,
                    "confinement_mpa",
                    "a triaxial sweep needs the confining stress (MPa)",
                ));
            };
            if !(c >= 0.0) || !c.is_finite() {
                return Err(StudyError::input(
                    origin,
                    "confinement_mpa",
                    format!("expected a confining stress ≥ 0 MPa, got {c}"),
                ));
            }
            TestSpec::Triaxial { confinement_mpa: c }
        }
        other => {
            return Err(StudyError::input(
                origin,
                "test",
                format!(
                    "unknown test \"{other}\"; expected \"ucs\", \"brazilian\" or \"triaxial\""
                ),
            ));
        }
    };
    if confinement_mpa.is_some() && !matches!(test, TestSpec::Triaxial { .. }) {
        return Err(StudyError::input(
            origin,
            "confinement_mpa",
            "only a triaxial test takes a confining stress",
        ));
    }
    Ok(test)
}

/// Check a seed list: not empty, no repeats.
pub fn check_seeds(seeds: &[u64], origin: &Path) -> Result<()> {
    if seeds.is_empty() {
        return Err(StudyError::input(
            origin,
            "seeds",
            "at least one seed is needed",
        ));
    }
    for (i, s) in seeds.iter().enumerate() {
        if seeds[..i].contains(s) {
            return Err(StudyError::input(
                origin,
                "seeds",
                format!("seed {s} is listed twice"),
            ));
        }
    }
    Ok(())
}

fn seeds_from(file: Option<SeedsFile>, origin: &Path) -> Result<Vec<u64>> {
    let seeds = match file {
        None => DEFAULT_SEEDS.to_vec(),
        Some(SeedsFile::Count(n)) => {
            if n == 0 || n > 10_000 {
                return Err(StudyError::input(
                    origin,
                    "seeds",
                    format!("expected a seed count from 1 to 10000, got {n}"),
                ));
            }
            (1..=n).collect()
        }
        Some(SeedsFile::List(l)) => l,
    };
    check_seeds(&seeds, origin)?;
    Ok(seeds)
}

/// Check override strings (`key.path=value`) of the `set` key.
pub fn check_set(set: &[String], origin: &Path) -> Result<()> {
    for (i, s) in set.iter().enumerate() {
        gbdem_config::Override::parse(s).map_err(|e| {
            StudyError::input(origin, format!("set[{i}]"), format!("{s:?}: {}", e.message))
        })?;
    }
    Ok(())
}

/// Check one swept value of `key` (fractions in [0, 1]).
fn check_value(key: &str, v: &toml::Value, origin: &Path, at: &str) -> Result<()> {
    let segs: Vec<&str> = key.split('.').collect();
    if segs.len() == 3 && segs[0] == "minerals" && segs[2] == "fraction" {
        match toml_number(v) {
            Some(f) if (0.0..=1.0).contains(&f) => {}
            _ => {
                return Err(StudyError::input(
                    origin,
                    at,
                    format!(
                        "a mineral fraction must be a number in [0, 1] (the other minerals are rescaled to keep the sum 1), got {v}"
                    ),
                ));
            }
        }
    }
    Ok(())
}

impl SweepSpec {
    /// Parse and validate a sweep specification; `origin` names the file in errors and
    /// anchors a relative `material` path.
    pub fn from_str(text: &str, origin: impl AsRef<Path>) -> Result<SweepSpec> {
        let origin = origin.as_ref();
        let f: SweepFile = parse_toml(text, origin)?;
        let material = material_from_keys(f.preset, f.material, origin)?;
        check_set(&f.set, origin)?;
        let test = parse_test(f.test.as_deref(), f.confinement_mpa, origin)?;
        let seeds = seeds_from(f.seeds, origin)?;
        if f.parameter.is_empty() {
            return Err(StudyError::input(
                origin,
                "parameter",
                "no swept parameter: add a [[parameter]] table with `key` and `values`",
            ));
        }
        let mut parameters = Vec::new();
        for (i, p) in f.parameter.into_iter().enumerate() {
            let at = |k: &str| format!("parameter[{i}].{k}");
            let key = p.key.trim().to_string();
            if key.is_empty() || key.split('.').any(|s| s.trim().is_empty()) {
                return Err(StudyError::input(
                    origin,
                    at("key"),
                    format!(
                        "expected a dotted key path such as minerals.clay.fraction, got {key:?}"
                    ),
                ));
            }
            if parameters.iter().any(|q: &Parameter| q.key == key) {
                return Err(StudyError::input(
                    origin,
                    at("key"),
                    format!("{key} is swept twice"),
                ));
            }
            if p.values.is_empty() {
                return Err(StudyError::input(origin, at("values"), "the list is empty"));
            }
            for (j, v) in p.values.iter().enumerate() {
                check_value(&key, v, origin, &format!("parameter[{i}].values[{j}]"))?;
                if f.combine == Combine::Grid && p.values[..j].contains(v) {
                    return Err(StudyError::input(
                        origin,
                        format!("parameter[{i}].values[{j}]"),
                        format!("the value {v} is listed twice"),
                    ));
                }
            }
            let x = match p.x {
                Some(x) => {
                    if x.len() != p.values.len() {
                        return Err(StudyError::input(
                            origin,
                            at("x"),
                            format!(
                                "{} abscissas for {} values: give one per value",
                                x.len(),
                                p.values.len()
                            ),
                        ));
                    }
                    x
                }
                None => p
                    .values
                    .iter()
                    .map(|v| toml_number(v).unwrap_or(f64::NAN))
                    .collect(),
            };
            parameters.push(Parameter {
                label: p.label.unwrap_or_else(|| key.clone()),
                key,
                values: p.values,
                x,
            });
        }
        if f.combine == Combine::Zip {
            let n = parameters[0].values.len();
            if let Some((i, p)) = parameters
                .iter()
                .enumerate()
                .find(|(_, p)| p.values.len() != n)
            {
                return Err(StudyError::input(
                    origin,
                    format!("parameter[{i}].values"),
                    format!(
                        "combine = \"zip\" needs lists of one length: {} values here, {n} in parameter[0]",
                        p.values.len()
                    ),
                ));
            }
        }
        if f.combine == Combine::Zip {
            let n = parameters[0].values.len();
            let tuple = |j: usize| parameters.iter().map(|p| &p.values[j]).collect::<Vec<_>>();
            for j in 0..n {
                if (0..j).any(|k| tuple(k) == tuple(j)) {
                    return Err(StudyError::input(
                        origin,
                        "parameter",
                        format!("combine = \"zip\": point {j} repeats an earlier point"),
                    ));
                }
            }
        }
        let points: usize = match f.combine {
            Combine::Zip => parameters[0].values.len(),
            Combine::Grid => parameters
                .iter()
                .try_fold(1usize, |acc, p| acc.checked_mul(p.values.len()))
                .unwrap_or(usize::MAX),
        };
        if points.saturating_mul(seeds.len()) > MAX_CASES {
            return Err(StudyError::input(
                origin,
                "parameter",
                format!("the sweep expands into more than {MAX_CASES} cases"),
            ));
        }
        let fit = match f.fit {
            None => FitSpec {
                degree: 2,
                columns: vec![test.strength_column().to_string()],
                against: 0,
            },
            Some(ff) => {
                let degree = ff.degree.unwrap_or(2);
                if degree > gbdem_analysis::fit::MAX_POLYNOMIAL_DEGREE {
                    return Err(StudyError::input(
                        origin,
                        "fit.degree",
                        format!(
                            "expected a degree of at most {}, got {degree}",
                            gbdem_analysis::fit::MAX_POLYNOMIAL_DEGREE
                        ),
                    ));
                }
                let against = match ff.against {
                    None => 0,
                    Some(k) => parameters.iter().position(|p| p.key == k).ok_or_else(|| {
                        StudyError::input(
                            origin,
                            "fit.against",
                            format!("{k} is not one of the swept keys"),
                        )
                    })?,
                };
                let columns = ff
                    .columns
                    .unwrap_or_else(|| vec![test.strength_column().to_string()]);
                FitSpec {
                    degree,
                    columns,
                    against,
                }
            }
        };
        let explicit = f.name.is_some();
        let name = f.name.unwrap_or_else(|| {
            origin
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "sweep".into())
        });
        // the name becomes a folder name (`runs/sweep-NAME`), so it may not leave `runs/`
        if explicit
            && (name.is_empty()
                || name.starts_with('.')
                || !name
                    .chars()
                    .all(|c| c.is_alphanumeric() || "._=+-, ".contains(c)))
        {
            return Err(StudyError::input(
                origin,
                "name",
                format!(
                    "expected a name of letters, digits, spaces and . _ = + - , not starting \
                     with '.' (it names the output folder), got {name:?}"
                ),
            ));
        }
        let spec = SweepSpec {
            name,
            material,
            set: f.set,
            test,
            quick: f.quick,
            seeds,
            combine: f.combine,
            parameters,
            fit,
        };
        // two points whose values differ only in characters that folder names replace
        // (`"a b"` and `"a_b"`), or only in case (one folder on macOS and Windows), would share
        // a case folder and read each other's results
        let mut folders = std::collections::BTreeMap::new();
        for p in spec.points() {
            if let Some(first) = folders.insert(p.folder.to_lowercase(), p.index) {
                return Err(StudyError::input(
                    origin,
                    "parameter",
                    format!(
                        "points {first} and {} both get the case folder {:?}: give values that \
                         differ in letters (not only in case), digits or . _ = + - ,",
                        p.index, p.folder
                    ),
                ));
            }
        }
        Ok(spec)
    }
}
