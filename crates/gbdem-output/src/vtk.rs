//! Hand-written VTK XML files for ParaView: `.vtu` point clouds, `.vtp` discs and `.pvd`
//! time collections.
//!
//! Coordinates and lengths are written exactly as given; gbdem's output convention is mm (and
//! data arrays in the units their names say, e.g. `radius_mm`, `force_N`). Every file is written
//! atomically ([`crate::atomic`]).
//!
//! ```no_run
//! # use gbdem_output::vtk::{VtkPointCloud, PvdCollection};
//! let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
//! VtkPointCloud::new(&points)
//!     .scalar_f64("radius_mm", &[0.5, 0.6])
//!     .scalar_i32("grain", &[3, 4])
//!     .write("particles_000010.vtu")?;
//! let mut pvd = PvdCollection::new();
//! pvd.push(1.0e-3, "particles_000010.vtu");
//! pvd.write("particles.pvd")?;
//! # Ok::<(), gbdem_output::IoError>(())
//! ```
//!
//! Encoding: [`Encoding::Ascii`] (the default) writes every `f64` with Rust's shortest
//! round-trip formatting (`{:e}`), so values survive a text round trip exactly. Non-finite values
//! are written as `NaN`/`inf`/`-inf`, which VTK's ASCII parser may reject; use
//! [`Encoding::Base64`] (inline base64 binary, also about half the size) for data that can hold
//! them or for large files.

use std::collections::HashSet;
use std::io::{self, Write};
use std::path::Path;

use crate::IoError;
use crate::atomic::write_atomic_with;

/// VTK cell type number of a single-point cell.
const VTK_VERTEX: u8 = 1;

/// How `DataArray` contents are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Encoding {
    /// Human-readable text, one tuple per line for vectors.
    #[default]
    Ascii,
    /// Inline base64 of the raw little-endian bytes, preceded by a `UInt64` byte count
    /// (`format="binary"`, `header_type="UInt64"`).
    Base64,
}

/// Values of one named data array, borrowed from the caller.
#[derive(Debug, Clone, Copy)]
enum Values<'a> {
    F64(&'a [f64]),
    I32(&'a [i32]),
    Vec3(&'a [[f64; 3]]),
}

impl Values<'_> {
    fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::I32(v) => v.len(),
            Values::Vec3(v) => v.len(),
        }
    }
}

/// A named array attached to points or cells.
#[derive(Debug, Clone)]
struct NamedArray<'a> {
    name: String,
    values: Values<'a>,
}

/// Checks that every array has `n` tuples and that names are non-empty and unique.
fn check_arrays(
    path: &Path,
    arrays: &[NamedArray<'_>],
    n: usize,
    what: &str,
) -> Result<(), IoError> {
    let mut seen = HashSet::new();
    for a in arrays {
        if a.name.trim().is_empty() {
            return Err(IoError::invalid(path, "a VTK data array has an empty name"));
        }
        if !seen.insert(a.name.as_str()) {
            return Err(IoError::invalid(
                path,
                format!("two VTK data arrays are both named \"{}\"", a.name),
            ));
        }
        if a.values.len() != n {
            return Err(IoError::invalid(
                path,
                format!(
                    "VTK data array \"{}\" has {} values but there are {n} {what}",
                    a.name,
                    a.values.len()
                ),
            ));
        }
    }
    Ok(())
}

/// A point cloud written as an UnstructuredGrid (`.vtu`) of `VTK_VERTEX` cells, one per point,
/// with named point-data arrays. Typical use: particles (apply a Glyph filter scaled by radius,
/// or the Point Gaussian representation).
#[derive(Debug, Clone)]
pub struct VtkPointCloud<'a> {
    points: &'a [[f64; 3]],
    arrays: Vec<NamedArray<'a>>,
    encoding: Encoding,
}

impl<'a> VtkPointCloud<'a> {
    /// Starts a point cloud with the given point coordinates (mm).
    pub fn new(points: &'a [[f64; 3]]) -> Self {
        VtkPointCloud {
            points,
            arrays: Vec::new(),
            encoding: Encoding::default(),
        }
    }

    /// Adds an `f64` scalar per point (`Float64`), in the unit its name states.
    pub fn scalar_f64(mut self, name: &str, values: &'a [f64]) -> Self {
        self.arrays.push(NamedArray {
            name: name.to_string(),
            values: Values::F64(values),
        });
        self
    }

    /// Adds an `i32` scalar per point (`Int32`), e.g. a grain id or a mineral code.
    pub fn scalar_i32(mut self, name: &str, values: &'a [i32]) -> Self {
        self.arrays.push(NamedArray {
            name: name.to_string(),
            values: Values::I32(values),
        });
        self
    }

