//! Tetrahedron quality measures, pure functions of the four corners.
//!
//! A tetrahedron `(a, b, c, d)` is positive when `det[b - a, c - a, d - a] > 0`;
//! its local edges are [`TET_EDGES`]. The ratio measures use the definitions of
//! VTK's `vtkMeshQuality`, i.e. of the verdict library (`V_TetMetric.cpp`, as
//! shipped in VTK 9.1), evaluated as verdict writes them on the same
//! difference vectors, so a lepp mesh and the same mesh in VTK/ParaView report
//! the same numbers (`tests/vtk_tet_quality.rs` checks this against a real VTK).
//!
//! The dihedral angles are true dihedral angles, from `atan2` of their sine
//! and cosine (accurate also for slivers and caps, where `acos` of a cosine
//! near ±1 loses half the digits). VTK 9.1's `TetMinAngle` is
//! *not* the smallest of them: verdict measures the angle between the face
//! normals `ab × bc`, `ab × ad`, `ad × cd`, `bc × cd`, which are not
//! consistently oriented, so at edges `ac` and `bd` it takes the supplement
//! `180° - θ` (a tetrahedron with a 155° dihedral angle at `ac` and smallest
//! dihedral angle 46° has `TetMinAngle` 25°). [`TetQuality::vtk_min_angle`]
//! is verdict's number, for comparison with VTK; [`TetQuality::min_dihedral`]
//! is the smallest dihedral angle.
//!
//! Scale: every measure but the volume is scale-invariant and is evaluated on
//! the six edge vectors scaled by one power of two to a largest component in
//! [0.5, 1) (exact, and rounding commutes with it), so it is finite at every
//! size up to [`crate::limits::MAX_COORDINATE`], bit for bit the same under
//! scaling by a power of two and the same to rounding under any other
//! (verdict's own products of up to six lengths overflow from edges of about
//! 1e51 and underflow below 1e-51). The volume is
//! scaled back: it overflows to ±infinity only when it truly exceeds `f64::MAX`
//! (a 1e150 tetrahedron has volume ~1e450), and underflows to ±0 below the
//! subnormals.
//!
//! Deliberate departures from verdict, as in [`crate::quality`], all only for
//! (nearly) degenerate input:
//! * verdict guards its denominators with an *absolute* threshold
//!   (`VERDICT_DBL_MIN = 1e-30`, answering `VERDICT_DBL_MAX = 1e30`), which is
//!   scale-dependent. We guard only an exactly zero denominator (in the scaled
//!   vectors) and answer `f64::INFINITY` for the ratios, 0 for the shape and
//!   the scaled Jacobian, 0 for `vtk_min_angle` (verdict: 1e30).
//! * verdict clamps values to ±1e30 and lets `acos` of a cosine rounded beyond
//!   ±1 give NaN (after which its `TetMinAngle` is the minimum of the angles
//!   compared after the NaN only, or -1e30); we do not clamp values and clamp
//!   cosines to [-1, 1].
//!
//! Sources: verdict's `V_TetMetric.cpp` and `VerdictVector.hpp`
//! (sandialabs/verdict, Kitware/VTK `ThirdParty/verdict`) and VTK's
//! `vtkMeshQuality.cxx`, which passes the four corners straight to them.

use crate::quality::Summary;

type V = [f64; 3];

/// Local edges of a tetrahedron, by corner pair (the edge order's own
/// table): the order of [`dihedral_angles`].
pub use crate::geometry::TET_EDGES;

/// The two faces at each local edge, by opposite corner: edge `[i, j]` is
/// shared by the faces opposite the other two corners.
const EDGE_FACES: [[usize; 2]; 6] = [[2, 3], [1, 3], [1, 2], [0, 3], [0, 2], [0, 1]];

/// The dihedral angle of a regular tetrahedron, `acos(1/3)`, in degrees: the
/// largest possible smallest dihedral angle.
pub const REGULAR_DIHEDRAL_DEG: f64 = 70.528_779_365_509_31;

