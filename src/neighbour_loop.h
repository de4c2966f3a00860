/* The neighbour loop: every interacting pair of local particles and their ghosts, each
 * visited once, written once for every loop of the step (density, gradients, force).
 *
 * Generic over the per-pair work: the loop calls pair(ctx, kind, i, j, dx, r2, both) for
 * each pair (i, j) with |x_i - x_j| < max(H_i, H_j), where i is always a local slot,
 * dx = x_i - x_j [length], r2 = |dx|^2 [length^2], and both = 1 when j is local too (the
 * pair function then adds j's share, which nobody else will) or 0 when j is a ghost (its
 * owner computes j's share). Every function here is always inlined, so where the caller
 * passes `pair` and `kind` as constants the call is direct and the pair work inlines into
 * the innermost loop, as if the loop were written out for it.
 *
 * The pairs come from the cell grid (src/cells.h): each cell with itself and with its half
 * stencil, local-local pairs once with both = 1, local-ghost pairs with both = 0. */
#ifndef MFMSPH_NEIGHBOUR_LOOP_H
#define MFMSPH_NEIGHBOUR_LOOP_H

#include <stddef.h>
#include "cells.h"
#include "common.h"
#include "particles.h"

/* The per-pair work: ctx is the caller's state, kind which of its loops runs. */
typedef void (*neighbour_pair_fn)(void *ctx, int kind, size_t i, size_t j, const double dx[3], double r2, int both);

/* What a neighbour loop runs over. */
struct neighbour_loop {
    const struct cell_grid *G; /* cells, locals and ghosts sorted by cell */
    const struct particles *P; /* positions and support radii H of every local and ghost slot */
    void *ctx;                 /* handed to every pair call */
};

/* Pairs between local slots [a0, a1) and slots [b0, b1); `both` updates the second too.
 * With same = 1 the ranges are one cell's locals and each pair is met once. */
static inline __attribute__((always_inline)) void cell_pairs(const struct neighbour_loop *L, neighbour_pair_fn pair,
                                                             int kind, size_t a0, size_t a1, size_t b0, size_t b1,
                                                             int both, int same)
{
    const struct particles *P = L->P;
    for (size_t i = a0; i < a1; i++) {
        const double xi = P->pos[i][0], yi = P->pos[i][1], zi = P->pos[i][2];
        const double Hi = P->H[i];
        for (size_t j = same ? i + 1 : b0; j < b1; j++) {
            const double dx[3] = {xi - P->pos[j][0], yi - P->pos[j][1], zi - P->pos[j][2]};
            const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
            const double Hm = Hi > P->H[j] ? Hi : P->H[j];
            if (r2 < Hm * Hm) pair(L->ctx, kind, i, j, dx, r2, both);
        }
    }
}

/* All pairs that cell (cx, cy, cz) owns: with itself and with its half stencil.
 * Local-local pairs update both particles; local-ghost pairs only the local one.
 * The particles it touches all lie in the cell and its 3^d - 1 neighbours. */
static inline __attribute__((always_inline)) void cell_work(const struct neighbour_loop *L, neighbour_pair_fn pair,
                                                            int kind, int cx, int cy, int cz)
{
    const struct cell_grid *G = L->G;
    const size_t c = ((size_t)cz * G->n[1] + cy) * G->n[0] + cx;
    const size_t l0 = G->lstart[c], l1 = G->lstart[c + 1];
    const size_t g0 = G->gstart[c], g1 = G->gstart[c + 1];
    cell_pairs(L, pair, kind, l0, l1, l0, l1, 1, 1);
    cell_pairs(L, pair, kind, l0, l1, g0, g1, 0, 0);
    for (int s = 0; s < G->nstencil; s++) {
        const int nx = cx + G->stencil[s][0], ny = cy + G->stencil[s][1], nz = cz + G->stencil[s][2];
        if (nx < 0 || ny < 0 || nz < 0 || nx >= G->n[0] || ny >= G->n[1] || nz >= G->n[2]) continue;
        const size_t d = ((size_t)nz * G->n[1] + ny) * G->n[0] + nx;
        const size_t m0 = G->lstart[d], m1 = G->lstart[d + 1];
        cell_pairs(L, pair, kind, l0, l1, m0, m1, 1, 0);
        cell_pairs(L, pair, kind, l0, l1, G->gstart[d], G->gstart[d + 1], 0, 0);
        cell_pairs(L, pair, kind, m0, m1, g0, g1, 0, 0);
    }
}

/* All pairs owned by the cells of layers [l0, l1) along the grid's last axis (y in 2D, z in 3D). */
static inline __attribute__((always_inline)) void layer_work(const struct neighbour_loop *L, neighbour_pair_fn pair,
                                                             int kind, int l0, int l1)
{
    const struct cell_grid *G = L->G;
#if DIM == 3
    for (int cz = l0; cz < l1; cz++)
        for (int cy = 0; cy < G->n[1]; cy++)
            for (int cx = 0; cx < G->n[0]; cx++) cell_work(L, pair, kind, cx, cy, cz);
#else
    for (int cy = l0; cy < l1; cy++)
        for (int cx = 0; cx < G->n[0]; cx++) cell_work(L, pair, kind, cx, cy, 0);
#endif
}

/* Visit every interacting pair once. With OPENMP the cell layers along the last axis are
 * grouped in slabs of two, taken in two colours (even slabs, then odd): a cell touches
 * particles of its own layer and the next one on either side, so slab s reaches layers
 * 2s-1 .. 2s+2 and never meets what slab s+2 reaches (from 2s+3). Threads take whole slabs,
 * which keeps each thread's particles contiguous in memory, and need no locks; every
 * particle is touched by at most one slab of each colour, in a fixed cell order, so its
 * sums are added in the same order at any thread count.
 *
 * The slabs are shared out by an orphaned `omp for` (its closing barrier separates the
 * colours), so the caller opens the parallel region: run it as NEIGHBOUR_LOOP(L, pair, kind)
 * where pair and kind are constants, and the outlined region sees them as constants (a region
 * opened in here would take them as variables and lose the inlining). Outside a parallel
 * region, or without OPENMP, the loop runs on the calling thread. */
static inline __attribute__((always_inline)) void neighbour_loop(const struct neighbour_loop *L,
                                                                 neighbour_pair_fn pair, int kind)
{
    const int layers = L->G->n[DIM - 1];
#ifdef OPENMP
    const int nslab = (layers + 1) / 2;
    for (int colour = 0; colour < 2; colour++) {
#pragma omp for schedule(dynamic, 1)
        for (int slab = colour; slab < nslab; slab += 2)
            layer_work(L, pair, kind, 2 * slab, 2 * slab + 2 < layers ? 2 * slab + 2 : layers);
    }
#else
    layer_work(L, pair, kind, 0, layers);
#endif
}

/* neighbour_loop on all threads of an OPENMP build (one parallel region), else on this one. */
#ifdef OPENMP
#define NEIGHBOUR_LOOP(L, PAIR, KIND)                                                                                  \
    do {                                                                                                               \
        _Pragma("omp parallel") neighbour_loop(L, PAIR, KIND);                                                         \
    } while (0)
#else
#define NEIGHBOUR_LOOP(L, PAIR, KIND) neighbour_loop(L, PAIR, KIND)
#endif

#endif
