//! `lepp-bench bisection3d`: [`TetMesh::refine`] on the 3-D peer
//! benchmark's workloads (bench/refinement3d/run.sh), on one input file that
//! every peer reads:
//!
//! - `--write-input FILE --n N`: the Kuhn cube of `N`^3 cells x 6
//!   tetrahedra, interior vertices jittered by 0.15 h (seeded), written as
//!   `LEPPTET1` (magic, u64 vertex count, u64 tetrahedron count, x y z f64
//!   per vertex, 4 u32 corners per tetrahedron, little-endian);
//! - `--input FILE`: times (a) `a_all` every tetrahedron marked, (b)
//!   `b_centroid10` the tetrahedra [`centroid_rule`] picks (~10 %), (c)
//!   `c_corner10` 10 rounds marking the tetrahedra containing the corner
//!   (0, 0, 0) ([`at_corner`]). One thread (the 3-D refinement is serial);
//!   only the refine calls are timed (marking is not), median of `--reps`
//!   fresh runs; the smallest dihedral angle in and out, `verify` of the
//!   output, and the peak resident memory of each workload in a fresh
//!   process (`--probe-memory W`, run by this one).
//!
//! The rules are written the same way in bench/refinement3d/peers3d.py, so
//! that every peer refines the same cells whatever its numbering.

use crate::cli::{check_flags, option, CliError};
use crate::noteln;
use lepp::TetMesh;
use std::path::Path;
use std::time::Instant;

const MAGIC: &[u8; 8] = b"LEPPTET1";
const JITTER: f64 = 0.15;
const SEED: u64 = 2026;
const ROUNDS: usize = 10;
/// (name, what it marks)
const WORKLOADS: [(&str, &str); 3] = [
    ("a_all", "every tetrahedron"),
    ("b_centroid10", "the ~10 % the centroid rule picks"),
    ("c_corner10", "10 rounds: the tetrahedra containing the corner (0, 0, 0)"),
];

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &[], &["--input", "--write-input", "--n", "--json", "--reps", "--probe-memory"])?;
    if let Some(path) = option(args, "--write-input")? {
        let n = match option(args, "--n")? {
            None => 55,
            Some(s) => s.parse().ok().filter(|n| (1..=400).contains(n)).ok_or_else(|| bad("--n", s))?,
        };
        return write_input(Path::new(path), n);
    }
    let input = option(args, "--input")?
        .ok_or_else(|| CliError::Usage("bisection3d needs --input FILE or --write-input FILE".into()))?;
    if let Some(w) = option(args, "--probe-memory")? {
        return probe_memory(w, input);
    }
    let reps: usize = match option(args, "--reps")? {
        None => 5,
        Some(r) => r.parse().ok().filter(|&r| r >= 1).ok_or_else(|| bad("--reps", r))?,
    };
    let mesh = read_input(Path::new(input))?;
    let min_in = min_dihedral(&mesh);
    let mut rows = Vec::new();
    for (name, _) in WORKLOADS {
        let mut row = timed(name, &mesh, reps)?;
        row.min_in = min_in;
        row.peak = measure_peak(name, input);
        rows.push(row);
    }
    print_table(&rows, input, reps)?;
    if let Some(path) = option(args, "--json")? {
        let text: String = rows.iter().map(|r| r.json() + "\n").collect();
        std::fs::write(path, text).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    }
    Ok(())
}

fn bad(flag: &str, value: &str) -> CliError {
    CliError::Usage(format!("{flag} {value:?}"))
}

