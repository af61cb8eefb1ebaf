//! gmsh `.msh` files: read MSH 4.1 and 2.x ASCII, write MSH 4.1 and 2.2 ASCII.
//!
//! Nodes are 2-D (z is ignored on reading and written as 0); triangles
//! (element type 2) become the mesh, their physical tag its triangle markers
//! (regions); line elements (type 1) give the edge markers of the triangle
//! edges they lie on, by their physical tag. In MSH 2 the physical tag is an
//! element's first tag (0 when it has none). In MSH 4.1 it is the first
//! physical tag of the element's entity in `$Entities` (0 when that entity
//! has none); a file without `$Entities` uses the entity tag. Other element
//! types (points, quadrangles, ...) are skipped and counted. Vertices are
//! numbered in the order of their node tags, triangles in the order of their
//! element tags.

use super::tokens::{syntax, Tokens};
use super::ReadError;
use crate::mesh::{Mesh, NONE};
use std::collections::{BTreeMap, HashMap};

/// A read `.msh` file.
pub struct MshFile {
    pub mesh: Mesh,
    /// The `$MeshFormat` version, as written (`"2.2"`, `"4.1"`).
    pub version: String,
    /// Skipped elements: element type and how many.
    pub skipped: BTreeMap<i64, usize>,
    /// Line elements that are not an edge of any triangle (ignored).
    pub unmatched_lines: usize,
}

/// The next line of a section that must not end yet.
fn data<'a>(t: &mut Tokens<'a>, section: &str, what: &str) -> Result<(usize, Vec<&'a str>), ReadError> {
    match t.next_line() {
        None => Err(t.error(t.last(), format!("file ends inside ${section}, expected {what}"))),
        Some((l, w)) if w[0].starts_with('$') => {
            Err(t.error(l, format!("${section} ends here ({}), expected {what}", w[0])))
        }
        Some(x) => Ok(x),
    }
}

/// The `$End` line of `section`, after `what`.
fn end(t: &mut Tokens, section: &str, what: &str) -> Result<(), ReadError> {
    match t.next_line() {
        Some((_, w)) if w[0] == format!("$End{section}") => Ok(()),
        Some((l, w)) => Err(t.error(l, format!("expected $End{section} after {what}, found {:?}", w.join(" ")))),
        None => Err(t.error(t.last(), format!("file ends without $End{section}"))),
    }
}

/// An element read from the file, before node tags are resolved.
pub(crate) struct Element {
    pub line: usize,
    pub tag: u64,
    pub kind: i64,
    pub physical: i32,
    pub nodes: Vec<u64>,
}

/// The nodes and elements of a `.msh` file, before they become a mesh: what
/// the triangle reader here and the tetrahedron reader (`formats::tet`) share.
pub(crate) struct Parsed {
    pub version: String,
    /// Coordinates in the order of the node tags, and each node's tag and line.
    pub nodes: Vec<(u64, [f64; 3], usize)>,
    index: HashMap<u64, u32>,
    /// In the order of their element tags.
    pub elements: Vec<Element>,
}

impl Parsed {
    /// The 0-based vertex of node `tag`, used by element `e` (`file` for errors).
    pub fn vertex(&self, file: &str, e: &Element, tag: u64) -> Result<u32, ReadError> {
        self.index
            .get(&tag)
            .copied()
            .ok_or_else(|| syntax(file, e.line, format!("element {} uses node {tag}, which is not in $Nodes", e.tag)))
    }

    /// The vertices of element `e`, which must have `N` nodes.
    pub fn corners<const N: usize>(&self, file: &str, e: &Element) -> Result<[u32; N], ReadError> {
        if e.nodes.len() != N {
            let message = format!("element {} of type {} has {} nodes, expected {N}", e.tag, e.kind, e.nodes.len());
            return Err(syntax(file, e.line, message));
        }
        let mut v = [0u32; N];
        for (k, &t) in e.nodes.iter().enumerate() {
            v[k] = self.vertex(file, e, t)?;
        }
        Ok(v)
    }
}

