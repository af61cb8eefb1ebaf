//! The compact mesh: triangle arrays with neighbour indices.
//!
//! ```text
//!            v2
//!            /\
//!     n1    /  \    n0        corners v0, v1, v2 counter-clockwise;
//!  (edge 1)/    \(edge 0)     neighbour i and edge marker i belong to the
//!         /      \            edge opposite corner i;
//!        v0------v1           NONE where the edge is on the boundary.
//!          n2 (edge 2)
//! ```
//!
//! Vertices are append-only. During a refinement a bisected triangle keeps its
//! index for one child and appends the other, so the triangles of the previous
//! mesh keep their indices and parents are cheap to record.

use crate::error::MeshError;
use crate::geometry::EDGE_CORNERS;
use crate::predicates::orient2d;

/// "No neighbour" (a boundary edge) and "no index" in general.
pub const NONE: u32 = u32::MAX;
/// Largest number of vertices or triangles: indices must fit a C `int32_t`.
pub const MAX_ENTITIES: usize = i32::MAX as usize;
/// Largest supported coordinate magnitude; beyond it squared lengths and the
/// predicates' intermediate products could overflow.
pub const MAX_COORDINATE: f64 = 1e150;
/// Smallest span (largest of the x and y ranges) of an input's points.
pub const MIN_EXTENT: f64 = 1e-140;

/// Per-triangle flag: the triangle is marked for refinement.
pub(crate) const FLAG_MARKED: u8 = 1;
/// Per-triangle cache of the longest edge: bits 2-3 hold its local index + 1
/// (0 = not computed yet). Refinement asks for it several times per triangle.
pub(crate) const LONGEST_SHIFT: u8 = 2;
pub(crate) const LONGEST_MASK: u8 = 3 << LONGEST_SHIFT;

/// One triangle's record. Everything refinement reads or writes about a
/// triangle sits in one 44-byte record, so a visit costs one cache line or
/// two, not five (separate arrays made large-mesh refinement memory-bound).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Tri {
    /// Corners, counter-clockwise.
    pub(crate) v: [u32; 3],
    /// Neighbour across the edge opposite corner i, or NONE.
    pub(crate) n: [u32; 3],
    /// Marker of the edge opposite corner i.
    pub(crate) mk: [i32; 3],
    /// Region id.
    pub(crate) region: i32,
    /// FLAG_* bits and the cached longest edge.
    pub(crate) flags: u8,
    /// Bit i set: the edge opposite corner i is constrained (part of an
    /// input segment or boundary that Delaunay flips must keep). Fits in the
    /// record's padding.
    pub(crate) constrained: u8,
}

impl Tri {
    fn new(v: [u32; 3], n: [u32; 3]) -> Tri {
        Tri { v, n, mk: [0; 3], region: 0, flags: 0, constrained: 0 }
    }

    /// The same triangle with corner `k` first (still counter-clockwise);
    /// edges, markers and constrained bits follow their corners, the cached
    /// longest edge is dropped.
    pub(crate) fn rotated(&self, k: usize) -> Tri {
        let at = |j: usize| (j + k) % 3;
        Tri {
            v: [0, 1, 2].map(|j| self.v[at(j)]),
            n: [0, 1, 2].map(|j| self.n[at(j)]),
            mk: [0, 1, 2].map(|j| self.mk[at(j)]),
            region: self.region,
            flags: self.flags & !LONGEST_MASK,
            constrained: (0..3).fold(0, |bits, j| bits | ((self.constrained >> at(j)) & 1) << j),
        }
    }
}

/// A conforming triangle mesh. See the module documentation for conventions.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub(crate) vertices: Vec<[f64; 2]>,
    pub(crate) tris: Vec<Tri>,
    /// Pending marks, each triangle once (its MARKED flag says it is listed).
    pub(crate) marks: Vec<u32>,
    /// Triangle and vertex counts before the last refine call.
    pub(crate) triangle_base: u32,
    pub(crate) vertex_base: u32,
    /// Parent (a triangle index of the previous mesh) of triangle `triangle_base + i`.
    pub(crate) new_triangle_parents: Vec<u32>,
    /// Edge endpoints on which vertex `vertex_base + i` was born.
    pub(crate) new_vertex_parents: Vec<[u32; 2]>,
    /// Area bound per region id (from a PSLG's region list), sorted by id;
    /// quality refinement splits triangles of that region above it.
    pub(crate) region_area: Vec<(i32, f64)>,
}

