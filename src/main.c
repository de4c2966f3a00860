/* mfmsph: particle hydrodynamics (MFM or SPH) for liquid-gas flow.
 * Usage: mpirun -np N mfmsph params.txt */
#include <mpi.h>
#include <stdio.h>

#include "driver.h"

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    int status;
    if (argc != 2) {
        if (rank == 0) fprintf(stderr, "usage: mpirun -np N %s params.txt\n", argv[0]);
        status = 1;
    } else {
        status = driver_run(argv[1], MPI_COMM_WORLD);
    }
    MPI_Finalize();
    return status;
}
