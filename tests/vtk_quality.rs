//! Cross-check of `lepp::quality::triangle_quality` against a real VTK
//! (`vtkMeshQuality`, Debian's python3-vtk9, run through `tests/vtk_quality.py`).
//!
//! Random, needle, near-flat and tie-heavy triangles at scales 1e-6..1e6, each in
//! both orientations (lepp stores triangles CCW, but VTK 9.1 reports the same
//! unsigned values for CW ones, and so does lepp). Angles must agree to 1e-9
//! degrees, everything else to 1e-9 relative.
//!
//! Triangles small or flat enough to trip verdict's *absolute* guards
//! (`|a x b|^2 < 1e-30` and similar, answered with 1e30, or 0 for the scaled
//! Jacobian) are checked only in the measures where VTK did not answer with
//! its guard value, because lepp deliberately stays scale-invariant there;
//! exactly degenerate triangles are checked against the documented mapping
//! (VTK 1e30 <-> lepp infinity, VTK shape 1/1e30 <-> lepp 0).
//!
//! Without python3-vtk9 the test prints "SKIPPED: python3-vtk9 not installed"
//! (uncaptured) and passes, unless `LEPP_REQUIRE_VTK=1`. Run with `--nocapture`
//! to see the measured discrepancies.

use lepp::quality::{triangle_quality, TriangleQuality};
use std::io::Write;
use std::process::Command;

const PYTHON: &str = "/usr/bin/python3";
const NAMES: [&str; 8] =
    ["MinAngle", "MaxAngle", "AspectRatio", "RadiusRatio", "EdgeRatio", "Shape", "ScaledJacobian", "Area"];
/// verdict's VERDICT_DBL_MAX / VERDICT_DBL_MIN.
const VERDICT_MAX: f64 = 1e30;
const VERDICT_MIN: f64 = 1e-30;

type Tri = [[f64; 2]; 3];

/// xorshift64*: deterministic, std only.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn values(q: &TriangleQuality) -> [f64; 8] {
    [q.min_angle, q.max_angle, q.aspect_ratio, q.radius_ratio, q.edge_ratio, q.shape, q.scaled_jacobian, q.area]
}

/// Similarity map: rotate by `theta`, scale by `s`, shift by `o`.
fn place(t: Tri, theta: f64, s: f64, o: [f64; 2]) -> Tri {
    let (sn, cs) = theta.sin_cos();
    t.map(|v| [o[0] + s * (cs * v[0] - sn * v[1]), o[1] + s * (sn * v[0] + cs * v[1])])
}

/// True if none of verdict's absolute guards fires (see the module docs).
fn unguarded(p: &Tri) -> bool {
    let d = |i: usize, j: usize| {
        let (x, y) = (p[j][0] - p[i][0], p[j][1] - p[i][1]);
        (x * x + y * y, [x, y])
    };
    let (l01, a) = d(0, 1);
    let (l12, b) = d(1, 2);
    let (l20, _) = d(2, 0);
    let cross = a[0] * b[1] - a[1] * b[0];
    // 100x margin over the thresholds so rounding cannot straddle them.
    cross * cross > 100.0 * VERDICT_MIN && l01.min(l12).min(l20) > 100.0 * VERDICT_MIN
}

/// Generated triangles, split into (unguarded, guarded); both orientations.
fn generated() -> (Vec<Tri>, Vec<Tri>) {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut out = Vec::new();
    // Random triangles at random scales, some far from the origin (so the
    // coordinate differences lose digits, identically in both codes).
    for i in 0..200 {
        let s = 10f64.powf(rng.range(-6.0, 6.0));
        let far = if i % 3 == 0 { 1e3 } else { 1.0 };
        let o = [s * far * rng.range(-1.0, 1.0), s * far * rng.range(-1.0, 1.0)];
        out.push([0; 3].map(|_| [o[0] + s * rng.range(-1.0, 1.0), o[1] + s * rng.range(-1.0, 1.0)]));
    }
    // Needles: apex at height 10^-k over various points of the base, the
    // middle (region V), an end (IV), beyond it (very obtuse), at scales 1e-6..1e6.
    for k in 1..=8 {
        for x in [0.5, 0.25, 0.01, 0.99, 1e-9, -0.3, 1.7] {
            for s in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
                let theta = rng.range(0.0, std::f64::consts::TAU);
                let h = 10f64.powi(-k);
                out.push(place([[0.0, 0.0], [1.0, 0.0], [x, h]], theta, s, [s * 0.37, -s * 1.3]));
            }
        }
    }
    // Nearly flat: apex within 1e-10..1e-14 (relative) of the base line.
    for _ in 0..60 {
        let a = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
        let b = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
        let t = rng.range(-0.5, 1.5);
        let eps = 10f64.powf(rng.range(-14.0, -10.0));
        let c = [a[0] + t * (b[0] - a[0]) - eps * (b[1] - a[1]), a[1] + t * (b[1] - a[1]) + eps * (b[0] - a[0])];
        out.push([a, b, c]);
    }
    // Ties: equilateral, right isosceles, isosceles, in several placements.
    let h3 = 3f64.sqrt() / 2.0;
    for t in [
        [[0.0, 0.0], [1.0, 0.0], [0.5, h3]],
        [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        [[0.0, 0.0], [2.0, 0.0], [1.0, 5.0]],
        [[0.0, 0.0], [2.0, 0.0], [1.0, 0.1]],
    ] {
        out.push(t);
        for s in [1e-6, 1e6] {
            out.push(place(t, 0.3, s, [0.0, 0.0]));
            out.push(place(t, std::f64::consts::FRAC_PI_2, s, [s, 2.0 * s]));
        }
    }
    let cw: Vec<Tri> = out.iter().map(|t| [t[0], t[2], t[1]]).collect();
    out.extend(cw);
    out.into_iter().partition(unguarded)
}

