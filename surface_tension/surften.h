/* Surface tension of Adami, Hu & Adams (2010), as in Wicker et al. eqs. (9)-(14)
 * with the fixes of docs/physics.md (section 5), for either hydro method.
 *
 * Gradient loop (after the density loop, so every rho is known):
 *   colour gradient  grad c_i = (1/V_i) sum_j (V_i^2 + V_j^2) c~_ij grad_i W_ij      (11)
 *                    c~_ij = rho_i / (rho_i + rho_j) if j is of another phase, else 0 (10), (12)
 *   normal           n_i = grad c_i / |grad c_i| where |grad c_i|_geo h_i > SURFTEN_NORMAL_THRESHOLD (13)
 * Force loop (normals of the ghosts refreshed):
 *   curvature        kappa_i = div n_i by a reproducing divergence over the j with a normal,
 *                    n_j turned to i's side by phi_ij = -1 across phases (+1 within):
 *                      G_i = sum_j (n_i - phi_ij n_j) (x) grad_i W_ij V_j
 *                      M_i = sum_j (x_j - x_i) (x) grad_i W_ij V_j    (symmetric, = I for a full support)
 *                      kappa_i = -tr(M_i^-1 G_i)
 *                    and where M_i is ill-conditioned Adami's eq. 20 with its |r_ij| (docs/physics.md),
 *                      kappa_i = -d tr(G_i) / tr(M_i)
 *                              = -d sum_j (n_i - phi n_j).grad_i W_ij V_j / sum_j |r_ij| |grad_i W_ij| V_j
 *   force/volume     F_i = -sigma kappa_i grad c_i,  acceleration F_i / rho_i          (9)
 *
 * Two departures from the letter of Adami's formulas, both measured on static particle
 * sets (rings of particles around a circle, R/dx = 24, WC4, h/dx = 1.5; see
 * tests/unit/st_curvature.c):
 *   - Eq. 20's scalar normalisation tr(M)/d is exact only where the neighbours with a
 *     normal fill the kernel isotropically. They lie in a band of half-width ~2 dx about
 *     the interface, narrower than the support (3.3 dx), so eq. 20 overestimates the
 *     curvature: +7 % in the integrated force at density ratio 1. The full matrix M_i^-1
 *     makes the estimate exact for a linear normal field on any neighbourhood (0.6 %);
 *     eq. 20 is kept as the fallback where M_i is near singular.
 *   - The threshold is applied to the density-independent colour gradient |grad c|_geo
 *     (c~ = 1/2 for every mixed pair), not to grad c itself. At density ratio 1000 the
 *     light phase's grad c is 1000 times smaller, so the literal threshold strips its
 *     normals; the heavy phase then sees a one-sided band and its curvature comes out
 *     35 % too large. Its direction is as good as the heavy side's, and its force stays
 *     rho-weighted by (11), (12), so nothing else changes.
 *
 * Signs. grad c_i points from i's phase into the other one, so each phase's normal
 * points out of that phase and the two normals of an interface are opposite; phi_ij
 * turns n_j into the normal of i's side before differencing. kappa is then the
 * divergence of i's outward normal: +1/R on the inside of a circle of radius R,
 * -1/R on its outside. With (9) as printed the drop would expand; the force that
 * contracts it and puts sigma/R (2D), 2 sigma/R (3D) more pressure inside is
 * F = -sigma kappa grad c (Brackbill's kappa = -div n), which is what we add.
 *
 * grad_i W_ij is the mean of the gradients with H_i and H_j, as in the SPH force,
 * so a pair's two contributions use the same kernel gradient. V = m / rho holds for
 * both methods (MFM: V = 1/omega, rho = m omega); a wall particle's is 1/omega too
 * (walls_volume), its rho being the EOS's at its extrapolated pressure.
 *
 * More than two phases: each pair term of the colour gradient is also summed with
 * its pair's sigma_ab (sgradc), and the force is -kappa * sgradc; for two phases this
 * is exactly -sigma kappa grad c, and away from triple lines each interface gets its
 * own sigma. Momentum: the CSF force is not pairwise antisymmetric, so the model
 * conserves momentum only to its discretisation error. */
