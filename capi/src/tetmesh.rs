//! The tetrahedral mesh (`LeppTetMesh`): creating, copying and freeing it,
//! reading its arrays, its markers, and its invariant check. The calls have
//! the shapes of the triangle mesh's (`lepp_mesh_*`), with four corners and
//! four neighbours per cell.

use crate::boundary::{ffi_boundary, last_error};
use crate::buffer::{input_entities, output, per_triangle};
use crate::errors::{fail, mesh_error, Fail};
use crate::handle::{free, handle, handle_mut, live, LeppTetMesh, TetHandle, NO_MESH};
use crate::numbering::check_base;
use crate::status::LeppStatus;
use crate::types::{lepp_index_t, LeppSummary, LeppTetQuality};
use crate::versioned::{check_versioned, write_versioned};
use lepp_core::{MeshError, TetMesh};
use std::ffi::c_char;

/// Creates a tetrahedral mesh from flat arrays. `xyz` holds `3 *
/// num_vertices` doubles `x0, y0, z0, x1, ...`; `tetrahedra` holds `4 *
/// num_tetrahedra` vertex indices counted from `index_base` (0 or 1), which
/// the new handle keeps for every index it takes or gives back. A
/// tetrahedron (a, b, c, d) is positive when det[b - a, c - a, d - a] > 0;
/// negative ones are accepted and stored with corners 2 and 3 swapped
/// (`lepp_tetmesh_get_reoriented_input()` lists them). Unused vertices are
/// allowed; `xyz` and `tetrahedra` may be NULL when their count is 0.
///
/// Rejects NaN/infinite coordinates (`LEPP_ERR_NON_FINITE`), magnitudes
/// above 1e150 (`LEPP_ERR_COORDINATE_RANGE`), out-of-range or negative
/// indices (`LEPP_ERR_INDEX_OUT_OF_RANGE`), a vertex used twice in a
/// tetrahedron (`LEPP_ERR_REPEATED_VERTEX`), zero volume (exact test;
/// `LEPP_ERR_DEGENERATE_TRIANGLE`), faces of three or more tetrahedra
/// (`LEPP_ERR_NON_MANIFOLD`), two tetrahedra on the same side of their
/// shared face (`LEPP_ERR_OVERLAP`) and duplicates (`LEPP_ERR_DUPLICATE`),
/// naming the tetrahedron, corner or face in the caller's base. On success
/// `*out` receives the new handle; on failure `*out` is untouched and
/// `lepp_tetmesh_last_error(NULL, ...)` on the same thread says what was
/// wrong. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_from_tetrahedra(
    xyz: *const f64,
    num_vertices: usize,
    tetrahedra: *const lepp_index_t,
    num_tetrahedra: usize,
    index_base: i32,
    out: *mut *mut LeppTetMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_from_tetrahedra", NO_MESH, {
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let base = check_base(index_base)?;
        let xyz = input_entities(xyz, num_vertices, 3, "xyz", "vertices")?;
        let tets = input_entities(tetrahedra, num_tetrahedra, 4, "tetrahedra", "tetrahedra")?;
        let points = xyz.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let corners: Vec<i64> = tets.iter().map(|&i| i64::from(i)).collect();
        let (mesh, report) = TetMesh::from_numbered(points, &corners, base).map_err(|e| mesh_error(e, index_base))?;
        out.write(TetHandle::new(mesh, index_base, report.reoriented).into_raw());
        Ok(())
    })
}

/// Releases a tetrahedral mesh. NULL, and a pointer that is no live
/// tetrahedral mesh handle, are ignored. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_free(mesh: *mut LeppTetMesh) {
    ffi_boundary!(value(), { free(mesh) })
}

/// A deep copy of `mesh` (its arrays, markers, pending marks, parent
/// records and index base) in `*out`. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_clone(mesh: *const LeppTetMesh, out: *mut *mut LeppTetMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_clone", mesh, {
        let h = handle(mesh)?;
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        out.write(TetHandle::new(h.mesh.clone(), h.base, h.reoriented.clone()).into_raw());
        Ok(())
    })
}

/// The message of the last failed call on `mesh` (with `mesh` NULL, or a
/// pointer that is no handle: of the last failed call on this thread that
/// had no handle to keep it); as `lepp_mesh_last_error()`. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_last_error(mesh: *const LeppTetMesh, buf: *mut c_char, capacity: usize) -> usize {
    last_error(mesh, buf, capacity)
}

/// Number of vertices (0 if `mesh` is NULL). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_num_vertices(mesh: *const LeppTetMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_vertices()) })
}

