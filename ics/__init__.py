"""Initial conditions for mfmsph (GIZMO HDF5).

Each scene is a module `ics/<scene>.py` with `make(N, dims, hdx, kernel)`
returning `ics.particles.Particles` and a `DEFAULT_N`; list it in SCENES.
"""

import importlib

SCENES = ("shear_wave", "sound_wave", "kh_jet")
"""Names of the scene modules in this package."""


def scene_module(name):
    """Return the module of IC scene `name`, or raise ValueError listing the known ones."""
    if name not in SCENES:
        raise ValueError(f"unknown IC scene {name!r}; known: {', '.join(SCENES)}")
    return importlib.import_module(f"{__name__}.{name}")
