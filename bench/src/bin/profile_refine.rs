//! Profiling aid: refine every triangle of a jittered-grid mesh many times
//! (`perf record target/release/profile_refine [reps] [grid n]`).
fn main() {
    let arg = |i: usize, d: usize| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (reps, n) = (arg(1, 20), arg(2, 355));
    let base = lepp::generate::jittered_grid(n, 0);
    let mut total = 0.0;
    let mut new = 0;
    for _ in 0..reps {
        let mut m = base.clone();
        let t0 = std::time::Instant::now();
        m.mark_all();
        let s = m.refine();
        total += t0.elapsed().as_secs_f64();
        new += s.bisections;
    }
    println!("{:.1} ns per new triangle ({} triangles in)", total * 1e9 / new as f64, base.num_triangles());
}
