//! Every crash or hang that `scripts/fuzz.sh` found, as a plain test with its
//! input inlined (minimised by hand). Each names the fuzz target that found
//! it; the comment says what went wrong before the fix.

use lepp::{Mesh, Pslg, PslgError, Region};

fn is_internal(e: &PslgError) -> bool {
    matches!(e, PslgError::Triangulation { .. })
}

/// ffi_sequence: a PSLG with a subnormal coordinate passed validation, then
/// spade refused it (`TooSmall`: spade takes only 0 or magnitudes >= 2^-142),
/// which the C ABI reports as LEPP_ERR_INTERNAL ("a bug in lepp").
#[test]
fn pslg_with_a_subnormal_coordinate_is_not_an_internal_error() {
    let p = Pslg::from_points(vec![[0.0, 0.0], [1.0, 5.0], [1.11e-321, 0.0]]);
    match Mesh::from_pslg(&p) {
        Ok(m) => m.verify().unwrap(),
        Err(e) => assert!(!is_internal(&e), "{e}"),
    }
}

/// Same cause, other end: coordinates above spade's 2^201 (but below lepp's
/// 1e150) were refused as `TooLarge`, and magnitudes below 2^-142 as
/// `TooSmall`. They are meshed now (scaled by an exact power of two for
/// spade), seeds included. (Below about 1e-150 the mesh builder's exact
/// orientation test underflows and reports zero area: not covered here.)
#[test]
fn pslg_with_large_coordinates_is_meshed() {
    // Powers of two, so that dividing by s gives the unit problem exactly.
    for s in [203, 330, 495, -143, -330, -465].map(|e| 2f64.powi(e)) {
        let pts = vec![
            [0.0, 0.0],
            [4.0 * s, 0.0],
            [4.0 * s, 4.0 * s],
            [0.0, 4.0 * s],
            [s, s],
            [3.0 * s, s],
            [2.0 * s, 3.0 * s],
        ];
        let p = Pslg {
            points: pts,
            segments: vec![[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 4]],
            holes: vec![[2.0 * s, 1.5 * s]],
            regions: vec![Region { point: [0.5 * s, 3.5 * s], id: 7, max_area: 0.0 }],
            ..Pslg::default()
        };
        let m = Mesh::from_pslg(&p).unwrap_or_else(|e| panic!("scale {s:e}: {e}"));
        m.verify().unwrap();
        assert!((0..m.num_triangles() as u32).all(|t| m.triangle_marker(t) == 7), "scale {s:e}");
        // Scaling is exact: the same triangulation as at scale 1, scaled.
        let unit = Mesh::from_pslg(&Pslg {
            points: p.points.iter().map(|q| [q[0] / s, q[1] / s]).collect(),
            holes: vec![[2.0, 1.5]],
            regions: vec![Region { point: [0.5, 3.5], id: 7, max_area: 0.0 }],
            ..p.clone()
        })
        .unwrap();
        let tri = |m: &Mesh| {
            let mut v: Vec<[u32; 3]> = m.triangles().collect();
            v.sort_unstable();
            v
        };
        assert_eq!(tri(&m), tri(&unit), "scale {s:e}");
    }
}

/// A seed far outside the points, after the scaling of huge coordinates would
/// overflow spade's predicates: it is outside the domain.
#[test]
fn pslg_seed_beyond_the_scaled_range_is_outside() {
    let s = 1e-140;
    let p = Pslg { points: vec![[0.0, 0.0], [s, 0.0], [0.0, s]], holes: vec![[1e150, 1e150]], ..Pslg::default() };
    assert_eq!(Mesh::from_pslg(&p).unwrap_err(), PslgError::SeedOutsideDomain { what: "hole", index: 0 });
}

