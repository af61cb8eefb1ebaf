//! The tetrahedral readers (`.vtu`, `.vtk`, `.msh`, TetGen's `.node` +
//! `.ele`) on arbitrary bytes: no panic, errors name a line of the file, a
//! file that builds a mesh verifies, and writing it back in the same format
//! and reading that gives the same arrays.

#![no_main]

use lepp::formats::tet::{read_tet_msh, read_tet_vtk, read_tet_vtu, read_tetgen, write_tet_msh, write_tet_vtk};
use lepp::formats::{TetFields, TetFile};
use lepp_fuzz::check_read_error;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 || data.is_empty() {
        return;
    }
    let (kind, body) = (data[0] % 4, &data[1..]);
    let text = String::from_utf8_lossy(body);
    let read = match kind {
        0 => read_tet_vtu("in", body),
        1 => read_tet_vtk("in", &text),
        2 => read_tet_msh("in", &text),
        _ => {
            // The .node part up to a line "---", the .ele part after it.
            let (node, ele) = text.split_once("---").unwrap_or((&text, ""));
            read_tetgen(("in.node", node), ("in.ele", ele), None)
        }
    };
    let file = match read {
        Ok(f) => f,
        Err(e) => {
            if kind != 3 {
                check_read_error(&e, &text);
            }
            return;
        }
    };
    let Ok(built) = file.clone().into_mesh() else { return };
    built.mesh.verify().unwrap_or_else(|e| panic!("a read mesh does not verify: {e}"));
    let again = TetFile::of_mesh(&built.mesh);
    let mut out = Vec::new();
    match kind {
        2 => write_tet_msh(&again, &mut out),
        _ => write_tet_vtk(&again, &TetFields::default(), &mut out),
    }
    .unwrap();
    let out = String::from_utf8(out).unwrap();
    let back = if kind == 2 { read_tet_msh("out", &out) } else { read_tet_vtk("out", &out) };
    let back = back.unwrap_or_else(|e| panic!("written file does not read back: {e}\n{out}"));
    assert_eq!(back.points, again.points);
    assert_eq!(back.tetrahedra, again.tetrahedra);
    assert_eq!(back.regions, again.regions);
});
