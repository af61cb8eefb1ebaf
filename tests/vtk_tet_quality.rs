//! Cross-check of `lepp::tet_quality` against a real VTK (`vtkMeshQuality`
//! on `VTK_TETRA` cells, Debian's python3-vtk9, run through
//! `tests/vtk_tet_quality.py`).
//!
//! Random, jittered regular and Kuhn, sliver, cap, needle, wedge, nearly flat
//! and tie-heavy tetrahedra at scales 1e-6..1e6, each in three corner orders
//! (two of them negative, so inverted tetrahedra are covered too). Angles
//! must agree to 1e-9 degrees, everything else to 1e-9 relative.
//!
//! * VTK's `TetMinAngle` is compared with lepp's `vtk_min_angle` (verdict's
//!   formula), and with the same formula evaluated on lepp's own
//!   `dihedral_angles` (`min(θ01, 180 - θ02, θ12, θ03, 180 - θ13, θ23)`, see
//!   the module docs of `lepp::tet_quality`); and, over the three corner
//!   orders of one tetrahedron, VTK's smallest `TetMinAngle` is
//!   `min(θmin, 180 - θmax)` of lepp's `min_dihedral` and `max_dihedral`.
//!   lepp's dihedral angles come from `atan2`, VTK's from `acos`, which loses
//!   digits near 0° and 180°: these two checks allow `acos`'s error,
//!   1e-12 / sin(θ) degrees, on top of 1e-9.
//! * Huge and tiny tetrahedra: every ordinary tetrahedron is also scaled by a
//!   power of two to coordinates near 1e150 and near 1e-135, where verdict's
//!   products overflow or trip its absolute guards, and lepp's measures there
//!   are compared with VTK's of the unscaled tetrahedron (the volume times
//!   the cube of the factor, infinite where it overflows).
//! * Tetrahedra small or flat enough to trip verdict's absolute guards
//!   (`|V| < 1e-30` and similar, answered with 1e30) are checked only in the
//!   measures where VTK did not answer with its guard value, because lepp
//!   stays scale-invariant there; exactly degenerate tetrahedra are checked
//!   against the documented mapping (VTK 1e30 <-> lepp infinity for the
//!   ratios, <-> lepp 0 for `MinAngle` and the scaled Jacobian).
//!
//! Without python3-vtk9 the test prints "SKIPPED: python3-vtk9 not installed"
//! (uncaptured) and passes, unless `LEPP_REQUIRE_VTK=1`. Run with `--nocapture`
//! to see the measured discrepancies.

use lepp::generate::Rng;
use lepp::tet_quality::{dihedral_angles, tet_quality, TetQuality};
use std::io::Write;
use std::process::Command;

const PYTHON: &str = "/usr/bin/python3";
const NAMES: [&str; 9] = [
    "MinAngle",
    "RadiusRatio",
    "AspectRatio",
    "EdgeRatio",
    "ScaledJacobian",
    "AspectFrobenius",
    "AspectGamma",
    "Shape",
    "Volume",
];
/// verdict's VERDICT_DBL_MAX / VERDICT_DBL_MIN.
const VERDICT_MAX: f64 = 1e30;
const VERDICT_MIN: f64 = 1e-30;

type Tet = [[f64; 3]; 4];

fn values(q: &TetQuality) -> [f64; 9] {
    [
        q.vtk_min_angle,
        q.radius_ratio,
        q.aspect_ratio,
        q.edge_ratio,
        q.scaled_jacobian,
        q.aspect_frobenius,
        q.aspect_gamma,
        q.shape,
        q.volume,
    ]
}

fn range(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.uniform()
}

fn sub(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    [p[0] - q[0], p[1] - q[1], p[2] - q[2]]
}

fn det(p: &Tet) -> f64 {
    let (a, b, c) = (sub(p[1], p[0]), sub(p[2], p[0]), sub(p[3], p[0]));
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])
}

