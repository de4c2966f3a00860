/* The time line: snapshot times are TimeBegin + k TimeBetSnapshot computed from k, the
 * last is TimeMax, the end tolerance follows the span only, absurd snapshot counts and
 * times that doubles cannot tell apart are refused at start, and a step that cannot advance
 * the run is a failure whatever MinSizeTimestep is. */
#include <float.h>
#include <math.h>
#include <string.h>
#include "check.h"
#include "timeline.h"

int main(void)
{
    struct timeline T;
    char err[1024];
    check_true("0..1 every 0.1 lays out", timeline_init(&T, 0.0, 1.0, 0.1, err, sizeof err) == 0);
    /* t = 0, 0.1, ..., 0.9 and 1: 0.1 * 10 lies within eps of 1 and merges with TimeMax */
    check_true("11 snapshots from 0 to 1 every 0.1", T.nsnap == 11);
    double worst = 0.0;
    for (long k = 1; k < T.nsnap - 1; k++) {
        worst = fmax(worst, fabs(timeline_snapshot_time(&T, k) - (0.0 + (double)k * 0.1)));
    }
    check_small("snapshot k is TimeBegin + k TimeBetSnapshot exactly", worst, 0.0);
    check_small("the last snapshot is TimeMax", timeline_snapshot_time(&T, T.nsnap - 1) - 1.0, 0.0);
    check_small("end tolerance is 1e-12 of the span", T.eps - 1e-12, 0.0);

    /* a very large TimeBetSnapshot: one snapshot at the start, one at TimeMax, and the end
     * tolerance still follows the span (it used to scale with TimeBetSnapshot and end the run early) */
    check_true("huge TimeBetSnapshot lays out", timeline_init(&T, 0.0, 2.0, 1e300, err, sizeof err) == 0);
    check_true("huge TimeBetSnapshot: snapshots at start and end only", T.nsnap == 2);
    check_small("huge TimeBetSnapshot: eps from the span", T.eps - 2e-12, 0.0);
    check_small("huge TimeBetSnapshot: the end is TimeMax", timeline_snapshot_time(&T, 1) - 2.0, 0.0);

    /* an interval that does not divide the span: 0, 0.3, 0.6, 0.9, 1 */
    timeline_init(&T, 0.0, 1.0, 0.3, err, sizeof err);
    check_true("0.3 into 1: five snapshots", T.nsnap == 5);
    check_small("0.3 into 1: third at 0.6", timeline_snapshot_time(&T, 2) - 0.6, 1e-16);

    /* an absurd number of snapshots is refused, naming the count */
    err[0] = '\0';
    check_true("1e-7 over 1 is refused", timeline_init(&T, 0.0, 1.0, 1e-7, err, sizeof err) != 0);
    check_true("the refusal names the count and the limit", strstr(err, "1e+07 snapshots") && strstr(err, "10000"));
    if (!strstr(err, "1e+07 snapshots")) printf("     got: %s\n", err);
    check_true("the limit itself is accepted", timeline_init(&T, 0.0, 1.0, 1.0 / 9998.0, err, sizeof err) == 0);

    /* a start time where TimeBetSnapshot is below the spacing of doubles */
    err[0] = '\0';
    check_true("TimeBegin 1e17, interval 1 refused", timeline_init(&T, 1e17, 1e17 + 1e5, 1.0, err, sizeof err) != 0);
    check_true("the refusal names TimeBetSnapshot", strstr(err, "TimeBetSnapshot (1)") != NULL);
    if (!strstr(err, "TimeBetSnapshot (1)")) printf("     got: %s\n", err);
    check_true("TimeBegin 1e17, span 2 refused", timeline_init(&T, 1e17, 1e17 + 32.0, 1e3, err, sizeof err) != 0);

    /* steps that cannot advance the run fail whatever the floor is (MinSizeTimestep 0) */
    timeline_init(&T, 0.0, 1.0, 0.1, err, sizeof err);
    char msg[1024];
    check_true("a normal step passes", timeline_check_step(&T, 5, 0.25, 1e-4, 1e-4, 0.0, msg, sizeof msg) == 0);
    check_true("a zero step fails", timeline_check_step(&T, 7, 0.25, 0.0, 0.0, 0.0, msg, sizeof msg) != 0);
    check_true("the message names step, time and dt", strstr(msg, "step 7") && strstr(msg, "t = 0.25") &&
                                                           strstr(msg, "dt = 0"));
    check_true("a NaN step fails", timeline_check_step(&T, 1, 0.0, NAN, NAN, 0.0, msg, sizeof msg) != 0);
    check_true("an infinite step fails", timeline_check_step(&T, 1, 0.0, INFINITY, 0.1, 0.0, msg, sizeof msg) != 0);
    check_true("a denormal step at t = 0 fails (1e12 steps)",
               timeline_check_step(&T, 1, 0.0, 1e-300, 1e-300, 0.0, msg, sizeof msg) != 0 && strstr(msg, "1e12"));
    check_true("below MinSizeTimestep fails naming it",
               timeline_check_step(&T, 3, 0.5, 1e-3, 1e-3, 0.01, msg, sizeof msg) != 0 &&
                   strstr(msg, "MinSizeTimestep"));
    timeline_init(&T, 1e16, 1e16 + 1e6, 1e5, err, sizeof err);
    check_true("t + dt == t fails", timeline_check_step(&T, 2, 1e16, 0.5, 0.5, 0.0, msg, sizeof msg) != 0 &&
                                        strstr(msg, "does not change the time"));
    return check_status();
}