/// Reads the sections of a gmsh `.msh` file (ASCII, version 2.x or 4.1);
/// `file` names it in errors.
pub(crate) fn parse(file: &str, text: &str) -> Result<Parsed, ReadError> {
    let mut t = Tokens::new(file, text);
    let mut version: Option<(String, u32)> = None;
    let mut entities: Option<HashMap<(u8, i64), i32>> = None;
    let mut nodes: Vec<(u64, [f64; 3], usize)> = Vec::new();
    let mut elements: Vec<Element> = Vec::new();
    let mut seen_nodes = false;
    while let Some((l, w)) = t.next_line() {
        let name = w[0];
        let Some(section) = name.strip_prefix('$') else {
            return Err(t.error(l, format!("expected a section ($Name), found {:?}", w.join(" "))));
        };
        if version.is_none() && section != "MeshFormat" {
            return Err(t.error(l, format!("not a gmsh .msh file: expected $MeshFormat, found {name}")));
        }
        match section {
            "MeshFormat" => {
                let (lf, f) = data(&mut t, "MeshFormat", "version file-type data-size")?;
                let v = f[0];
                let major = match v.split('.').next() {
                    Some("2") => 2,
                    Some("4") if v == "4.1" => 4,
                    Some("4") => return Err(t.error(lf, format!("MSH version {v}: only 4.1 and 2.x are read"))),
                    _ => return Err(t.error(lf, format!("MSH version {v:?}: only 4.1 and 2.x are read"))),
                };
                let kind: i32 = t.field(lf, &f, 1, "file type")?;
                if kind != 0 {
                    return Err(t.error(lf, "binary .msh files are not read (file type 1): save as ASCII".into()));
                }
                end(&mut t, "MeshFormat", "the version line")?;
                version = Some((v.to_string(), major));
            }
            "Entities" if version.as_ref().is_some_and(|v| v.1 == 4) => {
                entities = Some(read_entities(&mut t)?);
            }
            "Nodes" => {
                if seen_nodes {
                    return Err(t.error(l, "a second $Nodes section".into()));
                }
                seen_nodes = true;
                if version.as_ref().unwrap().1 == 2 {
                    read_nodes2(&mut t, &mut nodes)?;
                } else {
                    read_nodes4(&mut t, &mut nodes)?;
                }
            }
            "Elements" => {
                if version.as_ref().unwrap().1 == 2 {
                    read_elements2(&mut t, &mut elements)?;
                } else {
                    read_elements4(&mut t, entities.as_ref(), &mut elements)?;
                }
            }
            _ => {
                // A section lepp does not use ($PhysicalNames, $NodeData, ...).
                let closing = format!("$End{section}");
                loop {
                    match t.next_line() {
                        None => return Err(t.error(l, format!("${section} has no {closing}"))),
                        Some((_, x)) if x[0] == closing => break,
                        _ => {}
                    }
                }
            }
        }
    }
    let Some((version, _)) = version else { return Err(t.error(1, "empty file: expected $MeshFormat".into())) };
    if !seen_nodes {
        return Err(t.error(t.last(), "no $Nodes section".into()));
    }
    nodes.sort_by_key(|n| n.0);
    let mut index = HashMap::with_capacity(nodes.len());
    for (k, n) in nodes.iter().enumerate() {
        if let Some(first) = index.insert(n.0, k as u32) {
            let line = nodes[first as usize].2.max(n.2);
            return Err(t.error(line, format!("node tag {} appears twice", n.0)));
        }
    }
    elements.sort_by_key(|e| e.tag);
    Ok(Parsed { version, nodes, index, elements })
}

