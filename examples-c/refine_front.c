/*
 * refine_front.c: local refinement that follows a moving front, from C.
 *
 * A unit square with its four sides marked 1..4 is refined, round after
 * round, at the triangles a circle of growing radius passes through (marked
 * by a callback). After each round a P1 field is carried over to the new mesh
 * through the vertex parents and checked against the exact linear field, and
 * the side markers are checked to have survived every split.
 *
 *   cc -std=c11 -Iinclude examples-c/refine_front.c target/release/liblepp.a \
 *      -lpthread -ldl -lm -o refine_front && ./refine_front
 */
#include "lepp.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define CHECK(call)                                                                  \
    do {                                                                             \
        LeppStatus s_ = (call);                                                      \
        if (s_ != LEPP_OK) {                                                         \
            char msg_[256];                                                          \
            lepp_mesh_last_error(mesh, msg_, sizeof msg_);                           \
            fprintf(stderr, "%s failed: %s (%s)\n", #call, lepp_status_str(s_), msg_); \
            exit(1);                                                                 \
        }                                                                            \
    } while (0)

/* The front: a circle around (0.2, 0.3) of radius r. */
struct front {
    double r;
};

/* Marks a triangle whose corners lie on both sides of the circle. */
static int crosses_front(const double *xy, lepp_index_t triangle, void *user) {
    const struct front *f = user;
    int inside = 0;
    (void)triangle;
    for (int k = 0; k < 3; k++) {
        double dx = xy[2 * k] - 0.2, dy = xy[2 * k + 1] - 0.3;
        inside += dx * dx + dy * dy < f->r * f->r;
    }
    return inside > 0 && inside < 3;
}

static double field(double x, double y) { return 2.0 * x - 3.0 * y + 0.5; }

/* The side (1 bottom, 2 right, 3 top, 4 left) both endpoints lie on, or 0. */
static int side_of(const double *a, const double *b) {
    if (a[1] == 0.0 && b[1] == 0.0) return 1;
    if (a[0] == 1.0 && b[0] == 1.0) return 2;
    if (a[1] == 1.0 && b[1] == 1.0) return 3;
    if (a[0] == 0.0 && b[0] == 0.0) return 4;
    return 0;
}

int main(void) {
    /* 4x4 grid of squares, each cut into two triangles. */
    enum { N = 4 };
    double xy[2 * (N + 1) * (N + 1)];
    lepp_index_t tri[3 * 2 * N * N];
    for (int j = 0; j <= N; j++)
        for (int i = 0; i <= N; i++) {
            xy[2 * (j * (N + 1) + i)] = (double)i / N;
            xy[2 * (j * (N + 1) + i) + 1] = (double)j / N;
        }
    for (int j = 0, t = 0; j < N; j++)
        for (int i = 0; i < N; i++, t += 2) {
            lepp_index_t a = j * (N + 1) + i, b = a + 1, c = a + N + 2, d = a + N + 1;
            lepp_index_t two[6] = {a, b, c, a, c, d};
            for (int k = 0; k < 6; k++) tri[3 * t + k] = two[k];
        }
    LeppMesh *mesh = NULL;
    CHECK(lepp_mesh_from_triangles(xy, (N + 1) * (N + 1), tri, 2 * N * N, 0, &mesh));

    /* Edge markers: the side id on boundary edges, 0 inside. */
    size_t nt = lepp_mesh_num_triangles(mesh), nv = lepp_mesh_num_vertices(mesh);
    lepp_index_t *t3 = malloc(3 * nt * sizeof *t3), *nb = malloc(3 * nt * sizeof *nb);
    int32_t *marker = malloc(3 * nt * sizeof *marker);
    double *v = malloc(2 * nv * sizeof *v);
    CHECK(lepp_mesh_get_triangles(mesh, t3, nt));
    CHECK(lepp_mesh_get_neighbors(mesh, nb, nt));
    CHECK(lepp_mesh_get_vertices(mesh, v, nv));
    for (size_t t = 0; t < nt; t++)
        for (int i = 0; i < 3; i++)
            marker[3 * t + i] = nb[3 * t + i] < 0
                ? side_of(&v[2 * t3[3 * t + (i + 1) % 3]], &v[2 * t3[3 * t + (i + 2) % 3]]) : 0;
    CHECK(lepp_mesh_set_edge_markers(mesh, marker, nt));
    free(t3), free(nb), free(marker), free(v);

    double *u = malloc(nv * sizeof *u); /* the field on the current mesh */
    CHECK(lepp_mesh_get_vertices(mesh, (v = malloc(2 * nv * sizeof *v)), nv));
    for (size_t k = 0; k < nv; k++) u[k] = field(v[2 * k], v[2 * k + 1]);
    free(v);

    printf("round  radius  triangles  vertices  min angle  max |u - exact|\n");
    int failures = 0;
    for (int round = 1; round <= 12; round++) {
        struct front f = {0.05 * round};
        for (int pass = 0; pass < 3; pass++) { /* three bisections deep per round */
            CHECK(lepp_mesh_mark_by(mesh, crosses_front, &f));
            CHECK(lepp_mesh_refine(mesh, NULL));

            /* Carry u over: new vertices in index order from their edge's ends. */
            size_t nv_new = lepp_mesh_num_vertices(mesh);
            lepp_index_t *ab = malloc(2 * nv_new * sizeof *ab);
            CHECK(lepp_mesh_get_vertex_parents(mesh, ab, nv_new));
            u = realloc(u, nv_new * sizeof *u);
            for (size_t k = nv; k < nv_new; k++) u[k] = 0.5 * (u[ab[2 * k]] + u[ab[2 * k + 1]]);
            free(ab);
            nv = nv_new;
        }
        nt = lepp_mesh_num_triangles(mesh);
        v = malloc(2 * nv * sizeof *v);
        t3 = malloc(3 * nt * sizeof *t3);
        nb = malloc(3 * nt * sizeof *nb);
        marker = malloc(3 * nt * sizeof *marker);
        CHECK(lepp_mesh_get_vertices(mesh, v, nv));
        CHECK(lepp_mesh_get_triangles(mesh, t3, nt));
        CHECK(lepp_mesh_get_neighbors(mesh, nb, nt));
        CHECK(lepp_mesh_get_edge_markers(mesh, marker, nt));
        double err = 0.0;
        for (size_t k = 0; k < nv; k++) err = fmax(err, fabs(u[k] - field(v[2 * k], v[2 * k + 1])));
        for (size_t t = 0; t < nt; t++)
            for (int i = 0; i < 3; i++) {
                int want = nb[3 * t + i] < 0
                    ? side_of(&v[2 * t3[3 * t + (i + 1) % 3]], &v[2 * t3[3 * t + (i + 2) % 3]]) : 0;
                if (marker[3 * t + i] != want) failures++;
            }
        LeppQuality q = {.size = sizeof q};
        CHECK(lepp_mesh_quality(mesh, &q));
        printf("%5d  %6.2f  %9zu  %8zu  %9.2f  %15.2e\n", round, f.r, nt, nv, q.min_angle.min, err);
        if (err > 1e-12) failures++;
        free(v), free(t3), free(nb), free(marker);
    }
    CHECK(lepp_mesh_verify(mesh));
    free(u);
    lepp_mesh_free(mesh);
    if (failures) {
        printf("FAILED: %d checks\n", failures);
        return 1;
    }
    printf("markers kept on every boundary edge, field carried exactly: ok\n");
    return 0;
}
