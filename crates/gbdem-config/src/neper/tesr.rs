//! Reading Neper raster tessellations (`.tesr`, format 2.0–2.2) into voxel cells
//! ([`gbdem_specimen::grains::raster`]), for grain maps segmented from an image.
//!
//! Read from the file (format facts from Neper's own reader and writer, 2018–2024):
//!
//! * `**format`: the version (2.0 puts the data format on the same line, 2.1 and 2.2 in
//!   `**data`).
//! * `**general`: the dimension (3 is required), the voxel counts and the voxel size per
//!   axis, and the optional `*origin` (the grid's lower corner; 0 if absent). `*hasvoid` and
//!   any other `*subsection` are skipped.
//! * `**cell` (optional): the cell count (optional from Neper 4), `*id` and `*group`;
//!   `*seed`, `*ori`, `*crysym` and the others are skipped.
//! * `**data`: `ascii`, `binary8` (unsigned), `binary16`, `binary32` (signed,
//!   little-endian) or `binary16_big`, `binary32_big`; the values inline (binary: the raw
//!   bytes after the format word, its spaces and one line break, and followed by `***end`
//!   or a `**section`) or in the file of `*file NAME`, relative to the `.tesr`'s folder
//!   (binary: the whole file). x varies fastest, then y, then z. 0 is void.
//! * Reading stops after `**data`; `**oridata`, `**oridef` and `***end` are not needed.
//!   `**oridata`/`**oridef` in text before `**data` are skipped.
//!
//! With `*id`, a voxel value is a cell's position (1..=count) and `*id` gives its id.
//! Without it, the values are the cells' ids, as Neper reads them: if all are within the
//! cell count, cell k (id k) is the k-th of `*group`; otherwise (sparse ids, or no count)
//! the ids are numbered in increasing order and `*group` follows that order.
//!
//! Voxel (i, j, k), 1-based, spans `origin + (i − 1, j − 1, k − 1) ∘ size` to
//! `origin + (i, j, k) ∘ size`. Lengths are multiplied by `scale` (m per file unit) and
//! shifted by `offset` (m).

use gbdem_specimen::grains::imported::ImportedCells;
use gbdem_specimen::grains::raster::VoxelMap;
use glam::DVec3;

use super::TessError;

/// Most voxels read (4 bytes each in memory).
const MAX_VOXELS: usize = 1 << 30;

/// A cursor over the bytes of a `.tesr`, reading white-space separated words with their
/// 1-based line numbers.
struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    file: &'a str,
}

impl<'a> Cursor<'a> {
    fn new(bytes: &'a [u8], file: &'a str) -> Self {
        Self {
            bytes,
            pos: 0,
            line: 1,
            file,
        }
    }

