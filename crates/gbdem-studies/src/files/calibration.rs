//! The files of a calibration folder: the evaluation cache (`evaluations.json`), the
//! calibrated material (`calibrated.toml`), the Table-1-style report (`calibration.md`,
//! `calibration.html`, `calibration.csv`), `calibration.json` and the path
//! (`evaluations.csv`).

use std::path::Path;

use gbdem_config::MaterialFile;
use serde_json::json;

use crate::calibrate::{CalProblem, EvalCache, Outcome, ParamKind};
use crate::error::{Result, StudyError};
use crate::report::calibration::{calibration_document, target_rows};

use super::{report::write_report, write_json, write_text};

/// The cache file of a calibration folder.
pub const CACHE_FILE: &str = "evaluations.json";
/// The calibrated material file.
pub const MATERIAL_FILE: &str = "calibrated.toml";

/// The cache of `dir` (empty when there is none); one with another fingerprint is an input
/// error (a different calibration's folder).
pub fn read_cache(dir: &Path, fingerprint: &str) -> Result<EvalCache> {
    let path = dir.join(CACHE_FILE);
    if !path.exists() {
        return Ok(EvalCache::new(fingerprint));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| StudyError::io(&path, e))?;
    let cache = EvalCache::from_json(&text, &path.display().to_string())?;
    if cache.fingerprint != fingerprint {
        return Err(StudyError::input(
            &path,
            "fingerprint",
            "this folder holds a calibration with another material, specimen, seeds, confinements or parameter definitions; use a new --out (bounds, starts, targets, weights, budget and tolerances may change)",
        ));
    }
    Ok(cache)
}

/// Save the cache atomically.
pub fn write_cache(dir: &Path, cache: &EvalCache) -> Result<()> {
    write_text(&dir.join(CACHE_FILE), &cache.to_json())
}

fn num(x: f64) -> String {
    format!("{x:?}")
}

/// Write the calibrated material, the report and the tables.
pub fn write_outputs(
    dir: &Path,
    problem: &CalProblem,
    outcome: &Outcome,
    base: &MaterialFile,
) -> Result<()> {
    let best = outcome.best();
    let overrides = problem.overrides(&best.params);
    let calibrated = base.with_overrides(&overrides)?;
    let mut text = calibrated.to_toml_string()?;
    let header = format!(
        "# calibrated by `gbdem calibrate`: objective {:e} at {}\n",
        best.objective,
        problem
            .parameters
            .iter()
            .zip(&best.params)
            .map(|(p, x)| format!("{} = {x}", p.name))
            .collect::<Vec<_>>()
            .join(", ")
    );
    text.insert_str(0, &header);
    write_text(&dir.join(MATERIAL_FILE), &text)?;
    write_report(
        dir,
        "calibration",
        &calibration_document(problem, outcome, MATERIAL_FILE),
    )?;
    let rows: Vec<Vec<String>> = target_rows(problem, outcome)
        .into_iter()
        .zip(&problem.targets)
        .map(|((_, target, got, d), t)| {
            vec![
                t.property.key().to_string(),
                num(target),
                num(got),
                num(d),
                num(t.weight),
            ]
        })
        .collect();
    gbdem_output::table::write_text_rows(
        dir.join("calibration.csv"),
        &["property", "target", "achieved", "difference_pct", "weight"],
        &rows,
    )?;
    let mut header: Vec<String> = vec!["evaluation".into()];
    header.extend(problem.parameters.iter().map(|p| p.name.clone()));
    header.extend(problem.targets.iter().map(|t| t.property.key().to_string()));
    header.push("objective".into());
    header.push("cached".into());
    let rows: Vec<Vec<String>> = outcome
        .records
        .iter()
        .map(|r| {
            let mut row = vec![r.index.to_string()];
            row.extend(r.params.iter().map(|x| num(*x)));
            row.extend(
                problem
                    .targets
                    .iter()
                    .map(|t| num(r.measured.get(t.property))),
            );
            row.push(num(r.objective));
            row.push(r.cached.to_string());
            row
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    gbdem_output::table::write_text_rows(dir.join("evaluations.csv"), &h, &rows)?;
    let params: Vec<serde_json::Value> = problem
        .parameters
        .iter()
        .zip(&best.params)
        .map(|(p, x)| {
            json!({
                "name": p.name,
                "value": x,
                "min": p.min,
                "max": p.max,
                "start": p.start,
                "space": format!("{:?}", p.space).to_lowercase(),
                "keys": match &p.kind {
                    ParamKind::Key(k) => vec![k.clone()],
                    ParamKind::Scale(keys) => keys.iter().map(|(k, _)| k.clone()).collect(),
                },
                "kind": match &p.kind { ParamKind::Key(_) => "key", ParamKind::Scale(_) => "scale" },
            })
        })
        .collect();
    let targets: Vec<serde_json::Value> = target_rows(problem, outcome)
        .into_iter()
        .zip(&problem.targets)
        .map(|((_, target, got, d), t)| {
            json!({
                "property": t.property.key(),
                "target": target,
                "achieved": if got.is_finite() { json!(got) } else { serde_json::Value::Null },
                "difference_pct": if d.is_finite() { json!(d) } else { serde_json::Value::Null },
                "weight": t.weight,
            })
        })
        .collect();
    write_json(
        &dir.join("calibration.json"),
        &json!({
            "parameters": params,
            "targets": targets,
            "objective": best.objective,
            "best_evaluation": best.index,
            "evaluations": outcome.records.len(),
            "cached_evaluations": outcome.records.iter().filter(|r| r.cached).count(),
            "stop": outcome.stop.text(),
            "overrides": overrides,
            "seeds": problem.seeds,
            "quick": problem.quick,
        }),
    )?;
    Ok(())
}
