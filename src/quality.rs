//! Triangle quality measures and the similarity regions of the thesis (§4.2).
//!
//! The measures use the definitions of VTK's `vtkMeshQuality`, i.e. of the
//! verdict library (`V_TriMetric.cpp`, as shipped in VTK 9.1), so a lepp mesh
//! and the same mesh in VTK/ParaView report the same numbers
//! (`tests/vtk_quality.rs` checks this against a real VTK). Where verdict's
//! floating-point evaluation is ill-conditioned (cross products and `acos` of
//! nearly flat triangles) we evaluate the very same expressions on the very same
//! difference vectors, so the rounding agrees too.
//!
//! Two deliberate departures, both only for (nearly) degenerate input:
//! * verdict guards its denominators with an *absolute* threshold
//!   (`VERDICT_DBL_MIN = 1e-30`) and answers `VERDICT_DBL_MAX = 1e30`, which
//!   makes its ratios scale-dependent for triangles with area below ~1e-15. We
//!   guard only an exactly zero denominator and answer `f64::INFINITY` for the
//!   ratios (aspect, radius, edge ratio) and 0 for shape and scaled Jacobian.
//! * verdict clamps every value to ±1e30; we do not.
//!
//! The radius ratio's products are regrouped so that nothing overflows for
//! coordinates up to [`crate::limits::MAX_COORDINATE`].
//!
//! Sources: verdict's `V_TriMetric.cpp` and `VerdictVector.cpp`
//! (sandialabs/verdict, Kitware/VTK `ThirdParty/verdict`) and VTK's
//! `vtkMeshQuality.cxx`, which passes the three corners straight to them.

use crate::geometry::{edge_keys, edges_by_length, signed_area, EDGE_CORNERS};
use crate::mesh::Mesh;
use std::f64::consts::PI;

/// The eight `vtkMeshQuality` triangle measures of one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleQuality {
    /// Smallest interior angle, degrees (`TriangleMinAngle`; 60 equilateral).
    /// verdict's `acos` formula: for needles below ~1e-6° prefer
    /// [`crate::geometry::min_angle`], which is accurate there.
    pub min_angle: f64,
    /// Largest interior angle, degrees (`TriangleMaxAngle`; 60 equilateral).
    /// Same `acos` caveat near 180°.
    pub max_angle: f64,
    /// `Lmax (a + b + c) / (4 sqrt(3) A)` = `Lmax / (2 sqrt(3) r)`
    /// (`TriangleAspectRatio`; 1 equilateral, grows without bound).
    pub aspect_ratio: f64,
    /// `R / (2 r)` = `a b c (a + b + c) / (16 A^2)` (`TriangleRadiusRatio`; 1 equilateral).
    pub radius_ratio: f64,
    /// `Lmax / Lmin` (`TriangleEdgeRatio`; 1 equilateral).
    pub edge_ratio: f64,
    /// `4 sqrt(3) A / (a^2 + b^2 + c^2)`, the inverse condition number of the
    /// Jacobian relative to the equilateral triangle (`TriangleShape`; 1 equilateral, 0 flat).
    pub shape: f64,
    /// `2 A / (sin(60°) * largest product of two edge lengths)` = `sin(alpha) / sin(60°)`,
    /// alpha the smallest angle (the two longest edges meet there)
    /// (`TriangleScaledJacobian`; 1 equilateral). Unsigned: VTK 9.1 reports the
    /// same positive value for clockwise triangles (lepp stores them CCW anyway).
    pub scaled_jacobian: f64,
    /// Area, unsigned (`TriangleArea`).
    pub area: f64,
}

type V = [f64; 2];

#[inline]
fn sub(p: V, q: V) -> V {
    [p[0] - q[0], p[1] - q[1]]
}

#[inline]
fn dot(u: V, v: V) -> f64 {
    u[0] * v[0] + u[1] * v[1]
}

/// z of verdict's 3-D cross product `u * v` (its x and y are 0 in the plane).
#[inline]
fn cross(u: V, v: V) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

#[inline]
fn len(u: V) -> f64 {
    dot(u, u).sqrt()
}

