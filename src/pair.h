/* What the neighbour loop hands to every per-pair function: the geometry of the
 * pair and both particles' kernel values, computed once per pair. */
#ifndef MFMSPH_PAIR_H
#define MFMSPH_PAIR_H

#include <math.h>
#include "common.h"
#include "kernel.h"
#include "particles.h"

/* One interacting pair (i, j). */
struct pair_geom {
    double dx[3];   /* x_i - x_j [length] */
    double r;       /* |x_i - x_j| */
    double r_inv;   /* 1/r (0 for r = 0) */
    double Wi, dWi; /* W(r, H_i) and dW/dr(r, H_i) (zero beyond H_i) */
    double Wj, dWj; /* W(r, H_j) and dW/dr(r, H_j) */
};

/* Fill g for a pair with separation dx, r2 = |dx|^2, and 1/H of each particle. */
static inline void pair_geom_make_inv(const double dx[3], double r2, double Hi_inv, double Hj_inv,
                                      struct pair_geom *g)
{
    g->dx[0] = dx[0];
    g->dx[1] = dx[1];
    g->dx[2] = dx[2];
    g->r = sqrt(r2);
    g->r_inv = g->r > 0.0 ? 1.0 / g->r : 0.0;
    kernel_eval(g->r, Hi_inv, &g->Wi, &g->dWi);
    if (Hj_inv == Hi_inv) { /* fixed smoothing lengths: one kernel evaluation serves both */
        g->Wj = g->Wi;
        g->dWj = g->dWi;
    } else {
        kernel_eval(g->r, Hj_inv, &g->Wj, &g->dWj);
    }
}

/* Fill g for particles i and j of P (dx and r2 already known). */
static inline void pair_geom_make(const struct particles *P, size_t i, size_t j, const double dx[3], double r2,
                                  struct pair_geom *g)
{
    pair_geom_make_inv(dx, r2, 1.0 / P->H[i], 1.0 / P->H[j], g);
}

#endif
