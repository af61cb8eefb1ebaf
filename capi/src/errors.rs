//! Errors as the caller sees them: a status code and a message. A failed
//! call's body returns a [`Fail`]; the errors of the core become one with
//! their positions counted from the handle's index base.

use crate::status::LeppStatus;
use lepp_core::error::{MeshError, PslgError};
use lepp_core::partition::PartitionError;

/// A failed call: its status and what to tell the caller.
#[derive(Debug)]
pub(crate) struct Fail {
    pub(crate) status: LeppStatus,
    pub(crate) message: String,
    /// A bound only a bug can reach was reached mid-call: poison the handle,
    /// as after a caught panic (the mesh is valid but may have changed).
    pub(crate) poison: bool,
}

pub(crate) type Res<T> = Result<T, Fail>;

pub(crate) fn fail<T>(status: LeppStatus, message: impl Into<String>) -> Res<T> {
    Err(Fail { status, message: message.into(), poison: false })
}

fn status_of(e: &MeshError) -> LeppStatus {
    use LeppStatus::*;
    use MeshError::*;
    match e {
        NonFiniteCoordinate { .. } => LEPP_ERR_NON_FINITE,
        CoordinateOutOfRange { .. } | CoordinateTooSmall { .. } | ExtentTooSmall { .. } => LEPP_ERR_COORDINATE_RANGE,
        VertexIndexOutOfRange { .. } | TriangleIndexOutOfRange { .. } => LEPP_ERR_INDEX_OUT_OF_RANGE,
        // A pair of valid vertex indices that are not joined by an edge, or
        // an index past the vertices: either way the argument is wrong.
        EdgeNotFound { .. } => LEPP_ERR_INVALID_ARGUMENT,
        RepeatedVertex { .. } => LEPP_ERR_REPEATED_VERTEX,
        ZeroArea { .. } => LEPP_ERR_DEGENERATE_TRIANGLE,
        NonManifoldEdge { .. } => LEPP_ERR_NON_MANIFOLD,
        OverlappingTriangles { .. } | TrianglesOverlap { .. } => LEPP_ERR_OVERLAP,
        DuplicateTriangle { .. } => LEPP_ERR_DUPLICATE,
        InconsistentEdgeMarker { .. } => LEPP_ERR_INCONSISTENT_MARKER,
        TooLarge { .. } => LEPP_ERR_TOO_LARGE,
        WrongLength { .. } | BadParameter { .. } | ThreadCount { .. } => LEPP_ERR_INVALID_ARGUMENT,
        Internal { .. } => LEPP_ERR_INTERNAL,
        TetVertexIndexOutOfRange { .. } | TetrahedronIndexOutOfRange { .. } => LEPP_ERR_INDEX_OUT_OF_RANGE,
        TetRepeatedVertex { .. } => LEPP_ERR_REPEATED_VERTEX,
        ZeroVolume { .. } => LEPP_ERR_DEGENERATE_TRIANGLE,
        NonManifoldFace { .. } => LEPP_ERR_NON_MANIFOLD,
        FoldedTetrahedra { .. } => LEPP_ERR_OVERLAP,
        DuplicateTetrahedron { .. } => LEPP_ERR_DUPLICATE,
        FaceNotFound { .. } => LEPP_ERR_INVALID_ARGUMENT,
        InconsistentFaceMarker { .. } => LEPP_ERR_INCONSISTENT_MARKER,
    }
}

