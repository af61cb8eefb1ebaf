//! Lepp-Delaunay: PSLG validation, the constrained Delaunay triangulation of
//! a PSLG, quality refinement (Algorithms 3.4/3.5/5.1/5.2, centroid) and its
//! termination on hostile inputs, and conformance on the real PSLGs of
//! `../shared/data/pslg`.

mod common;

use lepp::formats::{read_node, read_poly};
use lepp::generate::{self, Rng};
use lepp::geometry::{angles, signed_area, EDGE_CORNERS};
use lepp::predicates::incircle;
use lepp::{Mesh, MeshError, Pslg, PslgError, QualityParams, Region, Stop, Strategy, NONE};
use proptest::prelude::*;
use std::collections::HashSet;
use std::path::PathBuf;
use std::time::Instant;

const STRATEGIES: [Strategy; 3] = [Strategy::Improved, Strategy::Original, Strategy::Centroid];

fn params(theta: f64, strategy: Strategy) -> QualityParams {
    QualityParams { min_angle_deg: Some(theta), strategy, ..QualityParams::default() }
}

/// Every unconstrained interior edge is locally Delaunay (exact incircle <= 0).
fn assert_locally_delaunay(m: &Mesh) {
    for t in 0..m.num_triangles() as u32 {
        for i in 0..3 {
            let u = m.neighbors(t)[i];
            if u == NONE || m.is_constrained(t, i) {
                continue;
            }
            let j = m.neighbors(u).iter().position(|&x| x == t).unwrap();
            let d = m.vertices()[m.triangle(u)[j] as usize];
            let p = m.points(t);
            let (a, b, c) = (p[i], p[(i + 1) % 3], p[(i + 2) % 3]);
            assert!(incircle(a, b, c, d) <= 0.0, "edge {i} of triangle {t} is not locally Delaunay");
        }
    }
}

fn constrained_edges(m: &Mesh) -> HashSet<(u32, u32)> {
    let mut out = HashSet::new();
    for t in 0..m.num_triangles() as u32 {
        let v = m.triangle(t);
        for (i, c) in EDGE_CORNERS.iter().enumerate() {
            if m.is_constrained(t, i) {
                let (a, b) = (v[c[0]], v[c[1]]);
                out.insert((a.min(b), a.max(b)));
            }
        }
    }
    out
}

/// Every input segment is the union of constrained edges: the mesh vertices
/// on it (up to rounding of midpoints), sorted along it, are joined by
/// constrained edges from one end to the other.
fn assert_segments_covered(m: &Mesh, pslg: &Pslg) {
    let cons = constrained_edges(m);
    let on_cons: HashSet<u32> = cons.iter().flat_map(|&(a, b)| [a, b]).collect();
    for (s, &[a, b]) in pslg.segments.iter().enumerate() {
        let (pa, pb) = (m.vertices()[a as usize], m.vertices()[b as usize]);
        let d = [pb[0] - pa[0], pb[1] - pa[1]];
        let len2 = d[0] * d[0] + d[1] * d[1];
        let inserted = |v: u32| v as usize >= pslg.points.len();
        let mut on: Vec<(f64, u32)> = on_cons
            .iter()
            .filter(|&&v| v == a || v == b || inserted(v))
            .filter_map(|&v| {
                let q = m.vertices()[v as usize];
                let w = [q[0] - pa[0], q[1] - pa[1]];
                let along = (w[0] * d[0] + w[1] * d[1]) / len2;
                let off = (w[0] * d[1] - w[1] * d[0]).abs() / len2;
                (off <= 1e-9 && (-1e-12..=1.0 + 1e-12).contains(&along)).then_some((along, v))
            })
            .collect();
        on.sort_by(|x, y| x.0.total_cmp(&y.0));
        // A segment inside a hole or the exterior has no edges in the mesh.
        let untouched = on.iter().all(|x| !inserted(x.1)) && !cons.contains(&(a.min(b), a.max(b)));
        if untouched && !m.triangles().any(|t| t.contains(&a) && t.contains(&b)) {
            continue;
        }
        assert_eq!(on.first().map(|x| x.1), Some(a), "segment {s} does not start at its endpoint: {on:?}");
        assert_eq!(on.last().map(|x| x.1), Some(b), "segment {s} does not end at its endpoint");
        for w in on.windows(2) {
            let (x, y) = (w[0].1, w[1].1);
            assert!(cons.contains(&(x.min(y), x.max(y))), "segment {s}: gap between vertices {x} and {y}");
        }
    }
}

