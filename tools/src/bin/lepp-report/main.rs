//! `lepp-report`: the reports that reproduce the thesis's figures next to
//! the published numbers. Its meshes are built in code by `lepp::generate`
//! (feature `fixtures`). The benchmark drivers are `lepp-bench` (bench/).
//!
//! ```text
//! lepp-report paper bisection [--quick]    Tables 4.4, 4.5, §4.8.1, Fig. 4.36
//! lepp-report paper delaunay               §5.7.4, Figs. 5.40, 5.41
//! lepp-report tets [--rounds N]            tetrahedra's shape over rounds (§6.2)
//! ```

// Shared with the other programs: not every helper is used here (`note`, `option`).
#[allow(dead_code)]
#[path = "../../../../src/bin/common/cli.rs"]
mod cli;
mod paper;
mod paper_delaunay;
mod tets;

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
  lepp-report tets [--rounds N]
      Lepp-Bisection of tetrahedra (thesis §6.2): the smallest and largest
      dihedral angles and the number of similarity classes over N rounds
      (default 10) of global and of graded refinement of a Kuhn cube, a
      jittered cube and the 5-tetrahedra cube.

The benchmark drivers are lepp-bench (cargo run --release -p lepp-bench -- --help).

exit codes: 0 success, 2 bad command line, 1 other failure";

fn main() -> ExitCode {
    cli::main("lepp-report", &cli::Help { usage: USAGE, commands: &[] }, |words| match words {
        ["paper", "bisection", rest @ ..] => paper::run(rest),
        ["paper", "delaunay", rest @ ..] => paper_delaunay::run(rest),
        ["tets", rest @ ..] => tets::run(rest),
        ["bench", ..] => Err(CliError::Usage("\"bench\" is now the program lepp-bench (bench/)".into())),
        _ => Err(CliError::Usage(format!("unknown command {:?}", words.join(" ")))),
    })
}
