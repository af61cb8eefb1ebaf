//! VTK files: the XML `.vtu` format (UnstructuredGrid) written by
//! [`write_vtu`] (ASCII) or [`write_vtu_encoded`] (ASCII, base64 binary or
//! zlib-compressed binary, [`VtkEncoding`]) and read by [`read_vtu`] (all
//! three); the legacy `.vtk` format read by
//! [`read_vtk`] (`POLYDATA` or `UNSTRUCTURED_GRID`, ASCII, the 3.0/4.x cell
//! layout and the 5.1 `OFFSETS`/`CONNECTIVITY` layout VTK 9 writes) and
//! written by [`write_vtk`] (`POLYDATA`).
//!
//! Cell data lepp writes: `region` (the triangle marker), `edge_markers`
//! (3 components: the marker of the edge opposite corner 0, 1, 2), `parent`
//! (0-based, see [`Mesh::triangle_parent`]) and the measures of
//! [`crate::quality::triangle_quality`] (`min_angle`, `max_angle` in
//! degrees, `aspect_ratio`, `radius_ratio`, `edge_ratio`, `shape`,
//! `scaled_jacobian`, `area`: vtkMeshQuality's definitions; the legacy file
//! has the first four). Point data: `vertex_parents` (2 components, see
//! [`Mesh::vertex_parents`]). Numbers are written in the
//! shortest form that reads back exactly, so a written mesh reads back
//! bit-exact.
//!
//! The readers keep the triangles (VTK cell type 5, or 3-point polygons),
//! skip vertex and line cells (counted in [`VtkMesh::skipped_cells`]), and
//! take triangle markers from a cell array named `region` and edge markers
//! from a 3-component cell array named `edge_markers` when the file has
//! them; z is ignored. Errors name the file and line
//! ([`ReadError::Syntax`]); faults of the mesh itself (zero area, overlaps)
//! come as [`ReadError::Mesh`]. Counts in headers are never trusted for
//! allocation: reservations are capped by the length of the input.

use super::tokens::{syntax, Tokens};
use super::ReadError;
use crate::mesh::Mesh;
use crate::quality::{triangle_quality, TriangleQuality};
use std::io::Write;

/// A mesh read from a VTK file.
pub struct VtkMesh {
    pub mesh: Mesh,
    /// Vertex and line cells that were skipped.
    pub skipped_cells: usize,
}

type Measure = fn(&TriangleQuality) -> f64;

/// The per-triangle measures written as cell data, with their array names.
const MEASURES: [(&str, Measure); 8] = [
    ("min_angle", |q| q.min_angle),
    ("max_angle", |q| q.max_angle),
    ("aspect_ratio", |q| q.aspect_ratio),
    ("radius_ratio", |q| q.radius_ratio),
    ("edge_ratio", |q| q.edge_ratio),
    ("shape", |q| q.shape),
    ("scaled_jacobian", |q| q.scaled_jacobian),
    ("area", |q| q.area),
];

