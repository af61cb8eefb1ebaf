//! Conformance runs of Lepp-Bisection on the real meshes of `../shared/data`
//! (Triangle .node/.ele). Skips loudly when the folder is absent (a user's
//! clone); CI sets LEPP_REQUIRE_SHARED=1 so a missing folder fails there.

mod common;

use lepp::formats::{read_ele, read_node};
use lepp::generate::Rng;
use lepp::geometry::min_angle;
use lepp::Mesh;
use std::path::PathBuf;

fn data_dir() -> Option<PathBuf> {
    common::shared_data("meshes", "conformance runs on real meshes not done")
}

fn load(dir: &std::path::Path, stem: &str) -> Mesh {
    let read = |ext: &str| std::fs::read_to_string(dir.join(format!("{stem}.{ext}"))).unwrap();
    let nodes = read_node(stem, &read("node")).unwrap();
    read_ele(stem, &read("ele"), &nodes).unwrap_or_else(|e| panic!("{stem}: {e}"))
}

fn smallest_angle(m: &Mesh) -> f64 {
    (0..m.num_triangles() as u32).map(|t| min_angle(&m.points(t))).fold(f64::INFINITY, f64::min)
}

#[test]
fn real_meshes_refine_conformingly_and_order_independently() {
    let Some(dir) = data_dir() else { return };
    let stems = ["box.4", "double_hex.2", "ell", "greenland", "la.1", "square_circle_hole.1"];
    for stem in stems {
        let base = load(&dir, stem);
        base.verify().unwrap();
        let alpha0 = smallest_angle(&base);
        let mut rng = Rng::new(7);
        // Local: 10 % random targets, in two different orders.
        let targets = rng.sample(base.num_triangles(), base.num_triangles() / 10 + 1);
        let mut shuffled = targets.clone();
        rng.shuffle(&mut shuffled);
        let mut a = base.clone();
        let mut b = base.clone();
        a.mark(&targets).unwrap();
        b.mark(&shuffled).unwrap();
        let sa = a.refine();
        b.refine();
        a.verify().unwrap();
        assert_eq!(a.canonical_form(), b.canonical_form(), "{stem}: order of the marks changed the mesh");
        // Then two global rounds and a point-focused one.
        for _ in 0..2 {
            a.mark_all();
            a.refine();
            a.verify().unwrap();
        }
        let p = a.vertices()[0];
        for _ in 0..5 {
            a.mark_near(p, 0.0).unwrap();
            a.refine();
            a.verify().unwrap();
        }
        let alpha = smallest_angle(&a);
        assert!(alpha >= 0.5 * alpha0 * (1.0 - 1e-12), "{stem}: {alpha} < {alpha0}/2");
        eprintln!(
            "{stem}: {} -> {} triangles, first call Avg Lepp* {:.2}, min angle {:.2}° -> {:.2}°",
            base.num_triangles(),
            a.num_triangles(),
            sa.avg_lepp_star,
            alpha0.to_degrees(),
            alpha.to_degrees()
        );
    }
}
