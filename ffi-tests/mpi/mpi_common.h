/*
 * mpi_common.h: meshes, mark rules and the canonical comparison shared by
 * the MPI tests (test_mpi.c) and the MPI benchmark (bench/mpi/bench_mpi.c).
 *
 * Every rank builds the same global mesh from the same numbers (no file, no
 * clock, no rank in it), so root can compare the gathered parts with the
 * serial refinement it does itself. Marks are chosen by a rule on a
 * triangle's geometry only (its corners sorted, so the corner rotation a
 * part stores does not matter): a part and the whole mesh mark the same
 * triangles.
 */
#ifndef LEPP_MPI_COMMON_H
#define LEPP_MPI_COMMON_H

#include "lepp_mpi.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Any failure of a serial lepp call here is a bug of the test: say so and stop every rank. */
#define MUST(mesh, call)                                                                                  \
    do {                                                                                                  \
        int s_ = (call);                                                                                  \
        if (s_ != LEPP_OK) {                                                                              \
            char m_[512];                                                                                 \
            lepp_mesh_last_error((mesh), m_, sizeof m_);                                                  \
            printf("BUG %s:%d: %s: %s (%s)\n", __FILE__, __LINE__, #call, lepp_status_str(s_), m_);      \
            fflush(stdout);                                                                               \
            MPI_Abort(MPI_COMM_WORLD, 3);                                                                 \
        }                                                                                                 \
    } while (0)

static inline void *xmalloc(size_t bytes) {
    void *p = malloc(bytes ? bytes : 1);
    if (p == NULL) {
        printf("BUG: out of memory (%zu bytes)\n", bytes);
        MPI_Abort(MPI_COMM_WORLD, 3);
    }
    return p;
}

/* ------------------------------------------------------------------------ */
/* Numbers that are the same on every rank                                  */
/* ------------------------------------------------------------------------ */

/* splitmix64: a tiny RNG with a fixed seed. */
static inline uint64_t rng_next(uint64_t *state) {
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static inline double rng_uniform(uint64_t *state) { return (double)(rng_next(state) >> 11) * 0x1.0p-53; }

/* ------------------------------------------------------------------------ */
/* Triangles by their corners, whatever their rotation                      */
/* ------------------------------------------------------------------------ */

static inline int point_less(const double *a, const double *b) { return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]); }

/* The corners sorted lexicographically: a triangle's key in any part. */
static inline void sorted_corners(const double *xy, double key[6]) {
    int order[3] = {0, 1, 2};
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (point_less(&xy[2 * order[j]], &xy[2 * order[i]])) {
                int t = order[i];
                order[i] = order[j], order[j] = t;
            }
    for (int i = 0; i < 3; i++) key[2 * i] = xy[2 * order[i]], key[2 * i + 1] = xy[2 * order[i] + 1];
}

