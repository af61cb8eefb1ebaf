/*
 * Budgets through the C API: lepp_mesh_refine_with_budget and
 * lepp_mesh_refine_quality_with_budget stop on a vertex or triangle limit, a
 * time limit or the progress callback's answer, with LEPP_OK, a valid mesh,
 * stats->complete = 0 and stats->stop naming the limit; a stopped refinement
 * resumed later gives the mesh of a single call; bad budgets are refused
 * before the mesh is touched; stats of an older, shorter layout are accepted
 * and written only as far as their size.
 * Built with -std=c11 -Wall -Wextra -Wpedantic -Werror; asserts always fire.
 */
#include <math.h>
#include <stddef.h>

#include "common.h"

static LeppMesh *marked_grid(int n, int base) {
    LeppMesh *m = grid(n, base, 1);
    CHECK_OK(lepp_mesh_mark_all(m));
    return m;
}

/* All zero but the size: no limits (the header's recommended initialiser). */
static LeppBudget no_limits(void) {
    LeppBudget b = {.size = sizeof b};
    return b;
}

static void a_zero_budget_has_no_limits(void) {
    LeppMesh *a = marked_grid(12, 0), *b = marked_grid(12, 0);
    LeppBudget none = no_limits();
    Snapshot x, y;
    LeppRefineStats st;
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine(a, NULL));
    CHECK_OK(lepp_mesh_refine_with_budget(b, &none, &st));
    assert(st.complete == 1 && st.stop == LEPP_STOP_FINISHED);
    x = snapshot(a);
    y = snapshot(b);
    assert_same(&x, &y);
    snapshot_free(&x);
    snapshot_free(&y);
    lepp_mesh_free(a);
    lepp_mesh_free(b);
}

static void triangle_limit_stops_bisection(void) {
    LeppMesh *m = marked_grid(20, 0);
    size_t nt0 = lepp_mesh_num_triangles(m);
    LeppBudget b;
    LeppRefineStats st;
    b = no_limits();
    b.max_triangles = nt0 + 100;
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine_with_budget(m, &b, &st));
    assert(st.complete == 0 && st.stop == LEPP_STOP_SIZE_LIMIT);
    assert(lepp_mesh_num_triangles(m) <= nt0 + 100 && lepp_mesh_num_triangles(m) >= nt0 + 99);
    assert(st.bisections == lepp_mesh_num_triangles(m) - nt0);
    assert(lepp_mesh_num_marked(m) > 0);
    CHECK_OK(lepp_mesh_verify(m));
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

/* Resuming with bigger budgets until done gives what one call gives. */
static void resumed_refinement_equals_one_call(void) {
    LeppMesh *whole = marked_grid(16, 1), *parts = marked_grid(16, 1);
    LeppBudget b;
    LeppRefineStats st;
    Snapshot a, c;
    int calls = 0;
    CHECK_OK(lepp_mesh_refine(whole, NULL));
    b = no_limits();
    st.size = sizeof st;
    do {
        b.max_vertices = lepp_mesh_num_vertices(parts) + 37;
        CHECK_OK(lepp_mesh_refine_with_budget(parts, &b, &st));
        CHECK_OK(lepp_mesh_verify(parts));
        calls++;
        assert(calls < 1000);
    } while (!st.complete);
    assert(calls > 3 && st.stop == LEPP_STOP_FINISHED && lepp_mesh_num_marked(parts) == 0);
    a = snapshot(whole);
    c = snapshot(parts);
    assert(a.nv == c.nv && a.nt == c.nt);
    assert(memcmp(a.xy, c.xy, 2 * a.nv * sizeof(double)) == 0);
    assert(memcmp(a.tri, c.tri, 3 * a.nt * sizeof(lepp_index_t)) == 0);
    assert(memcmp(a.nbr, c.nbr, 3 * a.nt * sizeof(lepp_index_t)) == 0);
    snapshot_free(&a);
    snapshot_free(&c);
    lepp_mesh_free(whole);
    lepp_mesh_free(parts);
}

typedef struct {
    int calls, stop_at;
    size_t last_vertices;
    double last_seconds;
} Watcher;

static int watch(const LeppProgress *p, void *user) {
    Watcher *w = (Watcher *)user;
    assert(p->size == sizeof *p);
    assert(p->num_vertices > w->last_vertices && p->seconds >= w->last_seconds);
    w->last_vertices = p->num_vertices;
    w->last_seconds = p->seconds;
    return ++w->calls >= w->stop_at;
}

static void callback_cancels_with_user_data(void) {
    LeppMesh *m = marked_grid(20, 0);
    size_t nv0 = lepp_mesh_num_vertices(m);
    Watcher w = {0, 3, 0, 0.0};
    LeppBudget b;
    LeppRefineStats st;
    b = no_limits();
    b.progress = watch;
    b.user = &w;
    b.progress_interval = 10;
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine_with_budget(m, &b, &st));
    /* Asked before insertions 10, 20 and 30; the third answer stops it. */
    assert(w.calls == 3 && st.stop == LEPP_STOP_CANCELLED && st.complete == 0);
    assert(lepp_mesh_num_vertices(m) == nv0 + 29 && st.new_vertices == 29);
    CHECK_OK(lepp_mesh_verify(m));
    lepp_mesh_free(m);
}

static void time_limit_stops(void) {
    LeppMesh *m = marked_grid(20, 0);
    Snapshot before = snapshot(m);
    LeppBudget b;
    LeppRefineStats st;
    b = no_limits();
    b.max_seconds = 1e-300; /* passed by the first reading of the clock */
    b.progress_interval = 1;
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine_with_budget(m, &b, &st));
    assert(st.stop == LEPP_STOP_TIME_LIMIT && st.bisections == 0);
    assert_unchanged(m, &before);
    snapshot_free(&before);
    lepp_mesh_free(m);
}

