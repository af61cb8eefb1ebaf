/*
 * Lepp-Delaunay through the C API: lepp_mesh_from_pslg (a square with a hole
 * and two regions, in both index bases), every PSLG fault with its status and
 * its message in the caller's numbering, lepp_mesh_refine_quality with the
 * result checked in C (conformity, area and boundary length, min angle via
 * lepp_mesh_quality, edge markers equal to the segment markers, region ids
 * and region area bounds), parameters checked before the mesh is touched,
 * the budget stop (LEPP_OK, complete = 0), Lepp-Bisection afterwards, and
 * quality refinement of a mesh made from triangles.
 * Built with -std=c11 -Wall -Wextra -Wpedantic -Werror; asserts always fire.
 */
#include <math.h>
#include <stddef.h>

#include "common.h"

/*
 * The square [0,4]^2 (marker 1) with a square hole [1.5,2.5]^2 (marker 2) and
 * two segments on y = 2 from the outer boundary to the hole (marker 3), which
 * cut the domain into a lower region (id 7) and an upper one (id 8, area
 * bound 0.05). Area 15, boundary length 16 + 4.
 *
 *   3 ----------- 2
 *   |     9--8    |      outer: 0 1 2 3 (+ 4 = (4,2), 5 = (0,2) on the sides)
 *   5----10  7----4      hole:  6 7 8 9 ... see HOLE_XY below
 *   |     6--11   |
 *   0 ----------- 1
 */
#define NP 12
static const double PSLG_XY[2 * NP] = {
    0, 0, 4, 0, 4, 4, 0, 4, 4, 2, 0, 2,             /* 0..5: outer corners, side points */
    1.5, 1.5, 2.5, 2, 2.5, 2.5, 1.5, 2.5, 1.5, 2, 2.5, 1.5, /* 6..11: hole */
};
/* Segments (0-based) with their markers. */
#define NS 14
static const lepp_index_t PSLG_SEG[2 * NS] = {
    0, 1, 1, 4, 4, 2, 2, 3, 3, 5, 5, 0,      /* outer boundary, marker 1 */
    6, 11, 11, 7, 7, 8, 8, 9, 9, 10, 10, 6,  /* hole, marker 2 */
    5, 10, 7, 4,                             /* cuts, marker 3 */
};
static const int32_t PSLG_MARK[NS] = {1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 3, 3};
static const double PSLG_HOLE[2] = {2, 2};
static const double PSLG_REGIONS[8] = {0.5, 0.5, 7, 0, 0.5, 3.5, 8, 0.05};
#define AREA 15.0
#define BOUNDARY 20.0

static LeppMesh *square_with_hole(int base) {
    lepp_index_t seg[2 * NS];
    LeppMesh *m = NULL;
    int k;
    for (k = 0; k < 2 * NS; k++) seg[k] = PSLG_SEG[k] + base;
    CHECK_OK(lepp_mesh_from_pslg(PSLG_XY, NP, seg, NS, PSLG_MARK, PSLG_HOLE, 1, PSLG_REGIONS, 2, base, &m));
    assert(m != NULL && lepp_mesh_index_base(m) == base);
    return m;
}

/* The marker the edge (p, q) must carry: which segment it lies on, if any. */
static int32_t expected_marker(const double *p, const double *q) {
    int on_outer_x = (p[0] == 0 && q[0] == 0) || (p[0] == 4 && q[0] == 4);
    int on_outer_y = (p[1] == 0 && q[1] == 0) || (p[1] == 4 && q[1] == 4);
    int in_hole_box = p[0] >= 1.5 && p[0] <= 2.5 && p[1] >= 1.5 && p[1] <= 2.5 && q[0] >= 1.5 && q[0] <= 2.5 &&
                      q[1] >= 1.5 && q[1] <= 2.5;
    int on_hole = in_hole_box && ((p[0] == q[0] && (p[0] == 1.5 || p[0] == 2.5)) ||
                                  (p[1] == q[1] && (p[1] == 1.5 || p[1] == 2.5)));
    int on_cut = p[1] == 2 && q[1] == 2 && ((p[0] <= 1.5 && q[0] <= 1.5) || (p[0] >= 2.5 && q[0] >= 2.5));
    if (on_outer_x || on_outer_y) return 1;
    if (on_hole) return 2;
    if (on_cut) return 3;
    return 0;
}

/*
 * Everything the PSLG promises, checked in C: conformity with the domain's
 * area and boundary length; boundary edges lie on the outer square or the
 * hole and carry their segment's marker; interior edges carry 3 on the cuts
 * and 0 elsewhere; triangles below y = 2 are region 7, above region 8, and
 * (with `bounded`) region 8's triangles respect its area bound.
 */
