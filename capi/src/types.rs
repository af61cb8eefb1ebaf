//! The `#[repr(C)]` structs, callback types and constants of the API (the
//! opaque handle is in `handle.rs`, the status codes in `status.rs`).

use std::ffi::{c_int, c_void};

/// A vertex or triangle index, counted from the handle's index base (0 or 1).
/// -1 means "none" (a boundary edge's neighbour) in either base.
pub type lepp_index_t = i32;

/// Called by `lepp_mesh_mark_by()` once per triangle, in index order, on the
/// calling thread. `xy` holds the triangle's corners `x0, y0, x1, y1, x2, y2`
/// (counter-clockwise), `triangle` its index in the handle's base, `user` the
/// pointer given to `lepp_mesh_mark_by()`. Return a positive value to mark the
/// triangle, 0 to leave it, a negative value to abort the call (then nothing is
/// marked and the call returns `LEPP_ERR_CALLBACK`). The callback may call
/// read-only (`const LeppMesh *`) functions on the same handle, but must not
/// modify it, and must not unwind (C++ exception, `longjmp`) through lepp.
pub type LeppMarkFn = Option<unsafe extern "C" fn(xy: *const f64, triangle: lepp_index_t, user: *mut c_void) -> c_int>;

/// Minimum, maximum and mean of one measure over the triangles (all NaN for a
/// mesh without triangles).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppSummary {
    /// Smallest value over the triangles.
    pub min: f64,
    /// Largest value over the triangles.
    pub max: f64,
    /// Mean over the triangles.
    pub mean: f64,
}

/// Mesh-level statistics recorded before and after a refinement.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppMeshStatistics {
    /// Number of triangles.
    pub num_triangles: usize,
    /// Smallest angle of the mesh, degrees.
    pub min_angle: f64,
    /// Largest angle of the mesh, degrees.
    pub max_angle: f64,
    /// Mean over triangles of each triangle's smallest angle, degrees.
    pub mean_min_angle: f64,
    /// R_T: terminal triangles / triangles.
    pub terminal_ratio: f64,
    /// R_QE: quasi-equilateral triangles / triangles.
    pub quasi_equilateral_ratio: f64,
}

/// What one `lepp_mesh_refine()` did.
///
/// Set `size = sizeof(LeppRefineStats)` before the call: lepp fills the fields
/// it knows, never writes more than `size` bytes, and sets `size` to the number
/// of bytes it wrote. A `size` smaller than this first layout is refused with
/// `LEPP_ERR_INVALID_ARGUMENT` (and the mesh is not refined). New fields will
/// only ever be appended, so old programs keep working with newer libraries.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppRefineStats {
    /// In: `sizeof(LeppRefineStats)`. Out: bytes written.
    pub size: usize,
    /// Distinct marked triangles at the start of the call.
    pub targets: usize,
    /// Targets still present when their turn came (the others had already been
    /// split on an earlier target's path, and count as refined).
    pub processed: usize,
    /// Triangles bisected; equals the number of new triangles.
    pub bisections: usize,
    /// Vertices inserted.
    pub new_vertices: usize,
    /// Mean over processed targets of |Lepp*(t)|, the number of triangles of
    /// the mesh before the call that were bisected while refining t.
    pub avg_lepp_star: f64,
    /// Longest propagating path seen.
    pub max_lepp_length: usize,
    /// 1 if every mark was processed; 0 if the call stopped early: on a size
    /// or time limit of the `LeppBudget`, on its progress callback, on the
    /// 32-bit index limit, or at an edge too short to split in floating point
    /// (`stop` says which). The mesh is conforming either way and the
    /// unprocessed marks stay pending.
    pub complete: i32,
    /// Statistics of the mesh before the call.
    pub before: LeppMeshStatistics,
    /// Statistics of the mesh after the call.
    pub after: LeppMeshStatistics,
    /// Why the call ended: `LEPP_STOP_FINISHED`, or the `LEPP_STOP_*` limit
    /// that stopped it (added in 0.2.0; not written for an older `size`).
    pub stop: i32,
}

