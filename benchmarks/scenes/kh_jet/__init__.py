"""Kelvin-Helmholtz liquid jet (paper IV): a liquid sheet (2D) or jet (3D) in fast gas, SI units.

The scene's parts: ic.py (the jet, eqs. (22)-(27), `make`), metrics.py (the metrics below),
growth.py (the seeded modes), tables.py and figures.py / snapshot_figures.py (the comparison's
tables and figures); this module is its interface (flags, params, make_ic, analyse, main).

Metrics (metrics.measure): per snapshot the gas u_y noise about its kernel-smoothed field,
the gas kinetic energy, the kinetic energy dissipated (also per step from
conservation.txt), the interface length (2D) or area (3D), the amplitude and wavelength
of the dominant surface wave, and the liquid fragments (friends-of-friends); scalars at
each of the paper's output times that the run reaches, and the final time.

Options read from the setup when present (benchmarks.spec.RunSpec carries them):
  surface_tension (default True; False builds without SURFACE_TENSION, for developing
  while the module does not build), perturbation_3d ("printed" (default) or "arc", see
  ic.py), snapshot_interval (s; default SNAPSHOT_INTERVAL, or tmax/8 when shorter).
"""

import argparse
import json
import sys

import numpy as np

from benchmarks import timestep
from benchmarks.scenes.capillary import flags, surface_tension_on  # noqa: F401 - flags is the scene interface

from . import ic
from .ic import DEFAULT_N, make  # noqa: F401 - the scene interface
from .metrics import lattice_of, measure
from .tables import compare_tables  # noqa: F401 - the scene interface: the comparison's tables

DEFAULT_TMAX = 0.6e-3
"""Default end time (s): the paper's second output time."""
COURANT = 0.25
"""Acoustic Courant factor C of the engine's criterion (benchmarks.timestep)."""
SNAPSHOT_INTERVAL = 0.05e-3
"""Time between snapshots (s): every paper output time (0.3, 0.6, 1.0, 2.0 ms) is a multiple."""
SNAPSHOTS_SHORT_RUN = 8
"""Snapshots over a run shorter than a few SNAPSHOT_INTERVALs."""
MIN_STEP_FRACTION = 1e-2
"""MinSizeTimestep as a fraction of the initial acoustic step: a run whose step collapses stops."""


def snapshot_interval(setup):
    """Return the run's TimeBetSnapshot (s)."""
    chosen = getattr(setup, "snapshot_interval", None)
    if chosen:
        return float(chosen)
    if setup.tmax >= 3 * SNAPSHOT_INTERVAL:
        return SNAPSHOT_INTERVAL
    return setup.tmax / SNAPSHOTS_SHORT_RUN


def acoustic_step(N, dims):
    """Return the engine's initial acoustic limit on the IC lattice (s), an underestimate: the
    fastest signal a + U_gas/2 + 3 A bounds every phase's sound speed plus its IC speed."""
    speed = max(a + ic.U_GAS * 0.5 + ic.AMPLITUDE * 3 for a in ic.SOUND_SPEED)
    return timestep.acoustic(COURANT, ic.BOX_SIZE / N, speed)


def params(setup):
    """Parameter-file tags of the jet (paper IV-A constants)."""
    tags = {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": snapshot_interval(setup),
        "CourantFac": COURANT,
        "MaxSizeTimestep": 1e-6,
        "MinSizeTimestep": MIN_STEP_FRACTION * acoustic_step(setup.N, setup.dims),
        "BoxSize": ic.BOX_SIZE,
        "DesNumNgb": 0,
        "BackgroundPressure": ic.BACKGROUND_PRESSURE,
        "PhaseReferenceDensity": list(ic.DENSITY),
        "PhaseSoundSpeed": list(ic.SOUND_SPEED),
        "PhasePolytropicIndex": list(ic.POLYTROPIC_INDEX),
        "PhaseDynamicViscosity": list(ic.VISCOSITY),
    }
    if surface_tension_on(setup):
        tags["SurfaceTensionCoeff"] = ic.SIGMA
    return tags


def make_ic(setup):
    """The lattice jet of ic.make (sigma 0 without surface tension: no Laplace pressure)."""
    sigma = ic.SIGMA if surface_tension_on(setup) else 0.0
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel, sigma=sigma,
                   perturbation_3d_reading=getattr(setup, "perturbation_3d", "printed"))


def analyse(outdir, setup):
    """The kh_jet metrics of metrics.measure."""
    result = measure(outdir, setup.dims, setup.N)
    result["surface_tension"] = surface_tension_on(setup)
    if setup.dims == 3:
        result["perturbation_3d"] = getattr(setup, "perturbation_3d", "printed")
    return result


def compare_figures(runs, fig_dir):
    """Draw the comparison figures (figures.py) of `runs` into fig_dir.

    runs: list of (label, outdir, metrics) with metrics as analyse returned them.
    Returns a list of (caption, png path)."""
    from .figures import all_figures

    return all_figures(runs, fig_dir)


def estimated_steps(N, dims, tmax):
    """Return the number of steps the shared time-step criterion takes to tmax (acoustic limit)."""
    return int(np.ceil(tmax / acoustic_step(N, dims)))


def main(argv=None):
    """Print the kh_jet metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis kh_jet")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5 and conservation.txt")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=None, help="(default: from the snapshot)")
    parser.add_argument("--N", type=int, default=None, help="particles per side of the IC lattice (default: "
                        "the snapshot's particle count ** (1/dims))")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    dims, N = lattice_of(args.outdir, args.dims, args.N)
    print(json.dumps(measure(args.outdir, dims, N), indent=2))
    return 0
