/* Riemann problems of the barotropic Tait EOS (paper eq. 8), one set of constants per
 * side, for MFM's faces.
 *
 * With the shifted pressure P = p - p0 + B = B (rho/rho0)^gamma the Tait EOS is a
 * polytrope in P, so rho c^2 = gamma P and the tension limit is P = 0 (p = p0 - B),
 * below which the phase has no density. Flow is isothermal: there is no energy
 * equation, a shock keeps the isentrope, and the Riemann problem has two waves (shock
 * or rarefaction) around a contact where pressure and normal velocity are continuous.
 * Writing m_K = rho_K |S_K - u_K| for the mass flux through side K's wave, the jump
 * conditions of mass and momentum give (for any pair m_L, m_R)
 *     S* = (p_L - p_R + m_L u_L + m_R u_R) / (m_L + m_R),
 *     p* = (m_R p_L + m_L p_R + m_L m_R (u_L - u_R)) / (m_L + m_R),
 * which are Toro's HLLC contact speed and star pressure with S_L = u_L - m_L/rho_L and
 * S_R = u_R + m_R/rho_R; neither needs the energy equation.
 *
 * The HLLC solver here takes pressure-based wave-speed estimates, each side from its
 * own phase (Toro's adaptive choice, written for the Tait EOS):
 *   - weak waves, |p_ac - p_K| < MFM_WEAK_WAVE rho_K c_K^2 on both sides, p_ac the acoustic
 *     two-impedance estimate of p*: shock and rarefaction share the expansion
 *     m = rho c (1 + (gamma + 1)/4 (p - p_K)/(rho c^2)) at p_ac, cheap (no root, no pow), with
 *     an error of order x^2 relative to the waves (x the wave strength);
 *   - otherwise the star pressure is first estimated by a safeguarded Newton iteration on
 *     the exact Tait wave curves (mfm_tait_star_pressure, no GSL: it runs inside the flux
 *     loop), and m_K are the exact shock and rarefaction-chord mass fluxes there
 *     (mfm_tait_wave_mass_flux), so strong waves get the exact p* and u*.
 * The flux MFM needs is the one in the contact's frame: zero mass flux and momentum flux p* n.
 *
 * mfm_tait_riemann_exact solves the same problem exactly (GSL root finding) and is the
 * reference the tests compare HLLC against. */
#ifndef MFMSPH_MFM_RIEMANN_H
#define MFMSPH_MFM_RIEMANN_H

#include <math.h>
#include "eos.h"
#include "hydro/mfm/mfm_limiter.h"

/* Waves weaker than this fraction of rho c^2 take the series mass flux. */
#define MFM_WEAK_WAVE 1e-2

/* Tension limit p0 - B of a phase: the pressure at zero density. */
static inline double mfm_tension_limit(const struct eos_phase *e) { return e->p0 - e->B; }

/* Exact mass flux m = rho_K |S - u_K| through side K's wave when the star pressure is p:
 * shock (p > p_K) from the jump conditions, rarefaction as the chord (p_K - p)/du of the
 * fan's velocity change du. Defined in mfm_riemann.c (the rare, strong-wave path). */
double mfm_tait_wave_mass_flux(const struct eos_phase *e, double pK, double p);

/* Velocity change f_K(p) across side K's wave (u* = u_L - f_L(p) = u_R + f_R(p));
 * -INFINITY where a gamma = 1 phase would reach zero density. */
double mfm_tait_wave_function(const struct eos_phase *e, double pK, double p);

/* Star pressure of the exact Tait Riemann problem by safeguarded Newton iteration from
 * the guess p_guess, to round-off; the tension limit where the waves open a
 * cavity. For HLLC's strong-wave estimates. */
double mfm_tait_star_pressure(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR, double pR,
                              double uR, double p_guess);

/* Both wave mass fluxes at the exact star pressure (mfm_tait_star_pressure from p_guess):
 * HLLC's wave speeds for strong waves. */
void mfm_tait_strong_mass_fluxes(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR,
                                 double pR, double uR, double p_guess, double *mL, double *mR);

/* Exact star pressure and velocity; returns 0, 1 when the waves open a cavity (the star
 * region would be below the tension limit: *p_star is that limit, *u_star NaN), or 2 on
 * bad input or no convergence. */
int mfm_tait_riemann_exact(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR,
                           double pR, double uR, double *p_star, double *u_star);

/* Acoustic impedance rho c of a phase at pressure p, rho from the phase's own rho(p);
 * NaN below the tension limit. */
static inline double mfm_impedance(const struct eos_phase *e, double p)
{
    const double P = p - e->p0 + e->B;
    return sqrt(e->gamma * P * eos_density_from_pressure(e, p));
}

/* The same at a face pressure p near a particle's own pressure p_ref, where the impedance
 * is Z_ref. On the phase's isentrope Z ~ P^e, e = (gamma + 1)/(2 gamma), so with
 * d = zeta_ref (p - p_ref), zeta_ref = e / P_ref, the series in d is
 *     Z / Z_ref = 1 + d + c2 d^2 + O(d^3),   c2 = (e - 1)/(2 e) = (1 - gamma)/(2 (gamma + 1)),
 * whose cubic term is below 0.32 |d|^3 for gamma <= 12 (and vanishes for gamma = 1, where
 * Z = P/a is linear). It is used for |d| < MFM_LINEAR_IMPEDANCE (relative error < 3.2e-7),
 * the exact rho(p) beyond: this saves a root and a square root on nearly every face. */
#define MFM_LINEAR_IMPEDANCE 1e-2
/* The series of mfm_impedance_near alone, with *near = 0 where |d| is beyond its range
 * (branch-free, for MFM's batched flux pass). */
