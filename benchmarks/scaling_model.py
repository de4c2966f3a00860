"""What two MPI ranks can give at best on a case, before any message: the one-core run's phase
times (its timings, `run_summary.json`'s phase_seconds) each scaled by the share of that phase's
work the busier of two ranks keeps. `perf --scaling` puts it beside the measured 2-rank speed-up,
so that the gap between the two is what messages, waiting and the machine cost, and the bound
itself says whether a target is within reach of the decomposition at all.

The shares, per phase of src/log.h's timer (an unknown phase is an error, not a guess):

* density, gradient, force: the pair work of the busier rank over that of one rank
  (benchmarks/rank_pairs.py: pairs across the cut and across a periodic edge on both sides);
* ghosts: the ghosts a rank holds at two ranks (the 2-rank run's mean) over those of one rank,
  the per-ghost work (list, copies) taken as the same and the messages as free;
* cells: the slots a rank sorts, half the particles plus its ghosts, over one rank's;
* domain, timestep, integrate: half, per local particle;
* io: all of it (rank 0 writes the logs; the snapshots' share is counted whole too, at most
  0.4 % of the full-size cases' one-core time).

Every other choice errs towards a higher bound (the ghosts' mean, not the busier rank's; the
particles split evenly), so a measured speed-up above it means the model is wrong.
"""

import statistics

PAIR_PHASES = ("density", "gradient", "force")
LOCAL_PHASES = ("domain", "timestep", "integrate")
PHASES = PAIR_PHASES + LOCAL_PHASES + ("ghosts", "cells", "io")


def phase_shares(n, ghosts_1, ghosts_2, pair_share):
    """Each phase's share of one rank's work that the busier of two ranks keeps: n particles,
    ghosts_1 ghosts on one rank, ghosts_2 on each of two (their mean), pair_share the busier
    rank's pair work over one rank's."""
    shares = {p: pair_share for p in PAIR_PHASES}
    shares.update({p: 0.5 for p in LOCAL_PHASES})
    shares["ghosts"] = ghosts_2 / ghosts_1 if ghosts_1 > 0 else 1.0
    shares["cells"] = (0.5 * n + ghosts_2) / (n + ghosts_1)
    shares["io"] = 1.0
    return shares


def rank_bound(phases, n, ghosts_1, ghosts_2, pair_share):
    """The 2-rank speed-up bound: one rank's phase seconds `phases` over the same phases scaled by
    phase_shares. Raises ValueError for a phase the model does not know."""
    unknown = sorted(set(phases) - set(PHASES))
    if unknown:
        raise ValueError(f"phase(s) {', '.join(unknown)} of the run's timings have no share in the model "
                         f"(benchmarks/scaling_model.py knows {', '.join(PHASES)})")
    shares = phase_shares(n, ghosts_1, ghosts_2, pair_share)
    one = sum(phases.values())
    two = sum(t * shares[p] for p, t in phases.items())
    return one / two if two > 0 else None


def median_phases(runs, layout="1x1"):
    """Per phase, the median seconds over a layout's run records (perf_scaling.run_once)."""
    recs = [r["phase_seconds"] for r in runs if r["layout"] == layout and r.get("phase_seconds")]
    return {p: statistics.median(r[p] for r in recs) for p in recs[0]} if recs else None


def case_bound(runs, pairs):
    """The bound and what it is made of, from a case's run records and its rank_pairs.pair_work
    record; None where the runs did not record their phases."""
    phases = median_phases(runs)
    ghosts = {layout: [r["ghosts_per_step"] for r in runs
                       if r["layout"] == layout and r.get("ghosts_per_step") is not None] for layout in ("1x1", "2x1")}
    if phases is None or not ghosts["1x1"] or not ghosts["2x1"]:
        return None
    n = next(r["n_particles"] for r in runs)
    ghosts_1 = ghosts["1x1"][0]  # the same positions and H at any rank count of a round: the same ghosts
    ghosts_2 = 0.5 * statistics.median(ghosts["2x1"])  # the sum over both ranks, halved
    pair_share = max(pairs["work_2_ranks"]) / pairs["work_1_rank"]
    return {"speedup_bound_2_ranks": rank_bound(phases, n, ghosts_1, ghosts_2, pair_share),
            "pair_bound_2_ranks": 1.0 / pair_share, "ghosts_1_rank": ghosts_1, "ghosts_per_rank_2_ranks": ghosts_2,
            "phase_seconds_1x1": phases, "shares": phase_shares(n, ghosts_1, ghosts_2, pair_share)}
