"""A scene run with some of its settings changed, and what became of the run.

The tradeoff and stability commands push scenes away from the values their modules fix
(CourantFac, sound speeds, densities, viscosities, optional physics) without editing the
scenes: flags(setup), params(setup) and make_ic(setup) are called as usual and a
VariantSetup's changes are laid on top of what they return:
  set_params   tag -> value; None removes the tag (e.g. PhaseDynamicViscosity when the
               build leaves VISCOSITY out),
  drop_flags   Config.sh flags (names, before any '=') taken out of the build,
  mass_scale   phase -> factor on that phase's IC masses (a phase at another reference
               density on the same lattice).
run_variant() runs one such setup and returns an outcome dict instead of raising, so that a
command running many setups records a failure and goes on: the engine's exit status, the
first 'error:' line of its log, the step, particle ID and quantity it names, and whether
what the run wrote before it stopped can still be read.
"""

import os
import re
import shutil
import warnings
from dataclasses import dataclass, field

from analysis.snapshot import list_snapshots, read_conservation, read_snapshot, read_summary

from .compare import SceneSetup
from .launch import MPI_ENV, log_tail, mpirun_command, run_watched
from . import runner
from .runner import collect_metrics, run_flags, run_params
from .scenes import scene_module

NONFINITE = re.compile(r"step (\d+), t = ([^:]+): particle ID (\d+) has a non-finite ([a-z ]+?) \(")
"""The engine's message for a non-finite value (src/driver.c check_finite): step, time, ID, quantity."""
DT_FLOOR = re.compile(r"step (\d+), t = ([^:]+): the time step (\S+) fell below MinSizeTimestep")
"""The engine's message for a step below MinSizeTimestep: step, time, step size."""
STOPPED = re.compile(r"stopped at step (\d+), t = (\S+) \((?:signal|TimeLimitCPU)\)")
"""The engine's line when TimeLimitCPU stopped it (a restart is written)."""


def work_dir(out_dir, results_dir):
    """Return the folder for the runs of a command writing into out_dir:
    results_dir/runs/<out_dir relative to results_dir, '/' as '_'> when out_dir lies under
    results_dir (benchmarks/results, whose runs/ git ignores), else out_dir/runs."""
    out_dir = os.path.abspath(out_dir)
    results_dir = os.path.abspath(results_dir)
    if os.path.commonpath([out_dir, results_dir]) == results_dir and out_dir != results_dir:
        return os.path.join(results_dir, "runs", os.path.relpath(out_dir, results_dir).replace(os.sep, "_"))
    return os.path.join(out_dir, "runs")


@dataclass
class VariantSetup(SceneSetup):
    """A SceneSetup plus changes laid over the scene's parameters, flags and IC masses."""

    set_params: dict = field(default_factory=dict)
    drop_flags: tuple = ()
    mass_scale: dict = field(default_factory=dict)


def variant_flags(setup):
    """Return the run's Config.sh flags: the scene's, less setup.drop_flags."""
    drop = set(getattr(setup, "drop_flags", ()) or ())
    return [f for f in run_flags(setup) if f.split("=", 1)[0] not in drop]


def variant_params(setup):
    """Return the run's parameter tags: the scene's, with setup.set_params laid over them."""
    params = run_params(setup)
    for tag, value in (getattr(setup, "set_params", None) or {}).items():
        if value is None:
            params.pop(tag, None)
        else:
            params[tag] = value
    return params


def variant_ic(setup):
    """Return the scene's IC particles with setup.mass_scale applied per phase."""
    particles = scene_module(setup.scene).make_ic(setup)
    for phase, factor in (getattr(setup, "mass_scale", None) or {}).items():
        particles.mass[particles.phase == int(phase)] *= float(factor)
    return particles


def prepare(setup):
    """Write Config.sh, build, write ic.hdf5 and params.txt of the variant; return (executable, params file)."""
    return runner.prepare(setup, variant_flags, variant_params, variant_ic)


