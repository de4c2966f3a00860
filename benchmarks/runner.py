"""The one runner of the benchmark commands: a RunSpec in, a finished, resumed or reused run out.

    prepare   Config.sh, build (benchmarks.build), ic.hdf5 (unless the spec shares an IC),
              params.txt, from the scene's flags, parameters and IC with the spec's changes
    state     what the run folder holds of this very run: "finished" (its params.done is the
              params.txt this spec writes and run_summary.json says ok), "resumable" (restart
              files of an unfinished run of the same parameters: params.started), or "fresh"
    launch    mpirun, fresh or resumed from the restart files (`mfmsph params.txt 1`), with the
              live progress line; returns a RunOutcome (status, failure from run_summary.json)
    run       prepare + reuse/resume + launch + the scene's analysis (metrics.json); never
              raises for a failed run, so a command running many records it and goes on
    run_scene the same, raising RuntimeError on failure (the `run` and `sweep` commands)

Run folders written before the params.started / params.done markers (by `run` and `sweep`)
count as this run when their params.txt is the text this spec writes.
"""

import json
import os
import shutil
from dataclasses import dataclass, field

from analysis.conservation import drifts
from analysis.snapshot import read_summary
from ics.gizmo_hdf5 import write_particles
from ics.kernels import DEFAULT_KERNEL

from .build import build, config_text
from .failure import failure_record, read_failure
from .launch import MPI_ENV, log_tail, mpirun_command, run_watched
from .params import params_text, same_params
from .run_folder import lock_run_folder, read_text as _read, refuse_earlier_run, refuse_other_run, summary_status
from .paths import checkout_roots, default_run_dir, portable_json
from .scenes import scene_module
from .spec import METHOD_FLAGS, RunSpec

LOG_TAIL_LINES = 30
"""Lines of a run's log kept with its outcome."""


def make_setup(scene, method, N=None, dims=2, hdx=1.5, kernel=DEFAULT_KERNEL, nranks=1,
               run_dir=None, tmax=None, **changes):
    """Return a RunSpec, filling N, tmax and run_dir from the scene's defaults; `changes` are
    further RunSpec fields (threads, restart_every, options, set_params, label, ...)."""
    module = scene_module(scene)
    n = module.DEFAULT_N if N is None else int(N)
    return RunSpec(scene=scene, method=method, N=n, dims=int(dims), hdx=float(hdx), kernel=int(kernel),
                   nranks=int(nranks), run_dir=os.path.abspath(run_dir or default_run_dir(scene, method, dims, n)),
                   tmax=float(module.DEFAULT_TMAX if tmax is None else tmax), **changes)


def run_flags(spec):
    """Return the Config.sh flags: method, dimension, periodic box, kernel, the scene's own and
    the spec's extra ones, less spec.drop_flags."""
    base = [METHOD_FLAGS[spec.method], f"BOX_SPATIAL_DIMENSION={spec.dims}",
            "BOX_PERIODIC", f"KERNEL_FUNCTION={spec.kernel}"]
    flags = base + scene_module(spec.scene).flags(spec)
    flags += [f for f in spec.extra_flags if f not in flags]
    drop = set(spec.drop_flags)
    return [f for f in flags if f.split("=", 1)[0] not in drop]


def run_params(spec):
    """Return the parameter-file tags: InitCondFile, OutputDir, the restart tags, the scene's,
    with spec.set_params laid over them (None removes a tag)."""
    params = {"InitCondFile": spec.ic_path, "OutputDir": spec.output_dir,
              "TimeLimitCPU": 0,            # engine tags a scene may override
              "CpuTimeBetRestartFile": spec.restart_every}
    params.update(scene_module(spec.scene).params(spec))
    for tag, value in spec.set_params.items():
        if value is None:
            params.pop(tag, None)
        else:
            params[tag] = value
    return params


def make_ic(spec):
    """Return the scene's IC particles with spec.mass_scale applied per phase."""
    particles = scene_module(spec.scene).make_ic(spec)
    for phase, factor in spec.mass_scale.items():
        particles.mass[particles.phase == int(phase)] *= float(factor)
    return particles


def write_run_files(spec):
    """Write Config.sh and params.txt into the run folder; return the parameter-file text."""
    os.makedirs(spec.run_dir, exist_ok=True)
    with open(os.path.join(spec.run_dir, "Config.sh"), "w") as f:
        f.write(config_text(run_flags(spec)))
    text = params_text(run_params(spec))
    with open(os.path.join(spec.run_dir, "params.txt"), "w") as f:
        f.write(text)
    return text


def prepare(spec, executable=None, write_ic=True):
    """Write Config.sh, build (unless `executable` is given), write ic.hdf5 (unless the spec
    shares an IC or write_ic is False) and params.txt; return (executable, params file)."""
    os.makedirs(spec.run_dir, exist_ok=True)
    executable = executable or build(config_text(run_flags(spec)))
    if spec.ic_file is None and write_ic:
        write_particles(spec.ic_path, make_ic(spec))
    write_run_files(spec)
    return executable, os.path.join(spec.run_dir, "params.txt")


