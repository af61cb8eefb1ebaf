//! No two triangles of a caller's mesh overlap. After the edge checks of
//! `build` (every triangle counter-clockwise, the two triangles of an edge on
//! opposite sides of it) the mesh covers the plane like a local
//! homeomorphism across every edge. Two things can still put two triangles
//! over one point:
//!
//! 1. a vertex whose triangles turn around it more than once (or two fans of
//!    one vertex that cover a common direction): checked per vertex, by
//!    counting the triangles whose corner contains one reference direction;
//! 2. two parts of the mesh over each other. The number of triangles over a
//!    point off the boundary is then the winding number of the boundary
//!    curves around it (each boundary edge directed with the mesh on its
//!    left). With no vertex turning twice, that number is at most 1 exactly
//!    when no two boundary edges cross (or run along each other, or touch
//!    from the covered side) and just inside each boundary curve it is 1.
//!    The first is tested over a uniform grid of the boundary edges, the
//!    second by the crossing count of a horizontal ray from one vertex of
//!    each curve, over strips of the boundary edges.
//!
//! Every decision is an exact orientation test. Touching without covering a
//! common area (a hanging node, two patches side by side with their own
//! vertices) is not an overlap: such meshes are accepted as before.

use super::NONE;
use crate::error::MeshError;
use crate::predicates::orient2d;

/// A boundary edge `a -> b` with the mesh on its left, and its triangle.
#[derive(Clone, Copy)]
struct Edge {
    a: u32,
    b: u32,
    t: u32,
}

/// Refuses a mesh in which two triangles overlap, naming two of them.
pub(super) fn check(vertices: &[[f64; 2]], tris: &[[u32; 3]], nbr: &[[u32; 3]]) -> Result<(), MeshError> {
    let mut edges = Vec::new();
    for (t, (c, n)) in tris.iter().zip(nbr).enumerate() {
        for i in 0..3 {
            if n[i] == NONE {
                edges.push(Edge { a: c[(i + 1) % 3], b: c[(i + 2) % 3], t: t as u32 });
            }
        }
    }
    check_vertices(vertices, tris, &edges)?;
    if edges.len() > 3 {
        check_crossings(vertices, &edges)?;
        check_nesting(vertices, tris, nbr, &edges)?;
    }
    Ok(())
}

/// Does the corner of `v` from direction `a` to `b` (counter-clockwise, less
/// than π) contain the direction of `d`? Half-open: `a`'s direction is in,
/// `b`'s is out, so one turn around `v` contains every direction once.
#[inline]
fn corner_contains(p: &[[f64; 2]], v: u32, a: u32, b: u32, d: u32) -> bool {
    let (v, a, b, d) = (p[v as usize], p[a as usize], p[b as usize], p[d as usize]);
    let o = orient2d(v, a, d);
    if o > 0.0 {
        orient2d(v, d, b) > 0.0
    } else {
        // On the line of `a`: in when on its side of `v` (then before `b`,
        // as the corner is less than π).
        o == 0.0 && same_ray(v, a, d)
    }
}

/// `d` on the ray from `v` through `a` (given that the three are collinear).
fn same_ray(v: [f64; 2], a: [f64; 2], d: [f64; 2]) -> bool {
    let side = |x: f64, o: f64| x.partial_cmp(&o);
    side(a[0], v[0]) == side(d[0], v[0]) && side(a[1], v[1]) == side(d[1], v[1])
}

/// The quarter of the plane around `v` that the direction to `q` falls in:
/// 0 for angles in [0, π/2), 1 in [π/2, π), 2 in [π, 3π/2), 3 in [3π/2, 2π).
/// Exact: comparisons only (`q != v`).
#[inline]
fn quadrant(v: [f64; 2], q: [f64; 2]) -> u32 {
    match (q[0] > v[0], q[1] > v[1], q[0] < v[0], q[1] < v[1]) {
        (true, _, _, false) => 0,
        (false, true, _, _) => 1,
        (_, false, true, _) => 2,
        _ => 3,
    }
}

