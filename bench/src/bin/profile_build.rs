//! Profiling aid: build a mesh from a caller's arrays (`Mesh::from_triangles`,
//! with every validity check, the overlap test included) from a jittered grid
//! (`profile_build [reps] [grid n]`; n = 355 is 250k triangles, 708 is 1M).
fn main() {
    let arg = |i: usize, d: usize| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (reps, n) = (arg(1, 5), arg(2, 355));
    let m = lepp::generate::jittered_grid(n, 0);
    let (v, t): (Vec<[f64; 2]>, Vec<[u32; 3]>) = (m.vertices().to_vec(), m.triangles().collect());
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let v = v.clone();
        let t0 = std::time::Instant::now();
        let built = lepp::Mesh::from_triangles(v, &t).unwrap();
        best = best.min(t0.elapsed().as_secs_f64());
        assert_eq!(built.num_triangles(), t.len());
    }
    println!("{:.2} ms per build of {} triangles (best of {reps})", best * 1e3, t.len());
}
