//! gmsh `.msh` files (`lepp::formats::gmsh`): the real gmsh 2.2 meshes of
//! `../shared/data/meshes` read, verify and refine (skipped loudly when the
//! folder is absent unless `LEPP_REQUIRE_SHARED=1`); Triangle `.node/.ele` ->
//! lepp -> MSH 4.1 -> lepp round trips are exact; and Debian's `gmsh` reads
//! what lepp writes: `gmsh -0 lepp.msh -o out.msh -format msh22`,
//! then lepp reads gmsh's MSH 2.2 back (skipped loudly when gmsh is missing
//! unless `LEPP_REQUIRE_ALL=1`).

mod common;

use lepp::formats::{read_ele, read_msh, read_node, write_msh, write_node_ele, MshFile};
use lepp::generate;
use lepp::{Mesh, QualityParams};
use std::io::Write;
use std::path::PathBuf;
use std::process::Command;

fn data_dir() -> Option<PathBuf> {
    common::shared_data("meshes", "gmsh .msh meshes not read")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lepp-gmsh-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn msh_text(mesh: &Mesh) -> String {
    let mut out = Vec::new();
    write_msh(mesh, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

/// Same vertices (bitwise), triangles, regions and edge markers.
fn assert_same(name: &str, a: &Mesh, b: &Mesh) {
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

type Triangles = std::collections::BTreeMap<[u32; 3], i32>;
type Edges = std::collections::BTreeMap<[u32; 2], i32>;

/// Triangles (sorted corners, with region) and marked edges of `m`.
fn unordered(m: &Mesh) -> (Triangles, Edges) {
    let (mut tris, mut edges) = (Triangles::new(), Edges::new());
    for t in 0..m.num_triangles() as u32 {
        let mut v = m.triangle(t);
        let mk = m.edge_markers(t);
        for i in 0..3 {
            let (a, b) = (v[(i + 1) % 3], v[(i + 2) % 3]);
            if mk[i] != 0 {
                edges.insert([a.min(b), a.max(b)], mk[i]);
            }
        }
        v.sort();
        tris.insert(v, m.triangle_marker(t));
    }
    (tris, edges)
}

/// Same vertices (same order; to 1e-15 relative: gmsh writes 16 significant
/// digits, not the 17 an exact round trip needs), same triangles with the
/// same regions and edge markers, in any order.
fn assert_same_unordered(name: &str, a: &Mesh, b: &Mesh) {
    assert_eq!(a.num_vertices(), b.num_vertices(), "{name}");
    let mut inexact = 0;
    for (p, q) in a.vertices().iter().zip(b.vertices()) {
        for k in 0..2 {
            assert!((p[k] - q[k]).abs() <= 1e-15 * p[k].abs().max(1.0), "{name}: {p:?} vs {q:?}");
            inexact += (p[k].to_bits() != q[k].to_bits()) as usize;
        }
    }
    eprintln!("{name}: {inexact} of {} coordinates differ in the last bits", 2 * a.num_vertices());
    let (ta, ea) = unordered(a);
    let (tb, eb) = unordered(b);
    assert_eq!(ta, tb, "{name}: triangles or regions differ");
    assert_eq!(ea, eb, "{name}: edge markers differ");
}

/// Quality meshes of generated PSLGs, with regions and edge markers.
fn meshes() -> Vec<(&'static str, Mesh)> {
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

#[test]
fn shared_gmsh22_meshes_read_verify_and_refine() {
    let Some(dir) = data_dir() else { return };
    for name in ["ell_2d.msh", "cylinder_2d.msh", "channel_neck_2d.msh"] {
        let path = dir.join(name);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let MshFile { mut mesh, version, skipped, unmatched_lines } =
            read_msh(name, &text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(version, "2.2", "{name}");
        assert_eq!(unmatched_lines, 0, "{name}");
        assert!(mesh.num_triangles() > 0, "{name}");
        mesh.verify().unwrap_or_else(|e| panic!("{name}: {e}"));
        eprintln!("{name}: {} vertices, {} triangles, skipped {skipped:?}", mesh.num_vertices(), mesh.num_triangles());
        let before = mesh.num_triangles();
        let angle = lepp::quality::mesh_quality(&mesh).min_angle.min;
        mesh.mark_all();
        mesh.refine();
        mesh.mark_near(mesh.vertices()[0], 0.1).unwrap();
        mesh.refine();
        mesh.verify().unwrap_or_else(|e| panic!("{name} refined: {e}"));
        assert!(mesh.num_triangles() >= 2 * before, "{name}");
        let after = lepp::quality::mesh_quality(&mesh).min_angle.min;
        assert!(after >= angle / 2.0 - 1e-9, "{name}: {angle} -> {after}");
        // And the refined mesh round-trips through MSH 4.1.
        let back = read_msh("back.msh", &msh_text(&mesh)).unwrap();
        assert_same(name, &mesh, &back.mesh);
    }
}

#[test]
fn node_ele_to_msh4_round_trip_is_exact() {
    for (name, m) in meshes() {
        let (mut node, mut ele) = (Vec::new(), Vec::new());
        write_node_ele(&m, &mut node, &mut ele).unwrap();
        let nodes = read_node("n", std::str::from_utf8(&node).unwrap()).unwrap();
        let from_triangle = read_ele("e", std::str::from_utf8(&ele).unwrap(), &nodes).unwrap();
        // .node/.ele keep vertices, triangles and regions; edge markers are not in them.
        let msh = read_msh("a.msh", &msh_text(&from_triangle)).unwrap();
        assert_same(name, &from_triangle, &msh.mesh);
        // The marked mesh through MSH 4.1 and back, twice: identical.
        let once = read_msh("b.msh", &msh_text(&m)).unwrap();
        assert_same(name, &m, &once.mesh);
        assert_eq!(msh_text(&once.mesh), msh_text(&m), "{name}");
        assert!(once.skipped.is_empty() && once.unmatched_lines == 0, "{name}");
        // And back to .node/.ele: the same files.
        let (mut node2, mut ele2) = (Vec::new(), Vec::new());
        write_node_ele(&once.mesh, &mut node2, &mut ele2).unwrap();
        assert_eq!((node2, ele2), (node.clone(), ele.clone()), "{name}");
        once.mesh.verify().unwrap();
    }
}

fn gmsh_available() -> bool {
    Command::new("gmsh").arg("--version").output().map(|o| o.status.success()).unwrap_or(false)
}

#[test]
fn gmsh_reads_what_lepp_writes() {
    if !gmsh_available() {
        if std::env::var("LEPP_REQUIRE_ALL").as_deref() == Ok("1") {
            panic!("LEPP_REQUIRE_ALL=1 but gmsh is not installed (apt-get install gmsh)");
        }
        let _ = writeln!(
            std::io::stderr(),
            "\n*** SKIPPED: gmsh not installed; gmsh reading lepp's .msh not checked ***\n"
        );
        return;
    }
    let d = tmp("readback");
    for (name, m) in meshes() {
        let inp = d.join(format!("{name}.msh"));
        let out = d.join(format!("{name}.gmsh22.msh"));
        std::fs::write(&inp, msh_text(&m)).unwrap();
        let o =
            Command::new("gmsh").arg("-0").arg(&inp).arg("-o").arg(&out).args(["-format", "msh22"]).output().unwrap();
        let log = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{name}: gmsh failed:\n{log}");
        assert!(!log.contains("Error"), "{name}: gmsh reported errors:\n{log}");
        let text = std::fs::read_to_string(&out).unwrap_or_else(|e| panic!("{name}: {e}\n{log}"));
        let back = read_msh(&out.display().to_string(), &text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.version, "2.2");
        back.mesh.verify().unwrap();
        assert_eq!(back.mesh.num_vertices(), m.num_vertices(), "{name}");
        assert_eq!(back.mesh.num_triangles(), m.num_triangles(), "{name}");
        assert_eq!(back.unmatched_lines, 0, "{name}");
        assert_same_unordered(name, &m, &back.mesh);
        eprintln!(
            "{name}: gmsh read {} vertices, {} triangles; its MSH 2.2 reads back the same (triangles reordered)",
            m.num_vertices(),
            m.num_triangles()
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn gmsh_written_msh41_reads_like_its_msh22() {
    if !gmsh_available() {
        if std::env::var("LEPP_REQUIRE_ALL").as_deref() == Ok("1") {
            panic!("LEPP_REQUIRE_ALL=1 but gmsh is not installed (apt-get install gmsh)");
        }
        let _ = writeln!(std::io::stderr(), "\n*** SKIPPED: gmsh not installed; gmsh's own MSH 4.1 not read ***\n");
        return;
    }
    let Some(dir) = data_dir() else { return };
    let d = tmp("msh41");
    for name in ["ell_2d.msh", "cylinder_2d.msh", "channel_neck_2d.msh"] {
        let out = d.join(name);
        let o = Command::new("gmsh")
            .arg("-0")
            .arg(dir.join(name))
            .arg("-o")
            .arg(&out)
            .args(["-format", "msh41"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stdout));
        let v2 = read_msh(name, &std::fs::read_to_string(dir.join(name)).unwrap()).unwrap();
        let v4 = read_msh(name, &std::fs::read_to_string(&out).unwrap()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(v4.version, "4.1");
        assert_eq!(v4.skipped, v2.skipped, "{name}");
        v4.mesh.verify().unwrap();
        assert_same_unordered(name, &v2.mesh, &v4.mesh);
    }
    let _ = std::fs::remove_dir_all(&d);
}
