/*
 * lepp_mpi.h: partitioned Lepp-Bisection over MPI, on top of liblepp.
 *
 * liblepp itself has no MPI in it (MPI implementations are not
 * ABI-compatible): it refines one part of a partitioned mesh in rounds and
 * reports the splits of interface edges by global vertex ids (see
 * lepp_mesh_set_partition and lepp_part_* in lepp.h). This layer carries
 * those splits between ranks. It is one C11 source file, mpi/lepp_mpi.c
 * (installed as share/lepp/lepp_mpi.c), that you compile with your own MPI's
 * compiler wrapper, beside your program:
 *
 *   mpicc -O2 -std=c11 -c $(pkg-config --variable=prefix lepp)/share/lepp/lepp_mpi.c \
 *         $(pkg-config --cflags lepp)                       # -DLEPP_WITH_METIS -lmetis: METIS
 *   mpicc app.c lepp_mpi.o $(pkg-config --cflags --libs lepp)
 *
 * Conventions
 *   - Every function except lepp_mpi_partition and lepp_mpi_last_error is
 *     collective over `comm`: every rank calls it, and every rank returns
 *     the same status. A fault on one rank (a bad argument, an interface
 *     that disagrees with a neighbour's, a failed lepp call) is agreed on by
 *     a collective before anyone waits for a message that would not come, so
 *     a bad input gives an error everywhere, never a hang.
 *   - After a failure lepp_mpi_last_error() gives this rank's message: its
 *     own fault ("rank 2: shared edge 7 (global ids 12, 40) ...") or, on the
 *     ranks that did nothing wrong, the message of the lowest failing rank.
 *   - Statuses are LeppStatus values (LEPP_OK = 0), returned as int.
 *     LEPP_ERR_PARTITION: the partition is wrong or the ranks disagree.
 *   - The calls communicate on a duplicate of `comm` (MPI_Comm_dup), so
 *     their messages never meet yours. MPI errors follow the error handler
 *     of `comm` (MPI_ERRORS_ARE_FATAL by default). Running out of memory in
 *     the middle of an exchange calls MPI_Abort (the other ranks would wait
 *     for a message forever); before the exchanges it is an ordinary error
 *     (LEPP_ERR_TOO_LARGE) on every rank.
 *   - Indices are in the handle's base, as everywhere in lepp.
 *   - The calls keep no state between them (the last-error message is per
 *     thread). Two threads may call them at once only on different
 *     communicators and with MPI_THREAD_MULTIPLE; otherwise call from one
 *     thread (MPI_THREAD_SINGLE or FUNNELED is enough).
 */
#ifndef LEPP_MPI_H
#define LEPP_MPI_H

#include <mpi.h>
#include <stddef.h>
#include <stdint.h>

#include "lepp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Version of this layer (the same numbering as LEPP_VERSION). */
#define LEPP_MPI_VERSION 400

/*
 * What one lepp_mpi_refine call did on this rank. Set `size =
 * sizeof(LeppMpiStats)` before the call (a smaller size than this 0.4.0
 * struct's is LEPP_ERR_INVALID_ARGUMENT); fields will only ever be appended
 * (a caller compiled against an older, shorter struct gets the fields it
 * knows). Counts are this rank's, except `rounds`, which is the same on
 * every rank; reduce them yourself for totals.
 */
typedef struct LeppMpiStats {
    size_t size;
    size_t rounds;          /* exchange rounds (lepp_part_refine_round calls) */
    size_t splits_sent;     /* interface splits reported to neighbours */
    size_t splits_received; /* received splits that were new work here */
    size_t bytes_sent;      /* payload of the split messages (16 bytes a split) */
    size_t bytes_received;
    size_t bisections;      /* new triangles of this part */
    size_t new_vertices;    /* new vertices of this part (interface ones on both sides) */
    double seconds;         /* wall time of the call on this rank */
} LeppMpiStats;

/*
 * This rank's message of the last failed lepp_mpi_* call on this thread
 * (length in bytes, 0 if none; a NUL-terminated prefix of at most
 * capacity - 1 bytes copied into buf), as lepp_mesh_last_error does.
 */
size_t lepp_mpi_last_error(char *buf, size_t capacity);

/*
 * Checks that the parts agree: every rank's handle is a part whose rank is
 * the rank in `comm`; every neighbour rank is in range and lists this rank
 * back; the shared edges with each neighbour, as global id pairs, are the
 * same list on both sides, and the endpoints have the same coordinates.
 * LEPP_ERR_PARTITION on every rank otherwise, the message naming the edge,
 * the ids and the ranks. Costs one all-to-all of P integers plus one message
 * to each neighbour.
 */
int lepp_mpi_check_partition(MPI_Comm comm, const LeppMesh *part);

