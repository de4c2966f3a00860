"""Particle figures of the Kelvin-Helmholtz jet comparison (paper Figs. 4-6), one function per
figure. Every function takes `runs`, a list of (label, outdir, metrics) with metrics as
metrics.measure returns them (or a run's metrics.json), and a PNG path."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis.fragments import MIN_DISPLAY_SIZE, snapshot_fragments  # noqa: E402
from analysis.snapshot import list_snapshots, read_snapshot  # noqa: E402

from .ic import BOX_SIZE, LIQUID_PHASE, OUTPUT_TIMES  # noqa: E402

PANEL_INCHES = 2.4
"""Side of one particle panel (inches)."""
MS = 1e3
"""Seconds to milliseconds."""
MM = 1e3
"""Metres to millimetres."""


FIGURE_TIMES = tuple(t for t in OUTPUT_TIMES if t != 1.0e-3)
"""The columns of the paper's Figs. 4 and 5: 0.3, 0.6 and 2.0 ms (1.0 ms is an output time of ours too)."""


def figure_times(runs, count=3):
    """Return the snapshot times to show: the paper's figure times every run reached, else the
    shortest run's snapshots nearest to `count` times evenly spread to its end."""
    ends = [metrics["series"]["time"] for _, _, metrics in runs]
    shared = [t for t in FIGURE_TIMES if all(np.min(np.abs(np.asarray(s) - t)) < 1e-3 * t + 1e-9 for s in ends)]
    if shared:
        return shared
    shortest = np.asarray(min(ends, key=lambda s: s[-1]))
    targets = [shortest[-1] * (k + 1) / count for k in range(count)]
    # the snapshot times themselves, so that captions say what the panels show
    return [float(shortest[int(np.argmin(np.abs(shortest - t)))]) for t in targets]


def snapshot_at(outdir, metrics, t):
    """Return the snapshot of a run nearest to time t."""
    times = np.asarray(metrics["series"]["time"])
    return read_snapshot(list_snapshots(outdir)[int(np.argmin(np.abs(times - t)))])


def _marker_size(n_side, panel_inches=PANEL_INCHES):
    """Return a scatter marker area (points^2) that tiles a panel with n_side particles across
    (1.6 times the lattice cell, so that particles that have moved apart still cover it)."""
    return 1.6 * (panel_inches * 72.0 / n_side) ** 2


def _panel_grid(runs, times, dims3=False):
    """Return (fig, axes[run][time]) for a grid of particle panels."""
    kw = {"subplot_kw": {"projection": "3d"}} if dims3 else {}
    fig, axes = plt.subplots(len(runs), len(times), figsize=(PANEL_INCHES * len(times) + 0.8,
                                                              PANEL_INCHES * len(runs) + 0.4),
                             squeeze=False, **kw)
    return fig, axes


def _label_panel(ax, label, t, row, col):
    """Put the run label on the first column and the time on the first row."""
    if row == 0:
        ax.set_title(f"t = {t * MS:.3g} ms", fontsize=9)
    if col == 0 and hasattr(ax, "set_ylabel"):
        ax.set_ylabel(f"{label}\ny (mm)", fontsize=8)


def _square_panel(ax, row=0, col=0, rows=1):
    """Set a 2D panel to the box in mm, equal aspect; mm ticks and axis labels on the bottom row
    and the first column only."""
    ax.set_xlim(0, BOX_SIZE * MM)
    ax.set_ylim(0, BOX_SIZE * MM)
    ax.set_aspect("equal")
    ticks = np.linspace(0, BOX_SIZE * MM, 5)
    ax.set_xticks(ticks)
    ax.set_yticks(ticks)
    ax.tick_params(labelsize=7, labelbottom=row == rows - 1, labelleft=col == 0)
    if row == rows - 1:
        ax.set_xlabel("x (mm)", fontsize=8)


