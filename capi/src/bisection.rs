//! Marking triangles, Lepp-Bisection of the marks, and the parent records of
//! the last refinement.

use crate::boundary::ffi_boundary;
use crate::budget::{caller_budget, stop_code};
use crate::buffer::{input, output};
use crate::errors::{fail, mesh_error, Res};
use crate::handle::{handle, handle_mut, handle_whole, live, LeppMesh};
use crate::numbering::mark;
use crate::status::LeppStatus;
use crate::types::{lepp_index_t, LeppBudget, LeppMarkFn, LeppMeshStatistics, LeppRefineStats};
use crate::versioned::{check_versioned, write_versioned};
use lepp_core::bisection::MeshStatistics;
use std::ffi::c_void;

/// Marks the `n` listed triangles (indices in the handle's base) for the next
/// `lepp_mesh_refine()`. Marks accumulate over calls and duplicates are fine.
/// If any index is invalid, nothing is marked (`LEPP_ERR_INDEX_OUT_OF_RANGE`,
/// the message names the entry and the index).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark(mesh: *mut LeppMesh, triangles: *const lepp_index_t, n: usize) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark", mesh, {
        let h = handle_mut(mesh)?;
        let t = input(triangles, n, "triangles")?;
        let base = h.base;
        mark(&mut h.mesh, t, base)
    })
}

/// Calls `callback` once per triangle, in index order, and marks those for
/// which it returns a positive value (see `LeppMarkFn`). A negative return
/// stops the call: nothing is marked and `LEPP_ERR_CALLBACK` is returned.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_by(mesh: *mut LeppMesh, callback: LeppMarkFn, user: *mut c_void) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_by", mesh, {
        let Some(callback) = callback else {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "callback is NULL");
        };
        let chosen = ask_each_triangle(mesh, callback, user)?;
        let h = handle_mut(mesh)?;
        h.mesh.mark(&chosen).map_err(|e| mesh_error(e, 0))
    })
}

/// The triangles (0-based, in index order) for which the caller's
/// `callback` returns a positive value; a negative one is
/// `LEPP_ERR_CALLBACK`. Asks through a shared borrow, so the callback may
/// read the same handle.
///
/// # Safety
/// `mesh` is NULL or a live handle; `callback` honours `LeppMarkFn`.
pub(crate) unsafe fn ask_each_triangle(
    mesh: *const LeppMesh,
    callback: unsafe extern "C" fn(*const f64, lepp_index_t, *mut c_void) -> std::ffi::c_int,
    user: *mut c_void,
) -> Res<Vec<u32>> {
    let h = handle(mesh)?;
    let mut chosen = Vec::new();
    for t in 0..h.mesh.num_triangles() as u32 {
        let p = h.mesh.points(t);
        let xy = [p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1]];
        let r = callback(xy.as_ptr(), h.user(t), user);
        if r < 0 {
            return fail(
                LeppStatus::LEPP_ERR_CALLBACK,
                format!("the callback returned {r} for triangle {}; nothing was marked", h.user(t)),
            );
        }
        if r > 0 {
            chosen.push(t);
        }
    }
    Ok(chosen)
}

/// Marks every triangle: the next refine is one round of uniform refinement.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_all(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_all", mesh, {
        handle_mut(mesh)?.mesh.mark_all();
        Ok(())
    })
}

/// Marks the triangles whose area exceeds `max_area` (`LEPP_ERR_INVALID_ARGUMENT`
/// if it is NaN).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_area_above(mesh: *mut LeppMesh, max_area: f64) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_area_above", mesh, {
        let h = handle_mut(mesh)?;
        h.mesh.mark_area_above(max_area).map_err(|e| mesh_error(e, h.base))
    })
}

/// Marks the triangles whose smallest angle is below `degrees`
/// (`LEPP_ERR_INVALID_ARGUMENT` if it is NaN).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_min_angle_below(mesh: *mut LeppMesh, degrees: f64) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_min_angle_below", mesh, {
        let h = handle_mut(mesh)?;
        h.mesh.mark_min_angle_below(degrees).map_err(|e| mesh_error(e, h.base))
    })
}

