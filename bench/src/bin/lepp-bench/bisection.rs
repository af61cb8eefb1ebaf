//! `lepp-bench bisection`: the refine call on the peer benchmark's workloads
//! (a) all of 250k, (b) 10 % random of 250k, (c) 20 rounds around a point on
//! 2k, (d) 10 rounds of 10 % random from 10k. Only mark + refine is timed.
//!
//! `--threads 1,2` times every workload at each thread count
//! ([`Mesh::set_num_threads`]), the counts taking turns repetition by
//! repetition, so the machine's noise falls on all of them alike; each row
//! records its thread count and a hash of its output arrays, which must not
//! depend on it.

use crate::cli::{check_flags, option, CliError};
use crate::noteln;
use lepp::generate::{self, Rng};
use lepp::geometry::distance_to_triangle;
use lepp::mesh::MAX_THREADS;
use lepp::{Mesh, NONE};
use std::path::Path;
use std::time::Instant;

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &["--skip-d"], &["--input", "--json", "--probe-memory", "--threads", "--reps"])?;
    let input = option(args, "--input")?;
    let threads = thread_counts(option(args, "--threads")?.unwrap_or("1"))?;
    if let Some(w) = option(args, "--probe-memory")? {
        let &[t] = threads.as_slice() else {
            return Err(CliError::Usage("--probe-memory takes one thread count".into()));
        };
        return probe_memory(w, input, t);
    }
    let reps = match option(args, "--reps")? {
        None => 3,
        Some(r) => r.parse().ok().filter(|&r| r >= 1).ok_or_else(|| CliError::Usage(format!("--reps {r:?}")))?,
    };
    let json = option(args, "--json")?;
    let skip_d = args.contains(&"--skip-d");
    let inputs = Inputs::load(input)?;
    let all: Vec<u32> = (0..inputs.m250k.num_triangles() as u32).collect();
    let mut rows = workload_once("a_global", &inputs.m250k, &all, &threads, reps);
    rows.extend(workload_once("b_random10", &inputs.m250k, &inputs.marks_b, &threads, reps));
    rows.extend(workload_point(&inputs.m2k, &threads, reps));
    if !skip_d {
        rows.extend(workload_rounds(&inputs.m10k, &threads, reps));
    }
    for r in rows.iter_mut().filter(|r| r.workload == "a_global" || r.workload == "b_random10") {
        r.peak = measure_peak(&r.workload[..1], input, r.threads);
    }
    print_table(&rows, &threads, &inputs.source, reps)?;
    single_marks_on_a_large_mesh(&threads)?;
    if let Some(path) = json {
        let text: String = rows.iter().map(|r| r.json() + "\n").collect();
        std::fs::write(path, text).map_err(|e| CliError::Failed(format!("{path}: {e}")))?;
    }
    Ok(())
}

/// `N` or `N,M,...`: distinct thread counts in 1..=[`MAX_THREADS`], in the
/// order given.
fn thread_counts(s: &str) -> Result<Vec<usize>, CliError> {
    let bad =
        || CliError::Usage(format!("--threads {s:?}: thread counts 1 to {MAX_THREADS}, distinct, comma-separated"));
    let mut v = Vec::new();
    for w in s.split(',') {
        let n: usize = w.trim().parse().map_err(|_| bad())?;
        if n == 0 || n > MAX_THREADS || v.contains(&n) {
            return Err(bad());
        }
        v.push(n);
    }
    Ok(v)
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
    threads: usize,
    tri_in: usize,
    tri_out: usize,
    verts_out: usize,
    marked: usize,
    time_s: f64,
    /// Every repetition's time, in the order run.
    times: Vec<f64>,
    min_angle: f64,
    mean_min_angle: f64,
    reps: usize,
    /// [`output_hash`] of the first repetition's output.
    hash: u64,
    /// Whether every repetition's output hashed alike.
    stable: bool,
    peak: Option<Peak>,
}

/// Peak resident memory of one refine call ([`measure_peak`]).
struct Peak {
    bytes: f64,
    per_tri: f64,
    /// peak / (64 B per output triangle + 24 B per output vertex)
    of_budget: f64,
}

impl Row {
    fn ns_per_new(&self) -> f64 {
        self.time_s * 1e9 / (self.tri_out - self.tri_in).max(1) as f64
    }

