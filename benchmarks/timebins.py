"""`python -m benchmarks.timebins RUN_DIR [RUN_DIR ...] [--out FILE.json]`: what individual
time steps could buy, measured on the particles of finished runs.

For every snapshot of each run (its params.txt gives the constants) the step each particle
allows is computed with the engine's criterion (benchmarks.timestep: acoustic, viscous,
acceleration and capillary limits with h = 1.5 (m/rho)^(1/d), checked against the engine). Particles then go to
power-of-two bins below the largest step, dt_k = dt_max / 2^k, the smallest k whose step
the particle allows; a particle within one kernel support H of a particle two or more bins
faster is moved to within one bin of it (the usual neighbour limiter, so that a
fast signal cannot cross a slow particle unseen). With the global step every particle is
updated every dt_min; with bins particle i is updated 2^(k_max - k_i) times less often.

    ideal_speedup = N / sum_i 2^-(k_max - k_i)

is the upper bound of the gain in particle updates. It leaves out what individual steps
cost: the neighbour search and ghost exchange of every sub-step, the drift of inactive
particles, and (MFM) the fluxes of an active particle with inactive neighbours, which
must be kept conservative between bins. Those are why a code adopts them only where the
bound is large.
"""

import json
import os
import sys

import numpy as np

from analysis.params import read_params
from analysis.snapshot import list_snapshots, read_snapshot

from . import timestep
from .paths import portable_json

def particle_steps(snap, params, dims):
    """Return the step each particle of `snap` allows under the engine's criterion (benchmarks.timestep)."""
    limits = timestep.particle_limits(params, dims, snap["Masses"], snap["Density"], snap["Velocities"],
                                      snap["CompositionType"], snap.get("Acceleration"))
    return np.min(np.vstack(list(limits.values())), axis=0)


def neighbour_pairs(pos, H, box, dims):
    """Yield (i, j) index arrays of all pairs closer than max(H_i, H_j) in the periodic box
    (cell lists in numpy; i != j, both orders)."""
    width = float(np.max(H))
    ncell = max(1, int(box // width))
    cell = np.floor(pos[:, :dims] / box * ncell).astype(int) % ncell
    key = np.ravel_multi_index(tuple(cell.T), (ncell,) * dims)
    order = np.argsort(key, kind="stable")
    key_sorted = key[order]
    starts = np.searchsorted(key_sorted, np.arange(ncell**dims))
    ends = np.searchsorted(key_sorted, np.arange(ncell**dims), side="right")
    offsets = np.array(np.meshgrid(*[[-1, 0, 1]] * dims, indexing="ij")).reshape(dims, -1).T
    for c in range(ncell**dims):
        members = order[starts[c]:ends[c]]
        if members.size == 0:
            continue
        idx = np.array(np.unravel_index(c, (ncell,) * dims))
        near = np.unique([np.ravel_multi_index(tuple((idx + o) % ncell), (ncell,) * dims) for o in offsets])
        others = np.concatenate([order[starts[d]:ends[d]] for d in near])
        d = pos[members][:, None, :dims] - pos[others][None, :, :dims]
        d -= box * np.round(d / box)
        r2 = np.sum(d * d, axis=2)
        reach = np.maximum(H[members][:, None], H[others][None, :])
        ii, jj = np.nonzero((r2 < reach**2) & (members[:, None] != others[None, :]))
        yield members[ii], others[jj]


def bins(dt, pairs=()):
    """Return (k, k_max): each particle's bin (0 is the slowest, dt_max) after the neighbour
    limiter, given the (i, j) pair arrays."""
    dt_max, dt_min = float(np.max(dt)), float(np.min(dt))
    k = np.ceil(np.log2(dt_max / dt) - 1e-12).astype(int)
    k = np.maximum(k, 0)
    pair_list = list(pairs)
    for _ in range(64):  # propagate until no particle is two bins slower than a neighbour
        changed = False
        for i, j in pair_list:
            need = k[j] - 1
            slow = k[i] < need
            if np.any(slow):
                np.maximum.at(k, i[slow], need[slow])
                changed = True
        if not changed:
            break
    return k, int(np.ceil(np.log2(dt_max / dt_min) - 1e-12))


def ideal_speedup(k, k_max):
    """Return N / sum 2^-(k_max - k): the gain in particle updates of the bins k."""
    return float(len(k) / np.sum(2.0 ** -(k_max - k)))


def analyse_run(run_dir, every=1):
    """Return the per-snapshot bin statistics of one run folder (params.txt, output/)."""
    params = read_params(os.path.join(run_dir, "params.txt"), lists=True)
    snaps = list_snapshots(os.path.join(run_dir, "output"))[::every]
    rows = []
    for path in snaps:
        snap = read_snapshot(path)
        dims = 2 if np.all(snap["Coordinates"][:, 2] == 0.0) else 3
        dt = particle_steps(snap, params, dims)
        pairs = neighbour_pairs(snap["Coordinates"], snap["SmoothingLength"], snap["box_size"], dims)
        k_plain, k_max = bins(dt)
        k, _ = bins(dt, pairs)
        rows.append({"time": snap["time"], "n_particles": int(len(dt)), "dt_min": float(dt.min()),
                     "dt_max": float(dt.max()), "bins": k_max + 1,
                     "particles_per_bin": np.bincount(k, minlength=k_max + 1).tolist(),
                     "ideal_speedup_no_limiter": ideal_speedup(k_plain, k_max),
                     "ideal_speedup": ideal_speedup(k, k_max)})
    return {"run_dir": run_dir, "snapshots": rows,
            "ideal_speedup_mean": float(np.mean([r["ideal_speedup"] for r in rows])) if rows else None}


def main(argv=None):
    """Analyse the named run folders and print (and optionally write) the JSON."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m benchmarks.timebins", description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", help="run folders (params.txt and output/)")
    parser.add_argument("--every", type=int, default=1, help="use every k-th snapshot")
    parser.add_argument("--out", help="JSON file to write")
    args = parser.parse_args(argv)
    result = {"command": "python -m benchmarks.timebins " + " ".join(sys.argv[1:] if argv is None else argv),
              "runs": [analyse_run(os.path.abspath(r), args.every) for r in args.runs]}
    for r in result["runs"]:
        print(f"{r['run_dir']}: ideal speed-up of individual steps {r['ideal_speedup_mean']:.3g} "
              f"(mean over {len(r['snapshots'])} snapshots)")
    if args.out:  # paths relative to the repository root, or to the JSON's folder
        with open(args.out, "w") as f:
            json.dump(portable_json(result, report_dir=os.path.dirname(os.path.abspath(args.out))), f, indent=1)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
