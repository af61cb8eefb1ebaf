//! Round trips of every tetrahedral format and encoding, and malformed
//! files: errors with file:line, never a panic.

use super::*;
use crate::formats::VtkEncoding;

/// The unit cube cut into Kuhn's six tetrahedra (around the diagonal 0-7),
/// coordinates that no short decimal gives, two regions, marked faces.
pub(crate) fn cube() -> TetFile {
    let points = (0..8u32)
        .map(|i| [f64::from(i & 1) / 3.0, f64::from((i >> 1) & 1) * 0.1, f64::from(i >> 2) * 1e-300 - 2.5e10])
        .collect();
    let mut tetrahedra = Vec::new();
    for a in [1u32, 2, 4] {
        for b in [1u32, 2, 4].into_iter().filter(|&b| b != a) {
            tetrahedra.push([0, a, a | b, 7]);
        }
    }
    let regions = (0..6).map(|t| t % 2 + 1).collect();
    let faces = vec![([0, 1, 3], 7), ([0, 3, 2], 7), ([4, 5, 7], -8)];
    TetFile { points, tetrahedra, regions, faces, notes: Vec::new() }
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lepp-tet-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const ENCODINGS: [VtkEncoding; 3] = [VtkEncoding::Ascii, VtkEncoding::Base64, VtkEncoding::Zlib];

/// Every format (and every `.vtu` encoding) written and read back by name:
/// the same points (bit for bit), tetrahedra, regions and faces.
#[test]
fn every_format_round_trips() {
    let dir = temp("round");
    let m = cube();
    let quality: Vec<f64> = (0..6).map(|t| f64::from(t) / 7.0).collect();
    let height: Vec<f64> = m.points.iter().map(|p| p[2]).collect();
    let fields = TetFields { cells: &[("quality", &quality)], points: &[("height", &height)] };
    let mut cases: Vec<(String, VtkEncoding)> = ENCODINGS.iter().map(|&e| (format!("m-{e:?}.vtu"), e)).collect();
    cases.extend(["m.vtk", "m.msh", "m.1.node"].map(|n| (n.to_string(), VtkEncoding::Ascii)));
    for (name, vtk_encoding) in cases {
        let path = dir.join(&name);
        let options = WriteOptions { vtk_encoding, ..WriteOptions::default() };
        let written = write_tet_file(&m, &fields, &path, &options).unwrap();
        assert_eq!(written.len(), if name.ends_with("node") { 3 } else { 1 }, "{name}");
        let back = read_tet_file(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back, m, "{name}");
        assert!(holds_tetrahedra(&path).unwrap(), "{name}");
    }
    // TetGen's files by stem and by the .ele name.
    for name in ["m.1", "m.1.ele", "m.1.face"] {
        assert_eq!(read_tet_file(&dir.join(name)).unwrap(), m, "{name}");
    }
    std::fs::remove_dir_all(dir).ok();
}

/// Triangle meshes are told apart, and refused by the tetrahedron readers.
#[test]
fn triangle_files_are_not_tetrahedral() {
    let dir = temp("tri");
    let mesh = crate::Mesh::from_triangles(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], &[[0, 1, 2]]).unwrap();
    for ext in ["vtu", "vtk", "msh", "node"] {
        let path = dir.join(format!("t.{ext}"));
        crate::formats::write_file(&mesh, &path, crate::formats::SvgColour::MinAngle).unwrap();
        assert!(!holds_tetrahedra(&path).unwrap(), "{ext}");
        let e = read_tet_file(&path).unwrap_err().to_string();
        if ext == "node" {
            assert!(e.contains("t.node:1: dimension 2"), "{e}");
        } else {
            assert!(e.contains("1 triangles and no tetrahedra"), "{ext}: {e}");
        }
    }
    std::fs::remove_dir_all(dir).ok();
}

/// The texts of `m` in every format, with their names.
fn texts(m: &TetFile) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for e in ENCODINGS {
        let mut b = Vec::new();
        write_tet_vtu(m, &TetFields::default(), e, &mut b).unwrap();
        out.push((format!("{e:?}.vtu"), String::from_utf8(b).unwrap()));
    }
    let mut b = Vec::new();
    write_tet_vtk(m, &TetFields::default(), &mut b).unwrap();
    out.push(("m.vtk".into(), String::from_utf8(b).unwrap()));
    let mut b = Vec::new();
    write_tet_msh(m, &mut b).unwrap();
    out.push(("m.msh".into(), String::from_utf8(b).unwrap()));
    out
}

fn read(name: &str, text: &str) -> Result<TetFile, ReadError> {
    match name.rsplit('.').next() {
        Some("vtu") => read_tet_vtu(name, text.as_bytes()),
        Some("vtk") => read_tet_vtk(name, text),
        _ => read_tet_msh(name, text),
    }
}

