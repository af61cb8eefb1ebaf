/*
 * Hostile input through the C ABI: what test_api.c and test_pslg.c do not
 * already try. For lepp_mesh_from_triangles, lepp_mesh_from_pslg, the
 * marking functions and the getters: NaN/infinite/huge/tiny coordinates,
 * (nearly) duplicate points, (nearly) collinear and inverted and overlapping
 * triangles, non-manifold edges and vertices, extreme indices, the wrong
 * index base, counts whose size_t arithmetic would overflow (passed with a
 * pointer to an inaccessible page: any read would crash), crossing,
 * overlapping and touching segments, segments through points, holes outside
 * the domain, input corners of 1 and 0.01 degrees, capacity-0 buffers.
 *
 * Each case asserts the specific status, that the message names the culprit
 * (index or value), that `*out` is untouched after a failed creation and
 * that a handle is unchanged after a failed call on it (snapshot before and
 * after), and prints one line
 *
 *   CASE <entry point> | <input> | <status name> | <message>
 *
 * (the README's table of hostile inputs is made from these lines). Each
 * group of cases runs in a child process with a time limit, so a crash or a
 * hang inside lepp is reported as a BUG line instead of ending the run; a
 * wrong status or message is a BUG line too. BUG lines do not stop the
 * program, so one run reports them all; capi/tests/ffi.rs fails on any of them,
 * and a sanitizer or Valgrind report in a child (its exit code: 1, 86, 87)
 * fails the program itself.
 *
 * Built with -std=c11 -Wall -Wextra -Wpedantic -Werror.
 */
#define _DEFAULT_SOURCE /* fork, mmap, alarm */
#include <float.h>
#include <limits.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "common.h"

/* ---- Reporting ------------------------------------------------------------ */

static const char *status_name(int s) {
    static const char *const names[] = {
        "LEPP_OK",
        "LEPP_ERR_NULL_ARGUMENT",
        "LEPP_ERR_INVALID_ARGUMENT",
        "LEPP_ERR_BAD_INDEX_BASE",
        "LEPP_ERR_BUFFER_TOO_SMALL",
        "LEPP_ERR_INDEX_OUT_OF_RANGE",
        "LEPP_ERR_NON_FINITE",
        "LEPP_ERR_COORDINATE_RANGE",
        "LEPP_ERR_REPEATED_VERTEX",
        "LEPP_ERR_DEGENERATE_TRIANGLE",
        "LEPP_ERR_NON_MANIFOLD",
        "LEPP_ERR_OVERLAP",
        "LEPP_ERR_DUPLICATE",
        "LEPP_ERR_INCONSISTENT_MARKER",
        "LEPP_ERR_TOO_LARGE",
        "LEPP_ERR_CALLBACK",
        "LEPP_ERR_INTERNAL",
        "LEPP_ERR_DUPLICATE_POINT",
        "LEPP_ERR_ZERO_LENGTH_SEGMENT",
        "LEPP_ERR_SEGMENTS_CROSS",
        "LEPP_ERR_SEGMENTS_OVERLAP",
        "LEPP_ERR_SEGMENT_THROUGH_POINT",
        "LEPP_ERR_UNBOUNDED_DOMAIN",
        "LEPP_ERR_EMPTY_DOMAIN",
        "LEPP_ERR_SEED_OUTSIDE_DOMAIN",
        "LEPP_ERR_SEED_ON_BOUNDARY",
        "LEPP_ERR_IO",
        "LEPP_ERR_PARTITION",
    };
    if (s < 0 || (size_t)s >= sizeof names / sizeof names[0]) return "(unknown status)";
    return names[s];
}

/* BUG lines of the current child (its exit code tells the parent). */
static int bugs_here = 0;

static void bug(const char *entry, const char *input, const char *what) {
    printf("BUG %s | %s | %s\n", entry, input, what);
    fflush(stdout);
    bugs_here++;
}

/*
 * The verdict on one call: prints the CASE line (`note` replaces the message
 * column for a successful call, e.g. what the mesh looks like) and a BUG line
 * if the status is not `want` or the message (of `mesh`, or of the thread
 * when `mesh` is NULL) lacks `part1` or `part2`. Returns 1 if all is well.
 */
static int verdict(const char *entry, const char *input, LeppStatus got, LeppStatus want, const LeppMesh *mesh,
                   const char *part1, const char *part2, const char *note) {
    char msg[512] = "";
    char what[768];
    int ok = 1;
    if (got != LEPP_OK) lepp_mesh_last_error(mesh, msg, sizeof msg);
    printf("CASE %s | %s | %s | %s\n", entry, input, status_name(got),
           got != LEPP_OK ? msg : (note ? note : "-"));
    fflush(stdout);
    if (got != want) {
        snprintf(what, sizeof what, "status %s, expected %s", status_name(got), status_name(want));
        bug(entry, input, what);
        ok = 0;
    } else if (got != LEPP_OK) {
        if (strstr(msg, entry) != msg) {
            snprintf(what, sizeof what, "message \"%s\" does not start with the function name", msg);
            bug(entry, input, what);
            ok = 0;
        }
        if ((part1 && !strstr(msg, part1)) || (part2 && !strstr(msg, part2))) {
            snprintf(what, sizeof what, "message \"%s\" does not name the culprit (\"%s\"%s%s%s)", msg, part1,
                     part2 ? ", \"" : "", part2 ? part2 : "", part2 ? "\"" : "");
            bug(entry, input, what);
            ok = 0;
        }
    }
    return ok;
}

/* ---- Helpers ------------------------------------------------------------ */

/* A page that may not be read or written: a pointer for calls that must not
 * touch memory (a read would end the child with SIGSEGV, reported as a BUG). */
