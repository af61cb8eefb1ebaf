//! Coarsening: marking triangles for it, undoing Lepp-Bisection, the maps of
//! the last coarsen call and the restriction of a P1 field.

use crate::bisection::ask_each_triangle;
use crate::boundary::ffi_boundary;
use crate::budget::{caller_budget, stop_code};
use crate::buffer::{input, output};
use crate::errors::{fail, mesh_error, Res};
use crate::handle::{handle, handle_mut, handle_whole, live, LeppMesh};
use crate::numbering::mark_with;
use crate::status::LeppStatus;
use crate::types::{lepp_index_t, LeppBudget, LeppCoarsenStats, LeppMarkFn};
use crate::versioned::{check_versioned, write_versioned};
use std::ffi::c_void;

/// Marks the `n` listed triangles (indices in the handle's base) for the next
/// `lepp_mesh_coarsen()`. Marks accumulate over calls and duplicates are
/// fine. If any index is invalid, nothing is marked
/// (`LEPP_ERR_INDEX_OUT_OF_RANGE`, the message names the entry and the index).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_coarsen(
    mesh: *mut LeppMesh,
    triangles: *const lepp_index_t,
    n: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_coarsen", mesh, {
        let h = handle_mut(mesh)?;
        let raw = input(triangles, n, "triangles")?;
        mark_with(raw, h.base, |zero| h.mesh.mark_coarsen(zero))
    })
}

/// Calls `callback` once per triangle, in index order, and marks for
/// coarsening those for which it returns a positive value (as
/// `lepp_mesh_mark_by()`; see `LeppMarkFn`). A negative return stops the
/// call: nothing is marked and `LEPP_ERR_CALLBACK` is returned.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_coarsen_by(
    mesh: *mut LeppMesh,
    callback: LeppMarkFn,
    user: *mut c_void,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_coarsen_by", mesh, {
        let Some(callback) = callback else {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "callback is NULL");
        };
        let chosen = ask_each_triangle(mesh, callback, user)?;
        let h = handle_mut(mesh)?;
        h.mesh.mark_coarsen(&chosen).map_err(|e| mesh_error(e, 0))
    })
}

/// Marks every triangle for coarsening: the next `lepp_mesh_coarsen()` undoes
/// every bisection it can, back to the coarsest mesh.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_coarsen_all(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_coarsen_all", mesh, {
        handle_mut(mesh)?.mesh.mark_coarsen_all();
        Ok(())
    })
}

/// Drops all pending coarsening marks.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_clear_coarsen_marks(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_clear_coarsen_marks", mesh, {
        handle_mut(mesh)?.mesh.clear_coarsen_marks();
        Ok(())
    })
}

/// Number of distinct triangles currently marked for coarsening (0 if `mesh`
/// is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_coarsen_marked(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_coarsen_marked()) })
}

/// Undoes Lepp-Bisection where the marks allow it, and consumes the marks
/// (a call its budget stops keeps those not used pending; see
/// `lepp_mesh_coarsen_with_budget()`).
///
/// Every vertex `lepp_mesh_refine()` inserted is the midpoint of a terminal
/// edge, born with four triangles around it (two on the boundary). Such a
/// vertex is removed when its triangles are still exactly those children and
/// all of them are marked: they are merged back into the triangle(s) they were
/// split from, exactly as they were (corners in their order, neighbours, edge
/// and triangle markers), and the merged triangles count as marked, so one
/// call goes back as many levels as the marks allow. The mesh stays
/// conforming. Vertices of the coarsest mesh (the input of the first
/// refinement, or the mesh the last `lepp_mesh_refine_quality()` left) are
/// never removed. A vertex is also kept when its removal would lose a marker
/// set since its birth (the two halves of its edge carry different markers,
/// or its children on one side different triangle markers).
///
/// The result depends only on the mesh and the set of marks (the output
/// arrays are bit-identical for any order or repetition of the marks).
/// Triangles and vertices below the new counts keep their indices; the ones
/// above move, in index order, into the freed indices, in index order. So
/// refining and then coarsening everything gives back the earlier arrays
/// exactly, and the cost is proportional to the triangles removed, not to the
/// mesh.
///
/// Afterwards `lepp_mesh_get_vertex_origins()` and
/// `lepp_mesh_get_triangle_targets()` map the previous mesh to the new one;
/// the parent records (`lepp_mesh_get_triangle_parents()`, ...) are reset
/// (every triangle and vertex its own parent), and pending refinement marks
/// are dropped. A refine call drops pending coarsening marks and resets the
/// maps to the identity.
///
/// `stats` may be NULL; otherwise set `stats->size = sizeof(LeppCoarsenStats)`.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_coarsen(mesh: *mut LeppMesh, stats: *mut LeppCoarsenStats) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_coarsen", mesh, { coarsen(mesh, std::ptr::null(), stats) })
}

