//! The status codes: the `LeppStatus` enum and THE table of their
//! descriptions, which `lepp_status_str` (status_str.rs) reads and a test
//! holds against the C header and the Fortran module.

use std::ffi::{c_int, CStr};

/// What a call did. Values are part of the ABI and are never renumbered; new
/// codes are only ever appended. `lepp_status_str()` names each one.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeppStatus {
    /// Success.
    LEPP_OK = 0,
    /// A required pointer argument is NULL.
    LEPP_ERR_NULL_ARGUMENT = 1,
    /// An argument is outside its domain (NaN parameter, wrong count,
    /// misaligned pointer, `size` field not set), or a `LeppMesh` pointer is
    /// not a live handle (freed, or never made by lepp; see `LeppMesh`).
    LEPP_ERR_INVALID_ARGUMENT = 2,
    /// The index base is neither 0 nor 1.
    LEPP_ERR_BAD_INDEX_BASE = 3,
    /// An output buffer's `capacity` is smaller than needed; nothing was written.
    LEPP_ERR_BUFFER_TOO_SMALL = 4,
    /// A vertex or triangle index does not exist (negative, or past the end).
    LEPP_ERR_INDEX_OUT_OF_RANGE = 5,
    /// A coordinate is NaN or infinite.
    LEPP_ERR_NON_FINITE = 6,
    /// A coordinate's magnitude exceeds 1e150, or all points lie within a
    /// span below 1e-140 (squared lengths would underflow), or a PSLG point has
    /// a nonzero coordinate more than 2^342 times smaller than the largest.
    LEPP_ERR_COORDINATE_RANGE = 7,
    /// A triangle uses the same vertex twice.
    LEPP_ERR_REPEATED_VERTEX = 8,
    /// A triangle has zero area (collinear corners, exact test).
    LEPP_ERR_DEGENERATE_TRIANGLE = 9,
    /// An edge is shared by more than two triangles.
    LEPP_ERR_NON_MANIFOLD = 10,
    /// Two triangles lie on the same side of their shared edge.
    LEPP_ERR_OVERLAP = 11,
    /// Two triangles have the same three vertices.
    LEPP_ERR_DUPLICATE = 12,
    /// The two sides of an edge were given different non-zero edge markers.
    LEPP_ERR_INCONSISTENT_MARKER = 13,
    /// A count exceeds 2147483647, the limit of 32-bit indices.
    LEPP_ERR_TOO_LARGE = 14,
    /// The mark callback returned a negative value; nothing was marked.
    LEPP_ERR_CALLBACK = 15,
    /// A bug in lepp: a panic was caught at the boundary, a loop passed a
    /// bound that exact predicates cannot reach (Lawson's flips; the mesh is
    /// valid but may have changed), or `lepp_mesh_verify()` found a broken
    /// invariant. After a caught panic or a passed bound the handle is
    /// poisoned: every further call on it returns `LEPP_ERR_INTERNAL`, except
    /// `lepp_mesh_free()`, `lepp_mesh_last_error()` and the count functions.
    LEPP_ERR_INTERNAL = 16,
    /// Two PSLG points have the same coordinates (the message names both).
    LEPP_ERR_DUPLICATE_POINT = 17,
    /// A PSLG segment joins a point to itself.
    LEPP_ERR_ZERO_LENGTH_SEGMENT = 18,
    /// Two PSLG segments cross at a point interior to both.
    LEPP_ERR_SEGMENTS_CROSS = 19,
    /// Two PSLG segments are collinear and share more than a point (or repeat).
    LEPP_ERR_SEGMENTS_OVERLAP = 20,
    /// A PSLG point lies inside a segment it is not an endpoint of.
    LEPP_ERR_SEGMENT_THROUGH_POINT = 21,
    /// The segments enclose no area (removing the exterior removed everything).
    LEPP_ERR_UNBOUNDED_DOMAIN = 22,
    /// Nothing is left to mesh: the holes remove every triangle, or there are
    /// fewer than three points, or all points lie on one line.
    LEPP_ERR_EMPTY_DOMAIN = 23,
    /// A hole or region point lies outside the domain (outside the convex
    /// hull, in the exterior, or in a hole).
    LEPP_ERR_SEED_OUTSIDE_DOMAIN = 24,
    /// A hole or region point lies on a segment or a point, so the side it
    /// selects is ambiguous.
    LEPP_ERR_SEED_ON_BOUNDARY = 25,
    /// A file could not be created or written (`lepp_mesh_write()`); the
    /// message has the path and the system's reason. Since 0.3.0.
    LEPP_ERR_IO = 26,
    /// A partition is wrong, or disagrees with a neighbour's: a shared edge
    /// that is not a boundary edge, a repeated global id, a split reported
    /// for an edge not shared with that rank, a mesh changed outside the
    /// partitioned refinement (the message names the vertex, edge, global
    /// id or rank). Since 0.4.0.
    LEPP_ERR_PARTITION = 27,
}

