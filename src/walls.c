/* Wall particles, the engine's side; see walls.h. */
#include "walls.h"

#ifdef BOX_BND_PARTICLES

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "eos.h"
#include "mpiutil.h"

void walls_init_extrapolation(struct walls *Wl, struct particles *P, const double g[3])
{
    Wl->sum = mpi_scratch_grow(Wl->sum, &Wl->cap, (P->n_local + 1) * sizeof *Wl->sum, "the wall sums");
    memset(Wl->sum, 0, P->n_local * sizeof *Wl->sum);
    for (size_t i = 0; i < P->n_local; i++) P->wall_gap[i] = INFINITY;
    for (int k = 0; k < 3; k++) Wl->g[k] = g[k];
}

/* Wall i's normal -grad c / |grad c| from the gradient of the walls' kernel sum: it points out of the
 * wall, into the fluid; 0 where the walls around i are symmetric, no wall surface within its support
 * (|grad c| H_i under 1e-8 of its kernel sum omega_i, about grad c's size at a surface: round-off).
 * On a lattice grad c is minus the fluid's sum of grad W, so a wall whose nearest fluid lies at the
 * edge of its support (r > 0.95 H, W ~ 1e-13 of W(0)) falls under the floor too: its faces, which
 * carry that W, keep the pair's direction (hydro/mfm/mfm_wall.h). */
static void walls_set_normal(struct particles *P, size_t i, const double grad[3])
{
    double g2 = 0.0;
    for (int k = 0; k < DIM; k++) g2 += grad[k] * grad[k];
    const double floor = 1e-8 * P->wsum[i] / P->H[i];
    const double scale = g2 > floor * floor ? -1.0 / sqrt(g2) : 0.0;
    for (int k = 0; k < 3; k++) P->wall_normal[i][k] = k < DIM ? scale * grad[k] : 0.0;
}

void walls_end_extrapolation(const struct walls *Wl, struct particles *P, const struct run_params *rp, size_t i)
{
    if (!P->wall[i]) return;
    const double *s = Wl->sum[i];
    walls_set_normal(P, i, s + WALLS_SUM_GRAD);
    const struct eos_phase *e = &rp->eos[P->phase[i]];
    double p = rp->BackgroundPressure;
    for (int k = 0; k < 3; k++) P->vel_pred[i][k] = P->vel[i][k];
    if (s[0] > 0.0) {
        /* eq. (22) with a_w = 0: the fluid's mean pressure plus the hydrostatic head to the wall */
        double head = 0.0;
        for (int k = 0; k < DIM; k++) head += Wl->g[k] * s[2 + k];
        p = (s[1] + head) / s[0];
#ifdef BOX_BND_FREE_SLIP
        /* free slip: the fluid's own mean velocity u~_w, so that the gradients see no shear at the wall;
         * the normal velocity is held by the pressure (SPH) and the reflecting faces (MFM) */
        for (int k = 0; k < DIM; k++) P->vel_pred[i][k] = s[5 + k] / s[0];
#else
        /* eq. (23): the velocity mirrored about the wall's, so that it is u_w on the wall face */
        for (int k = 0; k < DIM; k++) P->vel_pred[i][k] = 2.0 * P->vel[i][k] - s[5 + k] / s[0];
#endif
#ifdef SURFACE_TENSION
        /* the colour of the fluid nearest in weight: the interface continues into the wall as its mirror */
        int best = P->phase[i];
        for (int ph = 0; ph < rp->nphases; ph++)
            if (s[8 + ph] > s[8 + best]) best = ph;
        P->phase[i] = best;
        e = &rp->eos[best];
#endif
    }
    P->pressure[i] = p;
    double rho = eos_density_from_pressure(e, p);
    if (!(rho > 0.0)) rho = e->rho0; /* below the tension limit: a wall holds no cavity */
    P->rho[i] = rho;
    P->csound[i] = eos_soundspeed_from_density(e, rho);
}

void walls_force_local(const struct particles *P, double F[3])
{
    F[0] = F[1] = F[2] = 0.0;
    for (size_t i = 0; i < P->n_local; i++)
        if (P->wall[i])
            for (int k = 0; k < DIM; k++) F[k] += P->mass[i] * P->acc[i][k];
}

void walls_free(struct walls *Wl)
{
    free(Wl->sum);
    Wl->sum = NULL;
    Wl->cap = 0;
}

#endif
