//! Tetrahedral mesh files (`lepp::formats::tet`) against the tools that
//! make and read them: meshes gmsh makes from `tests/data/tet/*.geo` (a
//! ball, a box with a spherical hole, Fichera's corner) read in MSH 4.1 and
//! 2.2, with their volumes, regions and face markers; lepp's `.msh` read
//! back by gmsh; lepp's `.vtu` (ASCII, base64, zlib) and legacy `.vtk` read
//! back by VTK (Debian's python3-vtk9, through `tests/tet_formats.py`), with
//! the same points bit for bit, cells, regions and fields; and the `.vtu`
//! files VTK writes (inline, appended raw) read by lepp.
//!
//! Without gmsh or VTK the tests print "SKIPPED" (uncaptured) and pass,
//! unless `LEPP_REQUIRE_ALL=1` (or `LEPP_REQUIRE_GMSH=1`, `LEPP_REQUIRE_VTK=1`).

use lepp::formats::{holds_tetrahedra, read_tet_file, write_tet_file, TetFields, TetFile, VtkEncoding, WriteOptions};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

const PYTHON: &str = "/usr/bin/python3";

/// Whether `tool` works; if not, a loud skip, or a panic when required.
fn available(tool: &str, works: bool, require: &str) -> bool {
    if works {
        return true;
    }
    let required = |v: &str| std::env::var(v).as_deref() == Ok("1");
    if required("LEPP_REQUIRE_ALL") || required(require) {
        panic!("{require} or LEPP_REQUIRE_ALL is set but {tool} is not available");
    }
    eprintln!("SKIPPED: {tool} is not available (set {require}=1 to require it)");
    false
}

fn gmsh_available() -> bool {
    let works = Command::new("gmsh").arg("--version").output().is_ok_and(|o| o.status.success());
    available("gmsh (apt-get install gmsh)", works, "LEPP_REQUIRE_GMSH")
}