/// verdict's `VerdictVector::interior_angle`, in degrees: `acos` of the
/// normalised dot product. Kept instead of `geometry::angles` (atan2) because
/// `acos` loses digits near 0° and 180° (a 1e-7° angle comes out as 0) and we
/// want VTK's numbers, not better ones.
fn interior_angle(u: V, v: V) -> f64 {
    let c = (dot(u, v) / (len(u) * len(v))).clamp(-1.0, 1.0);
    // verdict's operation order, `(rad * 180) / pi`, not `to_degrees`.
    (c.acos() * 180.0) / PI
}

/// verdict's `tri_minimum_angle` / `tri_maximum_angle`: the angle opposite the
/// shortest (longest) side, first side winning ties, 0 if a side has length 0.
fn extreme_angle(p: &[V; 3], largest: bool) -> f64 {
    let s = [sub(p[1], p[0]), sub(p[2], p[1]), sub(p[2], p[0])];
    let l = s.map(|v| dot(v, v));
    if l.contains(&0.0) {
        return 0.0;
    }
    let beats = |a: f64, b: f64| if largest { a > b } else { a < b };
    let mut k = 0;
    if beats(l[1], l[0]) {
        k = 1;
    }
    if beats(l[2], l[k]) {
        k = 2;
    }
    match k {
        0 => interior_angle(s[2], s[1]),
        1 => interior_angle(s[0], s[2]),
        _ => interior_angle(s[0], [-s[1][0], -s[1][1]]),
    }
}

/// All eight measures of triangle `p` (either orientation).
pub fn triangle_quality(p: &[V; 3]) -> TriangleQuality {
    let sqrt3 = 3f64.sqrt();
    // Sides as verdict's aspect/radius/edge ratios take them: a = p1 - p0,
    // b = p2 - p1, c = p0 - p2; twice the area from a x b.
    let (a, b, c) = (sub(p[1], p[0]), sub(p[2], p[1]), sub(p[0], p[2]));
    let l2 = [dot(a, a), dot(b, b), dot(c, c)];
    let [a1, b1, c1] = l2.map(f64::sqrt);
    let perimeter = a1 + b1 + c1;
    let hmax = a1.max(b1).max(c1);
    let (max2, min2) = (l2[0].max(l2[1]).max(l2[2]), l2[0].min(l2[1]).min(l2[2]));
    let area2 = cross(a, b).abs();
    let ratio = |num: f64| if area2 == 0.0 { f64::INFINITY } else { num };

    // Radius ratio is verdict's `a b c (a + b + c) / (4 |a x b|^2)`, regrouped
    // as two quotients so no product exceeds (length)^2.
    let radius_ratio = ratio(0.25 * (a1 * b1 / area2) * (c1 * perimeter / area2));
    // verdict's sqrt(Lmax^2 / Lmin^2), rather than Lmax / Lmin, to round alike.
    let edge_ratio = if min2 == 0.0 { f64::INFINITY } else { (max2 / min2).sqrt() };

    // Shape: 1 / condition number, with v1 = p1 - p0, v2 = p2 - p0.
    let (v1, v2) = (sub(p[1], p[0]), sub(p[2], p[0]));
    let jac = cross(v1, v2).abs();
    let shape = if jac == 0.0 { 0.0 } else { 1.0 / ((dot(v1, v1) + dot(v2, v2) - dot(v1, v2)) / (jac * sqrt3)) };

    // Scaled Jacobian: verdict builds its cross product from differences of
    // edge vectors; we follow it so near-flat triangles round the same way.
    let e = [sub(p[1], p[0]), sub(p[2], p[0]), sub(p[2], p[1])];
    let el = e.map(len);
    let max_product = (el[0] * el[1]).max((el[1] * el[2]).max(el[0] * el[2]));
    let sj_cross = cross(sub(e[1], e[0]), sub(e[2], e[0])).abs();
    let scaled_jacobian = if max_product == 0.0 { 0.0 } else { sj_cross * (2.0 / sqrt3) / max_product };

    TriangleQuality {
        min_angle: extreme_angle(p, false),
        max_angle: extreme_angle(p, true),
        aspect_ratio: ratio(sqrt3 / 6.0 * hmax * perimeter / area2),
        radius_ratio,
        edge_ratio,
        shape,
        scaled_jacobian,
        // Same products as verdict's 0.5 |(p1 - p0) x (p2 - p0)|.
        area: signed_area(p).abs(),
    }
}

