/* The force computation of a step: the cell grid and ghosts, the neighbour loops (density,
 * the walls' state with BOX_BND_PARTICLES, gradients, force) with the per-pair work of the
 * compiled-in method and modules,
 * the modules' per-particle hooks around each loop, and the check that every value is finite.
 * The one place where the pair functions meet the neighbour loop (src/neighbour_loop.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"
#include "gravity.h"
#include "hydro/hydro.h"
#include "kernel.h"
#include "mpiutil.h"
#include "neighbour_loop.h"
#include "pair.h"
#include "pair_batch.h"
#include "sim.h"
#include "surface_tension/surface_tension.h"
#include "timebins.h"
#include "walls.h"

/* 1/H of every local and ghost slot, for the pair loops (a division per particle, not per pair),
 * filled by each density pass for the loops up to the next one, and whether they are all the same
 * (S->H_inv_all: the batches then evaluate one kernel a pair, src/pair_batch.h). */
static void sim_fill_H_inv(struct sim *S)
{
    const size_t n = S->P.n_local + S->P.n_ghost;
    S->H_inv = mpi_scratch_grow(S->H_inv, &S->H_inv_cap, (n + 1) * sizeof *S->H_inv, "1/H of the particle slots");
    const double first = n > 0 ? 1.0 / S->P.H[0] : 0.0;
    int differ = 0;
#ifdef OPENMP
#pragma omp parallel for reduction(| : differ)
#endif
    for (size_t i = 0; i < n; i++) {
        S->H_inv[i] = 1.0 / S->P.H[i];
        differ |= S->H_inv[i] != first;
    }
    S->H_inv_all = differ ? 0.0 : first;
}

/* The positions and H of every local and ghost slot by component, for the density pass's
 * candidate test (src/neighbour_loop.h). */
