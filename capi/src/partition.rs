//! Partitioned refinement: a handle as one part of a mesh distributed over
//! ranks (global ids, shared edges), the rounds of a refinement step, the
//! shared-memory driver, and cutting and joining meshes. No MPI here: the
//! MPI layer (`lepp_mpi.c`) calls these.

use crate::boundary::ffi_boundary;
use crate::buffer::{input, input_entities, output};
use crate::errors::{fail, partition_error, Fail, Res};
use crate::handle::{handle, handle_mut, live, Handle, LeppMesh};
use crate::status::LeppStatus;
use crate::types::{lepp_index_t, LeppPartStats};
use crate::versioned::{check_versioned, write_versioned};
use lepp_core::mesh::Mesh;
use lepp_core::partition::{self, Interface, PartStats, SharedEdge};
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};

/// Declares `mesh` part `rank` (>= 0) of a partitioned mesh: `global_ids`
/// gives each of its `num_global_ids` vertices (all of them, in order) an id
/// that is the same in every part holding that vertex and distinct within
/// the part; the `num_shared_edges` edges `shared_edges[2k]`,
/// `shared_edges[2k+1]` (vertex indices in the handle's base) are boundary
/// edges of this part shared with part `shared_ranks[k]` (>= 0, not `rank`),
/// each listed once. A vertex where parts touch without a shared edge needs
/// no entry. Replaces an earlier partition (an open step is dropped, its
/// marks not yet refined pending again). Choose ids with the top bit clear:
/// the ids refinement gives new interface vertices have it set, so an id of
/// yours with it set could meet one (a part reports that as
/// `LEPP_ERR_PARTITION`).
/// Faults: `LEPP_ERR_PARTITION` (a repeated id, an edge that is not a
/// boundary edge or is listed twice, a shared rank equal to `rank`),
/// `LEPP_ERR_INDEX_OUT_OF_RANGE`, `LEPP_ERR_INVALID_ARGUMENT` (a count or a
/// rank); the message names the entry. On failure nothing changes.
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_set_partition(
    mesh: *mut LeppMesh,
    rank: i32,
    global_ids: *const u64,
    num_global_ids: usize,
    shared_edges: *const lepp_index_t,
    shared_ranks: *const i32,
    num_shared_edges: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_set_partition", mesh, {
        let h = handle_mut(mesh)?;
        let rank = non_negative(rank, "rank")?;
        let ids = input(global_ids, num_global_ids, "global_ids")?;
        let edges = input_entities(shared_edges, num_shared_edges, 2, "shared_edges", "shared edges")?;
        let ranks = input(shared_ranks, num_shared_edges, "shared_ranks")?;
        let shared = shared_list(h, edges, ranks)?;
        let part = Interface::new(&h.mesh, rank, ids.to_vec(), &shared).map_err(|e| partition_error(e, h.base))?;
        if let Some(mut old) = h.partition.replace(part) {
            old.abandon(&mut h.mesh);
        }
        Ok(())
    })
}

/// The caller's shared edges as the core's: vertex indices from the
/// handle's base (checked here, so the message has the caller's value).
fn shared_list(h: &Handle, edges: &[lepp_index_t], ranks: &[i32]) -> Res<Vec<SharedEdge>> {
    let n = h.mesh.num_vertices() as i64;
    let base = i64::from(h.base);
    let vertex = |k: usize| -> Res<u32> {
        let v = i64::from(edges[k]) - base;
        if (0..n).contains(&v) {
            return Ok(v as u32);
        }
        let (last, entry) = (n - 1 + base, k / 2 + h.base as usize);
        fail(
            LeppStatus::LEPP_ERR_INDEX_OUT_OF_RANGE,
            format!("shared edge {entry} names vertex {}: expected {base}..={last}", edges[k]),
        )
    };
    (0..ranks.len())
        .map(|k| {
            let what = format!("shared_ranks[{k}]");
            Ok(SharedEdge { vertices: [vertex(2 * k)?, vertex(2 * k + 1)?], rank: non_negative(ranks[k], &what)? })
        })
        .collect()
}

fn non_negative(rank: i32, what: &str) -> Res<u32> {
    if rank < 0 {
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("{what} = {rank}: expected a rank >= 0"));
    }
    Ok(rank as u32)
}