/// Rotation about a random axis (Rodrigues), scale `s`, shift `o`.
fn place(t: Tet, rng: &mut Rng, s: f64, o: [f64; 3]) -> Tet {
    let axis = [range(rng, -1.0, 1.0), range(rng, -1.0, 1.0), range(rng, -1.0, 1.0)];
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let k = axis.map(|c| c / n);
    let (sn, cs) = range(rng, 0.0, std::f64::consts::TAU).sin_cos();
    t.map(|v| {
        let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
        let kxv = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]];
        [0, 1, 2].map(|i| o[i] + s * (v[i] * cs + kxv[i] * sn + k[i] * kv * (1.0 - cs)))
    })
}

/// True if none of verdict's absolute guards fires (100x margin, so that
/// rounding cannot straddle them); order-independent.
fn unguarded(p: &Tet) -> bool {
    let mut min2 = f64::INFINITY;
    for i in 0..4 {
        for j in i + 1..4 {
            let d = sub(p[j], p[i]);
            min2 = min2.min(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        }
    }
    det(p).abs() / 6.0 > 100.0 * VERDICT_MIN && min2 > 100.0 * VERDICT_MIN
}

fn regular() -> Tet {
    let h = 3f64.sqrt();
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, h / 2.0, 0.0], [0.5, h / 6.0, (2.0f64 / 3.0).sqrt()]]
}

const KUHN: Tet = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]];

/// Generated tetrahedra (one corner order each), split into (unguarded, guarded).
fn generated() -> (Vec<Tet>, Vec<Tet>) {
    let mut rng = Rng::new(0x9E37_79B9_7F4A_7C15);
    let mut out = Vec::new();
    // Random tetrahedra at random scales, some far from the origin (so the
    // coordinate differences lose digits, identically in both codes).
    for i in 0..200 {
        let s = 10f64.powf(range(&mut rng, -6.0, 6.0));
        let far = if i % 3 == 0 { 1e3 } else { 1.0 };
        let o = [0; 3].map(|_| s * far * range(&mut rng, -1.0, 1.0));
        out.push([0; 4].map(|_| [0; 3].map(|_| o[0] + s * range(&mut rng, -1.0, 1.0))));
        let last = out.len() - 1;
        for v in out[last].iter_mut() {
            v[1] += o[1] - o[0];
            v[2] += o[2] - o[0];
        }
    }
    // Regular and Kuhn tetrahedra with corners jittered by 10^-1..10^-8.
    for k in 1..=8 {
        for base in [regular(), KUHN] {
            for _ in 0..4 {
                let j = 10f64.powi(-k);
                let t = base.map(|v| v.map(|c| c + j * range(&mut rng, -1.0, 1.0)));
                let s = 10f64.powf(range(&mut rng, -3.0, 3.0));
                out.push(place(t, &mut rng, s, [s * 0.3, -s, 2.0 * s]));
            }
        }
    }
    // Badly shaped families with parameter h = 10^-k: sliver (a square's
    // corners, two lifted by h), cap (apex h over the base's centroid),
    // needle (apex far away), wedge (an edge of length h), spindle.
    for k in 1..=8 {
        let h = 10f64.powi(-k);
        for t in [
            [[0.0, 0.0, 0.0], [1.0, 0.0, h], [1.0, 1.0, 0.0], [0.0, 1.0, h]],
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.9, 0.0], [0.5, 0.3, h]],
            [[0.0, 0.0, 0.0], [h, 0.0, 0.0], [0.0, h, 0.0], [0.2, 0.3, 1.0]],
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1.0, 0.0], [0.5, 1.0, h]],
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, h, 0.0], [0.5, 0.0, h]],
        ] {
            for s in [1e-6, 1.0, 1e6] {
                out.push(place(t, &mut rng, s, [s * 0.37, -s * 1.3, 0.0]));
            }
        }
    }
    // Nearly flat: the fourth corner within 1e-10..1e-14 (relative) of the
    // plane of the other three.
    for _ in 0..60 {
        let [a, b, c] = [0; 3].map(|_| [0; 3].map(|_| range(&mut rng, -1.0, 1.0)));
        let (u, v) = (sub(b, a), sub(c, a));
        let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
        let (s, t, eps) =
            (range(&mut rng, -0.5, 1.0), range(&mut rng, -0.5, 1.0), 10f64.powf(range(&mut rng, -14.0, -10.0)));
        out.push([a, b, c, [0, 1, 2].map(|i| a[i] + s * u[i] + t * v[i] + eps * n[i])]);
    }
    // Ties: regular, Kuhn, the unit corner, in several placements.
    let corner = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for t in [regular(), KUHN, corner] {
        out.push(t);
        for s in [1e-6, 1e6] {
            out.push(t.map(|v| v.map(|c| c * s)));
            out.push(place(t, &mut rng, s, [s, 2.0 * s, -s]));
        }
    }
    out.into_iter().partition(unguarded)
}

