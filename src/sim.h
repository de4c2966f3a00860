/* The state of one run and the functions the driver's parts share: set-up (src/setup.c),
 * the smoothing-length iteration (src/smoothing.c), the force computation and its neighbour
 * loops (src/forces.c), the step (src/step.c) and the run loop around them (src/driver.c).
 * Internal to those files; callers use driver.h. */
#ifndef MFMSPH_SIM_H
#define MFMSPH_SIM_H

#include <mpi.h>
#include <stddef.h>

#include "cells.h"
#include "common.h"
#include "domain.h"
#include "io.h"
#include "log.h"
#include "modules.h"
#include "particles.h"
#include "restart.h"
#include "runparams.h"

/* A particle's own work in a step (its hooks, equation of state, time step, kick and drift, sorting)
 * in units of a pair's in the neighbour loops: about three in the 2D profiles (these passes take about
 * 12 % of a step, the ~18 pairs a particle heads about 85 %). */
#define SIM_PARTICLE_WORK 3.0
/* Length of error messages. */
#define ERRLEN 2048
/* Ghost layer margin over the largest support when smoothing lengths adapt. */
#define GHOST_MARGIN_ADAPTIVE 1.15

struct surften_params;
struct pair_bits;
struct neighbour_coords;
struct bin_cap;

/* Everything one run holds. */
struct sim {
    MPI_Comm comm;              /* communicator */
    int rank, nranks;           /* this rank, number of ranks */
    struct run_params rp;       /* engine parameters and phase table */
    void *mparams[MODULE_COUNT]; /* each module's parameter block (NULL for none), indexed by enum module_index */
    const struct surften_params *st; /* the surface-tension module's block, for its pair functions */
    struct particles P;         /* particles */
    struct domain D;            /* decomposition and ghosts */
    struct cell_grid G;         /* neighbour cells */
    struct runlog L;            /* logs */
    double width;               /* current ghost layer / cell width [length] */
    long long ntot;             /* particles in all ranks */
    double t;                   /* time */
    long step;                  /* steps done */
    double next_out;            /* time of the next snapshot */
    int snap;                   /* number of the next snapshot */
    int resumed;                /* 1 when the state came from restart files */
    double ghost_sum;           /* ghosts summed over the force computations (this rank) */
    long nforce;                /* force computations done */
    double last_restart;        /* MPI_Wtime of the last restart file */
    struct restart_identity ident; /* the run's identity, carried by its restart files */
    int set_aside;              /* a fresh run may move an earlier run's output aside */
    int dry_run;                /* set up, one force computation, report, write nothing */
    int locked;                 /* OutputDir's lock is held */
    struct io_units units;      /* the IC's unit system, stated in every snapshot */
    struct run_failure failure; /* why the run stopped early (kind FAILURE_NONE while it has not) */
    double *H_inv;              /* 1/H of each local and ghost slot, refreshed by every density pass [1/length] */
    size_t H_inv_cap;           /* bytes of H_inv */
    double H_inv_all;           /* the one 1/H of every slot where all have the same (fixed smoothing lengths), else 0 */
    struct pair_bits *bits;     /* the density pass's candidate outcomes, one per loop unit (src/forces.c) */
    int nbits;                  /* entries of bits */
    struct neighbour_coords *coords; /* positions and H by component for the density pass's test (src/forces.c) */
    long long updates;          /* particle force computations done by this process (all ranks) */
    double *work;               /* with several ranks, each local particle's work in the last density pass, in
                                   pairs: its own (SIM_PARTICLE_WORK) and the pairs it heads (src/forces.c),
                                   the weights of the next decomposition (src/step.c) */
    size_t work_cap;            /* bytes of work */
    int work_valid;             /* 1 from a density pass to the next migration (work's slots are the locals') */
#ifdef INDIVIDUAL_TIMESTEPS
    int tb_partial;             /* 1 while a force computation serves only the active particles (src/timebins.c) */
    int tb_violation;           /* set by a density pass that met an active pair two or more bins apart */
    int tb_changed;             /* set by a limiter sweep that moved a particle to a faster bin */
    int tb_cross;               /* 1 while the force loop visits only the pairs of two bins */
    const unsigned char *live_gradient, *live_force; /* the loops' pair filters (NULL: every pair) */
    unsigned char *cell_live;   /* per cell, where a filtered loop's live particles are (src/neighbour_loop.h) */
    size_t cell_live_cap;       /* bytes of cell_live */
    double (*acc_keep)[3];      /* the inactive particles' accelerations over a force loop */
    size_t acc_keep_cap;        /* bytes of acc_keep */
    char *tb_save;              /* the local particles at the start of the cycle, packed, for a roll-back */
    size_t tb_save_cap;         /* bytes of tb_save */
    int tb_kcap;                /* deepest bin the next cycle may use */
    struct bin_cap *tb_caps;    /* particles a rolled-back cycle found too slow, and the bin each may take
                                   when the cycle runs again (src/timebins.c) */
    size_t tb_ncaps, tb_caps_cap; /* entries used and allocated */
    long tb_cycles, tb_rollbacks; /* cycles done, and cycles rolled back */
#endif
};