/// Marks the triangles within distance `radius` of the point (`x`, `y`);
/// touching counts, so `radius = 0` marks the triangles containing the point.
/// `x` and `y` must be finite and `radius` at least 0 (`LEPP_ERR_INVALID_ARGUMENT`).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_near(mesh: *mut LeppMesh, x: f64, y: f64, radius: f64) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_near", mesh, {
        let h = handle_mut(mesh)?;
        h.mesh.mark_near([x, y], radius).map_err(|e| mesh_error(e, h.base))
    })
}

/// Drops all pending marks.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_clear_marks(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_clear_marks", mesh, {
        handle_mut(mesh)?.mesh.clear_marks();
        Ok(())
    })
}

/// Number of distinct triangles currently marked (0 if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_marked(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_marked()) })
}

/// Lets Lepp-Bisection (`lepp_mesh_refine*`) on this handle use up to `n`
/// threads (1 .. `LEPP_MAX_THREADS`; 1, the default, runs on the calling
/// thread only, so a host that runs its own threads is never
/// oversubscribed). The output arrays are bit-identical for every `n`: a
/// large call is split into blocks of the plane fixed by the mesh and the
/// marks, never by the thread count. The threads are started by each large
/// call and end with it; none is left running between calls. Several host
/// threads may each refine their own handle with threads at once.
/// `LEPP_ERR_INVALID_ARGUMENT` for `n` out of range (the setting stays).
/// `lepp_mesh_clone()` copies the setting.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_set_num_threads(mesh: *mut LeppMesh, n: i32) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_set_num_threads", mesh, {
        let h = handle_mut(mesh)?;
        h.mesh.set_num_threads(i64::from(n)).map_err(|e| mesh_error(e, h.base))
    })
}

/// The thread count set by `lepp_mesh_set_num_threads()` (1 by default; 0
/// if `mesh` is NULL).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_threads(mesh: *const LeppMesh) -> i32 {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_threads() as i32) })
}

/// Refines every marked triangle by Lepp-Bisection and consumes the marks. The
/// mesh stays conforming, no angle drops below half the smallest angle of the
/// input, and the result does not depend on the order (or repetition) of the
/// marks: the output arrays are bit-identical. Triangles
/// of the previous mesh keep their indices (one child of each bisected
/// triangle keeps it); new triangles and vertices are appended.
///
/// `stats` may be NULL (the fast path). Otherwise set `stats->size =
/// sizeof(LeppRefineStats)`; the call then also measures the mesh before and
/// after (O(number of triangles) more). If refinement had to stop early,
/// `stats->complete` is 0 and the unprocessed marks stay pending (check
/// `lepp_mesh_num_marked()` when `stats` is NULL).
///
/// A part of a partitioned mesh (`lepp_mesh_set_partition()`,
/// `lepp_mpi_scatter()`) refuses it with `LEPP_ERR_INVALID_ARGUMENT`: refine
/// the parts together with `lepp_mpi_refine()` (or `lepp_part_begin()` and
/// its rounds), or call `lepp_mesh_clear_partition()` first.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_refine(mesh: *mut LeppMesh, stats: *mut LeppRefineStats) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_refine", mesh, { refine(mesh, std::ptr::null(), stats) })
}

/// `lepp_mesh_refine()` within `budget` (NULL: no limits; see `LeppBudget`).
/// When a limit stops it, the call returns `LEPP_OK`, the mesh is conforming
/// and partly refined, the marks not yet refined stay pending (a later call
/// goes on with them; the final mesh is the one a single call would give),
/// `stats->complete` is 0 and `stats->stop` names the limit.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_refine_with_budget(
    mesh: *mut LeppMesh,
    budget: *const LeppBudget,
    stats: *mut LeppRefineStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_refine_with_budget", mesh, { refine(mesh, budget, stats) })
}

/// # Safety
/// As [`lepp_mesh_refine_with_budget`].
unsafe fn refine(mesh: *mut LeppMesh, budget: *const LeppBudget, stats: *mut LeppRefineStats) -> Res<()> {
    let h = handle_whole(mesh)?;
    let size = if stats.is_null() { 0 } else { check_versioned(stats, "stats", "LeppRefineStats")? };
    let budget = caller_budget(budget)?;
    // Without stats, the fast path: no O(n) statistics before and after.
    let before = (!stats.is_null()).then(|| h.mesh.statistics());
    let s = budget.run(|b| h.mesh.refine_within(b));
    let Some(before) = before else { return Ok(()) };
    let value = LeppRefineStats {
        size: std::mem::size_of::<LeppRefineStats>(),
        targets: s.targets,
        processed: s.processed,
        bisections: s.bisections,
        new_vertices: s.new_vertices,
        avg_lepp_star: s.avg_lepp_star,
        max_lepp_length: s.max_lepp_length,
        complete: i32::from(s.is_complete()),
        before: statistics(&before),
        after: statistics(&h.mesh.statistics()),
        stop: stop_code(s.stop),
    };
    write_versioned(stats, value, size);
    Ok(())
}

