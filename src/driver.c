/* The simulation driver; see driver.h.
 *
 * A step is kick-drift-kick leapfrog with one global time step:
 *   v += a dt/2;  x += v dt;  (v_pred = v + a dt/2)
 *   forces at the new positions (density, [gradients], force loops);  v += a dt/2.
 * Each loop runs over the cell grid once; the per-pair physics are the inline
 * functions of the compiled-in method (hydro/hydro.h) and modules
 * (surface_tension/surface_tension.h). */
#include "driver.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include "cells.h"
#include "common.h"
#include "domain.h"
#include "gravity.h"
#include "hydro/hydro.h"
#include "io.h"
#include "kernel.h"
#include "log.h"
#include "mpiutil.h"
#include "outdir.h"
#include "pair.h"
#include "params.h"
#include "particles.h"
#include "restart.h"
#include "runparams.h"
#include "surface_tension/surface_tension.h"
#include "timestep.h"
#include "walls.h"

#define HAS_GRADIENT_LOOP (HYDRO_HAS_GRADIENT_LOOP || SURFTEN_HAS_GRADIENT_LOOP)
#define ERRLEN 2048
/* Smoothing-length iteration: relative tolerance on the neighbour number, and passes. */
#define H_ITER_TOL 1e-4
#define H_ITER_MAX 40
/* Ghost layer margin over the largest support when smoothing lengths adapt. */
#define GHOST_MARGIN_ADAPTIVE 1.15
/* Re-balance the domains when the largest rank holds this much more than the mean. */
#define REBALANCE_THRESHOLD 1.10

/* Everything one run holds. */
struct sim {
    MPI_Comm comm;              /* communicator */
    int rank, nranks;           /* this rank, number of ranks */
    struct run_params rp;       /* engine parameters and phase table */
    struct surften_params st;   /* surface-tension parameters */
    struct gravity_params grav; /* uniform body force (GRAVITY_UNIFORM; else zero) */
    struct walls walls;         /* the wall extrapolation loop's sums (BOX_BND_PARTICLES) */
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
    double *H_inv;              /* 1/H of each local and ghost slot, refreshed by every pair loop [1/length] */
    size_t H_inv_cap;           /* slots of H_inv */
};

