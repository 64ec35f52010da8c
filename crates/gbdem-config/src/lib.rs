//! # gbdem-config
//!
//! Material files: TOML with the units in the key names, validated and converted into the SI
//! types of the library crates; and the files they name (Neper tessellations in [`neper`],
//! read with the size limits of [`input`]).
//!
//! The settings model has two stages:
//!
//! 1. **File** ([`MaterialFile`], [`schema`]): what the user writes, in mm, MPa, GPa, degrees,
//!    kg/m³ and m/s, each unit spelt in the key (`pb_ten_mpa`, `crystal_size_mm`). Unknown
//!    keys and wrong types are errors naming the full key path
//!    (`mudstone.toml: minerals.clay.pb_ten_mpa: expected a number, found a string`).
//! 2. **Resolved** ([`ResolvedConfig`]): after the range checks of [`validate`], the same
//!    content in SI as [`gbdem_specimen::Vessel`], [`gbdem_specimen::PackingParams`],
//!    [`gbdem_specimen::gbm::GbmModel`] and [`gbdem_engine::LinearMaterial`].
//!
//! Typical use:
//!
//! ```no_run
//! use gbdem_config::MaterialFile;
//! # fn main() -> Result<(), gbdem_config::ConfigError> {
//! let file = MaterialFile::preset("mudstone")?.with_overrides(&["minerals.clay.fraction=0.5"])?;
//! let quick = file.resolve()?.quick(); // the 20 × 40 mm cylinder
//! let text = file.to_toml_string()?; // the file as used, for the run folder
//! # let _ = (quick, text); Ok(()) }
//! ```
//!
//! Mineral order is the order of the `[minerals.<name>]` tables in the file (the `toml`
//! crate's `preserve_order` feature keeps it), so mineral ids are stable for a given file.
//!
//! Built-in presets ([`PRESETS`]): `mudstone`, the PFC-GBM mudstone of Wang et al. (2025),
//! Table 2 (physics.md §14.5), with every choice the paper leaves open (physics.md §15)
//! commented in the file.

mod error;
pub mod input;
pub mod neper;
pub mod overrides;
pub mod properties;
pub mod reference;
mod resolve;
pub mod schema;
pub mod validate;
mod values;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

pub use error::ConfigError;
use error::InFile;
pub use overrides::{Override, apply_overrides};
pub use properties::{LabValues, Property};
pub use resolve::{ResolvedConfig, parse_color};
pub use schema::MaterialFile;

/// Built-in presets: (name, TOML text).
pub const PRESETS: &[(&str, &str)] = &[
    ("mudstone", include_str!("../presets/mudstone.toml")),
    ("mudstone-lab", include_str!("../presets/mudstone-lab.toml")),
];

/// The TOML text of the built-in preset `name`, if there is one.
pub fn preset(name: &str) -> Option<&'static str> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

/// The names of the built-in presets.
pub fn preset_names() -> Vec<&'static str> {
    PRESETS.iter().map(|(n, _)| *n).collect()
}

/// The origin label of a built-in preset: `<preset NAME>`.
pub fn preset_origin(name: &str) -> PathBuf {
    PathBuf::from(format!("<preset {name}>"))
}

/// Parse TOML text into a table (no schema checks yet); syntax errors name the line and
/// column.
pub fn parse_table(text: &str, origin: &Path) -> Result<toml::Table, ConfigError> {
    text.parse::<toml::Table>().map_err(|e| {
        let at = e.span().map(|span| {
            let before = text.get(..span.start).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!(" at line {line}, column {column}")
        });
        ConfigError::new(
            origin,
            "",
            format!(
                "TOML syntax error{}: {}",
                at.unwrap_or_default(),
                e.message().trim()
            ),
        )
    })
}

fn read(path: &Path) -> Result<String, ConfigError> {
    crate::input::read_text(path)
        .map_err(|e| ConfigError::new(path, "", format!("cannot read the material file: {e}")))
}

impl MaterialFile {
    /// Parse and validate a material file from its text; `origin` names it in errors and
    /// anchors its relative paths (`lab.curve_csv`).
    pub fn from_str(text: &str, origin: impl AsRef<Path>) -> Result<MaterialFile, ConfigError> {
        let origin = origin.as_ref();
        Self::from_table(parse_table(text, origin)?, origin)
    }

    /// Read, parse and validate a material file.
    pub fn load(path: impl AsRef<Path>) -> Result<MaterialFile, ConfigError> {
        let path = path.as_ref();
        Self::from_str(&read(path)?, path)
    }

    /// The built-in preset `name` (see [`PRESETS`]), parsed and validated; its origin is
    /// `<preset NAME>`.
    pub fn preset(name: &str) -> Result<MaterialFile, ConfigError> {
        let origin = preset_origin(name);
        let text = preset(name).ok_or_else(|| {
            ConfigError::new(
                &origin,
                "",
                format!(
                    "no built-in preset named \"{name}\" (available: {})",
                    preset_names().join(", ")
                ),
            )
        })?;
        Self::from_str(text, origin)
    }

