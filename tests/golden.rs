//! Golden hashes: one hash per workload over every array a caller reads back
//! (vertices, triangles, neighbours, edge and triangle markers, constrained
//! bits, triangle and vertex parents) and every statistic the call returns,
//! plus the bytes of every file format the CLI writes. A refactor must leave
//! `tests/golden.txt` as it is; a deliberate change of output regenerates it
//! with `LEPP_BLESS=1 cargo test --release --test golden` and says why in
//! the commit and in CHANGELOG.md.
//!
//! The shared PSLGs (`../shared/data/pslg`) are hashed when present; without
//! them those lines are skipped (loudly), unless `LEPP_REQUIRE_SHARED=1`.

mod common;
mod hash;

use hash::Fnv;
use lepp::budget::{Budget, Stop};
use lepp::generate::{self, Rng};
use lepp::{Mesh, Pslg, QualityParams, QualityStats, RefineStats, Strategy};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The statistics of the calls, hashed next to the arrays.
trait StatsHash {
    fn stop(&mut self, s: Stop);
    fn refine_stats(&mut self, s: &RefineStats);
    fn quality_stats(&mut self, s: &QualityStats);
}

impl StatsHash for Fnv {
    fn stop(&mut self, s: Stop) {
        self.bytes(format!("{s:?}").as_bytes());
    }
    fn refine_stats(&mut self, s: &RefineStats) {
        for x in [s.targets, s.processed, s.bisections, s.new_vertices, s.max_lepp_length] {
            self.u(x as u64);
        }
        self.f(s.avg_lepp_star);
        self.u(u64::from(s.is_complete()));
        self.stop(s.stop);
    }
    fn quality_stats(&mut self, s: &QualityStats) {
        for x in [
            s.targets,
            s.processed,
            s.terminal_midpoints,
            s.constrained_midpoints,
            s.midsize_midpoints,
            s.centroids,
            s.flips,
            s.newly_constrained_edges,
            s.small_input_angles,
            s.bad_left,
            s.bad_at_input_corners,
            s.set_aside_at_floor,
            s.set_aside_other,
        ] {
            self.u(x as u64);
        }
        for x in [s.min_input_angle_deg, s.min_angle_deg, s.max_angle_deg] {
            self.f(x);
        }
        self.u(u64::from(s.is_complete()));
        self.stop(s.stop);
    }
}

fn hex(h: &Fnv) -> String {
    format!("{:016x}", h.0)
}

/// Refines `marks` of `input`: the mesh and the statistics.
fn refine_once(input: &Mesh, marks: &[u32]) -> String {
    let mut m = input.clone();
    m.mark(marks).unwrap();
    let s = m.refine();
    let mut h = Fnv::new();
    h.mesh(&m);
    h.refine_stats(&s);
    hex(&h)
}

/// 20 rounds of refinement of the triangles near a point (the bench's
/// workload c, by a radius that shrinks each round).
fn refine_near_point(input: &Mesh) -> String {
    let mut m = input.clone();
    let mut h = Fnv::new();
    let mut r = 0.2;
    for _ in 0..20 {
        m.mark_near([0.3, 0.7], r).unwrap();
        h.refine_stats(&m.refine());
        h.mesh(&m);
        r *= 0.7;
    }
    hex(&h)
}

/// The determinism test's adaptive loop: bisection rounds, a quality step,
/// more rounds, and a PSLG with holes.
fn adaptive_loop() -> String {
    let mut h = Fnv::new();
    let mut m = generate::random_delaunay(3000, 11);
    let mut choose = Rng::new(5);
    for round in 0..8 {
        let n = m.num_triangles();
        let marks = choose.sample(n, n / 20);
        m.mark(&marks).unwrap();
        if round == 4 {
            let s = m
                .refine_quality(&QualityParams { min_angle_deg: Some(28.0), ..QualityParams::default() }, None, None)
                .unwrap();
            h.quality_stats(&s);
        } else {
            h.refine_stats(&m.refine());
        }
        h.mesh(&m);
    }
    hex(&h)
}

