/* mpi_refine.c: the installed MPI layer (share/lepp/lepp_mpi.c, built by mpicc
 * with the installed lepp_mpi.h) on 2 ranks: a square of two triangles, one
 * per rank, scattered, refined uniformly, gathered; root checks the count. */
#include "lepp_mpi.h"

#include <stdio.h>

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    int rank, size, status;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const double xy[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    const lepp_index_t tri[6] = {0, 1, 2, 0, 2, 3};
    int32_t part_of[2] = {0, size > 1 ? 1 : 0};
    LeppMesh *whole = NULL, *part = NULL, *merged = NULL;
    if (rank == 0 && lepp_mesh_from_triangles(xy, 4, tri, 2, 0, &whole) != LEPP_OK) MPI_Abort(MPI_COMM_WORLD, 2);
    status = lepp_mpi_scatter(MPI_COMM_WORLD, 0, whole, part_of, &part);
    if (status == LEPP_OK) status = lepp_mesh_mark_all(part);
    LeppMpiStats st = {.size = sizeof st};
    if (status == LEPP_OK) status = lepp_mpi_refine(MPI_COMM_WORLD, part, &st);
    if (status == LEPP_OK) status = lepp_mpi_gather(MPI_COMM_WORLD, 0, part, &merged);
    int ok = status == LEPP_OK && (rank != 0 || lepp_mesh_num_triangles(merged) == 4);
    if (rank == 0) {
        char msg[512];
        lepp_mpi_last_error(msg, sizeof msg);
        printf("mpi_refine on %d ranks: %s (%zu rounds)%s%s\n", size, ok ? "ok" : "FAILED", st.rounds,
               status ? ": " : "", status ? msg : "");
    }
    lepp_mesh_free(whole), lepp_mesh_free(part), lepp_mesh_free(merged);
    MPI_Finalize();
    return !ok;
}
