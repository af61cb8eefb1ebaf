//! Lepp-Bisection of tetrahedra, checked as properties on random, jittered
//! and tie-rich meshes (Kuhn cubes, the 5-tetrahedra cube): conformity and
//! orientation (`verify`, exact), volume preserved, every mark bisected,
//! the same arrays for shuffled marks, the same mesh (canonical form) for
//! renumbered input, minimality against an independent closure, markers
//! inherited, P1 data interpolated exactly.

use lepp::generate::{five_tet_cube, kuhn_cube, renumbered, Rng};
use lepp::{Budget, Stop, TetMesh};
use proptest::prelude::*;
use std::collections::{BTreeSet, HashMap};

fn volume(p: &[[f64; 3]; 4]) -> f64 {
    let d = [1, 2, 3].map(|i| [0, 1, 2].map(|k| p[i][k] - p[0][k]));
    (d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0])
        + d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]))
        / 6.0
}

fn total_volume(m: &TetMesh) -> f64 {
    (0..m.num_tetrahedra() as u32).map(|t| volume(&m.points(t))).sum()
}

/// The mesh as a set of tetrahedra by corner coordinates (bit patterns),
/// whatever the numbering.
fn canonical(m: &TetMesh) -> BTreeSet<[[u64; 3]; 4]> {
    (0..m.num_tetrahedra() as u32)
        .map(|t| {
            let mut c = m.points(t).map(|p| p.map(f64::to_bits));
            c.sort_unstable();
            c
        })
        .collect()
}

/// Every array a caller reads back.
type Arrays = (Vec<[f64; 3]>, Vec<[u32; 4]>, Vec<[u32; 4]>, Vec<u32>, Vec<[u32; 2]>);

fn arrays(m: &TetMesh) -> Arrays {
    let n = m.num_tetrahedra() as u32;
    (
        m.vertices().to_vec(),
        m.tetrahedra().collect(),
        (0..n).map(|t| m.neighbors(t)).collect(),
        (0..n).map(|t| m.tetrahedron_parent(t)).collect(),
        (0..m.num_vertices() as u32).map(|v| m.vertex_parents(v)).collect(),
    )
}

/// An independent closure: bisect marked tetrahedra and every one with a
/// hanging node (an edge whose midpoint exists) at its longest edge, one by
/// one in any order, until none is left: each of these bisections is
/// forced, so the result is the smallest conforming longest-edge
/// refinement. Lengths and ties as lepp's total order (squared length, then
/// the endpoints' coordinates), computed here on its own.
fn closure(m: &TetMesh, marks: &[u32]) -> BTreeSet<[[u64; 3]; 4]> {
    let mut pts: Vec<[f64; 3]> = m.vertices().to_vec();
    let mut tets: Vec<[u32; 4]> = m.tetrahedra().collect();
    let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
    let mut todo: BTreeSet<usize> = marks.iter().map(|&t| t as usize).collect();
    let key = |p: &[[f64; 3]], a: u32, b: u32| {
        let (x, y) = (p[a as usize], p[b as usize]);
        let (lo, hi) = if x < y { (x, y) } else { (y, x) };
        let d2 =
            (hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]);
        (d2, lo, hi)
    };
    let edges = [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]];
    loop {
        // Tetrahedra with a hanging node join the work.
        for (t, v) in tets.iter().enumerate() {
            if edges.iter().any(|&[i, j]| mid.contains_key(&(v[i].min(v[j]), v[i].max(v[j])))) {
                todo.insert(t);
            }
        }
        let Some(t) = todo.pop_first() else { break };
        let v = tets[t];
        let [i, j] = *edges
            .iter()
            .max_by(|&&[a, b], &&[c, d]| key(&pts, v[a], v[b]).partial_cmp(&key(&pts, v[c], v[d])).unwrap())
            .unwrap();
        let e = (v[i].min(v[j]), v[i].max(v[j]));
        let m = *mid.entry(e).or_insert_with(|| {
            let (a, b) = (pts[e.0 as usize], pts[e.1 as usize]);
            pts.push([0, 1, 2].map(|k| 0.5 * (a[k] + b[k])));
            (pts.len() - 1) as u32
        });
        let (mut c1, mut c2) = (v, v);
        c1[j] = m;
        c2[i] = m;
        tets[t] = c1;
        tets.push(c2);
        // An edge whose midpoint no tetrahedron still spans is done.
        mid.retain(|&(a, b), _| tets.iter().any(|w| w.contains(&a) && w.contains(&b)));
    }
    tets.iter()
        .map(|v| {
            let mut c = v.map(|i| pts[i as usize].map(f64::to_bits));
            c.sort_unstable();
            c
        })
        .collect()
}

