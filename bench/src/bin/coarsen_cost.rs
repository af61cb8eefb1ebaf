//! Measures what coarsening costs: the history's bytes per triangle, and the
//! time of coarsening one refined patch of a large mesh (which should not
//! depend on the mesh size). `cargo run --release -p lepp-bench
//! --bin coarsen_cost -- [grid n]` (n = 708 gives about 1M triangles).
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(708);
    // History bytes per triangle: uniform refinement, then an adaptive mesh.
    let mut m = lepp::generate::jittered_grid(100, 1);
    for _ in 0..2 {
        m.mark_all();
        m.refine();
    }
    println!(
        "history after 2 uniform rounds: {} triangles, {:.2} bytes per triangle ({} bytes)",
        m.num_triangles(),
        m.history_bytes() as f64 / m.num_triangles() as f64,
        m.history_bytes()
    );
    for k in 0..8 {
        m.mark_near([0.2 + 0.07 * k as f64, 0.5], 0.05).unwrap();
        m.refine();
    }
    println!(
        "history after 8 local rounds: {} triangles, {:.2} bytes per triangle",
        m.num_triangles(),
        m.history_bytes() as f64 / m.num_triangles() as f64
    );
    m.mark_coarsen_all();
    m.coarsen();
    println!("history after coarsening it all: {} triangles, {} bytes", m.num_triangles(), m.history_bytes());

    // One marked patch on a large mesh.
    let mut big = lepp::generate::right_isosceles_grid(n);
    for r in [0.02, 0.015, 0.01, 0.005] {
        big.mark_near([0.5, 0.5], r).unwrap();
        big.refine();
    }
    // Later refinement elsewhere, so that the newest entities survive.
    big.mark_near([0.1, 0.1], 0.01).unwrap();
    big.refine();
    let (nt, nv) = (big.num_triangles(), big.num_vertices());
    for (pass, w) in [0.03, 0.03, 0.006, 0.006].into_iter().enumerate() {
        let mut m = big.clone();
        let t0 = Instant::now();
        m.mark_coarsen_where(|_, p| p.iter().all(|q| (q[0] - 0.5).abs() < w && (q[1] - 0.5).abs() < w));
        let marked = t0.elapsed();
        let t1 = Instant::now();
        let s = m.coarsen();
        let coarsen = t1.elapsed();
        if pass % 2 == 1 {
            println!(
                "{nt} triangles, {nv} vertices: one patch, {} marked, {} vertices removed, {} levels, \
                 {} -> {} triangles: coarsen {:.1} us ({:.0} ns per removed triangle); marking by predicate \
                 (O(n)) {:.1} ms",
                s.marked,
                s.vertices_removed,
                s.levels,
                s.triangles_before,
                s.triangles_after,
                coarsen.as_secs_f64() * 1e6,
                coarsen.as_secs_f64() * 1e9 / (s.triangles_before - s.triangles_after).max(1) as f64,
                marked.as_secs_f64() * 1e3
            );
            m.verify().unwrap();
        }
    }
}