static void *noaccess_page(void) {
    void *p = mmap(NULL, 4096, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    assert(p != MAP_FAILED);
    return p;
}

static int not_a_handle;
#define SENTINEL ((LeppMesh *)(void *)&not_a_handle)

/* lepp_mesh_from_triangles expected to fail: checks status, message, *out. */
static void ft_fails(const char *input, const double *xy, size_t nv, const lepp_index_t *tri, size_t nt, int base,
                     LeppStatus want, const char *part1, const char *part2) {
    LeppMesh *out = SENTINEL;
    LeppStatus s = lepp_mesh_from_triangles(xy, nv, tri, nt, base, &out);
    verdict("lepp_mesh_from_triangles", input, s, want, NULL, part1, part2, NULL);
    if (s == LEPP_OK) {
        lepp_mesh_free(out);
    } else if (out != SENTINEL) {
        bug("lepp_mesh_from_triangles", input, "*out was written by a failed call");
    }
}

/* The mesh after a successful creation: verify, refine `rounds` rounds of
 * marks on every triangle; fills `note` with what happened. Returns 0 on a
 * broken mesh (and prints BUG). */
static int exercise(LeppMesh *m, int rounds, const char *entry, const char *input, char *note, size_t cap) {
    int r, complete = 1;
    size_t nt0 = lepp_mesh_num_triangles(m);
    LeppQuality q;
    if (lepp_mesh_verify(m) != LEPP_OK) {
        bug(entry, input, "lepp_mesh_verify fails on the new mesh");
        return 0;
    }
    for (r = 0; r < rounds; r++) {
        LeppRefineStats st;
        st.size = sizeof st;
        CHECK_OK(lepp_mesh_mark_all(m));
        if (lepp_mesh_refine(m, &st) != LEPP_OK) {
            bug(entry, input, "lepp_mesh_refine failed");
            return 0;
        }
        if (!st.complete) complete = 0;
        if (lepp_mesh_verify(m) != LEPP_OK) {
            bug(entry, input, "lepp_mesh_verify fails after lepp_mesh_refine");
            return 0;
        }
        CHECK_OK(lepp_mesh_clear_marks(m));
    }
    q.size = sizeof q;
    CHECK_OK(lepp_mesh_quality(m, &q));
    snprintf(note, cap, "accepted: %zu triangles; after %d rounds of mark_all + refine: %zu triangles, verify ok, %s, "
             "min angle %.3g deg",
             nt0, rounds, q.num_triangles,
             complete ? "complete" : "complete = 0 (stopped early)", q.min_angle.min);
    return 1;
}

/* lepp_mesh_from_triangles expected to succeed; the mesh is refined. */
static void ft_accepts(const char *input, const double *xy, size_t nv, const lepp_index_t *tri, size_t nt, int base,
                       int rounds, const char *remark) {
    LeppMesh *m = NULL;
    char note[400], full[600];
    LeppStatus s = lepp_mesh_from_triangles(xy, nv, tri, nt, base, &m);
    if (s != LEPP_OK) {
        verdict("lepp_mesh_from_triangles", input, s, LEPP_OK, NULL, NULL, NULL, NULL);
        return;
    }
    if (!exercise(m, rounds, "lepp_mesh_from_triangles", input, note, sizeof note)) {
        lepp_mesh_free(m);
        return;
    }
    snprintf(full, sizeof full, "%s%s%s", note, remark ? "; " : "", remark ? remark : "");
    verdict("lepp_mesh_from_triangles", input, s, LEPP_OK, NULL, NULL, NULL, full);
    lepp_mesh_free(m);
}

/* A call on an existing handle expected to fail and change nothing. */
#define ON_HANDLE_FAILS(entry, input, m, call, want, part1, part2)                   \
    do {                                                                             \
        Snapshot before_ = snapshot(m), after_;                                      \
        LeppStatus s_ = (call);                                                      \
        verdict(entry, input, s_, want, m, part1, part2, NULL);                      \
        after_ = snapshot(m);                                                        \
        if (!same_snapshot(&before_, &after_)) bug(entry, input, "the handle changed"); \
        snapshot_free(&before_);                                                     \
        snapshot_free(&after_);                                                      \
    } while (0)

/* assert_same without asserting. */
static int same_snapshot(const Snapshot *a, const Snapshot *b) {
    return a->nv == b->nv && a->nt == b->nt && a->marked == b->marked &&
           memcmp(a->xy, b->xy, 2 * a->nv * sizeof(double)) == 0 &&
           memcmp(a->tri, b->tri, 3 * a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->nbr, b->nbr, 3 * a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->tparent, b->tparent, a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->vparent, b->vparent, 2 * a->nv * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->emark, b->emark, 3 * a->nt * sizeof(int32_t)) == 0 &&
           memcmp(a->tmark, b->tmark, a->nt * sizeof(int32_t)) == 0;
}

static const double SQ[8] = {0, 0, 1, 0, 1, 1, 0, 1};
static const lepp_index_t SQ_TRI[6] = {0, 1, 2, 0, 2, 3};

/* A grid handle with some history: one refine and one pending mark. */
static LeppMesh *busy_grid(int base) {
    LeppMesh *m = grid(3, base, 1);
    lepp_index_t t = (lepp_index_t)base + 4;
    CHECK_OK(lepp_mesh_mark(m, &t, 1));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    t = (lepp_index_t)base + 2;
    CHECK_OK(lepp_mesh_mark(m, &t, 1));
    return m;
}

/* ---- lepp_mesh_from_triangles: coordinates --------------------------------- */

static void ft_coordinates(void) {
    double xy[10];
    const lepp_index_t tri1[6] = {1, 2, 3, 1, 3, 4};
    memcpy(xy, SQ, sizeof SQ);
    xy[10 - 2] = 0.5;
    xy[10 - 1] = 0.5;

    xy[2] = -INFINITY;
    ft_fails("x = -inf at vertex 1", xy, 4, SQ_TRI, 2, 0, LEPP_ERR_NON_FINITE, "vertex 1", "-inf");
    xy[2] = 1;
    xy[0] = NAN;
    ft_fails("x = NaN at vertex 1 (base 1)", xy, 4, tri1, 2, 1, LEPP_ERR_NON_FINITE, "vertex 1", "NaN");
    xy[0] = 0;
    xy[9] = -NAN;
    ft_fails("y = -NaN at unused vertex 4", xy, 5, SQ_TRI, 2, 0, LEPP_ERR_NON_FINITE, "vertex 4", "NaN");
    xy[9] = INFINITY;
    ft_fails("y = +inf at unused vertex 4", xy, 5, SQ_TRI, 2, 0, LEPP_ERR_NON_FINITE, "vertex 4", "inf");
    xy[9] = 0.5;
    xy[1] = -1e300;
    ft_fails("y = -1e300 at vertex 1 (base 1)", xy, 4, tri1, 2, 1, LEPP_ERR_COORDINATE_RANGE, "vertex 1", "-1e300");
    xy[1] = 0;
    xy[8] = DBL_MAX;
    ft_fails("x = DBL_MAX at unused vertex 4", xy, 5, SQ_TRI, 2, 0, LEPP_ERR_COORDINATE_RANGE, "vertex 4", "e308");
    xy[8] = 0.5;
    xy[4] = nextafter(1e150, INFINITY);
    ft_fails("x = 1e150 + 1 ulp at vertex 2", xy, 4, SQ_TRI, 2, 0, LEPP_ERR_COORDINATE_RANGE, "vertex 2", "1e150");

    {
        double big[8];
        int k;
        for (k = 0; k < 8; k++) big[k] = SQ[k] * 1e150;
        ft_accepts("unit square scaled to 1e150 (the limit)", big, 4, SQ_TRI, 2, 0, 6, NULL);
        for (k = 0; k < 8; k++) big[k] = -SQ[k] * 1e150;
        ft_accepts("unit square scaled to -1e150 (clockwise)", big, 4, SQ_TRI, 2, 0, 2, NULL);
    }
    {
        double tiny[8];
        int k;
        /* Below a span of 1e-140 squared lengths underflow: refused. */
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 1e-300;
        ft_fails("unit square scaled to 1e-300", tiny, 4, SQ_TRI, 2, 0, LEPP_ERR_COORDINATE_RANGE, "span only 1e-300",
                 "scale the coordinates");
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 1e-150;
        ft_fails("unit square scaled to 1e-150", tiny, 4, SQ_TRI, 2, 0, LEPP_ERR_COORDINATE_RANGE, "span only 1e-150",
                 "below 1e-140");
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 1e-139;
        ft_accepts("unit square scaled to 1e-139 (just above the smallest span)", tiny, 4, SQ_TRI, 2, 0, 4, NULL);
    }
    {
        /* A triangle 1 by 1e-300: area 5e-301 (a normal double). */
        const double thin[6] = {0, 0, 1, 0, 0, 1e-300};
        const lepp_index_t t[3] = {0, 1, 2};
        ft_accepts("triangle (0,0) (1,0) (0,1e-300)", thin, 3, t, 1, 0, 8, NULL);
    }
    {
        /* Coordinates offset by 1e-300 from a unit square: harmless. */
        double off[8];
        int k;
        for (k = 0; k < 8; k++) off[k] = SQ[k] + 1e-300;
        ft_accepts("unit square, every coordinate + 1e-300", off, 4, SQ_TRI, 2, 0, 3, NULL);
    }
}

/* ---- lepp_mesh_from_triangles: duplicate and collinear points ---------- */

static void ft_duplicates_and_collinear(void) {
    {
        /* Vertex 4 = vertex 2; triangle (0, 1, 4) with vertex 4 = vertex 1. */
        const double xy[10] = {0, 0, 1, 0, 1, 1, 0, 1, 1, 0};
        const lepp_index_t t[6] = {0, 1, 2, 0, 2, 3}, z[6] = {0, 4, 2, 0, 2, 3}, zz[3] = {0, 1, 4};
        ft_accepts("vertex 4 duplicates vertex 1 and is unused", xy, 5, t, 2, 0, 2, NULL);
        ft_accepts("triangle 0 uses vertex 4, a duplicate of vertex 1 (unused)", xy, 5, z, 2, 0, 2, NULL);
        ft_fails("triangle (0, 1, 4) with vertex 4 at the position of vertex 1", xy, 5, zz, 1, 0,
                 LEPP_ERR_DEGENERATE_TRIANGLE, "triangle 0", "zero area");
    }
    {
        /* Vertex 4 = vertex 2 used by the second triangle: the diagonal is two
         * coincident boundary edges (a crack). */
        const double xy[10] = {0, 0, 1, 0, 1, 1, 0, 1, 1, 1};
        const lepp_index_t t[6] = {0, 1, 2, 0, 4, 3};
        ft_accepts("square whose diagonal is a crack: vertex 4 = vertex 2, triangles (0,1,2) (0,4,3)", xy, 5, t, 2, 0,
                   2, "coincident vertices are not detected (documented checks are per triangle and per shared edge)");
    }
    {
        /* Two corners one ulp apart. */
        const double xy[6] = {0, 0, 1, 1, 1 + DBL_EPSILON, 1};
        const lepp_index_t t[3] = {0, 1, 2};
        ft_accepts("triangle (0,0) (1,1) (1+2^-52,1): two corners 1 ulp apart", xy, 3, t, 1, 0, 6, NULL);
    }
    {
        /* Exactly collinear with a large offset; and the same, 1 ulp off. */
        double xy[8] = {1e10, 2e10, 1e10 + 0.25, 2e10 + 0.5, 1e10 + 0.5, 2e10 + 1.0, 1e10, 2e10 + 5};
        const lepp_index_t t[6] = {0, 1, 3, 0, 1, 2};
        const lepp_index_t t1[6] = {1, 2, 4, 1, 2, 3};
        ft_fails("triangle 1 = three exactly collinear points near (1e10, 2e10)", xy, 4, t, 2, 0,
                 LEPP_ERR_DEGENERATE_TRIANGLE, "triangle 1", "zero area");
        ft_fails("the same, base 1", xy, 4, t1, 2, 1, LEPP_ERR_DEGENERATE_TRIANGLE, "triangle 2", "zero area");
        xy[5] = nextafter(xy[5], -INFINITY);
        ft_accepts("the same with one y 1 ulp (4e-6) below the line (triangle 1 then clockwise)", xy, 4, t, 2, 0, 4, NULL);
    }
}

/* ---- lepp_mesh_from_triangles: inverted, overlapping, non-manifold --------- */

static void ft_topology(void) {
    {
        /* A 2x2 grid whose centre vertex 4 is dragged across the right side. */
        Arrays a = grid_arrays(2, 0, 0);
        a.xy[8] = 1.25;
        ft_fails("2x2 grid, centre vertex dragged to (1.25, 0.5): folded (inverted) triangles", a.xy, a.nv, a.tri, a.nt,
                 0, LEPP_ERR_OVERLAP, "overlap", NULL);
        arrays_free(&a);
    }
    {
        /* Orientation mixed triangle by triangle: fine. */
        const lepp_index_t t[6] = {0, 1, 2, 0, 3, 2};
        ft_accepts("square, triangle 1 given clockwise and triangle 0 counter-clockwise", SQ, 4, t, 2, 0, 2, NULL);
    }
    {
        /* Two triangles overlapping without a shared edge or vertex. */
        const double xy[12] = {0, 0, 1, 0, 0, 1, 0.25, 0.25, 1.25, 0.25, 0.25, 1.25};
        const lepp_index_t t[6] = {0, 1, 2, 3, 4, 5};
        ft_fails("two triangles overlapping, no shared vertex", xy, 6, t, 2, 0, LEPP_ERR_OVERLAP,
                 "triangles 0 and 1 overlap", "share no edge");
    }
    {
        /* A fan whose third triangle laps over the first (shares only vertex 0). */
        const double xy[10] = {0, 0, 1, 0, 1, 1, 0, 1, 0.9, 0.1};
        const lepp_index_t t[9] = {0, 1, 2, 0, 2, 3, 0, 4, 1};
        ft_fails("triangle (0,4,1) inside triangle (0,1,2), sharing edge (0,1) from the same side", xy, 5, t, 3, 0,
                 LEPP_ERR_OVERLAP, "triangles 0 and 2", "(0, 1)");
    }
    {
        /* One triangle inside another, sharing one vertex only. */
        const double xy[10] = {0, 0, 1, 0, 0, 1, 0.2, 0.1, 0.1, 0.2};
        const lepp_index_t t[6] = {0, 1, 2, 0, 3, 4};
        ft_fails("triangle (0,3,4) inside triangle (0,1,2), sharing vertex 0 only", xy, 5, t, 2, 0, LEPP_ERR_OVERLAP,
                 "triangles 0 and 1 overlap", "share no edge");
    }
    {
        /* A square inside a square, no vertex or edge shared (base 1). */
        const double xy[16] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 2, 1, 2, 2, 1, 2};
        const lepp_index_t t[12] = {1, 2, 3, 1, 3, 4, 5, 6, 7, 5, 7, 8};
        ft_fails("unit square lying inside a 4x4 square, sharing nothing, base 1", xy, 8, t, 4, 1, LEPP_ERR_OVERLAP,
                 "overlap", "share no edge");
    }
    {
        /* Two squares side by side, each with its own vertices, offset by half a side: they touch, no overlap. */
        const double xy[16] = {0, 0, 1, 0, 1, 1, 0, 1, 1, 0.5, 2, 0.5, 2, 1.5, 1, 1.5};
        const lepp_index_t t[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
        ft_accepts("two unit squares side by side, own vertices, offset by 0.5 (touching only)", xy, 8, t, 4, 0, 1, NULL);
    }
    {
        /* Edge (0, 1) in four triangles. */
        const double xy[12] = {0, 0, 1, 0, 0.5, 1, 0.5, -1, 0.5, 2, 0.5, -2};
        const lepp_index_t t[12] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 0, 5};
        const lepp_index_t t1[12] = {1, 2, 3, 2, 1, 4, 1, 2, 5, 2, 1, 6};
        ft_fails("edge (0, 1) shared by four triangles", xy, 6, t, 4, 0, LEPP_ERR_NON_MANIFOLD, "edge (0, 1)", NULL);
        ft_fails("the same, base 1", xy, 6, t1, 4, 1, LEPP_ERR_NON_MANIFOLD, "edge (1, 2)", NULL);
    }
    {
        /* A bow-tie: two triangles sharing only vertex 0 (a non-manifold vertex). */
        const double xy[10] = {0, 0, 1, 0, 1, 1, -1, 0, -1, -1};
        const lepp_index_t t[6] = {0, 1, 2, 0, 3, 4};
        ft_accepts("bow-tie: two triangles sharing only vertex 0", xy, 5, t, 2, 0, 4, NULL);
    }
}

