/* Small symmetric DIM x DIM matrices for MFM's least-squares gradients, stored packed:
 *   2D: [xx, xy, yy]             3D: [xx, xy, xz, yy, yz, zz]
 * The second-moment matrix E_i and its inverse B_i are symmetric, so packing saves
 * memory (and ghost traffic) and the products below skip the duplicate entries. */
#ifndef MFMSPH_MFM_MATRIX_H
#define MFMSPH_MFM_MATRIX_H

#include <math.h>
#include "common.h"

/* Entries of a packed symmetric DIM x DIM matrix. */
#define MFM_NSYM (DIM * (DIM + 1) / 2)

/* M += w d d^T. */
static inline void mfm_sym_add_outer(double M[MFM_NSYM], const double d[3], double w)
{
#if DIM == 2
    M[0] += w * d[0] * d[0];
    M[1] += w * d[0] * d[1];
    M[2] += w * d[1] * d[1];
#else
    M[0] += w * d[0] * d[0];
    M[1] += w * d[0] * d[1];
    M[2] += w * d[0] * d[2];
    M[3] += w * d[1] * d[1];
    M[4] += w * d[1] * d[2];
    M[5] += w * d[2] * d[2];
#endif
}

/* out = M x. */
static inline void mfm_sym_mult(const double M[MFM_NSYM], const double x[3], double out[DIM])
{
#if DIM == 2
    out[0] = M[0] * x[0] + M[1] * x[1];
    out[1] = M[1] * x[0] + M[2] * x[1];
#else
    out[0] = M[0] * x[0] + M[1] * x[1] + M[2] * x[2];
    out[1] = M[1] * x[0] + M[3] * x[1] + M[4] * x[2];
    out[2] = M[2] * x[0] + M[4] * x[1] + M[5] * x[2];
#endif
}

/* Squared Frobenius norm of a packed symmetric matrix. */
static inline double mfm_sym_norm2(const double M[MFM_NSYM])
{
#if DIM == 2
    return M[0] * M[0] + M[2] * M[2] + 2.0 * M[1] * M[1];
#else
    return M[0] * M[0] + M[3] * M[3] + M[5] * M[5] + 2.0 * (M[1] * M[1] + M[2] * M[2] + M[4] * M[4]);
#endif
}

/* Inverse of the packed symmetric M into Minv by cofactors; returns the condition
 * number |M|_F |M^-1|_F / DIM (1 for a multiple of the identity), or INFINITY when M
 * is singular or not positive (then Minv is left unset). */
static inline double mfm_sym_invert(const double M[MFM_NSYM], double Minv[MFM_NSYM])
{
#if DIM == 2
    const double det = M[0] * M[2] - M[1] * M[1];
    if (!(det > 0.0) || !(M[0] > 0.0)) return INFINITY;
    const double r = 1.0 / det;
    Minv[0] = M[2] * r;
    Minv[1] = -M[1] * r;
    Minv[2] = M[0] * r;
#else
    /* cofactors of [[a b c] [b d e] [c e f]] */
    const double a = M[0], b = M[1], c = M[2], d = M[3], e = M[4], f = M[5];
    const double c00 = d * f - e * e, c01 = c * e - b * f, c02 = b * e - c * d;
    const double c11 = a * f - c * c, c12 = b * c - a * e, c22 = a * d - b * b;
    const double det = a * c00 + b * c01 + c * c02;
    if (!(det > 0.0) || !(a > 0.0) || !(c22 > 0.0)) return INFINITY;
    const double r = 1.0 / det;
    Minv[0] = c00 * r;
    Minv[1] = c01 * r;
    Minv[2] = c02 * r;
    Minv[3] = c11 * r;
    Minv[4] = c12 * r;
    Minv[5] = c22 * r;
#endif
    const double cond = sqrt(mfm_sym_norm2(M) * mfm_sym_norm2(Minv)) / DIM;
    return isfinite(cond) ? cond : INFINITY;
}

#endif
