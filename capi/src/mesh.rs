//! Creating, copying and freeing a mesh, reading its arrays, and its markers.

use crate::boundary::ffi_boundary;
use crate::buffer::{input, input_entities, output, per_triangle};
use crate::errors::{fail, mesh_error};
use crate::handle::{free, handle, handle_mut, live, Handle, InputReport, LeppMesh};
use crate::numbering::mesh_and_flipped;
use crate::status::LeppStatus;
use crate::types::lepp_index_t;
use lepp_core::mesh::NONE;
use lepp_core::MeshError;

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
    ffi_boundary!(status "lepp_mesh_from_triangles", crate::handle::NO_MESH, {
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let xy = input_entities(xy, num_vertices, 2, "xy", "vertices")?;
        let tri = input_entities(triangles, num_triangles, 3, "triangles", "triangles")?;
        let (mesh, flipped) = mesh_and_flipped(xy, tri, index_base)?;
        let input = InputReport { flipped, ..InputReport::default() };
        out.write(Handle::reporting(mesh, index_base, input).into_raw());
        Ok(())
    })
}

/// As `lepp_mesh_from_triangles()`, with the markers given at once:
/// `edge_markers` (3 per triangle, or NULL) in the corner order *you* passed
/// (value k of triangle t belongs to the edge opposite your corner k), so
/// that a triangle given clockwise, which lepp stores with corners 1 and 2
/// swapped, keeps each marker on its edge; `triangle_markers` (1 per
/// triangle, or NULL). Meshes whose corners are sorted (scikit-fem's, half of
/// them clockwise) need this, or `lepp_mesh_set_edge_markers_by_vertices()`.
/// Marker faults as `lepp_mesh_set_edge_markers()` (`LEPP_ERR_INCONSISTENT_MARKER`,
/// the edge numbered in your corner order). On failure `*out` is untouched.
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_from_triangles_with_markers(
    xy: *const f64,
    num_vertices: usize,
    triangles: *const lepp_index_t,
    num_triangles: usize,
    edge_markers: *const i32,
    triangle_markers: *const i32,
    index_base: i32,
    out: *mut *mut LeppMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_from_triangles_with_markers", crate::handle::NO_MESH, {
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let xy = input_entities(xy, num_vertices, 2, "xy", "vertices")?;
        let tri = input_entities(triangles, num_triangles, 3, "triangles", "triangles")?;
        let edge = if edge_markers.is_null() { None } else { Some(input(edge_markers, 3 * num_triangles, "edge_markers")?) };
        let region =
            if triangle_markers.is_null() { None } else { Some(input(triangle_markers, num_triangles, "triangle_markers")?) };
        let (mut mesh, flipped) = mesh_and_flipped(xy, tri, index_base)?;
        let base = index_base;
        if let Some(edge) = edge {
            let mut m: Vec<[i32; 3]> = edge.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
            // Edge k is opposite corner k: swapping corners 1 and 2 swaps edges 1 and 2.
            for &t in &flipped {
                m[t as usize].swap(1, 2);
            }
            let was_flipped = |t: usize| flipped.binary_search(&(t as u32)).is_ok();
            let yours = |t: usize, e: usize| if was_flipped(t) && e > 0 { 3 - e } else { e };
            mesh.set_edge_markers(&m).map_err(|e| match e {
                MeshError::InconsistentEdgeMarker { triangle, edge, marker, other_triangle, other_marker } => {
                    let e = MeshError::InconsistentEdgeMarker {
                        triangle,
                        edge: yours(triangle, edge),
                        marker,
                        other_triangle,
                        other_marker,
                    };
                    mesh_error(e, base)
                }
                e => mesh_error(e, base),
            })?;
        }
        if let Some(region) = region {
            mesh.set_triangle_markers(region).map_err(|e| mesh_error(e, base))?;
        }
        let input = InputReport { flipped, ..InputReport::default() };
        out.write(Handle::reporting(mesh, index_base, input).into_raw());
        Ok(())
    })
}

/// How many triangles of the arrays this handle was created from were given
/// clockwise and are stored with corners 1 and 2 swapped (0 for handles from
/// a PSLG or a file, and for NULL). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_flipped_input(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { handle(mesh).map_or(0, |h| h.input.flipped.len()) })
}

/// Copies into `triangles` (`capacity` indices, the handle's base, increasing)
/// the input triangles that were given clockwise: lepp stores each with its
/// corners 1 and 2 swapped, so per-edge data in your corner order must swap
/// edges 1 and 2 there. Numbers triangles of the mesh as created (refinement
/// keeps those indices for one child). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_flipped_input(
    mesh: *const LeppMesh,
    triangles: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_flipped_input", mesh, {
        let h = handle(mesh)?;
        h.copy_indices(&h.input.flipped, triangles, capacity, "triangles", "flipped triangles")
    })
}

