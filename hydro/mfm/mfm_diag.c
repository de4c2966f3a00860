/* MFM's diagnostics; see mfm_diag.h. */
#include "hydro/mfm/mfm_diag.h"

#include <stdio.h>

/* Messages printed before the rest are only counted. */
#define MAX_REPORTS 10

long mfm_step = -1;
long mfm_failures = 0;
long mfm_first_order_faces = 0;
long mfm_cavity_faces = 0;

void mfm_count_first_order(void)
{
#ifdef _OPENMP
#pragma omp atomic
#endif
    mfm_first_order_faces++;
}

void mfm_count_cavity(void)
{
#ifdef _OPENMP
#pragma omp atomic
#endif
    mfm_cavity_faces++;
}

void mfm_report_failure(const struct particles *P, size_t i, size_t j, const double rec[4], const double first[4])
{
    long n;
#ifdef _OPENMP
#pragma omp atomic capture
#endif
    n = mfm_failures++;
    if (n >= MAX_REPORTS) return;
    fprintf(stderr,
            "mfm: step %ld: the face between particle ID %llu (phase %d, rho %g, p %g, v %g %g %g) and particle "
            "ID %llu (phase %d, rho %g, p %g, v %g %g %g) has no finite HLLC flux: reconstructed face states "
            "(p, u_n) = (%g, %g) | (%g, %g), first-order (%g, %g) | (%g, %g); its accelerations are set to NaN "
            "and the run stops at the engine's finite check\n",
            mfm_step, (unsigned long long)P->id[i], P->phase[i], P->rho[i], P->pressure[i], P->vel_pred[i][0],
            P->vel_pred[i][1], P->vel_pred[i][2], (unsigned long long)P->id[j], P->phase[j], P->rho[j],
            P->pressure[j], P->vel_pred[j][0], P->vel_pred[j][1], P->vel_pred[j][2], rec[0], rec[1], rec[2], rec[3],
            first[0], first[1], first[2], first[3]);
    fflush(stderr);
}
