//! An exact oracle for the geometry of lepp's meshes, independent of the
//! library's predicates and of floating-point arithmetic.
//!
//! Every finite f64 is a dyadic rational `m * 2^e` (`m` an integer of at
//! most 53 bits, `e >= -1074`). The points of one question are brought to a
//! common exponent (the smallest `e` among their nonzero coordinates) and
//! become big integers; orient2d and incircle are then polynomials with
//! integer values, and their signs are exact. Nothing here calls
//! `lepp::predicates` or any f64 arithmetic for a decision.
//!
//! Angles are measurements, made from exact quantities: the cross and dot
//! products of a corner's two edge vectors are computed exactly (big
//! integers), each is rounded once to 64 significant bits with its binary
//! exponent kept apart (no overflow, no underflow, whatever the scale), and
//! the angle is `atan2(|cross|, dot)` on the pair brought to a common
//! exponent in the f64 range (or `|cross| / dot` when the angle itself is
//! below 2^-900 radians). The relative error is a few units in the last
//! place, at every scale: the same triangle times 2^k has exactly the same
//! angles.
// Each test crate that includes this module uses a part of it.
#![allow(dead_code)]

use lepp::{Mesh, NONE};
use num_bigint::{BigInt, Sign};
use num_traits::{ToPrimitive, Zero};
use std::cmp::Ordering;

/// `x = m * 2^e` exactly (`m` with at most 53 significant bits; `(0, 0)` for ±0).
pub fn decompose(x: f64) -> (i64, i32) {
    assert!(x.is_finite(), "the oracle takes finite numbers, not {x}");
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let frac = (bits & ((1u64 << 52) - 1)) as i64;
    let (m, e) = if biased == 0 { (frac, -1074) } else { (frac | (1i64 << 52), biased - 1075) };
    if m == 0 {
        return (0, 0);
    }
    (if bits >> 63 == 1 { -m } else { m }, e)
}

/// The coordinates as big integers at one common scale: `out[i] * 2^E == xs[i]`
/// for the smallest exponent `E` of a nonzero entry.
pub fn to_integers(xs: &[f64]) -> Vec<BigInt> {
    let parts: Vec<(i64, i32)> = xs.iter().map(|&x| decompose(x)).collect();
    let e0 = parts.iter().filter(|p| p.0 != 0).map(|p| p.1).min().unwrap_or(0);
    parts.iter().map(|&(m, e)| if m == 0 { BigInt::zero() } else { BigInt::from(m) << ((e - e0) as usize) }).collect()
}

fn sign(x: &BigInt) -> i32 {
    match x.sign() {
        Sign::Minus => -1,
        Sign::NoSign => 0,
        Sign::Plus => 1,
    }
}

fn ints<const N: usize>(p: [[f64; 2]; N]) -> Vec<[BigInt; 2]> {
    let flat: Vec<f64> = p.iter().flatten().copied().collect();
    let mut v = to_integers(&flat).into_iter();
    (0..N).map(|_| [v.next().unwrap(), v.next().unwrap()]).collect()
}

fn orient_int(a: &[BigInt; 2], b: &[BigInt; 2], c: &[BigInt; 2]) -> BigInt {
    (&a[0] - &c[0]) * (&b[1] - &c[1]) - (&a[1] - &c[1]) * (&b[0] - &c[0])
}

/// Exact sign of orient2d: +1 when `a, b, c` turn counter-clockwise, -1
/// clockwise, 0 collinear.
pub fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> i32 {
    let p = ints([a, b, c]);
    sign(&orient_int(&p[0], &p[1], &p[2]))
}

/// Exact sign of incircle: with `a, b, c` counter-clockwise, +1 when `d`
/// lies strictly inside their circumcircle, 0 on it, -1 outside (the sign
/// flips for a clockwise `a, b, c`).
pub fn incircle(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> i32 {
    let p = ints([a, b, c, d]);
    let diff = |i: usize| [&p[i][0] - &p[3][0], &p[i][1] - &p[3][1]];
    let (ad, bd, cd) = (diff(0), diff(1), diff(2));
    let lift = |v: &[BigInt; 2]| &v[0] * &v[0] + &v[1] * &v[1];
    let cross = |u: &[BigInt; 2], v: &[BigInt; 2]| &u[0] * &v[1] - &u[1] * &v[0];
    let det = lift(&ad) * cross(&bd, &cd) + lift(&bd) * cross(&cd, &ad) + lift(&cd) * cross(&ad, &bd);
    sign(&det)
}

/// Exact sign of the dot product `(b - a) . (c - a)`.
pub fn dot_sign(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> i32 {
    let p = ints([a, b, c]);
    sign(&((&p[1][0] - &p[0][0]) * (&p[2][0] - &p[0][0]) + (&p[1][1] - &p[0][1]) * (&p[2][1] - &p[0][1])))
}

/// `p` lies in the open segment `ab` (exact).
pub fn strictly_inside_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
    orient2d(a, b, p) == 0 && p != a && p != b && dot_sign(a, b, p) > 0 && dot_sign(b, a, p) > 0
}

/// Segments `ab` and `cd` cross at a point interior to both, not collinear (exact).
pub fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2) = (orient2d(a, b, c), orient2d(a, b, d));
    let (o3, o4) = (orient2d(c, d, a), orient2d(c, d, b));
    o1 * o2 < 0 && o3 * o4 < 0
}