/// Check 1: the corners at each vertex turn around it at most once. A
/// corner (less than π, counter-clockwise) crosses 0, 1 or 2 quadrant
/// boundaries, exactly; the corners of a closed fan cross 4 per turn. So an
/// inner vertex must count exactly 4, and a boundary vertex (one open fan)
/// fewer than 4 for certain; 4 there is decided exactly (a slit's tip turns a
/// full 2π without overlap), and a vertex where several fans meet (two
/// patches touching at a corner) needs every fan's first direction in one
/// corner only.
fn check_vertices(p: &[[f64; 2]], tris: &[[u32; 3]], edges: &[Edge]) -> Result<(), MeshError> {
    let mut fans = vec![0u8; p.len()];
    for e in edges {
        fans[e.a as usize] = fans[e.a as usize].saturating_add(1);
    }
    let mut crossings = vec![0u32; p.len()];
    for t in tris {
        let [a, b, c] = t.map(|v| p[v as usize]);
        // The quadrants of the three edges; the reverse direction is two
        // quadrants on (the partition is symmetric under a half turn).
        let (ab, bc, ca) = (quadrant(a, b), quadrant(b, c), quadrant(c, a));
        crossings[t[0] as usize] += (ca + 2 - ab) & 3;
        crossings[t[1] as usize] += (ab + 2 - bc) & 3;
        crossings[t[2] as usize] += (bc + 2 - ca) & 3;
    }
    // Vertices to decide exactly, with the directions each must have once.
    let mut exact: std::collections::BTreeMap<u32, (Vec<u32>, Vec<[u32; 2]>)> = std::collections::BTreeMap::new();
    for (v, &c) in crossings.iter().enumerate() {
        match fans[v] {
            0 if c != 0 && c != 4 => {
                let t = tris.iter().find(|t| t.contains(&(v as u32))).expect("a vertex with corners");
                let k = t.iter().position(|&x| x == v as u32).expect("a corner");
                return Err(covering_twice(p, tris, v as u32, t[(k + 1) % 3]));
            }
            0 => {}
            1 if c < 4 => {}
            _ => {
                exact.insert(v as u32, (Vec::new(), Vec::new()));
            }
        }
    }
    if exact.is_empty() {
        return Ok(());
    }
    for e in edges {
        if let Some(at) = exact.get_mut(&e.a) {
            at.0.push(e.b);
        }
    }
    for t in tris {
        for k in 0..3 {
            if let Some(at) = exact.get_mut(&t[k]) {
                at.1.push([t[(k + 1) % 3], t[(k + 2) % 3]]);
            }
        }
    }
    for (&v, (starts, corners)) in &exact {
        for &d in starts {
            if corners.iter().filter(|c| corner_contains(p, v, c[0], c[1], d)).count() != 1 {
                return Err(covering_twice(p, tris, v, d));
            }
        }
    }
    Ok(())
}

/// The corners at `v`: (triangle, from, to), counter-clockwise.
fn corners_at(tris: &[[u32; 3]], v: u32) -> impl Iterator<Item = (usize, u32, u32)> + '_ {
    tris.iter()
        .enumerate()
        .filter_map(move |(t, c)| c.iter().position(|&x| x == v).map(|k| (t, c[(k + 1) % 3], c[(k + 2) % 3])))
}

/// The error for a vertex whose corners cover direction `d` twice: the first
/// two triangles that do.
fn covering_twice(p: &[[f64; 2]], tris: &[[u32; 3]], v: u32, d: u32) -> MeshError {
    let mut over = corners_at(tris, v).filter(|&(_, a, b)| corner_contains(p, v, a, b, d)).map(|c| c.0);
    let first = over.next().unwrap_or(0);
    let second = over.next().unwrap_or(first);
    MeshError::TrianglesOverlap { triangles: [first.min(second), first.max(second)] }
}

/// Check 2a: no two boundary edges cross, run along each other in the same
/// direction, or touch from the covered (left) side.
fn check_crossings(p: &[[f64; 2]], edges: &[Edge]) -> Result<(), MeshError> {
    let mut grid = Grid::new(p, edges);
    // Long edges fill many cells: coarsen until the buckets hold a few
    // entries per edge (the pairs per cell are then what the geometry has).
    while grid.nx * grid.ny > 1 && grid.entries(p, edges) > 8 * edges.len() + 1024 {
        grid = grid.coarser();
    }
    let mut cells: Vec<Vec<u32>> = vec![Vec::new(); grid.nx * grid.ny];
    for (k, e) in edges.iter().enumerate() {
        let ([x0, y0], [x1, y1]) = grid.cell_range(p[e.a as usize], p[e.b as usize]);
        for y in y0..=y1 {
            for x in x0..=x1 {
                cells[y * grid.nx + x].push(k as u32);
            }
        }
    }
    for cell in &cells {
        for (i, &e) in cell.iter().enumerate() {
            for &f in &cell[i + 1..] {
                let (e, f) = (edges[e as usize], edges[f as usize]);
                if edges_overlap(p, e, f) {
                    let (s, t) = (e.t.min(f.t) as usize, e.t.max(f.t) as usize);
                    return Err(MeshError::TrianglesOverlap { triangles: [s, t] });
                }
            }
        }
    }
    Ok(())
}

