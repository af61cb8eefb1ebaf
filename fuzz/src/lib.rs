//! Shared pieces of the fuzz targets: structured inputs that make small
//! meshes and PSLGs (mostly valid, sometimes hostile), and the checks every
//! target applies (a snapshot to prove that a failed call changed nothing,
//! area conservation, the smallest-angle bound of Lepp-Bisection).

use lepp::geometry::{min_angle, signed_area};
use lepp::formats::ReadError;
use lepp::{Mesh, Pslg, Region};
use libfuzzer_sys::arbitrary::{self, Arbitrary};

/// Upper bounds that keep one execution well below a millisecond or so.
pub const MAX_POINTS: usize = 48;
pub const MAX_TRIANGLES: usize = 64;
/// Refinement stops being exercised above this many triangles.
pub const MAX_REFINED_TRIANGLES: usize = 6000;
/// Vertex budget of every quality refinement.
pub const MAX_QUALITY_BUDGET: u64 = 48;

/// A coordinate pair: usually a point of a small integer grid (so that
/// collinear, cocircular and repeated points are frequent), sometimes raw bits
/// (NaN, infinities, subnormals, 1e300).
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum Coord {
    Grid(i8, i8),
    Fine(i16, i16),
    Raw(f64, f64),
}

impl Coord {
    pub fn xy(self) -> [f64; 2] {
        match self {
            Coord::Grid(x, y) => [f64::from(x), f64::from(y)],
            Coord::Fine(x, y) => [f64::from(x) / 64.0, f64::from(y) / 64.0],
            Coord::Raw(x, y) => [x, y],
        }
    }
}

/// A similarity applied to every coordinate: scale 2^k (k in [-60, 60], or
/// in [-512, 508] when `wide`, near the ends of the supported range) and an
/// offset, to reach tiny, huge and badly conditioned (far from the origin) meshes.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub struct Placement {
    pub scale_exp: i8,
    pub wide: bool,
    pub offset: Option<(i8, i8, u8)>,
}

impl Placement {
    /// The k of the scale 2^k.
    pub fn exponent(&self) -> i32 {
        if self.wide {
            4 * i32::from(self.scale_exp)
        } else {
            i32::from(self.scale_exp.clamp(-60, 60))
        }
    }

    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let s = 2f64.powi(self.exponent());
        let (ox, oy) = match self.offset {
            None => (0.0, 0.0),
            Some((x, y, e)) => {
                let m = 10f64.powi(i32::from(e % 13));
                (f64::from(x) * m, f64::from(y) * m)
            }
        };
        [p[0] * s + ox, p[1] * s + oy]
    }
}

/// A structured mesh generator: almost always valid input, so that the
/// fuzzer spends its time in refinement rather than in validation.
#[derive(Arbitrary, Clone, Debug)]
pub enum MeshSpec {
    /// An `nx` x `ny` grid of (optionally jittered) cells, each split along
    /// one diagonal (bit per cell), some cells left out.
    Grid { nx: u8, ny: u8, diagonals: u64, removed: u64, jitter: Vec<(i8, i8)>, placement: Placement },
    /// The Delaunay triangulation of the convex hull of some points.
    Hull { points: Vec<Coord>, placement: Placement },
    /// Arbitrary arrays (index base 0): often rejected by the builder.
    Raw { points: Vec<Coord>, triangles: Vec<[i8; 3]> },
}

impl MeshSpec {
    pub fn build(&self) -> Option<Mesh> {
        match self {
            MeshSpec::Grid { nx, ny, diagonals, removed, jitter, placement } => {
                let (nx, ny) = (usize::from(nx % 6) + 1, usize::from(ny % 6) + 1);
                let mut v = Vec::new();
                for j in 0..=ny {
                    for i in 0..=nx {
                        let k = j * (nx + 1) + i;
                        // Jitter below 0.3 of a cell keeps every cell convex.
                        let (dx, dy) = jitter
                            .get(k)
                            .map_or((0.0, 0.0), |&(a, b)| (f64::from(a) / 128.0 * 0.3, f64::from(b) / 128.0 * 0.3));
                        v.push(placement.apply([i as f64 + dx, j as f64 + dy]));
                    }
                }
                let mut t = Vec::new();
                for j in 0..ny {
                    for i in 0..nx {
                        let c = j * nx + i;
                        if c < 64 && removed >> c & 1 == 1 && c != 0 {
                            continue;
                        }
                        let a = (j * (nx + 1) + i) as u32;
                        let (b, cc, d) = (a + 1, a + nx as u32 + 2, a + nx as u32 + 1);
                        if c < 64 && diagonals >> c & 1 == 1 {
                            t.push([a, b, cc]);
                            t.push([a, cc, d]);
                        } else {
                            t.push([a, b, d]);
                            t.push([b, cc, d]);
                        }
                    }
                }
                Mesh::from_triangles(v, &t).ok()
            }
            MeshSpec::Hull { points, placement } => {
                let pts: Vec<[f64; 2]> = points.iter().take(MAX_POINTS).map(|c| placement.apply(c.xy())).collect();
                Mesh::from_pslg(&Pslg::from_points(pts)).ok()
            }
            MeshSpec::Raw { points, triangles } => {
                let pts: Vec<[f64; 2]> = points.iter().take(MAX_POINTS).map(|c| c.xy()).collect();
                // A negative index becomes a huge one: refused, as before.
                let tri: Vec<[u32; 3]> = triangles.iter().take(MAX_TRIANGLES).map(|t| t.map(|i| i as u32)).collect();
                Mesh::from_triangles(pts, &tri).ok()
            }
        }
    }
}

