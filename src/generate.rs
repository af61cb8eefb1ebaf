//! Test and benchmark geometry made in code, so that tests, the paper report
//! and the benchmarks need no files: Delaunay meshes of random and jittered
//! points (built with spade), structured meshes full of ties, and the
//! single-Lepp meshes of thesis Fig. 4.35; and PSLGs for quality meshing
//! (squares with holes, stars, combs, spirals, slits, Ruppert's annulus,
//! key- and guitar-like outlines, small-angle wedges).

use crate::mesh::Mesh;
use crate::meshing::pslg::{Pslg, Region};
use crate::tetmesh::TetMesh;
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

/// The mesh with the thread count and block threshold the environment asks
/// for (`LEPP_TEST_THREADS`, `LEPP_TEST_BLOCK_MIN_MARKS`): scripts/test.sh
/// runs the refinement tests a second time on threads, in blocks from the
/// first mark, through the meshes made here.
fn as_tests_ask(mut m: Mesh) -> Mesh {
    let var = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<usize>().ok());
    if let Some(n) = var("LEPP_TEST_THREADS") {
        m.set_num_threads(n as i64).unwrap();
    }
    if let Some(n) = var("LEPP_TEST_BLOCK_MIN_MARKS") {
        m.set_block_min_marks(n);
        m.set_threads_min_density(0.0);
    }
    m
}

/// The Delaunay triangulation of `points` (spade), as a lepp mesh. Duplicate
/// points are merged by spade; the mesh keeps spade's vertex order.
pub fn delaunay(points: &[[f64; 2]]) -> Mesh {
    let pts: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let dt: DelaunayTriangulation<Point2<f64>> =
        DelaunayTriangulation::bulk_load(pts).expect("generated points are finite and in range");
    let vertices: Vec<[f64; 2]> = dt.vertices().map(|v| [v.position().x, v.position().y]).collect();
    let triangles: Vec<[u32; 3]> = dt.inner_faces().map(|f| f.vertices().map(|v| v.fix().index() as u32)).collect();
    as_tests_ask(Mesh::from_triangles(vertices, &triangles).expect("a Delaunay triangulation is a valid mesh"))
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
    as_tests_ask(Mesh::from_triangles(v, &t).expect("grid is valid"))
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
    as_tests_ask(Mesh::from_triangles(v, &t).expect("lattice is valid"))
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
    as_tests_ask(Mesh::from_triangles(v, &t).expect("fan is valid"))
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
    as_tests_ask(Mesh::from_triangles(v, &t).expect("strip is valid"))
}

/// Appends a closed polygon (counter-clockwise or not) to `p` as points and
/// segments with `marker`; returns the index of its first point.
pub fn push_loop(p: &mut Pslg, pts: &[[f64; 2]], marker: i32) -> u32 {
    let base = p.points.len() as u32;
    let n = pts.len() as u32;
    p.points.extend_from_slice(pts);
    for k in 0..n {
        p.segments.push([base + k, base + (k + 1) % n]);
        p.segment_markers.push(marker);
    }
    base
}

