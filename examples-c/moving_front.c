/*
 * moving_front.c: refinement ahead of a moving front and coarsening behind
 * it, from C.
 *
 * A circle of radius 0.25 moves across the unit square in 200 time steps.
 * Each step first coarsens the triangles far from the front (marked by a
 * callback; lepp_mesh_coarsen() undoes the bisections whose children are all
 * marked, as many levels as the marks allow), restricting a P1 field to the
 * coarser mesh by injection (lepp_mesh_restrict_p1), then refines the
 * triangles near the front to the target size, carrying the field over
 * through the vertex parents. The field is linear, so both transfers must be
 * exact; the mesh must stay conforming and its size bounded. Prints one line
 * per step (triangles, vertices removed and added, time of the adapt step,
 * smallest angle) and, given a directory, writes SVG frames there.
 *
 *   cc -std=c11 -O2 -Iinclude examples-c/moving_front.c target/release/liblepp.a \
 *      -lpthread -ldl -lm -o moving_front && ./moving_front [frames-dir]
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include "lepp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CHECK(call)                                                                    \
    do {                                                                               \
        LeppStatus s_ = (call);                                                        \
        if (s_ != LEPP_OK) {                                                           \
            char msg_[256];                                                            \
            lepp_mesh_last_error(mesh, msg_, sizeof msg_);                             \
            fprintf(stderr, "%s failed: %s (%s)\n", #call, lepp_status_str(s_), msg_); \
            exit(1);                                                                   \
        }                                                                              \
    } while (0)

#define STEPS 200
#define GRID 16
#define BAND 0.03           /* refine within this distance of the front */
#define TARGET_AREA 1.5e-4  /* ... down to this area */
#define FAR (2.5 * BAND)    /* coarsen beyond this distance */

struct front {
    double cx, cy, r;
};

static double distance_to_front(const struct front *f, const double *xy) {
    double d = INFINITY;
    for (int k = 0; k < 3; k++) {
        double dx = xy[2 * k] - f->cx, dy = xy[2 * k + 1] - f->cy;
        double e = fabs(sqrt(dx * dx + dy * dy) - f->r);
        if (e < d) d = e;
    }
    /* Corners on both sides: the front crosses the triangle. */
    int inside = 0;
    for (int k = 0; k < 3; k++) {
        double dx = xy[2 * k] - f->cx, dy = xy[2 * k + 1] - f->cy;
        inside += dx * dx + dy * dy < f->r * f->r;
    }
    return inside == 0 || inside == 3 ? d : 0.0;
}

static double area(const double *xy) {
    return 0.5 * ((xy[2] - xy[0]) * (xy[5] - xy[1]) - (xy[4] - xy[0]) * (xy[3] - xy[1]));
}

static int near_and_large(const double *xy, lepp_index_t t, void *user) {
    (void)t;
    return distance_to_front(user, xy) < BAND && area(xy) > TARGET_AREA;
}

static int far(const double *xy, lepp_index_t t, void *user) {
    (void)t;
    return distance_to_front(user, xy) > FAR;
}

static double field(double x, double y) { return 2.0 * x - 3.0 * y + 1.0; }

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    const char *frames = argc > 1 ? argv[1] : NULL;
    double xy[2 * (GRID + 1) * (GRID + 1)];
    lepp_index_t tri[6 * GRID * GRID];
    for (int j = 0; j <= GRID; j++)
        for (int i = 0; i <= GRID; i++) {
            xy[2 * (j * (GRID + 1) + i)] = (double)i / GRID;
            xy[2 * (j * (GRID + 1) + i) + 1] = (double)j / GRID;
        }
    for (int j = 0; j < GRID; j++)
        for (int i = 0; i < GRID; i++) {
            lepp_index_t a = j * (GRID + 1) + i, b = a + 1, d = a + GRID + 1, c = d + 1, *t = tri + 6 * (j * GRID + i);
            t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
        }
    LeppMesh *mesh = NULL;
    CHECK(lepp_mesh_from_triangles(xy, (GRID + 1) * (GRID + 1), tri, 2 * GRID * GRID, 0, &mesh));
    size_t nv = lepp_mesh_num_vertices(mesh), cap = 0;
    double *u = NULL, *coords = NULL, *coarse = NULL;
    lepp_index_t *parents = NULL;
    /* Buffers grow with the mesh; `cap` counts vertices. */
