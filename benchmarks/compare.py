"""The `compare` command: one scene (or several), both methods, identical initial conditions, a report.

    python -m benchmarks compare SCENE[,SCENE...] --methods mfm,sph [--N 48[,64]] [--dims 2|3]
        [--hdx 1.5 | --hdx sph:1.5,2,3 --hdx mfm:1.5] [--np k] [--tmax t] [--out DIR]
        [--no-surface-tension] [--set key=value] [--reuse] [--preset NAME]

For each scene: one IC file per (N, h/dx), written once and read by every method (the same
file, InitCondFile points at it); ICs of one N at different h/dx differ only in
SmoothingLength (checked); one binary per method, built from the scene's Config.sh with
benchmarks.build; every run under mpirun, one after another; the scene's metrics
(metrics.json per run); the scene's comparison figures when its module has
compare_figures(runs, fig_dir); and the report (benchmarks.report) at DIR/report.md and
DIR/report.html. DIR holds only what a report needs (figures, comparison.json, each run's
Config.sh, params.txt, metrics.json, run_summary.json and log tail); the snapshots live in
the work folder (--work; default DIR/runs, or benchmarks/results/runs/<name> when DIR is
under benchmarks/results, which git ignores). A failed run is reported as failed, with its
log's tail, and the others go on.
"""

import dataclasses
import glob
import hashlib
import json
import os
import shlex
import shutil
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from analysis.snapshot import read_snapshot, read_summary
from ics.gizmo_hdf5 import write_particles
from ics.kernels import DEFAULT_KERNEL, SUPPORT_OVER_H

from . import cli, report
from .build import build, build_dir, config_text
from .launch import log_tail, mpirun_command, run_logged
from .params import params_text
from .run_setup import METHOD_FLAGS, PACKAGE_DIR, REPO_ROOT, RunSetup
from .runner import collect_metrics, resumable, run_flags, run_params
from .scenes import SCENES, scene_module

RESULTS_DIR = os.path.join(PACKAGE_DIR, "results")
"""benchmarks/results: committed reports; its runs/ subfolder (snapshots) is git-ignored."""
LOG_TAIL_LINES = 30
"""Lines of each run's log kept in the report folder."""
RESTART_EVERY = 300.0
"""Seconds between each run's restart files: with --reuse a run cut short resumes from them."""


@dataclass
class SceneSetup(RunSetup):
    """A RunSetup plus the scene options a comparison passes (read by scenes with getattr).

    surface_tension: False builds without SURFACE_TENSION (scenes that support it);
    options: further scene options (for example perturbation_3d, sigma, snapshot_interval);
    label, slug: the run's name in the report and its folder name."""

    surface_tension: bool = True
    options: dict = field(default_factory=dict)
    label: str = ""
    slug: str = ""

    def __getattr__(self, name):
        """Scene options are attributes too (scenes read them with getattr(setup, name, default))."""
        options = self.__dict__.get("options") or {}
        if name in options:
            return options[name]
        raise AttributeError(name)


@dataclass
class Block:
    """One scene of a comparison: its runs (method, N, h/dx) at one dimension and end time.

    tmax None: the scene's default; options: scene options given to every run."""

    scene: str
    dims: int = 2
    tmax: float = None
    runs: list = field(default_factory=list)
    kernel: int = DEFAULT_KERNEL
    nranks: int = 1
    surface_tension: bool = True
    options: dict = field(default_factory=dict)


def run_label(method, N, hdx, dims):
    """Return the report name of a run, e.g. 'MFM N=48^2 h/dx=1.5'."""
    return f"{method.upper()} N={N}^{dims} h/dx={hdx:g}"


def run_slug(method, N, hdx):
    """Return the folder name of a run, e.g. 'mfm_N48_hdx1.5'."""
    return f"{method}_N{N}_hdx{hdx:g}"


def parse_number_list(text, kind=float):
    """Return the comma-separated numbers of `text` as a list of `kind`."""
    try:
        return [kind(v) for v in str(text).split(",") if v.strip()]
    except ValueError as err:
        raise ValueError(f"not a comma-separated list of numbers: {text!r}") from err


