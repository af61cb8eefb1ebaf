//! `lepp refine` of a tetrahedral mesh (a `.vtu`, `.vtk`, `.msh` or TetGen
//! file with tetrahedra in it): the same command as for triangles, with
//! volumes for areas, dihedral angles for angles and points in space.

use crate::cli::{option, CliError};
use crate::commands::{failed, number, print_written, read_text};
use crate::noteln;
use crate::progress::Bar;
use lepp::formats::{read_tet_mesh, write_tet_mesh, write_tet_svg, SvgColour, WriteError, WriteOptions};
use lepp::TetMesh;
use std::path::Path;

/// What to mark in each round.
enum How {
    Mark(String),
    Volume(f64),
    Angle(f64),
    Near([f64; 3], f64),
}

/// `lepp refine IN (--mark FILE | --volume V | --angle DEG | --near
/// X,Y,Z,R) [--rounds N] -o OUT` for a tetrahedral `IN`.
pub fn refine(args: &[&str], inp: &str, out: &str, rounds: usize, options: &WriteOptions) -> Result<(), CliError> {
    let how = how(args)?;
    if options.msh_version != lepp::formats::MshVersion::V41 {
        return Err(CliError::Usage("--msh-version 2.2: a tetrahedral mesh is written as MSH 4.1 only".into()));
    }
    let f = read_tet_mesh(Path::new(inp)).map_err(failed)?;
    for note in &f.notes {
        crate::errln!("warning: {note}");
    }
    if !f.reoriented.is_empty() {
        noteln!("{} negatively oriented tetrahedra of {inp} stored positive", f.reoriented.len())?;
    }
    let mut mesh = f.mesh;
    let mut bar = Bar::new(args.contains(&"--quiet"));
    let svg = out.ends_with(".svg");
    // Refinement level of each tetrahedron, for an SVG coloured by level.
    let track = svg && matches!(options.colour, SvgColour::Level { .. });
    let mut level = vec![0i32; if track { mesh.num_tetrahedra() } else { 0 }];
    for round in 1..=rounds {
        mark(&mut mesh, &how)?;
        if mesh.num_marked() == 0 {
            let done = round - 1;
            let s = if done == 1 { "" } else { "s" };
            noteln!(
                "round {round}: nothing marked ({} total); stopped after {done} round{s} of {rounds}",
                mesh.num_tetrahedra()
            )?;
            break;
        }
        bar.phase(&if rounds > 1 { format!("round {round}/{rounds}") } else { "refining".into() }, true);
        let before = mesh.min_dihedral_angle();
        let volumes: Vec<f64> =
            if track { (0..mesh.num_tetrahedra() as u32).map(|t| volume(&mesh, t)).collect() } else { Vec::new() };
        let stats = {
            let mut show = |p: &lepp::Progress| bar.update(p);
            let mut budget = lepp::Budget { progress: Some(&mut show), ..lepp::Budget::default() };
            mesh.refine_within(&mut budget)
        };
        bar.finish();
        if track {
            level = next_levels(&mesh, &level, &volumes);
        }
        noteln!(
            "round {round}: {} targets, {} new tetrahedra ({} total), longest path {}, min dihedral angle {:.2} -> {:.2} degrees{}",
            stats.targets,
            stats.bisections,
            mesh.num_tetrahedra(),
            stats.max_path_length,
            before,
            mesh.min_dihedral_angle(),
            if stats.is_complete() { "" } else { " (stopped early)" }
        )?;
    }
    if svg {
        let view = view(args)?;
        let max = level.iter().copied().max().unwrap_or(0);
        let colour = match options.colour {
            SvgColour::Level { .. } => SvgColour::Level { max },
            c => c,
        };
        let mut file = std::fs::File::create(out).map_err(|e| CliError::Failed(format!("writing {out}: {e}")))?;
        write_tet_svg(&mesh, colour, &level, view, 800.0, &mut file)
            .map_err(|e| CliError::Failed(format!("writing {out}: {e}")))?;
        return print_written(&[out.into()]);
    }
    let written = write_tet_mesh(&mesh, Path::new(out), options).map_err(|e| match e {
        WriteError::UnknownFormat { .. } => {
            CliError::Usage(format!("-o {out}: a tetrahedral mesh is written as {}", lepp::formats::TET_WRITE_FORMATS))
        }
        e => CliError::Failed(e.to_string()),
    })?;
    print_written(&written)
}

