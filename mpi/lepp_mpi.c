/*
 * lepp_mpi.c: the MPI layer of partitioned Lepp-Bisection (include/lepp_mpi.h).
 *
 * Shipped as source and compiled by the user's mpicc, because MPI
 * implementations are not ABI-compatible and liblepp must stay free of MPI:
 *
 *   mpicc -O2 -std=c11 -Iinclude -c mpi/lepp_mpi.c               # geometric partitioner
 *   mpicc -O2 -std=c11 -Iinclude -DLEPP_WITH_METIS -c mpi/lepp_mpi.c   # + METIS (link -lmetis)
 *
 * Standard MPI calls only (MPI 2.2: the fixed-size integer types). Every
 * collective function follows one pattern:
 * do the local work and the local checks, collecting a fault in a `struct
 * outcome` instead of returning early; agree on the outcome (agree():
 * one MPI_Allreduce, plus two broadcasts when something failed) before any
 * rank posts a receive that depends on the others being well; so a fault
 * anywhere is an error everywhere, never a rank left waiting.
 *
 * Nothing here writes to stdout or stderr: the messages go to
 * lepp_mpi_last_error().
 */
#include "lepp_mpi.h"

#include <inttypes.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef LEPP_WITH_METIS
#include <metis.h>
#endif

/* Tags on the duplicated communicator: one per kind of message. */
enum { TAG_HEADER = 1, TAG_XY, TAG_TRI, TAG_EMARK, TAG_TMARK, TAG_GID, TAG_SHARED, TAG_SRANK, TAG_IDS, TAG_SPLITS };

enum { MSG_CAP = 1024 };

/* ------------------------------------------------------------------------ */
/* Errors: a local outcome, agreed on by every rank                         */
/* ------------------------------------------------------------------------ */

static _Thread_local char last_error[2 * MSG_CAP]; /* room for a prefix and a rank's message */

size_t lepp_mpi_last_error(char *buf, size_t capacity) {
    size_t len = strlen(last_error);
    if (buf != NULL && capacity > 0) {
        size_t n = len < capacity - 1 ? len : capacity - 1;
        memcpy(buf, last_error, n);
        buf[n] = '\0';
    }
    return len;
}

/* The first fault of this rank in the current call (status LEPP_OK: none). */
struct outcome {
    int status;
    char msg[MSG_CAP];
};

/* Records a fault unless one is already recorded: the first cause is the one to report. */
static void fail(struct outcome *o, int status, const char *fmt, ...) {
    if (o->status != LEPP_OK) return;
    o->status = status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(o->msg, sizeof o->msg, fmt, ap);
    va_end(ap);
}

/* A failed lepp call: its status and lepp's own message (NULL mesh: the thread's message). */
static void fail_lepp(struct outcome *o, const LeppMesh *mesh, int status, const char *call) {
    char msg[MSG_CAP - 64];
    lepp_mesh_last_error(mesh, msg, sizeof msg);
    fail(o, status, "%s: %s (%s)", call, lepp_status_str(status), msg);
}

/* Records a lepp call's failure; returns whether it succeeded. */
static int lepp_ok(struct outcome *o, const LeppMesh *mesh, int status, const char *call) {
    if (status != LEPP_OK) fail_lepp(o, mesh, status, call);
    return status == LEPP_OK;
}

static void *alloc_or_fail(struct outcome *o, size_t count, size_t each) {
    if (count != 0 && each > SIZE_MAX / count) {
        fail(o, LEPP_ERR_TOO_LARGE, "%zu elements of %zu bytes overflow size_t", count, each);
        return NULL;
    }
    void *p = malloc(count != 0 && each != 0 ? count * each : 1);
    if (p == NULL) fail(o, LEPP_ERR_TOO_LARGE, "out of memory (%zu bytes)", count * each);
    return p;
}

static int comm_rank(MPI_Comm comm) {
    int r;
    MPI_Comm_rank(comm, &r);
    return r;
}

static int comm_size(MPI_Comm comm) {
    int s;
    MPI_Comm_size(comm, &s);
    return s;
}

/*
 * Collective: every rank learns whether any rank failed. If one did, every
 * rank returns the status of the lowest failing rank, and its last-error
 * message is its own fault or, where it did nothing wrong, that rank's
 * message. One MPI_Allreduce when all is well.
 */
static int agree(MPI_Comm comm, const struct outcome *o, const char *fn) {
    int rank = comm_rank(comm), size = comm_size(comm);
    int mine = o->status != LEPP_OK ? rank : size, first;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == size) return LEPP_OK;
    int status = o->status;
    char msg[MSG_CAP];
    memcpy(msg, o->msg, sizeof msg);
    MPI_Bcast(&status, 1, MPI_INT, first, comm);
    MPI_Bcast(msg, (int)sizeof msg, MPI_CHAR, first, comm);
    msg[MSG_CAP - 1] = '\0';
    if (o->status != LEPP_OK)
        snprintf(last_error, sizeof last_error, "%s: rank %d: %s", fn, rank, o->msg);
    else
        snprintf(last_error, sizeof last_error, "%s: failed on rank %d (not here): %s", fn, first, msg);
    return status;
}

/* MPI counts are int: a message longer than INT_MAX elements is refused, not truncated. */
static int mpi_count(struct outcome *o, size_t n, int *out) {
    if (n > (size_t)INT_MAX) {
        fail(o, LEPP_ERR_TOO_LARGE, "a message of %zu elements exceeds MPI's int count", n);
        *out = 0;
        return 0;
    }
    *out = (int)n;
    return 1;
}

/* The communicator of one call: a duplicate, so our messages never match the caller's. */
static MPI_Comm private_comm(MPI_Comm comm) {
    MPI_Comm dup;
    MPI_Comm_dup(comm, &dup);
    return dup;
}

/* Ends a call: frees the duplicate, returns the agreed status. */
static int finish(MPI_Comm *dup, int status) {
    MPI_Comm_free(dup);
    return status;
}

/* ------------------------------------------------------------------------ */
/* A part as flat arrays (indices in the handle's base)                     */
/* ------------------------------------------------------------------------ */

/* What a part handle holds, in the arrays that travel between ranks. */
struct part_arrays {
    int64_t base, nv, nt, ns; /* index base; vertices, triangles, shared edges */
    double *xy;               /* 2 nv */
    lepp_index_t *tri;        /* 3 nt, handle's base */
    int32_t *emark, *tmark;   /* 3 nt, nt */
    uint64_t *gid;            /* nv */
    lepp_index_t *shared;     /* 2 ns, handle's base */
    int32_t *srank;           /* ns */
};

static void part_arrays_free(struct part_arrays *a) {
    free(a->xy), free(a->tri), free(a->emark), free(a->tmark), free(a->gid), free(a->shared), free(a->srank);
    memset(a, 0, sizeof *a);
}

/* Allocates the arrays for the counts already in `a`. */
static int part_arrays_alloc(struct part_arrays *a, struct outcome *o) {
    size_t nv = (size_t)a->nv, nt = (size_t)a->nt, ns = (size_t)a->ns;
    a->xy = alloc_or_fail(o, 2 * nv, sizeof *a->xy);
    a->tri = alloc_or_fail(o, 3 * nt, sizeof *a->tri);
    a->emark = alloc_or_fail(o, 3 * nt, sizeof *a->emark);
    a->tmark = alloc_or_fail(o, nt, sizeof *a->tmark);
    a->gid = alloc_or_fail(o, nv, sizeof *a->gid);
    a->shared = alloc_or_fail(o, 2 * ns, sizeof *a->shared);
    a->srank = alloc_or_fail(o, ns, sizeof *a->srank);
    return o->status == LEPP_OK;
}

