/*
 * poisson_fichera.c: an adaptive P1 finite-element loop in 3-D, on the
 * Fichera corner, in plain C11, with lepp doing the meshing.
 *
 *   -Δu = 1 in Ω = (-1,1)^3 \ [0,1)^3,   u = 0 on ∂Ω.
 *
 * The cut-out cube gives Ω three re-entrant edges (the positive half axes,
 * interior angle 3π/2, u ~ r^(2/3) across them) meeting in a re-entrant
 * vertex at the origin. With N unknowns, uniform refinement converges like
 * N^(-2/9) in the energy norm (the edges limit it); adaptive refinement
 * recovers the optimal N^(-1/3) of P1 in 3-D.
 *
 * The loop:  SOLVE -> ESTIMATE -> MARK -> REFINE -> TRANSFER
 *   initial mesh  the 7 octant cubes of Ω, each a g x g x g grid of cubes,
 *                 each cube cut into its 6 Kuhn tetrahedra (all along the
 *                 (1,1,1) diagonal, so conforming across cubes and octants),
 *                 lepp_tetmesh_from_tetrahedra; boundary faces get marker 1
 *                 (outer) or 2 (the three faces of the notch)
 *   solve         CSR assembly, Dirichlet rows eliminated, conjugate gradients
 *                 preconditioned by symmetric Gauss-Seidel
 *   estimate      residual estimator: η_T² = h_T²|T| + ½ Σ_F h_F |F| [∂u_h/∂n]²
 *   mark          Dörfler bulk marking, θ = 0.3, then lepp_tetmesh_mark
 *   refine        lepp_tetmesh_refine (Lepp-Bisection of tetrahedra), then
 *                 lepp_tetmesh_verify
 *   transfer      u on the new vertices from lepp_tetmesh_get_vertex_parents,
 *                 the initial guess of the next solve
 *
 * The energy error. There is no closed-form u, but Galerkin orthogonality
 * gives ||∇(u - u_h)||² = E - E_h with E_h = a(u_h, u_h) = ∫ u_h (measured
 * as 2 b.x - x.Ax, exact up to the algebraic error squared) and E = a(u, u).
 * E_h increases to E over nested meshes. E_REF below was extrapolated once
 * from a run of this program to 10^6 unknowns; the "energy error" column is
 * sqrt(E_REF - E_h). Each run also prints its own extrapolation (a
 * least-squares fit E_h = E - C N^(-2r)) and the estimator's rate, which
 * need no reference, for comparison.
 *
 * Usage: poisson_fichera [max_unknowns] [--uniform] [--theta T] [--grid G]
 *                        [--out-svg FILE]
 *   max_unknowns   stop once the number of unknowns reaches it (default 1e5)
 *   --uniform      also run uniform refinement (lepp_tetmesh_mark_all) to a
 *                  comparable size (the first mesh past max_unknowns / 2) and
 *                  print its table
 *   --theta T      Dörfler's parameter (default 0.3)
 *   --grid G       cubes per octant and axis in the initial mesh (default 2)
 *   --out-svg FILE the surface of the final adaptive mesh in an isometric view
 *                  from (1,1,1), looking into the notch, each boundary
 *                  triangle filled by its tetrahedron's refinement level
 *                  log2(initial volume / volume), plain SVG
 * At the end it fits the convergence rates (least squares of log error
 * against log N over the second half of the steps) and checks: adaptive
 * energy-error rate in [-0.45, -0.30] (optimal -1/3), adaptive estimator
 * rate <= -0.28, uniform rate in [-0.30, -0.15] and adaptive at least 10%
 * better at the uniform run's last N, effectivity η / error in [1, 10], E_h
 * increasing and below E_REF; on every step, lepp_tetmesh_verify after the
 * refine, the tetrahedra growing, every boundary face keeping its marker and
 * lepp's minimum dihedral angle (LeppTetRefineStats) equal to the one
 * computed here. The exit status is non-zero if a check fails. The rate
 * windows are meant for max_unknowns of 2e4 or more (below, adaptivity has
 * not yet paid off against --uniform by 10%).
 *
 *   cc -O2 -std=c11 -Iinclude examples-c/poisson_fichera.c target/release/liblepp.a \
 *      -lpthread -ldl -lm -o poisson_fichera && ./poisson_fichera 100000 --uniform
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
            lepp_tetmesh_last_error((mesh), msg_, sizeof msg_);                        \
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

static void *xcalloc(size_t n, size_t size) {
    void *p = calloc(n ? n : 1, size);
    if (p == NULL) {
        fprintf(stderr, "out of memory (%zu x %zu bytes)\n", n, size);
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

static const double PI = 3.14159265358979323846;

static void sub3(const double *a, const double *b, double *c) {
    c[0] = a[0] - b[0], c[1] = a[1] - b[1], c[2] = a[2] - b[2];
}

static void cross3(const double *a, const double *b, double *c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* ------------------------------------------------------------------------ */
/* The initial mesh                                                         */
/* ------------------------------------------------------------------------ */

/*
 * (-1,1)^3 as a (2g)^3 grid of cubes of side 1/g, without the cubes in the
 * octant [0,1)^3; each cube into the 6 Kuhn tetrahedra v, v + e_p, v + e_p +
 * e_q, v + (1,1,1) over the permutations (p, q, .) of the axes. All cubes
 * cut along the same diagonal direction, so neighbouring cubes (of the same
 * or another octant) agree on the diagonal of their shared face. Only the
 * vertices some tetrahedron uses are kept.
 */
