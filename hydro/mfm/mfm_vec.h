/* Four (and two) doubles as one value, for MFM's batched sums (mfm_batch.c, hydro_density_batch):
 * GCC vector extensions, so that every instruction set the program is built for (the batch's
 * target clones too) gets its own vector code. Loads and stores read and write arrays of doubles
 * where they lie (8-byte alignment) as vectors of doubles, which alias only doubles: through memcpy
 * (a byte copy, which may alias anything) the particle arrays' pointers were loaded again after every
 * store. Every operation is the scalar one lane by lane, so the bits are the same. */
#ifndef MFMSPH_MFM_VEC_H
#define MFMSPH_MFM_VEC_H

typedef double mfm_v4 __attribute__((vector_size(4 * sizeof(double))));
typedef long long mfm_v4i __attribute__((vector_size(4 * sizeof(long long))));
typedef double mfm_v2 __attribute__((vector_size(2 * sizeof(double))));

typedef double mfm_v4_at __attribute__((vector_size(4 * sizeof(double)), aligned(sizeof(double))));
typedef double mfm_v2_at __attribute__((vector_size(2 * sizeof(double)), aligned(sizeof(double))));

static inline __attribute__((always_inline)) mfm_v4 mfm_v4_load(const double *p) { return *(const mfm_v4_at *)p; }

static inline __attribute__((always_inline)) void mfm_v4_store(double *p, mfm_v4 v) { *(mfm_v4_at *)p = v; }

static inline __attribute__((always_inline)) mfm_v2 mfm_v2_load(const double *p) { return *(const mfm_v2_at *)p; }

static inline __attribute__((always_inline)) void mfm_v2_store(double *p, mfm_v2 v) { *(mfm_v2_at *)p = v; }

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
