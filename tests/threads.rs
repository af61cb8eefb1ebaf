//! Lepp-Bisection in blocks and on threads (issue 16): the same mesh as the
//! serial loop, the same arrays for every thread count (a hash of every array
//! a caller reads back, and the statistics), on random, tie-heavy, sliver and
//! single-Lepp meshes, with blocks from the first mark on so that small
//! meshes cross many block borders; budgets, cancel and coarsening after it.

mod families;
mod hash;

use families::{mesh_of, random_marks};
use lepp::generate::{self, Rng};
use lepp::{Budget, Mesh, Progress, Stop};
use proptest::prelude::*;
use std::time::Duration;

/// Refines `marks` of `input` with `threads` threads, in blocks from
/// `block_min` marks on: the mesh and the call's statistics.
fn refined(input: &Mesh, marks: &[u32], threads: usize, block_min: usize) -> (Mesh, lepp::RefineStats) {
    let mut m = input.clone();
    m.set_num_threads(threads as i64).unwrap();
    m.set_block_min_marks(block_min);
    m.set_threads_min_density(0.0);
    m.mark(marks).unwrap();
    let s = m.refine();
    (m, s)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Several rounds of refinement: after each, 2, 3 and 8 threads give
    /// the arrays and statistics of 1 thread, the mesh verifies, and it is
    /// the serial loop's mesh (the same triangles, numbered otherwise).
    #[test]
    fn any_thread_count_gives_the_arrays_of_one(kind in 0u8..6, size in 20usize..400, seed in 0u64..1000,
                                                 rounds in 1usize..4, percent in 3usize..100, block_min in 1usize..40) {
        let mut input = mesh_of(kind, size, seed);
        let mut rng = Rng::new(seed);
        for _ in 0..rounds {
            let marks = random_marks(&mut rng, input.num_triangles(), percent);
            let (one, s1) = refined(&input, &marks, 1, block_min);
            one.verify().unwrap();
            for threads in [2, 3, 8] {
                let (m, s) = refined(&input, &marks, threads, block_min);
                prop_assert_eq!(&s, &s1, "{} threads", threads);
                prop_assert_eq!(hash::of(&m), hash::of(&one), "{} threads", threads);
            }
            let mut serial = input.clone();
            serial.mark(&marks).unwrap();
            serial.refine_serial_reference();
            prop_assert_eq!(serial.canonical_form(), one.canonical_form());
            input = one;
        }
    }

    /// Refining on threads, then coarsening everything, gives the input
    /// back exactly: the blocks' joined birth clocks keep every "younger
    /// than" coarsening asks.
    #[test]
    fn coarsening_undoes_threaded_refinement(kind in 0u8..6, size in 20usize..300, seed in 0u64..1000,
                                             rounds in 1usize..4, percent in 5usize..80) {
        let input = mesh_of(kind, size, seed);
        let mut m = input.clone();
        m.set_num_threads(2).unwrap();
        m.set_block_min_marks(1);
        m.set_threads_min_density(0.0);
        let mut rng = Rng::new(seed ^ 77);
        for _ in 0..rounds {
            let marks = random_marks(&mut rng, m.num_triangles(), percent);
            m.mark(&marks).unwrap();
            m.refine();
        }
        m.mark_coarsen_all();
        m.coarsen();
        m.verify().unwrap();
        prop_assert_eq!(hash::of(&m), hash::of(&input));
    }
}

/// The default threshold on a mesh large enough to reach it (refine-all and
/// a third of the triangles), against the serial loop.
#[test]
fn large_calls_in_blocks_give_the_serial_mesh() {
    let base = generate::jittered_grid(160, 3);
    let n = base.num_triangles();
    for marks in [(0..n as u32).collect::<Vec<_>>(), Rng::new(5).sample(n, n / 3)] {
        let (one, s1) = refined(&base, &marks, 1, 16384);
        assert!(marks.len() >= 16384);
        one.verify().unwrap();
        let mut serial = base.clone();
        serial.mark(&marks).unwrap();
        let s = serial.refine_serial_reference();
        assert_eq!(one.canonical_form(), serial.canonical_form());
        assert_eq!(s1.bisections, s.bisections);
        for threads in [2, 4] {
            let (m, s) = refined(&base, &marks, threads, 16384);
            assert_eq!(s, s1);
            assert_eq!(hash::of(&m), hash::of(&one), "{threads} threads");
        }
    }
}

