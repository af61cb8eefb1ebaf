//! Test and benchmark geometry made in code, so that tests, the paper report
//! and the benchmarks need no files: Delaunay meshes of random and jittered
//! points (built with spade), structured meshes full of ties, and the
//! single-Lepp meshes of thesis Fig. 4.35.

use crate::mesh::Mesh;
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// SplitMix64: a tiny, well-mixed, reproducible generator (no crate needed).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in [0, n).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// `k` distinct values from [0, n) (partial Fisher–Yates).
    pub fn sample(&mut self, n: usize, k: usize) -> Vec<u32> {
        let mut all: Vec<u32> = (0..n as u32).collect();
        let k = k.min(n);
        for i in 0..k {
            let j = i + self.below(n - i);
            all.swap(i, j);
        }
        all.truncate(k);
        all
    }

    pub fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            v.swap(i, self.below(i + 1));
        }
    }
}

/// The Delaunay triangulation of `points` (spade), as a lepp mesh. Duplicate
/// points are merged by spade; the mesh keeps spade's vertex order.
pub fn delaunay(points: &[[f64; 2]]) -> Mesh {
    let pts: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let dt: DelaunayTriangulation<Point2<f64>> =
        DelaunayTriangulation::bulk_load(pts).expect("generated points are finite and in range");
    let vertices: Vec<[f64; 2]> = dt.vertices().map(|v| [v.position().x, v.position().y]).collect();
    let triangles: Vec<[u32; 3]> = dt.inner_faces().map(|f| f.vertices().map(|v| v.fix().index() as u32)).collect();
    Mesh::from_triangles(vertices, &triangles).expect("a Delaunay triangulation is a valid mesh")
}

/// Delaunay mesh of `n` uniform random points in the unit square plus its
/// four corners (the thesis's D1k/D5k/D10k meshes).
pub fn random_delaunay(n: usize, seed: u64) -> Mesh {
    let mut rng = Rng::new(seed);
    let mut pts = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    pts.extend((0..n).map(|_| [rng.uniform(), rng.uniform()]));
    delaunay(&pts)
}

/// Delaunay mesh of an `n`×`n` grid of the unit square whose interior points
/// are jittered by U(-0.3h, 0.3h), as the peer benchmark's inputs.
pub fn jittered_grid(n: usize, seed: u64) -> Mesh {
    let mut rng = Rng::new(seed);
    let h = 1.0 / (n - 1) as f64;
    let mut pts = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let mut p = [i as f64 * h, j as f64 * h];
            if i > 0 && j > 0 && i + 1 < n && j + 1 < n {
                p[0] += (rng.uniform() - 0.5) * 0.6 * h;
                p[1] += (rng.uniform() - 0.5) * 0.6 * h;
            }
            pts.push(p);
        }
    }
    delaunay(&pts)
}

/// The unit square split into `n`×`n` cells, each cut into two right
/// isosceles triangles: every triangle has two tied legs, and the diagonals
/// tie with each other: a mesh full of ties with dyadic coordinates when `n`
/// is a power of two.
pub fn right_isosceles_grid(n: usize) -> Mesh {
    let h = 1.0 / n as f64;
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            v.push([i as f64 * h, j as f64 * h]);
        }
    }
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            // Alternate the diagonal so both orientations of ties occur.
            if (i + j) % 2 == 0 {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                t.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                t.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    Mesh::from_triangles(v, &t).expect("grid is valid")
}

/// Equilateral triangles on a triangular lattice with `n` rows (all three
/// edges of every triangle tie).
pub fn equilateral_lattice(n: usize) -> Mesh {
    let h = 3f64.sqrt() / 2.0;
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            v.push([i as f64 + 0.5 * j as f64, j as f64 * h]);
        }
    }
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
            t.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::from_triangles(v, &t).expect("lattice is valid")
}

/// A mesh covered by a single Lepp (thesis Fig. 4.34–4.35): a fan of
/// `count` triangles around the origin with apex angle `degrees`, radii
/// growing by `growth` per step, so that each triangle's longest edge is the
/// spoke it shares with the next one. Lepp of the first triangle runs through
/// them all. Needs `count * degrees < 360` and `growth > 1`.
pub fn single_lepp_fan(degrees: f64, count: usize, growth: f64) -> Mesh {
    let step = degrees.to_radians();
    let mut v = vec![[0.0, 0.0]];
    let mut r = 1.0;
    for k in 0..=count {
        let a = k as f64 * step;
        v.push([r * a.cos(), r * a.sin()]);
        r *= growth;
    }
    let t: Vec<[u32; 3]> = (0..count as u32).map(|k| [0, k + 1, k + 2]).collect();
    Mesh::from_triangles(v, &t).expect("fan is valid")
}

/// A strip of needle triangles (smallest angles near zero): points on two
/// parallel lines a distance `height` apart, offset by half a step.
pub fn sliver_strip(n: usize, height: f64) -> Mesh {
    let mut v = Vec::new();
    for i in 0..=n {
        v.push([i as f64, 0.0]);
        v.push([i as f64 + 0.5, height]);
    }
    let mut t = Vec::new();
    for i in 0..n as u32 {
        let (a, b, c, d) = (2 * i, 2 * i + 2, 2 * i + 1, 2 * i + 3);
        t.push([a, b, c]);
        t.push([b, d, c]);
    }
    Mesh::from_triangles(v, &t).expect("strip is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generated_meshes_verify() {
        for m in [
            random_delaunay(200, 1),
            jittered_grid(12, 2),
            right_isosceles_grid(4),
            equilateral_lattice(4),
            single_lepp_fan(18.0, 12, 1.05),
            sliver_strip(10, 1e-3),
        ] {
            m.verify().unwrap();
        }
    }

    #[test]
    fn fan_is_one_lepp() {
        let m = single_lepp_fan(18.0, 12, 1.05);
        assert_eq!(m.lepp(0).len(), 12);
    }
}
