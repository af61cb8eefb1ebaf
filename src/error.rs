//! Errors as values: every fault names the triangle, vertex or position it
//! concerns and what was wrong, so a caller far from the Rust can act on it.

use crate::limits::{MAX_COORDINATE, MAX_ENTITIES, MIN_EXTENT};
use std::fmt;

/// What went wrong in a call on a mesh. A call that returns an error has left
/// the mesh exactly as it was.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshError {
    /// A vertex coordinate is NaN or infinite.
    NonFiniteCoordinate { vertex: usize, axis: usize, value: f64 },
    /// A vertex coordinate lies beyond [`crate::limits::MAX_COORDINATE`] in magnitude.
    CoordinateOutOfRange { vertex: usize, axis: usize, value: f64 },
    /// A nonzero coordinate so much smaller than the largest one (a ratio
    /// beyond 2^342) that no scaling brings both into the CDT's range.
    CoordinateTooSmall { vertex: usize, axis: usize, value: f64, largest: f64 },
    /// The points span less than [`crate::limits::MIN_EXTENT`]: lengths that
    /// small cannot be measured in double precision.
    ExtentTooSmall { extent: f64 },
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
    /// Two triangles that share no edge cover a common area (two parts of
    /// the mesh over each other, or the triangles of a vertex turning around
    /// it twice).
    TrianglesOverlap { triangles: [usize; 2] },
    /// Two triangles have the same three vertices.
    DuplicateTriangle { triangles: [usize; 2] },
    /// A triangle index (in a mark list or similar) does not exist.
    TriangleIndexOutOfRange { position: usize, index: i64, num_triangles: usize },
    /// A vertex pair (entry `position` of a list) is not an edge of the mesh.
    EdgeNotFound { position: usize, edge: [u32; 2] },
    /// An array has the wrong number of entries.
    WrongLength { what: &'static str, expected: usize, got: usize },
    /// The two sides of an edge carry different non-zero markers.
    InconsistentEdgeMarker { triangle: usize, edge: usize, marker: i32, other_triangle: usize, other_marker: i32 },
    /// A size would pass the 2^31 - 1 limit of the C ABI's indices.
    TooLarge { what: &'static str, count: usize },
    /// A parameter is out of its domain.
    BadParameter { name: &'static str, value: f64, expected: &'static str },
    /// A thread count outside 1 to [`crate::limits::MAX_THREADS`].
    ThreadCount { value: i64 },
    /// A tetrahedron corner names a vertex that does not exist.
    TetVertexIndexOutOfRange { tetrahedron: usize, corner: usize, index: i64, num_vertices: usize },
    /// A tetrahedron uses the same vertex twice.
    TetRepeatedVertex { tetrahedron: usize, vertex: u32 },
    /// A tetrahedron's corners are coplanar (exact test).
    ZeroVolume { tetrahedron: usize },
    /// A triangular face is shared by more than two tetrahedra.
    NonManifoldFace { face: [u32; 3], tetrahedra: [usize; 3] },
    /// Two tetrahedra lie on the same side of their shared face.
    FoldedTetrahedra { face: [u32; 3], tetrahedra: [usize; 2] },
    /// Two tetrahedra have the same four vertices.
    DuplicateTetrahedron { tetrahedra: [usize; 2] },
    /// A tetrahedron index (in a mark list or similar) does not exist.
    TetrahedronIndexOutOfRange { position: usize, index: i64, num_tetrahedra: usize },
    /// A vertex triple (entry `position` of a list) is not a face of the mesh.
    FaceNotFound { position: usize, face: [u32; 3] },
    /// The two sides of a face carry different non-zero markers.
    InconsistentFaceMarker { tetrahedron: usize, face: usize, marker: i32, other_tetrahedron: usize, other_marker: i32 },
    /// A bound that correct code cannot reach was reached (a bug in lepp):
    /// `what` says which. The mesh is valid but may have changed.
    Internal { what: String },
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
                crate::limits::MAX_COORDINATE
            ),
            CoordinateTooSmall { vertex, axis, value, largest } => write!(
                f,
                "vertex {vertex}: coordinate {} = {value:e} is nonzero but more than 2^342 times smaller than the \
                 largest coordinate magnitude {largest:e}: round it to 0",
                axis_name(*axis)
            ),
            ThreadCount { value } => {
                write!(f, "the thread count must be 1 to {}, not {value}", crate::limits::MAX_THREADS)
            }
            Internal { what } => write!(f, "internal error (a bug in lepp, please report it): {what}"),
            ExtentTooSmall { extent } => write!(
                f,
                "the points span only {extent:e} (the largest of the coordinate ranges), below {:e}: squared \
                 lengths \
                 would underflow; scale the coordinates",
                crate::limits::MIN_EXTENT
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
            TrianglesOverlap { triangles } => write!(
                f,
                "triangles {} and {} overlap (they share no edge; exact test)",
                triangles[0], triangles[1]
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
            EdgeNotFound { position, edge } => {
                write!(f, "entry {position}: ({}, {}) is not an edge of the mesh", edge[0], edge[1])
            }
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
            BadParameter { name, value, expected } => {
                write!(f, "parameter {name} = {}: expected {expected}", short(*value))
            }
            TetVertexIndexOutOfRange { tetrahedron, corner, index, num_vertices } => write!(
                f,
                "tetrahedron {tetrahedron}, corner {corner}: vertex index {index} out of range (mesh has \
                 {num_vertices} vertices)"
            ),
            TetRepeatedVertex { tetrahedron, vertex } => {
                write!(f, "tetrahedron {tetrahedron} uses vertex {vertex} twice")
            }
            ZeroVolume { tetrahedron } => {
                write!(f, "tetrahedron {tetrahedron} has zero volume (coplanar corners)")
            }
            NonManifoldFace { face, tetrahedra } => write!(
                f,
                "face ({}, {}, {}) is shared by more than two tetrahedra ({}, {}, {})",
                face[0], face[1], face[2], tetrahedra[0], tetrahedra[1], tetrahedra[2]
            ),
            FoldedTetrahedra { face, tetrahedra } => write!(
                f,
                "tetrahedra {} and {} overlap: both lie on the same side of their shared face ({}, {}, {})",
                tetrahedra[0], tetrahedra[1], face[0], face[1], face[2]
            ),
            DuplicateTetrahedron { tetrahedra } => {
                write!(f, "tetrahedra {} and {} have the same four vertices", tetrahedra[0], tetrahedra[1])
            }
            TetrahedronIndexOutOfRange { position, index, num_tetrahedra } => write!(
                f,
                "entry {position}: tetrahedron index {index} out of range (mesh has {num_tetrahedra} tetrahedra)"
            ),
            FaceNotFound { position, face } => write!(
                f,
                "entry {position}: ({}, {}, {}) is not a face of the mesh",
                face[0], face[1], face[2]
            ),
            InconsistentFaceMarker { tetrahedron, face, marker, other_tetrahedron, other_marker } => write!(
                f,
                "tetrahedron {tetrahedron}, face {face}: marker {marker} differs from marker {other_marker} given \
                 for the same face by tetrahedron {other_tetrahedron}"
            ),
        }
    }
}

