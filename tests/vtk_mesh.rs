//! lepp's legacy VTK export (`lepp::formats::write_vtk`) read back by a real VTK
//! (Debian's python3-vtk9, through `tests/vtk_mesh.py`): refined
//! Lepp-Delaunay meshes of several PSLGs (and one further refined by
//! Lepp-Bisection) are written, read with `vtkPolyDataReader`, and measured by
//! `vtkMeshQuality` (MinAngle, MaxAngle, AspectRatio, RadiusRatio per
//! triangle and its mesh summary). lepp's own per-triangle values
//! (`quality::triangle_quality`) and mesh summary (`quality::mesh_quality`)
//! must agree to 1e-9 (degrees for angles, relative otherwise), and the cell
//! data VTK reads back (region, parent, the four measures) must be exactly
//! what lepp wrote.
//!
//! Without python3-vtk9 the test prints "SKIPPED" (uncaptured) and passes,
//! unless `LEPP_REQUIRE_VTK=1`. Run with `--nocapture` to see the measured
//! discrepancies.

use lepp::formats::write_vtk;
use lepp::generate;
use lepp::quality::{mesh_quality, triangle_quality, Summary};
use lepp::{Mesh, Pslg, QualityParams, Strategy};
use std::io::Write;
use std::process::Command;

const PYTHON: &str = "/usr/bin/python3";
const NAMES: [&str; 4] = ["MinAngle", "MaxAngle", "AspectRatio", "RadiusRatio"];
const TOLERANCE: f64 = 1e-9;

