//! The material model of a run: where it comes from ([`ModelSource`]: a preset or a file, the
//! `--set` overrides, the quick specimen, the seed) and what it resolves to ([`Model`]).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use anyhow::Result;
use gbdem_config::{MaterialFile, ResolvedConfig};

use crate::error::input;

/// Where a material comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialRef {
    /// A built-in preset by name (`mudstone`, `mudstone-lab`).
    Preset(String),
    /// A material file.
    File(PathBuf),
}

impl MaterialRef {
    /// How a report names the material: "the preset `mudstone`" or "the material file `path`".
    pub fn describe(&self) -> String {
        match self {
            MaterialRef::Preset(name) => format!("the preset `{name}`"),
            MaterialRef::File(path) => format!("the material file `{}`", path.display()),
        }
    }
}

/// Everything that selects the material model of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelSource {
    /// The preset or file.
    pub material: MaterialRef,
    /// `KEY=VALUE` overrides, applied in order.
    pub overrides: Vec<String>,
    /// The material's quick specimen (`[specimen.quick]`) instead of the full one.
    pub quick: bool,
    /// The genesis seed; `None` takes the material's.
    pub seed: Option<u64>,
}

impl ModelSource {
    /// A preset, full size, its own seed, no overrides.
    pub fn preset(name: &str) -> Self {
        Self {
            material: MaterialRef::Preset(name.into()),
            overrides: Vec::new(),
            quick: false,
            seed: None,
        }
    }
}

/// The material model of a run: the (overridden) file text and its SI resolution.
pub struct Model {
    /// The file after the overrides, as written into the run folder.
    pub text: String,
    /// The resolved configuration (quick variant applied when asked).
    pub config: ResolvedConfig,
    /// Seed of the genesis.
    pub seed: u64,
    /// Short name for default folder names (`mudstone`, `mudstone-quick`).
    pub name: String,
}

impl Model {
    /// Load, override, validate and resolve. Every error is an input error that names the
    /// file and the key.
    pub fn load(source: &ModelSource) -> Result<Model> {
        let file = match &source.material {
            MaterialRef::File(path) => MaterialFile::load_with_overrides(path, &source.overrides),
            MaterialRef::Preset(name) => {
                MaterialFile::preset(name).and_then(|f| f.with_overrides(&source.overrides))
            }
        }
        .map_err(|e| input(e.to_string()))?;
        let config = file
            .resolve_with(source.quick)
            .map_err(|e| input(e.to_string()))?;
        let text = file.to_toml_string().map_err(|e| input(e.to_string()))?;
        let seed = source.seed.unwrap_or(config.seed);
        Ok(Self::named(text, config, seed))
    }

    /// The model of a stored material file text (a run folder's), `origin` naming it in errors.
    pub fn from_text(text: &str, quick: bool, seed: u64, origin: &Path) -> Result<Model> {
        let file = MaterialFile::from_str(text, origin).map_err(|e| input(e.to_string()))?;
        let config = file.resolve_with(quick).map_err(|e| input(e.to_string()))?;
        Ok(Self::named(text.to_string(), config, seed))
    }

    fn named(text: String, config: ResolvedConfig, seed: u64) -> Model {
        let mut name = config.name.clone();
        if config.quick {
            name.push_str("-quick");
        }
        Model {
            text,
            config,
            seed,
            name,
        }
    }
}
