//! A large Lepp-Bisection call in blocks of the plane, on threads.
//!
//! Order independence (thesis §3.2.2: every terminal bisection a Lepp makes
//! is one the refined mesh needs, whatever the order of the targets) is what
//! makes this exact. The call runs in three phases:
//!
//! 1. **Blocks.** A grid of [`GRID`] x [`GRID`] cells laid on the marks cuts
//!    the mesh into blocks (mesh/block_copy.rs: each triangle belongs to the
//!    cell of its first corner). Each block refines its own targets in the
//!    call's canonical order, splitting only its own triangles. A Lepp that
//!    would look at or change another block's triangle stops there (every
//!    split before it is kept) and its target is left for phase 3.
//! 2. **Numbering.** Each block's new triangles and vertices come after
//!    those of the blocks before it.
//! 3. **Finish.** The targets the blocks left are refined on the whole mesh
//!    in the canonical order, by the serial loop, under the caller's budget.
//!
//! On one thread the blocks are refined in turn on the mesh itself, so each
//! block's new entities get their final numbers as they are made. On more,
//! each block refines a copy of its records in a numbering of its own until
//! the join (mesh/block_copy.rs). A block never looks at another's
//! triangles, so it makes the same splits in the same order either way: the
//! output arrays are the same for every thread count. Threads take whole
//! blocks, assigned before they start (largest first, to the least loaded
//! thread) and returned at their join (src/threads.rs): nothing is shared
//! but a flag that stops them all.

use super::{refine_target, RefineScratch, RefineStats, WalkGuard};
use crate::budget::{BudgetTracker, Progress, Stop};
use crate::geometry::EDGE_CORNERS;
use crate::mesh::{Block, BlockOutput, Members, Mesh, Plan, TriangleStore, NONE};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Cells per side of the grid of blocks: 16 blocks keep 2 to 8 threads
/// busy while the triangles along block borders, whose Lepps are left to
/// the finish, stay few.
const GRID: usize = 4;

/// Why a block's walk stopped short.
pub(crate) enum BlockInterrupt {
    /// It reached another block's triangle: the target is left to the finish.
    Defer,
    /// Another thread stopped the call (time limit or cancel).
    OtherThread,
    /// This thread's budget stopped the call.
    Stop(Stop),
}

/// Where a block's splits go: the mesh itself (one thread, blocks in turn)
/// or a block's copy of its records (mesh/block_copy.rs).
pub(crate) trait BlockStore: TriangleStore {
    /// Triangles and vertices there now.
    fn counts(&self) -> (usize, usize);
    /// Room for one more split (the mesh grows by doubling within the
    /// budget; a block's arrays grow by themselves).
    #[inline]
    fn make_room_for(&mut self, _triangles: usize, _watch: Option<&BudgetTracker>) {}
}

impl BlockStore for Mesh {
    #[inline]
    fn counts(&self) -> (usize, usize) {
        Mesh::counts(self)
    }
    #[inline]
    fn make_room_for(&mut self, triangles: usize, watch: Option<&BudgetTracker>) {
        if let Some(watch) = watch {
            self.make_room(triangles, 1, watch);
        }
    }
}

impl BlockStore for Block<'_> {
    #[inline]
    fn counts(&self) -> (usize, usize) {
        Block::counts(self)
    }
}

/// What a block may do: split its own triangles, within its share of the
/// budget, until a thread stops the call.
struct BlockGuard<'s, 'w, 'b, 'a> {
    plan: &'s Plan,
    id: usize,
    /// In a block's own numbering (mesh/block_copy.rs), every index without
    /// the foreign bit is the block's. On the mesh itself, triangles below
    /// `old` are the mesh's at the call's start (the plan says whose) and
    /// those from `first_new` on this block's new ones.
    own_numbering: bool,
    old: u32,
    first_new: u32,
    /// The storage's counts when the block started, and the block's share
    /// of the budget's headroom (triangles, vertices).
    start: (usize, usize),
    room: (usize, usize),
    halt: &'s AtomicBool,
    deadline: Option<Instant>,
    interval: usize,
    countdown: usize,
    /// The caller's watch, on the caller's thread only: the progress
    /// callback is called there.
    watch: Option<&'w mut BudgetTracker<'b, 'a>>,
    /// The mesh's counts when the call started, for the progress reports.
    call_start: (usize, usize),
}

