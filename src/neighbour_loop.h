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
 * A loop may instead take its pairs in batches (neighbour_batch_fn, NEIGHBOUR_LOOP_BATCHED):
 * the same pairs in the same order, handed on up to PAIR_BATCH_MAX at a time (those of a loop
 * unit's cells together while their `both` is the same), so that the work can run over
 * several pairs at once (the MFM force, hydro/mfm/hydro_mfm.h).
 *
 * The pairs come from the cell grid (src/cells.h): each cell with itself and with its half
 * stencil, local-local pairs once with both = 1, local-ghost pairs with both = 0.
 *
 * The loops of one force computation run over the same pairs (the cells, positions and H do
 * not change between them), so only the first needs to test the candidates: a loop run with
 * NEIGHBOUR_RECORD keeps one bit per candidate (interacting or not) in visiting order, and a
 * later loop run with NEIGHBOUR_REPLAY visits the pairs whose bit is set, in the same order,
 * without testing (src/forces.c: the density pass records, the others replay). The bits cost
 * a few bytes per particle (~6 in 2D, ~60 in 3D); a replayed pair recomputes dx and r2 from
 * the positions, so a replaying loop computes to the bit what a testing one does.
 *
 * The recording tests its candidates four at a time (AVX; two with SSE2 alone) on a copy of the
 * positions and H laid out one array per component (struct neighbour_coords, filled before the
 * loop): the same operations in the same order as the scalar test, so the same outcomes, without
 * a branch per candidate; the interacting ones are then visited as in a replay. */
#ifndef MFMSPH_NEIGHBOUR_LOOP_H
#define MFMSPH_NEIGHBOUR_LOOP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include "cells.h"
#include "common.h"
#include "pair_batch.h"
#include "particles.h"
#ifdef __AVX__
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

/* What a loop does with its candidates (a constant at each use, so that each loop compiles
 * to one of the three). */
enum neighbour_mode {
    NEIGHBOUR_TEST,   /* test each candidate: |x_i - x_j| < max(H_i, H_j) */
    NEIGHBOUR_RECORD, /* test, and keep the outcomes in the loop's pair_bits */
    NEIGHBOUR_REPLAY, /* visit the pairs the last recording kept, without testing */
};

/* The candidates' outcomes of one unit of the loop (one tile with OPENMP, else the whole
 * grid), one bit each in visiting order. */
struct pair_bits {
    uint64_t *w;   /* the bits: candidate k in bit k % 64 of w[k / 64] */
    size_t nwords; /* words allocated */
    size_t pos;    /* bits written (recording) or read (replay) so far */
};

/* Keep room for `more` bits after pos, and the word after them that a put or take touches. */
static inline void pair_bits_reserve(struct pair_bits *b, size_t more)
{
    const size_t need = ((b->pos + more) >> 6) + 2;
    if (need <= b->nwords) return;
    const size_t n = need + need / 2 + 64;
    uint64_t *w = realloc(b->w, n * sizeof *w);
    if (!w) {
        fprintf(stderr, "error: out of memory for the pair bits (%zu words)\n", n);
        exit(1);
    }
    b->w = w;
    b->nwords = n;
}

/* Start a recording (or a replay) at the first bit. */
static inline void pair_bits_rewind(struct pair_bits *b, int record)
{
    b->pos = 0;
    if (!record) return;
    pair_bits_reserve(b, 0);
    b->w[0] = 0;
}

/* Append the n (1..64) outcomes in m (bit k: candidate k; no bit at or above n) at bit pos of w
 * (room reserved); returns the next pos. Branch-free: the word of pos has no bit set at or
 * above pos (every put leaves it so), the one after it is written. The stream's position is
 * passed by value so that it stays in a register over a cell pair (a size_t in struct
 * pair_bits could alias the words, and was reloaded after every store). */
static inline size_t pair_bits_put(uint64_t *w, size_t pos, uint64_t m, unsigned n)
{
    const size_t k = pos >> 6;
    const unsigned o = pos & 63;
    w[k] |= m << o;
    w[k + 1] = (m >> 1) >> (63 - o); /* m >> (64 - o), 0 for o = 0 */
    return pos + n;
}

/* The n (1..64) outcomes at bit pos of w, as pair_bits_put wrote them. */
static inline uint64_t pair_bits_take(const uint64_t *w, size_t pos, unsigned n)
{
    const size_t k = pos >> 6;
    const unsigned o = pos & 63;
    const uint64_t m = (w[k] >> o) | ((w[k + 1] << 1) << (63 - o));
    return m & (UINT64_MAX >> (64 - n));
}

/* The per-pair work: ctx is the caller's state, kind which of its loops runs. */
typedef void (*neighbour_pair_fn)(void *ctx, int kind, size_t i, size_t j, const double dx[3], double r2, int both);

/* The per-pair work over a batch of pairs (src/pair_batch.h) in their visiting order, all with
 * the same `both`; it empties the batch (b->n = 0). NULL where a loop visits pair by pair. */
typedef void (*neighbour_batch_fn)(void *ctx, int kind, struct pair_batch *b, int both);

/* Positions and support radii of every slot, one array per component, for the recording's
 * candidate test: c[k][slot] is x, y, z (k = 0, 1, 2) and H (k = 3); each array is read up to
 * NEIGHBOUR_COORDS_PAD slots past the last (the lanes past a block's end are masked off). */
#define NEIGHBOUR_COORDS_PAD 4
struct neighbour_coords {
    double *c[4]; /* x, y, z [length], H [length] */
    size_t cap;   /* slots allocated, the padding not counted */
};

/* Copy the positions and H of slots [0, n) of P into C (grown as needed, the padding zeroed). */
static inline void neighbour_coords_fill(struct neighbour_coords *C, const struct particles *P, size_t n)
{
    if (C->cap < n) {
        const size_t cap = n + n / 4 + 16, len = cap + NEIGHBOUR_COORDS_PAD;
        free(C->c[0]);
        double *block = malloc(4 * len * sizeof *block);
        if (!block) {
            fprintf(stderr, "error: out of memory for the candidate coordinates of %zu particle slots\n", n);
            exit(1);
        }
        for (int k = 0; k < 4; k++) C->c[k] = block + (size_t)k * len;
        C->cap = cap;
    }
    double *const x = C->c[0], *const y = C->c[1], *const z = C->c[2], *const H = C->c[3];
#ifdef OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t i = 0; i < n; i++) {
        x[i] = P->pos[i][0];
        y[i] = P->pos[i][1];
        z[i] = P->pos[i][2];
        H[i] = P->H[i];
    }
    for (size_t i = n; i < n + NEIGHBOUR_COORDS_PAD; i++) x[i] = y[i] = z[i] = H[i] = 0.0;
}

