//! The mesh builder from flat arrays (the C ABI's layout) and from
//! triangles, then the marker setters: no panic, every accepted mesh
//! verifies, a rejected call changes nothing, and both builders agree.

#![no_main]

use lepp::Mesh;
use lepp_fuzz::{check, Coord, Snapshot, MAX_POINTS, MAX_TRIANGLES};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    base: i8,
    points: Vec<Coord>,
    /// One odd coordinate count or index count now and then.
    drop_one_xy: bool,
    triangles: Vec<[i8; 3]>,
    drop_one_index: bool,
    edge_markers: Vec<[i8; 3]>,
    triangle_markers: Vec<i8>,
}

fuzz_target!(|input: Input| {
    let pts: Vec<[f64; 2]> = input.points.iter().take(MAX_POINTS).map(|c| c.xy()).collect();
    let mut xy: Vec<f64> = pts.iter().flatten().copied().collect();
    if input.drop_one_xy {
        xy.pop();
    }
    let mut tri: Vec<i32> = input.triangles.iter().take(MAX_TRIANGLES).flat_map(|t| t.map(i32::from)).collect();
    if input.drop_one_index {
        tri.pop();
    }
    // Bases other than 0 and 1 must be refused, not misread.
    let base = match input.base {
        0 | 1 => i32::from(input.base),
        b if b % 16 == 0 => i32::from(b),
        b => i32::from(b.rem_euclid(2)),
    };
    let flat = lepp_fuzz::mesh_from_c(&xy, &tri, base);
    if base != 0 && base != 1 {
        assert!(flat.is_err(), "index base {base} accepted");
        return;
    }
    // The same input through the other builder must give the same verdict.
    let shaped = if !input.drop_one_xy && !input.drop_one_index {
        let corners: Option<Vec<[u32; 3]>> = tri
            .chunks_exact(3)
            .map(|c| {
                let t = [c[0] - base, c[1] - base, c[2] - base];
                t.iter().all(|&i| i >= 0).then(|| t.map(|i| i as u32))
            })
            .collect();
        corners.map(|c| Mesh::from_triangles(pts.clone(), &c))
    } else {
        None
    };
    let mut mesh = match flat {
        Ok(m) => m,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            if let Some(r) = shaped {
                assert!(r.is_err(), "from_triangles accepted what from_flat refused ({e})");
            }
            return;
        }
    };
    check(&mesh, "from_flat");
    if let Some(r) = shaped {
        let other = r.expect("from_triangles refused what from_flat accepted");
        assert_eq!(other.canonical_form(), mesh.canonical_form());
    }
    // Every triangle counter-clockwise with its corners from the input.
    assert_eq!(mesh.num_triangles(), tri.len() / 3);

    let nt = mesh.num_triangles();
    let mut em: Vec<[i32; 3]> = input.edge_markers.iter().take(nt + 1).map(|m| m.map(i32::from)).collect();
    if em.len() == nt + 1 && input.base % 3 == 0 {
        em.pop();
    }
    let before = Snapshot::of(&mesh);
    match mesh.set_edge_markers(&em) {
        Ok(()) => check(&mesh, "set_edge_markers"),
        Err(_) => assert_eq!(Snapshot::of(&mesh), before, "a failed set_edge_markers changed the mesh"),
    }
    let tm: Vec<i32> = input.triangle_markers.iter().take(nt).map(|&m| i32::from(m)).collect();
    let before = Snapshot::of(&mesh);
    match mesh.set_triangle_markers(&tm) {
        Ok(()) => check(&mesh, "set_triangle_markers"),
        Err(_) => assert_eq!(Snapshot::of(&mesh), before, "a failed set_triangle_markers changed the mesh"),
    }
});