    fn err(&self, line: usize, message: impl Into<String>) -> TessError {
        TessError {
            file: self.file.to_string(),
            line,
            message: message.into(),
        }
    }

    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
    }

    /// Whether the next word (after white space) is exactly `word`, judged on the raw bytes
    /// (binary voxel data may follow, which is not text), without consuming anything.
    fn next_is(&self, word: &[u8]) -> bool {
        // look ahead without moving: white space here may be the first voxel bytes
        let start = self.bytes[self.pos..]
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .map_or(self.bytes.len(), |k| self.pos + k);
        let rest = &self.bytes[start..];
        rest.starts_with(word) && rest.get(word.len()).is_none_or(|b| b.is_ascii_whitespace())
    }

    /// Move to the first byte of an inline binary block: past spaces and tabs and one line
    /// break (`\n` or `\r\n`), which is what Neper writes after the format word. Unlike
    /// Neper's reader, which skips every space, tab and newline, this keeps a first data
    /// byte of 9, 10 or 32.
    fn start_binary(&mut self) {
        while matches!(self.bytes.get(self.pos), Some(b' ' | b'\t')) {
            self.pos += 1;
        }
        if self.bytes[self.pos..].starts_with(b"\r\n") {
            self.pos += 2;
            self.line += 1;
        } else if self.bytes.get(self.pos) == Some(&b'\n') {
            self.pos += 1;
            self.line += 1;
        }
    }

    /// The line of the next word (the current line at the end).
    fn next_line(&mut self) -> Result<usize, TessError> {
        Ok(self.peek()?.map_or(self.line, |(l, _)| l))
    }

    /// The next word and its line, without consuming it.
    fn peek(&mut self) -> Result<Option<(usize, &'a str)>, TessError> {
        self.skip_space();
        let start = self.pos;
        let end = self.bytes[start..]
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .map_or(self.bytes.len(), |k| start + k);
        if start == end {
            return Ok(None);
        }
        let word = std::str::from_utf8(&self.bytes[start..end])
            .map_err(|_| self.err(self.line, "expected a word of text, found other bytes"))?;
        Ok(Some((self.line, word)))
    }

    /// The next word and its line.
    fn word(&mut self, what: &str) -> Result<(usize, &'a str), TessError> {
        match self.peek()? {
            Some(w) => {
                self.pos += w.1.len();
                Ok(w)
            }
            None => Err(self.err(
                self.line,
                format!("expected {what}, found the end of the file"),
            )),
        }
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T, TessError> {
        let (line, w) = self.word(what)?;
        w.parse()
            .map_err(|_| self.err(line, format!("expected {what}, found `{w}`")))
    }

    /// Whether the next word is a `*subsection` or a `**section` (or the end).
    fn at_star(&mut self) -> Result<bool, TessError> {
        Ok(self.peek()?.is_none_or(|(_, w)| w.starts_with('*')))
    }

    /// Skip words up to the next `*subsection` or `**section`.
    fn skip_values(&mut self) -> Result<(), TessError> {
        while !self.at_star()? {
            self.word("a value")?;
        }
        Ok(())
    }

    /// Whole numbers up to the next `*subsection`.
    fn list(&mut self, what: &str) -> Result<Vec<u32>, TessError> {
        let mut out = Vec::new();
        while !self.at_star()? {
            out.push(self.number(what)?);
        }
        Ok(out)
    }
}

/// How the voxel values are stored.
#[derive(Clone, Copy, Debug, PartialEq)]
enum DataFormat {
    Ascii,
    /// Bytes per value, signed, big-endian.
    Binary(usize, bool, bool),
}

fn data_format(c: &Cursor, line: usize, w: &str) -> Result<DataFormat, TessError> {
    Ok(match w {
        "ascii" => DataFormat::Ascii,
        "binary8" => DataFormat::Binary(1, false, false),
        "binary16" => DataFormat::Binary(2, true, false),
        "binary16_big" => DataFormat::Binary(2, true, true),
        "binary32" => DataFormat::Binary(4, true, false),
        "binary32_big" => DataFormat::Binary(4, true, true),
        other => {
            return Err(c.err(
                line,
                format!(
                    "expected a data format (ascii, binary8, binary16, binary16_big, binary32, binary32_big), found `{other}`"
                ),
            ));
        }
    })
}

