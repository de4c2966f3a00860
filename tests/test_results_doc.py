"""docs/results.md is what `python -m benchmarks results-doc` makes of the committed results, so its
numbers cannot drift from them; every run of every committed sweep has its row."""

import glob
import json
import os

from benchmarks import results_doc


def test_results_page_is_up_to_date():
    """The committed page equals a fresh rendering (rerun `python -m benchmarks results-doc` after
    committing results)."""
    with open(results_doc.DEFAULT_OUT) as f:
        assert f.read() == results_doc.render()


def test_every_sweep_run_has_a_row(tmp_path):
    """A synthetic sweep: one row per run, errors in per cent, an unstable run marked so."""
    folder = tmp_path / "sweep_x"
    folder.mkdir()
    runs = [{"method": "mfm", "sigma": 10.0, "density_ratio": 1000.0, "period_rel_error": -0.0123},
            {"method": "sph", "sigma": 10.0, "density_ratio": 1.0, "period_rel_error": 0.5, "unstable": True}]
    (folder / "sweep.json").write_text(json.dumps({"scene": "oscillating_droplet", "dims": 2, "command": "c",
                                                   "runs": runs}))
    page = results_doc.render(str(tmp_path))
    assert "| MFM | 10 | 1000 | – | -1.23 % |" in page
    assert page.count("| SPH |") == 1 and "unstable |" in page
    committed = glob.glob(os.path.join(results_doc.RESULTS_DIR, "sweep_*", "sweep.json"))
    total = sum(len(json.load(open(p))["runs"]) for p in committed
                if json.load(open(p)).get("scene") in results_doc.SWEEP_COLUMNS)
    fresh = results_doc.render()
    assert sum(fresh.count(f"| {m} |") for m in ("MFM", "SPH")) >= total


def test_single_runs_show_their_key_metric_and_no_number_when_unstable(tmp_path):
    """A results folder of single runs (<scene>_<method>_N<N>.json) is tabulated with the scene's key
    metric; a run marked unstable shows the reason instead of its number."""
    import json
    from benchmarks.results_doc import render
    folder = tmp_path / "walls"
    folder.mkdir()
    ok = {"scene": "poiseuille", "method": "mfm", "N": 32, "n_particles": 1400, "profile_l2_error": 0.0034,
          "cpu_seconds": 17.0}
    bad = dict(ok, method="sph", profile_l2_error=0.079, unstable=True, unstable_reason="bursts")
    (folder / "poiseuille_mfm_N32.json").write_text(json.dumps(ok))
    (folder / "poiseuille_sph_N32.json").write_text(json.dumps(bad))
    page = render(str(tmp_path))
    assert "profile_l2_error: 0.34 %" in page
    assert "unstable: bursts" in page and "7.90 %" not in page


def test_scaling_section_shows_both_layouts_and_the_ceiling(tmp_path):
    """A synthetic `perf --scaling` result: one row per case with the 2-thread, 2-rank and
    two-runs medians and ranges, a failed case left out."""
    folder = tmp_path / "perf_scaling"
    folder.mkdir()
    case = {"n_particles": 64, "speedup_1x2": [1.5, 1.7], "speedup_1x2_median": 1.6, "speedup_2x1": [1.8],
            "speedup_2x1_median": 1.8, "speedup_2jobs": [1.9, 2.1], "speedup_2jobs_median": 2.0,
            "answers": {"threads_bitwise_equal": True}}
    older = {**case, "n_particles": 32}  # a record made before the bound
    case = {**case, "rank_bound": {"speedup_bound_2_ranks": 1.912}}
    (folder / "perf_scaling.json").write_text(json.dumps(
        {"command": "c", "pairs": 2, "machine": {"cpu": "CPU", "cores": 2}, "revision": {"new": "abcdef0123"},
         "cases": {"a": case, "b": {"error": "failed"}, "c": older}}))
    page = results_doc.render(str(tmp_path))
    assert "| a | 64 | 1.60 (1.50–1.70) | 1.80 (1.80–1.80) | 1.91 | 2.00 (1.90–2.10) | yes |" in page
    assert "| c | 32 | 1.60 (1.50–1.70) | 1.80 (1.80–1.80) | – | 2.00 (1.90–2.10) | yes |" in page
    assert "| b |" not in page and "Two cores against one, abcdef0" in page


def test_timebins_section_shows_each_method_and_a_failure(tmp_path):
    """A synthetic `benchmarks.timebins_gain` result: one row per method with its update ratio, the
    timing pairs' median and range and how many metrics held; a failed method shows its error."""
    folder = tmp_path / "timebins" / "gain_N10"
    folder.mkdir(parents=True)
    ok = {"updates_ratio": 1.6, "side_by_side_cpu_ratio": 1.1,
          "timing": {"ratio_median": 1.12, "ratio_min": 1.1, "ratio_max": 1.15},
          "comparison": {"a": {"within": True}, "b": {"within": False}}}
    (folder / "timebins_gain.json").write_text(json.dumps(
        {"N": 10, "tmax": 3e-4, "command": "c", "machine": {"cpu": "CPU", "cores": 2},
         "methods": {"mfm": ok, "sph": {"error": "run failed"}}}))
    page = results_doc.render(str(tmp_path))
    assert "| MFM | 1.60 | 1.12 (1.10–1.15) | 1.10 | 1 of 2 |" in page
    assert "| SPH | failed: run failed |" in page