static void assert_pslg_mesh(const LeppMesh *m, int bounded) {
    Snapshot s = snapshot(m);
    int base = lepp_mesh_index_base(m);
    size_t t;
    int i;
    assert_conforming_domain(m, AREA, BOUNDARY);
    for (t = 0; t < s.nt; t++) {
        const lepp_index_t *v = s.tri + 3 * t;
        const double *a = s.xy + 2 * (v[0] - base), *b = s.xy + 2 * (v[1] - base), *c = s.xy + 2 * (v[2] - base);
        double cy = (a[1] + b[1] + c[1]) / 3, area = 0.5 * orient(s.xy, v[0] - base, v[1] - base, v[2] - base);
        assert(s.tmark[t] == (cy < 2 ? 7 : 8));
        if (bounded && s.tmark[t] == 8) assert(area <= 0.05);
        for (i = 0; i < 3; i++) {
            const double *p = s.xy + 2 * (v[(i + 1) % 3] - base), *q = s.xy + 2 * (v[(i + 2) % 3] - base);
            int32_t want = expected_marker(p, q);
            assert(s.emark[3 * t + (size_t)i] == want);
            if (s.nbr[3 * t + (size_t)i] == -1) assert(want == 1 || want == 2);
        }
    }
    snapshot_free(&s);
}

static double min_angle(const LeppMesh *m) {
    LeppQuality q;
    q.size = sizeof q;
    CHECK_OK(lepp_mesh_quality(m, &q));
    return q.min_angle.min;
}

static LeppQualityParams params_at(double theta) {
    LeppQualityParams p;
    lepp_quality_params_default(&p);
    p.min_angle_deg = theta;
    return p;
}

/* ------------------------------------------------------------------------ */

static void defaults(void) {
    LeppQualityParams p;
    memset(&p, 0xab, sizeof p);
    lepp_quality_params_default(&p);
    assert(p.size == sizeof p);
    assert(p.min_angle_deg == 20 && p.max_area == 0 && p.strategy == LEPP_STRATEGY_IMPROVED);
    assert(p.constrained_first == 1 && p.max_new_vertices == 0 && p.min_edge_fraction == 0.125);
    assert(LEPP_STRATEGY_IMPROVED == 0 && LEPP_STRATEGY_ORIGINAL == 1 && LEPP_STRATEGY_CENTROID == 2);
    lepp_quality_params_default(NULL); /* ignored */
}

static void cdt_of_a_square_with_a_hole(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = square_with_hole(base);
        size_t nt = lepp_mesh_num_triangles(m);
        /* A CDT adds no vertex; a polygon with n vertices and h holes has
         * n + 2h - 2 triangles (the cuts are just edges): 12. */
        assert(lepp_mesh_num_vertices(m) == NP);
        assert(nt == 12);
        assert_pslg_mesh(m, 0);
        lepp_mesh_free(m);
    }
}

static void refine_quality_at_30_degrees(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = square_with_hole(base);
        LeppQualityParams p = params_at(30);
        LeppQualityStats st;
        size_t nv0 = lepp_mesh_num_vertices(m);
        memset(&st, 0, sizeof st);
        st.size = sizeof st;
        CHECK_OK(lepp_mesh_refine_quality(m, &p, &st));
        assert(st.size == sizeof st && st.complete == 1 && st.budget_exhausted == 0 && st.bad_left == 0);
        assert(st.new_vertices == st.terminal_midpoints + st.constrained_midpoints + st.midsize_midpoints + st.centroids);
        assert(st.new_vertices > 0 && lepp_mesh_num_vertices(m) == nv0 + st.new_vertices);
        assert(st.targets > 0 && st.processed > 0);
        assert(st.newly_constrained_edges == 0);
        assert(fabs(st.min_input_angle_deg - 90) < 1e-9 && st.small_input_angles == 0);
        assert(st.min_angle_deg >= 30 - 1e-9 && st.max_angle_deg <= 120 + 1e-9);
        assert(min_angle(m) >= 30 - 1e-9);
        assert(fabs(min_angle(m) - st.min_angle_deg) < 1e-9);
        assert_pslg_mesh(m, 1);
        lepp_mesh_free(m);
    }
}

static void every_strategy_completes(void) {
    const int32_t strategies[3] = {LEPP_STRATEGY_IMPROVED, LEPP_STRATEGY_ORIGINAL, LEPP_STRATEGY_CENTROID};
    int k, cf;
    for (k = 0; k < 3; k++) {
        for (cf = 0; cf <= 1; cf++) {
            LeppMesh *m = square_with_hole(0);
            LeppQualityParams p = params_at(28);
            LeppQualityStats st;
            st.size = sizeof st;
            p.strategy = strategies[k];
            p.constrained_first = cf;
            p.max_area = 0.2;
            CHECK_OK(lepp_mesh_refine_quality(m, &p, &st));
            assert(st.complete == 1 && min_angle(m) >= 28 - 1e-9);
            if (strategies[k] == LEPP_STRATEGY_CENTROID) assert(st.centroids > 0);
            assert_pslg_mesh(m, 1);
            lepp_mesh_free(m);
        }
    }
}

