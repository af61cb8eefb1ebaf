//! The invariant check of a mesh (`lepp_mesh_verify`).

use crate::boundary::ffi_boundary;
use crate::errors::Fail;
use crate::handle::{handle, LeppMesh};
use crate::status::LeppStatus;

/// Checks every invariant of the mesh (indices, counter-clockwise orientation,
/// neighbour symmetry, at most two triangles per edge, markers equal on both
/// sides of an edge, parent records; for a part of a partitioned mesh also
/// one distinct global id per vertex and every shared edge on the boundary).
/// `LEPP_OK`, or `LEPP_ERR_INTERNAL` with the broken invariant in the
/// message: that would be a bug in lepp. O(n).
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_verify(mesh: *const LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_mesh_verify", mesh, {
        let h = handle(mesh)?;
        let internal = |message: String| Fail { status: LeppStatus::LEPP_ERR_INTERNAL, message, poison: false };
        h.mesh.verify().map_err(|e| internal(e.to_string()))?;
        match &h.partition {
            Some(part) => part.verify(&h.mesh).map_err(|e| internal(format!("the partition: {e}"))),
            None => Ok(()),
        }
    })
}
