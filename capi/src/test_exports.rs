//! Exports for tests only, compiled with the `test-exports` feature (the
//! header declares them under `#if defined(LEPP_TEST_EXPORTS)`).

use crate::boundary::ffi_boundary;
use crate::handle::{handle_mut, LeppMesh};
use crate::status::LeppStatus;

/// TEST ONLY: panics inside the boundary, so that a test can prove that no
/// panic crosses it. Always returns `LEPP_ERR_INTERNAL` and poisons `mesh`
/// (which may be NULL); the process stays alive. Never call it otherwise.
#[no_mangle]
pub unsafe extern "C" fn lepp_debug_panic(mesh: *mut LeppMesh) -> LeppStatus {
    ffi_boundary!(status "lepp_debug_panic", mesh, {
        if !mesh.is_null() {
            handle_mut(mesh)?;
        }
        panic!("deliberate panic requested by lepp_debug_panic");
    })
}
