/* Small MPI helpers; see mpiutil.h. */
#include "mpiutil.h"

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
