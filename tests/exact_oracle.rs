//! Property tests against an exact oracle (tests/oracle: big-integer
//! orient2d, incircle and exactly-derived angles over the f64s' dyadic
//! values), independent of the library's predicates and arithmetic.
//!
//! After every entry point — `Mesh::from_triangles`, `Mesh::from_pslg` /
//! `from_pslg_with_report`, `Mesh::refine` after marks, `Mesh::coarsen`,
//! `Mesh::refine_quality` — on random and adversarial inputs spread over the
//! whole accepted range (coordinates up to 1e150, a span of at least 1e-140,
//! PSLG coordinates within 2^342 of the largest): every triangle
//! counter-clockwise by the exact orient2d; the CDT (and the quality mesh)
//! constrained Delaunay by the exact incircle; the input points kept bit for
//! bit; validation (zero area, clockwise, crossing segments, a point on a
//! segment) agreeing with the exact signs; the statistics equal to what the
//! mesh shows; the same triangles for the input times 2^k.
//!
//! Angles (the statistics, the half-angle bound) are measured by the oracle
//! from the exact cross and dot products of each corner (see
//! `oracle::angle`): a few ulps of relative error at every scale, where the
//! library's own measurements (squared lengths, law of cosines) underflow
//! for small triangles. A triangle is "below θ" for `refine_quality` when
//! its smallest angle is below θ - 1e-9° (the library's documented slack,
//! `ANGLE_SLACK_DEG`); angles within 1e-11° of that cut count either way.
//!
//! Calls that hang on today's code (the reproducers of the exact-predicates
//! work) run in child processes that are killed after a time limit
//! (`oracle::isolate`), and the property tests on multi-scale inputs use
//! proptest's own per-case timeout (forked cases), so a hang is a failure,
//! never a stuck run.

mod oracle;

use lepp::generate::{self, Rng};
use lepp::{Mesh, MeshError, Pslg, PslgError, QualityParams, QualityStats};
use oracle::isolate::{assert_all_pass, run_isolated};
use oracle::Ext;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use std::time::Duration;

/// Debug builds (plain `cargo test`) are about ten times slower: their
/// time limits are ten times longer and their property tests run an
/// eighth of the cases. The suite runs in release.
const SLOW: u32 = if cfg!(debug_assertions) { 10 } else { 1 };
/// Time a single fixed case may take in a child before it counts as hung:
/// each takes milliseconds; the limits are generous so that a loaded
/// machine (CI runs other work beside) does not count as a hang.
const CASE_LIMIT: Duration = Duration::from_secs(20 * SLOW as u64);
/// The same for the heavier cases (refinements of the reproducers, up to
/// 160,000 triangles measured by the oracle; children run side by side).
const HEAVY_CASE_LIMIT: Duration = Duration::from_secs(60 * SLOW as u64);
/// The per-case limit of the property tests (ms), forked by proptest.
const PROP_TIMEOUT_MS: u32 = 30_000 * SLOW;

// ------------------------------------------------------------------ helpers

fn fail(msg: impl Into<String>) -> TestCaseError {
    TestCaseError::fail(msg.into())
}

/// `x * 2^k`, exact while the result stays a normal number (two steps:
/// 2^k alone may not be representable).
fn times_pow2(x: f64, k: i32) -> f64 {
    x * 2f64.powi(k / 2) * 2f64.powi(k - k / 2)
}

fn scaled(points: &[[f64; 2]], k: i32) -> Vec<[f64; 2]> {
    points.iter().map(|p| p.map(|c| times_pow2(c, k))).collect()
}

/// The scale by 2^k lost no bit of any coordinate (scaling back gives it).
fn scale_is_exact(points: &[[f64; 2]], k: i32) -> bool {
    scaled(points, k)
        .iter()
        .zip(points)
        .all(|(q, p)| (0..2).all(|i| q[i].is_finite() && times_pow2(q[i], -k).to_bits() == p[i].to_bits()))
}

fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// `±(1 + frac) * 2^e` for a normal exponent `e`.
fn dyadic(frac_bits: u64, e: i32, negative: bool) -> f64 {
    assert!((-1022..=1023).contains(&e), "{e}");
    let bits = ((e + 1023) as u64) << 52 | (frac_bits & ((1u64 << 52) - 1)) | (u64::from(negative) << 63);
    f64::from_bits(bits)
}

/// The binary exponent of a nonzero finite x: 2^e <= |x| < 2^(e+1).
fn exponent(x: f64) -> i32 {
    let (m, e) = oracle::decompose(x);
    e + 63 - m.unsigned_abs().leading_zeros() as i32
}

/// The accepted range of a PSLG's points (include/lepp.h,
/// LEPP_ERR_COORDINATE_RANGE): magnitudes up to 1e150, a span of at least
/// 1e-140, every nonzero coordinate within 2^342 of the largest (the span
/// with a 1 % margin: the library measures it in f64).
fn pslg_range_ok(points: &[[f64; 2]]) -> bool {
    let all: Vec<f64> = points.iter().flatten().copied().filter(|&c| c != 0.0).collect();
    if all.is_empty() {
        return false;
    }
    let big = all.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let small = all.iter().fold(f64::INFINITY, |m, c| m.min(c.abs()));
    let span = |i: usize| {
        let lo = points.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
        let hi = points.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max);
        hi - lo
    };
    big <= 1e150 && span(0).max(span(1)) >= 1.01e-140 && exponent(big) - exponent(small) <= 342
}

/// The range of k for which `points * 2^k` stays in the accepted range.
fn scale_range(points: &[[f64; 2]]) -> (i32, i32) {
    let big = points.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    let span = |i: usize| {
        let lo = points.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
        let hi = points.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max);
        hi - lo
    };
    let extent = span(0).max(span(1));
    let hi = (1e150f64.log2() - big.log2()).floor() as i32 - 1;
    let lo = (1e-140f64.log2() - extent.log2()).ceil() as i32 + 1;
    (lo, hi)
}

/// Normalizes -0.0 to 0.0 and drops exact duplicates (keeping the first).
fn dedup_points(points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for p in points {
        let p = p.map(|c| c + 0.0);
        if !out.contains(&p) {
            out.push(p);
        }
    }
    out
}

fn all_collinear(points: &[[f64; 2]]) -> bool {
    oracle::hull_boundary_count(points).is_none()
}

/// CCW, links, constrained Delaunay, the input points kept.
fn check_cdt(m: &Mesh, points: &[[f64; 2]]) -> Result<(), String> {
    oracle::check_ccw(m)?;
    oracle::check_links(m)?;
    oracle::check_points_kept(m, points)?;
    oracle::check_delaunay(m)
}

/// Each segment is an edge of the mesh, constrained on its side(s).
fn check_segments_present(m: &Mesh, segments: &[[u32; 2]]) -> Result<(), String> {
    for (s, seg) in segments.iter().enumerate() {
        let mut found = false;
        for t in 0..m.num_triangles() as u32 {
            let v = m.triangle(t);
            for i in 0..3 {
                let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                if (a == seg[0] && b == seg[1]) || (a == seg[1] && b == seg[0]) {
                    found = true;
                    if !m.is_constrained(t, i) {
                        return Err(format!("segment {s} {seg:?} is an edge of triangle {t} but not constrained"));
                    }
                }
            }
        }
        if !found {
            return Err(format!("segment {s} {seg:?} is not an edge of the mesh"));
        }
    }
    Ok(())
}

fn fmt_points(points: &[[f64; 2]]) -> String {
    let v: Vec<String> = points.iter().map(|p| format!("[{:e}, {:e}]", p[0], p[1])).collect();
    format!("[{}]", v.join(", "))
}

fn triangles_of(m: &Mesh) -> Vec<[u32; 3]> {
    m.triangles().collect()
}

/// `b` is `a` with every vertex times 2^k, the same triangles.
fn same_mesh_scaled(a: &Mesh, b: &Mesh, k: i32) -> Result<(), String> {
    if triangles_of(a) != triangles_of(b) {
        let first = (0..a.num_triangles().min(b.num_triangles()) as u32).find(|&t| a.triangle(t) != b.triangle(t));
        return Err(format!(
            "times 2^{k}: other triangles ({} and {}; first difference at triangle {first:?})",
            a.num_triangles(),
            b.num_triangles()
        ));
    }
    if a.num_vertices() != b.num_vertices() {
        return Err(format!("times 2^{k}: {} and {} vertices", a.num_vertices(), b.num_vertices()));
    }
    for (v, (p, q)) in a.vertices().iter().zip(b.vertices()).enumerate() {
        if (0..2).any(|i| times_pow2(p[i], k).to_bits() != q[i].to_bits()) {
            return Err(format!("times 2^{k}: vertex {v} is {q:?}, not {p:?} times 2^{k}"));
        }
    }
    Ok(())
}

/// The library's cut for "below θ": θ - 1e-9° (lepp_delaunay's
/// ANGLE_SLACK_DEG); angles this close to the cut count either way.
const STATS_SLACK_DEG: f64 = 1e-9;
const CUT_MARGIN_DEG: f64 = 1e-11;

