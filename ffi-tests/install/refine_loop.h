/* The small refine loop every outside project of ffi-tests/install/run.sh
 * runs: the unit square as two triangles, every triangle marked and bisected
 * ROUNDS times (Lepp-Bisection of a uniform mark set doubles the triangles),
 * the counts checked through the API. Returns the number of failed checks and
 * prints "NAME: N passed, M failed". Header only: each project includes it. */
#ifndef LEPP_INSTALL_REFINE_LOOP_H
#define LEPP_INSTALL_REFINE_LOOP_H
#include <stdio.h>
#include "lepp.h"

#define LEPP_LOOP_ROUNDS 6

static int lepp_loop_check(int ok, const char *what, int *passed) {
    if (ok) {
        ++*passed;
        return 0;
    }
    fprintf(stderr, "FAILED: %s\n", what);
    return 1;
}

static int lepp_refine_loop(const char *name) {
    /* Vertices after each round: 4, then 5, 9, 13, 25, 41, 81 (the square's
     * bisections alternate between the diagonals and the sides). */
    static const size_t vertices[LEPP_LOOP_ROUNDS + 1] = {4, 5, 9, 13, 25, 41, 81};
    const double xy[] = {0, 0, 1, 0, 1, 1, 0, 1};
    const lepp_index_t tri[] = {0, 1, 2, 0, 2, 3};
    int passed = 0, failed = 0;
    LeppMesh *mesh = NULL;
    failed += lepp_loop_check(lepp_version() == LEPP_VERSION, "lepp_version() == LEPP_VERSION (header and library of one release)", &passed);
    failed += lepp_loop_check(lepp_mesh_from_triangles(xy, 4, tri, 2, 0, &mesh) == LEPP_OK && mesh != NULL,
                              "lepp_mesh_from_triangles", &passed);
    if (mesh == NULL) {
        printf("%s: %d passed, %d failed\n", name, passed, failed);
        return failed;
    }
    for (int round = 1; round <= LEPP_LOOP_ROUNDS; ++round) {
        size_t nt = lepp_mesh_num_triangles(mesh);
        LeppRefineStats st = {.size = sizeof st};
        failed += lepp_loop_check(lepp_mesh_mark_all(mesh) == LEPP_OK, "lepp_mesh_mark_all", &passed);
        failed += lepp_loop_check(lepp_mesh_refine(mesh, &st) == LEPP_OK, "lepp_mesh_refine", &passed);
        failed += lepp_loop_check(lepp_mesh_num_triangles(mesh) == 2 * nt, "triangles doubled", &passed);
        failed += lepp_loop_check(lepp_mesh_num_vertices(mesh) == vertices[round], "vertex count", &passed);
        failed += lepp_loop_check(st.complete != 0, "stats.complete", &passed);
        failed += lepp_loop_check(lepp_mesh_verify(mesh) == LEPP_OK, "lepp_mesh_verify", &passed);
    }
    /* A failing call: a status and a message, the mesh unchanged. */
    lepp_index_t bad = 1000000;
    failed += lepp_loop_check(lepp_mesh_mark(mesh, &bad, 1) == LEPP_ERR_INDEX_OUT_OF_RANGE, "bad mark refused", &passed);
    char msg[256] = "";
    failed += lepp_loop_check(lepp_mesh_last_error(mesh, msg, sizeof msg) > 0, "last error message", &passed);
    lepp_mesh_free(mesh);
    printf("%s: %d passed, %d failed\n", name, passed, failed);
    return failed;
}
#endif