/// The error with its positions (triangles, vertices, corners, edges, array
/// entries) counted from `base`, as the caller counts them. Raw indices the
/// caller gave are already in the caller's numbering and stay as they are.
fn in_base(e: &MeshError, base: i32) -> MeshError {
    use MeshError::*;
    let (b, bv) = (base as usize, base as u32);
    match e.clone() {
        NonFiniteCoordinate { vertex, axis, value } => NonFiniteCoordinate { vertex: vertex + b, axis, value },
        CoordinateOutOfRange { vertex, axis, value } => CoordinateOutOfRange { vertex: vertex + b, axis, value },
        CoordinateTooSmall { vertex, axis, value, largest } => {
            CoordinateTooSmall { vertex: vertex + b, axis, value, largest }
        }
        VertexIndexOutOfRange { triangle, corner, index, num_vertices } => {
            VertexIndexOutOfRange { triangle: triangle + b, corner: corner + b, index, num_vertices }
        }
        RepeatedVertex { triangle, vertex } => RepeatedVertex { triangle: triangle + b, vertex: vertex + bv },
        ZeroArea { triangle } => ZeroArea { triangle: triangle + b },
        NonManifoldEdge { edge, triangles } => {
            NonManifoldEdge { edge: edge.map(|v| v + bv), triangles: triangles.map(|t| t + b) }
        }
        TrianglesOverlap { triangles } => TrianglesOverlap { triangles: triangles.map(|t| t + b) },
        OverlappingTriangles { edge, triangles } => {
            OverlappingTriangles { edge: edge.map(|v| v + bv), triangles: triangles.map(|t| t + b) }
        }
        DuplicateTriangle { triangles } => DuplicateTriangle { triangles: triangles.map(|t| t + b) },
        TriangleIndexOutOfRange { position, index, num_triangles } => {
            TriangleIndexOutOfRange { position: position + b, index, num_triangles }
        }
        EdgeNotFound { position, edge } => EdgeNotFound { position: position + b, edge: edge.map(|v| v + bv) },
        InconsistentEdgeMarker { triangle, edge, marker, other_triangle, other_marker } => InconsistentEdgeMarker {
            triangle: triangle + b,
            edge: edge + b,
            marker,
            other_triangle: other_triangle + b,
            other_marker,
        },
        TetVertexIndexOutOfRange { tetrahedron, corner, index, num_vertices } => {
            TetVertexIndexOutOfRange { tetrahedron: tetrahedron + b, corner: corner + b, index, num_vertices }
        }
        TetRepeatedVertex { tetrahedron, vertex } => {
            TetRepeatedVertex { tetrahedron: tetrahedron + b, vertex: vertex + bv }
        }
        ZeroVolume { tetrahedron } => ZeroVolume { tetrahedron: tetrahedron + b },
        NonManifoldFace { face, tetrahedra } => {
            NonManifoldFace { face: face.map(|v| v + bv), tetrahedra: tetrahedra.map(|t| t + b) }
        }
        FoldedTetrahedra { face, tetrahedra } => {
            FoldedTetrahedra { face: face.map(|v| v + bv), tetrahedra: tetrahedra.map(|t| t + b) }
        }
        DuplicateTetrahedron { tetrahedra } => DuplicateTetrahedron { tetrahedra: tetrahedra.map(|t| t + b) },
        TetrahedronIndexOutOfRange { position, index, num_tetrahedra } => {
            TetrahedronIndexOutOfRange { position: position + b, index, num_tetrahedra }
        }
        FaceNotFound { position, face } => FaceNotFound { position: position + b, face: face.map(|v| v + bv) },
        InconsistentFaceMarker { tetrahedron, face, marker, other_tetrahedron, other_marker } => {
            InconsistentFaceMarker {
                tetrahedron: tetrahedron + b,
                face: face + b,
                marker,
                other_tetrahedron: other_tetrahedron + b,
                other_marker,
            }
        }
        other @ (WrongLength { .. }
        | TooLarge { .. }
        | BadParameter { .. }
        | ThreadCount { .. }
        | ExtentTooSmall { .. }
        | Internal { .. }) => other,
    }
}

pub(crate) fn mesh_error(e: MeshError, base: i32) -> Fail {
    let message = in_base(&e, base).to_string();
    let poison = matches!(e, MeshError::Internal { .. });
    Fail { status: status_of(&e), message, poison }
}

fn pslg_status(e: &PslgError) -> LeppStatus {
    use LeppStatus::*;
    use PslgError::*;
    match e {
        Mesh(m) => status_of(m),
        DuplicatePoint { .. } => LEPP_ERR_DUPLICATE_POINT,
        SegmentIndexOutOfRange { .. } => LEPP_ERR_INDEX_OUT_OF_RANGE,
        ZeroLengthSegment { .. } => LEPP_ERR_ZERO_LENGTH_SEGMENT,
        CrossingSegments { .. } => LEPP_ERR_SEGMENTS_CROSS,
        OverlappingSegments { .. } => LEPP_ERR_SEGMENTS_OVERLAP,
        SegmentThroughPoint { .. } => LEPP_ERR_SEGMENT_THROUGH_POINT,
        NonFiniteSeed { .. } => LEPP_ERR_NON_FINITE,
        SeedOutOfRange { .. } => LEPP_ERR_COORDINATE_RANGE,
        BadRegionArea { .. } => LEPP_ERR_INVALID_ARGUMENT,
        DegenerateInput { .. } | EmptyDomain => LEPP_ERR_EMPTY_DOMAIN,
        UnboundedDomain => LEPP_ERR_UNBOUNDED_DOMAIN,
        SeedOutsideDomain { .. } => LEPP_ERR_SEED_OUTSIDE_DOMAIN,
        SeedOnBoundary { .. } => LEPP_ERR_SEED_ON_BOUNDARY,
        // Validated input that spade refuses would be a bug in lepp.
        Triangulation { .. } => LEPP_ERR_INTERNAL,
    }
}

