//! A [`TetMesh`] to and from a [`TetFile`]: the one place where the files'
//! neutral arrays meet the mesh, so that the CLI, the C ABI and Python read
//! and write tetrahedral meshes alike.

use super::{read_tet_file, write_tet_file, TetFields, TetFile};
use crate::formats::{ReadError, WriteError, WriteOptions};
use crate::tetmesh::{TetMesh, NONE};
use std::path::{Path, PathBuf};

/// A tetrahedral mesh read by [`read_tet_mesh`], with what a caller should
/// know of the file.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct TetMeshFile {
    pub mesh: TetMesh,
    /// Tetrahedra the file gave negatively oriented (stored positive).
    pub reoriented: Vec<u32>,
    /// What of the file was not used, one line each.
    pub notes: Vec<String>,
}

impl TetFile {
    /// The mesh the file describes, validated as
    /// [`TetMesh::from_tetrahedra`] validates; regions kept and each marked
    /// face's marker set on both of its sides.
    pub fn into_mesh(self) -> Result<TetMeshFile, ReadError> {
        let (mut mesh, report) =
            TetMesh::from_tetrahedra_with_report(self.points, &self.tetrahedra).map_err(ReadError::Mesh)?;
        mesh.set_regions(&self.regions).map_err(ReadError::Mesh)?;
        mesh.set_face_markers_by_vertices(&self.faces).map_err(ReadError::Mesh)?;
        Ok(TetMeshFile { mesh, reoriented: report.reoriented, notes: self.notes })
    }

    /// The file of `mesh`: its points, tetrahedra, regions, and each face
    /// with a marker once.
    pub fn of_mesh(mesh: &TetMesh) -> TetFile {
        let n = mesh.num_tetrahedra() as u32;
        let mut faces = Vec::new();
        for t in 0..n {
            let (v, nbr, mk) = (mesh.tetrahedron(t), mesh.neighbors(t), mesh.face_markers(t));
            for i in 0..4 {
                // An interior face is listed by the lower-numbered side.
                if mk[i] != 0 && (nbr[i] == NONE || t < nbr[i]) {
                    let f = [0, 1, 2, 3].into_iter().filter(|&c| c != i).map(|c| v[c]).collect::<Vec<_>>();
                    faces.push(([f[0], f[1], f[2]], mk[i]));
                }
            }
        }
        TetFile {
            points: mesh.vertices().to_vec(),
            tetrahedra: mesh.tetrahedra().collect(),
            regions: (0..n).map(|t| mesh.region(t)).collect(),
            faces,
            notes: Vec::new(),
        }
    }
}

/// Reads the tetrahedral mesh in `path` ([`read_tet_file`], then
/// [`TetFile::into_mesh`]).
pub fn read_tet_mesh(path: &Path) -> Result<TetMeshFile, ReadError> {
    read_tet_file(path)?.into_mesh()
}

/// Writes `mesh` in the format `path`'s extension names
/// ([`write_tet_file`]), with the last refine call's parent of each
/// tetrahedron (`parent`) and its smallest dihedral angle in degrees
/// (`min_dihedral`) as cell fields where the format has room for them.
pub fn write_tet_mesh(mesh: &TetMesh, path: &Path, options: &WriteOptions) -> Result<Vec<PathBuf>, WriteError> {
    let n = mesh.num_tetrahedra() as u32;
    let parent: Vec<f64> = (0..n).map(|t| f64::from(mesh.tetrahedron_parent(t))).collect();
    let angle: Vec<f64> = (0..n).map(|t| crate::tet_quality::min_dihedral_angle(&mesh.points(t))).collect();
    let cells = [("parent", &parent[..]), ("min_dihedral", &angle[..])];
    write_tet_file(&TetFile::of_mesh(mesh), &TetFields { cells: &cells, points: &[] }, path, options)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A refined mesh with regions and face markers, written in every
    /// format and read back: the same arrays (TetGen's files too).
    #[test]
    fn meshes_round_trip_through_every_format() {
        let mut m = crate::generate::kuhn_cube(2, 0.2, 3);
        let regions: Vec<i32> = (0..m.num_tetrahedra() as u32).map(|t| 1 + (t % 2) as i32).collect();
        m.set_regions(&regions).unwrap();
        let markers: Vec<[i32; 4]> =
            (0..m.num_tetrahedra() as u32).map(|t| m.neighbors(t).map(|u| if u == NONE { 7 } else { 0 })).collect();
        m.set_face_markers(&markers).unwrap();
        m.mark(&[0, 9, 30]).unwrap();
        m.refine();
        let dir = std::env::temp_dir().join(format!("lepp-tet-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for ext in ["vtu", "vtk", "msh", "node"] {
            let path = dir.join(format!("m.{ext}"));
            write_tet_mesh(&m, &path, &WriteOptions::default()).unwrap();
            let back = read_tet_mesh(&path).unwrap().mesh;
            assert_eq!(back.vertices(), m.vertices(), "{ext}");
            assert!(back.tetrahedra().eq(m.tetrahedra()), "{ext}");
            for t in 0..m.num_tetrahedra() as u32 {
                assert_eq!(back.region(t), m.region(t), "{ext}");
                assert_eq!(back.face_markers(t), m.face_markers(t), "{ext}");
            }
            back.verify().unwrap();
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
