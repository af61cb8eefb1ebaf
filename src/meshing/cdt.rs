//! The constrained Delaunay triangulation of a PSLG (spade), as a lepp mesh
//! of the domain only.
//!
//! Steps: validate; spade's CDT of all points and segments; convert (vertex
//! `i` stays point `i`); flag segment edges constrained with their marker;
//! remove the exterior (flood fill from the hull triangles whose hull edge
//! is not a segment, across unconstrained edges) and the holes (flood fill
//! from the triangle containing each hole point); give each region point's
//! component its id. Flood fills stop at constrained edges only, so an edge
//! between two regions, or between the domain and a removed part, is always
//! constrained. Last, the canonical form (see `Mesh::flip_cocircular` and
//! `Mesh::order_canonically`): spade's bulk loader inserts the points it
//! skips on its first sweep (collinear runs seen from its start point) in
//! the order of a randomly seeded hash set, which changes its triangle order,
//! corner rotation and, where four or more points are cocircular, its choice
//! of diagonals from one call to the next. The canonical form depends only
//! on the points, the segments and the input numbering.

use crate::error::{MeshError, PslgError};
use crate::geometry::{bounding_box, snake_cells, EDGE_CORNERS};
use crate::mesh::{Mesh, NONE};
use crate::meshing::pslg::Pslg;
use crate::predicates::{incircle, orient2d};
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, PositionInTriangulation, Triangulation};
use std::collections::HashMap;

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// What [`Mesh::from_pslg_with_report`] accepted that [`Mesh::from_pslg`]
/// refuses.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct PslgReport {
    /// The hole points (0-based, increasing) that lie outside the domain:
    /// outside the convex hull or in the exterior. They removed nothing.
    pub exterior_holes: Vec<usize>,
}

/// Why a triangle was removed.
const KEPT: u8 = 0;
const EXTERIOR: u8 = 1;
const HOLE: u8 = 2;

impl Mesh {
    /// The constrained Delaunay triangulation of `pslg`, restricted to its
    /// domain. Vertex `i` is point `i` (points outside the domain stay as
    /// unused vertices); segment edges are constrained and carry the
    /// segment's marker; triangles carry the region id of their component
    /// (0 where no region point lies) and the mesh remembers the regions'
    /// area bounds for [`Mesh::refine_quality`]. Parents: every triangle and
    /// vertex is its own.
    ///
    /// A hole point outside the domain (outside the convex hull, or in the
    /// exterior) is an error here ([`PslgError::SeedOutsideDomain`]); see
    /// [`Mesh::from_pslg_with_report`] for Triangle's behaviour, which ignores
    /// it.
    pub fn from_pslg(pslg: &Pslg) -> Result<Mesh, PslgError> {
        Mesh::build_from_pslg(pslg, true).map(|(mesh, _)| mesh)
    }

    /// As [`Mesh::from_pslg`], but a hole point that lies outside the domain
    /// (outside the convex hull, or in the exterior, which is removed anyway)
    /// is ignored, as Triangle does, and listed in
    /// [`PslgReport::exterior_holes`]; the mesh is the one `from_pslg` gives
    /// without those holes. Real `.poly` files have such holes (Triangle's
    /// `guitar.poly`). Every other fault is still an error: a hole point that
    /// is not finite, beyond the coordinate range, or on a segment or point;
    /// a region point outside the domain.
    ///
    /// ```
    /// use lepp::{Mesh, Pslg};
    ///
    /// let pslg = Pslg {
    ///     points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
    ///     segments: vec![[0, 1], [1, 2], [2, 3], [3, 0]],
    ///     holes: vec![[3.0, 0.5]],
    ///     ..Pslg::default()
    /// };
    /// assert!(Mesh::from_pslg(&pslg).is_err());
    /// let (mesh, report) = Mesh::from_pslg_with_report(&pslg)?;
    /// assert_eq!((mesh.num_triangles(), report.exterior_holes), (2, vec![0]));
    /// # Ok::<(), lepp::PslgError>(())
    /// ```
    pub fn from_pslg_with_report(pslg: &Pslg) -> Result<(Mesh, PslgReport), PslgError> {
        Mesh::build_from_pslg(pslg, false)
    }

