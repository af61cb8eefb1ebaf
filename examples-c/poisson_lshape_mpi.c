/*
 * poisson_lshape_mpi.c: the adaptive P1 loop of poisson_lshape.c on the
 * L-shaped domain, distributed over MPI ranks: lepp refines each rank's part
 * (lepp_mpi_refine), PETSc solves (an MPI AIJ matrix, KSP CG with GAMG).
 *
 *   -Δu = 0 in Ω = (-1,1)^2 \ [0,1)x(-1,0],   u = g = r^(2/3) sin(2θ/3) on ∂Ω
 *
 * The loop, per step:
 *   number     lepp_mpi_number_vertices: PETSc's rows, rank r owning a
 *              contiguous block (the vertices it holds with the lowest rank)
 *   solve      each rank assembles its triangles (rows of other ranks go
 *              through PETSc's stash), Dirichlet rows and columns eliminated
 *              by MatZeroRowsColumns, CG + GAMG
 *   estimate   the residual (jump) estimator; across an interface edge the
 *              neighbour's gradient comes from the rank across it (both sides
 *              list their shared edges in the same order)
 *   mark       Dörfler θ = 0.5 over all ranks: the threshold found by
 *              bisection with MPI_Allreduce, the same set as sorting globally
 *   refine     lepp_mpi_refine
 *   balance    when the largest part has more than 1.3 times the mean, gather
 *              on rank 0, lepp_mpi_partition, scatter again (a simple, not a
 *              scalable repartitioning: docs/mpi.md says what else to do)
 * Prints per step the unknowns, the energy error, the estimator, the
 * triangles of each rank and the refine's rounds and bytes; at the end it
 * fits the rate of error against unknowns over the last half of the steps
 * and exits non-zero unless it is the optimal ≈ -1/2 (as the serial loop).
 *
 *   mpicc -O2 -std=c11 -Iinclude examples-c/poisson_lshape_mpi.c mpi/lepp_mpi.c \
 *         $(pkg-config --cflags --libs PETSc) target/release/liblepp.a -lpthread -ldl -lm \
 *         -o poisson_lshape_mpi
 *   mpirun -np 4 --oversubscribe ./poisson_lshape_mpi [max_unknowns]   (default 100000)
 */
#include "lepp_mpi.h"

#include <petscksp.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int rank, size;