static inline void neighbour_coords_free(struct neighbour_coords *C)
{
    free(C->c[0]);
    *C = (struct neighbour_coords){{NULL, NULL, NULL, NULL}, 0};
}

/* Outcomes of candidates c0 .. c0 + n - 1 (n in 1..64) of a particle at (xi, yi, zi) with support
 * radius Hi, bit k for candidate c0 + k: |x_i - x_j|^2 < max(H_i, H_j)^2, evaluated as the scalar
 * test does (dx^2 + dy^2 + dz^2 in that order; in 2D every z is 0, and its term adds +0 there).
 * r2_out[k] gets candidate c0 + k's squared distance (for k below n rounded up to a whole number of
 * lanes, 4 with AVX, 2 with SSE2; at most 64): the recording hands it to the pair work instead of
 * computing it again, the same bits the replay's own product gives. */
static inline __attribute__((always_inline)) uint64_t neighbour_mask(const struct neighbour_coords *C, size_t c0,
                                                                     unsigned n, double xi, double yi, double zi,
                                                                     double Hi, double r2_out[64])
{
    const double *const x = C->c[0] + c0, *const y = C->c[1] + c0, *const H = C->c[3] + c0;
#if DIM == 3
    const double *const z = C->c[2] + c0;
#else
    (void)zi;
#endif
    uint64_t m = 0;
#ifdef __AVX__
    const __m256d vx = _mm256_set1_pd(xi), vy = _mm256_set1_pd(yi), vH = _mm256_set1_pd(Hi);
#if DIM == 3
    const __m256d vz = _mm256_set1_pd(zi);
#endif
    for (unsigned k = 0; k < n; k += 4) {
        const __m256d dx = _mm256_sub_pd(vx, _mm256_loadu_pd(x + k)), dy = _mm256_sub_pd(vy, _mm256_loadu_pd(y + k));
        __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
#if DIM == 3
        const __m256d dz = _mm256_sub_pd(vz, _mm256_loadu_pd(z + k));
        r2 = _mm256_add_pd(r2, _mm256_mul_pd(dz, dz));
#endif
        _mm256_storeu_pd(r2_out + k, r2);
        const __m256d Hm = _mm256_max_pd(vH, _mm256_loadu_pd(H + k)); /* Hi > H_j ? Hi : H_j */
        m |= (uint64_t)_mm256_movemask_pd(_mm256_cmp_pd(r2, _mm256_mul_pd(Hm, Hm), _CMP_LT_OQ)) << k;
    }
    return m & (UINT64_MAX >> (64 - n));
#elif defined(__SSE2__)
    const __m128d vx = _mm_set1_pd(xi), vy = _mm_set1_pd(yi), vH = _mm_set1_pd(Hi);
#if DIM == 3
    const __m128d vz = _mm_set1_pd(zi);
#endif
    for (unsigned k = 0; k < n; k += 2) {
        const __m128d dx = _mm_sub_pd(vx, _mm_loadu_pd(x + k)), dy = _mm_sub_pd(vy, _mm_loadu_pd(y + k));
        __m128d r2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
#if DIM == 3
        const __m128d dz = _mm_sub_pd(vz, _mm_loadu_pd(z + k));
        r2 = _mm_add_pd(r2, _mm_mul_pd(dz, dz));
#endif
        _mm_storeu_pd(r2_out + k, r2);
        const __m128d Hm = _mm_max_pd(vH, _mm_loadu_pd(H + k)); /* Hi > H_j ? Hi : H_j */
        m |= (uint64_t)_mm_movemask_pd(_mm_cmplt_pd(r2, _mm_mul_pd(Hm, Hm))) << k;
    }
    return m & (UINT64_MAX >> (64 - n));
#else
    for (unsigned k = 0; k < n; k++) {
        const double dx = xi - x[k], dy = yi - y[k];
        double r2 = dx * dx + dy * dy;
#if DIM == 3
        const double dz = zi - z[k];
        r2 += dz * dz;
#endif
        r2_out[k] = r2;
        const double Hm = Hi > H[k] ? Hi : H[k];
        m |= (uint64_t)(r2 < Hm * Hm) << k;
    }
    return m;
#endif
}

