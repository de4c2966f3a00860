/* Surface tension on static particle sets: a disc (2D) or ball (3D) of radius R cut
 * out of a Cartesian lattice, phase 0 inside, phase 1 outside. Checks, for both
 * phases' particles:
 *   - normals point radially (out of each particle's phase);
 *   - the curvature against the exact +(d-1)/r inside and -(d-1)/r outside (r the
 *     particle's distance from the centre), averaged over the interface with the force
 *     weight |grad c| V, and its particle scatter;
 *   - the net radial force sum_i V_i F_i . r_hat is -sigma (d-1)/R times the
 *     interface area (the Laplace jump integrated over the drop), and the net force
 *     vanishes;
 *   - the pair functions give the same sums whether a pair updates both particles
 *     (both = 1) or each side separately as for ghosts (both = 0), in either order;
 *   - at density ratio 1000 the light phase carries no normal (its colour gradient is
 *     rho_light/rho_heavy smaller) and the heavy phase's curvature is still right;
 *   - with three phases, a drop of phase 0 in phase 2 feels sigma_02 and no other pair's;
 *   - the SurfaceTensionCoeff parser: one value, one per pair, and wrong counts;
 *   - the capillary time step.
 * Densities come from the number-density sum rho = m sum_j W_ij as in both methods. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "hydro/hydro.h"
#include "kernel.h"
#include "pair.h"
#include "params.h"
#include "particles.h"
#include "runparams.h"
#include "surface_tension/surface_tension.h"

/* Interacting pairs i < j (brute force once; the sets are small). */
struct pairs {
    size_t n, cap;
    size_t (*ij)[2];
};

static void find_pairs(const struct particles *P, struct pairs *L)
{
    L->n = 0;
    for (size_t i = 0; i < P->n_local; i++)
        for (size_t j = i + 1; j < P->n_local; j++) {
            double r2 = 0.0;
            for (int k = 0; k < DIM; k++) r2 += (P->pos[i][k] - P->pos[j][k]) * (P->pos[i][k] - P->pos[j][k]);
            const double Hm = fmax(P->H[i], P->H[j]);
            if (r2 >= Hm * Hm) continue;
            if (L->n == L->cap) {
                L->cap = L->cap ? 2 * L->cap : 1024;
                L->ij = realloc(L->ij, L->cap * sizeof *L->ij);
            }
            L->ij[L->n][0] = i;
            L->ij[L->n][1] = j;
            L->n++;
        }
}

/* Geometry of pair (i, j) as the engine's loop makes it. */
static void geom(const struct particles *P, size_t i, size_t j, struct pair_geom *g)
{
    double dx[3] = {0, 0, 0}, r2 = 0.0;
    for (int k = 0; k < DIM; k++) {
        dx[k] = P->pos[i][k] - P->pos[j][k];
        r2 += dx[k] * dx[k];
    }
    pair_geom_make(P, i, j, dx, r2, g);
}

/* Density by the kernel sum, self included; pressure irrelevant here. */
static void densities(struct particles *P, const struct pairs *L)
{
    double W0, dW0;
    for (size_t i = 0; i < P->n_local; i++) {
        kernel_eval(0.0, 1.0 / P->H[i], &W0, &dW0);
        P->wsum[i] = W0;
    }
    for (size_t p = 0; p < L->n; p++) {
        struct pair_geom g;
        const size_t i = L->ij[p][0], j = L->ij[p][1];
        geom(P, i, j, &g);
        P->wsum[i] += g.Wi;
        P->wsum[j] += g.Wj;
    }
    for (size_t i = 0; i < P->n_local; i++) P->rho[i] = P->mass[i] * P->wsum[i];
}

/* Gradient and force loops of the module; symmetric = 1 uses both = 1 on each pair,
 * 0 calls both = 0 for (i, j) and then (j, i), as two ranks' ghosts would. */
