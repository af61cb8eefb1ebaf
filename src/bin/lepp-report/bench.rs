//! `lepp-report bench bisection`: the refine call on the peer benchmark's workloads
//! (a) all of 250k, (b) 10 % random of 250k, (c) 20 rounds around a point on
//! 2k, (d) 10 rounds of 10 % random from 10k. Only mark + refine is timed.

use crate::cli::{check_flags, option, CliError};
use lepp::generate::{self, Rng};
use lepp::geometry::distance_to_triangle;
use lepp::{Mesh, NONE};
use std::path::Path;
use std::time::Instant;

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &["--skip-d"], &["--input", "--json", "--probe-memory"])?;
    let input = option(args, "--input")?;
    if let Some(w) = option(args, "--probe-memory")? {
        return probe_memory(w, input);
    }
    let json = option(args, "--json")?;
    let skip_d = args.contains(&"--skip-d");
    let inputs = Inputs::load(input)?;
    let mut rows = vec![
        workload_once("a_global", &inputs.m250k, &(0..inputs.m250k.num_triangles() as u32).collect::<Vec<_>>()),
        workload_once("b_random10", &inputs.m250k, &inputs.marks_b),
        workload_point(&inputs.m2k),
    ];
    if !skip_d {
        rows.push(workload_rounds(&inputs.m10k));
    }
    for r in rows.iter_mut().take(2) {
        r.peak_bytes = measure_peak(&r.workload[..1], input);
    }
    print_table(&rows, &inputs.source);
    single_marks_on_a_large_mesh();
    if let Some(path) = json {
        let text: String = rows.iter().map(|r| r.json() + "\n").collect();
        std::fs::write(path, text).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    }
    Ok(())
}

struct Inputs {
    source: String,
    m250k: Mesh,
    m10k: Mesh,
    m2k: Mesh,
    marks_b: Vec<u32>,
}

impl Inputs {
    fn load(dir: Option<&str>) -> Result<Inputs, CliError> {
        match dir {
            Some(d) => {
                let dir = Path::new(d);
                let m250k = read_mesh(&dir.join("mesh_250k.bin"))?;
                let marks_b = read_marks(&dir.join("marks_b.bin"))?;
                Ok(Inputs {
                    source: format!("meshes of the peer harness read from {d}"),
                    m10k: read_mesh(&dir.join("mesh_10k.bin"))?,
                    m2k: read_mesh(&dir.join("mesh_2k.bin"))?,
                    m250k,
                    marks_b,
                })
            }
            None => {
                let m250k = generate::jittered_grid(355, 0);
                let k = m250k.num_triangles() / 10;
                let mut marks_b = Rng::new(12345).sample(m250k.num_triangles(), k);
                marks_b.sort_unstable();
                Ok(Inputs {
                    source: "jittered-grid Delaunay meshes built in code (355², 72², 33² points)".into(),
                    m10k: generate::jittered_grid(72, 0),
                    m2k: generate::jittered_grid(33, 0),
                    m250k,
                    marks_b,
                })
            }
        }
    }
}

fn read_file(path: &Path) -> Result<Vec<u8>, CliError> {
    std::fs::read(path).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))
}

fn header(bytes: &[u8], magic: &[u8; 8], path: &Path) -> Result<(), CliError> {
    if bytes.len() < 8 || &bytes[..8] != magic {
        return Err(CliError::Failed(format!("{}: not a {} file", path.display(), String::from_utf8_lossy(magic))));
    }
    Ok(())
}

fn u64_at(b: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"))
}

fn read_mesh(path: &Path) -> Result<Mesh, CliError> {
    let b = read_file(path)?;
    header(&b, b"LEPPMSH1", path)?;
    let bad = || CliError::Failed(format!("{}: truncated", path.display()));
    if b.len() < 24 {
        return Err(bad());
    }
    let (nv, nt) = (u64_at(&b, 8) as usize, u64_at(&b, 16) as usize);
    let (xy_end, tri_end) = (24 + 16 * nv, 24 + 16 * nv + 12 * nt);
    if b.len() != tri_end {
        return Err(bad());
    }
    let f = |c: &[u8]| f64::from_le_bytes(c.try_into().expect("8"));
    let xy: Vec<[f64; 2]> = b[24..xy_end].chunks_exact(16).map(|c| [f(&c[..8]), f(&c[8..])]).collect();
    // Indices are i32 on file: a negative one reads as a huge u32, refused as out of range.
    let i = |c: &[u8]| u32::from_le_bytes(c.try_into().expect("4"));
    let tri: Vec<[u32; 3]> = b[xy_end..].chunks_exact(12).map(|c| [i(&c[..4]), i(&c[4..8]), i(&c[8..])]).collect();
    Mesh::from_triangles(xy, &tri).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))
}

