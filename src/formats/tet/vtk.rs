//! Tetrahedra in VTK files: both readers ([`read_tet_vtu`], [`read_tet_vtk`])
//! take the points, cells and cell arrays the triangle readers find
//! (`formats::vtk`) and keep tetrahedra and triangles; [`write_tet_vtk`]
//! writes a legacy `UNSTRUCTURED_GRID` (the `.vtu` writer is `vtu.rs`).

use super::{corners, Found, TetFields, TetFile};
use crate::formats::tokens::syntax;
use crate::formats::vtk::{finite, scan_vtk, scan_vtu_bytes, Grid};
use crate::formats::ReadError;
use std::io::Write;

/// VTK's cell types of the cells written: tetrahedron and triangle.
pub(super) const VTK_TETRA: u8 = 10;
pub(super) const VTK_TRIANGLE: u8 = 5;

/// Reads the tetrahedra (cell type 10) and marked faces (triangles, cell
/// type 5 or 3-point polygons) of a `.vtu` file, its bytes (which may end in
/// raw appended data); `file` names it in errors.
pub fn read_tet_vtu(file: &str, bytes: &[u8]) -> Result<TetFile, ReadError> {
    from_grid(file, scan_vtu_bytes(file, bytes)?)
}

/// [`read_tet_vtu`] for a legacy `.vtk` file (ASCII `UNSTRUCTURED_GRID`).
pub fn read_tet_vtk(file: &str, text: &str) -> Result<TetFile, ReadError> {
    from_grid(file, scan_vtk(file, text)?)
}

/// The tetrahedra and triangles of `grid`, their `region` values (a
/// tetrahedron's region, a triangle's marker); other cells are noted.
fn from_grid(file: &str, grid: Grid) -> Result<TetFile, ReadError> {
    let Grid { xyz, cells, arrays } = grid;
    let np = xyz.len() / 3;
    let n = cells.kind.len();
    let region = match arrays.region {
        Some((v, line)) if v.len() != n => {
            return Err(syntax(file, line, format!("cell array region has {} values for {n} cells", v.len())))
        }
        Some((v, line)) => {
            let fit = |x: i64| i32::try_from(x).map_err(|_| syntax(file, line, format!("region {x} too large")));
            v.into_iter().map(fit).collect::<Result<Vec<i32>, _>>()?
        }
        None => vec![0; n],
    };
    let mut found = Found::default();
    for (c, &region) in region.iter().enumerate() {
        let (v, line) = (cells.corners(c), cells.line[c]);
        match (cells.kind[c], v.len()) {
            (VTK_TETRA, 4) => {
                found.tetrahedra.push(corners(file, line, v, (np, 0))?);
                found.regions.push(region);
            }
            (VTK_TRIANGLE | 7, 3) => found.faces.push((corners(file, line, v, (np, 0))?, region)),
            (VTK_TETRA | VTK_TRIANGLE, k) => {
                return Err(syntax(file, line, format!("cell {c} of type {} has {k} points", cells.kind[c])))
            }
            (k, _) => found.skip(format!("of VTK type {k}")),
        }
    }
    let points = xyz.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    found.finish(file, cells.line.last().copied().unwrap_or(1), points)
}

/// Writes `file` as a legacy VTK file (ASCII, version 4.2,
/// `UNSTRUCTURED_GRID`): tetrahedra (type 10), then the marked faces
/// (type 5); cell data `region` (regions, then face markers) and the cell
/// fields (0 on faces), point data the point fields, all as `SCALARS`.
/// Coordinates in the shortest form that reads back exactly.
pub fn write_tet_vtk(file: &TetFile, fields: &TetFields, out: &mut impl Write) -> std::io::Result<()> {
    let (np, nt, nf) = (file.points.len(), file.tetrahedra.len(), file.faces.len());
    let mut w = std::io::BufWriter::new(out);
    writeln!(w, "# vtk DataFile Version 4.2\nlepp tetrahedral mesh: {np} points, {nt} tetrahedra, {nf} faces")?;
    writeln!(w, "ASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {np} double")?;
    for p in &file.points {
        writeln!(w, "{:?} {:?} {:?}", p[0], p[1], p[2])?;
    }
    writeln!(w, "CELLS {} {}", nt + nf, 5 * nt + 4 * nf)?;
    for t in &file.tetrahedra {
        writeln!(w, "4 {} {} {} {}", t[0], t[1], t[2], t[3])?;
    }
    for (f, _) in &file.faces {
        writeln!(w, "3 {} {} {}", f[0], f[1], f[2])?;
    }
    writeln!(w, "CELL_TYPES {}", nt + nf)?;
    for k in 0..nt + nf {
        writeln!(w, "{}", if k < nt { VTK_TETRA } else { VTK_TRIANGLE })?;
    }
    writeln!(w, "CELL_DATA {}\nSCALARS region int 1\nLOOKUP_TABLE default", nt + nf)?;
    for r in file.regions.iter().chain(file.faces.iter().map(|f| &f.1)) {
        writeln!(w, "{r}")?;
    }
    for (name, values) in fields.cells {
        writeln!(w, "SCALARS {} double 1\nLOOKUP_TABLE default", word(name))?;
        for x in values.iter().copied().chain(std::iter::repeat(0.0).take(nf)) {
            writeln!(w, "{:?}", finite(x))?;
        }
    }
    if !fields.points.is_empty() {
        writeln!(w, "POINT_DATA {np}")?;
    }
    for (name, values) in fields.points {
        writeln!(w, "SCALARS {} double 1\nLOOKUP_TABLE default", word(name))?;
        for &x in values.iter() {
            writeln!(w, "{:?}", finite(x))?;
        }
    }
    w.flush()
}

/// A field name as one word (legacy files split names at white space).
fn word(name: &str) -> String {
    name.replace(char::is_whitespace, "_")
}
