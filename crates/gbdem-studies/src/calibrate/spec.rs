//! The calibration specification (`CAL.toml`) and its resolution against the base material.
//!
//! ```toml
//! preset = "mudstone"                 # or material = "rock.toml" (relative to this file)
//! set = ["specimen.quick.diameter_mm=12", "specimen.quick.height_mm=24"]
//! quick = true                        # the material's [specimen.quick] specimen
//! seeds = [1, 2]                      # seeds per evaluation (default [1])
//! budget = 40                         # at most this many evaluations (default 40)
//! tolerance = 1e-4                    # stop when the objective is ≤ this (default 1e-4)
//! simplex_tolerance = 1e-6            # … or when the simplex's objectives agree this well
//! initial_step = 0.25                 # initial simplex size in normalised units (default 0.25)
//! # confinement_mpa = [1, 2, 4]       # triaxial σ3 for c and φ (default: loading.confinement_mpa)
//!
//! [[parameter]]                       # a scale on several keys …
//! name = "stiffness"
//! scale = ["minerals.*.emod_gpa", "minerals.*.pb_emod_gpa", "interface.emod_gpa", "interface.pb_emod_gpa"]
//! min = 0.5
//! max = 2.0
//! # start = 1.0                       # default: 1 for a scale, the file's value for a key
//!
//! [[parameter]]                       # … or one key's value
//! key = "interface.ten_mpa"
//! min = 1.0
//! max = 10.0
//! space = "log"                       # "log" (default when min > 0) or "linear"
//!
//! [targets]                           # any of the six; a number (weight 1),
//! ucs_mpa = 10.14                     # { value = …, weight = … }, or "lab" for the
//! young_gpa = { value = 2.56, weight = 2.0 }   # material's [lab] value
//! poisson = "lab"
//! ```
//!
//! The objective is Σ wᵢ ((achievedᵢ − targetᵢ)/targetᵢ)² over the targets, with the
//! achieved values averaged over the seeds (c and φ from the Mohr–Coulomb line through the
//! seed-averaged triaxial peaks). A `*` segment in a key matches every key at that level
//! (`minerals.*.pb_ten_mpa` is the four minerals' bond tensile strength).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Result, StudyError};
use crate::parse::{expand_pattern, lookup, parse_toml, toml_number};
use crate::properties::{Needs, Property};
use crate::spec::{MaterialRef, check_seeds, check_set, material_from_keys};

/// How a parameter maps to the optimizer's unit interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Space {
    /// u = (x − min)/(max − min).
    Linear,
    /// u = ln(x/min)/ln(max/min) (needs min > 0): equal steps are equal ratios.
    Log,
}

impl Space {
    /// The unit coordinate of `x` in [min, max].
    pub fn to_unit(self, x: f64, min: f64, max: f64) -> f64 {
        match self {
            Space::Linear => (x - min) / (max - min),
            Space::Log => (x / min).ln() / (max / min).ln(),
        }
    }

    /// The value at unit coordinate `u` (not clamped).
    pub fn from_unit(self, u: f64, min: f64, max: f64) -> f64 {
        match self {
            Space::Linear => min + u * (max - min),
            Space::Log => min * (max / min).powf(u),
        }
    }
}

/// What a calibration parameter changes.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamKind {
    /// The value of one key.
    Key(String),
    /// A factor on the base values of several keys: (key, base value).
    Scale(Vec<(String, f64)>),
}

/// One resolved calibration parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct CalParameter {
    /// Name in reports (the key for a key parameter).
    pub name: String,
    /// What it changes.
    pub kind: ParamKind,
    /// Lower bound (value or factor).
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Starting value.
    pub start: f64,
    /// Mapping to the unit interval.
    pub space: Space,
}

impl CalParameter {
    /// The `key=value` overrides for the parameter value `x`.
    pub fn overrides(&self, x: f64) -> Vec<String> {
        match &self.kind {
            ParamKind::Key(k) => vec![format!("{k}={}", crate::parse::format_float(x))],
            ParamKind::Scale(keys) => keys
                .iter()
                .map(|(k, base)| format!("{k}={}", crate::parse::format_float(base * x)))
                .collect(),
        }
    }
}

