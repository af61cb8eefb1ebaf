//! The admissible total order on edges (thesis §4.1.1) and the
//! longest edge of a triangle under it.
//!
//! Ties between equally long edges are broken by the edge's own coordinates,
//! never by vertex ids: ids of new vertices depend on the order in which targets
//! are processed, and an id-based tie-break would make the refined mesh depend
//! on that order too.

use std::cmp::Ordering;

/// Local edge `i` of a triangle is the edge opposite corner `i`: corners
/// `(i + 1) % 3` and `(i + 2) % 3`, in counter-clockwise order.
pub const EDGE_CORNERS: [[usize; 2]; 3] = [[1, 2], [2, 0], [0, 1]];

/// Position of an edge in the total order: squared length (computed from the
/// endpoints in canonical order, so both triangles sharing the edge get the very
/// same value), then the lexicographically smaller endpoint, then the other.
/// The same order for the edges of triangles (`D = 2`) and of tetrahedra
/// (`D = 3`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeKey<const D: usize = 2> {
    len2: f64,
    lo: [f64; D],
    hi: [f64; D],
}

impl<const D: usize> EdgeKey<D> {
    #[inline]
    pub fn new(p: [f64; D], q: [f64; D]) -> EdgeKey<D> {
        let (lo, hi) = if lex_less(p, q) { (p, q) } else { (q, p) };
        EdgeKey { len2: dist2(hi, lo), lo, hi }
    }

    /// Squared length of the edge.
    #[inline]
    pub fn len2(&self) -> f64 {
        self.len2
    }

    /// Total order; coordinates are finite (checked at the door), so
    /// `partial_cmp` never fails.
    #[inline]
    pub fn compare(&self, other: &EdgeKey<D>) -> Ordering {
        (self.len2, self.lo, self.hi).partial_cmp(&(other.len2, other.lo, other.hi)).unwrap_or(Ordering::Equal)
    }
}

/// Lexicographic order of points (arrays compare element by element).
#[inline]
fn lex_less<const D: usize>(p: [f64; D], q: [f64; D]) -> bool {
    p < q
}

/// The three edge keys of a triangle, by local edge index.
#[inline]
pub fn edge_keys(p: &[[f64; 2]; 3]) -> [EdgeKey; 3] {
    [EdgeKey::new(p[1], p[2]), EdgeKey::new(p[2], p[0]), EdgeKey::new(p[0], p[1])]
}

/// [`edge_keys`] for ordering the edges of one triangle: when the squares
/// of a triangle this small lose digits to underflow, they are taken from
/// the triangle scaled by a power of two to size about 1 (its own scale,
/// the same for its three edges), so the order is the one the same
/// triangle has at any larger scale: exact in the exponent, and scale
/// invariant.
#[inline]
fn order_keys(p: &[[f64; 2]; 3]) -> [EdgeKey; 3] {
    let mut k = edge_keys(p);
    if k.iter().all(|k| k.len2 < SQUARES_MIN) {
        let l = shape_lengths2(p);
        for (k, l) in k.iter_mut().zip(l) {
            k.len2 = l;
        }
    }
    k
}

/// Local index of the longest edge under the total order.
#[inline(always)]
pub fn longest_edge(p: &[[f64; 2]; 3]) -> usize {
    fast_longest([dist2(p[1], p[2]), dist2(p[2], p[0]), dist2(p[0], p[1])]).unwrap_or_else(|| longest_edge_tied(p))
}

/// [`longest_edge`] of the two children `[c, a, m]` and `[c, m, b]` of
/// bisecting `(c, a, b)` at `m`, with the shared median measured once.
#[inline(always)]
pub fn children_longest_edges(c: [f64; 2], a: [f64; 2], b: [f64; 2], m: [f64; 2]) -> [usize; 2] {
    children_longest_edges_with_halves(c, a, b, m, [dist2(a, m), dist2(m, b)])
}

/// [`children_longest_edges`] given the squared halves `[|am|², |mb|²]` of
/// the split edge: both triangles of a terminal pair share them, and
/// [`dist2`] does not depend on the order of the endpoints, so measuring
/// them once for the pair gives the very same values.
#[inline(always)]
pub(crate) fn children_longest_edges_with_halves(
    c: [f64; 2],
    a: [f64; 2],
    b: [f64; 2],
    m: [f64; 2],
    [am, mb]: [f64; 2],
) -> [usize; 2] {
    let median = dist2(m, c);
    [
        fast_longest([am, median, dist2(c, a)]).unwrap_or_else(|| longest_edge_tied(&[c, a, m])),
        fast_longest([mb, dist2(b, c), median]).unwrap_or_else(|| longest_edge_tied(&[c, m, b])),
    ]
}

