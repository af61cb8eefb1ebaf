/*
 * Partitioned refinement through the C API, without MPI: a mesh cut into
 * parts (lepp_mesh_extract_part), the parts marked by a rule on geometry,
 * refined by the shared-memory driver (lepp_parts_refine) and by rounds
 * written out by hand as an MPI code would (lepp_part_begin, _refine_round,
 * _get_outgoing, _accept, _end), then joined (lepp_mesh_merge_parts): the
 * union equals the serial refinement of the same marks (the same triangles
 * by exact coordinates, the same edge and triangle markers), in both index
 * bases and over several steps; the interfaces match on both sides; and
 * every bad input (ids, edges, ranks, messages, a refine of a part alone)
 * gets its status, a message naming the culprit, and changes nothing.
 * Built with -std=c11 -Wall -Wextra -Wpedantic -Werror.
 */
#include "common.h"

/* One triangle as coordinates from its smallest corner, its three edge
 * markers in that rotation, and its region: sortable as a block of bytes
 * after the doubles are turned into ordered integers. */
typedef struct {
    double xy[6];
    int32_t mk[3];
    int32_t region;
} Canon;

static int cmp_canon(const void *pa, const void *pb) {
    const Canon *a = (const Canon *)pa, *b = (const Canon *)pb;
    int k;
    for (k = 0; k < 6; k++) {
        if (a->xy[k] != b->xy[k]) return a->xy[k] < b->xy[k] ? -1 : 1;
    }
    for (k = 0; k < 3; k++) {
        if (a->mk[k] != b->mk[k]) return a->mk[k] < b->mk[k] ? -1 : 1;
    }
    return (a->region > b->region) - (a->region < b->region);
}

static Canon *canonical(const LeppMesh *m, size_t *n) {
    Snapshot s = snapshot(m);
    Canon *c = (Canon *)xmalloc(s.nt * sizeof(Canon));
    int base = lepp_mesh_index_base(m);
    size_t t;
    for (t = 0; t < s.nt; t++) {
        const double *p[3];
        int i, k = 0;
        for (i = 0; i < 3; i++) p[i] = &s.xy[2 * (size_t)(s.tri[3 * t + (size_t)i] - base)];
        for (i = 1; i < 3; i++) {
            if (p[i][0] < p[k][0] || (p[i][0] == p[k][0] && p[i][1] < p[k][1])) k = i;
        }
        for (i = 0; i < 3; i++) {
            int j = (i + k) % 3;
            c[t].xy[2 * i] = p[j][0];
            c[t].xy[2 * i + 1] = p[j][1];
            c[t].mk[i] = s.emark[3 * t + (size_t)j];
        }
        c[t].region = s.tmark[t];
    }
    qsort(c, s.nt, sizeof(Canon), cmp_canon);
    *n = s.nt;
    snapshot_free(&s);
    return c;
}

static void assert_same_mesh(const LeppMesh *a, const LeppMesh *b) {
    size_t na, nb, t;
    Canon *ca = canonical(a, &na), *cb = canonical(b, &nb);
    assert(na == nb);
    for (t = 0; t < na; t++) assert(cmp_canon(&ca[t], &cb[t]) == 0);
    assert(lepp_mesh_num_vertices(a) == lepp_mesh_num_vertices(b));
    free(ca);
    free(cb);
}