    /// Adds a 3-vector per point (`Float64`, 3 components), e.g. a velocity in mm/s.
    pub fn vector_f64(mut self, name: &str, values: &'a [[f64; 3]]) -> Self {
        self.arrays.push(NamedArray {
            name: name.to_string(),
            values: Values::Vec3(values),
        });
        self
    }

    /// Chooses the data encoding (default [`Encoding::Ascii`]).
    pub fn encoding(mut self, encoding: Encoding) -> Self {
        self.encoding = encoding;
        self
    }

    /// Writes the `.vtu` file atomically. Fails with [`IoError::InvalidInput`] (writing
    /// nothing) if an array's length differs from the number of points or names clash.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), IoError> {
        let path = path.as_ref();
        let n = self.points.len();
        check_arrays(path, &self.arrays, n, "points")?;
        let enc = self.encoding;
        write_atomic_with(path, |w| {
            file_start(w, "UnstructuredGrid")?;
            writeln!(w, "  <UnstructuredGrid>")?;
            writeln!(
                w,
                "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
            )?;
            write_attribute_block(w, "PointData", &self.arrays, enc)?;
            write_points(w, self.points, enc)?;
            writeln!(w, "      <Cells>")?;
            let ids = (0..n).map(|i| i as i64);
            data_array(w, Some("connectivity"), 1, n, ids, enc)?;
            let offsets = (1..=n).map(|i| i as i64);
            data_array(w, Some("offsets"), 1, n, offsets, enc)?;
            data_array(
                w,
                Some("types"),
                1,
                n,
                std::iter::repeat_n(VTK_VERTEX, n),
                enc,
            )?;
            writeln!(w, "      </Cells>")?;
            writeln!(w, "    </Piece>")?;
            writeln!(w, "  </UnstructuredGrid>")?;
            writeln!(w, "</VTKFile>")
        })
    }
}

/// Flat discs (e.g. micro-cracks) written as PolyData (`.vtp`): each disc is a regular polygon
/// in the plane through its centre normal to its normal vector, with named cell-data arrays
/// (one value per disc).
#[derive(Debug, Clone)]
pub struct VtkDiscs<'a> {
    centres: &'a [[f64; 3]],
    normals: &'a [[f64; 3]],
    radii: &'a [f64],
    sides: usize,
    arrays: Vec<NamedArray<'a>>,
    encoding: Encoding,
}

impl<'a> VtkDiscs<'a> {
    /// Default number of polygon sides per disc.
    pub const DEFAULT_SIDES: usize = 12;

    /// Starts a set of discs from their centres (mm), normals (any non-zero length; normalised
    /// here) and radii (mm).
    pub fn new(centres: &'a [[f64; 3]], normals: &'a [[f64; 3]], radii: &'a [f64]) -> Self {
        VtkDiscs {
            centres,
            normals,
            radii,
            sides: Self::DEFAULT_SIDES,
            arrays: Vec::new(),
            encoding: Encoding::default(),
        }
    }

    /// Sets the number of polygon sides per disc (at least 3; default 12).
    pub fn sides(mut self, sides: usize) -> Self {
        self.sides = sides;
        self
    }

    /// Adds an `f64` scalar per disc (`Float64`), in the unit its name states.
    pub fn scalar_f64(mut self, name: &str, values: &'a [f64]) -> Self {
        self.arrays.push(NamedArray {
            name: name.to_string(),
            values: Values::F64(values),
        });
        self
    }

    /// Adds an `i32` scalar per disc (`Int32`), e.g. a failure mode code.
    pub fn scalar_i32(mut self, name: &str, values: &'a [i32]) -> Self {
        self.arrays.push(NamedArray {
            name: name.to_string(),
            values: Values::I32(values),
        });
        self
    }

    /// Adds a 3-vector per disc (`Float64`, 3 components).
    pub fn vector_f64(mut self, name: &str, values: &'a [[f64; 3]]) -> Self {
        self.arrays.push(NamedArray {
            name: name.to_string(),
            values: Values::Vec3(values),
        });
        self
    }

    /// Chooses the data encoding (default [`Encoding::Ascii`]).
    pub fn encoding(mut self, encoding: Encoding) -> Self {
        self.encoding = encoding;
        self
    }