fn smallest_angle_deg(m: &Mesh) -> f64 {
    (0..m.num_triangles() as u32)
        .map(|t| angles(&m.points(t)).into_iter().fold(f64::INFINITY, f64::min))
        .fold(f64::INFINITY, f64::min)
        .to_degrees()
}

fn check_refined(m: &Mesh, pslg: &Pslg) {
    m.verify().unwrap();
    assert_locally_delaunay(m);
    assert_segments_covered(m, pslg);
    for (i, p) in pslg.points.iter().enumerate() {
        assert_eq!(m.vertices()[i], *p, "vertex {i} is input point {i}");
    }
}

fn shapes() -> Vec<(&'static str, Pslg)> {
    vec![
        ("square with holes", generate::pslg_square_with_holes(3)),
        ("star 5 x 36", generate::pslg_star(5, 36.0)),
        ("star 7 x 45", generate::pslg_star(7, 45.0)),
        ("star 4 x 60", generate::pslg_star(4, 60.0)),
        ("comb", generate::pslg_comb(5, 2.0)),
        ("spiral", generate::pslg_spiral(3)),
        ("slit", generate::pslg_slit(0.01)),
        ("annulus 22", generate::pslg_annulus(22.0)),
        ("key", generate::pslg_key()),
        ("guitar", generate::pslg_guitar()),
    ]
}

// ---------------------------------------------------------------------------
// Validation and the initial CDT
// ---------------------------------------------------------------------------

fn square_pslg() -> Pslg {
    let mut p = Pslg::default();
    generate::push_loop(&mut p, &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], 1);
    p.segment_markers.clear(); // all 0: the fault tests add segments freely
    p
}

#[test]
fn each_pslg_fault_is_named() {
    let err = |p: &Pslg| Mesh::from_pslg(p).unwrap_err();
    let mut p = square_pslg();
    p.points[2][1] = f64::NAN;
    assert!(matches!(err(&p), PslgError::Mesh(MeshError::NonFiniteCoordinate { vertex: 2, axis: 1, .. })));
    let mut p = square_pslg();
    p.points[1][0] = 1e200;
    assert!(matches!(err(&p), PslgError::Mesh(MeshError::CoordinateOutOfRange { vertex: 1, axis: 0, .. })));
    let mut p = square_pslg();
    p.points.push([1.0, 0.0]);
    assert_eq!(err(&p), PslgError::DuplicatePoint { first: 1, second: 4 });
    let mut p = square_pslg();
    p.segments.push([3, 3]);
    assert_eq!(err(&p), PslgError::ZeroLengthSegment { segment: 4, point: 3 });
    let mut p = square_pslg();
    p.segments.push([0, 9]);
    assert!(matches!(err(&p), PslgError::SegmentIndexOutOfRange { segment: 4, end: 1, index: 9, num_points: 4 }));
    let mut p = square_pslg();
    p.segments.extend([[0, 2], [1, 3]]);
    assert_eq!(err(&p), PslgError::CrossingSegments { segments: [4, 5] });
    let mut p = square_pslg();
    p.points.push([2.0, 0.0]);
    p.segments.push([0, 4]);
    assert_eq!(err(&p), PslgError::OverlappingSegments { segments: [0, 4] });
    let mut p = square_pslg();
    p.points.push([0.0, 0.25]);
    assert_eq!(err(&p), PslgError::SegmentThroughPoint { segment: 3, point: 4 });
    let mut p = square_pslg();
    p.holes.push([f64::INFINITY, 0.0]);
    assert!(matches!(err(&p), PslgError::NonFiniteSeed { what: "hole", index: 0, .. }), "{}", err(&p));
    assert_eq!(err(&p).to_string(), "hole point 0: coordinate x is inf (not finite)");
    let mut p = square_pslg();
    p.holes.push([0.5, 1e300]);
    assert_eq!(err(&p).to_string(), "hole point 0: coordinate y = 1e300 exceeds the supported magnitude 1e150");
    let p = Pslg::from_points(vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]);
    assert_eq!(err(&p), PslgError::DegenerateInput { num_points: 3 });
    let mut p = Pslg::from_points(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    p.segments = vec![[0, 1], [1, 2]]; // an open chain encloses nothing
    assert_eq!(err(&p), PslgError::UnboundedDomain);
    let mut p = square_pslg();
    p.holes.push([0.5, 0.5]);
    assert_eq!(err(&p), PslgError::EmptyDomain);
    let mut p = square_pslg();
    p.holes.push([3.0, 0.5]);
    assert_eq!(err(&p), PslgError::SeedOutsideDomain { what: "hole", index: 0 });
    let mut p = generate::pslg_annulus(4.0);
    p.regions.push(Region { point: [0.1, 0.1], id: 3, max_area: 0.0 });
    assert_eq!(err(&p), PslgError::SeedOutsideDomain { what: "region", index: 0 });
    let mut p = square_pslg();
    p.holes.push([0.5, 0.0]);
    assert_eq!(err(&p), PslgError::SeedOnBoundary { what: "hole", index: 0 });
    // An L-shape: a seed in the notch on its convex-hull edge, where no
    // segment runs, is outside (found by ffi-tests/test_hostile.c); without
    // segments the hull is the boundary, and the same seed is on it.
    let l_shape = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
    let mut p = Pslg::from_points(l_shape.to_vec());
    p.segments = (0..6).map(|i| [i, (i + 1) % 6]).collect();
    p.holes.push([1.5, 1.5]);
    assert_eq!(err(&p), PslgError::SeedOutsideDomain { what: "hole", index: 0 });
    let mut p = Pslg::from_points(l_shape.to_vec());
    p.holes.push([1.5, 1.5]);
    assert_eq!(err(&p), PslgError::SeedOnBoundary { what: "hole", index: 0 });
    // Each error reads well.
    assert_eq!(PslgError::CrossingSegments { segments: [4, 5] }.to_string(), "segments 4 and 5 cross");
}

