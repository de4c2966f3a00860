/* Meshless Finite Mass (Hopkins 2015) for the per-phase Tait EOS, paper eqs. (4)-(7):
 *
 *   density   omega_i = sum_j W(x_i - x_j, H_i) (self included), V_i = 1/omega_i,
 *             rho_i = m_i omega_i; masses never change.
 *   gradients E_i = sum_j (x_j - x_i)(x_j - x_i)^T W_ij / omega_i, B_i = E_i^-1,
 *             psi_j(x_i) = B_i (x_j - x_i) W_ij / omega_i,
 *             (grad f)_i = sum_j (f_j - f_i) psi_j(x_i)       exact for linear f
 *             for f = p and each velocity component (never rho: across a liquid-gas
 *             face rho jumps x1000 while p is continuous).
 *   faces     A_ij = V_i psi_j(x_i) - V_j psi_i(x_j) = -(V_i^2 W_i B_i + V_j^2 W_j B_j)(x_i - x_j),
 *             exactly antisymmetric, pointing from i towards j.
 *   fluxes    p and u reconstructed to the face x_i + H_i/(H_i + H_j)(x_j - x_i) with
 *             limited gradients (mfm_limiter.h); each side's face density and sound speed
 *             from its own phase's EOS at its own face pressure (the impedance rho c by its
 *             series about the particle's state, exact rho(p) beyond: mfm_impedance_near);
 *             velocities rotated to the normal n = A/|A| (the tangential ones are carried
 *             by the zero-mass-flux contact and drop out); HLLC for the Tait EOS with each
 *             side's own sound speed (mfm_riemann.h), taken in the contact's frame: zero
 *             mass flux, momentum flux p* n (+ viscous stress).
 *             m_i du_i/dt = -sum_j (p* A_ij - tau_ij A_ij).
 *
 * Condition-number guard. E_i is ill-conditioned when i's neighbours are nearly
 * collinear (coplanar in 3D). When cond(E_i) = |E_i| |E_i^-1| / DIM > MFM_COND_MAX, i's
 * half of each of its faces becomes the SPH one: V_i psi_j(x_i) -> V_i V_j grad_i W(H_i),
 * the kernel-gradient partition that needs no matrix (sum_j V_j (x_j - x_i) grad_i W = I
 * in the continuum limit, the same identity psi satisfies exactly). Then
 *     A_ij = -V_i^2 W_i B_i dx + V_i V_j (dW_i/dr) dx / r  (i's half, here the SPH one)
 *            -V_j^2 W_j B_j dx + ...                       (j's half, as j's own guard says)
 * with dx = x_i - x_j. Each half is antisymmetric under i <-> j on its own, so the mix is
 * too, and momentum stays conserved. Such a particle's gradients are zero (first order).
 * The switch is branch-free: B_i = 0 and sph_i = 1 select the SPH half.
 *
 * Fallback chain of a face flux:
 *   1. second order: reconstructed, limited face states;
 *   2. first order: the particle states, when a reconstructed pressure is below its
 *      phase's tension limit p0 - B or a face state is not finite (counted in
 *      mfm_first_order_faces);
 *   3. the tension-limit flux p* = max(p0 - B) of the two phases, when a particle itself is
 *      at its tension limit (p - p0 + B rounds to 0 for a nearly empty particle; counted in
 *      mfm_cavity_faces). HLLC itself floors p* there too (a cavity holds no tension), so
 *      finite particle states always give a finite flux;
 *   4. otherwise (a particle state itself is not finite) mfm_report_failure prints both
 *      particle IDs, their states, the face states and the step to stderr, and the pair's
 *      accelerations become NaN: the engine's finite check then stops the run cleanly
 *      and writes a diagnostic snapshot.
 *
 * Viscosity (VISCOSITY): Newtonian stress with zero bulk viscosity,
 * tau = mu_f (G + G^T - 2/3 tr(G) I), G = (grad u_i + grad u_j)/2 from the unlimited
 * gradients, and mu_f = 2 mu_i mu_j / (mu_i + mu_j). The harmonic mean is what a shear
 * stress continuous across a liquid-gas face asks for (two layers in series), where the
 * arithmetic mean would let the liquid's viscosity leak a factor ~50 into the gas; for one
 * phase it is mu.
 *
 * The time step is the engine's (src/timestep.h), the same as SPH's. */