/* 1/H of every local and ghost slot, for the pair loops (a division per particle, not per pair). */
static void sim_fill_H_inv(struct sim *S)
{
    const size_t n = S->P.n_local + S->P.n_ghost;
    if (S->H_inv_cap < n) {
        S->H_inv_cap = n + n / 4 + 16;
        free(S->H_inv);
        S->H_inv = malloc(S->H_inv_cap * sizeof *S->H_inv);
        if (!S->H_inv) {
            fprintf(stderr, "error: out of memory for 1/H of %zu particle slots\n", n);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
PARALLEL_FOR
    for (size_t i = 0; i < n; i++) S->H_inv[i] = 1.0 / S->P.H[i];
}

/* Set by SIGTERM and SIGINT: the run writes a restart and stops after this step. */
static volatile sig_atomic_t stop_signal = 0;

static void on_stop_signal(int sig) { stop_signal = sig; }

static void timer_add(struct sim *S, enum timer_phase p, double t0) { S->L.t_phase[p] += MPI_Wtime() - t0; }

/* ------------------------------------------------------------- neighbour loops */

/* LOOP_WALL: the wall particles' state from the fluid (BOX_BND_PARTICLES, src/walls.h). */
enum loop_kind { LOOP_DENSITY, LOOP_WALL, LOOP_GRADIENT, LOOP_FORCE };

/* The per-pair work of each loop; `kind` is a constant at every call, so the
 * switch folds away when the loop is inlined. */
static inline __attribute__((always_inline)) void pair_interact(struct sim *S, enum loop_kind kind, size_t i,
                                                                size_t j, const double dx[3], double r2, int both)
{
    struct particles *P = &S->P;
    struct pair_geom g;
    pair_geom_make_inv(dx, r2, S->H_inv[i], S->H_inv[j], &g);
    switch (kind) {
    case LOOP_DENSITY:
        P->wsum[i] += g.Wi;
        if (both) P->wsum[j] += g.Wj;
        if (S->rp.DesNumNgb > 0.0) { /* only the smoothing-length iteration needs d omega / dH */
            P->dwsum_dH[i] += kernel_dW_dH(g.r, S->H_inv[i]);
            if (both) P->dwsum_dH[j] += kernel_dW_dH(g.r, S->H_inv[j]);
        }
        hydro_density_pair(P, &S->rp, i, j, &g, both);
        break;
    case LOOP_WALL:
#ifdef BOX_BND_PARTICLES
        walls_extrapolation_pair(&S->walls, P, i, j, &g, both);
#endif
        break;
    case LOOP_GRADIENT:
        hydro_gradient_pair(P, &S->rp, i, j, &g, both);
        surften_gradient_pair(P, &S->rp, &S->st, i, j, &g, both); /* walls carry the mirrored colour */
        break;
    case LOOP_FORCE:
#ifdef BOX_BND_PARTICLES
        if (walls_pair_has_wall(P, i, j)) { /* a wall face; two walls do not interact */
            if (walls_is_wall(P, i) && walls_is_wall(P, j)) break;
            hydro_wall_force_pair(P, &S->rp, i, j, &g, both);
            surften_force_pair(P, &S->rp, &S->st, i, j, &g, both); /* the fluid's curvature sees the mirror */
            break;
        }
#endif
        hydro_force_pair(P, &S->rp, i, j, &g, both);
        surften_force_pair(P, &S->rp, &S->st, i, j, &g, both);
        break;
    }
}

/* Pairs between local slots [a0, a1) and slots [b0, b1); `both` updates the second too.
 * With same = 1 the ranges are one cell's locals and each pair is met once. */
static inline __attribute__((always_inline)) void cell_pairs(struct sim *S, enum loop_kind kind, size_t a0,
                                                             size_t a1, size_t b0, size_t b1, int both, int same)
{
    const struct particles *P = &S->P;
    for (size_t i = a0; i < a1; i++) {
        const double xi = P->pos[i][0], yi = P->pos[i][1], zi = P->pos[i][2];
        const double Hi = P->H[i];
        for (size_t j = same ? i + 1 : b0; j < b1; j++) {
            const double dx[3] = {xi - P->pos[j][0], yi - P->pos[j][1], zi - P->pos[j][2]};
            const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
            const double Hm = Hi > P->H[j] ? Hi : P->H[j];
            if (r2 < Hm * Hm) pair_interact(S, kind, i, j, dx, r2, both);
        }
    }
}

/* All pairs that cell (cx, cy, cz) owns: with itself and with its half stencil.
 * Local-local pairs update both particles; local-ghost pairs only the local one.
 * The particles it touches all lie in the cell and its 3^d - 1 neighbours. */
static inline __attribute__((always_inline)) void cell_work(struct sim *S, enum loop_kind kind, int cx, int cy,
                                                            int cz)
{
    const struct cell_grid *G = &S->G;
    const size_t c = ((size_t)cz * G->n[1] + cy) * G->n[0] + cx;
    const size_t l0 = G->lstart[c], l1 = G->lstart[c + 1];
    const size_t g0 = G->gstart[c], g1 = G->gstart[c + 1];
    cell_pairs(S, kind, l0, l1, l0, l1, 1, 1);
    cell_pairs(S, kind, l0, l1, g0, g1, 0, 0);
    for (int s = 0; s < G->nstencil; s++) {
        const int nx = cx + G->stencil[s][0], ny = cy + G->stencil[s][1], nz = cz + G->stencil[s][2];
        if (nx < 0 || ny < 0 || nz < 0 || nx >= G->n[0] || ny >= G->n[1] || nz >= G->n[2]) continue;
        const size_t d = ((size_t)nz * G->n[1] + ny) * G->n[0] + nx;
        const size_t m0 = G->lstart[d], m1 = G->lstart[d + 1];
        cell_pairs(S, kind, l0, l1, m0, m1, 1, 0);
        cell_pairs(S, kind, l0, l1, G->gstart[d], G->gstart[d + 1], 0, 0);
        cell_pairs(S, kind, m0, m1, g0, g1, 0, 0);
    }
}

/* All pairs owned by the cells of layers [l0, l1) along the grid's last axis (y in 2D, z in 3D). */
static inline __attribute__((always_inline)) void layer_work(struct sim *S, enum loop_kind kind, int l0, int l1)
{
    const struct cell_grid *G = &S->G;
#if DIM == 3
    for (int cz = l0; cz < l1; cz++)
        for (int cy = 0; cy < G->n[1]; cy++)
            for (int cx = 0; cx < G->n[0]; cx++) cell_work(S, kind, cx, cy, cz);
#else
    for (int cy = l0; cy < l1; cy++)
        for (int cx = 0; cx < G->n[0]; cx++) cell_work(S, kind, cx, cy, 0);
#endif
}

/* Visit every interacting pair once. With OPENMP the cell layers along the last axis are
 * grouped in slabs of two, taken in two colours (even slabs, then odd): a cell touches
 * particles of its own layer and the next one on either side, so slab s reaches layers
 * 2s-1 .. 2s+2 and never meets what slab s+2 reaches (from 2s+3). Threads take whole slabs,
 * which keeps each thread's particles contiguous in memory, and need no locks; every
 * particle is touched by at most one slab of each colour, in a fixed cell order, so its
 * sums are added in the same order at any thread count. */
#ifdef OPENMP
/* The slab loop for one loop kind, written out per kind so that each outlined parallel
 * region sees its kind as a constant (one region taking the kind as a variable kept the
 * per-pair switch and lost the inlining). */
#define SLAB_LOOP(KIND)                                                                    \
    for (int colour = 0; colour < 2; colour++) {                                          \
        _Pragma("omp parallel for schedule(dynamic, 1)")                                  \
        for (int slab = colour; slab < nslab; slab += 2)                                  \
            layer_work(S, KIND, 2 * slab, 2 * slab + 2 < layers ? 2 * slab + 2 : layers); \
    }
#endif

static inline __attribute__((always_inline)) void neighbour_loop(struct sim *S, enum loop_kind kind)
{
    const struct cell_grid *G = &S->G;
    const int layers = G->n[DIM - 1];
    sim_fill_H_inv(S);
#ifdef OPENMP
    const int nslab = (layers + 1) / 2;
    switch (kind) {
    case LOOP_DENSITY: SLAB_LOOP(LOOP_DENSITY) break;
    case LOOP_WALL: SLAB_LOOP(LOOP_WALL) break;
    case LOOP_GRADIENT: SLAB_LOOP(LOOP_GRADIENT) break;
    case LOOP_FORCE: SLAB_LOOP(LOOP_FORCE) break;
    }
#else
    layer_work(S, kind, 0, layers);
#endif
}

/* ------------------------------------------------------------- the step's parts */

/* Largest support radius of all particles. */
static double global_max_H(struct sim *S)
{
    double h = 0.0, hmax;
    for (size_t i = 0; i < S->P.n_local; i++) h = fmax(h, S->P.H[i]);
    MPI_Allreduce(&h, &hmax, 1, MPI_DOUBLE, MPI_MAX, S->comm);
    return hmax;
}

/* Cell grid over this rank's particles and ghosts within S->width, locals and ghosts sorted. */
static void prepare_neighbours(struct sim *S)
{
    struct particles *P = &S->P;
    double t0 = MPI_Wtime();
    P->n_ghost = 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < P->n_local; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], P->pos[i][k]);
            hi[k] = fmax(hi[k], P->pos[i][k]);
        }
    if (P->n_local == 0)
        for (int k = 0; k < 3; k++) lo[k] = hi[k] = 0.0;
    for (int k = 0; k < DIM; k++) {
        lo[k] -= S->width;
        hi[k] += S->width;
    }
    cells_setup(&S->G, lo, hi, S->width, P->n_local);
    cells_sort_local(&S->G, P);
    timer_add(S, T_CELLS, t0);
    t0 = MPI_Wtime();
    domain_build_ghosts(&S->D, P, S->width);
    timer_add(S, T_GHOSTS, t0);
    t0 = MPI_Wtime();
    cells_sort_ghosts(&S->G, P, S->D.ghost_order);
    timer_add(S, T_CELLS, t0);
}

