/* A uniform body force (Config.sh flag GRAVITY_UNIFORM): every fluid particle gets the
 * constant acceleration g = (GravityAcceleration_X, _Y, _Z) added to its hydrodynamic one.
 * Wall particles (BOX_BND_PARTICLES) get none: they are never kicked. The acceleration
 * enters the time step's acceleration limit like any other (src/timestep.h), and the wall
 * boundary condition extrapolates the wall pressure with it (src/walls.h).
 *
 * It is an entry of the module table (src/modules.c): its tags through the table's
 * registration, gravity_add in the end-of-force hook. Without the flag the same names exist,
 * g is zero, nothing is added and the three tags are refused with a message naming the flag
 * (src/runparams.c). */
#ifndef MFMSPH_GRAVITY_H
#define MFMSPH_GRAVITY_H

#include <float.h>
#include <stdio.h>
#include "common.h"
#include "params.h"
#include "particles.h"

/* The body force. */
struct gravity_params {
    double g[3]; /* uniform acceleration [length/time^2]; z is 0 in 2D */
};

#ifdef GRAVITY_UNIFORM

#define GRAVITY_ENABLED 1

/* The gravity tags, pointing into gp; returns their number (3). */
static inline int gravity_param_defs(struct gravity_params *gp, struct param_def *defs)
{
    const double big = DBL_MAX;
    const struct param_def d[] = {
        {"GravityAcceleration_X", PARAM_DOUBLE, &gp->g[0], -big, big, "uniform body acceleration, x component"},
        {"GravityAcceleration_Y", PARAM_DOUBLE, &gp->g[1], -big, big, "uniform body acceleration, y component"},
        {"GravityAcceleration_Z", PARAM_DOUBLE, &gp->g[2], -big, big, "uniform body acceleration, z component (0 in 2D)"},
    };
    for (int k = 0; k < 3; k++) defs[k] = d[k];
    return 3;
}

/* A 2D build has no z: a non-zero GravityAcceleration_Z is refused; 0 or -1 with err. */
static inline int gravity_finish(const struct gravity_params *gp, const char *file, char *err, size_t errlen)
{
    if (DIM == 2 && gp->g[2] != 0.0) {
        snprintf(err, errlen, "%s: GravityAcceleration_Z is %g, but this is a 2D build (BOX_SPATIAL_DIMENSION=2): "
                 "it must be 0", file, gp->g[2]);
        return -1;
    }
    return 0;
}

/* Add g to the acceleration of particle i. */
static inline void gravity_add(struct particles *P, const struct gravity_params *gp, size_t i)
{
    for (int k = 0; k < DIM; k++) P->acc[i][k] += gp->g[k];
}

#else

#define GRAVITY_ENABLED 0

static inline int gravity_param_defs(struct gravity_params *gp, struct param_def *defs)
{
    (void)defs;
    gp->g[0] = gp->g[1] = gp->g[2] = 0.0;
    return 0;
}

static inline int gravity_finish(const struct gravity_params *gp, const char *file, char *err, size_t errlen)
{
    (void)gp, (void)file, (void)err, (void)errlen;
    return 0;
}

static inline void gravity_add(struct particles *P, const struct gravity_params *gp, size_t i)
{
    (void)P, (void)gp, (void)i;
}

#endif

#endif