/// Triangle ignores a hole point outside the domain (real `.poly` files have
/// them: the guitar's fourth hole lies outside its body); so does
/// `from_pslg_with_report`, which names it, while `from_pslg` still refuses
/// it. The mesh is the one without that hole; every other seed fault is
/// still an error.
#[test]
fn exterior_holes_are_ignored_and_reported() {
    let with_report = |p: &Pslg| Mesh::from_pslg_with_report(p).map(|(m, r)| (m, r.exterior_holes));
    let same = |a: &Mesh, b: &Mesh| {
        assert_eq!(a.vertices(), b.vertices());
        assert!(a.num_triangles() == b.num_triangles());
        assert!((0..a.num_triangles() as u32).all(|t| a.triangle(t) == b.triangle(t)));
    };
    // A square with one real hole (index 1) between two outside it: right of
    // the square and far away, beyond the scaled range; then an L-shape's notch.
    let mut p = generate::pslg_square_with_holes(1);
    let plain = Mesh::from_pslg(&p).unwrap();
    let mut no_holes = p.clone();
    no_holes.holes.clear();
    let no_holes = Mesh::from_pslg(&no_holes).unwrap();
    p.holes.insert(0, [3.0, 0.5]);
    p.holes.push([1e150, -1e150]);
    assert_eq!(Mesh::from_pslg(&p).unwrap_err(), PslgError::SeedOutsideDomain { what: "hole", index: 0 });
    let (m, outside) = with_report(&p).unwrap();
    assert_eq!(outside, vec![0, 2]);
    same(&m, &plain);
    assert!(m.num_triangles() < no_holes.num_triangles());
    let l_shape = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
    let mut l = Pslg::from_points(l_shape.to_vec());
    l.segments = (0..6).map(|i| [i, (i + 1) % 6]).collect();
    let bare = Mesh::from_pslg(&l).unwrap();
    l.holes = vec![[1.25, 1.5], [1.5, 1.5], [-100.0, -100.0]]; // in the notch, on its hull edge, far out
    let (m, outside) = with_report(&l).unwrap();
    assert_eq!(outside, vec![0, 1, 2]);
    same(&m, &bare);
    // With the convex hull as the domain, only points outside the hull are outside.
    l.convex_hull = true;
    l.holes = vec![[3.0, 3.0]];
    assert_eq!(with_report(&l).unwrap().1, vec![0]);
    // Still errors: on the hull of a hull domain, on a segment, not finite, a region outside.
    l.holes = vec![[1.5, 1.5]];
    assert_eq!(with_report(&l).unwrap_err(), PslgError::SeedOnBoundary { what: "hole", index: 0 });
    let mut p = square_pslg();
    p.holes = vec![[5.0, 5.0], [0.5, 0.0]];
    assert_eq!(with_report(&p).unwrap_err(), PslgError::SeedOnBoundary { what: "hole", index: 1 });
    p.holes = vec![[5.0, 5.0], [f64::NAN, 0.5]];
    assert!(matches!(with_report(&p).unwrap_err(), PslgError::NonFiniteSeed { what: "hole", index: 1, .. }));
    p.holes = vec![[5.0, 5.0]];
    p.regions.push(Region { point: [3.0, 0.5], id: 3, max_area: 0.0 });
    assert_eq!(with_report(&p).unwrap_err(), PslgError::SeedOutsideDomain { what: "region", index: 0 });
    // Nothing outside: an empty report, the same mesh as from_pslg.
    let p = generate::pslg_square_with_holes(2);
    let (m, outside) = with_report(&p).unwrap();
    assert!(outside.is_empty());
    same(&m, &Mesh::from_pslg(&p).unwrap());
}

