//! Planar straight-line graphs (thesis Definition 3.9): the input of quality meshing.
//!
//! A PSLG is points, segments between them (each with a marker carried by the
//! mesh edges it becomes), hole points and region points. [`Pslg::validate`]
//! rejects every input a constrained Delaunay triangulation cannot honour and
//! names the culprit; all decisions are exact (`orient2d` and coordinate
//! comparisons). Segment pairs are found through a uniform grid, so the check
//! costs about O(P + S + length of the segments in cells), not O(S²).

use crate::error::PslgError;
use crate::mesh::{check_vertices, MAX_COORDINATE};
use crate::predicates::orient2d;

/// A region point: triangles in its component (the triangles reachable from
/// the one containing it without crossing a segment) get `id` as their
/// triangle marker and, if `max_area > 0`, that area bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    pub point: [f64; 2],
    pub id: i32,
    /// Area bound for quality refinement; `<= 0`: none.
    pub max_area: f64,
}

/// A planar straight-line graph.
///
/// ```
/// use lepp::{Mesh, Pslg, QualityParams};
///
/// // A unit square with marker 1 on its sides, meshed with angles >= 30°.
/// let pslg = Pslg {
///     points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
///     segments: vec![[0, 1], [1, 2], [2, 3], [3, 0]],
///     segment_markers: vec![1; 4],
///     ..Pslg::default()
/// };
/// let mut mesh = Mesh::from_pslg(&pslg)?;
/// let params = QualityParams { min_angle_deg: Some(30.0), max_area: Some(0.01), ..QualityParams::default() };
/// let stats = mesh.refine_quality(&params, None, None)?;
/// assert!(stats.is_complete() && stats.min_angle_deg >= 30.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pslg {
    /// Mesh vertex `i` is point `i`.
    pub points: Vec<[f64; 2]>,
    /// Point-index pairs (0-based).
    pub segments: Vec<[u32; 2]>,
    /// One marker per segment, or empty for all 0.
    pub segment_markers: Vec<i32>,
    /// Each hole point removes the component containing it.
    pub holes: Vec<[f64; 2]>,
    pub regions: Vec<Region>,
    /// Mesh the whole convex hull (Triangle's `-c`): the hull edges become
    /// constrained boundary edges (marker 0) and the exterior is not removed.
    /// Implied when there are no segments.
    pub convex_hull: bool,
}

impl Pslg {
    /// A PSLG of points only (its convex hull gets meshed).
    pub fn from_points(points: Vec<[f64; 2]>) -> Pslg {
        Pslg { points, ..Pslg::default() }
    }

    /// Marker of segment `s`.
    pub fn marker(&self, s: usize) -> i32 {
        self.segment_markers.get(s).copied().unwrap_or(0)
    }

    /// Checks everything that does not need the triangulation: coordinates,
    /// segment indices, duplicate points, crossing and overlapping segments,
    /// segments through points, seeds. (Empty and unbounded domains and seeds
    /// outside the domain are found while building the mesh.)
    pub fn validate(&self) -> Result<(), PslgError> {
        check_vertices(&self.points)?;
        if !self.segment_markers.is_empty() && self.segment_markers.len() != self.segments.len() {
            return Err(crate::error::MeshError::WrongLength {
                what: "segment markers",
                expected: self.segments.len(),
                got: self.segment_markers.len(),
            }
            .into());
        }
        self.check_segment_ends()?;
        self.check_seeds()?;
        check_duplicates(&self.points)?;
        Grid::new(self).check(self)
    }

    fn check_segment_ends(&self) -> Result<(), PslgError> {
        let n = self.points.len();
        for (s, seg) in self.segments.iter().enumerate() {
            for (end, &i) in seg.iter().enumerate() {
                if i as usize >= n {
                    return Err(PslgError::SegmentIndexOutOfRange {
                        segment: s,
                        end,
                        index: i64::from(i),
                        num_points: n,
                    });
                }
            }
            if seg[0] == seg[1] {
                return Err(PslgError::ZeroLengthSegment { segment: s, point: seg[0] as usize });
            }
        }
        Ok(())
    }