/// The shortest decimal that reads back exactly; a non-finite measure (a
/// triangle too flat for floating point) as the largest finite double, which
/// VTK's ASCII parser accepts where it rejects `inf`.
fn write_real(w: &mut impl Write, x: f64) -> std::io::Result<()> {
    let x = if x.is_nan() { 0.0 } else { x.clamp(f64::MIN, f64::MAX) };
    writeln!(w, "{x:?}")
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

/// The size of the blocks VTK's zlib compressor cuts an array into.
const ZLIB_BLOCK: usize = 1 << 15;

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
        let finite = |x: f64| if x.is_nan() { 0.0 } else { x.clamp(f64::MIN, f64::MAX) };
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

/// The text of a binary data array: base64 of a UInt64 byte count and the
/// bytes; with `zlib`, base64 of VTK's block header, then base64 of the
/// compressed blocks (two streams, as VTK writes them).
fn binary_body(bytes: &[u8], zlib: bool) -> std::io::Result<String> {
    if !zlib {
        let mut all = (bytes.len() as u64).to_le_bytes().to_vec();
        all.extend_from_slice(bytes);
        return Ok(base64(&all));
    }
    let blocks: Vec<&[u8]> = bytes.chunks(ZLIB_BLOCK).collect();
    let mut header = vec![blocks.len() as u64, ZLIB_BLOCK as u64, (bytes.len() % ZLIB_BLOCK) as u64];
    let mut data = Vec::new();
    for b in &blocks {
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(b)?;
        let c = z.finish()?;
        header.push(c.len() as u64);
        data.extend_from_slice(&c);
    }
    let header: Vec<u8> = header.iter().flat_map(|h| h.to_le_bytes()).collect();
    Ok(base64(&header) + &base64(&data))
}

const BASE64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with `=` padding.
fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n =
            (u32::from(c[0]) << 16) | (u32::from(*c.get(1).unwrap_or(&0)) << 8) | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                out.push(BASE64[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decodes base64 text, white space ignored, in groups of four characters,
/// each of which may end in padding: so two streams written one after the
/// other (VTK's header and data) decode as their bytes one after the other.
fn unbase64(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let mut group = [0u8; 4];
    let mut k = 0;
    for (at, c) in text.bytes().enumerate().filter(|(_, c)| !c.is_ascii_whitespace()) {
        group[k] = c;
        k += 1;
        if k < 4 {
            continue;
        }
        k = 0;
        let pad = group.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 {
            return Err(format!("not base64 at character {at}"));
        }
        let mut n = 0u32;
        for &c in &group[..4 - pad] {
            let v = match c {
                b'A'..=b'Z' => c - b'A',
                b'a'..=b'z' => c - b'a' + 26,
                b'0'..=b'9' => c - b'0' + 52,
                b'+' => 62,
                b'/' => 63,
                _ => return Err(format!("not base64: {:?} at character {at}", c as char)),
            };
            n = (n << 6) | u32::from(v);
        }
        n <<= 6 * pad as u32;
        out.extend_from_slice(&n.to_be_bytes()[1..4 - pad]);
    }
    if k != 0 {
        return Err(format!("base64 text ends in a partial group of {k} characters"));
    }
    Ok(out)
}

/// Writes `mesh` as a VTK XML UnstructuredGrid (`.vtu`, ASCII): Float64
/// points with z = 0, triangles as cell type 5, and the cell and point data
/// listed in the [module docs](self). Unused vertices are written too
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

/// Writes `mesh` as a legacy VTK file (ASCII, version 3.0, `POLYDATA`: read
/// it with `vtkPolyDataReader` or open it in ParaView): the vertices (z = 0)
/// and the triangles as `POLYGONS`; cell data `region`, `parent` and the
/// first four measures (`min_angle`, `max_angle`, `aspect_ratio`,
/// `radius_ratio`: vtkMeshQuality's `MinAngle`, `MaxAngle`, `AspectRatio`,
/// `RadiusRatio`) as `SCALARS`, then the cell array `edge_markers`
/// (3 components) and the point array `vertex_parents` (2 components) as
/// `FIELD` data, so that [`read_vtk`] gets the edge markers back. Unused
/// vertices are written too (vertex `i` is point `i`).
pub fn write_vtk(mesh: &Mesh, out: &mut impl Write) -> std::io::Result<()> {
    let (nv, nt) = (mesh.num_vertices(), mesh.num_triangles());
    let mut w = std::io::BufWriter::new(out);
    writeln!(w, "# vtk DataFile Version 3.0")?;
    writeln!(w, "lepp mesh: {nv} vertices, {nt} triangles")?;
    writeln!(w, "ASCII")?;
    writeln!(w, "DATASET POLYDATA")?;
    writeln!(w, "POINTS {nv} double")?;
    for p in mesh.vertices() {
        writeln!(w, "{:e} {:e} 0", p[0], p[1])?;
    }
    writeln!(w, "POLYGONS {nt} {}", 4 * nt)?;
    for t in mesh.triangles() {
        writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?;
    }
    writeln!(w, "CELL_DATA {nt}")?;
    let ints: [(&str, &dyn Fn(u32) -> i64); 2] =
        [("region", &|t| i64::from(mesh.triangle_marker(t))), ("parent", &|t| i64::from(mesh.triangle_parent(t)))];
    for (name, value) in ints {
        writeln!(w, "SCALARS {name} int 1\nLOOKUP_TABLE default")?;
        for t in 0..nt as u32 {
            writeln!(w, "{}", value(t))?;
        }
    }
    let q: Vec<TriangleQuality> = (0..nt as u32).map(|t| triangle_quality(&mesh.points(t))).collect();
    // The first four measures in `{:e}` form, as legacy files have always had
    // them (the `.vtu` has all eight).
    for (name, value) in &MEASURES[..4] {
        writeln!(w, "SCALARS {name} double 1\nLOOKUP_TABLE default")?;
        for x in &q {
            writeln!(w, "{:e}", value(x))?;
        }
    }
    writeln!(w, "FIELD FieldData 1\nedge_markers 3 {nt} int")?;
    for t in 0..nt as u32 {
        let m = mesh.edge_markers(t);
        writeln!(w, "{} {} {}", m[0], m[1], m[2])?;
    }
    writeln!(w, "POINT_DATA {nv}\nFIELD FieldData 1\nvertex_parents 2 {nv} int")?;
    for v in 0..nv as u32 {
        let [a, b] = mesh.vertex_parents(v);
        writeln!(w, "{a} {b}")?;
    }
    w.flush()
}

/// Capacity for `n` items of at least `bytes_each` bytes of `text`: never
/// more than the text could hold, whatever a header claims.
fn cap(n: usize, text: &str, bytes_each: usize) -> usize {
    n.min(text.len() / bytes_each.max(1) + 1)
}

/// `a * b`, or an error at `line` when it overflows.
fn times(file: &str, line: usize, a: usize, b: usize, what: &str) -> Result<usize, ReadError> {
    a.checked_mul(b).ok_or_else(|| syntax(file, line, format!("{what}: {a} x {b} overflows")))
}

/// Cells before they become triangles: VTK cell type (5 triangle, 7 polygon),
/// corner indices, and the line that gave them (for errors).
struct Cells {
    kind: Vec<u8>,
    start: Vec<usize>,
    corners: Vec<i64>,
    line: Vec<usize>,
}

/// Cell arrays that lepp reads back.
#[derive(Default)]
struct CellArrays {
    region: Option<(Vec<i64>, usize)>,
    edge_markers: Option<(Vec<i64>, usize)>,
}

/// The mesh from points, cells (triangles kept, vertices and lines skipped,
/// anything else an error) and the cell arrays.
fn assemble(file: &str, xy: Vec<f64>, cells: &Cells, arrays: CellArrays) -> Result<VtkMesh, ReadError> {
    let syntax = |line: usize, message: String| syntax(file, line, message);
    let np = xy.len() / 2;
    let n = cells.kind.len();
    let mut tri: Vec<i32> = Vec::with_capacity(3 * n);
    let mut keep: Vec<usize> = Vec::with_capacity(n);
    let mut skipped = 0;
    for c in 0..n {
        let end = if c + 1 < n { cells.start[c + 1] } else { cells.corners.len() };
        let corners = &cells.corners[cells.start[c]..end];
        match cells.kind[c] {
            1..=4 => {
                skipped += 1;
                continue;
            }
            5 | 7 if corners.len() == 3 => {}
            5 | 7 => {
                return Err(syntax(
                    cells.line[c],
                    format!("cell {c} has {} points: only triangles are read", corners.len()),
                ))
            }
            k => return Err(syntax(cells.line[c], format!("cell {c} has VTK cell type {k}: only triangles are read"))),
        }
        for &v in corners {
            if v < 0 || v as u64 >= np as u64 {
                return Err(syntax(
                    cells.line[c],
                    format!("cell {c}: point index {v} out of range (the file has {np} points)"),
                ));
            }
            tri.push(v as i32);
        }
        keep.push(c);
    }
    let mut mesh =
        Mesh::from_numbered(xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect(), &tri, 0).map_err(ReadError::Mesh)?;
    // Clockwise input is stored with corners 1 and 2 swapped; the edge
    // markers (opposite corners 1 and 2) must follow.
    let swapped: Vec<bool> = (0..keep.len()).map(|t| mesh.triangle(t as u32)[1] as i32 != tri[3 * t + 1]).collect();
    let marker = |v: i64, line: usize, what: &str| {
        i32::try_from(v).map_err(|_| syntax(line, format!("{what} {v} does not fit in 32 bits")))
    };
    if let Some((values, line)) = arrays.region {
        if values.len() != n {
            return Err(syntax(line, format!("cell array region has {} values for {n} cells", values.len())));
        }
        let m: Vec<i32> = keep.iter().map(|&c| marker(values[c], line, "region")).collect::<Result<_, _>>()?;
        mesh.set_triangle_markers(&m).map_err(ReadError::Mesh)?;
    }
    if let Some((values, line)) = arrays.edge_markers {
        if values.len() != 3 * n {
            return Err(syntax(line, format!("cell array edge_markers has {} values for {n} cells", values.len() / 3)));
        }
        let mut m = Vec::with_capacity(keep.len());
        for (t, &c) in keep.iter().enumerate() {
            let mut e = [0i32; 3];
            for (i, x) in e.iter_mut().enumerate() {
                *x = marker(values[3 * c + i], line, "edge marker")?;
            }
            if swapped[t] {
                e.swap(1, 2);
            }
            m.push(e);
        }
        mesh.set_edge_markers(&m).map_err(ReadError::Mesh)?;
    }
    Ok(VtkMesh { mesh, skipped_cells: skipped })
}

/// An integer value, also from a float-typed array if it is integral.
fn integer(word: &str) -> Option<i64> {
    word.parse::<i64>().ok().or_else(|| {
        let x: f64 = word.parse().ok()?;
        (x.fract() == 0.0 && x.abs() < 9.0e15).then_some(x as i64)
    })
}

// ---------------------------------------------------------------------------
// Legacy .vtk

/// The next word, an integer.
fn int(w: &mut Tokens, what: &str) -> Result<(usize, i64), ReadError> {
    let (l, x) = w.word(what)?;
    integer(x).map(|n| (l, n)).ok_or_else(|| w.error(l, format!("{what}: cannot read {x:?} as an integer")))
}

/// `n` integers (reserving no more than the text can hold).
fn ints(w: &mut Tokens, n: usize, what: &str, text: &str) -> Result<(Vec<i64>, Vec<usize>), ReadError> {
    let mut v = Vec::with_capacity(cap(n, text, 2));
    let mut lines = Vec::with_capacity(cap(n, text, 2));
    for _ in 0..n {
        let (l, x) = int(w, what)?;
        v.push(x);
        lines.push(l);
    }
    Ok((v, lines))
}

/// Reads a legacy VTK file (ASCII; `POLYDATA` with triangles as `POLYGONS`,
/// or `UNSTRUCTURED_GRID` with triangles of cell type 5); `file` names it in
/// errors. Vertex `i` is point `i`; triangle `t` is the `t`-th triangle cell.
pub fn read_vtk(file: &str, text: &str) -> Result<VtkMesh, ReadError> {
    let syntax = |line: usize, message: String| syntax(file, line, message);
    let mut head = text.lines();
    let first = head.next().unwrap_or("");
    if !first.trim_start().starts_with("# vtk DataFile Version") {
        return Err(syntax(1, format!("not a legacy VTK file: expected \"# vtk DataFile Version\", found {first:?}")));
    }
    let _title = head.next().ok_or_else(|| syntax(1, "file ends after the first line, expected a title".into()))?;
    let format = head.next().ok_or_else(|| syntax(2, "file ends after the title, expected ASCII".into()))?.trim();
    if format.eq_ignore_ascii_case("binary") {
        return Err(syntax(3, "binary legacy VTK files are not read: write them as ASCII".into()));
    }
    if !format.eq_ignore_ascii_case("ascii") {
        return Err(syntax(3, format!("expected ASCII, found {format:?}")));
    }
    let mut w = Tokens::new(file, text);
    w.skip_lines(3);
    let mut dataset: Option<(usize, String)> = None;
    let mut xy: Option<Vec<f64>> = None;
    // POLYDATA blocks by kind (vertices, lines, polygons, strips); CELLS and CELL_TYPES.
    let mut blocks: [Option<CellBlock>; 4] = Default::default();
    let mut cells: Option<CellBlock> = None;
    let mut types: Option<(Vec<i64>, Vec<usize>, usize)> = None;
    let mut arrays = CellArrays::default();
    // The section attributes belong to: (is cell data, count, line).
    let mut section: Option<(bool, usize, usize)> = None;
    while let Some((l, key)) = w.next_word() {
        let upper = key.to_ascii_uppercase();
        if dataset.is_none() && upper != "DATASET" && upper != "FIELD" {
            return Err(syntax(l, format!("expected DATASET, found {key:?}")));
        }
        match upper.as_str() {
            "DATASET" => {
                let (_, kind) = w.word("a dataset type")?;
                let kind = kind.to_ascii_uppercase();
                if kind != "POLYDATA" && kind != "UNSTRUCTURED_GRID" {
                    return Err(syntax(l, format!("DATASET {kind}: only POLYDATA and UNSTRUCTURED_GRID are read")));
                }
                dataset = Some((l, kind));
            }
            "POINTS" => {
                let (_, n) = w.count("the number of points")?;
                w.word("the point data type")?;
                let mut v = Vec::with_capacity(cap(n, text, 6).saturating_mul(2));
                for k in 0..times(file, l, 3, n, "POINTS")? {
                    let (lx, x) = w.next_word().ok_or_else(|| {
                        syntax(
                            w.line(),
                            format!("POINTS (line {l}) promises {n} points, the file ends after {}", k / 3),
                        )
                    })?;
                    let x: f64 = x.parse().map_err(|_| {
                        let read = k / 3;
                        syntax(lx, format!("point coordinate: cannot read {x:?} (POINTS, line {l}, promises {n} points; {read} read)"))
                    })?;
                    if k % 3 != 2 {
                        v.push(x);
                    }
                }
                xy = Some(v);
            }
            "VERTICES" | "LINES" | "POLYGONS" | "TRIANGLE_STRIPS" | "CELLS" => {
                let (_, a) = w.count("the number of cells")?;
                let (_, b) = w.count("the size of the cell list")?;
                let block = read_cells(&mut w, text, a, b, l)?;
                let slot = match upper.as_str() {
                    "VERTICES" => &mut blocks[0],
                    "LINES" => &mut blocks[1],
                    "POLYGONS" => &mut blocks[2],
                    "TRIANGLE_STRIPS" => &mut blocks[3],
                    _ => &mut cells,
                };
                *slot = Some(block);
            }
            "CELL_TYPES" => {
                let (_, n) = w.count("the number of cell types")?;
                let (v, lines) = ints(&mut w, n, "cell type", text)?;
                types = Some((v, lines, l));
            }
            "CELL_DATA" | "POINT_DATA" => {
                let (_, n) = w.count("the number of values")?;
                section = Some((upper == "CELL_DATA", n, l));
            }
            "SCALARS"
            | "VECTORS"
            | "NORMALS"
            | "TENSORS"
            | "TEXTURE_COORDINATES"
            | "COLOR_SCALARS"
            | "GLOBAL_IDS"
            | "PEDIGREE_IDS"
            | "LOOKUP_TABLE" => {
                let Some((is_cell, n, _)) = section else {
                    return Err(syntax(l, format!("{key} before CELL_DATA or POINT_DATA")));
                };
                let (_, name) = w.word("an array name")?;
                let comps = match upper.as_str() {
                    "SCALARS" => {
                        w.word("a data type")?;
                        // The optional component count (same line), then the
                        // LOOKUP_TABLE line (VTK requires it; lepp does not).
                        let mut comps = 1;
                        if let Some((lc, c)) = w.peek_word() {
                            if lc == l && c.parse::<usize>().is_ok_and(|k| (1..=4).contains(&k)) {
                                comps = w.count("the number of components")?.1;
                            }
                        }
                        if w.peek_word().is_some_and(|(_, t)| t.eq_ignore_ascii_case("LOOKUP_TABLE")) {
                            w.next_word();
                            w.word("a lookup table name")?;
                        }
                        comps
                    }
                    "VECTORS" | "NORMALS" => {
                        w.word("a data type")?;
                        3
                    }
                    "TENSORS" => {
                        w.word("a data type")?;
                        9
                    }
                    "TEXTURE_COORDINATES" => {
                        let (_, d) = w.count("the texture dimension")?;
                        w.word("a data type")?;
                        d.min(3)
                    }
                    "COLOR_SCALARS" => w.count("the number of colour components")?.1.min(4),
                    "LOOKUP_TABLE" => {
                        // A lookup table's own data: size RGBA entries.
                        let (_, size) = w.count("the lookup table size")?;
                        w.skip(times(file, l, 4, size, "lookup table")?, "lookup table entries")?;
                        continue;
                    }
                    _ => {
                        w.word("a data type")?;
                        1
                    }
                };
                attribute(&mut w, text, is_cell, name, comps, n, l, &mut arrays)?;
            }
            "FIELD" => {
                w.word("a field name")?;
                let (_, k) = w.count("the number of arrays")?;
                for _ in 0..k {
                    // VTK 9 follows an array's values with its METADATA block.
                    while w.peek_word().is_some_and(|(_, m)| m.eq_ignore_ascii_case("METADATA")) {
                        w.next_word();
                        w.skip_block();
                    }
                    let (la, name) = w.word("an array name")?;
                    if name == "NULL_ARRAY" {
                        continue;
                    }
                    let (_, comps) = w.count("the number of components")?;
                    let (_, tuples) = w.count("the number of tuples")?;
                    w.word("a data type")?;
                    let is_cell = section.is_some_and(|s| s.0) && dataset.is_some();
                    attribute(&mut w, text, is_cell, name, comps, tuples, la, &mut arrays)?;
                }
            }
            "METADATA" => w.skip_block(),
            _ => return Err(syntax(l, format!("unknown keyword {key:?}"))),
        }
    }
    let Some((dl, kind)) = dataset else { return Err(syntax(w.line(), "no DATASET in the file".into())) };
    let xy = xy.ok_or_else(|| syntax(dl, "no POINTS".into()))?;
    let mut all = Cells { kind: Vec::new(), start: Vec::new(), corners: Vec::new(), line: Vec::new() };
    fn append(all: &mut Cells, (start, corners, lines): CellBlock, kind: &dyn Fn(usize) -> u8) {
        let base = all.corners.len();
        for (c, s) in start.into_iter().enumerate() {
            all.kind.push(kind(c));
            all.start.push(base + s);
            all.line.push(lines[c]);
        }
        all.corners.extend(corners);
    }
    if kind == "POLYDATA" {
        if cells.is_some() || types.is_some() {
            return Err(syntax(dl, "CELLS and CELL_TYPES belong to an UNSTRUCTURED_GRID, not POLYDATA".into()));
        }
        for (k, code) in [1u8, 3, 7, 6].into_iter().enumerate() {
            if let Some(b) = blocks[k].take() {
                append(&mut all, b, &|_| code);
            }
        }
    } else {
        if blocks.iter().any(Option::is_some) {
            return Err(syntax(dl, "VERTICES, LINES, POLYGONS belong to POLYDATA, not an UNSTRUCTURED_GRID".into()));
        }
        let c = cells.ok_or_else(|| syntax(dl, "no CELLS".into()))?;
        let (t, tl, tline) = types.ok_or_else(|| syntax(dl, "no CELL_TYPES".into()))?;
        if t.len() != c.0.len() {
            return Err(syntax(tline, format!("{} cell types for {} cells", t.len(), c.0.len())));
        }
        for (k, &x) in t.iter().enumerate() {
            if !(0..=255).contains(&x) {
                return Err(syntax(tl[k], format!("cell type {x}")));
            }
        }
        append(&mut all, c, &|k| t[k] as u8);
    }
    if let Some((true, n, l)) = section.filter(|s| s.0) {
        if n != all.kind.len() && (arrays.region.is_some() || arrays.edge_markers.is_some()) {
            return Err(syntax(l, format!("CELL_DATA {n} for {} cells", all.kind.len())));
        }
    }
    assemble(file, xy, &all, arrays)
}

/// Cell starts in the corner list, corners, and the line of each cell.
type CellBlock = (Vec<usize>, Vec<i64>, Vec<usize>);

/// A cell list: `a` cells in `b` integers (`k i1 .. ik` each), or VTK 5.1's
/// `a` offsets and `b` connectivity entries in `OFFSETS`/`CONNECTIVITY`.
/// Returns each cell's start in the corner list, the corners, and each cell's line.
fn read_cells(w: &mut Tokens, text: &str, a: usize, b: usize, line: usize) -> Result<CellBlock, ReadError> {
    if w.peek_word().is_some_and(|(_, k)| k.eq_ignore_ascii_case("OFFSETS")) {
        w.next_word();
        w.word("the offsets type")?;
        let (offsets, olines) = ints(w, a, "offset", text)?;
        let (lc, k) = w.word("CONNECTIVITY")?;
        if !k.eq_ignore_ascii_case("CONNECTIVITY") {
            return Err(w.error(lc, format!("expected CONNECTIVITY, found {k:?}")));
        }
        w.word("the connectivity type")?;
        let (corners, clines) = ints(w, b, "point index", text)?;
        if offsets.first().is_some_and(|&o| o != 0) || offsets.last().is_some_and(|&o| o as u64 != b as u64) {
            return Err(w.error(line, format!("offsets must run from 0 to {b}")));
        }
        let mut start = Vec::with_capacity(offsets.len().saturating_sub(1));
        let mut lines = Vec::with_capacity(start.capacity());
        for k in 0..offsets.len().saturating_sub(1) {
            if offsets[k + 1] < offsets[k] {
                return Err(w.error(olines[k + 1], format!("offset {} is below the one before it", offsets[k + 1])));
            }
            start.push(offsets[k] as usize);
            lines.push(clines.get(offsets[k] as usize).copied().unwrap_or(olines[k]));
        }
        return Ok((start, corners, lines));
    }
    let mut start = Vec::with_capacity(cap(a, text, 2));
    let mut lines = Vec::with_capacity(cap(a, text, 2));
    let mut corners = Vec::with_capacity(cap(b, text, 2));
    let mut used = 0usize;
    for c in 0..a {
        let (l, k) = w.count("the number of points of a cell")?;
        used = used.saturating_add(k).saturating_add(1);
        if used > b {
            return Err(w.error(l, format!("cell {c} passes the list size {b} of the header (line {line})")));
        }
        start.push(corners.len());
        lines.push(l);
        for _ in 0..k {
            corners.push(int(w, "point index")?.1);
        }
    }
    if used != b {
        return Err(w.error(w.line(), format!("the cells use {used} integers, the header (line {line}) says {b}")));
    }
    Ok((start, corners, lines))
}

/// Reads (if lepp uses it) or skips an attribute array of `n` tuples of `comps` values.
#[allow(clippy::too_many_arguments)]
fn attribute(
    w: &mut Tokens,
    text: &str,
    is_cell: bool,
    name: &str,
    comps: usize,
    n: usize,
    line: usize,
    arrays: &mut CellArrays,
) -> Result<(), ReadError> {
    let total = times(w.file(), line, comps, n, name)?;
    let slot = match (is_cell, name, comps) {
        (true, "region", 1) => &mut arrays.region,
        (true, "edge_markers", 3) => &mut arrays.edge_markers,
        _ => return w.skip(total, &format!("values of array {name}")),
    };
    let (values, _) = ints(w, total, &format!("value of array {name}"), text)?;
    *slot = Some((values, line));
    Ok(())
}

// ---------------------------------------------------------------------------
// XML .vtu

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
    /// For `format="binary"`: its type and the file's encoding.
    binary: Option<Binary>,
}

/// How a binary data array is stored: its VTK type, and from the
/// `<VTKFile>` element the header type, the compressor and the byte order.
#[derive(Clone, Debug)]
struct Binary {
    kind: String,
    header64: bool,
    zlib: bool,
    big_endian: bool,
}

/// A value of a binary array.
#[derive(Clone, Copy)]
enum Num {
    Int(i64),
    Real(f64),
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

impl Binary {
    /// The values of the body `text` (base64; with zlib, VTK's block header
    /// and the compressed blocks).
    fn decode(&self, text: &str) -> Result<Vec<Num>, String> {
        let raw = unbase64(text)?;
        let h = if self.header64 { 8 } else { 4 };
        let mut at = 0;
        let mut header = |raw: &[u8]| -> Result<u64, String> {
            let b = raw.get(at..at + h).ok_or_else(|| "the data ends inside its header".to_string())?;
            at += h;
            let mut x = [0u8; 8];
            if self.big_endian {
                x[8 - h..].copy_from_slice(b);
                Ok(u64::from_be_bytes(x))
            } else {
                x[..h].copy_from_slice(b);
                Ok(u64::from_le_bytes(x))
            }
        };
        let bytes = if !self.zlib {
            let n = header(&raw)?;
            let data = &raw[at..];
            if n != data.len() as u64 {
                return Err(format!("the header gives {n} bytes, the data has {}", data.len()));
            }
            data.to_vec()
        } else {
            let (blocks, size, last) = (header(&raw)?, header(&raw)?, header(&raw)?);
            if blocks > raw.len() as u64 || size == 0 || last > size {
                return Err(format!("bad compression header ({blocks} blocks of {size} bytes, the last {last})"));
            }
            let sizes: Vec<u64> = (0..blocks).map(|_| header(&raw)).collect::<Result<_, _>>()?;
            let mut out = Vec::new();
            let mut pos = at as u64;
            for (k, &c) in sizes.iter().enumerate() {
                let end = pos.checked_add(c).filter(|&e| e <= raw.len() as u64);
                let end = end.ok_or_else(|| format!("compressed block {k} of {c} bytes runs past the data"))?;
                let want = if k + 1 == sizes.len() && last != 0 { last } else { size };
                let mut block = Vec::new();
                let z = flate2::read::ZlibDecoder::new(&raw[pos as usize..end as usize]);
                std::io::Read::read_to_end(&mut std::io::Read::take(z, want + 1), &mut block)
                    .map_err(|e| format!("compressed block {k}: {e}"))?;
                if block.len() as u64 != want {
                    return Err(format!("compressed block {k} holds {} bytes, expected {want}", block.len()));
                }
                out.extend_from_slice(&block);
                pos = end;
            }
            out
        };
        let (width, int, signed) = match self.kind.as_str() {
            "Int8" => (1, true, true),
            "UInt8" => (1, true, false),
            "Int16" => (2, true, true),
            "UInt16" => (2, true, false),
            "Int32" => (4, true, true),
            "UInt32" => (4, true, false),
            "Int64" => (8, true, true),
            "UInt64" => (8, true, false),
            "Float32" => (4, false, true),
            "Float64" => (8, false, true),
            k => return Err(format!("type {k:?} is not a VTK data type")),
        };
        if bytes.len() % width != 0 {
            return Err(format!("{} bytes are no whole number of {} values", bytes.len(), self.kind));
        }
        bytes
            .chunks_exact(width)
            .map(|c| {
                let mut x = [0u8; 8];
                if self.big_endian {
                    x[..width].copy_from_slice(&c.iter().rev().copied().collect::<Vec<u8>>());
                } else {
                    x[..width].copy_from_slice(c);
                }
                let u = u64::from_le_bytes(x);
                Ok(match (int, signed, width) {
                    (true, true, _) => Num::Int(((u << (64 - 8 * width)) as i64) >> (64 - 8 * width)),
                    (true, false, _) => Num::Int(i64::try_from(u).map_err(|_| format!("UInt64 value {u} too large"))?),
                    (false, _, 4) => Num::Real(f64::from(f32::from_bits(u as u32))),
                    _ => Num::Real(f64::from_bits(u)),
                })
            })
            .collect()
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
        let nums = b.decode(&self.text[self.body.clone()]).map_err(err)?;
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
/// UInt32 or UInt64 header, either byte order; appended data and other
/// compressors are refused with a message);
/// `file` names it in errors. Vertex `i` is point `i`; triangle `t` is the
/// `t`-th triangle cell.
pub fn read_vtu(file: &str, text: &str) -> Result<VtkMesh, ReadError> {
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
                let binary = match get("format").unwrap_or("ascii") {
                    "ascii" => None,
                    "binary" => {
                        let kind = get("type").ok_or_else(|| err(at, "binary DataArray without a type".into()))?;
                        let (header64, zlib, big_endian) = encoding;
                        Some(Binary { kind: kind.to_string(), header64, zlib, big_endian })
                    }
                    format => {
                        return Err(err(
                            at,
                            format!(
                                "DataArray format=\"{format}\": only ascii and binary (inline base64) data arrays \
                                 are read"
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
                };
                if self_closing {
                    arrays.push(a);
                } else {
                    open_array = Some(a);
                    body_done = false;
                }
            }
            "AppendedData" => return Err(err(at, "appended data is not read: write the file as ASCII".into())),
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
    let p: Vec<f64> = points.values(file, times(file, line_at(text, piece_at), 3, np, "NumberOfPoints")?)?;
    let xy: Vec<f64> = p.chunks_exact(3).flat_map(|c| [c[0], c[1]]).collect();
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
    assemble(file, xy, &cells, cd)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Mesh {
        let mut m = Mesh::from_triangles(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], &[[0, 1, 2], [0, 2, 3]])
            .unwrap();
        m.set_triangle_markers(&[4, 5]).unwrap();
        m.set_edge_markers(&[[7, 0, 8], [0, 9, 0]]).unwrap();
        m
    }

    type WriteFn = fn(&Mesh, &mut Vec<u8>) -> std::io::Result<()>;
    type ReadFn = fn(&str, &str) -> Result<VtkMesh, ReadError>;

    #[test]
    fn round_trips() {
        let m = square();
        let formats: [(WriteFn, ReadFn); 2] = [(write_vtu, read_vtu), (write_vtk, read_vtk)];
        for (write, read) in formats {
            let mut out = Vec::new();
            write(&m, &mut out).unwrap();
            let back = read("sq", std::str::from_utf8(&out).unwrap()).unwrap().mesh;
            assert_eq!(back.vertices(), m.vertices());
            for t in 0..m.num_triangles() as u32 {
                assert_eq!(back.triangle(t), m.triangle(t));
                assert_eq!(back.triangle_marker(t), m.triangle_marker(t));
                assert_eq!(back.edge_markers(t), m.edge_markers(t));
            }
        }
    }

    #[test]
    fn writes_legacy_vtk() {
        let mut out = Vec::new();
        write_vtk(&square(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("# vtk DataFile Version 3.0\n"), "{text}");
        assert!(text.contains("POINTS 4 double\n0e0 0e0 0\n1e0 0e0 0\n"), "{text}");
        assert!(text.contains("POLYGONS 2 8\n3 0 1 2\n3 0 2 3\nCELL_DATA 2\n"), "{text}");
        assert!(text.contains("SCALARS parent int 1\nLOOKUP_TABLE default\n0\n1\n"), "{text}");
        assert!(text.contains("SCALARS max_angle double 1\nLOOKUP_TABLE default\n9e1\n9e1\n"), "{text}");
        assert!(text.contains("FIELD FieldData 1\nedge_markers 3 2 int\n7 0 8\n0 9 0\nPOINT_DATA 4\n"), "{text}");
    }

    #[test]
    fn clockwise_cells_keep_their_edge_markers() {
        let text = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n0 0 0 1 0 0 0 1 0\n\
                    POLYGONS 1 4\n3 0 2 1\nCELL_DATA 1\nFIELD f 1\nedge_markers 3 1 int\n1 2 3\n";
        let m = read_vtk("cw.vtk", text).unwrap().mesh;
        assert_eq!(m.triangle(0), [0, 1, 2]);
        assert_eq!(m.edge_markers(0), [1, 3, 2]);
    }
}
