/* MFM's wall faces (BOX_BND_PARTICLES): a wall particle is the far side of a face.
 *
 * The face A_fw between fluid particle f and wall particle w is the ordinary one
 * (hydro_mfm.h: both particles' volumes and B matrices; walls are spaced as the fluid and
 * take part in the density and gradient loops like any particle, so a fluid particle at
 * the wall keeps a full, well-conditioned neighbourhood and its faces still sum to zero).
 * What differs is the Riemann problem, solved along the wall's normal: e = -n_w, from f into
 * the wall, with n_w the wall particle's normal (src/walls.h: from the walls' own kernel sum,
 * pointing into the fluid; A/|A| for a wall particle without one). The wall side is f's own
 * face state mirrored in the wall, moving with the wall's prescribed velocity u_w:
 *     left  (p_L, u_L.e)   = f's reconstructed, limited face state,
 *     right (p_L, 2 u_w.e - u_L.e),
 * solved by the same HLLC for the Tait EOS of f's phase on both sides: the contact moves
 * with the wall (S* = u_w.e), so no mass crosses it, and p* is the pressure that stops the
 * fluid's normal motion relative to the wall (p* = p_L + Z (u_L.e - u_w.e) for weak waves).
 * The force on f is
 *     F_f = -p_L A - (p* - p_L) (A.e) e:
 * the face's own pressure on the whole face, which keeps the wall faces part of f's discrete
 * pressure gradient (a face tilted against the wall, next to a side wall or in a disordered
 * neighbourhood, carries part of the vertical gradient: with p* on (A.e) e alone the hydrostatic
 * tank's error at N = 16 was 17 %, against 1.2 %), and the reflection's increment, the only part
 * that depends on the velocity, along the normal only. So a stream along a flat wall meets
 * p* = p_L on every face and no drag. (Solved along A/|A|, the pair's direction, the diagonal
 * faces saw the stream as a normal velocity +-U cos(theta) and braked it with rho c U: 37 % of
 * the momentum lost by t = 0.5 on the channel at U = 0.1 a with the wall's mean velocity,
 * docs/walls.md.) The reflecting problem is its own fallback chain: the particle state where the
 * reconstruction is not finite or below the tension limit (p_f then takes p_L's place), the
 * tension limit where the particle itself is at it.
 *
 * Viscous flux (VISCOSITY): the face's stress tau A with the phase's viscosity and the fluid
 * particle's velocity gradient G, which sees the walls' extrapolated velocity 2 u_w - u~_w
 * (src/walls.h). No-slip now comes from this stress alone, and G alone is too weak there:
 * Adami's Shepard mean flattens the mirror (a deep wall particle mirrors the first fluid row, not
 * its own image), and the Poiseuille profile at N = 16, t = 4 was 5.6 % off, its first row 33 %
 * fast. So the face's gradient takes the two-point slope to the wall's velocity at the face,
 * G + [(u_w - u_f) - G d] d^T / d^2 with d = x_face - x_f (no-slip on the face; the wall
 * surface lies between the first fluid and wall rows, where the first rows' faces are):
 * 2.0 % at N = 16, 0.89 % at N = 32 (t = 8). The wall particle's own gradient is left out (the
 * mean of both was 2.6 % at N = 32 with the old faces: it differences the flattened mirror).
 * With BOX_BND_FREE_SLIP the walls carry u~_w, G is f's own, and the stress's tangential part
 * (tau A - (tau A . e) e) is left out: the wall takes no shear.
 *
 * The face's force on f acts on w with the opposite sign, so the fluid's momentum and the
 * force on the walls add up to round-off. Wall-wall pairs are skipped by the caller. */
#ifndef MFMSPH_MFM_WALL_H
#define MFMSPH_MFM_WALL_H

#include <math.h>
#include "common.h"
#include "eos.h"
#include "pair.h"
#include "particles.h"
#include "runparams.h"

/* The face's normal e from f into the wall: -n_w, or A/|A| (A_inv = 1/|A|) where w has no normal. */
static inline void mfm_wall_face_normal(const struct particles *P, size_t w, const double A[DIM], double A_inv,
                                        double e[DIM])
{
    double n2 = 0.0;
    for (int k = 0; k < DIM; k++) n2 += P->wall_normal[w][k] * P->wall_normal[w][k];
    for (int k = 0; k < DIM; k++) e[k] = n2 > 0.0 ? -P->wall_normal[w][k] : A[k] * A_inv;
}

#if defined(VISCOSITY) && !defined(BOX_BND_FREE_SLIP)
/* No-slip on the face: the fluid's velocity there is the wall's, so f's gradient G takes the two-point
 * slope (u_w - u_f) / |d| along d = x_face - x_f in place of its own, G += [(u_w - u_f) - G d] d^T / d^2. */