/// The seven similarity regions of Table 4.1 (thesis §4.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimilarityRegion {
    I,
    II,
    III,
    IVa,
    IVb,
    V,
    VI,
}

impl SimilarityRegion {
    /// All regions, in the order of [`MeshQuality::regions`].
    pub const ALL: [SimilarityRegion; 7] = [Self::I, Self::II, Self::III, Self::IVa, Self::IVb, Self::V, Self::VI];

    /// Position in [`SimilarityRegion::ALL`] and [`MeshQuality::regions`].
    #[inline]
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The lengths that decide the region, all squared and multiplied by 4 so
/// that halves and the midpoint need no division: `(AB^2, 4CD^2, 4CA^2, CB^2)`
/// = `(4AD^2, 4CD^2, 4CA^2, 4(CB/2)^2)`.
fn region_lengths(p: &[V; 3]) -> (f64, f64, f64, f64) {
    // Edges named as the bisection code names them: AB longest under the
    // admissible total order, BC midsize, CA shortest, C the corner opposite AB.
    let order = edges_by_length(p);
    let k = edge_keys(p);
    let c = p[order[0]];
    let [a, b] = EDGE_CORNERS[order[0]].map(|i| p[i]);
    // 2C - (A + B) = 2(C - D): symmetric in A and B, and accurate when C is
    // close to D (where Apollonius' formula would cancel).
    let cd = [2.0 * c[0] - (a[0] + b[0]), 2.0 * c[1] - (a[1] + b[1])];
    (k[order[0]].len2(), dot(cd, cd), 4.0 * k[order[2]].len2(), k[order[1]].len2())
}

/// Similarity region of Table 4.1. With `t(ABC)` named by
/// [`edges_by_length`] (AB longest, BC midsize, CA shortest) and `D` the
/// midpoint of AB, the region is the order of `AD`, `CD`, `CA`:
///
/// | region | order | | region | order |
/// |---|---|---|---|---|
/// | I | AD ≤ CD ≤ CA | | IV.a | CD ≤ CA ≤ AD |
/// | II | AD ≤ CA ≤ CD | | IV.b | CA ≤ CD ≤ AD |
/// | III | CA ≤ AD ≤ CD | | V / VI | CD ≤ AD ≤ CA, CD < CB/2 / CD ≥ CB/2 |
///
/// Ties (boundaries) are resolved in this order: if CA ties for the largest of
/// the three, the triangle is in I, V or VI (the quasi-equilateral side); an
/// AD = CD tie counts as CD larger (I, or II/III); CD = CB/2 goes to VI;
/// CA = AD in II/III goes to II; CA = CD in IV goes to IV.a. Consequently
/// [`is_quasi_equilateral`] holds exactly for I and VI, boundaries included.
/// The right isosceles triangle (AD = CD < CA, on the I / VI boundary) is in I.
pub fn similarity_region(p: &[V; 3]) -> SimilarityRegion {
    use SimilarityRegion::*;
    let (ad, cd, ca, cb) = region_lengths(p);
    if ca >= ad && ca >= cd {
        if cd >= ad {
            I
        } else if cd >= cb {
            VI
        } else {
            V
        }
    } else if cd >= ad {
        if ca >= ad {
            II
        } else {
            III
        }
    } else if ca >= cd {
        IVa
    } else {
        IVb
    }
}

/// Def. 2.8: with M the midpoint of the longest edge AB,
/// `|AC| >= |AB|/2`, `|AC| >= |CM|` and `|CM| >= |CB|/2` (closed
/// inequalities). Equivalent to region I or VI, boundaries included; such a
/// triangle has smallest angle above 27.89°.
pub fn is_quasi_equilateral(p: &[V; 3]) -> bool {
    let (ad, cd, ca, cb) = region_lengths(p);
    ca >= ad && ca >= cd && cd >= cb
}

/// Minimum, maximum and mean of one measure over a mesh (all NaN for an
/// empty mesh).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
}