/// Every prefix of every file (cut at each line, and inside lines) is read
/// or refused with a file:line error; none panics.
#[test]
fn truncated_files_give_errors() {
    for (name, text) in texts(&cube()) {
        let mut cuts: Vec<usize> = text.match_indices('\n').map(|(i, _)| i).collect();
        cuts.extend((0..text.len()).step_by(7));
        for cut in cuts.into_iter().filter(|&c| text.is_char_boundary(c)) {
            match read(&name, &text[..cut]) {
                Ok(f) => assert!(!f.tetrahedra.is_empty()),
                Err(e @ ReadError::Syntax { .. }) => assert!(e.to_string().starts_with(&format!("{name}:"))),
                Err(e) => panic!("{name} cut at {cut}: {e}"),
            }
        }
    }
}

/// TetGen's three files, each cut at every line and inside lines.
#[test]
fn truncated_tetgen_files_give_errors() {
    let (mut node, mut ele, mut face) = (Vec::new(), Vec::new(), Vec::new());
    write_tetgen(&cube(), &mut node, &mut ele, Some(&mut face)).unwrap();
    let texts = [node, ele, face].map(|t| String::from_utf8(t).unwrap());
    for k in 0..3 {
        for cut in 0..texts[k].len() {
            let mut t = texts.clone();
            t[k].truncate(cut);
            match read_tetgen(("a.node", &t[0]), ("a.ele", &t[1]), Some(("a.face", &t[2]))) {
                Ok(f) => assert!(!f.tetrahedra.is_empty()),
                Err(e @ ReadError::Syntax { .. }) => assert!(e.to_string().starts_with("a."), "{e}"),
                Err(e) => panic!("file {k} cut at {cut}: {e}"),
            }
        }
    }
}

