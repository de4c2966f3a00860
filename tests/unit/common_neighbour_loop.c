/* The neighbour loop (src/neighbour_loop.h) alone, against a brute-force all-pairs loop on
 * the same particles: random positions and support radii, a few pairs placed exactly at the
 * support radius max(H_i, H_j) (which must not interact: the test is r < H) or one ulp
 * inside it (which must), in an open and in a periodic box (ghosts of the periodic images
 * from domain_build_ghosts). Checked: every interacting pair is visited exactly once from
 * each local end it has (a local-local pair once with both = 1; a pair through a periodic
 * image once from each end with both = 0, j being the other's ghost), no other pair is
 * visited, and the kernel sum omega_i = sum_j W(r_ij, H_i) the loop adds up matches the
 * brute-force sum. With OPENMP the loop runs on all threads, so a tile colouring that let
 * two threads touch one particle could also show up in the sums. A recording loop and its
 * replays (pair by pair and batched) must give the testing loop's visits and sums to the bit,
 * also on a clump whose cells hold more than the 64 candidates a row of bits takes at once;
 * the bit stream itself is checked against the outcomes put into it, and the recording's
 * vectorised candidate test against the scalar one on candidates at the support radius. The
 * recording's per-particle work (the decomposition's weights) must be the pairs each local heads. */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cells.h"
#include "check.h"
#include "common.h"
#include "domain.h"
#include "kernel.h"
#include "neighbour_loop.h"
#include "particles.h"

enum { N_RANDOM = DIM == 2 ? 300 : 400, N_EXACT = 6, N = N_RANDOM + 2 * N_EXACT };
/* Smallest random support radius: some 10 (2D) to 20 (3D) neighbours each, H below half the box. */
#define H_MIN (DIM == 2 ? 0.06 : 0.15)

/* What the pair function records, indexed by particle ID. */
struct visits {
    const struct particles *P; /* the particles the loop runs over */
    int *count;                /* count[a N + b]: visits with local a first and b second (IDs) */
    int *both;                 /* both[a N + b]: how many of those had both = 1 */
    double *wsum;              /* per local slot: sum of W(r, H_i) the loop handed out */
};

/* Record pair (i, j) and add its kernel values as the density loop does. */
static inline __attribute__((always_inline)) void record_pair(void *ctx, int kind, size_t i, size_t j,
                                                              const double dx[3], double r2, int both)
{
    struct visits *V = ctx;
    const struct particles *P = V->P;
    (void)kind, (void)dx;
    const size_t k = (size_t)P->id[i] * N + (size_t)P->id[j];
    double Wi, dWi, Wj, dWj;
    kernel_eval(sqrt(r2), 1.0 / P->H[i], &Wi, &dWi);
    kernel_eval(sqrt(r2), 1.0 / P->H[j], &Wj, &dWj);
#ifdef OPENMP
#pragma omp atomic
#endif
    V->count[k]++;
#ifdef OPENMP
#pragma omp atomic
#endif
    V->both[k] += both;
    V->wsum[i] += Wi; /* unguarded, as in the engine: the colouring keeps threads apart */
    if (both) V->wsum[j] += Wj;
}

/* The same recording over a batch (a neighbour_batch_fn): the pairs in the order they came. */
static inline __attribute__((always_inline)) void record_batch(void *ctx, int kind, struct pair_batch *b, int both)
{
    for (int k = 0; k < b->n; k++) {
        const double dx[3] = {b->dx[0][k], b->dx[1][k], pair_batch_dz(b, k)};
        record_pair(ctx, kind, b->i[k], b->j[k], dx, b->r2[k], both);
    }
    b->n = 0;
}

/* Uniform random number in [0, 1). */
static double uniform(void) { return (double)rand() / ((double)RAND_MAX + 1.0); }

/* N particles in the unit box: random ones with H in [H_MIN, 2.5 H_MIN], and N_EXACT pairs (a, b)
 * with H_a = 0.125 > H_b, on one line of x, at a separation of exactly H_a (pairs 0, 2, 4: no
 * interaction) or one ulp of b's position closer (1, 3, 5: interaction). The positions are
 * dyadic, so the loop's x_a - x_b is exact. Pairs 4 and 5 straddle the box edge: in the periodic
 * box they meet through an image (x_b - 1 or x_a + 1, as the ghosts are shifted), in the open
 * box not at all. */