/// The statistics of `refine_quality` (angle criterion only) against the
/// mesh, measured by the oracle.
fn check_quality_stats(m: &Mesh, theta: f64, s: &QualityStats) -> Result<(), String> {
    let cut = theta - STATS_SLACK_DEG;
    let (mut sure, mut maybe) = (0usize, 0usize);
    let mut worst: Option<(Ext, u32)> = None;
    for t in 0..m.num_triangles() as u32 {
        let a = oracle::min_angle(m.points(t)).degrees();
        if a.below(cut - CUT_MARGIN_DEG) {
            sure += 1;
        }
        if a.below(cut + CUT_MARGIN_DEG) {
            maybe += 1;
        }
        if worst.map_or(true, |w| a.cmp_ext(w.0) == std::cmp::Ordering::Less) {
            worst = Some((a, t));
        }
    }
    let (min_deg, t_min) = worst.ok_or("no triangles")?;
    if s.is_complete() && sure > 0 {
        return Err(format!(
            "complete = true, bad_left = 0, but {sure} triangles have an angle below {theta}° (smallest {:e}° in triangle {t_min})",
            min_deg.to_f64()
        ));
    }
    if s.bad_left < sure || s.bad_left > maybe {
        return Err(format!(
            "bad_left = {} but {sure} triangles are below {theta}° by the exact measure ({maybe} with the ones at the cut; smallest {:e}°)",
            s.bad_left,
            min_deg.to_f64()
        ));
    }
    let reported = Ext::new(s.min_angle_deg.max(0.0), 0);
    let tiny = min_deg.below(1e-290);
    if !(reported.close(min_deg, 1e-9) || tiny && s.min_angle_deg < 1e-289) {
        return Err(format!(
            "min_angle_deg = {:e} but the mesh's smallest angle is {:e}° (triangle {t_min})",
            s.min_angle_deg,
            min_deg.to_f64()
        ));
    }
    let max_deg = oracle::mesh_max_angle(m).degrees();
    if !Ext::new(s.max_angle_deg.max(0.0), 0).close(max_deg, 1e-9) {
        return Err(format!(
            "max_angle_deg = {:e} but the mesh's largest angle is {:e}°",
            s.max_angle_deg,
            max_deg.to_f64()
        ));
    }
    Ok(())
}

/// After Lepp-Bisection of `before` into `after`: CCW, links, the vertices
/// of `before` kept, each new vertex the (f64) midpoint of its parents,
/// and the smallest angle (returned) at least half the smallest angle of
/// `before` (`before_min`) and of the first mesh of the sequence
/// (`input_min`): Lemma 3.1 and its iteration, with 1e-12 relative for the
/// rounding of midpoints. Lemma 3.1 is about exact midpoints: a rounded
/// one moves by up to an ulp of its coordinates, which turns an angle by
/// about 1e-16 radians times the coordinates' size over the edge's, so
/// below 1e-7° (2e-9 radians) the bound is not asked for (such needles end
/// on `Stop::Precision` sooner or later anyway) of the random meshes.
const HALF_ANGLE_FROM_DEG: f64 = 1e-7;
/// `from_deg`: the bound is asked for from this angle on (0: always).
fn check_bisection(before: &Mesh, after: &Mesh, before_min: Ext, input_min: Ext, from_deg: f64) -> Result<Ext, String> {
    oracle::check_ccw(after)?;
    oracle::check_links(after)?;
    oracle::check_points_kept(after, before.vertices())?;
    for v in before.num_vertices() as u32..after.num_vertices() as u32 {
        let [a, b] = after.vertex_parents(v).map(|i| after.vertices()[i as usize]);
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        if mid != after.vertices()[v as usize] {
            return Err(format!("vertex {v} is not the midpoint of its parents"));
        }
    }
    let (a1, t) = oracle::mesh_min_angle(after);
    for (bound, what) in [(before_min, "before the call"), (input_min, "in the first mesh")] {
        if bound.degrees().to_f64() < from_deg {
            continue;
        }
        if a1.cmp_ext(bound.scale(0.5 * (1.0 - 1e-12))) == std::cmp::Ordering::Less {
            return Err(format!(
                "half-angle bound broken: smallest angle {:e}° (triangle {t}) after, {:e}° {what}",
                a1.degrees().to_f64(),
                bound.degrees().to_f64()
            ));
        }
    }
    Ok(a1)
}

/// Most triangles a refine call of the tests may reach: a handful of marks
/// on small meshes makes a few thousand, refine-all of the reproducers'
/// needles up to 160,000; past this the refinement ran away (it never ends
/// on some inputs today).
const REFINE_MAX_TRIANGLES: usize = 500_000;

/// Lepp-Bisection of the marks within a size and time limit, so that a
/// runaway refinement fails the test instead of filling the memory.
/// `Stop::Precision` (a rounded midpoint that would not split its edge
/// cleanly) is a documented end, not a failure.
fn refine_bounded(m: &mut Mesh) -> Result<lepp::RefineStats, String> {
    let n = m.num_triangles();
    let mut budget = lepp::Budget {
        max_triangles: Some(REFINE_MAX_TRIANGLES.max(4 * n)),
        time_limit: Some(Duration::from_secs(3 * u64::from(SLOW))),
        ..lepp::Budget::default()
    };
    let s = m.refine_within(&mut budget);
    match s.stop {
        lepp::Stop::Finished | lepp::Stop::Precision => Ok(s),
        stop => Err(format!(
            "refine ran away: stopped by {stop:?} at {} triangles ({n} before, {} marks)",
            m.num_triangles(),
            s.targets
        )),
    }
}

/// `refine_quality` within a time limit (its vertex budget bounds the
/// rest): a run that takes seconds here has run away.
fn quality_bounded(m: &mut Mesh, params: &QualityParams) -> Result<QualityStats, String> {
    let mut budget =
        lepp::Budget { time_limit: Some(Duration::from_secs(4 * u64::from(SLOW))), ..lepp::Budget::default() };
    let s = m.refine_quality(params, Some(&mut budget), None).map_err(|e| e.to_string())?;
    if s.stop == lepp::Stop::TimeLimit {
        return Err(format!("refine_quality ran past its time limit ({} triangles)", m.num_triangles()));
    }
    Ok(s)
}

/// The error `from_pslg` gave is backed by the exact geometry.
fn check_pslg_refusal(p: &Pslg, e: &PslgError) -> Result<(), String> {
    let pt = |i: u32| p.points[i as usize];
    let seg = |s: usize| (pt(p.segments[s][0]), pt(p.segments[s][1]));
    match e {
        PslgError::CrossingSegments { segments: [i, j] } => {
            let ((a, b), (c, d)) = (seg(*i), seg(*j));
            if !oracle::segments_cross(a, b, c, d) {
                return Err(format!("refused: segments {i} and {j} cross; exactly they do not ({e})"));
            }
        }
        PslgError::SegmentThroughPoint { segment, point } => {
            let (a, b) = seg(*segment);
            if !oracle::strictly_inside_segment(p.points[*point], a, b) {
                let o = oracle::orient2d(a, b, p.points[*point]);
                return Err(format!(
                    "refused: segment {segment} passes through point {point}; exactly the point is {} ({e})",
                    if o == 0 { "on the line but outside the segment" } else { "off the line" }
                ));
            }
        }
        PslgError::OverlappingSegments { segments: [i, j] } => {
            let ((a, b), (c, d)) = (seg(*i), seg(*j));
            if !oracle::segments_overlap(a, b, c, d) {
                return Err(format!("refused: segments {i} and {j} overlap; exactly they do not ({e})"));
            }
        }
        PslgError::DegenerateInput { .. } => {
            if !all_collinear(&p.points) {
                return Err(format!("refused as degenerate, but the points are not all collinear exactly ({e})"));
            }
        }
        PslgError::Triangulation { .. } => {
            let exact = exact_segment_fault(p).unwrap_or_else(|| "the PSLG is valid".into());
            return Err(format!("refused by the triangulator, not by validation ({e}); exactly, {exact}"));
        }
        other => return Err(format!("unexpected refusal: {other}")),
    }
    Ok(())
}

/// The first fault the oracle sees in the segments of `p`.
fn exact_segment_fault(p: &Pslg) -> Option<String> {
    let pt = |i: u32| p.points[i as usize];
    for (s, seg) in p.segments.iter().enumerate() {
        let (a, b) = (pt(seg[0]), pt(seg[1]));
        for (q, &x) in p.points.iter().enumerate() {
            if oracle::strictly_inside_segment(x, a, b) {
                return Some(format!("point {q} lies inside segment {s}"));
            }
        }
        for (r, other) in p.segments.iter().enumerate().skip(s + 1) {
            let (c, d) = (pt(other[0]), pt(other[1]));
            if oracle::segments_cross(a, b, c, d) {
                return Some(format!("segments {s} and {r} cross"));
            }
            if oracle::segments_overlap(a, b, c, d) {
                return Some(format!("segments {s} and {r} overlap"));
            }
        }
    }
    None
}

/// `from_pslg` on `p` (a convex-hull domain without holes) and everything
/// the oracle can say about the answer. Returns the mesh when there is one.
fn pslg_checked(p: &Pslg) -> Result<Option<Mesh>, String> {
    match Mesh::from_pslg(p) {
        Err(e) => {
            check_pslg_refusal(p, &e)?;
            Ok(None)
        }
        Ok(m) => {
            if let Some(f) = exact_segment_fault(p) {
                return Err(format!("accepted, but exactly {f}"));
            }
            check_cdt(&m, &p.points)?;
            oracle::check_hull_triangulation(&m, &p.points)?;
            check_segments_present(&m, &p.segments)?;
            Ok(Some(m))
        }
    }
}

// --------------------------------------------------------------- generators

/// A multi-scale point set: a far point (B, 0) with B anywhere in the
/// range, a cluster 2^-depth times smaller near the origin (random points,
/// points on the diagonals, exactly cocircular lattice points, points on
/// the axes), a few more points between the scales, and 1-ulp
/// perturbations. Within the accepted range by construction (the tests
/// still expect a range error for a set outside it).
#[derive(Clone, Debug)]
struct MultiScale {
    eb: i32,
    mb: u64,
    depth: i32,
    cluster: Vec<(u8, u64, u64)>,
    extra: Vec<(u8, u64, u64)>,
    ulps: Vec<(usize, u8)>,
}

const PYTHAGOREAN: [[i64; 2]; 12] =
    [[5, 0], [4, 3], [3, 4], [0, 5], [-3, 4], [-4, 3], [-5, 0], [-4, -3], [-3, -4], [0, -5], [3, -4], [4, -3]];

