//! Everything of the studies crate that touches files: reading the specification files,
//! the base material and the runs' `summary.json`, and writing the tables, figures and
//! reports (atomically, through gbdem-output).
//!
//! * [`sweep`]: `sweep.csv`, `points.csv`, `fits.json` and the fit figures;
//! * [`figures`]: the figures (PNG, with their data as CSV);
//! * [`calibration`]: the evaluation cache, the calibrated material and the report;
//! * [`report`]: `report.md` and the self-contained `report.html`.

pub mod calibration;
pub mod figures;
pub mod report;
pub mod sweep;

use std::path::Path;

use gbdem_config::MaterialFile;

use crate::calibrate::CalSpec;
use crate::error::{Result, StudyError};
use crate::spec::{MaterialRef, SweepSpec};

/// Read a text file; a failure is an input error naming it.
pub fn read_text(path: &Path) -> Result<String> {
    gbdem_config::input::read_text(path)
        .map_err(|e| StudyError::input(path, "", format!("cannot read the file: {e}")))
}

/// Read and validate a sweep specification file.
pub fn read_sweep_spec(path: &Path) -> Result<SweepSpec> {
    SweepSpec::from_str(&read_text(path)?, path)
}

/// Read a calibration specification file.
pub fn read_cal_spec(path: &Path) -> Result<CalSpec> {
    CalSpec::from_str(&read_text(path)?, path)
}

/// Load the base material (a preset or a file) with overrides applied and validated.
pub fn load_material<S: AsRef<str>>(material: &MaterialRef, set: &[S]) -> Result<MaterialFile> {
    let file = match material {
        MaterialRef::Preset(name) => MaterialFile::preset(name)?.with_overrides(set)?,
        MaterialRef::File(path) => MaterialFile::load_with_overrides(path, set)?,
    };
    Ok(file)
}

/// The `summary.json` of a finished run folder.
pub fn read_summary(dir: &Path) -> Result<serde_json::Value> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| StudyError::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| StudyError::io(&path, format!("not JSON: {e}")))
}

/// Write text atomically.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    gbdem_output::atomic::write_atomic(path, text.as_bytes())?;
    Ok(())
}

/// Write pretty JSON atomically.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| StudyError::io(path, format!("cannot encode JSON: {e}")))?;
    write_text(path, &(text + "\n"))
}

/// A column name made safe for a file name (`sigma_ci_mpa.preferred` → `sigma_ci_mpa-preferred`).
pub fn file_stem(column: &str) -> String {
    column
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}