/// Reads a gmsh `.msh` file (ASCII, version 2.x or 4.1); `file` names it in errors.
pub fn read_msh(file: &str, text: &str) -> Result<MshFile, ReadError> {
    let parsed = parse(file, text)?;
    let t = Tokens::new(file, text);
    let mut skipped = BTreeMap::new();
    let mut tris = Vec::new();
    let mut regions = Vec::new();
    let mut lines: Vec<([u32; 2], i32, usize)> = Vec::new();
    for e in &parsed.elements {
        match e.kind {
            1 => {
                let v: [u32; 2] = parsed.corners(file, e)?;
                lines.push(([v[0].min(v[1]), v[0].max(v[1])], e.physical, e.line));
            }
            2 => {
                tris.push(parsed.corners(file, e)?);
                regions.push(e.physical);
            }
            _ => *skipped.entry(e.kind).or_insert(0) += 1,
        }
    }
    let vertices: Vec<[f64; 2]> = parsed.nodes.iter().map(|n| [n.1[0], n.1[1]]).collect();
    let mut mesh = Mesh::from_triangles(vertices, &tris).map_err(ReadError::Mesh)?;
    mesh.set_triangle_markers(&regions).map_err(ReadError::Mesh)?;
    let mut unmatched_lines = 0;
    if !lines.is_empty() {
        let mut edge = HashMap::with_capacity(lines.len());
        for &(key, m, l) in &lines {
            if let Some(old) = edge.insert(key, m) {
                if old != m && old != 0 && m != 0 {
                    return Err(t.error(l, format!("edge {key:?} is given the physical tags {old} and {m}")));
                }
                if m == 0 {
                    edge.insert(key, old);
                }
            }
        }
        let mut used = 0;
        let mut markers = Vec::with_capacity(mesh.num_triangles());
        for t in 0..mesh.num_triangles() as u32 {
            let v = mesh.triangle(t);
            let n = mesh.neighbors(t);
            let mut mk = [0i32; 3];
            for i in 0..3 {
                let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                if let Some(&m) = edge.get(&[a.min(b), a.max(b)]) {
                    mk[i] = m;
                    // Count each edge once: from its smaller triangle or the boundary.
                    if n[i] == NONE || n[i] > t {
                        used += 1;
                    }
                }
            }
            markers.push(mk);
        }
        unmatched_lines = edge.len() - used;
        mesh.set_edge_markers(&markers).map_err(ReadError::Mesh)?;
    }
    Ok(MshFile { mesh, version: parsed.version, skipped, unmatched_lines })
}

fn read_entities(t: &mut Tokens) -> Result<HashMap<(u8, i64), i32>, ReadError> {
    let (l, w) = data(t, "Entities", "numPoints numCurves numSurfaces numVolumes")?;
    let mut counts = [0usize; 4];
    for (k, n) in counts.iter_mut().enumerate() {
        *n = t.field(l, &w, k, "entity count")?;
    }
    let mut out = HashMap::new();
    for (dim, &n) in counts.iter().enumerate() {
        for k in 0..n {
            let (le, e) = data(t, "Entities", &format!("entity {} of dimension {dim} ({n} promised)", k + 1))?;
            let tag: i64 = t.field(le, &e, 0, "entity tag")?;
            // Points: tag x y z; others: tag minX minY minZ maxX maxY maxZ.
            let at = if dim == 0 { 4 } else { 7 };
            let np: usize = t.field(le, &e, at, "number of physical tags")?;
            let physical = if np > 0 { t.field(le, &e, at + 1, "physical tag")? } else { 0 };
            out.insert((dim as u8, tag), physical);
        }
    }
    end(t, "Entities", &format!("{} entities", counts.iter().sum::<usize>()))?;
    Ok(out)
}

/// The coordinates at word `k` of a node line; a missing z is 0 (the 2-D
/// reader has always taken `x y` lines).
fn point(t: &Tokens, line: usize, words: &[&str], k: usize) -> Result<[f64; 3], ReadError> {
    let z = if words.len() > k + 2 { t.field(line, words, k + 2, "z")? } else { 0.0 };
    Ok([t.field(line, words, k, "x")?, t.field(line, words, k + 1, "y")?, z])
}

fn read_nodes2(t: &mut Tokens, nodes: &mut Vec<(u64, [f64; 3], usize)>) -> Result<(), ReadError> {
    let (l, w) = data(t, "Nodes", "the number of nodes")?;
    let n: usize = t.field(l, &w, 0, "number of nodes")?;
    nodes.reserve(n.min(1 << 24));
    for k in 0..n {
        let (ln, x) = data(t, "Nodes", &format!("node {} ({n} promised on line {l})", k + 1))?;
        nodes.push((t.field(ln, &x, 0, "node tag")?, point(t, ln, &x, 1)?, ln));
    }
    end(t, "Nodes", &format!("the {n} nodes promised on line {l}"))
}