static inline double mfm_impedance_series(double p, double p_ref, double Z_ref, double zeta_ref, double c2,
                                          int *near)
{
    const double d = (p - p_ref) * zeta_ref;
    *near = fabs(d) < MFM_LINEAR_IMPEDANCE;
    return Z_ref * (1.0 + d * (1.0 + c2 * d));
}

static inline double mfm_impedance_near(const struct eos_phase *e, double p, double p_ref, double Z_ref,
                                        double zeta_ref, double c2)
{
    int near;
    const double Z = mfm_impedance_series(p, p_ref, Z_ref, zeta_ref, c2, &near);
    return near ? Z : mfm_impedance(e, p);
}

/* HLLC's contact speed and star pressure from the wave mass fluxes mL, mR (floored at the
 * higher tension limit `floor`: a cavity holds no tension; a NaN stays NaN). */
static inline double mfm_hllc_star(double pL, double uL, double pR, double uR, double mL, double mR, double floor,
                                   double *s_star)
{
    const double r = 1.0 / (mL + mR);
    *s_star = (pL - pR + mL * uL + mR * uR) * r;
    const double ps = (mR * pL + mL * pR + mL * mR * (uL - uR)) * r;
    return ps < floor ? floor : ps;
}

/* HLLC for the Tait EOS given the two sides' impedances: left state (pL, uL) of phase eL
 * with impedance ZL = rho_L c_L, right (pR, uR, ZR) of eR; normal velocities along the
 * normal from L to R. Returns the star pressure p* (floored at the higher tension limit:
 * a cavity holds no tension) and sets *s_star to the contact speed. NaN when a side is
 * below its tension limit or not finite: the caller's fallback. */
static inline double mfm_hllc_tait_z(const struct eos_phase *eL, double pL, double uL, double ZL,
                                     const struct eos_phase *eR, double pR, double uR, double ZR, double *s_star)
{
    /* shifted pressures P = rho c^2 / gamma; both must be positive */
    const double PL = pL - eL->p0 + eL->B, PR = pR - eR->p0 + eR->B;
    if (!(PL > 0.0 && PR > 0.0)) {
        *s_star = NAN;
        return NAN;
    }
    /* rho c^2 of each side */
    const double kL = eL->gamma * PL, kR = eR->gamma * PR;
    /* acoustic estimate of the star pressure */
    const double p_ac = (ZR * pL + ZL * pR + ZL * ZR * (uL - uR)) / (ZL + ZR);
    /* 1/c = Z / (rho c^2) of each side (one division for both) */
    const double kLR_inv = 1.0 / (kL * kR);
    const double cL_inv = ZL * kR * kLR_inv, cR_inv = ZR * kL * kLR_inv;
    /* wave mass fluxes m_K = rho_K |S_K - u_K|: series at p_ac for weak waves, exact beyond */
    const double dL = p_ac - pL, dR = p_ac - pR;
    double mL, mR;
    if (fabs(dL) < MFM_WEAK_WAVE * kL && fabs(dR) < MFM_WEAK_WAVE * kR) {
        mL = ZL + 0.25 * (eL->gamma + 1.0) * dL * cL_inv;
        mR = ZR + 0.25 * (eR->gamma + 1.0) * dR * cR_inv;
    } else {
        mfm_tait_strong_mass_fluxes(eL, pL, uL, eR, pR, uR, p_ac, &mL, &mR);
    }
    const double floor = mfm_max(mfm_tension_limit(eL), mfm_tension_limit(eR));
    return mfm_hllc_star(pL, uL, pR, uR, mL, mR, floor, s_star);
}

/* mfm_hllc_tait_z's weak-wave path alone, branch-free (for the batched flux pass): the
 * same p* wherever *ok = 1, which is where both sides are above their tension limits and
 * both waves are weak; elsewhere the caller takes mfm_hllc_tait_z. */
static inline double mfm_hllc_tait_weak(const struct eos_phase *eL, double pL, double uL, double ZL,
                                        const struct eos_phase *eR, double pR, double uR, double ZR, int *ok)
{
    const double PL = pL - eL->p0 + eL->B, PR = pR - eR->p0 + eR->B;
    const double kL = eL->gamma * PL, kR = eR->gamma * PR;
    const double p_ac = (ZR * pL + ZL * pR + ZL * ZR * (uL - uR)) / (ZL + ZR);
    const double kLR_inv = 1.0 / (kL * kR);
    const double cL_inv = ZL * kR * kLR_inv, cR_inv = ZR * kL * kLR_inv;
    const double dL = p_ac - pL, dR = p_ac - pR;
    *ok = (PL > 0.0) & (PR > 0.0) & (fabs(dL) < MFM_WEAK_WAVE * kL) & (fabs(dR) < MFM_WEAK_WAVE * kR);
    const double mL = ZL + 0.25 * (eL->gamma + 1.0) * dL * cL_inv;
    const double mR = ZR + 0.25 * (eR->gamma + 1.0) * dR * cR_inv;
    const double floor = mfm_max(mfm_tension_limit(eL), mfm_tension_limit(eR));
    double s_star;
    return mfm_hllc_star(pL, uL, pR, uR, mL, mR, floor, &s_star);
}

/* HLLC for the Tait EOS from the two states alone (each impedance from its own phase). */
static inline double mfm_hllc_tait(const struct eos_phase *eL, double pL, double uL, const struct eos_phase *eR,
                                   double pR, double uR, double *s_star)
{
    return mfm_hllc_tait_z(eL, pL, uL, mfm_impedance(eL, pL), eR, pR, uR, mfm_impedance(eR, pR), s_star);
}

#endif
