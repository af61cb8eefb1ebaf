//! Lepp-Bisection on arbitrary marks of generated meshes (grids, Delaunay
//! triangulations, raw arrays; scaled and moved far from the origin), in
//! sequences of mark / refine / clear / quality calls. Checks after every
//! step: no panic, the mesh verifies, a refused mark changes nothing, the area
//! is kept, the stats match the growth, the result does not depend on the
//! order of the marks, and no angle drops below half the input's smallest.
//! Coarsening is interleaved with it and checked against a shadow model (the
//! coarsest mesh: the input, or what the last quality refinement left):
//! every call verifies, keeps the area and the coarsest mesh's vertices, its
//! maps agree with the geometry and its numbering depends only on the set of
//! marks; coarsening everything gives the coarsest mesh back exactly; a
//! refused coarsening mark (an index out of range) changes nothing.

#![no_main]

use lepp::QualityParams;
use lepp_fuzz::{check, check_area, mesh_min_angle, total_area, MeshSpec, Snapshot, MAX_REFINED_TRIANGLES};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
enum Op {
    Mark(Vec<u16>),
    MarkWithBase(Vec<i16>, i8),
    MarkAll,
    MarkNear(i8, i8, u8),
    MarkAreaAbove(f64),
    MarkMinAngleBelow(u8),
    Clear,
    Refine,
    RefineWithReport,
    /// Refine the marks in reverse order on a copy: the same mesh must come out.
    RefineBothOrders,
    Quality(u8, u8),
    MarkCoarsen(Vec<u16>),
    MarkCoarsenNear(i8, i8, u8),
    MarkCoarsenAll,
    ClearCoarsen,
    /// Coarsen, and on a copy the same marks in reverse order.
    Coarsen,
    /// Mark everything and coarsen: the coarsest mesh must come back.
    CoarsenAll,
}

#[derive(Arbitrary, Debug)]
struct Input {
    mesh: MeshSpec,
    ops: Vec<Op>,
}