/// The fast path: a strictly longest of the squared lengths needs no
/// tie-break, when it is far enough above the subnormals that the squares
/// are exact to rounding; `None` when two or three tie, or for tiny ones.
#[inline(always)]
fn fast_longest([l0, l1, l2]: [f64; 3]) -> Option<usize> {
    // The larger of l0 and l1 (l1 on a tie), then against l2: three
    // comparisons and selects on the common path instead of up to six
    // branches; the same answers (strictly the largest, or None).
    let (i, top) = if l0 > l1 { (0, l0) } else { (1, l1) };
    if l2 > top {
        (l2 >= SQUARES_MIN).then_some(2)
    } else {
        (top > l2 && l0 != l1 && top >= SQUARES_MIN).then_some(i)
    }
}

/// Squared distance. `a - b` rounds to exactly `-(b - a)`, so it does not
/// depend on the order of the endpoints and equals `EdgeKey`'s length.
#[inline]
pub(crate) fn dist2<const D: usize>(a: [f64; D], b: [f64; D]) -> f64 {
    let mut s = (a[0] - b[0]) * (a[0] - b[0]);
    for k in 1..D {
        s += (a[k] - b[k]) * (a[k] - b[k]);
    }
    s
}

/// [`longest_edge`] when two or three edges tie in length, or the triangle
/// is tiny.
#[cold]
#[inline(never)]
fn longest_edge_tied(p: &[[f64; 2]; 3]) -> usize {
    let k = order_keys(p);
    let mut best = 0;
    for i in 1..3 {
        if k[i].compare(&k[best]) == Ordering::Greater {
            best = i;
        }
    }
    best
}

/// Local edge indices sorted from longest to shortest under the total order.
#[inline]
pub fn edges_by_length(p: &[[f64; 2]; 3]) -> [usize; 3] {
    // Fast path: three distinct squared lengths need no tie-break.
    let l = [dist2(p[1], p[2]), dist2(p[2], p[0]), dist2(p[0], p[1])];
    let sizable = l[0] >= SQUARES_MIN || l[1] >= SQUARES_MIN || l[2] >= SQUARES_MIN;
    if sizable && l[0] != l[1] && l[1] != l[2] && l[0] != l[2] {
        let (hi, lo) = if l[0] > l[1] { (0, 1) } else { (1, 0) };
        return if l[2] > l[hi] {
            [2, hi, lo]
        } else if l[2] > l[lo] {
            [hi, 2, lo]
        } else {
            [hi, lo, 2]
        };
    }
    edges_by_length_tied(p)
}

/// [`edges_by_length`] when two or three edges tie in length, or the
/// triangle is tiny.
#[cold]
fn edges_by_length_tied(p: &[[f64; 2]; 3]) -> [usize; 3] {
    let k = order_keys(p);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| k[b].compare(&k[a]));
    order
}

/// Local edge `i` of a tetrahedron joins corners `TET_EDGES[i]`; edge `i`
/// and edge `5 - i` are opposite (they share no corner).
pub const TET_EDGES: [[usize; 2]; 6] = [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]];

/// Local index (in [`TET_EDGES`]) of the longest edge of a tetrahedron
/// under the total order: the same edge order as for triangles, so ties are
/// broken by coordinates and the result is a function of the geometry.
#[inline]
pub fn tet_longest_edge(p: &[[f64; 3]; 4]) -> usize {
    let l = TET_EDGES.map(|[i, j]| dist2(p[i], p[j]));
    let (mut best, mut tied) = (0, false);
    for i in 1..6 {
        if l[i] > l[best] {
            (best, tied) = (i, false);
        } else if l[i] == l[best] {
            tied = true;
        }
    }
    if !tied && l[best] >= SQUARES_MIN {
        return best;
    }
    tet_longest_edge_tied(p)
}

