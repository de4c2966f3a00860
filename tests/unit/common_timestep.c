/* The time-step criterion over a block (timestep_limits_block, compiled for vectors) against the
 * one-particle criterion (timestep_limits) bit for bit, for particles that exercise each limit's
 * branch (a phase without viscosity, particles at rest with no acceleration), over blocks of 1 to 8
 * particles (shorter than a vector, and its remainders) and of 69 to 252, each pass ending in a block
 * cut short; and the acoustic limit against its formula
 * C 1.5 dx / (c + |u|), dx = (m / rho)^(1/d). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "common.h"
#include "particles.h"
#include "runparams.h"
#include "timestep.h"

static double uniform(double lo, double hi) { return lo + (hi - lo) * ((double)rand() / RAND_MAX); }

int main(void)
{
    enum { N = 3 * TIMESTEP_BLOCK + 37 };
    struct particles P;
    particles_init(&P, 0, 0);
    particles_reserve(&P, N);
    P.n_local = N;
    struct run_params rp;
    memset(&rp, 0, sizeof rp);
    rp.CourantFac = 0.25;
    rp.nu[0] = 0.0; /* no viscosity: the viscous limit is infinite */
    rp.nu[1] = 1e-6;
    rp.nu[2] = 3e-3;
    srand(7);
    for (size_t i = 0; i < N; i++) {
        P.mass[i] = uniform(0.5, 2.0) * 1e-4;
        P.rho[i] = uniform(0.9, 1.1) * (i % 2 ? 1000.0 : 1.0);
        P.csound[i] = uniform(10.0, 40.0);
        P.phase[i] = (int)(i % 3);
        for (int k = 0; k < 3; k++) {
            P.vel[i][k] = i % 5 == 0 ? 0.0 : uniform(-2.0, 2.0); /* some at rest */
            P.acc[i][k] = i % 7 == 0 ? 0.0 : uniform(-1e3, 1e3); /* no acceleration: limit infinite */
        }
#ifdef BOX_BND_PARTICLES
        P.wall_gap[i] = i % 4 == 0 ? INFINITY : uniform(0.2, 3.0) * sqrt(P.mass[i] / P.rho[i]);
#endif
    }
    int differ = 0, blocks = 0;
    for (size_t len = 1; len <= TIMESTEP_BLOCK; len += len < 8 ? 1 : 61) {
        for (size_t first = 0; first < N; first += len) {
            const size_t nb = N - first < len ? N - first : len;
            double lim[TIMESTEP_BLOCK][TIMESTEP_NLIMITS];
            timestep_limits_block(&P, &rp, first, nb, lim);
            for (size_t j = 0; j < nb; j++) {
                double one[TIMESTEP_NLIMITS];
                timestep_limits(&P, &rp, first + j, one);
                differ += memcmp(one, lim[j], sizeof one) != 0;
            }
            blocks++;
        }
    }
    check_small("particles whose block limits differ (bitwise: 0)", differ, 0.0);
    check_true("blocks of several lengths, the last cut short", blocks > 3 * N / TIMESTEP_BLOCK);

    const size_t i = 11; /* moving, accelerated, phase 2 */
    double one[TIMESTEP_NLIMITS];
    timestep_limits(&P, &rp, i, one);
    const double dx = pow(P.mass[i] / P.rho[i], 1.0 / DIM);
    double u2 = 0.0;
    for (int k = 0; k < DIM; k++) u2 += P.vel[i][k] * P.vel[i][k];
    check_small("acoustic limit / (C 1.5 dx / (c + |u|)) - 1", one[TIMESTEP_ACOUSTIC] /
                (0.25 * 1.5 * dx / (P.csound[i] + sqrt(u2))) - 1.0, 1e-14);
    timestep_limits(&P, &rp, 3, one); /* phase 0, nu = 0 */
    check_true("no viscous limit without viscosity", isinf(one[TIMESTEP_VISCOUS]));
    timestep_limits(&P, &rp, 7, one); /* no acceleration */
    check_true("no acceleration limit at zero acceleration", isinf(one[TIMESTEP_ACCELERATION]));
    particles_free(&P);
    return check_status();
}
