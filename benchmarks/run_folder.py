"""What a run folder holds of an earlier run, and the refusals that keep it (benchmarks.runner)."""

import os

from analysis.snapshot import read_summary

from .params import params_differences


def read_text(path):
    """The text of a file, or None when it cannot be read."""
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return None


def summary_status(output_dir):
    """run_summary.json's status in output_dir, or None when there is none."""
    try:
        return read_summary(output_dir).get("status")
    except (OSError, ValueError):
        return None


def earlier_run(run_dir):
    """What of an earlier run the run folder holds: a non-empty output/, params.txt, metrics.json, run.log."""
    output = os.path.join(run_dir, "output")
    held = ["output/"] if os.path.isdir(output) and os.listdir(output) else []
    return held + [n for n in ("params.txt", "metrics.json", "run.log") if os.path.exists(os.path.join(run_dir, n))]


def refuse_earlier_run(run_dir):
    """Raise RuntimeError when run_dir holds an earlier run (the tools' --reuse or --force decide)."""
    held = earlier_run(run_dir)
    if held:
        raise RuntimeError(f"run folder {run_dir} holds an earlier run ({', '.join(held)}); pass --reuse to keep "
                           "or resume it, or --force to replace it")


def refuse_other_run(spec, params):
    """Under --reuse, raise RuntimeError when the run folder holds an earlier run of other
    parameters: reuse keeps runs, it never replaces one (that is --force), least of all a long
    run cut short whose restart files a changed parameter would otherwise throw away. The same
    run's folder (failed, or cut short without restart files) is not refused: it runs again."""
    held = earlier_run(spec.run_dir)
    if not held:
        return
    folder = spec.run_dir
    started = read_text(os.path.join(folder, "params.started")) or read_text(os.path.join(folder, "params.txt"))
    differs = params_differences(started, params)
    if started is not None and not differs:
        return  # this very run, failed or cut short without restart files: it runs again
    raise RuntimeError(f"run folder {folder} holds an earlier run ({', '.join(held)}) of other parameters "
                       f"({'; '.join(differs[:4]) or 'no parameter file'}); --reuse keeps it and does not run "
                       "this one: run with the parameters it started with to resume it, or pass --force "
                       "(without --reuse) to replace it")