/* ---- lepp_mesh_from_triangles: indices, base, counts, NULL ---------------- */

static void ft_indices_and_counts(void) {
    char *page = (char *)noaccess_page();
    const double *no_xy = (const double *)(void *)page;
    const lepp_index_t *no_tri = (const lepp_index_t *)(void *)page;
    {
        lepp_index_t t[6] = {0, 1, 2, 0, 2, 3};
        t[4] = INT32_MIN;
        ft_fails("vertex index INT32_MIN", SQ, 4, t, 2, 0, LEPP_ERR_INDEX_OUT_OF_RANGE, "-2147483648", NULL);
        t[4] = INT32_MAX;
        ft_fails("vertex index INT32_MAX", SQ, 4, t, 2, 0, LEPP_ERR_INDEX_OUT_OF_RANGE, "2147483647", NULL);
        t[4] = 4;
        ft_fails("vertex index 4 = num_vertices (off by one)", SQ, 4, t, 2, 0, LEPP_ERR_INDEX_OUT_OF_RANGE,
                 "triangle 1, corner 1: vertex index 4 out of range", "4 vertices");
    }
    {
        lepp_index_t t[6] = {1, 2, 3, 1, 3, 4};
        t[5] = INT32_MIN;
        ft_fails("vertex index INT32_MIN in base 1", SQ, 4, t, 2, 1, LEPP_ERR_INDEX_OUT_OF_RANGE, "-2147483648", NULL);
        t[5] = INT32_MAX;
        ft_fails("vertex index INT32_MAX in base 1", SQ, 4, t, 2, 1, LEPP_ERR_INDEX_OUT_OF_RANGE, "2147483647", NULL);
        t[5] = -1;
        ft_fails("vertex index -1 in base 1", SQ, 4, t, 2, 1, LEPP_ERR_INDEX_OUT_OF_RANGE,
                 "triangle 2, corner 3: vertex index -1", NULL);
    }
    {
        const lepp_index_t one_based[6] = {1, 2, 3, 1, 3, 4};
        ft_fails("1-based triangles passed with index_base 0", SQ, 4, one_based, 2, 0, LEPP_ERR_INDEX_OUT_OF_RANGE,
                 "vertex index 4 out of range", "4 vertices");
        ft_fails("index_base INT32_MIN", SQ, 4, SQ_TRI, 2, INT32_MIN, LEPP_ERR_BAD_INDEX_BASE, "-2147483648", NULL);
        ft_fails("index_base INT32_MAX", SQ, 4, SQ_TRI, 2, INT32_MAX, LEPP_ERR_BAD_INDEX_BASE, "2147483647", NULL);
    }
    {
        const lepp_index_t t[3] = {0, 1, 2};
        ft_fails("xy = NULL, num_vertices = 0, a triangle using vertex 0", NULL, 0, t, 1, 0,
                 LEPP_ERR_INDEX_OUT_OF_RANGE, "vertex index 0 out of range", "0 vertices");
    }
    /* Counts whose element counts overflow size_t, with unreadable pointers. */
    ft_fails("num_triangles = SIZE_MAX/3 + 1 (3*n wraps to 2), unreadable pointer", SQ, 4, no_tri, SIZE_MAX / 3 + 1, 0,
             LEPP_ERR_TOO_LARGE, "6148914691236517206 triangles", "2147483647");
    ft_fails("num_vertices = SIZE_MAX/2 + 1 (2*n wraps to 0), unreadable pointer", no_xy, SIZE_MAX / 2 + 1, SQ_TRI, 2,
             0, LEPP_ERR_TOO_LARGE, "9223372036854775808 vertices", NULL);
    ft_fails("num_vertices = SIZE_MAX, unreadable pointer", no_xy, SIZE_MAX, SQ_TRI, 2, 0, LEPP_ERR_TOO_LARGE,
             "18446744073709551615 vertices", NULL);
    ft_fails("num_triangles = SIZE_MAX, triangles = NULL", SQ, 4, NULL, SIZE_MAX, 0, LEPP_ERR_TOO_LARGE,
             "18446744073709551615 triangles", NULL);
    munmap(page, 4096);
}

/* ---- lepp_mesh_from_triangles: small angles --------------------------------- */

static void ft_small_angles(void) {
    const double deg[2] = {1.0, 0.01};
    int k;
    for (k = 0; k < 2; k++) {
        const double a = deg[k] * acos(-1.0) / 180.0;
        const double xy[6] = {0, 0, 1, 0, cos(a), sin(a)};
        const lepp_index_t t[3] = {0, 1, 2};
        char input[96];
        LeppMesh *m = NULL;
        LeppStatus s;
        snprintf(input, sizeof input, "one triangle with a %g degree corner, 10 rounds of uniform refinement",
                 deg[k]);
        s = lepp_mesh_from_triangles(xy, 3, t, 1, 0, &m);
        if (s == LEPP_OK) {
            char note[400];
            LeppQuality q;
            q.size = sizeof q;
            if (exercise(m, 10, "lepp_mesh_from_triangles", input, note, sizeof note)) {
                CHECK_OK(lepp_mesh_quality(m, &q));
                /* Lemma 3.1: never below half the input's smallest angle. */
                if (q.min_angle.min < 0.5 * deg[k] - 1e-9) bug("lepp_mesh_refine", input, "angle below half the input's");
                verdict("lepp_mesh_from_triangles", input, s, LEPP_OK, NULL, NULL, NULL, note);
            }
            lepp_mesh_free(m);
        } else {
            verdict("lepp_mesh_from_triangles", input, s, LEPP_OK, NULL, NULL, NULL, NULL);
        }
    }
}

/* ---- Marking and getters on an existing handle ----------------------------- */

static int mark_int_min(const double *xy, lepp_index_t t, void *user) {
    (void)xy;
    (void)user;
    return t == 5 ? INT_MIN : 1;
}