static void sim_fill_coords(struct sim *S)
{
    if (!S->coords) {
        S->coords = calloc(1, sizeof *S->coords);
        if (!S->coords) {
            fprintf(stderr, "error: out of memory for the candidate coordinates\n");
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
    }
    neighbour_coords_fill(S->coords, &S->P, S->P.n_local + S->P.n_ghost);
}

/* Each local particle's work for the decomposition, started at its own (SIM_PARTICLE_WORK): the
 * density pass's recording adds the pairs each heads. Only with several ranks (NULL with one). */
static double *sim_start_work(struct sim *S)
{
    if (S->nranks == 1) return NULL;
    const size_t n = S->P.n_local;
    S->work = mpi_scratch_grow(S->work, &S->work_cap, (n + 1) * sizeof *S->work, "the particles' work");
    for (size_t i = 0; i < n; i++) S->work[i] = SIM_PARTICLE_WORK;
    return S->work;
}

/* One pair_bits per unit of the neighbour loop on the current grid (src/neighbour_loop.h). */
static void sim_reserve_pair_bits(struct sim *S)
{
    const int n = neighbour_loop_units(&S->G);
    if (n <= S->nbits) return;
    struct pair_bits *b = realloc(S->bits, (size_t)n * sizeof *b);
    if (!b) {
        fprintf(stderr, "error: out of memory for the pair bits of %d loop units\n", n);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    for (int k = S->nbits; k < n; k++) b[k] = (struct pair_bits){NULL, 0, 0};
    S->bits = b;
    S->nbits = n;
}

void sim_free_neighbour_scratch(struct sim *S)
{
    if (S->coords) neighbour_coords_free(S->coords);
    free(S->coords);
    S->coords = NULL;
    for (int k = 0; k < S->nbits; k++) free(S->bits[k].w);
    free(S->bits);
    S->bits = NULL;
    S->nbits = 0;
}

/* The loops of a step; LOOP_WALL: the wall particles' state from the fluid (BOX_BND_PARTICLES,
 * src/walls.h). */
enum loop_kind { LOOP_DENSITY, LOOP_WALL, LOOP_GRADIENT, LOOP_FORCE, LOOP_LIMIT };

#ifdef INDIVIDUAL_TIMESTEPS
/* The limiter on pair (i, j): each moves to at most one bin slower than the other (bins only fall,
 * and repeated sweeps reach k_i = min over j of k_j + hops(i, j) whatever the order of the pairs, so
 * at any thread count), and both are marked (P->need = 1) where their bins then differ: the marks of
 * a sweep that moved nobody are those of the final bins. */
static inline __attribute__((always_inline)) void limit_pair(struct sim *S, size_t i, size_t j, int both)
{
    struct particles *P = &S->P;
    int moved = 0;
    if (P->bin[i] > P->bin[j] + 1) P->bin[i] = P->bin[j] + 1, moved = 1;
    if (both && P->bin[j] > P->bin[i] + 1) P->bin[j] = P->bin[i] + 1, moved = 1;
    if (P->bin[i] != P->bin[j]) {
        P->need[i] = 1;
        if (both) P->need[j] = 1;
    }
    if (moved) {
#ifdef OPENMP
#pragma omp atomic write
#endif
        S->tb_changed = 1;
    }
}

/* A pair of the force loop two or more bins apart breaks the cycle's bookkeeping (its slower member
 * would take the impulse over the wrong step): noted, with the slower member (where it is local) and
 * the bin it may take when the rolled-back cycle runs again (one above the faster's). Rare: the
 * record is kept under a lock. */
static void note_violation(struct sim *S, size_t slow, int bin, int local)
{
#ifdef OPENMP
#pragma omp critical(mfmsph_bin_caps)
#endif
    {
        S->tb_violation = 1;
        if (local) timebins_add_cap(S, S->P.id[slow], bin);
    }
}

static inline __attribute__((always_inline)) void check_bins_pair(struct sim *S, size_t i, size_t j, int both)
{
    const int d = S->P.bin[i] - S->P.bin[j];
    if (d > 1) note_violation(S, i, S->P.bin[j] + 1, 1);
    if (d < -1) note_violation(S, j, S->P.bin[i] + 1, both);
}
#endif

/* The force of a pair with a wall particle in it (BOX_BND_PARTICLES): a wall face, the fluid's
 * curvature seeing the mirrored colour; two walls do not interact. Returns 1 where the pair had
 * a wall (and is done), 0 for a fluid pair (always, without walls). */
static inline __attribute__((always_inline)) int wall_force_pair(struct sim *S, size_t i, size_t j,
                                                                 const struct pair_geom *g, int both)
{
#ifdef BOX_BND_PARTICLES
    struct particles *P = &S->P;
    if (!walls_pair_has_wall(P, i, j)) return 0;
    if (walls_is_wall(P, i) && walls_is_wall(P, j)) return 1;
    hydro_wall_force_pair(P, &S->rp, i, j, g, both);
    surften_force_pair(P, &S->rp, S->st, i, j, g, both);
    return 1;
#else
    (void)S, (void)i, (void)j, (void)g, (void)both;
    return 0;
#endif
}

/* The per-pair work of each loop (a neighbour_pair_fn, src/neighbour_loop.h); `kind` is a
 * constant at every call, so the switch folds away when the loop is inlined. */
static inline __attribute__((always_inline)) void pair_interact(void *ctx, int kind, size_t i, size_t j,
                                                                const double dx[3], double r2, int both)
{
    struct sim *S = ctx;
    struct particles *P = &S->P;
#ifdef INDIVIDUAL_TIMESTEPS
    if (kind == LOOP_LIMIT) {
        limit_pair(S, i, j, both);
        return;
    }
    if (kind == LOOP_FORCE) check_bins_pair(S, i, j, both);
#endif
    /* without the method's gradients the loop is surface tension's, and most of its pairs (those
     * within one phase) add nothing: skipped before their geometry is computed */
    if (kind == LOOP_GRADIENT && !HYDRO_HAS_GRADIENT_LOOP && !surften_gradient_pair_has_terms(P, i, j)) return;
    struct pair_geom g;
    pair_geom_make_inv(dx, r2, S->H_inv[i], S->H_inv[j], &g);
    switch (kind) {
    case LOOP_DENSITY:
        P->wsum[i] += g.Wi;
        if (both) P->wsum[j] += g.Wj;
        if (S->rp.DesNumNgb > 0.0) { /* only the smoothing-length iteration needs d omega / dH */
            P->dwsum_dH[i] += kernel_dW_dH(g.r, S->H_inv[i]);
            if (both) P->dwsum_dH[j] += kernel_dW_dH(g.r, S->H_inv[j]);
        }
        hydro_density_pair(P, &S->rp, i, j, &g, both);
        break;
    case LOOP_WALL:
#ifdef BOX_BND_PARTICLES
        walls_extrapolation_pair(S->mparams[MODULE_WALLS], P, i, j, &g, both, hydro_wall_noslip_fraction);
#endif
        break;
    case LOOP_GRADIENT:
        hydro_gradient_pair(P, &S->rp, i, j, &g, both);
        surften_gradient_pair(P, &S->rp, S->st, i, j, &g, both); /* walls carry the mirrored colour */
        break;
    case LOOP_FORCE:
        if (wall_force_pair(S, i, j, &g, both)) break;
        hydro_force_pair(P, &S->rp, i, j, &g, both);
        surften_force_pair(P, &S->rp, S->st, i, j, &g, both);
        break;
    }
}

/* The method's fluxes of every pair of batch f at once (its geometry first). */
static inline __attribute__((always_inline)) void batch_fluxes(struct sim *S, struct pair_batch *f)
{
    pair_batch_pad(f);
    pair_batch_geom(f, S->H_inv, S->H_inv_all);
    hydro_force_batch(&S->P, &S->rp, f);
}

/* The sums of pair m of batch f (batch_fluxes done), as pair_interact adds a fluid pair's. */
static inline __attribute__((always_inline)) void batch_apply(struct sim *S, const struct pair_batch *f, int m,
                                                              int both)
{
    struct pair_geom g;
#ifdef INDIVIDUAL_TIMESTEPS
    check_bins_pair(S, f->i[m], f->j[m], both);
#endif
    pair_batch_get(f, m, &g);
    hydro_force_apply(&S->P, &S->rp, f, m, &g, both);
    /* most pairs have no curvature terms: tested here, where it inlines, before the call */
    if (surften_force_pair_has_terms(&S->P, f->i[m], f->j[m]))
        surften_force_pair(&S->P, &S->rp, S->st, f->i[m], f->j[m], &g, both);
}

/* The gradient loop's work on batch b, for a method whose gradients run batched
 * (HYDRO_GRADIENT_BATCHED): the batch's geometry, the method's sums of every pair (added in
 * the pairs' order), then surface tension's colour-gradient terms in the same order. The two
 * add to sums of their own, so each sum gets what pair_interact adds, in its order, to the bit;
 * walls change nothing here (a wall particle is a neighbour like any other in this loop). */
static inline __attribute__((always_inline)) void gradient_batch(struct sim *S, struct pair_batch *b, int both)
{
    struct particles *P = &S->P;
    pair_batch_pad(b);
    pair_batch_geom(b, S->H_inv, S->H_inv_all);
    hydro_gradient_batch(P, &S->rp, b, both);
    for (int k = 0; k < b->n; k++) {
        if (!surften_gradient_pair_has_terms(P, b->i[k], b->j[k])) continue;
        struct pair_geom g;
        pair_batch_get(b, k, &g);
        surften_gradient_pair(P, &S->rp, S->st, b->i[k], b->j[k], &g, both);
    }
}

/* The density pass's work on batch b, for a method whose density terms run batched
 * (HYDRO_DENSITY_BATCHED): r and both kernel values of all lanes at once (with dW/dH of both for
 * the smoothing-length iteration), then the kernel sums and the method's terms of each pair in the
 * pairs' order, as pair_interact adds them: the same bits. */
static inline __attribute__((always_inline)) void density_batch(struct sim *S, struct pair_batch *b, int both)
{
    struct particles *P = &S->P;
    const int with_dH = S->rp.DesNumNgb > 0.0;
    pair_batch_pad(b);
    pair_batch_kernels(b, S->H_inv, S->H_inv_all, with_dH);
    /* the first particle's kernel sum is kept in a register over its run of pairs (a pair's j is never
     * its i, so nothing else adds to it meanwhile): the same additions in the same order */
    size_t cur = b->i[0];
    double s = P->wsum[cur];
    for (int k = 0; k < b->n; k++) {
        const size_t i = b->i[k], j = b->j[k];
        if (i != cur) {
            P->wsum[cur] = s;
            cur = i;
            s = P->wsum[i];
        }
        s += b->Wi[k];
        if (both) P->wsum[j] += b->Wj[k];
    }
    P->wsum[cur] = s;
    if (with_dH)
        for (int k = 0; k < b->n; k++) {
            P->dwsum_dH[b->i[k]] += b->dWi[k];
            if (both) P->dwsum_dH[b->j[k]] += b->dWj[k];
        }
    hydro_density_batch(P, &S->rp, b, both);
}

/* The work of the batched loops on a batch of pairs (a neighbour_batch_fn): the density pass's
 * (density_batch), the gradient
 * loop's (gradient_batch), or the force loop's for a method whose force runs batched
 * (HYDRO_FORCE_BATCHED): the method's fluxes all at once, then each pair's sums
 * in the order the pairs were met, as pair_interact adds them. With walls the batch's fluxes
 * are those of its fluid pairs only (gathered into a batch of their own), and a pair with a
 * wall takes the wall face in its place in the order. */
static inline __attribute__((always_inline)) void pair_interact_batch(void *ctx, int kind, struct pair_batch *b,
                                                                      int both)
{
    struct sim *S = ctx;
    if (kind == LOOP_DENSITY) {
        density_batch(S, b, both);
        b->n = 0;
        return;
    }
    if (kind == LOOP_GRADIENT) {
        gradient_batch(S, b, both);
        b->n = 0;
        return;
    }
#ifdef BOX_BND_PARTICLES
    const struct particles *P = &S->P;
    struct pair_batch fluid;
    fluid.n = 0;
    for (int k = 0; k < b->n; k++)
        if (!walls_pair_has_wall(P, b->i[k], b->j[k])) {
            const double dx[3] = {b->dx[0][k], b->dx[1][k], pair_batch_dz(b, k)};
            pair_batch_add(&fluid, b->i[k], b->j[k], dx, b->r2[k]);
        }
    if (fluid.n > 0) batch_fluxes(S, &fluid);
    for (int k = 0, m = 0; k < b->n; k++) {
        const size_t i = b->i[k], j = b->j[k];
        if (walls_pair_has_wall(P, i, j)) {
            const double dx[3] = {b->dx[0][k], b->dx[1][k], pair_batch_dz(b, k)};
            struct pair_geom g;
            pair_geom_make_inv(dx, b->r2[k], S->H_inv[i], S->H_inv[j], &g);
            wall_force_pair(S, i, j, &g, both);
        } else {
            batch_apply(S, &fluid, m++, both);
        }
    }
#else
    batch_fluxes(S, b);
    for (int k = 0; k < b->n; k++) batch_apply(S, b, k, both);
#endif
    b->n = 0;
}

/* The method's neighbour loop of KIND (a constant) in MODE, its pairs to pair_interact_batch where
 * the method runs that loop BATCHED (a constant too), else to pair_interact one by one. */
#define SIM_LOOP(L, BATCHED, KIND, MODE)                                                                               \
    do {                                                                                                               \
        if (BATCHED)                                                                                                   \
            NEIGHBOUR_LOOP_MODE(L, pair_interact, pair_interact_batch, KIND, MODE);                                    \
        else                                                                                                           \
            NEIGHBOUR_LOOP_MODE(L, pair_interact, NULL, KIND, MODE);                                                   \
    } while (0)

/* Run the neighbour loop of `kind` with pair_interact. Each case names its kind as a
 * constant inside its own parallel region, so that every outlined region inlines the
 * pair work of one kind (one region taking the kind as a variable kept the per-pair
 * switch and lost the inlining). */
static inline __attribute__((always_inline)) void sim_neighbour_loop(struct sim *S, enum loop_kind kind)
{
    if (kind == LOOP_DENSITY) { /* H stays as it is until the next density pass */
        sim_fill_H_inv(S);
        sim_reserve_pair_bits(S);
        sim_fill_coords(S);
    }
    if (kind == LOOP_GRADIENT) hydro_gradient_prepare(&S->P, &S->rp);
    if (kind == LOOP_FORCE) hydro_force_prepare(&S->P, &S->rp);
    struct neighbour_loop L = {&S->G, &S->P, S, S->bits, S->coords, NULL, NULL, NULL, NULL};
    if (kind == LOOP_DENSITY) L.work = sim_start_work(S);
#ifdef INDIVIDUAL_TIMESTEPS
    L.live = kind == LOOP_GRADIENT ? S->live_gradient : kind == LOOP_FORCE ? S->live_force : NULL;
    if (kind == LOOP_FORCE && S->tb_cross) L.cross = S->P.bin;
    if (L.live) { /* which cells have a live particle, so that the replay skips the pairs of those without */
        const size_t ncell = (size_t)S->G.n[0] * S->G.n[1] * S->G.n[2];
        S->cell_live = mpi_scratch_grow(S->cell_live, &S->cell_live_cap, ncell, "the cells' live flags");
        neighbour_cells_live(&S->G, L.live, S->cell_live);
        L.cell_live = S->cell_live;
    }
#endif
    /* the density pass tests the candidates and records the outcomes; the loops after it in
     * the same force computation (same cells, positions and H) replay them */
    switch (kind) {
    case LOOP_DENSITY:
        SIM_LOOP(&L, HYDRO_DENSITY_BATCHED, LOOP_DENSITY, NEIGHBOUR_RECORD);
        S->work_valid = L.work != NULL;
        break;
    case LOOP_WALL: NEIGHBOUR_LOOP_MODE(&L, pair_interact, NULL, LOOP_WALL, NEIGHBOUR_REPLAY); break;
    case LOOP_GRADIENT: SIM_LOOP(&L, HYDRO_GRADIENT_BATCHED, LOOP_GRADIENT, NEIGHBOUR_REPLAY); break;
    case LOOP_FORCE: SIM_LOOP(&L, HYDRO_FORCE_BATCHED, LOOP_FORCE, NEIGHBOUR_REPLAY); break;
    case LOOP_LIMIT: NEIGHBOUR_LOOP_MODE(&L, pair_interact, NULL, LOOP_LIMIT, NEIGHBOUR_REPLAY); break;
    }
}

/* Cell grid over this rank's particles and ghosts within S->width, locals and ghosts sorted. */
void sim_prepare_neighbours(struct sim *S)
{
    struct particles *P = &S->P;
    double t0 = MPI_Wtime();
    P->n_ghost = 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
#ifdef OPENMP /* min and max: the same at any thread count */
#pragma omp parallel for reduction(min : lo[:3]) reduction(max : hi[:3])
#endif
    for (size_t i = 0; i < P->n_local; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = dmin(lo[k], P->pos[i][k]);
            hi[k] = dmax(hi[k], P->pos[i][k]);
        }
    if (P->n_local == 0)
        for (int k = 0; k < 3; k++) lo[k] = hi[k] = 0.0;
    for (int k = 0; k < DIM; k++) {
        lo[k] -= S->width;
        hi[k] += S->width;
    }
    cells_setup(&S->G, lo, hi, S->width, P->n_local);
    cells_sort_local(&S->G, P);
    timer_add(S, T_CELLS, t0);
    t0 = MPI_Wtime();
    domain_build_ghosts(&S->D, P, S->width, &S->G); /* sorted by cell as they are placed */
    timer_add(S, T_GHOSTS, t0);
}

/* One density pass: kernel sums of every local particle. */
void sim_density_pass(struct sim *S)
{
    struct particles *P = &S->P;
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) {
        double W0, dW0;
        kernel_eval(0.0, 1.0 / P->H[i], &W0, &dW0);
        P->wsum[i] = W0; /* self contribution */
        P->dwsum_dH[i] = kernel_dW_dH(0.0, 1.0 / P->H[i]);
    }
    sim_run_hook(S, HOOK_INIT_DENSITY);
    sim_neighbour_loop(S, LOOP_DENSITY);
}

/* Gradient loop (MFM gradients, colour gradients), when a module asks for one. */
static void gradients(struct sim *S)
{
    if (!sim_gradient_loop()) return;
    struct particles *P = &S->P;
    const double t0 = MPI_Wtime();
    sim_run_hook(S, HOOK_INIT_GRADIENT);
#ifdef INDIVIDUAL_TIMESTEPS
    S->live_gradient = S->tb_partial ? P->need : NULL; /* the gradients the active particles' fluxes read */
#endif
    sim_neighbour_loop(S, LOOP_GRADIENT);
#ifdef INDIVIDUAL_TIMESTEPS
    S->live_gradient = NULL;
#endif
    sim_run_hook(S, HOOK_END_GRADIENT);
    timer_add(S, T_GRADIENT, t0);
    const double tg = MPI_Wtime();
    domain_refresh_ghosts(&S->D, P, PARTICLES_REFRESHED);
    timer_add(S, T_GHOSTS, tg);
}

/* The wall particles' pressure, density and no-slip velocity from the fluid (src/walls.h),
 * between the density loop and the loops that read them, with the body force's head. */
static void wall_state(struct sim *S)
{
#ifdef BOX_BND_PARTICLES
    struct particles *P = &S->P;
    struct walls *Wl = S->mparams[MODULE_WALLS];
    const struct gravity_params *grav = S->mparams[MODULE_GRAVITY];
    const double none[3] = {0.0, 0.0, 0.0};
    const double t0 = MPI_Wtime();
    walls_init_extrapolation(Wl, P, grav ? grav->g : none);
    sim_neighbour_loop(S, LOOP_WALL);
PARALLEL_FOR
    for (size_t i = 0; i < P->n_local; i++) walls_end_extrapolation(Wl, P, &S->rp, i);
    timer_add(S, T_DENSITY, t0);
    const double tg = MPI_Wtime();
    domain_refresh_ghosts(&S->D, P, PARTICLES_ALL); /* a wall's velocity and phase changed too */
    timer_add(S, T_GHOSTS, tg);
#else
    (void)S;
#endif
}

#ifdef INDIVIDUAL_TIMESTEPS
/* Room for the accelerations of the n local particles in S->acc_keep. */
static void reserve_acc_keep(struct sim *S, size_t n)
{
    S->acc_keep = mpi_scratch_grow(S->acc_keep, &S->acc_keep_cap, n * sizeof *S->acc_keep, "the kept accelerations");
}
#endif

/* Force loop: accelerations of every local particle. With INDIVIDUAL_TIMESTEPS the shares of
 * pairs with a faster neighbour go to acc_fast (zeroed here), and in a partial computation only
 * the pairs with an active member run: an inactive particle keeps the acc of its step. */
static void forces(struct sim *S)
{
    const double t0 = MPI_Wtime();
#ifdef INDIVIDUAL_TIMESTEPS
    struct particles *P = &S->P;
    const size_t n = P->n_local;
    if (S->tb_partial) reserve_acc_keep(S, n);
PARALLEL_FOR
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) {
            if (S->tb_partial) S->acc_keep[i][k] = P->acc[i][k];
            if (!S->tb_partial || P->need[i]) P->acc_fast[i][k] = 0.0; /* the others keep their faster
                                                                         neighbours' last sub-step's */
        }
    }
    S->live_force = S->tb_partial ? P->active : NULL;
