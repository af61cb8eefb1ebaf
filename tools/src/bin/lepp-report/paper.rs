//! `lepp-report paper bisection`: the Lepp-Bisection figures of thesis §4.8 next
//! to the published numbers.

use crate::cli::{check_flags, CliError};
use crate::outln;
use lepp::generate::{self, Rng};
use lepp::Mesh;

/// Triangles sampled per mesh for the isolated Avg Lepp* statistic.
const LEPP_SAMPLE: usize = 1000;

/// A published row: mesh, size, avg α, Avg Lepp*, terminal %, QE %.
type Published = (&'static str, f64, f64, f64, f64, f64);
/// A column of Tables 4.4/4.5: its name, our value, the published one.
type Column = (&'static str, fn(&Row) -> f64, fn(&Published) -> f64);

/// Table 4.4 of the thesis: size, avg α, Avg Lepp*, terminal %, QE %.
const TABLE_4_4: [Published; 3] = [
    ("D1k", 1981.0, 29.53, 3.66, 28.82, 44.67),
    ("D5k", 9969.0, 30.36, 3.71, 29.38, 46.37),
    ("D10k", 19976.0, 30.19, 3.68, 29.45, 45.71),
];
/// Table 4.5 of the thesis.
const TABLE_4_5: [Published; 3] = [
    ("D1k", 5670.0, 33.85, 3.10, 41.64, 71.13),
    ("D5k", 28479.0, 34.23, 3.13, 41.11, 72.38),
    ("D10k", 56885.0, 34.62, 3.15, 40.57, 73.39),
];

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &["--quick"], &[])?;
    let quick = args.contains(&"--quick");
    let meshes_per_size = if quick { 1 } else { 10 };
    let global_limit = if quick { 250_000 } else { 1_000_000 };
    outln!("# Lepp-Bisection: thesis §4.8 reproduced (lepp {})\n", env!("CARGO_PKG_VERSION"))?;
    outln!(
        "Meshes: Delaunay triangulations (spade) of n uniform random points in the unit square plus its corners, \
         {meshes_per_size} per size, seeds 1..={meshes_per_size}. Avg Lepp* of a mesh = mean over {LEPP_SAMPLE} \
         random triangles of the input triangles bisected when that triangle alone is refined (Def. 4.11).\n"
    )?;
    let sizes = [1000, 5000, 10000];
    let (mut finals, mut finals_stepwise) = (Vec::new(), Vec::new());
    outln!("## Table 4.4 — initial meshes (lepp | thesis)\n")?;
    print_header()?;
    for (k, &n) in sizes.iter().enumerate() {
        let mut rows = Vec::new();
        let mut refined = Vec::new();
        let mut stepwise = Vec::new();
        for seed in 1..=meshes_per_size as u64 {
            let m = generate::random_delaunay(n, seed);
            rows.push(Row::of(&m, seed));
            stepwise.push(stepwise_refinement(m.clone(), seed));
            refined.push(random_refinement(m, seed));
        }
        print_row(TABLE_4_4[k], &Row::mean(&rows))?;
        finals.push(refined);
        finals_stepwise.push(stepwise);
    }
    outln!(
        "\n## Table 4.5 — after as many random draws from the initial triangles as the mesh has (refined ones skipped) (lepp | thesis)\n"
    )?;
    let initial_draws = table_4_5(&finals)?;
    outln!(
        "\n## Table 4.5, second reading — one random triangle of the current triangulation per step, as many steps as the initial mesh has triangles (lepp | thesis)\n"
    )?;
    let current_draws = table_4_5(&finals_stepwise)?;
    outln!("\n{}", closer_reading(&initial_draws, &current_draws))?;
    global_refinement(global_limit)?;
    single_lepp()
}

/// Prints Table 4.5 for one reading of §4.8.2 (the final meshes of each
/// size, with their seeds and the Avg Lepp* of their runs) and returns the
/// mean rows.
fn table_4_5(finals: &[Vec<(Mesh, u64, f64)>]) -> Result<Vec<Row>, CliError> {
    print_header()?;
    let mut means = Vec::new();
    for (k, refined) in finals.iter().enumerate() {
        let rows: Vec<Row> = refined.iter().map(|(m, seed, _)| Row::of(m, *seed)).collect();
        means.push(Row::mean(&rows));
        print_row(TABLE_4_5[k], &means[k])?;
    }
    let in_run: Vec<f64> = finals.iter().map(|r| r.iter().map(|x| x.2).sum::<f64>() / r.len() as f64).collect();
    outln!(
        "\nAvg Lepp* measured during those runs (each processed draw, on the mesh of that moment): \
         D1k {:.2}, D5k {:.2}, D10k {:.2}.",
        in_run[0],
        in_run[1],
        in_run[2]
    )?;
    Ok(means)
}

