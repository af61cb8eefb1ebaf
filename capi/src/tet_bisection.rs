//! Marking tetrahedra, their Lepp-Bisection, the parent records of the last
//! refinement and P1 data carried over it: the calls of `bisection.rs` for
//! a `LeppTetMesh`.

use crate::boundary::ffi_boundary;
use crate::budget::{caller_budget, stop_code};
use crate::buffer::{input, output};
use crate::errors::{fail, mesh_error, Res};
use crate::handle::{handle, handle_mut, live, LeppTetMesh};
use crate::numbering::check_base;
use crate::status::LeppStatus;
use crate::types::{lepp_index_t, LeppBudget, LeppTetMarkFn, LeppTetRefineStats};
use crate::versioned::{check_versioned, write_versioned};

use std::ffi::c_void;

/// Marks the `n` listed tetrahedra (the handle's base) for the next
/// `lepp_tetmesh_refine()`. Marks accumulate over calls and duplicates are
/// fine. If any index is invalid, nothing is marked
/// (`LEPP_ERR_INDEX_OUT_OF_RANGE`, naming the entry and the index). Since
/// 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_mark(
    mesh: *mut LeppTetMesh,
    indices: *const lepp_index_t,
    count: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_mark", mesh, {
        let h = handle_mut(mesh)?;
        let base = h.base;
        let list = input(indices, count, "indices")?;
        let offset = check_base(base)?;
        h.mesh.mark_numbered(list.len(), offset, |k| i64::from(list[k])).map_err(|e| mesh_error(e, base))
    })
}

/// Marks every tetrahedron: the next refine bisects each once. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_mark_all(mesh: *mut LeppTetMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_mark_all", mesh, {
        handle_mut(mesh)?.mesh.mark_all();
        Ok(())
    })
}

/// Calls `callback` once per tetrahedron, in index order, and marks those
/// for which it returns a positive value (see `LeppTetMarkFn`). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_mark_by(
    mesh: *mut LeppTetMesh,
    callback: LeppTetMarkFn,
    user: *mut c_void,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_mark_by", mesh, {
        let Some(callback) = callback else {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "callback is NULL");
        };
        // Asked through a shared borrow: the callback may read the handle.
        let chosen = {
            let h = handle(mesh)?;
            let mut chosen = Vec::new();
            for t in 0..h.mesh.num_tetrahedra() as u32 {
                let xyz: Vec<f64> = h.mesh.points(t).iter().flatten().copied().collect();
                let r = callback(xyz.as_ptr(), h.user(t), user);
                if r < 0 {
                    return fail(
                        LeppStatus::LEPP_ERR_CALLBACK,
                        format!("the callback returned {r} for tetrahedron {}; nothing was marked", h.user(t)),
                    );
                }
                if r > 0 {
                    chosen.push(t);
                }
            }
            chosen
        };
        handle_mut(mesh)?.mesh.mark(&chosen).map_err(|e| mesh_error(e, 0))
    })
}

/// Marks the tetrahedra whose volume exceeds `max_volume`
/// (`LEPP_ERR_INVALID_ARGUMENT` for NaN). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_mark_volume_above(mesh: *mut LeppTetMesh, max_volume: f64) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_mark_volume_above", mesh, {
        let h = handle_mut(mesh)?;
        let base = h.base;
        h.mesh.mark_volume_above(max_volume).map_err(|e| mesh_error(e, base))
    })
}

/// Marks the tetrahedra within `radius` of the point `(x, y, z)` (radius 0:
/// those containing it); `LEPP_ERR_INVALID_ARGUMENT` unless the point is
/// finite and the radius at least 0. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_mark_near(
    mesh: *mut LeppTetMesh,
    x: f64,
    y: f64,
    z: f64,
    radius: f64,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_mark_near", mesh, {
        let h = handle_mut(mesh)?;
        let base = h.base;
        h.mesh.mark_near([x, y, z], radius).map_err(|e| mesh_error(e, base))
    })
}

/// Marks the tetrahedra whose smallest dihedral angle is below `degrees`
/// (`LEPP_ERR_INVALID_ARGUMENT` for NaN). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_mark_min_dihedral_below(mesh: *mut LeppTetMesh, degrees: f64) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_mark_min_dihedral_below", mesh, {
        let h = handle_mut(mesh)?;
        let base = h.base;
        h.mesh.mark_min_dihedral_below(degrees).map_err(|e| mesh_error(e, base))
    })
}

/// Drops the pending marks. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_clear_marks(mesh: *mut LeppTetMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_clear_marks", mesh, {
        handle_mut(mesh)?.mesh.clear_marks();
        Ok(())
    })
}

/// Number of distinct pending marks (0 if `mesh` is NULL). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_num_marked(mesh: *const LeppTetMesh) -> usize {
    ffi_boundary!(value 0, { live(mesh).map_or(0, |h| h.mesh.num_marked()) })
}

