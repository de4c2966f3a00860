"""Dam break (benchmarks/scenes/dam_break.py holds the scene): its analysis for `python -m analysis`."""

from benchmarks.scenes.dam_break import analyse, main  # noqa: F401 - the analysis scene interface