    fn json(&self) -> String {
        let peak = match &self.peak {
            Some(p) => format!(
                ", \"peak_bytes\": {:.0}, \"peak_bytes_per_tri\": {:.2}, \"peak_over_budget\": {:.3}",
                p.bytes, p.per_tri, p.of_budget
            ),
            None => String::new(),
        };
        format!(
            "{{\"peer\": \"lepp\", \"workload\": \"{}\", \"threads\": {}, \"tri_in\": {}, \"tri_out\": {}, \"verts_out\": {}, \
             \"marked\": {}, \"time_s\": {:.9}, \"ns_per_new_tri\": {:.1}, \"min_angle\": {:.4}, \"mean_min_angle\": {:.4}, \
             \"reps\": {}, \"time_s_all\": [{}], \"output_hash\": \"{:016x}\", \"output_stable\": {}{peak}}}",
            self.workload,
            self.threads,
            self.tri_in,
            self.tri_out,
            self.verts_out,
            self.marked,
            self.time_s,
            self.ns_per_new(),
            self.min_angle,
            self.mean_min_angle,
            self.reps,
            self.times.iter().map(|t| format!("{t:.9}")).collect::<Vec<_>>().join(", "),
            self.hash,
            self.stable
        )
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// FNV-1a over the output arrays a caller reads: vertices, triangles,
/// neighbours, edge markers and the parents of the last call's new
/// triangles and vertices. Equal for every thread count, or the threaded
/// refinement is wrong.
fn output_hash(m: &Mesh) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |w: u64| h = (h ^ w).wrapping_mul(0x0100_0000_01b3);
    let pair = |a: u32, b: u32| u64::from(a) | u64::from(b) << 32;
    eat(pair(m.num_vertices() as u32, m.num_triangles() as u32));
    for p in m.vertices() {
        eat(p[0].to_bits());
        eat(p[1].to_bits());
    }
    for t in 0..m.num_triangles() as u32 {
        let (v, n, k) = (m.triangle(t), m.neighbors(t), m.edge_markers(t));
        eat(pair(v[0], v[1]));
        eat(pair(v[2], n[0]));
        eat(pair(n[1], n[2]));
        eat(pair(k[0] as u32, k[1] as u32));
        eat(pair(k[2] as u32, m.triangle_parent(t)));
    }
    for v in m.previous_num_vertices() as u32..m.num_vertices() as u32 {
        let [a, b] = m.vertex_parents(v);
        eat(pair(a, b));
    }
    h
}

/// Times `once` on a fresh copy of `input` set to each thread count,
/// `reps` times over, the counts taking turns: in the order given on even
/// repetitions, reversed on odd ones, so noise (and the first run's fresh
/// pages) falls on all of them alike. `once` returns its timed seconds and
/// the number of marks it refined. One row per thread count: the median
/// time, the size and quality of the last output, the output hash.
fn interleaved(
    name: &str,
    input: &Mesh,
    threads: &[usize],
    reps: usize,
    mut once: impl FnMut(&mut Mesh) -> (f64, usize),
) -> Vec<Row> {
    let mut times = vec![Vec::new(); threads.len()];
    let mut hashes = vec![Vec::new(); threads.len()];
    let mut rows: Vec<Option<Row>> = threads.iter().map(|_| None).collect();
    // The last output stays alive until the next run has finished, as it did
    // when this timed one thread count: the next run gets fresh pages too.
    let mut previous = None;
    for r in 0..reps {
        let mut order: Vec<usize> = (0..threads.len()).collect();
        if r % 2 == 1 {
            order.reverse();
        }
        for k in order {
            let mut m = input.clone();
            m.set_num_threads(threads[k] as i64).unwrap();
            let (time_s, marked) = once(&mut m);
            times[k].push(time_s);
            hashes[k].push(output_hash(&m));
            if r + 1 == reps {
                let q = lepp::quality::mesh_quality(&m);
                rows[k] = Some(Row {
                    workload: name.into(),
                    threads: threads[k],
                    tri_in: input.num_triangles(),
                    tri_out: m.num_triangles(),
                    verts_out: m.num_vertices(),
                    marked,
                    time_s: 0.0,
                    times: Vec::new(),
                    min_angle: q.min_angle.min,
                    mean_min_angle: q.min_angle.mean,
                    reps,
                    hash: 0,
                    stable: false,
                    peak: None,
                });
            }
            previous = Some(m);
        }
    }
    drop(previous);
    let mut out = Vec::new();
    for ((row, times), hashes) in rows.into_iter().zip(times).zip(hashes) {
        let mut row = row.expect("the last repetition ran at every thread count");
        row.time_s = median(times.clone());
        row.times = times;
        row.hash = hashes[0];
        row.stable = hashes.iter().all(|&h| h == hashes[0]);
        out.push(row);
    }
    out
}

/// Marks `targets` on a fresh copy of `input` and refines; median of `reps`.
fn workload_once(name: &str, input: &Mesh, targets: &[u32], threads: &[usize], reps: usize) -> Vec<Row> {
    interleaved(name, input, threads, reps, |m| {
        let t0 = Instant::now();
        m.mark(targets).expect("targets are in range");
        m.refine();
        (t0.elapsed().as_secs_f64(), targets.len())
    })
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
/// calls (marking by geometry is untimed, as for the peers); median of `reps`.
fn workload_point(input: &Mesh, threads: &[usize], reps: usize) -> Vec<Row> {
    interleaved("c_point", input, threads, reps, |m| timed_rounds(m, 20, |m, _| around_point(m, [0.3, 0.7])))
}

/// `rounds` refine calls on the targets `pick` chooses from the current mesh
/// (given the round): the time of the mark and refine calls only, and the
/// marks in all.
fn timed_rounds(m: &mut Mesh, rounds: u64, mut pick: impl FnMut(&Mesh, u64) -> Vec<u32>) -> (f64, usize) {
    let mut total = 0.0;
    let mut marked = 0;
    for r in 0..rounds {
        let targets = pick(m, r);
        marked += targets.len();
        let t0 = Instant::now();
        m.mark(&targets).expect("in range");
        m.refine();
        total += t0.elapsed().as_secs_f64();
    }
    (total, marked)
}

/// (d): 10 rounds of marking 10 % random triangles of the current mesh;
/// time = sum of the 10 calls; median of `reps` (one run per thread count
/// would give the first count the cold pages: 45 ms against 23 at 1, 2).
fn workload_rounds(input: &Mesh, threads: &[usize], reps: usize) -> Vec<Row> {
    interleaved("d_random_rounds", input, threads, reps, |m| {
        timed_rounds(m, 10, |m, r| {
            let n = m.num_triangles();
            Rng::new(1000 + r).sample(n, (n as f64 * 0.1).round() as usize)
        })
    })
}

/// Runs `lepp-bench bisection --probe-memory W --threads T` in a child
/// process, so the peak is that of one refine call alone.
fn measure_peak(workload: &str, input: Option<&str>, threads: usize) -> Option<Peak> {
    let exe = std::env::current_exe().ok()?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["bisection", "--probe-memory", workload, "--threads", &threads.to_string()]);
    if let Some(d) = input {
        cmd.args(["--input", d]);
    }
    let out = cmd.output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut it = text.split_whitespace().map(|w| w.parse::<f64>().ok());
    Some(Peak { bytes: it.next()??, per_tri: it.next()??, of_budget: it.next()?? })
}

/// Child side of [`measure_peak`]: resident memory before loading, peak
/// resident memory during the refine call at `threads` threads (peak counter
/// reset just before). Prints the growth in bytes, per output triangle and
/// over the budget.
fn probe_memory(workload: &str, input: Option<&str>, threads: usize) -> Result<(), CliError> {
    let base = proc_status_kib("VmRSS").ok_or_else(|| CliError::Failed("no /proc/self/status".into()))?;
    let inputs = Inputs::load(input)?;
    let Inputs { m250k: mut m, marks_b, .. } = inputs; // the small meshes are < 1 MB
    let targets: Vec<u32> = match workload {
        "a" => (0..m.num_triangles() as u32).collect(),
        "b" => marks_b,
        _ => return Err(CliError::Usage(format!("--probe-memory takes a or b, not {workload}"))),
    };
    m.set_num_threads(threads as i64).unwrap();
    // Writing 5 to clear_refs resets VmHWM to the current RSS (Linux >= 4.0).
    std::fs::write("/proc/self/clear_refs", "5").map_err(|e| CliError::Failed(format!("clear_refs: {e}")))?;
    m.mark(&targets).expect("in range");
    m.refine();
    let peak = proc_status_kib("VmHWM").ok_or_else(|| CliError::Failed("no VmHWM".into()))?;
    let bytes = (peak.saturating_sub(base) * 1024) as f64;
    let budget = 64.0 * m.num_triangles() as f64 + 24.0 * m.num_vertices() as f64;
    noteln!("{bytes:.0} {:.2} {:.4}", bytes / m.num_triangles() as f64, bytes / budget)?;
    Ok(())
}

fn proc_status_kib(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn thread_words(threads: &[usize]) -> String {
    let list: Vec<String> = threads.iter().map(usize::to_string).collect();
    let s = if threads == [1] { "" } else { "s" };
    format!("{} thread{s}", list.join(", "))
}

fn print_table(rows: &[Row], threads: &[usize], source: &str, reps: usize) -> Result<(), CliError> {
    let turns = if threads.len() > 1 { ", taking turns" } else { "" };
    noteln!("# lepp bench bisection — refine call only, {}{turns}\n", thread_words(threads))?;
    noteln!("Input: {source}. Time: median of {reps} fresh runs.\n")?;
    noteln!("| workload | threads | tri in | marked | tri out | verts out | time s (reps) | ns / new tri | min α ° | mean min α ° | peak B/tri (÷ budget) | output hash |")?;
    noteln!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")?;
    for r in rows {
        let peak = r.peak.as_ref().map_or("-".to_string(), |p| format!("{:.1} ({:.2})", p.per_tri, p.of_budget));
        let unstable = if r.stable { "" } else { " (differs between runs!)" };
        noteln!(
            "| {} | {} | {} | {} | {} | {} | {:.4} ({}) | {:.1} | {:.2} | {:.2} | {peak} | {:016x}{unstable} |",
            r.workload,
            r.threads,
            r.tri_in,
            r.marked,
            r.tri_out,
            r.verts_out,
            r.time_s,
            r.reps,
            r.ns_per_new(),
            r.min_angle,
            r.mean_min_angle,
            r.hash
        )?;
    }
    noteln!("\nBudget = 64 bytes per triangle + 24 per vertex of the output; peak = resident memory during the call.")?;
    // Against the fewest threads (1 in the benchmark's runs).
    let fewest = threads.iter().copied().min().unwrap_or(1);
    for r in rows.iter().filter(|r| r.threads != fewest) {
        let Some(base) = rows.iter().find(|b| b.workload == r.workload && b.threads == fewest) else { continue };
        if r.hash != base.hash {
            noteln!(
                "WARNING: {} at {}: output differs from {}",
                r.workload,
                thread_words(&[r.threads]),
                thread_words(&[base.threads])
            )?;
        }
        if let (Some(p), Some(q)) = (&r.peak, &base.peak) {
            noteln!(
                "{} at {}: peak {:+.0} KiB against {} (what the extra threads hold)",
                r.workload,
                thread_words(&[r.threads]),
                (p.bytes - q.bytes) / 1024.0,
                thread_words(&[base.threads])
            )?;
        }
    }
    Ok(())
}

/// (e): the cost of a refine call must follow the marks, not the mesh: one
/// marked triangle per call on a ~1M-triangle mesh, 2000 calls per thread
/// count in a row, the thread counts taking turns call by call on the one mesh.
fn single_marks_on_a_large_mesh(threads: &[usize]) -> Result<(), CliError> {
    let mut m = generate::jittered_grid(708, 1);
    let n0 = m.num_triangles();
    let mut rng = Rng::new(77);
    let mut times = vec![Vec::new(); threads.len()];
    for _ in 0..2000 {
        for (k, &n) in threads.iter().enumerate() {
            m.set_num_threads(n as i64).unwrap();
            let t = rng.below(m.num_triangles()) as u32;
            let t0 = Instant::now();
            m.mark(&[t]).expect("in range");
            m.refine();
            times[k].push(t0.elapsed().as_secs_f64());
        }
    }
    for (times, &n) in times.into_iter().zip(threads) {
        let total: f64 = times.iter().sum();
        let worst = times.iter().copied().fold(0.0, f64::max);
        noteln!(
            "\n(e) one marked triangle per call on a {n0}-triangle mesh, 2000 calls at {}: median {:.2} µs, mean {:.2} µs, max {:.1} µs per call",
            thread_words(&[n]),
            median(times) * 1e6,
            total / 2000.0 * 1e6,
            worst * 1e6
        )?;
    }
    Ok(())
}
