//! Property tests of coarsening on random, adversarial and tie-heavy meshes:
//! `verify()` after every call; refine-then-coarsen-all is the identity (a
//! hash of every array); order independence of the marks; input vertices,
//! area, the angle bound and markers kept; the maps checked against the
//! geometry; and an exact check that every removed vertex took exactly its
//! birth children with it.

mod families;
mod hash;

use families::{mesh_of, random_marks};
use lepp::generate::{self, Rng};
use lepp::geometry::{min_angle, signed_area, EDGE_CORNERS};
use lepp::predicates::orient2d;
use lepp::{Budget, Mesh, Stop};
use proptest::prelude::*;
use std::collections::{BTreeMap, BTreeSet};

fn smallest_angle(m: &Mesh) -> f64 {
    (0..m.num_triangles() as u32).map(|t| min_angle(&m.points(t))).fold(f64::INFINITY, f64::min)
}

fn total_area(m: &Mesh) -> f64 {
    (0..m.num_triangles() as u32).map(|t| signed_area(&m.points(t))).sum()
}

/// Length of the boundary edges per marker.
fn marker_lengths(m: &Mesh) -> BTreeMap<i32, f64> {
    let mut out = BTreeMap::new();
    for t in 0..m.num_triangles() as u32 {
        let p = m.points(t);
        for (i, corners) in EDGE_CORNERS.iter().enumerate() {
            let [a, b] = corners.map(|k| p[k]);
            let len = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
            let mk = m.edge_markers(t)[i];
            if mk != 0 {
                *out.entry(mk).or_insert(0.0) += len;
            }
        }
    }
    out
}

/// Area per region.
fn region_areas(m: &Mesh) -> BTreeMap<i32, f64> {
    let mut out = BTreeMap::new();
    for t in 0..m.num_triangles() as u32 {
        *out.entry(m.triangle_marker(t)).or_insert(0.0) += signed_area(&m.points(t));
    }
    out
}

fn close_maps(a: &BTreeMap<i32, f64>, b: &BTreeMap<i32, f64>) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|((ka, va), (kb, vb))| ka == kb && (va - vb).abs() <= 1e-9 * va.abs().max(1.0))
}

fn inside(p: [[f64; 2]; 3], q: [f64; 2]) -> bool {
    orient2d(p[0], p[1], q) >= 0.0 && orient2d(p[1], p[2], q) >= 0.0 && orient2d(p[2], p[0], q) >= 0.0
}

/// Coarsens `m` with `marks` and checks everything that must hold after
/// it, against `coarse` (the mesh before any refinement).
fn coarsen_and_check(m: &mut Mesh, marks: &[u32], coarse: &Mesh) {
    let before = m.clone();
    m.mark_coarsen(marks).unwrap();
    let s = m.coarsen();
    m.verify().unwrap();
    assert!(s.is_complete());
    assert_eq!(s.marked, marks.iter().collect::<BTreeSet<_>>().len());
    assert_eq!(s.triangles_before, before.num_triangles());
    assert_eq!(s.triangles_after, m.num_triangles());
    assert_eq!(m.num_vertices() + s.vertices_removed, before.num_vertices());
    assert_eq!(s.vertices_removed == 0, s.levels == 0);
    // Input vertices are never removed, and keep their indices.
    assert_eq!(&m.vertices()[..coarse.num_vertices()], coarse.vertices());
    let area = (total_area(m) - total_area(&before)).abs() / total_area(&before);
    assert!(area < 1e-12, "area changed by {area:e}");
    assert!(smallest_angle(m) >= 0.5 * smallest_angle(coarse) * (1.0 - 1e-12), "angle bound violated");
    assert!(close_maps(&marker_lengths(m), &marker_lengths(&before)), "boundary markers changed");
    assert!(close_maps(&region_areas(m), &region_areas(&before)), "regions changed");
    // The maps: injection of vertices, containment of triangles.
    let maps = m.coarsen_maps();
    assert_eq!(maps.previous_num_vertices(), before.num_vertices());
    assert_eq!(maps.previous_num_triangles(), before.num_triangles());
    let mut seen = BTreeSet::new();
    for v in 0..m.num_vertices() as u32 {
        let o = m.vertex_origin(v);
        assert_eq!(m.vertices()[v as usize], before.vertices()[o as usize]);
        assert!(seen.insert(o));
    }
    let mut hit = vec![false; m.num_triangles()];
    for t in 0..before.num_triangles() as u32 {
        let target = m.triangle_target(t);
        let p = before.points(t);
        let centroid = [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0];
        assert!(inside(m.points(target), centroid), "triangle {t} is not in its target {target}");
        // (Corners need not be: a rounded midpoint can lie off its edge by an ulp.)
        assert_eq!(before.triangle_marker(t), m.triangle_marker(target));
        hit[target as usize] = true;
    }
    assert!(hit.iter().all(|&h| h), "a new triangle contains no previous one");
    // P1 restriction is injection.
    let field: Vec<f64> = before.vertices().iter().map(|p| 3.0 * p[0] - 2.0 * p[1] + 0.5).collect();
    let restricted = m.restrict_p1(&field).unwrap();
    for (v, p) in m.vertices().iter().enumerate() {
        assert_eq!(restricted[v], 3.0 * p[0] - 2.0 * p[1] + 0.5);
    }
    assert!(m.restrict_p1(&field[1..]).is_err());
}

