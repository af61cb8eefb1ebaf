//! The panic boundary every export runs in, the message of the last failure
//! (on the handle, or on the thread without one), and poisoning.

use super::handle::LeppMesh;
use super::status::LeppStatus;
use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::Ordering;

/// A failed call: its status and what to tell the caller.
#[derive(Debug)]
pub(super) struct Fail {
    pub(super) status: LeppStatus,
    pub(super) message: String,
}

pub(super) type Res<T> = Result<T, Fail>;

pub(super) fn fail<T>(status: LeppStatus, message: impl Into<String>) -> Res<T> {
    Err(Fail { status, message: message.into() })
}

thread_local! {
    /// The last failure on this thread of a call that had no handle to keep it.
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Records `message` on the handle, or on the thread when there is none.
///
/// # Safety
/// `handle` is NULL or a live handle.
unsafe fn record(handle: *const LeppMesh, message: String) {
    match handle.as_ref() {
        Some(h) => h.set_error(message),
        None => LAST_ERROR.with(|e| *e.borrow_mut() = message),
    }
}

/// Turns a failure into its status, recording the message.
///
/// # Safety
/// `handle` is NULL or a live handle.
unsafe fn failed(name: &str, handle: *const LeppMesh, f: Fail) -> LeppStatus {
    record(handle, format!("{name}: {}", f.message));
    f.status
}

/// After a caught panic: poison the handle, record what happened.
///
/// # Safety
/// `handle` is NULL or a live handle.
unsafe fn panicked(name: &str, handle: *const LeppMesh, payload: Box<dyn std::any::Any + Send>) -> LeppStatus {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into());
    if let Some(h) = handle.as_ref() {
        h.poisoned.store(true, Ordering::SeqCst);
    }
    record(
        handle,
        format!("{name}: internal error (a bug in lepp, please report it): panic: {what}; the handle is poisoned"),
    );
    LeppStatus::LEPP_ERR_INTERNAL
}

/// Runs `body`, the body of an exported function returning a status: a
/// failure is recorded on `handle` (NULL: on the thread) and its status
/// returned; a panic poisons the handle and returns `LEPP_ERR_INTERNAL`.
///
/// # Safety
/// `handle` is NULL or a live handle.
pub(super) unsafe fn guard_status(name: &str, handle: *const LeppMesh, body: impl FnOnce() -> Res<()>) -> LeppStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => LeppStatus::LEPP_OK,
        Ok(Err(f)) => failed(name, handle, f),
        Err(payload) => panicked(name, handle, payload),
    }
}

/// Runs `body`, the body of an exported function returning a plain value; a
/// panic returns `default`.
pub(super) fn guard_value<T>(default: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(default)
}

/// Runs the body of an exported function so that no panic leaves it.
///
/// * `ffi_boundary!(status "name", handle, { body })`: the body returns
///   `Res<()>`; see [`guard_status`]. `handle` is a `*const` or `*mut
///   LeppMesh`, or NULL.
/// * `ffi_boundary!(value default, { body })`: for functions that return a
///   plain value; see [`guard_value`].
///
/// The body is a closure's: `return` leaves the body. The expansion names
/// `super::boundary`, as its users are the export modules, siblings of this
/// one (`$crate` would break in the fuzz target, which includes the crate as
/// a module).
macro_rules! ffi_boundary {
    (status $name:literal, $handle:expr, $body:block) => {
        super::boundary::guard_status($name, $handle, || $body)
    };
    (value $default:expr, $body:block) => {
        super::boundary::guard_value($default, || $body)
    };
}
pub(super) use ffi_boundary;

/// The message of the last failed call on `mesh` (with `mesh` NULL: of the last
/// failed call on this thread that had no handle to keep it, such as
/// `lepp_mesh_from_triangles()` or any call given a NULL mesh). Returns its
/// length in bytes (0 if no call has failed) and, when `capacity > 0`, copies a
/// NUL-terminated prefix of at most `capacity - 1` bytes into `buf`. Successful
/// calls leave the message alone (like `errno`): read it right after a failure.
/// The message names the function, the offending index (in the handle's base)
/// and value, e.g. "lepp_mesh_mark: entry 2: triangle index 9 out of range
/// (mesh has 4 triangles)".
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_last_error(mesh: *const LeppMesh, buf: *mut c_char, capacity: usize) -> usize {
    ffi_boundary!(value 0, {
        let copy = |msg: &str| {
            if capacity > 0 && !buf.is_null() {
                let mut n = msg.len().min(capacity - 1);
                while !msg.is_char_boundary(n) {
                    n -= 1;
                }
                std::ptr::copy_nonoverlapping(msg.as_ptr().cast::<c_char>(), buf, n);
                buf.add(n).write(0);
            }
            msg.len()
        };
        match mesh.as_ref() {
            Some(h) => copy(&h.error.lock().unwrap_or_else(|e| e.into_inner())),
            None => LAST_ERROR.with(|e| copy(&e.borrow())),
        }
    })
}