/* What a neighbour loop runs over. */
struct neighbour_loop {
    const struct cell_grid *G;        /* cells, locals and ghosts sorted by cell */
    const struct particles *P;        /* positions and support radii H of every local and ghost slot */
    void *ctx;                        /* handed to every pair call */
    struct pair_bits *bits;           /* neighbour_loop_units(G) of them, for NEIGHBOUR_RECORD and _REPLAY */
    const struct neighbour_coords *C; /* P's positions and H by component, for NEIGHBOUR_RECORD */
    const unsigned char *live;        /* INDIVIDUAL_TIMESTEPS: a recording or replay visits only the pairs
                                         with live[i] or live[j] set (every slot's), all of them for NULL */
    const int *cross;                 /* INDIVIDUAL_TIMESTEPS: where not NULL, only the pairs with
                                         cross[i] != cross[j] (the time bins, every slot's) */
    const unsigned char *cell_live;   /* with live, per cell: bit 0 some local, bit 1 some ghost of the cell
                                         live (neighbour_cells_live); a replay skips the cell pairs with none */
    double *work;                     /* where not NULL, a recording adds to work[i] the pairs it visits with
                                         local slot i as their first member (each pair counted once: what
                                         the loops do for i, the decomposition's weights, src/domain.h) */
};

#ifdef INDIVIDUAL_TIMESTEPS
/* Fill flags[c] (one per cell of G) from live (every slot): bit 0 where a local of cell c is live,
 * bit 1 where a ghost is. */