static void null_params_and_stats_are_defaults(void) {
    LeppMesh *a = square_with_hole(0), *b = square_with_hole(0);
    LeppQualityParams p = params_at(20);
    Snapshot sa, sb;
    CHECK_OK(lepp_mesh_refine_quality(a, NULL, NULL));
    CHECK_OK(lepp_mesh_refine_quality(b, &p, NULL));
    sa = snapshot(a);
    sb = snapshot(b);
    assert_same(&sa, &sb);
    assert(min_angle(a) >= 20 - 1e-9);
    snapshot_free(&sa);
    snapshot_free(&sb);
    lepp_mesh_free(a);
    lepp_mesh_free(b);
}

/* --- Faults -------------------------------------------------------------- */

static const double SQ_XY[8] = {0, 0, 1, 0, 1, 1, 0, 1};

/*
 * lepp_mesh_from_pslg on the unit square plus `extra_xy` (n_extra points),
 * the square's four segments plus `extra_seg` (0-based, shifted to `base`),
 * expecting `want` and a message containing `part`; *out must stay untouched.
 */
static void expect_pslg_error(const double *extra_xy, size_t n_extra, const lepp_index_t *extra_seg, size_t ns_extra,
                              const double *holes, size_t nh, const double *regions, size_t nr, int base,
                              LeppStatus want, const char *part) {
    double xy[2 * 16];
    lepp_index_t seg[2 * 16] = {0, 1, 1, 2, 2, 3, 3, 0};
    LeppMesh *sentinel = (LeppMesh *)(void *)&tests_passed, *out = sentinel;
    size_t k, np = 4 + n_extra, ns = 4 + ns_extra;
    LeppStatus s;
    memcpy(xy, SQ_XY, sizeof SQ_XY);
    for (k = 0; k < 2 * n_extra; k++) xy[8 + k] = extra_xy[k];
    for (k = 0; k < 2 * ns_extra; k++) seg[8 + k] = extra_seg[k];
    for (k = 0; k < 2 * ns; k++) seg[k] += base;
    s = lepp_mesh_from_pslg(xy, np, seg, ns, NULL, holes, nh, regions, nr, base, &out);
    if (s != want) fprintf(stderr, "status %d (%s), wanted %d; message: %s\n", s, lepp_status_str(s), want, last_error(NULL));
    assert(s == want);
    assert(out == sentinel);
    assert_message_has(NULL, "lepp_mesh_from_pslg: ");
    assert_message_has(NULL, part);
}

