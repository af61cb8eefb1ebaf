//! The legacy `.vtk` format: [`write_vtk`] (ASCII `POLYDATA`) and
//! [`read_vtk`] (`POLYDATA` or `UNSTRUCTURED_GRID`, the 3.0/4.x and 5.1 cell
//! layouts). A line-oriented text format, so the reader works on the shared
//! [`Tokens`] like the Triangle and gmsh readers; the cells and arrays it
//! finds become a mesh in the parent module's `assemble`, as the `.vtu`
//! reader's do.

use super::{assemble, cap, integer, times, CellArrays, Cells, Grid, VtkMesh, MEASURES};
use crate::formats::tokens::{syntax, Tokens};
use crate::formats::ReadError;
use crate::mesh::Mesh;
use crate::quality::{triangle_quality, TriangleQuality};
use std::io::Write;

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
    assemble(file, scan_vtk(file, text)?)
}

/// The points, cells and cell arrays of a legacy file, as [`read_vtk`] reads them.
pub(crate) fn scan_vtk(file: &str, text: &str) -> Result<Grid, ReadError> {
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
    let mut xyz: Option<Vec<f64>> = None;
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
                let mut v = Vec::with_capacity(cap(n, text, 6).saturating_mul(3));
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
                    v.push(x);
                }
                xyz = Some(v);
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
    let xyz = xyz.ok_or_else(|| syntax(dl, "no POINTS".into()))?;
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
    Ok(Grid { xyz, cells: all, arrays })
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

#[cfg(test)]
mod tests {
    use super::super::tests::square;
    use super::*;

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
