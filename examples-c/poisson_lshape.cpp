// poisson_lshape.cpp: the adaptive loop of poisson_lshape.c in C++17,
// through lepp.hpp (RAII mesh, std::vector getters, exceptions).
//
//   -Δu = 0 on the L-shape (-1,1)^2 \ [0,1)x(-1,0], u = r^(2/3) sin(2θ/3) on ∂Ω.
//   SOLVE (P1, CSR, CG + symmetric Gauss-Seidel) -> ESTIMATE (jump estimator)
//   -> MARK (Dörfler θ = 0.5) -> REFINE (Lepp-Bisection) -> TRANSFER (vertex parents)
//
// Usage: poisson_lshape [max_unknowns] [--uniform]   (see poisson_lshape.c)
//
//   c++ -O2 -std=c++17 -Iinclude examples-c/poisson_lshape.cpp target/release/liblepp.a
//       -lpthread -ldl -lm -o poisson_lshape_cpp && ./poisson_lshape_cpp 100000 --uniform
#include "lepp.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using lepp::index_t;
using Vec = std::vector<double>;
constexpr double pi = 3.14159265358979323846;

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// -- The exact solution -------------------------------------------------------

// θ in [0, 2π): the L covers [0, 3π/2].
double polar_angle(double x, double y) {
    double t = std::atan2(y, x);
    return t < 0 ? t + 2 * pi : t;
}

double u_exact(double x, double y) {
    double r = std::hypot(x, y);
    return r == 0 ? 0 : std::pow(r, 2.0 / 3) * std::sin(2.0 / 3 * polar_angle(x, y));
}

// ∇u = (2/3) r^(-1/3) (-sin(θ/3), cos(θ/3)).
std::array<double, 2> grad_exact(double x, double y) {
    double c = 2.0 / 3 * std::pow(std::hypot(x, y), -1.0 / 3), t = polar_angle(x, y);
    return {-c * std::sin(t / 3), c * std::cos(t / 3)};
}

// -- The mesh as the FEM code sees it -------------------------------------------

// A snapshot of the lepp mesh, with the unknowns numbered.
struct FeMesh {
    Vec xy;
    std::vector<index_t> tri, nbr, dof;  // dof[v] = unknown of vertex v, -1 on the Dirichlet boundary
    std::vector<std::int32_t> marker;
    std::size_t nv, nt, n = 0;

    explicit FeMesh(const lepp::Mesh &m)
        : xy(m.vertices()), tri(m.triangles()), nbr(m.neighbors()), marker(m.edge_markers()),
          nv(m.num_vertices()), nt(m.num_triangles()) {
        // Dirichlet: both ends of every edge with a marker; every boundary edge must have one.
        std::vector<int> used(nv, 0);
        for (index_t v : tri) used[v] = 1;
        for (std::size_t k = 0; k < 3 * nt; k++) {
            if (nbr[k] < 0 && marker[k] == 0) throw std::runtime_error("a boundary edge has lost its marker");
            if (marker[k] != 0) used[corner(k / 3, k % 3 + 1)] = used[corner(k / 3, k % 3 + 2)] = 0;
        }
        dof.assign(nv, -1);
        for (std::size_t v = 0; v < nv; v++)
            if (used[v]) dof[v] = static_cast<index_t>(n++);
    }
    index_t corner(std::size_t t, std::size_t i) const { return tri[3 * t + i % 3]; }
    const double *point(std::size_t t, std::size_t i) const { return &xy[2 * corner(t, i)]; }

    // Twice the area of t; b[i] = 2|T| ∇λ_i.
    double hat_gradients(std::size_t t, std::array<double, 3> &bx, std::array<double, 3> &by) const {
        for (int i = 0; i < 3; i++) {
            bx[i] = point(t, i + 1)[1] - point(t, i + 2)[1];
            by[i] = point(t, i + 2)[0] - point(t, i + 1)[0];
        }
        return bx[1] * by[2] - bx[2] * by[1];
    }
    std::array<double, 2> grad_uh(const Vec &u, std::size_t t) const {
        std::array<double, 3> bx, by;
        double area2 = hat_gradients(t, bx, by);
        std::array<double, 2> g{0, 0};
        for (int i = 0; i < 3; i++) g[0] += u[corner(t, i)] * bx[i] / area2, g[1] += u[corner(t, i)] * by[i] / area2;
        return g;
    }
};

