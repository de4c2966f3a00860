/* Tiny assertion helpers for the C unit tests: each check prints one line with the
 * measured number and its bound, and the program exits non-zero if any failed. */
#ifndef MFMSPH_TEST_CHECK_H
#define MFMSPH_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failures = 0;

/* Pass if |value| <= bound. */
static inline void check_small(const char *name, double value, double bound)
{
    const int ok = fabs(value) <= bound; /* NaN fails */
    printf("%s %-48s %.3e (bound %.1e)\n", ok ? "ok  " : "FAIL", name, value, bound);
    if (!ok) check_failures++;
}

/* Pass if cond holds. */
static inline void check_true(const char *name, int cond)
{
    printf("%s %s\n", cond ? "ok  " : "FAIL", name);
    if (!cond) check_failures++;
}

/* Exit status summarising the checks. */
static inline int check_status(void)
{
    printf("%d failed\n", check_failures);
    return check_failures ? 1 : 0;
}

#endif
