/* MFM forces on random particles, one phase and two phases at density ratio 1000:
 * total momentum change sum m a vanishes to round-off; the one-sided pair calls that
 * ghosts use (both = 0, once from each side) give equal and opposite forces; a uniform
 * state feels no force on a lattice; the fallback chain (unphysical reconstruction ->
 * first order; a particle at its tension limit -> tension-limit flux; non-finite state ->
 * report and NaN); the viscous flux of a linear shear is the exact stress mu du/dy; the
 * viscous face coefficient of a liquid-gas face is the harmonic mean. */
#include <stdio.h>
#include "check.h"
#include "mfm_testutil.h"

/* The paper's oscillating-drop phases: liquid (0) and gas (1), density ratio 1000. */
static void drop_phases(struct run_params *rp)
{
    const double rho0[2] = {1.0, 0.001}, a[2] = {30.0, 359.0}, gamma[2] = {7.0, 1.0}, mu[2] = {0.05, 0.0005};
    test_phases(rp, 2, rho0, a, gamma, mu, 100.0);
}

/* n random particles; two phases split at x = 0.5 when two_phase, each phase's masses
 * chosen for its reference density; random velocities of size U. */
static void random_set(struct particles *P, const struct run_params *rp, size_t n, int two_phase, double U)
{
    test_particles(P, n);
    const double dx = DIM == 2 ? sqrt(1.0 / n) : cbrt(1.0 / n);
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) P->pos[i][k] = k < DIM ? test_rand() : 0.0;
        P->phase[i] = two_phase && P->pos[i][0] > 0.5;
        P->H[i] = test_support(dx) * (0.9 + 0.2 * test_rand());
        P->mass[i] = rp->eos[P->phase[i]].rho0 * (DIM == 2 ? dx * dx : dx * dx * dx) * (0.99 + 0.02 * test_rand());
        for (int k = 0; k < DIM; k++) P->vel_pred[i][k] = U * (2.0 * test_rand() - 1.0);
    }
}

/* sum_i m_i a_i relative to sum_i m_i |a_i| (largest component). */
static double momentum_balance(const struct particles *P)
{
    double worst = 0.0;
    for (int k = 0; k < DIM; k++) {
        double s = 0.0, sa = 0.0;
        for (size_t i = 0; i < P->n_local; i++) {
            s += P->mass[i] * P->acc[i][k];
            sa += P->mass[i] * fabs(P->acc[i][k]);
        }
        worst = fmax(worst, fabs(s) / sa);
    }
    return worst;
}

/* All accelerations finite? */
static int all_finite(const struct particles *P)
{
    for (size_t i = 0; i < P->n_local; i++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(P->acc[i][k])) return 0;
    return 1;
}

/* Each pair from both sides with both = 0 (the ghost path): max |m_i a_i + m_j a_j| over
 * the pair's force scale (|p_i| + |p_j|) |A_ij| (p* can be a small difference of large terms). */
static double one_sided_antisymmetry(struct particles *P, const struct run_params *rp)
{
    double worst = 0.0;
    for (size_t i = 0; i < P->n_local; i++)
        for (size_t j = i + 1; j < P->n_local; j++) {
            if (!test_interacts(P, i, j)) continue;
            struct pair_geom gij, gji;
            test_geom(P, i, j, &gij);
            test_geom(P, j, i, &gji);
            double A[DIM];
            mfm_face_area(P, i, j, &gij, A);
            const double scale = (fabs(P->pressure[i]) + fabs(P->pressure[j])) * mfm_norm(A);
            for (int k = 0; k < 3; k++) P->acc[i][k] = P->acc[j][k] = 0.0;
            hydro_force_pair(P, rp, i, j, &gij, 0);
            hydro_force_pair(P, rp, j, i, &gji, 0);
            double num = 0.0;
            for (int k = 0; k < DIM; k++) num = fmax(num, fabs(P->mass[i] * P->acc[i][k] + P->mass[j] * P->acc[j][k]));
            if (scale > 0.0) worst = fmax(worst, num / scale);
        }
    return worst;
}

