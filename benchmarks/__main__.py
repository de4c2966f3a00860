"""Command line: python -m benchmarks run SCENE --method sph|mfm [--N n] [--dims 2|3]
[--hdx x] [--np k] [--out DIR] [--tmax t] [--kernel k] [--restart-every s] [--reuse | --force] [--verbose]
[--sigma S] [--density-ratio R] [--outer-sound-speed a] [--viscosity-ratio r]  (droplet scenes' options)
              python -m benchmarks compare SCENE --methods mfm,sph [...]   (benchmarks/compare.py)
              python -m benchmarks perf --out DIR [--quick]                (benchmarks/perf.py)
              python -m benchmarks perf --baseline REV [--quick]           (benchmarks/perf_baseline.py)
              python -m benchmarks perf --scaling [--quick]                (benchmarks/perf_scaling.py)
              python -m benchmarks sweep oscillating_droplet --methods mfm,sph --sigma s1,s2 (benchmarks/sweep.py)
              python -m benchmarks tradeoff [--scenes ...] [--methods ...] [--out DIR] [--quick] (benchmarks/tradeoff.py)
              python -m benchmarks stability [--out DIR] [--quick]                  (benchmarks/stability.py)
              python -m benchmarks results-doc [--out docs/results.md]            (benchmarks/results_doc.py)

`run` shows the run's progress and prints where its metrics.json is (--verbose: the metrics
too); exits 1 with the log's tail if the build or run fails. `python -m benchmarks COMMAND
--help` lists each command's options; --methods (or --method) and --np are spelt the same in
every command (benchmarks/cli.py).
"""

import argparse
import json
import os
import sys

from ics.kernels import DEFAULT_KERNEL, SUPPORT_OVER_H

from . import cli, compare, perf, results_doc, stability, sweep, tradeoff
from .runner import make_setup, run_scene
from .scenes import SCENES, scene_module


def add_run_parser(subparsers):
    """Add the `run` command's arguments."""
    run = subparsers.add_parser("run", help="build, run and measure one scene")
    run.add_argument("scene", choices=SCENES)
    cli.add_methods(run, default=None, dest="method", single=True)
    run.add_argument("--N", type=int, default=None, help="particles per side (scene default)")
    run.add_argument("--dims", type=int, choices=(2, 3), default=2)
    run.add_argument("--hdx", type=cli.positive_float, default=1.5, help="h/dx (Dehnen & Aly h)")
    run.add_argument("--kernel", type=int, choices=sorted(SUPPORT_OVER_H), default=DEFAULT_KERNEL)
    cli.add_nranks(run)
    run.add_argument("--out", default=None, help="run folder (default benchmarks/results/runs/...)")
    run.add_argument("--tmax", type=cli.positive_float, default=None, help="end time (scene default)")
    run.add_argument("--restart-every", type=float, default=0.0,
                     help="seconds between restart files (CpuTimeBetRestartFile; 0: none)")
    run.add_argument("--reuse", action="store_true",
                     help="keep a finished run in --out (analyse it again) or resume a cut-short one")
    run.add_argument("--force", action="store_true", help="replace an earlier run in --out")
    cli.add_verbose(run)
    for name, text in SCENE_OPTIONS.items():
        run.add_argument("--" + name.replace("_", "-"), type=float, default=None, dest=name, help=text)


SCENE_OPTIONS = {
    "sigma": "surface tension coefficient (droplet scenes)",
    "density_ratio": "oscillating_droplet: rho_d / rho_o (outer density rho_d / R; default the paper's 1000)",
    "outer_sound_speed": "oscillating_droplet: outer sound speed (default: the drop's stiffness B)",
    "viscosity_ratio": "oscillating_droplet: mu_d / mu_o (default 100)",
    "shape_amplitude": "oscillating_droplet: start at rest deformed by this eps cos 2 phi (default 0: the paper's start)",
    "sph_transport_velocity": "oscillating_droplet: 1 / 0 forces SPH_TRANSPORT_VELOCITY on / off (default: on at "
                              "density ratio >= 1000 only)",
}
"""Scene options of the run command (passed to the scene as RunSpec options when given)."""


def command_run(args):
    """Run one scene; print where its metrics are (the metrics JSON too with --verbose)."""
    options = {k: getattr(args, k) for k in SCENE_OPTIONS if getattr(args, k) is not None}
    tmax = args.tmax
    module = scene_module(args.scene)
    if tmax is None and options and hasattr(module, "default_tmax"):
        tmax = module.default_tmax(options, args.dims)
    setup = make_setup(args.scene, args.method, N=args.N, dims=args.dims, hdx=args.hdx,
                       kernel=args.kernel, nranks=args.nranks, run_dir=args.out,
                       tmax=tmax, restart_every=args.restart_every, options=options)
    print(f"{args.scene} {args.method.upper()} N = {setup.N} ({setup.dims}D) to t = {setup.tmax:g} "
          f"on {setup.nranks} rank(s): {setup.run_dir}", flush=True)
    metrics = run_scene(setup, resume=args.reuse, force=args.force)
    if args.verbose:
        print(json.dumps(metrics, indent=2))
    print(f"done: {metrics.get('steps')} steps, {metrics.get('wall_seconds') or 0:.1f} s wall, "
          f"{metrics.get('cpu_seconds') or 0:.1f} CPU s")
    print(f"metrics: {os.path.join(setup.run_dir, 'metrics.json')}" + ("" if args.verbose else "  (--verbose prints them)"))
    return 0


def build_parser():
    """Return the argparse parser of every command."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks",
                                     description="Build, run, measure and compare the scenes (README.md, "
                                                 "'Python tools'). Each command has its own --help.")
    subparsers = parser.add_subparsers(dest="command", required=True)
    add_run_parser(subparsers)
    compare.add_parser(subparsers)
    perf.add_parser(subparsers)
    sweep.add_parser(subparsers)
    tradeoff.add_parser(subparsers)
    stability.add_parser(subparsers)
    results_doc.add_parser(subparsers)
    return parser


def main(argv=None):
    """Parse the command line and dispatch; report failures on stderr with exit 1."""
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        return {"run": command_run, "compare": compare.command, "perf": perf.command,
                "sweep": sweep.command, "tradeoff": tradeoff.command,
                "stability": stability.command, "results-doc": results_doc.command}[args.command](args)
    except (RuntimeError, ValueError) as err:
        print(f"benchmarks {args.command}: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