/// The `vtkMeshQuality` tetrahedron measures and the dihedral angles of one
/// tetrahedron. "Regular" below is the regular tetrahedron.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TetQuality {
    /// Smallest dihedral angle, degrees (regular: acos(1/3) = 70.53°, flat: 0).
    pub min_dihedral: f64,
    /// Largest dihedral angle, degrees (regular: 70.53°, flat: 180).
    pub max_dihedral: f64,
    /// VTK's `TetMinAngle`, degrees: verdict's smallest angle between its
    /// face normals, which takes `180° - θ` at edges `ac` and `bd` (see the
    /// module docs); equal to `min_dihedral` for the regular tetrahedron.
    /// verdict's `acos` formula: near-flat angles below ~1e-6° lose digits.
    pub vtk_min_angle: f64,
    /// `R / (3 r)`, circumradius over three inradii (`TetRadiusRatio`, which
    /// VTK 9.1's `TetAspectBeta` equals; regular 1).
    pub radius_ratio: f64,
    /// `Lmax / (2 sqrt(6) r)`, longest edge over inradius (`TetAspectRatio`; regular 1).
    pub aspect_ratio: f64,
    /// `Lmax / Lmin` (`TetEdgeRatio`; regular 1).
    pub edge_ratio: f64,
    /// `sqrt(2) det / (largest product of the three edge lengths at a corner)`
    /// (`TetScaledJacobian`; regular 1, signed: negative for negative
    /// tetrahedra, 0 flat).
    pub scaled_jacobian: f64,
    /// Frobenius condition number of the Jacobian relative to the regular
    /// tetrahedron (`TetAspectFrobenius`; regular 1, either orientation).
    pub aspect_frobenius: f64,
    /// `srms^3 / (6 sqrt(2) |V|)`, srms the root mean square edge length
    /// (`TetAspectGamma`; regular 1).
    pub aspect_gamma: f64,
    /// `1 / aspect_frobenius` for positive tetrahedra (to rounding), 0
    /// otherwise (`TetShape`; regular 1).
    pub shape: f64,
    /// Signed volume (`TetVolume`; positive for positive tetrahedra).
    pub volume: f64,
}

#[inline]
fn sub(p: V, q: V) -> V {
    [p[0] - q[0], p[1] - q[1], p[2] - q[2]]
}

#[inline]
fn neg(u: V) -> V {
    [-u[0], -u[1], -u[2]]
}

#[inline]
fn add(u: V, v: V) -> V {
    [u[0] + v[0], u[1] + v[1], u[2] + v[2]]
}

#[inline]
fn mul(s: f64, u: V) -> V {
    [s * u[0], s * u[1], s * u[2]]
}

/// verdict's `%`.
#[inline]
fn dot(u: V, v: V) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// verdict's `*` (cross product), in its operation order.
#[inline]
fn cross(u: V, v: V) -> V {
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

#[inline]
fn len(u: V) -> f64 {
    dot(u, u).sqrt()
}

/// `2^n` for `n` in the normal exponent range, from its bits (exact).
#[inline]
fn two_to(n: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&n));
    f64::from_bits(((1023 + n) as u64) << 52)
}

/// `x * 2^k` in two exact steps (each factor is a normal double for any
/// exponent difference of doubles); rounds only if the result leaves the
/// normal range.
#[inline]
fn times_pow2(x: f64, k: i32) -> f64 {
    x * two_to(k / 2) * two_to(k - k / 2)
}

/// `k` with `m * 2^-k` in [0.5, 1), read from the bits (0 for 0 and non-finite `m`).
#[inline]
fn exponent(m: f64) -> i32 {
    if m == 0.0 || !m.is_finite() {
        return 0;
    }
    if m < f64::MIN_POSITIVE {
        // Subnormal: lift into the normal range first (exact).
        return exponent(m * two_to(64)) - 64;
    }
    ((m.to_bits() >> 52) & 0x7ff) as i32 - 1022
}

/// The edge vectors `p[j] - p[i]` by local edge ([`TET_EDGES`]), scaled by
/// `2^-k` to a largest component in [0.5, 1), and `k`. Every difference is
/// computed as verdict computes it (verdict's `p[i] - p[j]` is the negation,
/// exact), so the scaled vectors are verdict's times an exact power of two.
fn scaled_edges(p: &[V; 4]) -> ([V; 6], i32) {
    let e = TET_EDGES.map(|[i, j]| sub(p[j], p[i]));
    let m = e.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    let k = exponent(m);
    (e.map(|v| v.map(|c| times_pow2(c, -k))), k)
}

/// Local edge index of corners `a != b`.
const EDGE_INDEX: [[usize; 4]; 4] = [[6, 0, 1, 2], [0, 6, 3, 4], [1, 3, 6, 5], [2, 4, 5, 6]];

/// The faces by opposite corner, their corners in outward order for a
/// positive tetrahedron (inward for a negative one: the dihedral angles only
/// need them consistent).
const FACES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/// `p[b] - p[a]` from the edge vectors (negation is exact).
#[inline]
fn edge(e: &[V; 6], a: usize, b: usize) -> V {
    let v = e[EDGE_INDEX[a][b]];
    if a < b {
        v
    } else {
        neg(v)
    }
}

/// A face's normal (twice its area) from its two shortest edges: a cross
/// product of two long, nearly parallel edges (a face with one tiny edge)
/// would cancel, while the angle between the two shortest is the largest,
/// at least 60°, so their product keeps its digits unless the face is flat.
#[inline]
fn face_normal(e: &[V; 6], l2: &[f64; 6], [i, j, k]: [usize; 3]) -> V {
    let opposite = [l2[EDGE_INDEX[j][k]], l2[EDGE_INDEX[k][i]], l2[EDGE_INDEX[i][j]]];
    let (a, b, c) = if opposite[0] >= opposite[1] && opposite[0] >= opposite[2] {
        (i, j, k)
    } else if opposite[1] >= opposite[2] {
        (j, k, i)
    } else {
        (k, i, j)
    };
    cross(edge(e, a, b), edge(e, a, c))
}

