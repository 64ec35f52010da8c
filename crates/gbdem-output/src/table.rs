//! CSV tables: atomic writing of a header plus rows, and reading of a two-column numeric CSV
//! (e.g. a lab stress–strain curve to overlay on a simulated one).
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{:?}`: `0.1`, `1e-7`,
//! `NaN`, `inf`), which pandas, numpy and spreadsheet programs read back exactly. Values are
//! written in whatever unit the caller chose; put the unit in the column name
//! (`stress_MPa`, `axial_strain_permille`).

use std::io::Write;
use std::path::Path;

use crate::IoError;
use crate::atomic::write_atomic_with;

/// Writes a CSV file atomically with `header` as its first line and one line per row of
/// numbers. Every row must have as many values as the header has names.
pub fn write_rows<R: AsRef<[f64]>>(
    path: impl AsRef<Path>,
    header: &[&str],
    rows: &[R],
) -> Result<(), IoError> {
    let path = path.as_ref();
    for (i, r) in rows.iter().enumerate() {
        check_width(path, header.len(), r.as_ref().len(), i)?;
    }
    write_csv(
        path,
        header,
        rows.iter().map(|r| r.as_ref().iter().map(fmt_f64)),
    )
}

/// Writes a CSV file atomically from named columns of equal length (a column-oriented
/// [`write_rows`]): `columns` is a list of (column name, values).
pub fn write_columns(path: impl AsRef<Path>, columns: &[(&str, &[f64])]) -> Result<(), IoError> {
    let path = path.as_ref();
    let n = columns.first().map_or(0, |(_, c)| c.len());
    for (name, c) in columns {
        if c.len() != n {
            return Err(IoError::invalid(
                path,
                format!(
                    "column \"{name}\" has {} values but column \"{}\" has {n}",
                    c.len(),
                    columns[0].0
                ),
            ));
        }
    }
    let header: Vec<&str> = columns.iter().map(|(name, _)| *name).collect();
    let rows = (0..n).map(|i| columns.iter().map(move |(_, c)| fmt_f64(&c[i])));
    write_csv(path, &header, rows)
}

/// Writes a CSV file atomically from rows of text cells (for mixed data: format numbers with
/// `format!("{x:?}")` to keep full precision). Cells are quoted as CSV requires.
pub fn write_text_rows<R, S>(
    path: impl AsRef<Path>,
    header: &[&str],
    rows: &[R],
) -> Result<(), IoError>
where
    R: AsRef<[S]>,
    S: AsRef<str>,
{
    let path = path.as_ref();
    for (i, r) in rows.iter().enumerate() {
        check_width(path, header.len(), r.as_ref().len(), i)?;
    }
    write_csv(
        path,
        header,
        rows.iter()
            .map(|r| r.as_ref().iter().map(|s| s.as_ref().to_string())),
    )
}

fn check_width(path: &Path, want: usize, got: usize, row: usize) -> Result<(), IoError> {
    if want == got {
        Ok(())
    } else {
        Err(IoError::invalid(
            path,
            format!("row {row} has {got} values but the header has {want} columns"),
        ))
    }
}

fn fmt_f64(v: &f64) -> String {
    format!("{v:?}")
}

fn write_csv<I, C>(path: &Path, header: &[&str], rows: I) -> Result<(), IoError>
where
    I: Iterator<Item = C>,
    C: Iterator<Item = String>,
{
    write_atomic_with(path, |w: &mut dyn Write| {
        let mut csv = csv::WriterBuilder::new().flexible(false).from_writer(w);
        csv.write_record(header)?;
        for row in rows {
            csv.write_record(row)?;
        }
        csv.flush()?;
        Ok(())
    })
}

/// A two-column numeric table as read by [`read_xy`].
#[derive(Debug, Clone, PartialEq)]
pub struct XyTable {
    /// The two column names from the header line, e.g. `["strain", "stress"]`.
    pub header: [String; 2],
    /// First-column values, in the file's unit.
    pub x: Vec<f64>,
    /// Second-column values, in the file's unit.
    pub y: Vec<f64>,
}

/// Reads a two-column numeric CSV: a header line, then one `x,y` pair of finite numbers per
/// line (e.g. `strain,stress` of a lab curve; the caller knows and converts the units).
///
/// Surrounding spaces are ignored, as are blank lines and lines starting with `#`. Errors name
/// the file and the 1-based line: [`IoError::Parse`] for a line without exactly two fields or
/// with a value that is not a finite number, [`IoError::Read`] if the file cannot be opened.
pub fn read_xy(path: impl AsRef<Path>) -> Result<XyTable, IoError> {
    let path = path.as_ref();
    let file = std::fs::File::open(path).map_err(|error| IoError::Read {
        path: path.to_path_buf(),
        error,
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(std::io::BufReader::new(file));

    let perr = |line: u64, message: String| IoError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let csv_err = |e: csv::Error| match e.position() {
        Some(pos) => perr(pos.line(), e.to_string()),
        None => match e.into_kind() {
            csv::ErrorKind::Io(error) => IoError::Read {
                path: path.to_path_buf(),
                error,
            },
            kind => perr(0, format!("{kind:?}")),
        },
    };

    let mut header: Option<[String; 2]> = None;
    let (mut x, mut y) = (Vec::new(), Vec::new());
    let mut record = csv::StringRecord::new();
    while reader.read_record(&mut record).map_err(csv_err)? {
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != 2 {
            let hint = if record.len() == 1 && (record[0].contains(';') || record[0].contains('\t'))
            {
                " (the file seems to use ';' or tabs; use commas)"
            } else {
                ""
            };
            return Err(perr(
                line,
                format!(
                    "expected 2 comma-separated columns, found {}{hint}",
                    record.len()
                ),
            ));
        }
        if header.is_none() {
            header = Some([record[0].to_string(), record[1].to_string()]);
            continue;
        }
        let value = |col: usize| {
            let text = &record[col];
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(perr(
                    line,
                    format!("column {} is \"{text}\", not a finite number", col + 1),
                )),
            }
        };
        let (vx, vy) = (value(0)?, value(1)?);
        x.push(vx);
        y.push(vy);
    }
    let header = header.ok_or_else(|| perr(1, "the file is empty (no header line)".into()))?;
    Ok(XyTable { header, x, y })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::TempDir;

    #[test]
    fn rows_and_columns_round_trip() {
        let dir = TempDir::new();
        let p = dir.path().join("ss.csv");
        let strain = [0.0, 0.1, 1e-7, -2.5];
        let stress = [0.0, 1.0 / 3.0, 150.25, f64::NAN];
        write_columns(&p, &[("strain_permille", &strain), ("stress_MPa", &stress)]).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let lines: Vec<_> = text.lines().collect();
        assert_eq!(lines[0], "strain_permille,stress_MPa");
        assert_eq!(lines[2], "0.1,0.3333333333333333");
        assert_eq!(lines[3], "1e-7,150.25");
        assert_eq!(lines[4], "-2.5,NaN");

        let rows = vec![vec![1.0, 2.0], vec![3.0, 4.5]];
        write_rows(&p, &["a", "b"], &rows).unwrap();
        let t = read_xy(&p).unwrap();
        assert_eq!(t.header, ["a".to_string(), "b".to_string()]);
        assert_eq!((t.x, t.y), (vec![1.0, 3.0], vec![2.0, 4.5]));
    }

    #[test]
    fn text_rows_are_quoted() {
        let dir = TempDir::new();
        let p = dir.path().join("t.csv");
        let rows = [["granite, fine", "1.5"], ["say \"hi\"", "2"]];
        write_text_rows(&p, &["name", "value"], &rows).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(
            text,
            "name,value\n\"granite, fine\",1.5\n\"say \"\"hi\"\"\",2\n"
        );
    }

    #[test]
    fn width_errors() {
        let dir = TempDir::new();
        let p = dir.path().join("w.csv");
        let e = write_rows(&p, &["a", "b"], &[vec![1.0]]).unwrap_err();
        assert!(e.to_string().contains("w.csv") && e.to_string().contains("row 0"));
        let e = write_columns(&p, &[("a", &[1.0][..]), ("b", &[][..])]).unwrap_err();
        assert!(e.to_string().contains("\"b\" has 0 values"), "{e}");
        assert!(!p.exists());
        write_columns(&p, &[]).unwrap();
    }

    #[test]
    fn read_lab_curve_with_comments_and_spaces() {
        let dir = TempDir::new();
        let p = dir.path().join("lab.csv");
        std::fs::write(
            &p,
            "# Lac du Bonnet, sample 3\nstrain , stress\n0, 0\n\n 0.001 ,12.5\n2e-3,30\n",
        )
        .unwrap();
        let t = read_xy(&p).unwrap();
        assert_eq!(t.header, ["strain".to_string(), "stress".to_string()]);
        assert_eq!(t.x, [0.0, 0.001, 2e-3]);
        assert_eq!(t.y, [0.0, 12.5, 30.0]);
    }

    #[test]
    fn read_errors_name_file_and_line() {
        let dir = TempDir::new();
        let p = dir.path().join("bad.csv");
        let check = |content: &str, line: u64, needle: &str| {
            std::fs::write(&p, content).unwrap();
            let e = read_xy(&p).unwrap_err();
            match &e {
                IoError::Parse { line: l, .. } => assert_eq!(*l, line, "{e}"),
                other => panic!("unexpected {other}"),
            }
            let msg = e.to_string();
            assert!(msg.contains("bad.csv") && msg.contains(needle), "{msg}");
        };
        check(
            "strain,stress\n0,0\n0.1,abc\n",
            3,
            "\"abc\", not a finite number",
        );
        check("strain,stress\n0,0\n0.1,2,3\n", 3, "found 3");
        check("strain;stress\n0;0\n", 1, "';' or tabs");
        check("strain,stress\n0,inf\n", 2, "not a finite");
        check("", 1, "empty");
        let e = read_xy(dir.path().join("missing.csv")).unwrap_err();
        assert!(matches!(e, IoError::Read { .. }));
        assert!(e.to_string().contains("missing.csv"));
    }
}
