/* Parameters of the surface-tension module: the tag SurfaceTensionCoeff and the
 * per-phase-pair table derived from it.
 *
 *   SurfaceTensionCoeff  s                one value: every pair of phases has sigma = s
 *   SurfaceTensionCoeff  s01,s02,..,s12,.. one value per phase pair, in the order
 *                                          (0,1),(0,2),...,(0,P-1),(1,2),...,(P-2,P-1)
 * sigma is a force per length of interface (an energy per area in 3D) and must be
 * >= 0. With two phases the two forms are the same. The tag is read as text and
 * split here, because a table of P(P-1)/2 pairs outgrows the engine's per-phase
 * lists (MAX_PHASES entries) once P > 4. */
#ifndef MFMSPH_SURFTEN_PARAMS_H
#define MFMSPH_SURFTEN_PARAMS_H

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "common.h"
#include "params.h"
#include "runparams.h"

/* Safety factor of the capillary step dt <= C sqrt(rhobar h^3 / (2 pi sigma)) (Brackbill et al. 1992). */
#define SURFTEN_DT_FACTOR 0.25

/* The module's parameters and derived tables. */
struct surften_params {
    char SurfaceTensionCoeff[PARAM_STRLEN]; /* the tag's text: one sigma, or one per phase pair */
    int nphases;                            /* number of phases (copied from the run) */
    double sigma[MAX_PHASES][MAX_PHASES];   /* sigma of each phase pair, symmetric, 0 on the diagonal [force/length] */
    double dt_coeff[MAX_PHASES];            /* per phase a: SURFTEN_DT_FACTOR min_b sqrt(rhobar_ab / (2 pi sigma_ab)),
                                               so that dt <= dt_coeff h^(3/2); INFINITY without an interface */
};

/* The module's tag; returns the number of definitions written into defs. */
static inline int surften_param_defs(struct surften_params *st, struct param_def *defs)
{
    defs[0] = (struct param_def){"SurfaceTensionCoeff", PARAM_STRING, st->SurfaceTensionCoeff, 0, 0,
                                 "surface tension sigma: one value, or one per phase pair (0,1),(0,2),..,(1,2),.."};
    return 1;
}

/* Number of phase pairs of P phases. */
static inline int surften_npairs(int nphases)
{
    return nphases * (nphases - 1) / 2;
}

/* Split the tag into numbers; the count, or -1 with err set. */
static inline int surften_parse_list(const char *text, double *v, int vmax, const char *file, char *err,
                                     size_t errlen)
{
    int n = 0;
    const char *s = text;
    for (;;) {
        char *end;
        errno = 0;
        const double x = strtod(s, &end);
        while (*end == ' ' || *end == '\t') end++;
        if (end == s || (*end != ',' && *end != '\0') || errno == ERANGE || !isfinite(x)) {
            snprintf(err, errlen, "%s: tag 'SurfaceTensionCoeff': entry %d of '%s' is not a number", file, n + 1,
                     text);
            return -1;
        }
        if (x < 0.0) {
            snprintf(err, errlen, "%s: tag 'SurfaceTensionCoeff': entry %d = %g is negative", file, n + 1, x);
            return -1;
        }
        if (n == vmax) {
            snprintf(err, errlen, "%s: tag 'SurfaceTensionCoeff': more than %d entries", file, vmax);
            return -1;
        }
        v[n++] = x;
        if (*end == '\0') return n;
        s = end + 1;
    }
}

/* Build the pair table and the step coefficients; 0, or -1 with err set. */
static inline int surften_finish(struct surften_params *st, const struct run_params *rp, const char *file, char *err,
                                 size_t errlen)
{
    const int P = rp->nphases, npairs = surften_npairs(P);
    double v[MAX_PHASES * MAX_PHASES];
    const int n = surften_parse_list(st->SurfaceTensionCoeff, v, MAX_PHASES * MAX_PHASES, file, err, errlen);
    if (n < 0) return -1;
    if (n != 1 && n != npairs) {
        snprintf(err, errlen,
                 "%s: tag 'SurfaceTensionCoeff' has %d entries; with %d phases give one value for every pair or "
                 "%d, one per pair (0,1),(0,2),..,(1,2),..",
                 file, n, P, npairs);
        return -1;
    }
    st->nphases = P;
    memset(st->sigma, 0, sizeof st->sigma);
    for (int a = 0, k = 0; a < P; a++)
        for (int b = a + 1; b < P; b++, k++) st->sigma[a][b] = st->sigma[b][a] = n == 1 ? v[0] : v[k];
    for (int a = 0; a < P; a++) {
        st->dt_coeff[a] = INFINITY;
        for (int b = 0; b < P; b++) {
            if (b == a || st->sigma[a][b] == 0.0) continue;
            /* rhobar: mean reference density of the two phases that meet */
            const double rhobar = 0.5 * (rp->eos[a].rho0 + rp->eos[b].rho0);
            st->dt_coeff[a] = fmin(st->dt_coeff[a], SURFTEN_DT_FACTOR * sqrt(rhobar / (2.0 * M_PI * st->sigma[a][b])));
        }
    }
    return 0;
}

/* Print the sigma table (start-up log). */
static inline void surften_print(const struct surften_params *st, FILE *out)
{
    fprintf(out, "surface tension (Adami et al. 2010), sigma per phase pair:\n");
    for (int a = 0; a < st->nphases; a++)
        for (int b = a + 1; b < st->nphases; b++) fprintf(out, "  phases %d-%d: sigma = %g\n", a, b, st->sigma[a][b]);
}

#endif