/// `|det|` as (face normal) · (edge to the opposite corner), for the
/// smallest face (the largest height) and the shortest such edge: its
/// relative rounding error is about eps (edge length / height), and this
/// choice keeps that ratio near 1 unless the tetrahedron is flat.
#[inline]
fn abs_det(e: &[V; 6], l2: &[f64; 6], n: &[V; 4]) -> f64 {
    let a = n.map(|v| dot(v, v));
    let f = (1..4).fold(0, |m, i| if a[i] < a[m] { i } else { m });
    let v =
        FACES[f].into_iter().fold(FACES[f][0], |m, i| if l2[EDGE_INDEX[i][f]] < l2[EDGE_INDEX[m][f]] { i } else { m });
    dot(n[f], edge(e, v, f)).abs()
}

/// Per edge, the length `l` and `c = -n · n'` (n, n' the normals of the two
/// faces at the edge), and `|det|`: `|det| l` and `c` are the sine and
/// cosine of the dihedral angle times the common factor `|n| |n'|`, since
/// `|n × n'| = |det| l`. So `atan2` of the pair is the angle, accurate also
/// near 0° and 180°, and the cotangent `c / (|det| l)` orders the edges by
/// angle with `|det|` common to all.
#[inline]
fn sine_cosine_terms(e: &[V; 6], l2: &[f64; 6]) -> ([f64; 6], [f64; 6], f64) {
    let n = FACES.map(|f| face_normal(e, l2, f));
    let det = abs_det(e, l2, &n);
    // `0 - x`, not `-x`: a cosine term of +0 (degenerate faces) must give
    // atan2(0, +0) = 0, not atan2(0, -0) = 180°.
    let c = EDGE_FACES.map(|[f, g]| 0.0 - dot(n[f], n[g]));
    (l2.map(f64::sqrt), c, det)
}

#[inline]
fn lengths2(e: &[V; 6]) -> [f64; 6] {
    e.map(|v| dot(v, v))
}

#[inline]
fn angle_deg(det: f64, l: f64, c: f64) -> f64 {
    (det * l).atan2(c).to_degrees()
}

/// The edge with the smallest (`largest == false`) or largest dihedral angle:
/// extreme cotangent `c / l`, compared as `c_a l_b` against `c_b l_a`
/// (no division, so an edge of length 0 gives no NaN; it never wins).
#[inline]
fn extreme_edge(l: &[f64; 6], c: &[f64; 6], largest: bool) -> usize {
    let mut best = 0;
    for i in 1..6 {
        let (x, y) = (c[i] * l[best], c[best] * l[i]);
        if (largest && x < y) || (!largest && x > y) {
            best = i;
        }
    }
    best
}

/// Dihedral angles in degrees by local edge ([`TET_EDGES`]); either
/// orientation. A flat tetrahedron has angles 0 and 180; an angle at or
/// between degenerate faces (zero area) is 0.
pub fn dihedral_angles(p: &[V; 4]) -> [f64; 6] {
    let (e, _) = scaled_edges(p);
    let (l, c, det) = sine_cosine_terms(&e, &lengths2(&e));
    [0, 1, 2, 3, 4, 5].map(|i| angle_deg(det, l[i], c[i]))
}

/// The smallest dihedral angle in degrees (the `min_dihedral` of
/// [`tet_quality`]), for use on many tetrahedra: the edges are compared by
/// cotangent without trigonometry, and one `atan2` measures the winner.
pub fn min_dihedral_angle(p: &[V; 4]) -> f64 {
    let (e, _) = scaled_edges(p);
    let (l, c, det) = sine_cosine_terms(&e, &lengths2(&e));
    let i = extreme_edge(&l, &c, false);
    angle_deg(det, l[i], c[i])
}

/// Signed volume, `det[b - a, c - a, d - a] / 6`, with verdict's products
/// (`TetVolume`). ±infinity only where the true volume overflows.
pub fn tet_volume(p: &[V; 4]) -> f64 {
    let (e, k) = scaled_edges(p);
    volume_of(&e, k)
}

/// verdict's `side3 % (side2 * side0)` with side0 = ab, side2 = a - c, side3 = ad.
#[inline]
fn jacobian(e: &[V; 6]) -> f64 {
    dot(e[2], cross(neg(e[1]), e[0]))
}

fn volume_of(e: &[V; 6], k: i32) -> f64 {
    // Back to scale in three steps of 2^k, so that only a truly overflowing
    // (underflowing) volume becomes infinite (zero).
    let v = jacobian(e) / 6.0;
    times_pow2(times_pow2(times_pow2(v, k), k), k)
}

