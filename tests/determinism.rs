//! Determinism: the same input gives bit-identical output arrays (vertices,
//! triangles, neighbours, markers, parents) across runs, across threads, and
//! for any order (and repetition) of the same marks. The output is hashed.
//! (Across processes: tools/tests/determinism.rs, on `lepp-demo`.)

mod hash;

use lepp::generate::{self, Rng};
use lepp::{Mesh, QualityParams};

/// An adaptive loop: Lepp-Bisection rounds with marks in an order given by
/// `order_seed` (0: ascending), Lepp-Delaunay, more rounds. The marks of each
/// round are the same set whatever the order.
fn pipeline(order_seed: u64) -> Vec<u64> {
    let mut hashes = Vec::new();
    let mut m = generate::random_delaunay(3000, 11);
    let mut choose = Rng::new(5);
    let mut order = Rng::new(order_seed);
    for round in 0..8 {
        let n = m.num_triangles();
        let mut marks = choose.sample(n, n / 20);
        if order_seed != 0 {
            order.shuffle(&mut marks);
            let again: Vec<u32> = marks.iter().step_by(3).copied().collect();
            marks.extend(again);
        } else {
            marks.sort_unstable();
        }
        m.mark(&marks).unwrap();
        if round == 4 {
            m.refine_quality(&QualityParams { min_angle_deg: Some(28.0), ..QualityParams::default() }, None, None)
                .unwrap();
        } else {
            m.refine();
        }
        hashes.push(hash::of(&m));
    }
    let mut q = Mesh::from_pslg(&generate::pslg_square_with_holes(2)).unwrap();
    q.refine_quality(
        &QualityParams { min_angle_deg: Some(30.0), max_area: Some(1e-3), ..QualityParams::default() },
        None,
        None,
    )
    .unwrap();
    hashes.push(hash::of(&q));
    hashes
}

#[test]
fn repeated_runs_are_bit_identical() {
    let first = pipeline(0);
    assert_eq!(pipeline(0), first);
    // Sanity: the hash sees a change.
    let mut m = generate::random_delaunay(3000, 11);
    let h = hash::of(&m);
    m.mark(&[0]).unwrap();
    m.refine();
    assert_ne!(hash::of(&m), h);
}

#[test]
fn the_order_of_the_marks_does_not_change_a_bit() {
    let first = pipeline(0);
    for seed in [1, 2, 3] {
        assert_eq!(pipeline(seed), first, "marks shuffled with seed {seed}");
    }
}

/// Mark sets large enough to be processed cell by cell (4096 marks and
/// more), through both paths to index order: a scan of the flags (more
/// than 1/8 of the triangles) and a sort (fewer).
#[test]
fn large_mark_sets_in_any_order_give_the_same_bits() {
    let base = generate::jittered_grid(150, 3);
    let n = base.num_triangles();
    for k in [n / 2, n / 9] {
        assert!(k >= 4096, "{k} marks");
        let marks = Rng::new(k as u64).sample(n, k);
        let run = |marks: &[u32]| {
            let mut m = base.clone();
            m.mark(marks).unwrap();
            m.refine();
            m.verify().unwrap();
            hash::of(&m)
        };
        let mut sorted = marks.clone();
        sorted.sort_unstable();
        let first = run(&sorted);
        for seed in [1, 2] {
            let mut shuffled = marks.clone();
            Rng::new(seed).shuffle(&mut shuffled);
            shuffled.extend(marks.iter().step_by(5).copied());
            assert_eq!(run(&shuffled), first, "{k} marks, shuffled with seed {seed}");
        }
    }
}

#[test]
fn threads_give_the_same_bits() {
    let serial = pipeline(0);
    for threads in [2, 8] {
        let all: Vec<Vec<u64>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads).map(|i| s.spawn(move || pipeline(i % 3))).collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        assert!(all.iter().all(|h| *h == serial), "{threads} threads");
    }
}
