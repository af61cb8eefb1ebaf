//! Lepp-Delaunay quality refinement (thesis §3.3; Algorithms 3.4, 3.5,
//! 5.1, 5.2 and the centroid variant of §3.3.7).
//!
//! Targets are triangles whose smallest angle is below θ or whose area is
//! above the global or regional bound. For each target still present: if its
//! longest or midsize edge is constrained, that edge's midpoint is inserted;
//! otherwise, while it is present, the terminal edge of its Lepp is found and
//! the point chosen by the selected strategy is inserted (constrained
//! Delaunay insertion, [`crate::delaunay`]). Triangles created by an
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

use crate::budget::{Budget, Progress, Stop, Watch};
use crate::delaunay::Inserter;
use crate::error::MeshError;
use crate::geometry::{
    angles, cos_angle, dist2, edges_by_length, exact_angles, length, min_angle, pow2, scale_of, shape_lengths2,
    shorter_than, signed_area, EDGE_CORNERS, SQUARES_MAX, SQUARES_MIN,
};
use crate::mesh::{lepp_step, LeppStep, Mesh, MAX_ENTITIES, NONE};
use crate::predicates::midpoint;
use std::collections::{BinaryHeap, HashMap};

/// Input angle (degrees) below which termination is not proven (§5.6.3: two
/// adjoining constrained edges of equal length must meet at ≥ 33.56°).
pub const PROVABLE_INPUT_ANGLE_DEG: f64 = 33.56;
/// Smallest angle (degrees) above which longest-edge bisection of an obtuse
/// terminal triangle can reproduce its shape (Theorem 3.14).
const CYCLE_ANGLE_DEG: f64 = 22.24;
/// Angles within this many degrees below θ count as θ: a triangle at exactly
/// θ (30-60-90 at θ = 30) must not be refined forever by rounding.
const ANGLE_SLACK_DEG: f64 = 1e-9;
/// Insertions for one target before it is set aside (never reached in
/// practice: each Lepp step shortens the path).
const MAX_STEPS_PER_TARGET: usize = 10_000;

/// Point selection for the terminal edge of a Lepp.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Strategy {
    /// Algorithm 5.1: a constrained midsize edge of a terminal triangle is
    /// split when that triangle is bad or the terminal midpoint lies within
    /// |c|/(2√3) of its midpoint. Non-cycle rule (§3.3.5): when one of the
    /// terminal pair is bad, obtuse and has its smallest angle above 22.24°,
    /// the centroid of the pair is inserted instead of the terminal midpoint
    /// (the thesis's midsize-edge bisection does not stop these cycles above
    /// 30°, see [`Strategy::Original`]). Works above θ = 30°.
    #[default]
    Improved,
    /// Algorithm 3.5: a constrained midsize edge is split when bisecting the
    /// terminal triangle would make an angle below 30°. Non-cycle rule as in
    /// the thesis (§3.3.5, Fig. 3.16): the cycle-prone terminal triangle is
    /// bisected by its midsize edge. Midpoints only; stops on the edge floor
    /// above θ ≈ 32°.
    Original,
    /// Rivara–Calderon: the centroid of the terminal pair (midpoint for a
    /// constrained or boundary terminal edge; constrained midsize edges as in
    /// Algorithm 5.1). The closest to Triangle (off-centres) on random point
    /// sets at 30° (1.28-1.29x its vertices, against 1.40x for
    /// [`Strategy::Improved`]; bench/meshing); on the graded and area-bounded
    /// inputs the improved strategy inserts about as few or fewer. Of the
    /// points tried (area centroid of the quadrilateral, the average of its
    /// four corners, the mean of the two triangles' centroids, the midpoint
    /// when the target is or is not in the terminal pair) the area centroid
    /// inserts the fewest on the random inputs.
    Centroid,
}