    /// [`Mesh::from_pslg`] (`strict`: a hole outside the domain is an error)
    /// or [`Mesh::from_pslg_with_report`].
    fn build_from_pslg(pslg: &Pslg, strict: bool) -> Result<(Mesh, PslgReport), PslgError> {
        let mut report = PslgReport::default();
        pslg.validate()?;
        if pslg.points.len() < 3 {
            return Err(PslgError::DegenerateInput { num_points: pslg.points.len() });
        }
        let k = spade_scale(&pslg.points)?;
        let cdt = triangulate(pslg, k)?;
        let (triangles, neighbors, face_to_tri) = inner_triangles(&cdt, pslg, k);
        if triangles.is_empty() {
            return Err(PslgError::DegenerateInput { num_points: pslg.points.len() });
        }
        let mut mesh = Mesh::from_linked(pslg.points.clone(), triangles, neighbors)?;
        mesh.flag_segments(pslg);
        // Flips keep every triangle within its component (they cross no
        // constrained edge), so the seeds' flood fills below are unchanged.
        mesh.flip_cocircular().map_err(PslgError::Mesh)?;
        let hull_domain = pslg.convex_hull || pslg.segments.is_empty();
        let mut removed = vec![KEPT; mesh.num_triangles()];
        if !hull_domain {
            let seeds: Vec<u32> = (0..mesh.num_triangles() as u32)
                .filter(|&t| (0..3).any(|i| mesh.neighbor(t, i) == NONE && !mesh.is_constrained(t, i)))
                .collect();
            mesh.flood(&seeds, &mut removed, EXTERIOR, KEPT);
            if removed.iter().all(|&r| r != KEPT) {
                return Err(PslgError::UnboundedDomain);
            }
        }
        for (index, &h) in pslg.holes.iter().enumerate() {
            let outside = PslgError::SeedOutsideDomain { what: "hole", index };
            let t = match locate((&cdt, &face_to_tri, &mesh), (h, scaled(h, k)), hull_domain, ("hole", index)) {
                Err(e) if e == outside && !strict => {
                    report.exterior_holes.push(index);
                    continue;
                }
                t => t?,
            };
            match removed[t as usize] {
                EXTERIOR if strict => return Err(outside),
                EXTERIOR => report.exterior_holes.push(index),
                HOLE => {} // a second point in the same hole
                _ => mesh.flood(&[t], &mut removed, HOLE, KEPT),
            }
        }
        if removed.iter().all(|&r| r != KEPT) {
            return Err(PslgError::EmptyDomain);
        }
        let mut region = vec![0i32; mesh.num_triangles()];
        for (index, r) in pslg.regions.iter().enumerate() {
            let t = locate((&cdt, &face_to_tri, &mesh), (r.point, scaled(r.point, k)), hull_domain, ("region", index))?;
            if removed[t as usize] != KEPT {
                return Err(PslgError::SeedOutsideDomain { what: "region", index });
            }
            mesh.assign_region(t, r.id, &removed, &mut region);
            mesh.set_region_max_area(r.id, r.max_area);
        }
        for (t, &r) in region.iter().enumerate() {
            mesh.set_region(t as u32, r);
        }
        mesh.retain_triangles(&removed.iter().map(|&r| r == KEPT).collect::<Vec<bool>>());
        mesh.order_canonically();
        // The canonical flips mark the refinement history stale (a flip
        // cannot be undone), but no vertex has been inserted yet: this mesh
        // is the coarsest. Left stale, the first coarsen call would reset
        // the history to the refined mesh and undo nothing (cocircular
        // points, a 3 x 3 grid, found by fuzzing bisection_marks).
        mesh.reset_history();
        Ok((mesh, report))
    }

