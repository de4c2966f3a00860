/* The Tait HLLC solver against the exact Tait Riemann solver (GSL root finding), from
 * weak to strong waves, one phase and two phases (the paper's liquid and gas at density
 * ratio 1000), for two shocks, two rarefactions, shock tubes and mixed states; equal
 * states give the physical flux; mirror and Galilean symmetry; the cavitation floor;
 * the exact solver against closed-form isothermal solutions; the impedance series and
 * the weak/strong mass-flux seam.
 *
 * Error measures: e_p = |p*_HLLC - p*_exact| / (|p*_exact - p_L| + |p*_exact - p_R|), the
 * error relative to the waves' pressure jumps, and e_u = |S*_HLLC - u*_exact| /
 * (|u*_exact - u_L| + |u*_exact - u_R|) likewise for velocity, grouped by the strength
 * w = max wave jump / (rho c^2) of the sides. Tolerances: 2e-4 for weak waves (w < 1e-2,
 * mostly HLLC's series wave speeds at the acoustic estimate, an O(w^2) error: measured
 * 4e-5 in p*, 6e-5 in u*), 1e-6 for moderate waves (w < 0.1: a few near w = 1e-2 still take
 * the series, 5e-7), 1e-10 for strong ones, where the wave speeds come
 * from the exact wave curves (measured ~2e-13). */
#include <stdio.h>
#include "check.h"
#include "eos.h"
#include "hydro/mfm/mfm_riemann.h"

/* The phases of the tests. */
static struct eos_phase liquid, gas, water1;

/* Largest errors and the tolerance of each strength class. */
#define NCLASS 4
static const char *class_name[NCLASS] = {"weak (w < 1e-2)", "moderate (w < 0.1)", "strong (w < 1)", "very strong"};
static const double class_tol[NCLASS] = {2e-4, 1e-6, 1e-10, 1e-10};
static double worst_p[NCLASS], worst_u[NCLASS];
static int ncases[NCLASS];

/* One Riemann problem: HLLC against exact; returns 0, or the exact solver's code. */
static int compare(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR, double pR,
                   double uR, int verbose)
{
    double ps, us, s_star;
    const int rc = mfm_tait_riemann_exact(eL, pL, uL, eR, pR, uR, &ps, &us);
    const double ph = mfm_hllc_tait(eL, pL, uL, eR, pR, uR, &s_star);
    if (rc != 0) return rc;
    const double kL = eL->gamma * (pL - mfm_tension_limit(eL)), kR = eR->gamma * (pR - mfm_tension_limit(eR));
    const double w = fmax(fabs(ps - pL) / kL, fabs(ps - pR) / kR);
    const int c = w < 1e-2 ? 0 : w < 0.1 ? 1 : w < 1.0 ? 2 : 3;
    const double ep = fabs(ph - ps) / (fabs(ps - pL) + fabs(ps - pR) + 1e-300);
    const double du = fabs(us - uL) + fabs(us - uR);
    const double eu = du > 0.0 ? fabs(s_star - us) / du : fabs(s_star - us);
    worst_p[c] = fmax(worst_p[c], ep);
    worst_u[c] = fmax(worst_u[c], eu);
    ncases[c]++;
    if (verbose)
        printf("     w %.2e: p* exact %.12g HLLC %.12g (e_p %.2e), u* exact %.6g HLLC %.6g (e_u %.2e)\n", w, ps,
               ph, ep, us, s_star, eu);
    return 0;
}

