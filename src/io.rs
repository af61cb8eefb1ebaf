//! Mesh files: Triangle's `.node`/`.ele` and `.poly`. A `.node` or `.poly`
//! file numbers its vertices from 0 or 1 (whichever its first vertex uses, as
//! Triangle's `-z` does); `.ele` triangles and `.poly` segments use the same
//! numbering. Output: legacy VTK ([`write_vtk`]) for ParaView and VTK.

use crate::error::MeshError;
use crate::mesh::Mesh;
use crate::pslg::{Pslg, Region};
use std::fmt;

/// A malformed file: which line, and what was wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum ReadError {
    Syntax { file: String, line: usize, message: String },
    Mesh(MeshError),
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Syntax { file, line, message } => write!(f, "{file}:{line}: {message}"),
            ReadError::Mesh(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReadError {}

/// Vertices of a `.node` file and the number of its first vertex (0 or 1).
pub struct NodeFile {
    pub vertices: Vec<[f64; 2]>,
    /// Boundary markers per vertex (0 where the file has none).
    pub markers: Vec<i32>,
    pub first_index: i64,
}

/// Non-empty lines with `#` comments removed, numbered from 1.
fn lines(text: &str) -> impl Iterator<Item = (usize, Vec<&str>)> {
    text.lines().enumerate().filter_map(|(i, l)| {
        let words: Vec<&str> = l.split('#').next().unwrap_or("").split_whitespace().collect();
        (!words.is_empty()).then_some((i + 1, words))
    })
}

fn parse<T: std::str::FromStr>(file: &str, line: usize, word: Option<&&str>, what: &str) -> Result<T, ReadError> {
    let syntax = |message: String| ReadError::Syntax { file: file.into(), line, message };
    let w = word.ok_or_else(|| syntax(format!("missing {what}")))?;
    w.parse().map_err(|_| syntax(format!("{what}: cannot read {w:?}")))
}

/// Reads a `.node` file (`file` names it in errors).
pub fn read_node(file: &str, text: &str) -> Result<NodeFile, ReadError> {
    let mut it = lines(text);
    let (l0, head) =
        it.next().ok_or_else(|| ReadError::Syntax { file: file.into(), line: 1, message: "empty file".into() })?;
    let n: usize = parse(file, l0, head.first(), "vertex count")?;
    let attrs: usize = parse(file, l0, head.get(2), "attribute count")?;
    let has_marker = parse::<usize>(file, l0, head.get(3), "marker flag").unwrap_or(0) == 1;
    let mut out = NodeFile { vertices: Vec::with_capacity(n.min(1 << 24)), markers: Vec::new(), first_index: 0 };
    for k in 0..n {
        let (l, w) = it.next().ok_or_else(|| ReadError::Syntax {
            file: file.into(),
            line: l0,
            message: format!("header promises {n} vertices, file ends after {k}"),
        })?;
        let id: i64 = parse(file, l, w.first(), "vertex number")?;
        if k == 0 {
            out.first_index = id;
        }
        if id != out.first_index + k as i64 {
            return Err(ReadError::Syntax {
                file: file.into(),
                line: l,
                message: format!("vertex number {id}, expected {}", out.first_index + k as i64),
            });
        }
        out.vertices.push([parse(file, l, w.get(1), "x")?, parse(file, l, w.get(2), "y")?]);
        out.markers.push(if has_marker { parse(file, l, w.get(3 + attrs), "boundary marker")? } else { 0 });
    }
    if !(0..=1).contains(&out.first_index) {
        return Err(ReadError::Syntax {
            file: file.into(),
            line: l0 + 1,
            message: format!("first vertex is numbered {}, not 0 or 1", out.first_index),
        });
    }
    Ok(out)
}

/// Reads an `.ele` file of 3-node triangles numbered like `nodes`, and
/// returns the mesh (with the `.ele` region attribute, if any, as triangle
/// markers).
pub fn read_ele(file: &str, text: &str, nodes: &NodeFile) -> Result<Mesh, ReadError> {
    let mut it = lines(text);
    let (l0, head) =
        it.next().ok_or_else(|| ReadError::Syntax { file: file.into(), line: 1, message: "empty file".into() })?;
    let n: usize = parse(file, l0, head.first(), "triangle count")?;
    let per: usize = parse(file, l0, head.get(1), "nodes per triangle")?;
    let attrs: usize = parse(file, l0, head.get(2), "attribute count").unwrap_or(0);
    if per < 3 {
        return Err(ReadError::Syntax { file: file.into(), line: l0, message: format!("{per} nodes per triangle") });
    }
    let mut tri = Vec::with_capacity(3 * n.min(1 << 24));
    let mut region = Vec::with_capacity(n.min(1 << 24));
    for k in 0..n {
        let (l, w) = it.next().ok_or_else(|| ReadError::Syntax {
            file: file.into(),
            line: l0,
            message: format!("header promises {n} triangles, file ends after {k}"),
        })?;
        for c in 1..=3 {
            let v: i64 = parse(file, l, w.get(c), "vertex index")?;
            tri.push(i32::try_from(v).map_err(|_| ReadError::Syntax {
                file: file.into(),
                line: l,
                message: format!("vertex index {v} too large"),
            })?);
        }
        region.push(if attrs > 0 { parse::<f64>(file, l, w.get(1 + per), "region attribute")? as i32 } else { 0 });
    }
    let xy: Vec<f64> = nodes.vertices.iter().flatten().copied().collect();
    let mut mesh = Mesh::from_flat(&xy, &tri, nodes.first_index as i32).map_err(ReadError::Mesh)?;
    mesh.set_triangle_markers(&region).map_err(ReadError::Mesh)?;
    Ok(mesh)
}

/// A `.poly` file: the PSLG, the numbering of its first vertex and the
/// vertex boundary markers (0 where the file has none).
pub struct PolyFile {
    pub pslg: Pslg,
    pub first_index: i64,
    pub point_markers: Vec<i32>,
}

/// Reads a Triangle `.poly` file. A file whose vertex section is empty (count
/// 0) takes its vertices from `nodes` (the sibling `.node` file). Blank lines,
/// `#` comments and CRLF line endings are accepted; the optional region
/// section may give `x y attribute` with or without a maximum area. The PSLG
/// itself is checked by [`Mesh::from_pslg`], not here.
pub fn read_poly(file: &str, text: &str, nodes: Option<&NodeFile>) -> Result<PolyFile, ReadError> {
    let syntax = |line: usize, message: String| ReadError::Syntax { file: file.into(), line, message };
    let mut it = lines(text).peekable();
    let (l0, head) = it.next().ok_or_else(|| syntax(1, "empty file".into()))?;
    let n: usize = parse(file, l0, head.first(), "vertex count")?;
    let mut out = PolyFile { pslg: Pslg::default(), first_index: 0, point_markers: Vec::new() };
    if n == 0 {
        let nodes = nodes.ok_or_else(|| syntax(l0, "no vertices here and no .node file given".into()))?;
        out.pslg.points = nodes.vertices.clone();
        out.point_markers = nodes.markers.clone();
        out.first_index = nodes.first_index;
    } else {
        let mut node_text = String::new();
        // The vertex section has the layout of a .node file: reuse its reader
        // on exactly those lines (line numbers kept by padding).
        let mut last = l0;
        node_text.push_str(&"\n".repeat(l0 - 1));
        node_text.push_str(&head.join(" "));
        for _ in 0..n {
            let Some((l, w)) = it.next() else { break };
            node_text.push_str(&"\n".repeat(l - last));
            node_text.push_str(&w.join(" "));
            last = l;
        }
        let nf = read_node(file, &node_text)?;
        out.pslg.points = nf.vertices;
        out.point_markers = nf.markers;
        out.first_index = nf.first_index;
    }
    let base = out.first_index;
    let count = out.pslg.points.len() as i64;
    let (ls, shead) = it.next().ok_or_else(|| syntax(l0, "missing segment section".into()))?;
    let ns: usize = parse(file, ls, shead.first(), "segment count")?;
    let seg_marker = parse::<usize>(file, ls, shead.get(1), "marker flag").unwrap_or(0) == 1;
    for k in 0..ns {
        let (l, w) =
            it.next().ok_or_else(|| syntax(ls, format!("header promises {ns} segments, file ends after {k}")))?;
        let mut ends = [0u32; 2];
        for (e, end) in ends.iter_mut().enumerate() {
            let v: i64 = parse(file, l, w.get(1 + e), "segment endpoint")?;
            if v < base || v >= base + count {
                return Err(syntax(l, format!("segment endpoint {v} is not a vertex ({count} vertices from {base})")));
            }
            *end = (v - base) as u32;
        }
        out.pslg.segments.push(ends);
        out.pslg.segment_markers.push(if seg_marker { parse(file, l, w.get(3), "segment marker")? } else { 0 });
    }
    let (lh, hhead) = it.next().ok_or_else(|| syntax(ls, "missing hole section".into()))?;
    let nh: usize = parse(file, lh, hhead.first(), "hole count")?;
    for k in 0..nh {
        let (l, w) = it.next().ok_or_else(|| syntax(lh, format!("header promises {nh} holes, file ends after {k}")))?;
        out.pslg.holes.push([parse(file, l, w.get(1), "hole x")?, parse(file, l, w.get(2), "hole y")?]);
    }
    if let Some((lr, rhead)) = it.next() {
        let nr: usize = parse(file, lr, rhead.first(), "region count")?;
        for k in 0..nr {
            let (l, w) =
                it.next().ok_or_else(|| syntax(lr, format!("header promises {nr} regions, file ends after {k}")))?;
            let point = [parse(file, l, w.get(1), "region x")?, parse(file, l, w.get(2), "region y")?];
            let id: f64 = parse(file, l, w.get(3), "region attribute")?;
            let max_area = if w.len() > 4 { parse(file, l, w.get(4), "region maximum area")? } else { -1.0 };
            out.pslg.regions.push(Region { point, id: id as i32, max_area });
        }
    }
    Ok(out)
}

/// One per-triangle measure of [`crate::quality::TriangleQuality`].
type Measure = fn(&crate::quality::TriangleQuality) -> f64;

/// Writes `mesh` as a legacy VTK file (ASCII, version 3.0, `POLYDATA`: read
/// it with `vtkPolyDataReader` or open it in ParaView): the vertices (z = 0)
/// and the triangles as `POLYGONS`, with cell data per triangle: `region`
/// (the triangle marker), `parent` (0-based, see [`Mesh::triangle_parent`]),
/// and lepp's [`crate::quality::triangle_quality`] measures `min_angle`,
/// `max_angle` (degrees), `aspect_ratio` and `radius_ratio`, which are
/// vtkMeshQuality's `MinAngle`, `MaxAngle`, `AspectRatio` and `RadiusRatio`.
/// Numbers are written in the shortest form that reads back exactly.
/// Unused vertices are written too (vertex `i` is point `i`).
pub fn write_vtk(mesh: &Mesh, out: &mut impl std::io::Write) -> std::io::Result<()> {
    use std::io::Write;
    let nv = mesh.num_vertices();
    let nt = mesh.num_triangles();
    let mut w = std::io::BufWriter::new(out);
    writeln!(w, "# vtk DataFile Version 3.0")?;
    writeln!(w, "lepp mesh: {nv} vertices, {nt} triangles")?;
    writeln!(w, "ASCII")?;
    writeln!(w, "DATASET POLYDATA")?;
    writeln!(w, "POINTS {nv} double")?;
    for p in mesh.vertices() {
        writeln!(w, "{:e} {:e} 0", p[0], p[1])?;
    }
    writeln!(w, "POLYGONS {nt} {}", 4 * nt)?;
    for t in mesh.triangles() {
        writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?;
    }
    writeln!(w, "CELL_DATA {nt}")?;
    let ints: [(&str, &dyn Fn(u32) -> i64); 2] =
        [("region", &|t| i64::from(mesh.triangle_marker(t))), ("parent", &|t| i64::from(mesh.triangle_parent(t)))];
    for (name, value) in ints {
        writeln!(w, "SCALARS {name} int 1\nLOOKUP_TABLE default")?;
        for t in 0..nt as u32 {
            writeln!(w, "{}", value(t))?;
        }
    }
    let q: Vec<crate::quality::TriangleQuality> =
        (0..nt as u32).map(|t| crate::quality::triangle_quality(&mesh.points(t))).collect();
    let reals: [(&str, Measure); 4] = [
        ("min_angle", |q| q.min_angle),
        ("max_angle", |q| q.max_angle),
        ("aspect_ratio", |q| q.aspect_ratio),
        ("radius_ratio", |q| q.radius_ratio),
    ];
    for (name, value) in reals {
        writeln!(w, "SCALARS {name} double 1\nLOOKUP_TABLE default")?;
        for x in &q {
            writeln!(w, "{:e}", value(x))?;
        }
    }
    w.flush()
}

/// Writes `mesh` as Triangle's `.node` and `.ele` files, numbered from 1 as
/// Triangle does by default. Vertex boundary markers: the marker of an
/// incident boundary or constrained edge with a non-zero marker, else 1 on
/// the boundary, else 0 (Triangle's convention). Each triangle carries its
/// region (triangle marker) as one attribute. Numbers are written in the
/// shortest form that reads back exactly, so [`read_node`] + [`read_ele`]
/// give back the same vertices, triangles and regions.
pub fn write_node_ele(
    mesh: &Mesh,
    node: &mut impl std::io::Write,
    ele: &mut impl std::io::Write,
) -> std::io::Result<()> {
    use std::io::Write;
    let mut marker = vec![0i32; mesh.num_vertices()];
    for t in 0..mesh.num_triangles() as u32 {
        let v = mesh.triangle(t);
        let (nb, em) = (mesh.neighbors(t), mesh.edge_markers(t));
        for i in 0..3 {
            let boundary = nb[i] == crate::mesh::NONE;
            for k in [v[(i + 1) % 3], v[(i + 2) % 3]] {
                let m = &mut marker[k as usize];
                if em[i] != 0 && (*m == 0 || *m == 1) {
                    *m = em[i];
                } else if boundary && *m == 0 {
                    *m = 1;
                }
            }
        }
    }
    let mut w = std::io::BufWriter::new(node);
    writeln!(w, "{} 2 0 1", mesh.num_vertices())?;
    for (i, p) in mesh.vertices().iter().enumerate() {
        writeln!(w, "{} {:?} {:?} {}", i + 1, p[0], p[1], marker[i])?;
    }
    w.flush()?;
    let mut w = std::io::BufWriter::new(ele);
    writeln!(w, "{} 3 1", mesh.num_triangles())?;
    for t in 0..mesh.num_triangles() as u32 {
        let v = mesh.triangle(t);
        writeln!(w, "{} {} {} {} {}", t + 1, v[0] + 1, v[1] + 1, v[2] + 1, mesh.triangle_marker(t))?;
    }
    w.flush()
}

/// The formats [`write_file`] writes, by the extension of the path.
pub const WRITE_FORMATS: &str = ".vtk, .vtu, .svg, .msh or .node";

/// Whether [`write_file`] knows the format `path`'s extension names.
pub fn writes_format(path: &std::path::Path) -> bool {
    matches!(path.extension().and_then(|e| e.to_str()), Some("vtk" | "vtu" | "svg" | "msh" | "node"))
}

/// Why [`write_file`] wrote nothing or not all of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum WriteError {
    /// The extension names no format lepp writes (see [`WRITE_FORMATS`]).
    UnknownFormat { path: String },
    /// A file could not be created or written (the system's reason).
    Io { path: String, message: String },
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            WriteError::UnknownFormat { path } if path.is_empty() => {
                write!(f, "the path is empty; the file name must end in {WRITE_FORMATS}")
            }
            WriteError::UnknownFormat { path } => {
                write!(f, "{path}: unknown output format; the file name must end in {WRITE_FORMATS}")
            }
            WriteError::Io { path, message } => write!(f, "writing {path}: {message}"),
        }
    }
}