    /// Sets the constrained bit and marker of every edge that is a segment;
    /// with a hull domain, hull edges are constrained too (marker 0).
    fn flag_segments(&mut self, pslg: &Pslg) {
        let segments = SegmentRows::new(pslg);
        let hull = pslg.convex_hull || pslg.segments.is_empty();
        for t in 0..self.num_triangles() as u32 {
            for (i, c) in EDGE_CORNERS.iter().enumerate() {
                let v = self.triangle(t);
                let seg = segments.find(v[c[0]], v[c[1]]);
                if let Some(s) = seg {
                    // Each side of the edge is visited: both get the marker.
                    self.set_edge_marker_one_side(t, i, pslg.marker(s));
                }
                if seg.is_some() || (hull && self.neighbor(t, i) == NONE) {
                    self.set_constrained(t, i, true);
                }
            }
        }
    }

    /// Marks with `tag` every triangle still `free` that is reachable from
    /// `seeds` without crossing a constrained edge.
    fn flood(&self, seeds: &[u32], state: &mut [u8], tag: u8, free: u8) {
        let mut stack: Vec<u32> = seeds.iter().copied().filter(|&t| state[t as usize] == free).collect();
        for &t in &stack {
            state[t as usize] = tag;
        }
        while let Some(t) = stack.pop() {
            for i in 0..3 {
                let n = self.neighbor(t, i);
                if n != NONE && !self.is_constrained(t, i) && state[n as usize] == free {
                    state[n as usize] = tag;
                    stack.push(n);
                }
            }
        }
    }

    /// Gives region `id` to the component of `t` (later region points win).
    fn assign_region(&self, t: u32, id: i32, removed: &[u8], region: &mut [i32]) {
        let mut seen = removed.to_vec();
        self.flood(&[t], &mut seen, 3, KEPT);
        for (r, s) in region.iter_mut().zip(&seen) {
            if *s == 3 {
                *r = id;
            }
        }
    }

    /// Makes the choice among the constrained Delaunay triangulations of
    /// cocircular points canonical: an unconstrained edge whose quadrilateral
    /// is cocircular (exact incircle 0) is flipped when the perturbed test
    /// [`perturbed_incircle`] says so. The perturbed points are in general
    /// position, so their constrained Delaunay triangulation is unique and
    /// Lawson's flips reach it from any of the unperturbed ones (a cocircular
    /// quadrilateral is strictly convex, and every flip keeps all edges
    /// Delaunay for the unperturbed points). Costs one incircle test per edge.
    fn flip_cocircular(&mut self) -> Result<(), MeshError> {
        let bound = self.lawson_bound();
        let mut flips = 0;
        let mut stack = Vec::new();
        for t in 0..self.num_triangles() as u32 {
            for i in 0..3u8 {
                // Each edge once from the scan; edges a flip changes from the
                // stack (no stack of every edge: the CDT is nearly canonical).
                let n = self.neighbor(t, i as usize);
                if n != NONE && n > t {
                    stack.push((t, i));
                    flips +=
                        self.flip_from(&mut stack, Mesh::must_flip_canonically, bound - flips, "the canonical flips")?;
                }
            }
        }
        Ok(())
    }

    /// Whether edge `i` of `t` is interior, unconstrained, and not locally
    /// Delaunay for the perturbed points.
    #[inline]
    fn must_flip_canonically(&self, t: u32, i: usize) -> bool {
        self.flippable_by(t, i, |a, b, c, d| {
            let det = incircle(a, b, c, d);
            det > 0.0 || (det == 0.0 && perturbed_incircle(a, b, c, d) > 0.0)
        })
    }