impl MultiScale {
    fn points(&self) -> Vec<[f64; 2]> {
        let b = dyadic(self.mb, self.eb, false);
        let s = self.eb - self.depth; // the cluster's exponent
        let mut pts = vec![[b, 0.0]];
        for &(kind, x, y) in &self.cluster {
            let j = (y % 4) as i32;
            let t = dyadic(x, s - j, x >> 63 == 1);
            pts.push(match kind % 5 {
                0 => [t, dyadic(y >> 2, s - ((y >> 60) % 4) as i32, y >> 59 & 1 == 1)],
                1 => [t, if y >> 40 & 1 == 1 { t } else { -t }],
                2 => {
                    // Lattice points of the circle of radius 5 around a
                    // small lattice centre, all times 2^(s - 3): exact.
                    let q = PYTHAGOREAN[(x % 12) as usize];
                    let c = [(y % 9) as i64 - 4, ((y >> 8) % 9) as i64 - 4];
                    [((c[0] + q[0]) as f64) * 2f64.powi(s - 3), ((c[1] + q[1]) as f64) * 2f64.powi(s - 3)]
                }
                3 => {
                    let e = self.eb - (y % (self.depth as u64 + 1)) as i32;
                    if y >> 50 & 1 == 1 {
                        [0.0, dyadic(x, e, x >> 63 == 1)]
                    } else {
                        [dyadic(x, e, x >> 63 == 1), 0.0]
                    }
                }
                _ => [t, 0.0],
            });
        }
        for &(kind, x, y) in &self.extra {
            let e = self.eb - (y % (self.depth as u64 + 1)) as i32;
            pts.push(match kind % 3 {
                0 => [dyadic(x, self.eb - (x % 3) as i32, x >> 63 == 1), dyadic(y, self.eb - (y % 3) as i32, false)],
                1 => [-b, 0.0],
                _ => [dyadic(x, e, x >> 63 == 1), dyadic(y, e, y >> 62 == 1)],
            });
        }
        let n = pts.len();
        for &(at, how) in &self.ulps {
            let c = &mut pts[at % n][(how & 1) as usize];
            // Never a zero: its neighbour 5e-324 is out of a PSLG's range.
            if *c != 0.0 {
                *c = if how & 2 == 0 { next_up(*c) } else { next_down(*c) };
            }
        }
        dedup_points(pts)
    }
}

fn multi_scale() -> impl Strategy<Value = MultiScale> {
    (
        -440i32..=490,
        any::<u64>(),
        0i32..=330,
        prop::collection::vec((0u8..5, any::<u64>(), any::<u64>()), 3..10),
        prop::collection::vec((0u8..3, any::<u64>(), any::<u64>()), 0..3),
        prop::collection::vec((any::<usize>(), 0u8..4), 0..4),
    )
        .prop_map(|(eb, mb, depth, cluster, extra, ulps)| MultiScale { eb, mb, depth, cluster, extra, ulps })
}

/// Tie-heavy sets at any scale: lattice points (many cocircular and
/// collinear quadruples), points of the circle x² + y² = 65² (twelve
/// lattice points and more), points on the line y = 2x, perturbed by 1 ulp
/// here and there, all times 2^k.
#[derive(Clone, Debug)]
struct Ties {
    picks: Vec<u16>,
    ulps: Vec<(usize, u8)>,
    k: i32,
}

impl Ties {
    fn pool() -> Vec<[f64; 2]> {
        let mut pool = Vec::new();
        for i in -3..=3 {
            for j in -3..=3 {
                pool.push([f64::from(i), f64::from(j)]);
            }
        }
        for q in [[65, 0], [63, 16], [60, 25], [56, 33], [52, 39], [39, 52], [33, 56], [25, 60], [16, 63], [0, 65]] {
            for (sx, sy) in [(1, 1), (-1, 1), (-1, -1), (1, -1)] {
                pool.push([f64::from(sx * q[0]) / 16.0, f64::from(sy * q[1]) / 16.0]);
            }
        }
        for i in -4..=4 {
            pool.push([f64::from(i) * 0.75, f64::from(i) * 1.5]);
        }
        pool
    }

    fn points(&self) -> Vec<[f64; 2]> {
        let pool = Ties::pool();
        let mut pts: Vec<[f64; 2]> = self.picks.iter().map(|&i| pool[i as usize % pool.len()]).collect();
        pts = dedup_points(pts);
        let n = pts.len();
        for &(at, how) in &self.ulps {
            let c = &mut pts[at % n][(how & 1) as usize];
            if *c != 0.0 {
                *c = if how & 2 == 0 { next_up(*c) } else { next_down(*c) };
            }
        }
        dedup_points(scaled(&pts, self.k))
    }
}

fn ties() -> impl Strategy<Value = Ties> {
    (prop::collection::vec(any::<u16>(), 4..16), prop::collection::vec((any::<usize>(), 0u8..4), 0..4), -440i32..=490)
        .prop_map(|(picks, ulps, k)| Ties { picks, ulps, k })
}

fn point_set() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop_oneof![
        3 => multi_scale().prop_map(|m| m.points()),
        1 => ties().prop_map(|t| t.points()),
    ]
}

fn prop_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases: if SLOW > 1 { (cases / 8).max(4) } else { cases },
        timeout: PROP_TIMEOUT_MS,
        // A hang (today) costs the timeout at each shrinking step that
        // still hangs: keep shrinking short. (Not by max_shrink_time: a
        // forked child that stops shrinking on the clock leaves a replay
        // the parent cannot follow.)
        max_shrink_iters: 16,
        ..ProptestConfig::default()
    }
}

// ------------------------------------------------------- the oracle itself

/// orient2d and incircle of integer points in i128 (exact below 2^27 per
/// coordinate difference).
fn orient_i128(a: [i64; 2], b: [i64; 2], c: [i64; 2]) -> i32 {
    let d = (i128::from(a[0] - c[0])) * i128::from(b[1] - c[1]) - i128::from(a[1] - c[1]) * i128::from(b[0] - c[0]);
    d.signum() as i32
}

fn incircle_i128(a: [i64; 2], b: [i64; 2], c: [i64; 2], d: [i64; 2]) -> i32 {
    let r = |p: [i64; 2]| [i128::from(p[0] - d[0]), i128::from(p[1] - d[1])];
    let (a, b, c) = (r(a), r(b), r(c));
    let lift = |p: [i128; 2]| p[0] * p[0] + p[1] * p[1];
    let cross = |p: [i128; 2], q: [i128; 2]| p[0] * q[1] - p[1] * q[0];
    (lift(a) * cross(b, c) + lift(b) * cross(c, a) + lift(c) * cross(a, b)).signum() as i32
}

fn f(p: [i64; 2]) -> [f64; 2] {
    [p[0] as f64, p[1] as f64]
}

#[test]
fn oracle_decomposes_exactly() {
    for x in [0.0, -0.0, 1.0, -1.5, 0.1, 1e-300, 5e-324, -2.2250738585072014e-308, f64::MAX, 1e150, 3e-172] {
        let (m, e) = oracle::decompose(x);
        // m * 2^e in three exact steps (2^e alone may not be representable).
        let back = m as f64 * 2f64.powi(e / 3) * 2f64.powi(e / 3) * 2f64.powi(e - 2 * (e / 3));
        assert_eq!(back, x, "{x:e}: {m} * 2^{e}");
        assert!(m.unsigned_abs() < 1 << 53);
    }
    assert_eq!(oracle::decompose(5e-324), (1, -1074));
    assert_eq!(oracle::decompose(1.0), (1 << 52, -52));
    assert_eq!(oracle::decompose(-3.0), (-(3 << 51), -51));
}

#[test]
fn oracle_known_signs() {
    use oracle::{incircle, orient2d};
    assert_eq!(orient2d([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]), 1);
    assert_eq!(orient2d([0.0, 0.0], [0.0, 1.0], [1.0, 0.0]), -1);
    assert_eq!(orient2d([0.0, 0.0], [1.0, 1.0], [2.0, 2.0]), 0);
    assert_eq!(orient2d([0.0, 0.0], [0.1, 0.1], [0.3, 0.3]), 0);
    // The unit square: the fourth corner is on the circle, the centre inside.
    let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
    assert_eq!(incircle(sq[0], sq[1], sq[2], [0.0, 1.0]), 0);
    assert_eq!(incircle(sq[0], sq[1], sq[2], [0.5, 0.5]), 1);
    assert_eq!(incircle(sq[0], sq[1], sq[2], [2.0, 2.0]), -1);
    // Clockwise triangle: the sign flips.
    assert_eq!(incircle(sq[0], sq[2], sq[1], [0.5, 0.5]), -1);
    // Reproducer 5's triangle: doubled area -2e-600 (clockwise), which no
    // f64 holds.
    assert_eq!(orient2d([1e-300, 1e-300], [3e-300, 1e-300], [1.0, 0.0]), -1);
    assert_eq!(orient2d([1e-300, 1e-300], [1.0, 0.0], [3e-300, 1e-300]), 1);
    // Reproducer 4: the point is 2e-274 off the segment, on its left.
    assert_eq!(orient2d([1e-172, 1e-172], [1e-70, 0.0], [3e-172, 1e-172]), 1);
    // The smallest subnormals.
    let t = 5e-324;
    assert_eq!(orient2d([0.0, 0.0], [t, 0.0], [0.0, t]), 1);
    assert_eq!(orient2d([0.0, 0.0], [t, t], [2.0 * t, 2.0 * t]), 0);
    assert_eq!(orient2d([0.0, 0.0], [t, t], [1e150, 1e150]), 0);
    assert_eq!(orient2d([0.0, 0.0], [t, t], [1e150, next_up(1e150)]), 1);
    assert_eq!(incircle([-t, 0.0], [t, 0.0], [0.0, t], [0.0, -t]), 0);
    assert_eq!(incircle([-1e150, 0.0], [1e150, 0.0], [0.0, 1e150], [0.0, -next_down(1e150)]), 1);
}