fn read_marks(path: &Path) -> Result<Vec<u32>, CliError> {
    let b = read_file(path)?;
    header(&b, b"LEPPIDX1", path)?;
    let n = u64_at(&b, 8) as usize;
    if b.len() != 16 + 4 * n {
        return Err(CliError::Failed(format!("{}: truncated", path.display())));
    }
    Ok(b[16..].chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().expect("4"))).collect())
}

struct Row {
    workload: String,
    tri_in: usize,
    tri_out: usize,
    verts_out: usize,
    marked: usize,
    time_s: f64,
    min_angle: f64,
    mean_min_angle: f64,
    reps: usize,
    peak_bytes: Option<(f64, f64)>,
}

impl Row {
    fn new(workload: &str, input: &Mesh, out: &Mesh, marked: usize, time_s: f64, reps: usize) -> Row {
        let q = lepp::quality::mesh_quality(out);
        Row {
            workload: workload.into(),
            tri_in: input.num_triangles(),
            tri_out: out.num_triangles(),
            verts_out: out.num_vertices(),
            marked,
            time_s,
            min_angle: q.min_angle.min,
            mean_min_angle: q.min_angle.mean,
            reps,
            peak_bytes: None,
        }
    }

    fn ns_per_new(&self) -> f64 {
        self.time_s * 1e9 / (self.tri_out - self.tri_in).max(1) as f64
    }

