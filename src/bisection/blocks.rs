//! A large Lepp-Bisection call in blocks of the plane, on threads.
//!
//! Order independence (thesis §3.2.2: every terminal bisection a Lepp makes
//! is one the refined mesh needs, whatever the order of the targets) is what
//! makes this exact. The call runs in three phases:
//!
//! 1. **Blocks.** A grid of [`GRID`] x [`GRID`] cells laid on the marks cuts
//!    the mesh into blocks (mesh/blocks.rs: each triangle belongs to the
//!    cell of its first corner). Each block refines its own targets in the
//!    call's canonical order, splitting only its own triangles. A Lepp that
//!    would look at or change another block's triangle stops there (every
//!    split before it is kept) and its target is left for phase 3.
//! 2. **Join.** The blocks' new triangles and vertices are numbered block by
//!    block (mesh/blocks.rs).
//! 3. **Finish.** The targets still marked are refined on the whole mesh in
//!    the canonical order, by the serial loop, under the caller's budget.
//!
//! The blocks depend on the mesh and the marks only, and a block's work on
//! its own records only, so the output arrays are the same for every thread
//! count, one thread included. Threads take whole blocks, assigned before
//! they start (largest first, to the least loaded thread) and returned at
//! their join: no lock, and nothing shared but a flag that stops them all.

use super::{refine_target, RefineStats, Run, Steward};
use crate::budget::{Progress, Stop, Watch};
use crate::mesh::{Block, BlockOutput, Mesh, Plan};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// From this many marks on, a refine call runs in blocks; below it, the
/// serial loop alone (the blocks' set-up and join cost more than threads
/// save). A constant, not the thread count, decides: one thread gives the
/// same arrays as eight.
pub(crate) const BLOCK_MIN_MARKS: usize = 16384;
/// Cells per side of the grid of blocks: 16 blocks keep 2 to 8 threads
/// busy while the triangles along block borders, whose Lepps are left to
/// the finish, stay few.
const GRID: usize = 4;

/// Why a block's walk stopped short.
enum Pause {
    /// It reached another block's triangle: the target is left to the finish.
    Defer,
    /// Another thread stopped the call (time limit or cancel).
    Halt,
    /// This thread's watch stopped the call.
    Stop(Stop),
}

/// What a block may do: split its own triangles, within its share of the
/// budget, until a thread stops the call.
struct BlockSteward<'s, 'w, 'b, 'a> {
    plan: &'s Plan,
    id: usize,
    /// The block's share of the budget's headroom (triangles, vertices).
    room: (usize, usize),
    halt: &'s AtomicBool,
    deadline: Option<Instant>,
    interval: usize,
    countdown: usize,
    /// The caller's watch, on the caller's thread only: the progress
    /// callback is called there.
    watch: Option<&'w mut Watch<'b, 'a>>,
    /// The mesh's counts when the call started, for the progress reports.
    start: (usize, usize),
}

impl Steward<Block<'_>> for BlockSteward<'_, '_, '_, '_> {
    type Halt = Pause;

    #[inline]
    fn reach(&self, t: u32) -> Result<(), Pause> {
        if self.plan.owns(self.id, t) {
            Ok(())
        } else {
            Err(Pause::Defer)
        }
    }

    #[inline]
    fn before_split(
        &mut self,
        b: &mut Block,
        u: u32,
        e: usize,
        pair: Option<(u32, usize)>,
        run: &Run,
    ) -> Result<(), Pause> {
        if !b.may_split(u, e) || pair.is_some_and(|(v, f)| !b.may_split(v, f)) {
            return Err(Pause::Defer);
        }
        let (t, v) = b.counts();
        if t + 2 > self.room.0 || v + 1 > self.room.1 {
            return Err(Pause::Defer);
        }
        self.tick(b, run)
    }

    fn precision(&self) -> Pause {
        // The finish meets the same edge and stops the call there.
        Pause::Defer
    }
}

impl BlockSteward<'_, '_, '_, '_> {
    /// Every `interval` splits: the flag, the clock, and on the caller's
    /// thread the progress callback.
    #[inline]
    fn tick(&mut self, b: &Block, run: &Run) -> Result<(), Pause> {
        if let Some(watch) = self.watch.as_deref_mut() {
            let (t, v) = b.counts();
            let (t0, v0) = self.start;
            let progress = || Progress {
                targets: run.targets,
                processed: run.processed,
                vertices: v0 + v,
                triangles: t0 + t,
                ..Progress::default()
            };
            return watch.tick(progress).map_err(|stop| {
                self.halt.store(true, Ordering::Relaxed);
                Pause::Stop(stop)
            });
        }
        self.countdown -= 1;
        if self.countdown > 0 {
            return Ok(());
        }
        self.countdown = self.interval;
        if self.halt.load(Ordering::Relaxed) {
            return Err(Pause::Halt);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.halt.store(true, Ordering::Relaxed);
            return Err(Pause::Stop(Stop::TimeLimit));
        }
        Ok(())
    }
}