/// 400,000 segments of a fine polygon plus a crossing pair at the end: about
/// a second here, but 8e10 segment pairs for a quadratic check (hours: CI's
/// time limit fails it), and a minute for the O(n^1.5) grid this replaced.
/// No timing in the test itself: these machines are too noisy for that.
#[test]
fn validation_is_not_quadratic() {
    let n = 400_000;
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            [a.cos(), a.sin()]
        })
        .collect();
    let mut p = Pslg::default();
    generate::push_loop(&mut p, &pts, 1);
    p.segment_markers.clear();
    p.validate().unwrap();
    p.segments.push([0, (n / 2) as u32]);
    p.segments.push([(n / 4) as u32, (3 * n / 4) as u32]);
    assert_eq!(p.validate(), Err(PslgError::CrossingSegments { segments: [n, n + 1] }));
}

#[test]
fn cdt_has_the_domain_markers_and_regions() {
    let mut p = generate::pslg_square_with_holes(2);
    p.regions.push(Region { point: [0.05, 0.05], id: 9, max_area: 0.01 });
    let m = Mesh::from_pslg(&p).unwrap();
    m.verify().unwrap();
    assert!(m.is_constrained_delaunay());
    assert_segments_covered(&m, &p);
    let area: f64 = (0..m.num_triangles() as u32).map(|t| signed_area(&m.points(t))).sum();
    assert!((area - (1.0 - 4.0 * 0.2 * 0.2)).abs() < 1e-12, "holes removed: area {area}");
    assert!((0..m.num_triangles() as u32).all(|t| m.triangle_marker(t) == 9));
    assert_eq!(m.region_max_area(9), Some(0.01));
    for t in 0..m.num_triangles() as u32 {
        for i in 0..3 {
            if m.neighbors(t)[i] == NONE {
                assert!(m.is_constrained(t, i));
                assert_ne!(m.edge_markers(t)[i], 0, "boundary edges carry their segment's marker");
            }
        }
    }
}

#[test]
fn regions_split_by_a_segment() {
    let mut p = square_pslg();
    p.points.extend([[0.5, 0.0], [0.5, 1.0]]);
    // Split the bottom and top segments at the new points.
    p.segments = vec![[0, 4], [4, 1], [1, 2], [2, 5], [5, 3], [3, 0], [4, 5]];
    p.segment_markers = vec![1, 1, 1, 1, 1, 1, 7];
    p.regions = vec![
        Region { point: [0.25, 0.5], id: 1, max_area: 0.001 },
        Region { point: [0.75, 0.5], id: 2, max_area: 0.0 },
    ];
    let mut m = Mesh::from_pslg(&p).unwrap();
    let s = m.refine_quality(&params(25.0, Strategy::Improved), None, None).unwrap();
    assert!(s.is_complete(), "{s:?}");
    check_refined(&m, &p);
    for t in 0..m.num_triangles() as u32 {
        let c = m.points(t).iter().fold(0.0, |x, q| x + q[0]) / 3.0;
        assert_eq!(m.triangle_marker(t), if c < 0.5 { 1 } else { 2 });
        if c < 0.5 {
            assert!(signed_area(&m.points(t)) <= 0.001);
        }
    }
}

