//! Triangle's files: `.node`, `.ele` and `.poly` read, `.node` + `.ele`
//! written. A `.node` or `.poly` file numbers its vertices from 0 or 1
//! (whichever its first vertex uses, as Triangle's `-z` does); `.ele`
//! triangles and `.poly` segments use the same numbering.

use super::tokens::Tokens;
use super::ReadError;
use crate::error::{MeshError, PslgError};
use crate::mesh::Mesh;
use crate::meshing::pslg::{Pslg, Region};

/// Vertices of a `.node` file and the number of its first vertex (0 or 1).
pub struct NodeFile {
    pub vertices: Vec<[f64; 2]>,
    /// Boundary markers per vertex (0 where the file has none).
    pub markers: Vec<i32>,
    pub first_index: i64,
    /// The file's name, as given to [`read_node`], and the line of each vertex.
    pub file: String,
    pub lines: Vec<usize>,
}

/// Reads a `.node` file (`file` names it in errors).
pub fn read_node(file: &str, text: &str) -> Result<NodeFile, ReadError> {
    let mut t = Tokens::with_comments(file, text);
    let (l0, head) = t.next_line().ok_or_else(|| t.error(1, "empty file".into()))?;
    vertices(&mut t, l0, &head)
}

/// The vertices after the header `head` (line `l0`) of a `.node` file or of
/// a `.poly` file's vertex section, which has the same layout.
fn vertices(t: &mut Tokens, l0: usize, head: &[&str]) -> Result<NodeFile, ReadError> {
    let p = points(t, l0, head, 2)?;
    let vertices = p.coords.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    Ok(NodeFile {
        vertices,
        markers: p.markers,
        first_index: p.first_index,
        file: t.file().to_string(),
        lines: p.lines,
    })
}

/// The numbered points of a Triangle or TetGen `.node` file: `dim`
/// coordinates each, one after the other.
pub(crate) struct Points {
    pub coords: Vec<f64>,
    pub markers: Vec<i32>,
    pub first_index: i64,
    pub lines: Vec<usize>,
}

/// The `n` points after the header `head` (line `l0`: `n dim attributes
/// markers`), each `id x y [z] [attributes] [marker]`, numbered from 0 or 1.
pub(crate) fn points(t: &mut Tokens, l0: usize, head: &[&str], dim: usize) -> Result<Points, ReadError> {
    let n: usize = t.field(l0, head, 0, "vertex count")?;
    let attrs: usize = t.field(l0, head, 2, "attribute count")?;
    let has_marker = t.field::<usize>(l0, head, 3, "marker flag").unwrap_or(0) == 1;
    let mut out = Points {
        // A hint only: the count is the file's word.
        coords: Vec::with_capacity(dim * n.min(1 << 20)),
        markers: Vec::new(),
        first_index: 0,
        lines: Vec::with_capacity(n.min(1 << 20)),
    };
    const AXES: [&str; 3] = ["x", "y", "z"];
    for k in 0..n {
        let (l, w) =
            t.next_line().ok_or_else(|| t.error(l0, format!("header promises {n} vertices, file ends after {k}")))?;
        let id: i64 = t.field(l, &w, 0, "vertex number")?;
        if k == 0 {
            if !(0..=1).contains(&id) {
                return Err(t.error(l, format!("first vertex is numbered {id}, not 0 or 1")));
            }
            out.first_index = id;
        }
        if id != out.first_index + k as i64 {
            return Err(t.error(l, format!("vertex number {id}, expected {}", out.first_index + k as i64)));
        }
        for (axis, name) in AXES.iter().enumerate().take(dim) {
            out.coords.push(t.field(l, &w, 1 + axis, name)?);
        }
        // The header's attribute count is the file's word, so it may be huge:
        // a marker past the end of the line is then missing, not an overflow.
        let marker_at = attrs.saturating_add(1 + dim);
        out.markers.push(if has_marker { t.field(l, &w, marker_at, "boundary marker")? } else { 0 });
        out.lines.push(l);
    }
    Ok(out)
}

/// The cells of a Triangle `.ele` or TetGen `.ele` / `.face` file: the first
/// `corners` vertex numbers of each (as written), its attribute or marker
/// (0 without one) and its line.
pub(crate) struct Cells {
    pub vertices: Vec<i64>,
    pub attribute: Vec<i32>,
    pub lines: Vec<usize>,
}

