"""The aggregation of `perf --scaling` on made-up wall times (no binary, no timing)."""

from benchmarks import perf_scaling as ps


def fake_runs(walls, loads=(0.3, 0.4)):
    """Run records: walls[layout][k] wall seconds of round k."""
    return [{"layout": layout, "round": k, "wall_seconds": w, "cpu_seconds": w, "steps": 10, "n_particles": 64,
             "load_before": loads[0], "load_after": loads[1] + k}
            for layout, ws in walls.items() for k, w in enumerate(ws)]


def test_speedups_are_per_round_over_that_rounds_one_core_run():
    """Round k's speed-up is its 1x1 wall over its own 2-thread or 2-rank wall; median over rounds."""
    s = ps.summarise(fake_runs({"1x1": [4.0, 8.0, 6.0], "1x2": [2.0, 5.0, 3.0], "2x1": [4.0, 4.0, 2.0], "2jobs": [4.0, 10.0, 8.0]}))
    assert s["speedup_1x2"] == [2.0, 1.6, 2.0] and s["speedup_1x2_median"] == 2.0
    assert s["speedup_2x1"] == [1.0, 2.0, 3.0] and s["speedup_2x1_median"] == 2.0
    assert s["speedup_2jobs"] == [2.0, 1.6, 1.5] and s["speedup_2jobs_median"] == 1.6
    assert s["wall_seconds_median"] == {"1x1": 6.0, "1x2": 3.0, "2x1": 4.0, "2jobs": 8.0}
    assert s["load_min"] == 0.3 and s["load_max"] == 2.4


def test_rounds_are_paired_in_round_order_whatever_the_record_order():
    """Records arriving shuffled are still paired by round, not by position."""
    runs = fake_runs({"1x1": [3.0, 9.0], "1x2": [1.0, 3.0], "2x1": [3.0, 3.0], "2jobs": [6.0, 9.0]})
    s = ps.summarise(list(reversed(runs)))
    assert s["speedup_1x2"] == [3.0, 3.0] and s["speedup_2x1"] == [1.0, 3.0] and s["speedup_2jobs"] == [1.0, 2.0]


def test_markdown_names_targets_answers_and_failures():
    """The table carries both targets, the bitwise verdict, and a failed case's error."""
    case = {"n_particles": 64, "steps": 10, **ps.summarise(fake_runs({"1x1": [4.0], "1x2": [2.0], "2x1": [2.5], "2jobs": [5.0]})),
            "answers": {"threads_bitwise_equal": False, "ranks_max_position_difference_over_dx": 1e-15,
                        "ranks_max_velocity_difference_over_umax": 2e-13}}
    result = {"quick": True, "pairs": 1, "command": "python -m benchmarks perf --scaling --quick",
              "machine": {"cpu": "CPU", "cores": 2, "platform": "Linux"},
              "revision": {"new": "abc", "new_has_uncommitted_changes": False},
              "cases": {"shear_wave_2d_mfm": case, "kh_jet_2d_sph": {"error": "status 'nonfinite'"}}}
    md = ps.markdown(result)
    row = next(line for line in md.splitlines() if line.startswith("| shear_wave_2d_mfm"))
    assert "**2.00**" in row and "**1.60**" in row and "**1.60** (1.60-1.60)" in row and "1.85" in row and "1.9" in row
    assert "DIFFERENT" in row and "1.0e-15, 2.0e-13" in row
    assert "| kh_jet_2d_sph | failed: status 'nonfinite' |" in md


def test_cases_are_the_2d_cases_of_the_baseline_suite():
    """Scaling covers exactly the 2D cases, each with a full and a quick size."""
    assert set(ps.CASES) == {"shear_wave_2d_mfm", "shear_wave_2d_sph", "kh_jet_2d_mfm", "kh_jet_2d_sph"}
    assert all(full[2] == 2 and len(quick) == 2 for full, quick in ps.CASES.values())
