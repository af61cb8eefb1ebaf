/*
 * Coarsening through the C API: refine then coarsen everything gives back
 * every array bit for bit (both index bases); alternating refine and coarsen
 * stays conforming; the maps (vertex origins, triangle targets) and the P1
 * restriction checked against the geometry; a linear field stays exact both
 * ways; marks by list and by callback, accumulation and clearing; the stats
 * struct's size protocol; a budget that cancels; and every bad input (indices
 * out of range, NULL with a count, NULL callback, callback abort, small
 * buffers, a wrong field length, NULL and poisoned handles) with its status,
 * its message and an unchanged mesh. Built with -std=c11 -Wall -Wextra
 * -Wpedantic -Werror.
 */
#include "common.h"

static int same_snapshot(const Snapshot *a, const Snapshot *b) {
    return a->nv == b->nv && a->nt == b->nt && memcmp(a->xy, b->xy, 2 * a->nv * sizeof(double)) == 0 &&
           memcmp(a->tri, b->tri, 3 * a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->nbr, b->nbr, 3 * a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->tparent, b->tparent, a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->vparent, b->vparent, 2 * a->nv * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->emark, b->emark, 3 * a->nt * sizeof(int32_t)) == 0 &&
           memcmp(a->tmark, b->tmark, a->nt * sizeof(int32_t)) == 0;
}

/* Boundary markers by side and two regions, so that markers travel. */
static void set_markers(LeppMesh *m) {
    Snapshot s = snapshot(m);
    int32_t *em = (int32_t *)xmalloc(3 * s.nt * sizeof(int32_t));
    int32_t *tm = (int32_t *)xmalloc(s.nt * sizeof(int32_t));
    size_t t;
    int i;
    for (t = 0; t < s.nt; t++) {
        for (i = 0; i < 3; i++) em[3 * t + (size_t)i] = s.nbr[3 * t + (size_t)i] == -1 ? 1 + (int)((t + (size_t)i) % 3) : 0;
        tm[t] = s.xy[2 * (size_t)(s.tri[3 * t] - lepp_mesh_index_base(m))] < 0.5 ? 7 : 8;
    }
    CHECK_OK(lepp_mesh_set_edge_markers(m, em, s.nt));
    CHECK_OK(lepp_mesh_set_triangle_markers(m, tm, s.nt));
    free(em);
    free(tm);
    snapshot_free(&s);
}

static void refine_then_coarsen_all_is_the_identity(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(6, base, 1);
        Snapshot before, after;
        LeppCoarsenStats cs;
        uint32_t state = 17;
        size_t nv0, round;
        set_markers(m);
        before = snapshot(m);
        nv0 = before.nv;
        for (round = 0; round < 4; round++) {
            mark_random(m, &state, 3);
            CHECK_OK(lepp_mesh_refine(m, NULL));
        }
        assert(lepp_mesh_num_vertices(m) > nv0);
        CHECK_OK(lepp_mesh_mark_coarsen_all(m));
        assert(lepp_mesh_num_coarsen_marked(m) == lepp_mesh_num_triangles(m));
        memset(&cs, 0, sizeof cs);
        cs.size = sizeof cs;
        CHECK_OK(lepp_mesh_coarsen(m, &cs));
        assert(cs.size == sizeof cs && cs.complete == 1 && cs.stop == LEPP_STOP_FINISHED);
        assert(cs.triangles_after == before.nt && cs.levels >= 1);
        assert(lepp_mesh_num_vertices(m) == nv0 && cs.vertices_removed > 0);
        assert(lepp_mesh_num_coarsen_marked(m) == 0);
        after = snapshot(m);
        assert(same_snapshot(&before, &after));
        assert_conforming_unit_square(m);
        snapshot_free(&before);
        snapshot_free(&after);
        lepp_mesh_free(m);
    }
}

static int far_from_center(const double *xy, lepp_index_t t, void *user) {
    double cx = (xy[0] + xy[2] + xy[4]) / 3, cy = (xy[1] + xy[3] + xy[5]) / 3;
    double r = *(const double *)user;
    (void)t;
    return (cx - 0.5) * (cx - 0.5) + (cy - 0.5) * (cy - 0.5) > r * r;
}

static int inside(const double *p, double x, double y) {
    int i;
    for (i = 0; i < 3; i++) {
        const double *a = p + 2 * i, *b = p + 2 * ((i + 1) % 3);
        if ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) < -1e-14) return 0;
    }
    return 1;
}

static double linear(double x, double y) { return 3.0 * x - 0.5 * y + 2.0; }

/* Alternating refine (the field prolonged through the vertex parents) and
 * coarsen (the field restricted by lepp_mesh_restrict_p1): a linear field
 * stays exact, the maps agree with the geometry, the mesh stays conforming. */
