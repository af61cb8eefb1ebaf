//! `lepp-report paper delaunay`: Ruppert's grading test (thesis §5.7.4) and the
//! runs above 30° on key- and guitar-like inputs (Figs. 5.40, 5.41).

use crate::cli::{check_flags, CliError};
use crate::outln;
use lepp::formats::read_poly;
use lepp::generate;
use lepp::{Mesh, Pslg, QualityParams, Strategy};
use std::time::Instant;

const STRATEGIES: [(Strategy, &str); 3] =
    [(Strategy::Improved, "5.1"), (Strategy::Original, "3.5"), (Strategy::Centroid, "centroid")];
const SIDES: [f64; 7] = [10.0, 22.0, 50.0, 100.0, 148.0, 500.0, 1000.0];

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &[], &[])?;
    outln!("# Lepp-Delaunay: thesis §5.7.4 and Figs. 5.40/5.41 (lepp {})\n", env!("CARGO_PKG_VERSION"))?;
    grading_test()?;
    above_30()
}

/// Points of the thesis's hand-made mesh of the annulus of side `d` at 20°
/// (§5.7.4, Fig. 5.47): on each side of the current square an isosceles
/// triangle with a 20° apex; four closing triangles (base angles 35°) make
/// the next square, turned by 45°. A layer grows the side by a factor from
/// 2.22 (base angles 65°, closing triangles at 20°) to 4.72 (apex 20°) and
/// adds 4 points. After an even number of layers the last square is the
/// outer square itself; after an odd number its corners touch the outer
/// square's sides and 4 more points (its corners) close the mesh with right
/// isosceles triangles. The count is the fewest over the layer numbers that
/// reach side `d`.
fn optimal_points(d: f64) -> usize {
    let grow = |base_deg: f64| (1.0 + base_deg.to_radians().tan()) / 2f64.sqrt();
    let (lo, hi) = (grow(65.0), grow(80.0));
    (1..12)
        .find_map(|layers: i32| {
            let diamond = if layers % 2 == 1 { 2f64.sqrt() } else { 1.0 };
            let reach = (lo.powi(layers) * diamond, hi.powi(layers) * diamond);
            (reach.0 <= d && d <= reach.1).then_some(4 + 4 * layers as usize + if layers % 2 == 1 { 4 } else { 0 })
        })
        .unwrap_or(0)
}

fn refine(pslg: &Pslg, theta: f64, strategy: Strategy) -> Result<(Mesh, lepp::QualityStats, f64), CliError> {
    let mut m = Mesh::from_pslg(pslg).map_err(|e| CliError::Failed(e.to_string()))?;
    let start = Instant::now();
    let p = QualityParams { min_angle_deg: Some(theta), strategy, ..QualityParams::default() };
    let s = m.refine_quality(&p, None, None).map_err(|e| CliError::Failed(e.to_string()))?;
    Ok((m, s, start.elapsed().as_secs_f64()))
}

fn grading_test() -> Result<(), CliError> {
    outln!("## Ruppert's grading test, θ = 20° (unit square centred in a square of side d)\n")?;
    outln!(
        "Points of the whole mesh (the 8 input points included) per point selection; ratio to the hand-made \
         mesh of the thesis's construction (see `optimal_points`). Thesis: about 3.0x at d = 22, 3.3x at d = 148, \
         3.4x on average; Ruppert's circumcentre algorithm 4x.\n"
    )?;
    let peers = Peers::find();
    match &peers {
        Some(p) => {
            outln!("Triangle and CGAL: the peer harness's builds in {} (same input, same run).\n", p.dir.display())
        }
        None => outln!("*** SKIPPED Triangle and CGAL columns: run bench/meshing/run.sh to build them ***\n"),
    }?;
    outln!(
        "| d | hand-made | 5.1 points | ratio | 3.5 points | ratio | centroid points | ratio | min angle 5.1 | \
         Triangle | ratio | CGAL | ratio |"
    )?;
    outln!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")?;
    let mut sums = [0.0; 3];
    for d in SIDES {
        let opt = optimal_points(d);
        let mut row = format!("| {d} | {opt} |");
        let mut min_angle = 0.0;
        for (k, (strategy, _)) in STRATEGIES.iter().enumerate() {
            let (m, s, _) = refine(&generate::pslg_annulus(d), 20.0, *strategy)?;
            let ratio = m.num_vertices() as f64 / opt as f64;
            sums[k] += ratio;
            let flag = if s.is_complete() { "" } else { " (incomplete)" };
            row += &format!(" {}{flag} | {ratio:.2}x |", m.num_vertices());
            if k == 0 {
                min_angle = s.min_angle_deg;
            }
        }
        row += &format!(" {min_angle:.2}° |");
        for peer in ["triangle", "cgal"] {
            match peers.as_ref().map(|p| p.vertices(peer, &generate::pslg_annulus(d), d, 20.0)) {
                Some(Ok(n)) => row += &format!(" {n} | {:.2}x |", n as f64 / opt as f64),
                Some(Err(e)) => row += &format!(" failed: {e} | |"),
                None => row += " | |",
            }
        }
        outln!("{row}")?;
    }
    let n = SIDES.len() as f64;
    outln!("| mean ratio | | | {:.2}x | | {:.2}x | | {:.2}x | | | | | |\n", sums[0] / n, sums[1] / n, sums[2] / n)?;
    outln!(
        "Triangle = Triangle 1.6 (`pq20`, off-centres on), CGAL = refine_Delaunay_mesh_2 with b = sin²20°; \
         vertices counted as the harness's checker does (distinct vertices of in-domain triangles).\n"
    )?;
    Ok(())
}

