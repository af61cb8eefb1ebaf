//! The C ABI: an opaque handle over [`Mesh`], status codes, caller-owned
//! buffers. `include/lepp.h` is generated from this file alone by cbindgen
//! (see `cbindgen.toml`); every doc comment here ends up in the header, so
//! they are written for C, C++ and Fortran programmers.
//!
//! Rules every export follows (after rustls-ffi):
//! * it runs inside [`ffi_boundary!`], so no panic unwinds into the caller: a
//!   panic becomes `LEPP_ERR_INTERNAL` and poisons the handle;
//! * pointer arguments are checked for NULL (and alignment) before use;
//! * outputs are written only on success; a failed call leaves the mesh as it
//!   was and records a message naming the offending index and value;
//! * nothing crosses the boundary that the caller must free, except the handle.
//!
//! This is the only module with `unsafe`; every `unsafe` block dereferences a
//! pointer the caller handed us under the contract stated in its doc comment.

#![allow(unsafe_code)]
// C names: `lepp_index_t`, `LEPP_OK`.
#![allow(non_camel_case_types)]
// The pointer contract of each function is in its (C-facing) doc comment.
#![allow(clippy::missing_safety_doc)]

use lepp_core::bisection::MeshStatistics;
use lepp_core::budget::{Budget, Progress, Stop};
use lepp_core::error::{MeshError, PslgError};
use lepp_core::lepp_delaunay::{QualityParams, QualityStats, Strategy};
use lepp_core::mesh::{Mesh, MAX_ENTITIES, NONE};
use lepp_core::pslg::Pslg;
use lepp_core::quality::Summary;
use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void};
use std::mem::MaybeUninit;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// Major version of this header; see `lepp_version()` for the library's.
pub const LEPP_VERSION_MAJOR: u32 = 0;
/// Minor version of this header.
pub const LEPP_VERSION_MINOR: u32 = 3;
/// Patch version of this header.
pub const LEPP_VERSION_PATCH: u32 = 0;
/// `LEPP_VERSION_MAJOR * 10000 + LEPP_VERSION_MINOR * 100 + LEPP_VERSION_PATCH`,
/// the value `lepp_version()` returns when header and library match.
pub const LEPP_VERSION: u32 = LEPP_VERSION_MAJOR * 10000 + LEPP_VERSION_MINOR * 100 + LEPP_VERSION_PATCH;

/// A vertex or triangle index, counted from the handle's index base (0 or 1).
/// -1 means "none" (a boundary edge's neighbour) in either base.
pub type lepp_index_t = i32;

/// What a call did. Values are part of the ABI and are never renumbered; new
/// codes are only ever appended. `lepp_status_str()` names each one.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeppStatus {
    /// Success.
    LEPP_OK = 0,
    /// A required pointer argument is NULL.
    LEPP_ERR_NULL_ARGUMENT = 1,
    /// An argument is outside its domain (NaN parameter, wrong count,
    /// misaligned pointer, `size` field not set).
    LEPP_ERR_INVALID_ARGUMENT = 2,
    /// The index base is neither 0 nor 1.
    LEPP_ERR_BAD_INDEX_BASE = 3,
    /// An output buffer's `capacity` is smaller than needed; nothing was written.
    LEPP_ERR_BUFFER_TOO_SMALL = 4,
    /// A vertex or triangle index does not exist (negative, or past the end).
    LEPP_ERR_INDEX_OUT_OF_RANGE = 5,
    /// A coordinate is NaN or infinite.
    LEPP_ERR_NON_FINITE = 6,
    /// A coordinate's magnitude exceeds 1e150, or all points lie within a
    /// span below 1e-140 (squared lengths would underflow), or a PSLG point has
    /// a nonzero coordinate more than 2^342 times smaller than the largest.
    LEPP_ERR_COORDINATE_RANGE = 7,
    /// A triangle uses the same vertex twice.
    LEPP_ERR_REPEATED_VERTEX = 8,
    /// A triangle has zero area (collinear corners, exact test).
    LEPP_ERR_DEGENERATE_TRIANGLE = 9,
    /// An edge is shared by more than two triangles.
    LEPP_ERR_NON_MANIFOLD = 10,
    /// Two triangles lie on the same side of their shared edge.
    LEPP_ERR_OVERLAP = 11,
    /// Two triangles have the same three vertices.
    LEPP_ERR_DUPLICATE = 12,
    /// The two sides of an edge were given different non-zero edge markers.
    LEPP_ERR_INCONSISTENT_MARKER = 13,
    /// A count exceeds 2147483647, the limit of 32-bit indices.
    LEPP_ERR_TOO_LARGE = 14,
    /// The mark callback returned a negative value; nothing was marked.
    LEPP_ERR_CALLBACK = 15,
    /// A bug in lepp: a panic was caught at the boundary, or `lepp_mesh_verify()`
    /// found a broken invariant. After a caught panic the handle is poisoned:
    /// every further call on it returns `LEPP_ERR_INTERNAL`, except
    /// `lepp_mesh_free()`, `lepp_mesh_last_error()` and the count functions.
    LEPP_ERR_INTERNAL = 16,
    /// Two PSLG points have the same coordinates (the message names both).
    LEPP_ERR_DUPLICATE_POINT = 17,
    /// A PSLG segment joins a point to itself.
    LEPP_ERR_ZERO_LENGTH_SEGMENT = 18,
    /// Two PSLG segments cross at a point interior to both.
    LEPP_ERR_SEGMENTS_CROSS = 19,
    /// Two PSLG segments are collinear and share more than a point (or repeat).
    LEPP_ERR_SEGMENTS_OVERLAP = 20,
    /// A PSLG point lies inside a segment it is not an endpoint of.
    LEPP_ERR_SEGMENT_THROUGH_POINT = 21,
    /// The segments enclose no area (removing the exterior removed everything).
    LEPP_ERR_UNBOUNDED_DOMAIN = 22,
    /// Nothing is left to mesh: the holes remove every triangle, or there are
    /// fewer than three points, or all points lie on one line.
    LEPP_ERR_EMPTY_DOMAIN = 23,
    /// A hole or region point lies outside the domain (outside the convex
    /// hull, in the exterior, or in a hole).
    LEPP_ERR_SEED_OUTSIDE_DOMAIN = 24,
    /// A hole or region point lies on a segment or a point, so the side it
    /// selects is ambiguous.
    LEPP_ERR_SEED_ON_BOUNDARY = 25,
    /// A file could not be created or written (`lepp_mesh_write()`); the
    /// message has the path and the system's reason. Since 0.3.0.
    LEPP_ERR_IO = 26,
}