/// What [`Mesh::refine_quality`] aims for, and its limits. `None` switches a
/// criterion or limit off (or, for the vertex budget, picks the default).
///
/// ```
/// use lepp::{QualityParams, Strategy};
/// let params = QualityParams { min_angle_deg: Some(30.0), max_area: Some(0.01), ..QualityParams::default() };
/// assert_eq!(params.strategy, Strategy::Improved);
/// assert_eq!(QualityParams::default().min_angle_deg, Some(20.0));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct QualityParams {
    /// θ in degrees, in [0, 60): triangles with a smaller angle are refined.
    /// `None` (or 0): no angle criterion.
    pub min_angle_deg: Option<f64>,
    /// Global area bound, positive and finite; `None`: none. Region bounds of
    /// the mesh apply too.
    pub max_area: Option<f64>,
    pub strategy: Strategy,
    /// Algorithm 5.2: process targets with a constrained edge first.
    pub constrained_first: bool,
    /// Budget of new vertices; `None`: the default of [`QualityParams::budget`].
    pub max_new_vertices: Option<u64>,
    /// Floor on edge length for angle-driven refinement, as a fraction in
    /// [0, 1) of the input's feature scale: the shortest edge at the start, or
    /// the shortest distance from a vertex to a constrained edge of its
    /// triangle, or the side of the smallest area bound, whichever is least.
    /// `None` (or 0): no floor. Theory (Thm 5.30) keeps edges above 1/√3 of
    /// the shortest input distance for θ ≤ 25.66°; the default 1/8 is meant
    /// to stop only the cascades at small input angles.
    pub min_edge_fraction: Option<f64>,
}

impl Default for QualityParams {
    fn default() -> Self {
        QualityParams {
            min_angle_deg: Some(20.0),
            max_area: None,
            strategy: Strategy::Improved,
            constrained_first: true,
            max_new_vertices: None,
            min_edge_fraction: Some(0.125),
        }
    }
}

impl QualityParams {
    fn check(&self) -> Result<(), MeshError> {
        let bad = |name, value, expected| Err(MeshError::BadParameter { name, value, expected });
        if !(0.0..60.0).contains(&self.theta_deg()) {
            return bad("min_angle_deg", self.theta_deg(), "0 <= value < 60");
        }
        if let Some(a) = self.max_area.filter(|a| !(a.is_finite() && *a > 0.0)) {
            return bad("max_area", a, "a positive finite number (None: no bound)");
        }
        if !(0.0..1.0).contains(&self.edge_fraction()) {
            return bad("min_edge_fraction", self.edge_fraction(), "0 <= value < 1");
        }
        Ok(())
    }

    /// θ in degrees, 0 without an angle criterion.
    fn theta_deg(&self) -> f64 {
        self.min_angle_deg.unwrap_or(0.0)
    }

    fn edge_fraction(&self) -> f64 {
        self.min_edge_fraction.unwrap_or(0.0)
    }

    /// The vertex budget for `mesh`: `max_new_vertices`, or by default
    /// 1,000,000 + 10 per existing vertex + 4 per unit of Σ area/bound (the
    /// area criteria need about half a vertex per unit), capped by the index
    /// limit.
    pub fn budget(&self, mesh: &Mesh) -> u64 {
        let cap = (MAX_ENTITIES / 2 - mesh.num_vertices().min(MAX_ENTITIES / 2)) as u64;
        if let Some(n) = self.max_new_vertices {
            return n.min(cap);
        }
        let crit = Criteria::new(self, mesh, None);
        let load: f64 = (0..mesh.num_triangles() as u32)
            .map(|t| {
                let b = crit.area_bound(mesh.triangle_marker(t));
                if b.is_finite() {
                    signed_area(&mesh.points(t)) / b
                } else {
                    0.0
                }
            })
            .sum();
        let default = 1_000_000.0 + 10.0 * mesh.num_vertices() as f64 + 4.0 * load;
        (default.min(cap as f64)) as u64
    }
}

