/*
 * Thread safety as the header states it, under ThreadSanitizer, Helgrind and
 * ASan (ffi-tests/sanitize.sh) and natively (capi/tests/ffi.rs):
 *
 * 1. WORKERS threads, each driving handles of its own through a full adaptive
 *    loop at the same time (index base 0 and 1 alternating): create from
 *    arrays; an error estimator computed in C from lepp_mesh_get_vertices /
 *    get_triangles (the P1 interpolation error of a function with a steep
 *    front), the worst fraction marked with lepp_mesh_mark, more marks by
 *    lepp_mesh_mark_by with a callback and user data; lepp_mesh_refine with
 *    statistics; a linear nodal field moved to the new mesh through
 *    lepp_mesh_get_vertex_parents (exact, ==), children checked against
 *    lepp_mesh_get_triangle_parents (area of each parent tiled exactly);
 *    lepp_mesh_quality; lepp_mesh_clone + lepp_mesh_free of the original; a
 *    PSLG meshed by lepp_mesh_from_pslg + lepp_mesh_refine_quality each
 *    round; and deliberately failing calls (bad indices that depend on the
 *    thread, so a message that leaked between threads would show) whose
 *    status, message and untouched handle are checked. Every thread's
 *    result is hashed (FNV-1a over the bytes of every array, indices made
 *    0-based) and must equal the single-threaded run's hash, bit for bit.
 * 2. WORKERS threads at once, each refining a handle of its own with 2 lepp
 *    threads (lepp_mesh_set_num_threads) in calls of more than 20,000 marks
 *    on more than half the triangles, which take lepp's threaded path: every
 *    array after each call must hash as with 1 lepp thread (big_loop).
 * 3. READERS threads reading one shared handle at once (successful const
 *    calls), against a snapshot taken before; then READERS threads making
 *    failing const calls on it (they record a message on the handle; not
 *    under TSan, see main).
 *
 * Built with -DLEPP_PLANT_RACE, the program instead has two threads write one
 * C variable without synchronisation (plant_race below): sanitize.sh requires
 * ThreadSanitizer and Helgrind to report that race, which shows that they are
 * running and watching this program.
 *
 * Messages are read into stack buffers here: common.h's last_error() uses a
 * static buffer and is not for threads.
 */
#include <pthread.h>

#include "common.h"

/* Built with -fsanitize=thread (GCC defines __SANITIZE_THREAD__, Clang has
 * __has_feature(thread_sanitizer)). */
#if defined(__SANITIZE_THREAD__)
#define UNDER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define UNDER_TSAN 1
#endif
#endif

#define WORKERS 8
#define READERS 4
#define ROUNDS 5

/* ---- FNV-1a, 64 bit ------------------------------------------------------ */

#define FNV_OFFSET 14695981039346656037ull
#define FNV_PRIME 1099511628211ull

static void fnv(uint64_t *h, const void *data, size_t n) {
    const unsigned char *p = (const unsigned char *)data;
    size_t k;
    for (k = 0; k < n; k++) {
        *h ^= p[k];
        *h *= FNV_PRIME;
    }
}

/* Indices made 0-based (-1 stays) before hashing, so both bases hash alike. */
static void fnv_indices(uint64_t *h, const lepp_index_t *idx, size_t n, int base) {
    size_t k;
    for (k = 0; k < n; k++) {
        lepp_index_t v = idx[k] == -1 ? -1 : idx[k] - base;
        fnv(h, &v, sizeof v);
    }
}

static void fnv_mesh(uint64_t *h, const LeppMesh *m) {
    Snapshot s = snapshot(m);
    int base = lepp_mesh_index_base(m);
    fnv(h, &s.nv, sizeof s.nv);
    fnv(h, &s.nt, sizeof s.nt);
    fnv(h, s.xy, 2 * s.nv * sizeof(double));
    fnv_indices(h, s.tri, 3 * s.nt, base);
    fnv_indices(h, s.nbr, 3 * s.nt, base);
    fnv_indices(h, s.tparent, s.nt, base);
    fnv_indices(h, s.vparent, 2 * s.nv, base);
    fnv(h, s.emark, 3 * s.nt * sizeof(int32_t));
    fnv(h, s.tmark, s.nt * sizeof(int32_t));
    snapshot_free(&s);
}