    fn json(&self) -> String {
        let peak = match self.peak_bytes {
            Some((per_tri, budget)) => {
                format!(", \"peak_bytes_per_tri\": {per_tri:.2}, \"peak_over_budget\": {budget:.3}")
            }
            None => String::new(),
        };
        format!(
            "{{\"peer\": \"lepp\", \"workload\": \"{}\", \"tri_in\": {}, \"tri_out\": {}, \"verts_out\": {}, \"marked\": {}, \
             \"time_s\": {:.6}, \"ns_per_new_tri\": {:.1}, \"min_angle\": {:.4}, \"mean_min_angle\": {:.4}, \"reps\": {}{peak}}}",
            self.workload,
            self.tri_in,
            self.tri_out,
            self.verts_out,
            self.marked,
            self.time_s,
            self.ns_per_new(),
            self.min_angle,
            self.mean_min_angle,
            self.reps
        )
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Marks `targets` on a fresh copy of `input` and refines; median of 3.
fn workload_once(name: &str, input: &Mesh, targets: &[u32]) -> Row {
    let mut times = Vec::new();
    let mut out = None;
    for _ in 0..3 {
        let mut m = input.clone();
        let t0 = Instant::now();
        m.mark(targets).expect("targets are in range");
        m.refine();
        times.push(t0.elapsed().as_secs_f64());
        out = Some(m);
    }
    let out = out.expect("three repetitions ran");
    Row::new(name, input, &out, targets.len(), median(times), 3)
}

/// Triangles whose closed set contains `p`, plus their edge neighbours.
fn around_point(m: &Mesh, p: [f64; 2]) -> Vec<u32> {
    let mut hit: Vec<u32> =
        (0..m.num_triangles() as u32).filter(|&t| distance_to_triangle(&m.points(t), p) == 0.0).collect();
    let near: Vec<u32> = hit.iter().flat_map(|&t| m.neighbors(t)).filter(|&n| n != NONE).collect();
    hit.extend(near);
    hit.sort_unstable();
    hit.dedup();
    hit
}

/// (c): 20 rounds of refining around (0.3, 0.7); time = sum of the refine
/// calls (marking by geometry is untimed, as for the peers); median of 3.
fn workload_point(input: &Mesh) -> Row {
    let mut times = Vec::new();
    let mut last = None;
    let mut marked = 0;
    for _ in 0..3 {
        let mut m = input.clone();
        let mut total = 0.0;
        marked = 0;
        for _ in 0..20 {
            let targets = around_point(&m, [0.3, 0.7]);
            marked += targets.len();
            let t0 = Instant::now();
            m.mark(&targets).expect("in range");
            m.refine();
            total += t0.elapsed().as_secs_f64();
        }
        times.push(total);
        last = Some(m);
    }
    Row::new("c_point", input, &last.expect("ran"), marked, median(times), 3)
}

/// (d): 10 rounds of marking 10 % random triangles of the current mesh.
fn workload_rounds(input: &Mesh) -> Row {
    let mut m = input.clone();
    let mut total = 0.0;
    let mut marked = 0;
    for r in 0..10u64 {
        let n = m.num_triangles();
        let targets = Rng::new(1000 + r).sample(n, (n as f64 * 0.1).round() as usize);
        marked += targets.len();
        let t0 = Instant::now();
        m.mark(&targets).expect("in range");
        m.refine();
        total += t0.elapsed().as_secs_f64();
    }
    Row::new("d_random_rounds", input, &m, marked, total, 1)
}

/// Runs `lepp-report bench bisection --probe-memory W` in a child process, so the
/// peak is that of one refine call alone. Returns (bytes per output
/// triangle, peak / (64 B per triangle + 24 B per vertex)).
fn measure_peak(workload: &str, input: Option<&str>) -> Option<(f64, f64)> {
    let exe = std::env::current_exe().ok()?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["bench", "bisection", "--probe-memory", workload]);
    if let Some(d) = input {
        cmd.args(["--input", d]);
    }
    let out = cmd.output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut it = text.split_whitespace().map(|w| w.parse::<f64>().ok());
    Some((it.next()??, it.next()??))
}

/// Child side of [`measure_peak`]: resident memory before loading, peak
/// resident memory during the refine call (peak counter reset just before).
fn probe_memory(workload: &str, input: Option<&str>) -> Result<(), CliError> {
    let base = proc_status_kib("VmRSS").ok_or_else(|| CliError::Failed("no /proc/self/status".into()))?;
    let inputs = Inputs::load(input)?;
    let Inputs { m250k: mut m, marks_b, .. } = inputs; // the small meshes are < 1 MB
    let targets: Vec<u32> = match workload {
        "a" => (0..m.num_triangles() as u32).collect(),
        "b" => marks_b,
        _ => return Err(CliError::Usage(format!("--probe-memory takes a or b, not {workload}"))),
    };
    // Writing 5 to clear_refs resets VmHWM to the current RSS (Linux >= 4.0).
    std::fs::write("/proc/self/clear_refs", "5").map_err(|e| CliError::Failed(format!("clear_refs: {e}")))?;
    m.mark(&targets).expect("in range");
    m.refine();
    let peak = proc_status_kib("VmHWM").ok_or_else(|| CliError::Failed("no VmHWM".into()))?;
    let bytes = (peak.saturating_sub(base) * 1024) as f64;
    let budget = 64.0 * m.num_triangles() as f64 + 24.0 * m.num_vertices() as f64;
    println!("{:.2} {:.4}", bytes / m.num_triangles() as f64, bytes / budget);
    Ok(())
}

fn proc_status_kib(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn print_table(rows: &[Row], source: &str) {
    println!("# lepp bench bisection — refine call only, single thread\n");
    println!("Input: {source}.\n");
    println!("| workload | tri in | marked | tri out | verts out | time s (reps) | ns / new tri | min α ° | mean min α ° | peak B/tri (÷ budget) |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        let peak = r.peak_bytes.map_or("-".to_string(), |(b, f)| format!("{b:.1} ({f:.2})"));
        println!(
            "| {} | {} | {} | {} | {} | {:.4} ({}) | {:.1} | {:.2} | {:.2} | {peak} |",
            r.workload,
            r.tri_in,
            r.marked,
            r.tri_out,
            r.verts_out,
            r.time_s,
            r.reps,
            r.ns_per_new(),
            r.min_angle,
            r.mean_min_angle
        );
    }
    println!("\nBudget = 64 bytes per triangle + 24 per vertex of the output; peak = resident memory during the call.");
}

/// (e): the cost of a refine call must follow the marks, not the mesh: one
/// marked triangle per call on a ~1M-triangle mesh, 2000 calls in a row.
fn single_marks_on_a_large_mesh() {
    let mut m = generate::jittered_grid(708, 1);
    let n0 = m.num_triangles();
    let mut rng = Rng::new(77);
    let mut times = Vec::new();
    for _ in 0..2000 {
        let t = rng.below(m.num_triangles()) as u32;
        let t0 = Instant::now();
        m.mark(&[t]).expect("in range");
        m.refine();
        times.push(t0.elapsed().as_secs_f64());
    }
    let total: f64 = times.iter().sum();
    let worst = times.iter().copied().fold(0.0, f64::max);
    println!(
        "\n(e) one marked triangle per call on a {n0}-triangle mesh, 2000 calls: median {:.2} µs, mean {:.2} µs, max {:.1} µs per call",
        median(times) * 1e6,
        total / 2000.0 * 1e6,
        worst * 1e6
    );
}