/// Nonzero magnitudes more than 2^342 apart cannot be scaled into spade's
/// range: a coordinate range error naming the smallest, not an internal one.
#[test]
fn pslg_with_too_wide_a_coordinate_range_is_refused_by_validation() {
    let p = Pslg::from_points(vec![[0.0, 0.0], [1.0, 5.0], [1e-300, 0.0]]);
    let e = Mesh::from_pslg(&p).unwrap_err();
    assert!(matches!(e, PslgError::Mesh(lepp::MeshError::CoordinateTooSmall { vertex: 2, axis: 0, .. })), "{e}");
    assert_eq!(
        e.to_string(),
        "point 2: coordinate x = 1e-300 is nonzero but more than 2^342 times smaller than the largest coordinate \
         magnitude 5e0: round it to 0"
    );
}

/// Runs `f` on a thread and fails if it takes longer than `seconds` (a hang
/// found by the fuzzer must fail the test, not stall the suite).
fn within<T: Send + 'static>(seconds: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || tx.send(f()).ok());
    rx.recv_timeout(std::time::Duration::from_secs(seconds))
        .unwrap_or_else(|_| panic!("no result after {seconds} s: hangs"))
}

/// pslg_quality (timeout): quality refinement of the convex hull of 9 points
/// with coordinates about 1e105 (grid points times 2^344), a tiny area bound
/// and the centroid strategy never returned: `pair_centroid` multiplied
/// areas (1e212) by coordinates and overflowed, the infinite/NaN point was
/// inserted, and `lepp_terminal` then walked a cycle through it. Fixed: the
/// weights are normalised first, and non-finite points are never inserted.
#[test]
fn quality_refinement_of_huge_coordinates_with_centroids_terminates() {
    let s = 2f64.powi(344);
    let grid = [[17, 27], [27, 46], [0, 164], [56, 31], [41, 41], [31, 84], [31, 31], [41, 105], [84, 21]];
    let points: Vec<[f64; 2]> = grid.iter().map(|p| [f64::from(p[0]) * s, f64::from(p[1]) * s]).collect();
    let mut m = Mesh::from_pslg(&Pslg { points, convex_hull: true, ..Pslg::default() }).unwrap();
    let first = lepp::QualityParams { min_angle_deg: Some(1e-110), max_new_vertices: Some(32), ..Default::default() };
    m.refine_quality(&first, None, None).unwrap();
    let second = lepp::QualityParams {
        min_angle_deg: Some(1e-110),
        max_area: Some(1e-3 * s * s),
        strategy: lepp::Strategy::Centroid,
        constrained_first: true,
        max_new_vertices: Some(23),
        min_edge_fraction: Some(4e-110),
    };
    let m = within(30, move || {
        m.refine_quality(&second, None, None).unwrap();
        m
    });
    m.verify().unwrap();
}

/// pslg_quality (crash): the convex hull of four points, one of them at about
/// 1e102 and three near the origin, then quality refinement without any
/// criterion (θ = 0, no area bound): the result has a clockwise triangle
/// (`verify`: "triangle 0 [0, 3, 1] is not counter-clockwise"). Nothing was
/// inserted: the exact incircle test overflowed (fourth powers of 1e102) and
/// the initial Lawson flips flipped a non-convex pair. Fixed: the predicates
/// rescale by a power of two out of range (src/predicates.rs).
#[test]
fn quality_refinement_of_a_hull_with_a_far_point_stays_counter_clockwise() {
    let points = vec![[43.0, 10.0], [1.3367103031928166e102, 4.3856655417935764e101], [9.0, 85.0], [85.0, 48.0]];
    let mut m = Mesh::from_pslg(&Pslg::from_points(points)).unwrap();
    m.verify().unwrap();
    let p = lepp::QualityParams {
        min_angle_deg: Some(0.0),
        max_new_vertices: Some(1),
        constrained_first: false,
        ..Default::default()
    };
    let s = m.refine_quality(&p, None, None).unwrap();
    m.verify().unwrap_or_else(|e| panic!("{e}; {s:?}"));
}

