//! `lepp demo`: the adaptive finite-element loop of examples-c/poisson_lshape.c
//! through the Rust API, on a built-in L-shaped domain, with pictures.
//!
//!   -Δu = 0 on Ω = (-1,1)² \ [0,1)×(-1,0],  u = r^(2/3) sin(2θ/3) on ∂Ω.
//!
//! Initial mesh: `Mesh::from_pslg` + `refine_quality` (Lepp-Delaunay). Loop:
//! P1 solve (CSR, conjugate gradients with symmetric Gauss-Seidel), residual
//! jump estimator, Dörfler marking θ = 0.5, `Mesh::mark` + `refine`
//! (Lepp-Bisection), transfer of the solution through `vertex_parents` as the
//! next initial guess.

use crate::{check_flags, option, CliError};
use lepp::formats::{write_svg, SvgColour};
use lepp::{Mesh, Pslg, QualityParams, NONE};
use std::f64::consts::PI;
use std::path::Path;
use std::time::Instant;

fn u_exact(p: [f64; 2]) -> f64 {
    let r = p[0].hypot(p[1]);
    if r == 0.0 {
        0.0
    } else {
        r.powf(2.0 / 3.0) * (2.0 / 3.0 * polar_angle(p)).sin()
    }
}

fn polar_angle(p: [f64; 2]) -> f64 {
    let t = p[1].atan2(p[0]);
    if t < 0.0 {
        t + 2.0 * PI
    } else {
        t
    }
}

fn grad_exact(p: [f64; 2]) -> [f64; 2] {
    let (r, t) = (p[0].hypot(p[1]), polar_angle(p));
    let c = 2.0 / 3.0 * r.powf(-1.0 / 3.0);
    [-c * (t / 3.0).sin(), c * (t / 3.0).cos()]
}

/// The L with its re-entrant corner at the origin, one marker per side (1..6).
pub fn lshape() -> Pslg {
    Pslg {
        points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [0.0, -1.0]],
        segments: (0..6).map(|i| [i, (i + 1) % 6]).collect(),
        segment_markers: (1..=6).collect(),
        ..Pslg::default()
    }
}

/// The mesh as the FEM code sees it.
struct Fe {
    xy: Vec<[f64; 2]>,
    tri: Vec<[u32; 3]>,
    nbr: Vec<[u32; 3]>,
    /// Unknown number of each vertex, or `u32::MAX` for Dirichlet / unused vertices.
    dof: Vec<u32>,
    n: usize,
}

impl Fe {
    fn new(mesh: &Mesh) -> Result<Fe, CliError> {
        let nt = mesh.num_triangles() as u32;
        let tri: Vec<[u32; 3]> = (0..nt).map(|t| mesh.triangle(t)).collect();
        let nbr: Vec<[u32; 3]> = (0..nt).map(|t| mesh.neighbors(t)).collect();
        const UNUSED: u32 = u32::MAX - 1;
        let mut dof = vec![UNUSED; mesh.num_vertices()];
        for t in &tri {
            for &v in t {
                dof[v as usize] = 0;
            }
        }
        for t in 0..nt {
            let (v, em) = (tri[t as usize], mesh.edge_markers(t));
            for i in 0..3 {
                if nbr[t as usize][i] == NONE && em[i] == 0 {
                    return Err(CliError::Failed(format!("boundary edge {i} of triangle {t} lost its marker")));
                }
                if em[i] != 0 {
                    dof[v[(i + 1) % 3] as usize] = u32::MAX;
                    dof[v[(i + 2) % 3] as usize] = u32::MAX;
                }
            }
        }
        let mut n = 0;
        for d in &mut dof {
            *d = if *d == 0 {
                n += 1;
                n as u32 - 1
            } else {
                u32::MAX
            };
        }
        Ok(Fe { xy: mesh.vertices().to_vec(), tri, nbr, dof, n })
    }

    /// Twice the area and the hat-function gradients times it.
    fn hat(&self, t: usize) -> (f64, [f64; 3], [f64; 3]) {
        let p = self.tri[t].map(|v| self.xy[v as usize]);
        let (mut bx, mut by) = ([0.0; 3], [0.0; 3]);
        for i in 0..3 {
            let (a, b) = (p[(i + 1) % 3], p[(i + 2) % 3]);
            bx[i] = a[1] - b[1];
            by[i] = b[0] - a[0];
        }
        ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]), bx, by)
    }

    fn grad(&self, u: &[f64], t: usize) -> [f64; 2] {
        let (a2, bx, by) = self.hat(t);
        let mut g = [0.0; 2];
        for i in 0..3 {
            let ui = u[self.tri[t][i] as usize];
            g[0] += ui * bx[i] / a2;
            g[1] += ui * by[i] / a2;
        }
        g
    }
}