static void marking(void) {
    int base;
    char *page = (char *)noaccess_page();
    const lepp_index_t *no_idx = (const lepp_index_t *)(void *)page;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = busy_grid(base);
        size_t nt = lepp_mesh_num_triangles(m);
        lepp_index_t list[3];
        char input[128], part[96];
        list[0] = (lepp_index_t)base;
        list[1] = INT32_MIN;
        snprintf(input, sizeof input, "entry 1 = INT32_MIN (base %d)", base);
        snprintf(part, sizeof part, "entry %d: triangle index -2147483648 out of range", 1 + base);
        ON_HANDLE_FAILS("lepp_mesh_mark", input, m, lepp_mesh_mark(m, list, 2), LEPP_ERR_INDEX_OUT_OF_RANGE, part,
                        NULL);
        list[1] = INT32_MAX;
        snprintf(input, sizeof input, "entry 1 = INT32_MAX (base %d)", base);
        snprintf(part, sizeof part, "triangle index 2147483647 out of range (mesh has %zu triangles)", nt);
        ON_HANDLE_FAILS("lepp_mesh_mark", input, m, lepp_mesh_mark(m, list, 2), LEPP_ERR_INDEX_OUT_OF_RANGE, part,
                        NULL);
        list[1] = (lepp_index_t)nt + base;
        snprintf(input, sizeof input, "entry 1 = num_triangles + base (one past the end, base %d)", base);
        snprintf(part, sizeof part, "triangle index %d out of range", (int)nt + base);
        ON_HANDLE_FAILS("lepp_mesh_mark", input, m, lepp_mesh_mark(m, list, 2), LEPP_ERR_INDEX_OUT_OF_RANGE, part,
                        NULL);
        if (base == 1) {
            list[1] = 0;
            ON_HANDLE_FAILS("lepp_mesh_mark", "index 0 on a 1-based handle (wrong base)", m, lepp_mesh_mark(m, list, 2),
                            LEPP_ERR_INDEX_OUT_OF_RANGE, "entry 2: triangle index 0 out of range", NULL);
        }
        if (base == 0) {
            ON_HANDLE_FAILS("lepp_mesh_mark", "n = SIZE_MAX/4 + 1 (4*n wraps to 0), unreadable pointer", m,
                            lepp_mesh_mark(m, no_idx, SIZE_MAX / 4 + 1), LEPP_ERR_TOO_LARGE, "4611686018427387904",
                            NULL);
            ON_HANDLE_FAILS("lepp_mesh_mark", "n = SIZE_MAX, unreadable pointer", m,
                            lepp_mesh_mark(m, no_idx, SIZE_MAX), LEPP_ERR_TOO_LARGE, "18446744073709551615", NULL);
            ON_HANDLE_FAILS("lepp_mesh_set_edge_markers", "n = SIZE_MAX/3 + 1 (3*n wraps), unreadable pointer", m,
                            lepp_mesh_set_edge_markers(m, (const int32_t *)no_idx, SIZE_MAX / 3 + 1),
                            LEPP_ERR_TOO_LARGE, "6148914691236517206", NULL);
            ON_HANDLE_FAILS("lepp_mesh_set_triangle_markers", "n = SIZE_MAX, unreadable pointer", m,
                            lepp_mesh_set_triangle_markers(m, (const int32_t *)no_idx, SIZE_MAX), LEPP_ERR_TOO_LARGE,
                            "18446744073709551615", NULL);
            ON_HANDLE_FAILS("lepp_mesh_mark_by", "callback returns INT_MIN for triangle 5", m,
                            lepp_mesh_mark_by(m, mark_int_min, NULL), LEPP_ERR_CALLBACK,
                            "returned -2147483648 for triangle 5", NULL);
            ON_HANDLE_FAILS("lepp_mesh_mark_near", "x = -inf", m, lepp_mesh_mark_near(m, -INFINITY, 0, 1),
                            LEPP_ERR_INVALID_ARGUMENT, "x = -inf", NULL);
            ON_HANDLE_FAILS("lepp_mesh_mark_near", "radius = NaN", m, lepp_mesh_mark_near(m, 0, 0, NAN),
                            LEPP_ERR_INVALID_ARGUMENT, "radius = NaN", NULL);
            ON_HANDLE_FAILS("lepp_mesh_mark_near", "radius = -1e-300", m,
                            lepp_mesh_mark_near(m, 0, 0, -1e-300), LEPP_ERR_INVALID_ARGUMENT, "radius = -1e-300", NULL);
        }
        lepp_mesh_free(m);
    }
    munmap(page, 4096);

    /* Extreme but valid parameters: what they mark. */
    {
        LeppMesh *m = grid(3, 0, 1);
        size_t nt = lepp_mesh_num_triangles(m);
        char note[128];
        struct {
            const char *entry, *input;
            int which;
            double a, b, c;
            size_t want;
        } v[] = {
            {"lepp_mesh_mark_near", "x = 1e300 (far away), radius 1", 0, 1e300, 0, 1, 0},
            {"lepp_mesh_mark_near", "radius = +inf", 0, 0.5, 0.5, INFINITY, 18},
            {"lepp_mesh_mark_near", "radius = -0.0 at the corner (0, 0) of two triangles", 0, 0.0, 0.0, -0.0, 2},
            {"lepp_mesh_mark_area_above", "max_area = -inf", 1, -INFINITY, 0, 0, 18},
            {"lepp_mesh_mark_area_above", "max_area = +inf", 1, INFINITY, 0, 0, 0},
            {"lepp_mesh_mark_min_angle_below", "degrees = +inf", 2, INFINITY, 0, 0, 18},
            {"lepp_mesh_mark_min_angle_below", "degrees = -inf", 2, -INFINITY, 0, 0, 0},
        };
        size_t k;
        assert(nt == 18);
        for (k = 0; k < sizeof v / sizeof v[0]; k++) {
            LeppStatus s = v[k].which == 0   ? lepp_mesh_mark_near(m, v[k].a, v[k].b, v[k].c)
                           : v[k].which == 1 ? lepp_mesh_mark_area_above(m, v[k].a)
                                             : lepp_mesh_mark_min_angle_below(m, v[k].a);
            snprintf(note, sizeof note, "marks %zu of %zu triangles", lepp_mesh_num_marked(m), nt);
            verdict(v[k].entry, v[k].input, s, LEPP_OK, m, NULL, NULL, note);
            if (s == LEPP_OK && lepp_mesh_num_marked(m) != v[k].want) {
                char what[128];
                snprintf(what, sizeof what, "marked %zu triangles, expected %zu", lepp_mesh_num_marked(m), v[k].want);
                bug(v[k].entry, v[k].input, what);
            }
            CHECK_OK(lepp_mesh_clear_marks(m));
        }
        lepp_mesh_free(m);
    }
}

static void capacity_zero(void) {
    char *page = (char *)noaccess_page();
    LeppMesh *m = busy_grid(1), *empty = NULL;
    size_t nt = lepp_mesh_num_triangles(m), nv = lepp_mesh_num_vertices(m);
    char part[96];
    lepp_index_t *no_idx = (lepp_index_t *)(void *)page;
    int32_t *no_i32 = (int32_t *)(void *)page;
    snprintf(part, sizeof part, "capacity 0 is less than the %zu triangles", nt);
    ON_HANDLE_FAILS("lepp_mesh_get_triangles", "capacity 0, unwritable buffer", m,
                    lepp_mesh_get_triangles(m, no_idx, 0), LEPP_ERR_BUFFER_TOO_SMALL, part, NULL);
    ON_HANDLE_FAILS("lepp_mesh_get_neighbors", "capacity 0, unwritable buffer", m,
                    lepp_mesh_get_neighbors(m, no_idx, 0), LEPP_ERR_BUFFER_TOO_SMALL, part, NULL);
    ON_HANDLE_FAILS("lepp_mesh_get_edge_markers", "capacity 0, unwritable buffer", m,
                    lepp_mesh_get_edge_markers(m, no_i32, 0), LEPP_ERR_BUFFER_TOO_SMALL, part, NULL);
    ON_HANDLE_FAILS("lepp_mesh_get_triangle_markers", "capacity 0, unwritable buffer", m,
                    lepp_mesh_get_triangle_markers(m, no_i32, 0), LEPP_ERR_BUFFER_TOO_SMALL, part, NULL);
    ON_HANDLE_FAILS("lepp_mesh_get_triangle_parents", "capacity 0, unwritable buffer", m,
                    lepp_mesh_get_triangle_parents(m, no_idx, 0), LEPP_ERR_BUFFER_TOO_SMALL, part, NULL);
    snprintf(part, sizeof part, "capacity 0 is less than the %zu vertices", nv);
    ON_HANDLE_FAILS("lepp_mesh_get_vertex_parents", "capacity 0, unwritable buffer", m,
                    lepp_mesh_get_vertex_parents(m, no_idx, 0), LEPP_ERR_BUFFER_TOO_SMALL, part, NULL);
    ON_HANDLE_FAILS("lepp_mesh_get_vertices", "capacity 0, buffer NULL", m, lepp_mesh_get_vertices(m, NULL, 0),
                    LEPP_ERR_NULL_ARGUMENT, "xy is NULL", NULL);
    {
        /* Capacity SIZE_MAX with a real buffer: only the needed entries are written. */
        lepp_index_t *buf = (lepp_index_t *)xmalloc(3 * nt * sizeof(lepp_index_t));
        char note[96];
        LeppStatus s = lepp_mesh_get_triangles(m, buf, SIZE_MAX);
        snprintf(note, sizeof note, "writes the %zu triangles only", nt);
        verdict("lepp_mesh_get_triangles", "capacity SIZE_MAX, buffer of exactly num_triangles", s, LEPP_OK, m, NULL,
                NULL, note);
        free(buf);
    }
    {
        /* lepp_mesh_last_error with capacity 0 and an unwritable buffer. */
        size_t n = lepp_mesh_last_error(m, (char *)page, 0);
        char note[96];
        snprintf(note, sizeof note, "returns the length %zu, writes nothing", n);
        printf("CASE lepp_mesh_last_error | capacity 0, unwritable buffer | (length) | %s\n", note);
        if (n == 0) bug("lepp_mesh_last_error", "capacity 0, unwritable buffer", "length 0 after a failure");
    }
    CHECK_OK(lepp_mesh_from_triangles(NULL, 0, NULL, 0, 1, &empty));
    verdict("lepp_mesh_get_triangles", "empty mesh, capacity 0, unwritable buffer", lepp_mesh_get_triangles(empty, no_idx, 0),
            LEPP_OK, empty, NULL, NULL, "nothing to write");
    verdict("lepp_mesh_get_vertex_parents", "empty mesh, capacity 0, NULL", lepp_mesh_get_vertex_parents(empty, NULL, 0),
            LEPP_OK, empty, NULL, NULL, "nothing to write");
    lepp_mesh_free(empty);
    lepp_mesh_free(m);
    munmap(page, 4096);
}

