//! The exact last resort of the predicates: integer arithmetic on the
//! points' common exponent, for inputs whose magnitudes span so many powers
//! of two that floating-point products underflow (Shewchuk's expansions are
//! exact only without underflow).
//!
//! Every finite double is an integer times a power of two, `m · 2^e` with
//! `|m| < 2^53` and `e >= -1074`. With `l` the smallest `e` among the
//! coordinates, every coordinate is the integer `m · 2^(e - l)` times `2^l`,
//! so a determinant of degree `d` is `2^(d·l)` times the same determinant of
//! those integers: the sign is that of an integer polynomial. The integers
//! live modulo `2^(64·n)` in two's complement, with `n` limbs enough for
//! every intermediate value (bounded from the number of bits the
//! coordinates span), so that addition, subtraction and multiplication need
//! no sign handling and the result's sign is its top bit. At most about
//! 2,100 bits per coordinate (1e150 beside 2^-1074): 132 limbs for incircle.

/// An integer modulo `2^(64·limbs.len())`, in two's complement.
#[derive(Clone)]
struct Wide {
    limbs: Vec<u64>,
}

impl Wide {
    fn zero(n: usize) -> Wide {
        Wide { limbs: vec![0; n] }
    }

    /// `m · 2^shift` for a mantissa `|m| < 2^53`.
    fn from_scaled(m: i64, shift: u32, n: usize) -> Wide {
        let mut w = Wide::zero(n);
        let (q, r) = ((shift / 64) as usize, shift % 64);
        let mag = u128::from(m.unsigned_abs()) << r;
        if q < n {
            w.limbs[q] = mag as u64;
        }
        if q + 1 < n {
            w.limbs[q + 1] = (mag >> 64) as u64;
        }
        if m < 0 {
            w.negate();
        }
        w
    }

    fn negate(&mut self) {
        let mut carry = 1u64;
        for l in &mut self.limbs {
            let (v, c) = (!*l).overflowing_add(carry);
            *l = v;
            carry = u64::from(c);
        }
    }

    fn add(&self, o: &Wide) -> Wide {
        let mut carry = false;
        let limbs = self
            .limbs
            .iter()
            .zip(&o.limbs)
            .map(|(&a, &b)| {
                let (s, c1) = a.overflowing_add(b);
                let (s, c2) = s.overflowing_add(u64::from(carry));
                carry = c1 || c2;
                s
            })
            .collect();
        Wide { limbs }
    }

    fn sub(&self, o: &Wide) -> Wide {
        let mut neg = o.clone();
        neg.negate();
        self.add(&neg)
    }

    /// The product modulo `2^(64·n)`: schoolbook, the limbs above dropped
    /// (two's complement is arithmetic modulo the width, so signs need no care).
    fn mul(&self, o: &Wide) -> Wide {
        let n = self.limbs.len();
        let mut r = vec![0u64; n];
        for (i, &a) in self.limbs.iter().enumerate() {
            if a == 0 {
                continue;
            }
            let mut carry = 0u128;
            for j in 0..n - i {
                let t = u128::from(a) * u128::from(o.limbs[j]) + u128::from(r[i + j]) + carry;
                r[i + j] = t as u64;
                carry = t >> 64;
            }
        }
        Wide { limbs: r }
    }

    /// `(f, e)` with the value about `f · 2^e` (`f` rounded from its top 128
    /// bits, so within an ulp); `(0, 0)` for 0.
    fn approx(&self) -> (f64, i32) {
        let mut mag = self.clone();
        let negative = self.signum() < 0.0;
        if negative {
            mag.negate();
        }
        let Some(top) = mag.limbs.iter().rposition(|&l| l != 0) else { return (0.0, 0) };
        let hi = u128::from(mag.limbs[top]) << 64 | if top > 0 { u128::from(mag.limbs[top - 1]) } else { 0 };
        let f = hi as f64;
        (if negative { -f } else { f }, 64 * (top as i32 - 1))
    }

