//! The gmsh `.msh` reader (MSH 2.x and 4.1 ASCII) on arbitrary text: no
//! panic, errors name a line, every mesh verifies, and writing it as MSH 4.1
//! or 2.2 and reading that back gives the same mesh with the same markers.

#![no_main]

use lepp::formats::{read_msh, write_msh, write_msh22};
use lepp_fuzz::{check, check_read_error, check_round_trip};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let text = String::from_utf8_lossy(data);
    let msh = match read_msh("in.msh", &text) {
        Ok(m) => m,
        Err(e) => return check_read_error(&e, &text),
    };
    let mesh = &msh.mesh;
    check(mesh, "read_msh");
    for (version, write) in [("MSH 4.1", write_msh as fn(_, &mut Vec<u8>) -> _), ("MSH 2.2", write_msh22)] {
        let mut out = Vec::new();
        write(mesh, &mut out).unwrap();
        let out = String::from_utf8(out).unwrap();
        let back =
            read_msh("out.msh", &out).unwrap_or_else(|e| panic!("written {version} does not read back: {e}\n{out}"));
        check_round_trip(&back.mesh, mesh, version);
    }
});