/// Which reading of §4.8.2 is nearer the published Table 4.5, column by
/// column (mean relative difference over D1k, D5k, D10k).
fn closer_reading(initial: &[Row], current: &[Row]) -> String {
    let columns: [Column; 5] = [
        ("triangles", |r| r.size, |p| p.1),
        ("avg α", |r| r.mean_alpha, |p| p.2),
        ("Avg Lepp*", |r| r.lepp_star, |p| p.3),
        ("terminal %", |r| r.terminal, |p| p.4),
        ("quasi-equilateral %", |r| r.quasi_eq, |p| p.5),
    ];
    let off = |rows: &[Row], ours: fn(&Row) -> f64, theirs: fn(&Published) -> f64| {
        rows.iter().zip(&TABLE_4_5).map(|(r, p)| (ours(r) / theirs(p) - 1.0).abs()).sum::<f64>() / rows.len() as f64
    };
    let verdicts: Vec<String> = columns
        .iter()
        .map(|&(name, ours, theirs)| {
            let (a, b) = (off(initial, ours, theirs), off(current, ours, theirs));
            let nearer = if a <= b { "initial triangles" } else { "current triangulation" };
            format!("{name}: {nearer} ({:.1} % vs {:.1} % off)", 100.0 * a, 100.0 * b)
        })
        .collect();
    format!(
        "Nearer the published Table 4.5 per column (mean relative difference, draws from the initial triangles vs \
         from the current triangulation): {}.",
        verdicts.join("; ")
    )
}

/// Statistics of one mesh as in Tables 4.4/4.5.
#[derive(Clone, Default)]
struct Row {
    size: f64,
    mean_alpha: f64,
    lepp_star: f64,
    terminal: f64,
    quasi_eq: f64,
}

impl Row {
    fn of(m: &Mesh, seed: u64) -> Row {
        let s = m.statistics();
        Row {
            size: m.num_triangles() as f64,
            mean_alpha: s.quality.min_angle.mean,
            lepp_star: isolated_lepp_star(m, seed),
            terminal: 100.0 * s.terminal_ratio,
            quasi_eq: 100.0 * s.quasi_equilateral_ratio,
        }
    }

    fn mean(rows: &[Row]) -> Row {
        let n = rows.len() as f64;
        let avg = |f: fn(&Row) -> f64| rows.iter().map(f).sum::<f64>() / n;
        Row {
            size: avg(|r| r.size),
            mean_alpha: avg(|r| r.mean_alpha),
            lepp_star: avg(|r| r.lepp_star),
            terminal: avg(|r| r.terminal),
            quasi_eq: avg(|r| r.quasi_eq),
        }
    }
}

fn print_header() -> Result<(), CliError> {
    outln!("| mesh | triangles | avg α (°) | Avg Lepp* | terminal % | quasi-equilateral % |")?;
    outln!("|---|---:|---:|---:|---:|---:|")
}

fn print_row(paper: Published, r: &Row) -> Result<(), CliError> {
    let (name, size, alpha, lepp, term, qe) = paper;
    outln!(
        "| {name} | {:.0} \\| {size:.0} | {:.2} \\| {alpha:.2} | {:.2} \\| {lepp:.2} | {:.2} \\| {term:.2} | {:.2} \\| {qe:.2} |",
        r.size, r.mean_alpha, r.lepp_star, r.terminal, r.quasi_eq
    )
}

/// Mean |Lepp*(t)| over a sample of triangles, each refined alone on a copy.
fn isolated_lepp_star(m: &Mesh, seed: u64) -> f64 {
    let sample = Rng::new(seed ^ 0x5EED).sample(m.num_triangles(), LEPP_SAMPLE);
    let total: f64 = sample
        .iter()
        .map(|&t| {
            let mut c = m.clone();
            c.mark(&[t]).expect("sampled index is in range");
            c.refine().avg_lepp_star
        })
        .sum();
    total / sample.len() as f64
}

/// §4.8.2: as many random draws (with replacement) from the triangles of
/// the initial mesh as it has triangles; a drawn triangle that is already
/// refined is skipped. Algorithm 3.3 handles targets one after the other, so
/// one refine call with all the draws in order is that sequence of single
/// refinements. Returns the mesh, its seed and the Avg Lepp* of the run.
fn random_refinement(mut m: Mesh, seed: u64) -> (Mesh, u64, f64) {
    let mut rng = Rng::new(seed.wrapping_mul(7919));
    let n = m.num_triangles();
    let draws: Vec<u32> = (0..n).map(|_| rng.below(n) as u32).collect();
    m.mark(&draws).expect("indices are in range");
    let lepp = m.refine().avg_lepp_star;
    (m, seed, lepp)
}