    /// -1, 0 or 1.
    fn signum(&self) -> f64 {
        if self.limbs.last().is_some_and(|&top| top >> 63 == 1) {
            -1.0
        } else if self.limbs.iter().any(|&l| l != 0) {
            1.0
        } else {
            0.0
        }
    }
}

/// `c = m · 2^e` exactly, with `m` odd (or 0).
fn decompose(c: f64) -> (i64, i32) {
    let bits = c.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (mut m, mut e) = if biased == 0 { (frac, -1074) } else { (frac | (1u64 << 52), biased - 1075) };
    if m == 0 {
        return (0, 0);
    }
    let tz = m.trailing_zeros();
    m >>= tz;
    e += tz as i32;
    let m = m as i64;
    (if c < 0.0 { -m } else { m }, e)
}

/// The coordinates of `p` as integers on their common exponent, each with
/// enough limbs for a polynomial of degree `degree` in their differences.
fn integers<const D: usize, const N: usize>(p: [[f64; D]; N], degree: u32) -> [[Wide; D]; N] {
    let parts = p.map(|q| q.map(decompose));
    let nonzero = || parts.iter().flatten().filter(|(m, _)| *m != 0);
    let low = nonzero().map(|&(_, e)| e).min().unwrap_or(0);
    // Bits of the largest integer: its exponent above `low` plus its mantissa's.
    let bits = nonzero().map(|&(m, e)| (e - low) as u32 + (64 - m.unsigned_abs().leading_zeros())).max().unwrap_or(0);
    // Differences add a bit, each product of degree d the sum of the bits of
    // its factors, and sums of up to 8 terms 3 bits more; 2 bits of margin
    // (orient3d sums 6 terms).
    let n = ((degree * (bits + 1) + 3 + 2) / 64 + 1) as usize;
    parts.map(|q| q.map(|(m, e)| if m == 0 { Wide::zero(n) } else { Wide::from_scaled(m, (e - low) as u32, n) }))
}

/// The sign (-1, 0 or 1) of `orient2d(a, b, c)`, exactly.
pub(crate) fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let [a, b, c] = integers([a, b, c], 2);
    let (acx, acy) = (a[0].sub(&c[0]), a[1].sub(&c[1]));
    let (bcx, bcy) = (b[0].sub(&c[0]), b[1].sub(&c[1]));
    acx.mul(&bcy).sub(&acy.mul(&bcx)).signum()
}

/// The sign (-1, 0 or 1) of `orient3d(a, b, c, d)`, `det[b - a, c - a,
/// d - a]`, exactly.
pub(crate) fn orient3d(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    let [a, b, c, d] = integers([a, b, c, d], 3);
    let diff = |p: &[Wide; 3]| [0, 1, 2].map(|k| p[k].sub(&a[k]));
    let (u, v, w) = (diff(&b), diff(&c), diff(&d));
    let minor = |i: usize, j: usize| v[i].mul(&w[j]).sub(&v[j].mul(&w[i]));
    u[0].mul(&minor(1, 2)).sub(&u[1].mul(&minor(0, 2))).add(&u[2].mul(&minor(0, 1))).signum()
}

/// The angle at `o` between `u - o` and `v - o`, in radians: `atan2` of the
/// exact cross and dot products, each rounded once (to within an ulp), so
/// accurate for needles whose angles rounded differences cannot resolve.
pub fn angle(o: [f64; 2], u: [f64; 2], v: [f64; 2]) -> f64 {
    let [o, u, v] = integers([o, u, v], 2);
    let (ux, uy, vx, vy) = (u[0].sub(&o[0]), u[1].sub(&o[1]), v[0].sub(&o[0]), v[1].sub(&o[1]));
    let (cross, dot) = (ux.mul(&vy).sub(&uy.mul(&vx)).approx(), ux.mul(&vx).add(&uy.mul(&vy)).approx());
    // Both on the exponent of the larger: atan2 needs only their ratio.
    let e = cross.1.max(dot.1);
    let at = |(f, k): (f64, i32)| {
        f * 2f64.powi((k - e).max(-1100) / 2) * 2f64.powi((k - e).max(-1100) - (k - e).max(-1100) / 2)
    };
    at(cross).abs().atan2(at(dot))
}

