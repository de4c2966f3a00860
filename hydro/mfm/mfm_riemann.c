/* Exact Riemann solver of the Tait EOS and the strong-wave mass flux; see mfm_riemann.h. */
#include "hydro/mfm/mfm_riemann.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>

/* Smallest shifted pressure P a rarefaction is evaluated at, relative to P_K (a gamma = 1
 * phase never reaches P = 0: its fan's velocity change grows like a ln(P_K / P)). */
#define RAREFACTION_P_FLOOR 1e-12
/* Root-finding tolerance (relative, on the star pressure shifted by the tension limit)
 * and iterations. */
#define EXACT_TOL 1e-15
#define EXACT_MAXITER 400

/* Velocity change across a rarefaction fan from density rhoK down to rho:
 * integral of c / rho drho, c = a (rho/rho0)^((gamma - 1)/2). */
static double fan_du(const struct eos_phase *e, double rhoK, double rho)
{
    if (e->gamma == 1.0) return rho > 0.0 ? e->a * log(rhoK / rho) : INFINITY;
    const double cK = eos_soundspeed_from_density(e, rhoK);
    const double c = rho > 0.0 ? eos_soundspeed_from_density(e, rho) : 0.0;
    return 2.0 / (e->gamma - 1.0) * (cK - c);
}

double mfm_tait_wave_function(const struct eos_phase *e, double pK, double p)
{
    const double rhoK = eos_density_from_pressure(e, pK);
    if (p >= pK) { /* shock: du^2 = (p - pK)(1/rhoK - 1/rho) */
        const double rho = eos_density_from_pressure(e, p);
        return sqrt((p - pK) * (rho - rhoK) / (rho * rhoK));
    }
    const double P = p - mfm_tension_limit(e);
    return -fan_du(e, rhoK, P > 0.0 ? eos_density_from_pressure(e, p) : 0.0);
}

double mfm_tait_wave_mass_flux(const struct eos_phase *e, double pK, double p)
{
    const double rhoK = eos_density_from_pressure(e, pK);
    const double PK = pK - mfm_tension_limit(e);
    if (p > pK) { /* shock: m^2 = rhoK rho (p - pK) / (rho - rhoK) */
        const double rho = eos_density_from_pressure(e, p);
        return sqrt(rhoK * rho * (p - pK) / (rho - rhoK));
    }
    /* rarefaction: chord (pK - p) / du, evaluated no lower than the floor */
    const double P = fmax(p - mfm_tension_limit(e), RAREFACTION_P_FLOOR * PK);
    const double pe = P + mfm_tension_limit(e);
    if (!(pe < pK)) return sqrt(e->gamma * PK * rhoK); /* no wave: the impedance */
    return (pK - pe) / fan_du(e, rhoK, eos_density_from_pressure(e, pe));
}

/* f_K(p) and its derivative df_K/dp: shock d/dp sqrt((p - pK)(1/rhoK - 1/rho)),
 * rarefaction 1/(rho c) at p (du = integral of dp / (rho c) along the isentrope). */
static double wave_function_slope(const struct eos_phase *e, double pK, double p, double *slope)
{
    const double rhoK = eos_density_from_pressure(e, pK);
    if (p >= pK) {
        const double rho = eos_density_from_pressure(e, p), c = eos_soundspeed_from_density(e, rho);
        const double q = (rho - rhoK) / (rho * rhoK), f = sqrt((p - pK) * q);
        *slope = f > 0.0 ? (q + (p - pK) / (rho * rho * c * c)) / (2.0 * f)
                         : 1.0 / (rhoK * eos_soundspeed_from_density(e, rhoK));
        return f;
    }
    if (!(p > mfm_tension_limit(e))) {
        *slope = INFINITY;
        return -fan_du(e, rhoK, 0.0);
    }
    const double rho = eos_density_from_pressure(e, p);
    *slope = 1.0 / (rho * eos_soundspeed_from_density(e, rho));
    return -fan_du(e, rhoK, rho);
}

