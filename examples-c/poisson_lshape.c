/*
 * poisson_lshape.c: an adaptive P1 finite-element loop on the L-shaped
 * domain, in plain C11, with lepp doing the meshing.
 *
 *   -Δu = 0 in Ω = (-1,1)^2 \ [0,1)x(-1,0],   u = g on ∂Ω,
 *   g = u_exact = r^(2/3) sin(2θ/3),  θ in [0, 3π/2] from the positive x axis,
 *
 * so u = 0 on the two edges at the re-entrant corner (0,0), where ∇u blows up
 * like r^(-1/3). Uniform refinement converges like N^(-1/3) in the energy
 * norm; adaptive refinement recovers the optimal N^(-1/2).
 *
 * The loop:  SOLVE -> ESTIMATE -> MARK -> REFINE -> TRANSFER
 *   initial mesh  lepp_mesh_from_pslg + lepp_mesh_refine_quality (Lepp-Delaunay)
 *   solve         CSR assembly, Dirichlet rows eliminated, conjugate gradients
 *                 preconditioned by symmetric Gauss-Seidel
 *   estimate      residual (jump) estimator
 *   mark          Dörfler bulk marking, θ = 0.5, then lepp_mesh_mark
 *   refine        lepp_mesh_refine (Lepp-Bisection)
 *   transfer      u on the new vertices from lepp_mesh_get_vertex_parents,
 *                 the initial guess of the next solve
 *
 * Usage: poisson_lshape [max_unknowns] [--uniform] [--out FILE]
 *   max_unknowns  stop once the number of unknowns reaches it (default 1e6)
 *   --uniform     also run uniform refinement (lepp_mesh_mark_all) to a
 *                 comparable size (the first mesh past max_unknowns / 2)
 *                 and print its table
 *   --out FILE    write the final adaptive mesh with lepp_mesh_write (the
 *                 format by the extension: .vtu or .vtk for ParaView, .msh,
 *                 .node, .svg)
 * At the end it fits the convergence rates and checks them; the exit status
 * is non-zero if a check fails.
 *
 *   cc -O2 -std=c11 -Iinclude examples-c/poisson_lshape.c target/release/liblepp.a \
 *      -lpthread -ldl -lm -o poisson_lshape && ./poisson_lshape 100000 --uniform
 */
#include "lepp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ------------------------------------------------------------------------ */
/* Plumbing                                                                 */
/* ------------------------------------------------------------------------ */

