//! MFEM's `.mesh` files (<https://mfem.org/mesh-formats/>): straight
//! triangle meshes in `MFEM mesh v1.0`, read and written.
//!
//! A file is the header line, then the sections `dimension` (2),
//! `elements` (count, then `attribute geometry v0 v1 v2` per line),
//! `boundary` (count, then `attribute 1 v0 v1`) and `vertices` (count, the
//! space dimension, then the coordinates), with `#` comments. Vertices are
//! numbered from 0, as MFEM numbers them.
//!
//! Reading: element attributes become the triangle markers (regions) and
//! boundary attributes the edge markers of the edges the segments name (a
//! segment that is no edge of the mesh is an error at its line; a segment
//! listed twice keeps its last attribute). Elements must be triangles
//! (geometry 2): quadrilaterals (geometry 3) are refused, not split, since
//! splitting would change the element count and numbering the file's user
//! knows (MFEM's `Mesh::MakeSimplicial` splits them on MFEM's side). Boundary
//! elements must be segments (geometry 1). Space dimension 3 is read when
//! every z is 0. `MFEM mesh v1.2` is v1.0 ended by `mfem_mesh_end` (a part
//! of a parallel mesh, with `mfem_serial_mesh_end`, is refused); `MFEM mesh
//! v1.1` is read when it is v1.0 (its non-conforming `vertex_parents` are
//! refused). Refused with a message saying so: v1.3 (named attribute sets),
//! curved meshes (`nodes` in place of the space dimension), NC and NURBS
//! meshes, dimensions other than 2.
//!
//! Writing ([`write_mfem`]): `MFEM mesh v1.0`, the triangles
//! counter-clockwise with their region as attribute, as boundary elements
//! every boundary edge and every interior edge with a non-zero marker
//! (oriented as its triangle runs, so the domain is on the left of a
//! boundary segment), and the vertices with space dimension 2, all in lepp's
//! order. MFEM wants attributes of at least 1: a region or edge marker 0 is
//! written as 1 (so it reads back as 1); other values are written as they
//! are.

use super::tokens::Tokens;
use super::ReadError;
use crate::error::MeshError;
use crate::mesh::Mesh;

/// MFEM's geometry numbers, for messages.
fn geometry_name(g: i64) -> &'static str {
    match g {
        0 => "point",
        1 => "segment",
        2 => "triangle",
        3 => "quadrilateral",
        4 => "tetrahedron",
        5 => "hexahedron",
        6 => "prism",
        7 => "pyramid",
        _ => "unknown geometry",
    }
}

/// The section keywords of MFEM's mesh files, which end a short section.
const SECTIONS: [&str; 6] = ["dimension", "elements", "boundary", "vertices", "vertex_parents", "mfem_mesh_end"];

/// The keyword of the next section, which must be `want`.
fn section(t: &mut Tokens, want: &str, after: &str) -> Result<usize, ReadError> {
    match t.next_word() {
        Some((l, w)) if w == want => Ok(l),
        Some((l, w)) => Err(t.error(l, format!("expected the section {want:?} after {after}, found {w:?}"))),
        None => Err(t.error(t.last(), format!("file ends after {after}, expected the section {want:?}"))),
    }
}

