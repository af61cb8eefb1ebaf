//! The limits of what lepp accepts and the thresholds that tune its calls,
//! in one low module every other may import (it imports nothing).

/// "No neighbour" (a boundary edge) and "no index" in general.
pub const NONE: u32 = u32::MAX;
/// Largest number of vertices or triangles: indices must fit a C `int32_t`.
pub const MAX_ENTITIES: usize = i32::MAX as usize;
/// Largest supported coordinate magnitude; beyond it squared lengths and the
/// predicates' intermediate products could overflow.
pub const MAX_COORDINATE: f64 = 1e150;
/// Smallest span (largest of the x and y ranges) of an input's points.
pub const MIN_EXTENT: f64 = 1e-140;
/// Most threads a refine call uses ([`crate::Mesh::set_num_threads`]).
pub const MAX_THREADS: usize = 256;

/// From this many marks on, a refine call runs in blocks; below it, the
/// serial loop alone (the blocks' set-up costs more than threads save). A
/// constant, not the thread count, decides: one thread gives the same
/// arrays as eight.
pub(crate) const BLOCK_MIN_MARKS: usize = 16384;
/// Marks per triangle of the mesh from which the blocks of a call run on
/// threads (below it, in turn on one): the copies of the blocks' records
/// cost about as much as refining 10 % of the triangles.
pub(crate) const THREADS_MIN_DENSITY: f64 = 0.5;