/* Any lepp failure is fatal here: print lepp's own message and stop. */
#define LEPP_CHECK(mesh, call)                                                         \
    do {                                                                               \
        LeppStatus s_ = (call);                                                        \
        if (s_ != LEPP_OK) {                                                           \
            char msg_[512];                                                            \
            lepp_mesh_last_error((mesh), msg_, sizeof msg_);                           \
            fprintf(stderr, "%s failed: %s (%s)\n", #call, lepp_status_str(s_), msg_); \
            exit(2);                                                                   \
        }                                                                              \
    } while (0)

static void *xmalloc(size_t bytes) {
    void *p = malloc(bytes ? bytes : 1);
    if (p == NULL) {
        fprintf(stderr, "out of memory (%zu bytes)\n", bytes);
        exit(2);
    }
    return p;
}

static void *xrealloc(void *p, size_t bytes) {
    p = realloc(p, bytes ? bytes : 1);
    if (p == NULL) {
        fprintf(stderr, "out of memory (%zu bytes)\n", bytes);
        exit(2);
    }
    return p;
}

/* Wall-clock seconds (timespec_get is C11, no POSIX needed). */
static double now(void) {
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ------------------------------------------------------------------------ */
/* The exact solution                                                       */
/* ------------------------------------------------------------------------ */

static const double PI = 3.14159265358979323846;

/* θ in [0, 2π): the L covers [0, 3π/2], the cut-out quadrant the rest. */
static double polar_angle(double x, double y) {
    double t = atan2(y, x);
    return t < 0.0 ? t + 2.0 * PI : t;
}

static double u_exact(double x, double y) {
    double r = hypot(x, y);
    return r == 0.0 ? 0.0 : pow(r, 2.0 / 3.0) * sin(2.0 / 3.0 * polar_angle(x, y));
}

/* ∇u = (2/3) r^(-1/3) (-sin(θ/3), cos(θ/3)). */
static void grad_exact(double x, double y, double g[2]) {
    double r = hypot(x, y), t = polar_angle(x, y);
    double c = 2.0 / 3.0 * pow(r, -1.0 / 3.0);
    g[0] = -c * sin(t / 3.0);
    g[1] = c * cos(t / 3.0);
}

/* ------------------------------------------------------------------------ */
/* The mesh as a FEM code sees it                                           */
/* ------------------------------------------------------------------------ */

/* A snapshot of the lepp mesh in the flat arrays the FEM code works on. */
struct fe_mesh {
    size_t nv, nt;
    double *xy;             /* 2 per vertex */
    lepp_index_t *tri;      /* 3 per triangle, counter-clockwise */
    lepp_index_t *nbr;      /* 3 per triangle, across the edge opposite corner i, -1 boundary */
    int32_t *edge_marker;   /* 3 per triangle, the PSLG segment marker on boundary edges */
};

static struct fe_mesh fe_mesh_read(const LeppMesh *mesh) {
    struct fe_mesh m;
    m.nv = lepp_mesh_num_vertices(mesh);
    m.nt = lepp_mesh_num_triangles(mesh);
    m.xy = xmalloc(2 * m.nv * sizeof *m.xy);
    m.tri = xmalloc(3 * m.nt * sizeof *m.tri);
    m.nbr = xmalloc(3 * m.nt * sizeof *m.nbr);
    m.edge_marker = xmalloc(3 * m.nt * sizeof *m.edge_marker);
    LEPP_CHECK(mesh, lepp_mesh_get_vertices(mesh, m.xy, m.nv));
    LEPP_CHECK(mesh, lepp_mesh_get_triangles(mesh, m.tri, m.nt));
    LEPP_CHECK(mesh, lepp_mesh_get_neighbors(mesh, m.nbr, m.nt));
    LEPP_CHECK(mesh, lepp_mesh_get_edge_markers(mesh, m.edge_marker, m.nt));
    return m;
}

static void fe_mesh_free(struct fe_mesh *m) {
    free(m->xy), free(m->tri), free(m->nbr), free(m->edge_marker);
}

/*
 * Numbers the unknowns: dof[v] = index of the free vertex v, or -1 for a
 * Dirichlet vertex (an endpoint of an edge with a non-zero marker) and for a
 * vertex in no triangle. Every edge without a neighbour must carry a marker:
 * that is how we know lepp kept the boundary ids through all refinements.
 * Returns the number of unknowns, or (size_t)-1 if a boundary edge has lost
 * its marker.
 */
static size_t number_dofs(const struct fe_mesh *m, lepp_index_t *dof) {
    for (size_t v = 0; v < m->nv; v++) dof[v] = -2; /* -2: not in any triangle yet */
    for (size_t k = 0; k < 3 * m->nt; k++) dof[m->tri[k]] = 0;
    for (size_t t = 0; t < m->nt; t++)
        for (int i = 0; i < 3; i++) {
            if (m->nbr[3 * t + i] < 0 && m->edge_marker[3 * t + i] == 0) return (size_t)-1;
            if (m->edge_marker[3 * t + i] != 0) {
                dof[m->tri[3 * t + (i + 1) % 3]] = -1;
                dof[m->tri[3 * t + (i + 2) % 3]] = -1;
            }
        }
    size_t n = 0;
    for (size_t v = 0; v < m->nv; v++) dof[v] = dof[v] == 0 ? (lepp_index_t)n++ : -1;
    return n;
}

/* Twice the area of triangle t and the gradients of its hat functions times that. */
static double hat_gradients(const struct fe_mesh *m, size_t t, double bx[3], double by[3]) {
    const double *p[3];
    for (int i = 0; i < 3; i++) p[i] = &m->xy[2 * m->tri[3 * t + i]];
    for (int i = 0; i < 3; i++) {
        const double *a = p[(i + 1) % 3], *b = p[(i + 2) % 3];
        bx[i] = a[1] - b[1];
        by[i] = b[0] - a[0];
    }
    return (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
}

/* ∇u_h on triangle t (constant for P1). */
static void grad_uh(const struct fe_mesh *m, const double *u, size_t t, double g[2]) {
    double bx[3], by[3], area2 = hat_gradients(m, t, bx, by);
    g[0] = g[1] = 0.0;
    for (int i = 0; i < 3; i++) {
        double ui = u[m->tri[3 * t + i]];
        g[0] += ui * bx[i] / area2;
        g[1] += ui * by[i] / area2;
    }
}

/* ------------------------------------------------------------------------ */
/* SOLVE: CSR assembly and preconditioned conjugate gradients               */
/* ------------------------------------------------------------------------ */

struct csr {
    size_t n;
    size_t *rowptr;      /* n + 1 */
    lepp_index_t *col;   /* sorted within each row */
    size_t *diag;        /* position of a_ii in row i */
    double *val;
};

static void csr_free(struct csr *a) { free(a->rowptr), free(a->col), free(a->diag), free(a->val); }

/* The sparsity pattern: free vertex i couples with every free vertex sharing a triangle. */
static struct csr csr_pattern(const struct fe_mesh *m, const lepp_index_t *dof, size_t n) {
    struct csr a = {n, calloc(n + 1, sizeof(size_t)), NULL, xmalloc(n * sizeof(size_t)), NULL};
    if (a.rowptr == NULL) exit(2);
    for (size_t t = 0; t < m->nt; t++) { /* count with duplicates */
        int free_corners = 0;
        for (int k = 0; k < 3; k++) free_corners += dof[m->tri[3 * t + k]] >= 0;
        for (int k = 0; k < 3; k++)
            if (dof[m->tri[3 * t + k]] >= 0) a.rowptr[dof[m->tri[3 * t + k]] + 1] += (size_t)free_corners;
    }
    for (size_t i = 0; i < n; i++) a.rowptr[i + 1] += a.rowptr[i];
    a.col = xmalloc(a.rowptr[n] * sizeof *a.col);
    size_t *fill = xmalloc(n * sizeof *fill);
    memcpy(fill, a.rowptr, n * sizeof *fill);
    for (size_t t = 0; t < m->nt; t++)
        for (int k = 0; k < 3; k++) {
            lepp_index_t i = dof[m->tri[3 * t + k]];
            if (i < 0) continue;
            for (int l = 0; l < 3; l++) {
                lepp_index_t j = dof[m->tri[3 * t + l]];
                if (j >= 0) a.col[fill[i]++] = j;
            }
        }
    free(fill);
    /* Sort each row (insertion sort: rows are short), drop duplicates, compact. */
    size_t w = 0, start = 0;
    for (size_t i = 0; i < n; i++) {
        size_t end = a.rowptr[i + 1];
        for (size_t k = start + 1; k < end; k++) {
            lepp_index_t c = a.col[k];
            size_t q = k;
            while (q > start && a.col[q - 1] > c) a.col[q] = a.col[q - 1], q--;
            a.col[q] = c;
        }
        size_t row_start = w;
        for (size_t k = start; k < end; k++)
            if (k == start || a.col[k] != a.col[k - 1]) {
                if (a.col[k] == (lepp_index_t)i) a.diag[i] = w;
                a.col[w++] = a.col[k];
            }
        a.rowptr[i] = row_start;
        start = end;
        a.rowptr[i + 1] = w;
    }
    a.col = xrealloc(a.col, w * sizeof *a.col);
    a.val = calloc(w ? w : 1, sizeof *a.val);
    if (a.val == NULL) exit(2);
    return a;
}

static size_t csr_find(const struct csr *a, lepp_index_t i, lepp_index_t j) {
    size_t k = a->rowptr[i];
    while (a->col[k] != j) k++;
    return k;
}

/*
 * Stiffness matrix on the free vertices and the right-hand side that moves
 * the known Dirichlet values u[v] (dof[v] < 0) to the right (f = 0, so the
 * load is only this lifting).
 */
static struct csr assemble(const struct fe_mesh *m, const lepp_index_t *dof, size_t n, const double *u,
                           double *b) {
    struct csr a = csr_pattern(m, dof, n);
    memset(b, 0, n * sizeof *b);
    for (size_t t = 0; t < m->nt; t++) {
        double bx[3], by[3], area2 = hat_gradients(m, t, bx, by);
        for (int k = 0; k < 3; k++) {
            lepp_index_t i = dof[m->tri[3 * t + k]];
            if (i < 0) continue;
            for (int l = 0; l < 3; l++) {
                double kij = (bx[k] * bx[l] + by[k] * by[l]) / (2.0 * area2);
                lepp_index_t j = dof[m->tri[3 * t + l]];
                if (j >= 0)
                    a.val[csr_find(&a, i, j)] += kij;
                else
                    b[i] -= kij * u[m->tri[3 * t + l]];
            }
        }
    }
    return a;
}

static void csr_apply(const struct csr *a, const double *x, double *y) {
    for (size_t i = 0; i < a->n; i++) {
        double s = 0.0;
        for (size_t k = a->rowptr[i]; k < a->rowptr[i + 1]; k++) s += a->val[k] * x[a->col[k]];
        y[i] = s;
    }
}

/* z = M^-1 r with M = (D + L) D^-1 (D + U): one forward and one backward Gauss-Seidel sweep. */
static void sgs_apply(const struct csr *a, const double *r, double *z) {
    for (size_t i = 0; i < a->n; i++) {
        double s = r[i];
        for (size_t k = a->rowptr[i]; k < a->diag[i]; k++) s -= a->val[k] * z[a->col[k]];
        z[i] = s / a->val[a->diag[i]];
    }
    for (size_t i = a->n; i-- > 0;) {
        double s = 0.0;
        for (size_t k = a->diag[i] + 1; k < a->rowptr[i + 1]; k++) s += a->val[k] * z[a->col[k]];
        z[i] -= s / a->val[a->diag[i]];
    }
}

static double dot(const double *x, const double *y, size_t n) {
    double s = 0.0;
    for (size_t i = 0; i < n; i++) s += x[i] * y[i];
    return s;
}

enum { HS_DELAY = 10 };

/*
 * Preconditioned CG from the initial guess in x. Stops when the algebraic
 * error in the energy norm, estimated by the Hestenes-Stiefel sum of
 * alpha_k r_k.z_k over the last HS_DELAY iterations (a lower bound that is
 * tight once CG converges linearly), is below `energy_tol`, or when
 * ||r|| <= 1e-10 ||b|| (the only test when energy_tol is 0). Returns the
 * iterations, or -1 if max_iter was not enough.
 */
static int pcg(const struct csr *a, const double *b, double *x, double energy_tol, int max_iter) {
    size_t n = a->n;
    double *r = xmalloc(n * sizeof *r), *z = xmalloc(n * sizeof *z);
    double *p = xmalloc(n * sizeof *p), *q = xmalloc(n * sizeof *q);
    double gamma[HS_DELAY] = {0};
    csr_apply(a, x, q);
    for (size_t i = 0; i < n; i++) r[i] = b[i] - q[i];
    double stop = 1e-10 * sqrt(dot(b, b, n));
    int it = 0;
    if (sqrt(dot(r, r, n)) > stop) {
        sgs_apply(a, r, z);
        memcpy(p, z, n * sizeof *p);
        double rz = dot(r, z, n);
        for (it = 1; it <= max_iter; it++) {
            csr_apply(a, p, q);
            double alpha = rz / dot(p, q, n);
            for (size_t i = 0; i < n; i++) x[i] += alpha * p[i], r[i] -= alpha * q[i];
            gamma[it % HS_DELAY] = alpha * rz; /* = ||x_it - x_(it-1)||_A^2 */
            double window = 0.0;
            for (int k = 0; k < HS_DELAY; k++) window += gamma[k];
            if (it >= HS_DELAY && window <= energy_tol * energy_tol) break;
            if (sqrt(dot(r, r, n)) <= stop) break;
            sgs_apply(a, r, z);
            double rz_new = dot(r, z, n), beta = rz_new / rz;
            rz = rz_new;
            for (size_t i = 0; i < n; i++) p[i] = z[i] + beta * p[i];
        }
    }
    free(r), free(z), free(p), free(q);
    return it > max_iter ? -1 : it;
}

/*
 * Solves for u on the free vertices: Dirichlet values from g, initial guess
 * from whatever u holds there (the transferred solution), algebraic error
 * below energy_tol. Returns the CG iterations (-1: no convergence).
 */
static int solve(const struct fe_mesh *m, const lepp_index_t *dof, size_t n, double *u, double energy_tol) {
    for (size_t v = 0; v < m->nv; v++)
        if (dof[v] < 0) u[v] = u_exact(m->xy[2 * v], m->xy[2 * v + 1]);
    double *b = xmalloc(n * sizeof *b), *x = xmalloc(n * sizeof *x);
    struct csr a = assemble(m, dof, n, u, b);
    for (size_t v = 0; v < m->nv; v++)
        if (dof[v] >= 0) x[dof[v]] = u[v];
    int iterations = pcg(&a, b, x, energy_tol, 20000);
    for (size_t v = 0; v < m->nv; v++)
        if (dof[v] >= 0) u[v] = x[dof[v]];
    csr_free(&a), free(b), free(x);
    return iterations;
}

/* ------------------------------------------------------------------------ */
/* ESTIMATE: the residual (jump) estimator                                  */
/* ------------------------------------------------------------------------ */

/*
 * η_T² = ½ Σ_{interior edges E of T} h_E ||[∂u_h/∂n]||²_E. With P1 and f = 0
 * the element residual vanishes and the normal jump is constant on E, so
 * each term is ½ h_E² [∂u_h/∂n]²; each interior edge is shared half and
 * half by its two triangles. Returns Σ η_T², fills eta2[t].
 */
static double estimate(const struct fe_mesh *m, const double *u, double *eta2) {
    double *grad = xmalloc(2 * m->nt * sizeof *grad), total = 0.0;
    for (size_t t = 0; t < m->nt; t++) grad_uh(m, u, t, &grad[2 * t]);
    for (size_t t = 0; t < m->nt; t++) {
        eta2[t] = 0.0;
        for (int i = 0; i < 3; i++) {
            lepp_index_t n = m->nbr[3 * t + i];
            if (n < 0) continue; /* Dirichlet edge: no jump term */
            const double *a = &m->xy[2 * m->tri[3 * t + (i + 1) % 3]];
            const double *b = &m->xy[2 * m->tri[3 * t + (i + 2) % 3]];
            double ex = b[0] - a[0], ey = b[1] - a[1], h = hypot(ex, ey);
            double jump = ((grad[2 * t] - grad[2 * n]) * ey - (grad[2 * t + 1] - grad[2 * n + 1]) * ex) / h;
            eta2[t] += 0.5 * h * h * jump * jump;
        }
        total += eta2[t];
    }
    free(grad);
    return total;
}

/* ------------------------------------------------------------------------ */
/* The true error ||∇(u - u_h)||                                            */
/* ------------------------------------------------------------------------ */

/* Dunavant's 7-point rule, exact for degree 5: barycentric (a, b, b) orbits and weights. */
static const double Q7_A[3] = {1.0 / 3.0, 0.059715871789770, 0.797426985353087};
static const double Q7_B[3] = {1.0 / 3.0, 0.470142064105115, 0.101286507323456};
static const double Q7_W[3] = {0.225000000000000, 0.132394152788506, 0.125939180544827};

/*
 * ∫_T |∇u - g|² over the triangle p0 p1 p2, g = ∇u_h there. The integrand is
 * singular at the re-entrant corner, so a triangle with a corner at the
 * origin is cut into four, recursively, `depth` times towards the corner.
 */
static double error2_on(const double *p0, const double *p1, const double *p2, const double g[2], int depth) {
    const double *p[3] = {p0, p1, p2};
    int at_corner = -1;
    for (int i = 0; i < 3; i++)
        if (p[i][0] == 0.0 && p[i][1] == 0.0) at_corner = i;
    if (at_corner >= 0 && depth > 0) {
        double m01[2] = {0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1])};
        double m12[2] = {0.5 * (p1[0] + p2[0]), 0.5 * (p1[1] + p2[1])};
        double m20[2] = {0.5 * (p2[0] + p0[0]), 0.5 * (p2[1] + p0[1])};
        return error2_on(p0, m01, m20, g, depth - 1) + error2_on(m01, p1, m12, g, depth - 1) +
               error2_on(m20, m12, p2, g, depth - 1) + error2_on(m01, m12, m20, g, depth - 1);
    }
    double area = 0.5 * fabs((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1]));
    double s = 0.0;
    for (int o = 0; o < 3; o++) {
        int orbit = o == 0 ? 1 : 3;
        for (int k = 0; k < orbit; k++) {
            double l[3] = {Q7_B[o], Q7_B[o], Q7_B[o]};
            l[k] = Q7_A[o];
            double x = l[0] * p0[0] + l[1] * p1[0] + l[2] * p2[0];
            double y = l[0] * p0[1] + l[1] * p1[1] + l[2] * p2[1];
            double ge[2];
            grad_exact(x, y, ge);
            s += Q7_W[o] * ((ge[0] - g[0]) * (ge[0] - g[0]) + (ge[1] - g[1]) * (ge[1] - g[1]));
        }
    }
    return area * s;
}

