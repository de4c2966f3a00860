"""Hydrostatic tank: the fluid's pressure against the exact hydrostatic profile of the Tait EOS,
and the spurious speeds of each phase.

Command line: python -m analysis hydrostatic OUTDIR  (prints JSON)

pressure_profile_error is the RMS of p - p_exact(y) over the fluid particles of the last snapshot,
relative to the hydrostatic pressure difference p_exact(bottom) - p_exact(top); p_exact is
ics.hydrostatic.pressure (dp/dy = -rho(p) g per phase, p = p0 at the top, continuous at the
surface), y from the bottom wall surface found in the first snapshot. The spurious speeds are
the largest |u| of each phase in the last snapshot, also relative to sqrt(g depth).
"""

import argparse
import json
import sys

import numpy as np

from ics import hydrostatic as tank

from .snapshot import list_snapshots, read_snapshot


def bottom_surface(snap):
    """Return the bottom wall surface: half-way between the lowest fluid row and the wall row below it."""
    if "WallFlag" not in snap:
        raise ValueError("hydrostatic: the snapshot has no WallFlag dataset (a build without BOX_BND_PARTICLES?)")
    y = snap["Coordinates"][:, 1]
    wall = snap["WallFlag"] != 0
    lowest = y[~wall].min()
    return 0.5 * (lowest + y[wall & (y < lowest)].max())


def analyse(outdir):
    """Return pressure_profile_error (per phase too) and the largest speeds of liquid and gas."""
    paths = list_snapshots(outdir)
    if len(paths) < 2:
        raise ValueError(f"{outdir}: need at least 2 snapshots, found {len(paths)}")
    y0 = bottom_surface(read_snapshot(paths[0]))
    last = read_snapshot(paths[-1])
    fluid = last["WallFlag"] == 0
    h = last["Coordinates"][:, 1] - y0
    exact = tank.pressure(h)
    scale = float(tank.pressure(0.0) - tank.pressure(tank.FLUID_HEIGHT))
    err = last["Pressure"] - exact
    speed = np.sqrt((last["Velocities"] ** 2).sum(axis=1))
    free = np.sqrt(tank.GRAVITY * tank.LIQUID_DEPTH)
    out = {"pressure_profile_error": float(np.sqrt((err[fluid] ** 2).mean()) / scale), "time": last["time"],
           "pressure_difference": scale}
    for phase, name in ((0, "liquid"), (1, "gas")):
        sel = fluid & (last["CompositionType"] == phase)
        out[f"pressure_profile_error_{name}"] = float(np.sqrt((err[sel] ** 2).mean()) / scale)
        out[f"max_speed_{name}"] = float(speed[sel].max())
        out[f"max_speed_{name}_rel"] = float(speed[sel].max() / free)
    return out


def main(argv=None):
    """Print the hydrostatic-tank metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis hydrostatic")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(analyse(args.outdir), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