/// [`tet_longest_edge`] when lengths tie or the tetrahedron is so small
/// that its squares lose digits: the keys' lengths then come from the edge
/// vectors scaled by one power of two (exact), as for triangles.
#[cold]
#[inline(never)]
fn tet_longest_edge_tied(p: &[[f64; 3]; 4]) -> usize {
    let mut k = TET_EDGES.map(|[i, j]| EdgeKey::new(p[i], p[j]));
    if k.iter().all(|k| k.len2 < SQUARES_MIN) {
        let d = TET_EDGES.map(|[i, j]| [0, 1, 2].map(|c| p[j][c] - p[i][c]));
        let m = d.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
        let ([s1, s2], _) = scale_of(m);
        for (k, d) in k.iter_mut().zip(d) {
            let d = d.map(|c| c * s1 * s2);
            k.len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        }
    }
    let mut best = 0;
    for i in 1..6 {
        if k[i].compare(&k[best]) == Ordering::Greater {
            best = i;
        }
    }
    best
}

/// Reorders `items` cell by cell along a snake (rows alternately left to
/// right and right to left) over a grid of about four items per cell on
/// `(lo, hi)`, a box around the points `at(item)` (a point outside it goes
/// to the nearest edge cell); within a cell, in their order (a stable
/// counting sort, O(n), about 9 bytes per item besides `items`). Consecutive
/// items are then near each other in the plane, so records visited in this
/// order share cache lines.
pub fn snake_sort(items: &mut Vec<u32>, at: impl Fn(u32) -> [f64; 2], (lo, hi): ([f64; 2], [f64; 2])) {
    let (cells, cell) = snake_cells(items.len(), (lo, hi));
    let keys: Vec<u32> = items.iter().map(|&i| cell(at(i))).collect();
    sort_by_cells(items, &keys, cells * cells);
}

/// Reorders `items` by `keys` (the cell of each, below `cells`), keeping
/// the order within a cell: the counting sort of [`snake_sort`].
pub(crate) fn sort_by_cells(items: &mut Vec<u32>, keys: &[u32], cells: usize) {
    let mut start = vec![0u32; cells + 1];
    for &k in keys {
        start[k as usize + 1] += 1;
    }
    for c in 1..start.len() {
        start[c] += start[c - 1];
    }
    let mut sorted = vec![0u32; items.len()];
    for (&i, &k) in items.iter().zip(keys) {
        sorted[start[k as usize] as usize] = i;
        start[k as usize] += 1;
    }
    *items = sorted;
}

/// The cells of [`snake_sort`] for `n` items in the box `(lo, hi)`: the
/// number per side (about 4 items per cell) and a point's cell in snake order.
pub(crate) fn snake_cells(n: usize, (lo, hi): ([f64; 2], [f64; 2])) -> (usize, impl Fn([f64; 2]) -> u32) {
    let cells = ((n as f64 / 4.0).sqrt() as usize).clamp(1, 4096);
    // A zero extent gives an infinite scale: 0 * inf = NaN casts to cell 0,
    // and a point beyond the box (+-inf) saturates into an edge cell.
    let scale = [0, 1].map(|k| cells as f64 / (hi[k] - lo[k]));
    // Through u32 (cells <= 4096), whose saturating cast is shorter than
    // usize's: the same cell for every input (NaN and negatives to 0).
    let (n, last) = (cells as u32, cells as u32 - 1);
    let cell = move |p: [f64; 2]| {
        let [i, j] = [0, 1].map(|k| (((p[k] - lo[k]) * scale[k]) as u32).min(last));
        j * n + if j % 2 == 1 { last - i } else { i }
    };
    (cells, cell)
}

/// Smallest and largest x and y of `points` (infinities for none).
pub fn bounding_box(points: impl IntoIterator<Item = [f64; 2]>) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        // Plain comparisons (a NaN is skipped, as by f64::min): about half
        // the instructions of min/max, which order signed zeros and NaNs.
        for k in 0..2 {
            if p[k] < lo[k] {
                lo[k] = p[k];
            }
            if p[k] > hi[k] {
                hi[k] = p[k];
            }
        }
    }
    (lo, hi)
}

/// Signed area (positive for counter-clockwise), floating point: a
/// measurement, not a decision.
#[inline]
pub fn signed_area(p: &[[f64; 2]; 3]) -> f64 {
    0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]))
}