    /// Puts the triangles into an order that depends only on the geometry and
    /// the vertex numbering: each triangle's corners rotated to start at its
    /// smallest vertex index, the triangles in cells of a snake order of that
    /// vertex (neighbours in the plane stay near in memory, as spade's order
    /// had them; a counting sort), within a cell by their first two corners
    /// (a directed edge belongs to one triangle, so the order is total).
    fn order_canonically(&mut self) {
        let n = self.num_triangles();
        // The corner with the smallest vertex index, and the triangle's
        // first two corners from it (the key within a cell).
        let (rotation, first): (Vec<u8>, Vec<(u32, u32)>) = self
            .triangles()
            .map(|v| {
                let k = if v[0] < v[1] {
                    if v[0] < v[2] {
                        0
                    } else {
                        2
                    }
                } else if v[1] < v[2] {
                    1
                } else {
                    2
                };
                (k as u8, (v[k], v[(k + 1) % 3]))
            })
            .unzip();
        let (cells, cell) = snake_cells(n, bounding_box(self.vertices().iter().copied()));
        let keys: Vec<u32> = first.iter().map(|&(v, _)| cell(self.vertex(v))).collect();
        let mut start = vec![0u32; cells * cells + 1];
        for &k in &keys {
            start[k as usize + 1] += 1;
        }
        for c in 1..start.len() {
            start[c] += start[c - 1];
        }
        let mut order = vec![0u32; n];
        let mut fill = start.clone();
        for (t, &k) in keys.iter().enumerate() {
            order[fill[k as usize] as usize] = t as u32;
            fill[k as usize] += 1;
        }
        for c in 0..cells * cells {
            order[start[c] as usize..start[c + 1] as usize].sort_unstable_by_key(|&t| first[t as usize]);
        }
        self.permute_triangles(&order, &rotation);
    }
}

/// The sign of `incircle(a, b, c, d)` for cocircular points (exactly 0)
/// under a symbolic perturbation of the lifting map: point p is lifted to
/// x² + y² + ε^r(p), ε infinitesimal, r(p) its rank in (x, y) order. The
/// determinant is linear in each lifted height, so the sign is that of the
/// coefficient of the point of smallest rank: `-orient2d(a, b, c)` for d
/// and, by the determinant's antisymmetry, `orient2d(d, b, c)`,
/// `orient2d(a, d, c)`, `orient2d(a, b, d)` for a, b, c. Four distinct
/// cocircular points have no three collinear, so it is never 0. (The same
/// scheme as Edelsbrunner and Mücke's simulation of simplicity.)
fn perturbed_incircle(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let lowest = [a, b, c, d]
        .iter()
        .enumerate()
        .min_by(|(_, p), (_, q)| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])))
        .map_or(3, |(k, _)| k);
    match lowest {
        0 => orient2d(d, b, c),
        1 => orient2d(a, d, c),
        2 => orient2d(a, b, d),
        _ => -orient2d(a, b, c),
    }
}

/// spade takes coordinates of magnitude 0 or within [2^-142, 2^201] and
/// refuses the others (`TooSmall`, `TooLarge`); lepp takes any finite
/// coordinate up to 1e150 (about 2^498), subnormals included. Scaling every
/// point by one power of two 2^k is exact when no result leaves the normal
/// range, and keeps every orientation and in-circle sign, so the CDT of the
/// scaled points is the CDT of the points. `k` is 0 when the points fit
/// already; no `k` exists when the nonzero magnitudes span more than about
/// 2^342 (1e103): then the smallest coordinate is reported out of range.
const SPADE_MIN_EXPONENT: i32 = -142;
const SPADE_MAX_EXPONENT: i32 = 200;

/// The exponent `k` of the scale 2^k that brings every point into spade's range.
fn spade_scale(points: &[[f64; 2]]) -> Result<i32, PslgError> {
    // (magnitude, point, axis) of the largest and of the smallest nonzero coordinate.
    let mut largest: Option<(f64, usize, usize)> = None;
    let mut smallest: Option<(f64, usize, usize)> = None;
    for (i, p) in points.iter().enumerate() {
        for (axis, c) in p.iter().enumerate() {
            let a = c.abs();
            if a == 0.0 {
                continue;
            }
            if largest.map_or(true, |(m, ..)| a > m) {
                largest = Some((a, i, axis));
            }
            if smallest.map_or(true, |(m, ..)| a < m) {
                smallest = Some((a, i, axis));
            }
        }
    }
    let (Some((big, ..)), Some((small, vertex, axis))) = (largest, smallest) else { return Ok(0) };
    let too_small =
        crate::error::MeshError::CoordinateTooSmall { vertex, axis, value: points[vertex][axis], largest: big };
    // big < 2^(e_big + 1), small >= 2^e_small.
    let k_max = SPADE_MAX_EXPONENT - exponent(big);
    let k_min = SPADE_MIN_EXPONENT - exponent(small);
    if k_min > k_max {
        return Err(too_small.into());
    }
    Ok(0.clamp(k_min, k_max))
}

