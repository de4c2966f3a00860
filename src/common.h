/* Definitions every file of mfmsph shares: the generated configuration, the
 * spatial dimension, and small vector helpers. */
#ifndef MFMSPH_COMMON_H
#define MFMSPH_COMMON_H

#include "config.h"

#ifndef BOX_SPATIAL_DIMENSION
#define BOX_SPATIAL_DIMENSION 3
#endif
#if BOX_SPATIAL_DIMENSION != 2 && BOX_SPATIAL_DIMENSION != 3
#error "BOX_SPATIAL_DIMENSION must be 2 or 3 (set it in Config.sh)"
#endif
/* Number of spatial dimensions in force. */
#define DIM BOX_SPATIAL_DIMENSION

#ifndef KERNEL_FUNCTION
#define KERNEL_FUNCTION 7
#endif

/* Loops over particles run on all threads of an OPENMP build. */
#ifdef OPENMP
#define PARALLEL_FOR _Pragma("omp parallel for")
#else
#define PARALLEL_FOR
#endif

/* Largest number of phases a run may define. */
#define MAX_PHASES 8

#define MFMSPH_VERSION "0.1"
/* GIZMO_version attribute written into snapshot headers (readers key on it). */
#define MFMSPH_GIZMO_VERSION 2022

/* fmin and fmax without the library call (GCC calls them unless NaNs are ruled out, and the
 * per-particle loops called them ~15 times a particle a step: 3 % of the 2D SPH shear wave).
 * The same values as glibc's x86-64 fmin / fmax: the second argument where the two are equal
 * (so also for -0 and +0), the number where one is NaN. */
static inline double dmin(double a, double b) { return a < b || b != b ? a : b; }
static inline double dmax(double a, double b) { return a > b || b != b ? a : b; }

/* Dot product over the DIM active components. */
static inline double vec_dot(const double a[3], const double b[3])
{
    double s = 0.0;
    for (int k = 0; k < DIM; k++) s += a[k] * b[k];
    return s;
}

#endif
