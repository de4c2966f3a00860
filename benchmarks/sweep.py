"""The `sweep` command: one droplet scene over methods (and surface tensions), with its figure.

    python -m benchmarks sweep oscillating_droplet --method mfm,sph --sigma 1,2,4,7,10
        [--density-ratio 1,10,100,1000] [--outer-sound-speed a] [--viscosity-ratio r]
        [--N 120] [--dims 2] [--hdx 1.5] [--periods 3] [--np k] [--out DIR] [--reuse]
    python -m benchmarks sweep square_droplet --method mfm,sph [--N 60] [--dims 2] [--tmax t]
        [--no-surface-tension] [--np k] [--out DIR] [--reuse]

oscillating_droplet: every (method, density ratio, sigma) runs to --periods Lamb periods of its
sigma, and the paper's Fig. 2 (period against sigma for each method, with Lamb's and the exact
linear theory's curves; one figure per density ratio) is drawn to DIR/fig2_period_vs_sigma.png
(DIR/fig2_period_vs_sigma_ratio<R>.png with --density-ratio). Runs whose kinetic energy grew
(analysis.blowup) are shown as unstable, without a period, in the table and the figure. square_droplet: every method runs once and the paper's Fig. 1
(particles by phase at t = 0 and at the end, one row per method) is drawn to
DIR/fig1_square_droplet.png. Both write DIR/sweep.json (each run's setup and metrics without
the time series), DIR/sweep.md (a table) and DIR/command.txt (every command line that wrote
into DIR, appended). DIR defaults
to benchmarks/results/sweep_<scene>_<dims>d_N<N>[_hdx<h/dx> unless 1.5]; the runs' snapshots go to
benchmarks/results/runs/sweep_<...>/ (git-ignored). Runs go one after another; --reuse keeps a
run whose metrics.json already exists and resumes a run cut short (session end, kill) from
the restart files every run writes each --restart-every seconds; --collect-only runs nothing and tabulates what exists
(so a sweep can be run in parts, e.g. one method at a time, and drawn at the end);
--reanalyse recomputes the kept runs' scene metrics from their snapshots, or where those are
gone from the series their metrics.json keeps (oscillating drop: the deformation signal), or
where only DIR/sweep.json's entry is left, the theory and errors of its fitted period and
damping (oscillating drop). A failed run is recorded with its error and the others go on.

Register in benchmarks/__main__.py with `sweep.add_parser(subparsers)` and
{"sweep": sweep.command}.
"""

import json
import os
import shlex
import sys

from . import cli
from .paths import RESULTS_DIR, checkout_roots, portable_json, strip_roots, sweep_work_dir
from .records import load_cached
from .runner import make_setup, run_scene, write_metrics
from .scenes import scene_module
from .spec import METHOD_FLAGS
from .sweep_report import figure, table
SWEEP_SCENES = ("oscillating_droplet", "square_droplet")
"""Scenes the sweep knows how to summarise."""
SERIES_KEYS = ("times", "pressure_jumps", "radius_spreads", "max_speeds", "quarter_signal",
               "axes_signal", "fit")
"""Metrics left out of sweep.json (time series; each run's metrics.json keeps them)."""


def add_parser(subparsers):
    """Add the `sweep` command's arguments."""
    p = subparsers.add_parser("sweep", help="a droplet scene over methods and sigma, with its figure")
    p.add_argument("scene", choices=SWEEP_SCENES)
    cli.add_methods(p, dest="method")
    p.add_argument("--sigma", default=None, help="comma-separated surface tensions (oscillating_droplet)")
    p.add_argument("--density-ratio", default=None,
                   help="comma-separated rho_d / rho_o (oscillating_droplet; default the paper's 1000 and constants)")
    p.add_argument("--outer-sound-speed", type=float, default=None,
                   help="outer sound speed with --density-ratio (default: equal stiffness B)")
    p.add_argument("--viscosity-ratio", type=float, default=None, help="mu_d / mu_o with --density-ratio (default 100)")
    p.add_argument("--shape-amplitude", type=float, default=None,
                   help="oscillating_droplet: start at rest, deformed by eps cos 2 phi (default: the paper's velocity start)")
    p.add_argument("--N", type=int, default=None, help="particles per side (scene default)")
    p.add_argument("--dims", type=int, choices=(2, 3), default=2)
    p.add_argument("--hdx", type=cli.positive_float, default=1.5, help="h/dx (Dehnen & Aly h; default 1.5, the paper's)")
    p.add_argument("--periods", type=float, default=None,
                   help="run length in Lamb periods (oscillating_droplet; scene default)")
    p.add_argument("--tmax", type=float, default=None, help="end time (square_droplet)")
    p.add_argument("--no-surface-tension", action="store_true",
                   help="build without SURFACE_TENSION (square_droplet: the square should stay)")
    cli.add_nranks(p)
    p.add_argument("--out", default=None, help="folder for figure and tables")
    p.add_argument("--reuse", action="store_true",
                   help="keep runs whose metrics.json exists, and resume unfinished ones from their restart files")
    p.add_argument("--force", action="store_true", help="replace earlier runs in the run folders")
    p.add_argument("--restart-every", type=float, default=300.0,
                   help="seconds between each run's restart files (CpuTimeBetRestartFile; 0: none)")
    p.add_argument("--collect-only", action="store_true",
                   help="run nothing: tabulate and draw the runs whose metrics.json exists, list the rest as not run")
    p.add_argument("--reanalyse", action="store_true",
                   help="with --reuse or --collect-only: recompute the scene's metrics of finished runs from "
                        "their snapshots (after an analysis change; cost figures are kept)")