fn vtk_available() -> bool {
    Command::new(PYTHON)
        .args(["-c", "import vtkmodules.vtkFiltersVerdict, vtkmodules.vtkIOLegacy"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The meshes: Lepp-Delaunay at 30° (25° with area bounds, and the centroid
/// strategy once) of generated PSLGs; one then refined by Lepp-Bisection so
/// that the parents are not all the identity.
fn meshes() -> Vec<(String, Mesh)> {
    let refine = |name: &str, pslg: Pslg, theta: f64, max_area: f64, strategy: Strategy| {
        let mut m = Mesh::from_pslg(&pslg).unwrap_or_else(|e| panic!("{name}: {e}"));
        let p = QualityParams {
            min_angle_deg: Some(theta),
            max_area: Some(max_area).filter(|&a| a > 0.0),
            strategy,
            ..QualityParams::default()
        };
        let s = m.refine_quality(&p, None, None).unwrap();
        assert!(s.is_complete(), "{name}: {s:?}");
        (name.to_string(), m)
    };
    let mut out = vec![
        refine("square_with_holes_3x3", generate::pslg_square_with_holes(3), 30.0, 0.0, Strategy::Improved),
        refine("comb_4", generate::pslg_comb(4, 1.5), 30.0, 0.01, Strategy::Improved),
        refine("star_6_45deg", generate::pslg_star(6, 45.0), 30.0, 0.0, Strategy::Centroid),
        refine("annulus_d100", generate::pslg_annulus(100.0), 25.0, 0.0, Strategy::Original),
        refine("key", generate::pslg_key(), 30.0, 0.0, Strategy::Improved),
        refine("guitar", generate::pslg_guitar(), 25.0, 0.005, Strategy::Improved),
    ];
    let (name, mut m) = refine("slit_bisected", generate::pslg_slit(0.05), 30.0, 0.0, Strategy::Improved);
    m.mark_near([0.5, 0.5], 0.1).unwrap();
    m.refine();
    out.push((name, m));
    out
}

/// Absolute for the angles (degrees), relative otherwise.
fn discrepancy(measure: usize, lepp: f64, vtk: f64) -> f64 {
    if measure < 2 {
        (lepp - vtk).abs()
    } else {
        (lepp - vtk).abs() / lepp.abs().max(vtk.abs()).max(f64::MIN_POSITIVE)
    }
}

#[test]
fn vtk_reads_lepp_meshes_and_agrees_on_quality() {
    if !vtk_available() {
        if std::env::var("LEPP_REQUIRE_VTK").as_deref() == Ok("1") {
            panic!("LEPP_REQUIRE_VTK=1 but {PYTHON} cannot import vtk (apt-get install python3-vtk9)");
        }
        let _ = writeln!(
            std::io::stderr(),
            "\n*** SKIPPED: python3-vtk9 not installed ({PYTHON} cannot import vtk); VTK mesh check not run ***\n"
        );
        return;
    }
    let meshes = meshes();
    let dir = std::env::temp_dir().join(format!("lepp_vtk_mesh_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut paths = Vec::new();
    for (name, m) in &meshes {
        let path = dir.join(format!("{name}.vtk"));
        let mut f = std::fs::File::create(&path).unwrap();
        write_vtk(m, &mut f).unwrap();
        paths.push(path);
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vtk_mesh.py");
    let out = Command::new(PYTHON).arg(script).args(&paths).output().expect("run python");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(out.status.success(), "vtk_mesh.py failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();

    let mut worst_cell = [0.0f64; 4];
    let mut worst_summary = [0.0f64; 4];
    let mut cells = 0;
    let mut failures = Vec::new();
    for (name, m) in &meshes {
        let head: Vec<usize> =
            lines.next().unwrap().strip_prefix("mesh ").unwrap().split(' ').map(|w| w.parse().unwrap()).collect();
        assert_eq!(head, [m.num_vertices(), m.num_triangles()], "{name}: counts as VTK read them");
        for t in 0..m.num_triangles() as u32 {
            let v: Vec<f64> = lines.next().unwrap().split(' ').map(|w| w.parse().unwrap()).collect();
            let q = triangle_quality(&m.points(t));
            let lepp = [q.min_angle, q.max_angle, q.aspect_ratio, q.radius_ratio];
            for k in 0..4 {
                let d = discrepancy(k, lepp[k], v[k]);
                worst_cell[k] = worst_cell[k].max(d);
                if d.is_nan() || d > TOLERANCE {
                    failures.push(format!("{name}, triangle {t}, {}: lepp {} vtk {}", NAMES[k], lepp[k], v[k]));
                }
                // The cell data as VTK read it back: exactly what lepp wrote.
                if v[6 + k] != lepp[k] {
                    failures.push(format!("{name}, triangle {t}: cell array {} read back as {}", NAMES[k], v[6 + k]));
                }
            }
            assert_eq!(v[4], f64::from(m.triangle_marker(t)), "{name}: region of triangle {t}");
            assert_eq!(v[5], f64::from(m.triangle_parent(t)), "{name}: parent of triangle {t}");
            cells += 1;
        }
        let mq = mesh_quality(m);
        let summaries: [&Summary; 4] = [&mq.min_angle, &mq.max_angle, &mq.aspect_ratio, &mq.radius_ratio];
        for (k, s) in summaries.iter().enumerate() {
            let w: Vec<&str> = lines.next().unwrap().split(' ').collect();
            assert_eq!((w[0], w[1]), ("summary", NAMES[k]));
            let vtk: Vec<f64> = w[2..].iter().map(|x| x.parse().unwrap()).collect();
            for (l, v) in [s.min, s.mean, s.max].into_iter().zip(vtk) {
                let d = discrepancy(k, l, v);
                worst_summary[k] = worst_summary[k].max(d);
                if d.is_nan() || d > TOLERANCE {
                    failures.push(format!("{name}: summary {}: lepp {l} vtk {v}", NAMES[k]));
                }
            }
        }
    }
    eprintln!(
        "vtk_mesh: {} meshes, {cells} triangles written, read back by vtkPolyDataReader and measured",
        meshes.len()
    );
    for k in 0..4 {
        let kind = if k < 2 { "abs deg" } else { "rel" };
        eprintln!(
            "  {:12} max discrepancy per triangle {:.3e}, of the mesh summary (min/mean/max) {:.3e} ({kind})",
            NAMES[k], worst_cell[k], worst_summary[k]
        );
    }
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
}