static inline void neighbour_cells_live(const struct cell_grid *G, const unsigned char *live, unsigned char *flags)
{
    const size_t ncell = (size_t)G->n[0] * G->n[1] * G->n[2];
#ifdef OPENMP
#pragma omp parallel for schedule(static)
#endif
    for (size_t c = 0; c < ncell; c++) {
        unsigned char f = 0;
        for (size_t i = G->lstart[c]; i < G->lstart[c + 1] && !(f & 1); i++) f |= live[i] ? 1 : 0;
        for (size_t i = G->gstart[c]; i < G->gstart[c + 1] && !(f & 2); i++) f |= live[i] ? 2 : 0;
        flags[c] = f;
    }
}
#endif

/* Units of the loop (each with its own pair_bits): with OPENMP the tiles of 2 x 2 cells over the
 * grid's last two axes (x, y in 2D; y, z in 3D, each tile running the whole x range), else one. */
static inline void neighbour_loop_tiles(const struct cell_grid *G, int *na, int *nb)
{
    *na = (G->n[DIM - 2] + 1) / 2;
    *nb = (G->n[DIM - 1] + 1) / 2;
}

static inline int neighbour_loop_units(const struct cell_grid *G)
{
#ifdef OPENMP
    int na, nb;
    neighbour_loop_tiles(G, &na, &nb);
    return na * nb;
#else
    (void)G;
    return 1;
#endif
}

#ifdef INDIVIDUAL_TIMESTEPS
/* Whether pair (i, j) passes the loop's filters: a live member (live), and two bins (cross). */
static inline __attribute__((always_inline)) int pair_passes(const struct neighbour_loop *L, size_t i, size_t j)
{
    return (!L->live || L->live[i] || L->live[j]) && (!L->cross || L->cross[i] != L->cross[j]);
}
#endif

/* x_i - x_j into dx for a particle i at (xi, yi, zi) and slot j of P, and its square: in 2D the z
 * component is 0 (every z is, the IC's check) and not read, and r2 = dx^2 + dy^2 (the + 0 of
 * its third term changes no bit). */
static inline __attribute__((always_inline)) double pair_separation(const struct particles *P, double xi, double yi,
                                                                    double zi, size_t j, double dx[3])
{
    dx[0] = xi - P->pos[j][0];
    dx[1] = yi - P->pos[j][1];
#if DIM == 3
    dx[2] = zi - P->pos[j][2];
    return dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
#else
    (void)zi;
    dx[2] = 0.0;
    return dx[0] * dx[0] + dx[1] * dx[1];
#endif
}

/* Hand pair (i, j) on: to the pair function, or into batch b (passed on when it is full). */
static inline __attribute__((always_inline)) void visit_pair(const struct neighbour_loop *L, neighbour_pair_fn pair,
                                                             neighbour_batch_fn batch, int kind, struct pair_batch *b,
                                                             size_t i, size_t j, const double dx[3], double r2,
                                                             int both)
{
    if (batch) {
        pair_batch_add(b, i, j, dx, r2);
        if (b->n == PAIR_BATCH_MAX) batch(L->ctx, kind, b, both);
    } else {
        pair(L->ctx, kind, i, j, dx, r2, both);
    }
}

/* Pairs between local slots [a0, a1) and slots [b0, b1); `both` updates the second too.
 * With same = 1 both start at a0 (a cell's locals, b1 past them or past the next cell's) and each
 * pair among [a0, a1) is met once. `mode` (enum
 * neighbour_mode) says how the candidates [same ? i + 1 : b0, b1) of each i are found: tested,
 * tested with the outcomes appended to bits 64 at a time, or taken from bits; the pairs are
 * visited in order, to the pair function or into batch b (the caller's: what it holds is
 * handed on first where `both` changes, and by the caller at the end of its cells). The
 * recording tests 64 candidates at a time, four per instruction (neighbour_mask; two with SSE2
 * alone), and visits the set bits as the replay does;
 * written so with the scalar test (outcomes first, then the set bits visited), the 2D SPH
 * density pass took 10-20 % longer on an AMD EPYC than the branchy test below, which is kept as
 * NEIGHBOUR_TEST, the reference the unit tests compare the recording with. */
