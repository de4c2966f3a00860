"""`python -m benchmarks.timebins_gain [--N 100] [--tmax 3e-4] [--methods mfm,sph] [--pairs 3]
[--timing-tmax 3e-5] [--out DIR] [--reuse]`: what individual time steps (Config.sh
INDIVIDUAL_TIMESTEPS) give on the 2D KH jet, and how far they move its answer.

Per method the same IC and parameters run with three binaries' settings:
  global    the build without the flag (one global step);
  binned    the same Config.sh plus INDIVIDUAL_TIMESTEPS;
  global97  the global build with CourantFac 3 % smaller: how much the answer moves when the
            step changes a little, the yardstick for the binned run's difference (the bins'
            base step is 3 % below the smallest, TIMEBINS_MARGIN).
The long runs of a method go side by side (`jobs` at a time, one core each, global and binned
first: CPU seconds inflated alike) to TMAX, then the KH metrics at TMAX (benchmarks/scenes/kh_jet/metrics.py: dissipated kinetic-energy
fraction, interface length over its initial, gas u_y noise) of binned and global97 are compared
with global's. A metric passes where |binned - global| <= max(3 |global97 - global|, floor)
(FLOORS: round-off level of each metric). The speed-up is measured separately, alternating
global and binned runs to TIMING_TMAX one at a time (`pairs` pairs): ratio = global CPU s /
binned CPU s per pair, median and range, with the load average; the particle updates (force
computations of a particle) of each side show the ideal gain. A run that did not end with
status ok gives no number (reported as failed).

Writes DIR/timebins_gain.json and .md (default DIR benchmarks/results/timebins/gain_N<N>) and
per method and side the metrics at TMAX (DIR/<method>_metrics_<side>.json); the runs and their
snapshots stay in WORK (default build/timebins_gain/N<N>), a folder git ignores."""

import argparse
import concurrent.futures
import json
import os
import shutil
import statistics
import sys

from analysis.snapshot import read_summary
from ics.gizmo_hdf5 import write_particles

from .build import build, config_text
from .launch import mpirun_command, run_logged
from .params import write_params
from .paths import REPO_ROOT, portable_json
from .perf_baseline import run_once
from .provenance import machine
from .records import save_report
from .runner import make_setup, run_flags, run_params
from .scenes import scene_module

METRICS = {"energy_dissipated_fraction_final": "kinetic energy dissipated, (E0 - E)/E0",
           "interface_growth_final": "interface length / initial",
           "uy_noise_gas_final": "gas u_y noise RMS (m/s)"}
FLOORS = {"energy_dissipated_fraction_final": 1e-4, "interface_growth_final": 1e-3, "uy_noise_gas_final": 1e-3}
"""Smallest tolerance of each metric: below these the comparison is round-off."""
SIDES = ("global", "binned", "global97")


def prepare(outdir, method, N, tmax, reuse):
    """IC, Config.sh texts and one parameter file per side of one method at end time tmax;
    returns (setup, {side: executable}, {side: params file})."""
    setup = make_setup("kh_jet", method, N=N, dims=2, tmax=tmax, run_dir=os.path.join(outdir, "runs", method))
    os.makedirs(setup.run_dir, exist_ok=True)
    text = config_text(run_flags(setup))
    texts = {"global": text, "binned": text + "INDIVIDUAL_TIMESTEPS\n", "global97": text}
    for side, t in texts.items():
        with open(os.path.join(setup.run_dir, f"Config_{side}.sh"), "w") as f:
            f.write(t)
    ic = os.path.join(setup.run_dir, "ic.hdf5")
    if not (reuse and os.path.exists(ic)):
        write_particles(ic, scene_module("kh_jet").make_ic(setup))
    exes, params = {}, {}
    for side in SIDES:
        exes[side] = build(texts[side])
        tags = run_params(setup)
        tags["OutputDir"] = os.path.join(setup.run_dir, "output_" + side)
        if side == "global97":
            tags["CourantFac"] = 0.97 * float(tags["CourantFac"])
        params[side] = os.path.join(setup.run_dir, f"params_{side}.txt")
        write_params(params[side], tags)
    return setup, exes, params


