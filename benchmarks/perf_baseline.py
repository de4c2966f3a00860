"""`python -m benchmarks perf --baseline REV [--out DIR] [--quick] [--pairs k] [--march X]`: CPU seconds
to the same simulated time of the working tree against git revision REV, measured in one
run of this command, written as DIR/perf_vs_baseline.json and .md (default DIR:
benchmarks/results/perf_vs_<REV>[_<X>], or perf_vs_<REV>[_<X>]_quick with --quick).

REV is checked out in a git worktree under build/perf_baseline/<REV> and built there with
the same Config.sh text as the working tree (benchmarks/build.py, one binary per text and
tree). Each case writes one IC and one parameter file set, then runs the two binaries
alternately, REV first (REV, new, REV, new, ...; `pairs` pairs), so that a change in the
machine's load falls on both alike. Per case: CPU seconds of each run (whole process,
run_summary.json), the ratio REV/new of each pair and their median and range, the load
average before and after every run, and how far the final snapshots of the two binaries
lie apart (max |x_new - x_REV| / dx and max |u_new - u_REV| / max |u_REV|). Each side's
instruction set (the -march its binary was built for) is recorded too: each tree builds with its
own Makefile, and a ratio includes what a change of that default gives; `--march X` builds both for
X instead (`OPT="-O3 -march=X"`), so that the ratio is the code's alone. Timings on a shared
machine are noisy: the ratio of one pair is only as good as the load it ran under.
"""

import os
import statistics
import subprocess

import numpy as np

from analysis.snapshot import list_snapshots, read_snapshot, read_summary
from ics.gizmo_hdf5 import write_particles

from .build import build, config_text, instruction_set
from .launch import mpirun_command, run_logged
from .params import write_params
from .paths import REPO_ROOT
from .provenance import load_average, machine
from .records import save_report
from .runner import make_setup, run_flags, run_params
from .scenes import scene_module

# name: (scene, method, dims, N, tmax) at full size, and (N, tmax) at --quick size
CASES = {
    "shear_wave_2d_mfm": (("shear_wave", "mfm", 2, 128, 0.02), (32, 0.01)),
    "shear_wave_2d_sph": (("shear_wave", "sph", 2, 128, 0.02), (32, 0.01)),
    "kh_jet_2d_mfm": (("kh_jet", "mfm", 2, 48, 50e-6), (24, 5e-6)),
    "kh_jet_2d_sph": (("kh_jet", "sph", 2, 48, 50e-6), (24, 5e-6)),
    "shear_wave_3d_mfm": (("shear_wave", "mfm", 3, 48, 0.02), (12, 0.01)),
    "shear_wave_3d_sph": (("shear_wave", "sph", 3, 48, 0.02), (12, 0.01)),
}
CASES_2D = {name: sizes for name, sizes in CASES.items() if sizes[0][2] == 2}
"""The 2D cases, those of `perf --scaling` and benchmarks/rank_pairs.py."""
TARGETS = {"shear_wave_2d_mfm": 2.0, "shear_wave_2d_sph": 1.6, "kh_jet_2d_mfm": 2.0, "kh_jet_2d_sph": 1.6,
           "shear_wave_3d_mfm": 2.0, "shear_wave_3d_sph": 1.6}
"""Speed-up targets of issue #15 (CPU seconds of REV over the working tree's)."""


def git(args, cwd=REPO_ROOT):
    """Output of `git args` in cwd, stripped; raises RuntimeError when git fails."""
    done = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"git {' '.join(args)} failed: {done.stderr.strip()}")
    return done.stdout.strip()


def revisions(rev):
    """Full hashes of REV and of the working tree's HEAD, and whether the tree has changes."""
    dirty = git(["status", "--porcelain", "--untracked-files=no"]) != ""
    return {"baseline": git(["rev-parse", "--verify", rev + "^{commit}"]), "new": git(["rev-parse", "HEAD"]),
            "new_has_uncommitted_changes": dirty}


def baseline_tree(full_rev):
    """A git worktree of full_rev under build/perf_baseline/<rev> (made once, reused)."""
    path = os.path.join(REPO_ROOT, "build", "perf_baseline", full_rev[:12])
    if not os.path.exists(os.path.join(path, "Makefile")):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        git(["worktree", "add", "--detach", path, full_rev])
    return path


def plan(cases, pairs):
    """The order of the runs: for each case REV, new, REV, new, ... (`pairs` pairs)."""
    return [(name, side, k) for name in cases for k in range(pairs) for side in ("baseline", "new")]


def loadavg():
    """The 1-minute load average, or None where the system does not say."""
    load = load_average()
    return load[0] if load else None