static LeppTetMesh *fichera_mesh(int g) {
    int n = 2 * g + 1; /* grid points per axis */
    size_t cap = (size_t)7 * g * g * g * 6;
    lepp_index_t *tet = xmalloc(4 * cap * sizeof *tet);
    size_t nt = 0;
    static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int i = 0; i < 2 * g; i++)
        for (int j = 0; j < 2 * g; j++)
            for (int k = 0; k < 2 * g; k++) {
                if (i >= g && j >= g && k >= g) continue; /* the cut-out octant */
                for (int p = 0; p < 6; p++) {
                    int c[3] = {i, j, k};
                    lepp_index_t *t = &tet[4 * nt++];
                    t[0] = (lepp_index_t)((c[0] * n + c[1]) * n + c[2]);
                    for (int s = 0; s < 2; s++) {
                        c[perm[p][s]]++;
                        t[s + 1] = (lepp_index_t)((c[0] * n + c[1]) * n + c[2]);
                    }
                    t[3] = (lepp_index_t)(((i + 1) * n + j + 1) * n + k + 1);
                }
            }
    /* Keep the used grid points, numbered in grid order. */
    size_t ngrid = (size_t)n * n * n, nv = 0;
    lepp_index_t *id = xmalloc(ngrid * sizeof *id);
    for (size_t v = 0; v < ngrid; v++) id[v] = -1;
    for (size_t e = 0; e < 4 * nt; e++) id[tet[e]] = 0;
    double *xyz = xmalloc(3 * ngrid * sizeof *xyz);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++) {
                size_t v = ((size_t)i * n + j) * n + k;
                if (id[v] < 0) continue;
                id[v] = (lepp_index_t)nv;
                xyz[3 * nv] = -1.0 + (double)i / g;
                xyz[3 * nv + 1] = -1.0 + (double)j / g;
                xyz[3 * nv + 2] = -1.0 + (double)k / g;
                nv++;
            }
    for (size_t e = 0; e < 4 * nt; e++) tet[e] = id[tet[e]];
    /* Half the Kuhn tetrahedra are negatively oriented: swap corners 2 and 3
       so lepp has nothing to reorient and our corner order is lepp's. */
    for (size_t t = 0; t < nt; t++) {
        double a[3], b[3], c[3], bc[3];
        sub3(&xyz[3 * tet[4 * t + 1]], &xyz[3 * tet[4 * t]], a);
        sub3(&xyz[3 * tet[4 * t + 2]], &xyz[3 * tet[4 * t]], b);
        sub3(&xyz[3 * tet[4 * t + 3]], &xyz[3 * tet[4 * t]], c);
        cross3(b, c, bc);
        if (dot3(a, bc) < 0.0) {
            lepp_index_t s = tet[4 * t + 2];
            tet[4 * t + 2] = tet[4 * t + 3], tet[4 * t + 3] = s;
        }
    }
    LeppTetMesh *mesh = NULL;
    LEPP_CHECK(NULL, lepp_tetmesh_from_tetrahedra(xyz, nv, tet, nt, 0, &mesh));
    if (lepp_tetmesh_num_reoriented_input(mesh) != 0) {
        fprintf(stderr, "lepp reoriented %zu tetrahedra we oriented\n", lepp_tetmesh_num_reoriented_input(mesh));
        exit(2);
    }
    /* Boundary faces: marker 2 on the notch (a coordinate constant 0), 1 elsewhere. */
    lepp_index_t *nbr = xmalloc(4 * nt * sizeof *nbr);
    int32_t *marker = xcalloc(4 * nt, sizeof *marker);
    LEPP_CHECK(mesh, lepp_tetmesh_get_neighbors(mesh, nbr, nt));
    for (size_t t = 0; t < nt; t++)
        for (int f = 0; f < 4; f++) {
            if (nbr[4 * t + f] >= 0) continue;
            int on_notch = 0;
            for (int axis = 0; axis < 3; axis++) {
                int zero = 1;
                for (int c = 0; c < 4; c++)
                    if (c != f && xyz[3 * tet[4 * t + c] + axis] != 0.0) zero = 0;
                on_notch |= zero;
            }
            marker[4 * t + f] = on_notch ? 2 : 1;
        }
    LEPP_CHECK(mesh, lepp_tetmesh_set_face_markers(mesh, marker, nt));
    free(tet), free(id), free(xyz), free(nbr), free(marker);
    return mesh;
}

/* ------------------------------------------------------------------------ */
/* The mesh as a FEM code sees it                                           */
/* ------------------------------------------------------------------------ */

struct fe_mesh {
    size_t nv, nt;
    double *xyz;          /* 3 per vertex */
    lepp_index_t *tet;    /* 4 per tetrahedron, positively oriented */
    lepp_index_t *nbr;    /* 4 per tetrahedron, across the face opposite corner i, -1 boundary */
    int32_t *face_marker; /* 4 per tetrahedron */
};

static struct fe_mesh fe_mesh_read(const LeppTetMesh *mesh) {
    struct fe_mesh m;
    m.nv = lepp_tetmesh_num_vertices(mesh);
    m.nt = lepp_tetmesh_num_tetrahedra(mesh);
    m.xyz = xmalloc(3 * m.nv * sizeof *m.xyz);
    m.tet = xmalloc(4 * m.nt * sizeof *m.tet);
    m.nbr = xmalloc(4 * m.nt * sizeof *m.nbr);
    m.face_marker = xmalloc(4 * m.nt * sizeof *m.face_marker);
    LEPP_CHECK(mesh, lepp_tetmesh_get_vertices(mesh, m.xyz, m.nv));
    LEPP_CHECK(mesh, lepp_tetmesh_get_tetrahedra(mesh, m.tet, m.nt));
    LEPP_CHECK(mesh, lepp_tetmesh_get_neighbors(mesh, m.nbr, m.nt));
    LEPP_CHECK(mesh, lepp_tetmesh_get_face_markers(mesh, m.face_marker, m.nt));
    return m;
}

static void fe_mesh_free(struct fe_mesh *m) { free(m->xyz), free(m->tet), free(m->nbr), free(m->face_marker); }

