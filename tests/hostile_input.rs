//! Hostile input, tried on purpose: random arrays for the mesh builder and
//! the PSLG builder, random marks. Whatever comes in, the library must answer
//! with an error or a mesh that passes `verify()`: never a panic, never a
//! hang, never a broken mesh. A failed call must leave the mesh unchanged.

use lepp::{Mesh, Pslg, QualityParams};
use proptest::prelude::*;

/// Coordinates from a small grid (so collisions, collinear triples and
/// duplicates are common) plus the odd extreme value.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (0i32..5).prop_map(|k| f64::from(k) * 0.25),
        1 => prop::num::f64::ANY,
        1 => prop_oneof![Just(1e-300), Just(1e300), Just(f64::NAN), Just(f64::INFINITY), Just(-0.0)],
    ]
}

fn points(xy: &[f64]) -> Vec<[f64; 2]> {
    xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect()
}

/// Triangles of a flat list; a negative index arrives as a huge u32, as
/// from a caller who casts carelessly.
fn triples(flat: &[i32]) -> Vec<[u32; 3]> {
    flat.chunks_exact(3).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32]).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// A valid mesh's arrays with up to four corruptions each: an index
    /// changed (maybe out of range or negative), a coordinate made extreme
    /// or NaN, a vertex moved onto another (zero area, overlap), a triangle
    /// repeated, a corner order reversed. The answer is an error or a mesh
    /// that verifies and refines.
    #[test]
    fn mesh_builder_never_panics(
        n in 2usize..8,
        seed in 0u64..1000,
        corruptions in prop::collection::vec((0u8..5, 0usize..10_000, -2i32..100, coordinate()), 0..5),
    ) {
        let mesh = lepp::generate::jittered_grid(n, seed);
        let mut xy: Vec<f64> = mesh.vertices().iter().flatten().copied().collect();
        let mut tri: Vec<i32> = mesh.triangles().flatten().map(|v| v as i32).collect();
        for &(kind, at, value, c) in &corruptions {
            match kind {
                0 => { let k = at % tri.len(); tri[k] = value; }
                1 => { let k = at % xy.len(); xy[k] = c; }
                2 => { let (i, j) = (at % (xy.len() / 2), (at / 7) % (xy.len() / 2)); xy[2 * i] = xy[2 * j]; xy[2 * i + 1] = xy[2 * j + 1]; }
                3 => { let t = at % (tri.len() / 3); let copy = tri[3 * t..3 * t + 3].to_vec(); tri.extend(copy); }
                _ => { let t = at % (tri.len() / 3); tri.swap(3 * t + 1, 3 * t + 2); }
            }
        }
        match Mesh::from_triangles(points(&xy), &triples(&tri)) {
            Ok(mut m) => {
                prop_assert!(m.verify().is_ok());
                m.mark_all();
                m.refine();
                prop_assert!(m.verify().is_ok());
            }
            Err(e) => prop_assert!(!corruptions.is_empty(), "the uncorrupted mesh was refused: {}", e),
        }
    }

    #[test]
    fn bad_marks_change_nothing(n in 2usize..12, marks in prop::collection::vec(-3i32..400, 1..30)) {
        let mut m = lepp::generate::jittered_grid(n, 5);
        let before = m.canonical_form();
        // A negative index arrives as a huge u32.
        let result = m.mark(&marks.iter().map(|&t| t as u32).collect::<Vec<_>>());
        let in_range = marks.iter().all(|&t| t >= 0 && (t as usize) < m.num_triangles());
        prop_assert_eq!(result.is_ok(), in_range);
        if !in_range {
            prop_assert_eq!(m.num_marked(), 0, "a failed mark call marks nothing");
        }
        m.refine();
        prop_assert!(m.verify().is_ok());
        if !in_range {
            prop_assert_eq!(m.canonical_form(), before);
        }
    }

    /// A valid PSLG with up to three corruptions (a segment end changed, a
    /// coordinate made extreme, a point moved onto another or onto a
    /// segment's line, a hole moved anywhere): an error, or a mesh that
    /// verifies before and after quality refinement with a small budget.
    #[test]
    fn pslg_builder_and_quality_refinement_never_panic(
        shape in 0u8..3,
        corruptions in prop::collection::vec((0u8..4, 0usize..10_000, -2i32..60, coordinate()), 0..4),
        theta in 0.0f64..40.0,
    ) {
        let pslg = match shape {
            0 => lepp::generate::pslg_square_with_holes(1),
            1 => lepp::generate::pslg_star(5, 40.0),
            _ => lepp::generate::pslg_comb(3, 0.5),
        };
        let mut xy: Vec<f64> = pslg.points.iter().flatten().copied().collect();
        let mut seg: Vec<i32> = pslg.segments.iter().flatten().map(|&v| v as i32).collect();
        let mut holes: Vec<f64> = pslg.holes.iter().flatten().copied().collect();
        for &(kind, at, value, c) in &corruptions {
            match kind {
                0 if !seg.is_empty() => { let k = at % seg.len(); seg[k] = value; }
                1 => { let k = at % xy.len(); xy[k] = c; }
                2 => { let (i, j) = (at % (xy.len() / 2), (at / 7) % (xy.len() / 2)); xy[2 * i] = xy[2 * j] + c.abs().min(1.0) * 0.0; xy[2 * i + 1] = xy[2 * j + 1]; }
                _ if !holes.is_empty() => { let k = at % holes.len(); holes[k] = c; }
                _ => {}
            }
        }
        let pslg = Pslg {
            points: points(&xy),
            segments: seg.chunks_exact(2).map(|s| [s[0] as u32, s[1] as u32]).collect(),
            holes: points(&holes),
            ..Pslg::default()
        };
        let mesh = Mesh::from_pslg(&pslg);
        prop_assert!(mesh.is_ok() || !corruptions.is_empty(), "the uncorrupted PSLG was refused");
        let Ok(mut m) = mesh else { return Ok(()) };
        prop_assert!(m.verify().is_ok());
        let params = QualityParams { min_angle_deg: Some(theta), max_new_vertices: Some(2000), ..Default::default() };
        if m.refine_quality(&params, None, None).is_ok() {
            prop_assert!(m.verify().is_ok());
        }
    }
}