fn error(name: &str, text: &str) -> String {
    read(name, text).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn bad_indices_and_counts_name_the_line() {
    let t = texts(&cube());
    let (vtk, msh) = (&t[3].1, &t[4].1);
    let e = error("m.vtk", &vtk.replace("4 0 1 3 7", "4 0 1 3 8"));
    assert!(e.starts_with("m.vtk:15: point index 8 out of range"), "{e}");
    let e = error("m.vtk", &vtk.replace("CELL_TYPES 9", "CELL_TYPES 8"));
    assert!(e.starts_with("m.vtk:"), "{e}");
    let e = error(
        "m.vtk",
        &vtk.replace("SCALARS region int 1\nLOOKUP_TABLE default\n1\n", "SCALARS region int 1\nLOOKUP_TABLE default\n"),
    );
    assert!(e.starts_with("m.vtk:"), "{e}");
    let e = error("m.msh", &msh.replace("\n1 1 2 4 8\n", "\n1 1 2 4 9\n"));
    assert!(e.contains("m.msh:") && e.contains("uses node 9"), "{e}");
    let e = error("m.msh", &msh.replace("\n3 1 4 3\n", "\n3 1 4 4\n"));
    assert!(e.starts_with("m.msh:"), "{e}");
    let conn = "Name=\"connectivity\" NumberOfComponents=\"1\" format=\"ascii\">\n0\n";
    let e = error("Ascii.vtu", &t[0].1.replace(conn, &conn.replace(">\n0", ">\n70")));
    assert!(e.starts_with("Ascii.vtu:") && e.contains("point index 70"), "{e}");
    let e = error("m.msh", &msh.replace("$Elements\n4 9 1 9", "$Elements\n4 10 1 10"));
    assert!(e.contains("m.msh:") && e.contains("10 elements promised"), "{e}");
}

#[test]
fn tetgen_errors_name_the_line() {
    let node = "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";
    let ele = "1 4 1\n1 1 2 3 4 5\n";
    let f = read_tetgen(("a.node", node), ("a.ele", ele), Some(("a.face", "1 1\n1 1 2 3 9\n"))).unwrap();
    assert_eq!((f.tetrahedra, f.regions, f.faces), (vec![[0, 1, 2, 3]], vec![5], vec![([0, 1, 2], 9)]));
    let e = read_tetgen(("a.node", node), ("a.ele", "1 4 1\n1 1 2 3 5 5\n"), None).unwrap_err().to_string();
    assert_eq!(e, "a.ele:2: point index 5 out of range (the file has 4 points from 1)");
    let e = read_tetgen(("a.node", node), ("a.ele", "2 4 0\n1 1 2 3 4\n"), None).unwrap_err().to_string();
    assert_eq!(e, "a.ele:1: header promises 2 tetrahedra, file ends after 1");
    let e = read_tetgen(("a.node", &node[..30]), ("a.ele", ele), None).unwrap_err().to_string();
    assert!(e.starts_with("a.node:"), "{e}");
    let e = read_tetgen(("a.node", node), ("a.ele", ele), Some(("a.face", "1 1\n1 1 2 3\n"))).unwrap_err();
    assert_eq!(e.to_string(), "a.face:2: missing boundary marker");
}

/// Cells of other types are skipped with a note; fields of the wrong length
/// write nothing.
#[test]
fn notes_and_invalid_fields() {
    let msh = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n\
               $Elements\n4\n1 15 2 0 1 1\n2 1 2 0 1 1 2\n3 2 2 5 1 1 2 3\n4 4 2 3 1 1 2 3 4\n$EndElements\n";
    let f = read_tet_msh("x.msh", msh).unwrap();
    assert_eq!((f.tetrahedra, f.regions, f.faces), (vec![[0, 1, 2, 3]], vec![3], vec![([0, 1, 2], 5)]));
    let skipped = "x.msh: skipped cells other than tetrahedra and triangles: 1 of element type 1, 1 of element type 15";
    assert_eq!(f.notes, [skipped]);
    let dir = temp("invalid");
    let path = dir.join("m.vtu");
    let short = [1.0];
    let fields = TetFields { cells: &[("q", &short)], points: &[] };
    let e = write_tet_file(&cube(), &fields, &path, &WriteOptions::default()).unwrap_err();
    assert!(e.to_string().contains("field q has 1 values for 6 tetrahedra"), "{e}");
    assert!(!path.exists());
    std::fs::remove_dir_all(dir).ok();
}

/// A `.vtu` with raw appended data (VTK's and ParaView's default): read,
/// and refused with a file:line error when the raw bytes are cut short.
#[test]
fn appended_raw_data() {
    let block = |bytes: Vec<u8>| [(bytes.len() as u64).to_le_bytes().to_vec(), bytes].concat();
    let xyz: Vec<u8> = [0.0f64, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.1, 0.2, 1.0 / 3.0]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let conn: Vec<u8> = [0i64, 1, 2, 3].iter().flat_map(|x| x.to_le_bytes()).collect();
    let blocks = [block(xyz), block(conn), block(4i64.to_le_bytes().to_vec()), block(vec![10u8])];
    let mut offsets = vec![0];
    for b in &blocks {
        offsets.push(offsets.last().unwrap() + b.len());
    }
    let array = |kind: &str, name: &str, comps: usize, k: usize| {
        format!(
            "<DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"appended\" \
             offset=\"{}\"/>\n",
            offsets[k]
        )
    };
    let head = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n<Points>\n{}\
         </Points>\n<Cells>\n{}{}{}</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_",
        array("Float64", "Points", 3, 0),
        array("Int64", "connectivity", 1, 1),
        array("Int64", "offsets", 1, 2),
        array("UInt8", "types", 1, 3)
    );
    let file = [head.into_bytes(), blocks.concat(), b"\n</AppendedData>\n</VTKFile>\n".to_vec()].concat();
    let f = read_tet_vtu("a.vtu", &file).unwrap();
    assert_eq!((f.points[3], f.tetrahedra), ([0.1, 0.2, 1.0 / 3.0], vec![[0, 1, 2, 3]]));
    let raw_start = file.iter().position(|&b| b == b'_').unwrap() + 1;
    for cut in raw_start..raw_start + offsets[4] {
        let short = [&file[..cut], b"\n</AppendedData>\n</VTKFile>\n".as_slice()].concat();
        match read_tet_vtu("a.vtu", &short) {
            Err(e @ ReadError::Syntax { .. }) => assert!(e.to_string().starts_with("a.vtu:"), "{e}"),
            other => panic!("cut at {cut}: {other:?}"),
        }
    }
}

/// Each word of every text file replaced by a bad value (negative, huge,
/// not a number, a float for a count): read or refused with a file:line
/// error, never a panic.
#[test]
fn mutated_words_give_errors() {
    for (name, text) in texts(&cube()).into_iter().filter(|(n, _)| !n.contains("Base64") && !n.contains("Zlib")) {
        let lines: Vec<&str> = text.lines().collect();
        for (k, line) in lines.iter().enumerate() {
            let words: Vec<&str> = line.split(' ').collect();
            for w in 0..words.len() {
                for bad in ["-1", "4294967296", "x", "1.5", ""] {
                    let mut changed = words.clone();
                    changed[w] = bad;
                    let mut all = lines.clone();
                    let joined = changed.join(" ");
                    all[k] = &joined;
                    match read(&name, &all.join("\n")) {
                        Ok(_) | Err(ReadError::Syntax { .. }) => {}
                        Err(e) => panic!("{name}, line {}, word {w} as {bad:?}: {e}", k + 1),
                    }
                }
            }
        }
    }
}