def _numbers(text):
    """Return the comma-separated numbers of `text` as floats."""
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError as err:
        raise ValueError(f"not a comma-separated list of numbers: {text!r}") from err


def _methods(text):
    """Return the comma-separated methods of `text`, checked against METHOD_FLAGS."""
    methods = [m.strip() for m in text.split(",") if m.strip()]
    for m in methods:
        if m not in METHOD_FLAGS:
            raise ValueError(f"unknown method {m!r}; known: {', '.join(sorted(METHOD_FLAGS))}")
    return methods


def plan(args):
    """Return (out_dir, [RunSpec, ...]) of the sweep the arguments ask for."""
    module = scene_module(args.scene)
    N = module.DEFAULT_N if args.N is None else args.N
    st_tag = "_nost" if args.no_surface_tension else ""
    hdx_tag = "" if args.hdx == 1.5 else f"_hdx{args.hdx:g}"
    name = f"sweep_{args.scene}_{args.dims}d_N{N}{hdx_tag}{st_tag}"
    if getattr(args, "density_ratio", None):
        name = f"sweep_density_ratio_{args.dims}d_N{N}{hdx_tag}{st_tag}"
    if getattr(args, "shape_amplitude", None):
        name += f"_shape{args.shape_amplitude:g}"
    out_dir = os.path.abspath(args.out or os.path.join(RESULTS_DIR, name))
    work = sweep_work_dir(name, args.out)
    setups = []
    if args.scene == "oscillating_droplet":
        sigmas = _numbers(args.sigma) if args.sigma else [module.SIGMA]
        ratios = _numbers(args.density_ratio) if args.density_ratio else [None]
        periods = args.periods or module.PERIODS
        for method in _methods(args.method):
            for ratio in ratios:
                options = {}
                if ratio is not None:
                    options["density_ratio"] = ratio
                    for key in ("outer_sound_speed", "viscosity_ratio"):
                        if getattr(args, key) is not None:
                            options[key] = getattr(args, key)
                tag = "" if ratio is None else f"_ratio{ratio:g}"
                if args.shape_amplitude:
                    options["shape_amplitude"] = args.shape_amplitude
                    tag += f"_shape{args.shape_amplitude:g}"
                for sigma in sigmas:
                    opts = dict(options, sigma=sigma)
                    tmax = module.default_tmax(opts, args.dims) * periods / module.PERIODS
                    slug = f"{method}_sigma{sigma:g}{tag}"
                    label = (f"{method.upper()} sigma={sigma:g}" + ("" if ratio is None else f" ratio={ratio:g}")
                             + (f" shape={args.shape_amplitude:g}" if args.shape_amplitude else ""))
                    setups.append(make_setup(args.scene, method, N=N, dims=args.dims, hdx=args.hdx,
                                             nranks=args.nranks, tmax=tmax, run_dir=os.path.join(work, slug),
                                             restart_every=args.restart_every,
                                             surface_tension=not args.no_surface_tension, options=opts,
                                             label=label, slug=slug))
    else:
        for method in _methods(args.method):
            options = {"sigma": _numbers(args.sigma)[0]} if args.sigma else {}
            setups.append(make_setup(args.scene, method, N=N, dims=args.dims, hdx=args.hdx, nranks=args.nranks,
                                     tmax=args.tmax, run_dir=os.path.join(work, method),
                                     restart_every=args.restart_every, surface_tension=not args.no_surface_tension,
                                     options=options, label=method.upper() + st_tag.replace("_", " "), slug=method))
    return out_dir, setups


