//! Lepp-Delaunay quality refinement (thesis §3.3; Algorithms 3.4, 3.5,
//! 5.1, 5.2 and the centroid variant of §3.3.7).
//!
//! Targets are triangles whose smallest angle is below θ or whose area is
//! above the global or regional bound. For each target still present: if its
//! longest or midsize edge is constrained, that edge's midpoint is inserted;
//! otherwise, while it is present, the terminal edge of its Lepp is found and
//! the point chosen by the selected strategy is inserted (constrained
//! Delaunay insertion, [`crate::meshing::insertion`]). Triangles created by an
//! insertion that are bad become targets themselves (Alg. 3.4, line 13).
//!
//! Order (Alg. 5.2, §5.6.2): targets with a constrained edge come first; for
//! the midpoint strategies at θ ≤ 30° those are taken worst smallest angle
//! first (a priority queue; measured to save points at graded corners and
//! along segments), otherwise, and for the rest, last pushed first.
//!
//! Similarity cycles (§3.3.5, Thm 3.14): longest-edge bisection of an
//! obtuse terminal triangle keeps its smallest angle in a child, which can
//! repeat at ever smaller scale. The Lepp is recomputed after every
//! insertion, and when one of the terminal pair is such a triangle (bad,
//! obtuse, smallest angle above 22.24°) the improved strategy inserts the
//! centroid of the pair instead of the terminal midpoint; the original
//! strategy bisects that triangle by its midsize edge as in Fig. 3.16.
//!
//! Termination whatever the input (§5.6.3): a target whose small angle is an
//! input corner (its two edges at that corner both constrained) cannot be
//! improved and is left alone; so is a target whose shortest edge joins two
//! segments meeting at an input angle below θ (the cascade Ruppert-type
//! methods suffer there; Shewchuk's rule). Angle-only targets never split an
//! edge shorter than twice the floor (`min_edge_fraction` times the shortest
//! edge at the start). A vertex budget stops the run; either way the mesh is
//! valid and the statistics say what is left.

mod choice;
mod corners;
mod criteria;
mod params;
mod stats;

use choice::{pair_centroid, Choice, Rule};
use corners::Corners;
pub use criteria::Criterion;
use criteria::{feature_scale, Criteria};
pub use params::{QualityParams, Strategy, PROVABLE_INPUT_ANGLE_DEG};
use stats::Extremes;
pub use stats::QualityStats;

use crate::budget::{Budget, BudgetTracker, Progress, Stop};
use crate::error::MeshError;
use crate::geometry::{edges_by_length, shape_lengths2, shorter_than, EDGE_CORNERS};
use crate::mesh::{lepp_step, LeppStep, Mesh, NONE};
use crate::meshing::insertion::Inserter;
use crate::predicates::midpoint;
use std::collections::BinaryHeap;

/// Insertions for one target before it is set aside (never reached in
/// practice: each Lepp step shortens the path).
const MAX_STEPS_PER_TARGET: usize = 10_000;

/// A target: the triangle index and its corners, so an entry whose index now
/// holds another triangle is recognised and skipped (Triangle's trick).
#[derive(Clone, Copy)]
struct Entry {
    t: u32,
    v: [u32; 3],
}

/// State of one refine_quality call.
struct Refiner<'b, 'a> {
    watch: BudgetTracker<'b, 'a>,
    params: QualityParams,
    crit: Criteria<'b>,
    ins: Inserter,
    stats: QualityStats,
    /// Targets with a constrained edge (popped first under Alg. 5.2), the rest.
    /// `cons` is a stack, or with `worst_first` the store `cons_heap` indexes.
    cons: Vec<Entry>,
    free: Vec<Entry>,
    /// Constrained targets by the cosine of their smallest angle (worst
    /// first; ties: the latest first) and their index in `cons`.
    cons_heap: BinaryHeap<(u64, u32)>,
    /// Alg. 5.2's constrained targets are processed worst-first (midpoint
    /// strategies; see [`Refiner::new`]).
    worst_first: bool,
    budget: u64,
    inserted: u64,
    /// Angle-only targets never split an edge with a squared length below this: (2 * floor)².
    split_floor: f64,
    corners: Corners,
    stopped: bool,
}

