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
