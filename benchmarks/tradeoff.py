"""`python -m benchmarks tradeoff [--scenes a,b] [--out DIR] [--quick] [--np k] [--reuse]
[--no-modules]`: what each method pays for a given accuracy, and what each optional module costs.

Accuracy against cost: MFM (h/dx = 1.5) and SPH at h/dx = 1.5, 2 and 3, each at three or more
resolutions, on the scenes with analytic answers:
  sound_wave           L1 error of u_x after one period (relative to the amplitude)
  shear_wave           |decay rate / (nu k^2) - 1|
  square_droplet       |Laplace-jump error|, mean over 0.4 <= t <= 1.0 (the scene averages to
                       t = 3 by default; the shorter window costs a third and adds ~1 % noise)
  oscillating_droplet  |period error| against the exact linear theory (analysis.normal_modes; the
                       results committed before issue #16 are against Lamb's), sigma = 10 (Lamb period
                       0.0726, a third of sigma = 1's, so the runs fit the hour), 2.5 periods
Cost is whole-process CPU seconds and peak resident memory of the run (run_summary.json; the
memory of small runs is mostly the MPI and library baseline). For each scene and method the
Pareto front (runs that no other run of the method beats in both cost and error), a figure
with error against CPU seconds and against peak memory, and the cost of reaching a given error,
interpolated log-log between the two front points that bracket it (cost_to_reach): the number
a user picks a method by. Targets are the decades and half-decades inside the errors measured.

Modules ("model only what a scene requires"): each optional module built out, built in but
idle, and active, on a short run (~MODULE_STEPS steps) of a scene that uses it, both methods,
median of --repeat runs: surface tension (square droplet: no SURFACE_TENSION / sigma = 0 /
sigma = 1), viscosity (shear wave: no VISCOSITY / mu = 0 / mu = 0.01), dimension (shear wave
2D against 3D at about the same particle count) and kernel (shear wave with KERNEL_FUNCTION 3,
6, 7, 9 at h/dx = 1.5). The figures are particle updates per CPU second, bytes per particle
record, and the saving of compiling a module out against carrying it idle.

Writes DIR/tradeoff.json, DIR/tradeoff.md, DIR/pareto_<scene>.png, DIR/cost_to_reach.png and
DIR/command.txt. DIR defaults to benchmarks/results/tradeoff (tradeoff_quick with --quick);
runs go to benchmarks/results/runs/<DIR name>/ (git-ignored) when DIR is under
benchmarks/results, else DIR/runs. A failed run is recorded with its error and the rest go on.
--quick: the sound and shear waves at N = 16, 24, 32 (shear wave to t = 0.2), modules at small
N, one repeat (about two minutes on one core).
"""

import math
import os
import shlex
import statistics
import sys

from . import cli
from .failure import describe
from .paths import RESULTS_DIR, command_work_dir, portable_json
from .provenance import git_revision, machine
from .records import load_cached, save
from .runner import run
from .tradeoff_fronts import CONFIGS, config_label, module_summary, scene_summary
from .tradeoff_plan import MODULE_CASES, QUICK_SCENES, SCENES, accuracy_setups, module_setups
from .tradeoff_report import fmt, markdown, pareto_figure, reach_figure


MIN_PERIODS_FITTED = 1.0
"""A fitted oscillation must span at least this many of its own periods to give a period."""


def judged_status(status, metrics):
    """Return (status, reason) of a finished run: "unstable" where the scene's blow-up verdict
    says so, "fit failed" where a fitted period spans less than MIN_PERIODS_FITTED of itself (the
    fit did not find the oscillation), else the run's own status. Neither gives a number."""
    if status != "ok":
        return status, None
    if metrics.get("unstable"):
        return "unstable", str(metrics.get("instability") or "the scene's blow-up verdict")
    fitted = metrics.get("periods_fitted")
    if isinstance(fitted, (int, float)) and not fitted >= MIN_PERIODS_FITTED:
        return "fit failed", f"the fit spans {fitted:.3g} of its own periods (< {MIN_PERIODS_FITTED:g})"
    return status, None


def accuracy_run(setup, error_key, reuse=False):
    """Run one accuracy setup (or reuse its entry.json); return its tradeoff.json entry: no error
    for a run that failed, went unstable or whose fit failed (error_signed keeps what it measured)."""
    path = os.path.join(setup.run_dir, "entry.json")
    cached = load_cached(path, reuse)
    if cached:
        return cached
    outcome = run(setup)
    summary, metrics = outcome.summary or {}, outcome.metrics or {}
    signed = metrics.get(error_key)
    status, reason = judged_status(outcome.status, metrics)
    ok = status == "ok" and isinstance(signed, (int, float)) and math.isfinite(signed)
    entry = {"scene": setup.scene, "method": setup.method, "hdx": setup.hdx, "config": setup.label, "N": setup.N,
             "tmax": setup.tmax, "run_dir": setup.run_dir, "status": status,
             "error": abs(signed) if ok else None, "error_signed": signed,
             "failure": reason or describe(outcome.failure) or outcome.analysis_error or None}
    for key in ("n_particles", "steps", "cpu_seconds", "wall_seconds", "max_rss_bytes", "particle_record_bytes"):
        entry[key] = summary.get(key)
    save(path, entry)
    return entry