/// The binary exponent e of a finite nonzero `x`: 2^e <= |x| < 2^(e+1).
fn exponent(x: f64) -> i32 {
    let bits = x.abs().to_bits();
    let biased = (bits >> 52) as i32;
    if biased == 0 {
        // Subnormal: the value is mantissa * 2^-1074.
        let mantissa = bits & ((1 << 52) - 1);
        63 - mantissa.leading_zeros() as i32 - 1074
    } else {
        biased - 1023
    }
}

/// `p` scaled by 2^k (exact for the points; seeds may overflow to infinity,
/// which only ever means "outside").
fn scaled(p: [f64; 2], k: i32) -> Point2<f64> {
    // 2^k as two factors, each a normal power of two, so that k in [-1100, 1100] works.
    let half = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    let (a, b) = (k / 2, k - k / 2);
    Point2::new(p[0] * half(a) * half(b), p[1] * half(a) * half(b))
}

/// spade's CDT of the points (scaled by 2^k, see [`spade_scale`]) and
/// segments; vertex order is kept (the points are distinct, so spade merges none).
fn triangulate(pslg: &Pslg, k: i32) -> Result<Cdt, PslgError> {
    let vertices: Vec<Point2<f64>> = pslg.points.iter().map(|&p| scaled(p, k)).collect();
    let edges: Vec<[usize; 2]> = pslg.segments.iter().map(|s| [s[0] as usize, s[1] as usize]).collect();
    let mut conflict = None;
    let cdt = Cdt::try_bulk_load_cdt(vertices, edges, |e| conflict = Some(e))
        .map_err(|e| PslgError::Triangulation { message: format!("{e:?}") })?;
    if let Some(e) = conflict {
        return Err(PslgError::Triangulation { message: format!("spade reports a conflict at edge {e:?}") });
    }
    if cdt.num_vertices() != pslg.points.len() {
        return Err(PslgError::Triangulation { message: "spade merged points".into() });
    }
    Ok(cdt)
}

/// The segments in rows by their smaller endpoint (a counting sort): an
/// edge's segment is found by scanning a row of a few entries, without the
/// hashing of every edge of the mesh that a map would need.
struct SegmentRows {
    /// Row of point `a`: `ends[start[a]..start[a + 1]]`.
    start: Vec<u32>,
    /// (larger endpoint, segment index).
    ends: Vec<(u32, u32)>,
}

impl SegmentRows {
    fn new(pslg: &Pslg) -> SegmentRows {
        let mut start = vec![0u32; pslg.points.len() + 1];
        for s in &pslg.segments {
            start[s[0].min(s[1]) as usize + 1] += 1;
        }
        for a in 1..start.len() {
            start[a] += start[a - 1];
        }
        let mut fill = start.clone();
        let mut ends = vec![(0, 0); pslg.segments.len()];
        for (k, s) in pslg.segments.iter().enumerate() {
            let a = s[0].min(s[1]) as usize;
            ends[fill[a] as usize] = (s[0].max(s[1]), k as u32);
            fill[a] += 1;
        }
        SegmentRows { start, ends }
    }

    /// The segment joining points `a` and `b`, if any.
    fn find(&self, a: u32, b: u32) -> Option<usize> {
        let (lo, hi) = (a.min(b) as usize, a.max(b));
        let row = &self.ends[self.start[lo] as usize..self.start[lo + 1] as usize];
        row.iter().find(|&&(other, _)| other == hi).map(|&(_, s)| s as usize)
    }
}