/* ---- Messages, thread-safely ------------------------------------------- */

/* The last message of `mesh` (NULL: of this thread) contains `part`. */
static int message_has(const LeppMesh *mesh, const char *part) {
    char buf[512];
    size_t n = lepp_mesh_last_error(mesh, buf, sizeof buf);
    if (n == 0 || strstr(buf, part) == NULL) {
        fprintf(stderr, "message \"%s\" does not contain \"%s\"\n", buf, part);
        return 0;
    }
    return 1;
}

/* ---- The adaptive loop ---------------------------------------------------- */

/* Dyadic coefficients: exact on the dyadic coordinates of a jittered grid. */
static double linear(double x, double y) {
    return 3.0 * x - 2.0 * y + 0.5;
}

/* A steep circular front, for the estimator to find. */
static double front(double x, double y) {
    return atan(60.0 * (sqrt((x - 0.3) * (x - 0.3) + (y - 0.4) * (y - 0.4)) - 0.35));
}

typedef struct {
    double err;
    lepp_index_t t;
} Scored;

static int by_error_desc(const void *a, const void *b) {
    const Scored *x = (const Scored *)a, *y = (const Scored *)b;
    if (x->err != y->err) return x->err < y->err ? 1 : -1;
    return (x->t > y->t) - (x->t < y->t);
}

/*
 * The P1 interpolation error of `front` per triangle, estimated at the edge
 * midpoints and the centroid and scaled by the area; the worst `percent`
 * are marked with lepp_mesh_mark (in the handle's base).
 */
static void mark_worst(LeppMesh *m, int percent) {
    size_t nv = lepp_mesh_num_vertices(m), nt = lepp_mesh_num_triangles(m), t, n;
    int base = lepp_mesh_index_base(m);
    double *xy = (double *)xmalloc(2 * nv * sizeof(double)), *f = (double *)xmalloc(nv * sizeof(double));
    lepp_index_t *tri = (lepp_index_t *)xmalloc(3 * nt * sizeof(lepp_index_t));
    lepp_index_t *list = (lepp_index_t *)xmalloc(nt * sizeof(lepp_index_t));
    Scored *s = (Scored *)xmalloc(nt * sizeof(Scored));
    CHECK_OK(lepp_mesh_get_vertices(m, xy, nv));
    CHECK_OK(lepp_mesh_get_triangles(m, tri, nt));
    for (t = 0; t < nv; t++) f[t] = front(xy[2 * t], xy[2 * t + 1]);
    for (t = 0; t < nt; t++) {
        lepp_index_t a = tri[3 * t] - base, b = tri[3 * t + 1] - base, c = tri[3 * t + 2] - base;
        const lepp_index_t v[3] = {a, b, c};
        double worst, cx, cy;
        int i;
        assert(a >= 0 && (size_t)a < nv && b >= 0 && (size_t)b < nv && c >= 0 && (size_t)c < nv);
        cx = (xy[2 * a] + xy[2 * b] + xy[2 * c]) / 3.0;
        cy = (xy[2 * a + 1] + xy[2 * b + 1] + xy[2 * c + 1]) / 3.0;
        worst = fabs(front(cx, cy) - (f[a] + f[b] + f[c]) / 3.0);
        for (i = 0; i < 3; i++) {
            lepp_index_t p = v[i], q = v[(i + 1) % 3];
            double e = fabs(front(0.5 * (xy[2 * p] + xy[2 * q]), 0.5 * (xy[2 * p + 1] + xy[2 * q + 1])) -
                            0.5 * (f[p] + f[q]));
            if (e > worst) worst = e;
        }
        s[t].err = worst * 0.5 * orient(xy, a, b, c);
        s[t].t = (lepp_index_t)t;
    }
    qsort(s, nt, sizeof(Scored), by_error_desc);
    n = nt * (size_t)percent / 100;
    for (t = 0; t < n; t++) list[t] = s[t].t + base;
    CHECK_OK(lepp_mesh_mark(m, list, n));
    free(xy);
    free(f);
    free(tri);
    free(list);
    free(s);
}

