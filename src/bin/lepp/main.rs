//! The `lepp` command: reports that reproduce the thesis's figures and the
//! benchmarks against the peers.
//!
//! ```text
//! lepp demo [--out DIR]
//! lepp mesh IN.poly [-q DEG] [-a AREA] [--strategy S] [--quiet] -o OUT.{vtk,vtu,svg,msh,node}
//! lepp refine IN (--mark FILE | --area A | --angle DEG | --near X,Y,R) [--rounds N] [--quiet] -o OUT
//! lepp quality FILE
//! lepp paper bisection [--quick]          Tables 4.4, 4.5, §4.8.1, Fig. 4.36
//! lepp bench bisection [--input DIR] [--json FILE] [--skip-d]
//! ```

mod bench;
mod bench_delaunay;
mod commands;
mod demo;
mod paper;
mod paper_delaunay;
mod progress;

use std::process::ExitCode;

const USAGE: &str = "\
usage:
  lepp demo [--out DIR] [--unknowns N]
      The adaptive finite-element loop of examples-c/poisson_lshape.c on a
      built-in L-shaped domain: Lepp-Delaunay initial mesh, P1 solve, jump
      estimator, Doerfler marking, Lepp-Bisection, to about N unknowns (default
      30000), then uniform refinement for comparison. Prints the convergence
      tables and fitted rates (fails if the adaptive one is worse than -0.4)
      and writes initial-mesh.svg, middle-mesh.svg (first past 2000 unknowns),
      final-mesh.svg, convergence.svg and angles.svg (angle histograms), and
      PNG copies of the small ones when rsvg-convert is installed.
      --out DIR     where the pictures go (default target/lepp-demo)
      --unknowns N  stop once the unknowns reach N (default 30000)
  lepp mesh IN.poly [-q DEG] [-a AREA] [-c] [--strategy S] -o OUT.{vtk,vtu,svg,msh,node} [--colour C] [--quiet]
      Lepp-Delaunay quality mesh of a Triangle .poly file (a .node file alone:
      its points' convex hull). Prints vertices, triangles, angle range. On a
      terminal, a progress line on stderr while it runs (none when piped).
      -q DEG        smallest angle wanted, 0 <= DEG < 60 (default 20)
      -a AREA       largest triangle area (default: no bound)
      -c            mesh the convex hull of the points, segments inside it as
                    constraints (Triangle's -c)
      --strategy S  improved (default), original or centroid point selection
      -o OUT        .vtk (legacy VTK POLYDATA) or .vtu (VTK XML UnstructuredGrid),
                    both with cell data region, edge_markers (3 components),
                    parent and the quality measures, point data vertex_parents;
                    .svg (coloured by smallest angle), .msh (gmsh MSH 4.1:
                    regions and edge markers as physical tags), or .node
                    (OUT.node + OUT.ele, Triangle format numbered from 1,
                    region as the triangle attribute)
      --colour C    SVG fill: angle (smallest angle, default) or region
      --quiet       no progress line
  lepp refine IN (--mark FILE | --area A | --angle DEG | --near X,Y,R) [--rounds N] -o OUT [--colour C] [--quiet]
      Lepp-Bisection of a Triangle mesh (IN: the .node/.ele stem, or either
      file), of a gmsh .msh (MSH 4.1 or 2.x ASCII; triangles numbered from 1
      in element-tag order) or of a VTK .vtk (legacy ASCII, POLYDATA or
      UNSTRUCTURED_GRID) or .vtu (XML, ASCII) file (triangle cells numbered
      from 0; cell arrays region and edge_markers read when present).
      Prints targets, new triangles, Avg Lepp*, min angle before/after; on a
      terminal, a progress bar on stderr while it runs (none when piped).
      --mark FILE   triangle indices (whitespace-separated, the file's numbering)
      --area A      triangles of area > A       --angle DEG  smallest angle < DEG
      --near X,Y,R  triangles within R of (X,Y) --rounds N   mark+refine N times
      -o OUT        .vtk, .vtu, .svg, .msh or .node, as for lepp mesh
      --colour C    SVG fill: angle, region, or level (bisections since the
                    input mesh, from the areas of the parents, pale yellow to
                    dark blue)
      --quiet       no progress bar
  lepp quality FILE
      Quality report of a Triangle mesh (.node/.ele), a gmsh .msh or a VTK
      .vtk/.vtu: min/max/mean of the VTK measures, R_T, R_QE, histograms of
      smallest angles (5 degree bins) and largest angles (10 degree bins).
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
        ["demo" | "mesh" | "refine" | "quality", rest @ ..] if rest.iter().any(|a| *a == "--help" || *a == "-h") => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        ["demo", rest @ ..] => demo::run(rest),
        ["mesh", rest @ ..] => commands::mesh(rest),
        ["refine", rest @ ..] => commands::refine(rest),
        ["quality", rest @ ..] => commands::quality(rest),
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