/// The PSLG error with its positions (points, segments, segment ends, hole
/// and region entries) counted from `base`; raw indices stay as given.
fn pslg_in_base(e: &PslgError, base: i32) -> PslgError {
    use PslgError::*;
    let b = base as usize;
    match e.clone() {
        Mesh(m) => Mesh(in_base(&m, base)),
        DuplicatePoint { first, second } => DuplicatePoint { first: first + b, second: second + b },
        SegmentIndexOutOfRange { segment, end, index, num_points } => {
            SegmentIndexOutOfRange { segment: segment + b, end: end + b, index, num_points }
        }
        ZeroLengthSegment { segment, point } => ZeroLengthSegment { segment: segment + b, point: point + b },
        CrossingSegments { segments } => CrossingSegments { segments: segments.map(|s| s + b) },
        OverlappingSegments { segments } => OverlappingSegments { segments: segments.map(|s| s + b) },
        SegmentThroughPoint { segment, point } => SegmentThroughPoint { segment: segment + b, point: point + b },
        NonFiniteSeed { what, index, axis, value } => NonFiniteSeed { what, index: index + b, axis, value },
        SeedOutOfRange { what, index, axis, value } => SeedOutOfRange { what, index: index + b, axis, value },
        BadRegionArea { region } => BadRegionArea { region: region + b },
        SeedOutsideDomain { what, index } => SeedOutsideDomain { what, index: index + b },
        SeedOnBoundary { what, index } => SeedOnBoundary { what, index: index + b },
        other @ (DegenerateInput { .. } | UnboundedDomain | EmptyDomain | Triangulation { .. }) => other,
    }
}

pub(crate) fn pslg_error(e: PslgError, base: i32) -> Fail {
    let message = pslg_in_base(&e, base).to_string();
    let poison = matches!(e, PslgError::Mesh(MeshError::Internal { .. }));
    Fail { status: pslg_status(&e), message, poison }
}

pub(crate) fn bad_parameter(name: &'static str, value: f64, expected: &'static str) -> Fail {
    mesh_error(MeshError::BadParameter { name, value, expected }, 0)
}

/// A partition fault as a status and a message whose vertices and list
/// positions count from `base`.
pub(crate) fn partition_error(e: PartitionError, base: i32) -> Fail {
    use LeppStatus::*;
    use PartitionError::*;
    let (b, bv) = (base as usize, base as u32);
    let status = match &e {
        VertexOutOfRange { .. } => LEPP_ERR_INDEX_OUT_OF_RANGE,
        IdCount { .. } | PartCount { .. } | NoStep | WorkPending { .. } => LEPP_ERR_INVALID_ARGUMENT,
        Stopped(lepp_core::Stop::IndexLimit) => LEPP_ERR_TOO_LARGE,
        _ => LEPP_ERR_PARTITION,
    };
    let shifted = match e {
        RepeatedId { id, vertices } => RepeatedId { id, vertices: vertices.map(|v| v + bv) },
        VertexOutOfRange { position, vertex, num_vertices } => {
            VertexOutOfRange { position: position + b, vertex: vertex.wrapping_add(bv), num_vertices }
        }
        NotBoundaryEdge { position, edge } => NotBoundaryEdge { position: position + b, edge: edge.map(|v| v + bv) },
        EdgeListedTwice { positions, edge } => {
            EdgeListedTwice { positions: positions.map(|p| p + b), edge: edge.map(|v| v + bv) }
        }
        OwnRank { position, rank } => OwnRank { position: position + b, rank },
        NotShared { from, position, edge } => NotShared { from, position: position + b, edge },
        IdCollision { id, vertices } => IdCollision { id, vertices: vertices.map(|v| v + bv) },
        other => other,
    };
    Fail { status, message: shifted.to_string(), poison: false }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vertex pair that is no edge: an invalid argument, its entry and
    /// vertices counted from the caller's base.
    #[test]
    fn edge_not_found_in_the_callers_base() {
        let e = MeshError::EdgeNotFound { position: 1, edge: [1, 3] };
        let f = mesh_error(e.clone(), 1);
        assert_eq!(f.status, LeppStatus::LEPP_ERR_INVALID_ARGUMENT);
        assert_eq!(f.message, "entry 2: (2, 4) is not an edge of the mesh");
        assert_eq!(mesh_error(e, 0).message, "entry 1: (1, 3) is not an edge of the mesh");
    }
}