static void make_particles(struct particles *P)
{
    particles_init(P, 0, 0);
    particles_reserve(P, N);
    P->n_local = N;
    for (size_t i = 0; i < N_RANDOM; i++) {
        for (int k = 0; k < 3; k++) P->pos[i][k] = k < DIM ? uniform() : 0.0;
        P->H[i] = H_MIN * (1.0 + 1.5 * uniform());
    }
    const double sep = 0.125;
    for (int p = 0; p < N_EXACT; p++) {
        const size_t a = N_RANDOM + 2 * (size_t)p, b = a + 1;
        const double xa = p >= 4 ? 0.0625 : 0.25 + 0.125 * p, y = 0.5 + 0.0625 * (p % 4);
        const double xb = p >= 4 ? 1.0 - (sep - xa) : xa + sep; /* 0.9375, or 0.375 ... 0.75 */
        P->pos[a][0] = xa;
        P->pos[b][0] = p % 2 ? nextafter(xb, p >= 4 ? 2.0 : 0.0) : xb; /* one ulp towards a */
        P->pos[a][1] = P->pos[b][1] = y;
        P->pos[a][2] = P->pos[b][2] = DIM == 3 ? 0.5 : 0.0;
        P->H[a] = sep;
        P->H[b] = 0.5 * sep;
    }
    for (size_t i = 0; i < N; i++) {
        P->id[i] = i;
        P->mass[i] = 1.0;
    }
}

/* Visits (by ID pair) and sums (by slot, to the bit) that differ between two runs of the loop. */
static int visits_differ(const struct visits *A, const struct visits *B, size_t nslots)
{
    int diff = 0;
    for (size_t k = 0; k < (size_t)N * N; k++) diff += A->count[k] != B->count[k] || A->both[k] != B->both[k];
    for (size_t i = 0; i < nslots; i++) diff += A->wsum[i] != B->wsum[i];
    return diff;
}

/* A fresh, zeroed record of visits over P. */
static struct visits visits_new(const struct particles *P)
{
    return (struct visits){P, calloc((size_t)N * N, sizeof(int)), calloc((size_t)N * N, sizeof(int)),
                           calloc(P->n_local + P->n_ghost, sizeof(double))};
}

static void visits_free(struct visits *V) { free(V->count), free(V->both), free(V->wsum); }

#ifdef INDIVIDUAL_TIMESTEPS
/* A replay's filters (src/neighbour_loop.h) against the full replay's visits V: with `live` it visits
 * exactly the pairs with a live member (live scattered by ID, and live in one region only, where the
 * cell flags skip whole cell pairs), with `cross` exactly those of two bins. Live and the bins follow
 * from the IDs, so ghosts have their originals'. */
static void check_filters(const char *what, const struct cell_grid *G, const struct particles *P,
                          struct pair_bits *bits, const struct visits *V)
{
    static const char *const names[3] = {"scattered live", "regional live", "cross-bin"};
    const size_t nslots = P->n_local + P->n_ghost;
    unsigned char *by_id = calloc(N, 1), *live = malloc(nslots), *all = malloc(nslots);
    unsigned char *cells = malloc((size_t)G->n[0] * G->n[1] * G->n[2]);
    int *bin = malloc(nslots * sizeof *bin);
    for (size_t s = 0; s < P->n_local; s++) by_id[P->id[s]] = P->pos[s][0] < 0.35;
    memset(all, 1, nslots);
    for (int f = 0; f < 3; f++) {
        for (size_t s = 0; s < nslots; s++) {
            const uint64_t id = P->id[s];
            live[s] = f == 0 ? id % 3 == 0 : by_id[id];
            bin[s] = (int)(id % 5) / 2;
        }
        neighbour_cells_live(G, f < 2 ? live : all, cells);
        struct visits VF = visits_new(P);
        const struct neighbour_loop LF = {G, P, &VF, bits, NULL, f < 2 ? live : all, f == 2 ? bin : NULL, cells, NULL};
        NEIGHBOUR_LOOP_MODE(&LF, record_pair, record_batch, 0, NEIGHBOUR_REPLAY);
        int wrong = 0;
        size_t kept = 0;
        for (size_t a = 0; a < N; a++)
            for (size_t b = 0; b < N; b++) {
                const int keep = f == 0 ? a % 3 == 0 || b % 3 == 0
                                 : f == 1 ? by_id[a] || by_id[b]
                                          : (int)(a % 5) / 2 != (int)(b % 5) / 2;
                const size_t k = a * N + b;
                wrong += VF.count[k] != (keep ? V->count[k] : 0) || VF.both[k] != (keep ? V->both[k] : 0);
                kept += (size_t)VF.count[k];
            }
        char name[160];
        snprintf(name, sizeof name, "%s: replay with the %s filter (%zu pairs kept), visits that differ", what,
                 names[f], kept);
        check_small(name, wrong, 0);
        visits_free(&VF);
    }
    free(by_id), free(live), free(all), free(cells), free(bin);
}
#endif