int main(void)
{
    char name[128];
    struct run_params rp;
    drop_phases(&rp);
    const size_t n = DIM == 2 ? 500 : 1200;

    /* 1. momentum: one phase (liquid) and two phases (liquid | gas, ratio 1000) */
    for (int two = 0; two <= 1; two++) {
        struct particles P;
        random_set(&P, &rp, n, two, 1.0);
        test_density(&P, &rp);
        test_gradients(&P, &rp);
        test_forces(&P, &rp);
        snprintf(name, sizeof name, "%s: sum m a / sum m |a|", two ? "liquid | gas (1000:1)" : "liquid");
        check_small(name, momentum_balance(&P), 1e-13);
        snprintf(name, sizeof name, "%s: all accelerations finite", two ? "liquid | gas (1000:1)" : "liquid");
        check_true(name, all_finite(&P));
        snprintf(name, sizeof name, "%s: one-sided (ghost) calls antisymmetric", two ? "liquid | gas" : "liquid");
        check_small(name, one_sided_antisymmetry(&P, &rp), 1e-13);
        particles_free(&P);
    }

    /* 2. a uniform state on a lattice feels no force (closure and p* = p) */
    {
        struct particles P;
        const double dx = 0.1;
        const int m = 2 * (int)ceil(2.0 * test_support(dx) / dx) + 3;
        const size_t c = test_lattice(&P, m, dx, 0.0);
        for (size_t i = 0; i < P.n_local; i++) P.vel_pred[i][0] = 0.3;
        test_density(&P, &rp);
        test_gradients(&P, &rp);
        test_forces(&P, &rp);
        const double scale = P.pressure[c] * pow(dx, DIM - 1) / P.mass[c];
        check_small("lattice, uniform state: |a| of the centre / (p dx^(d-1) / m)",
                    sqrt(vec_dot(P.acc[c], P.acc[c])) / scale, 1e-13);
        particles_free(&P);
    }

    /* 3. viscous flux of a linear shear u_x = S y on a lattice: the centre's faces carry
     * sum_j tau A_ij, with tau_xy = mu S and the lattice closure, zero net force, while a
     * single face's tangential flux is mu S (A_y) */
    {
        struct particles P;
        const double dx = 0.1, S = 0.7;
        const int m = 2 * (int)ceil(2.0 * test_support(dx) / dx) + 3;
        const size_t c = test_lattice(&P, m, dx, 0.0);
        for (size_t i = 0; i < P.n_local; i++) P.vel_pred[i][0] = S * P.pos[i][1];
        test_density(&P, &rp);
        test_gradients(&P, &rp);
        const struct hydro_part *hp = P.hydro;
        check_small("linear shear: centre's du_x/dy - S", hp[c].grad_v[0][1] - S, 1e-12);
        /* one face of the centre with a neighbour above it */
        size_t j = c;
        for (size_t k = 0; k < P.n_local; k++)
            if (fabs(P.pos[k][0] - P.pos[c][0]) < 1e-9 && fabs(P.pos[k][1] - P.pos[c][1] - dx) < 1e-9 &&
                fabs(P.pos[k][2] - P.pos[c][2]) < 1e-9)
                j = k;
        struct pair_geom g;
        test_geom(&P, c, j, &g);
        double A[DIM];
        mfm_face_area(&P, c, j, &g, A);
        for (int k = 0; k < 3; k++) P.acc[c][k] = 0.0;
        hydro_force_pair(&P, &rp, c, j, &g, 0);
        const double mu = rp.nu[0] * rp.eos[0].rho0;
        /* tangential (x) force of this face on the centre: tau_xy A_y = mu S A_y */
        check_small("linear shear: one face's viscous x-force / (mu S A_y) - 1",
                    P.acc[c][0] * P.mass[c] / (mu * S * A[1]) - 1.0, 1e-12);
        test_forces(&P, &rp);
        const double scale = mu * S * pow(dx, DIM - 2) / P.mass[c];
        check_small("linear shear: net viscous force on the centre", sqrt(vec_dot(P.acc[c], P.acc[c])) / scale,
                    1e-12);
        particles_free(&P);
    }

    /* 4. harmonic-mean viscosity on a liquid-gas face: a shear across the pair */
    {
        struct particles P;
        test_particles(&P, 2);
        const double dx = 0.05;
        P.pos[1][1] = dx;
        for (int i = 0; i < 2; i++) {
            P.H[i] = test_support(dx);
            P.phase[i] = i;
            P.mass[i] = rp.eos[i].rho0 * pow(dx, DIM);
        }
        test_density(&P, &rp);
        struct hydro_part *hp = P.hydro;
        for (int i = 0; i < 2; i++) { /* impose du_x/dy = 1 on both, equal pressures, no limiting */
            for (int k = 0; k < DIM; k++) hp[i].grad_p[k] = 0.0;
            for (int c = 0; c < DIM; c++)
                for (int k = 0; k < DIM; k++) hp[i].grad_v[c][k] = c == 0 && k == 1 ? 1.0 : 0.0;
            hp[i].alpha_p = 1.0;
            for (int c = 0; c < DIM; c++) hp[i].alpha_v[c] = 1.0;
            P.pressure[i] = 100.0;
        }
        struct pair_geom g;
        test_geom(&P, 0, 1, &g);
        double A[DIM];
        mfm_face_area(&P, 0, 1, &g, A);
        for (int k = 0; k < 3; k++) P.acc[0][k] = 0.0;
        hydro_force_pair(&P, &rp, 0, 1, &g, 0);
        const double mul = rp.nu[0] * rp.eos[0].rho0, mug = rp.nu[1] * rp.eos[1].rho0;
        check_small("liquid | gas face: viscosity is 2 mu_l mu_g / (mu_l + mu_g)",
                    P.acc[0][0] * P.mass[0] / A[1] / (2.0 * mul * mug / (mul + mug)) - 1.0, 1e-12);
        particles_free(&P);
    }

    /* 5. fallback chain on a liquid | gas set */
    {
        struct particles P;
        random_set(&P, &rp, n, 1, 0.5);
        /* particle 0 (liquid) close to its phase's tension limit: a third of its mass */
        const size_t i0 = 0;
        P.mass[i0] *= 0.3;
        test_density(&P, &rp);
        test_gradients(&P, &rp);
        struct hydro_part *hp = P.hydro;
        const double plim = mfm_tension_limit(&rp.eos[P.phase[i0]]);
        size_t j0 = i0;
        for (size_t j = 1; j < P.n_local && j0 == i0; j++)
            if (test_interacts(&P, i0, j) && P.phase[j] == P.phase[i0] &&
                P.pressure[j] - P.pressure[i0] > 4.0 * (P.pressure[i0] - plim))
                j0 = j;
        struct pair_geom g;
        test_geom(&P, i0, j0, &g);
        /* a steep pressure gradient falling towards j0: the face value from i0 drops below the
         * limit (the pairwise limiter allows p_i - psi (p_j - p_i) < p0 - B) */
        for (int k = 0; k < DIM; k++) hp[i0].grad_p[k] = 1e12 * g.dx[k];
        hp[i0].alpha_p = 1.0;
        printf("     particle %zu: p - (p0 - B) = %.3g, neighbour %zu: p = %.6g\n", i0, P.pressure[i0] - plim, j0,
               P.pressure[j0]);
        long before = mfm_first_order_faces;
        for (int k = 0; k < 3; k++) P.acc[i0][k] = 0.0;
        hydro_force_pair(&P, &rp, i0, j0, &g, 0);
        double a_fallback[3];
        for (int k = 0; k < 3; k++) a_fallback[k] = P.acc[i0][k];
        check_true("face pressure below the tension limit: first-order fallback, finite",
                   mfm_first_order_faces == before + 1 && isfinite(a_fallback[0]));
        /* the fallback is the flux of the unreconstructed states (limiter factors 0) */
        const double alpha_i = hp[i0].alpha_p, alpha_j = hp[j0].alpha_p;
        double av[2][3];
        for (int c = 0; c < DIM; c++) {
            av[0][c] = hp[i0].alpha_v[c];
            av[1][c] = hp[j0].alpha_v[c];
            hp[i0].alpha_v[c] = hp[j0].alpha_v[c] = 0.0;
        }
        hp[i0].alpha_p = hp[j0].alpha_p = 0.0;
        for (int k = 0; k < 3; k++) P.acc[i0][k] = 0.0;
        hydro_force_pair(&P, &rp, i0, j0, &g, 0);
        double worst = 0.0;
        for (int k = 0; k < DIM; k++) worst = fmax(worst, fabs(a_fallback[k] - P.acc[i0][k]));
        check_small("first-order fallback equals the unreconstructed flux", worst / mfm_norm(P.acc[i0]), 1e-14);
        hp[i0].alpha_p = alpha_i;
        hp[j0].alpha_p = alpha_j;
        for (int c = 0; c < DIM; c++) {
            hp[i0].alpha_v[c] = av[0][c];
            hp[j0].alpha_v[c] = av[1][c];
        }
        /* a non-finite reconstruction (NaN pressure gradient) also falls back */
        before = mfm_first_order_faces;
        hp[i0].grad_p[0] = NAN;
        for (int k = 0; k < 3; k++) P.acc[i0][k] = 0.0;
        hydro_force_pair(&P, &rp, i0, j0, &g, 0);
        check_true("NaN reconstruction: first-order fallback, finite",
                   mfm_first_order_faces == before + 1 && isfinite(P.acc[i0][0]));
        /* a particle exactly at the tension limit (its pressure rounds to p0 - B): the face
         * carries the tension limit */
        const double p_saved = P.pressure[i0];
        P.pressure[i0] = plim;
        const long cav = mfm_cavity_faces;
        for (int k = 0; k < 3; k++) P.acc[i0][k] = 0.0;
        hydro_force_pair(&P, &rp, i0, j0, &g, 0);
        check_true("state at the tension limit: tension-limit flux, finite",
                   mfm_cavity_faces == cav + 1 && isfinite(P.acc[i0][0]));
        P.pressure[i0] = p_saved;
        /* a non-finite particle state: reported, and the accelerations become NaN */
        const long fails = mfm_failures;
        P.vel_pred[j0][0] = NAN;
        fprintf(stderr, "(the next mfm message is expected)\n");
        for (int k = 0; k < 3; k++) P.acc[i0][k] = 0.0;
        hydro_force_pair(&P, &rp, i0, j0, &g, 0);
        check_true("non-finite state: reported once, NaN acceleration",
                   mfm_failures == fails + 1 && isnan(P.acc[i0][0]));
        particles_free(&P);
    }
    return check_status();
}
