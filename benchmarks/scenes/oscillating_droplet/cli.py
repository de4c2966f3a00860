"""The oscillating drop's analysis command line (prints JSON):

  python -m analysis oscillating_droplet RUN_DIR [--sigma 1] [--dims 2] [--radius 0.2]
        [--rho-drop 1] [--rho-outer 0.001] [--params PARAMS_TXT]
        (with --params: against the exact linear theory of analysis.normal_modes, else Lamb's)
  python -m analysis oscillating_droplet windows METRICS_JSON [--windows 0.25-2.5,0.25-5,...]
        (refits a finished oscillating-drop run's semi-axis signal over windows in Lamb periods,
        period_lamb's where the metrics have it; errors against its period_theory)
"""

import argparse
import json
import sys

from analysis.damped_fit import fit_windows
from analysis.params import read_params

from .metrics import analyse_oscillating, drop_theory


def parse_windows(text):
    """Return [(start, end), ...] from 'a-b,c-d' (Lamb periods)."""
    windows = []
    for item in text.split(","):
        parts = item.strip().split("-")
        try:
            if len(parts) != 2:
                raise ValueError
            windows.append((float(parts[0]), float(parts[1])))
        except ValueError:
            raise ValueError(f"--windows: '{item}' is not START-END in Lamb periods (e.g. 0.25-2.5)") from None
    return windows


def main(argv=None):
    """Print the oscillating drop's metrics of OUTDIR as JSON, or (`windows METRICS_JSON`) refit a
    finished run's series over windows."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["windows"]:
        win = argparse.ArgumentParser(prog="python -m analysis oscillating_droplet windows",
                                      description="refit a finished oscillating-drop run over windows; "
                                                  "prints a Markdown table and the rows as JSON")
        win.add_argument("metrics", help="the run's metrics.json (with times, axes_signal, period_theory)")
        win.add_argument("--windows", default="0.25-2.5,0.25-5,0.5-5,1-5,2.5-5",
                         help="comma-separated START-END, in Lamb periods")
        return _print_windows(win.parse_args(argv[1:]))
    parser = argparse.ArgumentParser(prog="python -m analysis oscillating_droplet",
                                     description="oscillating drop: period against Lamb's or the exact theory "
                                                 "(`windows METRICS_JSON --windows a-b,...` refits a finished run)")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--sigma", type=float, default=1.0, help="surface tension coefficient")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=2)
    parser.add_argument("--radius", type=float, default=0.2)
    parser.add_argument("--rho-drop", type=float, default=1.0)
    parser.add_argument("--rho-outer", type=float, default=0.001)
    parser.add_argument("--params", default=None,
                        help="the run's params.txt: compare with the exact linear theory (analysis.normal_modes) "
                             "at --radius and --rho-drop instead of Lamb's")
    args = parser.parse_args(argv)
    theory = None
    if args.params:
        theory = drop_theory(read_params(args.params), args.sigma, args.dims, args.radius, args.rho_drop,
                             args.rho_outer)
    result = analyse_oscillating(args.outdir, args.sigma, args.dims, args.radius, args.rho_drop,
                                 args.rho_outer, theory=theory)
    print(json.dumps(result, indent=2))
    return 0


def _print_windows(args):
    """The windows subcommand: refit the series of args.metrics; print the table and JSON."""
    with open(args.metrics) as f:
        metrics = json.load(f)
    for key in ("times", "axes_signal", "period_theory"):
        if key not in metrics:
            raise SystemExit(f"error: {args.metrics} has no '{key}': not an oscillating-drop metrics.json")
    try:
        rows = fit_windows(metrics["times"], metrics["axes_signal"], metrics["period_theory"],
                           parse_windows(args.windows), period_unit=metrics.get("period_lamb"))
    except ValueError as err:
        raise SystemExit(f"error: {args.metrics}: {err}") from None
    against = "exact theory" if "period_lamb" in metrics else "period_theory"
    print(f"| fit window (Lamb periods) | period error vs {against} | fitted damping (1/time) | rms residual / amplitude |")
    print("|---|---|---|---|")
    for r in rows:
        print(f"| {r['start']:g}–{r['end']:g} | {100 * r['period_rel_error']:+.2f} % | "
              f"{r['damping']:.2f} | {r['residual']:.3f} |")
    print(json.dumps(rows, indent=2))
    return 0
