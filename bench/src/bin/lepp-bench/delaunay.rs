//! `lepp-bench delaunay`: Lepp-Delaunay on the workloads of the peer meshing
//! benchmark (`../shared/peers/meshing`, driven by `bench/meshing/run.sh`).
//!
//! Inputs are the harness's Triangle `.poly` files (`inputs/NAME.poly`).
//! Timed like the peers: inside the process, around building the CDT and
//! refining (reading and writing excluded). Each run prints one JSON line;
//! `--out FILE` writes the in-domain triangles in the harness's `MSH1`
//! format (`b"MSH1"`, u64 nv, u64 nt, `f64[nv][2]`, `u32[nt][3]`) for its
//! checker `check_mesh.py`.

use crate::cli::{check_flags, option, CliError};
use crate::noteln;
use lepp::formats::read_poly;
use lepp::{Mesh, QualityParams, Strategy};
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// The harness's workloads lepp is compared on: input, θ, max area.
pub const WORKLOADS: [(&str, &str, f64, f64); 8] = [
    ("uniform~1M", "unit_square", 30.0, 1.5e-6),
    ("rand100k", "rand100k", 30.0, 0.0),
    ("rand10k", "rand10k", 30.0, 0.0),
    ("ruppert_d148", "ruppert_d148", 20.0, 0.0),
    ("ruppert_d22", "ruppert_d22", 30.0, 0.0),
    ("ruppert_d22_q33", "ruppert_d22", 33.0, 0.0),
    ("star_a", "star", 30.0, 0.000525),
    ("comb_a", "comb", 30.0, 0.00194),
];

const STRATEGIES: [(&str, Strategy); 3] =
    [("improved", Strategy::Improved), ("original", Strategy::Original), ("centroid", Strategy::Centroid)];

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &[], &["--input", "--json", "--only", "--strategy", "--out"])?;
    let dir = option(args, "--input")?.ok_or_else(|| CliError::Usage("--input DIR is required".into()))?;
    let only = option(args, "--only")?;
    let strategy = option(args, "--strategy")?;
    let out = option(args, "--out")?;
    let workloads: Vec<_> = WORKLOADS.iter().filter(|w| only.is_none() || only == Some(w.0)).collect();
    if workloads.is_empty() {
        let names: Vec<_> = WORKLOADS.iter().map(|w| w.0).collect();
        return Err(CliError::Usage(format!("--only: one of {}", names.join(", "))));
    }
    let strategies: Vec<_> = STRATEGIES.iter().filter(|s| strategy.is_none() || strategy == Some(s.0)).collect();
    if strategies.is_empty() {
        return Err(CliError::Usage("--strategy: improved, original or centroid".into()));
    }
    if out.is_some() && workloads.len() * strategies.len() != 1 {
        return Err(CliError::Usage("--out FILE needs one workload (--only) and one --strategy".into()));
    }
    let mut json = match option(args, "--json")? {
        Some(f) => Some(std::fs::File::create(f).map_err(|e| CliError::Failed(format!("{f}: {e}")))?),
        None => None,
    };
    for &&(name, input, theta, area) in &workloads {
        let path = Path::new(dir).join(format!("{input}.poly"));
        let text = std::fs::read_to_string(&path).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
        let pslg =
            read_poly(&path.display().to_string(), &text, None).map_err(|e| CliError::Failed(e.to_string()))?.pslg;
        for &&(label, strategy) in &strategies {
            let start = Instant::now();
            let mut mesh = Mesh::from_pslg(&pslg).map_err(|e| CliError::Failed(format!("{input}: {e}")))?;
            let t_cdt = start.elapsed().as_secs_f64();
            let params = QualityParams {
                min_angle_deg: Some(theta),
                max_area: Some(area).filter(|&a| a > 0.0),
                strategy,
                ..QualityParams::default()
            };
            let s = mesh.refine_quality(&params, None, None).map_err(|e| CliError::Failed(e.to_string()))?;
            let t_mesh = start.elapsed().as_secs_f64();
            let line = format!(
                "{{\"peer\":\"lepp-{label}\",\"workload\":\"{name}\",\"input\":\"{input}\",\"angle\":{theta},\
                 \"area\":{area},\"nv\":{},\"nt\":{},\"min_angle\":{:.6},\"max_angle\":{:.6},\"complete\":{},\
                 \"bad_left\":{},\"centroids\":{},\"t_cdt\":{t_cdt:.6},\"t_mesh\":{t_mesh:.6}}}",
                mesh.num_vertices(),
                mesh.num_triangles(),
                s.min_angle_deg,
                s.max_angle_deg,
                s.is_complete(),
                s.bad_left,
                s.centroids
            );
            noteln!("{line}")?;
            if let Some(f) = json.as_mut() {
                writeln!(f, "{line}").map_err(|e| CliError::Failed(e.to_string()))?;
            }
            if let Some(file) = out {
                write_msh(file, &mesh).map_err(|e| CliError::Failed(format!("{file}: {e}")))?;
            }
        }
    }
    Ok(())
}

/// The harness's `MSH1` mesh file (little endian).
fn write_msh(file: &str, mesh: &Mesh) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(file)?);
    w.write_all(b"MSH1")?;
    w.write_all(&(mesh.num_vertices() as u64).to_le_bytes())?;
    w.write_all(&(mesh.num_triangles() as u64).to_le_bytes())?;
    for p in mesh.vertices() {
        w.write_all(&p[0].to_le_bytes())?;
        w.write_all(&p[1].to_le_bytes())?;
    }
    for t in mesh.triangles() {
        for v in t {
            w.write_all(&v.to_le_bytes())?;
        }
    }
    w.flush()
}
