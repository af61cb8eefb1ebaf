//! The gmsh `.msh` reader (MSH 2.x and 4.1 ASCII) on arbitrary text: no
//! panic, errors name a line, every mesh verifies, and writing it as MSH 4.1
//! and reading that back gives the same mesh with the same markers.

#![no_main]

use lepp::gmsh::{read_msh, write_msh};
use lepp::io::ReadError;
use lepp_fuzz::{check, edge_marker_set};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let text = String::from_utf8_lossy(data);
    let msh = match read_msh("in.msh", &text) {
        Ok(m) => m,
        Err(ReadError::Syntax { line, message, .. }) => {
            assert!(!message.is_empty());
            assert!(line >= 1 && line <= text.lines().count().max(1), "error on line {line}: {message}");
            return;
        }
        Err(ReadError::Mesh(e)) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    let mesh = &msh.mesh;
    check(mesh, "read_msh");
    let mut out = Vec::new();
    write_msh(mesh, &mut out).unwrap();
    let out = String::from_utf8(out).unwrap();
    let back = read_msh("out.msh", &out).unwrap_or_else(|e| panic!("written .msh does not read back: {e}\n{out}"));
    let m2 = &back.mesh;
    assert!(m2.canonical_form() == mesh.canonical_form(), "write + read changed the mesh");
    let markers = |m: &lepp::Mesh| {
        let mut v: Vec<i32> = (0..m.num_triangles() as u32).map(|t| m.triangle_marker(t)).collect();
        v.sort_unstable();
        v
    };
    assert_eq!(markers(m2), markers(mesh), "write + read changed the triangle markers");
    assert!(edge_marker_set(m2) == edge_marker_set(mesh), "write + read changed the edge markers");
});