impl Mesh {
    /// Lepp-Delaunay quality refinement (see the module documentation).
    ///
    /// Works on any mesh: first every boundary edge, every edge with a
    /// non-zero marker and every edge between triangles of different markers
    /// is made constrained (a PSLG mesh has these already), then unconstrained
    /// edges are flipped until the mesh is constrained Delaunay. Pending marks
    /// are dropped. Markers and regions are kept; the result can be marked and
    /// refined by Lepp-Bisection. Parents: flips make "the input triangle
    /// containing this one" meaningless, so afterwards every triangle is its
    /// own parent and every vertex its own (as after construction).
    ///
    /// `budget` adds limits (time, size, progress, cancel) on top of the
    /// vertex budget of `params`; a limit stops the run between two
    /// insertions. Stopping on a limit is not an error: the mesh is valid,
    /// `stop` says which limit it was, and the stats say whether bad
    /// triangles are left (`is_complete()`). [`MeshError::Internal`] (a
    /// bound on the initial flips that only a bug in lepp can reach) leaves
    /// the mesh valid but possibly changed.
    ///
    /// `criterion`, when given, also marks a triangle for refinement when it
    /// says so (a size function, a quality measure of one's own). Such
    /// triangles are refined like those above an area bound: the vertex
    /// budget, not the edge floor, bounds the run, so a criterion that never
    /// says "enough" ends on the budget. The floor of the angle criterion
    /// stays relative to the input's features: lower `min_edge_fraction` when
    /// the criterion asks for edges far shorter.
    ///
    /// ```
    /// use lepp::{Mesh, QualityParams};
    /// let mut mesh = Mesh::from_triangles(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], &[[0, 1, 2]])?;
    /// let params = QualityParams { min_angle_deg: Some(30.0), max_area: Some(0.01), ..QualityParams::default() };
    /// let stats = mesh.refine_quality(&params, None, None)?;
    /// assert!(stats.is_complete() && mesh.num_triangles() >= 50);
    /// # Ok::<(), lepp::MeshError>(())
    /// ```
    pub fn refine_quality(
        &mut self,
        params: &QualityParams,
        budget: Option<&mut Budget>,
        criterion: Option<Criterion>,
    ) -> Result<QualityStats, MeshError> {
        let mut unlimited = Budget::default();
        let budget = budget.unwrap_or(&mut unlimited);
        params.check()?;
        self.clear_marks();
        let newly = self.constrain_features();
        let flips = self.make_delaunay()?;
        let mut r = Refiner::new(self, params, BudgetTracker::new(budget), criterion);
        r.stats.newly_constrained_edges = newly;
        r.stats.flips = flips;
        for t in (0..self.num_triangles() as u32).rev() {
            if self.is_bad(t, &r.crit) {
                r.push(self, t);
            }
        }
        r.stats.targets = r.cons.len() + r.free.len();
        while let Some(e) = r.pop() {
            if r.stopped {
                break;
            }
            if self.triangle(e.t) == e.v {
                r.stats.processed += 1;
                self.process(e.t, &mut r);
            }
        }
        r.stats.flips += r.ins.flips;
        self.finish_quality(&mut r);
        Ok(r.stats)
    }

    /// Constrains boundary edges, edges with a marker and edges between
    /// regions; returns how many were not constrained yet.
    fn constrain_features(&mut self) -> usize {
        let mut count = 0;
        for t in 0..self.num_triangles() as u32 {
            for i in 0..3 {
                let n = self.neighbor(t, i);
                let feature =
                    n == NONE || self.edge_markers(t)[i] != 0 || self.triangle_marker(n) != self.triangle_marker(t);
                if feature && !self.is_constrained(t, i) {
                    // Both sides at once: the other side is then not counted again.
                    self.set_constrained(t, i, true);
                    count += 1;
                }
            }
        }
        count
    }

    fn is_bad(&self, t: u32, crit: &Criteria) -> bool {
        let p = self.points(t);
        crit.angle_bad(&p) || crit.area_bad(&p, self.triangle_marker(t))
    }