/// The `n` cells after a header (line `l0`), each `id v1 .. v_per
/// [attribute]`: the attribute named `attribute` (a region, as a number, or
/// a boundary marker), when given, is word `per + 1`.
pub(crate) fn cells(
    t: &mut Tokens,
    l0: usize,
    (n, per, corners): (usize, usize, usize),
    attribute: Option<&str>,
    what: &str,
) -> Result<Cells, ReadError> {
    let mut out = Cells {
        vertices: Vec::with_capacity(corners * n.min(1 << 20)),
        attribute: Vec::with_capacity(n.min(1 << 20)),
        lines: Vec::with_capacity(n.min(1 << 20)),
    };
    for k in 0..n {
        let (l, w) =
            t.next_line().ok_or_else(|| t.error(l0, format!("header promises {n} {what}, file ends after {k}")))?;
        for c in 1..=corners {
            out.vertices.push(t.field(l, &w, c, "vertex index")?);
        }
        let a = match attribute {
            Some(name) => t.field::<f64>(l, &w, per.saturating_add(1), name)? as i32,
            None => 0,
        };
        out.attribute.push(a);
        out.lines.push(l);
    }
    Ok(out)
}

/// Reads an `.ele` file of 3-node triangles numbered like `nodes`, and
/// returns the mesh (with the `.ele` region attribute, if any, as triangle
/// markers).
pub fn read_ele(file: &str, text: &str, nodes: &NodeFile) -> Result<Mesh, ReadError> {
    let mut t = Tokens::with_comments(file, text);
    let (l0, head) = t.next_line().ok_or_else(|| t.error(1, "empty file".into()))?;
    let n: usize = t.field(l0, &head, 0, "triangle count")?;
    let per: usize = t.field(l0, &head, 1, "nodes per triangle")?;
    let attrs: usize = t.field(l0, &head, 2, "attribute count").unwrap_or(0);
    if per < 3 {
        return Err(t.error(l0, format!("{per} nodes per triangle")));
    }
    let c = cells(&mut t, l0, (n, per, 3), (attrs > 0).then_some("region attribute"), "triangles")?;
    let mut tri = Vec::with_capacity(c.vertices.len());
    for (k, &v) in c.vertices.iter().enumerate() {
        tri.push(i32::try_from(v).map_err(|_| t.error(c.lines[k / 3], format!("vertex index {v} too large")))?);
    }
    let mut mesh = Mesh::from_numbered(nodes.vertices.clone(), &tri, nodes.first_index).map_err(ReadError::Mesh)?;
    mesh.set_triangle_markers(&c.attribute).map_err(ReadError::Mesh)?;
    Ok(mesh)
}

/// A `.poly` file: the PSLG, the numbering of its first vertex and the
/// vertex boundary markers (0 where the file has none), and where each entity
/// was written ([`PolyFile::explain`] and [`PolyFile::hole`] name them so).
pub struct PolyFile {
    pub pslg: Pslg,
    pub first_index: i64,
    pub point_markers: Vec<i32>,
    pub lines: PolyLines,
}

/// The line of each point, segment, hole and region of a `.poly` file; the
/// points' lines are in `point_file`, the `.node` file's when the `.poly`
/// has no vertices of its own.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PolyLines {
    pub file: String,
    pub point_file: String,
    pub points: Vec<usize>,
    pub segments: Vec<usize>,
    pub holes: Vec<usize>,
    pub regions: Vec<usize>,
}