/// read_vtk (fuzz): a `.vtu` cut off inside a `<DataArray>` after a final
/// newline reported its error on line 88 of an 87-line file.
#[test]
fn vtu_errors_at_the_end_name_the_last_line() {
    let text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n\
                <Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n<Points>\n<DataArray type=\"Float64\" \
                NumberOfComponents=\"3\" format=\"ascii\">\n0 0 0\n";
    match lepp::formats::read_vtu("cut.vtu", text) {
        Err(lepp::formats::ReadError::Syntax { line, message, .. }) => {
            assert_eq!(line, text.lines().count(), "{message}");
            assert!(message.contains("file ends inside"), "{message}");
        }
        Err(e) => panic!("expected a syntax error, got {e}"),
        Ok(_) => panic!("a truncated file was read"),
    }
}

/// read_vtk (fuzz): a legacy file of two lines was said to fail on line 3.
#[test]
fn vtk_without_a_format_line_fails_on_a_line_it_has() {
    let text = "# vtk DataFile Version 3.0\ntitle\n";
    match lepp::formats::read_vtk("two.vtk", text) {
        Err(lepp::formats::ReadError::Syntax { line, message, .. }) => assert_eq!(line, 2, "{message}"),
        Err(e) => panic!("expected a syntax error, got {e}"),
        Ok(_) => panic!("a file without a format line was read"),
    }
}

/// pslg_quality (fuzz, CI): a hole at (8.5e-305, 8.3e-317) beside points of
/// about 2^-47 reached spade's locate with tiny coordinates, whose predicates
/// underflowed: spade panicked ("Failed to locate position"). Such seeds are
/// now located with lepp's exact predicates: above the triangle (outside),
/// inside it, and on one of its edges.
#[test]
fn a_seed_with_tiny_coordinates_is_located_exactly() {
    let s = 2f64.powi(-51);
    let points = vec![[17.0 * s, -s], [0.0, -s], [0.0, 0.0]];
    let hole = [8.488438625679451e-305, 8.2890456e-317];
    let above = Pslg { points: points.clone(), holes: vec![hole], convex_hull: true, ..Pslg::default() };
    assert_eq!(Mesh::from_pslg(&above).unwrap_err(), lepp::PslgError::SeedOutsideDomain { what: "hole", index: 0 });
    let inside = Pslg {
        points: points.iter().map(|q| [q[0], q[1] + 0.5 * s]).collect(),
        holes: vec![hole],
        convex_hull: true,
        ..Pslg::default()
    };
    assert_eq!(Mesh::from_pslg(&inside).unwrap_err(), lepp::PslgError::EmptyDomain);
    let on_edge = Pslg { points, holes: vec![[0.0, -1e-300]], convex_hull: true, ..Pslg::default() };
    assert_eq!(Mesh::from_pslg(&on_edge).unwrap_err(), lepp::PslgError::SeedOnBoundary { what: "hole", index: 0 });
}

/// pslg_quality and ffi_sequence (the second campaign of issue 18): four
/// points spanning 1e-135 to 5e-50 (one coordinate underflowed to 0 by the
/// placement's 2^-448). The canonical form flipped an edge whose
/// quadrilateral is not convex (the incircle test's sign is not exact when
/// its products underflow), which broke the neighbour links (a debug
/// assertion in the flip; a wrong mesh in release). Flips now need a
/// strictly convex quadrilateral by the exact orientation test.
#[test]
fn canonical_flips_keep_the_mesh_valid_at_underflowing_scales() {
    let s = 2f64.powi(-448);
    let mut p = Pslg::from_points(vec![
        [-122.0 * s, 49.0 * s],
        [7.597801054053627e-304 * s, 3.364245422781439e85 * s],
        [-104.0 * s, 112.0 * s],
        [0.0, 0.0],
    ]);
    p.regions.push(Region { point: [-9.0 * s, -9.0 * s], id: 30, max_area: 29.0 });
    // ffi_sequence's input: a hull of five points at 2^-452.
    let s = 2f64.powi(-452);
    let q = Pslg::from_points(
        [
            [3.95e-322, 3.275873033949236e83],
            [69.0, 81.0],
            [69.0, 9.0],
            [1.02316e-319, 2.672955545174883e24],
            [-17.0, -113.0],
        ]
        .map(|c| [c[0] * s, c[1] * s])
        .to_vec(),
    );
    for input in [&p, &q] {
        for _ in 0..5 {
            match Mesh::from_pslg(input) {
                Ok(m) => m.verify().unwrap(),
                Err(e) => assert!(!is_internal(&e), "{e}"),
            }
        }
    }
}