/* Add the wall seconds since t0 to phase p of the step. */
static inline void timer_add(struct sim *S, enum timer_phase p, double t0) { S->L.t_phase[p] += MPI_Wtime() - t0; }

/* Hook h of every module that has one, in table order, over the local particles. */
static inline void sim_run_hook(struct sim *S, enum module_hook h)
{
    for (int m = 0; m < MODULE_COUNT; m++)
        if (modules[m]->hook[h]) modules[m]->hook[h](&S->P, &S->rp, S->mparams[m], S->P.n_local);
}

/* 1 when a module needs the gradient loop. */
static inline int sim_gradient_loop(void)
{
    for (int m = 0; m < MODULE_COUNT; m++)
        if (modules[m]->gradient_loop) return 1;
    return 0;
}

/* src/setup.c: parameters, OutputDir, the IC (checked) or the restart files; 0 or exit status 1. */
int sim_setup(struct sim *S, const char *paramfile);

/* src/smoothing.c: the density loop, iterating the smoothing lengths first when DesNumNgb > 0. */
void sim_density(struct sim *S);
/* src/smoothing.c: largest support radius of all particles [length] (collective). */
double sim_global_max_H(struct sim *S);
/* src/smoothing.c: neighbour number of particle i from its kernel sum, N = c_d H^d omega. */
double sim_neighbour_number(const struct particles *P, size_t i);

/* src/forces.c: free what the density pass keeps for the loops after it (struct sim's bits, coords). */
void sim_free_neighbour_scratch(struct sim *S);

/* src/forces.c: cell grid over the local particles and ghosts within S->width. */
void sim_prepare_neighbours(struct sim *S);
/* src/forces.c: one density pass, the kernel sums of every local particle. */
void sim_density_pass(struct sim *S);
/* src/forces.c: the cells, ghosts, density, walls' state and gradients at the current positions,
 * what the force loop reads (without it: a resumed binned run's pairs for its limiter). */
void sim_neighbour_state(struct sim *S);
/* src/forces.c: density, gradients and forces at the current positions; 0 or exit status 3. */
int sim_compute_forces(struct sim *S);

#ifdef INDIVIDUAL_TIMESTEPS
/* src/forces.c: the neighbour limiter over the last density pass's pairs, swept until no particle
 * moves on any rank: no particle more than one bin slower than a neighbour; then P->need marks the
 * particles with a neighbour in another bin (the ghosts' bins are their owners'). Collective. */
void sim_timebins_limit(struct sim *S);
/* src/forces.c: split the accelerations of the last force computation (all particles active) by
 * the current bins: the shares of pairs with a faster neighbour go from acc to acc_fast. */
void sim_timebins_reclassify(struct sim *S);
/* src/timebins.c: one cycle of individual steps from S->t (every particle synchronised), ending at
 * t_stop at the latest, its length in *length; 0 or the exit status of a failure. */
int sim_cycle(struct sim *S, double t_stop, double *length);
/* src/timebins.c: note that the particle with this ID may take at most bin `bin` when the cycle runs
 * again (not thread-safe: callers in a parallel region hold a lock). */
void timebins_add_cap(struct sim *S, uint64_t id, int bin);
/* src/timebins.c: free the cycle's buffers. */
void sim_timebins_free(struct sim *S);
#endif

/* src/step.c: the largest step particle i allows (the engine's limits, every module's, MaxSizeTimestep). */
double sim_particle_step(const struct sim *S, size_t i);
/* src/step.c: the smallest step of the local particles (walls left out), each particle's step into
 * each[0 .. n_local - 1] where each is not NULL (walls' too). */
double sim_local_steps(const struct sim *S, double *each);
/* src/step.c: global time step, the smallest limit of all particles [time] (collective). */
double sim_global_timestep(struct sim *S);
/* src/step.c: periodic wrap, re-balance where needed, and migration of the particles that left
 * this rank's domain. */
void sim_update_domains(struct sim *S);
/* src/step.c: advance one step of size dt, ending at t_stop when dt reaches it; 0 or exit status 3. */
int sim_step(struct sim *S, double dt, double t_stop);
/* src/step.c: global sums for conservation.txt (collective). */
void sim_conserved_sums(const struct sim *S, struct conserved *c);

/* src/driver.c: stop the run cleanly on a failure seen by the ranks with mine = 1, each with
 * its cause in F (kind, particle, quantity, value, message; step and time are filled in here):
 * the lowest such rank's cause is recorded on every rank for run_summary.json and its message
 * printed; the state at failure is written. Collective; returns 3. */
int sim_fail_run(struct sim *S, int mine, struct run_failure *F);

#endif