static void surften_loops(struct particles *P, const struct run_params *rp, const struct surften_params *st,
                          const struct pairs *L, int symmetric)
{
    struct pair_geom g;
    for (size_t i = 0; i < P->n_local; i++) surften_init_gradient(P, rp, st, i);
    for (size_t p = 0; p < L->n; p++) {
        const size_t i = L->ij[p][0], j = L->ij[p][1];
        geom(P, i, j, &g);
        surften_gradient_pair(P, rp, st, i, j, &g, symmetric);
        if (!symmetric) {
            geom(P, j, i, &g);
            surften_gradient_pair(P, rp, st, j, i, &g, 0);
        }
    }
    for (size_t i = 0; i < P->n_local; i++) surften_end_gradient(P, rp, st, i);
    for (size_t i = 0; i < P->n_local; i++) {
        surften_init_force(P, rp, st, i);
        P->acc[i][0] = P->acc[i][1] = P->acc[i][2] = 0.0;
    }
    for (size_t p = 0; p < L->n; p++) {
        const size_t i = L->ij[p][0], j = L->ij[p][1];
        geom(P, i, j, &g);
        surften_force_pair(P, rp, st, i, j, &g, symmetric);
        if (!symmetric) {
            geom(P, j, i, &g);
            surften_force_pair(P, rp, st, j, i, &g, 0);
        }
    }
    for (size_t i = 0; i < P->n_local; i++) surften_end_force(P, rp, st, i);
}

/* Parse a parameter text into rp and st; 0 or -1 with err. */
static int setup_params(struct run_params *rp, struct surften_params *st, const char *text, char *err, size_t errlen)
{
    struct param_def defs[64];
    int n = runparams_defs(rp, defs);
    n += surften_param_defs(st, defs + n);
    int nf;
    const struct param_foreign *f = runparams_foreign(&nf);
    if (params_parse(text, "test.par", defs, n, f, nf, err, errlen)) return -1;
    if (runparams_finish(rp, "test.par", err, errlen)) return -1;
    return surften_finish(st, rp, "test.par", err, errlen);
}

/* Parameter text with the given phase lists and SurfaceTensionCoeff. Every engine tag is
 * written (from runparams_defs, so tags the engine adds later get a default value in range). */
static void param_text(char *buf, size_t len, const char *rho, const char *a, const char *gam, const char *mu,
                       const char *sigma)
{
    const char *known[][2] = {
        {"InitCondFile", "ic.hdf5"}, {"OutputDir", "out"}, {"TimeBegin", "0"}, {"TimeMax", "1"},
        {"TimeBetSnapshot", "0.1"}, {"CourantFac", "0.25"}, {"MaxSizeTimestep", "1"}, {"MinSizeTimestep", "0"},
        {"BoxSize", "1"}, {"DesNumNgb", "0"}, {"BackgroundPressure", "100"}, {"PhaseReferenceDensity", rho},
        {"PhaseSoundSpeed", a}, {"PhasePolytropicIndex", gam}, {"PhaseDynamicViscosity", mu},
    };
    struct run_params tmp;
    struct param_def defs[64];
    const int n = runparams_defs(&tmp, defs);
    size_t used = 0;
    for (int k = 0; k < n; k++) {
        char value[64];
        const char *v = NULL;
        for (size_t q = 0; q < sizeof known / sizeof known[0]; q++)
            if (strcmp(defs[k].tag, known[q][0]) == 0) v = known[q][1];
        if (!v) {
            if (defs[k].type == PARAM_STRING)
                v = "x";
            else {
                const double lo = defs[k].min, hi = defs[k].max;
                const double d = lo <= 0.0 && hi >= 0.0 ? 0.0 : lo == DBL_MIN ? 1.0 : lo;
                snprintf(value, sizeof value, "%.17g", d);
                v = value;
            }
        }
        used += (size_t)snprintf(buf + used, len - used, "%s %s\n", defs[k].tag, v);
    }
    snprintf(buf + used, len - used, "SurfaceTensionCoeff %s\n", sigma);
}

/* How the particles of a test drop are laid out. */
enum layout {
    LAYOUT_SHELLS,  /* rings (2D) or Fibonacci spheres (3D) at R -+ (k + 1/2) dx: a smooth interface */
    LAYOUT_LATTICE, /* Cartesian lattice, phase boundary a staircase (the scenes' ICs) */
};