/* Reads a partitioned handle into arrays. */
static int part_arrays_read(const LeppMesh *m, struct part_arrays *a, struct outcome *o) {
    size_t ns = 0;
    memset(a, 0, sizeof *a);
    if (!lepp_ok(o, m, lepp_mesh_num_shared_edges(m, &ns), "lepp_mesh_num_shared_edges")) return 0;
    size_t nv = lepp_mesh_num_vertices(m), nt = lepp_mesh_num_triangles(m);
    a->base = lepp_mesh_index_base(m), a->nv = (int64_t)nv, a->nt = (int64_t)nt, a->ns = (int64_t)ns;
    if (!part_arrays_alloc(a, o)) return 0;
    return lepp_ok(o, m, lepp_mesh_get_vertices(m, a->xy, nv), "lepp_mesh_get_vertices") &&
           lepp_ok(o, m, lepp_mesh_get_triangles(m, a->tri, nt), "lepp_mesh_get_triangles") &&
           lepp_ok(o, m, lepp_mesh_get_edge_markers(m, a->emark, nt), "lepp_mesh_get_edge_markers") &&
           lepp_ok(o, m, lepp_mesh_get_triangle_markers(m, a->tmark, nt), "lepp_mesh_get_triangle_markers") &&
           lepp_ok(o, m, lepp_mesh_get_global_ids(m, a->gid, nv), "lepp_mesh_get_global_ids") &&
           lepp_ok(o, m, lepp_mesh_get_shared_edges(m, a->shared, a->srank, ns), "lepp_mesh_get_shared_edges");
}

/* A new partitioned handle of rank `rank` from arrays; NULL (and a fault) on failure. */
static LeppMesh *part_arrays_build(const struct part_arrays *a, int rank, struct outcome *o) {
    LeppMesh *m = NULL;
    int s = lepp_mesh_from_triangles_with_markers(a->xy, (size_t)a->nv, a->tri, (size_t)a->nt, a->emark, a->tmark,
                                                  (int32_t)a->base, &m);
    if (!lepp_ok(o, NULL, s, "lepp_mesh_from_triangles_with_markers")) return NULL;
    s = lepp_mesh_set_partition(m, rank, a->gid, (size_t)a->nv, a->shared, a->srank, (size_t)a->ns);
    if (!lepp_ok(o, m, s, "lepp_mesh_set_partition")) {
        lepp_mesh_free(m);
        return NULL;
    }
    return m;
}

/*
 * Sends a part: a header (status first, so that a failure on the sending
 * side still releases the receiver) and, if the status is LEPP_OK, the arrays.
 */
static void part_arrays_send(const struct part_arrays *a, int status, int to, MPI_Comm comm) {
    int64_t header[5] = {status, a->base, a->nv, a->nt, a->ns};
    MPI_Send(header, 5, MPI_INT64_T, to, TAG_HEADER, comm);
    if (status != LEPP_OK) return;
    /* Counts were checked against INT_MAX by the sender (part_arrays_sendable). */
    MPI_Send(a->xy, (int)(2 * a->nv), MPI_DOUBLE, to, TAG_XY, comm);
    MPI_Send(a->tri, (int)(3 * a->nt), MPI_INT32_T, to, TAG_TRI, comm);
    MPI_Send(a->emark, (int)(3 * a->nt), MPI_INT32_T, to, TAG_EMARK, comm);
    MPI_Send(a->tmark, (int)a->nt, MPI_INT32_T, to, TAG_TMARK, comm);
    MPI_Send(a->gid, (int)a->nv, MPI_UINT64_T, to, TAG_GID, comm);
    MPI_Send(a->shared, (int)(2 * a->ns), MPI_INT32_T, to, TAG_SHARED, comm);
    MPI_Send(a->srank, (int)a->ns, MPI_INT32_T, to, TAG_SRANK, comm);
}

/* Whether every array of `a` fits one MPI message. */
static int part_arrays_sendable(const struct part_arrays *a, struct outcome *o) {
    int n;
    return mpi_count(o, 2 * (size_t)a->nv, &n) && mpi_count(o, 3 * (size_t)a->nt, &n) &&
           mpi_count(o, 2 * (size_t)a->ns, &n);
}

/*
 * Receives what part_arrays_send sent. Returns the sender's status (its
 * fault is in its own outcome; here it only means "no arrays follow").
 */
static int part_arrays_recv(struct part_arrays *a, int from, MPI_Comm comm) {
    int64_t header[5];
    memset(a, 0, sizeof *a);
    MPI_Recv(header, 5, MPI_INT64_T, from, TAG_HEADER, comm, MPI_STATUS_IGNORE);
    if (header[0] != LEPP_OK) return (int)header[0];
    a->base = header[1], a->nv = header[2], a->nt = header[3], a->ns = header[4];
    /* Out of memory half-way through a protocol: nothing sensible is left to agree on. */
    struct outcome mine = {LEPP_OK, ""};
    if (!part_arrays_alloc(a, &mine)) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    MPI_Recv(a->xy, (int)(2 * a->nv), MPI_DOUBLE, from, TAG_XY, comm, MPI_STATUS_IGNORE);
    MPI_Recv(a->tri, (int)(3 * a->nt), MPI_INT32_T, from, TAG_TRI, comm, MPI_STATUS_IGNORE);
    MPI_Recv(a->emark, (int)(3 * a->nt), MPI_INT32_T, from, TAG_EMARK, comm, MPI_STATUS_IGNORE);
    MPI_Recv(a->tmark, (int)a->nt, MPI_INT32_T, from, TAG_TMARK, comm, MPI_STATUS_IGNORE);
    MPI_Recv(a->gid, (int)a->nv, MPI_UINT64_T, from, TAG_GID, comm, MPI_STATUS_IGNORE);
    MPI_Recv(a->shared, (int)(2 * a->ns), MPI_INT32_T, from, TAG_SHARED, comm, MPI_STATUS_IGNORE);
    MPI_Recv(a->srank, (int)a->ns, MPI_INT32_T, from, TAG_SRANK, comm, MPI_STATUS_IGNORE);
    return LEPP_OK;
}

/* ------------------------------------------------------------------------ */
/* Checks shared by the collective calls                                    */
/* ------------------------------------------------------------------------ */

/* The handle is a part whose rank is this rank in comm. */
static int check_own_rank(const LeppMesh *part, MPI_Comm comm, struct outcome *o) {
    int32_t prank = -1;
    if (part == NULL) {
        fail(o, LEPP_ERR_NULL_ARGUMENT, "the part is NULL");
        return 0;
    }
    if (!lepp_ok(o, part, lepp_mesh_partition_rank(part, &prank), "lepp_mesh_partition_rank")) return 0;
    if (prank < 0) {
        fail(o, LEPP_ERR_PARTITION, "the mesh is not a part (lepp_mesh_set_partition was not called)");
        return 0;
    }
    if (prank != comm_rank(comm)) {
        fail(o, LEPP_ERR_PARTITION, "the part says it is rank %d", (int)prank);
        return 0;
    }
    return 1;
}