/// Every measure of tetrahedron `p` (either orientation).
pub fn tet_quality(p: &[V; 4]) -> TetQuality {
    let (e, k) = scaled_edges(p);
    let l2 = lengths2(&e);
    let (l, c, det) = sine_cosine_terms(&e, &l2);
    let (lo, hi) = (extreme_edge(&l, &c, false), extreme_edge(&l, &c, true));
    TetQuality {
        min_dihedral: angle_deg(det, l[lo], c[lo]),
        max_dihedral: angle_deg(det, l[hi], c[hi]),
        vtk_min_angle: vtk_min_angle(&e),
        radius_ratio: radius_ratio(&e),
        aspect_ratio: aspect_ratio(&e, &l2),
        edge_ratio: edge_ratio(&l2),
        scaled_jacobian: scaled_jacobian(&e, &l2),
        aspect_frobenius: aspect_frobenius(&e),
        aspect_gamma: aspect_gamma(&e, &l2),
        shape: shape(&e),
        volume: volume_of(&e, k),
    }
}

/// verdict's `v_tet_minimum_angle`: `acos` of its six normal pairs.
fn vtk_min_angle(e: &[V; 6]) -> f64 {
    // verdict's `180. * .3183098861837906715377675267450287`: its literal
    // rounds to FRAC_1_PI.
    const NORMAL_COEFF: f64 = 180. * std::f64::consts::FRAC_1_PI;
    let (ab, ad, bc, cd) = (e[0], e[2], e[3], e[5]);
    let n = [cross(ab, bc), cross(ab, ad), cross(ad, cd), cross(bc, cd)];
    let nl = n.map(len);
    let angle = |i: usize, j: usize| {
        let q = nl[i] * nl[j];
        if q == 0.0 {
            return 0.0;
        }
        (dot(n[i], n[j]) / q).clamp(-1.0, 1.0).acos()
    };
    let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
    // verdict's chain of `a < b ? a : b` is a minimum (no NaN: the cosines are clamped).
    let alpha = pairs.iter().map(|&(i, j)| angle(i, j)).fold(f64::INFINITY, f64::min);
    alpha * NORMAL_COEFF
}

/// verdict's `v_tet_radius_ratio`: `|numerator| * area_sum / (108 V^2)`.
fn radius_ratio(e: &[V; 6]) -> f64 {
    let (s0, s1, s2, s3, s4) = (e[0], e[3], neg(e[1]), e[2], e[4]);
    let numerator =
        add(add(mul(dot(s3, s3), cross(s2, s0)), mul(dot(s2, s2), cross(s3, s0))), mul(dot(s0, s0), cross(s3, s2)));
    let area_sum = (len(cross(s2, s0)) + len(cross(s3, s0)) + len(cross(s4, s1)) + len(cross(s3, s2))) * 0.5;
    let volume = jacobian(e) / 6.0;
    if volume == 0.0 {
        return f64::INFINITY;
    }
    len(numerator) * area_sum / (108.0 * volume * volume)
}

/// verdict's `v_tet_aspect_ratio`: `sqrt(6)/12 * hmax * (sum of face
/// cross-product lengths) / |ab · (ac × ad)|`.
fn aspect_ratio(e: &[V; 6], l2: &[f64; 6]) -> f64 {
    let (ab, ac, ad, bc, cd) = (e[0], e[1], e[2], e[3], e[5]);
    let det = dot(ab, cross(ac, ad));
    if det == 0.0 {
        return f64::INFINITY;
    }
    let hm = l2.iter().fold(0.0f64, |m, &x| m.max(x)).sqrt();
    let faces = len(cross(ab, bc)) + len(cross(ab, ad)) + len(cross(ac, ad)) + len(cross(bc, cd));
    let normal_coeff = 6f64.sqrt() / 12.;
    normal_coeff * hm * faces / det.abs()
}

/// verdict's `v_tet_edge_ratio`: `sqrt(Lmax^2 / Lmin^2)`.
fn edge_ratio(l2: &[f64; 6]) -> f64 {
    let min2 = l2.iter().fold(f64::INFINITY, |m, &x| m.min(x));
    let max2 = l2.iter().fold(0.0f64, |m, &x| m.max(x));
    if min2 == 0.0 {
        return f64::INFINITY;
    }
    (max2 / min2).sqrt()
}

/// verdict's `v_tet_scaled_jacobian`: `sqrt(2) det / max(largest corner
/// product of edge lengths, |det|)`.
fn scaled_jacobian(e: &[V; 6], l2: &[f64; 6]) -> f64 {
    let jacobi = jacobian(e);
    // Squared lengths of verdict's side0..side5 = ab, bc, ca, ad, bd, cd.
    let s = [l2[0], l2[3], l2[1], l2[2], l2[4], l2[5]];
    let corner = [s[0] * s[2] * s[3], s[0] * s[1] * s[4], s[1] * s[2] * s[5], s[3] * s[4] * s[5]];
    let mut which = 0;
    for (i, &c) in corner.iter().enumerate().skip(1) {
        if c > corner[which] {
            which = i;
        }
    }
    let length_product = corner[which].sqrt().max(jacobi.abs());
    if length_product == 0.0 {
        return 0.0;
    }
    2f64.sqrt() * jacobi / length_product
}