/// Symmetric sparse matrix in CSR with sorted columns.
struct Csr {
    row: Vec<usize>,
    col: Vec<u32>,
    val: Vec<f64>,
    diag: Vec<usize>,
}

impl Csr {
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = (self.row[i]..self.row[i + 1]).map(|k| self.val[k] * x[self.col[k] as usize]).sum();
        }
    }

    /// z = M⁻¹ r, M the symmetric Gauss-Seidel preconditioner.
    fn sgs(&self, r: &[f64], z: &mut [f64]) {
        let n = r.len();
        for i in 0..n {
            let mut s = r[i];
            for k in self.row[i]..self.diag[i] {
                s -= self.val[k] * z[self.col[k] as usize];
            }
            z[i] = s / self.val[self.diag[i]];
        }
        for i in (0..n).rev() {
            let mut s = 0.0;
            for k in self.diag[i] + 1..self.row[i + 1] {
                s += self.val[k] * z[self.col[k] as usize];
            }
            z[i] -= s / self.val[self.diag[i]];
        }
    }
}

/// Stiffness matrix on the free vertices and the lifted Dirichlet data.
fn assemble(fe: &Fe, u: &[f64]) -> (Csr, Vec<f64>) {
    let mut trip: Vec<(u32, u32, f64)> = Vec::with_capacity(9 * fe.tri.len());
    let mut b = vec![0.0; fe.n];
    for t in 0..fe.tri.len() {
        let (a2, bx, by) = fe.hat(t);
        for k in 0..3 {
            let i = fe.dof[fe.tri[t][k] as usize];
            if i == u32::MAX {
                continue;
            }
            for l in 0..3 {
                let kij = (bx[k] * bx[l] + by[k] * by[l]) / (2.0 * a2);
                let j = fe.dof[fe.tri[t][l] as usize];
                if j == u32::MAX {
                    b[i as usize] -= kij * u[fe.tri[t][l] as usize];
                } else {
                    trip.push((i, j, kij));
                }
            }
        }
    }
    trip.sort_unstable_by_key(|&(i, j, _)| (i, j));
    let mut a = Csr { row: vec![0], col: Vec::new(), val: Vec::new(), diag: vec![0; fe.n] };
    for (i, j, v) in trip {
        while a.row.len() <= i as usize {
            a.row.push(a.col.len());
        }
        if a.col.len() > *a.row.last().unwrap() && *a.col.last().unwrap() == j {
            *a.val.last_mut().unwrap() += v;
        } else {
            a.col.push(j);
            a.val.push(v);
        }
    }
    while a.row.len() <= fe.n {
        a.row.push(a.col.len());
    }
    for i in 0..fe.n {
        a.diag[i] = (a.row[i]..a.row[i + 1]).find(|&k| a.col[k] as usize == i).expect("diagonal entry");
    }
    (a, b)
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// Preconditioned CG from the guess in `x`; stops when the Hestenes-Stiefel
/// estimate of the algebraic energy error (last 10 steps) is below
/// `energy_tol`, or ||r|| <= 1e-10 ||b||. Returns the iterations, None if
/// `max_iter` was not enough.
fn pcg(a: &Csr, b: &[f64], x: &mut [f64], energy_tol: f64, max_iter: usize) -> Option<usize> {
    const DELAY: usize = 10;
    let n = b.len();
    let (mut r, mut z, mut q) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    a.apply(x, &mut q);
    for i in 0..n {
        r[i] = b[i] - q[i];
    }
    let stop = 1e-10 * dot(b, b).sqrt();
    if dot(&r, &r).sqrt() <= stop {
        return Some(0);
    }
    a.sgs(&r, &mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let mut gamma = [0.0; DELAY];
    for it in 1..=max_iter {
        a.apply(&p, &mut q);
        let alpha = rz / dot(&p, &q);
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * q[i];
        }
        gamma[it % DELAY] = alpha * rz;
        if it >= DELAY && gamma.iter().sum::<f64>() <= energy_tol * energy_tol {
            return Some(it);
        }
        if dot(&r, &r).sqrt() <= stop {
            return Some(it);
        }
        a.sgs(&r, &mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..n {
            p[i] = z[i] + beta * p[i];
        }
    }
    None
}

/// Dirichlet values from the exact solution, then CG on the free vertices
/// from the values `u` holds there.
fn solve(fe: &Fe, u: &mut [f64], energy_tol: f64) -> Option<usize> {
    for (v, &d) in fe.dof.iter().enumerate() {
        if d == u32::MAX {
            u[v] = u_exact(fe.xy[v]);
        }
    }
    let (a, b) = assemble(fe, u);
    let mut x = vec![0.0; fe.n];
    for (v, &d) in fe.dof.iter().enumerate() {
        if d != u32::MAX {
            x[d as usize] = u[v];
        }
    }
    let it = pcg(&a, &b, &mut x, energy_tol, 20_000);
    for (v, &d) in fe.dof.iter().enumerate() {
        if d != u32::MAX {
            u[v] = x[d as usize];
        }
    }
    it
}

/// Residual (jump) estimator: η_T² = ½ Σ_{interior edges} h_E² [∂u_h/∂n]².
fn estimate(fe: &Fe, u: &[f64]) -> Vec<f64> {
    let grad: Vec<[f64; 2]> = (0..fe.tri.len()).map(|t| fe.grad(u, t)).collect();
    (0..fe.tri.len())
        .map(|t| {
            let mut e = 0.0;
            for i in 0..3 {
                let nb = fe.nbr[t][i];
                if nb == NONE {
                    continue;
                }
                let a = fe.xy[fe.tri[t][(i + 1) % 3] as usize];
                let b = fe.xy[fe.tri[t][(i + 2) % 3] as usize];
                let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                let h = ex.hypot(ey);
                let g = grad[nb as usize];
                let jump = ((grad[t][0] - g[0]) * ey - (grad[t][1] - g[1]) * ex) / h;
                e += 0.5 * h * h * jump * jump;
            }
            e
        })
        .collect()
}

/// ∫_T |∇u - g|² by Dunavant's 7-point rule, cut towards the singular corner.
fn error2_on(p: [[f64; 2]; 3], g: [f64; 2], depth: u32) -> f64 {
    const A: [f64; 3] = [1.0 / 3.0, 0.059715871789770, 0.797426985353087];
    const B: [f64; 3] = [1.0 / 3.0, 0.470142064105115, 0.101286507323456];
    const W: [f64; 3] = [0.225, 0.132394152788506, 0.125939180544827];
    if depth > 0 && p.iter().any(|q| q[0] == 0.0 && q[1] == 0.0) {
        let m = |a: [f64; 2], b: [f64; 2]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let (m01, m12, m20) = (m(p[0], p[1]), m(p[1], p[2]), m(p[2], p[0]));
        return error2_on([p[0], m01, m20], g, depth - 1)
            + error2_on([m01, p[1], m12], g, depth - 1)
            + error2_on([m20, m12, p[2]], g, depth - 1)
            + error2_on([m01, m12, m20], g, depth - 1);
    }
    let area = 0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1])).abs();
    let mut s = 0.0;
    for o in 0..3 {
        for k in 0..if o == 0 { 1 } else { 3 } {
            let mut l = [B[o]; 3];
            l[k] = A[o];
            let x = [0, 1].map(|c| l[0] * p[0][c] + l[1] * p[1][c] + l[2] * p[2][c]);
            let ge = grad_exact(x);
            s += W[o] * ((ge[0] - g[0]).powi(2) + (ge[1] - g[1]).powi(2));
        }
    }
    area * s
}