/* User data of the mark_by callback: a disc to refine around. */
typedef struct {
    double cx, cy, r;
    lepp_index_t next; /* the index the next call must have */
    size_t calls, marked;
} Disc;

static int mark_disc(const double *xy, lepp_index_t t, void *user) {
    Disc *d = (Disc *)user;
    double x = (xy[0] + xy[2] + xy[4]) / 3.0, y = (xy[1] + xy[3] + xy[5]) / 3.0;
    if (t != d->next) return -1; /* out of order: abort, the caller sees LEPP_ERR_CALLBACK */
    d->next++;
    d->calls++;
    if ((x - d->cx) * (x - d->cx) + (y - d->cy) * (y - d->cy) > d->r * d->r) return 0;
    d->marked++;
    return 1;
}

/*
 * A PSLG for the round: the unit square (marker 1) with a square hole whose
 * size depends on the round (marker 2), one region point with an area
 * bound. Meshed and quality-refined at 28 degrees; checked; hashed.
 */
static void pslg_round(int round, int base, int id, uint64_t *h, int *ok) {
    const double w = 0.1 + 0.05 * (round % 3);
    const double xy[16] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5 - w, 0.5 - w, 0.5 + w, 0.5 - w, 0.5 + w, 0.5 + w, 0.5 - w, 0.5 + w};
    const lepp_index_t seg0[16] = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4};
    const int32_t marks[8] = {1, 1, 1, 1, 2, 2, 2, 2};
    const double hole[2] = {0.5, 0.5}, region[4] = {0.1, 0.1, 5, 0.02};
    lepp_index_t seg[16];
    LeppMesh *p = NULL;
    LeppQualityParams qp;
    LeppQualityStats qs;
    LeppQuality q;
    char part[64];
    int k;
    for (k = 0; k < 16; k++) seg[k] = seg0[k] + base;

    /* A bad segment end first (thread-dependent, so a leaked message shows). */
    seg[3] = (lepp_index_t)(40 + id) + base;
    if (lepp_mesh_from_pslg(xy, 8, seg, 8, marks, hole, 1, region, 1, base, &p) != LEPP_ERR_INDEX_OUT_OF_RANGE ||
        p != NULL)
        *ok = 0;
    snprintf(part, sizeof part, "point index %d out of range", 40 + id + base);
    if (!message_has(NULL, part)) *ok = 0;
    seg[3] = seg0[3] + base;

    CHECK_OK(lepp_mesh_from_pslg(xy, 8, seg, 8, marks, hole, 1, region, 1, base, &p));
    lepp_quality_params_default(&qp);
    qp.min_angle_deg = 28.0;
    memset(&qs, 0, sizeof qs);
    qs.size = sizeof qs;
    CHECK_OK(lepp_mesh_refine_quality(p, &qp, &qs));
    if (qs.complete != 1 || qs.bad_left != 0 || qs.min_angle_deg < 28.0 - 1e-9) *ok = 0;
    q.size = sizeof q;
    CHECK_OK(lepp_mesh_quality(p, &q));
    if (q.min_angle.min < 28.0 - 1e-9 || q.area.max > 0.02 + 1e-15) *ok = 0;
    if (fabs(q.total_area - (1.0 - 4.0 * w * w)) > 1e-12) *ok = 0;
    assert_conforming_domain(p, 1.0 - 4.0 * w * w, 4.0 + 8.0 * w);
    fnv_mesh(h, p);
    lepp_mesh_free(p);
}

typedef struct {
    int id, base;
    uint64_t hash;
    size_t nv, nt;
    int ok;
} Run;

