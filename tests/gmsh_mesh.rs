//! gmsh `.msh` files (`lepp::formats::gmsh`): the real gmsh 2.2 meshes of
//! `../shared/data/meshes` read, verify and refine (skipped loudly when the
//! folder is absent unless `LEPP_REQUIRE_SHARED=1`); Triangle `.node/.ele` ->
//! lepp -> MSH 4.1 -> lepp and lepp -> MSH 2.2 -> lepp round trips are
//! exact; and Debian's `gmsh` reads what lepp writes (MSH 4.1 and 2.2):
//! `gmsh -0 lepp.msh -o out.msh -format msh22` (lepp's MSH 2.2 without
//! region 0, which gmsh takes for no physical group),
//! then lepp reads gmsh's MSH 2.2 back (skipped loudly when gmsh is missing
//! unless `LEPP_REQUIRE_ALL=1`).

mod common;
#[path = "common/mesh_files.rs"]
mod mesh_files;

use lepp::formats::{read_ele, read_msh, read_node, write_msh, write_msh22, write_node_ele, MshFile};
use lepp::Mesh;
use mesh_files::{assert_same, meshes};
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

fn msh22_text(mesh: &Mesh) -> String {
    let mut out = Vec::new();
    write_msh22(mesh, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

/// A writer: the file's text for a mesh.
type Writer = fn(&Mesh) -> String;

/// The writers, by the version they write.
const WRITERS: [(&str, Writer); 2] = [("4.1", msh_text), ("2.2", msh22_text)];

type Triangles = std::collections::BTreeMap<[u32; 3], i32>;
type Edges = std::collections::BTreeMap<[u32; 2], i32>;

/// Triangles (sorted corners, with region) and marked edges of `m`, its
/// vertex `i` renamed `name[i]`.
fn unordered(m: &Mesh, name: &[u32]) -> (Triangles, Edges) {
    let (mut tris, mut edges) = (Triangles::new(), Edges::new());
    for t in 0..m.num_triangles() as u32 {
        let mut v = m.triangle(t).map(|i| name[i as usize]);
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

/// Same vertices (to 1e-15 relative: gmsh writes 16 significant digits, not
/// the 17 an exact round trip needs; in any order when `any_order`, since
/// gmsh numbers the nodes of an MSH 2.2 file it read entity by entity), same
/// triangles with the same regions and edge markers, in any order.
fn assert_same_unordered(name: &str, a: &Mesh, b: &Mesh, any_order: bool) {
    assert_eq!(a.num_vertices(), b.num_vertices(), "{name}");
    let close = |p: [f64; 2], q: [f64; 2]| (0..2).all(|k| (p[k] - q[k]).abs() <= 1e-15 * p[k].abs().max(1.0));
    // b's vertex i is a's vertex at[i].
    let at: Vec<u32> = if any_order {
        b.vertices()
            .iter()
            .map(|&q| {
                a.vertices().iter().position(|&p| close(p, q)).unwrap_or_else(|| panic!("{name}: {q:?} not in a"))
            })
            .map(|i| i as u32)
            .collect()
    } else {
        (0..b.num_vertices() as u32).collect()
    };
    let mut inexact = 0;
    for (i, q) in b.vertices().iter().enumerate() {
        let p = a.vertices()[at[i] as usize];
        assert!(close(p, *q), "{name}: {p:?} vs {q:?}");
        inexact += (0..2).filter(|&k| p[k].to_bits() != q[k].to_bits()).count();
    }
    let moved = at.iter().enumerate().filter(|&(i, &j)| i as u32 != j).count();
    eprintln!(
        "{name}: {inexact} of {} coordinates differ in the last bits, {moved} vertices renumbered",
        2 * a.num_vertices()
    );
    let identity: Vec<u32> = (0..a.num_vertices() as u32).collect();
    let (ta, ea) = unordered(a, &identity);
    let (tb, eb) = unordered(b, &at);
    assert_eq!(ta, tb, "{name}: triangles or regions differ");
    assert_eq!(ea, eb, "{name}: edge markers differ");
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
        // And the refined mesh round-trips through MSH 4.1 and 2.2.
        for (version, text) in WRITERS {
            let back = read_msh("back.msh", &text(&mesh)).unwrap();
            assert_eq!(back.version, version);
            assert_same(name, &mesh, &back.mesh);
        }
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

/// MSH 2.2 as lepp writes it: the same vertices (bitwise), triangles in
/// the same order, regions and edge markers, and the same file again.
#[test]
fn msh22_round_trip_is_exact() {
    for (name, m) in meshes() {
        let text = msh22_text(&m);
        assert!(text.starts_with("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"), "{name}");
        let once = read_msh("a.msh", &text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(once.version, "2.2");
        assert!(once.skipped.is_empty() && once.unmatched_lines == 0, "{name}");
        assert_same(name, &m, &once.mesh);
        assert_eq!(msh22_text(&once.mesh), text, "{name}");
        // The physical names: one per non-zero marker.
        let regions: std::collections::BTreeSet<i32> =
            (0..m.num_triangles() as u32).map(|t| m.triangle_marker(t)).collect();
        for r in regions.iter().filter(|&&r| r != 0) {
            assert!(text.contains(&format!("\n2 {r} \"region {r}\"\n")), "{name}: region {r}");
        }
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
    for ((name, mut m), (version, text)) in meshes().into_iter().flat_map(|m| WRITERS.map(|w| (m.clone(), w))) {
        if version == "2.2" {
            // MSH 2.2 has no physical group 0: gmsh takes region 0 for "no
            // group" and drops those triangles when it saves a file whose
            // edges have groups (the 4.1 writer gives 0 a group of its own).
            let regions: Vec<i32> = (0..m.num_triangles() as u32).map(|t| m.triangle_marker(t).max(1)).collect();
            m.set_triangle_markers(&regions).unwrap();
        }
        let inp = d.join(format!("{name}.{version}.msh"));
        let out = d.join(format!("{name}.{version}.gmsh22.msh"));
        std::fs::write(&inp, text(&m)).unwrap();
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
        assert_same_unordered(name, &m, &back.mesh, version == "2.2");
        eprintln!(
            "{name}: gmsh read {} vertices, {} triangles of lepp's MSH {version}; its MSH 2.2 reads back the same (triangles reordered)",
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
        assert_same_unordered(name, &v2.mesh, &v4.mesh, false);
    }
    let _ = std::fs::remove_dir_all(&d);
}
