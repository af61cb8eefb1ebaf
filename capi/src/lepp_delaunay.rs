//! Lepp-Delaunay: constrained Delaunay meshes of planar straight-line graphs,
//! and quality refinement of any mesh.

use crate::boundary::ffi_boundary;
use crate::budget::{caller_budget, stop_code};
use crate::buffer::{input, input_entities};
use crate::errors::{bad_parameter, fail, mesh_error, pslg_error, Res};
use crate::handle::{handle, handle_whole, Handle, InputReport, LeppMesh};
use crate::numbering::pslg_from_flat;
use crate::status::LeppStatus;
use crate::types::*;
use crate::versioned::{check_versioned, read_versioned, write_versioned};
use lepp_core::mesh::Mesh;
use lepp_core::meshing::lepp_delaunay::{QualityParams, QualityStats, Strategy};
use std::ffi::c_void;

/// Creates the constrained Delaunay triangulation of a planar straight-line
/// graph (PSLG), restricted to its domain, as a new handle with index base
/// `index_base` (0 or 1).
///
/// * `xy`: `2 * num_points` doubles; mesh vertex i is point i (points outside
///   the domain stay as unused vertices).
/// * `segments`: `2 * num_segments` point indices counted from `index_base`;
///   each segment becomes a chain of constrained edges.
/// * `segment_markers`: one per segment, or NULL (all 0); the mesh edges of a
///   segment carry its marker (`lepp_mesh_get_edge_markers()`), also after
///   refinement.
/// * `holes`: `2 * num_holes` doubles, x, y of a point in each hole: the part
///   of the domain containing it (bounded by segments) is removed.
/// * `regions`: `4 * num_regions` doubles, each x, y, region id, max area
///   (`<= 0`: no bound), as in Triangle's region list: the triangles of the
///   part containing (x, y) get the id as triangle marker (0 where no region
///   point lies) and, for `lepp_mesh_refine_quality()`, the area bound.
///
/// The domain is what the segments enclose, less the holes; with no segments
/// at all, the convex hull of the points is meshed (its edges become
/// constrained boundary edges with marker 0). Every edge between two regions
/// or between the domain and a removed part is constrained.
///
/// Faults, each naming the offending entries in `index_base`:
/// `LEPP_ERR_NON_FINITE` / `LEPP_ERR_COORDINATE_RANGE` (a point, hole or
/// region coordinate), `LEPP_ERR_INDEX_OUT_OF_RANGE` (a segment end),
/// `LEPP_ERR_DUPLICATE_POINT`, `LEPP_ERR_ZERO_LENGTH_SEGMENT`,
/// `LEPP_ERR_SEGMENTS_CROSS`, `LEPP_ERR_SEGMENTS_OVERLAP`,
/// `LEPP_ERR_SEGMENT_THROUGH_POINT`, `LEPP_ERR_UNBOUNDED_DOMAIN`,
/// `LEPP_ERR_EMPTY_DOMAIN`, `LEPP_ERR_SEED_OUTSIDE_DOMAIN`,
/// `LEPP_ERR_SEED_ON_BOUNDARY`, `LEPP_ERR_INVALID_ARGUMENT` (a NaN area
/// bound), `LEPP_ERR_BAD_INDEX_BASE`. On success `*out` receives the handle;
/// on failure `*out` is untouched and `lepp_mesh_last_error(NULL, ...)` tells
/// what was wrong. Array pointers may be NULL when their count is 0.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn lepp_mesh_from_pslg(
    xy: *const f64,
    num_points: usize,
    segments: *const lepp_index_t,
    num_segments: usize,
    segment_markers: *const i32,
    holes: *const f64,
    num_holes: usize,
    regions: *const f64,
    num_regions: usize,
    index_base: i32,
    out: *mut *mut LeppMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_from_pslg", crate::handle::NO_MESH, {
        let pslg = [(xy, num_points), (holes, num_holes), (regions, num_regions)];
        from_pslg(pslg, (segments, num_segments, segment_markers), index_base, 0, out)
    })
}

/// Triangle's `-c`: mesh the convex hull of the points, the segments inside
/// it as constraints (see `lepp_mesh_from_pslg_with_flags()`).
pub const LEPP_PSLG_CONVEX_HULL: u32 = 1;

/// Triangle's way with hole points outside the domain (outside the convex
/// hull, or in the exterior, which is removed anyway): ignore them instead
/// of failing with `LEPP_ERR_SEED_OUTSIDE_DOMAIN`, and list them for
/// `lepp_mesh_get_exterior_holes()` (real `.poly` files have such holes).
/// Since 0.4.0.
pub const LEPP_PSLG_IGNORE_EXTERIOR_HOLES: u32 = 2;

