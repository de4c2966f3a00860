"""Body-force-driven Poiseuille channel from rest between no-slip walls (2D, code units): the
velocity profile against the transient series solution (docs/walls.md)."""

from analysis import poiseuille as analysis
from benchmarks import timestep
from ics import poiseuille as ic

DEFAULT_N = ic.DEFAULT_N
"""Default particle rows across the channel."""
DEFAULT_TMAX = 8.0
"""Default end time: 0.8 L^2 / nu, where the slowest mode is down to exp(-pi^2 0.8) = 4e-4 (steady)."""
SOUND_SPEED = 10.0
"""Artificial sound speed a: Mach 0.01 at the centre-line speed (at a = 1 the resting lattice is unstable)."""
SPH_VISCOUS_STEP_FRACTION = 0.4
"""SPH's largest step as a fraction of the engine's viscous limit 0.125 h^2 / nu (h = 1.5 dx): the
channel at N = 64, whose acoustic step is 0.8 of that limit, is unstable within t = 0.5 (its
velocity grows to 5 times the steady one); at N = 32 (0.4) it is stable. MFM needs no such cap."""


def flags(setup):
    """Config.sh flags: viscosity, the body force and wall particles."""
    return ["VISCOSITY", "GRAVITY_UNIFORM", "BOX_BND_PARTICLES"]


def params(setup):
    """Parameter-file tags of the channel."""
    geom = ic.channel_geometry(setup.N, setup.hdx, setup.kernel)
    max_step = 0.01
    if setup.method == "sph":
        viscous = float(timestep.viscous((geom["dx"] * geom["dy"]) ** 0.5, ic.NU))
        max_step = min(max_step, SPH_VISCOUS_STEP_FRACTION * viscous)
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": 0.5,
        "CourantFac": 0.25,
        "MaxSizeTimestep": max_step,
        "MinSizeTimestep": 0.0,
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": 0.0,
        "PhaseReferenceDensity": [ic.RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED],
        "PhasePolytropicIndex": [1.0],
        "PhaseDynamicViscosity": [ic.NU * ic.RHO0],
        "GravityAcceleration_X": ic.body_force(),
        "GravityAcceleration_Y": 0.0,
        "GravityAcceleration_Z": 0.0,
    }


def make_ic(setup):
    """The channel of ics.poiseuille."""
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """profile_l2_error at the end (steady) and per snapshot, centre-line speed against g L^2/(8 nu)."""
    return analysis.analyse(outdir, ic.NU, ic.body_force())