/// Refines every marked tetrahedron by Lepp-Bisection of tetrahedra and
/// consumes the marks: the result is the smallest conforming longest-edge
/// refinement in which every marked tetrahedron is bisected once,
/// independent of the order (or repetition) of the marks and, up to
/// numbering, of the numbering of the input; bit-identical from run to
/// run. Tetrahedra of the previous mesh keep their indices (one child of
/// each bisected one keeps it); new tetrahedra and vertices are appended.
/// `stats` may be NULL (the fast path); otherwise set `stats->size` and the
/// call also measures the smallest dihedral angle before and after (O(n)
/// more). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_refine(mesh: *mut LeppTetMesh, stats: *mut LeppTetRefineStats) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_refine", mesh, { refine(mesh, std::ptr::null(), stats) })
}

/// `lepp_tetmesh_refine()` within `budget` (NULL: no limits; see
/// `LeppBudget`, whose `max_triangles` bounds the tetrahedra). When a
/// limit stops it, the call returns `LEPP_OK`, the mesh is conforming, the
/// marks not yet refined stay pending (a later call goes on with them and
/// ends at the mesh one call would give), `stats->complete` is 0 and
/// `stats->stop` names the limit. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_refine_with_budget(
    mesh: *mut LeppTetMesh,
    budget: *const LeppBudget,
    stats: *mut LeppTetRefineStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_refine_with_budget", mesh, { refine(mesh, budget, stats) })
}

/// # Safety
/// As [`lepp_tetmesh_refine_with_budget`].
unsafe fn refine(mesh: *mut LeppTetMesh, budget: *const LeppBudget, stats: *mut LeppTetRefineStats) -> Res<()> {
    let h = handle_mut(mesh)?;
    let size = if stats.is_null() { 0 } else { check_versioned(stats, "stats", "LeppTetRefineStats")? };
    let budget = caller_budget(budget)?;
    let before = (!stats.is_null()).then(|| h.mesh.min_dihedral_angle());
    let s = budget.run(|b| h.mesh.refine_within(b));
    let Some(before) = before else { return Ok(()) };
    let value = LeppTetRefineStats {
        size: std::mem::size_of::<LeppTetRefineStats>(),
        targets: s.targets,
        processed: s.processed,
        bisections: s.bisections,
        new_vertices: s.new_vertices,
        max_path_length: s.max_path_length,
        complete: i32::from(s.is_complete()),
        stop: stop_code(s.stop),
        min_dihedral_before: before,
        min_dihedral_after: h.mesh.min_dihedral_angle(),
    };
    write_versioned(stats, value, size);
    Ok(())
}

/// Copies into `parent` (`capacity` indices, the handle's base) the parent
/// of each tetrahedron: the tetrahedron of the mesh before the last
/// `lepp_tetmesh_refine()` that contains it (itself before any
/// refinement). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_tetrahedron_parents(
    mesh: *const LeppTetMesh,
    parent: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_tetrahedron_parents", mesh, {
        let h = handle(mesh)?;
        let dst = output(parent, capacity, h.mesh.num_tetrahedra(), 1, "parent", "tetrahedra")?;
        for (t, d) in dst.iter_mut().enumerate() {
            d.write(h.user(h.mesh.tetrahedron_parent(t as u32)));
        }
        Ok(())
    })
}

/// Copies into `ab` (`2 * capacity` indices, the handle's base) the parents
/// of each vertex relative to the last `lepp_tetmesh_refine()`: an older
/// vertex reports itself twice, a new one the endpoints of the edge it was
/// born on (its midpoint `0.5 * (a + b)`), smaller index first, both older
/// than it; so `u[v] = (u[a] + u[b]) / 2` in index order carries P1 data
/// exactly. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_get_vertex_parents(
    mesh: *const LeppTetMesh,
    ab: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_get_vertex_parents", mesh, {
        let h = handle(mesh)?;
        let dst = output(ab, capacity, h.mesh.num_vertices(), 2, "ab", "vertices")?;
        for (v, d) in dst.chunks_exact_mut(2).enumerate() {
            let [a, b] = h.mesh.vertex_parents(v as u32);
            d[0].write(h.user(a));
            d[1].write(h.user(b));
        }
        Ok(())
    })
}

/// Carries a vertex field (P1 data, `num_components` doubles per vertex)
/// over the last `lepp_tetmesh_refine()`, as `lepp_mesh_interpolate()`:
/// `num_previous` must be the vertex count before it; `out` receives the
/// values of every vertex now (`capacity` counts vertices). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_tetmesh_interpolate(
    mesh: *const LeppTetMesh,
    values: *const f64,
    num_previous: usize,
    num_components: usize,
    out: *mut f64,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_tetmesh_interpolate", mesh, {
        let h = handle(mesh)?;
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
        let carried = h.mesh.interpolate(v, num_components).map_err(|e| mesh_error(e, h.base))?;
        let dst = output(out, capacity, h.mesh.num_vertices(), num_components.max(1), "out", "vertices")?;
        for (d, x) in dst.iter_mut().zip(carried) {
            d.write(x);
        }
        Ok(())
    })
}
