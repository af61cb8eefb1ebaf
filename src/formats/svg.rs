//! SVG pictures of a mesh: triangles filled by smallest angle, region or
//! refinement level; boundary and constrained edges drawn thicker.

use crate::mesh::Mesh;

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