/// Every `LEPP_PSLG_*` flag this library knows.
const KNOWN_FLAGS: u32 = LEPP_PSLG_CONVEX_HULL | LEPP_PSLG_IGNORE_EXTERIOR_HOLES;

/// `lepp_mesh_from_pslg()` with `flags`, a bitwise OR of `LEPP_PSLG_*`:
/// * `LEPP_PSLG_CONVEX_HULL`: the domain is the convex hull of the points,
///   whether or not segments enclose it (Triangle's `-c`). Segments become
///   constrained edges inside it, hull edges constrained boundary edges
///   (marker 0 unless a segment lies on them); holes still remove what the
///   segments around them enclose.
/// * `LEPP_PSLG_IGNORE_EXTERIOR_HOLES`: hole points outside the domain are
///   ignored and listed (`lepp_mesh_num_exterior_holes()`), as Triangle does.
///
/// An unknown bit is `LEPP_ERR_INVALID_ARGUMENT` (flags of a newer library
/// are refused, not ignored). Since 0.3.0.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn lepp_mesh_from_pslg_with_flags(
    xy: *const f64,
    num_points: usize,
    segments: *const lepp_index_t,
    num_segments: usize,
    segment_markers: *const i32,
    holes: *const f64,
    num_holes: usize,
    regions: *const f64,
    num_regions: usize,
    index_base: i32,
    flags: u32,
    out: *mut *mut LeppMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_from_pslg_with_flags", crate::handle::NO_MESH, {
        let pslg = [(xy, num_points), (holes, num_holes), (regions, num_regions)];
        from_pslg(pslg, (segments, num_segments, segment_markers), index_base, flags, out)
    })
}

/// The body of both PSLG constructors: `[(xy, n), (holes, n), (regions, n)]`.
///
/// # Safety
/// The pointers hold the counts given (or are NULL with a count of 0).
unsafe fn from_pslg(
    [(xy, num_points), (holes, num_holes), (regions, num_regions)]: [(*const f64, usize); 3],
    (segments, num_segments, segment_markers): (*const lepp_index_t, usize, *const i32),
    index_base: i32,
    flags: u32,
    out: *mut *mut LeppMesh,
) -> Res<()> {
    if out.is_null() {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
    }
    if flags & !KNOWN_FLAGS != 0 {
        return fail(
            LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
            format!(
                "flags = {flags:#x}: unknown bits {:#x} (known: LEPP_PSLG_CONVEX_HULL = 1, \
                 LEPP_PSLG_IGNORE_EXTERIOR_HOLES = 2)",
                flags & !KNOWN_FLAGS
            ),
        );
    }
    let xy = input_entities(xy, num_points, 2, "xy", "points")?;
    let seg = input_entities(segments, num_segments, 2, "segments", "segments")?;
    let markers =
        if segment_markers.is_null() { None } else { Some(input(segment_markers, num_segments, "segment_markers")?) };
    let holes = input_entities(holes, num_holes, 2, "holes", "holes")?;
    let regions = input_entities(regions, num_regions, 4, "regions", "regions")?;
    let mut pslg = pslg_from_flat(xy, seg, markers, holes, regions, index_base)?;
    pslg.convex_hull = flags & LEPP_PSLG_CONVEX_HULL != 0;
    let (mesh, exterior_holes) = if flags & LEPP_PSLG_IGNORE_EXTERIOR_HOLES != 0 {
        let (mesh, report) = Mesh::from_pslg_with_report(&pslg).map_err(|e| pslg_error(e, index_base))?;
        (mesh, report.exterior_holes.iter().map(|&h| h as u32).collect())
    } else {
        (Mesh::from_pslg(&pslg).map_err(|e| pslg_error(e, index_base))?, Vec::new())
    };
    let input = InputReport { exterior_holes, ..InputReport::default() };
    out.write(Handle::reporting(mesh, index_base, input).into_raw());
    Ok(())
}

/// How many hole points `LEPP_PSLG_IGNORE_EXTERIOR_HOLES` ignored when this
/// handle was made (0 otherwise, and for NULL). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_exterior_holes(mesh: *const LeppMesh) -> usize {
    ffi_boundary!(value 0, { handle(mesh).map_or(0, |h| h.input.exterior_holes.len()) })
}