/// `lepp_mesh_coarsen()` within `budget` (NULL: no limits; see `LeppBudget`).
/// Its time limit and progress callback (asked every `progress_interval`
/// removals) can stop the call between two merges: it returns `LEPP_OK` with
/// a conforming, partly coarsened mesh, `stats->complete = 0`, and
/// `stats->stop` naming the limit. As after a stopped refine, the marks not
/// used stay pending (the marked triangles still there, merged ones
/// included, in the new numbering; `lepp_mesh_num_coarsen_marked()` counts
/// them), so the next `lepp_mesh_coarsen*()` call goes on, and the calls
/// together remove what one call removes. The size limits never stop a
/// coarsening.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_coarsen_with_budget(
    mesh: *mut LeppMesh,
    budget: *const LeppBudget,
    stats: *mut LeppCoarsenStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_coarsen_with_budget", mesh, { coarsen(mesh, budget, stats) })
}

/// # Safety
/// As [`lepp_mesh_coarsen_with_budget`].
unsafe fn coarsen(mesh: *mut LeppMesh, budget: *const LeppBudget, stats: *mut LeppCoarsenStats) -> Res<()> {
    let h = handle_whole(mesh)?;
    let size = if stats.is_null() { 0 } else { check_versioned(stats, "stats", "LeppCoarsenStats")? };
    let budget = caller_budget(budget)?;
    let s = budget.run(|b| h.mesh.coarsen_within(b));
    if !stats.is_null() {
        let value = LeppCoarsenStats {
            size: std::mem::size_of::<LeppCoarsenStats>(),
            marked: s.marked,
            vertices_removed: s.vertices_removed,
            triangles_before: s.triangles_before,
            triangles_after: s.triangles_after,
            levels: s.levels,
            complete: i32::from(s.is_complete()),
            stop: stop_code(s.stop),
        };
        write_versioned(stats, value, size);
    }
    Ok(())
}

/// Number of vertices of the mesh before the last `lepp_mesh_coarsen()` (the
/// current number before any, or after a refinement; 0 if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_coarsen_previous_num_vertices(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.coarsen_maps().previous_num_vertices()) })
}

/// Number of triangles of the mesh before the last `lepp_mesh_coarsen()` (the
/// current number before any, or after a refinement; 0 if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_coarsen_previous_num_triangles(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.coarsen_maps().previous_num_triangles()) })
}

/// Copies into `origin` (`capacity` indices, the handle's base) the index in
/// the mesh before the last `lepp_mesh_coarsen()` of each vertex of the mesh
/// now: a P1 field is carried to the coarser mesh by `u_new[v] =
/// u_old[origin[v]]` (see `lepp_mesh_restrict_p1()`). `capacity` counts
/// vertices and must be at least `lepp_mesh_num_vertices()`.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_vertex_origins(
    mesh: *const LeppMesh,
    origin: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_vertex_origins", mesh, {
        let h = handle(mesh)?;
        let dst = output(origin, capacity, h.mesh.num_vertices(), 1, "origin", "vertices")?;
        for (v, d) in dst.iter_mut().enumerate() {
            d.write(h.user(h.mesh.vertex_origin(v as u32)));
        }
        Ok(())
    })
}

/// Copies into `target` (`capacity` indices, the handle's base), for each
/// triangle of the mesh before the last `lepp_mesh_coarsen()`, the triangle
/// of the mesh now that contains it (cell data: `c_new[target[t]]` gathers
/// `c_old[t]`). `capacity` counts triangles and must be at least
/// `lepp_mesh_coarsen_previous_num_triangles()`.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_triangle_targets(
    mesh: *const LeppMesh,
    target: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_triangle_targets", mesh, {
        let h = handle(mesh)?;
        let n = h.mesh.coarsen_maps().previous_num_triangles();
        let dst = output(target, capacity, n, 1, "target", "triangles before the last coarsen call")?;
        for (t, d) in dst.iter_mut().enumerate() {
            d.write(h.user(h.mesh.triangle_target(t as u32)));
        }
        Ok(())
    })
}

/// Restricts a P1 field (one value per vertex) of the mesh before the last
/// `lepp_mesh_coarsen()` to the mesh now, by injection: `coarse[v] =
/// fine[origin[v]]`. `n_fine` must equal
/// `lepp_mesh_coarsen_previous_num_vertices()` (`LEPP_ERR_INVALID_ARGUMENT`),
/// `capacity` (doubles) at least `lepp_mesh_num_vertices()`. `fine` and
/// `coarse` must not overlap.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_restrict_p1(
    mesh: *const LeppMesh,
    fine: *const f64,
    n_fine: usize,
    coarse: *mut f64,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_restrict_p1", mesh, {
        let h = handle(mesh)?;
        let u = input(fine, n_fine, "fine")?;
        let values = h.mesh.restrict_p1(u).map_err(|e| mesh_error(e, h.base))?;
        let dst = output(coarse, capacity, values.len(), 1, "coarse", "vertices")?;
        for (d, v) in dst.iter_mut().zip(values) {
            d.write(v);
        }
        Ok(())
    })
}
