"""Figures of the Kelvin-Helmholtz jet comparison, one function per figure: the particle figures
of paper Figs. 4-6 (snapshot_figures.py) and the time series behind them. Every function takes
`runs`, a list of (label, outdir, metrics) with metrics as metrics.measure returns them (or a
run's metrics.json), and a PNG path.

Command line: python -m benchmarks.scenes.kh_jet.figures FIG_DIR LABEL=OUTDIR [LABEL=OUTDIR ...] [--dims 2] [--N 100]
(analyses each OUTDIR and draws every figure into FIG_DIR).
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from analysis.fragments import MIN_DISPLAY_SIZE  # noqa: E402

from .snapshot_figures import (MM, MS, fig4_fluid_distribution, fig5_velocity_y, fig6_liquid_3d,  # noqa: E402
                               figure_times)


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
    from .metrics import lattice_of, measure

    parser = argparse.ArgumentParser(prog="python -m benchmarks.scenes.kh_jet.figures")
    parser.add_argument("fig_dir")
    parser.add_argument("runs", nargs="+", help="LABEL=OUTDIR")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=None, help="(default: from the snapshots)")
    parser.add_argument("--N", type=int, default=None, help="(default: from the snapshots)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    runs = []
    for item in args.runs:
        label, outdir = item.split("=", 1)
        dims, N = lattice_of(outdir, args.dims, args.N)
        metrics = measure(outdir, dims, N)
        metrics["dims"] = dims
        runs.append((label, outdir, metrics))
    for caption, path in all_figures(runs, args.fig_dir):
        print(f"{path}: {caption}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