/// `n` records of `attribute geometry v...` (the `elements` or `boundary`
/// section, whose count is on line `l0`), each of geometry `geometry` with
/// `N` vertices: the vertices, attributes and lines.
fn records<const N: usize>(
    t: &mut Tokens,
    (l0, n): (usize, usize),
    geometry: i64,
    what: &str,
) -> Result<Vec<([u32; N], i32, usize)>, ReadError> {
    let mut out = Vec::with_capacity(n.min(1 << 20));
    for k in 0..n {
        let Some((l, w)) = t.next_line() else {
            return Err(t.error(l0, format!("{n} {what} promised, the file ends after {k}")));
        };
        if SECTIONS.contains(&w[0]) {
            let message = format!("{n} {what} promised on line {l0}, found {:?} after {k}", w[0]);
            return Err(t.error(l, message));
        }
        let attribute: i32 = t.field(l, &w, 0, "attribute")?;
        let g: i64 = t.field(l, &w, 1, "geometry")?;
        if g != geometry {
            let hint = match (geometry, g) {
                (2, 3) => ": lepp refines triangles; split the quadrilaterals first (MFEM's Mesh::MakeSimplicial)",
                (2, 4..=7) => ": lepp reads 2-D triangle meshes",
                _ => "",
            };
            let (name, want) = (geometry_name(g), geometry_name(geometry));
            return Err(t.error(l, format!("{what}: geometry {g} ({name}), expected {geometry} ({want}){hint}")));
        }
        if w.len() != N + 2 {
            let message = format!("a {} has {N} vertices, the line has {}", geometry_name(g), w.len() - 2);
            return Err(t.error(l, message));
        }
        let mut v = [0u32; N];
        for (i, x) in v.iter_mut().enumerate() {
            *x = t.field(l, &w, 2 + i, "vertex index")?;
        }
        out.push((v, attribute, l));
    }
    Ok(out)
}

/// Reads an MFEM `.mesh` file of triangles (see the module); `file` names it
/// in errors.
pub fn read_mfem(file: &str, text: &str) -> Result<Mesh, ReadError> {
    let mut t = Tokens::with_comments(file, text);
    let Some((lh, head)) = t.next_line() else {
        return Err(t.error(1, "empty file: expected \"MFEM mesh v1.0\"".into()));
    };
    let header = head.join(" ");
    let version = match header.as_str() {
        "MFEM mesh v1.0" => 10,
        "MFEM mesh v1.1" => 11,
        "MFEM mesh v1.2" => 12,
        "MFEM mesh v1.3" => {
            return Err(t.error(lh, "MFEM mesh v1.3 (named attribute sets) is not read: save the mesh as v1.0".into()))
        }
        h if h.starts_with("MFEM NC mesh") || h.starts_with("MFEM NURBS mesh") => {
            return Err(t.error(lh, format!("{h:?}: non-conforming and NURBS meshes are not read, only MFEM mesh v1.0")))
        }
        h => return Err(t.error(lh, format!("not an MFEM mesh v1.0 file: the first line is {h:?}"))),
    };
    let l = section(&mut t, "dimension", "the header")?;
    let (ld, dim) = t.count("dimension")?;
    if dim != 2 {
        return Err(t.error(ld.max(l), format!("dimension {dim}: lepp reads 2-D triangle meshes")));
    }
    section(&mut t, "elements", "the dimension")?;
    let count = t.count("number of elements")?;
    let elements = records::<3>(&mut t, count, 2, "elements")?;
    let lb = section(&mut t, "boundary", &format!("the {} elements", count.1))?;
    let count = t.count("number of boundary elements")?;
    let boundary = records::<2>(&mut t, count, 1, "boundary elements")?;
    let lv = match t.next_word() {
        Some((l, "vertices")) => l,
        Some((l, "vertex_parents" | "coarse_elements")) => {
            let m = "vertex_parents: a non-conforming mesh (hanging vertices) is not read";
            return Err(t.error(l, m.into()));
        }
        Some((l, w)) => return Err(t.error(l, format!("expected the section \"vertices\", found {w:?}"))),
        None => return Err(t.error(lb, "file ends after the boundary, expected the section \"vertices\"".into())),
    };
    let (ln, n) = t.count("number of vertices")?;
    let (ls, space) = t.word("space dimension")?;
    let space: usize = match space {
        "nodes" => return Err(t.error(ls, "a curved mesh (nodes, not vertex coordinates) is not read".into())),
        s => s.parse().map_err(|_| t.error(ls, format!("space dimension: cannot read {s:?}")))?,
    };
    if !(2..=3).contains(&space) {
        return Err(t.error(ls, format!("space dimension {space}, expected 2 or 3")));
    }
    let mut vertices = Vec::with_capacity(n.min(1 << 20));
    for k in 0..n {
        let Some((l, w)) = t.next_line() else {
            return Err(t.error(ln.max(lv), format!("{n} vertices promised, the file ends after {k}")));
        };
        if w.len() != space {
            return Err(t.error(l, format!("{} coordinates, the space dimension is {space}", w.len())));
        }
        let p: [f64; 2] = [t.field(l, &w, 0, "x")?, t.field(l, &w, 1, "y")?];
        if space == 3 && t.field::<f64>(l, &w, 2, "z")? != 0.0 {
            return Err(t.error(l, "z is not 0: lepp reads plane meshes".into()));
        }
        vertices.push(p);
    }
    match t.next_word() {
        None => {}
        Some((_, "mfem_mesh_end")) if version == 12 => {}
        Some((l, "mfem_serial_mesh_end")) if version == 12 => {
            return Err(t.error(l, "a part of a parallel mesh (ParMesh) is not read: save the serial mesh".into()))
        }
        Some((l, w)) => return Err(t.error(l, format!("unexpected {w:?} after the {n} vertices"))),
    }
    for (v, _, l) in &elements {
        check_indices(&t, v, n, *l)?;
    }
    for (v, _, l) in &boundary {
        check_indices(&t, v, n, *l)?;
    }
    let tris: Vec<[u32; 3]> = elements.iter().map(|e| e.0).collect();
    let mut mesh = Mesh::from_triangles(vertices, &tris).map_err(ReadError::Mesh)?;
    mesh.set_triangle_markers(&elements.iter().map(|e| e.1).collect::<Vec<_>>()).map_err(ReadError::Mesh)?;
    let edges: Vec<([u32; 2], i32)> = boundary.iter().map(|b| (b.0, b.1)).collect();
    mesh.set_edge_markers_by_vertices(&edges).map_err(|e| match e {
        MeshError::EdgeNotFound { position, edge } => {
            let message = format!("boundary segment {} {}: no edge of the mesh joins them", edge[0], edge[1]);
            t.error(boundary[position].2, message)
        }
        e => ReadError::Mesh(e),
    })?;
    Ok(mesh)
}