def parse_hdx(values, methods):
    """Return {method: [h/dx, ...]} from --hdx values ('1.5,2' for all, 'sph:2,3' for one)."""
    chosen = {m: None for m in methods}
    common = None
    for value in values or []:
        if ":" in value:
            method, numbers = value.split(":", 1)
            if method not in chosen:
                raise ValueError(f"--hdx {value}: method {method!r} is not in --methods {','.join(methods)}")
            chosen[method] = parse_number_list(numbers)
        else:
            common = parse_number_list(value)
    return {m: chosen[m] or common or [1.5] for m in methods}


def parse_options(values):
    """Return the dict of --set key=value options (numbers become floats, true/false bools)."""
    options = {}
    for item in values or []:
        if "=" not in item:
            raise ValueError(f"--set {item!r}: expected key=value")
        key, text = item.split("=", 1)
        low = text.strip().lower()
        if low in ("true", "false"):
            options[key] = low == "true"
        else:
            try:
                options[key] = float(text)
            except ValueError:
                options[key] = text
    return options


def blocks_from_args(args):
    """Return the comparison's Blocks from the command line (or from --preset)."""
    if args.preset:
        from .presets import preset_blocks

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
    for method in methods:
        if method not in METHOD_FLAGS:
            raise ValueError(f"unknown method {method!r}; known: {', '.join(METHOD_FLAGS)}")
    hdx = parse_hdx(args.hdx, methods)
    options = parse_options(args.set)
    blocks = []
    for scene in args.scene.split(","):
        module = scene_module(scene)
        sizes = parse_number_list(args.N, int) if args.N else [module.DEFAULT_N]
        runs = [(m, n, h) for n in sizes for m in methods for h in hdx[m]]
        blocks.append(Block(scene=scene, dims=args.dims, tmax=args.tmax, runs=runs, kernel=args.kernel,
                            nranks=args.nranks or 1, surface_tension=not args.no_surface_tension,
                            options=dict(options)))
    return blocks


def make_setup(block, method, N, hdx, run_dir):
    """Return the SceneSetup of one run of `block`."""
    module = scene_module(block.scene)
    tmax = module.DEFAULT_TMAX if block.tmax is None else block.tmax
    return SceneSetup(scene=block.scene, method=method, N=int(N), dims=block.dims, hdx=float(hdx),
                      kernel=block.kernel, nranks=block.nranks, run_dir=os.path.abspath(run_dir),
                      tmax=float(tmax), surface_tension=block.surface_tension, options=dict(block.options),
                      label=run_label(method, N, hdx, block.dims), slug=run_slug(method, N, hdx),
                      restart_every=RESTART_EVERY)


def sha256_file(path):
    """Return the hex SHA-256 of a file."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def same_particles_but_h(a, b):
    """Return True when two IC files hold the same positions, velocities, masses, phases and IDs."""
    sa, sb = read_snapshot(a), read_snapshot(b)
    keys = ("Coordinates", "Velocities", "Masses", "CompositionType", "ParticleIDs")
    return all(np.array_equal(sa[k], sb[k]) for k in keys)


def ic_path(ic_dir, setup):
    """Return the path of the IC of a setup's (N, h/dx) in ic_dir."""
    return os.path.join(ic_dir, f"ic_N{setup.N}_hdx{setup.hdx:g}.hdf5")