/// An opaque triangle mesh with its index base, pending marks, parent records
/// and last error message. Create it with `lepp_mesh_from_triangles()` or
/// `lepp_mesh_clone()`, release it with `lepp_mesh_free()`.
pub struct LeppMesh {
    mesh: Mesh,
    base: i32,
    error: Mutex<String>,
    poisoned: AtomicBool,
}

impl LeppMesh {
    fn new(mesh: Mesh, base: i32) -> Box<LeppMesh> {
        Box::new(LeppMesh { mesh, base, error: Mutex::new(String::new()), poisoned: AtomicBool::new(false) })
    }

    fn set_error(&self, message: String) {
        *self.error.lock().unwrap_or_else(|e| e.into_inner()) = message;
    }

    /// A 0-based internal index as the caller numbers it.
    #[inline]
    fn user(&self, i: u32) -> lepp_index_t {
        if i == NONE {
            -1
        } else {
            i as i32 + self.base
        }
    }
}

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
    /// 1 if every mark was processed; 0 if the call stopped early (index limit
    /// reached, or an edge too short to split in floating point). The mesh is
    /// conforming either way and the unprocessed marks stay pending.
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
/// the marks not yet refined stay pending), and `stats->stop` says which limit it was. The arrays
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

// ---------------------------------------------------------------------------
// The boundary
// ---------------------------------------------------------------------------

/// A failed call: its status and what to tell the caller.
struct Fail {
    status: LeppStatus,
    message: String,
}

type Res<T> = Result<T, Fail>;

fn fail<T>(status: LeppStatus, message: impl Into<String>) -> Res<T> {
    Err(Fail { status, message: message.into() })
}

thread_local! {
    /// The last failure on this thread of a call that had no handle to keep it.
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Records `message` on the handle, or on the thread when there is none.
///
/// # Safety
/// `handle` is NULL or a live handle.
unsafe fn record(handle: *const LeppMesh, message: String) {
    match handle.as_ref() {
        Some(h) => h.set_error(message),
        None => LAST_ERROR.with(|e| *e.borrow_mut() = message),
    }
}

/// Turns a failure into its status, recording the message.
///
/// # Safety
/// `handle` is NULL or a live handle.
unsafe fn failed(name: &str, handle: *const LeppMesh, f: Fail) -> LeppStatus {
    record(handle, format!("{name}: {}", f.message));
    f.status
}

/// After a caught panic: poison the handle, record what happened.
///
/// # Safety
/// `handle` is NULL or a live handle.
unsafe fn panicked(name: &str, handle: *const LeppMesh, payload: Box<dyn std::any::Any + Send>) -> LeppStatus {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into());
    if let Some(h) = handle.as_ref() {
        h.poisoned.store(true, Ordering::SeqCst);
    }
    record(
        handle,
        format!("{name}: internal error (a bug in lepp, please report it): panic: {what}; the handle is poisoned"),
    );
    LeppStatus::LEPP_ERR_INTERNAL
}

/// Runs the body of an exported function so that no panic leaves it.
///
/// * `ffi_boundary!(status "name", handle, { body })`: the body returns
///   `Res<()>`; a failure is recorded on `handle` (a `*const LeppMesh`, may be
///   NULL: then on the thread) and its status returned; a panic poisons the
///   handle and returns `LEPP_ERR_INTERNAL`.
/// * `ffi_boundary!(value default, { body })`: for functions that return a
///   plain value; a panic returns `default`.
macro_rules! ffi_boundary {
    (status $name:literal, $handle:expr, $body:block) => {{
        let handle: *const LeppMesh = $handle;
        match catch_unwind(AssertUnwindSafe(|| -> Res<()> { $body })) {
            Ok(Ok(())) => LeppStatus::LEPP_OK,
            Ok(Err(f)) => failed($name, handle, f),
            Err(payload) => panicked($name, handle, payload),
        }
    }};
    (value $default:expr, $body:block) => {{
        match catch_unwind(AssertUnwindSafe(|| $body)) {
            Ok(v) => v,
            Err(_) => $default,
        }
    }};
}

/// The handle behind `p` for reading.
///
/// # Safety
/// `p` is NULL or a live handle not being modified by another thread.
unsafe fn handle<'a>(p: *const LeppMesh) -> Res<&'a LeppMesh> {
    let Some(h) = p.as_ref() else {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "mesh is NULL");
    };
    if h.poisoned.load(Ordering::SeqCst) {
        return fail(LeppStatus::LEPP_ERR_INTERNAL, "the handle is poisoned by an earlier internal error; free it");
    }
    Ok(h)
}