/// A violated invariant found by [`Mesh::verify`].
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyError(pub String);

impl std::fmt::Display for VerifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for VerifyError {}

impl Mesh {
    /// Builds a mesh from vertices and triangles (0-based indices).
    ///
    /// Clockwise triangles are accepted and stored counter-clockwise (corners
    /// 1 and 2 swapped). Unused vertices are allowed. Expected O(n) time.
    pub fn from_triangles(vertices: Vec<[f64; 2]>, triangles: &[[u32; 3]]) -> Result<Mesh, MeshError> {
        Self::build(vertices, triangles.len(), 0, |t, k| i64::from(triangles[t][k]))
    }

    /// Builds a mesh from flat arrays as the C ABI passes them: `xy` holds
    /// `x0, y0, x1, y1, ...`, `triangles` three indices per triangle counted
    /// from `index_base` (0 or 1).
    pub fn from_flat(xy: &[f64], triangles: &[i32], index_base: i32) -> Result<Mesh, MeshError> {
        check_base(index_base)?;
        if xy.len() % 2 != 0 {
            return Err(MeshError::WrongLength { what: "vertex coordinates", expected: xy.len() + 1, got: xy.len() });
        }
        if triangles.len() % 3 != 0 {
            return Err(MeshError::WrongLength {
                what: "triangle indices",
                expected: triangles.len() - triangles.len() % 3 + 3,
                got: triangles.len(),
            });
        }
        let vertices = xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        Self::build(vertices, triangles.len() / 3, i64::from(index_base), |t, k| i64::from(triangles[3 * t + k]))
    }

    /// `raw(t, k)` is corner `k` of triangle `t` as the caller numbers it
    /// (from `base`); errors report it that way.
    fn build(
        vertices: Vec<[f64; 2]>,
        num_triangles: usize,
        base: i64,
        raw: impl Fn(usize, usize) -> i64,
    ) -> Result<Mesh, MeshError> {
        check_vertices(&vertices)?;
        if num_triangles > MAX_ENTITIES {
            return Err(MeshError::TooLarge { what: "number of triangles", count: num_triangles });
        }
        let mut triangles = Vec::with_capacity(num_triangles);
        for t in 0..num_triangles {
            triangles.push(checked_triangle(&vertices, t, base, [raw(t, 0), raw(t, 1), raw(t, 2)])?);
        }
        let neighbors = link_neighbors(&triangles)?;
        Ok(Mesh {
            vertex_base: vertices.len() as u32,
            triangle_base: triangles.len() as u32,
            vertices,
            tris: triangles.iter().zip(neighbors).map(|(&v, n)| Tri::new(v, n)).collect(),
            marks: Vec::new(),
            new_triangle_parents: Vec::new(),
            new_vertex_parents: Vec::new(),
            region_area: Vec::new(),
        })
    }

    /// A mesh from triangles that are counter-clockwise, non-degenerate and
    /// conforming with their neighbours already known (a triangulation's
    /// own adjacency, as spade gives it): no edge hashing, no checks beyond
    /// the index limit. [`Mesh::verify`] checks the result in the tests.
    pub(crate) fn from_linked(
        vertices: Vec<[f64; 2]>,
        triangles: Vec<[u32; 3]>,
        neighbors: Vec<[u32; 3]>,
    ) -> Result<Mesh, MeshError> {
        if triangles.len() > MAX_ENTITIES {
            return Err(MeshError::TooLarge { what: "number of triangles", count: triangles.len() });
        }
        Ok(Mesh {
            vertex_base: vertices.len() as u32,
            triangle_base: triangles.len() as u32,
            vertices,
            tris: triangles.into_iter().zip(neighbors).map(|(v, n)| Tri::new(v, n)).collect(),
            marks: Vec::new(),
            new_triangle_parents: Vec::new(),
            new_vertex_parents: Vec::new(),
            region_area: Vec::new(),
        })
    }

    pub fn num_vertices(&self) -> usize {
        self.vertices.len()
    }

    pub fn num_triangles(&self) -> usize {
        self.tris.len()
    }

    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// Corners of triangle `t`, counter-clockwise.
    #[inline]
    pub fn triangle(&self, t: u32) -> [u32; 3] {
        self.tris[t as usize].v
    }

