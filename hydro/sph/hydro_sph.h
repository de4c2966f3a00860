/* Weakly-compressible SPH as in Wicker et al., eqs. (15)-(17):
 *   density      rho_i = m_i sum_j W_ij                          (Hu & Adams 2006)
 *   pressure     F_i = -V_i sum_j V_j (p_i + p_j) grad_i W_ij     (Colagrossi & Landrini 2003)
 *   viscosity    a_i = sum_j 2 (d+2) m_j (nu_i+nu_j)/(rho_i+rho_j)
 *                      (u_ij . r_ij)/(r_ij^2 + 0.01 h_ij^2) grad_i W_ij   (Szewc et al. 2012)
 * with V = m / rho. The paper's "0.01h" regulariser is taken as 0.01 h^2 (dimensions).
 * grad_i W_ij is the mean of the gradients with H_i and H_j, so every pair term is
 * antisymmetric and momentum is conserved to round-off.
 *
 * SPH_DENSITY_WEIGHTED_PRESSURE replaces the pressure force by Adami, Hu & Adams (2010)'s
 *   F_i = -sum_j (V_i^2 + V_j^2) p~_ij grad_i W_ij,   p~_ij = (rho_j p_i + rho_i p_j) / (rho_i + rho_j),
 * the momentum equation their surface tension was derived with. The two agree where
 * neighbours have one density and one volume; across a liquid-gas face p~ is the light
 * side's pressure, which is what balances the rho-weighted colour gradient of (11)-(12).
 * At density ratio 1000 the paper's form misses Lamb's drop period by +18 % at sigma = 10
 * (14400 particles, +23 % at 3600: it does not converge); this one gives -3.4 %, the rest
 * being the lattice's elasticity under p0 (see tests/test_st_droplets.py).
 *
 * SPH_TRANSPORT_VELOCITY (Adami, Hu & Adams 2013) removes that elasticity. With p0 > 0,
 * the force of the uniform part of the pressure, -p0 sum_j (V_i^2 + V_j^2) grad_i W_ij,
 * vanishes on a regular arrangement and pushes the particles back towards one: the
 * particle set is an elastic solid for deformations under a spacing (the oscillating
 * drop at 3600 particles, sigma = 1, T 16 % short). Here the momentum equation takes
 * Adami's form with p - p0 only, and that uniform part moves the particles instead:
 *   du_i/dt = -(1/m_i) sum_j (V_i^2 + V_j^2) (p~_ij - p0) grad_i W_ij + viscosity,
 *   dx_i/dt = u_i + dt/2 b_i,   b_i = -(p0/m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij,
 * so p0 keeps the particles ordered (no tensile clumping) without acting on the flow.
 * Adami's extra stress rho u (u~ - u) is left out: second order in the shift. The shift
 * moves no momentum (the particles carry their velocities); it is recomputed with the
 * forces, so restarts stay exact. Drop period at sigma = 1: +2.5 % (3600 particles).
 * Not a general fix: on the KH jet (N = 64, to 0.1 ms) it is unstable, the kinetic energy
 * growing tenfold (the paper's form: 1.4 % dissipated), so that scene does not use it. */
#ifndef MFMSPH_HYDRO_SPH_H
#define MFMSPH_HYDRO_SPH_H

#include "common.h"
#include "eos.h"
#include "kernel.h"
#include "pair.h"
#include "pair_batch.h"
#include "particles.h"
#include "runparams.h"
#include "timebins.h"

#if defined(SPH_TRANSPORT_VELOCITY)
#define HYDRO_NAME "SPH (weakly compressible, Wicker et al. eqs. 15-17, Adami et al. 2013 transport velocity)"
#elif defined(SPH_DENSITY_WEIGHTED_PRESSURE)
#define HYDRO_NAME "SPH (weakly compressible, Wicker et al. eqs. 15-17, Adami et al. 2010 pressure force)"
#else
#define HYDRO_NAME "SPH (weakly compressible, Wicker et al. eqs. 15-17)"
#endif
#define HYDRO_HAS_GRADIENT_LOOP 0
/* the density pass batched: its kernels vectorised (one a pair where every H is the same), the sums added in order */
#define HYDRO_DENSITY_BATCHED 1
#define HYDRO_GRADIENT_BATCHED 0
#define HYDRO_FORCE_BATCHED 1

