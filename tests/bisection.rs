//! Property tests of Lepp-Bisection on random and adversarial meshes:
//! conformity, orientation, the angle bound, order independence, parents,
//! markers, area.

mod families;

use families::family as mesh_of;
use lepp::generate::{self, Rng};
use lepp::geometry::{min_angle, signed_area, EDGE_CORNERS};
use lepp::predicates::orient2d;
use lepp::{Mesh, NONE};
use proptest::prelude::*;

fn smallest_angle(m: &Mesh) -> f64 {
    (0..m.num_triangles() as u32).map(|t| min_angle(&m.points(t))).fold(f64::INFINITY, f64::min)
}

fn total_area(m: &Mesh) -> f64 {
    (0..m.num_triangles() as u32).map(|t| signed_area(&m.points(t))).sum()
}

/// Refines `targets` and checks everything that must hold afterwards.
fn refine_and_check(m: &mut Mesh, targets: &[u32]) {
    let before = m.clone();
    let alpha0 = smallest_angle(m);
    let area0 = total_area(m);
    m.mark(targets).unwrap();
    let stats = m.refine();
    assert!(stats.is_complete());
    m.verify().unwrap();
    assert_eq!(stats.bisections, m.num_triangles() - before.num_triangles());
    // Lemma 3.1: angles never drop below half the input's smallest.
    assert!(smallest_angle(m) >= 0.5 * alpha0 * (1.0 - 1e-12), "angle bound violated");
    let rel = (total_area(m) - area0).abs() / area0.abs();
    assert!(rel < 1e-12, "area changed by {rel:e}");
    check_targets_gone(&before, m, targets);
    check_parents(&before, m);
}

fn check_targets_gone(before: &Mesh, after: &Mesh, targets: &[u32]) {
    let now: std::collections::HashSet<[[u64; 2]; 3]> = canonical_set(after);
    for &t in targets {
        let single = canonical_triangle(before.points(t));
        assert!(!now.contains(&single), "target {t} is still in the mesh");
    }
}

fn canonical_triangle(p: [[f64; 2]; 3]) -> [[u64; 2]; 3] {
    let mut k = p.map(|q| [q[0].to_bits(), q[1].to_bits()]);
    k.sort_unstable();
    k
}

fn canonical_set(m: &Mesh) -> std::collections::HashSet<[[u64; 2]; 3]> {
    (0..m.num_triangles() as u32).map(|t| canonical_triangle(m.points(t))).collect()
}