/// What one [`Mesh::refine_quality`] call did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QualityStats {
    /// Bad triangles at the start (after the initial flips).
    pub targets: usize,
    /// Targets (initial or created on the way) still present when their turn came.
    pub processed: usize,
    /// Points inserted at the midpoint of a Lepp's terminal edge.
    pub terminal_midpoints: usize,
    /// Points inserted at the midpoint of a constrained edge instead: a
    /// target's own constrained longest or midsize edge (Alg. 3.4 line 5) or a
    /// terminal triangle's constrained midsize edge (Alg. 3.5 / 5.1).
    pub constrained_midpoints: usize,
    /// Points inserted at the midpoint of an obtuse terminal triangle's
    /// midsize edge to break the similarity cycle of Theorem 3.14 (§3.3.5;
    /// original strategy).
    pub midsize_midpoints: usize,
    /// Centroids of terminal pairs inserted (centroid strategy; the
    /// non-cycle rule of the improved strategy).
    pub centroids: usize,
    /// Edge flips, the initial pass included.
    pub flips: usize,
    /// Edges marked constrained at the start because they are boundary edges,
    /// carry a non-zero marker or separate regions (0 on a PSLG mesh).
    pub newly_constrained_edges: usize,
    /// Smallest input angle between two constrained edges (degrees; 180 if none).
    pub min_input_angle_deg: f64,
    /// Input corners below max(θ, 33.56°), where termination is not proven.
    pub small_input_angles: usize,
    /// Smallest and largest angle of the result (degrees).
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    /// Triangles still failing a criterion at the end.
    pub bad_left: usize,
    /// Of those, triangles left alone because of a small input angle.
    pub bad_at_input_corners: usize,
    /// Targets set aside because the edge to split was below the floor.
    pub set_aside_at_floor: usize,
    /// Targets set aside because the point could not be inserted in floating
    /// point, or after too many steps.
    pub set_aside_other: usize,
    /// Why the run ended: [`Stop::Finished`] when it ran out of targets
    /// (whether or not bad triangles are left), or the limit that stopped it
    /// ([`Stop::SizeLimit`]: the budget of new vertices, or the vertex or
    /// triangle limit of a [`Budget`]).
    pub stop: Stop,
}

impl QualityStats {
    /// No triangle is left bad (whether the run ended by itself or on a limit).
    pub fn is_complete(&self) -> bool {
        self.bad_left == 0
    }

    /// All points inserted.
    pub fn new_vertices(&self) -> usize {
        self.terminal_midpoints + self.constrained_midpoints + self.midsize_midpoints + self.centroids
    }
}

/// A caller's own refinement criterion: called with a triangle's corners
/// (counter-clockwise) and its region marker, true means "refine it". It
/// acts like an area bound (a size function, say): no edge floor applies.
pub type Criterion<'u> = &'u dyn Fn(&[[f64; 2]; 3], i32) -> bool;

/// The badness tests.
struct Criteria<'u> {
    /// cos θ (slack included), or 2 when there is no angle criterion.
    cos_theta: f64,
    max_area: f64,
    regions: Vec<(i32, f64)>,
    user: Option<Criterion<'u>>,
    /// No area bound anywhere and no caller's criterion: `area_bad` is false
    /// without measuring (the common case, on every triangle an insertion touches).
    no_size: bool,
}

impl<'u> Criteria<'u> {
    fn new(p: &QualityParams, mesh: &Mesh, user: Option<Criterion<'u>>) -> Self {
        let theta = p.theta_deg();
        let cos_theta = if theta > 0.0 { (theta - ANGLE_SLACK_DEG).to_radians().cos() } else { 2.0 };
        let max_area = p.max_area.unwrap_or(f64::INFINITY);
        let regions = mesh.region_areas().to_vec();
        // Region bounds are only ever stored when positive (set_region_max_area).
        let no_size = max_area == f64::INFINITY && regions.is_empty() && user.is_none();
        Criteria { cos_theta, max_area, regions, user, no_size }
    }

    fn area_bound(&self, region: i32) -> f64 {
        match self.regions.binary_search_by_key(&region, |r| r.0) {
            Ok(k) => self.regions[k].1.min(self.max_area),
            Err(_) => self.max_area,
        }
    }

