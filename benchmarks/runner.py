"""Drive one benchmark run: Config.sh, build, IC, parameters, mpirun, metrics.json.

The steps are separate functions so that comparisons and sweeps can reuse them.
"""

import json
import os
import shutil

from analysis.conservation import drifts
from analysis.snapshot import read_summary
from ics.gizmo_hdf5 import write_particles
from ics.kernels import DEFAULT_KERNEL

from .build import build, config_text
from .launch import mpirun_command, run_logged
from .params import params_text, write_params
from .run_setup import METHOD_FLAGS, RunSetup, default_run_dir
from .scenes import scene_module


def make_setup(scene, method, N=None, dims=2, hdx=1.5, kernel=DEFAULT_KERNEL, nranks=1,
               run_dir=None, tmax=None, extra_flags=(), threads=1, restart_every=0.0):
    """Return a RunSetup, filling N, tmax and run_dir from the scene's defaults."""
    if method not in METHOD_FLAGS:
        raise ValueError(f"unknown method {method!r}; known: {', '.join(METHOD_FLAGS)}")
    module = scene_module(scene)
    n = module.DEFAULT_N if N is None else int(N)
    return RunSetup(
        scene=scene, method=method, N=n, dims=int(dims), hdx=float(hdx), kernel=int(kernel),
        nranks=int(nranks),
        run_dir=os.path.abspath(run_dir or default_run_dir(scene, method, dims, n)),
        tmax=float(module.DEFAULT_TMAX if tmax is None else tmax),
        extra_flags=tuple(extra_flags), threads=int(threads), restart_every=float(restart_every),
    )


def run_flags(setup):
    """Return the Config.sh flags: method, dimension, periodic box, kernel, scene's own."""
    base = [METHOD_FLAGS[setup.method], f"BOX_SPATIAL_DIMENSION={setup.dims}",
            "BOX_PERIODIC", f"KERNEL_FUNCTION={setup.kernel}"]
    flags = base + scene_module(setup.scene).flags(setup)
    return flags + [f for f in setup.extra_flags if f not in flags]


def run_params(setup):
    """Return the parameter-file tags: the scene's, plus InitCondFile and OutputDir."""
    params = {"InitCondFile": os.path.join(setup.run_dir, "ic.hdf5"),
              "OutputDir": setup.output_dir,
              "TimeLimitCPU": 0,            # engine tags a scene may override
              "CpuTimeBetRestartFile": setup.restart_every}
    params.update(scene_module(setup.scene).params(setup))
    return params


def prepare(setup, flags=run_flags, params=run_params, make_ic=None):
    """Write Config.sh, build, write ic.hdf5 and params.txt; return (executable, params).

    flags, params, make_ic: functions of the setup giving the Config.sh flags, the tags and
    the IC particles (default: the scene's own; benchmarks.variant passes altered ones)."""
    os.makedirs(setup.run_dir, exist_ok=True)
    text = config_text(flags(setup))
    with open(os.path.join(setup.run_dir, "Config.sh"), "w") as f:
        f.write(text)
    executable = build(text)
    particles = make_ic(setup) if make_ic else scene_module(setup.scene).make_ic(setup)
    write_particles(os.path.join(setup.run_dir, "ic.hdf5"), particles)
    params_file = os.path.join(setup.run_dir, "params.txt")
    write_params(params_file, params(setup))
    return executable, params_file


def execute(setup, executable, params_file, timeout=None, resume=False):
    """Run the binary under mpirun with a fresh OutputDir (resume: from the restart files
    in the OutputDir, as `mfmsph params.txt 1`, keeping what is there); raise if it fails."""
    if not resume:
        shutil.rmtree(setup.output_dir, ignore_errors=True)
    cmd = mpirun_command(executable, params_file, setup.nranks, setup.threads, resume=resume)
    log = os.path.join(setup.run_dir, "run.log")
    if resume and os.path.exists(log):  # keep the first part's log beside the new one
        os.replace(log, log + ".before_resume")
    run_logged(cmd, log, cwd=setup.run_dir, timeout=timeout,
               env={"OMP_NUM_THREADS": str(setup.threads)})
    summary_path = os.path.join(setup.output_dir, "run_summary.json")
    if not os.path.exists(summary_path):
        raise RuntimeError(f"{' '.join(cmd)} exited 0 but wrote no {summary_path}")
    status = read_summary(setup.output_dir).get("status")
    if status != "ok":
        raise RuntimeError(f"run_summary.json status is {status!r} (see {log})")


