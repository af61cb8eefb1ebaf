//! Creating, copying and freeing a mesh, reading its arrays, and its markers.

use super::boundary::{fail, ffi_boundary};
use super::buffer::{input_entities, output, per_triangle};
use super::errors::mesh_error;
use super::handle::{handle, handle_mut, LeppMesh};
use super::numbering::mesh_from_flat;
use super::status::LeppStatus;
use super::types::lepp_index_t;

/// Creates a mesh from flat arrays. `xy` holds `2 * num_vertices` doubles
/// `x0, y0, x1, y1, ...`; `triangles` holds `3 * num_triangles` vertex indices
/// counted from `index_base` (0 or 1), which the new handle keeps for every
/// index it takes or gives back. Clockwise triangles are accepted and stored
/// counter-clockwise (corners 1 and 2 swapped). Unused vertices are allowed.
/// `xy` and `triangles` may be NULL when their count is 0.
///
/// Rejects NaN/infinite coordinates (`LEPP_ERR_NON_FINITE`), magnitudes above
/// 1e150 (`LEPP_ERR_COORDINATE_RANGE`), out-of-range or negative indices
/// (`LEPP_ERR_INDEX_OUT_OF_RANGE`), a vertex used twice in a triangle
/// (`LEPP_ERR_REPEATED_VERTEX`), zero area (`LEPP_ERR_DEGENERATE_TRIANGLE`),
/// edges of three or more triangles (`LEPP_ERR_NON_MANIFOLD`), overlapping
/// triangles (`LEPP_ERR_OVERLAP`: two on the same side of their shared edge,
/// or any two that share no edge and cover a common area; touching is fine)
/// and duplicate triangles (`LEPP_ERR_DUPLICATE`).
/// On success `*out` receives the new handle; on failure `*out` is untouched and
/// `lepp_mesh_last_error(NULL, ...)` on the same thread tells what was wrong.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_from_triangles(
    xy: *const f64,
    num_vertices: usize,
    triangles: *const lepp_index_t,
    num_triangles: usize,
    index_base: i32,
    out: *mut *mut LeppMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_from_triangles", std::ptr::null(), {
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let xy = input_entities(xy, num_vertices, 2, "xy", "vertices")?;
        let tri = input_entities(triangles, num_triangles, 3, "triangles", "triangles")?;
        let mesh = mesh_from_flat(xy, tri, index_base)?;
        out.write(Box::into_raw(LeppMesh::new(mesh, index_base)));
        Ok(())
    })
}

/// Releases a handle. NULL is fine; freeing a handle twice is not.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_free(mesh: *mut LeppMesh) {
    ffi_boundary!(value(), {
        if !mesh.is_null() {
            drop(Box::from_raw(mesh));
        }
    })
}

/// A deep copy of `mesh` (same index base, marks and parent records; the
/// copy's last error is empty). On success `*out` receives the new handle.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_clone(mesh: *const LeppMesh, out: *mut *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_clone", mesh, {
        let h = handle(mesh)?;
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        out.write(Box::into_raw(LeppMesh::new(h.mesh.clone(), h.base)));
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// Reading the mesh
// ---------------------------------------------------------------------------

/// Number of vertices (0 if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_vertices(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { mesh.as_ref().map_or(0, |h| h.mesh.num_vertices()) })
}

/// Number of triangles (0 if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_triangles(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { mesh.as_ref().map_or(0, |h| h.mesh.num_triangles()) })
}

/// The index base (0 or 1) fixed at creation; -1 if `mesh` is NULL.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_index_base(mesh: *const LeppMesh) -> i32 {
    ffi_boundary!(value - 1, { mesh.as_ref().map_or(-1, |h| h.base) })
}

