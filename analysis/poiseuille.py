"""Poiseuille channel: the fluid's velocity profile against the transient series solution.

Command line: python -m analysis poiseuille OUTDIR [--nu 0.1] [--g 0.08]  (prints JSON)

The wall surfaces are found in the first snapshot, half-way between the outermost fluid row and
the next wall row below and above it (docs/walls.md); y is measured from the lower one. The
metric profile_l2_error is the relative L2 error sqrt(sum (u - u_exact)^2 / sum u_exact^2) over
the fluid particles, per snapshot and at the last one (the steady state for the scene's TimeMax).
"""

import argparse
import json
import sys

import numpy as np

from ics.poiseuille import velocity

from .snapshot import list_snapshots, read_snapshot


def wall_surfaces(snap):
    """Return (y_lo, y_hi): the lower and upper wall surfaces of a snapshot's channel."""
    if "WallFlag" not in snap:
        raise ValueError("poiseuille: the snapshot has no WallFlag dataset (a build without BOX_BND_PARTICLES?)")
    y = snap["Coordinates"][:, 1]
    wall = snap["WallFlag"] != 0
    fy = y[~wall]
    lo, hi = fy.min(), fy.max()
    below, above = y[wall & (y < lo)], y[wall & (y > hi)]
    if len(below) == 0 or len(above) == 0:
        raise ValueError("poiseuille: no wall rows below and above the fluid")
    return 0.5 * (lo + below.max()), 0.5 * (hi + above.min())


def profile_error(snap, y_lo, width, g, nu):
    """Return the relative L2 error of the fluid's u_x against the series at the snapshot's time."""
    fluid = snap["WallFlag"] == 0
    y = snap["Coordinates"][fluid, 1] - y_lo
    u = snap["Velocities"][fluid, 0]
    exact = velocity(y, snap["time"], g=g, nu=nu, L=width)
    norm = np.sqrt((exact**2).sum())
    return float(np.sqrt(((u - exact) ** 2).sum()) / norm) if norm > 0 else float("nan")


def analyse(outdir, nu, g):
    """Return profile_l2_error (last snapshot), its history per snapshot time, and the channel."""
    snaps = [read_snapshot(path) for path in list_snapshots(outdir)]
    if len(snaps) < 2:
        raise ValueError(f"{outdir}: need at least 2 snapshots, found {len(snaps)}")
    y_lo, y_hi = wall_surfaces(snaps[0])
    width = y_hi - y_lo
    times = [s["time"] for s in snaps[1:]]
    errors = [profile_error(s, y_lo, width, g, nu) for s in snaps[1:]]
    last = snaps[-1]
    fluid = last["WallFlag"] == 0
    steady = g * width**2 / (8.0 * nu)
    return {
        "profile_l2_error": errors[-1],
        "profile_l2_error_times": times,
        "profile_l2_errors": errors,
        "centre_speed": float(last["Velocities"][fluid, 0].max()),
        "centre_speed_steady": steady,
        "max_cross_speed": float(np.abs(last["Velocities"][fluid, 1]).max()),
        "channel_width": width,
    }


def main(argv=None):
    """Print the Poiseuille metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis poiseuille")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--nu", type=float, default=0.1, help="kinematic viscosity mu / rho0")
    parser.add_argument("--g", type=float, default=0.08, help="body force along the channel")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(analyse(args.outdir, args.nu, args.g), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
