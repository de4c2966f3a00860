"""Square droplet (paper III-A): a square relaxes to a circle (2D), a cube to a sphere (3D).

The scene's parts: ic.py (the lattice and the square, `make`), metrics.py (analyse_square),
figures.py (Fig. 1); this module is its interface (flags, params, make_ic, analyse, main).

Metrics (metrics.analyse_square): pressure_jump (inside minus outside, 1.5 kernel
supports from the interface, mean over t >= 0.4), pressure_jump_laplace ((d-1) sigma / R, R the
drop's equal-area radius), pressure_jump_rel_error, pressure_jump_block_std,
max_spurious_speed (max |u| at the end), radius_spread (std/mean of the interface radius),
and their time series. Draws the run's half of Fig. 1 into run_dir/fig1_square_droplet.png.

Options read from the setup when present (benchmarks.spec.RunSpec carries them):
  sigma (default SIGMA) and surface_tension (default True; False builds without
  SURFACE_TENSION and leaves SurfaceTensionCoeff out of the parameter file).

Analysis: python -m analysis square_droplet RUN_DIR [--sigma 1] [--dims 2] [--t-eq 0.4]  (prints JSON)
"""

import argparse
import json
import os
import sys

from benchmarks.scenes.capillary import flags, surface_tension_on  # noqa: F401 - flags is the scene interface

from . import ic
from .ic import DEFAULT_N, make  # noqa: F401 - the scene interface
from .metrics import T_EQUILIBRIUM, analyse_square

DEFAULT_TMAX = 3.0
"""Default end time: the paper's equilibrium t = 0.4 plus a long window to average the jump
over. The box rings with sound (period L/a = 0.1, ~30 % of the jump) long after the square has
rounded, and with SPH the interior pressure also wanders by a few per cent over times of ~0.2
as the particles' ring structure inside the drop rearranges (N = 60: means of 0.2-long blocks
from -0.9 % to +4.4 %); the mean over [0.4, 3] is good to ~1 % (MFM's blocks stay within 1 %)."""

SIGMA = 1.0
"""Surface tension coefficient (force / length)."""
SOUND_SPEED = 20.0
"""Artificial sound speed a of both phases (length / time)."""
BACKGROUND_PRESSURE = 100.0
"""p0 of the Tait EOS (pressure)."""
DYNAMIC_VISCOSITY = 0.05
"""mu of both phases (mass / (length time))."""
SNAPSHOT_INTERVAL = 0.01
"""Time between snapshots."""
ANALYSIS_PARAMS = (("--sigma", "SurfaceTensionCoeff"),)
"""Options of `python -m analysis square_droplet` that default to the run's params.txt (option, tag)."""
ANALYSIS_DIMS_FROM_SNAPSHOT = True
"""Its --dims defaults to the snapshots' Spatial_Dimension."""


def sigma_of(setup):
    """Return the run's sigma (setup.sigma if set, else SIGMA)."""
    return float(getattr(setup, "sigma", None) or SIGMA)


def params(setup):
    """Parameter-file tags of the square droplet (gamma = 1, same EOS and mu in both phases)."""
    tags = {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": SNAPSHOT_INTERVAL,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": ic.box_size(setup.dims),
        "DesNumNgb": 0,
        "BackgroundPressure": BACKGROUND_PRESSURE,
        "PhaseReferenceDensity": [ic.RHO0, ic.RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED, SOUND_SPEED],
        "PhasePolytropicIndex": [1.0, 1.0],
        "PhaseDynamicViscosity": [DYNAMIC_VISCOSITY, DYNAMIC_VISCOSITY],
    }
    if surface_tension_on(setup):
        tags["SurfaceTensionCoeff"] = sigma_of(setup)
    return tags


def make_ic(setup):
    """The lattice with the central square (cube) of ic.make."""
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """The square-droplet metrics of metrics.analyse_square, and the run's Fig. 1 panel."""
    from .figures import fig1_square_droplet

    result = analyse_square(outdir, sigma_of(setup), setup.dims)
    label = setup.method.upper() + ("" if surface_tension_on(setup) else ", no surface tension")
    figure = os.path.join(setup.run_dir, "fig1_square_droplet.png")
    fig1_square_droplet([(label, outdir)], figure, dims=setup.dims)
    result["figure"] = figure
    result["sigma"] = sigma_of(setup)
    result["surface_tension"] = surface_tension_on(setup)
    return result


def compare_figures(runs, fig_dir):
    """Fig. 1 for every run of a comparison (runs: list of (label, outdir, metrics)); [(caption, path)]."""
    from .figures import fig1_square_droplet

    dims = 3 if any(m.get("dims") == 3 for _, _, m in runs) else 2
    path = fig1_square_droplet([(label, outdir) for label, outdir, _ in runs],
                               os.path.join(fig_dir, "fig1_square_droplet.png"), dims=dims)
    return [("Fig. 1: the square droplet at t = 0 and at the end, particles by phase", path)]



def main(argv=None):
    """Print the square-droplet metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis square_droplet",
                                     description="square droplet: Laplace jump, spurious speed, roundness")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--sigma", type=float, default=1.0, help="surface tension coefficient")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=2)
    parser.add_argument("--t-eq", type=float, default=T_EQUILIBRIUM, help="start of the equilibrium window")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(analyse_square(args.outdir, args.sigma, args.dims, t_eq=args.t_eq), indent=2))
    return 0
