//! The `lepp` command: reports that reproduce the thesis's figures and the
//! benchmarks against the peers.
//!
//! ```text
//! lepp paper bisection [--quick]          Tables 4.4, 4.5, §4.8.1, Fig. 4.36
//! lepp bench bisection [--input DIR] [--json FILE] [--skip-d]
//! ```

mod bench;
mod bench_delaunay;
mod paper;
mod paper_delaunay;

use std::process::ExitCode;

const USAGE: &str = "\
usage:
  lepp paper bisection [--quick]
      Reproduce the Lepp-Bisection figures of the thesis (Tables 4.4 and 4.5,
      iterated global refinement of §4.8.1, single-Lepp meshes of §4.8.4) on
      meshes built in code, printed next to the published numbers.
      --quick   1 mesh per size instead of 10, global refinement to ~250k triangles
  lepp paper delaunay
      Ruppert's grading test against the thesis's hand-made count (and Triangle
      and CGAL when bench/meshing/run.sh has built them), and θ = 30-34° on
      key and guitar inputs per point selection (Figs. 5.40, 5.41).
  lepp bench bisection [--input DIR] [--json FILE] [--skip-d]
      Time the refine call on the peer benchmark's workloads (a)-(d).
      --input DIR  read mesh_250k.bin, mesh_10k.bin, mesh_2k.bin, marks_b.bin
                   (written by bench/refinement/run.sh); default: build the same
                   kind of meshes (jittered grids) in code
      --json FILE  also write one JSON object per workload to FILE
      --skip-d     skip workload (d)
  lepp bench delaunay --input DIR [--json FILE] [--only NAME] [--strategy S] [--out FILE]
      Lepp-Delaunay on the peer meshing benchmark's workloads (bench/meshing/run.sh).
      --input DIR   the harness's inputs/ (Triangle .poly files)
      --json FILE   also write one JSON line per workload and strategy to FILE
      --only NAME   one workload; --strategy improved|original|centroid
      --out FILE    write the mesh in the harness's MSH1 format (one run only)

exit codes: 0 success, 2 bad command line, 1 other failure";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match words.as_slice() {
        ["paper", "bisection", rest @ ..] => paper::run(rest),
        ["paper", "delaunay", rest @ ..] => paper_delaunay::run(rest),
        ["bench", "bisection", rest @ ..] => bench::run(rest),
        ["bench", "delaunay", rest @ ..] => bench_delaunay::run(rest),
        ["--help"] | ["-h"] | ["help"] => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        _ => Err(CliError::Usage(format!("unknown command {:?}", args.join(" ")))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Usage(msg)) => {
            eprintln!("lepp: {msg}\n\n{USAGE}");
            ExitCode::from(2)
        }
        Err(CliError::Failed(msg)) => {
            eprintln!("lepp: {msg}");
            ExitCode::from(1)
        }
    }
}

pub enum CliError {
    Usage(String),
    Failed(String),
}

/// The value following `flag` in `args`, if present.
pub fn option<'a>(args: &[&'a str], flag: &str) -> Result<Option<&'a str>, CliError> {
    match args.iter().position(|a| *a == flag) {
        None => Ok(None),
        Some(i) => args.get(i + 1).copied().map(Some).ok_or_else(|| CliError::Usage(format!("{flag} needs a value"))),
    }
}

/// Rejects flags not in `known` (values of options are skipped).
pub fn check_flags(args: &[&str], known: &[&str], with_value: &[&str]) -> Result<(), CliError> {
    let mut i = 0;
    while i < args.len() {
        let a = args[i];
        if with_value.contains(&a) {
            i += 2;
            continue;
        }
        if !known.contains(&a) {
            return Err(CliError::Usage(format!("unknown argument {a:?}")));
        }
        i += 1;
    }
    Ok(())
}