def reanalysed(setup, metrics):
    """Return metrics with the scene's own figures recomputed: from the run's snapshots where
    they exist, else from the series the metrics keep (scenes with analyse_series); write them
    back to the run's metrics.json."""
    module = scene_module(setup.scene)
    has_snapshots = os.path.isdir(setup.output_dir) and any(
        name.startswith("snapshot_") for name in os.listdir(setup.output_dir))
    if has_snapshots or not hasattr(module, "analyse_series"):
        fresh = module.analyse(setup.output_dir, setup)
    else:
        fresh = module.analyse_series(metrics, setup)
    metrics = {k: v for k, v in dict(metrics, **fresh).items() if k not in getattr(module, "STALE_METRICS", ())}
    write_metrics(setup, metrics)
    return metrics


def rescored(setup, entry):
    """Return a sweep.json entry whose run folder is gone with the scene's theory and errors
    recomputed from its fitted figures (scenes with rescore), or None if the scene has none."""
    module = scene_module(setup.scene)
    if not hasattr(module, "rescore") or entry.get("period") is None:
        return None
    merged = dict(entry, **module.rescore(entry, setup))
    return {k: v for k, v in merged.items() if k not in getattr(module, "STALE_METRICS", ())}


def previous_entries(out_dir):
    """Return {label: entry} of out_dir/sweep.json's runs ({} when there is none)."""
    path = os.path.join(out_dir, "sweep.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {e["label"]: e for e in json.load(f).get("runs", [])}


def run_all(setups, reuse=False, collect_only=False, reanalyse=False, previous=None, force=True):
    """Run every setup in turn; return [(setup, metrics or None, error or None), ...].

    reuse: keep a run whose metrics.json exists; collect_only: run nothing, and record a run
    without metrics.json as "not run"; reanalyse: recompute a kept run's scene metrics, and
    with `previous` ({label: sweep.json entry}) rescore the entries of runs whose folders are gone."""
    results = []
    previous = previous or {}
    for k, setup in enumerate(setups, 1):
        print(f"== [{k}/{len(setups)}] {setup.label}: {setup.run_dir}", flush=True)
        metrics = load_cached(os.path.join(setup.run_dir, "metrics.json"), reuse or collect_only)
        if metrics is not None:
            results.append((setup, reanalysed(setup, metrics) if reanalyse else metrics, None))
            print("   reanalysed" if reanalyse else "   reused", flush=True)
            continue
        if collect_only:
            entry = rescored(setup, previous[setup.label]) if reanalyse and setup.label in previous else None
            if entry is not None:
                results.append((setup, entry, None))
                print("   rescored from sweep.json (run folder gone)", flush=True)
                continue
            results.append((setup, None, "not run"))
            print("   not run", flush=True)
            continue
        try:
            metrics = run_scene(setup, resume=reuse, force=force)
            results.append((setup, metrics, None))
        except (RuntimeError, ValueError) as err:
            print(f"   failed: {err}", flush=True)
            results.append((setup, None, str(err)))
    return results


def _summary(setup, metrics, error):
    """Return one run's sweep.json entry."""
    entry = {}
    if metrics:
        entry.update({k: v for k, v in metrics.items() if k not in SERIES_KEYS})
    entry.update({"label": setup.label, "method": setup.method, "N": setup.N, "dims": setup.dims,
                  "tmax": setup.tmax, "run_dir": setup.run_dir, "output_dir": setup.output_dir,
                  "surface_tension": setup.surface_tension, "error": error})
    entry.update(setup.options)
    entry["options"] = dict(setup.options)
    return entry


def command(args):
    """Run the sweep, write sweep.json, sweep.md, command.txt and the figure; print the table."""
    out_dir, setups = plan(args)
    os.makedirs(out_dir, exist_ok=True)
    cmdline = "python -m benchmarks " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    with open(os.path.join(out_dir, "command.txt"), "a") as f:
        f.write(cmdline + "\n")
    previous = previous_entries(out_dir) if args.collect_only and args.reanalyse else {}
    results = run_all(setups, reuse=args.reuse, collect_only=args.collect_only, reanalyse=args.reanalyse,
                      previous=previous, force=args.force)
    entries = [_summary(s, m, e) for s, m, e in results]
    fig = figure(args.scene, entries, out_dir, args.dims)
    record = {"scene": args.scene, "dims": args.dims, "command": cmdline, "figure": fig, "runs": entries}
    with open(os.path.join(out_dir, "sweep.json"), "w") as f:
        json.dump(portable_json(record, report_dir=out_dir), f, indent=2)
        f.write("\n")
    text = table(args.scene, entries)
    with open(os.path.join(out_dir, "sweep.md"), "w") as f:  # paths relative to the repository root
        f.write(strip_roots(f"`{cmdline}`\n\n{text}\nFigure: {fig}\n", checkout_roots(*(s.run_dir for s in setups), report_dir=out_dir)))
    print(text)
    print(f"figure: {fig}")
    return 1 if any(e.get("error") not in (None, "not run") for e in entries) else 0
