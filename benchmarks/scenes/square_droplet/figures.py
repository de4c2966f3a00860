"""Figures of the square droplet (PNG files): paper Fig. 1, particles coloured by phase at t = 0
and at the end, one row per run.

Command line: python -m benchmarks.scenes.square_droplet.figures OUT.png LABEL:OUTDIR [LABEL:OUTDIR ...] [--dims 2]
"""

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)
import numpy as np  # noqa: E402

from analysis.interface import DROP_PHASE  # noqa: E402
from analysis.snapshot import list_snapshots, read_snapshot  # noqa: E402

PHASE_COLOURS = ("tab:blue", "lightgrey")
"""Colour of the drop phase and of the fluid around it."""


def _plane(snap, dims):
    """Return (x, y, phase) of the particles in the plane z = centre (3D: a one-spacing slab)."""
    pos = snap["Coordinates"]
    phase = snap["CompositionType"]
    if dims == 2:
        return pos[:, 0], pos[:, 1], phase
    dx = float(np.mean(snap["Masses"] / snap["Density"])) ** (1.0 / 3.0)
    zc = np.mean(pos[phase == DROP_PHASE, 2])
    sel = np.abs(pos[:, 2] - zc) < 0.5 * dx
    return pos[sel, 0], pos[sel, 1], phase[sel]


def fig1_square_droplet(panels, path, dims=2, zoom=0.45):
    """Draw paper Fig. 1 to `path`.

    panels: list of (label, outdir); for each, the first snapshot and the last one are shown
    side by side. zoom: half-width of the window about the box centre, as a fraction of BoxSize
    (0.5 shows the whole box)."""
    fig, axes = plt.subplots(len(panels), 2, figsize=(7.0, 3.4 * len(panels)), squeeze=False)
    for row, (label, outdir) in enumerate(panels):
        paths = list_snapshots(outdir)
        for col, snap_path in enumerate((paths[0], paths[-1])):
            snap = read_snapshot(snap_path)
            x, y, phase = _plane(snap, dims)
            ax = axes[row, col]
            box = snap["box_size"]
            size = max(2.0, 4.0e4 / max(len(x), 1) * (2 * zoom) ** 2)
            for ph, colour in ((1, PHASE_COLOURS[1]), (DROP_PHASE, PHASE_COLOURS[0])):
                sel = phase == ph if ph == DROP_PHASE else phase != DROP_PHASE
                ax.scatter(x[sel], y[sel], s=size, c=colour, linewidths=0)
            lo, hi = box * (0.5 - zoom), box * (0.5 + zoom)
            ax.set_xlim(lo, hi)
            ax.set_ylim(lo, hi)
            ax.set_aspect("equal")
            ax.set_title(f"{label}, t = {snap['time']:.3g}", fontsize=10)
            ax.set_xlabel("x")
            ax.set_ylabel("y")
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def main(argv=None):
    """Command line: draw Fig. 1 from run OutputDirs."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.scenes.square_droplet.figures",
                                     description="paper Fig. 1: the square droplet at t = 0 and at the end")
    parser.add_argument("output")
    parser.add_argument("runs", nargs="+", help="LABEL:OUTDIR")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=2)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    fig1_square_droplet([tuple(item.split(":", 1)) for item in args.runs], args.output, dims=args.dims)
    print(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
