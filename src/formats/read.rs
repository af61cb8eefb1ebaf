//! Reading a mesh from a file by its name: the one dispatcher behind the
//! CLI, the C ABI's `lepp_mesh_read` and the Python package.

use super::{gmsh, mfem, triangle, vtk, ReadError};
use crate::mesh::Mesh;
use std::path::{Path, PathBuf};

/// The inputs [`read_file`] takes, for messages.
pub const READ_FORMATS: &str =
    "Triangle's .node + .ele (by either name or the stem, numbered names such as box.1 too), .poly (meshed: its \
     constrained Delaunay triangulation), gmsh .msh, MFEM .mesh, VTK .vtk or .vtu";

/// A mesh read by [`read_file`], with what a caller should know of the file.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct MeshFile {
    pub mesh: Mesh,
    /// The number the file gives its first triangle: the `.node` file's first
    /// vertex number for Triangle's files (0 or 1, Triangle's convention), 1
    /// for gmsh (triangles numbered in the order of their element tags), 0
    /// for VTK (triangle cells in file order), for MFEM `.mesh` (elements in
    /// file order) and for a meshed `.poly`.
    pub first_triangle: i64,
    /// What of the file was not used, one line each (other cell or element
    /// types, line elements that are no triangle edge, hole points outside
    /// the domain, which Triangle ignores too).
    pub notes: Vec<String>,
}

/// Reads the mesh in `path`, by its extension: `.vtk`, `.vtu`, `.msh`,
/// `.mesh` (MFEM, [`mfem::read_mfem`]), `.poly` (the constrained Delaunay triangulation of the PSLG, as
/// `triangle -p` makes it), and otherwise Triangle's `.node` + `.ele` pair
/// named by either file or by the stem (`box.1` is `box.1.node` +
/// `box.1.ele`). Errors name the file and line.
pub fn read_file(path: &Path) -> Result<MeshFile, ReadError> {
    let name = path.display().to_string();
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let file = |mesh, first_triangle, notes| Ok(MeshFile { mesh, first_triangle, notes });
    match ext {
        "vtk" | "vtu" => {
            let f = if ext == "vtk" {
                vtk::read_vtk(&name, &read_text(path)?)?
            } else {
                vtk::read_vtu_bytes(&name, &read_bytes(path)?)?
            };
            let notes = if f.skipped_cells > 0 {
                vec![format!("{name}: skipped {} vertex and line cells", f.skipped_cells)]
            } else {
                Vec::new()
            };
            file(f.mesh, 0, notes)
        }
        "msh" => {
            let f = gmsh::read_msh(&name, &read_text(path)?)?;
            let mut notes = Vec::new();
            if !f.skipped.is_empty() {
                let kinds: Vec<String> = f.skipped.iter().map(|(k, n)| format!("{n} of type {k}")).collect();
                notes.push(format!("{name}: skipped elements other than lines and triangles: {}", kinds.join(", ")));
            }
            if f.unmatched_lines > 0 {
                notes.push(format!("{name}: {} line elements are not triangle edges (ignored)", f.unmatched_lines));
            }
            file(f.mesh, 1, notes)
        }
        "mesh" => file(mfem::read_mfem(&name, &read_text(path)?)?, 0, Vec::new()),
        "poly" => {
            let poly = triangle::read_poly(&name, &read_text(path)?, None)?;
            let (mesh, report) =
                Mesh::from_pslg_with_report(&poly.pslg).map_err(|e| ReadError::Pslg(poly.explain(&e)))?;
            let notes = report
                .exterior_holes
                .iter()
                .map(|&h| format!("{} lies outside the domain: ignored, as Triangle does", poly.hole(h)))
                .collect();
            file(mesh, 0, notes)
        }
        "" | "node" | "ele" => read_triangle(&name),
        e if e.bytes().all(|b| b.is_ascii_digit()) => read_triangle(&name),
        _ => Err(ReadError::UnknownFormat { file: name }),
    }
}

/// Triangle's pair by stem or by either file's name.
fn read_triangle(name: &str) -> Result<MeshFile, ReadError> {
    // The stem as given: `Path::with_extension` would take `box.1` for the
    // stem `box` with extension `1`.
    let stem = [".node", ".ele"].iter().find_map(|e| name.strip_suffix(e)).unwrap_or(name);
    let (node, ele) = (PathBuf::from(format!("{stem}.node")), PathBuf::from(format!("{stem}.ele")));
    let nodes = triangle::read_node(&node.display().to_string(), &read_text(&node)?)?;
    let mesh = triangle::read_ele(&ele.display().to_string(), &read_text(&ele)?, &nodes)?;
    Ok(MeshFile { mesh, first_triangle: nodes.first_index, notes: Vec::new() })
}

/// The bytes of a file that may hold raw binary data (a `.vtu`).
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, ReadError> {
    std::fs::read(path).map_err(|e| ReadError::Io { file: path.display().to_string(), message: e.to_string() })
}

pub(crate) fn read_text(path: &Path) -> Result<String, ReadError> {
    std::fs::read_to_string(path)
        .map_err(|e| ReadError::Io { file: path.display().to_string(), message: e.to_string() })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lepp-read-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn every_format_written_reads_back() {
        let dir = temp("all");
        let mut m = Mesh::from_triangles(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], &[[0, 1, 2], [0, 2, 3]])
            .unwrap();
        m.mark_all();
        m.refine();
        for ext in ["vtk", "vtu", "msh", "mesh", "node"] {
            let p = dir.join(format!("m.1.{ext}"));
            super::super::write_file(&m, &p, super::super::SvgColour::MinAngle).unwrap();
            let back = read_file(&p).unwrap_or_else(|e| panic!("{ext}: {e}"));
            assert_eq!(back.mesh.vertices(), m.vertices(), "{ext}");
            assert_eq!(back.mesh.num_triangles(), m.num_triangles(), "{ext}");
        }
        // Triangle's pair by stem and by the .ele name; numbered from 1.
        for name in ["m.1", "m.1.ele"] {
            assert_eq!(read_file(&dir.join(name)).unwrap().first_triangle, 1);
        }
        let e = read_file(&dir.join("m.stl")).unwrap_err();
        assert!(matches!(e, ReadError::UnknownFormat { .. }), "{e}");
        let e = read_file(&dir.join("none.vtk")).unwrap_err().to_string();
        assert!(e.starts_with("cannot read ") && e.contains("none.vtk"), "{e}");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn poly_is_meshed_and_exterior_holes_are_notes() {
        let dir = temp("poly");
        let p = dir.join("sq.poly");
        let text = "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n1\n1 5 5\n";
        std::fs::write(&p, text).unwrap();
        let f = read_file(&p).unwrap();
        assert_eq!(f.mesh.num_triangles(), 2);
        assert_eq!(f.notes.len(), 1, "{:?}", f.notes);
        assert!(f.notes[0].contains("sq.poly:12: hole 1 lies outside the domain"), "{:?}", f.notes);
        std::fs::remove_dir_all(dir).ok();
    }
}