static void alternate_with_a_p1_field(void) {
    LeppMesh *m = grid(8, 1, 1);
    size_t nv = lepp_mesh_num_vertices(m), step, v, t;
    double *u = (double *)xmalloc(nv * sizeof(double));
    double *xy = (double *)xmalloc(2 * nv * sizeof(double));
    uint32_t state = 5;
    CHECK_OK(lepp_mesh_get_vertices(m, xy, nv));
    for (v = 0; v < nv; v++) u[v] = linear(xy[2 * v], xy[2 * v + 1]);
    free(xy);
    for (step = 0; step < 12; step++) {
        if (step % 2 == 0) {
            size_t nv1;
            lepp_index_t *vp;
            mark_random(m, &state, 2);
            CHECK_OK(lepp_mesh_refine(m, NULL));
            nv1 = lepp_mesh_num_vertices(m);
            vp = (lepp_index_t *)xmalloc(2 * nv1 * sizeof(lepp_index_t));
            CHECK_OK(lepp_mesh_get_vertex_parents(m, vp, nv1));
            u = (double *)realloc(u, nv1 * sizeof(double));
            assert(u != NULL);
            for (v = nv; v < nv1; v++) u[v] = 0.5 * (u[vp[2 * v] - 1] + u[vp[2 * v + 1] - 1]);
            free(vp);
            nv = nv1;
        } else {
            Snapshot prev = snapshot(m), now;
            double r = 0.2 + 0.02 * (double)step;
            lepp_index_t *origin, *target;
            double *coarse;
            LeppCoarsenStats cs = {sizeof cs, 0, 0, 0, 0, 0, 0, 0};
            CHECK_OK(lepp_mesh_mark_coarsen_by(m, far_from_center, &r));
            CHECK_OK(lepp_mesh_coarsen(m, &cs));
            assert(cs.triangles_before == prev.nt && cs.triangles_after == lepp_mesh_num_triangles(m));
            assert(lepp_mesh_coarsen_previous_num_vertices(m) == prev.nv);
            assert(lepp_mesh_coarsen_previous_num_triangles(m) == prev.nt);
            now = snapshot(m);
            assert(now.nv + cs.vertices_removed == prev.nv);
            origin = (lepp_index_t *)xmalloc(now.nv * sizeof(lepp_index_t));
            target = (lepp_index_t *)xmalloc(prev.nt * sizeof(lepp_index_t));
            coarse = (double *)xmalloc(now.nv * sizeof(double));
            CHECK_OK(lepp_mesh_get_vertex_origins(m, origin, now.nv));
            CHECK_OK(lepp_mesh_get_triangle_targets(m, target, prev.nt));
            for (v = 0; v < now.nv; v++) {
                size_t o = (size_t)(origin[v] - 1);
                assert(o < prev.nv);
                assert(now.xy[2 * v] == prev.xy[2 * o] && now.xy[2 * v + 1] == prev.xy[2 * o + 1]);
            }
            for (t = 0; t < prev.nt; t++) {
                double p[6], cx = 0, cy = 0;
                size_t k, g = (size_t)(target[t] - 1);
                assert(g < now.nt);
                for (k = 0; k < 3; k++) {
                    size_t a = (size_t)(prev.tri[3 * t + k] - 1), b = (size_t)(now.tri[3 * g + k] - 1);
                    cx += prev.xy[2 * a] / 3;
                    cy += prev.xy[2 * a + 1] / 3;
                    p[2 * k] = now.xy[2 * b];
                    p[2 * k + 1] = now.xy[2 * b + 1];
                }
                assert(inside(p, cx, cy));
                assert(prev.tmark[t] == now.tmark[g]);
            }
            CHECK_OK(lepp_mesh_restrict_p1(m, u, prev.nv, coarse, now.nv));
            for (v = 0; v < now.nv; v++) assert(coarse[v] == u[origin[v] - 1]);
            memcpy(u, coarse, now.nv * sizeof(double));
            nv = now.nv;
            free(origin);
            free(target);
            free(coarse);
            snapshot_free(&prev);
            snapshot_free(&now);
        }
        {
            double *p = (double *)xmalloc(2 * nv * sizeof(double));
            CHECK_OK(lepp_mesh_get_vertices(m, p, nv));
            for (v = 0; v < nv; v++) assert(fabs(u[v] - linear(p[2 * v], p[2 * v + 1])) < 1e-12);
            free(p);
        }
        assert_conforming_unit_square(m);
    }
    free(u);
    lepp_mesh_free(m);
}