#ifndef MFMSPH_SURFTEN_H
#define MFMSPH_SURFTEN_H

#include <math.h>
#include "common.h"
#include "kernel.h"
#include "pair.h"
#include "particles.h"
#include "runparams.h"
#include "surface_tension/surften_params.h"
#include "timestep.h"
#include "walls.h"

#define SURFTEN_HAS_GRADIENT_LOOP 1
/* A particle has a normal where the density-independent colour gradient exceeds this
 * many 1/h (h = H/gamma_K): below it the gradient comes from a few neighbours at the
 * kernel's edge and its direction is noise. */
#define SURFTEN_NORMAL_THRESHOLD 0.01
/* M_i counts as ill-conditioned, and eq. 20's scalar normalisation is used, where
 * det(M) / (tr(M)/d)^d (1 for an isotropic neighbourhood, 0 for a singular one) is below this. */
#define SURFTEN_MATRIX_MIN_ISOTROPY 0.05

/* The module's data per particle. */
struct surften_part {
    double gradc[3];     /* colour gradient grad c, eq. (11) [1/length] */
    double sgradc[3];    /* the same sum with each pair term times its sigma_ab [force/length^2 in 2D] */
    double gradc_geo[3]; /* (11) with c~ = 1/2 for every mixed pair: the threshold's measure [1/length] */
    double normal[3];    /* unit interface normal, out of the particle's phase; 0 without a normal */
    double G[DIM][DIM];  /* curvature sums G_ab = sum_j (n_i - phi n_j)_a (grad_i W_ij)_b V_j [1/length] */
    double M[DIM][DIM];  /* reproducing matrix M_ab = sum_j (x_j - x_i)_a (grad_i W_ij)_b V_j [-] */
    double kappa;        /* curvature, positive on the convex side [1/length]; 0 without a normal */
    int has_normal;      /* 1 if the colour gradient passed the threshold */
};

#define SURFTEN_PART_SIZE sizeof(struct surften_part)

/* The module's block of particle i. */
static inline struct surften_part *surften_part(struct particles *P, size_t i)
{
    return (struct surften_part *)P->surften + i;
}

/* Read-only view of the block of particle i. */
static inline const struct surften_part *surften_part_c(const struct particles *P, size_t i)
{
    return (const struct surften_part *)P->surften + i;
}

/* ------------------------------------------------------------- gradient loop */

/* Zero the colour-gradient sums of i. */
static inline void surften_init_gradient(struct particles *P, const struct run_params *rp,
                                         const struct surften_params *st, size_t i)
{
    (void)rp, (void)st;
    struct surften_part *s = surften_part(P, i);
    for (int k = 0; k < 3; k++) s->gradc[k] = s->sgradc[k] = s->gradc_geo[k] = 0.0;
}

/* 1 where pair (i, j) has colour-gradient terms: only pairs of different phases do. */
static inline int surften_gradient_pair_has_terms(const struct particles *P, size_t i, size_t j)
{
    return P->phase[i] != P->phase[j];
}