/* One full adaptive loop; the result is the hash and `ok`. */
static void adaptive_loop(Run *run) {
    const int base = run->base;
    Arrays a = grid_arrays(8, base, 1);
    LeppMesh *m = NULL;
    double *u;
    size_t nv, v;
    uint64_t h = FNV_OFFSET;
    int round;
    run->ok = 1;

    /* A failed creation first: the thread's own message, naming its index. */
    {
        char part[64];
        lepp_index_t keep = a.tri[7];
        a.tri[7] = (lepp_index_t)(a.nv + (size_t)run->id) + base;
        if (lepp_mesh_from_triangles(a.xy, a.nv, a.tri, a.nt, base, &m) != LEPP_ERR_INDEX_OUT_OF_RANGE || m != NULL)
            run->ok = 0;
        snprintf(part, sizeof part, "vertex index %d out of range", (int)(a.nv + (size_t)run->id) + base);
        if (!message_has(NULL, part)) run->ok = 0;
        a.tri[7] = keep;
    }
    CHECK_OK(lepp_mesh_from_triangles(a.xy, a.nv, a.tri, a.nt, base, &m));
    arrays_free(&a);

    nv = lepp_mesh_num_vertices(m);
    u = (double *)xmalloc(nv * sizeof(double));
    {
        double *xy = (double *)xmalloc(2 * nv * sizeof(double));
        CHECK_OK(lepp_mesh_get_vertices(m, xy, nv));
        for (v = 0; v < nv; v++) u[v] = linear(xy[2 * v], xy[2 * v + 1]);
        free(xy);
    }

    for (round = 0; round < ROUNDS; round++) {
        LeppRefineStats st;
        LeppQuality q;
        Disc d;
        Snapshot old, now;
        double *child_area;
        size_t t;

        mark_worst(m, 15);
        d.cx = 0.2 + 0.1 * round;
        d.cy = 0.7;
        d.r = 0.08;
        d.next = base;
        d.calls = d.marked = 0;
        CHECK_OK(lepp_mesh_mark_by(m, mark_disc, &d));
        if (d.calls != lepp_mesh_num_triangles(m)) run->ok = 0;

        /* Odd rounds: failing calls, which must leave the handle as it was. */
        if (round % 2 == 1) {
            Snapshot before = snapshot(m), after;
            lepp_index_t bad[2];
            char part[96];
            size_t nt = lepp_mesh_num_triangles(m);
            double tiny[2];
            bad[0] = base;
            bad[1] = (lepp_index_t)(nt + (size_t)run->id) + base;
            if (lepp_mesh_mark(m, bad, 2) != LEPP_ERR_INDEX_OUT_OF_RANGE) run->ok = 0;
            snprintf(part, sizeof part, "entry %d: triangle index %d out of range (mesh has %zu triangles)", 1 + base,
                     bad[1], nt);
            if (!message_has(m, part)) run->ok = 0;
            if (lepp_mesh_get_vertices(m, tiny, 1) != LEPP_ERR_BUFFER_TOO_SMALL) run->ok = 0;
            if (!message_has(m, "capacity 1 is less than")) run->ok = 0;
            if (lepp_mesh_mark_near(m, NAN, 0.5, 0.1) != LEPP_ERR_INVALID_ARGUMENT) run->ok = 0;
            after = snapshot(m);
            assert_same(&before, &after);
            snapshot_free(&before);
            snapshot_free(&after);
        }

        /* Even rounds: continue on a clone (marks included), free the original. */
        if (round % 2 == 0) {
            LeppMesh *c = NULL;
            Snapshot sm = snapshot(m), sc;
            CHECK_OK(lepp_mesh_clone(m, &c));
            sc = snapshot(c);
            assert_same(&sm, &sc);
            snapshot_free(&sm);
            snapshot_free(&sc);
            lepp_mesh_free(m);
            m = c;
        }

        old = snapshot(m);
        memset(&st, 0, sizeof st);
        st.size = sizeof st;
        CHECK_OK(lepp_mesh_refine(m, &st));
        if (st.complete != 1 || st.targets != old.marked || lepp_mesh_num_marked(m) != 0) run->ok = 0;
        if (lepp_mesh_num_triangles(m) != old.nt + st.bisections) run->ok = 0;
        if (lepp_mesh_num_vertices(m) != old.nv + st.new_vertices) run->ok = 0;
        if (st.after.min_angle < 0.5 * st.before.min_angle - 1e-9) run->ok = 0;
        now = snapshot(m);

        /* The field, through the vertex parents, in index order: exact. */
        u = (double *)realloc(u, now.nv * sizeof(double));
        assert(u != NULL);
        for (v = 0; v < now.nv; v++) {
            lepp_index_t pa = now.vparent[2 * v] - base, pb = now.vparent[2 * v + 1] - base;
            if (v < old.nv) {
                if (pa != (lepp_index_t)v || pb != (lepp_index_t)v) run->ok = 0;
                continue;
            }
            if (pa < 0 || pb < 0 || pa >= (lepp_index_t)v || pb >= (lepp_index_t)v) {
                run->ok = 0;
                continue;
            }
            u[v] = 0.5 * (u[pa] + u[pb]);
        }
        for (v = 0; v < now.nv; v++)
            if (u[v] != linear(now.xy[2 * v], now.xy[2 * v + 1])) run->ok = 0;

        /* The children of each old triangle tile it exactly. */
        child_area = (double *)xmalloc(old.nt * sizeof(double));
        memset(child_area, 0, old.nt * sizeof(double));
        for (t = 0; t < now.nt; t++) {
            lepp_index_t p = now.tparent[t] - base;
            const lepp_index_t *c = now.tri + 3 * t;
            if (p < 0 || (size_t)p >= old.nt || (t < old.nt && p != (lepp_index_t)t)) {
                run->ok = 0;
                continue;
            }
            child_area[p] += 0.5 * orient(now.xy, c[0] - base, c[1] - base, c[2] - base);
        }
        for (t = 0; t < old.nt; t++) {
            const lepp_index_t *c = old.tri + 3 * t;
            double want = 0.5 * orient(old.xy, c[0] - base, c[1] - base, c[2] - base);
            if (fabs(child_area[t] - want) > 1e-15) run->ok = 0;
        }
        free(child_area);
        snapshot_free(&old);
        snapshot_free(&now);

        q.size = sizeof q;
        CHECK_OK(lepp_mesh_quality(m, &q));
        if (q.num_triangles != lepp_mesh_num_triangles(m) || fabs(q.total_area - 1.0) > 1e-12) run->ok = 0;
        if (q.min_angle.min < 0.5 * st.before.min_angle - 1e-9) run->ok = 0;
        fnv(&h, &st.targets, sizeof st.targets);
        fnv(&h, &st.bisections, sizeof st.bisections);
        fnv(&h, &q.min_angle, sizeof q.min_angle);

        pslg_round(round, base, run->id, &h, &run->ok);
    }

    assert_conforming_unit_square(m);
    fnv_mesh(&h, m);
    fnv(&h, u, lepp_mesh_num_vertices(m) * sizeof(double));
    run->hash = h;
    run->nv = lepp_mesh_num_vertices(m);
    run->nt = lepp_mesh_num_triangles(m);
    free(u);
    lepp_mesh_free(m);
}

