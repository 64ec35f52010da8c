//! The typed `summary.json` schema reads every run summary committed in `results/`, and
//! writes those of the current layout (a specimen with a `genesis` object) back unchanged but
//! for the schema version it adds, so the readers that moved from JSON keys to [`RunSummary`]
//! see the same numbers.

use std::path::{Path, PathBuf};

use gbdem_run::RunSummary;

fn summaries(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            summaries(&p, out);
        } else if p.file_name().is_some_and(|n| n == "summary.json") {
            out.push(p);
        }
    }
}

#[test]
fn committed_run_summaries_round_trip_through_the_typed_schema() {
    let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../results");
    let mut files = Vec::new();
    summaries(&results, &mut files);
    let (mut read, mut checked) = (0, 0);
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let document: serde_json::Value = serde_json::from_str(&text).unwrap();
        // run summaries only (not series, characterisations or specimen folders)
        let is_run = document.get("crack_analysis").is_some();
        if !is_run {
            continue;
        }
        let typed: RunSummary = serde_json::from_value(document.clone())
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        read += 1;
        // older layouts (a flat specimen object) are read, with their missing keys defaulted
        if document.pointer("/specimen/genesis").is_none() {
            continue;
        }
        let mut back = serde_json::to_value(&typed).unwrap();
        back.as_object_mut().unwrap().remove("summary_version");
        let mut original = document.clone();
        original.as_object_mut().unwrap().remove("summary_version");
        assert_eq!(back, original, "{}", file.display());
        checked += 1;
    }
    assert!(
        checked >= 10 && read > checked,
        "{read} run summaries read, {checked} of the current layout, under results/"
    );
}
