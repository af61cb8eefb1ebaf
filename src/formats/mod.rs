//! Mesh files, one module per format. Each uses [`ReadError`], the shared
//! tokenizer and the mesh types, never another format's module; only
//! [`tet`], the same formats with tetrahedra in them, reads through the
//! parsers of the others (what they find before it becomes a triangle mesh).
//!
//! * [`triangle`]: Triangle's `.node` + `.ele` ([`read_node`], [`read_ele`],
//!   [`write_node_ele`]) and `.poly` ([`read_poly`], the input of quality
//!   meshing).
//! * [`gmsh`]: gmsh `.msh`, MSH 4.1 and 2.x ASCII read ([`read_msh`]), MSH 4.1
//!   and 2.2 written ([`write_msh`], [`write_msh22`]); regions and edge
//!   markers as physical tags.
//! * [`mfem`]: MFEM's `.mesh`, `MFEM mesh v1.0` triangles read
//!   ([`read_mfem`]) and written ([`write_mfem`]); regions and edge markers
//!   as element and boundary attributes.
//! * [`vtk`]: legacy `.vtk` ([`read_vtk`], [`write_vtk`], ASCII) and XML
//!   `.vtu` ([`read_vtu`], [`write_vtu`], [`write_vtu_encoded`]: ASCII,
//!   base64 binary or zlib-compressed, [`VtkEncoding`]); regions, edge
//!   markers, parents and quality measures as cell data.
//! * [`svg`]: pictures ([`write_svg`]), written only.
//! * [`tet`]: tetrahedral meshes as a neutral [`TetFile`] (points,
//!   tetrahedra, regions, marked faces), in `.vtu`, `.vtk`, `.msh` and
//!   TetGen's `.node` + `.ele` + `.face`: [`read_tet_file`] and
//!   [`write_tet_file`] by extension (cell and point fields written beside
//!   it, [`TetFields`]), and [`holds_tetrahedra`], which tells a
//!   tetrahedral file from a triangle one before reading it. The readers
//!   share the parsers of the triangle formats.
//!
//! The readers take the file's name (for errors) and its text, and report a
//! malformed file as a [`ReadError`] with the file and line; the
//! line-oriented ones (Triangle, gmsh, MFEM, legacy VTK) share one tokenizer.
//! [`write_file`] writes the format a path's extension names (the CLI's
//! `-o`, the C ABI's `lepp_mesh_write`), and [`read_file`] reads a mesh by
//! its file name (the CLI, `lepp_mesh_read`, Python's `lepp.read`).

pub mod gmsh;
pub mod mfem;
mod read;
pub mod svg;
pub mod tet;
mod tokens;
pub mod triangle;
pub mod vtk;

pub use gmsh::{read_msh, write_msh, write_msh22, MshFile};
pub use mfem::{read_mfem, write_mfem};
pub use read::{read_file, MeshFile, READ_FORMATS};
pub use svg::{write_svg, write_tet_svg, SvgColour};
pub use tet::{
    holds_tetrahedra, read_tet_file, read_tet_mesh, write_tet_file, write_tet_mesh, TetFields, TetFile, TetMeshFile,
    TET_WRITE_FORMATS,
};
pub use triangle::{read_ele, read_node, read_poly, write_node_ele, NodeFile, PolyFile, PolyLines};
pub use vtk::{read_vtk, read_vtu, write_vtk, write_vtu, write_vtu_encoded, VtkEncoding, VtkMesh};

use crate::error::MeshError;
use crate::mesh::Mesh;
use std::fmt;