#endif
    sim_run_hook(S, HOOK_INIT_FORCE);
    sim_neighbour_loop(S, LOOP_FORCE);
    sim_run_hook(S, HOOK_END_FORCE);
#ifdef INDIVIDUAL_TIMESTEPS
    S->live_force = NULL;
    if (S->tb_partial) {
PARALLEL_FOR
        for (size_t i = 0; i < n; i++)
            if (!P->active[i])
                for (int k = 0; k < 3; k++) P->acc[i][k] = S->acc_keep[i][k];
    }
#endif
    timer_add(S, T_FORCE, t0);
}

#ifdef INDIVIDUAL_TIMESTEPS
void sim_timebins_limit(struct sim *S)
{
    const double t0 = MPI_Wtime();
    struct particles *P = &S->P;
    const size_t n = P->n_local + P->n_ghost;
    for (int changed = 1; changed;) { /* sweeps until no particle moves on any rank */
        domain_refresh_ghost_field(&S->D, P, P->bin, sizeof *P->bin);
        memset(P->need, 0, n);
        S->tb_changed = 0;
        sim_neighbour_loop(S, LOOP_LIMIT);
        MPI_Allreduce(&S->tb_changed, &changed, 1, MPI_INT, MPI_MAX, S->comm);
    }
    /* the ghosts' bins are their owners' (the last sweep moved none) */
    timer_add(S, T_TIMESTEP, t0);
}