/* Colour-gradient terms (11) of pair (i, j) (nothing where surften_gradient_pair_has_terms is 0). */
static inline void surften_gradient_pair(struct particles *P, const struct run_params *rp,
                                         const struct surften_params *st, size_t i, size_t j,
                                         const struct pair_geom *g, int both)
{
    (void)rp;
    if (!surften_gradient_pair_has_terms(P, i, j)) return;
    const int a = P->phase[i], b = P->phase[j];
    const double Vi = walls_volume(P, i), Vj = walls_volume(P, j);
    /* grad_i W_ij = gbar (x_i - x_j) */
    const double gbar = 0.5 * (g->dWi + g->dWj) * g->r_inv;
    /* (V_i^2 + V_j^2) grad_i W_ij per unit dx; the 1/V and c~ factors differ for i and j */
    const double vv = (Vi * Vi + Vj * Vj) * gbar;
    const double rsum_inv = 1.0 / (P->rho[i] + P->rho[j]);
    const double sigma = st->sigma[a][b];
    struct surften_part *si = surften_part(P, i);
    const double gi = vv / Vi;                 /* the term without c~ */
    const double fi = gi * P->rho[i] * rsum_inv; /* c~_ij = rho_i / (rho_i + rho_j) */
    for (int k = 0; k < DIM; k++) {
        si->gradc[k] += fi * g->dx[k];
        si->sgradc[k] += sigma * fi * g->dx[k];
        si->gradc_geo[k] += 0.5 * gi * g->dx[k];
    }
    if (both) {
        struct surften_part *sj = surften_part(P, j);
        const double gj = vv / Vj;
        const double fj = gj * P->rho[j] * rsum_inv; /* c~_ji, and grad_j W_ji = -grad_i W_ij */
        for (int k = 0; k < DIM; k++) {
            sj->gradc[k] -= fj * g->dx[k];
            sj->sgradc[k] -= sigma * fj * g->dx[k];
            sj->gradc_geo[k] -= 0.5 * gj * g->dx[k];
        }
    }
}

/* The normal of i where its colour gradient is significant. */
static inline void surften_end_gradient(struct particles *P, const struct run_params *rp,
                                        const struct surften_params *st, size_t i)
{
    (void)rp, (void)st;
    struct surften_part *s = surften_part(P, i);
    const double h = P->H[i] / kernel_gamma(KERNEL_FUNCTION, DIM);
    const double mag = sqrt(vec_dot(s->gradc, s->gradc));
    s->has_normal = sqrt(vec_dot(s->gradc_geo, s->gradc_geo)) * h > SURFTEN_NORMAL_THRESHOLD && mag > 0.0;
    for (int k = 0; k < 3; k++) s->normal[k] = s->has_normal ? s->gradc[k] / mag : 0.0;
}

/* ------------------------------------------------------------- force loop */

/* Zero the curvature sums of i. */
static inline void surften_init_force(struct particles *P, const struct run_params *rp,
                                      const struct surften_params *st, size_t i)
{
    (void)rp, (void)st;
    struct surften_part *s = surften_part(P, i);
    for (int a = 0; a < DIM; a++)
        for (int b = 0; b < DIM; b++) s->G[a][b] = s->M[a][b] = 0.0;
}

/* 1 where pair (i, j) has curvature terms: both particles have a normal. */
static inline int surften_force_pair_has_terms(const struct particles *P, size_t i, size_t j)
{
    return surften_part_c(P, i)->has_normal && surften_part_c(P, j)->has_normal;
}

/* Curvature sums of pair (i, j) (nothing where surften_force_pair_has_terms is 0). */
static inline void surften_force_pair(struct particles *P, const struct run_params *rp,
                                      const struct surften_params *st, size_t i, size_t j,
                                      const struct pair_geom *g, int both)
{
    (void)rp, (void)st;
    if (!surften_force_pair_has_terms(P, i, j)) return;
    struct surften_part *si = surften_part(P, i), *sj = surften_part(P, j);
    const double phi = P->phase[i] == P->phase[j] ? 1.0 : -1.0;
    /* grad_i W_ij = gbar (x_i - x_j), gbar < 0 */
    const double gbar = 0.5 * (g->dWi + g->dWj) * g->r_inv;
    const double Vi = walls_volume(P, i), Vj = walls_volume(P, j);
    double dn[DIM]; /* n_i - phi n_j */
    for (int a = 0; a < DIM; a++) dn[a] = si->normal[a] - phi * sj->normal[a];
    for (int a = 0; a < DIM; a++)
        for (int b = 0; b < DIM; b++) {
            /* (n_i - phi n_j)_a (grad_i W)_b and (x_j - x_i)_a (grad_i W)_b per unit V */
            const double gab = dn[a] * gbar * g->dx[b];
            const double mab = -g->dx[a] * gbar * g->dx[b];
            si->G[a][b] += gab * Vj;
            si->M[a][b] += mab * Vj;
            if (both) {
                /* j's terms: (n_j - phi n_i) = -phi dn, grad_j W_ji = -grad_i W_ij, x_i - x_j = dx */
                sj->G[a][b] += phi * gab * Vi;
                sj->M[a][b] += mab * Vi;
            }
        }
}

