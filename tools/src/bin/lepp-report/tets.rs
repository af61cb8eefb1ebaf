//! `lepp-report tets`: how the shape of tetrahedra behaves under repeated
//! Lepp-Bisection (thesis §6.2's questions, answered empirically): the
//! smallest and largest dihedral angles and the number of similarity
//! classes over rounds of global and of graded refinement, the 3-D
//! analogue of Table 4.1.

use crate::cli::{check_flags, option, CliError};
use crate::outln;
use lepp::formats::read_tet_mesh;
use lepp::generate::{five_tet_cube, kuhn_cube};
use lepp::tet_quality::{dihedral_angles, TET_EDGES};
use lepp::TetMesh;
use std::collections::BTreeSet;
use std::path::Path;

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &[], &["--rounds"])?;
    let rounds = match option(args, "--rounds")? {
        Some(r) => r.parse::<usize>().map_err(|_| CliError::Usage(format!("--rounds {r}: expected a count")))?,
        None => 10,
    };
    outln!("# Lepp-Bisection of tetrahedra: shape over {rounds} rounds (lepp {})\n", env!("CARGO_PKG_VERSION"))?;
    outln!(
        "Global: every tetrahedron marked each round. Graded: the tetrahedra that touch a corner (the re-entrant one of the Fichera corner). \
         Similarity classes: tetrahedra with the same sorted squared edge lengths relative to the longest \
         (to 1e-9), i.e. congruent up to scale and reflection.\n"
    )?;
    // A real mesh: gmsh's Fichera corner (tests/data/tet/fichera.msh, made
    // from fichera.geo beside it by `gmsh -3 -format msh41`).
    let fichera = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/tet/fichera.msh");
    let real = read_tet_mesh(Path::new(fichera)).map_err(|e| CliError::Failed(e.to_string()))?.mesh;
    let meshes: [(&str, TetMesh, [f64; 3]); 4] = [
        ("Kuhn cube 2^3 x 6", kuhn_cube(2, 0.0, 0), [0.0; 3]),
        ("jittered Kuhn cube 4^3 x 6 (0.25 h)", kuhn_cube(4, 0.25, 1), [0.0; 3]),
        ("5-tetrahedra cube 2^3 x 5", five_tet_cube(2), [0.0; 3]),
        ("gmsh's Fichera corner (tests/data/tet/fichera.msh)", real, [0.5; 3]),
    ];
    for (name, mesh, corner) in meshes {
        for graded in [false, true] {
            let how = if graded { format!("graded toward {corner:?}") } else { "global".into() };
            outln!("## {name}, {how}\n")?;
            outln!("| round | tetrahedra | min dihedral ° | max dihedral ° | classes |")?;
            outln!("|---:|---:|---:|---:|---:|")?;
            let mut m = mesh.clone();
            row(0, &m)?;
            for r in 1..=rounds {
                if graded {
                    m.mark_near(corner, 0.0).map_err(|e| CliError::Failed(e.to_string()))?;
                } else if m.num_tetrahedra() > 3_000_000 {
                    break;
                } else {
                    m.mark_all();
                }
                m.refine();
                row(r, &m)?;
            }
            outln!()?;
        }
    }
    Ok(())
}

fn row(round: usize, m: &TetMesh) -> Result<(), CliError> {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let mut classes = BTreeSet::new();
    for t in 0..m.num_tetrahedra() as u32 {
        let p = m.points(t);
        for a in dihedral_angles(&p) {
            lo = lo.min(a);
            hi = hi.max(a);
        }
        classes.insert(shape_class(&p));
    }
    outln!("| {round} | {} | {lo:.6} | {hi:.6} | {} |", m.num_tetrahedra(), classes.len())
}

/// The sorted squared edge lengths over the longest, rounded to 1e-9.
fn shape_class(p: &[[f64; 3]; 4]) -> [i64; 6] {
    let l = TET_EDGES.map(|[i, j]| (0..3).map(|k| (p[i][k] - p[j][k]).powi(2)).sum::<f64>());
    let max = l.iter().fold(0.0f64, |m, &x| m.max(x));
    let mut k = l.map(|x| (x / max * 1e9).round() as i64);
    k.sort_unstable();
    k
}
