//! `lepp-report`: the reports that reproduce the thesis's figures next to
//! the published numbers, and the benchmark drivers of `bench/*/run.sh`.
//! Its meshes are built in code by `lepp::generate` (feature `fixtures`).
//!
//! ```text
//! lepp-report paper bisection [--quick]    Tables 4.4, 4.5, §4.8.1, Fig. 4.36
//! lepp-report paper delaunay               §5.7.4, Figs. 5.40, 5.41
//! lepp-report bench bisection [--input DIR] [--json FILE] [--skip-d] [--threads N[,M...]] [--reps R]
//! lepp-report bench delaunay --input DIR [--json FILE] [--only NAME] [--strategy S] [--out FILE]
//! ```

mod bench;
mod bench_delaunay;
#[path = "../../../../src/bin/common/cli.rs"]
mod cli;
mod paper;
mod paper_delaunay;

use cli::CliError;
use std::process::ExitCode;

const USAGE: &str = "\
usage:
  lepp-report paper bisection [--quick]
      Reproduce the Lepp-Bisection figures of the thesis (Tables 4.4 and 4.5,
      iterated global refinement of §4.8.1, single-Lepp meshes of §4.8.4) on
      meshes built in code, printed next to the published numbers.
      --quick   1 mesh per size instead of 10, global refinement to ~250k triangles
  lepp-report paper delaunay
      Ruppert's grading test against the thesis's hand-made count (and Triangle
      and CGAL when bench/meshing/run.sh has built them), and θ = 30-34° on
      key and guitar inputs per point selection (Figs. 5.40, 5.41).
  lepp-report bench bisection [--input DIR] [--json FILE] [--skip-d] [--threads N[,M...]] [--reps R]
      Time the refine call on the peer benchmark's workloads (a)-(d).
      --input DIR  read mesh_250k.bin, mesh_10k.bin, mesh_2k.bin, marks_b.bin
                   (written by bench/refinement/run.sh); default: build the same
                   kind of meshes (jittered grids) in code
      --json FILE  also write one JSON object per workload and thread count to FILE
      --skip-d     skip workload (d)
      --threads N  set_num_threads(N) on every mesh before its refine calls
                   (default 1); a list such as 1,2 times each workload at every
                   count, the counts taking turns run by run
      --reps R     fresh runs per workload and thread count, median reported
                   (default 3)
  lepp-report bench delaunay --input DIR [--json FILE] [--only NAME] [--strategy S] [--out FILE]
      Lepp-Delaunay on the peer meshing benchmark's workloads (bench/meshing/run.sh).
      --input DIR   the harness's inputs/ (Triangle .poly files)
      --json FILE   also write one JSON line per workload and strategy to FILE
      --only NAME   one workload; --strategy improved|original|centroid
      --out FILE    write the mesh in the harness's MSH1 format (one run only)

exit codes: 0 success, 2 bad command line, 1 other failure";

fn main() -> ExitCode {
    cli::main("lepp-report", &cli::Help { usage: USAGE, commands: &[] }, |words| match words {
        ["paper", "bisection", rest @ ..] => paper::run(rest),
        ["paper", "delaunay", rest @ ..] => paper_delaunay::run(rest),
        ["bench", "bisection", rest @ ..] => bench::run(rest),
        ["bench", "delaunay", rest @ ..] => bench_delaunay::run(rest),
        _ => Err(CliError::Usage(format!("unknown command {:?}", words.join(" ")))),
    })
}
