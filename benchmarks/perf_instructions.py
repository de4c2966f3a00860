"""`python -m benchmarks.perf_instructions --baseline REV [--cases a,b] [--out DIR]`: the
instructions each perf case executes, counted by valgrind (cachegrind, no cache model), for git
revision REV and for the working tree, on short runs of the perf suite's cases; written as
DIR/perf_instructions.json and .md (default DIR: benchmarks/results/perf_instructions_vs_<REV>).

Why: on the shared 2-core VMs, CPU seconds of one binary vary by 20-40 % from run to run (a
noisy neighbour), so a change of a few per cent takes many alternating pairs to see. The
number of instructions does not vary at all: it is the same on every run of the same binary
and input. It is not a speed (memory stalls and vector widths are not in it), so the speed
claims stay with `perf --baseline`; this says, exactly, how much work a change removed.

Each case is the perf suite's own (`perf_baseline.CASES`: scene, method, size) run to the short
time of SHORT_TMAX (a few steps), both binaries at once (the counts do not depend on the load),
built with the same Config.sh as `perf --baseline` builds them. The final snapshots of the two
are compared as there (bitwise or how far apart). Needs valgrind on the PATH.
"""

import argparse
import os
import re
import shutil
import subprocess

from analysis.snapshot import list_snapshots, read_snapshot, read_summary

from .paths import REPO_ROOT
from .perf_baseline import CASES, baseline_tree, compare_snapshots, difference_text, prepare_case, revisions
from .provenance import machine
from .records import save_report

SHORT_TMAX = {"shear_wave_2d_mfm": 3e-3, "shear_wave_2d_sph": 3e-3, "kh_jet_2d_mfm": 5e-6, "kh_jet_2d_sph": 5e-6,
              "shear_wave_3d_mfm": 8e-4, "shear_wave_3d_sph": 8e-4}
"""Simulated time of each case's counted run: ~10 steps in 2D, ~1-2 in 3D (valgrind runs ~50x slower)."""

VALGRIND = ["valgrind", "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null"]


def instructions(log_text):
    """The instruction count ('I refs') of a cachegrind log; None where it has none."""
    m = re.search(r"I\s+refs:\s+([\d,]+)", log_text)
    return int(m.group(1).replace(",", "")) if m else None


def count_case(outdir, name, roots):
    """Both sides of case `name` ({side: source tree} roots), counted at once; returns its record."""
    spec = CASES[name][0][:4] + (SHORT_TMAX[name],)
    setup, exes, params = prepare_case(outdir, name, spec, roots)
    procs, logs = {}, {}
    for side in ("baseline", "new"):
        shutil.rmtree(os.path.join(setup.run_dir, "output_" + side), ignore_errors=True)
        logs[side] = os.path.join(setup.run_dir, f"cachegrind_{side}.log")
        procs[side] = subprocess.Popen([*VALGRIND, f"--log-file={logs[side]}", exes[side], params[side]],
                                       cwd=setup.run_dir, env=dict(os.environ, OMP_NUM_THREADS="1"),
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    record = {"scene": spec[0], "method": spec[1], "dims": spec[2], "N": spec[3], "tmax": spec[4]}
    for side, p in procs.items():
        rc = p.wait()
        summary = read_summary(os.path.join(setup.run_dir, "output_" + side))
        with open(logs[side]) as f:
            count = instructions(f.read())
        if rc != 0 or summary.get("status") != "ok" or count is None:
            raise RuntimeError(f"{side} run of {name} under valgrind: exit {rc}, status {summary.get('status')!r}, "
                               f"log {logs[side]}")
        record[f"instructions_{side}"] = count
        record[f"steps_{side}"] = summary["steps"]
        record["n_particles"] = summary["n_particles"]
    record["ratio"] = record["instructions_baseline"] / record["instructions_new"]
    snaps = {side: read_snapshot(list_snapshots(os.path.join(setup.run_dir, "output_" + side))[-1])
             for side in ("baseline", "new")}
    record["difference"] = compare_snapshots(snaps["baseline"], snaps["new"], setup.N)
    return record


def markdown(result):
    """The Markdown table of an instruction count."""
    rev, m = result["revisions"], result["machine"]
    lines = [f"# Instructions against {rev['baseline'][:10]}", "",
             f"Machine: {m['cpu']} ({m['platform']}). Baseline {rev['baseline']}; new {rev['new']}"
             f"{' plus uncommitted changes' if rev['new_has_uncommitted_changes'] else ''}.",
             f"Command: `{result['command']}`. Instructions executed by the whole process (valgrind "
             "cachegrind, I refs), one rank, one thread, the perf cases run to the short time below; "
             "ratio = baseline / new. Not a speed: the speed is `perf --baseline`'s.", "",
             "| case | particles | time | steps | instructions baseline | instructions new | ratio | "
             "final snapshots |", "|---|---|---|---|---|---|---|---|"]
    for name, c in result["cases"].items():
        if "error" in c:
            lines.append(f"| {name} | failed: {c['error'][:80]} |" + " |" * 6)
            continue
        same = difference_text(c["difference"])
        lines.append(f"| {name} | {c['n_particles']} | {c['tmax']:g} | {c['steps_baseline']}/{c['steps_new']} | "
                     f"{c['instructions_baseline']:.4g} | {c['instructions_new']:.4g} | **{c['ratio']:.3f}** | "
                     f"{same} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m benchmarks.perf_instructions", description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="git revision to count against")
    ap.add_argument("--cases", help="comma-separated perf cases (default: all)")
    ap.add_argument("--out", help="output folder (default benchmarks/results/perf_instructions_vs_<REV>)")
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        print("error: python -m benchmarks.perf_instructions needs valgrind (apt-get install valgrind)")
        return 2
    names = args.cases.split(",") if args.cases else list(CASES)
    unknown = [n for n in names if n not in CASES]
    if unknown:
        print(f"error: --cases: unknown case(s) {', '.join(unknown)}; the cases are {', '.join(CASES)}")
        return 2
    revs = revisions(args.baseline)  # a bad REV fails here, before anything is written
    roots = {"baseline": baseline_tree(revs["baseline"]), "new": REPO_ROOT}
    outdir = args.out or os.path.join(REPO_ROOT, "benchmarks", "results", f"perf_instructions_vs_{args.baseline}")
    os.makedirs(outdir, exist_ok=True)
    result = {"machine": machine(), "revisions": revs, "cases": {},
              "command": f"python -m benchmarks.perf_instructions --baseline {args.baseline}"
              + (f" --cases {args.cases}" if args.cases else "")}
    for name in names:
        try:
            result["cases"][name] = count_case(outdir, name, roots)
        except (RuntimeError, ValueError, OSError, IndexError) as err:
            result["cases"][name] = {"error": str(err).splitlines()[0]}
        print(f"{name}: ratio {result['cases'][name].get('ratio', float('nan')):.3f}", flush=True)
    save_report(outdir, "perf_instructions", result, markdown(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
