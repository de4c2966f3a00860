"""One scene registry: `python -m ics`, `python -m analysis` and `python -m benchmarks` know the same
scenes, those of ics.SCENES, and each scene has an IC module, an analysis and a benchmark module."""

import importlib

import ics
from analysis import __main__ as analysis_cli
from benchmarks import scenes


def test_every_tool_knows_every_scene():
    """The three command lines' scene lists are ics.SCENES."""
    assert set(analysis_cli.SCENES) == set(ics.SCENES)
    assert tuple(scenes.SCENES) == tuple(ics.SCENES)


def test_every_scene_has_its_three_parts():
    """IC module (make, DEFAULT_N), benchmark module (flags, params, make_ic, analyse) and the
    analysis module the analysis command dispatches to, for every registered scene."""
    for name in ics.SCENES:
        ic = ics.scene_module(name)
        assert callable(ic.make) and ic.DEFAULT_N > 0
        bench = scenes.scene_module(name)
        for attr in ("flags", "params", "make_ic", "analyse"):
            assert callable(getattr(bench, attr)), (name, attr)
        module, _ = analysis_cli.SCENES[name]
        assert callable(importlib.import_module(f"analysis.{module}").main)