/* SPH's data per particle. */
struct hydro_part {
    double V;     /* volume m / rho [length^d], from the density loop */
    double m_inv; /* 1 / m [1/mass] */
#ifdef VISCOSITY
    double visc_eps; /* 0.01 h_i^2, h_i = H_i / gamma_K: eq. (17)'s regulariser where H_j = H_i [length^2] */
#endif
#ifdef SPH_TRANSPORT_VELOCITY
    double shift[3]; /* b_i = -(p0/m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij [length/time^2] */
#endif
};

#ifdef VISCOSITY
/* The regulariser 0.01 h^2 of eq. (17) for h = H / gamma_K. */
static inline double sph_visc_eps(double H)
{
    const double h = H / kernel_gamma(KERNEL_FUNCTION, DIM);
    return 0.01 * h * h;
}
#endif

/* Nothing to add to the engine's kernel sum. */
static inline void hydro_init_density(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)P, (void)rp, (void)i;
}

static inline void hydro_density_pair(struct particles *P, const struct run_params *rp, size_t i, size_t j,
                                      const struct pair_geom *g, int both)
{
    (void)P, (void)rp, (void)i, (void)j, (void)g, (void)both;
}

/* No density terms of SPH's own: the engine adds the kernel sums (src/forces.c). */
static inline void hydro_density_batch(struct particles *P, const struct run_params *rp, const struct pair_batch *b,
                                       int both)
{
    (void)P, (void)rp, (void)b, (void)both;
}

/* rho = m omega (number-density form), then the phase's EOS. */
static inline void hydro_end_density(struct particles *P, const struct run_params *rp, size_t i)
{
    const struct eos_phase *e = &rp->eos[P->phase[i]];
    P->rho[i] = P->mass[i] * P->wsum[i];
    P->pressure[i] = eos_pressure_from_density(e, P->rho[i]);
    P->csound[i] = eos_soundspeed_from_density(e, P->rho[i]);
    /* per particle, so that the force loop divides once per pair, not five times */
    struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
    hp->V = P->mass[i] / P->rho[i];
    hp->m_inv = 1.0 / P->mass[i];
#ifdef VISCOSITY
    hp->visc_eps = sph_visc_eps(P->H[i]);
#endif
}

/* SPH has no gradient loop. */
static inline void hydro_init_gradient(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)P, (void)rp, (void)i;
}

static inline void hydro_gradient_pair(struct particles *P, const struct run_params *rp, size_t i, size_t j,
                                       const struct pair_geom *g, int both)
{
    (void)P, (void)rp, (void)i, (void)j, (void)g, (void)both;
}

/* Nothing to prepare: SPH has no gradient sums of its own. */
static inline void hydro_gradient_prepare(const struct particles *P, const struct run_params *rp)
{
    (void)P, (void)rp;
}

/* No gradient sums of SPH's own (HYDRO_GRADIENT_BATCHED 0: never called). */
static inline void hydro_gradient_batch(struct particles *P, const struct run_params *rp, const struct pair_batch *b,
                                        int both)
{
    (void)P, (void)rp, (void)b, (void)both;
}

static inline void hydro_end_gradient(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)P, (void)rp, (void)i;
}

static inline void hydro_init_force(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)rp;
    P->acc[i][0] = P->acc[i][1] = P->acc[i][2] = 0.0;
#ifdef SPH_TRANSPORT_VELOCITY
    struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
    hp->shift[0] = hp->shift[1] = hp->shift[2] = 0.0;
#endif
}

/* What pair (i, j) adds to both particles' sums, before it is added: the accelerations of
 * i and j per unit dx (ai, aj), and with SPH_TRANSPORT_VELOCITY the shift's factor vv. */
struct sph_pair_terms {
    double ai, aj;       /* accelerations of i and j per unit dx */
#ifdef SPH_TRANSPORT_VELOCITY
    double vv;
#endif
};

/* What the force reads of one particle (a side of a pair), whole doubles in rows of four so
 * that the batched force can turn the records of four particles into columns
 * (hydro/sph/sph_batch.c). */
