//! The tetrahedral mesh: corner and neighbour arrays, beside the triangle
//! mesh and sharing its predicates, edge order, budgets and errors.
//!
//! ```text
//!              d                corners a, b, c, d with det[b-a, c-a, d-a] > 0;
//!             /|\               face i is the one opposite corner i, and
//!            / | \              neighbour i, face marker i belong to it;
//!           /  |  \             NONE where the face is on the boundary.
//!          a---|---c
//!           \  |  /
//!            \ | /
//!              b
//! ```
//!
//! Vertices are append-only. A bisected tetrahedron keeps its index for one
//! child and appends the other, so the tetrahedra of the previous mesh keep
//! their indices and parents are cheap to record (as in 2-D).

mod build;
mod faces;
mod parents;
mod topology;
mod verify;

pub use build::TetInputReport;
pub(crate) use faces::FACE_CORNERS;
pub(crate) use topology::EdgeStar;

use crate::geometry::{tet_longest_edge, TET_EDGES};
pub use crate::limits::NONE;

/// Flag bits of a record: the cached longest edge (a local edge index,
/// 0..6) in the low three bits, and the refinement mark.
const LONGEST_MASK: u8 = 0b0111;
const FLAG_MARKED: u8 = 0b1000;

/// One tetrahedron's record: everything refinement reads about it in 36
/// bytes. Face and region markers live beside, in arrays that stay empty
/// for meshes without them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Tet {
    /// Corners, positively oriented.
    pub(in crate::tetmesh) v: [u32; 4],
    /// Neighbour across the face opposite corner i, or NONE.
    pub(in crate::tetmesh) n: [u32; 4],
    /// The longest edge and the mark (`LONGEST_MASK`, `FLAG_MARKED`).
    pub(in crate::tetmesh) flags: u8,
}

/// A conforming tetrahedral mesh. See the module documentation for
/// conventions.
///
/// ```
/// use lepp::TetMesh;
///
/// // The unit cube's corner tetrahedron and its mirror image across x = 0.
/// let points = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]];
/// let mut mesh = TetMesh::from_tetrahedra(points, &[[0, 1, 2, 3], [0, 4, 3, 2]])?;
/// mesh.mark(&[0])?;
/// let stats = mesh.refine();
/// assert_eq!(stats.bisections, 1); // the longest edge (1, 2) is on the boundary
/// assert_eq!(mesh.num_tetrahedra(), 3);
/// assert_eq!(mesh.vertex_parents(5), [1, 2]);
/// mesh.verify()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct TetMesh {
    pub(in crate::tetmesh) vertices: Vec<[f64; 3]>,
    pub(in crate::tetmesh) tets: Vec<Tet>,
    /// Region marker per tetrahedron; empty when all are 0.
    pub(in crate::tetmesh) regions: Vec<i32>,
    /// Marker per face (by local face); empty when all are 0.
    pub(in crate::tetmesh) face_markers: Vec<[i32; 4]>,
    /// Pending refinement marks, each tetrahedron once (its flag says it is
    /// listed).
    pub(in crate::tetmesh) marks: Vec<u32>,
    /// The parent records of the last refine call (`parents.rs`).
    pub(in crate::tetmesh) parents: parents::TetParents,
}

impl Tet {
    fn new(v: [u32; 4], n: [u32; 4], vertices: &[[f64; 3]]) -> Tet {
        let mut t = Tet { v, n, flags: 0 };
        t.flags = tet_longest_edge(&t.v.map(|i| vertices[i as usize])) as u8;
        t
    }

    /// Local index of corner vertex `x` (which must be a corner).
    #[inline]
    pub(in crate::tetmesh) fn corner_of(&self, x: u32) -> usize {
        (self.v[1] == x) as usize + 2 * (self.v[2] == x) as usize + 3 * (self.v[3] == x) as usize
    }
}

impl TetMesh {
    pub fn num_vertices(&self) -> usize {
        self.vertices.len()
    }

    pub fn num_tetrahedra(&self) -> usize {
        self.tets.len()
    }

    /// The vertex coordinates.
    pub fn vertices(&self) -> &[[f64; 3]] {
        &self.vertices
    }

    /// Corners of tetrahedron `t`, positively oriented.
    #[inline]
    pub fn tetrahedron(&self, t: u32) -> [u32; 4] {
        self.tets[t as usize].v
    }

    /// All tetrahedra, in index order.
    pub fn tetrahedra(&self) -> impl ExactSizeIterator<Item = [u32; 4]> + '_ {
        self.tets.iter().map(|r| r.v)
    }

    /// Neighbours of `t` across the faces opposite its corners (NONE on the
    /// boundary).
    #[inline]
    pub fn neighbors(&self, t: u32) -> [u32; 4] {
        self.tets[t as usize].n
    }

    /// The corner coordinates of `t`.
    #[inline]
    pub fn points(&self, t: u32) -> [[f64; 3]; 4] {
        self.tets[t as usize].v.map(|v| self.vertices[v as usize])
    }

    /// Region marker of `t` (0 unless set).
    pub fn region(&self, t: u32) -> i32 {
        self.regions.get(t as usize).copied().unwrap_or(0)
    }

    /// Markers of the four faces of `t`, by the corner each is opposite.
    pub fn face_markers(&self, t: u32) -> [i32; 4] {
        self.face_markers.get(t as usize).copied().unwrap_or([0; 4])
    }

    /// Local index (in [`crate::geometry::TET_EDGES`]) of the longest edge
    /// of `t` under the total order on edges.
    #[inline]
    pub fn longest_edge(&self, t: u32) -> usize {
        (self.tets[t as usize].flags & LONGEST_MASK) as usize
    }

    /// The vertices of the longest edge of `t`.
    #[inline]
    pub fn longest_edge_vertices(&self, t: u32) -> [u32; 2] {
        let r = &self.tets[t as usize];
        TET_EDGES[(r.flags & LONGEST_MASK) as usize].map(|c| r.v[c])
    }

    /// Pending marks, in the order given (each tetrahedron once).
    pub fn marked(&self) -> &[u32] {
        &self.marks
    }

    pub fn num_marked(&self) -> usize {
        self.marks.len()
    }

    #[inline]
    pub fn is_marked(&self, t: u32) -> bool {
        self.tets[t as usize].flags & FLAG_MARKED != 0
    }

    /// Marks `t` for refinement (no check of the index: the marking door
    /// checks); a tetrahedron already marked stays listed once.
    #[inline]
    pub(crate) fn mark_one(&mut self, t: u32) {
        let r = &mut self.tets[t as usize];
        if r.flags & FLAG_MARKED == 0 {
            r.flags |= FLAG_MARKED;
            self.marks.push(t);
        }
    }

    /// The pending marks, sorted by index and cleared from the mesh.
    pub(crate) fn take_sorted_marks(&mut self) -> Vec<u32> {
        let mut marks = std::mem::take(&mut self.marks);
        marks.sort_unstable();
        marks
    }

    /// Clears the mark flag of `t` (its list entry was taken).
    #[inline]
    pub(crate) fn unmark(&mut self, t: u32) {
        self.tets[t as usize].flags &= !FLAG_MARKED;
    }

    /// Lists the still-flagged of `left` as pending again (a call stopped
    /// by its budget).
    pub(crate) fn restore_marks(&mut self, left: Vec<u32>) {
        self.marks = left;
    }

    /// `(tetrahedra, vertices)`: what budgets measure.
    #[inline]
    pub(crate) fn counts(&self) -> (usize, usize) {
        (self.tets.len(), self.vertices.len())
    }
}
