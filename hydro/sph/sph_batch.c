/* SPH's force terms over a batch of pairs (src/pair_batch.h; the physics in hydro_sph.h).
 *
 * One pass runs sph_pair_terms lane by lane: the per-particle fields of both sides gathered,
 * the pressure, viscous and divergence factors computed four pairs per instruction with AVX2.
 * It is sph_pair_terms's arithmetic, operation for operation, and the terms are added to the
 * particles afterwards pair by pair in the batch's order (hydro_force_apply), so every sum is
 * what the pair-at-a-time loop gives, to the bit. Compiled for AVX2 and baseline x86-64 and
 * picked at run time: without FMA contraction (ISO C mode) every version gives the same bits. */
#include "hydro/hydro.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define SPH_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SPH_BATCH_CLONES
#endif

SPH_BATCH_CLONES void sph_force_batch(const struct particles *P, const struct run_params *rp, struct pair_batch *b)
{
    const int n = b->n_lanes; /* the spare lanes repeat the last pair */
    /* results go to local arrays first: stores that cannot alias what the pass reads */
    double ai[PAIR_BATCH_MAX], aj[PAIR_BATCH_MAX], udotr[PAIR_BATCH_MAX], gbar[PAIR_BATCH_MAX];
#ifdef SPH_TRANSPORT_VELOCITY
    double vv[PAIR_BATCH_MAX];
#endif
    double nu_sum[PAIR_BATCH_MAX]; /* the phases' viscosities first, in a pass of their own */
    for (int k = 0; k < n; k++) nu_sum[k] = sph_nu_sum(P, rp, b->i[k], b->j[k]);
    for (int k = 0; k < n; k++) {
        const double dx[3] = {b->dx[0][k], b->dx[1][k], b->dx[2][k]};
        struct sph_pair_terms t;
        sph_pair_terms(P, rp, b->i[k], b->j[k], dx, b->r[k], b->r_inv[k], b->dWi[k], b->dWj[k], nu_sum[k], &t);
        ai[k] = t.ai;
        aj[k] = t.aj;
        udotr[k] = t.udotr;
        gbar[k] = t.gbar;
#ifdef SPH_TRANSPORT_VELOCITY
        vv[k] = t.vv;
#endif
    }
    for (int k = 0; k < n; k++) {
        b->term[0][k] = ai[k];
        b->term[1][k] = aj[k];
        b->term[2][k] = udotr[k];
        b->term[3][k] = gbar[k];
#ifdef SPH_TRANSPORT_VELOCITY
        b->term[4][k] = vv[k];
#endif
    }
}
