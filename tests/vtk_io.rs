//! VTK files (`lepp::formats::vtk`): round trips of `.vtu` and legacy `.vtk`
//! (vertices bit-exact, triangles, triangle and edge markers), malformed
//! files (errors with file:line, never a panic, a hang or a huge
//! allocation), and a real VTK (Debian's python3-vtk9 through
//! `tests/vtk_io.py`): VTK reads lepp's `.vtu` and `.vtk` and finds the same
//! counts, arrays and values; lepp reads what VTK's own writers make (lepp's
//! mesh rewritten by VTK, and a mesh VTK made).
//!
//! Without python3-vtk9 the VTK tests print "SKIPPED" (uncaptured) and pass,
//! unless `LEPP_REQUIRE_VTK=1`.

use lepp::formats::{read_vtk, read_vtu, write_vtk, write_vtu, write_vtu_encoded, ReadError, VtkEncoding, VtkMesh};
use lepp::{Mesh, QualityParams, Region};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

const PYTHON: &str = "/usr/bin/python3";

fn vtk_available() -> bool {
    let ok = Command::new(PYTHON)
        .args(["-c", "import vtkmodules.vtkIOXML, vtkmodules.vtkIOLegacy, vtkmodules.vtkFiltersSources"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !ok {
        if std::env::var("LEPP_REQUIRE_VTK").as_deref() == Ok("1") {
            panic!("LEPP_REQUIRE_VTK=1 but {PYTHON} cannot import vtk (apt-get install python3-vtk9)");
        }
        let _ = writeln!(
            std::io::stderr(),
            "\n*** SKIPPED: python3-vtk9 not installed ({PYTHON} cannot import vtk); VTK file check not run ***\n"
        );
    }
    ok
}

/// A Lepp-Delaunay mesh with holes, edge markers and two regions, then
/// refined by Lepp-Bisection (so parents are not the identity).
fn marked_mesh() -> Mesh {
    let mut p = lepp::generate::pslg_square_with_holes(2);
    p.segment_markers = (0..p.segments.len() as i32).map(|k| 1 + k % 4).collect();
    p.regions.push(Region { point: [1e-3, 1e-3], id: 4, max_area: -1.0 });
    let mut m = Mesh::from_pslg(&p).unwrap();
    m.refine_quality(
        &QualityParams { min_angle_deg: Some(28.0), max_area: Some(0.002), ..Default::default() },
        None,
        None,
    )
    .unwrap();
    m.mark_near([0.3, 0.7], 0.1).unwrap();
    m.refine();
    assert!((0..m.num_triangles() as u32).any(|t| m.triangle_marker(t) == 4));
    assert!((0..m.num_triangles() as u32).any(|t| m.edge_markers(t).iter().any(|&k| k > 1)));
    m
}

/// A jittered grid with coordinates that need all 17 digits, at a tiny
/// scale far from the origin and at a huge one.
fn awkward_meshes() -> Vec<Mesh> {
    let mut out = Vec::new();
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut rnd = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for (scale, origin) in [(1.0, 0.0), (1e-7, 12345.678), (3e9, -1e11)] {
        let n = 6;
        let mut v = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let jit = |r: f64| if i == 0 || i == n || j == 0 || j == n { 0.0 } else { 0.3 * (r - 0.5) };
                let (x, y) = (i as f64 + jit(rnd()), j as f64 + jit(rnd()));
                v.push([origin + scale * x / 7.0, origin + scale * y / 3.0]);
            }
        }
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let a = (j * (n + 1) + i) as u32;
                let (b, c, d) = (a + 1, a + n as u32 + 2, a + n as u32 + 1);
                t.push([a, b, c]);
                t.push([a, c, d]);
            }
        }
        let mut m = Mesh::from_triangles(v, &t).unwrap();
        let regions: Vec<i32> = (0..m.num_triangles() as i32).map(|k| k % 5 - 2).collect();
        m.set_triangle_markers(&regions).unwrap();
        out.push(m);
    }
    out
}

