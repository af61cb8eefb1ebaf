/* Instructions per new triangle of Lepp-Bisection, through the public C ABI.
 *
 * Run under callgrind with collection only inside lepp_mesh_refine (marking
 * and construction excluded), one workload per process:
 *
 *   valgrind --tool=callgrind --collect-atstart=no \
 *            --toggle-collect=lepp_mesh_refine ./count a|b|c
 *
 * (bench/instructions/run.sh does that and prints the table.) The workloads
 * are the refinement benchmark's (bench/refinement), on meshes made here:
 * the Delaunay triangulation (lepp_mesh_from_pslg) of an n x n grid of the
 * unit square whose interior points are moved by up to 0.3 h in x and y.
 *   a  every triangle of the 355 x 355 grid (250,632 triangles)
 *   b  10 % of its triangles, drawn with a fixed seed
 *   c  20 rounds of refining the triangles at a point, from the 33 x 33 grid
 *      (2,048 triangles)
 * Prints one line: the workload, triangles before and after. */
#include "lepp.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0x9E3779B97F4A7C15u;

/* splitmix64: a fixed sequence on every platform. */
static uint64_t next_u64(void) {
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

static double uniform(void) { return (double)(next_u64() >> 11) * (1.0 / 9007199254740992.0); }

static void check(enum LeppStatus s, LeppMesh *m, const char *what) {
    if (s != LEPP_OK) {
        char msg[512];
        lepp_mesh_last_error(m, msg, sizeof msg);
        fprintf(stderr, "%s: %s (%s)\n", what, lepp_status_str(s), msg);
        exit(1);
    }
}

static LeppMesh *jittered_grid(int n) {
    double h = 1.0 / (n - 1);
    double *xy = malloc(sizeof(double) * 2 * (size_t)n * (size_t)n);
    size_t k = 0;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++) {
            double x = i * h, y = j * h;
            if (i > 0 && i < n - 1 && j > 0 && j < n - 1) {
                x += (uniform() - 0.5) * 0.6 * h;
                y += (uniform() - 0.5) * 0.6 * h;
            }
            xy[k++] = x;
            xy[k++] = y;
        }
    }
    LeppMesh *m = NULL;
    check(lepp_mesh_from_pslg(xy, (size_t)n * (size_t)n, NULL, 0, NULL, NULL, 0, NULL, 0, 0, &m), NULL, "from_pslg");
    free(xy);
    return m;
}

int main(int argc, char **argv) {
    const char *w = argc > 1 ? argv[1] : "";
    LeppMesh *m = NULL;
    size_t before = 0;
    if (strcmp(w, "a") == 0 || strcmp(w, "b") == 0) {
        m = jittered_grid(355);
        before = lepp_mesh_num_triangles(m);
        if (w[0] == 'a') {
            check(lepp_mesh_mark_all(m), m, "mark_all");
        } else {
            /* 10 %: each triangle with probability 1/10, a fixed draw. */
            lepp_index_t *list = malloc(sizeof(lepp_index_t) * before);
            size_t n = 0;
            for (size_t t = 0; t < before; t++) {
                if (next_u64() % 10 == 0) list[n++] = (lepp_index_t)t;
            }
            check(lepp_mesh_mark(m, list, n), m, "mark");
            free(list);
        }
        check(lepp_mesh_refine(m, NULL), m, "refine");
    } else if (strcmp(w, "c") == 0) {
        m = jittered_grid(33);
        before = lepp_mesh_num_triangles(m);
        for (int round = 0; round < 20; round++) {
            check(lepp_mesh_mark_near(m, 0.3141, 0.2718, 0.0), m, "mark_near");
            check(lepp_mesh_refine(m, NULL), m, "refine");
        }
    } else {
        fprintf(stderr, "usage: count a|b|c\n");
        return 2;
    }
    printf("%s %zu %zu\n", w, before, lepp_mesh_num_triangles(m));
    lepp_mesh_free(m);
    return 0;
}
