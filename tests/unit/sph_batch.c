/* SPH's batched force (hydro/sph/sph_batch.c, src/pair_batch.h) against the pair function: on a
 * jittered lattice, one phase and liquid | gas at density ratio 1000, with smoothing lengths
 * that are equal for some pairs and not for others (both of eq. (17)'s regulariser branches),
 * every pair is run once through hydro_force_pair and once through batches (collected in the
 * same order, padded, geometry from pair_batch_geom, terms from hydro_force_batch, sums from
 * hydro_force_apply), with `both` switching between runs of first particles as it does between
 * the neighbour loop's cell pairs. The accelerations and the method's per-particle sums
 * (struct hydro_part: the divergence, and the shift with SPH_TRANSPORT_VELOCITY) must be the
 * same bytes. */
#include <stdio.h>
#include "check.h"
#include "mfm_testutil.h"

/* Pair (i, j)'s `both`: 0 (j a ghost) for runs of i, so that the batches see both kinds. */
static int test_both(size_t i) { return (i / 7) % 3 != 2; }

/* All pairs once with test_both(i), pair by pair (batched = 0) or through batches (1). */
static void forces(struct particles *P, const struct run_params *rp, int batched)
{
    const size_t n = P->n_local;
    double *H_inv = malloc(n * sizeof *H_inv);
    for (size_t i = 0; i < n; i++) {
        H_inv[i] = 1.0 / P->H[i];
        hydro_init_force(P, rp, i);
    }
    if (batched) hydro_force_prepare(P, rp); /* the sides the batches read */
    static struct pair_batch b;
    b.n = 0;
    for (size_t i = 0; i < n; i++) {
        const int both = test_both(i);
        for (size_t j = i + 1; j < n; j++) {
            if (!test_interacts(P, i, j)) continue;
            double dx[3];
            for (int k = 0; k < 3; k++) dx[k] = P->pos[i][k] - P->pos[j][k];
            const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
            if (!batched) {
                struct pair_geom g;
                pair_geom_make(P, i, j, dx, r2, &g);
                hydro_force_pair(P, rp, i, j, &g, both);
                continue;
            }
            pair_batch_add(&b, i, j, dx, r2);
            if (b.n == PAIR_BATCH_MAX) break; /* handed on below, then the row goes on */
        }
        /* a batch holds one `both`: hand it on at the end of each first particle's row (or when full) */
        while (batched && b.n > 0) {
            const size_t jlast = b.j[b.n - 1];
            pair_batch_pad(&b);
            pair_batch_geom(&b, H_inv, 0.0);
            hydro_force_batch(P, rp, &b);
            for (int k = 0; k < b.n; k++) {
                struct pair_geom g;
                pair_batch_get(&b, k, &g);
                hydro_force_apply(P, rp, &b, k, &g, both);
            }
            b.n = 0;
            for (size_t j = jlast + 1; j < n && b.n < PAIR_BATCH_MAX; j++) /* the rest of a full row */
                if (test_interacts(P, i, j)) {
                    double dx[3];
                    for (int k = 0; k < 3; k++) dx[k] = P->pos[i][k] - P->pos[j][k];
                    pair_batch_add(&b, i, j, dx, dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
                }
        }
    }
    for (size_t i = 0; i < n; i++) hydro_end_force(P, rp, i);
    free(H_inv);
}

int main(void)
{
    char name[200];
    struct run_params rp;
    const double rho0[2] = {1.0, 0.001}, a[2] = {30.0, 359.0}, gamma[2] = {7.0, 1.0}, mu[2] = {0.05, 0.0005};
    test_phases(&rp, 2, rho0, a, gamma, mu, 100.0);
    const int m = DIM == 2 ? 20 : 10;
    const double dx = 1.0 / m;
    for (int two = 0; two <= 1; two++) {
        struct particles P;
        test_lattice(&P, m, dx, 0.02);
        const size_t n = P.n_local;
        for (size_t i = 0; i < n; i++) {
            P.phase[i] = two && P.pos[i][0] > 0.0;
            /* equal H in blocks of five particles, different between blocks */
            P.H[i] = test_support(dx) * (0.95 + 0.02 * (double)((i / 5) % 6));
            P.mass[i] = rp.eos[P.phase[i]].rho0 * pow(dx, DIM);
            for (int k = 0; k < DIM; k++) P.vel_pred[i][k] = 0.5 * (2.0 * test_rand() - 1.0);
        }
        test_density(&P, &rp);
        const size_t hsize = sizeof(struct hydro_part);
        forces(&P, &rp, 0);
        double (*acc)[3] = malloc(n * sizeof *acc);
        unsigned char *hyd = malloc(n * hsize);
        memcpy(acc, P.acc, n * sizeof *acc);
        memcpy(hyd, P.hydro, n * hsize);
        forces(&P, &rp, 1);
        size_t differ = 0, nonzero = 0;
        for (size_t i = 0; i < n; i++) {
            differ += memcmp(acc[i], P.acc[i], sizeof acc[i]) != 0;
            differ += memcmp(hyd + i * hsize, (unsigned char *)P.hydro + i * hsize, hsize) != 0;
            nonzero += acc[i][0] != 0.0;
        }
        snprintf(name, sizeof name, "%s: particles whose batched accelerations or sums differ from pair by pair (bitwise: 0 of %zu)",
                 two ? "liquid | gas" : "liquid", n);
        check_small(name, (double)differ, 0.0);
        check_true("the forces are not all zero", nonzero > n / 2);
        free(acc);
        free(hyd);
        particles_free(&P);
    }
    return check_status();
}