/// verdict's `v_tet_aspect_frobenius`: `(1.5 sum |u|^2 - sum u · v) / (3 (2 det^2)^(1/3))`.
fn aspect_frobenius(e: &[V; 6]) -> f64 {
    let (u, v, w) = (e[0], e[1], e[2]);
    let det = dot(u, cross(v, w));
    let denominator = 3. * (2. * (det * det)).powf(1. / 3.);
    if denominator == 0.0 {
        return f64::INFINITY;
    }
    let numerator = (dot(u, u) + dot(v, v) + dot(w, w)) * 1.5 - dot(v, u) - dot(w, u) - dot(w, v);
    numerator / denominator
}

/// verdict's `v_tet_aspect_gamma`: `srms^3 / (8.48528137423857 |V|)`.
fn aspect_gamma(e: &[V; 6], l2: &[f64; 6]) -> f64 {
    let volume = (jacobian(e) / 6.0).abs();
    if volume == 0.0 {
        return f64::INFINITY;
    }
    // verdict's side0..side5 order (ab, bc, ca, ad, bd, cd) for the sum.
    let sum = l2[0] + l2[3] + l2[1] + l2[2] + l2[4] + l2[5];
    let srms = (sum / 6.0).sqrt();
    srms.powf(3.0) / (8.48528137423857 * volume)
}

/// verdict's `v_tet_shape`: `3 (sqrt(2) det)^(2/3) / (1.5 sum |e|^2 - sum e · e')`,
/// 0 unless positive.
fn shape(e: &[V; 6]) -> f64 {
    let (e0, e2, e3) = (e[0], neg(e[1]), e[2]);
    let jacobian = dot(e3, cross(e2, e0));
    if jacobian <= 0.0 {
        return 0.0;
    }
    let num = 3. * (2f64.sqrt() * jacobian).powf(2.0 / 3.0);
    let den = 1.5 * (dot(e0, e0) + dot(e2, e2) + dot(e3, e3)) - (dot(e0, neg(e2)) + dot(neg(e2), e3) + dot(e3, e0));
    if den == 0.0 {
        return 0.0;
    }
    (num / den).max(0.0)
}

/// Quality statistics of a set of tetrahedra. For no tetrahedra every
/// [`Summary`] is NaN and the counts and `total_volume` are 0.
#[derive(Clone, Debug, PartialEq)]
pub struct TetQualitySummary {
    pub count: usize,
    /// Of each tetrahedron's smallest dihedral angle: `.min` is the smallest
    /// dihedral angle of all, `.mean` the mean smallest angle.
    pub min_dihedral: Summary,
    /// Of each tetrahedron's largest dihedral angle (`.max` the largest of all).
    pub max_dihedral: Summary,
    pub radius_ratio: Summary,
    pub aspect_ratio: Summary,
    pub edge_ratio: Summary,
    pub scaled_jacobian: Summary,
    pub aspect_frobenius: Summary,
    pub shape: Summary,
    /// Of the signed volumes.
    pub volume: Summary,
    /// Sum of the signed volumes (infinite if it overflows).
    pub total_volume: f64,
    /// Tetrahedra with negative determinant (negative orientation; counted
    /// at every scale, also where the volume underflows to -0).
    pub negative: usize,
    /// Tetrahedra whose determinant, on the scaled edge vectors, is exactly 0.
    pub flat: usize,
}

/// Running minimum, maximum and sum of one measure.
#[derive(Clone, Copy)]
struct Acc {
    min: f64,
    max: f64,
    sum: f64,
}

impl Acc {
    const EMPTY: Acc = Acc { min: f64::INFINITY, max: f64::NEG_INFINITY, sum: 0.0 };

    fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
        self.sum += v;
    }

    fn summary(self, n: usize) -> Summary {
        if n == 0 {
            return Summary { min: f64::NAN, max: f64::NAN, mean: f64::NAN };
        }
        Summary { min: self.min, max: self.max, mean: self.sum / n as f64 }
    }
}

/// The corners of tetrahedron `t`.
///
/// # Panics
/// If an index is out of range of `points`.
#[inline]
fn corners(points: &[V], t: &[u32; 4]) -> [V; 4] {
    t.map(|i| points[i as usize])
}

/// Measures over all `tets` (0-based indices into `points`), without
/// keeping the per-tetrahedron values.
///
/// # Panics
/// If an index is out of range of `points`.
pub fn summarize(points: &[V], tets: &[[u32; 4]]) -> TetQualitySummary {
    let mut acc = [Acc::EMPTY; 9];
    let (mut negative, mut flat) = (0, 0);
    for t in tets {
        let q = tet_quality(&corners(points, t));
        let v = [
            q.min_dihedral,
            q.max_dihedral,
            q.radius_ratio,
            q.aspect_ratio,
            q.edge_ratio,
            q.scaled_jacobian,
            q.aspect_frobenius,
            q.shape,
            q.volume,
        ];
        for (a, x) in acc.iter_mut().zip(v) {
            a.add(x);
        }
        negative += usize::from(q.scaled_jacobian < 0.0);
        flat += usize::from(q.scaled_jacobian == 0.0);
    }
    let n = tets.len();
    let s = acc.map(|a| a.summary(n));
    TetQualitySummary {
        count: n,
        min_dihedral: s[0],
        max_dihedral: s[1],
        radius_ratio: s[2],
        aspect_ratio: s[3],
        edge_ratio: s[4],
        scaled_jacobian: s[5],
        aspect_frobenius: s[6],
        shape: s[7],
        volume: s[8],
        total_volume: acc[8].sum,
        negative,
        flat,
    }
}