static void every_pslg_fault_has_its_status_and_message(void) {
    const double dup[2] = {1, 1}, on_edge[2] = {0.5, 0}, nan_xy[2] = {NAN, 0}, huge[2] = {0, 1e200};
    const lepp_index_t zero[2] = {2, 2}, cross[4] = {0, 2, 1, 3}, overlap[2] = {1, 0}, far[2] = {2, 9};
    const double hole_out[2] = {5, 5}, hole_in[2] = {0.5, 0.5}, on_bnd[4] = {0.5, 0, 1, 0};
    const double region_nan[4] = {0.5, 0.5, 1, NAN}, region_out[8] = {0.5, 0.5, 1, 0, 2, 2, 1, 0};
    const double lonely[4] = {0.25, 0.75, 0.75, 0.25};
    const lepp_index_t inner_cross[4] = {4, 5, 0, 2};

    expect_pslg_error(dup, 1, NULL, 0, NULL, 0, NULL, 0, 0, LEPP_ERR_DUPLICATE_POINT, "points 2 and 4 have the same");
    expect_pslg_error(dup, 1, NULL, 0, NULL, 0, NULL, 0, 1, LEPP_ERR_DUPLICATE_POINT, "points 3 and 5 have the same");
    expect_pslg_error(NULL, 0, zero, 1, NULL, 0, NULL, 0, 0, LEPP_ERR_ZERO_LENGTH_SEGMENT,
                      "segment 4 has zero length (both ends are point 2)");
    expect_pslg_error(NULL, 0, zero, 1, NULL, 0, NULL, 0, 1, LEPP_ERR_ZERO_LENGTH_SEGMENT,
                      "segment 5 has zero length (both ends are point 3)");
    expect_pslg_error(NULL, 0, cross, 2, NULL, 0, NULL, 0, 0, LEPP_ERR_SEGMENTS_CROSS, "segments 4 and 5 cross");
    expect_pslg_error(NULL, 0, cross, 2, NULL, 0, NULL, 0, 1, LEPP_ERR_SEGMENTS_CROSS, "segments 5 and 6 cross");
    expect_pslg_error(lonely, 2, inner_cross, 2, NULL, 0, NULL, 0, 1, LEPP_ERR_SEGMENTS_CROSS,
                      "segments 5 and 6 cross");
    expect_pslg_error(NULL, 0, overlap, 1, NULL, 0, NULL, 0, 0, LEPP_ERR_SEGMENTS_OVERLAP, "segments 0 and 4 overlap");
    expect_pslg_error(NULL, 0, overlap, 1, NULL, 0, NULL, 0, 1, LEPP_ERR_SEGMENTS_OVERLAP, "segments 1 and 5 overlap");
    expect_pslg_error(on_edge, 1, NULL, 0, NULL, 0, NULL, 0, 0, LEPP_ERR_SEGMENT_THROUGH_POINT,
                      "segment 0 passes through point 4");
    expect_pslg_error(on_edge, 1, NULL, 0, NULL, 0, NULL, 0, 1, LEPP_ERR_SEGMENT_THROUGH_POINT,
                      "segment 1 passes through point 5");
    expect_pslg_error(NULL, 0, far, 1, NULL, 0, NULL, 0, 0, LEPP_ERR_INDEX_OUT_OF_RANGE,
                      "segment 4, end 1: point index 9 out of range (the PSLG has 4 points)");
    expect_pslg_error(NULL, 0, far, 1, NULL, 0, NULL, 0, 1, LEPP_ERR_INDEX_OUT_OF_RANGE,
                      "segment 5, end 2: point index 10 out of range");
    expect_pslg_error(nan_xy, 1, NULL, 0, NULL, 0, NULL, 0, 1, LEPP_ERR_NON_FINITE, "point 5: coordinate x is NaN");
    expect_pslg_error(huge, 1, NULL, 0, NULL, 0, NULL, 0, 0, LEPP_ERR_COORDINATE_RANGE, "point 4: coordinate y");
    expect_pslg_error(NULL, 0, NULL, 0, hole_out, 1, NULL, 0, 0, LEPP_ERR_SEED_OUTSIDE_DOMAIN,
                      "hole point 0 lies outside the domain");
    expect_pslg_error(NULL, 0, NULL, 0, hole_out, 1, NULL, 0, 1, LEPP_ERR_SEED_OUTSIDE_DOMAIN,
                      "hole point 1 lies outside the domain");
    expect_pslg_error(NULL, 0, NULL, 0, NULL, 0, region_out, 2, 1, LEPP_ERR_SEED_OUTSIDE_DOMAIN,
                      "region point 2 lies outside the domain");
    expect_pslg_error(NULL, 0, NULL, 0, on_bnd, 2, NULL, 0, 0, LEPP_ERR_SEED_ON_BOUNDARY,
                      "hole point 0 lies on a segment");
    expect_pslg_error(NULL, 0, NULL, 0, hole_in, 1, NULL, 0, 0, LEPP_ERR_EMPTY_DOMAIN, "the domain is empty");
    expect_pslg_error(NULL, 0, NULL, 0, NULL, 0, region_nan, 1, 1, LEPP_ERR_INVALID_ARGUMENT,
                      "region 1: the area bound is NaN");
    expect_pslg_error(NULL, 0, NULL, 0, NULL, 0, NULL, 0, 2, LEPP_ERR_BAD_INDEX_BASE, "index base 2");

    {
        /* Three sides of the square: open, so nothing is enclosed. */
        const lepp_index_t open[6] = {0, 1, 1, 2, 2, 3};
        LeppMesh *out = NULL;
        assert(lepp_mesh_from_pslg(SQ_XY, 4, open, 3, NULL, NULL, 0, NULL, 0, 0, &out) == LEPP_ERR_UNBOUNDED_DOMAIN);
        assert(out == NULL);
        assert_message_has(NULL, "enclose no area");
        /* Collinear points, and too few. */
        {
            const double line[6] = {0, 0, 1, 1, 2, 2};
            assert(lepp_mesh_from_pslg(line, 3, NULL, 0, NULL, NULL, 0, NULL, 0, 0, &out) == LEPP_ERR_EMPTY_DOMAIN);
            assert(lepp_mesh_from_pslg(line, 2, NULL, 0, NULL, NULL, 0, NULL, 0, 0, &out) == LEPP_ERR_EMPTY_DOMAIN);
            assert_message_has(NULL, "nothing to triangulate: 2 points");
        }
        /* NULL arguments. */
        assert(lepp_mesh_from_pslg(SQ_XY, 4, NULL, 0, NULL, NULL, 0, NULL, 0, 0, NULL) == LEPP_ERR_NULL_ARGUMENT);
        assert_message_has(NULL, "out is NULL");
        assert(lepp_mesh_from_pslg(NULL, 4, NULL, 0, NULL, NULL, 0, NULL, 0, 0, &out) == LEPP_ERR_NULL_ARGUMENT);
        assert_message_has(NULL, "xy is NULL but 8 entries were announced");
        assert(lepp_mesh_from_pslg(SQ_XY, 4, NULL, 2, NULL, NULL, 0, NULL, 0, 0, &out) == LEPP_ERR_NULL_ARGUMENT);
        assert(lepp_mesh_from_pslg(SQ_XY, 4, NULL, 0, NULL, NULL, 1, NULL, 0, 0, &out) == LEPP_ERR_NULL_ARGUMENT);
        assert(lepp_mesh_from_pslg(SQ_XY, 4, NULL, 0, NULL, NULL, 0, NULL, 1, 0, &out) == LEPP_ERR_NULL_ARGUMENT);
        assert_message_has(NULL, "regions is NULL but 4 entries");
        assert(out == NULL);
        /* With no segments, the convex hull is meshed; NULL markers are all 0. */
        CHECK_OK(lepp_mesh_from_pslg(SQ_XY, 4, NULL, 0, NULL, NULL, 0, NULL, 0, 0, &out));
        assert_conforming_unit_square(out);
        lepp_mesh_free(out);
    }
}