fn energy_error(fe: &Fe, u: &[f64]) -> f64 {
    (0..fe.tri.len()).map(|t| error2_on(fe.tri[t].map(|v| fe.xy[v as usize]), fe.grad(u, t), 12)).sum::<f64>().sqrt()
}

/// Dörfler: the fewest triangles whose indicators sum to θ of the total.
fn doerfler(eta2: &[f64], theta: f64) -> Vec<u32> {
    let mut order: Vec<u32> = (0..eta2.len() as u32).collect();
    order.sort_unstable_by(|&a, &b| eta2[b as usize].total_cmp(&eta2[a as usize]));
    let total: f64 = eta2.iter().sum();
    let mut sum = 0.0;
    let mut n = 0;
    while n < order.len() && sum < theta * total {
        sum += eta2[order[n] as usize];
        n += 1;
    }
    order.truncate(n);
    order
}

/// One row of the convergence table.
struct Step {
    unknowns: usize,
    error: f64,
    estimator: f64,
    min_angle: f64,
    cg: usize,
    seconds: f64,
}

/// Least-squares slope of log error vs log unknowns over the last `k` steps.
fn fitted_rate(h: &[Step], k: usize) -> f64 {
    let s = &h[h.len() - k..];
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for st in s {
        let (x, y) = ((st.unknowns as f64).ln(), st.error.ln());
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    let k = k as f64;
    (k * sxy - sx * sy) / (k * sxx - sx * sx)
}

/// The log-log convergence plot: energy error and estimator against the
/// unknowns, with the optimal slope N^(-1/2) through the last error.
fn convergence_svg(h: &[Step], rate: f64, uni: &[Step], uni_rate: f64) -> String {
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

/// SOLVE -> ESTIMATE -> MARK -> REFINE -> TRANSFER until the unknowns reach
/// `target`, one table row per mesh. `uniform` marks every triangle instead
/// of Dörfler. `snapshot` sees each mesh with its number of unknowns.
fn run_loop(
    mesh: &mut Mesh,
    target: usize,
    uniform: bool,
    mut snapshot: impl FnMut(&Mesh, usize) -> Result<(), CliError>,
) -> Result<Vec<Step>, CliError> {
    let failed = |e: lepp::MeshError| CliError::Failed(e.to_string());
    println!(
        "{:>4} {:>9} {:>11} {:>11} {:>6} {:>7} {:>5} {:>8}",
        "step", "unknowns", "energy err", "estimator", "eff.", "min ang", "CG", "time [s]"
    );
    let start = Instant::now();
    let mut u = vec![0.0; mesh.num_vertices()];
    let mut hist: Vec<Step> = Vec::new();
    loop {
        let t0 = Instant::now();
        let fe = Fe::new(mesh)?;
        snapshot(mesh, fe.n)?;
        let tol = hist.last().map_or(0.0, |s| 1e-3 * s.estimator);
        let cg =
            solve(&fe, &mut u, tol).ok_or_else(|| CliError::Failed("conjugate gradients did not converge".into()))?;
        let eta2 = estimate(&fe, &u);
        let estimator = eta2.iter().sum::<f64>().sqrt();
        let error = energy_error(&fe, &u);
        let min_angle = lepp::quality::mesh_quality(mesh).min_angle.min;
        let done = fe.n >= target || hist.len() >= 60;
        if !done {
            if uniform {
                mesh.mark_all();
            } else {
                mesh.mark(&doerfler(&eta2, 0.5)).map_err(failed)?;
            }
            mesh.refine();
            u.resize(mesh.num_vertices(), 0.0);
            for v in 0..mesh.num_vertices() as u32 {
                let [a, b] = mesh.vertex_parents(v);
                if a != v {
                    u[v as usize] = 0.5 * (u[a as usize] + u[b as usize]);
                }
            }
        }
        let s = Step { unknowns: fe.n, error, estimator, min_angle, cg, seconds: t0.elapsed().as_secs_f64() };
        println!(
            "{:>4} {:>9} {:>11.4e} {:>11.4e} {:>6.3} {:>7.2} {:>5} {:>8.3}",
            hist.len(),
            s.unknowns,
            s.error,
            s.estimator,
            s.estimator / s.error,
            s.min_angle,
            s.cg,
            s.seconds
        );
        hist.push(s);
        if done {
            break;
        }
    }
    mesh.verify().map_err(|e| CliError::Failed(format!("final mesh: {}", e.0)))?;
    println!(
        "{} meshes in {:.2} s; time per step includes the true error (a check, not a phase)",
        hist.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(hist)
}

fn write_file(path: &Path, f: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>) -> Result<(), CliError> {
    let mut file =
        std::fs::File::create(path).map_err(|e| CliError::Failed(format!("cannot create {}: {e}", path.display())))?;
    f(&mut file).map_err(|e| CliError::Failed(format!("writing {}: {e}", path.display())))
}

/// `lepp demo [--out DIR] [--unknowns N]`.
pub fn run(args: &[&str]) -> Result<(), CliError> {
    check_flags(args, &[], &["--out", "--unknowns"])?;
    let dir = Path::new(option(args, "--out")?.unwrap_or("target/lepp-demo")).to_path_buf();
    let target: usize = match option(args, "--unknowns")? {
        None => 30_000,
        Some(v) => match v.parse::<f64>() {
            Ok(x) if (100.0..1e8).contains(&x) => x as usize,
            _ => return Err(CliError::Usage(format!("--unknowns {v}: expected a number in 100..1e8"))),
        },
    };
    std::fs::create_dir_all(&dir).map_err(|e| CliError::Failed(format!("cannot create {}: {e}", dir.display())))?;
    let failed = |e: lepp::MeshError| CliError::Failed(e.to_string());
    println!("-Laplace(u) = 0 on the L-shape, u = r^(2/3) sin(2 theta/3) on the boundary; P1 elements");
    let mut mesh = Mesh::from_pslg(&lshape()).map_err(|e| CliError::Failed(e.to_string()))?;
    let params = QualityParams { min_angle_deg: 28.0, max_area: 0.02, ..QualityParams::default() };
    let q = mesh.refine_quality(&params).map_err(failed)?;
    println!(
        "initial mesh: Lepp-Delaunay (Mesh::from_pslg + refine_quality) at {:.0} degrees, max area {}: {} triangles, {} vertices, angles {:.1}..{:.1} degrees",
        params.min_angle_deg, params.max_area, mesh.num_triangles(), mesh.num_vertices(), q.min_angle_deg, q.max_angle_deg
    );
    let initial = mesh.clone();
    let initial_svg = dir.join("initial-mesh.svg");
    write_file(&initial_svg, |f| write_svg(&mesh, SvgColour::MinAngle, 600.0, f))?;

    println!(
        "\nadaptive loop: solve (CG + symmetric Gauss-Seidel), jump estimator, Doerfler theta = 0.5, Lepp-Bisection"
    );
    // The first mesh past 2000 unknowns: the grading is visible at that size.
    let middle_svg = dir.join("middle-mesh.svg");
    let mut middle_written = false;
    let hist = run_loop(&mut mesh, target, false, |m, n| {
        if n >= 2000 && !middle_written {
            middle_written = true;
            write_file(&middle_svg, |f| write_svg(m, SvgColour::MinAngle, 700.0, f))?;
        }
        Ok(())
    })?;
    println!("\nuniform refinement for comparison (mark_all + refine), to about half the unknowns");
    let uni = run_loop(&mut initial.clone(), target / 2, true, |_, _| Ok(()))?;
    let k = (hist.len() / 2).max(3).min(hist.len());
    let rate = fitted_rate(&hist, k);
    let ku = (uni.len() / 2).max(3).min(uni.len());
    let uni_rate = fitted_rate(&uni, ku);
    println!();
    println!("fitted rate: {rate:.3} (least squares of log error vs log N over the last {k} steps; optimal -0.5)");
    println!("uniform refinement rate: {uni_rate:.3} (last {ku} steps; the singularity limits it to about -1/3)");

    let final_svg = dir.join("final-mesh.svg");
    write_file(&final_svg, |f| write_svg(&mesh, SvgColour::MinAngle, 800.0, f))?;
    let plot = dir.join("convergence.svg");
    write_file(&plot, |f| std::io::Write::write_all(f, convergence_svg(&hist, rate, &uni, uni_rate).as_bytes()))?;
    let angles = dir.join("angles.svg");
    let hist_svg = angle_histogram_svg(
        "Smallest angles: Lepp-Delaunay initial mesh, after adaptive Lepp-Bisection",
        &[("initial, Lepp-Delaunay 28 degrees", &initial), ("final adaptive", &mesh)],
    );
    write_file(&angles, |f| std::io::Write::write_all(f, hist_svg.as_bytes()))?;
    println!("pictures (meshes coloured by smallest angle: red 0, yellow 30, green 60 degrees):");
    let mut pictures = vec![&initial_svg, &final_svg, &plot, &angles];
    if middle_written {
        pictures.insert(1, &middle_svg);
    }
    for p in pictures {
        println!("  {}", p.display());
    }
    // PNG copies where a renderer is installed (librsvg's rsvg-convert).
    let mut pngs = Vec::new();
    for p in [&initial_svg, &middle_svg, &plot, &angles] {
        let png = p.with_extension("png");
        let ok = p.exists()
            && std::process::Command::new("rsvg-convert")
                .args(["-b", "white", "-o"])
                .arg(&png)
                .arg(p)
                .stderr(std::process::Stdio::null())
                .status()
                .is_ok_and(|s| s.success());
        if ok {
            pngs.push(png.display().to_string());
        }
    }
    if !pngs.is_empty() {
        println!("  PNG copies (rsvg-convert): {}", pngs.join(" "));
    }
    if rate.is_nan() || rate > -0.4 {
        return Err(CliError::Failed(format!("the fitted rate {rate:.3} is worse than -0.4")));
    }
    Ok(())
}
