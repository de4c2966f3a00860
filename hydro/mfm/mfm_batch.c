/* MFM's force over a batch of pairs (src/pair_batch.h; see hydro_mfm.h for the physics).
 *
 * One pass reads the two sides of four pairs at a time (struct mfm_side: the fields of
 * hydro_part first turned into one array per field, eight lanes at a time, by
 * pair_batch_gather_rows; H, p and v gathered field by field) and computes, lane by lane and
 * without branches, the common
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
#include <stddef.h>
#include "hydro/hydro.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define MFM_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MFM_BATCH_CLONES
#endif

/* The per-particle fields of the sides that mfm_force_batch reads from hydro_part: those from B up
 * to alpha_v, taken as MFM_SIDE_CHUNKS runs of four doubles from the start of the record. */
#define MFM_SIDE_OFF(field) (offsetof(struct hydro_part, field) / sizeof(double))
enum { MFM_SIDE_CHUNKS = (MFM_SIDE_OFF(alpha_v) + DIM + 3) / 4, MFM_SIDE_FIELDS = 4 * MFM_SIDE_CHUNKS };
_Static_assert(2 * DIM <= PAIR_BATCH_TERMS, "a batch holds F / m of both sides");
_Static_assert(sizeof(struct hydro_part) % sizeof(double) == 0 && MFM_SIDE_OFF(B) == 0 &&
                   MFM_SIDE_FIELDS * sizeof(double) <= sizeof(struct hydro_part),
               "the sides' fields are whole doubles from the start of the record, within it");

/* Side l of the gathered fields T (pair_batch_gather_rows) of particle i: mfm_side_load's values. */
static inline __attribute__((always_inline)) void mfm_side_gathered(const struct particles *P, size_t i,
                                                                    const double T[MFM_SIDE_FIELDS][PAIR_BATCH_LANES],
                                                                    int l, struct mfm_side *s)
{
    for (int c = 0; c < MFM_NSYM; c++) s->B[c] = T[MFM_SIDE_OFF(B) + c][l];
    s->V = T[MFM_SIDE_OFF(V)][l];
    s->sph = T[MFM_SIDE_OFF(sph)][l];
    s->H = P->H[i];
    s->p = P->pressure[i];
    for (int d = 0; d < DIM; d++) {
        s->grad_p[d] = T[MFM_SIDE_OFF(grad_p) + d][l];
        for (int c = 0; c < DIM; c++) s->grad_v[d][c] = T[MFM_SIDE_OFF(grad_v) + DIM * d + c][l];
        s->alpha_v[d] = T[MFM_SIDE_OFF(alpha_v) + d][l];
        s->v[d] = P->vel_pred[i][d];
    }
    s->alpha_p = T[MFM_SIDE_OFF(alpha_p)][l];
    s->Z = T[MFM_SIDE_OFF(Z)][l];
    s->zeta = T[MFM_SIDE_OFF(zeta)][l];
    s->zeta2 = T[MFM_SIDE_OFF(zeta2)][l];
}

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
    double term[2 * DIM][PAIR_BATCH_MAX]; /* F / m_i, then F / m_j */
    int flag[PAIR_BATCH_MAX];
    for (int k0 = 0; k0 < n; k0 += PAIR_BATCH_LANES) {
        double Ta[MFM_SIDE_FIELDS][PAIR_BATCH_LANES], To[MFM_SIDE_FIELDS][PAIR_BATCH_LANES];
        pair_batch_gather_rows(P->hydro, sizeof(struct hydro_part), b->i + k0, MFM_SIDE_CHUNKS, &Ta[0][0]);
        pair_batch_gather_rows(P->hydro, sizeof(struct hydro_part), b->j + k0, MFM_SIDE_CHUNKS, &To[0][0]);
        for (int l = 0; l < PAIR_BATCH_LANES; l++) {
            const int k = k0 + l;
            struct mfm_side a, o;
            mfm_side_gathered(P, b->i[k], Ta, l, &a);
            mfm_side_gathered(P, b->j[k], To, l, &o);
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
            const double mi = Ta[MFM_SIDE_OFF(m_inv)][l], mj = To[MFM_SIDE_OFF(m_inv)][l];
            for (int d = 0; d < DIM; d++) {
                term[d][k] = F[d] * mi;
                term[DIM + d][k] = F[d] * mj;
            }
            const int ok = nearL & nearR & weak & (fabs(ps) <= DBL_MAX);
            flag[k] = face ? (ok ? 1 : 2) : 0;
        }
    }
    for (int k = 0; k < n; k++) {
        for (int d = 0; d < 2 * DIM; d++) b->term[d][k] = term[d][k];
        b->flag[k] = flag[k];
    }
}

/* The gradient loop's sums of every pair of batch b (hydro_gradient_pair's, see hydro_mfm.h).
 *
 * First a pass over the lanes, vectorised and without branches, computes each pair's terms
 * with hydro_gradient_pair's operations in its order: the face distances s r and (1 - s) r,
 * W_i (dp d) and (W_j dp) d for the pressure, (W dv_k) d_c for the velocity (d = x_j - x_i).
 * Then the terms are added pair by pair in the batch's order, so every particle's sums get
 * the same additions in the same order as pair by pair, to the bit. While the first particle
 * stays the same (the batch runs over the j of one i at a time) its sums are kept in locals
 * and written back when it changes: no pair has j = i, so nothing else touches i meanwhile. */