/// Each child lies inside its parent, children's areas add up to the
/// parent's, and vertex parents interpolate a linear field exactly.
fn check_parents(before: &Mesh, after: &Mesh) {
    let mut child_area = vec![0.0; before.num_triangles()];
    let mut children = vec![0usize; before.num_triangles()];
    for t in 0..after.num_triangles() as u32 {
        let p = after.triangle_parent(t);
        assert!((p as usize) < before.num_triangles());
        let outer = before.points(p);
        // A rounded midpoint may sit an ulp (of its coordinates) off its edge:
        // allow that, no more. orient2d scales with |edge| * distance.
        let len = (0..3).map(|i| lepp::geometry::edge_keys(&outer)[i].len2()).fold(0.0, f64::max).sqrt();
        let mag = outer.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
        for q in after.points(t) {
            for e in EDGE_CORNERS {
                let o = orient2d(outer[e[0]], outer[e[1]], q);
                assert!(o >= -4.0 * f64::EPSILON * len * mag, "child {t} leaves parent {p} ({o:e})");
            }
        }
        child_area[p as usize] += signed_area(&after.points(t));
        children[p as usize] += 1;
    }
    for (p, a) in child_area.iter().enumerate() {
        let outer = before.points(p as u32);
        let want = signed_area(&outer);
        // Each floating-point area is off by a few ulps of |edge| * |coordinate|.
        let len = (0..3).map(|i| lepp::geometry::edge_keys(&outer)[i].len2()).fold(0.0, f64::max).sqrt();
        let mag = outer.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
        let tol = 8.0 * f64::EPSILON * len * mag * children[p] as f64;
        assert!((a - want).abs() <= tol, "parent {p}: children's area {a} vs {want}");
    }
    let f = |q: [f64; 2]| 3.0 * q[0] - 2.0 * q[1] + 0.25;
    let mut u: Vec<f64> = before.vertices().iter().map(|&q| f(q)).collect();
    for v in before.num_vertices()..after.num_vertices() {
        let [a, b] = after.vertex_parents(v as u32);
        assert!((a as usize) < v && (b as usize) < v);
        u.push(0.5 * (u[a as usize] + u[b as usize]));
    }
    for (v, &q) in after.vertices().iter().enumerate() {
        let scale = 1.0 + 3.0 * q[0].abs() + 2.0 * q[1].abs();
        assert!((u[v] - f(q)).abs() <= 1e-13 * scale, "vertex {v}: {} vs {}", u[v], f(q));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn refinement_keeps_every_invariant(kind in 0u8..6, size in 4usize..300, seed in 0u64..1000, frac in 0.0f64..1.0) {
        let mut m = mesh_of(kind, size, seed);
        let mut rng = Rng::new(seed ^ 0xABCD);
        for _round in 0..3 {
            let k = ((m.num_triangles() as f64 * frac) as usize).max(1);
            let targets = rng.sample(m.num_triangles(), k);
            refine_and_check(&mut m, &targets);
        }
    }

    #[test]
    fn result_does_not_depend_on_the_order_of_the_marks(kind in 0u8..6, size in 4usize..300, seed in 0u64..1000, frac in 0.0f64..0.6) {
        let base = mesh_of(kind, size, seed);
        let mut rng = Rng::new(seed + 17);
        let k = ((base.num_triangles() as f64 * frac) as usize).max(1);
        let mut targets = rng.sample(base.num_triangles(), k);
        let mut a = base.clone();
        a.mark(&targets).unwrap();
        a.refine();
        rng.shuffle(&mut targets);
        // Duplicates must not matter either.
        let dup = targets[0];
        targets.push(dup);
        let mut b = base.clone();
        b.mark(&targets).unwrap();
        b.refine();
        prop_assert_eq!(a.canonical_form(), b.canonical_form());
    }
}

#[test]
fn order_independence_on_meshes_full_of_ties() {
    for base in
        [generate::right_isosceles_grid(6), generate::equilateral_lattice(6), generate::right_isosceles_grid(16)]
    {
        // Same set, many orders.
        let mut rng = Rng::new(99);
        let targets = rng.sample(base.num_triangles(), base.num_triangles() / 2);
        let mut want = None;
        for seed in 0..20 {
            let mut order = targets.clone();
            Rng::new(seed).shuffle(&mut order);
            let mut m = base.clone();
            m.mark(&order).unwrap();
            m.refine();
            m.verify().unwrap();
            // A second round marked by geometry, so the set is the same whatever the numbering.
            m.mark_near([0.4, 0.3], 0.2).unwrap();
            m.refine();
            let form = m.canonical_form();
            match &want {
                None => want = Some(form),
                Some(w) => assert_eq!(w, &form, "order {seed} gave a different mesh"),
            }
        }
    }
}

#[test]
fn dyadic_input_stays_dyadic_and_area_is_exact() {
    let mut m = generate::right_isosceles_grid(8);
    let mut rng = Rng::new(5);
    for _ in 0..6 {
        let targets = rng.sample(m.num_triangles(), m.num_triangles() / 4);
        m.mark(&targets).unwrap();
        m.refine();
        m.verify().unwrap();
        assert_eq!(total_area(&m), 1.0);
    }
    for q in m.vertices() {
        for c in q {
            assert_eq!((c * 2f64.powi(40)).fract(), 0.0, "coordinate {c} is not dyadic");
        }
    }
}

#[test]
fn boundary_markers_survive_every_split() {
    let mut m = generate::jittered_grid(9, 3);
    let side = |a: [f64; 2], b: [f64; 2]| -> i32 {
        if a[1] == 0.0 && b[1] == 0.0 {
            1
        } else if a[0] == 1.0 && b[0] == 1.0 {
            2
        } else if a[1] == 1.0 && b[1] == 1.0 {
            3
        } else if a[0] == 0.0 && b[0] == 0.0 {
            4
        } else {
            0
        }
    };
    let markers: Vec<[i32; 3]> = (0..m.num_triangles() as u32)
        .map(|t| {
            let p = m.points(t);
            [0, 1, 2].map(|i| {
                if m.neighbors(t)[i] == NONE {
                    side(p[EDGE_CORNERS[i][0]], p[EDGE_CORNERS[i][1]])
                } else {
                    0
                }
            })
        })
        .collect();
    m.set_edge_markers(&markers).unwrap();
    m.set_triangle_markers(&vec![7; m.num_triangles()]).unwrap();
    for round in 0..5 {
        m.mark_near([0.0, 0.0], 0.05 + 0.1 * round as f64).unwrap();
        m.refine();
        m.verify().unwrap();
    }
    let mut boundary = 0;
    for t in 0..m.num_triangles() as u32 {
        let p = m.points(t);
        assert_eq!(m.triangle_marker(t), 7);
        for i in 0..3 {
            let want = if m.neighbors(t)[i] == NONE { side(p[EDGE_CORNERS[i][0]], p[EDGE_CORNERS[i][1]]) } else { 0 };
            assert_eq!(m.edge_markers(t)[i], want, "triangle {t}, edge {i}");
            boundary += usize::from(want != 0);
        }
    }
    assert!(boundary > 4 * 8, "boundary edges were split");
}

#[test]
fn single_lepp_meshes_behave_after_a_few_rounds() {
    for (deg, count) in [(43.0, 8), (18.0, 12), (5.0, 9)] {
        let mut m = generate::single_lepp_fan(deg, count, 1.05);
        assert_eq!(m.lepp(0).len(), count, "the fan is one Lepp");
        let alpha0 = smallest_angle(&m);
        let mut lepp = Vec::new();
        for _ in 0..8 {
            m.mark_all();
            let s = m.refine();
            m.verify().unwrap();
            lepp.push(s.avg_lepp_star);
            assert!(smallest_angle(&m) >= 0.5 * alpha0 * (1.0 - 1e-12));
        }
        let last = *lepp.last().unwrap();
        assert!(last < lepp[0], "{deg}°: Avg Lepp* should fall: {lepp:?}");
        assert!(last <= 2.5, "{deg}°: Avg Lepp* ends at {last}");
    }
}

#[test]
fn slivers_refine_without_trouble() {
    for h in [1e-3, 1e-8, 1e-13] {
        let mut m = generate::sliver_strip(20, h);
        for _ in 0..4 {
            m.mark(&[0, 7, 19]).unwrap();
            let s = m.refine();
            assert!(s.is_complete());
            m.verify().unwrap();
        }
    }
}

#[test]
fn one_mark_on_a_large_mesh_touches_little() {
    let mut m = generate::jittered_grid(200, 1);
    let n = m.num_triangles();
    m.mark(&[(n / 2) as u32]).unwrap();
    let s = m.refine();
    assert!(s.bisections < 40, "{} bisections", s.bisections);
    assert_eq!(m.previous_num_triangles(), n);
    m.verify().unwrap();
}

/// The same geometric mesh with its vertices renumbered, its triangles
/// reordered and their corners rotated; returns it with the new index of
/// each old triangle.
fn renumbered(m: &Mesh, rng: &mut Rng) -> (Mesh, Vec<u32>) {
    let mut vperm: Vec<u32> = (0..m.num_vertices() as u32).collect();
    rng.shuffle(&mut vperm);
    let mut vertices = vec![[0.0; 2]; m.num_vertices()];
    for (old, &new) in vperm.iter().enumerate() {
        vertices[new as usize] = m.vertices()[old];
    }
    let mut order: Vec<u32> = (0..m.num_triangles() as u32).collect();
    rng.shuffle(&mut order);
    let mut where_now = vec![0; m.num_triangles()];
    let triangles: Vec<[u32; 3]> = order
        .iter()
        .enumerate()
        .map(|(new, &old)| {
            where_now[old as usize] = new as u32;
            let t = m.triangle(old).map(|v| vperm[v as usize]);
            let r = rng.below(3);
            [t[r], t[(r + 1) % 3], t[(r + 2) % 3]]
        })
        .collect();
    (Mesh::from_triangles(vertices, &triangles).unwrap(), where_now)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Ties are broken by geometry only: renumbering vertices and triangles
    /// (which changes every id a tie-break could use) gives the same mesh.
    #[test]
    fn result_depends_on_geometry_only(kind in 0u8..6, size in 4usize..300, seed in 0u64..1000, frac in 0.0f64..0.8) {
        let base = mesh_of(kind, size, seed);
        let mut rng = Rng::new(seed * 3 + 1);
        let k = ((base.num_triangles() as f64 * frac) as usize).max(1);
        let targets = rng.sample(base.num_triangles(), k);
        let (mut other, where_now) = renumbered(&base, &mut rng);
        let mut a = base.clone();
        for (m, t) in [(&mut a, targets.clone()), (&mut other, targets.iter().map(|&t| where_now[t as usize]).collect())] {
            m.mark(&t).unwrap();
            m.refine();
            m.mark_near([0.5, 0.5], 0.3).unwrap();
            m.refine();
        }
        prop_assert_eq!(a.canonical_form(), other.canonical_form());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// `Mesh::interpolate` carries a linear field with two components
    /// through a refine call exactly (to rounding), on every mesh family.
    #[test]
    fn interpolate_is_exact_for_linear_fields(kind in 0u8..6, size in 4usize..300, seed in 0u64..1000, frac in 0.0f64..1.0) {
        let mut m = mesh_of(kind, size, seed);
        let mut rng = Rng::new(seed ^ 0x5EED);
        let f = |q: &[f64; 2]| [3.0 * q[0] - 2.0 * q[1] + 0.25, q[1] - 0.5 * q[0]];
        let u0: Vec<f64> = m.vertices().iter().flat_map(f).collect();
        let k = ((m.num_triangles() as f64 * frac) as usize).max(1);
        m.mark(&rng.sample(m.num_triangles(), k)).unwrap();
        m.refine();
        let u = m.interpolate(&u0, 2).unwrap();
        for (v, q) in m.vertices().iter().enumerate() {
            let scale = 1.0 + 3.0 * q[0].abs() + 2.0 * q[1].abs();
            for c in 0..2 {
                prop_assert!((u[2 * v + c] - f(q)[c]).abs() <= 1e-13 * scale, "vertex {} component {}", v, c);
            }
        }
    }

    /// Markers set by vertex pair on the boundary survive refinement: each
    /// boundary edge afterwards lies on one input boundary edge (its
    /// triangle's parent's) and carries that edge's marker.
    #[test]
    fn boundary_markers_by_pair_survive_refinement(kind in 0u8..6, size in 4usize..300, seed in 0u64..1000, frac in 0.0f64..1.0) {
        let mut m = mesh_of(kind, size, seed);
        let input: Vec<([u32; 2], i32)> =
            m.boundary_edges().iter().enumerate().map(|(k, &(e, _))| (e, 1 + k as i32)).collect();
        m.set_edge_markers_by_vertices(&input).unwrap();
        prop_assert_eq!(m.boundary_edges(), input.clone());
        let before = m.clone();
        let mut rng = Rng::new(seed ^ 0xB0DE);
        let k = ((m.num_triangles() as f64 * frac) as usize).max(1);
        m.mark(&rng.sample(m.num_triangles(), k)).unwrap();
        m.refine();
        m.verify().unwrap();
        for ([a, b], marker) in m.boundary_edges() {
            let ([p, q], _) = input[(marker - 1) as usize];
            let (pp, qq) = (before.vertices()[p as usize], before.vertices()[q as usize]);
            // On the input edge, to rounding (midpoints are rounded).
            let len2 = (qq[0] - pp[0]).powi(2) + (qq[1] - pp[1]).powi(2);
            let mag = pp.iter().chain(&qq).fold(1.0f64, |s, c| s.max(c.abs()));
            for v in [a, b] {
                let x = m.vertices()[v as usize];
                let off = orient2d(pp, qq, x).abs() / len2.sqrt();
                prop_assert!(off <= 64.0 * f64::EPSILON * mag, "vertex {} off edge {} by {:e}", v, marker, off);
            }
        }
        let pieces: usize = m.boundary_edges().len();
        prop_assert!(pieces >= input.len());
    }
}
