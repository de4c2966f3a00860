"""Hydrostatic tank: liquid under gas at rest in a closed tank with gravity (2D, code units): the
pressure profile against the exact one of the Tait EOS, and the spurious speeds (docs/walls.md)."""

from analysis import hydrostatic as analysis
from ics import hydrostatic as ic

DEFAULT_N = ic.DEFAULT_N
"""Default particle rows from the bottom to the top wall."""
DEFAULT_TMAX = 5.0
"""Default end time: 50 sound crossings of the tank, 7 free-fall times sqrt(depth / g)."""
DYNAMIC_VISCOSITY = (0.01, 0.001)
"""mu of liquid and gas: the same kinematic viscosity 0.01 in both."""


def flags(setup):
    """Config.sh flags: viscosity, the body force and wall particles."""
    return ["VISCOSITY", "GRAVITY_UNIFORM", "BOX_BND_PARTICLES"]


def params(setup):
    """Parameter-file tags of the tank."""
    geom = ic.tank_geometry(setup.N, setup.hdx, setup.kernel)[2]
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": setup.tmax / 10.0,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": ic.P0,
        "PhaseReferenceDensity": list(ic.RHO),
        "PhaseSoundSpeed": list(ic.SOUND_SPEED),
        "PhasePolytropicIndex": list(ic.GAMMA),
        "PhaseDynamicViscosity": list(DYNAMIC_VISCOSITY),
        "GravityAcceleration_X": 0.0,
        "GravityAcceleration_Y": -ic.GRAVITY,
        "GravityAcceleration_Z": 0.0,
    }


def make_ic(setup):
    """The tank of ics.hydrostatic."""
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """pressure_profile_error (all, liquid, gas) and the largest speed of each phase."""
    return analysis.analyse(outdir)