    /// Algorithm 3.4, lines 4-12, for one target.
    fn process(&mut self, t: u32, r: &mut Refiner) {
        let p = self.points(t);
        let angle_bad = r.crit.angle_bad(&p);
        let angle_only = angle_bad && !r.crit.area_bad(&p, self.triangle_marker(t));
        let [l, mid, short] = edges_by_length(&p);
        if angle_only && r.corners.hopeless(self, t, [l, mid, short]) {
            return;
        }
        for e in [l, mid] {
            if self.is_constrained(t, e) {
                self.apply(Choice::Mid { t, e, rule: Rule::Constrained }, angle_only, r);
                return;
            }
        }
        let v = self.triangle(t);
        let mut steps = 0;
        while self.triangle(t) == v && !r.stopped && steps < MAX_STEPS_PER_TARGET {
            steps += 1;
            let (ti, ei) = self.lepp_terminal(t);
            let choice = match self.cycle_triangle(ti, ei, &r.params, &r.crit) {
                Some((tc, ec)) if r.params.strategy == Strategy::Original => {
                    Choice::Mid { t: tc, e: ec, rule: Rule::Midsize }
                }
                Some(_) => Choice::Centroid { t: ti, e: ei },
                None => self.select(ti, ei, &r.params, &r.crit),
            };
            if !self.apply(choice, angle_only, r) {
                return; // refused (floor, geometry, budget): set the target aside
            }
        }
        if steps == MAX_STEPS_PER_TARGET {
            r.stats.set_aside_other += 1;
        }
    }

    /// The terminal triangle at the end of Lepp(t) and its terminal edge.
    fn lepp_terminal(&mut self, t: u32) -> (u32, usize) {
        let mut u = t;
        loop {
            match lepp_step(&mut *self, u) {
                LeppStep::Terminal { e, .. } => return (u, e),
                LeppStep::Next(v) => u = v,
            }
        }
    }

    /// Inserts the chosen point and queues the bad triangles it creates.
    /// False when refused: budget spent, below the floor (angle-only
    /// targets), or geometrically impossible in floating point.
    fn apply(&mut self, choice: Choice, angle_only: bool, r: &mut Refiner) -> bool {
        if let Err(stop) = r.may_insert(self) {
            r.stopped = true;
            r.stats.stop = stop;
            return false;
        }
        // Any insertion adds one vertex and at most two triangles.
        self.make_room(2, 1, &r.watch);
        let (m, on_edge) = match choice {
            Choice::Mid { t, e, rule } => {
                let p = self.points(t);
                let (a, b) = (p[EDGE_CORNERS[e][0]], p[EDGE_CORNERS[e][1]]);
                if angle_only && shorter_than([b[0] - a[0], b[1] - a[1]], r.split_floor) {
                    r.stats.set_aside_at_floor += 1;
                    return false;
                }
                let tri = self.triangle(t);
                let ends = [tri[EDGE_CORNERS[e][0]], tri[EDGE_CORNERS[e][1]]];
                let on_edge = if self.is_constrained(t, e) { r.corners.original_edge(ends) } else { [NONE; 2] };
                let Some(m) = self.insert_on_edge(t, e, midpoint(a, b), &mut r.ins) else {
                    r.stats.set_aside_other += 1;
                    return false;
                };
                match rule {
                    Rule::Terminal => r.stats.terminal_midpoints += 1,
                    Rule::Constrained => r.stats.constrained_midpoints += 1,
                    Rule::Midsize => r.stats.midsize_midpoints += 1,
                }
                (m, on_edge)
            }
            Choice::Centroid { t, e } => {
                let u = self.neighbor(t, e);
                let (p, q) = (self.points(t), self.points(u));
                let c = pair_centroid(&p, &q);
                let half = 0.5 * r.split_floor;
                if angle_only && p.iter().chain(&q).any(|&x| shorter_than([c[0] - x[0], c[1] - x[1]], half)) {
                    r.stats.set_aside_at_floor += 1;
                    return false;
                }
                let Some(m) = self.insert_in_pair(t, e, c, &mut r.ins) else {
                    r.stats.set_aside_other += 1;
                    return false;
                };
                r.stats.centroids += 1;
                (m, [NONE; 2])
            }
        };
        r.inserted += 1;
        r.corners.on_edge.push(on_edge);
        let mut changed = std::mem::take(&mut r.ins.changed);
        changed.sort_unstable();
        changed.dedup();
        for &x in &changed {
            if self.triangle(x).contains(&m) && self.is_bad(x, &r.crit) {
                r.push(self, x);
            }
        }
        r.ins.changed = changed;
        true
    }

