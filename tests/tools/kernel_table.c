/* Prints the engine's kernel table (src/kernel.h) as JSON for tests/test_kernel_tables.py,
 * which checks ics/kernels.py against it: normalisation C_d, gamma_K = H/h, and w, dw/dq
 * at a few q, for every kernel and dimension. */
#include <stdio.h>
#include "kernel.h"

int main(void)
{
    const int kinds[] = {KERNEL_CUBIC_SPLINE, KERNEL_WENDLAND_C2, KERNEL_WENDLAND_C4, KERNEL_WENDLAND_C6};
    const double qs[] = {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99};
    printf("[");
    for (int k = 0; k < 4; k++) {
        for (int dim = 2; dim <= 3; dim++) {
            printf("%s{\"kernel\": %d, \"dims\": %d, \"norm\": %.17g, \"gamma\": %.17g, \"q\": [",
                   k || dim > 2 ? ", " : "", kinds[k], dim, kernel_norm(kinds[k], dim), kernel_gamma(kinds[k], dim));
            for (int m = 0; m < 7; m++) printf("%s%.17g", m ? ", " : "", qs[m]);
            printf("], \"w\": [");
            for (int m = 0; m < 7; m++) {
                double w, dw;
                kernel_shape(kinds[k], qs[m], &w, &dw);
                printf("%s%.17g", m ? ", " : "", w);
            }
            printf("], \"dw\": [");
            for (int m = 0; m < 7; m++) {
                double w, dw;
                kernel_shape(kinds[k], qs[m], &w, &dw);
                printf("%s%.17g", m ? ", " : "", dw);
            }
            printf("]}");
        }
    }
    printf("]\n");
    return 0;
}