#define RESERVE(n)                                                           \
    do {                                                                     \
        if ((n) > cap) {                                                     \
            cap = 2 * (n);                                                   \
            u = realloc(u, cap * sizeof *u);                                 \
            coords = realloc(coords, 2 * cap * sizeof *coords);              \
            coarse = realloc(coarse, cap * sizeof *coarse);                  \
            parents = realloc(parents, 2 * cap * sizeof *parents);           \
            if (!u || !coords || !coarse || !parents) return 1;              \
        }                                                                    \
    } while (0)
    RESERVE(nv);
    CHECK(lepp_mesh_get_vertices(mesh, coords, nv));
    for (size_t v = 0; v < nv; v++) u[v] = field(coords[2 * v], coords[2 * v + 1]);

    size_t max_triangles = 0, min_triangles = (size_t)-1;
    double adapt_total = 0, lepp_total = 0, worst_error = 0, min_angle = 90;
    size_t touched_total = 0;
    printf("step triangles removed added adapt_us coarsen_refine_us min_angle\n");
    for (int step = 0; step < STEPS; step++) {
        struct front f = {0.1 + 0.8 * step / (STEPS - 1), 0.35 + 0.3 * step / (STEPS - 1), 0.25};
        double t0 = now();
        /* Coarsen behind the front; restrict the field by injection. */
        LeppCoarsenStats cs = {sizeof cs, 0, 0, 0, 0, 0, 0, 0};
        CHECK(lepp_mesh_mark_coarsen_by(mesh, far, &f));
        double c0 = now();
        CHECK(lepp_mesh_coarsen(mesh, &cs));
        double in_lepp = now() - c0;
        size_t nv1 = lepp_mesh_num_vertices(mesh);
        CHECK(lepp_mesh_restrict_p1(mesh, u, nv, coarse, cap));
        for (size_t v = 0; v < nv1; v++) u[v] = coarse[v];
        nv = nv1;
        /* Refine ahead of it, to the target size; prolong through the parents. */
        size_t added = 0;
        for (int round = 0; round < 12; round++) {
            CHECK(lepp_mesh_mark_by(mesh, near_and_large, &f));
            if (lepp_mesh_num_marked(mesh) == 0) break;
            double r0 = now();
            CHECK(lepp_mesh_refine(mesh, NULL));
            in_lepp += now() - r0;
            nv1 = lepp_mesh_num_vertices(mesh);
            RESERVE(nv1);
            CHECK(lepp_mesh_get_vertex_parents(mesh, parents, nv1));
            for (size_t v = nv; v < nv1; v++) u[v] = 0.5 * (u[parents[2 * v]] + u[parents[2 * v + 1]]);
            added += nv1 - nv;
            nv = nv1;
        }
        double dt = now() - t0;
        adapt_total += dt;
        lepp_total += in_lepp;
        /* Elements touched: each removed vertex merged 4 into 2, each new one split 2 into 4. */
        touched_total += 6 * (cs.vertices_removed + added);
        /* Checks (outside the timer): the field, conformity, the angles. */
        CHECK(lepp_mesh_get_vertices(mesh, coords, nv));
        for (size_t v = 0; v < nv; v++) {
            double e = fabs(u[v] - field(coords[2 * v], coords[2 * v + 1]));
            if (e > worst_error) worst_error = e;
        }
        CHECK(lepp_mesh_verify(mesh));
        LeppQuality q;
        memset(&q, 0, sizeof q);
        q.size = sizeof q;
        CHECK(lepp_mesh_quality(mesh, &q));
        if (q.min_angle.min < min_angle) min_angle = q.min_angle.min;
        size_t nt = lepp_mesh_num_triangles(mesh);
        if (nt > max_triangles) max_triangles = nt;
        if (step >= 20 && nt < min_triangles) min_triangles = nt;
        printf("%d %zu %zu %zu %.1f %.1f %.2f\n", step, nt, cs.vertices_removed, added, dt * 1e6, in_lepp * 1e6,
               q.min_angle.min);
        if (frames && step % 66 == 0) {
            char path[512];
            snprintf(path, sizeof path, "%s/moving-front-%03d.svg", frames, step);
            CHECK(lepp_mesh_write(mesh, path));
        }
    }
    int ok = worst_error < 1e-12 && max_triangles < 12000 && max_triangles < 2 * min_triangles && min_angle >= 22.5;
    printf("moving_front: %d steps, triangles %zu..%zu after step 20, mean adapt step %.1f us (marking included), "
           "%.1f us in lepp_mesh_coarsen + lepp_mesh_refine, %.0f ns per element touched (%zu), smallest angle %.2f, "
           "field error %.1e: %s\n",
           STEPS, min_triangles, max_triangles, adapt_total / STEPS * 1e6, lepp_total / STEPS * 1e6,
           lepp_total * 1e9 / (double)touched_total, touched_total, min_angle, worst_error, ok ? "ok" : "FAILED");
    free(u);
    free(coords);
    free(coarse);
    free(parents);
    lepp_mesh_free(mesh);
    return ok ? 0 : 1;
}
