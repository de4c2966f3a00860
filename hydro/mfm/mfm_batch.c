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
 * chain and diagnostics included, when the pair is applied. The pass is compiled for AVX-512
 * (x86-64-v4: its 32 vector registers spill a third less, 1.10-1.13x on the force pass of a Zen 5
 * core, with the 256-bit vectors GCC prefers there), AVX2 (v3) and baseline x86-64, and picked at
 * run time: without FMA contraction (ISO C mode) every version gives the same bits. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include "hydro/hydro.h"
#include "hydro/mfm/mfm_vec.h"
#include "mpiutil.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define MFM_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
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
        pair_batch_gather_rows(P->hydro, sizeof(struct hydro_part), b->i + k0, MFM_SIDE_CHUNKS, &Ta[0][0],
                               PAIR_BATCH_LANES);
        pair_batch_gather_rows(P->hydro, sizeof(struct hydro_part), b->j + k0, MFM_SIDE_CHUNKS, &To[0][0],
                               PAIR_BATCH_LANES);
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
 * A pass over the lanes (vectorised) computes the face distances s r and (1 - s) r. Then the
 * pairs are added one by one in the batch's order, each particle's sums held as a few vectors
 * of four doubles (struct mfm_gsums): the raw gradient sums of p and u (grad_p and grad_v lie
 * together in hydro_part), and the lower and upper ends of the ranges of p and u (p_min, v_min
 * together, p_max, v_max together). Every lane does hydro_gradient_pair's operations on its own
 * sum: for the pressure W_i (dp d) on i's side and (W_j dp) d on j's, for the velocity (W dv_k) d,
 * where d = x_j - x_i, and mfm_min / mfm_max as selects; so every sum gets the same additions in
 * the same order as pair by pair, to the bit. In 2D the lower ends' fourth lane is p_max, offered
 * +inf as a minimum (which keeps it as it is), and the upper ends' fourth lane is r_face itself; in
 * 3D every lane is a sum. While the first particle stays the same (the
 * batch runs over the j of one i at a time) its sums stay in registers and are written back when it
 * changes: no pair has j = i, so nothing else touches i meanwhile. */
#define MFM_GSUM_OFF(field) (offsetof(struct hydro_part, field) / sizeof(double))
_Static_assert(MFM_GSUM_OFF(grad_v) == MFM_GSUM_OFF(grad_p) + DIM && MFM_GSUM_OFF(v_min) == MFM_GSUM_OFF(p_min) + 1 &&
                   MFM_GSUM_OFF(p_max) == MFM_GSUM_OFF(p_min) + DIM + 1 &&
                   MFM_GSUM_OFF(v_max) == MFM_GSUM_OFF(p_max) + 1 &&
                   MFM_GSUM_OFF(r_face) == MFM_GSUM_OFF(p_max) + DIM + 1 &&
                   MFM_GSUM_OFF(p_min) == MFM_GSUM_OFF(grad_p) + DIM + DIM * DIM &&
                   MFM_GSUM_OFF(p_max) + 4 <= sizeof(struct hydro_part) / sizeof(double),
               "the gradient loop's sums of hydro_part lie as mfm_gsums_load reads them");

/* The gradient loop's sums of one particle: g the raw gradient sums (grad_p, then grad_v row by row),
 * lo = (p_min, v_min), hi = (p_max, v_max); in 3D r_face apart, in 2D hi's fourth lane (and lo's
 * fourth lane p_max, written back before hi). */
struct mfm_gsums {
#if DIM == 3
    mfm_v4 g[3];
    double r_face;
#else
    mfm_v4 g0;
    mfm_v2 g1;
#endif
    mfm_v4 lo, hi;
};

static inline __attribute__((always_inline)) void mfm_gsums_load(const struct hydro_part *h, struct mfm_gsums *s)
{
    const double *G = h->grad_p, *R = &h->p_min;
#if DIM == 3
    for (int c = 0; c < 3; c++) s->g[c] = mfm_v4_load(G + 4 * c);
    s->r_face = h->r_face;
#else
    s->g0 = mfm_v4_load(G);
    s->g1 = mfm_v2_load(G + 4);
#endif
    s->lo = mfm_v4_load(R);
    s->hi = mfm_v4_load(R + DIM + 1);
}

/* Written back in this order: in 2D lo's fourth lane (p_max as loaded) is overwritten by hi's first. */
static inline __attribute__((always_inline)) void mfm_gsums_store(const struct mfm_gsums *s, struct hydro_part *h)
{
    double *G = h->grad_p, *R = &h->p_min;
#if DIM == 3
    for (int c = 0; c < 3; c++) mfm_v4_store(G + 4 * c, s->g[c]);
    h->r_face = s->r_face;
#else
    mfm_v4_store(G, s->g0);
    mfm_v2_store(G + 4, s->g1);
#endif
    mfm_v4_store(R, s->lo);
    mfm_v4_store(R + DIM + 1, s->hi);
}

/* (p, u) of every slot (0 past u), four doubles each, packed before each gradient loop
 * (mfm_gradient_prepare): process-wide, as the loop that reads them is. One vector load a side
 * in the batch, where the scattered pressure and velocity took a dozen instructions. */
