/*
 * bench_mpi.c: the cost of lepp_mpi_refine on this machine, for the table
 * of bench/mpi/run.sh (docs/mpi.md).
 *
 * Root builds a random Delaunay mesh (the unit square, N random points:
 * about 2N triangles), partitions it (lepp_mpi_partition) and scatters it;
 * then, each from a fresh copy of that distribution:
 *   all          every triangle marked (one uniform round)
 *   10% random   a tenth of the triangles, by a hash of their corners
 *   corner x5    five steps of marking the triangles at one corner (a few
 *                marks per step: the exchange's fixed cost)
 * For each: the rounds, the splits and bytes exchanged (summed over the
 * ranks), and the refine's time on the slowest rank (median of `repeat`
 * runs), next to root's serial lepp_mesh_refine of the same marks.
 * One line per workload: "| ranks | workload | triangles | rounds | splits | bytes | refine s | serial s |".
 *
 *   mpirun -np 4 ./bench_mpi [points] [repeat]     (defaults 125000, 3)
 */
#include "mpi_common.h"

static int rank, size;

static int by_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

struct result {
    unsigned long long triangles, splits, bytes;
    size_t rounds;
    double seconds, serial_seconds;
};

/* One refine of `steps` rule applications from a fresh scatter; the slowest rank's time, summed counts. */
static struct result run_once(const LeppMesh *whole, const int32_t *part_of, const struct rule *r, int steps) {
    LeppMesh *part = NULL, *serial = NULL;
    struct result res = {0};
    if (lepp_mpi_scatter(MPI_COMM_WORLD, 0, whole, part_of, &part) != LEPP_OK) MPI_Abort(MPI_COMM_WORLD, 2);
    if (rank == 0) MUST(whole, lepp_mesh_clone(whole, &serial));
    double seconds = 0.0;
    unsigned long long splits = 0, bytes = 0;
    for (int k = 0; k < steps; k++) {
        MUST(part, lepp_mesh_mark_by(part, rule_says, (void *)r));
        LeppMpiStats st = {.size = sizeof st};
        MPI_Barrier(MPI_COMM_WORLD);
        if (lepp_mpi_refine(MPI_COMM_WORLD, part, &st) != LEPP_OK) MPI_Abort(MPI_COMM_WORLD, 2);
        seconds += st.seconds, splits += st.splits_sent, bytes += st.bytes_sent;
        res.rounds = st.rounds > res.rounds ? st.rounds : res.rounds;
        if (rank == 0) {
            MUST(serial, lepp_mesh_mark_by(serial, rule_says, (void *)r));
            double t = MPI_Wtime();
            MUST(serial, lepp_mesh_refine(serial, NULL));
            res.serial_seconds += MPI_Wtime() - t;
        }
    }
    unsigned long long mine[3] = {lepp_mesh_num_triangles(part), splits, bytes}, sum[3];
    MPI_Allreduce(mine, sum, 3, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&seconds, &res.seconds, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    res.triangles = sum[0], res.splits = sum[1], res.bytes = sum[2];
    lepp_mesh_free(part), lepp_mesh_free(serial);
    return res;
}

/* Median over `repeat` runs of the times (the counts are the same every run). */
static void bench(const char *name, const LeppMesh *whole, const int32_t *part_of, const struct rule *r, int steps,
                  int repeat) {
    double t[16], s[16];
    struct result res = {0};
    for (int i = 0; i < repeat; i++) {
        res = run_once(whole, part_of, r, steps);
        t[i] = res.seconds, s[i] = res.serial_seconds;
    }
    qsort(t, (size_t)repeat, sizeof *t, by_double);
    qsort(s, (size_t)repeat, sizeof *s, by_double);
    if (rank == 0)
        printf("| %d | %s | %llu | %zu | %llu | %llu | %.4f | %.4f |\n", size, name, res.triangles, res.rounds,
               res.splits, res.bytes, t[repeat / 2], s[repeat / 2]);
    fflush(stdout);
}

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    size_t points = argc > 1 ? (size_t)atol(argv[1]) : 125000;
    int repeat = argc > 2 ? atoi(argv[2]) : 3;
    if (repeat < 1 || repeat > 16) repeat = 3;
    LeppMesh *whole = NULL;
    int32_t *part_of = NULL;
    if (rank == 0) {
        double t = MPI_Wtime();
        whole = random_mesh(points, 20261217);
        part_of = xmalloc(lepp_mesh_num_triangles(whole) * sizeof *part_of);
        MUST(whole, lepp_mpi_partition(whole, size, part_of));
        printf("<!-- %zu triangles, made and partitioned in %.2f s -->\n", lepp_mesh_num_triangles(whole),
               MPI_Wtime() - t);
    }
    struct rule all = {.kind = RULE_ALL, .name = "all"};
    struct rule random = {.kind = RULE_RANDOM, .name = "10% random", .fraction = 0.1, .seed = 42};
    struct rule corner = {.kind = RULE_NEAR, .name = "corner x5", .x = 0, .y = 0, .radius = 0};
    bench("all", whole, part_of, &all, 1, repeat);
    bench("10% random", whole, part_of, &random, 1, repeat);
    bench("corner x5", whole, part_of, &corner, 5, repeat);
    free(part_of), lepp_mesh_free(whole);
    MPI_Finalize();
    return 0;
}
