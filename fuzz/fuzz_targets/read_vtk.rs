//! The VTK readers (legacy `.vtk` and XML `.vtu`, ASCII) on arbitrary text:
//! no panic, errors name a line of the file, every mesh verifies, and writing
//! it back in the same format and reading that gives the same mesh with the
//! same markers.

#![no_main]

use lepp::formats::{read_vtk, read_vtu, write_vtk, write_vtu};
use lepp_fuzz::{check, check_read_error, check_round_trip};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let text = String::from_utf8_lossy(data);
    // The first byte picks the format, so both readers see every input shape.
    let xml = data.first().is_some_and(|b| b & 1 == 1) || text.trim_start().starts_with('<');
    let read = |name: &str, t: &str| if xml { read_vtu(name, t) } else { read_vtk(name, t) };
    let vtk = match read("in", &text) {
        Ok(m) => m,
        Err(e) => return check_read_error(&e, &text),
    };
    let mesh = &vtk.mesh;
    check(mesh, "read_vtk");
    let mut out = Vec::new();
    if xml { write_vtu(mesh, &mut out) } else { write_vtk(mesh, &mut out) }.unwrap();
    let out = String::from_utf8(out).unwrap();
    let back = read("out", &out).unwrap_or_else(|e| panic!("written file does not read back: {e}\n{out}"));
    check_round_trip(&back.mesh, mesh, if xml { ".vtu" } else { ".vtk" });
});
