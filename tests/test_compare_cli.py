"""The compare command's parsing, presets and cost estimate (no runs)."""

import json

import pytest

from benchmarks.compare import blocks_from_args
from benchmarks.compare_plan import Block, make_setup, parse_hdx, parse_options
from benchmarks.presets import PRESETS, estimate_run, preset_blocks


def test_parse_hdx_common_and_per_method():
    """'1.5,2' applies to every method; 'sph:2,3' to one."""
    assert parse_hdx(None, ["mfm", "sph"]) == {"mfm": [1.5], "sph": [1.5]}
    assert parse_hdx(["1.5,2"], ["mfm", "sph"]) == {"mfm": [1.5, 2.0], "sph": [1.5, 2.0]}
    assert parse_hdx(["mfm:1.5", "sph:1.5,2,3"], ["mfm", "sph"]) == {"mfm": [1.5], "sph": [1.5, 2.0, 3.0]}
    with pytest.raises(ValueError, match="not in --methods"):
        parse_hdx(["gizmo:1.5"], ["mfm", "sph"])


def test_parse_options():
    """--set key=value: numbers, booleans and text."""
    assert parse_options(["a=1e-4", "b=true", "perturbation_3d=arc"]) == {"a": 1e-4, "b": True,
                                                                          "perturbation_3d": "arc"}
    with pytest.raises(ValueError):
        parse_options(["novalue"])


def test_blocks_from_args():
    """The command line becomes one Block per scene with every (method, N, h/dx) run."""
    from benchmarks.__main__ import main  # noqa: F401 - the parser lives there
    import argparse

    from benchmarks import compare

    parser = argparse.ArgumentParser()
    compare.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["compare", "kh_jet", "--N", "100", "--hdx", "mfm:1.5", "--hdx", "sph:1.5,2,3",
                              "--np", "2", "--tmax", "6e-4"])
    (block,) = blocks_from_args(args)
    assert block.runs == [("mfm", 100, 1.5), ("sph", 100, 1.5), ("sph", 100, 2.0), ("sph", 100, 3.0)]
    assert block.nranks == 2 and block.tmax == 6e-4 and block.surface_tension
    assert "--hdx sph:1.5,2,3" in compare.canonical_command(args)


def test_presets_exist_and_cover_the_paper():
    """The paper-scale presets: 2D N = 200 and 300 with SPH at h/dx 1.5, 2, 3, and 3D N = 200."""
    for name in ("small", "kh2d_N100", "kh3d_N40_short", "paper_kh2d_N200", "paper_kh2d_N300", "paper_kh3d_N200"):
        assert name in PRESETS and preset_blocks(name)
    (b300,) = preset_blocks("paper_kh2d_N300")
    assert sorted(b300.runs) == [("mfm", 300, 1.5), ("sph", 300, 1.5), ("sph", 300, 2.0), ("sph", 300, 3.0)]
    (b3d,) = preset_blocks("paper_kh3d_N200")
    assert b3d.dims == 3 and {m for m, _, _ in b3d.runs} == {"mfm", "sph"}
    (bconv,) = preset_blocks("kh2d_N200_2ms")  # the N = 100 / 200 convergence series to the paper's 2 ms
    assert sorted(bconv.runs) == [("mfm", 100, 1.5), ("mfm", 200, 1.5), ("sph", 100, 1.5), ("sph", 200, 1.5)]
    assert bconv.tmax == 2e-3 and bconv.dims == 2
    (bearly,) = preset_blocks("kh2d_early_budget")  # the same runs' first 0.2 ms, snapshots every 4 us
    assert sorted(bearly.runs) == sorted(bconv.runs) and bearly.tmax == 2e-4 and bearly.dims == 2
    from benchmarks.scenes import kh_jet
    setup = make_setup(bearly, "mfm", 200, 1.5, "/nonexistent")
    assert kh_jet.params(setup)["TimeBetSnapshot"] == 4e-6  # 50 intervals, a quarter of the ~15 us relaxation


def test_estimate_matches_the_physics_note(tmp_path):
    """N = 200 to 2 ms: ~5 ns acoustic steps, ~4e5 steps, 1.6e10 particle updates in 2D."""
    setup = make_setup(Block(scene="kh_jet", dims=2, tmax=2e-3), "mfm", 200, 1.5, str(tmp_path))
    est = estimate_run(setup, rate=1e5)
    assert est["limit"] == "acoustic"
    assert est["dt"] == pytest.approx(5.07e-9, rel=0.01)
    assert est["steps"] == pytest.approx(3.95e5, rel=0.01)
    assert est["particle_updates"] == pytest.approx(1.58e10, rel=0.01)
    assert est["cpu_seconds"] == pytest.approx(1.58e5, rel=0.01)


def test_presets_print_their_cost(capsys, monkeypatch):
    """python -m benchmarks.presets NAME prints steps, updates and CPU hours from a measured rate."""
    from benchmarks import presets

    monkeypatch.setattr(presets, "measured_rate", lambda *a, **k: (2e5, "measured (test)"))
    assert presets.main(["paper_kh2d_N300", "--np", "32"]) == 0
    out = capsys.readouterr().out
    assert out.count("CPU hours at 2e+05 updates per core-second") == 4
    assert "5.92e+05 steps x 90000 particles" in out and "total:" in out


def _write_metrics(folder, **m):
    folder.mkdir(parents=True)
    (folder / "metrics.json").write_text(json.dumps(m))


def test_measured_rate_takes_todays_rates_first(tmp_path):
    """A rate in rates/ (today's code) wins over a larger earlier run; at its own h/dx it is
    used as it is, at another the nearest h/dx's is scaled by the neighbour ratio (h/dx_m / h/dx)^d; without
    rates/ the largest earlier run is used."""
    from benchmarks.presets import measured_rate

    base = dict(scene="kh_jet", method="sph", dims=2, N=100)
    _write_metrics(tmp_path / "old_big", **base, hdx=1.5, particle_updates=2e9, updates_per_cpu_second=5e5)
    _write_metrics(tmp_path / "old_small", **base, hdx=1.5, particle_updates=1e6, updates_per_cpu_second=9e5)
    assert measured_rate("kh_jet", "sph", 2, 1.5, root=tmp_path)[0] == 5e5
    _write_metrics(tmp_path / "rates" / "kh_jet_2d_sph_hdx1.5", **base, hdx=1.5, particle_updates=2e7,
                   updates_per_cpu_second=7e5)
    _write_metrics(tmp_path / "rates" / "kh_jet_2d_sph_hdx2", **base, hdx=2.0, particle_updates=2e7,
                   updates_per_cpu_second=4e5)
    rate, source = measured_rate("kh_jet", "sph", 2, 1.5, root=tmp_path)
    assert rate == 7e5 and "rates" in source
    assert measured_rate("kh_jet", "sph", 2, 2.0, root=tmp_path)[0] == 4e5
    assert measured_rate("kh_jet", "sph", 2, 3.0, root=tmp_path)[0] == pytest.approx(4e5 * (2.0 / 3.0) ** 2)
    assert measured_rate("kh_jet", "mfm", 2, 1.5, root=tmp_path) == (None, "")
