/* MFM's batched density terms, gradient sums and force (hydro/mfm/mfm_batch.c, src/pair_batch.h)
 * against the pair functions. Density and gradients: every pair added once by
 * hydro_density_pair / hydro_gradient_pair and once through batches (pair_batch_kernels and
 * hydro_density_batch; mfm_gradient_batch), with `both` switching between runs of first
 * particles as it does between the neighbour loop's cell pairs; the raw sums must be the same
 * bytes, and the batch's r, W and dW/dH those of the pair geometry. Each comparison runs with
 * smoothing lengths that differ and, for one speed, with one smoothing length for all (the batches'
 * one-kernel path, H_inv_all of src/pair_batch.h).
 * Force:
 * on a jittered lattice, one phase and liquid | gas at density ratio 1000, with velocities
 * from subsonic to several times the liquid's sound speed (so that strong waves, impedances
 * beyond their series and first-order faces all occur), every pair is run once through
 * hydro_force_pair and once through batches (collected in the same order, padded, their
 * geometry from pair_batch_geom, fluxes from hydro_force_batch, sums from
 * hydro_force_apply). The accelerations and the batch geometry must agree to the bit, and
 * both the vector path and the scalar redo path must have been taken. */
#include <stdio.h>
#include "check.h"
#include "mfm_testutil.h"

/* The batches' H_inv_all (src/pair_batch.h): 1/H where the case gives every particle the same H, else 0. */
static double batch_H_inv_all;

/* Largest |a_batch - a_pair| over all particles and components, and the same for the
 * geometry of every pair; counts of the lanes that took each path in *nfast, *nredo. */
static void compare(struct particles *P, const struct run_params *rp, double *acc_diff, double *geom_diff,
                    long *nfast, long *nredo)
{
    const size_t n = P->n_local;
    test_forces(P, rp);
    double (*ref)[3] = malloc(n * sizeof *ref);
    double *H_inv = malloc(n * sizeof *H_inv);
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) ref[i][k] = P->acc[i][k];
        H_inv[i] = 1.0 / P->H[i];
    }
    for (size_t i = 0; i < n; i++) hydro_init_force(P, rp, i);
    hydro_force_prepare(P, rp); /* as the engine does once before each force loop (hydro/hydro.h) */
    static struct pair_batch b;
    b.n = 0;
    *geom_diff = 0.0;
    *nfast = *nredo = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j <= n; j++) {
            const int last = i == n - 1 && j == n;
            if (j < n && test_interacts(P, i, j)) {
                double dx[3];
                for (int k = 0; k < 3; k++) dx[k] = P->pos[i][k] - P->pos[j][k];
                pair_batch_add(&b, i, j, dx, dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
            }
            if ((b.n == PAIR_BATCH_MAX || last) && b.n > 0) {
                pair_batch_pad(&b);
                pair_batch_geom(&b, H_inv, batch_H_inv_all);
                hydro_force_batch(P, rp, &b);
                for (int k = 0; k < b.n; k++) {
                    struct pair_geom g, gref;
                    pair_batch_get(&b, k, &g);
                    test_geom(P, b.i[k], b.j[k], &gref);
                    const double d[5] = {g.r - gref.r, g.r_inv - gref.r_inv, g.Wi - gref.Wi, g.dWi - gref.dWi,
                                         g.Wj - gref.Wj};
                    for (int c = 0; c < 5; c++) *geom_diff = fmax(*geom_diff, fabs(d[c]));
                    *geom_diff = fmax(*geom_diff, fabs(g.dWj - gref.dWj));
                    *nfast += b.flag[k] == 1;
                    *nredo += b.flag[k] == 2;
                    hydro_force_apply(P, rp, &b, k, &g, 1);
                }
                b.n = 0;
            }
        }
    *acc_diff = 0.0;
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) *acc_diff = fmax(*acc_diff, fabs(P->acc[i][k] - ref[i][k]));
    free(ref);
    free(H_inv);
}

/* Pair (i, j)'s `both` in the gradient comparison: 0 (j a ghost) for runs of i, so that the
 * batches see both kinds and the changes between them. */
static int test_both(size_t i) { return (i / 7) % 3 != 2; }

