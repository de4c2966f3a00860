"""Figures of the Kelvin-Helmholtz jet comparison, one function per figure (paper Figs. 4-6 and
the numbers behind them). Every function takes `runs`, a list of (label, outdir, metrics) with
metrics as analysis.kh_jet.analyse returns them (or a run's metrics.json), and a PNG path.

Command line: python -m analysis.kh_figures FIG_DIR LABEL=OUTDIR [LABEL=OUTDIR ...] [--dims 2] [--N 100]
(analyses each OUTDIR and draws every figure into FIG_DIR).
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ics.kh_jet import BOX_SIZE, LIQUID_PHASE, OUTPUT_TIMES  # noqa: E402

from .fragments import MIN_DISPLAY_SIZE, snapshot_fragments  # noqa: E402
from .snapshot import list_snapshots, read_snapshot  # noqa: E402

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


def _series_plot(runs, path, panels, title):
    """Draw one line per run in each panel; panels: list of (series key or callable, ylabel, log)."""
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.4), squeeze=False)
    for ax, (key, ylabel, log) in zip(axes[0], panels):
        for label, _, metrics in runs:
            t, y = key(metrics) if callable(key) else (metrics["series"]["time"], metrics["series"][key])
            ax.plot(np.asarray(t) * MS, y, "-o" if len(t) < 60 else "-", ms=3, lw=1.2, label=label)
        ax.set_xlabel("t (ms)")
        ax.set_ylabel(ylabel)
        if log:
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def fig_velocity_noise(runs, path):
    """The gas u_y noise about its kernel-smoothed field, and the RMS of u_y, against time."""
    return _series_plot(runs, path, [("uy_noise_gas", r"gas $u_y$ noise RMS (m/s)", False),
                                     ("uy_rms_gas", r"gas $u_y$ RMS (m/s)", False)],
                        "Small-scale velocity noise in the gas")


def fig_energy(runs, path):
    """Kinetic energy dissipated (conservation.txt, every step) and the gas's transverse kinetic energy."""
    def dissipated(m):
        return m["energy"]["times"], np.asarray(m["energy"]["dissipated_fraction"]) * 100.0

    return _series_plot(runs, path, [(dissipated, r"dissipated $(E_0 - E)/E_0$ (%)", False),
                                     ("ke_gas_transverse", r"gas $\sum \frac{1}{2} m (u_y^2 + u_z^2)$ (J; J/m in 2D)", False)],
                        "Kinetic energy dissipated, and the gas's transverse kinetic energy")


def fig_interface(runs, path):
    """Interface length (2D) or area (3D) against time, relative to the start."""
    def growth(m):
        s = m["series"]["interface"]
        return m["series"]["time"], np.asarray(s) / s[0]

    return _series_plot(runs, path, [(growth, "interface / initial", False)], "Interface length (2D) or area (3D)")


def fig_surface_wave(runs, path):
    """Amplitude of the dominant surface wave and of the seeded wavelengths against time."""
    def mode(wavelength):
        return lambda m: (m["series"]["time"], [w.get(wavelength, np.nan) * MM for w in m["series"]["wave_modes"]])

    return _series_plot(runs, path, [(lambda m: (m["series"]["time"], np.asarray(m["series"]["wave_amplitude"]) * MM),
                                      "dominant mode amplitude (mm)", True),
                                     (mode("4mm"), r"$\lambda = L$ amplitude (mm)", True),
                                     (mode("1mm"), r"$\lambda = L/4$ amplitude (mm)", True)],
                        "Surface waves of the jet (equivalent radius, Fourier modes along x)")


def budget_series(metrics, term):
    """(t, cumulative term / K0 in %) of a run's energy budget (analysis.energy_budget); t at interval ends."""
    budget = metrics.get("budget", {})
    intervals = budget.get("intervals", [])
    if not intervals:
        return [], []
    t = [intervals[0]["t_start"]] + [iv["t_end"] for iv in intervals]
    values = [iv[term] if not isinstance(term, tuple) else iv[term[0]][term[1]] for iv in intervals]
    return t, np.concatenate([[0.0], np.cumsum(values)]) / budget["kinetic_initial"] * 100.0


def fig_energy_budget(runs, path):
    """Cumulative kinetic energy lost, physical viscous dissipation (total and by region), and the
    numerical remainder, as fractions of the initial kinetic energy."""
    panels = [(lambda m: budget_series(m, "kinetic_lost"), r"kinetic energy lost (% of $K_0$)", False),
              (lambda m: budget_series(m, "viscous"), r"$\int 2\mu S{:}S\,dV dt$ (% of $K_0$)", False),
              (lambda m: budget_series(m, ("viscous_by_region", "liquid")), r"viscous, liquid bulk (% of $K_0$)", False),
              (lambda m: budget_series(m, "numerical"), r"numerical remainder (% of $K_0$)", False)]
    return _series_plot(runs, path, panels, "Energy budget: lost = viscous + elastic + surface + numerical "
                        "(cumulative over snapshot intervals)")


def fig_mode_growth(runs, path):
    """Amplitude of each seeded wavelength (k = 0, 1, 2) against time, log scale."""
    def mode(k):
        return lambda m: (m["series"]["time"],
                          np.asarray(m.get("growth", {}).get("mode_amplitudes", {}).get(str(k),
                                     [np.nan] * len(m["series"]["time"]))) * MM)

    panels = [(mode(k), rf"$\lambda_{k} = {2**k}L/4$ amplitude (mm)", True) for k in range(3)]
    return _series_plot(runs, path, panels, "Seeded interface modes (Fourier amplitude of the equivalent radius)")


