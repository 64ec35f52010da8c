//! Case expansion: the points of a sweep (one value per swept key) times its seeds, with
//! stable ids and folder names derived from the values themselves, so that a re-run (or a
//! sweep with more values) finds each finished case again and never mistakes one for another.
//!
//! A point's folder is `key=value` for each swept key, joined by `,`
//! (`minerals.clay.fraction=0.45`); floats are written in their shortest exact form (`0.45`,
//! `1.0`, `25000.0`) and integers without a point (`25000`), so `1` and `1.0` stay distinct.
//! Characters outside `[A-Za-z0-9._=+,-]` become `_`, and a name longer than 120 characters is
//! cut and ended with a hash of the full name. A case lives in `cases/<point>/seed<seed>`.

use std::path::PathBuf;

use crate::parse::{fnv1a, toml_value_text};
use crate::spec::{Combine, SweepSpec};

/// One value of a swept key.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// Dotted key path.
    pub key: String,
    /// Its value at this point.
    pub value: toml::Value,
}

impl Setting {
    /// The `key=value` override.
    pub fn override_string(&self) -> String {
        format!("{}={}", self.key, toml_value_text(&self.value))
    }
}

/// One point of a sweep: a value for every swept key.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Position in the sweep (grid order: the first parameter varies slowest).
    pub index: usize,
    /// The value of each swept key, in the order of the parameters.
    pub settings: Vec<Setting>,
    /// The abscissa of each parameter at this point (see [`crate::spec::Parameter::x`]).
    pub x: Vec<f64>,
    /// Folder name of the point (see the module documentation).
    pub folder: String,
}

/// One run: a point and a seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Index of the point.
    pub point: usize,
    /// Genesis seed.
    pub seed: u64,
    /// Stable id: `<point folder>/seed<seed>`.
    pub id: String,
    /// Folder relative to the sweep's output folder: `cases/<point folder>/seed<seed>`.
    pub folder: PathBuf,
    /// Every override of the case: the spec's `set`, then the swept settings.
    pub overrides: Vec<String>,
}

/// Longest folder name kept as is.
const MAX_NAME: usize = 120;

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=+-,".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The text of a value in a folder name: floats in their shortest exact form, strings
/// without quotes.
pub fn value_label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => toml_value_text(other),
    }
}

/// The folder name of a point with these settings.
pub fn point_folder(settings: &[Setting]) -> String {
    let full: Vec<String> = settings
        .iter()
        .map(|s| format!("{}={}", s.key, value_label(&s.value)))
        .collect();
    let full = full.join(",");
    let name = sanitize(&full);
    if name.len() <= MAX_NAME {
        name
    } else {
        let cut: String = name.chars().take(MAX_NAME - 17).collect();
        format!("{cut}-{:016x}", fnv1a(full.as_bytes()))
    }
}

impl SweepSpec {
    /// The points of the sweep, in order (grid: the first parameter varies slowest; zip:
    /// index by index).
    pub fn points(&self) -> Vec<Point> {
        let combos: Vec<Vec<usize>> = match self.combine {
            Combine::Zip => (0..self.parameters[0].values.len())
                .map(|i| vec![i; self.parameters.len()])
                .collect(),
            Combine::Grid => {
                let mut combos = vec![Vec::new()];
                for p in &self.parameters {
                    let mut next = Vec::with_capacity(combos.len() * p.values.len());
                    for c in &combos {
                        for j in 0..p.values.len() {
                            let mut c = c.clone();
                            c.push(j);
                            next.push(c);
                        }
                    }
                    combos = next;
                }
                combos
            }
        };
        combos
            .into_iter()
            .enumerate()
            .map(|(index, idx)| {
                let settings: Vec<Setting> = idx
                    .iter()
                    .zip(&self.parameters)
                    .map(|(&j, p)| Setting {
                        key: p.key.clone(),
                        value: p.values[j].clone(),
                    })
                    .collect();
                let x = idx
                    .iter()
                    .zip(&self.parameters)
                    .map(|(&j, p)| p.x[j])
                    .collect();
                Point {
                    index,
                    folder: point_folder(&settings),
                    settings,
                    x,
                }
            })
            .collect()
    }

    /// Every case: each point with each seed (point-major order).
    pub fn cases(&self) -> Vec<Case> {
        let mut out = Vec::new();
        for p in self.points() {
            for &seed in &self.seeds {
                let mut overrides = self.set.clone();
                overrides.extend(p.settings.iter().map(Setting::override_string));
                out.push(Case {
                    point: p.index,
                    seed,
                    id: format!("{}/seed{seed}", p.folder),
                    folder: PathBuf::from("cases")
                        .join(&p.folder)
                        .join(format!("seed{seed}")),
                    overrides,
                });
            }
        }
        out
    }
}