def cost_metrics(summary):
    """Return the cost figures of run_summary.json plus updates_per_cpu_second."""
    keys = ("n_particles", "nranks", "steps", "particle_updates", "wall_seconds",
            "cpu_seconds", "max_rss_bytes")
    metrics = {key: summary.get(key) for key in keys}
    cpu, updates = summary.get("cpu_seconds") or 0.0, summary.get("particle_updates")
    metrics["updates_per_cpu_second"] = updates / cpu if updates and cpu > 0 else None
    return metrics


def collect_metrics(setup, executable):
    """Return the metrics dict: setup, cost, conservation drifts and the scene's metrics."""
    metrics = {"scene": setup.scene, "method": setup.method, "dims": setup.dims,
               "N": setup.N, "hdx": setup.hdx, "kernel": setup.kernel, "tmax": setup.tmax,
               "executable": executable, "config_flags": run_flags(setup)}
    metrics.update(cost_metrics(read_summary(setup.output_dir)))
    metrics.update(drifts(setup.output_dir))
    metrics.update(scene_module(setup.scene).analyse(setup.output_dir, setup))
    return metrics


def resumable(setup):
    """True when `setup`'s OutputDir holds restart files of a run that did not finish."""
    if not os.path.exists(os.path.join(setup.output_dir, "restartfiles", "restart.0")):
        return False
    try:
        return read_summary(setup.output_dir).get("status") != "ok"
    except (OSError, ValueError):
        return True  # killed before it wrote a summary


def finished(setup):
    """True when `setup`'s OutputDir holds a finished run of the params.txt the setup writes
    (its analysis may not have run: the driver was stopped)."""
    try:
        done = read_summary(setup.output_dir).get("status") == "ok"
        with open(os.path.join(setup.run_dir, "params.txt")) as f:
            same = f.read() == params_text(run_params(setup))
    except (OSError, ValueError):
        return False
    return done and same


def earlier_run(run_dir):
    """What of an earlier run the run folder holds: a non-empty output/, params.txt, metrics.json, run.log."""
    held = []
    output = os.path.join(run_dir, "output")
    if os.path.isdir(output) and os.listdir(output):
        held.append("output/")
    return held + [name for name in ("params.txt", "metrics.json", "run.log")
                   if os.path.exists(os.path.join(run_dir, name))]


def refuse_earlier_run(run_dir):
    """Raise RuntimeError when run_dir holds an earlier run (the tools' --reuse or --force decide)."""
    held = earlier_run(run_dir)
    if held:
        raise RuntimeError(f"run folder {run_dir} holds an earlier run ({', '.join(held)}); pass --reuse to keep "
                           "or resume it, or --force to replace it")


def run_scene(setup, timeout=None, resume=False, force=True):
    """Prepare, run and analyse `setup`; write run_dir/metrics.json and return the metrics.

    resume: a finished run of the same params.txt is only analysed; where the OutputDir
    holds the restart files of an unfinished one, it is continued (`mfmsph params.txt 1`)
    instead of started over. force=False (the command lines without --force): a fresh run
    refuses a run folder that holds an earlier run instead of replacing it."""
    if resume and finished(setup):
        executable = build(config_text(run_flags(setup)))
        print(f"   finished earlier, analysing {setup.output_dir}", flush=True)
    elif resume and resumable(setup):
        executable = build(config_text(run_flags(setup)))
        params_file = os.path.join(setup.run_dir, "params.txt")
        print(f"   resuming from {os.path.join(setup.output_dir, 'restartfiles')}", flush=True)
        execute(setup, executable, params_file, timeout=timeout, resume=True)
    else:
        if not (force or resume):
            refuse_earlier_run(setup.run_dir)
        executable, params_file = prepare(setup)
        execute(setup, executable, params_file, timeout=timeout)
    metrics = collect_metrics(setup, executable)
    write_metrics(setup, metrics)
    return metrics


def write_metrics(setup, metrics):
    """Write metrics to run_dir/metrics.json."""
    with open(os.path.join(setup.run_dir, "metrics.json"), "w") as f:
        json.dump(metrics, f, indent=2)
        f.write("\n")