impl LeppStatus {
    /// Every status with its description, in code order: entry `i` has code
    /// `i` (checked at compile time), so a code is its own index.
    pub(crate) const ALL: [(LeppStatus, &'static CStr); 28] = {
        use LeppStatus::*;
        [
            (LEPP_OK, c"success"),
            (LEPP_ERR_NULL_ARGUMENT, c"a required pointer argument is NULL"),
            (LEPP_ERR_INVALID_ARGUMENT, c"invalid argument"),
            (LEPP_ERR_BAD_INDEX_BASE, c"the index base must be 0 or 1"),
            (LEPP_ERR_BUFFER_TOO_SMALL, c"output buffer too small"),
            (LEPP_ERR_INDEX_OUT_OF_RANGE, c"index out of range"),
            (LEPP_ERR_NON_FINITE, c"coordinate is NaN or infinite"),
            (
                LEPP_ERR_COORDINATE_RANGE,
                c"coordinate magnitude exceeds 1e150, or the points span less than 1e-140, \
                  or a PSLG coordinate is more than 2^342 times smaller than the largest",
            ),
            (LEPP_ERR_REPEATED_VERTEX, c"a triangle uses the same vertex twice"),
            (LEPP_ERR_DEGENERATE_TRIANGLE, c"a triangle has zero area"),
            (LEPP_ERR_NON_MANIFOLD, c"an edge is shared by more than two triangles"),
            (LEPP_ERR_OVERLAP, c"two triangles overlap across a shared edge"),
            (LEPP_ERR_DUPLICATE, c"two triangles have the same three vertices"),
            (LEPP_ERR_INCONSISTENT_MARKER, c"the two sides of an edge carry different markers"),
            (LEPP_ERR_TOO_LARGE, c"count exceeds the 32-bit index limit"),
            (LEPP_ERR_CALLBACK, c"the mark callback aborted the call"),
            (LEPP_ERR_INTERNAL, c"internal error (a bug in lepp)"),
            (LEPP_ERR_DUPLICATE_POINT, c"two PSLG points have the same coordinates"),
            (LEPP_ERR_ZERO_LENGTH_SEGMENT, c"a PSLG segment has zero length"),
            (LEPP_ERR_SEGMENTS_CROSS, c"two PSLG segments cross"),
            (LEPP_ERR_SEGMENTS_OVERLAP, c"two PSLG segments overlap"),
            (LEPP_ERR_SEGMENT_THROUGH_POINT, c"a PSLG segment passes through a point"),
            (LEPP_ERR_UNBOUNDED_DOMAIN, c"the PSLG segments enclose no area"),
            (LEPP_ERR_EMPTY_DOMAIN, c"the PSLG domain is empty"),
            (LEPP_ERR_SEED_OUTSIDE_DOMAIN, c"a hole or region point lies outside the domain"),
            (LEPP_ERR_SEED_ON_BOUNDARY, c"a hole or region point lies on a segment or a point"),
            (LEPP_ERR_IO, c"a file could not be created or written"),
            (LEPP_ERR_PARTITION, c"a partition is wrong or disagrees with a neighbour's"),
        ]
    };

    /// The description of code `code`, if there is such a status.
    pub(crate) fn text_of(code: c_int) -> Option<&'static CStr> {
        let (_, text) = LeppStatus::ALL.get(usize::try_from(code).ok()?)?;
        Some(text)
    }
}

// A code is its own index in the table (so appending a status means appending
// its entry, and the lookup needs no search).
const _: () = {
    let mut i = 0;
    while i < LeppStatus::ALL.len() {
        assert!(LeppStatus::ALL[i].0 as usize == i, "LeppStatus::ALL is not in code order");
        i += 1;
    }
};

#[cfg(test)]
mod tests {
    use super::*;

    /// `name = value` of the enumerators in `text` whose lines start with
    /// `prefix` (after indentation), as lepp.h and lepp.f90 write them.
    fn enumerators(text: &str, prefix: &str) -> Vec<(String, i32)> {
        text.lines()
            .filter_map(|l| l.trim().strip_prefix(prefix))
            .filter_map(|l| {
                let (name, value) = l.split_once('=')?;
                let name = name.trim();
                let value = value.trim().trim_end_matches(',').parse().ok()?;
                (name == "LEPP_OK" || name.starts_with("LEPP_ERR_")).then(|| (name.to_string(), value))
            })
            .collect()
    }

    fn table() -> Vec<(String, i32)> {
        LeppStatus::ALL.iter().map(|(s, _)| (format!("{s:?}"), *s as i32)).collect()
    }

    /// The one table against the two other spellings of the codes: the
    /// generated C enum (so against the Rust enum) and the hand-written
    /// Fortran one.
    #[test]
    fn table_matches_the_c_and_fortran_enums() {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../include/");
        let h = std::fs::read_to_string(format!("{root}lepp.h")).unwrap();
        let f90 = std::fs::read_to_string(format!("{root}lepp.f90")).unwrap();
        assert_eq!(enumerators(&h, ""), table(), "include/lepp.h");
        assert_eq!(enumerators(&f90, "enumerator ::"), table(), "include/lepp.f90");
    }

    #[test]
    fn every_code_has_its_own_text() {
        let texts: Vec<&CStr> = (0..LeppStatus::ALL.len() as c_int).map(|s| LeppStatus::text_of(s).unwrap()).collect();
        for (i, t) in texts.iter().enumerate() {
            assert!(!texts[..i].contains(t), "{t:?} twice");
        }
        assert_eq!(LeppStatus::text_of(LeppStatus::ALL.len() as c_int), None);
        assert_eq!(LeppStatus::text_of(-1), None);
    }
}