    /// Neighbour `i` of triangle `t` lies across the edge opposite corner
    /// `i`; [`NONE`] on the boundary.
    #[inline]
    pub fn neighbors(&self, t: u32) -> [u32; 3] {
        self.tris[t as usize].n
    }

    /// Edge marker `i` of triangle `t` belongs to the edge opposite corner `i` (0 = none).
    #[inline]
    pub fn edge_markers(&self, t: u32) -> [i32; 3] {
        self.tris[t as usize].mk
    }

    /// Whether edge `i` of triangle `t` (opposite corner `i`) is constrained.
    #[inline]
    pub fn is_constrained(&self, t: u32, i: usize) -> bool {
        self.tris[t as usize].constrained & (1 << i) != 0
    }

    /// Marks edge `i` of triangle `t` constrained (or not), on both sides.
    pub(crate) fn set_constrained(&mut self, t: u32, i: usize, on: bool) {
        let n = self.tris[t as usize].n[i];
        let j = if n == NONE { None } else { Some(self.shared_edge(n, t)) };
        let set = |r: &mut Tri, k: usize| {
            r.constrained = if on { r.constrained | (1 << k) } else { r.constrained & !(1 << k) }
        };
        set(&mut self.tris[t as usize], i);
        if let Some(j) = j {
            set(&mut self.tris[n as usize], j);
        }
    }

    /// Region id of triangle `t` (0 = none).
    #[inline]
    pub fn triangle_marker(&self, t: u32) -> i32 {
        self.tris[t as usize].region
    }

    /// The area bound of region `id` for quality refinement, if any.
    pub fn region_max_area(&self, id: i32) -> Option<f64> {
        self.region_area.binary_search_by_key(&id, |r| r.0).ok().map(|k| self.region_area[k].1)
    }

    /// Sets (or, with `max_area <= 0`, removes) the area bound of region `id`
    /// used by quality refinement.
    pub fn set_region_max_area(&mut self, id: i32, max_area: f64) {
        match self.region_area.binary_search_by_key(&id, |r| r.0) {
            Ok(k) if max_area > 0.0 => self.region_area[k].1 = max_area,
            Ok(k) => {
                self.region_area.remove(k);
            }
            Err(k) if max_area > 0.0 => self.region_area.insert(k, (id, max_area)),
            Err(_) => {}
        }
    }

