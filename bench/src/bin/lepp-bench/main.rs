//! `lepp-bench`: the benchmark drivers of `bench/*/run.sh`, timing lepp on
//! the peer benchmarks' workloads. Its default meshes are built in code by
//! `lepp::generate` (feature `fixtures`).
//!
//! ```text
//! lepp-bench bisection [--input DIR] [--json FILE] [--skip-d] [--threads N[,M...]] [--reps R]
//! lepp-bench bisection3d (--write-input FILE [--n N] | --input FILE [--json FILE] [--reps R])
//! lepp-bench delaunay --input DIR [--json FILE] [--only NAME] [--strategy S] [--out FILE]
//! ```

mod bisection;
mod bisection3d;
#[path = "../../../../src/bin/common/cli.rs"]
mod cli;
mod delaunay;

use cli::CliError;
use std::process::ExitCode;

const USAGE: &str = "\
usage:
  lepp-bench bisection [--input DIR] [--json FILE] [--skip-d] [--threads N[,M...]] [--reps R]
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
  lepp-bench bisection3d --write-input FILE [--n N]
  lepp-bench bisection3d --input FILE [--json FILE] [--reps R]
      The 3-D peer benchmark (bench/refinement3d/run.sh), one thread.
      --write-input FILE  write the Kuhn cube of N^3 cells x 6 tetrahedra
                          (default N 55), interior vertices jittered 0.15 h,
                          as LEPPTET1 for every peer to read
      --input FILE  time the refine calls on it: a_all, b_centroid10 (~10 %
                    by a rule on the centroids), c_corner10 (10 rounds of
                    the tetrahedra at the corner (0, 0, 0)); min dihedral
                    angle, verify, peak memory per workload in a fresh process
      --json FILE   also write one JSON object per workload to FILE
      --reps R      fresh runs per workload, median reported (default 5)
  lepp-bench delaunay --input DIR [--json FILE] [--only NAME] [--strategy S] [--out FILE]
      Lepp-Delaunay on the peer meshing benchmark's workloads (bench/meshing/run.sh).
      --input DIR   the harness's inputs/ (Triangle .poly files)
      --json FILE   also write one JSON line per workload and strategy to FILE
      --only NAME   one workload; --strategy improved|original|centroid
      --out FILE    write the mesh in the harness's MSH1 format (one run only)

exit codes: 0 success, 2 bad command line, 1 other failure";

fn main() -> ExitCode {
    cli::main("lepp-bench", &cli::Help { usage: USAGE, commands: &[] }, |words| match words {
        ["bisection", rest @ ..] => bisection::run(rest),
        ["bisection3d", rest @ ..] => bisection3d::run(rest),
        ["delaunay", rest @ ..] => delaunay::run(rest),
        _ => Err(CliError::Usage(format!("unknown command {:?}", words.join(" ")))),
    })
}