/* Neighbour number of particle i from its kernel sum: N = c_d H^d omega. */
static double neighbour_number(const struct particles *P, size_t i)
{
    return kernel_support_volume_factor() * pow(P->H[i], DIM) * P->wsum[i];
}

/* One density pass: kernel sums of every local particle. */
static void density_pass(struct sim *S)
{
    struct particles *P = &S->P;
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        double W0, dW0;
        kernel_eval(0.0, 1.0 / P->H[i], &W0, &dW0);
        P->wsum[i] = W0; /* self contribution */
        P->dwsum_dH[i] = kernel_dW_dH(0.0, 1.0 / P->H[i]);
        hydro_init_density(P, &S->rp, i);
    }
    neighbour_loop(S, LOOP_DENSITY);
}

/* Newton step on H_i towards DesNumNgb neighbours; returns 1 once converged. */
static int update_smoothing_length(struct sim *S, size_t i)
{
    struct particles *P = &S->P;
    const double target = S->rp.DesNumNgb, N = neighbour_number(P, i);
    if (fabs(N - target) < H_ITER_TOL * target) return 1;
    const double H = P->H[i];
    const double dN = kernel_support_volume_factor() * pow(H, DIM) * (DIM * P->wsum[i] / H + P->dwsum_dH[i]);
    double Hnew = dN > 0.0 ? H - (N - target) / dN : H * pow(target / N, 1.0 / DIM);
    /* keep each step modest: Newton overshoots where the kernel sum is lumpy */
    Hnew = fmin(fmax(Hnew, 0.7 * H), 1.3 * H);
    P->H[i] = Hnew;
    return 0;
}

/* Density loop; with DesNumNgb > 0 it iterates the smoothing lengths first. */
static void density(struct sim *S)
{
    struct particles *P = &S->P;
    double t0 = MPI_Wtime();
    density_pass(S);
    if (S->rp.DesNumNgb > 0.0) {
        for (int it = 0;; it++) {
            long long open = 0, open_all;
            for (size_t i = 0; i < P->n_local; i++) open += !update_smoothing_length(S, i);
            MPI_Allreduce(&open, &open_all, 1, MPI_LONG_LONG, MPI_SUM, S->comm);
            if (open_all == 0) break;
            if (it == H_ITER_MAX) {
                if (S->rank == 0)
                    fprintf(stderr, "warning: step %ld: %lld smoothing lengths not converged after %d passes\n",
                            S->step, open_all, H_ITER_MAX);
                break;
            }
            const double hmax = global_max_H(S);
            if (hmax > S->width) { /* supports outgrew the ghost layer: lay it out again */
                timer_add(S, T_DENSITY, t0);
                S->width = GHOST_MARGIN_ADAPTIVE * hmax;
                prepare_neighbours(S);
                t0 = MPI_Wtime();
            } else {
                double tg = MPI_Wtime();
                domain_refresh_ghosts(&S->D, P); /* ghosts need their new H for the pair test */
                timer_add(S, T_GHOSTS, tg);
            }
            density_pass(S);
        }
    }
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) hydro_end_density(P, &S->rp, i);
    timer_add(S, T_DENSITY, t0);
}

/* Gradient loop (MFM gradients, colour gradients), when the build has one. */
static void gradients(struct sim *S)
{
    if (!HAS_GRADIENT_LOOP) return;
    struct particles *P = &S->P;
    const double t0 = MPI_Wtime();
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        hydro_init_gradient(P, &S->rp, i);
        surften_init_gradient(P, &S->rp, &S->st, i);
    }
    neighbour_loop(S, LOOP_GRADIENT);
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        hydro_end_gradient(P, &S->rp, i);
        surften_end_gradient(P, &S->rp, &S->st, i);
    }
    timer_add(S, T_GRADIENT, t0);
    const double tg = MPI_Wtime();
    domain_refresh_ghosts(&S->D, P);
    timer_add(S, T_GHOSTS, tg);
}

/* The wall particles' pressure, density and no-slip velocity from the fluid (src/walls.h),
 * between the density loop and the loops that read them. */
static void wall_state(struct sim *S)
{
#ifdef BOX_BND_PARTICLES
    struct particles *P = &S->P;
    const double t0 = MPI_Wtime();
    walls_init_extrapolation(&S->walls, P, S->grav.g);
    neighbour_loop(S, LOOP_WALL);
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) walls_end_extrapolation(&S->walls, P, &S->rp, i);
    timer_add(S, T_DENSITY, t0);
    const double tg = MPI_Wtime();
    domain_refresh_ghosts(&S->D, P);
    timer_add(S, T_GHOSTS, tg);
#else
    (void)S;
#endif
}

/* Force loop: accelerations of every local particle. */
static void forces(struct sim *S)
{
    struct particles *P = &S->P;
    const double t0 = MPI_Wtime();
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        hydro_init_force(P, &S->rp, i);
        surften_init_force(P, &S->rp, &S->st, i);
    }
    neighbour_loop(S, LOOP_FORCE);
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        hydro_end_force(P, &S->rp, i);
        if (walls_is_wall(P, i)) continue; /* a wall's acceleration is the fluid's reaction alone */
        surften_end_force(P, &S->rp, &S->st, i);
        gravity_add(P, &S->grav, i);
    }
    timer_add(S, T_FORCE, t0);
}

/* The quantities a step computes, in the order it computes them. */
static const char *const STEP_QUANTITY[] = {"position", "smoothing length", "density", "pressure", "acceleration",
                                             "velocity"};
enum { N_STEP_QUANTITY = sizeof STEP_QUANTITY / sizeof STEP_QUANTITY[0] };

/* Index into STEP_QUANTITY of particle i's first non-finite quantity, or N_STEP_QUANTITY. */
static int nonfinite_quantity(const struct particles *P, size_t i)
{
    for (int k = 0; k < 3; k++)
        if (!isfinite(P->pos[i][k])) return 0;
    if (!isfinite(P->H[i])) return 1;
    if (!isfinite(P->rho[i]) || !(P->rho[i] > 0.0)) return 2;
    if (!isfinite(P->pressure[i])) return 3;
    for (int k = 0; k < 3; k++)
        if (!isfinite(P->acc[i][k])) return 4;
    for (int k = 0; k < 3; k++)
        if (!isfinite(P->vel[i][k])) return 5;
    return N_STEP_QUANTITY;
}

