/* The simulation driver; see driver.h. The run loop around the step: snapshots, restart
 * files, stop requests (signals, TimeLimitCPU), failures, the dry run and the run summary.
 * Its parts: src/setup.c (parameters, IC, resume), src/smoothing.c (the smoothing-length
 * iteration), src/forces.c (the neighbour loops and the per-pair work), src/step.c (the
 * step), and src/modules.c (the module table whose hooks they call). */
#include "driver.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/resource.h>

#include "common.h"
#include "outdir.h"
#include "params.h"
#include "sim.h"
#include "timestep.h"
#include "walls.h"

/* Set by SIGTERM and SIGINT: the run writes a restart and stops after this step. */
static volatile sig_atomic_t stop_signal = 0;

static void on_stop_signal(int sig) { stop_signal = sig; }

int sim_fail_run(struct sim *S, int mine, struct run_failure *F)
{
    int first, me = mine ? S->rank : S->nranks;
    MPI_Allreduce(&me, &first, 1, MPI_INT, MPI_MIN, S->comm);
    if (first == S->nranks) first = 0; /* a caller's error: no rank saw it, report rank 0's */
    MPI_Bcast(F, (int)sizeof *F, MPI_BYTE, first, S->comm);
    F->step = S->step;
    F->time = S->t;
    S->failure = *F;
    if (S->rank == 0) fprintf(stderr, "error: %s\n", F->message);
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

/* Record a failure of `kind` without a particle (an I/O error, a stop) for run_summary.json;
 * message is what was printed. The first failure recorded is kept, except that an error
 * replaces a stop (a stop whose restart cannot be written is an error). */
static void record_failure(struct sim *S, enum failure_kind kind, const char *message)
{
    if (S->failure.kind != FAILURE_NONE && !(S->failure.kind == FAILURE_STOPPED && kind == FAILURE_ERROR)) return;
    S->failure = (struct run_failure){.kind = kind, .step = S->step, .time = S->t};
    snprintf(S->failure.message, sizeof S->failure.message, "%s", message);
}

static int write_snapshot(struct sim *S, int num)
{
    const double t0 = MPI_Wtime();
    char path[PARAM_STRLEN + 32], err[ERRLEN];
    snprintf(path, sizeof path, "%s/snapshot_%03d.hdf5", S->rp.OutputDir, num);
    const int e = io_write_snapshot(path, S->comm, &S->P, S->t, S->rp.BoxSize, &S->units, err, sizeof err);
    if (e && S->rank == 0) fprintf(stderr, "error: %s\n", err);
    if (e) record_failure(S, FAILURE_ERROR, err);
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

/* ------------------------------------------------------------- the run */

/* The state a restart carries (collective: it sums the ranks' CPU seconds). */
static void restart_state_of(const struct sim *S, struct restart_state *rs)
{
    double cpu, rss;
    resource_totals(S, &cpu, &rss);
    *rs = (struct restart_state){S->step, S->t, S->next_out, S->snap, S->width, S->L.cpu_before + cpu,
                                 S->L.wall_before + MPI_Wtime() - S->L.wall_start, {0}, S->updates, 0, 0};
    memcpy(rs->phase_seconds, S->L.t_total, sizeof rs->phase_seconds);
#ifdef INDIVIDUAL_TIMESTEPS
    rs->bins_depth = S->tb_kcap;
#endif
    rs->work_valid = S->work_valid; /* set by density passes with several ranks only (sim_start_work) */
}

static int write_restart(struct sim *S)
{
    const double t0 = MPI_Wtime();
    struct restart_state rs;
    char err[ERRLEN];
    restart_state_of(S, &rs);
    const int e = restart_write(S->rp.OutputDir, S->comm, &S->ident, &rs, &S->D, &S->P, S->work, err, sizeof err);
    if (e && S->rank == 0) fprintf(stderr, "error: %s\n", err);
    if (e) record_failure(S, FAILURE_ERROR, err);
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

/* Returns 0 (done), 1 (bad input or I/O), 3 (the run failed), or 0 after a stop
 * requested by a signal or the time limit, with a restart written. */
static int run(struct sim *S, int *interrupted)
{
    struct conserved c;
    const double t_end = S->rp.TimeMax, eps = S->rp.timeline.eps;
    int status;
    *interrupted = 0;
    if (!S->resumed) {
        if ((status = sim_compute_forces(S))) return status;
        sim_conserved_sums(S, &c);
        log_step(&S->L, 0, S->t, 0.0, &c);
        if (write_snapshot(S, S->snap++)) return 1;
    }
    S->next_out = timeline_snapshot_time(&S->rp.timeline, S->snap);
    double dt = 0.0;
    while (S->t < t_end - eps) {
        const double wall0 = MPI_Wtime();
        const double t_stop = fmin(S->next_out, t_end);
#ifdef INDIVIDUAL_TIMESTEPS
        if ((status = sim_cycle(S, t_stop, &dt))) return status;
#else
        const double dt_phys = sim_global_timestep(S);
        dt = fmin(dt_phys, t_stop - S->t);
        /* a step that cannot advance the run stops it, whatever MinSizeTimestep is */
        struct run_failure F = {.kind = FAILURE_TIMESTEP_FLOOR, .has_value = 1, .value = dt_phys};
        if (timeline_check_step(&S->rp.timeline, S->step, S->t, dt_phys, dt, S->rp.MinSizeTimestep, F.message,
                                sizeof F.message))
            return sim_fail_run(S, S->rank == 0, &F);
        if ((status = sim_step(S, dt, t_stop))) return status;
#endif
        sim_conserved_sums(S, &c);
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
            char stop[256];
            snprintf(stop, sizeof stop, "stopped at step %ld, t = %.9g (%s); resume with: mfmsph PARAMS 1", S->step,
                     S->t, stop_signal ? "signal" : "TimeLimitCPU");
            if (S->rank == 0) printf("%s\n", stop);
            record_failure(S, FAILURE_STOPPED, stop);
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
    const int status = sim_compute_forces(S);
    double wall = MPI_Wtime() - w0, wall_max;
    MPI_Allreduce(&wall, &wall_max, 1, MPI_DOUBLE, MPI_MAX, S->comm);
    if (status) return status;
    /* per limit (the engine's, then each module's): the smallest over all particles;
     * neighbour number: min, sum, max */
    enum { NLIM = TIMESTEP_NLIMITS + MODULE_COUNT };
    const char *names[NLIM] = {"acoustic", "viscous", "acceleration"};
    int nlim = TIMESTEP_NLIMITS, lim_module[NLIM];
    for (int m = 0; m < MODULE_COUNT; m++)
        if (modules[m]->timestep_name) lim_module[nlim] = m, names[nlim++] = modules[m]->timestep_name;
    double loc[NLIM], glob[NLIM];
    for (int k = 0; k < nlim; k++) loc[k] = INFINITY;
    double nmin = INFINITY, nmax = 0.0, nsum[2] = {0.0, 0.0}; /* sum of N, particles counted (walls left out) */
    for (size_t i = 0; i < S->P.n_local; i++) {
        if (walls_is_wall(&S->P, i)) continue; /* walls move as prescribed */
        double lim[TIMESTEP_NLIMITS];
        timestep_limits(&S->P, &S->rp, i, lim);
        for (int k = 0; k < TIMESTEP_NLIMITS; k++) loc[k] = dmin(loc[k], lim[k]);
        for (int k = TIMESTEP_NLIMITS; k < nlim; k++) {
            const struct module *M = modules[lim_module[k]];
            if (M->timestep) loc[k] = dmin(loc[k], M->timestep(&S->P, &S->rp, S->mparams[lim_module[k]], i));
        }
        const double N = sim_neighbour_number(&S->P, i);
        nmin = dmin(nmin, N);
        nmax = dmax(nmax, N);
        nsum[0] += N;
        nsum[1] += 1.0;
    }
    MPI_Allreduce(loc, glob, nlim, MPI_DOUBLE, MPI_MIN, S->comm);
    double nst[2] = {nmin, -nmax}, nst_g[2], nsum_g[2];
    MPI_Allreduce(nst, nst_g, 2, MPI_DOUBLE, MPI_MIN, S->comm);
    MPI_Allreduce(nsum, nsum_g, 2, MPI_DOUBLE, MPI_SUM, S->comm);
    double cpu, rss;
    resource_totals(S, &cpu, &rss);
    if (S->rank != 0) return 0;
    double dt = S->rp.MaxSizeTimestep;
    const char *limit = "MaxSizeTimestep";
    for (int k = 0; k < nlim; k++)
        if (glob[k] < dt) {
            dt = glob[k];
            limit = names[k];
        }
    const double span = S->rp.TimeMax - S->rp.TimeBegin, steps = ceil(span / dt);
    printf("{\n  \"dry_run\": true,\n  \"particles\": %lld,\n  \"ranks\": %d,\n  \"dt\": %.17g,\n"
           "  \"dt_limit\": \"%s\",\n  \"dt_limits\": {", S->ntot, S->nranks, dt, limit);
    for (int k = 0; k < nlim; k++)
        printf("%s\"%s\": %s%.17g%s", k ? ", " : "", names[k], isfinite(glob[k]) ? "" : "\"", glob[k],
               isfinite(glob[k]) ? "" : "\"");
    printf("},\n  \"neighbours\": {\"min\": %.4g, \"mean\": %.4g, \"max\": %.4g},\n", nst_g[0],
           nsum_g[0] / nsum_g[1], -nst_g[1]);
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
    free(S->H_inv);
    free(S->work);
    sim_free_neighbour_scratch(S);
#ifdef INDIVIDUAL_TIMESTEPS
    sim_timebins_free(S);
#endif
    for (int m = 0; m < MODULE_COUNT; m++) {
        if (S->mparams[m] && modules[m]->release) modules[m]->release(S->mparams[m]);
        free(S->mparams[m]);
    }
    free(S);
}

int driver_run(const char *paramfile, int flags, MPI_Comm comm)
{
    struct sim *S = calloc(1, sizeof *S);
    for (int m = 0; m < MODULE_COUNT; m++)
        if (modules[m]->params_size) S->mparams[m] = calloc(1, modules[m]->params_size);
    S->st = S->mparams[MODULE_SURFACE_TENSION];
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
    int status = sim_setup(S, paramfile);
    if (json_fd >= 0) { /* the start-up text is done: stdout is the JSON's again */
        fflush(stdout);
        dup2(json_fd, STDOUT_FILENO);
        close(json_fd);
    }
    if (status) {
        if (S->locked) outdir_close(S->rp.OutputDir, S->comm);
        for (int m = 0; m < MODULE_COUNT; m++) free(S->mparams[m]);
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
    double nwall = 0.0;
    for (size_t i = 0; i < S->P.n_local; i++) nwall += walls_is_wall(&S->P, i);
    double cpu, rss, cnt[4] = {S->ghost_sum, S->D.messages_sent, S->D.bytes_sent, nwall}, cnt_all[4];
    resource_totals(S, &cpu, &rss);
    MPI_Allreduce(cnt, cnt_all, 4, MPI_DOUBLE, MPI_SUM, S->comm);
    const double per = S->nforce > 0 ? 1.0 / (double)S->nforce : 0.0;
    S->L.ghosts_per_step = cnt_all[0] * per;
    S->L.messages_per_step = cnt_all[1] * per;
    S->L.bytes_per_step = cnt_all[2] * per;
    S->L.record_bytes = S->P.record_size;
    S->L.wall_particles = (long long)cnt_all[3];
    S->L.decompositions = S->D.decompositions;
    const char *word = status ? "failed (see the run's stderr)" : interrupted ? "interrupted (restart written)" : "ok";
    if (status && S->failure.kind == FAILURE_NONE) record_failure(S, FAILURE_ERROR, word);
    log_summary(&S->L, S->rp.OutputDir, word, &S->failure, S->step, S->ntot, S->nranks, S->updates, cpu,
                rss);
    log_close(&S->L);
    outdir_close(S->rp.OutputDir, S->comm);
    if (S->rank == 0 && status == 0 && !interrupted) {
        const double whole = S->L.cpu_before + cpu; /* over the resumed parts too */
        const long long updates = S->updates;
        printf("done: %ld steps, %lld particle updates, %.2f CPU s, %.3g updates per CPU second\n", S->step, updates,
               whole, whole > 0 ? (double)updates / whole : 0.0);
#ifdef INDIVIDUAL_TIMESTEPS
        printf("individual time steps: %ld cycles, %ld rolled back, %.3g of the particle updates of one global "
               "step per sub-step\n", S->tb_cycles, S->tb_rollbacks,
               S->step > 0 ? (double)updates / ((double)S->ntot * (double)S->step) : 0.0);
#endif
    }
    sim_free(S);
    int broken = io_library_broken(), any_broken = 0;
    MPI_Allreduce(&broken, &any_broken, 1, MPI_INT, MPI_MAX, comm);
    if (any_broken) MPI_Abort(comm, status ? status : 1); /* MPI_Finalize would crash in HDF5 (io.h) */
    return status;
}
