"""The `compare` command: one scene (or several), both methods, identical initial conditions, a report.

    python -m benchmarks compare SCENE[,SCENE...] --methods mfm,sph [--N 48[,64]] [--dims 2|3]
        [--hdx 1.5 | --hdx sph:1.5,2,3 --hdx mfm:1.5] [--np k] [--tmax t] [--out DIR]
        [--no-surface-tension] [--set key=value] [--reuse] [--preset NAME]

For each scene: one IC file per (N, h/dx), written once and read by every method (the same
file, InitCondFile points at it); ICs of one N at different h/dx differ only in
SmoothingLength (checked); one binary per method, built from the scene's Config.sh with
benchmarks.build; every run under mpirun, one after another (benchmarks.runner: --reuse keeps
finished runs and resumes cut-short ones); the scene's metrics (metrics.json per run); the
scene's comparison figures when its module has compare_figures(runs, fig_dir); and the report
(benchmarks.report) at DIR/report.md and DIR/report.html. The plan is benchmarks.compare_plan,
the runs benchmarks.compare_run; the snapshots live in the work folder (--work; default
DIR/runs, or benchmarks/results/runs/compare/<name> when DIR is under benchmarks/results,
which git ignores).
"""

import glob
import json
import os
import shlex
import sys

from ics.kernels import DEFAULT_KERNEL, SUPPORT_OVER_H

from . import cli
from .compare_plan import Block, parse_hdx, parse_number_list, parse_options, scene_blocks  # noqa: F401 - Block: the plan's unit
from .compare_run import json_default, run_comparison
from .paths import RESULTS_DIR, compare_work_dir
from .presets import preset_blocks
from .scenes import SCENES


def blocks_from_args(args):
    """Return the comparison's Blocks from the command line (or from --preset)."""
    if args.preset:
        blocks = preset_blocks(args.preset)
        for block in blocks:
            if args.nranks:
                block.nranks = args.nranks
            if args.tmax is not None:
                block.tmax = args.tmax
        return blocks
    if not args.scene:
        raise ValueError("name a SCENE (or a --preset)")
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    sizes = parse_number_list(args.N, int) if args.N else None
    return scene_blocks(args.scene.split(","), methods, sizes, parse_hdx(args.hdx, methods), dims=args.dims,
                        tmax=args.tmax, kernel=args.kernel, nranks=args.nranks or 1,
                        surface_tension=not args.no_surface_tension, options=parse_options(args.set))


def add_parser(subparsers):
    """Add the `compare` command's arguments."""
    p = subparsers.add_parser("compare", help="run a scene with several methods on one IC and write a report")
    p.add_argument("scene", nargs="?", help=f"scene or comma-separated scenes ({', '.join(SCENES)})")
    cli.add_methods(p)
    p.add_argument("--N", default=None, help="particles per side, comma-separated (scene default)")
    p.add_argument("--hdx", action="append", default=None,
                   help="h/dx list for all methods ('1.5,2'), or for one ('sph:1.5,2,3'); repeatable")
    p.add_argument("--dims", type=int, choices=(2, 3), default=2)
    p.add_argument("--kernel", type=int, choices=sorted(SUPPORT_OVER_H), default=DEFAULT_KERNEL)
    cli.add_nranks(p, default=None)
    p.add_argument("--tmax", type=float, default=None, help="end time (scene default)")
    p.add_argument("--out", default=None, help="report folder (default benchmarks/results/compare_<scene>)")
    p.add_argument("--work", default=None, help="folder of the runs and snapshots (see module doc)")
    p.add_argument("--no-surface-tension", action="store_true",
                   help="build without SURFACE_TENSION (development only; scenes that support it)")
    p.add_argument("--set", action="append", default=None, metavar="KEY=VALUE",
                   help="scene option, e.g. perturbation_3d=arc; repeatable")
    p.add_argument("--preset", default=None, help="a named configuration of benchmarks.presets")
    p.add_argument("--reuse", action="store_true",
                   help="keep runs that already finished with the same parameters (re-analyse only)")
    p.add_argument("--force", action="store_true", help="replace earlier runs in the work folder")
    p.add_argument("--timeout", type=float, default=None, help="seconds per run before it is stopped")
    p.add_argument("--no-estimate", action="store_true", help="do not print the cost estimate first")
    cli.add_verbose(p)
    return p


def canonical_command(args):
    """Return a command line equivalent to the parsed arguments (what the report shows)."""
    words = ["python", "-m", "benchmarks", "compare"]
    if args.scene:
        words.append(args.scene)
    for flag, value in (("--preset", args.preset), ("--methods", None if args.preset else args.methods),
                        ("--N", args.N), ("--dims", None if args.preset else args.dims),
                        ("--kernel", None if args.preset or args.kernel == DEFAULT_KERNEL else args.kernel),
                        ("--np", args.nranks), ("--tmax", args.tmax), ("--out", args.out),
                        ("--work", args.work), ("--timeout", args.timeout)):
        if value is not None:
            words += [flag, str(value)]
    for value in args.hdx or []:
        words += ["--hdx", value]
    for value in args.set or []:
        words += ["--set", value]
    for flag, on in (("--no-surface-tension", args.no_surface_tension), ("--reuse", args.reuse),
                     ("--force", args.force),
                     ("--no-estimate", args.no_estimate)):
        if on:
            words.append(flag)
    return " ".join(shlex.quote(w) for w in words)


def command(args):
    """Run the comparison and print where the report is."""
    blocks = blocks_from_args(args)
    out = args.out or os.path.join(RESULTS_DIR, "compare_" + (args.preset or blocks[0].scene))
    if not (args.reuse or args.force):  # runs of an earlier comparison are kept or replaced only when asked
        held = sorted(glob.glob(os.path.join(compare_work_dir(os.path.abspath(out), args.work), "*", "*", "output", "*")))
        if held:
            raise RuntimeError(f"the work folder holds earlier runs ({os.path.dirname(os.path.dirname(held[0]))}, "
                               f"...); pass --reuse to keep or resume them, or --force to replace them")
    record = run_comparison(blocks, out, work=args.work, timeout=args.timeout, reuse=args.reuse,
                            command=canonical_command(args), estimate=not args.no_estimate)
    failed = [r["label"] for b in record["blocks"] for r in b.get("runs", []) if r["status"] != "ok"]
    if args.verbose:  # the metrics are in each run's metrics.json and in comparison.json
        for run in (r for b in record["blocks"] for r in b.get("runs", [])):
            print(f"{run['label']}:\n{json.dumps(run['metrics'], indent=2, default=json_default)}")
    print(f"report: {os.path.join(os.path.abspath(out), 'report.html')}")
    print(f"        {os.path.join(os.path.abspath(out), 'report.md')}")
    if failed:
        print(f"failed runs: {', '.join(failed)}", file=sys.stderr)
        return 3
    return 0
