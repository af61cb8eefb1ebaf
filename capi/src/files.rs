//! Reading a mesh from a file, and writing one (VTK, VTU, gmsh, Triangle, SVG).

use crate::boundary::ffi_boundary;
use crate::errors::{fail, mesh_error, Res};
use crate::handle::{handle, Handle, LeppMesh, LeppTetMesh, TetHandle};
use crate::numbering::check_base;
use crate::status::LeppStatus;
use std::ffi::c_char;

/// Writes the mesh to the file `path` (NUL-terminated, UTF-8), in the format
/// its extension names:
/// * `.vtk`: legacy VTK (ParaView, VisIt, `vtkPolyDataReader`), with cell data
///   `region` (triangle marker), `parent` and the quality measures
///   `min_angle`, `max_angle`, `aspect_ratio`, `radius_ratio` (those of
///   `vtkMeshQuality`), plus the edge markers and vertex parents;
/// * `.vtu`: VTK XML UnstructuredGrid with the same data;
/// * `.msh`: gmsh MSH 4.1 (one surface per region and one curve per edge
///   marker, each with the marker as physical tag; MSH 2.2 is written by
///   the CLI, `lepp ... --msh-version 2.2`, and Python, not from C);
/// * `.mesh`: MFEM mesh v1.0 (regions as element attributes; every boundary
///   edge and every marked interior edge as a boundary segment with its edge
///   marker as attribute; MFEM wants attributes of at least 1, so a marker 0
///   is written as 1; vertices numbered from 0; since 0.4.0);
/// * `.node`: Triangle's `.node` and `.ele` pair (the `.ele` written next to it);
/// * `.svg`: a picture, triangles coloured by their smallest angle.
///
/// Vertices and triangles keep their order; numbering inside a file follows
/// its format (0-based in VTK and MFEM, 1-based in gmsh and Triangle files), not the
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

/// Reads the mesh in the file `path` (NUL-terminated, UTF-8) into a new
/// handle counting indices from `index_base` (0 or 1), by the extension:
/// `.vtk` / `.vtu` (VTK legacy / XML, ASCII or binary; region and
/// edge-marker cell arrays as markers), `.msh` (gmsh 4.1 and 2.x ASCII;
/// physical tags as markers), `.mesh` (MFEM mesh v1.0 triangles, and v1.1
/// / v1.2 files that are v1.0; element and boundary attributes as regions
/// and edge markers; since 0.4.0), `.node` or `.ele` or the stem (Triangle's pair,
/// numbered names such as `box.1` too), `.poly` (its constrained Delaunay
/// triangulation, as `lepp_mesh_from_pslg_with_flags()` with
/// `LEPP_PSLG_IGNORE_EXTERIOR_HOLES`). Faults: `LEPP_ERR_NULL_ARGUMENT`,
/// `LEPP_ERR_BAD_INDEX_BASE`, `LEPP_ERR_INVALID_ARGUMENT` (not UTF-8, an
/// unknown extension, a malformed file: the message has file:line),
/// `LEPP_ERR_IO` (missing or unreadable, with the system's reason), and the
/// statuses of `lepp_mesh_from_triangles()` for a file whose mesh is invalid.
/// On failure `*out` is untouched. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_read(path: *const c_char, index_base: i32, out: *mut *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_read", crate::handle::NO_MESH, {
        if path.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "path is NULL");
        }
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        check_base(index_base)?;
        let Ok(path) = std::ffi::CStr::from_ptr(path).to_str() else {
            return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "path is not valid UTF-8");
        };
        use lepp_core::formats::{read_file, ReadError};
        let mesh = match read_file(std::path::Path::new(path)) {
            Ok(f) => f.mesh,
            // A file's mesh faults name entities in the file's own order, 0-based.
            Err(ReadError::Mesh(e)) => return Err(mesh_error(e, 0)),
            Err(e @ ReadError::Io { .. }) => return fail(LeppStatus::LEPP_ERR_IO, e.to_string()),
            Err(e) => return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, e.to_string()),
        };
        out.write(Handle::new(mesh, index_base).into_raw());
        Ok(())
    })
}

/// The path argument of the file calls: not NULL, UTF-8.
///
/// # Safety
/// A non-NULL `path` is NUL-terminated.
unsafe fn path_arg<'a>(path: *const c_char) -> Res<&'a std::path::Path> {
    if path.is_null() {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "path is NULL");
    }
    match std::ffi::CStr::from_ptr(path).to_str() {
        Ok(p) => Ok(std::path::Path::new(p)),
        Err(_) => fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "path is not valid UTF-8"),
    }
}

/// Reads the tetrahedral mesh in the file `path` (NUL-terminated, UTF-8)
/// into a new handle counting indices from `index_base` (0 or 1), by the
/// extension: `.vtu` (ASCII, base64, zlib, raw appended), `.vtk` (legacy
/// ASCII), `.msh` (gmsh 4.1 and 2.x ASCII), `.node` / `.ele` / `.face` or
/// the stem (TetGen's files); regions from the region cell array, physical
/// tags or `.ele` attributes, face markers from the triangle cells, physical
/// surfaces or the `.face` file. Faults as `lepp_mesh_read()`, a file of
/// triangles only being `LEPP_ERR_INVALID_ARGUMENT`, and the statuses of
/// `lepp_tetmesh_from_tetrahedra()` for an invalid mesh. On failure `*out`
/// is untouched. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_read(
    path: *const c_char,
    index_base: i32,
    out: *mut *mut LeppTetMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_read", crate::handle::NO_MESH, {
        let path = path_arg(path)?;
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        check_base(index_base)?;
        use lepp_core::formats::{read_tet_mesh, ReadError};
        let f = match read_tet_mesh(path) {
            Ok(f) => f,
            Err(ReadError::Mesh(e)) => return Err(mesh_error(e, 0)),
            Err(e @ ReadError::Io { .. }) => return fail(LeppStatus::LEPP_ERR_IO, e.to_string()),
            Err(e) => return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, e.to_string()),
        };
        out.write(TetHandle::new(f.mesh, index_base, f.reoriented).into_raw());
        Ok(())
    })
}

/// Writes the tetrahedral mesh to the file `path` (NUL-terminated, UTF-8),
/// in the format its extension names: `.vtu` (VTK XML, ASCII), `.vtk`
/// (legacy), with cell data `region`, `parent` (of the last refine) and
/// `min_dihedral` (degrees), the marked faces as triangle cells; `.msh`
/// (gmsh 4.1, regions and face markers as physical groups); `.node`
/// (TetGen's `.node`, `.ele` and, with face markers, `.face`). Numbering
/// inside a file follows its format. Faults as `lepp_mesh_write()`. Since
/// 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_write(mesh: *const LeppTetMesh, path: *const c_char) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_write", mesh, {
        let h = handle(mesh)?;
        let path = path_arg(path)?;
        use lepp_core::formats::{write_tet_mesh, WriteError, WriteOptions, TET_WRITE_FORMATS};
        match write_tet_mesh(&h.mesh, path, &WriteOptions::default()) {
            Ok(_) => Ok(()),
            Err(WriteError::UnknownFormat { path }) => fail(
                LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
                format!("{path}: unknown output format; a tetrahedral mesh is written as {TET_WRITE_FORMATS}"),
            ),
            Err(e) => fail(LeppStatus::LEPP_ERR_IO, e.to_string()),
        }
    })
}