#ifndef MFMSPH_HYDRO_MFM_H
#define MFMSPH_HYDRO_MFM_H

#include <math.h>
#include "common.h"
#include "eos.h"
#include "hydro/mfm/mfm_diag.h"
#include "hydro/mfm/mfm_face.h"
#include "hydro/mfm/mfm_limiter.h"
#include "hydro/mfm/mfm_matrix.h"
#include "hydro/mfm/mfm_riemann.h"
#include "hydro/mfm/mfm_vec.h"
#include "kernel.h"
#include "pair.h"
#include "pair_batch.h"
#include "particles.h"
#include "runparams.h"
#include "timebins.h"

#define HYDRO_NAME "MFM (Meshless Finite Mass, Hopkins 2015; HLLC for the Tait EOS)"
#define HYDRO_HAS_GRADIENT_LOOP 1
#define HYDRO_DENSITY_BATCHED 1
#define HYDRO_GRADIENT_BATCHED 1
#define HYDRO_FORCE_BATCHED 1

/* cond(E) above which a particle's faces use the SPH half (1 for an isotropic E; a
 * random 2D neighbourhood of ~30 particles gives ~1.1-2). */
#define MFM_COND_MAX 100.0
/* Per-particle limiter overshoot tolerance beta (mfm_limiter.h), every scene alike. */
#define MFM_LIMITER_BETA 2.0
/* Pairwise limiter widening psi (mfm_limiter.h), every scene alike. */
#define MFM_PAIR_PSI 0.5

/* MFM's data per particle: first what the force loop reads, then the limiter factors, whose
 * bytes the gradient loop's scratch shares (the scratch lives from hydro_init_gradient to
 * hydro_end_gradient, which turns it into the factors; the factors from there to the force
 * loop), so that every slot, ghosts included, carries 5 doubles (3D) less. */
struct hydro_part {
    double B[MFM_NSYM];  /* density loop: sum_j dx dx^T W_ij [length^2/length^d]; then B = (E/omega)^-1
                            [1/length^2], 0 under the condition-number guard */
    double V;            /* effective volume 1/omega [length^d] */
    double sph;          /* 1 when the guard gives i the SPH half of its faces, else 0 */
    double m_inv;        /* 1 / mass [1/mass] */
    double Z;            /* acoustic impedance rho c at the particle's state [mass/(length^(d-1) time)] */
    double zeta;         /* (gamma + 1) / (2 gamma (p - p0 + B)): d ln Z / dp on the isentrope [1/pressure] */
    double zeta2;        /* (1 - gamma) / (2 (gamma + 1)): second-order coefficient of Z(p) (mfm_riemann.h) [-] */
    double grad_p[DIM];  /* pressure gradient [pressure/length], unlimited */
    double grad_v[DIM][DIM]; /* grad_v[k][a] = d u_k / d x_a [1/time], unlimited */
    union {
        struct {
            double alpha_p;      /* per-particle limiter factor of grad_p [-] */
            double alpha_v[DIM]; /* per-particle limiter factor of each row of grad_v [-] */
            double cond;         /* condition number of E [-] (a diagnostic: from the density loop
                                    until the gradient loop starts) */
        };
        struct {                      /* the gradient loop's scratch, the lower ends of the ranges
                                         together and the upper ones (mfm_gradient_batch updates each
                                         run with one vector operation) */
            double p_min, v_min[DIM]; /* smallest p and u_k over i and its neighbours */
            double p_max, v_max[DIM]; /* largest */
            double r_face;            /* largest distance from x_i to one of its faces [length] */
        };
    };
};

/* ------------------------------------------------------------- density loop */

