/* The run's time line; see timeline.h. */
#include "timeline.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

/* Snapshot times that must stay distinct are at least this many spacings of doubles apart. */
#define TIMELINE_MIN_ULPS 16.0

int timeline_init(struct timeline *T, double t0, double t1, double dt_snap, char *err, size_t errlen)
{
    *T = (struct timeline){t0, t1, dt_snap, TIMELINE_EPS_REL * (t1 - t0), 0};
    if (!(t1 > t0) || !isfinite(t1 - t0) || !(dt_snap > 0.0) || !isfinite(dt_snap)) {
        snprintf(err, errlen, "TimeBegin %g, TimeMax %g, TimeBetSnapshot %g: the run's span TimeMax - TimeBegin and "
                 "TimeBetSnapshot must be positive and finite", t0, t1, dt_snap);
        return -1;
    }
    const double big = fmax(fabs(t0), fabs(t1));
    const double ulp = nextafter(big, INFINITY) - big; /* spacing of doubles near the run's times */
    if (t1 - t0 < TIMELINE_MIN_ULPS * ulp || dt_snap < TIMELINE_MIN_ULPS * ulp) {
        snprintf(err, errlen, "TimeBegin %.17g, TimeMax %.17g, TimeBetSnapshot %g: near t = %g doubles are %g apart, "
                 "so %s (%g) is below %g such spacings and its times cannot be told apart; shift the run's times "
                 "towards 0", t0, t1, dt_snap, big, ulp, t1 - t0 < TIMELINE_MIN_ULPS * ulp ? "the span TimeMax - "
                 "TimeBegin" : "TimeBetSnapshot", t1 - t0 < TIMELINE_MIN_ULPS * ulp ? t1 - t0 : dt_snap,
                 TIMELINE_MIN_ULPS);
        return -1;
    }
    /* interior output times t0 + k dt_snap < t1 - eps, k >= 1; counted in floating point first */
    const double ratio = (t1 - t0) / dt_snap;
    if (ratio + 1.0 > (double)TIMELINE_MAX_SNAPSHOTS) {
        snprintf(err, errlen, "TimeBetSnapshot %g from TimeBegin %g to TimeMax %g would write %.4g snapshots; at most "
                 "%d are allowed: raise TimeBetSnapshot", dt_snap, t0, t1, floor(ratio) + 2.0, TIMELINE_MAX_SNAPSHOTS);
        return -1;
    }
    long k = (long)ceil(ratio);
    while (k > 0 && t0 + (double)k * dt_snap >= t1 - T->eps) k--;
    while (t0 + (double)(k + 1) * dt_snap < t1 - T->eps) k++;
    T->nsnap = k + 2;
    return 0;
}

double timeline_snapshot_time(const struct timeline *T, long k)
{
    if (k >= T->nsnap - 1) return T->t1;
    return k <= 0 ? T->t0 : T->t0 + (double)k * T->dt_snap;
}

int timeline_check_step(const struct timeline *T, long step, double t, double dt_phys, double dt, double dt_min,
                        char *msg, size_t msglen)
{
    const double shortest = (T->t1 - T->t0) / TIMELINE_MAX_STEPS;
    const char *why = NULL;
    if (!isfinite(dt_phys)) why = "is not finite";
    else if (!(dt_phys > 0.0)) why = "is not positive";
    else if (dt_phys < dt_min) why = "fell below MinSizeTimestep";
    else if (dt_phys < shortest) why = "is so short that the run would need more than 1e12 steps";
    else if (!(t + dt > t)) why = "does not change the time (it is below the spacing of doubles at t)";
    if (!why) return 0;
    const char *hint = t + dt > t ? "the particles' step limits overflowed or collapsed (check masses, densities, "
                                    "viscosities and sound speeds)" : "shift TimeBegin and TimeMax towards 0";
    if (dt_phys < dt_min)
        snprintf(msg, msglen, "step %ld, t = %.9g: the time step %.4g %s %.4g", step, t, dt_phys, why, dt_min);
    else
        snprintf(msg, msglen, "step %ld, t = %.9g: the time step dt = %.4g %s (TimeBegin %.15g, TimeMax %.15g); %s",
                 step, t, dt_phys, why, T->t0, T->t1, hint);
    return -1;
}