/* The neighbour ranks of a part (ascending), checked to be ranks of comm; *n of them. */
static int32_t *neighbor_ranks(const LeppMesh *part, MPI_Comm comm, size_t *n, struct outcome *o) {
    *n = 0;
    if (!lepp_ok(o, part, lepp_mesh_num_neighbor_ranks(part, n), "lepp_mesh_num_neighbor_ranks")) return NULL;
    int32_t *r = alloc_or_fail(o, *n, sizeof *r);
    if (r == NULL ||
        !lepp_ok(o, part, lepp_mesh_get_neighbor_ranks(part, r, *n), "lepp_mesh_get_neighbor_ranks")) {
        free(r), *n = 0;
        return NULL;
    }
    int size = comm_size(comm);
    for (size_t k = 0; k < *n; k++)
        if (r[k] < 0 || r[k] >= size) {
            fail(o, LEPP_ERR_PARTITION, "neighbour rank %d is out of range (the communicator has %d ranks)",
                 (int)r[k], size);
            free(r), *n = 0;
            return NULL;
        }
    return r;
}

/*
 * Collective: each rank tells every other how many edges it shares with it
 * (an all-to-all of P integers: a rank cannot know who lists it otherwise)
 * and checks that the numbers are the same both ways, so that every later
 * receive has its send. `mine` holds this rank's numbers (size entries), or
 * is NULL after a local fault: it then sends -1s, which nobody checks
 * against. `what` names the numbers in the message.
 */
static void exchange_counts(const int64_t *mine, int64_t *theirs, const char *what, MPI_Comm comm,
                            struct outcome *o) {
    int size = comm_size(comm), rank = comm_rank(comm);
    int64_t *send = malloc((size_t)size * sizeof *send);
    if (send == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE); /* P integers: nothing left to agree with */
    for (int r = 0; r < size; r++) send[r] = mine != NULL ? mine[r] : -1;
    MPI_Alltoall(send, 1, MPI_INT64_T, theirs, 1, MPI_INT64_T, comm);
    free(send);
    if (mine == NULL) return;
    for (int r = 0; r < size; r++)
        if (theirs[r] >= 0 && mine[r] != theirs[r]) {
            fail(o, LEPP_ERR_PARTITION, "%" PRId64 " %s with rank %d here, but rank %d has %" PRId64 " with rank %d",
                 mine[r], what, r, r, theirs[r], rank);
            return;
        }
}

/* ------------------------------------------------------------------------ */
/* lepp_mpi_check_partition                                                 */
/* ------------------------------------------------------------------------ */

/* One shared edge as both sides can compare it: ids ascending, coordinates in that order. */
struct shared_record {
    int32_t rank;
    uint64_t g[2];
    double xy[4];
};

static int by_rank_then_ids(const void *pa, const void *pb) {
    const struct shared_record *a = pa, *b = pb;
    if (a->rank != b->rank) return a->rank < b->rank ? -1 : 1;
    for (int k = 0; k < 2; k++)
        if (a->g[k] != b->g[k]) return a->g[k] < b->g[k] ? -1 : 1;
    return 0;
}

/* The shared edges of a part as records sorted by (neighbour rank, ids). */
static struct shared_record *shared_records(const struct part_arrays *a, struct outcome *o) {
    struct shared_record *rec = alloc_or_fail(o, (size_t)a->ns, sizeof *rec);
    if (rec == NULL) return NULL;
    for (int64_t e = 0; e < a->ns; e++) {
        int64_t v0 = a->shared[2 * e] - a->base, v1 = a->shared[2 * e + 1] - a->base;
        if (a->gid[v0] > a->gid[v1]) {
            int64_t t = v0;
            v0 = v1, v1 = t;
        }
        rec[e].rank = a->srank[e];
        rec[e].g[0] = a->gid[v0], rec[e].g[1] = a->gid[v1];
        memcpy(&rec[e].xy[0], &a->xy[2 * v0], 2 * sizeof(double));
        memcpy(&rec[e].xy[2], &a->xy[2 * v1], 2 * sizeof(double));
    }
    qsort(rec, (size_t)a->ns, sizeof *rec, by_rank_then_ids);
    return rec;
}

/* Compares this rank's list with neighbour r's (the same length): the first difference is the fault. */
static void compare_shared(const struct shared_record *here, const uint64_t *ids, const double *xy, int64_t n,
                           int rank, int r, struct outcome *o) {
    for (int64_t i = 0; i < n; i++) {
        const struct shared_record *e = &here[i];
        if (e->g[0] != ids[2 * i] || e->g[1] != ids[2 * i + 1]) {
            fail(o, LEPP_ERR_PARTITION,
                 "shared edge %" PRId64 " with rank %d (sorted by global ids): rank %d has the edge (%" PRIu64
                 ", %" PRIu64 "), rank %d has (%" PRIu64 ", %" PRIu64 ")",
                 i, r, rank, e->g[0], e->g[1], r, ids[2 * i], ids[2 * i + 1]);
            return;
        }
        for (int k = 0; k < 2; k++)
            if (e->xy[2 * k] != xy[4 * i + 2 * k] || e->xy[2 * k + 1] != xy[4 * i + 2 * k + 1]) {
                fail(o, LEPP_ERR_PARTITION,
                     "global id %" PRIu64 " (on the edge shared with rank %d) is at (%.17g, %.17g) on rank %d "
                     "and at (%.17g, %.17g) on rank %d",
                     e->g[k], r, e->xy[2 * k], e->xy[2 * k + 1], rank, xy[4 * i + 2 * k], xy[4 * i + 2 * k + 1], r);
                return;
            }
    }
}

/*
 * Sends each neighbour our records with it, receives theirs, compares. The
 * counts were agreed before, so every receive has its send; all requests
 * are posted at once, so no order of ranks can deadlock.
 */
