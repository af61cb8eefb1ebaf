//! Exact geometric predicates (Shewchuk's adaptive arithmetic via `robust`).
//!
//! Sign conventions, as everywhere in lepp: a positive `orient2d(a, b, c)` means
//! `a, b, c` turn counter-clockwise; a positive `incircle(a, b, c, d)` (with
//! `a, b, c` counter-clockwise) means `d` lies strictly inside their circumcircle.
//! Every geometric *decision* goes through these; floating-point formulas are
//! used only for measurements (angles, areas).

use robust::Coord;

#[inline]
fn coord(p: [f64; 2]) -> Coord<f64> {
    Coord { x: p[0], y: p[1] }
}

/// Twice the signed area of `a, b, c`, exact in sign (its magnitude is that
/// of the points as scaled by `rescaled`).
#[inline]
pub fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    // Shewchuk's first stage inline (robust repeats it before its exact
    // stages): most calls end here, without a call into robust.
    let (l, r) = ((a[0] - c[0]) * (b[1] - c[1]), (a[1] - c[1]) * (b[0] - c[0]));
    let det = l - r;
    if det.abs() > 1e-250 && det.abs() >= CCW_BOUND * (l.abs() + r.abs()) {
        return det;
    }
    let r = robust::orient2d(coord(a), coord(b), coord(c));
    // A result this large owes nothing to underflow (coordinates up to
    // MAX_COORDINATE cannot overflow products of two differences).
    if r.abs() > 1e-250 {
        return r;
    }
    match rescaled([a, b, c], 1e-90, f64::INFINITY) {
        Some([a, b, c]) => robust::orient2d(coord(a), coord(b), coord(c)),
        None => r,
    }
}

/// Exact incircle test; positive when `d` is inside the circle through the
/// counter-clockwise triangle `a, b, c`.
#[inline]
pub fn incircle(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    if let Some(det) = incircle_filtered(a, b, c, d) {
        return det;
    }
    let r = robust::incircle(coord(a), coord(b), coord(c), coord(d));
    // Finite and this large: no overflow or underflow decided it. Otherwise
    // (products of four differences go out of range far sooner) rescale.
    if r.is_finite() && r.abs() > 1e-250 {
        return r;
    }
    match rescaled([a, b, c, d], 1e-60, 1e60) {
        Some([a, b, c, d]) => robust::incircle(coord(a), coord(b), coord(c), coord(d)),
        None => r,
    }
}

/// Error bounds of Shewchuk's first stages (`ccwerrboundA`, `iccerrboundA`).
const EPS: f64 = f64::EPSILON / 2.0;
const CCW_BOUND: f64 = (3.0 + 16.0 * EPS) * EPS;
const ICC_BOUND: f64 = (10.0 + 96.0 * EPS) * EPS;

/// Shewchuk's first stage of incircle: the floating-point determinant when
/// its error bound proves the sign, else `None` (then the exact stages
/// decide). The bound holds without overflow and underflow: a finite
/// permanent far above the underflow range guarantees both.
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
    let bound = ICC_BOUND * permanent;
    (permanent.is_finite() && permanent > 1e-200 && det.abs() > bound).then_some(det)
}

/// Shewchuk's arithmetic is exact only without overflow and underflow: a
/// result that may be an artefact of either comes here. When the largest
/// coordinate magnitude is outside `[lo, hi]`, every point is multiplied by
/// one power of two that brings it to about 1: exact (up to coordinates
/// below 2^-1022 times the largest, which can only matter for exactly
/// degenerate inputs) and sign-preserving. `None`: no scaling needed.
#[cold]
fn rescaled<const N: usize>(p: [[f64; 2]; N], lo: f64, hi: f64) -> Option<[[f64; 2]; N]> {
    let m = p.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    if (lo..=hi).contains(&m) || m == 0.0 {
        return None;
    }
    // m = f * 2^e with f in [0.5, 1); scale by 2^-e in two exact steps
    // (2^-e alone may not be representable when m is subnormal).
    let e = m.log2().floor() as i32 + 1;
    let (k1, k2) = (-e / 2, -e - (-e / 2));
    let (s1, s2) = (2f64.powi(k1), 2f64.powi(k2));
    Some(p.map(|q| q.map(|c| c * s1 * s2)))
}

/// Midpoint of a segment, symmetric in its endpoints (`a + b` commutes in IEEE
/// arithmetic), so an edge gets the same midpoint whichever triangle splits it.
#[inline]
pub fn midpoint(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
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

    #[test]
    fn midpoint_is_symmetric() {
        let a = [0.1, 0.7];
        let b = [0.3, 1e-17];
        assert_eq!(midpoint(a, b), midpoint(b, a));
    }
}