impl Summary {
    fn of(values: impl Iterator<Item = f64>) -> Summary {
        let (mut min, mut max, mut sum, mut n) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0usize);
        for v in values {
            min = min.min(v);
            max = max.max(v);
            sum += v;
            n += 1;
        }
        if n == 0 {
            return Summary { min: f64::NAN, max: f64::NAN, mean: f64::NAN };
        }
        Summary { min, max, mean: sum / n as f64 }
    }
}

/// Quality statistics of a whole mesh. For an empty mesh every [`Summary`] is
/// NaN and the counts and `total_area` are 0.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshQuality {
    pub num_triangles: usize,
    pub min_angle: Summary,
    pub max_angle: Summary,
    pub aspect_ratio: Summary,
    pub radius_ratio: Summary,
    pub edge_ratio: Summary,
    pub shape: Summary,
    pub scaled_jacobian: Summary,
    pub area: Summary,
    pub total_area: f64,
    /// Number of quasi-equilateral triangles (R_QE = this / `num_triangles`).
    pub quasi_equilateral: usize,
    /// Triangles per region, indexed by [`SimilarityRegion::index`].
    pub regions: [usize; 7],
}

/// Measures, quasi-equilateral count and region histogram over all triangles.
pub fn mesh_quality(mesh: &Mesh) -> MeshQuality {
    let n = mesh.num_triangles();
    let mut q = Vec::with_capacity(n);
    let mut regions = [0; 7];
    let mut quasi_equilateral = 0;
    for t in 0..n as u32 {
        let p = mesh.points(t);
        q.push(triangle_quality(&p));
        let r = similarity_region(&p);
        regions[r.index()] += 1;
        quasi_equilateral += usize::from(matches!(r, SimilarityRegion::I | SimilarityRegion::VI));
    }
    let s = |f: fn(&TriangleQuality) -> f64| Summary::of(q.iter().map(f));
    MeshQuality {
        num_triangles: n,
        min_angle: s(|x| x.min_angle),
        max_angle: s(|x| x.max_angle),
        aspect_ratio: s(|x| x.aspect_ratio),
        radius_ratio: s(|x| x.radius_ratio),
        edge_ratio: s(|x| x.edge_ratio),
        shape: s(|x| x.shape),
        scaled_jacobian: s(|x| x.scaled_jacobian),
        area: s(|x| x.area),
        total_area: q.iter().map(|x| x.area).sum(),
        quasi_equilateral,
        regions,
    }
}