static void *worker(void *arg) {
    adaptive_loop((Run *)arg);
    return NULL;
}

/* ---- Lepp's own threads, in every host thread at once ---------------------- */

/*
 * Each run clones a shared jittered BIG_N x BIG_N grid (21,632 triangles,
 * base 0 or 1), sets `lepp_threads` lepp threads on its handle and refines
 * twice: everything (21,632 marks), then, on a clone of the result (which
 * keeps the setting), the worst BIG_PERCENT % of the 43,264 triangles by the
 * estimator (32,448 marks, graded towards the front, so Lepps run across
 * whatever blocks lepp cuts the plane into). Both calls take lepp's threaded
 * path, which needs 16,384 marks or more on at least half the mesh's
 * triangles (checked with a margin: 20,000 and 60 %). Every array after each
 * call and the counts of each call are hashed. Kept lean for Helgrind: no
 * statistics (they measure the whole mesh twice per call), and conformity is
 * checked in the serial run only (the others must hash alike).
 */
#define BIG_N 104
#define BIG_PERCENT 75

typedef struct {
    const LeppMesh *grid; /* shared, only cloned */
    int id, lepp_threads, conformity;
    uint64_t hash;
    size_t marks[2], nt;
    int ok;
} Big;

static void big_refine(LeppMesh *m, Big *run, int step, uint64_t *h) {
    size_t nv = lepp_mesh_num_vertices(m), nt = lepp_mesh_num_triangles(m), counts[3];
    run->marks[step] = lepp_mesh_num_marked(m);
    if (run->marks[step] < 20000 || 10 * run->marks[step] < 6 * nt) run->ok = 0;
    CHECK_OK(lepp_mesh_refine(m, NULL));
    if (lepp_mesh_num_marked(m) != 0 || lepp_mesh_num_threads(m) != run->lepp_threads) run->ok = 0;
    counts[0] = run->marks[step];
    counts[1] = lepp_mesh_num_triangles(m) - nt;
    counts[2] = lepp_mesh_num_vertices(m) - nv;
    fnv(h, counts, sizeof counts);
    fnv_mesh(h, m);
}

