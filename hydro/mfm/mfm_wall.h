/* MFM's wall faces (BOX_BND_PARTICLES): a wall particle is the far side of a face.
 *
 * The face A_fw between fluid particle f and wall particle w is the ordinary one
 * (hydro_mfm.h: both particles' volumes and B matrices; walls are spaced as the fluid and
 * take part in the density and gradient loops like any particle, so a fluid particle at
 * the wall keeps a full, well-conditioned neighbourhood and its faces still sum to zero).
 * What differs is the Riemann problem: the wall side is f's own face state mirrored in
 * the face normal n = A/|A|, moving with the wall's prescribed velocity u_w,
 *     left  (p_L, u_L)   = f's reconstructed, limited face state,
 *     right (p_L, 2 u_w.n - u_L),
 * solved by the same HLLC for the Tait EOS of f's phase on both sides: the contact moves
 * with the wall (S* = u_w.n), so no mass crosses it, and p* is the pressure that stops the
 * fluid's normal motion relative to the wall (p* = p_L + Z (u_L - u_w.n) for weak waves).
 * The reflecting problem is its own fallback chain: the particle state where the
 * reconstruction is not finite or below the tension limit, the tension limit where the
 * particle itself is at it.
 *
 * Viscous flux (VISCOSITY): the face's stress tau A with the phase's viscosity and the
 * fluid particle's velocity gradient. The wall particles carry the extrapolated velocity
 * 2 u_w - u~_w (src/walls.h), so f's gradient sees a field that passes through u_w near
 * the wall: no-slip. The wall particle's own gradient is left out: it differences the
 * extrapolated velocities of its wall neighbours, which Adami's Shepard mean flattens
 * deeper in the wall (a deep wall particle mirrors the first fluid row, not its own
 * image). Measured on the body-forced channel (poiseuille, N = 32, t = 4 L^2/(10 nu)): the
 * relative L2 error of the profile is 0.35 % with f's gradient alone, 2.6 % with the mean
 * of both (the first fluid row 27 % too fast at N = 16).
 *
 * The face's force on f acts on w with the opposite sign, so the fluid's momentum and the
 * force on the walls add up to round-off. Wall-wall pairs are skipped by the caller. */
#ifndef MFMSPH_MFM_WALL_H
#define MFMSPH_MFM_WALL_H

#ifdef BOX_BND_FREE_SLIP
/* A wall face reflects the fluid's state along the pair's direction, not the wall's normal, so a
 * stream along the wall meets the diagonal faces head-on: measured on the channel at U = 0.1 a,
 * the fluid loses 37 % of its momentum by t = 0.5 with the wall's mean velocity and no viscous
 * face (25 % no-slip). Free slip needs the wall's normal, which wall particles do not carry. */
#error "BOX_BND_FREE_SLIP is not available with HYDRO_MESHLESS_FINITE_MASS (hydro/mfm/mfm_wall.h)"
#endif

#include <math.h>
#include "common.h"
#include "eos.h"
#include "pair.h"
#include "particles.h"
#include "runparams.h"

/* The reflecting face flux of a fluid-wall pair (i, j), either order. */
static inline void hydro_wall_force_pair(struct particles *P, const struct run_params *rp, size_t i, size_t j,
                                         const struct pair_geom *g, int both)
{
    const struct hydro_part *hp = P->hydro;
    const int iw = P->wall[i] != 0;
    const size_t f = iw ? j : i, w = iw ? i : j;
    const int upd_f = iw ? both : 1, upd_w = iw ? 1 : both;
    /* the pair seen from f: dx = x_f - x_w, f's kernel first */
    struct pair_geom gf = *g;
    if (iw) {
        for (int k = 0; k < 3; k++) gf.dx[k] = -g->dx[k];
        gf.Wi = g->Wj, gf.dWi = g->dWj, gf.Wj = g->Wi, gf.dWj = g->dWi;
    }
    const struct hydro_part *a = &hp[f], *b = &hp[w];
    double A[DIM];
    mfm_face_area(P, f, w, &gf, A);
    double A2 = 0.0;
    for (int k = 0; k < DIM; k++) A2 += A[k] * A[k];
    if (!(A2 > 0.0)) return;
    const double A_inv = 1.0 / sqrt(A2);
    /* f's face state: limited reconstruction to the face at x_f + s (x_w - x_f) */
    const double s = mfm_face_fraction(P->H[f], P->H[w]);
    double df[DIM];
    for (int k = 0; k < DIM; k++) df[k] = -s * gf.dx[k];
    const double pf = P->pressure[f];
    double gp = 0.0;
    for (int k = 0; k < DIM; k++) gp += a->grad_p[k] * df[k];
    const double pL = pf + a->alpha_p * gp;
    double wf, wL;
    struct mfm_side sf;
    mfm_side_load(P, f, &sf);
    mfm_face_velocity(&sf, A, df, &wf, &wL);
    double uw = 0.0; /* the wall's prescribed normal velocity */
    for (int k = 0; k < DIM; k++) uw += A[k] * P->vel[w][k];
    uw *= A_inv;
    const double uL = wL * A_inv, uf = wf * A_inv;
    const struct eos_phase *e = &rp->eos[P->phase[f]];
    double s_star;
    const double ZL = mfm_impedance_near(e, pL, pf, a->Z, a->zeta, a->zeta2);
    double ps = mfm_hllc_tait_z(e, pL, uL, ZL, e, pL, 2.0 * uw - uL, ZL, &s_star);
    if (!isfinite(ps)) { /* the particle's own state */
        mfm_count_first_order();
        ps = mfm_hllc_tait_z(e, pf, uf, a->Z, e, pf, 2.0 * uw - uf, a->Z, &s_star);
        if (!isfinite(ps)) {
            if (isfinite(pf + uf)) {
                mfm_count_cavity();
                ps = mfm_tension_limit(e);
            } else {
                const double rec[4] = {pL, uL, pL, 2.0 * uw - uL}, first[4] = {pf, uf, pf, 2.0 * uw - uf};
                mfm_report_failure(P, f, w, rec, first);
                ps = NAN;
            }
        }
    }
    double F[DIM]; /* force on f */
    for (int k = 0; k < DIM; k++) F[k] = -ps * A[k];
#ifdef VISCOSITY
    const double mu = mfm_mu_face[P->phase[f]][P->phase[f]];
    double G[DIM][DIM], trace = 0.0;
    for (int k = 0; k < DIM; k++) {
        for (int c = 0; c < DIM; c++) G[k][c] = a->grad_v[k][c];
        trace += G[k][k];
    }
    mfm_stress_force(G, trace, mu, A, F);
#else
    (void)b;
#endif
    if (upd_f)
        for (int k = 0; k < DIM; k++) P->acc[f][k] += F[k] * a->m_inv;
    if (upd_w)
        for (int k = 0; k < DIM; k++) P->acc[w][k] -= F[k] * b->m_inv;
}

#endif
