//! The panic boundary every export runs in, the message of the last failure
//! (on the handle, or on the thread without one), and poisoning.

use crate::errors::{Fail, Res};
use crate::handle::{header, LeppMesh, Opaque};
use crate::status::LeppStatus;
use std::cell::{Cell, RefCell};
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::Ordering;
use std::sync::Once;

thread_local! {
    /// The last failure on this thread of a call that had no handle to keep it.
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

thread_local! {
    /// How many lepp calls this thread is inside (callbacks can nest them).
    static DEPTH: Cell<u32> = const { Cell::new(0) };
    /// Where the last panic inside a lepp call happened, for its message.
    static PANIC_AT: RefCell<String> = const { RefCell::new(String::new()) };
}

/// A library must not write to its host's terminal: Rust's default panic
/// hook prints "thread panicked at ..." (and a backtrace) on stderr. The hook
/// installed here, once, stays silent for panics inside a lepp call, keeps
/// their location for the message, and hands every other panic to the hook
/// that was there before (the host's own, or Rust's default). A host that
/// sets a hook later replaces this one, as it chose to.
fn silence_panics_inside_lepp() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            // Inside a lepp call, or on a thread lepp started for one
            // (named "lepp-..." by the core): caught at the boundary.
            let lepp_thread = std::thread::current().name().is_some_and(|n| n.starts_with("lepp-"));
            if DEPTH.with(Cell::get) > 0 || lepp_thread {
                let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
                PANIC_AT.with(|p| *p.borrow_mut() = at);
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `body` as a lepp call: caught panics say nothing on stderr.
fn inside_lepp<T>(body: impl FnOnce() -> T) -> std::thread::Result<T> {
    silence_panics_inside_lepp();
    DEPTH.with(|d| d.set(d.get() + 1));
    let r = catch_unwind(AssertUnwindSafe(body));
    DEPTH.with(|d| d.set(d.get() - 1));
    r
}

/// Records `message` on the handle, or on the thread when there is none (or
/// `handle` is no handle).
///
/// # Safety
/// As `handle::checked`.
unsafe fn record<P: Opaque>(handle: *const P, message: String) {
    match header(handle) {
        Some(h) => h.set_error(message),
        None => LAST_ERROR.with(|e| *e.borrow_mut() = message),
    }
}

/// Turns a failure into its status, recording the message (and poisoning
/// the handle when the failure says so).
///
/// # Safety
/// As `handle::checked`.
unsafe fn failed<P: Opaque>(name: &str, handle: *const P, f: Fail) -> LeppStatus {
    if f.poison {
        if let Some(h) = header(handle) {
            h.poisoned.store(true, Ordering::SeqCst);
        }
    }
    record(handle, format!("{name}: {}", f.message));
    f.status
}

/// After a caught panic: poison the handle, record what happened.
///
/// # Safety
/// As `handle::checked`.
unsafe fn panicked<P: Opaque>(name: &str, handle: *const P, payload: Box<dyn std::any::Any + Send>) -> LeppStatus {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into());
    let at = PANIC_AT.with(|p| std::mem::take(&mut *p.borrow_mut()));
    if let Some(h) = header(handle) {
        h.poisoned.store(true, Ordering::SeqCst);
    }
    record(
        handle,
        format!("{name}: internal error (a bug in lepp, please report it): panic{at}: {what}; the handle is poisoned"),
    );
    LeppStatus::LEPP_ERR_INTERNAL
}

/// Runs `body`, the body of an exported function returning a status: a
/// failure is recorded on `handle` (NULL: on the thread) and its status
/// returned; a panic poisons the handle and returns `LEPP_ERR_INTERNAL`.
///
/// # Safety
/// As `handle::checked`.
pub(crate) unsafe fn guard_status<P: Opaque>(
    name: &str,
    handle: *const P,
    body: impl FnOnce() -> Res<()>,
) -> LeppStatus {
    match inside_lepp(body) {
        Ok(Ok(())) => LeppStatus::LEPP_OK,
        Ok(Err(f)) => failed(name, handle, f),
        Err(payload) => panicked(name, handle, payload),
    }
}

/// Runs `body`, the body of an exported function returning a plain value; a
/// panic returns `default`.
pub(crate) fn guard_value<T>(default: T, body: impl FnOnce() -> T) -> T {
    inside_lepp(body).unwrap_or(default)
}

/// Runs the body of an exported function so that no panic leaves it.
///
/// * `ffi_boundary!(status "name", handle, { body })`: the body returns
///   `Res<()>`; see [`guard_status`]. `handle` is a `*const` or `*mut
///   LeppMesh`, or NULL.
/// * `ffi_boundary!(value default, { body })`: for functions that return a
///   plain value; see [`guard_value`].
///
/// The body is a closure's: `return` leaves the body.
macro_rules! ffi_boundary {
    (status $name:literal, $handle:expr, $body:block) => {
        $crate::boundary::guard_status($name, $handle, || $body)
    };
    (value $default:expr, $body:block) => {
        $crate::boundary::guard_value($default, || $body)
    };
}
pub(crate) use ffi_boundary;

/// The message of the last failed call on `mesh` (with `mesh` NULL, or a
/// pointer that is no handle: of the last failed call on this thread that had
/// no handle to keep it, such as `lepp_mesh_from_triangles()` or any call
/// given a NULL mesh or one that is no handle). Returns its length in bytes
/// (0 if no call has failed) and, when `capacity > 0`, copies a
/// NUL-terminated prefix of at most `capacity - 1` bytes into `buf`. Successful
/// calls leave the message alone (like `errno`): read it right after a failure.
/// The message names the function, the offending index (in the handle's base)
/// and value, e.g. "lepp_mesh_mark: entry 2: triangle index 9 out of range
/// (mesh has 4 triangles)".
#[no_mangle]
pub unsafe extern "C" fn lepp_mesh_last_error(mesh: *const LeppMesh, buf: *mut c_char, capacity: usize) -> usize {
    last_error(mesh, buf, capacity)
}

/// `lepp_*_last_error()` for a handle of any kind.
///
/// # Safety
/// As `handle::checked`, and `buf` holds `capacity` bytes when not NULL.
pub(crate) unsafe fn last_error<P: Opaque>(mesh: *const P, buf: *mut c_char, capacity: usize) -> usize {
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
        match header(mesh) {
            Some(h) => copy(&h.error.lock().unwrap_or_else(|e| e.into_inner())),
            None => LAST_ERROR.with(|e| copy(&e.borrow())),
        }
    })
}