/// Segments `ab` and `cd` are collinear and share more than a point (exact).
pub fn segments_overlap(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    if orient2d(a, b, c) != 0 || orient2d(a, b, d) != 0 {
        return false;
    }
    let same = |p: [f64; 2], q: [f64; 2]| p == q;
    if (same(a, c) && same(b, d)) || (same(a, d) && same(b, c)) {
        return true;
    }
    // Collinear: they overlap iff one has an interior point of the other
    // or they have an endpoint strictly inside the other.
    strictly_inside_segment(c, a, b)
        || strictly_inside_segment(d, a, b)
        || strictly_inside_segment(a, c, d)
        || strictly_inside_segment(b, c, d)
}

// ---------------------------------------------------------------- angles

/// A nonnegative number `m * 2^e` with `m` an f64 (0 or in [0.5, 1)): an
/// angle that may be far below the f64 range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ext {
    pub m: f64,
    pub e: i64,
}

impl Ext {
    pub const ZERO: Ext = Ext { m: 0.0, e: 0 };

    pub fn new(x: f64, e: i64) -> Ext {
        assert!(x >= 0.0 && x.is_finite(), "{x}");
        if x == 0.0 {
            return Ext::ZERO;
        }
        let (m, ex) = frexp(x);
        Ext { m, e: e + i64::from(ex) }
    }

    /// The value as an f64 (0 or subnormal when it is that small).
    pub fn to_f64(self) -> f64 {
        if self.m == 0.0 {
            return 0.0;
        }
        let e = self.e.clamp(-2000, 2000) as i32;
        // Two steps: 2^e alone may not be representable.
        self.m * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
    }

    pub fn scale(self, f: f64) -> Ext {
        Ext::new(self.m * f, self.e)
    }

    pub fn degrees(self) -> Ext {
        self.scale(180.0 / std::f64::consts::PI)
    }

    /// `self` is below `x` (an ordinary f64; never below x <= 0).
    pub fn below(self, x: f64) -> bool {
        x > 0.0 && self.cmp_ext(Ext::new(x, 0)) == Ordering::Less
    }

    pub fn cmp_ext(self, o: Ext) -> Ordering {
        match (self.m == 0.0, o.m == 0.0) {
            (true, true) => Ordering::Equal,
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            _ => self.e.cmp(&o.e).then(self.m.total_cmp(&o.m)),
        }
    }

    pub fn min(self, o: Ext) -> Ext {
        if self.cmp_ext(o) == Ordering::Greater {
            o
        } else {
            self
        }
    }

    pub fn max(self, o: Ext) -> Ext {
        if self.cmp_ext(o) == Ordering::Less {
            o
        } else {
            self
        }
    }

    /// |self - o| <= rel * max(self, o)
    pub fn close(self, o: Ext, rel: f64) -> bool {
        let big = self.max(o);
        let small = self.min(o);
        if big.m == 0.0 {
            return true;
        }
        if small.m == 0.0 || big.e - small.e > 2 {
            return false;
        }
        let s = small.m * 2f64.powi((small.e - big.e) as i32);
        (big.m - s) <= rel * big.m
    }
}

/// `x = m * 2^e`, `m` in [0.5, 1), for a finite positive normal or subnormal `x`.
fn frexp(x: f64) -> (f64, i32) {
    let (mut x, mut bias) = (x, 0);
    if x < f64::MIN_POSITIVE {
        x *= 2f64.powi(64);
        bias = -64;
    }
    let biased = ((x.to_bits() >> 52) & 0x7ff) as i32;
    let m = f64::from_bits((x.to_bits() & !(0x7ffu64 << 52)) | (1022u64 << 52));
    (m, biased - 1022 + bias)
}