/// The handle behind `p` for writing.
///
/// # Safety
/// `p` is NULL or a live handle used by no other thread.
unsafe fn handle_mut<'a>(p: *mut LeppMesh) -> Res<&'a mut LeppMesh> {
    handle(p)?;
    Ok(&mut *p)
}

/// `len` elements the caller passed in (NULL is fine when `len` is 0).
///
/// # Safety
/// A non-NULL `p` points to `len` readable elements.
unsafe fn input<'a, T>(p: *const T, len: usize, arg: &str) -> Res<&'a [T]> {
    if len == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, format!("{arg} is NULL but {len} entries were announced"));
    }
    if !p.is_aligned() {
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("{arg} is not aligned for its element type"));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>() {
        return fail(LeppStatus::LEPP_ERR_TOO_LARGE, format!("{arg}: {len} entries cannot be addressed"));
    }
    Ok(std::slice::from_raw_parts(p, len))
}

/// `count` entities of `per` elements each, checked against an input count
/// given in entities; returns the flat slice.
///
/// # Safety
/// As [`input`], for `count * per` elements.
unsafe fn input_entities<'a, T>(p: *const T, count: usize, per: usize, arg: &str, what: &str) -> Res<&'a [T]> {
    if count > MAX_ENTITIES {
        return fail(
            LeppStatus::LEPP_ERR_TOO_LARGE,
            format!("{count} {what} exceed the limit of 2147483647 (32-bit signed indices)"),
        );
    }
    input(p, count * per, arg)
}

/// The output buffer for `count` entities of `per` elements each, given
/// `capacity` entities: NULL is fine when there is nothing to write.
///
/// # Safety
/// A non-NULL `p` points to `capacity * per` writable elements.
unsafe fn output<'a, T>(
    p: *mut T,
    capacity: usize,
    count: usize,
    per: usize,
    arg: &str,
    what: &str,
) -> Res<&'a mut [MaybeUninit<T>]> {
    if count == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, format!("{arg} is NULL"));
    }
    if capacity < count {
        return fail(
            LeppStatus::LEPP_ERR_BUFFER_TOO_SMALL,
            format!(
                "capacity {capacity} is less than the {count} {what} of the mesh ({arg} needs {} entries)",
                count * per
            ),
        );
    }
    if !p.is_aligned() {
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("{arg} is not aligned for its element type"));
    }
    Ok(std::slice::from_raw_parts_mut(p.cast::<MaybeUninit<T>>(), count * per))
}

/// A struct whose first field is `size_t size` and which only ever grows by
/// appending fields. A caller compiled against an older header passes the
/// older, smaller size: lepp reads and writes only that many bytes.
trait Versioned: Copy {
    /// Sizes of the earlier published layouts, also accepted.
    const OLDER_SIZES: &'static [usize] = &[];
}

impl Versioned for LeppRefineStats {
    // 0.1.0: up to `after`.
    const OLDER_SIZES: &'static [usize] = &[std::mem::offset_of!(LeppRefineStats, stop)];
}
impl Versioned for LeppQualityStats {
    // 0.1.0: up to `complete`.
    const OLDER_SIZES: &'static [usize] = &[std::mem::offset_of!(LeppQualityStats, stop)];
}
impl Versioned for LeppQuality {}
// Never grows: `lepp_quality_params_default()` writes it whole, and cannot know
// the size an older caller allocated. New parameters get new arguments.
impl Versioned for LeppQualityParams {}
impl Versioned for LeppBudget {}

/// Checks the `size` field of a caller's versioned struct (before anything
/// is done: see [`LeppRefineStats`]); returns how many bytes of it lepp may
/// read or write.
///
/// # Safety
/// `p` points to a struct whose first field is `size_t size`, at least `size`
/// bytes long.
unsafe fn check_versioned<T: Versioned>(p: *const T, arg: &str, type_name: &str) -> Res<usize> {
    if !p.is_aligned() {
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("{arg} is not aligned"));
    }
    let size = p.cast::<usize>().read();
    if size < std::mem::size_of::<T>() && !T::OLDER_SIZES.contains(&size) {
        return fail(
            LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
            format!("{arg}->size is {size}; set it to sizeof({type_name}) = {}", std::mem::size_of::<T>()),
        );
    }
    Ok(size.min(std::mem::size_of::<T>()))
}

/// Writes the first `size` bytes of `value` (its `size` field set to `size`).
///
/// # Safety
/// `size` came from [`check_versioned`] on `p`.
unsafe fn write_versioned<T: Versioned>(p: *mut T, value: T, size: usize) {
    // Bytes, not a typed copy: a caller's older layout is a prefix of `T`.
    std::ptr::copy_nonoverlapping((&value as *const T).cast::<u8>(), p.cast::<u8>(), size);
    p.cast::<usize>().write(size);
}

/// The caller's struct over `defaults`: the fields its `size` covers.
///
/// # Safety
/// `size` came from [`check_versioned`] on `p`.
unsafe fn read_versioned<T: Versioned>(p: *const T, defaults: T, size: usize) -> T {
    let mut value = defaults;
    std::ptr::copy_nonoverlapping(p.cast::<u8>(), (&mut value as *mut T).cast::<u8>(), size);
    value
}

// ---------------------------------------------------------------------------
// Errors of the core, as the caller numbers things
// ---------------------------------------------------------------------------