/// Makes `mesh` a mesh of its own again (no partition); the marks of an
/// open step not yet refined are pending again. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_clear_partition(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_clear_partition", mesh, {
        let h = handle_mut(mesh)?;
        if let Some(mut old) = h.partition.take() {
            old.abandon(&mut h.mesh);
        }
        Ok(())
    })
}

/// The rank of a partitioned mesh into `*rank`, -1 for a mesh that is not
/// one. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_partition_rank(mesh: *const LeppMesh, rank: *mut i32) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_partition_rank", mesh, {
        let h = handle(mesh)?;
        write_to(rank, h.partition.as_ref().map_or(-1, |p| p.rank() as i32), "rank")
    })
}

/// Writes `value` to the caller's `*p` (`LEPP_ERR_NULL_ARGUMENT` for NULL).
///
/// # Safety
/// A non-NULL `p` points to a writable, aligned `T`.
unsafe fn write_to<T>(p: *mut T, value: T, arg: &str) -> Res<()> {
    if p.is_null() {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, format!("{arg} is NULL"));
    }
    p.write(value);
    Ok(())
}

/// The part behind a handle, or `LEPP_ERR_INVALID_ARGUMENT`.
fn part_of(h: &Handle) -> Res<&Interface> {
    match &h.partition {
        Some(p) => Ok(p),
        None => fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "the mesh is not partitioned (lepp_mesh_set_partition)"),
    }
}

/// Copies the global id of every vertex into `ids` (`capacity` entries):
/// the caller's ids, and for a vertex refinement made, the id derived from
/// its edge (`lepp_global_id_of_midpoint()`). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_global_ids(mesh: *const LeppMesh, ids: *mut u64, capacity: usize) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_global_ids", mesh, {
        let h = handle(mesh)?;
        let global = part_of(h)?.global_ids();
        let dst = output(ids, capacity, global.len(), 1, "ids", "vertices")?;
        for (d, &g) in dst.iter_mut().zip(global) {
            d.write(g);
        }
        Ok(())
    })
}

/// The number of shared edges the part has now into `*n` (refinement
/// splits them). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_shared_edges(mesh: *const LeppMesh, n: *mut usize) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_num_shared_edges", mesh, {
        let h = handle(mesh)?;
        write_to(n, part_of(h)?.num_shared_edges(), "n")
    })
}

/// Copies the shared edges into `edges` (2 vertex indices each, in the
/// handle's base, the one with the smaller global id first) and their
/// neighbour ranks into `ranks` (or NULL), `capacity` edges, sorted by rank,
/// then by the global ids of their vertices: both sides of an interface list
/// it in the same order. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_shared_edges(
    mesh: *const LeppMesh,
    edges: *mut lepp_index_t,
    ranks: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_shared_edges", mesh, {
        let h = handle(mesh)?;
        let shared = part_of(h)?.shared_edges();
        let dst = output(edges, capacity, shared.len(), 2, "edges", "shared edges")?;
        let rank_dst = match ranks.is_null() {
            true => None,
            false => Some(output(ranks, capacity, shared.len(), 1, "ranks", "shared edges")?),
        };
        for (d, e) in dst.chunks_exact_mut(2).zip(&shared) {
            d[0].write(h.user(e.vertices[0]));
            d[1].write(h.user(e.vertices[1]));
        }
        if let Some(rank_dst) = rank_dst {
            for (d, e) in rank_dst.iter_mut().zip(&shared) {
                d.write(e.rank as i32);
            }
        }
        Ok(())
    })
}

/// The number of distinct ranks the part shares edges with into `*n`.
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_num_neighbor_ranks(mesh: *const LeppMesh, n: *mut usize) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_num_neighbor_ranks", mesh, {
        let h = handle(mesh)?;
        write_to(n, part_of(h)?.neighbor_ranks().len(), "n")
    })
}

/// Copies the ranks the part shares edges with, ascending, into `ranks`
/// (`capacity` entries). Refinement never changes them. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_get_neighbor_ranks(
    mesh: *const LeppMesh,
    ranks: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_get_neighbor_ranks", mesh, {
        let h = handle(mesh)?;
        let list = part_of(h)?.neighbor_ranks();
        let dst = output(ranks, capacity, list.len(), 1, "ranks", "neighbour ranks")?;
        for (d, &r) in dst.iter_mut().zip(&list) {
            d.write(r as i32);
        }
        Ok(())
    })
}

