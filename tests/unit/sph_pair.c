/* SPH pair forces: swapping i and j gives exactly the opposite force, the two
 * accelerations of one pair conserve momentum to round-off, and a uniform
 * pressure on two particles pushes them apart along the line joining them. */
#include <math.h>
#include <stdlib.h>
#include "check.h"
#include "hydro/hydro.h"

static struct run_params rp;

static void setup(struct particles *P)
{
    particles_init(P, sizeof(struct hydro_part), 0);
    particles_reserve(P, 4);
    P->n_local = 2;
    const double x[2][3] = {{0.1, 0.2, DIM == 3 ? 0.05 : 0.0}, {0.13, 0.17, DIM == 3 ? 0.07 : 0.0}};
    const double v[2][3] = {{1.0, -0.5, DIM == 3 ? 0.3 : 0.0}, {-0.2, 0.4, DIM == 3 ? -0.1 : 0.0}};
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 3; k++) {
            P->pos[i][k] = x[i][k];
            P->vel[i][k] = P->vel_pred[i][k] = v[i][k];
        }
        P->mass[i] = i ? 0.7e-3 : 1.1e-3;
        P->H[i] = i ? 0.09 : 0.1;
        P->phase[i] = i;
        P->rho[i] = i ? 0.0011 : 1.02;
        P->pressure[i] = i ? 99.0 : 101.0;
        /* what hydro_end_density leaves for the force loop */
        struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
        hp->V = P->mass[i] / P->rho[i];
        hp->m_inv = 1.0 / P->mass[i];
    }
}

static void force(struct particles *P, size_t i, size_t j)
{
    double dx[3];
    for (int k = 0; k < 3; k++) dx[k] = P->pos[i][k] - P->pos[j][k];
    struct pair_geom g;
    pair_geom_make(P, i, j, dx, dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2], &g);
    hydro_init_force(P, &rp, i);
    hydro_init_force(P, &rp, j);
    hydro_force_pair(P, &rp, i, j, &g, 1);
}

int main(void)
{
    rp.nphases = 2;
    rp.nu[0] = 0.05;
    rp.nu[1] = 0.5;
    rp.eos[0] = eos_phase_make(1.0, 30.0, 7.0, 100.0);
    rp.eos[1] = eos_phase_make(0.001, 359.0, 1.0, 100.0);
    struct particles P;
    setup(&P);
    force(&P, 0, 1);
    double a01[2][3];
    for (int k = 0; k < 3; k++) {
        a01[0][k] = P.acc[0][k];
        a01[1][k] = P.acc[1][k];
    }
    double pmax = 0.0, scale = 0.0;
    for (int k = 0; k < DIM; k++) {
        pmax = fmax(pmax, fabs(P.mass[0] * P.acc[0][k] + P.mass[1] * P.acc[1][k]));
        scale = fmax(scale, fabs(P.mass[0] * P.acc[0][k]));
    }
    check_true("the pair force is not zero", scale > 0.0);
    check_small("m_i a_i + m_j a_j (relative)", pmax / scale, 1e-15);
    force(&P, 1, 0);
    double swap = 0.0;
    for (int k = 0; k < DIM; k++) swap = fmax(swap, fabs(P.acc[0][k] - a01[0][k]) + fabs(P.acc[1][k] - a01[1][k]));
    check_small("swapping i and j changes nothing (relative)", swap / (scale / P.mass[0]), 1e-15);
    /* equal velocities: only pressure acts, repulsive along x_i - x_j */
    for (int k = 0; k < 3; k++) P.vel_pred[1][k] = P.vel_pred[0][k];
    force(&P, 0, 1);
    double dx[3], dot = 0.0, cross = 0.0;
    for (int k = 0; k < 3; k++) dx[k] = P.pos[0][k] - P.pos[1][k];
    for (int k = 0; k < DIM; k++) dot += P.acc[0][k] * dx[k];
    cross = fabs(P.acc[0][0] * dx[1] - P.acc[0][1] * dx[0]);
    check_true("positive pressure pushes the pair apart", dot > 0.0);
    check_small("pressure force is central (relative cross product)", cross / dot, 1e-14);
    particles_free(&P);
    return check_status();
}
