/* The run's time line: snapshot times, the end tolerance, and the checks that keep a
 * step from failing to advance.
 *
 * Snapshot k (k = 0, 1, ...) is due at TimeBegin + k TimeBetSnapshot, computed from k
 * (never by repeated additions, which drift and, at large times, stop changing); the
 * last snapshot is at TimeMax. Times within `eps` of each other are the same time;
 * eps depends only on the run's span TimeMax - TimeBegin. */
#ifndef MFMSPH_TIMELINE_H
#define MFMSPH_TIMELINE_H

#include <stddef.h>

/* Most snapshots a run may write; more is refused at start, naming the count. */
#define TIMELINE_MAX_SNAPSHOTS 10000
/* Most steps a run may need: a step shorter than span / TIMELINE_MAX_STEPS is a failure. */
#define TIMELINE_MAX_STEPS 1e12
/* Relative end tolerance: eps = TIMELINE_EPS_REL (TimeMax - TimeBegin). */
#define TIMELINE_EPS_REL 1e-12

struct timeline {
    double t0;      /* TimeBegin [time] */
    double t1;      /* TimeMax [time] */
    double dt_snap; /* TimeBetSnapshot [time] */
    double eps;     /* times closer than this are the same [time] */
    long nsnap;     /* snapshots the run writes: at t0, the interior output times and t1 */
};

/* Lay out the time line; 0, or -1 with err naming the parameters (snapshot times that
 * would repeat, or more than TIMELINE_MAX_SNAPSHOTS snapshots). */
int timeline_init(struct timeline *T, double t0, double t1, double dt_snap, char *err, size_t errlen);

/* Time of snapshot k (0 <= k < nsnap); t1 for k >= nsnap - 1. */
double timeline_snapshot_time(const struct timeline *T, long k);

/* Check the step about to be taken at time t (step number `step`): dt_phys the step the
 * particles allow, dt the one taken (dt_phys cut to the next output time), dt_min the
 * MinSizeTimestep floor (0: none). A step that is not finite, not positive, below the
 * floor, shorter than span / TIMELINE_MAX_STEPS, or that leaves t unchanged, is a
 * failure: returns -1 with msg naming step, time and step size; else 0. */
int timeline_check_step(const struct timeline *T, long step, double t, double dt_phys, double dt, double dt_min,
                        char *msg, size_t msglen);

#endif