static double (*mfm_states)[4];
static size_t mfm_states_cap; /* bytes */

void mfm_gradient_prepare(const struct particles *P)
{
    const size_t n = P->n_local + P->n_ghost;
    mfm_states = mpi_scratch_grow(mfm_states, &mfm_states_cap, (n + 1) * sizeof *mfm_states, "the MFM gradients' states");
PARALLEL_FOR
    for (size_t k = 0; k < n; k++) {
        mfm_states[k][0] = P->pressure[k];
        for (int d = 0; d < 3; d++) mfm_states[k][1 + d] = d < DIM ? P->vel_pred[k][d] : 0.0;
    }
}

/* (p, u) of slot k as one vector (0 past u), as mfm_gradient_prepare packed it. */
static inline __attribute__((always_inline)) mfm_v4 mfm_state(size_t k) { return mfm_v4_load(mfm_states[k]); }

/* Add one pair's terms to s: q = (dp, dv) (the other's state minus this one's), d = x_j - x_i, W this
 * side's kernel value, first = 1 on i's side (pressure term W (dp d)) and 0 on j's ((W dp) d); Q the
 * other's state for the ranges, t the distance to the face. */
static inline __attribute__((always_inline)) void mfm_gsums_add(struct mfm_gsums *s, mfm_v4 q, mfm_v4 d, double W,
                                                                int first, mfm_v4 Q, double t)
{
    /* w: the factors of the rows, (W dp, W dv_k), or (dp, W dv_k) on i's side with W applied after */
    const mfm_v4 w = first ? q * (mfm_v4){1.0, W, W, W} : q * W;
#if DIM == 3
    mfm_v4 t0 = __builtin_shufflevector(w, w, 0, 0, 0, 1) * __builtin_shufflevector(d, d, 0, 1, 2, 0);
    if (first) t0 *= (mfm_v4){W, W, W, 1.0};
    s->g[0] += t0;
    s->g[1] += __builtin_shufflevector(w, w, 1, 1, 2, 2) * __builtin_shufflevector(d, d, 1, 2, 0, 1);
    s->g[2] += __builtin_shufflevector(w, w, 2, 3, 3, 3) * __builtin_shufflevector(d, d, 2, 0, 1, 2);
    s->lo = mfm_v4_min(s->lo, Q);
    s->hi = mfm_v4_max(s->hi, Q);
    s->r_face = mfm_max(s->r_face, t);
#else
    mfm_v4 t0 = __builtin_shufflevector(w, w, 0, 0, 1, 1) * __builtin_shufflevector(d, d, 0, 1, 0, 1);
    if (first) t0 *= (mfm_v4){W, W, 1.0, 1.0};
    s->g0 += t0;
    s->g1 += __builtin_shufflevector(w, w, 2, 2) * __builtin_shufflevector(d, d, 0, 1);
    mfm_v4 lo = Q, hi = Q;
    lo[3] = INFINITY; /* lo's fourth lane is p_max: kept */
    hi[3] = t;        /* hi's is r_face */
    s->lo = mfm_v4_min(s->lo, lo);
    s->hi = mfm_v4_max(s->hi, hi);
#endif
}

MFM_BATCH_CLONES void mfm_gradient_batch(struct particles *P, const struct run_params *rp,
                                         const struct pair_batch *b, int both)
{
    (void)rp;
    const int n = b->n_lanes; /* the spare lanes repeat the last pair */
    double ti[PAIR_BATCH_MAX], tj[PAIR_BATCH_MAX]; /* distances from x_i and from x_j to the face [length] */
    for (int k = 0; k < n; k++) {
        const double s = mfm_face_fraction(P->H[b->i[k]], P->H[b->j[k]]);
        ti[k] = s * b->r[k];
        tj[k] = (1.0 - s) * b->r[k];
    }
    struct hydro_part *hp = P->hydro;
    size_t cur = b->i[0];
    struct mfm_gsums a;
    mfm_gsums_load(&hp[cur], &a);
    mfm_v4 Qa = mfm_state(cur);
    for (int k = 0; k < b->n; k++) {
        const size_t i = b->i[k], j = b->j[k];
        if (i != cur) {
            mfm_gsums_store(&a, &hp[cur]);
            cur = i;
            mfm_gsums_load(&hp[cur], &a);
            Qa = mfm_state(cur);
        }
        const mfm_v4 Qo = mfm_state(j);
        const mfm_v4 q = Qo - Qa; /* (p_j - p_i, u_j - u_i): one difference serves both sides */
        const mfm_v4 d = {-b->dx[0][k], -b->dx[1][k], -pair_batch_dz(b, k), 0.0};
        mfm_gsums_add(&a, q, d, b->Wi[k], 1, Qo, ti[k]);
        if (both) {
            struct mfm_gsums o;
            mfm_gsums_load(&hp[j], &o);
            mfm_gsums_add(&o, q, d, b->Wj[k], 0, Qa, tj[k]);
            mfm_gsums_store(&o, &hp[j]);
        }
    }
    mfm_gsums_store(&a, &hp[cur]);
}