static void marks_accumulate_and_clear(void) {
    LeppMesh *m = grid(2, 0, 0);
    lepp_index_t list[4] = {0, 1, 1, 3};
    CHECK_OK(lepp_mesh_mark_coarsen(m, list, 4));
    assert(lepp_mesh_num_coarsen_marked(m) == 3);
    CHECK_OK(lepp_mesh_mark_coarsen(m, list, 1));
    assert(lepp_mesh_num_coarsen_marked(m) == 3);
    CHECK_OK(lepp_mesh_mark_coarsen(m, NULL, 0));
    CHECK_OK(lepp_mesh_clear_coarsen_marks(m));
    assert(lepp_mesh_num_coarsen_marked(m) == 0);
    /* Input vertices are never removed. */
    CHECK_OK(lepp_mesh_mark_coarsen_all(m));
    CHECK_OK(lepp_mesh_coarsen(m, NULL));
    assert(lepp_mesh_num_triangles(m) == 8);
    /* A refinement drops pending coarsening marks. */
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_mark_coarsen(m, list, 2));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert(lepp_mesh_num_coarsen_marked(m) == 0);
    /* Coarsening drops pending refinement marks. */
    CHECK_OK(lepp_mesh_mark(m, list, 2));
    CHECK_OK(lepp_mesh_mark_coarsen_all(m));
    CHECK_OK(lepp_mesh_coarsen(m, NULL));
    assert(lepp_mesh_num_marked(m) == 0 && lepp_mesh_num_triangles(m) == 8);
    lepp_mesh_free(m);
}

static int abort_at_three(const double *xy, lepp_index_t t, void *user) {
    (void)xy;
    (void)user;
    return t == 3 ? -1 : 1;
}

static int cancel(const LeppProgress *p, void *user) {
    (void)p;
    ++*(int *)user;
    return 1;
}

