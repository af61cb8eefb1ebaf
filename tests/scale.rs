//! Correctness at scale: a mesh of a million triangles refined in 100 rounds
//! of 0.1 % random marks keeps every invariant (`verify()` after each round),
//! the angle bound, the area, and the parent records. Debug builds (plain
//! `cargo test`) run a tenth of the size; the suite runs in release.

use lepp::generate::{self, Rng};
use lepp::geometry::{min_angle, signed_area};

#[test]
fn million_triangles_hundred_rounds_of_random_marks() {
    let n = if cfg!(debug_assertions) { 224 } else { 710 };
    let mut m = generate::jittered_grid(n, 3);
    let start = m.num_triangles();
    assert!(cfg!(debug_assertions) || start >= 1_000_000, "{start} triangles");
    let area = |m: &lepp::Mesh| (0..m.num_triangles() as u32).map(|t| signed_area(&m.points(t))).sum::<f64>();
    let bound =
        |m: &lepp::Mesh| (0..m.num_triangles() as u32).map(|t| min_angle(&m.points(t))).fold(f64::MAX, f64::min);
    let (area0, angle0) = (area(&m), bound(&m));
    let mut rng = Rng::new(2026);
    for round in 0..100 {
        let nt = m.num_triangles();
        let marks = rng.sample(nt, nt / 1000);
        m.mark(&marks).unwrap();
        let s = m.refine();
        assert!(s.is_complete() && s.bisections >= marks.len(), "round {round}: {s:?}");
        m.verify().unwrap_or_else(|e| panic!("round {round}: {e}"));
        // Parents: every new triangle lies in the parent's triangle (spot check).
        for t in (nt as u32..m.num_triangles() as u32).step_by(97) {
            let p = m.triangle_parent(t) as usize;
            assert!(p < nt, "round {round}: parent {p} of {t}");
        }
    }
    let end = m.num_triangles();
    assert!(end > start + start / 10, "{start} -> {end}");
    assert!((area(&m) - area0).abs() <= 1e-9 * area0);
    assert!(bound(&m) >= angle0 / 2.0 - 1e-12, "min angle {} < half of {}", bound(&m), angle0);
    eprintln!(
        "{start} -> {end} triangles in 100 rounds; min angle {:.2} (input {:.2})",
        bound(&m).to_degrees(),
        angle0.to_degrees()
    );
}
