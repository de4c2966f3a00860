/* MFM geometry: the least-squares gradients are exact for linear fields on random
 * (non-lattice) particles; the effective faces are exactly antisymmetric, also with the
 * condition-number guard's SPH half on one or both sides; the faces close
 * (sum_j A_ij = 0) and reproduce the divergence (sum_j A_ij (x)(x_j - x_i) = 2 V_i I) on a
 * lattice, with the closure error on perturbed lattices printed; the guard switches on
 * for collinear neighbourhoods and gives the SPH face there. Runs in 2D and 3D builds. */
#include <stdio.h>
#include "check.h"
#include "mfm_testutil.h"

/* Phase table of one liquid-like phase. */
static void one_phase(struct run_params *rp)
{
    const double rho0 = 1.0, a = 10.0, gamma = 7.0, mu = 0.01;
    test_phases(rp, 1, &rho0, &a, &gamma, &mu, 1.0);
}

/* Linear fields p = p0 + gp.x, u_k = u0_k + Gu_k.x on n random particles in the unit box
 * with random masses and smoothing lengths; returns the largest relative error of the
 * (unlimited) gradients over particles without the guard, and counts guarded ones. */
static double linear_gradient_error(size_t n, double Hmean, int *guarded)
{
    struct particles P;
    struct run_params rp;
    one_phase(&rp);
    test_particles(&P, n);
    const double gp[3] = {0.7, -1.3, 0.4};
    const double Gu[3][3] = {{0.3, -0.8, 1.1}, {2.0, 0.1, -0.6}, {-0.4, 0.9, 0.25}};
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) P.pos[i][k] = k < DIM ? test_rand() : 0.0;
        P.H[i] = Hmean * (0.8 + 0.4 * test_rand());
        P.mass[i] = 1.0 / n * (0.5 + test_rand());
    }
    test_density(&P, &rp);
    /* impose the linear fields after the density loop (it sets p from the EOS) */
    for (size_t i = 0; i < n; i++) {
        P.pressure[i] = 3.0;
        for (int k = 0; k < DIM; k++) P.pressure[i] += gp[k] * P.pos[i][k];
        for (int c = 0; c < DIM; c++) {
            P.vel_pred[i][c] = 0.1 * (c + 1);
            for (int k = 0; k < DIM; k++) P.vel_pred[i][c] += Gu[c][k] * P.pos[i][k];
        }
    }
    test_gradients(&P, &rp);
    const struct hydro_part *hp = P.hydro;
    double err = 0.0;
    *guarded = 0;
    for (size_t i = 0; i < n; i++) {
        if (hp[i].sph != 0.0) {
            (*guarded)++;
            continue;
        }
        for (int k = 0; k < DIM; k++) {
            err = fmax(err, fabs(hp[i].grad_p[k] - gp[k]) / 1.3);
            for (int c = 0; c < DIM; c++) err = fmax(err, fabs(hp[i].grad_v[c][k] - Gu[c][k]) / 2.0);
        }
    }
    particles_free(&P);
    return err;
}

/* Faces of every pair against the swapped pair: returns max |A_ij + A_ji| (0 expected
 * exactly) and, in *scale, max |A_ij|. Particles listed in `guard` get the SPH half. */
static double face_antisymmetry(struct particles *P, double *scale)
{
    double worst = 0.0;
    *scale = 0.0;
    for (size_t i = 0; i < P->n_local; i++)
        for (size_t j = 0; j < P->n_local; j++) {
            if (i == j || !test_interacts(P, i, j)) continue;
            struct pair_geom gij, gji;
            test_geom(P, i, j, &gij);
            test_geom(P, j, i, &gji);
            double Aij[DIM], Aji[DIM];
            mfm_face_area(P, i, j, &gij, Aij);
            mfm_face_area(P, j, i, &gji, Aji);
            for (int k = 0; k < DIM; k++) {
                worst = fmax(worst, fabs(Aij[k] + Aji[k]));
                *scale = fmax(*scale, fabs(Aij[k]));
            }
        }
    return worst;
}