/* Stop the run cleanly: report on the first rank that saw the problem, write a
 * diagnostic snapshot under its own name (earlier snapshots stay as they are). */
static int fail_run(struct sim *S, int mine, const char *msg)
{
    char buf[ERRLEN];
    snprintf(buf, sizeof buf, "%s", mine ? msg : "");
    mpi_agree_on_error(S->comm, mine, buf, sizeof buf);
    if (S->rank == 0) fprintf(stderr, "error: %s\n", buf);
    if (S->dry_run) return 3; /* a dry run writes nothing, not even the failed state */
    char path[PARAM_STRLEN + 64], err[ERRLEN];
    snprintf(path, sizeof path, "%s/snapshot_failed_step%ld.hdf5", S->rp.OutputDir, S->step);
    if (io_write_snapshot(path, S->comm, &S->P, S->t, S->rp.BoxSize, &S->units, err, sizeof err) == 0) {
        if (S->rank == 0) fprintf(stderr, "the state at failure is in %s\n", path);
    } else if (S->rank == 0) {
        fprintf(stderr, "error: %s\n", err);
    }
    return 3;
}

/* Any non-finite value among the particles stops the run, naming step, particle and
 * quantity. The particle named is one whose failure comes earliest in the step's chain
 * (an infinite pressure, not the NaN accelerations it gives its neighbours), on any rank. */
static int check_finite(struct sim *S)
{
    const struct particles *P = &S->P;
    int first = N_STEP_QUANTITY;
    size_t i = 0;
    for (size_t j = 0; j < P->n_local && first > 0; j++) {
        const int q = nonfinite_quantity(P, j);
        if (q < first) first = q, i = j;
    }
    int global_first;
    MPI_Allreduce(&first, &global_first, 1, MPI_INT, MPI_MIN, S->comm);
    if (global_first == N_STEP_QUANTITY) return 0;
    const int mine = first == global_first;
    char msg[ERRLEN] = "";
    if (mine) {
        /* a summary of the neighbours, by brute force: this is the failure path */
        int nngb = 0, nother = 0;
        double rmin = INFINITY;
        for (size_t j = 0; j < P->n_local + P->n_ghost; j++) {
            if (j == i) continue;
            double r2 = 0.0;
            for (int k = 0; k < 3; k++) r2 += (P->pos[i][k] - P->pos[j][k]) * (P->pos[i][k] - P->pos[j][k]);
            if (r2 < P->H[i] * P->H[i]) {
                nngb++;
                nother += P->phase[j] != P->phase[i];
                rmin = fmin(rmin, sqrt(r2));
            }
        }
        snprintf(msg, sizeof msg,
                 "step %ld, t = %.9g: particle ID %llu has a non-finite %s (x = %g %g %g, v = %g %g %g, a = %g %g %g, "
                 "rho = %g, p = %g, H = %g, phase %d; %d neighbours, %d of another phase, nearest at %g)",
                 S->step, S->t, (unsigned long long)P->id[i], STEP_QUANTITY[first], P->pos[i][0], P->pos[i][1],
                 P->pos[i][2], P->vel[i][0], P->vel[i][1], P->vel[i][2], P->acc[i][0], P->acc[i][1], P->acc[i][2],
                 P->rho[i], P->pressure[i], P->H[i], P->phase[i], nngb, nother, rmin);
    }
    return fail_run(S, mine, msg);
}

/* Density, gradients and forces at the current positions; 0 or the exit status of a failure. */
static int compute_forces(struct sim *S)
{
    prepare_neighbours(S);
    density(S);
    double tg = MPI_Wtime();
    domain_refresh_ghosts(&S->D, &S->P);
    timer_add(S, T_GHOSTS, tg);
    wall_state(S);
    gradients(S);
    forces(S);
    S->ghost_sum += (double)S->P.n_ghost;
    S->nforce++;
    return check_finite(S);
}

/* Global time step: the smallest limit of all particles. */
static double global_timestep(struct sim *S)
{
    const double t0 = MPI_Wtime();
    double dt = S->rp.MaxSizeTimestep, dtg;
#ifdef OPENMP
#pragma omp parallel for reduction(min : dt)
#endif
    for (size_t i = 0; i < S->P.n_local; i++) {
        if (walls_is_wall(&S->P, i)) continue; /* walls move as prescribed */
        dt = fmin(dt, timestep_particle(&S->P, &S->rp, i));
        dt = fmin(dt, surften_timestep(&S->P, &S->rp, &S->st, i));
    }
    MPI_Allreduce(&dt, &dtg, 1, MPI_DOUBLE, MPI_MIN, S->comm);
    timer_add(S, T_TIMESTEP, t0);
    return dtg;
}

/* Half kick v += a dt/2 of the local particles. */
static void kick(struct particles *P, double half_dt)
{
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++)
        if (!walls_is_wall(P, i)) /* walls keep their prescribed velocity */
            for (int k = 0; k < DIM; k++) P->vel[i][k] += P->acc[i][k] * half_dt;
}

/* Drift x += v dt (v: the method's drift velocity), and predict the velocity at the end of
 * the step for the forces. */
static void drift(struct particles *P, double dt)
{
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++)
        for (int k = 0; k < DIM; k++) {
            P->pos[i][k] += hydro_drift_velocity(P, i, k, dt) * dt;
            P->vel_pred[i][k] = P->vel[i][k] + 0.5 * dt * P->acc[i][k];
        }
}

/* Global sums for conservation.txt: of the fluid, and the force on the walls. */
static void conserved_sums(const struct sim *S, struct conserved *c)
{
    double loc[9] = {0}, glob[9];
#ifdef BOX_BND_PARTICLES
    walls_force_local(&S->P, loc + 6);
#endif
    for (size_t i = 0; i < S->P.n_local; i++) {
        if (walls_is_wall(&S->P, i)) continue;
        const double m = S->P.mass[i], *v = S->P.vel[i];
        const double u2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        loc[0] += m;
        loc[1] += m * v[0];
        loc[2] += m * v[1];
        loc[3] += m * v[2];
        loc[4] += 0.5 * m * u2;
        loc[5] += m * sqrt(u2);
    }
    MPI_Allreduce(loc, glob, 9, MPI_DOUBLE, MPI_SUM, S->comm);
    c->mass = glob[0];
    c->mom[0] = glob[1];
    c->mom[1] = glob[2];
    c->mom[2] = glob[3];
    c->ekin = glob[4];
    c->sum_m_abs_u = glob[5];
    for (int k = 0; k < 3; k++) c->wall_force[k] = glob[6 + k];
}

