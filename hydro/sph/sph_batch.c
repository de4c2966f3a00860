/* SPH's force terms over a batch of pairs (src/pair_batch.h; the physics in hydro_sph.h).
 *
 * One pass runs sph_pair_terms lane by lane: both sides read from records packed before the
 * loop (struct sph_side, turned into one array per field eight lanes at a time by
 * pair_batch_gather_rows), the pressure and viscous factors computed four pairs
 * per instruction with AVX2.
 * It is sph_pair_terms's arithmetic, operation for operation, and the terms are added to the
 * particles afterwards pair by pair in the batch's order (hydro_force_apply), so every sum is
 * what the pair-at-a-time loop gives, to the bit. Compiled for AVX-512 (x86-64-v4), AVX2 (v3) and
 * baseline x86-64 and picked at run time: without FMA contraction (ISO C mode) every version gives
 * the same bits. */
#include <stddef.h>
#include "hydro/hydro.h"
#include "mpiutil.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define SPH_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SPH_BATCH_CLONES
#endif

/* The sides of every slot (local and ghost), packed before each force loop (sph_force_prepare):
 * process-wide, as the loop that reads them is. */
static struct sph_side *sph_sides;
static size_t sph_sides_cap; /* bytes */

void sph_force_prepare(const struct particles *P, const struct run_params *rp)
{
    const size_t n = P->n_local + P->n_ghost;
    sph_sides = mpi_scratch_grow(sph_sides, &sph_sides_cap, (n + 1) * sizeof *sph_sides, "the SPH force's records");
PARALLEL_FOR
    for (size_t i = 0; i < n; i++) sph_side_load(P, rp, i, &sph_sides[i]);
}

/* Lanes of the pass at a time: one vector of four (eight, two vectors, measured 0.88x on the force
 * pass of a Zen 5 core: more values than vector registers). */
enum { SPH_LANES = 4 };
_Static_assert(PAIR_BATCH_LANES % SPH_LANES == 0, "a batch's lanes are whole passes");

/* The sides as rows of four doubles (pair_batch_gather_rows), and field f's row index. */
enum { SPH_SIDE_ROWS = sizeof(struct sph_side) / (4 * sizeof(double)) };
_Static_assert(sizeof(struct sph_side) == 4 * SPH_SIDE_ROWS * sizeof(double), "a side is whole rows of four doubles");

/* Side l of the gathered fields T: the record sph_side_load made (whole doubles, field f in row f). */
static inline __attribute__((always_inline)) void sph_side_gathered(const double T[4 * SPH_SIDE_ROWS][SPH_LANES],
                                                                    int l, struct sph_side *s)
{
    double *const d = (double *)s;
    for (int f = 0; f < 4 * SPH_SIDE_ROWS; f++) d[f] = T[f][l];
}

SPH_BATCH_CLONES void sph_force_batch(const struct particles *P, const struct run_params *rp, struct pair_batch *b)
{
    (void)P; /* the sides come from sph_sides */
    const int n = b->n_lanes; /* the spare lanes repeat the last pair */
    /* results go to local arrays first: stores that cannot alias what the pass reads */
    double ai[PAIR_BATCH_MAX], aj[PAIR_BATCH_MAX];
#ifdef SPH_TRANSPORT_VELOCITY
    double vv[PAIR_BATCH_MAX];
#endif
    for (int k0 = 0; k0 < n; k0 += SPH_LANES) {
        double Ta[4 * SPH_SIDE_ROWS][SPH_LANES], To[4 * SPH_SIDE_ROWS][SPH_LANES];
        pair_batch_gather_rows(sph_sides, sizeof(struct sph_side), b->i + k0, SPH_SIDE_ROWS, &Ta[0][0], SPH_LANES);
        pair_batch_gather_rows(sph_sides, sizeof(struct sph_side), b->j + k0, SPH_SIDE_ROWS, &To[0][0], SPH_LANES);
        for (int l = 0; l < SPH_LANES; l++) {
            const int k = k0 + l;
            struct sph_side sa, so;
            sph_side_gathered(Ta, l, &sa);
            sph_side_gathered(To, l, &so);
            const double dx[3] = {b->dx[0][k], b->dx[1][k], pair_batch_dz(b, k)};
            struct sph_pair_terms t;
            sph_pair_terms(rp, &sa, &so, dx, b->r[k], b->r_inv[k], b->dWi[k], b->dWj[k], &t);
            ai[k] = t.ai;
            aj[k] = t.aj;
#ifdef SPH_TRANSPORT_VELOCITY
            vv[k] = t.vv;
#endif
        }
    }
    for (int k = 0; k < n; k++) {
        b->term[0][k] = ai[k];
        b->term[1][k] = aj[k];
#ifdef SPH_TRANSPORT_VELOCITY
        b->term[2][k] = vv[k];
#endif
    }
}
