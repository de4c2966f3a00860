/* The module table; see modules.h. Each module's entry adapts its interface header's
 * functions to the table's signatures. */
#include "modules.h"

#include "gravity.h"
#include "hydro/hydro.h"
#include "surface_tension/surface_tension.h"
#include "walls.h"

/* Define hook `name`, which runs the statement `call` (of P, rp, mp and i) on every local
 * particle i in [0, n), on all threads of an OPENMP build. */
#define MODULE_EACH_PARTICLE(name, call)                                                                              \
    static void name(struct particles *P, const struct run_params *rp, const void *mp, size_t n)                      \
    {                                                                                                                  \
        (void)P, (void)rp, (void)mp;                                                                                   \
        PARALLEL_FOR                                                                                                   \
        for (size_t i = 0; i < n; i++) call;                                                                           \
    }

/* ------------------------------------------------------------- the hydro method (hydro/hydro.h) */

MODULE_EACH_PARTICLE(hydro_hook_init_density, hydro_init_density(P, rp, i))
MODULE_EACH_PARTICLE(hydro_hook_end_density, hydro_end_density(P, rp, i))
MODULE_EACH_PARTICLE(hydro_hook_init_gradient, hydro_init_gradient(P, rp, i))
MODULE_EACH_PARTICLE(hydro_hook_end_gradient, hydro_end_gradient(P, rp, i))
MODULE_EACH_PARTICLE(hydro_hook_init_force, hydro_init_force(P, rp, i))
MODULE_EACH_PARTICLE(hydro_hook_end_force, hydro_end_force(P, rp, i))

/* The compiled-in method; its time step is the engine's (src/timestep.h), not a hook. */
static const struct module hydro_module = {
    .name = HYDRO_NAME,
    .gradient_loop = HYDRO_HAS_GRADIENT_LOOP,
    .hook = {[HOOK_INIT_DENSITY] = hydro_hook_init_density,
             [HOOK_END_DENSITY] = hydro_hook_end_density,
             [HOOK_INIT_GRADIENT] = HYDRO_HAS_GRADIENT_LOOP ? hydro_hook_init_gradient : NULL,
             [HOOK_END_GRADIENT] = HYDRO_HAS_GRADIENT_LOOP ? hydro_hook_end_gradient : NULL,
             [HOOK_INIT_FORCE] = hydro_hook_init_force,
             [HOOK_END_FORCE] = hydro_hook_end_force},
};

/* ------------------------------------------------------------- surface tension (surface_tension/) */

static int st_param_defs(void *mp, struct param_def *defs) { return surften_param_defs(mp, defs); }
static int st_param_finish(void *mp, const struct run_params *rp, const char *file, char *err, size_t errlen)
{
    return surften_finish(mp, rp, file, err, errlen);
}
MODULE_EACH_PARTICLE(st_init_gradient, surften_init_gradient(P, rp, mp, i))
MODULE_EACH_PARTICLE(st_end_gradient, surften_end_gradient(P, rp, mp, i))
MODULE_EACH_PARTICLE(st_init_force, surften_init_force(P, rp, mp, i))
/* a wall's acceleration is the fluid's reaction alone: no capillary force of its own */
MODULE_EACH_PARTICLE(st_end_force, if (!walls_is_wall(P, i)) surften_end_force(P, rp, mp, i))
static double st_timestep(const struct particles *P, const struct run_params *rp, const void *mp, size_t i)
{
    return surften_timestep(P, rp, mp, i);
}

/* Only its parameter block and the name of its limit without the flag (the dry run reports
 * "capillary" as infinite in every build). */
static const struct module surface_tension_module = {
    .name = SURFTEN_ENABLED ? "surface tension" : "surface tension (not in this build)",
    .params_size = SURFTEN_ENABLED ? sizeof(struct surften_params) : 0,
    .param_defs = SURFTEN_ENABLED ? st_param_defs : NULL,
    .param_finish = SURFTEN_ENABLED ? st_param_finish : NULL,
    .gradient_loop = SURFTEN_HAS_GRADIENT_LOOP,
    .hook = {[HOOK_INIT_GRADIENT] = SURFTEN_ENABLED ? st_init_gradient : NULL,
             [HOOK_END_GRADIENT] = SURFTEN_ENABLED ? st_end_gradient : NULL,
             [HOOK_INIT_FORCE] = SURFTEN_ENABLED ? st_init_force : NULL,
             [HOOK_END_FORCE] = SURFTEN_ENABLED ? st_end_force : NULL},
    .timestep = SURFTEN_ENABLED ? st_timestep : NULL,
    .timestep_name = "capillary",
};

/* ------------------------------------------------------------- uniform gravity (src/gravity.h) */

static int grav_param_defs(void *mp, struct param_def *defs) { return gravity_param_defs(mp, defs); }
static int grav_param_finish(void *mp, const struct run_params *rp, const char *file, char *err, size_t errlen)
{
    (void)rp;
    return gravity_finish(mp, file, err, errlen);
}
/* walls are never kicked: they get no body force */
MODULE_EACH_PARTICLE(grav_end_force, if (!walls_is_wall(P, i)) gravity_add(P, mp, i))

/* A body force after the forces (its acceleration meets the engine's acceleration limit);
 * without the flag no block, and its tags are refused by src/runparams.c. */
static const struct module gravity_module = {
    .name = GRAVITY_ENABLED ? "gravity" : "gravity (not in this build)",
    .params_size = GRAVITY_ENABLED ? sizeof(struct gravity_params) : 0,
    .param_defs = GRAVITY_ENABLED ? grav_param_defs : NULL,
    .param_finish = GRAVITY_ENABLED ? grav_param_finish : NULL,
    .hook = {[HOOK_END_FORCE] = GRAVITY_ENABLED ? grav_end_force : NULL},
};

/* ------------------------------------------------------------- wall particles (src/walls.h) */

#ifdef BOX_BND_PARTICLES
static void walls_release(void *mp) { walls_free(mp); }
#endif

/* Its block is the wall-state loop's sums (struct walls); that loop and the wall faces are
 * pair work, in src/forces.c, and its skips (kick, time step, sums) are the engine's
 * (src/step.c, src/driver.c). No tags, no hooks. */
static const struct module walls_module = {
    .name = WALLS_ENABLED ? "walls" : "walls (not in this build)",
#ifdef BOX_BND_PARTICLES
    .params_size = sizeof(struct walls),
    .release = walls_release,
#endif
};

/* ------------------------------------------------------------- the table */

const struct module *const modules[MODULE_COUNT] = {
    [MODULE_HYDRO] = &hydro_module,
    [MODULE_SURFACE_TENSION] = &surface_tension_module,
    [MODULE_GRAVITY] = &gravity_module,
    [MODULE_WALLS] = &walls_module,
};
