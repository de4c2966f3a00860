/* The simulation driver: set-up, the time step and its neighbour loops (src/driver.c and
 * its parts, see src/sim.h). The one place where the compiled-in hydro method and modules
 * (src/modules.c) meet the engine. */
#ifndef MFMSPH_DRIVER_H
#define MFMSPH_DRIVER_H

#include <mpi.h>

/* Flags of driver_run. */
#define DRIVER_RESUME 1    /* resume from the restart files in OutputDir */
#define DRIVER_SET_ASIDE 2 /* a fresh run moves an earlier run's output in OutputDir aside */
#define DRIVER_DRY_RUN 4   /* read the parameters and the IC, compute the forces once, report as JSON, write nothing */

/* Run the simulation described by parameter file `paramfile`, from its IC or, with
 * DRIVER_RESUME in flags, from the restart files in its OutputDir. Returns the process exit
 * status: 0 success (also after a stop by signal or TimeLimitCPU, with a restart
 * written), 1 bad input or I/O failure, 3 the run failed (non-finite values, step
 * below the floor). Once past its set-up, a run states in OutputDir/run_summary.json
 * how it ended, a failure's cause included (docs/architecture.md). */
int driver_run(const char *paramfile, int flags, MPI_Comm comm);

#endif
