"""The engine's time-step criterion, and the Tait EOS it needs, stated once for the Python side.

    acoustic      dt <= C h / (c + |u|)                    (src/timestep.h)
    viscous       dt <= 0.125 h^2 / nu
    acceleration  dt <= 0.25 sqrt(h / |a|)
    capillary     dt <= 0.25 sqrt(rhobar h^3 / (2 pi sigma)) (surface_tension/, Brackbill et al. 1992)
with C = CourantFac, h = 1.5 dx whatever the kernel size, dx = (m/rho)^(1/d) the particle spacing,
c = a (rho/rho0)^((gamma - 1)/2) the Tait sound speed and rhobar the mean reference density of the
two phases that meet. Every estimate in benchmarks/ (the presets' cost, the stability sweep's
floors and caps, the KH jet's MinSizeTimestep, the module-cost runs' length, the individual
time-step bound of timebins) computes its steps here; tests/test_timestep_criterion.py checks these
functions against the limits `mfmsph params.txt --dry-run` prints for the same IC and parameters.
"""

import math

import numpy as np

from analysis.normal_modes import tait_sound_speed  # noqa: F401 - the Tait sound speed of src/eos.h

H_OVER_DX = 1.5
"""h/dx of the step limits (src/timestep.h TIMESTEP_H_OVER_DX)."""
VISCOUS_FACTOR = 0.125
"""Factor of the viscous limit 0.125 h^2 / nu."""
ACCELERATION_FACTOR = 0.25
"""Factor of the acceleration limit 0.25 sqrt(h / |a|)."""
CAPILLARY_FACTOR = 0.25
"""Factor of the capillary limit (surface_tension/surften_params.h SURFTEN_DT_FACTOR)."""
LIMITS = ("acoustic", "viscous", "acceleration", "capillary")
"""The limits, in the order of the engine's dry-run report."""


def step_length(dx):
    """The length h = 1.5 dx the limits are written in."""
    return H_OVER_DX * dx


def acoustic(courant, dx, signal_speed):
    """Acoustic limit C h / (c + |u|) for spacing dx and signal speed c + |u|."""
    return courant * step_length(dx) / signal_speed


def viscous(dx, nu):
    """Viscous limit 0.125 h^2 / nu (infinite where nu <= 0)."""
    h, nu = step_length(np.asarray(dx, float)), np.asarray(nu, float)
    with np.errstate(divide="ignore"):
        return np.where(nu > 0, VISCOUS_FACTOR * h * h / np.where(nu > 0, nu, 1.0), np.inf)


def acceleration(dx, acc):
    """Acceleration limit 0.25 sqrt(h / |a|) (infinite where |a| = 0)."""
    h, acc = step_length(np.asarray(dx, float)), np.asarray(acc, float)
    return np.where(acc > 0, ACCELERATION_FACTOR * np.sqrt(h / np.where(acc > 0, acc, 1.0)), np.inf)


def capillary_coefficients(rho0, sigma):
    """Per phase a: CAPILLARY_FACTOR min_b sqrt(rhobar_ab / (2 pi sigma_ab)) (inf without an interface),
    so that the capillary limit is coefficient x h^(3/2). sigma: SurfaceTensionCoeff, one value for
    every pair or one per pair (a < b, in order), as the engine reads it."""
    rho0 = [float(r) for r in rho0]
    sigma = [float(s) for s in (sigma if isinstance(sigma, (list, tuple)) else [sigma])]
    n = len(rho0)
    pair, k = {}, 0
    for a in range(n):
        for b in range(a + 1, n):
            pair[(a, b)] = pair[(b, a)] = sigma[0] if len(sigma) == 1 else sigma[k]
            k += 1
    coeff = np.full(n, np.inf)
    for (a, b), s in pair.items():
        if s != 0.0:
            rhobar = 0.5 * (rho0[a] + rho0[b])
            coeff[a] = min(coeff[a], CAPILLARY_FACTOR * math.sqrt(rhobar / (2.0 * math.pi * s)))
    return coeff


def capillary(dx, coefficient):
    """Capillary limit coefficient x h^(3/2) (capillary_coefficients)."""
    h = step_length(np.asarray(dx, float))
    return np.asarray(coefficient, float) * h * np.sqrt(h)


def tait_density(p, rho0, a, gamma, p0):
    """Density at pressure p of the Tait EOS p = p0 + B ((rho/rho0)^gamma - 1), B = rho0 a^2 / gamma
    (src/eos.h); the scenes' ICs take their densities from here."""
    B = rho0 * a**2 / gamma
    return rho0 * (1.0 + (p - p0) / B) ** (1.0 / gamma)


def tait_column(p_top, depth, rho0, a, gamma, p0, g):
    """Pressure at `depth` (array) below a point of pressure p_top in a fluid at rest under gravity g,
    exact for the Tait EOS: with P = p - p0 + B, dP/dz = g rho0 (P / B)^(1/gamma) (gamma = 1: an
    exponential; else P^(1-1/gamma) grows linearly with depth)."""
    B = rho0 * a**2 / gamma
    P_top = p_top - p0 + B
    depth = np.asarray(depth, float)
    if gamma == 1.0:
        P = P_top * np.exp(g * rho0 * depth / B)
    else:
        e = 1.0 - 1.0 / gamma
        P = (P_top**e + e * g * rho0 * B ** (-1.0 / gamma) * depth) ** (1.0 / e)
    return P - B + p0


def _listed(params, tag):
    """A parameter's values as a float array (a single value as one entry)."""
    value = params[tag]
    return np.asarray(value if isinstance(value, (list, tuple)) else [value], float)


def particle_limits(params, dims, mass, rho, vel, phase, acc=None):
    """Return {limit: per-particle array} of the criterion for particles with masses, densities,
    velocities (N x 3), phases and accelerations (N x 3; None leaves the acceleration limit out),
    with the parameter file's tags `params` (tag -> value or list; CourantFac, PhaseReferenceDensity,
    PhaseSoundSpeed, PhasePolytropicIndex, and PhaseDynamicViscosity, SurfaceTensionCoeff when built in)."""
    phase = np.asarray(phase, int)
    rho0, a, gamma = (_listed(params, t) for t in ("PhaseReferenceDensity", "PhaseSoundSpeed", "PhasePolytropicIndex"))
    dx = (np.asarray(mass, float) / rho) ** (1.0 / dims)
    c = tait_sound_speed(rho, rho0[phase], a[phase], gamma[phase])
    speed = np.sqrt(np.sum(np.asarray(vel, float) ** 2, axis=1))
    limits = {"acoustic": acoustic(float(_listed(params, "CourantFac")[0]), dx, c + speed)}
    if "PhaseDynamicViscosity" in params:
        limits["viscous"] = viscous(dx, _listed(params, "PhaseDynamicViscosity")[phase] / rho0[phase])
    if acc is not None:
        limits["acceleration"] = acceleration(dx, np.sqrt(np.sum(np.asarray(acc, float) ** 2, axis=1)))
    if "SurfaceTensionCoeff" in params:
        limits["capillary"] = capillary(dx, capillary_coefficients(rho0, list(_listed(params, "SurfaceTensionCoeff")))[phase])
    return limits


def smallest(limits, max_step=math.inf):
    """Return (dt, which) of {limit: value or array}: the smallest limit, or MaxSizeTimestep."""
    dt, which = float(max_step), "MaxSizeTimestep"
    for name in LIMITS:
        if name in limits:
            value = float(np.min(limits[name]))
            if value < dt:
                dt, which = value, name
    return dt, which
