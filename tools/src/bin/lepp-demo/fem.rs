//! The finite-element side of `lepp-demo`: the L-shaped domain and its exact
//! solution, P1 assembly (CSR), conjugate gradients with symmetric
//! Gauss-Seidel, the residual jump estimator, Dörfler marking and the
//! adaptive loop itself.

use crate::cli::CliError;
use crate::noteln;
use lepp::{Mesh, Pslg, NONE};
use std::f64::consts::PI;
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
pub struct Step {
    pub unknowns: usize,
    pub error: f64,
    pub estimator: f64,
    min_angle: f64,
    cg: usize,
    seconds: f64,
}

/// Least-squares slope of log error vs log unknowns over the last `k` steps.
pub fn fitted_rate(h: &[Step], k: usize) -> f64 {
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

/// SOLVE -> ESTIMATE -> MARK -> REFINE -> TRANSFER until the unknowns reach
/// `target`, one table row per mesh. `uniform` marks every triangle instead
/// of Dörfler. `snapshot` sees each mesh with its number of unknowns.
pub fn run_loop(
    mesh: &mut Mesh,
    target: usize,
    uniform: bool,
    mut snapshot: impl FnMut(&Mesh, usize) -> Result<(), CliError>,
) -> Result<Vec<Step>, CliError> {
    let failed = |e: lepp::MeshError| CliError::Failed(e.to_string());
    noteln!(
        "{:>4} {:>9} {:>11} {:>11} {:>6} {:>7} {:>5} {:>8}",
        "step",
        "unknowns",
        "energy err",
        "estimator",
        "eff.",
        "min ang",
        "CG",
        "time [s]"
    )?;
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
        noteln!(
            "{:>4} {:>9} {:>11.4e} {:>11.4e} {:>6.3} {:>7.2} {:>5} {:>8.3}",
            hist.len(),
            s.unknowns,
            s.error,
            s.estimator,
            s.estimator / s.error,
            s.min_angle,
            s.cg,
            s.seconds
        )?;
        hist.push(s);
        if done {
            break;
        }
    }
    mesh.verify().map_err(|e| CliError::Failed(format!("final mesh: {}", e.0)))?;
    noteln!(
        "{} meshes in {:.2} s; time per step includes the true error (a check, not a phase)",
        hist.len(),
        start.elapsed().as_secs_f64()
    )?;
    Ok(hist)
}
