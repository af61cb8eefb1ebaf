//! What can be wrong with a partition: each error names the vertex, edge,
//! global id or rank concerned.

use crate::budget::Stop;
use std::fmt;

/// A fault in a partition's description or in the messages between parts.
/// A call that returns one leaves the part as it was, except
/// [`PartitionError::Stopped`] (the part is conforming, the step unfinished).
#[derive(Clone, Debug, PartialEq)]
pub enum PartitionError {
    /// The global id list does not have one entry per vertex.
    IdCount { ids: usize, vertices: usize },
    /// The `part_of` list of [`extract`](super::extract) does not have one
    /// entry per triangle.
    PartCount { entries: usize, triangles: usize },
    /// Two vertices were given the same global id.
    RepeatedId { id: u64, vertices: [u32; 2] },
    /// Shared edge `position` names a vertex that does not exist.
    VertexOutOfRange { position: usize, vertex: u32, num_vertices: usize },
    /// Shared edge `position` is not a boundary edge of the part.
    NotBoundaryEdge { position: usize, edge: [u32; 2] },
    /// The same edge is listed twice (positions of both).
    EdgeListedTwice { positions: [usize; 2], edge: [u32; 2] },
    /// Shared edge `position` names the part's own rank as its neighbour.
    OwnRank { position: usize, rank: u32 },
    /// A neighbour reported a split of an edge this part does not share with
    /// it (its ids are not both interface vertices here, or the edge between
    /// them is shared with another rank or with none).
    NotShared { from: u32, position: usize, edge: [u64; 2] },
    /// A part sent a split to a rank that is not a part (the driver's parts
    /// are ranks 0..n-1).
    NoSuchRank { from: u32, rank: u32, parts: usize },
    /// A part's interface has rank `found` where the driver expects `expected`.
    RankMismatch { expected: u32, found: u32 },
    /// Two vertices of this part derived the same global id (see
    /// `midpoint_id`: probability about 2^-63 per pair).
    IdCollision { id: u64, vertices: [u32; 2] },
    /// The mesh has changed outside the partitioned refinement (refined or
    /// coarsened alone: its interface is stale), or is not the part's mesh.
    MeshChanged { vertices: usize, ids: usize },
    /// A refinement round or the end of a step was asked for outside a step.
    NoStep,
    /// The step was ended with work pending (a round is still needed).
    WorkPending { marks: usize, edges: usize },
    /// Two parts give one global id different coordinates (merging).
    IdAtTwoPositions { id: u64, positions: [[f64; 2]; 2] },
    /// The parts, joined by their ids, are not a manifold mesh (merging).
    NotAMesh(String),
    /// A round had to stop (index limit, an edge too short to split): the
    /// part is conforming but the step cannot be completed.
    Stopped(Stop),
}

impl fmt::Display for PartitionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use PartitionError::*;
        match self {
            IdCount { ids, vertices } => write!(f, "{ids} global ids given for {vertices} vertices (one per vertex)"),
            PartCount { entries, triangles } => {
                write!(f, "part_of has {entries} entries for {triangles} triangles (one part per triangle)")
            }
            RepeatedId { id, vertices } => {
                write!(f, "vertices {} and {} have the same global id {id}", vertices[0], vertices[1])
            }
            VertexOutOfRange { position, vertex, num_vertices } => write!(
                f,
                "shared edge {position} names vertex {vertex}, but the part has {num_vertices} vertices"
            ),
            NotBoundaryEdge { position, edge } => write!(
                f,
                "shared edge {position} ({}, {}) is not a boundary edge of the part",
                edge[0], edge[1]
            ),
            EdgeListedTwice { positions, edge } => write!(
                f,
                "shared edges {} and {} are the same edge ({}, {})",
                positions[0], positions[1], edge[0], edge[1]
            ),
            OwnRank { position, rank } => write!(f, "shared edge {position} names the part's own rank {rank}"),
            NotShared { from, position, edge } => write!(
                f,
                "rank {from} split edge {position} (global ids {}, {}), which this part does not share with rank {from}",
                edge[0], edge[1]
            ),
            NoSuchRank { from, rank, parts } => {
                write!(f, "part {from} shares edges with rank {rank}, but there are {parts} parts")
            }
            RankMismatch { expected, found } => write!(f, "part {expected} has rank {found} in its interface"),
            IdCollision { id, vertices } => write!(
                f,
                "vertices {} and {} derived the same global id {id} (a hash collision, about 2^-63 per pair)",
                vertices[0], vertices[1]
            ),
            MeshChanged { vertices, ids } => write!(
                f,
                "the mesh has {vertices} vertices but its interface {ids} global ids: it was refined or \
                 coarsened outside the partitioned refinement (set the partition again)"
            ),
            NoStep => write!(f, "no partitioned refinement step is open (begin one first)"),
            WorkPending { marks, edges } => {
                write!(f, "the step still has work: {marks} marks and {edges} edge splits (run another round)")
            }
            IdAtTwoPositions { id, positions: [p, q] } => write!(
                f,
                "global id {id} is at ({}, {}) in one part and at ({}, {}) in another",
                p[0], p[1], q[0], q[1]
            ),
            NotAMesh(why) => write!(f, "the parts do not join into one mesh: {why}"),
            Stopped(stop) => write!(f, "a refinement round stopped early ({stop:?}); the step cannot be completed"),
        }
    }
}

impl std::error::Error for PartitionError {}