/* Waves of strength M (velocity jumps in units of the slower sound speed) around p_ref. */
static void sweep(const char *label, const struct eos_phase *eL, const struct eos_phase *eR, double p_ref)
{
    const double cL = eos_soundspeed_from_density(eL, eos_density_from_pressure(eL, p_ref));
    const double cR = eos_soundspeed_from_density(eR, eos_density_from_pressure(eR, p_ref));
    const double c = fmin(cL, cR);
    const double kmin = fmin(eL->gamma * (p_ref - mfm_tension_limit(eL)), eR->gamma * (p_ref - mfm_tension_limit(eR)));
    const double M[] = {1e-5, 1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0};
    int cavities = 0;
    printf("   %s\n", label);
    for (size_t t = 0; t < sizeof M / sizeof M[0]; t++) {
        const double U = M[t] * c, dp = M[t] * kmin;
        cavities += compare(eL, p_ref, U, eR, p_ref, -U, t == 3 || t == 7) != 0;       /* two shocks */
        cavities += compare(eL, p_ref, -U, eR, p_ref, U, t == 3 || t == 7) != 0;       /* two rarefactions */
        cavities += compare(eL, p_ref + dp, 0.0, eR, p_ref, 0.0, t == 3 || t == 7) != 0; /* shock tube */
        cavities += compare(eL, p_ref, 0.0, eR, p_ref + dp, 0.0, 0) != 0;              /* reversed tube */
        cavities += compare(eL, p_ref + 0.5 * dp, 0.3 * U, eR, p_ref - 0.3 * dp, -0.2 * U, 0) != 0; /* mixed */
        cavities += compare(eL, p_ref - 0.5 * dp, 0.7 * U, eR, p_ref + 0.2 * dp, 0.4 * U, 0) != 0;  /* mixed */
    }
    if (cavities) printf("     (%d problems open a cavity; checked separately)\n", cavities);
}