impl BlockGuard<'_, '_, '_, '_> {
    /// Whether triangle `t` is this block's.
    #[inline]
    fn mine(&self, t: u32) -> bool {
        if self.own_numbering {
            Block::owns(t)
        } else {
            t >= self.first_new || (t < self.old && self.plan.owner(t) == self.id)
        }
    }

    /// The split of `t`'s edge `e` changes only this block's triangles: `t`
    /// and the neighbour across the edge that moves to the appended child
    /// (topology.rs, `split_edge`).
    #[inline]
    fn may_split<R: TriangleStore>(&self, r: &R, t: u32, e: usize) -> bool {
        let n = r.neighbor_of(t, EDGE_CORNERS[e][0]);
        n == NONE || self.mine(n)
    }

    /// Every `interval` splits: the flag, the clock, and on the caller's
    /// thread the progress callback.
    #[inline]
    fn tick(&mut self, made: (usize, usize), run: &RefineScratch) -> Result<(), BlockInterrupt> {
        if let Some(watch) = self.watch.as_deref_mut() {
            let (t0, v0) = self.call_start;
            let progress = || Progress {
                targets: run.targets,
                processed: run.processed,
                vertices: v0 + made.1,
                triangles: t0 + made.0,
                ..Progress::default()
            };
            return watch.tick(progress).map_err(|stop| {
                self.halt.store(true, Ordering::Relaxed);
                BlockInterrupt::Stop(stop)
            });
        }
        self.countdown -= 1;
        if self.countdown > 0 {
            return Ok(());
        }
        self.countdown = self.interval;
        if self.halt.load(Ordering::Relaxed) {
            return Err(BlockInterrupt::OtherThread);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.halt.store(true, Ordering::Relaxed);
            return Err(BlockInterrupt::Stop(Stop::TimeLimit));
        }
        Ok(())
    }
}

impl<R: BlockStore> WalkGuard<R> for BlockGuard<'_, '_, '_, '_> {
    type Interrupt = BlockInterrupt;

    #[inline]
    fn reach(&self, t: u32) -> Result<(), BlockInterrupt> {
        if self.mine(t) {
            Ok(())
        } else {
            Err(BlockInterrupt::Defer)
        }
    }

    #[inline]
    fn before_split(
        &mut self,
        r: &mut R,
        u: u32,
        e: usize,
        pair: Option<(u32, usize)>,
        run: &RefineScratch,
    ) -> Result<(), BlockInterrupt> {
        if !self.may_split(r, u, e) || pair.is_some_and(|(v, f)| !self.may_split(r, v, f)) {
            return Err(BlockInterrupt::Defer);
        }
        let (t, v) = r.counts();
        let made = (t - self.start.0, v - self.start.1);
        if made.0 + 2 > self.room.0 || made.1 + 1 > self.room.1 {
            return Err(BlockInterrupt::Defer);
        }
        self.tick(made, run)?;
        r.make_room_for(2, self.watch.as_deref());
        Ok(())
    }

    fn precision(&self) -> BlockInterrupt {
        // The finish meets the same edge and stops the call there.
        BlockInterrupt::Defer
    }
}

/// What refining one block gave, besides its records.
#[derive(Default)]
struct BlockReport {
    /// Targets refined to the end in the block.
    processed: usize,
    /// First splits of the previous mesh's triangles (Lepp* counts).
    first_splits: usize,
    max_depth: usize,
    /// Why a thread stopped the call, if one did here.
    stop: Option<Stop>,
    halted: bool,
    /// Targets left to the finish (positions in the call's marks).
    deferred: Vec<u32>,
}

impl BlockReport {
    fn stopped(&self) -> bool {
        self.halted || self.stop.is_some()
    }
}

