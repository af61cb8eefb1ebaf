//! Building a tetrahedral mesh from caller arrays: each fault refused with
//! the culprit named, inverted input reoriented and reported.

use lepp::{MeshError, TetMesh};

fn corner() -> Vec<[f64; 3]> {
    vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 1.0], [-1.0, 0.0, 0.0]]
}

#[test]
fn inverted_tetrahedra_are_reoriented_and_reported() {
    let (m, report) = TetMesh::from_tetrahedra_with_report(corner(), &[[0, 1, 3, 2], [1, 2, 3, 4]]).unwrap();
    assert_eq!(report.reoriented, vec![0]);
    assert_eq!(m.tetrahedron(0), [0, 1, 2, 3]);
    assert_eq!(m.neighbors(0)[0], 1);
    m.verify().unwrap();
}

#[test]
fn every_fault_names_its_culprit() {
    let cases: Vec<(Vec<[u32; 4]>, MeshError)> = vec![
        (
            vec![[0, 1, 2, 3], [0, 1, 2, 9]],
            MeshError::TetVertexIndexOutOfRange { tetrahedron: 1, corner: 3, index: 9, num_vertices: 6 },
        ),
        (vec![[0, 1, 1, 3]], MeshError::TetRepeatedVertex { tetrahedron: 0, vertex: 1 }),
        (vec![[0, 1, 2, 5]], MeshError::ZeroVolume { tetrahedron: 0 }),
        (vec![[0, 1, 2, 3], [3, 2, 1, 0]], MeshError::DuplicateTetrahedron { tetrahedra: [0, 1] }),
    ];
    for (tets, expected) in cases {
        let e = TetMesh::from_tetrahedra(corner(), &tets).unwrap_err();
        assert_eq!(e, expected, "{tets:?}: {e}");
        assert!(!e.to_string().is_empty());
    }
    // Two tetrahedra on the same side of face (1, 2, 3): 0 and a point
    // beyond it on 0's side.
    let mut p = corner();
    p.push([0.1, 0.1, 0.1]);
    let e = TetMesh::from_tetrahedra(p.clone(), &[[0, 1, 2, 3], [6, 1, 3, 2]]).unwrap_err();
    assert!(matches!(e, MeshError::FoldedTetrahedra { face: [1, 2, 3], tetrahedra: [0, 1] }), "{e}");
    // Three tetrahedra on face (0, 1, 2).
    p.push([0.3, 0.3, -1.0]);
    p.push([0.2, 0.2, 2.0]);
    let e = TetMesh::from_tetrahedra(p, &[[0, 1, 2, 3], [0, 2, 1, 7], [0, 1, 2, 8]]).unwrap_err();
    assert!(matches!(e, MeshError::NonManifoldFace { face: [0, 1, 2], tetrahedra: [0, 1, 2] }), "{e}");
}

#[test]
fn points_are_checked_as_for_triangles() {
    let mut p = corner();
    p[4][2] = f64::NAN;
    let e = TetMesh::from_tetrahedra(p, &[[0, 1, 2, 3]]).unwrap_err();
    assert!(matches!(e, MeshError::NonFiniteCoordinate { vertex: 4, axis: 2, .. }), "{e}");
    assert!(e.to_string().contains("coordinate z"), "{e}");
    let mut p = corner();
    p[1][0] = 1e200;
    assert!(matches!(
        TetMesh::from_tetrahedra(p, &[[0, 1, 2, 3]]),
        Err(MeshError::CoordinateOutOfRange { vertex: 1, .. })
    ));
    let tiny: Vec<[f64; 3]> = corner().iter().map(|q| q.map(|c| c * 1e-150)).collect();
    assert!(matches!(TetMesh::from_tetrahedra(tiny, &[[0, 1, 2, 3]]), Err(MeshError::ExtentTooSmall { .. })));
}

/// Coordinates across the whole accepted range: orientation is exact, a
/// refinement stays valid at 1e150 and at 1e-130.
#[test]
fn extreme_scales_refine_validly() {
    for s in [1e-130, 1e-20, 1.0, 1e100, 1e150] {
        let p: Vec<[f64; 3]> = corner().iter().map(|q| q.map(|c| c * s)).collect();
        let mut m = TetMesh::from_tetrahedra(p, &[[0, 1, 2, 3], [1, 2, 3, 4], [0, 5, 3, 2]]).unwrap();
        for _ in 0..4 {
            m.mark_all();
            assert!(m.refine().is_complete());
            m.verify().unwrap();
        }
    }
}

#[test]
fn marks_out_of_range_mark_nothing() {
    let mut m = TetMesh::from_tetrahedra(corner(), &[[0, 1, 2, 3]]).unwrap();
    let e = m.mark(&[0, 1]).unwrap_err();
    assert_eq!(e, MeshError::TetrahedronIndexOutOfRange { position: 1, index: 1, num_tetrahedra: 1 });
    assert_eq!(m.num_marked(), 0);
    assert!(m.mark_volume_above(f64::NAN).is_err());
    assert!(m.mark_near([0.0, f64::INFINITY, 0.0], 1.0).is_err());
    m.mark_volume_above(0.1).unwrap();
    assert_eq!(m.num_marked(), 1);
    m.clear_marks();
    assert_eq!(m.num_marked(), 0);
    m.verify().unwrap();
}
