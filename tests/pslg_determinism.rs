//! `Mesh::from_pslg` is a function of its input: the same PSLG gives the same
//! arrays in every call and every process, and a renumbering of the points
//! gives the same triangulation. The generators aim at the inputs that make
//! a Delaunay triangulation ambiguous or make spade's bulk loader skip points
//! on its first sweep: collinear runs, cocircular sets, grids, near-duplicate
//! points and far points.

mod hash;

use lepp::{Mesh, Pslg, QualityParams};
use proptest::prelude::*;

/// The outcome of meshing, comparable across calls: the hash or the error text.
fn outcome(pslg: &Pslg) -> Result<u64, String> {
    Mesh::from_pslg(pslg).map(|m| hash::of(&m)).map_err(|e| e.to_string())
}

/// The reproducer of the fuzzing find: five collinear points, one far point;
/// every call used to give another triangle order and corner rotation.
fn reproducer() -> Pslg {
    Pslg::from_points(vec![
        [2.0, 33.0],
        [91.0, 33.0],
        [39.0, 33.0],
        [-5.0, 39.0],
        [40.0, 33.0],
        [41.0, 33.0],
        [-61.0, -61.0],
        [-2.8483943054992686e18, -2.8483943054992686e18],
        [0.0, 0.0],
    ])
}

#[test]
fn collinear_run_and_far_point_mesh_the_same_every_call() {
    let first = Mesh::from_pslg(&reproducer()).unwrap();
    first.verify().unwrap();
    assert_eq!(first.num_triangles(), 13);
    for _ in 0..20 {
        assert_eq!(outcome(&reproducer()), Ok(hash::of(&first)));
    }
}

/// Integer points on the circle of radius 65 (many Pythagorean triples), so
/// every four of them are exactly cocircular.
fn circle_65() -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for x in -65i64..=65 {
        let y2 = 65 * 65 - x * x;
        let y = (y2 as f64).sqrt() as i64;
        if y * y == y2 {
            out.push([x as f64, y as f64]);
            if y != 0 {
                out.push([x as f64, -y as f64]);
            }
        }
    }
    out
}

/// A square grid with a collinear run through its middle: four cocircular
/// points in every cell, and the rows collinear with spade's start point.
fn grid(n: usize) -> Vec<[f64; 2]> {
    (0..n * n).map(|k| [(k % n) as f64, (k / n) as f64]).collect()
}

/// The point set of one generated case; `kind` picks the family.
fn points_of(kind: u8, n: usize, offset: (i32, i32), far: f64) -> Vec<[f64; 2]> {
    let mut pts = match kind {
        0 => circle_65(),
        1 => grid(n.clamp(2, 9)),
        2 => (0..n.max(3)).map(|i| [i as f64 * 0.25, 1.5]).chain([[0.3, -1.0], [0.7, 4.0]]).collect(),
        _ => {
            // Near-duplicates: neighbouring doubles around a few grid points.
            let base: Vec<[f64; 2]> = grid(3).iter().map(|p| [p[0] + 1.0, p[1] + 1.0]).collect();
            let mut v = base.clone();
            for p in base.iter().take(n.min(9)) {
                v.push([f64::from_bits(p[0].to_bits() + 1), p[1]]);
            }
            v
        }
    };
    for p in &mut pts {
        p[0] += f64::from(offset.0);
        p[1] += f64::from(offset.1);
    }
    if far != 0.0 {
        pts.push([far, far * 0.5]);
        pts.push([-far * 0.25, far]);
    }
    dedup(pts)
}

/// Exact duplicates are an input error, not the subject here.
fn dedup(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let mut seen = std::collections::BTreeSet::new();
    pts.retain(|p| seen.insert((p[0].to_bits(), p[1].to_bits())));
    pts
}

/// `pslg` with its points renumbered by `perm` (point i becomes perm[i]).
fn renumbered(pslg: &Pslg, perm: &[usize]) -> Pslg {
    let mut points = vec![[0.0; 2]; pslg.points.len()];
    for (i, &p) in pslg.points.iter().enumerate() {
        points[perm[i]] = p;
    }
    let segments =
        pslg.segments.iter().rev().map(|s| [perm[s[0] as usize] as u32, perm[s[1] as usize] as u32]).collect();
    let segment_markers = pslg.segment_markers.iter().rev().copied().collect();
    Pslg { points, segments, segment_markers, ..pslg.clone() }
}

/// A random permutation of 0..n from `seed` (Fisher-Yates on a xorshift).
fn permutation(n: usize, mut seed: u64) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        p.swap(i, (seed % (i as u64 + 1)) as usize);
    }
    p
}