    /// All triangles in index order (corners counter-clockwise).
    pub fn triangles(&self) -> impl ExactSizeIterator<Item = [u32; 3]> + '_ {
        self.tris.iter().map(|r| r.v)
    }

    /// The corners of triangle `t`.
    #[inline]
    pub fn points(&self, t: u32) -> [[f64; 2]; 3] {
        let [a, b, c] = self.tris[t as usize].v;
        [self.vertices[a as usize], self.vertices[b as usize], self.vertices[c as usize]]
    }

    /// Sets the edge markers, three per triangle in local edge order. The two
    /// sides of an interior edge must agree, or one of them may be 0 (then the
    /// other side's marker is used for both).
    pub fn set_edge_markers(&mut self, markers: &[[i32; 3]]) -> Result<(), MeshError> {
        expect_len("edge markers", self.tris.len(), markers.len())?;
        let mut merged = markers.to_vec();
        for t in 0..self.tris.len() {
            for i in 0..3 {
                let n = self.tris[t].n[i];
                if n == NONE {
                    continue;
                }
                let j = self.shared_edge(n, t as u32);
                let (mine, theirs) = (markers[t][i], markers[n as usize][j]);
                if mine != 0 && theirs != 0 && mine != theirs {
                    return Err(MeshError::InconsistentEdgeMarker {
                        triangle: t,
                        edge: i,
                        marker: mine,
                        other_triangle: n as usize,
                        other_marker: theirs,
                    });
                }
                merged[t][i] = if mine != 0 { mine } else { theirs };
            }
        }
        for (r, m) in self.tris.iter_mut().zip(merged) {
            r.mk = m;
        }
        Ok(())
    }

    /// Sets the region id of each triangle.
    pub fn set_triangle_markers(&mut self, markers: &[i32]) -> Result<(), MeshError> {
        expect_len("triangle markers", self.tris.len(), markers.len())?;
        for (r, &m) in self.tris.iter_mut().zip(markers) {
            r.region = m;
        }
        Ok(())
    }

    /// Local index in `t` of the edge shared with neighbour `n`.
    #[inline]
    pub(crate) fn shared_edge(&self, t: u32, n: u32) -> usize {
        let nb = &self.tris[t as usize].n;
        if nb[0] == n {
            0
        } else if nb[1] == n {
            1
        } else {
            debug_assert_eq!(nb[2], n, "triangle {t} is not adjacent to {n}");
            2
        }
    }

    /// The triangle of the mesh before the last refine call that contains
    /// triangle `t` (`t` itself before any refinement).
    pub fn triangle_parent(&self, t: u32) -> u32 {
        if t < self.triangle_base {
            t
        } else {
            self.new_triangle_parents[(t - self.triangle_base) as usize]
        }
    }

    /// The endpoints of the edge on which vertex `v` was born in the last
    /// refine call; `[v, v]` for a vertex that existed before it. Both
    /// endpoints have smaller indices than `v`, so `u[v] = (u[a] + u[b]) / 2`
    /// in index order interpolates a P1 field exactly.
    pub fn vertex_parents(&self, v: u32) -> [u32; 2] {
        if v < self.vertex_base {
            [v, v]
        } else {
            self.new_vertex_parents[(v - self.vertex_base) as usize]
        }
    }

    /// Number of triangles in the mesh before the last refine call.
    pub fn previous_num_triangles(&self) -> usize {
        self.triangle_base as usize
    }

    /// Number of vertices in the mesh before the last refine call.
    pub fn previous_num_vertices(&self) -> usize {
        self.vertex_base as usize
    }

    /// Checks every invariant: indices in range, counter-clockwise orientation
    /// (exact), neighbour symmetry across the same edge, each edge shared by at
    /// most two triangles, boundary edges really unshared, markers equal on both
    /// sides, bookkeeping arrays sized consistently.
    pub fn verify(&self) -> Result<(), VerifyError> {
        let n = self.tris.len();
        let fail = |s: String| Err(VerifyError(s));
        let flagged = self.tris.iter().filter(|r| r.flags & FLAG_MARKED != 0).count();
        let listed = self.marks.iter().all(|&t| (t as usize) < n && self.tris[t as usize].flags & FLAG_MARKED != 0);
        if flagged != self.marks.len() || !listed {
            return fail(format!("mark list ({} entries) and mark flags ({flagged}) disagree", self.marks.len()));
        }
        if self.new_triangle_parents.len() + self.triangle_base as usize != n {
            return fail("triangle parent records do not match the triangle count".into());
        }
        if self.new_vertex_parents.len() + self.vertex_base as usize != self.vertices.len() {
            return fail("vertex parent records do not match the vertex count".into());
        }
        for (t, tri) in self.triangles().enumerate() {
            if tri.iter().any(|&v| v as usize >= self.vertices.len()) {
                return fail(format!("triangle {t}: vertex index out of range {tri:?}"));
            }
            if orient2d(self.vertices[tri[0] as usize], self.vertices[tri[1] as usize], self.vertices[tri[2] as usize])
                <= 0.0
            {
                return fail(format!("triangle {t} {tri:?} is not counter-clockwise"));
            }
            for i in 0..3 {
                self.verify_edge(t, i)?;
            }
            let cached = (self.tris[t].flags & LONGEST_MASK) >> LONGEST_SHIFT;
            let longest = crate::geometry::longest_edge(&self.points(t as u32));
            if cached != 0 && usize::from(cached - 1) != longest {
                return fail(format!("triangle {t}: cached longest edge {} is not edge {longest}", cached - 1));
            }
        }
        // Boundary edges must not be shared by another triangle unnoticed.
        let mut edges = EdgeTable::with_capacity(3 * n);
        for (t, tri) in self.triangles().enumerate() {
            for (i, c) in EDGE_CORNERS.iter().enumerate() {
                let key = undirected(tri[c[0]], tri[c[1]]);
                let count = edges.bump(key, t as u32, i as u8);
                if count > 2 {
                    return fail(format!("edge {key:?} is used by more than two triangles"));
                }
            }
        }
        for (v, p) in self.new_vertex_parents.iter().enumerate() {
            let v = v + self.vertex_base as usize;
            if p[0] as usize >= v || p[1] as usize >= v {
                return fail(format!("vertex {v}: parents {p:?} are not older vertices"));
            }
        }
        Ok(())
    }

    fn verify_edge(&self, t: usize, i: usize) -> Result<(), VerifyError> {
        let tri = self.tris[t].v;
        let (a, b) = (tri[EDGE_CORNERS[i][0]], tri[EDGE_CORNERS[i][1]]);
        let nb = self.tris[t].n[i];
        if nb == NONE {
            return Ok(());
        }
        let Some(other) = self.tris.get(nb as usize).map(|r| r.v) else {
            return Err(VerifyError(format!("triangle {t}, edge {i}: neighbour {nb} out of range")));
        };
        let back = self.tris[nb as usize].n.iter().position(|&x| x == t as u32);
        let Some(j) = back else {
            return Err(VerifyError(format!("triangle {t}, edge {i}: neighbour {nb} does not point back")));
        };
        let (c, d) = (other[EDGE_CORNERS[j][0]], other[EDGE_CORNERS[j][1]]);
        if (c, d) != (b, a) {
            return Err(VerifyError(format!(
                "triangle {t}, edge {i} ({a}, {b}) and neighbour {nb}, edge {j} ({c}, {d}) are not the same edge in opposite directions"
            )));
        }
        if self.is_constrained(t as u32, i) != self.is_constrained(nb, j) {
            return Err(VerifyError(format!("edge ({a}, {b}): constrained in only one of triangles {t} and {nb}")));
        }
        if self.tris[t].mk[i] != self.tris[nb as usize].mk[j] {
            return Err(VerifyError(format!(
                "edge ({a}, {b}): marker {} in triangle {t} but {} in triangle {nb}",
                self.tris[t].mk[i], self.tris[nb as usize].mk[j]
            )));
        }
        Ok(())
    }

    /// The mesh as a set of triangles given by their corner coordinates,
    /// each rotated to start at its lexicographically smallest corner, sorted.
    /// Two meshes with the same canonical form are the same triangulation,
    /// whatever their vertex and triangle numbering.
    pub fn canonical_form(&self) -> Vec<[[u64; 2]; 3]> {
        let key = |p: [f64; 2]| [p[0].to_bits() ^ (1 << 63), p[1].to_bits() ^ (1 << 63)];
        let mut out: Vec<[[u64; 2]; 3]> = (0..self.tris.len() as u32)
            .map(|t| {
                let p = self.points(t);
                let mut best = 0;
                for i in 1..3 {
                    if (p[i][0], p[i][1]) < (p[best][0], p[best][1]) {
                        best = i;
                    }
                }
                [key(p[best]), key(p[(best + 1) % 3]), key(p[(best + 2) % 3])]
            })
            .collect();
        out.sort_unstable();
        out
    }
}

