//! Reading Neper polyhedral tessellation files (`.tess`, format 3.3–3.6) into the convex
//! cells of [`gbdem_specimen::grains::imported`].
//!
//! Read from the file: the cell count, the optional `*id`, `*seed` and `*group` lists of
//! `**cell`, the `**vertex` coordinates, each `**face`'s vertex list and plane equation
//! (`d a b c` for a·x + b·y + c·z = d), and each `**polyhedron`'s face list (the sign of a
//! face id is not needed: planes are oriented from the cell's own vertices). Everything
//! else (orientations, edges, the domain) is skipped. Coordinates are multiplied by
//! `scale` (m per file unit) and shifted by `offset` (m).
//!
//! Errors name the file, the line and what was expected.

use std::collections::BTreeMap;

use gbdem_specimen::grains::imported::{FacePolygon, ImportedCell, ImportedCells};
use glam::DVec3;

use super::TessError;

/// The lines of one `**section`, with their 1-based line numbers.
struct Section<'a> {
    line: usize,
    lines: Vec<(usize, &'a str)>,
}

struct Parser<'a> {
    file: &'a str,
}

impl Parser<'_> {
    fn err(&self, line: usize, message: impl Into<String>) -> TessError {
        TessError {
            file: self.file.to_string(),
            line,
            message: message.into(),
        }
    }

    fn number<T: std::str::FromStr>(
        &self,
        line: usize,
        token: &str,
        what: &str,
    ) -> Result<T, TessError> {
        token
            .parse()
            .map_err(|_| self.err(line, format!("expected {what}, found `{token}`")))
    }

    /// One number per cell from the tokens of `lines` (a `*id` or `*group` list); `line` is
    /// the cell count's line, for a wrong count.
    fn per_cell(
        &self,
        lines: &[(usize, &str)],
        n_cells: usize,
        line: usize,
        list: &str,
        what: &str,
    ) -> Result<Vec<u32>, TessError> {
        let t = Self::tokens(lines);
        if t.len() != n_cells {
            return Err(self.err(
                line,
                format!("expected {n_cells} {list}, found {}", t.len()),
            ));
        }
        t.iter().map(|&(n, t)| self.number(n, t, what)).collect()
    }

    /// The point of three coordinate tokens.
    fn point(&self, line: usize, t: &[&str]) -> Result<DVec3, TessError> {
        Ok(DVec3::new(
            self.number(line, t[0], "a coordinate")?,
            self.number(line, t[1], "a coordinate")?,
            self.number(line, t[2], "a coordinate")?,
        ))
    }

    /// Tokens of `lines` with their line numbers.
    fn tokens<'b>(lines: &[(usize, &'b str)]) -> Vec<(usize, &'b str)> {
        lines
            .iter()
            .flat_map(|&(n, l)| l.split_whitespace().map(move |t| (n, t)))
            .collect()
    }
}

