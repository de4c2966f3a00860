"""Command line: python -m benchmarks run SCENE --method sph|mfm [--N n] [--dims 2|3]
[--hdx x] [--np k] [--out DIR] [--tmax t] [--kernel k] [--reuse | --force]
              python -m benchmarks compare SCENE --methods mfm,sph [...]   (benchmarks/compare.py)
              python -m benchmarks perf --out DIR [--quick]                (benchmarks/perf.py)
              python -m benchmarks sweep oscillating_droplet --method mfm,sph --sigma s1,s2 (benchmarks/sweep.py)
              python -m benchmarks tradeoff [--scenes ...] [--out DIR] [--quick]    (benchmarks/tradeoff.py)
              python -m benchmarks stability [--out DIR] [--quick]                  (benchmarks/stability.py)

Prints the run's metrics as JSON; exits 1 with the log's tail if the build or run fails.
"""

import argparse
import json
import sys

from ics.kernels import DEFAULT_KERNEL, SUPPORT_OVER_H

from . import compare, perf, stability, sweep, tradeoff
from .run_setup import METHOD_FLAGS
from .runner import make_setup, run_scene
from .scenes import SCENES


def add_run_parser(subparsers):
    """Add the `run` command's arguments."""
    run = subparsers.add_parser("run", help="build, run and measure one scene")
    run.add_argument("scene", choices=SCENES)
    run.add_argument("--method", required=True, choices=sorted(METHOD_FLAGS))
    run.add_argument("--N", type=int, default=None, help="particles per side (scene default)")
    run.add_argument("--dims", type=int, choices=(2, 3), default=2)
    run.add_argument("--hdx", type=float, default=1.5, help="h/dx (Dehnen & Aly h)")
    run.add_argument("--kernel", type=int, choices=sorted(SUPPORT_OVER_H), default=DEFAULT_KERNEL)
    run.add_argument("--np", type=int, default=1, dest="nranks", help="MPI ranks")
    run.add_argument("--out", default=None, help="run folder (default benchmarks/results/runs/...)")
    run.add_argument("--tmax", type=float, default=None, help="end time (scene default)")
    run.add_argument("--reuse", action="store_true",
                     help="keep a finished run in --out (analyse it again) or resume a cut-short one")
    run.add_argument("--force", action="store_true", help="replace an earlier run in --out")


def command_run(args):
    """Run one scene and print its metrics."""
    setup = make_setup(args.scene, args.method, N=args.N, dims=args.dims, hdx=args.hdx,
                       kernel=args.kernel, nranks=args.nranks, run_dir=args.out,
                       tmax=args.tmax)
    print(json.dumps(run_scene(setup, resume=args.reuse, force=args.force), indent=2))
    return 0


def main(argv=None):
    """Parse the command line and dispatch; report failures on stderr with exit 1."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks")
    subparsers = parser.add_subparsers(dest="command", required=True)
    add_run_parser(subparsers)
    compare.add_parser(subparsers)
    perf.add_parser(subparsers)
    sweep.add_parser(subparsers)
    tradeoff.add_parser(subparsers)
    stability.add_parser(subparsers)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        return {"run": command_run, "compare": compare.command, "perf": perf.command,
                "sweep": sweep.command, "tradeoff": tradeoff.command,
                "stability": stability.command}[args.command](args)
    except (RuntimeError, ValueError) as err:
        print(f"benchmarks {args.command}: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
