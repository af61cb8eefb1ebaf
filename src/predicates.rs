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

/// Twice the signed area of `a, b, c`, exact in sign.
#[inline]
pub fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    robust::orient2d(coord(a), coord(b), coord(c))
}

/// Exact incircle test; positive when `d` is inside the circle through the
/// counter-clockwise triangle `a, b, c`.
#[inline]
pub fn incircle(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    robust::incircle(coord(a), coord(b), coord(c), coord(d))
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

    #[test]
    fn midpoint_is_symmetric() {
        let a = [0.1, 0.7];
        let b = [0.3, 1e-17];
        assert_eq!(midpoint(a, b), midpoint(b, a));
    }
}