/// The global id refinement gives the vertex born on the edge between the
/// vertices with global ids `a` and `b` (either order): the top bit set and
/// 63 bits of a fixed hash of the two, the same in every part and every
/// version, so the two sides of an interface agree without talking. Two
/// edges share an id with probability about 2^-63 (a part reports it as
/// `LEPP_ERR_PARTITION`). Since 0.4.0.
#[no_mangle]
pub extern "C" fn lepp_global_id_of_midpoint(a: u64, b: u64) -> u64 {
    ffi_boundary!(value 0, { partition::midpoint_id(a, b) })
}

/// The part behind a handle for a step, with its mesh.
unsafe fn part_mut<'a>(mesh: *mut LeppMesh) -> Res<(&'a mut Mesh, &'a mut Interface, i32)> {
    let h = handle_mut(mesh)?;
    let base = h.base;
    match &mut h.partition {
        Some(p) => Ok((&mut h.mesh, p, base)),
        None => fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "the mesh is not partitioned (lepp_mesh_set_partition)"),
    }
}

/// Opens a refinement step of a part: the pending marks (`lepp_mesh_mark*`)
/// are its work, and the parents and vertex parents will be relative to the
/// mesh as it is now. Then run rounds until no part has work left:
///
/// 1. `lepp_part_refine_round()` refines the pending work and says how
///    many interface splits there are to report;
/// 2. `lepp_part_get_outgoing()` gives them, by neighbour rank;
/// 3. each neighbour's list goes to `lepp_part_accept()` on its side, in
///    ascending order of the sending rank, and says how much new work it
///    made;
/// 4. the step is over when no part sent or received new work (over MPI:
///    an `MPI_Allreduce`); `lepp_part_end()` closes it.
///
/// The union of the parts is then the mesh one `lepp_mesh_refine()` of all
/// the parts' marks gives on the whole, whatever the partition. An open step
/// is abandoned. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_part_begin(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_part_begin", mesh, {
        let (m, p, base) = part_mut(mesh)?;
        p.begin(m).map_err(|e| partition_error(e, base))
    })
}

/// One round of the open step (see `lepp_part_begin()`): Lepp-Bisection of
/// the marks (the first round), then of the triangles behind the edges the
/// neighbours split, until those edges are split here too; interface edges
/// are boundary for the part. `*num_outgoing` (or NULL) receives the number
/// of splits to report. A round without work does nothing. If the 32-bit
/// index limit or an edge too short to split stops a round, the part is
/// conforming but the step cannot be completed. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_part_refine_round(mesh: *mut LeppMesh, num_outgoing: *mut usize) -> LeppStatus {
    ffi_boundary!(status "lepp_part_refine_round", mesh, {
        let (m, p, base) = part_mut(mesh)?;
        let n = p.refine_round(m).map_err(|e| partition_error(e, base))?;
        if !num_outgoing.is_null() {
            num_outgoing.write(n);
        }
        Ok(())
    })
}

/// Copies the last round's splits of shared edges (`capacity` of them):
/// `edges[2k]`, `edges[2k+1]` the global ids of edge k's ends (smaller
/// first), `ranks[k]` the neighbour to send it to. Sorted by rank; each
/// rank's splits in the order they were made, which `lepp_part_accept()`
/// needs (a split of a half comes after the split of its edge).
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_part_get_outgoing(
    mesh: *const LeppMesh,
    edges: *mut u64,
    ranks: *mut i32,
    capacity: usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_part_get_outgoing", mesh, {
        let h = handle(mesh)?;
        let out = part_of(h)?.outgoing();
        let dst = output(edges, capacity, out.len(), 2, "edges", "outgoing splits")?;
        let rank_dst = output(ranks, capacity, out.len(), 1, "ranks", "outgoing splits")?;
        for ((d, r), s) in dst.chunks_exact_mut(2).zip(rank_dst.iter_mut()).zip(out) {
            d[0].write(s.edge[0]);
            d[1].write(s.edge[1]);
            r.write(s.rank as i32);
        }
        Ok(())
    })
}