def write_ics(block, setups, ic_dir, keep=()):
    """Write one IC per (N, h/dx) of the block's runs into ic_dir; return a list of IC records.

    ICs whose (N, h/dx) is in `keep` and whose file exists are not rewritten (runs reused
    from before read them). Each record: N, hdx, path, sha256, n_particles, smoothing_length,
    and for h/dx other than the first of its N, same_as_first_but_h (positions, velocities,
    masses, phases, IDs identical)."""
    os.makedirs(ic_dir, exist_ok=True)
    records, first_of_n = {}, {}
    for setup in setups:
        key = (setup.N, setup.hdx)
        if key in records:
            continue
        path = ic_path(ic_dir, setup)
        if not (key in keep and os.path.exists(path)):
            write_particles(path, scene_module(block.scene).make_ic(setup))
        snap = read_snapshot(path)
        record = {"N": setup.N, "hdx": setup.hdx, "path": path, "sha256": sha256_file(path),
                  "n_particles": int(len(snap["Masses"])), "smoothing_length": float(snap["SmoothingLength"][0])}
        if setup.N in first_of_n:
            record["same_as_first_but_h"] = same_particles_but_h(first_of_n[setup.N], path)
            if not record["same_as_first_but_h"]:
                raise RuntimeError(f"{path}: the IC at h/dx {setup.hdx:g} differs from {first_of_n[setup.N]} "
                                   "in more than SmoothingLength")
        else:
            first_of_n[setup.N] = path
        records[key] = record
    return list(records.values())


def build_method(setup, bin_dir, keep=False):
    """Build the binary of a setup's flags and copy it to bin_dir/<method>/mfmsph, so that every
    run of the comparison uses this very binary even if the shared build is redone meanwhile.

    keep: use the copy already in bin_dir (every run of the method is reused from before).
    Returns the build record (config text, make command, binary, its sha256, reused)."""
    text = config_text(run_flags(setup))
    folder = build_dir(text)
    exe = os.path.join(bin_dir, setup.method, "mfmsph")
    started = time.time()
    built = os.path.join(folder, "mfmsph")
    reused = keep and os.access(exe, os.X_OK)
    if not reused:
        built = build(text)
        os.makedirs(os.path.dirname(exe), exist_ok=True)
        shutil.copy2(built, exe + ".tmp")
        os.replace(exe + ".tmp", exe)
    return {"method": setup.method, "config_text": text, "executable": exe, "built": built,
            "sha256": sha256_file(exe), "command": f"make -C {REPO_ROOT} CONFIG={folder}/Config.sh EXEC={built}",
            "seconds": time.time() - started, "reused": reused}


def planned_params(setup, ic_file):
    """Return the parameter-file text of a run (InitCondFile: the shared IC)."""
    params = run_params(setup)
    params["InitCondFile"] = ic_file
    return params_text(params)


def write_run_files(setup, ic_file):
    """Write Config.sh and params.txt (InitCondFile: the shared IC) into the run folder; return params text."""
    os.makedirs(setup.run_dir, exist_ok=True)
    with open(os.path.join(setup.run_dir, "Config.sh"), "w") as f:
        f.write(config_text(run_flags(setup)))
    text = planned_params(setup, ic_file)
    with open(os.path.join(setup.run_dir, "params.txt"), "w") as f:
        f.write(text)
    return text


def finished_before(setup, params):
    """Return True when the run folder holds a finished run of exactly these parameters."""
    try:
        summary = read_summary(setup.output_dir)
        with open(os.path.join(setup.run_dir, "params.done")) as f:
            return summary.get("status") == "ok" and f.read() == params
    except (OSError, ValueError):
        return False


def started_before(setup, params):
    """Return True when the run folder holds restart files of an unfinished run of exactly these parameters."""
    try:
        with open(os.path.join(setup.run_dir, "params.started")) as f:
            same = f.read() == params
    except OSError:
        return False
    return same and resumable(setup)


