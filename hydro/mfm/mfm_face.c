/* MFM's per-phase-pair face constants; see hydro_mfm.h. */
#include "hydro/mfm/mfm_face.h"

double mfm_mu_face[MAX_PHASES][MAX_PHASES];

void mfm_face_tables(const struct run_params *rp)
{
    for (int a = 0; a < rp->nphases; a++)
        for (int b = 0; b < rp->nphases; b++) {
            /* the same products as the particles' own mu = nu rho0, so a pair's value is bitwise
             * what 2 mu_i mu_j / (mu_i + mu_j) gives from them */
            const double mu_a = rp->nu[a] * rp->eos[a].rho0, mu_b = rp->nu[b] * rp->eos[b].rho0;
            const double msum = mu_a + mu_b;
            mfm_mu_face[a][b] = msum > 0.0 ? 2.0 * mu_a * mu_b / msum : 0.0;
        }
}