    /// Polygon vertices of all discs, `sides` per disc, disc after disc.
    fn vertices(&self, path: &Path) -> Result<Vec<[f64; 3]>, IoError> {
        let mut out = Vec::with_capacity(self.centres.len() * self.sides);
        for (i, ((c, n), &r)) in self
            .centres
            .iter()
            .zip(self.normals)
            .zip(self.radii)
            .enumerate()
        {
            if !(r.is_finite() && r >= 0.0) || c.iter().any(|v| !v.is_finite()) {
                return Err(IoError::invalid(
                    path,
                    format!("disc {i} has a non-finite centre or a negative/non-finite radius"),
                ));
            }
            let (e1, e2) = plane_basis(*n).ok_or_else(|| {
                IoError::invalid(
                    path,
                    format!("disc {i} has a zero or non-finite normal {n:?}"),
                )
            })?;
            for k in 0..self.sides {
                let t = std::f64::consts::TAU * k as f64 / self.sides as f64;
                let (s, co) = t.sin_cos();
                out.push(std::array::from_fn(|d| c[d] + r * (co * e1[d] + s * e2[d])));
            }
        }
        Ok(out)
    }

    /// Writes the `.vtp` file atomically. Fails with [`IoError::InvalidInput`] (writing nothing)
    /// if lengths differ, `sides < 3`, a normal is zero or a radius is negative.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), IoError> {
        let path = path.as_ref();
        let n = self.centres.len();
        if self.normals.len() != n || self.radii.len() != n {
            return Err(IoError::invalid(
                path,
                format!(
                    "discs need one normal and one radius per centre: {n} centres, {} normals, {} radii",
                    self.normals.len(),
                    self.radii.len()
                ),
            ));
        }
        if self.sides < 3 {
            return Err(IoError::invalid(
                path,
                format!("a disc polygon needs at least 3 sides, not {}", self.sides),
            ));
        }
        check_arrays(path, &self.arrays, n, "discs")?;
        let verts = self.vertices(path)?;
        let (enc, m) = (self.encoding, self.sides);
        write_atomic_with(path, |w| {
            file_start(w, "PolyData")?;
            writeln!(w, "  <PolyData>")?;
            writeln!(
                w,
                "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" \
                 NumberOfStrips=\"0\" NumberOfPolys=\"{n}\">",
                verts.len()
            )?;
            write_attribute_block(w, "CellData", &self.arrays, enc)?;
            write_points(w, &verts, enc)?;
            writeln!(w, "      <Polys>")?;
            let ids = (0..n * m).map(|i| i as i64);
            data_array(w, Some("connectivity"), 1, n * m, ids, enc)?;
            let offsets = (1..=n).map(|i| (i * m) as i64);
            data_array(w, Some("offsets"), 1, n, offsets, enc)?;
            writeln!(w, "      </Polys>")?;
            writeln!(w, "    </Piece>")?;
            writeln!(w, "  </PolyData>")?;
            writeln!(w, "</VTKFile>")
        })
    }
}

/// Two unit vectors spanning the plane normal to `n`, or `None` if `n` is zero or not finite.
fn plane_basis(n: [f64; 3]) -> Option<([f64; 3], [f64; 3])> {
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if !(len.is_finite() && len > 0.0) {
        return None;
    }
    let n = n.map(|v| v / len);
    // Cross with the coordinate axis least aligned with n for a well-conditioned result.
    let a = n.map(f64::abs);
    let helper = if a[0] <= a[1] && a[0] <= a[2] {
        [1.0, 0.0, 0.0]
    } else if a[1] <= a[2] {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let e1 = cross(n, helper);
    let l1 = (e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]).sqrt();
    let e1 = e1.map(|v| v / l1);
    let e2 = cross(n, e1);
    Some((e1, e2))
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One `<DataSet>` of a `.pvd` collection.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    /// Time value shown on ParaView's time slider (physical time in s, by gbdem convention).
    pub timestep: f64,
    /// Part number, to show several files (particles, cracks) at one time step.
    pub part: u32,
    /// File name, relative to the folder of the `.pvd` file.
    pub file: String,
}

/// A ParaView collection (`.pvd`) listing one file per time step (and part), which gives
/// ParaView a time slider over a series of `.vtu`/`.vtp` files.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PvdCollection {
    /// The listed data sets, in file order.
    pub entries: Vec<PvdEntry>,
}

impl PvdCollection {
    /// An empty collection.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `file` (relative to the `.pvd`'s folder) at time `timestep` (s), as part 0.
    pub fn push(&mut self, timestep: f64, file: impl Into<String>) -> &mut Self {
        self.push_part(timestep, 0, file)
    }

    /// Adds `file` at time `timestep` (s) as part `part` (e.g. 0 particles, 1 cracks).
    pub fn push_part(&mut self, timestep: f64, part: u32, file: impl Into<String>) -> &mut Self {
        self.entries.push(PvdEntry {
            timestep,
            part,
            file: file.into(),
        });
        self
    }

