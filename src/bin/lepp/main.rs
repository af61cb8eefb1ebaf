//! The `lepp` command: the library on mesh files.
//!
//! ```text
//! lepp mesh IN.poly [-q DEG] [-a AREA] [-c] [--strategy S] [--quiet] -o OUT.{vtk,vtu,svg,msh,mesh,node}
//! lepp mesh -r IN [-q DEG] [-a AREA] ... -o OUT    (an existing mesh: Triangle's -rq)
//! lepp refine IN (--mark FILE | --area A | --angle DEG | --near X,Y,R) [--rounds N] [--quiet] -o OUT
//! lepp coarsen IN --near X,Y,R [--rounds N] (--outside X,Y,R | --all) -o OUT [--vtk-encoding E]
//! lepp quality FILE                                (a mesh, or a .poly: its CDT)
//! lepp --version | --help | COMMAND --help
//! ```
//!
//! The adaptive finite-element demo is the program `lepp-demo` and the
//! reports that reproduce the thesis's figures are `lepp-report` (both in the
//! workspace's tools/ package); the benchmark drivers are `lepp-bench` (bench/).

#[path = "../common/cli.rs"]
mod cli;
mod commands;
mod progress;
mod tets;

use cli::CliError;
use std::process::ExitCode;

const MESH: &str =
    "  lepp mesh IN.poly [-q DEG] [-a AREA] [-c] [--strategy S] -o OUT [--vtk-encoding E] [--msh-version V] [--colour C] [--quiet]
  lepp mesh -r IN [-q DEG] [-a AREA] [--strategy S] -o OUT [--vtk-encoding E] [--msh-version V] [--colour C] [--quiet]
      Lepp-Delaunay quality mesh of a Triangle .poly file (a .node file alone:
      its points' convex hull). Hole points outside the domain are ignored,
      as Triangle does, with a warning naming them (file:line). With -r, or
      when IN is a .ele, .msh, .mesh, .vtk or .vtu file, IN is an existing mesh
      (read as for lepp refine; Triangle's -rq): its quality is refined, its
      boundary, edge markers and regions kept. Prints vertices, triangles,
      angle range. On a terminal, a progress line on stderr while it runs
      (none when piped).
      -q DEG        smallest angle wanted, 0 <= DEG < 60 (default 20)
      -a AREA       largest triangle area (default: no bound)
      -c            mesh the convex hull of the points, segments inside it as
                    constraints (Triangle's -c)
      -r            IN is a mesh (Triangle's .node/.ele stem, or a file as for
                    lepp refine), not a PSLG
      --strategy S  improved (default), original or centroid point selection
      -o OUT        .vtk (legacy VTK POLYDATA) or .vtu (VTK XML UnstructuredGrid),
                    both with cell data region, edge_markers (3 components),
                    parent and the quality measures, point data vertex_parents;
                    .svg (coloured by smallest angle), .msh (gmsh MSH 4.1:
                    regions and edge markers as physical tags), .mesh (MFEM
                    mesh v1.0: regions as element attributes, edge markers
                    as boundary attributes, 0 written as 1, vertices from 0),
                    or .node (OUT.node + OUT.ele, Triangle format numbered
                    from 1, region as the triangle attribute)
      --vtk-encoding E  .vtu data arrays: ascii (default), binary (base64) or
                    zlib (base64 of zlib-compressed blocks)
      --msh-version V  .msh version: 4.1 (default) or 2.2 (for older codes;
                    physical and elementary tags, $PhysicalNames)
      --colour C    SVG fill: angle (smallest angle, default) or region
      --quiet       no progress line
";

const REFINE: &str = "  lepp refine IN (--mark FILE | --area A | --angle DEG | --near X,Y,R) [--rounds N] -o OUT [--vtk-encoding E] [--msh-version V] [--colour C] [--quiet]
      Lepp-Bisection of a Triangle mesh (IN: the .node/.ele stem, numbered
      names such as box.1 included, or the .node, .ele or .poly file of that
      stem), of a gmsh .msh (MSH 4.1 or 2.x ASCII; triangles numbered from 1
      in element-tag order), of an MFEM .mesh (v1.0 triangles, element and
      boundary attributes as regions and edge markers; triangles numbered
      from 0) or of a VTK .vtk (legacy ASCII, POLYDATA or
      UNSTRUCTURED_GRID) or .vtu (XML: ascii, binary or zlib data arrays) file
      (triangle cells numbered from 0; cell arrays region and edge_markers
      read when present).
      Prints targets, new triangles, Avg Lepp*, min angle before/after; on a
      terminal, a progress bar on stderr while it runs (none when piped).
      --mark FILE   triangle indices (whitespace-separated, the file's numbering)
      --area A      triangles of area > A
      --angle DEG   triangles of smallest angle < DEG
      --near X,Y,R  triangles within R of (X,Y)
      --rounds N    mark+refine up to N times (1..64, default 1; not with
                    --mark); stops early, and says so, once nothing is marked
      -o OUT        .vtk, .vtu, .svg, .msh, .mesh or .node, as for lepp mesh
      --vtk-encoding E  ascii, binary or zlib, as for lepp mesh
      --msh-version V  4.1 or 2.2, as for lepp mesh
      --colour C    SVG fill: angle, region, or level (bisections since the
                    input mesh, from the areas of the parents, pale yellow to
                    dark blue)
      --quiet       no progress bar
      A tetrahedral mesh (a .vtu, .vtk or .msh with tetrahedra in it, or
      TetGen's .node/.ele/.face) is refined by Lepp-Bisection of tetrahedra
      and written as .vtu, .vtk, .msh or .node (TetGen), with cell data
      region, parent and min_dihedral, or as .svg: its boundary surface seen
      from --view X,Y,Z (default 1,0.8,0.6), coloured by --colour angle
      (smallest dihedral), region or level; its marks: --mark FILE
      (tetrahedron indices from 0), --volume V (volume > V), --angle DEG
      (smallest dihedral angle < DEG), --near X,Y,Z,R.
";

const COARSEN: &str =
    "  lepp coarsen IN --near X,Y,R [--rounds N] (--outside X,Y,R | --all) -o OUT [--vtk-encoding E] [--msh-version V] [--colour C]
      Refinement undone. The history that coarsening needs lives in memory,
      not in mesh files, so the mesh read (any format lepp refine reads) is
      the coarsest: it is refined first (--near, --rounds, as for lepp
      refine), then the triangles wholly outside the circle --outside (or
      all of them, --all) are marked for coarsening and every refined vertex
      whose triangles are all marked and are still its birth children is
      removed, as many levels as the marks allow. Prints both steps.
      --near X,Y,R  refine the triangles within R of (X,Y) first
      --rounds N    that many mark+refine rounds (1..64, default 1)
      --outside X,Y,R  coarsen the triangles wholly outside that circle
      --all         coarsen wherever the history allows
      -o OUT        .vtk, .vtu, .svg, .msh, .mesh or .node, as for lepp mesh
      --vtk-encoding E  ascii, binary or zlib, as for lepp mesh
      --msh-version V  4.1 or 2.2, as for lepp mesh
      --colour C    SVG fill: angle (default) or region
";

const QUALITY: &str = "  lepp quality FILE
      Quality report of a Triangle mesh (.node/.ele: the stem or either file),
      a gmsh .msh, an MFEM .mesh or a VTK .vtk/.vtu; of a Triangle .poly
      file, that of its constrained Delaunay triangulation, meshed as lepp
      mesh meshes it before refining (hole points outside the domain ignored
      with a warning), or, next to a mesh of its stem (X.poly with X.ele, as
      triangle -p writes them), that mesh, as for lepp refine. Prints
      min/max/mean of the VTK measures, R_T, R_QE, histograms of smallest
      angles (5 degree bins) and largest angles (10 degree bins).
";

const OTHER: &str = "\
The adaptive finite-element demo is lepp-demo (cargo run --release --bin lepp-demo);
the thesis reports are lepp-report (cargo run --release --bin lepp-report), the
benchmark drivers lepp-bench (cargo run --release -p lepp-bench).
lepp --version prints the version; lepp COMMAND --help that command's help.

exit codes: 0 success, 2 bad command line, 1 other failure";

fn main() -> ExitCode {
    let usage = format!("usage:\n{MESH}{REFINE}{COARSEN}{QUALITY}\n{OTHER}");
    let one = |text: &str| format!("usage:\n{text}\nexit codes: 0 success, 2 bad command line, 1 other failure");
    let (mesh, refine, coarsen, quality) = (one(MESH), one(REFINE), one(COARSEN), one(QUALITY));
    let commands = [
        ("mesh", mesh.as_str()),
        ("refine", refine.as_str()),
        ("coarsen", coarsen.as_str()),
        ("quality", quality.as_str()),
    ];
    cli::main("lepp", &cli::Help { usage: &usage, commands: &commands }, |words| match words {
        ["mesh", rest @ ..] => commands::mesh(rest),
        ["refine", rest @ ..] => commands::refine(rest),
        ["coarsen", rest @ ..] => commands::coarsen(rest),
        ["quality", rest @ ..] => commands::quality(rest),
        [moved @ ("demo" | "paper" | "bench"), ..] => {
            let program = match *moved {
                "demo" => "lepp-demo",
                "paper" => "lepp-report",
                _ => "lepp-bench",
            };
            Err(CliError::Usage(format!("{moved:?} is now the program {program}")))
        }
        [] => Err(CliError::Usage("no command given".into())),
        _ => Err(CliError::Usage(format!("unknown command {:?}", words.join(" ")))),
    })
}
