//! The XML `.vtu` format (UnstructuredGrid): [`write_vtu`] (ASCII),
//! [`write_vtu_encoded`] (ASCII, base64 or zlib binary) and [`read_vtu`]
//! (all three). The reader scans the tags itself (no XML crate): it needs
//! only the `<DataArray>`s, their parents and attributes, and must report
//! faults with the file's line. The binary data arrays are coded in
//! `encoding.rs`.

use super::encoding::{binary_body, Binary, Num};
use super::{assemble, cap, finite, integer, times, CellArrays, Cells, Grid, VtkMesh, MEASURES};
use crate::formats::tokens::syntax;
use crate::formats::ReadError;
use crate::mesh::Mesh;
use crate::quality::{triangle_quality, TriangleQuality};
use std::io::Write;

/// The shortest decimal that reads back exactly; a non-finite measure (a
/// triangle too flat for floating point) as the largest finite double, which
/// VTK's ASCII parser accepts where it rejects `inf`.
fn write_real(w: &mut impl Write, x: f64) -> std::io::Result<()> {
    writeln!(w, "{:?}", finite(x))
}

/// How [`write_vtu_encoded`] writes the data arrays of a `.vtu` file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VtkEncoding {
    /// `format="ascii"`: numbers as text (the shortest form that reads back
    /// exactly). What [`write_vtu`] writes.
    #[default]
    Ascii,
    /// `format="binary"`: the little-endian bytes of each array after a
    /// UInt64 byte count, base64 encoded (VTK's inline binary data). No
    /// decimal conversion; about the size of the ASCII file (0.95 of it for
    /// a Lepp-Delaunay mesh: base64 doubles take 10.7 characters, small
    /// integers take more than as text).
    Base64,
    /// `format="binary"` with `compressor="vtkZLibDataCompressor"`: each
    /// array in zlib-compressed blocks of 32 KiB after VTK's block header
    /// (number of blocks, block size, last block size, compressed sizes;
    /// UInt64), header and blocks base64 encoded. A quarter to a half of the
    /// ASCII size (0.23 and 0.46 measured on two Lepp-Delaunay meshes).
    Zlib,
}