static void bad_params_change_nothing(void) {
    LeppMesh *m = square_with_hole(1);
    Snapshot before;
    LeppQualityParams p;
    LeppQualityStats st;
    lepp_index_t one = 1;
    CHECK_OK(lepp_mesh_mark(m, &one, 1)); /* a pending mark must survive the failed calls */
    before = snapshot(m);

#define EXPECT_BAD(field, value, part)                                                  \
    do {                                                                                \
        p = params_at(25);                                                              \
        p.field = value;                                                                \
        st.size = sizeof st;                                                            \
        assert(lepp_mesh_refine_quality(m, &p, &st) == LEPP_ERR_INVALID_ARGUMENT);      \
        assert_message_has(m, "lepp_mesh_refine_quality: ");                            \
        assert_message_has(m, part);                                                    \
        assert_unchanged(m, &before);                                                   \
    } while (0)

    EXPECT_BAD(min_angle_deg, 60, "parameter min_angle_deg = 60: expected 0 <= value < 60");
    EXPECT_BAD(min_angle_deg, -1, "min_angle_deg = -1");
    EXPECT_BAD(min_angle_deg, NAN, "min_angle_deg = NaN");
    EXPECT_BAD(max_area, NAN, "max_area = NaN");
    EXPECT_BAD(max_area, INFINITY, "max_area = inf");
    EXPECT_BAD(strategy, 7, "params->strategy = 7");
    EXPECT_BAD(constrained_first, 2, "params->constrained_first = 2: expected 0 or 1");
    EXPECT_BAD(min_edge_fraction, 1, "min_edge_fraction = 1");
    EXPECT_BAD(size, 0, "params->size is 0; set it to sizeof(LeppQualityParams)");
#undef EXPECT_BAD

    p = params_at(25);
    st.size = sizeof st - 1;
    assert(lepp_mesh_refine_quality(m, &p, &st) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(m, "stats->size is");
    assert(st.size == sizeof st - 1);
    assert_unchanged(m, &before);
    assert(lepp_mesh_refine_quality(NULL, &p, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert_message_has(NULL, "lepp_mesh_refine_quality: mesh is NULL");
    snapshot_free(&before);

    /* A good call drops the pending mark. */
    CHECK_OK(lepp_mesh_refine_quality(m, &p, NULL));
    assert(lepp_mesh_num_marked(m) == 0);
    lepp_mesh_free(m);
}

static void budget_stop_is_ok_with_complete_zero(void) {
    LeppMesh *m = square_with_hole(0);
    LeppQualityParams p = params_at(30);
    LeppQualityStats st;
    size_t nv0 = lepp_mesh_num_vertices(m);
    p.max_new_vertices = 5;
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine_quality(m, &p, &st));
    assert(st.complete == 0 && st.budget_exhausted == 1 && st.bad_left > 0);
    assert(st.new_vertices == 5 && lepp_mesh_num_vertices(m) == nv0 + 5);
    assert(st.min_angle_deg < 30);
    assert_pslg_mesh(m, 0);
    /* Carrying on with a fresh budget finishes the job. */
    p.max_new_vertices = 0;
    CHECK_OK(lepp_mesh_refine_quality(m, &p, &st));
    assert(st.complete == 1 && st.budget_exhausted == 0 && min_angle(m) >= 30 - 1e-9);
    assert_pslg_mesh(m, 1);
    lepp_mesh_free(m);
}

static void lepp_bisection_afterwards(void) {
    LeppMesh *m = square_with_hole(1);
    LeppQualityParams p = params_at(30);
    LeppRefineStats rs;
    size_t nt;
    double before;
    CHECK_OK(lepp_mesh_refine_quality(m, &p, NULL));
    before = min_angle(m);
    nt = lepp_mesh_num_triangles(m);
    CHECK_OK(lepp_mesh_mark_near(m, 0.3, 0.3, 0.5));
    CHECK_OK(lepp_mesh_mark_area_above(m, 0.3));
    rs.size = sizeof rs;
    CHECK_OK(lepp_mesh_refine(m, &rs));
    assert(rs.complete == 1 && rs.bisections > 0 && lepp_mesh_num_triangles(m) == nt + rs.bisections);
    assert(fabs(rs.before.min_angle - before) < 1e-9 && rs.after.min_angle >= before / 2);
    assert_pslg_mesh(m, 1);
    CHECK_OK(lepp_mesh_mark_all(m));
    CHECK_OK(lepp_mesh_refine(m, NULL));
    assert_pslg_mesh(m, 1);
    /* And Lepp-Delaunay once more on the bisected mesh. */
    CHECK_OK(lepp_mesh_refine_quality(m, &p, NULL));
    assert(min_angle(m) >= 30 - 1e-9);
    assert_pslg_mesh(m, 1);
    lepp_mesh_free(m);
}

/* A 4 x 4 grid of the unit square with left (1) and right (2) halves and
 * marker 5 on the bottom side: boundary, marker and region edges become
 * constrained, and are kept. */
static void refine_quality_on_a_mesh_from_triangles(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(4, base, 0);
        size_t nt = lepp_mesh_num_triangles(m), t;
        int32_t *tm = (int32_t *)xmalloc(nt * sizeof(int32_t)), *em = (int32_t *)xmalloc(3 * nt * sizeof(int32_t));
        LeppQualityParams p = params_at(30);
        LeppQualityStats st;
        Snapshot s;
        int i;
        for (t = 0; t < nt; t++) tm[t] = (t % 8) < 4 ? 1 : 2; /* columns 0-1 left, 2-3 right */
        CHECK_OK(lepp_mesh_set_triangle_markers(m, tm, nt));
        s = snapshot(m);
        for (t = 0; t < nt; t++)
            for (i = 0; i < 3; i++) {
                const double *a = s.xy + 2 * (s.tri[3 * t + (size_t)(i + 1) % 3] - base);
                const double *b = s.xy + 2 * (s.tri[3 * t + (size_t)(i + 2) % 3] - base);
                em[3 * t + (size_t)i] = (a[1] == 0 && b[1] == 0) ? 5 : 0;
            }
        snapshot_free(&s);
        CHECK_OK(lepp_mesh_set_edge_markers(m, em, nt));
        p.max_area = 1.0 / 128;
        st.size = sizeof st;
        CHECK_OK(lepp_mesh_refine_quality(m, &p, &st));
        /* 16 boundary edges and 4 edges on x = 0.5 between the halves. */
        assert(st.newly_constrained_edges == 16 + 4);
        assert(st.complete == 1 && min_angle(m) >= 30 - 1e-9);
        assert_conforming_unit_square(m);
        s = snapshot(m);
        for (t = 0; t < s.nt; t++) {
            const lepp_index_t *v = s.tri + 3 * t;
            double cx = (s.xy[2 * (v[0] - base)] + s.xy[2 * (v[1] - base)] + s.xy[2 * (v[2] - base)]) / 3;
            assert(s.tmark[t] == (cx < 0.5 ? 1 : 2));
            assert(0.5 * orient(s.xy, v[0] - base, v[1] - base, v[2] - base) <= 1.0 / 128);
            for (i = 0; i < 3; i++) {
                const double *a = s.xy + 2 * (v[(i + 1) % 3] - base), *b = s.xy + 2 * (v[(i + 2) % 3] - base);
                assert(s.emark[3 * t + (size_t)i] == ((a[1] == 0 && b[1] == 0) ? 5 : 0));
            }
            assert(s.tparent[t] == (lepp_index_t)t + base); /* own parents after quality refinement */
        }
        snapshot_free(&s);
        free(tm);
        free(em);
        lepp_mesh_free(m);
    }
}

/* The criterion callback: a size function with user data (the region seen
 * and the calls made); triangles of region 8 must have edges below h. */
typedef struct {
    double h;
    long calls;
    int saw_region[9];
} SizeField;

static double longest_edge(const double *xy) {
    double l = 0;
    int i;
    for (i = 0; i < 3; i++) {
        const double *a = xy + 2 * i, *b = xy + 2 * ((i + 1) % 3);
        double d = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]));
        if (d > l) l = d;
    }
    return l;
}