/// The cosine of a triangle's angle opposite the edge of squared length
/// `a2`, the other two edges' squared lengths `b2`, `c2` (law of cosines; a
/// measurement without trigonometry).
#[inline]
pub(crate) fn cos_angle(a2: f64, b2: f64, c2: f64) -> f64 {
    (b2 + c2 - a2) / (2.0 * (b2.sqrt() * c2.sqrt()))
}

/// The edge vectors of `p` by local edge (`p[2] - p[1]`, `p[0] - p[2]`,
/// `p[1] - p[0]`).
#[inline]
fn edge_vectors(p: &[[f64; 2]; 3]) -> [[f64; 2]; 3] {
    [0, 1, 2].map(|i| {
        let (a, b) = (p[(i + 1) % 3], p[(i + 2) % 3]);
        [b[0] - a[0], b[1] - a[1]]
    })
}

/// Whether a vector has a component of at least [`SHAPE_MIN`].
#[inline]
fn is_sizable(v: [f64; 2]) -> bool {
    v[0].abs() >= SHAPE_MIN || v[1].abs() >= SHAPE_MIN
}

/// `vectors` all scaled by one power of two to a largest component in
/// [0.5, 1): exact (scaling up), and no angle or ratio changes.
#[cold]
fn scaled_up<const N: usize>(vectors: [[f64; 2]; N]) -> [[f64; 2]; N] {
    let m = vectors.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    let ([s1, s2], _) = scale_of(m);
    vectors.map(|v| v.map(|c| c * s1 * s2))
}

/// A vector with a component from 2^-500 on needs no scaling: its products
/// with another such stay normal numbers (and coordinates up to 1e150
/// cannot overflow one).
const SHAPE_MIN: f64 = 3.054936363499605e-151;
/// 2^-900: squares above it are normal numbers with 120 bits to spare.
pub(crate) const SQUARES_MIN: f64 = 1.1830521861667747e-271;

/// 2^400: squares below it leave room for a product of two of them.
pub(crate) const SQUARES_MAX: f64 = 2.582249878086908e120;

/// The length of `b - a`: `sqrt` of its square where that is exact to
/// rounding (bit for bit as always), else measured on the vector scaled by a
/// power of two, so that it is the same at every scale.
#[inline]
pub fn length(a: [f64; 2], b: [f64; 2]) -> f64 {
    let d2 = dist2(a, b);
    if (SQUARES_MIN..=SQUARES_MAX).contains(&d2) {
        return d2.sqrt();
    }
    let d = [b[0] - a[0], b[1] - a[1]];
    let ([s1, s2], k) = scale_of(d[0].abs().max(d[1].abs()));
    let ds = d.map(|c| c * s1 * s2);
    (ds[0] * ds[0] + ds[1] * ds[1]).sqrt() * pow2(k)
}

/// Whether `|d| < bound` (`bound >= 0`), decided on squares: bit for bit
/// `d·d < bound²` where both squares are exact to rounding, else on `d` and
/// `bound` scaled by one power of two, so that it is the same at every scale.
#[inline]
pub fn shorter_than(d: [f64; 2], bound: f64) -> bool {
    let (d2, b2) = (d[0] * d[0] + d[1] * d[1], bound * bound);
    if (d2 >= SQUARES_MIN || b2 >= SQUARES_MIN) && d2 <= SQUARES_MAX && b2 <= SQUARES_MAX {
        return d2 < b2;
    }
    let ([s1, s2], _) = scale_of(d[0].abs().max(d[1].abs()).max(bound));
    let (ds, bs) = (d.map(|c| c * s1 * s2), bound * s1 * s2);
    ds[0] * ds[0] + ds[1] * ds[1] < bs * bs
}

/// For `m > 0`: two factors whose product is `2^-k` (one double may not
/// hold it) with `m · 2^-k` in [0.5, 1), and `k`; `([1, 1], 0)` for 0.
#[inline]
pub(crate) fn scale_of(m: f64) -> ([f64; 2], i32) {
    if m == 0.0 || !m.is_finite() {
        return ([1.0, 1.0], 0);
    }
    let k = m.log2().floor() as i32 + 1;
    ([2f64.powi(-k / 2), 2f64.powi(-k - (-k / 2))], k)
}

/// 2^k for any k whose halves are exponents of doubles (exact when the
/// result is normal).
#[inline]
pub(crate) fn pow2(k: i32) -> f64 {
    2f64.powi(k / 2) * 2f64.powi(k - k / 2)
}