static inline void hydro_init_density(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)rp;
    struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
    for (int k = 0; k < MFM_NSYM; k++) hp->B[k] = 0.0;
}

/* Second moments E_i += dx dx^T W(r, H_i) (and E_j with W(r, H_j)). */
static inline void hydro_density_pair(struct particles *P, const struct run_params *rp, size_t i, size_t j,
                                      const struct pair_geom *g, int both)
{
    (void)rp;
    struct hydro_part *hp = P->hydro;
    mfm_sym_add_outer(hp[i].B, g->dx, g->Wi);
    if (both) mfm_sym_add_outer(hp[j].B, g->dx, g->Wj);
}

/* mfm_sym_add_outer(M, d, w) as vectors: the products (w d_a) d_b of the packed entries, four and
 * two at a time in 3D (two and one in 2D), each lane the scalar operations. */
static inline __attribute__((always_inline)) void mfm_sym_add_outer_vec(double M[MFM_NSYM], mfm_v4 d, double w)
{
    const mfm_v4 wd = w * d;
#if DIM == 2
    mfm_v2_store(M, mfm_v2_load(M) + __builtin_shufflevector(wd, wd, 0, 0) * __builtin_shufflevector(d, d, 0, 1));
    M[2] += wd[1] * d[1];
#else
    mfm_v4_store(M, mfm_v4_load(M) + __builtin_shufflevector(wd, wd, 0, 0, 0, 1) *
                                         __builtin_shufflevector(d, d, 0, 1, 2, 1));
    mfm_v2_store(M + 4, mfm_v2_load(M + 4) + __builtin_shufflevector(wd, wd, 1, 2) *
                                                 __builtin_shufflevector(d, d, 2, 2));
#endif
}

/* hydro_density_pair over batch b, in its order. */
static inline void hydro_density_batch(struct particles *P, const struct run_params *rp, const struct pair_batch *b,
                                       int both)
{
    (void)rp;
    struct hydro_part *hp = P->hydro;
    for (int k = 0; k < b->n; k++) {
        const mfm_v4 dx = {b->dx[0][k], b->dx[1][k], pair_batch_dz(b, k), 0.0};
        mfm_sym_add_outer_vec(hp[b->i[k]].B, dx, b->Wi[k]);
        if (both) mfm_sym_add_outer_vec(hp[b->j[k]].B, dx, b->Wj[k]);
    }
}

/* Volume, density, EOS, and B = E^-1 with the condition-number guard. */
static inline void hydro_end_density(struct particles *P, const struct run_params *rp, size_t i)
{
    struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
    const int ph = P->phase[i];
    const struct eos_phase *e = &rp->eos[ph];
    const double omega = P->wsum[i];
    hp->V = 1.0 / omega;
    P->rho[i] = P->mass[i] * omega;
    P->pressure[i] = eos_pressure_from_density(e, P->rho[i]);
    P->csound[i] = eos_soundspeed_from_density(e, P->rho[i]);
    hp->m_inv = 1.0 / P->mass[i];
    /* rho c^2 / gamma = B (rho/rho0)^gamma, from the density: p - p0 + B loses it to round-off
     * for a nearly empty particle */
    const double Pshift = e->B * eos_pow_gamma(e, P->rho[i] / e->rho0);
    hp->Z = P->rho[i] * P->csound[i];
    hp->zeta = (e->gamma + 1.0) / (2.0 * e->gamma * Pshift);
    hp->zeta2 = (1.0 - e->gamma) / (2.0 * (e->gamma + 1.0));
    double E[MFM_NSYM];
    for (int k = 0; k < MFM_NSYM; k++) E[k] = hp->B[k] * hp->V;
    hp->cond = mfm_sym_invert(E, hp->B);
    hp->sph = hp->cond > MFM_COND_MAX ? 1.0 : 0.0;
    if (hp->sph != 0.0)
        for (int k = 0; k < MFM_NSYM; k++) hp->B[k] = 0.0;
}

/* ------------------------------------------------------------- gradient loop */