/// What refining one block gave, besides its records.
#[derive(Default)]
struct Tally {
    /// Targets refined to the end in the block.
    processed: usize,
    /// First splits of the previous mesh's triangles (Lepp* counts).
    first_splits: usize,
    max_depth: usize,
    /// Why a thread stopped the call, if one did here.
    stop: Option<Stop>,
    halted: bool,
}

/// A block with its targets and its share of the budget.
struct Work<'m> {
    block: Block<'m>,
    targets: Vec<u32>,
    room: (usize, usize),
}

impl Mesh {
    /// [`Mesh::refine_within`] of `marks` (sorted, at least
    /// [`BLOCK_MIN_MARKS`]) in blocks; the caller has started the
    /// refinement and reserved the arrays.
    pub(super) fn refine_in_blocks(&mut self, marks: &[u32], watch: &mut Watch) -> RefineStats {
        let (t0, v0) = (self.num_triangles(), self.num_vertices());
        let plan = self.plan_blocks(marks);
        let mut targets: Vec<Vec<u32>> = vec![Vec::new(); plan.num_blocks()];
        for &t in marks {
            targets[plan.owner(t)].push(t);
        }
        let (room_t, room_v) = watch.headroom(self);
        let share = |room: usize, k: usize| (room as u128 * k as u128 / marks.len() as u128) as usize;
        let density = marks.len() as f64 / t0.max(1) as f64;
        let estimate = |k: usize| (k as f64 * (1.45 + 1.6 * (1.0 - density))) as usize;
        let threads = self.num_threads();
        let shared = Shared {
            plan: &plan,
            halt: AtomicBool::new(false),
            deadline: watch.deadline(),
            interval: watch.interval(),
            start: (t0, v0),
            targets: marks.len(),
        };
        let work: Vec<Work> = self
            .blocks(&plan, |b| estimate(targets[b].len()).min(share(room_t, targets[b].len())))
            .into_iter()
            .zip(targets)
            .map(|(block, targets)| {
                let room = (share(room_t, targets.len()), share(room_v, targets.len()));
                Work { block, targets, room }
            })
            .collect();
        let mut outs = run_threads(assign(work, threads), watch, &shared);
        outs.sort_unstable_by_key(|r| r.0);
        let mut stats = RefineStats { targets: marks.len(), ..RefineStats::default() };
        let mut first_splits = 0;
        let mut stop = None;
        for (_, _, tally) in &outs {
            stats.processed += tally.processed;
            first_splits += tally.first_splits;
            stats.max_lepp_length = stats.max_lepp_length.max(tally.max_depth);
            stop = stop.or(tally.stop);
        }
        let halted = stop.is_some() || outs.iter().any(|r| r.2.halted);
        drop(plan);
        self.join_blocks(outs.into_iter().map(|r| r.1).collect());
        let mut run = Run { targets: marks.len(), processed: stats.processed, ..Run::default() };
        if halted {
            stats.stop = stop.unwrap_or(Stop::Cancelled);
            let left = marks.iter().copied().filter(|&t| self.is_marked(t)).collect();
            self.restore_marks(left);
        } else {
            stats.stop = self.finish(marks, &mut run, &mut first_splits, watch);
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
        let cell = |p: [f64; 2], k: usize| (((p[k] - lo[k]) * scale[k]) as isize).clamp(0, GRID as isize - 1) as usize;
        Plan::new(self, GRID * GRID, |p| cell(p, 1) * GRID + cell(p, 0))
    }

    /// Phase 3: the targets still marked, in the canonical order, on the
    /// whole mesh. Returns why it ended.
    fn finish(&mut self, marks: &[u32], run: &mut Run, first_splits: &mut usize, watch: &mut Watch) -> Stop {
        for (k, &t) in marks.iter().enumerate() {
            if !self.is_marked(t) {
                continue;
            }
            run.lepp_star = 0;
            let done = refine_target(self, t, run, watch);
            *first_splits += run.lepp_star;
            if let Err(stop) = done {
                let left = marks[k..].iter().copied().filter(|&u| self.is_marked(u)).collect();
                self.restore_marks(left);
                return stop;
            }
            run.processed += 1;
        }
        Stop::Finished
    }
}

/// What every block's steward shares.
struct Shared<'p> {
    plan: &'p Plan,
    /// Set by the thread whose watch stopped the call; the others stop at
    /// their next look.
    halt: AtomicBool,
    deadline: Option<Instant>,
    interval: usize,
    /// The mesh's counts and the targets when the call started.
    start: (usize, usize),
    targets: usize,
}