/// A triangle as the set of its corners' coordinates.
type Key = [[u64; 2]; 3];

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Refine a few rounds, coarsen everything in one call: the arrays are
    /// the input's exactly (every array a caller reads, by hash).
    #[test]
    fn refine_then_coarsen_all_is_the_identity(kind in 0u8..6, size in 20usize..150, seed in 0u64..1000,
                                                rounds in 1usize..5, percent in 5usize..60) {
        let input = mesh_of(kind, size, seed);
        let mut m = input.clone();
        let mut rng = Rng::new(seed);
        for _ in 0..rounds {
            let marks = random_marks(&mut rng, m.num_triangles(), percent);
            m.mark(&marks).unwrap();
            m.refine();
        }
        let refined_vertices = m.num_vertices() - input.num_vertices();
        m.mark_coarsen_all();
        let s = m.coarsen();
        m.verify().unwrap();
        prop_assert_eq!(s.vertices_removed, refined_vertices);
        prop_assert!(s.levels >= 1 && s.levels <= refined_vertices);
        prop_assert_eq!(hash::of(&m), hash::of(&input));
        prop_assert_eq!(m.canonical_form(), input.canonical_form());
        prop_assert_eq!(m.history_bytes() <= 64 * 8, true);
    }

    /// Random interleavings of refine and coarsen: every invariant after
    /// every call, then coarsen-all gives back the input.
    #[test]
    fn refine_and_coarsen_interleaved(kind in 0u8..6, size in 20usize..120, seed in 0u64..1000, steps in 2usize..9) {
        let input = mesh_of(kind, size, seed);
        let mut m = input.clone();
        let mut rng = Rng::new(seed ^ 0x5eed);
        for _ in 0..steps {
            let n = m.num_triangles();
            if rng.below(2) == 0 {
                let percent = 5 + rng.below(40);
                let marks = random_marks(&mut rng, n, percent);
                m.mark(&marks).unwrap();
                m.refine();
                m.verify().unwrap();
            } else {
                let percent = 20 + rng.below(81);
                let marks = random_marks(&mut rng, n, percent);
                coarsen_and_check(&mut m, &marks, &input);
            }
        }
        m.mark_coarsen_all();
        m.coarsen();
        prop_assert_eq!(hash::of(&m), hash::of(&input));
    }

    /// The same set of marks in any order (with repeats) gives the same arrays.
    #[test]
    fn order_of_the_marks_does_not_matter(kind in 0u8..6, size in 20usize..120, seed in 0u64..1000, percent in 30usize..100) {
        let mut m = mesh_of(kind, size, seed);
        let mut rng = Rng::new(seed + 7);
        for _ in 0..3 {
            let marks = random_marks(&mut rng, m.num_triangles(), 40);
            m.mark(&marks).unwrap();
            m.refine();
        }
        let marks = random_marks(&mut rng, m.num_triangles(), percent);
        let mut shuffled = marks.clone();
        shuffled.extend_from_slice(&marks[..marks.len() / 3]);
        rng.shuffle(&mut shuffled);
        let (mut a, mut b) = (m.clone(), m.clone());
        a.mark_coarsen(&marks).unwrap();
        let sa = a.coarsen();
        for chunk in shuffled.chunks(5) {
            b.mark_coarsen(chunk).unwrap();
        }
        let sb = b.coarsen();
        prop_assert_eq!(sa, sb);
        prop_assert_eq!(hash::of(&a), hash::of(&b));
        prop_assert_eq!(a.coarsen_maps(), b.coarsen_maps());
    }

    /// Refinement one terminal pair at a time, so that each new vertex's
    /// birth children are known exactly; then each removed vertex, undone
    /// youngest first, must find its four (two) birth children in the mesh
    /// and leave its birth parents, and the result must be the coarsened mesh.
    #[test]
    fn removed_vertices_took_their_birth_children(kind in 0u8..6, size in 20usize..100, seed in 0u64..1000,
                                                   splits in 5usize..60, percent in 30usize..100) {
        let mut m = mesh_of(kind, size, seed);
        let mut rng = Rng::new(seed + 11);
        // Coordinates of a triangle, as a set.
        let key = |m: &Mesh, t: u32| {
            let mut k = m.points(t).map(|q| [q[0].to_bits(), q[1].to_bits()]);
            k.sort_unstable();
            k
        };
        let mut births: BTreeMap<[u64; 2], (Vec<Key>, Vec<Key>)> = BTreeMap::new();
        for _ in 0..splits {
            let terminal: Vec<u32> = (0..m.num_triangles() as u32).filter(|&t| m.is_terminal(t)).collect();
            let t = terminal[rng.below(terminal.len())];
            let old: BTreeSet<_> = (0..m.num_triangles() as u32).map(|u| key(&m, u)).collect();
            m.mark(&[t]).unwrap();
            prop_assert_eq!(m.refine().new_vertices, 1);
            let v = m.num_vertices() as u32 - 1;
            let p = m.vertices()[v as usize];
            let children: Vec<_> = (0..m.num_triangles() as u32).filter(|&u| m.triangle(u).contains(&v)).map(|u| key(&m, u)).collect();
            let now: BTreeSet<_> = (0..m.num_triangles() as u32).map(|u| key(&m, u)).collect();
            let gone: Vec<_> = old.difference(&now).copied().collect();
            prop_assert!(children.len() == 2 * gone.len());
            births.insert([p[0].to_bits(), p[1].to_bits()], (children, gone));
        }
        let before = m.clone();
        let marks = random_marks(&mut rng, m.num_triangles(), percent);
        m.mark_coarsen(&marks).unwrap();
        let s = m.coarsen();
        m.verify().unwrap();
        let kept: BTreeSet<[u64; 2]> = m.vertices().iter().map(|p| [p[0].to_bits(), p[1].to_bits()]).collect();
        let mut removed: Vec<(usize, [u64; 2])> = before.vertices().iter().enumerate()
            .map(|(i, p)| (i, [p[0].to_bits(), p[1].to_bits()]))
            .filter(|(_, p)| !kept.contains(p)).collect();
        prop_assert_eq!(removed.len(), s.vertices_removed);
        // Youngest first (here: highest index of the last refinement order).
        removed.sort_unstable_by_key(|r| std::cmp::Reverse(r.0));
        let mut work: BTreeSet<[[u64; 2]; 3]> = (0..before.num_triangles() as u32).map(|u| key(&before, u)).collect();
        let marked: BTreeSet<[[u64; 2]; 3]> = marks.iter().map(|&u| key(&before, u)).collect();
        let mut merged_marked = marked.clone();
        for (_, p) in removed {
            let (children, parents) = &births[&p];
            for c in children {
                prop_assert!(work.remove(c), "a removed vertex's birth child was not in the mesh");
                prop_assert!(merged_marked.contains(c), "a removed vertex's triangle was not marked");
            }
            for q in parents {
                work.insert(*q);
                merged_marked.insert(*q);
            }
        }
        let now: BTreeSet<_> = (0..m.num_triangles() as u32).map(|u| key(&m, u)).collect();
        prop_assert_eq!(work, now);
    }
}

