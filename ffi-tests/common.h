/*
 * Helpers shared by the C tests: meshes made in code, a snapshot of
 * everything a handle shows (to prove failed calls change nothing), and a
 * conformity check written from scratch in C, independent of lepp's own
 * lepp_mesh_verify().
 */
#ifndef LEPP_TEST_COMMON_H
#define LEPP_TEST_COMMON_H

#undef NDEBUG
#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lepp.h"

#define CHECK_OK(call) assert((call) == LEPP_OK)

static inline void *xmalloc(size_t n) {
    void *p = malloc(n ? n : 1);
    assert(p != NULL);
    return p;
}

/* The last error message of `mesh` (NULL: of this thread), in a static buffer. */
static inline const char *last_error(const LeppMesh *mesh) {
    static char buf[512];
    size_t n = lepp_mesh_last_error(mesh, buf, sizeof buf);
    assert(n == strlen(buf) || n >= sizeof buf);
    return buf;
}

/* Asserts that the last message (of `mesh`, or of the thread) contains `part`. */
static inline void assert_message_has(const LeppMesh *mesh, const char *part) {
    const char *msg = last_error(mesh);
    if (strstr(msg, part) == NULL) {
        fprintf(stderr, "message \"%s\" does not contain \"%s\"\n", msg, part);
        assert(0 && "message lacks the expected text");
    }
}

/*
 * The unit square as an n x n grid of squares, each cut by its rising
 * diagonal: vertex (i, j) at (i/n, j/n) has index j*(n+1) + i. With `jitter`
 * the interior vertices move by dyadic amounts, so every coordinate (and
 * every midpoint lepp will compute) stays exactly representable.
 */
typedef struct {
    size_t nv, nt;
    double *xy;
    lepp_index_t *tri;
} Arrays;

static inline Arrays grid_arrays(int n, int base, int jitter) {
    Arrays a;
    int i, j;
    a.nv = (size_t)((n + 1) * (n + 1));
    a.nt = (size_t)(2 * n * n);
    a.xy = (double *)xmalloc(2 * a.nv * sizeof(double));
    a.tri = (lepp_index_t *)xmalloc(3 * a.nt * sizeof(lepp_index_t));
    for (j = 0; j <= n; j++) {
        for (i = 0; i <= n; i++) {
            int v = j * (n + 1) + i;
            double x = (double)i / n, y = (double)j / n;
            if (jitter && i > 0 && i < n && j > 0 && j < n) {
                x += (double)(((i * 7 + j * 3) % 5) - 2) / (16.0 * n);
                y += (double)(((i * 5 + j * 11) % 5) - 2) / (16.0 * n);
            }
            a.xy[2 * v] = x;
            a.xy[2 * v + 1] = y;
        }
    }
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++) {
            lepp_index_t v00 = j * (n + 1) + i, v10 = v00 + 1, v01 = v00 + n + 1, v11 = v01 + 1;
            lepp_index_t *t = a.tri + 6 * (j * n + i);
            t[0] = v00 + base; t[1] = v10 + base; t[2] = v11 + base;
            t[3] = v00 + base; t[4] = v11 + base; t[5] = v01 + base;
        }
    }
    return a;
}

static inline void arrays_free(Arrays *a) {
    free(a->xy);
    free(a->tri);
}

static inline LeppMesh *grid(int n, int base, int jitter) {
    Arrays a = grid_arrays(n, base, jitter);
    LeppMesh *m = NULL;
    CHECK_OK(lepp_mesh_from_triangles(a.xy, a.nv, a.tri, a.nt, base, &m));
    assert(m != NULL);
    arrays_free(&a);
    return m;
}

/* Everything a handle shows through the API. */
typedef struct {
    size_t nv, nt, marked;
    double *xy;
    lepp_index_t *tri, *nbr, *tparent, *vparent;
    int32_t *emark, *tmark;
} Snapshot;

static inline Snapshot snapshot(const LeppMesh *m) {
    Snapshot s;
    s.nv = lepp_mesh_num_vertices(m);
    s.nt = lepp_mesh_num_triangles(m);
    s.marked = lepp_mesh_num_marked(m);
    s.xy = (double *)xmalloc(2 * s.nv * sizeof(double));
    s.tri = (lepp_index_t *)xmalloc(3 * s.nt * sizeof(lepp_index_t));
    s.nbr = (lepp_index_t *)xmalloc(3 * s.nt * sizeof(lepp_index_t));
    s.tparent = (lepp_index_t *)xmalloc(s.nt * sizeof(lepp_index_t));
    s.vparent = (lepp_index_t *)xmalloc(2 * s.nv * sizeof(lepp_index_t));
    s.emark = (int32_t *)xmalloc(3 * s.nt * sizeof(int32_t));
    s.tmark = (int32_t *)xmalloc(s.nt * sizeof(int32_t));
    CHECK_OK(lepp_mesh_get_vertices(m, s.xy, s.nv));
    CHECK_OK(lepp_mesh_get_triangles(m, s.tri, s.nt));
    CHECK_OK(lepp_mesh_get_neighbors(m, s.nbr, s.nt));
    CHECK_OK(lepp_mesh_get_triangle_parents(m, s.tparent, s.nt));
    CHECK_OK(lepp_mesh_get_vertex_parents(m, s.vparent, s.nv));
    CHECK_OK(lepp_mesh_get_edge_markers(m, s.emark, s.nt));
    CHECK_OK(lepp_mesh_get_triangle_markers(m, s.tmark, s.nt));
    return s;
}

static inline void snapshot_free(Snapshot *s) {
    free(s->xy);
    free(s->tri);
    free(s->nbr);
    free(s->tparent);
    free(s->vparent);
    free(s->emark);
    free(s->tmark);
}