/// Copies the coordinates into `xy` (`2 * capacity` doubles): `x0, y0, x1, ...`.
/// `capacity` counts vertices and must be at least `lepp_mesh_num_vertices()`.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_vertices(mesh: *const LeppMesh, xy: *mut f64, capacity: usize) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_vertices", mesh, {
        let h = handle(mesh)?;
        let v = h.mesh.vertices();
        let dst = output(xy, capacity, v.len(), 2, "xy", "vertices")?;
        for (d, s) in dst.iter_mut().zip(v.iter().flatten()) {
            d.write(*s);
        }
        Ok(())
    })
}

/// Copies the triangles into `tri` (`3 * capacity` indices in the handle's
/// base), three corners per triangle, counter-clockwise. `capacity` counts
/// triangles and must be at least `lepp_mesh_num_triangles()`.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_triangles(
    mesh: *const LeppMesh,
    tri: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_triangles", mesh, {
        let h = handle(mesh)?;
        let dst = output(tri, capacity, h.mesh.num_triangles(), 3, "tri", "triangles")?;
        per_triangle(dst, |t| h.mesh.triangle(t).map(|v| h.user(v)));
        Ok(())
    })
}

/// Copies the neighbours into `nbr` (`3 * capacity` indices in the handle's
/// base): neighbour i of a triangle lies across the edge opposite its corner
/// i; -1 marks a boundary edge in either base. `capacity` counts triangles.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_neighbors(
    mesh: *const LeppMesh,
    nbr: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_neighbors", mesh, {
        let h = handle(mesh)?;
        let dst = output(nbr, capacity, h.mesh.num_triangles(), 3, "nbr", "triangles")?;
        per_triangle(dst, |t| h.mesh.neighbors(t).map(|n| h.user(n)));
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// Markers
// ---------------------------------------------------------------------------

/// Sets the edge markers (boundary ids), three per triangle in local edge
/// order (edge i is opposite corner i); 0 means none. `n` counts triangles and
/// must equal `lepp_mesh_num_triangles()`. An interior edge's two sides must
/// agree, or one may be 0 and takes the other's value
/// (`LEPP_ERR_INCONSISTENT_MARKER` otherwise). Refinement hands the markers on
/// to the halves of a split edge; new interior edges get 0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_set_edge_markers(mesh: *mut LeppMesh, markers: *const i32, n: usize) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_set_edge_markers", mesh, {
        let h = handle_mut(mesh)?;
        let m = input_entities(markers, n, 3, "markers", "triangles")?;
        let m: Vec<[i32; 3]> = m.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        h.mesh.set_edge_markers(&m).map_err(|e| mesh_error(e, h.base))
    })
}

/// Copies the edge markers into `markers` (`3 * capacity` values, local edge
/// order). `capacity` counts triangles.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_edge_markers(
    mesh: *const LeppMesh,
    markers: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_edge_markers", mesh, {
        let h = handle(mesh)?;
        let dst = output(markers, capacity, h.mesh.num_triangles(), 3, "markers", "triangles")?;
        per_triangle(dst, |t| h.mesh.edge_markers(t));
        Ok(())
    })
}

/// Sets one marker (region id) per triangle; `n` must equal
/// `lepp_mesh_num_triangles()`. Children inherit their parent's marker.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_set_triangle_markers(
    mesh: *mut LeppMesh,
    markers: *const i32,
    n: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_set_triangle_markers", mesh, {
        let h = handle_mut(mesh)?;
        let m = input_entities(markers, n, 1, "markers", "triangles")?;
        h.mesh.set_triangle_markers(m).map_err(|e| mesh_error(e, h.base))
    })
}

/// Copies the triangle markers into `markers` (`capacity` values).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_triangle_markers(
    mesh: *const LeppMesh,
    markers: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_triangle_markers", mesh, {
        let h = handle(mesh)?;
        let dst = output(markers, capacity, h.mesh.num_triangles(), 1, "markers", "triangles")?;
        per_triangle(dst, |t| [h.mesh.triangle_marker(t)]);
        Ok(())
    })
}