/// Parse a Neper `.tess` text. `file` names it in errors and in the cells' `source`;
/// `scale` is metres per file unit and `offset` (m) is added after scaling.
pub fn parse_tess(
    text: &str,
    file: &str,
    scale: f64,
    offset: DVec3,
) -> Result<ImportedCells, TessError> {
    let p = Parser { file };
    let mut sections: BTreeMap<&str, Section> = BTreeMap::new();
    let mut current: Option<&str> = None;
    let mut saw_tess = false;
    for (k, raw) in text.lines().enumerate() {
        let n = k + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        if l.starts_with("***") {
            saw_tess |= l == "***tess";
            current = None;
        } else if let Some(name) = l.strip_prefix("**") {
            let name = name.trim();
            current = Some(name);
            sections.insert(
                name,
                Section {
                    line: n,
                    lines: Vec::new(),
                },
            );
        } else if let Some(s) = current.and_then(|name| sections.get_mut(name)) {
            s.lines.push((n, l));
        }
    }
    if !saw_tess {
        return Err(p.err(1, "expected a Neper tessellation starting with `***tess`"));
    }
    let section = |name: &str| {
        sections
            .get(name)
            .ok_or_else(|| p.err(0, format!("expected a `**{name}` section")))
    };

    // **general: dimension
    let general = section("general")?;
    let (gl, dim) = Parser::tokens(&general.lines)
        .first()
        .copied()
        .ok_or_else(|| p.err(general.line, "expected the dimension after `**general`"))?;
    if dim != "3" {
        return Err(p.err(
            gl,
            format!("expected a 3-D tessellation, found dimension {dim}"),
        ));
    }

    // **cell: count, then *subsections
    let cell = section("cell")?;
    let (cl, count) = cell
        .lines
        .first()
        .copied()
        .ok_or_else(|| p.err(cell.line, "expected the cell count after `**cell`"))?;
    let n_cells: usize = p.number(cl, count.trim(), "the cell count")?;
    if n_cells == 0 || n_cells > text.lines().count() {
        return Err(p.err(
            cl,
            format!(
                "expected a cell count of at least 1 with one polyhedron line each, found {n_cells}"
            ),
        ));
    }
    let mut sub: BTreeMap<&str, Vec<(usize, &str)>> = BTreeMap::new();
    let mut name: Option<&str> = None;
    for &(n, l) in &cell.lines[1..] {
        if let Some(s) = l.strip_prefix('*') {
            // `*seed (id x y z weight )` in some versions: the name is the first word
            let s = s.split_whitespace().next().unwrap_or("");
            name = Some(s);
            sub.insert(s, Vec::new());
        } else if let Some(s) = name {
            sub.entry(s).or_default().push((n, l));
        }
    }
    let ids: Vec<u32> = match sub.get("id") {
        Some(lines) => p.per_cell(lines, n_cells, cl, "cell ids in `*id`", "a cell id")?,
        None => (1..=n_cells as u32).collect(),
    };
    let mut seeds = vec![None; n_cells];
    if let Some(lines) = sub.get("seed") {
        for &(n, l) in lines {
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() < 4 {
                return Err(p.err(n, "expected `id x y z weight` in `*seed`"));
            }
            let k: usize = p.number(n, t[0], "a seed id")?;
            let x = p.point(n, &t[1..4])?;
            if !x.is_finite() {
                return Err(p.err(n, "expected finite seed coordinates"));
            }
            if k == 0 || k > n_cells {
                return Err(p.err(n, format!("expected a seed id in 1..={n_cells}, found {k}")));
            }
            seeds[k - 1] = Some(x * scale + offset);
        }
    }
    let groups: Option<Vec<u32>> = sub
        .get("group")
        .map(|lines| p.per_cell(lines, n_cells, cl, "groups in `*group`", "a group number"))
        .transpose()?;

    // **vertex: count, then `id x y z state`
    let vertex = section("vertex")?;
    let mut vertices: BTreeMap<u32, DVec3> = BTreeMap::new();
    for &(n, l) in vertex.lines.iter().skip(1) {
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() < 4 {
            return Err(p.err(n, "expected `id x y z state` in `**vertex`"));
        }
        let x = p.point(n, &t[1..4])?;
        if !x.is_finite() {
            return Err(p.err(n, "expected finite vertex coordinates"));
        }
        vertices.insert(p.number(n, t[0], "a vertex id")?, x * scale + offset);
    }

    // **face: count, then 4 lines per face
    let face = section("face")?;
    let lines = &face.lines;
    let (fl, fcount) = lines
        .first()
        .copied()
        .ok_or_else(|| p.err(face.line, "expected the face count after `**face`"))?;
    let n_faces: usize = p.number(fl, fcount.trim(), "the face count")?;
    if (lines.len() - 1) / 4 < n_faces {
        return Err(p.err(
            fl,
            format!(
                "expected 4 lines for each of {n_faces} faces, found {} lines",
                lines.len() - 1
            ),
        ));
    }
    let mut faces: BTreeMap<u32, FacePolygon> = BTreeMap::new();
    for k in 0..n_faces {
        let (n, head) = lines[1 + 4 * k];
        let t: Vec<&str> = head.split_whitespace().collect();
        if t.len() < 2 {
            return Err(p.err(n, "expected `id vertex_count vertex_ids…` for a face"));
        }
        let id: u32 = p.number(n, t[0], "a face id")?;
        let nv: usize = p.number(n, t[1], "a vertex count")?;
        if t.len() - 2 < nv {
            return Err(p.err(n, format!("expected {nv} vertex ids for face {id}")));
        }
        let mut poly = Vec::with_capacity(nv);
        for v in &t[2..2 + nv] {
            let v: u32 = p.number(n, v, "a vertex id")?;
            poly.push(
                *vertices.get(&v).ok_or_else(|| {
                    p.err(n, format!("face {id}: vertex {v} is not in `**vertex`"))
                })?,
            );
        }
        let (n, eq) = lines[3 + 4 * k];
        let e: Vec<&str> = eq.split_whitespace().collect();
        if e.len() < 4 {
            return Err(p.err(
                n,
                format!("expected the plane equation `d a b c` of face {id}"),
            ));
        }
        let d: f64 = p.number(n, e[0], "a plane coefficient")?;
        let normal = DVec3::new(
            p.number(n, e[1], "a plane coefficient")?,
            p.number(n, e[2], "a plane coefficient")?,
            p.number(n, e[3], "a plane coefficient")?,
        );
        // a·(x_file) = d, x = x_file·scale + offset  ⇒  a·x = d·scale + a·offset
        faces.insert(
            id,
            FacePolygon {
                id,
                vertices: poly,
                normal,
                offset: d * scale + normal.dot(offset),
            },
        );
    }

    // **polyhedron: count, then `id face_count ±face_ids…`
    let poly = section("polyhedron")?;
    let mut cells = Vec::with_capacity(n_cells);
    let mut seen = vec![false; n_cells];
    for &(n, l) in poly.lines.iter().skip(1) {
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() < 2 {
            return Err(p.err(n, "expected `id face_count face_ids…` in `**polyhedron`"));
        }
        let k: usize = p.number(n, t[0], "a polyhedron id")?;
        let nf: usize = p.number(n, t[1], "a face count")?;
        if k == 0 || k > n_cells {
            return Err(p.err(
                n,
                format!("expected a polyhedron id in 1..={n_cells}, found {k}"),
            ));
        }
        if std::mem::replace(&mut seen[k - 1], true) {
            return Err(p.err(n, format!("polyhedron {k} is listed twice")));
        }
        if t.len() - 2 < nf {
            return Err(p.err(n, format!("expected {nf} face ids for polyhedron {k}")));
        }
        let mut list = Vec::with_capacity(nf);
        for f in &t[2..2 + nf] {
            let f: i64 = p.number(n, f, "a face id")?;
            let id = u32::try_from(f.unsigned_abs())
                .map_err(|_| p.err(n, format!("face id {f} is too large")))?;
            list.push(faces.get(&id).cloned().ok_or_else(|| {
                p.err(n, format!("polyhedron {k}: face {id} is not in `**face`"))
            })?);
        }
        let seed = seeds[k - 1].unwrap_or_else(|| {
            list.iter()
                .flat_map(|f| f.vertices.iter())
                .copied()
                .sum::<DVec3>()
                / list.iter().map(|f| f.vertices.len()).sum::<usize>().max(1) as f64
        });
        let group = groups.as_ref().map(|g| g[k - 1]);
        let c = ImportedCell::from_faces(ids[k - 1], seed, group, &list)
            .map_err(|e| p.err(n, e.to_string()))?;
        cells.push((k, c));
    }
    if cells.len() != n_cells {
        return Err(p.err(
            poly.line,
            format!(
                "expected {n_cells} polyhedra (the cell count), found {}",
                cells.len()
            ),
        ));
    }
    cells.sort_by_key(|(k, _)| *k);
    Ok(ImportedCells {
        source: file.to_string(),
        cells: cells.into_iter().map(|(_, c)| c).collect(),
        voxels: None,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A `.tess` text of an nx × ny × nz grid of unit boxes over [0,nx]×[0,ny]×[0,nz], in
    /// Neper's 3.4 layout, cells x-fastest, cell k in group 1 + (k − 1) mod 3. Shared faces
    /// are written once, as Neper does.
    pub(crate) fn box_grid_tess(nx: usize, ny: usize, nz: usize) -> String {
        let vid = |x: usize, y: usize, z: usize| 1 + x + (nx + 1) * (y + (ny + 1) * z);
        let mut verts = String::new();
        let mut nv = 0;
        for z in 0..=nz {
            for y in 0..=ny {
                for x in 0..=nx {
                    nv += 1;
                    verts.push_str(&format!("   {} {} {} {} 0\n", vid(x, y, z), x, y, z));
                }
            }
        }
        // faces: normal axis a at plane index p, cell coordinates (u, v) in the other axes
        let mut faces = String::new();
        let mut face_id = BTreeMap::new();
        let mut nf = 0;
        for a in 0..3 {
            let dims = [nx, ny, nz];
            let (ua, va) = ((a + 1) % 3, (a + 2) % 3);
            for pl in 0..=dims[a] {
                for u in 0..dims[ua] {
                    for v in 0..dims[va] {
                        nf += 1;
                        face_id.insert((a, pl, u, v), nf);
                        let corner = |du: usize, dv: usize| {
                            let mut c = [0; 3];
                            c[a] = pl;
                            c[ua] = u + du;
                            c[va] = v + dv;
                            vid(c[0], c[1], c[2])
                        };
                        let mut n = [0.0; 3];
                        n[a] = 1.0;
                        faces.push_str(&format!(
                            "   {nf} 4 {} {} {} {}\n      4 0 0 0 0\n      {pl} {} {} {}\n      0 0 0 0 0\n",
                            corner(0, 0),
                            corner(1, 0),
                            corner(1, 1),
                            corner(0, 1),
                            n[0],
                            n[1],
                            n[2]
                        ));
                    }
                }
            }
        }
        let mut polys = String::new();
        let mut seeds = String::new();
        let mut groups = String::new();
        let mut k = 0;
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    k += 1;
                    let c = [x, y, z];
                    let mut ids = Vec::new();
                    for a in 0..3 {
                        let (ua, va) = ((a + 1) % 3, (a + 2) % 3);
                        ids.push(-(face_id[&(a, c[a], c[ua], c[va])] as i64));
                        ids.push(face_id[&(a, c[a] + 1, c[ua], c[va])] as i64);
                    }
                    let list: Vec<String> = ids.iter().map(i64::to_string).collect();
                    polys.push_str(&format!("   {k} 6 {}\n", list.join(" ")));
                    seeds.push_str(&format!(
                        "   {k} {} {} {} 0.000\n",
                        x as f64 + 0.5,
                        y as f64 + 0.5,
                        z as f64 + 0.5
                    ));
                    groups.push_str(&format!(" {}", 1 + (k - 1) % 3));
                }
            }
        }
        format!(
            "***tess\n **format\n   3.4\n **general\n   3 standard\n **cell\n   {k}\n  *seed\n{seeds}  *ori\n   quaternion:active\n{ori}  *group\n  {groups}\n **vertex\n   {nv}\n{verts} **edge\n   0\n **face\n   {nf}\n{faces} **polyhedron\n   {k}\n{polys} **domain\n  *general\n   cube\n***end\n",
            ori = "   1 0 0 0\n".repeat(k),
        )
    }

    #[test]
    fn a_box_grid_reads_as_its_cells() {
        let text = box_grid_tess(2, 2, 3);
        let t = parse_tess(&text, "grid.tess", 1e-3, DVec3::new(-1e-3, -1e-3, 0.0)).unwrap();
        assert_eq!(t.cells.len(), 12);
        let c = &t.cells[0];
        assert_eq!((c.id, c.group), (1, Some(1)));
        assert!((c.volume - 1e-9).abs() < 1e-21, "volume {}", c.volume);
        assert!((c.seed - DVec3::new(-0.5e-3, -0.5e-3, 0.5e-3)).length() < 1e-15);
        // the last cell: [0,1]×[0,1]×[2,3] mm after the offset, group 3
        let last = &t.cells[11];
        assert_eq!(last.group, Some(3));
        assert!(last.violation(DVec3::new(0.5e-3, 0.5e-3, 2.5e-3)) < -0.49e-3);
        assert!((last.min - DVec3::new(0.0, 0.0, 2e-3)).length() < 1e-15);
        // neighbours share a face id, with opposite outward normals
        assert_eq!(t.shared_face_normal(0, 1).map(|n| n.x.round()), Some(1.0));
        assert_eq!(t.shared_face_normal(1, 0).map(|n| n.x.round()), Some(-1.0));
        assert_eq!(t.shared_face_normal(0, 3), None);
    }

    #[test]
    fn bad_tess_files_name_the_line_and_what_was_expected() {
        let good = box_grid_tess(1, 1, 1);
        let cases = [
            (good.replace("***tess", "***mesh"), 1, "***tess"),
            (good.replace("   3 standard", "   2 standard"), 5, "3-D"),
            (
                good.replace("      0 1 0 0", "      0 x 0 0"),
                0,
                "plane coefficient",
            ),
            (good.replace("   1 6 -1 2", "   1 6 -1 99"), 0, "face 99"),
            (
                good.replace(" **face\n   6\n", " **face\n   4611686018427387904\n"),
                0,
                "expected 4 lines",
            ),
            (
                good.replace(" **cell\n   1\n", " **cell\n   0\n"),
                7,
                "cell count",
            ),
            (
                box_grid_tess(2, 1, 1).replace("   2 6 ", "   1 6 "),
                0,
                "listed twice",
            ),
            (
                good.replace(" **polyhedron", " **polyhedra"),
                0,
                "**polyhedron",
            ),
            // counts near usize::MAX must not overflow `2 + count`
            (
                good.replace("   1 6 -1 2", "   1 18446744073709551615 -1 2"),
                0,
                "face ids for polyhedron 1",
            ),
        ];
        for (text, line, expected) in cases {
            let e = parse_tess(&text, "bad.tess", 1.0, DVec3::ZERO).unwrap_err();
            let s = e.to_string();
            assert!(s.starts_with("bad.tess: line "), "{s}");
            assert!(s.contains(expected), "{s}");
            if line > 0 {
                assert_eq!(e.line, line, "{s}");
            }
        }
    }
}