static double energy_error(const struct fe_mesh *m, const double *u) {
    double e2 = 0.0;
    for (size_t t = 0; t < m->nt; t++) {
        double g[2];
        grad_uh(m, u, t, g);
        e2 += error2_on(&m->xy[2 * m->tri[3 * t]], &m->xy[2 * m->tri[3 * t + 1]], &m->xy[2 * m->tri[3 * t + 2]],
                        g, 12);
    }
    return sqrt(e2);
}

/* ------------------------------------------------------------------------ */
/* MARK: Dörfler bulk marking                                               */
/* ------------------------------------------------------------------------ */

struct indicator {
    double eta2;
    lepp_index_t t;
};

static int by_eta_descending(const void *a, const void *b) {
    double x = ((const struct indicator *)a)->eta2, y = ((const struct indicator *)b)->eta2;
    return (x < y) - (x > y);
}

/*
 * The smallest set of triangles whose indicators sum to at least θ of the
 * total (sort descending, take the head), handed to lepp_mesh_mark. Returns
 * how many were marked.
 */
static size_t doerfler_mark(LeppMesh *mesh, const double *eta2, size_t nt, double total, double theta) {
    struct indicator *ind = xmalloc(nt * sizeof *ind);
    for (size_t t = 0; t < nt; t++) ind[t].eta2 = eta2[t], ind[t].t = (lepp_index_t)t;
    qsort(ind, nt, sizeof *ind, by_eta_descending);
    lepp_index_t *marked = xmalloc(nt * sizeof *marked);
    size_t n = 0;
    double sum = 0.0;
    while (n < nt && sum < theta * total) sum += ind[n].eta2, marked[n] = ind[n].t, n++;
    LEPP_CHECK(mesh, lepp_mesh_mark(mesh, marked, n));
    free(ind), free(marked);
    return n;
}