/// A big integer as `(f, e)` with `|x| ≈ f * 2^e`, `f` in [2^63, 2^64) or 0
/// (the top 64 bits, truncated: relative error below 2^-63).
fn big_to_parts(x: &BigInt) -> (f64, i64) {
    let bits = x.bits();
    if bits == 0 {
        return (0.0, 0);
    }
    let mag = x.magnitude();
    if bits <= 64 {
        return (mag.to_f64().unwrap(), 0);
    }
    let shift = bits - 64;
    ((mag >> shift).to_f64().unwrap(), shift as i64)
}

/// The angle at `o` between the rays to `p` and `q` (radians, in [0, π]).
pub fn angle(o: [f64; 2], p: [f64; 2], q: [f64; 2]) -> Ext {
    let v = ints([o, p, q]);
    let u = [&v[1][0] - &v[0][0], &v[1][1] - &v[0][1]];
    let w = [&v[2][0] - &v[0][0], &v[2][1] - &v[0][1]];
    let cross = &u[0] * &w[1] - &u[1] * &w[0];
    let dot = &u[0] * &w[0] + &u[1] * &w[1];
    let (c, ce) = big_to_parts(&cross);
    let (d, de) = big_to_parts(&dot);
    let d = if sign(&dot) < 0 { -d } else { d };
    if c == 0.0 {
        return if d >= 0.0 { Ext::ZERO } else { Ext::new(std::f64::consts::PI, 0) };
    }
    if d == 0.0 {
        return Ext::new(std::f64::consts::FRAC_PI_2, 0);
    }
    let gap = ce - de;
    if gap < -900 {
        // |cross| / |dot| < 2^-836: atan2 is the ratio to within 2^-1600 relative.
        return if d > 0.0 { Ext::new(c / d, gap) } else { Ext::new(std::f64::consts::PI, 0) };
    }
    if gap > 900 {
        return Ext::new(std::f64::consts::FRAC_PI_2, 0);
    }
    let top = ce.max(de);
    let (cs, ds) = (c * 2f64.powi((ce - top) as i32), d * 2f64.powi((de - top) as i32));
    Ext::new(cs.atan2(ds), 0)
}

/// The three angles of a triangle (at corners 0, 1, 2).
pub fn angles(p: [[f64; 2]; 3]) -> [Ext; 3] {
    [angle(p[0], p[1], p[2]), angle(p[1], p[2], p[0]), angle(p[2], p[0], p[1])]
}

pub fn min_angle(p: [[f64; 2]; 3]) -> Ext {
    let a = angles(p);
    a[0].min(a[1]).min(a[2])
}

pub fn max_angle(p: [[f64; 2]; 3]) -> Ext {
    let a = angles(p);
    a[0].max(a[1]).max(a[2])
}

/// The smallest angle of a mesh (radians) and a triangle that has it.
pub fn mesh_min_angle(m: &Mesh) -> (Ext, u32) {
    let mut best = (Ext::new(4.0, 0), NONE);
    for t in 0..m.num_triangles() as u32 {
        let a = min_angle(m.points(t));
        if a.cmp_ext(best.0) == Ordering::Less {
            best = (a, t);
        }
    }
    best
}

pub fn mesh_max_angle(m: &Mesh) -> Ext {
    (0..m.num_triangles() as u32).map(|t| max_angle(m.points(t))).fold(Ext::ZERO, Ext::max)
}

// ---------------------------------------------------------------- meshes

/// Every triangle counter-clockwise by the exact orient2d (> 0).
pub fn check_ccw(m: &Mesh) -> Result<(), String> {
    for t in 0..m.num_triangles() as u32 {
        let p = m.points(t);
        let s = orient2d(p[0], p[1], p[2]);
        if s <= 0 {
            return Err(format!(
                "triangle {t} {:?} = {:?} is {} by the exact orient2d",
                m.triangle(t),
                p.map(|q| q.map(|c| format!("{c:e}"))),
                if s == 0 { "degenerate (collinear)" } else { "clockwise" }
            ));
        }
    }
    Ok(())
}

/// Neighbour `i` of `t` shares the edge opposite corner `i` and links back;
/// constrained bits agree on both sides.
pub fn check_links(m: &Mesh) -> Result<(), String> {
    for t in 0..m.num_triangles() as u32 {
        let v = m.triangle(t);
        for (i, &n) in m.neighbors(t).iter().enumerate() {
            if n == NONE {
                continue;
            }
            let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
            let w = m.triangle(n);
            let Some(j) = (0..3).find(|&j| m.neighbors(n)[j] == t) else {
                return Err(format!("triangle {n} does not link back to {t}"));
            };
            let (c, d) = (w[(j + 1) % 3], w[(j + 2) % 3]);
            if (c, d) != (b, a) {
                return Err(format!("triangles {t} and {n}: edge ({a},{b}) against ({c},{d})"));
            }
            if m.is_constrained(t, i) != m.is_constrained(n, j) {
                return Err(format!("triangles {t} and {n}: constrained bits differ on edge ({a},{b})"));
            }
        }
    }
    Ok(())
}