// -- SOLVE ----------------------------------------------------------------------

struct Csr {
    std::vector<std::size_t> rowptr, diag;
    std::vector<index_t> col;
    Vec val;
    std::size_t n() const { return diag.size(); }

    void apply(const Vec &x, Vec &y) const {
        for (std::size_t i = 0; i < n(); i++) {
            double s = 0;
            for (std::size_t k = rowptr[i]; k < rowptr[i + 1]; k++) s += val[k] * x[col[k]];
            y[i] = s;
        }
    }
    // z = M^-1 r, M = (D + L) D^-1 (D + U): symmetric Gauss-Seidel.
    void sgs(const Vec &r, Vec &z) const {
        for (std::size_t i = 0; i < n(); i++) {
            double s = r[i];
            for (std::size_t k = rowptr[i]; k < diag[i]; k++) s -= val[k] * z[col[k]];
            z[i] = s / val[diag[i]];
        }
        for (std::size_t i = n(); i-- > 0;) {
            double s = 0;
            for (std::size_t k = diag[i] + 1; k < rowptr[i + 1]; k++) s += val[k] * z[col[k]];
            z[i] -= s / val[diag[i]];
        }
    }
};

// Stiffness matrix on the unknowns; b gets the Dirichlet lifting (f = 0).
Csr assemble(const FeMesh &m, const Vec &u, Vec &b) {
    std::vector<std::vector<index_t>> rows(m.n);
    for (std::size_t t = 0; t < m.nt; t++)
        for (int k = 0; k < 3; k++)
            for (int l = 0; l < 3; l++)
                if (m.dof[m.corner(t, k)] >= 0 && m.dof[m.corner(t, l)] >= 0)
                    rows[m.dof[m.corner(t, k)]].push_back(m.dof[m.corner(t, l)]);
    Csr a;
    a.rowptr.push_back(0);
    for (std::size_t i = 0; i < m.n; i++) {
        std::sort(rows[i].begin(), rows[i].end());
        rows[i].erase(std::unique(rows[i].begin(), rows[i].end()), rows[i].end());
        a.diag.push_back(a.col.size() + (std::find(rows[i].begin(), rows[i].end(), index_t(i)) - rows[i].begin()));
        a.col.insert(a.col.end(), rows[i].begin(), rows[i].end());
        a.rowptr.push_back(a.col.size());
    }
    a.val.assign(a.col.size(), 0.0);
    b.assign(m.n, 0.0);
    for (std::size_t t = 0; t < m.nt; t++) {
        std::array<double, 3> bx, by;
        double area2 = m.hat_gradients(t, bx, by);
        for (int k = 0; k < 3; k++) {
            index_t i = m.dof[m.corner(t, k)];
            if (i < 0) continue;
            for (int l = 0; l < 3; l++) {
                double kij = (bx[k] * bx[l] + by[k] * by[l]) / (2 * area2);
                index_t j = m.dof[m.corner(t, l)];
                if (j < 0) {
                    b[i] -= kij * u[m.corner(t, l)];
                } else {
                    auto first = a.col.begin() + a.rowptr[i];
                    a.val[std::lower_bound(first, a.col.begin() + a.rowptr[i + 1], j) - a.col.begin()] += kij;
                }
            }
        }
    }
    return a;
}

double dot(const Vec &x, const Vec &y) { return std::inner_product(x.begin(), x.end(), y.begin(), 0.0); }