impl std::error::Error for WriteError {}

/// Writes `mesh` in the format its extension names: `.vtk` (legacy VTK,
/// [`crate::vtk::write_legacy`]), `.vtu` (VTK XML, [`crate::vtk::write_vtu`]),
/// `.svg` ([`write_svg`], 800 units wide, coloured by `colour`), `.msh` (gmsh
/// MSH 4.1, [`crate::gmsh::write_msh`]) or `.node` (the `.node` and `.ele`
/// pair of [`write_node_ele`], the `.ele` next to it). Returns the files
/// written. An unknown extension writes nothing.
pub fn write_file(
    mesh: &Mesh,
    path: &std::path::Path,
    colour: SvgColour,
) -> Result<Vec<std::path::PathBuf>, WriteError> {
    if !writes_format(path) {
        return Err(WriteError::UnknownFormat { path: path.display().to_string() });
    }
    let ext = path.extension().and_then(|e| e.to_str());
    let io = |p: &std::path::Path| {
        let path = p.display().to_string();
        move |e: std::io::Error| WriteError::Io { path: path.clone(), message: e.to_string() }
    };
    let create = |p: &std::path::Path| std::fs::File::create(p).map_err(io(p));
    let mut file = create(path)?;
    let mut written = vec![path.to_path_buf()];
    match ext {
        Some("vtk") => crate::vtk::write_legacy(mesh, &mut file),
        Some("vtu") => crate::vtk::write_vtu(mesh, &mut file),
        Some("svg") => write_svg(mesh, colour, 800.0, &mut file),
        Some("msh") => crate::gmsh::write_msh(mesh, &mut file),
        _ => {
            let ele = path.with_extension("ele");
            let mut ele_file = create(&ele)?;
            written.push(ele);
            write_node_ele(mesh, &mut file, &mut ele_file)
        }
    }
    .map_err(io(path))?;
    Ok(written)
}