    fn check_seeds(&self) -> Result<(), PslgError> {
        let check = |what: &'static str, index: usize, p: [f64; 2]| {
            for (axis, &value) in p.iter().enumerate() {
                if !value.is_finite() {
                    return Err(PslgError::NonFiniteSeed { what, index, axis, value });
                }
                if value.abs() > MAX_COORDINATE {
                    return Err(PslgError::SeedOutOfRange { what, index, axis, value });
                }
            }
            Ok(())
        };
        for (index, &p) in self.holes.iter().enumerate() {
            check("hole", index, p)?;
        }
        for (index, r) in self.regions.iter().enumerate() {
            check("region", index, r.point)?;
        }
        if let Some(region) = self.regions.iter().position(|r| r.max_area.is_nan()) {
            return Err(PslgError::BadRegionArea { region });
        }
        Ok(())
    }
}

/// Lexicographic order on points: exact, and along a line it is the order
/// of the points on that line.
#[inline]
fn lex_less(p: [f64; 2], q: [f64; 2]) -> bool {
    p[0] < q[0] || (p[0] == q[0] && p[1] < q[1])
}

/// Duplicate points, by sorting (x, y, index) with the coordinates as
/// integer keys that order like `f64::total_cmp` (`+ 0.0` first folds -0.0
/// into 0.0, which `total_cmp` would keep apart): sorting plain tuples is
/// several times cheaper than a comparator that looks the points up.
fn check_duplicates(points: &[[f64; 2]]) -> Result<(), PslgError> {
    let key = |x: f64| {
        let b = (x + 0.0).to_bits() as i64;
        b ^ (((b >> 63) as u64) >> 1) as i64
    };
    let mut order: Vec<(i64, i64, u32)> =
        points.iter().enumerate().map(|(i, p)| (key(p[0]), key(p[1]), i as u32)).collect();
    order.sort_unstable();
    match order.windows(2).find(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1)) {
        Some(w) => Err(PslgError::DuplicatePoint { first: w[0].2 as usize, second: w[1].2 as usize }),
        None => Ok(()),
    }
}

/// The fault between segments `i` and `j`, if any (exact). T-junctions (an
/// endpoint inside the other segment) are left to the point test, which
/// names the point.
fn pair_fault(pslg: &Pslg, i: usize, j: usize) -> Option<PslgError> {
    let p = &pslg.points;
    let ([a, b], [c, d]) = (pslg.segments[i], pslg.segments[j]);
    let pair = [i.min(j), i.max(j)];
    let shared = [a == c, a == d, b == c, b == d];
    match shared.iter().filter(|&&x| x).count() {
        2 => return Some(PslgError::OverlappingSegments { segments: pair }),
        1 => {
            let (s, x, y) = if a == c {
                (a, b, d)
            } else if a == d {
                (a, b, c)
            } else if b == c {
                (b, a, d)
            } else {
                (b, a, c)
            };
            let (s, x, y) = (p[s as usize], p[x as usize], p[y as usize]);
            let same_side = lex_less(s, x) == lex_less(s, y);
            return (orient2d(s, x, y) == 0.0 && same_side)
                .then_some(PslgError::OverlappingSegments { segments: pair });
        }
        _ => {}
    }
    let [pa, pb, pc, pd] = [a, b, c, d].map(|v| p[v as usize]);
    let (o1, o2) = (orient2d(pa, pb, pc), orient2d(pa, pb, pd));
    let (o3, o4) = (orient2d(pc, pd, pa), orient2d(pc, pd, pb));
    // Signs, not products: a product of two tiny orientations underflows to 0.
    let opposite = |x: f64, y: f64| (x < 0.0 && y > 0.0) || (x > 0.0 && y < 0.0);
    if opposite(o1, o2) && opposite(o3, o4) {
        return Some(PslgError::CrossingSegments { segments: pair });
    }
    if o1 == 0.0 && o2 == 0.0 {
        // Collinear, no shared endpoint: overlapping iff the intervals meet
        // (touching at a point would need a shared or duplicate point).
        let (lo1, hi1) = if lex_less(pa, pb) { (pa, pb) } else { (pb, pa) };
        let (lo2, hi2) = if lex_less(pc, pd) { (pc, pd) } else { (pd, pc) };
        if lex_less(lo1, hi2) && lex_less(lo2, hi1) {
            return Some(PslgError::OverlappingSegments { segments: pair });
        }
    }
    None
}

