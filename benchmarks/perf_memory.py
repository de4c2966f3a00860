"""`python -m benchmarks.perf_memory [--baseline REV] [--out DIR] [--cases mfm_3d,sph_3d]`: peak
memory per particle of the working tree (and of git revision REV), written as DIR/memory.json
and DIR/memory_table.md (default DIR: benchmarks/results/perf).

Per case of benchmarks/perf.py (its scene, size and end time) and per tree: one run at the
case's N and one at perf.py's half size (half the particles), each one rank, one thread; the
peak resident memory of the process (getrusage's ru_maxrss, run_summary.json), and from the
two sizes (run folders under build/perf_memory)
- the total, peak RSS / particles at N (what a run costs, the libraries' ~20 MB included), and
- the marginal, the difference of the two peaks over the difference of the particle counts
  (what one more particle costs: the fixed cost cancels), perf.py's bytes_per_particle_marginal.
Also each run's particle record (bytes of one packed particle) and ghosts per step, since
every ghost is a slot of every field: the record times (1 + ghosts / particles) is the least
a particle can cost. REV is built in a git worktree under build/perf_baseline (as
`perf --baseline` does) with the same Config.sh text. Peak RSS does not depend on the load,
so one run per size and tree is enough; it does depend on the allocator's reuse of freed
memory, so read differences below ~1 % as none.
"""

import argparse
import json
import os

from analysis.snapshot import read_summary

from .paths import REPO_ROOT
from .perf import CASES
from .perf_baseline import baseline_tree, prepare_case, revisions, run_once
from .provenance import machine


def half_size(N, dims):
    """perf.py's second size: half the particles."""
    return round(N * 0.5 ** (1.0 / dims))


def measure(outdir, name, roots):
    """Both sizes of case `name` for every tree in roots: {side: record}."""
    scene, method, dims, N, tmax, extra = CASES[name]
    if extra:
        raise ValueError(f"case {name} needs extra flags, which this measurement does not set")
    out = {side: {"runs": []} for side in roots}
    for n in (N, half_size(N, dims)):
        setup, exes, params = prepare_case(outdir, f"{name}_N{n}", (scene, method, dims, n, tmax), roots)
        for side in roots:
            r = run_once(setup, exes[side], params[side], side, 0)
            s = read_summary(os.path.join(setup.run_dir, "output_" + side))
            out[side]["runs"].append({"N": n, "n_particles": r["n_particles"], "max_rss_bytes": r["max_rss_bytes"],
                                      "particle_record_bytes": s.get("particle_record_bytes"),
                                      "ghosts_per_step": s.get("ghosts_per_step"), "cpu_seconds": r["cpu_seconds"]})
    for side, rec in out.items():
        full, half = rec["runs"]
        dn = full["n_particles"] - half["n_particles"]
        rec["bytes_per_particle_total"] = full["max_rss_bytes"] / full["n_particles"]
        rec["bytes_per_particle_marginal"] = (full["max_rss_bytes"] - half["max_rss_bytes"]) / dn
        rec["slots_per_particle"] = 1.0 + full["ghosts_per_step"] / full["n_particles"]
        rec["record_times_slots"] = full["particle_record_bytes"] * rec["slots_per_particle"]
    return {"scene": scene, "method": method, "dims": dims, "N": N, "tmax": tmax, **out}


def markdown(result):
    """The table of a memory measurement."""
    lines = [f"Machine: {result['machine']['cpu']}, {result['machine']['cores']} cores. "
             f"Command: `{result['command']}`.", "",
             "| case | tree | particles (N, half) | record B | slots / particle | record x slots B | "
             "peak RSS MB (N, half) | total B / particle | marginal B / particle |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, c in result["cases"].items():
        for side in result["trees"]:
            rec = c[side]
            full, half = rec["runs"]
            lines.append(f"| {name} | {side} {result['trees'][side][:10]} | {full['n_particles']}, "
                         f"{half['n_particles']} | {full['particle_record_bytes']} | {rec['slots_per_particle']:.3f} | "
                         f"{rec['record_times_slots']:.0f} | {full['max_rss_bytes'] / 1e6:.1f}, "
                         f"{half['max_rss_bytes'] / 1e6:.1f} | {rec['bytes_per_particle_total']:.0f} | "
                         f"**{rec['bytes_per_particle_marginal']:.0f}** |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    """Build, run both sizes of every case for every tree, write the JSON and the table."""
    p = argparse.ArgumentParser(prog="python -m benchmarks.perf_memory", description=__doc__.split("\n\n")[0])
    p.add_argument("--baseline", default=None, metavar="REV", help="also measure git revision REV")
    p.add_argument("--out", default=os.path.join(REPO_ROOT, "benchmarks", "results", "perf"),
                   help="folder for memory.json and memory_table.md")
    p.add_argument("--cases", default="mfm_3d,sph_3d", help="comma-separated cases of benchmarks/perf.py")
    args = p.parse_args(argv)
    roots, trees = {}, {}
    if args.baseline:
        revs = revisions(args.baseline)
        roots["baseline"], trees["baseline"] = baseline_tree(revs["baseline"]), revs["baseline"]
    roots["new"] = REPO_ROOT
    trees["new"] = revisions("HEAD")["new"]
    os.makedirs(args.out, exist_ok=True)
    result = {"machine": machine(), "trees": trees,
              "command": "python -m benchmarks.perf_memory" + (f" --baseline {args.baseline}" if args.baseline else "")
              + (f" --cases {args.cases}" if args.cases != "mfm_3d,sph_3d" else ""), "cases": {}}
    for name in args.cases.split(","):
        result["cases"][name] = measure(os.path.join(REPO_ROOT, "build", "perf_memory"), name, roots)
        print(name, {side: round(result["cases"][name][side]["bytes_per_particle_marginal"]) for side in roots},
              flush=True)
    with open(os.path.join(args.out, "memory.json"), "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    with open(os.path.join(args.out, "memory_table.md"), "w") as f:
        f.write(markdown(result))
    print(markdown(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