/* Fraction s = H_i / (H_i + H_j) of the way from x_i to x_j where the face lies; exactly
 * 1/2 for equal H (H / 2H rounds to 1/2), without the division. */
static inline double mfm_face_fraction(double Hi, double Hj) { return Hi == Hj ? 0.5 : Hi / (Hi + Hj); }

static inline void hydro_init_gradient(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)rp;
    struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
    hp->p_min = hp->p_max = P->pressure[i];
    hp->r_face = 0.0;
    for (int k = 0; k < DIM; k++) {
        hp->grad_p[k] = 0.0;
        hp->v_min[k] = hp->v_max[k] = P->vel_pred[i][k];
        for (int a = 0; a < DIM; a++) hp->grad_v[k][a] = 0.0;
    }
}

/* Raw sums sum_j (f_j - f_i)(x_j - x_i) W_ij for p and u, the neighbours' ranges and the
 * face distances; hydro_end_gradient multiplies the sums by B_i / omega_i. */
static inline __attribute__((always_inline)) void hydro_gradient_pair(struct particles *P,
                                                                      const struct run_params *rp, size_t i,
                                                                      size_t j, const struct pair_geom *g, int both)
{
    (void)rp;
    struct hydro_part *hp = P->hydro;
    struct hydro_part *a = &hp[i], *b = &hp[j];
    /* x_j - x_i */
    double d[DIM];
    for (int k = 0; k < DIM; k++) d[k] = -g->dx[k];
    /* (f_j - f_i)(x_j - x_i) is also (f_i - f_j)(x_i - x_j): one product serves both */
    const double dp = P->pressure[j] - P->pressure[i];
    double dv[DIM];
    for (int k = 0; k < DIM; k++) dv[k] = P->vel_pred[j][k] - P->vel_pred[i][k];
    /* distances from x_i and from x_j to the face */
    const double s = mfm_face_fraction(P->H[i], P->H[j]);
    a->r_face = mfm_max(a->r_face, s * g->r);
    a->p_min = mfm_min(a->p_min, P->pressure[j]);
    a->p_max = mfm_max(a->p_max, P->pressure[j]);
    for (int k = 0; k < DIM; k++) {
        const double tp = dp * d[k];
        a->grad_p[k] += g->Wi * tp;
        a->v_min[k] = mfm_min(a->v_min[k], P->vel_pred[j][k]);
        a->v_max[k] = mfm_max(a->v_max[k], P->vel_pred[j][k]);
        for (int c = 0; c < DIM; c++) a->grad_v[k][c] += g->Wi * dv[k] * d[c];
    }
    if (!both) return;
    b->r_face = mfm_max(b->r_face, (1.0 - s) * g->r);
    b->p_min = mfm_min(b->p_min, P->pressure[i]);
    b->p_max = mfm_max(b->p_max, P->pressure[i]);
    for (int k = 0; k < DIM; k++) {
        b->grad_p[k] += g->Wj * dp * d[k];
        b->v_min[k] = mfm_min(b->v_min[k], P->vel_pred[i][k]);
        b->v_max[k] = mfm_max(b->v_max[k], P->vel_pred[i][k]);
        for (int c = 0; c < DIM; c++) b->grad_v[k][c] += g->Wj * dv[k] * d[c];
    }
}

/* The sums of every pair of batch b (its geometry done: pair_batch_geom), added to the
 * particles exactly as hydro_gradient_pair adds them, pair by pair in the batch's order
 * (mfm_batch.c). */
void mfm_gradient_batch(struct particles *P, const struct run_params *rp, const struct pair_batch *b, int both);

/* (p, u) of every slot packed for mfm_gradient_batch, before each gradient loop (mfm_batch.c). */
void mfm_gradient_prepare(const struct particles *P);

static inline void hydro_gradient_prepare(const struct particles *P, const struct run_params *rp)
{
    (void)rp;
    mfm_gradient_prepare(P);
}

