"""`python -m benchmarks perf --scaling [--out DIR] [--quick] [--pairs k]`: wall-time
speed-up of 2 OpenMP threads and of 2 MPI ranks over one core on the perf suite's 2D cases,
written as DIR/perf_scaling.json and .md (default DIR: benchmarks/results/perf_scaling, or
perf_scaling_quick with --quick).

One binary per case, the working tree built with the case's Config.sh plus OPENMP, so that
the three layouts differ only in how the work is split: 1 rank x 1 thread, 1 rank x 2
threads, 2 ranks x 1 thread (`mpirun --bind-to none`). The layouts run in rounds (one of
each per round, `pairs` rounds), so that a change in the machine's load falls on all alike;
per layout the median wall seconds of its rounds, per round the speed-up over that round's
one-core run, and their median and range. Wall time is what the speed-up is about, and wall
time is what other jobs disturb: the load average before and after every run is recorded,
and a figure taken with the load above one says nothing about the code.

Beside the measured 2-rank speed-up, what the decomposition allows before any message
(benchmarks/scaling_model.py): the one-core runs' phase times scaled by the work the busier
rank keeps of each phase (its pair work from benchmarks/rank_pairs.py, its ghosts as the 2-rank
runs counted them).

The answers: the final snapshot of 2 threads must be bitwise that of 1 thread (the cell
colouring keeps every particle's sums in one order); that of 2 ranks is compared by the
largest position and velocity difference (a rank boundary changes the order of sums).
"""

import os
import shlex
import shutil
import statistics

import numpy as np

from analysis.snapshot import list_snapshots, read_snapshot, read_summary
from ics.gizmo_hdf5 import write_particles

from .build import build, config_text
from .launch import mpirun_command, run_logged
from .params import write_params
from .paths import REPO_ROOT
from .perf_baseline import CASES_2D as CASES, compare_snapshots, fmt, loadavg, revisions
from .provenance import machine
from .rank_pairs import case_pair_work
from .records import save_report
from .runner import make_setup, run_flags, run_params
from .scaling_model import case_bound
from .scenes import scene_module

LAYOUTS = {"1x1": (1, 1), "1x2": (1, 2), "2x1": (2, 1), "2jobs": (1, 1)}
"""name: (ranks, threads per rank). "2jobs" is the machine's ceiling: two independent one-core runs
at once, whose throughput over one run alone (2 x wall 1x1 / wall of the pair) is what 2 cores
give perfectly parallel work here, with their shared caches, memory bandwidth and whatever the
virtual machine maps its two vCPUs onto."""
SPEEDUPS = ("1x2", "2x1", "2jobs")
TARGETS = {"1x2": 1.85, "2x1": 1.9}
"""Issue #15's wall-time speed-ups over one core (2 threads, 2 ranks; quiet machine)."""


def prepare_case(outdir, name, spec):
    """IC, Config.sh (with OPENMP), the binary and one parameter file per layout."""
    scene, method, dims, N, tmax = spec
    setup = make_setup(scene, method, N=N, dims=dims, tmax=tmax, run_dir=os.path.join(outdir, "runs", name))
    os.makedirs(setup.run_dir, exist_ok=True)
    flags = list(run_flags(setup))
    if "OPENMP" not in flags:
        flags.append("OPENMP")
    text = config_text(flags)
    with open(os.path.join(setup.run_dir, "Config.sh"), "w") as f:
        f.write(text)
    write_particles(os.path.join(setup.run_dir, "ic.hdf5"), scene_module(scene).make_ic(setup))
    exe = build(text, root=REPO_ROOT)
    params = {}
    for name in [*LAYOUTS, "2jobs_b"]:
        tags = run_params(setup)
        tags["OutputDir"] = os.path.join(setup.run_dir, "output_" + name)
        params[name] = os.path.join(setup.run_dir, f"params_{name}.txt")
        write_params(params[name], tags)
    return setup, exe, params


def finished(setup, name):
    """The run summary of output_<name>, which must say the run finished."""
    s = read_summary(os.path.join(setup.run_dir, "output_" + name))
    if s.get("status") != "ok":
        raise RuntimeError(f"{name} run of {setup.run_dir}: status {s.get('status')!r}")
    return s


def run_once(setup, exe, params, layout, k):
    """One timed run of a layout (for "2jobs" the pair of runs at once); its record (wall s: of the
    slower of a pair, CPU s, steps, load before/after)."""
    nranks, threads = LAYOUTS[layout]
    names = [layout, "2jobs_b"] if layout == "2jobs" else [layout]
    for name in names:
        shutil.rmtree(os.path.join(setup.run_dir, "output_" + name), ignore_errors=True)
    cmds = [shlex.join(mpirun_command(exe, params[name], nranks)) for name in names]
    before = loadavg()
    run_logged(["sh", "-c", " & ".join(cmds) + " & wait"],
               os.path.join(setup.run_dir, f"run_{layout}_{k}.log"), cwd=setup.run_dir,
               env={"OMP_NUM_THREADS": str(threads)})
    after = loadavg()
    s = [finished(setup, name) for name in names]
    return {"layout": layout, "round": k, "wall_seconds": max(x["wall_seconds"] for x in s),
            "cpu_seconds": sum(x["cpu_seconds"] for x in s), "steps": s[0]["steps"],
            "n_particles": s[0]["n_particles"], "load_before": before, "load_after": after,
            "phase_seconds": s[0].get("phase_seconds"), "ghosts_per_step": s[0].get("ghosts_per_step")}


def final_snapshot(setup, layout):
    """The last snapshot of a layout's run, sorted by particle ID."""
    return read_snapshot(list_snapshots(os.path.join(setup.run_dir, "output_" + layout))[-1])