fn assert_same(what: &str, a: &Mesh, b: &Mesh, edge_markers: bool) {
    assert_eq!(a.num_vertices(), b.num_vertices(), "{what}: vertices");
    for (k, (p, q)) in a.vertices().iter().zip(b.vertices()).enumerate() {
        assert!(p[0].to_bits() == q[0].to_bits() && p[1].to_bits() == q[1].to_bits(), "{what}: vertex {k} {p:?} {q:?}");
    }
    assert_eq!(a.num_triangles(), b.num_triangles(), "{what}: triangles");
    for t in 0..a.num_triangles() as u32 {
        assert_eq!(a.triangle(t), b.triangle(t), "{what}: triangle {t}");
        assert_eq!(a.triangle_marker(t), b.triangle_marker(t), "{what}: region of {t}");
        let want = if edge_markers { a.edge_markers(t) } else { [0; 3] };
        assert_eq!(want, b.edge_markers(t), "{what}: edge markers of {t}");
    }
    b.verify().unwrap();
}

fn write(f: impl Fn(&mut Vec<u8>) -> std::io::Result<()>) -> String {
    let mut out = Vec::new();
    f(&mut out).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn vtu_and_vtk_round_trips_are_exact() {
    let mut meshes = awkward_meshes();
    meshes.push(marked_mesh());
    for (k, m) in meshes.iter().enumerate() {
        let vtu = write(|o| write_vtu(m, o));
        assert_same(&format!("mesh {k} .vtu"), m, &read_vtu("m.vtu", &vtu).unwrap().mesh, true);
        assert_eq!(write(|o| write_vtu_encoded(m, VtkEncoding::Ascii, o)), vtu);
        for e in [VtkEncoding::Base64, VtkEncoding::Zlib] {
            let bin = write(|o| write_vtu_encoded(m, e, o));
            assert_same(&format!("mesh {k} .vtu {e:?}"), m, &read_vtu("m.vtu", &bin).unwrap().mesh, true);
        }
        let vtk = write(|o| write_vtk(m, o));
        assert_same(&format!("mesh {k} .vtk"), m, &read_vtk("m.vtk", &vtk).unwrap().mesh, true);
        // Without its FIELD arrays (a legacy file from elsewhere) the edge markers come back as 0.
        let plain = &vtk[..vtk.find("FIELD FieldData 1\nedge_markers").unwrap()];
        assert_same(&format!("mesh {k} .vtk without FIELD"), m, &read_vtk("m.vtk", plain).unwrap().mesh, false);
    }
    let m = marked_mesh();
    let vtu = write(|o| write_vtu(&m, o));
    let vtk = write(|o| write_vtk(&m, o));
    let bin = write(|o| write_vtu_encoded(&m, VtkEncoding::Base64, o));
    let zlib = write(|o| write_vtu_encoded(&m, VtkEncoding::Zlib, o));
    eprintln!(
        "vtk_io: {} triangles, {} vertices: .vtu {} bytes (binary {}, zlib {}), .vtk {} bytes",
        m.num_triangles(),
        m.num_vertices(),
        vtu.len(),
        bin.len(),
        zlib.len(),
        vtk.len()
    );
}

/// The error for `text`, which must be a syntax error at `line` mentioning `want`.
fn expect_error(r: Result<VtkMesh, ReadError>, file: &str, line: usize, want: &str) {
    match r {
        Ok(m) => panic!("{file}: read {} triangles, expected an error at line {line}", m.mesh.num_triangles()),
        Err(e) => {
            let s = e.to_string();
            assert!(s.starts_with(&format!("{file}:{line}: ")), "{file}: expected line {line}: {s}");
            assert!(s.contains(want), "{file}: expected {want:?} in {s}");
        }
    }
}

const SQUARE_VTK: &str = "# vtk DataFile Version 3.0
square
ASCII
DATASET POLYDATA
POINTS 4 double
0 0 0
1 0 0
1 1 0
0 1 0
POLYGONS 2 8
3 0 1 2
3 0 2 3
CELL_DATA 2
SCALARS region int 1
LOOKUP_TABLE default
5
6
";

const SQUARE_VTU: &str = r#"<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0">
<UnstructuredGrid>
<Piece NumberOfPoints="4" NumberOfCells="2">
<CellData>
<DataArray type="Int32" Name="region" format="ascii">
5 6
</DataArray>
</CellData>
<Points>
<DataArray type="Float64" NumberOfComponents="3" format="ascii">
0 0 0
1 0 0
1 1 0
0 1 0
</DataArray>
</Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="ascii">
0 1 2
0 2 3
</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">
3 6
</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">
5 5
</DataArray>
</Cells>
</Piece>
</UnstructuredGrid>
</VTKFile>
"#;

#[test]
fn malformed_legacy_files_name_the_line() {
    let ok = read_vtk("sq.vtk", SQUARE_VTK).unwrap().mesh;
    assert_eq!((ok.num_triangles(), ok.triangle_marker(1)), (2, 6));
    let cases: [(&str, String, usize, &str); 12] = [
        ("empty.vtk", String::new(), 1, "not a legacy VTK file"),
        ("garbage.vtk", "\u{1}\u{2}garbage\n\n".into(), 1, "not a legacy VTK file"),
        ("binary.vtk", SQUARE_VTK.replace("ASCII", "BINARY"), 3, "binary"),
        ("truncated.vtk", SQUARE_VTK[..SQUARE_VTK.find("3 0 2 3").unwrap() + 4].into(), 12, "file ends"),
        ("points.vtk", SQUARE_VTK.replace("POINTS 4", "POINTS 5"), 10, "point coordinate"),
        ("coord.vtk", SQUARE_VTK.replace("1 1 0", "1 one 0"), 8, "\"one\""),
        ("range.vtk", SQUARE_VTK.replace("3 0 2 3", "3 0 2 7"), 12, "point index 7 out of range"),
        ("negative.vtk", SQUARE_VTK.replace("3 0 2 3", "3 0 -2 3"), 12, "point index -2"),
        ("size.vtk", SQUARE_VTK.replace("POLYGONS 2 8", "POLYGONS 2 9"), 12, "the header (line 10) says 9"),
        ("quad.vtk", SQUARE_VTK.replace("POLYGONS 2 8\n3 0 1 2", "POLYGONS 2 9\n4 0 1 2 3"), 11, "only triangles"),
        ("data.vtk", SQUARE_VTK.replace("CELL_DATA 2", "CELL_DATA 3"), 17, "file ends"),
        ("keyword.vtk", SQUARE_VTK.replace("CELL_DATA 2", "CELL_DATUM 2"), 13, "unknown keyword"),
    ];
    for (name, text, line, want) in cases {
        expect_error(read_vtk(name, &text), name, line, want);
    }
    // A header claiming 2e9 points (or cells) in a tiny file: an error, at once.
    let t = std::time::Instant::now();
    let huge = SQUARE_VTK.replace("POINTS 4", "POINTS 2000000000");
    expect_error(read_vtk("huge.vtk", &huge), "huge.vtk", 10, "(POINTS, line 5, promises 2000000000 points; 4 read)");
    let huge = SQUARE_VTK
        .replace("POINTS 4", "POINTS 2000000000")
        .replace("LOOKUP_TABLE default\n5\n6\n", "LOOKUP_TABLE default\n");
    let huge = &huge[..huge.find("POLYGONS").unwrap()];
    expect_error(read_vtk("end.vtk", huge), "end.vtk", 9, "promises 2000000000 points, the file ends after 4");
    let huge = SQUARE_VTK.replace("POLYGONS 2 8", "POLYGONS 2000000000 8000000000");
    expect_error(read_vtk("cells.vtk", &huge), "cells.vtk", 13, "cannot read \"CELL_DATA\"");
    let huge = SQUARE_VTK.replace("POINTS 4", "POINTS 99999999999999999999");
    expect_error(read_vtk("overflow.vtk", &huge), "overflow.vtk", 5, "cannot read");
    let huge = SQUARE_VTK.replace("POINTS 4", "POINTS 18446744073709551615");
    expect_error(read_vtk("overflow.vtk", &huge), "overflow.vtk", 5, "overflows");
    // Generous: only a real hang or a 2e9-entry allocation gets near it.
    assert!(t.elapsed().as_secs_f64() < 30.0, "{:?}", t.elapsed());
}

#[test]
fn malformed_vtu_files_name_the_line() {
    let ok = read_vtu("sq.vtu", SQUARE_VTU).unwrap().mesh;
    assert_eq!((ok.num_triangles(), ok.triangle_marker(1)), (2, 6));
    let cases: [(&str, String, usize, &str); 13] = [
        ("empty.vtu", String::new(), 1, "no <VTKFile>"),
        ("garbage.vtu", "garbage\n<html>\n".into(), 2, "expected <VTKFile>"),
        (
            "polydata.vtu",
            SQUARE_VTU.replace("type=\"UnstructuredGrid\"", "type=\"PolyData\""),
            2,
            "only UnstructuredGrid",
        ),
        ("truncated.vtu", SQUARE_VTU[..SQUARE_VTU.find("1 1 0").unwrap()].into(), 13, "file ends inside <DataArray>"),
        (
            "points.vtu",
            SQUARE_VTU.replace("NumberOfPoints=\"4\"", "NumberOfPoints=\"5\""),
            16,
            "12 values, the header promises 15",
        ),
        ("extra.vtu", SQUARE_VTU.replace("5 6\n", "5 6 7\n"), 7, "more than the 2 values"),
        ("coord.vtu", SQUARE_VTU.replace("1 1 0", "1 one 0"), 14, "DataArray Points: cannot read \"one\""),
        ("range.vtu", SQUARE_VTU.replace("0 2 3\n", "0 2 9\n"), 21, "point index 9 out of range"),
        ("offsets.vtu", SQUARE_VTU.replace("3 6\n", "3 2\n"), 24, "below the one before it"),
        ("binary.vtu", SQUARE_VTU.replace("format=\"ascii\">\n5 6", "format=\"binary\">\n5 6"), 6, "partial group"),
        (
            "appended.vtu",
            SQUARE_VTU.replace("format=\"ascii\">\n5 6", "format=\"appended\">\n5 6"),
            6,
            "appended DataArray without an offset",
        ),
        ("type.vtu", SQUARE_VTU.replace("5 5\n", "5 10\n"), 21, "VTK cell type 10"),
        ("close.vtu", SQUARE_VTU.replace("</Cells>", "</Points>"), 29, "</Points> closes <Cells>"),
    ];
    for (name, text, line, want) in cases {
        expect_error(read_vtu(name, &text), name, line, want);
    }
    let t = std::time::Instant::now();
    let huge = SQUARE_VTU.replace("NumberOfPoints=\"4\"", "NumberOfPoints=\"2000000000\"");
    expect_error(read_vtu("huge.vtu", &huge), "huge.vtu", 16, "12 values, the header promises 6000000000");
    let huge = SQUARE_VTU.replace("NumberOfCells=\"2\"", "NumberOfCells=\"2000000000\"");
    expect_error(read_vtu("cells.vtu", &huge), "cells.vtu", 25, "2 values, the header promises 2000000000");
    let huge = SQUARE_VTU.replace("3 6\n", "3 6000000000\n");
    expect_error(
        read_vtu("conn.vtu", &huge),
        "conn.vtu",
        24,
        "offsets end at 6000000000, the connectivity array has 6",
    );
    // Generous: only a real hang or a 2e9-entry allocation gets near it.
    assert!(t.elapsed().as_secs_f64() < 30.0, "{:?}", t.elapsed());
}

/// Every prefix and many one-byte corruptions of real files: an answer
/// (usually an error), never a panic.
/// Binary arrays that do not hold what their header says: errors at the
/// array's line, never a panic.
#[test]
fn malformed_binary_vtu_files_name_the_line() {
    let m = awkward_meshes().swap_remove(0);
    for (e, what) in [(VtkEncoding::Base64, "the header gives"), (VtkEncoding::Zlib, "compressed block 0")] {
        let good = write(|o| write_vtu_encoded(&m, e, o));
        let tag = good.find(r#"Name="region""#).unwrap();
        let line = good[..tag].lines().count();
        // Drop the last 8 characters (6 bytes) of the region array's data.
        let start = tag + good[tag..].find('\n').unwrap() + 1;
        let end = start + good[start..].find('\n').unwrap();
        let cut = format!("{}{}", &good[..end - 8], &good[end..]);
        let err = read_vtu("cut.vtu", &cut).err().unwrap_or_else(|| panic!("{e:?}: read a cut array")).to_string();
        assert!(err.starts_with(&format!("cut.vtu:{line}: DataArray region: ")) && err.contains(what), "{e:?}: {err}");
        let bad = format!("{}{}{}", &good[..start], "A*AA", &good[start + 4..]);
        let err = read_vtu("bad.vtu", &bad).err().unwrap().to_string();
        assert!(err.starts_with(&format!("bad.vtu:{line}: DataArray region: not base64")), "{err}");
    }
    let zlib = write(|o| write_vtu_encoded(&m, VtkEncoding::Zlib, o));
    let other = zlib.replace("vtkZLibDataCompressor", "vtkLZ4DataCompressor");
    expect_error(read_vtu("lz4.vtu", &other), "lz4.vtu", 2, "only vtkZLibDataCompressor");
}

#[test]
fn cut_and_corrupted_files_never_panic() {
    let m = awkward_meshes().swap_remove(0);
    let bin = write(|o| write_vtu_encoded(&m, VtkEncoding::Base64, o));
    let zlib = write(|o| write_vtu_encoded(&m, VtkEncoding::Zlib, o));
    for (name, text) in [
        ("m.vtu", write(|o| write_vtu(&m, o))),
        ("m.vtk", write(|o| write_vtk(&m, o))),
        ("b.vtu", bin),
        ("z.vtu", zlib),
    ] {
        let read =
            |t: &str| if name.ends_with("vtu") { read_vtu(name, t).map(|_| ()) } else { read_vtk(name, t).map(|_| ()) };
        let mut errors = 0;
        for cut in (0..text.len()).step_by(7) {
            if !text.is_char_boundary(cut) {
                continue;
            }
            errors += usize::from(read(&text[..cut]).is_err());
        }
        let bytes = text.as_bytes();
        for (k, pos) in (0..bytes.len()).step_by(13).enumerate() {
            let mut b = bytes.to_vec();
            b[pos] = b"x<>\"9-/ \n"[k % 9];
            if let Ok(t) = std::str::from_utf8(&b) {
                if let Err(e) = read(t) {
                    assert!(!e.to_string().is_empty());
                }
            }
        }
        assert!(errors > text.len() / 8, "{name}: {errors} errors among the prefixes");
    }
}

fn python(args: &[&str]) -> String {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vtk_io.py");
    let out = Command::new(PYTHON).arg(script).args(args).output().expect("run python");
    assert!(out.status.success(), "vtk_io.py {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// What vtk_io.py says about one file, by line keyword.
struct Seen {
    counts: (usize, usize),
    cell_types: String,
    arrays: Vec<String>,
    values: std::collections::HashMap<String, Vec<f64>>,
}

fn parse_seen(text: &str) -> Vec<Seen> {
    let mut out: Vec<Seen> = Vec::new();
    for line in text.lines() {
        let (key, rest) = line.split_once(' ').unwrap_or((line, ""));
        if key == "mesh" {
            let v: Vec<usize> = rest.split(' ').map(|w| w.parse().unwrap()).collect();
            out.push(Seen {
                counts: (v[0], v[1]),
                cell_types: String::new(),
                arrays: Vec::new(),
                values: Default::default(),
            });
            continue;
        }
        let s = out.last_mut().unwrap();
        match key {
            "celltypes" => s.cell_types = rest.to_string(),
            "cellarray" | "pointarray" => s.arrays.push(line.to_string()),
            _ => {
                let v = rest.split_whitespace().map(|w| w.parse().unwrap()).collect();
                s.values.insert(key.to_string(), v);
            }
        }
    }
    out
}

fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("vtk-io-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn vtk_reads_lepp_files_and_lepp_reads_vtk_files() {
    if !vtk_available() {
        return;
    }
    let d = tmp("vtk");
    let m = marked_mesh();
    let (vtu, vtk) = (d.join("lepp.vtu"), d.join("lepp.vtk"));
    write_vtu(&m, &mut std::fs::File::create(&vtu).unwrap()).unwrap();
    std::fs::write(&vtk, write(|o| write_vtk(&m, o))).unwrap();
    let (nv, nt) = (m.num_vertices(), m.num_triangles());

    let (bin, zlib) = (d.join("lepp-binary.vtu"), d.join("lepp-zlib.vtu"));
    write_vtu_encoded(&m, VtkEncoding::Base64, &mut std::fs::File::create(&bin).unwrap()).unwrap();
    write_vtu_encoded(&m, VtkEncoding::Zlib, &mut std::fs::File::create(&zlib).unwrap()).unwrap();

    // VTK reads lepp's .vtu, ASCII, binary and zlib: counts, array names and sizes, values.
    let seen = parse_seen(&python(&["check", s(&vtu), s(&bin), s(&zlib)]));
    assert_eq!(seen.len(), 3);
    for (k, other) in seen[1..].iter().enumerate() {
        let what = ["binary", "zlib"][k];
        let (a, b) = (&seen[0], other);
        assert_eq!((b.counts, &b.cell_types, &b.arrays), (a.counts, &a.cell_types, &a.arrays), "{what}");
        assert_eq!(b.values, a.values, "VTK read the same values from lepp's {what} .vtu");
    }
    let v = &seen[0];
    assert_eq!(v.counts, (nv, nt));
    assert_eq!(v.cell_types, "5");
    let mut want: Vec<String> = ["region 1", "edge_markers 3", "parent 1"]
        .iter()
        .chain(&["min_angle 1", "max_angle 1", "aspect_ratio 1", "radius_ratio 1"])
        .chain(&["edge_ratio 1", "shape 1", "scaled_jacobian 1", "area 1"])
        .map(|a| format!("cellarray {a} {nt}"))
        .collect();
    want.push(format!("pointarray vertex_parents 2 {nv}"));
    assert_eq!(v.arrays, want);
    let ints = |f: &dyn Fn(u32) -> Vec<i32>| -> Vec<f64> { (0..nt as u32).flat_map(f).map(f64::from).collect() };
    assert_eq!(v.values["region"], ints(&|t| vec![m.triangle_marker(t)]));
    assert_eq!(v.values["edge_markers"], ints(&|t| m.edge_markers(t).to_vec()));
    assert_eq!(v.values["parent"], ints(&|t| vec![m.triangle_parent(t) as i32]));
    let xyz: Vec<f64> = m.vertices().iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
    assert_eq!(v.values["points"], xyz, "VTK read the points bit-exact");
    let cells: Vec<f64> = m.triangles().flatten().map(f64::from).collect();
    assert_eq!(v.values["cells"], cells);

    // VTK reads lepp's legacy .vtk (POLYDATA; the quality arrays are checked
    // by tests/vtk_mesh.rs), edge markers and vertex parents included.
    let seen = parse_seen(&python(&["check", s(&vtk)]));
    let v = &seen[0];
    assert_eq!((v.counts, v.cell_types.as_str()), ((nv, nt), "5"));
    for a in [format!("cellarray edge_markers 3 {nt}"), format!("pointarray vertex_parents 2 {nv}")] {
        assert!(v.arrays.contains(&a), "{a} not in {:?}", v.arrays);
    }
    assert_eq!(v.values["region"], ints(&|t| vec![m.triangle_marker(t)]));
    assert_eq!(v.values["edge_markers"], ints(&|t| m.edge_markers(t).to_vec()));
    assert_eq!(v.values["parent"], ints(&|t| vec![m.triangle_parent(t) as i32]));
    assert_eq!(v.values["points"], xyz, "VTK read the points bit-exact");
    assert_eq!(v.values["cells"], cells);

    // VTK rewrites lepp's .vtu with its own writers; lepp reads those back.
    python(&["rewrite", s(&vtu), s(&d)]);
    for f in ["vtk-ascii.vtu", "vtk-binary.vtu", "vtk-zlib.vtu", "vtk-binary32.vtu"] {
        let back = read_vtu(f, &std::fs::read_to_string(d.join(f)).unwrap()).unwrap_or_else(|e| panic!("{e}"));
        assert_same(&format!("VTK's {f}"), &m, &back.mesh, true);
    }
    let legacy = read_vtk("vtk-ugrid.vtk", &std::fs::read_to_string(d.join("vtk-ugrid.vtk")).unwrap()).unwrap().mesh;
    // VTK's legacy writer keeps 11 significant digits.
    assert_eq!((legacy.num_vertices(), legacy.num_triangles()), (nv, nt));
    let worst = m
        .vertices()
        .iter()
        .zip(legacy.vertices())
        .map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "{worst}");
    for t in 0..nt as u32 {
        assert_eq!(legacy.triangle(t), m.triangle(t));
        assert_eq!(legacy.triangle_marker(t), m.triangle_marker(t));
        assert_eq!(legacy.edge_markers(t), m.edge_markers(t));
    }

    // A mesh VTK made, in three files VTK wrote, read by lepp.
    let made = &parse_seen(&python(&["make", s(&d)]))[0];
    let (np, nc) = made.counts;
    for f in ["made.vtu", "made-ugrid.vtk", "made-poly.vtk"] {
        let text = std::fs::read_to_string(d.join(f)).unwrap();
        let r = if f.ends_with(".vtu") { read_vtu(f, &text) } else { read_vtk(f, &text) };
        let mesh = r.unwrap_or_else(|e| panic!("{e}")).mesh;
        mesh.verify().unwrap();
        assert_eq!((mesh.num_vertices(), mesh.num_triangles()), (np, nc), "{f}");
        for (k, p) in mesh.vertices().iter().enumerate() {
            let q = &made.values["points"][3 * k..3 * k + 2];
            // Float32 points, written by VTK as decimals (6 digits in legacy files).
            assert!((p[0] - q[0]).abs() < 1e-5 && (p[1] - q[1]).abs() < 1e-5, "{f}: point {k}: {p:?} {q:?}");
        }
        for t in 0..nc {
            let c: Vec<u32> = made.values["cells"][3 * t..3 * t + 3].iter().map(|&x| x as u32).collect();
            let mut got = mesh.triangle(t as u32).to_vec();
            let mut want = c.clone();
            got.sort_unstable();
            want.sort_unstable();
            assert_eq!(got, want, "{f}: triangle {t}");
            assert_eq!(f64::from(mesh.triangle_marker(t as u32)), made.values["region"][t], "{f}: region of {t}");
        }
    }
    eprintln!(
        "vtk_io: VTK read lepp's .vtu ({nt} triangles); lepp read VTK's .vtu, UNSTRUCTURED_GRID and POLYDATA files"
    );
}
