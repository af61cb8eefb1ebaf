//! The opaque handle and the checks every export makes before using one.

use crate::buffer::output;
use crate::errors::{fail, Res};
use crate::status::LeppStatus;
use crate::types::lepp_index_t;
use lepp_core::mesh::{Mesh, NONE};
use lepp_core::partition::Interface;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// An opaque triangle mesh with its index base, pending marks, parent records
/// and last error message. Create it with `lepp_mesh_from_triangles()` or
/// `lepp_mesh_clone()`, release it with `lepp_mesh_free()`.
pub struct LeppMesh {
    pub(crate) mesh: Mesh,
    pub(crate) base: i32,
    pub(crate) error: Mutex<String>,
    pub(crate) poisoned: AtomicBool,
    /// What creation changed or ignored of the caller's input.
    pub(crate) input: InputReport,
    /// Set when the mesh is a part of a partitioned mesh
    /// (`lepp_mesh_set_partition()`).
    pub(crate) partition: Option<Interface>,
}

/// What creating the handle did with the caller's input, for the caller to
/// ask: triangles given clockwise (stored with corners 1 and 2 swapped) and
/// PSLG hole points outside the domain that were ignored (0-based).
#[derive(Clone, Default)]
pub(crate) struct InputReport {
    pub(crate) flipped: Vec<u32>,
    pub(crate) exterior_holes: Vec<u32>,
}

impl LeppMesh {
    pub(crate) fn new(mesh: Mesh, base: i32) -> Box<LeppMesh> {
        LeppMesh::reporting(mesh, base, InputReport::default())
    }

    pub(crate) fn reporting(mesh: Mesh, base: i32, input: InputReport) -> Box<LeppMesh> {
        let (error, poisoned) = (Mutex::new(String::new()), AtomicBool::new(false));
        Box::new(LeppMesh { mesh, base, error, poisoned, input, partition: None })
    }

    pub(crate) fn set_error(&self, message: String) {
        *self.error.lock().unwrap_or_else(|e| e.into_inner()) = message;
    }

    /// Copies `list` (0-based) into the caller's `capacity` indices at `out`,
    /// in the handle's base.
    ///
    /// # Safety
    /// As [`output`].
    pub(crate) unsafe fn copy_indices(
        &self,
        list: &[u32],
        out: *mut lepp_index_t,
        capacity: usize,
        arg: &str,
        what: &str,
    ) -> Res<()> {
        let dst = output(out, capacity, list.len(), 1, arg, what)?;
        for (d, &i) in dst.iter_mut().zip(list) {
            d.write(self.user(i));
        }
        Ok(())
    }

    /// A 0-based internal index as the caller numbers it.
    #[inline]
    pub(crate) fn user(&self, i: u32) -> lepp_index_t {
        if i == NONE {
            -1
        } else {
            i as i32 + self.base
        }
    }
}

/// The handle behind `p` for reading.
///
/// # Safety
/// `p` is NULL or a live handle not being modified by another thread.
pub(crate) unsafe fn handle<'a>(p: *const LeppMesh) -> Res<&'a LeppMesh> {
    let Some(h) = p.as_ref() else {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "mesh is NULL");
    };
    if h.poisoned.load(Ordering::SeqCst) {
        return fail(LeppStatus::LEPP_ERR_INTERNAL, "the handle is poisoned by an earlier internal error; free it");
    }
    Ok(h)
}

/// The handle behind `p` for writing.
///
/// # Safety
/// `p` is NULL or a live handle used by no other thread.
pub(crate) unsafe fn handle_mut<'a>(p: *mut LeppMesh) -> Res<&'a mut LeppMesh> {
    handle(p)?;
    Ok(&mut *p)
}

/// The handle behind `p` for a change of its topology on its own (refine,
/// coarsen): refused for a part of a partitioned mesh, whose neighbours
/// would not learn of the change.
///
/// # Safety
/// As [`handle_mut`].
pub(crate) unsafe fn handle_whole<'a>(p: *mut LeppMesh) -> Res<&'a mut LeppMesh> {
    let h = handle_mut(p)?;
    if let Some(part) = &h.partition {
        return fail(
            LeppStatus::LEPP_ERR_INVALID_ARGUMENT,
            format!(
                "the mesh is part {} of a partitioned mesh: refine it with lepp_part_begin() and its rounds \
                 (or lepp_mpi_refine()); lepp_mesh_clear_partition() first to change it alone",
                part.rank()
            ),
        );
    }
    Ok(h)
}