/// Histogram of per-triangle minimum angles (VTK's `TriangleMinAngle`):
/// bin `i` counts angles in `[i * bin_deg, (i + 1) * bin_deg)`, with
/// `ceil(60 / bin_deg)` bins; 60° (the largest possible) goes to the last bin.
///
/// # Panics
/// If `bin_deg` is not positive and finite.
pub fn angle_histogram(mesh: &Mesh, bin_deg: f64) -> Vec<usize> {
    assert!(bin_deg > 0.0 && bin_deg.is_finite(), "bin width must be positive, got {bin_deg}");
    let bins = ((60.0 / bin_deg).ceil() as usize).max(1);
    let mut h = vec![0; bins];
    for t in 0..mesh.num_triangles() as u32 {
        let a = triangle_quality(&mesh.points(t)).min_angle;
        h[((a / bin_deg) as usize).min(bins - 1)] += 1;
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const EQ: [V; 3] = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.866_025_403_784_438_6]];

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
    }

    /// Triangle with angle `alpha` at B, `beta` at A (degrees), AB = 1 on the x axis.
    fn by_angles(alpha: f64, beta: f64) -> [V; 3] {
        let gamma = 180.0 - alpha - beta;
        let ca = alpha.to_radians().sin() / gamma.to_radians().sin();
        let b = beta.to_radians();
        [[0.0, 0.0], [1.0, 0.0], [ca * b.cos(), ca * b.sin()]]
    }

    #[test]
    fn equilateral_is_ideal() {
        let q = triangle_quality(&EQ);
        for v in [q.aspect_ratio, q.radius_ratio, q.edge_ratio, q.shape, q.scaled_jacobian] {
            assert!(close(v, 1.0, 1e-14), "{q:?}");
        }
        assert!(close(q.min_angle, 60.0, 1e-13) && close(q.max_angle, 60.0, 1e-13));
        assert!(close(q.area, 3f64.sqrt() / 4.0, 1e-15));
        assert_eq!(similarity_region(&EQ), SimilarityRegion::I);
        assert!(is_quasi_equilateral(&EQ));
    }

    #[test]
    fn right_isosceles_known_values() {
        let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let q = triangle_quality(&p);
        let s2 = 2f64.sqrt();
        let s3 = 3f64.sqrt();
        assert!(close(q.min_angle, 45.0, 1e-14) && close(q.max_angle, 90.0, 1e-14));
        // Lmax (a+b+c) / (4 sqrt3 A) with A = 1/2.
        assert!(close(q.aspect_ratio, s2 * (2.0 + s2) / (2.0 * s3), 1e-15));
        // R = sqrt2/2, r = (2 - sqrt2)/2: R / 2r = (1 + sqrt2)/2.
        assert!(close(q.radius_ratio, (1.0 + s2) / 2.0, 1e-15));
        assert!(close(q.edge_ratio, s2, 1e-15));
        assert!(close(q.shape, 4.0 * s3 * 0.5 / 4.0, 1e-15));
        // Two longest edges meet at 45°: sin45 / sin60.
        assert!(close(q.scaled_jacobian, (0.5 * s2) / (0.5 * s3), 1e-15));
        assert_eq!(q.area, 0.5);
        // AD = CD = AB/2 < CA: on the I / VI boundary, counted as I.
        assert_eq!(similarity_region(&p), SimilarityRegion::I);
        assert!(is_quasi_equilateral(&p));
        // Clockwise: same values (VTK's convention, see the struct docs).
        assert_eq!(triangle_quality(&[p[0], p[2], p[1]]).scaled_jacobian, q.scaled_jacobian);
    }

    #[test]
    fn degenerate_triangles() {
        let flat = triangle_quality(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]);
        assert_eq!((flat.min_angle, flat.max_angle), (0.0, 180.0));
        assert_eq!((flat.aspect_ratio, flat.radius_ratio), (f64::INFINITY, f64::INFINITY));
        assert_eq!((flat.shape, flat.scaled_jacobian, flat.area, flat.edge_ratio), (0.0, 0.0, 0.0, 2.0));
        let point = triangle_quality(&[[1.0, 1.0], [1.0, 1.0], [2.0, 0.0]]);
        assert_eq!((point.min_angle, point.max_angle, point.edge_ratio), (0.0, 0.0, f64::INFINITY));
    }

    #[test]
    fn regions_of_known_triangles() {
        use SimilarityRegion::*;
        // Angles (alpha, beta) chosen inside one row of Table 4.1 each; the
        // edge orders were checked by hand.
        for (alpha, beta, want) in [
            (50.0, 60.0, I),
            (35.0, 70.0, II),
            (20.0, 75.0, III),
            (20.0, 40.0, IVa),
            (5.0, 60.0, IVb),
            (25.0, 30.0, V),
            (35.0, 45.0, VI),
        ] {
            let p = by_angles(alpha, beta);
            assert_eq!(similarity_region(&p), want, "angles {alpha}, {beta}");
            assert_eq!(is_quasi_equilateral(&p), matches!(want, I | VI));
        }
        // Needles: apex over the middle of the long edge (V), near one end (IV).
        assert_eq!(similarity_region(&[[0.0, 0.0], [1.0, 0.0], [0.5, 0.01]]), V);
        assert_eq!(similarity_region(&[[0.0, 0.0], [1.0, 0.0], [0.01, 0.01]]), IVb);
        assert_eq!(similarity_region(&[[0.0, 0.0], [1.0, 0.0], [0.3, 0.1]]), IVa);
    }

    #[test]
    fn mesh_statistics() {
        let m = Mesh::from_triangles(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], &[[0, 1, 2], [0, 2, 3]])
            .unwrap();
        let q = mesh_quality(&m);
        assert_eq!((q.num_triangles, q.quasi_equilateral, q.regions), (2, 2, [2, 0, 0, 0, 0, 0, 0]));
        assert!(close(q.total_area, 1.0, 1e-15) && close(q.min_angle.mean, 45.0, 1e-14));
        assert_eq!(q.max_angle.max, 90.0);
        let h = angle_histogram(&m, 10.0);
        assert_eq!(h, vec![0, 0, 0, 0, 2, 0]);
        assert_eq!(angle_histogram(&m, 30.0), vec![0, 2]);

        let empty = mesh_quality(&Mesh::from_triangles(vec![], &[]).unwrap());
        assert_eq!((empty.num_triangles, empty.total_area, empty.quasi_equilateral), (0, 0.0, 0));
        assert!(empty.shape.min.is_nan() && empty.area.mean.is_nan());
    }

    /// Triangles with smallest angle above 1°, where `acos` is well conditioned.
    fn triangle() -> impl Strategy<Value = [V; 3]> {
        prop::array::uniform3(prop::array::uniform2(-10.0..10.0f64))
            .prop_filter("not too flat", |p| crate::geometry::min_angle(p) > 1f64.to_radians())
    }

    proptest! {
        #[test]
        fn invariant_under_similarity(p in triangle(), theta in 0.0..std::f64::consts::TAU,
                                      scale_exp in -6i32..6, shift in prop::array::uniform2(-100.0..100.0f64)) {
            let (s, c) = theta.sin_cos();
            let k = 10f64.powi(scale_exp);
            let map = |v: V| [k * (c * v[0] - s * v[1] + shift[0]), k * (s * v[0] + c * v[1] + shift[1])];
            let q0 = triangle_quality(&p);
            let q1 = triangle_quality(&p.map(map));
            // Angles in degrees (absolute); the rest relative.
            prop_assert!((q0.min_angle - q1.min_angle).abs() < 1e-8);
            prop_assert!((q0.max_angle - q1.max_angle).abs() < 1e-8);
            for (a, b) in [(q0.aspect_ratio, q1.aspect_ratio), (q0.radius_ratio, q1.radius_ratio),
                           (q0.edge_ratio, q1.edge_ratio), (q0.shape, q1.shape),
                           (q0.scaled_jacobian, q1.scaled_jacobian), (q0.area * k * k, q1.area)] {
                prop_assert!((a - b).abs() <= 1e-8 * a.abs().max(b.abs()), "{a} vs {b}");
            }
            // Corner order and orientation do not matter at all for the region.
            let r = similarity_region(&p);
            prop_assert_eq!(r, similarity_region(&[p[1], p[2], p[0]]));
            prop_assert_eq!(r, similarity_region(&[p[0], p[2], p[1]]));
            // Exact power-of-two scaling keeps every comparison exact.
            prop_assert_eq!(r, similarity_region(&p.map(|v| [v[0] * 0.125, v[1] * 0.125])));
        }

        #[test]
        fn qe_iff_region_i_or_vi(p in prop::array::uniform3(prop::array::uniform2(-1.0..1.0f64))) {
            let r = similarity_region(&p);
            prop_assert_eq!(is_quasi_equilateral(&p), matches!(r, SimilarityRegion::I | SimilarityRegion::VI));
            let q = triangle_quality(&p);
            if is_quasi_equilateral(&p) {
                prop_assert!(q.min_angle > 27.88, "{q:?}");
            }
            // Table 4.1 angle bounds per region (with a little slack).
            let (lo, hi) = match r {
                SimilarityRegion::I => (30.0, 60.0),
                SimilarityRegion::II => (28.96, 41.41),
                SimilarityRegion::VI => (27.89, 45.0),
                _ => (0.0, 30.0),
            };
            if signed_area(&p).abs() > 1e-9 {
                prop_assert!(q.min_angle > lo - 1e-6 && q.min_angle < hi + 1e-6, "{r:?} {q:?}");
            }
        }
    }
}
