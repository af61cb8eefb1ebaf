//! The `lepp` command end to end: runs the built binary on files it writes to
//! a temporary directory and checks outputs and exit codes. The other
//! programs (`lepp-demo`, `lepp-report`) have their tests in tools/tests/.

mod common;
mod programs;

use programs::{ends_quietly, text, tmp, with_closed_output};
use std::io::Write;
use std::process::{Command, Output};

fn lepp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lepp")).args(args).output().expect("run lepp")
}

/// The unit square with a square hole, markers 1 (outside) and 2 (hole),
/// one region with id 3.
const SQUARE_POLY: &str = "\
# square with a hole
8 2 0 1
1 0 0 1
2 1 0 1
3 1 1 1
4 0 1 1
5 0.4 0.4 2
6 0.6 0.4 2
7 0.6 0.6 2
8 0.4 0.6 2
8 1
1 1 2 1
2 2 3 1
3 3 4 1
4 4 1 1
5 5 6 2
6 6 7 2
7 7 8 2
8 8 5 2
1
1 0.5 0.5
1
1 0.1 0.1 3
";

fn p(d: &std::path::Path, f: &str) -> String {
    d.join(f).display().to_string()
}

#[test]
fn mesh_then_quality_then_refine() {
    let d = tmp("mesh");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "30", "-a", "0.002", "-o", &p(&d, "out.node")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("vertices") && out.contains("triangles") && out.contains("complete: yes"), "{out}");
    let node = std::fs::read_to_string(d.join("out.node")).unwrap();
    let ele = std::fs::read_to_string(d.join("out.ele")).unwrap();
    assert!(node.lines().nth(1).unwrap().starts_with("1 "), "1-based: {node}");
    let nt: usize = ele.split_whitespace().next().unwrap().parse().unwrap();
    assert!(nt > 500, "{nt} triangles");
    assert!(ele.lines().nth(1).unwrap().trim_end().ends_with(" 3"), "region attribute 3: {ele}");

    for f in ["out.vtk", "out.svg"] {
        let o = lepp(&[
            "mesh",
            &p(&d, "sq.poly"),
            "-q",
            "25",
            "--strategy",
            "centroid",
            "--colour",
            "region",
            "-o",
            &p(&d, f),
        ]);
        assert!(o.status.success(), "{:?}", text(&o));
        assert!(std::fs::metadata(d.join(f)).unwrap().len() > 1000);
    }

    let o = lepp(&["quality", &p(&d, "out.node")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    for want in ["min angle", "scaled Jacobian", "radius ratio", "R_T", "R_QE", "30-35", "largest angle", "110-120"] {
        assert!(out.contains(want), "{want} missing in\n{out}");
    }
    // Lepp-Delaunay at 30 degrees: nothing in the bins below 30.
    let below: usize = out
        .lines()
        .filter(|l| ["0- 5", "5-10", "10-15", "15-20", "20-25", "25-30"].iter().any(|b| l.trim_start().starts_with(b)))
        .map(|l| l.split_whitespace().nth(if l.trim_start().starts_with("0- 5") { 2 } else { 1 }).unwrap())
        .map(|c| c.parse::<usize>().unwrap())
        .sum();
    assert_eq!(below, 0, "{out}");

    let o = lepp(&["refine", &p(&d, "out"), "--near", "0.5,0.5,0.15", "--rounds", "2", "-o", &p(&d, "fine.node")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("round 2:") && out.contains("Avg Lepp*"), "{out}");
    let ele2 = std::fs::read_to_string(d.join("fine.ele")).unwrap();
    let nt2: usize = ele2.split_whitespace().next().unwrap().parse().unwrap();
    assert!(nt2 > nt, "{nt2} <= {nt}");

    std::fs::write(d.join("marks.txt"), "1 2 3\n10\n").unwrap();
    let o = lepp(&["refine", &p(&d, "out.ele"), "--mark", &p(&d, "marks.txt"), "-o", &p(&d, "m.vtk")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("4 targets"), "{out}");
}

/// `-c`: an open segment inside four points is refused (no enclosed
/// domain) without it and meshed inside the hull with it, marker kept.
#[test]
fn convex_hull_flag() {
    let d = tmp("hull");
    std::fs::write(d.join("open.poly"), "6 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 0.2 0.5\n6 0.8 0.5\n1 1\n1 5 6 7\n0\n")
        .unwrap();
    let o = lepp(&["mesh", &p(&d, "open.poly"), "-o", &p(&d, "open.node")]);
    assert_eq!(o.status.code(), Some(1), "{:?}", text(&o));
    assert!(text(&o).1.contains("unbounded domain"), "{:?}", text(&o));
    let o = lepp(&["mesh", &p(&d, "open.poly"), "-c", "-q", "30", "-o", &p(&d, "open.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let node = std::fs::read_to_string(d.join("open.node")).unwrap();
    let ele = std::fs::read_to_string(d.join("open.ele")).unwrap();
    let nodes = lepp::formats::read_node("open.node", &node).unwrap();
    let m = lepp::formats::read_ele("open.ele", &ele, &nodes).unwrap();
    let q = lepp::quality::mesh_quality(&m);
    assert!(q.min_angle.min >= 30.0 && (q.total_area - 1.0).abs() < 1e-12, "{q:?}");
    // Both segment ends sit on vertices carrying the segment's marker.
    let markers: Vec<i32> = node.lines().skip(1).filter_map(|l| l.split_whitespace().nth(3)?.parse().ok()).collect();
    assert_eq!((markers[4], markers[5]), (7, 7), "{node}");
}

#[test]
fn poly_without_vertices_takes_the_sibling_node_file() {
    let d = tmp("sibling");
    std::fs::write(d.join("a.node"), "4 2 0 0\n0 0 0\n1 2 0\n2 2 1\n3 0 1\n").unwrap();
    std::fs::write(d.join("a.poly"), "0 2 0 0\n4 1\n0 0 1 1\n1 1 2 1\n2 2 3 1\n3 3 0 1\n0\n").unwrap();
    let o = lepp(&["mesh", &p(&d, "a.poly"), "-q", "30", "-o", &p(&d, "a-out.vtk")]);
    assert!(o.status.success(), "{:?}", text(&o));
    std::fs::write(d.join("a.node"), "4 2 0 0\n0 0 0\n1 2 0\n2 2 1\n").unwrap();
    let o = lepp(&["mesh", &p(&d, "a.poly"), "-o", &p(&d, "a-out.vtk")]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).1.contains("a.node:1:"), "{:?}", text(&o));
}

#[test]
fn bad_files_exit_1_with_file_and_line() {
    let d = tmp("bad");
    let bad = SQUARE_POLY.replace("3 1 1 1", "3 1 one 1");
    std::fs::write(d.join("bad.poly"), bad).unwrap();
    let o = lepp(&["mesh", &p(&d, "bad.poly"), "-o", &p(&d, "x.vtk")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("bad.poly:5:"), "{err}");

    std::fs::write(d.join("t.node"), "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n").unwrap();
    std::fs::write(d.join("t.ele"), "1 3 0\n1 1 2 9\n").unwrap();
    let o = lepp(&["quality", &p(&d, "t")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    std::fs::write(d.join("t.ele"), "2 3 0\n1 1 2 3\n").unwrap();
    let o = lepp(&["quality", &p(&d, "t.ele")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("t.ele:1:"), "{err}");

    std::fs::write(d.join("t.ele"), "1 3 0\n1 1 2 3\n").unwrap();
    std::fs::write(d.join("marks.txt"), "1\nx\n").unwrap();
    let o = lepp(&["refine", &p(&d, "t"), "--mark", &p(&d, "marks.txt"), "-o", &p(&d, "r.svg")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("marks.txt:2:"), "{err}");

    let o = lepp(&["quality", &p(&d, "missing")]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn bad_flags_exit_2() {
    let d = tmp("flags");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let sq = p(&d, "sq.poly");
    for args in [
        vec!["mesh", &sq, "-q", "30"],
        vec!["mesh", &sq, "-q", "abc", "-o", "x.vtk"],
        vec!["mesh", &sq, "-q", "70", "-o", "x.vtk"],
        vec!["mesh", &sq, "-o", "x.png"],
        vec!["mesh", &sq, "--strategy", "best", "-o", "x.vtk"],
        vec!["mesh", &sq, "--frobnicate", "-o", "x.vtk"],
        vec!["mesh", &sq, "--colour", "pink", "-o", "x.svg"],
        vec!["mesh", &sq, "--colour", "level", "-o", "x.svg"],
        vec!["mesh", &sq, "-o", "x.vtp"],
        vec!["refine", "m", "-o", "x.vtk"],
        vec!["refine", "m", "--area", "1", "--angle", "20", "-o", "x.vtk"],
        vec!["refine", "m", "--near", "1,2", "-o", "x.vtk"],
        vec!["mesh", &sq, "-o", "x.vtk", "--vtk-encoding", "zlib"],
        vec!["mesh", &sq, "-o", "x.vtu", "--vtk-encoding", "gzip"],
        vec!["mesh", &sq, "-o", "x.msh", "--msh-version", "3.0"],
        vec!["mesh", &sq, "-o", "x.vtu", "--msh-version", "2.2"],
        vec!["mesh", &sq, "-c", "-r", "-o", "x.vtu"],
        vec!["quality"],
        vec!["demo"],
        vec!["paper", "bisection"],
        vec!["frobnicate"],
        vec![],
    ] {
        let o = lepp(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {:?}", text(&o));
        // One line naming the command, and where its help is; not the whole usage.
        let err = text(&o).1;
        let cmd = match args.first().copied() {
            Some(c @ ("mesh" | "refine" | "quality")) => format!("lepp {c}"),
            _ => "lepp".into(),
        };
        assert!(err.starts_with(&format!("{cmd}: ")) && err.ends_with(&format!("; see `{cmd} --help`\n")), "{err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    }
    let (_, err) = text(&lepp(&["mesh", &sq, "-o", "x.vtk", "-q"]));
    assert_eq!(err, "lepp mesh: -q needs a value; see `lepp mesh --help`\n");
    let o = lepp(&["--help"]);
    assert!(
        o.status.success()
            && ["lepp mesh", "lepp refine", "lepp coarsen", "lepp quality"].iter().all(|c| text(&o).0.contains(c))
    );
    // A command's help is that command's only.
    for (cmd, own, other) in
        [("mesh", "-q DEG", "--near X,Y,R"), ("refine", "--near X,Y,R", "-q DEG"), ("quality", "histograms", "-o OUT")]
    {
        for args in [vec![cmd, "--help"], vec![cmd, &sq, "-h"], vec!["help", cmd]] {
            let o = lepp(&args);
            let out = text(&o).0;
            assert!(o.status.success() && out.contains(own) && !out.contains(other), "{args:?}: {out}");
            assert!(out.starts_with(&format!("usage:\n  lepp {cmd} ")), "{out}");
        }
    }
    for (moved, program) in [("demo", "lepp-demo"), ("paper", "lepp-report"), ("bench", "lepp-bench")] {
        assert!(text(&lepp(&[moved])).1.contains(program), "the moved command {moved} names its program");
    }
}

#[test]
fn msh_in_and_out() {
    let d = tmp("msh");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "30", "-a", "0.01", "-o", &p(&d, "m.msh")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    let msh = std::fs::read_to_string(d.join("m.msh")).unwrap();
    assert!(msh.starts_with("$MeshFormat\n4.1 0 8\n"), "{msh}");
    let f = lepp::formats::read_msh("m.msh", &msh).unwrap();
    f.mesh.verify().unwrap();
    assert!((0..f.mesh.num_triangles() as u32).all(|t| f.mesh.triangle_marker(t) == 3));
    let o = lepp(&["quality", &p(&d, "m.msh")]);
    let (q, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(q.contains(&format!("{} triangles", f.mesh.num_triangles())), "{q}");
    std::fs::write(d.join("marks.txt"), "1 2\n").unwrap();
    let o = lepp(&["refine", &p(&d, "m.msh"), "--mark", &p(&d, "marks.txt"), "-o", &p(&d, "r.msh")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    let r = lepp::formats::read_msh("r.msh", &std::fs::read_to_string(d.join("r.msh")).unwrap()).unwrap();
    r.mesh.verify().unwrap();
    assert!(r.mesh.num_triangles() > f.mesh.num_triangles());
    // The hole's markers (2) survive both trips.
    assert!((0..r.mesh.num_triangles() as u32).any(|t| r.mesh.edge_markers(t).contains(&2)));
    // Malformed .msh: exit 1 with file and line, from lepp mesh too (a .msh
    // is a mesh: -r is implied).
    std::fs::write(d.join("bad.msh"), msh.replacen("4.1 0 8", "4.1 0 8\nextra", 1)).unwrap();
    for args in [vec!["quality", &p(&d, "bad.msh")], vec!["mesh", &p(&d, "bad.msh"), "-o", &p(&d, "x.vtk")]] {
        let o = lepp(&args);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("bad.msh:3:"), "{err}");
    }
}

#[test]
fn vtk_files_in_and_out() {
    let d = tmp("vtk");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "30", "-a", "0.01", "-o", &p(&d, "m.vtu")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    let vtu = std::fs::read_to_string(d.join("m.vtu")).unwrap();
    assert!(vtu.starts_with("<?xml") && vtu.contains(r#"<VTKFile type="UnstructuredGrid""#), "{vtu}");
    let m = lepp::formats::read_vtu("m.vtu", &vtu).unwrap().mesh;
    m.verify().unwrap();
    assert!((0..m.num_triangles() as u32).all(|t| m.triangle_marker(t) == 3));
    let o = lepp(&["quality", &p(&d, "m.vtu")]);
    let (q, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(q.contains(&format!("{} triangles", m.num_triangles())), "{q}");
    // VTK numbers cells from 0: --mark takes 0-based indices here.
    std::fs::write(d.join("marks.txt"), "0 1\n").unwrap();
    let o = lepp(&["refine", &p(&d, "m.vtu"), "--mark", &p(&d, "marks.txt"), "-o", &p(&d, "r.vtk")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(out.contains("2 targets"), "{out}");
    let r = lepp::formats::read_vtk("r.vtk", &std::fs::read_to_string(d.join("r.vtk")).unwrap()).unwrap().mesh;
    r.verify().unwrap();
    assert!(r.num_triangles() > m.num_triangles());
    // The hole's markers (2) survive .vtu -> .vtk.
    assert!((0..r.num_triangles() as u32).any(|t| r.edge_markers(t).contains(&2)));
    let o = lepp(&["refine", &p(&d, "r.vtk"), "--near", "0.5,0.5,0.2", "-o", &p(&d, "r2.vtu")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let o = lepp(&["quality", &p(&d, "r2.vtu")]);
    assert!(o.status.success() && text(&o).0.contains("R_QE"), "{:?}", text(&o));
    // Malformed: exit 1 with file and line; a VTK file is no PSLG: exit 2.
    let at = vtu.find("<Points>").unwrap();
    let line = vtu[..at].lines().count() + 3; // <Points>, <DataArray>, then the first point
    let tag = r#"Name="Points" NumberOfComponents="3" format="ascii">"#;
    let bad = vtu.replacen(tag, &format!("{tag}\n0 zero 0"), 1);
    std::fs::write(d.join("bad.vtu"), bad).unwrap();
    let o = lepp(&["quality", &p(&d, "bad.vtu")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(&format!("bad.vtu:{line}: DataArray Points: cannot read \"zero\"")), "{err}");
    // A .vtu is a mesh: lepp mesh refines its quality (Triangle's -rq).
    let o = lepp(&["mesh", &p(&d, "m.vtu"), "-q", "32", "-o", &p(&d, "x.vtk")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let x = lepp::formats::read_vtk("x.vtk", &std::fs::read_to_string(d.join("x.vtk")).unwrap()).unwrap().mesh;
    assert!(lepp::quality::mesh_quality(&x).min_angle.min >= 32.0 && x.num_triangles() > m.num_triangles());
}

/// MFEM `.mesh` in and out (a .poly meshed to .mesh, refined from .mesh to
/// .mesh, to MSH 2.2 with `--msh-version 2.2`, and `lepp quality` of
/// each): the regions and edge markers survive every step.
#[test]
fn mfem_mesh_and_msh22_through_the_cli() {
    let d = tmp("mfem");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "30", "-a", "0.01", "-o", &p(&d, "a.mesh")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let o = lepp(&["refine", &p(&d, "a.mesh"), "--area", "0.002", "-o", &p(&d, "b.mesh")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let o = lepp(&["refine", &p(&d, "b.mesh"), "--area", "0.001", "--msh-version", "2.2", "-o", &p(&d, "c.msh")]);
    assert!(o.status.success(), "{:?}", text(&o));
    assert!(std::fs::read_to_string(d.join("c.msh")).unwrap().starts_with("$MeshFormat\n2.2 0 8\n"));
    for f in ["a.mesh", "b.mesh", "c.msh"] {
        assert!(text(&lepp(&["quality", &p(&d, f)])).0.contains("R_QE"), "{f}");
        let m = lepp::formats::read_file(&d.join(f)).unwrap().mesh;
        m.verify().unwrap();
        assert!((0..m.num_triangles() as u32).all(|t| m.triangle_marker(t) == 3), "{f}: region 3 kept");
        let marks: std::collections::BTreeSet<i32> = m.boundary_edges().iter().map(|e| e.1).collect();
        assert_eq!(marks.into_iter().collect::<Vec<_>>(), [1, 2], "{f}: edge markers kept");
    }
}

/// `--vtk-encoding binary|zlib`: base64 (and zlib-compressed) data arrays
/// that read back to the same mesh as the ASCII file, through lepp refine
/// and lepp quality too.
#[test]
fn vtu_binary_and_zlib_output() {
    let d = tmp("vtu-encoding");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let mut sizes = Vec::new();
    let mut meshes = Vec::new();
    for e in ["ascii", "binary", "zlib"] {
        let f = format!("m-{e}.vtu");
        let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "30", "-a", "0.001", "--vtk-encoding", e, "-o", &p(&d, &f)]);
        assert!(o.status.success(), "{e}: {:?}", text(&o));
        let t = std::fs::read_to_string(d.join(&f)).unwrap();
        assert_eq!(t.contains(r#"format="binary""#), e != "ascii", "{e}");
        assert_eq!(t.contains(r#"compressor="vtkZLibDataCompressor""#), e == "zlib", "{e}");
        sizes.push(t.len());
        meshes.push(lepp::formats::read_vtu(&f, &t).unwrap().mesh);
        let o = lepp(&["refine", &p(&d, &f), "--area", "0.0005", "--vtk-encoding", e, "-o", &p(&d, &format!("r-{f}"))]);
        assert!(o.status.success(), "{e}: {:?}", text(&o));
        assert!(text(&lepp(&["quality", &p(&d, &format!("r-{f}"))])).0.contains("R_QE"));
    }
    for m in &meshes[1..] {
        assert_eq!(m.vertices(), meshes[0].vertices());
        assert!((0..m.num_triangles() as u32).all(|t| m.triangle(t) == meshes[0].triangle(t)
            && m.triangle_marker(t) == meshes[0].triangle_marker(t)
            && m.edge_markers(t) == meshes[0].edge_markers(t)));
    }
    eprintln!(
        "cli: .vtu of {} triangles: ascii {} bytes, binary {}, zlib {}",
        meshes[0].num_triangles(),
        sizes[0],
        sizes[1],
        sizes[2]
    );
    assert!(sizes[2] < sizes[0] / 2, "{sizes:?}");
}

/// Triangle's numbered names: `box.1` (or `box.1.node`, `.ele`, `.poly`)
/// is `box.1.node` + `box.1.ele`, not `box.node` (a different mesh here).
#[test]
fn numbered_triangle_names() {
    let d = tmp("numbered");
    std::fs::write(d.join("box.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "box.poly"), "-q", "20", "-o", &p(&d, "box.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let o = lepp(&["mesh", &p(&d, "box.poly"), "-q", "30", "-a", "0.01", "-o", &p(&d, "box.1.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    assert!(d.join("box.1.ele").exists());
    let count = |f: &str| -> usize {
        let ele = std::fs::read_to_string(d.join(f)).unwrap();
        ele.split_whitespace().next().unwrap().parse().unwrap()
    };
    let (n0, n1) = (count("box.ele"), count("box.1.ele"));
    assert_ne!(n0, n1);
    for arg in ["box.1", "box.1.node", "box.1.ele", "box.1.poly"] {
        let o = lepp(&["quality", &p(&d, arg)]);
        assert!(o.status.success() && text(&o).0.contains(&format!(" {n1} triangles")), "{arg}: {:?}", text(&o));
        let o = lepp(&["refine", &p(&d, arg), "--area", "1", "-o", &p(&d, "box.2.node")]);
        assert!(o.status.success() && text(&o).0.contains(&format!("({n1} total)")), "{arg}: {:?}", text(&o));
        assert_eq!(count("box.2.ele"), n1);
    }
    let o = lepp(&["quality", &p(&d, "box.3")]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).1.contains("box.3.node"), "{:?}", text(&o));
}

/// `lepp --version` and `-V`.
#[test]
fn version() {
    for flag in ["--version", "-V"] {
        let o = lepp(&[flag]);
        assert!(o.status.success());
        assert_eq!(text(&o).0, format!("lepp {}\n", env!("CARGO_PKG_VERSION")));
    }
}

/// Quality refinement of an existing mesh (Triangle's -rq): `lepp mesh -r`
/// on a .node/.ele stem or .node file, implied by .ele, .msh and .vtu; the
/// regions and the boundary (with its markers) are kept.
#[test]
fn mesh_refines_an_existing_mesh() {
    let d = tmp("rq");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "0", "-o", &p(&d, "coarse.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let read = |f: &str| {
        let stem = d.join(f).display().to_string();
        let nodes = lepp::formats::read_node("n", &std::fs::read_to_string(format!("{stem}.node")).unwrap()).unwrap();
        lepp::formats::read_ele("e", &std::fs::read_to_string(format!("{stem}.ele")).unwrap(), &nodes).unwrap()
    };
    let coarse = read("coarse");
    let q0 = lepp::quality::mesh_quality(&coarse);
    assert!(q0.min_angle.min < 30.0, "{q0:?}");
    let o = lepp(&["mesh", &p(&d, "coarse.node"), "-o", &p(&d, "pts.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    assert!(
        read("pts").num_triangles() != coarse.num_triangles() || {
            // Without -r a .node file is points: their convex hull, no hole.
            let q = lepp::quality::mesh_quality(&read("pts"));
            (q.total_area - 1.0).abs() < 1e-12
        }
    );
    for (input, flag) in [("coarse.node", "-r"), ("coarse", "-r"), ("coarse.ele", "--quiet")] {
        let o = lepp(&["mesh", flag, &p(&d, input), "-q", "30", "-a", "0.002", "-o", &p(&d, "fine.node")]);
        let (out, err) = text(&o);
        assert!(o.status.success() && out.contains("complete: yes"), "{input}: {out}{err}");
        let fine = read("fine");
        fine.verify().unwrap();
        let q = lepp::quality::mesh_quality(&fine);
        assert!(q.min_angle.min >= 30.0 && (q.total_area - q0.total_area).abs() < 1e-12, "{input}: {q:?}");
        assert!(fine.num_triangles() > coarse.num_triangles());
        assert!((0..fine.num_triangles() as u32).all(|t| fine.triangle_marker(t) == 3), "{input}: region kept");
    }
    let o = lepp(&["refine", &p(&d, "coarse"), "--area", "1", "-o", &p(&d, "c.msh")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let o = lepp(&["mesh", &p(&d, "c.msh"), "-q", "30", "-o", &p(&d, "c2.vtu")]);
    assert!(o.status.success() && text(&o).0.contains("complete: yes"), "{:?}", text(&o));
}

/// Errors of a .poly file name the file, the line and the file's numbering
/// (the core counts from 0); a hole point outside the domain is a warning
/// with file:line, and the mesh is made, as Triangle makes it.
#[test]
fn poly_errors_and_warnings_in_the_file_numbering() {
    let d = tmp("poly-numbering");
    // Segments 9 and 10, the diagonals of the hole, cross; numbered from 1.
    let crossing =
        SQUARE_POLY.replace("8 1\n1 1 2 1", "10 1\n1 1 2 1").replace("8 8 5 2\n", "8 8 5 2\n9 5 7 2\n10 6 8 2\n");
    std::fs::write(d.join("x.poly"), &crossing).unwrap();
    let o = lepp(&["mesh", &p(&d, "x.poly"), "-o", &p(&d, "x.vtk")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let line = |needle: &str| 1 + crossing.lines().position(|l| l == needle).unwrap();
    let x = p(&d, "x.poly");
    let (l9, l10) = (line("9 5 7 2"), line("10 6 8 2"));
    assert_eq!(err, format!("lepp: {x}:{l9}: segments 9 and 10 cross; segment 10 is at {x}:{l10}\n"));
    // A hole point outside (second of two): a warning naming hole 2 at its line.
    let outside = SQUARE_POLY.replace("1\n1 0.5 0.5\n", "2\n1 0.5 0.5\n2 7 7\n");
    std::fs::write(d.join("h.poly"), &outside).unwrap();
    let o = lepp(&["mesh", &p(&d, "h.poly"), "-q", "25", "-o", &p(&d, "h.vtk")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    let h = p(&d, "h.poly");
    let l = 1 + outside.lines().position(|l| l == "2 7 7").unwrap();
    assert_eq!(err, format!("warning: {h}:{l}: hole 2 lies outside the domain: ignored, as Triangle does\n"));
    // A hole on a segment is still an error, in the file's numbering.
    let on = SQUARE_POLY.replace("1\n1 0.5 0.5\n", "2\n1 0.5 0.5\n2 0.5 0\n");
    std::fs::write(d.join("on.poly"), &on).unwrap();
    let (_, err) = text(&lepp(&["mesh", &p(&d, "on.poly"), "-o", &p(&d, "h.vtk")]));
    let l = 1 + on.lines().position(|l| l == "2 0.5 0").unwrap();
    assert!(err.starts_with(&format!("lepp: {}:{l}: hole point 2 lies on a segment", p(&d, "on.poly"))), "{err}");
}

/// Triangle's own guitar.poly (shared data): its fourth hole lies outside
/// the body. Triangle meshes it; so does lepp mesh, with a warning.
#[test]
fn shared_guitar_poly_meshes_with_a_warning() {
    let Some(dir) = common::shared_data("pslg", "lepp mesh on the shared guitar.poly not run") else { return };
    let guitar = dir.join("guitar.poly");
    let d = tmp("guitar");
    let o = lepp(&["mesh", guitar.to_str().unwrap(), "-q", "30", "-o", &p(&d, "g.vtu"), "--vtk-encoding", "zlib"]);
    let (out, err) = text(&o);
    assert!(o.status.success() && out.contains("complete: yes"), "{out}{err}");
    let text = std::fs::read_to_string(&guitar).unwrap();
    let line = 1 + text.lines().position(|l| l.split_whitespace().collect::<Vec<_>>() == ["4", "11", "1.8"]).unwrap();
    let want =
        format!("warning: {}:{line}: hole 4 lies outside the domain: ignored, as Triangle does\n", guitar.display());
    assert_eq!(err, want);
    let m = lepp::formats::read_vtu("g.vtu", &std::fs::read_to_string(d.join("g.vtu")).unwrap()).unwrap().mesh;
    m.verify().unwrap();
    assert!(lepp::quality::mesh_quality(&m).min_angle.min >= 30.0);
}

#[test]
fn svg_coloured_by_refinement_level() {
    let d = tmp("level");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "30", "-a", "0.01", "-o", &p(&d, "m.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let o = lepp(&[
        "refine",
        &p(&d, "m"),
        "--near",
        "0.2,0.2,0.05",
        "--rounds",
        "4",
        "--colour",
        "level",
        "-o",
        &p(&d, "l.svg"),
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    let top: u32 = out
        .lines()
        .find_map(|l| l.strip_prefix("refinement levels 0.."))
        .unwrap_or_else(|| panic!("no levels line in\n{out}"))
        .parse()
        .unwrap();
    // Four rounds at a point: at least one bisection per round there.
    assert!(top >= 4, "{out}");
    let svg = std::fs::read_to_string(d.join("l.svg")).unwrap();
    let fills: std::collections::BTreeSet<&str> =
        svg.split("fill=\"").skip(1).filter_map(|f| f.split('"').next()).filter(|f| f.starts_with("hsl(")).collect();
    assert!(fills.len() as u32 > top / 2 && fills.contains("hsl(60,70%,85%)"), "{fills:?}");

    // Uniform refinement of a square of two right triangles: every triangle
    // is bisected once per round, so all are at level 3 after three rounds.
    std::fs::write(d.join("two.node"), "4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n").unwrap();
    std::fs::write(d.join("two.ele"), "2 3 0\n1 0 1 2\n2 0 2 3\n").unwrap();
    let o =
        lepp(&["refine", &p(&d, "two"), "--area", "0", "--rounds", "3", "--colour", "level", "-o", &p(&d, "u.svg")]);
    let (out, err) = text(&o);
    assert!(o.status.success() && out.contains("(16 total)") && out.contains("refinement levels 0..3"), "{out}{err}");
    let svg = std::fs::read_to_string(d.join("u.svg")).unwrap();
    assert_eq!(svg.matches("fill=\"hsl(240,70%,30%)\"").count(), 16, "{svg}");
}

/// Enough work that the budget callback fires (every 1024 insertions).
fn big_mesh(d: &std::path::Path) -> String {
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(d, "sq.poly"), "-q", "30", "-a", "0.0001", "-o", &p(d, "big.vtu")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(!err.contains('\r') && !err.contains("Lepp-Delaunay"), "progress while piped: {err:?}");
    p(d, "big.vtu")
}

#[test]
fn no_progress_when_piped() {
    let d = tmp("piped");
    let big = big_mesh(&d);
    let o = lepp(&["refine", &big, "--area", "0.00005", "--rounds", "2", "-o", &p(&d, "fine.vtu")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(!err.contains('\r') && !err.contains("targets"), "progress while piped: {err:?}");
    assert!(!out.contains('\r'), "{out:?}");
}

/// On a terminal (a pseudo-terminal from util-linux `script`), the
/// progress line is drawn with `\r`, and `--quiet` turns it off.
#[test]
fn progress_on_a_terminal() {
    if Command::new("script").arg("--version").output().map(|o| !o.status.success()).unwrap_or(true) {
        let _ = writeln!(
            std::io::stderr(),
            "\n*** SKIPPED: util-linux `script` not installed; terminal progress not checked ***\n"
        );
        return;
    }
    let d = tmp("tty");
    let big = big_mesh(&d);
    let run = |quiet: bool| {
        let cmd = format!(
            "'{}' refine '{big}' --area 0.00005 --rounds 2 -o '{}'{}",
            env!("CARGO_BIN_EXE_lepp"),
            p(&d, "fine.vtu"),
            if quiet { " --quiet" } else { "" }
        );
        let o = Command::new("script").args(["-qec", &cmd, "/dev/null"]).output().expect("run script");
        let (out, err) = text(&o);
        assert!(o.status.success(), "{out}{err}");
        out
    };
    let out = run(false);
    assert!(out.contains("\rround 1/2 [") && out.contains("targets"), "no progress line on a terminal: {out:?}");
    assert!(out.contains("round 2: "), "{out:?}");
    let out = run(true);
    // (The terminal turns each \n into \r\n; a progress line starts with \r.)
    assert!(!out.contains("\rround 1/2"), "--quiet: {out:?}");
}

#[test]
fn coarsen_undoes_refinement() {
    let d = tmp("coarsen");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "25", "-a", "0.01", "-o", &p(&d, "in.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let input = std::fs::read_to_string(d.join("in.ele")).unwrap();
    let o = lepp(&[
        "coarsen",
        &p(&d, "in.node"),
        "--near",
        "0.2,0.2,0.1",
        "--rounds",
        "4",
        "--all",
        "-o",
        &p(&d, "back.node"),
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("refined: 4 rounds") && out.contains("coarsened:") && out.contains("levels"), "{out}");
    assert_eq!(std::fs::read_to_string(d.join("back.ele")).unwrap(), input, "coarsen --all gives back the input");
    let o = lepp(&[
        "coarsen",
        &p(&d, "in.node"),
        "--near",
        "0.2,0.2,0.1",
        "--rounds",
        "3",
        "--outside",
        "0.2,0.2,0.05",
        "-o",
        &p(&d, "part.svg"),
    ]);
    assert!(o.status.success(), "{:?}", text(&o));
    for bad in
        [&["coarsen", "x.node", "--all", "-o", "y.svg"][..], &["coarsen", "x.node", "--near", "0,0,1", "-o", "y.svg"]]
    {
        assert_eq!(lepp(bad).status.code(), Some(2), "{bad:?}");
    }
}

/// `lepp ... | head -0`: a closed stdout ends every command of `lepp`
/// quietly (exit 0, nothing on stderr, no panic); the commands
/// whose product is a file still write it. A closed stderr does not make
/// a warning or an error message panic either.
#[test]
fn a_closed_stdout_ends_quietly() {
    let d = tmp("closed-stdout");
    std::fs::write(d.join("sq.poly"), SQUARE_POLY).unwrap();
    let o = lepp(&["mesh", &p(&d, "sq.poly"), "-q", "25", "-a", "0.01", "-o", &p(&d, "in.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let lepp_exe = env!("CARGO_BIN_EXE_lepp");
    let (sq, input) = (p(&d, "sq.poly"), p(&d, "in.node"));
    let runs: Vec<(&str, Vec<&str>, Option<&str>)> = vec![
        (lepp_exe, vec!["--version"], None),
        (lepp_exe, vec!["--help"], None),
        (lepp_exe, vec!["mesh", "--help"], None),
        (lepp_exe, vec!["help", "quality"], None),
        (lepp_exe, vec!["quality", &input], None),
        (lepp_exe, vec!["mesh", &sq, "-q", "25", "-o", "OUT/m.vtu"], Some("m.vtu")),
        (lepp_exe, vec!["refine", &input, "--area", "0.002", "--rounds", "2", "-o", "OUT/r.vtu"], Some("r.vtu")),
        (lepp_exe, vec!["coarsen", &input, "--near", "0.2,0.2,0.1", "--all", "-o", "OUT/c.vtk"], Some("c.vtk")),
    ];
    for (exe, args, product) in &runs {
        ends_quietly(exe, args, &d, *product);
    }
    // Warnings and errors on a closed stderr: the same exit codes, no panic.
    let outside = SQUARE_POLY.replace("1\n1 0.5 0.5\n", "2\n1 0.5 0.5\n2 7 7\n");
    std::fs::write(d.join("h.poly"), outside).unwrap();
    let h = p(&d, "h.poly");
    let out = p(&d, "h.vtk");
    for (args, want) in [
        (vec!["mesh", h.as_str(), "-o", out.as_str()], 0),
        (vec!["quality", "no-such-file.node"], 1),
        (vec!["mesh", "-q"], 2),
        (vec!["--bogus"], 2),
    ] {
        let (code, _) = with_closed_output(lepp_exe, &args, true);
        assert_eq!(code, Some(want), "lepp {args:?} with stdout and stderr closed");
    }
    assert!(d.join("h.vtk").exists());
}

/// `lepp quality X.poly`: the quality of the PSLG's constrained Delaunay
/// triangulation, meshed as `lepp mesh` meshes a `.poly` (a hole outside the
/// domain ignored with a warning; an empty vertex section takes X.node),
/// unless a mesh of that stem (X.ele) is there: then that mesh, as `lepp
/// refine X.poly` reads it (Triangle's `-rp`).
#[test]
fn quality_of_a_poly_file_is_that_of_its_triangulation() {
    let d = tmp("quality-poly");
    let outside = SQUARE_POLY.replace("1\n1 0.5 0.5\n", "2\n1 0.5 0.5\n2 7 7\n");
    std::fs::write(d.join("sq.poly"), &outside).unwrap();
    let sq = p(&d, "sq.poly");
    let o = lepp(&["quality", &sq]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    // The square less its square hole: 8 vertices, 8 triangles, area 0.96.
    assert!(out.starts_with("8 vertices, 8 triangles, total area 0.960000\n"), "{out}");
    assert!(out.contains("R_QE") && out.contains("smallest angle histogram"), "{out}");
    let l = 1 + outside.lines().position(|l| l == "2 7 7").unwrap();
    assert_eq!(err, format!("warning: {sq}:{l}: hole 2 lies outside the domain: ignored, as Triangle does\n"));
    // An empty vertex section takes the sibling .node (no .ele there).
    std::fs::write(d.join("a.node"), "4 2 0 0\n0 0 0\n1 2 0\n2 2 1\n3 0 1\n").unwrap();
    std::fs::write(d.join("a.poly"), "0 2 0 0\n4 1\n0 0 1 1\n1 1 2 1\n2 2 3 1\n3 3 0 1\n0\n").unwrap();
    let o = lepp(&["quality", &p(&d, "a.poly")]);
    assert!(
        o.status.success() && text(&o).0.starts_with("4 vertices, 2 triangles, total area 2.000000\n"),
        "{:?}",
        text(&o)
    );
    // With a mesh of the same stem next to it, that mesh.
    let o = lepp(&["mesh", &sq, "-q", "30", "-a", "0.01", "-o", &p(&d, "sq.node")]);
    assert!(o.status.success(), "{:?}", text(&o));
    let nt: usize =
        std::fs::read_to_string(d.join("sq.ele")).unwrap().split_whitespace().next().unwrap().parse().unwrap();
    let o = lepp(&["quality", &sq]);
    assert!(o.status.success() && text(&o).0.contains(&format!(" {nt} triangles,")), "{:?}", text(&o));
    // Errors of the .poly name it, at file:line.
    std::fs::write(d.join("bad.poly"), SQUARE_POLY.replace("3 1 1 1", "3 1 one 1")).unwrap();
    let o = lepp(&["quality", &p(&d, "bad.poly")]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).1.contains("bad.poly:5:"), "{:?}", text(&o));
    let help = text(&lepp(&["quality", "--help"])).0;
    assert!(help.contains(".poly") && help.contains("constrained Delaunay"), "{help}");
}

/// `--rounds N` stops at the first round that marks nothing, and says so,
/// instead of printing rounds of 0 targets.
#[test]
fn refine_rounds_stop_when_nothing_is_marked() {
    let d = tmp("rounds-stop");
    // A square of two right triangles of area 1/2: --area 0.2 marks all of
    // them twice (1/2 -> 1/4 -> 1/8), then nothing.
    std::fs::write(d.join("two.node"), "4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n").unwrap();
    std::fs::write(d.join("two.ele"), "2 3 0\n1 0 1 2\n2 0 2 3\n").unwrap();
    let o = lepp(&["refine", &p(&d, "two"), "--area", "0.2", "--rounds", "20", "-o", &p(&d, "r.node")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}{err}");
    assert!(out.contains("round 2: 4 targets, 4 new triangles (8 total)"), "{out}");
    assert!(out.contains("round 3: nothing marked (8 total); stopped after 2 rounds of 20\n"), "{out}");
    assert!(!out.contains("round 4") && !out.contains(" 0 targets"), "{out}");
    // The mesh is still written.
    assert!(out.contains("wrote ") && d.join("r.ele").exists(), "{out}");
    // Nothing marked in the first round: the input, written unchanged.
    let o = lepp(&["refine", &p(&d, "two"), "--area", "1", "-o", &p(&d, "s.node")]);
    let (out, err) = text(&o);
    assert!(
        o.status.success() && out.starts_with("round 1: nothing marked (2 total); stopped after 0 rounds of 1\n"),
        "{out}{err}"
    );
    assert!(std::fs::read_to_string(d.join("s.ele")).unwrap().starts_with("2 3 "));
}

/// A file name lepp cannot read says which formats it reads, in a sentence.
#[test]
fn unknown_input_format_names_the_formats_read() {
    let d = tmp("unknown-format");
    std::fs::write(d.join("m.stl"), "solid m\nendsolid m\n").unwrap();
    for cmd in ["quality", "refine", "coarsen"] {
        let mut args = vec![cmd.to_string(), p(&d, "m.stl")];
        if cmd != "quality" {
            args.extend(["--near", "0,0,1", "--all", "-o"].map(String::from));
            args.push(p(&d, "x.vtu"));
            if cmd == "refine" {
                args.retain(|a| a != "--all");
            }
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = lepp(&args);
        let err = text(&o).1;
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("m.stl: unknown input format; lepp reads Triangle's .node + .ele"), "{err}");
        assert!(!err.contains("read are"), "{err}");
    }
}

/// `lepp --help` names every command, and each command's help every flag
/// the command takes.
#[test]
fn help_is_complete() {
    let commands: [(&str, &[&str]); 4] = [
        (
            "mesh",
            &["-q DEG", "-a AREA", "-c", "-r", "--strategy S", "-o OUT", "--vtk-encoding E", "--colour C", "--quiet"],
        ),
        (
            "refine",
            &[
                "--mark FILE",
                "--area A",
                "--angle DEG",
                "--near X,Y,R",
                "--rounds N",
                "-o OUT",
                "--vtk-encoding E",
                "--colour C",
                "--quiet",
            ],
        ),
        (
            "coarsen",
            &["--near X,Y,R", "--rounds N", "--outside X,Y,R", "--all", "-o OUT", "--vtk-encoding E", "--colour C"],
        ),
        ("quality", &["FILE"]),
    ];
    let o = lepp(&["--help"]);
    let all = text(&o).0;
    assert!(o.status.success(), "{all}");
    for (cmd, flags) in commands {
        assert!(all.contains(&format!("\n  lepp {cmd} ")), "lepp --help lacks {cmd}: {all}");
        let own = text(&lepp(&[cmd, "--help"])).0;
        for flag in flags {
            // In the synopsis and described on a line of its own.
            assert!(own.lines().next().is_some(), "{own}");
            let described = own.lines().skip(1).any(|l| l.trim_start().starts_with(flag));
            assert!(own.contains(flag) && (described || cmd == "quality"), "lepp {cmd} --help: {flag}\n{own}");
            assert!(all.contains(flag), "lepp --help: {flag}");
        }
    }
    assert!(all.contains("--version") && all.contains("exit codes"), "{all}");
}

/// `lepp refine` of a tetrahedral file: marks near a point over rounds,
/// written in each format, read back valid; triangle-only flags refused.
#[test]
fn refine_tetrahedral_files() {
    let dir = std::env::temp_dir().join(format!("lepp-cli-tets-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("cube.vtu");
    let cube = lepp::generate::kuhn_cube(2, 0.2, 4);
    lepp::formats::write_tet_mesh(&cube, &input, &lepp::formats::WriteOptions::default()).unwrap();
    let inp = input.to_str().unwrap();
    for ext in ["vtu", "vtk", "msh", "node"] {
        let out = dir.join(format!("out.{ext}"));
        let o = lepp(&["refine", inp, "--near", "0,0,0,0", "--rounds", "3", "-o", out.to_str().unwrap()]);
        let err = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
        assert!(o.status.success(), "{ext}: {err}");
        assert!(err.contains("round 3:") && err.contains("new tetrahedra"), "{err}");
        let back = lepp::formats::read_tet_mesh(&out).unwrap().mesh;
        back.verify().unwrap();
        assert!(back.num_tetrahedra() > cube.num_tetrahedra());
    }
    let o = lepp(&["refine", inp, "--area", "1", "-o", dir.join("x.vtu").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--volume"));
    let o = lepp(&["refine", inp, "--near", "0,0,1", "-o", dir.join("x.vtu").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("X,Y,Z,R"));
    // A picture: the boundary faces toward the viewer, coloured by level.
    let svg = dir.join("x.svg");
    let o = lepp(&[
        "refine",
        inp,
        "--near",
        "0,0,0,0",
        "--rounds",
        "2",
        "--colour",
        "level",
        "--view",
        "-1,-1,-1",
        "-o",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.matches("<path ").count() > 24, "{text}");
    let o = lepp(&["refine", inp, "--near", "0,0,0,0", "--view", "0,0,0", "-o", svg.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}
