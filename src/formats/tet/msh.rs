//! Tetrahedra in gmsh `.msh` files: [`read_tet_msh`] (MSH 4.1 and 2.x ASCII,
//! through the triangle reader's parser, `formats::gmsh`) and
//! [`write_tet_msh`] (MSH 4.1 ASCII), regions and face markers as physical
//! tags.

use super::{Found, TetFile};
use crate::formats::gmsh::parse;
use crate::formats::ReadError;
use std::collections::BTreeMap;
use std::io::Write;

/// gmsh's element types: 3-node triangle, 4-node tetrahedron.
const TRIANGLE: i64 = 2;
const TETRAHEDRON: i64 = 4;

/// Reads the tetrahedra (element type 4, the physical tag their region) and
/// the marked faces (type 2, the physical tag their marker) of a `.msh` file;
/// `file` names it in errors. Points are numbered in the order of the node
/// tags, tetrahedra and faces in the order of their element tags. The
/// physical tag is found as [`crate::formats::read_msh`] finds it.
pub fn read_tet_msh(file: &str, text: &str) -> Result<TetFile, ReadError> {
    let parsed = parse(file, text)?;
    let mut found = Found::default();
    for e in &parsed.elements {
        match e.kind {
            TETRAHEDRON => {
                found.tetrahedra.push(parsed.corners(file, e)?);
                found.regions.push(e.physical);
            }
            TRIANGLE => found.faces.push((parsed.corners(file, e)?, e.physical)),
            k => found.skip(format!("of element type {k}")),
        }
    }
    let line = parsed.elements.last().map_or(1, |e| e.line);
    found.finish(file, line, parsed.nodes.iter().map(|n| n.1).collect())
}

/// Writes `file` as a gmsh MSH 4.1 ASCII file: one volume entity per region
/// and one surface entity per face marker, each with its marker as its
/// physical tag (0 included, as [`crate::formats::write_msh`] does). Node
/// tag `i + 1` is point `i`, element tag `t + 1` tetrahedron `t`, then the
/// faces; numbers in the shortest form that reads back exactly.
pub fn write_tet_msh(file: &TetFile, out: &mut impl Write) -> std::io::Result<()> {
    let (np, nt) = (file.points.len(), file.tetrahedra.len());
    let mut volumes: BTreeMap<i32, Vec<usize>> = BTreeMap::new();
    for (t, &r) in file.regions.iter().enumerate() {
        volumes.entry(r).or_default().push(t);
    }
    if volumes.is_empty() {
        volumes.insert(0, Vec::new());
    }
    let mut surfaces: BTreeMap<i32, Vec<usize>> = BTreeMap::new();
    for (f, face) in file.faces.iter().enumerate() {
        surfaces.entry(face.1).or_default().push(f);
    }
    let (lo, hi) = bounding_box(&file.points);
    let bbox = format!("{:?} {:?} {:?} {:?} {:?} {:?}", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    let mut w = std::io::BufWriter::new(out);
    writeln!(w, "$MeshFormat\n4.1 0 8\n$EndMeshFormat")?;
    writeln!(w, "$Entities\n0 0 {} {}", surfaces.len(), volumes.len())?;
    for (k, m) in surfaces.keys().chain(volumes.keys()).enumerate() {
        let tag = if k < surfaces.len() { k + 1 } else { k + 1 - surfaces.len() };
        writeln!(w, "{tag} {bbox} 1 {m} 0")?;
    }
    writeln!(w, "$EndEntities")?;
    // All nodes in the first volume's block.
    writeln!(w, "$Nodes\n1 {np} {} {np}\n3 1 0 {np}", np.min(1))?;
    for i in 1..=np {
        writeln!(w, "{i}")?;
    }
    for p in &file.points {
        writeln!(w, "{:?} {:?} {:?}", p[0], p[1], p[2])?;
    }
    writeln!(w, "$EndNodes")?;
    let ne = nt + file.faces.len();
    let blocks = volumes.values().filter(|v| !v.is_empty()).count() + surfaces.len();
    writeln!(w, "$Elements\n{blocks} {ne} {} {ne}", ne.min(1))?;
    for (k, tets) in volumes.values().enumerate().filter(|(_, v)| !v.is_empty()) {
        writeln!(w, "3 {} {TETRAHEDRON} {}", k + 1, tets.len())?;
        for &t in tets {
            let v = file.tetrahedra[t];
            writeln!(w, "{} {} {} {} {}", t + 1, v[0] + 1, v[1] + 1, v[2] + 1, v[3] + 1)?;
        }
    }
    for (k, faces) in surfaces.values().enumerate() {
        writeln!(w, "2 {} {TRIANGLE} {}", k + 1, faces.len())?;
        for &f in faces {
            let v = file.faces[f].0;
            writeln!(w, "{} {} {} {}", nt + f + 1, v[0] + 1, v[1] + 1, v[2] + 1)?;
        }
    }
    writeln!(w, "$EndElements")?;
    w.flush()
}

/// The smallest and largest coordinates (zeros for no points).
fn bounding_box(points: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    if points.is_empty() {
        return ([0.0; 3], [0.0; 3]);
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}
