//! Writing a mesh to a file (VTK, VTU, gmsh, Triangle, SVG).

use super::boundary::{fail, ffi_boundary};
use super::handle::{handle, LeppMesh};
use super::status::LeppStatus;
use std::ffi::c_char;

/// Writes the mesh to the file `path` (NUL-terminated, UTF-8), in the format
/// its extension names:
/// * `.vtk`: legacy VTK (ParaView, VisIt, `vtkPolyDataReader`), with cell data
///   `region` (triangle marker), `parent` and the quality measures
///   `min_angle`, `max_angle`, `aspect_ratio`, `radius_ratio` (those of
///   `vtkMeshQuality`), plus the edge markers and vertex parents;
/// * `.vtu`: VTK XML UnstructuredGrid with the same data;
/// * `.msh`: gmsh MSH 4.1 (one surface per region and one curve per edge
///   marker, each with the marker as physical tag);
/// * `.node`: Triangle's `.node` and `.ele` pair (the `.ele` written next to it);
/// * `.svg`: a picture, triangles coloured by their smallest angle.
///
/// Vertices and triangles keep their order; numbering inside a file follows
/// its format (0-based in VTK, 1-based in gmsh and Triangle files), not the
/// handle's base. An existing file is replaced. Faults:
/// `LEPP_ERR_NULL_ARGUMENT`, `LEPP_ERR_INVALID_ARGUMENT` (not UTF-8, or an
/// extension lepp does not write: nothing is written), `LEPP_ERR_IO` (the
/// message has the path and the system's reason; a file may be left partly
/// written). The mesh is never changed. Since 0.3.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_write(mesh: *const LeppMesh, path: *const c_char) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_write", mesh, {
        let h = handle(mesh)?;
        if path.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "path is NULL");
        }
        let Ok(path) = std::ffi::CStr::from_ptr(path).to_str() else {
            return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "path is not valid UTF-8");
        };
        let svg = lepp_core::formats::SvgColour::MinAngle;
        match lepp_core::formats::write_file(&h.mesh, std::path::Path::new(path), svg) {
            Ok(_) => Ok(()),
            Err(e @ lepp_core::formats::WriteError::UnknownFormat { .. }) => fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, e.to_string()),
            Err(e) => fail(LeppStatus::LEPP_ERR_IO, e.to_string()),
        }
    })
}