/// Axis-aligned rectangle corners, counter-clockwise.
fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> [[f64; 2]; 4] {
    [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

/// Regular `n`-gon of radius `r` around `c`, rotated by `phase` radians.
fn ngon(c: [f64; 2], r: f64, n: usize, phase: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

/// The unit square (marker 1) with a `k`×`k` grid of square holes (marker 2)
/// of side `0.4 / k`.
pub fn pslg_square_with_holes(k: usize) -> Pslg {
    let mut p = Pslg::default();
    push_loop(&mut p, &rect(0.0, 0.0, 1.0, 1.0), 1);
    let h = 1.0 / k as f64;
    for i in 0..k {
        for j in 0..k {
            let c = [(i as f64 + 0.5) * h, (j as f64 + 0.5) * h];
            let s = 0.2 * h;
            push_loop(&mut p, &rect(c[0] - s, c[1] - s, c[0] + s, c[1] + s), 2);
            p.holes.push(c);
        }
    }
    p
}

/// A star polygon with `arms` tips of angle `tip_deg` (outer radius 1).
pub fn pslg_star(arms: usize, tip_deg: f64) -> Pslg {
    let half = std::f64::consts::PI / arms as f64;
    let t = (tip_deg.to_radians() / 2.0).tan();
    let r = t / (half.sin() + t * half.cos());
    let mut pts = Vec::new();
    for k in 0..arms {
        let a = 2.0 * half * k as f64;
        pts.push([a.cos(), a.sin()]);
        pts.push([r * (a + half).cos(), r * (a + half).sin()]);
    }
    let mut p = Pslg::default();
    push_loop(&mut p, &pts, 1);
    p
}

/// A comb: a base bar of height 0.3 with `teeth` rectangular teeth of length
/// `length` and width 0.5 (gaps 0.5); all corners 90° or 270°.
pub fn pslg_comb(teeth: usize, length: f64) -> Pslg {
    let mut pts = vec![[0.0, 0.0], [teeth as f64 - 0.5, 0.0]];
    for k in (0..teeth).rev() {
        let x = k as f64;
        pts.push([x + 0.5, 0.3]);
        pts.push([x + 0.5, 0.3 + length]);
        pts.push([x, 0.3 + length]);
        pts.push([x, 0.3]);
    }
    pts.dedup();
    // The first tooth's left side continues the bar's left side.
    pts.retain(|q| *q != [0.0, 0.3]);
    let mut p = Pslg::default();
    push_loop(&mut p, &pts, 1);
    p
}

/// A square `[-s, s]²` (s = turns + 1) holding a rectilinear spiral wall of
/// `turns` turns: an open chain of segments (marker 3), so the domain is a
/// spiral corridor of width 1 plus the margin.
pub fn pslg_spiral(turns: usize) -> Pslg {
    let s = turns as f64 + 1.0;
    let mut p = Pslg::default();
    push_loop(&mut p, &rect(-s, -s, s, s), 1);
    let mut q = [0.0, 0.0];
    let dirs = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];
    let mut prev = p.points.len() as u32;
    p.points.push(q);
    for k in 0..4 * turns {
        let len = 0.5 * (k / 2 + 1) as f64;
        q = [q[0] + dirs[k % 4][0] * len, q[1] + dirs[k % 4][1] * len];
        p.points.push(q);
        let cur = prev + 1;
        p.segments.push([prev, cur]);
        p.segment_markers.push(3);
        prev = cur;
    }
    p
}

/// A unit square with a thin slit hole of width `w` across the middle
/// (from x = 0.1 to 0.9).
pub fn pslg_slit(w: f64) -> Pslg {
    let mut p = Pslg::default();
    push_loop(&mut p, &rect(0.0, 0.0, 1.0, 1.0), 1);
    push_loop(&mut p, &rect(0.1, 0.5 - w / 2.0, 0.9, 0.5 + w / 2.0), 2);
    p.holes.push([0.5, 0.5]);
    p
}

/// Ruppert's grading test (thesis §5.7.4): a unit square centred inside a
/// square of side `d`; the annulus between them is the domain.
pub fn pslg_annulus(d: f64) -> Pslg {
    let mut p = Pslg::default();
    let h = d / 2.0;
    push_loop(&mut p, &rect(-h, -h, h, h), 1);
    push_loop(&mut p, &rect(-0.5, -0.5, 0.5, 0.5), 2);
    p.holes.push([0.0, 0.0]);
    p
}

/// A key-like outline (after thesis Fig. 5.40): a round head of radius 1
/// with a round hole, a shaft to x = 4 with rectangular teeth below.
pub fn pslg_key() -> Pslg {
    let hw = 0.25; // half width of the shaft
    let a0 = f64::asin(hw);
    let n = 32;
    let mut pts = Vec::new();
    // Head from the top junction counter-clockwise round to the bottom junction.
    for k in 0..=n {
        let a = a0 + (std::f64::consts::TAU - 2.0 * a0) * k as f64 / n as f64;
        pts.push([a.cos(), a.sin()]);
    }
    // Shaft bottom with two teeth hanging down, then the tip; the closing
    // segment is the shaft's top side.
    for (x0, x1, depth) in [(1.8, 2.4, 0.35), (3.0, 3.5, 0.3)] {
        pts.extend([[x0, -hw], [x0, -hw - depth], [x1, -hw - depth], [x1, -hw]]);
    }
    pts.push([4.0, -hw]);
    pts.push([4.0, hw]);
    let mut p = Pslg::default();
    push_loop(&mut p, &pts, 1);
    push_loop(&mut p, &ngon([-0.2, 0.0], 0.4, 16, 0.0), 2);
    p.holes.push([-0.2, 0.0]);
    p
}

/// A guitar-like outline (after thesis Fig. 5.41): a waisted body (polar
/// curve), a neck, a round sound hole and a thin bridge slot.
pub fn pslg_guitar() -> Pslg {
    let r = |phi: f64| 1.0 + 0.3 * (2.0 * phi).cos() + 0.15 * phi.cos();
    let at = |phi: f64| [-r(phi) * phi.sin(), r(phi) * phi.cos()];
    let neck = 0.15;
    // Where the body meets the neck's sides (x = -neck on the left).
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if -at(mid)[0] < neck {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let phi1 = hi;
    let n = 64;
    let mut pts: Vec<[f64; 2]> =
        (0..=n).map(|k| at(phi1 + (std::f64::consts::TAU - 2.0 * phi1) * k as f64 / n as f64)).collect();
    let top = 3.2;
    pts.push([pts[n][0], top]);
    pts.push([pts[0][0], top]);
    let mut p = Pslg::default();
    push_loop(&mut p, &pts, 1);
    push_loop(&mut p, &ngon([0.0, 0.55], 0.28, 16, 0.0), 2);
    p.holes.push([0.0, 0.55]);
    push_loop(&mut p, &rect(-0.35, -0.75, 0.35, -0.68), 3);
    p.holes.push([0.0, -0.715]);
    p.regions.push(Region { point: [0.0, 2.5], id: 7, max_area: 0.0 });
    p
}

/// A wedge (pizza slice) of radius 1 with apex angle `deg` at the origin.
pub fn pslg_wedge(deg: f64) -> Pslg {
    let a = deg.to_radians();
    let mut p = Pslg::default();
    push_loop(&mut p, &[[0.0, 0.0], [1.0, 0.0], [a.cos(), a.sin()]], 1);
    p
}

/// A square `[-1, 1]²` with `k` dangling segments from the origin,
/// `deg` degrees apart (small-angle clusters as in CGAL's `clusters.poly`).
pub fn pslg_fan(k: usize, deg: f64) -> Pslg {
    let mut p = Pslg::default();
    push_loop(&mut p, &rect(-1.0, -1.0, 1.0, 1.0), 1);
    let o = p.points.len() as u32;
    p.points.push([0.0, 0.0]);
    for j in 0..k {
        let a = (j as f64 * deg).to_radians();
        let len = 0.5 + 0.05 * j as f64;
        p.points.push([len * a.cos(), len * a.sin()]);
        p.segments.push([o, o + 1 + j as u32]);
        p.segment_markers.push(4);
    }
    p
}

/// The grid points of the unit cube, `n` cells a side, vertex `(i, j, k)`
/// at index `(i (n + 1) + j) (n + 1) + k`; interior points moved by up to
/// `jitter` cell widths in each coordinate (seeded).
fn cube_points(n: usize, jitter: f64, seed: u64) -> Vec<[f64; 3]> {
    let mut rng = Rng::new(seed);
    let h = 1.0 / n as f64;
    let mut p = Vec::with_capacity((n + 1).pow(3));
    for i in 0..=n {
        for j in 0..=n {
            for k in 0..=n {
                let mut q = [i, j, k].map(|c| c as f64 * h);
                if jitter > 0.0 && [i, j, k].iter().all(|&c| c > 0 && c < n) {
                    for c in &mut q {
                        *c += (2.0 * rng.uniform() - 1.0) * jitter * h;
                    }
                }
                p.push(q);
            }
        }
    }
    p
}

/// The unit cube in `n`^3 cells, each split into tetrahedra by `split(i, j,
/// k)`: local corner lists over the cell's corners `4a + 2b + c` (offsets
/// `a, b, c` in x, y, z).
fn cube_mesh(
    n: usize,
    jitter: f64,
    seed: u64,
    split: impl Fn(usize, usize, usize) -> &'static [[usize; 4]],
) -> TetMesh {
    let points = cube_points(n, jitter, seed);
    let at = |i: usize, j: usize, k: usize| ((i * (n + 1) + j) * (n + 1) + k) as u32;
    let mut tets = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let v: [u32; 8] = std::array::from_fn(|c| at(i + (c >> 2), j + ((c >> 1) & 1), k + (c & 1)));
                tets.extend(split(i, j, k).iter().map(|t| t.map(|c| v[c])));
            }
        }
    }
    TetMesh::from_tetrahedra(points, &tets).expect("cube meshes are valid")
}