/// The meshes of the checks: Kuhn cubes (ties everywhere), jittered ones
/// (no ties), the 5-tetrahedra cube, by `kind`.
fn mesh_of(kind: u8, n: usize, seed: u64) -> TetMesh {
    match kind % 4 {
        0 => kuhn_cube(n, 0.0, 0),
        1 => kuhn_cube(n, 0.25, seed),
        2 => five_tet_cube(n),
        _ => renumbered(&kuhn_cube(n, 0.1, seed), seed),
    }
}

fn check_refined(before: &TetMesh, after: &TetMesh, marks: &[u32]) {
    after.verify().unwrap();
    let (v0, v1) = (total_volume(before), total_volume(after));
    assert!((v0 - v1).abs() <= 1e-12 * v0, "volume {v0} -> {v1}");
    for &t in marks {
        assert_ne!(before.tetrahedron(t), after.tetrahedron(t), "marked tetrahedron {t} was not bisected");
    }
    for t in 0..after.num_tetrahedra() as u32 {
        let p = after.tetrahedron_parent(t);
        assert!((p as usize) < before.num_tetrahedra());
        assert_eq!(after.region(t), before.region(p), "tetrahedron {t}: region of parent {p}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Conforming, positive, volume-preserving, every mark bisected, the
    /// same arrays for any order of the marks, and exactly the
    /// independent closure.
    #[test]
    fn refinement_is_the_smallest_conforming_one(kind in 0u8..4, n in 1usize..4, seed in 0u64..1000, frac in 0.02f64..0.5) {
        let base = mesh_of(kind, n, seed);
        let mut rng = Rng::new(seed ^ 0x5eed);
        let k = ((base.num_tetrahedra() as f64 * frac) as usize).max(1);
        let marks = rng.sample(base.num_tetrahedra(), k);
        let mut a = base.clone();
        a.mark(&marks).unwrap();
        let stats = a.refine();
        prop_assert!(stats.is_complete());
        prop_assert_eq!(stats.targets, marks.len());
        prop_assert_eq!(stats.bisections, a.num_tetrahedra() - base.num_tetrahedra());
        check_refined(&base, &a, &marks);
        let mut shuffled = marks.clone();
        rng.shuffle(&mut shuffled);
        shuffled.extend_from_slice(&marks[..marks.len() / 2]); // duplicates are fine
        let mut b = base.clone();
        b.mark(&shuffled).unwrap();
        b.refine();
        prop_assert!(arrays(&a) == arrays(&b), "arrays differ for shuffled marks");
        prop_assert!(canonical(&a) == closure(&base, &marks), "not the smallest conforming refinement");
    }

    /// Renumbering vertices and tetrahedra (and rotating corners) changes
    /// the numbering of the result, not the mesh.
    #[test]
    fn renumbered_input_gives_the_same_mesh(kind in 0u8..3, n in 1usize..4, seed in 0u64..1000) {
        let base = mesh_of(kind, n, seed);
        let other = renumbered(&base, seed + 1);
        // The same cells marked, by a rule on their centroids.
        // (corners sorted first: a sum's rounding depends on its order).
        let pick = |p: &[[f64; 3]; 4]| {
            let mut p = *p;
            p.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let c = [0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k] + p[3][k]) / 4.0);
            (c[0] * 7.3 + c[1] * 3.1 + c[2] * 5.7).fract() < 0.2
        };
        let (mut a, mut b) = (base.clone(), other.clone());
        a.mark_where(|_, p| pick(p));
        b.mark_where(|_, p| pick(p));
        prop_assert_eq!(a.num_marked(), b.num_marked());
        a.refine();
        b.refine();
        b.verify().unwrap();
        prop_assert!(canonical(&a) == canonical(&b));
    }
}

/// Repeated refinement of the same mesh over several calls, with marks
/// near a corner: conforming after every call, P1 data exact.
#[test]
fn graded_rounds_stay_conforming_and_interpolate_exactly() {
    for mut m in [kuhn_cube(2, 0.0, 0), kuhn_cube(3, 0.25, 7), five_tet_cube(2)] {
        let f = |p: &[f64; 3]| [2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2] + 1.0];
        let mut u: Vec<f64> = m.vertices().iter().flat_map(f).collect();
        for round in 0..8 {
            let before = m.clone();
            m.mark_near([0.0, 0.0, 0.0], 0.0).unwrap();
            let marks = m.marked().to_vec();
            assert!(!marks.is_empty(), "round {round}: a tetrahedron touches the corner");
            m.refine();
            check_refined(&before, &m, &marks);
            u = m.interpolate(&u, 1).unwrap();
            for (v, p) in m.vertices().iter().enumerate() {
                assert!((u[v] - f(p)[0]).abs() < 1e-12, "round {round}, vertex {v}");
            }
        }
    }
}