static int too_big_in_region_8(const double *xy, int32_t region, void *user) {
    SizeField *f = (SizeField *)user;
    f->calls++;
    if (region >= 0 && region < 9) f->saw_region[region] = 1;
    return region == 8 && longest_edge(xy) > f->h;
}

static void caller_criterion_with_user_data(void) {
    LeppMesh *m = square_with_hole(0);
    LeppQualityParams p = params_at(25);
    LeppQualityStats st;
    SizeField f;
    size_t t, nt;
    double *xy;
    lepp_index_t *tri;
    int32_t *reg;
    memset(&f, 0, sizeof f);
    f.h = 0.1;
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine_quality_by(m, &p, too_big_in_region_8, &f, NULL, &st));
    assert(st.complete == 1 && f.calls > 0 && f.saw_region[7] && f.saw_region[8]);
    nt = lepp_mesh_num_triangles(m);
    xy = (double *)xmalloc(2 * lepp_mesh_num_vertices(m) * sizeof(double));
    tri = (lepp_index_t *)xmalloc(3 * nt * sizeof(lepp_index_t));
    reg = (int32_t *)xmalloc(nt * sizeof(int32_t));
    CHECK_OK(lepp_mesh_get_vertices(m, xy, lepp_mesh_num_vertices(m)));
    CHECK_OK(lepp_mesh_get_triangles(m, tri, nt));
    CHECK_OK(lepp_mesh_get_triangle_markers(m, reg, nt));
    for (t = 0; t < nt; t++) {
        double c[6];
        int k;
        for (k = 0; k < 3; k++) {
            c[2 * k] = xy[2 * tri[3 * t + k]];
            c[2 * k + 1] = xy[2 * tri[3 * t + k] + 1];
        }
        if (reg[t] == 8) assert(longest_edge(c) <= f.h);
    }
    assert(min_angle(m) >= 25 - 1e-9);
    assert_pslg_mesh(m, 1);
    free(xy);
    free(tri);
    free(reg);
    lepp_mesh_free(m);
}