/// pslg_quality (CI's fixed seed, from the committed corpus): the same
/// underflow one step later. The CDT was valid; `refine_quality`'s Lawson
/// flips (`make_delaunay`) folded a triangle. Every Delaunay flip now needs
/// the strictly convex quadrilateral the canonical form already checked.
#[test]
fn quality_flips_keep_the_mesh_valid_at_underflowing_scales() {
    let s = 2f64.powi(-448);
    let p = Pslg {
        convex_hull: true,
        ..Pslg::from_points(
            [[67.0, 65.0], [0.0, 0.0], [4.692726216657305e-307, 5.261108873799422e83], [-1.0, -1.0]]
                .map(|c| [c[0] * s, c[1] * s])
                .to_vec(),
        )
    };
    for theta in [0.0, 20.0] {
        let Ok(mut m) = Mesh::from_pslg(&p) else { continue };
        m.verify().unwrap();
        let params = lepp::QualityParams { min_angle_deg: Some(theta), ..lepp::QualityParams::default() };
        if m.refine_quality(&params, None, None).is_ok() {
            m.verify().unwrap();
        }
    }
}

/// read_node_ele (fuzz, CI): a `.node` header whose attribute count is
/// `usize::MAX` overflowed `3 + attrs`, the word of the boundary marker (a
/// panic with overflow checks; without them the marker was read from the y
/// word). The marker is now missing from the line, a syntax error.
#[test]
fn a_node_file_with_a_huge_attribute_count_is_refused() {
    let text = format!("3 2 {} 1\n1 0 0 7\n2 1 0 7\n3 0 1 7\n", usize::MAX);
    match lepp::formats::read_node("in.node", &text) {
        Err(lepp::formats::ReadError::Syntax { line, message, .. }) => {
            assert_eq!((line, message.as_str()), (2, "missing boundary marker"));
        }
        Err(e) => panic!("expected a syntax error, got {e}"),
        Ok(n) => panic!("read with markers {:?}", n.markers),
    }
}

/// Same cause: a first vertex numbered `i64::MAX` overflowed `first + k` on
/// the second vertex; it is refused on its own line, as is any first number
/// but 0 or 1. An `.ele` file whose nodes-per-triangle is `usize::MAX`
/// overflowed `1 + per` (the region attribute's word).
#[test]
fn huge_numbers_in_triangle_files_are_refused_where_they_stand() {
    let text = format!("# mesh\n2 2 0 0\n{} 0 0\n0 1 0\n", i64::MAX);
    match lepp::formats::read_node("in.node", &text) {
        Err(lepp::formats::ReadError::Syntax { line, message, .. }) => {
            assert_eq!(line, 3, "{message}");
            assert!(message.contains(&format!("numbered {}, not 0 or 1", i64::MAX)), "{message}");
        }
        Err(e) => panic!("expected a syntax error, got {e}"),
        Ok(_) => panic!("a .node file numbered from i64::MAX was read"),
    }
    let nodes = lepp::formats::read_node("in.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n").unwrap();
    let ele = format!("1 {} 1\n1 1 2 3 4\n", usize::MAX);
    match lepp::formats::read_ele("in.ele", &ele, &nodes) {
        Err(lepp::formats::ReadError::Syntax { line, message, .. }) => {
            assert_eq!((line, message.as_str()), (2, "missing region attribute"));
        }
        Err(e) => panic!("expected a syntax error, got {e}"),
        Ok(_) => panic!("an .ele file with usize::MAX nodes per triangle was read"),
    }
}

