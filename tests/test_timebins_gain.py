"""benchmarks.timebins_gain's bookkeeping: a metric passes only within 3x the change a 3 % smaller
Courant factor makes (or its round-off floor), the report shows every metric, and bad options are
refused naming the option."""

import pytest

from benchmarks import timebins_gain as tg


def sides(values):
    """Metrics of the three sides from {metric: (global, binned, global97)}."""
    return {side: {key: v[k] for key, v in values.items()} for k, side in enumerate(tg.SIDES)}


def test_tolerance_is_three_courant_changes_or_the_floor():
    c = tg.compare_metrics(sides({"energy_dissipated_fraction_final": (0.050, 0.0508, 0.0503),
                                  "interface_growth_final": (1.20, 1.2004, 1.2),
                                  "uy_noise_gas_final": (0.30, 0.35, 0.31)}))
    e = c["energy_dissipated_fraction_final"]
    assert e["tolerance"] == pytest.approx(9e-4) and e["within"]  # 8e-4 within 3 x 3e-4
    assert c["interface_growth_final"]["tolerance"] == tg.FLOORS["interface_growth_final"]  # no change: floor
    assert c["interface_growth_final"]["within"]
    assert not c["uy_noise_gas_final"]["within"]  # 0.05 > 3 x 0.01


def test_markdown_lists_each_metric_and_a_failed_method():
    comp = tg.compare_metrics(sides({k: (1.0, 1.0, 1.0) for k in tg.METRICS}))
    result = {"N": 10, "tmax": 1e-4, "command": "c", "machine": {"cpu": "CPU", "cores": 2},
              "methods": {"mfm": {"updates_ratio": 1.5, "side_by_side_cpu_ratio": 1.1, "comparison": comp},
                          "sph": {"error": "the run did not end with status ok"}}}
    page = tg.markdown(result)
    assert page.count("| mfm |") == 1 + len(tg.METRICS)
    assert "| sph | failed: the run did not end with status ok" in page


@pytest.mark.parametrize("argv, word", [(["--methods", "fmf"], "--methods"), (["--N", "4"], "--N"),
                                        (["--jobs", "0"], "--jobs")])
def test_bad_options_are_refused_naming_them(argv, word, capsys):
    with pytest.raises(SystemExit) as e:
        tg.main(argv)
    assert e.value.code == 2 and word in capsys.readouterr().err