def execute_run(setup, exe, params, timeout=None, reuse=False):
    """Run one setup (unless reuse finds it done; with reuse an unfinished run of the same
    parameters resumes from its restart files); return (status, error text, seconds, argv, reused)."""
    params_file = os.path.join(setup.run_dir, "params.txt")
    cmd = mpirun_command(exe, params_file, setup.nranks)
    if reuse and finished_before(setup, params):
        return "ok", "", 0.0, cmd, True
    done_marker = os.path.join(setup.run_dir, "params.done")
    if os.path.exists(done_marker):
        os.remove(done_marker)
    log = os.path.join(setup.run_dir, "run.log")
    if reuse and started_before(setup, params):
        cmd = mpirun_command(exe, params_file, setup.nranks, resume=True)
        print(f"      resuming from {os.path.join(setup.output_dir, 'restartfiles')}", flush=True)
        if os.path.exists(log):
            os.replace(log, log + ".before_resume")
    else:
        shutil.rmtree(setup.output_dir, ignore_errors=True)
        with open(os.path.join(setup.run_dir, "params.started"), "w") as f:
            f.write(params)
    started = time.time()
    try:
        run_logged(cmd, log, cwd=setup.run_dir, timeout=timeout)
        status = read_summary(setup.output_dir).get("status")
        if status != "ok":
            raise RuntimeError(f"run_summary.json status is {status!r}\n{log_tail(log, LOG_TAIL_LINES)}")
    except (RuntimeError, OSError, ValueError) as err:
        return "failed", str(err), time.time() - started, cmd, False
    with open(done_marker, "w") as f:
        f.write(params)
    return "ok", "", time.time() - started, cmd, False


def analyse_run(setup, exe):
    """Return (metrics, error): the scene's metrics (written to metrics.json), or None and the error."""
    try:
        metrics = collect_metrics(setup, exe)
    except Exception as err:  # noqa: BLE001 - a failed analysis is reported, the comparison goes on
        return None, f"{type(err).__name__}: {err}"
    metrics["label"] = setup.label
    metrics["options"] = dict(setup.options, surface_tension=setup.surface_tension)
    with open(os.path.join(setup.run_dir, "metrics.json"), "w") as f:
        json.dump(metrics, f, indent=2, default=float)
        f.write("\n")
    return metrics, ""


def keep_run_files(setup, report_run_dir):
    """Copy the run's small files (Config.sh, params.txt, metrics.json, run_summary.json, log
    tail) into the report folder; return their names. conservation.txt (one row per step, MBs
    for a long run) stays in the work folder: metrics.json keeps what the report needs of it."""
    os.makedirs(report_run_dir, exist_ok=True)
    kept = []
    for name, src in (("Config.sh", setup.run_dir), ("params.txt", setup.run_dir),
                      ("metrics.json", setup.run_dir), ("run_summary.json", setup.output_dir)):
        path = os.path.join(src, name)
        if os.path.exists(path) and os.path.abspath(path) != os.path.abspath(os.path.join(report_run_dir, name)):
            shutil.copyfile(path, os.path.join(report_run_dir, name))
        if os.path.exists(os.path.join(report_run_dir, name)):
            kept.append(name)
    tail = log_tail(os.path.join(setup.run_dir, "run.log"), LOG_TAIL_LINES)
    with open(os.path.join(report_run_dir, "run.log.tail"), "w") as f:
        f.write(tail)
    kept.append("run.log.tail")
    return kept


def work_dir_for(out_dir, work=None):
    """Return the folder of the runs' snapshots: `work`, benchmarks/results/runs/<rel> for an
    out_dir under benchmarks/results, else out_dir/runs."""
    if work:
        return os.path.abspath(work)
    out_dir = os.path.abspath(out_dir)
    rel = os.path.relpath(out_dir, RESULTS_DIR)
    if not rel.startswith(".."):
        return os.path.join(RESULTS_DIR, "runs", "compare", rel)
    return os.path.join(out_dir, "runs")


def print_estimate(block, setups):
    """Print each run's estimated steps, particle updates and CPU time (benchmarks.presets)."""
    from .presets import estimate_run, format_estimate

    total, unknown = 0.0, 0
    for setup in setups:
        est = estimate_run(setup)
        if est.get("cpu_seconds") is None:
            unknown += 1
        else:
            total += est["cpu_seconds"]
        print(f"  {setup.label}: {format_estimate(est)}", flush=True)
    if unknown == len(setups):
        print(f"  {block.scene}: CPU time unknown (nothing measured these runs yet)", flush=True)
    else:
        print(f"  {block.scene}: estimated {total / 3600.0:.2f} CPU hours in all"
              + (f" ({unknown} run(s) unknown)" if unknown else ""), flush=True)