/*
 * Numbers the unknowns: dof[v] = index of the free vertex v, or -1 for a
 * vertex on a boundary face (u = 0 on all of ∂Ω) or in no tetrahedron. Every
 * boundary face must still carry its marker (lepp hands markers to the
 * parts of a bisected face). Returns the number of unknowns, or (size_t)-1
 * if a boundary face has lost its marker.
 */
static size_t number_dofs(const struct fe_mesh *m, lepp_index_t *dof) {
    for (size_t v = 0; v < m->nv; v++) dof[v] = -2;
    for (size_t k = 0; k < 4 * m->nt; k++) dof[m->tet[k]] = 0;
    for (size_t t = 0; t < m->nt; t++)
        for (int f = 0; f < 4; f++) {
            if (m->nbr[4 * t + f] >= 0) continue;
            if (m->face_marker[4 * t + f] == 0) return (size_t)-1;
            for (int c = 0; c < 4; c++)
                if (c != f) dof[m->tet[4 * t + c]] = -1;
        }
    size_t n = 0;
    for (size_t v = 0; v < m->nv; v++) dof[v] = dof[v] == 0 ? (lepp_index_t)n++ : -1;
    return n;
}

/* The volume of tetrahedron t and the gradients of its 4 hat functions. */
static double hat_gradients(const struct fe_mesh *m, size_t t, double g[4][3]) {
    const double *p0 = &m->xyz[3 * m->tet[4 * t]];
    double a[3], b[3], c[3];
    sub3(&m->xyz[3 * m->tet[4 * t + 1]], p0, a);
    sub3(&m->xyz[3 * m->tet[4 * t + 2]], p0, b);
    sub3(&m->xyz[3 * m->tet[4 * t + 3]], p0, c);
    cross3(b, c, g[1]);
    cross3(c, a, g[2]);
    cross3(a, b, g[3]);
    double det = dot3(a, g[1]);
    for (int i = 1; i < 4; i++)
        for (int d = 0; d < 3; d++) g[i][d] /= det;
    for (int d = 0; d < 3; d++) g[0][d] = -(g[1][d] + g[2][d] + g[3][d]);
    return det / 6.0;
}

/* The smallest dihedral angle of the mesh in degrees: between the faces
   opposite corners i and j, cos = -∇λ_i.∇λ_j / (|∇λ_i| |∇λ_j|). */
static double min_dihedral(const struct fe_mesh *m) {
    double cmax = -1.0;
    for (size_t t = 0; t < m->nt; t++) {
        double g[4][3];
        hat_gradients(m, t, g);
        for (int i = 0; i < 4; i++)
            for (int j = i + 1; j < 4; j++) {
                double c = -dot3(g[i], g[j]) / sqrt(dot3(g[i], g[i]) * dot3(g[j], g[j]));
                if (c > cmax) cmax = c;
            }
    }
    return acos(cmax) * 180.0 / PI;
}

/* ------------------------------------------------------------------------ */
/* SOLVE: CSR assembly and preconditioned conjugate gradients               */
/* ------------------------------------------------------------------------ */

struct csr {
    size_t n;
    size_t *rowptr;    /* n + 1 */
    lepp_index_t *col; /* sorted within each row */
    size_t *diag;      /* position of a_ii in row i */
    double *val;
};

static void csr_free(struct csr *a) { free(a->rowptr), free(a->col), free(a->diag), free(a->val); }

/*
 * The sparsity pattern: free vertex i couples with every free vertex sharing
 * a tetrahedron. Built row by row from the vertex-to-tetrahedra lists, a
 * "seen" stamp per column removing repeats, so the cost is linear in the
 * tetrahedra (a vertex of a 3-D mesh lies in 20-100 of them).
 */
static struct csr csr_pattern(const struct fe_mesh *m, const lepp_index_t *dof, size_t n) {
    size_t *vt_ptr = xcalloc(m->nv + 1, sizeof *vt_ptr);
    for (size_t k = 0; k < 4 * m->nt; k++) vt_ptr[m->tet[k] + 1]++;
    for (size_t v = 0; v < m->nv; v++) vt_ptr[v + 1] += vt_ptr[v];
    size_t *fill = xmalloc(m->nv * sizeof *fill);
    memcpy(fill, vt_ptr, m->nv * sizeof *fill);
    lepp_index_t *vt = xmalloc(4 * m->nt * sizeof *vt);
    for (size_t k = 0; k < 4 * m->nt; k++) vt[fill[m->tet[k]]++] = (lepp_index_t)(k / 4);
    free(fill);
    lepp_index_t *vertex_of = xmalloc((n ? n : 1) * sizeof *vertex_of);
    for (size_t v = 0; v < m->nv; v++)
        if (dof[v] >= 0) vertex_of[dof[v]] = (lepp_index_t)v;

    struct csr a = {n, xmalloc((n + 1) * sizeof(size_t)), NULL, xmalloc((n ? n : 1) * sizeof(size_t)), NULL};
    size_t cap = 16 * n + 16, w = 0;
    a.col = xmalloc(cap * sizeof *a.col);
    lepp_index_t *seen = xmalloc((n ? n : 1) * sizeof *seen);
    for (size_t i = 0; i < n; i++) seen[i] = -1;
    for (size_t i = 0; i < n; i++) {
        a.rowptr[i] = w;
        size_t v = (size_t)vertex_of[i];
        for (size_t k = vt_ptr[v]; k < vt_ptr[v + 1]; k++)
            for (int c = 0; c < 4; c++) {
                lepp_index_t j = dof[m->tet[4 * (size_t)vt[k] + c]];
                if (j < 0 || seen[j] == (lepp_index_t)i) continue;
                seen[j] = (lepp_index_t)i;
                if (w == cap) cap *= 2, a.col = xrealloc(a.col, cap * sizeof *a.col);
                a.col[w++] = j;
            }
        /* Insertion sort: the row has some 15-30 entries. */
        for (size_t k = a.rowptr[i] + 1; k < w; k++) {
            lepp_index_t c = a.col[k];
            size_t q = k;
            while (q > a.rowptr[i] && a.col[q - 1] > c) a.col[q] = a.col[q - 1], q--;
            a.col[q] = c;
        }
        for (size_t k = a.rowptr[i]; k < w; k++)
            if (a.col[k] == (lepp_index_t)i) a.diag[i] = k;
    }
    a.rowptr[n] = w;
    a.col = xrealloc(a.col, (w ? w : 1) * sizeof *a.col);
    a.val = xcalloc(w, sizeof *a.val);
    free(vt_ptr), free(vt), free(vertex_of), free(seen);
    return a;
}