static inline __attribute__((always_inline)) void cell_pairs(const struct neighbour_loop *L, neighbour_pair_fn pair,
                                                             neighbour_batch_fn batch, int kind, int mode,
                                                             struct pair_bits *bits, struct pair_batch *b, size_t a0,
                                                             size_t a1, size_t b0, size_t b1, int both, int same,
                                                             int skip)
{
    if (a0 >= a1 || b0 >= b1) return; /* most of a cell's ranges of ghosts are empty: no pass over its locals */
    const struct particles *P = L->P;
    if (mode == NEIGHBOUR_RECORD) pair_bits_reserve(bits, (a1 - a0) * (b1 - b0)); /* all candidates */
    uint64_t *const w = mode == NEIGHBOUR_TEST ? NULL : bits->w;
    size_t pos = mode == NEIGHBOUR_TEST ? 0 : bits->pos;
#ifdef INDIVIDUAL_TIMESTEPS
    if (mode == NEIGHBOUR_REPLAY && skip) { /* no live particle on either side: past their candidates */
        const size_t na = a1 - a0; /* with same, i's candidates are i + 1 .. b1 - 1 */
        bits->pos = pos + (same ? na * (b1 - a0) - na * (na + 1) / 2 : na * (b1 - b0));
        return;
    }
#else
    (void)skip;
#endif
    if (batch && a0 < a1 && b0 < b1) { /* one `both` per batch: what it holds goes first where it changes */
        if (b->n > 0 && b->both != both) batch(L->ctx, kind, b, b->both);
        b->both = both;
    }
    for (size_t i = a0; i < a1; i++) {
        const double xi = P->pos[i][0], yi = P->pos[i][1], zi = P->pos[i][2];
        const size_t j0 = same ? i + 1 : b0;
        const double Hi = P->H[i];
        if (mode == NEIGHBOUR_TEST) { /* test each candidate: |x_i - x_j| < max(H_i, H_j) */
            for (size_t j = j0; j < b1; j++) {
                double dx[3];
                const double r2 = pair_separation(P, xi, yi, zi, j, dx);
                const double Hm = Hi > P->H[j] ? Hi : P->H[j];
                if (r2 < Hm * Hm) visit_pair(L, pair, batch, kind, b, i, j, dx, r2, both);
            }
            continue;
        }
        for (size_t c0 = j0; c0 < b1; c0 += 64) { /* 64 candidates at a time: tested and kept, or taken */
            const unsigned n = b1 - c0 < 64 ? (unsigned)(b1 - c0) : 64;
            uint64_t taken;
            double r2s[64]; /* the recording's squared distances, lane k for candidate c0 + k */
            if (mode == NEIGHBOUR_RECORD) {
                taken = neighbour_mask(L->C, c0, n, xi, yi, zi, Hi, r2s);
                pos = pair_bits_put(w, pos, taken, n);
                if (L->work) L->work[i] += (double)__builtin_popcountll(taken);
            } else {
                taken = pair_bits_take(w, pos, n);
                pos += n;
            }
            for (uint64_t m = taken; m; m &= m - 1) {
                const size_t j = c0 + (size_t)__builtin_ctzll(m);
#ifdef INDIVIDUAL_TIMESTEPS
                if (!pair_passes(L, i, j)) continue;
#endif
                double dx[3];
                const double r2_own = pair_separation(P, xi, yi, zi, j, dx);
                const double r2 = mode == NEIGHBOUR_RECORD ? r2s[j - c0] : r2_own;
                visit_pair(L, pair, batch, kind, b, i, j, dx, r2, both);
            }
        }
    }
    if (mode != NEIGHBOUR_TEST) bits->pos = pos;
}

/* All pairs that cell (cx, cy, cz) owns: with itself and with its half stencil, taken as contiguous
 * ranges of slots (src/cells.h): the cell with itself and the next cell along x as one range of
 * candidates (from i + 1 on), then each row of three cells above it as one. Local-local pairs update
 * both particles; local-ghost pairs only the local one. The particles it touches all lie in the cell
 * and its 3^d - 1 neighbours. Ranges rather than cell by cell: a particle's candidates come in two
 * runs in 2D (five in 3D) instead of five (fourteen), each run's loops started and left once. */
