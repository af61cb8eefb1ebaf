//! Pieces of a mesh and meshes from pieces: a part of the triangles as a mesh
//! of its own (every record copied, the rest of the mesh cut off as
//! boundary), and the union of pieces whose vertices carry global ids.
//! Partitioned refinement (`crate::partition`) is built on these two.

use super::build::link_neighbors;
use super::{Mesh, Tri, NONE};
use crate::error::MeshError;

impl Mesh {
    /// The triangles `keep` (listed once each, in the order given) as a mesh
    /// of their own, with their markers, regions and constrained bits; the
    /// vertices they use, in order of first use. Neighbours outside `keep`
    /// become boundary. Also returns, per new vertex, its index here. The
    /// piece starts without marks, parents or refinement history.
    pub(crate) fn submesh(&self, keep: &[u32]) -> (Mesh, Vec<u32>) {
        let mut local_triangle = vec![NONE; self.tris.len()];
        for (k, &t) in keep.iter().enumerate() {
            local_triangle[t as usize] = k as u32;
        }
        let mut local_vertex = vec![NONE; self.vertices.len()];
        let mut origin = Vec::new();
        let tris = keep
            .iter()
            .map(|&t| {
                let r = &self.tris[t as usize];
                let v = r.v.map(|w| {
                    if local_vertex[w as usize] == NONE {
                        local_vertex[w as usize] = origin.len() as u32;
                        origin.push(w);
                    }
                    local_vertex[w as usize]
                });
                let n = r.n.map(|u| if u == NONE { NONE } else { local_triangle[u as usize] });
                Tri { v, n, flags: 0, ..*r }
            })
            .collect();
        let vertices = origin.iter().map(|&w| self.vertices[w as usize]).collect();
        let mut piece = Mesh::with_records(vertices, tris);
        piece.region_area = self.region_area.clone();
        (piece, origin)
    }

    /// The union of `pieces`, each with a global id per vertex: vertices with
    /// the same id become one (sorted by id), triangles follow piece by piece
    /// in their order, and edges the pieces share become interior. Fails when
    /// one id has two positions, or the union is not a manifold mesh.
    pub(crate) fn union_by_ids(pieces: &[(&Mesh, &[u64])]) -> Result<Mesh, UnionError> {
        let mut ids: Vec<(u64, [f64; 2])> =
            pieces.iter().flat_map(|(m, g)| g.iter().copied().zip(m.vertices.iter().copied())).collect();
        ids.sort_unstable_by_key(|e| e.0);
        ids.dedup_by(|b, a| a.0 == b.0 && a.1 == b.1);
        if let Some(w) = ids.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(UnionError::IdAtTwoPositions { id: w[0].0, positions: [w[0].1, w[1].1] });
        }
        let index = |id: u64| ids.binary_search_by_key(&id, |e| e.0).map_or(NONE, |k| k as u32);
        let mut corners = Vec::new();
        let mut records = Vec::new();
        for (m, g) in pieces {
            for r in &m.tris {
                corners.push(r.v.map(|w| index(g[w as usize])));
                records.push(*r);
            }
        }
        let neighbors = link_neighbors(&corners).map_err(UnionError::Mesh)?;
        let tris = records.iter().zip(corners).zip(neighbors).map(|((r, v), n)| Tri { v, n, flags: 0, ..*r }).collect();
        let mut union = Mesh::with_records(ids.into_iter().map(|e| e.1).collect(), tris);
        union.region_area = pieces.first().map(|p| p.0.region_area.clone()).unwrap_or_default();
        Ok(union)
    }
}

/// Why pieces do not make one mesh.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum UnionError {
    /// Two pieces give one global id different coordinates.
    IdAtTwoPositions { id: u64, positions: [[f64; 2]; 2] },
    /// The triangles, joined by ids, are not a manifold mesh (an edge of
    /// three triangles, two on one side of an edge, a duplicate).
    Mesh(MeshError),
}