def finished(outdir):
    """The run summary of a run that ended with status ok, else None."""
    try:
        s = read_summary(outdir)
    except (OSError, ValueError):
        return None
    return s if s.get("status") == "ok" else None


def run_side(setup, exe, params_file, side, reuse, progress):
    """Run one side (kept where --reuse finds it finished); its summary, or raise on failure."""
    outdir = os.path.join(setup.run_dir, "output_" + side)
    if not (reuse and finished(outdir)):
        shutil.rmtree(outdir, ignore_errors=True)  # this tool's own earlier run of the side
        run_logged(mpirun_command(exe, params_file, 1), os.path.join(setup.run_dir, f"run_{side}.log"),
                   cwd=setup.run_dir, env={"OMP_NUM_THREADS": "1"}, progress=progress)
    s = finished(outdir)
    if s is None:
        raise RuntimeError(f"{outdir}: the run did not end with status ok")
    return s


def compare_metrics(metrics):
    """Per metric: each side's value, the differences from global, the tolerance and pass/fail."""
    out = {}
    for key in METRICS:
        g, b, g97 = (metrics[s][key] for s in SIDES)
        tol = max(3.0 * abs(g97 - g), FLOORS[key])
        out[key] = {"global": g, "binned": b, "global97": g97, "binned_minus_global": b - g,
                    "global97_minus_global": g97 - g, "tolerance": tol, "within": abs(b - g) <= tol}
    return out


def timing(outdir, method, N, tmax, pairs):
    """Alternating global, binned runs to tmax, one at a time (perf_baseline.run_once); the pair
    ratios and their spread."""
    setup, exes, params = prepare(os.path.join(outdir, "timing"), method, N, tmax, False)
    runs = [run_once(setup, exes[side], params[side], side, k) for k in range(pairs) for side in ("global", "binned")]
    cpu = {side: [r["cpu_seconds"] for r in runs if r["side"] == side] for side in ("global", "binned")}
    ratios = [g / b for g, b in zip(cpu["global"], cpu["binned"])]
    upd = {side: next(r["particle_updates"] for r in runs if r["side"] == side) for side in ("global", "binned")}
    loads = [r[k] for r in runs for k in ("load_before", "load_after") if r[k] is not None]
    return {"tmax": tmax, "pairs": pairs, "runs": runs, "ratios": ratios, "ratio_median": statistics.median(ratios),
            "ratio_min": min(ratios), "ratio_max": max(ratios), "updates_ratio": upd["global"] / upd["binned"],
            "load_min": min(loads) if loads else None, "load_max": max(loads) if loads else None}


def method_result(work, outdir, method, args):
    """The long runs, their metrics and their comparison, and the timing pairs, of one method."""
    setup, exes, params = prepare(work, method, args.N, args.tmax, args.reuse)
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {side: pool.submit(run_side, setup, exes[side], params[side], side, args.reuse, side == "global")
                   for side in SIDES}
        summaries = {side: f.result() for side, f in futures.items()}
    module = scene_module("kh_jet")
    metrics = {side: module.analyse(os.path.join(setup.run_dir, "output_" + side), setup) for side in SIDES}
    for side in SIDES:
        with open(os.path.join(outdir, f"{method}_metrics_{side}.json"), "w") as f:
            json.dump(portable_json({k: v for k, v in metrics[side].items() if k.endswith("_final")}), f, indent=1)
            f.write("\n")
    long_runs = {side: {k: summaries[side].get(k) for k in ("steps", "particle_updates", "cpu_seconds",
                                                             "wall_seconds", "n_particles")} for side in SIDES}
    result = {"long_runs": long_runs, "comparison": compare_metrics(metrics),
              "updates_ratio": long_runs["global"]["particle_updates"] / long_runs["binned"]["particle_updates"],
              "side_by_side_cpu_ratio": long_runs["global"]["cpu_seconds"] / long_runs["binned"]["cpu_seconds"]}
    if args.pairs > 0:
        result["timing"] = timing(work, method, args.N, args.timing_tmax, args.pairs)
    return result


