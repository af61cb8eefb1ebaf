//! Profiling aid: one refine call of `marks` (all or a 10 % sample) of a
//! jittered grid, serial loop or blocks (`profile_blocks serial|blocks all|sparse [threads]`).
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("blocks", |s| s.as_str()).to_string();
    let which = args.get(2).map_or("all", |s| s.as_str()).to_string();
    let threads: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let base = lepp::generate::jittered_grid(355, 0);
    let n = base.num_triangles();
    let marks: Vec<u32> =
        if which == "all" { (0..n as u32).collect() } else { lepp::generate::Rng::new(9).sample(n, n / 10) };
    let mut m = base.clone();
    m.set_num_threads(threads);
    m.mark(&marks).unwrap();
    let t0 = std::time::Instant::now();
    let s = if mode == "serial" { m.refine_serial_reference() } else { m.refine() };
    println!("{mode} {which} {threads}: {:.2} ms, {} new", t0.elapsed().as_secs_f64() * 1e3, s.bisections);
}
