//! The `lepp` command: reports that reproduce the thesis's figures and the
//! benchmarks against the peers.
//!
//! ```text
//! lepp paper bisection [--quick]          Tables 4.4, 4.5, §4.8.1, Fig. 4.36
//! lepp bench bisection [--input DIR] [--json FILE] [--skip-d]
//! ```

mod bench;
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
  lepp bench bisection [--input DIR] [--json FILE] [--skip-d]
      Time the refine call on the peer benchmark's workloads (a)-(d).
      --input DIR  read mesh_250k.bin, mesh_10k.bin, mesh_2k.bin, marks_b.bin
                   (written by bench/refinement/run.sh); default: build the same
                   kind of meshes (jittered grids) in code
      --json FILE  also write one JSON object per workload to FILE
      --skip-d     skip workload (d)

exit codes: 0 success, 2 bad command line, 1 other failure";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match words.as_slice() {
        ["paper", "bisection", rest @ ..] => paper::run(rest),
        ["paper", "delaunay", rest @ ..] => paper_delaunay::run(rest),
        ["bench", "bisection", rest @ ..] => bench::run(rest),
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
