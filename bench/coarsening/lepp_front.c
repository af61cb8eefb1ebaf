/*
 * lepp_front.c: the moving front of mfem_front.py, with lepp (conforming
 * Lepp-Bisection + coarsening) instead of MFEM's nonconforming refinement.
 *
 * The same 16x16 triangle grid of the unit square, the same circle (radius
 * 0.25, centre (0.3 + 0.4 s / (steps - 1), 0.5)), the same criteria: refine a
 * triangle whose centre is within band * 2^(L - level) / 4 of the front while
 * its level is below L, coarsen where it is farther than 4 * band. MFEM's
 * level is one red refinement (area / 4); lepp bisects (area / 2), so a
 * triangle's level here is log4(A0 / A), A0 the grid's triangle area. Timed
 * like the MFEM script: the refine and coarsen calls only, not the marking.
 *
 *   lepp_front STEPS MAX_LEVEL
 */
#define _POSIX_C_SOURCE 199309L
#include "lepp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define N0 16
static const double R = 0.25, BAND = 0.02, A0 = 0.5 / (N0 * N0);

struct front {
    double cx, cy;
    int max_level;
};

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double level_of(const double *xy) {
    double a = 0.5 * fabs((xy[2] - xy[0]) * (xy[5] - xy[1]) - (xy[4] - xy[0]) * (xy[3] - xy[1]));
    return floor(log(A0 / a) / log(4.0) + 1e-9);
}

static double dist(const struct front *f, const double *xy) {
    double x = (xy[0] + xy[2] + xy[4]) / 3, y = (xy[1] + xy[3] + xy[5]) / 3;
    return fabs(hypot(x - f->cx, y - f->cy) - R);
}

static int refine_here(const double *xy, lepp_index_t t, void *user) {
    const struct front *f = user;
    double lvl = level_of(xy);
    (void)t;
    return lvl < f->max_level && dist(f, xy) < BAND * pow(2.0, f->max_level - lvl) / 4;
}

static int coarsen_here(const double *xy, lepp_index_t t, void *user) {
    (void)t;
    return dist(user, xy) > 4 * BAND;
}

int main(int argc, char **argv) {
    int steps = argc > 1 ? atoi(argv[1]) : 100, max_level = argc > 2 ? atoi(argv[2]) : 7;
    double xy[2 * (N0 + 1) * (N0 + 1)];
    lepp_index_t tri[6 * N0 * N0];
    for (int j = 0; j <= N0; j++)
        for (int i = 0; i <= N0; i++) {
            xy[2 * (j * (N0 + 1) + i)] = (double)i / N0;
            xy[2 * (j * (N0 + 1) + i) + 1] = (double)j / N0;
        }
    for (int j = 0; j < N0; j++)
        for (int i = 0; i < N0; i++) {
            lepp_index_t a = j * (N0 + 1) + i, b = a + 1, d = a + N0 + 1, c = d + 1, *t = tri + 6 * (j * N0 + i);
            t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
        }
    LeppMesh *mesh = NULL;
    if (lepp_mesh_from_triangles(xy, (N0 + 1) * (N0 + 1), tri, 2 * N0 * N0, 0, &mesh) != LEPP_OK) return 1;
    double t_ref = 0, t_der = 0, min_angle = 90;
    size_t touched = 0, lo = (size_t)-1, hi = 0, sum = 0;
    for (int s = 0; s < steps; s++) {
        struct front f = {0.3 + 0.4 * s / (steps > 1 ? steps - 1 : 1), 0.5, max_level};
        for (int k = 0; k < 4 * max_level; k++) {
            if (lepp_mesh_mark_by(mesh, refine_here, &f) != LEPP_OK) return 1;
            if (lepp_mesh_num_marked(mesh) == 0) break;
            size_t ne0 = lepp_mesh_num_triangles(mesh);
            double t0 = now();
            if (lepp_mesh_refine(mesh, NULL) != LEPP_OK) return 1;
            t_ref += now() - t0;
            touched += lepp_mesh_num_triangles(mesh) - ne0;
        }
        if (lepp_mesh_mark_coarsen_by(mesh, coarsen_here, &f) != LEPP_OK) return 1;
        size_t ne0 = lepp_mesh_num_triangles(mesh);
        double t0 = now();
        if (lepp_mesh_coarsen(mesh, NULL) != LEPP_OK) return 1;
        t_der += now() - t0;
        touched += ne0 - lepp_mesh_num_triangles(mesh);
        size_t ne = lepp_mesh_num_triangles(mesh);
        lo = ne < lo ? ne : lo;
        hi = ne > hi ? ne : hi;
        sum += ne;
        LeppQuality q;
        memset(&q, 0, sizeof q);
        q.size = sizeof q;
        if (lepp_mesh_quality(mesh, &q) != LEPP_OK) return 1;
        if (q.min_angle.min < min_angle) min_angle = q.min_angle.min;
    }
    if (lepp_mesh_verify(mesh) != LEPP_OK) return 1;
    printf("lepp front: %d steps, elements min/mean/max %zu/%zu/%zu, refine %.3f s, coarsen %.3f s, per adapt step "
           "%.3f ms, per element touched %.0f ns, smallest angle %.2f\n",
           steps, lo, sum / (size_t)steps, hi, t_ref, t_der, (t_ref + t_der) / steps * 1e3,
           (t_ref + t_der) / (double)(touched ? touched : 1) * 1e9, min_angle);
    lepp_mesh_free(mesh);
    return 0;
}