/// Do the triangles behind boundary edges `e` and `f` overlap near where the
/// edges meet (see [`check_crossings`])?
fn edges_overlap(p: &[[f64; 2]], e: Edge, f: Edge) -> bool {
    let [a, b, c, d] = [e.a, e.b, f.a, f.b].map(|v| p[v as usize]);
    if e.a == f.a || e.a == f.b || e.b == f.a || e.b == f.b {
        // Sharing a vertex: only running along each other is beyond the
        // vertex check (which sees the corners at the shared vertex).
        let (s, q, r) = if e.a == f.a || e.a == f.b {
            (a, b, if e.a == f.a { d } else { c })
        } else {
            (b, a, if e.b == f.a { d } else { c })
        };
        return orient2d(s, q, r) == 0.0 && same_ray(s, q, r) && same_direction(a, b, c, d);
    }
    let (o1, o2, o3, o4) = (orient2d(a, b, c), orient2d(a, b, d), orient2d(c, d, a), orient2d(c, d, b));
    if o1 == 0.0 && o2 == 0.0 {
        return same_direction(a, b, c, d) && collinear_overlap(a, b, c, d);
    }
    let straddles = |x: f64, y: f64| (x <= 0.0 && y >= 0.0) || (x >= 0.0 && y <= 0.0);
    if !straddles(o1, o2) || !straddles(o3, o4) {
        return false;
    }
    if o1 != 0.0 && o2 != 0.0 && o3 != 0.0 && o4 != 0.0 {
        return true; // a proper crossing
    }
    // One edge ends on the other: an overlap when its other end lies on the
    // covered (left) side of the edge it touches. Ends on ends (distinct
    // vertices at one point) are left to the vertex and nesting checks.
    match (o1 == 0.0, o2 == 0.0, o3 == 0.0, o4 == 0.0) {
        (true, false, false, false) => o2 > 0.0,
        (false, true, false, false) => o1 > 0.0,
        (false, false, true, false) => o4 > 0.0,
        (false, false, false, true) => o3 > 0.0,
        _ => false,
    }
}

/// `a -> b` and `c -> d` point the same way (for collinear edges).
fn same_direction(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let sign = |x: f64, y: f64| x.partial_cmp(&y);
    sign(b[0], a[0]) == sign(d[0], c[0]) && sign(b[1], a[1]) == sign(d[1], c[1])
}

/// Collinear segments sharing more than a point.
fn collinear_overlap(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let axis = if a[0] != b[0] { 0 } else { 1 };
    let (lo1, hi1) = (a[axis].min(b[axis]), a[axis].max(b[axis]));
    let (lo2, hi2) = (c[axis].min(d[axis]), c[axis].max(d[axis]));
    lo1.max(lo2) < hi1.min(hi2)
}

/// Check 2b: just inside each boundary curve the winding number of all the
/// boundary is 1 (more: another part of the mesh lies over it).
fn check_nesting(p: &[[f64; 2]], tris: &[[u32; 3]], nbr: &[[u32; 3]], edges: &[Edge]) -> Result<(), MeshError> {
    let curves = curves(tris, nbr, edges);
    if curves.len() < 2 {
        return Ok(());
    }
    let strips = Strips::new(p, edges);
    let mut curve_of = vec![u32::MAX; edges.len()];
    for (c, curve) in curves.iter().enumerate() {
        for &k in curve {
            curve_of[k as usize] = c as u32;
        }
    }
    for (c, curve) in curves.iter().enumerate() {
        let Some(turns_left) = orientation(p, edges, curve) else { continue };
        // The winding of the other curves, at a vertex of this one that lies
        // on none of them (all the other curves' edges miss it, or it is skipped).
        let sample = curve
            .iter()
            .map(|&k| edges[k as usize].a)
            .find_map(|v| strips.winding(p, edges, p[v as usize], |k| curve_of[k] != c as u32).map(|w| (v, w)));
        let Some((v, w)) = sample else { continue };
        if w + i64::from(turns_left) > 1 {
            let own = edges[curve[0] as usize].t as usize;
            let other = covering(p, tris, v).unwrap_or(own);
            return Err(MeshError::TrianglesOverlap { triangles: [own.min(other), own.max(other)] });
        }
    }
    Ok(())
}

