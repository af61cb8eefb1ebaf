/*
 * test_mpi.c: partitioned Lepp-Bisection over MPI (mpi/lepp_mpi.c) against
 * the serial lepp_mesh_refine, on any number of ranks.
 *
 * Each case: every rank builds the same global mesh; a partition (METIS or
 * the coordinate bisection of lepp_mpi_partition, strips, a checkerboard of
 * single triangles, parts left empty) is scattered from root; then a few
 * adaptive steps, each marking by a rule on triangle geometry (the same
 * triangles on a part as on the whole mesh), lepp_mpi_refine on the parts
 * and lepp_mesh_refine of the same marks on root's copy of the whole mesh.
 * After every step:
 *   - every part passes lepp_mesh_verify;
 *   - the interfaces match (lepp_mpi_check_partition);
 *   - lepp_mpi_number_vertices numbers every vertex once: N = the serial
 *     vertex count, each number at one point, each point one number;
 *   - gathered on root, the parts are the serial mesh: the same set of
 *     triangles by exact coordinates (corner rotation canonicalised), with
 *     the same edge and triangle markers, and no two vertices at one point
 *     (so no vertex has two global ids).
 * Then bad input: interfaces that disagree, wrong ranks, repeated global
 * ids, a bad part_of and mismatched roots, each an error on every rank with
 * a message, never a hang (scripts/mpi-test.sh runs this under timeout).
 *
 * LEPP_MPI_TEST_PLANT_WRONG_MARK=1 marks one extra triangle on the last
 * rank in the first step of the first case: the comparison must then fail
 * (scripts/mpi-test.sh checks that it does: a test that cannot fail tests
 * nothing). LEPP_REQUIRE_SHARED=1: the meshes of ../shared/data must exist.
 *
 *   mpicc -std=c11 -Iinclude -Iffi-tests/mpi ffi-tests/mpi/test_mpi.c mpi/lepp_mpi.c \
 *         target/release/liblepp.a -lpthread -ldl -lm -o test_mpi
 *   mpirun -np 3 --oversubscribe ./test_mpi [shared-data-dir]
 *
 * Closing line (root): "mpi: N passed, M failed"; exit status 1 on any failure.
 */
#include "mpi_common.h"

#include <inttypes.h>
#include <stdarg.h>

static int rank, size;
static int passed, failed;
static int plant_wrong_mark;

/* ------------------------------------------------------------------------ */
/* Checks: every rank's verdict, one line on root                           */
/* ------------------------------------------------------------------------ */

/* Collective: true iff `ok` on every rank; root prints one line. */
static int check_all(int ok, const char *fmt, ...) {
    int all;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (rank == 0) {
        va_list ap;
        va_start(ap, fmt);
        printf("%s ", all ? "ok  " : "FAIL");
        vprintf(fmt, ap);
        printf("\n");
        va_end(ap);
        fflush(stdout);
    }
    all ? passed++ : failed++;
    return all;
}

/* A rank's own detail of a failure (printed by that rank). */
static void note(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    printf("     [rank %d] ", rank);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    fflush(stdout);
}

static const char *mpi_message(void) {
    static char msg[2048];
    lepp_mpi_last_error(msg, sizeof msg);
    return msg;
}

/* A collective lepp_mpi_* call returned LEPP_OK on every rank. */
static int expect_ok(int status, const char *what) {
    if (status != LEPP_OK) note("%s: %s: %s", what, lepp_status_str(status), mpi_message());
    return check_all(status == LEPP_OK, "%s", what);
}

/*
 * A bad input: every rank returned `expected` (the same status everywhere)
 * with a message; root prints its message, so the log shows what a user reads.
 */