fn read_nodes4(t: &mut Tokens, nodes: &mut Vec<(u64, [f64; 3], usize)>) -> Result<(), ReadError> {
    let (l, w) = data(t, "Nodes", "numEntityBlocks numNodes minNodeTag maxNodeTag")?;
    let blocks: usize = t.field(l, &w, 0, "number of entity blocks")?;
    let n: usize = t.field(l, &w, 1, "number of nodes")?;
    nodes.reserve(n.min(1 << 24));
    for _ in 0..blocks {
        let (lb, b) = data(t, "Nodes", "entityDim entityTag parametric numNodesInBlock")?;
        let m: usize = t.field(lb, &b, 3, "number of nodes in block")?;
        let first = nodes.len();
        for k in 0..m {
            let (ln, x) = data(t, "Nodes", &format!("node tag {} of the block on line {lb}", k + 1))?;
            nodes.push((t.field(ln, &x, 0, "node tag")?, [0.0; 3], ln));
        }
        for k in 0..m {
            let (ln, x) = data(t, "Nodes", &format!("coordinates {} of the block on line {lb}", k + 1))?;
            nodes[first + k].1 = point(t, ln, &x, 0)?;
        }
        if nodes.len() > n {
            return Err(t.error(lb, format!("more nodes than the {n} promised on line {l}")));
        }
    }
    if nodes.len() != n {
        return Err(t.error(l, format!("{n} nodes promised, the {blocks} blocks hold {}", nodes.len())));
    }
    end(t, "Nodes", &format!("the {blocks} node blocks promised on line {l}"))
}

fn read_elements2(t: &mut Tokens, out: &mut Vec<Element>) -> Result<(), ReadError> {
    let (l, w) = data(t, "Elements", "the number of elements")?;
    let n: usize = t.field(l, &w, 0, "number of elements")?;
    out.reserve(n.min(1 << 24));
    for k in 0..n {
        let (le, e) = data(t, "Elements", &format!("element {} ({n} promised on line {l})", k + 1))?;
        let ntags: usize = t.field(le, &e, 2, "number of tags")?;
        if ntags > e.len() - 3 {
            return Err(t.error(le, format!("{ntags} tags promised, the line has {}", e.len() - 3)));
        }
        let physical = if ntags > 0 { t.field(le, &e, 3, "physical tag")? } else { 0 };
        let nodes = (3 + ntags..e.len()).map(|k| t.field(le, &e, k, "node tag")).collect::<Result<_, _>>()?;
        out.push(Element {
            line: le,
            tag: t.field(le, &e, 0, "element tag")?,
            kind: t.field(le, &e, 1, "element type")?,
            physical,
            nodes,
        });
    }
    end(t, "Elements", &format!("the {n} elements promised on line {l}"))
}

fn read_elements4(
    t: &mut Tokens,
    entities: Option<&HashMap<(u8, i64), i32>>,
    out: &mut Vec<Element>,
) -> Result<(), ReadError> {
    let (l, w) = data(t, "Elements", "numEntityBlocks numElements minElementTag maxElementTag")?;
    let blocks: usize = t.field(l, &w, 0, "number of entity blocks")?;
    let n: usize = t.field(l, &w, 1, "number of elements")?;
    out.reserve(n.min(1 << 24));
    let first = out.len();
    for _ in 0..blocks {
        let (lb, b) = data(t, "Elements", "entityDim entityTag elementType numElementsInBlock")?;
        let dim: u8 = t.field(lb, &b, 0, "entity dimension")?;
        let tag: i64 = t.field(lb, &b, 1, "entity tag")?;
        let kind: i64 = t.field(lb, &b, 2, "element type")?;
        let m: usize = t.field(lb, &b, 3, "number of elements in block")?;
        let physical = match entities {
            Some(map) => *map
                .get(&(dim, tag))
                .ok_or_else(|| t.error(lb, format!("entity {tag} of dimension {dim} is not in $Entities")))?,
            None => i32::try_from(tag).map_err(|_| t.error(lb, format!("entity tag {tag} too large")))?,
        };
        for k in 0..m {
            let (le, e) = data(t, "Elements", &format!("element {} of the block on line {lb}", k + 1))?;
            let nodes = (1..e.len()).map(|k| t.field(le, &e, k, "node tag")).collect::<Result<_, _>>()?;
            out.push(Element { line: le, tag: t.field(le, &e, 0, "element tag")?, kind, physical, nodes });
        }
        if out.len() - first > n {
            return Err(t.error(lb, format!("more elements than the {n} promised on line {l}")));
        }
    }
    if out.len() - first != n {
        return Err(t.error(l, format!("{n} elements promised, the {blocks} blocks hold {}", out.len() - first)));
    }
    end(t, "Elements", &format!("the {blocks} element blocks promised on line {l}"))
}