/* A failed lepp call ends the run on every rank (they all fail together in lepp_mpi_*). */
#define LEPP_CHECK(mesh, call)                                                                        \
    do {                                                                                              \
        int s_ = (call);                                                                              \
        if (s_ != LEPP_OK) {                                                                          \
            char m_[1024];                                                                            \
            lepp_mesh_last_error((mesh), m_, sizeof m_);                                              \
            printf("[rank %d] %s failed: %s (%s)\n", rank, #call, lepp_status_str(s_), m_);           \
            MPI_Abort(MPI_COMM_WORLD, 2);                                                             \
        }                                                                                             \
    } while (0)

#define LEPP_MPI_CHECK(call)                                                                          \
    do {                                                                                              \
        int s_ = (call);                                                                              \
        if (s_ != LEPP_OK) {                                                                          \
            char m_[2048];                                                                            \
            lepp_mpi_last_error(m_, sizeof m_);                                                       \
            printf("[rank %d] %s failed: %s (%s)\n", rank, #call, lepp_status_str(s_), m_);           \
            MPI_Abort(MPI_COMM_WORLD, 2);                                                             \
        }                                                                                             \
    } while (0)

static void *xmalloc(size_t bytes) {
    void *p = malloc(bytes ? bytes : 1);
    if (p == NULL) {
        printf("[rank %d] out of memory (%zu bytes)\n", rank, bytes);
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
    return p;
}

/* ------------------------------------------------------------------------ */
/* The exact solution (as poisson_lshape.c)                                 */
/* ------------------------------------------------------------------------ */

static const double PI = 3.14159265358979323846;

static double polar_angle(double x, double y) {
    double t = atan2(y, x);
    return t < 0.0 ? t + 2.0 * PI : t;
}

static double u_exact(double x, double y) {
    double r = hypot(x, y);
    return r == 0.0 ? 0.0 : pow(r, 2.0 / 3.0) * sin(2.0 / 3.0 * polar_angle(x, y));
}

static void grad_exact(double x, double y, double g[2]) {
    double r = hypot(x, y), t = polar_angle(x, y);
    double c = 2.0 / 3.0 * pow(r, -1.0 / 3.0);
    g[0] = -c * sin(t / 3.0);
    g[1] = c * cos(t / 3.0);
}

/* ------------------------------------------------------------------------ */
/* A rank's part as the FEM code sees it                                    */
/* ------------------------------------------------------------------------ */

struct fe_part {
    size_t nv, nt, ns;
    int32_t base;
    double *xy;
    lepp_index_t *tri, *nbr; /* 0-based here */
    int32_t *emark;
    lepp_index_t *shared;    /* 2 per shared edge, 0-based */
    int32_t *srank;
    int64_t *row;            /* global number (PETSc row) of each vertex */
    int32_t *owned;
    int64_t num_rows, first_row, my_rows;
};

static struct fe_part fe_read(const LeppMesh *part) {
    struct fe_part m = {.nv = lepp_mesh_num_vertices(part), .nt = lepp_mesh_num_triangles(part)};
    m.base = lepp_mesh_index_base(part);
    LEPP_CHECK(part, lepp_mesh_num_shared_edges(part, &m.ns));
    m.xy = xmalloc(2 * m.nv * sizeof *m.xy);
    m.tri = xmalloc(3 * m.nt * sizeof *m.tri);
    m.nbr = xmalloc(3 * m.nt * sizeof *m.nbr);
    m.emark = xmalloc(3 * m.nt * sizeof *m.emark);
    m.shared = xmalloc(2 * m.ns * sizeof *m.shared);
    m.srank = xmalloc(m.ns * sizeof *m.srank);
    m.row = xmalloc(m.nv * sizeof *m.row);
    m.owned = xmalloc(m.nv * sizeof *m.owned);
    LEPP_CHECK(part, lepp_mesh_get_vertices(part, m.xy, m.nv));
    LEPP_CHECK(part, lepp_mesh_get_triangles(part, m.tri, m.nt));
    LEPP_CHECK(part, lepp_mesh_get_neighbors(part, m.nbr, m.nt));
    LEPP_CHECK(part, lepp_mesh_get_edge_markers(part, m.emark, m.nt));
    LEPP_CHECK(part, lepp_mesh_get_shared_edges(part, m.shared, m.srank, m.ns));
    for (size_t k = 0; k < 3 * m.nt; k++) m.tri[k] -= m.base, m.nbr[k] = m.nbr[k] < 0 ? -1 : m.nbr[k] - m.base;
    for (size_t k = 0; k < 2 * m.ns; k++) m.shared[k] -= m.base;
    LEPP_MPI_CHECK(lepp_mpi_number_vertices(PETSC_COMM_WORLD, part, m.row, m.owned, &m.num_rows));
    m.my_rows = 0;
    for (size_t v = 0; v < m.nv; v++) m.my_rows += m.owned[v];
    /* lepp numbers rank r's owned vertices first_row.. in a block: PETSc's ownership range. */
    (void)MPI_Exscan(&m.my_rows, &m.first_row, 1, MPI_INT64_T, MPI_SUM, PETSC_COMM_WORLD);
    if (rank == 0) m.first_row = 0;
    return m;
}

static void fe_free(struct fe_part *m) {
    free(m->xy), free(m->tri), free(m->nbr), free(m->emark), free(m->shared), free(m->srank), free(m->row);
    free(m->owned);
}

/* Twice the area of triangle t and the gradients of its hat functions times that. */
static double hat_gradients(const struct fe_part *m, size_t t, double bx[3], double by[3]) {
    const double *p[3];
    for (int i = 0; i < 3; i++) p[i] = &m->xy[2 * m->tri[3 * t + i]];
    for (int i = 0; i < 3; i++) {
        const double *a = p[(i + 1) % 3], *b = p[(i + 2) % 3];
        bx[i] = a[1] - b[1];
        by[i] = b[0] - a[0];
    }
    return (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
}

static void grad_uh(const struct fe_part *m, const double *u, size_t t, double g[2]) {
    double bx[3], by[3], area2 = hat_gradients(m, t, bx, by);
    g[0] = g[1] = 0.0;
    for (int i = 0; i < 3; i++) {
        double ui = u[m->tri[3 * t + i]];
        g[0] += ui * bx[i] / area2;
        g[1] += ui * by[i] / area2;
    }
}

/* ------------------------------------------------------------------------ */
/* SOLVE with PETSc                                                         */
/* ------------------------------------------------------------------------ */

/*
 * The Dirichlet vertices: endpoints of edges with a boundary marker. A rank
 * may hold a boundary vertex without the boundary edge (parts touching at a
 * vertex), so the ranks that know add 1 into a vector and the owner reads it.
 */
static PetscErrorCode dirichlet_rows(const struct fe_part *m, Vec flag, PetscInt **rows, PetscInt *nrows) {
    PetscFunctionBeginUser;
    PetscCall(VecSet(flag, 0.0));
    for (size_t t = 0; t < m->nt; t++)
        for (int i = 0; i < 3; i++)
            if (m->emark[3 * t + i] != 0)
                for (int k = 1; k <= 2; k++)
                    PetscCall(VecSetValue(flag, (PetscInt)m->row[m->tri[3 * t + (i + k) % 3]], 1.0, ADD_VALUES));
    PetscCall(VecAssemblyBegin(flag));
    PetscCall(VecAssemblyEnd(flag));
    const PetscScalar *f;
    PetscCall(VecGetArrayRead(flag, &f));
    *rows = xmalloc((size_t)m->my_rows * sizeof **rows);
    *nrows = 0;
    for (PetscInt i = 0; i < (PetscInt)m->my_rows; i++)
        if (f[i] > 0) (*rows)[(*nrows)++] = (PetscInt)m->first_row + i;
    PetscCall(VecRestoreArrayRead(flag, &f));
    PetscFunctionReturn(0);
}

/* The stiffness matrix of the part's triangles, added into the global matrix. */
static PetscErrorCode assemble(const struct fe_part *m, Mat a) {
    PetscFunctionBeginUser;
    for (size_t t = 0; t < m->nt; t++) {
        double bx[3], by[3], area2 = hat_gradients(m, t, bx, by);
        PetscInt r[3];
        PetscScalar k[9];
        for (int i = 0; i < 3; i++) {
            r[i] = (PetscInt)m->row[m->tri[3 * t + i]];
            for (int j = 0; j < 3; j++) k[3 * i + j] = (bx[i] * bx[j] + by[i] * by[j]) / (2.0 * area2);
        }
        PetscCall(MatSetValues(a, 3, r, 3, r, k, ADD_VALUES));
    }
    PetscCall(MatAssemblyBegin(a, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(a, MAT_FINAL_ASSEMBLY));
    PetscFunctionReturn(0);
}

/* x = g on the Dirichlet rows this rank owns (the owner has their coordinates). */
static PetscErrorCode boundary_values(const struct fe_part *m, const PetscInt *rows, PetscInt nrows, Vec x) {
    PetscFunctionBeginUser;
    PetscScalar *xv;
    PetscCall(VecSet(x, 0.0));
    PetscCall(VecGetArray(x, &xv));
    int64_t *local = xmalloc((size_t)m->my_rows * sizeof *local); /* owned row -> local vertex */
    for (size_t v = 0; v < m->nv; v++)
        if (m->owned[v]) local[m->row[v] - m->first_row] = (int64_t)v;
    for (PetscInt k = 0; k < nrows; k++) {
        int64_t v = local[rows[k] - m->first_row];
        xv[rows[k] - m->first_row] = u_exact(m->xy[2 * v], m->xy[2 * v + 1]);
    }
    free(local);
    PetscCall(VecRestoreArray(x, &xv));
    PetscFunctionReturn(0);
}

/* u at every vertex the part holds (owned or not), from the distributed solution. */
static PetscErrorCode local_values(const struct fe_part *m, Vec x, double *u) {
    PetscFunctionBeginUser;
    PetscInt *idx = xmalloc(m->nv * sizeof *idx);
    for (size_t v = 0; v < m->nv; v++) idx[v] = (PetscInt)m->row[v];
    IS is;
    Vec loc;
    VecScatter sc;
    PetscCall(ISCreateGeneral(PETSC_COMM_SELF, (PetscInt)m->nv, idx, PETSC_COPY_VALUES, &is));
    PetscCall(VecCreateSeq(PETSC_COMM_SELF, (PetscInt)m->nv, &loc));
    PetscCall(VecScatterCreate(x, is, loc, NULL, &sc));
    PetscCall(VecScatterBegin(sc, x, loc, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(sc, x, loc, INSERT_VALUES, SCATTER_FORWARD));
    const PetscScalar *l;
    PetscCall(VecGetArrayRead(loc, &l));
    for (size_t v = 0; v < m->nv; v++) u[v] = l[v];
    PetscCall(VecRestoreArrayRead(loc, &l));
    PetscCall(VecScatterDestroy(&sc));
    PetscCall(VecDestroy(&loc));
    PetscCall(ISDestroy(&is));
    free(idx);
    PetscFunctionReturn(0);
}

/* Solves on the distributed mesh; u receives the solution at the part's vertices. */
static PetscErrorCode solve(const struct fe_part *m, double *u, PetscInt *iterations, int *converged,
                            int64_t *unknowns) {
    PetscFunctionBeginUser;
    Mat a;
    Vec x, b, flag;
    KSP ksp;
    PC pc;
    PetscInt n = (PetscInt)m->my_rows, nrows = 0, *rows = NULL;
    PetscCall(MatCreate(PETSC_COMM_WORLD, &a));
    PetscCall(MatSetSizes(a, n, n, (PetscInt)m->num_rows, (PetscInt)m->num_rows));
    PetscCall(MatSetType(a, MATAIJ));
    /* P1 on a Lepp-refined mesh: a vertex has few neighbours (angles stay bounded below). */
    PetscCall(MatSeqAIJSetPreallocation(a, 16, NULL));
    PetscCall(MatMPIAIJSetPreallocation(a, 16, NULL, 8, NULL));
    PetscCall(MatSetOption(a, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
    PetscCall(assemble(m, a));
    PetscCall(MatCreateVecs(a, &x, &b));
    PetscCall(VecDuplicate(x, &flag));
    PetscCall(dirichlet_rows(m, flag, &rows, &nrows));
    int64_t fixed = nrows, all_fixed;
    PetscCallMPI(MPI_Allreduce(&fixed, &all_fixed, 1, MPI_INT64_T, MPI_SUM, PETSC_COMM_WORLD));
    *unknowns = m->num_rows - all_fixed; /* the free vertices, as poisson_lshape.c counts them */
    PetscCall(boundary_values(m, rows, nrows, x));
    PetscCall(VecSet(b, 0.0));
    /* Rows and columns of the Dirichlet vertices: identity, and their values moved into b. */
    PetscCall(MatZeroRowsColumns(a, nrows, rows, 1.0, x, b));
    PetscCall(KSPCreate(PETSC_COMM_WORLD, &ksp));
    PetscCall(KSPSetOperators(ksp, a, a));
    PetscCall(KSPSetType(ksp, KSPCG));
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PCSetType(pc, PCGAMG));
    PetscCall(KSPSetTolerances(ksp, 1e-10, 1e-14, PETSC_DEFAULT, 2000));
    PetscCall(KSPSetFromOptions(ksp));
    PetscCall(KSPSolve(ksp, b, x));
    KSPConvergedReason reason;
    PetscCall(KSPGetConvergedReason(ksp, &reason));
    PetscCall(KSPGetIterationNumber(ksp, iterations));
    *converged = reason > 0;
    PetscCall(local_values(m, x, u));
    free(rows);
    PetscCall(KSPDestroy(&ksp));
    PetscCall(VecDestroy(&flag));
    PetscCall(VecDestroy(&b));
    PetscCall(VecDestroy(&x));
    PetscCall(MatDestroy(&a));
    PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------------ */
/* ESTIMATE: jumps of ∇u_h, across interfaces too                           */
/* ------------------------------------------------------------------------ */

struct edge_slot {
    lepp_index_t a, b; /* vertices, a < b */
    lepp_index_t t;    /* the triangle with this boundary edge */
    int i;             /* and the edge's place in it (opposite corner i) */
};

static int by_vertices(const void *pa, const void *pb) {
    const struct edge_slot *x = pa, *y = pb;
    if (x->a != y->a) return x->a < y->a ? -1 : 1;
    return (x->b > y->b) - (x->b < y->b);
}

/* For each shared edge, the part's triangle on it and the edge's place there. */
static struct edge_slot *triangles_on_shared_edges(const struct fe_part *m) {
    struct edge_slot *slot = xmalloc(3 * m->nt * sizeof *slot);
    size_t n = 0;
    for (size_t t = 0; t < m->nt; t++)
        for (int i = 0; i < 3; i++)
            if (m->nbr[3 * t + i] < 0) {
                lepp_index_t a = m->tri[3 * t + (i + 1) % 3], b = m->tri[3 * t + (i + 2) % 3];
                slot[n++] = (struct edge_slot){a < b ? a : b, a < b ? b : a, (lepp_index_t)t, i};
            }
    qsort(slot, n, sizeof *slot, by_vertices);
    struct edge_slot *on = xmalloc(m->ns * sizeof *on);
    for (size_t e = 0; e < m->ns; e++) {
        lepp_index_t a = m->shared[2 * e], b = m->shared[2 * e + 1];
        struct edge_slot key = {a < b ? a : b, a < b ? b : a, 0, 0};
        struct edge_slot *hit = bsearch(&key, slot, n, sizeof *slot, by_vertices);
        if (hit == NULL) {
            printf("[rank %d] shared edge %zu is no boundary edge of the part\n", rank, e);
            MPI_Abort(MPI_COMM_WORLD, 2);
        }
        on[e] = *hit;
    }
    free(slot);
    return on;
}

/*
 * The gradient of the triangle across each shared edge, from the rank
 * there: both sides list the shared edges sorted by (rank, global ids), so
 * the k-th edge shared with r here is the k-th edge shared with us there.
 */
static double *gradients_across(const struct fe_part *m, const double *grad, const struct edge_slot *on) {
    double *mine = xmalloc(2 * m->ns * sizeof *mine), *theirs = xmalloc(2 * m->ns * sizeof *theirs);
    MPI_Request *req = xmalloc(2 * m->ns * sizeof *req);
    for (size_t e = 0; e < m->ns; e++) mine[2 * e] = grad[2 * on[e].t], mine[2 * e + 1] = grad[2 * on[e].t + 1];
    int nreq = 0;
    for (size_t first = 0, last; first < m->ns; first = last) {
        for (last = first; last < m->ns && m->srank[last] == m->srank[first];) last++;
        int count = (int)(2 * (last - first));
        (void)MPI_Irecv(&theirs[2 * first], count, MPI_DOUBLE, m->srank[first], 7, PETSC_COMM_WORLD, &req[nreq++]);
        (void)MPI_Isend(&mine[2 * first], count, MPI_DOUBLE, m->srank[first], 7, PETSC_COMM_WORLD, &req[nreq++]);
    }
    (void)MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
    free(mine), free(req);
    return theirs;
}

/* ½ h_E² [∂u_h/∂n]² of the edge opposite corner i of t, against the gradient g across it. */
static double jump_term(const struct fe_part *m, size_t t, int i, const double *gt, const double *g) {
    const double *a = &m->xy[2 * m->tri[3 * t + (i + 1) % 3]], *b = &m->xy[2 * m->tri[3 * t + (i + 2) % 3]];
    double ex = b[0] - a[0], ey = b[1] - a[1], h = hypot(ex, ey);
    double jump = ((gt[0] - g[0]) * ey - (gt[1] - g[1]) * ex) / h;
    return 0.5 * h * h * jump * jump;
}

/* η_T² per triangle of the part (as poisson_lshape.c); returns the global Σ η_T². */
static double estimate(const struct fe_part *m, const double *u, double *eta2) {
    double *grad = xmalloc(2 * m->nt * sizeof *grad), local = 0.0, total;
    for (size_t t = 0; t < m->nt; t++) grad_uh(m, u, t, &grad[2 * t]), eta2[t] = 0.0;
    struct edge_slot *on = triangles_on_shared_edges(m);
    double *across = gradients_across(m, grad, on);
    for (size_t t = 0; t < m->nt; t++)
        for (int i = 0; i < 3; i++) {
            lepp_index_t n = m->nbr[3 * t + i];
            if (n >= 0) eta2[t] += jump_term(m, t, i, &grad[2 * t], &grad[2 * n]);
        }
    for (size_t e = 0; e < m->ns; e++) {
        size_t t = (size_t)on[e].t;
        eta2[t] += jump_term(m, t, on[e].i, &grad[2 * t], &across[2 * e]);
    }
    for (size_t t = 0; t < m->nt; t++) local += eta2[t];
    (void)MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    free(grad), free(on), free(across);
    return total;
}

/* ------------------------------------------------------------------------ */
/* The true error (Dunavant's 7-point rule, cut towards the corner)         */
/* ------------------------------------------------------------------------ */

static const double Q7_A[3] = {1.0 / 3.0, 0.059715871789770, 0.797426985353087};
static const double Q7_B[3] = {1.0 / 3.0, 0.470142064105115, 0.101286507323456};
static const double Q7_W[3] = {0.225000000000000, 0.132394152788506, 0.125939180544827};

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
    for (int o = 0; o < 3; o++)
        for (int k = 0; k < (o == 0 ? 1 : 3); k++) {
            double l[3] = {Q7_B[o], Q7_B[o], Q7_B[o]};
            l[k] = Q7_A[o];
            double x = l[0] * p0[0] + l[1] * p1[0] + l[2] * p2[0], y = l[0] * p0[1] + l[1] * p1[1] + l[2] * p2[1];
            double ge[2];
            grad_exact(x, y, ge);
            s += Q7_W[o] * ((ge[0] - g[0]) * (ge[0] - g[0]) + (ge[1] - g[1]) * (ge[1] - g[1]));
        }
    return area * s;
}

/* ||∇(u - u_h)|| over the whole domain (each triangle is on one rank). */
static double energy_error(const struct fe_part *m, const double *u) {
    double local = 0.0, total;
    for (size_t t = 0; t < m->nt; t++) {
        double g[2];
        grad_uh(m, u, t, g);
        local += error2_on(&m->xy[2 * m->tri[3 * t]], &m->xy[2 * m->tri[3 * t + 1]], &m->xy[2 * m->tri[3 * t + 2]],
                           g, 12);
    }
    (void)MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    return sqrt(total);
}

/* ------------------------------------------------------------------------ */
/* MARK: Dörfler over all ranks                                             */
/* ------------------------------------------------------------------------ */

static double sum_at_least(const double *eta2, size_t nt, double tau) {
    double local = 0.0, total;
    for (size_t t = 0; t < nt; t++) local += eta2[t] >= tau ? eta2[t] : 0.0;
    (void)MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    return total;
}

/*
 * The largest τ with Σ_{η_T² >= τ} η_T² >= θ Σ η_T²: the triangles the
 * serial loop's sort-and-take-the-head picks (up to ties), found by
 * bisection on τ, one MPI_Allreduce a step, no global sort.
 */
static size_t doerfler_mark(LeppMesh *part, const double *eta2, size_t nt, double total, double theta) {
    double local_max = 0.0, hi, lo = 0.0;
    for (size_t t = 0; t < nt; t++) local_max = fmax(local_max, eta2[t]);
    (void)MPI_Allreduce(&local_max, &hi, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi);
        if (sum_at_least(eta2, nt, mid) >= theta * total)
            lo = mid;
        else
            hi = mid;
    }
    lepp_index_t *marked = xmalloc(nt * sizeof *marked);
    size_t n = 0;
    int32_t base = lepp_mesh_index_base(part);
    for (size_t t = 0; t < nt; t++)
        if (eta2[t] >= lo) marked[n++] = (lepp_index_t)t + base;
    LEPP_CHECK(part, lepp_mesh_mark(part, marked, n));
    free(marked);
    unsigned long long mine = n, all;
    (void)MPI_Allreduce(&mine, &all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
    return (size_t)all;
}

/* ------------------------------------------------------------------------ */
/* The loop                                                                 */
/* ------------------------------------------------------------------------ */

/* Rank 0's initial mesh: Lepp-Delaunay at 28 degrees, area 0.02 (poisson_lshape.c's). */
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
    LEPP_CHECK(mesh, lepp_mesh_refine_quality(mesh, &params, NULL));
    return mesh;
}

/* Scatters rank 0's whole mesh (NULL elsewhere) by lepp_mpi_partition. */
static LeppMesh *distribute(const LeppMesh *whole) {
    int32_t *part_of = NULL;
    if (rank == 0) {
        part_of = xmalloc(lepp_mesh_num_triangles(whole) * sizeof *part_of);
        LEPP_MPI_CHECK(lepp_mpi_partition(whole, size, part_of));
    }
    LeppMesh *part = NULL;
    LEPP_MPI_CHECK(lepp_mpi_scatter(PETSC_COMM_WORLD, 0, whole, part_of, &part));
    free(part_of);
    return part;
}

/*
 * Repartitions when the largest part exceeds 1.3 times the mean: gathers the
 * parts on rank 0 (lepp_mpi_gather merges them by global id), partitions,
 * scatters. Returns the part to go on with (the same one if balanced).
 */
static LeppMesh *rebalance(LeppMesh *part, int *moved) {
    unsigned long long nt = lepp_mesh_num_triangles(part), max, sum;
    (void)MPI_Allreduce(&nt, &max, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, PETSC_COMM_WORLD);
    (void)MPI_Allreduce(&nt, &sum, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, PETSC_COMM_WORLD);
    *moved = (double)max > 1.3 * (double)sum / size;
    if (!*moved) return part;
    LeppMesh *whole = NULL;
    LEPP_MPI_CHECK(lepp_mpi_gather(PETSC_COMM_WORLD, 0, part, &whole));
    lepp_mesh_free(part);
    part = distribute(whole);
    lepp_mesh_free(whole);
    return part;
}

enum { MAX_STEPS = 100 };

struct history {
    int steps;
    double unknowns[MAX_STEPS], error[MAX_STEPS];
};

/* Rank 0 prints every rank's triangle count. */
static void print_counts(const LeppMesh *part) {
    unsigned long long nt = lepp_mesh_num_triangles(part);
    unsigned long long *all = rank == 0 ? xmalloc((size_t)size * sizeof *all) : NULL;
    (void)MPI_Gather(&nt, 1, MPI_UNSIGNED_LONG_LONG, all, 1, MPI_UNSIGNED_LONG_LONG, 0, PETSC_COMM_WORLD);
    if (rank == 0) {
        printf(" [");
        for (int r = 0; r < size; r++) printf(r ? " %llu" : "%llu", all[r]);
        printf("]");
    }
    free(all);
}

/* One line: the refine's rounds, splits and bytes summed over the ranks, the slowest rank's time. */
static void print_refine(const LeppMpiStats *st) {
    unsigned long long mine[2] = {st->splits_sent, st->bytes_sent}, sum[2];
    double seconds;
    (void)MPI_Reduce(mine, sum, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, PETSC_COMM_WORLD);
    (void)MPI_Reduce(&st->seconds, &seconds, 1, MPI_DOUBLE, MPI_MAX, 0, PETSC_COMM_WORLD);
    if (rank == 0) printf(" | %zu rounds %llu splits %llu B %.4f s", st->rounds, sum[0], sum[1], seconds);
}

static int adaptive_loop(LeppMesh *part, size_t target, struct history *h) {
    if (rank == 0)
        printf("%4s %9s %11s %11s %5s | triangles per rank | refine: rounds, splits, bytes, time\n", "step",
               "unknowns", "energy err", "estimator", "CG");
    int status = 0;
    for (h->steps = 0; h->steps < MAX_STEPS;) {
        struct fe_part m = fe_read(part);
        double *u = xmalloc(m.nv * sizeof *u), *eta2 = xmalloc(m.nt * sizeof *eta2);
        PetscInt iterations = 0;
        int converged = 0;
        int64_t unknowns = 0;
        PetscCallAbort(PETSC_COMM_WORLD, solve(&m, u, &iterations, &converged, &unknowns));
        double eta = sqrt(estimate(&m, u, eta2)), err = energy_error(&m, u);
        int s = h->steps++;
        h->unknowns[s] = (double)unknowns, h->error[s] = err;
        if (rank == 0) printf("%4d %9lld %11.4e %11.4e %5d", s, (long long)unknowns, err, eta, (int)iterations);
        print_counts(part);
        if (!converged) {
            if (rank == 0) printf("\nFAILED: CG did not converge\n");
            status = 1;
        }
        if (status != 0 || (size_t)unknowns >= target || h->steps == MAX_STEPS) {
            if (rank == 0) printf("\n");
            fe_free(&m), free(u), free(eta2);
            break;
        }
        doerfler_mark(part, eta2, m.nt, eta * eta, 0.5);
        LeppMpiStats st = {.size = sizeof st};
        LEPP_MPI_CHECK(lepp_mpi_refine(PETSC_COMM_WORLD, part, &st));
        print_refine(&st);
        int moved;
        part = rebalance(part, &moved);
        if (rank == 0) printf("%s\n", moved ? " (repartitioned)" : "");
        fflush(stdout);
        fe_free(&m), free(u), free(eta2);
    }
    lepp_mesh_free(part);
    return status;
}

/* Least-squares slope of log(error) against log(unknowns) over the last k steps. */
static double fitted_rate(const struct history *h, int k) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int s = h->steps - k; s < h->steps; s++) {
        double x = log(h->unknowns[s]), y = log(h->error[s]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

int main(int argc, char **argv) {
    size_t target = 100000;
    PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    MPI_Comm_size(PETSC_COMM_WORLD, &size);
    if (argc > 1 && argv[1][0] != '-') {
        char *end;
        double v = strtod(argv[1], &end);
        if (*end != '\0' || !(v >= 100 && v < 2e9)) {
            if (rank == 0) printf("usage: %s [max_unknowns] [PETSc options]\n", argv[0]);
            PetscCall(PetscFinalize());
            return 2;
        }
        target = (size_t)v;
    }
    LeppMesh *whole = rank == 0 ? lshape_mesh() : NULL;
    if (rank == 0)
        printf("-Laplace(u) = 0 on the L-shape, P1, %d ranks, target %zu unknowns; initial mesh %zu triangles\n",
               size, target, lepp_mesh_num_triangles(whole));
    LeppMesh *part = distribute(whole);
    lepp_mesh_free(whole);
    struct history h = {0};
    int failed = adaptive_loop(part, target, &h);
    if (!failed && rank == 0) {
        int k = h.steps / 2 > 3 ? h.steps / 2 : 3;
        k = k < h.steps ? k : h.steps;
        double rate = fitted_rate(&h, k);
        printf("fitted rate (last %d steps): %.3f (optimal -0.5; the serial loop gets about -0.5)\n", k, rate);
        if (!(rate <= -0.45)) {
            printf("FAILED: rate %.3f is not <= -0.45\n", rate);
            failed = 1;
        }
    }
    (void)MPI_Bcast(&failed, 1, MPI_INT, 0, PETSC_COMM_WORLD);
    if (rank == 0) printf(failed ? "poisson_lshape_mpi: FAILED\n" : "poisson_lshape_mpi: all checks passed\n");
    PetscCall(PetscFinalize());
    return failed;
}