/* What a test does with a full batch (pair_batch_pad done): its geometry and the sums under test. */
typedef void (*batch_hand_fn)(struct particles *P, const struct run_params *rp, struct pair_batch *b,
                              const double *H_inv, int both);

/* Every interacting pair (i < j) of P, in order, through batches handed to `hand`, with `both`
 * switching between runs of first particles (test_both) as it does between the neighbour loop's
 * cell pairs; returns the pairs seen. */
static long batch_all_pairs(struct particles *P, const struct run_params *rp, const double *H_inv, batch_hand_fn hand)
{
    const size_t n = P->n_local;
    static struct pair_batch b;
    b.n = 0;
    long npairs = 0;
    int both = test_both(0);
    for (size_t i = 0; i <= n; i++) {
        if (b.n > 0 && (i == n || test_both(i) != both)) {
            pair_batch_pad(&b); /* `both` changes (or the end): the batch so far is handed on */
            hand(P, rp, &b, H_inv, both);
            b.n = 0;
        }
        if (i == n) break;
        both = test_both(i);
        for (size_t j = i + 1; j < n; j++)
            if (test_interacts(P, i, j)) {
                double dx[3];
                for (int k = 0; k < 3; k++) dx[k] = P->pos[i][k] - P->pos[j][k];
                pair_batch_add(&b, i, j, dx, dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
                npairs++;
                if (b.n == PAIR_BATCH_MAX) {
                    pair_batch_pad(&b);
                    hand(P, rp, &b, H_inv, both);
                    b.n = 0;
                }
            }
    }
    return npairs;
}

static void hand_gradient(struct particles *P, const struct run_params *rp, struct pair_batch *b, const double *H_inv,
                          int both)
{
    pair_batch_geom(b, H_inv, batch_H_inv_all);
    hydro_gradient_prepare(P, rp); /* the states the batch reads (the engine: once before each gradient loop) */
    hydro_gradient_batch(P, rp, b, both);
}

/* Largest difference between pair_batch_kernels' r, W and dW/dH and pair_geom_make's r, W and
 * kernel_dW_dH's, over every pair handed to hand_density. */
static double density_geom_diff;

static void hand_density(struct particles *P, const struct run_params *rp, struct pair_batch *b, const double *H_inv,
                         int both)
{
    pair_batch_kernels(b, H_inv, batch_H_inv_all, 1);
    for (int k = 0; k < b->n; k++) {
        struct pair_geom g;
        test_geom(P, b->i[k], b->j[k], &g);
        const double d[5] = {b->r[k] - g.r, b->Wi[k] - g.Wi, b->Wj[k] - g.Wj,
                             b->dWi[k] - kernel_dW_dH(g.r, H_inv[b->i[k]]), b->dWj[k] - kernel_dW_dH(g.r, H_inv[b->j[k]])};
        for (int c = 0; c < 5; c++) density_geom_diff = fmax(density_geom_diff, fabs(d[c]));
    }
    hydro_density_batch(P, rp, b, both);
}

/* Number of particles whose raw sums of `loop` (hydro_part bytes after the pair sums: the density
 * pass's second moments, or the gradient loop's sums) differ between pair by pair and batched;
 * *npairs the pairs seen. Leaves P's hydro_part as the batched loop made it, finished
 * (hydro_end_density / hydro_end_gradient). */
enum test_loop { TEST_DENSITY, TEST_GRADIENT };
static size_t compare_sums(struct particles *P, const struct run_params *rp, enum test_loop loop, long *npairs)
{
    const size_t n = P->n_local;
    struct hydro_part *hp = P->hydro;
    struct hydro_part *ref = malloc(n * sizeof *ref);
    double *H_inv = malloc(n * sizeof *H_inv);
    for (size_t i = 0; i < n; i++) {
        if (loop == TEST_DENSITY) hydro_init_density(P, rp, i);
        else hydro_init_gradient(P, rp, i);
        H_inv[i] = 1.0 / P->H[i];
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++)
            if (test_interacts(P, i, j)) {
                struct pair_geom g;
                test_geom(P, i, j, &g);
                if (loop == TEST_DENSITY) hydro_density_pair(P, rp, i, j, &g, test_both(i));
                else hydro_gradient_pair(P, rp, i, j, &g, test_both(i));
            }
    memcpy(ref, hp, n * sizeof *ref);
    for (size_t i = 0; i < n; i++) {
        if (loop == TEST_DENSITY) hydro_init_density(P, rp, i);
        else hydro_init_gradient(P, rp, i);
    }
    *npairs = batch_all_pairs(P, rp, H_inv, loop == TEST_DENSITY ? hand_density : hand_gradient);
    size_t ndiff = 0;
    for (size_t i = 0; i < n; i++) ndiff += memcmp(&ref[i], &hp[i], sizeof *ref) != 0;
    for (size_t i = 0; i < n; i++) {
        if (loop == TEST_DENSITY) hydro_end_density(P, rp, i);
        else hydro_end_gradient(P, rp, i);
    }
    free(ref);
    free(H_inv);
    return ndiff;
}

int main(void)
{
    char name[160];
    struct run_params rp;
    const double rho0[2] = {1.0, 0.001}, a[2] = {30.0, 359.0}, gamma[2] = {7.0, 1.0}, mu[2] = {0.05, 0.0005};
    test_phases(&rp, 2, rho0, a, gamma, mu, 100.0);
    const int m = DIM == 2 ? 20 : 10;
    const double dx = 1.0 / m;
    const double U[3] = {0.3, 10.0, 100.0}; /* against a = 30 (liquid) */
    long fast_all = 0, redo_all = 0;
    for (int two = 0; two <= 1; two++)
        for (int u = 0; u < 4; u++) { /* u = 3: U[1] with one H for all */
            /* a jittered lattice: nearly uniform density, so that weak waves are the rule */
            const int uniform = u == 3;
            const double Uc = U[uniform ? 1 : u];
            const char *const what = two ? (uniform ? "liquid | gas, one H" : "liquid | gas") : (uniform ? "liquid, one H" : "liquid");
            struct particles P;
            test_lattice(&P, m, dx, 0.02);
            for (size_t i = 0; i < P.n_local; i++) {
                P.phase[i] = two && P.pos[i][0] > 0.0;
                P.H[i] = uniform ? test_support(dx) : test_support(dx) * (0.95 + 0.1 * test_rand());
                P.mass[i] = rp.eos[P.phase[i]].rho0 * pow(dx, DIM);
                for (int k = 0; k < DIM; k++) P.vel_pred[i][k] = Uc * (2.0 * test_rand() - 1.0);
            }
            batch_H_inv_all = uniform ? 1.0 / P.H[0] : 0.0;
            test_density(&P, &rp);
            long npairs;
            density_geom_diff = 0.0;
            size_t ndiff = compare_sums(&P, &rp, TEST_DENSITY, &npairs);
            snprintf(name, sizeof name, "%s, U = %g: particles whose batched second moments differ (bitwise: 0 of %zu, %ld pairs)",
                     what, Uc, P.n_local, npairs);
            check_small(name, (double)ndiff, 0.0);
            snprintf(name, sizeof name, "%s, U = %g: batch - pair r, W and dW/dH of the density pass (bitwise: 0)",
                     what, Uc);
            check_small(name, density_geom_diff, 0.0);
            ndiff = compare_sums(&P, &rp, TEST_GRADIENT, &npairs);
            snprintf(name, sizeof name, "%s, U = %g: particles whose batched gradient sums differ (bitwise: 0 of %zu, %ld pairs)",
                     what, Uc, P.n_local, npairs);
            check_small(name, (double)ndiff, 0.0);
            test_gradients(&P, &rp);
            double acc_diff, geom_diff;
            long nfast, nredo;
            compare(&P, &rp, &acc_diff, &geom_diff, &nfast, &nredo);
            fast_all += nfast;
            redo_all += nredo;
            snprintf(name, sizeof name, "%s, U = %g: batch - pair accelerations (bitwise: 0; %ld vector, %ld redone)",
                     what, Uc, nfast, nredo);
            check_small(name, acc_diff, 0.0);
            snprintf(name, sizeof name, "%s, U = %g: batch - pair geometry (bitwise: 0)",
                     what, Uc);
            check_small(name, geom_diff, 0.0);
            particles_free(&P);
        }
    check_true("the vector path was taken", fast_all > 0);
    check_true("the scalar redo path was taken", redo_all > 0);
    return check_status();
}
