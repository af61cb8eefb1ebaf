//! Profiling aid: refine-all of a 250k jittered grid ten times, in blocks
//! or by the serial loop (`profile_blocks2 [serial]`).
fn main() {
    let serial = std::env::args().nth(1).is_some_and(|a| a == "serial");
    let base = lepp::generate::jittered_grid(355, 0);
    let n = base.num_triangles();
    let marks: Vec<u32> = (0..n as u32).collect();
    let mut total = 0.0;
    for _ in 0..10 {
        let mut m = base.clone();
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