fn check_base(base: i32) -> Result<(), MeshError> {
    if base == 0 || base == 1 {
        Ok(())
    } else {
        Err(MeshError::BadIndexBase { base: i64::from(base) })
    }
}

fn expect_len(what: &'static str, expected: usize, got: usize) -> Result<(), MeshError> {
    if expected == got {
        Ok(())
    } else {
        Err(MeshError::WrongLength { what, expected, got })
    }
}

/// Rejects non-finite and out-of-range coordinates.
pub(crate) fn check_vertices(vertices: &[[f64; 2]]) -> Result<(), MeshError> {
    if vertices.len() > MAX_ENTITIES {
        return Err(MeshError::TooLarge { what: "number of vertices", count: vertices.len() });
    }
    for (v, p) in vertices.iter().enumerate() {
        for (axis, &value) in p.iter().enumerate() {
            if !value.is_finite() {
                return Err(MeshError::NonFiniteCoordinate { vertex: v, axis, value });
            }
            if value.abs() > MAX_COORDINATE {
                return Err(MeshError::CoordinateOutOfRange { vertex: v, axis, value });
            }
        }
    }
    check_extent(vertices)
}

/// Lengths are measured in floating point (squared lengths pick the longest
/// edge, angles decide quality): below [`MIN_EXTENT`] their squares
/// underflow, so an input that small is refused rather than mis-measured.
fn check_extent(vertices: &[[f64; 2]]) -> Result<(), MeshError> {
    let (lo, hi) = crate::geometry::bounding_box(vertices.iter().copied());
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if extent > 0.0 && extent < MIN_EXTENT {
        return Err(MeshError::ExtentTooSmall { extent });
    }
    Ok(())
}