// PCG from x; stops when the Hestenes-Stiefel estimate of the algebraic
// energy error (last 10 steps of α r·z) is below energy_tol, or at
// ||r|| <= 1e-10 ||b||. Returns iterations, -1 if max_iter did not suffice.
int pcg(const Csr &a, const Vec &b, Vec &x, double energy_tol, int max_iter = 20000) {
    const std::size_t n = a.n();
    Vec r(n), z(n), p(n), q(n);
    std::array<double, 10> gamma{};
    a.apply(x, q);
    for (std::size_t i = 0; i < n; i++) r[i] = b[i] - q[i];
    const double stop = 1e-10 * std::sqrt(dot(b, b));
    if (std::sqrt(dot(r, r)) <= stop) return 0;
    a.sgs(r, z);
    p = z;
    double rz = dot(r, z);
    for (int it = 1; it <= max_iter; it++) {
        a.apply(p, q);
        double alpha = rz / dot(p, q);
        for (std::size_t i = 0; i < n; i++) x[i] += alpha * p[i], r[i] -= alpha * q[i];
        gamma[it % gamma.size()] = alpha * rz;
        double window = std::accumulate(gamma.begin(), gamma.end(), 0.0);
        if ((it >= int(gamma.size()) && window <= energy_tol * energy_tol) || std::sqrt(dot(r, r)) <= stop) return it;
        a.sgs(r, z);
        double rz_new = dot(r, z);
        for (std::size_t i = 0; i < n; i++) p[i] = z[i] + rz_new / rz * p[i];
        rz = rz_new;
    }
    return -1;
}

// u on the unknowns from the transferred values; boundary values from g.
int solve(const FeMesh &m, Vec &u, double energy_tol) {
    Vec b, x(m.n);
    for (std::size_t v = 0; v < m.nv; v++)
        if (m.dof[v] < 0) u[v] = u_exact(m.xy[2 * v], m.xy[2 * v + 1]);
        else x[m.dof[v]] = u[v];
    Csr a = assemble(m, u, b);
    int iterations = pcg(a, b, x, energy_tol);
    for (std::size_t v = 0; v < m.nv; v++)
        if (m.dof[v] >= 0) u[v] = x[m.dof[v]];
    return iterations;
}

// -- ESTIMATE: η_T² = ½ Σ_{interior E ⊂ ∂T} h_E² [∂u_h/∂n]² (P1, f = 0) ---------

Vec estimate(const FeMesh &m, const Vec &u) {
    std::vector<std::array<double, 2>> grad(m.nt);
    for (std::size_t t = 0; t < m.nt; t++) grad[t] = m.grad_uh(u, t);
    Vec eta2(m.nt, 0.0);
    for (std::size_t t = 0; t < m.nt; t++)
        for (int i = 0; i < 3; i++) {
            index_t nb = m.nbr[3 * t + i];
            if (nb < 0) continue;
            const double *a = m.point(t, i + 1), *b = m.point(t, i + 2);
            double ex = b[0] - a[0], ey = b[1] - a[1], h = std::hypot(ex, ey);
            double jump = ((grad[t][0] - grad[nb][0]) * ey - (grad[t][1] - grad[nb][1]) * ex) / h;
            eta2[t] += 0.5 * h * h * jump * jump;
        }
    return eta2;
}

// -- The true error: 7-point rule, subdivided towards the singular corner -------

