//! Lepp-Bisection (thesis §3.2.2, Algorithm 3.3, its practical form).
//!
//! For each target still present, a stack follows the longest-edge propagating
//! path Lepp(t) until the top of the stack is terminal; the terminal pair (or
//! the single terminal triangle on the boundary) is bisected by the midpoint of
//! its terminal edge, the top is popped, and the walk continues from the
//! triangle below until the target itself has been bisected. Every step keeps
//! the mesh conforming; no hanging node ever exists.
//!
//! Bisection of `t(c, a, b)` across its longest edge `ab` with midpoint `m`:
//!
//! ```text
//!            c                      c
//!           /|\                    /|\
//!          / | \                  / | \
//!         /  |  \       t keeps  /t |t2\  t2 is appended
//!        a---m---b     (c, a, m)a---m---b (c, m, b)
//! ```

mod blocks;

use crate::budget::{Budget, BudgetTracker, Progress, Stop};
use crate::geometry;
use crate::geometry::EDGE_CORNERS;
use crate::mesh::{lepp_step, lepp_step_within, split_terminal, LeppStep, Mesh, TriangleStore};
use crate::predicates::{midpoint, orient2d};
use crate::quality::{mesh_quality, MeshQuality};

/// What one refine call did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RefineStats {
    /// Distinct marked triangles at the start of the call.
    pub targets: usize,
    /// Targets still present when their turn came (the others were split
    /// indirectly, on an earlier target's path, and count as refined).
    pub processed: usize,
    /// Triangles bisected; equals the number of new triangles.
    pub bisections: usize,
    /// Vertices inserted (one per terminal edge split).
    pub new_vertices: usize,
    /// Mean over processed targets of |Lepp\*(t)|: triangles of the mesh as it
    /// was at the start of the call that were bisected while refining `t`,
    /// `t` included (Def. 4.11).
    pub avg_lepp_star: f64,
    /// Longest propagating path seen (stack depth).
    pub max_lepp_length: usize,
    /// Why the call ended: [`Stop::Finished`], a limit of the budget, the 2^31 - 1
    /// index limit, or an edge too short to split in floating point.
    pub stop: Stop,
}

impl RefineStats {
    /// The call ran to the end (`stop` is [`Stop::Finished`]). When not, the
    /// mesh is conforming all the same and the unprocessed marks stay pending.
    pub fn is_complete(&self) -> bool {
        self.stop == Stop::Finished
    }
}

/// Refinement statistics with the mesh quality before and after.
#[derive(Clone, Debug, PartialEq)]
pub struct RefineReport {
    pub stats: RefineStats,
    pub before: MeshStatistics,
    pub after: MeshStatistics,
}

/// Mesh-level statistics of ch. 4: quality plus the terminal ratio.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshStatistics {
    pub quality: MeshQuality,
    /// R_T: terminal triangles / triangles.
    pub terminal_ratio: f64,
    /// R_QE: quasi-equilateral triangles / triangles.
    pub quasi_equilateral_ratio: f64,
}

impl Mesh {
    /// A triangle is terminal when its longest edge is a terminal edge: on the
    /// boundary, or the longest edge of the neighbour across it too (Def. 3.5).
    pub fn is_terminal(&self, t: u32) -> bool {
        matches!(lepp_step(self, t), LeppStep::Terminal { .. })
    }

    /// The longest-edge propagating path Lepp(t) (Def. 3.6), from `t` to the
    /// terminal triangle(s), both terminal triangles included.
    pub fn lepp(&self, t: u32) -> Vec<u32> {
        let mut path = vec![t];
        loop {
            let u = *path.last().unwrap_or(&t);
            match lepp_step(self, u) {
                LeppStep::Terminal { pair, .. } => {
                    path.extend(pair.map(|(v, _)| v));
                    return path;
                }
                LeppStep::Next(v) => path.push(v),
            }
        }
    }

    /// Mesh statistics: quality measures, R_T and R_QE. O(n).
    pub fn statistics(&self) -> MeshStatistics {
        let quality = mesh_quality(self);
        let n = self.num_triangles().max(1) as f64;
        let terminal = (0..self.num_triangles() as u32).filter(|&t| self.is_terminal(t)).count();
        MeshStatistics {
            terminal_ratio: terminal as f64 / n,
            quasi_equilateral_ratio: quality.quasi_equilateral as f64 / n,
            quality,
        }
    }