def compare_block(block, out_dir, work_dir, timeout=None, reuse=False, estimate=True):
    """Run one Block; return its record for the report (ICs, builds, runs, figures, tables)."""
    module = scene_module(block.scene)
    name = f"{block.scene}_{block.dims}d"
    block_work = os.path.join(work_dir, name)
    block_out = os.path.join(out_dir, name)
    setups = [make_setup(block, m, n, h, os.path.join(block_work, run_slug(m, n, h))) for m, n, h in block.runs]
    print(f"== {block.scene} ({block.dims}D): {len(setups)} runs, t_max = {setups[0].tmax:g}", flush=True)
    if estimate:
        print_estimate(block, setups)
    ic_dir = os.path.join(block_work, "ics")
    params_of = {s.slug: planned_params(s, ic_path(ic_dir, s)) for s in setups}
    done = {s.slug for s in setups if reuse and finished_before(s, params_of[s.slug])}
    ics = write_ics(block, setups, ic_dir, keep={(s.N, s.hdx) for s in setups if s.slug in done})
    ic_of = {(r["N"], r["hdx"]): r["path"] for r in ics}
    builds = {}
    for setup in setups:
        if setup.method not in builds:
            keep = all(s.slug in done for s in setups if s.method == setup.method)
            print(f"  building {setup.method} ..." if not keep else f"  {setup.method}: reusing its binary",
                  flush=True)
            builds[setup.method] = build_method(setup, os.path.join(block_work, "bin"), keep=keep)
    runs = []
    for k, setup in enumerate(setups, 1):
        exe = builds[setup.method]["executable"]
        params = write_run_files(setup, ic_of[(setup.N, setup.hdx)])
        doing = "finished before: reusing it" if setup.slug in done else f"running on {setup.nranks} rank(s) ..."
        print(f"  [{k}/{len(setups)}] {setup.label}: {doing}", flush=True)
        status, error, seconds, cmd, reused = execute_run(setup, exe, params, timeout, reuse)
        metrics, analysis_error = (None, "")
        if os.path.exists(os.path.join(setup.output_dir, "run_summary.json")) or status == "ok":
            metrics, analysis_error = analyse_run(setup, exe)
        kept = keep_run_files(setup, os.path.join(block_out, "runs", setup.slug))
        cost = ""
        if metrics and metrics.get("updates_per_cpu_second"):
            cost = (f", {metrics['steps']} steps, {metrics['cpu_seconds']:.1f} CPU s, "
                    f"{metrics['updates_per_cpu_second']:.3g} updates per core-second")
        print(f"      {status}{' (reused)' if reused else ''} in {seconds:.1f} s{cost}"
              + (f"\n      {error.splitlines()[0]}" if error else "")
              + (f"\n      analysis failed: {analysis_error}" if analysis_error else ""), flush=True)
        runs.append({"label": setup.label, "slug": setup.slug, "method": setup.method, "N": setup.N,
                     "hdx": setup.hdx, "dims": setup.dims, "nranks": setup.nranks, "tmax": setup.tmax,
                     "status": status, "error": error, "analysis_error": analysis_error,
                     "reused": reused, "seconds": seconds, "command": " ".join(cmd),
                     "ic": ic_of[(setup.N, setup.hdx)], "params_text": params,
                     "run_dir": setup.run_dir, "output_dir": setup.output_dir,
                     "report_files": kept, "metrics": metrics})
    figures, run_figures, tables = scene_outputs(module, runs, os.path.join(block_out, "figures"))
    figures = [(caption, os.path.relpath(path, out_dir) if path else None) for caption, path in figures]
    run_figures = [(caption, os.path.relpath(path, out_dir)) for caption, path in run_figures]
    return {"scene": block.scene, "name": name, "dims": block.dims, "tmax": setups[0].tmax,
            "kernel": block.kernel, "nranks": block.nranks, "surface_tension": block.surface_tension,
            "options": block.options, "ics": ics, "builds": builds, "runs": runs,
            "figures": figures, "run_figures": run_figures, "tables": tables, "scene_doc": (module.__doc__ or "").strip()}