/* ---- lepp_mesh_from_pslg ---------------------------------------------------- */

/* lepp_mesh_from_pslg expected to fail; `seg` is 0-based, shifted to `base`
 * here (when the count is small enough to be real). */
static void pslg_fails(const char *input, const double *xy, size_t np, const lepp_index_t *seg, size_t ns,
                       const double *holes, size_t nh, const double *regions, size_t nr, int base, LeppStatus want,
                       const char *part1, const char *part2) {
    LeppMesh *out = SENTINEL;
    lepp_index_t shifted[64];
    LeppStatus s;
    size_t k;
    if (base != 0 && ns <= 32) {
        for (k = 0; k < 2 * ns; k++) shifted[k] = seg[k] + base;
        seg = shifted;
    }
    s = lepp_mesh_from_pslg(xy, np, seg, ns, NULL, holes, nh, regions, nr, base, &out);
    verdict("lepp_mesh_from_pslg", input, s, want, NULL, part1, part2, NULL);
    if (s == LEPP_OK)
        lepp_mesh_free(out);
    else if (out != SENTINEL)
        bug("lepp_mesh_from_pslg", input, "*out was written by a failed call");
}

/*
 * lepp_mesh_from_pslg expected to succeed; then lepp_mesh_refine_quality at
 * `theta`, which must terminate with a valid mesh; the CASE line says how it
 * ended.
 */
static void pslg_accepts(const char *input, const double *xy, size_t np, const lepp_index_t *seg, size_t ns,
                         const double *holes, size_t nh, int base, double theta, const char *remark) {
    LeppMesh *m = NULL;
    LeppStatus s = lepp_mesh_from_pslg(xy, np, seg, ns, NULL, holes, nh, NULL, 0, base, &m);
    char note[512];
    LeppQualityParams p;
    LeppQualityStats st;
    LeppStatus q;
    size_t nt0;
    struct timespec t0, t1;
    if (s != LEPP_OK) {
        verdict("lepp_mesh_from_pslg", input, s, LEPP_OK, NULL, NULL, NULL, NULL);
        return;
    }
    nt0 = lepp_mesh_num_triangles(m);
    if (lepp_mesh_verify(m) != LEPP_OK) bug("lepp_mesh_from_pslg", input, "lepp_mesh_verify fails on the CDT");
    lepp_quality_params_default(&p);
    p.min_angle_deg = theta;
    memset(&st, 0, sizeof st);
    st.size = sizeof st;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    q = lepp_mesh_refine_quality(m, &p, &st);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (q != LEPP_OK) {
        char what[600];
        snprintf(what, sizeof what, "lepp_mesh_refine_quality returned %s: %s", status_name(q), last_error(m));
        bug("lepp_mesh_from_pslg", input, what);
    } else if (lepp_mesh_verify(m) != LEPP_OK) {
        bug("lepp_mesh_refine_quality", input, "lepp_mesh_verify fails after quality refinement");
    }
    snprintf(note, sizeof note,
             "CDT %zu triangles; refine_quality %g deg: %zu triangles, complete %d, min angle %.4g deg, input corners "
             "below the bound %zu (smallest %.3g deg), bad left %zu (at input corners %zu), set aside at the edge "
             "floor %zu, set aside otherwise %zu, budget exhausted %d, %.2f s%s%s",
             nt0, theta, lepp_mesh_num_triangles(m), st.complete, st.min_angle_deg, st.small_input_angles,
             st.min_input_angle_deg, st.bad_left, st.bad_at_input_corners, st.set_aside_at_floor, st.set_aside_other, st.budget_exhausted,
             (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec), remark ? "; " : "",
             remark ? remark : "");
    verdict("lepp_mesh_from_pslg", input, s, LEPP_OK, NULL, NULL, NULL, note);
    lepp_mesh_free(m);
}

static void pslg_segments_and_points(void) {
    /* The unit square (points 0..3, segments 0..3) plus extra points/segments. */
    double xy[2 * 12];
    lepp_index_t seg[2 * 12] = {0, 1, 1, 2, 2, 3, 3, 0};
    memcpy(xy, SQ, sizeof SQ);

    /* A T-junction: segment 4-5 ends inside segment 0-2 (the diagonal). */
    seg[8] = 0;
    seg[9] = 2;
    xy[8] = 0.5, xy[9] = 0.5; /* point 4, on the diagonal: segment 4 passes through it */
    pslg_fails("point 4 at (0.5, 0.5) on the interior segment 4 = (0, 2)", xy, 5, seg, 5, NULL, 0, NULL, 0, 0,
               LEPP_ERR_SEGMENT_THROUGH_POINT, "segment 4 passes through point 4", NULL);
    xy[8] = 0.5, xy[9] = nextafter(0.5, 1.0);
    pslg_accepts("point 4 one ulp off the interior segment (0, 2)", xy, 5, seg, 5, NULL, 0, 0, 20, NULL);
    /* T-junction: segment (4, 5) from (0.25, 0.75) to the diagonal's (0.5, 0.5), with the diagonal unsplit. */
    xy[8] = 0.25, xy[9] = 0.75, xy[10] = 0.5, xy[11] = 0.5;
    seg[10] = 4;
    seg[11] = 5;
    pslg_fails("T-junction: segment 5 ends at point 5 = (0.5, 0.5) inside segment 4 = (0, 2)", xy, 6, seg, 6, NULL, 0,
               NULL, 0, 0, LEPP_ERR_SEGMENT_THROUGH_POINT, "segment 4 passes through point 5", NULL);
    /* Crossing 1 ulp away from an endpoint. */
    xy[8] = 0.25, xy[9] = 0.75, xy[10] = 0.5, xy[11] = nextafter(0.5, 0.0);
    pslg_fails("segment 5 = (4, 5) crosses the diagonal 1 ulp from its end point 5", xy, 6, seg, 6, NULL, 0, NULL, 0,
               0, LEPP_ERR_SEGMENTS_CROSS, "segments 4 and 5 cross", NULL);
    xy[11] = nextafter(0.5, 1.0);
    pslg_accepts("segment 5 stops 1 ulp short of the diagonal", xy, 6, seg, 6, NULL, 0, 0, 20, NULL);
    /* Collinear partial overlap: (0,0)-(0.75,0.75) over the diagonal (0,0)-(1,1). */
    xy[8] = 0.75, xy[9] = 0.75;
    seg[10] = 0;
    seg[11] = 4;
    pslg_fails("segment 5 = (0, 4) lies along the diagonal segment 4 = (0, 2), base 1", xy, 5, seg, 6, NULL, 0, NULL,
               0, 1, LEPP_ERR_SEGMENTS_OVERLAP, "segments 5 and 6 overlap", NULL);
    /* Collinear partial overlap of two interior segments, neither end inside
     * the other's span except as overlap: (4,6) and (5,7) on y = 0.5. */
    xy[8] = 0.1, xy[9] = 0.5, xy[10] = 0.3, xy[11] = 0.5, xy[12] = 0.6, xy[13] = 0.5, xy[14] = 0.8, xy[15] = 0.5;
    seg[8] = 4, seg[9] = 6, seg[10] = 5, seg[11] = 7;
    pslg_fails("segments 4 = (4, 6) and 5 = (5, 7) overlap along y = 0.5", xy, 8, seg, 6, NULL, 0, NULL, 0, 0,
               LEPP_ERR_SEGMENTS_OVERLAP, "segments 4 and 5 overlap", NULL);
    /* The same segment twice, in the same direction. */
    seg[8] = 0, seg[9] = 2, seg[10] = 0, seg[11] = 2;
    pslg_fails("segment (0, 2) given twice", xy, 4, seg, 6, NULL, 0, NULL, 0, 0, LEPP_ERR_SEGMENTS_OVERLAP,
               "segments 4 and 5", NULL);
    /* Duplicate and nearly duplicate points. */
    xy[8] = 0.5, xy[9] = 0.5, xy[10] = 0.5, xy[11] = 0.5;
    pslg_fails("points 4 and 5 both at (0.5, 0.5), base 1", xy, 6, seg, 4, NULL, 0, NULL, 0, 1,
               LEPP_ERR_DUPLICATE_POINT, "points 5 and 6", NULL);
    xy[10] = nextafter(0.5, 1.0);
    pslg_accepts("points 4 and 5 one ulp apart at (0.5, 0.5)", xy, 6, seg, 4, NULL, 0, 0, 20, NULL);
    xy[8] = -0.0, xy[9] = 0.0;
    pslg_fails("point 4 at (-0.0, 0.0), point 0 at (0, 0)", xy, 5, seg, 4, NULL, 0, NULL, 0, 0,
               LEPP_ERR_DUPLICATE_POINT, "points 0 and 4", NULL);
}

