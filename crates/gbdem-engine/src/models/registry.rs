//! The registry of contact models: one entry per model, with where its documentation page and
//! its golden-value file live. The engine tests check, for every entry, that both files exist
//! and that the golden suite runs the file (`tests/suite/registry.rs`).

use crate::events::BondKind;

/// One registered contact model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelEntry {
    /// Name: the folder `src/models/<name>/`, the module `models::<name>` and the `model` key
    /// of its golden file.
    pub name: &'static str,
    /// The name of the same model in PFC.
    pub pfc_name: &'static str,
    /// Its documentation page, relative to the workspace root (`docs/models/<name>.md`).
    pub doc_page: &'static str,
    /// Its golden-value file, relative to the workspace root
    /// (`crates/gbdem-engine/tests/data/<name>.toml`).
    pub golden_file: &'static str,
    /// The kind of the crack events it emits, if it can break.
    pub breaks: Option<BondKind>,
    /// Where the model acts.
    pub used_for: &'static str,
}

/// A registry entry for the model `name` (a string literal): the documentation page and golden
/// file paths follow from the name.
macro_rules! model {
    ($name:literal, $pfc:literal, $breaks:expr, $used_for:literal) => {
        ModelEntry {
            name: $name,
            pfc_name: $pfc,
            doc_page: concat!("docs/models/", $name, ".md"),
            golden_file: concat!("crates/gbdem-engine/tests/data/", $name, ".toml"),
            breaks: $breaks,
            used_for: $used_for,
        }
    };
}

/// Every registered contact model, one line each.
pub const MODELS: &[ModelEntry] = &[
    model!(
        "linear",
        "linear",
        None,
        "every unbonded ball–ball and ball–wall contact"
    ),
    model!(
        "parallel_bond",
        "linearpbond",
        Some(BondKind::ParallelBond),
        "intra-grain contacts"
    ),
    model!(
        "smooth_joint",
        "smoothjoint",
        Some(BondKind::SmoothJoint),
        "grain-boundary contacts"
    ),
    model!(
        "flat_joint",
        "flatjoint",
        Some(BondKind::FlatJoint),
        "intra-grain contacts instead of parallel bonds, and grain boundaries"
    ),
];

/// The registered model called `name`, if any.
pub fn find(name: &str) -> Option<&'static ModelEntry> {
    MODELS.iter().find(|m| m.name == name)
}