    /// Refines every marked triangle by Lepp-Bisection and consumes the marks.
    /// Cost is proportional to the marked and new triangles, not to the mesh.
    /// Parents (see [`Mesh::triangle_parent`], [`Mesh::vertex_parents`]) are
    /// relative to the mesh before this call.
    pub fn refine(&mut self) -> RefineStats {
        self.refine_within(&mut Budget::default())
    }

    /// [`Mesh::refine`] within a budget. When a limit stops it, the mesh is
    /// conforming (it stops between two terminal bisections), the marks not
    /// yet refined stay pending, and `stop` says which limit it was.
    ///
    /// From 16384 marks on, the call runs in blocks of
    /// the plane, on the threads [`Mesh::set_num_threads`] allows: the same
    /// mesh, numbered block by block, and the same arrays for every thread
    /// count. With threads, the progress callback is called on the calling
    /// thread, every `progress_interval` of its own insertions (the counts
    /// it is told are the mesh's at the start plus the insertions of that
    /// thread's blocks); the time limit is checked on every thread.
    pub fn refine_within(&mut self, budget: &mut Budget) -> RefineStats {
        let marks = self.take_sorted_marks();
        let mut watch = BudgetTracker::new(budget);
        self.start_refinement();
        self.reserve_for(marks.len(), &watch);
        // Blocks when the call is large and its budget is not expected to
        // bind: a tight size limit is spent best (and stops exactly) serially.
        let (room, _) = watch.headroom(self.counts());
        let stats = if marks.len() >= self.threading.block_min_marks && room >= self.estimated_growth(marks.len()) {
            self.refine_in_blocks(&marks, &mut watch)
        } else {
            self.refine_serially(&marks, &mut watch)
        };
        self.reset_coarsen_maps();
        stats
    }

    /// [`Mesh::refine`] as one serial loop over the targets, however many:
    /// the reference the blocks of a large call are checked against (the
    /// same mesh, numbered in another order).
    #[cfg(any(test, feature = "fixtures"))]
    pub fn refine_serial_reference(&mut self) -> RefineStats {
        let marks = self.take_sorted_marks();
        let mut budget = Budget::default();
        let mut watch = BudgetTracker::new(&mut budget);
        self.start_refinement();
        self.reserve_for(marks.len(), &watch);
        let stats = self.refine_serially(&marks, &mut watch);
        self.reset_coarsen_maps();
        stats
    }

    /// Algorithm 3.3 for each of `marks` in turn, on the caller's thread.
    fn refine_serially(&mut self, marks: &[u32], watch: &mut BudgetTracker) -> RefineStats {
        let mut run = RefineScratch { targets: marks.len(), ..RefineScratch::default() };
        let mut stats = RefineStats { targets: marks.len(), ..RefineStats::default() };
        let mut lepp_star_total = 0usize;
        for (k, &t) in marks.iter().enumerate() {
            if !self.is_marked(t) {
                continue; // split indirectly already
            }
            run.processed += 1;
            run.lepp_star = 0;
            if let Err(stop) = self.refine_target(t, &mut run, watch) {
                stats.stop = stop;
                let left = marks[k..].iter().copied().filter(|&u| self.is_marked(u)).collect();
                self.restore_marks(left);
                break;
            }
            lepp_star_total += run.lepp_star;
        }
        // A target stopped half-way is not counted as processed.
        stats.processed = run.processed - usize::from(!stats.is_complete());
        stats.bisections = self.num_triangles() - self.previous_num_triangles();
        stats.new_vertices = self.num_vertices() - self.previous_num_vertices();
        stats.max_lepp_length = run.max_depth;
        if stats.processed > 0 {
            stats.avg_lepp_star = lepp_star_total as f64 / stats.processed as f64;
        }
        stats
    }

    /// [`Mesh::refine`] with the mesh statistics before and after (O(n) more).
    pub fn refine_with_report(&mut self) -> RefineReport {
        let before = self.statistics();
        let stats = self.refine();
        RefineReport { stats, before, after: self.statistics() }
    }

    /// The pending marks, taken (their flags stay set until each is
    /// refined), in the canonical order of [`Mesh::sort_marks`].
    pub(crate) fn take_sorted_marks(&mut self) -> Vec<u32> {
        let mut marks = self.take_marks();
        self.sort_marks(&mut marks);
        marks
    }

