//! Reading Neper tessellation files into the imported grain cells of
//! [`gbdem_specimen::grains::imported`]: polyhedral `.tess` files ([`tess`]) and raster
//! `.tesr` grain maps ([`tesr`]). [`parse_tessellation`] tells them apart by their first
//! line (`***tess` or `***tesr`), whatever the file is called.
//!
//! Errors name the file, the line and what was expected.

use gbdem_specimen::grains::imported::ImportedCells;
use glam::DVec3;

pub mod tesr;
pub mod tess;

pub use tesr::parse_tesr;
pub use tess::parse_tess;

/// A tessellation file that cannot be read as a 3-D tessellation.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}: line {line}: {message}")]
pub struct TessError {
    /// The file as named.
    pub file: String,
    /// 1-based line number (0: the file as a whole).
    pub line: usize,
    /// What was expected.
    pub message: String,
}

/// Parse a Neper `.tess` or `.tesr` file's bytes (see [`parse_tess`], [`parse_tesr`]).
/// `sibling` reads a file named inside a `.tesr` (`**data *file NAME`, relative to its
/// folder).
pub fn parse_tessellation(
    bytes: &[u8],
    file: &str,
    scale: f64,
    offset: DVec3,
    sibling: &dyn Fn(&str) -> Result<Vec<u8>, String>,
) -> Result<ImportedCells, TessError> {
    let first = bytes
        .split(|&b| b == b'\n')
        .map(|l| l.trim_ascii())
        .find(|l| !l.is_empty())
        .unwrap_or_default();
    match first {
        b"***tesr" => parse_tesr(bytes, file, scale, offset, sibling),
        _ => {
            let text = std::str::from_utf8(bytes).map_err(|e| TessError {
                file: file.to_string(),
                line: 0,
                message: format!(
                    "expected a Neper tessellation (text starting with `***tess`, or a raster starting with `***tesr`), found bytes that are not UTF-8 text: {e}"
                ),
            })?;
            parse_tess(text, file, scale, offset)
        }
    }
}