/// Accepts the `n` splits neighbour `from_rank` reported (`edges[2k]`,
/// `edges[2k+1]` global ids, in the order it sent them): each edge still
/// whole here becomes work for the next round; `*new_work` (or NULL)
/// receives how many. An edge this part does not share with `from_rank` is
/// `LEPP_ERR_PARTITION` (the message names the entry and the ids), and then
/// nothing is accepted. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_part_accept(
    mesh: *mut LeppMesh,
    from_rank: i32,
    edges: *const u64,
    n: usize,
    new_work: *mut usize,
) -> LeppStatus {
    ffi_boundary!(status "lepp_part_accept", mesh, {
        let from = non_negative(from_rank, "from_rank")?;
        let flat = input_entities(edges, n, 2, "edges", "splits")?;
        let list: Vec<[u64; 2]> = flat.chunks_exact(2).map(|e| [e[0], e[1]]).collect();
        let (m, p, base) = part_mut(mesh)?;
        let count = p.accept(m, from, &list).map_err(|e| partition_error(e, base))?;
        if !new_work.is_null() {
            new_work.write(count);
        }
        Ok(())
    })
}

/// Closes the open step; `stats` (or NULL, `size` set) receives what the
/// part did. `LEPP_ERR_INVALID_ARGUMENT` if work is pending (another round is
/// needed). Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_part_end(mesh: *mut LeppMesh, stats: *mut LeppPartStats) -> LeppStatus {
    ffi_boundary!(status "lepp_part_end", mesh, {
        let size = if stats.is_null() { 0 } else { check_versioned(stats, "stats", "LeppPartStats")? };
        let (m, p, base) = part_mut(mesh)?;
        let s = p.end(m).map_err(|e| partition_error(e, base))?;
        if !stats.is_null() {
            write_versioned(stats, part_stats(&s), size);
        }
        Ok(())
    })
}

fn part_stats(s: &PartStats) -> LeppPartStats {
    LeppPartStats {
        size: std::mem::size_of::<LeppPartStats>(),
        rounds: s.rounds,
        splits_sent: s.splits_sent,
        splits_received: s.splits_received,
        bisections: s.bisections,
        new_vertices: s.new_vertices,
    }
}

/// Refines the marks of `num_parts` parts in one process, `parts[r]` being
/// the part of rank r, in rounds until none has work left (what
/// `lepp_mpi_refine()` does over ranks). `stats` (or NULL) receives the
/// totals, with `rounds` the number of rounds. Each handle once; all are
/// used by this thread alone during the call. On a fault (a rank that is
/// not a part, an interface that disagrees) the parts are conforming but
/// the step is not complete. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_parts_refine(
    parts: *const *mut LeppMesh,
    num_parts: usize,
    stats: *mut LeppPartStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_parts_refine", crate::handle::NO_MESH, { refine_parts(parts, num_parts, 1, stats) })
}

/// `lepp_parts_refine()` with the parts of each round refined on up to
/// `num_threads` threads (0 counts as 1), started for the call and joined
/// before it returns. Every part's arrays are the same for any thread count.
/// The handles must not be used by other threads during the call. With
/// parts that are spatial blocks of one mesh this is an exact parallel
/// refinement: the union is the serial mesh. Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_parts_refine_threaded(
    parts: *const *mut LeppMesh,
    num_parts: usize,
    num_threads: usize,
    stats: *mut LeppPartStats,
) -> LeppStatus {
    ffi_boundary!(status "lepp_parts_refine_threaded", crate::handle::NO_MESH, {
        refine_parts(parts, num_parts, num_threads, stats)
    })
}

/// # Safety
/// As [`lepp_parts_refine_threaded`].
unsafe fn refine_parts(
    parts: *const *mut LeppMesh,
    num_parts: usize,
    threads: usize,
    stats: *mut LeppPartStats,
) -> Res<()> {
    let size = if stats.is_null() { 0 } else { check_versioned(stats, "stats", "LeppPartStats")? };
    let handles = distinct_handles(input(parts, num_parts, "parts")?)?;
    let mut views = Vec::with_capacity(handles.len());
    let mut base = 0;
    for (r, &p) in handles.iter().enumerate() {
        let (m, i, b) = part_mut(p).map_err(|f| in_entry(f, r))?;
        base = b;
        views.push((m, i));
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| partition::refine_parts_threaded(&mut views, threads)));
    drop(views);
    let s = match outcome {
        Ok(result) => result.map_err(|e| partition_error(e, base))?,
        Err(panic) => {
            // A bug in lepp, on any of the parts: none of them can be trusted.
            for h in handles.iter().filter_map(|&p| live(p)) {
                h.poisoned.store(true, std::sync::atomic::Ordering::SeqCst);
            }
            resume_unwind(panic)
        }
    };
    if !stats.is_null() {
        write_versioned(stats, part_stats(&s), size);
    }
    Ok(())
}