    /// Deserialize and validate a material file from a TOML table (e.g. after
    /// [`apply_overrides`]).
    pub fn from_table(
        table: toml::Table,
        origin: impl AsRef<Path>,
    ) -> Result<MaterialFile, ConfigError> {
        let origin = origin.as_ref();
        let mut file: MaterialFile = serde_path_to_error::deserialize(table)
            .map_err(|e| validate::translate_serde_error(e).in_file(origin))?;
        file.origin = origin.to_path_buf();
        file.validate()?;
        Ok(file)
    }

    /// Run every check of [`validate`] and the conversion into SI (without keeping it).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.resolve().map(|_| ())
    }

    /// The file as a TOML table, every default written out.
    pub fn to_table(&self) -> Result<toml::Table, ConfigError> {
        toml::Table::try_from(self).map_err(|e| {
            ConfigError::new(
                &self.origin,
                "",
                format!("cannot encode the material file: {e}"),
            )
        })
    }

    /// This file with `key.path=value` overrides applied (see [`overrides`]), validated again.
    /// The overrides apply to the file with its defaults written out. An error caused by an
    /// override says so.
    pub fn with_overrides<S: AsRef<str>>(
        &self,
        overrides: &[S],
    ) -> Result<MaterialFile, ConfigError> {
        Self::from_table_with_overrides(self.to_table()?, &self.origin, overrides)
    }

    /// Parse a material file's text, apply `key.path=value` overrides to it (so an override
    /// can also supply a missing key or repair a wrong one), then validate.
    pub fn from_str_with_overrides<S: AsRef<str>>(
        text: &str,
        origin: impl AsRef<Path>,
        overrides: &[S],
    ) -> Result<MaterialFile, ConfigError> {
        let origin = origin.as_ref();
        Self::from_table_with_overrides(parse_table(text, origin)?, origin, overrides)
    }

    /// [`MaterialFile::load`] with overrides, as [`MaterialFile::from_str_with_overrides`].
    pub fn load_with_overrides<S: AsRef<str>>(
        path: impl AsRef<Path>,
        overrides: &[S],
    ) -> Result<MaterialFile, ConfigError> {
        let path = path.as_ref();
        Self::from_str_with_overrides(&read(path)?, path, overrides)
    }

    fn from_table_with_overrides<S: AsRef<str>>(
        mut table: toml::Table,
        origin: &Path,
        overrides: &[S],
    ) -> Result<MaterialFile, ConfigError> {
        apply_overrides(&mut table, overrides)?;
        Self::from_table(table, origin).map_err(|mut e| {
            // the override that set this key (or a table holding it), else one below it
            let keys: Vec<(&str, String)> = overrides
                .iter()
                .map(AsRef::as_ref)
                .filter_map(|s| Override::parse(s).ok().map(|o| (s, o.key())))
                .collect();
            let set_it = |k: &String| {
                e.key == *k
                    || e.key.starts_with(&format!("{k}."))
                    || e.key.starts_with(&format!("{k}["))
            };
            let below = |k: &String| !e.key.is_empty() && k.starts_with(&format!("{}.", e.key));
            let culprit = keys
                .iter()
                .rev()
                .find(|(_, k)| set_it(k))
                .or_else(|| keys.iter().rev().find(|(_, k)| below(k)))
                .map(|(s, _)| *s);
            if let Some(s) = culprit {
                e.message = format!("{} (from --set {s})", e.message);
            }
            e
        })
    }

    /// The file as TOML text with every default written out, for the run folder. A relative
    /// `lab.curve_csv` or `grains.tessellation_file` is written as an absolute path, so the
    /// copy works from any folder; reading the text back gives the same [`ResolvedConfig`].
    pub fn to_toml_string(&self) -> Result<String, ConfigError> {
        let mut copy = self.clone();
        let in_file = |i: error::Issue| i.in_file(&self.origin);
        if let Some(p) = resolve::resolve_curve_path(&self.origin, &self.lab).map_err(in_file)? {
            copy.lab.curve_csv = Some(p.to_string_lossy().into_owned());
        }
        if let Some(p) =
            resolve::resolve_tessellation_path(&self.origin, &self.grains).map_err(in_file)?
        {
            copy.grains.tessellation_file = Some(p.to_string_lossy().into_owned());
        }
        let body = toml::to_string(&copy).map_err(|e| {
            ConfigError::new(
                &self.origin,
                "",
                format!("cannot encode the material file: {e}"),
            )
        })?;
        Ok(format!(
            "# gbdem material file \"{}\" as used (from {}; overrides applied, defaults written out)\n\n{body}",
            self.name,
            self.origin.display()
        ))
    }
}