#[test]
fn cdt_of_points_is_their_delaunay_triangulation() {
    for seed in 1..6 {
        let mut rng = Rng::new(seed);
        let pts: Vec<[f64; 2]> = (0..500).map(|_| [rng.uniform(), rng.uniform()]).collect();
        let m = Mesh::from_pslg(&Pslg::from_points(pts.clone())).unwrap();
        m.verify().unwrap();
        assert_eq!(m.canonical_form(), generate::delaunay(&pts).canonical_form());
    }
}

// ---------------------------------------------------------------------------
// Quality refinement
// ---------------------------------------------------------------------------

#[test]
fn shapes_reach_the_angle_bound() {
    for (name, p) in shapes() {
        for theta in [20.0, 25.0, 30.0] {
            for strategy in STRATEGIES {
                let mut m = Mesh::from_pslg(&p).unwrap();
                let s = m.refine_quality(&params(theta, strategy), None, None).unwrap();
                check_refined(&m, &p);
                assert!(s.is_complete(), "{name} at {theta} with {strategy:?}: {s:?}");
                let lo = smallest_angle_deg(&m);
                assert!(lo >= theta - 1e-7, "{name} at {theta} with {strategy:?}: min angle {lo}");
                assert!((s.min_angle_deg - lo).abs() < 1e-9);
            }
        }
    }
}

/// Ruppert's grading test (§5.7.4) as the peer benchmark runs it: the whole
/// mesh's vertex counts (8 input points included) stay at or below those
/// measured with the constrained targets processed worst-first (Alg. 5.2;
/// before it: 75 and 59 for the midpoint strategies). Triangle: 24 and 32,
/// CGAL: 48 and 36. The two squares' corners are cocircular in fours, so the
/// counts follow the choice among their Delaunay triangulations: measured
/// with the canonical one (before it, spade's: 63/63/62 and 43/55/46).
#[test]
fn grading_annulus_vertex_counts() {
    for (d, theta, most) in [(148.0, 20.0, [62, 62, 56]), (22.0, 30.0, [45, 58, 49])] {
        let p = generate::pslg_annulus(d);
        for (strategy, most) in STRATEGIES.into_iter().zip(most) {
            let mut m = Mesh::from_pslg(&p).unwrap();
            let s = m.refine_quality(&params(theta, strategy), None, None).unwrap();
            check_refined(&m, &p);
            assert!(s.is_complete() && s.min_angle_deg >= theta, "d = {d} with {strategy:?}: {s:?}");
            assert!(m.num_vertices() <= most, "d = {d} with {strategy:?}: {} vertices > {most}", m.num_vertices());
        }
    }
}

/// Figs. 5.40/5.41: Algorithm 5.1 above 30° terminates and completes on the
/// key and the guitar at 32°-34° (the non-cycle rule of §3.3.5 applied to
/// every cycle-prone terminal pair).
#[test]
fn improved_above_30_degrees_terminates_on_key_and_guitar() {
    for (name, p) in [("key", generate::pslg_key()), ("guitar", generate::pslg_guitar())] {
        for theta in [32.0, 33.0, 34.0] {
            let start = Instant::now();
            let mut m = Mesh::from_pslg(&p).unwrap();
            let s = m.refine_quality(&params(theta, Strategy::Improved), None, None).unwrap();
            let took = start.elapsed().as_secs_f64();
            check_refined(&m, &p);
            eprintln!(
                "{name} θ={theta}: {} vertices, min angle {:.3}, bad left {}, complete {}, {took:.3} s",
                m.num_vertices(),
                s.min_angle_deg,
                s.bad_left,
                s.is_complete()
            );
            assert!((s.stop != Stop::SizeLimit), "{name} at {theta}: {s:?}");
            assert_eq!(s.is_complete(), s.bad_left == 0);
            assert!(s.is_complete() && s.min_angle_deg >= theta, "{name} at {theta}: {s:?}");
        }
    }
}

#[test]
fn area_bounds_are_met() {
    let p = generate::pslg_square_with_holes(2);
    let mut m = Mesh::from_pslg(&p).unwrap();
    let s = m
        .refine_quality(
            &QualityParams { min_angle_deg: Some(28.0), max_area: Some(1e-4), ..QualityParams::default() },
            None,
            None,
        )
        .unwrap();
    assert!(s.is_complete(), "{s:?}");
    check_refined(&m, &p);
    assert!((0..m.num_triangles() as u32).all(|t| signed_area(&m.points(t)) <= 1e-4));
    assert!(m.num_triangles() > 5000);
}

