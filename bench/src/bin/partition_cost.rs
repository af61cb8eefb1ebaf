//! What partitioned refinement costs in one process, against the serial
//! refinement of the same marks: the rounds, the interface splits reported,
//! and the time of the parts refined one after the other (so the sum of
//! what P ranks would do in parallel) and on 2 threads, for refine-all and
//! 10 % random marks on a jittered grid cut into vertical strips. Each
//! result is checked against the serial mesh. `cargo run --release -p lepp-bench
//! --bin partition_cost -- [grid n] [repeats]` (n = 354: 250k triangles).
use lepp::generate::{self, Rng};
use lepp::partition::{self, Interface};
use lepp::Mesh;
use std::time::Instant;

fn strips(m: &Mesh, parts: u32) -> Vec<u32> {
    (0..m.num_triangles() as u32)
        .map(|t| {
            let p = m.points(t);
            let x = (p[0][0] + p[1][0] + p[2][0]) / 3.0;
            ((x * parts as f64) as u32).min(parts - 1)
        })
        .collect()
}

fn best_of(repeats: usize, mut run: impl FnMut() -> f64) -> f64 {
    (0..repeats).map(|_| run()).fold(f64::INFINITY, f64::min)
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(354);
    let repeats: usize = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let mesh = generate::jittered_grid(n, 1);
    let nt = mesh.num_triangles();
    let random: Vec<u32> = Rng::new(7).sample(nt, nt / 10);
    println!("{nt} triangles; best of {repeats}; parts refined one after the other");
    println!("| marks | parts | rounds | splits sent | new triangles | serial ms | parts ms, 1 thread | ratio | 2 threads ms | ratio |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (name, marks) in [("all", (0..nt as u32).collect::<Vec<_>>()), ("10% random", random)] {
        let mut serial_mesh = mesh.clone();
        let serial = best_of(repeats, || {
            serial_mesh = mesh.clone();
            serial_mesh.mark(&marks).unwrap();
            let start = Instant::now();
            serial_mesh.refine();
            start.elapsed().as_secs_f64() * 1e3
        });
        let canonical = serial_mesh.canonical_form();
        for parts in [1u32, 2, 4, 8] {
            let part_of = strips(&mesh, parts);
            let mut stats = Default::default();
            let mut pieces: Vec<(Mesh, Interface)> = Vec::new();
            let mut timed = |threads: usize| {
                best_of(repeats, || {
                    pieces = (0..parts).map(|r| partition::extract(&mesh, &part_of, r).unwrap()).collect();
                    // Marks by whole index: part r holds whole triangle keep[k] at local k.
                    let mut local = vec![0u32; nt];
                    let mut count = vec![0u32; parts as usize];
                    for t in 0..nt {
                        let r = part_of[t] as usize;
                        local[t] = count[r];
                        count[r] += 1;
                    }
                    for &t in &marks {
                        pieces[part_of[t as usize] as usize].0.mark(&[local[t as usize]]).unwrap();
                    }
                    let mut views: Vec<(&mut Mesh, &mut Interface)> = pieces.iter_mut().map(|(m, i)| (m, i)).collect();
                    let start = Instant::now();
                    stats = partition::refine_parts_threaded(&mut views, threads).unwrap();
                    start.elapsed().as_secs_f64() * 1e3
                })
            };
            let two = timed(2);
            let time = timed(1);
            let views: Vec<(&Mesh, &Interface)> = pieces.iter().map(|(m, i)| (m, i)).collect();
            assert_eq!(partition::merge(&views).unwrap().canonical_form(), canonical, "{name}, {parts} parts");
            println!(
                "| {name} | {parts} | {} | {} | {} | {serial:.1} | {time:.1} | {:.2} | {two:.1} | {:.2} |",
                stats.rounds,
                stats.splits_sent,
                stats.bisections,
                time / serial,
                two / serial
            );
        }
    }
}
