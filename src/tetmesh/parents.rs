//! What the last refine call made, for the caller to read back: the parent
//! of each new tetrahedron and the edge each new vertex was born on (tables
//! of the new ones only, as for triangles).

use super::TetMesh;

#[derive(Clone, Debug, Default)]
pub(crate) struct TetParents {
    /// Tetrahedron and vertex counts before the last refine call.
    pub(in crate::tetmesh) tet_base: u32,
    pub(in crate::tetmesh) vertex_base: u32,
    /// Parent (an index of the previous mesh) of tetrahedron `tet_base + i`.
    pub(in crate::tetmesh) tets: Vec<u32>,
    /// Edge endpoints on which vertex `vertex_base + i` was born.
    pub(in crate::tetmesh) vertices: Vec<[u32; 2]>,
}

impl TetParents {
    pub(in crate::tetmesh) fn none(tets: usize, vertices: usize) -> TetParents {
        TetParents { tet_base: tets as u32, vertex_base: vertices as u32, ..TetParents::default() }
    }
}

impl TetMesh {
    /// The tetrahedron of the mesh before the last refine call that
    /// contains tetrahedron `t` (`t` itself before any refinement).
    #[inline]
    pub fn tetrahedron_parent(&self, t: u32) -> u32 {
        let p = &self.parents;
        if t < p.tet_base {
            t
        } else {
            p.tets[(t - p.tet_base) as usize]
        }
    }

    /// The endpoints of the edge on which vertex `v` was born in the last
    /// refine call, smaller index first; `[v, v]` for a vertex that existed
    /// before it. Both have smaller indices than `v`, so averaging in index
    /// order interpolates a P1 field exactly.
    #[inline]
    pub fn vertex_parents(&self, v: u32) -> [u32; 2] {
        let p = &self.parents;
        if v < p.vertex_base {
            [v, v]
        } else {
            p.vertices[(v - p.vertex_base) as usize]
        }
    }

    /// Number of tetrahedra before the last refine call.
    pub fn previous_num_tetrahedra(&self) -> usize {
        self.parents.tet_base as usize
    }

    /// Number of vertices before the last refine call.
    pub fn previous_num_vertices(&self) -> usize {
        self.parents.vertex_base as usize
    }

    /// A refine call begins: the mesh as it is becomes the previous one.
    pub(crate) fn start_refinement(&mut self) {
        self.parents = TetParents::none(self.tets.len(), self.vertices.len());
    }
}
