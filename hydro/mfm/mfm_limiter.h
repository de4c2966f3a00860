/* MFM slope limiters (one short concern: keep the face reconstruction from making
 * new extrema).
 *
 * Per particle: the gradient of a field f at i is scaled by
 *     alpha = min(1, beta * min(f_max - f_i, f_i - f_min) / (|grad f| r_face)),
 * f_min and f_max over i and all its neighbours, r_face the largest distance from i
 * to one of its faces. |grad f| r_face bounds the change the reconstruction can make
 * at any face, so with beta = 1 no face value leaves the neighbours' range; beta > 1
 * tolerates some overshoot where the bound is loose (smooth extrema), which keeps
 * smooth flows second order.
 *
 * Per pair: the face value reconstructed from i's side is kept between f_i and the
 * pair's linear interpolate f_m = f_i + s (f_j - f_i) at the face, widened by
 * psi |f_j - f_i| on both sides. A linear field gives exactly f_m and passes
 * untouched; an oscillation between i and j is cut back towards f_m. */
#ifndef MFMSPH_MFM_LIMITER_H
#define MFMSPH_MFM_LIMITER_H

#include <math.h>

/* min and max that compile to single instructions (libm's fmin/fmax are calls, for their
 * NaN rules); a NaN in the first argument is passed on. */
static inline double mfm_min(double a, double b) { return b < a ? b : a; }
static inline double mfm_max(double a, double b) { return b > a ? b : a; }

/* Per-particle limiter factor in [0, 1]: f = f_i, [f_min, f_max] the neighbours' range
 * (containing f_i), dmax = |grad f| r_face. */
static inline double mfm_limiter_factor(double f, double f_min, double f_max, double dmax, double beta)
{
    const double room = mfm_min(f_max - f, f - f_min);
    if (!(dmax > 0.0)) return 1.0; /* zero gradient: nothing to limit */
    return mfm_min(1.0, beta * room / dmax);
}

/* Pairwise limiter on both sides of a face at fraction s from i to j: f_L, f_R are the
 * values reconstructed from i and from j, f_i, f_j the particles'. Both sides share the
 * interpolate f_m at the face and the widening; results in *out_L, *out_R. */
static inline void mfm_pair_limit(double f_L, double f_R, double f_i, double f_j, double s, double psi,
                                  double *out_L, double *out_R)
{
    const double diff = f_j - f_i;
    const double f_m = f_i + s * diff;
    const double widen = psi * fabs(diff);
    /* a NaN reconstruction stays NaN, for the caller's fallback */
    *out_L = mfm_min(mfm_max(f_L, mfm_min(f_i, f_m) - widen), mfm_max(f_i, f_m) + widen);
    *out_R = mfm_min(mfm_max(f_R, mfm_min(f_j, f_m) - widen), mfm_max(f_j, f_m) + widen);
}

#endif
