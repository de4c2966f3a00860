/* Individual time steps: one cycle of power-of-two bins (src/timebins.h, docs/timebins.md).
 *
 * At the start of a cycle every particle is synchronised at S->t, with the accelerations of a
 * force computation there (acc, acc_fast = 0). The cycle
 *   1. takes each particle's step dt_i and the smallest, dt_min; base = TIMEBINS_MARGIN dt_min and
 *      bin k_i = floor(log2(TIMEBINS_MARGIN dt_i / base)), at most K (S->tb_kcap, TIMEBINS_DEPTH,
 *      and no further than t_stop); the limiter then moves particles to faster bins until no
 *      neighbours are two bins apart. Where every particle ends in bin 0 the cycle is one global
 *      step of dt_min, exactly the step of a build without the flag;
 *   2. splits the accelerations by the bins (sim_timebins_reclassify) and kicks every particle
 *      by half its step: v += acc dt_i / 2 + acc_fast dt_i / 4;
 *   3. runs sub-steps s = 1 .. 2^K of base: all particles drift; those with s a multiple of 2^k_i
 *      are active, and the force computation serves them (and those with an active neighbour,
 *      through acc_fast); then the closing half kick of the active particles and the acc_fast
 *      kicks of everyone, and, inside the cycle, the active particles' opening half kick;
 *   4. at its end (all particles active) adds acc_fast to acc, so that the next cycle (and a
 *      snapshot, or a restart) sees each particle's whole acceleration.
 * An active particle whose criterion, inside the cycle, allows less than its bin's step, or an
 * active pair two bins apart, rolls the cycle back: the particles as they were at its start are
 * restored and the cycle runs again at the same depth with those particles capped to the bins
 * they need (struct bin_cap), up to TIMEBINS_TRIES tries, then with one bin fewer (after a cycle
 * that completes, the next may use one bin more). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"
#include "hydro/hydro.h"
#include "mpiutil.h"
#include "sim.h"
#include "timebins.h"
#include "timeline.h"

#ifdef INDIVIDUAL_TIMESTEPS

void timebins_add_cap(struct sim *S, uint64_t id, int bin)
{
    if (S->tb_ncaps == S->tb_caps_cap) {
        S->tb_caps_cap = 2 * S->tb_caps_cap + 16;
        S->tb_caps = realloc(S->tb_caps, S->tb_caps_cap * sizeof *S->tb_caps);
        if (!S->tb_caps) {
            fprintf(stderr, "error: out of memory for %zu bin caps\n", S->tb_caps_cap);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
    S->tb_caps[S->tb_ncaps++] = (struct bin_cap){id, bin < 0 ? 0 : bin};
}

static int cap_order(const void *a, const void *b)
{
    const struct bin_cap *x = a, *y = b;
    return x->id != y->id ? (x->id < y->id ? -1 : 1) : (x->bin > y->bin) - (x->bin < y->bin);
}

/* Each local particle's bin at most its cap (the smallest noted for its ID). */
static void apply_caps(struct sim *S)
{
    if (S->tb_ncaps == 0) return;
    qsort(S->tb_caps, S->tb_ncaps, sizeof *S->tb_caps, cap_order);
    struct particles *P = &S->P;
    for (size_t i = 0; i < P->n_local; i++) {
        const struct bin_cap key = {P->id[i], -1};
        size_t lo = 0, hi = S->tb_ncaps; /* the first entry with id >= the particle's */
        while (lo < hi) {
            const size_t mid = (lo + hi) / 2;
            if (cap_order(&S->tb_caps[mid], &key) < 0) lo = mid + 1;
            else hi = mid;
        }
        if (lo < S->tb_ncaps && S->tb_caps[lo].id == P->id[i] && S->tb_caps[lo].bin < P->bin[i])
            P->bin[i] = S->tb_caps[lo].bin;
    }
}

void sim_timebins_free(struct sim *S)
{
    free(S->tb_caps);
    S->tb_caps = NULL;
    S->tb_ncaps = S->tb_caps_cap = 0;
    free(S->acc_keep);
    free(S->tb_save);
    free(S->cell_live);
    S->cell_live = NULL;
    S->cell_live_cap = 0;
    S->acc_keep = NULL;
    S->tb_save = NULL;
    S->acc_keep_cap = S->tb_save_cap = 0;
}

/* Keep the local particles, packed, for a roll-back. */
static void save_particles(struct sim *S, size_t *nsaved)
{
    struct particles *P = &S->P;
    S->tb_save = mpi_scratch_grow(S->tb_save, &S->tb_save_cap, P->n_local * P->record_size + 1, "the cycle's saved particles");
    for (size_t i = 0; i < P->n_local; i++) particles_pack(P, i, S->tb_save + i * P->record_size);
    *nsaved = P->n_local;
}