/* Boundary markers by side, some interior edges marked, two regions. */
static void set_markers(LeppMesh *m) {
    Snapshot s = snapshot(m);
    int32_t *em = (int32_t *)xmalloc(3 * s.nt * sizeof(int32_t));
    int32_t *tm = (int32_t *)xmalloc(s.nt * sizeof(int32_t));
    int base = lepp_mesh_index_base(m);
    size_t t;
    for (t = 0; t < s.nt; t++) {
        int i;
        const double *c = &s.xy[2 * (size_t)(s.tri[3 * t] - base)];
        for (i = 0; i < 3; i++) {
            lepp_index_t a = s.tri[3 * t + (size_t)(i + 1) % 3], b = s.tri[3 * t + (size_t)(i + 2) % 3];
            const double *pa = &s.xy[2 * (size_t)(a - base)], *pb = &s.xy[2 * (size_t)(b - base)];
            /* Markers by the edge's midpoint, so both sides agree. */
            double mx = 0.5 * (pa[0] + pb[0]), my = 0.5 * (pa[1] + pb[1]);
            em[3 * t + (size_t)i] = s.nbr[3 * t + (size_t)i] == -1 ? (mx < 1e-12 ? 1 : my < 1e-12 ? 2 : 3)
                                    : (mx + my > 0.9 && mx + my < 1.1) ? 9
                                                                       : 0;
        }
        tm[t] = c[0] < 0.5 ? 7 : 8;
    }
    CHECK_OK(lepp_mesh_set_edge_markers(m, em, s.nt));
    CHECK_OK(lepp_mesh_set_triangle_markers(m, tm, s.nt));
    free(em);
    free(tm);
    snapshot_free(&s);
}

/* Part of each triangle: vertical strips of the unit square by centroid
 * (the last `empty` ranks get nothing). */
static int32_t *strips(const LeppMesh *m, int parts, int empty) {
    Snapshot s = snapshot(m);
    int32_t *part_of = (int32_t *)xmalloc(s.nt * sizeof(int32_t));
    int base = lepp_mesh_index_base(m), used = parts - empty;
    size_t t;
    for (t = 0; t < s.nt; t++) {
        double x = 0.0;
        int i, k;
        for (i = 0; i < 3; i++) x += s.xy[2 * (size_t)(s.tri[3 * t + (size_t)i] - base)] / 3.0;
        k = (int)(x * used);
        part_of[t] = k < used ? k : used - 1;
    }
    snapshot_free(&s);
    return part_of;
}

/* Marks the triangles whose centroid `inside` accepts (with its `args`);
 * returns how many. */
static size_t mark_centroids(LeppMesh *m, int (*inside)(double x, double y, const double *args), const double *args) {
    Snapshot s = snapshot(m);
    lepp_index_t *list = (lepp_index_t *)xmalloc(s.nt * sizeof(lepp_index_t));
    int base = lepp_mesh_index_base(m);
    size_t t, n = 0;
    for (t = 0; t < s.nt; t++) {
        double x = 0.0, y = 0.0;
        int i;
        for (i = 0; i < 3; i++) {
            const double *p = &s.xy[2 * (size_t)(s.tri[3 * t + (size_t)i] - base)];
            x += p[0] / 3.0, y += p[1] / 3.0;
        }
        if (inside(x, y, args)) list[n++] = (lepp_index_t)t + base;
    }
    CHECK_OK(lepp_mesh_mark(m, list, n));
    free(list);
    snapshot_free(&s);
    return n;
}

static int in_box(double x, double y, const double *b) { return x >= b[0] && x <= b[1] && y >= b[2] && y <= b[3]; }

static int in_disc(double x, double y, const double *d) {
    return (x - d[0]) * (x - d[0]) + (y - d[1]) * (y - d[1]) < d[2] * d[2];
}

/* Marks the triangles whose centroid lies in the box [x0, x1] x [y0, y1]. */
static void mark_box(LeppMesh *m, double x0, double x1, double y0, double y1) {
    const double box[4] = {x0, x1, y0, y1};
    mark_centroids(m, in_box, box);
}

/* Marks the triangles whose centroid lies in the disc of radius r at (cx, cy). */
static size_t mark_disc(LeppMesh *m, double cx, double cy, double r) {
    const double disc[3] = {cx, cy, r};
    return mark_centroids(m, in_disc, disc);
}

static LeppMesh **cut(const LeppMesh *whole, const int32_t *part_of, int parts) {
    LeppMesh **p = (LeppMesh **)xmalloc((size_t)parts * sizeof(LeppMesh *));
    int r;
    for (r = 0; r < parts; r++) {
        int32_t rank = -2;
        CHECK_OK(lepp_mesh_extract_part(whole, part_of, lepp_mesh_num_triangles(whole), r, &p[r]));
        CHECK_OK(lepp_mesh_partition_rank(p[r], &rank));
        assert(rank == r);
    }
    return p;
}

