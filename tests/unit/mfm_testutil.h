/* Helpers for the MFM unit tests: hand-built particle sets and brute-force all-pairs
 * versions of the engine's three loops (no periodic images, every pair once with both = 1),
 * so that a test can call the method's inline pair functions on a few hundred particles. */
#ifndef MFMSPH_TEST_MFM_UTIL_H
#define MFMSPH_TEST_MFM_UTIL_H

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "common.h"
#include "eos.h"
#include "hydro/hydro.h"
#include "kernel.h"
#include "pair.h"
#include "particles.h"
#include "runparams.h"

/* Deterministic uniform random number in [0, 1) (xorshift64*), independent of libc. */
static inline double test_rand(void)
{
    static uint64_t x = 0x9E3779B97F4A7C15ull;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    return (double)((x * 0x2545F4914F6CDD1Dull) >> 11) * (1.0 / 9007199254740992.0);
}

/* n particles at rest, zeroed, phase 0, with room for the method's block. */
static inline void test_particles(struct particles *P, size_t n)
{
    particles_init(P, sizeof(struct hydro_part), 0);
    particles_reserve(P, n);
    P->n_local = n;
    P->n_ghost = 0;
    for (size_t i = 0; i < n; i++) {
        P->id[i] = i + 1;
        P->phase[i] = 0;
    }
}

/* A run_params with nph phases of the given constants and background pressure p0. */
static inline void test_phases(struct run_params *rp, int nph, const double *rho0, const double *a,
                               const double *gamma, const double *mu, double p0)
{
    memset(rp, 0, sizeof *rp);
    rp->nphases = nph;
    rp->BackgroundPressure = p0;
    for (int k = 0; k < nph; k++) {
        rp->eos[k] = eos_phase_make(rho0[k], a[k], gamma[k], p0);
        rp->nu[k] = mu ? mu[k] / rho0[k] : 0.0;
    }
}

/* Geometry of pair (i, j) as the neighbour loop makes it. */
static inline void test_geom(const struct particles *P, size_t i, size_t j, struct pair_geom *g)
{
    double dx[3];
    for (int k = 0; k < 3; k++) dx[k] = P->pos[i][k] - P->pos[j][k];
    pair_geom_make(P, i, j, dx, dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2], g);
}

/* 1 if the pair is inside the larger support (the neighbour loop's test). */
static inline int test_interacts(const struct particles *P, size_t i, size_t j)
{
    double r2 = 0.0;
    for (int k = 0; k < 3; k++) r2 += (P->pos[i][k] - P->pos[j][k]) * (P->pos[i][k] - P->pos[j][k]);
    const double Hm = P->H[i] > P->H[j] ? P->H[i] : P->H[j];
    return r2 < Hm * Hm;
}

/* Density loop over all pairs, then hydro_end_density. */
static inline void test_density(struct particles *P, const struct run_params *rp)
{
    const size_t n = P->n_local;
    for (size_t i = 0; i < n; i++) {
        double W0, dW0;
        kernel_eval(0.0, 1.0 / P->H[i], &W0, &dW0);
        P->wsum[i] = W0;
        hydro_init_density(P, rp, i);
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (test_interacts(P, i, j)) {
                struct pair_geom g;
                test_geom(P, i, j, &g);
                P->wsum[i] += g.Wi;
                P->wsum[j] += g.Wj;
                hydro_density_pair(P, rp, i, j, &g, 1);
            }
    for (size_t i = 0; i < n; i++) hydro_end_density(P, rp, i);
}

/* Gradient loop over all pairs. */
static inline void test_gradients(struct particles *P, const struct run_params *rp)
{
    const size_t n = P->n_local;
    for (size_t i = 0; i < n; i++) hydro_init_gradient(P, rp, i);
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (test_interacts(P, i, j)) {
                struct pair_geom g;
                test_geom(P, i, j, &g);
                hydro_gradient_pair(P, rp, i, j, &g, 1);
            }
    for (size_t i = 0; i < n; i++) hydro_end_gradient(P, rp, i);
}

/* Force loop over all pairs. */
static inline void test_forces(struct particles *P, const struct run_params *rp)
{
    const size_t n = P->n_local;
    for (size_t i = 0; i < n; i++) hydro_init_force(P, rp, i);
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (test_interacts(P, i, j)) {
                struct pair_geom g;
                test_geom(P, i, j, &g);
                hydro_force_pair(P, rp, i, j, &g, 1);
            }
    for (size_t i = 0; i < n; i++) hydro_end_force(P, rp, i);
}

/* Kernel support for h/dx = 1.5 with the compiled-in kernel at spacing dx. */
static inline double test_support(double dx) { return kernel_gamma(KERNEL_FUNCTION, DIM) * 1.5 * dx; }

/* Cartesian lattice of side m (m^DIM particles) with spacing dx centred on the origin,
 * each position displaced by up to +-jitter dx per coordinate; returns the index of
 * the particle nearest the centre. */
static inline size_t test_lattice(struct particles *P, int m, double dx, double jitter)
{
    const size_t n = DIM == 2 ? (size_t)m * m : (size_t)m * m * m;
    test_particles(P, n);
    size_t k = 0, centre = 0;
    const int mz = DIM == 3 ? m : 1;
    for (int c = 0; c < mz; c++)
        for (int b = 0; b < m; b++)
            for (int a = 0; a < m; a++, k++) {
                const int idx[3] = {a, b, c};
                for (int d = 0; d < 3; d++) {
                    P->pos[k][d] = d < DIM ? (idx[d] - (m - 1) / 2) * dx : 0.0;
                    if (d < DIM) P->pos[k][d] += jitter * dx * (2.0 * test_rand() - 1.0);
                }
                if (a == (m - 1) / 2 && b == (m - 1) / 2 && (DIM == 2 || c == (m - 1) / 2)) centre = k;
                P->H[k] = test_support(dx);
                P->mass[k] = DIM == 2 ? dx * dx : dx * dx * dx;
            }
    return centre;
}

#endif