static void big_loop(Big *run) {
    LeppMesh *m = NULL, *c = NULL;
    uint64_t h = FNV_OFFSET;
    run->ok = 1;
    CHECK_OK(lepp_mesh_clone(run->grid, &m));
    if (lepp_mesh_num_threads(m) != 1) run->ok = 0;
    CHECK_OK(lepp_mesh_set_num_threads(m, run->lepp_threads));

    CHECK_OK(lepp_mesh_mark_all(m));
    big_refine(m, run, 0, &h);

    CHECK_OK(lepp_mesh_clone(m, &c));
    lepp_mesh_free(m);
    if (lepp_mesh_num_threads(c) != run->lepp_threads) run->ok = 0;
    mark_worst(c, BIG_PERCENT);
    big_refine(c, run, 1, &h);

    if (run->conformity) assert_conforming_unit_square(c);
    run->hash = h;
    run->nt = lepp_mesh_num_triangles(c);
    lepp_mesh_free(c);
}

static void *big_worker(void *arg) {
    big_loop((Big *)arg);
    return NULL;
}

/* ---- Readers of one handle ---------------------------------------------- */

typedef struct {
    const LeppMesh *mesh;
    const Snapshot *expected;
    int id, ok;
} Reader;

/* Reads one shared handle over and over (successful const calls only);
 * compares with the expected view. */
static void *reader(void *arg) {
    Reader *r = (Reader *)arg;
    int k;
    r->ok = 1;
    for (k = 0; k < 8; k++) {
        LeppQuality q;
        LeppMesh *copy = NULL;
        Snapshot s = snapshot(r->mesh), c;
        assert_same(r->expected, &s);
        snapshot_free(&s);
        q.size = sizeof q;
        CHECK_OK(lepp_mesh_quality(r->mesh, &q));
        if (q.num_triangles != r->expected->nt) r->ok = 0;
        CHECK_OK(lepp_mesh_verify(r->mesh));
        CHECK_OK(lepp_mesh_clone(r->mesh, &copy));
        c = snapshot(copy);
        assert_same(r->expected, &c);
        snapshot_free(&c);
        lepp_mesh_free(copy);
    }
    return NULL;
}