static inline void hydro_gradient_batch(struct particles *P, const struct run_params *rp, const struct pair_batch *b,
                                        int both)
{
    mfm_gradient_batch(P, rp, b, both);
}

/* |x| of a DIM vector. */
static inline double mfm_norm(const double x[DIM])
{
    double s = 0.0;
    for (int k = 0; k < DIM; k++) s += x[k] * x[k];
    return sqrt(s);
}

/* Gradients grad f = (B_i / omega_i) sum (f_j - f_i)(x_j - x_i) W_ij and their limiter factors. */
static inline void hydro_end_gradient(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)rp;
    struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
    /* the ranges first: the factors take their bytes */
    const double p_min = hp->p_min, p_max = hp->p_max, r_face = hp->r_face;
    double v_min[DIM], v_max[DIM], alpha_v[DIM];
    for (int k = 0; k < DIM; k++) {
        v_min[k] = hp->v_min[k];
        v_max[k] = hp->v_max[k];
    }
    double raw[3] = {0.0, 0.0, 0.0}, out[DIM];
    for (int k = 0; k < DIM; k++) raw[k] = hp->grad_p[k] * hp->V;
    mfm_sym_mult(hp->B, raw, out);
    for (int k = 0; k < DIM; k++) hp->grad_p[k] = out[k];
    const double alpha_p = mfm_limiter_factor(P->pressure[i], p_min, p_max, mfm_norm(hp->grad_p) * r_face,
                                              MFM_LIMITER_BETA);
    for (int k = 0; k < DIM; k++) {
        for (int c = 0; c < DIM; c++) raw[c] = hp->grad_v[k][c] * hp->V;
        mfm_sym_mult(hp->B, raw, hp->grad_v[k]);
        alpha_v[k] = mfm_limiter_factor(P->vel_pred[i][k], v_min[k], v_max[k], mfm_norm(hp->grad_v[k]) * r_face,
                                        MFM_LIMITER_BETA);
    }
    hp->alpha_p = alpha_p;
    for (int k = 0; k < DIM; k++) hp->alpha_v[k] = alpha_v[k];
    hp->cond = NAN; /* its bytes held the scratch: no longer the density loop's value */
}

/* ------------------------------------------------------------- force loop */

/* One particle as its faces see it: the fields of particles and hydro_part that the force
 * reads, gathered in one place (MFM's batched flux pass keeps them one array per field). */
struct mfm_side {
    double B[MFM_NSYM];      /* B = E^-1 [1/length^2] (0 under the guard) */
    double V;                /* volume [length^d] */
    double sph;              /* 1 under the condition-number guard, else 0 */
    double H;                /* kernel support radius [length] */
    double p;                /* pressure [pressure] */
    double grad_p[DIM];      /* pressure gradient [pressure/length] */
    double alpha_p;          /* its limiter factor [-] */
    double grad_v[DIM][DIM]; /* velocity gradient [1/time] */
    double alpha_v[DIM];     /* its limiter factors [-] */
    double v[DIM];           /* predicted velocity [length/time] */
    double Z, zeta, zeta2;   /* impedance and its series coefficients (hydro_part) */
};

/* Side of particle i of P, read field by field as array elements (the form in which the
 * batched force, mfm_batch.c, turns the reads into vector loads of several pairs at once). */
static inline void mfm_side_load(const struct particles *P, size_t i, struct mfm_side *s)
{
    const struct hydro_part *hp = P->hydro;
    for (int c = 0; c < MFM_NSYM; c++) s->B[c] = hp[i].B[c];
    s->V = hp[i].V;
    s->sph = hp[i].sph;
    s->H = P->H[i];
    s->p = P->pressure[i];
    for (int d = 0; d < DIM; d++) {
        s->grad_p[d] = hp[i].grad_p[d];
        for (int c = 0; c < DIM; c++) s->grad_v[d][c] = hp[i].grad_v[d][c];
        s->alpha_v[d] = hp[i].alpha_v[d];
        s->v[d] = P->vel_pred[i][d];
    }
    s->alpha_p = hp[i].alpha_p;
    s->Z = hp[i].Z;
    s->zeta = hp[i].zeta;
    s->zeta2 = hp[i].zeta2;
}

