//! Profiling aid: is refinement of a large mesh bound by the order of its
//! triangles in memory? Times refine-all on a mesh read from a LEPPMSH1 file
//! as given and with its triangles renumbered along a Z-order curve.
//! `profile_order MESH REPS` times the given order only (for valgrind);
//! `profile_order MESH REPS MARKS` refines the marks of a LEPPIDX1 file.
fn read(path: &str) -> (Vec<f64>, Vec<i32>) {
    let b = std::fs::read(path).expect("mesh file");
    let nv = u64::from_le_bytes(b[8..16].try_into().unwrap()) as usize;
    let xy: Vec<f64> = b[24..24 + 16 * nv].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    let t: Vec<i32> = b[24 + 16 * nv..].chunks_exact(4).map(|c| i32::from_le_bytes(c.try_into().unwrap())).collect();
    (xy, t)
}

fn time_all(m: &lepp::Mesh, reps: usize, order: Option<&[u32]>) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let mut c = m.clone();
        let t0 = std::time::Instant::now();
        match order {
            Some(o) => c.mark(o).unwrap(),
            None => c.mark_all(),
        }
        let s = c.refine();
        best = best.min(t0.elapsed().as_secs_f64() * 1e9 / s.bisections as f64);
    }
    best
}

fn main() {
    let path = std::env::args().nth(1).expect("LEPPMSH1 file");
    let (xy, t) = read(&path);
    let mesh = |flat: &[i32]| {
        let v = xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        let t: Vec<[u32; 3]> = flat.chunks_exact(3).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32]).collect();
        lepp::Mesh::from_triangles(v, &t).unwrap()
    };
    let given = mesh(&t);
    let mut tris: Vec<[i32; 3]> = t.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let key = |c: &[i32; 3]| {
        let x = (c.iter().map(|&v| xy[2 * v as usize]).sum::<f64>() / 3.0 * 65535.0) as u32;
        let y = (c.iter().map(|&v| xy[2 * v as usize + 1]).sum::<f64>() / 3.0 * 65535.0) as u32;
        (0..16).fold(0u64, |k, b| k | (((x >> b) & 1) as u64) << (2 * b) | (((y >> b) & 1) as u64) << (2 * b + 1))
    };
    let mut by_z: Vec<u32> = (0..tris.len() as u32).collect();
    by_z.sort_by_key(|&i| key(&tris[i as usize]));
    tris.sort_by_key(key);
    let flat: Vec<i32> = tris.iter().flatten().copied().collect();
    let sorted = mesh(&flat);
    if let Some(marks) = std::env::args().nth(3) {
        // LEPPIDX1 marks file: time refining those marks (workload b).
        let b = std::fs::read(&marks).expect("marks file");
        let m: Vec<u32> = b[16..].chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
        let reps = std::env::args().nth(2).and_then(|r| r.parse().ok()).unwrap_or(5);
        println!("marks {:.1} ns/new tri", time_all(&given, reps, Some(&m)));
        return;
    }
    if let Some(reps) = std::env::args().nth(2).and_then(|r| r.parse().ok()) {
        // Quick mode for valgrind: the given order only.
        println!("given order {:.1} ns/new tri", time_all(&given, reps, None));
        return;
    }
    for _ in 0..3 {
        println!(
            "given order {:.1} ns/new tri, given order processed along Z {:.1}, renumbered along Z {:.1}",
            time_all(&given, 5, None),
            time_all(&given, 5, Some(&by_z)),
            time_all(&sorted, 5, None)
        );
    }
}