/// 0.1, 0.2, 0.3 and 0.6 are not exactly 1:2:3:6 in binary, so (0.1, 0.3)
/// and (0.2, 0.6) need not be collinear with the origin: compare with exact
/// i128 arithmetic on the mantissas.
#[test]
fn oracle_matches_integer_arithmetic_on_decimal_points() {
    let (m1, e1) = oracle::decompose(0.1);
    let (m3, e3) = oracle::decompose(0.3);
    let (m2, e2) = oracle::decompose(0.2);
    let (m6, e6) = oracle::decompose(0.6);
    // orient((0,0), (0.1, 0.3), (0.2, 0.6)) = 0.1 * 0.6 - 0.3 * 0.2.
    let e = e1 + e6;
    assert_eq!(e, e3 + e2, "common exponent");
    let d = i128::from(m1) * i128::from(m6) - i128::from(m3) * i128::from(m2);
    assert_eq!(oracle::orient2d([0.0, 0.0], [0.1, 0.3], [0.2, 0.6]), d.signum() as i32);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Random integer points (coordinates below 2^26), with constructed
    /// collinear and cocircular cases, against i128 arithmetic, and the
    /// same points times 2^k for k over the whole double range (subnormal
    /// results included) giving the same signs.
    #[test]
    fn oracle_matches_i128_at_every_scale(
        raw in prop::collection::vec(-(1i64 << 25)..(1i64 << 25), 8),
        kind in 0u8..4,
        k in -1074i32..=900,
    ) {
        let p = |i: usize| [raw[2 * i], raw[2 * i + 1]];
        let (mut a, mut b, mut c, mut d) = (p(0), p(1), p(2), p(3));
        match kind {
            // c on the line ab, beyond b.
            1 => c = [a[0] + 2 * (b[0] - a[0]), a[1] + 2 * (b[1] - a[1])],
            // c one unit beside that point (one ulp where the coordinates
            // are near 2^25).
            2 => c = [a[0] + 2 * (b[0] - a[0]) + 1, a[1] + 2 * (b[1] - a[1])],
            // Four lattice points of a circle of radius 5r around (cx, cy).
            3 => {
                let (r, cx, cy) = (raw[4].abs() % 1000 + 1, raw[5] % 1000, raw[6] % 1000);
                let idx = (raw[7].unsigned_abs() % 12) as usize;
                let on = |j: usize| {
                    let q = PYTHAGOREAN[(idx + j * 5) % 12];
                    [cx + q[0] * r, cy + q[1] * r]
                };
                (a, b, c, d) = (on(0), on(1), on(2), on(3));
                prop_assert_eq!(incircle_i128(a, b, c, d), 0);
            }
            _ => {}
        }
        prop_assume!([a, b, c, d].iter().flatten().all(|x| x.abs() < 1 << 27));
        let o = orient_i128(a, b, c);
        let ic = incircle_i128(a, b, c, d);
        prop_assert_eq!(oracle::orient2d(f(a), f(b), f(c)), o);
        prop_assert_eq!(oracle::incircle(f(a), f(b), f(c), f(d)), ic);
        // Times 2^k (subnormal results included), when no bit is lost.
        let fl = [f(a), f(b), f(c), f(d)];
        if scale_is_exact(&fl, k) {
            let s = scaled(&fl, k);
            prop_assert_eq!(oracle::orient2d(s[0], s[1], s[2]), o, "k = {}", k);
            prop_assert_eq!(oracle::incircle(s[0], s[1], s[2], s[3]), ic, "k = {}", k);
        }
    }

    /// One-ulp cases near 2^52 (one ulp is 1) and near 2^60 (256): exactly
    /// collinear and cocircular configurations and their 1-ulp
    /// perturbations, against i128 arithmetic on the integer values.
    #[test]
    fn oracle_one_ulp_cases(
        base_exp in prop::sample::select(vec![52u32, 53, 60]),
        offs in prop::collection::vec(-50i64..50, 8),
        which in 0usize..8,
        up in any::<bool>(),
    ) {
        // In [2^e, 2^(e+1)) with room for the offsets: one ulp is 2^(e - 52).
        let unit = 1i64 << (base_exp - 52);
        let base = 3i64 << (base_exp - 1);
        let mut q: Vec<[i64; 2]> = (0..4).map(|i| [base + offs[2 * i] * unit, base + offs[2 * i + 1] * unit]).collect();
        // Make c collinear with a and b, and d cocircular with a, b, c when
        // the square's corners allow it: a, b, c, d the corners of an
        // axis-aligned rectangle.
        let (w, h) = ((offs[0].abs() + 1) * unit, (offs[1].abs() + 1) * unit);
        let rect = [[base, base], [base + w, base], [base + w, base + h], [base, base + h]];
        if offs[7] % 2 == 0 {
            q = rect.to_vec();
        } else {
            q[2] = [q[0][0] + 2 * (q[1][0] - q[0][0]), q[0][1] + 2 * (q[1][1] - q[0][1])];
        }
        let i = which % 4;
        let axis = which / 4;
        q[i][axis] += if up { unit } else { -unit };
        let fl: Vec<[f64; 2]> = q.iter().map(|&p| f(p)).collect();
        for (p, g) in q.iter().zip(&fl) {
            prop_assert_eq!(g[0] as i64, p[0]);
            prop_assert_eq!(g[1] as i64, p[1]);
        }
        // One ulp of each coordinate is `unit` here.
        prop_assert_eq!(next_up(fl[i][axis]) - fl[i][axis], unit as f64);
        prop_assert_eq!(oracle::orient2d(fl[0], fl[1], fl[2]), orient_i128(q[0], q[1], q[2]));
        prop_assert_eq!(oracle::incircle(fl[0], fl[1], fl[2], fl[3]), incircle_i128(q[0], q[1], q[2], q[3]));
        // Unperturbed rectangle: on the circle exactly.
        let rf: Vec<[f64; 2]> = rect.iter().map(|&p| f(p)).collect();
        prop_assert_eq!(oracle::incircle(rf[0], rf[1], rf[2], rf[3]), 0);
    }
}

#[test]
fn oracle_angles() {
    let deg = |a: Ext| a.degrees().to_f64();
    let right = oracle::angles([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
    assert!((deg(right[0]) - 90.0).abs() < 1e-12 && (deg(right[1]) - 45.0).abs() < 1e-12);
    let tri = [[0.0, 0.0], [2.0, 0.0], [1.0, 3f64.sqrt()]];
    for a in oracle::angles(tri) {
        assert!((deg(a) - 60.0).abs() < 1e-12, "{}", deg(a));
    }
    // Tiny angles far below the f64 range: atan(2^-1100) = 2^-1100.
    let a = oracle::angle([0.0, 0.0], [2f64.powi(500), 0.0], [2f64.powi(500), 2f64.powi(-600)]);
    assert_eq!((a.m, a.e), (0.5, -1099));
    let a = oracle::angle([0.0, 0.0], [1.0, 0.0], [1.0, 2f64.powi(-600)]);
    assert_eq!(a.to_f64(), 2f64.powi(-600));
    // Scale invariance, bit for bit, over the whole range.
    let p = [[1e-300, 1e-300], [1.0, 0.0], [3e-300, 1e-300]];
    let a0 = oracle::angles(p);
    for k in [-700, -300, 0, 200, 400] {
        let q: Vec<[f64; 2]> = scaled(&p, k);
        if scale_is_exact(&p, k) {
            assert_eq!(oracle::angles([q[0], q[1], q[2]]), a0, "k = {k}");
        }
    }
    // The angles of a triangle sum to 180°.
    let mut rng = Rng::new(7);
    for _ in 0..100 {
        let t: [[f64; 2]; 3] = [0, 1, 2].map(|_| [rng.uniform() - 0.5, rng.uniform() - 0.5]);
        let s: f64 = oracle::angles(t).iter().map(|a| a.to_f64()).sum();
        assert!((s - std::f64::consts::PI).abs() < 1e-13, "{s}");
        let m = oracle::min_angle(t).to_f64();
        let lib = lepp::geometry::min_angle(&t);
        assert!((m - lib).abs() <= 1e-9 * m, "{m} vs {lib}");
    }
    assert!(Ext::new(1.0, -2000).below(1e-300));
    assert!(!Ext::new(1.0, 0).below(1.0));
    assert!(Ext::new(1.0, 0).close(Ext::new(1.0 + 1e-12, 0), 1e-9));
    assert!(!Ext::new(1.0, 0).close(Ext::new(1.0 + 1e-6, 0), 1e-9));
}

#[test]
fn oracle_hull_count() {
    let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.25], [1.0, 0.5]];
    assert_eq!(oracle::hull_boundary_count(&sq), Some(7));
    assert_eq!(oracle::hull_boundary_count(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), None);
    let m = Mesh::from_pslg(&Pslg::from_points(sq.to_vec())).unwrap();
    oracle::check_hull_triangulation(&m, &sq).unwrap();
    check_cdt(&m, &sq).unwrap();
}

// ------------------------------------------------------------- reproducers

/// Reproducer 1's points: a cluster at 1e-150..1e-148 (four of them on the
/// diagonal y = x), a point at 4e-123 on the y axis, and (5.5e-48, 0).
const HANG_POINTS: [[f64; 2]; 9] = [
    [1.1163405739557071e-148, -7.938061207031004e-150],
    [1.985708636274743e-149, 1.985708636274743e-149],
    [-1.5274681817498023e-150, -1.5274681817498023e-150],
    [0.0, -4.11699959219975e-123],
    [2.9021895453246244e-149, 2.077356727179731e-149],
    [-1.2513305745178459e-148, -1.2513305745178459e-148],
    [-1.2513305745178459e-148, 6.501763782379393e-149],
    [-3.818670454374506e-149, 3.7575717271045138e-149],
    [5.481839468845294e-48, 0.0],
];
const HANG_HOLE: [f64; 2] = [2.8e-7, 0.0];

