/* particles_permute moves every registered field by the permutation, whether it moves
 * every slot, a stretch in the middle, or none (the stretch-only path must give what a
 * full reordering gives), and whatever cycles the permutation has (it moves them in place).
 * Checked against the permutation applied by hand. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include "check.h"
#include "common.h"
#include "particles.h"

/* Fill n particles with values that name their slot, permute by order, and count the
 * slots whose fields are not those of slot order[k] before the move. */
static int mismatches(size_t n, size_t first, const size_t *order)
{
    struct particles P;
    particles_init(&P, 3 * sizeof(double), 0);
    particles_reserve(&P, n);
    P.n_local = n;
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) P.pos[i][k] = (double)i + 0.25 * k;
        P.id[i] = 1000 + i;
        P.mass[i] = 2.0 * (double)i;
        double *h = (double *)P.hydro + 3 * i;
        h[0] = h[1] = h[2] = -(double)i;
    }
    particles_permute(&P, first, n - first, order);
    int bad = 0;
    for (size_t k = 0; k < n; k++) {
        const size_t src = k < first ? k : first + order[k - first];
        const double *h = (const double *)P.hydro + 3 * k;
        bad += P.id[k] != 1000 + src || P.pos[k][2] != (double)src + 0.5 || P.mass[k] != 2.0 * (double)src ||
               h[1] != -(double)src;
    }
    particles_free(&P);
    return bad;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    enum { N = 40, FIRST = 5, M = N - FIRST };
    size_t order[M];
    for (size_t k = 0; k < M; k++) order[k] = k;
    check_true("identity moves nothing", mismatches(N, FIRST, order) == 0);
    for (size_t k = 0; k < M; k++) order[k] = M - 1 - k;
    check_true("full reversal", mismatches(N, FIRST, order) == 0);
    for (size_t k = 0; k < M; k++) order[k] = k;
    order[10] = 20, order[20] = 13, order[13] = 10; /* a cycle in the middle */
    check_true("a stretch in the middle", mismatches(N, FIRST, order) == 0);
    for (size_t k = 0; k < M; k++) order[k] = k;
    order[0] = M - 1, order[M - 1] = 0; /* the ends swap: the stretch is everything */
    check_true("the two ends swapped", mismatches(N, FIRST, order) == 0);
    /* a shuffle (Fisher-Yates, a fixed LCG): cycles of many lengths, each moved in place */
    unsigned long long seed = 12345;
    for (size_t k = 0; k < M; k++) order[k] = k;
    for (size_t k = M - 1; k > 0; k--) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        const size_t j = (size_t)(seed >> 33) % (k + 1), t = order[k];
        order[k] = order[j], order[j] = t;
    }
    check_true("a shuffle", mismatches(N, FIRST, order) == 0);
    MPI_Finalize();
    return check_status();
}