/// What every block's guard shares.
struct Shared<'p> {
    plan: &'p Plan,
    /// Set by the thread whose watch stopped the call; the others stop at
    /// their next look.
    halt: AtomicBool,
    deadline: Option<Instant>,
    interval: usize,
    /// The mesh's counts when the call started, and its targets.
    start: (usize, usize),
    marks: &'p [u32],
    /// Each block's targets (positions in `marks`) and share of the budget.
    targets: Vec<Vec<u32>>,
    rooms: Vec<(usize, usize)>,
}

impl<'p> Shared<'p> {
    /// The guard of block `id`: on the mesh itself, whose counts were
    /// `start` when the block began (`None`: in the block's own numbering).
    fn guard<'s, 'w, 'b, 'a>(
        &'s self,
        id: usize,
        start: Option<(usize, usize)>,
        watch: Option<&'w mut BudgetTracker<'b, 'a>>,
    ) -> BlockGuard<'s, 'w, 'b, 'a>
    where
        'p: 's,
    {
        BlockGuard {
            plan: self.plan,
            id,
            own_numbering: start.is_none(),
            old: self.start.0 as u32,
            first_new: start.map_or(0, |s| s.0 as u32),
            start: start.unwrap_or((0, 0)),
            room: self.rooms[id],
            halt: &self.halt,
            deadline: self.deadline,
            interval: self.interval,
            countdown: self.interval,
            watch,
            call_start: self.start,
        }
    }
}

impl Mesh {
    /// [`Mesh::refine_within`] of `marks` (sorted, at least
    /// [`crate::limits::BLOCK_MIN_MARKS`]) in blocks; the caller has started the
    /// refinement and reserved the arrays.
    pub(super) fn refine_in_blocks(&mut self, marks: &[u32], watch: &mut BudgetTracker) -> RefineStats {
        let (t0, v0) = (self.num_triangles(), self.num_vertices());
        let plan = self.plan_blocks(marks);
        // Each block's targets, as positions in `marks` (the canonical order).
        let mut targets: Vec<Vec<u32>> = vec![Vec::new(); plan.num_blocks()];
        for (k, &t) in marks.iter().enumerate() {
            targets[plan.owner(t)].push(k as u32);
        }
        let (room_t, room_v) = watch.headroom(self.counts());
        let share = |room: usize, k: usize| (room as u128 * k as u128 / marks.len() as u128) as usize;
        let rooms = targets.iter().map(|k| (share(room_t, k.len()), share(room_v, k.len()))).collect();
        let busy = targets.iter().filter(|k| !k.is_empty()).count();
        // Copying the blocks' records costs time in proportion to the mesh:
        // threads only when the marks are dense enough to repay it. Either
        // way the arrays are the same.
        let dense = marks.len() as f64 >= self.threading.threads_min_density * t0 as f64;
        let threads = if dense { self.num_threads().min(busy) } else { 1 };
        let shared = Shared {
            plan: &plan,
            halt: AtomicBool::new(false),
            deadline: watch.deadline(),
            interval: watch.interval(),
            start: (t0, v0),
            marks,
            targets,
            rooms,
        };
        let tallies = if threads > 1 {
            self.refine_blocks_on_threads(&shared, threads, watch)
        } else {
            self.refine_blocks_in_turn(&shared, watch)
        };
        let mut stats = RefineStats { targets: marks.len(), ..RefineStats::default() };
        let mut first_splits = 0;
        let mut stop = None;
        let mut halted = false;
        let mut deferred = Vec::new();
        for mut tally in tallies {
            stats.processed += tally.processed;
            first_splits += tally.first_splits;
            stats.max_lepp_length = stats.max_lepp_length.max(tally.max_depth);
            stop = stop.or(tally.stop);
            halted |= tally.stopped();
            deferred.append(&mut tally.deferred);
        }
        if halted {
            stats.stop = stop.unwrap_or(Stop::Cancelled);
            let left = marks.iter().copied().filter(|&t| self.is_marked(t)).collect();
            self.restore_marks(left);
        } else {
            deferred.sort_unstable();
            let left: Vec<u32> = deferred.iter().map(|&k| marks[k as usize]).collect();
            let mut run =
                RefineScratch { targets: marks.len(), processed: stats.processed, ..RefineScratch::default() };
            stats.stop = self.finish(&left, &mut run, &mut first_splits, watch);
            stats.processed = run.processed;
            stats.max_lepp_length = stats.max_lepp_length.max(run.max_depth);
        }
        stats.bisections = self.num_triangles() - t0;
        stats.new_vertices = self.num_vertices() - v0;
        if stats.processed > 0 {
            stats.avg_lepp_star = first_splits as f64 / stats.processed as f64;
        }
        stats
    }