/// A PSLG with small indices (taken modulo the number of points, so that most
/// segments exist).
#[derive(Arbitrary, Clone, Debug)]
pub struct PslgSpec {
    pub points: Vec<Coord>,
    pub segments: Vec<(u8, u8, i8)>,
    pub holes: Vec<Coord>,
    pub regions: Vec<(Coord, i8, u8)>,
    pub convex_hull: bool,
    pub placement: Placement,
}

impl PslgSpec {
    pub fn build(&self) -> Pslg {
        let points: Vec<[f64; 2]> = self.points.iter().take(MAX_POINTS).map(|c| self.placement.apply(c.xy())).collect();
        let n = points.len().max(1);
        let segments: Vec<(u8, u8, i8)> = self.segments.iter().take(2 * MAX_POINTS).copied().collect();
        Pslg {
            segments: segments.iter().map(|&(a, b, _)| [u32::from(a) % n as u32, u32::from(b) % n as u32]).collect(),
            segment_markers: segments.iter().map(|&(_, _, m)| i32::from(m)).collect(),
            holes: self.holes.iter().take(4).map(|c| self.placement.apply(c.xy())).collect(),
            regions: self
                .regions
                .iter()
                .take(4)
                .map(|&(c, id, a)| Region {
                    point: self.placement.apply(c.xy()),
                    id: i32::from(id),
                    // 0: no bound; otherwise a bound in units of the placement's scale².
                    max_area: if a == 0 { 0.0 } else { self.placement.apply([f64::from(a) / 16.0, 0.0])[0].abs() },
                })
                .collect(),
            convex_hull: self.convex_hull,
            points,
        }
    }
}

/// Everything observable about a mesh, to prove that a failed call changed nothing.
#[derive(Debug, PartialEq)]
pub struct Snapshot {
    vertices: Vec<[u64; 2]>,
    triangles: Vec<[u32; 3]>,
    neighbors: Vec<[u32; 3]>,
    edge_markers: Vec<[i32; 3]>,
    triangle_markers: Vec<i32>,
    marked: Vec<u32>,
    triangle_parents: Vec<u32>,
    vertex_parents: Vec<[u32; 2]>,
}

impl Snapshot {
    pub fn of(mesh: &Mesh) -> Snapshot {
        let nt = mesh.num_triangles() as u32;
        Snapshot {
            vertices: mesh.vertices().iter().map(|p| [p[0].to_bits(), p[1].to_bits()]).collect(),
            triangles: mesh.triangles().collect(),
            neighbors: (0..nt).map(|t| mesh.neighbors(t)).collect(),
            edge_markers: (0..nt).map(|t| mesh.edge_markers(t)).collect(),
            triangle_markers: (0..nt).map(|t| mesh.triangle_marker(t)).collect(),
            marked: mesh.marked().to_vec(),
            triangle_parents: (0..nt).map(|t| mesh.triangle_parent(t)).collect(),
            vertex_parents: (0..mesh.num_vertices() as u32).map(|v| mesh.vertex_parents(v)).collect(),
        }
    }
}

/// Panics with the broken invariant if `mesh` does not verify.
pub fn check(mesh: &Mesh, after: &str) {
    if let Err(e) = mesh.verify() {
        panic!("verify failed after {after}: {e}");
    }
}

/// Sum of the triangle areas.
pub fn total_area(mesh: &Mesh) -> f64 {
    (0..mesh.num_triangles() as u32).map(|t| signed_area(&mesh.points(t))).sum()
}

/// Smallest angle of the mesh (radians; π for no triangles).
pub fn mesh_min_angle(mesh: &Mesh) -> f64 {
    (0..mesh.num_triangles() as u32).map(|t| min_angle(&mesh.points(t))).fold(std::f64::consts::PI, f64::min)
}

