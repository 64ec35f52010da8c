//! The calibration report: the targets beside what the best evaluation achieved (Table-1
//! style: target, achieved, difference %), the calibrated parameters, and the path of the
//! optimizer.

use super::doc::{Block, Document};
use super::{diff_pct, fixed, pct, sig};
use crate::calibrate::{CalProblem, Outcome, ParamKind};

/// Rows of the target table: (property label, target, achieved, difference %).
pub fn target_rows(problem: &CalProblem, outcome: &Outcome) -> Vec<(String, f64, f64, f64)> {
    let best = outcome.best();
    problem
        .targets
        .iter()
        .map(|t| {
            let got = best.measured.get(t.property);
            (
                t.property.label().to_string(),
                t.value,
                got,
                diff_pct(got, t.value),
            )
        })
        .collect()
}

/// The report document; `material_file` is the name of the written calibrated material.
pub fn calibration_document(
    problem: &CalProblem,
    outcome: &Outcome,
    material_file: &str,
) -> Document {
    let best = outcome.best();
    let mut b = Vec::new();
    let cached = outcome.records.iter().filter(|r| r.cached).count();
    b.push(Block::Para(format!(
        "{} evaluations ({} replayed from the cache), {} seed(s) each ({}); stopped because {}. Best: evaluation {} with objective {} (Σ w·(relative error)²). The calibrated material is {material_file}.",
        outcome.records.len(),
        cached,
        problem.seeds.len(),
        problem
            .seeds
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        outcome.stop.text(),
        best.index,
        sig(best.objective, 4)
    )));
    b.push(Block::Heading(2, "Targets".into()));
    let rows = target_rows(problem, outcome)
        .into_iter()
        .zip(&problem.targets)
        .map(|((label, target, got, d), t)| {
            let dec = t.property.decimals() + 1;
            vec![
                label,
                fixed(target, dec),
                fixed(got, dec),
                pct(d),
                sig(t.weight, 3),
            ]
        })
        .collect();
    b.push(Block::Table {
        header: ["property", "target", "achieved", "difference", "weight"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        rows,
    });
    b.push(Block::Heading(2, "Parameters".into()));
    let rows = problem
        .parameters
        .iter()
        .zip(&best.params)
        .map(|(p, &x)| {
            let what = match &p.kind {
                ParamKind::Key(k) => format!("value of {k}"),
                ParamKind::Scale(keys) => format!(
                    "factor on {}",
                    keys.iter()
                        .map(|(k, _)| k.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            };
            vec![
                p.name.clone(),
                what,
                sig(p.start, 6),
                sig(x, 6),
                format!("[{}, {}]", sig(p.min, 6), sig(p.max, 6)),
                format!("{:?}", p.space).to_lowercase(),
            ]
        })
        .collect();
    b.push(Block::Table {
        header: [
            "parameter",
            "changes",
            "start",
            "calibrated",
            "bounds",
            "space",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows,
    });
    b.push(Block::Heading(2, "Evaluations".into()));
    let mut header: Vec<String> = vec!["#".into()];
    header.extend(problem.parameters.iter().map(|p| p.name.clone()));
    header.extend(
        problem
            .targets
            .iter()
            .map(|t| t.property.label().to_string()),
    );
    header.push("objective".into());
    header.push("cached".into());
    let rows = outcome
        .records
        .iter()
        .map(|r| {
            let mut row = vec![r.index.to_string()];
            row.extend(r.params.iter().map(|x| sig(*x, 6)));
            row.extend(
                problem
                    .targets
                    .iter()
                    .map(|t| fixed(r.measured.get(t.property), t.property.decimals() + 1)),
            );
            row.push(sig(r.objective, 4));
            row.push(if r.cached { "yes" } else { "no" }.into());
            row
        })
        .collect();
    b.push(Block::Table { header, rows });
    Document {
        title: "gbdem calibration".into(),
        blocks: b,
    }
}