/* ------------------------------------------------------------------------ */
/* TRANSFER: the P1 field onto the refined mesh                             */
/* ------------------------------------------------------------------------ */

/*
 * Each new vertex is the midpoint of an edge of the previous mesh with both
 * ends of smaller index, so in index order u[v] = (u[a] + u[b]) / 2 is the
 * exact P1 interpolant of the previous solution. Returns the grown array.
 */
static double *transfer(const LeppMesh *mesh, double *u) {
    size_t nv = lepp_mesh_num_vertices(mesh);
    lepp_index_t *ab = xmalloc(2 * nv * sizeof *ab);
    LEPP_CHECK(mesh, lepp_mesh_get_vertex_parents(mesh, ab, nv));
    u = xrealloc(u, nv * sizeof *u);
    for (size_t v = 0; v < nv; v++)
        if (ab[2 * v] != (lepp_index_t)v) u[v] = 0.5 * (u[ab[2 * v]] + u[ab[2 * v + 1]]);
    free(ab);
    return u;
}

/* ------------------------------------------------------------------------ */
/* The loop                                                                 */
/* ------------------------------------------------------------------------ */

enum { MAX_STEPS = 200 };

/* What the convergence checks need from a run. */
struct history {
    const char *name;
    int steps;
    double unknowns[MAX_STEPS], error[MAX_STEPS], estimator[MAX_STEPS];
};