fn status_of(e: &MeshError) -> LeppStatus {
    use LeppStatus::*;
    use MeshError::*;
    match e {
        NonFiniteCoordinate { .. } => LEPP_ERR_NON_FINITE,
        CoordinateOutOfRange { .. } | CoordinateTooSmall { .. } | ExtentTooSmall { .. } => LEPP_ERR_COORDINATE_RANGE,
        VertexIndexOutOfRange { .. } | TriangleIndexOutOfRange { .. } => LEPP_ERR_INDEX_OUT_OF_RANGE,
        RepeatedVertex { .. } => LEPP_ERR_REPEATED_VERTEX,
        ZeroArea { .. } => LEPP_ERR_DEGENERATE_TRIANGLE,
        NonManifoldEdge { .. } => LEPP_ERR_NON_MANIFOLD,
        OverlappingTriangles { .. } => LEPP_ERR_OVERLAP,
        DuplicateTriangle { .. } => LEPP_ERR_DUPLICATE,
        InconsistentEdgeMarker { .. } => LEPP_ERR_INCONSISTENT_MARKER,
        TooLarge { .. } => LEPP_ERR_TOO_LARGE,
        BadIndexBase { .. } => LEPP_ERR_BAD_INDEX_BASE,
        WrongLength { .. } | BadParameter { .. } => LEPP_ERR_INVALID_ARGUMENT,
    }
}

/// The error with its positions (triangles, vertices, corners, edges, array
/// entries) counted from `base`, as the caller counts them. Raw indices the
/// caller gave are already in the caller's numbering and stay as they are.
fn in_base(e: &MeshError, base: i32) -> MeshError {
    use MeshError::*;
    let (b, bv) = (base as usize, base as u32);
    match e.clone() {
        NonFiniteCoordinate { vertex, axis, value } => NonFiniteCoordinate { vertex: vertex + b, axis, value },
        CoordinateOutOfRange { vertex, axis, value } => CoordinateOutOfRange { vertex: vertex + b, axis, value },
        CoordinateTooSmall { vertex, axis, value, largest } => {
            CoordinateTooSmall { vertex: vertex + b, axis, value, largest }
        }
        VertexIndexOutOfRange { triangle, corner, index, num_vertices } => {
            VertexIndexOutOfRange { triangle: triangle + b, corner: corner + b, index, num_vertices }
        }
        RepeatedVertex { triangle, vertex } => RepeatedVertex { triangle: triangle + b, vertex: vertex + bv },
        ZeroArea { triangle } => ZeroArea { triangle: triangle + b },
        NonManifoldEdge { edge, triangles } => {
            NonManifoldEdge { edge: edge.map(|v| v + bv), triangles: triangles.map(|t| t + b) }
        }
        OverlappingTriangles { edge, triangles } => {
            OverlappingTriangles { edge: edge.map(|v| v + bv), triangles: triangles.map(|t| t + b) }
        }
        DuplicateTriangle { triangles } => DuplicateTriangle { triangles: triangles.map(|t| t + b) },
        TriangleIndexOutOfRange { position, index, num_triangles } => {
            TriangleIndexOutOfRange { position: position + b, index, num_triangles }
        }
        InconsistentEdgeMarker { triangle, edge, marker, other_triangle, other_marker } => InconsistentEdgeMarker {
            triangle: triangle + b,
            edge: edge + b,
            marker,
            other_triangle: other_triangle + b,
            other_marker,
        },
        other @ (WrongLength { .. }
        | TooLarge { .. }
        | BadIndexBase { .. }
        | BadParameter { .. }
        | ExtentTooSmall { .. }) => other,
    }
}

fn mesh_error(e: MeshError, base: i32) -> Fail {
    let message = in_base(&e, base).to_string();
    Fail { status: status_of(&e), message }
}

fn pslg_status(e: &PslgError) -> LeppStatus {
    use LeppStatus::*;
    use PslgError::*;
    match e {
        Mesh(m) => status_of(m),
        DuplicatePoint { .. } => LEPP_ERR_DUPLICATE_POINT,
        SegmentIndexOutOfRange { .. } => LEPP_ERR_INDEX_OUT_OF_RANGE,
        ZeroLengthSegment { .. } => LEPP_ERR_ZERO_LENGTH_SEGMENT,
        CrossingSegments { .. } => LEPP_ERR_SEGMENTS_CROSS,
        OverlappingSegments { .. } => LEPP_ERR_SEGMENTS_OVERLAP,
        SegmentThroughPoint { .. } => LEPP_ERR_SEGMENT_THROUGH_POINT,
        NonFiniteSeed { .. } => LEPP_ERR_NON_FINITE,
        SeedOutOfRange { .. } => LEPP_ERR_COORDINATE_RANGE,
        BadRegionArea { .. } => LEPP_ERR_INVALID_ARGUMENT,
        DegenerateInput { .. } | EmptyDomain => LEPP_ERR_EMPTY_DOMAIN,
        UnboundedDomain => LEPP_ERR_UNBOUNDED_DOMAIN,
        SeedOutsideDomain { .. } => LEPP_ERR_SEED_OUTSIDE_DOMAIN,
        SeedOnBoundary { .. } => LEPP_ERR_SEED_ON_BOUNDARY,
        // Validated input that spade refuses would be a bug in lepp.
        Triangulation { .. } => LEPP_ERR_INTERNAL,
    }
}