/* Add one particle at x (relative to the drop centre c) of the given phase. */
static void add_particle(struct particles *P, const double x[3], const double c[3], int phase, double rho0,
                         double dx, double hdx)
{
    const size_t i = P->n_local++;
    particles_reserve(P, P->n_local);
    for (int k = 0; k < 3; k++) P->pos[i][k] = k < DIM ? c[k] + x[k] : 0.0;
    P->phase[i] = phase;
    P->mass[i] = rho0 * pow(dx, DIM);
    P->H[i] = kernel_gamma(KERNEL_FUNCTION, DIM) * hdx * dx;
    P->id[i] = i + 1;
}

/* Phase index of the fluid around the drop (2 in the three-phase case, where phase 1 is absent). */
static int outer_phase = 1;

/* A drop of radius R about c: phase 0 inside (rho_in), phase outer_phase outside (rho_out), to
 * 3 kernel supports beyond R. */
static void make_drop(struct particles *P, enum layout lay, double R, double dx, double hdx, const double c[3],
                      double rho_in, double rho_out)
{
    const double Hs = kernel_gamma(KERNEL_FUNCTION, DIM) * hdx * dx, half = R + 3.0 * Hs;
    P->n_local = 0;
    if (lay == LAYOUT_LATTICE) {
        const int n = (int)ceil(2.0 * half / dx);
        for (int iz = 0; iz < (DIM == 3 ? n : 1); iz++)
            for (int iy = 0; iy < n; iy++)
                for (int ix = 0; ix < n; ix++) {
                    const int idx[3] = {ix, iy, iz};
                    double x[3] = {0, 0, 0}, r2 = 0.0;
                    for (int k = 0; k < DIM; k++) {
                        x[k] = (idx[k] + 0.5) * dx - half - c[k];
                        r2 += x[k] * x[k];
                    }
                    const int ph = r2 < R * R ? 0 : outer_phase;
                    add_particle(P, x, c, ph, ph ? rho_out : rho_in, dx, hdx);
                }
        return;
    }
    const int nshell = (int)ceil(3.0 * Hs / dx);
    for (int side = -1; side <= 1; side += 2)
        for (int k = 0; k < nshell; k++) {
            const double r = R + side * (k + 0.5) * dx;
            if (r <= 0.0) continue;
            const int ph = side < 0 ? 0 : outer_phase;
            const double rho0 = ph ? rho_out : rho_in;
#if DIM == 2
            const int m = (int)lround(2.0 * M_PI * r / dx);
            for (int l = 0; l < m; l++) {
                const double th = (l + 0.5 * (k % 2)) * 2.0 * M_PI / m; /* stagger neighbouring rings */
                const double x[3] = {r * cos(th), r * sin(th), 0.0};
                add_particle(P, x, c, ph, rho0, dx, hdx);
            }
#else
            const int m = (int)lround(4.0 * M_PI * r * r / (dx * dx));
            const double golden = M_PI * (3.0 - sqrt(5.0)), rot = 0.7 * k; /* Fibonacci sphere, turned per shell */
            for (int l = 0; l < m; l++) {
                const double z = 1.0 - (2.0 * l + 1.0) / m, s = sqrt(1.0 - z * z), th = golden * l + rot;
                const double x[3] = {r * s * cos(th), r * s * sin(th), r * z};
                add_particle(P, x, c, ph, rho0, dx, hdx);
            }
#endif
        }
}

/* Tolerances of one test drop. */
struct tolerances {
    double kappa_mean;  /* |force-weighted mean kappa R/(d-1) -+ 1| per phase */
    double kappa_rms;   /* force-weighted scatter of kappa, in (d-1)/R */
    double normal;      /* worst 1 - cos(angle between normal and radius) */
    double force;       /* |sum V F.r_hat / (-sigma (d-1)/R area) - 1| */
    double net;         /* |sum V F| / sum |V F| */
};

/* The checks on one drop; ratio = rho_in / rho_out. With three_phase the drop sits in phase 2
 * under SurfaceTensionCoeff 0.4,sigma,0.9 (sigma_01, sigma_02, sigma_12): only sigma_02 may act. */
