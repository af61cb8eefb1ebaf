//! What the last refine call made, for the caller to read back: the parent
//! of each new triangle and the edge each new vertex was born on. The
//! triangles and vertices before the call keep their indices, so these are
//! tables of the new ones only.

use super::Mesh;

/// The parent records of the last refine call.
#[derive(Clone, Debug, Default)]
pub(crate) struct Parents {
    /// Triangle and vertex counts before the last refine call.
    pub(in crate::mesh) triangle_base: u32,
    pub(in crate::mesh) vertex_base: u32,
    /// Parent (a triangle index of the previous mesh) of triangle `triangle_base + i`.
    pub(in crate::mesh) triangles: Vec<u32>,
    /// Edge endpoints on which vertex `vertex_base + i` was born.
    pub(in crate::mesh) vertices: Vec<[u32; 2]>,
}

impl Parents {
    /// No new triangle or vertex: a mesh of `triangles` and `vertices` is its
    /// own parent.
    pub(in crate::mesh) fn none(triangles: usize, vertices: usize) -> Parents {
        Parents { triangle_base: triangles as u32, vertex_base: vertices as u32, ..Parents::default() }
    }
}

impl Mesh {
    /// The triangle of the mesh before the last refine call that contains
    /// triangle `t` (`t` itself before any refinement).
    #[inline]
    pub fn triangle_parent(&self, t: u32) -> u32 {
        let p = &self.parents;
        if t < p.triangle_base {
            t
        } else {
            p.triangles[(t - p.triangle_base) as usize]
        }
    }

    /// The endpoints of the edge on which vertex `v` was born in the last
    /// refine call; `[v, v]` for a vertex that existed before it. Both
    /// endpoints have smaller indices than `v`, so `u[v] = (u[a] + u[b]) / 2`
    /// in index order interpolates a P1 field exactly.
    #[inline]
    pub fn vertex_parents(&self, v: u32) -> [u32; 2] {
        let p = &self.parents;
        if v < p.vertex_base {
            [v, v]
        } else {
            p.vertices[(v - p.vertex_base) as usize]
        }
    }

    /// Number of triangles in the mesh before the last refine call.
    #[inline]
    pub fn previous_num_triangles(&self) -> usize {
        self.parents.triangle_base as usize
    }

    /// Number of vertices in the mesh before the last refine call.
    #[inline]
    pub fn previous_num_vertices(&self) -> usize {
        self.parents.vertex_base as usize
    }
}
