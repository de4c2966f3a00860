"""Command line: python -m benchmarks run SCENE --method sph|mfm [--N n] [--dims 2|3]
[--hdx x] [--np k] [--out DIR] [--tmax t] [--kernel k] [--verbose]
              python -m benchmarks compare SCENE --methods mfm,sph [...]   (benchmarks/compare.py)
              python -m benchmarks perf --out DIR [--quick]                (benchmarks/perf.py)
              python -m benchmarks sweep oscillating_droplet --methods mfm,sph --sigma s1,s2 (benchmarks/sweep.py)
              python -m benchmarks tradeoff [--scenes ...] [--methods ...] [--out DIR] [--quick] (benchmarks/tradeoff.py)
              python -m benchmarks stability [--out DIR] [--quick]                  (benchmarks/stability.py)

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

from . import cli, compare, perf, stability, sweep, tradeoff
from .runner import make_setup, run_scene
from .scenes import SCENES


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
    cli.add_verbose(run)


def command_run(args):
    """Run one scene; print where its metrics are (the metrics JSON too with --verbose)."""
    setup = make_setup(args.scene, args.method, N=args.N, dims=args.dims, hdx=args.hdx,
                       kernel=args.kernel, nranks=args.nranks, run_dir=args.out,
                       tmax=args.tmax)
    print(f"{args.scene} {args.method.upper()} N = {setup.N} ({setup.dims}D) to t = {setup.tmax:g} "
          f"on {setup.nranks} rank(s): {setup.run_dir}", flush=True)
    metrics = run_scene(setup)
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
    return parser


def main(argv=None):
    """Parse the command line and dispatch; report failures on stderr with exit 1."""
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        return {"run": command_run, "compare": compare.command, "perf": perf.command,
                "sweep": sweep.command, "tradeoff": tradeoff.command,
                "stability": stability.command}[args.command](args)
    except (RuntimeError, ValueError) as err:
        print(f"benchmarks {args.command}: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