    /// Smallest angle below θ, by the law of cosines at the corner opposite
    /// the shortest edge (a measurement; no atan needed).
    #[inline]
    fn angle_bad(&self, p: &[[f64; 2]; 3]) -> bool {
        if self.cos_theta > 1.0 {
            return false;
        }
        let (x, y, z) = (dist2(p[1], p[2]), dist2(p[2], p[0]), dist2(p[0], p[1]));
        // The shortest edge a; b and c the other two, in any order (no sort:
        // this runs on every triangle an insertion touches).
        let (a2, b2, c2) = if x <= y && x <= z {
            (x, y, z)
        } else if y <= z {
            (y, x, z)
        } else {
            (z, x, y)
        };
        if b2 < SQUARES_MIN {
            return self.angle_bad_tiny(p);
        }
        // cos_angle(a2, b2, c2) > cos θ, without the division.
        b2 + c2 - a2 > 2.0 * self.cos_theta * (b2.sqrt() * c2.sqrt())
    }

    /// [`Criteria::angle_bad`] of a triangle so small that its squared
    /// lengths lose digits to underflow: on a similar one of size about 1.
    #[cold]
    fn angle_bad_tiny(&self, p: &[[f64; 2]; 3]) -> bool {
        let mut l = shape_lengths2(p);
        l.sort_unstable_by(f64::total_cmp);
        l[1] + l[2] - l[0] > 2.0 * self.cos_theta * (l[1].sqrt() * l[2].sqrt())
    }

    /// Too large: above the area bound, or refused by the caller's criterion.
    #[inline]
    fn area_bad(&self, p: &[[f64; 2]; 3], region: i32) -> bool {
        if self.no_size {
            return false;
        }
        signed_area(p) > self.area_bound(region) || self.user.is_some_and(|f| f(p, region))
    }
}

/// A target: the triangle index and its corners, so an entry whose index now
/// holds another triangle is recognised and skipped (Triangle's trick).
#[derive(Clone, Copy)]
struct Entry {
    t: u32,
    v: [u32; 3],
}

/// The point to insert next.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Choice {
    /// Midpoint of edge `e` of triangle `t`, by the rule named.
    Mid { t: u32, e: usize, rule: Rule },
    /// Centroid of `t` and its neighbour across `e`.
    Centroid { t: u32, e: usize },
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Rule {
    Terminal,
    Constrained,
    Midsize,
}

/// State of one refine_quality call.
struct Refiner<'b, 'a> {
    watch: Watch<'b, 'a>,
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

/// Input corners: where constrained edges meet at small angles.
struct Corners {
    /// Vertices present at the start.
    n0: u32,
    /// Per vertex present at the start: smallest angle between consecutive
    /// constrained edges around it (radians; π when none).
    angle: Vec<f64>,
    /// Corners below this (radians) get the small-corner rule.
    small: f64,
    /// Per vertex inserted since: the original constrained edge it lies on.
    on_edge: Vec<[u32; 2]>,
    /// Input vertex -> small-corner apexes it is joined to by an original constrained edge.
    apex_of: HashMap<u32, Vec<u32>>,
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
        let mut r = Refiner::new(self, params, Watch::new(budget), criterion);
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