/// `n` voxel values from `c` (at its position) in `format`; negative values are an error.
/// `whole_file`: `c` is a separate data file (`*file`), whose binary values start at its
/// first byte and fill it (trailing white space allowed); otherwise the values are inline
/// and must be followed by `***end` or a `**section`.
fn read_values(
    c: &mut Cursor,
    format: DataFormat,
    n: usize,
    whole_file: bool,
) -> Result<Vec<u32>, TessError> {
    let negative = |c: &Cursor, line: usize, v: i64| {
        c.err(
            line,
            format!("expected voxel values ≥ 0 (0 is void), found {v}"),
        )
    };
    match format {
        DataFormat::Ascii => {
            // at most one value per two bytes: a count from a damaged header allocates
            // no more than the file can hold
            let mut out = Vec::with_capacity(n.min(c.bytes.len() / 2 + 1));
            for _ in 0..n {
                let line = c.next_line()?;
                let v = c.number::<i64>("a voxel value (a whole number)")?;
                out.push(u32::try_from(v).map_err(|_| negative(c, line, v))?);
            }
            Ok(out)
        }
        DataFormat::Binary(size, signed, big) => {
            if !whole_file {
                c.start_binary();
            }
            let line = c.line;
            let need = n * size;
            let have = c.bytes.len() - c.pos;
            if have < need {
                return Err(c.err(
                    line,
                    format!(
                        "expected {n} voxel values of {size} byte(s) ({need} bytes), found {have} bytes"
                    ),
                ));
            }
            let raw = &c.bytes[c.pos..c.pos + need];
            c.pos += need;
            // the data must end where a section (or the file) begins: a wrong count or
            // format leaves a cut or missing marker
            c.skip_space();
            let rest = &c.bytes[c.pos..];
            let ends_well = rest.is_empty()
                || (!whole_file
                    && [&b"***end"[..], b"**oridata", b"**oridef"]
                        .iter()
                        .any(|m| rest.starts_with(m)));
            if !ends_well {
                return Err(c.err(
                    line,
                    format!(
                        "expected {n} voxel values of {size} byte(s) followed by {}, found other bytes after them (check the voxel counts and the data format)",
                        if whole_file { "the end of the file" } else { "`***end` or a `**section`" }
                    ),
                ));
            }
            raw.chunks_exact(size)
                .map(|b| {
                    let v = match (size, signed, big) {
                        (1, _, _) => b[0] as i64,
                        (2, _, false) => i16::from_le_bytes([b[0], b[1]]) as i64,
                        (2, _, true) => i16::from_be_bytes([b[0], b[1]]) as i64,
                        (_, _, false) => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as i64,
                        (_, _, true) => i32::from_be_bytes([b[0], b[1], b[2], b[3]]) as i64,
                    };
                    u32::try_from(v).map_err(|_| negative(c, line, v))
                })
                .collect()
        }
    }
}