/// The hole point is outside the convex hull, exactly (right of the hull
/// edge through the far point, or beyond it).
fn outside_hull(points: &[[f64; 2]], q: [f64; 2]) -> bool {
    // Outside iff some hull edge has q strictly on its right: test all
    // point pairs whose line has every point on its left or on it.
    for &a in points {
        for &b in points {
            if a == b {
                continue;
            }
            if points.iter().all(|&p| oracle::orient2d(a, b, p) >= 0) && oracle::orient2d(a, b, q) < 0 {
                return true;
            }
        }
    }
    false
}

/// One scale of reproducer 1: with the hole (an error naming it, as it is
/// outside the domain), without it (a Delaunay mesh), and with the report
/// (the mesh without the hole, the hole listed).
fn hang_case(k: i32) {
    let points = scaled(&HANG_POINTS, k);
    let hole = HANG_HOLE.map(|c| times_pow2(c, k));
    assert!(scale_is_exact(&HANG_POINTS, k) && pslg_range_ok(&points));
    assert!(outside_hull(&points, hole), "the hole is outside the hull, exactly");
    let with_hole = Pslg { points: points.clone(), holes: vec![hole], ..Pslg::default() };
    match Mesh::from_pslg(&with_hole) {
        Err(PslgError::SeedOutsideDomain { what: "hole", index: 0 }) => {}
        Err(e) => panic!("from_pslg with the hole: {e} (expected: hole 0 outside the domain)"),
        Ok(m) => panic!("from_pslg with the hole outside the domain gave {} triangles", m.num_triangles()),
    }
    let plain = Mesh::from_pslg(&Pslg::from_points(points.clone())).unwrap_or_else(|e| panic!("without the hole: {e}"));
    check_cdt(&plain, &points).unwrap_or_else(|e| panic!("without the hole: {e}"));
    oracle::check_hull_triangulation(&plain, &points).unwrap_or_else(|e| panic!("without the hole: {e}"));
    let (m, report) = Mesh::from_pslg_with_report(&with_hole).unwrap_or_else(|e| panic!("with the report: {e}"));
    assert_eq!(report.exterior_holes, vec![0], "with the report");
    assert_eq!(triangles_of(&m), triangles_of(&plain), "with the report: not the mesh without the hole");
}

/// Reproducer 1 (hangs today for 16 scales in [-26, 13], a non-Delaunay
/// mesh for 76 others): every k in [-42, 57].
#[test]
fn reproducer_1_hang_every_scale() {
    let ids: Vec<String> = (-42..=57).map(|k| k.to_string()).collect();
    let results = run_isolated("reproducer_1_hang_every_scale", &ids, CASE_LIMIT, |id| hang_case(id.parse().unwrap()));
    assert_all_pass("reproducer 1 (9 points, hole outside), k in [-42, 57]", &results, CASE_LIMIT);
}

/// Reproducer 2's family, found by a random search and kept bit for bit:
/// ten points at about 1e-102·B near the origin (three of them lattice
/// points of a circle of radius 5 times a power of two) beside (B, 0), B
/// near 1e-48, and (0, B). `from_pslg` returns a mesh that is not the
/// Delaunay triangulation at every scale 2^-39 to 2^60 today.
const R2_A: [[u64; 2]; 12] = [
    [0x35fcb007ca222227, 0x0000000000000000], // [1.2268040848726114e-48, 0.0]
    [0x20c4000000000000, 0x0000000000000000], // [7.637340908749012e-151, 0.0]
    [0x0000000000000000, 0xa0c4000000000000], // [0.0, -7.637340908749012e-151]
    [0xa0b8000000000000, 0x20c0000000000000], // [-4.582404545249407e-151, 6.10987272699921e-151]
    [0xa0c86e6dcb9b55d1, 0xa096cadd8af6b34d], // [-9.329532345217086e-151, -1.0879603571581669e-151]
    [0xa0d1381317925cf3, 0xa0d0903fb3f8235a], // [-1.315076886977733e-150, -1.2650088253111122e-150]
    [0x20b32ee2ede448bf, 0xa0c612062505a9e6], // [3.662706437994767e-151, -8.427960829890805e-151]
    [0xa0c87599a9fa1f1a, 0x20b078c0ffd35959], // [-9.340229637255196e-151, 3.144998739258228e-151]
    [0xa0a7dd7d52ec5e1c, 0xa0b38da7af3ae801], // [-2.2783327365972595e-151, -3.733388070372368e-151]
    [0x20a57b5e3193bfd8, 0xa0b4643cfedf3925], // [2.0508079966248287e-151, -3.893431567124121e-151]
    [0x20d77a48257d3d65, 0xa0c1e622a3ee625a], // [1.793069188772546e-150, -6.835025289493447e-151]
    [0x0000000000000000, 0x35fcb007ca222227], // [0.0, 1.2268040848726114e-48]
];

/// As [`R2_A`] without the point (0, B): the cluster beside (B, 0) only.
const R2_B: [[u64; 2]; 10] = [
    [0x35f7d40c7987e1ec, 0x0000000000000000], // [1.0189996858635635e-48, 0.0]
    [0xa0a8000000000000, 0x20b0000000000000], // [-2.2912022726247035e-151, 3.054936363499605e-151]
    [0x0000000000000000, 0xa0b4000000000000], // [0.0, -3.818670454374506e-151]
    [0xa0b587053b091672, 0xa0bcd09db49bb26d], // [-4.110306815891132e-151, -5.501731584801928e-151]
    [0xa0f0f542e512ba48, 0x20d09961be26c6ed], // [-5.18057696597393e-150, 1.2677334967609153e-150]
    [0x20eb71d951fbb40e, 0xa0cb5d60145f68ac], // [4.1920940060749703e-150, -1.0449695203670158e-150]
    [0xa0ca61bf1119dc46, 0xa0b353855874d80c], // [-1.0074348305077087e-150, -3.6900296505135426e-151]
    [0x20c1fd4f683503fc, 0x20bc0022843cca4d], // [6.869594504765184e-151, 5.3462391971438583e-151]
    [0xa0be9df0f198df20, 0x20c0f6ca658758ea], // [-5.845803599987561e-151, 6.478002421270689e-151]
    [0x20cb53c168eabbde, 0xa0bc52e3cc6874bd], // [1.0435345648906893e-150, -5.407960701447843e-151]
];

/// A set spanning 1.1e-60 with its other points near 2e-163 (the ratio
/// close to the 2^342 limit): not Delaunay today at its own scale.
const R2_C: [[u64; 2]; 11] = [
    [0x337cc2e2772d28cd, 0x0000000000000000], // [1.1186363170841034e-60, 0.0]
    [0x0000000000000000, 0x1e44000000000000], // [0.0, 6.946121092140867e-163]
    [0x1e40000000000000, 0x1e38000000000000], // [5.556896873712694e-163, 4.16767265528452e-163]
    [0x1e40000000000000, 0x9e38000000000000], // [5.556896873712694e-163, -4.16767265528452e-163]
    [0x9e4e60e3f9090863, 0x1e366e6b76aeb6f5], // [-1.0550629543632627e-162, 3.89526788590893e-163]
    [0x1e3f92124531b61f, 0x9e2a9c533806d095], // [5.482328749967941e-163, -2.3105095156537645e-163]
    [0x9e285a510ed36ae8, 0x1e38677fe4a48dee], // [-2.1144686648396422e-163, 4.23787974839609e-163]
    [0x9e39297170359a67, 0x1e51c9d19f06764c], // [-4.3694378817136615e-163, 1.2356006657882713e-162]
    [0x9e2e1aaf6d558a22, 0x9e4b9ce495cd92ee], // [-2.613846144983509e-163, -9.590114481617455e-163]
    [0x1e57d1e62100b540, 0x9e2aec57a8c4a57c], // [1.654560330171672e-162, -2.337648684106892e-163]
    [0x1e555fd7f8477b9d, 0x9e30657d53303dcd], // [1.4846909557208757e-162, -2.8472920606931265e-163]
];

fn from_bits(p: &[[u64; 2]]) -> Vec<[f64; 2]> {
    p.iter().map(|q| q.map(f64::from_bits)).collect()
}

/// The inputs of reproducer 2 by name (`A`, `B`, `C`), times 2^k.
fn r2_input(name: &str, k: i32) -> Vec<[f64; 2]> {
    let base = match name {
        "A" => from_bits(&R2_A),
        "B" => from_bits(&R2_B),
        "C" => from_bits(&R2_C),
        _ => unreachable!("{name}"),
    };
    assert!(scale_is_exact(&base, k));
    let p = scaled(&base, k);
    assert!(pslg_range_ok(&p), "{name} times 2^{k} is out of the accepted range");
    p
}

/// `name:k` case ids.
fn r2_ids(names: &[&str], ks: &[i32]) -> Vec<String> {
    names.iter().flat_map(|n| ks.iter().map(move |k| format!("{n}:{k}"))).collect()
}

fn parse_r2(id: &str) -> (String, i32) {
    let (n, k) = id.split_once(':').unwrap();
    (n.to_string(), k.parse().unwrap())
}

/// The CDT of `points` (a convex-hull domain): Ok and all the oracle checks.
fn cdt_case(points: &[[f64; 2]]) -> Mesh {
    let m = Mesh::from_pslg(&Pslg::from_points(points.to_vec())).unwrap_or_else(|e| panic!("from_pslg: {e}"));
    check_cdt(&m, points).unwrap_or_else(|e| panic!("from_pslg: {e}"));
    oracle::check_hull_triangulation(&m, points).unwrap_or_else(|e| panic!("from_pslg: {e}"));
    m
}

/// Reproducer 2: a mesh that is not the CDT, at every scale 2^-39 to 2^60
/// (`A`, `B`), and at its own scale and a few around it (`C`).
#[test]
fn reproducer_2_cdt_of_tiny_cluster_every_scale() {
    let mut ids = r2_ids(&["A", "B"], &(-39..=60).collect::<Vec<_>>());
    ids.extend(r2_ids(&["C"], &[-2, -1, 0, 1, 2]));
    let results = run_isolated("reproducer_2_cdt_of_tiny_cluster_every_scale", &ids, CASE_LIMIT, |id| {
        let (name, k) = parse_r2(id);
        let p = r2_input(&name, k);
        let m = cdt_case(&p);
        // The same triangles as at scale 1, the vertices times 2^k.
        let m0 = Mesh::from_pslg(&Pslg::from_points(r2_input(&name, 0))).unwrap();
        same_mesh_scaled(&m0, &m, k).unwrap();
    });
    assert_all_pass("reproducer 2 (clusters at 1e-102 of the far point)", &results, CASE_LIMIT);
}

