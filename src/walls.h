/* Wall particles (Config.sh flag BOX_BND_PARTICLES, GIZMO's name for fixed boundary
 * particles): the engine's side. docs/walls.md has the IC convention and the physics.
 *
 * A particle is a wall where the IC's PartType0/WallFlag is 1. Walls are never kicked:
 * they keep the IC's velocity and drift with it (a moving wall), and they are left out
 * of the time step, the conserved sums and the body force. Each force computation gives
 * them the state the fluid should see, Adami, Hu & Adams (2012, J. Comput. Phys. 231,
 * 7057), eqs. (22)-(23), in a loop over wall-fluid pairs after the density loop (LOOP_WALL
 * in src/forces.c; struct walls is the walls module's block, src/modules.c):
 *     p_w  = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf] / sum_f W_wf
 *     u~_w = sum_f u_f W_wf / sum_f W_wf,   u_pred,w = 2 u_w - u~_w   (no-slip)
 * with W_wf = W(|x_w - x_f|, H_w) and a_w = 0 (walls move at constant velocity); the
 * wall's density and sound speed follow from p_w by the EOS of the wall's own phase
 * (the hydro method's wall faces take the fluid's phase where it matters). A wall with
 * no fluid in its support gets p0 and its own velocity. With SURFACE_TENSION a wall
 * particle also takes the phase that weighs most among its fluid neighbours (sum_f W_wf per
 * phase): the colour field is mirrored into the wall, so an interface meets the wall at the
 * neutral 90 degrees (docs/walls.md). The per-pair wall forces are
 * the method's (hydro/sph/sph_wall.h, hydro/mfm/mfm_wall.h); the force on the walls is
 * their sum, written to conservation.txt. */
#ifndef MFMSPH_WALLS_H
#define MFMSPH_WALLS_H

#include <math.h>
#include <stddef.h>
#include "common.h"
#include "pair.h"
#include "particles.h"
#include "runparams.h"

#ifdef BOX_BND_PARTICLES

#define WALLS_ENABLED 1

/* Sums of the extrapolation per wall: W, p W, rho r W (3), u W (3), W per phase, then the gradient
 * of the walls' own kernel sum (3, from WALLS_SUM_GRAD). */
#define WALLS_SUM_GRAD (8 + MAX_PHASES)
#define WALLS_NSUM (WALLS_SUM_GRAD + 3)

/* The extrapolation loop's state. */
struct walls {
    double (*sum)[WALLS_NSUM]; /* per local slot: sum W [1/length^d], sum p W, sum rho (x_w - x_f) W, sum u W,
                                  sum W of each phase */
    size_t cap;                /* bytes of sum */
    double g[3];               /* body force the wall pressure carries [length/time^2] (0 without gravity) */
};

/* 1 if particle i is a wall particle. */
static inline int walls_is_wall(const struct particles *P, size_t i) { return P->wall[i] != 0; }

/* 1 if pair (i, j) has a wall particle in it. */
static inline int walls_pair_has_wall(const struct particles *P, size_t i, size_t j)
{
    return (P->wall[i] | P->wall[j]) != 0;
}

/* Volume of particle i [length^d]: m / rho for the fluid, 1 / omega for a wall, whose rho is
 * its extrapolated pressure's by the EOS of its mirrored phase and so need not be m omega
 * (a wall with the water's masses mirroring air would be 833 times too large at m / rho). */
static inline double walls_volume(const struct particles *P, size_t i)
{
    return P->wall[i] ? 1.0 / P->wsum[i] : P->mass[i] / P->rho[i];
}

/* Add fluid particle f's terms to wall w's sums; W = W(r, H_w), rw = x_w - x_f. */
static inline void walls_add_fluid(struct walls *Wl, const struct particles *P, size_t w, size_t f, double W,
                                   const double rw[3])
{
    double *s = Wl->sum[w];
    s[0] += W;
    s[1] += P->pressure[f] * W;
    for (int k = 0; k < DIM; k++) {
        s[2 + k] += P->rho[f] * rw[k] * W;
        s[5 + k] += P->vel_pred[f][k] * W;
    }
    s[8 + P->phase[f]] += W;
}

