/*
 * The C API of lepp, exercised from C: creation in both index bases, every
 * kind of bad input with its status and message, failed calls that change
 * nothing, buffer sizes, NULL arguments, marking, refinement with a
 * conformity check written in C, parents, markers, quality, the callback, the
 * panic boundary, writing files, and the thread count. Built with -std=c11
 * -Wall -Wextra -Wpedantic -Werror; asserts always fire (NDEBUG is undefined
 * in common.h).
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp, rmdir */
#include <unistd.h>

#include "common.h"

static const double SQUARE_XY[8] = {0, 0, 1, 0, 1, 1, 0, 1};
static const lepp_index_t SQUARE_TRI[6] = {0, 1, 2, 0, 2, 3};

static LeppMesh *square(int base) {
    lepp_index_t tri[6];
    LeppMesh *m = NULL;
    int k;
    for (k = 0; k < 6; k++) tri[k] = SQUARE_TRI[k] + base;
    CHECK_OK(lepp_mesh_from_triangles(SQUARE_XY, 4, tri, 2, base, &m));
    return m;
}

/* ------------------------------------------------------------------------ */

static void version_and_status_strings(void) {
    int s, t;
    assert(lepp_version() == LEPP_VERSION);
    assert(LEPP_VERSION == LEPP_VERSION_MAJOR * 10000 + LEPP_VERSION_MINOR * 100 + LEPP_VERSION_PATCH);
    for (s = LEPP_OK; s <= LEPP_ERR_PARTITION; s++) {
        const char *a = lepp_status_str(s);
        assert(a != NULL && strlen(a) > 0 && strcmp(a, "unknown status") != 0);
        for (t = 0; t < s; t++) assert(strcmp(a, lepp_status_str(t)) != 0);
    }
    assert(strcmp(lepp_status_str(LEPP_ERR_PARTITION + 1), "unknown status") == 0);
    assert(strcmp(lepp_status_str(-1), "unknown status") == 0);
    assert(strcmp(lepp_status_str(LEPP_OK), "success") == 0);
}