/// Every vertex of a record (line `l`) is one of the `n`.
fn check_indices(t: &Tokens, v: &[u32], n: usize, l: usize) -> Result<(), ReadError> {
    match v.iter().find(|&&i| i as usize >= n) {
        Some(i) => Err(t.error(l, format!("vertex index {i}, the file has {n} vertices (numbered from 0)"))),
        None => Ok(()),
    }
}

/// Writes `mesh` as an `MFEM mesh v1.0` file (see the module: attributes 0
/// are written as 1). Coordinates are written in the shortest form that
/// reads back exactly, so [`read_mfem`] gives back the same vertices,
/// triangles, regions and edge markers when no marker is 0.
pub fn write_mfem(mesh: &Mesh, out: &mut impl std::io::Write) -> std::io::Result<()> {
    use std::io::Write;
    let attribute = |m: i32| if m == 0 { 1 } else { m };
    let mut w = std::io::BufWriter::new(out);
    writeln!(
        w,
        "MFEM mesh v1.0\n\n# Written by lepp. Attributes: triangle regions and edge markers (0 written as 1)."
    )?;
    writeln!(w, "\ndimension\n2\n\nelements\n{}", mesh.num_triangles())?;
    for t in 0..mesh.num_triangles() as u32 {
        let v = mesh.triangle(t);
        writeln!(w, "{} 2 {} {} {}", attribute(mesh.triangle_marker(t)), v[0], v[1], v[2])?;
    }
    let edges = super::edges_to_write(mesh);
    writeln!(w, "\nboundary\n{}", edges.len())?;
    for ([a, b], m) in edges {
        writeln!(w, "{} 1 {a} {b}", attribute(m))?;
    }
    writeln!(w, "\nvertices\n{}\n2", mesh.num_vertices())?;
    for p in mesh.vertices() {
        writeln!(w, "{:?} {:?}", p[0], p[1])?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles of the unit square, its four sides as boundary.
    const SQUARE: &str =
        "MFEM mesh v1.0\n\n# comment\n\ndimension\n2\n\nelements\n2\n3 2 0 1 2\n4 2 0 2 3 # a comment\n\n\
boundary\n4\n1 1 0 1\n2 1 1 2\n3 1 2 3\n4 1 3 0\n\nvertices\n4\n2\n0 0\n1 0\n1 1\n0 1\n";

    fn err(text: &str) -> String {
        match read_mfem("t.mesh", text) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("read:\n{text}"),
        }
    }

    #[test]
    fn reads_attributes_as_markers() {
        let m = read_mfem("t.mesh", SQUARE).unwrap();
        m.verify().unwrap();
        assert_eq!(m.vertices(), &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!((m.triangle_marker(0), m.triangle_marker(1)), (3, 4));
        let mut b = m.boundary_edges();
        b.sort();
        assert_eq!(b, [([0, 1], 1), ([1, 2], 2), ([2, 3], 3), ([3, 0], 4)]);
        // v1.2 ends with mfem_mesh_end; v1.1 without vertex_parents is v1.0;
        // z = 0 in space dimension 3.
        let v12 = SQUARE.replace("v1.0", "v1.2") + "\nmfem_mesh_end\n";
        assert_eq!(read_mfem("t.mesh", &v12).unwrap().vertices(), m.vertices());
        assert_eq!(read_mfem("t.mesh", &SQUARE.replace("v1.0", "v1.1")).unwrap().num_triangles(), 2);
        let space3 = SQUARE.replace("4\n2\n0 0\n1 0\n1 1\n0 1", "4\n3\n0 0 0\n1 0 0\n1 1 0\n0 1 0");
        assert_eq!(read_mfem("t.mesh", &space3).unwrap().vertices(), m.vertices());
        // Whitespace as MFEM's stream reader takes it: a count beside its keyword.
        let packed = SQUARE.replace("dimension\n2", "dimension 2").replace("elements\n2\n", "elements 2\n");
        assert_eq!(read_mfem("t.mesh", &packed).unwrap().num_triangles(), 2);
    }

    #[test]
    fn round_trip_is_exact_and_zero_becomes_one() {
        let mut m = crate::generate::random_delaunay(30, 3);
        let regions: Vec<i32> = (0..m.num_triangles() as i32).map(|t| t % 3).collect();
        m.set_triangle_markers(&regions).unwrap();
        let mut out = Vec::new();
        write_mfem(&m, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let back = read_mfem("u.mesh", &text).unwrap();
        assert_eq!(back.vertices(), m.vertices());
        for t in 0..m.num_triangles() as u32 {
            assert_eq!(back.triangle(t), m.triangle(t));
            assert_eq!(back.triangle_marker(t), m.triangle_marker(t).max(1), "region 0 is written as 1");
        }
        // Unmarked boundary edges are written with attribute 1.
        assert!(back.boundary_edges().iter().all(|&(_, k)| k == 1));
        assert_eq!(back.boundary_edges().len(), m.boundary_edges().len());
    }

    #[test]
    fn malformed_files_name_the_line() {
        let cases: &[(&str, &str, &str)] = &[
            ("MFEM mesh v1.0", "hello", "t.mesh:1: not an MFEM mesh v1.0 file"),
            ("v1.0", "v1.3", "t.mesh:1: MFEM mesh v1.3 (named attribute sets) is not read"),
            ("MFEM mesh v1.0", "MFEM NC mesh v1.0", "t.mesh:1: \"MFEM NC mesh v1.0\": non-conforming"),
            ("dimension\n2", "dimension\n3", "t.mesh:6: dimension 3: lepp reads 2-D"),
            ("dimension\n2", "dimensions\n2", "t.mesh:5: expected the section \"dimension\" after the header"),
            (
                "3 2 0 1 2",
                "3 3 0 1 2 3",
                "t.mesh:10: elements: geometry 3 (quadrilateral), expected 2 (triangle): lepp refines triangles",
            ),
            ("3 2 0 1 2", "3 2 0 1", "t.mesh:10: a triangle has 3 vertices, the line has 2"),
            ("3 2 0 1 2", "3 2 0 1 x", "t.mesh:10: vertex index: cannot read \"x\""),
            ("3 2 0 1 2", "3 2 0 1 -2", "t.mesh:10: vertex index: cannot read \"-2\""),
            ("3 2 0 1 2", "3 2 0 1 9", "t.mesh:10: vertex index 9, the file has 4 vertices"),
            ("3 2 0 1 2", "x 2 0 1 2", "t.mesh:10: attribute: cannot read \"x\""),
            ("elements\n2\n", "elements\n3\n", "t.mesh:13: 3 elements promised on line 9, found \"boundary\" after 2"),
            ("2 1 1 2", "2 2 1 2 3", "t.mesh:16: boundary elements: geometry 2 (triangle), expected 1 (segment)"),
            ("2 1 1 2", "2 1 1 3", "t.mesh:16: boundary segment 1 3: no edge of the mesh joins them"),
            ("2 1 1 2", "2 1 1 7", "t.mesh:16: vertex index 7, the file has 4 vertices"),
            ("4\n2\n0 0", "4\nnodes\n0 0", "t.mesh:22: a curved mesh (nodes, not vertex coordinates) is not read"),
            ("4\n2\n0 0", "4\n1\n0 0", "t.mesh:22: space dimension 1, expected 2 or 3"),
            ("1 1\n0 1\n", "1 1\n", "t.mesh:21: 4 vertices promised, the file ends after 3"),
            ("1 1\n0 1\n", "1 1 1\n0 1\n", "t.mesh:25: 3 coordinates, the space dimension is 2"),
            ("1 1\n0 1\n", "1 1\n0 y\n", "t.mesh:26: y: cannot read \"y\""),
            ("1 1\n0 1\n", "1 1\n0 1\nmore\n", "t.mesh:27: unexpected \"more\" after the 4 vertices"),
            ("\nvertices", "\nvertex_parents", "t.mesh:20: vertex_parents: a non-conforming mesh"),
        ];
        for &(from, to, want) in cases {
            let text = SQUARE.replacen(from, to, 1);
            assert_ne!(text, SQUARE, "{from:?}");
            let e = err(&text);
            assert!(e.starts_with(want), "{from:?} -> {to:?}:\n got: {e}\nwant: {want}");
        }
        let e = err("");
        assert!(e.starts_with("t.mesh:1: empty file"), "{e}");
        let e = err(&(SQUARE.replace("v1.0", "v1.2") + "mfem_serial_mesh_end\n"));
        assert!(e.contains("t.mesh:27: a part of a parallel mesh"), "{e}");
        let e = err(&SQUARE[..SQUARE.find("boundary").unwrap()]);
        assert!(e.starts_with("t.mesh:") && e.contains("expected the section \"boundary\""), "{e}");
    }

    /// Every prefix of a file and every line dropped or doubled: an error or
    /// a mesh, never a panic.
    #[test]
    fn damaged_files_never_panic() {
        let lines: Vec<&str> = SQUARE.lines().collect();
        for k in 0..=SQUARE.len() {
            if SQUARE.is_char_boundary(k) {
                let _ = read_mfem("t.mesh", &SQUARE[..k]);
            }
        }
        for k in 0..lines.len() {
            let mut dropped = lines.clone();
            dropped.remove(k);
            let _ = read_mfem("t.mesh", &dropped.join("\n"));
            let mut doubled = lines.clone();
            doubled.insert(k, lines[k]);
            let _ = read_mfem("t.mesh", &doubled.join("\n"));
        }
        let huge = SQUARE.replace("elements\n2\n", "elements\n99999999999\n");
        assert!(read_mfem("t.mesh", &huge).is_err());
    }
}