/* Wall-wall pair (i, j): the gradient of the walls' kernel sum c(x) = sum_w W(x - x_w, H_w) at each,
 * grad_i c += (dW/dr)(r, H_i) (x_i - x_j) / r (the wall normal is -grad c / |grad c|). */
static inline void walls_add_wall(struct walls *Wl, size_t i, size_t j, const struct pair_geom *g, int both)
{
    const double ci = g->dWi * g->r_inv, cj = g->dWj * g->r_inv;
    for (int k = 0; k < DIM; k++) {
        Wl->sum[i][WALLS_SUM_GRAD + k] += ci * g->dx[k];
        if (both) Wl->sum[j][WALLS_SUM_GRAD + k] -= cj * g->dx[k];
    }
}

/* Shorten fluid particle f's wall gap (particles.h) to d where d is positive and smaller. */
static inline void walls_shorten_gap(struct particles *P, size_t f, double d)
{
    if (d > 0.0) P->wall_gap[f] = fmin(P->wall_gap[f], d);
}

/* The wall-state loop's terms of pair (i, j): wall-fluid pairs for the state and the fluid particle's
 * wall gap, wall-wall pairs for the normal. The gap is s r, s = noslip_fraction(H_f, H_w) the fraction
 * of the way to the wall particle where the method's viscous stress takes the wall's velocity
 * (hydro_wall_noslip_fraction; 0: no such point, the gap stays infinite). */
static inline void walls_extrapolation_pair(struct walls *Wl, struct particles *P, size_t i, size_t j,
                                            const struct pair_geom *g, int both,
                                            double (*noslip_fraction)(double H_f, double H_w))
{
    const int wi = P->wall[i] != 0, wj = P->wall[j] != 0;
    if (wi && wj) {
        walls_add_wall(Wl, i, j, g, both);
        return;
    }
    if (wi == wj) return;
    if (wi) {
        walls_add_fluid(Wl, P, i, j, g->Wi, g->dx);
        if (both) walls_shorten_gap(P, j, noslip_fraction(P->H[j], P->H[i]) * g->r);
    } else {
        walls_shorten_gap(P, i, noslip_fraction(P->H[i], P->H[j]) * g->r);
        if (both) {
            const double rw[3] = {-g->dx[0], -g->dx[1], -g->dx[2]};
            walls_add_fluid(Wl, P, j, i, g->Wj, rw);
        }
    }
}

/* Make room for and zero the sums of the local particles, and set their wall gaps to INFINITY; g is the
 * body force. */
void walls_init_extrapolation(struct walls *Wl, struct particles *P, const double g[3]);

/* Pressure, density, sound speed, predicted (no-slip) velocity and normal of local wall i from its sums. */
void walls_end_extrapolation(const struct walls *Wl, struct particles *P, const struct run_params *rp, size_t i);

/* Force the fluid exerts on this rank's walls, sum of m_w a_w over the local walls [force]. */
void walls_force_local(const struct particles *P, double F[3]);

/* Free the loop's memory. */
void walls_free(struct walls *Wl);

#else

#define WALLS_ENABLED 0

/* Without BOX_BND_PARTICLES no particle is a wall. */
struct walls {
    int unused; /* placeholder member: C has no empty structs */
};

static inline int walls_is_wall(const struct particles *P, size_t i)
{
    (void)P, (void)i;
    return 0;
}

static inline int walls_pair_has_wall(const struct particles *P, size_t i, size_t j)
{
    (void)P, (void)i, (void)j;
    return 0;
}

/* Volume m / rho of particle i [length^d]. */
static inline double walls_volume(const struct particles *P, size_t i) { return P->mass[i] / P->rho[i]; }

#endif

#endif
