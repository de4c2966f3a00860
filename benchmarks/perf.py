"""`python -m benchmarks perf --out DIR [--quick] [--repeat k]`: speed, memory and
parallel figures, written as DIR/perf.json, DIR/perf.md and DIR/perf_breakdown.png.

Measured (whole-process CPU time of the ranks, median of `repeat` runs):
- particle updates per core-second, per case (method x dimension x physics), with the
  seconds of each loop (neighbour search = cells + ghosts, density, gradient, force,
  communication/domain, I/O) from each run's run_summary.json;
- memory per particle, as the marginal peak resident memory of two sizes (the MPI and
  library baseline cancels);
- parallel speed-up at 2D N=256 (1 core; 2 ranks; 1 rank with 2 OpenMP threads), from
  wall time;
- the inputs of the scaling model (ghosts, messages and bytes per step at 1-4 ranks)
  and the model itself (benchmarks/scaling.py).
Timings on a shared machine are noisy: compare ratios within one run of this command.
"""

import json
import os
import statistics

from analysis.snapshot import read_summary

from . import scaling
from .provenance import git_revision, machine
from .runner import cost_metrics, execute, make_setup, prepare

# name: (scene, method, dims, N, tmax, extra flags) at full and at --quick size
CASES = {
    "sph_2d": ("shear_wave", "sph", 2, 128, 0.02, ()),
    "mfm_2d": ("shear_wave", "mfm", 2, 128, 0.02, ()),
    "sph_st_visc_2d": ("oscillating_droplet", "sph", 2, 128, 2e-3, ()),
    "mfm_st_visc_2d": ("oscillating_droplet", "mfm", 2, 128, 2e-3, ()),
    "sph_3d": ("shear_wave", "sph", 3, 48, 0.02, ()),
    "mfm_3d": ("shear_wave", "mfm", 3, 48, 0.02, ()),
    "mfm_st_visc_3d": ("oscillating_droplet", "mfm", 3, 48, 5e-4, ()),
}
QUICK = {"sph_2d": 32, "mfm_2d": 32, "sph_st_visc_2d": 32, "mfm_st_visc_2d": 32, "sph_3d": 16, "mfm_3d": 16,
         "mfm_st_visc_3d": 16}
LOOP_GROUPS = {"neighbour search": ("cells",), "density": ("density",), "gradients (incl. colour)": ("gradient",),
               "force/flux (incl. curvature)": ("force",), "communication and domain": ("ghosts", "domain"),
               "time step and integration": ("timestep", "integrate"), "I/O": ("io",)}


def timed_run(outdir, name, scene, method, dims, N, tmax, extra=(), nranks=1, threads=1):
    """Run one case and return (cost metrics, run_summary). Only the cost is measured: a
    perf run is too short for the scene's own analysis (a drop period, say)."""
    setup = make_setup(scene, method, N=N, dims=dims, nranks=nranks, tmax=tmax, extra_flags=extra,
                       threads=threads, run_dir=os.path.join(outdir, "runs", name))
    executable, params_file = prepare(setup)
    execute(setup, executable, params_file)
    summary = read_summary(setup.output_dir)
    return cost_metrics(summary), summary


def loop_breakdown(summary):
    """Seconds per loop group of one run."""
    phases = summary.get("phase_seconds", {})
    return {group: sum(phases.get(k, 0.0) for k in keys) for group, keys in LOOP_GROUPS.items()}


def measure_case(outdir, name, spec, repeat, quick):
    """Median updates per core-second, loop breakdown and memory per particle of one case."""
    scene, method, dims, N, tmax, extra = spec
    N = QUICK[name] if quick else N
    runs = [timed_run(outdir, f"{name}_r{k}", scene, method, dims, N, tmax, extra) for k in range(repeat)]
    rates = [m["updates_per_cpu_second"] for m, _ in runs]
    median = statistics.median(rates)
    best = runs[rates.index(median)]
    # half the particles: the difference in peak memory is what a particle costs
    half, _ = timed_run(outdir, f"{name}_half", scene, method, dims, round(N * 0.5 ** (1.0 / dims)), tmax, extra)
    full = best[0]
    dn = full["n_particles"] - half["n_particles"]
    marginal = (full["max_rss_bytes"] - half["max_rss_bytes"]) / dn if dn > 0 else None
    return {"scene": scene, "method": method, "dims": dims, "N": N, "n_particles": full["n_particles"],
            "steps": full["steps"], "updates_per_cpu_second": median, "updates_per_cpu_second_all": rates,
            "loop_seconds": loop_breakdown(best[1]), "cpu_seconds": full["cpu_seconds"],
            "bytes_per_particle_marginal": marginal,
            "bytes_per_particle_total": full["max_rss_bytes"] / full["n_particles"],
            "particle_record_bytes": best[1].get("particle_record_bytes")}