static void create_zero_based(void) {
    LeppMesh *m = square(0);
    double xy[8];
    lepp_index_t tri[6], nbr[6], tp[2], vp[8];
    size_t k;
    assert(lepp_mesh_num_vertices(m) == 4 && lepp_mesh_num_triangles(m) == 2);
    assert(lepp_mesh_index_base(m) == 0 && lepp_mesh_num_marked(m) == 0);
    CHECK_OK(lepp_mesh_get_vertices(m, xy, 4));
    assert(memcmp(xy, SQUARE_XY, sizeof xy) == 0);
    CHECK_OK(lepp_mesh_get_triangles(m, tri, 2));
    assert(memcmp(tri, SQUARE_TRI, sizeof tri) == 0);
    CHECK_OK(lepp_mesh_get_neighbors(m, nbr, 2));
    /* Triangle 0 = (0,1,2): edge 1 (2,0) is shared with triangle 1; triangle 1
     * = (0,2,3): edge 2 (0,2) is shared with triangle 0. */
    assert(nbr[0] == -1 && nbr[1] == 1 && nbr[2] == -1);
    assert(nbr[3] == -1 && nbr[4] == -1 && nbr[5] == 0);
    CHECK_OK(lepp_mesh_get_triangle_parents(m, tp, 2));
    assert(tp[0] == 0 && tp[1] == 1);
    CHECK_OK(lepp_mesh_get_vertex_parents(m, vp, 4));
    for (k = 0; k < 4; k++) assert(vp[2 * k] == (lepp_index_t)k && vp[2 * k + 1] == (lepp_index_t)k);
    assert(lepp_mesh_last_error(m, NULL, 0) == 0);
    CHECK_OK(lepp_mesh_verify(m));
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

static void create_one_based(void) {
    LeppMesh *m = square(1);
    lepp_index_t tri[6], nbr[6], tp[2], vp[8];
    size_t k;
    assert(lepp_mesh_index_base(m) == 1);
    CHECK_OK(lepp_mesh_get_triangles(m, tri, 2));
    for (k = 0; k < 6; k++) assert(tri[k] == SQUARE_TRI[k] + 1);
    CHECK_OK(lepp_mesh_get_neighbors(m, nbr, 2));
    assert(nbr[0] == -1 && nbr[1] == 2 && nbr[2] == -1);
    assert(nbr[3] == -1 && nbr[4] == -1 && nbr[5] == 1);
    CHECK_OK(lepp_mesh_get_triangle_parents(m, tp, 2));
    assert(tp[0] == 1 && tp[1] == 2);
    CHECK_OK(lepp_mesh_get_vertex_parents(m, vp, 4));
    for (k = 0; k < 4; k++) assert(vp[2 * k] == (lepp_index_t)k + 1 && vp[2 * k + 1] == (lepp_index_t)k + 1);
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

static void clockwise_input_is_stored_counter_clockwise(void) {
    const lepp_index_t cw[6] = {0, 2, 1, 0, 3, 2};
    lepp_index_t tri[6];
    LeppMesh *m = NULL;
    CHECK_OK(lepp_mesh_from_triangles(SQUARE_XY, 4, cw, 2, 0, &m));
    CHECK_OK(lepp_mesh_get_triangles(m, tri, 2));
    assert(memcmp(tri, SQUARE_TRI, sizeof tri) == 0);
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

static void empty_mesh(void) {
    LeppMesh *m = NULL;
    LeppQuality q;
    LeppRefineStats st;
    CHECK_OK(lepp_mesh_from_triangles(NULL, 0, NULL, 0, 0, &m));
    assert(lepp_mesh_num_vertices(m) == 0 && lepp_mesh_num_triangles(m) == 0);
    CHECK_OK(lepp_mesh_get_vertices(m, NULL, 0));
    CHECK_OK(lepp_mesh_get_triangles(m, NULL, 0));
    CHECK_OK(lepp_mesh_mark(m, NULL, 0));
    CHECK_OK(lepp_mesh_mark_all(m));
    memset(&st, 0, sizeof st);
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine(m, &st));
    assert(st.targets == 0 && st.bisections == 0 && st.complete == 1);
    memset(&q, 0, sizeof q);
    q.size = sizeof q;
    CHECK_OK(lepp_mesh_quality(m, &q));
    assert(q.num_triangles == 0 && q.total_area == 0.0 && isnan(q.min_angle.min) && isnan(q.area.mean));
    CHECK_OK(lepp_mesh_verify(m));
    lepp_mesh_free(m);
}

/* An address that is not a handle: `*out` must still hold it after a failure. */
static int not_a_handle;
#define SENTINEL ((LeppMesh *)(void *)&not_a_handle)

/* One bad input: the status, text the message must contain, and that `*out`
 * was not written. */
static void expect_create_error(const double *xy, size_t nv, const lepp_index_t *tri, size_t nt, int base,
                                LeppStatus want, const char *part1, const char *part2) {
    LeppMesh *out = SENTINEL;
    assert(lepp_mesh_from_triangles(xy, nv, tri, nt, base, &out) == want);
    assert(out == SENTINEL);
    assert_message_has(NULL, "lepp_mesh_from_triangles: ");
    assert_message_has(NULL, part1);
    if (part2) assert_message_has(NULL, part2);
}

static void each_bad_input_has_its_status_and_message(void) {
    /* Square plus (2,0), collinear with vertices 0 and 1. */
    double xy[10] = {0, 0, 1, 0, 1, 1, 0, 1, 2, 0};
    const lepp_index_t out_of_range[6] = {0, 1, 2, 0, 2, 7};
    const lepp_index_t negative[6] = {0, 1, 2, 0, -1, 3};
    const lepp_index_t repeated[6] = {0, 1, 2, 0, 3, 3};
    const lepp_index_t zero_area[6] = {0, 1, 2, 0, 1, 4};
    const lepp_index_t overlap[6] = {0, 1, 2, 0, 1, 3};
    const lepp_index_t duplicate[6] = {0, 1, 2, 0, 2, 1};
    /* (0,1) shared by triangles below, above and above again. */
    double nm_xy[10] = {0, 0, 1, 0, 0.5, 1, 0.5, -1, 0.5, 2};
    const lepp_index_t non_manifold[9] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    lepp_index_t one_based[6] = {1, 2, 3, 1, 3, 5};
    lepp_index_t zero_in_one_based[6] = {1, 2, 3, 0, 3, 4};

    expect_create_error(xy, 5, out_of_range, 2, 0, LEPP_ERR_INDEX_OUT_OF_RANGE,
                        "triangle 1, corner 2: vertex index 7 out of range", "5 vertices");
    expect_create_error(xy, 5, negative, 2, 0, LEPP_ERR_INDEX_OUT_OF_RANGE, "triangle 1, corner 1: vertex index -1",
                        NULL);
    expect_create_error(xy, 5, repeated, 2, 0, LEPP_ERR_REPEATED_VERTEX, "triangle 1 uses vertex 3 twice", NULL);
    expect_create_error(xy, 5, zero_area, 2, 0, LEPP_ERR_DEGENERATE_TRIANGLE, "triangle 1 has zero area", NULL);
    expect_create_error(xy, 5, overlap, 2, 0, LEPP_ERR_OVERLAP, "triangles 0 and 1 overlap", "(0, 1)");
    expect_create_error(xy, 5, duplicate, 2, 0, LEPP_ERR_DUPLICATE, "triangles 0 and 1 have the same three vertices",
                        NULL);
    expect_create_error(nm_xy, 5, non_manifold, 3, 0, LEPP_ERR_NON_MANIFOLD, "edge (0, 1)", "(0, 1, 2)");

    xy[5] = NAN;
    expect_create_error(xy, 5, SQUARE_TRI, 2, 0, LEPP_ERR_NON_FINITE, "vertex 2: coordinate y is NaN", NULL);
    xy[5] = INFINITY;
    expect_create_error(xy, 5, SQUARE_TRI, 2, 0, LEPP_ERR_NON_FINITE, "vertex 2: coordinate y is inf", NULL);
    xy[5] = 1;
    xy[6] = 1e300;
    expect_create_error(xy, 5, SQUARE_TRI, 2, 0, LEPP_ERR_COORDINATE_RANGE, "vertex 3: coordinate x = 1e300", NULL);
    xy[6] = 0;

    expect_create_error(xy, 5, SQUARE_TRI, 2, 2, LEPP_ERR_BAD_INDEX_BASE, "index base 2", NULL);
    expect_create_error(xy, 5, SQUARE_TRI, 2, -1, LEPP_ERR_BAD_INDEX_BASE, "index base -1", NULL);

    /* In base 1 positions are 1-based too; raw indices are shown as given. */
    expect_create_error(xy, 4, one_based, 2, 1, LEPP_ERR_INDEX_OUT_OF_RANGE,
                        "triangle 2, corner 3: vertex index 5 out of range", "4 vertices");
    expect_create_error(xy, 4, zero_in_one_based, 2, 1, LEPP_ERR_INDEX_OUT_OF_RANGE,
                        "triangle 2, corner 1: vertex index 0", NULL);
    xy[3] = NAN;
    expect_create_error(xy, 4, SQUARE_TRI, 2, 1, LEPP_ERR_NON_FINITE, "vertex 2: coordinate y is NaN", NULL);
    xy[3] = 0;

    /* Counts past the 32-bit index limit are refused before any read. */
    expect_create_error(xy, (size_t)INT32_MAX + 1, SQUARE_TRI, 2, 0, LEPP_ERR_TOO_LARGE, "2147483648 vertices",
                        "2147483647");
    expect_create_error(xy, 4, SQUARE_TRI, (size_t)INT32_MAX + 1, 0, LEPP_ERR_TOO_LARGE, "2147483648 triangles",
                        NULL);
}

static void null_arguments(void) {
    LeppMesh *m = square(0), *out = SENTINEL;
    double xy[8];
    lepp_index_t tri[6] = {0, 1, 2, 0, 2, 3};
    int32_t marks[6] = {0};
    LeppQuality q;
    LeppRefineStats st;
    char buf[16];

    assert(lepp_mesh_from_triangles(SQUARE_XY, 4, SQUARE_TRI, 2, 0, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(NULL, "out is NULL");
    assert(lepp_mesh_from_triangles(NULL, 4, SQUARE_TRI, 2, 0, &out) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(NULL, "xy is NULL");
    assert(lepp_mesh_from_triangles(SQUARE_XY, 4, NULL, 2, 0, &out) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(NULL, "triangles is NULL");
    assert(out == SENTINEL);
    assert(lepp_mesh_clone(NULL, &out) == LEPP_ERR_NULL_ARGUMENT && out == SENTINEL);
    assert(lepp_mesh_clone(m, NULL) == LEPP_ERR_NULL_ARGUMENT);

    /* A NULL handle: the message goes to the thread. */
    assert(lepp_mesh_get_vertices(NULL, xy, 4) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(NULL, "lepp_mesh_get_vertices: mesh is NULL");
    assert(lepp_mesh_get_triangles(NULL, tri, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_neighbors(NULL, tri, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_edge_markers(NULL, marks, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_triangle_markers(NULL, marks, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_set_edge_markers(NULL, marks, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_set_triangle_markers(NULL, marks, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_triangle_parents(NULL, tri, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_vertex_parents(NULL, tri, 3) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark(NULL, tri, 1) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_by(NULL, NULL, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_all(NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_area_above(NULL, 1.0) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_min_angle_below(NULL, 1.0) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_near(NULL, 0.0, 0.0, 1.0) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_clear_marks(NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_refine(NULL, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_quality(NULL, &q) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_verify(NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(NULL, "lepp_mesh_verify: mesh is NULL");
    assert(lepp_mesh_num_vertices(NULL) == 0 && lepp_mesh_num_triangles(NULL) == 0);
    assert(lepp_mesh_num_marked(NULL) == 0 && lepp_mesh_index_base(NULL) == -1);
    lepp_mesh_free(NULL);

    /* NULL buffers and arguments on a real handle: the message goes to it. */
    assert(lepp_mesh_get_vertices(m, NULL, 4) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(m, "lepp_mesh_get_vertices: xy is NULL");
    assert(lepp_mesh_get_triangles(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_neighbors(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_edge_markers(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_triangle_markers(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_triangle_parents(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_vertex_parents(m, NULL, 4) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_set_edge_markers(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_set_triangle_markers(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark(m, NULL, 1) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(m, "lepp_mesh_mark: triangles is NULL");
    assert(lepp_mesh_mark_by(m, NULL, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(m, "callback is NULL");
    assert(lepp_mesh_quality(m, NULL) == LEPP_ERR_NULL_ARGUMENT);
    /* NULL where the count is 0 is fine. */
    CHECK_OK(lepp_mesh_mark(m, NULL, 0));
    assert(lepp_mesh_num_marked(m) == 0);
    /* The last-error call itself takes NULL buffers. */
    assert(lepp_mesh_last_error(m, NULL, 0) > 0);
    assert(lepp_mesh_last_error(m, NULL, sizeof buf) > 0);
    (void)st;
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

/* Every getter refuses a capacity one short and writes nothing. */
static void buffer_too_small_writes_nothing(void) {
    LeppMesh *m = grid(2, 0, 0);
    size_t nv = lepp_mesh_num_vertices(m), nt = lepp_mesh_num_triangles(m), k;
    double xy[2 * 9 + 2];
    lepp_index_t idx[3 * 8 + 3];
    int32_t mk[3 * 8 + 3];
    assert(nv == 9 && nt == 8);

    for (k = 0; k < sizeof xy / sizeof xy[0]; k++) xy[k] = -7.0;
    assert(lepp_mesh_get_vertices(m, xy, nv - 1) == LEPP_ERR_BUFFER_TOO_SMALL);
    for (k = 0; k < sizeof xy / sizeof xy[0]; k++) assert(xy[k] == -7.0);
    assert_message_has(m, "lepp_mesh_get_vertices: capacity 8 is less than the 9 vertices");
    assert(lepp_mesh_get_vertices(m, xy, 0) == LEPP_ERR_BUFFER_TOO_SMALL);

#define EXPECT_NOTHING_WRITTEN(call, buf, fill)                               \
    do {                                                                      \
        for (k = 0; k < sizeof buf / sizeof buf[0]; k++) buf[k] = fill;       \
        assert((call) == LEPP_ERR_BUFFER_TOO_SMALL);                          \
        for (k = 0; k < sizeof buf / sizeof buf[0]; k++) assert(buf[k] == fill); \
    } while (0)

    EXPECT_NOTHING_WRITTEN(lepp_mesh_get_triangles(m, idx, nt - 1), idx, -7);
    assert_message_has(m, "capacity 7 is less than the 8 triangles");
    EXPECT_NOTHING_WRITTEN(lepp_mesh_get_neighbors(m, idx, nt - 1), idx, -7);
    EXPECT_NOTHING_WRITTEN(lepp_mesh_get_triangle_parents(m, idx, nt - 1), idx, -7);
    EXPECT_NOTHING_WRITTEN(lepp_mesh_get_vertex_parents(m, idx, nv - 1), idx, -7);
    EXPECT_NOTHING_WRITTEN(lepp_mesh_get_edge_markers(m, mk, nt - 1), mk, -7);
    EXPECT_NOTHING_WRITTEN(lepp_mesh_get_triangle_markers(m, mk, nt - 1), mk, -7);

    /* A larger capacity is fine and only the needed entries are written. */
    for (k = 0; k < sizeof xy / sizeof xy[0]; k++) xy[k] = -7.0;
    CHECK_OK(lepp_mesh_get_vertices(m, xy, nv + 1));
    assert(xy[2 * nv] == -7.0 && xy[2 * nv + 1] == -7.0 && xy[2 * nv - 1] == 1.0);
    for (k = 0; k < sizeof idx / sizeof idx[0]; k++) idx[k] = -7;
    CHECK_OK(lepp_mesh_get_triangles(m, idx, nt + 1));
    assert(idx[3 * nt] == -7 && idx[3 * nt - 1] != -7);
    lepp_mesh_free(m);
}

static void last_error_copies_a_prefix(void) {
    LeppMesh *m = square(0);
    const lepp_index_t bad = 9;
    char small[8], full[256];
    size_t n;
    assert(lepp_mesh_mark(m, &bad, 1) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    n = lepp_mesh_last_error(m, full, sizeof full);
    assert(strcmp(full, "lepp_mesh_mark: entry 0: triangle index 9 out of range (mesh has 2 triangles)") == 0);
    assert(n == strlen(full));
    memset(small, 'x', sizeof small);
    assert(lepp_mesh_last_error(m, small, sizeof small) == n);
    assert(memcmp(small, "lepp_me", 7) == 0 && small[7] == '\0');
    memset(small, 'x', sizeof small);
    assert(lepp_mesh_last_error(m, small, 1) == n && small[0] == '\0' && small[1] == 'x');
    assert(lepp_mesh_last_error(m, small, 0) == n && small[0] == '\0');
    /* Success leaves the message alone (errno-like). */
    CHECK_OK(lepp_mesh_mark_all(m));
    assert(lepp_mesh_last_error(m, NULL, 0) == n);
    lepp_mesh_free(m);
}

static int abort_at_three(const double *xy, lepp_index_t t, void *user) {
    (void)xy;
    ++*(int *)user;
    return t == 3 ? -1 : 1;
}

/* After every kind of failed call the handle shows exactly what it showed. */
static void failed_calls_change_nothing(void) {
    LeppMesh *m = grid(4, 0, 1);
    size_t nt;
    lepp_index_t list[3] = {0, 5, 1000};
    int32_t *em, *tm;
    int calls = 0;
    LeppRefineStats st;
    LeppQuality q;
    Snapshot before;

    /* Give it history: a refine (parents), markers, pending marks. */
    list[1] = 5;
    CHECK_OK(lepp_mesh_mark(m, list, 2));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    nt = lepp_mesh_num_triangles(m);
    em = (int32_t *)xmalloc(3 * (nt + 1) * sizeof(int32_t));
    tm = (int32_t *)xmalloc((nt + 1) * sizeof(int32_t));
    memset(em, 0, 3 * (nt + 1) * sizeof(int32_t));
    CHECK_OK(lepp_mesh_get_triangle_markers(m, tm, nt));
    tm[0] = 42;
    CHECK_OK(lepp_mesh_set_triangle_markers(m, tm, nt));
    CHECK_OK(lepp_mesh_mark(m, list, 2));
    before = snapshot(m);
    assert(before.marked == 2);

    assert(lepp_mesh_mark(m, list, 3) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    assert_message_has(m, "entry 2: triangle index 1000");
    assert_unchanged(m, &before);

    assert(lepp_mesh_mark_by(m, abort_at_three, &calls) == LEPP_ERR_CALLBACK);
    assert(calls == 4);
    assert_unchanged(m, &before);

    assert(lepp_mesh_set_triangle_markers(m, tm, nt - 1) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "triangle markers: expected");
    assert(lepp_mesh_set_triangle_markers(m, tm, nt + 1) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_mesh_set_edge_markers(m, em, nt + 1) == LEPP_ERR_INVALID_ARGUMENT);
    assert_unchanged(m, &before);

    assert(lepp_mesh_mark_area_above(m, NAN) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "lepp_mesh_mark_area_above: parameter max_area = NaN");
    assert(lepp_mesh_mark_min_angle_below(m, NAN) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_mesh_mark_near(m, 0.5, 0.5, -1.0) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "radius = -1");
    assert(lepp_mesh_mark_near(m, NAN, 0.5, 1.0) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_mesh_mark_near(m, 0.5, INFINITY, 1.0) == LEPP_ERR_INVALID_ARGUMENT);
    assert_unchanged(m, &before);

    /* A stats struct without its size set: refused before refining. */
    memset(&st, 0, sizeof st);
    assert(lepp_mesh_refine(m, &st) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "stats->size is 0");
    st.size = sizeof st - 1;
    assert(lepp_mesh_refine(m, &st) == LEPP_ERR_INVALID_ARGUMENT);
    assert(st.size == sizeof st - 1 && st.targets == 0);
    memset(&q, 0, sizeof q);
    assert(lepp_mesh_quality(m, &q) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "out->size is 0");
    assert_unchanged(m, &before);

    assert(lepp_mesh_get_vertices(m, NULL, 1) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_vertices(m, (double *)(void *)em, 1) == LEPP_ERR_BUFFER_TOO_SMALL);
    assert_unchanged(m, &before);

    snapshot_free(&before);
    free(em);
    free(tm);
    lepp_mesh_free(m);
}

static void mark_refine_and_stats(void) {
    LeppMesh *m = square(0);
    const lepp_index_t t0 = 0;
    LeppRefineStats st;
    memset(&st, 0xff, sizeof st);
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_mark(m, &t0, 1));
    assert(lepp_mesh_num_marked(m) == 1);
    CHECK_OK(lepp_mesh_refine(m, &st));
    assert(st.size == sizeof st);
    /* The diagonal is the terminal edge of both triangles: one midpoint. */
    assert(st.targets == 1 && st.processed == 1 && st.complete == 1);
    assert(st.new_vertices == 1 && st.bisections == 2);
    assert(st.avg_lepp_star == 2.0 && st.max_lepp_length >= 1);
    assert(lepp_mesh_num_vertices(m) == 5 && lepp_mesh_num_triangles(m) == 4);
    assert(lepp_mesh_num_marked(m) == 0);
    assert(st.before.num_triangles == 2 && st.after.num_triangles == 4);
    assert(fabs(st.before.min_angle - 45.0) < 1e-12 && fabs(st.before.max_angle - 90.0) < 1e-12);
    assert(fabs(st.after.min_angle - 45.0) < 1e-12 && fabs(st.after.mean_min_angle - 45.0) < 1e-12);
    assert(st.before.terminal_ratio == 1.0 && st.before.quasi_equilateral_ratio == 1.0);
    assert(st.after.terminal_ratio >= 0.0 && st.after.terminal_ratio <= 1.0);
    assert_conforming_unit_square(m);

    /* Nothing marked: refine does nothing. */
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine(m, &st));
    assert(st.targets == 0 && st.bisections == 0 && st.new_vertices == 0 && st.complete == 1);
    assert(lepp_mesh_num_triangles(m) == 4);
    lepp_mesh_free(m);
}

/* A newer header's bigger struct: lepp writes only its own layout. */
static void versioned_structs_grow_safely(void) {
    struct {
        LeppRefineStats s;
        double future_field;
    } bigger;
    struct {
        LeppQuality q;
        double future_field;
    } bigger_q;
    LeppMesh *m = square(0);
    memset(&bigger, 0, sizeof bigger);
    bigger.s.size = sizeof bigger;
    bigger.future_field = 123.0;
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, &bigger.s));
    assert(bigger.s.size == sizeof(LeppRefineStats) && bigger.future_field == 123.0);
    assert(bigger.s.targets == 2);
    memset(&bigger_q, 0, sizeof bigger_q);
    bigger_q.q.size = sizeof bigger_q;
    bigger_q.future_field = 123.0;
    CHECK_OK(lepp_mesh_quality(m, &bigger_q.q));
    assert(bigger_q.q.size == sizeof(LeppQuality) && bigger_q.future_field == 123.0);
    assert(bigger_q.q.num_triangles == lepp_mesh_num_triangles(m));
    lepp_mesh_free(m);
}

static void marks_accumulate_and_clear(void) {
    LeppMesh *m = grid(2, 0, 0);
    const lepp_index_t a[2] = {0, 3}, b[3] = {3, 3, 5}, bad[2] = {1, -1};
    CHECK_OK(lepp_mesh_mark(m, a, 2));
    CHECK_OK(lepp_mesh_mark(m, b, 3));
    assert(lepp_mesh_num_marked(m) == 3);
    assert(lepp_mesh_mark(m, bad, 2) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    assert_message_has(m, "entry 1: triangle index -1");
    assert(lepp_mesh_num_marked(m) == 3);
    CHECK_OK(lepp_mesh_clear_marks(m));
    assert(lepp_mesh_num_marked(m) == 0);
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert(lepp_mesh_num_triangles(m) == 8);
    CHECK_OK(lepp_mesh_mark_all(m));
    assert(lepp_mesh_num_marked(m) == 8);
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert(lepp_mesh_num_triangles(m) == 16 && lepp_mesh_num_marked(m) == 0);
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

static void mark_helpers(void) {
    LeppMesh *m = grid(4, 0, 0); /* 32 right isosceles triangles of area 1/32 */
    CHECK_OK(lepp_mesh_mark_area_above(m, 1.0 / 32.0));
    assert(lepp_mesh_num_marked(m) == 0);
    CHECK_OK(lepp_mesh_mark_area_above(m, 1.0 / 64.0));
    assert(lepp_mesh_num_marked(m) == 32);
    CHECK_OK(lepp_mesh_clear_marks(m));
    CHECK_OK(lepp_mesh_mark_min_angle_below(m, 44.0));
    assert(lepp_mesh_num_marked(m) == 0);
    CHECK_OK(lepp_mesh_mark_min_angle_below(m, 46.0));
    assert(lepp_mesh_num_marked(m) == 32);
    CHECK_OK(lepp_mesh_clear_marks(m));
    /* The centre (0.5, 0.5) is a vertex of six triangles of this grid. */
    CHECK_OK(lepp_mesh_mark_near(m, 0.5, 0.5, 0.0));
    assert(lepp_mesh_num_marked(m) == 6);
    CHECK_OK(lepp_mesh_clear_marks(m));
    /* Strictly inside triangle 0 = (0,0),(1/4,0),(1/4,1/4). */
    CHECK_OK(lepp_mesh_mark_near(m, 0.2, 0.05, 0.0));
    assert(lepp_mesh_num_marked(m) == 1);
    CHECK_OK(lepp_mesh_mark_near(m, 10.0, 10.0, 1.0));
    assert(lepp_mesh_num_marked(m) == 1);
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert(lepp_mesh_num_triangles(m) > 32);
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

typedef struct {
    const LeppMesh *mesh;
    lepp_index_t expected_next;
    int calls;
    const double *xy;
    const lepp_index_t *tri;
    int base;
} Visit;

/* Marks every other triangle; checks order, corners and index base. */
static int mark_even(const double *xy, lepp_index_t t, void *user) {
    Visit *v = (Visit *)user;
    const lepp_index_t *c = v->tri + 3 * (t - v->base);
    int k;
    assert(t == v->expected_next);
    v->expected_next++;
    v->calls++;
    for (k = 0; k < 3; k++) {
        assert(xy[2 * k] == v->xy[2 * (c[k] - v->base)]);
        assert(xy[2 * k + 1] == v->xy[2 * (c[k] - v->base) + 1]);
    }
    /* Reading the same handle from the callback is allowed. */
    assert(lepp_mesh_num_triangles(v->mesh) == 32 && lepp_mesh_num_marked(v->mesh) == 0);
    return (t - v->base) % 2 == 0 ? 7 : 0;
}

static void mark_by_callback(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(4, base, 1);
        Snapshot s = snapshot(m);
        Visit v;
        v.mesh = m;
        v.expected_next = base;
        v.calls = 0;
        v.xy = s.xy;
        v.tri = s.tri;
        v.base = base;
        CHECK_OK(lepp_mesh_mark_by(m, mark_even, &v));
        assert(v.calls == 32 && lepp_mesh_num_marked(m) == 16);
        CHECK_OK(lepp_mesh_refine(m, NULL));
        assert_conforming_unit_square(m);
        snapshot_free(&s);
        lepp_mesh_free(m);
    }
}

static int count_and_abort_at_three(const double *xy, lepp_index_t t, void *user) {
    (void)xy;
    ++*(int *)user;
    if (t == 3) return -5;
    return 1;
}

static void callback_abort_marks_nothing(void) {
    LeppMesh *m = grid(2, 0, 0);
    const lepp_index_t first = 6;
    int calls = 0;
    CHECK_OK(lepp_mesh_mark(m, &first, 1));
    assert(lepp_mesh_mark_by(m, count_and_abort_at_three, &calls) == LEPP_ERR_CALLBACK);
    assert(calls == 4);
    assert(lepp_mesh_num_marked(m) == 1);
    assert_message_has(m, "lepp_mesh_mark_by: the callback returned -5 for triangle 3; nothing was marked");
    lepp_mesh_free(m);
}

/* Repeated random refinement of a jittered grid stays conforming (checked in
 * C after every step) and keeps the parent relations. */
static void random_refinement_stays_conforming(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(6, base, 1);
        uint32_t state = 12345u + (uint32_t)base;
        int round;
        for (round = 0; round < 8; round++) {
            LeppRefineStats st;
            size_t before_nt = lepp_mesh_num_triangles(m), before_nv = lepp_mesh_num_vertices(m);
            mark_random(m, &state, 5);
            st.size = sizeof st;
            CHECK_OK(lepp_mesh_refine(m, &st));
            assert(st.complete == 1);
            assert(lepp_mesh_num_triangles(m) == before_nt + st.bisections);
            assert(lepp_mesh_num_vertices(m) == before_nv + st.new_vertices);
            /* The angle bound: never below half the input's smallest angle. */
            assert(st.after.min_angle >= 0.5 * st.before.min_angle - 1e-9);
            assert_conforming_unit_square(m);
        }
        assert(lepp_mesh_num_triangles(m) > 500);
        lepp_mesh_free(m);
    }
}

static double tri_area(const double *xy, const lepp_index_t *t, int base) {
    return 0.5 * orient(xy, t[0] - base, t[1] - base, t[2] - base);
}

/* Is point p in the closed triangle t (counter-clockwise)? */
static int contains(const double *xy, const lepp_index_t *t, int base, const double *p) {
    int k;
    for (k = 0; k < 3; k++) {
        const double *a = xy + 2 * (t[k] - base), *b = xy + 2 * (t[(k + 1) % 3] - base);
        if ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) < -1e-15) return 0;
    }
    return 1;
}

/* Children lie inside their parents and tile them exactly. */
static void triangle_parents_contain_children(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(4, base, 1);
        uint32_t state = 99u;
        int round;
        for (round = 0; round < 5; round++) {
            Snapshot old = snapshot(m), now;
            double *child_area = (double *)xmalloc(old.nt * sizeof(double));
            size_t t;
            memset(child_area, 0, old.nt * sizeof(double));
            mark_random(m, &state, 4);
            CHECK_OK(lepp_mesh_refine(m, NULL));
            now = snapshot(m);
            for (t = 0; t < now.nt; t++) {
                lepp_index_t p = now.tparent[t];
                const lepp_index_t *c = now.tri + 3 * t;
                double centroid[2] = {0, 0};
                int k;
                assert(p >= base && (size_t)(p - base) < old.nt);
                /* Old triangles keep their index: a survivor is its own parent. */
                if (t < old.nt) assert(p == (lepp_index_t)t + base);
                for (k = 0; k < 3; k++) {
                    centroid[0] += now.xy[2 * (c[k] - base)] / 3.0;
                    centroid[1] += now.xy[2 * (c[k] - base) + 1] / 3.0;
                    /* Corners, old and new, lie in the (closed) parent too. */
                    assert(contains(old.xy, old.tri + 3 * (p - base), base, now.xy + 2 * (c[k] - base)));
                }
                assert(contains(old.xy, old.tri + 3 * (p - base), base, centroid));
                child_area[p - base] += tri_area(now.xy, c, base);
            }
            for (t = 0; t < old.nt; t++)
                assert(fabs(child_area[t] - tri_area(old.xy, old.tri + 3 * t, base)) < 1e-15);
            free(child_area);
            snapshot_free(&old);
            snapshot_free(&now);
        }
        lepp_mesh_free(m);
    }
}

static double linear(double x, double y) {
    return 3.0 * x - 2.0 * y + 0.5;
}

/* On a dyadic mesh, carrying a linear field by u[v] = (u[a] + u[b]) / 2 in
 * index order reproduces it exactly (==), and new vertices are midpoints. */
static void vertex_parents_interpolate_exactly(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(4, base, 1);
        size_t nv = lepp_mesh_num_vertices(m), v;
        double *u = (double *)xmalloc(nv * sizeof(double));
        uint32_t state = 7u;
        int round;
        Snapshot s = snapshot(m);
        for (v = 0; v < nv; v++) u[v] = linear(s.xy[2 * v], s.xy[2 * v + 1]);
        snapshot_free(&s);
        for (round = 0; round < 6; round++) {
            size_t old_nv = nv;
            mark_random(m, &state, 3);
            CHECK_OK(lepp_mesh_refine(m, NULL));
            s = snapshot(m);
            nv = s.nv;
            u = (double *)realloc(u, nv * sizeof(double));
            assert(u != NULL);
            for (v = 0; v < nv; v++) {
                lepp_index_t a = s.vparent[2 * v] - base, b = s.vparent[2 * v + 1] - base;
                if (v < old_nv) {
                    assert(a == (lepp_index_t)v && b == (lepp_index_t)v);
                    continue;
                }
                assert(a >= 0 && b >= 0 && a < (lepp_index_t)v && b < (lepp_index_t)v && a != b);
                assert(s.xy[2 * v] == 0.5 * (s.xy[2 * a] + s.xy[2 * b]));
                assert(s.xy[2 * v + 1] == 0.5 * (s.xy[2 * a + 1] + s.xy[2 * b + 1]));
                u[v] = 0.5 * (u[a] + u[b]);
            }
            for (v = 0; v < nv; v++) assert(u[v] == linear(s.xy[2 * v], s.xy[2 * v + 1]));
            snapshot_free(&s);
        }
        free(u);
        lepp_mesh_free(m);
    }
}

/* Which side of the unit square an edge lies on: 1 bottom, 2 right, 3 top, 4 left. */
static int side_of(const double *p, const double *q) {
    if (p[1] == 0.0 && q[1] == 0.0) return 1;
    if (p[0] == 1.0 && q[0] == 1.0) return 2;
    if (p[1] == 1.0 && q[1] == 1.0) return 3;
    if (p[0] == 0.0 && q[0] == 0.0) return 4;
    return 0;
}

/* Boundary ids follow the halves of split edges, interior edges get 0, and
 * children inherit their parent's region id. */
static void markers_are_carried_along(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(3, base, 1);
        Snapshot s = snapshot(m);
        int32_t *em = (int32_t *)xmalloc(3 * s.nt * sizeof(int32_t));
        int32_t *tm = (int32_t *)xmalloc(s.nt * sizeof(int32_t));
        uint32_t state = 5u;
        size_t t;
        int round, i;
        for (t = 0; t < s.nt; t++) {
            tm[t] = 10 + (int32_t)(t % 3);
            for (i = 0; i < 3; i++) {
                const lepp_index_t *c = s.tri + 3 * t;
                em[3 * t + (size_t)i] = s.nbr[3 * t + (size_t)i] == -1
                    ? side_of(s.xy + 2 * (c[(i + 1) % 3] - base), s.xy + 2 * (c[(i + 2) % 3] - base))
                    : 0;
            }
        }
        CHECK_OK(lepp_mesh_set_edge_markers(m, em, s.nt));
        CHECK_OK(lepp_mesh_set_triangle_markers(m, tm, s.nt));
        snapshot_free(&s);
        for (round = 0; round < 6; round++) {
            Snapshot old = snapshot(m), now;
            mark_random(m, &state, 3);
            CHECK_OK(lepp_mesh_refine(m, NULL));
            now = snapshot(m);
            for (t = 0; t < now.nt; t++) {
                const lepp_index_t *c = now.tri + 3 * t;
                assert(now.tmark[t] == old.tmark[now.tparent[t] - base]);
                for (i = 0; i < 3; i++) {
                    int32_t mk = now.emark[3 * t + (size_t)i];
                    if (now.nbr[3 * t + (size_t)i] == -1) {
                        int side = side_of(now.xy + 2 * (c[(i + 1) % 3] - base), now.xy + 2 * (c[(i + 2) % 3] - base));
                        assert(side != 0 && mk == side);
                    } else {
                        assert(mk == 0);
                    }
                }
            }
            snapshot_free(&old);
            snapshot_free(&now);
        }
        CHECK_OK(lepp_mesh_verify(m));
        free(em);
        free(tm);
        lepp_mesh_free(m);
    }
}

static void inconsistent_edge_markers(void) {
    LeppMesh *m = square(1);
    /* Shared diagonal: edge 1 of triangle 1 and edge 2 of triangle 2 (1-based). */
    int32_t conflict[6] = {0, 5, 0, 0, 0, 6};
    int32_t one_sided[6] = {1, 5, 2, 3, 4, 0};
    int32_t got[6];
    Snapshot before = snapshot(m);
    assert(lepp_mesh_set_edge_markers(m, conflict, 2) == LEPP_ERR_INCONSISTENT_MARKER);
    assert_message_has(m, "triangle 1, edge 2: marker 5 differs from marker 6");
    assert_message_has(m, "by triangle 2");
    assert_unchanged(m, &before);
    CHECK_OK(lepp_mesh_set_edge_markers(m, one_sided, 2));
    CHECK_OK(lepp_mesh_get_edge_markers(m, got, 2));
    assert(got[1] == 5 && got[5] == 5 && got[0] == 1 && got[4] == 4);
    snapshot_free(&before);
    lepp_mesh_free(m);
}

static void quality_of_a_square(void) {
    LeppMesh *m = square(0);
    LeppQuality q;
    size_t k, sum = 0;
    memset(&q, 0, sizeof q);
    q.size = sizeof q;
    CHECK_OK(lepp_mesh_quality(m, &q));
    assert(q.size == sizeof q && q.num_triangles == 2 && q.num_vertices == 4);
    assert(fabs(q.min_angle.min - 45.0) < 1e-12 && fabs(q.max_angle.max - 90.0) < 1e-12);
    assert(fabs(q.total_area - 1.0) < 1e-15 && fabs(q.area.mean - 0.5) < 1e-15);
    assert(fabs(q.edge_ratio.max - sqrt(2.0)) < 1e-14);
    assert(fabs(q.radius_ratio.min - (1.0 + sqrt(2.0)) / 2.0) < 1e-14);
    assert(q.shape.min > 0.0 && q.shape.max <= 1.0 && q.scaled_jacobian.max <= 1.0 + 1e-15);
    assert(q.aspect_ratio.min >= 1.0);
    assert(q.num_quasi_equilateral == 2 && q.quasi_equilateral_ratio == 1.0 && q.terminal_ratio == 1.0);
    for (k = 0; k < 7; k++) sum += q.regions[k];
    assert(sum == 2 && q.regions[0] == 2);
    lepp_mesh_free(m);
}

static void clone_is_independent(void) {
    LeppMesh *a = grid(2, 1, 0), *b = NULL;
    const lepp_index_t t = 3;
    Snapshot before;
    CHECK_OK(lepp_mesh_mark(a, &t, 1));
    before = snapshot(a);
    CHECK_OK(lepp_mesh_clone(a, &b));
    assert(b != NULL && b != a);
    assert(lepp_mesh_index_base(b) == 1 && lepp_mesh_num_marked(b) == 1);
    assert(lepp_mesh_last_error(b, NULL, 0) == 0);
    CHECK_OK(lepp_mesh_refine(b, NULL));
    assert(lepp_mesh_num_triangles(b) > lepp_mesh_num_triangles(a));
    assert_unchanged(a, &before);
    lepp_mesh_free(a);
    /* The clone outlives the original. */
    assert_conforming_unit_square(b);
    lepp_mesh_free(b);
    snapshot_free(&before);
}

#if defined(LEPP_TEST_EXPORTS)
/* A panic inside lepp comes back as LEPP_ERR_INTERNAL: the process lives on,
 * the handle is poisoned, other handles are unaffected, and nothing is
 * written to the host's stderr, not even with RUST_BACKTRACE set (the
 * message, with where it happened, goes to the handle). Needs
 * lepp_debug_panic, which only a library built with the test-exports feature
 * has. */
static void panic_boundary(void) {
    LeppMesh *m = square(0), *other = square(1);
    double xy[8];
    FILE *capture = tmpfile();
    int saved = dup(STDERR_FILENO);
    assert(capture != NULL && saved >= 0);
    setenv("RUST_BACKTRACE", "full", 1);
    fflush(stderr);
    assert(dup2(fileno(capture), STDERR_FILENO) >= 0);
    assert(lepp_debug_panic(m) == LEPP_ERR_INTERNAL);
    fflush(stderr);
    assert(dup2(saved, STDERR_FILENO) >= 0);
    close(saved);
    unsetenv("RUST_BACKTRACE");
    if (ftell(capture) != 0 || fseek(capture, 0, SEEK_END) != 0 || ftell(capture) != 0) {
        fprintf(stderr, "a caught panic wrote %ld bytes to stderr\n", ftell(capture));
        assert(!"a caught panic wrote to the host's stderr");
    }
    fclose(capture);
    assert_message_has(m, "lepp_debug_panic: internal error");
    assert_message_has(m, "deliberate panic");
    assert_message_has(m, "panic at capi/src/test_exports.rs:");
    /* Poisoned: every status call refuses; counts and the message still work. */
    assert(lepp_mesh_mark_all(m) == LEPP_ERR_INTERNAL);
    assert_message_has(m, "poisoned");
    assert(lepp_mesh_get_vertices(m, xy, 4) == LEPP_ERR_INTERNAL);
    assert(lepp_mesh_refine(m, NULL) == LEPP_ERR_INTERNAL);
    assert(lepp_mesh_num_triangles(m) == 2);
    lepp_mesh_free(m);
    /* Without a handle the message goes to the thread. */
    assert(lepp_debug_panic(NULL) == LEPP_ERR_INTERNAL);
    assert_message_has(NULL, "deliberate panic");
    /* Business as usual elsewhere. */
    CHECK_OK(lepp_mesh_mark_all(other));
    CHECK_OK(lepp_mesh_refine(other, NULL));
    assert_conforming_unit_square(other);
    lepp_mesh_free(other);
}
#endif

/* 1-based from end to end: input, marks, output, messages. */
static void one_based_end_to_end(void) {
    LeppMesh *m = grid(2, 1, 0);
    const lepp_index_t marks[2] = {1, 8}, zero = 0, past = 9;
    lepp_index_t *tri, *nbr, *tp, *vp;
    size_t nt, nv, k;
    CHECK_OK(lepp_mesh_mark(m, marks, 2));
    assert(lepp_mesh_mark(m, &zero, 1) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    assert_message_has(m, "entry 1: triangle index 0 out of range (mesh has 8 triangles)");
    assert(lepp_mesh_mark(m, &past, 1) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    CHECK_OK(lepp_mesh_refine(m, NULL));
    nt = lepp_mesh_num_triangles(m);
    nv = lepp_mesh_num_vertices(m);
    tri = (lepp_index_t *)xmalloc(3 * nt * sizeof(lepp_index_t));
    nbr = (lepp_index_t *)xmalloc(3 * nt * sizeof(lepp_index_t));
    tp = (lepp_index_t *)xmalloc(nt * sizeof(lepp_index_t));
    vp = (lepp_index_t *)xmalloc(2 * nv * sizeof(lepp_index_t));
    CHECK_OK(lepp_mesh_get_triangles(m, tri, nt));
    CHECK_OK(lepp_mesh_get_neighbors(m, nbr, nt));
    CHECK_OK(lepp_mesh_get_triangle_parents(m, tp, nt));
    CHECK_OK(lepp_mesh_get_vertex_parents(m, vp, nv));
    for (k = 0; k < 3 * nt; k++) {
        assert(tri[k] >= 1 && (size_t)tri[k] <= nv);
        assert(nbr[k] == -1 || (nbr[k] >= 1 && (size_t)nbr[k] <= nt));
    }
    for (k = 0; k < nt; k++) assert(tp[k] >= 1 && tp[k] <= 8);
    for (k = 0; k < 2 * nv; k++) assert(vp[k] >= 1 && (size_t)vp[k] <= nv);
    assert(vp[0] == 1 && vp[1] == 1);
    assert_conforming_unit_square(m);
    free(tri);
    free(nbr);
    free(tp);
    free(vp);
    lepp_mesh_free(m);
}

/* First line of a file, or "" when it cannot be read. */
static const char *first_line(const char *path) {
    static char line[256];
    FILE *f = fopen(path, "r");
    line[0] = '\0';
    if (f != NULL) {
        if (fgets(line, sizeof line, f) == NULL) line[0] = '\0';
        fclose(f);
    }
    return line;
}

static int file_exists(const char *path) {
    FILE *f = fopen(path, "r");
    if (f != NULL) fclose(f);
    return f != NULL;
}

/* lepp_mesh_write: every format by its extension, the .node/.ele pair read
 * back exactly, and the faults (nothing written, the mesh unchanged). */
static void write_every_format(void) {
    LeppMesh *m = grid(3, 1, 1);
    lepp_index_t t = 2;
    char dir[] = "/tmp/lepp-write-XXXXXX", path[512];
    const char *ext[] = {"vtk", "vtu", "msh", "node", "svg"};
    const char *head[] = {"# vtk DataFile Version 3.0", "<?xml", "$MeshFormat", NULL, "<svg"};
    size_t nv, k, i, count;
    double *xy, x, y;
    int id, dim, attrs, bmarks;
    FILE *f;
    Snapshot before;

    CHECK_OK(lepp_mesh_mark(m, &t, 1));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    nv = lepp_mesh_num_vertices(m);
    assert(mkdtemp(dir) != NULL);
    for (k = 0; k < 5; k++) {
        snprintf(path, sizeof path, "%s/mesh.%s", dir, ext[k]);
        CHECK_OK(lepp_mesh_write(m, path));
        if (head[k] != NULL && strncmp(first_line(path), head[k], strlen(head[k])) != 0) {
            fprintf(stderr, "%s starts with \"%s\"\n", path, first_line(path));
            assert(0 && "unexpected first line");
        }
    }
    /* .node: 1-based, coordinates in a form that reads back exactly. */
    snprintf(path, sizeof path, "%s/mesh.node", dir);
    f = fopen(path, "r");
    assert(f != NULL);
    assert(fscanf(f, "%zu %d %d %d", &count, &dim, &attrs, &bmarks) == 4);
    assert(count == nv && dim == 2);
    xy = (double *)xmalloc(2 * nv * sizeof(double));
    CHECK_OK(lepp_mesh_get_vertices(m, xy, nv));
    for (i = 0; i < nv; i++) {
        int marker;
        assert(fscanf(f, "%d %lf %lf %d", &id, &x, &y, &marker) == 4);
        assert(id == (int)i + 1 && x == xy[2 * i] && y == xy[2 * i + 1]);
    }
    fclose(f);
    free(xy);
    snprintf(path, sizeof path, "%s/mesh.ele", dir);
    assert(file_exists(path));

    before = snapshot(m);
    assert(lepp_mesh_write(m, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(m, "path is NULL");
    assert(lepp_mesh_write(NULL, path) == LEPP_ERR_NULL_ARGUMENT);
    snprintf(path, sizeof path, "%s/mesh.stl", dir);
    assert(lepp_mesh_write(m, path) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "mesh.stl: unknown output format");
    assert(!file_exists(path));
    snprintf(path, sizeof path, "%s/no-such-dir/mesh.vtk", dir);
    assert(lepp_mesh_write(m, path) == LEPP_ERR_IO);
    assert_message_has(m, "lepp_mesh_write");
    assert_message_has(m, "no-such-dir/mesh.vtk");
    assert(lepp_mesh_write(m, "\xff\xfe.vtk") == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "UTF-8");
    assert_unchanged(m, &before);
    snapshot_free(&before);

    for (k = 0; k < 5; k++) {
        snprintf(path, sizeof path, "%s/mesh.%s", dir, ext[k]);
        remove(path);
    }
    snprintf(path, sizeof path, "%s/mesh.ele", dir);
    remove(path);
    assert(rmdir(dir) == 0);
    lepp_mesh_free(m);
}

/* ---- 0.4.0: markers in the caller's corner order, by vertex pair; P1
 * transfer; reading files; hole points outside the domain ---------------- */

/* Side of the unit square a segment lies on: 1 bottom, 2 right, 3 top,
 * 4 left, 0 none (exact: grid coordinates are dyadic). */
static int square_side(const double *p, const double *q) {
    if (p[1] == 0 && q[1] == 0) return 1;
    if (p[0] == 1 && q[0] == 1) return 2;
    if (p[1] == 1 && q[1] == 1) return 3;
    if (p[0] == 0 && q[0] == 0) return 4;
    return 0;
}

/* How many edge markers of `m` differ from the side their edge lies on. */
static size_t markers_off_sides(const LeppMesh *m) {
    Snapshot s = snapshot(m);
    int base = lepp_mesh_index_base(m);
    size_t t, off = 0;
    int k;
    for (t = 0; t < s.nt; t++) {
        for (k = 0; k < 3; k++) {
            const double *p = s.xy + 2 * (s.tri[3 * t + (k + 1) % 3] - base);
            const double *q = s.xy + 2 * (s.tri[3 * t + (k + 2) % 3] - base);
            off += s.emark[3 * t + k] != square_side(p, q);
        }
    }
    snapshot_free(&s);
    return off;
}

static void assert_markers_on_sides(const LeppMesh *m) {
    size_t off = markers_off_sides(m);
    if (off != 0) {
        fprintf(stderr, "%zu edge markers lie on the wrong edges\n", off);
        assert(0 && "an edge marker is on the wrong edge");
    }
}

/* scikit-fem sorts each triangle's corners, so half arrive clockwise; the
 * markers it computed in its corner order must land on the right edges. */
static void markers_in_the_callers_corner_order(void) {
    Arrays a = grid_arrays(4, 1, 0);
    int32_t *em = (int32_t *)xmalloc(3 * a.nt * sizeof(int32_t));
    lepp_index_t *flipped;
    size_t t, nflip = 0, k;
    LeppMesh *m = NULL, *plain = NULL;
    for (t = 0; t < a.nt; t++) {
        lepp_index_t *c = a.tri + 3 * t, x;
        const double *p[3];
        int i;
        /* Sort the corners (a bubble sort of three). */
        if (c[0] > c[1]) { x = c[0]; c[0] = c[1]; c[1] = x; }
        if (c[1] > c[2]) { x = c[1]; c[1] = c[2]; c[2] = x; }
        if (c[0] > c[1]) { x = c[0]; c[0] = c[1]; c[1] = x; }
        for (i = 0; i < 3; i++) p[i] = a.xy + 2 * (c[i] - 1);
        if ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]) < 0) nflip++;
        for (i = 0; i < 3; i++) em[3 * t + i] = square_side(p[(i + 1) % 3], p[(i + 2) % 3]);
    }
    assert(nflip > 0 && nflip < a.nt);
    CHECK_OK(lepp_mesh_from_triangles_with_markers(a.xy, a.nv, a.tri, a.nt, em, NULL, 1, &m));
    assert_markers_on_sides(m);
    assert(lepp_mesh_num_flipped_input(m) == nflip);
    flipped = (lepp_index_t *)xmalloc(nflip * sizeof(lepp_index_t));
    CHECK_OK(lepp_mesh_get_flipped_input(m, flipped, nflip));
    for (k = 1; k < nflip; k++) assert(flipped[k - 1] < flipped[k] && flipped[0] >= 1);
    /* The markers stay put through refinement. */
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert_markers_on_sides(m);
    /* The trap this avoids: the same markers through set_edge_markers land
     * wrong on the flipped triangles. */
    CHECK_OK(lepp_mesh_from_triangles(a.xy, a.nv, a.tri, a.nt, 1, &plain));
    if (lepp_mesh_set_edge_markers(plain, em, a.nt) == LEPP_OK) assert(markers_off_sides(plain) > 0);
    /* Bad input: NULL markers with triangles is fine (none); a conflict names
     * the edge in the caller's order. */
    lepp_mesh_free(m);
    m = NULL;
    em[0] = 7;
    {
        LeppStatus st = lepp_mesh_from_triangles_with_markers(a.xy, a.nv, a.tri, a.nt, em, NULL, 1, &m);
        assert(st == LEPP_OK || st == LEPP_ERR_INCONSISTENT_MARKER);
        if (st == LEPP_ERR_INCONSISTENT_MARKER) assert(m == NULL);
    }
    lepp_mesh_free(m);
    lepp_mesh_free(plain);
    free(flipped);
    free(em);
    arrays_free(&a);
}

static void markers_by_vertex_pairs(void) {
    LeppMesh *m = grid(2, 1, 0);
    /* Vertex (i, j) is j*3 + i + 1 (base 1): the bottom side 1-2-3, right 3-6-9, top 7-8-9, left 1-4-7. */
    const lepp_index_t edges[16] = {1, 2, 3, 2, 3, 6, 9, 6, 8, 9, 7, 8, 4, 7, 1, 4};
    const int32_t ids[8] = {1, 1, 2, 2, 3, 3, 4, 4};
    const lepp_index_t not_edge[2] = {1, 9}, out_of_range[2] = {1, 1000};
    lepp_index_t *be;
    int32_t *bm;
    size_t nb, k;
    Snapshot before;
    CHECK_OK(lepp_mesh_set_edge_markers_by_vertices(m, edges, ids, 8));
    assert_markers_on_sides(m);
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert_markers_on_sides(m);
    nb = lepp_mesh_num_boundary_edges(m);
    assert(nb == 16);
    be = (lepp_index_t *)xmalloc(2 * nb * sizeof(lepp_index_t));
    bm = (int32_t *)xmalloc(nb * sizeof(int32_t));
    assert(lepp_mesh_get_boundary_edges(m, be, bm, nb - 1) == LEPP_ERR_BUFFER_TOO_SMALL);
    CHECK_OK(lepp_mesh_get_boundary_edges(m, be, bm, nb));
    {
        size_t nv = lepp_mesh_num_vertices(m);
        double *xy = (double *)xmalloc(2 * nv * sizeof(double));
        CHECK_OK(lepp_mesh_get_vertices(m, xy, nv));
        for (k = 0; k < nb; k++) {
            assert(bm[k] == square_side(xy + 2 * (be[2 * k] - 1), xy + 2 * (be[2 * k + 1] - 1)));
            assert(bm[k] != 0);
        }
        free(xy);
    }
    CHECK_OK(lepp_mesh_get_boundary_edges(m, be, NULL, nb));
    /* Bad pairs change nothing. */
    before = snapshot(m);
    assert(lepp_mesh_set_edge_markers_by_vertices(m, not_edge, ids, 1) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "lepp_mesh_set_edge_markers_by_vertices");
    assert_message_has(m, "(1, 9)");
    {
        /* A good pair first, then a bad one: still nothing. */
        const lepp_index_t mixed[4] = {1, 10, 1, 9};
        const int32_t two[2] = {5, 5};
        assert(lepp_mesh_set_edge_markers_by_vertices(m, mixed, two, 2) == LEPP_ERR_INVALID_ARGUMENT);
    }
    assert(lepp_mesh_set_edge_markers_by_vertices(m, out_of_range, ids, 1) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    assert_message_has(m, "vertex index");
    assert(lepp_mesh_set_edge_markers_by_vertices(m, NULL, ids, 1) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_set_edge_markers_by_vertices(m, edges, NULL, 1) == LEPP_ERR_NULL_ARGUMENT);
    assert_unchanged(m, &before);
    snapshot_free(&before);
    assert(lepp_mesh_num_boundary_edges(NULL) == 0);
    free(be);
    free(bm);
    lepp_mesh_free(m);
}

static void interpolate_carries_a_linear_field(void) {
    LeppMesh *m = grid(3, 0, 1);
    size_t nv0 = lepp_mesh_num_vertices(m), nv, v;
    double *xy0 = (double *)xmalloc(2 * nv0 * sizeof(double)), *u0, *u, *xy;
    const lepp_index_t marks[3] = {0, 5, 11};
    CHECK_OK(lepp_mesh_get_vertices(m, xy0, nv0));
    u0 = (double *)xmalloc(2 * nv0 * sizeof(double));
    for (v = 0; v < nv0; v++) {
        u0[2 * v] = linear(xy0[2 * v], xy0[2 * v + 1]);
        u0[2 * v + 1] = 5 * u0[2 * v];
    }
    CHECK_OK(lepp_mesh_mark(m, marks, 3));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    nv = lepp_mesh_num_vertices(m);
    assert(nv > nv0);
    u = (double *)xmalloc(2 * nv * sizeof(double));
    xy = (double *)xmalloc(2 * nv * sizeof(double));
    CHECK_OK(lepp_mesh_get_vertices(m, xy, nv));
    CHECK_OK(lepp_mesh_interpolate(m, u0, nv0, 2, u, nv));
    for (v = 0; v < nv; v++) {
        assert(fabs(u[2 * v] - linear(xy[2 * v], xy[2 * v + 1])) < 1e-12);
        assert(fabs(u[2 * v + 1] - 5 * u[2 * v]) < 1e-12);
    }
    assert(lepp_mesh_interpolate(m, u0, nv0 + 1, 2, u, nv) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "before the last refine");
    assert(lepp_mesh_interpolate(m, u0, nv0, 0, u, nv) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_mesh_interpolate(m, u0, nv0, 2, u, nv - 1) == LEPP_ERR_BUFFER_TOO_SMALL);
    assert(lepp_mesh_interpolate(m, NULL, nv0, 2, u, nv) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_interpolate(m, u0, nv0, 2, NULL, nv) == LEPP_ERR_NULL_ARGUMENT);
    free(xy0);
    free(xy);
    free(u0);
    free(u);
    lepp_mesh_free(m);
}

static void read_what_was_written(void) {
    LeppMesh *m = grid(3, 0, 1), *r = NULL;
    lepp_index_t t = 4;
    char dir[] = "/tmp/lepp-read-XXXXXX", path[512];
    const char *ext[] = {"vtk", "vtu", "msh", "node"};
    size_t k;
    FILE *f;
    CHECK_OK(lepp_mesh_mark(m, &t, 1));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert(mkdtemp(dir) != NULL);
    for (k = 0; k < 4; k++) {
        Snapshot a, b;
        snprintf(path, sizeof path, "%s/mesh.%s", dir, ext[k]);
        CHECK_OK(lepp_mesh_write(m, path));
        r = NULL;
        CHECK_OK(lepp_mesh_read(path, 1, &r));
        assert(lepp_mesh_index_base(r) == 1);
        a = snapshot(m);
        b = snapshot(r);
        assert(a.nv == b.nv && a.nt == b.nt);
        assert(memcmp(a.xy, b.xy, 2 * a.nv * sizeof(double)) == 0);
        snapshot_free(&a);
        snapshot_free(&b);
        lepp_mesh_free(r);
        remove(path);
    }
    snprintf(path, sizeof path, "%s/mesh.ele", dir);
    remove(path);
    /* Faults: each with its status, *out untouched. */
    r = NULL;
    snprintf(path, sizeof path, "%s/missing.vtk", dir);
    assert(lepp_mesh_read(path, 0, &r) == LEPP_ERR_IO && r == NULL);
    assert_message_has(NULL, "missing.vtk");
    snprintf(path, sizeof path, "%s/mesh.stl", dir);
    assert(lepp_mesh_read(path, 0, &r) == LEPP_ERR_INVALID_ARGUMENT && r == NULL);
    assert_message_has(NULL, "unknown input format");
    snprintf(path, sizeof path, "%s/bad.node", dir);
    f = fopen(path, "w");
    assert(f != NULL);
    fputs("3 2 0 0\n1 0 0\n2 1 zero\n", f);
    fclose(f);
    assert(lepp_mesh_read(path, 0, &r) == LEPP_ERR_INVALID_ARGUMENT && r == NULL);
    assert_message_has(NULL, "bad.node:3:");
    remove(path);
    assert(lepp_mesh_read(path, 2, &r) == LEPP_ERR_BAD_INDEX_BASE);
    assert(lepp_mesh_read(NULL, 0, &r) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_read(path, 0, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(rmdir(dir) == 0);
    lepp_mesh_free(m);
}

static void hole_points_outside_the_domain(void) {
    const double xy[8] = {0, 0, 1, 0, 1, 1, 0, 1}, holes[4] = {3, 0.5, 0.5, 2};
    const lepp_index_t seg[8] = {1, 2, 2, 3, 3, 4, 4, 1};
    lepp_index_t got[2];
    LeppMesh *m = NULL;
    assert(lepp_mesh_from_pslg(xy, 4, seg, 4, NULL, holes, 2, NULL, 0, 1, &m) == LEPP_ERR_SEED_OUTSIDE_DOMAIN);
    assert(m == NULL);
    CHECK_OK(lepp_mesh_from_pslg_with_flags(xy, 4, seg, 4, NULL, holes, 2, NULL, 0, 1,
                                            LEPP_PSLG_IGNORE_EXTERIOR_HOLES, &m));
    assert(lepp_mesh_num_triangles(m) == 2);
    assert(lepp_mesh_num_exterior_holes(m) == 2);
    assert(lepp_mesh_get_exterior_holes(m, got, 1) == LEPP_ERR_BUFFER_TOO_SMALL);
    CHECK_OK(lepp_mesh_get_exterior_holes(m, got, 2));
    assert(got[0] == 1 && got[1] == 2);
    lepp_mesh_free(m);
    m = NULL;
    assert(lepp_mesh_from_pslg_with_flags(xy, 4, seg, 4, NULL, holes, 2, NULL, 0, 1, 4, &m) ==
           LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(NULL, "unknown bits 0x4");
}

/* lepp_mesh_set_num_threads / lepp_mesh_num_threads: 1 by default, 1 ..
 * LEPP_MAX_THREADS accepted; 0, -1, 257 and the int32_t extremes refused with
 * LEPP_ERR_INVALID_ARGUMENT and the count in the message, the setting and the
 * mesh as they were; a NULL handle is LEPP_ERR_NULL_ARGUMENT (before the
 * count is looked at) with the thread's message, and has 0 threads; a clone
 * copies the setting. */
static void thread_count_setting(void) {
    const int32_t bad[] = {0, -1, LEPP_MAX_THREADS + 1, INT32_MIN, INT32_MAX};
    LeppMesh *m = grid(4, 1, 1), *c = NULL;
    const lepp_index_t list[2] = {3, 17};
    char want[128];
    Snapshot before, after;
    size_t k;

    assert(LEPP_MAX_THREADS == 256);
    assert(lepp_mesh_num_threads(m) == 1);
    CHECK_OK(lepp_mesh_set_num_threads(m, LEPP_MAX_THREADS));
    assert(lepp_mesh_num_threads(m) == LEPP_MAX_THREADS);
    CHECK_OK(lepp_mesh_set_num_threads(m, 1));
    assert(lepp_mesh_num_threads(m) == 1);
    CHECK_OK(lepp_mesh_set_num_threads(m, 3));
    assert(lepp_mesh_num_threads(m) == 3);
    assert(lepp_mesh_last_error(m, NULL, 0) == 0);

    CHECK_OK(lepp_mesh_mark(m, list, 2));
    before = snapshot(m);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        assert(lepp_mesh_set_num_threads(m, bad[k]) == LEPP_ERR_INVALID_ARGUMENT);
        snprintf(want, sizeof want, "lepp_mesh_set_num_threads: the thread count must be 1 to 256, not %ld",
                 (long)bad[k]);
        if (strcmp(last_error(m), want) != 0) fprintf(stderr, "message \"%s\", wanted \"%s\"\n", last_error(m), want);
        assert(strcmp(last_error(m), want) == 0);
        assert(lepp_mesh_num_threads(m) == 3);
        assert_unchanged(m, &before);
    }

    assert(lepp_mesh_set_num_threads(NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(strcmp(last_error(NULL), "lepp_mesh_set_num_threads: mesh is NULL") == 0);
    assert(lepp_mesh_set_num_threads(NULL, 0) == LEPP_ERR_NULL_ARGUMENT);
    assert(strcmp(last_error(NULL), "lepp_mesh_set_num_threads: mesh is NULL") == 0);
    assert(lepp_mesh_num_threads(NULL) == 0);

    /* The clone has the setting, and its own. */
    CHECK_OK(lepp_mesh_clone(m, &c));
    assert(lepp_mesh_num_threads(c) == 3);
    CHECK_OK(lepp_mesh_set_num_threads(c, 1));
    assert(lepp_mesh_num_threads(c) == 1 && lepp_mesh_num_threads(m) == 3);
    /* A small call (below the threaded path's threshold) on 3 threads and on
     * 1: the same mesh, and refining keeps the setting. */
    CHECK_OK(lepp_mesh_refine(m, NULL));
    CHECK_OK(lepp_mesh_refine(c, NULL));
    snapshot_free(&before);
    before = snapshot(c);
    after = snapshot(m);
    assert_same(&before, &after);
    assert(lepp_mesh_num_threads(m) == 3);
    assert_conforming_unit_square(m);
    snapshot_free(&before);
    snapshot_free(&after);
    lepp_mesh_free(c);
    lepp_mesh_free(m);
}

int main(void) {
    RUN(version_and_status_strings);
    RUN(create_zero_based);
    RUN(create_one_based);
    RUN(clockwise_input_is_stored_counter_clockwise);
    RUN(empty_mesh);
    RUN(each_bad_input_has_its_status_and_message);
    RUN(null_arguments);
    RUN(buffer_too_small_writes_nothing);
    RUN(last_error_copies_a_prefix);
    RUN(failed_calls_change_nothing);
    RUN(mark_refine_and_stats);
    RUN(versioned_structs_grow_safely);
    RUN(marks_accumulate_and_clear);
    RUN(mark_helpers);
    RUN(mark_by_callback);
    RUN(callback_abort_marks_nothing);
    RUN(random_refinement_stays_conforming);
    RUN(triangle_parents_contain_children);
    RUN(vertex_parents_interpolate_exactly);
    RUN(markers_are_carried_along);
    RUN(inconsistent_edge_markers);
    RUN(quality_of_a_square);
    RUN(clone_is_independent);
#if defined(LEPP_TEST_EXPORTS)
    RUN(panic_boundary);
#endif
    RUN(one_based_end_to_end);
    RUN(write_every_format);
    RUN(markers_in_the_callers_corner_order);
    RUN(markers_by_vertex_pairs);
    RUN(interpolate_carries_a_linear_field);
    RUN(read_what_was_written);
    RUN(hole_points_outside_the_domain);
    RUN(thread_count_setting);
    printf("c: %d passed, 0 failed\n", tests_passed);
    return 0;
}