/// Exactly degenerate triangles: collinear, repeated and coincident points.
fn degenerate() -> Vec<Tri> {
    vec![
        [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
        [[0.0, 0.0], [1.0, 1.0], [3.0, 3.0]],
        [[0.0, 0.0], [3.0, 3.0], [1.0, 1.0]],
        [[1.0, 2.0], [1.0, 2.0], [4.0, -1.0]],
        [[1.0, 2.0], [4.0, -1.0], [4.0, -1.0]],
        [[5.0, 5.0], [5.0, 5.0], [5.0, 5.0]],
    ]
}

fn vtk_available() -> bool {
    Command::new(PYTHON)
        .args(["-c", "import vtkmodules.vtkFiltersVerdict"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn run_vtk(tris: &[Tri]) -> Vec<[f64; 8]> {
    let path = std::env::temp_dir().join(format!("lepp_vtk_quality_{}.txt", std::process::id()));
    let mut text = String::new();
    for t in tris {
        // `{:e}` prints the shortest decimal that round-trips exactly.
        let v: Vec<String> = t.iter().flatten().map(|x| format!("{x:e}")).collect();
        text.push_str(&v.join(" "));
        text.push('\n');
    }
    std::fs::write(&path, text).expect("write temp file");
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vtk_quality.py");
    let out = Command::new(PYTHON).arg(script).arg(&path).output().expect("run python");
    let _ = std::fs::remove_file(&path);
    assert!(out.status.success(), "vtk_quality.py failed: {}", String::from_utf8_lossy(&out.stderr));
    let rows: Vec<[f64; 8]> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
            v.try_into().expect("8 values per line")
        })
        .collect();
    assert_eq!(rows.len(), tris.len());
    rows
}

/// Discrepancy between lepp's and VTK's value of measure `m`: absolute for the
/// angles (degrees), relative otherwise; 0 for the documented guard mapping.
fn discrepancy(m: usize, lepp: f64, vtk: f64) -> f64 {
    if (vtk == VERDICT_MAX && lepp == f64::INFINITY) || (m == 5 && vtk == 1.0 / VERDICT_MAX && lepp == 0.0) {
        return 0.0;
    }
    if m < 2 {
        return (lepp - vtk).abs();
    }
    let scale = lepp.abs().max(vtk.abs());
    if scale == 0.0 {
        0.0
    } else {
        (lepp - vtk).abs() / scale
    }
}

#[test]
fn agrees_with_vtk_mesh_quality() {
    if !vtk_available() {
        if std::env::var("LEPP_REQUIRE_VTK").as_deref() == Ok("1") {
            panic!("LEPP_REQUIRE_VTK=1 but {PYTHON} cannot import vtk (apt-get install python3-vtk9)");
        }
        // Straight to the stderr handle: libtest captures `eprintln!` of passing tests.
        let _ = writeln!(
            std::io::stderr(),
            "\n*** SKIPPED: python3-vtk9 not installed ({PYTHON} cannot import vtk); VTK cross-check not run ***\n"
        );
        return;
    }
    let (mut tris, guarded) = generated();
    let n_plain = tris.len();
    tris.extend(degenerate());
    let n_checked = tris.len();
    tris.extend(guarded);
    let vtk = run_vtk(&tris);

    let mut worst = [(0.0f64, 0usize); 8];
    let (mut bitwise, mut guard_hits) = (0, 0);
    let mut failures = Vec::new();
    for (i, (t, v)) in tris.iter().zip(&vtk).enumerate() {
        let l = values(&triangle_quality(t));
        bitwise += usize::from(l == *v);
        for m in 0..8 {
            // Tiny triangles: where verdict's absolute guard answered, lepp
            // (scale-invariant) does not have to.
            let guard_value = match m {
                2..=4 => VERDICT_MAX,
                6 => 0.0,
                _ => f64::NAN,
            };
            if i >= n_checked && v[m] == guard_value {
                guard_hits += 1;
                continue;
            }
            let d = discrepancy(m, l[m], v[m]);
            if d.is_nan() || d > 1e-9 {
                failures.push(format!("{} of {t:?}: lepp {} vtk {}", NAMES[m], l[m], v[m]));
            }
            if d > worst[m].0 || d.is_nan() {
                worst[m] = (d, i);
            }
        }
    }
    eprintln!(
        "vtk_quality: {} triangles ({n_plain} ordinary, {} degenerate, {} below verdict's absolute \
         guards, {guard_hits} guarded values skipped); {bitwise} bitwise identical in all 8 measures",
        tris.len(),
        n_checked - n_plain,
        tris.len() - n_checked,
    );
    for m in 0..8 {
        let kind = if m < 2 { "abs deg" } else { "rel" };
        let at = if worst[m].0 > 0.0 { format!(" at {:?}", tris[worst[m].1]) } else { String::new() };
        eprintln!("  {:15} max discrepancy {:.3e} ({kind}){at}", NAMES[m], worst[m].0);
    }
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
}
