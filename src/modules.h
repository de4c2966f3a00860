/* The physics modules of a build, in one table (src/modules.c): the hydro method, surface
 * tension, uniform gravity and wall particles. An entry names the module's parameter block,
 * its tags, and its per-particle hooks; the driver calls every non-NULL hook of every module,
 * in table order, at that hook's point of the step, so adding a module is adding one entry
 * (and its index below). Entries exist in every build: a module whose Config.sh flag is off
 * has NULL hooks (its tags are refused by src/runparams.c, naming the flag).
 *
 * The per-pair work is not in the table: pair functions must inline into the neighbour loop,
 * so the driver's pair_interact (src/forces.c) calls them by name. */
#ifndef MFMSPH_MODULES_H
#define MFMSPH_MODULES_H

#include <stddef.h>
#include "params.h"
#include "particles.h"
#include "runparams.h"

/* The per-particle points of a step where a module may act, in the order a step meets them. */
enum module_hook {
    HOOK_INIT_DENSITY,  /* before the density loop: zero the module's density sums of i */
    HOOK_END_DENSITY,   /* after it (and the smoothing-length iteration): density, pressure, ... of i */
    HOOK_INIT_GRADIENT, /* before the gradient loop (run only when a module asks for it) */
    HOOK_END_GRADIENT,  /* after it: gradients, normals */
    HOOK_INIT_FORCE,    /* before the force loop: zero the force sums */
    HOOK_END_FORCE,     /* after it: finish i's acceleration (body forces go here) */
    MODULE_NHOOKS
};

/* A per-particle hook: the module's step at that point on every local slot i in [0, n), with
 * the engine's parameters rp and the module's own mp. The loop over the particles is the
 * module's (MODULE_EACH_PARTICLE in src/modules.c), so that its per-particle function inlines
 * into it instead of being called through the table once per particle. */
typedef void (*module_particles_fn)(struct particles *P, const struct run_params *rp, const void *mp, size_t n);

/* One module. Any function may be NULL: the module has nothing to do there. */
struct module {
    const char *name;   /* printable name */
    size_t params_size; /* bytes of the module's parameter block (the driver allocates it zeroed); 0: none */
    /* register the module's tags in defs, pointing into mp; returns how many */
    int (*param_defs)(void *mp, struct param_def *defs);
    /* check the parsed tags against the run's and derive tables; 0, or -1 with err set */
    int (*param_finish)(void *mp, const struct run_params *rp, const char *file, char *err, size_t errlen);
    /* once per rank when the particles are in place (fresh or resumed run); 0, or -1 with err set */
    int (*init)(void *mp, struct particles *P, const struct run_params *rp, char *err, size_t errlen);
    /* free what the module allocated inside its block (the driver frees the block itself) */
    void (*release)(void *mp);
    int gradient_loop;                  /* 1: its pair functions need the gradient loop */
    module_particles_fn hook[MODULE_NHOOKS]; /* per-particle hooks, indexed by enum module_hook */
    /* largest step particle i allows [time] */
    double (*timestep)(const struct particles *P, const struct run_params *rp, const void *mp, size_t i);
    const char *timestep_name; /* name of that limit in the dry run's JSON (NULL: no limit of its own) */
};

/* Index of each module in the table (pair_interact reaches a module's parameters by it). */
enum module_index { MODULE_HYDRO, MODULE_SURFACE_TENSION, MODULE_GRAVITY, MODULE_WALLS, MODULE_COUNT };

/* The table, in the order hooks run. */
extern const struct module *const modules[MODULE_COUNT];

#endif