def engine_failure(log_text):
    """Return what the engine's log says about a failure: the first 'error:' line and, when
    it names them, the step, time, particle ID and quantity (non-finite) or step size (floor)."""
    error = next((line[len("error: "):].strip() for line in log_text.splitlines()
                  if line.startswith("error: ")), None)
    info = {"message": error}
    match = NONFINITE.search(log_text)
    if match:
        info.update(kind="non-finite", step=int(match.group(1)), time=float(match.group(2)),
                    particle_id=int(match.group(3)), quantity=match.group(4))
        return info
    match = DT_FLOOR.search(log_text)
    if match:
        info.update(kind="time-step floor", step=int(match.group(1)), time=float(match.group(2)),
                    dt=float(match.group(3)))
        return info
    match = STOPPED.search(log_text)
    if match:
        info.update(kind="time limit", step=int(match.group(1)), time=float(match.group(2)))
        return info
    info["kind"] = "error" if error else None
    return info


def outputs_intact(outdir):
    """Check that what a run wrote can be read back: every snapshot (the failure snapshot too),
    conservation.txt, no half-written *.tmp file. Returns {"intact", "snapshots" (regular ones
    read back), "conservation_rows", "failure_snapshot" (path or None), "problems"}."""
    problems = []
    names = os.listdir(outdir)
    paths = list_snapshots(outdir)
    failed = sorted(os.path.join(outdir, n) for n in names if n.startswith("snapshot_failed_"))
    for path in paths + failed:
        try:
            read_snapshot(path)
        except (OSError, KeyError, ValueError) as err:
            problems.append(f"{os.path.basename(path)}: {err}")
    rows = None
    try:
        with warnings.catch_warnings():  # a run that failed at step 0 has a header and no rows
            warnings.simplefilter("ignore", UserWarning)
            rows = len(read_conservation(outdir)["step"])
    except (OSError, ValueError) as err:
        problems.append(f"conservation.txt: {err}")
    problems += [f"{n} was left behind" for n in names if n.endswith(".tmp")]
    return {"intact": not problems, "snapshots": len(paths), "conservation_rows": rows,
            "failure_snapshot": failed[0] if failed else None, "problems": problems}


def run_variant(setup, timeout=None, analyse=True):
    """Prepare and run `setup`; return the outcome dict (never raises for a failed run).

    Keys: status ("ok", "failed", "timeout", "build failed", "analysis failed"), exit (the
    mpirun exit status), failure (engine_failure of the log, None when ok), outputs
    (outputs_intact), summary (run_summary.json or None), metrics (collect_metrics of a
    finished run when analyse, else None), log (path), log_tail."""
    outcome = {"status": None, "exit": None, "failure": None, "outputs": None, "summary": None,
               "metrics": None, "log": os.path.join(setup.run_dir, "run.log"), "log_tail": ""}
    try:
        executable, params_file = prepare(setup)
    except (RuntimeError, ValueError) as err:
        outcome.update(status="build failed", failure={"kind": "build", "message": str(err).splitlines()[0]},
                       log_tail=str(err))
        return outcome
    shutil.rmtree(setup.output_dir, ignore_errors=True)
    cmd = mpirun_command(executable, params_file, setup.nranks, setup.threads)
    env = dict(os.environ, **MPI_ENV, OMP_NUM_THREADS=str(setup.threads))
    # the exit status, None when killed at the timeout; the log's path and live progress are shown
    outcome["exit"] = run_watched(cmd, outcome["log"], cwd=setup.run_dir, env=env, timeout=timeout)
    with open(outcome["log"], errors="replace") as f:
        text = f.read()
    outcome["log_tail"] = log_tail(outcome["log"], 15)
    summary_path = os.path.join(setup.output_dir, "run_summary.json")
    outcome["summary"] = read_summary(setup.output_dir) if os.path.exists(summary_path) else None
    outcome["outputs"] = outputs_intact(setup.output_dir) if os.path.isdir(setup.output_dir) else None
    status = (outcome["summary"] or {}).get("status")
    if outcome["exit"] == 0 and status == "ok":
        outcome["status"] = "ok"
    else:
        outcome["failure"] = engine_failure(text)
        if outcome["exit"] is None:
            outcome["failure"].update(kind="time limit", message=f"killed after {timeout} s")
        timed_out = outcome["exit"] is None or outcome["failure"]["kind"] == "time limit"
        outcome["status"] = "timeout" if timed_out else "failed"
        return outcome
    if analyse:
        try:
            outcome["metrics"] = collect_metrics(setup, executable)
            outcome["metrics"]["config_flags"] = variant_flags(setup)
        except (RuntimeError, ValueError, KeyError, IndexError, FloatingPointError) as err:
            outcome.update(status="analysis failed", failure={"kind": "analysis", "message": str(err)})
    return outcome