/// Global refinement of the Kuhn cube: every call bisects every
/// tetrahedron once, doubling the count.
#[test]
fn refine_all_doubles_the_kuhn_cube() {
    let mut m = kuhn_cube(2, 0.0, 0);
    for _ in 0..6 {
        let n = m.num_tetrahedra();
        m.mark_all();
        let s = m.refine();
        assert_eq!(m.num_tetrahedra(), 2 * n);
        assert_eq!(s.processed + (n - s.processed), n);
        m.verify().unwrap();
    }
}

/// A budget stops between terminal edges: conforming, marks pending, and
/// a later call finishes the same mesh as one unbounded call.
#[test]
fn budgets_stop_cleanly_and_resume() {
    let base = kuhn_cube(3, 0.2, 3);
    let mut whole = base.clone();
    whole.mark_all();
    whole.refine();
    let mut m = base.clone();
    m.mark_all();
    let mut budget = Budget { max_triangles: Some(base.num_tetrahedra() + 40), ..Budget::default() };
    let s = m.refine_within(&mut budget);
    assert_eq!(s.stop, Stop::SizeLimit);
    assert!(m.num_tetrahedra() <= base.num_tetrahedra() + 40 && m.num_marked() > 0);
    m.verify().unwrap();
    let mut cancelled = 0;
    let mut stop_now = |_: &lepp::Progress| {
        cancelled += 1;
        false
    };
    let mut budget = Budget { progress: Some(&mut stop_now), progress_interval: 1, ..Budget::default() };
    let s = m.refine_within(&mut budget);
    assert_eq!(s.stop, Stop::Cancelled);
    m.verify().unwrap();
    m.refine();
    assert_eq!(canonical(&m), canonical(&whole));
    assert_eq!(cancelled, 1);
}

/// Face and region markers are inherited: a child has its parent's region,
/// and each marked boundary face's area is kept per marker.
#[test]
fn markers_are_inherited() {
    let mut m = kuhn_cube(2, 0.2, 11);
    let regions: Vec<i32> = (0..m.num_tetrahedra() as u32).map(|t| 1 + (t % 3) as i32).collect();
    m.set_regions(&regions).unwrap();
    // Boundary faces marked by the axis they are normal to.
    let markers: Vec<[i32; 4]> = (0..m.num_tetrahedra() as u32)
        .map(|t| std::array::from_fn(|i| if m.neighbors(t)[i] == lepp::NONE { 10 + i as i32 } else { 0 }))
        .collect();
    m.set_face_markers(&markers).unwrap();
    let area = |m: &TetMesh| {
        let mut by: HashMap<i32, f64> = HashMap::new();
        let faces = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];
        for t in 0..m.num_tetrahedra() as u32 {
            let p = m.points(t);
            for (i, f) in faces.iter().enumerate() {
                let mk = m.face_markers(t)[i];
                if mk != 0 {
                    let [a, b, c] = f.map(|k| p[k]);
                    let (u, v) = ([0, 1, 2].map(|k| b[k] - a[k]), [0, 1, 2].map(|k| c[k] - a[k]));
                    let x = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
                    *by.entry(mk).or_default() += 0.5 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                }
            }
        }
        by
    };
    let before = area(&m);
    for _ in 0..3 {
        let prev = m.clone();
        m.mark(&[0, 5, 9]).unwrap();
        m.refine();
        check_refined(&prev, &m, &[0, 5, 9]);
    }
    let after = area(&m);
    assert_eq!(before.len(), after.len());
    for (k, a) in before {
        assert!((a - after[&k]).abs() < 1e-12, "marker {k}: {a} -> {}", after[&k]);
    }
}

/// A refine with no marks changes nothing.
#[test]
fn no_marks_no_change() {
    let mut m = kuhn_cube(2, 0.25, 5);
    let before = arrays(&m);
    let s = m.refine();
    assert_eq!((s.targets, s.bisections), (0, 0));
    assert!(arrays(&m) == before);
}