/// The inner faces as index triples, their neighbours (neighbour `i`
/// across the edge opposite corner `i`, NONE beyond the hull) from spade's
/// adjacency, and spade face index -> triangle index.
fn inner_triangles(cdt: &Cdt, pslg: &Pslg, k: i32) -> InnerTriangles {
    let index = vertex_map(cdt, pslg, k);
    let mut face_to_tri = vec![NONE; cdt.num_all_faces()];
    let mut triangles = Vec::with_capacity(cdt.num_inner_faces());
    for f in cdt.inner_faces() {
        face_to_tri[f.fix().index()] = triangles.len() as u32;
        triangles.push(f.vertices().map(|v| index(v.fix())));
    }
    // spade's edges run v0 -> v1, v1 -> v2, v2 -> v0: the edge opposite
    // corner i is edge i + 1.
    let neighbors = cdt
        .inner_faces()
        .map(|f| {
            let e = f.adjacent_edges();
            [1, 2, 0].map(|j| e[j].rev().face().as_inner().map_or(NONE, |g| face_to_tri[g.fix().index()]))
        })
        .collect();
    (triangles, neighbors, face_to_tri)
}

type InnerTriangles = (Vec<[u32; 3]>, Vec<[u32; 3]>, Vec<u32>);

/// spade vertex -> point index. spade documents that bulk loading keeps the
/// input order when nothing is merged; if a future version reorders, map
/// back through the coordinates.
fn vertex_map<'a>(cdt: &'a Cdt, pslg: &'a Pslg, k: i32) -> impl Fn(FixedVertexHandle) -> u32 + 'a {
    let key = |p: Point2<f64>| (p.x.to_bits(), p.y.to_bits());
    let same_order = cdt.vertices().zip(&pslg.points).all(|(v, &p)| key(v.position()) == key(scaled(p, k)));
    let by_position: HashMap<(u64, u64), u32> = if same_order {
        HashMap::new()
    } else {
        pslg.points.iter().enumerate().map(|(i, &p)| (key(scaled(p, k)), i as u32)).collect()
    };
    move |h: FixedVertexHandle| {
        if same_order {
            h.index() as u32
        } else {
            by_position[&key(cdt.vertex(h).position())]
        }
    }
}