static LeppMesh *merged(LeppMesh **parts, int n) {
    LeppMesh *m = NULL;
    CHECK_OK(lepp_mesh_merge_parts((const LeppMesh *const *)parts, (size_t)n, &m));
    CHECK_OK(lepp_mesh_verify(m));
    return m;
}

static int cmp_u64x4(const void *pa, const void *pb) {
    const uint64_t *a = (const uint64_t *)pa, *b = (const uint64_t *)pb;
    int k;
    for (k = 0; k < 4; k++) {
        if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
    }
    return 0;
}

/* Each shared edge, by its global ids, is listed by both parts it joins. */
static void assert_interfaces_match(LeppMesh **parts, int n) {
    size_t total = 0, k;
    uint64_t *keys = (uint64_t *)xmalloc(1);
    int r;
    for (r = 0; r < n; r++) {
        size_t ne, nv = lepp_mesh_num_vertices(parts[r]);
        uint64_t *ids = (uint64_t *)xmalloc(nv * sizeof(uint64_t));
        lepp_index_t *e;
        int32_t *rk;
        int base = lepp_mesh_index_base(parts[r]);
        CHECK_OK(lepp_mesh_verify(parts[r]));
        CHECK_OK(lepp_mesh_get_global_ids(parts[r], ids, nv));
        CHECK_OK(lepp_mesh_num_shared_edges(parts[r], &ne));
        e = (lepp_index_t *)xmalloc(2 * ne * sizeof(lepp_index_t));
        rk = (int32_t *)xmalloc(ne * sizeof(int32_t));
        CHECK_OK(lepp_mesh_get_shared_edges(parts[r], e, rk, ne));
        keys = (uint64_t *)realloc(keys, 4 * (total + ne) * sizeof(uint64_t) + 1);
        assert(keys != NULL);
        for (k = 0; k < ne; k++) {
            uint64_t a = ids[e[2 * k] - base], b = ids[e[2 * k + 1] - base];
            uint64_t lo = (uint64_t)(r < rk[k] ? r : rk[k]), hi = (uint64_t)(r < rk[k] ? rk[k] : r);
            assert(a < b);
            keys[4 * (total + k)] = a, keys[4 * (total + k) + 1] = b;
            keys[4 * (total + k) + 2] = lo, keys[4 * (total + k) + 3] = hi;
        }
        total += ne;
        free(ids), free(e), free(rk);
    }
    /* Sorted, every key appears exactly twice. */
    qsort(keys, total, 4 * sizeof(uint64_t), cmp_u64x4);
    assert(total % 2 == 0);
    for (k = 0; k < total; k += 2) {
        assert(memcmp(&keys[4 * k], &keys[4 * (k + 1)], 4 * sizeof(uint64_t)) == 0);
        assert(k + 2 >= total || memcmp(&keys[4 * k], &keys[4 * (k + 2)], 4 * sizeof(uint64_t)) != 0);
    }
    free(keys);
}

static void free_parts(LeppMesh **p, int n) {
    int r;
    for (r = 0; r < n; r++) lepp_mesh_free(p[r]);
    free(p);
}

/* Three steps of a shrinking disc, over 3 strips and an empty rank. */
static void driver_equals_serial(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *whole = grid(10, base, 1), *joined;
        int32_t *part_of;
        LeppMesh **parts;
        int step, r;
        set_markers(whole);
        part_of = strips(whole, 4, 1);
        parts = cut(whole, part_of, 4);
        assert(lepp_mesh_num_triangles(parts[3]) == 0 && lepp_mesh_num_vertices(parts[3]) == 0);
        for (step = 0; step < 3; step++) {
            LeppPartStats st;
            double rad = 0.3 / (1 + step);
            size_t marked = 0;
            mark_disc(whole, 0.45, 0.55, rad);
            CHECK_OK(lepp_mesh_refine(whole, NULL));
            for (r = 0; r < 4; r++) marked += mark_disc(parts[r], 0.45, 0.55, rad);
            assert(marked > 0);
            st.size = sizeof st;
            CHECK_OK(lepp_parts_refine(parts, 4, &st));
            assert(st.size == sizeof st && st.rounds >= 1 && st.bisections > 0);
            joined = merged(parts, 4);
            assert_same_mesh(joined, whole);
            assert_interfaces_match(parts, 4);
            lepp_mesh_free(joined);
        }
        free_parts(parts, 4);
        free(part_of);
        lepp_mesh_free(whole);
    }
}

