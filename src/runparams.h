/* The engine's run-time parameters (the tags of the parameter file) and the
 * per-phase physics derived from them. */
#ifndef MFMSPH_RUNPARAMS_H
#define MFMSPH_RUNPARAMS_H

#include "common.h"
#include "eos.h"
#include "params.h"
#include "timeline.h"

struct run_params {
    char InitCondFile[PARAM_STRLEN]; /* IC file, GIZMO HDF5 */
    char OutputDir[PARAM_STRLEN];    /* folder for snapshots and logs */
    double TimeBegin;                /* start time [time] */
    double TimeMax;                  /* end time [time] */
    double TimeBetSnapshot;          /* interval between snapshots [time] */
    double CourantFac;               /* acoustic Courant factor [-] */
    double MaxSizeTimestep;          /* largest step [time] */
    double MinSizeTimestep;          /* a smaller step stops the run [time]; 0: no floor */
    double BoxSize;                  /* box side [length] */
    double DesNumNgb;                /* target neighbour number; 0 keeps the IC's H */
    double BackgroundPressure;       /* p0 of the Tait EOS [pressure] */
    double TimeLimitCPU;             /* wall-clock seconds after which the run writes a restart and stops; 0: none */
    double CpuTimeBetRestartFile;    /* wall-clock seconds between restart files; 0: none */
    struct param_list PhaseReferenceDensity; /* rho0 per phase */
    struct param_list PhaseSoundSpeed;       /* a per phase */
    struct param_list PhasePolytropicIndex;  /* gamma per phase */
#ifdef VISCOSITY
    struct param_list PhaseDynamicViscosity; /* mu per phase [pressure time] */
#endif

    /* derived */
    int nphases;                       /* number of phases */
    struct eos_phase eos[MAX_PHASES];  /* EOS constants per phase */
    double nu[MAX_PHASES];             /* kinematic viscosity mu/rho0 per phase (0 without VISCOSITY) */
    struct timeline timeline;          /* snapshot times and end tolerance from TimeBegin, TimeMax, TimeBetSnapshot */
};

/* Fill defs (room for at least 32) with the engine's tags pointing into rp; returns their number. */
int runparams_defs(struct run_params *rp, struct param_def *defs);

/* The optional modules' tags, for a clear error when a build lacks them. Sets *n. */
const struct param_foreign *runparams_foreign(int *n);

/* Check relations between tags and derive the phase table; 0 or -1 with err set. */
int runparams_finish(struct run_params *rp, const char *filename, char *err, size_t errlen);

#endif