/// The PSLG error with its positions (points, segments, segment ends, hole
/// and region entries) counted from `base`; raw indices stay as given.
fn pslg_in_base(e: &PslgError, base: i32) -> PslgError {
    use PslgError::*;
    let b = base as usize;
    match e.clone() {
        Mesh(m) => Mesh(in_base(&m, base)),
        DuplicatePoint { first, second } => DuplicatePoint { first: first + b, second: second + b },
        SegmentIndexOutOfRange { segment, end, index, num_points } => {
            SegmentIndexOutOfRange { segment: segment + b, end: end + b, index, num_points }
        }
        ZeroLengthSegment { segment, point } => ZeroLengthSegment { segment: segment + b, point: point + b },
        CrossingSegments { segments } => CrossingSegments { segments: segments.map(|s| s + b) },
        OverlappingSegments { segments } => OverlappingSegments { segments: segments.map(|s| s + b) },
        SegmentThroughPoint { segment, point } => SegmentThroughPoint { segment: segment + b, point: point + b },
        NonFiniteSeed { what, index, axis, value } => NonFiniteSeed { what, index: index + b, axis, value },
        SeedOutOfRange { what, index, axis, value } => SeedOutOfRange { what, index: index + b, axis, value },
        BadRegionArea { region } => BadRegionArea { region: region + b },
        SeedOutsideDomain { what, index } => SeedOutsideDomain { what, index: index + b },
        SeedOnBoundary { what, index } => SeedOnBoundary { what, index: index + b },
        other @ (DegenerateInput { .. } | UnboundedDomain | EmptyDomain | Triangulation { .. }) => other,
    }
}

fn pslg_error(e: PslgError, base: i32) -> Fail {
    let message = pslg_in_base(&e, base).to_string();
    Fail { status: pslg_status(&e), message }
}

fn bad_parameter(name: &'static str, value: f64, expected: &'static str) -> Fail {
    mesh_error(MeshError::BadParameter { name, value, expected }, 0)
}

/// Fills `dst` with `K` values per triangle, triangle by triangle.
fn per_triangle<T, const K: usize>(dst: &mut [MaybeUninit<T>], mut values: impl FnMut(u32) -> [T; K]) {
    for (t, d) in dst.chunks_exact_mut(K).enumerate() {
        for (d, v) in d.iter_mut().zip(values(t as u32)) {
            d.write(v);
        }
    }
}

fn summary(s: &Summary) -> LeppSummary {
    LeppSummary { min: s.min, max: s.max, mean: s.mean }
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

// ---------------------------------------------------------------------------
// Library
// ---------------------------------------------------------------------------

/// The library's version, `MAJOR * 10000 + MINOR * 100 + PATCH`. Compare it
/// with `LEPP_VERSION` to detect a header that does not match the library.
#[no_mangle]
pub extern "C" fn lepp_version() -> u32 {
    ffi_boundary!(value 0, { LEPP_VERSION })
}

/// A static, NUL-terminated description of a status (never NULL; unknown
/// values, e.g. from a newer library, give "unknown status"). The parameter is
/// an `int` so that any value is safe to pass; a `LeppStatus` converts to it.
#[no_mangle]
pub extern "C" fn lepp_status_str(status: c_int) -> *const c_char {
    ffi_boundary!(value c"internal error".as_ptr(), {
        let s: &'static std::ffi::CStr = match status {
            0 => c"success",
            1 => c"a required pointer argument is NULL",
            2 => c"invalid argument",
            3 => c"the index base must be 0 or 1",
            4 => c"output buffer too small",
            5 => c"index out of range",
            6 => c"coordinate is NaN or infinite",
            7 => c"coordinate magnitude exceeds 1e150",
            8 => c"a triangle uses the same vertex twice",
            9 => c"a triangle has zero area",
            10 => c"an edge is shared by more than two triangles",
            11 => c"two triangles overlap across a shared edge",
            12 => c"two triangles have the same three vertices",
            13 => c"the two sides of an edge carry different markers",
            14 => c"count exceeds the 32-bit index limit",
            15 => c"the mark callback aborted the call",
            16 => c"internal error (a bug in lepp)",
            17 => c"two PSLG points have the same coordinates",
            18 => c"a PSLG segment has zero length",
            19 => c"two PSLG segments cross",
            20 => c"two PSLG segments overlap",
            21 => c"a PSLG segment passes through a point",
            22 => c"the PSLG segments enclose no area",
            23 => c"the PSLG domain is empty",
            24 => c"a hole or region point lies outside the domain",
            25 => c"a hole or region point lies on a segment or a point",
            26 => c"a file could not be created or written",
            _ => c"unknown status",
        };
        s.as_ptr()
    })
}

// ---------------------------------------------------------------------------
// Creation and destruction
// ---------------------------------------------------------------------------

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
/// (`LEPP_ERR_OVERLAP`) or duplicate (`LEPP_ERR_DUPLICATE`) triangles.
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
        let base = if index_base == 1 { 1 } else { 0 };
        let mesh = Mesh::from_flat(xy, tri, index_base).map_err(|e| mesh_error(e, base))?;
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

// ---------------------------------------------------------------------------
// Marking
// ---------------------------------------------------------------------------

/// Marks the `n` listed triangles (indices in the handle's base) for the next
/// `lepp_mesh_refine()`. Marks accumulate over calls and duplicates are fine.
/// If any index is invalid, nothing is marked (`LEPP_ERR_INDEX_OUT_OF_RANGE`,
/// the message names the entry and the index).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark(mesh: *mut LeppMesh, triangles: *const lepp_index_t, n: usize) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark", mesh, {
        let h = handle_mut(mesh)?;
        let t = input(triangles, n, "triangles")?;
        h.mesh.mark_with_base(t, h.base).map_err(|e| mesh_error(e, h.base))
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
        // Ask with a shared borrow, so the callback may read the same handle.
        let chosen = {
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
            chosen
        };
        let h = handle_mut(mesh)?;
        h.mesh.mark(&chosen).map_err(|e| mesh_error(e, 0))
    })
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
        if max_area.is_nan() {
            return Err(bad_parameter("max_area", max_area, "a number"));
        }
        h.mesh.mark_area_above(max_area);
        Ok(())
    })
}