/// Quality of a whole mesh, with the definitions of VTK's `vtkMeshQuality`
/// (so ParaView shows the same numbers). Set `size = sizeof(LeppQuality)`
/// before calling `lepp_mesh_quality()`; the protocol is that of
/// `LeppRefineStats`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppQuality {
    /// In: `sizeof(LeppQuality)`. Out: bytes written.
    pub size: usize,
    /// Number of triangles.
    pub num_triangles: usize,
    /// Number of vertices.
    pub num_vertices: usize,
    /// Smallest interior angle per triangle, degrees (60 is ideal).
    pub min_angle: LeppSummary,
    /// Largest interior angle per triangle, degrees (60 is ideal).
    pub max_angle: LeppSummary,
    /// `Lmax (a + b + c) / (4 sqrt(3) A)` (1 is ideal).
    pub aspect_ratio: LeppSummary,
    /// Circumradius over twice the inradius (1 is ideal).
    pub radius_ratio: LeppSummary,
    /// Longest over shortest edge (1 is ideal).
    pub edge_ratio: LeppSummary,
    /// `4 sqrt(3) A / (a^2 + b^2 + c^2)` (1 is ideal, 0 flat).
    pub shape: LeppSummary,
    /// Sine of the angle between the two longest edges over sin(60 degrees) (1 is ideal).
    pub scaled_jacobian: LeppSummary,
    /// Triangle area.
    pub area: LeppSummary,
    /// Sum of the triangle areas.
    pub total_area: f64,
    /// R_T: terminal triangles / triangles (0 for no triangles).
    pub terminal_ratio: f64,
    /// R_QE: quasi-equilateral triangles / triangles (0 for no triangles).
    pub quasi_equilateral_ratio: f64,
    /// Number of quasi-equilateral triangles.
    pub num_quasi_equilateral: usize,
    /// Triangles per similarity region, in the order I, II, III, IV.a, IV.b, V, VI.
    pub regions: [usize; 7],
}

/// Most threads `lepp_mesh_set_num_threads()` accepts.
pub const LEPP_MAX_THREADS: i32 = 256;

/// `LeppQualityParams::strategy`: Algorithm 5.1 of the thesis (the default).
/// A constrained midsize edge of a terminal triangle is split when that
/// triangle is bad or the terminal midpoint lies close to its midpoint; works
/// up to θ of about 30-34 degrees.
pub const LEPP_STRATEGY_IMPROVED: i32 = 0;
/// `LeppQualityParams::strategy`: Algorithm 3.5 (Lepp-Delaunay as first
/// published): a constrained midsize edge is split when bisecting the terminal
/// triangle would make an angle below 30 degrees.
pub const LEPP_STRATEGY_ORIGINAL: i32 = 1;
/// `LeppQualityParams::strategy`: the Rivara-Calderon variant, inserting the
/// centroid of the terminal pair (the midpoint for a constrained or boundary
/// terminal edge).
pub const LEPP_STRATEGY_CENTROID: i32 = 2;

/// What `lepp_mesh_refine_quality()` aims for and its limits. Always start
/// from `lepp_quality_params_default()`, which sets `size` and every field,
/// then change what you need. A `size` smaller than this layout is refused
/// with `LEPP_ERR_INVALID_ARGUMENT`; new fields will only ever be appended.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeppQualityParams {
    /// `sizeof(LeppQualityParams)` (set by `lepp_quality_params_default()`).
    pub size: usize,
    /// θ in degrees, `0 <= θ < 60`: triangles with a smaller angle are refined;
    /// 0 = no angle criterion. Default 20. Termination is proven up to about
    /// 30 degrees (Algorithm 5.1, input angles at least 33.56 degrees).
    pub min_angle_deg: f64,
    /// Global area bound; `<= 0`: none (default). Region bounds given to
    /// `lepp_mesh_from_pslg()` apply as well (the smaller one wins).
    pub max_area: f64,
    /// `LEPP_STRATEGY_IMPROVED` (default), `_ORIGINAL` or `_CENTROID`.
    pub strategy: i32,
    /// 1 (default): process targets with a constrained edge first
    /// (Algorithm 5.2); 0: in creation order.
    pub constrained_first: i32,
    /// Budget of new vertices; 0 (default) = 1,000,000 + 10 per vertex + 4 per
    /// unit of (area / area bound). Stopping on it is not an error: the call
    /// returns `LEPP_OK` with `stats->complete = 0`.
    pub max_new_vertices: u64,
    /// Floor on edge length for angle-driven refinement, as a fraction of the
    /// input's smallest feature (shortest edge, smallest distance from a vertex
    /// to a constrained edge of its triangle, side of the smallest area
    /// bound), `0 <= value < 1`; 0 = no floor. Default 0.125: it only stops the
    /// cascades at small input angles.
    pub min_edge_fraction: f64,
}

