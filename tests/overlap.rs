//! Overlap detection on creation (`Mesh::from_triangles`): valid meshes of
//! every shape are accepted (also after refinement and with holes), and a
//! mesh with a copy of itself laid over it (shifted, rotated, scaled: two
//! parts sharing no edge) is refused with `TrianglesOverlap`, while a copy
//! laid beside it is accepted.

use lepp::{generate, Mesh, MeshError, QualityParams};
use proptest::prelude::*;

fn arrays(m: &Mesh) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    (m.vertices().to_vec(), m.triangles().collect())
}

/// `m` and a copy of it moved by `f`, as one caller's arrays.
fn with_copy(m: &Mesh, f: impl Fn([f64; 2]) -> [f64; 2]) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
    let (mut v, mut t) = arrays(m);
    let n = v.len() as u32;
    v.extend(m.vertices().iter().map(|&p| f(p)));
    t.extend(m.triangles().map(|c| c.map(|i| i + n)));
    (v, t)
}

fn shapes(kind: u8, seed: u64) -> Mesh {
    match kind % 5 {
        0 => generate::jittered_grid(3 + (seed % 6) as usize, seed),
        1 => generate::random_delaunay(8 + (seed % 40) as usize, seed),
        2 => generate::sliver_strip(4 + (seed % 8) as usize, 1e-3),
        3 => {
            let mut m = Mesh::from_pslg(&generate::pslg_square_with_holes(1 + (seed % 3) as usize)).unwrap();
            m.refine_quality(&QualityParams { min_angle_deg: Some(25.0), ..QualityParams::default() }, None, None)
                .unwrap();
            m
        }
        _ => {
            let mut m = generate::jittered_grid(4, seed);
            m.mark(&[0, 3, 7]).unwrap();
            m.refine();
            m
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn valid_meshes_are_accepted_and_rebuilt_identically(kind in 0u8..5, seed in 0u64..500) {
        let m = shapes(kind, seed);
        let (v, t) = arrays(&m);
        let again = Mesh::from_triangles(v, &t).unwrap();
        prop_assert_eq!(again.triangles().collect::<Vec<_>>(), m.triangles().collect::<Vec<_>>());
    }

    /// Any subset of a valid mesh's triangles is a valid mesh: pieces that
    /// touch at vertices only, fans meeting at one vertex, holes touching
    /// the outer boundary at a corner (a part of a partition looks so).
    #[test]
    fn any_subset_of_a_mesh_is_accepted(kind in 0u8..6, seed in 0u64..500, keep in 1u64..4) {
        // Larger meshes than `shapes` gives: many pieces, many touching corners.
        let m = if kind == 5 { generate::random_delaunay(200 + (seed % 200) as usize, seed) } else { shapes(kind, seed) };
        let mut rng = generate::Rng::new(seed ^ 0x5eed);
        let t: Vec<[u32; 3]> = m.triangles().filter(|_| rng.below(4) < keep as usize).collect();
        let again = Mesh::from_triangles(m.vertices().to_vec(), &t);
        prop_assert!(again.is_ok(), "{:?}", again.err());
    }

    #[test]
    fn a_copy_over_the_mesh_is_refused_and_beside_it_accepted(
        kind in 0u8..5,
        seed in 0u64..500,
        dx in -0.3f64..0.3,
        dy in -0.3f64..0.3,
        turn in 0.0f64..std::f64::consts::TAU,
        scale in 0.2f64..1.5,
    ) {
        let m = shapes(kind, seed);
        let (lo, hi) = lepp::geometry::bounding_box(m.vertices().iter().copied());
        let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
        let c = [lo[0] + w / 2.0, lo[1] + h / 2.0];
        // Over it: rotated and scaled about the centre, shifted a little
        // (the centre of a shape with a hole may fall in the hole: then
        // shift onto the first triangle's centroid instead).
        let p = m.points(0);
        let at = [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0];
        let (s, co) = (turn.sin() * scale, turn.cos() * scale);
        let over = |q: [f64; 2]| {
            let (x, y) = (q[0] - at[0], q[1] - at[1]);
            [at[0] + co * x - s * y + dx * w * 0.1, at[1] + s * x + co * y + dy * h * 0.1]
        };
        let (v, t) = with_copy(&m, over);
        match Mesh::from_triangles(v, &t) {
            Err(MeshError::TrianglesOverlap { triangles }) => {
                prop_assert!(triangles[0] < triangles[1] && triangles[1] < t.len());
            }
            // A copy can also put a vertex on a vertex or an edge exactly; any
            // refusal is right, acceptance is not.
            Err(_) => {}
            Ok(_) => prop_assert!(false, "a copy laid over the mesh was accepted"),
        }
        let (v, t) = with_copy(&m, |q| [q[0] + 1.5 * w + 1.0, q[1] - c[1] + c[1] * 0.5]);
        prop_assert!(Mesh::from_triangles(v, &t).is_ok(), "a copy beside the mesh was refused");
    }
}

/// A caller's flipped triangles are no overlap: clockwise input is stored
/// counter-clockwise first.
#[test]
fn clockwise_input_is_not_an_overlap() {
    let m = generate::jittered_grid(6, 3);
    let (v, mut t) = arrays(&m);
    for c in t.iter_mut().step_by(2) {
        c.swap(1, 2);
    }
    Mesh::from_triangles(v, &t).unwrap();
}
