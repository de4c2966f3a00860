/* The batched pair geometry; see pair_batch.h. Compiled for AVX-512 (x86-64-v4), AVX2 (v3) and
 * baseline x86-64 and picked at run time: without FMA contraction (ISO C mode) every version gives
 * the bits of pair_geom_make_inv. */
#include "pair_batch.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define PAIR_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define PAIR_BATCH_CLONES
#endif

PAIR_BATCH_CLONES void pair_batch_geom(struct pair_batch *restrict b, const double *restrict H_inv, double H_inv_all)
{
    const int n = b->n_lanes;
    if (H_inv_all > 0.0) { /* one kernel serves both sides */
        for (int k = 0; k < n; k++) {
            const double r = sqrt(b->r2[k]);
            b->r[k] = r;
            b->r_inv[k] = r > 0.0 ? 1.0 / r : 0.0;
            kernel_eval(r, H_inv_all, &b->Wi[k], &b->dWi[k]);
            b->Wj[k] = b->Wi[k];
            b->dWj[k] = b->dWi[k];
        }
        return;
    }
    for (int k = 0; k < n; k++) {
        const double r = sqrt(b->r2[k]);
        b->r[k] = r;
        b->r_inv[k] = r > 0.0 ? 1.0 / r : 0.0;
        kernel_eval(r, H_inv[b->i[k]], &b->Wi[k], &b->dWi[k]);
        kernel_eval(r, H_inv[b->j[k]], &b->Wj[k], &b->dWj[k]);
    }
}

/* The kernel value alone: kernel_eval's W, operation for operation. */
static inline double kernel_W(double r, double H_inv)
{
    double W, dW;
    kernel_eval(r, H_inv, &W, &dW);
    return W;
}

PAIR_BATCH_CLONES void pair_batch_kernels(struct pair_batch *restrict b, const double *restrict H_inv, double H_inv_all,
                                          int with_dH)
{
    const int n = b->n_lanes;
    if (H_inv_all > 0.0) { /* one kernel serves both sides */
        for (int k = 0; k < n; k++) {
            const double r = sqrt(b->r2[k]);
            b->r[k] = r;
            b->Wi[k] = b->Wj[k] = kernel_W(r, H_inv_all);
            if (with_dH) b->dWi[k] = b->dWj[k] = kernel_dW_dH(r, H_inv_all);
        }
        return;
    }
    for (int k = 0; k < n; k++) { /* one loop: with dW/dH, each kernel's shape is evaluated once */
        const double r = sqrt(b->r2[k]), Hi_inv = H_inv[b->i[k]], Hj_inv = H_inv[b->j[k]];
        b->r[k] = r;
        b->Wi[k] = kernel_W(r, Hi_inv);
        b->Wj[k] = kernel_W(r, Hj_inv);
        if (with_dH) {
            b->dWi[k] = kernel_dW_dH(r, Hi_inv);
            b->dWj[k] = kernel_dW_dH(r, Hj_inv);
        }
    }
}