    /// Writes the `.pvd` file atomically. Fails with [`IoError::InvalidInput`] on a non-finite
    /// time step or an empty file name.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), IoError> {
        let path = path.as_ref();
        for e in &self.entries {
            if !e.timestep.is_finite() {
                return Err(IoError::invalid(
                    path,
                    format!("time step {} of \"{}\" is not finite", e.timestep, e.file),
                ));
            }
            if e.file.is_empty() {
                return Err(IoError::invalid(
                    path,
                    "a .pvd entry has an empty file name",
                ));
            }
        }
        write_atomic_with(path, |w| {
            writeln!(w, "<?xml version=\"1.0\"?>")?;
            writeln!(
                w,
                "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"
            )?;
            writeln!(w, "  <Collection>")?;
            for e in &self.entries {
                writeln!(
                    w,
                    "    <DataSet timestep=\"{:e}\" group=\"\" part=\"{}\" file=\"{}\"/>",
                    e.timestep,
                    e.part,
                    xml_escape(&e.file)
                )?;
            }
            writeln!(w, "  </Collection>")?;
            writeln!(w, "</VTKFile>")
        })
    }
}

/// Escapes text for use inside a double-quoted XML attribute.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 => out.push_str(&format!("&#{};", c as u32)),
            c => out.push(c),
        }
    }
    out
}

fn file_start(w: &mut dyn Write, kind: &str) -> io::Result<()> {
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"{kind}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )
}

fn write_points(w: &mut dyn Write, points: &[[f64; 3]], enc: Encoding) -> io::Result<()> {
    writeln!(w, "      <Points>")?;
    let flat = points.iter().flatten().copied();
    data_array(w, Some("Points"), 3, points.len() * 3, flat, enc)?;
    writeln!(w, "      </Points>")
}