    /// Puts the marks in an order that depends only on the mesh and the set
    /// of marks, not on the order they were given in, so the output arrays
    /// (not just the mesh) are the same for any order of the same marks:
    /// index order without duplicates (many marks: a scan of the MARKED
    /// flags; few: a sort), then, from [`SPATIAL_ORDER_MIN`] marks on, cell
    /// by cell (see [`Mesh::order_by_cells`]).
    fn sort_marks(&self, marks: &mut Vec<u32>) {
        if marks.len() > self.num_triangles() / 8 {
            marks.clear();
            marks.extend((0..self.num_triangles() as u32).filter(|&t| self.is_marked(t)));
        } else {
            marks.sort_unstable();
            marks.dedup();
        }
        if marks.len() >= SPATIAL_ORDER_MIN {
            self.order_by_cells(marks);
        }
    }

    /// Reorders `marks` (in index order) cell by cell (see
    /// [`geometry::snake_sort`], by each triangle's first corner).
    /// Consecutive targets are then neighbours in the plane, so their Lepps
    /// reuse cache lines instead of jumping across a mesh stored in its
    /// generator's order. The scratch memory (about 9 bytes per mark) is
    /// freed before the arrays grow for the refinement. The grid is laid on
    /// the box of every 16th mark's corner (corners outside it fall into the
    /// edge cells): a pass through every corner for the box costs more cache
    /// misses than it saves (docs/design-measurements.md).
    fn order_by_cells(&self, marks: &mut Vec<u32>) {
        let at = |t: u32| self.vertex(self.triangle(t)[0]);
        let bbox = geometry::bounding_box(marks.iter().step_by(16).map(|&t| at(t)));
        if marks.len() < self.num_vertices() {
            return geometry::snake_sort(marks, at, bbox);
        }
        // As many marks as vertices or more: each vertex's cell once, in the
        // vertices' order, then a lookup in that small array per mark, the
        // same keys for less (250k marks: 4.1 ms instead of 6.6).
        let (cells, cell) = geometry::snake_cells(marks.len(), bbox);
        let vertex_cell: Vec<u32> = self.vertices().iter().map(|&p| cell(p)).collect();
        let keys: Vec<u32> = marks.iter().map(|&t| vertex_cell[self.triangle(t)[0] as usize]).collect();
        drop(vertex_cell);
        geometry::sort_by_cells(marks, &keys, cells * cells);
    }

    /// Grows the arrays once, to about what `targets` need, instead of
    /// doubling: keeps the peak memory near the need, and a second growth
    /// (a copy of every array) rare. The new triangles per target fall from
    /// about 3 for sparse marks (far apart, sharing no Lepp) to 1.4 when all
    /// are marked; half as many new vertices (docs/design-measurements.md).
    /// A small call that must grow them grows them by an eighth of the
    /// mesh: a run of small calls (refinement toward a point) then copies
    /// the arrays once in a while, not on every call.
    pub(crate) fn reserve_for(&mut self, targets: usize, watch: &BudgetTracker) {
        let tris = self.estimated_growth(targets);
        // Never past the budget's limits: memory stays bounded by the budget.
        let (room_t, room_v) = watch.headroom(self.counts());
        let (tris, verts) = (tris.min(room_t), tris.div_ceil(2).min(room_v));
        let (len_t, len_v) = self.counts();
        self.reserve_amortized([tris, verts], [(len_t / 8).min(room_t), (len_v / 8).min(room_v)]);
    }

    /// About how many triangles refining `targets` marks makes (see
    /// [`Mesh::reserve_for`]).
    fn estimated_growth(&self, targets: usize) -> usize {
        (targets as f64 * self.growth_per_mark(targets)) as usize
    }

    /// New triangles per target when a call refines `targets` marks: about
    /// 3 for sparse marks (far apart, sharing no Lepp), 1.45 when all are
    /// marked (docs/design-measurements.md).
    fn growth_per_mark(&self, targets: usize) -> f64 {
        let density = (targets as f64 / self.num_triangles().max(1) as f64).min(1.0);
        1.45 + 1.6 * (1.0 - density)
    }

    /// Algorithm 3.3 for one target; `Err` says why it had to stop early.
    pub(crate) fn refine_target(
        &mut self,
        t: u32,
        run: &mut RefineScratch,
        watch: &mut BudgetTracker,
    ) -> Result<(), Stop> {
        refine_target(self, t, run, watch)
    }

