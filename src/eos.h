/* Tait equation of state (paper eq. 8), one set of constants per phase:
 *     p = p0 + B [(rho/rho0)^gamma - 1],  B = rho0 a^2 / gamma,
 *     c^2 = dp/drho = a^2 (rho/rho0)^(gamma - 1).
 * Flow is isothermal: there is no energy equation. The inverse rho(p) is what MFM
 * needs to turn a face pressure into each side's density. */
#ifndef MFMSPH_EOS_H
#define MFMSPH_EOS_H

#include <math.h>

/* Constants of one phase's Tait EOS. */
struct eos_phase {
    double rho0;    /* reference density [mass/length^d] */
    double a;       /* artificial sound speed at rho0 [length/time] */
    double gamma;   /* polytropic exponent [-] */
    double p0;      /* background pressure [pressure] */
    double B;       /* stiffness rho0 a^2 / gamma [pressure] */
    int gamma_int;  /* gamma when it is a whole number in 1..12, else 0 (avoids pow) */
};

/* Fill an eos_phase from its constants. */
static inline struct eos_phase eos_phase_make(double rho0, double a, double gamma, double p0)
{
    struct eos_phase e = {rho0, a, gamma, p0, rho0 * a * a / gamma, 0};
    if (gamma >= 1.0 && gamma <= 12.0 && gamma == floor(gamma)) e.gamma_int = (int)gamma;
    return e;
}

/* x^gamma for the phase's exponent, by multiplication when gamma is whole. */
static inline double eos_pow_gamma(const struct eos_phase *e, double x)
{
    if (e->gamma_int == 0) return pow(x, e->gamma);
    double y = x;
    for (int k = 1; k < e->gamma_int; k++) y *= x;
    return y;
}

/* Pressure at density rho. */
static inline double eos_pressure_from_density(const struct eos_phase *e, double rho)
{
    return e->p0 + e->B * (eos_pow_gamma(e, rho / e->rho0) - 1.0);
}

/* Sound speed at density rho: c = a (rho/rho0)^((gamma-1)/2). */
static inline double eos_soundspeed_from_density(const struct eos_phase *e, double rho)
{
    const double x = rho / e->rho0;
    /* c^2 = gamma (p - p0 + B) / rho, which needs no second power */
    return sqrt(e->gamma * e->B * eos_pow_gamma(e, x) / rho);
}

/* Density at pressure p (inverse of eos_pressure_from_density); NaN where p <= p0 - B,
 * the tension limit below which the Tait EOS has no density. */
static inline double eos_density_from_pressure(const struct eos_phase *e, double p)
{
    const double x = 1.0 + (p - e->p0) / e->B;
    if (!(x > 0.0)) return NAN;
    if (e->gamma_int == 1) return e->rho0 * x;
    return e->rho0 * pow(x, 1.0 / e->gamma);
}

#endif
