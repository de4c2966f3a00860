/* Smoothing kernels with compact support radius H (GIZMO's "SmoothingLength").
 *
 * W(r, H) = C_d / H^d * w(q), q = r / H < 1. The paper's h is Dehnen & Aly's
 * smoothing scale, h = H / gamma_K. kernel_shape() covers every kernel so that
 * a test can check them all; the engine calls kernel_eval(), which is the
 * compiled-in KERNEL_FUNCTION with the switch folded away. */
#ifndef MFMSPH_KERNEL_H
#define MFMSPH_KERNEL_H

#include <math.h>
#include "common.h"

enum kernel_kind {
    KERNEL_CUBIC_SPLINE = 3, /* M4 cubic spline with support H */
    KERNEL_WENDLAND_C2 = 6,
    KERNEL_WENDLAND_C4 = 7,
    KERNEL_WENDLAND_C6 = 9,
};

/* Normalisation C_d of kernel `kind` in `dim` dimensions (integral of W is 1); 0 if unknown. */
static inline double kernel_norm(int kind, int dim)
{
    switch (kind) {
    case KERNEL_CUBIC_SPLINE: return dim == 2 ? 40.0 / (7.0 * M_PI) : 8.0 / M_PI;
    case KERNEL_WENDLAND_C2: return dim == 2 ? 7.0 / M_PI : 21.0 / (2.0 * M_PI);
    case KERNEL_WENDLAND_C4: return dim == 2 ? 9.0 / M_PI : 495.0 / (32.0 * M_PI);
    case KERNEL_WENDLAND_C6: return dim == 2 ? 78.0 / (7.0 * M_PI) : 1365.0 / (64.0 * M_PI);
    default: return 0.0;
    }
}

/* gamma_K = H / h (Dehnen & Aly 2012, table 1) of kernel `kind`; 0 if unknown. */
static inline double kernel_gamma(int kind, int dim)
{
    switch (kind) {
    case KERNEL_CUBIC_SPLINE: return dim == 2 ? 1.778 : 1.826;
    case KERNEL_WENDLAND_C2: return dim == 2 ? 1.897 : 1.936;
    case KERNEL_WENDLAND_C4: return dim == 2 ? 2.171 : 2.208;
    case KERNEL_WENDLAND_C6: return dim == 2 ? 2.415 : 2.449;
    default: return 0.0;
    }
}

/* Dimensionless shape w(q) and its derivative dw/dq for 0 <= q; zero for q >= 1. */
static inline void kernel_shape(int kind, double q, double *w, double *dw)
{
    if (q >= 1.0) {
        *w = 0.0;
        *dw = 0.0;
        return;
    }
    const double u = 1.0 - q;
    switch (kind) {
    case KERNEL_CUBIC_SPLINE:
        if (q < 0.5) {
            *w = 1.0 - 6.0 * q * q + 6.0 * q * q * q;
            *dw = -12.0 * q + 18.0 * q * q;
        } else {
            *w = 2.0 * u * u * u;
            *dw = -6.0 * u * u;
        }
        return;
    case KERNEL_WENDLAND_C2: {
        const double u3 = u * u * u;
        *w = u3 * u * (1.0 + 4.0 * q);
        *dw = -20.0 * q * u3; /* d/dq (1-q)^4 (1+4q) */
        return;
    }
    case KERNEL_WENDLAND_C4: {
        const double u2 = u * u, u5 = u2 * u2 * u;
        *w = u5 * u * (1.0 + 6.0 * q + 35.0 / 3.0 * q * q);
        *dw = -56.0 / 3.0 * q * (1.0 + 5.0 * q) * u5; /* d/dq (1-q)^6 (1+6q+35/3 q^2) */
        return;
    }
    case KERNEL_WENDLAND_C6: {
        const double u2 = u * u, u4 = u2 * u2, u7 = u4 * u2 * u;
        *w = u7 * u * (1.0 + 8.0 * q + 25.0 * q * q + 32.0 * q * q * q);
        *dw = -22.0 * q * (1.0 + 7.0 * q + 16.0 * q * q) * u7;
        return;
    }
    default:
        *w = 0.0;
        *dw = 0.0;
        return;
    }
}

/* Compiled-in kernel: value W(r, H) and radial derivative dW/dr, given r and 1/H. */
static inline void kernel_eval(double r, double H_inv, double *W, double *dWdr)
{
    const double q = r * H_inv;
    double w, dw;
    kernel_shape(KERNEL_FUNCTION, q, &w, &dw);
    double Hd = H_inv * H_inv;
#if DIM == 3
    Hd *= H_inv;
#endif
    const double C = kernel_norm(KERNEL_FUNCTION, DIM);
    *W = C * Hd * w;
    *dWdr = C * Hd * H_inv * dw;
}

/* dW/dH at fixed r for the compiled-in kernel, needed by the h iteration. */
static inline double kernel_dW_dH(double r, double H_inv)
{
    const double q = r * H_inv;
    double w, dw;
    kernel_shape(KERNEL_FUNCTION, q, &w, &dw);
    double Hd = H_inv * H_inv;
#if DIM == 3
    Hd *= H_inv;
#endif
    return -kernel_norm(KERNEL_FUNCTION, DIM) * Hd * H_inv * (DIM * w + q * dw);
}

/* Volume of the kernel support sphere divided by H^d: pi (2D) or 4 pi / 3 (3D). */
static inline double kernel_support_volume_factor(void)
{
    return DIM == 2 ? M_PI : 4.0 * M_PI / 3.0;
}

#endif