void sim_timebins_reclassify(struct sim *S)
{
    const double t0 = MPI_Wtime();
    struct particles *P = &S->P;
    const size_t n = P->n_local;
    reserve_acc_keep(S, n);
    /* the total of every pair's share (the last computation's split by the bins it had) */
PARALLEL_FOR
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) {
            S->acc_keep[i][k] = P->acc[i][k] + P->acc_fast[i][k];
            P->acc_fast[i][k] = 0.0;
        }
    /* the pairs of two bins (of the particles the limiter marked as having such a pair): their
     * shares are routed again by the current bins, and acc is what is left of the total */
    sim_run_hook(S, HOOK_INIT_FORCE); /* the methods' per-loop set-up (MFM's face tables: a resumed run has
                                         had no force loop yet) */
    S->live_force = P->need;
    S->tb_cross = 1;
    sim_neighbour_loop(S, LOOP_FORCE);
    S->tb_cross = 0;
    S->live_force = NULL;
PARALLEL_FOR
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) P->acc[i][k] = S->acc_keep[i][k] - P->acc_fast[i][k];
    timer_add(S, T_FORCE, t0);
}
#endif

/* The quantities a step computes, in the order it computes them. */
static const char *const STEP_QUANTITY[] = {"position", "smoothing length", "density", "pressure", "acceleration",
                                             "velocity"};