/// The triangle containing seed point `p` (already scaled like the points;
/// exact, via spade's locate).
/// The triangle containing seed `p`. `hull_domain`: the domain is the convex
/// hull (so the hull is its boundary); otherwise an unconstrained hull edge
/// borders the exterior, and a seed on it is outside.
fn locate(
    (cdt, face_to_tri, mesh): (&Cdt, &[u32], &Mesh),
    (seed, p): ([f64; 2], Point2<f64>),
    hull_domain: bool,
    (what, index): (&'static str, usize),
) -> Result<u32, PslgError> {
    let on_boundary = PslgError::SeedOnBoundary { what, index };
    // Every point lies within 2^201 of the origin (see `spade_scale`): a seed
    // beyond that is outside, and must not reach spade's predicates, which
    // would overflow.
    let limit = f64::from_bits(((SPADE_MAX_EXPONENT + 1 + 1023) as u64) << 52);
    if !(p.x.abs() <= limit && p.y.abs() <= limit) {
        return Err(PslgError::SeedOutsideDomain { what, index });
    }
    // A tiny nonzero coordinate would underflow spade's predicates (spade then
    // panics, found by fuzzing): locate it with lepp's own instead.
    let tiny = f64::from_bits(((SPADE_MIN_EXPONENT + 1023) as u64) << 52);
    if [p.x, p.y].iter().any(|c| *c != 0.0 && c.abs() < tiny) {
        return mesh.locate_exactly(seed, hull_domain).map_err(|boundary| match boundary {
            true => on_boundary,
            false => PslgError::SeedOutsideDomain { what, index },
        });
    }
    match cdt.locate(p) {
        PositionInTriangulation::OnFace(f) => Ok(face_to_tri[f.index()]),
        PositionInTriangulation::OnEdge(e) => {
            let edge = cdt.directed_edge(e);
            if cdt.is_constraint_edge(e.as_undirected()) {
                return Err(on_boundary);
            }
            let (f, g) = (edge.face(), edge.rev().face());
            match (f.as_inner(), g.as_inner()) {
                (Some(inner), Some(_)) => Ok(face_to_tri[inner.fix().index()]),
                // On the convex hull, no segment there.
                _ if hull_domain => Err(on_boundary),
                _ => Err(PslgError::SeedOutsideDomain { what, index }),
            }
        }
        PositionInTriangulation::OnVertex(_) => Err(on_boundary),
        PositionInTriangulation::OutsideOfConvexHull(_) | PositionInTriangulation::NoTriangulation => {
            Err(PslgError::SeedOutsideDomain { what, index })
        }
    }
}

impl Mesh {
    /// The triangle containing `p` by a scan with the exact predicates (for
    /// seeds spade cannot take). `Err(true)`: on a segment, a vertex or (for a
    /// convex-hull domain) the hull; `Err(false)`: outside.
    fn locate_exactly(&self, p: [f64; 2], hull_domain: bool) -> Result<u32, bool> {
        for t in 0..self.num_triangles() as u32 {
            let q = self.points(t);
            let side = [orient2d(q[1], q[2], p), orient2d(q[2], q[0], p), orient2d(q[0], q[1], p)];
            if side.iter().any(|&s| s < 0.0) {
                continue;
            }
            let zeros: Vec<usize> = (0..3).filter(|&i| side[i] == 0.0).collect();
            return match zeros[..] {
                [] => Ok(t),
                [i] if self.is_constrained(t, i) => Err(true),
                [i] if self.neighbors(t)[i] == NONE => Err(hull_domain),
                [_] => Ok(t),
                _ => Err(true), // on a vertex
            };
        }
        Err(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// incircle with point `k` of `p` lifted by +1 above x² + y², in exact
    /// integer arithmetic (the 4x4 lifting determinant, rows a, b, c, d).
    fn lifted_incircle(p: [[i64; 2]; 4], k: usize) -> i128 {
        let row = |i: usize| {
            let [x, y] = p[i].map(i128::from);
            [x, y, x * x + y * y + i128::from(i == k), 1]
        };
        let m: Vec<[i128; 4]> = (0..4).map(row).collect();
        let det3 = |r: [usize; 3], c: [usize; 3]| {
            let e = |i: usize, j: usize| m[r[i]][c[j]];
            e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1)) - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
                + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
        };
        // Expansion along the last column of ones.
        let rows = |skip: usize| {
            let v: Vec<usize> = (0..4).filter(|&i| i != skip).collect();
            [v[0], v[1], v[2]]
        };
        -det3(rows(0), [0, 1, 2]) + det3(rows(1), [0, 1, 2]) - det3(rows(2), [0, 1, 2]) + det3(rows(3), [0, 1, 2])
    }

    /// The perturbed sign equals the sign the determinant takes when the
    /// lowest-ranked point alone is lifted (the determinant is linear in each
    /// lifted height, and 0 unperturbed), for every ordering of cocircular
    /// quadruples; and the unperturbed orientation convention matches.
    #[test]
    fn perturbed_incircle_is_the_lifted_determinant() {
        let circle = [[5, 0], [3, 4], [0, 5], [-3, 4], [-4, -3], [4, -3], [0, -5]];
        let f = |p: [i64; 2]| [p[0] as f64, p[1] as f64];
        let mut checked = 0;
        for a in 0..7 {
            for b in 0..7 {
                for c in 0..7 {
                    for d in 0..7 {
                        let q = [a, b, c, d];
                        if (0..4).any(|i| (0..i).any(|j| q[i] == q[j])) {
                            continue;
                        }
                        let p = q.map(|i| circle[i]);
                        assert_eq!(incircle(f(p[0]), f(p[1]), f(p[2]), f(p[3])), 0.0);
                        let lowest = (0..4).min_by_key(|&i| (p[i][0], p[i][1])).unwrap();
                        // The 4x4 determinant and incircle differ by a fixed sign: calibrate
                        // on a point strictly inside.
                        let s = perturbed_incircle(f(p[0]), f(p[1]), f(p[2]), f(p[3])).signum();
                        let exact = lifted_incircle(p, lowest).signum() as f64;
                        let inside = [p[0], p[1], p[2], [0, 0]];
                        let calib = (incircle(f(inside[0]), f(inside[1]), f(inside[2]), [0.0, 0.0]).signum())
                            * (lifted_incircle(inside, 4).signum() as f64);
                        assert_ne!(s, 0.0);
                        assert_eq!(s, exact * calib, "{p:?}, lowest {lowest}");
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 7 * 6 * 5 * 4);
    }
}
