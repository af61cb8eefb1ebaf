//! Tetrahedral meshes in files: [`TetFile`], a neutral type that holds what a
//! file holds (points, tetrahedra, their regions, marked triangle faces),
//! read from and written to the formats the triangle meshes use.
//!
//! * `.vtu` (VTK XML) and `.vtk` (legacy VTK, `UNSTRUCTURED_GRID`):
//!   tetrahedra are cells of type 10 (`VTK_TETRA`), marked faces cells of
//!   type 5 after them; the cell array `region` holds a tetrahedron's region
//!   and a face's marker. Named cell fields are written for the tetrahedra
//!   (0 on the face cells), point fields for the points. Read: ASCII, and
//!   for `.vtu` base64 binary, zlib and raw appended data arrays (UInt32
//!   or UInt64 headers), as the triangle readers do.
//! * `.msh` (gmsh MSH 4.1 written; 4.1 and 2.x ASCII read): tetrahedra are
//!   elements of type 4, faces of type 2; the physical tag is the region or
//!   the face marker.
//! * TetGen's `.node` + `.ele` (+ `.face`): the region as the `.ele` file's
//!   first attribute, the face markers as the `.face` file's boundary
//!   markers. Fields are not written (TetGen's files have no place for them).
//!
//! Readers check the syntax and every index, and report faults with
//! file:line ([`ReadError::Syntax`]); cells of other types are skipped and
//! named in [`TetFile::notes`]. A file with triangles and no tetrahedra is
//! refused: it is a triangle mesh ([`super::read_file`]).

mod mesh;
mod msh;
mod tetgen;
mod vtk;
mod vtu;

pub use mesh::{read_tet_mesh, write_tet_mesh, TetMeshFile};
pub use msh::{read_tet_msh, write_tet_msh};
pub use tetgen::{read_tetgen, write_tetgen};
pub use vtk::{read_tet_vtk, read_tet_vtu, write_tet_vtk};
pub use vtu::write_tet_vtu;

use super::read::{read_bytes, read_text};
use super::tokens::syntax;
use super::{ReadError, WriteError, WriteOptions};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A tetrahedral mesh as a file holds it (0-based indices).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TetFile {
    pub points: Vec<[f64; 3]>,
    pub tetrahedra: Vec<[u32; 4]>,
    /// One per tetrahedron, 0 when the file has none.
    pub regions: Vec<i32>,
    /// Marked triangle faces (boundary or internal) and their marker.
    pub faces: Vec<([u32; 3], i32)>,
    /// What of the file was not used (other cell types ...), one line each.
    pub notes: Vec<String>,
}

/// Named values to write beside a [`TetFile`]: one per tetrahedron
/// (`cells`, e.g. parents or quality) or per point (`points`).
#[derive(Clone, Copy, Debug, Default)]
pub struct TetFields<'a> {
    pub cells: &'a [(&'a str, &'a [f64])],
    pub points: &'a [(&'a str, &'a [f64])],
}

impl TetFile {
    /// Why `self` and `fields` cannot be written: the counts disagree or an
    /// index is not a point.
    pub fn check(&self, fields: &TetFields) -> Result<(), String> {
        let np = self.points.len();
        let nt = self.tetrahedra.len();
        if self.regions.len() != nt {
            return Err(format!("{} regions for {nt} tetrahedra", self.regions.len()));
        }
        let bad = |v: &[u32]| v.iter().find(|&&v| v as usize >= np).copied();
        if let Some((t, v)) = self.tetrahedra.iter().enumerate().find_map(|(t, c)| Some((t, bad(c)?))) {
            return Err(format!("tetrahedron {t} uses point {v}, of {np}"));
        }
        if let Some((f, v)) = self.faces.iter().enumerate().find_map(|(f, c)| Some((f, bad(&c.0)?))) {
            return Err(format!("face {f} uses point {v}, of {np}"));
        }
        let wrong = |fs: &[(&str, &[f64])], n: usize, what: &str| {
            let f = fs.iter().find(|f| f.1.len() != n);
            f.map_or(Ok(()), |f| Err(format!("field {} has {} values for {n} {what}", f.0, f.1.len())))
        };
        wrong(fields.cells, nt, "tetrahedra")?;
        wrong(fields.points, np, "points")?;
        Ok(())
    }
}