/// The boundary edges as closed curves (lists of edge numbers). Each edge
/// is followed by the boundary edge that leaves its end in the same fan of
/// triangles (found by turning around the end, clockwise, inside the mesh):
/// where several fans meet at a vertex (parts touching at a corner), a
/// curve keeps to its own fan, so it bounds one side of the mesh and its
/// turning says which (choosing any edge out of the vertex could join a
/// hole's curve to the outer one and turn the wrong way).
fn curves(tris: &[[u32; 3]], nbr: &[[u32; 3]], edges: &[Edge]) -> Vec<Vec<u32>> {
    debug_assert!(edges.windows(2).all(|w| w[0].t <= w[1].t), "edges in triangle order");
    let mut used = vec![false; edges.len()];
    let mut out = Vec::new();
    for start in 0..edges.len() {
        if used[start] {
            continue;
        }
        let mut curve = Vec::new();
        let mut k = start as u32;
        while k != u32::MAX && !used[k as usize] {
            used[k as usize] = true;
            curve.push(k);
            k = next_in_fan(tris, nbr, edges, edges[k as usize]);
        }
        out.push(curve);
    }
    out
}

/// The boundary edge that leaves `e.b` in the fan of `e`'s triangle: turn
/// clockwise around `e.b` across the edges at it until one is on the
/// boundary. `u32::MAX` if the turn does not end (not a valid fan).
fn next_in_fan(tris: &[[u32; 3]], nbr: &[[u32; 3]], edges: &[Edge], e: Edge) -> u32 {
    let (v, mut t) = (e.b, e.t);
    for _ in 0..tris.len() {
        let c = tris[t as usize];
        let Some(k) = c.iter().position(|&x| x == v) else { return u32::MAX };
        // The corner at v runs from c[k + 1] to c[k + 2]; its clockwise
        // side, the edge (v, c[k + 1]), is opposite corner k + 2.
        match nbr[t as usize][(k + 2) % 3] {
            NONE => return edge_number(edges, t, v),
            n => t = n,
        }
    }
    u32::MAX
}

/// The number of the boundary edge of triangle `t` that starts at `a`
/// (`edges` is in triangle order, as `check` lists them).
fn edge_number(edges: &[Edge], t: u32, a: u32) -> u32 {
    let first = edges.partition_point(|e| e.t < t);
    edges[first..].iter().take_while(|e| e.t == t).position(|e| e.a == a).map_or(u32::MAX, |k| (first + k) as u32)
}

/// Whether `curve` turns counter-clockwise, from the corner at its lowest
/// vertex (exact); `None` when the curve passes that vertex twice.
fn orientation(p: &[[f64; 2]], edges: &[Edge], curve: &[u32]) -> Option<bool> {
    let key = |k: &usize| {
        let q = p[edges[curve[*k] as usize].b as usize];
        (q[1], q[0])
    };
    let low = (0..curve.len()).min_by(|i, j| key(i).partial_cmp(&key(j)).unwrap_or(std::cmp::Ordering::Equal))?;
    let v = edges[curve[low] as usize].b;
    if curve.iter().filter(|&&k| edges[k as usize].b == v).count() > 1 {
        return None;
    }
    let into = edges[curve[low] as usize];
    let out = edges[curve[(low + 1) % curve.len()] as usize];
    if out.a != v {
        return None;
    }
    Some(orient2d(p[into.a as usize], p[v as usize], p[out.b as usize]) > 0.0)
}

/// A triangle not at vertex `v` whose closure contains it (the other part
/// of the mesh over `v`), for the message. A scan: only on the error path.
fn covering(p: &[[f64; 2]], tris: &[[u32; 3]], v: u32) -> Option<usize> {
    let q = p[v as usize];
    tris.iter().position(|t| {
        !t.contains(&v) && (0..3).all(|i| orient2d(p[t[i] as usize], p[t[(i + 1) % 3] as usize], q) >= 0.0)
    })
}

/// A uniform grid over the box of the boundary vertices, about one cell per
/// boundary edge.
struct Grid {
    lo: [f64; 2],
    scale: [f64; 2],
    nx: usize,
    ny: usize,
}