/// Squared edge lengths by local edge of a triangle similar to `p`: `p`
/// itself, bit for bit, unless it is so small that its squares lose digits
/// to underflow; then `p` scaled by a power of two to size about 1. For the
/// law of cosines, where only their ratios matter.
#[inline]
pub fn shape_lengths2(p: &[[f64; 2]; 3]) -> [f64; 3] {
    let l = [dist2(p[1], p[2]), dist2(p[2], p[0]), dist2(p[0], p[1])];
    // The two longest edges are within a factor of 2 (triangle inequality):
    // when the longest square is this far above the subnormals, both are
    // exact to rounding, and the shortest matters only against them.
    if l[0].max(l[1]).max(l[2]) >= SQUARES_MIN {
        return l;
    }
    scaled_up(edge_vectors(p)).map(|v| v[0] * v[0] + v[1] * v[1])
}

/// Interior angle at each corner, in radians, from the law of cosines via
/// `atan2` (accurate also for needle-like triangles). An edge vector so
/// short that its products would lose digits to underflow is scaled up by a
/// power of two first (an angle does not change when one of its two
/// vectors is scaled); ordinary triangles are measured bit for bit as given.
#[inline]
pub fn angles(p: &[[f64; 2]; 3]) -> [f64; 3] {
    let e = edge_vectors(p).map(|v| if is_sizable(v) { v } else { scaled_up([v])[0] });
    let mut out = [0.0; 3];
    for (i, a) in out.iter_mut().enumerate() {
        // From corner i to the next and to the one after: p[i+1] - p[i] is
        // edge i+2, p[i+2] - p[i] is minus edge i+1 (negation is exact).
        let u = e[(i + 2) % 3];
        let w = e[(i + 1) % 3];
        let v = [-w[0], -w[1]];
        let cross = u[0] * v[1] - u[1] * v[0];
        let dot = u[0] * v[0] + u[1] * v[1];
        *a = cross.abs().atan2(dot);
    }
    out
}

/// [`angles`] from the exact cross and dot products of the corners (each
/// rounded once): right to a few ulps also for needles, whose smallest
/// angle `angles` gets from rounded differences (a few per cent off at
/// 1e-15 radians). About a microsecond: for reporting, not for loops.
pub fn exact_angles(p: &[[f64; 2]; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| crate::predicates::exact::angle(p[i], p[(i + 1) % 3], p[(i + 2) % 3]))
}

/// Smallest interior angle in radians.
#[inline]
pub fn min_angle(p: &[[f64; 2]; 3]) -> f64 {
    let a = angles(p);
    a[0].min(a[1]).min(a[2])
}

/// Euclidean distance from point `q` to the closed triangle `p`.
pub fn distance_to_triangle(p: &[[f64; 2]; 3], q: [f64; 2]) -> f64 {
    let inside = (0..3).all(|i| {
        let [a, b] = [p[EDGE_CORNERS[i][0]], p[EDGE_CORNERS[i][1]]];
        crate::predicates::orient2d(a, b, q) >= 0.0
    });
    if inside {
        return 0.0;
    }
    (0..3).map(|i| distance_to_segment(p[EDGE_CORNERS[i][0]], p[EDGE_CORNERS[i][1]], q)).fold(f64::INFINITY, f64::min)
}

