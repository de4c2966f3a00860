/* Run logs that scripts read: conservation.txt (one row per step), timings.txt
 * (seconds per phase of each step), run_summary.json, and the progress line on
 * stdout. Only rank 0 writes; the values passed in are already global. */
#ifndef MFMSPH_LOG_H
#define MFMSPH_LOG_H

#include <stdio.h>

/* Phases of a step whose wall time is recorded. */
enum timer_phase {
    T_DOMAIN,    /* wrapping, migration, re-balancing */
    T_GHOSTS,    /* ghost creation (placed in cell order) and refreshes */
    T_CELLS,     /* the cell grid and the local particles' sort */
    T_DENSITY,   /* density loop (and smoothing-length iteration) */
    T_GRADIENT,  /* gradient loop */
    T_FORCE,     /* force loop */
    T_TIMESTEP,  /* time-step criterion */
    T_INTEGRATE, /* kicks and drift */
    T_IO,        /* snapshots and logs */
    T_NPHASES
};

/* Global sums written each step. */
struct conserved {
    double mass;         /* total mass */
    double mom[3];       /* total momentum */
    double ekin;         /* kinetic energy */
    double sum_m_abs_u;  /* sum of m |u|, the scale for momentum errors */
    double wall_force[3]; /* force of the fluid on the wall particles (BOX_BND_PARTICLES; else 0) */
};

/* What stopped a run before TimeMax, for run_summary.json's "failure". */
enum failure_kind {
    FAILURE_NONE,           /* the run did not fail: "failure": null */
    FAILURE_NONFINITE,      /* "nonfinite": a particle's quantity became NaN or infinite */
    FAILURE_TIMESTEP_FLOOR, /* "timestep_floor": the step fell below MinSizeTimestep or cannot advance the time */
    FAILURE_STOPPED,        /* "stopped": a signal or TimeLimitCPU stopped it, a restart written */
    FAILURE_ERROR           /* "error": any other fatal error (I/O) */
};

/* Length of a failure message. */
#define FAILURE_MESSAGE_LEN 2048

/* The cause of a failure. */
struct run_failure {
    enum failure_kind kind;         /* FAILURE_NONE when the run did not fail */
    long step;                      /* step at which it stopped */
    double time;                    /* simulation time then [time] */
    int has_particle;               /* 1: particle_id names the particle at fault */
    unsigned long long particle_id; /* its ParticleID */
    char quantity[32];              /* the quantity at fault ("density", "acceleration", ...); "" for none */
    int has_value;                  /* 1: value holds a number */
    double value;                   /* the time step for FAILURE_TIMESTEP_FLOOR [time] */
    char message[FAILURE_MESSAGE_LEN]; /* the message the engine printed (stderr after "error: "; stdout for a stop) */
};

struct runlog {
    FILE *cons;                /* conservation.txt */
    FILE *timing;              /* timings.txt */
    double t_phase[T_NPHASES]; /* wall seconds per phase in the current step */
    double t_total[T_NPHASES]; /* summed over the run */
    double wall_start;         /* MPI_Wtime at start */
    double wall_before;        /* wall seconds of the run's earlier parts (a resumed run) */
    double cpu_before;         /* CPU seconds (all ranks) of the run's earlier parts */
    long step_start;           /* step this part started from (0, or the restart's) */
    double t_start;            /* simulation time at start: the ETA is from this part's progress */
    double last_print;         /* MPI_Wtime of the last progress line */
    long last_step_printed;    /* step of the last progress line */
    double ghosts_per_step;    /* ghost copies summed over ranks, per force computation */
    double messages_per_step;  /* messages between ranks (all exchanges), per force computation */
    double bytes_per_step;     /* bytes between ranks, per force computation */
    size_t record_bytes;       /* bytes of one packed particle */
    long long wall_particles;  /* wall particles (BOX_BND_PARTICLES) summed over ranks; 0 without walls */
    long decompositions;       /* domain decompositions of this part of the run (the first one's included) */
    long imbalance_n;          /* steps whose ranks' work was measured (several ranks), this part */
    double imbalance_sum, imbalance_max, imbalance_last; /* the busiest rank's work over the mean, those steps */
};

/* Open the logs in outdir (rank 0 only; the others get an inert log). With
 * resume_step >= 0 the existing logs are kept up to that step and appended to.
 * Returns 0 or -1. */
int log_open(struct runlog *L, const char *outdir, int rank, long resume_step);

/* Append step's row to conservation.txt and timings.txt, and reset the phase timers. */
void log_step(struct runlog *L, long step, double t, double dt, const struct conserved *c);

/* Print the progress line (throttled to a few per second; `force` prints anyway). */
void log_progress(struct runlog *L, long step, double t, double dt, double t0, double t1, int force);

/* Write run_summary.json; status is "ok" or an error message, failure the cause of a run
 * that stopped early (its kind FAILURE_NONE otherwise). cpu_seconds is this process's part
 * (all ranks); the summary reports the whole run's cost, earlier parts of a resumed run
 * included, and this part's beside it. */
void log_summary(const struct runlog *L, const char *outdir, const char *status, const struct run_failure *failure,
                 long steps, long long nparts, int nranks, long long updates, double cpu_seconds,
                 double max_rss_bytes);

/* Close the log files. */
void log_close(struct runlog *L);

#endif