def markdown(result):
    """The Markdown summary of a gain measurement."""
    m = result["machine"]
    lines = [f"# Individual time steps on the 2D KH jet, N = {result['N']}, to {result['tmax'] * 1e3:g} ms", "",
             f"Machine: {m['cpu']}, {m['cores']} cores. Command: `{result['command']}`.", "",
             "| method | updates global / binned | CPU s ratio (timing pairs, median, range) | load | "
             "CPU s ratio (long runs side by side) | metrics within tolerance |", "|---|---|---|---|---|---|"]
    for method, r in result["methods"].items():
        if "error" in r:
            lines.append(f"| {method} | failed: {r['error'][:100]} | | | | |")
            continue
        t = r.get("timing")
        tcell = (f"**{t['ratio_median']:.3f}** ({t['ratio_min']:.3f}-{t['ratio_max']:.3f}, {t['pairs']} pairs to "
                 f"{t['tmax'] * 1e6:g} us)") if t else "-"
        load = f"{t['load_min']:.2f}-{t['load_max']:.2f}" if t and t["load_min"] is not None else "-"
        ok = sum(c["within"] for c in r["comparison"].values())
        lines.append(f"| {method} | {r['updates_ratio']:.3f} | {tcell} | {load} | {r['side_by_side_cpu_ratio']:.3f} | "
                     f"{ok} of {len(r['comparison'])} |")
    lines += ["", "| method | metric | global | binned | global, C x 0.97 | binned - global | tolerance | within |",
              "|---|---|---|---|---|---|---|---|"]
    for method, r in result["methods"].items():
        for key, c in r.get("comparison", {}).items():
            lines.append(f"| {method} | {METRICS[key]} | {c['global']:.5g} | {c['binned']:.5g} | {c['global97']:.5g} | "
                         f"{c['binned_minus_global']:+.3g} | {c['tolerance']:.3g} | {'yes' if c['within'] else 'NO'} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    """Run the measurement and write its JSON and Markdown."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.timebins_gain", description=__doc__.split("\n\n")[0])
    parser.add_argument("--N", type=int, default=100, help="particles across the jet's box (default 100)")
    parser.add_argument("--tmax", type=float, default=3e-4, help="end time of the long runs in s (default 3e-4)")
    parser.add_argument("--methods", default="mfm,sph", help="comma-separated methods (default mfm,sph)")
    parser.add_argument("--pairs", type=int, default=3, help="alternating timing pairs (default 3; 0: none)")
    parser.add_argument("--timing-tmax", type=float, default=3e-5, help="end time of the timing runs (default 3e-5)")
    parser.add_argument("--out", help="report folder (default benchmarks/results/timebins/gain_N<N>)")
    parser.add_argument("--jobs", type=int, default=3,
                        help="long runs of a method at once, in the order global, binned, global97 (default 3)")
    parser.add_argument("--work", help="folder of the runs (default build/timebins_gain/N<N>)")
    parser.add_argument("--reuse", action="store_true", help="keep long runs that already finished")
    args = parser.parse_args(argv)
    methods = [m for m in args.methods.split(",") if m]
    if not methods or any(m not in ("mfm", "sph") for m in methods):
        parser.error(f"--methods takes mfm and/or sph, not {args.methods!r}")
    if args.N < 8 or not args.tmax > 0 or not args.timing_tmax > 0 or args.pairs < 0 or args.jobs < 1:
        parser.error("--N must be at least 8, --tmax and --timing-tmax positive, --pairs 0 or more, --jobs 1 or more")
    outdir = os.path.abspath(args.out or os.path.join(REPO_ROOT, "benchmarks", "results", "timebins", f"gain_N{args.N}"))
    work = os.path.abspath(args.work or os.path.join(REPO_ROOT, "build", "timebins_gain", f"N{args.N}"))
    os.makedirs(outdir, exist_ok=True)
    result = {"N": args.N, "tmax": args.tmax, "machine": machine(),
              "command": "python -m benchmarks.timebins_gain " + " ".join(sys.argv[1:] if argv is None else argv),
              "methods": {}}
    for method in methods:
        try:
            result["methods"][method] = method_result(work, outdir, method, args)
        except (RuntimeError, ValueError, OSError) as err:
            result["methods"][method] = {"error": str(err).splitlines()[0]}
        print(f"{method}: {json.dumps(result['methods'][method].get('updates_ratio'))}", flush=True)
    save_report(outdir, "timebins_gain", portable_json(result, report_dir=outdir), markdown(result), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
