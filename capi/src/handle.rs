//! The opaque handle and the checks every export makes before using one.

use crate::buffer::output;
use crate::errors::{fail, Res};
use crate::status::LeppStatus;
use crate::types::lepp_index_t;
use lepp_core::mesh::{Mesh, NONE};
use lepp_core::partition::Interface;
use lepp_core::TetMesh;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// An opaque triangle mesh with its index base, pending marks, parent records
/// and last error message. Create it with `lepp_mesh_from_triangles()` or
/// `lepp_mesh_clone()`, release it with `lepp_mesh_free()`.
///
/// A handle begins with a tag that lepp checks before every use, so that a
/// pointer lepp did not make is refused rather than followed: a misaligned
/// pointer (refused before anything is read), one into the first page of
/// memory (NULL plus an offset), or one whose first 8 bytes are not the tag of
/// a live handle (a pointer to some other object; a freed handle, whose tag
/// `lepp_mesh_free()` overwrites, as long as the memory has not been reused
/// for another handle). A function that returns a status then returns
/// `LEPP_ERR_INVALID_ARGUMENT` with the message "... is not a lepp mesh
/// handle (...)" on the calling thread (`lepp_mesh_last_error(NULL, ...)`);
/// the count functions return what they return for NULL, and
/// `lepp_mesh_free()` frees nothing. This is a diagnosis, not a licence: a
/// pointer to fewer than 8 readable bytes can still crash, and using a freed
/// handle is undefined behaviour.
pub struct LeppMesh {
    /// No fields: the handle is a [`Handle`], reached only through [`checked`].
    _opaque: [u8; 0],
}

/// The tag of a live triangle mesh handle: "LEPPMESH" in ASCII.
const LIVE: u64 = u64::from_be_bytes(*b"LEPPMESH");
/// The tag of a live tetrahedral mesh handle: "LEPPTETS".
const LIVE_TETS: u64 = u64::from_be_bytes(*b"LEPPTETS");
/// What freeing leaves in the tag: "leppfree".
const FREED: u64 = u64::from_be_bytes(*b"leppfree");
/// No allocation lies in the first page (it is never mapped): a pointer
/// below is NULL plus an offset.
const FIRST_PAGE: usize = 4096;

/// What every handle begins with, whatever its mesh kind: the tag, the
/// index base, the last error message and the poison flag. The panic
/// boundary and the error messages need only this.
#[repr(C)]
pub(crate) struct Header {
    tag: u64,
    pub(crate) base: i32,
    pub(crate) error: Mutex<String>,
    pub(crate) poisoned: AtomicBool,
}

impl Header {
    fn new(tag: u64, base: i32) -> Header {
        Header { tag, base, error: Mutex::new(String::new()), poisoned: AtomicBool::new(false) }
    }

