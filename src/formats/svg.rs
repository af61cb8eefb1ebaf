//! SVG pictures of a mesh: triangles filled by smallest angle, region or
//! refinement level; boundary and constrained edges drawn thicker.

use crate::mesh::Mesh;
use crate::tetmesh::TetMesh;

/// How [`write_svg`] colours the triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SvgColour {
    /// Smallest angle: red at 0°, through yellow at 30°, to green at 60°.
    #[default]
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

    #[test]
    fn svg_has_one_path_per_triangle() {
        let mut m = crate::generate::right_isosceles_grid(4);
        m.mark_near([0.3, 0.3], 0.1).unwrap();
        m.refine();
        let mut out = Vec::new();
        write_svg(&m, SvgColour::MinAngle, 400.0, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.matches("<path ").count(), m.num_triangles());
        assert_eq!(text.matches("<line ").count(), 16, "the boundary: 4 sides of 4 edges");
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    }
}

/// Writes the boundary surface of a tetrahedral mesh as an SVG picture
/// `width` pixels wide, seen from the direction `view` (toward the viewer):
/// the boundary faces that face the viewer, far ones first, each filled by
/// `colour` of its tetrahedron and shaded by its angle to the light, so a
/// reader sees the surface's shape. [`SvgColour::MinAngle`] colours by the
/// smallest dihedral angle (red at 0°, yellow at 35°, green at 70.5°, the
/// regular tetrahedron's), [`SvgColour::Region`] by region, and
/// [`SvgColour::Level`] by `levels[t]` (one per tetrahedron).
pub fn write_tet_svg(
    mesh: &TetMesh,
    colour: SvgColour,
    levels: &[i32],
    view: [f64; 3],
    width: f64,
    out: &mut impl std::io::Write,
) -> std::io::Result<()> {
    use std::io::Write;
    let d = unit(view);
    // Screen axes: `right` horizontal (perpendicular to z and the view), `up`.
    let right = unit(if d[0].abs() + d[1].abs() > 1e-9 { [-d[1], d[0], 0.0] } else { [1.0, 0.0, 0.0] });
    let up = cross(d, right);
    let faces = visible_faces(mesh, d);
    let project = |p: [f64; 3]| [dot(p, right), dot(p, up)];
    let (lo, hi) = crate::geometry::bounding_box(faces.iter().flat_map(|f| f.corners.map(project)));
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    let scale = width / span;
    let height = ((hi[1] - lo[1]) * scale).max(1.0);
    let xy = |p: [f64; 3]| {
        let q = project(p);
        ((q[0] - lo[0]) * scale + 4.0, (hi[1] - q[1]) * scale + 4.0)
    };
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
    let stroke = (width / 2000.0).clamp(0.05, 0.4);
    writeln!(w, r##"<g stroke="#222" stroke-width="{stroke:.2}" stroke-linejoin="round">"##)?;
    for f in &faces {
        let t = f.tet;
        let [h, s, l] = match colour {
            SvgColour::MinAngle => {
                let a = crate::tet_quality::min_dihedral_angle(&mesh.points(t));
                [120.0 * (a / crate::tet_quality::REGULAR_DIHEDRAL_DEG).clamp(0.0, 1.0), 75.0, 55.0]
            }
            SvgColour::Region => [(f64::from(mesh.region(t)) * 137.508).rem_euclid(360.0), 55.0, 70.0],
            SvgColour::Level { max } => {
                let s =
                    (f64::from(levels.get(t as usize).copied().unwrap_or(0)) / f64::from(max.max(1))).clamp(0.0, 1.0);
                [60.0 + 180.0 * s, 70.0, 85.0 - 55.0 * s]
            }
        };
        // Lambert shading toward a light over the viewer's left shoulder.
        let light = unit([
            d[0] - 0.3 * right[0] + 0.4 * up[0],
            d[1] - 0.3 * right[1] + 0.4 * up[1],
            d[2] - 0.3 * right[2] + 0.4 * up[2],
        ]);
        let shade = 0.55 + 0.45 * dot(f.normal, light).max(0.0);
        let [a, b, c] = f.corners.map(xy);
        writeln!(
            w,
            r#"<path d="M{:.2} {:.2}L{:.2} {:.2}L{:.2} {:.2}Z" fill="hsl({h:.0},{s:.0}%,{:.0}%)"/>"#,
            a.0,
            a.1,
            b.0,
            b.1,
            c.0,
            c.1,
            l * shade
        )?;
    }
    writeln!(w, "</g>\n</svg>")?;
    w.flush()
}

/// A boundary face facing the viewer: its corners (counter-clockwise seen
/// from outside), unit outward normal and tetrahedron.
struct Face {
    corners: [[f64; 3]; 3],
    normal: [f64; 3],
    tet: u32,
}

/// The boundary faces whose outward normal points toward `d`, far ones
/// first (the painter's order).
fn visible_faces(mesh: &TetMesh, d: [f64; 3]) -> Vec<Face> {
    let mut faces = Vec::new();
    for t in 0..mesh.num_tetrahedra() as u32 {
        let p = mesh.points(t);
        for (i, f) in crate::tetmesh::FACE_CORNERS.iter().enumerate() {
            if mesh.neighbors(t)[i] != crate::tetmesh::NONE {
                continue;
            }
            let corners = f.map(|c| p[c]);
            let n = cross(sub(corners[1], corners[0]), sub(corners[2], corners[0]));
            if dot(n, d) > 0.0 {
                faces.push(Face { corners, normal: unit(n), tet: t });
            }
        }
    }
    let depth = |f: &Face| f.corners.iter().map(|&c| dot(c, d)).sum::<f64>();
    faces.sort_by(|a, b| depth(a).total_cmp(&depth(b)));
    faces
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    if n > 0.0 {
        a.map(|c| c / n)
    } else {
        a
    }
}

#[cfg(test)]
mod tet_tests {
    use super::*;

    /// A cube seen from a corner shows three of its six sides: half of its
    /// boundary faces, each once.
    #[test]
    fn tet_svg_shows_the_faces_toward_the_viewer() {
        let m = crate::generate::kuhn_cube(2, 0.0, 0);
        let boundary = (0..m.num_tetrahedra() as u32)
            .map(|t| m.neighbors(t).iter().filter(|&&n| n == crate::tetmesh::NONE).count())
            .sum::<usize>();
        let mut out = Vec::new();
        write_tet_svg(&m, SvgColour::MinAngle, &[], [1.0, 1.0, 1.0], 300.0, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(boundary, 6 * 8);
        assert_eq!(text.matches("<path ").count(), boundary / 2);
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    }
}