static void restore_particles(struct sim *S, size_t nsaved)
{
    struct particles *P = &S->P;
    particles_reserve(P, nsaved);
    for (size_t i = 0; i < nsaved; i++) particles_unpack(P, i, S->tb_save + i * P->record_size);
    P->n_local = nsaved;
    P->n_ghost = 0;
    S->work_valid = 0; /* the last density pass's work is that of the slots the roll-back replaced */
}

/* Particle i's step in its bin [time]. */
static inline double bin_step(const struct particles *P, size_t i, double base)
{
    return base * (double)(1L << P->bin[i]);
}

/* Half kicks at the end of a sub-step (or the start of the next): the active particles (all with
 * all_active) by acc over half their step, and the particles whose faster neighbours are active
 * (P->need, all with all_active) by acc_fast over a quarter of it, half the step of the faster
 * neighbours it came from; with_fast = 0 where no bins differ. */
static void kick(struct particles *P, double base, int with_fast, int all_active)
{
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        const double half = 0.5 * bin_step(P, i, base);
        if (all_active || P->active[i])
            for (int k = 0; k < DIM; k++) P->vel[i][k] += P->acc[i][k] * half;
        if (with_fast && (all_active || P->need[i]))
            for (int k = 0; k < DIM; k++) P->vel[i][k] += P->acc_fast[i][k] * (0.5 * half);
    }
}

/* Drift every particle by base to sub-step s, mark the active ones (bins up to the number of
 * trailing zeros of s) and the ones whose gradients they may read (one bin more: the limiter
 * keeps neighbours within one bin; these are also the ones whose faster neighbours are active),
 * and predict every velocity to the end of the sub-step: v at the start of the particle's step
 * plus acc times the time since (an active particle: v + acc dt_i / 2, as src/step.c predicts
 * it), and with_fast the closing half of the impulse from faster neighbours, acc_fast dt_i / 4
 * as their last sub-step gave it. */
static void drift(struct particles *P, double base, long s, int with_fast)
{
    const int ks = __builtin_ctzl((unsigned long)s);
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        const long period = 1L << P->bin[i], into = ((s - 1) & (period - 1)) + 1; /* sub-steps of its step done */
        const double dti = base * (double)period;
        P->active[i] = into == period;
        P->need[i] = P->bin[i] <= ks + 1;
        for (int k = 0; k < DIM; k++) {
            P->pos[i][k] += hydro_drift_velocity(P, i, k, base) * base;
            P->vel_pred[i][k] = P->active[i] ? P->vel[i][k] + 0.5 * dti * P->acc[i][k]
                                             : P->vel[i][k] + ((double)into * base - 0.5 * dti) * P->acc[i][k];
            if (with_fast) P->vel_pred[i][k] += P->acc_fast[i][k] * (0.25 * dti);
        }
    }
}

/* 1 where an active particle, its step done, allows less than its bin's step for the next one
 * (its whole acceleration acc + acc_fast seen by the criterion). Each such particle is noted with the
 * bin its step allows (with the margin), or bin -1 where it allows less than base: then *below_base
 * is set on every rank. */
static int step_too_long(struct sim *S, double base, int *below_base)
{
    struct particles *P = &S->P;
    int bad[2] = {0, 0}, any[2];
    for (size_t i = 0; i < P->n_local; i++) {
        if (!P->active[i]) continue;
        double a[3];
        for (int k = 0; k < 3; k++) a[k] = P->acc[i][k], P->acc[i][k] += P->acc_fast[i][k];
        const double dt = sim_particle_step(S, i);
        for (int k = 0; k < 3; k++) P->acc[i][k] = a[k];
        if (dt >= bin_step(P, i, base)) continue;
        const double r = TIMEBINS_MARGIN * dt / base;
        int k = 0;
        while (k < P->bin[i] && r >= (double)(2L << k)) k++;
        bad[0] = 1;
        if (r < 1.0) bad[1] = 1;
        timebins_add_cap(S, P->id[i], k);
    }
    MPI_Allreduce(bad, any, 2, MPI_INT, MPI_MAX, S->comm);
    *below_base = any[1];
    return any[0];
}

/* Bins for a cycle of at most 2^kcap sub-steps of base from dt (each local particle's step), the
 * limiter applied; returns the deepest bin of all ranks. */
static int assign_bins(struct sim *S, const double *dt, double base, int kcap)
{
    struct particles *P = &S->P;
    for (size_t i = 0; i < P->n_local; i++) {
        const double r = TIMEBINS_MARGIN * dt[i] / base;
        int k = 0;
        while (k < kcap && r >= (double)(2L << k)) k++;
        P->bin[i] = k;
    }
    if (kcap == 0) return 0;
    apply_caps(S); /* what a rolled-back try of this cycle found */
    sim_timebins_limit(S);
    int kmax = 0, kall;
    for (size_t i = 0; i < P->n_local; i++) kmax = P->bin[i] > kmax ? P->bin[i] : kmax;
    MPI_Allreduce(&kmax, &kall, 1, MPI_INT, MPI_MAX, S->comm);
    return kall;
}