/* The rounds as an MPI code runs them, messages passed by hand. */
static void rounds_by_hand(void) {
    /* Strips at x = 0.25, 0.5, 0.75 of a 10 x 10 grid: the boundaries at
     * 0.25 and 0.75 cut cells, so cell diagonals (longest edges) are shared. */
    enum { P = 4 };
    LeppMesh *whole = grid(10, 0, 1), *joined;
    int32_t *part_of = strips(whole, P, 0);
    LeppMesh **parts = cut(whole, part_of, P);
    size_t rounds = 0, sent = 0, received = 0;
    int r, busy = 1;
    /* Triangles of part 0 only, up to the first interface: part 1 must
     * refine for them. */
    mark_box(whole, 0.0, 0.25, 0.3, 0.7);
    CHECK_OK(lepp_mesh_refine(whole, NULL));
    for (r = 0; r < P; r++) {
        mark_box(parts[r], 0.0, 0.25, 0.3, 0.7);
        CHECK_OK(lepp_part_begin(parts[r]));
    }
    while (busy) {
        size_t n[P];
        uint64_t *edges[P];
        int32_t *ranks[P];
        busy = 0;
        rounds++;
        for (r = 0; r < P; r++) {
            CHECK_OK(lepp_part_refine_round(parts[r], &n[r]));
            edges[r] = (uint64_t *)xmalloc(2 * n[r] * sizeof(uint64_t));
            ranks[r] = (int32_t *)xmalloc(n[r] * sizeof(int32_t));
            CHECK_OK(lepp_part_get_outgoing(parts[r], edges[r], ranks[r], n[r]));
            sent += n[r];
        }
        /* Deliver in ascending order of the sender, each list as sent. */
        for (r = 0; r < P; r++) {
            int from;
            for (from = 0; from < P; from++) {
                size_t k, start, work = 0;
                for (k = 0; k < n[from]; k = start) {
                    start = k;
                    while (start < n[from] && ranks[from][start] == ranks[from][k]) start++;
                    if (ranks[from][k] != r) continue;
                    CHECK_OK(lepp_part_accept(parts[r], from, &edges[from][2 * k], start - k, &work));
                    received += work;
                    busy |= work > 0;
                }
            }
        }
        for (r = 0; r < P; r++) free(edges[r]), free(ranks[r]);
        assert(rounds < 100);
    }
    for (r = 0; r < P; r++) {
        LeppPartStats st;
        st.size = sizeof st;
        CHECK_OK(lepp_part_end(parts[r], &st));
        assert(st.rounds == rounds);
    }
    assert(sent > 0 && received > 0);
    joined = merged(parts, P);
    assert_same_mesh(joined, whole);
    assert_interfaces_match(parts, P);
    lepp_mesh_free(joined);
    free_parts(parts, P);
    free(part_of);
    lepp_mesh_free(whole);
}