static size_t csr_find(const struct csr *a, lepp_index_t i, lepp_index_t j) {
    size_t k = a->rowptr[i];
    while (a->col[k] != j) k++;
    return k;
}

/* Stiffness matrix on the free vertices and the load of f = 1 (|T|/4 per corner). */
static struct csr assemble(const struct fe_mesh *m, const lepp_index_t *dof, size_t n, double *b) {
    struct csr a = csr_pattern(m, dof, n);
    memset(b, 0, n * sizeof *b);
    for (size_t t = 0; t < m->nt; t++) {
        double g[4][3], vol = hat_gradients(m, t, g);
        for (int k = 0; k < 4; k++) {
            lepp_index_t i = dof[m->tet[4 * t + k]];
            if (i < 0) continue;
            b[i] += 0.25 * vol;
            for (int l = 0; l < 4; l++) {
                lepp_index_t j = dof[m->tet[4 * t + l]];
                if (j >= 0) a.val[csr_find(&a, i, j)] += vol * dot3(g[k], g[l]);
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
 * alpha_k r_k.z_k over the last HS_DELAY iterations, is below `energy_tol`,
 * or when ||r|| <= 1e-10 ||b|| (the only test when energy_tol is 0). Returns
 * the iterations, or -1 if max_iter was not enough.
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
 * Solves for u on the free vertices (u = 0 on the others), starting from
 * what u holds there (the transferred solution). Returns the CG iterations
 * (-1: no convergence) and the discrete energy E_h = a(u_h, u_h) in *energy,
 * measured as 2 b.x - x.Ax: that is E_h minus the algebraic error squared,
 * so never above E_h.
 */
static int solve(const struct fe_mesh *m, const lepp_index_t *dof, size_t n, double *u, double energy_tol,
                 double *energy) {
    double *b = xmalloc(n * sizeof *b), *x = xmalloc(n * sizeof *x), *ax = xmalloc(n * sizeof *ax);
    struct csr a = assemble(m, dof, n, b);
    for (size_t v = 0; v < m->nv; v++)
        if (dof[v] >= 0) x[dof[v]] = u[v];
    int iterations = pcg(&a, b, x, energy_tol, 20000);
    csr_apply(&a, x, ax);
    *energy = 2.0 * dot(b, x, n) - dot(x, ax, n);
    for (size_t v = 0; v < m->nv; v++) u[v] = dof[v] >= 0 ? x[dof[v]] : 0.0;
    csr_free(&a), free(b), free(x), free(ax);
    return iterations;
}

/* ------------------------------------------------------------------------ */
/* ESTIMATE: the residual estimator                                         */
/* ------------------------------------------------------------------------ */

/*
 * η_T² = h_T² ||f + Δu_h||²_T + ½ Σ_{interior faces F of T} h_F ||[∂u_h/∂n]||²_F
 *      = h_T² |T| + ½ Σ_F h_F |F| [∂u_h/∂n]²
 * (f = 1, Δu_h = 0 and the jump constant on F for P1) with h_T = |T|^(1/3)
 * and h_F = |F|^(1/2) (equivalent to the diameters on shape-regular meshes;
 * with the longest edges instead the estimator is 2x larger, mostly its
 * volume term, and marks less sharply); each interior face is shared half
 * and half by its two tetrahedra. Face F_i (opposite corner i) has area 3|T| |∇λ_i| and
 * unit normal ∇λ_i / |∇λ_i|. Returns Σ η_T², fills eta2[t].
 */
static double estimate(const struct fe_mesh *m, const double *u, double *eta2) {
    double *grad = xmalloc(3 * m->nt * sizeof *grad), total = 0.0;
    for (size_t t = 0; t < m->nt; t++) {
        double g[4][3];
        hat_gradients(m, t, g);
        for (int d = 0; d < 3; d++) {
            grad[3 * t + d] = 0.0;
            for (int i = 0; i < 4; i++) grad[3 * t + d] += u[m->tet[4 * t + i]] * g[i][d];
        }
    }
    for (size_t t = 0; t < m->nt; t++) {
        double g[4][3], vol = hat_gradients(m, t, g), h_t = cbrt(vol);
        eta2[t] = h_t * h_t * vol;
        for (int i = 0; i < 4; i++) {
            lepp_index_t nb = m->nbr[4 * t + i];
            if (nb < 0) continue; /* Dirichlet face: no jump term */
            double glen = sqrt(dot3(g[i], g[i])), area = 3.0 * vol * glen, diff[3];
            sub3(&grad[3 * t], &grad[3 * (size_t)nb], diff);
            double jump = dot3(diff, g[i]) / glen;
            eta2[t] += 0.5 * sqrt(area) * area * jump * jump;
        }
        total += eta2[t];
    }
    free(grad);
    return total;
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
    if (x != y) return (x < y) - (x > y);
    lepp_index_t s = ((const struct indicator *)a)->t, t = ((const struct indicator *)b)->t;
    return (s > t) - (s < t); /* ties by index: the same marks on every libc */
}

/* The smallest set of tetrahedra whose indicators sum to at least θ of the
   total, handed to lepp_tetmesh_mark. Returns how many were marked. */
static size_t doerfler_mark(LeppTetMesh *mesh, const double *eta2, size_t nt, double total, double theta) {
    struct indicator *ind = xmalloc(nt * sizeof *ind);
    for (size_t t = 0; t < nt; t++) ind[t].eta2 = eta2[t], ind[t].t = (lepp_index_t)t;
    qsort(ind, nt, sizeof *ind, by_eta_descending);
    lepp_index_t *marked = xmalloc(nt * sizeof *marked);
    size_t n = 0;
    double sum = 0.0;
    while (n < nt && sum < theta * total) sum += ind[n].eta2, marked[n] = ind[n].t, n++;
    LEPP_CHECK(mesh, lepp_tetmesh_mark(mesh, marked, n));
    free(ind), free(marked);
    return n;
}

/* ------------------------------------------------------------------------ */
/* TRANSFER: the P1 field onto the refined mesh                             */
/* ------------------------------------------------------------------------ */

/*
 * Each new vertex is the midpoint of an edge whose ends have smaller
 * indices, so in index order u[v] = (u[a] + u[b]) / 2 is the exact P1
 * interpolant of the previous solution. Returns the grown array.
 */
static double *transfer(const LeppTetMesh *mesh, double *u) {
    size_t nv = lepp_tetmesh_num_vertices(mesh);
    lepp_index_t *ab = xmalloc(2 * nv * sizeof *ab);
    LEPP_CHECK(mesh, lepp_tetmesh_get_vertex_parents(mesh, ab, nv));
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

struct history {
    const char *name;
    int steps;
    double unknowns[MAX_STEPS], tets[MAX_STEPS], energy[MAX_STEPS], estimator[MAX_STEPS];
    double dihedral[MAX_STEPS], seconds[MAX_STEPS];
};

/*
 * SOLVE -> ESTIMATE -> MARK -> REFINE -> TRANSFER on `mesh` until the
 * unknowns reach `target` (uniform: target / 2, a round multiplies them by
 * about 2), one row per mesh. Returns 0, or 1 if a check failed (the solver,
 * the boundary markers, lepp_tetmesh_verify, the tetrahedra not growing,
 * the dihedral angle lepp reports against ours).
 */
/* Dörfler's bulk parameter (--theta). */
static double theta = 0.3;

static int adaptive_loop(LeppTetMesh *mesh, size_t target, int uniform, struct history *h) {
    if (uniform)
        printf("\n%s refinement (lepp_tetmesh_mark_all)\n", h->name);
    else
        printf("\n%s refinement (Doerfler theta = %.2f, lepp_tetmesh_mark)\n", h->name, theta);
    printf("%4s %8s %9s %14s %11s %8s %5s | %7s %7s %7s %7s %7s  [s]\n", "step", "unknowns", "tets",
           "E_h = a(uh,uh)", "estimator", "min dih", "CG", "solve", "estim.", "mark", "refine", "verify");
    double *u = xcalloc(lepp_tetmesh_num_vertices(mesh), sizeof *u);
    int status = 0;
    double start = now(), dihedral = NAN;
    size_t stop_at = uniform ? target / 2 : target;
    for (h->steps = 0; h->steps < MAX_STEPS;) {
        double t0 = now();
        struct fe_mesh m = fe_mesh_read(mesh);
        if (h->steps == 0) dihedral = min_dihedral(&m);
        lepp_index_t *dof = xmalloc(m.nv * sizeof *dof);
        size_t n = number_dofs(&m, dof);
        if (n == (size_t)-1) {
            printf("FAILED: a boundary face has lost its marker\n");
            status = 1;
            fe_mesh_free(&m), free(dof);
            break;
        }
        /* Nested iteration: the algebraic error need only be far below the
           discretisation error, which the previous estimator bounds. */
        double energy_tol = h->steps > 0 ? 1e-3 * h->estimator[h->steps - 1] : 0.0, energy = 0.0;
        int iterations = solve(&m, dof, n, u, energy_tol, &energy);
        double t1 = now();
        double *eta2 = xmalloc(m.nt * sizeof *eta2);
        double eta = sqrt(estimate(&m, u, eta2));
        double t2 = now();
        int s = h->steps++;
        h->unknowns[s] = (double)n, h->tets[s] = (double)m.nt, h->energy[s] = energy, h->estimator[s] = eta;
        h->dihedral[s] = dihedral;
        printf("%4d %8zu %9zu %14.10f %11.4e %8.3f %5d | %7.3f %7.3f", s, n, m.nt, energy, eta, dihedral,
               iterations, t1 - t0, t2 - t1);
        if (iterations < 0) {
            printf("\nFAILED: conjugate gradients did not converge\n");
            status = 1;
        }
        if (status != 0 || n >= stop_at || h->steps == MAX_STEPS) {
            h->seconds[s] = now() - t0;
            printf("\n");
            fe_mesh_free(&m), free(dof), free(eta2);
            break;
        }
        if (uniform)
            LEPP_CHECK(mesh, lepp_tetmesh_mark_all(mesh));
        else
            doerfler_mark(mesh, eta2, m.nt, eta * eta, theta);
        double t3 = now();
        LeppTetRefineStats stats = {.size = sizeof stats};
        LEPP_CHECK(mesh, lepp_tetmesh_refine(mesh, &stats));
        double t4 = now();
        LeppStatus verified = lepp_tetmesh_verify(mesh);
        double t5 = now();
        u = transfer(mesh, u);
        h->seconds[s] = now() - t0;
        printf(" %7.3f %7.3f %7.3f\n", t3 - t2, t4 - t3, t5 - t4);
        fflush(stdout);
        if (verified != LEPP_OK) {
            char msg[512];
            lepp_tetmesh_last_error(mesh, msg, sizeof msg);
            printf("FAILED: lepp_tetmesh_verify after step %d: %s (%s)\n", s, lepp_status_str(verified), msg);
            status = 1;
        }
        if (lepp_tetmesh_num_tetrahedra(mesh) <= m.nt || !stats.complete || stats.bisections == 0) {
            printf("FAILED: refine did not grow the mesh (%zu -> %zu tetrahedra, complete %d)\n", m.nt,
                   lepp_tetmesh_num_tetrahedra(mesh), stats.complete);
            status = 1;
        }
        if (!(fabs(stats.min_dihedral_before - dihedral) <= 1e-6)) {
            printf("FAILED: lepp's min dihedral before refine %.12f, ours %.12f\n", stats.min_dihedral_before,
                   dihedral);
            status = 1;
        }
        dihedral = stats.min_dihedral_after;
        fe_mesh_free(&m), free(dof), free(eta2);
        if (status != 0) break;
    }
    printf("%s: %d meshes in %.2f s\n", h->name, h->steps, now() - start);
    free(u);
    return status;
}

/* ------------------------------------------------------------------------ */
/* Extrapolation, rates and checks                                          */
/* ------------------------------------------------------------------------ */

/* Least-squares line y = c0 + c1 x; returns the residual sum of squares. */
static double line_fit(const double *x, const double *y, int k, double *c0, double *c1) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < k; i++) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
    *c1 = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    *c0 = (sy - *c1 * sx) / k;
    double rss = 0.0;
    for (int i = 0; i < k; i++) rss += (y[i] - *c0 - *c1 * x[i]) * (y[i] - *c0 - *c1 * x[i]);
    return rss;
}

/* How many of the last steps a fit uses: the second half, at least 4 (if there are). */
static int fit_window(const struct history *h) {
    int k = h->steps / 2 > 4 ? h->steps / 2 : 4;
    return k < h->steps ? k : h->steps;
}

/*
 * E = a(u, u) from E_h = E - C N^(-2r) over the last k steps: for each r on
 * a grid the fit is linear in (E, C); the r with the smallest residual wins.
 * Returns E, and r in *rate.
 */
static double extrapolate_energy(const struct history *h, int k, double *rate) {
    double x[MAX_STEPS], best_rss = INFINITY, best_e = NAN;
    const double *y = &h->energy[h->steps - k];
    for (int step = 0; step <= 1500; step++) {
        double r = 0.05 + 0.001 * step, e, minus_c;
        for (int i = 0; i < k; i++) x[i] = pow(h->unknowns[h->steps - k + i], -2.0 * r);
        double rss = line_fit(x, y, k, &e, &minus_c);
        if (minus_c < 0.0 && rss < best_rss) best_rss = rss, best_e = e, *rate = r;
    }
    return best_e;
}

/* Least-squares slope of log(value) against log(unknowns) over the last k steps. */
static double fitted_rate(const struct history *h, const double *value, int k) {
    double x[MAX_STEPS], y[MAX_STEPS], c0, c1;
    for (int i = 0; i < k; i++)
        x[i] = log(h->unknowns[h->steps - k + i]), y[i] = log(value[h->steps - k + i]);
    line_fit(x, y, k, &c0, &c1);
    return c1;
}

/*
 * E = a(u, u) = ∫ u, the reference for the energy error sqrt(E - E_h).
 * From this program's adaptive run to 1,063,685 unknowns (θ = 0.3, E_h =
 * 0.3976513 there): E_h = E - c η_h² (constant effectivity) over N >= 5e4
 * gives 0.397971; E_h = E - C N^(-2r) with r free gives 0.39776..0.39809
 * over windows starting at 10^3..2e5 unknowns (r = 0.28..0.56: the fit is
 * ill-conditioned). Taken as 0.39797 ± 0.0001: over 10^4..10^5 unknowns
 * that moves the adaptive rate by less than ±0.03 (-0.354..-0.315).
 */
static const double E_REF = 0.39797;

/* The table with the energy error sqrt(E_REF - E_h); fills err. */
static void print_errors(const struct history *h, double e_ref, double *err) {
    printf("\n%s: energy error sqrt(E - E_h), E = %.5f\n", h->name, e_ref);
    printf("%4s %8s %9s %11s %11s %6s %8s %8s\n", "step", "unknowns", "tets", "estimator", "energy err", "eff.",
           "min dih", "seconds");
    for (int s = 0; s < h->steps; s++) {
        err[s] = sqrt(fmax(e_ref - h->energy[s], 0.0));
        printf("%4d %8.0f %9.0f %11.4e %11.4e %6.2f %8.3f %8.3f\n", s, h->unknowns[s], h->tets[s], h->estimator[s],
               err[s], h->estimator[s] / err[s], h->dihedral[s], h->seconds[s]);
    }
}

/* ------------------------------------------------------------------------ */
/* --out-svg: the surface, by refinement level                              */
/* ------------------------------------------------------------------------ */

struct svg_face {
    double depth, level;
    float xy[6];
};

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int by_depth(const void *a, const void *b) {
    double x = ((const struct svg_face *)a)->depth, y = ((const struct svg_face *)b)->depth;
    return (x > y) - (x < y);
}

/*
 * The boundary triangles facing the viewer at (1,1,1) (outward normal with a
 * positive component along it), in an isometric projection, painted back to
 * front, each filled by level = log2(initial tetrahedron volume / volume of
 * its tetrahedron), i.e. the bisections it took, on a blue-to-yellow
 * (viridis) scale from the coarsest to the 99th percentile.
 */
static int write_svg(const LeppTetMesh *mesh, double initial_volume, const char *path) {
    struct fe_mesh m = fe_mesh_read(mesh);
    const double view[3] = {1 / sqrt(3.0), 1 / sqrt(3.0), 1 / sqrt(3.0)};
    const double right[3] = {-1 / sqrt(2.0), 1 / sqrt(2.0), 0}; /* screen x */
    const double up[3] = {-1 / sqrt(6.0), -1 / sqrt(6.0), 2 / sqrt(6.0)};
    size_t nf = 0, cap = 1024;
    struct svg_face *face = xmalloc(cap * sizeof *face);
    double min_level = INFINITY, max_level = -INFINITY;
    for (size_t t = 0; t < m.nt; t++) {
        double g[4][3], vol = hat_gradients(&m, t, g);
        for (int f = 0; f < 4; f++) {
            if (m.nbr[4 * t + f] >= 0 || dot3(g[f], view) >= -1e-12) continue; /* outward normal is -∇λ_f */
            if (nf == cap) cap *= 2, face = xrealloc(face, cap * sizeof *face);
            struct svg_face *sf = &face[nf++];
            sf->depth = 0.0;
            sf->level = log2(initial_volume / vol);
            min_level = fmin(min_level, sf->level), max_level = fmax(max_level, sf->level);
            int c = 0;
            for (int i = 0; i < 4; i++) {
                if (i == f) continue;
                const double *p = &m.xyz[3 * m.tet[4 * t + i]];
                sf->depth += dot3(p, view);
                sf->xy[2 * c] = (float)(300.0 + 170.0 * dot3(p, right));
                sf->xy[2 * c + 1] = (float)(300.0 - 170.0 * dot3(p, up));
                c++;
            }
        }
    }
    /* The scale tops out at the 99th percentile of the levels shown (the few
       faces at the re-entrant vertex go far beyond; they are yellow too). */
    double *levels = xmalloc(nf * sizeof *levels);
    for (size_t i = 0; i < nf; i++) levels[i] = face[i].level;
    qsort(levels, nf, sizeof *levels, by_value);
    double top = nf > 0 ? levels[(size_t)(0.99 * (double)(nf - 1))] : max_level;
    free(levels);
    qsort(face, nf, sizeof *face, by_depth);
    FILE *out = fopen(path, "w");
    if (out == NULL) {
        fe_mesh_free(&m), free(face);
        return 0;
    }
    fprintf(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"600\" height=\"640\" viewBox=\"0 0 600 640\">\n"
                 "<rect width=\"600\" height=\"640\" fill=\"white\"/>\n"
                 "<g stroke=\"black\" stroke-width=\"0.15\" stroke-linejoin=\"round\">\n");
    for (size_t i = 0; i < nf; i++) {
        /* viridis in 5 stops: dark blue (coarsest shown) .. yellow (finest) */
        static const double stop[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
        double s = top > min_level ? fmin(4.0, 4.0 * (face[i].level - min_level) / (top - min_level)) : 0.0;
        int k = s >= 4.0 ? 3 : (int)s;
        double w = s - k;
        int rgb[3];
        for (int c = 0; c < 3; c++) rgb[c] = (int)((1.0 - w) * stop[k][c] + w * stop[k + 1][c] + 0.5);
        fprintf(out, "<path d=\"M%.2f %.2fL%.2f %.2fL%.2f %.2fZ\" fill=\"#%02x%02x%02x\"/>\n", face[i].xy[0],
                face[i].xy[1], face[i].xy[2], face[i].xy[3], face[i].xy[4], face[i].xy[5], rgb[0], rgb[1], rgb[2]);
    }
    fprintf(out,
            "</g>\n<text x=\"300\" y=\"625\" font-family=\"sans-serif\" font-size=\"14\" text-anchor=\"middle\">"
            "Fichera corner, %zu tetrahedra, seen from (1,1,1): bisections %.0f (blue) .. %.0f (yellow; %.0f at most)"
            "</text>\n</svg>\n",
            m.nt, min_level, top, max_level);
    int ok = fclose(out) == 0;
    fe_mesh_free(&m), free(face);
    return ok;
}

/* ------------------------------------------------------------------------ */
/* main                                                                     */
/* ------------------------------------------------------------------------ */

static void usage(const char *prog) {
    printf("usage: %s [max_unknowns] [--uniform] [--theta T] [--grid G] [--out-svg FILE]\n"
           "  max_unknowns    stop the loop once the unknowns reach it (default 100000)\n"
           "  --uniform       also run uniform refinement to a comparable size, for comparison\n"
           "  --theta T       Doerfler's parameter, 0 < T <= 1 (default 0.3)\n"
           "  --grid G        cubes per octant and axis in the initial mesh (default 2)\n"
           "  --out-svg FILE  the final adaptive mesh's surface by refinement level, as SVG\n",
           prog);
}

int main(int argc, char **argv) {
    size_t target = 100000;
    int with_uniform = 0, grid = 2;
    const char *svg = NULL;
    for (int i = 1; i < argc; i++) {
        char *end;
        if (strcmp(argv[i], "--uniform") == 0) {
            with_uniform = 1;
        } else if (strcmp(argv[i], "--out-svg") == 0 && i + 1 < argc) {
            svg = argv[++i];
        } else if (strcmp(argv[i], "--theta") == 0 && i + 1 < argc) {
            theta = strtod(argv[++i], &end);
            if (*end != '\0' || !(theta > 0.0 && theta <= 1.0)) {
                usage(argv[0]);
                return 2;
            }
        } else if (strcmp(argv[i], "--grid") == 0 && i + 1 < argc) {
            long g = strtol(argv[++i], &end, 10);
            if (*end != '\0' || g < 1 || g > 40) {
                usage(argv[0]);
                return 2;
            }
            grid = (int)g;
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
    printf("-Laplace(u) = 1 on the Fichera corner (-1,1)^3 \\ [0,1)^3, u = 0 on the boundary; P1, target %zu "
           "unknowns\n",
           target);
    LeppTetMesh *initial = fichera_mesh(grid);
    double initial_volume = 1.0 / (6.0 * grid * grid * grid);
    printf("initial mesh: 7 octants x %d^3 cubes x 6 Kuhn tetrahedra = %zu tetrahedra, %zu vertices\n", grid,
           lepp_tetmesh_num_tetrahedra(initial), lepp_tetmesh_num_vertices(initial));
    LeppTetMesh *mesh = NULL;
    static struct history adaptive = {.name = "adaptive"}, uniform = {.name = "uniform"};
    LEPP_CHECK(initial, lepp_tetmesh_clone(initial, &mesh));
    int failed = adaptive_loop(mesh, target, 0, &adaptive);
    if (svg != NULL && !failed) {
        if (write_svg(mesh, initial_volume, svg))
            printf("wrote %s (%zu tetrahedra)\n", svg, lepp_tetmesh_num_tetrahedra(mesh));
        else
            printf("FAILED: cannot write %s\n", svg), failed = 1;
    }
    lepp_tetmesh_free(mesh);
    if (with_uniform && !failed) {
        LEPP_CHECK(initial, lepp_tetmesh_clone(initial, &mesh));
        failed = adaptive_loop(mesh, target, 1, &uniform);
        lepp_tetmesh_free(mesh);
    }
    lepp_tetmesh_free(initial);
    if (failed) {
        printf("poisson_fichera: FAILED\n");
        return 1;
    }
    if (adaptive.steps < 5) {
        printf("FAILED: only %d adaptive steps, too few to fit rates (raise max_unknowns)\n", adaptive.steps);
        printf("poisson_fichera: FAILED\n");
        return 1;
    }

    /* The error tables against E_REF, then this run's own extrapolation as a cross-check. */
    static double err_a[MAX_STEPS], err_u[MAX_STEPS];
    print_errors(&adaptive, E_REF, err_a);
    if (with_uniform) print_errors(&uniform, E_REF, err_u);
    int k = fit_window(&adaptive);
    double r_fit = NAN, e_fit = extrapolate_energy(&adaptive, k, &r_fit);
    printf("\nthis run's own extrapolation, E_h = E - C N^(-2r) over the last %d adaptive steps: E = %.7f, "
           "r = %.3f (E_REF = %.5f)\n",
           k, e_fit, r_fit, E_REF);
    double rate_err = fitted_rate(&adaptive, err_a, k), rate_eta = fitted_rate(&adaptive, adaptive.estimator, k);
    printf("fitted rates (least squares of log value vs log N over the last steps): adaptive %.3f "
           "(energy error, last %d steps, N %.0f..%.0f, optimal -1/3; estimator %.3f)",
           rate_err, k, adaptive.unknowns[adaptive.steps - k], adaptive.unknowns[adaptive.steps - 1], rate_eta);
    double rate_u = NAN, rate_u_eta = NAN;
    if (with_uniform) {
        int ku = fit_window(&uniform);
        rate_u = fitted_rate(&uniform, err_u, ku), rate_u_eta = fitted_rate(&uniform, uniform.estimator, ku);
        printf(", uniform %.3f (energy error, last %d steps, N %.0f..%.0f, edges: -2/9; estimator %.3f)", rate_u,
               ku, uniform.unknowns[uniform.steps - ku], uniform.unknowns[uniform.steps - 1], rate_u_eta);
    }
    printf("\n");
    if (!(rate_err <= -0.30 && rate_err >= -0.45)) {
        printf("FAILED: adaptive energy-error rate %.3f is not in [-0.45, -0.30]\n", rate_err);
        failed = 1;
    }
    if (!(rate_eta <= -0.28)) {
        printf("FAILED: adaptive estimator rate %.3f is not <= -0.28\n", rate_eta);
        failed = 1;
    }
    if (with_uniform && !(rate_u >= -0.30 && rate_u <= -0.15)) {
        printf("FAILED: uniform rate %.3f is not in [-0.30, -0.15]\n", rate_u);
        failed = 1;
    }
    if (with_uniform) {
        /* The adaptive error at the uniform run's last N, interpolated in log-log. */
        double n_u = uniform.unknowns[uniform.steps - 1], e_u = err_u[uniform.steps - 1], e_a = NAN;
        for (int s = 1; s < adaptive.steps; s++)
            if (adaptive.unknowns[s - 1] <= n_u && n_u <= adaptive.unknowns[s]) {
                double w = log(n_u / adaptive.unknowns[s - 1]) / log(adaptive.unknowns[s] / adaptive.unknowns[s - 1]);
                e_a = exp((1.0 - w) * log(err_a[s - 1]) + w * log(err_a[s]));
            }
        printf("at %.0f unknowns: uniform energy error %.4e, adaptive %.4e (%.2f times smaller)\n", n_u, e_u, e_a,
               e_u / e_a);
        if (!(e_a < 0.9 * e_u)) {
            printf("FAILED: adaptive is not at least 10%% better than uniform at %.0f unknowns\n", n_u);
            failed = 1;
        }
    }
    for (int run = 0; run < 1 + with_uniform; run++) {
        const struct history *h = run ? &uniform : &adaptive;
        double lo = INFINITY, hi = 0.0;
        for (int s = 0; s < h->steps; s++) {
            if (s > 0 && !(h->energy[s] >= h->energy[s - 1] - 1e-12)) {
                printf("FAILED: %s E_h fell from step %d to %d (nested spaces: it cannot)\n", h->name, s - 1, s);
                failed = 1;
            }
            if (!(h->energy[s] < E_REF)) {
                printf("FAILED: %s E_h = %.10f at step %d is not below E_REF\n", h->name, h->energy[s], s);
                failed = 1;
            }
            double eff = h->estimator[s] / (run ? err_u : err_a)[s];
            lo = fmin(lo, eff), hi = fmax(hi, eff);
        }
        printf("%s effectivity: %.2f..%.2f over %d steps (allowed 1..10)\n", h->name, lo, hi, h->steps);
        if (!(lo >= 1.0 && hi <= 10.0)) {
            printf("FAILED: %s effectivity outside [1, 10]\n", h->name);
            failed = 1;
        }
    }
    printf(failed ? "poisson_fichera: FAILED\n" : "poisson_fichera: all checks passed\n");
    return failed;
}