/* Effective face A_ij between sides a = i and b = j (pointing from i to j), with the SPH
 * half of any guarded side; dx = g->dx = x_i - x_j. */
static inline void mfm_side_face_area(const struct mfm_side *a, const struct mfm_side *b, const struct pair_geom *g,
                                      double A[DIM])
{
    double Bi[DIM], Bj[DIM];
    mfm_sym_mult(a->B, g->dx, Bi);
    mfm_sym_mult(b->B, g->dx, Bj);
    const double ci = a->V * a->V * g->Wi, cj = b->V * b->V * g->Wj;
    const double cs = a->V * b->V * g->r_inv * (a->sph * g->dWi + b->sph * g->dWj);
    for (int k = 0; k < DIM; k++) A[k] = cs * g->dx[k] - (ci * Bi[k] + cj * Bj[k]);
}

/* Effective face A_ij of pair (i, j) of P. */
static inline void mfm_face_area(const struct particles *P, size_t i, size_t j, const struct pair_geom *g,
                                 double A[DIM])
{
    struct mfm_side a, b;
    mfm_side_load(P, i, &a);
    mfm_side_load(P, j, &b);
    mfm_side_face_area(&a, &b, g, A);
}

/* Nothing to prepare: the batched force reads the particles' own records. */
static inline void hydro_force_prepare(const struct particles *P, const struct run_params *rp)
{
    (void)P, (void)rp;
}

static inline void hydro_init_force(struct particles *P, const struct run_params *rp, size_t i)
{
    if (i == 0) { /* once per force loop (one thread; the pair loop starts after all of them) */
        mfm_step++;
        mfm_face_tables(rp);
    }
    P->acc[i][0] = P->acc[i][1] = P->acc[i][2] = 0.0;
}

/* Velocity of side h along the face vector A, and its reconstruction by displacement
 * d with the limited gradient, both times |A|: *w = A.v, *w_rec = A.(v + alpha grad_v d). */
static inline void mfm_face_velocity(const struct mfm_side *h, const double A[DIM], const double d[DIM], double *w,
                                     double *w_rec)
{
    double u = 0.0, du = 0.0;
    for (int c = 0; c < DIM; c++) {
        double g = 0.0;
        for (int e = 0; e < DIM; e++) g += h->grad_v[c][e] * d[e];
        u += A[c] * h->v[c];
        du += A[c] * h->alpha_v[c] * g;
    }
    *w = u;
    *w_rec = u + du;
}

#ifdef VISCOSITY
/* Newtonian stress through face A added to F: mu (G + G^T - 2/3 tr(G) I) A for the velocity
 * gradient G on the face and viscosity mu. */
static inline void mfm_stress_force(const double G[DIM][DIM], double trace, double mu, const double A[DIM],
                                    double F[DIM])
{
    for (int k = 0; k < DIM; k++) {
        double t = -2.0 / 3.0 * trace * A[k];
        for (int c = 0; c < DIM; c++) t += (G[k][c] + G[c][k]) * A[c];
        F[k] += mu * t;
    }
}

/* Viscous force tau A_ij of pair (i, j) added to F: the face-averaged velocity gradient and
 * the face viscosity mu_f (2 mu_i mu_j / (mu_i + mu_j)). */
static inline void mfm_viscous_force(const struct mfm_side *a, const struct mfm_side *b, double mu_f,
                                     const double A[DIM], double F[DIM])
{
    double G[DIM][DIM], trace = 0.0;
    for (int k = 0; k < DIM; k++) {
        for (int c = 0; c < DIM; c++) G[k][c] = 0.5 * (a->grad_v[k][c] + b->grad_v[k][c]);
        trace += G[k][k];
    }
    mfm_stress_force(G, trace, mu_f, A, F);
}
#endif