/// Same cause in gmsh 2 `.msh`: an element's tag count of `usize::MAX`
/// overflowed `3 + ntags`; it is refused as more tags than the line holds.
#[test]
fn a_msh_element_with_a_huge_tag_count_is_refused() {
    let text = format!(
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n\
         $Elements\n1\n1 2 {} 1 2 3\n$EndElements\n",
        usize::MAX
    );
    match lepp::formats::read_msh("in.msh", &text) {
        Err(lepp::formats::ReadError::Syntax { line, message, .. }) => {
            assert_eq!(line, 12, "{message}");
            assert!(message.contains("tags promised, the line has 3"), "{message}");
        }
        Err(e) => panic!("expected a syntax error, got {e}"),
        Ok(_) => panic!("a .msh element with usize::MAX tags was read"),
    }
}

/// bisection_marks: "coarsening everything did not give the coarsest mesh
/// back". The canonical flips of `Mesh::from_pslg` (cocircular points) left
/// the refinement history marked stale although nothing had been refined
/// yet, so the first coarsen call reset the history to the refined mesh and
/// removed nothing. The fuzz input (a rectangle of points at 2^116 moved by
/// (4.9e10, 4.1e10), which rounds away, plus a far point) and a plain 3 x 3
/// grid of points.
#[test]
fn coarsening_everything_undoes_refinement_of_a_mesh_built_with_canonical_flips() {
    let s = 2f64.powi(116);
    let fuzz: Vec<[f64; 2]> = [[-1.0, -1.0], [-33.0, 120.0], [0.0, -1.0], [-1.0, 0.0], [0.0, 5.357491897273244e-308]]
        .iter()
        .map(|p| [p[0] * s + 49e9, p[1] * s + 41e9])
        .collect();
    let grid: Vec<[f64; 2]> = (0..9).map(|i| [f64::from(i % 3), f64::from(i / 3)]).collect();
    for (what, points) in [("fuzz input", fuzz), ("3 x 3 grid", grid)] {
        let mut m = Mesh::from_pslg(&Pslg::from_points(points)).unwrap();
        let before = m.clone();
        if what == "fuzz input" {
            // Its MarkNear(51, -127, 129): near vertex 0.
            let c = m.vertices()[0];
            m.mark_near([c[0] + 51.0 / 8.0, c[1] - 127.0 / 8.0], 129.0 / 16.0).unwrap();
        } else {
            m.mark_all();
        }
        let r = m.refine();
        assert!(r.is_complete() && r.new_vertices > 0, "{what}: {r:?}");
        m.mark_coarsen_all();
        let st = m.coarsen();
        m.verify().unwrap();
        assert_eq!(st.vertices_removed, r.new_vertices, "{what}: {st:?}");
        assert_eq!(m.vertices(), before.vertices(), "{what}");
        assert_eq!(m.num_triangles(), before.num_triangles(), "{what}");
        for t in 0..m.num_triangles() as u32 {
            assert_eq!(m.triangle(t), before.triangle(t), "{what}: triangle {t}");
            assert_eq!(m.neighbors(t), before.neighbors(t), "{what}: triangle {t}");
            assert_eq!(m.edge_markers(t), before.edge_markers(t), "{what}: triangle {t}");
        }
    }
}

/// read_tet (fuzz): a `.vtu` that is not UTF-8 text was an I/O error with
/// no line; it is a fault of the file, with its line (here `"\n\xab"`:
/// line 2), for triangle and tetrahedral readers alike.
#[test]
fn vtu_that_is_not_utf8_names_its_line() {
    use lepp::formats::{tet::read_tet_vtu, ReadError};
    let e = read_tet_vtu("in", b"\n\xab").unwrap_err();
    assert!(matches!(&e, ReadError::Syntax { line: 2, message, .. } if message.contains("not UTF-8")), "{e}");
}