static inline void assert_same(const Snapshot *a, const Snapshot *b) {
    assert(a->nv == b->nv && a->nt == b->nt && a->marked == b->marked);
    assert(memcmp(a->xy, b->xy, 2 * a->nv * sizeof(double)) == 0);
    assert(memcmp(a->tri, b->tri, 3 * a->nt * sizeof(lepp_index_t)) == 0);
    assert(memcmp(a->nbr, b->nbr, 3 * a->nt * sizeof(lepp_index_t)) == 0);
    assert(memcmp(a->tparent, b->tparent, a->nt * sizeof(lepp_index_t)) == 0);
    assert(memcmp(a->vparent, b->vparent, 2 * a->nv * sizeof(lepp_index_t)) == 0);
    assert(memcmp(a->emark, b->emark, 3 * a->nt * sizeof(int32_t)) == 0);
    assert(memcmp(a->tmark, b->tmark, a->nt * sizeof(int32_t)) == 0);
}

/* Asserts the handle shows exactly what `before` recorded. */
static inline void assert_unchanged(const LeppMesh *m, const Snapshot *before) {
    Snapshot now = snapshot(m);
    assert_same(before, &now);
    snapshot_free(&now);
}

static inline double orient(const double *xy, lepp_index_t a, lepp_index_t b, lepp_index_t c) {
    const double *p = xy + 2 * a, *q = xy + 2 * b, *r = xy + 2 * c;
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
}

static inline int cmp_u64(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/*
 * Conformity, checked in C: indices in range, counter-clockwise triangles,
 * neighbour links symmetric across the same edge in opposite directions,
 * every edge in at most two triangles and in two exactly when both sides
 * link, and the domain's area and boundary length (for the unit square 1
 * and 4), which no mesh with a hanging node or a gap could show.
 */
static inline void assert_conforming_domain(const LeppMesh *m, double want_area, double want_boundary) {
    Snapshot s = snapshot(m);
    int base = lepp_mesh_index_base(m);
    size_t t, k;
    int i;
    double area = 0.0, boundary = 0.0;
    uint64_t *keys = (uint64_t *)xmalloc(3 * s.nt * sizeof(uint64_t));
    for (k = 0; k < 3 * s.nt; k++) {
        s.tri[k] -= base;
        if (s.nbr[k] != -1) s.nbr[k] -= base;
        assert(s.tri[k] >= 0 && (size_t)s.tri[k] < s.nv);
        assert(s.nbr[k] >= -1 && s.nbr[k] < (lepp_index_t)s.nt);
    }
    for (t = 0; t < s.nt; t++) {
        const lepp_index_t *v = s.tri + 3 * t;
        double o = orient(s.xy, v[0], v[1], v[2]);
        assert(o > 0.0);
        area += 0.5 * o;
        for (i = 0; i < 3; i++) {
            lepp_index_t a = v[(i + 1) % 3], b = v[(i + 2) % 3], n = s.nbr[3 * t + (size_t)i];
            uint64_t lo = (uint64_t)(a < b ? a : b), hi = (uint64_t)(a < b ? b : a);
            keys[3 * t + (size_t)i] = (lo << 32) | hi;
            if (n == -1) {
                double dx = s.xy[2 * a] - s.xy[2 * b], dy = s.xy[2 * a + 1] - s.xy[2 * b + 1];
                boundary += sqrt(dx * dx + dy * dy);
            } else {
                const lepp_index_t *w = s.tri + 3 * n;
                int j, back = -1;
                for (j = 0; j < 3; j++)
                    if (s.nbr[3 * (size_t)n + (size_t)j] == (lepp_index_t)t) back = j;
                assert(back >= 0);
                assert(w[(back + 1) % 3] == b && w[(back + 2) % 3] == a);
            }
        }
    }
    qsort(keys, 3 * s.nt, sizeof(uint64_t), cmp_u64);
    for (k = 0; k < 3 * s.nt; k++) {
        size_t run = 1;
        while (k + run < 3 * s.nt && keys[k + run] == keys[k]) run++;
        assert(run <= 2);
        k += run - 1;
    }
    assert(fabs(area - want_area) < 1e-12 * want_area);
    assert(fabs(boundary - want_boundary) < 1e-12 * want_boundary);
    free(keys);
    snapshot_free(&s);
    assert(lepp_mesh_verify(m) == LEPP_OK);
}

static inline void assert_conforming_unit_square(const LeppMesh *m) { assert_conforming_domain(m, 1.0, 4.0); }

/* Each test program is one translation unit: RUN counts and reports its cases. */
static int tests_passed = 0;

#define RUN(test)                         \
    do {                                  \
        test();                           \
        tests_passed++;                   \
        printf("ok %s\n", #test);         \
        fflush(stdout);                   \
    } while (0)

/* A small reproducible generator (the tests need no randomness beyond it). */
static inline uint32_t lcg(uint32_t *state) {
    *state = *state * 1664525u + 1013904223u;
    return *state >> 8;
}

/* Marks about one triangle in `every`, chosen by the generator. */
static inline void mark_random(LeppMesh *m, uint32_t *state, uint32_t every) {
    size_t nt = lepp_mesh_num_triangles(m), t, n = 0;
    int base = lepp_mesh_index_base(m);
    lepp_index_t *list = (lepp_index_t *)xmalloc(nt * sizeof(lepp_index_t));
    for (t = 0; t < nt; t++)
        if (lcg(state) % every == 0) list[n++] = (lepp_index_t)t + base;
    CHECK_OK(lepp_mesh_mark(m, list, n));
    free(list);
}

#endif