/// A refinement criterion of your own (`lepp_mesh_refine_quality_by()`): `xy`
/// holds the triangle's corners `x0, y0, x1, y1, x2, y2` (counter-clockwise),
/// `region` its triangle marker, `user` the pointer given with it. Return
/// non-zero to have the triangle refined. Called many times per call, on the
/// calling thread; the answer should depend only on the arguments (or the
/// result depends on the order of the calls). It must not call lepp on the
/// handle being refined, and must not unwind through lepp.
pub type LeppCriterionFn = Option<unsafe extern "C" fn(xy: *const f64, region: i32, user: *mut c_void) -> c_int>;

/// What one `lepp_mesh_refine_quality()` did. Set `size =
/// sizeof(LeppQualityStats)` before the call; the protocol is that of
/// `LeppRefineStats`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppQualityStats {
    /// In: `sizeof(LeppQualityStats)`. Out: bytes written.
    pub size: usize,
    /// Bad triangles at the start (after the initial flips).
    pub targets: usize,
    /// Targets (initial or created on the way) still present when their turn came.
    pub processed: usize,
    /// Points inserted at the midpoint of a Lepp's terminal edge.
    pub terminal_midpoints: usize,
    /// Points inserted at the midpoint of a constrained edge instead (a
    /// target's own constrained longest or midsize edge, or a terminal
    /// triangle's constrained midsize edge).
    pub constrained_midpoints: usize,
    /// Points inserted at the midpoint of an obtuse terminal target's midsize
    /// edge, to break the similarity cycle of Theorem 3.14.
    pub midsize_midpoints: usize,
    /// Centroids of terminal pairs inserted.
    pub centroids: usize,
    /// All points inserted (the sum of the four above).
    pub new_vertices: usize,
    /// Edge flips, the initial pass to a constrained Delaunay mesh included.
    pub flips: usize,
    /// Edges made constrained at the start because they are boundary edges,
    /// carry a non-zero marker or separate triangle markers (0 for a mesh from
    /// `lepp_mesh_from_pslg()`).
    pub newly_constrained_edges: usize,
    /// Smallest angle between two constrained edges of the input (degrees;
    /// 180 if none).
    pub min_input_angle_deg: f64,
    /// Input corners below max(θ, 33.56 degrees), where termination is not proven.
    pub small_input_angles: usize,
    /// Smallest angle of the result, degrees.
    pub min_angle_deg: f64,
    /// Largest angle of the result, degrees.
    pub max_angle_deg: f64,
    /// Triangles still failing a criterion at the end.
    pub bad_left: usize,
    /// Of those, triangles left alone because their small angle is (or is
    /// forced by) a small input angle.
    pub bad_at_input_corners: usize,
    /// Targets set aside because the edge to split was below the length floor.
    pub set_aside_at_floor: usize,
    /// Targets set aside because the point could not be inserted in floating
    /// point, or after too many steps.
    pub set_aside_other: usize,
    /// 1 if the vertex budget (or a size limit of the `LeppBudget`) stopped the run.
    pub budget_exhausted: i32,
    /// 1 if no triangle is left bad.
    pub complete: i32,
    /// Why the call ended: `LEPP_STOP_FINISHED` when it ran out of targets
    /// (whether or not triangles are left bad), or the `LEPP_STOP_*` limit
    /// that stopped it (added in 0.2.0; not written for an older `size`).
    pub stop: i32,
}

/// `stop` of the stats: the call ran to the end.
pub const LEPP_STOP_FINISHED: i32 = 0;
/// `stop`: a size limit (`LeppBudget::max_vertices`, `max_triangles`, or
/// `LeppQualityParams::max_new_vertices`) was reached.
pub const LEPP_STOP_SIZE_LIMIT: i32 = 1;
/// `stop`: `LeppBudget::max_seconds` passed.
pub const LEPP_STOP_TIME_LIMIT: i32 = 2;
/// `stop`: the progress callback returned non-zero.
pub const LEPP_STOP_CANCELLED: i32 = 3;
/// `stop`: one more vertex or triangle would pass 2147483647, the limit of
/// 32-bit indices (indices never wrap).
pub const LEPP_STOP_INDEX_LIMIT: i32 = 4;
/// `stop`: an edge is too short to be split in floating point.
pub const LEPP_STOP_PRECISION: i32 = 5;

