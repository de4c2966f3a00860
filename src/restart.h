/* Restart files: the complete state of a run, one binary file per rank in
 * OutputDir/restartfiles/restart.<rank>, so that a run resumed with
 * `mfmsph params.txt 1` continues bit for bit as if never stopped (same rank count).
 * Each file is written under a temporary name and renamed when complete.
 *
 * Nothing in a restart file is taken on trust: every file carries a checksum of all its
 * bytes, the run's identity (run id, particle total, BoxSize, phase count and the values of
 * the parameters that must not change), and every field is range-checked; the ranks agree
 * that their files belong to one run and one step before any of it is used. */
#ifndef MFMSPH_RESTART_H
#define MFMSPH_RESTART_H

#include <mpi.h>
#include <stddef.h>
#include <stdint.h>
#include "domain.h"
#include "log.h"
#include "params.h"
#include "particles.h"
#include "runparams.h"

/* Parameters whose values the identity can hold. */
#define RESTART_MAX_FIXED 32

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
    long long updates;                     /* particle updates so far (all ranks) */
    int bins_depth;                        /* INDIVIDUAL_TIMESTEPS: the deepest bin the next cycle may use (else 0) */
    int work_valid;                        /* 1: the file holds each particle's work of the last density pass, the
                                              weights of the next decomposition (several ranks) */
};

/* One parameter that a resumed run must keep: its tag and its value as text. */
struct restart_fixed {
    char tag[40];     /* tag name */
    char value[216];  /* value, as params_print would write it (%.17g) */
};

/* What makes a restart file belong to a run. */
struct restart_identity {
    uint64_t run_id;        /* drawn at the run's fresh start (OutputDir/run_id) */
    long long ntot;         /* particles of all ranks */
    double box;             /* BoxSize [length] */
    int nphases;            /* phases of the phase table */
    int nfixed;             /* entries of fixed */
    struct restart_fixed fixed[RESTART_MAX_FIXED]; /* every parameter but those a resume may change */
};

/* Fill id's parameters from the parameter table (all tags but InitCondFile, OutputDir,
 * TimeMax, TimeLimitCPU, CpuTimeBetRestartFile and MinSizeTimestep, which a resumed run may
 * change) and its BoxSize and phase count from rp; run_id and ntot are the caller's. */
void restart_identity_params(struct restart_identity *id, const struct param_def *defs, int ndefs,
                             const struct run_params *rp);

/* Write the restart files of all ranks; 0 or -1 with err set (same on all ranks). A
 * failed write removes its temporary files. work: each local particle's decomposition weight,
 * written where rs->work_valid (a resumed run that balanced on particle counts instead could
 * cut the domains elsewhere than the uninterrupted run, and sum in another order). */
int restart_write(const char *outdir, MPI_Comm comm, const struct restart_identity *id,
                  const struct restart_state *rs, const struct domain *D, const struct particles *P,
                  const double *work, char *err, size_t errlen);

/* Read this rank's restart file into rs, D's ORB tree, P's local particles and, where
 * rs->work_valid, the particles' decomposition weights into *work (grown to *work_cap bytes
 * as needed). id is the
 * identity the resumed run expects (its run_id from OutputDir/run_id; ntot is not checked
 * when 0), rp its parameters (for the range checks: phases, box, time line). Refuses, naming
 * the file and the field or parameter: files of another format, build, rank count or run,
 * damaged files (checksum, sizes, any field out of range), files of different steps, and a
 * run whose parameters changed or whose TimeMax is not beyond the restart time.
 * 0 or -1 with err set (the same on all ranks). */
int restart_read(const char *outdir, MPI_Comm comm, const struct restart_identity *id, const struct run_params *rp,
                 struct restart_state *rs, struct domain *D, struct particles *P, double **work, size_t *work_cap,
                 char *err, size_t errlen);

#endif