/// A malformed file: which line, and what was wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum ReadError {
    Syntax {
        file: String,
        line: usize,
        message: String,
    },
    Mesh(MeshError),
    /// A PSLG the file describes cannot be meshed: the core's fault in the
    /// file's numbering, with file:line ([`PolyFile::explain`]).
    Pslg(String),
    /// The file could not be read (missing, unreadable, not UTF-8).
    Io {
        file: String,
        message: String,
    },
    /// [`read_file`] does not know the format the name says.
    UnknownFormat {
        file: String,
    },
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Syntax { file, line, message } => write!(f, "{file}:{line}: {message}"),
            ReadError::Mesh(e) => write!(f, "{e}"),
            ReadError::Pslg(e) => write!(f, "{e}"),
            ReadError::Io { file, message } => write!(f, "cannot read {file}: {message}"),
            ReadError::UnknownFormat { file } => write!(f, "{file}: unknown input format; lepp reads {READ_FORMATS}"),
        }
    }
}

impl std::error::Error for ReadError {}

/// The formats [`write_file`] writes, by the extension of the path.
pub const WRITE_FORMATS: &str = ".vtk, .vtu, .svg, .msh, .mesh (MFEM) or .node";

/// Whether [`write_file`] knows the format `path`'s extension names.
pub fn writes_format(path: &std::path::Path) -> bool {
    matches!(path.extension().and_then(|e| e.to_str()), Some("vtk" | "vtu" | "svg" | "msh" | "mesh" | "node"))
}

/// Why [`write_file`] wrote nothing or not all of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum WriteError {
    /// The extension names no format lepp writes (see [`WRITE_FORMATS`]).
    UnknownFormat { path: String },
    /// A file could not be created or written (the system's reason).
    Io { path: String, message: String },
    /// What was to be written does not hold together (a field of the wrong
    /// length, an index that is no point): nothing was written.
    Invalid { path: String, message: String },
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            WriteError::UnknownFormat { path } if path.is_empty() => {
                write!(f, "the path is empty; the file name must end in {WRITE_FORMATS}")
            }
            WriteError::UnknownFormat { path } => {
                write!(f, "{path}: unknown output format; the file name must end in {WRITE_FORMATS}")
            }
            WriteError::Io { path, message } => write!(f, "writing {path}: {message}"),
            WriteError::Invalid { path, message } => write!(f, "{path}: nothing written: {message}"),
        }
    }
}

impl std::error::Error for WriteError {}

/// The version of the gmsh files [`write_file_with`] writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MshVersion {
    /// MSH 4.1 ([`gmsh::write_msh`]), gmsh's own format today.
    #[default]
    V41,
    /// MSH 2.2 ([`gmsh::write_msh22`]), which many older codes read.
    V22,
}

/// How [`write_file_with`] writes: the SVG colouring, the encoding of
/// `.vtu` data arrays and the version of `.msh` files (each used only by
/// its format).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WriteOptions {
    pub colour: SvgColour,
    pub vtk_encoding: VtkEncoding,
    pub msh_version: MshVersion,
}

/// [`write_file_with`] with the SVG colour `colour` and ASCII `.vtu` files.
pub fn write_file(
    mesh: &Mesh,
    path: &std::path::Path,
    colour: SvgColour,
) -> Result<Vec<std::path::PathBuf>, WriteError> {
    write_file_with(mesh, path, &WriteOptions { colour, ..WriteOptions::default() })
}