/// Whether point `q` lies strictly inside segment `s` (exact).
fn point_on_segment(pslg: &Pslg, s: usize, q: u32) -> bool {
    let [a, b] = pslg.segments[s];
    if q == a || q == b {
        return false;
    }
    let (pa, pb, pq) = (pslg.points[a as usize], pslg.points[b as usize], pslg.points[q as usize]);
    // Outside the segment's bounding box (exact comparisons): not on it, and
    // no exact orientation needed (most candidates of a grid cell).
    let outside = |k: usize| pq[k] < pa[k].min(pb[k]) || pq[k] > pa[k].max(pb[k]);
    if outside(0) || outside(1) {
        return false;
    }
    let (lo, hi) = if lex_less(pa, pb) { (pa, pb) } else { (pb, pa) };
    orient2d(pa, pb, pq) == 0.0 && lex_less(lo, pq) && lex_less(pq, hi)
}

/// A uniform grid over the points' bounding box with cells the size of the
/// mean segment length, stored sparsely: each segment is listed in every cell
/// it may touch (one cell of slack against rounding), each point in its cell.
/// The lists total O(segments) entries, and a cell holds O(1) segments even
/// when they follow a curve (cells of span/√n held √n segments of a fine
/// polygon, making the check O(n^1.5)).
struct Grid {
    origin: [f64; 2],
    h: f64,
    nx: usize,
    ny: usize,
    /// (cell, segment), sorted.
    segs: Vec<(u64, u32)>,
    /// (cell, point), sorted.
    pts: Vec<(u64, u32)>,
}

impl Grid {
    fn new(pslg: &Pslg) -> Grid {
        let (lo, hi) = crate::geometry::bounding_box(pslg.points.iter().copied());
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let total: f64 = pslg
            .segments
            .iter()
            .map(|s| {
                let (p, q) = (pslg.points[s[0] as usize], pslg.points[s[1] as usize]);
                (q[0] - p[0]).hypot(q[1] - p[1])
            })
            .sum();
        let mean = total / pslg.segments.len().max(1) as f64;
        // At most 2^30 cells a side, so that cell ids fit in a u64.
        let h = if mean > 0.0 { mean.max(span / (1u64 << 30) as f64) } else { span };
        let dim = |k: usize| (((hi[k] - lo[k]) / h).floor() as usize + 1).clamp(1, (1 << 30) + 1);
        let mut g = Grid { origin: lo, h, nx: dim(0), ny: dim(1), segs: Vec::new(), pts: Vec::new() };
        for (s, seg) in pslg.segments.iter().enumerate() {
            g.rasterize(pslg.points[seg[0] as usize], pslg.points[seg[1] as usize], s as u32);
        }
        g.segs.sort_unstable();
        g.segs.dedup();
        g.pts = pslg.points.iter().enumerate().map(|(i, &p)| (g.cell(g.col(p[0]), g.row(p[1])), i as u32)).collect();
        g.pts.sort_unstable();
        g
    }

    fn col(&self, x: f64) -> usize {
        (((x - self.origin[0]) / self.h).floor().max(0.0) as usize).min(self.nx - 1)
    }

    fn row(&self, y: f64) -> usize {
        (((y - self.origin[1]) / self.h).floor().max(0.0) as usize).min(self.ny - 1)
    }

    fn cell(&self, i: usize, j: usize) -> u64 {
        (j as u64) * (self.nx as u64) + i as u64
    }

    /// Lists segment `s` in each cell of each column it crosses, over the
    /// rows its y-range in that column covers, widened by one row and column.
    fn rasterize(&mut self, p: [f64; 2], q: [f64; 2], s: u32) {
        let (p, q) = if p[0] <= q[0] { (p, q) } else { (q, p) };
        let y_at = |x: f64| p[1] + (q[1] - p[1]) * ((x - p[0]) / (q[0] - p[0]));
        let (c0, c1) = (self.col(p[0]).saturating_sub(1), (self.col(q[0]) + 1).min(self.nx - 1));
        for i in c0..=c1 {
            // The part of the segment over column i.
            let x0 = (self.origin[0] + i as f64 * self.h).clamp(p[0], q[0]);
            let x1 = (self.origin[0] + (i + 1) as f64 * self.h).clamp(p[0], q[0]);
            let (ya, yb) = if q[0] > p[0] { (y_at(x0), y_at(x1)) } else { (p[1], q[1]) };
            let (r0, r1) = (self.row(ya.min(yb)).saturating_sub(1), (self.row(ya.max(yb)) + 1).min(self.ny - 1));
            for j in r0..=r1 {
                let c = self.cell(i, j);
                self.segs.push((c, s));
            }
        }
    }