/*
 * Collective: agrees on the outcome of local calls. Each rank passes the
 * status of its own lepp call (a mark, a read, ...) and the handle it was
 * made on (NULL for a call without one: its message is the thread's). Every
 * rank returns LEPP_OK when every rank passed LEPP_OK; otherwise the status
 * of the lowest rank that failed, and lepp_mpi_last_error says which rank
 * and why ("lepp_mpi_agree: rank 2: the local call: ..." there, "failed on
 * rank 2 (not here): ..." elsewhere). So a bad mark on one rank becomes an
 * error on every rank before anyone enters lepp_mpi_refine.
 */
int lepp_mpi_agree(MPI_Comm comm, int status, const LeppMesh *mesh);

/*
 * Refines the pending marks (lepp_mesh_mark* on each part) of the
 * partitioned mesh: lepp_part_begin, then rounds of lepp_part_refine_round,
 * the interface splits sent to the neighbour ranks and accepted there (in
 * ascending rank order), until no rank got new work; lepp_part_end. The
 * union of the parts is then the mesh lepp_mesh_refine gives for the same
 * marks on the whole mesh, whatever the partition; new interface vertices
 * have the same global id on both sides. Afterwards each part's triangle
 * and vertex parents (lepp_mesh_get_triangle_parents / _vertex_parents)
 * relate it to the part before the call, and its shared edges are the new
 * interface. `stats` may be NULL; it is filled after a failure too. A rank
 * with no marks still takes part (its neighbours may give it work); a rank
 * with an empty part too.
 *
 * It checks the neighbour relation (who expects a message from whom) but
 * trusts the shared edges themselves: parts made by lepp_mpi_scatter are
 * right; for parts you built with lepp_mesh_set_partition, call
 * lepp_mpi_check_partition once, and the refine keeps them consistent from
 * then on. A failed refine is an error on every rank and leaves each part
 * conforming, but the interface may be half split: restart the step from
 * your last good state. The marks it did not reach are pending again from
 * the next lepp_mpi_refine (or lepp_part_begin), which abandons the
 * unfinished step.
 */
int lepp_mpi_refine(MPI_Comm comm, LeppMesh *part, LeppMpiStats *stats);

/*
 * Distributes `whole` (read on `root` only; NULL elsewhere) by `part_of`
 * (root only: one rank in 0..size-1 per triangle, in the handle's order):
 * each rank receives in *part a new handle of its triangles (in whole's
 * order), their vertices (in order of first use), markers, global ids
 * (whole's 0-based vertex index) and interface, in whole's index base. A rank given no triangles
 * gets a handle with none. Free it with lepp_mesh_free. On failure *part is
 * NULL on every rank.
 */
int lepp_mpi_scatter(MPI_Comm comm, int root, const LeppMesh *whole, const int32_t *part_of,
                     LeppMesh **part);

/*
 * The reverse: root receives in *whole the union of every rank's part,
 * vertices merged by global id (sorted by it), triangles rank by rank, with
 * their edge and triangle markers (lepp_mesh_merge_parts). Elsewhere *whole
 * is set to NULL. An id with different coordinates on two ranks is
 * LEPP_ERR_PARTITION.
 */
int lepp_mpi_gather(MPI_Comm comm, int root, const LeppMesh *part, LeppMesh **whole);

/*
 * Not collective: a partition of the triangles of `whole` into `nparts`
 * parts, part_of[t] in 0..nparts-1 (capacity lepp_mesh_num_triangles).
 * With METIS (mpi/lepp_mpi.c compiled with -DLEPP_WITH_METIS, linked with
 * -lmetis): METIS_PartGraphKway on the dual graph (triangles joined across
 * their edges). Without: recursive coordinate bisection of the centroids.
 * Both are deterministic: the same mesh gives the same partition. Parts may
 * be empty when nparts exceeds the triangles.
 */
int lepp_mpi_partition(const LeppMesh *whole, int nparts, int32_t *part_of);

/*
 * A global numbering 0..N-1 of the vertices of the partitioned mesh, what a
 * distributed solver needs for its rows: each global id is owned by the
 * lowest rank that holds it; rank r's owned vertices get the numbers
 * offset_r .. offset_r + n_r - 1 in local index order (offset_r the sum of
 * the lower ranks' n), and every rank learns the numbers of the vertices it
 * holds but does not own. global_index[v] and owned[v] (0 or 1) per local
 * vertex (capacity lepp_mesh_num_vertices), *num_global = N (may be NULL).
 * The owner is found by a rendezvous at rank (id mod P), so vertices that
 * two parts share without sharing an edge are numbered once too; an id with
 * different coordinates on two ranks is LEPP_ERR_PARTITION.
 */
int lepp_mpi_number_vertices(MPI_Comm comm, const LeppMesh *part, int64_t *global_index, int32_t *owned,
                             int64_t *num_global);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LEPP_MPI_H */