def scene_outputs(module, runs, fig_dir):
    """Return (figures, run_figures, tables): the scene's comparison figures, each run's own
    figure, and the scene's tables.

    Figures come from module.compare_figures(runs, fig_dir) when the scene has it, plus the
    kinetic-energy figure every scene gets; run_figures are each run's metrics["figure"]
    (copied into fig_dir, shown side by side); tables from module.compare_tables(runs). Runs
    without metrics are left out. A failing figure is reported as a caption with the error."""
    os.makedirs(fig_dir, exist_ok=True)
    done = [(r["label"], r["output_dir"], r["metrics"]) for r in runs if r["metrics"]]
    figures, run_figures, tables = [], [], []
    if done and hasattr(module, "compare_figures"):
        try:
            figures.extend(module.compare_figures(done, fig_dir))
        except Exception as err:  # noqa: BLE001 - the report says what failed
            figures.append((f"compare_figures failed: {type(err).__name__}: {err}", None))
    for run in runs:
        path = (run["metrics"] or {}).get("figure")
        if path and os.path.exists(path):
            target = os.path.join(fig_dir, f"{run['slug']}_{os.path.basename(path)}")
            shutil.copyfile(path, target)
            run_figures.append((f"{run['label']}: {os.path.basename(path)}", target))
    if done and hasattr(module, "compare_tables"):
        tables.extend(module.compare_tables(done))
    figures.append(report.fig_kinetic_energy(done, os.path.join(fig_dir, "kinetic_energy.png")))
    return figures, run_figures, tables


def run_comparison(blocks, out_dir, work=None, timeout=None, reuse=False, command=None, estimate=True):
    """Run every Block and write the report; return the comparison record."""
    out_dir = os.path.abspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    work_dir = work_dir_for(out_dir, work)
    started = time.time()
    record = {"command": command or "", "started": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
              "git": report.git_info(), "machine": report.machine_info(), "work_dir": work_dir,
              "blocks": []}
    for block in blocks:
        if block.scene not in SCENES:
            print(f"== {block.scene}: not a registered scene here (known: {', '.join(SCENES)}); skipped",
                  flush=True)
            record["blocks"].append({"scene": block.scene, "name": block.scene, "skipped":
                                     f"scene {block.scene!r} is not registered in benchmarks.scenes"})
            continue
        record["blocks"].append(compare_block(block, out_dir, work_dir, timeout, reuse, estimate))
    record["seconds"] = time.time() - started
    with open(os.path.join(out_dir, "comparison.json"), "w") as f:
        json.dump(record, f, indent=1, default=_json_default)
        f.write("\n")
    report.write_report(out_dir, record)
    return record


def _json_default(value):
    """JSON encoder fallback: numpy scalars and arrays, tuples."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if dataclasses.is_dataclass(value):
        return dataclasses.asdict(value)
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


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
        held = sorted(glob.glob(os.path.join(work_dir_for(os.path.abspath(out), args.work), "*", "*", "output", "*")))
        if held:
            raise RuntimeError(f"the work folder holds earlier runs ({os.path.dirname(os.path.dirname(held[0]))}, "
                               f"...); pass --reuse to keep or resume them, or --force to replace them")
    record = run_comparison(blocks, out, work=args.work, timeout=args.timeout, reuse=args.reuse,
                            command=canonical_command(args), estimate=not args.no_estimate)
    failed = [r["label"] for b in record["blocks"] for r in b.get("runs", []) if r["status"] != "ok"]
    if args.verbose:  # the metrics are in each run's metrics.json and in comparison.json
        for run in (r for b in record["blocks"] for r in b.get("runs", [])):
            print(f"{run['label']}:\n{json.dumps(run['metrics'], indent=2, default=_json_default)}")
    print(f"report: {os.path.join(os.path.abspath(out), 'report.html')}")
    print(f"        {os.path.join(os.path.abspath(out), 'report.md')}")
    if failed:
        print(f"failed runs: {', '.join(failed)}", file=sys.stderr)
        return 3
    return 0
