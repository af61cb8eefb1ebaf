//! The MFEM `.mesh` reader on arbitrary text: no panic, errors name a line,
//! every mesh verifies, and writing it as MFEM mesh v1.0 and reading that
//! back gives the same mesh, whose file is the same again (attributes 0 are
//! written as 1, so the second file, not the first mesh, is the fixed point).

#![no_main]

use lepp::formats::{read_mfem, write_mfem};
use lepp_fuzz::{check, check_read_error};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let text = String::from_utf8_lossy(data);
    let mesh = match read_mfem("in.mesh", &text) {
        Ok(m) => m,
        Err(e) => return check_read_error(&e, &text),
    };
    check(&mesh, "read_mfem");
    let mut out = Vec::new();
    write_mfem(&mesh, &mut out).unwrap();
    let out = String::from_utf8(out).unwrap();
    let back = read_mfem("out.mesh", &out).unwrap_or_else(|e| panic!("written .mesh does not read back: {e}\n{out}"));
    assert!(back.canonical_form() == mesh.canonical_form(), "MFEM: write + read changed the mesh");
    let mut again = Vec::new();
    write_mfem(&back, &mut again).unwrap();
    assert!(again == out.as_bytes(), "MFEM: the written file does not read back to itself");
});
