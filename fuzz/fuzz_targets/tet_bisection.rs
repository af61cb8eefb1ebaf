//! Tetrahedral meshes from arbitrary arrays and Lepp-Bisection of arbitrary
//! marks on generated ones (Kuhn and 5-tetrahedra cubes, jittered, scaled
//! by powers of two and moved far from the origin), in sequences of mark /
//! refine / budgeted refine / clear calls. Checks after every step: no
//! panic, the mesh verifies, a refused mark changes nothing, the volume is
//! kept, every mark is bisected, the stats match the growth, and a shadow
//! copy refined with the same marks in reverse order gives the same arrays.

#![no_main]

use lepp::generate::{five_tet_cube, kuhn_cube};
use lepp::{Budget, TetMesh};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

/// Refinement stops growing the mesh past this many tetrahedra.
const MAX_TETS: usize = 20_000;

#[derive(Arbitrary, Debug)]
enum Spec {
    Kuhn { n: u8, jitter: u8, seed: u8 },
    Five { n: u8 },
    /// Raw arrays: points on a small grid (many ties, many degenerate
    /// tetrahedra) and corner lists, for the validation.
    Raw { points: Vec<[i8; 3]>, tets: Vec<[u8; 4]> },
}

#[derive(Arbitrary, Debug)]
enum Op {
    Mark(Vec<u16>),
    MarkAll,
    MarkNear([i8; 3], u8),
    MarkVolumeAbove(f64),
    Clear,
    Refine,
    RefineWithin(u8),
}

#[derive(Arbitrary, Debug)]
struct Input {
    spec: Spec,
    /// A power of two scaling every coordinate, and a shift.
    exponent: i8,
    shift: Option<i8>,
    ops: Vec<Op>,
}

fn placed(p: [f64; 3], input: &Input) -> [f64; 3] {
    let s = 2f64.powi(i32::from(input.exponent) * 4);
    let d = input.shift.map_or(0.0, |k| f64::from(k) * 1e3);
    p.map(|c| c * s + d * s)
}

fn build(input: &Input) -> Option<TetMesh> {
    let base = match &input.spec {
        Spec::Kuhn { n, jitter, seed } => kuhn_cube(1 + usize::from(*n % 3), f64::from(*jitter % 26) / 100.0, u64::from(*seed)),
        Spec::Five { n } => five_tet_cube(1 + usize::from(*n % 3)),
        Spec::Raw { points, tets } => {
            let pts: Vec<[f64; 3]> = points.iter().take(32).map(|p| placed(p.map(f64::from), input)).collect();
            let t: Vec<[u32; 4]> = tets.iter().take(48).map(|t| t.map(u32::from)).collect();
            return match TetMesh::from_tetrahedra(pts, &t) {
                Ok(m) => Some(m),
                Err(e) => {
                    assert!(!e.to_string().is_empty());
                    None
                }
            };
        }
    };
    let pts: Vec<[f64; 3]> = base.vertices().iter().map(|&p| placed(p, input)).collect();
    let t: Vec<[u32; 4]> = base.tetrahedra().collect();
    // Moved far from the origin, rounding can flatten a jittered tetrahedron:
    // then the mesh is refused, which is fine.
    TetMesh::from_tetrahedra(pts, &t).ok()
}

fn volume(m: &TetMesh) -> f64 {
    (0..m.num_tetrahedra() as u32).map(|t| lepp::tet_quality::tet_volume(&m.points(t))).sum()
}

fn arrays(m: &TetMesh) -> (Vec<[f64; 3]>, Vec<[u32; 4]>, Vec<[u32; 4]>) {
    (m.vertices().to_vec(), m.tetrahedra().collect(), (0..m.num_tetrahedra() as u32).map(|t| m.neighbors(t)).collect())
}

fuzz_target!(|input: Input| {
    let Some(mut mesh) = build(&input) else { return };
    mesh.verify().unwrap_or_else(|e| panic!("construction: {e}"));
    let v0 = volume(&mesh);
    for op in input.ops.iter().take(12) {
        let n = mesh.num_tetrahedra();
        match op {
            Op::Mark(list) => {
                let list: Vec<u32> = list.iter().map(|&t| u32::from(t)).collect();
                let before = mesh.num_marked();
                if mesh.mark(&list).is_err() {
                    assert!(list.iter().any(|&t| t as usize >= n));
                    assert_eq!(mesh.num_marked(), before, "a refused mark marked something");
                }
            }
            Op::MarkAll => mesh.mark_all(),
            Op::MarkNear(p, r) => {
                let at = placed(p.map(|c| f64::from(c) / 64.0), &input);
                let r = f64::from(*r) / 255.0 * 2f64.powi(i32::from(input.exponent) * 4);
                mesh.mark_near(at, r).unwrap();
            }
            Op::MarkVolumeAbove(v) => {
                let r = mesh.mark_volume_above(*v);
                assert_eq!(r.is_err(), v.is_nan());
            }
            Op::Clear => mesh.clear_marks(),
            Op::Refine | Op::RefineWithin(_) => {
                if n > MAX_TETS {
                    mesh.clear_marks();
                    continue;
                }
                let marks = mesh.marked().to_vec();
                let before = mesh.clone();
                // The shadow: the same marks in reverse order.
                let mut shadow = mesh.clone();
                shadow.clear_marks();
                let reversed: Vec<u32> = marks.iter().rev().copied().collect();
                shadow.mark(&reversed).unwrap();
                let stats = match op {
                    Op::RefineWithin(k) => {
                        let mut b = Budget { max_triangles: Some(n + usize::from(*k)), ..Budget::default() };
                        mesh.refine_within(&mut b)
                    }
                    _ => mesh.refine(),
                };
                mesh.verify().unwrap_or_else(|e| panic!("after refine: {e}"));
                assert_eq!(stats.bisections, mesh.num_tetrahedra() - n);
                assert_eq!(stats.targets, marks.len());
                if stats.is_complete() {
                    for &t in &marks {
                        assert_ne!(mesh.tetrahedron(t), before.tetrahedron(t), "mark {t} not bisected");
                    }
                    shadow.refine();
                    assert!(arrays(&shadow) == arrays(&mesh), "the order of the marks changed the mesh");
                }
                // Volumes are measured in floating point: near 1e150 they
                // overflow and near 1e-100 they underflow, so the sum is
                // compared only where it is a normal number with room to spare.
                let v = volume(&mesh);
                let measurable = v0.is_finite() && v0.abs() > 1e-250;
                assert!(!measurable || (v - v0).abs() <= 1e-9 * v0.abs(), "volume {v0} -> {v}");
            }
        }
    }
});