/// What the progress callback of a `LeppBudget` is told.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppProgress {
    /// `sizeof(LeppProgress)` of the library (fields are only ever appended).
    pub size: usize,
    /// Targets at the start of the call (marked triangles, or bad triangles
    /// for `lepp_mesh_refine_quality_with_budget()`).
    pub targets: usize,
    /// Targets processed so far (quality refinement also processes the bad
    /// triangles it creates, so this can pass `targets` there).
    pub processed: usize,
    /// Vertices of the mesh now.
    pub num_vertices: usize,
    /// Triangles of the mesh now.
    pub num_triangles: usize,
    /// Wall time since the call started, seconds.
    pub seconds: f64,
}

/// Called by a refinement with a `LeppBudget` every `progress_interval`
/// insertions, on the calling thread. Return 0 to go on, non-zero to stop:
/// the call then returns `LEPP_OK` with a valid, partly refined mesh and
/// `stats->stop = LEPP_STOP_CANCELLED`. The mesh is being modified while the
/// callback runs: it must not call lepp on the same handle (other handles are
/// fine), and must not unwind (C++ exception, `longjmp`) through lepp.
pub type LeppProgressFn = Option<unsafe extern "C" fn(progress: *const LeppProgress, user: *mut c_void) -> c_int>;

/// Limits of one refinement call. Zero means "no limit" for every field (and
/// will for fields added later): write `LeppBudget b = {sizeof b};` (C), or
/// zero it and set `size`, then set what you need. A limit stops the call between two
/// insertions, so the mesh is always valid and conforming (for Lepp-Bisection
/// the marks not yet refined stay pending, for coarsening the marks not yet
/// used), and `stats->stop` says which limit it was. The arrays
/// never grow past what the size limits allow, so they bound memory too.
/// A `size` smaller than this layout is refused with
/// `LEPP_ERR_INVALID_ARGUMENT`; new fields will only ever be appended.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct LeppBudget {
    /// `sizeof(LeppBudget)`.
    pub size: usize,
    /// Largest number of vertices the mesh may reach; 0 = no limit.
    pub max_vertices: usize,
    /// Largest number of triangles the mesh may reach; 0 = no limit.
    pub max_triangles: usize,
    /// Wall-time limit of the call in seconds; 0 = none. Must not be negative or NaN.
    pub max_seconds: f64,
    /// Progress callback, or NULL.
    pub progress: LeppProgressFn,
    /// Passed to `progress` unchanged.
    pub user: *mut c_void,
    /// Insertions between two progress calls (and two readings of the
    /// clock); 0 = 1024.
    pub progress_interval: usize,
}

/// What one `lepp_mesh_coarsen()` did. Set `size = sizeof(LeppCoarsenStats)`
/// before the call; the protocol is that of `LeppRefineStats` (lepp writes at
/// most `size` bytes and sets `size` to what it wrote; a smaller `size` than
/// this first layout is refused with `LEPP_ERR_INVALID_ARGUMENT` and nothing
/// is coarsened; fields are only ever appended).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppCoarsenStats {
    /// In: `sizeof(LeppCoarsenStats)`. Out: bytes written.
    pub size: usize,
    /// Distinct triangles marked for coarsening at the start of the call.
    pub marked: usize,
    /// Refined vertices removed (each merged its four children into two
    /// triangles, or its two into one on the boundary).
    pub vertices_removed: usize,
    /// Triangles before the call.
    pub triangles_before: usize,
    /// Triangles after the call.
    pub triangles_after: usize,
    /// Levels undone: rounds of the fixpoint that removed a vertex (0 when
    /// none was removed, also when the budget stopped the call first).
    pub levels: usize,
    /// 1 if the call ran to the end; 0 if the time limit or the progress
    /// callback of the `LeppBudget` stopped it (`stop` says which). The mesh
    /// is conforming either way, and the marks not used stay pending.
    pub complete: i32,
    /// `LEPP_STOP_FINISHED`, `LEPP_STOP_TIME_LIMIT` or `LEPP_STOP_CANCELLED`.
    pub stop: i32,
}