/// Scales at which the quality refinement of the inputs of 2 is checked
/// (every one would take too long: each meshes 102 orders of magnitude).
const R3_SCALES: [i32; 11] = [-39, -28, -17, -6, 0, 5, 16, 27, 38, 49, 60];
/// Vertices `refine_quality` may add to the inputs of 2: a correct run
/// completes with about 3,200 (30°).
const R3_BUDGET: u64 = 5000;

/// Reproducer 3: `refine_quality` (30°) on the inputs of 2: the mesh
/// constrained Delaunay, counter-clockwise, the points kept, and the
/// statistics (bad_left, complete, min_angle_deg, max_angle_deg) what the
/// mesh shows by the oracle's angles.
#[test]
fn reproducer_3_quality_statistics_match_the_mesh() {
    let mut ids = r2_ids(&["A", "B"], &R3_SCALES);
    ids.extend(r2_ids(&["C"], &[0]));
    let results = run_isolated("reproducer_3_quality_statistics_match_the_mesh", &ids, HEAVY_CASE_LIMIT, |id| {
        let (name, k) = parse_r2(id);
        let p = r2_input(&name, k);
        let mut m = Mesh::from_pslg(&Pslg::from_points(p.clone())).unwrap_or_else(|e| panic!("from_pslg: {e}"));
        let params =
            QualityParams { min_angle_deg: Some(30.0), max_new_vertices: Some(R3_BUDGET), ..QualityParams::default() };
        let s = quality_bounded(&mut m, &params).unwrap_or_else(|e| panic!("{e}"));
        check_quality_stats(&m, 30.0, &s).unwrap_or_else(|e| panic!("refine_quality stats: {e}"));
        check_cdt(&m, &p).unwrap_or_else(|e| panic!("after refine_quality: {e}"));
    });
    assert_all_pass("reproducer 3 (refine_quality statistics on the inputs of 2)", &results, HEAVY_CASE_LIMIT);
}

/// Reproducer 6: Lepp-Bisection of every triangle of the meshes of 2: the
/// smallest angle at least half the input's (today 4.38e-102° after
/// 1.13e-101° on one of them), CCW, conforming, midpoints. (Refine-all of
/// these 20-odd needles makes up to 30,000 triangles: six scales each.)
#[test]
fn reproducer_6_half_angle_after_refine() {
    let mut ids = r2_ids(&["A", "B"], &[-39, -17, 0, 16, 38, 60]);
    ids.extend(r2_ids(&["C"], &[0]));
    let results = run_isolated("reproducer_6_half_angle_after_refine", &ids, HEAVY_CASE_LIMIT, |id| {
        let (name, k) = parse_r2(id);
        let p = r2_input(&name, k);
        let m = Mesh::from_pslg(&Pslg::from_points(p)).unwrap_or_else(|e| panic!("from_pslg: {e}"));
        oracle::check_ccw(&m).unwrap_or_else(|e| panic!("from_pslg: {e}"));
        // Refine-all. It may stop on `Stop::Precision` (a rounded midpoint
        // that would not split its edge cleanly, a documented limit): the
        // bound holds for what it made all the same.
        let mut r = m.clone();
        r.mark_all();
        let s = refine_bounded(&mut r).unwrap_or_else(|e| panic!("{e}"));
        let a0 = oracle::mesh_min_angle(&m).0;
        // The reproducer's needles (1e-101°) keep the bound: asked always.
        check_bisection(&m, &r, a0, a0, 0.0).unwrap_or_else(|e| panic!("refine (stop {:?}): {e}", s.stop));
    });
    assert_all_pass("reproducer 6 (half-angle bound after refine of the meshes of 2)", &results, HEAVY_CASE_LIMIT);
}

/// Reproducer 4: the point (3e-172, 1e-172) is 2e-274 off the segment
/// (1e-172, 1e-172)-(1e-70, 0) (exact cross product 2e-344, on its left):
/// no segment passes through it, so the PSLG (with two more points, the
/// convex hull meshed) is valid at every scale 2^k, k in [-66, 33], and
/// its CDT has the segment as an edge.
#[test]
fn reproducer_4_point_beside_a_segment_is_accepted() {
    let base = [[1e-172, 1e-172], [1e-70, 0.0], [3e-172, 1e-172], [1e-70, 1e-70], [0.0, 1e-70]];
    assert_eq!(oracle::orient2d(base[0], base[1], base[2]), 1);
    assert!(!oracle::strictly_inside_segment(base[2], base[0], base[1]));
    let ids: Vec<String> = (-66..=33).map(|k| k.to_string()).collect();
    let results = run_isolated("reproducer_4_point_beside_a_segment_is_accepted", &ids, CASE_LIMIT, |id| {
        let k: i32 = id.parse().unwrap();
        assert!(scale_is_exact(&base, k));
        let points = scaled(&base, k);
        assert!(pslg_range_ok(&points));
        let pslg = Pslg { points: points.clone(), segments: vec![[0, 1]], convex_hull: true, ..Pslg::default() };
        if let Err(e) = pslg.validate() {
            panic!("validate: {e}");
        }
        match pslg_checked(&pslg) {
            Ok(Some(_)) => {}
            Ok(None) => panic!("refused: {}", Mesh::from_pslg(&pslg).unwrap_err()),
            Err(e) => panic!("{e}"),
        }
    });
    assert_all_pass("reproducer 4 (a point 2e-274 beside a segment)", &results, CASE_LIMIT);
}

/// Reproducer 5: (1e-300, 1e-300), (3e-300, 1e-300), (1, 0) has the exact
/// doubled area -2e-600: clockwise, not degenerate. `from_triangles`
/// stores clockwise triangles counter-clockwise (corners 1 and 2 swapped),
/// so both orders are accepted and stored as the exactly CCW one. The
/// triangle is also checked at scales 2^k for which it stays exact and in
/// range.
#[test]
fn reproducer_5_clockwise_is_not_degenerate() {
    let base = [[1e-300, 1e-300], [3e-300, 1e-300], [1.0, 0.0]];
    assert_eq!(oracle::orient2d(base[0], base[1], base[2]), -1);
    assert_eq!(oracle::orient2d(base[0], base[2], base[1]), 1);
    let mut wrong = Vec::new();
    for k in (-20..=400).step_by(7).chain([0]) {
        let pts = scaled(&base, k);
        if !scale_is_exact(&base, k) || pts.iter().flatten().any(|c| c.abs() > 1e150) {
            continue;
        }
        for (order, want) in [([0u32, 1, 2], [0u32, 2, 1]), ([0, 2, 1], [0, 2, 1])] {
            match Mesh::from_triangles(pts.clone(), &[order]) {
                Ok(m) => {
                    let t = m.triangle(0);
                    let rotations = [want, [want[1], want[2], want[0]], [want[2], want[0], want[1]]];
                    if !rotations.contains(&t) {
                        wrong.push(format!("k = {k}, {order:?}: stored as {t:?}, the CCW order is {want:?}"));
                    }
                    if let Err(e) = oracle::check_ccw(&m) {
                        wrong.push(format!("k = {k}, {order:?}: {e}"));
                    }
                }
                Err(e) => wrong.push(format!("k = {k}, {order:?}: refused: {e}")),
            }
        }
    }
    assert!(wrong.is_empty(), "{} wrong:\n{}", wrong.len(), wrong.join("\n"));
}

// ---------------------------------------------------------- property tests

/// A coordinate for `from_triangles`: `±(1 + frac) * 2^e`, e in
/// [top - 1100, top] (subnormal at the bottom), or zero.
fn any_coordinate(top: i32, draw: (u64, u16, u8)) -> f64 {
    let (frac, e, kind) = draw;
    if kind % 8 == 0 {
        return 0.0;
    }
    let e = top - i32::from(e % 1101);
    let negative = kind & 8 != 0;
    if e >= -1022 {
        dyadic(frac, e, negative)
    } else {
        // Subnormal: an integer number of 2^-1074 below 2^(e + 1).
        let bits = (frac | 1 << 52) >> (-1022 - e).min(53);
        let x = f64::from_bits(bits.max(1));
        if negative {
            -x
        } else {
            x
        }
    }
}

/// Triangle corners for `from_triangles`: random, exactly or nearly
/// collinear (c = a + 2(b - a), the midpoint of ab, a and 2^j a with the
/// origin, reproducer 5's tiny pair beside a far point), then 1-ulp
/// perturbations.
#[derive(Clone, Debug)]
struct Corners {
    top: i32,
    kind: u8,
    draws: Vec<(u64, u16, u8)>,
    ulps: Vec<(usize, u8)>,
}

impl Corners {
    fn points(&self) -> [[f64; 2]; 4] {
        let d = |i: usize| any_coordinate(self.top, self.draws[i]);
        let a = [d(0), d(1)];
        let b = [d(2), d(3)];
        let mut p = [a, b, [d(4), d(5)], [d(6), d(7)]];
        match self.kind % 5 {
            1 => p[2] = [a[0] + 2.0 * (b[0] - a[0]), a[1] + 2.0 * (b[1] - a[1])],
            2 => p[2] = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])],
            3 => {
                let j = (self.draws[4].1 % 40) as i32 - 20;
                p[0] = [0.0, 0.0];
                p[2] = [times_pow2(b[0], j), times_pow2(b[1], j)];
            }
            4 => {
                let far = dyadic(self.draws[6].0, self.top, false);
                let e = self.top - 400 - (self.draws[5].1 % 600) as i32;
                let t = dyadic(self.draws[5].0, e.max(-1022), false);
                p[0] = [t, t];
                p[1] = [3.0 * t, t];
                p[2] = [far, 0.0];
            }
            _ => {}
        }
        for &(at, how) in &self.ulps {
            let c = &mut p[at % 4][(how & 1) as usize];
            *c = if how & 2 == 0 { next_up(*c) } else { next_down(*c) };
        }
        p
    }
}