    /// The blocks of a call: the cells of a [`GRID`] x [`GRID`] grid on the
    /// box of every 16th mark's first corner (corners outside fall into the
    /// edge cells, as in [`Mesh::order_by_cells`]).
    fn plan_blocks(&self, marks: &[u32]) -> Plan {
        let at = |t: u32| self.vertex(self.triangle(t)[0]);
        let (lo, hi) = crate::geometry::bounding_box(marks.iter().step_by(16).map(|&t| at(t)));
        let scale = [0, 1].map(|k| GRID as f64 / (hi[k] - lo[k]));
        // As u32: NaN and negatives saturate to 0, the cheapest cast.
        let cell = |p: [f64; 2], k: usize| (((p[k] - lo[k]) * scale[k]) as u32).min(GRID as u32 - 1) as usize;
        Plan::new(self, GRID * GRID, |p| cell(p, 1) * GRID + cell(p, 0))
    }

    /// Phase 1 on one thread: the blocks in turn, on the mesh itself.
    fn refine_blocks_in_turn(&mut self, shared: &Shared, watch: &mut BudgetTracker) -> Vec<BlockReport> {
        let mut run = RefineScratch { targets: shared.marks.len(), ..RefineScratch::default() };
        let mut tallies: Vec<BlockReport> = Vec::with_capacity(shared.targets.len());
        for (id, targets) in shared.targets.iter().enumerate() {
            if tallies.last().is_some_and(BlockReport::stopped) {
                break;
            }
            let mut s = shared.guard(id, Some(self.counts()), Some(&mut *watch));
            let mut tally = refine_block(self, targets, |k| shared.marks[k as usize], &mut s, &mut run);
            tally.deferred.iter_mut().for_each(|i| *i = targets[*i as usize]);
            tallies.push(tally);
        }
        tallies
    }

    /// Phase 1 on `threads` threads: each block on a copy of its records,
    /// then the join.
    fn refine_blocks_on_threads(
        &mut self,
        shared: &Shared,
        threads: usize,
        watch: &mut BudgetTracker,
    ) -> Vec<BlockReport> {
        let members = shared.plan.members();
        let per_mark = self.growth_per_mark(shared.marks.len());
        let estimate = |b: usize| ((shared.targets[b].len() as f64 * per_mark) as usize).min(shared.rooms[b].0);
        let mesh: &Mesh = self;
        let job = |list: Vec<usize>, watch: Option<&mut BudgetTracker>| {
            refine_list(mesh, &members, &estimate, list, watch, shared)
        };
        let mut done = crate::threads::on_threads(
            assign(&shared.targets, threads),
            "lepp-block",
            |list| job(list, None),
            |list| job(list, Some(watch)),
        )
        .into_iter()
        .flatten()
        .collect::<Vec<_>>();
        done.sort_unstable_by_key(|d| d.0);
        let (outs, tallies): (Vec<BlockOutput>, Vec<BlockReport>) = done.into_iter().map(|(_, o, t)| (o, t)).unzip();
        self.join_blocks(outs);
        tallies
    }