/// Tetrahedra and triangles a reader found, the cells it skipped (by kind),
/// and where: the common end of every reader ([`Found::finish`]).
#[derive(Default)]
struct Found {
    tetrahedra: Vec<[u32; 4]>,
    regions: Vec<i32>,
    faces: Vec<([u32; 3], i32)>,
    skipped: BTreeMap<String, usize>,
}

impl Found {
    fn skip(&mut self, kind: String) {
        *self.skipped.entry(kind).or_insert(0) += 1;
    }

    /// The file, or an error at `line` when it has no tetrahedra.
    fn finish(self, file: &str, line: usize, points: Vec<[f64; 3]>) -> Result<TetFile, ReadError> {
        if self.tetrahedra.is_empty() {
            let message = if self.faces.is_empty() {
                "no tetrahedra in the file".to_string()
            } else {
                format!("{} triangles and no tetrahedra: a triangle mesh, not a tetrahedral one", self.faces.len())
            };
            return Err(syntax(file, line, message));
        }
        let mut notes = Vec::new();
        if !self.skipped.is_empty() {
            let kinds: Vec<String> = self.skipped.iter().map(|(k, n)| format!("{n} {k}")).collect();
            notes.push(format!("{file}: skipped cells other than tetrahedra and triangles: {}", kinds.join(", ")));
        }
        let Found { tetrahedra, regions, faces, .. } = self;
        Ok(TetFile { points, tetrahedra, regions, faces, notes })
    }
}

/// The corners of a cell, point numbers from `base` in the file, as
/// 0-based indices below `np`, or an error at `line`.
fn corners<const N: usize>(
    file: &str,
    line: usize,
    v: &[i64],
    (np, base): (usize, i64),
) -> Result<[u32; N], ReadError> {
    let mut out = [0u32; N];
    for (o, &x) in out.iter_mut().zip(v) {
        *o = match u32::try_from(x.wrapping_sub(base)) {
            Ok(i) if (i as usize) < np => i,
            _ => {
                let message = format!("point index {x} out of range (the file has {np} points from {base})");
                return Err(syntax(file, line, message));
            }
        };
    }
    Ok(out)
}

/// The formats [`write_tet_file`] writes, by the extension of the path.
pub const TET_WRITE_FORMATS: &str = ".vtu, .vtk, .msh or .node";

/// The formats [`read_tet_file`] reads, for messages.
pub const TET_READ_FORMATS: &str = "VTK .vtu or .vtk, gmsh .msh, TetGen's .node + .ele (+ .face)";

/// TetGen's files by stem or by the name of any of them: `.node`, `.ele`
/// and the `.face` file if there is one.
fn tetgen_names(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let stem = [".node", ".ele", ".face"].iter().find_map(|e| name.strip_suffix(e)).unwrap_or(name);
    let path = |e: &str| PathBuf::from(format!("{stem}.{e}"));
    (path("node"), path("ele"), path("face"))
}

/// Reads the tetrahedral mesh in `path` by its extension: `.vtu`, `.vtk`,
/// `.msh`, or TetGen's `.node` + `.ele` (+ `.face` when it exists), named by
/// any of them or by the stem (`ball.1` is `ball.1.node` ...).
pub fn read_tet_file(path: &Path) -> Result<TetFile, ReadError> {
    let name = path.display().to_string();
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "vtu" => read_tet_vtu(&name, &read_bytes(path)?),
        "vtk" => read_tet_vtk(&name, &read_text(path)?),
        "msh" => read_tet_msh(&name, &read_text(path)?),
        e if is_tetgen(e) => {
            let (node, ele, face) = tetgen_names(&name);
            let text = |p: &Path| Ok::<_, ReadError>((p.display().to_string(), read_text(p)?));
            let face = if face.exists() { Some(text(&face)?) } else { None };
            let (node, ele) = (text(&node)?, text(&ele)?);
            fn pair(f: &(String, String)) -> (&str, &str) {
                (&f.0, &f.1)
            }
            read_tetgen(pair(&node), pair(&ele), face.as_ref().map(pair))
        }
        _ => Err(ReadError::UnknownFormat { file: name }),
    }
}

