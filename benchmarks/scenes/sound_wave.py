"""Linear sound wave: L1 velocity error after one period (code units)."""

from analysis import sound_wave as analysis
from ics import sound_wave as ic

DEFAULT_N = ic.DEFAULT_N
"""Default particles per side."""
DEFAULT_TMAX = ic.BOX_SIZE / ic.SOUND_SPEED
"""Default end time: one period L / a."""


def flags(setup):
    """Config.sh flags: none beyond the defaults (inviscid)."""
    return []


def params(setup):
    """Parameter-file tags of the sound wave (gamma = 1, so c = a at every density)."""
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": 0.25,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": ic.BOX_SIZE,
        "DesNumNgb": 0,
        "BackgroundPressure": 1.0,
        "PhaseReferenceDensity": [ic.RHO0],
        "PhaseSoundSpeed": [ic.SOUND_SPEED],
        "PhasePolytropicIndex": [1.0],
    }


def make_ic(setup):
    """The displaced lattice of ics.sound_wave."""
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """l1_error: relative L1 error of u_x at the last snapshot (dimensionless)."""
    result = analysis.analyse(outdir, ic.SOUND_SPEED, ic.DELTA)
    return {"l1_error": result["l1_error"]}