    /// Both children of splitting `t`'s edge `e` at `p` are counter-clockwise
    /// (see [`clean_split`]).
    pub(crate) fn splits_cleanly(&self, t: u32, e: usize, p: [f64; 2]) -> bool {
        let (c, a, b) = self.corners(t, e);
        clean_split(self.vertex(c), self.vertex(a), self.vertex(b), p)
    }
}

/// What Algorithm 3.3 asks of where it runs, besides the records: whether
/// the walk may go on to a triangle, and the budget's say before each split.
/// The whole mesh always may; a block refined on a thread (mesh/block_copy.rs)
/// may not reach past its own triangles.
pub(crate) trait WalkGuard<R: TriangleStore> {
    /// Why a walk ends early.
    type Interrupt;
    /// The walk may visit `t` next.
    fn reach(&self, t: u32) -> Result<(), Self::Interrupt>;
    /// The split of `u`'s edge `e` (and of the pair's) may be made: the
    /// triangles it changes are the storage's, the budget has room, and the
    /// arrays have room for the new triangles and the vertex.
    fn before_split(
        &mut self,
        r: &mut R,
        u: u32,
        e: usize,
        pair: Option<(u32, usize)>,
        run: &RefineScratch,
    ) -> Result<(), Self::Interrupt>;
    /// The halt of an edge too short to split.
    fn precision(&self) -> Self::Interrupt;
}

impl WalkGuard<Mesh> for BudgetTracker<'_, '_> {
    type Interrupt = Stop;
    #[inline]
    fn reach(&self, _: u32) -> Result<(), Stop> {
        Ok(())
    }
    #[inline]
    fn before_split(
        &mut self,
        m: &mut Mesh,
        _: u32,
        _: usize,
        pair: Option<(u32, usize)>,
        run: &RefineScratch,
    ) -> Result<(), Stop> {
        let new_triangles = if pair.is_some() { 2 } else { 1 };
        self.room(m.counts(), new_triangles, 1)?;
        self.tick(|| run.progress(m))?;
        m.make_room(new_triangles, 1, self);
        Ok(())
    }
    fn precision(&self) -> Stop {
        Stop::Precision
    }
}

/// Algorithm 3.3 for one target: follows Lepp(t) on a stack and bisects
/// each terminal pair on top until `t` itself is bisected.
#[inline]
pub(crate) fn refine_target<R: TriangleStore, S: WalkGuard<R>>(
    r: &mut R,
    t: u32,
    run: &mut RefineScratch,
    s: &mut S,
) -> Result<(), S::Interrupt> {
    run.stack.clear();
    run.stack.push(t);
    while let Some(&u) = run.stack.last() {
        run.max_depth = run.max_depth.max(run.stack.len());
        match lepp_step_within(&mut *r, u, |v| s.reach(v))? {
            LeppStep::Terminal { e, pair } => {
                bisect_terminal(r, u, e, pair, run, s)?;
                run.stack.pop();
            }
            LeppStep::Next(v) => run.stack.push(v),
        }
    }
    Ok(())
}

/// Bisects `u` across its local edge `e` and, for an interior terminal
/// edge, `v` across its local edge `f` (the same edge), by one midpoint.
/// Refuses (records untouched) when the guard says no or the midpoint
/// cannot split the edge in floating point.
#[inline]
fn bisect_terminal<R: TriangleStore, S: WalkGuard<R>>(
    r: &mut R,
    u: u32,
    e: usize,
    pair: Option<(u32, usize)>,
    run: &mut RefineScratch,
    s: &mut S,
) -> Result<(), S::Interrupt> {
    s.before_split(r, u, e, pair, run)?;
    // Corners are loaded once here and handed to the splits.
    let corners = r.corners_of(u);
    let (c, a, b) = (corners[e], corners[EDGE_CORNERS[e][0]], corners[EDGE_CORNERS[e][1]]);
    let [pc, pa, pb] = [c, a, b].map(|i| r.point(i));
    let p = midpoint(pa, pb);
    if !clean_split(pc, pa, pb, p) {
        return Err(s.precision());
    }
    let pd = match pair {
        Some((v, f)) => {
            let pd = r.point(r.corners_of(v)[f]);
            if !clean_split(pd, pb, pa, p) {
                return Err(s.precision());
            }
            pd
        }
        None => pc,
    };
    let m = r.append_vertex(p, [a, b], u);
    run.lepp_star += split_terminal(r, u, e, pair, m, [pc, pa, pb, p], pd).first_splits;
    Ok(())
}

