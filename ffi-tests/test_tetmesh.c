/*
 * The tetrahedral mesh through the C API (LeppTetMesh): a Kuhn cube and a
 * jittered one refined in rounds, checked by a conformity test written here
 * from scratch (every face of at most two tetrahedra, neighbours symmetric
 * across the same three vertices, positive volume, volume kept), every
 * marked tetrahedron bisected, identical arrays for shuffled marks, both
 * index bases, parents and P1 data, markers inherited, budgets, the stats
 * size protocol; and every bad input with its status, its message and an
 * unchanged mesh, a handle of the other kind refused. Built with -std=c11
 * -Wall -Wextra -Wpedantic -Werror.
 */
#include "common.h"

static const char *tet_error(const LeppTetMesh *m) {
    static char buf[512];
    lepp_tetmesh_last_error(m, buf, sizeof buf);
    return buf;
}

static void expect_message(const LeppTetMesh *m, const char *part) {
    const char *msg = tet_error(m);
    if (strstr(msg, part) == NULL) {
        fprintf(stderr, "message \"%s\" does not contain \"%s\"\n", msg, part);
        assert(0 && "message lacks the expected text");
    }
}

/* The unit cube in n^3 cells of 6 Kuhn tetrahedra; interior points moved by
 * dyadic amounts when `jitter`, so midpoints stay exact. */
