//! The outputs of a sweep: `sweep.csv` (one row per case), `points.csv` (mean and standard
//! deviation per point), `fits.json` and one figure per fitted column (`fit_<column>.png`).

use std::path::Path;

use serde_json::json;

use crate::aggregate::PointStats;
use crate::cases::{Case, Point, value_label};
use crate::error::Result;
use crate::fits::ColumnFit;
use crate::flatten::Table;
use crate::spec::SweepSpec;

use super::{figures, file_stem, write_json};

fn num(x: f64) -> String {
    format!("{x:?}")
}

/// Write `sweep.csv`: case id, point, seed, the swept values, then every summary column.
pub fn write_sweep_csv(
    path: &Path,
    spec: &SweepSpec,
    points: &[Point],
    cases: &[Case],
    table: &Table,
) -> Result<()> {
    let mut header: Vec<String> = vec!["case".into(), "point".into(), "seed".into()];
    header.extend(spec.parameters.iter().map(|p| p.key.clone()));
    header.extend(table.columns.iter().cloned());
    let rows: Vec<Vec<String>> = cases
        .iter()
        .zip(&table.rows)
        .map(|(c, r)| {
            let mut row = vec![c.id.clone(), c.point.to_string(), c.seed.to_string()];
            row.extend(
                points[c.point]
                    .settings
                    .iter()
                    .map(|s| value_label(&s.value)),
            );
            row.extend(r.iter().map(|v| num(*v)));
            row
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    gbdem_output::table::write_text_rows(path, &h, &rows)?;
    Ok(())
}

/// Write `points.csv`: point, the swept values, the number of cases, then `<column>_mean` and
/// `<column>_std` for every column.
pub fn write_points_csv(
    path: &Path,
    spec: &SweepSpec,
    points: &[Point],
    stats: &[PointStats],
    table: &Table,
) -> Result<()> {
    let mut header: Vec<String> = vec!["point".into()];
    header.extend(spec.parameters.iter().map(|p| p.key.clone()));
    header.push("cases".into());
    for c in &table.columns {
        header.push(format!("{c}_mean"));
        header.push(format!("{c}_std"));
    }
    let rows: Vec<Vec<String>> = points
        .iter()
        .zip(stats)
        .map(|(p, s)| {
            let mut row = vec![p.index.to_string()];
            row.extend(p.settings.iter().map(|s| value_label(&s.value)));
            row.push(s.cases.to_string());
            for st in &s.stats {
                row.push(num(st.mean));
                row.push(num(st.std));
            }
            row
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    gbdem_output::table::write_text_rows(path, &h, &rows)?;
    Ok(())
}

/// Write `fits.json` and the fit figures; returns the figure files (relative to `out`).
pub fn write_fits(out: &Path, spec: &SweepSpec, fits: &[ColumnFit]) -> Result<Vec<String>> {
    let against = &spec.parameters[spec.fit.against];
    write_json(
        &out.join("fits.json"),
        &json!({
            "sweep": spec.name,
            "against": against.key,
            "label": against.label,
            "degree": spec.fit.degree,
            "method": "least-squares polynomial through the per-point means over seeds",
            "fits": fits.iter().map(ColumnFit::to_json).collect::<Vec<_>>(),
        }),
    )?;
    let mut files = Vec::new();
    for column in &spec.fit.columns {
        let group: Vec<&ColumnFit> = fits.iter().filter(|f| &f.column == column).collect();
        if group.iter().all(|f| f.x.is_empty()) {
            continue;
        }
        let name = format!("fit_{}.png", file_stem(column));
        figures::fit_figure(
            &out.join(&name),
            &group,
            &against.label,
            &format!(
                "{}: {column} against {} (mean ± std over seeds)",
                spec.name, against.label
            ),
        )?;
        files.push(name);
    }
    Ok(files)
}