static void pslg_coordinates_and_counts(void) {
    double xy[10];
    lepp_index_t seg[8] = {0, 1, 1, 2, 2, 3, 3, 0};
    char *page = (char *)noaccess_page();
    const double *no_d = (const double *)(void *)page;
    const lepp_index_t *no_idx = (const lepp_index_t *)(void *)page;
    memcpy(xy, SQ, sizeof SQ);
    xy[8] = 0.5, xy[9] = 0.5;
    xy[3] = -INFINITY;
    pslg_fails("y = -inf at point 1", xy, 4, seg, 4, NULL, 0, NULL, 0, 0, LEPP_ERR_NON_FINITE, "point 1", "-inf");
    xy[3] = 0;
    xy[9] = 1e300;
    pslg_fails("y = 1e300 at isolated point 4", xy, 5, seg, 4, NULL, 0, NULL, 0, 0, LEPP_ERR_COORDINATE_RANGE,
               "point 4", "1e300");
    xy[9] = 0.5;
    {
        double tiny[8];
        int k;
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 1e-300;
        pslg_fails("unit square scaled to 1e-300", tiny, 4, seg, 4, NULL, 0, NULL, 0, 0, LEPP_ERR_COORDINATE_RANGE,
                   "span only 1e-300", "scale the coordinates");
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 1e-139;
        pslg_accepts("unit square scaled to 1e-139", tiny, 4, seg, 4, NULL, 0, 0, 20, NULL);
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 1e150;
        pslg_accepts("unit square scaled to 1e150 (the documented limit)", tiny, 4, seg, 4, NULL, 0, 0, 20, NULL);
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 3e60;
        pslg_accepts("unit square scaled to 3e60", tiny, 4, seg, 4, NULL, 0, 0, 20, NULL);
        for (k = 0; k < 8; k++) tiny[k] = SQ[k] * 4e60;
        pslg_accepts("unit square scaled to 4e60", tiny, 4, seg, 4, NULL, 0, 0, 20, NULL);
        memcpy(tiny, SQ, sizeof SQ);
        {
            double five[10];
            memcpy(five, SQ, sizeof SQ);
            five[8] = 1e-50;
            five[9] = 0.5;
            pslg_accepts("unit square with an isolated point at (1e-50, 0.5)", five, 5, seg, 4, NULL, 0, 0, 20, NULL);
            five[8] = 1e-40;
            pslg_accepts("unit square with an isolated point at (1e-40, 0.5)", five, 5, seg, 4, NULL, 0, 0, 20, NULL);
        }
    }
    {
        const lepp_index_t one_based[8] = {1, 2, 2, 3, 3, 4, 4, 1};
        LeppMesh *out = SENTINEL;
        LeppStatus st = lepp_mesh_from_pslg(xy, 4, one_based, 4, NULL, NULL, 0, NULL, 0, 0, &out);
        verdict("lepp_mesh_from_pslg", "1-based segments passed with index_base 0", st, LEPP_ERR_INDEX_OUT_OF_RANGE,
                NULL, "point index 4 out of range", "4 points", NULL);
        if (st == LEPP_OK) lepp_mesh_free(out);
        out = SENTINEL;
        st = lepp_mesh_from_pslg(xy, 4, seg, 4, NULL, NULL, 0, NULL, 0, 1, &out);
        verdict("lepp_mesh_from_pslg", "0-based segments passed with index_base 1", st, LEPP_ERR_INDEX_OUT_OF_RANGE,
                NULL, "point index 0 out of range", NULL, NULL);
        if (st == LEPP_OK) lepp_mesh_free(out);
    }
    pslg_fails("num_points = SIZE_MAX/2 + 1 (2*n wraps to 0), unreadable pointer", no_d, SIZE_MAX / 2 + 1, seg, 4,
               NULL, 0, NULL, 0, 0, LEPP_ERR_TOO_LARGE, "9223372036854775808 points", NULL);
    pslg_fails("num_points = 2^31, unreadable pointer", no_d, (size_t)INT32_MAX + 1, seg, 4, NULL, 0, NULL, 0, 0,
               LEPP_ERR_TOO_LARGE, "2147483648 points", NULL);
    pslg_fails("num_segments = SIZE_MAX/2 + 1, unreadable pointer", xy, 4, no_idx, SIZE_MAX / 2 + 1, NULL, 0, NULL, 0,
               0, LEPP_ERR_TOO_LARGE, "9223372036854775808 segments", NULL);
    pslg_fails("num_holes = SIZE_MAX/2 + 1, unreadable pointer", xy, 4, seg, 4, no_d, SIZE_MAX / 2 + 1, NULL, 0, 0,
               LEPP_ERR_TOO_LARGE, "9223372036854775808 holes", NULL);
    pslg_fails("num_regions = SIZE_MAX/4 + 1 (4*n wraps to 0), unreadable pointer", xy, 4, seg, 4, NULL, 0, no_d,
               SIZE_MAX / 4 + 1, 0, LEPP_ERR_TOO_LARGE, "4611686018427387904 regions", NULL);
    munmap(page, 4096);
}

static void pslg_holes(void) {
    /* An L-shape: (0,0) (2,0) (2,1) (1,1) (1,2) (0,2); its notch is [1,2]^2. */
    const double L[12] = {0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2};
    const lepp_index_t seg[12] = {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0};
    const double notch[2] = {1.25, 1.5}, notch_hull[2] = {1.5, 1.5}, far_[2] = {-100, -100}, nan_h[2] = {0.5, NAN}, huge[2] = {1e300, 0.5};
    const double on_vertex[2] = {1, 1}, two[4] = {0.5, 0.5, 1.5, 0.5};
    const double region_in_hole[4] = {0.5, 0.5, 3, 0};
    pslg_fails("L-shape, hole point (1.25, 1.5) in the notch (inside the hull, outside the domain)", L, 6, seg, 6,
               notch, 1, NULL, 0, 0, LEPP_ERR_SEED_OUTSIDE_DOMAIN, "hole point 0", NULL);
    pslg_fails("L-shape, hole point (1.5, 1.5) in the notch, on its hull edge (2,1)-(1,2), which is no segment", L, 6,
               seg, 6, notch_hull, 1, NULL, 0, 0, LEPP_ERR_SEED_OUTSIDE_DOMAIN, "hole point 0", NULL);
    pslg_fails("L-shape, hole point (-100, -100) far outside, base 1", L, 6, seg, 6, far_, 1, NULL, 0, 1,
               LEPP_ERR_SEED_OUTSIDE_DOMAIN, "hole point 1", NULL);
    pslg_fails("L-shape, hole point (0.5, NaN)", L, 6, seg, 6, nan_h, 1, NULL, 0, 0, LEPP_ERR_NON_FINITE,
               "hole", "NaN");
    pslg_fails("L-shape, hole point (1e300, 0.5)", L, 6, seg, 6, huge, 1, NULL, 0, 0, LEPP_ERR_COORDINATE_RANGE,
               "hole", "1e300");
    pslg_fails("L-shape, hole point on the reflex vertex (1, 1)", L, 6, seg, 6, on_vertex, 1, NULL, 0, 0,
               LEPP_ERR_SEED_ON_BOUNDARY, "hole point 0", NULL);
    pslg_fails("L-shape, two hole points in the one (hole-free) domain: everything removed", L, 6, seg, 6, two, 2,
               NULL, 0, 0, LEPP_ERR_EMPTY_DOMAIN, "empty", NULL);
    {
        /* A square with a square hole, a region point inside the hole. */
        const double xy[16] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1, 3, 1, 3, 3, 1, 3};
        const lepp_index_t s2[16] = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4};
        const double hole[2] = {2, 2}, region[4] = {2.5, 2.5, 9, 0}, hole2[4] = {2, 2, 2.5, 2.5};
        pslg_fails("square with a hole; region point (2.5, 2.5) inside the hole", xy, 8, s2, 8, hole, 1, region, 1, 0,
                   LEPP_ERR_SEED_OUTSIDE_DOMAIN, "region point 0", NULL);
        pslg_accepts("square with a hole; two hole points in the same hole", xy, 8, s2, 8, hole2, 2, 0, 20, NULL);
        (void)region_in_hole;
    }
}

