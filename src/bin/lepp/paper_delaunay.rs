//! `lepp paper delaunay`: Ruppert's grading test (thesis §5.7.4) and the
//! runs above 30° on key- and guitar-like inputs (Figs. 5.40, 5.41).

use crate::{check_flags, CliError};
use lepp::generate;
use lepp::io::read_poly;
use lepp::{Mesh, Pslg, QualityParams, Strategy};
use std::time::Instant;

const STRATEGIES: [(Strategy, &str); 3] =
    [(Strategy::Improved, "5.1"), (Strategy::Original, "3.5"), (Strategy::Centroid, "centroid")];
const SIDES: [f64; 7] = [10.0, 22.0, 50.0, 100.0, 148.0, 500.0, 1000.0];

pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &[], &[])?;
    println!("# Lepp-Delaunay: thesis §5.7.4 and Figs. 5.40/5.41 (lepp {})\n", env!("CARGO_PKG_VERSION"));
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
    let p = QualityParams { min_angle_deg: theta, strategy, ..QualityParams::default() };
    let s = m.refine_quality(&p).map_err(|e| CliError::Failed(e.to_string()))?;
    Ok((m, s, start.elapsed().as_secs_f64()))
}

fn grading_test() -> Result<(), CliError> {
    println!("## Ruppert's grading test, θ = 20° (unit square centred in a square of side d)\n");
    println!(
        "Points of the whole mesh (the 8 input points included) per point selection; ratio to the hand-made \
         mesh of the thesis's construction (see `optimal_points`). Thesis: about 3.0x at d = 22, 3.3x at d = 148, \
         3.4x on average; Ruppert's circumcentre algorithm 4x.\n"
    );
    println!("| d | hand-made | 5.1 points | ratio | 3.5 points | ratio | centroid points | ratio | min angle 5.1 |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut sums = [0.0; 3];
    for d in SIDES {
        let opt = optimal_points(d);
        let mut row = format!("| {d} | {opt} |");
        let mut min_angle = 0.0;
        for (k, (strategy, _)) in STRATEGIES.iter().enumerate() {
            let (m, s, _) = refine(&generate::pslg_annulus(d), 20.0, *strategy)?;
            let ratio = m.num_vertices() as f64 / opt as f64;
            sums[k] += ratio;
            let flag = if s.complete { "" } else { " (incomplete)" };
            row += &format!(" {}{flag} | {ratio:.2}x |", m.num_vertices());
            if k == 0 {
                min_angle = s.min_angle_deg;
            }
        }
        println!("{row} {min_angle:.2}° |");
    }
    let n = SIDES.len() as f64;
    println!("| mean ratio | | | {:.2}x | | {:.2}x | | {:.2}x | |\n", sums[0] / n, sums[1] / n, sums[2] / n);
    println!(
        "For reference, quoted in the Lepp-Delaunay issue (not measured here): at d = 148, θ = 20°, Triangle gives \
         24 vertices, CGAL and spade 48.\n"
    );
    Ok(())
}

fn above_30() -> Result<(), CliError> {
    println!("## θ = 30°-34° on key- and guitar-like inputs (Figs. 5.40, 5.41)\n");
    let mut inputs: Vec<(String, Pslg)> =
        vec![("key (generated)".into(), generate::pslg_key()), ("guitar (generated)".into(), generate::pslg_guitar())];
    let shared = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/pslg/guitar.poly");
    match std::fs::read_to_string(&shared) {
        Ok(text) => {
            let mut p = read_poly("guitar.poly", &text, None).map_err(|e| CliError::Failed(e.to_string()))?.pslg;
            p.convex_hull = true; // its fourth hole clears the hull around the body
            inputs.push(("guitar.poly (shared data)".into(), p));
        }
        Err(_) => println!("*** SKIPPED guitar.poly: {} not found ***\n", shared.display()),
    }
    println!("| input | θ | selection | vertices | min angle | max angle | left below θ | complete | time |");
    println!("|---|---:|---|---:|---:|---:|---:|---|---:|");
    for (name, pslg) in &inputs {
        for theta in [30.0, 32.0, 33.0, 34.0] {
            for (strategy, label) in STRATEGIES {
                let (m, s, secs) = refine(pslg, theta, strategy)?;
                println!(
                    "| {name} | {theta} | {label} | {} | {:.2}° | {:.2}° | {} | {} | {:.1} ms |",
                    m.num_vertices(),
                    s.min_angle_deg,
                    s.max_angle_deg,
                    s.bad_left,
                    s.complete,
                    secs * 1e3
                );
            }
        }
    }
    println!(
        "\nEvery run terminates (input-corner rule, edge-length floor at 1/8 of the input's feature scale, vertex \
         budget); `left below θ` counts the triangles still below θ when it stopped."
    );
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
