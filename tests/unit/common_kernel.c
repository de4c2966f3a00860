/* Kernels: normalisation (integral of W is 1) and zero mean gradient by GSL
 * quadrature, for every kernel in 2D and 3D; the compiled-in kernel_eval agrees
 * with kernel_shape; dW/dH matches a finite difference. */
#include <gsl/gsl_integration.h>
#include <math.h>
#include "check.h"
#include "kernel.h"

struct kparams {
    int kind, dim;
};

/* Radial integrand of the normalisation: C w(q) times the surface of the unit sphere. */
static double norm_integrand(double q, void *p)
{
    const struct kparams *k = p;
    double w, dw;
    kernel_shape(k->kind, q, &w, &dw);
    const double surf = k->dim == 2 ? 2.0 * M_PI * q : 4.0 * M_PI * q * q;
    return kernel_norm(k->kind, k->dim) * w * surf;
}

/* Integrand of the first moment of the gradient along x over the upper half space,
 * whose mirror image cancels it; here we test the radial identity
 * integral of q^d dw/dq = -d integral of q^(d-1) w, which is what makes sum grad W vanish. */
static double moment_integrand(double q, void *p)
{
    const struct kparams *k = p;
    double w, dw;
    kernel_shape(k->kind, q, &w, &dw);
    return k->dim == 2 ? q * q * dw + 2.0 * q * w : q * q * q * dw + 3.0 * q * q * w;
}

int main(void)
{
    const int kinds[4] = {3, 6, 7, 9};
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
    char name[96];
    for (int d = 2; d <= 3; d++)
        for (int k = 0; k < 4; k++) {
            struct kparams p = {kinds[k], d};
            gsl_function F = {norm_integrand, &p};
            double res, err;
            gsl_integration_qag(&F, 0.0, 1.0, 1e-13, 1e-13, 1000, GSL_INTEG_GAUSS61, ws, &res, &err);
            snprintf(name, sizeof name, "kernel %d %dD: integral of W - 1", kinds[k], d);
            check_small(name, res - 1.0, 1e-10);
            F.function = moment_integrand;
            gsl_integration_qag(&F, 0.0, 1.0, 1e-13, 1e-13, 1000, GSL_INTEG_GAUSS61, ws, &res, &err);
            snprintf(name, sizeof name, "kernel %d %dD: q^d w' + d q^(d-1) w", kinds[k], d);
            check_small(name, res, 1e-12);
            /* the derivative dw/dq against a central difference */
            double maxerr = 0.0;
            for (double q = 0.01; q < 1.0; q += 0.0137) {
                double w1, w2, w0, dw, dummy;
                kernel_shape(kinds[k], q + 1e-6, &w1, &dummy);
                kernel_shape(kinds[k], q - 1e-6, &w2, &dummy);
                kernel_shape(kinds[k], q, &w0, &dw);
                maxerr = fmax(maxerr, fabs((w1 - w2) / 2e-6 - dw));
            }
            snprintf(name, sizeof name, "kernel %d: dw/dq against finite difference", kinds[k]);
            check_small(name, maxerr, 1e-6);
        }
    /* compiled-in kernel: W(r, H) = C/H^d w(r/H) and dW/dH */
    const double H = 0.37, r = 0.21;
    double W, dW, w, dw;
    kernel_eval(r, 1.0 / H, &W, &dW);
    kernel_shape(KERNEL_FUNCTION, r / H, &w, &dw);
    check_small("kernel_eval against kernel_shape", W - kernel_norm(KERNEL_FUNCTION, DIM) / pow(H, DIM) * w, 1e-12);
    double Wp, Wm;
    kernel_eval(r, 1.0 / (H + 1e-7), &Wp, &dW);
    kernel_eval(r, 1.0 / (H - 1e-7), &Wm, &dW);
    check_small("kernel_dW_dH against finite difference", kernel_dW_dH(r, 1.0 / H) - (Wp - Wm) / 2e-7,
                1e-5 * fabs(kernel_dW_dH(r, 1.0 / H)));
    gsl_integration_workspace_free(ws);
    return check_status();
}