static void pslg_small_angles(void) {
    const double deg[2] = {1.0, 0.01};
    int k;
    for (k = 0; k < 2; k++) {
        const double a = deg[k] * acos(-1.0) / 180.0;
        char input[160];
        {
            /* A wedge: the triangle with a corner of deg[k] at the origin. */
            const double xy[6] = {0, 0, 1, 0, cos(a), sin(a)};
            const lepp_index_t seg[6] = {0, 1, 1, 2, 2, 0};
            snprintf(input, sizeof input, "triangle with a %g degree input corner", deg[k]);
            pslg_accepts(input, xy, 3, seg, 3, NULL, 0, 0, 20, NULL);
            snprintf(input, sizeof input, "triangle with a %g degree input corner, theta 30", deg[k]);
            pslg_accepts(input, xy, 3, seg, 3, NULL, 0, 0, 30, NULL);
        }
        {
            /* The unit square with an interior segment from corner 0 at deg[k]
             * above the bottom side, ending on the right side at point 2. */
            const double xy[10] = {0, 0, 1, 0, 1, tan(a), 1, 1, 0, 1};
            const lepp_index_t seg[12] = {0, 1, 1, 2, 2, 3, 3, 4, 4, 0, 0, 2};
            snprintf(input, sizeof input, "unit square cut by a segment at %g degrees to its bottom side", deg[k]);
            pslg_accepts(input, xy, 5, seg, 6, NULL, 0, 0, 25, NULL);
        }
    }
}

/* ---- Running the groups in child processes ----------------------------- */

typedef struct {
    const char *name;
    void (*fn)(void);
} Group;

/* ---- lepp_mesh_write and PSLG flags -------------------------------------- */

static void files_and_flags(void) {
    LeppMesh *m = busy_grid(0), *out = SENTINEL;
    const lepp_index_t seg[2] = {0, 1};
    ON_HANDLE_FAILS("lepp_mesh_write", "path \"/tmp/lepp-hostile.stl\" (a format lepp does not write)", m,
                    lepp_mesh_write(m, "/tmp/lepp-hostile.stl"), LEPP_ERR_INVALID_ARGUMENT, "unknown output format",
                    ".vtk, .vtu");
    ON_HANDLE_FAILS("lepp_mesh_write", "path \"\" (empty)", m, lepp_mesh_write(m, ""), LEPP_ERR_INVALID_ARGUMENT,
                    "the path is empty", NULL);
    ON_HANDLE_FAILS("lepp_mesh_write", "path \"/tmp\" (a directory, no extension)", m, lepp_mesh_write(m, "/tmp"),
                    LEPP_ERR_INVALID_ARGUMENT, "/tmp: unknown output format", NULL);
    ON_HANDLE_FAILS("lepp_mesh_write", "path in a directory that does not exist", m,
                    lepp_mesh_write(m, "/nonexistent-lepp-dir/m.vtk"), LEPP_ERR_IO, "/nonexistent-lepp-dir/m.vtk",
                    NULL);
    ON_HANDLE_FAILS("lepp_mesh_write", "path \"/proc/lepp.vtu\" (not creatable)", m,
                    lepp_mesh_write(m, "/proc/lepp.vtu"), LEPP_ERR_IO, "/proc/lepp.vtu", NULL);
    ON_HANDLE_FAILS("lepp_mesh_write", "path with bytes that are not UTF-8", m, lepp_mesh_write(m, "/tmp/\xc3\x28.vtk"),
                    LEPP_ERR_INVALID_ARGUMENT, "UTF-8", NULL);
    ON_HANDLE_FAILS("lepp_mesh_write", "path NULL", m, lepp_mesh_write(m, NULL), LEPP_ERR_NULL_ARGUMENT, "path",
                    NULL);
    verdict("lepp_mesh_from_pslg_with_flags", "flags = 0x80000000 (a bit of a newer library)",
            lepp_mesh_from_pslg_with_flags(SQ, 4, seg, 1, NULL, NULL, 0, NULL, 0, 0, 0x80000000u, &out),
            LEPP_ERR_INVALID_ARGUMENT, NULL, "unknown bits 0x80000000", NULL, NULL);
    if (out != SENTINEL) bug("lepp_mesh_from_pslg_with_flags", "flags = 0x80000000", "*out was written");
    lepp_mesh_free(m);
}

/* ---- Tetrahedral meshes ------------------------------------------------ */

/* verdict() for a tetrahedral handle (its message is kept there). */
static int tet_verdict(const char *entry, const char *input, LeppStatus got, LeppStatus want, const LeppTetMesh *mesh,
                       const char *part, const char *note) {
    char msg[512] = "";
    char what[768];
    if (got != LEPP_OK) lepp_tetmesh_last_error(mesh, msg, sizeof msg);
    printf("CASE %s | %s | %s | %s\n", entry, input, status_name(got), got != LEPP_OK ? msg : (note ? note : "-"));
    fflush(stdout);
    if (got != want) {
        snprintf(what, sizeof what, "status %s, expected %s", status_name(got), status_name(want));
        bug(entry, input, what);
        return 0;
    }
    if (got != LEPP_OK && (strstr(msg, entry) != msg || (part && !strstr(msg, part)))) {
        snprintf(what, sizeof what, "message \"%s\" does not start with the name or lacks \"%s\"", msg, part ? part : "");
        bug(entry, input, what);
        return 0;
    }
    return 1;
}

/* The corner tetrahedron, a second one on its face (1, 2, 3), a third on
 * its face (0, 2, 3): 7 points for the cases below to spoil. */
static const double TXYZ[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1, -1, 0, 0, 0.2, 0.2, 0.2};

static void tet_fails(const char *input, const double *xyz, size_t nv, const lepp_index_t *tet, size_t nt, int base,
                      LeppStatus want, const char *part) {
    LeppTetMesh *out = (LeppTetMesh *)SENTINEL;
    tet_verdict("lepp_tetmesh_from_tetrahedra", input, lepp_tetmesh_from_tetrahedra(xyz, nv, tet, nt, base, &out), want,
                NULL, part, NULL);
    if (out != (LeppTetMesh *)SENTINEL) bug("lepp_tetmesh_from_tetrahedra", input, "*out was written on failure");
}

/* Accepted input: three rounds of refine-all must end, verify, and keep
 * the tetrahedra positive. */
static void tet_accepts(const char *input, const double *xyz, size_t nv, const lepp_index_t *tet, size_t nt) {
    LeppTetMesh *m = NULL;
    char note[128];
    int r;
    if (!tet_verdict("lepp_tetmesh_from_tetrahedra", input, lepp_tetmesh_from_tetrahedra(xyz, nv, tet, nt, 0, &m),
                     LEPP_OK, NULL, NULL, "accepted"))
        return;
    for (r = 0; r < 3; r++) {
        lepp_tetmesh_mark_all(m);
        if (lepp_tetmesh_refine(m, NULL) != LEPP_OK) bug("lepp_tetmesh_refine", input, "refine failed");
    }
    snprintf(note, sizeof note, "3 rounds: %zu tetrahedra, verify %s", lepp_tetmesh_num_tetrahedra(m),
             lepp_tetmesh_verify(m) == LEPP_OK ? "ok" : "FAILED");
    tet_verdict("lepp_tetmesh_verify", input, lepp_tetmesh_verify(m), LEPP_OK, m, NULL, note);
    lepp_tetmesh_free(m);
}

