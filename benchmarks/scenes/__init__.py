"""Benchmark scenes: one module per scene.

Each module defines DEFAULT_N, DEFAULT_TMAX, and
  flags(setup)   -> Config.sh flags beyond the method, dimension, box and kernel,
  params(setup)  -> dict of parameter-file tags (all but InitCondFile, OutputDir),
  make_ic(setup) -> ics.particles.Particles,
  analyse(outdir, setup) -> dict of the scene's metrics (outdir: the run's OutputDir).
"""

import importlib

from ics import SCENES  # noqa: F401 - the one scene registry (ics/__init__.py)


def scene_module(name):
    """Return the benchmark scene module `name`, or raise ValueError listing the known ones."""
    if name not in SCENES:
        raise ValueError(f"unknown benchmark scene {name!r}; known: {', '.join(SCENES)}")
    return importlib.import_module(f"{__name__}.{name}")