    pub(crate) fn set_error(&self, message: String) {
        *self.error.lock().unwrap_or_else(|e| e.into_inner()) = message;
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

/// An opaque C type (`LeppMesh`, `LeppTetMesh`) and the handle behind it,
/// which is `#[repr(C)]` and begins with a [`Header`] of tag `LIVE`.
pub(crate) trait Opaque {
    const LIVE: u64;
    /// What the handle is, for messages: "a lepp mesh handle".
    const WHAT: &'static str;
    type Handle;
}

impl Opaque for LeppMesh {
    const LIVE: u64 = LIVE;
    const WHAT: &'static str = "a lepp mesh handle";
    type Handle = Handle;
}

/// What a `LeppMesh *` points to. `#[repr(C)]` so that the header (its tag
/// first, the bytes of a foreign object most likely to be readable) comes
/// first.
#[repr(C)]
pub(crate) struct Handle {
    head: Header,
    pub(crate) mesh: Mesh,
    /// What creation changed or ignored of the caller's input.
    pub(crate) input: InputReport,
    /// Set when the mesh is a part of a partitioned mesh
    /// (`lepp_mesh_set_partition()`).
    pub(crate) partition: Option<Interface>,
}

impl std::ops::Deref for Handle {
    type Target = Header;
    fn deref(&self) -> &Header {
        &self.head
    }
}

impl std::ops::DerefMut for Handle {
    fn deref_mut(&mut self) -> &mut Header {
        &mut self.head
    }
}

/// An opaque tetrahedral mesh with its index base, pending marks, parent
/// records and last error message. Create it with
/// `lepp_tetmesh_from_tetrahedra()` or `lepp_tetmesh_clone()`, release it
/// with `lepp_tetmesh_free()`. Its pointer is checked as a `LeppMesh`'s is
/// (a tag first), and one kind is refused where the other is expected.
pub struct LeppTetMesh {
    _opaque: [u8; 0],
}

impl Opaque for LeppTetMesh {
    const LIVE: u64 = LIVE_TETS;
    const WHAT: &'static str = "a lepp tetrahedral mesh handle";
    type Handle = TetHandle;
}

/// What a `LeppTetMesh *` points to: the header first, as for [`Handle`].
#[repr(C)]
pub(crate) struct TetHandle {
    head: Header,
    pub(crate) mesh: TetMesh,
    /// Input tetrahedra given negatively oriented (0-based, increasing).
    pub(crate) reoriented: Vec<u32>,
}

impl TetHandle {
    pub(crate) fn new(mesh: TetMesh, base: i32, reoriented: Vec<u32>) -> Box<TetHandle> {
        Box::new(TetHandle { head: Header::new(LIVE_TETS, base), mesh, reoriented })
    }

    /// The handle for the caller, who releases it with `lepp_tetmesh_free()`.
    pub(crate) fn into_raw(self: Box<TetHandle>) -> *mut LeppTetMesh {
        Box::into_raw(self).cast()
    }
}

impl std::ops::Deref for TetHandle {
    type Target = Header;
    fn deref(&self) -> &Header {
        &self.head
    }
}

/// What creating the handle did with the caller's input, for the caller to
/// ask: triangles given clockwise (stored with corners 1 and 2 swapped) and
/// PSLG hole points outside the domain that were ignored (0-based).
#[derive(Clone, Default)]
pub(crate) struct InputReport {
    pub(crate) flipped: Vec<u32>,
    pub(crate) exterior_holes: Vec<u32>,
}

impl Handle {
    pub(crate) fn new(mesh: Mesh, base: i32) -> Box<Handle> {
        Handle::reporting(mesh, base, InputReport::default())
    }

    pub(crate) fn reporting(mesh: Mesh, base: i32, input: InputReport) -> Box<Handle> {
        Box::new(Handle { head: Header::new(LIVE, base), mesh, input, partition: None })
    }

    /// The handle for the caller, who releases it with `lepp_mesh_free()`.
    pub(crate) fn into_raw(self: Box<Handle>) -> *mut LeppMesh {
        Box::into_raw(self).cast()
    }
}

impl Header {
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
}

/// The handle behind `p`, poisoned or not: `None` for NULL; a failure
/// (`LEPP_ERR_INVALID_ARGUMENT`) for a pointer that is no live handle of its
/// kind (see [`LeppMesh`]). Every way from an opaque pointer to its handle
/// (`live`, `handle`, `handle_mut`, `free`) passes this check first.
///
/// # Safety
/// `p` is NULL, a live handle, or a pointer the caller should not have
/// passed that is aligned, past the first page and to 8 readable bytes (what
/// this can refuse; anything else is the caller's undefined behaviour).
pub(crate) unsafe fn checked<'a, P: Opaque>(p: *const P) -> Res<Option<&'a P::Handle>> {
    let h = p.cast::<Header>();
    if h.is_null() {
        return Ok(None);
    }
    let why = if !h.is_aligned() {
        "misaligned"
    } else if (h as usize) < FIRST_PAGE {
        "an address in the first page: NULL plus an offset"
    } else {
        // Only the tag is read: a foreign object need not be a whole handle.
        match std::ptr::addr_of!((*h).tag).read() {
            tag if tag == P::LIVE => return Ok(Some(&*p.cast::<P::Handle>())),
            LIVE => "a triangle mesh handle, for the lepp_mesh_* functions",
            LIVE_TETS => "a tetrahedral mesh handle, for the lepp_tetmesh_* functions",
            _ => "freed, or never made by lepp",
        }
    };
    fail(LeppStatus::LEPP_ERR_INVALID_ARGUMENT, format!("mesh {p:p} is not {} ({why})", P::WHAT))
}

/// No handle: the failures of a call without one are kept on the thread.
pub(crate) const NO_MESH: *const LeppMesh = std::ptr::null();

/// The header of the handle behind `p` if it is a live one of its kind.
///
/// # Safety
/// As [`checked`].
pub(crate) unsafe fn header<'a, P: Opaque>(p: *const P) -> Option<&'a Header> {
    checked(p).ok().flatten().map(|_| &*p.cast::<Header>())
}

/// The handle behind `p` if it is one, poisoned or not (for the functions
/// that answer NULL with a default).
///
/// # Safety
/// As [`checked`].
pub(crate) unsafe fn live<'a, P: Opaque>(p: *const P) -> Option<&'a P::Handle> {
    checked(p).ok().flatten()
}

/// The handle behind `p` for reading.
///
/// # Safety
/// As [`checked`], and a handle is not being modified by another thread.
pub(crate) unsafe fn handle<'a, P: Opaque>(p: *const P) -> Res<&'a P::Handle> {
    let Some(h) = checked(p)? else {
        return fail(LeppStatus::LEPP_ERR_NULL_ARGUMENT, "mesh is NULL");
    };
    if (*p.cast::<Header>()).poisoned.load(Ordering::SeqCst) {
        return fail(LeppStatus::LEPP_ERR_INTERNAL, "the handle is poisoned by an earlier internal error; free it");
    }
    Ok(h)
}

/// The handle behind `p` for writing.
///
/// # Safety
/// As [`checked`], and a handle is used by no other thread.
pub(crate) unsafe fn handle_mut<'a, P: Opaque>(p: *mut P) -> Res<&'a mut P::Handle> {
    handle(p)?;
    Ok(&mut *p.cast::<P::Handle>())
}

/// The handle behind `p` for a change of its topology on its own (refine,
/// coarsen): refused for a part of a partitioned mesh, whose neighbours
/// would not learn of the change.
///
/// # Safety
/// As [`handle_mut`].
pub(crate) unsafe fn handle_whole<'a>(p: *mut LeppMesh) -> Res<&'a mut Handle> {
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

/// Releases the handle behind `p`, marking it dead first; NULL and pointers
/// that are no live handle are left alone.
///
/// # Safety
/// As [`checked`], and a handle is used by no other thread, now or later.
pub(crate) unsafe fn free<P: Opaque>(p: *mut P) {
    if live(p).is_some() {
        // The tag is the handle's first word. Volatile: a store just before
        // the memory is released is otherwise dead to the compiler.
        std::ptr::write_volatile(p.cast::<u64>(), FREED);
        drop(Box::from_raw(p.cast::<P::Handle>()));
    }
}
