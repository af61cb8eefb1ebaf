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

mod block_copy;
mod build;
mod flags;
mod history;
mod markers;
mod overlap;
mod parents;
mod submesh;
mod topology;
mod verify;

use crate::error::MeshError;
use crate::geometry::EDGE_CORNERS;
use crate::threads::Threading;

pub(crate) use block_copy::{Block, BlockOutput, Members, Plan};
pub(crate) use build::check_vertices;
pub(crate) use flags::{FLAG_COARSEN, FLAG_MARKED, LONGEST_MASK, LONGEST_SHIFT};
pub(crate) use history::BirthStar;
pub use history::CoarsenMaps;
use history::Coarsening;
use parents::Parents;
pub(crate) use submesh::UnionError;
pub(crate) use topology::{lepp_step, lepp_step_within, split_terminal, LeppStep, TriangleStore};
pub use verify::VerifyError;

/// The limits live in [`crate::limits`]; the mesh's users find them here too.
pub use crate::limits::{MAX_COORDINATE, MAX_ENTITIES, MAX_THREADS, MIN_EXTENT, NONE};

/// One triangle's record. Everything refinement reads or writes about a
/// triangle sits in one 44-byte record, so a visit costs one cache line or
/// two, not five (separate arrays made large-mesh refinement memory-bound).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Tri {
    /// Corners, counter-clockwise.
    pub(in crate::mesh) v: [u32; 3],
    /// Neighbour across the edge opposite corner i, or NONE.
    pub(in crate::mesh) n: [u32; 3],
    /// Marker of the edge opposite corner i.
    pub(in crate::mesh) mk: [i32; 3],
    /// Region id.
    pub(in crate::mesh) region: i32,
    /// FLAG_* bits, the cached longest edge and rotation bits (`flags.rs`).
    pub(in crate::mesh) flags: u8,
    /// Bit i set: the edge opposite corner i is constrained (part of an
    /// input segment or boundary that Delaunay flips must keep). Fits in the
    /// record's padding.
    pub(in crate::mesh) constrained: u8,
}

impl Tri {
    fn new(v: [u32; 3], n: [u32; 3]) -> Tri {
        Tri { v, n, mk: [0; 3], region: 0, flags: 0, constrained: 0 }
    }

    /// The same triangle with corner `k` first (still counter-clockwise);
    /// edges, markers and constrained bits follow their corners, the cached
    /// longest edge is dropped.
    #[inline]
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
///
/// ```
/// use lepp::Mesh;
///
/// // Two triangles of the unit square, refined along their Lepp.
/// let points = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let mut mesh = Mesh::from_triangles(points, &[[0, 1, 2], [0, 2, 3]])?;
/// mesh.mark(&[0])?;
/// let stats = mesh.refine();
/// assert_eq!(stats.new_vertices, 1); // the diagonal's midpoint
/// assert_eq!(mesh.num_triangles(), 4);
/// // The new vertex was born on the edge (0, 2): a P1 field interpolates there.
/// assert_eq!(mesh.vertex_parents(4), [0, 2]);
/// mesh.verify()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Mesh {
    pub(in crate::mesh) vertices: Vec<[f64; 2]>,
    pub(in crate::mesh) tris: Vec<Tri>,
    /// Pending refinement marks, each triangle once (its MARKED flag says
    /// it is listed).
    pub(in crate::mesh) marks: Vec<u32>,
    /// The parent records of the last refine call (`parents.rs`).
    pub(in crate::mesh) parents: Parents,
    /// Area bound per region id (from a PSLG's region list), sorted by id;
    /// quality refinement splits triangles of that region above it.
    pub(in crate::mesh) region_area: Vec<(i32, f64)>,
    /// The history coarsening undoes, its pending marks and the last coarsen
    /// call's maps (`history.rs`).
    pub(in crate::mesh) coarsening: Coarsening,
    /// How refine calls may use threads (`crate::threads`).
    pub(crate) threading: Threading,
}

impl Mesh {
    #[inline]
    pub fn num_vertices(&self) -> usize {
        self.vertices.len()
    }

    #[inline]
    pub fn num_triangles(&self) -> usize {
        self.tris.len()
    }

    #[inline]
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

