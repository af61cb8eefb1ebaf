//! Profiling aid: refine-all (or 10 % with `sparse`) of a 250k jittered grid
//! ten times (`perf record target/release/profile_threads serial|blocks THREADS [sparse]`).
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let serial = args.get(1).is_some_and(|a| a == "serial");
    let threads: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let sparse = args.get(3).is_some_and(|a| a == "sparse");
    let base = lepp::generate::jittered_grid(355, 0);
    let n = base.num_triangles();
    let marks: Vec<u32> = if sparse { lepp::generate::Rng::new(9).sample(n, n / 10) } else { (0..n as u32).collect() };
    let mut total = 0.0;
    for _ in 0..10 {
        let mut m = base.clone();
        m.set_num_threads(threads as i64).unwrap();
        m.mark(&marks).unwrap();
        let t0 = std::time::Instant::now();
        if serial {
            m.refine_serial_reference();
        } else {
            m.refine();
        }
        total += t0.elapsed().as_secs_f64();
    }
    println!("{:.1} ms per call", total * 100.0);
}
