//! A small document model (headings, paragraphs, lists, tables, figures) rendered to Markdown
//! and to a self-contained HTML page with the figures embedded as base64 PNGs. No I/O: the
//! HTML renderer asks a closure for each figure's bytes.

use super::base64::encode;

/// One block of a report.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A heading of level 1–3.
    Heading(u8, String),
    /// A paragraph of plain text.
    Para(String),
    /// A bulleted list.
    List(Vec<String>),
    /// A table with a header row.
    Table {
        /// Column titles.
        header: Vec<String>,
        /// Rows of cells (as many as the header).
        rows: Vec<Vec<String>>,
    },
    /// A figure: a PNG file (relative to the report) and its caption.
    Figure {
        /// File name relative to the report's folder.
        file: String,
        /// Caption.
        caption: String,
    },
}

/// A report: a title and its blocks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Document {
    /// Title (the level-1 heading).
    pub title: String,
    /// The blocks, in order.
    pub blocks: Vec<Block>,
}

fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The document as Markdown (figures as image links to their files).
pub fn to_markdown(doc: &Document) -> String {
    let mut s = format!("# {}\n\n", doc.title);
    for b in &doc.blocks {
        match b {
            Block::Heading(level, text) => {
                let l = (*level).clamp(1, 6) as usize;
                s.push_str(&format!("{} {text}\n\n", "#".repeat(l)));
            }
            Block::Para(text) => s.push_str(&format!("{text}\n\n")),
            Block::List(items) => {
                for i in items {
                    s.push_str(&format!("- {i}\n"));
                }
                s.push('\n');
            }
            Block::Table { header, rows } => {
                let h: Vec<String> = header.iter().map(|c| md_cell(c)).collect();
                s.push_str(&format!("| {} |\n", h.join(" | ")));
                s.push_str(&format!("|{}\n", "---|".repeat(header.len())));
                for r in rows {
                    let r: Vec<String> = r.iter().map(|c| md_cell(c)).collect();
                    s.push_str(&format!("| {} |\n", r.join(" | ")));
                }
                s.push('\n');
            }
            Block::Figure { file, caption } => {
                s.push_str(&format!(
                    "![{}]({file})\n\n*{caption}*\n\n",
                    md_cell(caption)
                ));
            }
        }
    }
    s
}

/// HTML-escape text.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

const STYLE: &str = "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #bbb;padding:4px 8px;text-align:left}\
th{background:#eee}figure{margin:1.5em 0}img{max-width:100%;border:1px solid #ddd}\
figcaption{font-style:italic;color:#555}.missing{color:#a00}";

/// The document as one HTML page; `image(file)` gives a figure's PNG bytes (a figure without
/// them is shown as a note).
pub fn to_html(doc: &Document, image: &dyn Fn(&str) -> Option<Vec<u8>>) -> String {
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
        escape(&doc.title),
        escape(&doc.title)
    );
    for b in &doc.blocks {
        match b {
            Block::Heading(level, text) => {
                let l = (*level).clamp(1, 6);
                s.push_str(&format!("<h{l}>{}</h{l}>\n", escape(text)));
            }
            Block::Para(text) => s.push_str(&format!("<p>{}</p>\n", escape(text))),
            Block::List(items) => {
                s.push_str("<ul>\n");
                for i in items {
                    s.push_str(&format!("<li>{}</li>\n", escape(i)));
                }
                s.push_str("</ul>\n");
            }
            Block::Table { header, rows } => {
                s.push_str("<table>\n<tr>");
                for h in header {
                    s.push_str(&format!("<th>{}</th>", escape(h)));
                }
                s.push_str("</tr>\n");
                for r in rows {
                    s.push_str("<tr>");
                    for c in r {
                        s.push_str(&format!("<td>{}</td>", escape(c)));
                    }
                    s.push_str("</tr>\n");
                }
                s.push_str("</table>\n");
            }
            Block::Figure { file, caption } => match image(file) {
                Some(bytes) => s.push_str(&format!(
                    "<figure><img alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{}</figcaption></figure>\n",
                    escape(caption),
                    encode(&bytes),
                    escape(caption)
                )),
                None => s.push_str(&format!(
                    "<p class=\"missing\">(figure {} is missing) {}</p>\n",
                    escape(file),
                    escape(caption)
                )),
            },
        }
    }
    s.push_str("</body>\n</html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_and_html_render_every_block() {
        let doc = Document {
            title: "T".into(),
            blocks: vec![
                Block::Heading(2, "S".into()),
                Block::Para("a < b".into()),
                Block::List(vec!["x".into()]),
                Block::Table {
                    header: vec!["p".into(), "q".into()],
                    rows: vec![vec!["1".into(), "a|b".into()]],
                },
                Block::Figure {
                    file: "f.png".into(),
                    caption: "cap".into(),
                },
                Block::Figure {
                    file: "none.png".into(),
                    caption: "gone".into(),
                },
            ],
        };
        let md = to_markdown(&doc);
        assert!(md.starts_with("# T\n\n## S\n\na < b\n\n- x\n"));
        assert!(md.contains("| p | q |\n|---|---|\n| 1 | a\\|b |"));
        assert!(md.contains("![cap](f.png)"));
        let html = to_html(&doc, &|f| (f == "f.png").then(|| b"PNG".to_vec()));
        assert!(html.contains("<p>a &lt; b</p>"));
        assert!(html.contains("src=\"data:image/png;base64,UE5H\""));
        assert!(html.contains("(figure none.png is missing)"));
        assert!(!html.contains("f.png\""));
    }
}
