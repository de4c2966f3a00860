"""Running a comparison: each Block's shared ICs, pinned binaries and runs (benchmarks.runner),
the scene's figures and tables, and the record the report is rendered from.

DIR holds only what a report needs (figures, comparison.json, each run's Config.sh, params.txt,
metrics.json, run_summary.json and log tail); the snapshots live in the work folder
(benchmarks.paths.compare_work_dir). A failed run is reported as failed, with its log's tail,
and the others go on.
"""

import dataclasses
import json
import os
import shutil
import time

import numpy as np

from analysis.snapshot import read_snapshot
from ics.gizmo_hdf5 import write_particles

from . import report
from .build import build_pinned, config_text, sha256_file
from .failure import describe
from .paths import checkout_roots, compare_work_dir, portable_json
from .presets import print_estimate
from .provenance import git_info, machine_info
from .runner import make_ic, run, run_flags, state
from .scenes import SCENES, scene_module


def same_particles_but_h(a, b):
    """Return True when two IC files hold the same positions, velocities, masses, phases and IDs."""
    sa, sb = read_snapshot(a), read_snapshot(b)
    keys = ("Coordinates", "Velocities", "Masses", "CompositionType", "ParticleIDs")
    return all(np.array_equal(sa[k], sb[k]) for k in keys)


def write_ics(specs, keep=()):
    """Write each spec's shared IC (one per (N, h/dx)); return a list of IC records.

    ICs whose (N, h/dx) is in `keep` and whose file exists are not rewritten (runs reused from
    before read them). Each record: N, hdx, path, sha256, n_particles, smoothing_length, and for
    h/dx other than the first of its N, same_as_first_but_h (positions, velocities, masses,
    phases, IDs identical)."""
    records, first_of_n = {}, {}
    for spec in specs:
        key = (spec.N, spec.hdx)
        if key in records:
            continue
        path = spec.ic_path
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if not (key in keep and os.path.exists(path)):
            write_particles(path, make_ic(spec))
        snap = read_snapshot(path)
        record = {"N": spec.N, "hdx": spec.hdx, "path": path, "sha256": sha256_file(path),
                  "n_particles": int(len(snap["Masses"])), "smoothing_length": float(snap["SmoothingLength"][0])}
        if spec.N in first_of_n:
            record["same_as_first_but_h"] = same_particles_but_h(first_of_n[spec.N], path)
            if not record["same_as_first_but_h"]:
                raise RuntimeError(f"{path}: the IC at h/dx {spec.hdx:g} differs from {first_of_n[spec.N]} "
                                   "in more than SmoothingLength")
        else:
            first_of_n[spec.N] = path
        records[key] = record
    return list(records.values())


def keep_run_files(spec, report_run_dir, roots, log_lines=30):
    """Copy the run's small files (Config.sh, params.txt, metrics.json, run_summary.json, log
    tail) into the report folder, with `roots` stripped from their paths (benchmarks.paths); return their names.
    conservation.txt (one row per step, MBs for a long run) stays in the work folder."""
    from .launch import log_tail
    from .paths import strip_roots

    os.makedirs(report_run_dir, exist_ok=True)
    kept = []
    for name, src in (("Config.sh", spec.run_dir), ("params.txt", spec.run_dir),
                      ("metrics.json", spec.run_dir), ("run_summary.json", spec.output_dir)):
        path, target = os.path.join(src, name), os.path.join(report_run_dir, name)
        if os.path.exists(path) and os.path.abspath(path) != os.path.abspath(target):
            with open(path) as f:
                text = f.read()
            with open(target, "w") as f:
                f.write(strip_roots(text, roots))
        if os.path.exists(target):
            kept.append(name)
    with open(os.path.join(report_run_dir, "run.log.tail"), "w") as f:
        f.write(strip_roots(log_tail(os.path.join(spec.run_dir, "run.log"), log_lines), roots))
    return kept + ["run.log.tail"]


def kept_binary(specs, states, method, exe):
    """Why the block's pinned binary of `method` at `exe` is used again instead of a new build, or
    "" to build: where every run of the method has finished or resumes from its restart files (a
    resumed run goes on with the code it started with, not with whatever the checkout holds now,
    which may not even read its restart files). A fresh run among them builds the current code."""
    mine = [states[s.slug] for s in specs if s.method == method]
    if not os.access(exe, os.X_OK) or any(st == "fresh" for st in mine):
        return ""
    if "resumable" in mine:
        return f"resuming with the binary its runs started with ({os.path.dirname(exe)}; remove it to rebuild)"
    return "reusing its binary"


