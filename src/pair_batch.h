/* Batches of interacting pairs: the neighbour loop collects the pairs of one cell's cell
 * pairs here (in its visiting order, a new batch where `both` changes), computes their
 * geometry in one pass, and hands the batch to the per-pair physics.
 *
 * Why: the per-pair arithmetic done one pair at a time leaves most of the vector units
 * idle. Laid out as a structure of arrays, the same arithmetic over a batch is a loop the
 * compiler vectorises (4 pairs per instruction with AVX2). Every lane
 * computes exactly the scalar formulas of pair.h and kernel.h in the same order, and the
 * sums into particles are added afterwards pair by pair in the visiting order, so a batch
 * gives the same bits as the pair-at-a-time loop, on any instruction set. */
#ifndef MFMSPH_PAIR_BATCH_H
#define MFMSPH_PAIR_BATCH_H

#include <stddef.h>
#include "common.h"
#include "kernel.h"
#include "pair.h"

/* Pairs per batch (a cell's pairs with itself and its half stencil number ~10^2 in 2D,
 * ~10^3 in 3D; a full batch is handed on and the collection goes on). One batch per cell
 * pair instead left 13 % of the lanes padding on the 2D shear wave (35 pairs a batch). */
#define PAIR_BATCH_MAX 128
/* The vectorised passes run over a whole number of this many lanes (8: two AVX2 vectors of doubles),
 * the last pair repeated into the spare ones, so that no pair takes the slow scalar tail. */
#define PAIR_BATCH_LANES 8
/* Per-pair result slots a method may use between its batch pass and its per-pair apply. */
#define PAIR_BATCH_TERMS 8

/* Up to PAIR_BATCH_MAX interacting pairs (i, j) and their geometry, one array per quantity. */
struct pair_batch {
    int n;                          /* pairs in the batch */
    int n_lanes;                    /* n rounded up to PAIR_BATCH_LANES (pair_batch_pad) */
    int both;                       /* whether the pairs update their second particle too (all alike) */
    size_t i[PAIR_BATCH_MAX];       /* first particle (local) of each pair */
    size_t j[PAIR_BATCH_MAX];       /* second particle (local or ghost) */
    double dx[3][PAIR_BATCH_MAX];   /* x_i - x_j [length] */
    double r2[PAIR_BATCH_MAX];      /* |x_i - x_j|^2 [length^2] */
    double r[PAIR_BATCH_MAX];       /* |x_i - x_j| [length] */
    double r_inv[PAIR_BATCH_MAX];   /* 1/r (0 for r = 0) [1/length] */
    double Wi[PAIR_BATCH_MAX];      /* W(r, H_i) [1/length^d] */
    double dWi[PAIR_BATCH_MAX];     /* dW/dr(r, H_i) [1/length^(d+1)] */
    double Wj[PAIR_BATCH_MAX];      /* W(r, H_j) */
    double dWj[PAIR_BATCH_MAX];     /* dW/dr(r, H_j) */
    double term[PAIR_BATCH_TERMS][PAIR_BATCH_MAX]; /* the method's per-pair results (its own units) */
    int flag[PAIR_BATCH_MAX];       /* the method's per-pair state (e.g. no face, redo in scalar) */
};

/* Append pair (i, j) with separation dx and r2 = |dx|^2 (the caller keeps n < PAIR_BATCH_MAX). In 2D
 * dx[2] (0) is not kept: b->dx[2] is read only in 3D (pair_batch_dz). */
static inline void pair_batch_add(struct pair_batch *b, size_t i, size_t j, const double dx[3], double r2)
{
    const int n = b->n;
    b->i[n] = i;
    b->j[n] = j;
    b->dx[0][n] = dx[0];
    b->dx[1][n] = dx[1];
#if DIM == 3
    b->dx[2][n] = dx[2];
#endif
    b->r2[n] = r2;
    b->n = n + 1;
}

/* Fill the spare lanes up to n_lanes with copies of the last pair (n > 0). */
static inline void pair_batch_pad(struct pair_batch *b)
{
    const int last = b->n - 1;
    b->n_lanes = (b->n + PAIR_BATCH_LANES - 1) / PAIR_BATCH_LANES * PAIR_BATCH_LANES;
    for (int k = b->n; k < b->n_lanes; k++) {
        b->i[k] = b->i[last];
        b->j[k] = b->j[last];
        for (int d = 0; d < DIM; d++) b->dx[d][k] = b->dx[d][last];
        b->r2[k] = b->r2[last];
    }
}