/// The three corner orders whose verdict cycles cover the three Hamiltonian
/// cycles of the tetrahedron (the last two are negative for a positive `t`).
fn orders(t: &Tet) -> [Tet; 3] {
    [*t, [t[0], t[1], t[3], t[2]], [t[0], t[2], t[1], t[3]]]
}

/// Exactly degenerate tetrahedra: coplanar, collinear, repeated and coincident points.
fn degenerate() -> Vec<Tet> {
    vec![
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, 0.3, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [0.0, 1.0, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [3.0, 3.0, 3.0]],
        [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        [[1.0, 2.0, 3.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]],
        [[5.0, 5.0, 5.0]; 4],
    ]
}

fn vtk_available() -> bool {
    Command::new(PYTHON)
        .args(["-c", "import vtkmodules.vtkFiltersVerdict"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn run_vtk(tets: &[Tet]) -> Vec<[f64; 9]> {
    let path = std::env::temp_dir().join(format!("lepp_vtk_tet_quality_{}.txt", std::process::id()));
    let mut text = String::new();
    for t in tets {
        // `{:e}` prints the shortest decimal that round-trips exactly.
        let v: Vec<String> = t.iter().flatten().map(|x| format!("{x:e}")).collect();
        text.push_str(&v.join(" "));
        text.push('\n');
    }
    std::fs::write(&path, text).expect("write temp file");
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vtk_tet_quality.py");
    let out = Command::new(PYTHON).arg(script).arg(&path).output().expect("run python");
    let _ = std::fs::remove_file(&path);
    assert!(out.status.success(), "vtk_tet_quality.py failed: {}", String::from_utf8_lossy(&out.stderr));
    let rows: Vec<[f64; 9]> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|s| s.parse().unwrap()).collect();
            v.try_into().expect("9 values per line")
        })
        .collect();
    assert_eq!(rows.len(), tets.len());
    rows
}

/// Discrepancy between lepp's and VTK's value of measure `m`: absolute for
/// `MinAngle` (degrees), relative otherwise; 0 for the documented guard mapping.
fn discrepancy(m: usize, lepp: f64, vtk: f64) -> f64 {
    let guard_zero = matches!(m, 0 | 4);
    if lepp == vtk || (vtk == VERDICT_MAX && (lepp == f64::INFINITY || (guard_zero && lepp == 0.0))) {
        return 0.0;
    }
    if m == 0 {
        return (lepp - vtk).abs();
    }
    (lepp - vtk).abs() / lepp.abs().max(vtk.abs())
}

fn cross(u: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// True if one of verdict's six `acos` arguments in `TetMinAngle` rounds
/// beyond ±1 (or is 0/0): verdict then gets NaN, and its chain of
/// `a < b ? a : b` restarts after it (or returns -1e30 if it is last), so
/// VTK's value is not a minimum; lepp clamps the cosines (documented).
fn verdict_acos_nan(p: &Tet) -> bool {
    let (ab, ad, bc, cd) = (sub(p[1], p[0]), sub(p[3], p[0]), sub(p[2], p[1]), sub(p[3], p[2]));
    let n = [cross(ab, bc), cross(ab, ad), cross(ad, cd), cross(bc, cd)];
    let l = n.map(|v| dot(v, v).sqrt());
    [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)].iter().any(|&(i, j)| {
        let c = dot(n[i], n[j]) / (l[i] * l[j]);
        !(-1.0..=1.0).contains(&c)
    })
}

/// VTK's `TetMinAngle` with its guard value 1e30 (an angle of exactly 0) as 0.
fn vtk_angle(v: f64) -> f64 {
    if v == VERDICT_MAX {
        0.0
    } else {
        v
    }
}

/// verdict's `TetMinAngle` from lepp's dihedral angles by local edge.
fn verdict_min_angle(a: &[f64; 6]) -> f64 {
    [a[0], 180.0 - a[1], a[3], a[2], 180.0 - a[4], a[5]].into_iter().fold(f64::INFINITY, f64::min)
}

/// Allowed difference between an `atan2` dihedral angle of lepp's and
/// verdict's `acos` one, VTK's `deg`: 1e-9 degrees, plus `acos`'s error,
/// ~1e-12 / sin(θ) degrees, plus the angles' sensitivity to the rounding of
/// the coordinate differences (the two codes build their normals from
/// different, not exactly consistent, edge vectors): ~eps (largest
/// coordinate / shortest edge) radians, which needles far from the origin make
/// large.
fn acos_tolerance(deg: f64, t: &Tet) -> f64 {
    let mut lmin = f64::INFINITY;
    for i in 0..4 {
        for j in i + 1..4 {
            lmin = lmin.min(dot(sub(t[j], t[i]), sub(t[j], t[i])).sqrt());
        }
    }
    let cmax = t.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    1e-9 + 1e-12 / deg.to_radians().sin().max(1e-300) + 1e-13 * cmax / lmin
}

/// `x * 2^k` in steps that stay exact while the result is normal.
fn times_pow2(mut x: f64, mut k: i32) -> f64 {
    while k != 0 {
        let step = k.clamp(-500, 500);
        x *= 2f64.powi(step);
        k -= step;
    }
    x
}

/// The exponent that brings the largest coordinate of `t` near `target`.
fn exponent_to(t: &Tet, target: f64) -> i32 {
    let m = t.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    (target / m).log2().floor() as i32
}

struct Worst {
    name: String,
    value: f64,
    at: Option<Tet>,
}

impl Worst {
    fn new(name: &str) -> Worst {
        Worst { name: name.to_string(), value: 0.0, at: None }
    }
    fn note(&mut self, d: f64, t: &Tet) {
        if d > self.value || d.is_nan() {
            self.value = d;
            self.at = Some(*t);
        }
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
    let (plain, guarded) = generated();
    let mut tets: Vec<Tet> = plain.iter().flat_map(orders).collect();
    let n_plain = tets.len();
    tets.extend(degenerate());
    let n_checked = tets.len();
    tets.extend(guarded.iter().flat_map(orders));
    let vtk = run_vtk(&tets);

    let mut worst: Vec<Worst> = NAMES.iter().map(|n| Worst::new(n)).collect();
    let mut from_dihedrals = Worst::new("MinAngle from dihedral_angles");
    let mut extremes = Worst::new("min(θmin, 180-θmax), 3 orders");
    // The acos checks' largest discrepancy relative to their tolerance.
    let mut acos_ratio = 0.0f64;
    let (mut bitwise, mut guard_hits, mut nan_skips, mut scaled) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    let check = |m: usize, t: &Tet, l: f64, v: f64, worst: &mut Worst, failures: &mut Vec<String>| {
        let d = discrepancy(m, l, v);
        if d.is_nan() || d > 1e-9 {
            failures.push(format!("{} of {t:?}: lepp {l} vtk {v}", NAMES[m]));
        }
        worst.note(d, t);
    };
    let nan_case: Vec<bool> = tets.iter().map(verdict_acos_nan).collect();
    for (i, (t, v)) in tets.iter().zip(&vtk).enumerate() {
        let l = values(&tet_quality(t));
        bitwise += usize::from(l == *v);
        // The huge and tiny copies are checked against VTK's values of the original.
        let copies: Vec<(Tet, [f64; 9])> = if i < n_plain {
            [1e150, 1e-135]
                .map(|target| {
                    let k = exponent_to(t, target);
                    let mut want = *v;
                    want[8] = times_pow2(v[8], 3 * k);
                    (t.map(|p| p.map(|c| times_pow2(c, k))), want)
                })
                .to_vec()
        } else {
            Vec::new()
        };
        scaled += copies.len();
        for (ts, want) in std::iter::once((*t, *v)).chain(copies) {
            let ls = values(&tet_quality(&ts));
            for m in 0..9 {
                // Tiny tetrahedra: where verdict's absolute guard answered, lepp
                // (scale-invariant) does not have to.
                if i >= n_checked && (want[m] == VERDICT_MAX || (m == 7 && want[m] == 0.0)) {
                    guard_hits += 1;
                    continue;
                }
                if m == 0 && nan_case[i] {
                    assert!(!ls[0].is_nan(), "NaN vtk_min_angle of {ts:?}");
                    nan_skips += 1;
                    continue;
                }
                check(m, &ts, ls[m], want[m], &mut worst[m], &mut failures);
            }
        }
        if i >= n_plain || nan_case[i] {
            continue;
        }
        // lepp's true dihedral angles against VTK's acos (1e30: verdict's
        // answer for an angle whose cosine rounded to exactly 1).
        let d = (verdict_min_angle(&dihedral_angles(t)) - vtk_angle(v[0])).abs();
        let tol = acos_tolerance(vtk_angle(v[0]), t);
        if d.is_nan() || d > tol {
            failures.push(format!("MinAngle from dihedral_angles of {t:?}: vtk {}", v[0]));
        }
        from_dihedrals.note(d, t);
        acos_ratio = acos_ratio.max(d / tol);
    }
    // Over the three corner orders: min(θmin, 180 - θmax).
    for (g, t) in tets[..n_plain].chunks(3).enumerate() {
        if nan_case[3 * g..3 * g + 3].contains(&true) {
            continue;
        }
        let q = tet_quality(&t[0]);
        let want = (0..3).map(|j| vtk_angle(vtk[3 * g + j][0])).fold(f64::INFINITY, f64::min);
        let d = (q.min_dihedral.min(180.0 - q.max_dihedral) - want).abs();
        let tol = acos_tolerance(want, &t[0]);
        if d.is_nan() || d > tol {
            failures.push(format!("min(θmin, 180-θmax) of {:?}: lepp {:?} vtk {want}", t[0], q));
        }
        extremes.note(d, &t[0]);
        acos_ratio = acos_ratio.max(d / tol);
    }
    eprintln!(
        "vtk_tet_quality: {} tetrahedra through VTK ({n_plain} ordinary = {} in 3 corner orders, {} degenerate, {} \
         below verdict's absolute guards), {bitwise} bitwise identical in all 9 measures; {scaled} huge/tiny copies \
         compared with VTK's values of the originals; {guard_hits} guarded values and {nan_skips} MinAngle values \
         where verdict's acos gives NaN skipped",
        tets.len(),
        n_plain / 3,
        n_checked - n_plain,
        tets.len() - n_checked,
    );
    for (m, w) in worst.iter().chain([&from_dihedrals, &extremes]).enumerate() {
        let kind = if m == 0 || m >= 9 { "abs deg" } else { "rel" };
        let at = w.at.map(|t| format!(" at {t:?}")).unwrap_or_default();
        eprintln!("  {:30} max discrepancy {:.3e} ({kind}){at}", w.name, w.value);
    }
    eprintln!("  acos checks: largest discrepancy / tolerance {acos_ratio:.3e}");
    assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
}
