"""Why a run failed, as the engine states it in OutputDir/run_summary.json.

The engine writes a key "failure": null for a run that did not fail, else
    {"kind": "nonfinite" | "timestep_floor" | "stopped" | "error", "step": int, "time": float,
     "particle_id": int | null, "quantity": str | null, "value": float | null, "message": str}
(nonfinite: a non-finite value of `quantity` on particle `particle_id`; timestep_floor: a step
below MinSizeTimestep or one that cannot advance the run, `value` the step; stopped: SIGTERM,
SIGINT or TimeLimitCPU ended it with a restart written; error: anything else). read_failure
is the one place the benchmark commands learn a failure's cause: they never parse stderr.
"""

import json
import os
import warnings

from analysis.snapshot import list_snapshots, read_conservation, read_snapshot

KINDS = ("nonfinite", "timestep_floor", "stopped", "error")
"""The failure kinds the engine writes."""
FIELDS = ("kind", "step", "time", "particle_id", "quantity", "value", "message")
"""The keys of a failure record."""


def failure_record(kind, message, **known):
    """Return a failure dict with every key of FIELDS (None where unknown)."""
    record = dict.fromkeys(FIELDS)
    record.update(known, kind=kind, message=message)
    return record


def read_failure(outdir, failed, log_tail=""):
    """Return the failure record of the run whose OutputDir is `outdir`, or None when it did not fail.

    failed: whether the run failed by its exit status or summary status (a run killed before it
    wrote run_summary.json has failed). The engine's "failure" key decides where present.
    Fallback, only for run folders written before the engine stated its failures (and for runs
    killed from outside, which leave no summary): a summary status "interrupted ..." (a restart
    written) is kind "stopped", any other failed run kind "error" with the log's tail as message;
    no cause is read out of the log's text."""
    summary = None
    try:
        with open(os.path.join(outdir, "run_summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        pass
    if summary is not None and "failure" in summary:
        stated = summary["failure"]
        if stated is None:
            return failure_record("error", _tail_message(log_tail)) if failed else None
        if not isinstance(stated, dict) or stated.get("kind") not in KINDS:
            raise ValueError(f"{outdir}/run_summary.json: failure {stated!r} is not one of the kinds {KINDS}")
        return failure_record(stated["kind"], str(stated.get("message") or ""),
                              **{k: stated.get(k) for k in FIELDS if k not in ("kind", "message")})
    if summary is not None and str(summary.get("status", "")).startswith("interrupted"):
        return failure_record("stopped", summary["status"], step=summary.get("steps"))
    return failure_record("error", _tail_message(log_tail)) if failed else None


def _tail_message(log_tail):
    """The message of a failure the engine did not state: the log's last lines."""
    return log_tail.strip() or "no run_summary.json failure and an empty log"


def describe(failure):
    """Return one line on a failure: what, where and when (or the engine's message)."""
    if not failure:
        return ""
    where = f"step {failure['step']}, t = {failure['time']:.4g}: " if failure.get("step") is not None \
        and failure.get("time") is not None else ""
    kind = failure.get("kind")
    if kind == "nonfinite":
        return f"{where}particle ID {failure.get('particle_id')} non-finite {failure.get('quantity')}"
    if kind == "timestep_floor" and failure.get("value") is not None:
        return f"{where}dt = {failure['value']:.3g} below the floor"
    text = (failure.get("message") or kind or "").strip().splitlines()
    return (where + (text[-1] if kind == "error" and text else (text[0] if text else "")))[:160]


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