/* The L with its re-entrant corner at the origin; each side has its own marker 1..6. */
static LeppMesh *lshape_mesh(void) {
    const double xy[] = {0, 0, 1, 0, 1, 1, -1, 1, -1, -1, 0, -1};
    const lepp_index_t segments[] = {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0};
    const int32_t markers[] = {1, 2, 3, 4, 5, 6};
    LeppMesh *mesh = NULL;
    LEPP_CHECK(NULL, lepp_mesh_from_pslg(xy, 6, segments, 6, markers, NULL, 0, NULL, 0, 0, &mesh));
    LeppQualityParams params;
    lepp_quality_params_default(&params);
    params.min_angle_deg = 28.0;
    params.max_area = 0.02;
    LeppQualityStats stats = {.size = sizeof stats};
    LEPP_CHECK(mesh, lepp_mesh_refine_quality(mesh, &params, &stats));
    printf("initial mesh: Lepp-Delaunay at %.0f degrees, max area %.2f: %zu triangles, %zu vertices, "
           "angles %.1f..%.1f degrees\n",
           params.min_angle_deg, params.max_area, lepp_mesh_num_triangles(mesh), lepp_mesh_num_vertices(mesh),
           stats.min_angle_deg, stats.max_angle_deg);
    return mesh;
}

