"""Sound-wave error against the linear right-moving solution.

Command line: python -m analysis sound_wave OUTDIR [--a 1] [--delta 1e-4]  (prints JSON)
"""

import argparse
import json
import sys

import numpy as np

from .snapshot import list_snapshots, read_snapshot


def l1_error(snap, a, delta):
    """Return the relative L1 error of the velocity (dimensionless).

    mean over particles of |u_x - a delta sin(k (x - a t))|, divided by a delta,
    with k = 2 pi / BoxSize and t the snapshot time.
    """
    k = 2.0 * np.pi / snap["box_size"]
    x = snap["Coordinates"][:, 0]
    exact = a * delta * np.sin(k * (x - a * snap["time"]))
    return float(np.mean(np.abs(snap["Velocities"][:, 0] - exact)) / (a * delta))


def analyse(outdir, a, delta):
    """Return {"l1_error", "time"} at the final snapshot of OutputDir `outdir`."""
    paths = list_snapshots(outdir)
    if not paths:
        raise ValueError(f"{outdir}: no snapshots")
    snap = read_snapshot(paths[-1])
    return {"l1_error": l1_error(snap, a, delta), "time": snap["time"]}


def main(argv=None):
    """Print the sound-wave L1 error of OUTDIR's last snapshot as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis sound_wave")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--a", type=float, default=1.0, help="sound speed")
    parser.add_argument("--delta", type=float, default=1e-4, help="relative amplitude")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(analyse(args.outdir, args.a, args.delta), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
