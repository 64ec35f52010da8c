//! `history.csv`: one row per output interval of a lab run.

use std::path::Path;

use gbdem_lab::HistoryRow;

use crate::report::MPA;
use gbdem_output::IoError;
use gbdem_output::table::write_text_rows;

/// Extra columns appended to every row (name, one value per row), e.g. AE counts.
pub type ExtraColumns<'a> = &'a [(&'a str, &'a [f64])];

/// Write `history.csv`: step, time_s, axial_strain, lateral_strain, volumetric_strain,
/// axial_stress_mpa, lateral_stress_mpa, the four crack classes, cracks per mineral
/// (`cracks_<mineral>`, intra-grain), `cracks_inter_grain`, `cracks_total`, then `extra`.
pub fn write_history(
    path: impl AsRef<Path>,
    rows: &[HistoryRow],
    minerals: &[String],
    extra: ExtraColumns,
) -> Result<(), IoError> {
    let mut header: Vec<String> = [
        "step",
        "time_s",
        "axial_strain",
        "lateral_strain",
        "volumetric_strain",
        "axial_stress_mpa",
        "lateral_stress_mpa",
        "cracks_intra_tensile",
        "cracks_intra_shear",
        "cracks_inter_tensile",
        "cracks_inter_shear",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for m in minerals {
        header.push(format!("cracks_{m}"));
    }
    header.push("cracks_inter_grain".into());
    header.push("cracks_total".into());
    for (name, _) in extra {
        header.push(name.to_string());
    }
    let mut out: Vec<Vec<String>> = Vec::with_capacity(rows.len());
    for (k, r) in rows.iter().enumerate() {
        let c = &r.cracks;
        let mut row = vec![
            r.step.to_string(),
            format!("{:e}", r.time),
            format!("{:e}", r.axial_strain),
            format!("{:e}", r.lateral_strain),
            format!("{:e}", r.volumetric_strain),
            format!("{:e}", r.axial_stress * MPA),
            format!("{:e}", r.lateral_stress * MPA),
            c.intra_tensile.to_string(),
            c.intra_shear.to_string(),
            c.inter_tensile.to_string(),
            c.inter_shear.to_string(),
        ];
        for m in 0..minerals.len() {
            row.push(c.per_mineral.get(m).copied().unwrap_or(0).to_string());
        }
        row.push(c.inter().to_string());
        row.push(c.total.to_string());
        for (_, values) in extra {
            row.push(values.get(k).map_or(String::new(), |v| format!("{v}")));
        }
        out.push(row);
    }
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    write_text_rows(path, &header_refs, &out)
}