/// Panics unless the total area of `mesh` is `before` up to rounding:
/// refinement subdivides the domain, it neither loses nor adds area. The
/// allowance is relative (1e-9), plus a few ulps of the coordinates' magnitude
/// times each triangle's perimeter, for meshes far from the origin, where
/// each inserted midpoint is rounded.
pub fn check_area(before: f64, mesh: &Mesh, what: &str) {
    let after = total_area(mesh);
    let m = mesh.vertices().iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    let perimeters: f64 = (0..mesh.num_triangles() as u32)
        .map(|t| {
            let p = mesh.points(t);
            (0..3).map(|i| (p[i][0] - p[(i + 1) % 3][0]).hypot(p[i][1] - p[(i + 1) % 3][1])).sum::<f64>()
        })
        .sum();
    let tol = 1e-9 * before.abs() + 16.0 * f64::EPSILON * m * perimeters;
    assert!(
        (before - after).abs() <= tol,
        "{what} changed the total area from {before:e} to {after:e} (allowed {tol:e})"
    );
}

/// Every edge with its marker, by its endpoints' coordinates (numbering-free), sorted.
pub fn edge_marker_set(mesh: &Mesh) -> Vec<([u64; 2], [u64; 2], i32)> {
    let key = |p: [f64; 2]| [p[0].to_bits(), p[1].to_bits()];
    let mut out = Vec::new();
    for t in 0..mesh.num_triangles() as u32 {
        let (p, n, mk) = (mesh.points(t), mesh.neighbors(t), mesh.edge_markers(t));
        for i in 0..3 {
            if n[i] == lepp::NONE || n[i] > t {
                let (a, b) = (key(p[(i + 1) % 3]), key(p[(i + 2) % 3]));
                out.push((a.min(b), a.max(b), mk[i]));
            }
        }
    }
    out.sort_unstable();
    out
}

/// A reader's error says something and names a line of the file it read.
pub fn check_read_error(e: &ReadError, text: &str) {
    match e {
        ReadError::Syntax { line, message, .. } => {
            assert!(!message.is_empty());
            assert!(*line >= 1 && *line <= text.lines().count().max(1), "error on line {line} of a shorter file: {e}");
        }
        ReadError::Mesh(m) => assert!(!m.to_string().is_empty()),
        // Only `read_file` (not fuzzed here: it reads paths) gives these.
        ReadError::Pslg(_) | ReadError::Io { .. } | ReadError::UnknownFormat { .. } => {
            panic!("a text reader gave a file-level error: {e}")
        }
    }
}

/// A mesh written and read back is the same mesh, with the same triangle and
/// edge markers.
pub fn check_round_trip(back: &Mesh, mesh: &Mesh, format: &str) {
    assert!(back.canonical_form() == mesh.canonical_form(), "{format}: write + read changed the mesh");
    let markers = |m: &Mesh| {
        let mut v: Vec<i32> = (0..m.num_triangles() as u32).map(|t| m.triangle_marker(t)).collect();
        v.sort_unstable();
        v
    };
    assert_eq!(markers(back), markers(mesh), "{format}: write + read changed the triangle markers");
    assert!(edge_marker_set(back) == edge_marker_set(mesh), "{format}: write + read changed the edge markers");
}

/// The C ABI's numbering, modelled apart from `capi/`: a flat list counted
/// from `base` as the core's 0-based indices; `None` for a base other than
/// 0 and 1 or an index below the base.
pub fn zero_based(flat: &[i32], base: i32) -> Option<Vec<u32>> {
    if base != 0 && base != 1 {
        return None;
    }
    flat.iter().map(|&i| u32::try_from(i64::from(i) - i64::from(base)).ok()).collect()
}

/// A mesh from flat C arrays counted from `base`, as `lepp_mesh_from_triangles` takes them.
pub fn mesh_from_c(xy: &[f64], tri: &[i32], base: i32) -> Result<Mesh, String> {
    if xy.len() % 2 != 0 || tri.len() % 3 != 0 {
        return Err(format!("{} coordinates, {} indices: not whole records", xy.len(), tri.len()));
    }
    let t = zero_based(tri, base).ok_or_else(|| format!("index base {base} or an index below it"))?;
    let points = xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let t: Vec<[u32; 3]> = t.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    Mesh::from_triangles(points, &t).map_err(|e| e.to_string())
}

/// `lepp_mesh_mark`'s list counted from `base`, on the Rust API.
pub fn mark_from_c(mesh: &mut Mesh, list: &[i32], base: i32) -> Result<(), String> {
    let l = zero_based(list, base).ok_or_else(|| format!("index base {base} or an index below it"))?;
    mesh.mark(&l).map_err(|e| e.to_string())
}