/// §4.8.2 read literally: "at each step ... refine one random triangle of
/// the current triangulation", as many steps as the initial mesh has
/// triangles. One refine call per step on a triangle drawn (with
/// replacement) from the mesh of that moment, new triangles included, with
/// the same seeded RNG as [`random_refinement`]. Returns the mesh, its seed
/// and the mean Avg Lepp* of the steps.
fn stepwise_refinement(mut m: Mesh, seed: u64) -> (Mesh, u64, f64) {
    let mut rng = Rng::new(seed.wrapping_mul(7919));
    let n = m.num_triangles();
    let mut lepp_total = 0.0;
    for _ in 0..n {
        let t = rng.below(m.num_triangles()) as u32;
        m.mark(&[t]).expect("the index is in range");
        lepp_total += m.refine().avg_lepp_star;
    }
    (m, seed, lepp_total / n as f64)
}

/// §4.8.1: refine every triangle, repeat until the mesh passes `limit`.
fn global_refinement(limit: usize) -> Result<(), CliError> {
    outln!("\n## §4.8.1 — iterated global refinement of D1k (seed 1) up to {limit} triangles\n")?;
    outln!("Thesis: R_T and R_QE rise monotonically, Avg Lepp* falls to about 2, the mean smallest angle")?;
    outln!("tends to about 40°, growth per round converges to about 2.4.\n")?;
    outln!(
        "| round | triangles | growth | R_T % | R_QE % | mean α (°) | min α (°) | Avg Lepp* | max Lepp | refine s |"
    )?;
    outln!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")?;
    let mut m = generate::random_delaunay(1000, 1);
    let s = m.statistics();
    print_global(0, &m, f64::NAN, &s, f64::NAN, 0, 0.0)?;
    let mut round = 0;
    while m.num_triangles() < limit {
        round += 1;
        let before = m.num_triangles() as f64;
        m.mark_all();
        let t0 = std::time::Instant::now();
        let r = m.refine();
        let dt = t0.elapsed().as_secs_f64();
        let s = m.statistics();
        print_global(round, &m, m.num_triangles() as f64 / before, &s, r.avg_lepp_star, r.max_lepp_length, dt)?;
    }
    Ok(())
}

fn print_global(
    round: usize,
    m: &Mesh,
    growth: f64,
    s: &lepp::bisection::MeshStatistics,
    lepp: f64,
    max_lepp: usize,
    secs: f64,
) -> Result<(), CliError> {
    outln!(
        "| {round} | {} | {growth:.3} | {:.2} | {:.2} | {:.2} | {:.2} | {lepp:.2} | {max_lepp} | {secs:.3} |",
        m.num_triangles(),
        100.0 * s.terminal_ratio,
        100.0 * s.quasi_equilateral_ratio,
        s.quality.min_angle.mean,
        s.quality.min_angle.min,
    )
}

/// §4.8.4 / Fig. 4.36: the single-Lepp meshes under global refinement.
fn single_lepp() -> Result<(), CliError> {
    outln!("\n## §4.8.4 — single-Lepp meshes (Fig. 4.35) under global refinement\n")?;
    outln!("Thesis: after a few rounds they behave like any other mesh (R_T up, Avg Lepp* down to about 2).\n")?;
    outln!("| mesh | round | triangles | R_T % | Avg Lepp* | mean α (°) | min α (°) |")?;
    outln!("|---|---:|---:|---:|---:|---:|---:|")?;
    for (name, deg, count) in [("Lepp-Deg43", 43.0, 8), ("Lepp-Deg18", 18.0, 12), ("Lepp-Deg5", 5.0, 9)] {
        let mut m = generate::single_lepp_fan(deg, count, 1.05);
        for round in 0..=8 {
            let lepp = if round == 0 {
                f64::NAN
            } else {
                m.mark_all();
                m.refine().avg_lepp_star
            };
            let s = m.statistics();
            outln!(
                "| {name} | {round} | {} | {:.2} | {lepp:.2} | {:.2} | {:.2} |",
                m.num_triangles(),
                100.0 * s.terminal_ratio,
                s.quality.min_angle.mean,
                s.quality.min_angle.min
            )?;
        }
    }
    Ok(())
}