    /// Phase 3: the targets the blocks left (`left`, in the canonical
    /// order), on the whole mesh. Returns why it ended.
    fn finish(
        &mut self,
        left: &[u32],
        run: &mut RefineScratch,
        first_splits: &mut usize,
        watch: &mut BudgetTracker,
    ) -> Stop {
        for (k, &t) in left.iter().enumerate() {
            if !self.is_marked(t) {
                continue;
            }
            run.lepp_star = 0;
            let done = refine_target(self, t, run, watch);
            *first_splits += run.lepp_star;
            if let Err(stop) = done {
                let pending = left[k..].iter().copied().filter(|&u| self.is_marked(u)).collect();
                self.restore_marks(pending);
                return stop;
            }
            run.processed += 1;
        }
        Stop::Finished
    }
}

/// Gives each block to a thread, the largest first to the least loaded:
/// lists of blocks per thread (thread 0 is the caller's).
fn assign(targets: &[Vec<u32>], threads: usize) -> Vec<Vec<usize>> {
    let mut blocks: Vec<usize> = (0..targets.len()).filter(|&b| !targets[b].is_empty()).collect();
    blocks.sort_by_key(|&b| (std::cmp::Reverse(targets[b].len()), b));
    let mut lists: Vec<Vec<usize>> = vec![Vec::new(); threads];
    let mut load = vec![0usize; threads];
    for b in blocks {
        let k = (0..threads).min_by_key(|&k| (load[k], k)).unwrap_or(0);
        load[k] += targets[b].len();
        lists[k].push(b);
    }
    lists
}

/// Copies and refines each block of a list in turn; once the call is
/// stopped, the blocks left make nothing.
fn refine_list(
    mesh: &Mesh,
    members: &Members,
    estimate: &impl Fn(usize) -> usize,
    list: Vec<usize>,
    mut watch: Option<&mut BudgetTracker>,
    shared: &Shared,
) -> Vec<(usize, BlockOutput, BlockReport)> {
    let mut run = RefineScratch { targets: shared.marks.len(), ..RefineScratch::default() };
    let mut stopped = false;
    list.into_iter()
        .map(|id| {
            if stopped || shared.halt.load(Ordering::Relaxed) {
                return (id, BlockOutput::default(), BlockReport { halted: true, ..BlockReport::default() });
            }
            let mut block = Block::gather(mesh, shared.plan, members, id, estimate(id));
            let mut s = shared.guard(id, None, watch.as_deref_mut());
            let targets: Vec<u32> =
                shared.targets[id].iter().map(|&k| members.local(shared.marks[k as usize])).collect();
            let mut tally = refine_block(&mut block, &targets, |t| t, &mut s, &mut run);
            // Deferred targets go back to their places in the call's marks.
            tally.deferred.iter_mut().for_each(|i| *i = shared.targets[id][*i as usize]);
            stopped |= tally.stopped();
            (id, block.into_output(), tally)
        })
        .collect()
}

/// Phase 1 for one block: its targets in order (`target` gives the
/// triangle of each), each to its end or until its Lepp leaves the block.
/// The deferred targets are listed by their place in `targets`.
fn refine_block<R: BlockStore>(
    r: &mut R,
    targets: &[u32],
    target: impl Fn(u32) -> u32,
    s: &mut BlockGuard,
    run: &mut RefineScratch,
) -> BlockReport {
    let mut tally = BlockReport::default();
    run.max_depth = 0;
    for (i, &k) in targets.iter().enumerate() {
        let t = target(k);
        if !r.marked(t) {
            continue; // split indirectly already
        }
        run.lepp_star = 0;
        let done = refine_target(r, t, run, s);
        // Splits made before a Lepp stopped are kept, and counted.
        tally.first_splits += run.lepp_star;
        match done {
            Ok(()) => {
                tally.processed += 1;
                run.processed += 1;
            }
            Err(BlockInterrupt::Defer) => tally.deferred.push(i as u32),
            Err(BlockInterrupt::OtherThread) => {
                tally.halted = true;
                break;
            }
            Err(BlockInterrupt::Stop(stop)) => {
                tally.stop = Some(stop);
                break;
            }
        }
    }
    tally.max_depth = run.max_depth;
    tally
}