fn write_attribute_block(
    w: &mut dyn Write,
    tag: &str,
    arrays: &[NamedArray<'_>],
    enc: Encoding,
) -> io::Result<()> {
    if arrays.is_empty() {
        return writeln!(w, "      <{tag}/>");
    }
    writeln!(w, "      <{tag}>")?;
    for a in arrays {
        let name = Some(a.name.as_str());
        match a.values {
            Values::F64(v) => data_array(w, name, 1, v.len(), v.iter().copied(), enc)?,
            Values::I32(v) => data_array(w, name, 1, v.len(), v.iter().copied(), enc)?,
            Values::Vec3(v) => {
                data_array(w, name, 3, v.len() * 3, v.iter().flatten().copied(), enc)?
            }
        }
    }
    writeln!(w, "      </{tag}>")
}

/// A number type VTK knows.
trait VtkScalar: Copy {
    const TYPE: &'static str;
    fn ascii(self, w: &mut dyn Write) -> io::Result<()>;
    fn le_bytes(self, out: &mut Vec<u8>);
}

impl VtkScalar for f64 {
    const TYPE: &'static str = "Float64";
    fn ascii(self, w: &mut dyn Write) -> io::Result<()> {
        write!(w, "{self:e}")
    }
    fn le_bytes(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl VtkScalar for i32 {
    const TYPE: &'static str = "Int32";
    fn ascii(self, w: &mut dyn Write) -> io::Result<()> {
        write!(w, "{self}")
    }
    fn le_bytes(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl VtkScalar for i64 {
    const TYPE: &'static str = "Int64";
    fn ascii(self, w: &mut dyn Write) -> io::Result<()> {
        write!(w, "{self}")
    }
    fn le_bytes(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl VtkScalar for u8 {
    const TYPE: &'static str = "UInt8";
    fn ascii(self, w: &mut dyn Write) -> io::Result<()> {
        write!(w, "{self}")
    }
    fn le_bytes(self, out: &mut Vec<u8>) {
        out.push(self);
    }
}

/// Writes one `<DataArray>` holding `count` scalars (`count / ncomp` tuples).
fn data_array<T: VtkScalar>(
    w: &mut dyn Write,
    name: Option<&str>,
    ncomp: usize,
    count: usize,
    values: impl Iterator<Item = T>,
    enc: Encoding,
) -> io::Result<()> {
    write!(w, "        <DataArray type=\"{}\"", T::TYPE)?;
    if let Some(name) = name {
        write!(w, " Name=\"{}\"", xml_escape(name))?;
    }
    if ncomp != 1 {
        write!(w, " NumberOfComponents=\"{ncomp}\"")?;
    }
    match enc {
        Encoding::Ascii => {
            writeln!(w, " format=\"ascii\">")?;
            let per_line = if ncomp == 1 { 8 } else { ncomp };
            for (i, v) in values.enumerate() {
                if i % per_line == 0 {
                    if i > 0 {
                        writeln!(w)?;
                    }
                    write!(w, "          ")?;
                } else {
                    write!(w, " ")?;
                }
                v.ascii(w)?;
            }
            if count > 0 {
                writeln!(w)?;
            }
        }
        Encoding::Base64 => {
            writeln!(w, " format=\"binary\">")?;
            write!(w, "          ")?;
            let bytes = count * std::mem::size_of::<T>();
            let mut b64 = Base64Writer::new(w);
            b64.write(&(bytes as u64).to_le_bytes())?;
            let mut buf = Vec::with_capacity(8 * 1024);
            for v in values {
                v.le_bytes(&mut buf);
                if buf.len() >= 8 * 1024 - 8 {
                    b64.write(&buf)?;
                    buf.clear();
                }
            }
            b64.write(&buf)?;
            b64.finish()?;
            writeln!(w)?;
        }
    }
    writeln!(w, "        </DataArray>")
}

/// Streaming standard base64 encoder (with `=` padding) for one continuous byte stream.
struct Base64Writer<'w> {
    w: &'w mut dyn Write,
    pending: [u8; 3],
    npending: usize,
}

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

impl<'w> Base64Writer<'w> {
    fn new(w: &'w mut dyn Write) -> Self {
        Base64Writer {
            w,
            pending: [0; 3],
            npending: 0,
        }
    }

    fn write(&mut self, mut data: &[u8]) -> io::Result<()> {
        let mut out = Vec::with_capacity(data.len() / 3 * 4 + 8);
        while !data.is_empty() {
            let take = (3 - self.npending).min(data.len());
            self.pending[self.npending..self.npending + take].copy_from_slice(&data[..take]);
            self.npending += take;
            data = &data[take..];
            if self.npending == 3 {
                encode_group(&self.pending, 3, &mut out);
                self.npending = 0;
            }
        }
        self.w.write_all(&out)
    }

    fn finish(mut self) -> io::Result<()> {
        let mut out = Vec::with_capacity(4);
        if self.npending > 0 {
            self.pending[self.npending..].fill(0);
            encode_group(&self.pending, self.npending, &mut out);
        }
        self.w.write_all(&out)
    }
}

/// Encodes 3 bytes of which the first `n` (1..=3) are real data.
fn encode_group(g: &[u8; 3], n: usize, out: &mut Vec<u8>) {
    let v = (u32::from(g[0]) << 16) | (u32::from(g[1]) << 8) | u32::from(g[2]);
    for k in 0..4 {
        if k <= n {
            out.push(B64[((v >> (18 - 6 * k)) & 63) as usize]);
        } else {
            out.push(b'=');
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::TempDir;

    /// One `<DataArray>` as found by the tiny parser below.
    #[derive(Debug)]
    struct Array {
        attrs: Vec<(String, String)>,
        text: String,
    }

    impl Array {
        fn attr(&self, k: &str) -> Option<&str> {
            self.attrs
                .iter()
                .find(|(a, _)| a == k)
                .map(|(_, v)| v.as_str())
        }
        fn name(&self) -> &str {
            self.attr("Name").unwrap_or("")
        }
        fn ncomp(&self) -> usize {
            self.attr("NumberOfComponents")
                .map_or(1, |s| s.parse().unwrap())
        }
        /// Numbers, decoding base64 if needed.
        fn numbers(&self) -> Vec<f64> {
            match self.attr("format") {
                Some("ascii") => self
                    .text
                    .split_whitespace()
                    .map(|t| t.parse::<f64>().unwrap())
                    .collect(),
                Some("binary") => {
                    let bytes = b64_decode(self.text.trim());
                    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
                    let data = &bytes[8..];
                    assert_eq!(data.len(), n, "byte count header");
                    match self.attr("type").unwrap() {
                        "Float64" => data
                            .chunks(8)
                            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                            .collect(),
                        "Int64" => data
                            .chunks(8)
                            .map(|c| i64::from_le_bytes(c.try_into().unwrap()) as f64)
                            .collect(),
                        "Int32" => data
                            .chunks(4)
                            .map(|c| i32::from_le_bytes(c.try_into().unwrap()) as f64)
                            .collect(),
                        "UInt8" => data.iter().map(|&b| b as f64).collect(),
                        t => panic!("type {t}"),
                    }
                }
                f => panic!("format {f:?}"),
            }
        }
    }

    fn b64_decode(s: &str) -> Vec<u8> {
        let val = |c: u8| B64.iter().position(|&b| b == c).unwrap() as u32;
        let mut out = Vec::new();
        for chunk in s.as_bytes().chunks(4) {
            let pad = chunk.iter().filter(|&&c| c == b'=').count();
            let mut v = 0u32;
            for &c in chunk {
                v = (v << 6) | if c == b'=' { 0 } else { val(c) };
            }
            let b = [(v >> 16) as u8, (v >> 8) as u8, v as u8];
            out.extend_from_slice(&b[..3 - pad]);
        }
        out
    }

    fn parse_attrs(tag: &str) -> Vec<(String, String)> {
        let mut out = Vec::new();
        let mut rest = tag;
        while let Some(eq) = rest.find("=\"") {
            let key = rest[..eq].split_whitespace().last().unwrap().to_string();
            let after = &rest[eq + 2..];
            let end = after.find('"').unwrap();
            out.push((key, after[..end].to_string()));
            rest = &after[end + 1..];
        }
        out
    }

    /// Attributes of the first `<tag ...>` element.
    fn element_attrs(xml: &str, tag: &str) -> Vec<(String, String)> {
        let start = xml.find(&format!("<{tag} ")).expect(tag);
        let end = start + xml[start..].find('>').unwrap();
        parse_attrs(&xml[start + tag.len() + 1..end])
    }

    fn attr(attrs: &[(String, String)], k: &str) -> String {
        attrs.iter().find(|(a, _)| a == k).unwrap().1.clone()
    }

    /// Sanity checks (balanced tags, header) and returns all DataArrays in order, each with the
    /// name of the block (PointData, Points, ...) it sits in.
    fn parse(xml: &str) -> Vec<(String, Array)> {
        assert!(xml.starts_with("<?xml version=\"1.0\"?>\n<VTKFile "));
        assert!(xml.trim_end().ends_with("</VTKFile>"));
        // Balanced tags.
        let mut stack: Vec<String> = Vec::new();
        let mut arrays = Vec::new();
        let mut i = 0;
        while let Some(off) = xml[i..].find('<') {
            let s = i + off;
            let e = s + xml[s..].find('>').unwrap();
            let tag = &xml[s + 1..e];
            i = e + 1;
            if tag.starts_with('?') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop().as_deref(), Some(name), "unbalanced </{name}>");
            } else if tag.ends_with('/') {
                continue;
            } else {
                let name = tag.split_whitespace().next().unwrap().to_string();
                if name == "DataArray" {
                    let close = i + xml[i..].find("</DataArray>").unwrap();
                    let block = stack.last().cloned().unwrap_or_default();
                    arrays.push((
                        block,
                        Array {
                            attrs: parse_attrs(&tag["DataArray".len()..]),
                            text: xml[i..close].to_string(),
                        },
                    ));
                }
                stack.push(name);
            }
        }
        assert!(stack.is_empty(), "unclosed {stack:?}");
        arrays
    }

    fn find<'a>(arrays: &'a [(String, Array)], block: &str, name: &str) -> &'a Array {
        &arrays
            .iter()
            .find(|(b, a)| b == block && a.name() == name)
            .unwrap_or_else(|| panic!("{block}/{name}"))
            .1
    }

    #[test]
    fn point_cloud_round_trip() {
        let dir = TempDir::new();
        let pts: Vec<[f64; 3]> = (0..10)
            .map(|i| [i as f64 * 0.1, 1.0 / (i as f64 + 3.0), -1e-300 * i as f64])
            .collect();
        let r: Vec<f64> = (0..10).map(|i| 0.5 + i as f64 / 7.0).collect();
        let g: Vec<i32> = (0..10).map(|i| i - 5).collect();
        let v: Vec<[f64; 3]> = (0..10).map(|i| [i as f64, -0.0, 2.5]).collect();
        for enc in [Encoding::Ascii, Encoding::Base64] {
            let p = dir.path().join("pc.vtu");
            VtkPointCloud::new(&pts)
                .scalar_f64("radius_mm", &r)
                .scalar_i32("grain<&>", &g)
                .vector_f64("velocity_mm_per_s", &v)
                .encoding(enc)
                .write(&p)
                .unwrap();
            let xml = std::fs::read_to_string(&p).unwrap();
            let piece = element_attrs(&xml, "Piece");
            assert_eq!(attr(&piece, "NumberOfPoints"), "10");
            assert_eq!(attr(&piece, "NumberOfCells"), "10");
            assert_eq!(
                attr(&element_attrs(&xml, "VTKFile"), "type"),
                "UnstructuredGrid"
            );
            let arrays = parse(&xml);
            let points = find(&arrays, "Points", "Points");
            assert_eq!(points.ncomp(), 3);
            let flat: Vec<f64> = pts.iter().flatten().copied().collect();
            assert_eq!(points.numbers(), flat, "{enc:?}: exact round trip");
            assert_eq!(find(&arrays, "PointData", "radius_mm").numbers(), r);
            let grain = find(&arrays, "PointData", "grain&lt;&amp;&gt;");
            assert_eq!(grain.attr("type"), Some("Int32"));
            assert_eq!(
                grain.numbers(),
                g.iter().map(|&x| x as f64).collect::<Vec<_>>()
            );
            let vel = find(&arrays, "PointData", "velocity_mm_per_s");
            assert_eq!(vel.ncomp(), 3);
            let vel_n = vel.numbers();
            assert_eq!(vel_n.len(), 30);
            assert!(vel_n[1].to_bits() == (-0.0f64).to_bits());
            let conn = find(&arrays, "Cells", "connectivity").numbers();
            assert_eq!(conn, (0..10).map(|i| i as f64).collect::<Vec<_>>());
            let offs = find(&arrays, "Cells", "offsets").numbers();
            assert_eq!(offs, (1..=10).map(|i| i as f64).collect::<Vec<_>>());
            let types = find(&arrays, "Cells", "types").numbers();
            assert!(types.len() == 10 && types.iter().all(|&t| t == 1.0));
        }
    }

    #[test]
    fn empty_point_cloud_is_valid() {
        let dir = TempDir::new();
        let p = dir.path().join("empty.vtu");
        VtkPointCloud::new(&[])
            .scalar_f64("r", &[])
            .write(&p)
            .unwrap();
        let xml = std::fs::read_to_string(&p).unwrap();
        assert_eq!(attr(&element_attrs(&xml, "Piece"), "NumberOfPoints"), "0");
        let arrays = parse(&xml);
        assert!(arrays.iter().all(|(_, a)| a.numbers().is_empty()));
        VtkPointCloud::new(&[])
            .encoding(Encoding::Base64)
            .write(&p)
            .unwrap();
        let arrays = parse(&std::fs::read_to_string(&p).unwrap());
        assert!(arrays.iter().all(|(_, a)| a.numbers().is_empty()));
    }

    #[test]
    fn point_cloud_input_errors() {
        let dir = TempDir::new();
        let p = dir.path().join("bad.vtu");
        let pts = [[0.0; 3]; 3];
        let e = VtkPointCloud::new(&pts)
            .scalar_f64("r", &[1.0, 2.0])
            .write(&p)
            .unwrap_err();
        assert!(matches!(e, IoError::InvalidInput { .. }));
        let msg = e.to_string();
        assert!(
            msg.contains("bad.vtu") && msg.contains("\"r\" has 2 values"),
            "{msg}"
        );
        let e = VtkPointCloud::new(&pts)
            .scalar_f64("r", &[1.0; 3])
            .scalar_i32("r", &[1; 3])
            .write(&p)
            .unwrap_err();
        assert!(e.to_string().contains("both named"));
        assert!(!p.exists());
    }

    #[test]
    fn discs_lie_on_their_plane_at_the_radius() {
        let dir = TempDir::new();
        let centres = [
            [0.0, 0.0, 0.0],
            [1.0, 2.0, 3.0],
            [-5.0, 0.5, 10.0],
            [0.0; 3],
        ];
        let normals = [
            [0.0, 0.0, 1.0],
            [1.0, 1.0, 0.0],
            [0.3, -0.4, 2.0],
            [1.0, 0.0, 0.0],
        ];
        let radii = [0.5, 1.25, 0.01, 0.0];
        let aperture = [1e-3, 2e-3, 3e-3, 4e-3];
        let mode = [0, 1, 1, 0];
        for (sides, enc) in [
            (12, Encoding::Ascii),
            (5, Encoding::Base64),
            (3, Encoding::Ascii),
        ] {
            let p = dir.path().join("cracks.vtp");
            VtkDiscs::new(&centres, &normals, &radii)
                .sides(sides)
                .scalar_f64("aperture_mm", &aperture)
                .scalar_i32("mode", &mode)
                .vector_f64("normal", &normals)
                .encoding(enc)
                .write(&p)
                .unwrap();
            let xml = std::fs::read_to_string(&p).unwrap();
            let piece = element_attrs(&xml, "Piece");
            assert_eq!(attr(&piece, "NumberOfPoints"), (4 * sides).to_string());
            assert_eq!(attr(&piece, "NumberOfPolys"), "4");
            let arrays = parse(&xml);
            let pts = find(&arrays, "Points", "Points").numbers();
            assert_eq!(pts.len(), 4 * sides * 3);
            for (d, ((c, n), r)) in centres.iter().zip(&normals).zip(&radii).enumerate() {
                let nl = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                for k in 0..sides {
                    let q = &pts[(d * sides + k) * 3..][..3];
                    let rel = [q[0] - c[0], q[1] - c[1], q[2] - c[2]];
                    let dist = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]).sqrt();
                    let off_plane = (rel[0] * n[0] + rel[1] * n[1] + rel[2] * n[2]) / nl;
                    assert!(
                        (dist - r).abs() < 1e-12,
                        "disc {d} vertex {k}: {dist} vs {r}"
                    );
                    assert!(off_plane.abs() < 1e-12, "disc {d} vertex {k} off plane");
                }
            }
            let offs = find(&arrays, "Polys", "offsets").numbers();
            let want: Vec<f64> = (1..=4).map(|i| (i * sides) as f64).collect();
            assert_eq!(offs, want);
            assert_eq!(
                find(&arrays, "Polys", "connectivity").numbers().len(),
                4 * sides
            );
            assert_eq!(find(&arrays, "CellData", "aperture_mm").numbers(), aperture);
            assert_eq!(
                find(&arrays, "CellData", "mode").numbers(),
                [0.0, 1.0, 1.0, 0.0]
            );
            assert_eq!(find(&arrays, "CellData", "normal").numbers().len(), 12);
        }
    }

    #[test]
    fn disc_input_errors() {
        let dir = TempDir::new();
        let p = dir.path().join("d.vtp");
        let c = [[0.0; 3]];
        let bad = |d: VtkDiscs<'_>| {
            let e = d.write(&p).unwrap_err();
            assert!(matches!(e, IoError::InvalidInput { .. }), "{e}");
            assert!(e.to_string().contains("d.vtp"));
        };
        bad(VtkDiscs::new(&c, &[[0.0; 3]], &[1.0]));
        bad(VtkDiscs::new(&c, &[[f64::NAN, 0.0, 1.0]], &[1.0]));
        bad(VtkDiscs::new(&c, &[[0.0, 0.0, 1.0]], &[-1.0]));
        bad(VtkDiscs::new(&c, &[[0.0, 0.0, 1.0]], &[1.0, 2.0]));
        bad(VtkDiscs::new(&c, &[[0.0, 0.0, 1.0]], &[1.0]).sides(2));
        bad(VtkDiscs::new(&c, &[[0.0, 0.0, 1.0]], &[1.0]).scalar_i32("m", &[]));
        assert!(!p.exists());
        VtkDiscs::new(&[], &[], &[]).write(&p).unwrap();
        let arrays = parse(&std::fs::read_to_string(&p).unwrap());
        assert!(find(&arrays, "Points", "Points").numbers().is_empty());
    }

    #[test]
    fn pvd_lists_entries() {
        let dir = TempDir::new();
        let p = dir.path().join("run.pvd");
        let mut pvd = PvdCollection::new();
        pvd.push(0.0, "particles_000000.vtu")
            .push(1.5e-4, "particles_000100.vtu")
            .push_part(1.5e-4, 1, "cracks_000100.vtp");
        pvd.write(&p).unwrap();
        let xml = std::fs::read_to_string(&p).unwrap();
        parse(&xml);
        let sets: Vec<_> = xml.lines().filter(|l| l.contains("<DataSet ")).collect();
        assert_eq!(sets.len(), 3);
        let a = parse_attrs(sets[2]);
        assert_eq!(attr(&a, "timestep").parse::<f64>().unwrap(), 1.5e-4);
        assert_eq!(attr(&a, "part"), "1");
        assert_eq!(attr(&a, "file"), "cracks_000100.vtp");
        let mut bad = PvdCollection::new();
        bad.push(f64::NAN, "x.vtu");
        assert!(matches!(bad.write(&p), Err(IoError::InvalidInput { .. })));
    }

    #[test]
    fn base64_matches_known_vectors() {
        for (input, want) in [
            (&b""[..], ""),
            (b"f", "Zg=="),
            (b"fo", "Zm8="),
            (b"foo", "Zm9v"),
            (b"foob", "Zm9vYg=="),
            (b"fooba", "Zm9vYmE="),
            (b"foobar", "Zm9vYmFy"),
        ] {
            let mut out = Vec::new();
            let mut w = Base64Writer::new(&mut out);
            // Feed byte by byte to exercise the pending-group logic.
            for b in input {
                w.write(std::slice::from_ref(b)).unwrap();
            }
            w.finish().unwrap();
            assert_eq!(String::from_utf8(out).unwrap(), want);
            assert_eq!(b64_decode(want), input);
        }
    }
}