/// Number of tetrahedra (0 if `mesh` is NULL). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_num_tetrahedra(mesh: *const LeppTetMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_tetrahedra()) })
}

/// The index base (0 or 1) fixed at creation; -1 if `mesh` is NULL. Since
/// 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_index_base(mesh: *const LeppTetMesh) -> i32 {
    ffi_boundary!(value - 1, { live(mesh).map_or(-1, |h| h.base) })
}

/// Copies the coordinates into `xyz` (`3 * capacity` doubles). `capacity`
/// counts vertices and must be at least `lepp_tetmesh_num_vertices()`.
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_vertices(
    mesh: *const LeppTetMesh,
    xyz: *mut f64,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_vertices", mesh, {
        let h = handle(mesh)?;
        let v = h.mesh.vertices();
        let dst = output(xyz, capacity, v.len(), 3, "xyz", "vertices")?;
        for (d, s) in dst.iter_mut().zip(v.iter().flatten()) {
            d.write(*s);
        }
        Ok(())
    })
}

/// Copies the tetrahedra into `tet` (`4 * capacity` indices in the
/// handle's base), positively oriented. `capacity` counts tetrahedra.
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_tetrahedra(
    mesh: *const LeppTetMesh,
    tet: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_tetrahedra", mesh, {
        let h = handle(mesh)?;
        let dst = output(tet, capacity, h.mesh.num_tetrahedra(), 4, "tet", "tetrahedra")?;
        per_triangle(dst, |t| h.mesh.tetrahedron(t).map(|v| h.user(v)));
        Ok(())
    })
}

/// Copies the neighbours into `nbr` (`4 * capacity` indices in the
/// handle's base): neighbour i of a tetrahedron lies across the face
/// opposite its corner i; -1 marks a boundary face in either base. Since
/// 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_neighbors(
    mesh: *const LeppTetMesh,
    nbr: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_neighbors", mesh, {
        let h = handle(mesh)?;
        let dst = output(nbr, capacity, h.mesh.num_tetrahedra(), 4, "nbr", "tetrahedra")?;
        per_triangle(dst, |t| h.mesh.neighbors(t).map(|n| h.user(n)));
        Ok(())
    })
}

/// How many input tetrahedra were negatively oriented and are stored with
/// corners 2 and 3 swapped (0 for NULL). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_num_reoriented_input(mesh: *const LeppTetMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.reoriented.len()) })
}

/// Copies into `tetrahedra` (`capacity` indices, the handle's base,
/// increasing) the input tetrahedra that were negatively oriented: per-face
/// data in your corner order must swap faces 2 and 3 there. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_reoriented_input(
    mesh: *const LeppTetMesh,
    tetrahedra: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_reoriented_input", mesh, {
        let h = handle(mesh)?;
        h.copy_indices(&h.reoriented, tetrahedra, capacity, "tetrahedra", "reoriented tetrahedra")
    })
}

/// Sets the region marker of every tetrahedron (`n` must equal
/// `lepp_tetmesh_num_tetrahedra()`). Refinement gives both children their
/// parent's. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_set_regions(mesh: *mut LeppTetMesh, regions: *const i32, n: usize) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_set_regions", mesh, {
        let h = handle_mut(mesh)?;
        let base = h.base;
        let r = input_entities(regions, n, 1, "regions", "tetrahedra")?;
        h.mesh.set_regions(r).map_err(|e| mesh_error(e, base))
    })
}

/// Copies the region markers into `regions` (`capacity` counts
/// tetrahedra). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_regions(
    mesh: *const LeppTetMesh,
    regions: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_regions", mesh, {
        let h = handle(mesh)?;
        let dst = output(regions, capacity, h.mesh.num_tetrahedra(), 1, "regions", "tetrahedra")?;
        per_triangle(dst, |t| [h.mesh.region(t)]);
        Ok(())
    })
}

/// Sets the face markers (boundary and interface ids), four per
/// tetrahedron by the corner each face is opposite (as stored: see
/// `lepp_tetmesh_get_reoriented_input()`); 0 means none. The two sides of
/// an interior face must agree, or one may be 0 and takes the other's
/// (`LEPP_ERR_INCONSISTENT_MARKER` otherwise). Refinement hands a marker to
/// the parts of its face; new interior faces get 0. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_set_face_markers(
    mesh: *mut LeppTetMesh,
    markers: *const i32,
    n: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_set_face_markers", mesh, {
        let h = handle_mut(mesh)?;
        let base = h.base;
        let m = input_entities(markers, n, 4, "markers", "tetrahedra")?;
        let m: Vec<[i32; 4]> = m.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect();
        h.mesh.set_face_markers(&m).map_err(|e| mesh_error(e, base))
    })
}