/* ------------------------------------------------------------- set-up */

/* Parse the parameter file (rank 0 reads, all parse the same text). */
static int read_parameters(struct sim *S, const char *paramfile, char *err)
{
    struct param_def defs[64];
    int n = runparams_defs(&S->rp, defs);
    n += surften_param_defs(&S->st, defs + n);
    n += gravity_param_defs(&S->grav, defs + n);
    int nforeign;
    const struct param_foreign *foreign = runparams_foreign(&nforeign);
    char *text = NULL;
    long len = 0;
    if (S->rank == 0) {
        text = params_read_file(paramfile, err, ERRLEN);
        len = text ? (long)strlen(text) : -1;
    }
    MPI_Bcast(&len, 1, MPI_LONG, 0, S->comm);
    if (len < 0) {
        MPI_Bcast(err, ERRLEN, MPI_CHAR, 0, S->comm);
        return -1;
    }
    if (S->rank != 0) text = malloc((size_t)len + 1);
    MPI_Bcast(text, (int)len + 1, MPI_CHAR, 0, S->comm);
    int status = params_parse(text, paramfile, defs, n, foreign, nforeign, err, ERRLEN);
    free(text);
    if (status == 0) status = runparams_finish(&S->rp, paramfile, err, ERRLEN);
    if (status == 0) status = surften_finish(&S->st, &S->rp, paramfile, err, ERRLEN);
    if (status == 0) status = gravity_finish(&S->grav, paramfile, err, ERRLEN);
    if (status == 0) restart_identity_params(&S->ident, defs, n, &S->rp);
    if (status == 0 && S->rank == 0) {
        printf("mfmsph %s: %s, %dD, kernel %d, %d rank(s)\ncompiled with Config.sh flags:\n", MFMSPH_VERSION,
               HYDRO_NAME, DIM, KERNEL_FUNCTION, S->nranks);
        for (const char *s = MFMSPH_CONFIG_LINES; *s;) {
            const char *e = strchr(s, '\n');
            printf("  %.*s\n", (int)(e - s), s);
            s = e + 1;
        }
        printf("parameters in force (%s):\n", paramfile);
        params_print(stdout, defs, n);
        fflush(stdout);
    }
    return status;
}

/* mkdir -p for the output folder. */
static int make_dir(const char *path)
{
    char tmp[PARAM_STRLEN];
    snprintf(tmp, sizeof tmp, "%s", path);
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            mkdir(tmp, 0755);
            *p = '/';
        }
    if (mkdir(tmp, 0755) != 0 && errno != EEXIST) return -1;
    return 0;
}

static int write_snapshot(struct sim *S, int num)
{
    const double t0 = MPI_Wtime();
    char path[PARAM_STRLEN + 32], err[ERRLEN];
    snprintf(path, sizeof path, "%s/snapshot_%03d.hdf5", S->rp.OutputDir, num);
    const int e = io_write_snapshot(path, S->comm, &S->P, S->t, S->rp.BoxSize, &S->units, err, sizeof err);
    if (e && S->rank == 0) fprintf(stderr, "error: %s\n", err);
    timer_add(S, T_IO, t0);
    return e;
}

/* CPU seconds and peak memory of all ranks. */
static void resource_totals(const struct sim *S, double *cpu, double *rss)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double loc[2] = {ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec +
                         1e-6 * ru.ru_stime.tv_usec,
                     1024.0 * (double)ru.ru_maxrss};
    double glob[2];
    MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_SUM, S->comm);
    *cpu = glob[0];
    *rss = glob[1];
}

/* Lexicographic order of positions, for the duplicate check. */
static const double (*sort_pos)[3];
static int cmp_pos(const void *a, const void *b)
{
    const double *x = sort_pos[*(const size_t *)a], *y = sort_pos[*(const size_t *)b];
    for (int k = 0; k < 3; k++)
        if (x[k] != y[k]) return x[k] < y[k] ? -1 : 1;
    return 0;
}

/* IC checks that need all particles: no two at one position (after migration equal
 * positions share a rank), and a 3D build is not handed a flat 2D IC. */
static int check_ic_geometry(struct sim *S)
{
    const struct particles *P = &S->P;
    char msg[ERRLEN] = "";
    int bad = 0;
    size_t *order = malloc((P->n_local + 1) * sizeof *order);
    for (size_t i = 0; i < P->n_local; i++) order[i] = i;
    sort_pos = P->pos;
    qsort(order, P->n_local, sizeof *order, cmp_pos);
    for (size_t k = 1; k < P->n_local && !bad; k++)
        if (cmp_pos(&order[k - 1], &order[k]) == 0) {
            const size_t a = order[k - 1], b = order[k];
            snprintf(msg, sizeof msg, "IC file '%s': dataset PartType0/Coordinates: particles ID %llu and ID %llu "
                     "share the position (%g, %g, %g)", S->rp.InitCondFile, (unsigned long long)P->id[a],
                     (unsigned long long)P->id[b], P->pos[a][0], P->pos[a][1], P->pos[a][2]);
            bad = 1;
        }
    free(order);
    if (mpi_agree_on_error(S->comm, bad, msg, sizeof msg)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", msg);
        return 1;
    }
    if (DIM == 3 && S->ntot > 1) {
        double zmin = INFINITY, zmax = -INFINITY, g[2];
        for (size_t i = 0; i < P->n_local; i++) {
            zmin = fmin(zmin, P->pos[i][2]);
            zmax = fmax(zmax, P->pos[i][2]);
        }
        const double loc[2] = {zmin, -zmax};
        MPI_Allreduce(loc, g, 2, MPI_DOUBLE, MPI_MIN, S->comm);
        if (g[0] == -g[1]) {
            if (S->rank == 0)
                fprintf(stderr, "error: IC file '%s': all particles have z = %g in PartType0/Coordinates: a 2D IC "
                        "in a 3D build; build with BOX_SPATIAL_DIMENSION=2\n", S->rp.InitCondFile, g[0]);
            return 1;
        }
    }
    return 0;
}