    /// Final statistics; bookkeeping reset (see [`Mesh::refine_quality`]).
    fn finish_quality(&mut self, r: &mut Refiner) {
        self.start_refinement();
        // Flips cannot be undone: this mesh is the coarsest from now on.
        self.reset_history();
        // The extreme angles: by the cosines of the smallest and largest
        // angles (law of cosines) where those tell angles apart, by the
        // angles themselves (atan2) for needles and flat triangles, whose
        // cosines round to +-1 (an angle below 0.8° is below any other).
        let mut extremes = Extremes::default();
        for t in 0..self.num_triangles() as u32 {
            let p = self.points(t);
            extremes.add(t, &p);
            if self.is_bad(t, &r.crit) {
                r.stats.bad_left += 1;
                let angle_only = r.crit.angle_bad(&p) && !r.crit.area_bad(&p, self.triangle_marker(t));
                if angle_only && r.corners.hopeless(self, t, edges_by_length(&p)) {
                    r.stats.bad_at_input_corners += 1;
                }
            }
        }
        let [min, max] = extremes.angles(self);
        r.stats.min_angle_deg = min.to_degrees();
        r.stats.max_angle_deg = max.to_degrees();
    }
}

impl<'b, 'a> Refiner<'b, 'a> {
    fn new(mesh: &Mesh, params: &QualityParams, watch: BudgetTracker<'b, 'a>, user: Option<Criterion<'b>>) -> Self {
        let crit = Criteria::new(params, mesh, user);
        let floor = params.edge_fraction() * feature_scale(mesh, &crit);
        let corners = Corners::new(mesh, params.theta_deg().to_radians());
        let min_input = corners.angle.iter().copied().fold(std::f64::consts::PI, f64::min);
        let bound = params.theta_deg().max(PROVABLE_INPUT_ANGLE_DEG).to_radians();
        let stats = QualityStats {
            min_input_angle_deg: min_input.to_degrees(),
            small_input_angles: corners.count_below(mesh, bound),
            ..QualityStats::default()
        };
        Refiner {
            watch,
            budget: params.budget(mesh),
            params: params.clone(),
            crit,
            ins: Inserter::default(),
            stats,
            cons: Vec::new(),
            free: Vec::new(),
            cons_heap: BinaryHeap::new(),
            // Worst-first among the constrained targets saves points at
            // graded corners and along segments for the midpoint strategies
            // at θ <= 30°; above 30°, and for centroids, it costs points
            // (docs/design-measurements.md).
            worst_first: params.constrained_first
                && params.strategy != Strategy::Centroid
                && params.theta_deg() <= 30.0,
            inserted: 0,
            split_floor: 2.0 * floor,
            corners,
            stopped: false,
        }
    }

    /// Whether the budgets allow one more insertion (one vertex, at most two
    /// triangles); reads the clock and asks the callback now and then.
    fn may_insert(&mut self, mesh: &Mesh) -> Result<(), Stop> {
        if self.inserted >= self.budget {
            return Err(Stop::SizeLimit);
        }
        self.watch.room(mesh.counts(), 2, 1)?;
        let (targets, processed) = (self.stats.targets, self.stats.processed);
        self.watch.tick(|| Progress {
            targets,
            processed,
            vertices: mesh.num_vertices(),
            triangles: mesh.num_triangles(),
            ..Progress::default()
        })
    }

    fn push(&mut self, mesh: &Mesh, t: u32) {
        let e = Entry { t, v: mesh.triangle(t) };
        if !(self.params.constrained_first && mesh.has_constrained_edge(t)) {
            self.free.push(e);
            return;
        }
        if self.worst_first {
            let p = mesh.points(t);
            let mut l = shape_lengths2(&p);
            l.sort_unstable_by(f64::total_cmp);
            // cos of the smallest angle, shifted to [1, 3] so that the bits order like the values.
            let key = 2.0 + (l[1] + l[2] - l[0]) / (2.0 * (l[1].sqrt() * l[2].sqrt()));
            self.cons_heap.push((key.to_bits(), self.cons.len() as u32));
        }
        self.cons.push(e);
    }

    fn pop(&mut self) -> Option<Entry> {
        if self.worst_first {
            if let Some((_, i)) = self.cons_heap.pop() {
                return Some(self.cons[i as usize]);
            }
            self.cons.clear();
            return self.free.pop();
        }
        self.cons.pop().or_else(|| self.free.pop())
    }
}