/// Reads a Triangle `.poly` file. A file whose vertex section is empty (count
/// 0) takes its vertices from `nodes` (the sibling `.node` file). Blank lines,
/// `#` comments and CRLF line endings are accepted; the optional region
/// section may give `x y attribute` with or without a maximum area. The PSLG
/// itself is checked by [`Mesh::from_pslg`], not here.
pub fn read_poly(file: &str, text: &str, nodes: Option<&NodeFile>) -> Result<PolyFile, ReadError> {
    let mut t = Tokens::with_comments(file, text);
    let (l0, head) = t.next_line().ok_or_else(|| t.error(1, "empty file".into()))?;
    let n: usize = t.field(l0, &head, 0, "vertex count")?;
    let lines = PolyLines { file: file.to_string(), ..PolyLines::default() };
    let mut out = PolyFile { pslg: Pslg::default(), first_index: 0, point_markers: Vec::new(), lines };
    if n == 0 {
        let nodes = nodes.ok_or_else(|| t.error(l0, "no vertices here and no .node file given".into()))?;
        out.pslg.points = nodes.vertices.clone();
        out.point_markers = nodes.markers.clone();
        out.first_index = nodes.first_index;
        out.lines.point_file = nodes.file.clone();
        out.lines.points = nodes.lines.clone();
    } else {
        let nf = vertices(&mut t, l0, &head)?;
        out.pslg.points = nf.vertices;
        out.point_markers = nf.markers;
        out.first_index = nf.first_index;
        out.lines.point_file = file.to_string();
        out.lines.points = nf.lines;
    }
    let base = out.first_index;
    let count = out.pslg.points.len() as i64;
    let (ls, shead) = t.next_line().ok_or_else(|| t.error(l0, "missing segment section".into()))?;
    let ns: usize = t.field(ls, &shead, 0, "segment count")?;
    let seg_marker = t.field::<usize>(ls, &shead, 1, "marker flag").unwrap_or(0) == 1;
    for k in 0..ns {
        let (l, w) =
            t.next_line().ok_or_else(|| t.error(ls, format!("header promises {ns} segments, file ends after {k}")))?;
        let mut ends = [0u32; 2];
        for (e, end) in ends.iter_mut().enumerate() {
            let v: i64 = t.field(l, &w, 1 + e, "segment endpoint")?;
            if v < base || v >= base + count {
                return Err(t.error(l, format!("segment endpoint {v} is not a vertex ({count} vertices from {base})")));
            }
            *end = (v - base) as u32;
        }
        out.pslg.segments.push(ends);
        out.lines.segments.push(l);
        out.pslg.segment_markers.push(if seg_marker { t.field(l, &w, 3, "segment marker")? } else { 0 });
    }
    let (lh, hhead) = t.next_line().ok_or_else(|| t.error(ls, "missing hole section".into()))?;
    let nh: usize = t.field(lh, &hhead, 0, "hole count")?;
    for k in 0..nh {
        let (l, w) =
            t.next_line().ok_or_else(|| t.error(lh, format!("header promises {nh} holes, file ends after {k}")))?;
        out.pslg.holes.push([t.field(l, &w, 1, "hole x")?, t.field(l, &w, 2, "hole y")?]);
        out.lines.holes.push(l);
    }
    if let Some((lr, rhead)) = t.next_line() {
        let nr: usize = t.field(lr, &rhead, 0, "region count")?;
        for k in 0..nr {
            let (l, w) = t
                .next_line()
                .ok_or_else(|| t.error(lr, format!("header promises {nr} regions, file ends after {k}")))?;
            let point = [t.field(l, &w, 1, "region x")?, t.field(l, &w, 2, "region y")?];
            let id: f64 = t.field(l, &w, 3, "region attribute")?;
            let max_area = if w.len() > 4 { t.field(l, &w, 4, "region maximum area")? } else { -1.0 };
            out.pslg.regions.push(Region { point, id: id as i32, max_area });
            out.lines.regions.push(l);
        }
    }
    Ok(out)
}