/// Validates one triangle's indices and returns it counter-clockwise.
fn checked_triangle(vertices: &[[f64; 2]], t: usize, base: i64, raw: [i64; 3]) -> Result<[u32; 3], MeshError> {
    for (corner, &index) in raw.iter().enumerate() {
        if index - base < 0 || (index - base) as u64 >= vertices.len() as u64 {
            return Err(MeshError::VertexIndexOutOfRange { triangle: t, corner, index, num_vertices: vertices.len() });
        }
    }
    let [a, b, c] = raw.map(|i| (i - base) as u32);
    if a == b || a == c {
        return Err(MeshError::RepeatedVertex { triangle: t, vertex: a });
    }
    if b == c {
        return Err(MeshError::RepeatedVertex { triangle: t, vertex: b });
    }
    let o = orient2d(vertices[a as usize], vertices[b as usize], vertices[c as usize]);
    if o == 0.0 {
        return Err(MeshError::ZeroArea { triangle: t });
    }
    Ok(if o > 0.0 { [a, b, c] } else { [a, c, b] })
}

#[inline]
fn undirected(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (u64::from(lo) << 32) | u64::from(hi)
}

/// Builds neighbour links by hashing undirected edges, with the topological
/// checks: at most two triangles per edge, on opposite sides, not duplicates.
fn link_neighbors(triangles: &[[u32; 3]]) -> Result<Vec<[u32; 3]>, MeshError> {
    let mut neighbors = vec![[NONE; 3]; triangles.len()];
    let mut edges = EdgeTable::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for (i, c) in EDGE_CORNERS.iter().enumerate() {
            let (a, b) = (tri[c[0]], tri[c[1]]);
            let Some((s, j)) = edges.insert_or_get(undirected(a, b), t as u32, i as u8) else {
                continue;
            };
            let (s, j) = (s as usize, j as usize);
            if neighbors[s][j] != NONE {
                let third = neighbors[s][j] as usize;
                return Err(MeshError::NonManifoldEdge { edge: [a, b], triangles: sorted3([s, third, t]) });
            }
            let other = triangles[s];
            if other[EDGE_CORNERS[j][0]] == a {
                return Err(same_side_error(triangles, s, t, [a, b]));
            }
            neighbors[s][j] = t as u32;
            neighbors[t][i] = s as u32;
        }
    }
    Ok(neighbors)
}

fn same_side_error(triangles: &[[u32; 3]], s: usize, t: usize, edge: [u32; 2]) -> MeshError {
    let mut x = triangles[s];
    let mut y = triangles[t];
    x.sort_unstable();
    y.sort_unstable();
    if x == y {
        MeshError::DuplicateTriangle { triangles: [s, t] }
    } else {
        MeshError::OverlappingTriangles { edge, triangles: [s, t] }
    }
}

fn sorted3(mut a: [usize; 3]) -> [usize; 3] {
    a.sort_unstable();
    a
}

/// Open-addressing hash table from undirected edge keys to the first
/// (triangle, local edge) seen, with a use count. A tiny purpose-built table
/// beats `std::collections::HashMap`'s SipHash by a wide margin here.
struct EdgeTable {
    slots: Vec<(u64, u32, u8, u8)>,
    mask: usize,
}

const EMPTY: u64 = u64::MAX;

impl EdgeTable {
    fn with_capacity(n: usize) -> EdgeTable {
        let size = (2 * n).next_power_of_two().max(16);
        EdgeTable { slots: vec![(EMPTY, 0, 0, 0); size], mask: size - 1 }
    }

    #[inline]
    fn slot(&mut self, key: u64) -> &mut (u64, u32, u8, u8) {
        let mut h = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as usize & self.mask;
        while self.slots[h].0 != EMPTY && self.slots[h].0 != key {
            h = (h + 1) & self.mask;
        }
        &mut self.slots[h]
    }

    /// Returns the earlier (triangle, edge) of this key, or records this one.
    fn insert_or_get(&mut self, key: u64, t: u32, i: u8) -> Option<(u32, u8)> {
        let s = self.slot(key);
        if s.0 == key {
            Some((s.1, s.2))
        } else {
            *s = (key, t, i, 1);
            None
        }
    }