/// Constrained Delaunay by the exact incircle: for every interior edge that
/// is not constrained, the far vertex of the neighbour is not strictly
/// inside the circumcircle of the triangle (incircle <= 0). Returns the
/// number of violations with the first few described.
pub fn check_delaunay(m: &Mesh) -> Result<(), String> {
    let mut bad = 0usize;
    let mut first = Vec::new();
    for t in 0..m.num_triangles() as u32 {
        let v = m.triangle(t);
        for (i, &n) in m.neighbors(t).iter().enumerate() {
            if n == NONE || n < t || m.is_constrained(t, i) {
                continue;
            }
            let w = m.triangle(n);
            let Some(&far) = w.iter().find(|x| !v.contains(x)) else { continue };
            let p = m.points(t);
            let d = m.vertices()[far as usize];
            if incircle(p[0], p[1], p[2], d) > 0 {
                bad += 1;
                if first.len() < 3 {
                    first.push(format!(
                        "vertex {far} ({:e}, {:e}) strictly inside the circumcircle of triangle {t} {v:?} across an unconstrained edge",
                        d[0], d[1]
                    ));
                }
            }
        }
    }
    if bad == 0 {
        Ok(())
    } else {
        Err(format!("{bad} non-Delaunay edge(s) by the exact incircle: {}", first.join("; ")))
    }
}

/// Vertices `0..points.len()` are the points, bit for bit.
pub fn check_points_kept(m: &Mesh, points: &[[f64; 2]]) -> Result<(), String> {
    if m.num_vertices() < points.len() {
        return Err(format!("{} vertices for {} points", m.num_vertices(), points.len()));
    }
    for (i, (p, q)) in points.iter().zip(m.vertices()).enumerate() {
        if p[0].to_bits() != q[0].to_bits() || p[1].to_bits() != q[1].to_bits() {
            return Err(format!("vertex {i} is {q:?}, the input point was {p:?}"));
        }
    }
    Ok(())
}

/// The points on the boundary of the convex hull (vertices and points on
/// its edges), by the exact orient2d; `None` when all are collinear.
pub fn hull_boundary_count(points: &[[f64; 2]]) -> Option<usize> {
    let mut p: Vec<[f64; 2]> = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 || (2..p.len()).all(|i| orient2d(p[0], p[1], p[i]) == 0) {
        return None;
    }
    // Andrew's monotone chain keeping collinear points: pop only on a
    // right turn.
    let chain = |it: &mut dyn Iterator<Item = [f64; 2]>| {
        let mut h: Vec<[f64; 2]> = Vec::new();
        for q in it {
            while h.len() >= 2 && orient2d(h[h.len() - 2], h[h.len() - 1], q) < 0 {
                h.pop();
            }
            h.push(q);
        }
        h
    };
    let lower = chain(&mut p.iter().copied());
    let upper = chain(&mut p.iter().rev().copied());
    Some(lower.len() + upper.len() - 2)
}

/// A triangulation of the convex hull of all `points`: the Euler count
/// `2n - 2 - h` and every boundary edge with all points on its left or on it.
pub fn check_hull_triangulation(m: &Mesh, points: &[[f64; 2]]) -> Result<(), String> {
    let h = hull_boundary_count(points).ok_or("all points collinear")?;
    let want = 2 * points.len() - 2 - h;
    if m.num_triangles() != want {
        return Err(format!(
            "{} triangles; a triangulation of these {} points ({h} on the hull boundary) has {want}",
            m.num_triangles(),
            points.len()
        ));
    }
    for t in 0..m.num_triangles() as u32 {
        let v = m.triangle(t);
        for (i, &n) in m.neighbors(t).iter().enumerate() {
            if n != NONE {
                continue;
            }
            let (a, b) = (m.vertices()[v[(i + 1) % 3] as usize], m.vertices()[v[(i + 2) % 3] as usize]);
            if let Some(q) = points.iter().find(|&&q| orient2d(a, b, q) < 0) {
                return Err(format!("boundary edge {a:?}-{b:?} of triangle {t} has point {q:?} outside"));
            }
        }
    }
    Ok(())
}

pub mod isolate;