/* The loop testing every candidate, then a recording and its replays pair by pair and batched on
 * the same grid: the recording and both replays must visit what the testing loop visits and give
 * its sums to the bit (the same pairs in the same order). */
static void check_replay(const char *what, const struct cell_grid *G, const struct particles *P)
{
    const size_t nslots = P->n_local + P->n_ghost;
    struct visits V = visits_new(P), VR = visits_new(P), VP = visits_new(P), VB = visits_new(P),
                  VRB = visits_new(P);
    const int units = neighbour_loop_units(G);
    struct pair_bits *bits = calloc((size_t)units, sizeof *bits);
    struct neighbour_coords C = {{NULL, NULL, NULL, NULL}, 0};
    neighbour_coords_fill(&C, P, nslots);
    double *work = calloc(P->n_local + 1, sizeof *work); /* the recording's count of the pairs each local heads */
    const struct neighbour_loop L = {G, P, &V, NULL, NULL, NULL, NULL, NULL, NULL},
                                LR = {G, P, &VR, bits, &C, NULL, NULL, NULL, work},
                                LP = {G, P, &VP, bits, NULL, NULL, NULL, NULL, NULL},
                                LB = {G, P, &VB, bits, NULL, NULL, NULL, NULL, NULL},
                                LRB = {G, P, &VRB, bits, &C, NULL, NULL, NULL, NULL};
    NEIGHBOUR_LOOP(&L, record_pair, 0);
    NEIGHBOUR_LOOP_MODE(&LR, record_pair, NULL, 0, NEIGHBOUR_RECORD);
    NEIGHBOUR_LOOP_MODE(&LP, record_pair, NULL, 0, NEIGHBOUR_REPLAY);
    NEIGHBOUR_LOOP_MODE(&LB, record_pair, record_batch, 0, NEIGHBOUR_REPLAY);
    NEIGHBOUR_LOOP_MODE(&LRB, record_pair, record_batch, 0, NEIGHBOUR_RECORD); /* the same bits again */
    size_t pairs = 0;
    for (size_t k = 0; k < (size_t)N * N; k++) pairs += (size_t)V.count[k];
    char name[160];
    snprintf(name, sizeof name, "%s: %zu pairs; recording, visits or sums that differ from testing", what, pairs);
    check_small(name, visits_differ(&V, &VR, nslots), 0);
    size_t heads_wrong = 0;
    for (size_t i = 0; i < P->n_local; i++) {
        int headed = 0;
        for (size_t b = 0; b < (size_t)N; b++) headed += V.count[(size_t)P->id[i] * N + b];
        heads_wrong += work[i] != (double)headed;
    }
    snprintf(name, sizeof name, "%s: locals whose recorded work is not the pairs they head", what);
    check_small(name, (double)heads_wrong, 0.0);
    free(work);
    snprintf(name, sizeof name, "%s: replay pair by pair, visits or sums that differ", what);
    check_small(name, visits_differ(&V, &VP, nslots), 0);
    snprintf(name, sizeof name, "%s: replay in batches, visits or sums that differ", what);
    check_small(name, visits_differ(&V, &VB, nslots), 0);
    snprintf(name, sizeof name, "%s: recording in batches, visits or sums that differ", what);
    check_small(name, visits_differ(&V, &VRB, nslots), 0);
#ifdef INDIVIDUAL_TIMESTEPS
    check_filters(what, G, P, bits, &V);
#endif
    for (int u = 0; u < units; u++) free(bits[u].w);
    free(bits);
    neighbour_coords_free(&C);
    visits_free(&V), visits_free(&VR), visits_free(&VP), visits_free(&VB), visits_free(&VRB);
}

/* The recording's candidate test (neighbour_mask, two candidates per instruction) against the
 * scalar test of NEIGHBOUR_TEST, bit for bit: every block length 1..64 at every start offset
 * 0..3 of the arrays, on candidates with random H around the test particle's, a quarter of them
 * placed exactly at max(H_i, H_j) from it along x (no interaction) or one ulp inside (interaction;
 * the radii are dyadic, so the distances and their squares are exact). */