double error2_on(const std::array<std::array<double, 2>, 3> &p, const std::array<double, 2> &g, int depth) {
    auto at_origin = [](const std::array<double, 2> &q) { return q[0] == 0 && q[1] == 0; };
    if (depth > 0 && (at_origin(p[0]) || at_origin(p[1]) || at_origin(p[2]))) {
        auto mid = [&](int i, int j) { return std::array<double, 2>{(p[i][0] + p[j][0]) / 2, (p[i][1] + p[j][1]) / 2}; };
        auto m01 = mid(0, 1), m12 = mid(1, 2), m20 = mid(2, 0);
        return error2_on({p[0], m01, m20}, g, depth - 1) + error2_on({m01, p[1], m12}, g, depth - 1) +
               error2_on({m20, m12, p[2]}, g, depth - 1) + error2_on({m01, m12, m20}, g, depth - 1);
    }
    static const double A[3] = {1.0 / 3, 0.059715871789770, 0.797426985353087};
    static const double B[3] = {1.0 / 3, 0.470142064105115, 0.101286507323456};
    static const double W[3] = {0.225, 0.132394152788506, 0.125939180544827};
    double s = 0;
    for (int o = 0; o < 3; o++)
        for (int k = 0; k < (o == 0 ? 1 : 3); k++) {
            double l[3] = {B[o], B[o], B[o]};
            l[k] = A[o];
            auto ge = grad_exact(l[0] * p[0][0] + l[1] * p[1][0] + l[2] * p[2][0],
                                 l[0] * p[0][1] + l[1] * p[1][1] + l[2] * p[2][1]);
            s += W[o] * ((ge[0] - g[0]) * (ge[0] - g[0]) + (ge[1] - g[1]) * (ge[1] - g[1]));
        }
    return s * 0.5 * std::fabs((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]));
}

double energy_error(const FeMesh &m, const Vec &u) {
    double e2 = 0;
    for (std::size_t t = 0; t < m.nt; t++) {
        auto q = [&](int i) { return std::array<double, 2>{m.point(t, i)[0], m.point(t, i)[1]}; };
        e2 += error2_on({q(0), q(1), q(2)}, m.grad_uh(u, t), 12);
    }
    return std::sqrt(e2);
}

// -- MARK: the smallest set holding θ of Σ η_T² (Dörfler) ------------------------

std::vector<index_t> doerfler(const Vec &eta2, double theta) {
    std::vector<index_t> order(eta2.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](index_t a, index_t b) { return eta2[a] > eta2[b]; });
    double goal = theta * std::accumulate(eta2.begin(), eta2.end(), 0.0), sum = 0;
    std::size_t n = 0;
    while (n < order.size() && sum < goal) sum += eta2[order[n++]];
    order.resize(n);
    return order;
}

// -- TRANSFER: new vertices are edge midpoints, parents of smaller index --------

void transfer(const lepp::Mesh &mesh, Vec &u) {
    std::vector<index_t> ab = mesh.vertex_parents();
    u.resize(mesh.num_vertices());
    for (std::size_t v = 0; v < u.size(); v++)
        if (ab[2 * v] != index_t(v)) u[v] = 0.5 * (u[ab[2 * v]] + u[ab[2 * v + 1]]);
}

// -- The loop -----------------------------------------------------------------

struct Step {
    double unknowns, error, estimator;
};

lepp::Mesh lshape_mesh() {
    lepp::Mesh m = lepp::Mesh::from_pslg({0, 0, 1, 0, 1, 1, -1, 1, -1, -1, 0, -1},
                                         {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0}, {1, 2, 3, 4, 5, 6});
    lepp::QualityParams p = lepp::quality_params(28.0);
    p.max_area = 0.02;
    lepp::QualityStats s = m.refine_quality(p);
    std::printf("initial mesh: Lepp-Delaunay at 28 degrees, max area 0.02: %zu triangles, angles %.1f..%.1f\n",
                m.num_triangles(), s.min_angle_deg, s.max_angle_deg);
    return m;
}