/* Set-up of a resumed run: the state from the restart files instead of the IC. */
static int resume_setup(struct sim *S, int periodic)
{
    char err[ERRLEN];
    domain_init(&S->D, S->comm, periodic, S->rp.BoxSize, &S->P);
    struct restart_state rs;
    if (restart_read(S->rp.OutputDir, S->comm, &S->ident, &S->rp, &rs, &S->D, &S->P, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    S->step = rs.step;
    S->t = rs.t;
    S->next_out = rs.next_out;
    S->snap = rs.snap;
    S->width = rs.width;
    long long n = (long long)S->P.n_local;
    MPI_Allreduce(&n, &S->ntot, 1, MPI_LONG_LONG, MPI_SUM, S->comm);
    S->ident.ntot = S->ntot;
    if (log_open(&S->L, S->rp.OutputDir, S->rank, S->step)) {
        fprintf(stderr, "error: cannot reopen the logs in OutputDir '%s'\n", S->rp.OutputDir);
        return 1;
    }
    S->L.cpu_before = rs.cpu_seconds;
    S->L.wall_before = rs.wall_seconds;
    S->L.step_start = rs.step;
    S->L.t_start = rs.t;
    memcpy(S->L.t_total, rs.phase_seconds, sizeof S->L.t_total);
    S->last_restart = MPI_Wtime();
    if (S->rank == 0)
        printf("resumed %lld particles at step %ld, t = %.9g, from %s/restartfiles\n", S->ntot, S->step, S->t,
               S->rp.OutputDir);
    return 0;
}

static int setup(struct sim *S, const char *paramfile)
{
    char err[ERRLEN] = "";
    if (read_parameters(S, paramfile, err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    int ok = S->rank == 0 && !S->dry_run ? make_dir(S->rp.OutputDir) == 0 : 1;
    MPI_Bcast(&ok, 1, MPI_INT, 0, S->comm);
    if (!ok) {
        if (S->rank == 0) fprintf(stderr, "error: cannot create OutputDir '%s': %s\n", S->rp.OutputDir, strerror(errno));
        return 1;
    }
    if (!S->dry_run && outdir_open(S->rp.OutputDir, S->comm, S->resumed, &S->ident.run_id, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    S->locked = !S->dry_run;
    particles_init(&S->P, sizeof(struct hydro_part), SURFTEN_PART_SIZE);
#ifdef BOX_PERIODIC
    const int periodic = 1;
#else
    const int periodic = 0;
#endif
    io_read_units(S->rp.InitCondFile, S->comm, &S->units); /* a resumed run states them too */
    if (S->rank == 0) printf("units (from the IC header): %s\n", S->units.system);
    if (S->resumed) return resume_setup(S, periodic);
    const struct ic_spec spec = {S->rp.nphases, S->rp.DesNumNgb == 0.0, periodic, S->rp.BoxSize};
    double ic_time;
    if (io_read_ic(S->rp.InitCondFile, S->comm, &spec, &S->P, &ic_time, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    if (S->rp.DesNumNgb > 0.0) { /* an IC without smoothing lengths starts from the lattice guess */
        for (size_t i = 0; i < S->P.n_local; i++)
            if (!(S->P.H[i] > 0.0)) {
                const double dx = pow(S->P.mass[i] / S->rp.eos[S->P.phase[i]].rho0, 1.0 / DIM);
                S->P.H[i] = pow(S->rp.DesNumNgb / kernel_support_volume_factor(), 1.0 / DIM) * dx;
            }
    }
    long long n = (long long)S->P.n_local;
    MPI_Allreduce(&n, &S->ntot, 1, MPI_LONG_LONG, MPI_SUM, S->comm);
    domain_init(&S->D, S->comm, periodic, S->rp.BoxSize, &S->P);
    domain_wrap(&S->D, &S->P);
    domain_decompose(&S->D, &S->P);
    domain_migrate(&S->D, &S->P);
    if (check_ic_geometry(S)) return 1;
    S->ident.ntot = S->ntot;
    if (S->dry_run) { /* nothing is written: no OutputDir, lock or logs */
        S->t = S->rp.TimeBegin;
        const double hmax = global_max_H(S);
        S->width = S->rp.DesNumNgb > 0.0 ? GHOST_MARGIN_ADAPTIVE * hmax : hmax * (1.0 + 1e-9);
        return 0;
    }
    if (outdir_start_fresh(S->rp.OutputDir, S->comm, S->set_aside, S->ident.run_id, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    if (log_open(&S->L, S->rp.OutputDir, S->rank, -1)) {
        fprintf(stderr, "error: cannot write the logs in OutputDir '%s'\n", S->rp.OutputDir);
        return 1;
    }
    S->t = S->rp.TimeBegin;
    S->L.t_start = S->t;
    S->step = 0;
    S->last_restart = MPI_Wtime();
    const double hmax = global_max_H(S);
    S->width = S->rp.DesNumNgb > 0.0 ? GHOST_MARGIN_ADAPTIVE * hmax : hmax * (1.0 + 1e-9);
    if (S->rank == 0)
        printf("read %lld particles from %s (IC time %g); run from t = %g to %g\n", S->ntot, S->rp.InitCondFile,
               ic_time, S->rp.TimeBegin, S->rp.TimeMax);
    return 0;
}

/* ------------------------------------------------------------- the run */

/* The state a restart carries (collective: it sums the ranks' CPU seconds). */
static void restart_state_of(const struct sim *S, struct restart_state *rs)
{
    double cpu, rss;
    resource_totals(S, &cpu, &rss);
    *rs = (struct restart_state){S->step, S->t, S->next_out, S->snap, S->width, S->L.cpu_before + cpu,
                                 S->L.wall_before + MPI_Wtime() - S->L.wall_start, {0}};
    memcpy(rs->phase_seconds, S->L.t_total, sizeof rs->phase_seconds);
}

static int write_restart(struct sim *S)
{
    const double t0 = MPI_Wtime();
    struct restart_state rs;
    char err[ERRLEN];
    restart_state_of(S, &rs);
    const int e = restart_write(S->rp.OutputDir, S->comm, &S->ident, &rs, &S->D, &S->P, err, sizeof err);
    if (e && S->rank == 0) fprintf(stderr, "error: %s\n", err);
    S->last_restart = MPI_Wtime();
    timer_add(S, T_IO, t0);
    return e;
}

/* What the end of a step asks for, agreed by all ranks: bit 1 write a restart, bit 2 stop. */
static int step_end_requests(struct sim *S, double step_wall)
{
    int req = 0;
    const double now = MPI_Wtime();
    if (S->rp.CpuTimeBetRestartFile > 0.0 && now - S->last_restart >= S->rp.CpuTimeBetRestartFile) req |= 1;
    /* stop while two more steps would still fit in the limit */
    if (S->rp.TimeLimitCPU > 0.0 && now - S->L.wall_start + 2.0 * step_wall >= S->rp.TimeLimitCPU) req |= 3;
    if (stop_signal) req |= 3;
    int all;
    MPI_Allreduce(&req, &all, 1, MPI_INT, MPI_BOR, S->comm);
    return all;
}

/* Advance one step of size dt; 0 or the exit status of a failure. */
static int step(struct sim *S, double dt, double t_stop)
{
    double t0 = MPI_Wtime();
    kick(&S->P, 0.5 * dt);
    drift(&S->P, dt);
    timer_add(S, T_INTEGRATE, t0);
    S->t = (dt == t_stop - S->t) ? t_stop : S->t + dt;
    S->step++;
    t0 = MPI_Wtime();
    domain_wrap(&S->D, &S->P);
    if (domain_imbalance(&S->D, &S->P) > REBALANCE_THRESHOLD) domain_decompose(&S->D, &S->P);
    domain_migrate(&S->D, &S->P);
    timer_add(S, T_DOMAIN, t0);
    const int status = compute_forces(S);
    if (status) return status;
    t0 = MPI_Wtime();
    kick(&S->P, 0.5 * dt);
    timer_add(S, T_INTEGRATE, t0);
    return 0;
}

/* Returns 0 (done), 1 (bad input or I/O), 3 (the run failed), or 0 after a stop
 * requested by a signal or the time limit, with a restart written. */
static int run(struct sim *S, int *interrupted)
{
    struct conserved c;
    const double t_end = S->rp.TimeMax, eps = S->rp.timeline.eps;
    int status;
    *interrupted = 0;
    if (!S->resumed) {
        if ((status = compute_forces(S))) return status;
        conserved_sums(S, &c);
        log_step(&S->L, 0, S->t, 0.0, &c);
        if (write_snapshot(S, S->snap++)) return 1;
    }
    S->next_out = timeline_snapshot_time(&S->rp.timeline, S->snap);
    double dt = 0.0;
    while (S->t < t_end - eps) {
        const double wall0 = MPI_Wtime();
        const double dt_phys = global_timestep(S);
        const double t_stop = fmin(S->next_out, t_end);
        dt = fmin(dt_phys, t_stop - S->t);
        char msg[ERRLEN]; /* a step that cannot advance the run stops it, whatever MinSizeTimestep is */
        if (timeline_check_step(&S->rp.timeline, S->step, S->t, dt_phys, dt, S->rp.MinSizeTimestep, msg, sizeof msg))
            return fail_run(S, S->rank == 0, msg);
        if ((status = step(S, dt, t_stop))) return status;
        conserved_sums(S, &c);
        /* a snapshot at every output time TimeBegin + k TimeBetSnapshot, and one at TimeMax */
        if (S->t >= S->next_out - eps || S->t >= t_end - eps) {
            if (write_snapshot(S, S->snap++)) return 1;
            S->next_out = timeline_snapshot_time(&S->rp.timeline, S->snap);
        }
        log_step(&S->L, S->step, S->t, dt, &c);
        log_progress(&S->L, S->step, S->t, dt, S->rp.TimeBegin, t_end, 0);
        const int req = S->t < t_end - eps ? step_end_requests(S, MPI_Wtime() - wall0) : 0;
        if (req & 1 && write_restart(S)) return 1;
        if (req & 2) {
            *interrupted = 1;
            if (S->rank == 0)
                printf("stopped at step %ld, t = %.9g (%s); resume with: mfmsph PARAMS 1\n", S->step, S->t,
                       stop_signal ? "signal" : "TimeLimitCPU");
            return 0;
        }
    }
    log_progress(&S->L, S->step, S->t, dt, S->rp.TimeBegin, t_end, 1);
    return 0;
}

/* --dry-run: one force computation on the IC, then print as JSON on stdout the first step's dt
 * and the limit that sets it, neighbour-count statistics, the memory in use, and the cost to
 * TimeMax estimated from the timed force computation (steps x its wall time x ranks). */
static int dry_run(struct sim *S)
{
    const double w0 = MPI_Wtime();
    const int status = compute_forces(S);
    double wall = MPI_Wtime() - w0, wall_max;
    MPI_Allreduce(&wall, &wall_max, 1, MPI_DOUBLE, MPI_MAX, S->comm);
    if (status) return status;
    /* per limit: the smallest over all particles; neighbour number: min, sum, max */
    double loc[TIMESTEP_NLIMITS + 1], glob[TIMESTEP_NLIMITS + 1];
    for (int k = 0; k <= TIMESTEP_NLIMITS; k++) loc[k] = INFINITY;
    double nmin = INFINITY, nmax = 0.0, nsum = 0.0;
    for (size_t i = 0; i < S->P.n_local; i++) {
        if (walls_is_wall(&S->P, i)) continue;
        double lim[TIMESTEP_NLIMITS];
        timestep_limits(&S->P, &S->rp, i, lim);
        for (int k = 0; k < TIMESTEP_NLIMITS; k++) loc[k] = fmin(loc[k], lim[k]);
        loc[TIMESTEP_NLIMITS] = fmin(loc[TIMESTEP_NLIMITS], surften_timestep(&S->P, &S->rp, &S->st, i));
        const double N = neighbour_number(&S->P, i);
        nmin = fmin(nmin, N);
        nmax = fmax(nmax, N);
        nsum += N;
    }
    MPI_Allreduce(loc, glob, TIMESTEP_NLIMITS + 1, MPI_DOUBLE, MPI_MIN, S->comm);
    double nst[2] = {nmin, -nmax}, nst_g[2], nsum_g;
    MPI_Allreduce(nst, nst_g, 2, MPI_DOUBLE, MPI_MIN, S->comm);
    MPI_Allreduce(&nsum, &nsum_g, 1, MPI_DOUBLE, MPI_SUM, S->comm);
    double cpu, rss;
    resource_totals(S, &cpu, &rss);
    if (S->rank != 0) return 0;
    static const char *const names[] = {"acoustic", "viscous", "acceleration", "capillary"};
    double dt = S->rp.MaxSizeTimestep;
    const char *limit = "MaxSizeTimestep";
    for (int k = 0; k <= TIMESTEP_NLIMITS; k++)
        if (glob[k] < dt) {
            dt = glob[k];
            limit = names[k];
        }
    const double span = S->rp.TimeMax - S->rp.TimeBegin, steps = ceil(span / dt);
    printf("{\n  \"dry_run\": true,\n  \"particles\": %lld,\n  \"ranks\": %d,\n  \"dt\": %.17g,\n"
           "  \"dt_limit\": \"%s\",\n  \"dt_limits\": {", S->ntot, S->nranks, dt, limit);
    for (int k = 0; k <= TIMESTEP_NLIMITS; k++)
        printf("%s\"%s\": %s%.17g%s", k ? ", " : "", names[k], isfinite(glob[k]) ? "" : "\"", glob[k],
               isfinite(glob[k]) ? "" : "\"");
    printf("},\n  \"neighbours\": {\"min\": %.4g, \"mean\": %.4g, \"max\": %.4g},\n", nst_g[0],
           nsum_g / (double)S->ntot, -nst_g[1]);
    printf("  \"memory_bytes\": %.6g,\n  \"memory_bytes_per_particle\": %.4g,\n", rss, rss / (double)S->ntot);
    printf("  \"steps_estimate\": %.6g,\n  \"particle_updates_estimate\": %.6g,\n", steps, steps * (double)S->ntot);
    printf("  \"force_computation_wall_seconds\": %.6g,\n  \"cpu_seconds_estimate\": %.6g,\n", wall_max,
           steps * wall_max * S->nranks);
    printf("  \"wall_seconds_estimate\": %.6g\n}\n", steps * wall_max);
    return 0;
}

/* Free the simulation's particles, cells, domain and buffers, and the simulation itself. */
static void sim_free(struct sim *S)
{
    domain_free(&S->D);
    cells_free(&S->G);
    particles_free(&S->P);
#ifdef BOX_BND_PARTICLES
    walls_free(&S->walls);
#endif
    free(S->H_inv);
    free(S);
}

int driver_run(const char *paramfile, int flags, MPI_Comm comm)
{
    struct sim *S = calloc(1, sizeof *S);
    S->comm = comm;
    MPI_Comm_rank(comm, &S->rank);
    MPI_Comm_size(comm, &S->nranks);
    S->resumed = (flags & DRIVER_RESUME) != 0;
    S->set_aside = (flags & DRIVER_SET_ASIDE) != 0;
    S->dry_run = (flags & DRIVER_DRY_RUN) != 0;
    int json_fd = -1; /* a dry run's stdout is its JSON alone: the start-up text goes to stderr */
    if (S->dry_run) {
        fflush(stdout);
        json_fd = dup(STDOUT_FILENO);
        dup2(STDERR_FILENO, STDOUT_FILENO);
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
    signal(SIGXFSZ, SIG_IGN); /* a file-size limit is a failed write (reported), not a kill */
    int status = setup(S, paramfile);
    if (json_fd >= 0) { /* the start-up text is done: stdout is the JSON's again */
        fflush(stdout);
        dup2(json_fd, STDOUT_FILENO);
        close(json_fd);
    }
    if (status) {
        if (S->locked) outdir_close(S->rp.OutputDir, S->comm);
        free(S);
        return status;
    }
    if (S->dry_run) {
        status = dry_run(S);
        sim_free(S);
        return status;
    }
    int interrupted = 0;
    status = run(S, &interrupted);
    if (status == 0 && interrupted && write_restart(S)) status = 1;
    double cpu, rss, cnt[3] = {S->ghost_sum, S->D.messages_sent, S->D.bytes_sent}, cnt_all[3];
    resource_totals(S, &cpu, &rss);
    MPI_Allreduce(cnt, cnt_all, 3, MPI_DOUBLE, MPI_SUM, S->comm);
    const double per = S->nforce > 0 ? 1.0 / (double)S->nforce : 0.0;
    S->L.ghosts_per_step = cnt_all[0] * per;
    S->L.messages_per_step = cnt_all[1] * per;
    S->L.bytes_per_step = cnt_all[2] * per;
    S->L.record_bytes = S->P.record_size;
    const char *word = status ? "failed (see the run's stderr)" : interrupted ? "interrupted (restart written)" : "ok";
    log_summary(&S->L, S->rp.OutputDir, word, S->step, S->ntot, S->nranks, S->ntot * (long long)S->step, cpu, rss);
    log_close(&S->L);
    outdir_close(S->rp.OutputDir, S->comm);
    if (S->rank == 0 && status == 0 && !interrupted) {
        const double whole = S->L.cpu_before + cpu; /* over the resumed parts too */
        printf("done: %ld steps, %lld particle updates, %.2f CPU s, %.3g updates per CPU second\n", S->step,
               S->ntot * (long long)S->step, whole, whole > 0 ? S->ntot * (double)S->step / whole : 0.0);
    }
    sim_free(S);
    int broken = io_library_broken(), any_broken = 0;
    MPI_Allreduce(&broken, &any_broken, 1, MPI_INT, MPI_MAX, comm);
    if (any_broken) MPI_Abort(comm, status ? status : 1); /* MPI_Finalize would crash in HDF5 (io.h) */
    return status;
}