def state(spec, params=None):
    """Return "finished", "resumable" or "fresh": what the run folder holds of the run whose
    parameter file is `params` (default: the text this spec writes)."""
    params = params_text(run_params(spec)) if params is None else params
    folder = spec.run_dir
    marker_done, marker_started = _read(os.path.join(folder, "params.done")), _read(os.path.join(folder, "params.started"))
    legacy = marker_done is None and marker_started is None and same_params(_read(os.path.join(folder, "params.txt")), params)
    status = summary_status(spec.output_dir)
    # params.done is the runner's record of a run that finished; a run whose engine finished (its
    # summary says ok) after starting with these parameters, whose runner was stopped before it
    # wrote that record, finished too (a fresh start would throw hours of it away)
    ended = marker_done is None and same_params(marker_started, params)
    if status == "ok" and (same_params(marker_done, params) or legacy or ended):
        return "finished"
    restart = os.path.exists(os.path.join(spec.output_dir, "restartfiles", "restart.0"))
    if restart and status != "ok" and (same_params(marker_started, params) or legacy):
        return "resumable"
    return "fresh"


@dataclass
class RunOutcome:
    """What became of a run: status ("ok", "failed", "timeout", "build failed", "analysis failed"),
    exit (mpirun's status; None: killed at the timeout or not run), failure (benchmarks.failure
    record, None when ok), summary (run_summary.json or None), metrics (None unless analysed),
    command (argv), reused (finished before, only analysed), resumed, log (path), log_tail."""

    status: str
    exit: int = None
    failure: dict = None
    summary: dict = None
    metrics: dict = None
    command: list = field(default_factory=list)
    reused: bool = False
    resumed: bool = False
    log: str = ""
    log_tail: str = ""
    analysis_error: str = ""


def _mark_done(spec, params):
    """Record in params.done that the run of parameter text `params` finished."""
    with open(os.path.join(spec.run_dir, "params.done"), "w") as f:
        f.write(params)


def launch(spec, executable, resume=False, timeout=None, params=None):
    """Run the binary under mpirun (resume: from the restart files, keeping the OutputDir; else a
    fresh OutputDir); return the RunOutcome. `params`: the parameter-file text, recorded in
    params.started before and params.done after a run that finished ok."""
    params_file = os.path.join(spec.run_dir, "params.txt")
    params = _read(params_file) if params is None else params
    log = os.path.join(spec.run_dir, "run.log")
    done_marker = os.path.join(spec.run_dir, "params.done")
    if os.path.exists(done_marker):
        os.remove(done_marker)
    if resume:
        print(f"      resuming from {os.path.join(spec.output_dir, 'restartfiles')}", flush=True)
        if os.path.exists(log):  # keep the first part's log beside the new one
            os.replace(log, log + ".before_resume")
    else:
        shutil.rmtree(spec.output_dir, ignore_errors=True)
        with open(os.path.join(spec.run_dir, "params.started"), "w") as f:
            f.write(params)
    cmd = mpirun_command(executable, params_file, spec.nranks, spec.threads, resume=resume)
    env = dict(os.environ, **MPI_ENV, OMP_NUM_THREADS=str(spec.threads))
    rc = run_watched(cmd, log, cwd=spec.run_dir, env=env, timeout=timeout)
    outcome = RunOutcome(status="ok", exit=rc, command=cmd, resumed=resume, log=log,
                         log_tail=log_tail(log, LOG_TAIL_LINES))
    outcome.summary = read_summary(spec.output_dir) if summary_status(spec.output_dir) is not None else None
    ok = rc == 0 and (outcome.summary or {}).get("status") == "ok"
    try:
        outcome.failure = read_failure(spec.output_dir, failed=not ok, log_tail=outcome.log_tail)
    except ValueError as err:  # a failure record outside the schema: the run failed, say why
        ok, outcome.failure = False, failure_record("error", str(err))
    if rc is None:
        outcome.failure["message"] = f"killed after {timeout} s\n" + outcome.failure["message"]
    if ok and outcome.failure is None:
        _mark_done(spec, params)
    else:
        stopped = rc is None or (outcome.failure or {}).get("kind") == "stopped"
        outcome.status = "timeout" if stopped else "failed"
    return outcome


def execute(spec, executable, params_file=None, timeout=None, resume=False):
    """Run the prepared spec under mpirun (launch); raise RuntimeError naming the failure."""
    del params_file  # always run_dir/params.txt, written by prepare
    outcome = launch(spec, executable, resume=resume, timeout=timeout)
    if outcome.status != "ok":
        raise RuntimeError(f"{' '.join(outcome.command)}: {outcome.status}: "
                           f"{(outcome.failure or {}).get('message')}\n--- tail of {outcome.log} ---\n{outcome.log_tail}")
    return outcome