/// The points enclosed by a square boundary whose sides are collinear runs of
/// segments (markers 1..), so the constrained path is exercised too.
fn boxed(mut pts: Vec<[f64; 2]>, per_side: usize) -> Pslg {
    let (lo, hi) = pts.iter().fold(([f64::MAX; 2], [f64::MIN; 2]), |(lo, hi), p| {
        ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
    });
    let (lo, hi) = ([lo[0] - 1.0, lo[1] - 1.0], [hi[0] + 1.0, hi[1] + 1.0]);
    let first = pts.len() as u32;
    let k = per_side.max(1);
    let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    for side in 0..4 {
        let (a, b) = (corners[side], corners[(side + 1) % 4]);
        for j in 0..k {
            let s = j as f64 / k as f64;
            pts.push([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]);
        }
    }
    let m = 4 * k as u32;
    let segments: Vec<[u32; 2]> = (0..m).map(|j| [first + j, first + (j + 1) % m]).collect();
    let segment_markers = (0..m as i32).map(|j| 1 + j % 3).collect();
    Pslg { points: pts, segments, segment_markers, ..Pslg::default() }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Degenerate point sets (hull domain): every call gives the same arrays,
    /// and any renumbering of the points gives the same triangulation.
    #[test]
    fn degenerate_points_mesh_the_same(
        kind in 0u8..4,
        n in 2usize..12,
        offset in (-3i32..4, -3i32..4),
        far in prop_oneof![Just(0.0), Just(1e6), Just(-2.8e18), Just(1e100)],
        seed in 1u64..u64::MAX,
    ) {
        let pslg = Pslg::from_points(points_of(kind, n, offset, far));
        let first = outcome(&pslg);
        for _ in 0..3 {
            prop_assert_eq!(outcome(&pslg), first.clone());
        }
        if let Ok(m) = Mesh::from_pslg(&pslg) {
            m.verify().unwrap();
            prop_assert!(m.is_constrained_delaunay());
            let other = Mesh::from_pslg(&renumbered(&pslg, &permutation(pslg.points.len(), seed))).unwrap();
            prop_assert_eq!(other.canonical_form(), m.canonical_form());
        }
    }

    /// The same with a boundary of collinear segment runs around the points.
    #[test]
    fn degenerate_points_in_a_segment_box_mesh_the_same(
        kind in 0u8..4,
        n in 2usize..10,
        per_side in 1usize..6,
        seed in 1u64..u64::MAX,
    ) {
        let pslg = boxed(points_of(kind, n, (0, 0), 0.0), per_side);
        let first = outcome(&pslg);
        prop_assert!(first.is_ok(), "{:?}", first);
        for _ in 0..3 {
            prop_assert_eq!(outcome(&pslg), first.clone());
        }
        let m = Mesh::from_pslg(&pslg).unwrap();
        m.verify().unwrap();
        prop_assert!(m.is_constrained_delaunay());
        let other = Mesh::from_pslg(&renumbered(&pslg, &permutation(pslg.points.len(), seed))).unwrap();
        prop_assert_eq!(other.canonical_form(), m.canonical_form());
        // And downstream: quality refinement of the same mesh is the same
        // (not for near-duplicates: a 28° mesh of them needs 1-ulp triangles).
        if kind == 3 {
            return Ok(());
        }
        let q = |mut m: Mesh| {
            m.refine_quality(&QualityParams { min_angle_deg: Some(28.0), ..QualityParams::default() }, None, None).unwrap();
            hash::of(&m)
        };
        prop_assert_eq!(q(m), q(Mesh::from_pslg(&pslg).unwrap()));
    }
}

/// Two processes write the same bytes for a degenerate PSLG (the hash seeds
/// of a process are random, so a single process cannot show this).
#[test]
fn another_process_meshes_the_same_bytes() {
    let dir = std::env::temp_dir().join(format!("lepp-pslg-determinism-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A grid, a cocircular set and the reproducer's collinear run and far
    // point, meshed as a convex hull.
    let circle = circle_65().into_iter().map(|p| [p[0] / 8.0 + 20.0, p[1] / 8.0]);
    let run = reproducer().points.into_iter().map(|p| [p[0] - 500.0, p[1]]);
    let pslg = Pslg::from_points(grid(6).into_iter().chain(circle).chain(run).collect());
    let mut poly = format!("{} 2 0 0\n", pslg.points.len());
    for (i, p) in pslg.points.iter().enumerate() {
        poly += &format!("{} {:?} {:?}\n", i + 1, p[0], p[1]);
    }
    poly += "0 0\n0\n";
    std::fs::write(dir.join("in.poly"), poly).unwrap();
    let run = |name: &str| {
        let out = dir.join(format!("{name}.node"));
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_lepp"))
            .arg("mesh")
            .arg(dir.join("in.poly"))
            .args(["--quiet", "-o"])
            .arg(&out)
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success());
        [std::fs::read(&out).unwrap(), std::fs::read(out.with_extension("ele")).unwrap()]
    };
    let (a, b) = (run("a"), run("b"));
    assert!(a == b, "the .node/.ele files differ between two processes");
    let _ = std::fs::remove_dir_all(&dir);
}
