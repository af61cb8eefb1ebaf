//! Triangle's `.node` + `.ele` readers on arbitrary text (the input is the
//! `.node` file, a NUL byte, then the `.ele` file): no panic, errors name a
//! line, every mesh read verifies, and writing it back and reading that again
//! gives the same mesh.

#![no_main]

use lepp::formats::{read_ele, read_node, write_node_ele};
use lepp_fuzz::{check, check_read_error};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let text = String::from_utf8_lossy(data);
    let (node_text, ele_text) = text.split_once('\0').unwrap_or((&text, ""));
    let nodes = match read_node("in.node", node_text) {
        Ok(n) => n,
        Err(e) => return check_read_error(&e, node_text),
    };
    assert_eq!(nodes.markers.len(), nodes.vertices.len());
    assert!(nodes.first_index == 0 || nodes.first_index == 1, "first index {}", nodes.first_index);
    let mesh = match read_ele("in.ele", ele_text, &nodes) {
        Ok(m) => m,
        Err(e) => return check_read_error(&e, ele_text),
    };
    check(&mesh, "read_ele");
    let (mut node_out, mut ele_out) = (Vec::new(), Vec::new());
    write_node_ele(&mesh, &mut node_out, &mut ele_out).unwrap();
    let (node_out, ele_out) = (String::from_utf8(node_out).unwrap(), String::from_utf8(ele_out).unwrap());
    let nodes2 = read_node("out.node", &node_out).expect("written .node does not read back");
    let mesh2 = read_ele("out.ele", &ele_out, &nodes2).expect("written .ele does not read back");
    assert!(mesh2.canonical_form() == mesh.canonical_form(), "write + read changed the mesh");
});