static inline __attribute__((always_inline)) void cell_work(const struct neighbour_loop *L, neighbour_pair_fn pair,
                                                            neighbour_batch_fn batch, int kind, int mode,
                                                            struct pair_bits *bits, struct pair_batch *b, int cx,
                                                            int cy, int cz)
{
    const struct cell_grid *G = L->G;
    const size_t c = ((size_t)cz * G->n[1] + cy) * G->n[0] + cx;
    const size_t l0 = G->lstart[c], l1 = G->lstart[c + 1];
    const size_t g0 = G->gstart[c], g1 = G->gstart[c + 1];
    const size_t e = cx + 1 < G->n[0] ? c + 2 : c + 1; /* past the cell and the next along x */
    /* a replay with a live filter skips the ranges without a live particle (the cells' flags OR-ed) */
#ifdef INDIVIDUAL_TIMESTEPS
    const unsigned char *const cf = L->cell_live;
#else
    const unsigned char *const cf = NULL;
#endif
    const int fc = cf ? cf[c] : 3, fr = cf && e > c + 1 ? cf[c + 1] : 0;
    cell_pairs(L, pair, batch, kind, mode, bits, b, l0, l1, l0, G->lstart[e], 1, 1, !((fc | fr) & 1));
    cell_pairs(L, pair, batch, kind, mode, bits, b, l0, l1, g0, G->gstart[e], 0, 0, !(fc & 1) && !((fc | fr) & 2));
    if (e > c + 1)
        cell_pairs(L, pair, batch, kind, mode, bits, b, l1, G->lstart[e], g0, g1, 0, 0, !(fr & 1) && !(fc & 2));
    const int x0 = cx > 0 ? cx - 1 : 0, x1 = cx + 1 < G->n[0] ? cx + 1 : cx; /* a row's cells */
    for (int s = 0; s < G->nrows; s++) {
        const int ny = cy + G->row[s][0], nz = cz + G->row[s][1];
        if (ny < 0 || ny >= G->n[1] || nz >= G->n[2]) continue;
        const size_t d0 = ((size_t)nz * G->n[1] + ny) * G->n[0] + x0, d1 = d0 + (size_t)(x1 - x0) + 1;
        const size_t m0 = G->lstart[d0], m1 = G->lstart[d1];
        int fd = cf ? 0 : 3; /* the row's flags OR-ed */
        for (size_t d = d0; cf && d < d1; d++) fd |= cf[d];
        cell_pairs(L, pair, batch, kind, mode, bits, b, l0, l1, m0, m1, 1, 0, !((fc | fd) & 1));
        cell_pairs(L, pair, batch, kind, mode, bits, b, l0, l1, G->gstart[d0], G->gstart[d1], 0, 0,
                   !(fc & 1) && !(fd & 2));
        cell_pairs(L, pair, batch, kind, mode, bits, b, m0, m1, g0, g1, 0, 0, !(fd & 1) && !(fc & 2));
    }
}

/* All pairs owned by the cells with index a in [a0, a1) along the grid's second-last axis (x in
 * 2D, y in 3D) and b in [b0, b1) along its last (y in 2D, z in 3D; in 3D with every x), unit
 * `unit` of the loop (its pair_bits), in cell order: last axis slowest, x fastest. */
static inline __attribute__((always_inline)) void block_work(const struct neighbour_loop *L, neighbour_pair_fn pair,
                                                             neighbour_batch_fn batch, int kind, int mode, int unit,
                                                             int a0, int a1, int b0, int b1)
{
    const struct cell_grid *G = L->G;
    struct pair_bits *bits = mode == NEIGHBOUR_TEST ? NULL : &L->bits[unit];
    if (bits) pair_bits_rewind(bits, mode == NEIGHBOUR_RECORD);
    struct pair_batch b; /* the pairs of the unit's cells, in order (a new batch where `both` changes) */
    b.n = 0;
    b.both = 1;
#if DIM == 3
    for (int cz = b0; cz < b1; cz++)
        for (int cy = a0; cy < a1; cy++)
            for (int cx = 0; cx < G->n[0]; cx++) cell_work(L, pair, batch, kind, mode, bits, &b, cx, cy, cz);
#else
    for (int cy = b0; cy < b1; cy++)
        for (int cx = a0; cx < a1; cx++) cell_work(L, pair, batch, kind, mode, bits, &b, cx, cy, 0);
    (void)G;
#endif
    if (batch && b.n > 0) batch(L->ctx, kind, &b, b.both);
}

