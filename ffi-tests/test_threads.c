/*
 * Thread safety as the header states it: distinct handles used from
 * different threads at the same time, and one handle read (const functions
 * only) from several threads at once. Every thread's result must equal the
 * single-threaded reference, bit for bit.
 */
#include <pthread.h>

#include "common.h"

#define THREADS 4
#define ROUNDS 7

typedef struct {
    size_t nv, nt;
    double checksum;
} Result;

/* Refinement loop on a handle of one's own: create, mark, refine, check. */
static Result refine_own_mesh(void) {
    LeppMesh *m = grid(8, 1, 1);
    uint32_t state = 2024u;
    int round;
    Result r;
    Snapshot s;
    size_t v;
    for (round = 0; round < ROUNDS; round++) {
        LeppRefineStats st;
        mark_random(m, &state, 4);
        CHECK_OK(lepp_mesh_mark_near(m, 0.25, 0.75, 0.01));
        st.size = sizeof st;
        CHECK_OK(lepp_mesh_refine(m, &st));
        assert(st.complete == 1);
        CHECK_OK(lepp_mesh_verify(m));
    }
    assert_conforming_unit_square(m);
    s = snapshot(m);
    r.nv = s.nv;
    r.nt = s.nt;
    r.checksum = 0.0;
    for (v = 0; v < s.nv; v++) r.checksum += (double)(v % 7 + 1) * s.xy[2 * v] - s.xy[2 * v + 1];
    snapshot_free(&s);
    lepp_mesh_free(m);
    return r;
}

static void *worker(void *arg) {
    Result *out = (Result *)arg;
    *out = refine_own_mesh();
    return NULL;
}

typedef struct {
    const LeppMesh *mesh;
    const Snapshot *expected;
    int ok;
} Reader;

/* Reads one shared handle over and over; compares with the expected view. */
static void *reader(void *arg) {
    Reader *r = (Reader *)arg;
    int k;
    for (k = 0; k < 50; k++) {
        LeppQuality q;
        Snapshot s = snapshot(r->mesh);
        assert_same(r->expected, &s);
        snapshot_free(&s);
        q.size = sizeof q;
        CHECK_OK(lepp_mesh_quality(r->mesh, &q));
        assert(q.num_triangles == r->expected->nt);
    }
    r->ok = 1;
    return NULL;
}

int main(void) {
    pthread_t threads[THREADS];
    Result results[THREADS];
    Reader readers[THREADS];
    Result reference = refine_own_mesh();
    LeppMesh *shared = grid(16, 0, 1);
    Snapshot expected;
    int i;

    for (i = 0; i < THREADS; i++) assert(pthread_create(&threads[i], NULL, worker, &results[i]) == 0);
    for (i = 0; i < THREADS; i++) assert(pthread_join(threads[i], NULL) == 0);
    for (i = 0; i < THREADS; i++) {
        assert(results[i].nv == reference.nv && results[i].nt == reference.nt);
        assert(results[i].checksum == reference.checksum);
    }
    printf("ok %d threads refining their own handles (%zu triangles each)\n", THREADS, reference.nt);
    tests_passed++;

    CHECK_OK(lepp_mesh_mark_all(shared));
    CHECK_OK(lepp_mesh_refine(shared, NULL));
    expected = snapshot(shared);
    for (i = 0; i < THREADS; i++) {
        readers[i].mesh = shared;
        readers[i].expected = &expected;
        readers[i].ok = 0;
        assert(pthread_create(&threads[i], NULL, reader, &readers[i]) == 0);
    }
    for (i = 0; i < THREADS; i++) {
        assert(pthread_join(threads[i], NULL) == 0);
        assert(readers[i].ok);
    }
    printf("ok %d threads reading one handle\n", THREADS);
    tests_passed++;
    snapshot_free(&expected);
    lepp_mesh_free(shared);

    printf("c threads: %d passed, 0 failed\n", tests_passed);
    return 0;
}