#[test]
fn hostile_small_input_angles_terminate() {
    // (name, PSLG, θ, strategy, has an input angle below θ)
    let cases: Vec<(&str, Pslg, f64, Strategy, bool)> = vec![
        ("wedge 1", generate::pslg_wedge(1.0), 20.0, Strategy::Improved, true),
        ("wedge 0.01", generate::pslg_wedge(0.01), 30.0, Strategy::Improved, true),
        ("wedge 0.01 centroid", generate::pslg_wedge(0.01), 30.0, Strategy::Centroid, true),
        ("wedge 0.01 original", generate::pslg_wedge(0.01), 34.0, Strategy::Original, true),
        ("fan 6 x 1", generate::pslg_fan(6, 1.0), 25.0, Strategy::Original, true),
        ("fan 3 x 0.01", generate::pslg_fan(3, 0.01), 20.0, Strategy::Improved, true),
        ("star with 33 tips at 34, original", generate::pslg_star(6, 33.0), 34.0, Strategy::Original, true),
        ("guitar at 34, original", generate::pslg_guitar(), 34.0, Strategy::Original, false),
        ("key at 34, original", generate::pslg_key(), 34.0, Strategy::Original, false),
        ("slit at 34, original", generate::pslg_slit(0.01), 34.0, Strategy::Original, false),
    ];
    for (name, p, theta, strategy, small_corner) in cases {
        let start = Instant::now();
        let mut m = Mesh::from_pslg(&p).unwrap();
        let s = m.refine_quality(&params(theta, strategy), None, None).unwrap();
        let took = start.elapsed().as_secs_f64();
        check_refined(&m, &p);
        eprintln!("{name}: {} vertices, {took:.3} s, {s:?}", m.num_vertices());
        assert!((s.stop != Stop::SizeLimit), "{name}: stopped by the input-corner rule and the floor, not the budget");
        assert_eq!(s.is_complete(), s.bad_left == 0);
        if small_corner {
            assert!(!s.is_complete() && s.bad_at_input_corners > 0, "{name}: {s:?}");
            assert!(s.small_input_angles > 0 && s.min_input_angle_deg < theta);
        }
    }
}

#[test]
fn budget_stops_the_run_with_a_valid_mesh() {
    let p = generate::pslg_annulus(100.0);
    let mut m = Mesh::from_pslg(&p).unwrap();
    let s = m.refine_quality(
        &QualityParams { min_angle_deg: Some(30.0), max_new_vertices: Some(5), ..QualityParams::default() },
        None,
        None,
    );
    let s = s.unwrap();
    assert!((s.stop == Stop::SizeLimit) && !s.is_complete() && s.bad_left > 0, "{s:?}");
    assert_eq!(s.new_vertices(), 5);
    check_refined(&m, &p);
}

#[test]
fn bad_parameters_are_rejected() {
    let mut m = Mesh::from_pslg(&square_pslg()).unwrap();
    for bad in [
        QualityParams { min_angle_deg: Some(61.0), ..QualityParams::default() },
        QualityParams { min_angle_deg: Some(f64::NAN), ..QualityParams::default() },
        QualityParams { max_area: Some(f64::NAN), ..QualityParams::default() },
        QualityParams { min_edge_fraction: Some(-1.0), ..QualityParams::default() },
    ] {
        assert!(matches!(m.refine_quality(&bad, None, None), Err(MeshError::BadParameter { .. })));
    }
}

#[test]
fn refined_mesh_takes_lepp_bisection() {
    let p = generate::pslg_key();
    let mut m = Mesh::from_pslg(&p).unwrap();
    m.refine_quality(&params(30.0, Strategy::Improved), None, None).unwrap();
    assert_eq!(m.previous_num_triangles(), m.num_triangles(), "parents were reset");
    assert_eq!(m.vertex_parents(m.num_vertices() as u32 - 1), [m.num_vertices() as u32 - 1; 2]);
    let before = m.num_triangles();
    m.mark_near([2.0, -0.4], 0.3).unwrap();
    let s = m.refine();
    assert!(s.is_complete() && m.num_triangles() > before);
    m.verify().unwrap();
    assert_segments_covered(&m, &p);
    // Quality refinement again on top of the bisected mesh.
    let s = m.refine_quality(&params(28.0, Strategy::Improved), None, None).unwrap();
    assert!(s.is_complete(), "{s:?}");
    check_refined(&m, &p);
}