def fig4_fluid_distribution(runs, path, times=None):
    """Fig. 4: the liquid particles (2D), one panel per run (rows) and time (columns)."""
    times = figure_times(runs) if times is None else times
    fig, axes = _panel_grid(runs, times)
    for row, (label, outdir, metrics) in enumerate(runs):
        n_side = int(round(np.sqrt(len(read_snapshot(list_snapshots(outdir)[0])["Masses"]))))
        for col, t in enumerate(times):
            snap = snapshot_at(outdir, metrics, t)
            ax = axes[row][col]
            liquid = snap["CompositionType"] == LIQUID_PHASE
            x = snap["Coordinates"][liquid] * MM
            ax.scatter(x[:, 0], x[:, 1], s=_marker_size(n_side), c="#1f4e9c", marker="s", linewidths=0)
            _square_panel(ax, row, col, len(runs))
            _label_panel(ax, label, snap["time"], row, col)
    fig.suptitle("Liquid distribution (cf. paper Fig. 4)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def uy_limit(runs, times, percentile=99.0):
    """Return a common colour limit for u_y: the percentile of |u_y| over every panel (m/s)."""
    values = []
    for _, outdir, metrics in runs:
        for t in times:
            values.append(np.abs(snapshot_at(outdir, metrics, t)["Velocities"][:, 1]))
    return float(np.percentile(np.concatenate(values), percentile)) or 1.0


def fig5_velocity_y(runs, path, times=None):
    """Fig. 5: u_y of every particle (2D), one colour scale for all panels."""
    times = figure_times(runs) if times is None else times
    vmax = uy_limit(runs, times)
    fig, axes = _panel_grid(runs, times)
    image = None
    for row, (label, outdir, metrics) in enumerate(runs):
        for col, t in enumerate(times):
            snap = snapshot_at(outdir, metrics, t)
            n_side = int(round(np.sqrt(len(snap["Masses"]))))
            x = snap["Coordinates"] * MM
            ax = axes[row][col]
            image = ax.scatter(x[:, 0], x[:, 1], c=snap["Velocities"][:, 1], s=_marker_size(n_side), marker="s",
                               linewidths=0, cmap="RdBu_r", vmin=-vmax, vmax=vmax)
            _square_panel(ax, row, col, len(runs))
            _label_panel(ax, label, snap["time"], row, col)
    fig.tight_layout(rect=(0, 0, 0.88, 0.96))
    cax = fig.add_axes((0.89, 0.15, 0.015, 0.7))
    fig.colorbar(image, cax=cax, label=r"$u_y$ (m/s)", extend="both")
    fig.suptitle(f"Transverse velocity u_y (cf. paper Fig. 5); colour scale clipped at the 99th percentile of "
                 f"|u_y|, {vmax:.3g} m/s", fontsize=9)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def fig6_liquid_3d(runs, path, times=None, min_size=MIN_DISPLAY_SIZE):
    """Fig. 6: the 3D liquid, clusters of fewer than min_size particles left out, coloured by
    the distance from the jet axis."""
    times = figure_times(runs) if times is None else times
    fig, axes = _panel_grid(runs, times, dims3=True)
    for row, (label, outdir, metrics) in enumerate(runs):
        for col, t in enumerate(times):
            snap = snapshot_at(outdir, metrics, t)
            labels, _ = snapshot_fragments(snap, 3, LIQUID_PHASE)
            liquid = np.flatnonzero(snap["CompositionType"] == LIQUID_PHASE)
            sizes = np.bincount(labels)
            shown = liquid[sizes[labels] >= min_size]
            x = snap["Coordinates"][shown] * MM
            r = np.hypot(x[:, 1] - 0.5 * BOX_SIZE * MM, x[:, 2] - 0.5 * BOX_SIZE * MM)
            ax = axes[row][col]
            ax.scatter(x[:, 0], x[:, 1], x[:, 2], c=r, cmap="viridis", s=1.0, linewidths=0)
            for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
                setter(0, BOX_SIZE * MM)
            ax.view_init(elev=20, azim=-60)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_zticks([])
            ax.set_title((f"t = {snap['time'] * MS:.3g} ms\n" if row == 0 else "") + label, fontsize=7)
    fig.suptitle(f"3D liquid, clusters under {min_size} particles hidden (cf. paper Fig. 6)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