/// Writes `mesh` as a VTK XML UnstructuredGrid (`.vtu`) with its data arrays
/// encoded as `encoding` says; the same arrays and values as [`write_vtu`]
/// (Float64 and Int64 where it writes them: a binary file reads back
/// bit-exact too).
pub fn write_vtu_encoded(mesh: &Mesh, encoding: VtkEncoding, out: &mut impl Write) -> std::io::Result<()> {
    if encoding == VtkEncoding::Ascii {
        return write_vtu(mesh, out);
    }
    let (nv, nt) = (mesh.num_vertices(), mesh.num_triangles());
    let zlib = encoding == VtkEncoding::Zlib;
    let mut w = std::io::BufWriter::new(out);
    let array = |w: &mut std::io::BufWriter<_>, kind: &str, name: &str, comps: usize, bytes: Vec<u8>| {
        writeln!(w, r#"<DataArray type="{kind}" Name="{name}" NumberOfComponents="{comps}" format="binary">"#)?;
        writeln!(w, "{}", binary_body(&bytes, zlib)?)?;
        writeln!(w, "</DataArray>")
    };
    let i32s = |values: &mut dyn Iterator<Item = i32>| values.flat_map(i32::to_le_bytes).collect::<Vec<u8>>();
    let compressor = if zlib { r#" compressor="vtkZLibDataCompressor""# } else { "" };
    writeln!(w, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        w,
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64"{compressor}>"#
    )?;
    writeln!(w, "<UnstructuredGrid>")?;
    writeln!(w, r#"<Piece NumberOfPoints="{nv}" NumberOfCells="{nt}">"#)?;
    writeln!(w, "<PointData>")?;
    let parents = i32s(&mut (0..nv as u32).flat_map(|v| mesh.vertex_parents(v)).map(|p| p as i32));
    array(&mut w, "Int32", "vertex_parents", 2, parents)?;
    writeln!(w, "</PointData>")?;
    writeln!(w, r#"<CellData Scalars="region">"#)?;
    array(&mut w, "Int32", "region", 1, i32s(&mut (0..nt as u32).map(|t| mesh.triangle_marker(t))))?;
    array(&mut w, "Int32", "edge_markers", 3, i32s(&mut (0..nt as u32).flat_map(|t| mesh.edge_markers(t))))?;
    array(&mut w, "Int32", "parent", 1, i32s(&mut (0..nt as u32).map(|t| mesh.triangle_parent(t) as i32)))?;
    let q: Vec<TriangleQuality> = (0..nt as u32).map(|t| triangle_quality(&mesh.points(t))).collect();
    for (name, value) in MEASURES {
        // As written to ASCII files (see `write_real`).
        let bytes = q.iter().flat_map(|x| finite(value(x)).to_le_bytes()).collect();
        array(&mut w, "Float64", name, 1, bytes)?;
    }
    writeln!(w, "</CellData>")?;
    writeln!(w, "<Points>")?;
    let xyz = mesh.vertices().iter().flat_map(|p| [p[0], p[1], 0.0]).flat_map(f64::to_le_bytes).collect();
    array(&mut w, "Float64", "Points", 3, xyz)?;
    writeln!(w, "</Points>")?;
    writeln!(w, "<Cells>")?;
    let conn = mesh.triangles().flatten().flat_map(|v| i64::from(v).to_le_bytes()).collect();
    array(&mut w, "Int64", "connectivity", 1, conn)?;
    array(&mut w, "Int64", "offsets", 1, (1..=nt as i64).flat_map(|t| (3 * t).to_le_bytes()).collect())?;
    array(&mut w, "UInt8", "types", 1, vec![5u8; nt])?;
    writeln!(w, "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>")?;
    w.flush()
}

/// Writes `mesh` as a VTK XML UnstructuredGrid (`.vtu`, ASCII): Float64
/// points with z = 0, triangles as cell type 5, and the cell and point data
/// listed in the [module docs](super). Unused vertices are written too
/// (vertex `i` is point `i`). [`write_vtu_encoded`] writes binary data arrays.
pub fn write_vtu(mesh: &Mesh, out: &mut impl Write) -> std::io::Result<()> {
    let (nv, nt) = (mesh.num_vertices(), mesh.num_triangles());
    let mut w = std::io::BufWriter::new(out);
    let array = |w: &mut std::io::BufWriter<_>, kind: &str, name: &str, comps: usize| {
        writeln!(w, r#"<DataArray type="{kind}" Name="{name}" NumberOfComponents="{comps}" format="ascii">"#)
    };
    writeln!(w, r#"<?xml version="1.0"?>"#)?;
    writeln!(w, r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#)?;
    writeln!(w, "<UnstructuredGrid>")?;
    writeln!(w, r#"<Piece NumberOfPoints="{nv}" NumberOfCells="{nt}">"#)?;
    writeln!(w, "<PointData>")?;
    array(&mut w, "Int32", "vertex_parents", 2)?;
    for v in 0..nv as u32 {
        let [a, b] = mesh.vertex_parents(v);
        writeln!(w, "{a} {b}")?;
    }
    writeln!(w, "</DataArray>\n</PointData>")?;
    writeln!(w, r#"<CellData Scalars="region">"#)?;
    array(&mut w, "Int32", "region", 1)?;
    for t in 0..nt as u32 {
        writeln!(w, "{}", mesh.triangle_marker(t))?;
    }
    writeln!(w, "</DataArray>")?;
    array(&mut w, "Int32", "edge_markers", 3)?;
    for t in 0..nt as u32 {
        let m = mesh.edge_markers(t);
        writeln!(w, "{} {} {}", m[0], m[1], m[2])?;
    }
    writeln!(w, "</DataArray>")?;
    array(&mut w, "Int32", "parent", 1)?;
    for t in 0..nt as u32 {
        writeln!(w, "{}", mesh.triangle_parent(t))?;
    }
    writeln!(w, "</DataArray>")?;
    let q: Vec<TriangleQuality> = (0..nt as u32).map(|t| triangle_quality(&mesh.points(t))).collect();
    for (name, value) in MEASURES {
        array(&mut w, "Float64", name, 1)?;
        for x in &q {
            write_real(&mut w, value(x))?;
        }
        writeln!(w, "</DataArray>")?;
    }
    writeln!(w, "</CellData>")?;
    writeln!(w, "<Points>")?;
    array(&mut w, "Float64", "Points", 3)?;
    for p in mesh.vertices() {
        writeln!(w, "{:?} {:?} 0", p[0], p[1])?;
    }
    writeln!(w, "</DataArray>\n</Points>")?;
    writeln!(w, "<Cells>")?;
    array(&mut w, "Int64", "connectivity", 1)?;
    for t in mesh.triangles() {
        writeln!(w, "{} {} {}", t[0], t[1], t[2])?;
    }
    writeln!(w, "</DataArray>")?;
    array(&mut w, "Int64", "offsets", 1)?;
    for t in 1..=nt {
        writeln!(w, "{}", 3 * t)?;
    }
    writeln!(w, "</DataArray>")?;
    array(&mut w, "UInt8", "types", 1)?;
    for _ in 0..nt {
        writeln!(w, "5")?;
    }
    writeln!(w, "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>")?;
    w.flush()
}

/// A `<DataArray>` found in the file.
struct XmlArray<'a> {
    /// The enclosing element: Points, Cells, CellData, PointData.
    parent: String,
    name: String,
    comps: usize,
    /// Byte range of its text and the offset of its tag.
    body: std::ops::Range<usize>,
    tag: usize,
    text: &'a str,
    /// For `format="binary"` or `"appended"`: its type and the file's encoding.
    binary: Option<Binary>,
    /// For `format="appended"`: its offset in `appended`, the raw bytes of
    /// the file's `<AppendedData>`.
    offset: Option<usize>,
    appended: &'a [u8],
}

/// What the reader takes from a data array: from a word of an ASCII array or
/// from a value of a binary one.
trait Value: Sized {
    fn word(w: &str) -> Option<Self>;
    fn num(x: Num) -> Option<Self>;
}

impl Value for f64 {
    fn word(w: &str) -> Option<f64> {
        w.parse().ok()
    }
    fn num(x: Num) -> Option<f64> {
        Some(match x {
            Num::Int(i) => i as f64,
            Num::Real(r) => r,
        })
    }
}

impl Value for i64 {
    fn word(w: &str) -> Option<i64> {
        integer(w)
    }
    fn num(x: Num) -> Option<i64> {
        match x {
            Num::Int(i) => Some(i),
            Num::Real(r) => (r.fract() == 0.0 && r.abs() < 9.0e15).then_some(r as i64),
        }
    }
}

impl Value for u8 {
    fn word(w: &str) -> Option<u8> {
        w.parse().ok()
    }
    fn num(x: Num) -> Option<u8> {
        i64::num(x).and_then(|i| u8::try_from(i).ok())
    }
}

/// Line number of byte `offset`; the end of a file that ends with a newline
/// is on its last line, not on an empty line after it (found by fuzzing).
fn line_at(text: &str, offset: usize) -> usize {
    let offset = offset.min(text.trim_end_matches('\n').len());
    1 + text.as_bytes()[..offset].iter().filter(|&&b| b == b'\n').count()
}

/// `name="value"` pairs of a tag's inside (after its name).
fn attributes(inside: &str) -> Vec<(&str, &str)> {
    let mut out = Vec::new();
    let mut rest = inside;
    while let Some(eq) = rest.find('=') {
        let name = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else { break };
        let Some(end) = after[1..].find(q) else { break };
        out.push((name, &after[1..1 + end]));
        rest = &after[end + 2..];
    }
    out
}

impl<'a> XmlArray<'a> {
    /// The words of the body with their byte offsets in the file.
    fn words(&self) -> impl Iterator<Item = (usize, &'a str)> + 'a {
        let (text, end) = (self.text, self.body.end);
        let bytes = text.as_bytes();
        let mut i = self.body.start;
        std::iter::from_fn(move || {
            while i < end && bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            if i >= end {
                return None;
            }
            let s = i;
            while i < end && !bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            Some((s, &text[s..i]))
        })
    }

    /// The values of a binary array (errors at the line of its tag).
    fn decoded<T: Value>(&self, file: &str, b: &Binary) -> Result<Vec<T>, ReadError> {
        let err =
            |message: String| syntax(file, line_at(self.text, self.tag), format!("DataArray {}: {message}", self.name));
        let nums = match self.offset {
            None => b.decode(&self.text[self.body.clone()]),
            Some(at) => match self.appended.get(at..) {
                Some(raw) if !self.appended.is_empty() => b.decode_raw(raw, false),
                _ => Err(format!("offset {at} is not in the raw <AppendedData> ({} bytes)", self.appended.len())),
            },
        }
        .map_err(err)?;
        nums.into_iter()
            .map(|x| T::num(x).ok_or_else(|| err(format!("value out of range for {}", std::any::type_name::<T>()))))
            .collect()
    }

    /// All the values, however many.
    fn all<T: Value>(&self, file: &str) -> Result<Vec<T>, ReadError> {
        match &self.binary {
            Some(b) => self.decoded(file, b),
            None => self.values(file, self.words().count()),
        }
    }

    /// The values, exactly `n` of them.
    fn values<T: Value>(&self, file: &str, n: usize) -> Result<Vec<T>, ReadError> {
        let err = |offset: usize, message: String| syntax(file, line_at(self.text, offset), message);
        if let Some(b) = &self.binary {
            let v = self.decoded(file, b)?;
            if v.len() != n {
                return Err(err(
                    self.tag,
                    format!("DataArray {}: {} values, the header promises {n}", self.name, v.len()),
                ));
            }
            return Ok(v);
        }
        let parse = T::word;
        let mut out = Vec::with_capacity(cap(n, &self.text[self.body.clone()], 2));
        for (at, word) in self.words() {
            if out.len() == n {
                return Err(err(at, format!("DataArray {}: more than the {n} values the header promises", self.name)));
            }
            out.push(parse(word).ok_or_else(|| err(at, format!("DataArray {}: cannot read {word:?}", self.name)))?);
        }
        if out.len() != n {
            return Err(err(
                self.body.end,
                format!("DataArray {}: {} values, the header promises {n}", self.name, out.len()),
            ));
        }
        Ok(out)
    }

    /// The line of each value whose index is in `at` (increasing); for a
    /// binary array, the line of its tag.
    fn lines_of(&self, at: &[usize]) -> Vec<usize> {
        if self.binary.is_some() {
            return vec![line_at(self.text, self.tag); at.len()];
        }
        let mut out = Vec::with_capacity(at.len());
        let (mut line, mut last) = (line_at(self.text, self.body.start), self.body.start);
        let bytes = self.text.as_bytes();
        for (k, (off, _)) in self.words().enumerate() {
            line += bytes[last..off].iter().filter(|&&b| b == b'\n').count();
            last = off;
            while out.len() < at.len() && at[out.len()] == k {
                out.push(line);
            }
            if out.len() == at.len() {
                break;
            }
        }
        out.resize(at.len(), line);
        out
    }
}

/// Reads a VTK XML UnstructuredGrid file (`.vtu`, one piece; data arrays in
/// ASCII or inline binary, base64 encoded, raw or zlib-compressed, with a
/// UInt32 or UInt64 header, either byte order; other compressors are
/// refused with a message, and so is appended data, which is not text:
/// [`crate::formats::read_file`] reads raw appended data from the file's bytes);
/// `file` names it in errors. Vertex `i` is point `i`; triangle `t` is the
/// `t`-th triangle cell.
pub fn read_vtu(file: &str, text: &str) -> Result<VtkMesh, ReadError> {
    assemble(file, scan_vtu(file, text)?)
}

/// The points, cells and cell arrays of a `.vtu` file, as [`read_vtu`] reads them.
fn scan_vtu(file: &str, text: &str) -> Result<Grid, ReadError> {
    scan(file, text, &[])
}

/// [`read_vtu`] of a file's bytes, which may end in raw appended data (the
/// way VTK's writer and ParaView save by default).
pub(crate) fn read_vtu_bytes(file: &str, bytes: &[u8]) -> Result<VtkMesh, ReadError> {
    assemble(file, scan_vtu_bytes(file, bytes)?)
}

/// [`scan_vtu`] of a file's bytes: the XML, and the raw bytes between
/// `<AppendedData encoding="raw">`'s `_` and `</AppendedData>`, which the
/// `format="appended"` data arrays point into by their `offset`.
pub(crate) fn scan_vtu_bytes(file: &str, bytes: &[u8]) -> Result<Grid, ReadError> {
    let find = |what: &[u8], from: usize| bytes[from..].windows(what.len()).position(|w| w == what).map(|i| from + i);
    // Outside the raw appended data the file is XML text: a byte that is
    // not UTF-8 is a fault of the file, on the line it is on.
    fn utf8<'b>(file: &str, b: &'b [u8]) -> Result<&'b str, ReadError> {
        std::str::from_utf8(b).map_err(|e| {
            let line = 1 + b[..e.valid_up_to()].iter().filter(|&&c| c == b'\n').count();
            syntax(file, line, format!("not UTF-8 text ({e})"))
        })
    }
    let Some(open) = find(b"<AppendedData", 0) else { return scan_vtu(file, utf8(file, bytes)?) };
    let start = find(b"_", open).map_or(bytes.len(), |u| u + 1);
    let close = bytes.windows(15).rposition(|w| w == b"</AppendedData>").filter(|&c| c >= start);
    let close = close.ok_or_else(|| {
        let line = line_at(&String::from_utf8_lossy(bytes), open);
        syntax(file, line, "<AppendedData> has no _ and </AppendedData>".into())
    })?;
    let text = format!("{}\n{}", utf8(file, &bytes[..start - 1])?, utf8(file, &bytes[close..])?);
    scan(file, &text, &bytes[start..close])
}

/// [`scan_vtu`] with `appended`, the raw appended data.
fn scan(file: &str, text: &str, appended: &[u8]) -> Result<Grid, ReadError> {
    let err = |offset: usize, message: String| syntax(file, line_at(text, offset), message);
    let mut stack: Vec<String> = Vec::new();
    let mut arrays: Vec<XmlArray> = Vec::new();
    let mut piece: Option<(usize, usize, usize)> = None;
    let mut seen_root = false;
    let mut pos = 0;
    let mut open_array: Option<XmlArray> = None;
    let mut body_done = false;
    // From <VTKFile>: UInt64 headers, zlib, big-endian.
    let mut encoding = (false, false, false);
    while let Some(k) = text[pos..].find('<') {
        let at = pos + k;
        let rest = &text[at..];
        if rest.starts_with("<!--") {
            let end = rest.find("-->").ok_or_else(|| err(at, "comment without -->".into()))?;
            pos = at + end + 3;
            continue;
        }
        if rest.starts_with("<?") || rest.starts_with("<!") {
            let end = rest.find('>').ok_or_else(|| err(at, "unterminated declaration".into()))?;
            pos = at + end + 1;
            continue;
        }
        let end = rest.find('>').ok_or_else(|| err(at, "tag without >".into()))?;
        let tag = &rest[1..end];
        pos = at + end + 1;
        if let Some(name) = tag.strip_prefix('/') {
            let name = name.trim();
            match stack.pop() {
                Some(open) if open == name => {}
                Some(open) => return Err(err(at, format!("</{name}> closes <{open}>"))),
                None => return Err(err(at, format!("</{name}> without an opening tag"))),
            }
            if name == "DataArray" && stack.last().map(String::as_str) != Some("DataArray") {
                if let Some(mut a) = open_array.take() {
                    if !body_done {
                        a.body.end = at;
                    }
                    arrays.push(a);
                }
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let name_end = tag.find(|c: char| c.is_ascii_whitespace()).unwrap_or(tag.len());
        let (name, attrs) = (&tag[..name_end], attributes(&tag[name_end..]));
        let get = |key: &str| attrs.iter().find(|a| a.0 == key).map(|a| a.1);
        if !seen_root {
            if name != "VTKFile" {
                return Err(err(at, format!("not a VTK XML file: expected <VTKFile>, found <{name}>")));
            }
            if get("type") != Some("UnstructuredGrid") {
                return Err(err(at, format!("VTKFile type {:?}: only UnstructuredGrid (.vtu) is read", get("type"))));
            }
            let header64 = match get("header_type") {
                None | Some("UInt32") => false,
                Some("UInt64") => true,
                Some(h) => return Err(err(at, format!("header_type {h:?}: expected UInt32 or UInt64"))),
            };
            let zlib = match get("compressor") {
                None | Some("") => false,
                Some("vtkZLibDataCompressor") => true,
                Some(c) => return Err(err(at, format!("compressor {c:?}: only vtkZLibDataCompressor is read"))),
            };
            let big_endian = match get("byte_order") {
                None | Some("LittleEndian") => false,
                Some("BigEndian") => true,
                Some(b) => return Err(err(at, format!("byte_order {b:?}: expected LittleEndian or BigEndian"))),
            };
            encoding = (header64, zlib, big_endian);
            seen_root = true;
        }
        if let Some(a) = open_array.as_mut() {
            // Children of a DataArray (VTK's <InformationKey>) end its data.
            if !body_done {
                a.body.end = at;
                body_done = true;
            }
            if !self_closing {
                stack.push(name.to_string());
            }
            continue;
        }
        match name {
            "Piece" => {
                if piece.is_some() {
                    return Err(err(at, "a second <Piece>: only single-piece files are read".into()));
                }
                let count = |key: &str| -> Result<usize, ReadError> {
                    let v = get(key).ok_or_else(|| err(at, format!("<Piece> without {key}")))?;
                    v.trim().parse().map_err(|_| err(at, format!("{key}={v:?}: not a count")))
                };
                piece = Some((count("NumberOfPoints")?, count("NumberOfCells")?, at));
            }
            "DataArray" => {
                let format = get("format").unwrap_or("ascii");
                let binary = match format {
                    "ascii" => None,
                    "binary" | "appended" => {
                        let kind = get("type").ok_or_else(|| err(at, "binary DataArray without a type".into()))?;
                        let (header64, zlib, big_endian) = encoding;
                        Some(Binary { kind: kind.to_string(), header64, zlib, big_endian })
                    }
                    format => {
                        return Err(err(
                            at,
                            format!(
                                "DataArray format=\"{format}\": only ascii, binary (inline base64) and appended \
                                 (raw) data arrays are read"
                            ),
                        ))
                    }
                };
                let comps = match get("NumberOfComponents") {
                    None => 1,
                    Some(c) => c.trim().parse().map_err(|_| err(at, format!("NumberOfComponents={c:?}")))?,
                };
                let a = XmlArray {
                    parent: stack.last().cloned().unwrap_or_default(),
                    name: get("Name").or(stack.last().map(String::as_str)).unwrap_or("").to_string(),
                    comps,
                    // The end is set at the first child or the closing tag.
                    body: pos..pos,
                    tag: at,
                    text,
                    binary,
                    offset: match (format, get("offset")) {
                        ("appended", Some(o)) => {
                            Some(o.trim().parse().map_err(|_| err(at, format!("offset={o:?}: not a count")))?)
                        }
                        ("appended", None) => return Err(err(at, "appended DataArray without an offset".into())),
                        _ => None,
                    },
                    appended,
                };
                if self_closing {
                    arrays.push(a);
                } else {
                    open_array = Some(a);
                    body_done = false;
                }
            }
            "AppendedData" if get("encoding") != Some("raw") => {
                return Err(err(at, "appended data not raw (base64) is not read: write the file as ASCII".into()))
            }
            _ => {}
        }
        if !self_closing {
            stack.push(name.to_string());
        }
    }
    if !seen_root {
        return Err(err(0, "not a VTK XML file: no <VTKFile>".into()));
    }
    if let Some(open) = stack.last() {
        return Err(err(text.len(), format!("file ends inside <{open}>")));
    }
    let (np, nc, piece_at) = piece.ok_or_else(|| err(text.len(), "no <Piece>".into()))?;
    let find = |parent: &str, name: Option<&str>| {
        arrays.iter().find(|a| a.parent == parent && name.map_or(true, |n| a.name == n))
    };
    let points = find("Points", None).ok_or_else(|| err(piece_at, "no <Points> DataArray".into()))?;
    if points.comps != 3 {
        return Err(err(points.tag, format!("points have {} components, expected 3", points.comps)));
    }
    let xyz: Vec<f64> = points.values(file, times(file, line_at(text, piece_at), 3, np, "NumberOfPoints")?)?;
    let cell =
        |name: &str| find("Cells", Some(name)).ok_or_else(|| err(piece_at, format!("no Cells DataArray {name}")));
    let (conn, offs, types) = (cell("connectivity")?, cell("offsets")?, cell("types")?);
    let offsets: Vec<i64> = offs.values(file, nc)?;
    let kinds: Vec<u8> = types.values(file, nc)?;
    let mut start = Vec::with_capacity(nc);
    let mut prev = 0i64;
    for (c, &o) in offsets.iter().enumerate() {
        if o < prev {
            let line = offs.lines_of(&[c])[0];
            return Err(syntax(file, line, format!("offset {o} of cell {c} is below the one before it ({prev})")));
        }
        start.push(prev as usize);
        prev = o;
    }
    let corners: Vec<i64> = conn.all(file)?;
    let (total, found) = (prev as u64, corners.len());
    if total != found as u64 {
        let line = offs.lines_of(&[nc.saturating_sub(1)])[0];
        return Err(syntax(
            file,
            line,
            format!("the offsets end at {total}, the connectivity array has {found} values"),
        ));
    }
    let line = conn.lines_of(&start);
    let cells = Cells { kind: kinds, start, corners, line };
    let mut cd = CellArrays::default();
    for a in arrays.iter().filter(|a| a.parent == "CellData") {
        let slot = match (a.name.as_str(), a.comps) {
            ("region", 1) => &mut cd.region,
            ("edge_markers", 3) => &mut cd.edge_markers,
            _ => continue,
        };
        *slot = Some((a.values(file, times(file, line_at(text, a.tag), a.comps, nc, &a.name)?)?, line_at(text, a.tag)));
    }
    Ok(Grid { xyz, cells, arrays: cd })
}