def compare_block(block, out_dir, work_dir, timeout=None, reuse=False, estimate=True):
    """Run one Block; return its record for the report (ICs, builds, runs, figures, tables)."""
    from .compare_plan import block_specs

    module = scene_module(block.scene)
    block_out = os.path.join(out_dir, block.name)
    specs = block_specs(block, work_dir)
    print(f"== {block.scene} ({block.dims}D): {len(specs)} runs, t_max = {specs[0].tmax:g}", flush=True)
    if estimate:
        print_estimate(block.scene, specs)
    states = {s.slug: state(s) if reuse else "fresh" for s in specs}
    done = {slug for slug, st in states.items() if st == "finished"}
    ics = write_ics(specs, keep={(s.N, s.hdx) for s in specs if s.slug in done})
    builds = {}
    for spec in specs:
        if spec.method not in builds:
            exe = os.path.join(work_dir, block.name, "bin", spec.method, "mfmsph")
            keep = kept_binary(specs, states, spec.method, exe)
            print(f"  building {spec.method} ..." if not keep else f"  {spec.method}: {keep}", flush=True)
            builds[spec.method] = dict(build_pinned(config_text(run_flags(spec)), exe, keep=bool(keep)),
                                       method=spec.method)
    runs = []
    for k, spec in enumerate(specs, 1):
        doing = "finished before: reusing it" if spec.slug in done else f"running on {spec.nranks} rank(s) ..."
        print(f"  [{k}/{len(specs)}] {spec.label}: {doing}", flush=True)
        started = time.time()
        outcome = run(spec, executable=builds[spec.method]["executable"], reuse=reuse, timeout=timeout,
                      analyse_failed=True)
        seconds = 0.0 if outcome.reused else time.time() - started
        status = "ok" if outcome.status in ("ok", "analysis failed") else "failed"
        error = "" if status == "ok" else (describe(outcome.failure) + "\n" + outcome.log_tail).strip()
        metrics = outcome.metrics
        kept = keep_run_files(spec, os.path.join(block_out, "runs", spec.slug),
                              checkout_roots(work_dir, report_dir=out_dir))
        cost = ""
        if metrics and metrics.get("updates_per_cpu_second"):
            cost = (f", {metrics['steps']} steps, {metrics['cpu_seconds']:.1f} CPU s, "
                    f"{metrics['updates_per_cpu_second']:.3g} updates per core-second")
        print(f"      {status}{' (reused)' if outcome.reused else ''} in {seconds:.1f} s{cost}"
              + (f"\n      {error.splitlines()[0]}" if error else "")
              + (f"\n      analysis failed: {outcome.analysis_error}" if outcome.analysis_error else ""), flush=True)
        with open(os.path.join(spec.run_dir, "params.txt")) as f:
            params = f.read()
        runs.append({"label": spec.label, "slug": spec.slug, "method": spec.method, "N": spec.N,
                     "hdx": spec.hdx, "dims": spec.dims, "nranks": spec.nranks, "tmax": spec.tmax,
                     "status": status, "error": error, "failure": outcome.failure,
                     "analysis_error": outcome.analysis_error, "reused": outcome.reused, "seconds": seconds,
                     "command": " ".join(outcome.command), "ic": spec.ic_path, "params_text": params,
                     "run_dir": spec.run_dir, "output_dir": spec.output_dir, "report_files": kept,
                     "metrics": metrics})
    figures, run_figures, tables = scene_outputs(module, runs, os.path.join(block_out, "figures"))
    figures = [(caption, os.path.relpath(path, out_dir) if path else None) for caption, path in figures]
    run_figures = [(caption, os.path.relpath(path, out_dir)) for caption, path in run_figures]
    return {"scene": block.scene, "name": block.name, "dims": block.dims, "tmax": specs[0].tmax,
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
    for r in runs:
        path = (r["metrics"] or {}).get("figure")
        if path and os.path.exists(path):
            target = os.path.join(fig_dir, f"{r['slug']}_{os.path.basename(path)}")
            shutil.copyfile(path, target)
            run_figures.append((f"{r['label']}: {os.path.basename(path)}", target))
    if done and hasattr(module, "compare_tables"):
        tables.extend(module.compare_tables(done))
    figures.append(report.fig_kinetic_energy(done, os.path.join(fig_dir, "kinetic_energy.png")))
    return figures, run_figures, tables


def run_comparison(blocks, out_dir, work=None, timeout=None, reuse=False, command=None, estimate=True):
    """Run every Block and write comparison.json and the report; return the comparison record."""
    out_dir = os.path.abspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    work_dir = compare_work_dir(out_dir, work)
    started = time.time()
    record = {"command": command or "", "started": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
              "git": git_info(), "machine": machine_info(), "work_dir": work_dir, "blocks": []}
    for block in blocks:
        if block.scene not in SCENES:
            print(f"== {block.scene}: not a registered scene here (known: {', '.join(SCENES)}); skipped", flush=True)
            record["blocks"].append({"scene": block.scene, "name": block.scene, "skipped":
                                     f"scene {block.scene!r} is not registered in benchmarks.scenes"})
            continue
        record["blocks"].append(compare_block(block, out_dir, work_dir, timeout, reuse, estimate))
    record["seconds"] = time.time() - started
    # paths relative to the repository root (or, for a report outside it, to its folder)
    record = portable_json(json.loads(json.dumps(record, default=json_default)), report_dir=out_dir)
    with open(os.path.join(out_dir, "comparison.json"), "w") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
    report.write_report(out_dir, record)
    return record


def json_default(value):
    """JSON encoder fallback: numpy scalars and arrays, dataclasses."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if dataclasses.is_dataclass(value):
        return dataclasses.asdict(value)
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")