struct sph_side {
    double V;        /* volume [length^d] */
    double m_inv;    /* 1 / mass [1/mass] */
    double p;        /* pressure [pressure] */
    double rho;      /* density [mass/length^d] */
    double mass;     /* mass [mass] */
    double H;        /* kernel support radius [length] */
    double nu;       /* the phase's kinematic viscosity [length^2/time] */
    double visc_eps; /* eq. (17)'s regulariser where H_j = H_i [length^2] (0 without VISCOSITY) */
    double v[DIM];   /* predicted velocity [length/time] */
    double pad[(4 - (8 + DIM) % 4) % 4];
};

/* Side of particle i of P. */
static inline __attribute__((always_inline)) void sph_side_load(const struct particles *P,
                                                                const struct run_params *rp, size_t i,
                                                                struct sph_side *s)
{
    const struct hydro_part *hp = P->hydro;
    s->V = hp[i].V;
    s->m_inv = hp[i].m_inv;
    s->p = P->pressure[i];
    s->rho = P->rho[i];
    s->mass = P->mass[i];
    s->H = P->H[i];
    s->nu = rp->nu[P->phase[i]];
#ifdef VISCOSITY
    s->visc_eps = hp[i].visc_eps;
#else
    s->visc_eps = 0.0;
#endif
    for (int k = 0; k < DIM; k++) s->v[k] = P->vel_pred[i][k];
    for (size_t k = 0; k < sizeof s->pad / sizeof s->pad[0]; k++) s->pad[k] = 0.0;
}

/* The terms of pair (a, b) = (i, j) with separation dx, r, 1/r and the kernels' dW/dr: eq. (16)'s
 * pressure force (or Adami's form) and eq. (17)'s viscosity, with viscosity sum nu_i + nu_j.
 * Branch-free but for the compiled-in options, so that a batch of pairs runs it lane by lane
 * (hydro/sph/sph_batch.c). */
static inline __attribute__((always_inline)) void sph_pair_terms(const struct run_params *rp,
                                                                 const struct sph_side *a, const struct sph_side *b,
                                                                 const double *dx, double r, double r_inv, double dWi,
                                                                 double dWj, struct sph_pair_terms *t)
{
    (void)rp; /* used only by some of the compiled-in options */
    const double Vi = a->V, Vj = b->V;
    /* grad_i W_ij = gbar * (x_i - x_j): mean of the two kernels' gradients */
    const double gbar = 0.5 * (dWi + dWj) * r_inv;
    /* pressure force on i per unit dx: eq. (16) times -V_i, or Adami's form */
#if defined(SPH_TRANSPORT_VELOCITY) || defined(SPH_DENSITY_WEIGHTED_PRESSURE)
    const double ri = a->rho, rj = b->rho;
    const double vv = (Vi * Vi + Vj * Vj) * gbar;
#ifdef SPH_TRANSPORT_VELOCITY
    const double p0 = rp->BackgroundPressure; /* moves the particles instead (shift) */
    t->vv = vv;
#else
    const double p0 = 0.0;
#endif
    const double fp = -vv * (rj * (a->p - p0) + ri * (b->p - p0)) / (ri + rj);
#else
    const double fp = -Vi * Vj * (a->p + b->p) * gbar;
#endif
    double ai = fp * a->m_inv, aj = fp * b->m_inv;
#ifdef VISCOSITY
    double udotr = 0.0; /* (u_i - u_j) . dx */
    for (int k = 0; k < DIM; k++) udotr += (a->v[k] - b->v[k]) * dx[k];
    /* eq. (17): acceleration of i per unit m_j and dx, h_ij = (H_i + H_j) / (2 gamma_K); for
     * H_j = H_i that is i's own h ((H + H) / 2 = H exactly), whose regulariser is kept */
    const double nu_sum = a->nu + b->nu;
    const double eps = a->H == b->H ? a->visc_eps : sph_visc_eps(0.5 * (a->H + b->H));
    const double visc = 2.0 * (DIM + 2) * nu_sum * udotr * gbar / ((a->rho + b->rho) * (r * r + eps));
    ai += b->mass * visc;
    aj += a->mass * visc;
#else
    (void)r, (void)dx;
#endif
    t->ai = ai;
    t->aj = aj;
}

/* Two doubles as one value (GCC vector extensions), for the 2D sums of sph_pair_add, each operation
 * the scalar one lane by lane; sph_v2_at reads and writes them where they lie (8-byte alignment). Not
 * through memcpy: a byte copy may alias anything, so the particle arrays' pointers were loaded again
 * after every pair's store; a vector of doubles aliases only doubles. */
