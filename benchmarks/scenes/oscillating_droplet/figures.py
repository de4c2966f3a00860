"""Figures of the oscillating drop, one function per figure (PNG files).

  fig2_period_vs_sigma(results, path)   paper Fig. 2: oscillation period against sigma for each
                                        method with Lamb's and the exact theory's curves, and the
                                        errors against both (runs that blew up marked, no period)
  fig_density_ratio(runs, path)         period and damping errors against the density ratio
  fig_oscillation(times, signal, path)  one run's semi-axis signal and its fit (diagnostic)
  fig_oscillation_compare(runs, path)   several runs' signals, time in Lamb periods

Command line: python -m benchmarks.scenes.oscillating_droplet.figures OUT.png SWEEP.json
(Fig. 2 from SWEEP.json as written by `python -m benchmarks sweep oscillating_droplet`).
"""

import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)
import numpy as np  # noqa: E402

from analysis.normal_modes import lamb_period  # noqa: E402


def fig2_period_vs_sigma(results, path, radius=0.2, rho_drop=1.0, rho_outer=0.001, dims=2, tolerance=0.03,
                         theory=None, unstable=None):
    """Draw paper Fig. 2 to `path`, with the errors below it.

    results: {method label: [(sigma, period, period_theory), ...]} (period_theory: the run's
    exact linear period, or None). Top: the periods on log axes as in the paper, Lamb's mode-2
    period with the nominal radius and both reference densities (solid), the paper's eq. (21),
    its rho_outer -> 0 limit (dashed), and theory(sigma), the exact linear period of the
    scene's drop (dotted), when given. Bottom: (T - T_theory) / T_theory in per cent against
    each run's exact period (filled markers) and against Lamb's (open), with the band
    +-tolerance shaded. unstable: {method label: [sigma, ...]} of runs that blew up, drawn as
    crosses on the zero line and left out of the curves."""
    fig, (ax, ax_err) = plt.subplots(2, 1, figsize=(5.5, 6.4), sharex=True, gridspec_kw={"height_ratios": (3, 2)})
    unstable = unstable or {}
    sig_all = [p[0] for pts in results.values() for p in pts] + [s for v in unstable.values() for s in v]
    s_grid = np.geomspace(0.8 * min(sig_all), 1.25 * max(sig_all), 60)
    ax.plot(s_grid, [lamb_period(s, radius, rho_drop, rho_outer, dims) for s in s_grid], "k-",
            label=r"Lamb, $\rho_d+\rho_o$")
    ax.plot(s_grid, [lamb_period(s, radius, rho_drop, 0.0, dims) for s in s_grid], "k--", lw=0.8,
            label=r"eq. (21), $\rho_o \to 0$")
    ax_err.axhspan(-100.0 * tolerance, 100.0 * tolerance, color="0.9", label=f"$\\pm${100 * tolerance:g} %")
    ax_err.axhline(0.0, color="k", lw=0.8)
    if theory is not None:
        exact = [theory(s) for s in s_grid]
        ax.plot(s_grid, exact, "k:", lw=1.2, label="exact linear theory")
        ax_err.plot(s_grid, [100.0 * (e / lamb_period(s, radius, rho_drop, rho_outer, dims) - 1.0)
                             for s, e in zip(s_grid, exact)], "k:", lw=1.0, label="exact theory vs Lamb")
    markers = iter(("o", "s", "^", "D", "v"))
    for label in sorted(set(results) | set(unstable)):
        pts = sorted(results.get(label, []))
        marker = next(markers)
        line = ax.plot([p[0] for p in pts], [p[1] for p in pts], marker, mfc="none", label=label)[0]
        colour = line.get_color()
        lamb_err = [100.0 * (p[1] / lamb_period(p[0], radius, rho_drop, rho_outer, dims) - 1.0) for p in pts]
        ax_err.plot([p[0] for p in pts], lamb_err, marker, mfc="none", lw=0.6, color=colour,
                    label=f"{label} vs Lamb")
        exact_pts = [p for p in pts if len(p) > 2 and p[2]]
        if exact_pts:
            ax_err.plot([p[0] for p in exact_pts], [100.0 * (p[1] / p[2] - 1.0) for p in exact_pts],
                        marker + "-", lw=0.8, color=colour, label=f"{label} vs exact")
        if unstable.get(label):
            ax_err.plot(unstable[label], [0.0] * len(unstable[label]), "x", ms=9, mew=2, color=colour,
                        label=f"{label} unstable (no period)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylabel("oscillation period T")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax_err.set_xlabel(r"surface tension $\sigma$")
    ax_err.set_ylabel(r"$T / T_{\rm ref} - 1$ (%)")
    ax_err.legend(fontsize=6, ncol=2)
    ax_err.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def fig_density_ratio(runs, path, period_tolerance=0.02, damping_tolerance=0.15):
    """Draw the period and damping errors against the exact theory over the density ratio.

    runs: sweep entries (method, density_ratio, sigma, period_rel_error, damping_rel_error,
    unstable, shape_amplitude); one line per (method, sigma, start). The bands are the issue's
    targets (+-2 % period, +-15 % damping); runs that blew up are crosses on the zero lines."""
    fig, (ax_p, ax_d) = plt.subplots(2, 1, figsize=(5.5, 6.0), sharex=True)
    ax_p.axhspan(-100 * period_tolerance, 100 * period_tolerance, color="0.9")
    ax_d.axhspan(-100 * damping_tolerance, 100 * damping_tolerance, color="0.9")
    groups = {}
    for run in runs:
        if run.get("density_ratio") is None or run.get("error"):
            continue
        start = f", shape {run['shape_amplitude']:g}" if run.get("shape_amplitude") else ""
        groups.setdefault(f"{run['method'].upper()} σ={run['sigma']:g}{start}", []).append(run)
    markers = iter(("o", "s", "^", "D", "v", "<", ">", "p"))
    for label, group in sorted(groups.items()):
        group = sorted(group, key=lambda r: r["density_ratio"])
        ok = [r for r in group if not r.get("unstable")]
        bad = [r["density_ratio"] for r in group if r.get("unstable")]
        marker = next(markers)
        line = ax_p.plot([r["density_ratio"] for r in ok], [100 * r["period_rel_error"] for r in ok], marker + "-",
                         mfc="none", label=label)[0]
        ax_d.plot([r["density_ratio"] for r in ok], [100 * r["damping_rel_error"] for r in ok], marker + "-",
                  mfc="none", color=line.get_color())
        if bad:
            for ax in (ax_p, ax_d):
                ax.plot(bad, [0.0] * len(bad), "x", ms=9, mew=2, color=line.get_color())
    for ax in (ax_p, ax_d):
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.grid(True, which="both", alpha=0.3)
    ax_p.set_ylabel("period vs exact theory (%)")
    ax_d.set_ylabel("damping vs exact theory (%)")
    ax_d.set_xlabel(r"density ratio $\rho_d / \rho_o$")
    ax_p.legend(fontsize=7)
    ax_p.set_title("crosses: unstable (no period); bands: the targets", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def sweep_fig2_inputs(runs):
    """Return (results, unstable) for fig2_period_vs_sigma from a sweep's run entries: runs that
    blew up (unstable true) go to `unstable`, failed or unrun ones (no period) nowhere."""
    results, unstable = {}, {}
    for run in runs:
        label = run["method"].upper()
        if run.get("unstable"):
            unstable.setdefault(label, []).append(run["sigma"])
        elif run.get("period") is not None:
            results.setdefault(label, []).append((run["sigma"], run["period"], run.get("period_theory")))
    return results, unstable


def fig_oscillation(times, signal, path, fit=None, title=None):
    """Draw one run's deformation signal (and the fitted damped cosine, if `fit` is given)."""
    fig, ax = plt.subplots(figsize=(6.0, 3.2))
    ax.plot(times, signal, "o", ms=3, mfc="none", label="semi-axis signal")
    if fit is not None:
        t = np.linspace(min(times), max(times), 500)
        w = 2.0 * np.pi / fit["period"]
        model = fit["offset"] + fit.get("drift", 0.0) * t + np.exp(-fit["damping"] * t) * (
            fit["cos"] * np.cos(w * t) + fit["sin"] * np.sin(w * t))
        ax.plot(t, model, "-", lw=0.8, label=f"fit, T = {fit['period']:.4g}")
    ax.set_xlabel("t")
    ax.set_ylabel(r"$\sqrt{\langle x^2 \rangle} - \sqrt{\langle y^2 \rangle}$")
    if title:
        ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def fig_oscillation_compare(runs, path):
    """Draw several runs' semi-axis signals (and fits) in one figure, time in Lamb periods.

    runs: list of (label, metrics) with the metrics of metrics.analyse_oscillating."""
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    for label, m in runs:
        unit = m.get("period_lamb", m["period_theory"])
        t = np.asarray(m["times"]) / unit
        text = "unstable" if m.get("unstable") else f"T/T_theory - 1 = {m['period_rel_error']:+.3f}"
        line, = ax.plot(t, np.asarray(m["axes_signal"]) * 1e3, "o", ms=2.5, mfc="none", label=f"{label}: {text}")
        fit = m.get("fit")
        if fit:
            tt = np.linspace(0.0, t.max(), 400) * unit
            w = 2.0 * np.pi / fit["period"]
            model = fit["offset"] + fit.get("drift", 0.0) * tt + np.exp(-fit["damping"] * tt) * (
                fit["cos"] * np.cos(w * tt) + fit["sin"] * np.sin(w * tt))
            ax.plot(tt / unit, 1e3 * model, "-", lw=0.8, color=line.get_color())
    ax.set_xlabel(r"$t / T_{Lamb}$")
    ax.set_ylabel(r"$\sqrt{\langle x^2 \rangle} - \sqrt{\langle y^2 \rangle}$ [$10^{-3}$]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def main(argv=None):
    """Command line: draw Fig. 2 from a sweep's JSON."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.scenes.oscillating_droplet.figures",
                                     description="paper Fig. 2: period against sigma from a sweep's JSON")
    parser.add_argument("output")
    parser.add_argument("sweep_json")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    with open(args.sweep_json) as f:
        sweep = json.load(f)
    results, unstable = sweep_fig2_inputs(sweep["runs"])
    fig2_period_vs_sigma(results, args.output, dims=sweep.get("dims", 2), unstable=unstable)
    print(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
