/* Restart files: the complete state of a run, one binary file per rank in
 * OutputDir/restartfiles/restart.<rank>, so that a run resumed with
 * `mfmsph params.txt 1` continues bit for bit as if never stopped (same rank count).
 * Each file is written under a temporary name and renamed when complete. */
#ifndef MFMSPH_RESTART_H
#define MFMSPH_RESTART_H

#include <mpi.h>
#include <stddef.h>
#include "domain.h"
#include "log.h"
#include "particles.h"

/* The driver's scalar state that a restart carries. */
struct restart_state {
    long step;        /* steps done */
    double t;         /* time */
    double next_out;  /* time of the next snapshot */
    int snap;         /* number of the next snapshot */
    double width;     /* ghost layer / cell width */
    /* cost of the run so far, so that a resumed run reports the whole run's */
    double cpu_seconds;                    /* CPU seconds of all ranks */
    double wall_seconds;                   /* wall seconds */
    double phase_seconds[T_NPHASES];       /* rank 0's wall seconds per loop */
};

/* Write the restart files of all ranks; 0 or -1 with err set (same on all ranks). */
int restart_write(const char *outdir, MPI_Comm comm, const struct restart_state *rs, const struct domain *D,
                  const struct particles *P, char *err, size_t errlen);

/* Read this rank's restart file into rs, D's ORB tree and P's local particles.
 * Refuses files of another rank count or another build; 0 or -1 with err set. */
int restart_read(const char *outdir, MPI_Comm comm, struct restart_state *rs, struct domain *D, struct particles *P,
                 char *err, size_t errlen);

#endif
