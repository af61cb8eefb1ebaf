//! What the tests of the mesh file formats share (gmsh, MFEM): meshes with
//! regions and edge markers, and an exact comparison.

use lepp::generate;
use lepp::{Mesh, QualityParams};

/// Same vertices (bitwise), triangles, regions and edge markers.
pub fn assert_same(name: &str, a: &Mesh, b: &Mesh) {
    assert_eq!(a.num_vertices(), b.num_vertices(), "{name}");
    assert_eq!(a.num_triangles(), b.num_triangles(), "{name}");
    for (p, q) in a.vertices().iter().zip(b.vertices()) {
        assert_eq!([p[0].to_bits(), p[1].to_bits()], [q[0].to_bits(), q[1].to_bits()], "{name}");
    }
    for t in 0..a.num_triangles() as u32 {
        assert_eq!(a.triangle(t), b.triangle(t), "{name}: triangle {t}");
        assert_eq!(a.triangle_marker(t), b.triangle_marker(t), "{name}: region of {t}");
        assert_eq!(a.edge_markers(t), b.edge_markers(t), "{name}: edge markers of {t}");
    }
}

/// Quality meshes of generated PSLGs, with regions and edge markers.
pub fn meshes() -> Vec<(&'static str, Mesh)> {
    let mut out = Vec::new();
    for (name, pslg) in [
        ("comb_4", generate::pslg_comb(4, 1.5)),
        ("square_with_holes_2x2", generate::pslg_square_with_holes(2)),
        ("key", generate::pslg_key()),
    ] {
        let mut m = Mesh::from_pslg(&pslg).unwrap();
        let s = m
            .refine_quality(&QualityParams { min_angle_deg: Some(25.0), ..QualityParams::default() }, None, None)
            .unwrap();
        assert!(s.is_complete(), "{name}");
        // Regions and markers that are not all the same (key: region 0, as
        // from a .poly without regions).
        if name != "key" {
            let regions: Vec<i32> =
                (0..m.num_triangles() as u32).map(|t| 1 + (m.points(t)[0][0] > 0.5) as i32).collect();
            m.set_triangle_markers(&regions).unwrap();
        }
        let markers: Vec<[i32; 3]> = (0..m.num_triangles() as u32)
            .map(|t| {
                let n = m.neighbors(t);
                let mk = m.edge_markers(t);
                std::array::from_fn(|i| if n[i] == lepp::NONE { 10 + (mk[i] != 0) as i32 + i as i32 % 2 } else { 0 })
            })
            .collect();
        m.set_edge_markers(&markers).unwrap();
        out.push((name, m));
    }
    out
}