#[test]
fn a_region_refined_k_times_goes_back_k_levels_in_one_call() {
    let input = generate::right_isosceles_grid(4);
    let mut m = input.clone();
    for _ in 0..6 {
        m.mark_near([0.3, 0.3], 0.1).unwrap();
        m.refine();
    }
    let fine = m.num_triangles();
    m.mark_coarsen_where(|_, p| p.iter().all(|q| q[0] < 0.7 && q[1] < 0.7));
    let s = m.coarsen();
    m.verify().unwrap();
    assert!(s.levels >= 4, "{s:?}");
    assert!(m.num_triangles() < fine / 2);
    m.mark_coarsen_all();
    m.coarsen();
    assert_eq!(hash::of(&m), hash::of(&input));
}

#[test]
fn coarsening_drops_refinement_marks_and_resets_parents() {
    let mut m = generate::jittered_grid(6, 1);
    m.mark_all();
    m.refine();
    m.mark(&[0, 1, 2]).unwrap();
    m.mark_coarsen_all();
    m.coarsen();
    assert_eq!(m.num_marked(), 0);
    assert_eq!(m.previous_num_triangles(), m.num_triangles());
    assert_eq!(m.triangle_parent(5), 5);
    // A refinement drops pending coarsening marks and resets the maps.
    m.mark_all();
    m.refine();
    m.mark_coarsen(&[0, 1]).unwrap();
    m.mark(&[0]).unwrap();
    m.refine();
    assert_eq!(m.num_coarsen_marked(), 0);
    assert_eq!(m.coarsen_maps().previous_num_triangles(), m.num_triangles());
    m.verify().unwrap();
}