enum { N_STEP_QUANTITY = sizeof STEP_QUANTITY / sizeof STEP_QUANTITY[0] };

/* 1 where x is infinite or NaN (every exponent bit set), else 0, without a branch. */
static inline uint64_t nonfinite_bit(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return ((u >> 52) & 0x7ff) == 0x7ff;
}

/* Bit q set where particle i's quantity STEP_QUANTITY[q] is not finite (the density: or not
 * positive), without a branch: OR-ed over all particles it is one vectorised pass for the common
 * case, and its lowest bit names a particle's first failure. */
static inline uint64_t nonfinite_quantities(const struct particles *P, size_t i)
{
    uint64_t pos = 0, acc = 0, vel = 0;
    for (int k = 0; k < 3; k++) {
        pos |= nonfinite_bit(P->pos[i][k]);
        acc |= nonfinite_bit(P->acc[i][k]);
        vel |= nonfinite_bit(P->vel[i][k]);
    }
    const uint64_t rho = nonfinite_bit(P->rho[i]) | (uint64_t)!(P->rho[i] > 0.0);
    return pos | nonfinite_bit(P->H[i]) << 1 | rho << 2 | nonfinite_bit(P->pressure[i]) << 3 | acc << 4 | vel << 5;
}
_Static_assert(N_STEP_QUANTITY == 6, "nonfinite_quantities has a bit for each quantity");