/* Visit every interacting pair once. With OPENMP the grid is cut into tiles of 2 x 2 cells over
 * its last two axes (in 3D, columns of 2 x 2 cells along x), taken in four colours (the tile's
 * two indices even or odd): a cell touches particles of its own cell and the next one on
 * either side, so tile (s, t) reaches cells 2s-1 .. 2s+2 and 2t-1 .. 2t+2, and never meets what
 * a tile of its colour reaches (from two tiles, four cells, on). Threads take whole tiles and
 * need no locks; every particle is touched by at most one tile of each colour, in a fixed cell
 * order, so its sums are added in the same order at any thread count. Tiles rather than slabs of
 * whole layers, so that a small grid still shares out evenly: the KH jet at N = 48 has 14
 * layers, 7 slabs of two, which two threads split 2 + 2 and 2 + 1 (at most 1.75x). Without
 * OPENMP the cells run in plain order, as one unit.
 *
 * The tiles are shared out by an orphaned `omp for` (its closing barrier separates the
 * colours), so the caller opens the parallel region: run it as NEIGHBOUR_LOOP(L, pair, kind)
 * where pair and kind are constants, and the outlined region sees them as constants (a region
 * opened in here would take them as variables and lose the inlining). Outside a parallel
 * region, or without OPENMP, the loop runs on the calling thread. */
static inline __attribute__((always_inline)) void neighbour_loop(const struct neighbour_loop *L,
                                                                 neighbour_pair_fn pair, neighbour_batch_fn batch,
                                                                 int kind, int mode)
{
    const int na = L->G->n[DIM - 2], nb = L->G->n[DIM - 1];
#ifdef OPENMP
    int ta, tb;
    neighbour_loop_tiles(L->G, &ta, &tb);
    for (int colour = 0; colour < 4; colour++) {
        const int pa = colour & 1, pb = colour >> 1;
        const int ca = (ta - pa + 1) / 2, cb = (tb - pb + 1) / 2; /* tiles of this colour along each axis */
#pragma omp for schedule(dynamic, 1)
        for (int k = 0; k < ca * cb; k++) {
            const int s = pa + 2 * (k % ca), t = pb + 2 * (k / ca); /* the tile's indices */
            const int a1 = 2 * s + 2 < na ? 2 * s + 2 : na, b1 = 2 * t + 2 < nb ? 2 * t + 2 : nb;
            block_work(L, pair, batch, kind, mode, t * ta + s, 2 * s, a1, 2 * t, b1);
        }
    }
#else
    block_work(L, pair, batch, kind, mode, 0, 0, na, 0, nb);
#endif
}

/* neighbour_loop on all threads of an OPENMP build (one parallel region), else on this one;
 * MODE an enum neighbour_mode. */
#ifdef OPENMP
#define NEIGHBOUR_LOOP_MODE(L, PAIR, BATCH, KIND, MODE)                                                                \
    do {                                                                                                               \
        _Pragma("omp parallel") neighbour_loop(L, PAIR, BATCH, KIND, MODE);                                            \
    } while (0)
#else
#define NEIGHBOUR_LOOP_MODE(L, PAIR, BATCH, KIND, MODE) neighbour_loop(L, PAIR, BATCH, KIND, MODE)
#endif
/* The loop testing every candidate, in batches or pair by pair. */
#define NEIGHBOUR_LOOP_BATCHED(L, PAIR, BATCH, KIND) NEIGHBOUR_LOOP_MODE(L, PAIR, BATCH, KIND, NEIGHBOUR_TEST)
#define NEIGHBOUR_LOOP(L, PAIR, KIND) NEIGHBOUR_LOOP_BATCHED(L, PAIR, NULL, KIND)

#endif