/// One target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The property.
    pub property: Property,
    /// Its target value (in the property's unit).
    pub value: f64,
    /// Weight in the objective.
    pub weight: f64,
}

/// A resolved calibration problem.
#[derive(Clone, Debug, PartialEq)]
pub struct CalProblem {
    /// The material model.
    pub material: MaterialRef,
    /// Overrides applied before the parameters'.
    pub set: Vec<String>,
    /// Quick specimen.
    pub quick: bool,
    /// Seeds per evaluation.
    pub seeds: Vec<u64>,
    /// Evaluation budget.
    pub budget: usize,
    /// Objective value at which to stop.
    pub tolerance: f64,
    /// Standard deviation of the simplex's objectives at which to stop.
    pub simplex_tolerance: f64,
    /// Initial simplex edge in unit coordinates.
    pub initial_step: f64,
    /// Triaxial confinements (MPa), used when c or φ is a target.
    pub confinements_mpa: Vec<f64>,
    /// The parameters.
    pub parameters: Vec<CalParameter>,
    /// The targets.
    pub targets: Vec<Target>,
}

impl CalProblem {
    /// Every override of an evaluation at the parameter values `x`: `set`, then each
    /// parameter's.
    pub fn overrides(&self, x: &[f64]) -> Vec<String> {
        let mut out = self.set.clone();
        for (p, &v) in self.parameters.iter().zip(x) {
            out.extend(p.overrides(v));
        }
        out
    }

    /// The tests the targets need, sorted.
    pub fn needs(&self) -> Vec<Needs> {
        let mut n: Vec<Needs> = self.targets.iter().map(|t| t.property.needs()).collect();
        n.sort();
        n.dedup();
        n
    }

