"""Measured speeds of today's code for the cost estimates (benchmarks.presets).

    python -m benchmarks.rates [--steps-2d 2000] [--steps-3d 40]

runs every (scene, dimension, method, h/dx) of the paper-scale presets at a moderate size (2D
N = 100, 3D N = 32) for a fixed number of steps on one rank, and writes each run's metrics,
Config.sh and params.txt to benchmarks/results/rates/<scene>_<d>d_<method>_hdx<h/dx>/, with
rates.json and rates.md (machine, load average, git revision). The estimates take their
rate from this folder before any other committed run, so rerunning this command after a
speed-up is what puts the new speed into every estimate. A rate is the machine's: the 2-core
AMD EPYC and Intel Xeon development VMs differ about 2x per core, and the folder says which
one measured it.
"""

import argparse
import json
import os
import sys

from .paths import RESULTS_DIR, REPO_ROOT, portable_json
from .provenance import git_info, load_average, machine
from .runner import make_setup, run_scene

RATES_DIR = os.path.join(RESULTS_DIR, "rates")
"""Where the measured rates live; benchmarks.presets reads them first."""
RATE_N = {2: 100, 3: 32}
"""Particles per side of a rate run: the 2D paper runs' smallest committed size, and a 3D box
big enough that ghosts are a small share."""
RATE_RUNS = [("kh_jet", 2, "mfm", 1.5), ("kh_jet", 2, "sph", 1.5), ("kh_jet", 2, "sph", 2.0),
             ("kh_jet", 2, "sph", 3.0), ("kh_jet", 3, "mfm", 1.5), ("kh_jet", 3, "sph", 1.5)]
"""(scene, dims, method, h/dx) of the paper-scale presets (paper_kh2d_N200/N300, paper_kh3d_N200)."""
KEPT = ("metrics.json", "Config.sh", "params.txt")
"""Files of a rate run that are committed (never snapshots)."""


def rate_name(scene, dims, method, hdx):
    """Folder name of one rate run."""
    return f"{scene}_{dims}d_{method}_hdx{hdx:g}"


def measure(scene, dims, method, hdx, steps, work, out=RATES_DIR, revision=None):
    """Run one rate run of `steps` steps of the engine's first step size; return its rate record
    (revision: the tree's, taken before any run wrote into the results; default now)."""
    from .presets import time_step

    N = RATE_N[dims]
    setup = make_setup(scene, method, N=N, dims=dims, hdx=hdx, nranks=1,
                       run_dir=os.path.join(work, rate_name(scene, dims, method, hdx)))
    dt, _, _ = time_step(setup)
    setup = setup.replace(tmax=steps * dt)
    setup = setup.replace(options_update={"snapshot_interval": setup.tmax})
    load_before = load_average()
    metrics = run_scene(setup)
    load_after = load_average()
    folder = os.path.join(out, rate_name(scene, dims, method, hdx))
    os.makedirs(folder, exist_ok=True)
    for name in KEPT:
        src = os.path.join(setup.run_dir, name)
        if name == "metrics.json":
            with open(src) as f:
                m = json.load(f)
            m.pop("executable", None)
            with open(os.path.join(folder, name), "w") as f:
                json.dump(portable_json(m), f, indent=2)
        else:  # the run folder's absolute path written as RUN_DIR, as in the other committed configs
            with open(src) as f:
                text = f.read().replace(setup.run_dir, "RUN_DIR")
            with open(os.path.join(folder, name), "w") as f:
                f.write(text)
    return {"run": rate_name(scene, dims, method, hdx), "scene": scene, "dims": dims, "method": method,
            "hdx": hdx, "N": N, "steps": metrics.get("steps"), "n_particles": metrics.get("n_particles"),
            "cpu_seconds": metrics.get("cpu_seconds"), "updates_per_cpu_second": metrics.get("updates_per_cpu_second"),
            "load_before": load_before, "load_after": load_after, "status": metrics.get("status", "ok"),
            "revision": revision or git_info(REPO_ROOT)["describe"], "cpu": machine()["cpu"]}


def write_tables(records, out=RATES_DIR, argv=(), git=None):
    """Write rates.json and rates.md: the records of this command, and those of earlier ones
    that it did not rerun (by run name), in RATE_RUNS order."""
    path = os.path.join(out, "rates.json")
    if os.path.exists(path):
        with open(path) as f:
            earlier = {r["run"]: r for r in json.load(f).get("runs", [])}
        new = {r["run"] for r in records}
        order = [rate_name(*r) for r in RATE_RUNS]
        records = sorted(records + [r for n, r in earlier.items() if n not in new],
                         key=lambda r: order.index(r["run"]) if r["run"] in order else len(order))
    info = {"command": "python -m benchmarks.rates " + " ".join(argv), "machine": machine(),
            "git": git or git_info(REPO_ROOT), "runs": records}
    with open(path, "w") as f:
        json.dump(portable_json(info), f, indent=2)
    lines = ["# Measured speeds for the cost estimates", "",
             f"Command: `{info['command'].strip()}`; machine: {info['machine']['cpu']}, "
             f"{info['machine']['cores']} cores; revision {info['git']['describe']} (each row's own below). One rank, one thread; "
             "rate = particle updates per CPU second of the whole run (start-up included).", "",
             "| run | particles | steps | CPU s | updates per CPU s | load (before, after) | revision, CPU |",
             "|---|---|---|---|---|---|---|"]
    for r in records:
        lb, la = (f"{x[0]:.1f}" if x else "?" for x in (r["load_before"], r["load_after"]))
        lines.append(f"| {r['run']} | {r['n_particles']} | {r['steps']} | {r['cpu_seconds']:.1f} | "
                     f"{r['updates_per_cpu_second']:.3g} | {lb}, {la} | {r['revision']}, {r['cpu']} |")
    with open(os.path.join(out, "rates.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv=None):
    """Measure every rate run and write the folder."""
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(prog="python -m benchmarks.rates", description=__doc__.split("\n\n")[1])
    parser.add_argument("--steps-2d", type=int, default=2000, help="steps of a 2D rate run")
    parser.add_argument("--steps-3d", type=int, default=40, help="steps of a 3D rate run")
    parser.add_argument("--out", default=RATES_DIR, help="folder of the rates (default benchmarks/results/rates)")
    parser.add_argument("--only", default=None, help="comma-separated run names (default all)")
    args = parser.parse_args(argv)
    work = os.path.join(REPO_ROOT, "build", "rates")
    git = git_info(REPO_ROOT)  # before the runs write their records into the results
    records = []
    for scene, dims, method, hdx in RATE_RUNS:
        if args.only and rate_name(scene, dims, method, hdx) not in args.only.split(","):
            continue
        steps = args.steps_2d if dims == 2 else args.steps_3d
        print(f"== {rate_name(scene, dims, method, hdx)}: {steps} steps at N = {RATE_N[dims]}", flush=True)
        records.append(measure(scene, dims, method, hdx, steps, work, args.out, git["describe"]))
    write_tables(records, args.out, argv, git)
    print(f"wrote {os.path.join(args.out, 'rates.md')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
