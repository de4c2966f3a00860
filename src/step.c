/* One step: kick-drift-kick leapfrog with one global time step,
 *   v += a dt/2;  x += v dt;  (v_pred = v + a dt/2)
 *   forces at the new positions (src/forces.c);  v += a dt/2,
 * the time step that sets dt, and the conserved sums logged after it. */
#include <math.h>

#include "common.h"
#include "hydro/hydro.h"
#include "sim.h"
#include "timestep.h"
#include "walls.h"

/* Re-balance the domains when the busiest rank's work is this much over the mean: a new
 * decomposition costs about fifty reductions, a few steps' waiting at 2 % (the KH jet at N = 48 on
 * two ranks made 5 cuts in 2376 steps); at 1.10 on particle counts its two ranks drifted to 1118
 * and 1186 particles and stayed there (one cut in 2376 steps). */
#define REBALANCE_THRESHOLD 1.02

/* The modules with a step limit of their own, into ts[]; returns how many. */
static int timestep_modules(int ts[MODULE_COUNT])
{
    int n = 0;
    for (int m = 0; m < MODULE_COUNT; m++)
        if (modules[m]->timestep) ts[n++] = m;
    return n;
}

/* Step of particle i from its limits lim (timestep_limits): MaxSizeTimestep and the limits of the nts
 * modules ts[] applied. */
static inline double particle_step_of(const struct sim *S, size_t i, const double *lim, const int *ts, int nts)
{
    double dt = dmin(S->rp.MaxSizeTimestep, timestep_of_limits(lim));
    for (int k = 0; k < nts; k++) dt = dmin(dt, modules[ts[k]]->timestep(&S->P, &S->rp, S->mparams[ts[k]], i));
    return dt;
}

double sim_particle_step(const struct sim *S, size_t i)
{
    double lim[TIMESTEP_NLIMITS];
    int ts[MODULE_COUNT];
    const int nts = timestep_modules(ts);
    timestep_limits(&S->P, &S->rp, i, lim);
    return particle_step_of(S, i, lim, ts, nts);
}

double sim_local_steps(const struct sim *S, double *each)
{
    const size_t n = S->P.n_local;
    int ts[MODULE_COUNT];
    const int nts = timestep_modules(ts);
    double dt = S->rp.MaxSizeTimestep;
#ifdef OPENMP
#pragma omp parallel for reduction(min : dt)
#endif
    for (size_t b = 0; b < n; b += TIMESTEP_BLOCK) {
        double lim[TIMESTEP_BLOCK][TIMESTEP_NLIMITS];
        const size_t nb = n - b < TIMESTEP_BLOCK ? n - b : TIMESTEP_BLOCK;
        timestep_limits_block(&S->P, &S->rp, b, nb, lim);
        for (size_t j = 0; j < nb; j++) {
            const double dti = particle_step_of(S, b + j, lim[j], ts, nts);
            if (each) each[b + j] = dti;
            if (!walls_is_wall(&S->P, b + j)) dt = dmin(dt, dti); /* walls move as prescribed */
        }
    }
    return dt;
}

/* Global time step: the smallest limit of all particles. */
double sim_global_timestep(struct sim *S)
{
    const double t0 = MPI_Wtime();
    double dt = sim_local_steps(S, NULL), dtg;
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
void sim_conserved_sums(const struct sim *S, struct conserved *c)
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

/* New cuts where the busiest rank's work is over REBALANCE_THRESHOLD times the mean: the work the
 * last density pass measured (S->work: each particle's own and the pairs it heads) where it is
 * still that of the local slots, else the particle counts. */
static void rebalance(struct sim *S)
{
    const double *w = S->work_valid ? S->work : NULL;
    double work = (double)S->P.n_local;
    if (w) {
        work = 0.0;
        for (size_t i = 0; i < S->P.n_local; i++) work += w[i];
    }
    const double imbalance = domain_imbalance(&S->D, work);
    if (w) { /* the run summary's record of the measured balance */
        struct runlog *L = &S->L;
        L->imbalance_n++;
        L->imbalance_sum += imbalance;
        L->imbalance_max = dmax(L->imbalance_max, imbalance);
        L->imbalance_last = imbalance;
    }
    if (imbalance > REBALANCE_THRESHOLD) domain_decompose(&S->D, &S->P, w);
}

void sim_update_domains(struct sim *S)
{
    const double t0 = MPI_Wtime();
    domain_wrap(&S->D, &S->P);
    if (S->nranks > 1) rebalance(S);
    domain_migrate(&S->D, &S->P);
    S->work_valid = 0; /* the slots are the migration's now */
    timer_add(S, T_DOMAIN, t0);
}

/* Advance one step of size dt; 0 or the exit status of a failure. */
int sim_step(struct sim *S, double dt, double t_stop)
{
    double t0 = MPI_Wtime();
    kick(&S->P, 0.5 * dt);
    drift(&S->P, dt);
    timer_add(S, T_INTEGRATE, t0);
    S->t = (dt == t_stop - S->t) ? t_stop : S->t + dt;
    S->step++;
    sim_update_domains(S);
    S->updates += S->ntot;
    const int status = sim_compute_forces(S);
    if (status) return status;
    t0 = MPI_Wtime();
    kick(&S->P, 0.5 * dt);
    timer_add(S, T_INTEGRATE, t0);
    return 0;
}