def prepare_case(outdir, name, spec, roots, march=None):
    """IC, Config.sh and one parameter file per side of a case; the binaries of both trees.
    Returns (setup, {side: executable}, {side: params file})."""
    scene, method, dims, N, tmax = spec
    setup = make_setup(scene, method, N=N, dims=dims, tmax=tmax, run_dir=os.path.join(outdir, "runs", name))
    os.makedirs(setup.run_dir, exist_ok=True)
    text = config_text(run_flags(setup))
    with open(os.path.join(setup.run_dir, "Config.sh"), "w") as f:
        f.write(text)
    write_particles(os.path.join(setup.run_dir, "ic.hdf5"), scene_module(scene).make_ic(setup))
    exes, params = {}, {}
    for side, root in roots.items():
        exes[side] = build(text, root=root, march=march)
        tags = run_params(setup)
        tags["OutputDir"] = os.path.join(setup.run_dir, "output_" + side)
        params[side] = os.path.join(setup.run_dir, f"params_{side}.txt")
        write_params(params[side], tags)
    return setup, exes, params


def run_once(setup, exe, params_file, side, k):
    """One timed run; returns its record (CPU s, wall s, steps, end time, load before/after)."""
    outdir = os.path.join(setup.run_dir, "output_" + side)
    subprocess.run(["rm", "-rf", outdir], check=True)
    before = loadavg()
    run_logged(mpirun_command(exe, params_file, 1), os.path.join(setup.run_dir, f"run_{side}_{k}.log"),
               cwd=setup.run_dir, env={"OMP_NUM_THREADS": "1"})
    after = loadavg()
    s = read_summary(outdir)
    if s.get("status") != "ok":
        raise RuntimeError(f"{side} run of {setup.run_dir}: status {s.get('status')!r}")
    return {"side": side, "pair": k, "cpu_seconds": s["cpu_seconds"], "wall_seconds": s["wall_seconds"],
            "steps": s["steps"], "n_particles": s["n_particles"], "max_rss_bytes": s.get("max_rss_bytes"),
            "particle_updates": s.get("particle_updates"),
            "load_before": before, "load_after": after}


def compare_snapshots(ref, other, N):
    """How far snapshot `other` lies from `ref`: max |dx| over the spacing (box / N, periodic
    images), max |du| over ref's largest speed, and whether positions and velocities are bitwise
    equal."""
    spacing = ref["box_size"] / N
    dx = np.abs(other["Coordinates"] - ref["Coordinates"])
    dx = np.minimum(dx, ref["box_size"] - dx)  # periodic images
    umax = float(np.max(np.abs(ref["Velocities"]))) or 1.0
    return {"max_position_difference_over_dx": float(np.max(dx)) / spacing,
            "max_velocity_difference_over_umax": float(np.max(np.abs(other["Velocities"] - ref["Velocities"]))) / umax,
            "bitwise_equal": bool(np.array_equal(other["Coordinates"], ref["Coordinates"])
                                  and np.array_equal(other["Velocities"], ref["Velocities"]))}


def snapshot_difference(setup):
    """compare_snapshots of the two sides' final snapshots (the baseline the reference)."""
    snaps = {side: read_snapshot(list_snapshots(os.path.join(setup.run_dir, "output_" + side))[-1])
             for side in ("baseline", "new")}
    b, n = snaps["baseline"], snaps["new"]
    return {"time_baseline": b["time"], "time_new": n["time"], **compare_snapshots(b, n, setup.N)}


def summarise(runs):
    """Per-case figures from its run records: median CPU s of each side, the ratio
    baseline/new of each pair with its median and range, the load average range; and the ratio of
    the engines' own wall seconds (from the end of their set-up, run_summary's wall_seconds), which
    leaves out what a short case's whole-process CPU seconds carry of MPI_Init and the IC."""
    def per_side(key):
        return {side: [r[key] for r in sorted(runs, key=lambda r: r["pair"]) if r["side"] == side]
                for side in ("baseline", "new")}

    cpu, wall = per_side("cpu_seconds"), per_side("wall_seconds")
    ratios = [b / n for b, n in zip(cpu["baseline"], cpu["new"]) if n > 0]
    loop = [b / n for b, n in zip(wall["baseline"], wall["new"]) if n > 0]
    loads = [v for r in runs for v in (r["load_before"], r["load_after"]) if v is not None]
    steps = {side: sorted({r["steps"] for r in runs if r["side"] == side}) for side in ("baseline", "new")}
    return {"cpu_seconds_baseline": cpu["baseline"], "cpu_seconds_new": cpu["new"],
            "cpu_seconds_baseline_median": statistics.median(cpu["baseline"]) if cpu["baseline"] else None,
            "cpu_seconds_new_median": statistics.median(cpu["new"]) if cpu["new"] else None,
            "ratios": ratios, "ratio_median": statistics.median(ratios) if ratios else None,
            "ratio_min": min(ratios) if ratios else None, "ratio_max": max(ratios) if ratios else None,
            "load_min": min(loads) if loads else None, "load_max": max(loads) if loads else None,
            "steps": steps, "loop_ratios": loop, "loop_ratio_median": statistics.median(loop) if loop else None}


def fmt(x, spec=".2f"):
    """x formatted, or a dash for None."""
    return "–" if x is None else format(x, spec)


def difference_text(d):
    """A table cell for compare_snapshots' record d: bitwise equal, or how far apart (a dash for none)."""
    if not d:
        return "–"
    if d.get("bitwise_equal"):
        return "bitwise equal"
    return (f"max dx/dx {d.get('max_position_difference_over_dx', float('nan')):.1e}, "
            f"du/u {d.get('max_velocity_difference_over_umax', float('nan')):.1e}")