fn distance_to_segment(a: [f64; 2], b: [f64; 2], q: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let w = [q[0] - a[0], q[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let s = if len2 > 0.0 { ((w[0] * d[0] + w[1] * d[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let e = [w[0] - s * d[0], w[1] - s * d[1]];
    (e[0] * e[0] + e[1] * e[1]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_are_broken_by_coordinates_not_order() {
        // Equilateral-ish right isosceles: legs tie exactly.
        let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let e = longest_edge(&p);
        assert_eq!(e, 0); // the hypotenuse
        let k = edge_keys(&p);
        assert_eq!(k[1].len2(), k[2].len2());
        assert_ne!(k[1].compare(&k[2]), Ordering::Equal);
        // Same triangle, corners rotated: the same geometric edge wins.
        let q = [p[1], p[2], p[0]];
        let eq = longest_edge(&q);
        let winner = |t: &[[f64; 2]; 3], i: usize| {
            let mut w = [t[EDGE_CORNERS[i][0]], t[EDGE_CORNERS[i][1]]];
            w.sort_by(|a, b| a.partial_cmp(b).unwrap());
            w
        };
        assert_eq!(winner(&p, e), winner(&q, eq));
    }

    #[test]
    fn fast_paths_agree_with_the_total_order() {
        let mut rng = crate::generate::Rng::new(3);
        for k in 0..20000 {
            // Every fourth triangle on a coarse grid: many exact ties.
            let coord = |r: &mut crate::generate::Rng| {
                if k % 4 == 0 {
                    (r.below(4) as f64) * 0.25
                } else {
                    r.uniform() * 10.0 - 5.0
                }
            };
            let p = [
                [coord(&mut rng), coord(&mut rng)],
                [coord(&mut rng), coord(&mut rng)],
                [coord(&mut rng), coord(&mut rng)],
            ];
            assert_eq!(longest_edge(&p), longest_edge_tied(&p), "{p:?}");
            assert_eq!(edges_by_length(&p), edges_by_length_tied(&p), "{p:?}");
            let [c, a, b] = p;
            let m = crate::predicates::midpoint(a, b);
            let children = [longest_edge_tied(&[c, a, m]), longest_edge_tied(&[c, m, b])];
            assert_eq!(children_longest_edges(c, a, b, m), children, "{p:?}");
        }
    }

    #[test]
    fn shape_constants_are_powers_of_two() {
        assert_eq!((SHAPE_MIN, SQUARES_MIN), (2f64.powi(-500), 2f64.powi(-900)));
    }

    /// A triangle of size 1e-170 (squares underflow to 0) has the angles of
    /// the same triangle at size 1.
    #[test]
    fn tiny_triangles_keep_their_shape() {
        let p = [[0.0, 0.0], [3.0, 0.1], [0.4, 2.0]];
        let s = 2f64.powi(-565);
        let q = p.map(|v| v.map(|c| c * s));
        assert_eq!(angles(&q), angles(&p));
        // A needle whose short edge is 2e-300 beside a long edge of 1: the
        // angle of 1e-300 between them is measured, not lost to underflow
        // (the angle opposite, 2e-600, is below what a double holds).
        let needle = [[1e-300, 1e-300], [1.0, 0.0], [3e-300, 1e-300]];
        let a = angles(&needle);
        assert!((a[0] - 1e-300).abs() < 1e-312 && a[1] == 0.0, "{a:?}");
        assert!((a[2] - std::f64::consts::PI).abs() < 1e-15, "{a:?}");
        let (lp, lq) = (shape_lengths2(&p), shape_lengths2(&q));
        assert_eq!(lq.map(|l| l / lq[0]), lp.map(|l| l / lp[0]));
    }

    /// The longest edge of a triangle whose squares underflow is the one of
    /// the same triangle at size 1, at every scale down to the subnormals.
    #[test]
    fn the_edge_order_is_scale_invariant() {
        let mut rng = crate::generate::Rng::new(11);
        for _ in 0..2000 {
            let p = [0, 1, 2].map(|_| [rng.uniform() - 0.5, rng.uniform() - 0.5]);
            let (e, o) = (longest_edge(&p), edges_by_length(&p));
            for k in [-400, -520, -560, -600, -700, -900, -1000] {
                let q = p.map(|v| v.map(|c| c * 2f64.powi(k / 2) * 2f64.powi(k - k / 2)));
                if q.iter().flatten().any(|c| c.abs() < 1e-300) {
                    continue; // scaling no longer exact
                }
                assert_eq!(longest_edge(&q), e, "{p:?} at 2^{k}");
                assert_eq!(edges_by_length(&q), o, "{p:?} at 2^{k}");
                let [c, a, b] = q;
                let m = crate::predicates::midpoint(a, b);
                let [c0, a0, b0] = p;
                let m0 = crate::predicates::midpoint(a0, b0);
                assert_eq!(children_longest_edges(c, a, b, m), children_longest_edges(c0, a0, b0, m0));
            }
        }
    }

    #[test]
    fn angles_sum_to_pi() {
        let p = [[0.0, 0.0], [3.0, 0.1], [0.4, 2.0]];
        let a = angles(&p);
        assert!((a.iter().sum::<f64>() - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn distance() {
        let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert_eq!(distance_to_triangle(&p, [0.2, 0.2]), 0.0);
        assert!((distance_to_triangle(&p, [2.0, 0.0]) - 1.0).abs() < 1e-15);
    }
}