/* sum_j A_cj and sum_j A_cj (x)(x_j - x_c) of particle c: returns |sum A| / sum |A| and
 * sets *div_err to max |sum A (x) dx - 2 V_c I| / V_c. */
static double closure(struct particles *P, size_t c, double *div_err)
{
    double sum[DIM] = {0}, abs_sum = 0.0, M[DIM][DIM] = {{0}};
    for (size_t j = 0; j < P->n_local; j++) {
        if (j == c || !test_interacts(P, c, j)) continue;
        struct pair_geom g;
        test_geom(P, c, j, &g);
        double A[DIM];
        mfm_face_area(P, c, j, &g, A);
        double a2 = 0.0;
        for (int k = 0; k < DIM; k++) {
            sum[k] += A[k];
            a2 += A[k] * A[k];
            for (int l = 0; l < DIM; l++) M[k][l] += A[k] * (P->pos[j][l] - P->pos[c][l]);
        }
        abs_sum += sqrt(a2);
    }
    const double V = ((const struct hydro_part *)P->hydro)[c].V;
    *div_err = 0.0;
    for (int k = 0; k < DIM; k++)
        for (int l = 0; l < DIM; l++) *div_err = fmax(*div_err, fabs(M[k][l] - (k == l ? 2.0 * V : 0.0)) / V);
    double s2 = 0.0;
    for (int k = 0; k < DIM; k++) s2 += sum[k] * sum[k];
    return sqrt(s2) / abs_sum;
}

