"""The dam break's figures: front and wall height against the experiment, the water at T = 1, 2, 3
(benchmarks.scenes.dam_break)."""

import math
import os

import numpy as np

from .ic import PROBE_Y, WATER, A, FRONT_T, FRONT_T_MAX, FRONT_Z, HEIGHT_H, HEIGHT_TAU, HEIGHT_TAU_MAX, time_scale
from .metrics import series, tank_walls


def figure(runs, path):
    """Draw front Z(T) and wall height H(tau) of `runs` [(label, metrics)] against the experiment,
    and the wall probe's pressure, into path; return path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4))
    ax1.plot(FRONT_T, FRONT_Z, "ko", label="Martin & Moyce 1952")
    ax2.plot(HEIGHT_TAU, HEIGHT_H, "ko", label="Martin & Moyce 1952")
    for label, m in runs:
        s = m["series"]
        tau = np.array(s["T"]) / math.sqrt(2.0)
        line = ax1.plot(s["T"], s["Z"], "-", label=f"{label} (column presence)")[0]
        ax1.plot(s["T"], s["Z_max_x"], ":", color=line.get_color(), label=f"{label} (largest x)")
        ax2.plot(tau, s["H"], "-", color=line.get_color(), label=f"{label} (first column)")
        ax2.plot(tau, s["H_second_column"], "--", color=line.get_color(), label=f"{label} (second column)")
        if "P_probe" in s:
            ax3.plot(s["T"], s["P_probe"], "-", color=line.get_color(), label=label)
    ax1.axvline(FRONT_T_MAX, color="0.7", lw=0.8)
    ax2.axvline(HEIGHT_TAU_MAX, color="0.7", lw=0.8)
    ax1.set(xlabel=r"$T = t\sqrt{2g/a}$", ylabel=r"$Z = x_{front}/a$", title="surge front")
    ax2.set(xlabel=r"$\tau = t\sqrt{g/a}$", ylabel=r"$H = h_{wall}/2a$", title="column height at the wall",
            xlim=(0, max(4.0, max(float(np.max(m["series"]["T"])) / math.sqrt(2.0) for _, m in runs))))
    ax3.set(xlabel=r"$T = t\sqrt{2g/a}$", ylabel=r"$(p - p_0)/\rho_w g\,2a$",
            title=f"wall probe behind the column, {PROBE_Y:g} a up")
    ax3.legend(fontsize=7)
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def figure_particles(runs, path, T_show=(1.0, 2.0, 3.0)):
    """Draw the water and the air's speed at T_show for each run [(label, outdir)] into path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.snapshot import list_snapshots, read_snapshot

    fig, axes = plt.subplots(len(runs), len(T_show), figsize=(4 * len(T_show), 2.2 * len(runs) + 0.4),
                             squeeze=False)
    for row, (label, outdir) in enumerate(runs):
        paths = list_snapshots(outdir)
        times = []
        for p in paths:
            with __import__("h5py").File(p, "r") as f:
                times.append(float(f["Header"].attrs["Time"]) / time_scale())
        for col, T in enumerate(T_show):
            ax = axes[row][col]
            snap = read_snapshot(paths[int(np.argmin(np.abs(np.array(times) - T)))])
            x_lo, y_lo, _, _ = tank_walls(snap)
            pos, fluid = snap["Coordinates"], snap["WallFlag"] == 0
            water = fluid & (snap["CompositionType"] == WATER)
            ax.scatter((pos[water, 0] - x_lo) / A, (pos[water, 1] - y_lo) / A, s=1, c="tab:blue", lw=0)
            ax.plot(np.interp(T, FRONT_T, FRONT_Z, left=np.nan, right=np.nan), 0.0, "k^")
            ax.set(xlim=(0, 5), ylim=(0, 2.2), aspect="equal", title=f"{label}, T = {snap['time'] / time_scale():.2f}")
            ax.tick_params(labelsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def compare_figures(runs, fig_dir):
    """The comparison figures of `runs` [(label, outdir, metrics)]: the front and height against the
    experiment, and the water at T = 1, 2, 3. Returns [(caption, png path)]."""
    front = figure([(label, m) for label, _, m in runs], os.path.join(fig_dir, "dam_break_front_height.png"))
    shots = figure_particles([(label, outdir) for label, outdir, _ in runs],
                             os.path.join(fig_dir, "dam_break_water.png"))
    return [("Surge front Z(T) and column height at the wall H(tau) against Martin & Moyce (1952), n^2 = 2; "
             "pressure at the probe on the wall behind the column",
             front), ("The water at T = 1, 2, 3 (the triangle: the experiment's front)", shots)]