def fig_fragments(runs, path):
    """Fragment count against time, and the size distribution at the last common time."""
    fig, axes = plt.subplots(1, 3, figsize=(13.0, 3.4))
    for label, _, m in runs:
        t = np.asarray(m["series"]["time"]) * MS
        axes[2].plot(t, np.asarray(m["series"]["largest_cluster_fraction"]) * 100.0, "-o", ms=3, lw=1.2, label=label)
        axes[0].plot(t, np.asarray(m["series"]["fragments"]) - 1, "-o", ms=3, lw=1.2, label=f"{label}, all")
        axes[0].plot(t, np.asarray(m["series"]["fragments_displayed"]) - 1, "--", lw=1.0,
                     label=f"{label}, >= {MIN_DISPLAY_SIZE} particles")
    axes[0].set_xlabel("t (ms)")
    axes[0].set_ylabel("clusters besides the largest")
    axes[0].grid(alpha=0.3)
    axes[0].legend(fontsize=6)
    width = 0.8 / max(len(runs), 1)
    for k, (label, _, m) in enumerate(runs):
        hist = m["series"]["fragment_size_histogram"][-1]
        sizes = np.asarray(m["series"]["fragment_sizes"][-1] if m["series"]["fragment_sizes"] else [])
        counts = np.asarray(hist, float)
        centres = np.arange(len(counts))
        axes[1].bar(centres + k * width, counts, width=width, label=f"{label} ({len(sizes)} >= {MIN_DISPLAY_SIZE})")
    axes[1].set_yscale("symlog", linthresh=1)
    axes[1].set_xlabel("cluster size bin k: [2^k, 2^(k+1)) particles")
    axes[1].set_ylabel("clusters at the end")
    axes[1].legend(fontsize=6)
    axes[2].set_xlabel("t (ms)")
    axes[2].set_ylabel("liquid in the largest cluster (%)")
    axes[2].grid(alpha=0.3)
    axes[2].legend(fontsize=6)
    fig.suptitle("Liquid fragments (friends-of-friends, link 1.5 dx)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def all_figures(runs, fig_dir):
    """Draw every figure for the runs' dimension into fig_dir; return [(caption, path)]."""
    os.makedirs(fig_dir, exist_ok=True)
    dims = runs[0][2].get("dims", 2)
    times = figure_times(runs)
    when = ", ".join(f"{t * MS:.3g}" for t in times)
    out = []
    if dims == 2:
        out.append((f"Liquid particles at t = {when} ms (cf. paper Fig. 4).",
                    fig4_fluid_distribution(runs, os.path.join(fig_dir, "fig4_fluid_distribution.png"), times)))
        out.append((f"u_y at t = {when} ms, one colour scale (cf. paper Fig. 5).",
                    fig5_velocity_y(runs, os.path.join(fig_dir, "fig5_velocity_y.png"), times)))
    else:
        out.append((f"3D liquid at t = {when} ms, clusters under {MIN_DISPLAY_SIZE} particles hidden (cf. paper Fig. 6).",
                    fig6_liquid_3d(runs, os.path.join(fig_dir, "fig6_liquid_3d.png"), times)))
    out.append(("Gas u_y noise: RMS of u_y minus its kernel-smoothed field (h = 2 dx), and RMS of u_y, over gas particles.",
                fig_velocity_noise(runs, os.path.join(fig_dir, "velocity_noise.png"))))
    out.append(("Kinetic energy dissipated (every step, conservation.txt) and transverse gas kinetic energy (snapshots).",
                fig_energy(runs, os.path.join(fig_dir, "energy.png"))))
    out.append(("Interface length (2D) or area (3D) relative to the start.",
                fig_interface(runs, os.path.join(fig_dir, "interface.png"))))
    out.append(("Amplitude of the dominant surface wave and of the seeded wavelengths L and L/4.",
                fig_surface_wave(runs, os.path.join(fig_dir, "surface_wave.png"))))
    out.append(("Fragments: count against time, cluster sizes at the end, and the share of the liquid in the largest cluster.",
                fig_fragments(runs, os.path.join(fig_dir, "fragments.png"))))
    if any(m.get("budget", {}).get("intervals") for _, _, m in runs):
        out.append(("Energy budget (analysis.energy_budget): kinetic energy lost, physical viscous dissipation "
                    "from the particles' strain rates (all, and the liquid away from the interface band), and the "
                    "numerical remainder; intervals whose dissipation rate changes by more than 1.5x between "
                    "snapshots are not resolved by the snapshot spacing.",
                    fig_energy_budget(runs, os.path.join(fig_dir, "energy_budget.png"))))
    if any("growth" in m for _, _, m in runs):
        out.append(("Seeded interface modes lambda_k = 2^k L/4 against time (growth rates fitted over k A <= 0.1 "
                    "are in the metrics as growth_rate_mode<k>).",
                    fig_mode_growth(runs, os.path.join(fig_dir, "mode_growth.png"))))
    return out


def main(argv=None):
    """Analyse each LABEL=OUTDIR and draw every figure into FIG_DIR."""
    from .kh_jet import analyse, lattice_of

    parser = argparse.ArgumentParser(prog="python -m analysis.kh_figures")
    parser.add_argument("fig_dir")
    parser.add_argument("runs", nargs="+", help="LABEL=OUTDIR")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=None, help="(default: from the snapshots)")
    parser.add_argument("--N", type=int, default=None, help="(default: from the snapshots)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    runs = []
    for item in args.runs:
        label, outdir = item.split("=", 1)
        dims, N = lattice_of(outdir, args.dims, args.N)
        metrics = analyse(outdir, dims, N)
        metrics["dims"] = dims
        runs.append((label, outdir, metrics))
    for caption, path in all_figures(runs, args.fig_dir):
        print(f"{path}: {caption}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