impl PolyFile {
    /// `e` (an error of [`Mesh::from_pslg`] on this file's PSLG, whose
    /// points, segments, holes and regions are counted from 0) as the file
    /// numbers them (from [`PolyFile::first_index`], as Triangle does) and
    /// prefixed by the file and line of the entity it names, e.g.
    /// `box.poly:12: segments 3 and 5 cross (lines 12 and 14)`.
    pub fn explain(&self, e: &PslgError) -> String {
        use PslgError::*;
        let b = self.first_index.max(0) as usize;
        let l = &self.lines;
        let at = |file: &str, lines: &[usize], i: usize| match lines.get(i) {
            Some(line) => format!("{file}:{line}"),
            None => file.to_string(),
        };
        let point = |i: usize| at(&l.point_file, &l.points, i);
        let segment = |i: usize| at(&l.file, &l.segments, i);
        let seed = |what: &str, i: usize| at(&l.file, if what == "hole" { &l.holes } else { &l.regions }, i);
        // Where the second entity an error names is: "; point 3 is at sq.node:6".
        let also = |what: &str, i: usize, lines: &[usize], file: &str| match lines.get(i) {
            Some(line) => format!("; {what} {} is at {file}:{line}", i + b),
            None => String::new(),
        };
        let pair = |s: [usize; 2]| also("segment", s[1], &l.segments, &l.file);
        let (place, renumbered, extra) = match e.clone() {
            Mesh(m) => {
                let vertex = match &m {
                    MeshError::NonFiniteCoordinate { vertex, .. }
                    | MeshError::CoordinateOutOfRange { vertex, .. }
                    | MeshError::CoordinateTooSmall { vertex, .. } => Some(*vertex),
                    _ => None,
                };
                let m = match m {
                    MeshError::NonFiniteCoordinate { vertex, axis, value } => {
                        MeshError::NonFiniteCoordinate { vertex: vertex + b, axis, value }
                    }
                    MeshError::CoordinateOutOfRange { vertex, axis, value } => {
                        MeshError::CoordinateOutOfRange { vertex: vertex + b, axis, value }
                    }
                    MeshError::CoordinateTooSmall { vertex, axis, value, largest } => {
                        MeshError::CoordinateTooSmall { vertex: vertex + b, axis, value, largest }
                    }
                    m => m,
                };
                (vertex.map_or(l.point_file.clone(), point), Mesh(m), String::new())
            }
            DuplicatePoint { first, second } => {
                let other = also("point", first, &l.points, &l.point_file);
                (point(second), DuplicatePoint { first: first + b, second: second + b }, other)
            }
            SegmentIndexOutOfRange { segment: s, end, index, num_points } => {
                let index = index + b as i64;
                (segment(s), SegmentIndexOutOfRange { segment: s + b, end, index, num_points }, String::new())
            }
            ZeroLengthSegment { segment: s, point } => {
                (segment(s), ZeroLengthSegment { segment: s + b, point: point + b }, String::new())
            }
            CrossingSegments { segments } => {
                (segment(segments[0]), CrossingSegments { segments: segments.map(|s| s + b) }, pair(segments))
            }
            OverlappingSegments { segments } => {
                (segment(segments[0]), OverlappingSegments { segments: segments.map(|s| s + b) }, pair(segments))
            }
            SegmentThroughPoint { segment: s, point: p } => {
                let other = also("point", p, &l.points, &l.point_file);
                (segment(s), SegmentThroughPoint { segment: s + b, point: p + b }, other)
            }
            NonFiniteSeed { what, index, axis, value } => {
                (seed(what, index), NonFiniteSeed { what, index: index + b, axis, value }, String::new())
            }
            SeedOutOfRange { what, index, axis, value } => {
                (seed(what, index), SeedOutOfRange { what, index: index + b, axis, value }, String::new())
            }
            BadRegionArea { region } => (seed("region", region), BadRegionArea { region: region + b }, String::new()),
            SeedOutsideDomain { what, index } => {
                (seed(what, index), SeedOutsideDomain { what, index: index + b }, String::new())
            }
            SeedOnBoundary { what, index } => {
                (seed(what, index), SeedOnBoundary { what, index: index + b }, String::new())
            }
            other @ (DegenerateInput { .. } | UnboundedDomain | EmptyDomain | Triangulation { .. }) => {
                (l.file.clone(), other, String::new())
            }
        };
        format!("{place}: {renumbered}{extra}")
    }

    /// Hole `index` (0-based, as [`crate::PslgReport::exterior_holes`] has
    /// it) as the file names it: `file:line: hole N`, N counted from
    /// [`PolyFile::first_index`].
    pub fn hole(&self, index: usize) -> String {
        let n = index as i64 + self.first_index;
        match self.lines.holes.get(index) {
            Some(line) => format!("{}:{line}: hole {n}", self.lines.file),
            None => format!("{}: hole {n}", self.lines.file),
        }
    }
}