fn corners() -> impl Strategy<Value = Corners> {
    (
        -400i32..=496,
        0u8..5,
        prop::collection::vec((any::<u64>(), any::<u16>(), any::<u8>()), 8),
        prop::collection::vec((any::<usize>(), 0u8..4), 0..3),
    )
        .prop_map(|(top, kind, draws, ulps)| Corners { top, kind, draws, ulps })
}

/// What `from_triangles` accepts as coordinates (magnitude, span), with a
/// margin at the span's limit (the library measures it in f64).
fn mesh_range(points: &[[f64; 2]]) -> Option<bool> {
    let big = points.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    if big > 1e150 {
        return Some(false);
    }
    let span = |i: usize| {
        let lo = points.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
        let hi = points.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max);
        hi - lo
    };
    let extent = span(0).max(span(1));
    // All points equal (extent 0) is not refused as too small: its
    // triangles are degenerate, and refused as such.
    if extent >= 1.01e-140 || extent == 0.0 {
        Some(true)
    } else if extent < 0.99e-140 {
        Some(false)
    } else {
        None
    }
}

/// The stored triangle is a rotation of the order the oracle calls CCW.
fn stored_ccw(stored: [u32; 3], given: [u32; 3], sign: i32) -> bool {
    let want = if sign > 0 { given } else { [given[0], given[2], given[1]] };
    [want, [want[1], want[2], want[0]], [want[2], want[0], want[1]]].contains(&stored)
}

proptest! {
    #![proptest_config(prop_config(3000))]

    /// One triangle: refused with ZeroArea exactly when the oracle's
    /// orient2d is 0; otherwise accepted and stored counter-clockwise
    /// (clockwise input is reoriented, as documented). Two triangles on
    /// the edge (0, 2): accepted exactly when corners 1 and 3 lie strictly
    /// on opposite sides of it.
    #[test]
    fn from_triangles_agrees_with_the_exact_orientation(c in corners()) {
        let p = c.points();
        let Some(in_range) = mesh_range(&p) else { return Ok(()) };
        let one = Mesh::from_triangles(p.to_vec(), &[[0, 1, 2]]);
        if !in_range {
            prop_assert!(
                matches!(one, Err(MeshError::ExtentTooSmall { .. }) | Err(MeshError::CoordinateOutOfRange { .. })),
                "out of range, got {:?}", one.map(|m| m.num_triangles())
            );
            return Ok(());
        }
        let s = oracle::orient2d(p[0], p[1], p[2]);
        let shown = fmt_points(&p[..3]);
        match (&one, s) {
            (Err(MeshError::ZeroArea { triangle: 0 }), 0) => {}
            (Err(e), 0) => return Err(fail(format!("{shown}: collinear exactly; refused with {e}, not ZeroArea"))),
            (Ok(m), 0) => return Err(fail(format!("{shown}: collinear exactly, accepted as {:?}", m.triangle(0)))),
            (Err(e), _) => return Err(fail(format!("{shown}: exact orient2d {s}, refused: {e}"))),
            (Ok(m), _) => {
                prop_assert!(stored_ccw(m.triangle(0), [0, 1, 2], s), "{}: stored as {:?}, exact sign {}", shown, m.triangle(0), s);
                oracle::check_ccw(m).map_err(fail)?;
            }
        }
        // Two triangles sharing the edge (0, 2).
        let s2 = oracle::orient2d(p[0], p[2], p[3]);
        let two = Mesh::from_triangles(p.to_vec(), &[[0, 1, 2], [0, 2, 3]]);
        let shown = fmt_points(&p);
        match two {
            Err(MeshError::ZeroArea { triangle }) => {
                let first = if s == 0 { 0 } else { 1 };
                prop_assert!((s == 0 || s2 == 0) && triangle == first, "{}: ZeroArea {} with signs {} {}", shown, triangle, s, s2);
            }
            Err(MeshError::OverlappingTriangles { .. }) | Err(MeshError::TrianglesOverlap { .. }) => {
                // Same side of the shared edge: orient(0, 2, 1) and
                // orient(0, 2, 3) of one sign, i.e. s and s2 opposite.
                prop_assert!(s != 0 && s2 != 0 && s * s2 < 0, "{}: refused as overlapping with signs {} {}", shown, s, s2);
            }
            Err(e) => return Err(fail(format!("{shown}: unexpected refusal {e}"))),
            Ok(m) => {
                prop_assert!(s != 0 && s2 != 0 && s * s2 > 0, "{}: accepted with exact signs {} {}", shown, s, s2);
                prop_assert!(stored_ccw(m.triangle(1), [0, 2, 3], s2), "{}: triangle 1 stored as {:?}", shown, m.triangle(1));
                oracle::check_ccw(&m).map_err(fail)?;
                oracle::check_links(&m).map_err(fail)?;
            }
        }
    }
}

proptest! {
    #![proptest_config(prop_config(160))]

    /// The CDT of multi-scale and tie-heavy point sets: accepted (unless
    /// all points are collinear, exactly), counter-clockwise, Delaunay, a
    /// triangulation of the convex hull, the points kept; the same with
    /// `from_pslg_with_report`; and the same triangles for the points
    /// times 2^k, k anywhere the set stays in range.
    #[test]
    fn from_pslg_is_the_exact_delaunay_triangulation(points in point_set(), pick in any::<u32>()) {
        let pslg = Pslg::from_points(points.clone());
        let shown = fmt_points(&points);
        if !pslg_range_ok(&points) {
            let r = Mesh::from_pslg(&pslg);
            prop_assert!(matches!(r, Err(PslgError::Mesh(_))), "{}: out of range, got {:?}", shown, r.map(|m| m.num_triangles()));
            return Ok(());
        }
        let Some(m) = pslg_checked(&pslg).map_err(|e| fail(format!("{shown}: {e}")))? else { return Ok(()) };
        let (m2, report) = Mesh::from_pslg_with_report(&pslg).map_err(|e| fail(format!("with the report: {e}")))?;
        prop_assert!(report.exterior_holes.is_empty());
        prop_assert_eq!(triangles_of(&m2), triangles_of(&m));
        let (lo, hi) = scale_range(&points);
        if lo <= hi {
            let k = lo + (pick % (hi - lo + 1) as u32) as i32;
            if k != 0 && scale_is_exact(&points, k) {
                let q = scaled(&points, k);
                let mk = pslg_checked(&Pslg::from_points(q)).map_err(|e| fail(format!("{shown} times 2^{k}: {e}")))?;
                let mk = mk.ok_or_else(|| fail(format!("{shown} times 2^{k}: refused")))?;
                same_mesh_scaled(&m, &mk, k).map_err(|e| fail(format!("{shown}: {e}")))?;
            }
        }
    }
}

/// A segment from a small point A to a far point B, a point P beside it
/// (by a distance about |A| · 2^-j: reproducer 4's configuration), or on
/// it when the f64 midpoint is exact, and a second segment from P across
/// the line of AB near A.
#[derive(Clone, Debug)]
struct NearMiss {
    eb: i32,
    depth: i32,
    draws: [u64; 4],
    j: i32,
    kind: u8,
    ulps: Vec<(usize, u8)>,
}

impl NearMiss {
    /// Points A, B, P, Q and extra corners, segments AB and PQ.
    fn pslg(&self) -> Pslg {
        let b = dyadic(self.draws[0], self.eb, false);
        let ea = self.eb - self.depth;
        let a = dyadic(self.draws[1], ea, false);
        let d = dyadic(self.draws[2], ea - self.j, self.draws[2] >> 63 == 1);
        let pa = [a, a];
        let pb = [b, 0.0];
        let pp = match self.kind % 3 {
            0 => [a + d, a],
            1 => [0.5 * (a + b), 0.5 * a],
            _ => [a, a + d],
        };
        let pq = [a - d, a + dyadic(self.draws[3], ea - self.j, self.draws[3] >> 63 == 1)];
        let mut points = vec![pa, pb, pp, pq, [b, b], [-b, b]];
        for &(at, how) in &self.ulps {
            let c = &mut points[at % 4][(how & 1) as usize];
            if *c != 0.0 {
                *c = if how & 2 == 0 { next_up(*c) } else { next_down(*c) };
            }
        }
        let points = points.into_iter().map(|p| p.map(|c| c + 0.0)).collect::<Vec<_>>();
        let mut segments = vec![[0, 1]];
        if self.kind & 4 == 0 {
            segments.push([2, 3]);
        }
        Pslg { points, segments, convex_hull: true, ..Pslg::default() }
    }
}

fn near_miss() -> impl Strategy<Value = NearMiss> {
    (
        -400i32..=490,
        0i32..=330,
        any::<[u64; 4]>(),
        -2i32..=60,
        0u8..8,
        prop::collection::vec((any::<usize>(), 0u8..4), 0..3),
    )
        .prop_map(|(eb, depth, draws, j, kind, ulps)| NearMiss { eb, depth, draws, j, kind, ulps })
}

/// Random segments between the points of a set.
fn with_segments() -> impl Strategy<Value = Pslg> {
    (point_set(), prop::collection::vec((any::<u16>(), any::<u16>()), 1..6)).prop_map(|(points, segs)| {
        let n = points.len() as u32;
        let segments =
            segs.iter().map(|&(i, j)| [u32::from(i) % n, u32::from(j) % n]).filter(|s| s[0] != s[1]).collect();
        Pslg { points, segments, convex_hull: true, ..Pslg::default() }
    })
}