/// Marks the triangles whose smallest angle is below `degrees`
/// (`LEPP_ERR_INVALID_ARGUMENT` if it is NaN).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_min_angle_below(mesh: *mut LeppMesh, degrees: f64) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_min_angle_below", mesh, {
        let h = handle_mut(mesh)?;
        if degrees.is_nan() {
            return Err(bad_parameter("degrees", degrees, "a number"));
        }
        h.mesh.mark_min_angle_below(degrees);
        Ok(())
    })
}

/// Marks the triangles within distance `radius` of the point (`x`, `y`);
/// touching counts, so `radius = 0` marks the triangles containing the point.
/// `x` and `y` must be finite and `radius` at least 0 (`LEPP_ERR_INVALID_ARGUMENT`).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_mark_near(mesh: *mut LeppMesh, x: f64, y: f64, radius: f64) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_mark_near", mesh, {
        let h = handle_mut(mesh)?;
        if !x.is_finite() {
            return Err(bad_parameter("x", x, "a finite number"));
        }
        if !y.is_finite() {
            return Err(bad_parameter("y", y, "a finite number"));
        }
        if radius.is_nan() || radius < 0.0 {
            return Err(bad_parameter("radius", radius, "a number >= 0"));
        }
        h.mesh.mark_near([x, y], radius);
        Ok(())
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
    ffi_boundary!(value 0, { mesh.as_ref().map_or(0, |h| h.mesh.num_marked()) })
}

// ---------------------------------------------------------------------------
// Refinement
// ---------------------------------------------------------------------------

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
    let h = handle_mut(mesh)?;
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
        complete: i32::from(s.complete),
        before: statistics(&before),
        after: statistics(&h.mesh.statistics()),
        stop: stop_code(s.stop),
    };
    write_versioned(stats, value, size);
    Ok(())
}

fn stop_code(stop: Stop) -> i32 {
    match stop {
        Stop::Finished => LEPP_STOP_FINISHED,
        Stop::SizeLimit => LEPP_STOP_SIZE_LIMIT,
        Stop::TimeLimit => LEPP_STOP_TIME_LIMIT,
        Stop::Cancelled => LEPP_STOP_CANCELLED,
        Stop::IndexLimit => LEPP_STOP_INDEX_LIMIT,
        Stop::Precision => LEPP_STOP_PRECISION,
    }
}

impl Default for LeppBudget {
    fn default() -> Self {
        LeppBudget {
            size: std::mem::size_of::<LeppBudget>(),
            max_vertices: 0,
            max_triangles: 0,
            max_seconds: 0.0,
            progress: None,
            user: std::ptr::null_mut(),
            progress_interval: 0,
        }
    }
}

/// A caller's budget, checked, ready to become the core's [`Budget`].
struct CallerBudget {
    limits: LeppBudget,
    time_limit: Option<std::time::Duration>,
}

/// # Safety
/// `budget` is NULL or points to a `LeppBudget` of at least its `size` bytes.
unsafe fn caller_budget(budget: *const LeppBudget) -> Res<CallerBudget> {
    if budget.is_null() {
        return Ok(CallerBudget { limits: LeppBudget::default(), time_limit: None });
    }
    let size = check_versioned(budget, "budget", "LeppBudget")?;
    let limits = read_versioned(budget, LeppBudget::default(), size);
    let s = limits.max_seconds;
    if s.is_nan() || s < 0.0 {
        return fail(
            LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
            format!("budget->max_seconds = {s}: expected 0 (no limit) or a positive number of seconds"),
        );
    }
    let time_limit = (s > 0.0).then(|| std::time::Duration::try_from_secs_f64(s).unwrap_or(std::time::Duration::MAX));
    Ok(CallerBudget { limits, time_limit })
}