static void tetrahedra(void) {
    double p[21];
    lepp_index_t one[] = {0, 1, 2, 3}, two[] = {0, 1, 2, 3, 1, 2, 3, 4};
    lepp_index_t bad[] = {0, 1, 2, 7}, neg[] = {0, 1, -1, 3}, rep[] = {0, 1, 3, 3}, flat[] = {0, 1, 2, 6};
    lepp_index_t dup[] = {0, 1, 2, 3, 1, 0, 3, 2}, three[] = {1, 2, 3, 0, 1, 2, 3, 4, 1, 3, 2, 6};
    lepp_index_t folded[] = {0, 1, 2, 3, 6, 1, 3, 2}, inv[] = {0, 1, 3, 2, 1, 2, 3, 4, 0, 5, 3, 2};
    LeppTetMesh *m = NULL;
    lepp_index_t marks[] = {0, 9}, got[8];
    double out[16];
    size_t k;
    flat[3] = 5; /* (-1, 0, 0): on the plane z = 0 of corners 0, 1, 2 */
    memcpy(p, TXYZ, sizeof p);
    p[4] = NAN;
    tet_fails("y of vertex 1 NaN", p, 7, one, 1, 0, LEPP_ERR_NON_FINITE, "vertex 1: coordinate y");
    p[4] = INFINITY;
    tet_fails("y of vertex 1 +inf", p, 7, one, 1, 0, LEPP_ERR_NON_FINITE, "vertex 1");
    memcpy(p, TXYZ, sizeof p);
    p[11] = 1e200;
    tet_fails("z of vertex 3 = 1e200", p, 7, one, 1, 0, LEPP_ERR_COORDINATE_RANGE, "vertex 3: coordinate z");
    for (k = 0; k < 21; k++) p[k] = TXYZ[k] * 1e-150;
    tet_fails("points spanning 1e-150", p, 7, one, 1, 0, LEPP_ERR_COORDINATE_RANGE, "span only");
    tet_fails("index 7 of 7 vertices", TXYZ, 7, bad, 1, 0, LEPP_ERR_INDEX_OUT_OF_RANGE, "corner 3: vertex index 7");
    tet_fails("index -1", TXYZ, 7, neg, 1, 0, LEPP_ERR_INDEX_OUT_OF_RANGE, "vertex index -1");
    tet_fails("index 0 in base 1", TXYZ, 7, one, 1, 1, LEPP_ERR_INDEX_OUT_OF_RANGE, "tetrahedron 1, corner 1: vertex index 0");
    tet_fails("vertex used twice", TXYZ, 7, rep, 1, 0, LEPP_ERR_REPEATED_VERTEX, "uses vertex 3 twice");
    tet_fails("coplanar corners", TXYZ, 7, flat, 1, 0, LEPP_ERR_DEGENERATE_TRIANGLE, "tetrahedron 0 has zero volume");
    tet_fails("the same tetrahedron twice", TXYZ, 7, dup, 2, 0, LEPP_ERR_DUPLICATE, "tetrahedra 0 and 1");
    tet_fails("a face of three tetrahedra", TXYZ, 7, three, 3, 0, LEPP_ERR_NON_MANIFOLD, "face (1, 2, 3)");
    tet_fails("two on one side of a face", TXYZ, 7, folded, 2, 0, LEPP_ERR_OVERLAP, "same side of their shared face");
    tet_fails("xyz NULL, 7 vertices", NULL, 7, one, 1, 0, LEPP_ERR_NULL_ARGUMENT, "xyz is NULL");
    tet_fails("tetrahedra NULL, 1", TXYZ, 7, NULL, 1, 0, LEPP_ERR_NULL_ARGUMENT, "tetrahedra is NULL");
    tet_fails("index base 2", TXYZ, 7, one, 1, 2, LEPP_ERR_BAD_INDEX_BASE, "index base 2");
    tet_fails("2^31 tetrahedra", TXYZ, 7, one, (size_t)1 << 31, 0, LEPP_ERR_TOO_LARGE, "2147483648 tetrahedra");
    tet_verdict("lepp_tetmesh_from_tetrahedra", "out NULL", lepp_tetmesh_from_tetrahedra(TXYZ, 7, one, 1, 0, NULL),
                LEPP_ERR_NULL_ARGUMENT, NULL, "out is NULL", NULL);
    tet_accepts("three, two of them inverted", TXYZ, 7, inv, 3);
    tet_accepts("no tetrahedra", TXYZ, 7, NULL, 0);
    for (k = 0; k < 21; k++) p[k] = TXYZ[k] * 1e150;
    tet_accepts("coordinates 1e150", p, 7, two, 2);
    for (k = 0; k < 21; k++) p[k] = TXYZ[k] * 1e-130;
    tet_accepts("coordinates 1e-130", p, 7, two, 2);
    memcpy(p, TXYZ, sizeof p);
    p[12] = p[13] = p[14] = 1.0 / 3 + 1e-16; /* vertex 4 a hair beyond face (1, 2, 3): a sliver */
    tet_accepts("a sliver, 1e-16 off the plane (exact orient3d)", p, 7, two, 2);
    /* Calls on a valid handle: every bad argument refused, nothing changed. */
    lepp_tetmesh_from_tetrahedra(TXYZ, 7, two, 2, 0, &m);
    tet_verdict("lepp_tetmesh_mark", "index 9 of 2", lepp_tetmesh_mark(m, marks, 2), LEPP_ERR_INDEX_OUT_OF_RANGE, m,
                "entry 1: tetrahedron index 9", NULL);
    tet_verdict("lepp_tetmesh_mark", "NULL, 2", lepp_tetmesh_mark(m, NULL, 2), LEPP_ERR_NULL_ARGUMENT, m, "NULL", NULL);
    tet_verdict("lepp_tetmesh_mark_near", "radius -1", lepp_tetmesh_mark_near(m, 0, 0, 0, -1), LEPP_ERR_INVALID_ARGUMENT,
                m, "radius", NULL);
    tet_verdict("lepp_tetmesh_mark_volume_above", "NaN", lepp_tetmesh_mark_volume_above(m, NAN),
                LEPP_ERR_INVALID_ARGUMENT, m, "max_volume", NULL);
    tet_verdict("lepp_tetmesh_get_tetrahedra", "capacity 1 of 2", lepp_tetmesh_get_tetrahedra(m, got, 1),
                LEPP_ERR_BUFFER_TOO_SMALL, m, "capacity 1", NULL);
    tet_verdict("lepp_tetmesh_get_vertices", "NULL", lepp_tetmesh_get_vertices(m, NULL, 7), LEPP_ERR_NULL_ARGUMENT, m,
                "xyz is NULL", NULL);
    tet_verdict("lepp_tetmesh_interpolate", "num_previous 3 of 7", lepp_tetmesh_interpolate(m, out, 3, 1, out, 16),
                LEPP_ERR_INVALID_ARGUMENT, m, "num_previous = 3", NULL);
    tet_verdict("lepp_tetmesh_set_regions", "1 of 2", lepp_tetmesh_set_regions(m, (const int32_t *)got, 1),
                LEPP_ERR_INVALID_ARGUMENT, m, "expected 2", NULL);
    tet_verdict("lepp_tetmesh_write", "x.stl", lepp_tetmesh_write(m, "x.stl"), LEPP_ERR_INVALID_ARGUMENT, m, "written as .vtu",
                NULL);
    tet_verdict("lepp_tetmesh_write", "a missing directory", lepp_tetmesh_write(m, "no/such/dir/x.vtu"), LEPP_ERR_IO,
                m, "no/such/dir", NULL);
    if (lepp_tetmesh_num_marked(m) != 0 || lepp_tetmesh_num_tetrahedra(m) != 2 || lepp_tetmesh_verify(m) != LEPP_OK)
        bug("lepp_tetmesh_*", "after refused calls", "the mesh changed");
    lepp_tetmesh_free(m);
    {
        LeppTetMesh *r = (LeppTetMesh *)SENTINEL;
        FILE *f = fopen("hostile_garbage.vtu", "w");
        fputs("<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">", f);
        fclose(f);
        tet_verdict("lepp_tetmesh_read", "a cut .vtu", lepp_tetmesh_read("hostile_garbage.vtu", 0, &r),
                    LEPP_ERR_INVALID_ARGUMENT, NULL, "hostile_garbage.vtu", NULL);
        tet_verdict("lepp_tetmesh_read", "a missing file", lepp_tetmesh_read("no_such_file.msh", 0, &r), LEPP_ERR_IO, NULL,
                    "no_such_file.msh", NULL);
        if (r != (LeppTetMesh *)SENTINEL) bug("lepp_tetmesh_read", "bad files", "*out was written on failure");
        remove("hostile_garbage.vtu");
    }
}

static const Group GROUPS[] = {
    {"ft_coordinates", ft_coordinates},
    {"ft_duplicates_and_collinear", ft_duplicates_and_collinear},
    {"ft_topology", ft_topology},
    {"ft_indices_and_counts", ft_indices_and_counts},
    {"ft_small_angles", ft_small_angles},
    {"marking", marking},
    {"capacity_zero", capacity_zero},
    {"pslg_segments_and_points", pslg_segments_and_points},
    {"pslg_coordinates_and_counts", pslg_coordinates_and_counts},
    {"pslg_holes", pslg_holes},
    {"pslg_small_angles", pslg_small_angles},
    {"files_and_flags", files_and_flags},
    {"tetrahedra", tetrahedra},
};

/* Child exit codes: 0 all well, 10 + n for n BUG lines (capped), anything
 * else (Valgrind 1, ASan 86, UBSan 87) a report of a sanitizer: a failure. */
#define BUG_EXIT_BASE 10

int main(void) {
    size_t g;
    int bugs = 0, failures = 0;
    unsigned timeout = 600;
    const char *env = getenv("LEPP_HOSTILE_TIMEOUT");
    if (env && atoi(env) > 0) timeout = (unsigned)atoi(env);
    setvbuf(stdout, NULL, _IOLBF, 0);
    for (g = 0; g < sizeof GROUPS / sizeof GROUPS[0]; g++) {
        pid_t pid;
        int status = 0;
        fflush(stdout);
        fflush(stderr);
        pid = fork();
        assert(pid >= 0);
        if (pid == 0) {
            alarm(timeout);
            GROUPS[g].fn();
            fflush(stdout);
            exit(bugs_here ? BUG_EXIT_BASE + (bugs_here < 100 ? bugs_here : 100) : 0);
        }
        assert(waitpid(pid, &status, 0) == pid);
        if (WIFSIGNALED(status)) {
            int sig = WTERMSIG(status);
            if (sig == SIGALRM)
                printf("BUG %s | (the group) | no answer within %u s: a hang\n", GROUPS[g].name, timeout);
            else
                printf("BUG %s | (the group) | crashed with signal %d (%s)\n", GROUPS[g].name, sig,
                       sig == SIGSEGV ? "SIGSEGV" : sig == SIGABRT ? "SIGABRT" : "see above");
            bugs++;
        } else if (WEXITSTATUS(status) >= BUG_EXIT_BASE && WEXITSTATUS(status) <= BUG_EXIT_BASE + 100) {
            bugs += WEXITSTATUS(status) - BUG_EXIT_BASE;
            tests_passed++;
        } else if (WEXITSTATUS(status) != 0) {
            printf("FAILED %s: exit code %d (a sanitizer or Valgrind report, see stderr)\n", GROUPS[g].name,
                   WEXITSTATUS(status));
            failures++;
        } else {
            tests_passed++;
        }
        if (!WIFSIGNALED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) >= BUG_EXIT_BASE))
            printf("ok %s\n", GROUPS[g].name);
    }
    printf("c hostile: %d passed, %d failed, %d BUG lines\n", tests_passed, failures, bugs);
    return failures ? 1 : 0;
}