/*
 * Runs SOLVE -> ESTIMATE -> MARK -> REFINE -> TRANSFER on `mesh` until the
 * number of unknowns reaches `target`, printing one row per mesh. `uniform`
 * marks every triangle instead of Dörfler; a uniform round multiplies the
 * unknowns by about 2.5, so it stops at target/2 to end near the target
 * rather than far past it. Returns 0, or 1 if the solver or the boundary
 * markers failed.
 */
static int adaptive_loop(LeppMesh *mesh, size_t target, int uniform, struct history *h) {
    printf("\n%s refinement (%s)\n", h->name,
           uniform ? "lepp_mesh_mark_all" : "Doerfler theta = 0.5, lepp_mesh_mark");
    printf("%4s %9s %11s %11s %6s %6s %5s | %7s %7s %7s %7s %7s  [s]\n", "step", "unknowns", "energy err",
           "estimator", "eff.", "min ang", "CG", "solve", "estim.", "mark", "refine", "transf.");
    double *u = calloc(lepp_mesh_num_vertices(mesh), sizeof *u);
    int status = 0;
    double start = now(), error_time = 0.0;
    size_t stop_at = uniform ? target / 2 : target;
    for (h->steps = 0; h->steps < MAX_STEPS;) {
        double t0 = now();
        struct fe_mesh m = fe_mesh_read(mesh);
        lepp_index_t *dof = xmalloc(m.nv * sizeof *dof);
        size_t n = number_dofs(&m, dof);
        if (n == (size_t)-1) {
            printf("FAILED: a boundary edge has lost its marker\n");
            status = 1;
            fe_mesh_free(&m), free(dof);
            break;
        }
        /* Nested iteration: the algebraic error need only be far below the
           discretisation error, which the previous estimator bounds. */
        double energy_tol = h->steps > 0 ? 1e-3 * h->estimator[h->steps - 1] : 0.0;
        int iterations = solve(&m, dof, n, u, energy_tol);
        double t1 = now();
        double *eta2 = xmalloc(m.nt * sizeof *eta2);
        double eta = sqrt(estimate(&m, u, eta2));
        double t2 = now();
        double err = energy_error(&m, u);
        error_time += now() - t2;
        LeppQuality q = {.size = sizeof q};
        LEPP_CHECK(mesh, lepp_mesh_quality(mesh, &q));
        int s = h->steps++;
        h->unknowns[s] = (double)n, h->error[s] = err, h->estimator[s] = eta;
        printf("%4d %9zu %11.4e %11.4e %6.3f %6.2f %5d | %7.3f %7.3f", s, n, err, eta, eta / err, q.min_angle.min,
               iterations, t1 - t0, t2 - t1);
        if (iterations < 0) {
            printf("\nFAILED: conjugate gradients did not converge\n");
            status = 1;
        }
        if (status != 0 || n >= stop_at || h->steps == MAX_STEPS) {
            printf("\n");
            fe_mesh_free(&m), free(dof), free(eta2);
            break;
        }
        double t3 = now();
        if (uniform)
            LEPP_CHECK(mesh, lepp_mesh_mark_all(mesh));
        else
            doerfler_mark(mesh, eta2, m.nt, eta * eta, 0.5);
        double t4 = now();
        LEPP_CHECK(mesh, lepp_mesh_refine(mesh, NULL));
        double t5 = now();
        u = transfer(mesh, u);
        double t6 = now();
        printf(" %7.3f %7.3f %7.3f\n", t4 - t3, t5 - t4, t6 - t5);
        fflush(stdout);
        fe_mesh_free(&m), free(dof), free(eta2);
    }
    LEPP_CHECK(mesh, lepp_mesh_verify(mesh));
    printf("%s: %d meshes in %.2f s, of which %.2f s computing the true error (a check, not a phase)\n",
           h->name, h->steps, now() - start, error_time);
    free(u);
    return status;
}