    /// Theorem 3.14's configuration: one of the terminal pair `ti`, `tj`
    /// (unconstrained terminal edge) is obtuse, below θ, with smallest angle
    /// above 22.24°. Bisecting its longest edge keeps its smallest angle in
    /// a child whose longest edge is the old midsize edge; once that edge is
    /// terminal the next bisection reproduces the triangle at half the size
    /// (§3.3.5; above θ = 30° the same holds for smallest angles in (30°, θ),
    /// the theorem's 30° is only the thesis's θ). Returns the triangle and
    /// its midsize edge. Not used by the centroid strategy (its point is not
    /// a bisection), nor for θ ≤ 22.24°, where the cycle cannot arise.
    fn cycle_triangle(&self, ti: u32, ei: usize, params: &QualityParams, crit: &Criteria) -> Option<(u32, usize)> {
        if params.strategy == Strategy::Centroid || params.theta_deg() <= CYCLE_ANGLE_DEG {
            return None;
        }
        if self.is_constrained(ti, ei) {
            return None;
        }
        let tj = self.neighbor(ti, ei);
        [ti, tj].into_iter().filter(|&t| t != NONE).find_map(|t| {
            let p = self.points(t);
            if !crit.angle_bad(&p) {
                return None;
            }
            // By the law of cosines on the squared lengths: obtuse, and the
            // smallest angle above 22.24° (no trigonometry on this hot path).
            let [l, mid, short] = edges_by_length(&p);
            let len2 = shape_lengths2(&p);
            let (a2, b2, c2) = (len2[short], len2[mid], len2[l]);
            let obtuse = c2 > a2 + b2;
            let cos_min = cos_angle(a2, b2, c2);
            let risky = obtuse
                && cos_min < CYCLE_ANGLE_DEG.to_radians().cos()
                && self.neighbor(t, mid) != NONE
                && !self.is_constrained(t, mid);
            risky.then_some((t, mid))
        })
    }

    /// Point selection for terminal triangle `ti` with terminal edge `ei`
    /// (Algorithms 3.5 and 5.1; centroid variant).
    fn select(&self, ti: u32, ei: usize, params: &QualityParams, crit: &Criteria) -> Choice {
        let terminal = Choice::Mid { t: ti, e: ei, rule: Rule::Terminal };
        let tj = self.neighbor(ti, ei);
        if self.is_constrained(ti, ei) {
            return terminal;
        }
        for tk in [ti, tj] {
            if tk == NONE {
                break;
            }
            let p = self.points(tk);
            let [l, c, _] = edges_by_length(&p);
            if !self.is_constrained(tk, c) {
                continue;
            }
            let split_c = Choice::Mid { t: tk, e: c, rule: Rule::Constrained };
            match params.strategy {
                Strategy::Original => {
                    if bisection_min_angle(&p, l) < 30f64.to_radians() {
                        return split_c;
                    }
                }
                Strategy::Improved | Strategy::Centroid => {
                    let (mc, ml) = (edge_midpoint(&p, c), edge_midpoint(&p, l));
                    let len_c = length(p[EDGE_CORNERS[c][0]], p[EDGE_CORNERS[c][1]]);
                    let near = length(mc, ml) < len_c / (2.0 * 3f64.sqrt());
                    let bad = crit.angle_bad(&p) || crit.area_bad(&p, self.triangle_marker(tk));
                    return if bad || near { split_c } else { self.non_constrained_choice(ti, ei, params) };
                }
            }
        }
        self.non_constrained_choice(ti, ei, params)
    }