/// How [`write_svg`] colours the triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SvgColour {
    /// Smallest angle: red at 0°, through yellow at 30°, to green at 60°.
    MinAngle,
    /// Region id (triangle marker), one hue per id.
    Region,
    /// Refinement level read from the triangle markers (the caller stores
    /// each triangle's level there, e.g. bisections since the input mesh):
    /// pale yellow at 0 through green to dark blue at `max` and above.
    Level { max: i32 },
}

/// Writes `mesh` as an SVG picture `width` pixels wide (y up, as in the
/// mesh), triangles filled by `colour` with thin edges; constrained edges and
/// boundary edges drawn thicker, so a reader sees segments and holes.
pub fn write_svg(mesh: &Mesh, colour: SvgColour, width: f64, out: &mut impl std::io::Write) -> std::io::Result<()> {
    use std::io::Write;
    // Over the vertices of triangles: unused vertices do not widen the picture.
    let (lo, hi) = crate::geometry::bounding_box(mesh.triangles().flatten().map(|v| mesh.vertices()[v as usize]));
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    let scale = width / span;
    let height = ((hi[1] - lo[1]) * scale).max(1.0);
    let xy = |p: [f64; 2]| ((p[0] - lo[0]) * scale + 4.0, (hi[1] - p[1]) * scale + 4.0);
    let stroke = (width / 1500.0).clamp(0.1, 0.6);
    let mut w = std::io::BufWriter::new(out);
    writeln!(
        w,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="0 0 {:.1} {:.1}">"#,
        width + 8.0,
        height + 8.0,
        width + 8.0,
        height + 8.0
    )?;
    writeln!(w, r#"<rect width="100%" height="100%" fill="white"/>"#)?;
    writeln!(w, r##"<g stroke="#333" stroke-width="{stroke:.2}" stroke-linejoin="round">"##)?;
    for t in 0..mesh.num_triangles() as u32 {
        let p = mesh.points(t).map(xy);
        let fill = match colour {
            SvgColour::MinAngle => angle_colour(crate::geometry::min_angle(&mesh.points(t)).to_degrees()),
            SvgColour::Region => region_colour(mesh.triangle_marker(t)),
            SvgColour::Level { max } => level_colour(mesh.triangle_marker(t), max),
        };
        writeln!(
            w,
            r#"<path d="M{:.2} {:.2}L{:.2} {:.2}L{:.2} {:.2}Z" fill="{fill}"/>"#,
            p[0].0, p[0].1, p[1].0, p[1].1, p[2].0, p[2].1
        )?;
    }
    writeln!(w, "</g>")?;
    writeln!(w, r#"<g stroke="black" stroke-width="{:.2}" stroke-linecap="round">"#, 4.0 * stroke)?;
    for t in 0..mesh.num_triangles() as u32 {
        let p = mesh.points(t);
        for (i, c) in crate::geometry::EDGE_CORNERS.iter().enumerate() {
            let n = mesh.neighbors(t)[i];
            // Each interior edge once (from its lower-numbered side).
            if n == crate::mesh::NONE || (mesh.is_constrained(t, i) && t < n) {
                let (a, b) = (xy(p[c[0]]), xy(p[c[1]]));
                writeln!(w, r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}"/>"#, a.0, a.1, b.0, b.1)?;
            }
        }
    }
    writeln!(w, "</g>\n</svg>")?;
    w.flush()
}

/// Red (0°) – yellow (30°) – green (60°).
fn angle_colour(deg: f64) -> String {
    let s = (deg / 60.0).clamp(0.0, 1.0);
    let (r, g) = if s < 0.5 { (255.0, 510.0 * s) } else { (510.0 * (1.0 - s), 255.0) };
    format!("rgb({:.0},{:.0},80)", r, g)
}

/// Pale yellow (level 0) – green – dark blue (level `max`), a sequential scale.
fn level_colour(level: i32, max: i32) -> String {
    let s = (f64::from(level) / f64::from(max.max(1))).clamp(0.0, 1.0);
    format!("hsl({:.0},70%,{:.0}%)", 60.0 + 180.0 * s, 85.0 - 55.0 * s)
}

/// A distinct pastel hue per region id (golden-angle steps).
fn region_colour(id: i32) -> String {
    let hue = (f64::from(id) * 137.508).rem_euclid(360.0);
    format!("hsl({hue:.0},55%,70%)")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each format by its extension; `.node` writes the pair, which reads
    /// back to the same mesh; an unknown extension or directory writes nothing.
    #[test]
    fn write_file_by_extension() {
        let mut m = crate::generate::random_delaunay(40, 7);
        m.mark(&[0, 3]).unwrap();
        m.refine();
        let dir = std::env::temp_dir().join(format!("lepp-write-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for ext in ["vtk", "vtu", "msh", "node", "svg"] {
            let path = dir.join(format!("m.{ext}"));
            let written = write_file(&m, &path, SvgColour::MinAngle).unwrap();
            assert_eq!(written.len(), if ext == "node" { 2 } else { 1 });
            assert!(written.iter().all(|p| std::fs::metadata(p).unwrap().len() > 0));
        }
        let node = std::fs::read_to_string(dir.join("m.node")).unwrap();
        let ele = std::fs::read_to_string(dir.join("m.ele")).unwrap();
        let nodes = read_node("m.node", &node).unwrap();
        let back = read_ele("m.ele", &ele, &nodes).unwrap();
        assert_eq!(back.vertices(), m.vertices());
        assert!((0..m.num_triangles() as u32).all(|t| back.triangle(t) == m.triangle(t)));
        let stl = dir.join("m.stl");
        assert!(matches!(write_file(&m, &stl, SvgColour::MinAngle), Err(WriteError::UnknownFormat { .. })));
        assert!(!stl.exists());
        let missing = dir.join("no-such-dir").join("m.vtk");
        let e = write_file(&m, &missing, SvgColour::MinAngle).unwrap_err();
        assert!(matches!(e, WriteError::Io { .. }) && e.to_string().contains("no-such-dir"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn writes_legacy_vtk() {
        let m = Mesh::from_triangles(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], &[[0, 1, 2], [0, 2, 3]])
            .unwrap();
        let mut out = Vec::new();
        write_vtk(&m, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("# vtk DataFile Version 3.0\n"), "{text}");
        assert!(text.contains("POINTS 4 double\n0e0 0e0 0\n1e0 0e0 0\n"), "{text}");
        assert!(text.contains("POLYGONS 2 8\n3 0 1 2\n3 0 2 3\nCELL_DATA 2\n"), "{text}");
        assert!(text.contains("SCALARS parent int 1\nLOOKUP_TABLE default\n0\n1\n"), "{text}");
        assert!(text.contains("SCALARS max_angle double 1\nLOOKUP_TABLE default\n9e1\n9e1\n"), "{text}");
    }

    #[test]
    fn svg_has_one_path_per_triangle() {
        let mut m = crate::generate::right_isosceles_grid(4);
        m.mark_near([0.3, 0.3], 0.1);
        m.refine();
        let mut out = Vec::new();
        write_svg(&m, SvgColour::MinAngle, 400.0, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.matches("<path ").count(), m.num_triangles());
        assert_eq!(text.matches("<line ").count(), 16, "the boundary: 4 sides of 4 edges");
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn reads_a_square() {
        let node = "4 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n# comment\n4 0 1 1\n";
        let ele = "2 3 1\n1 1 2 3 5\n2 1 3 4 5\n";
        let nodes = read_node("sq.node", node).unwrap();
        assert_eq!(nodes.first_index, 1);
        let m = read_ele("sq.ele", ele, &nodes).unwrap();
        assert_eq!(m.num_triangles(), 2);
        assert_eq!([m.triangle_marker(0), m.triangle_marker(1)], [5, 5]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = read_node("x.node", "3 2 0 0\n0 0 0\n1 1 zero\n").err().unwrap();
        assert_eq!(e.to_string(), "x.node:3: y: cannot read \"zero\"");
        let e = read_node("x.node", "3 2 0 0\n0 0 0\n").err().unwrap();
        assert!(e.to_string().contains("promises 3 vertices"), "{e}");
    }

    #[test]
    fn reads_a_poly_file() {
        let text = "# square with a hole\r\n4 2 0 1\r\n\r\n1 0 0 1\r\n2 1 0 1\r\n3 1 1 1\r\n4 0 1 1\r\n\
                    4 1\r\n1 1 2 5\r\n2 2 3 5\r\n3 3 4 6\r\n4 4 1 6\r\n0\r\n1\r\n1 0.5 0.5 7 0.01\r\n";
        let p = read_poly("sq.poly", text, None).unwrap();
        assert_eq!(p.first_index, 1);
        assert_eq!(p.pslg.segments[3], [3, 0]);
        assert_eq!(p.pslg.segment_markers, vec![5, 5, 6, 6]);
        assert_eq!(p.pslg.regions, vec![Region { point: [0.5, 0.5], id: 7, max_area: 0.01 }]);
        let bad = text.replace("3 3 4 6", "3 3 9 6");
        let e = read_poly("sq.poly", &bad, None).err().unwrap();
        assert!(e.to_string().starts_with("sq.poly:11: segment endpoint 9"), "{e}");
        let bad = text.replace("2 1 0 1", "2 1 x 1");
        let e = read_poly("sq.poly", &bad, None).err().unwrap();
        assert!(e.to_string().starts_with("sq.poly:5: y"), "{e}");
    }

    #[test]
    fn node_ele_round_trip() {
        let mut p = crate::generate::pslg_square_with_holes(2);
        p.regions.push(Region { point: [1e-3, 1e-3], id: 4, max_area: -1.0 });
        let mut m = Mesh::from_pslg(&p).unwrap();
        m.refine_quality(&crate::QualityParams { min_angle_deg: 25.0, max_area: 0.01, ..Default::default() }).unwrap();
        m.mark_near([0.3, 0.7], 0.1);
        m.refine();
        let (mut node, mut ele) = (Vec::new(), Vec::new());
        write_node_ele(&m, &mut node, &mut ele).unwrap();
        let node = String::from_utf8(node).unwrap();
        assert!(node.starts_with(&format!("{} 2 0 1\n1 ", m.num_vertices())), "{node}");
        let nodes = read_node("m.node", &node).unwrap();
        assert_eq!(nodes.first_index, 1);
        assert_eq!(nodes.vertices, m.vertices());
        assert!(nodes.markers.iter().any(|&k| k != 0));
        let back = read_ele("m.ele", std::str::from_utf8(&ele).unwrap(), &nodes).unwrap();
        assert_eq!(back.num_triangles(), m.num_triangles());
        for t in 0..m.num_triangles() as u32 {
            assert_eq!(back.triangle(t), m.triangle(t));
            assert_eq!(back.triangle_marker(t), m.triangle_marker(t));
        }
        assert!((0..m.num_triangles() as u32).any(|t| m.triangle_marker(t) == 4));
    }
}
