//! Exact geometric predicates, for every finite input.
//!
//! Sign conventions, as everywhere in lepp: a positive `orient2d(a, b, c)` means
//! `a, b, c` turn counter-clockwise; a positive `incircle(a, b, c, d)` (with
//! `a, b, c` counter-clockwise) means `d` lies strictly inside their
//! circumcircle; a positive `orient3d(a, b, c, d)` means
//! `det[b - a, c - a, d - a] > 0`, the orientation of a positive tetrahedron.
//! Every geometric *decision* goes through these; floating-point formulas are
//! used only for measurements (angles, areas).
//!
//! Three stages, the cheapest first:
//! 1. Shewchuk's floating-point filter, with its error bound widened by the
//!    absolute error of products that underflow (so it holds for any finite
//!    input, not only where every product is a normal number);
//! 2. Shewchuk's adaptive exact arithmetic (`robust`), when no product of
//!    its exact stages can underflow or overflow (`LOWEST_PRODUCT`): on
//!    the points as they are for ordinary coordinates, else on the points
//!    scaled by one power of two to a largest coordinate near 1, when the
//!    coordinates' bits span few enough powers of two;
//! 3. otherwise integer arithmetic on the points' common exponent
//!    (`exact`): a few microseconds, for inputs whose magnitudes differ by
//!    more than about 10^69 (incircle) or 10^138 (orient2d).

pub(crate) mod exact;

use robust::{Coord, Coord3D};

#[inline]
fn coord(p: [f64; 2]) -> Coord<f64> {
    Coord { x: p[0], y: p[1] }
}

#[inline]
fn coord3(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D { x: p[0], y: p[1], z: p[2] }
}

/// Twice the signed area of `a, b, c`, exact in sign. The magnitude is an
/// estimate of it when the coordinates' bits lie within about [2^-459,
/// 2^498]; beyond, of the points scaled by a power of two, or just 1 when
/// the integer stage decided.
#[inline]
pub fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    // Shewchuk's first stage inline (robust repeats it before its exact
    // stages): most calls end here.
    let (l, r) = ((a[0] - c[0]) * (b[1] - c[1]), (a[1] - c[1]) * (b[0] - c[0]));
    let det = l - r;
    // Each product that underflows is off by at most half of 2^-1074, which
    // Shewchuk's relative bound does not cover.
    if det.abs() > CCW_BOUND * (l.abs() + r.abs()) + UNDERFLOW {
        return det;
    }
    orient2d_exact(a, b, c)
}

#[cold]
fn orient2d_exact(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    match scaled([a, b, c], 2) {
        Some([a, b, c]) => robust::orient2d(coord(a), coord(b), coord(c)),
        None => exact::orient2d(a, b, c),
    }
}

/// Exact incircle test; positive when `d` is inside the circle through the
/// counter-clockwise triangle `a, b, c`. Exact in sign; the magnitude as
/// for [`orient2d`], within about [2^-229, 2^248].
#[inline]
pub fn incircle(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    if let Some(det) = incircle_filtered(a, b, c, d) {
        return det;
    }
    incircle_exact(a, b, c, d)
}

#[cold]
fn incircle_exact(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    match scaled([a, b, c, d], 4) {
        Some([a, b, c, d]) => robust::incircle(coord(a), coord(b), coord(c), coord(d)),
        None => exact::incircle(a, b, c, d),
    }
}

/// Six times the signed volume of the tetrahedron `a, b, c, d`, exact in
/// sign: positive when `det[b - a, c - a, d - a] > 0`. The magnitude as for
/// [`orient2d`], within about [2^-254, 2^332].
#[inline]
pub fn orient3d(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    if let Some(det) = orient3d_filtered(a, b, c, d) {
        return det;
    }
    orient3d_exact(a, b, c, d)
}

#[cold]
fn orient3d_exact(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    // Shewchuk's orient3d is det[a - d, b - d, c - d], the opposite sign.
    match scaled([a, b, c, d], 3) {
        Some([a, b, c, d]) => -robust::orient3d(coord3(a), coord3(b), coord3(c), coord3(d)),
        None => exact::orient3d(a, b, c, d),
    }
}