/* A criterion that never says "enough" ends on the vertex budget; a NULL
 * criterion is the plain call. */
static int always(const double *xy, int32_t region, void *user) {
    (void)xy;
    (void)region;
    (void)user;
    return 1;
}

static void endless_criterion_ends_on_the_budget(void) {
    LeppMesh *m = square_with_hole(1);
    LeppQualityParams p = params_at(20);
    LeppQualityStats st;
    LeppBudget b = {.size = sizeof b};
    size_t nv0 = lepp_mesh_num_vertices(m);
    b.max_vertices = nv0 + 300;
    st.size = sizeof st;
    CHECK_OK(lepp_mesh_refine_quality_by(m, &p, always, NULL, &b, &st));
    assert(st.stop == LEPP_STOP_SIZE_LIMIT && lepp_mesh_num_vertices(m) == nv0 + 300);
    CHECK_OK(lepp_mesh_verify(m));
    CHECK_OK(lepp_mesh_refine_quality_by(m, &p, NULL, NULL, NULL, &st));
    assert(st.stop == LEPP_STOP_FINISHED);
    lepp_mesh_free(m);
}

static void status_strings_of_the_new_codes(void) {
    assert(strcmp(lepp_status_str(LEPP_ERR_DUPLICATE_POINT), "two PSLG points have the same coordinates") == 0);
    assert(strcmp(lepp_status_str(LEPP_ERR_SEED_ON_BOUNDARY), "unknown status") != 0);
    assert(LEPP_ERR_DUPLICATE_POINT == 17 && LEPP_ERR_SEED_ON_BOUNDARY == 25);
}

/* Total area and the total length of the edges carrying `marker`. */
static void area_and_marked_length(const LeppMesh *m, int32_t marker, double *area, double *length) {
    size_t nv = lepp_mesh_num_vertices(m), nt = lepp_mesh_num_triangles(m), t;
    double *xy = (double *)xmalloc(2 * nv * sizeof(double));
    lepp_index_t *tri = (lepp_index_t *)xmalloc(3 * nt * sizeof(lepp_index_t));
    lepp_index_t *nbr = (lepp_index_t *)xmalloc(3 * nt * sizeof(lepp_index_t));
    int32_t *em = (int32_t *)xmalloc(3 * nt * sizeof(int32_t));
    int i;
    CHECK_OK(lepp_mesh_get_vertices(m, xy, nv));
    CHECK_OK(lepp_mesh_get_triangles(m, tri, nt));
    CHECK_OK(lepp_mesh_get_neighbors(m, nbr, nt));
    CHECK_OK(lepp_mesh_get_edge_markers(m, em, nt));
    *area = *length = 0;
    for (t = 0; t < nt; t++) {
        const double *a = &xy[2 * tri[3 * t]], *b = &xy[2 * tri[3 * t + 1]], *c = &xy[2 * tri[3 * t + 2]];
        *area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        for (i = 0; i < 3; i++) {
            /* Interior edges are seen from both sides: count them once. */
            const double *p = &xy[2 * tri[3 * t + (i + 1) % 3]], *q = &xy[2 * tri[3 * t + (i + 2) % 3]];
            if (em[3 * t + i] == marker && (nbr[3 * t + i] == -1 || (size_t)nbr[3 * t + i] > t))
                *length += hypot(q[0] - p[0], q[1] - p[1]);
        }
    }
    free(xy), free(tri), free(nbr), free(em);
}