def answers(setup):
    """Bitwise equality of 2 threads with 1 thread; largest differences of 2 ranks from 1."""
    one, two_threads, two_ranks = (final_snapshot(setup, layout) for layout in ("1x1", "1x2", "2x1"))
    keys = ("Coordinates", "Velocities", "Masses", "Density")
    ranks = compare_snapshots(one, two_ranks, setup.N)
    return {"threads_bitwise_equal": all(np.array_equal(one[k], two_threads[k]) for k in keys if k in one),
            "ranks_max_position_difference_over_dx": ranks["max_position_difference_over_dx"],
            "ranks_max_velocity_difference_over_umax": ranks["max_velocity_difference_over_umax"]}


def summarise(runs):
    """Median wall seconds per layout and the per-round speed-ups over one core."""
    wall = {layout: [r["wall_seconds"] for r in sorted(runs, key=lambda r: r["round"]) if r["layout"] == layout]
            for layout in LAYOUTS}
    out = {"wall_seconds": wall, "wall_seconds_median": {k: statistics.median(v) for k, v in wall.items() if v}}
    for layout in SPEEDUPS:
        work = 2 if layout == "2jobs" else 1
        s = [work * a / b for a, b in zip(wall["1x1"], wall[layout]) if b > 0]
        out[f"speedup_{layout}"] = s
        out[f"speedup_{layout}_median"] = statistics.median(s) if s else None
    loads = [v for r in runs for v in (r["load_before"], r["load_after"]) if v is not None]
    out["load_min"], out["load_max"] = (min(loads), max(loads)) if loads else (None, None)
    return out


def markdown(result):
    """The Markdown table of a scaling measurement."""
    m = result["machine"]
    lines = [f"# mfmsph parallel speed-up on 2 cores ({'quick' if result['quick'] else 'full'})", "",
             f"Machine: {m['cpu']}, {m['cores']} cores ({m['platform']}). Revision {result['revision']['new']}"
             f"{' plus uncommitted changes' if result['revision']['new_has_uncommitted_changes'] else ''}.",
             f"Command: `{result['command']}`. One OPENMP binary per case; layouts 1 rank x 1 thread, 1 x 2 "
             f"threads, 2 ranks x 1, and two independent 1 x 1 runs at once (the machine's ceiling), in "
             f"{result['pairs']} rounds; speed-up = wall seconds of the round's 1 x 1 run over the layout's "
             "(for the two runs: twice that over the slower one's; median, range). Load: 1-minute load average "
             "before and after each run (min-max).", "",
             "| case | particles | steps | wall s 1x1 | 2 threads | target | 2 ranks | target | 2-rank bound | "
             "2 runs at once | load | 2 threads = 1 thread | 2 ranks vs 1 (dx/dx, du/u) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, c in result["cases"].items():
        if "error" in c:
            lines.append(f"| {name} | failed: {c['error'][:80]} |" + " |" * 11)
            continue
        a = c["answers"]

        def spread(layout):
            s = c.get(f"speedup_{layout}")
            return f"**{fmt(c[f'speedup_{layout}_median'])}** ({fmt(min(s))}-{fmt(max(s))})" if s else "–"

        lines.append(f"| {name} | {c['n_particles']} | {c['steps']} | {fmt(c['wall_seconds_median']['1x1'])} | "
                     f"{spread('1x2')} | {TARGETS['1x2']} | {spread('2x1')} | {TARGETS['2x1']} | "
                     f"{fmt((c.get('rank_bound') or {}).get('speedup_bound_2_ranks'))} | {spread('2jobs')} | "
                     f"{fmt(c['load_min'])}-{fmt(c['load_max'])} | "
                     f"{'bitwise' if a['threads_bitwise_equal'] else 'DIFFERENT'} | "
                     f"{a['ranks_max_position_difference_over_dx']:.1e}, "
                     f"{a['ranks_max_velocity_difference_over_umax']:.1e} |")
    return "\n".join(lines) + "\n"


def command(args):
    """Build, run every case's layouts in rounds, write the JSON and Markdown."""
    outdir = args.out or os.path.join(REPO_ROOT, "benchmarks", "results",
                                      "perf_scaling" + ("_quick" if args.quick else ""))
    os.makedirs(outdir, exist_ok=True)
    pairs = max(args.pairs, 1 if args.quick else 3)
    names = args.cases.split(",") if args.cases else list(CASES)
    result = {"quick": args.quick, "pairs": pairs, "machine": machine(), "revision": revisions("HEAD"),
              "command": "python -m benchmarks perf --scaling" + (" --quick" if args.quick else "")
              + (f" --pairs {args.pairs}" if args.pairs != 3 else ""), "cases": {}}
    for name in names:
        if name not in CASES:
            raise ValueError(f"--cases: unknown 2D case {name!r} (known: {', '.join(CASES)})")
        full, quick = CASES[name]
        spec = full[:3] + quick if args.quick else full
        try:
            setup, exe, params = prepare_case(outdir, name, spec)
            runs = [run_once(setup, exe, params, layout, k) for k in range(pairs) for layout in LAYOUTS]
            case = {"scene": spec[0], "method": spec[1], "N": spec[3], "tmax": spec[4],
                    "n_particles": runs[0]["n_particles"], "steps": runs[0]["steps"], "runs": runs,
                    **summarise(runs), "answers": answers(setup),
                    "rank_bound": case_bound(runs, case_pair_work(setup))}
        except (RuntimeError, ValueError, OSError, IndexError) as err:
            case = {"error": str(err).splitlines()[0]}
        result["cases"][name] = case
        print(f"{name}: 2 threads {fmt(case.get('speedup_1x2_median'))}, 2 ranks "
              f"{fmt(case.get('speedup_2x1_median'))}", flush=True)
    save_report(outdir, "perf_scaling", result, markdown(result))
    return 0