/// Refines the marked `m` to the end in calls cut short by `budget`,
/// checking that every stop leaves a valid mesh within the budget's limits.
fn resume_until_done(m: &mut Mesh, mut budget: impl FnMut(&Mesh) -> (Budget<'static>, Stop)) -> usize {
    let mut calls = 0;
    loop {
        let (mut b, expected) = budget(m);
        let limit = b.max_triangles;
        let s = m.refine_within(&mut b);
        m.verify().unwrap();
        calls += 1;
        assert!(limit.map_or(true, |l| m.num_triangles() <= l));
        if s.is_complete() {
            return calls;
        }
        assert_eq!(s.stop, expected);
        assert!(m.num_marked() > 0, "a stop leaves the rest marked");
        assert!(calls < 1000, "no progress");
    }
}

/// A size limit that binds while blocks run: every call stops within it,
/// the arrays of each call are those of one thread, and resuming gives the
/// mesh of a single call.
#[test]
fn size_limits_in_blocks_are_exact_and_resumable() {
    let base = generate::jittered_grid(60, 1);
    let n = base.num_triangles();
    let marks = Rng::new(3).sample(n, n / 100);
    let mut whole = base.clone();
    whole.mark(&marks).unwrap();
    whole.refine();
    let mut runs = Vec::new();
    for threads in [1, 2, 3] {
        let mut m = base.clone();
        m.set_num_threads(threads as i64).unwrap();
        m.set_block_min_marks(1);
        m.set_threads_min_density(0.0);
        m.mark(&marks).unwrap();
        // Sparse marks make about 3.25 triangles each: room for 3.1, above
        // the estimate that lets the blocks run, and the finish meets the
        // limit.
        let calls = resume_until_done(&mut m, |m| {
            let room = m.num_marked() * 31 / 10;
            (Budget { max_triangles: Some(m.num_triangles() + room), ..Budget::default() }, Stop::SizeLimit)
        });
        assert!(calls > 1);
        assert_eq!(m.canonical_form(), whole.canonical_form());
        runs.push(hash::of(&m));
    }
    assert!(runs.windows(2).all(|w| w[0] == w[1]), "{runs:?}");
}

/// Cancel from the progress callback (on the calling thread) and time
/// limits (on every thread) stop a threaded call with a valid mesh; going on
/// gives the mesh of one call.
#[test]
fn cancel_and_time_limits_on_threads_resume_to_the_one_call_mesh() {
    let base = generate::jittered_grid(200, 2);
    let n = base.num_triangles();
    let mut whole = base.clone();
    whole.mark_all();
    whole.refine();
    let mut m = base.clone();
    m.set_num_threads(2).unwrap();
    m.set_threads_min_density(0.0);
    m.mark(&(0..n as u32).collect::<Vec<_>>()).unwrap();
    let mut asked = 0;
    let mut cancel = |p: &Progress| {
        asked += 1;
        assert!(p.targets == n && p.vertices >= base.num_vertices());
        false
    };
    let s = m.refine_within(&mut Budget { progress: Some(&mut cancel), progress_interval: 500, ..Budget::default() });
    assert_eq!(s.stop, Stop::Cancelled);
    assert_eq!(asked, 1);
    m.verify().unwrap();
    assert!(m.num_marked() > 0);
    let mut stops = 0;
    resume_until_done(&mut m, |_| {
        stops += 1;
        (Budget { time_limit: Some(Duration::from_micros(300)), ..Budget::default() }, Stop::TimeLimit)
    });
    assert_eq!(m.canonical_form(), whole.canonical_form());
}

/// A host with its own threads: several handles refined on 2 threads each,
/// at once, give the arrays of one thread.
#[test]
fn handles_on_host_threads_each_with_threads() {
    let base = generate::jittered_grid(90, 4);
    let marks: Vec<u32> = (0..base.num_triangles() as u32).collect();
    let (one, _) = refined(&base, &marks, 1, 16384);
    let expected = hash::of(&one);
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..4).map(|_| s.spawn(|| hash::of(&refined(&base, &marks, 2, 16384).0))).collect();
        for h in handles {
            assert_eq!(h.join().unwrap(), expected);
        }
    });
}