static LeppTetMesh *kuhn(int n, int base, int jitter) {
    static const int K[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
    size_t nv = (size_t)((n + 1) * (n + 1) * (n + 1)), nt = (size_t)(6 * n * n * n), t = 0;
    double *xyz = (double *)xmalloc(3 * nv * sizeof(double));
    lepp_index_t *tet = (lepp_index_t *)xmalloc(4 * nt * sizeof(lepp_index_t));
    uint32_t state = 7;
    int i, j, k, c, q;
    LeppTetMesh *m = NULL;
    for (i = 0; i <= n; i++)
        for (j = 0; j <= n; j++)
            for (k = 0; k <= n; k++) {
                size_t v = (size_t)((i * (n + 1) + j) * (n + 1) + k);
                int inner = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n;
                int ijk[3] = {i, j, k};
                for (c = 0; c < 3; c++) {
                    double d = 0;
                    if (jitter && inner) {
                        state = state * 1664525u + 1013904223u;
                        d = (double)((int)(state >> 28) - 8) / 64.0;
                    }
                    xyz[3 * v + (size_t)c] = ((double)ijk[c] + d) / n;
                }
            }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            for (k = 0; k < n; k++)
                for (q = 0; q < 6; q++, t++)
                    for (c = 0; c < 4; c++) {
                        int corner = K[q][c];
                        int v = ((i + (corner >> 2)) * (n + 1) + j + ((corner >> 1) & 1)) * (n + 1) + k + (corner & 1);
                        tet[4 * t + (size_t)c] = v + base;
                    }
    CHECK_OK(lepp_tetmesh_from_tetrahedra(xyz, nv, tet, nt, base, &m));
    free(xyz);
    free(tet);
    return m;
}

typedef struct {
    size_t nv, nt;
    double *xyz;
    lepp_index_t *tet, *nbr, *parent, *vparent;
} Tets;

static Tets read_tets(const LeppTetMesh *m) {
    Tets s;
    s.nv = lepp_tetmesh_num_vertices(m);
    s.nt = lepp_tetmesh_num_tetrahedra(m);
    s.xyz = (double *)xmalloc(3 * s.nv * sizeof(double));
    s.tet = (lepp_index_t *)xmalloc(4 * s.nt * sizeof(lepp_index_t));
    s.nbr = (lepp_index_t *)xmalloc(4 * s.nt * sizeof(lepp_index_t));
    s.parent = (lepp_index_t *)xmalloc(s.nt * sizeof(lepp_index_t));
    s.vparent = (lepp_index_t *)xmalloc(2 * s.nv * sizeof(lepp_index_t));
    CHECK_OK(lepp_tetmesh_get_vertices(m, s.xyz, s.nv));
    CHECK_OK(lepp_tetmesh_get_tetrahedra(m, s.tet, s.nt));
    CHECK_OK(lepp_tetmesh_get_neighbors(m, s.nbr, s.nt));
    CHECK_OK(lepp_tetmesh_get_tetrahedron_parents(m, s.parent, s.nt));
    CHECK_OK(lepp_tetmesh_get_vertex_parents(m, s.vparent, s.nv));
    return s;
}

static void free_tets(Tets *s) {
    free(s->xyz);
    free(s->tet);
    free(s->nbr);
    free(s->parent);
    free(s->vparent);
}

static int same_tets(const Tets *a, const Tets *b) {
    return a->nv == b->nv && a->nt == b->nt && memcmp(a->xyz, b->xyz, 3 * a->nv * sizeof(double)) == 0 &&
           memcmp(a->tet, b->tet, 4 * a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->nbr, b->nbr, 4 * a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->parent, b->parent, a->nt * sizeof(lepp_index_t)) == 0 &&
           memcmp(a->vparent, b->vparent, 2 * a->nv * sizeof(lepp_index_t)) == 0;
}

static double volume6(const Tets *s, size_t t, int base) {
    const double *p[4];
    double u[3], v[3], w[3];
    int c;
    for (c = 0; c < 4; c++) p[c] = s->xyz + 3 * (size_t)(s->tet[4 * t + (size_t)c] - base);
    for (c = 0; c < 3; c++) {
        u[c] = p[1][c] - p[0][c];
        v[c] = p[2][c] - p[0][c];
        w[c] = p[3][c] - p[0][c];
    }
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}

static int has(const lepp_index_t *t, lepp_index_t v) {
    return t[0] == v || t[1] == v || t[2] == v || t[3] == v;
}

/* Conformity from scratch: the neighbour across face i holds the three
 * other corners and links back; volumes positive and summing to `volume`. */
static void check_conforming(const LeppTetMesh *m, double volume) {
    Tets s = read_tets(m);
    int base = lepp_tetmesh_index_base(m);
    double total = 0;
    size_t t;
    int i, c, back;
    for (t = 0; t < s.nt; t++) {
        double v = volume6(&s, t, base);
        assert(v > 0);
        total += v / 6;
        for (i = 0; i < 4; i++) {
            lepp_index_t u = s.nbr[4 * t + (size_t)i];
            const lepp_index_t *o;
            if (u == -1) continue;
            o = s.tet + 4 * (size_t)(u - base);
            for (c = 0; c < 4; c++)
                if (c != i) assert(has(o, s.tet[4 * t + (size_t)c]));
            assert(!has(o, s.tet[4 * t + (size_t)i]));
            back = 0;
            for (c = 0; c < 4; c++) back += s.nbr[4 * (size_t)(u - base) + (size_t)c] == (lepp_index_t)t + base;
            assert(back == 1);
        }
    }
    assert(fabs(total - volume) < 1e-12);
    CHECK_OK(lepp_tetmesh_verify(m));
    free_tets(&s);
}

static void refine_in_rounds_conforms(void) {
    int base, jitter;
    for (base = 0; base <= 1; base++)
        for (jitter = 0; jitter <= 1; jitter++) {
            LeppTetMesh *m = kuhn(3, base, jitter);
            size_t round;
            for (round = 0; round < 5; round++) {
                Tets before = read_tets(m);
                lepp_index_t marks[3];
                LeppTetRefineStats st;
                Tets after;
                size_t k;
                marks[0] = base;
                marks[1] = (lepp_index_t)(before.nt / 2) + base;
                marks[2] = (lepp_index_t)(before.nt - 1) + base;
                CHECK_OK(lepp_tetmesh_mark(m, marks, 3));
                assert(lepp_tetmesh_num_marked(m) == 3);
                memset(&st, 0, sizeof st);
                st.size = sizeof st;
                CHECK_OK(lepp_tetmesh_refine(m, &st));
                assert(st.size == sizeof st && st.complete == 1 && st.targets == 3 && st.stop == LEPP_STOP_FINISHED);
                assert(st.bisections == lepp_tetmesh_num_tetrahedra(m) - before.nt);
                assert(st.min_dihedral_after > 0 && st.min_dihedral_before > 0);
                /* Kuhn tetrahedra are self-similar: 45 degrees, to rounding. */
                if (!jitter) assert(fabs(st.min_dihedral_after - 45.0) < 1e-9 && fabs(st.min_dihedral_before - 45.0) < 1e-9);
                check_conforming(m, 1.0);
                after = read_tets(m);
                for (k = 0; k < 3; k++)
                    assert(memcmp(after.tet + 4 * (size_t)(marks[k] - base), before.tet + 4 * (size_t)(marks[k] - base),
                                  4 * sizeof(lepp_index_t)) != 0);
                for (k = before.nv; k < after.nv; k++) {
                    lepp_index_t a = after.vparent[2 * k] - base, b = after.vparent[2 * k + 1] - base;
                    int c;
                    assert(a < b && (size_t)b < k);
                    for (c = 0; c < 3; c++)
                        assert(after.xyz[3 * k + (size_t)c] == 0.5 * (after.xyz[3 * (size_t)a + (size_t)c] + after.xyz[3 * (size_t)b + (size_t)c]));
                }
                free_tets(&before);
                free_tets(&after);
            }
            lepp_tetmesh_free(m);
        }
}

static void shuffled_marks_give_identical_arrays(void) {
    LeppTetMesh *a = kuhn(2, 0, 1), *b = NULL;
    lepp_index_t fwd[] = {1, 5, 9, 17, 33, 40}, rev[] = {40, 33, 17, 9, 5, 1, 9, 9};
    Tets x, y;
    CHECK_OK(lepp_tetmesh_clone(a, &b));
    CHECK_OK(lepp_tetmesh_mark(a, fwd, 6));
    CHECK_OK(lepp_tetmesh_mark(b, rev, 8));
    CHECK_OK(lepp_tetmesh_refine(a, NULL));
    CHECK_OK(lepp_tetmesh_refine(b, NULL));
    x = read_tets(a);
    y = read_tets(b);
    assert(same_tets(&x, &y));
    free_tets(&x);
    free_tets(&y);
    lepp_tetmesh_free(a);
    lepp_tetmesh_free(b);
}

static int pick_low(const double *xyz, lepp_index_t t, void *user) {
    (void)t;
    (void)user;
    return xyz[2] + xyz[5] + xyz[8] + xyz[11] < 1.0;
}

static void marks_by_callback_near_volume_and_p1(void) {
    LeppTetMesh *m = kuhn(2, 1, 0);
    size_t nv = lepp_tetmesh_num_vertices(m), v;
    double *u = (double *)xmalloc(nv * sizeof(double)), *out, *xyz;
    Tets s = read_tets(m);
    for (v = 0; v < nv; v++) u[v] = 1 + 2 * s.xyz[3 * v] - s.xyz[3 * v + 1] + 4 * s.xyz[3 * v + 2];
    CHECK_OK(lepp_tetmesh_mark_by(m, pick_low, NULL));
    assert(lepp_tetmesh_num_marked(m) > 0);
    CHECK_OK(lepp_tetmesh_mark_near(m, 0.5, 0.5, 0.5, 0.0));
    CHECK_OK(lepp_tetmesh_mark_volume_above(m, 1.0 / 48 - 1e-9));
    assert(lepp_tetmesh_num_marked(m) == lepp_tetmesh_num_tetrahedra(m));
    CHECK_OK(lepp_tetmesh_clear_marks(m));
    assert(lepp_tetmesh_num_marked(m) == 0);
    {
        /* Quality: Kuhn tetrahedra, 45 degrees; by quality marks nothing
         * below 44 and everything below 46. */
        LeppTetQuality q;
        double *a = (double *)xmalloc(lepp_tetmesh_num_tetrahedra(m) * sizeof(double));
        size_t t;
        memset(&q, 0, sizeof q);
        q.size = sizeof q;
        CHECK_OK(lepp_tetmesh_quality(m, &q));
        assert(q.size == sizeof q && q.num_tetrahedra == lepp_tetmesh_num_tetrahedra(m));
        assert(fabs(q.min_dihedral.min - 45) < 1e-9 && fabs(q.max_dihedral.max - 90) < 1e-9);
        assert(fabs(q.total_volume - 1) < 1e-12 && q.volume.min > 0);
        CHECK_OK(lepp_tetmesh_get_min_dihedral_angles(m, a, lepp_tetmesh_num_tetrahedra(m)));
        for (t = 0; t < lepp_tetmesh_num_tetrahedra(m); t++) assert(fabs(a[t] - 45) < 1e-9);
        free(a);
        CHECK_OK(lepp_tetmesh_mark_min_dihedral_below(m, 44));
        assert(lepp_tetmesh_num_marked(m) == 0);
        CHECK_OK(lepp_tetmesh_mark_min_dihedral_below(m, 46));
        assert(lepp_tetmesh_num_marked(m) == lepp_tetmesh_num_tetrahedra(m));
        assert(lepp_tetmesh_mark_min_dihedral_below(m, NAN) == LEPP_ERR_INVALID_ARGUMENT);
        q.size = 1;
        assert(lepp_tetmesh_quality(m, &q) == LEPP_ERR_INVALID_ARGUMENT);
        CHECK_OK(lepp_tetmesh_clear_marks(m));
    }
    CHECK_OK(lepp_tetmesh_mark_near(m, 0.5, 0.5, 0.5, 0.0));
    CHECK_OK(lepp_tetmesh_refine(m, NULL));
    out = (double *)xmalloc(lepp_tetmesh_num_vertices(m) * sizeof(double));
    CHECK_OK(lepp_tetmesh_interpolate(m, u, nv, 1, out, lepp_tetmesh_num_vertices(m)));
    xyz = (double *)xmalloc(3 * lepp_tetmesh_num_vertices(m) * sizeof(double));
    CHECK_OK(lepp_tetmesh_get_vertices(m, xyz, lepp_tetmesh_num_vertices(m)));
    for (v = 0; v < lepp_tetmesh_num_vertices(m); v++)
        assert(fabs(out[v] - (1 + 2 * xyz[3 * v] - xyz[3 * v + 1] + 4 * xyz[3 * v + 2])) < 1e-12);
    assert(lepp_tetmesh_interpolate(m, u, nv + 1, 1, out, lepp_tetmesh_num_vertices(m)) == LEPP_ERR_INVALID_ARGUMENT);
    expect_message(m, "num_previous");
    free(u);
    free(out);
    free(xyz);
    free_tets(&s);
    lepp_tetmesh_free(m);
}

static void markers_are_inherited(void) {
    LeppTetMesh *m = kuhn(2, 0, 1);
    Tets s = read_tets(m);
    int32_t *fm = (int32_t *)xmalloc(4 * s.nt * sizeof(int32_t)), *rg = (int32_t *)xmalloc(s.nt * sizeof(int32_t));
    int32_t *fm2, *rg2;
    Tets r;
    size_t t;
    int i;
    for (t = 0; t < s.nt; t++) {
        rg[t] = 1 + (int32_t)(t % 4);
        for (i = 0; i < 4; i++) fm[4 * t + (size_t)i] = s.nbr[4 * t + (size_t)i] == -1 ? 5 : 0;
    }
    CHECK_OK(lepp_tetmesh_set_regions(m, rg, s.nt));
    CHECK_OK(lepp_tetmesh_set_face_markers(m, fm, s.nt));
    CHECK_OK(lepp_tetmesh_mark_all(m));
    CHECK_OK(lepp_tetmesh_refine(m, NULL));
    r = read_tets(m);
    fm2 = (int32_t *)xmalloc(4 * r.nt * sizeof(int32_t));
    rg2 = (int32_t *)xmalloc(r.nt * sizeof(int32_t));
    CHECK_OK(lepp_tetmesh_get_regions(m, rg2, r.nt));
    CHECK_OK(lepp_tetmesh_get_face_markers(m, fm2, r.nt));
    for (t = 0; t < r.nt; t++) {
        assert(rg2[t] == rg[r.parent[t]]);
        for (i = 0; i < 4; i++) assert((fm2[4 * t + (size_t)i] == 5) == (r.nbr[4 * t + (size_t)i] == -1));
    }
    free(fm);
    free(rg);
    free(fm2);
    free(rg2);
    free_tets(&s);
    free_tets(&r);
    lepp_tetmesh_free(m);
}

static void budget_stops_and_resumes(void) {
    LeppTetMesh *m = kuhn(2, 0, 1), *whole = NULL;
    LeppBudget b;
    LeppTetRefineStats st;
    Tets x, y;
    CHECK_OK(lepp_tetmesh_clone(m, &whole));
    CHECK_OK(lepp_tetmesh_mark_all(whole));
    CHECK_OK(lepp_tetmesh_refine(whole, NULL));
    CHECK_OK(lepp_tetmesh_mark_all(m));
    memset(&b, 0, sizeof b);
    b.size = sizeof b;
    b.max_triangles = lepp_tetmesh_num_tetrahedra(m) + 10;
    memset(&st, 0, sizeof st);
    st.size = sizeof st;
    CHECK_OK(lepp_tetmesh_refine_with_budget(m, &b, &st));
    assert(st.complete == 0 && st.stop == LEPP_STOP_SIZE_LIMIT && lepp_tetmesh_num_marked(m) > 0);
    assert(lepp_tetmesh_num_tetrahedra(m) <= 58);
    check_conforming(m, 1.0);
    CHECK_OK(lepp_tetmesh_refine(m, NULL));
    x = read_tets(m);
    y = read_tets(whole);
    assert(x.nt == y.nt && x.nv == y.nv);
    free_tets(&x);
    free_tets(&y);
    lepp_tetmesh_free(m);
    lepp_tetmesh_free(whole);
}

static void bad_input_changes_nothing(void) {
    double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
    lepp_index_t bad_index[] = {0, 1, 2, 7}, repeated[] = {0, 1, 1, 3}, flat[] = {0, 1, 2, 0};
    lepp_index_t inverted[] = {0, 1, 3, 2, 1, 2, 3, 4}, got[2];
    LeppTetMesh *m = NULL, *k;
    LeppMesh *tri = NULL;
    double tri_xy[] = {0, 0, 1, 0, 0, 1};
    lepp_index_t one_tri[] = {0, 1, 2}, marks[] = {0, 5};
    Tets before, after;
    LeppTetRefineStats small;
    assert(lepp_tetmesh_from_tetrahedra(xyz, 5, bad_index, 1, 0, &m) == LEPP_ERR_INDEX_OUT_OF_RANGE && m == NULL);
    expect_message(NULL, "tetrahedron 0, corner 3: vertex index 7 out of range");
    assert(lepp_tetmesh_from_tetrahedra(xyz, 5, bad_index, 1, 1, &m) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    expect_message(NULL, "tetrahedron 1, corner 1: vertex index 0 out of range");
    assert(lepp_tetmesh_from_tetrahedra(xyz, 5, repeated, 1, 0, &m) == LEPP_ERR_REPEATED_VERTEX);
    expect_message(NULL, "uses vertex 1 twice");
    assert(lepp_tetmesh_from_tetrahedra(xyz, 5, flat, 1, 0, &m) == LEPP_ERR_REPEATED_VERTEX);
    assert(lepp_tetmesh_from_tetrahedra(xyz, 5, bad_index, 1, 2, &m) == LEPP_ERR_BAD_INDEX_BASE);
    assert(lepp_tetmesh_from_tetrahedra(NULL, 5, bad_index, 1, 0, &m) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_tetmesh_from_tetrahedra(xyz, 5, bad_index, 1, 0, NULL) == LEPP_ERR_NULL_ARGUMENT);
    xyz[4] = NAN;
    assert(lepp_tetmesh_from_tetrahedra(xyz, 5, inverted, 2, 0, &m) == LEPP_ERR_NON_FINITE);
    expect_message(NULL, "vertex 1: coordinate y");
    xyz[4] = 0;
    CHECK_OK(lepp_tetmesh_from_tetrahedra(xyz, 5, inverted, 2, 0, &m));
    assert(lepp_tetmesh_num_reoriented_input(m) == 1);
    CHECK_OK(lepp_tetmesh_get_reoriented_input(m, got, 2));
    assert(got[0] == 0);
    before = read_tets(m);
    assert(lepp_tetmesh_mark(m, marks, 2) == LEPP_ERR_INDEX_OUT_OF_RANGE);
    expect_message(m, "entry 1: tetrahedron index 5 out of range (mesh has 2 tetrahedra)");
    assert(lepp_tetmesh_num_marked(m) == 0);
    assert(lepp_tetmesh_mark(m, NULL, 2) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_tetmesh_mark_near(m, NAN, 0, 0, 1) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_tetmesh_mark_volume_above(m, NAN) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_tetmesh_mark_by(m, NULL, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_tetmesh_get_tetrahedra(m, got, 1) == LEPP_ERR_BUFFER_TOO_SMALL);
    expect_message(m, "capacity 1 is less than the 2 tetrahedra");
    CHECK_OK(lepp_tetmesh_mark_all(m));
    memset(&small, 0, sizeof small);
    small.size = 3;
    assert(lepp_tetmesh_refine(m, &small) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_tetmesh_num_marked(m) == 2);
    CHECK_OK(lepp_tetmesh_clear_marks(m));
    after = read_tets(m);
    assert(same_tets(&before, &after));
    /* A triangle handle is no tetrahedral one, and the other way round. */
    CHECK_OK(lepp_mesh_from_triangles(tri_xy, 3, one_tri, 1, 0, &tri));
    k = (LeppTetMesh *)(void *)tri;
    assert(lepp_tetmesh_mark_all(k) == LEPP_ERR_INVALID_ARGUMENT);
    expect_message(NULL, "is not a lepp tetrahedral mesh handle (a triangle mesh handle");
    assert(lepp_tetmesh_num_tetrahedra(k) == 0);
    lepp_tetmesh_free(k); /* refused: frees nothing */
    assert(lepp_mesh_num_triangles(tri) == 1);
    assert(lepp_mesh_mark_all((LeppMesh *)(void *)m) == LEPP_ERR_INVALID_ARGUMENT);
    expect_message(NULL, "a tetrahedral mesh handle, for the lepp_tetmesh_* functions");
    lepp_mesh_free(tri);
    assert(lepp_tetmesh_num_vertices(NULL) == 0 && lepp_tetmesh_index_base(NULL) == -1);
    assert(lepp_tetmesh_verify(NULL) == LEPP_ERR_NULL_ARGUMENT);
    free_tets(&before);
    free_tets(&after);
    lepp_tetmesh_free(m);
    lepp_tetmesh_free(NULL);
}

static void write_and_read_back(void) {
    static const char *names[] = {"tetmesh_rt.vtu", "tetmesh_rt.vtk", "tetmesh_rt.msh", "tetmesh_rt.node"};
    LeppTetMesh *m = kuhn(2, 1, 1), *back = NULL;
    LeppMesh *tri = NULL;
    double tri_xy[] = {0, 0, 1, 0, 0, 1};
    lepp_index_t one_tri[] = {0, 1, 2}, marks[] = {1, 7, 20};
    Tets a, b;
    size_t k;
    CHECK_OK(lepp_tetmesh_mark(m, marks, 3));
    CHECK_OK(lepp_tetmesh_refine(m, NULL));
    a = read_tets(m);
    for (k = 0; k < 4; k++) {
        CHECK_OK(lepp_tetmesh_write(m, names[k]));
        CHECK_OK(lepp_tetmesh_read(names[k], 1, &back));
        b = read_tets(back);
        assert(a.nv == b.nv && a.nt == b.nt);
        assert(memcmp(a.xyz, b.xyz, 3 * a.nv * sizeof(double)) == 0);
        assert(memcmp(a.tet, b.tet, 4 * a.nt * sizeof(lepp_index_t)) == 0);
        assert(memcmp(a.nbr, b.nbr, 4 * a.nt * sizeof(lepp_index_t)) == 0);
        free_tets(&b);
        lepp_tetmesh_free(back);
        back = NULL;
    }
    assert(lepp_tetmesh_write(m, "tetmesh_rt.stl") == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_tetmesh_read("no_such_file.vtu", 0, &back) == LEPP_ERR_IO && back == NULL);
    expect_message(NULL, "no_such_file.vtu");
    CHECK_OK(lepp_mesh_from_triangles(tri_xy, 3, one_tri, 1, 0, &tri));
    CHECK_OK(lepp_mesh_write(tri, "tetmesh_tri.vtu"));
    assert(lepp_tetmesh_read("tetmesh_tri.vtu", 0, &back) == LEPP_ERR_INVALID_ARGUMENT && back == NULL);
    expect_message(NULL, "triangle");
    lepp_mesh_free(tri);
    free_tets(&a);
    lepp_tetmesh_free(m);
}

int main(void) {
    RUN(refine_in_rounds_conforms);
    RUN(shuffled_marks_give_identical_arrays);
    RUN(marks_by_callback_near_volume_and_p1);
    RUN(markers_are_inherited);
    RUN(budget_stops_and_resumes);
    RUN(bad_input_changes_nothing);
    RUN(write_and_read_back);
    printf("tetmesh: %d passed, 0 failed\n", tests_passed);
    return 0;
}