/// Writes `mesh` as a gmsh MSH 4.1 ASCII file. One surface entity per region
/// (triangle marker) and one curve entity per edge marker; an entity's
/// physical tag is its marker, 0 included (gmsh drops the elements of
/// entities without a physical tag when it saves a file that has some). Line elements: every
/// boundary edge and every interior edge with a non-zero marker. Node tag
/// `i + 1` is vertex `i` (unused vertices included), element tag `t + 1`
/// triangle `t`; numbers are written in the shortest form that reads back
/// exactly, so [`read_msh`] gives back the same vertices, triangles, regions
/// and edge markers.
pub fn write_msh(mesh: &Mesh, out: &mut impl std::io::Write) -> std::io::Result<()> {
    use std::io::Write;
    let nt = mesh.num_triangles();
    let nv = mesh.num_vertices();
    // Distinct markers, in order, each with its entity tag (1, 2, ...).
    let mut regions: BTreeMap<i32, Vec<u32>> = BTreeMap::new();
    for t in 0..nt as u32 {
        regions.entry(mesh.triangle_marker(t)).or_default().push(t);
    }
    if regions.is_empty() {
        regions.insert(0, Vec::new());
    }
    let mut curves: BTreeMap<i32, Vec<[u32; 2]>> = BTreeMap::new();
    for (e, m) in super::edges_to_write(mesh) {
        curves.entry(m).or_default().push(e);
    }
    let (mut lo, mut hi) = crate::geometry::bounding_box(mesh.vertices().iter().copied());
    if nv == 0 {
        (lo, hi) = ([0.0; 2], [0.0; 2]);
    }
    let bbox = format!("{:?} {:?} 0 {:?} {:?} 0", lo[0], lo[1], hi[0], hi[1]);
    let mut w = std::io::BufWriter::new(out);
    writeln!(w, "$MeshFormat\n4.1 0 8\n$EndMeshFormat")?;
    writeln!(w, "$Entities\n0 {} {} 0", curves.len(), regions.len())?;
    for (k, &m) in curves.keys().enumerate() {
        writeln!(w, "{} {bbox} 1 {m} 0", k + 1)?;
    }
    for (k, &m) in regions.keys().enumerate() {
        writeln!(w, "{} {bbox} 1 {m} 0", k + 1)?;
    }
    writeln!(w, "$EndEntities")?;
    // All nodes in the first surface's block.
    writeln!(w, "$Nodes\n1 {nv} {} {nv}", nv.min(1))?;
    writeln!(w, "2 1 0 {nv}")?;
    for i in 0..nv {
        writeln!(w, "{}", i + 1)?;
    }
    for p in mesh.vertices() {
        writeln!(w, "{:?} {:?} 0", p[0], p[1])?;
    }
    writeln!(w, "$EndNodes")?;
    let nl: usize = curves.values().map(Vec::len).sum();
    let ne = nt + nl;
    let blocks = regions.values().filter(|r| !r.is_empty()).count() + curves.len();
    writeln!(w, "$Elements\n{blocks} {ne} {} {ne}", ne.min(1))?;
    for (k, tris) in regions.values().enumerate().filter(|(_, r)| !r.is_empty()) {
        writeln!(w, "2 {} 2 {}", k + 1, tris.len())?;
        for &t in tris {
            let v = mesh.triangle(t);
            writeln!(w, "{} {} {} {}", t + 1, v[0] + 1, v[1] + 1, v[2] + 1)?;
        }
    }
    let mut tag = nt;
    for (k, edges) in curves.values().enumerate() {
        writeln!(w, "1 {} 1 {}", k + 1, edges.len())?;
        for e in edges {
            tag += 1;
            writeln!(w, "{tag} {} {}", e[0] + 1, e[1] + 1)?;
        }
    }
    writeln!(w, "$EndElements")?;
    w.flush()
}

