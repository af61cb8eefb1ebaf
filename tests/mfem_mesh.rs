//! MFEM `.mesh` files (`lepp::formats::mfem`): MFEM's own `square-disc.mesh`
//! from `../shared/data/meshes` reads, verifies and refines with its
//! attributes (skipped loudly when the folder is absent unless
//! `LEPP_REQUIRE_SHARED=1`); lepp -> MFEM -> lepp round trips are exact
//! (bit-exact coordinates, same triangles, regions and edge markers) and go
//! through `read_file` / `write_file` by the `.mesh` name; and MFEM itself
//! reads what lepp writes when its Python package is there
//! (`mfem.ser.Mesh`, from `LEPP_MFEM_PYTHON` or `python3`; skipped loudly
//! otherwise).

mod common;
#[path = "common/mesh_files.rs"]
mod mesh_files;

use lepp::formats::{read_file, read_mfem, write_file, write_mfem, SvgColour};
use lepp::Mesh;
use mesh_files::{assert_same, meshes};
use std::io::Write;
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lepp-mfem-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn mfem_text(mesh: &Mesh) -> String {
    let mut out = Vec::new();
    write_mfem(mesh, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

/// `m` with its regions 0 made 1, as the MFEM writer writes them.
fn without_zero_regions(m: &Mesh) -> Mesh {
    let mut m = m.clone();
    let regions: Vec<i32> = (0..m.num_triangles() as u32).map(|t| m.triangle_marker(t).max(1)).collect();
    m.set_triangle_markers(&regions).unwrap();
    m
}

#[test]
fn shared_square_disc_reads_verifies_and_refines() {
    let Some(dir) = common::shared_data("meshes", "MFEM's square-disc.mesh not read") else { return };
    let path = dir.join("square-disc.mesh");
    let f = read_file(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(f.first_triangle, 0);
    assert!(f.notes.is_empty(), "{:?}", f.notes);
    let mut m = f.mesh;
    m.verify().unwrap();
    // The shared data's README: 101 vertices, 154 triangles, 48 boundary
    // segments with 8 boundary attributes, element attribute 1.
    assert_eq!((m.num_vertices(), m.num_triangles()), (101, 154));
    assert!((0..154).all(|t| m.triangle_marker(t) == 1));
    let boundary = m.boundary_edges();
    assert_eq!(boundary.len(), 48);
    let attributes: std::collections::BTreeSet<i32> = boundary.iter().map(|b| b.1).collect();
    assert_eq!(attributes.into_iter().collect::<Vec<_>>(), (1..=8).collect::<Vec<_>>());
    // Refined, the boundary keeps its attributes; and it round-trips.
    m.mark_all();
    m.refine();
    m.verify().unwrap();
    assert!(m.num_triangles() >= 2 * 154);
    let attributes: std::collections::BTreeSet<i32> = m.boundary_edges().iter().map(|b| b.1).collect();
    assert_eq!(attributes.len(), 8);
    let back = read_mfem("back.mesh", &mfem_text(&m)).unwrap();
    assert_same("square-disc refined", &m, &back);
}

#[test]
fn round_trips_are_exact() {
    let d = tmp("round-trip");
    for (name, m) in meshes() {
        // The generated meshes mark every boundary edge (10, 11, 12); "key"
        // has region 0, which MFEM cannot hold (written as 1).
        let want = without_zero_regions(&m);
        let text = mfem_text(&m);
        let once = read_mfem("a.mesh", &text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_same(name, &want, &once);
        assert_eq!(mfem_text(&once), text, "{name}: the same file again");
        // By file name, as the CLI, the C ABI and Python write and read.
        let path = d.join(format!("{name}.mesh"));
        assert_eq!(write_file(&m, &path, SvgColour::MinAngle).unwrap(), std::slice::from_ref(&path));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), text, "{name}");
        assert_same(name, &want, &read_file(&path).unwrap().mesh);
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// An interior edge with a marker is written as a boundary element too and
/// reads back on both sides.
#[test]
fn interior_marked_edges_round_trip() {
    let mut m =
        Mesh::from_triangles(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], &[[0, 1, 2], [0, 2, 3]]).unwrap();
    m.set_edge_markers_by_vertices(&[([0, 2], 9), ([0, 1], 5), ([1, 2], 5), ([2, 3], 6), ([3, 0], 6)]).unwrap();
    m.set_triangle_markers(&[2, 7]).unwrap();
    m.mark_all();
    m.refine();
    let text = mfem_text(&m);
    assert!(text.contains("\nboundary\n"));
    let back = read_mfem("i.mesh", &text).unwrap();
    assert_same("interior", &m, &back);
}

/// A Python that has MFEM's package: `LEPP_MFEM_PYTHON` or `python3`.
fn mfem_python() -> Option<String> {
    let python = std::env::var("LEPP_MFEM_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&python).args(["-c", "import mfem.ser"]).output().map(|o| o.status.success());
    ok.unwrap_or(false).then_some(python)
}

#[test]
fn mfem_reads_what_lepp_writes() {
    let Some(python) = mfem_python() else {
        let _ = writeln!(
            std::io::stderr(),
            "\n*** SKIPPED: no Python with MFEM's package (pip install mfem; LEPP_MFEM_PYTHON=path/to/python); \
             MFEM reading lepp's .mesh not checked ***\n"
        );
        return;
    };
    let d = tmp("mfem");
    for (name, m) in meshes() {
        let path = d.join(format!("{name}.mesh"));
        std::fs::write(&path, mfem_text(&m)).unwrap();
        let script = "import sys, mfem.ser as mfem\nm = mfem.Mesh(sys.argv[1])\n\
                      print(m.Dimension(), m.GetNV(), m.GetNE(), m.GetNBE(), sorted(set(m.attributes.ToList())), \
                      sorted(set(m.bdr_attributes.ToList())))";
        let o = Command::new(&python).args(["-c", script]).arg(&path).output().unwrap();
        let out = String::from_utf8_lossy(&o.stdout).trim().to_string();
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        let regions: std::collections::BTreeSet<i32> =
            (0..m.num_triangles() as u32).map(|t| m.triangle_marker(t).max(1)).collect();
        let edges: std::collections::BTreeSet<i32> = m.boundary_edges().iter().map(|b| b.1.max(1)).collect();
        let want = format!(
            "2 {} {} {} {:?} {:?}",
            m.num_vertices(),
            m.num_triangles(),
            m.boundary_edges().len(),
            regions.into_iter().collect::<Vec<_>>(),
            edges.into_iter().collect::<Vec<_>>()
        );
        assert_eq!(out, want, "{name}: MFEM read (dim, vertices, elements, boundary, attributes, boundary attributes)");
        eprintln!("{name}: MFEM read {out}");
    }
    let _ = std::fs::remove_dir_all(&d);
}