int main(void)
{
    char name[128];
    struct run_params rp;
    one_phase(&rp);

    /* 1. linear fields on random particles: ~50 (2D) / ~100 (3D) neighbours */
    {
        int guarded;
        const size_t n = DIM == 2 ? 600 : 1500;
        const double H = DIM == 2 ? sqrt(50.0 / (M_PI * n)) : cbrt(100.0 / (4.0 / 3.0 * M_PI * n));
        const double err = linear_gradient_error(n, H, &guarded);
        snprintf(name, sizeof name, "%dD random particles: linear p, u gradients exact", DIM);
        check_small(name, err, 1e-10);
        printf("     (%d of %zu particles under the condition-number guard)\n", guarded, n);
        check_true("random particles: no particle needs the guard", guarded == 0);
    }

    /* 2. faces are exactly antisymmetric, with the SPH half on some particles */
    {
        struct particles P;
        const size_t n = DIM == 2 ? 300 : 600;
        test_particles(&P, n);
        const double H = DIM == 2 ? sqrt(40.0 / (M_PI * n)) : cbrt(80.0 / (4.0 / 3.0 * M_PI * n));
        for (size_t i = 0; i < n; i++) {
            for (int k = 0; k < 3; k++) P.pos[i][k] = k < DIM ? test_rand() : 0.0;
            P.H[i] = H * (0.7 + 0.6 * test_rand());
            P.mass[i] = 1.0 / n;
        }
        test_density(&P, &rp);
        double scale;
        check_small("A_ij + A_ji over all pairs (bitwise 0)", face_antisymmetry(&P, &scale), 0.0);
        struct hydro_part *hp = P.hydro;
        for (size_t i = 0; i < n; i += 3) { /* force the guard's SPH half on every third particle */
            hp[i].sph = 1.0;
            for (int k = 0; k < MFM_NSYM; k++) hp[i].B[k] = 0.0;
        }
        check_small("A_ij + A_ji with guarded particles (bitwise 0)", face_antisymmetry(&P, &scale), 0.0);
        particles_free(&P);
    }

    /* 3. closure on a lattice, and its size on perturbed lattices */
    {
        const double dx = 0.1;
        const int m = 2 * (int)ceil(2.0 * test_support(dx) / dx) + 3;
        struct particles P;
        size_t c = test_lattice(&P, m, dx, 0.0);
        test_density(&P, &rp);
        double div_err;
        const double clo = closure(&P, c, &div_err);
        check_small("lattice: |sum_j A_ij| / sum_j |A_ij|", clo, 1e-13);
        check_small("lattice: sum_j A_ij (x) (x_j - x_i) - 2 V_i I", div_err, 1e-12);
        check_small("lattice: cond(E) - 1", ((struct hydro_part *)P.hydro)[c].cond - 1.0, 1e-12);
        particles_free(&P);
        const double jitters[3] = {0.01, 0.05, 0.2};
        for (int t = 0; t < 3; t++) {
            c = test_lattice(&P, m, dx, jitters[t]);
            test_density(&P, &rp);
            const double cl = closure(&P, c, &div_err);
            printf("     perturbed lattice (+-%.2f dx): |sum_j A_ij| / sum_j |A_ij| = %.3e, "
                   "divergence identity error %.3e, cond(E) %.3f\n",
                   jitters[t], cl, div_err, ((struct hydro_part *)P.hydro)[c].cond);
            snprintf(name, sizeof name, "perturbed lattice (+-%.2f dx): closure below jitter", jitters[t]);
            check_small(name, cl, jitters[t]);
            particles_free(&P);
        }
    }

    /* 4. collinear neighbours: the guard gives the SPH face, zero gradients, finite forces */
    {
        struct particles P;
        const size_t n = 15;
        const double dx = 0.1;
        test_particles(&P, n);
        for (size_t i = 0; i < n; i++) {
            P.pos[i][0] = i * dx;
            P.H[i] = test_support(dx);
            P.mass[i] = DIM == 2 ? dx * dx : dx * dx * dx;
            P.vel_pred[i][0] = 0.01 * sin((double)i);
        }
        test_density(&P, &rp);
        const struct hydro_part *hp = P.hydro;
        int all_guarded = 1;
        for (size_t i = 0; i < n; i++) all_guarded &= hp[i].sph == 1.0 && !isfinite(hp[i].cond);
        check_true("collinear neighbours: every particle under the guard", all_guarded);
        /* the face is V_i V_j (dW_i + dW_j)/r (x_i - x_j) */
        double worst = 0.0;
        for (size_t i = 0; i < n; i++)
            for (size_t j = i + 1; j < n; j++) {
                if (!test_interacts(&P, i, j)) continue;
                struct pair_geom g;
                test_geom(&P, i, j, &g);
                double A[DIM];
                mfm_face_area(&P, i, j, &g, A);
                const double s = hp[i].V * hp[j].V * (g.dWi + g.dWj) * g.r_inv;
                for (int k = 0; k < DIM; k++) worst = fmax(worst, fabs(A[k] - s * g.dx[k]) / fabs(s * g.r));
            }
        check_small("guarded face equals the SPH face", worst, 1e-15);
        test_gradients(&P, &rp);
        double gmax = 0.0;
        for (size_t i = 0; i < n; i++)
            for (int k = 0; k < DIM; k++) gmax = fmax(gmax, fabs(hp[i].grad_p[k]) + fabs(hp[i].grad_v[0][k]));
        check_small("guarded particles have zero gradients", gmax, 0.0);
        test_forces(&P, &rp);
        int finite = 1;
        double mom = 0.0, mabs = 0.0;
        for (size_t i = 0; i < n; i++) {
            finite &= isfinite(P.acc[i][0]) && isfinite(P.acc[i][1]);
            mom += P.mass[i] * P.acc[i][0];
            mabs += P.mass[i] * fabs(P.acc[i][0]);
        }
        check_true("guarded particles: finite accelerations", finite);
        check_small("guarded particles: sum m a / sum m |a|", mom / mabs, 1e-14);
        particles_free(&P);
    }
    return check_status();
}