/* LEPP_PSLG_CONVEX_HULL (Triangle's -c): the hull is meshed, segments inside
 * it are constraints with their markers; unknown flag bits are refused. */
static void convex_hull_flag(void) {
    /* An L-shape: without the flag its area is 3, with it the hull's 3.5. */
    const double l_xy[12] = {0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2};
    const lepp_index_t l_seg[12] = {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0};
    const int32_t l_mark[6] = {5, 5, 5, 5, 5, 5};
    /* Four corners and one open segment: no enclosed domain without the flag. */
    const double open_xy[12] = {0, 0, 1, 0, 1, 1, 0, 1, 0.2, 0.5, 0.8, 0.5};
    const lepp_index_t open_seg[2] = {4, 5};
    const int32_t open_mark[1] = {7};
    LeppMesh *m = NULL, *sentinel = (LeppMesh *)(void *)&tests_passed, *out = sentinel;
    LeppQualityParams p;
    double area, length;

    CHECK_OK(lepp_mesh_from_pslg_with_flags(l_xy, 6, l_seg, 6, l_mark, NULL, 0, NULL, 0, 0, 0, &m));
    area_and_marked_length(m, 5, &area, &length);
    assert(area == 3.0 && length == 8.0);
    lepp_mesh_free(m);
    CHECK_OK(lepp_mesh_from_pslg_with_flags(l_xy, 6, l_seg, 6, l_mark, NULL, 0, NULL, 0, 0, LEPP_PSLG_CONVEX_HULL, &m));
    area_and_marked_length(m, 5, &area, &length);
    assert(area == 3.5 && length == 8.0);
    lepp_quality_params_default(&p);
    p.min_angle_deg = 30;
    CHECK_OK(lepp_mesh_refine_quality(m, &p, NULL));
    CHECK_OK(lepp_mesh_verify(m));
    area_and_marked_length(m, 5, &area, &length);
    assert(fabs(area - 3.5) < 1e-12 && fabs(length - 8.0) < 1e-12);
    assert(min_angle(m) >= 30.0);
    lepp_mesh_free(m);

    assert(lepp_mesh_from_pslg(open_xy, 6, open_seg, 1, open_mark, NULL, 0, NULL, 0, 0, &out) ==
           LEPP_ERR_UNBOUNDED_DOMAIN);
    assert(out == sentinel);
    CHECK_OK(lepp_mesh_from_pslg_with_flags(open_xy, 6, open_seg, 1, open_mark, NULL, 0, NULL, 0, 0,
                                            LEPP_PSLG_CONVEX_HULL, &m));
    area_and_marked_length(m, 7, &area, &length);
    assert(area == 1.0 && fabs(length - 0.6) < 1e-15);
    lepp_mesh_free(m);

    /* Flags of a newer library are refused, not ignored (0x2 is known since 0.4.0). */
    assert(lepp_mesh_from_pslg_with_flags(open_xy, 6, open_seg, 1, NULL, NULL, 0, NULL, 0, 0, 5u, &out) ==
           LEPP_ERR_INVALID_ARGUMENT);
    assert(out == sentinel);
    assert_message_has(NULL, "lepp_mesh_from_pslg_with_flags: flags = 0x5: unknown bits 0x4");
    assert(lepp_mesh_from_pslg_with_flags(open_xy, 6, open_seg, 1, NULL, NULL, 0, NULL, 0, 0, 1u, NULL) ==
           LEPP_ERR_NULL_ARGUMENT);
}

int main(void) {
    RUN(defaults);
    RUN(cdt_of_a_square_with_a_hole);
    RUN(refine_quality_at_30_degrees);
    RUN(every_strategy_completes);
    RUN(null_params_and_stats_are_defaults);
    RUN(every_pslg_fault_has_its_status_and_message);
    RUN(bad_params_change_nothing);
    RUN(budget_stop_is_ok_with_complete_zero);
    RUN(lepp_bisection_afterwards);
    RUN(refine_quality_on_a_mesh_from_triangles);
    RUN(caller_criterion_with_user_data);
    RUN(endless_criterion_ends_on_the_budget);
    RUN(status_strings_of_the_new_codes);
    RUN(convex_hull_flag);
    printf("c pslg: %d passed, 0 failed\n", tests_passed);
    return 0;
}