static void check_drop(enum layout lay, double R, double dx, double ratio, double sigma, struct tolerances tol,
                       int three_phase, const char *label)
{
    struct particles P;
    particles_init(&P, sizeof(struct hydro_part), SURFTEN_PART_SIZE);
    struct run_params rp;
    struct surften_params st;
    memset(&rp, 0, sizeof rp);
    memset(&st, 0, sizeof st);
    char text[2048], err[1024], rho[64], sig[32], name[160];
    outer_phase = three_phase ? 2 : 1;
    if (three_phase) {
        snprintf(rho, sizeof rho, "1,0.5,%.17g", 1.0 / ratio);
        snprintf(sig, sizeof sig, "0.4,%.17g,0.9", sigma);
        param_text(text, sizeof text, rho, "30,30,359", "7,7,1", "0.05,0.05,0.0005", sig);
    } else {
        snprintf(rho, sizeof rho, "1,%.17g", 1.0 / ratio);
        snprintf(sig, sizeof sig, "%.17g", sigma);
        param_text(text, sizeof text, rho, "30,359", "7,1", "0.05,0.0005", sig);
    }
    if (setup_params(&rp, &st, text, err, sizeof err)) {
        printf("setup failed: %s\n", err);
        check_true("parameters parse", 0);
        return;
    }
    const double c[3] = {0.31 * dx, 0.17 * dx, 0.23 * dx}; /* centre off the lattice's symmetry points */
    make_drop(&P, lay, R, dx, 1.5, c, 1.0, 1.0 / ratio);
    struct pairs L = {0, 0, NULL};
    find_pairs(&P, &L);
    densities(&P, &L);
    surften_loops(&P, &rp, &st, &L, 1);

    /* force-weighted curvature per phase (also by eq. 20 alone), its scatter, normals, net forces */
    double wsum[2] = {0, 0}, ksum[2] = {0, 0}, k2sum[2] = {0, 0}, k20sum[2] = {0, 0}, cos_min[2] = {1, 1};
    int nnorm[2] = {0, 0};
    double F[3] = {0, 0, 0}, Frad = 0.0, Frad20 = 0.0, Fabs = 0.0;
    double *kappa1 = malloc(P.n_local * sizeof *kappa1);
    for (size_t i = 0; i < P.n_local; i++) {
        const struct surften_part *s = surften_part_c(&P, i);
        kappa1[i] = s->kappa;
        if (!s->has_normal) continue;
        const int a = P.phase[i] == 0 ? 0 : 1; /* drop, or the fluid around it */
        double rv[3] = {0, 0, 0}, r = 0.0, trG = 0.0, trM = 0.0;
        for (int k = 0; k < DIM; k++) {
            rv[k] = P.pos[i][k] - c[k];
            r += rv[k] * rv[k];
            trG += s->G[k][k];
            trM += s->M[k][k];
        }
        r = sqrt(r);
        const double k20 = trM > 0.0 ? -DIM * trG / trM : 0.0;
        const double V = P.mass[i] / P.rho[i];
        const double w = sqrt(vec_dot(s->gradc, s->gradc)) * V;
        const double out = a == 0 ? 1.0 : -1.0; /* normals point out of the particle's phase */
        cos_min[a] = fmin(cos_min[a], out * vec_dot(s->normal, rv) / r);
        nnorm[a]++;
        wsum[a] += w;
        /* against the exact curvature at the particle, (d-1)/r: the band spans R -+ 2 dx */
        const double e = s->kappa * r / (DIM - 1);
        ksum[a] += w * e;
        k2sum[a] += w * e * e;
        k20sum[a] += w * k20 * r / (DIM - 1);
        for (int k = 0; k < DIM; k++) {
            const double f = P.acc[i][k] * P.rho[i] * V; /* V F */
            F[k] += f;
            Frad += f * rv[k] / r;
            Frad20 += (s->kappa != 0.0 ? f * k20 / s->kappa : 0.0) * rv[k] / r;
            Fabs += fabs(f);
        }
    }
    const double kexact = (DIM - 1) / R;
    const double area = DIM == 2 ? 2.0 * M_PI * R : 4.0 * M_PI * R * R;
    const char *side[2] = {"inside", "outside"};
    for (int a = 0; a < 2; a++) {
        const double sign = a == 0 ? 1.0 : -1.0;
        const double kmean = ksum[a] / wsum[a];
        const double kscatter = sqrt(fmax(k2sum[a] / wsum[a] - kmean * kmean, 0.0));
        snprintf(name, sizeof name, "%s: %s mean kappa r/(d-1) - %+g", label, side[a], sign);
        check_small(name, kmean - sign, tol.kappa_mean);
        snprintf(name, sizeof name, "%s: %s scatter of kappa r/(d-1)", label, side[a]);
        check_small(name, kscatter, tol.kappa_rms);
        snprintf(name, sizeof name, "%s: %s worst normal, 1 - cos(angle to r)", label, side[a]);
        check_small(name, 1.0 - cos_min[a], tol.normal);
        printf("     %s: %s: %d normals, eq. 20 alone would give mean kappa r/(d-1) = %.4f\n", label, side[a],
               nnorm[a], k20sum[a] / wsum[a]);
    }
    snprintf(name, sizeof name, "%s: sum V F.r_hat / (-sigma (d-1)/R area) - 1", label);
    check_small(name, Frad / (-sigma * kexact * area) - 1.0, tol.force);
    printf("     %s: eq. 20 alone would give sum V F.r_hat / (-sigma (d-1)/R area) - 1 = %.4f\n", label,
           Frad20 / (-sigma * kexact * area) - 1.0);
    snprintf(name, sizeof name, "%s: |sum V F| / sum |V F|", label);
    check_small(name, sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) / Fabs, tol.net);

    /* the ghost path (both = 0, each side on its own) gives the same curvatures */
    surften_loops(&P, &rp, &st, &L, 0);
    double dmax = 0.0;
    for (size_t i = 0; i < P.n_local; i++) dmax = fmax(dmax, fabs(surften_part_c(&P, i)->kappa - kappa1[i]));
    snprintf(name, sizeof name, "%s: kappa both=1 vs both=0, max diff R", label);
    check_small(name, dmax * R, 1e-9);

    /* time step: 0.25 sqrt(rhobar h^3 / (2 pi sigma)), h = 1.5 dx, dx from the particle's volume */
    const double rhobar = 0.5 * (1.0 + 1.0 / ratio);
    size_t i0 = 0;
    while (P.phase[i0] != 0) i0++;
    const double h = 1.5 * pow(P.mass[i0] / P.rho[i0], 1.0 / DIM);
    /* phase 0's strictest partner: sigma_02 with rhobar 0.5 (1 + 1/ratio), or sigma_01 = 0.4 with 0.75 */
    double dt_exact = 0.25 * sqrt(rhobar * h * h * h / (2.0 * M_PI * sigma));
    if (three_phase) dt_exact = fmin(dt_exact, 0.25 * sqrt(0.75 * h * h * h / (2.0 * M_PI * 0.4)));
    snprintf(name, sizeof name, "%s: capillary dt / exact - 1", label);
    check_small(name, surften_timestep(&P, &rp, &st, i0) / dt_exact - 1.0, 1e-12);
    free(kappa1);
    free(L.ij);
    particles_free(&P);
}