/* r, 1/r and both kernels of every lane (pair_batch_pad first), H_inv[k] = 1/H of slot k: pair_geom_make_inv's
 * arithmetic over the batch (a kernel evaluation with H_j = H_i repeats W_i bit for bit). H_inv_all > 0
 * says every slot's 1/H is H_inv_all (fixed, equal smoothing lengths): one kernel is evaluated a lane and
 * copied to the other side, without reading H_inv, the same bits. In pair_batch.c, vectorised. */
void pair_batch_geom(struct pair_batch *restrict b, const double *restrict H_inv, double H_inv_all);

/* The density pass's geometry of every lane (pair_batch_pad first): r, and W(r, H_i), W(r, H_j) into
 * Wi, Wj as pair_geom_make_inv computes them; with with_dH also dW/dH at fixed r of both kernels
 * (kernel_dW_dH) into dWi, dWj in place of the radial derivatives; no 1/r; H_inv_all as for
 * pair_batch_geom. In pair_batch.c, vectorised. */
void pair_batch_kernels(struct pair_batch *restrict b, const double *restrict H_inv, double H_inv_all, int with_dH);

/* Four doubles, loaded and stored where they lie (8-byte alignment, any type's storage). */
typedef double pair_batch_v4 __attribute__((vector_size(4 * sizeof(double)), aligned(sizeof(double)), may_alias));

/* The first 4 nrows doubles of the records (of record_bytes each, whole doubles) of the particles
 * idx[0 .. lanes), as one array per field: T[f * lanes + l] = double f of record idx[l] (lanes: a
 * multiple of 4, a constant at each call; a pass takes PAIR_BATCH_LANES or a divisor of it at a time).
 * Four records at a time, as four rows of four doubles turned into four columns
 * (two shuffles a value), which the compiler keeps as vector loads, shuffles and stores: the
 * gather it makes of a field read lane by lane takes one instruction a double and more. */
_Static_assert(PAIR_BATCH_LANES % 4 == 0, "the rows are turned four lanes at a time");
static inline __attribute__((always_inline)) void pair_batch_gather_rows(const void *records, size_t record_bytes,
                                                                         const size_t *idx, int nrows, double *T,
                                                                         int lanes)
{
    for (int l = 0; l < lanes; l += 4) {
        const double *p[4];
        for (int q = 0; q < 4; q++) p[q] = (const double *)((const char *)records + idx[l + q] * record_bytes);
        for (int c = 0; c < nrows; c++) {
            const pair_batch_v4 r0 = *(const pair_batch_v4 *)(p[0] + 4 * c);
            const pair_batch_v4 r1 = *(const pair_batch_v4 *)(p[1] + 4 * c);
            const pair_batch_v4 r2 = *(const pair_batch_v4 *)(p[2] + 4 * c);
            const pair_batch_v4 r3 = *(const pair_batch_v4 *)(p[3] + 4 * c);
            const pair_batch_v4 t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6); /* a0 b0 a2 b2 */
            const pair_batch_v4 t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7); /* a1 b1 a3 b3 */
            const pair_batch_v4 t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6); /* c0 d0 c2 d2 */
            const pair_batch_v4 t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7); /* c1 d1 c3 d3 */
            double *const out = T + 4 * c * lanes + l;
            /* columns: a0 b0 c0 d0, then a1 .. d1, a2 .. d2, a3 .. d3 */
            *(pair_batch_v4 *)out = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
            *(pair_batch_v4 *)(out + lanes) = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
            *(pair_batch_v4 *)(out + 2 * lanes) = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
            *(pair_batch_v4 *)(out + 3 * lanes) = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
        }
    }
}

/* The z component of pair k's separation: 0 in 2D, where the batch keeps none. */
static inline double pair_batch_dz(const struct pair_batch *b, int k)
{
#if DIM == 3
    return b->dx[2][k];
#else
    (void)b, (void)k;
    return 0.0;
#endif
}

/* Pair k of the batch as a pair_geom, for the per-pair functions. */
static inline void pair_batch_get(const struct pair_batch *b, int k, struct pair_geom *g)
{
    g->dx[0] = b->dx[0][k];
    g->dx[1] = b->dx[1][k];
    g->dx[2] = pair_batch_dz(b, k);
    g->r = b->r[k];
    g->r_inv = b->r_inv[k];
    g->Wi = b->Wi[k];
    g->dWi = b->dWi[k];
    g->Wj = b->Wj[k];
    g->dWj = b->dWj[k];
}

#endif