static void compare_with_neighbors(const struct shared_record *rec, int64_t ns, MPI_Comm comm, struct outcome *o) {
    int rank = comm_rank(comm);
    uint64_t *ids = malloc((ns ? 4 * (size_t)ns : 1) * sizeof *ids); /* ours, then theirs */
    double *xy = malloc((ns ? 8 * (size_t)ns : 1) * sizeof *xy);
    MPI_Request *req = malloc((ns ? 4 * (size_t)ns : 1) * sizeof *req);
    if (ids == NULL || xy == NULL || req == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    for (int64_t i = 0; i < ns; i++) {
        memcpy(&ids[2 * i], rec[i].g, 2 * sizeof(uint64_t));
        memcpy(&xy[4 * i], rec[i].xy, 4 * sizeof(double));
    }
    uint64_t *their_ids = ids + 2 * ns;
    double *their_xy = xy + 4 * ns;
    int nreq = 0;
    for (int64_t first = 0, last; first < ns; first = last) {
        int r = rec[first].rank;
        for (last = first; last < ns && rec[last].rank == r;) last++;
        int n = (int)(last - first); /* <= the edges of a part, which fit lepp_index_t */
        MPI_Irecv(&their_ids[2 * first], 2 * n, MPI_UINT64_T, r, TAG_IDS, comm, &req[nreq++]);
        MPI_Irecv(&their_xy[4 * first], 4 * n, MPI_DOUBLE, r, TAG_XY, comm, &req[nreq++]);
        MPI_Isend(&ids[2 * first], 2 * n, MPI_UINT64_T, r, TAG_IDS, comm, &req[nreq++]);
        MPI_Isend(&xy[4 * first], 4 * n, MPI_DOUBLE, r, TAG_XY, comm, &req[nreq++]);
    }
    MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
    for (int64_t first = 0, last; first < ns && o->status == LEPP_OK; first = last) {
        int r = rec[first].rank;
        for (last = first; last < ns && rec[last].rank == r;) last++;
        compare_shared(&rec[first], &their_ids[2 * first], &their_xy[4 * first], last - first, rank, r, o);
    }
    free(ids), free(xy), free(req);
}

int lepp_mpi_agree(MPI_Comm user_comm, int status, const LeppMesh *mesh) {
    static const char fn[] = "lepp_mpi_agree";
    MPI_Comm comm = private_comm(user_comm);
    struct outcome o = {LEPP_OK, ""};
    if (status != LEPP_OK) fail_lepp(&o, mesh, status, "the local call");
    return finish(&comm, agree(comm, &o, fn));
}

int lepp_mpi_check_partition(MPI_Comm user_comm, const LeppMesh *part) {
    static const char fn[] = "lepp_mpi_check_partition";
    MPI_Comm comm = private_comm(user_comm);
    int size = comm_size(comm), rank = comm_rank(comm);
    struct outcome o = {LEPP_OK, ""};
    struct part_arrays a = {0};
    struct shared_record *rec = NULL;
    int64_t *mine = calloc((size_t)size, sizeof *mine), *theirs = calloc((size_t)size, sizeof *theirs);
    if (mine == NULL || theirs == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE); /* P integers: nothing to save */
    if (check_own_rank(part, comm, &o) && part_arrays_read(part, &a, &o)) {
        for (int64_t e = 0; e < a.ns && o.status == LEPP_OK; e++) {
            int32_t r = a.srank[e];
            if (r < 0 || r >= size || r == rank)
                fail(&o, LEPP_ERR_PARTITION,
                     "shared edge %" PRId64 " (global ids %" PRIu64 ", %" PRIu64
                     ") names rank %d (the communicator has ranks 0..%d)",
                     e + (int64_t)a.base, a.gid[a.shared[2 * e] - a.base], a.gid[a.shared[2 * e + 1] - a.base],
                     (int)r, size - 1);
            else
                mine[r]++;
        }
        if (o.status == LEPP_OK) rec = shared_records(&a, &o);
    }
    exchange_counts(o.status == LEPP_OK ? mine : NULL, theirs, "shared edges", comm, &o);
    int status = agree(comm, &o, fn);
    if (status == LEPP_OK) {
        compare_with_neighbors(rec, a.ns, comm, &o);
        status = agree(comm, &o, fn);
    }
    free(rec), free(mine), free(theirs);
    part_arrays_free(&a);
    return finish(&comm, status);
}

/* ------------------------------------------------------------------------ */
/* lepp_mpi_refine                                                          */
/* ------------------------------------------------------------------------ */

/* The first layout of LeppMpiStats (the smallest `size` accepted). */
#define STATS_V1_SIZE (offsetof(LeppMpiStats, seconds) + sizeof(double))

/*
 * Each neighbour has as many edges shared with this rank as this rank has
 * with it (one all-to-all of P counts): a neighbour that does not list this
 * rank would never send the message a round waits for. It also catches an
 * edge listed on one side only; lepp_mpi_check_partition compares the
 * edges themselves.
 */
static void check_shared_counts(const LeppMesh *part, MPI_Comm comm, struct outcome *o) {
    int size = comm_size(comm);
    int64_t *mine = calloc((size_t)size, sizeof *mine), *theirs = calloc((size_t)size, sizeof *theirs);
    if (mine == NULL || theirs == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    size_t ns = 0;
    lepp_index_t *edges = NULL;
    int32_t *ranks = NULL;
    if (o->status == LEPP_OK &&
        lepp_ok(o, part, lepp_mesh_num_shared_edges(part, &ns), "lepp_mesh_num_shared_edges")) {
        edges = alloc_or_fail(o, 2 * ns, sizeof *edges);
        ranks = alloc_or_fail(o, ns, sizeof *ranks);
        if (o->status == LEPP_OK &&
            lepp_ok(o, part, lepp_mesh_get_shared_edges(part, edges, ranks, ns), "lepp_mesh_get_shared_edges"))
            for (size_t e = 0; e < ns; e++) mine[ranks[e]]++; /* ranks checked by neighbor_ranks */
    }
    exchange_counts(o->status == LEPP_OK ? mine : NULL, theirs, "shared edges", comm, o);
    free(mine), free(theirs), free(edges), free(ranks);
}

/* One round's traffic and counters of this rank. */
struct round_io {
    uint64_t *out;    /* 2 per outgoing split */
    int32_t *out_rank;
    uint64_t **in;    /* per neighbour: 2 per received split */
    int *in_count;    /* per neighbour: splits received */
    size_t bytes_sent, bytes_received;
};

/*
 * Sends each neighbour the splits on the edges shared with it (sorted by
 * rank, so each neighbour's are contiguous; an empty message when there are
 * none: the receiver waits for exactly one message from each neighbour) and
 * receives one message from each. A rank with a fault sends empty messages:
 * the exchange must complete before the fault is agreed on.
 */
static void exchange_splits(const int32_t *nbr, size_t nn, size_t nout, struct round_io *io, MPI_Comm comm,
                            struct outcome *o) {
    MPI_Request *req = malloc((nn ? nn : 1) * sizeof *req);
    static uint64_t empty[2];
    if (req == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    size_t first = 0;
    for (size_t k = 0; k < nn; k++) {
        size_t last = first;
        while (last < nout && io->out_rank[last] == nbr[k]) last++;
        int count = 0;
        if (o->status == LEPP_OK) mpi_count(o, 2 * (last - first), &count);
        MPI_Isend(count ? &io->out[2 * first] : empty, count, MPI_UINT64_T, nbr[k], TAG_SPLITS, comm, &req[k]);
        io->bytes_sent += (size_t)count * sizeof(uint64_t);
        first = last;
    }
    if (o->status == LEPP_OK && first != nout)
        fail(o, LEPP_ERR_INTERNAL, "an outgoing split names rank %d, which is not a neighbour",
             (int)io->out_rank[first]);
    for (size_t k = 0; k < nn; k++) {
        MPI_Status st;
        int count;
        MPI_Probe(nbr[k], TAG_SPLITS, comm, &st);
        MPI_Get_count(&st, MPI_UINT64_T, &count);
        io->in[k] = malloc((count ? (size_t)count : 1) * sizeof(uint64_t));
        if (io->in[k] == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
        MPI_Recv(io->in[k], count, MPI_UINT64_T, nbr[k], TAG_SPLITS, comm, MPI_STATUS_IGNORE);
        io->in_count[k] = count / 2;
        io->bytes_received += (size_t)count * sizeof(uint64_t);
    }
    MPI_Waitall((int)nn, req, MPI_STATUSES_IGNORE);
    free(req);
}

/* Refines the pending work of the part and collects its outgoing splits; returns how many. */
static size_t refine_round(LeppMesh *part, struct round_io *io, struct outcome *o) {
    size_t nout = 0;
    if (o->status != LEPP_OK) return 0;
    if (!lepp_ok(o, part, lepp_part_refine_round(part, &nout), "lepp_part_refine_round")) return 0;
    io->out = alloc_or_fail(o, 2 * nout, sizeof *io->out);
    io->out_rank = alloc_or_fail(o, nout, sizeof *io->out_rank);
    if (o->status != LEPP_OK ||
        !lepp_ok(o, part, lepp_part_get_outgoing(part, io->out, io->out_rank, nout), "lepp_part_get_outgoing"))
        return 0;
    return nout;
}

/* Accepts the neighbours' splits in ascending rank order; returns the new work they made. */
static size_t accept_splits(LeppMesh *part, const int32_t *nbr, size_t nn, const struct round_io *io,
                            struct outcome *o) {
    size_t work = 0;
    for (size_t k = 0; k < nn && o->status == LEPP_OK; k++) {
        size_t new_work = 0;
        int s = lepp_part_accept(part, nbr[k], io->in[k], (size_t)io->in_count[k], &new_work);
        if (lepp_ok(o, part, s, "lepp_part_accept")) work += new_work;
    }
    return work;
}

static void round_io_clear(struct round_io *io, size_t nn) {
    free(io->out), free(io->out_rank);
    io->out = NULL, io->out_rank = NULL;
    for (size_t k = 0; k < nn; k++) free(io->in[k]), io->in[k] = NULL;
}

/*
 * The rounds. The loop goes on while some rank got new work from an accept:
 * a round's own work is all done by its lepp_part_refine_round, and every
 * split sent in a round has been accepted before the test, so "no new work
 * anywhere" means nothing is left. One MPI_Allreduce of two flags per round
 * (new work, fault): a fault ends the loop on every rank in the same round.
 */
static size_t run_rounds(LeppMesh *part, const int32_t *nbr, size_t nn, MPI_Comm comm, struct round_io *io,
                         struct outcome *o) {
    size_t rounds = 0;
    for (;;) {
        size_t nout = refine_round(part, io, o);
        rounds++;
        exchange_splits(nbr, nn, nout, io, comm, o);
        size_t work = o->status == LEPP_OK ? accept_splits(part, nbr, nn, io, o) : 0;
        round_io_clear(io, nn);
        int flags[2] = {work > 0, o->status != LEPP_OK}, any[2];
        MPI_Allreduce(flags, any, 2, MPI_INT, MPI_MAX, comm);
        if (any[1] || !any[0]) break;
    }
    return rounds;
}

static void write_stats(LeppMpiStats *stats, const LeppMpiStats *s) {
    size_t size = stats->size < sizeof *s ? stats->size : sizeof *s;
    memcpy((char *)stats + sizeof(size_t), (const char *)s + sizeof(size_t), size - sizeof(size_t));
}

int lepp_mpi_refine(MPI_Comm user_comm, LeppMesh *part, LeppMpiStats *stats) {
    static const char fn[] = "lepp_mpi_refine";
    double start = MPI_Wtime();
    MPI_Comm comm = private_comm(user_comm);
    struct outcome o = {LEPP_OK, ""};
    size_t nn = 0;
    int32_t *nbr = NULL;
    if (stats != NULL && stats->size < STATS_V1_SIZE)
        fail(&o, LEPP_ERR_INVALID_ARGUMENT, "stats->size is %zu; set it to sizeof(LeppMpiStats) (%zu)", stats->size,
             sizeof *stats);
    if (check_own_rank(part, comm, &o)) nbr = neighbor_ranks(part, comm, &nn, &o);
    check_shared_counts(part, comm, &o);
    int status = agree(comm, &o, fn);
    int begun = status == LEPP_OK && lepp_ok(&o, part, lepp_part_begin(part), "lepp_part_begin");
    if (status == LEPP_OK) status = agree(comm, &o, fn);
    struct round_io io = {0};
    size_t rounds = 0;
    if (status == LEPP_OK) {
        io.in = calloc(nn ? nn : 1, sizeof *io.in);
        io.in_count = calloc(nn ? nn : 1, sizeof *io.in_count);
        if (io.in == NULL || io.in_count == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
        rounds = run_rounds(part, nbr, nn, comm, &io, &o);
    }
    LeppPartStats ps = {.size = sizeof ps};
    /* After a fault lepp_part_end may refuse (work pending): the next lepp_part_begin abandons that step. */
    if (begun) {
        int s = lepp_part_end(part, &ps);
        if (o.status == LEPP_OK) lepp_ok(&o, part, s, "lepp_part_end");
    }
    if (status == LEPP_OK) status = agree(comm, &o, fn);
    if (stats != NULL && stats->size >= STATS_V1_SIZE) {
        LeppMpiStats s = {.size = sizeof s,
                          .rounds = rounds,
                          .splits_sent = ps.splits_sent,
                          .splits_received = ps.splits_received,
                          .bytes_sent = io.bytes_sent,
                          .bytes_received = io.bytes_received,
                          .bisections = ps.bisections,
                          .new_vertices = ps.new_vertices,
                          .seconds = MPI_Wtime() - start};
        write_stats(stats, &s);
    }
    free(nbr), free(io.in), free(io.in_count);
    return finish(&comm, status);
}

/* ------------------------------------------------------------------------ */
/* lepp_mpi_scatter / lepp_mpi_gather                                       */
/* ------------------------------------------------------------------------ */

/* Every rank passed the same root, and it is a rank of comm (a wrong root would hang the sends). */
static void check_root(int root, MPI_Comm comm, struct outcome *o) {
    int size = comm_size(comm), lo_hi[2] = {-root, root}, agreed[2];
    MPI_Allreduce(lo_hi, agreed, 2, MPI_INT, MPI_MAX, comm);
    if (-agreed[0] != agreed[1])
        fail(o, LEPP_ERR_INVALID_ARGUMENT, "the ranks passed different roots (%d..%d)", -agreed[0], agreed[1]);
    else if (root < 0 || root >= size)
        fail(o, LEPP_ERR_INVALID_ARGUMENT, "root %d is not a rank (the communicator has %d)", root, size);
}

/* Root: part_of names a rank of comm for every triangle. */
static void check_part_of(const LeppMesh *whole, const int32_t *part_of, int size, struct outcome *o) {
    if (whole == NULL || part_of == NULL) {
        fail(o, LEPP_ERR_NULL_ARGUMENT, "root: %s is NULL", whole == NULL ? "the whole mesh" : "part_of");
        return;
    }
    size_t nt = lepp_mesh_num_triangles(whole);
    int32_t base = lepp_mesh_index_base(whole);
    for (size_t t = 0; t < nt; t++)
        if (part_of[t] < 0 || part_of[t] >= size) {
            fail(o, LEPP_ERR_INVALID_ARGUMENT, "root: part_of[%zu] (triangle %zu) is %d, not a rank in 0..%d", t,
                 t + (size_t)base, (int)part_of[t], size - 1);
            return;
        }
}

/* Root: extracts part r and reads it into arrays (the handle is kept when it is root's own). */
static int extract(const LeppMesh *whole, const int32_t *part_of, int r, int keep, LeppMesh **kept,
                   struct part_arrays *a, struct outcome *o) {
    LeppMesh *p = NULL;
    memset(a, 0, sizeof *a);
    int s = lepp_mesh_extract_part(whole, part_of, lepp_mesh_num_triangles(whole), r, &p);
    if (!lepp_ok(o, whole, s, "lepp_mesh_extract_part")) return 0;
    int ok = keep || (part_arrays_read(p, a, o) && part_arrays_sendable(a, o));
    if (keep)
        *kept = p;
    else
        lepp_mesh_free(p);
    return ok;
}

static void scatter_root(int root, const LeppMesh *whole, const int32_t *part_of, LeppMesh **mine, MPI_Comm comm,
                         struct outcome *o) {
    int size = comm_size(comm);
    check_part_of(whole, part_of, size, o);
    for (int r = 0; r < size; r++) {
        struct part_arrays a = {0};
        int ok = o->status == LEPP_OK && extract(whole, part_of, r, r == root, mine, &a, o);
        if (r != root) part_arrays_send(&a, ok ? LEPP_OK : LEPP_ERR_PARTITION, r, comm);
        part_arrays_free(&a);
    }
}

int lepp_mpi_scatter(MPI_Comm user_comm, int root, const LeppMesh *whole, const int32_t *part_of, LeppMesh **part) {
    static const char fn[] = "lepp_mpi_scatter";
    MPI_Comm comm = private_comm(user_comm);
    struct outcome o = {LEPP_OK, ""};
    LeppMesh *mine = NULL;
    check_root(root, comm, &o);
    int status = agree(comm, &o, fn);
    if (status != LEPP_OK) return finish(&comm, status);
    if (comm_rank(comm) == root) {
        scatter_root(root, whole, part_of, &mine, comm, &o);
    } else {
        struct part_arrays a;
        if (part_arrays_recv(&a, root, comm) == LEPP_OK && o.status == LEPP_OK)
            mine = part_arrays_build(&a, comm_rank(comm), &o);
        part_arrays_free(&a);
    }
    if (part == NULL) fail(&o, LEPP_ERR_NULL_ARGUMENT, "the output pointer is NULL");
    status = agree(comm, &o, fn);
    if (status != LEPP_OK) {
        lepp_mesh_free(mine);
        mine = NULL;
    }
    if (part != NULL) *part = mine;
    return finish(&comm, status);
}

/* Root: receives every other rank's part and merges them all. */
static LeppMesh *gather_root(int root, const LeppMesh *own, MPI_Comm comm, struct outcome *o) {
    int size = comm_size(comm);
    LeppMesh **parts = calloc((size_t)size, sizeof *parts);
    if (parts == NULL) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    for (int r = 0; r < size; r++) {
        if (r == root) continue;
        struct part_arrays a;
        int sender = part_arrays_recv(&a, r, comm);
        if (sender == LEPP_OK && o->status == LEPP_OK) parts[r] = part_arrays_build(&a, r, o);
        part_arrays_free(&a);
    }
    LeppMesh *whole = NULL;
    if (o->status == LEPP_OK) {
        parts[root] = (LeppMesh *)own; /* only read: merge_parts takes const handles */
        int s = lepp_mesh_merge_parts((const LeppMesh *const *)parts, (size_t)size, &whole);
        lepp_ok(o, NULL, s, "lepp_mesh_merge_parts");
        parts[root] = NULL;
    }
    for (int r = 0; r < size; r++) lepp_mesh_free(parts[r]);
    free(parts);
    return whole;
}

int lepp_mpi_gather(MPI_Comm user_comm, int root, const LeppMesh *part, LeppMesh **whole) {
    static const char fn[] = "lepp_mpi_gather";
    MPI_Comm comm = private_comm(user_comm);
    struct outcome o = {LEPP_OK, ""};
    LeppMesh *merged = NULL;
    check_root(root, comm, &o);
    int status = agree(comm, &o, fn);
    if (status != LEPP_OK) return finish(&comm, status);
    int rank = comm_rank(comm);
    int ok = check_own_rank(part, comm, &o);
    if (rank == root) {
        if (whole == NULL) fail(&o, LEPP_ERR_NULL_ARGUMENT, "root: the output pointer is NULL");
        merged = gather_root(root, part, comm, &o);
    } else {
        struct part_arrays a = {0};
        ok = ok && part_arrays_read(part, &a, &o) && part_arrays_sendable(&a, &o);
        part_arrays_send(&a, ok ? LEPP_OK : LEPP_ERR_PARTITION, root, comm);
        part_arrays_free(&a);
    }
    status = agree(comm, &o, fn);
    if (status != LEPP_OK) {
        lepp_mesh_free(merged);
        merged = NULL;
    }
    if (whole != NULL) *whole = merged;
    return finish(&comm, status);
}

/* ------------------------------------------------------------------------ */
/* lepp_mpi_partition                                                       */
/* ------------------------------------------------------------------------ */

#ifndef LEPP_WITH_METIS
/* The centroids of the triangles (2 per triangle). */
static double *centroids(const LeppMesh *m, struct outcome *o) {
    size_t nv = lepp_mesh_num_vertices(m), nt = lepp_mesh_num_triangles(m);
    double *xy = alloc_or_fail(o, 2 * nv, sizeof *xy), *c = alloc_or_fail(o, 2 * nt, sizeof *c);
    lepp_index_t *tri = alloc_or_fail(o, 3 * nt, sizeof *tri);
    if (o->status == LEPP_OK && lepp_ok(o, m, lepp_mesh_get_vertices(m, xy, nv), "lepp_mesh_get_vertices") &&
        lepp_ok(o, m, lepp_mesh_get_triangles(m, tri, nt), "lepp_mesh_get_triangles")) {
        int32_t base = lepp_mesh_index_base(m);
        for (size_t t = 0; t < nt; t++)
            for (int d = 0; d < 2; d++)
                c[2 * t + d] = (xy[2 * (tri[3 * t] - base) + d] + xy[2 * (tri[3 * t + 1] - base) + d] +
                                xy[2 * (tri[3 * t + 2] - base) + d]) /
                               3.0;
    }
    free(xy), free(tri);
    if (o->status != LEPP_OK) free(c), c = NULL;
    return c;
}

struct keyed {
    double key;
    int32_t t;
};

/* Total order: key, then triangle index, so that qsort's result is unique (determinism). */
static int by_key(const void *pa, const void *pb) {
    const struct keyed *a = pa, *b = pb;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    return (a->t > b->t) - (a->t < b->t);
}

/*
 * Recursive coordinate bisection: the triangles idx[0..n) go to parts
 * first..first+nparts-1. Split across the longer side of the centroids'
 * bounding box, in proportion to the parts on each side, so parts differ by
 * at most one triangle.
 */
static void rcb(const double *c, int32_t *idx, struct keyed *scratch, size_t n, int first, int nparts,
                int32_t *part_of) {
    if (nparts == 1 || n == 0) {
        for (size_t i = 0; i < n; i++) part_of[idx[i]] = first;
        return;
    }
    double lo[2] = {c[2 * idx[0]], c[2 * idx[0] + 1]}, hi[2] = {lo[0], lo[1]};
    for (size_t i = 1; i < n; i++)
        for (int d = 0; d < 2; d++) {
            double v = c[2 * idx[i] + d];
            lo[d] = v < lo[d] ? v : lo[d], hi[d] = v > hi[d] ? v : hi[d];
        }
    int axis = hi[1] - lo[1] > hi[0] - lo[0];
    for (size_t i = 0; i < n; i++) scratch[i].key = c[2 * idx[i] + axis], scratch[i].t = idx[i];
    qsort(scratch, n, sizeof *scratch, by_key);
    for (size_t i = 0; i < n; i++) idx[i] = scratch[i].t;
    int left = nparts / 2;
    size_t k = (size_t)((uint64_t)n * (uint64_t)left / (uint64_t)nparts);
    rcb(c, idx, scratch, k, first, left, part_of);
    rcb(c, idx + k, scratch, n - k, first + left, nparts - left, part_of);
}

static void partition_rcb(const LeppMesh *whole, int nparts, int32_t *part_of, struct outcome *o) {
    size_t nt = lepp_mesh_num_triangles(whole);
    double *c = centroids(whole, o);
    int32_t *idx = alloc_or_fail(o, nt, sizeof *idx);
    struct keyed *scratch = alloc_or_fail(o, nt, sizeof *scratch);
    if (o->status == LEPP_OK) {
        for (size_t t = 0; t < nt; t++) idx[t] = (int32_t)t;
        rcb(c, idx, scratch, nt, 0, nparts, part_of);
    }
    free(c), free(idx), free(scratch);
}

#else
/* METIS k-way on the dual graph (triangles adjacent across an edge), with a fixed seed. */
static void partition_metis(const LeppMesh *whole, int nparts, int32_t *part_of, struct outcome *o) {
    size_t nt = lepp_mesh_num_triangles(whole);
    lepp_index_t *nbr = alloc_or_fail(o, 3 * nt, sizeof *nbr);
    idx_t *xadj = alloc_or_fail(o, nt + 1, sizeof *xadj), *adj = alloc_or_fail(o, 3 * nt, sizeof *adj);
    idx_t *part = alloc_or_fail(o, nt, sizeof *part);
    if (o->status == LEPP_OK && lepp_ok(o, whole, lepp_mesh_get_neighbors(whole, nbr, nt), "lepp_mesh_get_neighbors")) {
        int32_t base = lepp_mesh_index_base(whole);
        xadj[0] = 0;
        for (size_t t = 0; t < nt; t++) {
            xadj[t + 1] = xadj[t];
            for (int i = 0; i < 3; i++)
                if (nbr[3 * t + i] >= 0) adj[xadj[t + 1]++] = (idx_t)(nbr[3 * t + i] - base);
        }
        idx_t n = (idx_t)nt, ncon = 1, np = nparts, cut = 0, options[METIS_NOPTIONS];
        METIS_SetDefaultOptions(options);
        options[METIS_OPTION_NUMBERING] = 0;
        options[METIS_OPTION_SEED] = 20261217; /* fixed: the same mesh, the same partition */
        int s = METIS_PartGraphKway(&n, &ncon, xadj, adj, NULL, NULL, NULL, &np, NULL, NULL, options, &cut, part);
        if (s != METIS_OK)
            fail(o, LEPP_ERR_INTERNAL, "METIS_PartGraphKway returned %d for %zu triangles in %d parts", s, nt, nparts);
        else
            for (size_t t = 0; t < nt; t++) part_of[t] = (int32_t)part[t];
    }
    free(nbr), free(xadj), free(adj), free(part);
}
#endif

int lepp_mpi_partition(const LeppMesh *whole, int nparts, int32_t *part_of) {
    struct outcome o = {LEPP_OK, ""};
    if (whole == NULL || part_of == NULL)
        fail(&o, LEPP_ERR_NULL_ARGUMENT, "%s is NULL", whole == NULL ? "the mesh" : "part_of");
    else if (nparts < 1)
        fail(&o, LEPP_ERR_INVALID_ARGUMENT, "nparts is %d, must be at least 1", nparts);
    if (o.status == LEPP_OK) {
        size_t nt = lepp_mesh_num_triangles(whole);
        if (nparts == 1 || nt <= (size_t)nparts) {
            /* Nothing to balance (METIS refuses such graphs): triangle t to part t. */
            for (size_t t = 0; t < nt; t++) part_of[t] = nparts == 1 ? 0 : (int32_t)t;
        } else {
#ifdef LEPP_WITH_METIS
            partition_metis(whole, nparts, part_of, &o);
#else
            partition_rcb(whole, nparts, part_of, &o);
#endif
        }
    }
    if (o.status != LEPP_OK) snprintf(last_error, sizeof last_error, "lepp_mpi_partition: %s", o.msg);
    return o.status;
}

/* ------------------------------------------------------------------------ */
/* lepp_mpi_number_vertices                                                 */
/* ------------------------------------------------------------------------ */

/*
 * The rendezvous: each rank sends (id, x, y) of each of its vertices to rank
 * id mod P, which sees every copy of an id, names the lowest holder its
 * owner and checks the copies agree. All-to-all of the counts, then
 * all-to-allv of the records; replies go back by the same counts reversed,
 * in the order received, so each rank matches them by position.
 */
struct rendezvous {
    int size;
    int *send_count, *send_disp, *recv_count, *recv_disp; /* records per rank */
    int32_t *order;  /* local vertices in the order sent (grouped by destination) */
    size_t nsent, nrecv;
    uint64_t *rid;   /* received ids */
    double *rxy;     /* received coordinates */
    int32_t *rsrc;   /* the rank each received record came from */
    size_t *sorted;  /* received records sorted by (id, source) */
};

static void rendezvous_free(struct rendezvous *z) {
    free(z->send_count), free(z->send_disp), free(z->recv_count), free(z->recv_disp);
    free(z->order), free(z->rid), free(z->rxy), free(z->rsrc), free(z->sorted);
}

/* A received record for sorting: its id and its position (position order is source-rank order). */
struct id_at {
    uint64_t id;
    size_t pos;
};

static int by_id_then_position(const void *pa, const void *pb) {
    const struct id_at *a = pa, *b = pb;
    if (a->id != b->id) return a->id < b->id ? -1 : 1;
    return (a->pos > b->pos) - (a->pos < b->pos);
}

static void displacements(const int *count, int *disp, int size) {
    disp[0] = 0;
    for (int r = 1; r < size; r++) disp[r] = disp[r - 1] + count[r - 1];
}

/* Groups the local vertices by rendezvous rank and sends (id, x, y) there. */
static void rendezvous_send(struct rendezvous *z, const struct part_arrays *a, MPI_Comm comm, struct outcome *o) {
    int size = z->size;
    z->send_count = calloc((size_t)size, sizeof(int)), z->send_disp = calloc((size_t)size, sizeof(int));
    z->recv_count = calloc((size_t)size, sizeof(int)), z->recv_disp = calloc((size_t)size, sizeof(int));
    if (!z->send_count || !z->send_disp || !z->recv_count || !z->recv_disp) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    z->nsent = (size_t)a->nv;
    for (size_t v = 0; v < z->nsent; v++) z->send_count[a->gid[v] % (uint64_t)size]++;
    displacements(z->send_count, z->send_disp, size);
    z->order = malloc((z->nsent ? z->nsent : 1) * sizeof *z->order);
    uint64_t *sid = malloc((z->nsent ? z->nsent : 1) * sizeof *sid);
    double *sxy = malloc((z->nsent ? 2 * z->nsent : 1) * sizeof *sxy);
    int *fill = malloc((size_t)size * sizeof *fill);
    if (!z->order || !sid || !sxy || !fill) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    memcpy(fill, z->send_disp, (size_t)size * sizeof *fill);
    for (size_t v = 0; v < z->nsent; v++) {
        int k = fill[a->gid[v] % (uint64_t)size]++;
        z->order[k] = (int32_t)v, sid[k] = a->gid[v];
        sxy[2 * k] = a->xy[2 * v], sxy[2 * k + 1] = a->xy[2 * v + 1];
    }
    free(fill);
    MPI_Alltoall(z->send_count, 1, MPI_INT, z->recv_count, 1, MPI_INT, comm);
    displacements(z->recv_count, z->recv_disp, size);
    z->nrecv = (size_t)z->recv_disp[size - 1] + (size_t)z->recv_count[size - 1];
    z->rid = malloc((z->nrecv ? z->nrecv : 1) * sizeof *z->rid);
    z->rxy = malloc((z->nrecv ? 2 * z->nrecv : 1) * sizeof *z->rxy);
    z->rsrc = malloc((z->nrecv ? z->nrecv : 1) * sizeof *z->rsrc);
    if (!z->rid || !z->rxy || !z->rsrc) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    MPI_Alltoallv(sid, z->send_count, z->send_disp, MPI_UINT64_T, z->rid, z->recv_count, z->recv_disp, MPI_UINT64_T,
                  comm);
    for (int r = 0; r < size; r++) z->send_count[r] *= 2, z->send_disp[r] *= 2, z->recv_count[r] *= 2,
                                   z->recv_disp[r] *= 2;
    MPI_Alltoallv(sxy, z->send_count, z->send_disp, MPI_DOUBLE, z->rxy, z->recv_count, z->recv_disp, MPI_DOUBLE,
                  comm);
    for (int r = 0; r < size; r++) z->send_count[r] /= 2, z->send_disp[r] /= 2, z->recv_count[r] /= 2,
                                   z->recv_disp[r] /= 2;
    for (int r = 0; r < size; r++)
        for (int k = 0; k < z->recv_count[r]; k++) z->rsrc[z->recv_disp[r] + k] = r;
    free(sid), free(sxy);
    (void)o;
}

/* At the rendezvous: sorts the copies by id and checks that each id is one point, held once per rank. */
static void rendezvous_check(struct rendezvous *z, int rank, struct outcome *o) {
    z->sorted = alloc_or_fail(o, z->nrecv, sizeof *z->sorted);
    struct id_at *key = alloc_or_fail(o, z->nrecv, sizeof *key);
    if (z->sorted == NULL || key == NULL) {
        free(key);
        return;
    }
    for (size_t i = 0; i < z->nrecv; i++) key[i].id = z->rid[i], key[i].pos = i;
    qsort(key, z->nrecv, sizeof *key, by_id_then_position);
    for (size_t i = 0; i < z->nrecv; i++) z->sorted[i] = key[i].pos;
    free(key);
    for (size_t i = 1; i < z->nrecv && o->status == LEPP_OK; i++) {
        size_t a = z->sorted[i - 1], b = z->sorted[i];
        if (z->rid[a] != z->rid[b]) continue;
        if (z->rsrc[a] == z->rsrc[b])
            fail(o, LEPP_ERR_PARTITION, "global id %" PRIu64 " is on two vertices of rank %d (seen at rank %d)",
                 z->rid[a], (int)z->rsrc[a], rank);
        else if (z->rxy[2 * a] != z->rxy[2 * b] || z->rxy[2 * a + 1] != z->rxy[2 * b + 1])
            fail(o, LEPP_ERR_PARTITION,
                 "global id %" PRIu64 " is at (%.17g, %.17g) on rank %d and at (%.17g, %.17g) on rank %d", z->rid[a],
                 z->rxy[2 * a], z->rxy[2 * a + 1], (int)z->rsrc[a], z->rxy[2 * b], z->rxy[2 * b + 1],
                 (int)z->rsrc[b]);
    }
}

/*
 * Sends one int64 per received record back to where it came from (the
 * counts reversed); `back` receives one per local vertex, in sent order.
 */
static void rendezvous_reply(const struct rendezvous *z, const int64_t *per_record, int64_t *back, MPI_Comm comm) {
    MPI_Alltoallv(per_record, z->recv_count, z->recv_disp, MPI_INT64_T, back, z->send_count, z->send_disp,
                  MPI_INT64_T, comm);
}

/* For each received record: the value of the first record of its id (the lowest source rank's). */
static void spread_first_of_id(const struct rendezvous *z, const int64_t *value_of_first, int64_t *out) {
    size_t i = 0;
    while (i < z->nrecv) {
        size_t j = i;
        int64_t v = value_of_first[z->sorted[i]];
        while (j < z->nrecv && z->rid[z->sorted[j]] == z->rid[z->sorted[i]]) out[z->sorted[j++]] = v;
        i = j;
    }
}

int lepp_mpi_number_vertices(MPI_Comm user_comm, const LeppMesh *part, int64_t *global_index, int32_t *owned,
                             int64_t *num_global) {
    static const char fn[] = "lepp_mpi_number_vertices";
    MPI_Comm comm = private_comm(user_comm);
    int rank = comm_rank(comm);
    struct outcome o = {LEPP_OK, ""};
    struct part_arrays a = {0};
    struct rendezvous z;
    memset(&z, 0, sizeof z);
    z.size = comm_size(comm);
    if (check_own_rank(part, comm, &o) && part_arrays_read(part, &a, &o) && a.nv > 0 &&
        (global_index == NULL || owned == NULL))
        fail(&o, LEPP_ERR_NULL_ARGUMENT, "global_index or owned is NULL");
    int status = agree(comm, &o, fn);
    if (status != LEPP_OK) {
        part_arrays_free(&a);
        return finish(&comm, status);
    }
    rendezvous_send(&z, &a, comm, &o);
    rendezvous_check(&z, rank, &o);
    status = agree(comm, &o, fn);
    size_t nv = (size_t)a.nv;
    int64_t *src = malloc((z.nrecv ? z.nrecv : 1) * sizeof *src), *rec = malloc((z.nrecv ? z.nrecv : 1) * sizeof *rec);
    int64_t *back = malloc((nv ? nv : 1) * sizeof *back);
    if (status == LEPP_OK && (src == NULL || rec == NULL || back == NULL)) MPI_Abort(comm, LEPP_ERR_TOO_LARGE);
    if (status == LEPP_OK) {
        /* 1. The owner of each id: the lowest rank holding it. */
        for (size_t i = 0; i < z.nrecv; i++) src[i] = z.rsrc[i];
        spread_first_of_id(&z, src, rec);
        rendezvous_reply(&z, rec, back, comm);
        int64_t mine = 0, offset = 0, total = 0;
        for (size_t k = 0; k < nv; k++) owned[z.order[k]] = back[k] == rank, mine += back[k] == rank;
        /* 2. Contiguous numbers: rank r owns offset_r .. offset_r + n_r - 1, in local index order. */
        MPI_Exscan(&mine, &offset, 1, MPI_INT64_T, MPI_SUM, comm);
        if (rank == 0) offset = 0; /* MPI_Exscan leaves rank 0's result undefined */
        MPI_Allreduce(&mine, &total, 1, MPI_INT64_T, MPI_SUM, comm);
        for (size_t v = 0; v < nv; v++) global_index[v] = owned[v] ? offset++ : -1;
        /* 3. The owners' numbers to every holder, through the rendezvous again. */
        for (size_t k = 0; k < nv; k++) back[k] = global_index[z.order[k]];
        MPI_Alltoallv(back, z.send_count, z.send_disp, MPI_INT64_T, src, z.recv_count, z.recv_disp, MPI_INT64_T,
                      comm);
        spread_first_of_id(&z, src, rec);
        rendezvous_reply(&z, rec, back, comm);
        for (size_t k = 0; k < nv; k++) global_index[z.order[k]] = back[k];
        if (num_global != NULL) *num_global = total;
    }
    free(src), free(rec), free(back);
    rendezvous_free(&z);
    part_arrays_free(&a);
    return finish(&comm, status);
}