/* ------------------------------------------------------------------------ */
/* Rates and checks                                                         */
/* ------------------------------------------------------------------------ */

/* Least-squares slope of log(error) against log(unknowns) over the last `k` steps. */
static double fitted_rate(const struct history *h, int k) {
    if (k > h->steps) k = h->steps;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int s = h->steps - k; s < h->steps; s++) {
        double x = log(h->unknowns[s]), y = log(h->error[s]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

/* How many of the last steps the rate is fitted over: the second half, at least 3 (if there are). */
static int fit_window(const struct history *h) {
    int k = h->steps / 2 > 3 ? h->steps / 2 : 3;
    return k < h->steps ? k : h->steps;
}

/* Effectivity η / ||∇(u - u_h)|| in [lo, hi] on every step; prints the range. */
static int effectivity_ok(const struct history *h, double lo, double hi) {
    double min = INFINITY, max = 0.0;
    for (int s = 0; s < h->steps; s++) {
        double eff = h->estimator[s] / h->error[s];
        min = fmin(min, eff), max = fmax(max, eff);
    }
    printf("%s effectivity: %.3f..%.3f over %d steps (allowed %.1f..%.1f)\n", h->name, min, max, h->steps, lo, hi);
    return min >= lo && max <= hi;
}

static void usage(const char *prog) {
    printf("usage: %s [max_unknowns] [--uniform] [--out FILE]\n"
           "  max_unknowns  stop the loop once the unknowns reach it (default 1000000)\n"
           "  --uniform     also run uniform refinement to a comparable size, for comparison\n"
           "  --out FILE    write the final adaptive mesh (.vtu, .vtk, .msh, .node or .svg)\n",
           prog);
}

int main(int argc, char **argv) {
    size_t target = 1000000;
    int with_uniform = 0;
    const char *out = NULL;
    for (int i = 1; i < argc; i++) {
        char *end;
        if (strcmp(argv[i], "--uniform") == 0) {
            with_uniform = 1;
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(argv[0]);
            return 0;
        } else {
            double value = strtod(argv[i], &end); /* accepts 1e5 */
            if (*end != '\0' || !(value >= 10 && value < 2e9)) {
                usage(argv[0]);
                return 2;
            }
            target = (size_t)value;
        }
    }
    printf("-Laplace(u) = 0 on the L-shape, u = r^(2/3) sin(2 theta/3); P1, target %zu unknowns\n", target);
    LeppMesh *initial = lshape_mesh();
    LeppMesh *mesh = NULL;

    struct history adaptive = {.name = "adaptive"}, uniform = {.name = "uniform"};
    LEPP_CHECK(initial, lepp_mesh_clone(initial, &mesh));
    int failed = adaptive_loop(mesh, target, 0, &adaptive);
    if (out != NULL) {
        /* Cell data region, parent and lepp's quality measures come along. */
        LEPP_CHECK(mesh, lepp_mesh_write(mesh, out));
        printf("wrote %s (%zu vertices, %zu triangles)\n", out, lepp_mesh_num_vertices(mesh),
               lepp_mesh_num_triangles(mesh));
    }
    lepp_mesh_free(mesh);
    if (with_uniform && !failed) {
        LEPP_CHECK(initial, lepp_mesh_clone(initial, &mesh));
        failed = adaptive_loop(mesh, target, 1, &uniform);
        lepp_mesh_free(mesh);
    }
    lepp_mesh_free(initial);
    if (failed) return 1;

    /* Rates: the adaptive loop must be optimal, uniform refinement must show the singularity. */
    printf("\n");
    double rate_a = fitted_rate(&adaptive, fit_window(&adaptive));
    printf("fitted rates (least squares of log error vs log N over the last steps): adaptive %.3f "
           "(last %d steps, optimal -0.5)",
           rate_a, fit_window(&adaptive));
    double rate_u = NAN;
    if (with_uniform) {
        rate_u = fitted_rate(&uniform, fit_window(&uniform));
        printf(", uniform %.3f (last %d steps, expected -1/3)", rate_u, fit_window(&uniform));
    }
    printf("\n");
    if (!(rate_a <= -0.45)) {
        printf("FAILED: adaptive rate %.3f is not <= -0.45\n", rate_a);
        failed = 1;
    }
    if (with_uniform && !(rate_u >= -0.42 && rate_u <= -0.25)) {
        printf("FAILED: uniform rate %.3f is not in [-0.42, -0.25]\n", rate_u);
        failed = 1;
    }
    if (!effectivity_ok(&adaptive, 0.2, 5.0)) {
        printf("FAILED: adaptive effectivity outside [0.2, 5]\n");
        failed = 1;
    }
    if (with_uniform && !effectivity_ok(&uniform, 0.2, 5.0)) {
        printf("FAILED: uniform effectivity outside [0.2, 5]\n");
        failed = 1;
    }
    printf(failed ? "poisson_lshape: FAILED\n" : "poisson_lshape: all checks passed\n");
    return failed;
}