impl Grid {
    fn new(p: &[[f64; 2]], edges: &[Edge]) -> Grid {
        let (lo, hi) = crate::geometry::bounding_box(edges.iter().map(|e| p[e.a as usize]));
        let (w, h) = ((hi[0] - lo[0]).max(f64::MIN_POSITIVE), (hi[1] - lo[1]).max(f64::MIN_POSITIVE));
        let n = edges.len() as f64;
        let nx = ((n * w / h).sqrt().ceil() as usize).clamp(1, 4096);
        let ny = ((n * h / w).sqrt().ceil() as usize).clamp(1, 4096);
        Grid { lo, scale: [nx as f64 / w, ny as f64 / h], nx, ny }
    }

    fn entries(&self, p: &[[f64; 2]], edges: &[Edge]) -> usize {
        edges
            .iter()
            .map(|e| {
                let ([x0, y0], [x1, y1]) = self.cell_range(p[e.a as usize], p[e.b as usize]);
                (x1 - x0 + 1) * (y1 - y0 + 1)
            })
            .sum()
    }

    fn coarser(&self) -> Grid {
        let (nx, ny) = (self.nx.div_ceil(2), self.ny.div_ceil(2));
        let scale = [self.scale[0] * nx as f64 / self.nx as f64, self.scale[1] * ny as f64 / self.ny as f64];
        Grid { lo: self.lo, scale, nx, ny }
    }

    /// The cells of the box of segment `a`-`b` (a cell index is only a
    /// bucket: rounding cannot lose a pair, as both edges' boxes are bucketed
    /// by the same formula and overlapping boxes share a cell).
    fn cell_range(&self, a: [f64; 2], b: [f64; 2]) -> ([usize; 2], [usize; 2]) {
        let cell = |x: f64, axis: usize, n: usize| (((x - self.lo[axis]) * self.scale[axis]) as usize).min(n - 1);
        let x = (cell(a[0].min(b[0]), 0, self.nx), cell(a[0].max(b[0]), 0, self.nx));
        let y = (cell(a[1].min(b[1]), 1, self.ny), cell(a[1].max(b[1]), 1, self.ny));
        ([x.0, y.0], [x.1, y.1])
    }
}

/// Boundary edges in horizontal strips by their y range, for crossing counts.
struct Strips {
    lo: f64,
    scale: f64,
    strips: Vec<Vec<u32>>,
}

impl Strips {
    fn new(p: &[[f64; 2]], edges: &[Edge]) -> Strips {
        let (lo, hi) = crate::geometry::bounding_box(edges.iter().map(|e| p[e.a as usize]));
        let n = ((edges.len() as f64).sqrt().ceil() as usize).clamp(1, 4096);
        let scale = n as f64 / (hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let mut strips = vec![Vec::new(); n];
        let strip = |y: f64| (((y - lo[1]) * scale) as usize).min(n - 1);
        for (k, e) in edges.iter().enumerate() {
            let (y0, y1) = (p[e.a as usize][1], p[e.b as usize][1]);
            for s in &mut strips[strip(y0.min(y1))..=strip(y0.max(y1))] {
                s.push(k as u32);
            }
        }
        Strips { lo: lo[1], scale, strips }
    }

    /// The winding number around `q` of the edges `counted` selects, by the
    /// crossings of the ray from `q` towards +x (half-open in y, exact).
    /// `None` when `q` lies on one of them.
    fn winding(&self, p: &[[f64; 2]], edges: &[Edge], q: [f64; 2], counted: impl Fn(usize) -> bool) -> Option<i64> {
        let s = (((q[1] - self.lo) * self.scale) as usize).min(self.strips.len() - 1);
        let mut w = 0;
        for &k in &self.strips[s] {
            let k = k as usize;
            if !counted(k) {
                continue;
            }
            let (a, b) = (p[edges[k].a as usize], p[edges[k].b as usize]);
            let o = orient2d(a, b, q);
            let within = a[1].min(b[1]) <= q[1] && q[1] <= a[1].max(b[1]);
            if o == 0.0 && within && a[0].min(b[0]) <= q[0] && q[0] <= a[0].max(b[0]) {
                return None;
            }
            if a[1] <= q[1] && b[1] > q[1] && o > 0.0 {
                w += 1;
            } else if b[1] <= q[1] && a[1] > q[1] && o < 0.0 {
                w -= 1;
            }
        }
        Some(w)
    }
}

#[cfg(test)]
mod tests {
    use crate::error::MeshError;
    use crate::mesh::Mesh;

    fn build(v: &[[f64; 2]], t: &[[u32; 3]]) -> Result<Mesh, MeshError> {
        Mesh::from_triangles(v.to_vec(), t)
    }