static void check_mask(void)
{
    enum { M = 64 + 4 };
    struct particles P;
    particles_init(&P, 0, 0);
    particles_reserve(&P, M + 1);
    P.n_local = M + 1;
    const size_t t = M; /* the test particle, in the last slot */
    for (int k = 0; k < 3; k++) P.pos[t][k] = k < DIM ? 0.5 : 0.0;
    P.H[t] = 0.125;
    for (size_t j = 0; j < M; j++) {
        P.H[j] = 0.125 * (0.5 + (double)(rand() % 64) / 64.0); /* above and below H_t, dyadic */
        const double Hm = P.H[t] > P.H[j] ? P.H[t] : P.H[j];
        for (int k = 0; k < 3; k++) P.pos[j][k] = k < DIM ? 0.5 + 2.0 * Hm * (uniform() - 0.5) : 0.0;
        if (j % 4 == 0) { /* on the support radius, or one ulp inside it */
            P.pos[j][0] = P.pos[t][0] + Hm;
            P.pos[j][1] = P.pos[t][1];
            P.pos[j][2] = P.pos[t][2];
            if (j % 8 == 4) P.pos[j][0] = nextafter(P.pos[j][0], 0.0);
        }
    }
    struct neighbour_coords C = {{NULL, NULL, NULL, NULL}, 0};
    neighbour_coords_fill(&C, &P, M + 1);
    int wrong = 0, hits = 0, edge = 0;
    const double xi = P.pos[t][0], yi = P.pos[t][1], zi = P.pos[t][2], Hi = P.H[t];
    for (size_t c0 = 0; c0 < 4; c0++)
        for (unsigned n = 1; n <= 64; n++) {
            double r2s[64];
            const uint64_t m = neighbour_mask(&C, c0, n, xi, yi, zi, Hi, r2s);
            for (unsigned k = 0; k < 64; k++) {
                const size_t j = c0 + k;
                int want = 0;
                if (k < n) {
                    const double dx[3] = {xi - P.pos[j][0], yi - P.pos[j][1], zi - P.pos[j][2]};
                    const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                    const double Hm = Hi > P.H[j] ? Hi : P.H[j];
                    want = r2 < Hm * Hm;
                    if (n == 64 && c0 == 0) hits += want, edge += j % 4 == 0 && want;
                }
                wrong += (int)((m >> k) & 1) != want;
            }
        }
    check_small("candidate mask: outcomes that differ from the scalar test (n = 1..64, offsets 0..3)", wrong, 0);
    /* the exact-radius candidates must be out and the one-ulp-inside ones in (8 of the 64) */
    check_true("candidate mask: both outcomes occur, the ulp-inside edge candidates in", hits > 8 && hits < 64 && edge == 8);
    neighbour_coords_free(&C);
    particles_free(&P);
}

/* The bit stream alone: random runs of 1..64 outcomes put one after another (crossing word
 * boundaries at every offset) come back by take exactly as they went in. */
static void check_bits(void)
{
    enum { RUNS = 4000 };
    static uint64_t m[RUNS];
    static unsigned n[RUNS];
    struct pair_bits b = {NULL, 0, 0};
    pair_bits_rewind(&b, 1);
    pair_bits_reserve(&b, 64 * RUNS);
    size_t pos = 0;
    for (int r = 0; r < RUNS; r++) {
        n[r] = 1 + (unsigned)(uniform() * 64.0);
        const uint64_t x = ((uint64_t)rand() << 42) ^ ((uint64_t)rand() << 21) ^ (uint64_t)rand();
        m[r] = n[r] == 64 ? x : x & ((UINT64_C(1) << n[r]) - 1);
        pos = pair_bits_put(b.w, pos, m[r], n[r]);
    }
    const size_t total = pos;
    int wrong = 0;
    pos = 0;
    for (int r = 0; r < RUNS; r++) {
        wrong += pair_bits_take(b.w, pos, n[r]) != m[r];
        pos += n[r];
    }
    char name[128];
    snprintf(name, sizeof name, "pair bits: runs of 1-64 bits (%zu bits) read back other than written", total);
    check_small(name, wrong, 0);
    free(b.w);
}

/* A clump: every particle in one cell in a corner of the open box, so that a row of candidates
 * is longer than 64. */