    /// The starting values.
    pub fn start(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.start).collect()
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamFile {
    name: Option<String>,
    key: Option<String>,
    scale: Option<Vec<String>>,
    min: f64,
    max: f64,
    start: Option<f64>,
    space: Option<Space>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum TargetFile {
    Value(f64),
    Lab(String),
    Full {
        value: TargetValue,
        weight: Option<f64>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum TargetValue {
    Value(f64),
    Lab(String),
}

/// `[targets]`: a target per property, keyed by the property's key ([`Property::key`]).
type TargetsFile = std::collections::BTreeMap<String, TargetFile>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CalFile {
    preset: Option<String>,
    material: Option<String>,
    #[serde(default)]
    set: Vec<String>,
    #[serde(default)]
    quick: bool,
    seeds: Option<Vec<u64>>,
    budget: Option<usize>,
    tolerance: Option<f64>,
    simplex_tolerance: Option<f64>,
    initial_step: Option<f64>,
    confinement_mpa: Option<Vec<f64>>,
    #[serde(default)]
    parameter: Vec<ParamFile>,
    targets: Option<TargetsFile>,
}

/// A parsed calibration specification, before it is resolved against the material.
#[derive(Debug)]
pub struct CalSpec {
    /// The file the spec came from (for messages).
    pub origin: PathBuf,
    /// The material model.
    pub material: MaterialRef,
    /// Overrides applied before the parameters'.
    pub set: Vec<String>,
    file: CalFile,
}

fn positive(v: Option<f64>, default: f64, origin: &Path, key: &str) -> Result<f64> {
    let x = v.unwrap_or(default);
    if !(x >= 0.0) || !x.is_finite() {
        return Err(StudyError::input(
            origin,
            key,
            format!("expected a finite number ≥ 0, got {x}"),
        ));
    }
    Ok(x)
}

impl CalSpec {
    /// Parse a calibration specification (checks that need the material come in
    /// [`CalSpec::resolve`]).
    pub fn from_str(text: &str, origin: impl AsRef<Path>) -> Result<CalSpec> {
        let origin = origin.as_ref();
        let file: CalFile = parse_toml(text, origin)?;
        let material = material_from_keys(file.preset.clone(), file.material.clone(), origin)?;
        check_set(&file.set, origin)?;
        Ok(CalSpec {
            origin: origin.to_path_buf(),
            material,
            set: file.set.clone(),
            file,
        })
    }

    /// Resolve against the base material's table (the material file after `set`, with its
    /// defaults written out): expand key patterns, read the base values of scaled keys, the
    /// `"lab"` targets and the default confinements, and check every bound.
    pub fn resolve(&self, base: &toml::Table) -> Result<CalProblem> {
        let o = self.origin.as_path();
        let f = &self.file;
        let seeds = f.seeds.clone().unwrap_or_else(|| vec![1]);
        check_seeds(&seeds, o)?;
        let budget = f.budget.unwrap_or(40);
        if budget == 0 {
            return Err(StudyError::input(
                o,
                "budget",
                "at least one evaluation is needed",
            ));
        }
        let tolerance = positive(f.tolerance, 1e-4, o, "tolerance")?;
        let simplex_tolerance = positive(f.simplex_tolerance, 1e-6, o, "simplex_tolerance")?;
        let initial_step = positive(f.initial_step, 0.25, o, "initial_step")?;
        if !(initial_step > 0.0 && initial_step <= 1.0) {
            return Err(StudyError::input(
                o,
                "initial_step",
                format!("expected a step in (0, 1] (unit coordinates), got {initial_step}"),
            ));
        }
        if f.parameter.is_empty() {
            return Err(StudyError::input(
                o,
                "parameter",
                "no parameter to calibrate: add a [[parameter]] table with `key` or `scale`, `min` and `max`",
            ));
        }
        let mut parameters = Vec::new();
        for (i, p) in f.parameter.iter().enumerate() {
            let at = |k: &str| format!("parameter[{i}].{k}");
            if !(p.min.is_finite() && p.max.is_finite() && p.min < p.max) {
                return Err(StudyError::input(
                    o,
                    at("max"),
                    format!(
                        "expected finite bounds with min < max, got [{}, {}]",
                        p.min, p.max
                    ),
                ));
            }
            let (kind, name, natural_start) = match (&p.key, &p.scale) {
                (Some(_), Some(_)) | (None, None) => {
                    return Err(StudyError::input(
                        o,
                        format!("parameter[{i}]"),
                        "give either `key` (one key's value) or `scale` (a factor on several keys)",
                    ));
                }
                (Some(k), None) => {
                    let k = k.trim().to_string();
                    // a key the file does not hold is left to the validation of each
                    // evaluation; its start is then the centre of the range unless given
                    let natural = lookup(base, &k).and_then(toml_number);
                    (
                        ParamKind::Key(k.clone()),
                        p.name.clone().unwrap_or(k),
                        natural,
                    )
                }
                (None, Some(patterns)) => {
                    let mut keys: Vec<(String, f64)> = Vec::new();
                    for (j, pat) in patterns.iter().enumerate() {
                        let found = expand_pattern(base, pat.trim());
                        if found.is_empty() {
                            return Err(StudyError::input(
                                o,
                                format!("parameter[{i}].scale[{j}]"),
                                format!("{pat} matches no key of the material file"),
                            ));
                        }
                        for k in found {
                            let Some(v) = lookup(base, &k).and_then(toml_number) else {
                                return Err(StudyError::input(
                                    o,
                                    format!("parameter[{i}].scale[{j}]"),
                                    format!(
                                        "{k} is not a number in the material file, so it cannot be scaled"
                                    ),
                                ));
                            };
                            if !keys.iter().any(|(q, _)| *q == k) {
                                keys.push((k, v));
                            }
                        }
                    }
                    let name = p.name.clone().unwrap_or_else(|| format!("scale{i}"));
                    (ParamKind::Scale(keys), name, Some(1.0))
                }
            };
            if parameters.iter().any(|q: &CalParameter| q.name == name) {
                return Err(StudyError::input(
                    o,
                    at("name"),
                    format!("two parameters are named {name}"),
                ));
            }
            let space = match p.space {
                Some(Space::Log) if p.min <= 0.0 => {
                    return Err(StudyError::input(
                        o,
                        at("space"),
                        format!("a log space needs min > 0, got {}", p.min),
                    ));
                }
                Some(s) => s,
                None if p.min > 0.0 => Space::Log,
                None => Space::Linear,
            };
            let start = match p.start {
                Some(s) => {
                    if !(s >= p.min && s <= p.max) {
                        return Err(StudyError::input(
                            o,
                            at("start"),
                            format!("the start {s} is outside [{}, {}]", p.min, p.max),
                        ));
                    }
                    s
                }
                None => match natural_start {
                    Some(s) if s >= p.min && s <= p.max => s,
                    _ => space.from_unit(0.5, p.min, p.max),
                },
            };
            parameters.push(CalParameter {
                name,
                kind,
                min: p.min,
                max: p.max,
                start,
                space,
            });
        }
        let targets = self.targets(base)?;
        let needs_triaxial = targets
            .iter()
            .any(|t| t.property.needs() == Needs::Triaxial);
        let confinements_mpa = match &f.confinement_mpa {
            Some(c) => c.clone(),
            None => lookup(base, "loading.confinement_mpa")
                .and_then(|v| v.as_array())
                .map(|a| a.iter().filter_map(toml_number).collect())
                .unwrap_or_default(),
        };
        if needs_triaxial {
            let mut distinct = confinements_mpa.clone();
            distinct.sort_by(f64::total_cmp);
            distinct.dedup();
            if distinct.len() < 2
                || distinct.len() < confinements_mpa.len()
                || confinements_mpa
                    .iter()
                    .any(|c| !(c.is_finite() && *c >= 0.0))
            {
                return Err(StudyError::input(
                    o,
                    "confinement_mpa",
                    "cohesion and friction-angle targets need at least two confining stresses, \
                     all distinct, finite and ≥ 0 (MPa)",
                ));
            }
        }
        Ok(CalProblem {
            material: self.material.clone(),
            set: self.set.clone(),
            quick: f.quick,
            seeds,
            budget,
            tolerance,
            simplex_tolerance,
            initial_step,
            confinements_mpa,
            parameters,
            targets,
        })
    }

    fn targets(&self, base: &toml::Table) -> Result<Vec<Target>> {
        let o = self.origin.as_path();
        let Some(t) = &self.file.targets else {
            return Err(StudyError::input(
                o,
                "targets",
                "no targets: add a [targets] table (ucs_mpa, tensile_strength_mpa, young_gpa, poisson, cohesion_mpa, friction_angle_deg)",
            ));
        };
        if let Some(k) = t.keys().find(|k| Property::from_key(k).is_none()) {
            let known: Vec<&str> = Property::ALL.iter().map(|p| p.key()).collect();
            return Err(StudyError::input(
                o,
                format!("targets.{k}"),
                format!("not a property; expected one of {}", known.join(", ")),
            ));
        }
        let mut out = Vec::new();
        for prop in Property::ALL {
            let Some(entry) = t.get(prop.key()) else {
                continue;
            };
            let key = format!("targets.{}", prop.key());
            let lab = |s: &str| -> Result<f64> {
                if s != "lab" {
                    return Err(StudyError::input(
                        o,
                        &key,
                        format!(
                            "expected a number, {{ value = …, weight = … }} or \"lab\", got \"{s}\""
                        ),
                    ));
                }
                lookup(base, &format!("lab.{}", prop.key()))
                    .and_then(toml_number)
                    .ok_or_else(|| {
                        StudyError::input(
                            o,
                            &key,
                            format!("\"lab\": the material file has no lab.{}", prop.key()),
                        )
                    })
            };
            let (value, weight) = match entry {
                TargetFile::Value(v) => (*v, 1.0),
                TargetFile::Lab(s) => (lab(s)?, 1.0),
                TargetFile::Full { value, weight } => {
                    let v = match value {
                        TargetValue::Value(v) => *v,
                        TargetValue::Lab(s) => lab(s)?,
                    };
                    (v, weight.unwrap_or(1.0))
                }
            };
            if !(value.is_finite() && value != 0.0) {
                return Err(StudyError::input(
                    o,
                    &key,
                    format!(
                        "expected a finite, non-zero target (the error is relative to it), got {value}"
                    ),
                ));
            }
            if !(weight >= 0.0 && weight.is_finite()) {
                return Err(StudyError::input(
                    o,
                    format!("{key}.weight"),
                    format!("expected a weight ≥ 0, got {weight}"),
                ));
            }
            out.push(Target {
                property: prop,
                value,
                weight,
            });
        }
        if out.iter().all(|t| t.weight == 0.0) {
            return Err(StudyError::input(
                o,
                "targets",
                "at least one target with a weight > 0 is needed",
            ));
        }
        Ok(out)
    }
}
