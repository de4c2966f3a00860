/* The smoothing-length iteration: Newton steps on each H towards DesNumNgb neighbours,
 * one density pass per iteration, the ghost layer laid out again when the supports outgrow
 * it. With DesNumNgb = 0 the IC's smoothing lengths are kept and one pass is made. */
#include <math.h>
#include <stdio.h>

#include "common.h"
#include "kernel.h"
#include "sim.h"

/* Smoothing-length iteration: relative tolerance on the neighbour number, and passes. */
#define H_ITER_TOL 1e-4
#define H_ITER_MAX 40

/* Largest support radius of all particles. */
double sim_global_max_H(struct sim *S)
{
    double h = 0.0, hmax;
    for (size_t i = 0; i < S->P.n_local; i++) h = dmax(h, S->P.H[i]);
    MPI_Allreduce(&h, &hmax, 1, MPI_DOUBLE, MPI_MAX, S->comm);
    return hmax;
}

/* Neighbour number of particle i from its kernel sum: N = c_d H^d omega. */
double sim_neighbour_number(const struct particles *P, size_t i)
{
    return kernel_support_volume_factor() * pow(P->H[i], DIM) * P->wsum[i];
}

/* Newton step on H_i towards DesNumNgb neighbours; returns 1 once converged. */
static int update_smoothing_length(struct sim *S, size_t i)
{
    struct particles *P = &S->P;
    const double target = S->rp.DesNumNgb, N = sim_neighbour_number(P, i);
    if (fabs(N - target) < H_ITER_TOL * target) return 1;
    const double H = P->H[i];
    const double dN = kernel_support_volume_factor() * pow(H, DIM) * (DIM * P->wsum[i] / H + P->dwsum_dH[i]);
    double Hnew = dN > 0.0 ? H - (N - target) / dN : H * pow(target / N, 1.0 / DIM);
    /* keep each step modest: Newton overshoots where the kernel sum is lumpy */
    Hnew = dmin(dmax(Hnew, 0.7 * H), 1.3 * H);
    P->H[i] = Hnew;
    return 0;
}

/* Density loop; with DesNumNgb > 0 it iterates the smoothing lengths first. */
void sim_density(struct sim *S)
{
    struct particles *P = &S->P;
    double t0 = MPI_Wtime();
    sim_density_pass(S);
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
            const double hmax = sim_global_max_H(S);
            if (hmax > S->width) { /* supports outgrew the ghost layer: lay it out again */
                timer_add(S, T_DENSITY, t0);
                S->width = GHOST_MARGIN_ADAPTIVE * hmax;
                sim_prepare_neighbours(S);
                t0 = MPI_Wtime();
            } else {
                double tg = MPI_Wtime();
                domain_refresh_ghosts(&S->D, P, PARTICLES_REFRESHED); /* ghosts need their new H for the pair test */
                timer_add(S, T_GHOSTS, tg);
            }
            sim_density_pass(S);
        }
    }
    sim_run_hook(S, HOOK_END_DENSITY);
    timer_add(S, T_DENSITY, t0);
}