/// Writes `mesh` in the format its extension names: `.vtk` (legacy VTK,
/// [`vtk::write_vtk`]), `.vtu` (VTK XML, [`vtk::write_vtu_encoded`] with
/// `options.vtk_encoding`),
/// `.svg` ([`write_svg`], 800 units wide, coloured by `options.colour`), `.msh` (gmsh
/// MSH 4.1, [`gmsh::write_msh`], or with `options.msh_version`
/// [`MshVersion::V22`] MSH 2.2, [`gmsh::write_msh22`]), `.mesh` (MFEM mesh
/// v1.0, [`mfem::write_mfem`]) or `.node` (the `.node` and `.ele`
/// pair of [`write_node_ele`], the `.ele` next to it). Returns the files
/// written. An unknown extension writes nothing.
pub fn write_file_with(
    mesh: &Mesh,
    path: &std::path::Path,
    options: &WriteOptions,
) -> Result<Vec<std::path::PathBuf>, WriteError> {
    if !writes_format(path) {
        return Err(WriteError::UnknownFormat { path: path.display().to_string() });
    }
    let ext = path.extension().and_then(|e| e.to_str());
    let io = |p: &std::path::Path| {
        let path = p.display().to_string();
        move |e: std::io::Error| WriteError::Io { path: path.clone(), message: e.to_string() }
    };
    let create = |p: &std::path::Path| std::fs::File::create(p).map_err(io(p));
    let mut file = create(path)?;
    let mut written = vec![path.to_path_buf()];
    match ext {
        Some("vtk") => vtk::write_vtk(mesh, &mut file),
        Some("vtu") => vtk::write_vtu_encoded(mesh, options.vtk_encoding, &mut file),
        Some("svg") => svg::write_svg(mesh, options.colour, 800.0, &mut file),
        Some("msh") if options.msh_version == MshVersion::V22 => gmsh::write_msh22(mesh, &mut file),
        Some("msh") => gmsh::write_msh(mesh, &mut file),
        Some("mesh") => mfem::write_mfem(mesh, &mut file),
        _ => {
            let ele = path.with_extension("ele");
            let mut ele_file = create(&ele)?;
            written.push(ele);
            triangle::write_node_ele(mesh, &mut file, &mut ele_file)
        }
    }
    .map_err(io(path))?;
    Ok(written)
}

/// The edges the writers of gmsh and MFEM files list: every boundary edge
/// and every interior edge with a non-zero marker, with its marker, in
/// triangle order (then local edge order), each oriented as its triangle
/// runs (an interior edge as its lower-numbered triangle runs).
pub(crate) fn edges_to_write(mesh: &Mesh) -> Vec<([u32; 2], i32)> {
    let mut out = Vec::new();
    for t in 0..mesh.num_triangles() as u32 {
        let (v, n, mk) = (mesh.triangle(t), mesh.neighbors(t), mesh.edge_markers(t));
        for (i, c) in crate::geometry::EDGE_CORNERS.iter().enumerate() {
            if n[i] == crate::mesh::NONE || (mk[i] != 0 && n[i] > t) {
                out.push(([v[c[0]], v[c[1]]], mk[i]));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each format by its extension; `.node` writes the pair, which reads
    /// back to the same mesh; an unknown extension or directory writes nothing.
    #[test]
    fn write_file_by_extension() {
        let mut m = crate::generate::random_delaunay(40, 7);
        m.mark(&[0, 3]).unwrap();
        m.refine();
        let dir = std::env::temp_dir().join(format!("lepp-write-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for ext in ["vtk", "vtu", "msh", "mesh", "node", "svg"] {
            let path = dir.join(format!("m.{ext}"));
            let written = write_file(&m, &path, SvgColour::MinAngle).unwrap();
            assert_eq!(written.len(), if ext == "node" { 2 } else { 1 });
            assert!(written.iter().all(|p| std::fs::metadata(p).unwrap().len() > 0));
        }
        let node = std::fs::read_to_string(dir.join("m.node")).unwrap();
        let ele = std::fs::read_to_string(dir.join("m.ele")).unwrap();
        let nodes = read_node("m.node", &node).unwrap();
        let back = read_ele("m.ele", &ele, &nodes).unwrap();
        assert_eq!(back.vertices(), m.vertices());
        assert!((0..m.num_triangles() as u32).all(|t| back.triangle(t) == m.triangle(t)));
        let stl = dir.join("m.stl");
        assert!(matches!(write_file(&m, &stl, SvgColour::MinAngle), Err(WriteError::UnknownFormat { .. })));
        assert!(!stl.exists());
        let missing = dir.join("no-such-dir").join("m.vtk");
        let e = write_file(&m, &missing, SvgColour::MinAngle).unwrap_err();
        assert!(matches!(e, WriteError::Io { .. }) && e.to_string().contains("no-such-dir"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