/* A part refuses to change alone; clear its partition first. */
static void a_part_refuses_to_refine_alone(void) {
    LeppMesh *whole = grid(4, 0, 0);
    int32_t *part_of = strips(whole, 2, 0);
    LeppMesh **parts = cut(whole, part_of, 2);
    LeppMesh *copy = NULL;
    int32_t rank = 0;
    Snapshot before;
    CHECK_OK(lepp_mesh_mark_all(parts[0]));
    before = snapshot(parts[0]);
    assert(lepp_mesh_refine(parts[0], NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(parts[0], "part 0 of a partitioned mesh");
    assert(lepp_mesh_refine_quality(parts[0], NULL, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert(lepp_mesh_coarsen(parts[0], NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert_unchanged(parts[0], &before);
    /* A copy is a part too; dropping its partition mid-step gives back the
     * marks the step took. */
    CHECK_OK(lepp_mesh_clone(parts[0], &copy));
    CHECK_OK(lepp_part_begin(copy));
    assert(lepp_mesh_num_marked(copy) == 0);
    CHECK_OK(lepp_mesh_partition_rank(copy, &rank));
    assert(rank == 0);
    CHECK_OK(lepp_mesh_clear_partition(copy));
    CHECK_OK(lepp_mesh_partition_rank(copy, &rank));
    assert(rank == -1);
    assert(lepp_mesh_num_marked(copy) == lepp_mesh_num_triangles(copy));
    CHECK_OK(lepp_mesh_refine(copy, NULL));
    assert(lepp_mesh_get_global_ids(copy, NULL, 0) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(copy, "not partitioned");
    lepp_mesh_free(copy);
    snapshot_free(&before);
    free_parts(parts, 2);
    free(part_of);
    lepp_mesh_free(whole);
}

static void bad_partitions_change_nothing(void) {
    int base;
    for (base = 0; base <= 1; base++) {
        LeppMesh *m = grid(2, base, 0); /* 9 vertices, 8 triangles */
        uint64_t ids[9];
        /* (0,1) lies on the bottom boundary; (0,4) is the first cell's diagonal. */
        lepp_index_t bottom[2] = {0 + base, 1 + base}, diagonal[2] = {0 + base, 4 + base};
        lepp_index_t twice[4] = {0 + base, 1 + base, 1 + base, 0 + base}, far[2] = {0 + base, 9 + base};
        int32_t one = 1, own = 3, neg = -1, ranks2[2] = {1, 1}, rank = 0;
        int i;
        for (i = 0; i < 9; i++) ids[i] = 100 + (uint64_t)i;
        ids[5] = ids[2];
        assert(lepp_mesh_set_partition(m, 3, ids, 9, NULL, NULL, 0) == LEPP_ERR_PARTITION);
        assert_message_has(m, base ? "vertices 3 and 6" : "vertices 2 and 5");
        ids[5] = 105;
        assert(lepp_mesh_set_partition(m, 3, ids, 8, NULL, NULL, 0) == LEPP_ERR_INVALID_ARGUMENT);
        assert_message_has(m, "8 global ids given for 9 vertices");
        assert(lepp_mesh_set_partition(m, -1, ids, 9, NULL, NULL, 0) == LEPP_ERR_INVALID_ARGUMENT);
        assert(lepp_mesh_set_partition(m, 3, ids, 9, diagonal, &one, 1) == LEPP_ERR_PARTITION);
        assert_message_has(m, "not a boundary edge");
        assert(lepp_mesh_set_partition(m, 3, ids, 9, bottom, &own, 1) == LEPP_ERR_PARTITION);
        assert_message_has(m, "own rank 3");
        assert(lepp_mesh_set_partition(m, 3, ids, 9, bottom, &neg, 1) == LEPP_ERR_INVALID_ARGUMENT);
        assert_message_has(m, "shared_ranks[0] = -1");
        assert(lepp_mesh_set_partition(m, 3, ids, 9, twice, ranks2, 2) == LEPP_ERR_PARTITION);
        assert_message_has(m, "the same edge");
        assert(lepp_mesh_set_partition(m, 3, ids, 9, far, &one, 1) == LEPP_ERR_INDEX_OUT_OF_RANGE);
        assert_message_has(m, base ? "vertex 10" : "vertex 9");
        assert(lepp_mesh_set_partition(m, 3, NULL, 9, NULL, NULL, 0) == LEPP_ERR_NULL_ARGUMENT);
        CHECK_OK(lepp_mesh_partition_rank(m, &rank));
        assert(rank == -1);
        /* A good one, then bad messages. */
        CHECK_OK(lepp_mesh_set_partition(m, 3, ids, 9, bottom, &one, 1));
        CHECK_OK(lepp_mesh_partition_rank(m, &rank));
        assert(rank == 3);
        {
            uint64_t real[2] = {100, 101}, other[2] = {100, 104}, *none = NULL;
            size_t work = 7, n = 0;
            Snapshot before = snapshot(m);
            assert(lepp_part_refine_round(m, &n) == LEPP_ERR_INVALID_ARGUMENT); /* no step open */
            assert_message_has(m, "no partitioned refinement step");
            CHECK_OK(lepp_part_begin(m));
            assert(lepp_part_accept(m, 2, real, 1, &work) == LEPP_ERR_PARTITION);
            assert_message_has(m, "rank 2 split edge");
            assert(lepp_part_accept(m, 1, other, 1, &work) == LEPP_ERR_PARTITION);
            assert(work == 7);
            assert(lepp_part_accept(m, 1, none, 1, &work) == LEPP_ERR_NULL_ARGUMENT);
            assert_unchanged(m, &before);
            CHECK_OK(lepp_part_accept(m, 1, real, 1, &work));
            assert(work == 1);
            assert(lepp_part_end(m, NULL) == LEPP_ERR_INVALID_ARGUMENT);
            assert_message_has(m, "still has work");
            CHECK_OK(lepp_part_refine_round(m, &n));
            assert(n == 0); /* asked for by rank 1: not reported back */
            CHECK_OK(lepp_part_end(m, NULL));
            {
                /* The triangle behind (0, 1) was bisected along its Lepp
                 * until (0, 1) was split: its midpoint has the derived id. */
                size_t nv = lepp_mesh_num_vertices(m), v, found = 0;
                uint64_t *got = (uint64_t *)xmalloc(nv * sizeof(uint64_t));
                assert(nv >= 10);
                CHECK_OK(lepp_mesh_get_global_ids(m, got, nv));
                for (v = 0; v < nv; v++) found += got[v] == lepp_global_id_of_midpoint(101, 100);
                assert(found == 1);
                assert(lepp_mesh_get_global_ids(m, got, nv - 1) == LEPP_ERR_BUFFER_TOO_SMALL);
                free(got);
            }
            snapshot_free(&before);
        }
        lepp_mesh_free(m);
    }
    assert(lepp_global_id_of_midpoint(3, 5) == lepp_global_id_of_midpoint(5, 3));
    assert(lepp_global_id_of_midpoint(3, 5) >> 63 == 1);
    assert(lepp_global_id_of_midpoint(3, 5) != lepp_global_id_of_midpoint(3, 6));
}

static void bad_driver_and_merge_calls(void) {
    LeppMesh *whole = grid(4, 0, 1), *out = NULL, *plain = grid(2, 0, 0);
    int32_t *part_of = strips(whole, 2, 0);
    LeppMesh **parts = cut(whole, part_of, 2);
    LeppMesh *same[2];
    same[0] = parts[0], same[1] = parts[0];
    assert(lepp_parts_refine(same, 2, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(NULL, "parts[0] and parts[1] are the same handle");
    same[1] = plain;
    assert(lepp_parts_refine(same, 2, NULL) == LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(NULL, "parts[1]: the mesh is not partitioned");
    /* Ranks out of order. */
    same[0] = parts[1], same[1] = parts[0];
    assert(lepp_parts_refine(same, 2, NULL) == LEPP_ERR_PARTITION);
    assert_message_has(NULL, "part 0 has rank 1");
    assert(lepp_parts_refine(NULL, 2, NULL) == LEPP_ERR_NULL_ARGUMENT);
    assert(lepp_parts_refine_threaded(same, 2, 4, NULL) == LEPP_ERR_PARTITION);
    assert(lepp_mesh_merge_parts(NULL, 0, &out) == LEPP_ERR_INVALID_ARGUMENT && out == NULL);
    assert(lepp_mesh_extract_part(whole, part_of, 3, 0, &out) == LEPP_ERR_INVALID_ARGUMENT && out == NULL);
    assert_message_has(whole, "part_of has 3 entries (num_triangles) for 32 triangles (one part per triangle)");
    part_of[4] = -3;
    assert(lepp_mesh_extract_part(whole, part_of, lepp_mesh_num_triangles(whole), 0, &out) ==
           LEPP_ERR_INVALID_ARGUMENT);
    assert_message_has(whole, "part_of[4] = -3");
    /* One id at two places: part 1 claims part 0's ids for other points. */
    {
        size_t nv = lepp_mesh_num_vertices(parts[1]);
        uint64_t *ids = (uint64_t *)xmalloc(nv * sizeof(uint64_t));
        size_t v;
        const LeppMesh *two[2];
        for (v = 0; v < nv; v++) ids[v] = v;
        CHECK_OK(lepp_mesh_set_partition(parts[1], 1, ids, nv, NULL, NULL, 0));
        two[0] = parts[0], two[1] = parts[1];
        assert(lepp_mesh_merge_parts(two, 2, &out) == LEPP_ERR_PARTITION && out == NULL);
        assert_message_has(NULL, "global id");
        free(ids);
    }
    free_parts(parts, 2);
    free(part_of);
    lepp_mesh_free(whole);
    lepp_mesh_free(plain);
}

static int same_arrays(const LeppMesh *a, const LeppMesh *b) {
    Snapshot x = snapshot(a), y = snapshot(b);
    int same = x.nv == y.nv && x.nt == y.nt && memcmp(x.xy, y.xy, 2 * x.nv * sizeof(double)) == 0 &&
               memcmp(x.tri, y.tri, 3 * x.nt * sizeof(lepp_index_t)) == 0 &&
               memcmp(x.nbr, y.nbr, 3 * x.nt * sizeof(lepp_index_t)) == 0 &&
               memcmp(x.tparent, y.tparent, x.nt * sizeof(lepp_index_t)) == 0 &&
               memcmp(x.vparent, y.vparent, 2 * x.nv * sizeof(lepp_index_t)) == 0 &&
               memcmp(x.emark, y.emark, 3 * x.nt * sizeof(int32_t)) == 0 &&
               memcmp(x.tmark, y.tmark, x.nt * sizeof(int32_t)) == 0;
    snapshot_free(&x);
    snapshot_free(&y);
    return same;
}

/* Parts refined on 1, 2, 3 and 8 threads: every array the same, and the
 * union the serial mesh. */
static void threads_change_nothing(void) {
    /* Strips of 2.4 cells: cell diagonals on the interfaces. */
    enum { P = 5 };
    LeppMesh *whole = grid(12, 1, 1), *joined;
    int32_t *part_of = strips(whole, P, 0);
    LeppMesh **runs[4];
    size_t threads[4] = {1, 2, 3, 8};
    int k, r, step;
    set_markers(whole);
    for (k = 0; k < 4; k++) runs[k] = cut(whole, part_of, P);
    for (step = 0; step < 2; step++) {
        mark_disc(whole, 0.5, 0.4, 0.35 / (1 + step));
        CHECK_OK(lepp_mesh_refine(whole, NULL));
        for (k = 0; k < 4; k++) {
            LeppPartStats st;
            st.size = sizeof st;
            for (r = 0; r < P; r++) mark_disc(runs[k][r], 0.5, 0.4, 0.35 / (1 + step));
            CHECK_OK(lepp_parts_refine_threaded(runs[k], P, threads[k], &st));
            assert(st.rounds >= 1 && st.bisections > 0 && (step > 0 || st.splits_sent > 0));
            for (r = 0; r < P; r++) assert(same_arrays(runs[k][r], runs[0][r]));
        }
    }
    joined = merged(runs[2], P);
    assert_same_mesh(joined, whole);
    lepp_mesh_free(joined);
    for (k = 0; k < 4; k++) free_parts(runs[k], P);
    free(part_of);
    lepp_mesh_free(whole);
}

int main(void) {
    RUN(driver_equals_serial);
    RUN(threads_change_nothing);
    RUN(rounds_by_hand);
    RUN(a_part_refuses_to_refine_alone);
    RUN(bad_partitions_change_nothing);
    RUN(bad_driver_and_merge_calls);
    printf("partition: %d passed, 0 failed\n", tests_passed);
    return 0;
}
