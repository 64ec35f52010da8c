//! Writing a report document as `<name>.md` and a self-contained `<name>.html` whose figures
//! (PNG files relative to the report's folder) are embedded as base64.

use std::path::Path;

use crate::error::Result;
use crate::report::{Document, to_html, to_markdown};

use super::write_text;

/// Write `dir/<name>.md` and `dir/<name>.html`.
pub fn write_report(dir: &Path, name: &str, doc: &Document) -> Result<()> {
    write_text(&dir.join(format!("{name}.md")), &to_markdown(doc))?;
    let html = to_html(doc, &|file| std::fs::read(dir.join(file)).ok());
    write_text(&dir.join(format!("{name}.html")), &html)
}