static void bad_budgets_change_nothing(void) {
    LeppMesh *m = marked_grid(8, 0);
    Snapshot before = snapshot(m);
    LeppBudget b;
    b = no_limits();
    b.max_seconds = -1;
    assert(lepp_mesh_refine_with_budget(m, &b, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "max_seconds = -1");
    b.max_seconds = NAN;
    assert(lepp_mesh_refine_with_budget(m, &b, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "max_seconds = NaN");
    assert(lepp_mesh_refine_quality_with_budget(m, NULL, &b, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    b = no_limits();
    b.size = 8;
    assert(lepp_mesh_refine_with_budget(m, &b, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "budget->size is 8");
    assert(lepp_mesh_refine_with_budget(NULL, NULL, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert_unchanged(m, &before);
    /* NULL budget: no limits. */
    CHECK_OK(lepp_mesh_refine_with_budget(m, NULL, NULL));
    assert(lepp_mesh_num_marked(m) == 0);
    snapshot_free(&before);
    lepp_mesh_free(m);
}

/* A program built against the 0.1 header passes the shorter LeppRefineStats:
 * accepted, and nothing past its size is written. */
static void older_stats_layout_is_honoured(void) {
    LeppMesh *m = marked_grid(8, 0);
    LeppRefineStats st;
    LeppQualityStats qs;
    size_t old = offsetof(LeppRefineStats, stop);
    memset(&st, 0x5a, sizeof st);
    st.size = old;
    CHECK_OK(lepp_mesh_refine(m, &st));
    assert(st.size == old && st.complete == 1 && st.bisections > 0);
    assert(st.stop == 0x5a5a5a5a);
    st.size = old - 1;
    assert(lepp_mesh_refine(m, &st) == LEPP_ERR_INVALID_ARGUMENT);
    memset(&qs, 0x5a, sizeof qs);
    qs.size = offsetof(LeppQualityStats, stop);
    CHECK_OK(lepp_mesh_refine_quality(m, NULL, &qs));
    assert(qs.size == offsetof(LeppQualityStats, stop) && qs.complete == 1 && qs.stop == 0x5a5a5a5a);
    qs.size = sizeof qs;
    CHECK_OK(lepp_mesh_refine_quality(m, NULL, &qs));
    assert(qs.size == sizeof qs && qs.stop == LEPP_STOP_FINISHED);
    lepp_mesh_free(m);
}

static void quality_refinement_within_budgets(void) {
    static const double xy[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    static const lepp_index_t seg[8] = {0, 1, 1, 2, 2, 3, 3, 0};
    LeppQualityParams p;
    LeppQualityStats st;
    LeppBudget b;
    Watcher w = {0, 4, 0, 0.0};
    LeppMesh *m = NULL;
    size_t nv0;
    lepp_quality_params_default(&p);
    p.min_angle_deg = 30;
    p.max_area = 1e-4;
    b = no_limits();
    st.size = sizeof st;

    CHECK_OK(lepp_mesh_from_pslg(xy, 4, seg, 4, NULL, NULL, 0, NULL, 0, 0, &m));
    b.max_vertices = 500;
    CHECK_OK(lepp_mesh_refine_quality_with_budget(m, &p, &b, &st));
    assert(st.stop == LEPP_STOP_SIZE_LIMIT && st.budget_exhausted == 1 && st.complete == 0);
    assert(lepp_mesh_num_vertices(m) <= 500 && lepp_mesh_num_vertices(m) >= 499);
    CHECK_OK(lepp_mesh_verify(m));
    lepp_mesh_free(m);

    CHECK_OK(lepp_mesh_from_pslg(xy, 4, seg, 4, NULL, NULL, 0, NULL, 0, 0, &m));
    nv0 = lepp_mesh_num_vertices(m);
    b = no_limits();
    b.progress = watch;
    b.user = &w;
    b.progress_interval = 25;
    CHECK_OK(lepp_mesh_refine_quality_with_budget(m, &p, &b, &st));
    assert(st.stop == LEPP_STOP_CANCELLED && w.calls == 4);
    assert(st.new_vertices == 99 && lepp_mesh_num_vertices(m) == nv0 + 99);
    CHECK_OK(lepp_mesh_verify(m));
    /* Without a budget it finishes from there. */
    CHECK_OK(lepp_mesh_refine_quality_with_budget(m, &p, NULL, &st));
    assert(st.stop == LEPP_STOP_FINISHED && st.complete == 1);
    lepp_mesh_free(m);
}

static void stop_codes_are_distinct(void) {
    const int codes[] = {LEPP_STOP_FINISHED,  LEPP_STOP_SIZE_LIMIT,  LEPP_STOP_TIME_LIMIT,
                         LEPP_STOP_CANCELLED, LEPP_STOP_INDEX_LIMIT, LEPP_STOP_PRECISION};
    size_t i;
    for (i = 0; i < sizeof codes / sizeof codes[0]; i++) assert(codes[i] == (int)i);
}

int main(void) {
    RUN(a_zero_budget_has_no_limits);
    RUN(triangle_limit_stops_bisection);
    RUN(resumed_refinement_equals_one_call);
    RUN(callback_cancels_with_user_data);
    RUN(time_limit_stops);
    RUN(bad_budgets_change_nothing);
    RUN(older_stats_layout_is_honoured);
    RUN(quality_refinement_within_budgets);
    RUN(stop_codes_are_distinct);
    printf("c budget: %d passed, 0 failed\n", tests_passed);
    return 0;
}
