/* The simulation driver: set-up, the time step and its neighbour loops. The one
 * place where the compiled-in hydro method and modules meet the engine. */
#ifndef MFMSPH_DRIVER_H
#define MFMSPH_DRIVER_H

#include <mpi.h>

/* Run the simulation described by parameter file `paramfile`. Returns the process
 * exit status: 0 success, 1 bad input, 3 the run failed (non-finite values, step
 * below the floor). */
int driver_run(const char *paramfile, MPI_Comm comm);

#endif