/// The sign (-1, 0 or 1) of `incircle(a, b, c, d)`, exactly.
pub(crate) fn incircle(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let [a, b, c, d] = integers([a, b, c, d], 4);
    let diff = |p: &[Wide; 2]| [p[0].sub(&d[0]), p[1].sub(&d[1])];
    let (ad, bd, cd) = (diff(&a), diff(&b), diff(&c));
    let lift = |v: &[Wide; 2]| v[0].mul(&v[0]).add(&v[1].mul(&v[1]));
    let cross = |u: &[Wide; 2], v: &[Wide; 2]| u[0].mul(&v[1]).sub(&u[1].mul(&v[0]));
    let det =
        lift(&ad).mul(&cross(&bd, &cd)).add(&lift(&bd).mul(&cross(&cd, &ad))).add(&lift(&cd).mul(&cross(&ad, &bd)));
    det.signum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coord(p: [f64; 2]) -> robust::Coord<f64> {
        robust::Coord { x: p[0], y: p[1] }
    }

    #[test]
    fn decompose_is_exact() {
        for c in [1.0, -3.0, 0.1, 5e-324, -2.2250738585072014e-308, 1e150, 6.0, f64::MAX] {
            let (m, e) = decompose(c);
            assert!(m % 2 != 0, "{c:e}");
            // m · 2^e in two exact steps (2^e alone may not be representable).
            let back = m as f64 * 2f64.powi(e / 2) * 2f64.powi(e - e / 2);
            assert_eq!(back, c, "{c:e}");
        }
        assert_eq!(decompose(0.0).0, 0);
        assert_eq!(decompose(-0.0).0, 0);
    }

    /// Angles of needles that rounded differences get a few per cent wrong.
    #[test]
    fn angles_of_needles_are_exact() {
        // Corners at 0, at (1, 0) and at (1, h): the angle at 0 is atan(h).
        for h in [1e-5, 1e-14, 3e-17, 1e-100, 1e-300] {
            let a = angle([0.0, 0.0], [1.0, 0.0], [1.0, h]);
            assert!((a - h.atan()).abs() <= 4.0 * f64::EPSILON * a, "{h:e}: {a:e}");
            // Shifted far from 0, where the differences are rounded.
            let s = 0.1;
            let a = angle([s, s], [1.0 + s, s], [1.0 + s, s + h]);
            let exact = ((s + h) - s).atan(); // h as the double s + h holds it
            assert!((a - exact).abs() <= 4.0 * f64::EPSILON * a, "{h:e} shifted: {a:e} vs {exact:e}");
        }
        assert!((angle([0.0, 0.0], [1.0, 0.0], [-1.0, 1e-20]) - (std::f64::consts::PI - 1e-20)).abs() < 1e-15);
    }

    use proptest::prelude::*;

    /// Coordinates of a few grid steps, where robust is exact: the integer
    /// arithmetic must give robust's signs.
    fn ordinary() -> impl Strategy<Value = [[f64; 2]; 4]> {
        let c = prop_oneof![(-8i32..8).prop_map(|k| f64::from(k) * 0.125), -1.0..1.0f64];
        prop::array::uniform4(prop::array::uniform2(c))
    }

    proptest! {
        #[test]
        fn agrees_with_robust_where_robust_is_exact([a, b, c, d] in ordinary()) {
            let ro = robust::orient2d(coord(a), coord(b), coord(c));
            prop_assert_eq!(orient2d(a, b, c), if ro == 0.0 { 0.0 } else { ro.signum() });
            let ri = robust::incircle(coord(a), coord(b), coord(c), coord(d));
            prop_assert_eq!(incircle(a, b, c, d), if ri == 0.0 { 0.0 } else { ri.signum() });
        }
    }
}