/// The Kuhn (Freudenthal) cube: `n`^3 cells of 6 tetrahedra around the
/// diagonal from corner 0 to corner 7, all similar (self-similar under
/// longest-edge bisection); `jitter` moves interior points (0: none), at
/// most 0.25: a Kuhn tetrahedron's smallest height is h/√2, and a vertex
/// and its opposite face move toward each other by less than 2√2 · 0.25 h.
pub fn kuhn_cube(n: usize, jitter: f64, seed: u64) -> TetMesh {
    assert!((0.0..=0.25).contains(&jitter), "kuhn_cube: jitter {jitter} outside 0..=0.25 can fold tetrahedra");
    const KUHN: [[usize; 4]; 6] = [[0, 1, 3, 7], [0, 1, 5, 7], [0, 2, 3, 7], [0, 2, 6, 7], [0, 4, 5, 7], [0, 4, 6, 7]];
    cube_mesh(n, jitter, seed, |_, _, _| &KUHN)
}

/// The cube in `n`^3 cells of 5 tetrahedra (a regular-like middle one and
/// four corners), alternating between the two mirror splits so that faces
/// match: every cell's edges tie in length with many others.
pub fn five_tet_cube(n: usize) -> TetMesh {
    const A: [[usize; 4]; 5] = [[0, 3, 5, 6], [1, 0, 3, 5], [2, 0, 3, 6], [4, 0, 5, 6], [7, 3, 5, 6]];
    const B: [[usize; 4]; 5] = [[1, 2, 4, 7], [0, 1, 2, 4], [3, 1, 2, 7], [5, 1, 4, 7], [6, 2, 4, 7]];
    cube_mesh(n, 0.0, 0, |i, j, k| if (i + j + k) % 2 == 0 { &A } else { &B })
}

/// A copy of `mesh` with vertices and tetrahedra renumbered by seeded
/// random permutations and each tetrahedron's corners rotated (an even
/// permutation, so orientation is kept): the same geometry, numbered
/// another way.
pub fn renumbered(mesh: &TetMesh, seed: u64) -> TetMesh {
    let mut rng = Rng::new(seed);
    let mut order: Vec<u32> = (0..mesh.num_vertices() as u32).collect();
    rng.shuffle(&mut order);
    let mut new_of = vec![0u32; order.len()];
    for (new, &old) in order.iter().enumerate() {
        new_of[old as usize] = new as u32;
    }
    let points = order.iter().map(|&v| mesh.vertices()[v as usize]).collect();
    let mut tets: Vec<[u32; 4]> = mesh.tetrahedra().map(|t| t.map(|v| new_of[v as usize])).collect();
    rng.shuffle(&mut tets);
    const EVEN: [[usize; 4]; 3] = [[0, 1, 2, 3], [1, 2, 0, 3], [0, 2, 3, 1]];
    for t in &mut tets {
        let p = EVEN[rng.below(3)];
        *t = p.map(|c| t[c]);
    }
    TetMesh::from_tetrahedra(points, &tets).expect("a renumbered valid mesh is valid")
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