/// Sets the marker of each listed face on both of its sides: `faces` holds
/// `3 * num_faces` vertex indices (the handle's base, any order),
/// `markers` one value per face; a triple that is no face of the mesh is
/// refused (`LEPP_ERR_INVALID_ARGUMENT`, naming its entry) and nothing is
/// set. How files give boundary surfaces. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_set_face_markers_by_vertices(
    mesh: *mut LeppTetMesh,
    faces: *const lepp_index_t,
    markers: *const i32,
    num_faces: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_set_face_markers_by_vertices", mesh, {
        let h = handle_mut(mesh)?;
        let base = h.base;
        let f = input_entities(faces, num_faces, 3, "faces", "faces")?;
        let m = input_entities(markers, num_faces, 1, "markers", "faces")?;
        let zero = |raw: i32| u32::try_from(i64::from(raw) - i64::from(base)).unwrap_or(u32::MAX);
        let list: Vec<([u32; 3], i32)> = f.chunks_exact(3).zip(m).map(|(c, &k)| ([c[0], c[1], c[2]].map(zero), k)).collect();
        h.mesh.set_face_markers_by_vertices(&list).map_err(|e| match e {
            MeshError::FaceNotFound { position, .. } => {
                let face = [0, 1, 2].map(|k| f[3 * position + k] as u32);
                let message = MeshError::FaceNotFound { position: position + base as usize, face }.to_string();
                Fail { status: LeppStatus::LEPP_ERR_INVALID_ARGUMENT, message, poison: false }
            }
            other => mesh_error(other, base),
        })
    })
}

/// Copies the face markers into `markers` (`4 * capacity` values, by the
/// corner each face is opposite). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_face_markers(
    mesh: *const LeppTetMesh,
    markers: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_face_markers", mesh, {
        let h = handle(mesh)?;
        let dst = output(markers, capacity, h.mesh.num_tetrahedra(), 4, "markers", "tetrahedra")?;
        per_triangle(dst, |t| h.mesh.face_markers(t));
        Ok(())
    })
}

/// Checks every invariant of the tetrahedral mesh (indices, positive
/// orientation by exact orient3d, neighbour symmetry across the same face,
/// at most two tetrahedra per face, markers equal on both sides, parent
/// records). `LEPP_OK`, or `LEPP_ERR_INTERNAL` with the broken invariant in
/// the message: that would be a bug in lepp. O(n). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_verify(mesh: *const LeppTetMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_verify", mesh, {
        let h = handle(mesh)?;
        h.mesh.verify().map_err(|e| Fail { status: LeppStatus::LEPP_ERR_INTERNAL, message: e.to_string(), poison: false })
    })
}

/// The quality of the mesh (see `LeppTetQuality`); O(n). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_quality(mesh: *const LeppTetMesh, quality: *mut LeppTetQuality) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_quality", mesh, {
        let h = handle(mesh)?;
        if quality.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "quality is NULL");
        }
        let size = check_versioned(quality, "quality", "LeppTetQuality")?;
        let tets: Vec<[u32; 4]> = h.mesh.tetrahedra().collect();
        let q = lepp_core::tet_quality::summarize(h.mesh.vertices(), &tets);
        let s = |x: lepp_core::quality::Summary| LeppSummary { min: x.min, max: x.max, mean: x.mean };
        let value = LeppTetQuality {
            size: std::mem::size_of::<LeppTetQuality>(),
            num_tetrahedra: q.count,
            min_dihedral: s(q.min_dihedral),
            max_dihedral: s(q.max_dihedral),
            radius_ratio: s(q.radius_ratio),
            aspect_ratio: s(q.aspect_ratio),
            edge_ratio: s(q.edge_ratio),
            scaled_jacobian: s(q.scaled_jacobian),
            volume: s(q.volume),
            total_volume: q.total_volume,
        };
        write_versioned(quality, value, size);
        Ok(())
    })
}

/// Copies each tetrahedron's smallest dihedral angle (degrees) into
/// `angles` (`capacity` counts tetrahedra). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_min_dihedral_angles(
    mesh: *const LeppTetMesh,
    angles: *mut f64,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_min_dihedral_angles", mesh, {
        let h = handle(mesh)?;
        let dst = output(angles, capacity, h.mesh.num_tetrahedra(), 1, "angles", "tetrahedra")?;
        per_triangle(dst, |t| [lepp_core::tet_quality::min_dihedral_angle(&h.mesh.points(t))]);
        Ok(())
    })
}