#[test]
fn quality_refinement_makes_the_mesh_the_coarsest() {
    let mut m = generate::random_delaunay(200, 3);
    m.mark_all();
    m.refine();
    m.refine_quality(&lepp::QualityParams::default(), None, None).unwrap();
    m.verify().unwrap();
    let n = (m.num_vertices(), m.num_triangles());
    m.mark_coarsen_all();
    assert_eq!(m.coarsen().vertices_removed, 0);
    assert_eq!((m.num_vertices(), m.num_triangles()), n);
    m.mark_all();
    m.refine();
    m.mark_coarsen_all();
    m.coarsen();
    assert_eq!((m.num_vertices(), m.num_triangles()), n);
    m.verify().unwrap();
}

#[test]
fn a_changed_marker_keeps_the_vertex() {
    let v = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let mut m = Mesh::from_triangles(v, &[[0, 1, 2]]).unwrap();
    m.mark(&[0]).unwrap();
    m.refine();
    let mut mk: Vec<[i32; 3]> = (0..2).map(|t| m.edge_markers(t)).collect();
    mk[0][0] = 4; // one half of the split boundary edge
    m.set_edge_markers(&mk).unwrap();
    m.mark_coarsen_all();
    assert_eq!(m.coarsen().vertices_removed, 0);
    mk[1][0] = 4;
    m.set_edge_markers(&mk).unwrap();
    m.mark_coarsen_all();
    assert_eq!(m.coarsen().vertices_removed, 1);
    assert_eq!(m.edge_markers(0).iter().filter(|&&x| x == 4).count(), 1);
    m.verify().unwrap();
}

#[test]
fn a_cancelled_call_leaves_a_valid_mesh() {
    let input = generate::jittered_grid(10, 2);
    let mut m = input.clone();
    for _ in 0..3 {
        m.mark_all();
        m.refine();
    }
    m.mark_coarsen_all();
    let mut calls = 0;
    let mut cancel = |_: &lepp::Progress| {
        calls += 1;
        false
    };
    let mut budget = Budget { progress: Some(&mut cancel), progress_interval: 10, ..Budget::default() };
    let s = m.coarsen_within(&mut budget);
    assert_eq!(s.stop, Stop::Cancelled);
    assert_eq!(s.vertices_removed, 9);
    m.verify().unwrap();
    m.mark_coarsen_all();
    m.coarsen();
    assert_eq!(hash::of(&m), hash::of(&input));
}

/// `levels` counts the rounds that removed a vertex: a call stopped before
/// its first merge undid none, and one stopped at the first merge of its
/// second round undid one.
#[test]
fn levels_count_only_rounds_that_removed_a_vertex() {
    let cancelled_at = |m: &Mesh, stop_at: usize| {
        let mut c = m.clone();
        c.mark_coarsen_all();
        let mut cancel = |p: &lepp::Progress| p.processed < stop_at;
        let mut budget = Budget { progress: Some(&mut cancel), progress_interval: 1, ..Budget::default() };
        let s = c.coarsen_within(&mut budget);
        c.verify().unwrap();
        s
    };
    let mut m = generate::jittered_grid(6, 1);
    for _ in 0..2 {
        m.mark_all();
        m.refine();
    }
    let s = cancelled_at(&m, 0);
    assert_eq!((s.stop, s.vertices_removed, s.levels), (Stop::Cancelled, 0, 0), "{s:?}");
    // A time limit already passed stops before the first merge too.
    let mut c = m.clone();
    c.mark_coarsen_all();
    let mut budget = Budget { time_limit: Some(std::time::Duration::ZERO), progress_interval: 1, ..Budget::default() };
    let s = c.coarsen_within(&mut budget);
    assert_eq!((s.stop, s.vertices_removed, s.levels), (Stop::TimeLimit, 0, 0), "{s:?}");
    // The unit square split on its diagonal (vertex 4), then each of the
    // four halves on its side (vertices 5 to 8, on the boundary, not
    // adjacent): round 1 removes 5 to 8, round 2 vertex 4.
    let v = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let mut m = Mesh::from_triangles(v, &[[0, 1, 2], [0, 2, 3]]).unwrap();
    m.mark(&[0]).unwrap();
    m.refine();
    m.mark_all();
    m.refine();
    assert_eq!(m.num_vertices(), 9);
    let s = cancelled_at(&m, 4);
    assert_eq!((s.stop, s.vertices_removed, s.levels), (Stop::Cancelled, 4, 1), "{s:?}");
    let s = cancelled_at(&m, 3);
    assert_eq!((s.stop, s.vertices_removed, s.levels), (Stop::Cancelled, 3, 1), "{s:?}");
    let s = cancelled_at(&m, 5);
    assert_eq!((s.stop, s.vertices_removed, s.levels), (Stop::Finished, 5, 2), "{s:?}");
}