static inline void mfm_wall_face_gradient(const struct particles *P, size_t f, size_t w, const double d[DIM],
                                          double G[DIM][DIM])
{
    double d2 = 0.0;
    for (int k = 0; k < DIM; k++) d2 += d[k] * d[k];
    for (int k = 0; k < DIM; k++) {
        double du = P->vel[w][k] - P->vel_pred[f][k];
        for (int c = 0; c < DIM; c++) du -= G[k][c] * d[c];
        for (int c = 0; c < DIM; c++) G[k][c] += du * d[c] / d2;
    }
}
#endif

/* Fraction of the way from fluid particle f (support H_f) to wall particle w (H_w) at which the viscous
 * stress takes the wall's velocity: the face, where mfm_wall_face_gradient puts the no-slip slope's end
 * (s = mfm_face_fraction, 1/2 for equal H). That slope over s r in place of the fluid's spacing is what
 * shortens the viscous step limit next to a wall (src/timestep.h, docs/walls.md). 0 (no such point)
 * with free slip or without viscosity. */
static inline double hydro_wall_noslip_fraction(double H_f, double H_w)
{
#if defined(VISCOSITY) && !defined(BOX_BND_FREE_SLIP)
    return mfm_face_fraction(H_f, H_w);
#else
    (void)H_f, (void)H_w;
    return 0.0;
#endif
}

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
    double e[DIM], An = 0.0; /* the wall's normal into the wall, and the face's area along it */
    mfm_wall_face_normal(P, w, A, 1.0 / sqrt(A2), e);
    for (int k = 0; k < DIM; k++) An += A[k] * e[k];
    /* f's face state: limited reconstruction to the face at x_f + s (x_w - x_f) */
    const double s = mfm_face_fraction(P->H[f], P->H[w]);
    double df[DIM];
    for (int k = 0; k < DIM; k++) df[k] = -s * gf.dx[k];
    const double pf = P->pressure[f];
    double gp = 0.0;
    for (int k = 0; k < DIM; k++) gp += a->grad_p[k] * df[k];
    const double pL = pf + a->alpha_p * gp;
    double uf, uL; /* f's velocity along e, and its reconstruction (|e| = 1) */
    struct mfm_side sf;
    mfm_side_load(P, f, &sf);
    mfm_face_velocity(&sf, e, df, &uf, &uL);
    double uw = 0.0; /* the wall's prescribed normal velocity */
    for (int k = 0; k < DIM; k++) uw += e[k] * P->vel[w][k];
    const struct eos_phase *ph = &rp->eos[P->phase[f]];
    double s_star;
    const double ZL = mfm_impedance_near(ph, pL, pf, a->Z, a->zeta, a->zeta2);
    double ps = mfm_hllc_tait_z(ph, pL, uL, ZL, ph, pL, 2.0 * uw - uL, ZL, &s_star);
    double p0 = pL; /* the face's own pressure, of the state the flux came from */
    if (!isfinite(ps)) { /* the particle's own state */
        mfm_count_first_order();
        ps = mfm_hllc_tait_z(ph, pf, uf, a->Z, ph, pf, 2.0 * uw - uf, a->Z, &s_star);
        p0 = pf;
        if (!isfinite(ps)) {
            if (isfinite(pf + uf)) {
                mfm_count_cavity();
                ps = p0 = mfm_tension_limit(ph);
            } else {
                const double rec[4] = {pL, uL, pL, 2.0 * uw - uL}, first[4] = {pf, uf, pf, 2.0 * uw - uf};
                mfm_report_failure(P, f, w, rec, first);
                ps = NAN;
            }
        }
    }
    double F[DIM]; /* force on f: the face's own pressure on all of A, the reflection's p* - p0 along e only */
    for (int k = 0; k < DIM; k++) F[k] = -p0 * A[k] - (ps - p0) * An * e[k];
#ifdef VISCOSITY
    const double mu = mfm_mu_face[P->phase[f]][P->phase[f]];
    double G[DIM][DIM], trace = 0.0, Fv[DIM] = {0.0};
    for (int k = 0; k < DIM; k++)
        for (int c = 0; c < DIM; c++) G[k][c] = a->grad_v[k][c];
#ifndef BOX_BND_FREE_SLIP
    mfm_wall_face_gradient(P, f, w, df, G);
#endif
    for (int k = 0; k < DIM; k++) trace += G[k][k];
    mfm_stress_force(G, trace, mu, A, Fv);
#ifdef BOX_BND_FREE_SLIP /* the wall takes no shear: the stress's part along e only */
    double fn = 0.0;
    for (int k = 0; k < DIM; k++) fn += Fv[k] * e[k];
    for (int k = 0; k < DIM; k++) Fv[k] = fn * e[k];
#endif
    for (int k = 0; k < DIM; k++) F[k] += Fv[k];
#else
    (void)b;
#endif
    if (upd_f)
        for (int k = 0; k < DIM; k++) P->acc[f][k] += F[k] * a->m_inv;
    if (upd_w)
        for (int k = 0; k < DIM; k++) P->acc[w][k] -= F[k] * b->m_inv;
}

#endif