fuzz_target!(|input: Input| {
    let Some(mut mesh) = input.mesh.build() else { return };
    check(&mesh, "construction");
    // Lemma 3.1 (checked only where rounding cannot matter: moderate meshes).
    let well_conditioned = match &input.mesh {
        MeshSpec::Grid { placement, .. } | MeshSpec::Hull { placement, .. } => {
            placement.offset.is_none() && placement.exponent().abs() < 40
        }
        MeshSpec::Raw { .. } => true,
    };
    let mut alpha = mesh_min_angle(&mesh);
    let shadow = |m: &lepp::Mesh| {
        let mut c = m.clone();
        c.clear_marks();
        c.clear_coarsen_marks();
        Snapshot::of(&c)
    };
    let mut coarsest = shadow(&mesh);
    let mut coarsest_vertices = mesh.vertices().to_vec();
    for op in input.ops.iter().take(16) {
        let nt = mesh.num_triangles();
        match op {
            Op::Mark(list) => {
                let list: Vec<u32> = list.iter().take(64).map(|&t| u32::from(t)).collect();
                let before = Snapshot::of(&mesh);
                match mesh.mark(&list) {
                    Ok(()) => assert!(list.iter().all(|&t| (t as usize) < nt)),
                    Err(_) => {
                        assert!(list.iter().any(|&t| t as usize >= nt), "valid marks refused");
                        assert_eq!(Snapshot::of(&mesh), before, "a refused mark changed the mesh");
                    }
                }
            }
            Op::MarkWithBase(list, base) => {
                let list: Vec<i32> = list.iter().take(64).map(|&t| i32::from(t)).collect();
                let base = i32::from(*base % 3);
                let before = Snapshot::of(&mesh);
                let valid = (base == 0 || base == 1) && list.iter().all(|&t| t >= base && ((t - base) as usize) < nt);
                match lepp_fuzz::mark_from_c(&mut mesh, &list, base) {
                    Ok(()) => assert!(valid, "invalid marks {list:?} (base {base}) accepted"),
                    Err(_) => {
                        assert!(!valid, "valid marks refused");
                        assert_eq!(Snapshot::of(&mesh), before, "a refused mark changed the mesh");
                    }
                }
            }
            Op::MarkAll => mesh.mark_all(),
            Op::MarkNear(x, y, r) => {
                let c = mesh.vertices().first().copied().unwrap_or([0.0, 0.0]);
                let r = f64::from(*r) / 16.0;
                let taken = mesh.mark_near([c[0] + f64::from(*x) / 8.0, c[1] + f64::from(*y) / 8.0], r);
                assert_eq!(taken.is_ok(), r >= 0.0, "mark_near(r = {r}): {taken:?}");
            }
            Op::MarkAreaAbove(a) => {
                let marked = mesh.num_marked();
                let taken = mesh.mark_area_above(*a);
                assert_eq!(taken.is_ok(), !a.is_nan(), "mark_area_above({a}): {taken:?}");
                assert!(taken.is_ok() || mesh.num_marked() == marked, "a refused mark changed the marks");
            }
            Op::MarkMinAngleBelow(d) => mesh.mark_min_angle_below(f64::from(*d) / 2.0).expect("a finite angle"),
            Op::Clear => {
                mesh.clear_marks();
                assert_eq!(mesh.num_marked(), 0);
            }
            Op::Refine | Op::RefineWithReport | Op::RefineBothOrders => {
                if nt + 4 * mesh.num_marked() > MAX_REFINED_TRIANGLES {
                    mesh.clear_marks();
                    continue;
                }
                let (nv, area, targets) = (mesh.num_vertices(), total_area(&mesh), mesh.num_marked());
                let reversed = matches!(op, Op::RefineBothOrders).then(|| {
                    let mut other = mesh.clone();
                    let marks: Vec<u32> = other.marked().iter().rev().copied().collect();
                    other.clear_marks();
                    other.mark(&marks).unwrap();
                    other.refine();
                    other
                });
                let s = if matches!(op, Op::RefineWithReport) {
                    let r = mesh.refine_with_report();
                    assert_eq!(r.before.quality.num_triangles, nt);
                    assert_eq!(r.after.quality.num_triangles, mesh.num_triangles());
                    r.stats
                } else {
                    mesh.refine()
                };
                check(&mesh, "refine");
                check_area(area, &mesh, "refine");
                assert_eq!(s.targets, targets, "{s:?}");
                assert_eq!(s.bisections, mesh.num_triangles() - nt, "{s:?}");
                assert_eq!(s.new_vertices, mesh.num_vertices() - nv, "{s:?}");
                assert!(s.is_complete() || mesh.num_marked() > 0, "incomplete without pending marks: {s:?}");
                if s.is_complete() {
                    assert_eq!(mesh.num_marked(), 0);
                }
                if let Some(other) = reversed {
                    assert!(other.canonical_form() == mesh.canonical_form(), "the result depends on the mark order");
                }
                if well_conditioned && mesh.num_triangles() > 0 {
                    let now = mesh_min_angle(&mesh);
                    assert!(now >= alpha / 2.0 * (1.0 - 1e-9), "smallest angle {now} below half of {alpha}");
                }
            }
            Op::Quality(angle, budget) => {
                let p = QualityParams {
                    min_angle_deg: Some(f64::from(angle % 121) / 4.0),
                    max_new_vertices: Some(1 + u64::from(*budget % 32)),
                    ..QualityParams::default()
                };
                let area = total_area(&mesh);
                let s = mesh.refine_quality(&p, None, None).expect("valid parameters refused");
                check(&mesh, "refine_quality");
                check_area(area, &mesh, "refine_quality");
                assert!(Some(s.new_vertices() as u64) <= p.max_new_vertices);
                alpha = alpha.min(mesh_min_angle(&mesh));
                coarsest = shadow(&mesh);
                coarsest_vertices = mesh.vertices().to_vec();
            }
            Op::MarkCoarsen(list) => {
                let list: Vec<u32> = list.iter().take(64).map(|&t| u32::from(t)).collect();
                let (before, marked) = (Snapshot::of(&mesh), mesh.coarsen_marked().to_vec());
                match mesh.mark_coarsen(&list) {
                    Ok(()) => assert!(list.iter().all(|&t| (t as usize) < nt)),
                    Err(_) => {
                        assert!(list.iter().any(|&t| t as usize >= nt), "valid coarsening marks refused");
                        assert_eq!(Snapshot::of(&mesh), before, "a refused coarsening mark changed the mesh");
                        assert_eq!(mesh.coarsen_marked(), &marked[..], "a refused coarsening mark marked");
                    }
                }
            }
            Op::MarkCoarsenNear(x, y, r) => {
                let c = mesh.vertices().first().copied().unwrap_or([0.0, 0.0]);
                let (q, r) = ([c[0] + f64::from(*x) / 8.0, c[1] + f64::from(*y) / 8.0], f64::from(*r) / 16.0);
                mesh.mark_coarsen_where(|_, p| lepp::geometry::distance_to_triangle(p, q) > r);
            }
            Op::MarkCoarsenAll => mesh.mark_coarsen_all(),
            Op::ClearCoarsen => {
                mesh.clear_coarsen_marks();
                assert_eq!(mesh.num_coarsen_marked(), 0);
            }
            Op::Coarsen | Op::CoarsenAll => {
                if matches!(op, Op::CoarsenAll) {
                    mesh.mark_coarsen_all();
                }
                let before = mesh.clone();
                let area = total_area(&mesh);
                let reversed = {
                    let mut other = mesh.clone();
                    let marks: Vec<u32> = other.coarsen_marked().iter().rev().copied().collect();
                    other.clear_coarsen_marks();
                    other.mark_coarsen(&marks).unwrap();
                    other.coarsen();
                    other
                };
                let s = mesh.coarsen();
                check(&mesh, "coarsen");
                check_area(area, &mesh, "coarsen");
                assert!(s.is_complete());
                assert_eq!(s.triangles_before, nt);
                assert_eq!(s.triangles_after, mesh.num_triangles());
                assert_eq!(mesh.num_vertices() + s.vertices_removed, before.num_vertices());
                assert_eq!(mesh.num_marked() + mesh.num_coarsen_marked(), 0);
                assert_eq!(
                    &mesh.vertices()[..coarsest_vertices.len()],
                    &coarsest_vertices[..],
                    "a coarse vertex moved"
                );
                for v in 0..mesh.num_vertices() as u32 {
                    assert_eq!(mesh.vertices()[v as usize], before.vertices()[mesh.vertex_origin(v) as usize]);
                }
                for t in 0..nt as u32 {
                    let g = mesh.triangle_target(t);
                    assert!((g as usize) < mesh.num_triangles());
                    assert_eq!(before.triangle_marker(t), mesh.triangle_marker(g));
                }
                assert!(Snapshot::of(&reversed) == Snapshot::of(&mesh), "coarsening depends on the mark order");
                if matches!(op, Op::CoarsenAll) {
                    assert!(shadow(&mesh) == coarsest, "coarsening everything did not give the coarsest mesh back");
                }
            }
        }
        check(&mesh, "an operation");
    }
});
