"""Viscous shear wave: decay rate of u_x = U sin(k y) against nu k**2 (code units)."""

from analysis import shear_wave as analysis
from ics import shear_wave as ic

DEFAULT_N = ic.DEFAULT_N
"""Default particles per side."""
DEFAULT_TMAX = 1.0
"""Default end time; the wave decays by exp(-nu k**2) ~ 0.67 by then."""

SOUND_SPEED = 10.0
"""Artificial sound speed a (length/time): Mach number U/a = 1e-4."""
DYNAMIC_VISCOSITY = 0.01
"""mu (mass / (length time)); nu = mu / rho0 = 0.01."""


def flags(setup):
    """Config.sh flags: physical viscosity."""
    return ["VISCOSITY"]


def params(setup):
    """Parameter-file tags of the shear wave."""
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": 0.05,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": ic.BOX_SIZE,
        "DesNumNgb": 0,
        # p0 = 0: with p0 > 0 a lattice under SPH's (p_i + p_j) force has a shear
        # stiffness that swamps the viscous decay (decay rate -0.43 at p0 = 10)
        "BackgroundPressure": 0.0,
        "PhaseReferenceDensity": [ic.RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED],
        "PhasePolytropicIndex": [1.0],
        "PhaseDynamicViscosity": [DYNAMIC_VISCOSITY],
    }


def make_ic(setup):
    """The shear-wave lattice of ics.shear_wave."""
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """decay_rate, decay_rate_theory, decay_rate_rel_error (rates in 1/time)."""
    result = analysis.analyse(outdir, DYNAMIC_VISCOSITY, ic.RHO0)
    keys = ("decay_rate", "decay_rate_theory", "decay_rate_rel_error")
    return {key: result[key] for key in keys}