def cost_metrics(summary):
    """Return the cost figures of run_summary.json plus updates_per_cpu_second."""
    keys = ("n_particles", "nranks", "steps", "particle_updates", "wall_seconds", "cpu_seconds", "max_rss_bytes")
    metrics = {key: summary.get(key) for key in keys}
    cpu, updates = summary.get("cpu_seconds") or 0.0, summary.get("particle_updates")
    metrics["updates_per_cpu_second"] = updates / cpu if updates and cpu > 0 else None
    return metrics


def collect_metrics(spec, executable):
    """Return the metrics dict: setup, cost, conservation drifts and the scene's metrics."""
    metrics = {"scene": spec.scene, "method": spec.method, "dims": spec.dims, "N": spec.N, "hdx": spec.hdx,
               "kernel": spec.kernel, "tmax": spec.tmax, "executable": executable, "config_flags": run_flags(spec)}
    metrics.update(cost_metrics(read_summary(spec.output_dir)))
    metrics.update(drifts(spec.output_dir))
    metrics.update(scene_module(spec.scene).analyse(spec.output_dir, spec))
    if spec.label:
        metrics["label"] = spec.label
        metrics["options"] = dict(spec.options, surface_tension=spec.surface_tension)
    return metrics


def write_metrics(spec, metrics):
    """Write metrics to run_dir/metrics.json, its paths relative to the repository (it is committed
    where a command keeps its runs beside its report)."""
    record = portable_json(json.loads(json.dumps(metrics, default=float)), checkout_roots(spec.run_dir))
    with open(os.path.join(spec.run_dir, "metrics.json"), "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")


def run(spec, executable=None, reuse=False, force=True, timeout=None, analyse=True, analyse_failed=False,
        write_ic=True):
    """Prepare, run (or reuse / resume) and analyse one spec; return its RunOutcome (never raises
    for a failed build, run or analysis).

    reuse: a finished run of the same parameters is only analysed, an unfinished one with restart
    files resumes; force=False without reuse refuses a run folder holding an earlier run (raises).
    analyse_failed: analyse what a failed run wrote too (a comparison reports it). A run folder that
    another live command holds (its running.lock) is not touched: the outcome is "failed", saying so."""
    try:
        release = lock_run_folder(spec.run_dir)
    except RuntimeError as err:
        return RunOutcome(status="failed", failure={"kind": "error", "message": str(err)}, log_tail=str(err))
    try:
        return _run_locked(spec, executable, reuse, force, timeout, analyse, analyse_failed, write_ic)
    finally:
        release()


def _run_locked(spec, executable, reuse, force, timeout, analyse, analyse_failed, write_ic):
    """run()'s work, with the run folder's lock held."""
    params = params_text(run_params(spec))
    held = state(spec, params) if reuse else "fresh"
    if held == "fresh" and not (force or reuse):
        refuse_earlier_run(spec.run_dir)
    if held == "fresh" and reuse:
        try:
            refuse_other_run(spec, params)
        except RuntimeError as err:
            return RunOutcome(status="failed", failure={"kind": "error", "message": str(err)}, log_tail=str(err))
    try:
        if held == "fresh":
            executable, _ = prepare(spec, executable, write_ic=write_ic)
        else:
            executable = executable or build(config_text(run_flags(spec)))
    except (RuntimeError, ValueError, OSError) as err:
        return RunOutcome(status="build failed", failure={"kind": "error", "message": str(err)}, log_tail=str(err))
    if held == "finished":
        print(f"      finished earlier, analysing {spec.output_dir}", flush=True)
        _mark_done(spec, params)  # where its command stopped before recording it
        outcome = RunOutcome(status="ok", exit=0, reused=True, summary=read_summary(spec.output_dir),
                             command=mpirun_command(executable, os.path.join(spec.run_dir, "params.txt"), spec.nranks),
                             log=os.path.join(spec.run_dir, "run.log"))
    else:
        outcome = launch(spec, executable, resume=held == "resumable", timeout=timeout, params=params)
    if analyse and (outcome.status == "ok" or (analyse_failed and outcome.summary is not None)):
        try:
            outcome.metrics = collect_metrics(spec, executable)
            write_metrics(spec, outcome.metrics)
        except Exception as err:  # noqa: BLE001 - a failed analysis is recorded, the command goes on
            outcome.analysis_error = f"{type(err).__name__}: {err}"
            if outcome.status == "ok":
                outcome.status = "analysis failed"
    return outcome


def run_scene(spec, timeout=None, resume=False, force=True):
    """Run one spec (run(...)) and return its metrics; raise RuntimeError naming the failure."""
    outcome = run(spec, reuse=resume, force=force, timeout=timeout)
    if outcome.status != "ok":
        reason = (outcome.failure or {}).get("message") or outcome.analysis_error or outcome.status
        raise RuntimeError(f"{spec.scene} {spec.method} ({spec.run_dir}): {outcome.status}: {reason}\n"
                           f"--- tail of {outcome.log} ---\n{outcome.log_tail}")
    return outcome.metrics
