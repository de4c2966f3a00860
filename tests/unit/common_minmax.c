/* dmin / dmax (src/common.h) against the C library's fmin / fmax, bit for bit, over every pair of
 * a set of doubles that holds both zeros, infinities, NaN, subnormals and ordinary numbers: the
 * engine's per-particle loops use them in their place and must not change a bit. */
#include <math.h>
#include <stdint.h>
#include <string.h>
#include "check.h"
#include "common.h"

static uint64_t bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

int main(void)
{
    const double v[] = {0.0, -0.0, 1.0, -1.0, 2.5e-310, -2.5e-310, 1e300, -1e300, INFINITY, -INFINITY, NAN, 3.0, 3.0};
    const int n = (int)(sizeof v / sizeof v[0]);
    int differ_min = 0, differ_max = 0, nan_ok = 1;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) {
            const double x = v[a], y = v[b];
            const double lo = dmin(x, y), hi = dmax(x, y), rlo = fmin(x, y), rhi = fmax(x, y);
            if (isnan(rlo)) nan_ok &= isnan(lo) && isnan(hi) && isnan(rhi);
            else {
                differ_min += bits(lo) != bits(rlo);
                differ_max += bits(hi) != bits(rhi);
            }
        }
    check_small("pairs where dmin differs from fmin (bitwise: 0)", differ_min, 0.0);
    check_small("pairs where dmax differs from fmax (bitwise: 0)", differ_max, 0.0);
    check_true("NaN only where both are NaN, as fmin / fmax", nan_ok);
    check_true("the number where one side is NaN", dmin(NAN, 2.0) == 2.0 && dmin(2.0, NAN) == 2.0 &&
                                                        dmax(NAN, 2.0) == 2.0 && dmax(2.0, NAN) == 2.0);
    return check_status();
}