fn vtk_available() -> bool {
    let import = "import vtkmodules.vtkIOXML, vtkmodules.vtkIOLegacy";
    let works = Command::new(PYTHON).args(["-c", import]).output().is_ok_and(|o| o.status.success());
    available("python3-vtk9", works, "LEPP_REQUIRE_VTK")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lepp-tet-formats-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs gmsh with `args`, which must succeed.
fn gmsh(args: &[&str]) {
    let o = Command::new("gmsh").args(args).output().expect("run gmsh");
    assert!(o.status.success(), "gmsh {args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

/// The mesh gmsh makes of `tests/data/tet/<name>.geo`, as MSH 4.1, in `dir`.
fn mesh_geo(dir: &Path, name: &str) -> PathBuf {
    let geo = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/tet/{name}.geo"));
    let msh = dir.join(format!("{name}.msh"));
    gmsh(&["-3", geo.to_str().unwrap(), "-o", msh.to_str().unwrap(), "-format", "msh41"]);
    msh
}

fn volume(m: &TetFile, t: usize) -> f64 {
    let [a, b, c, d] = m.tetrahedra[t].map(|v| m.points[v as usize]);
    let e = |p: [f64; 3]| [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let (u, v, w) = (e(b), e(c), e(d));
    (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0
}

fn markers(m: &TetFile) -> BTreeSet<i32> {
    m.faces.iter().map(|f| f.1).collect()
}

/// gmsh's meshes: positive tetrahedra filling the domain, the physical
/// volume as the region, the physical surfaces as face markers on the
/// right surfaces; the MSH 2.2 gmsh writes of the same mesh reads the same.
#[test]
fn gmsh_meshes_read() {
    if !gmsh_available() {
        return;
    }
    let dir = temp("geo");
    let hole = 4.0 / 3.0 * std::f64::consts::PI * 0.125;
    let cases = [
        ("ball", 4.0 / 3.0 * std::f64::consts::PI, 3, vec![7]),
        ("box_hole", 8.0 - hole, 1, vec![2, 5]),
        ("fichera", 0.875, 4, vec![]),
    ];
    for (name, exact, region, faces) in cases {
        let msh = mesh_geo(&dir, name);
        assert!(holds_tetrahedra(&msh).unwrap(), "{name}");
        let m = read_tet_file(&msh).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(m.tetrahedra.len() > 100, "{name}: {} tetrahedra", m.tetrahedra.len());
        assert!(m.regions.iter().all(|&r| r == region), "{name}");
        assert_eq!(markers(&m), faces.into_iter().collect(), "{name}");
        let total: f64 = (0..m.tetrahedra.len()).map(|t| volume(&m, t)).sum();
        assert!((0..m.tetrahedra.len()).all(|t| volume(&m, t) > 0.0), "{name}: a tetrahedron is not positive");
        // Polyhedral approximations of curved domains: within 5 %.
        assert!((total - exact).abs() < 0.05 * exact, "{name}: volume {total}, expected about {exact}");
        if name == "box_hole" {
            let on_hole = |f: &([u32; 3], i32)| {
                f.0.iter().all(|&v| (m.points[v as usize].iter().map(|x| x * x).sum::<f64>().sqrt() - 0.5).abs() < 1e-6)
            };
            assert!(m.faces.iter().all(|f| (f.1 == 5) == on_hole(f)), "marker 5 is the spherical hole");
        }
        assert!(m.notes.iter().all(|n| n.contains("element type 15") || n.contains("element type 1")), "{:?}", m.notes);
        let msh22 = dir.join(format!("{name}-22.msh"));
        gmsh(&[msh.to_str().unwrap(), "-0", "-o", msh22.to_str().unwrap(), "-format", "msh22"]);
        let m22 = read_tet_file(&msh22).unwrap_or_else(|e| panic!("{name} (MSH 2.2): {e}"));
        assert_eq!((m22.tetrahedra, m22.regions, m22.faces), (m.tetrahedra, m.regions, m.faces), "{name}");
    }
    std::fs::remove_dir_all(dir).ok();
}

/// Cells by their rounded corners, with their regions or markers.
type Cells = BTreeSet<(Vec<[i64; 3]>, i32)>;

/// The tetrahedra of `m` as sets of their points' coordinates, with their
/// regions, and the faces likewise: what must survive a rewrite by gmsh
/// whatever numbering it gives (coordinates to 1e-15 relative, as gmsh
/// writes 16 digits).
fn shape(m: &TetFile) -> (Cells, Cells) {
    let key = |v: &[u32]| {
        let mut k: Vec<[i64; 3]> = v.iter().map(|&i| m.points[i as usize].map(|x| (x * 1e12).round() as i64)).collect();
        k.sort();
        k
    };
    let tets = m.tetrahedra.iter().zip(&m.regions).map(|(t, &r)| (key(t), r)).collect();
    let faces = m.faces.iter().map(|(f, r)| (key(f), *r)).collect();
    (tets, faces)
}

/// lepp's `.msh` of each of gmsh's meshes, read and rewritten by gmsh: the
/// same tetrahedra, regions, faces and markers.
#[test]
fn gmsh_reads_lepp_msh() {
    if !gmsh_available() {
        return;
    }
    let dir = temp("msh");
    for name in ["ball", "box_hole", "fichera"] {
        let m = read_tet_file(&mesh_geo(&dir, name)).unwrap();
        let ours = dir.join(format!("{name}-lepp.msh"));
        write_tet_file(&m, &TetFields::default(), &ours, &WriteOptions::default()).unwrap();
        assert_eq!(read_tet_file(&ours).unwrap().points, m.points, "{name}: bit-exact");
        let again = dir.join(format!("{name}-gmsh.msh"));
        gmsh(&[ours.to_str().unwrap(), "-0", "-o", again.to_str().unwrap(), "-format", "msh41"]);
        let back = read_tet_file(&again).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(shape(&back), shape(&m), "{name}");
    }
    std::fs::remove_dir_all(dir).ok();
}

/// A box of `n`^3 cubes, each cut into Kuhn's six tetrahedra, coordinates
/// that no short decimal gives, regions by octant, the bottom faces marked 9.
fn kuhn_box(n: u32) -> TetFile {
    let id = |i: u32, j: u32, k: u32| i + (n + 1) * (j + (n + 1) * k);
    let mut m = TetFile::default();
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                m.points.push([f64::from(i) / 3.0, f64::from(j) * 0.1, f64::from(k) / 7.0 + 1e-9]);
            }
        }
    }
    for (i, j, k) in (0..n).flat_map(|k| (0..n).flat_map(move |j| (0..n).map(move |i| (i, j, k)))) {
        let corner = |b: u32| id(i + (b & 1), j + ((b >> 1) & 1), k + (b >> 2));
        for a in [1u32, 2, 4] {
            for b in [1u32, 2, 4].into_iter().filter(|&b| b != a) {
                m.tetrahedra.push([0, a, a | b, 7].map(corner));
                m.regions.push(((2 * i / n) + 2 * (2 * j / n) + 4 * (2 * k / n)) as i32);
            }
        }
        if k == 0 {
            m.faces.push(([corner(0), corner(1), corner(3)], 9));
            m.faces.push(([corner(0), corner(3), corner(2)], 9));
        }
    }
    m
}

/// `m` with the fields the VTK tests write: "quality" per tetrahedron,
/// "height" per point.
fn with_fields(m: TetFile) -> (TetFile, Vec<f64>, Vec<f64>) {
    let quality = (0..m.tetrahedra.len()).map(|t| 1.0 / (t as f64 + 3.0)).collect();
    let height = m.points.iter().map(|p| p[2].sin()).collect();
    (m, quality, height)
}

/// lepp's `.vtu` in every encoding and its `.vtk`, read by VTK: the same
/// points bit for bit, cells (tetrahedra then faces), regions and fields.
#[test]
fn vtk_reads_lepp_files() {
    if !vtk_available() {
        return;
    }
    let (dir, (m, quality, height)) = (temp("vtk"), with_fields(kuhn_box(4)));
    let fields = TetFields { cells: &[("quality", &quality)], points: &[("height", &height)] };
    let mut paths = Vec::new();
    for (name, vtk_encoding) in [
        ("a.vtu", VtkEncoding::Ascii),
        ("b.vtu", VtkEncoding::Base64),
        ("z.vtu", VtkEncoding::Zlib),
        ("l.vtk", VtkEncoding::Ascii),
    ] {
        let path = dir.join(name);
        write_tet_file(&m, &fields, &path, &WriteOptions { vtk_encoding, ..WriteOptions::default() }).unwrap();
        assert_eq!(read_tet_file(&path).unwrap(), m, "{name}");
        paths.push(path);
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tet_formats.py");
    let out = Command::new(PYTHON).arg(script).args(&paths).output().expect("run python");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    // A line with its numbers as the bits of their doubles, so that `1` and
    // `1.0` agree and reals must be exact (VTK's %.17g reads back exactly).
    let bits = |line: &str| -> String {
        let word = |w: &str| w.parse::<f64>().map_or(w.to_string(), |x| x.to_bits().to_string());
        line.split_whitespace().map(word).collect::<Vec<_>>().join(" ")
    };
    let mut expected = Vec::new();
    let (np, nt) = (m.points.len(), m.tetrahedra.len());
    for _ in &paths {
        expected.push(format!("grid {np} {}", nt + m.faces.len()));
        for (p, h) in m.points.iter().zip(&height) {
            expected.push(format!("p {:?} {:?} {:?} {h:?}", p[0], p[1], p[2]));
        }
        for (t, (v, r)) in m.tetrahedra.iter().zip(&m.regions).enumerate() {
            expected.push(format!("c 10 {r} {:?} {} {} {} {}", quality[t], v[0], v[1], v[2], v[3]));
        }
        for (v, r) in &m.faces {
            expected.push(format!("c 5 {r} 0 {} {} {}", v[0], v[1], v[2]));
        }
    }
    let got: Vec<String> = text.lines().map(bits).collect();
    for (k, (got, want)) in got.iter().zip(&expected).enumerate() {
        assert_eq!(got, &bits(want), "line {} of VTK's output", k + 1);
    }
    assert_eq!(got.len(), expected.len());
    std::fs::remove_dir_all(dir).ok();
}

/// Files VTK writes (inline binary with UInt32 headers, zlib, raw appended
/// data, legacy 5.1)
/// of lepp's mesh read back the same: bit for bit from `.vtu`; the legacy
/// file has the 11 digits VTK's writer gives it.
#[test]
fn lepp_reads_vtk_files() {
    if !vtk_available() {
        return;
    }
    let (dir, (m, quality, height)) = (temp("from-vtk"), with_fields(kuhn_box(3)));
    let fields = TetFields { cells: &[("quality", &quality)], points: &[("height", &height)] };
    let path = dir.join("m.vtu");
    write_tet_file(&m, &fields, &path, &WriteOptions::default()).unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tet_formats.py");
    let out = Command::new(PYTHON).arg(script).arg("--rewrite").arg(&path).output().expect("run python");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for suffix in ["-u32.vtu", "-zlib.vtu", "-raw.vtu", "-rawz.vtu", "-vtk9.vtk"] {
        let p = PathBuf::from(format!("{}{suffix}", path.display()));
        assert!(holds_tetrahedra(&p).unwrap(), "{suffix}");
        let back = read_tet_file(&p).unwrap_or_else(|e| panic!("{suffix}: {e}"));
        assert_eq!((&back.tetrahedra, &back.regions, &back.faces), (&m.tetrahedra, &m.regions, &m.faces), "{suffix}");
        let exact = suffix.ends_with(".vtu");
        for (a, b) in back.points.iter().flatten().zip(m.points.iter().flatten()) {
            assert!(if exact { a == b } else { (a - b).abs() <= 1e-10 * b.abs() }, "{suffix}: {a} for {b}");
        }
        assert_eq!(back.points.len(), m.points.len(), "{suffix}");
    }
    std::fs::remove_dir_all(dir).ok();
}