proptest! {
    #![proptest_config(prop_config(300))]

    /// PSLG validation against the oracle: a refusal (crossing or
    /// overlapping segments, a segment through a point, all points
    /// collinear) is backed by the exact geometry; an acceptance means the
    /// oracle finds no fault, and the mesh is a constrained Delaunay
    /// triangulation of the hull with every segment an edge.
    #[test]
    fn pslg_validation_agrees_with_the_exact_geometry(
        pslg in prop_oneof![1 => with_segments(), 1 => near_miss().prop_map(|n| n.pslg())],
    ) {
        let shown = format!("{} segments {:?}", fmt_points(&pslg.points), pslg.segments);
        let dup = (0..pslg.points.len()).any(|i| (0..i).any(|j| pslg.points[i] == pslg.points[j]));
        if !pslg_range_ok(&pslg.points) || dup {
            let r = Mesh::from_pslg(&pslg);
            prop_assert!(r.is_err(), "{}: out of range or a duplicate point, accepted", shown);
            return Ok(());
        }
        pslg_checked(&pslg).map_err(|e| fail(format!("{shown}: {e}")))?;
    }
}

/// A mesh for Lepp-Bisection: the CDT of a point set when the oracle says
/// it is a valid triangulation (rebuilt by `from_triangles`, which must
/// accept it), else a sliver strip or a jittered grid times 2^k.
fn bisection_input(points: &[[f64; 2]], fallback: u8, k: i32) -> Result<Mesh, String> {
    if pslg_range_ok(points) && !all_collinear(points) {
        if let Ok(m) = Mesh::from_pslg(&Pslg::from_points(points.to_vec())) {
            let valid = oracle::check_ccw(&m).is_ok()
                && oracle::check_links(&m).is_ok()
                && oracle::check_hull_triangulation(&m, points).is_ok();
            if valid {
                let t = triangles_of(&m);
                return Mesh::from_triangles(m.vertices().to_vec(), &t).map_err(|e| {
                    format!("from_triangles refused the exactly valid CDT of {}: {e}", fmt_points(points))
                });
            }
        }
    }
    let m = match fallback % 3 {
        0 => generate::sliver_strip(6, 1e-9),
        1 => generate::sliver_strip(5, 2f64.powi(-300)),
        _ => generate::jittered_grid(5, u64::from(fallback)),
    };
    let v = scaled(m.vertices(), k.clamp(-400, 400));
    Mesh::from_triangles(v, &triangles_of(&m)).map_err(|e| format!("from_triangles of a generated mesh: {e}"))
}

proptest! {
    #![proptest_config(prop_config(120))]

    /// Lepp-Bisection after marks (a random subset, three rounds) and
    /// coarsening back: CCW, conforming, the vertices kept, midpoints, the
    /// smallest angle at least half the input's; and the same result for
    /// the mesh times 2^k.
    #[test]
    fn refine_and_coarsen_keep_the_exact_invariants(
        points in point_set(),
        fallback in any::<u8>(),
        k0 in -400i32..=400,
        marks in prop::collection::vec(any::<u32>(), 1..12),
        pick in any::<u32>(),
    ) {
        let m0 = bisection_input(&points, fallback, k0).map_err(fail)?;
        let mut m = m0.clone();
        let (mut record, mut rounds) = (Vec::new(), Vec::new());
        let input_min = oracle::mesh_min_angle(&m0).0;
        let mut before_min = input_min;
        for round in 0..3 {
            let before = m.clone();
            let n = m.num_triangles() as u32;
            let picks: Vec<u32> = marks.iter().map(|&x| x.wrapping_add(round * 7919) % n).collect();
            m.mark(&picks).map_err(|e| fail(e.to_string()))?;
            let s = refine_bounded(&mut m).map_err(|e| fail(format!("{}: round {round}: {e}", fmt_points(m0.vertices()))))?;
            record.push(picks);
            rounds.push(m.clone());
            before_min = check_bisection(&before, &m, before_min, input_min, HALF_ANGLE_FROM_DEG)
                .map_err(|e| fail(format!("round {round} (stop {:?}): {e}", s.stop)))?;
        }
        // The same marks on the mesh times 2^k: the same meshes, round by
        // round.
        let (lo, hi) = scale_range(m0.vertices());
        if lo < hi {
            let k = lo + (pick % (hi - lo + 1) as u32) as i32;
            if k != 0 && scale_is_exact(m0.vertices(), k) {
                let mut mk = Mesh::from_triangles(scaled(m0.vertices(), k), &triangles_of(&m0))
                    .map_err(|e| fail(format!("times 2^{k}: refused: {e}")))?;
                same_mesh_scaled(&m0, &mk, k).map_err(|e| fail(format!("from_triangles {e}")))?;
                for (round, (picks, after)) in record.iter().zip(&rounds).enumerate() {
                    // A midpoint that falls below the normal range is
                    // rounded there (its exact value is no double) and
                    // exact at the other scale: such rounds do not compare.
                    let normal = |v: &[[f64; 2]]| v.iter().flatten().all(|c| *c == 0.0 || c.is_normal());
                    if !scale_is_exact(after.vertices(), k) || !normal(after.vertices()) || !normal(&scaled(after.vertices(), k)) {
                        break;
                    }
                    mk.mark(picks).map_err(|e| fail(e.to_string()))?;
                    refine_bounded(&mut mk).map_err(|e| fail(format!("times 2^{k}: {e}")))?;
                    same_mesh_scaled(after, &mk, k).map_err(|e| fail(format!("refine round {round}: {e}")))?;
                }
            }
        }
        // Coarsening everything back.
        let before = m.clone();
        m.mark_coarsen_all();
        m.coarsen();
        oracle::check_ccw(&m).map_err(|e| fail(format!("after coarsen: {e}")))?;
        oracle::check_links(&m).map_err(|e| fail(format!("after coarsen: {e}")))?;
        oracle::check_points_kept(&m, m0.vertices()).map_err(|e| fail(format!("after coarsen: {e}")))?;
        prop_assert!(m.num_vertices() <= before.num_vertices());
    }
}

/// Vertices a quality run of the property tests may add.
const PROP_QUALITY_BUDGET: u64 = 3000;

proptest! {
    #![proptest_config(prop_config(48))]

    /// Lepp-Delaunay on the CDT of multi-scale and tie-heavy sets: CCW,
    /// constrained Delaunay, the points kept, and the statistics what the
    /// mesh shows (bad_left, complete, min and max angle).
    #[test]
    fn refine_quality_statistics_match_the_mesh(points in point_set(), theta in prop::sample::select(vec![20.0, 25.0, 28.5, 30.0])) {
        if !pslg_range_ok(&points) || all_collinear(&points) {
            return Ok(());
        }
        let shown = fmt_points(&points);
        let mut m = Mesh::from_pslg(&Pslg::from_points(points.clone())).map_err(|e| fail(format!("{shown}: {e}")))?;
        let params = QualityParams {
            min_angle_deg: Some(theta),
            max_new_vertices: Some(PROP_QUALITY_BUDGET),
            ..QualityParams::default()
        };
        let s = quality_bounded(&mut m, &params).map_err(|e| fail(format!("{shown}: {e}")))?;
        check_quality_stats(&m, theta, &s).map_err(|e| fail(format!("{shown} at {theta}°: {e}")))?;
        check_cdt(&m, &points).map_err(|e| fail(format!("{shown} after refine_quality: {e}")))?;
    }

    /// Lepp-Delaunay is scale invariant: the points times 2^k give the same
    /// triangles and the vertices times 2^k (k where the set stays in range).
    #[test]
    fn refine_quality_is_scale_invariant(points in point_set(), pick in any::<u32>()) {
        if !pslg_range_ok(&points) || all_collinear(&points) {
            return Ok(());
        }
        let (lo, hi) = scale_range(&points);
        prop_assume!(lo < hi);
        let k = lo + (pick % (hi - lo + 1) as u32) as i32;
        prop_assume!(k != 0 && scale_is_exact(&points, k));
        let params =
            QualityParams { min_angle_deg: Some(30.0), max_new_vertices: Some(PROP_QUALITY_BUDGET), ..QualityParams::default() };
        let shown = fmt_points(&points);
        let mut m = Mesh::from_pslg(&Pslg::from_points(points.clone())).map_err(|e| fail(format!("{shown}: {e}")))?;
        let mut mk = Mesh::from_pslg(&Pslg::from_points(scaled(&points, k))).map_err(|e| fail(format!("{shown} times 2^{k}: {e}")))?;
        quality_bounded(&mut m, &params).map_err(|e| fail(format!("{shown}: {e}")))?;
        quality_bounded(&mut mk, &params).map_err(|e| fail(format!("{shown} times 2^{k}: {e}")))?;
        same_mesh_scaled(&m, &mk, k).map_err(|e| fail(format!("{shown}: refine_quality {e}")))?;
    }
}

/// The statistics at the unit scale, where nothing underflows: two needles
/// with smallest angles of about 1e-8 and 1e-10 radians. Their cosines
/// both round to 1, so a minimum picked by the cosine (the law of cosines)
/// cannot tell them apart; `min_angle_deg` must still be the smaller one.
#[test]
fn quality_min_angle_of_needles_at_unit_scale() {
    let v = vec![[0.0, 0.0], [1.0, 0.0], [0.5, 5e-9], [2.0, 0.0], [3.0, 0.0], [2.5, 5e-11]];
    let mut wrong = Vec::new();
    for (theta, order) in
        [(None, [[0, 1, 2], [3, 4, 5]]), (None, [[3, 4, 5], [0, 1, 2]]), (Some(1e-12), [[0, 1, 2], [3, 4, 5]])]
    {
        let mut m = Mesh::from_triangles(v.clone(), &order).unwrap();
        let params = QualityParams { min_angle_deg: theta, ..QualityParams::default() };
        let s = quality_bounded(&mut m, &params).unwrap();
        if let Err(e) = check_quality_stats(&m, theta.unwrap_or(0.0), &s) {
            wrong.push(format!("θ = {theta:?}, triangles {order:?}: {e}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