/// Lepp-Delaunay of `p` at `theta` (and `area`) with `strategy`: the CDT,
/// then the quality mesh.
fn quality(p: &Pslg, theta: f64, area: f64, strategy: Strategy) -> String {
    let mut h = Fnv::new();
    let mut m = Mesh::from_pslg(p).unwrap();
    h.mesh(&m);
    let s = m
        .refine_quality(
            &QualityParams {
                min_angle_deg: Some(theta),
                max_area: Some(area).filter(|&a| a > 0.0),
                strategy,
                ..QualityParams::default()
            },
            None,
            None,
        )
        .unwrap();
    h.quality_stats(&s);
    h.mesh(&m);
    hex(&h)
}

/// A budgeted quality call that stops, then the resumed one.
fn budgeted() -> String {
    let mut h = Fnv::new();
    let mut m = Mesh::from_pslg(&generate::pslg_key()).unwrap();
    let params = QualityParams { min_angle_deg: Some(30.0), max_area: Some(1e-3), ..QualityParams::default() };
    let mut budget = Budget { max_vertices: Some(300), ..Budget::default() };
    let s = m.refine_quality(&params, Some(&mut budget), None).unwrap();
    h.quality_stats(&s);
    h.mesh(&m);
    let s = m.refine_quality(&params, None, None).unwrap();
    h.quality_stats(&s);
    h.mesh(&m);
    let mut b = generate::jittered_grid(60, 4);
    b.mark_all();
    let mut budget = Budget { max_triangles: Some(9000), ..Budget::default() };
    h.refine_stats(&b.refine_within(&mut budget));
    h.mesh(&b);
    hex(&h)
}