impl CallerBudget {
    /// Runs `f` with the core budget, the C callback behind its progress closure.
    fn run<R>(&self, f: impl FnOnce(&mut Budget) -> R) -> R {
        let l = &self.limits;
        let limit = |n: usize| (n > 0).then_some(n);
        let mut ask = |p: &Progress| -> bool {
            let report = LeppProgress {
                size: std::mem::size_of::<LeppProgress>(),
                targets: p.targets,
                processed: p.processed,
                num_vertices: p.vertices,
                num_triangles: p.triangles,
                seconds: p.elapsed.as_secs_f64(),
            };
            // SAFETY: the caller's callback, under the contract of `LeppProgressFn`.
            match l.progress {
                Some(callback) => unsafe { callback(&report, l.user) == 0 },
                None => true,
            }
        };
        let mut budget = Budget {
            max_vertices: limit(l.max_vertices),
            max_triangles: limit(l.max_triangles),
            time_limit: self.time_limit,
            progress: if l.progress.is_some() { Some(&mut ask) } else { None },
            progress_interval: l.progress_interval,
        };
        f(&mut budget)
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

// ---------------------------------------------------------------------------
// Lepp-Delaunay: quality meshes of planar straight-line graphs
// ---------------------------------------------------------------------------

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
    ffi_boundary!(status "lepp_mesh_from_pslg", std::ptr::null(), {
        let pslg = [(xy, num_points), (holes, num_holes), (regions, num_regions)];
        from_pslg(pslg, (segments, num_segments, segment_markers), index_base, 0, out)
    })
}

/// Triangle's `-c`: mesh the convex hull of the points, the segments inside
/// it as constraints (see `lepp_mesh_from_pslg_with_flags()`).
pub const LEPP_PSLG_CONVEX_HULL: u32 = 1;

/// `lepp_mesh_from_pslg()` with `flags`, a bitwise OR of `LEPP_PSLG_*`:
/// * `LEPP_PSLG_CONVEX_HULL`: the domain is the convex hull of the points,
///   whether or not segments enclose it (Triangle's `-c`). Segments become
///   constrained edges inside it, hull edges constrained boundary edges
///   (marker 0 unless a segment lies on them); holes still remove what the
///   segments around them enclose.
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
    ffi_boundary!(status "lepp_mesh_from_pslg_with_flags", std::ptr::null(), {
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
    if flags & !LEPP_PSLG_CONVEX_HULL != 0 {
        return fail(
            LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
            format!(
                "flags = {flags:#x}: unknown bits {:#x} (known: LEPP_PSLG_CONVEX_HULL = 1)",
                flags & !LEPP_PSLG_CONVEX_HULL
            ),
        );
    }
    let xy = input_entities(xy, num_points, 2, "xy", "points")?;
    let seg = input_entities(segments, num_segments, 2, "segments", "segments")?;
    let markers =
        if segment_markers.is_null() { None } else { Some(input(segment_markers, num_segments, "segment_markers")?) };
    let holes = input_entities(holes, num_holes, 2, "holes", "holes")?;
    let regions = input_entities(regions, num_regions, 4, "regions", "regions")?;
    let base = if index_base == 1 { 1 } else { 0 };
    let mut pslg = Pslg::from_flat(xy, seg, markers, holes, regions, index_base).map_err(|e| pslg_error(e, base))?;
    pslg.convex_hull = flags & LEPP_PSLG_CONVEX_HULL != 0;
    let mesh = Mesh::from_pslg(&pslg).map_err(|e| pslg_error(e, base))?;
    out.write(Box::into_raw(LeppMesh::new(mesh, index_base)));
    Ok(())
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
    let h = handle_mut(mesh)?;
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
    let criterion: Option<lepp_core::lepp_delaunay::Criterion> = refine_if.map(|_| &ask as _);
    // Fails only on bad parameters, before touching the mesh.
    let s = budget.run(|b| h.mesh.refine_quality_by(&p, b, criterion)).map_err(|e| mesh_error(e, h.base))?;
    if !stats.is_null() {
        write_versioned(stats, quality_stats(&s), size);
    }
    Ok(())
}

fn quality_params(p: &QualityParams) -> LeppQualityParams {
    LeppQualityParams {
        size: std::mem::size_of::<LeppQualityParams>(),
        min_angle_deg: p.min_angle_deg,
        max_area: p.max_area,
        strategy: match p.strategy {
            Strategy::Improved => LEPP_STRATEGY_IMPROVED,
            Strategy::Original => LEPP_STRATEGY_ORIGINAL,
            Strategy::Centroid => LEPP_STRATEGY_CENTROID,
        },
        constrained_first: i32::from(p.constrained_first),
        max_new_vertices: p.max_new_vertices,
        min_edge_fraction: p.min_edge_fraction,
    }
}

/// The caller's parameters for the core; the integer fields are checked here,
/// the real ones by the core (before it changes anything).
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
    Ok(QualityParams {
        min_angle_deg: p.min_angle_deg,
        max_area: p.max_area,
        strategy,
        constrained_first: p.constrained_first == 1,
        max_new_vertices: p.max_new_vertices,
        min_edge_fraction: p.min_edge_fraction,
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
        budget_exhausted: i32::from(s.budget_exhausted),
        complete: i32::from(s.complete),
        stop: stop_code(s.stop),
    }
}

// ---------------------------------------------------------------------------
// Quality, checks, errors
// ---------------------------------------------------------------------------

/// Measures the mesh into `*out`; set `out->size = sizeof(LeppQuality)` first.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_quality(mesh: *const LeppMesh, out: *mut LeppQuality) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_quality", mesh, {
        let h = handle(mesh)?;
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let size = check_versioned(out, "out", "LeppQuality")?;
        let s = h.mesh.statistics();
        let q = &s.quality;
        let n = q.num_triangles;
        write_versioned(
            out,
            LeppQuality {
                size: std::mem::size_of::<LeppQuality>(),
                num_triangles: n,
                num_vertices: h.mesh.num_vertices(),
                min_angle: summary(&q.min_angle),
                max_angle: summary(&q.max_angle),
                aspect_ratio: summary(&q.aspect_ratio),
                radius_ratio: summary(&q.radius_ratio),
                edge_ratio: summary(&q.edge_ratio),
                shape: summary(&q.shape),
                scaled_jacobian: summary(&q.scaled_jacobian),
                area: summary(&q.area),
                total_area: q.total_area,
                terminal_ratio: if n == 0 { 0.0 } else { s.terminal_ratio },
                quasi_equilateral_ratio: if n == 0 { 0.0 } else { s.quasi_equilateral_ratio },
                num_quasi_equilateral: q.quasi_equilateral,
                regions: q.regions,
            },
            size,
        );
        Ok(())
    })
}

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

