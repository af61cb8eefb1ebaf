//! Triangle's files: `.node`, `.ele` and `.poly` read, `.node` + `.ele`
//! written. A `.node` or `.poly` file numbers its vertices from 0 or 1
//! (whichever its first vertex uses, as Triangle's `-z` does); `.ele`
//! triangles and `.poly` segments use the same numbering.

use super::tokens::Tokens;
use super::ReadError;
use crate::mesh::Mesh;
use crate::pslg::{Pslg, Region};

/// Vertices of a `.node` file and the number of its first vertex (0 or 1).
pub struct NodeFile {
    pub vertices: Vec<[f64; 2]>,
    /// Boundary markers per vertex (0 where the file has none).
    pub markers: Vec<i32>,
    pub first_index: i64,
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
    let n: usize = t.field(l0, head, 0, "vertex count")?;
    let attrs: usize = t.field(l0, head, 2, "attribute count")?;
    let has_marker = t.field::<usize>(l0, head, 3, "marker flag").unwrap_or(0) == 1;
    let mut out = NodeFile { vertices: Vec::with_capacity(n.min(1 << 24)), markers: Vec::new(), first_index: 0 };
    for k in 0..n {
        let (l, w) =
            t.next_line().ok_or_else(|| t.error(l0, format!("header promises {n} vertices, file ends after {k}")))?;
        let id: i64 = t.field(l, &w, 0, "vertex number")?;
        if k == 0 {
            out.first_index = id;
        }
        if id != out.first_index + k as i64 {
            return Err(t.error(l, format!("vertex number {id}, expected {}", out.first_index + k as i64)));
        }
        out.vertices.push([t.field(l, &w, 1, "x")?, t.field(l, &w, 2, "y")?]);
        out.markers.push(if has_marker { t.field(l, &w, 3 + attrs, "boundary marker")? } else { 0 });
    }
    if !(0..=1).contains(&out.first_index) {
        return Err(t.error(l0 + 1, format!("first vertex is numbered {}, not 0 or 1", out.first_index)));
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
    let mut tri = Vec::with_capacity(3 * n.min(1 << 24));
    let mut region = Vec::with_capacity(n.min(1 << 24));
    for k in 0..n {
        let (l, w) =
            t.next_line().ok_or_else(|| t.error(l0, format!("header promises {n} triangles, file ends after {k}")))?;
        for c in 1..=3 {
            let v: i64 = t.field(l, &w, c, "vertex index")?;
            tri.push(i32::try_from(v).map_err(|_| t.error(l, format!("vertex index {v} too large")))?);
        }
        region.push(if attrs > 0 { t.field::<f64>(l, &w, 1 + per, "region attribute")? as i32 } else { 0 });
    }
    let mut mesh = Mesh::from_numbered(nodes.vertices.clone(), &tri, nodes.first_index).map_err(ReadError::Mesh)?;
    mesh.set_triangle_markers(&region).map_err(ReadError::Mesh)?;
    Ok(mesh)
}

/// A `.poly` file: the PSLG, the numbering of its first vertex and the
/// vertex boundary markers (0 where the file has none).
pub struct PolyFile {
    pub pslg: Pslg,
    pub first_index: i64,
    pub point_markers: Vec<i32>,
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
    let mut out = PolyFile { pslg: Pslg::default(), first_index: 0, point_markers: Vec::new() };
    if n == 0 {
        let nodes = nodes.ok_or_else(|| t.error(l0, "no vertices here and no .node file given".into()))?;
        out.pslg.points = nodes.vertices.clone();
        out.point_markers = nodes.markers.clone();
        out.first_index = nodes.first_index;
    } else {
        let nf = vertices(&mut t, l0, &head)?;
        out.pslg.points = nf.vertices;
        out.point_markers = nf.markers;
        out.first_index = nf.first_index;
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
        out.pslg.segment_markers.push(if seg_marker { t.field(l, &w, 3, "segment marker")? } else { 0 });
    }
    let (lh, hhead) = t.next_line().ok_or_else(|| t.error(ls, "missing hole section".into()))?;
    let nh: usize = t.field(lh, &hhead, 0, "hole count")?;
    for k in 0..nh {
        let (l, w) =
            t.next_line().ok_or_else(|| t.error(lh, format!("header promises {nh} holes, file ends after {k}")))?;
        out.pslg.holes.push([t.field(l, &w, 1, "hole x")?, t.field(l, &w, 2, "hole y")?]);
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
        }
    }
    Ok(out)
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
        m.mark_near([0.3, 0.7], 0.1);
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