/// Writes `mesh` as Triangle's `.node` and `.ele` files, numbered from 1 as
/// Triangle does by default. Vertex boundary markers: the marker of an
/// incident boundary or constrained edge with a non-zero marker, else 1 on
/// the boundary, else 0 (Triangle's convention). Each triangle carries its
/// region (triangle marker) as one attribute. Numbers are written in the
/// shortest form that reads back exactly, so [`read_node`] + [`read_ele`]
/// give back the same vertices, triangles and regions.
pub fn write_node_ele(
    mesh: &Mesh,
    node: &mut impl std::io::Write,
    ele: &mut impl std::io::Write,
) -> std::io::Result<()> {
    use std::io::Write;
    let mut marker = vec![0i32; mesh.num_vertices()];
    for t in 0..mesh.num_triangles() as u32 {
        let v = mesh.triangle(t);
        let (nb, em) = (mesh.neighbors(t), mesh.edge_markers(t));
        for i in 0..3 {
            let boundary = nb[i] == crate::mesh::NONE;
            for k in [v[(i + 1) % 3], v[(i + 2) % 3]] {
                let m = &mut marker[k as usize];
                if em[i] != 0 && (*m == 0 || *m == 1) {
                    *m = em[i];
                } else if boundary && *m == 0 {
                    *m = 1;
                }
            }
        }
    }
    let mut w = std::io::BufWriter::new(node);
    writeln!(w, "{} 2 0 1", mesh.num_vertices())?;
    for (i, p) in mesh.vertices().iter().enumerate() {
        writeln!(w, "{} {:?} {:?} {}", i + 1, p[0], p[1], marker[i])?;
    }
    w.flush()?;
    let mut w = std::io::BufWriter::new(ele);
    writeln!(w, "{} 3 1", mesh.num_triangles())?;
    for t in 0..mesh.num_triangles() as u32 {
        let v = mesh.triangle(t);
        writeln!(w, "{} {} {} {} {}", t + 1, v[0] + 1, v[1] + 1, v[2] + 1, mesh.triangle_marker(t))?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_square() {
        let node = "4 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n# comment\n4 0 1 1\n";
        let ele = "2 3 1\n1 1 2 3 5\n2 1 3 4 5\n";
        let nodes = read_node("sq.node", node).unwrap();
        assert_eq!(nodes.first_index, 1);
        let m = read_ele("sq.ele", ele, &nodes).unwrap();
        assert_eq!(m.num_triangles(), 2);
        assert_eq!([m.triangle_marker(0), m.triangle_marker(1)], [5, 5]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = read_node("x.node", "3 2 0 0\n0 0 0\n1 1 zero\n").err().unwrap();
        assert_eq!(e.to_string(), "x.node:3: y: cannot read \"zero\"");
        let e = read_node("x.node", "3 2 0 0\n0 0 0\n").err().unwrap();
        assert!(e.to_string().contains("promises 3 vertices"), "{e}");
    }

    #[test]
    fn reads_a_poly_file() {
        let text = "# square with a hole\r\n4 2 0 1\r\n\r\n1 0 0 1\r\n2 1 0 1\r\n3 1 1 1\r\n4 0 1 1\r\n\
                    4 1\r\n1 1 2 5\r\n2 2 3 5\r\n3 3 4 6\r\n4 4 1 6\r\n0\r\n1\r\n1 0.5 0.5 7 0.01\r\n";
        let p = read_poly("sq.poly", text, None).unwrap();
        assert_eq!(p.first_index, 1);
        assert_eq!(p.pslg.segments[3], [3, 0]);
        assert_eq!(p.pslg.segment_markers, vec![5, 5, 6, 6]);
        assert_eq!(p.pslg.regions, vec![Region { point: [0.5, 0.5], id: 7, max_area: 0.01 }]);
        let bad = text.replace("3 3 4 6", "3 3 9 6");
        let e = read_poly("sq.poly", &bad, None).err().unwrap();
        assert!(e.to_string().starts_with("sq.poly:11: segment endpoint 9"), "{e}");
        let bad = text.replace("2 1 0 1", "2 1 x 1");
        let e = read_poly("sq.poly", &bad, None).err().unwrap();
        assert!(e.to_string().starts_with("sq.poly:5: y"), "{e}");
    }

    /// Errors of the core (0-based) come back in the file's numbering, at
    /// the line of what they name; a hole outside is named the same way.
    #[test]
    fn pslg_errors_in_the_file_numbering() {
        let text = "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n# segments\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n\
                    5 1 3\n2\n1 0.5 0.25\n2 5 5\n";
        let p = read_poly("sq.poly", text, None).unwrap();
        assert_eq!(p.lines.points, vec![2, 3, 4, 5]);
        assert_eq!(p.lines.segments, vec![8, 9, 10, 11, 12]);
        assert_eq!(p.lines.holes, vec![14, 15]);
        let mut q = p.pslg.clone();
        q.segments.push([1, 3]);
        q.segment_markers.push(0);
        let e = Mesh::from_pslg(&q).unwrap_err();
        assert_eq!(e, PslgError::CrossingSegments { segments: [4, 5] });
        assert_eq!(p.explain(&e), "sq.poly:12: segments 5 and 6 cross");
        let e = PslgError::CrossingSegments { segments: [1, 4] };
        assert_eq!(p.explain(&e), "sq.poly:9: segments 2 and 5 cross; segment 5 is at sq.poly:12");
        let mut q = p.pslg.clone();
        q.segments.pop();
        q.segment_markers.pop();
        assert_eq!(p.explain(&Mesh::from_pslg(&q).unwrap_err()), "sq.poly:15: hole point 2 lies outside the domain");
        assert_eq!(p.hole(1), "sq.poly:15: hole 2");
        let e = PslgError::Mesh(MeshError::NonFiniteCoordinate { vertex: 2, axis: 1, value: f64::NAN });
        assert_eq!(p.explain(&e), "sq.poly:4: point 3: coordinate y is NaN (not finite)");
        let e = PslgError::DuplicatePoint { first: 0, second: 3 };
        assert_eq!(p.explain(&e), "sq.poly:5: points 1 and 4 have the same coordinates; point 1 is at sq.poly:2");
        assert_eq!(p.explain(&PslgError::UnboundedDomain).split(':').next(), Some("sq.poly"));
        // Vertices from a .node file are named there.
        let nodes = read_node("sq.node", "4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n\n3 0 1\n").unwrap();
        let p = read_poly("sq.poly", "0 2 0 0\n1 0\n0 0 1\n0\n", Some(&nodes)).unwrap();
        let e = PslgError::SegmentThroughPoint { segment: 0, point: 3 };
        let want = "sq.poly:3: segment 0 passes through point 3 (split the segment there); point 3 is at sq.node:6";
        assert_eq!(p.explain(&e), want);
        let e = PslgError::Mesh(MeshError::CoordinateOutOfRange { vertex: 3, axis: 0, value: 1e200 });
        assert!(p.explain(&e).starts_with("sq.node:6: point 3: coordinate x"), "{}", p.explain(&e));
    }

    #[test]
    fn node_ele_round_trip() {
        let mut p = crate::generate::pslg_square_with_holes(2);
        p.regions.push(Region { point: [1e-3, 1e-3], id: 4, max_area: -1.0 });
        let mut m = Mesh::from_pslg(&p).unwrap();
        m.refine_quality(
            &crate::QualityParams { min_angle_deg: Some(25.0), max_area: Some(0.01), ..Default::default() },
            None,
            None,
        )
        .unwrap();
        m.mark_near([0.3, 0.7], 0.1).unwrap();
        m.refine();
        let (mut node, mut ele) = (Vec::new(), Vec::new());
        write_node_ele(&m, &mut node, &mut ele).unwrap();
        let node = String::from_utf8(node).unwrap();
        assert!(node.starts_with(&format!("{} 2 0 1\n1 ", m.num_vertices())), "{node}");
        let nodes = read_node("m.node", &node).unwrap();
        assert_eq!(nodes.first_index, 1);
        assert_eq!(nodes.vertices, m.vertices());
        assert!(nodes.markers.iter().any(|&k| k != 0));
        let back = read_ele("m.ele", std::str::from_utf8(&ele).unwrap(), &nodes).unwrap();
        assert_eq!(back.num_triangles(), m.num_triangles());
        for t in 0..m.num_triangles() as u32 {
            assert_eq!(back.triangle(t), m.triangle(t));
            assert_eq!(back.triangle_marker(t), m.triangle_marker(t));
        }
        assert!((0..m.num_triangles() as u32).any(|t| m.triangle_marker(t) == 4));
    }
}