int sim_cycle(struct sim *S, double t_stop, double *length)
{
    struct particles *P = &S->P;
    double *dt = NULL;
    size_t dt_cap = 0;
    int status = 0;
    if (S->nforce == 0) sim_neighbour_state(S); /* resumed: the pairs of the restart's state */
    int tries = 0; /* of this cycle with the same depth and more caps */
    for (;;) {
        const double t0 = S->t;
        const long step0 = S->step;
        const size_t n = P->n_local;
        double t_in = MPI_Wtime();
        dt = mpi_scratch_grow(dt, &dt_cap, (n + 1) * sizeof *dt, "the particles' steps");
        double dt_loc = sim_local_steps(S, dt), dt_phys;
        MPI_Allreduce(&dt_loc, &dt_phys, 1, MPI_DOUBLE, MPI_MIN, S->comm);
        timer_add(S, T_TIMESTEP, t_in);
        const double left = t_stop - t0;
        double base = fmin(dt_phys, left);
        struct run_failure F = {.kind = FAILURE_TIMESTEP_FLOOR, .has_value = 1, .value = dt_phys};
        if (timeline_check_step(&S->rp.timeline, S->step, S->t, dt_phys, base, S->rp.MinSizeTimestep, F.message,
                                sizeof F.message)) {
            status = sim_fail_run(S, S->rank == 0, &F);
            break;
        }
        /* the deepest bin that fits before t_stop */
        int kcap = 0;
        while (kcap < S->tb_kcap && TIMEBINS_MARGIN * dt_phys * (double)(2L << kcap) <= left) kcap++;
        t_in = MPI_Wtime();
        int K = assign_bins(S, dt, TIMEBINS_MARGIN * dt_phys, kcap);
        timer_add(S, T_TIMESTEP, t_in);
        if (K > 0) base = TIMEBINS_MARGIN * dt_phys;
        size_t nsaved = 0;
        if (K > 0) {
            save_particles(S, &nsaved);
            sim_timebins_reclassify(S);
        }
        t_in = MPI_Wtime();
        kick(P, base, K > 0, 1);
        timer_add(S, T_INTEGRATE, t_in);
        const long nsub = 1L << K;
        int rolled = 0, below_base = 0;
        long long active = 0;
        for (long s = 1; s <= nsub && !rolled; s++) {
            t_in = MPI_Wtime();
            drift(P, base, s, K > 0);
            for (size_t i = 0; i < P->n_local; i++) active += P->active[i];
            timer_add(S, T_INTEGRATE, t_in);
            S->t = K == 0 ? (base == t_stop - t0 ? t_stop : t0 + base) : t0 + (double)s * base;
            S->step++;
            sim_update_domains(S);
            S->tb_partial = s < nsub;
            S->tb_violation = 0;
            status = sim_compute_forces(S);
            S->tb_partial = 0;
            if (status) break;
            int viol;
            MPI_Allreduce(&S->tb_violation, &viol, 1, MPI_INT, MPI_MAX, S->comm);
            if (viol) {
                rolled = 1;
                break;
            }
            t_in = MPI_Wtime();
            kick(P, base, K > 0, s == nsub);
            timer_add(S, T_INTEGRATE, t_in);
            if (s == nsub) break;
            if (step_too_long(S, base, &below_base)) {
                rolled = 1;
                break;
            }
            t_in = MPI_Wtime();
            kick(P, base, 1, 0);
            timer_add(S, T_INTEGRATE, t_in);
        }
        long long active_all;
        MPI_Allreduce(&active, &active_all, 1, MPI_LONG_LONG, MPI_SUM, S->comm);
        S->updates += active_all;
        if (status) break;
        if (!rolled) {
            if (K > 0)
                for (size_t i = 0; i < P->n_local; i++)
                    for (int k = 0; k < 3; k++) {
                        P->acc[i][k] += P->acc_fast[i][k];
                        P->acc_fast[i][k] = 0.0;
                    }
            S->tb_kcap = S->tb_kcap < TIMEBINS_DEPTH ? S->tb_kcap + 1 : TIMEBINS_DEPTH;
            S->tb_ncaps = 0;
            *length = base * (double)nsub;
            S->tb_cycles++;
            break;
        }
        /* roll back to t0 and run the cycle again: with the same depth and the particles that were too
         * slow capped to the bins they need (TIMEBINS_TRIES times at most), or, where a particle needs
         * less than the base step, with one bin fewer and no caps */
        restore_particles(S, nsaved);
        for (size_t i = 0; i < P->n_local; i++) P->bin[i] = 0;
        S->t = t0;
        S->step = step0;
        S->tb_rollbacks++;
        if (below_base || ++tries >= TIMEBINS_TRIES) {
            S->tb_kcap = K - 1;
            S->tb_ncaps = 0;
            tries = 0;
        } else {
            S->tb_kcap = K;
        }
        sim_update_domains(S);
        if ((status = sim_compute_forces(S))) break;
    }
    free(dt);
    return status;
}

#endif
