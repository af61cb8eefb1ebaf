//! Budgets: size and time limits and the progress/cancel callback stop
//! Lepp-Bisection and Lepp-Delaunay between two insertions, with a valid mesh,
//! the right `stop` reason, and memory bounded by the budget.

use lepp::generate::{self, Rng};
use lepp::{Budget, Mesh, Progress, QualityParams, Stop};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::Duration;

/// Counts this thread's live heap bytes and their peak (tests run on
/// several threads at once; each measures only its own allocations).
struct Counting;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn account(delta: isize) {
    // `try_with`: the allocator also runs while thread-locals are torn down.
    let _ = LIVE.try_with(|live| {
        let now = live.get() + delta;
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        account(layout.size() as isize);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        account(-(layout.size() as isize));
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        account(new_size as isize - layout.size() as isize);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Peak extra heap bytes (over the live bytes at the start) while `f` runs.
fn peak_extra<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let start = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(start));
    let r = f();
    (r, (PEAK.with(Cell::get) - start) as usize)
}

fn marked_grid(n: usize) -> Mesh {
    let mut m = generate::jittered_grid(n, 7);
    m.mark_all();
    m
}

#[test]
fn triangle_limit_stops_bisection_with_a_conforming_mesh() {
    let mut m = marked_grid(60);
    let n0 = m.num_triangles();
    let limit = n0 + 1000;
    let s = m.refine_within(&mut Budget { max_triangles: Some(limit), ..Budget::default() });
    assert_eq!(s.stop, Stop::SizeLimit);
    assert!(!s.is_complete());
    m.verify().unwrap();
    assert!(m.num_triangles() <= limit, "{} triangles past the limit {limit}", m.num_triangles());
    assert!(m.num_triangles() >= limit - 1, "stopped at {} well before the limit {limit}", m.num_triangles());
    assert!(m.num_marked() > 0 && m.num_marked() < n0);
    assert_eq!(s.bisections, m.num_triangles() - n0);
}

#[test]
fn vertex_limit_stops_bisection() {
    let mut m = marked_grid(40);
    let limit = m.num_vertices() + 321;
    let s = m.refine_within(&mut Budget { max_vertices: Some(limit), ..Budget::default() });
    assert_eq!(s.stop, Stop::SizeLimit);
    m.verify().unwrap();
    assert_eq!(m.num_vertices(), limit);
}

/// Stopping on a budget and going on later gives the mesh a single call
/// gives: every terminal bisection done before the stop is one the full
/// refinement needs.
#[test]
fn resuming_after_a_budget_stop_gives_the_same_mesh() {
    let mut whole = marked_grid(50);
    whole.refine();
    let mut parts = marked_grid(50);
    let mut calls = 0;
    loop {
        let limit = parts.num_triangles() + 777;
        let s = parts.refine_within(&mut Budget { max_triangles: Some(limit), ..Budget::default() });
        parts.verify().unwrap();
        calls += 1;
        if s.is_complete() {
            assert_eq!(s.stop, Stop::Finished);
            break;
        }
        assert!(calls < 1000, "no progress");
    }
    assert!(calls > 3);
    assert_eq!(parts.num_marked(), 0);
    assert_eq!(parts.canonical_form(), whole.canonical_form());
}

#[test]
fn cancel_from_the_progress_callback_is_exact() {
    let mut m = marked_grid(60);
    let n0 = m.num_vertices();
    let mut seen: Vec<Progress> = Vec::new();
    let mut cb = |p: &Progress| {
        seen.push(*p);
        seen.len() < 3
    };
    let s = m.refine_within(&mut Budget { progress: Some(&mut cb), progress_interval: 100, ..Budget::default() });
    assert_eq!(s.stop, Stop::Cancelled);
    m.verify().unwrap();
    // Asked before insertions 100, 200 and 300; the third answer stops it.
    // On threads (scripts/test.sh runs this file on 2 too) the callback
    // counts the calling thread's insertions, and the other threads stop at
    // their next look at the flag, after as many as they made meanwhile.
    assert_eq!(seen.len(), 3);
    assert_eq!(seen[0].vertices, n0 + 99);
    if m.num_threads() == 1 {
        assert_eq!(m.num_vertices() - n0, 299);
    } else {
        assert!(m.num_vertices() - n0 >= 299, "{} vertices made", m.num_vertices() - n0);
    }
    assert!(seen.windows(2).all(|w| w[0].processed <= w[1].processed && w[0].elapsed <= w[1].elapsed));
    assert!(seen.iter().all(|p| p.targets == s.targets));
}

#[test]
fn zero_time_limit_changes_nothing() {
    let mut m = marked_grid(30);
    let before = m.clone();
    let s =
        m.refine_within(&mut Budget { time_limit: Some(Duration::ZERO), progress_interval: 1, ..Budget::default() });
    assert_eq!(s.stop, Stop::TimeLimit);
    assert_eq!(s.bisections, 0);
    assert_eq!(m.canonical_form(), before.canonical_form());
    assert_eq!(m.num_marked(), before.num_marked());
}

#[test]
fn time_limit_stops_a_long_refinement() {
    // About 300,000 bisections: tens of milliseconds on any machine.
    let mut m = marked_grid(300);
    let s = m.refine_within(&mut Budget { time_limit: Some(Duration::from_millis(1)), ..Budget::default() });
    assert_eq!(s.stop, Stop::TimeLimit);
    m.verify().unwrap();
    assert!(m.num_marked() > 0);
}

/// The arrays never grow past what the budget allows: a call that would need
/// megabytes stops within the budget's kilobytes.
#[test]
fn bisection_memory_is_bounded_by_the_budget() {
    let mut free = marked_grid(120);
    let (_, unbounded) = peak_extra(|| free.refine());
    let mut m = marked_grid(120);
    let marked = m.num_marked();
    let allowed = 2000;
    let limit_t = m.num_triangles() + allowed;
    let (s, bounded) =
        peak_extra(|| m.refine_within(&mut Budget { max_triangles: Some(limit_t), ..Budget::default() }));
    assert_eq!(s.stop, Stop::SizeLimit);
    // Per new triangle: its record (44 bytes) and parent (4); per new vertex
    // (at most one per new triangle): coordinates (16) and parents (8); the
    // marks left pending (4 per triangle of the input) and ordering them cell
    // by cell (about 9 per mark, freed before the arrays grow) are the costs
    // proportional to the input.
    let per_triangle = 44 + 4 + 16 + 8;
    let budget_bytes = allowed * per_triangle + 9 * marked + 4 * free.num_triangles();
    eprintln!("peak extra heap: {bounded} B within the budget ({budget_bytes} B allowed), {unbounded} B without");
    assert!(bounded <= budget_bytes, "peak {bounded} bytes over a budget of {budget_bytes}");
    assert!(unbounded > 5 * bounded, "the unbounded run ({unbounded} bytes, bounded {bounded}) should need far more");
}

fn quality_input() -> Mesh {
    Mesh::from_pslg(&generate::pslg_square_with_holes(3)).unwrap()
}

fn fine() -> QualityParams {
    QualityParams { min_angle_deg: Some(30.0), max_area: Some(1e-5), ..QualityParams::default() }
}

#[test]
fn limits_stop_lepp_delaunay_with_a_valid_mesh() {
    for (budget, want) in [
        (Budget { max_vertices: Some(800), ..Budget::default() }, Stop::SizeLimit),
        (Budget { max_triangles: Some(900), ..Budget::default() }, Stop::SizeLimit),
        (Budget { time_limit: Some(Duration::ZERO), ..Budget::default() }, Stop::TimeLimit),
    ] {
        let mut budget = budget;
        let mut m = quality_input();
        let s = m.refine_quality(&fine(), Some(&mut budget), None).unwrap();
        assert_eq!(s.stop, want);
        assert!(!s.is_complete() && s.bad_left > 0);
        assert_eq!((s.stop == Stop::SizeLimit), want == Stop::SizeLimit);
        m.verify().unwrap();
        assert!(m.num_vertices() <= budget.max_vertices.unwrap_or(usize::MAX));
        assert!(m.num_triangles() <= budget.max_triangles.unwrap_or(usize::MAX));
    }
}

#[test]
fn cancel_stops_lepp_delaunay_exactly() {
    let mut m = quality_input();
    let n0 = m.num_vertices();
    let (mut calls, mut last) = (0, n0);
    let mut cb = |p: &Progress| {
        calls += 1;
        assert!(p.vertices > last && p.targets > 0);
        last = p.vertices;
        calls < 5
    };
    let s = m
        .refine_quality(
            &fine(),
            Some(&mut Budget { progress: Some(&mut cb), progress_interval: 50, ..Budget::default() }),
            None,
        )
        .unwrap();
    assert_eq!(s.stop, Stop::Cancelled);
    assert_eq!(calls, 5);
    assert_eq!(m.num_vertices() - n0, 249);
    assert_eq!(s.new_vertices(), 249);
    m.verify().unwrap();
}

#[test]
fn an_unlimited_budget_changes_nothing() {
    let mut a = quality_input();
    let mut b = quality_input();
    let sa = a.refine_quality(&fine(), None, None).unwrap();
    let mut yes = |_: &Progress| true;
    let sb =
        b.refine_quality(&fine(), Some(&mut Budget { progress: Some(&mut yes), ..Budget::default() }), None).unwrap();
    assert_eq!(sa, sb);
    assert_eq!(sa.stop, Stop::Finished);
    assert_eq!(a.canonical_form(), b.canonical_form());
}

#[test]
fn lepp_delaunay_memory_is_bounded_by_the_budget() {
    let params = QualityParams { min_angle_deg: Some(30.0), max_area: Some(1e-6), ..QualityParams::default() };
    let mut free = quality_input();
    let (_, unbounded) = peak_extra(|| free.refine_quality(&params, None, None).unwrap());
    let mut m = quality_input();
    let (n0, t0) = (m.num_vertices(), m.num_triangles());
    let allowed = 1000;
    let budget = &mut Budget { max_vertices: Some(n0 + allowed), ..Budget::default() };
    let (s, bounded) = peak_extra(|| m.refine_quality(&params, Some(budget), None).unwrap());
    assert_eq!(s.stop, Stop::SizeLimit);
    // Per inserted vertex: its coordinates and parents, two new triangles
    // and their parents, a few queue entries and the flip stack; plus
    // per-input bookkeeping (corner angles, the initial queue).
    let budget_bytes = allowed * 1024 + (n0 + t0) * 64;
    eprintln!("peak extra heap: {bounded} B within the budget ({budget_bytes} B allowed), {unbounded} B without");
    assert!(bounded <= budget_bytes, "peak {bounded} bytes over a budget of {budget_bytes}");
    assert!(unbounded > 5 * bounded, "the unbounded run ({unbounded} bytes, bounded {bounded}) should need far more");
}

/// Random budgets on random meshes: whatever stops the run, the mesh verifies
/// and the limits hold.
#[test]
fn random_budgets_always_leave_a_valid_mesh() {
    let mut rng = Rng::new(99);
    for case in 0..40 {
        let mut m = generate::random_delaunay(200 + rng.below(800), case);
        let k = 1 + rng.below(m.num_triangles());
        let marks = rng.sample(m.num_triangles(), k);
        m.mark(&marks).unwrap();
        let limit = m.num_triangles() + rng.below(3000);
        let s = m.refine_within(&mut Budget { max_triangles: Some(limit), ..Budget::default() });
        m.verify().unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert!(m.num_triangles() <= limit);
        assert_eq!(s.is_complete(), m.num_marked() == 0, "case {case}");
        assert_eq!(s.is_complete(), s.stop == Stop::Finished);
    }
}