#ifndef UNDER_TSAN
/*
 * Failing const calls on one shared handle at once: each records its
 * message on the handle (under the handle's Rust std::sync::Mutex), each
 * thread with its own capacity, so its own message. Whatever a thread reads
 * back must be exactly one of the READERS possible messages (a torn or mixed
 * message would not be), and the mesh stays as it was.
 */
static void *failing_reader(void *arg) {
    Reader *r = (Reader *)arg;
    int k, j;
    r->ok = 1;
    for (k = 0; k < 50; k++) {
        double xy[2 * READERS];
        char buf[256];
        int known = 0;
        if (lepp_mesh_get_vertices(r->mesh, xy, (size_t)r->id + 1) != LEPP_ERR_BUFFER_TOO_SMALL) r->ok = 0;
        lepp_mesh_last_error(r->mesh, buf, sizeof buf);
        for (j = 0; j < READERS; j++) {
            char want[256];
            snprintf(want, sizeof want,
                     "lepp_mesh_get_vertices: capacity %d is less than the %zu vertices of the mesh (xy needs %zu "
                     "entries)",
                     j + 1, r->expected->nv, 2 * r->expected->nv);
            if (strcmp(buf, want) == 0) known = 1;
        }
        if (!known) {
            fprintf(stderr, "failing reader %d: unexpected message \"%s\"\n", r->id, buf);
            r->ok = 0;
        }
    }
    return NULL;
}
#endif

static void run_readers(const LeppMesh *shared, const Snapshot *expected, void *(*fn)(void *)) {
    pthread_t threads[READERS];
    Reader readers[READERS];
    int i;
    for (i = 0; i < READERS; i++) {
        readers[i].mesh = shared;
        readers[i].expected = expected;
        readers[i].id = i;
        readers[i].ok = 0;
        assert(pthread_create(&threads[i], NULL, fn, &readers[i]) == 0);
    }
    for (i = 0; i < READERS; i++) {
        assert(pthread_join(threads[i], NULL) == 0);
        assert(readers[i].ok);
    }
    assert_unchanged(shared, expected);
}

#ifdef LEPP_PLANT_RACE
/*
 * A race on purpose: both threads increment `planted` with no lock, no
 * atomic, no join in between. Both detectors must report it (in
 * planted_writer), or sanitize.sh fails. The handle each thread clones is
 * only there so that the race happens among lepp calls.
 */
static volatile long planted = 0;

static void *planted_writer(void *arg) {
    LeppMesh *copy = NULL;
    int k;
    CHECK_OK(lepp_mesh_clone((const LeppMesh *)arg, &copy));
    for (k = 0; k < 1000; k++) planted = planted + 1;
    lepp_mesh_free(copy);
    return NULL;
}

static int plant_race(void) {
    pthread_t a, b;
    LeppMesh *m = grid(4, 0, 1);
    assert(pthread_create(&a, NULL, planted_writer, m) == 0);
    assert(pthread_create(&b, NULL, planted_writer, m) == 0);
    assert(pthread_join(a, NULL) == 0);
    assert(pthread_join(b, NULL) == 0);
    lepp_mesh_free(m);
    /* Exit 0 of its own: a detector that saw nothing lets it pass, and
     * sanitize.sh then fails. */
    printf("c threads: planted race run (planted = %ld); a race detector must have reported it\n", planted);
    return 0;
}
#endif

