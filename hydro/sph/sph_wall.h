/* SPH's wall faces (BOX_BND_PARTICLES): the generalized wall boundary condition of Adami,
 * Hu & Adams (2012, J. Comput. Phys. 231, 7057).
 *
 * The wall particle w carries the state src/walls.h extrapolated from the fluid: the
 * pressure p_w (with the body force's hydrostatic head) and the predicted velocity
 * 2 u_w - u~_w. A fluid particle f then sees w as one more neighbour in the momentum
 * equation of its build, with
 *   - volume V_w = 1 / omega_w, the wall's own kernel sum (walls are spaced as the fluid);
 *   - density rho_w = rho(p_w) by the EOS of f's phase (Adami's eq. 24; a wall between a
 *     liquid and a gas is each of them to each side), in the density-weighted pressure
 *     p~ = (rho_w p_f + rho_f p_w) / (rho_f + rho_w) of SPH_DENSITY_WEIGHTED_PRESSURE and
 *     SPH_TRANSPORT_VELOCITY; the paper's form (16) takes (p_f + p_w) V_f V_w;
 *   - viscosity: eq. (17) with f's kinematic viscosity on both sides, m_w / (rho_f + rho_w)
 *     taken as V_w / 2 (rho_w = rho_f), and u_f - (2 u_w - u~_w): no-slip, the velocity
 *     difference to the wall twice the fluid's own slip.
 * The pair's force on f acts on the wall with the opposite sign (a_w += -m_f a_f / m_w),
 * so the fluid's momentum and the force on the walls add up to round-off. Wall-wall
 * pairs are skipped by the caller. */
#ifndef MFMSPH_SPH_WALL_H
#define MFMSPH_SPH_WALL_H

#include "common.h"
#include "eos.h"
#include "kernel.h"
#include "pair.h"
#include "particles.h"
#include "runparams.h"

/* The viscous term (17) takes the wall's velocity through the wall particle's mirrored velocity, over the
 * pair's own distance and kernel weight, as for a fluid neighbour: its largest rate next to a wall is the
 * bulk's (the row sum of the term's coefficients on the fluid's velocities is the same; docs/walls.md),
 * so no point nearer than a neighbour shortens the viscous step limit: 0. */
static inline double hydro_wall_noslip_fraction(double H_f, double H_w)
{
    (void)H_f, (void)H_w;
    return 0.0;
}

/* Pressure and viscous accelerations of a fluid-wall pair (i, j), either order. */
static inline void hydro_wall_force_pair(struct particles *P, const struct run_params *rp, size_t i, size_t j,
                                         const struct pair_geom *g, int both)
{
    struct hydro_part *hp = P->hydro;
    const int iw = P->wall[i] != 0;
    const size_t f = iw ? j : i, w = iw ? i : j;
    const int upd_f = iw ? both : 1, upd_w = iw ? 1 : both;
    /* x_f - x_w, and grad_f W_fw = gbar (x_f - x_w) */
    const double sgn = iw ? -1.0 : 1.0;
    double dx[DIM];
    for (int k = 0; k < DIM; k++) dx[k] = sgn * g->dx[k];
    const double gbar = 0.5 * (g->dWi + g->dWj) * g->r_inv;
    const double Vf = hp[f].V, Vw = hp[w].V;
    const struct eos_phase *e = &rp->eos[P->phase[f]];
#if defined(SPH_TRANSPORT_VELOCITY) || defined(SPH_DENSITY_WEIGHTED_PRESSURE)
    const double rf = P->rho[f];
    double rw = eos_density_from_pressure(e, P->pressure[w]);
    if (!(rw > 0.0)) rw = rf;
    const double vv = (Vf * Vf + Vw * Vw) * gbar;
#ifdef SPH_TRANSPORT_VELOCITY
    const double p0 = rp->BackgroundPressure;
    if (upd_f)
        for (int k = 0; k < DIM; k++) hp[f].shift[k] -= p0 * vv * hp[f].m_inv * dx[k];
#else
    const double p0 = 0.0;
#endif
    const double fp = -vv * (rw * (P->pressure[f] - p0) + rf * (P->pressure[w] - p0)) / (rf + rw);
#else
    (void)e;
    const double fp = -Vf * Vw * (P->pressure[f] + P->pressure[w]) * gbar;
#endif
    /* acceleration of f per unit dx */
    double af = fp * hp[f].m_inv;
#if defined(VISCOSITY) && !defined(BOX_BND_FREE_SLIP) /* free slip: no viscous wall term (Adami et al. 2012) */
    double udotr = 0.0;
    for (int k = 0; k < DIM; k++) udotr += (P->vel_pred[f][k] - P->vel_pred[w][k]) * dx[k];
    const double h_fw = 0.5 * (P->H[f] + P->H[w]) / kernel_gamma(KERNEL_FUNCTION, DIM);
    const double nu = rp->nu[P->phase[f]];
    af += 2.0 * (DIM + 2) * nu * Vw * udotr * gbar / (g->r * g->r + 0.01 * h_fw * h_fw);
#endif
    if (upd_f)
        for (int k = 0; k < DIM; k++) P->acc[f][k] += af * dx[k];
    if (upd_w) {
        const double aw = -af * P->mass[f] * hp[w].m_inv;
        for (int k = 0; k < DIM; k++) P->acc[w][k] += aw * dx[k];
    }
}

#endif