    fn non_constrained_choice(&self, ti: u32, ei: usize, params: &QualityParams) -> Choice {
        let tj = self.neighbor(ti, ei);
        if params.strategy == Strategy::Centroid && tj != NONE {
            Choice::Centroid { t: ti, e: ei }
        } else {
            Choice::Mid { t: ti, e: ei, rule: Rule::Terminal }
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

/// The smallest and the largest angle of a mesh, the trigonometry only where
/// it is needed (see `finish_quality`).
struct Extremes {
    /// The largest cosine of a smallest angle and its triangle; the
    /// smallest cosine of a largest angle and its triangle (among the
    /// triangles the cosines measure well).
    lo: (f64, u32),
    hi: (f64, u32),
    /// The smallest and largest angles of the triangles measured by atan2
    /// (radians).
    measured: [f64; 2],
}

/// cos 0.81°: smallest angles with a larger cosine (and largest ones with a
/// cosine below its negative) are measured by atan2.
const NEEDLE_COS: f64 = 0.9999;
/// 2^-40: a triangle whose shortest edge squared is below this times its
/// longest squared is measured by atan2 too: the law of cosines subtracts
/// squares and loses the digits its largest angle depends on.
const NEEDLE_RATIO2: f64 = 9.094947017729282e-13;

impl Default for Extremes {
    fn default() -> Self {
        Extremes { lo: (f64::NEG_INFINITY, NONE), hi: (f64::INFINITY, NONE), measured: [f64::INFINITY, 0.0] }
    }
}

impl Extremes {
    #[inline]
    fn add(&mut self, t: u32, p: &[[f64; 2]; 3]) {
        let mut l = shape_lengths2(p);
        l.sort_unstable_by(f64::total_cmp);
        let (cos_min, cos_max) = (cos_angle(l[0], l[1], l[2]), cos_angle(l[2], l[0], l[1]));
        // Negated comparisons: a NaN cosine is measured too.
        if !(cos_min < NEEDLE_COS && cos_max > -NEEDLE_COS && l[0] >= NEEDLE_RATIO2 * l[2]) {
            let a = exact_angles(p);
            self.measured[0] = self.measured[0].min(a[0].min(a[1]).min(a[2]));
            self.measured[1] = self.measured[1].max(a[0].max(a[1]).max(a[2]));
            return;
        }
        if cos_min > self.lo.0 {
            self.lo = (cos_min, t);
        }
        if cos_max < self.hi.0 {
            self.hi = (cos_max, t);
        }
    }

    /// The smallest and the largest angle (radians; 0 for an empty mesh).
    fn angles(&self, mesh: &Mesh) -> [f64; 2] {
        let of = |t: u32| angles(&mesh.points(t));
        let mut min = self.measured[0];
        let mut max = self.measured[1];
        if self.lo.1 != NONE {
            let a = of(self.lo.1);
            min = min.min(a[0].min(a[1]).min(a[2]));
        }
        if self.hi.1 != NONE {
            let a = of(self.hi.1);
            max = max.max(a[0].max(a[1]).max(a[2]));
        }
        [if min == f64::INFINITY { 0.0 } else { min }, max]
    }
}

impl<'b, 'a> Refiner<'b, 'a> {
    fn new(mesh: &Mesh, params: &QualityParams, watch: Watch<'b, 'a>, user: Option<Criterion<'b>>) -> Self {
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
        self.watch.room(mesh, 2, 1)?;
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

impl Corners {
    fn new(mesh: &Mesh, theta: f64) -> Corners {
        let n0 = mesh.num_vertices() as u32;
        let mut angle = vec![std::f64::consts::PI; n0 as usize];
        for t in 0..mesh.num_triangles() as u32 {
            for k in 0..3 {
                // A sector starts where the edge (v, next corner) is constrained.
                if mesh.is_constrained(t, (k + 2) % 3) {
                    let v = mesh.triangle(t)[k] as usize;
                    angle[v] = angle[v].min(sector_angle(mesh, t, k));
                }
            }
        }
        let mut c = Corners { n0, angle, small: theta, on_edge: Vec::new(), apex_of: HashMap::new() };
        for t in 0..mesh.num_triangles() as u32 {
            for i in 0..3 {
                let n = mesh.neighbor(t, i);
                if !mesh.is_constrained(t, i) || (n != NONE && n < t) {
                    continue;
                }
                let v = mesh.triangle(t);
                let (a, b) = (v[EDGE_CORNERS[i][0]], v[EDGE_CORNERS[i][1]]);
                for (x, y) in [(a, b), (b, a)] {
                    if c.is_small(x) {
                        c.apex_of.entry(y).or_default().push(x);
                    }
                }
            }
        }
        c
    }

    fn is_small(&self, v: u32) -> bool {
        v < self.n0 && self.angle[v as usize] < self.small
    }

    /// Number of sectors between constrained edges narrower than `bound`.
    fn count_below(&self, mesh: &Mesh, bound: f64) -> usize {
        let mut n = 0;
        for t in 0..mesh.num_triangles() as u32 {
            for k in 0..3 {
                if mesh.is_constrained(t, (k + 2) % 3) && sector_angle(mesh, t, k) < bound {
                    n += 1;
                }
            }
        }
        n
    }

    /// The endpoints of the original constrained edge containing edge `ends`.
    fn original_edge(&self, ends: [u32; 2]) -> [u32; 2] {
        for &x in &ends {
            if x >= self.n0 {
                return self.on_edge[(x - self.n0) as usize];
            }
        }
        ends
    }

    /// Whether vertex `p` lies on a constrained edge from apex `z` (or is `z`).
    fn attached(&self, p: u32, z: u32) -> bool {
        p == z
            || if p >= self.n0 {
                self.on_edge[(p - self.n0) as usize].contains(&z)
            } else {
                self.apex_of.get(&p).is_some_and(|a| a.contains(&z))
            }
    }

    /// An angle-only target that refinement cannot or must not improve: its
    /// small angle is an input corner (both edges there constrained), or its
    /// shortest (unconstrained) edge joins two segments that meet at a small
    /// input angle.
    fn hopeless(&self, mesh: &Mesh, t: u32, [l, mid, short]: [usize; 3]) -> bool {
        if mesh.is_constrained(t, l) && mesh.is_constrained(t, mid) {
            return true;
        }
        if mesh.is_constrained(t, short) {
            return false;
        }
        let v = mesh.triangle(t);
        let (p, q) = (v[EDGE_CORNERS[short][0]], v[EDGE_CORNERS[short][1]]);
        let apexes: Vec<u32> = if p >= self.n0 {
            self.on_edge[(p - self.n0) as usize].to_vec()
        } else {
            self.apex_of.get(&p).cloned().unwrap_or_default()
        };
        apexes.into_iter().any(|z| z != NONE && self.is_small(z) && z != q && self.attached(q, z))
    }
}

/// The smallest length the input asks for, a stand-in for the smallest local
/// feature size: the shortest edge at the start (two input points) or the
/// shortest distance from a vertex to a constrained edge of its triangle (a
/// point near a segment), or the side of the smallest area bound.
///
/// Squares are compared where they are exact to rounding; a triangle so
/// small (or large) that they are not is measured scaled by a power of two
/// (the result is then the same at every scale).
fn feature_scale(mesh: &Mesh, crit: &Criteria) -> f64 {
    let (mut h2, mut h_scaled) = (f64::INFINITY, f64::INFINITY);
    for t in 0..mesh.num_triangles() as u32 {
        let p = mesh.points(t);
        let constrained = [0, 1, 2].map(|i| mesh.is_constrained(t, i));
        match triangle_feature2(&p, constrained) {
            Some(f2) => h2 = h2.min(f2),
            None => h_scaled = h_scaled.min(scaled_feature(&p, constrained)),
        }
    }
    let smallest_bound = crit.regions.iter().map(|r| r.1).fold(crit.max_area, f64::min);
    h2.sqrt().min(h_scaled).min(smallest_bound.sqrt())
}

/// The squared feature size of one triangle (its shortest edge, or a
/// vertex's distance to a constrained edge), or `None` when its squares
/// are not exact to rounding.
#[inline]
fn triangle_feature2(p: &[[f64; 2]; 3], constrained: [bool; 3]) -> Option<f64> {
    let area2 = 2.0 * signed_area(p);
    let mut h2 = f64::INFINITY;
    for (i, c) in EDGE_CORNERS.iter().enumerate() {
        let len2 = dist2(p[c[0]], p[c[1]]);
        if !(SQUARES_MIN..=SQUARES_MAX).contains(&len2) {
            return None;
        }
        h2 = h2.min(len2);
        if constrained[i] {
            let d2 = area2 * area2 / len2;
            if d2.is_nan() || d2 < SQUARES_MIN {
                return None;
            }
            h2 = h2.min(d2);
        }
    }
    Some(h2)
}

/// [`triangle_feature2`]'s size (not squared) for a triangle whose squares
/// underflow or overflow: the same formulas on the triangle scaled by a
/// power of two to size about 1, scaled back.
#[cold]
fn scaled_feature(p: &[[f64; 2]; 3], constrained: [bool; 3]) -> f64 {
    // The very differences the ordinary formulas take, scaled exactly.
    let diff = |a: [f64; 2], b: [f64; 2]| [b[0] - a[0], b[1] - a[1]];
    let (u, v) = (diff(p[0], p[1]), diff(p[0], p[2]));
    let edges = EDGE_CORNERS.map(|c| diff(p[c[0]], p[c[1]]));
    let ([s1, s2], k) = scale_of(edges.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs())));
    let scale = |d: [f64; 2]| d.map(|c| c * s1 * s2);
    let (u, v) = (scale(u), scale(v));
    // 2 * signed_area, with its operations.
    let area2 = 2.0 * (0.5 * (u[0] * v[1] - v[0] * u[1]));
    let mut h2 = f64::INFINITY;
    for (i, e) in edges.into_iter().enumerate() {
        let e = scale(e);
        let len2 = e[0] * e[0] + e[1] * e[1];
        h2 = h2.min(len2);
        if constrained[i] {
            h2 = h2.min(area2 * area2 / len2);
        }
    }
    h2.sqrt() * pow2(k)
}

/// The angle at corner `k` of `t` swept counter-clockwise from the
/// constrained edge (v, next corner) to the next constrained edge.
fn sector_angle(mesh: &Mesh, t: u32, k: usize) -> f64 {
    let v = mesh.triangle(t)[k];
    let (mut t, mut k) = (t, k);
    let mut total = 0.0;
    for _ in 0..mesh.num_triangles() {
        total += crate::geometry::angles(&mesh.points(t))[k];
        let out = (k + 1) % 3;
        let n = mesh.neighbor(t, out);
        if mesh.is_constrained(t, out) || n == NONE {
            break;
        }
        t = n;
        k = mesh.triangle(t).iter().position(|&x| x == v).unwrap_or(0);
    }
    total
}

fn edge_midpoint(p: &[[f64; 2]; 3], e: usize) -> [f64; 2] {
    midpoint(p[EDGE_CORNERS[e][0]], p[EDGE_CORNERS[e][1]])
}

/// Smallest angle of the two children of bisecting `p` across edge `l`.
fn bisection_min_angle(p: &[[f64; 2]; 3], l: usize) -> f64 {
    let (c, a, b) = (p[l], p[EDGE_CORNERS[l][0]], p[EDGE_CORNERS[l][1]]);
    let m = midpoint(a, b);
    min_angle(&[c, a, m]).min(min_angle(&[c, m, b]))
}

/// The signed areas of `p` and `q`, with the operations of `signed_area`,
/// on their differences scaled by one power of two to size about 1.
#[cold]
fn scaled_areas(p: &[[f64; 2]; 3], q: &[[f64; 2]; 3]) -> [f64; 2] {
    let diffs = |t: &[[f64; 2]; 3]| [1, 2].map(|i| [t[i][0] - t[0][0], t[i][1] - t[0][1]]);
    let (dp, dq) = (diffs(p), diffs(q));
    let ([s1, s2], _) = scale_of(dp.iter().chain(&dq).flatten().fold(0.0f64, |m, c| m.max(c.abs())));
    [dp, dq].map(|[u, v]| {
        let (u, v) = (u.map(|c| c * s1 * s2), v.map(|c| c * s1 * s2));
        0.5 * (u[0] * v[1] - v[0] * u[1])
    })
}

/// Area centroid of the union of two triangles.
fn pair_centroid(p: &[[f64; 2]; 3], q: &[[f64; 2]; 3]) -> [f64; 2] {
    let (mut ap, mut aq) = (signed_area(p), signed_area(q));
    if (ap + aq).is_nan() || ap + aq < SQUARES_MIN {
        // Areas that lose digits to underflow: only their ratio matters,
        // so take them from both triangles scaled by one power of two.
        [ap, aq] = scaled_areas(p, q);
    }
    let c = |t: &[[f64; 2]; 3], k: usize| (t[0][k] + t[1][k] + t[2][k]) / 3.0;
    // Weights first: area times coordinate overflows above about 1e100.
    let (wp, wq) = (ap / (ap + aq), aq / (ap + aq));
    [wp * c(p, 0) + wq * c(q, 0), wp * c(p, 1) + wq * c(q, 1)]
}