/// Checks every invariant of the mesh (indices, counter-clockwise orientation,
/// neighbour symmetry, at most two triangles per edge, markers equal on both
/// sides of an edge, parent records). `LEPP_OK`, or `LEPP_ERR_INTERNAL` with
/// the broken invariant in the message: that would be a bug in lepp. O(n).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_verify(mesh: *const LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_verify", mesh, {
        let h = handle(mesh)?;
        h.mesh.verify().map_err(|e| Fail { status: LeppStatus::LEPP_ERR_INTERNAL, message: e.to_string() })
    })
}

/// The message of the last failed call on `mesh` (with `mesh` NULL: of the last
/// failed call on this thread that had no handle to keep it, such as
/// `lepp_mesh_from_triangles()` or any call given a NULL mesh). Returns its
/// length in bytes (0 if no call has failed) and, when `capacity > 0`, copies a
/// NUL-terminated prefix of at most `capacity - 1` bytes into `buf`. Successful
/// calls leave the message alone (like `errno`): read it right after a failure.
/// The message names the function, the offending index (in the handle's base)
/// and value, e.g. "lepp_mesh_mark: entry 2: triangle index 9 out of range
/// (mesh has 4 triangles)".
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_last_error(mesh: *const LeppMesh, buf: *mut c_char, capacity: usize) -> usize {
    ffi_boundary!(value 0, {
        let copy = |msg: &str| {
            if capacity > 0 && !buf.is_null() {
                let mut n = msg.len().min(capacity - 1);
                while !msg.is_char_boundary(n) {
                    n -= 1;
                }
                std::ptr::copy_nonoverlapping(msg.as_ptr().cast::<c_char>(), buf, n);
                buf.add(n).write(0);
            }
            msg.len()
        };
        match mesh.as_ref() {
            Some(h) => copy(&h.error.lock().unwrap_or_else(|e| e.into_inner())),
            None => LAST_ERROR.with(|e| copy(&e.borrow())),
        }
    })
}

/// TEST ONLY: panics inside the boundary, so that a test can prove that no
/// panic crosses it. Always returns `LEPP_ERR_INTERNAL` and poisons `mesh`
/// (which may be NULL); the process stays alive. Never call it otherwise.
#[no_mangle]
pub unsafe extern "C" fn lepp_debug_panic(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_debug_panic", mesh, {
        if !mesh.is_null() {
            handle_mut(mesh)?;
        }
        panic!("deliberate panic requested by lepp_debug_panic");
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(base: i32) -> *mut LeppMesh {
        let xy = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let b = base;
        let tri = [b, 1 + b, 2 + b, b, 2 + b, 3 + b];
        let mut out = std::ptr::null_mut();
        let s = unsafe { lepp_mesh_from_triangles(xy.as_ptr(), 4, tri.as_ptr(), 2, base, &mut out) };
        assert_eq!(s, LeppStatus::LEPP_OK);
        out
    }

    fn message(mesh: *const LeppMesh) -> String {
        let mut buf = [0 as c_char; 256];
        let n = unsafe { lepp_mesh_last_error(mesh, buf.as_mut_ptr(), buf.len()) };
        let s = unsafe { std::ffi::CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap().to_string();
        assert_eq!(n, s.len());
        s
    }

    #[test]
    fn version_matches_cargo() {
        let v = |s: &str| s.parse::<u32>().unwrap();
        assert_eq!(LEPP_VERSION_MAJOR, v(env!("CARGO_PKG_VERSION_MAJOR")));
        assert_eq!(LEPP_VERSION_MINOR, v(env!("CARGO_PKG_VERSION_MINOR")));
        assert_eq!(LEPP_VERSION_PATCH, v(env!("CARGO_PKG_VERSION_PATCH")));
    }

    #[test]
    fn status_strings_cover_every_code() {
        for s in 0..=26 {
            let text = unsafe { std::ffi::CStr::from_ptr(lepp_status_str(s)) };
            assert_ne!(text.to_str().unwrap(), "unknown status", "{s}");
        }
        assert_eq!(unsafe { std::ffi::CStr::from_ptr(lepp_status_str(27)) }.to_str().unwrap(), "unknown status");
    }

    #[test]
    fn one_based_messages_use_one_based_positions() {
        let m = square(1);
        let t = [1, 2, 5];
        assert_eq!(unsafe { lepp_mesh_mark(m, t.as_ptr(), 3) }, LeppStatus::LEPP_ERR_INDEX_OUT_OF_RANGE);
        assert_eq!(message(m), "lepp_mesh_mark: entry 3: triangle index 5 out of range (mesh has 2 triangles)");
        assert_eq!(unsafe { lepp_mesh_num_marked(m) }, 0);
        unsafe { lepp_mesh_free(m) };

        let xy = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        let mut out = std::ptr::null_mut();
        let s = unsafe { lepp_mesh_from_triangles(xy.as_ptr(), 3, [1, 2, 2].as_ptr(), 1, 1, &mut out) };
        assert_eq!(s, LeppStatus::LEPP_ERR_REPEATED_VERTEX);
        assert!(out.is_null());
        assert_eq!(message(std::ptr::null()), "lepp_mesh_from_triangles: triangle 1 uses vertex 2 twice");
    }

    #[test]
    fn panic_is_caught_and_poisons() {
        let m = square(0);
        assert_eq!(unsafe { lepp_debug_panic(m) }, LeppStatus::LEPP_ERR_INTERNAL);
        assert!(message(m).contains("deliberate panic"), "{}", message(m));
        assert_eq!(unsafe { lepp_mesh_mark_all(m) }, LeppStatus::LEPP_ERR_INTERNAL);
        assert!(message(m).contains("poisoned"));
        unsafe { lepp_mesh_free(m) };
    }
}
