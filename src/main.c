/* mfmsph: particle hydrodynamics (MFM or SPH) for liquid-gas flow.
 * Usage: mpirun -np N mfmsph params.txt [1] [--set-aside] [--dry-run]   (1: resume from the restart files) */
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#include "driver.h"
#include "outdir.h"

/* Print the command line's usage and the parameter file's outline to `out`. */
static void print_usage(FILE *out, const char *prog)
{
    fprintf(out, "usage: mpirun -np N %s params.txt [RestartFlag] [" OUTDIR_SET_ASIDE_FLAG "] [--dry-run]\n"
                 "  params.txt   GIZMO-style 'Tag value' lines, %% starts a comment; every tag is required\n"
                 "               (README.md, 'Parameter file'); the values in force are printed at start-up\n"
                 "  RestartFlag  0: start from InitCondFile (default); 1: resume from OutputDir/restartfiles\n"
                 "               (same rank count)\n"
                 "  " OUTDIR_SET_ASIDE_FLAG "  (fresh runs only) moves an earlier run's output in OutputDir to\n"
                 "               OutputDir/earlier_run_N/ instead of refusing to start\n"
                 "  --dry-run    read the parameters and the IC, compute the forces once and print as JSON the\n"
                 "               first step's dt and its limit, neighbour counts, memory and the estimated\n"
                 "               cost to TimeMax; writes nothing (fresh runs only)\n"
                 "  -h, --help   print this and exit\n"
                 "exit status: 0 done (or stopped with a restart written), 1 bad input or I/O failure,\n"
                 "             3 the run failed (non-finite value or time-step collapse)\n", prog);
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    int status;
    /* trailing options: --set-aside lets a fresh run move an earlier run's output aside,
     * --dry-run reports the first step's figures and writes nothing */
    int set_aside = 0, dry = 0, nargs = argc;
    while (nargs > 2 && (strcmp(argv[nargs - 1], OUTDIR_SET_ASIDE_FLAG) == 0 || strcmp(argv[nargs - 1], "--dry-run") == 0)) {
        if (strcmp(argv[nargs - 1], "--dry-run") == 0) dry = 1;
        else set_aside = 1;
        nargs--;
    }
    const int resume = nargs == 3 && strcmp(argv[2], "1") == 0;
    if (argc >= 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0)) {
        if (rank == 0) print_usage(stdout, argv[0]);
        status = 0;
    } else if ((nargs == 2 || (nargs == 3 && (strcmp(argv[2], "0") == 0 || resume))) && !(resume && (set_aside || dry))) {
        status = driver_run(argv[1], (resume ? DRIVER_RESUME : 0) | (set_aside ? DRIVER_SET_ASIDE : 0) |
                                         (dry ? DRIVER_DRY_RUN : 0), MPI_COMM_WORLD);
    } else {
        if (rank == 0) print_usage(stderr, argv[0]);
        status = 1;
    }
    MPI_Finalize();
    return status;
}