static void check_clump(void)
{
    struct particles P;
    make_particles(&P);
    for (size_t i = 0; i < N; i++) {
        for (int k = 0; k < DIM; k++) P.pos[i][k] = 0.001 * P.pos[i][k];
        P.H[i] = 0.05;
    }
    struct domain D;
    struct cell_grid G;
    memset(&G, 0, sizeof G);
    domain_init(&D, MPI_COMM_WORLD, 0, 1.0, &P);
    domain_decompose(&D, &P, NULL);
    const double width = 0.05 * (1.0 + 1e-9);
    /* the grid over [0, 0.06]: three cells a side, the clump in [0, 0.001] inside the first */
    double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.06, 0.06, DIM == 3 ? 0.06 : 0.0};
    for (int k = 0; k < DIM; k++) lo[k] -= width, hi[k] += width;
    cells_setup(&G, lo, hi, width, P.n_local);
    cells_sort_local(&G, &P);
    domain_build_ghosts(&D, &P, width, &G);
    size_t most = 0;
    for (size_t c = 0; c < G.ncells; c++)
        if (G.lstart[c + 1] - G.lstart[c] > most) most = G.lstart[c + 1] - G.lstart[c];
    check_true("clump: a cell holds more than 64 particles", most > 64);
    check_replay("clump", &G, &P);
    cells_free(&G);
    domain_free(&D);
    particles_free(&P);
}

/* The brute-force answer for pair (a, b) (IDs = slots before sorting): number of periodic
 * images of b within max(H_a, H_b) of a, and the kernel sum W(r, H_a) over them. */
static int brute_pair(const double (*x)[3], const double *H, size_t a, size_t b, int periodic, double *Wsum)
{
    const int s = periodic ? 1 : 0;
    const double Hm = H[a] > H[b] ? H[a] : H[b];
    int n = 0;
    *Wsum = 0.0;
    for (int sx = -s; sx <= s; sx++)
        for (int sy = -s; sy <= s; sy++)
            for (int sz = DIM == 3 ? -s : 0; sz <= (DIM == 3 ? s : 0); sz++) {
                const double y[3] = {x[b][0] + sx, x[b][1] + sy, x[b][2] + sz}; /* box side 1 */
                const double dx[3] = {x[a][0] - y[0], x[a][1] - y[1], x[a][2] - y[2]};
                const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
                if (r2 < Hm * Hm) {
                    double W, dW;
                    kernel_eval(sqrt(r2), 1.0 / H[a], &W, &dW);
                    *Wsum += W;
                    n++;
                }
            }
    return n;
}