PARALLEL_TRIES = 3
"""Runs of each parallel configuration; the fastest counts (wall time is what other jobs disturb)."""


def measure_parallel(outdir, quick):
    """Wall-time speed-up of 2 ranks and of 2 threads over one core, SPH 2D shear wave
    (the fastest of PARALLEL_TRIES runs each)."""
    N = 64 if quick else 256
    tmax = 0.005
    out = {}
    for label, nranks, threads, extra in (("1 core", 1, 1, ()), ("2 ranks", 2, 1, ()),
                                          ("1 rank x 2 threads", 1, 2, ("OPENMP",))):
        tries = [timed_run(outdir, f"parallel_{label.replace(' ', '_')}_r{k}", "shear_wave", "sph", 2, N, tmax,
                           extra, nranks=nranks, threads=threads)[0] for k in range(PARALLEL_TRIES)]
        m = min(tries, key=lambda t: t["wall_seconds"])  # the least disturbed of the tries
        out[label] = {"wall_seconds": m["wall_seconds"], "cpu_seconds": m["cpu_seconds"], "n_particles": m["n_particles"],
                      "wall_seconds_tries": [t["wall_seconds"] for t in tries]}
    base = out["1 core"]["wall_seconds"]
    for v in out.values():
        v["speedup"] = base / v["wall_seconds"]
    return {"N": N, "runs": out}


def measure_communication(outdir, quick):
    """Ghosts, messages and bytes per step of the 3D SPH shear wave at 1-4 ranks."""
    N = 16 if quick else 32
    rows = []
    for nranks in (1, 2, 3, 4):
        m, s = timed_run(outdir, f"comm_np{nranks}", "shear_wave", "sph", 3, N, 0.02, nranks=nranks)
        rows.append({"nranks": nranks, "n_particles": m["n_particles"], "ghosts_per_step": s["ghosts_per_step"],
                     "messages_per_step": s["messages_per_step"], "bytes_sent_per_step": s["bytes_sent_per_step"],
                     "particle_record_bytes": s["particle_record_bytes"], "wall_seconds": m["wall_seconds"]})
    return rows


def markdown(result):
    """The markdown summary of a perf result."""
    lines = [f"# mfmsph performance ({'quick' if result['quick'] else 'full'})", "",
             f"Machine: {result['machine']['cpu']}, {result['machine']['cores']} cores; git {result['git'][:10]}.",
             f"Command: `{result['command']}`. Whole-process CPU time of the ranks, median of {result['repeat']} runs.",
             "", "| case | particles | steps | updates / core-s | bytes / particle (marginal) | record bytes |",
             "|---|---|---|---|---|---|"]
    for name, c in result["cases"].items():
        if "error" in c:
            lines.append(f"| {name} | – | – | failed: {c['error'][:60]} | – | – |")
            continue
        mem = c["bytes_per_particle_marginal"]
        lines.append(f"| {name} | {c['n_particles']} | {c['steps']} | {c['updates_per_cpu_second']:.3g} | "
                     f"{mem:.0f} | {c['particle_record_bytes']} |" if mem else
                     f"| {name} | {c['n_particles']} | {c['steps']} | {c['updates_per_cpu_second']:.3g} | – | "
                     f"{c['particle_record_bytes']} |")
    lines += ["", "Seconds per loop (the median run):", "", "| case | " + " | ".join(LOOP_GROUPS) + " |",
              "|---|" + "---|" * len(LOOP_GROUPS)]
    for name, c in result["cases"].items():
        if "loop_seconds" in c:
            lines.append(f"| {name} | " + " | ".join(f"{c['loop_seconds'][g]:.3f}" for g in LOOP_GROUPS) + " |")
    par = result.get("parallel")
    if par:
        lines += ["", f"Parallel, SPH 2D shear wave N={par['N']} (wall-time speed-up over one core, fastest of each configuration's tries):", "",
                  "| run | wall s | CPU s | speed-up |", "|---|---|---|---|"]
        for label, v in par["runs"].items():
            lines.append(f"| {label} | {v['wall_seconds']:.2f} | {v['cpu_seconds']:.2f} | {v['speedup']:.2f} |")
    comm = result.get("communication")
    if comm:
        lines += ["", "Communication, SPH 3D shear wave (per step):", "",
                  "| ranks | particles | ghosts | messages | bytes sent |", "|---|---|---|---|---|"]
        for r in comm:
            lines.append(f"| {r['nranks']} | {r['n_particles']} | {r['ghosts_per_step']:.0f} | "
                         f"{r['messages_per_step']:.1f} | {r['bytes_sent_per_step']:.3g} |")
    model = result.get("scaling_model")
    if model:
        lines += ["", scaling.markdown(model)]
    return "\n".join(lines) + "\n"