/// Copies into `holes` (`capacity` indices, the handle's base, increasing)
/// the hole points that were ignored as outside the domain. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_exterior_holes(
    mesh: *const LeppMesh,
    holes: *mut lepp_index_t,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_exterior_holes", mesh, {
        let h = handle(mesh)?;
        h.copy_indices(&h.input.exterior_holes, holes, capacity, "holes", "ignored hole points")
    })
}

/// Fills `*params` with the defaults (and `params->size`): θ = 20 degrees, no
/// area bound, `LEPP_STRATEGY_IMPROVED`, constrained targets first, the
/// default vertex budget, edge floor 1/8 of the smallest feature. NULL is
/// ignored.
#[no_mangle]
pub unsafe extern "C" fn lepp_quality_params_default(params: *mut LeppQualityParams) {
    ffi_boundary!(value(), {
        if !params.is_null() && params.is_aligned() {
            params.write(quality_params(&QualityParams::default()));
        }
    })
}

/// Lepp-Delaunay quality refinement (Rivara's Algorithm 3.4 with the point
/// selection `params->strategy`): inserts points by constrained Delaunay
/// insertion until no triangle has an angle below `params->min_angle_deg` or
/// an area above its bound, or the budget runs out.
///
/// Works on any mesh: one from `lepp_mesh_from_pslg()`, or from triangles,
/// where first every boundary edge, every edge with a non-zero marker and
/// every edge between different triangle markers is made constrained; then
/// unconstrained edges are flipped until the mesh is constrained Delaunay.
/// Constrained edges are only ever split at their midpoints, so the boundary,
/// the edge markers and the triangle markers are kept. Pending marks are
/// dropped; afterwards every triangle and vertex is its own parent. The mesh
/// can be marked and refined by Lepp-Bisection afterwards.
///
/// `params` may be NULL (the defaults). Its fields are checked before anything
/// is done: a bad value gives `LEPP_ERR_INVALID_ARGUMENT` and leaves the mesh
/// unchanged. `stats` may be NULL; otherwise set `stats->size =
/// sizeof(LeppQualityStats)`. Stopping on the budget (or leaving triangles
/// bad at small input angles) is not an error: the result is `LEPP_OK`, the
/// mesh is valid and `stats->complete` is 0, `stats->bad_left` the number of
/// triangles still bad.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_refine_quality(
    mesh: *mut LeppMesh,
    params: *const LeppQualityParams,
    stats: *mut LeppQualityStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_refine_quality", mesh, {
        refine_quality(mesh, params, None, std::ptr::null_mut(), std::ptr::null(), stats)
    })
}

/// `lepp_mesh_refine_quality()` within `budget` (NULL: no limits beyond
/// `params->max_new_vertices`; see `LeppBudget`). When a limit stops it, the
/// call returns `LEPP_OK` with a valid mesh, `stats->complete` is 0 and
/// `stats->stop` names the limit.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_refine_quality_with_budget(
    mesh: *mut LeppMesh,
    params: *const LeppQualityParams,
    budget: *const LeppBudget,
    stats: *mut LeppQualityStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_refine_quality_with_budget", mesh, {
        refine_quality(mesh, params, None, std::ptr::null_mut(), budget, stats)
    })
}

/// `lepp_mesh_refine_quality_with_budget()` where a triangle is also refined
/// when `refine_if` (see `LeppCriterionFn`; NULL: none) returns non-zero for
/// it, as if it were above its area bound: a size function, or a quality
/// measure of your own. No edge floor applies to such triangles, so a
/// criterion that never says "enough" ends on the vertex budget; the floor of
/// the angle criterion stays relative to the input's features (lower
/// `params->min_edge_fraction` when the criterion asks for far shorter edges).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_refine_quality_by(
    mesh: *mut LeppMesh,
    params: *const LeppQualityParams,
    refine_if: LeppCriterionFn,
    user: *mut c_void,
    budget: *const LeppBudget,
    stats: *mut LeppQualityStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_refine_quality_by", mesh, {
        refine_quality(mesh, params, refine_if, user, budget, stats)
    })
}