/// The handles, checked non-NULL and pairwise distinct (two `&mut` to one
/// handle would alias).
fn distinct_handles<T>(list: &[*mut T]) -> Res<Vec<*mut T>> {
    let mut sorted: Vec<(usize, usize)> = list.iter().enumerate().map(|(k, &p)| (p as usize, k)).collect();
    sorted.sort_unstable();
    if let Some(w) = sorted.windows(2).find(|w| w[0].0 == w[1].0) {
        let (a, b) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
        return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("parts[{a}] and parts[{b}] are the same handle"));
    }
    Ok(list.to_vec())
}

fn in_entry(f: Fail, k: usize) -> Fail {
    Fail { message: format!("parts[{k}]: {}", f.message), ..f }
}

/// Part `rank` of `whole` as a new partitioned handle in `*out`, where
/// triangle t belongs to part `part_of[t]` (`num_triangles` entries, none
/// negative): its triangles in `whole`'s order, the vertices they use in order
/// of first use, each with its 0-based index in `whole` as global id, the
/// edge and triangle markers, the index base of `whole`, and the edges it
/// shares with the other parts. A rank no triangle belongs to gives a handle
/// with no vertices and no triangles. For tests, examples and a first
/// distribution (`lepp_mpi_scatter()`). On failure `*out` is untouched.
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_extract_part(
    whole: *const LeppMesh,
    part_of: *const i32,
    num_triangles: usize,
    rank: i32,
    out: *mut *mut LeppMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_extract_part", whole, {
        let h = handle(whole)?;
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let rank = non_negative(rank, "rank")?;
        if num_triangles != h.mesh.num_triangles() {
            let have = h.mesh.num_triangles();
            return fail(
                LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
                format!(
                    "part_of has {num_triangles} entries (num_triangles) for {have} triangles (one part per triangle)"
                ),
            );
        }
        let owners = input(part_of, num_triangles, "part_of")?;
        let owners: Vec<u32> = owners
            .iter()
            .enumerate()
            .map(|(t, &p)| non_negative(p, &format!("part_of[{t}]")))
            .collect::<Res<_>>()?;
        let (mesh, part) = partition::extract(&h.mesh, &owners, rank).map_err(|e| partition_error(e, h.base))?;
        let mut piece = Handle::new(mesh, h.base);
        piece.partition = Some(part);
        out.write(piece.into_raw());
        Ok(())
    })
}

/// The union of `num_parts` partitioned handles as a new mesh in `*out`
/// (not partitioned): vertices with the same global id joined (sorted by
/// id: a mesh cut by `lepp_mesh_extract_part()` gets its vertices back in
/// their order, followed by the ones refinement made), triangles part by
/// part in their order, with their markers; the index base of the first
/// part. `LEPP_ERR_PARTITION` when one id has two positions or the parts do
/// not join into one manifold mesh. On failure `*out` is untouched.
/// Since 0.4.0.
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_merge_parts(
    parts: *const *const LeppMesh,
    num_parts: usize,
    out: *mut *mut LeppMesh,
) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_merge_parts", crate::handle::NO_MESH, {
        if out.is_null() {
            return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "out is NULL");
        }
        let list = input(parts, num_parts, "parts")?;
        if list.is_empty() {
            return fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "num_parts is 0: nothing to merge");
        }
        let mut views = Vec::with_capacity(list.len());
        for (k, &p) in list.iter().enumerate() {
            let h = handle(p).map_err(|f| in_entry(f, k))?;
            views.push((&h.mesh, part_of(h).map_err(|f| in_entry(f, k))?));
        }
        let base = handle(list[0])?.base;
        let mesh = partition::merge(&views).map_err(|e| partition_error(e, base))?;
        out.write(Handle::new(mesh, base).into_raw());
        Ok(())
    })
}