def breakdown_figure(result, path):
    """Stacked bars of seconds per loop, one bar per case."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = [(n, c) for n, c in result["cases"].items() if "loop_seconds" in c]
    fig, ax = plt.subplots(figsize=(8, 4))
    bottom = [0.0] * len(cases)
    for group in LOOP_GROUPS:
        frac = [c["loop_seconds"][group] / max(sum(c["loop_seconds"].values()), 1e-30) for _, c in cases]
        ax.bar([n for n, _ in cases], frac, bottom=bottom, label=group)
        bottom = [b + f for b, f in zip(bottom, frac)]
    ax.set_ylabel("fraction of the step")
    ax.legend(fontsize=7, loc="upper right")
    plt.xticks(rotation=30, ha="right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def add_parser(subparsers):
    """Add the `perf` command's arguments."""
    p = subparsers.add_parser("perf", help="speed, memory and parallel figures")
    p.add_argument("--out", default=None, help="folder for perf.json, perf.md and the figure (required "
                   "without --baseline; with it, default benchmarks/results/perf_vs_<REV>)")
    p.add_argument("--quick", action="store_true", help="small sizes, for CI")
    p.add_argument("--repeat", type=int, default=3, help="runs per case (median)")
    p.add_argument("--cases", default=None, help="comma-separated cases (default: all of the mode's)")
    p.add_argument("--baseline", default=None, metavar="REV",
                   help="compare CPU seconds to the same simulated time with git revision REV "
                   "(benchmarks/perf_baseline.py)")
    p.add_argument("--pairs", type=int, default=3, help="with --baseline: alternating REV/new pairs per case; "
                   "with --scaling: rounds of the three layouts")
    p.add_argument("--march", default=None, metavar="X",
                   help="with --baseline: build both trees for instruction set X (e.g. x86-64-v3) instead of "
                   "each Makefile's default, so that the ratio is the code's alone")
    p.add_argument("--scaling", action="store_true", help="wall-time speed-up of 2 threads and 2 ranks over one "
                   "core on the 2D cases (benchmarks/perf_scaling.py; default --out benchmarks/results/perf_scaling)")


def command(args):
    """Measure everything and write the results (with --baseline: the comparison with REV)."""
    if args.scaling:
        from . import perf_scaling

        return perf_scaling.command(args)
    if args.baseline:
        from . import perf_baseline

        return perf_baseline.command(args)
    if not args.out:
        raise ValueError("perf needs --out DIR (or --baseline REV)")
    os.makedirs(args.out, exist_ok=True)
    repeat = 1 if args.quick and args.repeat == 3 else args.repeat
    result = {"quick": args.quick, "repeat": repeat, "machine": machine(), "git": git_revision(),
              "command": "python -m benchmarks perf --out " + args.out + (" --quick" if args.quick else ""),
              "cases": {}}
    # the parallel speed-ups first: they need both cores, before anything else starts beside
    result["parallel"] = measure_parallel(args.out, args.quick)
    for name in (args.cases or ",".join(CASES)).split(","):
        try:
            result["cases"][name] = measure_case(args.out, name, CASES[name], repeat, args.quick)
        except (RuntimeError, ValueError, KeyError) as err:
            result["cases"][name] = {"error": str(err).splitlines()[0]}
    result["communication"] = measure_communication(args.out, args.quick)
    rate3d = result["cases"].get("sph_3d", {}).get("updates_per_cpu_second")
    result["scaling_model"] = scaling.model(result["communication"], rate3d)
    with open(os.path.join(args.out, "perf.json"), "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    with open(os.path.join(args.out, "perf.md"), "w") as f:
        f.write(markdown(result))
    breakdown_figure(result, os.path.join(args.out, "perf_breakdown.png"))
    print(markdown(result))
    return 0