#[test]
fn meshes_from_triangles_are_refined_too() {
    // Not Delaunay, sliver-full, with a marked interior line and two regions.
    let mut m = generate::sliver_strip(20, 0.05);
    let markers: Vec<i32> = (0..m.num_triangles() as u32).map(|t| i32::from(m.points(t)[0][0] >= 10.0)).collect();
    m.set_triangle_markers(&markers).unwrap();
    let region_area = |m: &Mesh| {
        (0..m.num_triangles() as u32)
            .filter(|&t| m.triangle_marker(t) == 1)
            .map(|t| signed_area(&m.points(t)))
            .sum::<f64>()
    };
    let before = region_area(&m);
    let s = m.refine_quality(&params(28.0, Strategy::Improved), None, None).unwrap();
    m.verify().unwrap();
    assert_locally_delaunay(&m);
    assert!((region_area(&m) - before).abs() < 1e-9 * before, "region 1 keeps its area");
    // The strip's ends are 5.7° boundary corners: those stay, nothing else.
    assert!(s.newly_constrained_edges > 0 && s.bad_left == s.bad_at_input_corners, "{s:?}");
    let mut d = generate::random_delaunay(300, 2);
    let s = d.refine_quality(&params(30.0, Strategy::Centroid), None, None).unwrap();
    d.verify().unwrap();
    assert_locally_delaunay(&d);
    assert!(s.is_complete(), "{s:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random points inside a square with random interior segments (a
    /// non-crossing subset): the refined mesh keeps every invariant.
    #[test]
    fn random_pslgs_refine_validly(seed in 0u64..10_000, theta in 10.0f64..30.0, k in 0usize..3) {
        let mut rng = Rng::new(seed);
        let mut p = square_pslg();
        for _ in 0..30 {
            p.points.push([0.05 + 0.9 * rng.uniform(), 0.05 + 0.9 * rng.uniform()]);
        }
        for _ in 0..10 {
            let (a, b) = (4 + rng.below(30) as u32, 4 + rng.below(30) as u32);
            if a == b {
                continue;
            }
            p.segments.push([a, b]);
            p.segment_markers.push(5);
            if p.validate().is_err() {
                p.segments.pop();
                p.segment_markers.pop();
            }
        }
        let mut m = Mesh::from_pslg(&p).unwrap();
        let s = m.refine_quality(&params(theta, STRATEGIES[k]), None, None).unwrap();
        check_refined(&m, &p);
        prop_assert_eq!(s.is_complete(), s.bad_left == 0);
        if s.is_complete() {
            prop_assert!(smallest_angle_deg(&m) >= theta - 1e-7);
        }
    }
}

// ---------------------------------------------------------------------------
// The real PSLGs of ../shared/data/pslg
// ---------------------------------------------------------------------------

fn pslg_dir() -> Option<PathBuf> {
    common::shared_data("pslg", "Lepp-Delaunay conformance on real PSLGs not done")
}

/// The PSLGs, read from `.poly` (or `.node` point sets). Files whose outer
/// boundary is not closed by segments (`box`, `guitar` with its exterior
/// hole) are meshed over the convex hull, as Triangle's `-c` would.
fn real_pslgs(dir: &std::path::Path) -> Vec<(String, Pslg)> {
    let mut out = Vec::new();
    let mut names: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    for path in names {
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut pslg = match path.extension().and_then(|e| e.to_str()) {
            Some("poly") => read_poly(&stem, &text, None).unwrap_or_else(|e| panic!("{e}")).pslg,
            Some("node") => Pslg::from_points(read_node(&stem, &text).unwrap().vertices),
            _ => continue,
        };
        pslg.convex_hull = matches!(stem.as_str(), "box" | "guitar");
        out.push((stem, pslg));
    }
    out
}

#[test]
fn real_pslgs_conform() {
    let Some(dir) = pslg_dir() else { return };
    let files = real_pslgs(&dir);
    assert!(files.len() >= 10, "expected the shared PSLGs, found {}", files.len());
    eprintln!(
        "{:<28} {:>5} {:>8} {:>9} {:>9} {:>8} {:>8}",
        "file", "θ", "vertices", "min angle", "bad left", "complete", "time"
    );
    for (stem, pslg) in &files {
        let cdt = Mesh::from_pslg(pslg).unwrap_or_else(|e| panic!("{stem}: {e}"));
        cdt.verify().unwrap();
        assert!(cdt.is_constrained_delaunay(), "{stem}");
        for theta in [20.0, 25.0, 30.0] {
            let mut m = cdt.clone();
            let start = Instant::now();
            let s = m.refine_quality(&params(theta, Strategy::Improved), None, None).unwrap();
            let took = start.elapsed();
            check_refined(&m, pslg);
            eprintln!(
                "{stem:<28} {theta:>5} {:>8} {:>9.3} {:>9} {:>8} {:>7.3}s",
                m.num_vertices(),
                s.min_angle_deg,
                s.bad_left,
                s.is_complete(),
                took.as_secs_f64()
            );
            assert_eq!(s.is_complete(), s.bad_left == 0);
            assert!((s.stop != Stop::SizeLimit), "{stem} at {theta}: {s:?}");
            if s.min_input_angle_deg >= 35.0 {
                assert!(s.is_complete(), "{stem} at {theta} has no small input angle: {s:?}");
            } else {
                // Only triangles tied to small input angles may stay bad.
                assert_eq!(s.bad_left, s.bad_at_input_corners, "{stem} at {theta}: {s:?}");
            }
        }
    }
}

/// A size function of the caller's (edges shorter near a corner) through the
/// criterion callback: every triangle ends within it, the angle bound still
/// holds, the mesh is graded, and the callback sees the region markers.
#[test]
fn caller_criterion_drives_a_graded_mesh() {
    let pslg = generate::pslg_square_with_holes(1);
    let mut m = Mesh::from_pslg(&pslg).unwrap();
    let h = |p: [f64; 2]| 0.01 + 0.2 * (p[0] * p[0] + p[1] * p[1]).sqrt();
    let longest = |t: &[[f64; 2]; 3]| {
        let d = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        d(t[0], t[1]).max(d(t[1], t[2])).max(d(t[2], t[0]))
    };
    let centroid = |t: &[[f64; 2]; 3]| [(t[0][0] + t[1][0] + t[2][0]) / 3.0, (t[0][1] + t[1][1] + t[2][1]) / 3.0];
    let regions = std::cell::RefCell::new(HashSet::new());
    let too_big = |t: &[[f64; 2]; 3], region: i32| {
        regions.borrow_mut().insert(region);
        longest(t) > h(centroid(t))
    };
    // The edge floor is relative to the input's features, not to the size
    // function, which asks for edges 25x shorter than the input's: off (25°
    // is below the provable bound of 25.66°, so the run terminates anyway).
    let p = QualityParams { min_edge_fraction: Some(0.0), ..params(25.0, Strategy::Improved) };
    let s = m.refine_quality(&p, Some(&mut lepp::Budget::default()), Some(&too_big)).unwrap();
    assert!(s.is_complete() && s.bad_left == 0, "{s:?}");
    m.verify().unwrap();
    check_refined(&m, &pslg);
    assert!(smallest_angle_deg(&m) >= 25.0 - 1e-9);
    for t in 0..m.num_triangles() as u32 {
        let q = m.points(t);
        assert!(longest(&q) <= h(centroid(&q)), "triangle {t} is larger than the size function");
    }
    // Graded: small triangles near the origin, large ones far from it.
    let (mut near, mut far) = (f64::MAX, 0.0f64);
    for t in 0..m.num_triangles() as u32 {
        let q = m.points(t);
        let c = centroid(&q);
        if c[0] + c[1] < 0.2 {
            near = near.min(longest(&q));
        } else if c[0] + c[1] > 1.5 {
            far = far.max(longest(&q));
        }
    }
    assert!(far > 5.0 * near, "not graded: {near} near the corner, {far} far from it");
    let markers: HashSet<i32> = (0..m.num_triangles() as u32).map(|t| m.triangle_marker(t)).collect();
    assert_eq!(*regions.borrow(), markers);
    // A criterion that never says "enough" ends on the vertex budget.
    let mut m = Mesh::from_pslg(&pslg).unwrap();
    let p = QualityParams { max_new_vertices: Some(500), ..params(20.0, Strategy::Improved) };
    let s = m.refine_quality(&p, Some(&mut lepp::Budget::default()), Some(&|_: &[[f64; 2]; 3], _: i32| true)).unwrap();
    assert!((s.stop == Stop::SizeLimit) && s.new_vertices() == 500);
    m.verify().unwrap();
}