static int run_tests(void) {
    pthread_t threads[WORKERS];
    Run runs[WORKERS], reference;
    LeppMesh *shared = grid(12, 0, 1);
    Snapshot expected;
    int i;

    reference.id = 0;
    reference.base = 0;
    adaptive_loop(&reference);
    assert(reference.ok);

    for (i = 0; i < WORKERS; i++) {
        runs[i].id = i + 1;
        runs[i].base = i % 2;
        assert(pthread_create(&threads[i], NULL, worker, &runs[i]) == 0);
    }
    for (i = 0; i < WORKERS; i++) assert(pthread_join(threads[i], NULL) == 0);
    for (i = 0; i < WORKERS; i++) {
        if (!runs[i].ok || runs[i].hash != reference.hash) {
            fprintf(stderr, "thread %d (base %d): ok %d, hash %016llx, reference %016llx\n", runs[i].id,
                    runs[i].base, runs[i].ok, (unsigned long long)runs[i].hash, (unsigned long long)reference.hash);
        }
        assert(runs[i].ok);
        assert(runs[i].hash == reference.hash && runs[i].nv == reference.nv && runs[i].nt == reference.nt);
    }
    printf("ok %d threads, each a full adaptive loop of %d rounds on its own handles (bases 0 and 1; %zu "
           "triangles, hash %016llx equal to the single-threaded run)\n",
           WORKERS, ROUNDS, reference.nt, (unsigned long long)reference.hash);
    tests_passed++;

    {
        pthread_t big_threads[WORKERS];
        Big big[WORKERS], serial;
        LeppMesh *grids[2];
        grids[0] = grid(BIG_N, 0, 1);
        grids[1] = grid(BIG_N, 1, 1);
        memset(&serial, 0, sizeof serial);
        serial.grid = grids[0];
        serial.lepp_threads = 1;
        serial.conformity = 1;
        big_loop(&serial);
        assert(serial.ok && serial.marks[0] >= 20000 && serial.marks[1] >= 20000);
        for (i = 0; i < WORKERS; i++) {
            memset(&big[i], 0, sizeof big[i]);
            big[i].grid = grids[i % 2];
            big[i].id = i + 1;
            big[i].lepp_threads = 2;
            assert(pthread_create(&big_threads[i], NULL, big_worker, &big[i]) == 0);
        }
        for (i = 0; i < WORKERS; i++) assert(pthread_join(big_threads[i], NULL) == 0);
        for (i = 0; i < WORKERS; i++) {
            if (!big[i].ok || big[i].hash != serial.hash)
                fprintf(stderr, "thread %d (base %d, %d lepp threads): ok %d, hash %016llx, serial %016llx\n",
                        big[i].id, i % 2, big[i].lepp_threads, big[i].ok, (unsigned long long)big[i].hash,
                        (unsigned long long)serial.hash);
            assert(big[i].ok && big[i].hash == serial.hash && big[i].nt == serial.nt);
        }
        lepp_mesh_free(grids[0]);
        lepp_mesh_free(grids[1]);
        printf("ok %d threads, each refining its own handle on 2 lepp threads (bases 0 and 1; calls of %zu and %zu "
               "marks; %zu triangles, hash %016llx equal to 1 lepp thread's)\n",
               WORKERS, serial.marks[0], serial.marks[1], serial.nt, (unsigned long long)serial.hash);
        tests_passed++;
    }

    CHECK_OK(lepp_mesh_mark_all(shared));
    CHECK_OK(lepp_mesh_refine(shared, NULL));
    expected = snapshot(shared);
    run_readers(shared, &expected, reader);
    printf("ok %d threads reading one handle (%zu triangles)\n", READERS, expected.nt);
    tests_passed++;

#ifdef UNDER_TSAN
    /* ThreadSanitizer sees none of the Rust code (it is not instrumented), so
     * it cannot see the handle's std::sync::Mutex (atomics and futex calls
     * inside liblepp) that hands the message from one thread to the next, and
     * would report the malloc/free of the message strings as a race. Helgrind,
     * which sees every instruction, runs this part (see helgrind.supp). */
    printf("ok (skipped under ThreadSanitizer) %d threads failing const calls on one handle\n", READERS);
#else
    run_readers(shared, &expected, failing_reader);
    printf("ok %d threads failing const calls on one handle (messages whole, mesh unchanged)\n", READERS);
    tests_passed++;
#endif
    snapshot_free(&expected);
    lepp_mesh_free(shared);

    printf("c threads: %d passed, 0 failed\n", tests_passed);
    return 0;
}

int main(void) {
#ifdef LEPP_PLANT_RACE
    (void)run_tests; /* the planted race only */
    return plant_race();
#else
    return run_tests();
#endif
}