def instruction_sets_text(result):
    """Each side's -march over the cases ("baseline x86-64-v2, new x86-64-v3"), "unknown" where a
    binary does not say (or a run from before the field)."""
    sets = {}
    for c in result["cases"].values():
        for side, march in c.get("instruction_set", {}).items():
            sets.setdefault(side, set()).add(march or "unknown")
    return ", ".join(f"{side} {'/'.join(sorted(v))}" for side, v in sorted(sets.items())) or "unknown"


def markdown(result):
    """The Markdown table of a baseline comparison."""
    rev = result["revisions"]
    m = result["machine"]
    lines = [f"# mfmsph speed against {rev['baseline'][:10]} ({'quick' if result['quick'] else 'full'})", "",
             f"Machine: {m['cpu']}, {m['cores']} cores ({m['platform']}).",
             f"Baseline {rev['baseline']}; new {rev['new']}"
             f"{' plus uncommitted changes' if rev['new_has_uncommitted_changes'] else ''}.",
             f"Instruction sets (-march of the builds): {instruction_sets_text(result)}.",
             f"Command: `{result['command']}`. One rank, one thread; CPU seconds of the whole process to the "
             f"same simulated time; runs alternate baseline, new ({result['pairs']} pairs); ratio = baseline / new "
             "of each pair. Load: 1-minute load average before and after each run (min-max). Engine loop: the "
             "median ratio of the engines' wall seconds from the end of their set-up (MPI_Init and the IC left "
             "out).", "",
             "| case | particles | steps | CPU s baseline | CPU s new | ratio (median) | ratio range | target | "
             "load | final snapshots | engine loop |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, c in result["cases"].items():
        if "error" in c:
            lines.append(f"| {name} | failed: {c['error'][:80]} |" + " |" * 9)
            continue
        same = difference_text(c.get("difference", {}))
        steps = "/".join(str(s) for s in sorted(set(c["steps"]["baseline"]) | set(c["steps"]["new"])))
        lines.append(f"| {name} | {c['n_particles']} | {steps} | {fmt(c['cpu_seconds_baseline_median'])} | "
                     f"{fmt(c['cpu_seconds_new_median'])} | **{fmt(c['ratio_median'])}** | "
                     f"{fmt(c['ratio_min'])}-{fmt(c['ratio_max'])} | {fmt(TARGETS.get(name), '.1f')} | "
                     f"{fmt(c['load_min'])}-{fmt(c['load_max'])} | {same} | {fmt(c.get('loop_ratio_median'))} |")
    return "\n".join(lines) + "\n"


def out_folder(args):
    """The --out folder, by default benchmarks/results/perf_vs_<rev> (perf_vs_<rev>_quick with
    --quick, so that a smoke run does not overwrite the full result)."""
    march = getattr(args, "march", None)
    name = f"perf_vs_{args.baseline}" + (f"_{march}" if march else "") + ("_quick" if args.quick else "")
    return args.out or os.path.join(REPO_ROOT, "benchmarks", "results", name)


def command(args):
    """Build both trees, run every case alternately, write the JSON and Markdown."""
    revs = revisions(args.baseline)  # a bad REV fails here, before anything is written
    outdir = out_folder(args)
    os.makedirs(outdir, exist_ok=True)
    roots = {"baseline": baseline_tree(revs["baseline"]), "new": REPO_ROOT}
    pairs = max(args.pairs, 1 if args.quick else 3)
    names = args.cases.split(",") if args.cases else list(CASES)
    march = getattr(args, "march", None)
    result = {"quick": args.quick, "pairs": pairs, "machine": machine(), "revisions": revs, "march": march,
              "command": f"python -m benchmarks perf --baseline {args.baseline}" + (" --quick" if args.quick else "")
              + (f" --pairs {args.pairs}" if args.pairs != 3 else "") + (f" --march {march}" if march else "")
              + (f" --cases {args.cases}" if args.cases else ""),
              "cases": {}}
    for name in names:
        full, quick = CASES[name]
        spec = full[:3] + quick if args.quick else full
        try:
            setup, exes, params = prepare_case(outdir, name, spec, roots, march)
            runs = [run_once(setup, exes[side], params[side], side, k) for _, side, k in plan([name], pairs)]
            case = {"scene": spec[0], "method": spec[1], "dims": spec[2], "N": spec[3], "tmax": spec[4],
                    "n_particles": runs[0]["n_particles"], "runs": runs, **summarise(runs)}
            case["difference"] = snapshot_difference(setup)
            case["instruction_set"] = {side: instruction_set(exe) for side, exe in exes.items()}
        except (RuntimeError, ValueError, OSError, IndexError) as err:
            case = {"error": str(err).splitlines()[0]}
        result["cases"][name] = case
        print(f"{name}: ratio {fmt(case.get('ratio_median'))}", flush=True)
    save_report(outdir, "perf_vs_baseline", result, markdown(result))
    return 0
