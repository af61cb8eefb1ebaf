//! Lepp-Bisection of a large call at 1 and 2 threads against the serial loop
//! (`cargo run --release -p lepp-bench --bin thread_cost -- [grid n] [reps]`):
//! best-of-reps wall time of the refine call, refine-all and 10 % random marks.
use lepp::generate::{self, Rng};
use std::time::Instant;

fn best(reps: usize, mut f: impl FnMut() -> f64) -> f64 {
    (0..reps).map(|_| f()).fold(f64::INFINITY, f64::min)
}

fn main() {
    let arg = |i: usize, d: usize| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (n, reps) = (arg(1, 355), arg(2, 7));
    let base = generate::jittered_grid(n, 0);
    let nt = base.num_triangles();
    let sets = [("all", (0..nt as u32).collect::<Vec<_>>()), ("10% random", Rng::new(9).sample(nt, nt / 10))];
    println!("| marks | triangles in | new | serial ms | blocks 1 thread ms | 2 threads ms | 2 / 1 |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for (name, marks) in &sets {
        let run = |threads: usize, serial: bool| {
            best(reps, || {
                let mut m = base.clone();
                m.set_num_threads(threads as i64).unwrap();
                m.mark(marks).unwrap();
                let t0 = Instant::now();
                if serial {
                    m.refine_serial_reference();
                } else {
                    m.refine();
                }
                t0.elapsed().as_secs_f64() * 1e3
            })
        };
        let mut probe = base.clone();
        probe.mark(marks).unwrap();
        let new = probe.refine().bisections;
        let (s, one, two) = (run(1, true), run(1, false), run(2, false));
        println!("| {name} | {nt} | {new} | {s:.1} | {one:.1} | {two:.1} | {:.2} |", one / two);
    }
}
