/* The time-step criterion, the same for every method (docs/physics.md, section 6):
 *   acoustic      dt <= C h / (c + |u|)
 *   viscous       dt <= 0.125 h^2 / nu  x min(1, delta_w / dx) with walls
 *   acceleration  dt <= 0.25 sqrt(h / |a|)
 * with C = CourantFac and h = 1.5 dx, dx = (m/rho)^(1/d) the particle spacing. The
 * limits are written with the paper's reference ratio h/dx = 1.5 whatever the
 * kernel size, so that MFM and SPH, and SPH at h/dx = 1.5, 2 and 3, take the same
 * steps on the same particles and their costs compare honestly. delta_w
 * (BOX_BND_PARTICLES, particles.h's wall_gap) is the distance from the particle to
 * the nearest point where its method's viscous stress imposes a wall's velocity:
 * MFM's wall faces take the no-slip slope to u_w over delta_w = s r (half the pair's
 * distance), where the fluid's own faces difference over a spacing, and in the 1D
 * column of rows that raises the largest viscous rate from nu/dx^2 to nu/(dx delta_w)
 * exactly (docs/walls.md); SPH's wall term has no such point (delta_w infinite), and
 * particles without a wall in their support keep the bulk limit. The surface
 * tension limit comes from surface_tension/. */
#ifndef MFMSPH_TIMESTEP_H
#define MFMSPH_TIMESTEP_H

#include <math.h>
#include "common.h"
#include "particles.h"
#include "runparams.h"

/* h/dx used in the step limits */
#define TIMESTEP_H_OVER_DX 1.5

/* Particle spacing dx = (m/rho)^(1/d). */
static inline double timestep_spacing(const struct particles *P, size_t i)
{
    const double V = P->mass[i] / P->rho[i];
    return DIM == 2 ? sqrt(V) : cbrt(V);
}

/* The limits of the criterion, in the order of timestep_limits' array. */
enum timestep_limit { TIMESTEP_ACOUSTIC, TIMESTEP_VISCOUS, TIMESTEP_ACCELERATION, TIMESTEP_NLIMITS };

/* Each limit particle i sets (INFINITY where a limit does not apply) in lim[TIMESTEP_NLIMITS]. */
static inline void timestep_limits(const struct particles *P, const struct run_params *rp, size_t i, double *lim)
{
    const double dx = timestep_spacing(P, i), h = TIMESTEP_H_OVER_DX * dx;
    const double u = sqrt(vec_dot(P->vel[i], P->vel[i]));
    lim[TIMESTEP_ACOUSTIC] = rp->CourantFac * h / (P->csound[i] + u);
    const double *nu_of_phase = rp->nu, nu = nu_of_phase[P->phase[i]]; /* (rp->nu[...] blocks the vector gather) */
    lim[TIMESTEP_VISCOUS] = nu > 0.0 ? 0.125 * h * h / nu : INFINITY;
#ifdef BOX_BND_PARTICLES
    /* a viscous stress that takes a wall's velocity at the gap delta < dx from the particle (MFM's wall
     * faces, delta = dx/2 on a lattice) raises its largest viscous rate by dx / delta: the limit times
     * delta / dx (1 exactly where the gap is infinite: no wall in the support) */
    lim[TIMESTEP_VISCOUS] *= dmin(1.0, P->wall_gap[i] / dx);
#endif
    const double a = sqrt(vec_dot(P->acc[i], P->acc[i]));
    lim[TIMESTEP_ACCELERATION] = a > 0.0 ? 0.25 * sqrt(h / a) : INFINITY;
}

/* Largest step the limits lim[TIMESTEP_NLIMITS] of a particle allow. */
static inline double timestep_of_limits(const double *lim)
{
    return dmin(lim[TIMESTEP_ACOUSTIC], dmin(lim[TIMESTEP_VISCOUS], lim[TIMESTEP_ACCELERATION]));
}

/* Particles a call of timestep_limits_block takes at most (its limits live on the caller's stack). */
#define TIMESTEP_BLOCK 256

/* timestep_limits of particles first .. first + n - 1 into lim[0 .. n - 1], n <= TIMESTEP_BLOCK: the
 * same values, in one pass the compiler vectorises (src/timestep.c; in 2D: the cube root of 3D is
 * a library call). */
void timestep_limits_block(const struct particles *restrict P, const struct run_params *restrict rp, size_t first,
                           size_t n, double (*restrict lim)[TIMESTEP_NLIMITS]);

#endif