std::vector<Step> run(lepp::Mesh mesh, std::size_t target, bool uniform) {
    std::printf("\n%s refinement\n%4s %9s %11s %11s %6s %7s %5s | %7s %7s %7s %7s %7s  [s]\n",
                uniform ? "uniform" : "adaptive", "step", "unknowns", "energy err", "estimator", "eff.", "min ang",
                "CG", "solve", "estim.", "mark", "refine", "transf.");
    std::vector<Step> history;
    Vec u(mesh.num_vertices(), 0.0);
    for (;;) {
        double t0 = now();
        FeMesh m(mesh);
        double tol = history.empty() ? 0 : 1e-3 * history.back().estimator;  // nested iteration
        int iterations = solve(m, u, tol);
        double t1 = now();
        Vec eta2 = estimate(m, u);
        double eta = std::sqrt(std::accumulate(eta2.begin(), eta2.end(), 0.0)), t2 = now();
        history.push_back({double(m.n), energy_error(m, u), eta});
        std::printf("%4zu %9zu %11.4e %11.4e %6.3f %7.2f %5d | %7.3f %7.3f", history.size() - 1, m.n,
                    history.back().error, eta, eta / history.back().error, mesh.quality().min_angle.min, iterations,
                    t1 - t0, t2 - t1);
        if (iterations < 0) throw std::runtime_error("conjugate gradients did not converge");
        if (m.n >= (uniform ? target / 2 : target)) break;  // a uniform round: about x2.5
        double t3 = now();
        if (uniform) mesh.mark_all();
        else mesh.mark(doerfler(eta2, 0.5));
        double t4 = now();
        mesh.refine_fast();
        double t5 = now();
        transfer(mesh, u);
        std::printf(" %7.3f %7.3f %7.3f\n", t4 - t3, t5 - t4, now() - t5);
        std::fflush(stdout);
    }
    std::printf("\n");
    mesh.verify();
    return history;
}

// Least-squares slope of log error against log N over the second half of the steps (at least 3).
double fitted_rate(const std::vector<Step> &h) {
    std::size_t k = std::max<std::size_t>(3, h.size() / 2), n = std::min(k, h.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t s = h.size() - n; s < h.size(); s++) {
        double x = std::log(h[s].unknowns), y = std::log(h[s].error);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

bool effectivity_ok(const char *name, const std::vector<Step> &h) {
    double lo = 1e300, hi = 0;
    for (const Step &s : h) lo = std::min(lo, s.estimator / s.error), hi = std::max(hi, s.estimator / s.error);
    std::printf("%s effectivity: %.3f..%.3f over %zu steps (allowed 0.2..5.0)\n", name, lo, hi, h.size());
    return lo >= 0.2 && hi <= 5.0;
}

}  // namespace

int main(int argc, char **argv) try {
    std::size_t target = 1000000;
    bool with_uniform = false;
    for (int i = 1; i < argc; i++) {
        if (std::strcmp(argv[i], "--uniform") == 0) with_uniform = true;
        else if ((target = std::strtoul(argv[i], nullptr, 10)) < 10) {
            std::printf("usage: %s [max_unknowns] [--uniform]\n", argv[0]);
            return 2;
        }
    }
    std::printf("-Laplace(u) = 0 on the L-shape, u = r^(2/3) sin(2 theta/3); P1, target %zu unknowns\n", target);
    const lepp::Mesh initial = lshape_mesh();
    std::vector<Step> adaptive = run(initial.clone(), target, false), uniform;
    if (with_uniform) uniform = run(initial.clone(), target, true);

    double rate_a = fitted_rate(adaptive), rate_u = with_uniform ? fitted_rate(uniform) : NAN;
    std::printf("fitted rates (least squares of log error vs log N over the last steps): adaptive %.3f (optimal -0.5)",
                rate_a);
    if (with_uniform) std::printf(", uniform %.3f (expected -1/3)", rate_u);
    std::printf("\n");
    bool ok = effectivity_ok("adaptive", adaptive);
    if (with_uniform) ok = effectivity_ok("uniform", uniform) && ok;
    if (!(rate_a <= -0.45)) std::printf("FAILED: adaptive rate %.3f is not <= -0.45\n", rate_a), ok = false;
    if (with_uniform && !(rate_u >= -0.42 && rate_u <= -0.25))
        std::printf("FAILED: uniform rate %.3f is not in [-0.42, -0.25]\n", rate_u), ok = false;
    if (!ok) std::printf("poisson_lshape.cpp: FAILED\n");
    else std::printf("poisson_lshape.cpp: all checks passed\n");
    return ok ? 0 : 1;
} catch (const std::exception &e) {
    std::printf("FAILED: %s\n", e.what());
    return 1;
}