/* Face states between sides a = i and b = j through the face A (|A| = 1 / A_inv): the
 * limited, reconstructed pressures *pL, *pR and normal velocities *uL, *uR, and the
 * particles' own normal velocities *ui, *uj. */
static inline void mfm_face_states(const struct mfm_side *a, const struct mfm_side *b, const struct pair_geom *g,
                                   const double A[DIM], double A_inv, double *pL, double *pR, double *uL, double *uR,
                                   double *ui, double *uj)
{
    /* face at x_i + s (x_j - x_i): displacements from x_i and from x_j */
    const double s = mfm_face_fraction(a->H, b->H);
    double di[DIM], dj[DIM];
    for (int k = 0; k < DIM; k++) {
        di[k] = -s * g->dx[k];
        dj[k] = (1.0 - s) * g->dx[k];
    }
    /* pressures: first order (the particles'), then limited reconstruction and the pairwise limiter */
    const double pi = a->p, pj = b->p;
    double gpi = 0.0, gpj = 0.0;
    for (int k = 0; k < DIM; k++) {
        gpi += a->grad_p[k] * di[k];
        gpj += b->grad_p[k] * dj[k];
    }
    mfm_pair_limit(pi + a->alpha_p * gpi, pj + b->alpha_p * gpj, pi, pj, s, MFM_PAIR_PSI, pL, pR);
    /* normal velocities (n = A/|A|): the limiters work on A.u, which scales with |A| */
    double wi, wj, wL, wR;
    mfm_face_velocity(a, A, di, &wi, &wL);
    mfm_face_velocity(b, A, dj, &wj, &wR);
    *ui = wi * A_inv;
    *uj = wj * A_inv;
    mfm_pair_limit(wL, wR, wi, wj, s, MFM_PAIR_PSI, uL, uR);
    *uL *= A_inv;
    *uR *= A_inv;
}

/* Force F on i of pair (i, j) (j feels -F): the HLLC flux through A_ij in the contact's frame,
 * with the whole fallback chain, and the viscous stress. Returns 0 (F untouched) where the
 * pair has no face, 1 otherwise. */
static inline __attribute__((always_inline)) int mfm_pair_force(const struct particles *P,
                                                                const struct run_params *rp, size_t i, size_t j,
                                                                const struct pair_geom *g, double F[DIM])
{
    struct mfm_side a, b;
    mfm_side_load(P, i, &a);
    mfm_side_load(P, j, &b);
    double A[DIM];
    mfm_side_face_area(&a, &b, g, A);
    double A2 = 0.0;
    for (int k = 0; k < DIM; k++) A2 += A[k] * A[k];
    if (!(A2 > 0.0)) return 0; /* both kernels vanish at this distance: no face */
    const double A_inv = 1.0 / sqrt(A2);
    const double pi = a.p, pj = b.p;
    double pL, pR, uL, uR, ui, uj;
    mfm_face_states(&a, &b, g, A, A_inv, &pL, &pR, &uL, &uR, &ui, &uj);
    /* HLLC, each side with its own phase's impedance at its face pressure */
    const struct eos_phase *ei = &rp->eos[P->phase[i]], *ej = &rp->eos[P->phase[j]];
    const double ZL = mfm_impedance_near(ei, pL, pi, a.Z, a.zeta, a.zeta2);
    const double ZR = mfm_impedance_near(ej, pR, pj, b.Z, b.zeta, b.zeta2);
    double s_star;
    double ps = mfm_hllc_tait_z(ei, pL, uL, ZL, ej, pR, uR, ZR, &s_star);
    if (!isfinite(ps)) { /* unphysical reconstruction: first order */
        mfm_count_first_order();
        ps = mfm_hllc_tait_z(ei, pi, ui, a.Z, ej, pj, uj, b.Z, &s_star);
        if (!isfinite(ps)) {
            if (isfinite(pi + pj + ui + uj)) { /* a particle at its tension limit: the face holds no tension */
                mfm_count_cavity();
                ps = mfm_max(mfm_tension_limit(ei), mfm_tension_limit(ej));
            } else {
                const double rec[4] = {pL, uL, pR, uR}, first[4] = {pi, ui, pj, uj};
                mfm_report_failure(P, i, j, rec, first);
                ps = NAN;
            }
        }
    }
    /* force on i: -p* A (the contact frame carries no mass, so no advective part) */
    for (int k = 0; k < DIM; k++) F[k] = -ps * A[k];
#ifdef VISCOSITY
    mfm_viscous_force(&a, &b, mfm_mu_face[P->phase[i]][P->phase[j]], A, F);
#endif
    return 1;
}