def module_run(case, method, quick, work, repeat, reuse=False, nranks=1):
    """Run one module case `repeat` times; return its entry (median updates per CPU second)."""
    entry = {"module": case.module, "variant": case.variant, "method": method, "scene": case.scene,
             "dims": case.dims, "kernel": case.kernel}
    rates, fluid_rates, runs = [], [], []
    for setup in module_setups(case, method, quick, work, repeat, nranks):
        path = os.path.join(setup.run_dir, "entry.json")
        done = load_cached(path, reuse)
        if not done:
            outcome = run(setup, analyse=False)
            s = outcome.summary or {}
            done = {"status": outcome.status, "failure": describe(outcome.failure) or None,
                    **{k: s.get(k) for k in ("n_particles", "n_wall_particles", "steps", "particle_updates",
                                             "cpu_seconds", "max_rss_bytes", "particle_record_bytes")}}
            save(path, done)
        runs.append(done)
        if done["status"] == "ok" and done["cpu_seconds"]:
            rates.append(done["particle_updates"] / done["cpu_seconds"])
            walls = done.get("n_wall_particles") or 0
            fluid_rates.append(rates[-1] * (1.0 - walls / done["n_particles"]))
    entry["runs"] = runs
    entry["status"] = "ok" if rates else (runs[0]["status"] if runs else "not run")
    entry["failure"] = None if rates else runs[0].get("failure")
    entry["updates_per_cpu_second"] = statistics.median(rates) if rates else None
    entry["updates_per_cpu_second_all"] = rates
    entry["fluid_updates_per_cpu_second"] = statistics.median(fluid_rates) if fluid_rates else None
    for key in ("n_particles", "n_wall_particles", "steps", "max_rss_bytes", "particle_record_bytes"):
        entry[key] = runs[0].get(key) if runs else None
    return entry


def add_parser(subparsers):
    """Add the `tradeoff` command's arguments."""
    p = subparsers.add_parser("tradeoff", help="error against CPU and memory per method; module costs")
    p.add_argument("--scenes", default=None,
                   help=f"comma-separated scenes ({', '.join(SCENES)}; default all, --quick: {', '.join(QUICK_SCENES)})")
    p.add_argument("--out", default=None, help="folder for tradeoff.json, tradeoff.md and the figures")
    p.add_argument("--quick", action="store_true", help="small resolutions and short runs (CI)")
    cli.add_nranks(p)
    cli.add_methods(p)
    p.add_argument("--repeat", type=int, default=None, help="runs per module case (default 3, --quick 1)")
    p.add_argument("--no-modules", action="store_true", help="skip the module costs")
    p.add_argument("--modules", default=None,
                   help="comma-separated modules of the module costs (default all: "
                        f"{', '.join(dict.fromkeys(c.module for c in MODULE_CASES))})")
    p.add_argument("--reuse", action="store_true", help="keep runs whose entry.json exists")


def command(args):
    """Run everything; write tradeoff.json, tradeoff.md, the figures and command.txt."""
    scenes = [s.strip() for s in args.scenes.split(",")] if args.scenes else list(QUICK_SCENES if args.quick else SCENES)
    for s in scenes:
        if s not in SCENES:
            raise ValueError(f"unknown tradeoff scene {s!r}; known: {', '.join(SCENES)}")
    repeat = args.repeat or (1 if args.quick else 3)
    out_dir = os.path.abspath(args.out or os.path.join(RESULTS_DIR, "tradeoff_quick" if args.quick else "tradeoff"))
    os.makedirs(out_dir, exist_ok=True)
    work = command_work_dir(out_dir)
    cmdline = "python -m benchmarks " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    with open(os.path.join(out_dir, "command.txt"), "a") as f:
        f.write(cmdline + "\n")
    record = {"quick": args.quick, "command": cmdline, "git": git_revision(), "machine": machine(),
              "repeat": repeat, "configs": [config_label(m, h) for m, h in CONFIGS], "scenes": {}}
    for scene in scenes:
        setups = accuracy_setups(scene, args.quick, work, args.nranks, methods=args.methods.split(","))
        entries = []
        for k, setup in enumerate(setups, 1):
            print(f"== {scene} [{k}/{len(setups)}] {setup.label} N={setup.N}", flush=True)
            entries.append(accuracy_run(setup, SCENES[scene].error_key, reuse=args.reuse))
            e = entries[-1]
            print(f"   {e['status']}: error {fmt(e['error'])}, {fmt(e['cpu_seconds'])} CPU s", flush=True)
        block = {"runs": entries, "summary": scene_summary(SCENES[scene].label, entries)}
        block["figure"] = pareto_figure(scene, block, os.path.join(out_dir, f"pareto_{scene}.png"))
        record["scenes"][scene] = block
    record["reach_figure"] = reach_figure(record, os.path.join(out_dir, "cost_to_reach.png"))
    if not args.no_modules:
        modules, methods = [], args.methods.split(",")
        known = dict.fromkeys(c.module for c in MODULE_CASES)
        wanted = [m.strip() for m in args.modules.split(",")] if args.modules else list(known)
        for m in wanted:
            if m not in known:
                raise ValueError(f"unknown module {m!r} of --modules; known: {', '.join(known)}")
        cases = [(c, m) for c in MODULE_CASES if c.module in wanted for m in methods]
        for k, (case, method) in enumerate(cases, 1):
            print(f"== module [{k}/{len(cases)}] {case.module}: {case.variant} ({method})", flush=True)
            modules.append(module_run(case, method, args.quick, work, repeat, reuse=args.reuse, nranks=args.nranks))
        record["module_savings"] = module_summary(modules)
        record["modules"] = modules
    save(os.path.join(out_dir, "tradeoff.json"), portable_json(record, report_dir=out_dir))  # no machine paths
    text = markdown(record)
    with open(os.path.join(out_dir, "tradeoff.md"), "w") as f:
        f.write(text)
    print(text)
    return 0