/// The bytes of every format the CLI writes, for a meshed PSLG with
/// regions and markers and for its refinement.
fn files() -> Vec<(String, String)> {
    let dir = std::env::temp_dir().join(format!("lepp-golden-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let poly = "8 2 0 1\n1 0 0 1\n2 2 0 1\n3 2 1 2\n4 0 1 2\n5 0.5 0.25 0\n6 1.5 0.25 0\n7 1.5 0.75 0\n8 0.5 0.75 0\n\
                8 1\n1 1 2 1\n2 2 3 2\n3 3 4 3\n4 4 1 4\n5 5 6 5\n6 6 7 5\n7 7 8 5\n8 8 5 5\n\
                0\n2\n1 0.1 0.1 7 0.01\n2 1 0.5 9 0.004\n";
    std::fs::write(dir.join("in.poly"), poly).unwrap();
    let lepp = |args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_lepp")).args(args).output().unwrap();
        assert!(o.status.success(), "lepp {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    };
    let at = |f: &str| dir.join(f).display().to_string();
    let mut out = Vec::new();
    for ext in ["node", "vtk", "vtu", "msh", "svg"] {
        lepp(&["mesh", &at("in.poly"), "-q", "28", "--quiet", "-o", &at(&format!("m.{ext}"))]);
    }
    lepp(&["refine", &at("m.node"), "--angle", "32", "--quiet", "-o", &at("r.node")]);
    for ext in ["vtk", "vtu", "msh", "svg"] {
        lepp(&["refine", &at("m.node"), "--angle", "32", "--quiet", "-o", &at(&format!("r.{ext}"))]);
    }
    for f in
        ["m.node", "m.ele", "m.vtk", "m.vtu", "m.msh", "m.svg", "r.node", "r.ele", "r.vtk", "r.vtu", "r.msh", "r.svg"]
    {
        let mut h = Fnv::new();
        h.bytes(&std::fs::read(dir.join(f)).unwrap());
        out.push((format!("file {f}"), hex(&h)));
    }
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// Every workload's name and hash.
fn workloads() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let m250k = generate::jittered_grid(355, 0);
    let all: Vec<u32> = (0..m250k.num_triangles() as u32).collect();
    out.push(("bisection a: all of 250k".into(), refine_once(&m250k, &all)));
    let n = m250k.num_triangles();
    let mut marks = Rng::new(7).sample(n, n / 10);
    out.push(("bisection b: 10 % of 250k".into(), refine_once(&m250k, &marks)));
    Rng::new(8).shuffle(&mut marks);
    out.push(("bisection b, marks shuffled".into(), refine_once(&m250k, &marks)));
    out.push(("bisection c: near a point, 20 rounds".into(), refine_near_point(&generate::jittered_grid(33, 0))));
    out.push(("adaptive loop".into(), adaptive_loop()));
    out.push(("budgets".into(), budgeted()));
    let shapes: [(&str, Pslg); 8] = [
        ("square with holes", generate::pslg_square_with_holes(2)),
        ("star", generate::pslg_star(5, 25.0)),
        ("comb", generate::pslg_comb(6, 0.6)),
        ("spiral", generate::pslg_spiral(3)),
        ("annulus 22", generate::pslg_annulus(22.0)),
        ("key", generate::pslg_key()),
        ("guitar", generate::pslg_guitar()),
        ("fan", generate::pslg_fan(6, 10.0)),
    ];
    for (name, p) in &shapes {
        for (label, s) in
            [("improved", Strategy::Improved), ("original", Strategy::Original), ("centroid", Strategy::Centroid)]
        {
            out.push((format!("quality {name} 30 {label}"), quality(p, 30.0, 0.0, s)));
        }
    }
    let mut rng = Rng::new(3);
    let points: Vec<[f64; 2]> = (0..10_000).map(|_| [rng.uniform(), rng.uniform()]).collect();
    out.push(("quality rand10k 30".into(), quality(&Pslg::from_points(points), 30.0, 0.0, Strategy::Improved)));
    out.push((
        "quality unit square 30 area 2e-5".into(),
        quality(&generate::pslg_square_with_holes(0), 30.0, 2e-5, Strategy::Improved),
    ));
    out.extend(files());
    out
}

/// The shared PSLGs at 25°, when the shared data is there.
fn shared_workloads() -> Vec<(String, String)> {
    let Some(dir) = common::shared_data("pslg", "golden hashes of the shared PSLGs") else { return Vec::new() };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "poly"))
        .collect();
    files.sort();
    files.iter().map(|f| (format!("shared {}", name(f)), shared_quality(f))).collect()
}

fn name(f: &Path) -> String {
    f.file_name().unwrap().to_string_lossy().into_owned()
}

fn shared_quality(f: &Path) -> String {
    let text = std::fs::read_to_string(f).unwrap();
    match lepp::formats::read_poly(&f.display().to_string(), &text, None) {
        Ok(poly) => match Mesh::from_pslg(&poly.pslg) {
            Ok(_) => quality(&poly.pslg, 25.0, 0.0, Strategy::Improved),
            Err(e) => format!("error: {e}"),
        },
        Err(e) => format!("error: {e}"),
    }
}

#[test]
fn every_output_array_matches_the_golden_hashes() {
    let golden_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden.txt");
    let mut now = workloads();
    let shared = shared_workloads();
    let have_shared = !shared.is_empty();
    now.extend(shared);
    if std::env::var_os("LEPP_BLESS").is_some() {
        let text: String = now.iter().map(|(k, v)| format!("{k}\t{v}\n")).collect();
        std::fs::write(&golden_path, text).unwrap();
        return;
    }
    let text = std::fs::read_to_string(&golden_path).expect("tests/golden.txt (LEPP_BLESS=1 writes it)");
    let golden: BTreeMap<&str, &str> = text.lines().filter_map(|l| l.split_once('\t')).collect();
    let mut wrong = Vec::new();
    for (k, v) in &now {
        match golden.get(k.as_str()) {
            Some(g) if g == v => {}
            Some(g) => wrong.push(format!("{k}: {v}, golden {g}")),
            None => wrong.push(format!("{k}: {v}, not in golden.txt")),
        }
    }
    let computed: Vec<&str> = now.iter().map(|(k, _)| k.as_str()).collect();
    for k in golden.keys() {
        if !computed.contains(k) && (have_shared || !k.starts_with("shared ")) {
            wrong.push(format!("{k}: in golden.txt but not computed"));
        }
    }
    assert!(wrong.is_empty(), "{} of {} hashes differ:\n{}", wrong.len(), now.len(), wrong.join("\n"));
}