/* The HLLC flux of pair (i, j) through A_ij, in the contact's frame, and the viscous stress. */
static inline __attribute__((always_inline)) void hydro_force_pair(struct particles *P, const struct run_params *rp,
                                                                   size_t i, size_t j, const struct pair_geom *g,
                                                                   int both)
{
    const struct hydro_part *hp = P->hydro;
    double F[DIM];
    if (!mfm_pair_force(P, rp, i, j, g, F)) return;
    double *const ai = pair_acc(P, i, j);
    for (int k = 0; k < DIM; k++) ai[k] += F[k] * hp[i].m_inv;
    if (both) {
        double *const aj = pair_acc(P, j, i);
        for (int k = 0; k < DIM; k++) aj[k] -= F[k] * hp[j].m_inv;
    }
}

/* The force of every pair of batch b (mfm_batch.c): F on i over i's mass in b->term[0..DIM-1],
 * over j's mass in b->term[DIM..2 DIM-1], and in b->flag 0 (no face), 1 (done) or 2 (a rare
 * path: apply recomputes the pair in full). */
void mfm_force_batch(const struct particles *P, const struct run_params *rp, struct pair_batch *b);

static inline void hydro_force_batch(struct particles *P, const struct run_params *rp, struct pair_batch *b)
{
    mfm_force_batch(P, rp, b);
}

/* Add pair k of batch b (geometry g) to the accelerations: exactly hydro_force_pair's sums. */
static inline __attribute__((always_inline)) void hydro_force_apply(struct particles *P, const struct run_params *rp,
                                                                    const struct pair_batch *b, int k,
                                                                    const struct pair_geom *g, int both)
{
    if (b->flag[k] == 0) return;
    const struct hydro_part *hp = P->hydro;
    const size_t i = b->i[k], j = b->j[k];
    double ai_F[DIM], aj_F[DIM]; /* F / m_i and F / m_j */
    if (b->flag[k] == 2) {
        double F[DIM];
        if (!mfm_pair_force(P, rp, i, j, g, F)) return;
        for (int c = 0; c < DIM; c++) {
            ai_F[c] = F[c] * hp[i].m_inv;
            aj_F[c] = F[c] * hp[j].m_inv;
        }
    } else {
        for (int c = 0; c < DIM; c++) {
            ai_F[c] = b->term[c][k];
            aj_F[c] = b->term[DIM + c][k];
        }
    }
    double *const ai = pair_acc(P, i, j);
#if DIM == 2
    /* x and y of an acceleration as one vector: the same addition a lane, half the instructions */
    mfm_v2_store(ai, mfm_v2_load(ai) + (mfm_v2){ai_F[0], ai_F[1]});
    if (both) {
        double *const aj = pair_acc(P, j, i);
        mfm_v2_store(aj, mfm_v2_load(aj) - (mfm_v2){aj_F[0], aj_F[1]});
    }
#else
    for (int c = 0; c < DIM; c++) ai[c] += ai_F[c];
    if (both) {
        double *const aj = pair_acc(P, j, i);
        for (int c = 0; c < DIM; c++) aj[c] -= aj_F[c];
    }
#endif
}

static inline void hydro_end_force(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)P, (void)rp, (void)i;
}

/* Particles move with the fluid. */
static inline double hydro_drift_velocity(const struct particles *P, size_t i, int k, double dt)
{
    (void)dt;
    return P->vel[i][k];
}

#endif