    /// Counts one more use of `key`; returns the count.
    fn bump(&mut self, key: u64, t: u32, i: u8) -> u8 {
        let s = self.slot(key);
        if s.0 == key {
            s.3 = s.3.saturating_add(1);
        } else {
            *s = (key, t, i, 1);
        }
        s.3
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        (vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], vec![[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn builds_and_links() {
        let (v, t) = square();
        let m = Mesh::from_triangles(v, &t).unwrap();
        m.verify().unwrap();
        assert_eq!(m.neighbors(0), [NONE, 1, NONE]);
        assert_eq!(m.neighbors(1), [NONE, NONE, 0]);
    }

    #[test]
    fn clockwise_is_stored_counter_clockwise() {
        let (v, _) = square();
        let m = Mesh::from_triangles(v, &[[0, 2, 1], [0, 3, 2]]).unwrap();
        m.verify().unwrap();
        assert_eq!(m.triangle(0), [0, 1, 2]);
    }

    #[test]
    fn each_fault_is_named() {
        let (v, _) = square();
        let err = |t: &[[u32; 3]]| Mesh::from_triangles(v.clone(), t).unwrap_err();
        assert!(matches!(err(&[[0, 1, 9]]), MeshError::VertexIndexOutOfRange { triangle: 0, corner: 2, index: 9, .. }));
        assert!(matches!(err(&[[0, 1, 1]]), MeshError::RepeatedVertex { triangle: 0, vertex: 1 }));
        assert!(matches!(err(&[[0, 1, 2], [0, 2, 1]]), MeshError::DuplicateTriangle { triangles: [0, 1] }));
        assert!(matches!(err(&[[0, 1, 2], [0, 1, 3]]), MeshError::OverlappingTriangles { .. }));
        let mut v5 = v.clone();
        v5.push([2.0, 2.0]);
        assert!(matches!(Mesh::from_triangles(v5.clone(), &[[0, 2, 4]]), Err(MeshError::ZeroArea { triangle: 0 })));
        v5.push([0.5, -1.0]);
        let e = Mesh::from_triangles(v5, &[[0, 1, 2], [1, 0, 5], [0, 1, 3]]).unwrap_err();
        assert!(matches!(e, MeshError::NonManifoldEdge { .. }), "{e}");
        let mut bad = v.clone();
        bad[3][1] = f64::NAN;
        assert!(matches!(
            Mesh::from_triangles(bad, &[[0, 1, 2]]),
            Err(MeshError::NonFiniteCoordinate { vertex: 3, axis: 1, .. })
        ));
        let mut far = v.clone();
        far[2][0] = 1e300;
        assert!(matches!(
            Mesh::from_triangles(far, &[[0, 1, 2]]),
            Err(MeshError::CoordinateOutOfRange { vertex: 2, axis: 0, .. })
        ));
    }

    #[test]
    fn flat_input_with_base_one() {
        let xy = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let m = Mesh::from_flat(&xy, &[1, 2, 3, 1, 3, 4], 1).unwrap();
        assert_eq!(m.triangle(1), [0, 2, 3]);
        let e = Mesh::from_flat(&xy, &[0, 2, 3], 1).unwrap_err();
        assert!(matches!(e, MeshError::VertexIndexOutOfRange { index: 0, .. }), "{e}");
        assert!(Mesh::from_flat(&xy, &[1, 2, 3], 2).is_err());
    }

    #[test]
    fn edge_markers_merge_and_conflict() {
        let (v, t) = square();
        let mut m = Mesh::from_triangles(v, &t).unwrap();
        m.set_edge_markers(&[[1, 7, 2], [3, 4, 0]]).unwrap();
        assert_eq!(m.edge_markers(1)[2], 7);
        m.verify().unwrap();
        let e = m.set_edge_markers(&[[1, 7, 2], [3, 4, 5]]).unwrap_err();
        assert!(matches!(e, MeshError::InconsistentEdgeMarker { .. }), "{e}");
        assert_eq!(m.edge_markers(1)[2], 7, "a failed call leaves the mesh unchanged");
    }
}

#[cfg(test)]
mod layout {
    #[test]
    fn triangle_record_stays_small() {
        // 12 + 12 + 12 + 4 + 1 + 1 bytes, padded to 44: the memory budget
        // (64 bytes per triangle, parents included) depends on it.
        assert_eq!(std::mem::size_of::<super::Tri>(), 44);
    }
}
