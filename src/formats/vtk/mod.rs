//! VTK files: the XML `.vtu` format (UnstructuredGrid) written by
//! [`write_vtu`] (ASCII) or [`write_vtu_encoded`] (ASCII, base64 binary or
//! zlib-compressed binary, [`VtkEncoding`]) and read by [`read_vtu`] (all
//! three; raw appended data too when read from the file's bytes, as
//! [`crate::formats::read_file`] does); the legacy `.vtk` format read by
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
//!
//! The code, one file per concept: `legacy.rs` (the legacy `.vtk` writer and
//! its token-based reader), `xml.rs` (the `.vtu` writers and the XML
//! reader), `encoding.rs` (base64, zlib and VTK's binary block headers, for
//! `.vtu` binary data arrays). This file holds what they share: the
//! measures both writers write, and the readers' common end (the points,
//! cells and cell arrays found, a `Grid`, made a [`VtkMesh`] by `assemble`;
//! `formats::tet` takes the tetrahedra of the same `Grid`).

mod encoding;
mod legacy;
mod xml;

pub(crate) use encoding::binary_body;
pub(crate) use legacy::scan_vtk;
pub use legacy::{read_vtk, write_vtk};
pub use xml::{read_vtu, write_vtu, write_vtu_encoded, VtkEncoding};
pub(crate) use xml::{read_vtu_bytes, scan_vtu_bytes};

use super::tokens::syntax;
use super::ReadError;
use crate::mesh::Mesh;
use crate::quality::TriangleQuality;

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

/// Capacity for `n` items of at least `bytes_each` bytes of `text`: never
/// more than the text could hold, whatever a header claims.
fn cap(n: usize, text: &str, bytes_each: usize) -> usize {
    n.min(text.len() / bytes_each.max(1) + 1)
}

/// `a * b`, or an error at `line` when it overflows.
fn times(file: &str, line: usize, a: usize, b: usize, what: &str) -> Result<usize, ReadError> {
    a.checked_mul(b).ok_or_else(|| syntax(file, line, format!("{what}: {a} x {b} overflows")))
}

/// Cells before they become triangles: VTK cell type (5 triangle, 7 polygon,
/// 10 tetrahedron), corner indices, and the line that gave them (for errors).
pub(crate) struct Cells {
    pub kind: Vec<u8>,
    pub start: Vec<usize>,
    pub corners: Vec<i64>,
    pub line: Vec<usize>,
}

impl Cells {
    /// The corners of cell `c`.
    pub fn corners(&self, c: usize) -> &[i64] {
        let end = self.start.get(c + 1).copied().unwrap_or(self.corners.len());
        &self.corners[self.start[c]..end]
    }
}

/// Cell arrays that lepp reads back, each with the line of its header.
#[derive(Default)]
pub(crate) struct CellArrays {
    pub region: Option<(Vec<i64>, usize)>,
    pub edge_markers: Option<(Vec<i64>, usize)>,
}

/// What a VTK reader finds, before it becomes a mesh: the points (x, y, z),
/// the cells and the cell arrays lepp uses. The triangle readers here and
/// the tetrahedron readers (`formats::tet`) share it.
pub(crate) struct Grid {
    pub xyz: Vec<f64>,
    pub cells: Cells,
    pub arrays: CellArrays,
}

/// The largest finite double for an infinite value and 0 for NaN, which VTK's
/// ASCII parser would reject.
pub(crate) fn finite(x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(f64::MIN, f64::MAX)
    }
}

/// The mesh from points, cells (triangles kept, vertices and lines skipped,
/// anything else an error) and the cell arrays.
fn assemble(file: &str, grid: Grid) -> Result<VtkMesh, ReadError> {
    let syntax = |line: usize, message: String| syntax(file, line, message);
    let Grid { xyz, cells, arrays } = grid;
    let xy: Vec<f64> = xyz.chunks_exact(3).flat_map(|c| [c[0], c[1]]).collect();
    let cells = &cells;
    let np = xy.len() / 2;
    let n = cells.kind.len();
    let mut tri: Vec<i32> = Vec::with_capacity(3 * n);
    let mut keep: Vec<usize> = Vec::with_capacity(n);
    let mut skipped = 0;
    for c in 0..n {
        let corners = cells.corners(c);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles with markers (also for the legacy writer's test).
    pub(super) fn square() -> Mesh {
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
}
