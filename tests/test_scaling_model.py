"""benchmarks.scaling_model: the 2-rank bound from one rank's phase times, against sums made by hand."""

import pytest

from benchmarks import perf_scaling as ps
from benchmarks.scaling_model import case_bound, median_phases, phase_shares, rank_bound


def test_pair_loops_alone_give_the_pair_bound_and_local_work_alone_gives_two():
    """All the time in the pair loops: the bound is the pair work's; all in per-particle work: 2;
    all in the logs and snapshots of rank 0: 1."""
    assert rank_bound({"density": 1.0, "gradient": 2.0, "force": 3.0}, 100, 40, 30, 0.52) == pytest.approx(1 / 0.52)
    assert rank_bound({"timestep": 1.0, "integrate": 0.5, "domain": 0.1}, 100, 40, 30, 0.52) == pytest.approx(2.0)
    assert rank_bound({"io": 1.0}, 100, 40, 30, 0.52) == pytest.approx(1.0)


def test_mixed_phases_by_hand():
    """density x 0.5, ghosts x 30/40, cells x (50 + 30)/(100 + 40), io x 1."""
    phases = {"density": 1.0, "ghosts": 1.0, "cells": 1.0, "io": 1.0}
    two = 0.5 + 0.75 + 80 / 140 + 1.0
    assert rank_bound(phases, 100, 40, 30, 0.5) == pytest.approx(4.0 / two)
    assert phase_shares(100, 0, 30, 0.5)["ghosts"] == 1.0  # no ghosts on one rank: the phase is kept whole


def test_a_phase_the_model_does_not_know_is_an_error():
    with pytest.raises(ValueError, match="walls"):
        rank_bound({"density": 1.0, "walls": 1.0}, 100, 40, 30, 0.5)


def runs_with(phases_1x1, ghosts_1, ghosts_2_total):
    """Run records as perf_scaling.run_once writes them."""
    runs = []
    for k, ph in enumerate(phases_1x1):
        runs.append({"layout": "1x1", "round": k, "n_particles": 100, "phase_seconds": ph, "ghosts_per_step": ghosts_1})
        runs.append({"layout": "2x1", "round": k, "n_particles": 100, "phase_seconds": ph,
                     "ghosts_per_step": ghosts_2_total})
    return runs


def test_case_bound_takes_median_phases_and_halves_the_two_rank_ghost_sum():
    runs = runs_with([{"density": 3.0, "io": 1.0}, {"density": 1.0, "io": 1.0}, {"density": 2.0, "io": 4.0}], 40, 60)
    assert median_phases(runs) == {"density": 2.0, "io": 1.0}
    pairs = {"work_1_rank": 200.0, "work_2_ranks": [104.0, 100.0]}
    b = case_bound(runs, pairs)
    assert b["ghosts_per_rank_2_ranks"] == 30 and b["pair_bound_2_ranks"] == pytest.approx(200 / 104)
    assert b["speedup_bound_2_ranks"] == pytest.approx(3.0 / (2.0 * 0.52 + 1.0))
    old = [{k: v for k, v in r.items() if k != "phase_seconds"} for r in runs]  # records made before the model
    assert case_bound(old, pairs) is None


def test_markdown_shows_the_bound_beside_the_measured_ranks():
    s = ps.summarise([{"layout": lay, "round": 0, "wall_seconds": w, "cpu_seconds": w, "steps": 1, "n_particles": 4,
                       "load_before": 0.1, "load_after": 0.2}
                      for lay, w in (("1x1", 4.0), ("1x2", 2.0), ("2x1", 2.5), ("2jobs", 5.0))])
    case = {"n_particles": 4, "steps": 1, **s, "rank_bound": {"speedup_bound_2_ranks": 1.834},
            "answers": {"threads_bitwise_equal": True, "ranks_max_position_difference_over_dx": 0.0,
                        "ranks_max_velocity_difference_over_umax": 0.0}}
    result = {"quick": True, "pairs": 1, "command": "c", "machine": {"cpu": "CPU", "cores": 2, "platform": "L"},
              "revision": {"new": "abc", "new_has_uncommitted_changes": False}, "cases": {"kh_jet_2d_mfm": case}}
    header, row = [line for line in ps.markdown(result).splitlines() if line.startswith("| ")][:2]
    cells = [c.strip() for c in row.split("|")]
    assert cells[header.split("|").index(" 2-rank bound ")] == "1.83"
