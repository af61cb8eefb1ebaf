//! The mesh families the property tests of coarsening and threads draw
//! from: random, jittered, tie-heavy, equilateral, single-Lepp and sliver
//! meshes, with boundary markers and two regions so that markers travel.
// Each test crate that includes this module uses a part of it.
#![allow(dead_code)]

use lepp::generate::{self, Rng};
use lepp::{Mesh, NONE};

/// One of the mesh families, chosen by `kind`.
pub fn family(kind: u8, size: usize, seed: u64) -> Mesh {
    match kind % 6 {
        0 => generate::random_delaunay(size, seed),
        1 => generate::jittered_grid(3 + size / 20, seed),
        2 => generate::right_isosceles_grid(1 + size / 30),
        3 => generate::equilateral_lattice(1 + size / 30),
        4 => generate::single_lepp_fan(5.0 + (seed % 30) as f64, 9, 1.02 + (seed % 7) as f64 * 0.01),
        _ => generate::sliver_strip(2 + size / 10, 10f64.powi(-((seed % 9) as i32) - 1)),
    }
}

/// [`family`] with boundary markers (by side of the bounding box) and two
/// regions, so that markers travel.
pub fn mesh_of(kind: u8, size: usize, seed: u64) -> Mesh {
    let mut m = family(kind, size, seed);
    let markers: Vec<[i32; 3]> = (0..m.num_triangles() as u32)
        .map(|t| {
            let n = m.neighbors(t);
            [0, 1, 2].map(|i| if n[i] == NONE { 1 + (t as i32 + i as i32) % 3 } else { 0 })
        })
        .collect();
    // Interior edges between the two regions are constrained by nothing
    // here; boundary markers must agree on both halves, which they do.
    m.set_edge_markers(&markers).unwrap();
    let regions: Vec<i32> = (0..m.num_triangles() as u32).map(|t| i32::from(m.points(t)[0][0] < 0.5)).collect();
    m.set_triangle_markers(&regions).unwrap();
    m
}

/// `percent` % of `n` triangles (at least one), drawn without repeats.
pub fn random_marks(rng: &mut Rng, n: usize, percent: usize) -> Vec<u32> {
    rng.sample(n, (n * percent / 100).max(1).min(n))
}