static void bad_input_changes_nothing(void) {
    LeppMesh *m = grid(4, 1, 1);
    Snapshot s0, s1;
    lepp_index_t bad_low[2] = {1, 0}, bad_high[2] = {2, 100000}, small[3];
    double field[4], out[4];
    LeppCoarsenStats cs;
    LeppBudget budget;
    int calls = 0;
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    s0 = snapshot(m);
    assert(lepp_mesh_mark_coarsen(m, bad_low, 2) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    assert_message_has(m, "lepp_mesh_mark_coarsen: entry 2: triangle index 0");
    assert(lepp_mesh_mark_coarsen(m, bad_high, 2) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    assert_message_has(m, "triangle index 100000");
    assert(lepp_mesh_mark_coarsen(m, NULL, 3) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(m, "triangles is NULL but 3 entries");
    assert(lepp_mesh_mark_coarsen_by(m, NULL, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_coarsen_by(m, abort_at_three, NULL) == LEPP_ERR_CALLBACK);
    assert_message_has(m, "for triangle 3");
    assert(lepp_mesh_num_coarsen_marked(m) == 0);
    CHECK_OK(lepp_mesh_mark_coarsen_all(m));
    cs.size = sizeof cs - 1;
    assert(lepp_mesh_coarsen(m, &cs) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "stats->size");
    memset(&budget, 0, sizeof budget);
    budget.size = sizeof budget;
    budget.max_seconds = -1;
    assert(lepp_mesh_coarsen_with_budget(m, &budget, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    s1 = snapshot(m);
    assert(same_snapshot(&s0, &s1));
    snapshot_free(&s1);
    assert(lepp_mesh_get_vertex_origins(m, small, 3) == LEPP_ERR_BUFFER_TOO_SMALL);
    assert(lepp_mesh_get_vertex_origins(m, NULL, 100) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_get_triangle_targets(m, small, 3) == LEPP_ERR_BUFFER_TOO_SMALL);
    assert(lepp_mesh_restrict_p1(m, field, 4, out, 4) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "P1 field");
    assert(lepp_mesh_restrict_p1(m, NULL, 7, out, 4) == LEPP_ERR_NULL_ARGUMENT);
    /* NULL handles. */
    assert(lepp_mesh_coarsen(NULL, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_coarsen(NULL, bad_low, 1) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_mark_coarsen_all(NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_clear_coarsen_marks(NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_mesh_num_coarsen_marked(NULL) == 0);
    assert(lepp_mesh_coarsen_previous_num_vertices(NULL) == 0);
    assert(lepp_mesh_get_triangle_targets(NULL, small, 3) == LEPP_ERR_NULL_ARGUMENT);
    /* A budget whose callback cancels at once: LEPP_OK, complete = 0. */
    budget.max_seconds = 0;
    budget.progress = cancel;
    budget.user = &calls;
    budget.progress_interval = 4;
    cs.size = sizeof cs;
    CHECK_OK(lepp_mesh_coarsen_with_budget(m, &budget, &cs));
    assert(cs.complete == 0 && cs.stop == LEPP_STOP_CANCELLED && calls == 1 && cs.vertices_removed == 3);
    assert_conforming_unit_square(m);
    snapshot_free(&s0);
    lepp_mesh_free(m);
}

/* Stops once `*user` vertices are removed (asked before each merge). */
static int stop_at(const LeppProgress *p, void *user) { return p->processed >= *(const size_t *)user; }

/* levels counts the rounds that removed a vertex: 0 for a call its budget
 * stopped before the first merge. */
static void a_stopped_call_counts_only_levels_undone(void) {
    LeppMesh *m = grid(4, 0, 1);
    LeppCoarsenStats cs;
    LeppBudget budget;
    size_t at = 0;
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    memset(&budget, 0, sizeof budget);
    budget.size = sizeof budget;
    budget.progress = stop_at;
    budget.user = &at;
    budget.progress_interval = 1;
    memset(&cs, 0, sizeof cs);
    cs.size = sizeof cs;
    CHECK_OK(lepp_mesh_mark_coarsen_all(m));
    CHECK_OK(lepp_mesh_coarsen_with_budget(m, &budget, &cs));
    assert(cs.complete == 0 && cs.stop == LEPP_STOP_CANCELLED);
    assert(cs.vertices_removed == 0 && cs.levels == 0);
    assert_conforming_unit_square(m);
    lepp_mesh_free(m);
}

/* A call its budget stops keeps the marks it did not use pending, as a
 * stopped refine does: the next call goes on, and the calls together remove
 * every refined vertex, as one call does. */
static void a_stopped_call_keeps_its_marks_pending(void) {
    LeppMesh *m = grid(4, 1, 1);
    Snapshot before = snapshot(m), after;
    LeppCoarsenStats cs;
    LeppBudget budget;
    size_t at = 3, removed = 0, calls = 0, refined;
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    refined = lepp_mesh_num_vertices(m);
    memset(&budget, 0, sizeof budget);
    budget.size = sizeof budget;
    budget.progress = stop_at;
    budget.user = &at;
    budget.progress_interval = 1;
    CHECK_OK(lepp_mesh_mark_coarsen_all(m));
    for (;;) {
        size_t marked = lepp_mesh_num_coarsen_marked(m);
        memset(&cs, 0, sizeof cs);
        cs.size = sizeof cs;
        CHECK_OK(lepp_mesh_coarsen_with_budget(m, &budget, &cs));
        assert(cs.marked == marked);
        assert_conforming_unit_square(m);
        removed += cs.vertices_removed;
        calls++;
        if (cs.complete) break;
        assert(cs.stop == LEPP_STOP_CANCELLED && cs.vertices_removed == 3);
        assert(lepp_mesh_num_coarsen_marked(m) > 0);
    }
    assert(calls > 2 && lepp_mesh_num_coarsen_marked(m) == 0);
    assert(removed == refined - before.nv);
    after = snapshot(m);
    assert(after.nv == before.nv && after.nt == before.nt);
    assert(memcmp(after.xy, before.xy, 2 * before.nv * sizeof(double)) == 0);
    snapshot_free(&before);
    snapshot_free(&after);
    lepp_mesh_free(m);
}

#if defined(LEPP_TEST_EXPORTS)
/* A poisoned handle refuses coarsening like everything else. (The panic
 * prints a message to stderr; that is expected.) */
static void poisoned_handle(void) {
    LeppMesh *m = grid(2, 0, 0);
    lepp_index_t one = 0;
    assert(lepp_debug_panic(m) == LEPP_ERR_INTERNAL);
    assert(lepp_mesh_mark_coarsen(m, &one, 1) == LEPP_ERR_INTERNAL);
    assert(lepp_mesh_mark_coarsen_all(m) == LEPP_ERR_INTERNAL);
    assert(lepp_mesh_coarsen(m, NULL) == LEPP_ERR_INTERNAL);
    assert_message_has(m, "poisoned");
    assert(lepp_mesh_get_vertex_origins(m, &one, 1) == LEPP_ERR_INTERNAL);
    lepp_mesh_free(m);
}
#endif

int main(void) {
    RUN(refine_then_coarsen_all_is_the_identity);
    RUN(alternate_with_a_p1_field);
    RUN(marks_accumulate_and_clear);
    RUN(bad_input_changes_nothing);
    RUN(a_stopped_call_counts_only_levels_undone);
    RUN(a_stopped_call_keeps_its_marks_pending);
#if defined(LEPP_TEST_EXPORTS)
    RUN(poisoned_handle);
#endif
    printf("coarsen: %d passed, 0 failed\n", tests_passed);
    return 0;
}
