/* The engine's parameter tags; see runparams.h. */
#include "runparams.h"

#include <float.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int runparams_defs(struct run_params *rp, struct param_def *defs)
{
    const double big = DBL_MAX;
    const struct param_def d[] = {
        {"InitCondFile", PARAM_STRING, rp->InitCondFile, 0, 0, "initial conditions, GIZMO-format HDF5"},
        {"OutputDir", PARAM_STRING, rp->OutputDir, 0, 0, "folder for snapshots and logs"},
        {"TimeBegin", PARAM_DOUBLE, &rp->TimeBegin, -big, big, "start time"},
        {"TimeMax", PARAM_DOUBLE, &rp->TimeMax, -big, big, "end time"},
        {"TimeBetSnapshot", PARAM_DOUBLE, &rp->TimeBetSnapshot, DBL_MIN, big, "time between snapshots"},
        {"CourantFac", PARAM_DOUBLE, &rp->CourantFac, DBL_MIN, 1.0, "acoustic Courant factor, dt <= C 1.5dx/(c+|u|)"},
        {"MaxSizeTimestep", PARAM_DOUBLE, &rp->MaxSizeTimestep, DBL_MIN, big, "largest time step"},
        {"MinSizeTimestep", PARAM_DOUBLE, &rp->MinSizeTimestep, 0.0, big, "smaller steps stop the run; 0: no floor"},
        {"BoxSize", PARAM_DOUBLE, &rp->BoxSize, DBL_MIN, big, "side of the (periodic) box"},
        {"DesNumNgb", PARAM_DOUBLE, &rp->DesNumNgb, 0.0, 10000.0, "target neighbour number; 0 keeps the IC's SmoothingLength"},
        {"BackgroundPressure", PARAM_DOUBLE, &rp->BackgroundPressure, -big, big, "background pressure p0 of the Tait EOS"},
        {"TimeLimitCPU", PARAM_DOUBLE, &rp->TimeLimitCPU, 0.0, big, "wall seconds before writing a restart and stopping; 0: no limit"},
        {"CpuTimeBetRestartFile", PARAM_DOUBLE, &rp->CpuTimeBetRestartFile, 0.0, big, "wall seconds between restart files; 0: none"},
        {"PhaseReferenceDensity", PARAM_LIST, &rp->PhaseReferenceDensity, DBL_MIN, big, "reference density rho0 per phase"},
        {"PhaseSoundSpeed", PARAM_LIST, &rp->PhaseSoundSpeed, DBL_MIN, big, "artificial sound speed a per phase"},
        {"PhasePolytropicIndex", PARAM_LIST, &rp->PhasePolytropicIndex, 1.0, 100.0, "polytropic exponent gamma per phase"},
#ifdef VISCOSITY
        {"PhaseDynamicViscosity", PARAM_LIST, &rp->PhaseDynamicViscosity, 0.0, big, "dynamic viscosity mu per phase"},
#endif
    };
    const int n = (int)(sizeof d / sizeof d[0]);
    memcpy(defs, d, sizeof d);
    return n;
}

const struct param_foreign *runparams_foreign(int *n)
{
    static const struct param_foreign f[] = {
        {"PhaseDynamicViscosity", "VISCOSITY"},
        {"SurfaceTensionCoeff", "SURFACE_TENSION"},
        {"GravityAcceleration_X", "GRAVITY_UNIFORM"},
        {"GravityAcceleration_Y", "GRAVITY_UNIFORM"},
        {"GravityAcceleration_Z", "GRAVITY_UNIFORM"},
    };
    *n = (int)(sizeof f / sizeof f[0]);
    return f;
}

/* All per-phase lists must have as many entries as PhaseReferenceDensity. */
static int check_list(const struct param_list *l, const char *tag, int nphases, const char *filename, char *err,
                      size_t errlen)
{
    if (l->n == nphases) return 0;
    snprintf(err, errlen, "%s: tag '%s' has %d entries but PhaseReferenceDensity has %d (one per phase)", filename,
             tag, l->n, nphases);
    return -1;
}

/* GIZMO's convention: an InitCondFile that does not exist but does with ".hdf5" appended
 * names that file (the name is left as given when neither exists, for the reader's error). */
static void runparams_complete_ic_name(char *name)
{
    char with_ext[PARAM_STRLEN + 8];
    snprintf(with_ext, sizeof with_ext, "%s.hdf5", name);
    if (access(name, F_OK) != 0 && access(with_ext, F_OK) == 0 && strlen(with_ext) < PARAM_STRLEN)
        strcpy(name, with_ext);
}

int runparams_finish(struct run_params *rp, const char *filename, char *err, size_t errlen)
{
    if (!(rp->TimeMax > rp->TimeBegin)) {
        snprintf(err, errlen, "%s: TimeMax (%g) must be larger than TimeBegin (%g)", filename, rp->TimeMax,
                 rp->TimeBegin);
        return -1;
    }
    if (rp->MinSizeTimestep >= rp->MaxSizeTimestep) {
        snprintf(err, errlen, "%s: MinSizeTimestep (%g) must be smaller than MaxSizeTimestep (%g)", filename,
                 rp->MinSizeTimestep, rp->MaxSizeTimestep);
        return -1;
    }
    runparams_complete_ic_name(rp->InitCondFile);
    char msg[1024];
    if (timeline_init(&rp->timeline, rp->TimeBegin, rp->TimeMax, rp->TimeBetSnapshot, msg, sizeof msg)) {
        snprintf(err, errlen, "%s: %s", filename, msg);
        return -1;
    }
    rp->nphases = rp->PhaseReferenceDensity.n;
    if (check_list(&rp->PhaseSoundSpeed, "PhaseSoundSpeed", rp->nphases, filename, err, errlen) ||
        check_list(&rp->PhasePolytropicIndex, "PhasePolytropicIndex", rp->nphases, filename, err, errlen))
        return -1;
#ifdef VISCOSITY
    if (check_list(&rp->PhaseDynamicViscosity, "PhaseDynamicViscosity", rp->nphases, filename, err, errlen))
        return -1;
#endif
    for (int k = 0; k < rp->nphases; k++) {
        rp->eos[k] = eos_phase_make(rp->PhaseReferenceDensity.v[k], rp->PhaseSoundSpeed.v[k],
                                    rp->PhasePolytropicIndex.v[k], rp->BackgroundPressure);
#ifdef VISCOSITY
        rp->nu[k] = rp->PhaseDynamicViscosity.v[k] / rp->PhaseReferenceDensity.v[k];
#else
        rp->nu[k] = 0.0;
#endif
    }
    return 0;
}