static int expect_error(int status, int expected, const char *what) {
    int lo, hi;
    MPI_Allreduce(&status, &lo, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(&status, &hi, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    int ok = status == expected && lo == hi && lepp_mpi_last_error(NULL, 0) > 0;
    if (!ok) note("%s: got %s, want %s (statuses %d..%d): %s", what, lepp_status_str(status),
                  lepp_status_str(expected), lo, hi, mpi_message());
    int all = check_all(ok, "%s: %s on every rank", what, lepp_status_str(expected));
    /* What a user reads: rank 0's message and the last rank's (sent to rank 0 to keep the log in order). */
    char last[2048];
    snprintf(last, sizeof last, "%s", mpi_message());
    if (size > 1 && rank == size - 1) MPI_Send(last, (int)sizeof last, MPI_CHAR, 0, 99, MPI_COMM_WORLD);
    if (size > 1 && rank == 0)
        MPI_Recv(last, (int)sizeof last, MPI_CHAR, size - 1, 99, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (rank == 0) {
        printf("       message on rank 0: %s\n", mpi_message());
        if (size > 1) printf("       message on rank %d: %s\n", size - 1, last);
        fflush(stdout);
    }
    return all;
}

/* ------------------------------------------------------------------------ */
/* Partitions (computed on every rank: the same numbers everywhere)         */
/* ------------------------------------------------------------------------ */

static double *triangle_centroids(const LeppMesh *m) {
    size_t nt = lepp_mesh_num_triangles(m), nv = lepp_mesh_num_vertices(m);
    lepp_index_t *tri = xmalloc(3 * nt * sizeof *tri);
    double *xy = xmalloc(2 * nv * sizeof *xy), *c = xmalloc(2 * nt * sizeof *c);
    int32_t base = lepp_mesh_index_base(m);
    MUST(m, lepp_mesh_get_triangles(m, tri, nt));
    MUST(m, lepp_mesh_get_vertices(m, xy, nv));
    for (size_t t = 0; t < nt; t++)
        for (int d = 0; d < 2; d++)
            c[2 * t + d] = (xy[2 * (tri[3 * t] - base) + d] + xy[2 * (tri[3 * t + 1] - base) + d] +
                            xy[2 * (tri[3 * t + 2] - base) + d]) / 3;
    free(tri), free(xy);
    return c;
}

static const double *strip_x; /* qsort's view of the centroids */

static int by_strip_x(const void *pa, const void *pb) {
    int32_t a = *(const int32_t *)pa, b = *(const int32_t *)pb;
    if (strip_x[2 * a] != strip_x[2 * b]) return strip_x[2 * a] < strip_x[2 * b] ? -1 : 1;
    return (a > b) - (a < b);
}

/* Vertical strips with equal triangle counts: thin where the mesh is fine, so a Lepp crosses many. */
static int32_t *strips(const LeppMesh *m, int nparts) {
    size_t nt = lepp_mesh_num_triangles(m);
    double *c = triangle_centroids(m);
    int32_t *idx = xmalloc(nt * sizeof *idx), *part = xmalloc(nt * sizeof *part);
    for (size_t t = 0; t < nt; t++) idx[t] = (int32_t)t;
    strip_x = c;
    qsort(idx, nt, sizeof *idx, by_strip_x);
    for (size_t k = 0; k < nt; k++) part[idx[k]] = (int32_t)(k * (size_t)nparts / nt);
    free(c), free(idx);
    return part;
}

/* lepp_mpi_partition into `nparts` (<= size: the ranks above get nothing). */
static int32_t *partitioned(const LeppMesh *m, int nparts) {
    int32_t *part = xmalloc(lepp_mesh_num_triangles(m) * sizeof *part);
    MUST(m, lepp_mpi_partition(m, nparts, part));
    return part;
}

/* Triangle t to rank t mod size: every interior edge an interface, vertex-only contacts everywhere. */
static int32_t *round_robin(const LeppMesh *m) {
    size_t nt = lepp_mesh_num_triangles(m);
    int32_t *part = xmalloc(nt * sizeof *part);
    for (size_t t = 0; t < nt; t++) part[t] = (int32_t)(t % (size_t)size);
    return part;
}

/* ------------------------------------------------------------------------ */
/* Key sets: marks chosen on the whole mesh, found again on the parts       */
/* ------------------------------------------------------------------------ */

/* Sorted keys of the triangles t with pick(t) true; a RULE_KEYS rule over them. */
static struct rule key_rule(const char *name, const LeppMesh *m, const int32_t *part_of,
                            int (*pick)(const lepp_index_t *nbr, const int32_t *part_of, size_t t, int32_t base)) {
    size_t nt = lepp_mesh_num_triangles(m), nv = lepp_mesh_num_vertices(m), n = 0;
    lepp_index_t *tri = xmalloc(3 * nt * sizeof *tri), *nbr = xmalloc(3 * nt * sizeof *nbr);
    double *xy = xmalloc(2 * nv * sizeof *xy), *keys = xmalloc(6 * nt * sizeof *keys);
    int32_t base = lepp_mesh_index_base(m);
    MUST(m, lepp_mesh_get_triangles(m, tri, nt));
    MUST(m, lepp_mesh_get_neighbors(m, nbr, nt));
    MUST(m, lepp_mesh_get_vertices(m, xy, nv));
    for (size_t t = 0; t < nt; t++) {
        if (!pick(nbr, part_of, t, base)) continue;
        double c[6];
        for (int i = 0; i < 3; i++) memcpy(&c[2 * i], &xy[2 * (tri[3 * t + i] - base)], 2 * sizeof(double));
        sorted_corners(c, &keys[6 * n++]);
    }
    qsort(keys, n, 6 * sizeof(double), key_cmp);
    free(tri), free(nbr), free(xy);
    struct rule r = {.kind = RULE_KEYS, .name = name, .keys = keys, .num_keys = n};
    return r;
}

/* A triangle with a neighbour in another part: marks only along the interface. */
static int on_interface(const lepp_index_t *nbr, const int32_t *part_of, size_t t, int32_t base) {
    for (int i = 0; i < 3; i++) {
        lepp_index_t n = nbr[3 * t + i];
        if (n >= 0 && part_of[n - base] != part_of[t]) return 1;
    }
    return 0;
}

/* The triangles of part 0 only: the other parts have no marks and get their work from it. */
static int in_part_zero(const lepp_index_t *nbr, const int32_t *part_of, size_t t, int32_t base) {
    (void)nbr, (void)base;
    return part_of[t] == 0;
}

/* ------------------------------------------------------------------------ */
/* After a step: the checks                                                 */
/* ------------------------------------------------------------------------ */

static int point_cmp(const void *pa, const void *pb) {
    const double *a = pa, *b = pb;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    if (a[1] != b[1]) return a[1] < b[1] ? -1 : 1;
    return 0;
}

static int key_cmp_3(const void *pa, const void *pb) {
    const double *a = pa, *b = pb;
    for (int k = 0; k < 3; k++)
        if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* How many points of xy[0..n) repeat an earlier one (sorts xy). */
static size_t repeated_points(double *xy, size_t n) {
    qsort(xy, n, 2 * sizeof(double), point_cmp);
    size_t dups = 0;
    for (size_t i = 1; i < n; i++) dups += point_cmp(&xy[2 * i - 2], &xy[2 * i]) == 0;
    return dups;
}

/* Root: the gathered mesh is the serial one; prints the first difference. */
static int same_as_serial(const LeppMesh *merged, const LeppMesh *serial) {
    size_t na, nb;
    struct tri_record *a = canonical(merged, &na), *b = canonical(serial, &nb);
    int ok = na == nb;
    if (!ok) note("gathered mesh has %zu triangles, serial %zu", na, nb);
    for (size_t i = 0; ok && i < na; i++)
        if (tri_record_cmp(&a[i], &b[i]) != 0) {
            note("first difference at sorted triangle %zu: gathered (%.17g,%.17g) (%.17g,%.17g) (%.17g,%.17g) "
                 "markers %d %d %d region %d; serial (%.17g,%.17g) (%.17g,%.17g) (%.17g,%.17g) markers %d %d %d "
                 "region %d",
                 i, a[i].c[0], a[i].c[1], a[i].c[2], a[i].c[3], a[i].c[4], a[i].c[5], a[i].edge[0], a[i].edge[1],
                 a[i].edge[2], a[i].region, b[i].c[0], b[i].c[1], b[i].c[2], b[i].c[3], b[i].c[4], b[i].c[5],
                 b[i].edge[0], b[i].edge[1], b[i].edge[2], b[i].region);
            ok = 0;
        }
    free(a), free(b);
    size_t nv = lepp_mesh_num_vertices(merged);
    double *xy = xmalloc(2 * nv * sizeof *xy);
    MUST(merged, lepp_mesh_get_vertices(merged, xy, nv));
    size_t dups = repeated_points(xy, nv);
    free(xy);
    if (dups != 0) note("%zu gathered vertices repeat a point: a vertex with two global ids", dups), ok = 0;
    if (nv != lepp_mesh_num_vertices(serial))
        note("gathered mesh has %zu vertices, serial %zu", nv, lepp_mesh_num_vertices(serial)), ok = 0;
    return ok;
}

/*
 * lepp_mpi_number_vertices: every number in 0..N-1 is at one point and every
 * point has one number; N is the number of distinct points; the owned
 * vertices are exactly N. Root collects (number, x, y) from every rank.
 */
static int numbering_ok(const char *label, const LeppMesh *part, int64_t expected_n) {
    size_t nv = lepp_mesh_num_vertices(part);
    int64_t *gi = xmalloc(nv * sizeof *gi), n = -1;
    int32_t *owned = xmalloc(nv * sizeof *owned);
    int s = lepp_mpi_number_vertices(MPI_COMM_WORLD, part, gi, owned, &n);
    char what[256];
    snprintf(what, sizeof what, "%s: lepp_mpi_number_vertices", label);
    if (!expect_ok(s, what)) return free(gi), free(owned), 0;
    double *xy = xmalloc(2 * nv * sizeof *xy), *rec = xmalloc(3 * nv * sizeof *rec);
    MUST(part, lepp_mesh_get_vertices(part, xy, nv));
    int64_t mine = 0, total = 0;
    int ok = 1;
    for (size_t v = 0; v < nv; v++) {
        mine += owned[v];
        ok &= gi[v] >= 0 && gi[v] < n;
        rec[3 * v] = (double)gi[v], rec[3 * v + 1] = xy[2 * v], rec[3 * v + 2] = xy[2 * v + 1];
    }
    MPI_Allreduce(&mine, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
    int count = (int)(3 * nv), *counts = NULL, *disp = NULL;
    double *all = NULL;
    if (rank == 0) counts = xmalloc((size_t)size * sizeof *counts), disp = xmalloc((size_t)size * sizeof *disp);
    MPI_Gather(&count, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
    size_t nall = 0;
    if (rank == 0) {
        for (int r = 0; r < size; r++) disp[r] = (int)nall, nall += (size_t)counts[r];
        all = xmalloc(nall * sizeof *all);
    }
    MPI_Gatherv(rec, count, MPI_DOUBLE, all, counts, disp, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        /* Sorted by (number, x, y): copies of one vertex collapse; any other repeat is a fault. */
        size_t m = nall / 3, distinct = 0;
        qsort(all, m, 3 * sizeof(double), key_cmp_3);
        double *pts = xmalloc(2 * m * sizeof *pts);
        for (size_t i = 0; i < m; i++) {
            if (i > 0 && memcmp(&all[3 * i], &all[3 * i - 3], 3 * sizeof(double)) == 0) continue;
            if (i > 0 && all[3 * i] == all[3 * i - 3]) note("number %.0f at two points", all[3 * i]), ok = 0;
            pts[2 * distinct] = all[3 * i + 1], pts[2 * distinct + 1] = all[3 * i + 2], distinct++;
        }
        if (repeated_points(pts, distinct) != 0) note("a point with two numbers"), ok = 0;
        if ((int64_t)distinct != n || n != expected_n)
            note("N = %" PRId64 ", %zu distinct numbered vertices, serial mesh %" PRId64, n, distinct, expected_n),
                ok = 0;
        free(pts);
    }
    if (total != n) note("owned vertices sum to %" PRId64 ", N = %" PRId64, total, n), ok = 0;
    free(gi), free(owned), free(xy), free(rec), free(all), free(counts), free(disp);
    return check_all(ok, "%s: numbering N = %" PRId64 ", each number one point, each point one number", label, n);
}

/* ------------------------------------------------------------------------ */
/* One case: scatter, adaptive steps, each compared with the serial run     */
/* ------------------------------------------------------------------------ */

/* Root prints one line per step: sizes, and the refine's rounds, traffic and time. */
static void print_step(int step, const struct rule *r, const LeppMesh *part, const LeppMpiStats *st,
                       double serial_seconds) {
    unsigned long long mine[4] = {st->splits_sent, st->bytes_sent, st->bisections, lepp_mesh_num_triangles(part)},
                       sum[4];
    unsigned long long nt = mine[3], nt_min, nt_max;
    double seconds;
    MPI_Reduce(mine, sum, 4, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(&nt, &nt_min, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, 0, MPI_COMM_WORLD);
    MPI_Reduce(&nt, &nt_max, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Reduce(&st->seconds, &seconds, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    if (rank == 0)
        printf("       step %d (%s): %llu triangles (%llu..%llu per rank), %zu rounds, %llu splits sent, "
               "%llu bytes, refine %.4f s (serial %.4f s)\n",
               step, r->name, sum[3], nt_min, nt_max, st->rounds, sum[0], sum[1], seconds, serial_seconds);
    fflush(stdout);
}

/* Root's serial refinement of the same rule; returns its time. */
static double refine_serial(LeppMesh *serial, const struct rule *r) {
    if (rank != 0) return 0.0;
    MUST(serial, lepp_mesh_mark_by(serial, rule_says, (void *)r));
    double t = MPI_Wtime();
    MUST(serial, lepp_mesh_refine(serial, NULL));
    return MPI_Wtime() - t;
}

/* The checks after a step; `serial` on root only. */
static void check_step(const char *name, int step, const LeppMesh *part, const LeppMesh *serial) {
    int v = lepp_mesh_verify(part);
    if (v != LEPP_OK) {
        char msg[512];
        lepp_mesh_last_error(part, msg, sizeof msg);
        note("lepp_mesh_verify: %s", msg);
    }
    check_all(v == LEPP_OK, "  %s step %d: every part passes lepp_mesh_verify", name, step);
    char what[200];
    snprintf(what, sizeof what, "  %s step %d: interfaces agree (lepp_mpi_check_partition)", name, step);
    expect_ok(lepp_mpi_check_partition(MPI_COMM_WORLD, part), what);
    long long serial_nv = rank == 0 ? (long long)lepp_mesh_num_vertices(serial) : 0;
    MPI_Bcast(&serial_nv, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    snprintf(what, sizeof what, "  %s step %d", name, step);
    numbering_ok(what, part, serial_nv);
    LeppMesh *merged = NULL;
    snprintf(what, sizeof what, "  %s step %d: lepp_mpi_gather", name, step);
    if (!expect_ok(lepp_mpi_gather(MPI_COMM_WORLD, 0, part, &merged), what)) return;
    int same = rank != 0 || same_as_serial(merged, serial);
    check_all(same, "  %s step %d: gathered parts = serial refinement (triangles by coordinates, edge and "
                    "triangle markers, one vertex per point)", name, step);
    lepp_mesh_free(merged);
}

/* A linear field: P1 transfer through the vertex parents must carry it exactly. */
static double linear(const double *p) { return 3.0 * p[0] - 2.0 * p[1] + 0.5; }

static double *linear_field(const LeppMesh *part) {
    size_t nv = lepp_mesh_num_vertices(part);
    double *xy = xmalloc(2 * nv * sizeof *xy), *f = xmalloc(nv * sizeof *f);
    MUST(part, lepp_mesh_get_vertices(part, xy, nv));
    for (size_t v = 0; v < nv; v++) f[v] = linear(&xy[2 * v]);
    free(xy);
    return f;
}

/*
 * After lepp_mpi_refine, the part's vertex parents (lepp_mesh_interpolate)
 * carry the field to the new vertices, and each triangle's parent is a
 * triangle of the part before the step: what a solver needs from the call.
 */
static int parents_ok(const LeppMesh *part, const double *before, size_t nv_before, size_t nt_before) {
    size_t nv = lepp_mesh_num_vertices(part), nt = lepp_mesh_num_triangles(part);
    double *after = xmalloc(nv * sizeof *after), *exact = linear_field(part);
    lepp_index_t *parent = xmalloc(nt * sizeof *parent);
    int32_t base = lepp_mesh_index_base(part);
    int ok = lepp_mesh_interpolate(part, before, nv_before, 1, after, nv) == LEPP_OK &&
             lepp_mesh_get_triangle_parents(part, parent, nt) == LEPP_OK;
    for (size_t v = 0; ok && v < nv; v++)
        if (fabs(after[v] - exact[v]) > 1e-12 * (1.0 + fabs(exact[v]))) {
            note("vertex %zu: P1 transfer %.17g, exact %.17g", v, after[v], exact[v]);
            ok = 0;
        }
    for (size_t t = 0; ok && t < nt; t++)
        if (parent[t] < base || parent[t] >= base + (lepp_index_t)nt_before) {
            note("triangle %zu: parent %d (the part had %zu triangles)", t, (int)parent[t], nt_before);
            ok = 0;
        }
    free(after), free(exact), free(parent);
    return ok;
}

/* Marks the rule on the part (and, planted, one extra triangle on the last rank). */
static void mark_part(LeppMesh *part, const struct rule *r, int plant) {
    MUST(part, lepp_mesh_mark_by(part, rule_says, (void *)r));
    if (plant && rank == size - 1 && lepp_mesh_num_triangles(part) > 0) {
        lepp_index_t t = lepp_mesh_index_base(part) + (lepp_index_t)(lepp_mesh_num_triangles(part) / 2);
        MUST(part, lepp_mesh_mark(part, &t, 1));
        note("PLANTED a wrong mark: triangle %d of this part only", (int)t);
    }
}

/*
 * Runs one case on the mesh every rank built and the partition every rank
 * computed; returns the largest round count of its steps.
 */
static size_t run_case(const char *name, LeppMesh *whole, const int32_t *part_of, const struct rule *rules,
                       int steps, int plant) {
    LeppMesh *serial = NULL, *part = NULL;
    size_t max_rounds = 0;
    if (rank == 0) {
        MUST(whole, lepp_mesh_clone(whole, &serial));
        printf("case %s: %zu triangles, %zu vertices on %d ranks\n", name, lepp_mesh_num_triangles(whole),
               lepp_mesh_num_vertices(whole), size);
    }
    char what[200];
    snprintf(what, sizeof what, "%s: lepp_mpi_scatter + lepp_mpi_check_partition", name);
    int s = lepp_mpi_scatter(MPI_COMM_WORLD, 0, rank == 0 ? whole : NULL, rank == 0 ? part_of : NULL, &part);
    if (s == LEPP_OK) s = lepp_mpi_check_partition(MPI_COMM_WORLD, part);
    if (!expect_ok(s, what)) return 0;
    for (int k = 0; k < steps; k++) {
        mark_part(part, &rules[k], plant && k == 0);
        double serial_seconds = refine_serial(serial, &rules[k]);
        LeppMpiStats st = {.size = sizeof st};
        size_t nv_before = lepp_mesh_num_vertices(part), nt_before = lepp_mesh_num_triangles(part);
        double *field = linear_field(part);
        snprintf(what, sizeof what, "  %s step %d (%s): lepp_mpi_refine", name, k, rules[k].name);
        if (!expect_ok(lepp_mpi_refine(MPI_COMM_WORLD, part, &st), what)) {
            free(field);
            break;
        }
        print_step(k, &rules[k], part, &st, serial_seconds);
        check_all(parents_ok(part, field, nv_before, nt_before),
                  "  %s step %d: parents relate each part to itself before the step (a linear field carried exactly)",
                  name, k);
        free(field);
        max_rounds = st.rounds > max_rounds ? st.rounds : max_rounds;
        check_step(name, k, part, serial);
    }
    lepp_mesh_free(part), lepp_mesh_free(serial);
    return max_rounds;
}

/* ------------------------------------------------------------------------ */
/* The cases                                                                */
/* ------------------------------------------------------------------------ */

static struct rule random_rule(const char *name, double fraction, uint64_t seed) {
    struct rule r = {.kind = RULE_RANDOM, .name = name, .fraction = fraction, .seed = seed};
    return r;
}

static struct rule near_rule(const char *name, double x, double y, double radius) {
    struct rule r = {.kind = RULE_NEAR, .name = name, .x = x, .y = y, .radius = radius};
    return r;
}

static struct rule all_rule(void) {
    struct rule r = {.kind = RULE_ALL, .name = "all"};
    return r;
}

/* A random Delaunay mesh, partitioned by lepp_mpi_partition: random marks, a point, the interface, all. */
static void case_random(void) {
    LeppMesh *whole = random_mesh(1500, 20261217);
    int32_t *part_of = partitioned(whole, size);
    struct rule rules[4] = {random_rule("10% random", 0.1, 11), near_rule("near (0.3, 0.7)", 0.3, 0.7, 0.05),
                            key_rule("interface only", whole, part_of, on_interface), all_rule()};
    run_case("random mesh", whole, part_of, rules, 4, plant_wrong_mark);
    free((void *)rules[2].keys), free(part_of), lepp_mesh_free(whole);
}

/* The L-shape in index base 1, the last rank left empty: five steps at the re-entrant corner. */
static void case_lshape_empty_rank(void) {
    LeppMesh *whole = lshape_grid(6, 1);
    int32_t *part_of = partitioned(whole, size > 1 ? size - 1 : 1);
    struct rule corner = near_rule("corner", 0, 0, 0), rules[6] = {corner, corner, corner, corner, corner,
                                                                   random_rule("20% random", 0.2, 5)};
    run_case(size > 1 ? "L-shape (base 1), last rank empty" : "L-shape (base 1)", whole, part_of, rules, 6, 0);
    free(part_of), lepp_mesh_free(whole);
}

/*
 * A mesh graded towards the re-entrant corner (serial Lepp-Bisection at the
 * corner, 14 times), in strips of equal triangle counts: the strips are thin
 * where the triangles are small, so the Lepp of a corner triangle, climbing
 * to ever larger triangles, crosses several parts.
 */
static void case_graded_strips(void) {
    LeppMesh *whole = lshape_grid(2, 0);
    for (int k = 0; k < 14; k++) {
        MUST(whole, lepp_mesh_mark_near(whole, 0.0, 0.0, 0.0));
        MUST(whole, lepp_mesh_refine(whole, NULL));
    }
    int32_t *part_of = strips(whole, size);
    struct rule corner = near_rule("corner", 0, 0, 0),
                rules[3] = {corner, near_rule("near (0.9, 0.9)", 0.9, 0.9, 0.0), random_rule("5% random", 0.05, 3)};
    run_case("graded L-shape in strips", whole, part_of, rules, 3, 0);
    free(part_of), lepp_mesh_free(whole);
}

/*
 * A fan of triangles (0, P_i, P_i+1) around the origin, |P_i| growing by
 * 15% a step over 3.75 degrees: the longest edge of triangle i is the ray
 * to P_i+1, shared with triangle i+1, so the Lepp of triangle 0 is the
 * whole fan. Cut into consecutive pieces, one per rank, that Lepp crosses
 * every part: the refine needs a round per part at least.
 */
static LeppMesh *fan_mesh(int n) {
    double *xy = xmalloc(2 * (size_t)(n + 2) * sizeof *xy);
    lepp_index_t *tri = xmalloc(3 * (size_t)n * sizeof *tri);
    xy[0] = xy[1] = 0.0;
    for (int i = 0; i <= n; i++) {
        double r = pow(1.15, i), a = i * 3.75 * 3.14159265358979323846 / 180.0;
        xy[2 * (i + 1)] = r * cos(a), xy[2 * (i + 1) + 1] = r * sin(a);
    }
    for (int i = 0; i < n; i++) tri[3 * i] = 0, tri[3 * i + 1] = i + 1, tri[3 * i + 2] = i + 2;
    LeppMesh *m = NULL;
    MUST(NULL, lepp_mesh_from_triangles(xy, (size_t)n + 2, tri, (size_t)n, 0, &m));
    free(xy), free(tri);
    mark_boundary_by_direction(m);
    return m;
}

static int is_first(const lepp_index_t *nbr, const int32_t *part_of, size_t t, int32_t base);

static void case_fan(void) {
    LeppMesh *whole = fan_mesh(24);
    size_t nt = lepp_mesh_num_triangles(whole);
    int32_t *part_of = xmalloc(nt * sizeof *part_of);
    for (size_t t = 0; t < nt; t++) part_of[t] = (int32_t)(t * (size_t)size / nt);
    struct rule rules[2] = {key_rule("the smallest triangle", whole, part_of, is_first), all_rule()};
    size_t rounds = run_case("a Lepp through every part (fan)", whole, part_of, rules, 2, 0);
    check_all(rounds >= (size_t)size, "  the fan's Lepp crossed all %d parts: %zu rounds", size, rounds);
    free((void *)rules[0].keys), free(part_of), lepp_mesh_free(whole);
}

/*
 * A checkerboard grid dealt out triangle by triangle (t mod P): every
 * diagonal is a terminal edge on an interface, every vertex touches several
 * parts. First only part 0 is marked, so the others have no marks and get
 * all their work from it.
 */
static void case_round_robin(void) {
    LeppMesh *whole = grid_mesh(6, 0, 0, 6, 6, NULL, 0);
    int32_t *part_of = round_robin(whole);
    struct rule rules[3] = {key_rule("part 0 only", whole, part_of, in_part_zero),
                            random_rule("30% random", 0.3, 7), all_rule()};
    run_case("grid dealt round-robin", whole, part_of, rules, 3, 0);
    free((void *)rules[0].keys), free(part_of), lepp_mesh_free(whole);
}

/* Two triangles whose common edge, the terminal edge of both, is the interface; one is marked. */
static int is_first(const lepp_index_t *nbr, const int32_t *part_of, size_t t, int32_t base) {
    (void)nbr, (void)part_of, (void)base;
    return t == 0;
}

static void case_terminal_edge_on_interface(void) {
    const double xy[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    const lepp_index_t tri[6] = {0, 1, 2, 0, 2, 3};
    LeppMesh *whole = NULL;
    MUST(NULL, lepp_mesh_from_triangles(xy, 4, tri, 2, 0, &whole));
    int32_t part_of[2] = {0, size > 1 ? 1 : 0};
    struct rule rules[2] = {key_rule("triangle 0", whole, part_of, is_first), all_rule()};
    run_case("terminal edge on the interface", whole, part_of, rules, 2, 0);
    free((void *)rules[0].keys), lepp_mesh_free(whole);
}

/* The real meshes of ../shared/data/meshes, when present. */
static void case_shared(const char *dir) {
    const char *stems[] = {"box.4", "double_hex.2", "ell", "la.1", "square_circle_hole.1", "greenland"};
    for (size_t k = 0; k < sizeof stems / sizeof *stems; k++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s.ele", dir, stems[k]);
        LeppMesh *whole = NULL;
        MUST(NULL, lepp_mesh_read(path, 0, &whole));
        int32_t *part_of = partitioned(whole, size);
        double first[2];
        size_t nv = lepp_mesh_num_vertices(whole);
        double *xy = xmalloc(2 * nv * sizeof *xy);
        MUST(whole, lepp_mesh_get_vertices(whole, xy, nv));
        memcpy(first, xy, sizeof first);
        free(xy);
        int big = lepp_mesh_num_triangles(whole) > 50000; /* greenland: one local step, not all */
        struct rule rules[3] = {random_rule("10% random", 0.1, 13), near_rule("near vertex 0", first[0], first[1], 0),
                                all_rule()};
        char name[256];
        snprintf(name, sizeof name, "shared mesh %s", stems[k]);
        run_case(name, whole, part_of, rules, big ? 1 : 3, 0);
        free(part_of), lepp_mesh_free(whole);
    }
}

/* ------------------------------------------------------------------------ */
/* Bad input: an error on every rank, never a hang                          */
/* ------------------------------------------------------------------------ */

/* A part's partition as arrays, to be changed and set again. */
struct partition_copy {
    int32_t rank;
    size_t nv, ns;
    uint64_t *gid;
    lepp_index_t *shared; /* 2 per edge, one spare edge at the end */
    int32_t *srank;
};

static struct partition_copy read_partition(const LeppMesh *part) {
    struct partition_copy p = {.nv = lepp_mesh_num_vertices(part)};
    MUST(part, lepp_mesh_partition_rank(part, &p.rank));
    MUST(part, lepp_mesh_num_shared_edges(part, &p.ns));
    p.gid = xmalloc(p.nv * sizeof *p.gid);
    p.shared = xmalloc(2 * (p.ns + 1) * sizeof *p.shared);
    p.srank = xmalloc((p.ns + 1) * sizeof *p.srank);
    MUST(part, lepp_mesh_get_global_ids(part, p.gid, p.nv));
    MUST(part, lepp_mesh_get_shared_edges(part, p.shared, p.srank, p.ns));
    return p;
}

static void free_partition(struct partition_copy *p) { free(p->gid), free(p->shared), free(p->srank); }

static int set_partition(LeppMesh *part, const struct partition_copy *p) {
    return lepp_mesh_set_partition(part, p->rank, p->gid, p->nv, p->shared, p->srank, p->ns);
}

static int same_edge(const lepp_index_t *a, const lepp_index_t *b) {
    return (a[0] == b[0] && a[1] == b[1]) || (a[0] == b[1] && a[1] == b[0]);
}

/* A boundary edge of the part on the domain's boundary (shared with nobody); 0 if none. */
static int domain_edge(const LeppMesh *part, const struct partition_copy *p, lepp_index_t e[2]) {
    size_t nb = lepp_mesh_num_boundary_edges(part);
    lepp_index_t *b = xmalloc(2 * nb * sizeof *b);
    MUST(part, lepp_mesh_get_boundary_edges(part, b, NULL, nb));
    int found = 0;
    for (size_t i = 0; i < nb && !found; i++) {
        int shared = 0;
        for (size_t k = 0; k < p->ns; k++) shared |= same_edge(&b[2 * i], &p->shared[2 * k]);
        if (!shared) e[0] = b[2 * i], e[1] = b[2 * i + 1], found = 1;
    }
    free(b);
    return found;
}

/* A small mesh scattered over every rank, for one bad-input case. */
static LeppMesh *fresh_part(void) {
    LeppMesh *whole = grid_mesh(4, 0, 0, 4, 4, NULL, 0), *part = NULL;
    int32_t *part_of = partitioned(whole, size);
    MUST(NULL, lepp_mpi_scatter(MPI_COMM_WORLD, 0, whole, part_of, &part));
    free(part_of), lepp_mesh_free(whole);
    return part;
}

/* The last rank's partition changed by `change` (which returns 0 if it cannot apply here). */
static void broken_last_rank(LeppMesh *part, int (*change)(LeppMesh *, struct partition_copy *)) {
    if (rank != size - 1) return;
    struct partition_copy p = read_partition(part);
    if (change(part, &p))
        MUST(part, set_partition(part, &p));
    else
        note("BUG: the change could not be made on this part");
    free_partition(&p);
}

static int drop_first_shared(LeppMesh *part, struct partition_copy *p) {
    (void)part;
    if (p->ns == 0) return 0;
    memmove(p->shared, p->shared + 2, 2 * (p->ns - 1) * sizeof *p->shared);
    memmove(p->srank, p->srank + 1, (p->ns - 1) * sizeof *p->srank);
    p->ns--;
    return 1;
}

static int swap_first_shared_for_domain_edge(LeppMesh *part, struct partition_copy *p) {
    return p->ns > 0 && domain_edge(part, p, p->shared);
}

static int add_shared_with(LeppMesh *part, struct partition_copy *p, int32_t with) {
    if (!domain_edge(part, p, &p->shared[2 * p->ns])) return 0;
    p->srank[p->ns++] = with;
    return 1;
}

static int add_shared_out_of_range(LeppMesh *part, struct partition_copy *p) { return add_shared_with(part, p, size); }

static int add_shared_with_rank_0(LeppMesh *part, struct partition_copy *p) { return add_shared_with(part, p, 0); }

static int claim_another_rank(LeppMesh *part, struct partition_copy *p) {
    (void)part;
    p->rank = size + 1;
    return 1;
}

/* Runs the bad partition through check_partition and (marked all) refine: an error on every rank. */
static void bad_partition(const char *what, int (*change)(LeppMesh *, struct partition_copy *), int also_refine) {
    LeppMesh *part = fresh_part();
    broken_last_rank(part, change);
    char label[256];
    snprintf(label, sizeof label, "bad input, %s: lepp_mpi_check_partition", what);
    expect_error(lepp_mpi_check_partition(MPI_COMM_WORLD, part), LEPP_ERR_PARTITION, label);
    if (also_refine) {
        MUST(part, lepp_mesh_mark_all(part));
        snprintf(label, sizeof label, "bad input, %s: lepp_mpi_refine", what);
        expect_error(lepp_mpi_refine(MPI_COMM_WORLD, part, NULL), LEPP_ERR_PARTITION, label);
    }
    lepp_mesh_free(part);
}

/*
 * The counts agree but one edge differs, so lepp_mpi_refine's check passes
 * and the fault shows when a split of that edge arrives where it is not
 * shared: lepp_part_accept fails on one rank, and every rank must leave the
 * rounds with the error. Uniform steps until a split crosses it (the first
 * step splits only the grid's diagonals, the second its sides).
 */
static void bad_accept(void) {
    LeppMesh *part = fresh_part();
    broken_last_rank(part, swap_first_shared_for_domain_edge);
    int s = LEPP_OK, steps = 0;
    while (s == LEPP_OK && steps < 4) {
        MUST(part, lepp_mesh_mark_all(part));
        s = lepp_mpi_refine(MPI_COMM_WORLD, part, NULL);
        steps++;
    }
    char what[200];
    snprintf(what, sizeof what, "bad input, a shared edge that is not the neighbour's: lepp_mpi_refine (step %d: "
                                "an accept fails, every rank leaves the rounds)", steps);
    expect_error(s, LEPP_ERR_PARTITION, what);
    int named = strstr(mpi_message(), "lepp_part_accept") != NULL, all;
    MPI_Allreduce(&named, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    check_all(all, "  the message names lepp_part_accept");
    lepp_mesh_free(part);
}

/* The last rank renames one of its vertices to an id of rank 0's, at other coordinates. */
static void bad_repeated_id_across_parts(void) {
    LeppMesh *part = fresh_part();
    size_t nv0 = rank == 0 ? lepp_mesh_num_vertices(part) : 0;
    unsigned long long n0 = nv0;
    MPI_Bcast(&n0, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    uint64_t *ids0 = xmalloc((size_t)n0 * sizeof *ids0);
    if (rank == 0) MUST(part, lepp_mesh_get_global_ids(part, ids0, (size_t)n0));
    MPI_Bcast(ids0, (int)n0, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    if (rank == size - 1) {
        struct partition_copy p = read_partition(part);
        size_t pick = (size_t)n0;
        for (size_t i = 0; i < (size_t)n0 && pick == (size_t)n0; i++) {
            int here = 0;
            for (size_t v = 0; v < p.nv; v++) here |= p.gid[v] == ids0[i];
            if (!here) pick = i;
        }
        if (pick == (size_t)n0) {
            note("BUG: rank 0 has no vertex this rank lacks");
        } else {
            p.gid[0] = ids0[pick];
            MUST(part, set_partition(part, &p));
        }
        free_partition(&p);
    }
    size_t nv = lepp_mesh_num_vertices(part);
    int64_t *gi = xmalloc(nv * sizeof *gi);
    int32_t *owned = xmalloc(nv * sizeof *owned);
    expect_error(lepp_mpi_number_vertices(MPI_COMM_WORLD, part, gi, owned, NULL), LEPP_ERR_PARTITION,
                 "bad input, one global id at two points on two ranks: lepp_mpi_number_vertices");
    LeppMesh *merged = NULL;
    expect_error(lepp_mpi_gather(MPI_COMM_WORLD, 0, part, &merged), LEPP_ERR_PARTITION,
                 "bad input, one global id at two points on two ranks: lepp_mpi_gather");
    check_all(merged == NULL, "  no gathered mesh after the failed gather");
    free(ids0), free(gi), free(owned), lepp_mesh_free(part);
}

/* lepp itself refuses a part whose ids repeat (a local error, no MPI involved). */
static void bad_repeated_id_in_part(void) {
    LeppMesh *part = fresh_part();
    struct partition_copy p = read_partition(part);
    int ok = 1;
    if (p.nv >= 2) {
        p.gid[1] = p.gid[0];
        int s = set_partition(part, &p);
        ok = s == LEPP_ERR_PARTITION;
        if (!ok) note("lepp_mesh_set_partition with a repeated id returned %s", lepp_status_str(s));
    }
    check_all(ok, "bad input, one global id twice in a part: lepp_mesh_set_partition refuses it");
    free_partition(&p), lepp_mesh_free(part);
}

static void bad_scatter_and_roots(void) {
    LeppMesh *whole = grid_mesh(4, 0, 0, 4, 4, NULL, 0), *part = (LeppMesh *)&part;
    int32_t *part_of = partitioned(whole, size);
    part_of[3] = size;
    expect_error(lepp_mpi_scatter(MPI_COMM_WORLD, 0, whole, part_of, &part), LEPP_ERR_INVALID_ARGUMENT,
                 "bad input, part_of names a rank that does not exist: lepp_mpi_scatter");
    check_all(part == NULL, "  every rank's part is NULL after the failed scatter");
    part_of[3] = 0;
    if (size >= 2) {
        expect_error(lepp_mpi_scatter(MPI_COMM_WORLD, rank == 0 ? 0 : 1, whole, part_of, &part),
                     LEPP_ERR_INVALID_ARGUMENT, "bad input, ranks pass different roots: lepp_mpi_scatter");
    }
    expect_error(lepp_mpi_scatter(MPI_COMM_WORLD, size, whole, part_of, &part), LEPP_ERR_INVALID_ARGUMENT,
                 "bad input, root is not a rank: lepp_mpi_scatter");
    free(part_of), lepp_mesh_free(whole);
}

static void bad_refine_arguments(void) {
    LeppMesh *part = fresh_part();
    LeppMpiStats st = {.size = rank == 0 ? 8 : sizeof st};
    expect_error(lepp_mpi_refine(MPI_COMM_WORLD, part, &st), LEPP_ERR_INVALID_ARGUMENT,
                 "bad input, stats->size too small on rank 0: lepp_mpi_refine");
    if (rank == size - 1) MUST(part, lepp_mesh_clear_partition(part));
    expect_error(lepp_mpi_refine(MPI_COMM_WORLD, part, NULL), LEPP_ERR_PARTITION,
                 "bad input, the last rank's mesh is not a part: lepp_mpi_refine");
    lepp_mesh_free(part);
}

/* A local call that fails on one rank becomes an error on every rank. */
static void agree_on_local_calls(void) {
    LeppMesh *part = fresh_part();
    int ok = lepp_mpi_agree(MPI_COMM_WORLD, LEPP_OK, part);
    check_all(ok == LEPP_OK, "lepp_mpi_agree: every rank OK gives LEPP_OK");
    lepp_index_t bad = -7;
    int local = rank == size - 1 ? lepp_mesh_mark(part, &bad, 1) : lepp_mesh_mark(part, NULL, 0);
    expect_error(lepp_mpi_agree(MPI_COMM_WORLD, local, part), LEPP_ERR_INDEX_OUT_OF_RANGE,
                 "bad input, a mark out of range on the last rank only: lepp_mpi_agree");
    check_all(strstr(mpi_message(), "rank") != NULL && strstr(mpi_message(), "-7") != NULL,
              "lepp_mpi_agree: the message names the rank and the index");
    lepp_mesh_free(part);
}

static void bad_inputs(void) {
    if (rank == 0) printf("bad input (each an error on every rank, with a message):\n");
    if (size >= 2) {
        bad_partition("an edge shared on one side only", drop_first_shared, 1);
        bad_partition("a shared edge that is not the neighbour's", swap_first_shared_for_domain_edge, 0);
        bad_partition("a shared edge the neighbour does not list", add_shared_with_rank_0, 1);
        bad_accept();
        bad_repeated_id_across_parts();
    } else if (rank == 0) {
        printf("       (the cases between two parts need 2 ranks or more)\n");
    }
    bad_partition("a neighbour rank out of range", add_shared_out_of_range, 1);
    bad_partition("a part that says it is another rank", claim_another_rank, 1);
    bad_repeated_id_in_part();
    bad_scatter_and_roots();
    bad_refine_arguments();
    agree_on_local_calls();
}

/* ------------------------------------------------------------------------ */

/* Whether the shared meshes are there (root looks, everyone learns). */
static int have_shared(const char *dir) {
    int found = 0;
    if (rank == 0) {
        char path[1024];
        snprintf(path, sizeof path, "%s/box.4.ele", dir);
        FILE *f = fopen(path, "r");
        found = f != NULL;
        if (f) fclose(f);
    }
    MPI_Bcast(&found, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return found;
}

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const char *plant = getenv("LEPP_MPI_TEST_PLANT_WRONG_MARK"), *require = getenv("LEPP_REQUIRE_SHARED");
    plant_wrong_mark = plant != NULL && strcmp(plant, "1") == 0;
    const char *shared = argc > 1 ? argv[1] : "../shared/data/meshes";
    double start = MPI_Wtime();
    if (rank == 0) printf("test_mpi on %d ranks\n", size);
    case_random();
    case_lshape_empty_rank();
    case_graded_strips();
    case_fan();
    case_round_robin();
    case_terminal_edge_on_interface();
    if (have_shared(shared)) {
        case_shared(shared);
    } else if (require != NULL && strcmp(require, "1") == 0) {
        check_all(0, "shared meshes in %s (LEPP_REQUIRE_SHARED=1)", shared);
    } else if (rank == 0) {
        printf("\n*** SKIPPED: the shared meshes (%s/box.4.ele not found); set LEPP_REQUIRE_SHARED=1 to make "
               "this fail ***\n\n", shared);
    }
    if (!plant_wrong_mark) bad_inputs();
    if (rank == 0) printf("mpi (%d ranks, %.1f s): %d passed, %d failed\n", size, MPI_Wtime() - start, passed, failed);
    MPI_Finalize();
    return failed ? 1 : 0;
}
