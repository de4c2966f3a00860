"""`python -m benchmarks.rank_pairs [--cases a,b] [--out DIR]`: the pair work that two MPI ranks
repeat, and the speed-up it allows, for the perf suite's 2D cases (issue #15's 2-rank target).

Each rank computes the pairs of its own particles, those with a ghost included: a pair of two
locals once, a pair with a ghost from each side (each adds its own member's share), so a pair
whose members lie on two ranks is computed by both, and so is a pair across a periodic edge,
already on one rank (its members meet as each other's periodic image). The pair work of one
rank over that of the busier of two bounds the 2-rank speed-up over one rank before any
communication, time-step or per-particle cost. The cut is the
engine's first ORB cut (src/domain.c): along the longest extent of the particles (the first axis
of the longest), where half the particles lie below it; in a periodic box the two ranks also meet
across the box's edge. A pair interacts where |x_i - x_j| < max(H_i, H_j), distances by the
nearest periodic image, as in the engine.

Written as DIR/rank_pairs.json and .md (default DIR: benchmarks/results/perf_scaling); `perf
--scaling` makes the pair share part of its 2-rank bound (benchmarks/scaling_model.py).
"""

import argparse
import os

import numpy as np

from .paths import REPO_ROOT
from .perf_baseline import CASES_2D, fmt
from .records import save_report
from .runner import make_setup, run_flags
from .scenes import scene_module

CASES = {name: sizes[0] for name, sizes in CASES_2D.items()}
"""The cases of `perf --scaling` (the 2D perf cases), full size: (scene, method, dims, N, tmax)."""


def first_cut(pos):
    """(axis, position) of the engine's first ORB cut of the particles at pos (n x dims): the
    longest extent's axis (the first of equal ones), the cut midway between the middle two
    coordinates along it (half the particles below)."""
    axis = int(np.argmax(pos.max(axis=0) - pos.min(axis=0)))
    x = np.sort(pos[:, axis])
    n = len(x)
    return axis, 0.5 * (x[n // 2 - 1] + x[n // 2])


def pair_work(pos, H, box=None, chunk=256):
    """The pair computations of one rank and of each of two ranks (split at the first cut) for
    the particles at pos (n x dims, support radii H; periodic with period box where given), and
    the 2-rank bound. A pair of two locals is computed once; a pair with a ghost, a particle of
    the other rank or a periodic image (also of a local: one rank alone has those), once on each
    side: 1/2 per interacting ordered pair (i, j) in the first case, 1 in the second, summed
    over the i of a rank."""
    pos = np.asarray(pos, dtype=float)
    H = np.asarray(H, dtype=float)
    axis, cut = first_cut(pos)
    below = pos[:, axis] < cut
    n = len(pos)
    pairs = 0
    one = 0.0
    two = [0.0, 0.0]
    for s in range(0, n, chunk):
        e = min(n, s + chunk)
        d = pos[s:e, None, :] - pos[None, :, :]
        wrap = np.zeros(d.shape[:2], dtype=bool)
        if box is not None:
            shift = np.round(d / box)
            wrap = (shift != 0).any(axis=-1)
            d -= box * shift
        hm = np.maximum(H[s:e, None], H[None, :])
        p = (d * d).sum(axis=-1) < hm * hm
        p[np.arange(e - s), np.arange(s, e)] = False
        pairs += int(p.sum())
        one += float(np.where(wrap, 1.0, 0.5)[p].sum())
        same = below[s:e, None] == below[None, :]
        w = np.where(same & ~wrap, 0.5, 1.0) * p
        for r, mine in enumerate((below[s:e], ~below[s:e])):
            two[r] += float(w[mine].sum())
    return {"pairs": pairs // 2, "cut_axis": axis, "cut": float(cut), "work_1_rank": one,
            "work_2_ranks": two, "speedup_bound_2_ranks": one / max(two) if max(two) > 0 else 2.0}


def case_pair_work(setup):
    """pair_work of a benchmark setup's IC (its real positions, H and box)."""
    ic = scene_module(setup.scene).make_ic(setup)
    box = ic.box_size if "BOX_PERIODIC" in run_flags(setup) else None
    return {"n_particles": len(ic.pos), **pair_work(np.asarray(ic.pos)[:, :setup.dims], ic.H, box)}


def markdown(result):
    lines = ["# Pair work two ranks repeat (perf suite's 2D cases)", "",
             f"Command: `{result['command']}`. Pair computations (a pair of two locals counts once, a pair with "
             "a ghost, of the other rank or a periodic image, once on each side) of one rank and of the busier "
             "of two split at the engine's first ORB cut; their ratio bounds the 2-rank speed-up before any "
             "communication.", "",
             "| case | particles | interacting pairs | work, 1 rank | work, busier of 2 | 2-rank bound | target |",
             "|---|---|---|---|---|---|---|"]
    for name, c in result["cases"].items():
        lines.append(f"| {name} | {c['n_particles']} | {c['pairs']} | {c['work_1_rank']:.0f} | "
                     f"{max(c['work_2_ranks']):.0f} | **{fmt(c['speedup_bound_2_ranks'])}** | 1.9 |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m benchmarks.rank_pairs", description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", help="comma-separated 2D perf cases (default: all)")
    ap.add_argument("--out", help="output folder (default benchmarks/results/perf_scaling)")
    args = ap.parse_args(argv)
    outdir = args.out or os.path.join(REPO_ROOT, "benchmarks", "results", "perf_scaling")
    names = args.cases.split(",") if args.cases else list(CASES)
    result = {"command": "python -m benchmarks.rank_pairs" + (f" --cases {args.cases}" if args.cases else ""),
              "cases": {}}
    for name in names:
        if name not in CASES:
            raise SystemExit(f"--cases: unknown 2D case {name!r} (known: {', '.join(CASES)})")
        scene, method, dims, N, tmax = CASES[name]
        setup = make_setup(scene, method, N=N, dims=dims, tmax=tmax, run_dir=os.path.join(outdir, "runs", name))
        result["cases"][name] = {"scene": scene, "method": method, "N": N, **case_pair_work(setup)}
    os.makedirs(outdir, exist_ok=True)
    save_report(outdir, "rank_pairs", result, markdown(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
