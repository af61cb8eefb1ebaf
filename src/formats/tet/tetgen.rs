//! TetGen's files: `.node` (3-D points), `.ele` (tetrahedra, the region as
//! the first attribute) and `.face` (marked faces), read by [`read_tetgen`]
//! with the line readers Triangle's files use (`formats::triangle`) and
//! written by [`write_tetgen`]. Numbering from 0 or 1, as the `.node` file's
//! first point has it (TetGen's `-z`).

use super::{corners, Found, TetFile};
use crate::formats::tokens::Tokens;
use crate::formats::triangle::{cells, points};
use crate::formats::ReadError;
use std::io::Write;

/// The first line of a file, which must exist.
fn header<'a>(t: &mut Tokens<'a>) -> Result<(usize, Vec<&'a str>), ReadError> {
    t.next_line().ok_or_else(|| t.error(1, "empty file".into()))
}

/// The dimension a `.node` file's header gives (3 for TetGen, 2 for Triangle).
pub(super) fn dimension(file: &str, text: &str) -> Result<usize, ReadError> {
    let mut t = Tokens::with_comments(file, text);
    let (l, head) = header(&mut t)?;
    t.field(l, &head, 1, "dimension")
}

/// Reads TetGen's `.node` and `.ele` files and, if given, the `.face` file,
/// each as (name, text): the names are for errors.
pub fn read_tetgen(node: (&str, &str), ele: (&str, &str), face: Option<(&str, &str)>) -> Result<TetFile, ReadError> {
    let mut t = Tokens::with_comments(node.0, node.1);
    let (l0, head) = header(&mut t)?;
    let dim: usize = t.field(l0, &head, 1, "dimension")?;
    if dim != 3 {
        return Err(t.error(l0, format!("dimension {dim}: a TetGen .node file has 3 (2 is Triangle's)")));
    }
    let p = points(&mut t, l0, &head, 3)?;
    let points: Vec<[f64; 3]> = p.coords.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let range = (points.len(), p.first_index);
    let mut found = Found::default();
    let mut t = Tokens::with_comments(ele.0, ele.1);
    let (l1, head) = header(&mut t)?;
    let n: usize = t.field(l1, &head, 0, "tetrahedron count")?;
    let per: usize = t.field(l1, &head, 1, "nodes per tetrahedron")?;
    let attrs: usize = t.field(l1, &head, 2, "attribute count").unwrap_or(0);
    if per != 4 && per != 10 {
        return Err(t.error(l1, format!("{per} nodes per tetrahedron: TetGen writes 4 or 10")));
    }
    let c = cells(&mut t, l1, (n, per, 4), (attrs > 0).then_some("region attribute"), "tetrahedra")?;
    for (k, v) in c.vertices.chunks_exact(4).enumerate() {
        found.tetrahedra.push(corners(ele.0, c.lines[k], v, range)?);
    }
    found.regions = c.attribute;
    if let Some((name, text)) = face {
        let mut t = Tokens::with_comments(name, text);
        let (l2, head) = header(&mut t)?;
        let n: usize = t.field(l2, &head, 0, "face count")?;
        let marked = t.field::<usize>(l2, &head, 1, "marker flag").unwrap_or(0) == 1;
        let c = cells(&mut t, l2, (n, 3, 3), marked.then_some("boundary marker"), "faces")?;
        for (k, v) in c.vertices.chunks_exact(3).enumerate() {
            found.faces.push((corners(name, c.lines[k], v, range)?, c.attribute[k]));
        }
    }
    found.finish(ele.0, l1, points)
}

/// Writes `file` as TetGen's `.node` (to `node`), `.ele` (to `ele`, the
/// region as its one attribute) and, when given, `.face` (its markers),
/// numbered from 1 as TetGen numbers; coordinates in the shortest form that
/// reads back exactly.
pub fn write_tetgen(
    file: &TetFile,
    node: &mut impl Write,
    ele: &mut impl Write,
    face: Option<&mut impl Write>,
) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(node);
    writeln!(w, "{} 3 0 0", file.points.len())?;
    for (i, p) in file.points.iter().enumerate() {
        writeln!(w, "{} {:?} {:?} {:?}", i + 1, p[0], p[1], p[2])?;
    }
    w.flush()?;
    let mut w = std::io::BufWriter::new(ele);
    writeln!(w, "{} 4 1", file.tetrahedra.len())?;
    for (t, (v, r)) in file.tetrahedra.iter().zip(&file.regions).enumerate() {
        writeln!(w, "{} {} {} {} {} {r}", t + 1, v[0] + 1, v[1] + 1, v[2] + 1, v[3] + 1)?;
    }
    w.flush()?;
    if let Some(face) = face {
        let mut w = std::io::BufWriter::new(face);
        writeln!(w, "{} 1", file.faces.len())?;
        for (f, (v, m)) in file.faces.iter().enumerate() {
            writeln!(w, "{} {} {} {} {m}", f + 1, v[0] + 1, v[1] + 1, v[2] + 1)?;
        }
        w.flush()?;
    }
    Ok(())
}