fn write_input(path: &Path, n: usize) -> Result<(), CliError> {
    let mesh = lepp::generate::kuhn_cube(n, JITTER, SEED);
    let mut b = Vec::with_capacity(24 + 24 * mesh.num_vertices() + 16 * mesh.num_tetrahedra());
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&(mesh.num_vertices() as u64).to_le_bytes());
    b.extend_from_slice(&(mesh.num_tetrahedra() as u64).to_le_bytes());
    for p in mesh.vertices() {
        for c in p {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    for t in mesh.tetrahedra() {
        for v in t {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(path, b).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    noteln!(
        "{}: Kuhn cube n={n}, jitter {JITTER} h, seed {SEED}: {} vertices, {} tetrahedra",
        path.display(),
        mesh.num_vertices(),
        mesh.num_tetrahedra()
    )
}

fn read_input(path: &Path) -> Result<TetMesh, CliError> {
    let (points, tets) = read_arrays(path)?;
    TetMesh::from_tetrahedra(points, &tets).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))
}

#[allow(clippy::type_complexity)]
fn read_arrays(path: &Path) -> Result<(Vec<[f64; 3]>, Vec<[u32; 4]>), CliError> {
    let b = std::fs::read(path).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    let fail = |what: &str| CliError::Failed(format!("{}: {what}", path.display()));
    if b.len() < 24 || &b[..8] != MAGIC {
        return Err(fail("not a LEPPTET1 file"));
    }
    let u64_at = |at: usize| u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes")) as usize;
    let (nv, nt) = (u64_at(8), u64_at(16));
    let p_end = nv.checked_mul(24).and_then(|x| x.checked_add(24)).ok_or_else(|| fail("bad header"))?;
    if nt.checked_mul(16).and_then(|x| x.checked_add(p_end)) != Some(b.len()) {
        return Err(fail("truncated"));
    }
    let f = |c: &[u8]| f64::from_le_bytes(c.try_into().expect("8"));
    let u = |c: &[u8]| u32::from_le_bytes(c.try_into().expect("4"));
    let points = b[24..p_end].chunks_exact(24).map(|c| [f(&c[..8]), f(&c[8..16]), f(&c[16..])]).collect();
    let tets = b[p_end..].chunks_exact(16).map(|c| [u(&c[..4]), u(&c[4..8]), u(&c[8..12]), u(&c[12..])]).collect();
    Ok((points, tets))
}

/// The multipliers of the centroid rule (bench/refinement3d/peers3d.py has
/// the same).
const K: [f64; 3] = [1414.21, 1732.05, 2236.07];

/// (b): picks a tetrahedron when frac(K · c) < 0.1, c its centroid, each
/// coordinate the sum of the four corners' sorted values, in that order, over
/// 4: the same bits whatever the corners' order, so every peer picks the
/// same cells.
fn centroid_rule(p: &[[f64; 3]; 4]) -> bool {
    let c = |k: usize| {
        let mut x = [p[0][k], p[1][k], p[2][k], p[3][k]];
        x.sort_by(f64::total_cmp);
        (((x[0] + x[1]) + x[2]) + x[3]) * 0.25
    };
    let s = (c(0) * K[0] + c(1) * K[1]) + c(2) * K[2];
    s - s.floor() < 0.1
}

/// (c): the tetrahedron has the corner (0, 0, 0) of the cube as a corner.
fn at_corner(p: &[[f64; 3]; 4]) -> bool {
    p.contains(&[0.0; 3])
}

/// Marks and refines workload `name` on `m` (one call, or the rounds of c):
/// the refine calls' seconds and the number of marks.
fn refine_workload(name: &str, m: &mut TetMesh) -> (f64, usize) {
    let once = |m: &mut TetMesh, pick: &dyn Fn(&[[f64; 3]; 4]) -> bool| {
        m.mark_where(|_, p| pick(p));
        let marked = m.num_marked();
        let t0 = Instant::now();
        let stats = m.refine();
        let dt = t0.elapsed().as_secs_f64();
        assert!(stats.is_complete(), "no budget was given");
        (dt, marked)
    };
    match name {
        "a_all" => once(m, &|_| true),
        "b_centroid10" => once(m, &centroid_rule),
        _ => (0..ROUNDS).map(|_| once(m, &at_corner)).fold((0.0, 0), |(t, k), (dt, dk)| (t + dt, k + dk)),
    }
}

struct Row {
    workload: String,
    tet_in: usize,
    marked: usize,
    tet_out: usize,
    verts_out: usize,
    time_s: f64,
    times: Vec<f64>,
    min_in: f64,
    min_out: f64,
    verified: Result<(), String>,
    peak: Option<(f64, f64)>,
}

impl Row {
    fn new_tets(&self) -> usize {
        self.tet_out - self.tet_in
    }

    fn json(&self) -> String {
        let peak = match self.peak {
            Some((b, per)) => format!(", \"peak_bytes\": {b:.0}, \"peak_bytes_per_tet\": {per:.2}"),
            None => String::new(),
        };
        let times: Vec<String> = self.times.iter().map(|t| format!("{t:.9}")).collect();
        format!(
            "{{\"peer\": \"lepp\", \"workload\": \"{}\", \"threads\": 1, \"tet_in\": {}, \"marked\": {}, \"tet_out\": {}, \
             \"verts_out\": {}, \"time_s\": {:.9}, \"time_s_all\": [{}], \"min_dihedral_in\": {:.4}, \
             \"min_dihedral_out\": {:.4}, \"conforming\": {}, \"verify\": \"{}\"{peak}}}",
            self.workload,
            self.tet_in,
            self.marked,
            self.tet_out,
            self.verts_out,
            self.time_s,
            times.join(", "),
            self.min_in,
            self.min_out,
            self.verified.is_ok(),
            self.verified.as_ref().err().map_or("ok".into(), |e| e.replace('"', "'")),
        )
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `reps` fresh copies of `input` through the workload; the last output is
/// measured and verified (untimed). The previous output stays alive until
/// the next run has finished, so every run gets fresh pages.
fn timed(name: &str, input: &TetMesh, reps: usize) -> Result<Row, CliError> {
    let mut times = Vec::new();
    let mut previous: Option<TetMesh> = None;
    let mut marked = 0;
    let mut sizes = Vec::new();
    for _ in 0..reps {
        let mut m = input.clone();
        let (dt, k) = refine_workload(name, &mut m);
        times.push(dt);
        marked = k;
        sizes.push(m.num_tetrahedra());
        previous = Some(m);
    }
    let m = previous.expect("reps >= 1");
    if sizes.iter().any(|&s| s != sizes[0]) {
        return Err(CliError::Failed(format!("{name}: the output size differs between runs: {sizes:?}")));
    }
    Ok(Row {
        workload: name.into(),
        tet_in: input.num_tetrahedra(),
        marked,
        tet_out: m.num_tetrahedra(),
        verts_out: m.num_vertices(),
        time_s: median(times.clone()),
        times,
        min_in: 0.0,
        min_out: min_dihedral(&m),
        verified: m.verify().map_err(|e| e.to_string()),
        peak: None,
    })
}

/// Smallest dihedral angle of the mesh in degrees: at each edge, pi minus
/// the angle between the outward normals of the two faces meeting there.
fn min_dihedral(m: &TetMesh) -> f64 {
    (0..m.num_tetrahedra() as u32).map(|t| tet_min_dihedral(&m.points(t))).fold(f64::INFINITY, f64::min).to_degrees()
}

fn tet_min_dihedral(p: &[[f64; 3]; 4]) -> f64 {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross =
        |a: [f64; 3], b: [f64; 3]| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    // Outward unit normal of the face opposite corner i.
    let normal = |i: usize| {
        let f: Vec<[f64; 3]> = (0..4).filter(|&j| j != i).map(|j| p[j]).collect();
        let mut n = cross(sub(f[1], f[0]), sub(f[2], f[0]));
        if dot(n, sub(f[0], p[i])) < 0.0 {
            n = n.map(|c| -c);
        }
        let len = dot(n, n).sqrt();
        n.map(|c| c / len)
    };
    let n: [[f64; 3]; 4] = std::array::from_fn(normal);
    let mut min = std::f64::consts::PI;
    for i in 0..4 {
        for j in i + 1..4 {
            min = min.min(std::f64::consts::PI - dot(n[i], n[j]).clamp(-1.0, 1.0).acos());
        }
    }
    min
}

/// Runs `lepp-bench bisection3d --probe-memory W --input FILE` in a child
/// process: (peak bytes, bytes per output tetrahedron).
fn measure_peak(workload: &str, input: &str) -> Option<(f64, f64)> {
    let exe = std::env::current_exe().ok()?;
    let out = std::process::Command::new(exe)
        .args(["bisection3d", "--probe-memory", workload, "--input", input])
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut it = text.split_whitespace().map(|w| w.parse::<f64>().ok());
    Some((it.next()??, it.next()??))
}

/// Child side of [`measure_peak`]: resident memory before loading; the
/// mesh built and the file's arrays dropped, the peak counter reset; the
/// marks and refine calls of the workload; prints the peak minus the
/// resident memory before loading, in bytes and per output tetrahedron.
fn probe_memory(workload: &str, input: &str) -> Result<(), CliError> {
    if !WORKLOADS.iter().any(|(w, _)| *w == workload) {
        return Err(CliError::Usage(format!("--probe-memory {workload:?}")));
    }
    let base = proc_status_kib("VmRSS").ok_or_else(|| CliError::Failed("no /proc/self/status".into()))?;
    let mut m = read_input(Path::new(input))?;
    // Writing 5 to clear_refs resets VmHWM to the current RSS (Linux >= 4.0).
    std::fs::write("/proc/self/clear_refs", "5").map_err(|e| CliError::Failed(format!("clear_refs: {e}")))?;
    refine_workload(workload, &mut m);
    let peak = proc_status_kib("VmHWM").ok_or_else(|| CliError::Failed("no VmHWM".into()))?;
    let bytes = (peak.saturating_sub(base) * 1024) as f64;
    noteln!("{bytes:.0} {:.2}", bytes / m.num_tetrahedra() as f64)
}

fn proc_status_kib(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn print_table(rows: &[Row], input: &str, reps: usize) -> Result<(), CliError> {
    noteln!("# lepp bench bisection3d — refine calls only, 1 thread\n")?;
    noteln!("Input: {input}. Time: median of {reps} fresh runs.\n")?;
    for (name, what) in WORKLOADS {
        noteln!("- {name}: {what}")?;
    }
    noteln!("\n| workload | tet in | marked | tet out | verts out | time s | new tet/s | ns / new tet | min dihedral ° in → out | peak B/tet | verify |")?;
    noteln!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")?;
    for r in rows {
        let peak = r.peak.map_or("-".to_string(), |(_, per)| format!("{per:.1}"));
        let new = r.new_tets().max(1) as f64;
        noteln!(
            "| {} | {} | {} | {} | {} | {:.4} | {:.0} | {:.1} | {:.2} → {:.2} | {peak} | {} |",
            r.workload,
            r.tet_in,
            r.marked,
            r.tet_out,
            r.verts_out,
            r.time_s,
            new / r.time_s,
            r.time_s * 1e9 / new,
            r.min_in,
            r.min_out,
            r.verified.as_ref().map_or_else(|e| format!("FAILED: {e}"), |()| "ok".into())
        )?;
    }
    noteln!("\nPeak = resident memory at its highest during the marks and refine calls (the mesh built, the counter reset), minus that before loading, over the output's tetrahedra.")?;
    Ok(())
}