/// Parse a Neper `.tesr` file's bytes. `file` names it in errors and in the cells'
/// `source`; `scale` is metres per file unit and `offset` (m) is added after scaling;
/// `sibling` reads the file of `**data *file NAME`.
pub fn parse_tesr(
    bytes: &[u8],
    file: &str,
    scale: f64,
    offset: DVec3,
    sibling: &dyn Fn(&str) -> Result<Vec<u8>, String>,
) -> Result<ImportedCells, TessError> {
    let mut c = Cursor::new(bytes, file);
    match c.peek()? {
        Some((_, "***tesr")) => {
            c.word("***tesr")?;
        }
        _ => {
            return Err(c.err(
                1,
                "expected a Neper raster tessellation starting with `***tesr`",
            ));
        }
    }
    let mut format_2_0: Option<DataFormat> = None;
    let mut general: Option<([usize; 3], DVec3, usize)> = None;
    let mut origin = DVec3::ZERO;
    let mut count: Option<(usize, usize)> = None;
    let mut ids: Option<(usize, Vec<u32>)> = None;
    let mut groups: Option<(usize, Vec<u32>)> = None;
    let values = loop {
        let (line, w) = c.word("a `**section` (`**data` holds the voxels)")?;
        match w {
            "**format" => {
                let (vl, v) = c.word("the format version")?;
                match v {
                    "2.0" => {
                        let (fl, f) = c.word("the data format of a 2.0 file")?;
                        format_2_0 = Some(data_format(&c, fl, f)?);
                    }
                    "2.1" | "2.2" => {}
                    other => {
                        return Err(c.err(
                            vl,
                            format!("expected format version 2.0, 2.1 or 2.2, found `{other}`"),
                        ));
                    }
                }
            }
            "**general" => {
                let dl = c.next_line()?;
                let dim: usize = c.number("the dimension")?;
                if dim != 3 {
                    return Err(c.err(
                        dl,
                        format!("expected a 3-D grain map, found dimension {dim}"),
                    ));
                }
                let nl = c.next_line()?;
                let mut dims = [0usize; 3];
                for d in &mut dims {
                    *d = c.number("a voxel count")?;
                }
                if dims.contains(&0) {
                    return Err(c.err(nl, format!("expected voxel counts ≥ 1, found {dims:?}")));
                }
                let sl = c.next_line()?;
                let mut size = [0.0f64; 3];
                for s in &mut size {
                    *s = c.number("a voxel size")?;
                }
                let size = DVec3::from_array(size);
                if !(size.is_finite() && size.min_element() > 0.0) {
                    return Err(c.err(
                        sl,
                        format!("expected voxel sizes > 0, found {:?}", size.to_array()),
                    ));
                }
                general = Some((dims, size, nl));
                while let Some((sl, s)) = c.peek()?.filter(|(_, w)| !w.starts_with("**")) {
                    c.word(s)?;
                    if s == "*origin" {
                        let mut o = [0.0f64; 3];
                        for v in &mut o {
                            *v = c.number("an origin coordinate")?;
                        }
                        origin = DVec3::from_array(o);
                        if !origin.is_finite() {
                            return Err(c.err(sl, "expected a finite origin"));
                        }
                    } else {
                        c.skip_values()?;
                    }
                }
            }
            "**cell" => {
                if !c.at_star()? {
                    let cl = c.next_line()?;
                    let n: usize = c.number("the cell count")?;
                    if n == 0 || n > MAX_VOXELS {
                        return Err(c.err(
                            cl,
                            format!("expected a cell count in 1..={MAX_VOXELS}, found {n}"),
                        ));
                    }
                    count = Some((cl, n));
                }
                while let Some((sl, s)) = c.peek()?.filter(|(_, w)| !w.starts_with("**")) {
                    c.word(s)?;
                    match s {
                        "*id" => ids = Some((sl, c.list("a cell id")?)),
                        "*group" => groups = Some((sl, c.list("a group number")?)),
                        _ => c.skip_values()?,
                    }
                }
            }
            "**oridata" | "**oridef" => {
                // orientations before the voxels: text only. 2.1 and later give a
                // descriptor (`**oridata` only) and a format word; 2.0 reuses the data format.
                let (fl, f) = match format_2_0 {
                    Some(DataFormat::Ascii) => (line, "ascii"),
                    Some(DataFormat::Binary(..)) => (line, "binary"),
                    None => {
                        if w == "**oridata" {
                            c.word("the orientation descriptor")?;
                        }
                        c.word("the data format")?
                    }
                };
                if f.starts_with("binary") {
                    return Err(c.err(
                        fl,
                        format!("expected `**data` before a binary `{w}` section"),
                    ));
                }
                c.skip_values()?;
                while c
                    .peek()?
                    .is_some_and(|(_, w)| w.starts_with('*') && !w.starts_with("**"))
                {
                    c.word("a subsection")?;
                    c.skip_values()?;
                }
            }
            "**data" => {
                let Some((dims, _, dims_line)) = general else {
                    return Err(c.err(line, "expected `**general` before `**data`"));
                };
                let format = match format_2_0 {
                    Some(f) => f,
                    None => {
                        let (fl, f) = c.word("the data format")?;
                        data_format(&c, fl, f)?
                    }
                };
                let n = dims[0]
                    .checked_mul(dims[1])
                    .and_then(|v| v.checked_mul(dims[2]))
                    .filter(|&n| n <= MAX_VOXELS)
                    .ok_or_else(|| {
                        c.err(
                            dims_line,
                            format!("expected at most {MAX_VOXELS} voxels, found {dims:?}"),
                        )
                    })?;
                if c.next_is(b"*file") {
                    c.word("*file")?;
                    let (nl, name) = c.word("the data file's name")?;
                    let data = sibling(name).map_err(|e| {
                        c.err(nl, format!("cannot read the data file `{name}`: {e}"))
                    })?;
                    let label = format!("{file} → {name}");
                    let mut d = Cursor::new(&data, &label);
                    break (line, read_values(&mut d, format, n, true)?);
                }
                break (line, read_values(&mut c, format, n, false)?);
            }
            other if other.starts_with("***") => {
                return Err(c.err(line, format!("expected `**data` before `{other}`")));
            }
            other => {
                return Err(c.err(
                    line,
                    format!(
                        "expected a `**section` (**format, **general, **cell, **data, **oridata, **oridef), found `{other}`"
                    ),
                ));
            }
        }
    };
    let (data_line, values) = values;
    let (dims, size, general_line) = general.expect("checked before **data");
    if let Some((cl, n)) = count
        && n > values.len()
    {
        return Err(c.err(
            cl,
            format!(
                "expected at most one cell per voxel ({} voxels), found a cell count of {n}",
                values.len()
            ),
        ));
    }
    let count = count.map(|(_, n)| n);
    let max = values.iter().copied().max().unwrap_or(0) as u64;
    // voxel value → cell position (1-based) and the ids of the positions
    let (positions, cell_ids): (Vec<u32>, Vec<u32>) = match (&ids, count) {
        (Some((il, list)), n) => {
            if n.is_some_and(|n| n != list.len()) {
                return Err(c.err(
                    *il,
                    format!(
                        "expected {} cell ids in `*id` (the cell count), found {}",
                        n.unwrap_or(0),
                        list.len()
                    ),
                ));
            }
            if max > list.len() as u64 {
                return Err(c.err(
                    data_line,
                    format!(
                        "a voxel names cell position {max}, but `*id` lists {} cells",
                        list.len()
                    ),
                ));
            }
            (values, list.clone())
        }
        // without `*id` the values are the cells' ids; all within the count: ids 1..=count
        (None, Some(n)) if max <= n as u64 => (values, (1..=n as u32).collect()),
        (None, _) => {
            // sparse ids: number them in increasing order
            let distinct: Vec<u32> = values
                .iter()
                .copied()
                .filter(|&v| v > 0)
                .collect::<std::collections::BTreeSet<u32>>()
                .into_iter()
                .collect();
            let position = |v: u32| match distinct.binary_search(&v) {
                Ok(k) => k as u32 + 1,
                Err(_) => 0,
            };
            let positions = values
                .iter()
                .map(|&v| if v > 0 { position(v) } else { 0 })
                .collect();
            (positions, distinct)
        }
    };
    if cell_ids.is_empty() || positions.iter().all(|&p| p == 0) {
        return Err(c.err(
            data_line,
            "expected at least one voxel of a cell, found only void",
        ));
    }
    let groups = match groups {
        None => None,
        Some((gl, g)) if g.len() != cell_ids.len() => {
            return Err(c.err(
                gl,
                format!(
                    "expected {} groups in `*group` (one per cell), found {}",
                    cell_ids.len(),
                    g.len()
                ),
            ));
        }
        Some((_, g)) => Some(g),
    };
    let map = VoxelMap {
        origin: origin * scale + offset,
        voxel: size * scale,
        dims,
        cells: positions,
    };
    ImportedCells::from_voxels(file.to_string(), map, cell_ids, groups)
        .map_err(|e| c.err(general_line, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn none(_: &str) -> Result<Vec<u8>, String> {
        Err("no such file".into())
    }

    /// A 2.2 `.tesr` header of a 3-D grid, then `**data FORMAT` and `data`.
    fn tesr(dims: [usize; 3], size: f64, cell: &str, format: &str, data: &[u8]) -> Vec<u8> {
        let mut t = format!(
            "***tesr\n **format\n   2.2\n **general\n   3\n   {} {} {}\n   {size} {size} {size}\n{cell} **data\n   {format}\n",
            dims[0], dims[1], dims[2]
        )
        .into_bytes();
        t.extend_from_slice(data);
        t.extend_from_slice(b"\n***end\n");
        t
    }

    #[test]
    fn an_ascii_grain_map_gives_voxel_cells() {
        // 2 × 2 × 2, lower layer cell 1, upper layer cell 2, ids 7 and 9 in groups 2 and 1
        let text = tesr(
            [2, 2, 2],
            0.5,
            " **cell\n   2\n  *id\n   7 9\n  *seed\n   1 0.1 0.1 0.1 0\n   2 0.4 0.4 0.9 0\n  *ori\n   euler-bunge:active\n   0 0 0\n   10 20 30\n  *group\n   2 1\n",
            "ascii",
            b"1 1 1 1 2 2 2 2",
        );
        let t = parse_tesr(&text, "m.tesr", 1e-3, DVec3::new(0.0, 0.0, 1.0), &none).unwrap();
        assert_eq!(t.cells.len(), 2);
        assert_eq!((t.cells[0].id, t.cells[1].id), (7, 9));
        assert_eq!((t.cells[0].group, t.cells[1].group), (Some(2), Some(1)));
        // voxels of 0.5 mm, shifted up by 1 m: cell 1 spans z 1 m + [0, 0.5] mm
        assert!((t.cells[0].min - DVec3::new(0.0, 0.0, 1.0)).length() < 1e-12);
        assert!((t.cells[0].max - DVec3::new(1e-3, 1e-3, 1.0005)).length() < 1e-12);
        assert!((t.cells[1].seed - DVec3::new(0.5e-3, 0.5e-3, 1.00075)).length() < 1e-12);
        assert!((t.cells[0].volume - 0.5e-9).abs() < 1e-20);
        let faces = t.shared_faces();
        assert_eq!(faces.len(), 1);
        assert!((faces[0].2 - DVec3::Z).length() < 1e-12);
    }

    #[test]
    fn binary_formats_and_the_origin_are_read() {
        // cells by x: 1, 2 (as sparse ids 5 and 300 without *id)
        let values = [5i64, 300, 5, 300];
        for (format, bytes) in [
            (
                "binary16",
                values
                    .iter()
                    .flat_map(|&v| (v as i16).to_le_bytes())
                    .collect::<Vec<u8>>(),
            ),
            (
                "binary16_big",
                values
                    .iter()
                    .flat_map(|&v| (v as i16).to_be_bytes())
                    .collect(),
            ),
            (
                "binary32",
                values
                    .iter()
                    .flat_map(|&v| (v as i32).to_le_bytes())
                    .collect(),
            ),
            (
                "binary32_big",
                values
                    .iter()
                    .flat_map(|&v| (v as i32).to_be_bytes())
                    .collect(),
            ),
        ] {
            let text = tesr([2, 2, 1], 1.0, "  *origin\n   -1 0 0\n", format, &bytes);
            let t = parse_tesr(&text, "b.tesr", 1e-3, DVec3::ZERO, &none)
                .unwrap_or_else(|e| panic!("{format}: {e}"));
            assert_eq!(t.cells.len(), 2, "{format}");
            assert_eq!((t.cells[0].id, t.cells[1].id), (5, 300), "{format}");
            assert!((t.cells[0].min - DVec3::new(-1e-3, 0.0, 0.0)).length() < 1e-12);
            assert!((t.cells[1].max - DVec3::new(1e-3, 2e-3, 1e-3)).length() < 1e-12);
        }
        // binary8 with a count and void voxels; a 2.0 file names the format in **format
        let mut text = b"***tesr\n **format\n   2.0 binary8\n **general\n   3\n   3 1 1\n   1 1 1\n **cell\n   3\n **data\n".to_vec();
        text.extend_from_slice(&[3, 0, 0]);
        let t = parse_tesr(&text, "c.tesr", 1.0, DVec3::ZERO, &none).unwrap();
        assert_eq!(t.cells.len(), 3);
        assert_eq!(t.cells[2].volume, 1.0);
        assert_eq!(t.cells[0].volume, 0.0);
        assert_eq!(t.voxels.as_ref().unwrap().cells, vec![3, 0, 0]);
    }

    #[test]
    fn binary_data_may_start_with_any_byte() {
        // bytes that are not text (200 = C8 00) or are white space (10 = \n, 32 = space,
        // 9 = tab) as the first voxel, inline and in a separate file
        for first in [200i16, 10, 32, 9] {
            let bytes: Vec<u8> = [first, 1].iter().flat_map(|v| v.to_le_bytes()).collect();
            let text = tesr([2, 1, 1], 1.0, "", "binary16", &bytes);
            let t = parse_tesr(&text, "f.tesr", 1.0, DVec3::ZERO, &none)
                .unwrap_or_else(|e| panic!("first voxel {first}: {e}"));
            let ids: Vec<u32> = t.cells.iter().map(|c| c.id).collect();
            let mut expect = vec![1, first as u32];
            expect.sort();
            assert_eq!(ids, expect, "first voxel {first}");
            let head = b"***tesr\n **format\n   2.2\n **general\n   3\n   2 1 1\n   1 1 1\n **data\n   binary16\n   *file m.raw\n***end\n";
            let sib = |_: &str| -> Result<Vec<u8>, String> { Ok(bytes.clone()) };
            let t = parse_tesr(head, "s.tesr", 1.0, DVec3::ZERO, &sib)
                .unwrap_or_else(|e| panic!("file, first voxel {first}: {e}"));
            assert_eq!(t.cells.iter().map(|c| c.id).collect::<Vec<_>>(), expect);
        }
    }

    #[test]
    fn data_in_a_separate_file_is_read_through_the_sibling_reader() {
        let text = b"***tesr\n **format\n   2.2\n **general\n   3\n   2 1 1\n   1 1 1\n **data\n   ascii\n   *file m.raw\n***end\n".to_vec();
        let sib = |name: &str| -> Result<Vec<u8>, String> {
            assert_eq!(name, "m.raw");
            Ok(b"1 2".to_vec())
        };
        let t = parse_tesr(&text, "s.tesr", 1.0, DVec3::ZERO, &sib).unwrap();
        assert_eq!(t.cells.len(), 2);
        let e = parse_tesr(&text, "s.tesr", 1.0, DVec3::ZERO, &none).unwrap_err();
        assert!(
            e.to_string().contains("cannot read the data file `m.raw`"),
            "{e}"
        );
    }

    #[test]
    fn malformed_grain_maps_are_rejected_with_line_and_reason() {
        let good = |data: &[u8]| tesr([2, 1, 1], 1.0, "", "ascii", data);
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (b"***tess\n".to_vec(), "line 1: expected a Neper raster tessellation"),
            (good(b"1"), "expected a voxel value"),
            (good(b"1 x"), "line 10: expected a voxel value (a whole number), found `x`"),
            (good(b"1 -2"), "expected voxel values ≥ 0"),
            (good(b"0 0"), "found only void"),
            (
                tesr([2, 1, 1], 1.0, "", "binary64", b""),
                "line 9: expected a data format",
            ),
            (
                tesr([2, 1, 1], 1.0, "", "binary16", &[1, 0]),
                "expected 2 voxel values of 2 byte(s) followed by `***end`",
            ),
            (
                {
                    let mut t = tesr([2, 1, 1], 1.0, "", "binary16", &[1, 0, 2, 0]);
                    t.truncate(t.len() - 10);
                    t
                },
                "expected 2 voxel values of 2 byte(s) (4 bytes), found 2 bytes",
            ),
            (
                tesr([2, 1, 1], 1.0, " **cell\n   2\n  *id\n   4\n", "ascii", b"1 2"),
                "line 10: expected 2 cell ids in `*id`",
            ),
            (
                tesr([2, 1, 1], 1.0, " **cell\n   2\n  *group\n   1 2 3\n", "ascii", b"1 2"),
                "line 10: expected 2 groups in `*group`",
            ),
            (
                tesr([2, 1, 1], 1.0, " **cell\n  *id\n   4\n", "ascii", b"1 2"),
                "names cell position 2, but `*id` lists 1 cells",
            ),
            (
                tesr([0, 1, 1], 1.0, "", "ascii", b""),
                "line 6: expected voxel counts ≥ 1, found [0, 1, 1]",
            ),
            (
                tesr([2, 1, 1], -1.0, "", "ascii", b"1 1"),
                "line 7: expected voxel sizes > 0",
            ),
            (
                tesr([2, 1, 1], 1.0, " **cell\n   3\n", "ascii", b"1 1"),
                "line 9: expected at most one cell per voxel (2 voxels), found a cell count of 3",
            ),
            (
                b"***tesr\n **format\n   2.2\n **general\n   2\n   2 2\n   1 1\n **data\n ascii\n 1 1 1 1\n".to_vec(),
                "line 5: expected a 3-D grain map, found dimension 2",
            ),
            (
                b"***tesr\n **format\n   3.0\n".to_vec(),
                "line 3: expected format version 2.0, 2.1 or 2.2, found `3.0`",
            ),
            (
                b"***tesr\n **format\n   2.2\n **data\n ascii\n 1\n".to_vec(),
                "line 4: expected `**general` before `**data`",
            ),
            (
                b"***tesr\n **format\n   2.2\n ***end\n".to_vec(),
                "line 4: expected `**data` before `***end`",
            ),
            (
                b"***tesr\n **format\n   2.2\n **voxels\n".to_vec(),
                "line 4: expected a `**section`",
            ),
        ];
        for (text, needle) in cases {
            let e = parse_tesr(&text, "bad.tesr", 1.0, DVec3::ZERO, &none)
                .expect_err(needle)
                .to_string();
            assert!(e.starts_with("bad.tesr: line"), "{e}");
            assert!(e.contains(needle), "{needle:?} not in {e:?}");
        }
    }

    #[test]
    fn damaged_files_give_errors_not_panics() {
        // 20,000 copies of an ascii and a binary16 file with random bytes replaced, inserted
        // or cut off; each must parse or fail with an error
        let ascii = tesr(
            [2, 2, 2],
            0.5,
            " **cell\n   2\n  *id\n   7 9\n  *group\n   2 1\n",
            "ascii",
            b"1 1 1 1 2 2 2 2",
        );
        let bytes: Vec<u8> = (0..8i16).flat_map(|v| (v % 3).to_le_bytes()).collect();
        let binary = tesr([2, 2, 2], 0.5, "", "binary16", &bytes);
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move |m: usize| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            ((state >> 33) as usize) % m.max(1)
        };
        let noise = b"0123456789 -.*\n\t\x00\xff";
        for k in 0..20_000 {
            let mut t = if k % 2 == 0 {
                ascii.clone()
            } else {
                binary.clone()
            };
            for _ in 0..1 + next(4) {
                let at = next(t.len());
                match next(3) {
                    0 => t[at] = noise[next(noise.len())],
                    1 => t.insert(at, noise[next(noise.len())]),
                    _ => t.truncate(at.max(1)),
                }
            }
            let _ = super::super::parse_tessellation(&t, "d.tesr", 1e-3, DVec3::ZERO, &none);
        }
    }

    #[test]
    fn text_orientation_sections_before_the_data_are_skipped() {
        let text = b"***tesr\n **format\n   2.2\n **general\n   3\n   2 1 1\n   1 1 1\n  *hasvoid 0\n **oridata\n   euler-bunge:active\n   ascii\n   0 0 0\n   1 2 3\n **data\n   ascii\n   1 2\n **oridef\n   binary\n\x01\x02\n***end\n";
        let t = parse_tesr(text, "o.tesr", 1.0, DVec3::ZERO, &none).unwrap();
        assert_eq!(t.cells.len(), 2);
        // binary orientations before the voxels cannot be skipped
        let text = b"***tesr\n **format\n   2.2\n **general\n   3\n   2 1 1\n   1 1 1\n **oridata\n   euler-bunge:active\n   binary\n\x01\x02\n **data\n   ascii\n   1 2\n***end\n";
        let e = parse_tesr(text, "o.tesr", 1.0, DVec3::ZERO, &none).unwrap_err();
        assert!(
            e.to_string()
                .contains("line 10: expected `**data` before a binary `**oridata` section"),
            "{e}"
        );
    }
}
