/* MFM's force over a batch of pairs (src/pair_batch.h; see hydro_mfm.h for the physics).
 *
 * One pass reads the two sides of four pairs at a time (struct mfm_side, gathered field by
 * field from the particles) and computes, lane by lane and without branches, the common
 * path of mfm_pair_force: face, limited reconstruction, the impedances by their series,
 * the weak-wave HLLC, the viscous stress.
 * Its arithmetic is mfm_pair_force's, operation for operation (the same inline functions on
 * the same sides), so wherever that path applies the result is the same to the bit. A lane
 * that leaves it (a strong wave, an impedance beyond its series, a side at its tension
 * limit, a non-finite p*) is flagged and recomputed by mfm_pair_force in full, fallback
 * chain and diagnostics included, when the pair is applied. The pass is compiled for AVX2
 * and baseline x86-64 and picked at run time (an AVX-512 version measured no faster):
 * without FMA contraction (ISO C mode) every version gives the same bits. */
#include <float.h>
#include "hydro/hydro.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define MFM_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MFM_BATCH_CLONES
#endif

MFM_BATCH_CLONES void mfm_force_batch(const struct particles *P, const struct run_params *rp, struct pair_batch *b)
{
    const struct eos_phase *eos = rp->eos;
#ifdef VISCOSITY
    const double *mu_face = &mfm_mu_face[0][0]; /* flat: one index per phase pair */
#endif
    const int n = b->n_lanes; /* the spare lanes repeat the last pair */
    int phi[PAIR_BATCH_MAX], phj[PAIR_BATCH_MAX]; /* phases first: their constants are then one gather away */
    for (int k = 0; k < n; k++) {
        phi[k] = P->phase[b->i[k]];
        phj[k] = P->phase[b->j[k]];
    }
    /* results go to local arrays first: stores that cannot alias what the pass reads */
    double term[DIM][PAIR_BATCH_MAX];
    int flag[PAIR_BATCH_MAX];
    for (int k = 0; k < n; k++) {
        struct mfm_side a, o;
        mfm_side_load(P, b->i[k], &a);
        mfm_side_load(P, b->j[k], &o);
        struct pair_geom g;
        pair_batch_get(b, k, &g);
        double A[DIM];
        mfm_side_face_area(&a, &o, &g, A);
        double A2 = 0.0;
        for (int d = 0; d < DIM; d++) A2 += A[d] * A[d];
        const int face = A2 > 0.0;
        const double A_inv = 1.0 / sqrt(A2);
        double pL, pR, uL, uR, ui, uj;
        mfm_face_states(&a, &o, &g, A, A_inv, &pL, &pR, &uL, &uR, &ui, &uj);
        const struct eos_phase *ei = &eos[phi[k]], *ej = &eos[phj[k]];
        int nearL, nearR, weak;
        const double ZL = mfm_impedance_series(pL, a.p, a.Z, a.zeta, a.zeta2, &nearL);
        const double ZR = mfm_impedance_series(pR, o.p, o.Z, o.zeta, o.zeta2, &nearR);
        const double ps = mfm_hllc_tait_weak(ei, pL, uL, ZL, ej, pR, uR, ZR, &weak);
        double F[DIM];
        for (int d = 0; d < DIM; d++) F[d] = -ps * A[d];
#ifdef VISCOSITY
        mfm_viscous_force(&a, &o, mu_face[phi[k] * MAX_PHASES + phj[k]], A, F);
#endif
        for (int d = 0; d < DIM; d++) term[d][k] = F[d];
        const int ok = nearL & nearR & weak & (fabs(ps) <= DBL_MAX);
        flag[k] = face ? (ok ? 1 : 2) : 0;
    }
    for (int k = 0; k < n; k++) {
        for (int d = 0; d < DIM; d++) b->term[d][k] = term[d][k];
        b->flag[k] = flag[k];
    }
}