#[test]
fn extreme_but_valid_coordinates_refine() {
    for scale in [1e-139, 1e-30, 1.0, 1e30, 1e149, 1e150] {
        let xy = vec![[0.0, 0.0], [scale, 0.0], [scale, scale], [0.0, scale]];
        let mut m = Mesh::from_triangles(xy, &[[0, 1, 2], [0, 2, 3]]).unwrap();
        for _ in 0..12 {
            m.mark_all();
            assert!(m.refine().is_complete(), "scale {scale:e}");
        }
        m.verify().unwrap();
        assert_eq!(m.num_triangles(), 2 << 12, "scale {scale:e}: right isosceles halves exactly");
    }
}

/// Lepp-Delaunay at the ends of the coordinate range: a square with a hole
/// at 2^-400 and 1e149 (the corner at 1e150) is meshed like the unit one (the predicates rescale;
/// the angle test once overflowed above 1e77 and refined nothing), and one at
/// 1e-300 is refused with a clear error instead of being mis-measured
/// (ffi-tests/test_hostile.c found it reported as overlapping segments).
#[test]
fn extreme_scales_mesh_like_the_unit_square() {
    let shape = |s: f64| {
        let mut p = Pslg::from_points(
            [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0], [1.0, 1.0], [2.0, 1.0], [2.0, 3.0], [1.0, 2.0]]
                .iter()
                .map(|q| [q[0] * s, q[1] * s])
                .collect(),
        );
        p.segments = vec![[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]];
        p.holes.push([1.5 * s, 1.5 * s]);
        p
    };
    let params = QualityParams { min_angle_deg: Some(30.0), ..QualityParams::default() };
    let mut unit = Mesh::from_pslg(&shape(1.0)).unwrap();
    unit.refine_quality(&params, None, None).unwrap();
    for s in [1e-300, 1e-141] {
        let e = Mesh::from_pslg(&shape(s)).unwrap_err().to_string();
        assert!(e.contains("the points span only") && e.contains("scale the coordinates"), "{e}");
        let xy = vec![[0.0, 0.0], [s, 0.0], [s, s]];
        assert!(matches!(Mesh::from_triangles(xy, &[[0, 1, 2]]), Err(lepp::MeshError::ExtentTooSmall { .. })));
    }
    for s in [2f64.powi(-400), 1e-100, 1e100, 2.5e149] {
        let mut m = Mesh::from_pslg(&shape(s)).unwrap_or_else(|e| panic!("scale {s:e}: {e}"));
        let q = m.refine_quality(&params, None, None).unwrap();
        m.verify().unwrap();
        assert!(q.is_complete(), "scale {s:e}: {q:?}");
        assert!(q.min_angle_deg >= 30.0 - 1e-9, "scale {s:e}: {}", q.min_angle_deg);
        if s == 2f64.powi(-400) {
            // Scaling by a power of two changes no decision.
            assert_eq!(m.num_triangles(), unit.num_triangles());
        }
    }
}