/// Writes `mesh` as a gmsh MSH 2.2 ASCII file, which older codes read:
/// triangles (type 2) with their region as physical tag, then line elements
/// (type 1) with their edge marker as physical tag, for every boundary edge
/// and every interior edge with a non-zero marker. The elementary tag
/// numbers the distinct markers of each dimension (1, 2, ... in increasing
/// order, as the entities of [`write_msh`]); `$PhysicalNames` names the
/// non-zero ones (`"region 3"`, `"edge marker 7"`). Node tag `i + 1` is
/// vertex `i` (unused vertices included), element tag `t + 1` triangle `t`;
/// numbers are written in the shortest form that reads back exactly, so
/// [`read_msh`] gives back the same vertices, triangles, regions and edge
/// markers. A marker 0 is written as physical tag 0, which MSH 2.2 has for
/// "no physical group": gmsh reads such elements but drops them when it
/// saves a file whose other elements have groups (MSH 4.1, [`write_msh`],
/// gives 0 a group of its own).
pub fn write_msh22(mesh: &Mesh, out: &mut impl std::io::Write) -> std::io::Result<()> {
    use std::io::Write;
    let nt = mesh.num_triangles();
    let regions: BTreeMap<i32, usize> = (0..nt as u32).map(|t| (mesh.triangle_marker(t), 0)).collect();
    let regions: BTreeMap<i32, usize> = regions.keys().enumerate().map(|(k, &m)| (m, k + 1)).collect();
    let edges = super::edges_to_write(mesh);
    let curves: BTreeMap<i32, usize> = edges.iter().map(|e| (e.1, 0)).collect();
    let curves: BTreeMap<i32, usize> = curves.keys().enumerate().map(|(k, &m)| (m, k + 1)).collect();
    let mut w = std::io::BufWriter::new(out);
    writeln!(w, "$MeshFormat\n2.2 0 8\n$EndMeshFormat")?;
    let named = regions.keys().chain(curves.keys()).filter(|&&m| m != 0).count();
    if named > 0 {
        writeln!(w, "$PhysicalNames\n{named}")?;
        for &m in curves.keys().filter(|&&m| m != 0) {
            writeln!(w, "1 {m} \"edge marker {m}\"")?;
        }
        for &m in regions.keys().filter(|&&m| m != 0) {
            writeln!(w, "2 {m} \"region {m}\"")?;
        }
        writeln!(w, "$EndPhysicalNames")?;
    }
    writeln!(w, "$Nodes\n{}", mesh.num_vertices())?;
    for (i, p) in mesh.vertices().iter().enumerate() {
        writeln!(w, "{} {:?} {:?} 0", i + 1, p[0], p[1])?;
    }
    writeln!(w, "$EndNodes\n$Elements\n{}", nt + edges.len())?;
    for t in 0..nt as u32 {
        let (v, m) = (mesh.triangle(t), mesh.triangle_marker(t));
        writeln!(w, "{} 2 2 {m} {} {} {} {}", t + 1, regions[&m], v[0] + 1, v[1] + 1, v[2] + 1)?;
    }
    for (k, ([a, b], m)) in edges.into_iter().enumerate() {
        writeln!(w, "{} 1 2 {m} {} {} {}", nt + k + 1, curves[&m], a + 1, b + 1)?;
    }
    writeln!(w, "$EndElements")?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        match read_msh("t.msh", text) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("read:\n{text}"),
        }
    }

    const V2: &str = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n\
$Elements\n5\n1 15 2 0 1 1\n2 1 2 7 1 1 2\n3 2 2 3 1 1 2 3\n4 2 2 4 1 1 3 4\n5 1 2 8 2 3 4\n$EndElements\n";

    #[test]
    fn reads_v2_with_markers() {
        let f = read_msh("t.msh", V2).unwrap();
        assert_eq!(f.version, "2.2");
        assert_eq!(f.skipped.get(&15), Some(&1));
        assert_eq!(f.mesh.num_triangles(), 2);
        assert_eq!((f.mesh.triangle_marker(0), f.mesh.triangle_marker(1)), (3, 4));
        let mut marks: Vec<i32> = (0..2).flat_map(|t| f.mesh.edge_markers(t)).filter(|&m| m != 0).collect();
        marks.sort();
        assert_eq!(marks, [7, 8]);
        f.mesh.verify().unwrap();
    }

    #[test]
    fn v4_round_trip() {
        let f = read_msh("t.msh", V2).unwrap();
        let mut out = Vec::new();
        write_msh(&f.mesh, &mut out).unwrap();
        let g = read_msh("u.msh", std::str::from_utf8(&out).unwrap()).unwrap();
        assert_eq!(g.version, "4.1");
        assert_eq!(g.mesh.vertices(), f.mesh.vertices());
        for t in 0..2 {
            assert_eq!(g.mesh.triangle(t), f.mesh.triangle(t));
            assert_eq!(g.mesh.edge_markers(t), f.mesh.edge_markers(t));
            assert_eq!(g.mesh.triangle_marker(t), f.mesh.triangle_marker(t));
        }
        assert_eq!(g.unmatched_lines, 0);
    }

    const V4: &str = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n2 5 0 4\n4\n3\n2\n1\n\
