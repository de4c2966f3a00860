"""Dam break (benchmarks/scenes/dam_break.py holds the scene): its IC for `python -m ics`."""

from benchmarks.scenes.dam_break import DEFAULT_N, make  # noqa: F401 - the IC scene interface