typedef double sph_v2 __attribute__((vector_size(2 * sizeof(double))));
typedef double sph_v2_at __attribute__((vector_size(2 * sizeof(double)), aligned(sizeof(double))));

static inline __attribute__((always_inline)) void sph_v2_add_to(double *p, sph_v2 v) { *(sph_v2_at *)p += v; }

/* Add pair (i, j)'s terms t to i's sums, and to j's when both. */
static inline __attribute__((always_inline)) void sph_pair_add(struct particles *P, const struct run_params *rp,
                                                               size_t i, size_t j, const struct pair_geom *g,
                                                               const struct sph_pair_terms *t, int both)
{
#ifdef SPH_TRANSPORT_VELOCITY
    struct hydro_part *hp = P->hydro;
    const double p0 = rp->BackgroundPressure;
    for (int k = 0; k < DIM; k++) {
        hp[i].shift[k] -= p0 * t->vv * hp[i].m_inv * g->dx[k];
        if (both) hp[j].shift[k] += p0 * t->vv * hp[j].m_inv * g->dx[k];
    }
#else
    (void)rp;
#endif
    double *const ai = pair_acc(P, i, j);
#if DIM == 2
    /* x and y of an acceleration as one vector: the same multiply and add a lane, half the instructions */
    const sph_v2 d = {g->dx[0], g->dx[1]};
    sph_v2_add_to(ai, t->ai * d);
#else
    for (int k = 0; k < DIM; k++) ai[k] += t->ai * g->dx[k];
#endif
    if (both) {
        double *const aj = pair_acc(P, j, i);
#if DIM == 2
        sph_v2_add_to(aj, -(t->aj * d));
#else
        for (int k = 0; k < DIM; k++) aj[k] -= t->aj * g->dx[k];
#endif
    }
}

/* Pressure (16) and viscous (17) accelerations of pair (i, j). */
static inline void hydro_force_pair(struct particles *P, const struct run_params *rp, size_t i, size_t j,
                                    const struct pair_geom *g, int both)
{
    struct sph_side a, b;
    sph_side_load(P, rp, i, &a);
    sph_side_load(P, rp, j, &b);
    struct sph_pair_terms t;
    sph_pair_terms(rp, &a, &b, g->dx, g->r, g->r_inv, g->dWi, g->dWj, &t);
    sph_pair_add(P, rp, i, j, g, &t, both);
}

/* The sides of all slots (locals and ghosts) packed for sph_force_batch, before each force loop.
 * In hydro/sph/sph_batch.c. */
void sph_force_prepare(const struct particles *P, const struct run_params *rp);

static inline void hydro_force_prepare(const struct particles *P, const struct run_params *rp)
{
    sph_force_prepare(P, rp);
}

/* The terms of every pair of a batch (src/pair_batch.h; geometry done, sides packed by
 * sph_force_prepare since the sides last changed) into its term slots: sph_pair_terms lane
 * by lane, vectorised. In hydro/sph/sph_batch.c. */
void sph_force_batch(const struct particles *P, const struct run_params *rp, struct pair_batch *b);

static inline void hydro_force_batch(struct particles *P, const struct run_params *rp, struct pair_batch *b)
{
    sph_force_batch(P, rp, b);
}

/* Add pair k of batch b (geometry g, terms from sph_force_batch): what hydro_force_pair adds. */
static inline void hydro_force_apply(struct particles *P, const struct run_params *rp, const struct pair_batch *b,
                                     int k, const struct pair_geom *g, int both)
{
    struct sph_pair_terms t;
    t.ai = b->term[0][k];
    t.aj = b->term[1][k];
#ifdef SPH_TRANSPORT_VELOCITY
    t.vv = b->term[2][k];
#endif
    sph_pair_add(P, rp, b->i[k], b->j[k], g, &t, both);
}

static inline void hydro_end_force(struct particles *P, const struct run_params *rp, size_t i)
{
    (void)P, (void)rp, (void)i;
}

/* Velocity component k that particle i drifts with over a step dt: u, or the transport velocity. */
static inline double hydro_drift_velocity(const struct particles *P, size_t i, int k, double dt)
{
#ifdef SPH_TRANSPORT_VELOCITY
    return P->vel[i][k] + 0.5 * dt * ((const struct hydro_part *)P->hydro)[i].shift[k];
#else
    (void)dt;
    return P->vel[i][k];
#endif
}

#endif