/// Shewchuk's first stage of orient3d (negated to lepp's sign): the
/// floating-point determinant when its error bound proves the sign, else
/// `None`. As for incircle, a finite permanent rules out overflow and the
/// last term covers products that underflow.
#[inline]
fn orient3d_filtered(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> Option<f64> {
    let [ad, bd, cd] = [a, b, c].map(|p| [p[0] - d[0], p[1] - d[1], p[2] - d[2]]);
    let (bdxcdy, cdxbdy) = (bd[0] * cd[1], cd[0] * bd[1]);
    let (cdxady, adxcdy) = (cd[0] * ad[1], ad[0] * cd[1]);
    let (adxbdy, bdxady) = (ad[0] * bd[1], bd[0] * ad[1]);
    let det = ad[2] * (bdxcdy - cdxbdy) + bd[2] * (cdxady - adxcdy) + cd[2] * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * ad[2].abs()
        + (cdxady.abs() + adxcdy.abs()) * bd[2].abs()
        + (adxbdy.abs() + bdxady.abs()) * cd[2].abs();
    // A product of two that underflows is off by at most half of 2^-1074
    // and is then multiplied by a z difference; the outer products may
    // underflow by as much again.
    let underflow = UNDERFLOW * (ad[2].abs() + bd[2].abs() + cd[2].abs() + 1.0);
    let bound = O3D_BOUND * permanent + underflow;
    (permanent.is_finite() && det.abs() > bound).then_some(-det)
}

/// Error bounds of Shewchuk's first stages (`ccwerrboundA`, `iccerrboundA`,
/// `o3derrboundA`).
const EPS: f64 = f64::EPSILON / 2.0;
const CCW_BOUND: f64 = (3.0 + 16.0 * EPS) * EPS;
const ICC_BOUND: f64 = (10.0 + 96.0 * EPS) * EPS;
const O3D_BOUND: f64 = (7.0 + 56.0 * EPS) * EPS;
/// 2^-1072: four times the largest error of a product that underflows
/// (half the subnormal spacing 2^-1074), twice what the filters can lose.
const UNDERFLOW: f64 = 4.0 * 5e-324;

/// Shewchuk's stages are exact when every value they form, a multiple of
/// 2^(degree·low) for `low` the exponent of the lowest set bit of any
/// coordinate, stays a normal number also after their error-bound constants
/// (about 2^-104) multiply it, and nothing overflows: degree · low >= -918
/// and degree · (top + 2) <= 1000, `top` the largest coordinate's leading
/// bit. On points scaled to a largest coordinate in [0.5, 1) (top = -1) the
/// first allows a span `top - low` of 459 bits for orient2d, 229 for
/// incircle.
const LOWEST_PRODUCT: i32 = -918;
const HIGHEST_PRODUCT: i32 = 1000;
/// Magnitudes [2^-406, 2^499) and [2^-177, 2^249): any coordinates there
/// meet the bounds above for degree 2 and 4 (checked in the tests).
const ORIENT_WINDOW: (f64, f64) = (6.05092486695206e-123, 1.636695303948071e150);
const INCIRCLE_WINDOW: (f64, f64) = (5.22024357439882e-54, 9.046256971665328e74);
/// [2^-254, 2^332) for orient3d, of degree 3.
const ORIENT3D_WINDOW: (f64, f64) = (3.454467422037778e-77, 8.749002899132048e99);

/// Shewchuk's first stage of incircle: the floating-point determinant when
/// its error bound proves the sign, else `None` (then the exact stages
/// decide). The bound holds for any finite input: a finite permanent rules
/// out overflow, and the last term covers underflow (see below).
#[inline]
fn incircle_filtered(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<f64> {
    let (adx, ady, bdx, bdy, cdx, cdy) = (a[0] - d[0], a[1] - d[1], b[0] - d[0], b[1] - d[1], c[0] - d[0], c[1] - d[1]);
    let (bdxcdy, cdxbdy) = (bdx * cdy, cdx * bdy);
    let (cdxady, adxcdy) = (cdx * ady, adx * cdy);
    let (adxbdy, bdxady) = (adx * bdy, bdx * ady);
    let alift = adx * adx + ady * ady;
    let blift = bdx * bdx + bdy * bdy;
    let clift = cdx * cdx + cdy * cdy;
    let det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * alift
        + (cdxady.abs() + adxcdy.abs()) * blift
        + (adxbdy.abs() + bdxady.abs()) * clift;
    // A product that underflows is off by up to half of 2^-1074 in absolute
    // terms, and is then multiplied by a lift or a cross difference: at most
    // the sum of the lifts each (|bdx·cdy| <= (blift + clift) / 2). Twice
    // that covers it, and the bound's own rounding.
    let underflow = UNDERFLOW * (alift + blift + clift + 1.0);
    let bound = ICC_BOUND * permanent + underflow;
    (permanent.is_finite() && det.abs() > bound).then_some(det)
}

/// The points as they are when Shewchuk's stages of a predicate of
/// `degree` are exact on them (so the result keeps its magnitude), else
/// scaled by one power of two to a largest coordinate magnitude in
/// [0.5, 1) when that is exact and makes them exact (see
/// [`LOWEST_PRODUCT`]); `None` when neither (then only the integer stage
/// is exact). All-zero points come back as they are.
fn scaled<const D: usize, const N: usize>(p: [[f64; D]; N], degree: i32) -> Option<[[f64; D]; N]> {
    // The common case without looking at bits: magnitudes within a window
    // whose bits satisfy both bounds (a double's lowest set bit is at most
    // 52 below its leading one).
    let (lo, hi) = match degree {
        2 => ORIENT_WINDOW,
        3 => ORIENT3D_WINDOW,
        _ => INCIRCLE_WINDOW,
    };
    if p.iter().flatten().all(|c| c.abs() == 0.0 || (c.abs() >= lo && c.abs() < hi)) {
        return Some(p);
    }
    let (mut top, mut low) = (i32::MIN, i32::MAX);
    for &c in p.iter().flatten() {
        if c != 0.0 {
            let (t, l) = bit_range(c);
            top = top.max(t);
            low = low.min(l);
        }
    }
    if top == i32::MIN || (degree * low >= LOWEST_PRODUCT && degree * (top + 2) <= HIGHEST_PRODUCT) {
        return Some(p);
    }
    if degree * (low - top - 1) < LOWEST_PRODUCT {
        return None;
    }
    // Scale by 2^-(top + 1) in two exact steps (one power may not be
    // representable when the largest coordinate is subnormal).
    let k = -(top + 1);
    let (s1, s2) = (pow2(k / 2), pow2(k - k / 2));
    Some(p.map(|q| q.map(|c| c * s1 * s2)))
}

/// The exponents of the leading and of the lowest set bit of `c != 0`.
#[inline]
fn bit_range(c: f64) -> (i32, i32) {
    let bits = c.to_bits() & !(1u64 << 63);
    let biased = (bits >> 52) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 { (frac, -1074) } else { (frac | (1u64 << 52), biased - 1075) };
    (e + 63 - m.leading_zeros() as i32, e + m.trailing_zeros() as i32)
}

/// 2^k for k in [-1022, 1023].
#[inline]
fn pow2(k: i32) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// Midpoint of a segment, symmetric in its endpoints (`a + b` commutes in IEEE
/// arithmetic), so an edge gets the same midpoint whichever triangle splits it.
#[inline]
pub fn midpoint<const D: usize>(a: [f64; D], b: [f64; D]) -> [f64; D] {
    std::array::from_fn(|k| 0.5 * (a[k] + b[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_signs() {
        assert!(orient2d([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]) > 0.0);
        assert!(orient2d([0.0, 0.0], [0.0, 1.0], [1.0, 0.0]) < 0.0);
        assert_eq!(orient2d([0.0, 0.0], [1.0, 1.0], [2.0, 2.0]), 0.0);
        // Nearly collinear: naive evaluation gets the sign wrong here.
        let a = [0.5, 0.5];
        let b = [12.0, 12.0];
        let c = [24.0, 24.0 + 2f64.powi(-48)];
        assert!(orient2d(a, b, c) > 0.0);
    }

    #[test]
    fn incircle_signs() {
        let (a, b, c) = ([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]);
        assert!(incircle(a, b, c, [0.5, 0.5]) > 0.0);
        assert!(incircle(a, b, c, [2.0, 2.0]) < 0.0);
        assert_eq!(incircle(a, b, c, [1.0, 1.0]), 0.0);
    }

    /// Far from 1 the predicates rescale: a square at 1e-300 (its area 1e-600
    /// underflows) and incircle at 1e100 (fourth powers overflow) keep their
    /// signs, and nearly degenerate configurations stay exact.
    #[test]
    fn extreme_scales_keep_exact_signs() {
        for s in [1e-300, 1e-200, 5e-324 * 2f64.powi(60), 1e-100, 1.0, 1e100, 1e150] {
            let (a, b, c, d) = ([0.0, 0.0], [s, 0.0], [s, s], [0.0, s]);
            assert!(orient2d(a, b, c) > 0.0, "orient at {s:e}");
            assert!(orient2d(a, c, b) < 0.0, "orient at {s:e}");
            assert_eq!(orient2d(a, c, [2.0 * s, 2.0 * s]), 0.0, "collinear at {s:e}");
            assert_eq!(incircle(a, b, c, d), 0.0, "cocircular at {s:e}");
            assert!(incircle(a, b, c, [0.5 * s, 0.5 * s]) > 0.0, "inside at {s:e}");
            assert!(incircle(a, b, c, [3.0 * s, 3.0 * s]) < 0.0, "outside at {s:e}");
            // One ulp off the circle / the line.
            let off = [0.0, s * (1.0 + f64::EPSILON)];
            assert!(incircle(a, b, c, off) < 0.0, "ulp outside at {s:e}");
            let near = [2.0 * s, 2.0 * s * (1.0 + f64::EPSILON)];
            assert!(orient2d(a, c, near) > 0.0, "ulp left at {s:e}");
        }
    }

    use proptest::prelude::*;

    /// Points on a grid of spacing 0.1 (many exact ties) or a few ulps off a
    /// circle: where the first stage must hand over to the exact ones.
    fn near_degenerate() -> impl Strategy<Value = [[f64; 2]; 4]> {
        let grid = prop::array::uniform4(prop::array::uniform2(-4i32..4))
            .prop_map(|p| p.map(|q| q.map(|c| f64::from(c) * 0.1)));
        let circle = (prop::array::uniform4(0.0..std::f64::consts::TAU), prop::array::uniform4(-4i64..4), 1e-3..1e6f64)
            .prop_map(|(angles, ulps, r)| {
                let mut k = 0;
                angles.map(|a| {
                    k += 1;
                    let wiggle = 1.0 + ulps[k - 1] as f64 * f64::EPSILON;
                    [r * a.cos() * wiggle, r * a.sin()]
                })
            });
        prop_oneof![grid, circle]
    }

    proptest! {
        /// The inline first stages never disagree with robust's exact signs.
        #[test]
        fn filters_agree_with_exact_signs([a, b, c, d] in near_degenerate()) {
            let exact_in = robust::incircle(coord(a), coord(b), coord(c), coord(d));
            prop_assert_eq!(incircle(a, b, c, d).partial_cmp(&0.0), exact_in.partial_cmp(&0.0));
            let exact_or = robust::orient2d(coord(a), coord(b), coord(c));
            prop_assert_eq!(orient2d(a, b, c).partial_cmp(&0.0), exact_or.partial_cmp(&0.0));
        }
    }

    /// Mixed magnitudes, where products of differences underflow: each
    /// stage agrees with the integer stage, which decides nothing by
    /// floating point.
    fn mixed_magnitudes() -> impl Strategy<Value = [[f64; 2]; 4]> {
        let c = (-1.0..1.0f64, -1074i32..498, 0..8u8).prop_map(|(m, e, zero)| {
            // Multiply in two steps: 2^e alone may not be representable.
            if zero == 0 {
                0.0
            } else {
                m * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
            }
        });
        let free = prop::array::uniform4(prop::array::uniform2(c.clone()));
        // d on the line through a and b, or 1 ulp off it: degenerate at
        // every scale.
        let collinear = (prop::array::uniform3(prop::array::uniform2(c)), -2i64..3).prop_map(|([a, b, e], ulps)| {
            let d = [b[0] + (b[0] - a[0]), b[1] + (b[1] - a[1]) + ulps as f64 * f64::EPSILON * b[1].abs()];
            [a, b, d, e]
        });
        prop_oneof![free, collinear]
    }

    proptest! {
        #[test]
        fn every_stage_agrees_with_the_integer_stage([a, b, c, d] in mixed_magnitudes()) {
            prop_assert_eq!(orient2d(a, b, c).partial_cmp(&0.0), exact::orient2d(a, b, c).partial_cmp(&0.0));
            prop_assert_eq!(orient2d(a, b, d).partial_cmp(&0.0), exact::orient2d(a, b, d).partial_cmp(&0.0));
            prop_assert_eq!(incircle(a, b, c, d).partial_cmp(&0.0), exact::incircle(a, b, c, d).partial_cmp(&0.0));
        }
    }

    /// The windows are the powers of two they say, and their coordinates
    /// meet the bounds on bits: the leading bit at most `HIGHEST_PRODUCT /
    /// degree - 2`, the lowest at least `LOWEST_PRODUCT / degree`.
    #[test]
    fn windows_meet_the_bounds() {
        assert_eq!(ORIENT_WINDOW, (2f64.powi(-406), 2f64.powi(499)));
        assert_eq!(INCIRCLE_WINDOW, (2f64.powi(-177), 2f64.powi(249)));
        assert_eq!(ORIENT3D_WINDOW, (2f64.powi(-254), 2f64.powi(332)));
        for (degree, (lo, hi)) in [(2, ORIENT_WINDOW), (3, ORIENT3D_WINDOW), (4, INCIRCLE_WINDOW)] {
            let (_, low) = bit_range(lo);
            let (top, _) = bit_range(hi * (1.0 - f64::EPSILON / 2.0));
            assert!(degree * (low - 52) >= LOWEST_PRODUCT && degree * (top + 2) <= HIGHEST_PRODUCT, "{degree}");
        }
    }

    /// The reproducers of the outside check: a point 2e-274 off a segment,
    /// a clockwise (not degenerate) triangle of doubled area -2e-600.
    #[test]
    fn outside_check_reproducers() {
        let (a, b, q) = ([1e-172, 1e-172], [1e-70, 0.0], [3e-172, 1e-172]);
        for k in -66..=33 {
            let s = |p: [f64; 2]| p.map(|c| c * 2f64.powi(k));
            assert_eq!(orient2d(s(a), s(b), s(q)).signum(), exact::orient2d(a, b, q), "k = {k}");
            assert_ne!(orient2d(s(a), s(b), s(q)), 0.0, "k = {k}");
        }
        let t = [[1e-300, 1e-300], [3e-300, 1e-300], [1.0, 0.0]];
        assert!(orient2d(t[0], t[1], t[2]) < 0.0);
        assert!(orient2d(t[0], t[2], t[1]) > 0.0);
    }

    /// A unit corner tetrahedron at every scale, inverted by a swap, flat
    /// when the fourth point is in the plane or one ulp off it.
    #[test]
    fn orient3d_signs_at_every_scale() {
        for s in [1e-300, 1e-200, 5e-324 * 2f64.powi(80), 1e-100, 1.0, 1e100, 1e150] {
            let (a, b, c, d) = ([0.0; 3], [s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s]);
            assert!(orient3d(a, b, c, d) > 0.0, "{s:e}");
            assert!(orient3d(b, a, c, d) < 0.0, "{s:e}");
            assert_eq!(orient3d(a, b, c, [2.0 * s, 3.0 * s, 0.0]), 0.0, "flat at {s:e}");
            let off = [s, s, s * f64::EPSILON];
            assert!(orient3d(a, b, c, off) > 0.0, "ulp above at {s:e}");
            assert_eq!(orient3d(a, b, c, d).signum(), exact::orient3d(a, b, c, d), "{s:e}");
        }
        // Shifted far from 0: the plane through three rounded points.
        let (a, b, c) = ([0.1, 0.2, 0.3], [1.1, 0.2, 0.3], [0.1, 1.2, 0.3]);
        let d = [0.7, 0.9, 0.3];
        assert_eq!(orient3d(a, b, c, d), 0.0);
    }

    /// Points of mixed magnitudes in 3-D, free or on a plane through three
    /// of them (or 1 ulp off): every stage agrees with the integer stage.
    fn mixed_magnitudes3() -> impl Strategy<Value = [[f64; 3]; 4]> {
        let c = (-1.0..1.0f64, -1074i32..498, 0..8u8).prop_map(|(m, e, zero)| {
            if zero == 0 {
                0.0
            } else {
                m * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
            }
        });
        let free = prop::array::uniform4(prop::array::uniform3(c.clone()));
        let planar = (prop::array::uniform3(prop::array::uniform3(c)), -2i64..3).prop_map(|([a, b, c], ulps)| {
            // d = b + (c - a): on the plane through a, b, c when exact.
            let mut d = [0, 1, 2].map(|k| b[k] + (c[k] - a[k]));
            d[2] += ulps as f64 * f64::EPSILON * d[2].abs();
            [a, b, c, d]
        });
        let ordinary = prop::array::uniform4(prop::array::uniform3((-8i32..8).prop_map(|k| f64::from(k) * 0.125)));
        prop_oneof![free, planar, ordinary]
    }

    proptest! {
        #[test]
        fn orient3d_agrees_with_the_integer_stage([a, b, c, d] in mixed_magnitudes3()) {
            prop_assert_eq!(orient3d(a, b, c, d).partial_cmp(&0.0), exact::orient3d(a, b, c, d).partial_cmp(&0.0));
            prop_assert_eq!(orient3d(b, a, c, d).partial_cmp(&0.0), exact::orient3d(a, b, c, d).partial_cmp(&0.0).map(|o| o.reverse()));
        }
    }

    #[test]
    fn midpoint_is_symmetric() {
        let a = [0.1, 0.7];
        let b = [0.3, 1e-17];
        assert_eq!(midpoint(a, b), midpoint(b, a));
    }
}
