/* mfmsph: particle hydrodynamics (MFM or SPH) for liquid-gas flow.
 * Usage: mpirun -np N mfmsph params.txt [1] [--set-aside]   (1: resume from the restart files) */
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#include "driver.h"
#include "outdir.h"

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    int status;
    /* a trailing --set-aside lets a fresh run move an earlier run's output aside */
    const int set_aside = argc >= 3 && strcmp(argv[argc - 1], OUTDIR_SET_ASIDE_FLAG) == 0;
    const int nargs = argc - set_aside;
    const int resume = nargs == 3 && strcmp(argv[2], "1") == 0;
    if ((nargs == 2 || (nargs == 3 && (strcmp(argv[2], "0") == 0 || resume))) && !(resume && set_aside)) {
        status = driver_run(argv[1], (resume ? DRIVER_RESUME : 0) | (set_aside ? DRIVER_SET_ASIDE : 0), MPI_COMM_WORLD);
    } else {
        if (rank == 0)
            fprintf(stderr, "usage: mpirun -np N %s params.txt [RestartFlag] [%s]\n"
                            "  RestartFlag 1 resumes from OutputDir/restartfiles (same rank count)\n"
                            "  %s (fresh runs only) moves an earlier run's output in OutputDir to "
                            "OutputDir/earlier_run_N/\n", argv[0], OUTDIR_SET_ASIDE_FLAG, OUTDIR_SET_ASIDE_FLAG);
        status = 1;
    }
    MPI_Finalize();
    return status;
}