/* Run the loop on the particles in an open or periodic unit box and compare with brute force. */
static void check_box(int periodic)
{
    const char *box = periodic ? "periodic" : "open";
    struct particles P;
    make_particles(&P);
    double (*x0)[3] = malloc(N * sizeof *x0), *H0 = malloc(N * sizeof *H0);
    memcpy(x0, P.pos, N * sizeof *x0);
    memcpy(H0, P.H, N * sizeof *H0);
    double hmax = 0.0;
    for (size_t i = 0; i < N; i++) hmax = fmax(hmax, P.H[i]);
    const double width = hmax * (1.0 + 1e-9); /* as the driver lays out fixed supports */

    /* cells and ghosts as the driver's prepare_neighbours makes them */
    struct domain D;
    struct cell_grid G;
    memset(&G, 0, sizeof G);
    domain_init(&D, MPI_COMM_WORLD, periodic, 1.0, &P);
    domain_decompose(&D, &P, NULL);
    double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {1.0, 1.0, DIM == 3 ? 1.0 : 0.0};
    for (int k = 0; k < DIM; k++) lo[k] -= width, hi[k] += width;
    cells_setup(&G, lo, hi, width, P.n_local);
    cells_sort_local(&G, &P);
    domain_build_ghosts(&D, &P, width, &G);
    char name[128];
    snprintf(name, sizeof name, "%s box: ghosts only when periodic (%zu)", box, P.n_ghost);
    check_true(name, periodic ? P.n_ghost > 0 : P.n_ghost == 0);

    struct visits V = {&P, calloc((size_t)N * N, sizeof(int)), calloc((size_t)N * N, sizeof(int)),
                       calloc(P.n_local + P.n_ghost, sizeof(double))};
    const struct neighbour_loop L = {&G, &P, &V, NULL, NULL, NULL, NULL, NULL, NULL};
    NEIGHBOUR_LOOP(&L, record_pair, 0);

    /* every unordered pair of IDs against brute force */
    int wrong_count = 0, wrong_both = 0, nint = 0, nimage = 0;
    for (size_t a = 0; a < N; a++)
        for (size_t b = a + 1; b < N; b++) {
            double Wab, Wba;
            const int n = brute_pair(x0, H0, a, b, periodic, &Wab);
            brute_pair(x0, H0, b, a, periodic, &Wba);
            const int ab = V.count[a * N + b], ba = V.count[b * N + a];
            const int bab = V.both[a * N + b], bba = V.both[b * N + a];
            const double dx0 = x0[a][0] - x0[b][0], dx1 = x0[a][1] - x0[b][1], dx2 = x0[a][2] - x0[b][2];
            const double Hm = H0[a] > H0[b] ? H0[a] : H0[b];
            const int direct = dx0 * dx0 + dx1 * dx1 + dx2 * dx2 < Hm * Hm;
            nint += n > 0;
            if (n > 1) wrong_count++; /* supports below half the box: one image at most */
            if (n == 0) {
                wrong_count += ab + ba != 0;
            } else if (direct) { /* local-local: once, from either end, with both = 1 */
                wrong_count += ab + ba != 1;
                wrong_both += bab + bba != 1;
            } else { /* through an image: once from each end, both = 0 */
                nimage++;
                wrong_count += ab != 1 || ba != 1;
                wrong_both += bab + bba != 0;
            }
        }
    snprintf(name, sizeof name, "%s box: %d interacting pairs (%d through images)", box, nint, nimage);
    check_true(name, nint > 5 * N && (periodic ? nimage > 0 : nimage == 0));
    snprintf(name, sizeof name, "%s box: pairs visited other than once per end", box);
    check_small(name, wrong_count, 0);
    snprintf(name, sizeof name, "%s box: pairs with the wrong both", box);
    check_small(name, wrong_both, 0);

    /* the constructed pairs: exactly at the radius no visit, one ulp inside one */
    int exact_wrong = 0;
    for (int p = 0; p < N_EXACT; p++) {
        const size_t a = N_RANDOM + 2 * (size_t)p, b = a + 1;
        const int visits = V.count[a * N + b] + V.count[b * N + a];
        const int want = p % 2 == 0 ? 0 : (p >= 4 ? (periodic ? 2 : 0) : 1);
        exact_wrong += visits != want;
    }
    snprintf(name, sizeof name, "%s box: pairs at the support radius (r = H: out, r < H: in)", box);
    check_small(name, exact_wrong, 0);

    /* kernel sums: the loop's omega_i against the brute-force sum over all j */
    double err = 0.0;
    for (size_t i = 0; i < P.n_local; i++) {
        const size_t a = P.id[i];
        double sum = 0.0;
        for (size_t b = 0; b < N; b++) {
            if (b == a) continue;
            double W;
            brute_pair(x0, H0, a, b, periodic, &W);
            sum += W;
        }
        err = fmax(err, fabs(V.wsum[i] - sum) / fmax(sum, 1e-300));
    }
    snprintf(name, sizeof name, "%s box: kernel sum omega_i, largest relative error", box);
    check_small(name, err, 1e-12);

    /* the batched loop (NEIGHBOUR_LOOP_BATCHED, as the MFM force runs): the same visits, and
     * the same sums to the bit, because the pairs come in the same order */
    struct visits VB = {&P, calloc((size_t)N * N, sizeof(int)), calloc((size_t)N * N, sizeof(int)),
                        calloc(P.n_local + P.n_ghost, sizeof(double))};
    const struct neighbour_loop LB = {&G, &P, &VB, NULL, NULL, NULL, NULL, NULL, NULL};
    NEIGHBOUR_LOOP_BATCHED(&LB, record_pair, record_batch, 0);
    int batch_diff = 0;
    for (size_t k = 0; k < (size_t)N * N; k++) batch_diff += V.count[k] != VB.count[k] || V.both[k] != VB.both[k];
    for (size_t i = 0; i < P.n_local; i++) batch_diff += V.wsum[i] != VB.wsum[i];
    snprintf(name, sizeof name, "%s box: batched loop, visits or sums that differ from pair by pair", box);
    check_small(name, batch_diff, 0);
    free(VB.count), free(VB.both), free(VB.wsum);
    check_replay(box, &G, &P);

    free(V.count), free(V.both), free(V.wsum), free(x0), free(H0);
    cells_free(&G);
    domain_free(&D);
    particles_free(&P);
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    srand(12345);
    check_box(0);
    srand(12345);
    check_box(1);
    srand(12345);
    check_clump();
    check_bits();
    check_mask();
    MPI_Finalize();
    return check_status();
}
