//! Cutting a mesh into parts and joining parts into a mesh: what tests,
//! examples and a first distribution need (a host with its own distributed
//! mesh builds each part's [`Interface`] directly).

use super::{Interface, PartitionError, SharedEdge};
use crate::mesh::{Mesh, UnionError, NONE};

/// Part `rank` of `mesh`, where triangle `t` belongs to part `part_of[t]`:
/// its triangles in `mesh`'s index order, the vertices they use in order of
/// first use, each with its index in `mesh` as global id, markers, regions
/// and constrained bits copied, and the edges it shares with other parts. A
/// rank no triangle belongs to gives an empty part.
pub fn extract(mesh: &Mesh, part_of: &[u32], rank: u32) -> Result<(Mesh, Interface), PartitionError> {
    if part_of.len() != mesh.num_triangles() {
        return Err(PartitionError::PartCount { entries: part_of.len(), triangles: mesh.num_triangles() });
    }
    let keep: Vec<u32> = (0..mesh.num_triangles() as u32).filter(|&t| part_of[t as usize] == rank).collect();
    let (part, origin) = mesh.submesh(&keep);
    let mut shared = Vec::new();
    for (local, &t) in keep.iter().enumerate() {
        let (v, n) = (part.triangle(local as u32), mesh.neighbors(t));
        for (i, c) in crate::geometry::EDGE_CORNERS.iter().enumerate() {
            if n[i] != NONE && part_of[n[i] as usize] != rank {
                shared.push(SharedEdge { vertices: [v[c[0]], v[c[1]]], rank: part_of[n[i] as usize] });
            }
        }
    }
    let ids = origin.iter().map(|&w| u64::from(w)).collect();
    let interface = Interface::new(&part, rank, ids, &shared)?;
    Ok((part, interface))
}

/// The union of parts, vertices joined by global id (sorted by id: a mesh
/// cut by [`extract`] gets its vertices back in their order, followed by
/// the refined ones), triangles part by part in their order, with their
/// markers; the parts' shared edges become interior edges.
pub fn merge(parts: &[(&Mesh, &Interface)]) -> Result<Mesh, PartitionError> {
    for (mesh, interface) in parts {
        if mesh.num_vertices() != interface.global_ids().len() {
            let (vertices, ids) = (mesh.num_vertices(), interface.global_ids().len());
            return Err(PartitionError::MeshChanged { vertices, ids });
        }
    }
    let pieces: Vec<(&Mesh, &[u64])> = parts.iter().map(|(m, i)| (*m, i.global_ids())).collect();
    Mesh::union_by_ids(&pieces).map_err(|e| match e {
        UnionError::IdAtTwoPositions { id, positions } => PartitionError::IdAtTwoPositions { id, positions },
        UnionError::Mesh(e) => PartitionError::NotAMesh(e.to_string()),
    })
}
