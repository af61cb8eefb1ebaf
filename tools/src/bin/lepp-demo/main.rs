//! `lepp-demo`: the adaptive finite-element loop of examples-c/poisson_lshape.c
//! through the Rust API, on a built-in L-shaped domain, with pictures.
//!
//!   -Δu = 0 on Ω = (-1,1)² \ [0,1)×(-1,0],  u = r^(2/3) sin(2θ/3) on ∂Ω.
//!
//! Initial mesh: `Mesh::from_pslg` + `refine_quality` (Lepp-Delaunay). Loop:
//! P1 solve (CSR, conjugate gradients with symmetric Gauss-Seidel), residual
//! jump estimator, Dörfler marking θ = 0.5, `Mesh::mark` + `refine`
//! (Lepp-Bisection), transfer of the solution through `vertex_parents` as the
//! next initial guess.

mod chart;
#[path = "../../../../src/bin/common/cli.rs"]
mod cli;
mod fem;

use chart::{angle_histogram_svg, convergence_svg};
use cli::{check_flags, option, CliError};
use fem::{fitted_rate, lshape, run_loop};
use lepp::formats::{write_svg, SvgColour};
use lepp::{Mesh, QualityParams};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "\
usage:
  lepp-demo [--out DIR] [--unknowns N]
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

exit codes: 0 success, 2 bad command line, 1 other failure";

fn main() -> ExitCode {
    cli::main("lepp-demo", &cli::Help { usage: USAGE, commands: &[] }, run)
}

fn write_file(path: &Path, f: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>) -> Result<(), CliError> {
    let mut file =
        std::fs::File::create(path).map_err(|e| CliError::Failed(format!("cannot create {}: {e}", path.display())))?;
    f(&mut file).map_err(|e| CliError::Failed(format!("writing {}: {e}", path.display())))
}

/// `lepp-demo [--out DIR] [--unknowns N]`.
fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &[], &["--out", "--unknowns"])?;
    let dir = Path::new(option(args, "--out")?.unwrap_or("target/lepp-demo")).to_path_buf();
    let target: usize = match option(args, "--unknowns")? {
        None => 30_000,
        Some(v) => match v.parse::<f64>() {
            Ok(x) if (100.0..1e8).contains(&x) => x as usize,
            _ => return Err(CliError::Usage(format!("--unknowns {v}: expected a number in 100..1e8"))),
        },
    };
    std::fs::create_dir_all(&dir).map_err(|e| CliError::Failed(format!("cannot create {}: {e}", dir.display())))?;
    let failed = |e: lepp::MeshError| CliError::Failed(e.to_string());
    noteln!("-Laplace(u) = 0 on the L-shape, u = r^(2/3) sin(2 theta/3) on the boundary; P1 elements")?;
    let mut mesh = Mesh::from_pslg(&lshape()).map_err(|e| CliError::Failed(e.to_string()))?;
    let (theta, area) = (28.0, 0.02);
    let params = QualityParams { min_angle_deg: Some(theta), max_area: Some(area), ..QualityParams::default() };
    let q = mesh.refine_quality(&params, None, None).map_err(failed)?;
    noteln!(
        "initial mesh: Lepp-Delaunay (Mesh::from_pslg + refine_quality) at {:.0} degrees, max area {}: {} triangles, {} vertices, angles {:.1}..{:.1} degrees",
        theta, area, mesh.num_triangles(), mesh.num_vertices(), q.min_angle_deg, q.max_angle_deg
    )?;
    let initial = mesh.clone();
    let initial_svg = dir.join("initial-mesh.svg");
    write_file(&initial_svg, |f| write_svg(&mesh, SvgColour::MinAngle, 600.0, f))?;

    noteln!(
        "\nadaptive loop: solve (CG + symmetric Gauss-Seidel), jump estimator, Doerfler theta = 0.5, Lepp-Bisection"
    )?;
    // The first mesh past 2000 unknowns: the grading is visible at that size.
    let middle_svg = dir.join("middle-mesh.svg");
    let mut middle_written = false;
    let hist = run_loop(&mut mesh, target, false, |m, n| {
        if n >= 2000 && !middle_written {
            middle_written = true;
            write_file(&middle_svg, |f| write_svg(m, SvgColour::MinAngle, 700.0, f))?;
        }
        Ok(())
    })?;
    noteln!("\nuniform refinement for comparison (mark_all + refine), to about half the unknowns")?;
    let uni = run_loop(&mut initial.clone(), target / 2, true, |_, _| Ok(()))?;
    let k = (hist.len() / 2).max(3).min(hist.len());
    let rate = fitted_rate(&hist, k);
    let ku = (uni.len() / 2).max(3).min(uni.len());
    let uni_rate = fitted_rate(&uni, ku);
    noteln!()?;
    noteln!("fitted rate: {rate:.3} (least squares of log error vs log N over the last {k} steps; optimal -0.5)")?;
    noteln!("uniform refinement rate: {uni_rate:.3} (last {ku} steps; the singularity limits it to about -1/3)")?;

    let final_svg = dir.join("final-mesh.svg");
    write_file(&final_svg, |f| write_svg(&mesh, SvgColour::MinAngle, 800.0, f))?;
    let plot = dir.join("convergence.svg");
    write_file(&plot, |f| std::io::Write::write_all(f, convergence_svg(&hist, rate, &uni, uni_rate).as_bytes()))?;
    let angles = dir.join("angles.svg");
    let hist_svg = angle_histogram_svg(
        "Smallest angles: Lepp-Delaunay initial mesh, after adaptive Lepp-Bisection",
        &[("initial, Lepp-Delaunay 28 degrees", &initial), ("final adaptive", &mesh)],
    );
    write_file(&angles, |f| std::io::Write::write_all(f, hist_svg.as_bytes()))?;
    noteln!("pictures (meshes coloured by smallest angle: red 0, yellow 30, green 60 degrees):")?;
    let mut pictures = vec![&initial_svg, &final_svg, &plot, &angles];
    if middle_written {
        pictures.insert(1, &middle_svg);
    }
    for p in pictures {
        noteln!("  {}", p.display())?;
    }
    // PNG copies where a renderer is installed (librsvg's rsvg-convert).
    let mut pngs = Vec::new();
    for p in [&initial_svg, &middle_svg, &plot, &angles] {
        let png = p.with_extension("png");
        let ok = p.exists()
            && std::process::Command::new("rsvg-convert")
                .args(["-b", "white", "-o"])
                .arg(&png)
                .arg(p)
                .stderr(std::process::Stdio::null())
                .status()
                .is_ok_and(|s| s.success());
        if ok {
            pngs.push(png.display().to_string());
        }
    }
    if !pngs.is_empty() {
        noteln!("  PNG copies (rsvg-convert): {}", pngs.join(" "))?;
    }
    if rate.is_nan() || rate > -0.4 {
        return Err(CliError::Failed(format!("the fitted rate {rate:.3} is worse than -0.4")));
    }
    Ok(())
}