/* Any non-finite value among the particles stops the run, naming step, particle and
 * quantity. The particle named is one whose failure comes earliest in the step's chain
 * (an infinite pressure, not the NaN accelerations it gives its neighbours), on any rank. */
static int check_finite(struct sim *S)
{
    const struct particles *P = &S->P;
    int first = N_STEP_QUANTITY;
    size_t i = 0;
    uint64_t any = 0;
#ifdef OPENMP
#pragma omp parallel for reduction(| : any)
#endif
    for (size_t j = 0; j < P->n_local; j++) any |= nonfinite_quantities(P, j);
    if (any) /* the particle whose failure comes first */
        for (size_t j = 0; j < P->n_local && first > 0; j++) {
            const uint64_t bad = nonfinite_quantities(P, j);
            if (bad && __builtin_ctzll(bad) < first) first = __builtin_ctzll(bad), i = j;
        }
    int global_first;
    MPI_Allreduce(&first, &global_first, 1, MPI_INT, MPI_MIN, S->comm);
    if (global_first == N_STEP_QUANTITY) return 0;
    const int mine = first == global_first;
    struct run_failure F = {.kind = FAILURE_NONFINITE};
    if (mine) {
        /* a summary of the neighbours, by brute force: this is the failure path */
        int nngb = 0, nother = 0;
        double rmin = INFINITY;
        for (size_t j = 0; j < P->n_local + P->n_ghost; j++) {
            if (j == i) continue;
            double r2 = 0.0;
            for (int k = 0; k < 3; k++) r2 += (P->pos[i][k] - P->pos[j][k]) * (P->pos[i][k] - P->pos[j][k]);
            if (r2 < P->H[i] * P->H[i]) {
                nngb++;
                nother += P->phase[j] != P->phase[i];
                rmin = fmin(rmin, sqrt(r2));
            }
        }
        F.has_particle = 1;
        F.particle_id = (unsigned long long)P->id[i];
        snprintf(F.quantity, sizeof F.quantity, "%s", STEP_QUANTITY[first]);
        snprintf(F.message, sizeof F.message,
                 "step %ld, t = %.9g: particle ID %llu has a non-finite %s (x = %g %g %g, v = %g %g %g, a = %g %g %g, "
                 "rho = %g, p = %g, H = %g, phase %d; %d neighbours, %d of another phase, nearest at %g)",
                 S->step, S->t, (unsigned long long)P->id[i], STEP_QUANTITY[first], P->pos[i][0], P->pos[i][1],
                 P->pos[i][2], P->vel[i][0], P->vel[i][1], P->vel[i][2], P->acc[i][0], P->acc[i][1], P->acc[i][2],
                 P->rho[i], P->pressure[i], P->H[i], P->phase[i], nngb, nother, rmin);
    }
    return sim_fail_run(S, mine, &F);
}

void sim_neighbour_state(struct sim *S)
{
    sim_prepare_neighbours(S);
    sim_density(S);
    double tg = MPI_Wtime();
    domain_refresh_ghosts(&S->D, &S->P, PARTICLES_REFRESHED);
    timer_add(S, T_GHOSTS, tg);
    wall_state(S);
    gradients(S);
}

/* Density, gradients and forces at the current positions; 0 or the exit status of a failure. */
int sim_compute_forces(struct sim *S)
{
    sim_neighbour_state(S);
    forces(S);
    S->ghost_sum += (double)S->P.n_ghost;
    S->nforce++;
    return check_finite(S);
}