    /// Region id of triangle `t` (0 = none).
    #[inline]
    pub fn triangle_marker(&self, t: u32) -> i32 {
        self.tris[t as usize].region
    }

    /// Lets Lepp-Bisection ([`Mesh::refine`], [`Mesh::refine_within`]) use
    /// up to `n` threads, 1 (the default, the caller's thread only) to
    /// [`MAX_THREADS`]; any other `n` is [`MeshError::ThreadCount`] and the
    /// setting stays. The output arrays are the same for every `n`: large
    /// calls are split into blocks of the plane fixed by the mesh and the
    /// marks, never by the thread count. The threads live for one call; a
    /// copy ([`Clone`]) keeps the setting.
    pub fn set_num_threads(&mut self, n: i64) -> Result<(), MeshError> {
        if !(1..=MAX_THREADS as i64).contains(&n) {
            return Err(MeshError::ThreadCount { value: n });
        }
        self.threading.threads = n as usize;
        Ok(())
    }

    /// The thread count set by [`Mesh::set_num_threads`] (1 by default).
    #[inline]
    pub fn num_threads(&self) -> usize {
        self.threading.threads
    }

    /// Lets refine calls of this mesh run in blocks from `n` marks on
    /// instead of the library's constant: for tests, which check the blocks
    /// on small meshes too (a call's arrays depend on it).
    #[cfg(any(test, feature = "fixtures"))]
    pub fn set_block_min_marks(&mut self, n: usize) {
        self.threading.block_min_marks = n.max(1);
    }

    /// Lets the blocks of a refine call run on threads from `density`
    /// marks per triangle on instead of the library's constant (0: always
    /// when there are threads): for tests.
    #[cfg(any(test, feature = "fixtures"))]
    pub fn set_threads_min_density(&mut self, density: f64) {
        self.threading.threads_min_density = density;
    }

    /// The area bound of region `id` for quality refinement, if any.
    #[inline]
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
    #[inline]
    pub fn triangles(&self) -> impl ExactSizeIterator<Item = [u32; 3]> + '_ {
        self.tris.iter().map(|r| r.v)
    }

    /// The corners of triangle `t`.
    #[inline]
    pub fn points(&self, t: u32) -> [[f64; 2]; 3] {
        let [a, b, c] = self.tris[t as usize].v;
        [self.vertices[a as usize], self.vertices[b as usize], self.vertices[c as usize]]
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

    /// Vertex `v`'s coordinates.
    #[inline]
    pub(crate) fn vertex(&self, v: u32) -> [f64; 2] {
        self.vertices[v as usize]
    }

    /// Neighbour of `t` across its edge `i` (opposite corner `i`), or NONE.
    #[inline]
    pub(crate) fn neighbor(&self, t: u32, i: usize) -> u32 {
        self.tris[t as usize].n[i]
    }

    /// Corners `(c, a, b)` of triangle `t` named from its edge `e = ab`.
    #[inline]
    pub(crate) fn corners(&self, t: u32, e: usize) -> (u32, u32, u32) {
        let v = self.tris[t as usize].v;
        (v[e], v[EDGE_CORNERS[e][0]], v[EDGE_CORNERS[e][1]])
    }

    /// The area bounds by region id (sorted by id).
    #[inline]
    pub(crate) fn region_areas(&self) -> &[(i32, f64)] {
        &self.region_area
    }

    /// Whether any edge of `t` is constrained.
    #[inline]
    pub(crate) fn has_constrained_edge(&self, t: u32) -> bool {
        self.tris[t as usize].constrained != 0
    }

    /// Whether `t` is marked for refinement.
    #[inline]
    pub(crate) fn is_marked(&self, t: u32) -> bool {
        self.tris[t as usize].flags & FLAG_MARKED != 0
    }

    /// Number of distinct triangles marked.
    #[inline]
    pub fn num_marked(&self) -> usize {
        self.marks.len()
    }

    /// The marked triangles, in the order they were first marked.
    #[inline]
    pub fn marked(&self) -> &[u32] {
        &self.marks
    }

    /// Local index of the longest edge of triangle `t` (admissible total order).
    #[inline]
    pub fn longest_edge(&self, t: u32) -> usize {
        crate::geometry::longest_edge(&self.points(t))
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