static inline int key_cmp(const void *pa, const void *pb) {
    const double *a = pa, *b = pb;
    for (int k = 0; k < 6; k++)
        if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* FNV-1a of the key's bytes and a seed: a pseudo-random number in [0, 1) per triangle. */
static inline double triangle_hash(const double *xy, uint64_t seed) {
    double key[6];
    sorted_corners(xy, key);
    unsigned char bytes[sizeof key];
    memcpy(bytes, key, sizeof key);
    uint64_t h = 1469598103934665603ull ^ seed;
    for (size_t i = 0; i < sizeof bytes; i++) h = (h ^ bytes[i]) * 1099511628211ull;
    return (double)(h >> 11) * 0x1.0p-53;
}

/* ------------------------------------------------------------------------ */
/* Mark rules                                                               */
/* ------------------------------------------------------------------------ */

enum rule_kind { RULE_RANDOM, RULE_NEAR, RULE_ALL, RULE_KEYS };

struct rule {
    enum rule_kind kind;
    const char *name;
    double fraction;      /* RULE_RANDOM */
    uint64_t seed;        /* RULE_RANDOM */
    double x, y, radius;  /* RULE_NEAR: triangles with a corner within radius (or containing the point) */
    const double *keys;   /* RULE_KEYS: sorted keys (6 doubles each) of the triangles to mark */
    size_t num_keys;
};

static inline int near_point(const double *xy, double x, double y, double r) {
    for (int i = 0; i < 3; i++)
        if (hypot(xy[2 * i] - x, xy[2 * i + 1] - y) <= r) return 1;
    /* Or the point inside (closed): r = 0 then marks the triangles at the point. */
    double s[3];
    for (int i = 0; i < 3; i++) {
        const double *a = &xy[2 * i], *b = &xy[2 * ((i + 1) % 3)];
        s[i] = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
    }
    return s[0] >= 0 && s[1] >= 0 && s[2] >= 0;
}

static inline int rule_says(const double *xy, lepp_index_t t, void *user) {
    const struct rule *r = user;
    (void)t;
    switch (r->kind) {
    case RULE_RANDOM: return triangle_hash(xy, r->seed) < r->fraction;
    case RULE_NEAR: return near_point(xy, r->x, r->y, r->radius);
    case RULE_ALL: return 1;
    case RULE_KEYS: {
        double key[6];
        sorted_corners(xy, key);
        return bsearch(key, r->keys, r->num_keys, 6 * sizeof(double), key_cmp) != NULL;
    }
    }
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Meshes                                                                   */
/* ------------------------------------------------------------------------ */

/* Boundary markers 1..4 by the direction of each boundary edge: any mesh gets some to carry. */
static inline void mark_boundary_by_direction(LeppMesh *m) {
    size_t nb = lepp_mesh_num_boundary_edges(m), nv = lepp_mesh_num_vertices(m);
    lepp_index_t *e = xmalloc(2 * nb * sizeof *e);
    int32_t *mk = xmalloc(nb * sizeof *mk);
    double *xy = xmalloc(2 * nv * sizeof *xy);
    int32_t base = lepp_mesh_index_base(m);
    MUST(m, lepp_mesh_get_boundary_edges(m, e, NULL, nb));
    MUST(m, lepp_mesh_get_vertices(m, xy, nv));
    for (size_t i = 0; i < nb; i++) {
        const double *a = &xy[2 * (e[2 * i] - base)], *b = &xy[2 * (e[2 * i + 1] - base)];
        double dx = b[0] - a[0], dy = b[1] - a[1];
        mk[i] = fabs(dx) >= fabs(dy) ? (dx > 0 ? 1 : 3) : (dy > 0 ? 2 : 4);
    }
    MUST(m, lepp_mesh_set_edge_markers_by_vertices(m, e, mk, nb));
    free(e), free(mk), free(xy);
}

/* Region markers 1..4 by the quadrant of the centroid around (cx, cy). */
static inline void mark_regions_by_quadrant(LeppMesh *m, double cx, double cy) {
    size_t nt = lepp_mesh_num_triangles(m), nv = lepp_mesh_num_vertices(m);
    lepp_index_t *tri = xmalloc(3 * nt * sizeof *tri);
    double *xy = xmalloc(2 * nv * sizeof *xy);
    int32_t *mk = xmalloc(nt * sizeof *mk), base = lepp_mesh_index_base(m);
    MUST(m, lepp_mesh_get_triangles(m, tri, nt));
    MUST(m, lepp_mesh_get_vertices(m, xy, nv));
    for (size_t t = 0; t < nt; t++) {
        double x = 0, y = 0;
        for (int i = 0; i < 3; i++) x += xy[2 * (tri[3 * t + i] - base)], y += xy[2 * (tri[3 * t + i] - base) + 1];
        mk[t] = 1 + (x > 3 * cx) + 2 * (y > 3 * cy);
    }
    MUST(m, lepp_mesh_set_triangle_markers(m, mk, nt));
    free(tri), free(xy), free(mk);
}

/* The Delaunay triangulation of the unit square's corners and n random points (the convex hull). */
static inline LeppMesh *random_mesh(size_t n, uint64_t seed) {
    double *xy = xmalloc(2 * (n + 4) * sizeof *xy);
    const double corners[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    memcpy(xy, corners, sizeof corners);
    for (size_t i = 4; i < n + 4; i++) xy[2 * i] = rng_uniform(&seed), xy[2 * i + 1] = rng_uniform(&seed);
    LeppMesh *m = NULL;
    MUST(NULL, lepp_mesh_from_pslg(xy, n + 4, NULL, 0, NULL, NULL, 0, NULL, 0, 0, &m));
    free(xy);
    mark_boundary_by_direction(m);
    mark_regions_by_quadrant(m, 0.5, 0.5);
    return m;
}

/*
 * Squares of side 1/n on [x0, x0 + w] x [y0, y0 + h] minus the cells for
 * which `skip` says so, each cut by a diagonal alternating in a checkerboard
 * (so diagonals are terminal edges of two triangles), vertices numbered
 * compactly, in index base `base`.
 */
static inline LeppMesh *grid_mesh(int n, double x0, double y0, int cols, int rows, int (*skip)(double, double),
                           int32_t base) {
    int nx = cols + 1, ny = rows + 1;
    lepp_index_t *id = xmalloc((size_t)nx * (size_t)ny * sizeof *id);
    for (int k = 0; k < nx * ny; k++) id[k] = -1;
    lepp_index_t *tri = xmalloc(6 * (size_t)cols * (size_t)rows * sizeof *tri);
    double *xy = xmalloc(2 * (size_t)nx * (size_t)ny * sizeof *xy);
    size_t nt = 0, nv = 0;
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++) {
            double cx = x0 + (i + 0.5) / n, cy = y0 + (j + 0.5) / n;
            if (skip != NULL && skip(cx, cy)) continue;
            int c[4] = {j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i};
            for (int k = 0; k < 4; k++)
                if (id[c[k]] < 0) {
                    id[c[k]] = (lepp_index_t)nv;
                    xy[2 * nv] = x0 + (double)(c[k] % nx) / n, xy[2 * nv + 1] = y0 + (double)(c[k] / nx) / n;
                    nv++;
                }
            /* Counter-clockwise halves, cut along c0-c2 or c1-c3 (checkerboard). */
            int d0[6] = {c[0], c[1], c[2], c[0], c[2], c[3]}, d1[6] = {c[0], c[1], c[3], c[1], c[2], c[3]};
            const int *h = (i + j) % 2 ? d1 : d0;
            int t0[3] = {h[0], h[1], h[2]}, t1[3] = {h[3], h[4], h[5]};
            for (int k = 0; k < 3; k++) tri[3 * nt + k] = id[t0[k]] + base, tri[3 * nt + 3 + k] = id[t1[k]] + base;
            nt += 2;
        }
    LeppMesh *m = NULL;
    MUST(NULL, lepp_mesh_from_triangles(xy, nv, tri, nt, base, &m));
    free(id), free(tri), free(xy);
    mark_boundary_by_direction(m);
    mark_regions_by_quadrant(m, x0 + 0.5 * cols / n, y0 + 0.5 * rows / n);
    return m;
}

static inline int outside_lshape(double x, double y) { return x > 0 && y < 0; }

/* The L-shape (-1,1)^2 \ [0,1)x(-1,0] in squares of side 1/n. */
static inline LeppMesh *lshape_grid(int n, int32_t base) {
    return grid_mesh(n, -1, -1, 2 * n, 2 * n, outside_lshape, base);
}

/* ------------------------------------------------------------------------ */
/* Canonical form: the set of triangles by exact coordinates, with markers  */
/* ------------------------------------------------------------------------ */

struct tri_record {
    double c[6];       /* corners, rotated so the lexicographically smallest is first */
    int32_t edge[3];   /* edge markers, rotated with the corners */
    int32_t region;
};

static inline int tri_record_cmp(const void *pa, const void *pb) {
    const struct tri_record *a = pa, *b = pb;
    int c = key_cmp(a->c, b->c);
    if (c != 0) return c;
    for (int k = 0; k < 3; k++)
        if (a->edge[k] != b->edge[k]) return a->edge[k] < b->edge[k] ? -1 : 1;
    return (a->region > b->region) - (a->region < b->region);
}

/* The triangles of a mesh as sorted records; *n of them. */
static inline struct tri_record *canonical(const LeppMesh *m, size_t *n) {
    size_t nt = lepp_mesh_num_triangles(m), nv = lepp_mesh_num_vertices(m);
    lepp_index_t *tri = xmalloc(3 * nt * sizeof *tri);
    int32_t *em = xmalloc(3 * nt * sizeof *em), *tm = xmalloc(nt * sizeof *tm), base = lepp_mesh_index_base(m);
    double *xy = xmalloc(2 * nv * sizeof *xy);
    struct tri_record *r = xmalloc(nt * sizeof *r);
    MUST(m, lepp_mesh_get_triangles(m, tri, nt));
    MUST(m, lepp_mesh_get_vertices(m, xy, nv));
    MUST(m, lepp_mesh_get_edge_markers(m, em, nt));
    MUST(m, lepp_mesh_get_triangle_markers(m, tm, nt));
    for (size_t t = 0; t < nt; t++) {
        int first = 0;
        for (int i = 1; i < 3; i++)
            if (point_less(&xy[2 * (tri[3 * t + i] - base)], &xy[2 * (tri[3 * t + first] - base)])) first = i;
        for (int i = 0; i < 3; i++) {
            int k = (first + i) % 3;
            memcpy(&r[t].c[2 * i], &xy[2 * (tri[3 * t + k] - base)], 2 * sizeof(double));
            r[t].edge[i] = em[3 * t + k];
        }
        r[t].region = tm[t];
    }
    qsort(r, nt, sizeof *r, tri_record_cmp);
    free(tri), free(em), free(tm), free(xy);
    *n = nt;
    return r;
}

#endif /* LEPP_MPI_COMMON_H */
