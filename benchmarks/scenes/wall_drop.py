"""A drop resting on a wall at the neutral (90 degree) contact angle (2D, code units): the contact
angle measured from the particles, the Laplace jump and the spurious speeds (docs/walls.md)."""

from analysis import wall_drop as analysis
from ics import wall_drop as ic

DEFAULT_N = ic.DEFAULT_N
"""Default particle rows across the channel."""
DEFAULT_TMAX = 2.0
"""Default end time: 12 capillary times sqrt(rho R^3 / sigma)."""
SIGMA = 1.0
"""Surface tension coefficient (force / length in 2D)."""
DYNAMIC_VISCOSITY = 0.05
"""mu of both phases: the Ohnesorge number mu / sqrt(rho sigma R) = 0.09 damps the drop's oscillation."""
SOUND_SPEED = 10.0
"""Sound speed of both phases: the Laplace jump sigma / R is 3 % of rho a^2."""


def flags(setup):
    """Config.sh flags: viscosity, surface tension and wall particles."""
    return ["VISCOSITY", "SURFACE_TENSION", "BOX_BND_PARTICLES"]


def params(setup):
    """Parameter-file tags of the drop on the wall."""
    geom = ic.geometry(setup.N, setup.hdx, setup.kernel)
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": setup.tmax / 20.0,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": 0.0,
        "PhaseReferenceDensity": [ic.RHO0, ic.RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED, SOUND_SPEED],
        "PhasePolytropicIndex": [1.0, 1.0],
        "PhaseDynamicViscosity": [DYNAMIC_VISCOSITY, DYNAMIC_VISCOSITY],
        "SurfaceTensionCoeff": SIGMA,
    }


def make_ic(setup):
    """The half-disc drop of ics.wall_drop."""
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """contact_angle and its error from 90 degrees, the Laplace jump's relative error, max_speed."""
    result = analysis.analyse(outdir, SIGMA, DYNAMIC_VISCOSITY)
    return {k: v for k, v in result.items() if not isinstance(v, list)}
