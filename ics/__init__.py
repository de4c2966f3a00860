"""Initial conditions for mfmsph (GIZMO HDF5).

Each scene is a module `ics/<scene>.py` with `make(N, dims, hdx, kernel)`
returning `ics.particles.Particles` and a `DEFAULT_N`; list it in SCENES (the scene registry
of every command line).
"""

import importlib

SCENES = ("shear_wave", "sound_wave", "square_droplet", "oscillating_droplet", "kh_jet", "poiseuille", "hydrostatic", "wall_drop",
          "dam_break")
"""The scenes: the one registry. Each has its IC module here (make, DEFAULT_N), its analysis in
analysis/ and its benchmark definition in benchmarks/scenes/; `python -m ics`, `python -m analysis`
and `python -m benchmarks` all take their scene list from this tuple (tests/test_scene_registry.py)."""


def scene_module(name):
    """Return the module of IC scene `name`, or raise ValueError listing the known ones."""
    if name not in SCENES:
        raise ValueError(f"unknown IC scene {name!r}; known: {', '.join(SCENES)}")
    return importlib.import_module(f"{__name__}.{name}")