/// The repository's root (this program's package is tools/).
fn repository() -> &'static std::path::Path {
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// The peer harness's Triangle and CGAL drivers, built by bench/meshing/run.sh
/// (`LEPP_PEER_MESHING` or target/peer-bench/meshing).
struct Peers {
    dir: std::path::PathBuf,
}

impl Peers {
    fn find() -> Option<Peers> {
        let dir = std::env::var_os("LEPP_PEER_MESHING")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| repository().join("target/peer-bench/meshing"));
        let built = ["triangle/tri_c_bench", "cgal/cgal_bench"].iter().all(|b| dir.join(b).is_file());
        built.then_some(Peers { dir })
    }

    /// Runs one peer on `pslg` (the harness's `.pslg` input, `MSH1` output)
    /// and counts the vertices of its triangles.
    fn vertices(&self, peer: &str, pslg: &Pslg, d: f64, theta: f64) -> Result<usize, String> {
        let work = self.dir.join("paper");
        std::fs::create_dir_all(&work).map_err(|e| e.to_string())?;
        let input = work.join(format!("annulus_d{d}.pslg"));
        let output = work.join(format!("annulus_d{d}_{peer}.msh"));
        let mut text = format!("vertices {}\n", pslg.points.len());
        for p in &pslg.points {
            text += &format!("{:?} {:?}\n", p[0], p[1]);
        }
        text += &format!("segments {}\n", pslg.segments.len());
        for s in &pslg.segments {
            text += &format!("{} {}\n", s[0], s[1]);
        }
        text += &format!("holes {}\n", pslg.holes.len());
        for h in &pslg.holes {
            text += &format!("{:?} {:?}\n", h[0], h[1]);
        }
        std::fs::write(&input, text).map_err(|e| e.to_string())?;
        let mut cmd = match peer {
            "triangle" => {
                let mut c = std::process::Command::new(self.dir.join("triangle/tri_c_bench"));
                c.arg(&input).arg(&output).arg(format!("pq{theta}"));
                c
            }
            _ => {
                let mut c = std::process::Command::new(self.dir.join("cgal/cgal_bench"));
                c.arg(&input).arg(&output).arg(format!("{theta:?}")).arg("0.0");
                c
            }
        };
        let status = cmd.stdout(std::process::Stdio::null()).status().map_err(|e| e.to_string())?;
        if !status.success() {
            return Err(format!("{peer} exited with {status}"));
        }
        let bytes = std::fs::read(&output).map_err(|e| e.to_string())?;
        msh_used_vertices(&bytes).ok_or_else(|| format!("{}: not an MSH1 file", output.display()))
    }
}

/// Distinct vertices of the triangles of an `MSH1` file.
fn msh_used_vertices(b: &[u8]) -> Option<usize> {
    let u64_at = |i: usize| Some(u64::from_le_bytes(b.get(i..i + 8)?.try_into().ok()?) as usize);
    if b.get(..4)? != b"MSH1" {
        return None;
    }
    let (nv, nt) = (u64_at(4)?, u64_at(12)?);
    let tris = b.get(20 + 16 * nv..20 + 16 * nv + 12 * nt)?;
    let mut used = vec![false; nv];
    for v in tris.chunks_exact(4) {
        *used.get_mut(u32::from_le_bytes(v.try_into().ok()?) as usize)? = true;
    }
    Some(used.iter().filter(|&&u| u).count())
}

fn above_30() -> Result<(), CliError> {
    outln!("## θ = 30°-34° on key- and guitar-like inputs (Figs. 5.40, 5.41)\n")?;
    let mut inputs: Vec<(String, Pslg)> =
        vec![("key (generated)".into(), generate::pslg_key()), ("guitar (generated)".into(), generate::pslg_guitar())];
    let shared = repository().join("../shared/data/pslg/guitar.poly");
    match std::fs::read_to_string(&shared) {
        Ok(text) => {
            let mut p = read_poly("guitar.poly", &text, None).map_err(|e| CliError::Failed(e.to_string()))?.pslg;
            p.convex_hull = true; // its fourth hole clears the hull around the body
            inputs.push(("guitar.poly (shared data)".into(), p));
        }
        Err(_) => outln!("*** SKIPPED guitar.poly: {} not found ***\n", shared.display())?,
    }
    outln!("| input | θ | selection | vertices | min angle | max angle | left below θ | complete | time |")?;
    outln!("|---|---:|---|---:|---:|---:|---:|---|---:|")?;
    for (name, pslg) in &inputs {
        for theta in [30.0, 32.0, 33.0, 34.0] {
            for (strategy, label) in STRATEGIES {
                let (m, s, secs) = refine(pslg, theta, strategy)?;
                outln!(
                    "| {name} | {theta} | {label} | {} | {:.2}° | {:.2}° | {} | {} | {:.1} ms |",
                    m.num_vertices(),
                    s.min_angle_deg,
                    s.max_angle_deg,
                    s.bad_left,
                    s.is_complete(),
                    secs * 1e3
                )?;
            }
        }
    }
    outln!(
        "\nEvery run terminates (input-corner rule, edge-length floor at 1/8 of the input's feature scale, vertex \
         budget); `left below θ` counts the triangles still below θ when it stopped."
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::optimal_points;

    #[test]
    fn hand_made_counts() {
        // d = 22: two layers, the second square is the outer one (Fig. 5.47).
        assert_eq!(optimal_points(22.0), 12);
        // d = 148: three layers, the diamond touches the outer sides, + 4 corners.
        assert_eq!(optimal_points(148.0), 20);
    }
}
