//! Unit tests through the exported functions (the C, C++ and Fortran tests
//! are in ffi-tests/, run by tests/ffi.rs).

use crate::*;
use std::ffi::c_char;

fn square(base: i32) -> *mut LeppMesh {
    let xy = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
    let b = base;
    let tri = [b, 1 + b, 2 + b, b, 2 + b, 3 + b];
    let mut out = std::ptr::null_mut();
    let s = unsafe { lepp_mesh_from_triangles(xy.as_ptr(), 4, tri.as_ptr(), 2, base, &mut out) };
    assert_eq!(s, LeppStatus::LEPP_OK);
    out
}

fn message(mesh: *const LeppMesh) -> String {
    let mut buf = [0 as c_char; 256];
    let n = unsafe { lepp_mesh_last_error(mesh, buf.as_mut_ptr(), buf.len()) };
    let s = unsafe { std::ffi::CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap().to_string();
    assert_eq!(n, s.len());
    s
}

#[test]
fn one_based_messages_use_one_based_positions() {
    let m = square(1);
    let t = [1, 2, 5];
    assert_eq!(unsafe { lepp_mesh_mark(m, t.as_ptr(), 3) }, LeppStatus::LEPP_ERR_INDEX_OUT_OF_RANGE);
    assert_eq!(message(m), "lepp_mesh_mark: entry 3: triangle index 5 out of range (mesh has 2 triangles)");
    assert_eq!(unsafe { lepp_mesh_num_marked(m) }, 0);
    unsafe { lepp_mesh_free(m) };

    let xy = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
    let mut out = std::ptr::null_mut();
    let s = unsafe { lepp_mesh_from_triangles(xy.as_ptr(), 3, [1, 2, 2].as_ptr(), 1, 1, &mut out) };
    assert_eq!(s, LeppStatus::LEPP_ERR_REPEATED_VERTEX);
    assert!(out.is_null());
    assert_eq!(message(std::ptr::null()), "lepp_mesh_from_triangles: triangle 1 uses vertex 2 twice");
}

#[cfg(feature = "test-exports")]
#[test]
fn panic_is_caught_and_poisons() {
    let m = square(0);
    assert_eq!(unsafe { lepp_debug_panic(m) }, LeppStatus::LEPP_ERR_INTERNAL);
    assert!(message(m).contains("deliberate panic"), "{}", message(m));
    assert_eq!(unsafe { lepp_mesh_mark_all(m) }, LeppStatus::LEPP_ERR_INTERNAL);
    assert!(message(m).contains("poisoned"));
    unsafe { lepp_mesh_free(m) };
}

/// Memory that is no handle but as large as one, as a C caller might pass
/// by mistake (a pointer to its own struct, cast).
#[repr(C, align(16))]
struct Foreign([u8; 4096]);

/// The last message on this thread, which must say that `p` is no handle and why.
fn refused(p: *const LeppMesh, name: &str, why: &str) {
    let m = message(std::ptr::null());
    let expected = format!("{name}: mesh {p:p} is not a lepp mesh handle ({why})");
    assert_eq!(m, expected);
    // lepp_mesh_last_error on the pointer itself reads the thread's message too.
    assert_eq!(message(p), expected);
}

/// What every kind of export does with a pointer that is no handle: a status
/// function refuses it with a message on the thread, a count function answers
/// as for NULL, lepp_mesh_free leaves it alone.
fn refuses_everywhere(p: *mut LeppMesh, why: &str) {
    assert_eq!(unsafe { lepp_mesh_mark_all(p) }, LeppStatus::LEPP_ERR_INVALID_ARGUMENT);
    refused(p, "lepp_mesh_mark_all", why);
    let mut out = std::ptr::null_mut();
    assert_eq!(unsafe { lepp_mesh_clone(p, &mut out) }, LeppStatus::LEPP_ERR_INVALID_ARGUMENT);
    assert!(out.is_null());
    refused(p, "lepp_mesh_clone", why);
    assert_eq!(unsafe { lepp_mesh_num_triangles(p) }, 0);
    assert_eq!(unsafe { lepp_mesh_index_base(p) }, -1);
    unsafe { lepp_mesh_free(p) };
}

#[test]
fn a_foreign_pointer_is_refused_by_its_tag() {
    assert!(std::mem::size_of::<Foreign>() >= std::mem::size_of::<crate::handle::Handle>());
    let mut foreign = Box::new(Foreign([0xa5; 4096]));
    let p = std::ptr::addr_of_mut!(*foreign).cast::<LeppMesh>();
    refuses_everywhere(p, "freed, or never made by lepp");
    assert!(foreign.0.iter().all(|&b| b == 0xa5), "lepp wrote to memory that is no handle");
}

#[test]
fn a_misaligned_pointer_is_refused_before_reading() {
    let m = square(0);
    refuses_everywhere(m.cast::<u8>().wrapping_add(1).cast(), "misaligned");
    // Unmapped memory, so reading it would crash the test.
    refuses_everywhere(std::ptr::null_mut::<u8>().wrapping_add(4097).cast(), "misaligned");
    // The handle itself is untouched.
    assert_eq!(unsafe { lepp_mesh_mark_all(m) }, LeppStatus::LEPP_OK);
    assert_eq!(message(m), "");
    unsafe { lepp_mesh_free(m) };
}

#[test]
fn a_pointer_into_the_first_page_is_refused_before_reading() {
    // NULL plus an offset, as `&((LeppMesh *)NULL)->field` would give.
    refuses_everywhere(
        std::ptr::null_mut::<u8>().wrapping_add(64).cast(),
        "an address in the first page: NULL plus an offset",
    );
}
