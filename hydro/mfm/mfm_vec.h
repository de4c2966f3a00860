/* Four (and two) doubles as one value, for MFM's batched sums (mfm_batch.c, hydro_density_batch):
 * GCC vector extensions, so that every instruction set the program is built for (the batch's
 * target clones too) gets its own vector code. Loads and stores go through memcpy: any alignment,
 * any type's storage. Every operation is the scalar one lane by lane, so the bits are the same. */
#ifndef MFMSPH_MFM_VEC_H
#define MFMSPH_MFM_VEC_H

#include <string.h>

typedef double mfm_v4 __attribute__((vector_size(4 * sizeof(double))));
typedef long long mfm_v4i __attribute__((vector_size(4 * sizeof(long long))));
typedef double mfm_v2 __attribute__((vector_size(2 * sizeof(double))));

static inline __attribute__((always_inline)) mfm_v4 mfm_v4_load(const double *p)
{
    mfm_v4 v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline __attribute__((always_inline)) void mfm_v4_store(double *p, mfm_v4 v) { memcpy(p, &v, sizeof v); }

static inline __attribute__((always_inline)) mfm_v2 mfm_v2_load(const double *p)
{
    mfm_v2 v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline __attribute__((always_inline)) void mfm_v2_store(double *p, mfm_v2 v) { memcpy(p, &v, sizeof v); }

/* mfm_min and mfm_max (mfm_limiter.h) lane by lane: b < a ? b : a, and b > a ? b : a. */
static inline __attribute__((always_inline)) mfm_v4 mfm_v4_min(mfm_v4 a, mfm_v4 b)
{
    const mfm_v4i m = b < a;
    return (mfm_v4)(((mfm_v4i)b & m) | ((mfm_v4i)a & ~m));
}

static inline __attribute__((always_inline)) mfm_v4 mfm_v4_max(mfm_v4 a, mfm_v4 b)
{
    const mfm_v4i m = b > a;
    return (mfm_v4)(((mfm_v4i)b & m) | ((mfm_v4i)a & ~m));
}

#endif