    /// Runs the pair and point tests cell by cell.
    fn check(&self, pslg: &Pslg) -> Result<(), PslgError> {
        let mut k = 0;
        while k < self.segs.len() {
            let cell = self.segs[k].0;
            let end = k + self.segs[k..].iter().take_while(|e| e.0 == cell).count();
            let here = &self.segs[k..end];
            for (x, &(_, i)) in here.iter().enumerate() {
                for &(_, j) in &here[x + 1..] {
                    if let Some(e) = pair_fault(pslg, i as usize, j as usize) {
                        return Err(e);
                    }
                }
            }
            k = end;
        }
        self.check_points(pslg)
    }

    fn check_points(&self, pslg: &Pslg) -> Result<(), PslgError> {
        let (mut a, mut b) = (0, 0);
        while a < self.segs.len() && b < self.pts.len() {
            let (cs, cp) = (self.segs[a].0, self.pts[b].0);
            if cs < cp {
                a += 1;
            } else if cp < cs {
                b += 1;
            } else {
                let seg_end = a + self.segs[a..].iter().take_while(|e| e.0 == cs).count();
                let pt_end = b + self.pts[b..].iter().take_while(|e| e.0 == cp).count();
                for &(_, s) in &self.segs[a..seg_end] {
                    for &(_, q) in &self.pts[b..pt_end] {
                        if point_on_segment(pslg, s as usize, q) {
                            return Err(PslgError::SegmentThroughPoint { segment: s as usize, point: q as usize });
                        }
                    }
                }
                a = seg_end;
                b = pt_end;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    /// Segments that cross where one orientation is 2e-190 and another
    /// 7e-135: their product underflows to 0, their signs still differ (the
    /// exact-oracle tests found it; spade then refused the input).
    #[test]
    fn crossing_with_tiny_orientations_is_found() {
        let points = vec![
            [2.074801057287537e-95, 2.074801057287537e-95],
            [3.3138810290459747e-40, 0e0],
            [1.6569405145229874e-40, 1.0374005286437686e-95],
            [3.700477224243967e-95, 4.125837798934265e-95],
            [3.3138810290459747e-40, 3.3138810290459747e-40],
            [-3.3138810290459747e-40, 3.3138810290459747e-40],
        ];
        let pslg = super::Pslg { points, segments: vec![[0, 1], [2, 3]], ..super::Pslg::default() };
        assert_eq!(pslg.validate(), Err(crate::error::PslgError::CrossingSegments { segments: [0, 1] }));
    }

    use super::*;

    fn square() -> Pslg {
        Pslg {
            points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            segments: vec![[0, 1], [1, 2], [2, 3], [3, 0]],
            ..Pslg::default()
        }
    }

    #[test]
    fn valid_square() {
        square().validate().unwrap();
    }

    #[test]
    fn faults_are_named() {
        let mut p = square();
        p.segments.push([0, 2]);
        p.segments.push([1, 3]);
        assert_eq!(p.validate(), Err(PslgError::CrossingSegments { segments: [4, 5] }));
        let mut p = square();
        p.points.push([0.5, 0.0]);
        assert_eq!(p.validate(), Err(PslgError::SegmentThroughPoint { segment: 0, point: 4 }));
        let mut p = square();
        p.points.push([1.0, 1.0]);
        assert_eq!(p.validate(), Err(PslgError::DuplicatePoint { first: 2, second: 4 }));
        let mut p = square();
        p.segments.push([1, 0]);
        assert_eq!(p.validate(), Err(PslgError::OverlappingSegments { segments: [0, 4] }));
        let mut p = square();
        p.segments.push([2, 2]);
        assert_eq!(p.validate(), Err(PslgError::ZeroLengthSegment { segment: 4, point: 2 }));
        let mut p = square();
        p.segments.push([2, 7]);
        assert!(matches!(p.validate(), Err(PslgError::SegmentIndexOutOfRange { segment: 4, end: 1, index: 7, .. })));
    }

    #[test]
    fn long_collinear_overlap() {
        let p = Pslg {
            points: vec![[0.0, 0.0], [3.0, 0.0], [1.0, 0.0], [4.0, 0.0], [0.0, 1.0]],
            segments: vec![[0, 1], [2, 3]],
            ..Pslg::default()
        };
        // Point 2 lies inside segment 0: the pair test names the overlap first.
        assert_eq!(p.validate(), Err(PslgError::OverlappingSegments { segments: [0, 1] }));
    }
}