fn how(args: &[&str]) -> Result<How, CliError> {
    let mut hows = Vec::new();
    if let Some(f) = option(args, "--mark")? {
        hows.push(How::Mark(f.to_string()));
    }
    if let Some(v) = option(args, "--volume")? {
        hows.push(How::Volume(number("--volume", v)?));
    }
    if let Some(a) = option(args, "--angle")? {
        hows.push(How::Angle(number("--angle", a)?));
    }
    if let Some(n) = option(args, "--near")? {
        let v: Vec<f64> = n.split(',').map(|w| number("--near", w.trim())).collect::<Result<_, _>>()?;
        match v.as_slice() {
            [x, y, z, r] if [x, y, z].iter().all(|c| c.is_finite()) && *r >= 0.0 => {
                hows.push(How::Near([*x, *y, *z], *r))
            }
            _ => return Err(CliError::Usage(format!("--near {n}: a tetrahedral mesh takes X,Y,Z,R with R >= 0"))),
        }
    }
    if option(args, "--area")?.is_some() {
        return Err(CliError::Usage("--area is for triangles: a tetrahedral mesh takes --volume V".into()));
    }
    match hows.len() {
        1 => Ok(hows.pop().unwrap()),
        0 => Err(CliError::Usage("give one of --mark FILE, --volume V, --angle DEG, --near X,Y,Z,R".into())),
        _ => Err(CliError::Usage("give only one of --mark, --volume, --angle, --near".into())),
    }
}

fn mark(mesh: &mut TetMesh, how: &How) -> Result<(), CliError> {
    match how {
        How::Mark(file) => {
            // 0-based, as VTK numbers cells (and as lepp writes every format).
            let text = read_text(Path::new(file))?;
            let mut ids = Vec::new();
            for (l, line) in text.lines().enumerate() {
                for w in line.split('#').next().unwrap_or("").split_whitespace() {
                    let raw = w.parse::<u32>().map_err(|_| {
                        CliError::Failed(format!("{file}:{}: cannot read {w:?} as a tetrahedron index", l + 1))
                    })?;
                    ids.push(raw);
                }
            }
            mesh.mark(&ids).map_err(|e| CliError::Failed(format!("{file}: {e}")))
        }
        How::Volume(v) => mesh.mark_volume_above(*v).map_err(|e| CliError::Usage(e.to_string())),
        How::Angle(d) => {
            let d = *d;
            mesh.mark_where(|_, p| lepp::tet_quality::min_dihedral_angle(p) < d);
            Ok(())
        }
        How::Near(p, r) => mesh.mark_near(*p, *r).map_err(|e| CliError::Usage(e.to_string())),
    }
}

/// `--view X,Y,Z`: the direction toward the viewer of an SVG picture.
fn view(args: &[&str]) -> Result<[f64; 3], CliError> {
    let Some(v) = option(args, "--view")? else { return Ok([1.0, 0.8, 0.6]) };
    let c: Vec<f64> = v.split(',').map(|w| number("--view", w.trim())).collect::<Result<_, _>>()?;
    match c.as_slice() {
        [x, y, z] if [x, y, z].iter().all(|c| c.is_finite()) && (x * x + y * y + z * z) > 0.0 => Ok([*x, *y, *z]),
        _ => Err(CliError::Usage(format!("--view {v}: expected X,Y,Z, a nonzero direction"))),
    }
}

fn volume(mesh: &TetMesh, t: u32) -> f64 {
    lepp::tet_quality::tet_volume(&mesh.points(t))
}

/// Levels after a refine call: a tetrahedron is `log2(volume of its parent
/// / its volume)` bisections (rounded; each bisection halves the volume)
/// below its parent, whose level was `level[parent]`.
fn next_levels(mesh: &TetMesh, level: &[i32], volumes: &[f64]) -> Vec<i32> {
    (0..mesh.num_tetrahedra() as u32)
        .map(|t| {
            let p = mesh.tetrahedron_parent(t) as usize;
            level[p] + (volumes[p] / volume(mesh, t)).log2().round() as i32
        })
        .collect()
}