/// A coarsen call its budget stops keeps the marks it did not use pending,
/// as a stopped refine keeps its marks: the next call goes on from there,
/// and the calls together remove what one call removes.
#[test]
fn a_stopped_call_keeps_its_remaining_marks() {
    let mut m = generate::jittered_grid(10, 2);
    for _ in 0..3 {
        m.mark_all();
        m.refine();
    }
    let left = |_: u32, p: &[[f64; 2]; 3]| p.iter().all(|q| q[0] < 0.6);
    let mut one = m.clone();
    one.mark_coarsen_where(left);
    let whole = one.coarsen();
    assert!(whole.vertices_removed > 30 && whole.levels >= 2, "{whole:?}");
    m.mark_coarsen_where(left);
    let (mut removed, mut calls) = (0, 0);
    loop {
        let marked = m.num_coarsen_marked();
        let mut stop = |_: &lepp::Progress| false;
        let mut budget = Budget { progress: Some(&mut stop), progress_interval: 7, ..Budget::default() };
        let s = m.coarsen_within(&mut budget);
        m.verify().unwrap();
        assert_eq!(s.marked, marked);
        removed += s.vertices_removed;
        calls += 1;
        if s.is_complete() {
            assert_eq!(m.num_coarsen_marked(), 0, "a finished call consumes the marks");
            break;
        }
        assert_eq!((s.stop, s.vertices_removed), (Stop::Cancelled, 6));
        assert!(m.num_coarsen_marked() > 0, "call {calls}: the marks not used stay pending");
    }
    assert!(calls > 3, "{calls} calls");
    assert_eq!(removed, whole.vertices_removed);
    // The mesh of one call (numbered as the steps left it).
    let key = |m: &Mesh, t: u32| {
        let mut k = m.points(t).map(|q| [q[0].to_bits(), q[1].to_bits()]);
        k.sort_unstable();
        k
    };
    let keys = |m: &Mesh| (0..m.num_triangles() as u32).map(|t| key(m, t)).collect::<BTreeSet<Key>>();
    assert_eq!((m.num_vertices(), m.num_triangles()), (one.num_vertices(), one.num_triangles()));
    assert_eq!(keys(&m), keys(&one));
    // Clearing drops what a stopped call left.
    let mut c = generate::jittered_grid(6, 1);
    c.mark_all();
    c.refine();
    c.mark_coarsen_all();
    let mut stop = |_: &lepp::Progress| false;
    let mut budget = Budget { progress: Some(&mut stop), progress_interval: 2, ..Budget::default() };
    assert_eq!(c.coarsen_within(&mut budget).vertices_removed, 1);
    assert!(c.num_coarsen_marked() > 0);
    c.clear_coarsen_marks();
    assert_eq!((c.num_coarsen_marked(), c.coarsen().vertices_removed), (0, 0));
    c.verify().unwrap();
}

#[test]
fn a_linear_field_survives_refine_and_coarsen() {
    let f = |p: [f64; 2]| 2.0 * p[0] + 0.25 * p[1] - 1.0;
    let mut m = generate::jittered_grid(8, 3);
    let mut u: Vec<f64> = m.vertices().iter().map(|&p| f(p)).collect();
    let mut rng = Rng::new(1);
    for step in 0..20 {
        if step % 2 == 0 {
            let marks = random_marks(&mut rng, m.num_triangles(), 30);
            m.mark(&marks).unwrap();
            m.refine();
            for v in u.len()..m.num_vertices() {
                let [a, b] = m.vertex_parents(v as u32);
                u.push(0.5 * (u[a as usize] + u[b as usize]));
            }
        } else {
            let marks = random_marks(&mut rng, m.num_triangles(), 70);
            m.mark_coarsen(&marks).unwrap();
            m.coarsen();
            u = m.restrict_p1(&u).unwrap();
        }
        for (v, &p) in m.vertices().iter().enumerate() {
            assert!((u[v] - f(p)).abs() < 1e-12, "step {step}, vertex {v}");
        }
    }
}
