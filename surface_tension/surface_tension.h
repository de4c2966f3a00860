/* The surface-tension module interface, and the one place that decides whether
 * it is compiled in (Config.sh flag SURFACE_TENSION).
 *
 * SURFTEN_ENABLED is 1 with the flag, 0 without; the module's entry in the module table
 * (src/modules.c) gives the driver these functions as its hooks.
 * With the flag, surface_tension/surften.h provides, as static inline functions:
 *   struct surften_part, struct surften_params
 *   SURFTEN_PART_SIZE, SURFTEN_HAS_GRADIENT_LOOP
 *   surften_param_defs(st, defs) -> number of tags; surften_finish(st, rp, file, err, errlen)
 *   surften_print(st, out)
 *   surften_init_gradient(P, rp, st, i); surften_gradient_pair(P, rp, st, i, j, g, both);
 *   surften_end_gradient(P, rp, st, i)              colour gradient and normal
 *   surften_gradient_pair_has_terms(P, i, j)        0 where the gradient pair adds nothing
 *   surften_init_force(P, rp, st, i); surften_force_pair(P, rp, st, i, j, g, both);
 *   surften_end_force(P, rp, st, i)                 curvature and acceleration
 *   surften_force_pair_has_terms(P, i, j)           0 where the force pair adds nothing
 *   surften_timestep(P, rp, st, i)                  capillary step limit
 * Without it the same names are empty and cost neither memory nor time. */
#ifndef MFMSPH_SURFACE_TENSION_H
#define MFMSPH_SURFACE_TENSION_H

#include <math.h>
#include <stdio.h>
#include "pair.h"
#include "params.h"
#include "particles.h"
#include "runparams.h"

#ifdef SURFACE_TENSION
#define SURFTEN_ENABLED 1
#include "surface_tension/surften.h"
#else

#define SURFTEN_ENABLED 0

#define SURFTEN_PART_SIZE 0
#define SURFTEN_HAS_GRADIENT_LOOP 0

/* No surface-tension parameters in this build. */
struct surften_params {
    int unused; /* placeholder member: C has no empty structs */
};

static inline int surften_param_defs(struct surften_params *st, struct param_def *defs)
{
    (void)st, (void)defs;
    return 0;
}
static inline int surften_finish(struct surften_params *st, const struct run_params *rp, const char *file, char *err,
                                 size_t errlen)
{
    (void)st, (void)rp, (void)file, (void)err, (void)errlen;
    return 0;
}
static inline void surften_print(const struct surften_params *st, FILE *out) { (void)st, (void)out; }
#define SURFTEN_NOOP_I(name)                                                                                          \
    static inline void name(struct particles *P, const struct run_params *rp, const struct surften_params *st,       \
                            size_t i)                                                                                 \
    {                                                                                                                 \
        (void)P, (void)rp, (void)st, (void)i;                                                                         \
    }
#define SURFTEN_NOOP_PAIR(name)                                                                                       \
    static inline void name(struct particles *P, const struct run_params *rp, const struct surften_params *st,       \
                            size_t i, size_t j, const struct pair_geom *g, int both)                                  \
    {                                                                                                                 \
        (void)P, (void)rp, (void)st, (void)i, (void)j, (void)g, (void)both;                                          \
    }
static inline int surften_gradient_pair_has_terms(const struct particles *P, size_t i, size_t j)
{
    (void)P, (void)i, (void)j;
    return 0;
}
SURFTEN_NOOP_I(surften_init_gradient)
SURFTEN_NOOP_PAIR(surften_gradient_pair)
SURFTEN_NOOP_I(surften_end_gradient)
SURFTEN_NOOP_I(surften_init_force)
static inline int surften_force_pair_has_terms(const struct particles *P, size_t i, size_t j)
{
    (void)P, (void)i, (void)j;
    return 0;
}
SURFTEN_NOOP_PAIR(surften_force_pair)
SURFTEN_NOOP_I(surften_end_force)
static inline double surften_timestep(const struct particles *P, const struct run_params *rp,
                                      const struct surften_params *st, size_t i)
{
    (void)P, (void)rp, (void)st, (void)i;
    return INFINITY;
}
#endif

#endif
