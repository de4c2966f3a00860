/* mfmsph: particle hydrodynamics (MFM or SPH) for liquid-gas flow.
 * Usage: mpirun -np N mfmsph params.txt [1]   (1: resume from the restart files) */
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#include "driver.h"

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    int status;
    if (argc == 2 || (argc == 3 && (strcmp(argv[2], "0") == 0 || strcmp(argv[2], "1") == 0))) {
        status = driver_run(argv[1], argc == 3 && argv[2][0] == '1', MPI_COMM_WORLD);
    } else {
        if (rank == 0)
            fprintf(stderr, "usage: mpirun -np N %s params.txt [RestartFlag]\n"
                            "  RestartFlag 1 resumes from OutputDir/restartfiles (same rank count)\n", argv[0]);
        status = 1;
    }
    MPI_Finalize();
    return status;
}
