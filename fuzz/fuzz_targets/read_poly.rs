//! Triangle's `.poly` reader on arbitrary text (optionally with a sibling
//! `.node` file: the input is the `.poly` text, a NUL byte, the `.node`
//! text), then the PSLG mesher on what it read: no panic, errors name a line,
//! every mesh verifies.

#![no_main]

use lepp::formats::{read_node, read_poly};
use lepp::Mesh;
use lepp_fuzz::{check, check_read_error, MAX_POINTS};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() > 4096 {
        return;
    }
    let text = String::from_utf8_lossy(data);
    let (poly_text, node_text) = match text.split_once('\0') {
        Some((p, n)) => (p, Some(n)),
        None => (&*text, None),
    };
    let nodes = node_text.and_then(|t| read_node("in.node", t).ok());
    let poly = match read_poly("in.poly", poly_text, nodes.as_ref()) {
        Ok(p) => p,
        Err(e) => return check_read_error(&e, poly_text),
    };
    let p = &poly.pslg;
    assert_eq!(poly.point_markers.len(), p.points.len());
    assert_eq!(p.segment_markers.len(), p.segments.len());
    assert!(p.segments.iter().flatten().all(|&i| (i as usize) < p.points.len()), "segment end out of range");
    if p.points.len() > 4 * MAX_POINTS {
        return;
    }
    match Mesh::from_pslg(p) {
        Ok(mesh) => check(&mesh, "from_pslg of a .poly"),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