/// Both children of splitting `t(c, a, b)` at the rounded midpoint `p` of
/// `ab` are counter-clockwise: false only for edges a few ulps long. The
/// rounded midpoint is within `eps * M` of the true one (`M` the largest
/// coordinate magnitude), which moves a child's orientation by at most about
/// `3 eps M^2`; so a parent whose naive orientation clears `256 eps M^2` (far
/// above its rounding error) has valid children, and only flatter ones need
/// the exact test. Near 0 rounding is absolute, not relative (subnormal
/// products and midpoints are off by up to 2^-1075): the second term of the
/// bound covers that, `(M + 1) 2^-1070`.
#[inline(always)]
fn clean_split(c: [f64; 2], a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    let naive = (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
    // The sum of magnitudes bounds `M` from above: a stricter test, and cheaper.
    let m = a[0].abs() + a[1].abs() + b[0].abs() + b[1].abs() + c[0].abs() + c[1].abs();
    naive > 256.0 * f64::EPSILON * m * m + (m + 1.0) * SUBNORMAL_SLACK
        || (orient2d(c, a, p) > 0.0 && orient2d(c, p, b) > 0.0)
}

/// 2^-1070: 32 times the largest absolute rounding error near 0.
const SUBNORMAL_SLACK: f64 = 16.0 * 5e-324;

/// From this many marks on, targets are processed cell by cell rather than
/// in index order (below it the bucketing costs more than it saves).
const SPATIAL_ORDER_MIN: usize = 4096;

/// Scratch state of one refine call.
pub(crate) struct RefineScratch {
    stack: Vec<u32>,
    /// Targets of the call, and how many have been started.
    targets: usize,
    processed: usize,
    lepp_star: usize,
    max_depth: usize,
}

impl Default for RefineScratch {
    fn default() -> RefineScratch {
        // Room for a long Lepp at once: growing the stack by doubling cost
        // small calls more than the walk (about 450 instructions a call).
        RefineScratch { stack: Vec::with_capacity(32), targets: 0, processed: 0, lepp_star: 0, max_depth: 0 }
    }
}

impl RefineScratch {
    fn progress(&self, mesh: &Mesh) -> Progress {
        Progress {
            targets: self.targets,
            processed: self.processed.saturating_sub(1),
            vertices: mesh.num_vertices(),
            triangles: mesh.num_triangles(),
            ..Progress::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_triangles() -> Mesh {
        let v = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]];
        Mesh::from_triangles(v, &[[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn terminal_pair_is_split_once() {
        let mut m = two_triangles();
        m.mark(&[0]).unwrap();
        let s = m.refine();
        m.verify().unwrap();
        assert_eq!(s.new_vertices, 1);
        assert_eq!(m.num_triangles(), 4);
        assert_eq!(m.vertices()[4], [1.0, 0.5]);
        assert_eq!(m.vertex_parents(4), [0, 2]);
        assert_eq!(s.avg_lepp_star, 2.0);
    }

    #[test]
    fn constrained_edges_stay_constrained_in_halves() {
        let mut m = two_triangles();
        // The diagonal (0, 2) is the terminal edge: constrain it and one boundary edge.
        m.set_constrained(0, 1, true);
        m.set_constrained(0, 2, true);
        m.mark_all();
        m.refine();
        m.verify().unwrap();
        let mut constrained = 0;
        for t in 0..m.num_triangles() as u32 {
            let p = m.points(t);
            for i in 0..3 {
                let [a, b] = [p[EDGE_CORNERS[i][0]], p[EDGE_CORNERS[i][1]]];
                let on_diagonal = (a[0] - 2.0 * a[1]).abs() < 1e-12 && (b[0] - 2.0 * b[1]).abs() < 1e-12;
                let on_bottom = a[1] == 0.0 && b[1] == 0.0;
                assert_eq!(m.is_constrained(t, i), on_diagonal || on_bottom, "triangle {t} edge {i}");
                constrained += usize::from(m.is_constrained(t, i));
            }
        }
        assert!(constrained >= 4);
    }

    #[test]
    fn boundary_terminal_edge() {
        let v = vec![[0.0, 0.0], [4.0, 0.0], [1.0, 1.0], [0.0, 2.0]];
        let mut m = Mesh::from_triangles(v, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        m.mark(&[1]).unwrap();
        let s = m.refine();
        m.verify().unwrap();
        assert!(s.is_complete());
        assert!(m.num_triangles() >= 3);
    }
}
