/* Small MPI helpers; see mpiutil.h. */
#include "mpiutil.h"

#include <stdio.h>
#include <stdlib.h>

int mpi_agree_on_error(MPI_Comm comm, int failed, char *msg, size_t msglen)
{
    int rank, nranks, first;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &nranks);
    int mine = failed ? rank : nranks;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == nranks) return 0;
    MPI_Bcast(msg, (int)msglen, MPI_CHAR, first, comm);
    return -1;
}

void *mpi_scratch_grow(void *buf, size_t *cap, size_t bytes, const char *what)
{
    if (*cap >= bytes) return buf;
    free(buf);
    *cap = bytes + bytes / 4 + 64;
    buf = malloc(*cap);
    if (!buf) {
        fprintf(stderr, "error: out of memory for %s (%zu bytes)\n", what, *cap);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return buf;
}