impl<'p> Shared<'p> {
    fn steward<'s, 'w, 'b, 'a>(&'s self, w: &Work, watch: Option<&'w mut Watch<'b, 'a>>) -> BlockSteward<'s, 'w, 'b, 'a>
    where
        'p: 's,
    {
        BlockSteward {
            plan: self.plan,
            id: w.block.id(),
            room: w.room,
            halt: &self.halt,
            deadline: self.deadline,
            interval: self.interval,
            countdown: self.interval,
            watch,
            start: self.start,
        }
    }
}

/// Gives each block to a thread, the largest first to the least loaded:
/// lists of work per thread (thread 0 is the caller's).
fn assign(mut work: Vec<Work>, threads: usize) -> Vec<Vec<Work>> {
    let busy = work.iter().filter(|w| !w.targets.is_empty()).count();
    let threads = threads.clamp(1, busy.max(1));
    work.sort_by_key(|w| (std::cmp::Reverse(w.targets.len()), w.block.id()));
    let mut lists: Vec<Vec<Work>> = (0..threads).map(|_| Vec::new()).collect();
    let mut load = vec![0usize; threads];
    for w in work {
        let k = (0..threads).min_by_key(|&k| (load[k], k)).unwrap_or(0);
        load[k] += w.targets.len();
        lists[k].push(w);
    }
    lists
}

/// Refines the lists: list 0 on the caller's thread with its watch, the
/// others on scoped threads. A list whose thread cannot start is refined on
/// the caller's: the same blocks, so the same arrays.
fn run_threads(lists: Vec<Vec<Work>>, watch: &mut Watch, shared: &Shared) -> Vec<(usize, BlockOutput, Tally)> {
    let slots: Vec<Mutex<Vec<Work>>> = lists.into_iter().map(Mutex::new).collect();
    let take = |k: usize| std::mem::take(&mut *slots[k].lock().unwrap_or_else(|e| e.into_inner()));
    std::thread::scope(|scope| {
        let mut handles = Vec::new();
        let mut left = Vec::new();
        for k in 1..slots.len() {
            let builder = std::thread::Builder::new().name(format!("lepp-block-{k}"));
            match builder.spawn_scoped(scope, move || refine_list(take(k), None, shared)) {
                Ok(h) => handles.push(h),
                Err(_) => left.push(k),
            }
        }
        let mut out = refine_list(take(0), Some(watch), shared);
        for k in left {
            out.extend(refine_list(take(k), None, shared));
        }
        for h in handles {
            match h.join() {
                Ok(r) => out.extend(r),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        out
    })
}

/// Refines each block of a list in turn.
fn refine_list(list: Vec<Work>, mut watch: Option<&mut Watch>, shared: &Shared) -> Vec<(usize, BlockOutput, Tally)> {
    let mut run = Run { targets: shared.targets, ..Run::default() };
    let mut stopped = false;
    list.into_iter()
        .map(|mut w| {
            // Once the call is stopped, the blocks left make nothing.
            let tally = if stopped || shared.halt.load(Ordering::Relaxed) {
                Tally { halted: true, ..Tally::default() }
            } else {
                let mut s = shared.steward(&w, watch.as_deref_mut());
                refine_block(&mut w.block, &w.targets, &mut s, &mut run)
            };
            stopped |= tally.halted || tally.stop.is_some();
            (w.block.id(), w.block.into_output(), tally)
        })
        .collect()
}

/// Phase 1 for one block: its targets in order, each to its end or until
/// its Lepp leaves the block.
fn refine_block(block: &mut Block, targets: &[u32], s: &mut BlockSteward, run: &mut Run) -> Tally {
    let mut tally = Tally::default();
    run.max_depth = 0;
    for &t in targets {
        if !block.is_marked(t) {
            continue; // split indirectly already
        }
        run.lepp_star = 0;
        let done = refine_target(block, t, run, s);
        // Splits made before a Lepp stopped are kept, and counted.
        tally.first_splits += run.lepp_star;
        match done {
            Ok(()) => {
                tally.processed += 1;
                run.processed += 1;
            }
            Err(Pause::Defer) => {}
            Err(Pause::Halt) => {
                tally.halted = true;
                break;
            }
            Err(Pause::Stop(stop)) => {
                tally.stop = Some(stop);
                break;
            }
        }
    }
    tally.max_depth = run.max_depth;
    tally
}