enum { MFM_GRAD_TERMS = 1 + DIM + DIM * DIM }; /* per side: r_face, grad_p, grad_v */

/* The sums of one particle that the gradient loop adds to (hydro_part's scratch). */
struct mfm_grad_sums {
    double r_face, p_min, p_max;
    double v_min[DIM], v_max[DIM];
    double grad_p[DIM], grad_v[DIM][DIM];
};

static inline void mfm_grad_sums_load(const struct hydro_part *h, struct mfm_grad_sums *s)
{
    s->r_face = h->r_face;
    s->p_min = h->p_min;
    s->p_max = h->p_max;
    for (int k = 0; k < DIM; k++) {
        s->v_min[k] = h->v_min[k];
        s->v_max[k] = h->v_max[k];
        s->grad_p[k] = h->grad_p[k];
        for (int c = 0; c < DIM; c++) s->grad_v[k][c] = h->grad_v[k][c];
    }
}

static inline void mfm_grad_sums_store(const struct mfm_grad_sums *s, struct hydro_part *h)
{
    h->r_face = s->r_face;
    h->p_min = s->p_min;
    h->p_max = s->p_max;
    for (int k = 0; k < DIM; k++) {
        h->v_min[k] = s->v_min[k];
        h->v_max[k] = s->v_max[k];
        h->grad_p[k] = s->grad_p[k];
        for (int c = 0; c < DIM; c++) h->grad_v[k][c] = s->grad_v[k][c];
    }
}

/* Add one pair's terms t[.][k] (layout of mfm_gradient_batch) and the neighbour's p and u to s,
 * in hydro_gradient_pair's operations. */
static inline void mfm_grad_sums_add(struct mfm_grad_sums *s, double t[MFM_GRAD_TERMS][PAIR_BATCH_MAX], int k,
                                     double p, const double v[3])
{
    s->r_face = mfm_max(s->r_face, t[0][k]);
    s->p_min = mfm_min(s->p_min, p);
    s->p_max = mfm_max(s->p_max, p);
    for (int c = 0; c < DIM; c++) {
        s->grad_p[c] += t[1 + c][k];
        s->v_min[c] = mfm_min(s->v_min[c], v[c]);
        s->v_max[c] = mfm_max(s->v_max[c], v[c]);
        for (int e = 0; e < DIM; e++) s->grad_v[c][e] += t[1 + DIM + c * DIM + e][k];
    }
}

MFM_BATCH_CLONES void mfm_gradient_batch(struct particles *P, const struct run_params *rp,
                                         const struct pair_batch *b, int both)
{
    (void)rp;
    const int n = b->n_lanes; /* the spare lanes repeat the last pair */
    /* terms of i (ti) and of j (tj): [0] the face distance [length], [1 + c] the pressure sum's
     * [pressure length^(1-d)], [1 + DIM + k DIM + c] the velocity sum's [length^(1-d)/time] */
    double ti[MFM_GRAD_TERMS][PAIR_BATCH_MAX], tj[MFM_GRAD_TERMS][PAIR_BATCH_MAX];
    for (int k = 0; k < n; k++) {
        const size_t i = b->i[k], j = b->j[k];
        const double Wi = b->Wi[k], Wj = b->Wj[k];
        const double s = mfm_face_fraction(P->H[i], P->H[j]);
        ti[0][k] = s * b->r[k];
        tj[0][k] = (1.0 - s) * b->r[k];
        double d[DIM]; /* x_j - x_i */
        for (int c = 0; c < DIM; c++) d[c] = -b->dx[c][k];
        const double dp = P->pressure[j] - P->pressure[i];
        for (int c = 0; c < DIM; c++) {
            ti[1 + c][k] = Wi * (dp * d[c]);
            tj[1 + c][k] = Wj * dp * d[c];
        }
        for (int v = 0; v < DIM; v++) {
            const double dv = P->vel_pred[j][v] - P->vel_pred[i][v];
            for (int c = 0; c < DIM; c++) {
                ti[1 + DIM + v * DIM + c][k] = Wi * dv * d[c];
                tj[1 + DIM + v * DIM + c][k] = Wj * dv * d[c];
            }
        }
    }
    struct hydro_part *hp = P->hydro;
    size_t cur = b->i[0];
    struct mfm_grad_sums a;
    mfm_grad_sums_load(&hp[cur], &a);
    for (int k = 0; k < b->n; k++) {
        const size_t i = b->i[k], j = b->j[k];
        if (i != cur) {
            mfm_grad_sums_store(&a, &hp[cur]);
            cur = i;
            mfm_grad_sums_load(&hp[cur], &a);
        }
        mfm_grad_sums_add(&a, ti, k, P->pressure[j], P->vel_pred[j]);
        if (both) {
            struct mfm_grad_sums o;
            mfm_grad_sums_load(&hp[j], &o);
            mfm_grad_sums_add(&o, tj, k, P->pressure[i], P->vel_pred[i]);
            mfm_grad_sums_store(&o, &hp[j]);
        }
    }
    mfm_grad_sums_store(&a, &hp[cur]);
}
