/* The time-step criterion of src/timestep.h over a block of particles. Per particle it is four
 * square roots and four divisions: 3 % of the 2D SPH shear wave's time (0.027 of 0.83 s) when
 * each particle's limits were computed one at a time, 1 % (0.009 s) now. This file is compiled,
 * like the batched pair passes, without errno on sqrt and with selects that may evaluate both
 * sides (Makefile), so that the loop runs four particles a vector; the values are those of
 * timestep_limits, operation for operation (tests/unit/common_timestep.c). */
#include "timestep.h"

void timestep_limits_block(const struct particles *restrict P, const struct run_params *restrict rp, size_t first,
                           size_t n, double (*restrict lim)[TIMESTEP_NLIMITS])
{
    for (size_t j = 0; j < n; j++) timestep_limits(P, rp, first + j, lim[j]);
}