/* SurfaceTensionCoeff: one value for all pairs, one per pair, and wrong counts. */
static void check_parser(void)
{
    struct run_params rp;
    struct surften_params st;
    char text[2048], err[1024];
    memset(&rp, 0, sizeof rp);
    param_text(text, sizeof text, "1,2,3", "1,1,1", "1,1,1", "0,0,0", "0.1,0.2,0.3");
    check_true("3 phases, 3 pair values parse", setup_params(&rp, &st, text, err, sizeof err) == 0);
    check_true("pair order (0,1),(0,2),(1,2)", st.sigma[0][1] == 0.1 && st.sigma[0][2] == 0.2 &&
                                                  st.sigma[1][2] == 0.3 && st.sigma[2][1] == 0.3 &&
                                                  st.sigma[1][1] == 0.0);
    check_small("dt coefficient of phase 2: min over its pairs",
                st.dt_coeff[2] - 0.25 * sqrt(2.5 / (2.0 * M_PI * 0.3)), 1e-14);
    param_text(text, sizeof text, "1,2,3", "1,1,1", "1,1,1", "0,0,0", "0.5");
    check_true("3 phases, one value for all pairs",
               setup_params(&rp, &st, text, err, sizeof err) == 0 && st.sigma[1][2] == 0.5 && st.sigma[0][2] == 0.5);
    param_text(text, sizeof text, "1,2,3", "1,1,1", "1,1,1", "0,0,0", "0.1,0.2");
    check_true("3 phases, 2 values: refused with the count",
               setup_params(&rp, &st, text, err, sizeof err) != 0 && strstr(err, "has 2 entries") != NULL);
    printf("     message: %s\n", err);
    param_text(text, sizeof text, "1,2", "1,1", "1,1", "0,0", "-1");
    check_true("negative sigma refused", setup_params(&rp, &st, text, err, sizeof err) != 0 &&
                                             strstr(err, "negative") != NULL);
    param_text(text, sizeof text, "1,2", "1,1", "1,1", "0,0", "1,x");
    check_true("non-number refused", setup_params(&rp, &st, text, err, sizeof err) != 0 &&
                                         strstr(err, "entry 2") != NULL);
    param_text(text, sizeof text, "1,2", "1,1", "1,1", "0,0", "0");
    check_true("sigma = 0: no capillary limit",
               setup_params(&rp, &st, text, err, sizeof err) == 0 && isinf(st.dt_coeff[0]));
}