/// Releases a handle, first overwriting its tag (see `LeppMesh`). NULL is
/// fine, and a pointer lepp can tell is no live handle is left alone; freeing
/// a handle twice is still undefined behaviour (its memory may have been
/// reused).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_free(mesh: *mut LeppMesh) {
    ffi_boundary!(value(), { free(mesh) })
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
        let mut copy = Handle::reporting(h.mesh.clone(), h.base, h.input.clone());
        copy.partition = h.partition.clone();
        out.write(copy.into_raw());
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// Reading the mesh
// ---------------------------------------------------------------------------

/// Number of vertices (0 if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_vertices(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_vertices()) })
}

/// Number of triangles (0 if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_triangles(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_triangles()) })
}

/// The index base (0 or 1) fixed at creation; -1 if `mesh` is NULL.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_index_base(mesh: *const LeppMesh) -> i32 {
    ffi_boundary!(value - 1, { live(mesh).map_or(-1, |h| h.base) })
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
/// order (edge i is opposite corner i *as stored*: a triangle you gave
/// clockwise is stored with corners 1 and 2 swapped, see
/// `lepp_mesh_get_flipped_input()`; markers in your own corner order go to
/// `lepp_mesh_from_triangles_with_markers()`); 0 means none. `n` counts triangles and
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

/// Sets the marker of each listed edge: `edges` holds `2 * num_edges` vertex
/// indices (the handle's base; either order), `markers` one value per edge.
/// Both sides of an interior edge get it; an edge listed twice gets its last
/// value. The way FEM codes keep boundaries (vertex, vertex, id), whatever
/// the corner order of their triangles. A pair that is no edge of the mesh is
/// `LEPP_ERR_INVALID_ARGUMENT` naming its position and vertices (out-of-range
/// vertices: `LEPP_ERR_INDEX_OUT_OF_RANGE`); then nothing changes. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_set_edge_markers_by_vertices(
    mesh: *mut LeppMesh,
    edges: *const lepp_index_t,
    markers: *const i32,
    num_edges: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_set_edge_markers_by_vertices", mesh, {
        let h = handle_mut(mesh)?;
        let e = input_entities(edges, num_edges, 2, "edges", "edges")?;
        let m = input(markers, num_edges, "markers")?;
        let nv = h.mesh.num_vertices() as i64;
        let (b, mut list) = (i64::from(h.base), Vec::with_capacity(num_edges));
        for (k, (pair, &marker)) in e.chunks_exact(2).zip(m).enumerate() {
            let mut ends = [0u32; 2];
            for (end, &raw) in pair.iter().enumerate() {
                let v = i64::from(raw) - b;
                if !(0..nv).contains(&v) {
                    return fail(
                        LeppStatus::LEPP_ERR_INDEX_OUT_OF_RANGE,
                        format!("edge {}, end {}: vertex index {raw} out of range (mesh has {nv} vertices)", k as i64 + b, end as i64 + b),
                    );
                }
                ends[end] = v as u32;
            }
            list.push((ends, marker));
        }
        h.mesh.set_edge_markers_by_vertices(&list).map_err(|e| mesh_error(e, h.base))
    })
}

/// Number of boundary edges (edges of one triangle only; 0 for NULL). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_boundary_edges(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, {
        handle(mesh).map_or(0, |h| {
            let m = &h.mesh;
            (0..m.num_triangles() as u32).map(|t| m.neighbors(t).iter().filter(|&&n| n == NONE).count()).sum()
        })
    })
}

/// Copies the boundary edges into `edges` (`2 * capacity` vertex indices, the
/// handle's base; each edge once, the domain on its left, in triangle index
/// order) and their markers into `markers` (`capacity` values; NULL: not
/// wanted). `capacity` counts edges (`lepp_mesh_num_boundary_edges()`).
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_boundary_edges(
    mesh: *const LeppMesh,
    edges: *mut lepp_index_t,
    markers: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_boundary_edges", mesh, {
        let h = handle(mesh)?;
        let list = h.mesh.boundary_edges();
        let dst = output(edges, capacity, list.len(), 2, "edges", "boundary edges")?;
        let mk = if markers.is_null() {
            None
        } else {
            Some(output(markers, capacity, list.len(), 1, "markers", "boundary edges")?)
        };
        for (d, (ends, _)) in dst.chunks_exact_mut(2).zip(&list) {
            d[0].write(h.user(ends[0]));
            d[1].write(h.user(ends[1]));
        }
        if let Some(mk) = mk {
            for (d, (_, m)) in mk.iter_mut().zip(&list) {
                d.write(*m);
            }
        }
        Ok(())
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
