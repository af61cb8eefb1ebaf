//! The C ABI: an opaque handle over the core's `Mesh`, status codes,
//! caller-owned buffers. `include/lepp.h` is generated from this crate by
//! cbindgen (see `cbindgen.toml`); every doc comment of an exported item ends
//! up in the header, so they are written for C, C++ and Fortran programmers.
//!
//! Rules every export follows (after rustls-ffi):
//! * it runs inside `ffi_boundary!` (boundary.rs), so no panic unwinds into
//!   the caller: a panic becomes `LEPP_ERR_INTERNAL` and poisons the handle;
//! * pointer arguments are checked for NULL (and alignment) before use, and a
//!   handle also for its tag (`handle::checked`, which every way from a
//!   `LeppMesh` pointer to the handle passes first);
//! * outputs are written only on success; a failed call leaves the mesh as it
//!   was and records a message naming the offending index and value;
//! * nothing crosses the boundary that the caller must free, except the handle.
//!
//! This is the only crate with `unsafe`; every `unsafe` block dereferences a
//! pointer the caller handed us under the contract stated in its doc comment.
//!
//! The fuzz target `ffi_sequence` calls the exports as Rust functions:
//! fuzz/capi/Cargo.toml builds this crate (this file its root) as an rlib
//! named `lepp_capi`.

#![allow(unsafe_code)]
// C names: `lepp_index_t`, `LEPP_OK`.
#![allow(non_camel_case_types)]
// The pointer contract of each function is in its (C-facing) doc comment.
#![allow(clippy::missing_safety_doc)]

// The exports, in the header's order: cbindgen reads the modules in this
// order and emits constants and functions as it meets them (rustfmt sorts
// `mod` lines only within a block, hence the blocks; the header test catches
// any other order).
mod version; // LEPP_VERSION*, lepp_version

mod status; // LeppStatus and its table of texts
mod status_str; // lepp_status_str
mod types; // the #[repr(C)] structs, callback types and constants

mod handle; // LeppMesh and the checks of a handle
mod mesh; // creation, copies, reading the arrays, markers

mod bisection; // marking, Lepp-Bisection, parent records
mod coarsening; // coarsening marks, lepp_mesh_coarsen, its maps
mod lepp_delaunay; // PSLG meshes, quality refinement
mod partition; // parts of a distributed mesh, the rounds of their refinement
mod quality; // lepp_mesh_quality

mod files; // lepp_mesh_write
mod verify; // lepp_mesh_verify

mod tetmesh; // LeppTetMesh: creation, arrays, markers, verify, last error

mod tet_bisection; // marking tetrahedra, their Lepp-Bisection, parents

mod boundary; // the panic boundary, poisoning, lepp_mesh_last_error
#[cfg(feature = "test-exports")]
mod test_exports; // lepp_debug_panic

// What the exports share (nothing of it is in the header).
mod budget; // LeppBudget as the core's Budget; LEPP_STOP_* of a run
mod buffer; // the caller's arrays in and out
mod errors; // core errors as a status and a message in the caller's base
mod numbering; // index bases and flat arrays to the core's 0-based records
mod versioned; // structs that begin with `size_t size`

#[cfg(test)]
mod tests;

// The API as one namespace (for the fuzz target and the tests; the symbols
// are exported by #[no_mangle] alone).
#[cfg(feature = "test-exports")]
pub use crate::test_exports::*;
pub use crate::{
    bisection::*, boundary::*, coarsening::*, files::*, handle::*, lepp_delaunay::*, mesh::*, partition::*, quality::*,
    status::*, status_str::*, types::*, verify::*, version::*,
};