fn statistics(s: &MeshStatistics) -> LeppMeshStatistics {
    LeppMeshStatistics {
        num_triangles: s.quality.num_triangles,
        min_angle: s.quality.min_angle.min,
        max_angle: s.quality.max_angle.max,
        mean_min_angle: s.quality.min_angle.mean,
        terminal_ratio: s.terminal_ratio,
        quasi_equilateral_ratio: s.quasi_equilateral_ratio,
    }
}

/// Copies into `parent` (`capacity` indices, the handle's base) the parent of
/// each triangle: the triangle of the mesh before the last `lepp_mesh_refine()`
/// that contains it (itself before any refinement).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_triangle_parents(
    mesh: *const LeppMesh,
    parent: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_triangle_parents", mesh, {
        let h = handle(mesh)?;
        let n = h.mesh.num_triangles();
        let dst = output(parent, capacity, n, 1, "parent", "triangles")?;
        for (t, d) in dst.iter_mut().enumerate() {
            d.write(h.user(h.mesh.triangle_parent(t as u32)));
        }
        Ok(())
    })
}

/// Copies into `ab` (`2 * capacity` indices, the handle's base) the parents of
/// each vertex relative to the last `lepp_mesh_refine()`: a vertex that existed
/// before it reports itself twice; a new one the two endpoints of the edge it
/// was born on (its midpoint), both with smaller indices. So a piecewise-linear
/// field is carried over exactly by `u[v] = (u[a] + u[b]) / 2` in index order.
/// `capacity` counts vertices.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_vertex_parents(
    mesh: *const LeppMesh,
    ab: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_vertex_parents", mesh, {
        let h = handle(mesh)?;
        let n = h.mesh.num_vertices();
        let dst = output(ab, capacity, n, 2, "ab", "vertices")?;
        for (v, d) in dst.chunks_exact_mut(2).enumerate() {
            let [a, b] = h.mesh.vertex_parents(v as u32);
            d[0].write(h.user(a));
            d[1].write(h.user(b));
        }
        Ok(())
    })
}

/// Carries a vertex field (P1 data) over the last `lepp_mesh_refine()`:
/// `values` holds `num_components` doubles per vertex of the mesh before it
/// (`num_previous` vertices, which must be that count: `lepp_mesh_num_vertices()`
/// read before refining), `out` receives `num_components` per vertex of the
/// mesh now (`capacity` counts vertices). Old vertices keep their values, each
/// new one gets the average of its two vertex parents, in index order: exact
/// for fields linear on each triangle. `values` and `out` may not overlap.
/// Faults: `LEPP_ERR_INVALID_ARGUMENT` (0 components, or `num_previous` is
/// not the count before the last refine), `LEPP_ERR_NULL_ARGUMENT`,
/// `LEPP_ERR_BUFFER_TOO_SMALL`. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_interpolate(
    mesh: *const LeppMesh,
    values: *const f64,
    num_previous: usize,
    num_components: usize,
    out: *mut f64,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_interpolate", mesh, {
        let h = handle(mesh)?;
        if num_components == 0 {
            return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "num_components = 0: expected at least 1");
        }
        let before = h.mesh.previous_num_vertices();
        if num_previous != before {
            return fail(
                LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
                format!("num_previous = {num_previous}: the mesh had {before} vertices before the last refine"),
            );
        }
        let Some(n_in) = num_previous.checked_mul(num_components) else {
            return fail(LeppStatus::LEPP_ERR_TOO_LARGE, "num_previous * num_components overflows");
        };
        let v = input(values, n_in, "values")?;
        let dst = output(out, capacity, h.mesh.num_vertices(), num_components, "out", "vertices")?;
        let carried = h.mesh.interpolate(v, num_components).map_err(|e| mesh_error(e, h.base))?;
        for (d, x) in dst.iter_mut().zip(carried) {
            d.write(x);
        }
        Ok(())
    })
}