    fn overlap(r: Result<Mesh, MeshError>) -> [usize; 2] {
        match r {
            Err(MeshError::TrianglesOverlap { triangles }) => triangles,
            Err(e) => panic!("another error: {e}"),
            Ok(_) => panic!("an overlapping mesh was accepted"),
        }
    }

    fn square(x: f64, y: f64, s: f64, first: u32) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        let v = vec![[x, y], [x + s, y], [x + s, y + s], [x, y + s]];
        let f = first;
        (v, vec![[f, f + 1, f + 2], [f, f + 2, f + 3]])
    }

    fn join(a: (Vec<[f64; 2]>, Vec<[u32; 3]>), b: (Vec<[f64; 2]>, Vec<[u32; 3]>)) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        let (mut v, mut t) = a;
        v.extend(b.0);
        t.extend(b.1);
        (v, t)
    }

    #[test]
    fn a_fan_around_a_vertex_twice() {
        let mut v = vec![[0.0, 0.0]];
        for k in 0..12 {
            let (r, a) = (if k < 6 { 1.0 } else { 2.0 }, f64::from(k) * std::f64::consts::PI / 3.0);
            v.push([r * a.cos(), r * a.sin()]);
        }
        let t: Vec<[u32; 3]> = (0..12).map(|k| [0, 1 + k, 1 + (k + 1) % 12]).collect();
        let [a, b] = overlap(build(&v, &t));
        assert!(a < b && b < 12);
        // Once around is fine.
        let once: Vec<[u32; 3]> = (0..6).map(|k| [0, 1 + k, 1 + (k + 1) % 6]).collect();
        build(&v, &once).unwrap();
    }

    #[test]
    fn a_part_inside_another_sharing_no_vertex() {
        let (v, t) = join(square(0.0, 0.0, 4.0, 0), square(1.0, 1.0, 1.0, 4));
        let [a, b] = overlap(build(&v, &t));
        assert!(a < 2 && (2..4).contains(&b), "{a} {b}");
        // Beside it instead: fine.
        let (v, t) = join(square(0.0, 0.0, 4.0, 0), square(5.0, 1.0, 1.0, 4));
        build(&v, &t).unwrap();
    }

    #[test]
    fn crossing_and_touching_from_the_covered_side() {
        // Star of David.
        let v = [[0.0, 0.0], [2.0, 0.0], [1.0, 1.8], [0.0, 1.2], [1.0, -0.6], [2.0, 1.2]];
        assert_eq!(overlap(build(&v, &[[0, 1, 2], [3, 4, 5]])), [0, 1]);
        // A triangle whose corner lies on the other's edge, pointing in.
        let v = [[0.0, 0.0], [4.0, 0.0], [2.0, 3.0], [2.0, 0.0], [3.0, -1.0], [3.0, 1.0]];
        overlap(build(&v, &[[0, 1, 2], [3, 4, 5]]));
        // ... pointing out: touching only (a hanging node), accepted.
        let v = [[0.0, 0.0], [4.0, 0.0], [2.0, 3.0], [2.0, 0.0], [1.0, -1.0], [3.0, -1.0]];
        build(&v, &[[0, 1, 2], [3, 4, 5]]).unwrap();
    }

    #[test]
    fn touching_patches_are_not_overlaps() {
        // Side by side with their own vertices along the common line, offset.
        let (v, t) = join(square(0.0, 0.0, 1.0, 0), square(1.0, 0.5, 1.0, 4));
        build(&v, &t).unwrap();
        // Sharing one corner (a pinch vertex): fine; folded onto each other: not.
        let v = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];
        build(&v, &[[0, 1, 2], [0, 3, 4]]).unwrap();
        let v = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.5], [0.5, 1.0]];
        overlap(build(&v, &[[0, 1, 2], [0, 3, 4]]));
        // A square with a square hole (the hole's curve turns clockwise).
        let v = [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0], [1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]];
        let ring = [[0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]];
        build(&v, &ring).unwrap();
        // ... with a patch in the hole: fine; with the patch doubled over the ring: not.
        let mut v2 = v.to_vec();
        v2.extend([[1.2, 1.2], [1.8, 1.2], [1.5, 1.8]]);
        let mut t2 = ring.to_vec();
        t2.push([8, 9, 10]);
        build(&v2, &t2).unwrap();
        v2.extend([[0.2, 0.2], [0.8, 0.2], [0.5, 0.8]]);
        t2.push([11, 12, 13]);
        overlap(build(&v2, &t2));
    }
}