double mfm_tait_star_pressure(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR, double pR,
                              double uR, double p_guess)
{
    const double plim = fmax(mfm_tension_limit(eL), mfm_tension_limit(eR));
    const double du = uR - uL;
    double sL, sR;
    /* a cavity when even zero density on both sides cannot keep up with the separation */
    if (wave_function_slope(eL, pL, plim, &sL) + wave_function_slope(eR, pR, plim, &sR) + du >= 0.0) return plim;
    double lo = plim, hi = INFINITY; /* bracket: F(lo) < 0 <= F(hi) */
    double p = p_guess > plim ? p_guess : plim + 0.5 * (fmin(pL, pR) - plim);
    for (int it = 0; it < 100; it++) {
        const double F = wave_function_slope(eL, pL, p, &sL) + wave_function_slope(eR, pR, p, &sR) + du;
        if (F < 0.0)
            lo = p;
        else
            hi = p;
        double next = p - F / (sL + sR);
        /* Newton leaving the bracket (or a vertical slope): bisect, or expand upwards */
        if (!(next > lo && next < hi)) next = isfinite(hi) ? 0.5 * (lo + hi) : plim + 2.0 * (p - plim);
        /* to round-off, so that the two orders of a pair agree to round-off too */
        if (fabs(next - p) <= 4e-16 * (p - plim)) return next;
        p = next;
    }
    return p;
}

void mfm_tait_strong_mass_fluxes(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR,
                                 double pR, double uR, double p_guess, double *mL, double *mR)
{
    const double p = mfm_tait_star_pressure(eL, pL, uL, eR, pR, uR, p_guess);
    *mL = mfm_tait_wave_mass_flux(eL, pL, p);
    *mR = mfm_tait_wave_mass_flux(eR, pR, p);
}

/* The problem's data for the root finder. */
struct exact_problem {
    const struct eos_phase *eL, *eR; /* phases */
    double pL, uL, pR, uR;           /* states */
};

/* F(p) = f_L(p) + f_R(p) + u_R - u_L: increasing, zero at the star pressure. */
static double star_function(double p, void *data)
{
    const struct exact_problem *q = data;
    return mfm_tait_wave_function(q->eL, q->pL, p) + mfm_tait_wave_function(q->eR, q->pR, p) + q->uR - q->uL;
}

int mfm_tait_riemann_exact(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR,
                           double pR, double uR, double *p_star, double *u_star)
{
    *p_star = *u_star = NAN;
    const double plim = fmax(mfm_tension_limit(eL), mfm_tension_limit(eR));
    if (!(pL > mfm_tension_limit(eL) && pR > mfm_tension_limit(eR)) || !isfinite(uL) || !isfinite(uR)) return 2;
    struct exact_problem q = {eL, eR, pL, uL, pR, uR};
    const double scale = fmax(pL, pR) - plim;
    /* lower bracket just above the tension limit; F >= 0 there means a cavity */
    double lo = plim + RAREFACTION_P_FLOOR * scale;
    if (star_function(lo, &q) >= 0.0) {
        *p_star = plim;
        return 1;
    }
    /* upper bracket: the larger pressure, then doubled above the limit until F > 0 */
    double hi = fmax(pL, pR);
    int n = 0;
    while (star_function(hi, &q) <= 0.0) {
        lo = hi;
        hi = plim + 2.0 * (hi - plim);
        if (++n > 200) return 2;
    }
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_function F = {star_function, &q};
    int status = gsl_root_fsolver_set(s, &F, lo, hi), iter = 0;
    while (status == GSL_SUCCESS && iter++ < EXACT_MAXITER) {
        status = gsl_root_fsolver_iterate(s);
        if (status != GSL_SUCCESS) break;
        const double a = gsl_root_fsolver_x_lower(s) - plim, b = gsl_root_fsolver_x_upper(s) - plim;
        if (gsl_root_test_interval(a, b, 0.0, EXACT_TOL) == GSL_SUCCESS) break;
    }
    const double p = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    gsl_set_error_handler(old);
    if (status != GSL_SUCCESS || iter > EXACT_MAXITER) return 2;
    *p_star = p;
    *u_star = 0.5 * (uL + uR) + 0.5 * (mfm_tait_wave_function(eR, pR, p) - mfm_tait_wave_function(eL, pL, p));
    return 0;
}
