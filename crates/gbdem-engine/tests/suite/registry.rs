//! The contact-model registry: every registered model has its source folder, its documentation
//! page and its golden file, and the golden suite runs that file.

use super::golden::{runner, workspace_root};
use gbdem_engine::interactions::PairModel;
use gbdem_engine::models::registry::{self, ModelEntry};
use std::path::Path;

/// What is missing or wrong for `m`, with the workspace at `root` (empty when nothing is).
fn problems(root: &Path, m: &ModelEntry) -> Vec<String> {
    let mut out = Vec::new();
    let folder = root.join("crates/gbdem-engine/src/models").join(m.name);
    if !folder.join("mod.rs").is_file() {
        out.push(format!("{}: no source folder {}", m.name, folder.display()));
    }
    if m.doc_page != format!("docs/models/{}.md", m.name) {
        out.push(format!(
            "{}: doc page {} is not docs/models/<name>.md",
            m.name, m.doc_page
        ));
    }
    if !root.join(m.doc_page).is_file() {
        out.push(format!("{}: no documentation page {}", m.name, m.doc_page));
    }
    if !root.join(m.golden_file).is_file() {
        out.push(format!("{}: no golden file {}", m.name, m.golden_file));
    }
    if runner(m.name).is_none() {
        out.push(format!("{}: the golden suite has no runner for it", m.name));
    }
    if m.pfc_name.is_empty() {
        out.push(format!("{}: no PFC name", m.name));
    }
    out
}

#[test]
fn every_registered_model_has_its_folder_doc_page_and_covered_golden_file() {
    let root = workspace_root();
    assert!(
        registry::MODELS.len() >= 4,
        "the four models are registered"
    );
    let mut names: Vec<&str> = registry::MODELS.iter().map(|m| m.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(
        names.len(),
        registry::MODELS.len(),
        "model names are unique"
    );
    let all: Vec<String> = registry::MODELS
        .iter()
        .flat_map(|m| problems(&root, m))
        .collect();
    assert!(all.is_empty(), "registry problems:\n{}", all.join("\n"));
    for m in registry::MODELS {
        assert_eq!(registry::find(m.name), Some(m));
    }
    for tag in PairModel::ALL {
        assert!(
            registry::find(tag.model_name()).is_some(),
            "{tag:?}: its model {} is not registered",
            tag.model_name()
        );
    }
}

/// The check above fails for a model whose files are missing (so it is not vacuous).
#[test]
fn the_registry_check_reports_a_model_without_doc_page_or_golden_file() {
    let root = workspace_root();
    let ghost = ModelEntry {
        name: "ghost_joint",
        pfc_name: "ghostjoint",
        doc_page: "docs/models/ghost_joint.md",
        golden_file: "crates/gbdem-engine/tests/data/ghost_joint.toml",
        breaks: None,
        used_for: "nothing",
    };
    let p = problems(&root, &ghost);
    for what in [
        "source folder",
        "documentation page",
        "golden file",
        "no runner",
    ] {
        assert!(
            p.iter().any(|s| s.contains(what)),
            "missing `{what}` in {p:?}"
        );
    }
    // a registered model whose doc page moved is reported too
    let moved = ModelEntry {
        doc_page: "docs/models/linear_moved.md",
        ..registry::MODELS[0]
    };
    assert!(!problems(&root, &moved).is_empty());
}