int main(void)
{
    char name[128];
    /* the paper's oscillating-drop phases (density ratio 1000, equal B) and an isothermal one */
    liquid = eos_phase_make(1.0, 30.0, 7.0, 100.0);
    gas = eos_phase_make(0.001, 359.0, 1.0, 100.0);
    water1 = eos_phase_make(1.0, 1.0, 1.0, 1.0);

    /* 1. the exact solver against closed forms (gamma = 1, rho0 = 1, a = 1, p0 = 1: p = rho) */
    {
        const double U = 0.37, rho = 1.3;
        double ps, us;
        /* two rarefactions: a ln(rho/rho*) = U */
        mfm_tait_riemann_exact(&water1, rho, -U, &water1, rho, U, &ps, &us);
        check_small("exact: isothermal two-rarefaction p*", ps - rho * exp(-U), 1e-13);
        check_small("exact: isothermal two-rarefaction u*", us, 1e-13);
        /* two shocks: U/a = (X - 1)/sqrt(X) with X = rho_star / rho */
        const double sx = 0.5 * (U + sqrt(U * U + 4.0));
        mfm_tait_riemann_exact(&water1, rho, U, &water1, rho, -U, &ps, &us);
        check_small("exact: isothermal two-shock p*", ps - rho * sx * sx, 1e-13);
        check_small("exact: isothermal two-shock u*", us, 1e-13);
        /* gas-liquid contact at rest stays at rest */
        mfm_tait_riemann_exact(&liquid, 100.0, 0.0, &gas, 100.0, 0.0, &ps, &us);
        check_small("exact: liquid | gas at rest, p* - p", ps - 100.0, 1e-12);
        /* a liquid cavity: strong two-rarefaction gives code 1 and the tension limit */
        const int rc = mfm_tait_riemann_exact(&liquid, 100.0, -40.0, &liquid, 100.0, 40.0, &ps, &us);
        check_true("exact: cavitating liquid returns 1 at the tension limit",
                   rc == 1 && ps == mfm_tension_limit(&liquid));
    }

    /* 2. HLLC against exact, one phase and two phases */
    sweep("liquid | liquid (gamma 7, a 30)", &liquid, &liquid, 100.0);
    sweep("gas | gas (gamma 1, a 359)", &gas, &gas, 100.0);
    sweep("liquid | gas (density ratio 1000)", &liquid, &gas, 100.0);
    sweep("gas | liquid", &gas, &liquid, 100.0);
    sweep("isothermal (sound-wave phase)", &water1, &water1, 1.0);
    for (int c = 0; c < NCLASS; c++) {
        printf("     %-20s %3d problems: max e_p %.2e, max e_u %.2e\n", class_name[c], ncases[c], worst_p[c],
               worst_u[c]);
        snprintf(name, sizeof name, "HLLC p* vs exact, %s", class_name[c]);
        check_small(name, worst_p[c], class_tol[c]);
        snprintf(name, sizeof name, "HLLC u* vs exact, %s", class_name[c]);
        check_small(name, worst_u[c], class_tol[c]);
    }

    /* 3. equal states: the physical flux p (and contact speed u), any phases */
    {
        double s, worst = 0.0, worst_s = 0.0;
        const struct eos_phase *ph[3] = {&liquid, &gas, &water1};
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                const double p = ph[a] == &water1 || ph[b] == &water1 ? 1.7 : 103.0, u = 2.5;
                const double ps = mfm_hllc_tait(ph[a], p, u, ph[b], p, u, &s);
                worst = fmax(worst, fabs(ps - p) / p);
                worst_s = fmax(worst_s, fabs(s - u) / u);
            }
        check_small("equal states: p* = p", worst, 1e-15);
        check_small("equal states: contact speed = u", worst_s, 1e-15);
    }

    /* 4. mirror symmetry (L <-> R, u -> -u) and Galilean invariance */
    {
        double s1, s2, s3;
        const double p1 = mfm_hllc_tait(&liquid, 101.3, 0.4, &gas, 99.1, -0.2, &s1);
        const double p2 = mfm_hllc_tait(&gas, 99.1, 0.2, &liquid, 101.3, -0.4, &s2);
        check_small("mirror: p*(L, R) - p*(R', L')", p1 - p2, 1e-13);
        check_small("mirror: S*(L, R) + S*(R', L')", s1 + s2, 1e-14);
        const double V = 123.4;
        const double p3 = mfm_hllc_tait(&liquid, 101.3, 0.4 + V, &gas, 99.1, -0.2 + V, &s3);
        check_small("Galilean: p* with a bulk velocity, relative change", (p3 - p1) / p1, 1e-13);
        check_small("Galilean: S* - V, change", s3 - V - s1, 1e-12);
    }

    /* 5. cavitation: HLLC holds at the tension limit, never below */
    {
        double s;
        const double ps = mfm_hllc_tait(&liquid, 100.0, -40.0, &liquid, 100.0, 40.0, &s);
        check_small("cavitating liquid: HLLC p* at the tension limit", ps - mfm_tension_limit(&liquid), 0.0);
        const double pn = mfm_hllc_tait(&liquid, mfm_tension_limit(&liquid) - 1.0, 0.0, &gas, 100.0, 0.0, &s);
        check_true("state below the tension limit: HLLC returns NaN (the fallback's cue)", isnan(pn));
    }

    /* 6. impedance series and the weak/strong seam of the mass flux */
    {
        const struct eos_phase *ph[3] = {&liquid, &gas, &water1};
        double worst = 0.0, seam = 0.0;
        for (int a = 0; a < 3; a++) {
            const struct eos_phase *e = ph[a];
            const double p = e == &water1 ? 1.2 : 110.0;
            const double P = p - mfm_tension_limit(e);
            const double Z = mfm_impedance(e, p), zeta = (e->gamma + 1.0) / (2.0 * e->gamma * P);
            const double c2 = (1.0 - e->gamma) / (2.0 * (e->gamma + 1.0));
            for (double d = -0.0099; d < 0.01; d += 0.0003) {
                const double q = p + d / zeta;
                worst = fmax(worst, fabs(mfm_impedance_near(e, q, p, Z, zeta, c2) / mfm_impedance(e, q) - 1.0));
            }
            /* the series m = Z (1 + (gamma+1)/4 x) against the exact wave mass flux at the seam */
            const double k = e->gamma * P;
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                const double x = sgn * MFM_WEAK_WAVE;
                const double m_series = Z * (1.0 + 0.25 * (e->gamma + 1.0) * x);
                seam = fmax(seam, fabs(mfm_tait_wave_mass_flux(e, p, p + x * k) / m_series - 1.0));
            }
        }
        check_small("impedance series vs exact rho(p) for |d| < 1e-2", worst, 3.2e-7);
        check_small("weak/strong mass-flux seam (relative jump)", seam, 5e-4);
    }
    return check_status();
}
