//! The pictures of `lepp-demo` that are charts, not meshes: the log-log
//! convergence plot and the smallest-angle histograms, as SVG text.

use crate::fem::Step;
use lepp::Mesh;

/// The log-log convergence plot: energy error and estimator against the
/// unknowns, with the optimal slope N^(-1/2) through the last error.
pub fn convergence_svg(h: &[Step], rate: f64, uni: &[Step], uni_rate: f64) -> String {
    use std::fmt::Write;
    let (w, ht, m) = (640.0, 480.0, 70.0);
    let xs: Vec<f64> = h.iter().map(|s| (s.unknowns as f64).log10()).collect();
    let ys: Vec<f64> = h
        .iter()
        .flat_map(|s| [s.error.log10(), s.estimator.log10()])
        .chain(uni.iter().map(|s| s.error.log10()))
        .collect();
    let all_x = xs.iter().copied().chain(uni.iter().map(|s| (s.unknowns as f64).log10()));
    let (x0, x1) =
        (all_x.clone().fold(f64::INFINITY, f64::min).floor(), all_x.fold(f64::NEG_INFINITY, f64::max).ceil());
    let (y0, y1) = (
        ys.iter().copied().fold(f64::INFINITY, f64::min).floor(),
        ys.iter().copied().fold(f64::NEG_INFINITY, f64::max).ceil(),
    );
    let (x1, y1) = (x1.max(x0 + 1.0), y1.max(y0 + 1.0));
    let px = |x: f64| m + (x - x0) / (x1 - x0) * (w - 1.5 * m);
    let py = |y: f64| ht - m - (y - y0) / (y1 - y0) * (ht - 1.5 * m);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{ht}" viewBox="0 0 {w} {ht}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r#"<rect width="{w}" height="{ht}" fill="white"/>"#);
    // Decade grid and labels.
    for d in x0 as i32..=x1 as i32 {
        let x = px(f64::from(d));
        let _ = writeln!(o, r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/>"##, py(y0), py(y1));
        let _ = writeln!(o, r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">1e{d}</text>"#, py(y0) + 18.0);
    }
    for d in y0 as i32..=y1 as i32 {
        let y = py(f64::from(d));
        let _ = writeln!(o, r##"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/>"##, px(x0), px(x1));
        let _ = writeln!(o, r#"<text x="{:.1}" y="{:.1}" text-anchor="end">1e{d}</text>"#, px(x0) - 6.0, y + 4.0);
    }
    let _ = writeln!(
        o,
        r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="black"/>"#,
        px(x0),
        py(y1),
        px(x1) - px(x0),
        py(y0) - py(y1)
    );
    let _ = writeln!(
        o,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">unknowns N</text>"#,
        0.5 * (px(x0) + px(x1)),
        ht - 18.0
    );
    let _ = writeln!(
        o,
        r#"<text x="18" y="{:.1}" text-anchor="middle" transform="rotate(-90 18 {:.1})">energy norm</text>"#,
        0.5 * (py(y0) + py(y1)),
        0.5 * (py(y0) + py(y1))
    );
    let _ = writeln!(
        o,
        r#"<text x="{:.1}" y="22" text-anchor="middle">L-shape, adaptive P1 with Lepp-Bisection: fitted rate {rate:.3}</text>"#,
        w / 2.0
    );
    // Optimal slope through the last error point, across the plot.
    let (lx, ly) = (*xs.last().unwrap(), h.last().unwrap().error.log10());
    let at = |x: f64| ly - 0.5 * (x - lx);
    let _ = writeln!(
        o,
        r##"<clipPath id="plot"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}"/></clipPath><line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#888" stroke-dasharray="6 4" clip-path="url(#plot)"/>"##,
        px(x0),
        py(y1),
        px(x1) - px(x0),
        py(y0) - py(y1),
        px(x0),
        py(at(x0)),
        px(x1),
        py(at(x1))
    );
    let uni_name = format!("uniform, error (rate {uni_rate:.2})");
    let series = [
        ("adaptive, energy error", "#c0392b", 0usize),
        ("adaptive, estimator", "#2471a3", 1),
        (uni_name.as_str(), "#7f8c8d", 2),
    ];
    for (name, colour, k) in series {
        let pts: Vec<String> = if k == 2 { uni } else { h }
            .iter()
            .map(|s| {
                let y = if k == 1 { s.estimator } else { s.error };
                format!("{:.1},{:.1}", px((s.unknowns as f64).log10()), py(y.log10()))
            })
            .collect();
        let _ = writeln!(o, r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#, pts.join(" "));
        for p in &pts {
            let (a, b) = p.split_once(',').unwrap();
            let _ = writeln!(o, r#"<circle cx="{a}" cy="{b}" r="3" fill="{colour}"/>"#);
        }
        let ly = 50.0 + 18.0 * k as f64;
        let lx = w - 290.0;
        let _ = writeln!(
            o,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{colour}" stroke-width="2"/><text x="{}" y="{}">{name}</text>"#,
            lx + 24.0,
            lx + 30.0,
            ly + 4.0
        );
    }
    let _ = writeln!(
        o,
        r##"<line x1="{}" y1="104" x2="{}" y2="104" stroke="#888" stroke-dasharray="6 4"/><text x="{}" y="108">optimal N^(-1/2)</text>"##,
        w - 290.0,
        w - 266.0,
        w - 260.0
    );
    o.push_str("</svg>\n");
    o
}

/// Bar chart of the smallest-angle histograms (5° bins, share of triangles)
/// of several meshes side by side.
pub fn angle_histogram_svg(title: &str, meshes: &[(&str, &Mesh)]) -> String {
    use std::fmt::Write;
    const COLOURS: [&str; 4] = ["#7f8c8d", "#27ae60", "#2471a3", "#c0392b"];
    let (w, ht, m) = (640.0, 400.0, 60.0);
    let hists: Vec<Vec<f64>> = meshes
        .iter()
        .map(|(_, mesh)| {
            let h = lepp::quality::angle_histogram(mesh, 5.0);
            let n = mesh.num_triangles().max(1) as f64;
            h.iter().map(|&c| c as f64 / n).collect()
        })
        .collect();
    let top = hists.iter().flatten().copied().fold(0.0, f64::max).max(1e-9);
    let top = (top * 10.0).ceil() / 10.0;
    let (pw, ph) = (w - 1.5 * m, ht - 2.0 * m);
    let bin = pw / 12.0;
    let bar = 0.8 * bin / meshes.len().max(1) as f64;
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{ht}" viewBox="0 0 {w} {ht}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r#"<rect width="{w}" height="{ht}" fill="white"/>"#);
    let _ = writeln!(o, r#"<text x="{}" y="22" text-anchor="middle">{title}</text>"#, w / 2.0);
    for k in 0..=4 {
        let f = top * f64::from(k) / 4.0;
        let y = ht - m - ph * f / top;
        let _ = writeln!(
            o,
            r##"<line x1="{m}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end">{:.0}%</text>"##,
            m + pw,
            m - 6.0,
            y + 4.0,
            100.0 * f
        );
    }
    for (s, h) in hists.iter().enumerate() {
        for (i, &f) in h.iter().enumerate() {
            let x = m + bin * i as f64 + 0.1 * bin + bar * s as f64;
            let bh = ph * f / top;
            let _ = writeln!(
                o,
                r#"<rect x="{x:.1}" y="{:.1}" width="{bar:.1}" height="{bh:.1}" fill="{}"/>"#,
                ht - m - bh,
                COLOURS[s % COLOURS.len()]
            );
        }
    }
    for i in 0..=12 {
        let x = m + bin * f64::from(i);
        let _ = writeln!(o, r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#, ht - m + 18.0, 5 * i);
    }
    let _ = writeln!(
        o,
        r#"<line x1="{m}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="black"/><text x="{:.1}" y="{:.1}" text-anchor="middle">smallest angle of the triangle [degrees]</text>"#,
        ht - m,
        m + pw,
        ht - m,
        m + pw / 2.0,
        ht - 16.0
    );
    for (s, (name, mesh)) in meshes.iter().enumerate() {
        let y = 48.0 + 18.0 * s as f64;
        let _ = writeln!(
            o,
            r#"<rect x="{m}" y="{:.1}" width="14" height="10" fill="{}"/><text x="{}" y="{y:.1}">{name} ({} triangles)</text>"#,
            y - 10.0,
            COLOURS[s % COLOURS.len()],
            m + 20.0,
            mesh.num_triangles()
        );
    }
    o.push_str("</svg>\n");
    o
}