/* -tr(M^-1 G) for a symmetric DIM x DIM M; returns 0 where M is too far from isotropic. */
static inline int surften_matrix_divergence(const double M[DIM][DIM], const double G[DIM][DIM], double *div)
{
#if DIM == 2
    const double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    const double tr = M[0][0] + M[1][1];
    if (!(det > SURFTEN_MATRIX_MIN_ISOTROPY * 0.25 * tr * tr)) return 0;
    /* tr(M^-1 G) with M^-1 = [[M11, -M01], [-M10, M00]] / det */
    *div = -(M[1][1] * G[0][0] - M[0][1] * G[1][0] - M[1][0] * G[0][1] + M[0][0] * G[1][1]) / det;
    return 1;
#else
    /* cofactors C_ab; M^-1 = C^T / det, and C is symmetric for symmetric M */
    double C[3][3];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            const int a1 = (a + 1) % 3, a2 = (a + 2) % 3, b1 = (b + 1) % 3, b2 = (b + 2) % 3;
            C[a][b] = M[a1][b1] * M[a2][b2] - M[a1][b2] * M[a2][b1];
        }
    const double det = M[0][0] * C[0][0] + M[0][1] * C[0][1] + M[0][2] * C[0][2];
    const double tr = M[0][0] + M[1][1] + M[2][2];
    if (!(det > SURFTEN_MATRIX_MIN_ISOTROPY * tr * tr * tr / 27.0)) return 0;
    double t = 0.0; /* tr(M^-1 G) = sum_ab (M^-1)_ba G_ab = sum_ab C_ab G_ab / det */
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) t += C[a][b] * G[a][b];
    *div = -t / det;
    return 1;
#endif
}

/* Curvature of i and its surface-tension acceleration -kappa sgradc / rho. */
static inline void surften_end_force(struct particles *P, const struct run_params *rp,
                                     const struct surften_params *st, size_t i)
{
    (void)rp, (void)st;
    struct surften_part *s = surften_part(P, i);
    s->kappa = 0.0;
    if (!s->has_normal) return;
    double trG = 0.0, trM = 0.0;
    for (int a = 0; a < DIM; a++) {
        trG += s->G[a][a];
        trM += s->M[a][a];
    }
    if (!(trM > 0.0)) return; /* no neighbour with a normal */
    if (!surften_matrix_divergence(s->M, s->G, &s->kappa)) s->kappa = -DIM * trG / trM; /* eq. 20 */
    const double f = -s->kappa / P->rho[i];
    for (int k = 0; k < DIM; k++) P->acc[i][k] += f * s->sgradc[k];
}

/* ------------------------------------------------------------- time step */

/* Capillary limit dt <= 0.25 sqrt(rhobar h^3 / (2 pi sigma)), h = 1.5 dx as in src/timestep.h. */
static inline double surften_timestep(const struct particles *P, const struct run_params *rp,
                                      const struct surften_params *st, size_t i)
{
    (void)rp;
    const double c = st->dt_coeff[P->phase[i]];
    if (!isfinite(c)) return INFINITY;
    const double h = TIMESTEP_H_OVER_DX * timestep_spacing(P, i);
    return c * h * sqrt(h);
}

#endif