int main(void)
{
    check_parser();
    /* smooth interfaces: the estimator itself */
    const struct tolerances smooth = {0.03, 0.05, 0.01, 0.02, 1e-4};
    /* lattice staircase: normals tilt by the steps, and each phase's force-weighted mean
     * curvature is biased towards its own convex corners (the two biases cancel in the
     * force of a 1:1 interface, not at 1000:1) */
    const struct tolerances stair = {0.45, 3.0, 0.10, 0.03, 2e-3};
#if DIM == 2
    const struct tolerances stair_ratio = {0.45, 3.0, 0.10, 0.30, 1e-2};
    /* R/dx = 24 (the oscillating drop) and 10 (the square drop's circle) */
    check_drop(LAYOUT_SHELLS, 0.2, 0.2 / 24.0, 1.0, 1.0, smooth, 0, "2D rings R/dx=24, ratio 1");
    check_drop(LAYOUT_SHELLS, 0.2, 0.2 / 24.0, 1000.0, 1.0, smooth, 0, "2D rings R/dx=24, ratio 1000");
    check_drop(LAYOUT_SHELLS, 0.2, 0.2 / 10.0, 1.0, 2.5, smooth, 0, "2D rings R/dx=10, ratio 1");
    check_drop(LAYOUT_LATTICE, 0.2, 0.2 / 24.0, 1.0, 1.0, stair, 0, "2D lattice R/dx=24, ratio 1");
    check_drop(LAYOUT_LATTICE, 0.2, 0.2 / 24.0, 1000.0, 1.0, stair_ratio, 0, "2D lattice R/dx=24, ratio 1000");
    check_drop(LAYOUT_LATTICE, 0.33851, 1.0 / 30.0, 1.0, 1.0, stair, 0, "2D lattice R/dx=10, ratio 1");
    /* three phases: a drop of phase 0 in phase 2 feels sigma_02 only */
    check_drop(LAYOUT_SHELLS, 0.2, 0.2 / 24.0, 1000.0, 2.5, smooth, 1, "2D rings, 3 phases, sigma_02 = 2.5");
#else
    check_drop(LAYOUT_SHELLS, 0.3, 0.3 / 8.0, 1.0, 1.0, smooth, 0, "3D shells R/dx=8, ratio 1");
    check_drop(LAYOUT_SHELLS, 0.3, 0.3 / 8.0, 1000.0, 1.0, smooth, 0, "3D shells R/dx=8, ratio 1000");
    check_drop(LAYOUT_LATTICE, 0.3, 0.3 / 8.0, 1.0, 1.0, stair, 0, "3D lattice R/dx=8, ratio 1");
#endif
    return check_status();
}
