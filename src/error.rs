//! Errors as values: every fault names the triangle, vertex or position it
//! concerns and what was wrong, so a caller far from the Rust can act on it.

use std::fmt;

/// What went wrong in a call on a mesh. A call that returns an error has left
/// the mesh exactly as it was.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// A vertex coordinate is NaN or infinite.
    NonFiniteCoordinate { vertex: usize, axis: usize, value: f64 },
    /// A vertex coordinate lies beyond [`crate::mesh::MAX_COORDINATE`] in magnitude.
    CoordinateOutOfRange { vertex: usize, axis: usize, value: f64 },
    /// A triangle corner names a vertex that does not exist.
    VertexIndexOutOfRange { triangle: usize, corner: usize, index: i64, num_vertices: usize },
    /// A triangle uses the same vertex twice.
    RepeatedVertex { triangle: usize, vertex: u32 },
    /// A triangle's corners are collinear (exact test).
    ZeroArea { triangle: usize },
    /// An edge is shared by more than two triangles.
    NonManifoldEdge { edge: [u32; 2], triangles: [usize; 3] },
    /// Two triangles lie on the same side of their shared edge.
    OverlappingTriangles { edge: [u32; 2], triangles: [usize; 2] },
    /// Two triangles have the same three vertices.
    DuplicateTriangle { triangles: [usize; 2] },
    /// A triangle index (in a mark list or similar) does not exist.
    TriangleIndexOutOfRange { position: usize, index: i64, num_triangles: usize },
    /// An array has the wrong number of entries.
    WrongLength { what: &'static str, expected: usize, got: usize },
    /// The two sides of an edge carry different non-zero markers.
    InconsistentEdgeMarker { triangle: usize, edge: usize, marker: i32, other_triangle: usize, other_marker: i32 },
    /// A size would pass the 2^31 - 1 limit of the C ABI's indices.
    TooLarge { what: &'static str, count: usize },
    /// The index base is neither 0 nor 1.
    BadIndexBase { base: i64 },
    /// A parameter is out of its domain.
    BadParameter { name: &'static str, value: f64, expected: &'static str },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use MeshError::*;
        match self {
            NonFiniteCoordinate { vertex, axis, value } => {
                write!(f, "vertex {vertex}: coordinate {} is {value} (not finite)", axis_name(*axis))
            }
            CoordinateOutOfRange { vertex, axis, value } => write!(
                f,
                "vertex {vertex}: coordinate {} = {value:e} exceeds the supported magnitude {:e}",
                axis_name(*axis),
                crate::mesh::MAX_COORDINATE
            ),
            VertexIndexOutOfRange { triangle, corner, index, num_vertices } => write!(
                f,
                "triangle {triangle}, corner {corner}: vertex index {index} out of range (mesh has {num_vertices} vertices)"
            ),
            RepeatedVertex { triangle, vertex } => {
                write!(f, "triangle {triangle} uses vertex {vertex} twice")
            }
            ZeroArea { triangle } => write!(f, "triangle {triangle} has zero area (collinear corners)"),
            NonManifoldEdge { edge, triangles } => write!(
                f,
                "edge ({}, {}) is shared by more than two triangles ({}, {}, {})",
                edge[0], edge[1], triangles[0], triangles[1], triangles[2]
            ),
            OverlappingTriangles { edge, triangles } => write!(
                f,
                "triangles {} and {} overlap: both lie on the same side of their shared edge ({}, {})",
                triangles[0], triangles[1], edge[0], edge[1]
            ),
            DuplicateTriangle { triangles } => {
                write!(f, "triangles {} and {} have the same three vertices", triangles[0], triangles[1])
            }
            TriangleIndexOutOfRange { position, index, num_triangles } => write!(
                f,
                "entry {position}: triangle index {index} out of range (mesh has {num_triangles} triangles)"
            ),
            WrongLength { what, expected, got } => {
                write!(f, "{what}: expected {expected} entries, got {got}")
            }
            InconsistentEdgeMarker { triangle, edge, marker, other_triangle, other_marker } => write!(
                f,
                "triangle {triangle}, edge {edge}: marker {marker} differs from marker {other_marker} given for the same edge by triangle {other_triangle}"
            ),
            TooLarge { what, count } => {
                write!(f, "{what}: {count} exceeds the limit of 2147483647 (32-bit signed indices)")
            }
            BadIndexBase { base } => write!(f, "index base {base}: must be 0 or 1"),
            BadParameter { name, value, expected } => {
                write!(f, "parameter {name} = {value}: expected {expected}")
            }
        }
    }
}

fn axis_name(axis: usize) -> &'static str {
    if axis == 0 {
        "x"
    } else {
        "y"
    }
}

impl std::error::Error for MeshError {}