/// # Safety
/// As [`lepp_mesh_refine_quality_by`].
unsafe fn refine_quality(
    mesh: *mut LeppMesh,
    params: *const LeppQualityParams,
    refine_if: LeppCriterionFn,
    user: *mut c_void,
    budget: *const LeppBudget,
    stats: *mut LeppQualityStats,
) -> Res<()> {
    let h = handle_whole(mesh)?;
    let p = if params.is_null() {
        QualityParams::default()
    } else {
        let size = check_versioned(params, "params", "LeppQualityParams")?;
        core_quality_params(&read_versioned(params, quality_params(&QualityParams::default()), size))?
    };
    let size = if stats.is_null() { 0 } else { check_versioned(stats, "stats", "LeppQualityStats")? };
    let budget = caller_budget(budget)?;
    let ask = |t: &[[f64; 2]; 3], region: i32| match refine_if {
        // SAFETY: the caller's callback, under the contract of `LeppCriterionFn`.
        Some(f) => unsafe { f(t.as_ptr().cast::<f64>(), region, user) != 0 },
        None => false,
    };
    let criterion: Option<lepp_core::meshing::lepp_delaunay::Criterion> = refine_if.map(|_| &ask as _);
    // Fails only on bad parameters, before touching the mesh.
    let s = budget.run(|b| h.mesh.refine_quality(&p, Some(b), criterion)).map_err(|e| mesh_error(e, h.base))?;
    if !stats.is_null() {
        write_versioned(stats, quality_stats(&s), size);
    }
    Ok(())
}

fn quality_params(p: &QualityParams) -> LeppQualityParams {
    LeppQualityParams {
        size: std::mem::size_of::<LeppQualityParams>(),
        min_angle_deg: p.min_angle_deg.unwrap_or(0.0),
        max_area: p.max_area.unwrap_or(0.0),
        strategy: match p.strategy {
            Strategy::Improved => LEPP_STRATEGY_IMPROVED,
            Strategy::Original => LEPP_STRATEGY_ORIGINAL,
            Strategy::Centroid => LEPP_STRATEGY_CENTROID,
        },
        constrained_first: i32::from(p.constrained_first),
        max_new_vertices: p.max_new_vertices.unwrap_or(0),
        min_edge_fraction: p.min_edge_fraction.unwrap_or(0.0),
    }
}

/// The caller's parameters for the core; the integer fields are checked here,
/// the sentinels mapped, the real values checked by the core (before it
/// changes anything).
fn core_quality_params(p: &LeppQualityParams) -> Res<QualityParams> {
    let strategy = match p.strategy {
        LEPP_STRATEGY_IMPROVED => Strategy::Improved,
        LEPP_STRATEGY_ORIGINAL => Strategy::Original,
        LEPP_STRATEGY_CENTROID => Strategy::Centroid,
        other => {
            return fail(
                LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
                format!(
                    "params->strategy = {other}: expected LEPP_STRATEGY_IMPROVED (0), LEPP_STRATEGY_ORIGINAL (1) \
                     or LEPP_STRATEGY_CENTROID (2)"
                ),
            )
        }
    };
    if p.constrained_first != 0 && p.constrained_first != 1 {
        return fail(
            LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
            format!("params->constrained_first = {}: expected 0 or 1", p.constrained_first),
        );
    }
    // The C sentinels: max_area <= 0 is no bound, max_new_vertices 0 the
    // default budget; 0 for the angle or the floor already means none.
    if p.max_area.is_nan() || p.max_area == f64::INFINITY {
        return Err(bad_parameter("max_area", p.max_area, "a finite number (<= 0: no bound)"));
    }
    Ok(QualityParams {
        min_angle_deg: Some(p.min_angle_deg),
        max_area: Some(p.max_area).filter(|&a| a > 0.0),
        strategy,
        constrained_first: p.constrained_first == 1,
        max_new_vertices: Some(p.max_new_vertices).filter(|&n| n > 0),
        min_edge_fraction: Some(p.min_edge_fraction),
    })
}

fn quality_stats(s: &QualityStats) -> LeppQualityStats {
    LeppQualityStats {
        size: std::mem::size_of::<LeppQualityStats>(),
        targets: s.targets,
        processed: s.processed,
        terminal_midpoints: s.terminal_midpoints,
        constrained_midpoints: s.constrained_midpoints,
        midsize_midpoints: s.midsize_midpoints,
        centroids: s.centroids,
        new_vertices: s.new_vertices(),
        flips: s.flips,
        newly_constrained_edges: s.newly_constrained_edges,
        min_input_angle_deg: s.min_input_angle_deg,
        small_input_angles: s.small_input_angles,
        min_angle_deg: s.min_angle_deg,
        max_angle_deg: s.max_angle_deg,
        bad_left: s.bad_left,
        bad_at_input_corners: s.bad_at_input_corners,
        set_aside_at_floor: s.set_aside_at_floor,
        set_aside_other: s.set_aside_other,
        budget_exhausted: i32::from(s.stop == lepp_core::Stop::SizeLimit),
        complete: i32::from(s.is_complete()),
        stop: stop_code(s.stop),
    }
}