/// Histogram of per-tetrahedron smallest dihedral angles: bin `i` counts
/// angles in `[i * bin_deg, (i + 1) * bin_deg)`, with
/// `ceil(acos(1/3) / bin_deg)` bins ([`REGULAR_DIHEDRAL_DEG`], the largest
/// possible, goes to the last bin).
///
/// # Panics
/// If `bin_deg` is not positive and finite, or an index is out of range of `points`.
pub fn min_dihedral_histogram(points: &[V], tets: &[[u32; 4]], bin_deg: f64) -> Vec<usize> {
    assert!(bin_deg > 0.0 && bin_deg.is_finite(), "bin width must be positive, got {bin_deg}");
    let bins = ((REGULAR_DIHEDRAL_DEG / bin_deg).ceil() as usize).max(1);
    let mut h = vec![0; bins];
    for t in tets {
        let a = min_dihedral_angle(&corners(points, t));
        h[((a / bin_deg) as usize).min(bins - 1)] += 1;
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::Rng;

    const S2: f64 = std::f64::consts::SQRT_2;

    /// Regular tetrahedron with unit edges, positive.
    fn regular() -> [V; 4] {
        let h = 3f64.sqrt();
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, h / 2.0, 0.0], [0.5, h / 6.0, (2.0f64 / 3.0).sqrt()]]
    }

    /// The Kuhn (Freudenthal) tetrahedron of the unit cube, positive.
    const KUHN: [V; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]];

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
    }

    fn random_tet(rng: &mut Rng) -> [V; 4] {
        [0; 4].map(|_| [0; 3].map(|_| 2.0 * rng.uniform() - 1.0))
    }

    /// The scale-invariant measures.
    fn shape_values(q: &TetQuality) -> [f64; 10] {
        [
            q.min_dihedral,
            q.max_dihedral,
            q.vtk_min_angle,
            q.radius_ratio,
            q.aspect_ratio,
            q.edge_ratio,
            q.scaled_jacobian,
            q.aspect_frobenius,
            q.aspect_gamma,
            q.shape,
        ]
    }

    #[test]
    fn regular_is_ideal() {
        let p = regular();
        let q = tet_quality(&p);
        let theta = (1.0f64 / 3.0).acos().to_degrees();
        assert!(close(theta, REGULAR_DIHEDRAL_DEG, 1e-15));
        for a in dihedral_angles(&p) {
            assert!(close(a, theta, 1e-13), "{a}");
        }
        for a in [q.min_dihedral, q.max_dihedral, q.vtk_min_angle] {
            assert!(close(a, theta, 1e-13), "{q:?}");
        }
        for v in [q.radius_ratio, q.aspect_ratio, q.edge_ratio, q.scaled_jacobian, q.aspect_frobenius, q.shape] {
            assert!(close(v, 1.0, 1e-14), "{q:?}");
        }
        // verdict's 8.48528137423857 is 6 sqrt(2) to 15 digits only.
        assert!(close(q.aspect_gamma, 1.0, 1e-13), "{q:?}");
        assert!(close(q.volume, 1.0 / (6.0 * S2), 1e-15));
        assert!(close(tet_volume(&p), q.volume, 0.0));
    }

    #[test]
    fn kuhn_known_values() {
        let a = dihedral_angles(&KUHN);
        for (got, want) in a.iter().zip([45.0, 90.0, 60.0, 90.0, 90.0, 45.0]) {
            assert!(close(*got, want, 1e-14), "{a:?}");
        }
        let q = tet_quality(&KUHN);
        assert!(close(q.min_dihedral, 45.0, 1e-14) && close(q.max_dihedral, 90.0, 1e-14));
        assert!(close(q.vtk_min_angle, 45.0, 1e-13));
        assert_eq!(min_dihedral_angle(&KUHN), q.min_dihedral);
        assert_eq!(q.volume, 1.0 / 6.0);
        let s3 = 3f64.sqrt();
        assert!(close(q.edge_ratio, s3, 1e-15));
        // Longest edge sqrt(3), faces' cross products 1, sqrt2, sqrt2, 1, det 1.
        assert!(close(q.aspect_ratio, 6f64.sqrt() / 12.0 * s3 * (2.0 + 2.0 * S2), 1e-15));
        // R = sqrt(3)/2, r = 3V / (total area 1 + sqrt2).
        assert!(close(q.radius_ratio, s3 * (1.0 + S2) / 3.0, 1e-15));
        // Largest corner product: 1 * sqrt2 * sqrt3 at corner 0 (or 3).
        assert!(close(q.scaled_jacobian, S2 / (S2 * s3), 1e-15));
        assert!(close(q.shape, 1.0 / q.aspect_frobenius, 1e-14));
    }

    #[test]
    fn vtk_min_angle_supplements_at_ac_and_bd() {
        // A dihedral angle of about 155° at ac: VTK's TetMinAngle is 25°,
        // the smallest dihedral angle 46° (checked against VTK 9.1).
        let p = [
            [0.43021405023043924, 0.41749414275387764, -0.500133379662431],
            [0.8627837462896732, -0.030132878981459887, -0.8283559029986938],
            [0.5021024815117301, 0.28842012963340613, -0.2012896475679682],
            [-0.9894249990207571, 0.6820264504885816, 0.8408761126194713],
        ];
        let q = tet_quality(&p);
        assert!(close(q.vtk_min_angle, 24.878054136653788, 1e-12), "{q:?}");
        assert!(close(q.min_dihedral, 46.16207539456156, 1e-12), "{q:?}");
        let a = dihedral_angles(&p);
        let verdict = [a[0], 180.0 - a[1], a[3], a[2], 180.0 - a[4], a[5]];
        assert!(close(verdict.iter().fold(f64::INFINITY, |m, &x| m.min(x)), q.vtk_min_angle, 1e-12));
    }

    #[test]
    fn tiny_angles_keep_their_digits() {
        // A cap: apex h over (y, y, 0); the faces through the x and y axes
        // meet the base at exactly atan(h / y).
        for h in [1e-3, 1e-8, 1e-12, 1e-15] {
            let y: f64 = 1.0 / 3.0;
            let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [y, y, h]];
            let want = (h / y).atan().to_degrees();
            let a = dihedral_angles(&p);
            assert!(close(a[0], want, 1e-13 * want) && close(a[1], want, 1e-13 * want), "{a:?} vs {want}");
            assert!(close(min_dihedral_angle(&p), want, 1e-13 * want));
            assert!(a.iter().all(|x| x.is_finite() && *x > 0.0 && *x < 180.0));
        }
    }

    #[test]
    fn dihedral_angles_match_an_independent_formula() {
        let mut rng = Rng::new(7);
        for _ in 0..2000 {
            let p = random_tet(&mut rng);
            let a = dihedral_angles(&p);
            for (k, [i, j]) in TET_EDGES.into_iter().enumerate() {
                // Angle between the other two corners projected on the plane
                // normal to edge ij.
                let [m, n] = [0, 1, 2, 3].into_iter().filter(|&x| x != i && x != j).collect::<Vec<_>>()[..] else {
                    unreachable!()
                };
                let e = sub(p[j], p[i]);
                let proj = |x: V| {
                    let u = sub(x, p[i]);
                    sub(u, mul(dot(u, e) / dot(e, e), e))
                };
                let (u, w) = (proj(p[m]), proj(p[n]));
                let want = (dot(u, w) / (len(u) * len(w))).clamp(-1.0, 1.0).acos().to_degrees();
                assert!((a[k] - want).abs() < 1e-6, "edge {k}: {} vs {want} in {p:?}", a[k]);
            }
            let q = tet_quality(&p);
            let (lo, hi) = a.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
            assert_eq!((q.min_dihedral, q.max_dihedral), (lo, hi), "{p:?}");
            assert_eq!(min_dihedral_angle(&p), lo);
            assert!(lo <= REGULAR_DIHEDRAL_DEG + 1e-12);
        }
    }

    #[test]
    fn scale_invariant_to_the_bit() {
        let mut rng = Rng::new(11);
        let mut tets: Vec<[V; 4]> = (0..300).map(|_| random_tet(&mut rng)).collect();
        tets.extend([regular(), KUHN]);
        // 2^-465 ~ 1e-140 and 2^498 ~ 1e150 (coordinates below MAX_COORDINATE).
        for p in tets {
            let q = tet_quality(&p);
            for k in [-465, -200, -1, 3, 100, 498] {
                let s = times_pow2(1.0, k);
                let ps = p.map(|v| v.map(|c| c * s));
                let qs = tet_quality(&ps);
                assert_eq!(shape_values(&q), shape_values(&qs), "{p:?} at 2^{k}");
                assert_eq!(dihedral_angles(&p), dihedral_angles(&ps));
                assert_eq!(min_dihedral_angle(&ps), q.min_dihedral);
                // Volume exact where it is a normal number, else inf / 0.
                let want = times_pow2(times_pow2(times_pow2(q.volume, k), k), k);
                assert_eq!(qs.volume, want, "{p:?} at 2^{k}");
            }
            // And at 1e150 / 1e-140 (not powers of two): to rounding.
            for s in [1e150, 1e-140] {
                let qs = tet_quality(&p.map(|v| v.map(|c| c * s)));
                for (a, b) in shape_values(&q).into_iter().zip(shape_values(&qs)) {
                    assert!(a.is_finite() && (a - b).abs() <= 1e-9 * a.abs().max(1.0), "{a} vs {b} at {s}");
                }
            }
        }
        let huge = tet_quality(&regular().map(|v| v.map(|c| c * 1e150)));
        assert_eq!(huge.volume, f64::INFINITY);
        let tiny = tet_quality(&regular().map(|v| v.map(|c| c * 1e-140)));
        assert_eq!(tiny.volume, 0.0);
        assert!(close(tiny.radius_ratio, 1.0, 1e-14) && close(huge.radius_ratio, 1.0, 1e-14));
    }

    #[test]
    fn symmetric_measures_ignore_corner_order() {
        let mut rng = Rng::new(3);
        for _ in 0..500 {
            let p = random_tet(&mut rng);
            let q = tet_quality(&p);
            for (perm, even) in
                [([1, 2, 0, 3], true), ([3, 2, 1, 0], true), ([1, 0, 2, 3], false), ([0, 1, 3, 2], false)]
            {
                let r = tet_quality(&perm.map(|i| p[i]));
                let s = if even { 1.0 } else { -1.0 };
                for (a, b) in [
                    (q.min_dihedral, r.min_dihedral),
                    (q.max_dihedral, r.max_dihedral),
                    (q.radius_ratio, r.radius_ratio),
                    (q.aspect_ratio, r.aspect_ratio),
                    (q.edge_ratio, r.edge_ratio),
                    (q.aspect_frobenius, r.aspect_frobenius),
                    (q.aspect_gamma, r.aspect_gamma),
                    (q.scaled_jacobian, s * r.scaled_jacobian),
                    (q.volume, s * r.volume),
                ] {
                    assert!(close(a, b, 1e-9), "{a} vs {b} for {perm:?} of {p:?}");
                }
            }
        }
    }

    #[test]
    fn degenerate_tetrahedra_give_no_nan() {
        let flat = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, 0.3, 0.0]];
        let slab = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let collinear = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [0.0, 1.0, 0.0]];
        let repeated = [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let point = [[5.0, 5.0, 5.0]; 4];
        for p in [flat, slab, collinear, repeated, point] {
            let q = tet_quality(&p);
            assert!(shape_values(&q).iter().chain(&[q.volume]).all(|v| !v.is_nan()), "{q:?}");
            assert!(dihedral_angles(&p).iter().all(|a| *a == 0.0 || *a == 180.0), "{:?}", dihedral_angles(&p));
            assert_eq!(
                (q.min_dihedral, q.vtk_min_angle, q.volume, q.scaled_jacobian, q.shape),
                (0.0, 0.0, 0.0, 0.0, 0.0)
            );
            assert_eq!(
                (q.radius_ratio, q.aspect_ratio, q.aspect_frobenius, q.aspect_gamma),
                (f64::INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY)
            );
            assert_eq!(min_dihedral_angle(&p), 0.0);
        }
        assert_eq!(tet_quality(&flat).max_dihedral, 180.0);
        assert_eq!(tet_quality(&flat).edge_ratio, (2.0f64 / 0.18).sqrt());
        assert_eq!(tet_quality(&repeated).edge_ratio, f64::INFINITY);
    }

    /// The six Kuhn tetrahedra of the unit cube (one per axis order), positive.
    fn kuhn_cube() -> (Vec<V>, Vec<[u32; 4]>) {
        let points: Vec<V> = (0..8).map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64]).collect();
        let mut tets = Vec::new();
        for order in [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
            let mut t = [0u32; 4];
            for (k, axis) in order.into_iter().enumerate() {
                t[k + 1] = t[k] | (1 << axis);
            }
            if tet_volume(&corners(&points, &t)) < 0.0 {
                t.swap(2, 3);
            }
            tets.push(t);
        }
        (points, tets)
    }

    #[test]
    fn summary_and_histogram() {
        let (points, tets) = kuhn_cube();
        let s = summarize(&points, &tets);
        assert_eq!((s.count, s.negative, s.flat), (6, 0, 0));
        assert!(close(s.total_volume, 1.0, 1e-15));
        assert!(close(s.min_dihedral.min, 45.0, 1e-14) && close(s.min_dihedral.mean, 45.0, 1e-14));
        assert!(close(s.max_dihedral.max, 90.0, 1e-14));
        assert!(close(s.edge_ratio.max, 3f64.sqrt(), 1e-15) && close(s.volume.mean, 1.0 / 6.0, 1e-15));
        assert_eq!(min_dihedral_histogram(&points, &tets, 10.0), vec![0, 0, 0, 0, 6, 0, 0, 0]);
        assert_eq!(min_dihedral_histogram(&points, &tets, 45.0), vec![0, 6]);
        let inverted: Vec<[u32; 4]> = tets.iter().map(|t| [t[1], t[0], t[2], t[3]]).collect();
        let s = summarize(&points, &inverted);
        assert!(s.negative == 6 && close(s.total_volume, -1.0, 1e-15));

        let empty = summarize(&points, &[]);
        assert_eq!((empty.count, empty.total_volume, empty.negative), (0, 0.0, 0));
        assert!(empty.min_dihedral.min.is_nan() && empty.shape.mean.is_nan());
    }
}