0 1 0\n1 1 0\n1 0 0\n0 0 0\n$EndNodes\n$Elements\n2 3 1 3\n2 5 2 2\n2 1 2 3\n1 1 3 4\n1 9 1 1\n3 4 3\n$EndElements\n";

    #[test]
    fn v4_without_entities_uses_entity_tags() {
        let f = read_msh("t.msh", V4).unwrap();
        let m = &f.mesh;
        // Vertices in node-tag order.
        assert_eq!(m.vertices(), &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!((m.triangle_marker(0), m.triangle_marker(1)), (5, 5));
        let marks: Vec<i32> = (0..2).flat_map(|t| m.edge_markers(t)).filter(|&k| k != 0).collect();
        assert_eq!(marks, [9]);
        m.verify().unwrap();
        let with_entities =
            V4.replace("$Nodes", "$Entities\n0 1 1 0\n9 0 0 0 1 1 0 1 4 0\n5 0 0 0 1 1 0 0 0\n$EndEntities\n$Nodes");
        let g = read_msh("t.msh", &with_entities).unwrap();
        assert_eq!(g.mesh.triangle_marker(0), 0);
        let marks: Vec<i32> = (0..2).flat_map(|t| g.mesh.edge_markers(t)).filter(|&k| k != 0).collect();
        assert_eq!(marks, [4]);
    }

    #[test]
    fn v4_errors_name_the_line() {
        let e = err(&V4.replace("2 3 1 3", "2 4 1 3"));
        assert!(e.starts_with("t.msh:17: 4 elements promised, the 2 blocks hold 3"), "{e}");
        let e = err(&V4.replace("1 4 1 4", "1 5 1 5"));
        assert!(e.starts_with("t.msh:5: 5 nodes promised"), "{e}");
        let e = err(&V4.replace("\n3\n2\n1\n", "\n3\n2\n3\n"));
        assert!(e.starts_with("t.msh:10: node tag 3 appears twice"), "{e}");
        let e = err(&V4.replace("1 1 0\n1 0 0", "1 1 0\n$EndNodes"));
        assert!(e.starts_with("t.msh:13: $Nodes ends here"), "{e}");
        let with_entities = V4.replace("$Nodes", "$Entities\n0 1 0 0\n9 0 0 0 1 1 0 1 4 0\n$EndEntities\n$Nodes");
        let e = err(&with_entities);
        assert!(e.starts_with("t.msh:22: entity 5 of dimension 2 is not in $Entities"), "{e}");
    }

    #[test]
    fn errors_name_the_line() {
        assert!(
            err("$MeshFormat\n3.0 0 8\n$EndMeshFormat\n").starts_with("t.msh:2: MSH version"),
            "{}",
            err("$MeshFormat\n3.0 0 8\n$EndMeshFormat\n")
        );
        assert!(err("hello\n").starts_with("t.msh:1: expected a section"));
        assert!(err("$Nodes\n").starts_with("t.msh:1: not a gmsh"));
        assert!(err("$MeshFormat\n4.1 1 8\n$EndMeshFormat\n").contains("binary"));
        let short = V2.replace("$Nodes\n4", "$Nodes\n5");
        assert!(err(&short).starts_with("t.msh:10: $Nodes ends here"), "{}", err(&short));
        let missing = V2.replace("5 1 2 8 2 3 4", "5 1 2 8 2 3 9");
        assert!(err(&missing).starts_with("t.msh:17: element 5 uses node 9"), "{}", err(&missing));
        let bad = V2.replace("3 1 1 0", "3 1 x 0");
        assert!(err(&bad).starts_with("t.msh:8: y: cannot read \"x\""), "{}", err(&bad));
        let many = V2.replace("$Elements\n5", "$Elements\n4");
        assert!(err(&many).contains("expected $EndElements"), "{}", err(&many));
    }
}