/// What one part did in one step of a partitioned refinement
/// (`lepp_part_end()`, `lepp_parts_refine()`). Set `size =
/// sizeof(LeppPartStats)` before the call; the protocol is that of
/// `LeppRefineStats`. Since 0.4.0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppPartStats {
    /// In: `sizeof(LeppPartStats)`. Out: bytes written.
    pub size: usize,
    /// Rounds of the step (`lepp_part_refine_round()` calls).
    pub rounds: usize,
    /// Splits of shared edges reported to neighbours.
    pub splits_sent: usize,
    /// Splits accepted from neighbours that were new work (an edge both
    /// sides split on their own counts on neither).
    pub splits_received: usize,
    /// Triangles bisected: the new triangles of the step.
    pub bisections: usize,
    /// Vertices inserted.
    pub new_vertices: usize,
}

/// Called by `lepp_tetmesh_mark_by()` once per tetrahedron, in index order,
/// on the calling thread: `xyz` holds its corners `x0, y0, z0, ..., z3`
/// (positively oriented), `tetrahedron` its index in the handle's base,
/// `user` the pointer given. Return a positive value to mark it, 0 to leave
/// it, a negative value to abort (nothing is marked, `LEPP_ERR_CALLBACK`).
/// It may call read-only functions on the same handle, must not modify it,
/// and must not unwind through lepp. Since 0.4.0.
pub type LeppTetMarkFn =
    Option<unsafe extern "C" fn(xyz: *const f64, tetrahedron: lepp_index_t, user: *mut c_void) -> c_int>;

/// What `lepp_tetmesh_refine()` did. Set `size = sizeof(LeppTetRefineStats)`
/// before the call; lepp writes at most `size` bytes and sets `size` to the
/// bytes it wrote. New fields are only ever appended. Since 0.4.0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppTetRefineStats {
    /// In: `sizeof(LeppTetRefineStats)`. Out: bytes written.
    pub size: usize,
    /// Distinct marked tetrahedra at the start of the call.
    pub targets: usize,
    /// Targets still unbisected when their turn came (the others were
    /// bisected on an earlier target's path, and count as refined).
    pub processed: usize,
    /// Tetrahedra bisected; equals the number of new tetrahedra.
    pub bisections: usize,
    /// Vertices inserted (one per terminal edge).
    pub new_vertices: usize,
    /// The longest propagating path seen (tetrahedra on it, the target
    /// included).
    pub max_path_length: usize,
    /// 1 if every mark was processed; 0 if a limit of the budget, the index
    /// limit or an edge too short to split stopped it (`stop` says which).
    /// The mesh is conforming either way; the marks not reached stay
    /// pending.
    pub complete: i32,
    /// `LEPP_STOP_FINISHED` or the `LEPP_STOP_*` limit that stopped it.
    pub stop: i32,
    /// Smallest dihedral angle (degrees) of the mesh before and after the
    /// call (NaN for an empty mesh).
    pub min_dihedral_before: f64,
    pub min_dihedral_after: f64,
}

/// Quality of a tetrahedral mesh (`lepp_tetmesh_quality()`), with the
/// definitions of VTK's `vtkMeshQuality` for tetrahedra; each a
/// `LeppSummary` over the tetrahedra (min, max, mean). Set `size =
/// sizeof(LeppTetQuality)` before the call. Since 0.4.0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LeppTetQuality {
    /// In: `sizeof(LeppTetQuality)`. Out: bytes written.
    pub size: usize,
    pub num_tetrahedra: usize,
    /// Each tetrahedron's smallest and largest dihedral angle, degrees (the
    /// true angles; VTK's `TetMinAngle` differs at some edges).
    pub min_dihedral: LeppSummary,
    pub max_dihedral: LeppSummary,
    /// VTK's `TetRadiusRatio`, `TetAspectRatio`, `TetEdgeRatio`,
    /// `TetScaledJacobian` (1 for the regular tetrahedron).
    pub radius_ratio: LeppSummary,
    pub aspect_ratio: LeppSummary,
    pub edge_ratio: LeppSummary,
    pub scaled_jacobian: LeppSummary,
    /// Volumes, and their sum.
    pub volume: LeppSummary,
    pub total_volume: f64,
}