/// TetGen's names: `.node`, `.ele`, `.face`, a stem or a numbered stem.
fn is_tetgen(ext: &str) -> bool {
    matches!(ext, "" | "node" | "ele" | "face") || ext.bytes().all(|b| b.is_ascii_digit())
}

/// Whether the mesh file `path` holds tetrahedra (then [`read_tet_file`]
/// reads it) rather than only triangles ([`super::read_file`]): a `.node`
/// file of dimension 3 for TetGen's files; for the others a cell of type
/// 10 (VTK) or 4 (gmsh), found by reading the file's cells without building
/// a mesh; never for `.poly` and MFEM `.mesh` files (lepp reads 2-D MFEM
/// meshes only, and says so of a 3-D one). A file that cannot be read is an
/// error.
pub fn holds_tetrahedra(path: &Path) -> Result<bool, ReadError> {
    let name = path.display().to_string();
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "vtu" => Ok(super::vtk::scan_vtu_bytes(&name, &read_bytes(path)?)?.cells.kind.contains(&10)),
        "vtk" => Ok(super::vtk::scan_vtk(&name, &read_text(path)?)?.cells.kind.contains(&10)),
        "msh" => Ok(super::gmsh::parse(&name, &read_text(path)?)?.elements.iter().any(|e| e.kind == 4)),
        "poly" | "mesh" => Ok(false),
        e if is_tetgen(e) => {
            let node = tetgen_names(&name).0;
            tetgen::dimension(&node.display().to_string(), &read_text(&node)?).map(|d| d == 3)
        }
        _ => Err(ReadError::UnknownFormat { file: name }),
    }
}

/// Writes `file` (with `fields`) in the format `path`'s extension names:
/// `.vtu` (with `options.vtk_encoding`), `.vtk` (legacy, ASCII), `.msh`
/// (MSH 4.1) or `.node` (TetGen's `.node`, `.ele`, and `.face` when there
/// are faces, beside it). Returns the files written. Nothing is written for
/// an unknown extension or when [`TetFile::check`] fails.
pub fn write_tet_file(
    file: &TetFile,
    fields: &TetFields,
    path: &Path,
    options: &WriteOptions,
) -> Result<Vec<PathBuf>, WriteError> {
    let shown = path.display().to_string();
    let ext = path.extension().and_then(|e| e.to_str());
    if !matches!(ext, Some("vtu" | "vtk" | "msh" | "node")) {
        return Err(WriteError::UnknownFormat { path: shown });
    }
    file.check(fields).map_err(|message| WriteError::Invalid { path: shown.clone(), message })?;
    let io = |p: &Path| {
        let path = p.display().to_string();
        move |e: std::io::Error| WriteError::Io { path: path.clone(), message: e.to_string() }
    };
    let create = |p: &Path| std::fs::File::create(p).map_err(io(p));
    let mut out = create(path)?;
    let mut written = vec![path.to_path_buf()];
    match ext {
        Some("vtu") => write_tet_vtu(file, fields, options.vtk_encoding, &mut out),
        Some("vtk") => write_tet_vtk(file, fields, &mut out),
        Some("msh") => write_tet_msh(file, &mut out),
        _ => {
            let (ele, face) = (path.with_extension("ele"), path.with_extension("face"));
            let mut ele_out = create(&ele)?;
            written.push(ele);
            let mut face_out = if file.faces.is_empty() { None } else { Some(create(&face)?) };
            if face_out.is_some() {
                written.push(face);
            }
            write_tetgen(file, &mut out, &mut ele_out, face_out.as_mut())
        }
    }
    .map_err(io(path))?;
    Ok(written)
}

#[cfg(test)]
mod tests;