fn axis_name(axis: usize) -> &'static str {
    ["x", "y", "z"].get(axis).copied().unwrap_or("?")
}

impl std::error::Error for MeshError {}

/// A violated invariant found by a mesh's `verify` (a bug in lepp or a
/// mesh changed behind its back): what and where, in words.
#[derive(Clone, Debug, PartialEq)]
pub struct VerifyError(pub String);

impl std::fmt::Display for VerifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for VerifyError {}

/// What is wrong with a planar straight-line graph given to
/// [`crate::Mesh::from_pslg`]. Separate from [`MeshError`] so that code
/// matching every mesh fault (the C layer's status mapping) is not disturbed;
/// faults of the point array itself (non-finite, out of range) come as
/// `Mesh(..)` naming the point as a vertex.
#[derive(Clone, Debug, PartialEq)]
pub enum PslgError {
    /// A fault of the point array, reported as for mesh vertices.
    Mesh(MeshError),
    /// Two points have the same coordinates.
    DuplicatePoint { first: usize, second: usize },
    /// A segment names a point that does not exist.
    SegmentIndexOutOfRange { segment: usize, end: usize, index: i64, num_points: usize },
    /// A segment joins a point to itself.
    ZeroLengthSegment { segment: usize, point: usize },
    /// Two segments cross at a point interior to both.
    CrossingSegments { segments: [usize; 2] },
    /// Two segments are collinear and share more than a point (or repeat each other).
    OverlappingSegments { segments: [usize; 2] },
    /// A point lies in the interior of a segment it is not an endpoint of.
    SegmentThroughPoint { segment: usize, point: usize },
    /// A coordinate of a hole or region point is NaN or infinite.
    NonFiniteSeed { what: &'static str, index: usize, axis: usize, value: f64 },
    /// A coordinate of a hole or region point exceeds [`crate::limits::MAX_COORDINATE`].
    SeedOutOfRange { what: &'static str, index: usize, axis: usize, value: f64 },
    /// A region's area bound is NaN.
    BadRegionArea { region: usize },
    /// Fewer than three points, or all points on one line.
    DegenerateInput { num_points: usize },
    /// The segments enclose no area: removing the exterior removed every triangle.
    UnboundedDomain,
    /// The holes removed every triangle.
    EmptyDomain,
    /// A hole or region point lies outside the domain (outside the convex
    /// hull, in the exterior, or in a hole).
    SeedOutsideDomain { what: &'static str, index: usize },
    /// A hole or region point lies on a segment or on a point, so the side it
    /// selects is ambiguous.
    SeedOnBoundary { what: &'static str, index: usize },
    /// The triangulator (spade) refused the input.
    Triangulation { message: String },
}

impl fmt::Display for PslgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use PslgError::*;
        match self {
            Mesh(e) => write!(f, "{}", e.to_string().replacen("vertex", "point", 1)),
            DuplicatePoint { first, second } => write!(f, "points {first} and {second} have the same coordinates"),
            SegmentIndexOutOfRange { segment, end, index, num_points } => write!(
                f,
                "segment {segment}, end {end}: point index {index} out of range (the PSLG has {num_points} points)"
            ),
            ZeroLengthSegment { segment, point } => {
                write!(f, "segment {segment} has zero length (both ends are point {point})")
            }
            CrossingSegments { segments } => write!(f, "segments {} and {} cross", segments[0], segments[1]),
            OverlappingSegments { segments } => {
                write!(f, "segments {} and {} overlap (collinear, sharing more than a point)", segments[0], segments[1])
            }
            SegmentThroughPoint { segment, point } => {
                write!(f, "segment {segment} passes through point {point} (split the segment there)")
            }
            NonFiniteSeed { what, index, axis, value } => {
                write!(f, "{what} point {index}: coordinate {} is {value} (not finite)", axis_name(*axis))
            }
            SeedOutOfRange { what, index, axis, value } => write!(
                f,
                "{what} point {index}: coordinate {} = {value:e} exceeds the supported magnitude {:e}",
                axis_name(*axis),
                crate::limits::MAX_COORDINATE
            ),
            BadRegionArea { region } => write!(f, "region {region}: the area bound is NaN"),
            DegenerateInput { num_points } => {
                write!(f, "nothing to triangulate: {num_points} points, fewer than three or all on one line")
            }
            UnboundedDomain => write!(
                f,
                "the segments enclose no area (unbounded domain): close the outer boundary or mesh the convex hull"
            ),
            EmptyDomain => write!(f, "the holes remove every triangle: the domain is empty"),
            SeedOutsideDomain { what, index } => write!(f, "{what} point {index} lies outside the domain"),
            SeedOnBoundary { what, index } => {
                write!(f, "{what} point {index} lies on a segment or a point, so the side it selects is ambiguous")
            }
            Triangulation { message } => write!(f, "constrained Delaunay triangulation failed: {message}"),
        }
    }
}

impl std::error::Error for PslgError {}

impl From<MeshError> for PslgError {
    fn from(e: MeshError) -> PslgError {
        PslgError::Mesh(e)
    }
}

/// A number as people write it: plain in the usual range, with an exponent
/// far from 1 (`{}` alone prints 1e-300 with 300 digits).
/// Refuses parameter `name` when `bad`: the core checks every parameter
/// itself (the one door), so the C ABI and the Python package accept and
/// refuse the same values with the same message.
/// The checks every mesh kind makes of its caller's points: the count
/// within the index limit, every coordinate finite and at most
/// [`MAX_COORDINATE`] in magnitude, and a span of at least [`MIN_EXTENT`]
/// (lengths are measured in floating point; below it their squares
/// underflow, so an input that small is refused rather than mis-measured).
pub(crate) fn check_points<const D: usize>(points: &[[f64; D]]) -> Result<(), MeshError> {
    if points.len() > MAX_ENTITIES {
        return Err(MeshError::TooLarge { what: "number of vertices", count: points.len() });
    }
    let (mut lo, mut hi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
    for (v, p) in points.iter().enumerate() {
        for (axis, &value) in p.iter().enumerate() {
            if !value.is_finite() {
                return Err(MeshError::NonFiniteCoordinate { vertex: v, axis, value });
            }
            if value.abs() > MAX_COORDINATE {
                return Err(MeshError::CoordinateOutOfRange { vertex: v, axis, value });
            }
            lo[axis] = lo[axis].min(value);
            hi[axis] = hi[axis].max(value);
        }
    }
    let extent = (0..D).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    if extent > 0.0 && extent < MIN_EXTENT {
        return Err(MeshError::ExtentTooSmall { extent });
    }
    Ok(())
}

pub(crate) fn check_parameter(
    bad: bool,
    name: &'static str,
    value: f64,
    expected: &'static str,
) -> Result<(), MeshError> {
    if bad {
        return Err(MeshError::BadParameter { name, value, expected });
    }
    Ok(())
}

fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Far from 1, parameters print with an exponent: a 1e-300 radius once
    /// printed 300 digits and pushed the "expected" part out of a C buffer.
    #[test]
    fn parameters_print_short() {
        let e = |value| MeshError::BadParameter { name: "radius", value, expected: "a number >= 0" }.to_string();
        assert_eq!(e(-1e-300), "parameter radius = -1e-300: expected a number >= 0");
        assert_eq!(e(-2.5), "parameter radius = -2.5: expected a number >= 0");
        assert_eq!(e(f64::NAN), "parameter radius = NaN: expected a number >= 0");
        assert_eq!(e(-1e200), "parameter radius = -1e200: expected a number >= 0");
    }
}
